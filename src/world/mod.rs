//! The hunter-and-gatherer world on top of the kernel: board, sensing, paths, tasks, agents,
//! measures, and the stepping pipeline that runs a mission (MODEL M1–M6, M9).
//!
//! [`World`] is the mission's data; [`engine`] is the pipeline that advances it event by
//! event. Rules plug in at two hooks and name nothing here: a per-agent
//! [`decision::Strategy`] that plans through a [`decision::DecisionCtx`], and a team-level
//! [`TeamProtocol`] that acts between decisions through the engine's [`Ops`]. Everything that
//! happens leaves through a [`crate::kernel::Sink`] of [`trace::Event`]s.

pub mod agents;
pub mod bits;
pub mod board;
pub mod cache;
pub(crate) mod counts;
pub mod decision;
pub mod engine;
pub mod measures;
pub mod paths;
pub mod sensing;
pub mod tasks;
#[doc(hidden)]
pub mod testing;
pub mod trace;

use std::sync::Arc;

use crate::kernel::Tick;
use crate::model::{DistanceKind, Grid, Moves, PlanOn, Role};

use agents::{Agent, AgentId, JobTarget, Team};
use board::Board;
use cache::{MapKind, Maps};
use tasks::{TaskId, Tasks};

pub use engine::protocol::{Ops, Protocol, TeamProtocol, View};
pub use engine::{run_mission, Mission, Rules};
pub use measures::{AgentOutcome, RunOutcome};

/// All the data of one running mission.
#[derive(Debug, Clone)]
pub struct World {
    pub grid: Arc<Grid>,
    pub moves: Moves,
    pub metric: DistanceKind,
    pub board: Board,
    pub tasks: Tasks,
    pub agents: Vec<Agent>,
    pub teams: Vec<Team>,
    pub now: Tick,
    /// Decay delay in ticks (MODEL M3.5), if knowledge decays.
    pub decay: Option<Tick>,
    /// The perpetual mode (MODEL M3.4).
    pub respawn: bool,
    /// m, the number of tasks.
    pub task_count: u32,
    /// Per agent: the tasks its team's protocol assigned to it ([`Ops::assign`]), in
    /// assignment order. An assigned task
    /// is held locked by its agent until gathered, whatever the agent's job.
    pub assigned: Vec<Vec<TaskId>>,
}

impl World {
    pub fn maps(&self) -> Maps<'_> {
        Maps {
            board: &self.board,
            grid: &self.grid,
        }
    }

    pub(crate) fn team_of(&self, agent: AgentId) -> &Team {
        &self.teams[self.agents[agent as usize].team]
    }

    /// The map an agent's team plans its paths on (MODEL M2.6).
    pub(crate) fn plan_map(&self, agent: AgentId) -> MapKind {
        match self.team_of(agent).plan() {
            PlanOn::Board => MapKind::Board,
            PlanOn::True => MapKind::True,
        }
    }

    /// The map an agent walks to a job of this kind on: its team's planning map, except that
    /// generalists walk to frontiers on the board and to tasks on the true map (MODEL M8.6).
    pub(crate) fn path_map(&self, agent: AgentId, target: JobTarget) -> MapKind {
        match (self.team_of(agent).role(), target) {
            (Role::Generalists, JobTarget::Frontier(_)) => MapKind::Board,
            (Role::Generalists, JobTarget::Task(_)) => MapKind::True,
            _ => self.plan_map(agent),
        }
    }

    /// The map distances to and between tasks are taken on for an agent (MODEL M4.1).
    pub(crate) fn task_map(&self, agent: AgentId) -> MapKind {
        self.path_map(agent, JobTarget::Task(0))
    }

    /// Whether the board holds a job of `team`'s kind that no agent holds: a detected task
    /// for a team that gathers, a frontier for one that hunts (either for generalists).
    pub(crate) fn has_open_job(&self, team: &Team) -> bool {
        let open_task = || {
            let tasks = &self.tasks;
            tasks
                .detected()
                .iter()
                .any(|&t| tasks.get(t).hold.is_none())
        };
        let open_frontier = || {
            let board = &self.board;
            board.frontiers().iter().any(|&f| board.hold(f).is_none())
        };
        (team.gathers() && open_task()) || (team.hunts() && open_frontier())
    }

    /// The map an agent walks to frontiers on.
    pub(crate) fn frontier_path_map(&self, agent: AgentId) -> MapKind {
        self.path_map(agent, JobTarget::Frontier(0))
    }
}
