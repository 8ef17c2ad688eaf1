//! The stepping pipeline: runs one mission event by event (MODEL M1.5, M3, M5, M9).
//!
//! Besides the [`World`] and the kernel's queue, a [`Mission`] keeps what one run needs
//! while it runs: each agent's strategy and random stream, the team protocol and its state if
//! the scenario's rules have one, the pending detections, the running measures (gathered and
//! detected counts, delays, the area series; each agent's decision tally is on the agent) and
//! the idle wakes of the current event. It reads and changes the world, asks each agent's
//! [`Strategy`] for plans and the [`TeamProtocol`] at its hooks, and reports every change
//! through a [`Sink`]. Within one event (M9.1) it does the event's own work, then the acting
//! agent's decision, then the wakes of idle agents in agent order. It names no rule: what
//! differs between rules comes through those two hooks.
//!
//! This file holds the mission's state, the event loop, the invariant checks and the
//! outcome; `start.rs` is time 0, `events.rs` the kernel's events, `sensing.rs` sensing,
//! gathering and spawning, `motion.rs` plans, steps and flights, `protocol.rs` the team
//! protocol's hooks and the operations it acts through.

use std::collections::BTreeSet;
use std::sync::Arc;

use crate::kernel::{Fired, LaneId, Scheduler, Sink, Tick};
use crate::model::{
    time_to_ticks, CellIndex, DistanceKind, Grid, Point, Role, Scenario, Start, TICKS_PER_UNIT,
};
use crate::rng::{self, RngExt, Stream, StreamRng};

use super::agents::{step_ticks, Agent, AgentId, Job, JobTarget, Team};
use super::bits::BitRows;
use super::board::{Board, Hold, HoldStatus, Known};
use super::cache::{MapKind, PathCache};
use super::decision::{Choice, DecisionCtx, Flight, Plan, Strategy};
use super::measures::{AgentOutcome, RunOutcome};
use super::paths::{self, length_le, SQRT2};
use super::sensing::Sensor;
use super::tasks::{TaskId, Tasks};
use super::trace::{Event, JobRef, Margin, Xy};
use super::World;

mod events;
mod motion;
pub(crate) mod protocol;
mod sensing;
mod start;

use protocol::Protocol;

/// Keys of the kernel's keyed events.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Key {
    /// The agent's step in flight completes.
    Arrival(AgentId),
    /// The n-th detection (its tasks are kept in `Mission::detections`).
    Detection(u32),
    /// The agent's timer, set by the team protocol.
    Timer(AgentId),
}

/// One mission, ready to run or running.
///
/// ```
/// use hgsim::kernel::VecSink;
/// use hgsim::world::Mission;
///
/// let checked = hgsim::lang::check_source(
///     hgsim::diagnostic::SourceFile::new("s.hgs",
///         r#"scenario "s" { horizon 50 map { size 12 x 12 } hunters { count 2 } gatherers { count 1 } }"#),
///     std::path::Path::new("."),
/// );
/// let scenario = checked.scenario.expect("valid");
/// let strategies = hgsim::strategy::for_agents(&scenario).unwrap();
/// let mut mission = Mission::new(&scenario, 0, strategies);
/// let mut trace = VecSink::default();
/// let outcome = mission.run(&mut trace);
/// assert_eq!(outcome.agents.len(), 3);
/// assert!(outcome.events > 0 && !trace.events.is_empty());
/// ```
pub struct Mission {
    world: World,
    sched: Scheduler<Key>,
    decay_lane: Option<LaneId>,
    cache: PathCache,
    strategies: Vec<Box<dyn Strategy>>,
    rngs: Vec<StreamRng>,
    task_rng: StreamRng,
    detections: Vec<(AgentId, Vec<TaskId>)>,
    horizon: Tick,
    run: u32,
    seed: u64,
    events: u64,
    tasks_gathered: u32,
    tasks_detected: u32,
    gather_delays: Vec<Tick>,
    /// Idle agents to wake at the end of the current event (MODEL M5.7).
    wake_hunters: bool,
    wake_gatherers: bool,
    area_series: Vec<f64>,
    free_cells: usize,
    /// The free cells of the true grid as bits, and a scratch set: where a task may respawn.
    free_bits: BitRows,
    spawn_pool: BitRows,
    observed: Vec<CellIndex>,
    /// Check the world's invariants after every event (for tests; slow).
    checking: bool,
    /// The team protocol and its state, if the scenario's rules have one.
    protocol: Option<Protocol>,
    /// Cells of the tasks placed by the scenario (`tasks { place … }`), in task order.
    placed: Vec<CellIndex>,
}

/// The rules of one run: a strategy per agent, in agent order, and the team protocol if the
/// scenario's rules have one. A plain list of strategies is rules without a protocol.
pub struct Rules {
    pub agents: Vec<Box<dyn Strategy>>,
    pub protocol: Option<Protocol>,
}

impl From<Vec<Box<dyn Strategy>>> for Rules {
    fn from(agents: Vec<Box<dyn Strategy>>) -> Rules {
        Rules {
            agents,
            protocol: None,
        }
    }
}

/// Runs run `run` of a scenario with the given rules and returns its measures; every event
/// goes to `sink`.
pub fn run_mission(
    scenario: &Scenario,
    run: u32,
    rules: impl Into<Rules>,
    sink: &mut dyn Sink<Event>,
) -> RunOutcome {
    let mut m = Mission::new(scenario, run, rules);
    m.run(sink)
}

impl Mission {
    /// Prepares run `run` of `scenario` with `rules` (one strategy per agent, in agent order,
    /// and a team protocol if any); agents and tasks are placed when it starts.
    pub fn new(scenario: &Scenario, run: u32, rules: impl Into<Rules>) -> Mission {
        let Rules {
            agents: strategies,
            protocol,
        } = rules.into();
        let grid: Arc<Grid> = Arc::clone(&scenario.grid);
        let seed = rng::run_seed(scenario.seed, run as u64);
        let mut teams = Vec::new();
        let mut first = 0;
        for spec in scenario.teams() {
            let sensor = spec
                .sensor
                .map(|r| Sensor::with_footprint(r, spec.footprint));
            teams.push(Team {
                spec: spec.clone(),
                first,
                count: spec.count,
                sensor,
                step_ticks: (step_ticks(1.0, spec.speed), step_ticks(SQRT2, spec.speed)),
            });
            first += spec.count;
        }
        let agents_n = first as usize;
        assert_eq!(strategies.len(), agents_n, "one strategy per agent");
        let mut sched = Scheduler::new();
        let decay = scenario.knowledge.decay.map(|d| time_to_ticks(d).max(1));
        let decay_lane = decay.map(|_| sched.add_lane(grid.len()));
        let world = World {
            moves: scenario.map.moves,
            metric: scenario.knowledge.distance,
            board: Board::new(grid.width(), grid.height()),
            tasks: Tasks::new(grid.width(), grid.height()),
            agents: Vec::with_capacity(agents_n),
            teams,
            now: 0,
            decay,
            respawn: scenario.tasks.respawn,
            task_count: scenario.tasks.count,
            assigned: vec![Vec::new(); agents_n],
            grid: Arc::clone(&grid),
        };
        let cache = PathCache::new(&grid, world.moves, world.metric, agents_n);
        Mission {
            rngs: (0..agents_n as u32)
                .map(|a| rng::stream(seed, Stream::Agent(a)))
                .collect(),
            task_rng: rng::stream(seed, Stream::Tasks),
            free_cells: grid.free_count(),
            free_bits: BitRows::from_fn(grid.width(), grid.height(), |c| grid.is_free(c)),
            spawn_pool: BitRows::new(1, 1, false),
            world,
            sched,
            decay_lane,
            cache,
            strategies,
            detections: Vec::new(),
            horizon: scenario.horizon_ticks(),
            run,
            seed,
            events: 0,
            tasks_gathered: 0,
            tasks_detected: 0,
            gather_delays: Vec::new(),
            wake_hunters: false,
            wake_gatherers: false,
            area_series: Vec::new(),
            observed: Vec::new(),
            checking: false,
            placed: scenario
                .tasks
                .place
                .iter()
                .map(|&p| grid.index(p).expect("validated task cell"))
                .collect(),
            protocol,
        }
    }

    /// After every event, check the world's invariants and panic with the first violation.
    /// For tests: it recomputes the frontier set each time.
    pub fn set_checking(&mut self, on: bool) {
        self.checking = on;
    }

    /// The invariants that hold between events: agents stand on free cells; the frontier set
    /// is exactly the unknown cells with a known-free orthogonal neighbour (M2.3); every hold
    /// belongs to an agent that has that job with that status, and no agent believes it
    /// holds a locked job that another holds (M4.4); in the perpetual mode there are m tasks
    /// (M3.4) unless the map has no room for them; steps in flight have arrivals scheduled.
    pub(crate) fn check_invariants(&self) -> Result<(), String> {
        let w = &self.world;
        for a in &w.agents {
            if !w.grid.is_free(a.pos) {
                return Err(format!(
                    "agent {} stands on an obstacle at {:?}",
                    a.id,
                    self.xy(a.pos)
                ));
            }
            if a.in_flight.is_some() != self.sched.pending(&Key::Arrival(a.id)).is_some() {
                return Err(format!(
                    "agent {}: step in flight and scheduled arrival disagree",
                    a.id
                ));
            }
            if let Some(job) = a.job {
                let holder = self.hold_of(job.target);
                match holder {
                    Some(h) if h.agent == a.id && h.status != job.status => {
                        return Err(format!(
                            "agent {}: job status {:?}, hold {:?}",
                            a.id, job.status, h.status
                        ))
                    }
                    Some(h) if h.agent != a.id && job.status == HoldStatus::Locked => {
                        return Err(format!(
                            "agent {} holds a locked job that agent {} holds",
                            a.id, h.agent
                        ))
                    }
                    _ => {}
                }
            }
        }
        let width = w.grid.width();
        for c in 0..w.grid.len() as CellIndex {
            let (x, y) = (c % width, c / width);
            let free_neighbour = [
                (y > 0).then(|| c - width),
                (x > 0).then(|| c - 1),
                (x + 1 < width).then(|| c + 1),
                (y + 1 < w.grid.height()).then(|| c + width),
            ]
            .into_iter()
            .flatten()
            .any(|n| w.board.known(n) == Known::Free);
            let should = w.board.known(c) == Known::Unknown && free_neighbour;
            if should != w.board.is_frontier(c) {
                return Err(format!("frontier set wrong at {:?}", self.xy(c)));
            }
            if let Some(h) = w.board.hold(c) {
                let job = w.agents[h.agent as usize].job;
                if job.is_none_or(|j| j.target != JobTarget::Frontier(c) || j.status != h.status) {
                    return Err(format!(
                        "hold at {:?} by agent {} who does not have that job",
                        self.xy(c),
                        h.agent
                    ));
                }
            }
        }
        for t in w.tasks.all().iter().filter(|t| t.is_live()) {
            if let Some(h) = t.hold {
                let job = w.agents[h.agent as usize].job;
                // An assigned task is held by its agent until gathered, whatever its job.
                let assigned = w.assigned[h.agent as usize].contains(&t.id);
                if !assigned
                    && job.is_none_or(|j| j.target != JobTarget::Task(t.id) || j.status != h.status)
                {
                    return Err(format!(
                        "task {} held by agent {} who does not have that job",
                        t.id, h.agent
                    ));
                }
            }
        }
        let room = w.grid.free_count() >= w.task_count as usize + w.agents.len();
        if w.respawn && room && w.tasks.live() != w.task_count as usize {
            return Err(format!(
                "{} tasks in the perpetual mode, not {}",
                w.tasks.live(),
                w.task_count
            ));
        }
        Ok(())
    }

    /// Turns the bit-parallel neighbourhood searches off or on. Results must not change; this
    /// exists so that tests can check exactly that.
    pub fn set_bit_parallel(&mut self, on: bool) {
        self.cache.bit_parallel = on;
    }

    /// The mission's data (for inspection between or after runs).
    pub fn world(&self) -> &World {
        &self.world
    }

    fn xy(&self, cell: CellIndex) -> Xy {
        Xy::of(&self.world.grid, cell)
    }

    fn job_ref(&self, target: JobTarget) -> JobRef {
        match target {
            JobTarget::Frontier(c) => JobRef::Frontier(self.xy(c)),
            JobTarget::Task(t) => JobRef::Task(t),
        }
    }

    /// Runs the mission to its end and returns its measures.
    pub fn run(&mut self, sink: &mut dyn Sink<Event>) -> RunOutcome {
        self.run_observed(sink, |_| {})
    }

    /// Runs the mission like [`Mission::run`], showing the world to `observe` after time 0's
    /// placements and after every scheduled event has been handled (with all the trace events
    /// it caused already in `sink`). Replays and pictures use it to see the board as it was;
    /// the observer cannot change the mission. A sink that [`Sink::wants_stop`] ends it early
    /// (an incomplete outcome, for the caller to discard).
    pub(crate) fn run_observed(
        &mut self,
        sink: &mut dyn Sink<Event>,
        mut observe: impl FnMut(&World),
    ) -> RunOutcome {
        self.start(sink);
        self.note_idle_reach();
        observe(&self.world);
        if self.checking {
            self.check_invariants()
                .unwrap_or_else(|e| panic!("after time 0: {e}"));
        }
        let checkpoints: Vec<Tick> = (0..=20)
            .map(|k| self.horizon / 20 * k + (self.horizon % 20) * k / 20)
            .collect();
        let mut next_checkpoint = 0;
        let all_gathered = |m: &Mission| !m.world.respawn && m.tasks_gathered >= m.world.task_count;
        while !all_gathered(self) {
            let Some(t) = self.sched.peek_time().filter(|&t| t <= self.horizon) else {
                break;
            };
            while next_checkpoint < checkpoints.len() && checkpoints[next_checkpoint] < t {
                self.area_series.push(self.area());
                next_checkpoint += 1;
            }
            let (at, fired) = self.sched.pop_until(self.horizon).expect("peeked");
            self.world.now = at;
            self.events += 1;
            match fired {
                Fired::Keyed(Key::Arrival(a)) => {
                    self.arrival(a, sink);
                    self.wake_round(sink, Some(a));
                }
                Fired::Keyed(Key::Detection(id)) => {
                    self.detection(id, sink);
                    self.wake_round(sink, None);
                }
                Fired::Keyed(Key::Timer(a)) => {
                    self.with_protocol(sink, |p, ops| p.on_timer(ops, a));
                    self.wake_round(sink, None);
                }
                Fired::Lane(_, cell) => {
                    self.decay(cell as CellIndex, sink);
                    self.wake_round(sink, None);
                }
            }
            self.note_idle_reach();
            if self.checking {
                self.check_invariants()
                    .unwrap_or_else(|e| panic!("after event {} at tick {at}: {e}", self.events));
            }
            observe(&self.world);
            if sink.wants_stop() {
                break; // The caller discards a stopped mission's outcome.
            }
        }
        let end = if all_gathered(self) {
            self.world.now
        } else {
            self.horizon
        };
        while self.area_series.len() < checkpoints.len() {
            self.area_series.push(self.area());
        }
        self.outcome(end)
    }

    /// Splits idle time by what the board holds (docs/model.md, "Measures"): after time 0
    /// and after every event, whether each idle agent's board holds an open job of its
    /// team's kind. The board is looked at only for teams with an idle agent.
    fn note_idle_reach(&mut self) {
        let now = self.world.now;
        let mut open: [Option<bool>; 3] = [None; 3];
        for i in 0..self.world.agents.len() {
            let agent = &self.world.agents[i];
            let team = agent.team;
            let out_of_reach = agent.idle_since.is_some()
                && *open
                    .get_mut(team)
                    .expect("at most three teams: hunters, gatherers, generalists")
                    .get_or_insert_with(|| self.world.has_open_job(&self.world.teams[team]));
            self.world.agents[i].tally.note(now, out_of_reach);
        }
    }

    fn area(&self) -> f64 {
        if self.free_cells == 0 {
            0.0
        } else {
            self.world.board.known_free() as f64 / self.free_cells as f64
        }
    }

    pub(super) fn outcome(&self, end: Tick) -> RunOutcome {
        let unit = TICKS_PER_UNIT as f64;
        let mut cost = 0.0;
        let agents: Vec<AgentOutcome> = self
            .world
            .agents
            .iter()
            .map(|a| {
                let weight = self.world.teams[a.team].spec.weight;
                cost += weight * a.distance;
                let idle = a.idle_ticks + a.idle_since.map_or(0, |s| end.saturating_sub(s));
                let decisions = a.tally.outcome(end, idle);
                AgentOutcome {
                    id: a.id,
                    team: a.role,
                    index: a.index,
                    distance: a.distance,
                    tasks: a.tasks,
                    hunted: a.hunted,
                    eta: (a.distance > 0.0).then(|| a.tasks as f64 / a.distance),
                    idle: idle as f64 / unit,
                    decisions: Some(decisions),
                }
            })
            .collect();
        let idle_time = if agents.is_empty() {
            0.0
        } else {
            agents.iter().map(|a| a.idle).sum::<f64>() / agents.len() as f64
        };
        RunOutcome {
            run: self.run,
            seed: self.seed,
            eta_total: (cost > 0.0).then(|| self.tasks_gathered as f64 / cost),
            cost_total: cost,
            tasks_gathered: self.tasks_gathered,
            tasks_detected: self.tasks_detected,
            area_explored: self.area(),
            area_series: self.area_series.clone(),
            gather_delay: (!self.gather_delays.is_empty()).then(|| {
                self.gather_delays.iter().sum::<Tick>() as f64
                    / self.gather_delays.len() as f64
                    / unit
            }),
            idle_time,
            events: self.events,
            end_time: end as f64 / unit,
            agents,
        }
    }
}
