//! Agents and the teams they belong to: positions, jobs, steps in flight, and their tallies.

use crate::kernel::Tick;
use crate::model::{CellIndex, PlanOn, Role, TeamSpec};

use super::board::HoldStatus;
use super::decision::Flight;
use super::measures::DecisionTally;
use super::paths::Step;
use super::sensing::Sensor;
use super::tasks::TaskId;

/// Agents are numbered in agent order: hunters by id, then gatherers (or generalists).
pub type AgentId = u32;

/// What a job is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JobTarget {
    /// A frontier cell (hunters' jobs).
    Frontier(CellIndex),
    /// A detected task (gatherers' jobs).
    Task(TaskId),
}

/// A held job.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Job {
    pub target: JobTarget,
    /// The cell to go to.
    pub cell: CellIndex,
    pub status: HoldStatus,
}

/// One agent.
#[derive(Debug, Clone, PartialEq)]
pub struct Agent {
    pub id: AgentId,
    pub role: Role,
    /// Index of the agent's team in [`Team`] order.
    pub team: usize,
    /// Number within its team, from 0.
    pub index: u32,
    /// The last cell it arrived at (MODEL M9.7).
    pub pos: CellIndex,
    pub job: Option<Job>,
    /// The step being taken; its arrival is scheduled.
    pub in_flight: Option<Step>,
    /// The flight its rule planned, taken without a job, with the steps left ([`Plan::Flight`](super::decision::Plan::Flight)).
    pub flight: Option<Flight>,
    /// Stopped by its team's protocol ([`super::TeamProtocol::stops_on_sighting`]) until the
    /// protocol resumes it.
    pub paused: bool,
    /// Since when it has been idle (MODEL M5.7), if it is.
    pub idle_since: Option<Tick>,
    pub idle_ticks: Tick,
    /// Travelled distance in cells (MODEL M6.1, M9.11).
    pub distance: f64,
    pub steps: u64,
    /// Tasks credited: hunted for hunters, gathered for gatherers and generalists.
    pub tasks: u32,
    /// Tasks detected (generalists; equals `tasks` for hunters).
    pub hunted: u32,
    /// Its decisions' candidates and its idle time by what the board held.
    pub tally: DecisionTally,
}

impl Agent {
    /// No job, no step in flight, not paused.
    pub(crate) fn is_idle(&self) -> bool {
        self.job.is_none() && self.in_flight.is_none() && !self.paused
    }
}

/// A team's settings as the engine uses them.
#[derive(Debug, Clone)]
pub struct Team {
    pub spec: TeamSpec,
    pub first: AgentId,
    pub count: u32,
    pub sensor: Option<Sensor>,
    /// Ticks of a straight and of a diagonal step (MODEL M1.4, M9.11).
    pub step_ticks: (Tick, Tick),
}

impl Team {
    pub fn role(&self) -> Role {
        self.spec.role
    }

    pub fn plan(&self) -> PlanOn {
        self.spec.plan
    }

    pub(crate) fn members(&self) -> std::ops::Range<AgentId> {
        self.first..self.first + self.count
    }

    /// Whether this team's agents take frontiers as jobs.
    pub(crate) fn hunts(&self) -> bool {
        self.spec.role.senses()
    }

    /// Whether this team's agents take tasks as jobs.
    pub fn gathers(&self) -> bool {
        !matches!(self.spec.role, Role::Hunters)
    }

    /// The ticks of one step.
    pub(crate) fn ticks(&self, step: Step) -> Tick {
        if step.diagonal {
            self.step_ticks.1
        } else {
            self.step_ticks.0
        }
    }
}

/// Ticks of a step of length `length` at `speed` cells per time unit: `ℓ·1000/v` rounded half
/// up, at least one (MODEL M9.11).
pub(crate) fn step_ticks(length: f64, speed: f64) -> Tick {
    let t = (length * crate::model::TICKS_PER_UNIT as f64 / speed + 0.5).floor();
    if t.is_finite() && t >= 1.0 {
        t.min(u64::MAX as f64 / 4.0) as Tick
    } else {
        1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_ticks_round_half_up_and_are_at_least_one() {
        assert_eq!(step_ticks(1.0, 1.0), 1000);
        assert_eq!(step_ticks(1.0, 2.0), 500);
        assert_eq!(step_ticks(1.0, 0.5), 2000);
        assert_eq!(step_ticks(std::f64::consts::SQRT_2, 1.0), 1414);
        assert_eq!(step_ticks(1.0, 3.0), 333);
        assert_eq!(step_ticks(1.0, 1e9), 1);
        assert_eq!(step_ticks(1.0, 400.0), 3, "2.5 ticks round half up");
    }
}
