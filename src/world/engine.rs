//! The stepping pipeline: runs one mission event by event (MODEL M1.5, M3, M5, M9).
//!
//! The pipeline holds no mission data of its own beyond the kernel's queue; it reads and
//! changes the [`World`], asks each agent's [`Strategy`] for decisions, and reports every
//! change through a [`Sink`]. Within one event (M9.1) it does the event's own work, then the
//! acting agent's decision, then the wakes of idle agents in agent order.

use std::collections::BTreeSet;
use std::sync::Arc;

use crate::kernel::{Fired, LaneId, Scheduler, Sink, Tick};
use crate::model::{
    time_to_ticks, CellIndex, DistanceKind, Grid, Point, Role, Scenario, Start, StrategySpec,
    TICKS_PER_UNIT,
};
use crate::rng::{self, RngExt, Stream, StreamRng};

use super::agents::{step_ticks, Agent, AgentId, Job, JobTarget, Team};
use super::board::{Board, Hold, HoldStatus, Known};
use super::cache::{MapKind, PathCache};
use super::decision::{Choice, DecisionCtx, Strategy};
use super::measures::{AgentOutcome, RunOutcome};
use super::negotiation::{nearest_first_tour, Economics, Phase, Protocol, Trade};
use super::paths::{self, length_le, SQRT2};
use super::sensing::Sensor;
use super::tasks::{TaskId, Tasks};
use super::trace::{Event, JobRef, Margin, Xy};
use super::World;

/// Keys of the kernel's keyed events.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Key {
    /// The agent's step in flight completes.
    Arrival(AgentId),
    /// The n-th detection (its tasks are kept in `Mission::detections`).
    Detection(u32),
    /// A negotiating hunter's next round (MODEL M8.4, M8.6).
    Round(AgentId),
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
    observed: Vec<CellIndex>,
    /// Check the world's invariants after every event (for tests; slow).
    checking: bool,
    /// The negotiation benchmark's protocol, when both teams negotiate (MODEL M8.4).
    negotiation: Option<Protocol>,
    /// Cells of the tasks placed by the scenario (`tasks { place … }`), in task order.
    placed: Vec<CellIndex>,
}

/// Runs run `run` of a scenario with the given strategies (one per agent, in agent order) and
/// returns its measures; every event goes to `sink`.
pub fn run_mission(
    scenario: &Scenario,
    run: u32,
    strategies: Vec<Box<dyn Strategy>>,
    sink: &mut dyn Sink<Event>,
) -> RunOutcome {
    let mut m = Mission::new(scenario, run, strategies);
    m.run(sink)
}

impl Mission {
    /// Prepares run `run` of `scenario`; agents and tasks are placed when it starts.
    pub fn new(scenario: &Scenario, run: u32, strategies: Vec<Box<dyn Strategy>>) -> Mission {
        let grid: Arc<Grid> = Arc::clone(&scenario.grid);
        let seed = rng::run_seed(scenario.seed, run as u64);
        let mut teams = Vec::new();
        let mut first = 0;
        for spec in scenario.teams() {
            let sensor = spec.role.senses().then(|| Sensor::new(spec.sensor));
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
            queues: vec![Vec::new(); agents_n],
            grid: Arc::clone(&grid),
        };
        let cache = PathCache::new(&grid, world.moves, world.metric, agents_n);
        Mission {
            rngs: (0..agents_n as u32)
                .map(|a| rng::stream(seed, Stream::Agent(a)))
                .collect(),
            task_rng: rng::stream(seed, Stream::Tasks),
            free_cells: grid.free_count(),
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
            negotiation: match (
                scenario.hunters.as_ref().map(|t| &t.strategy),
                scenario.gatherers.as_ref().map(|t| &t.strategy),
            ) {
                (Some(StrategySpec::Negotiation(h)), Some(StrategySpec::Negotiation(g))) => {
                    Some(Protocol::new(Economics::new(h, g), agents_n))
                }
                _ => None,
            },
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
    pub fn check_invariants(&self) -> Result<(), String> {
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
                // A negotiated task is held by its gatherer while it waits in the queue.
                let queued = w.queues[h.agent as usize].contains(&t.id);
                if !queued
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
    pub fn run_observed(
        &mut self,
        sink: &mut dyn Sink<Event>,
        mut observe: impl FnMut(&World),
    ) -> RunOutcome {
        self.start(sink);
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
                Fired::Keyed(Key::Round(h)) => {
                    self.round(h, sink);
                    self.wake_round(sink, None);
                }
                Fired::Lane(_, cell) => {
                    self.decay(cell as CellIndex, sink);
                    self.wake_round(sink, None);
                }
            }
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

    fn area(&self) -> f64 {
        if self.free_cells == 0 {
            0.0
        } else {
            self.world.board.known_free() as f64 / self.free_cells as f64
        }
    }

    // ----- time 0 (MODEL M9.2) -------------------------------------------------------------

    fn start(&mut self, sink: &mut dyn Sink<Event>) {
        let grid = Arc::clone(&self.world.grid);
        let mut start_rng = rng::stream(self.seed, Stream::Starts);
        let starts = place_agents(&grid, &self.world.teams, &self.placed, &mut start_rng);
        for (team_index, team) in self.world.teams.iter().enumerate() {
            for (k, a) in team.members().enumerate() {
                self.world.agents.push(Agent {
                    id: a,
                    role: team.role(),
                    team: team_index,
                    index: k as u32,
                    pos: starts[a as usize],
                    job: None,
                    in_flight: None,
                    flight: None,
                    trading: false,
                    idle_since: None,
                    idle_ticks: 0,
                    distance: 0.0,
                    steps: 0,
                    tasks: 0,
                    hunted: 0,
                });
            }
        }
        for a in &self.world.agents {
            sink.record(
                0,
                &Event::Place {
                    agent: a.id,
                    team: a.role,
                    cell: Xy::of(&grid, a.pos),
                },
            );
        }
        // M3.1: m tasks on distinct free cells that are no agent's start cell; the placed
        // ones first, as written, then the rest drawn from the tasks stream.
        for &cell in &self.placed {
            let id = self.world.tasks.place(cell, 0);
            sink.record(
                0,
                &Event::Task {
                    task: id,
                    cell: Xy::of(&grid, cell),
                },
            );
        }
        let mut candidates: Vec<CellIndex> = (0..grid.len() as CellIndex)
            .filter(|&c| grid.is_free(c) && !starts.contains(&c) && !self.placed.contains(&c))
            .collect();
        let drawn = (self.world.task_count as usize).saturating_sub(self.placed.len());
        let m = drawn.min(candidates.len());
        for i in 0..m {
            let j = self.task_rng.random_range(i..candidates.len());
            candidates.swap(i, j);
            let cell = candidates[i];
            let id = self.world.tasks.place(cell, 0);
            sink.record(
                0,
                &Event::Task {
                    task: id,
                    cell: Xy::of(&grid, cell),
                },
            );
        }
        let ids: Vec<AgentId> = self.world.agents.iter().map(|a| a.id).collect();
        let mut saw = vec![false; ids.len()];
        for &a in &ids {
            if self.world.team_of(a).sensor.is_some() {
                saw[a as usize] = self.sense(a, sink);
            }
        }
        for &a in &ids {
            if saw[a as usize] && self.negotiates(a) {
                self.stop_to_trade(a, sink);
                continue;
            }
            self.decide(a, sink);
            self.advance(a, sink);
        }
        // Nobody was idle before time 0: the first decisions need no wake round.
        self.wake_hunters = false;
        self.wake_gatherers = false;
    }

    // ----- events ----------------------------------------------------------------------------

    fn arrival(&mut self, a: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let agent = &mut self.world.agents[a as usize];
        let step = agent
            .in_flight
            .take()
            .expect("an arrival has a step in flight");
        agent.pos = step.to;
        agent.distance += step.length();
        agent.steps += 1;
        sink.record(
            now,
            &Event::Arrive {
                agent: a,
                cell: self.xy(step.to),
            },
        );
        let saw_tasks = self.world.team_of(a).sensor.is_some() && self.sense(a, sink);
        if saw_tasks && self.negotiates(a) {
            // M8.6: a hunter stops when its own sensing sees new tasks, and releases its job.
            self.stop_to_trade(a, sink);
            return;
        }
        if self.negotiation.is_some() && self.world.agents[a as usize].role == Role::Gatherers {
            self.scan(a, sink);
        }
        self.check_job(a, sink);
        let agent = &self.world.agents[a as usize];
        let flying = agent.flight.is_some_and(|(_, _, left)| left > 0);
        if agent.job.is_none() && !flying {
            self.decide(a, sink);
        }
        self.advance(a, sink);
    }

    /// MODEL M9.8: lost, then done, then a pending job within R_c becomes locked.
    fn check_job(&mut self, a: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let Some(job) = self.world.agents[a as usize].job else {
            return;
        };
        let holder = self.hold_of(job.target);
        let job_ref = self.job_ref(job.target);
        if holder.is_none_or(|h| h.agent != a) {
            self.world.agents[a as usize].job = None;
            self.cache.drop_plan(a);
            sink.record(
                now,
                &Event::Lost {
                    agent: a,
                    job: job_ref,
                },
            );
            return;
        }
        match job.target {
            JobTarget::Frontier(f) => {
                if !self.world.board.is_frontier(f) {
                    self.world.board.set_hold(f, None);
                    self.world.agents[a as usize].job = None;
                    self.cache.drop_plan(a);
                    sink.record(
                        now,
                        &Event::Done {
                            agent: a,
                            job: job_ref,
                        },
                    );
                    return;
                }
            }
            JobTarget::Task(t) => {
                if self.world.agents[a as usize].pos == self.world.tasks.get(t).cell {
                    self.gather(a, t, sink);
                    return;
                }
            }
        }
        if job.status == HoldStatus::Pending {
            let rc = self.world.team_of(a).spec.margins.certain;
            let d = self.job_distance(a, job, rc);
            if length_le(d, rc) {
                self.set_hold(
                    job.target,
                    Some(Hold {
                        agent: a,
                        status: HoldStatus::Locked,
                    }),
                );
                if let Some(j) = self.world.agents[a as usize].job.as_mut() {
                    j.status = HoldStatus::Locked;
                }
                sink.record(
                    now,
                    &Event::Lock {
                        agent: a,
                        job: job_ref,
                    },
                );
            }
        }
    }

    /// The distance from an agent to its job as decisions measure it (MODEL M4.1).
    fn job_distance(&mut self, a: AgentId, job: Job, limit: f64) -> f64 {
        let maps = self.world.maps();
        let pos = self.world.agents[a as usize].pos;
        let kind = match job.target {
            JobTarget::Frontier(_) => MapKind::Board,
            JobTarget::Task(_) => self.world.task_map(a),
        };
        if self.world.metric == DistanceKind::Path && kind == self.world.path_map(a, job.target) {
            // The path field the agent steps by is a search from its job on the same map: it
            // holds this distance already (and is needed for the next step anyway).
            return self
                .cache
                .plan_field(&maps, kind, a, job.cell, pos)
                .distance_or_inf(pos);
        }
        self.cache
            .agent_distance(&maps, kind, a, pos, job.cell, limit)
    }

    fn hold_of(&self, target: JobTarget) -> Option<Hold> {
        match target {
            JobTarget::Frontier(f) => self.world.board.hold(f),
            JobTarget::Task(t) => {
                let task = self.world.tasks.get(t);
                if task.is_live() {
                    task.hold
                } else {
                    None
                }
            }
        }
    }

    fn set_hold(&mut self, target: JobTarget, hold: Option<Hold>) {
        match target {
            JobTarget::Frontier(f) => self.world.board.set_hold(f, hold),
            JobTarget::Task(t) => self.world.tasks.get_mut(t).hold = hold,
        }
    }

    fn detection(&mut self, id: u32, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let (hunter, tasks) = std::mem::take(&mut self.detections[id as usize]);
        if self.negotiation.is_some() {
            self.negotiate_detection(hunter, tasks, sink);
            return;
        }
        let mut shown = Vec::new();
        for t in tasks {
            if self.world.tasks.get(t).is_live() && self.world.tasks.get(t).detected_at.is_none() {
                self.world.tasks.detect(t, now);
                shown.push(t);
            }
        }
        if shown.is_empty() {
            return;
        }
        let h = &mut self.world.agents[hunter as usize];
        h.hunted += shown.len() as u32;
        if h.role == Role::Hunters {
            h.tasks += shown.len() as u32;
        }
        self.tasks_detected += shown.len() as u32;
        sink.record(
            now,
            &Event::Detect {
                hunter,
                tasks: shown,
            },
        );
        self.wake_gatherers = true;
    }

    fn decay(&mut self, cell: CellIndex, sink: &mut dyn Sink<Event>) {
        if self.world.board.known(cell) == Known::Unknown {
            return;
        }
        let change = self.world.board.set_known(cell, Known::Unknown);
        sink.record(
            self.world.now,
            &Event::Decay {
                cell: self.xy(cell),
            },
        );
        if change.new_frontiers > 0 {
            self.wake_hunters = true;
        }
    }

    // ----- sensing, gathering, spawning ------------------------------------------------------

    /// MODEL M2.4, M9.3: observe the disc in cell-index order; tasks seen for the first time
    /// are detected together in one detection event at the current tick.
    fn sense(&mut self, a: AgentId, _sink: &mut dyn Sink<Event>) -> bool {
        let now = self.world.now;
        let pos = self.world.agents[a as usize].pos;
        let mut observed = std::mem::take(&mut self.observed);
        observed.clear();
        let team = self.world.agents[a as usize].team;
        self.world.teams[team]
            .sensor
            .as_ref()
            .expect("sensing agent")
            .observe(&self.world.grid, pos, &mut observed);
        let mut seen = Vec::new();
        for &q in &observed {
            self.observe_cell(q, now);
            if let Some(t) = self.world.tasks.at(q) {
                // M8.6: a hunter ignores the tasks it abandoned.
                let ignored = self.negotiation.as_ref().is_some_and(|n| n.ignores(a, t));
                let task = self.world.tasks.get_mut(t);
                if task.seen_by.is_none() && !ignored {
                    task.seen_by = Some(a);
                    seen.push(t);
                }
            }
        }
        self.observed = observed;
        if seen.is_empty() {
            return false;
        }
        let id = self.detections.len() as u32;
        self.detections.push((a, seen));
        self.sched
            .schedule(Key::Detection(id), now)
            .expect("a detection is scheduled now");
        true
    }

    /// A cell takes its true state and last-seen time `now` (M2.4), with a new decay (M3.5).
    fn observe_cell(&mut self, q: CellIndex, now: Tick) {
        let truth = if self.world.grid.is_free(q) {
            Known::Free
        } else {
            Known::Obstacle
        };
        self.world.board.touch(q, now);
        let change = self.world.board.set_known(q, truth);
        if change.new_frontiers > 0 {
            self.wake_hunters = true;
        }
        if let (Some(d), Some(lane)) = (self.world.decay, self.decay_lane) {
            self.sched
                .schedule_lane(lane, q as usize, now + d)
                .expect("decays are scheduled in time order");
        }
    }

    /// MODEL M3.3, M3.4: the gatherer is credited, the task leaves, a new one is placed.
    fn gather(&mut self, a: AgentId, t: TaskId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let detected_at = self.world.tasks.get(t).detected_at.unwrap_or(now);
        self.world.tasks.gather(t, now);
        self.gather_delays.push(now - detected_at);
        self.tasks_gathered += 1;
        let agent = &mut self.world.agents[a as usize];
        agent.tasks += 1;
        if agent.job.is_some_and(|j| j.target == JobTarget::Task(t)) {
            agent.job = None;
        }
        self.cache.drop_plan(a);
        sink.record(now, &Event::Gather { agent: a, task: t });
        if self.world.respawn {
            self.respawn(sink);
        }
        if self.negotiation.is_some() {
            self.world.queues[a as usize].retain(|&q| q != t);
            // A gatherer whose queue has room again is free (M8.6).
            self.scan(a, sink);
        }
    }

    /// A new task uniformly on a free cell that is unknown on the board and holds no task
    /// and no agent; any free cell without task or agent if none is unknown; none if neither.
    fn respawn(&mut self, sink: &mut dyn Sink<Event>) {
        let grid = &self.world.grid;
        let mut occupied: Vec<CellIndex> = self.world.agents.iter().map(|a| a.pos).collect();
        occupied.sort_unstable();
        // Agents are few: test them last, on the cells that pass the cheap tests.
        let allowed = |c: CellIndex| {
            grid.is_free(c)
                && self.world.tasks.at(c).is_none()
                && occupied.binary_search(&c).is_err()
        };
        let unknown: Vec<CellIndex> = (0..grid.len() as CellIndex)
            .filter(|&c| self.world.board.known(c) == Known::Unknown && allowed(c))
            .collect();
        let pool = if unknown.is_empty() {
            (0..grid.len() as CellIndex)
                .filter(|&c| allowed(c))
                .collect()
        } else {
            unknown
        };
        if pool.is_empty() {
            return;
        }
        let cell = pool[self.task_rng.random_range(0..pool.len())];
        let id = self.world.tasks.place(cell, self.world.now);
        sink.record(
            self.world.now,
            &Event::Spawn {
                task: id,
                cell: self.xy(cell),
            },
        );
    }

    // ----- decisions and steps ---------------------------------------------------------------

    /// MODEL M4.7 / M5.1 for an agent without a job.
    fn decide(&mut self, a: AgentId, sink: &mut dyn Sink<Event>) {
        debug_assert!(self.world.agents[a as usize].job.is_none());
        // M4.6: a gatherer standing on a selectable task gathers it without a decision.
        if self.world.team_of(a).gathers() {
            let pos = self.world.agents[a as usize].pos;
            if let Some(t) = self.world.tasks.at(pos) {
                let task = self.world.tasks.get(t);
                let free = task
                    .hold
                    .is_none_or(|h| h.agent == a || h.status == HoldStatus::Pending);
                // Negotiating gatherers gather only the tasks they agreed to (M8.4).
                let agreed =
                    self.negotiation.is_none() || self.world.queues[a as usize].contains(&t);
                if task.is_detected() && free && agreed {
                    self.gather(a, t, sink);
                }
            }
        }
        if self.strategies[a as usize].walks() {
            self.draw_flight(a, sink);
            return;
        }
        let detail = sink.wants_detail();
        let (choice, candidates) = {
            let mut ctx = DecisionCtx::new(
                &self.world,
                &mut self.cache,
                a,
                &mut self.rngs[a as usize],
                detail,
            );
            let choice = self.strategies[a as usize].choose(&mut ctx);
            (choice, ctx.take_candidates())
        };
        match choice {
            Some(choice) => self.take_job(a, choice, candidates, sink),
            None => self.go_idle(a, sink),
        }
    }

    /// Agent `a` has nothing to do: it waits, counting idle time from now if it was not idle
    /// already, until a board change wakes it.
    fn go_idle(&mut self, a: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        self.world.agents[a as usize].idle_since.get_or_insert(now);
        sink.record(now, &Event::Idle { agent: a });
    }

    /// M9.6: whether a step from `pos` meets an obstacle the agent did not know of, in the next
    /// cell or, for a diagonal, the two cells it passes. Each such cell is observed and
    /// recorded as a bump.
    fn bumps(
        &mut self,
        a: AgentId,
        pos: CellIndex,
        step: paths::Step,
        sink: &mut dyn Sink<Event>,
    ) -> bool {
        let now = self.world.now;
        let mut bumped = false;
        for c in step_cells(&self.world.grid, pos, step.to, step.diagonal) {
            if !self.world.grid.is_free(c) {
                self.observe_cell(c, now);
                sink.record(
                    now,
                    &Event::Bump {
                        agent: a,
                        cell: self.xy(c),
                    },
                );
                bumped = true;
            }
        }
        bumped
    }

    /// A random walker's next flight (MODEL M8.2), or idleness if its rule has none.
    fn draw_flight(&mut self, a: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let flight = {
            let mut ctx = DecisionCtx::new(
                &self.world,
                &mut self.cache,
                a,
                &mut self.rngs[a as usize],
                false,
            );
            self.strategies[a as usize].flight(&mut ctx)
        };
        let agent = &mut self.world.agents[a as usize];
        match flight {
            Some(f) => {
                agent.flight = Some((f.dx, f.dy, f.steps));
                if let Some(since) = agent.idle_since.take() {
                    agent.idle_ticks += now - since;
                }
                sink.record(
                    now,
                    &Event::Flight {
                        agent: a,
                        dx: f.dx,
                        dy: f.dy,
                        steps: f.steps,
                    },
                );
            }
            None => {
                agent.flight = None;
                self.go_idle(a, sink);
            }
        }
    }

    /// The next step of a random walker's flight (MODEL M8.2, M8.6): a step off the grid or
    /// into an obstacle of its planning map ends the flight, and so does a bump (which marks
    /// the obstacle); a new flight is drawn at once. A walker boxed in on every side is idle
    /// after a bounded number of draws, until the board changes.
    fn advance_walker(&mut self, a: AgentId, sink: &mut dyn Sink<Event>) {
        const MAX_DRAWS: u32 = 64;
        let now = self.world.now;
        let kind = self.world.frontier_path_map(a);
        let mut draws = 0;
        loop {
            let Some((dx, dy, left)) = self.world.agents[a as usize].flight else {
                return;
            };
            let pos = self.world.agents[a as usize].pos;
            let step = (left > 0)
                .then(|| self.walk_step(kind, pos, dx, dy))
                .flatten();
            let Some(step) = step else {
                // The flight is over or blocked: draw the next one now.
                self.world.agents[a as usize].flight = None;
                draws += 1;
                if draws > MAX_DRAWS {
                    return self.go_idle(a, sink);
                }
                self.draw_flight(a, sink);
                continue;
            };
            if self.bumps(a, pos, step, sink) {
                self.world.agents[a as usize].flight = Some((dx, dy, 0));
                continue;
            }
            let ticks = self.world.team_of(a).ticks(step);
            let agent = &mut self.world.agents[a as usize];
            agent.in_flight = Some(step);
            agent.flight = Some((dx, dy, left - 1));
            self.sched
                .schedule(Key::Arrival(a), now + ticks)
                .expect("arrivals are in the future");
            return;
        }
    }

    /// The step from `pos` in direction `(dx, dy)` if the planning map allows it (on the grid,
    /// not an obstacle, and for a diagonal both cells it passes open).
    fn walk_step(&self, kind: MapKind, pos: CellIndex, dx: i32, dy: i32) -> Option<paths::Step> {
        let (w, h) = (
            self.world.grid.width() as i64,
            self.world.grid.height() as i64,
        );
        let (x, y) = ((pos % w as u32) as i64, (pos / w as u32) as i64);
        let (nx, ny) = (x + dx as i64, y + dy as i64);
        if nx < 0 || ny < 0 || nx >= w || ny >= h {
            return None;
        }
        let maps = self.world.maps();
        let cell = |cx: i64, cy: i64| (cy * w + cx) as CellIndex;
        let to = cell(nx, ny);
        let diagonal = dx != 0 && dy != 0;
        let open = maps.passable(kind, to)
            && (!diagonal
                || (maps.passable(kind, cell(nx, y)) && maps.passable(kind, cell(x, ny))));
        open.then_some(paths::Step { to, diagonal })
    }

    fn take_job(
        &mut self,
        a: AgentId,
        choice: Choice,
        candidates: Option<Vec<super::trace::Candidate>>,
        sink: &mut dyn Sink<Event>,
    ) {
        let now = self.world.now;
        let status = match choice.margin {
            Margin::Cpm => HoldStatus::Locked,
            Margin::Upm => HoldStatus::Pending,
        };
        let cell = match choice.job {
            JobTarget::Frontier(c) => c,
            JobTarget::Task(t) => self.world.tasks.get(t).cell,
        };
        let before = self.hold_of(choice.job);
        let took_from = before.filter(|h| h.agent != a).map(|h| h.agent);
        self.set_hold(choice.job, Some(Hold { agent: a, status }));
        let agent = &mut self.world.agents[a as usize];
        agent.job = Some(Job {
            target: choice.job,
            cell,
            status,
        });
        if let Some(since) = agent.idle_since.take() {
            agent.idle_ticks += now - since;
        }
        self.cache.drop_plan(a);
        sink.record(
            now,
            &Event::Decide {
                agent: a,
                job: self.job_ref(choice.job),
                margin: choice.margin,
                distance: choice.distance,
                gain: choice.gain,
                took_from,
                candidates,
            },
        );
    }

    /// Plans the next step towards the agent's job and schedules its arrival (M5.1, M9.5,
    /// M9.6); releases jobs without a path (M5.5).
    fn advance(&mut self, a: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        // Each bump marks a new obstacle, and a released job has no path and so is not
        // selectable again (M9.10): this ends. The bound only guards against a bug.
        if self.world.agents[a as usize].job.is_none()
            && self.world.agents[a as usize].flight.is_some()
        {
            return self.advance_walker(a, sink);
        }
        let mut releases = 0;
        loop {
            let Some(job) = self.world.agents[a as usize].job else {
                return;
            };
            let kind = self.world.path_map(a, job.target);
            let pos = self.world.agents[a as usize].pos;
            let maps = self.world.maps();
            // A job on a cell that cannot be entered (M5.4) has no path, wherever the agent is:
            // e.g. a frontier the agent's own bump has just marked as an obstacle.
            let step = if maps.passable(kind, job.cell) {
                let field = self.cache.plan_field(&maps, kind, a, job.cell, pos);
                match kind {
                    MapKind::Board => paths::next_step(&self.world.board, field, pos),
                    MapKind::True => paths::next_step(self.world.grid.as_ref(), field, pos),
                }
            } else {
                None
            };
            let Some(step) = step else {
                // M5.5: no path (or, impossibly, already there): release and decide anew.
                self.set_hold(job.target, None);
                self.world.agents[a as usize].job = None;
                self.cache.drop_plan(a);
                sink.record(
                    now,
                    &Event::Release {
                        agent: a,
                        job: self.job_ref(job.target),
                    },
                );
                match job.target {
                    JobTarget::Frontier(_) => self.wake_hunters = true,
                    JobTarget::Task(_) => self.wake_gatherers = true,
                }
                releases += 1;
                if releases > 64 {
                    debug_assert!(false, "agent {a} keeps choosing jobs without a path");
                    return self.go_idle(a, sink);
                }
                self.decide(a, sink);
                continue;
            };
            // M9.6: check the next cell and, for a diagonal, the two cells it passes.
            if self.bumps(a, pos, step, sink) {
                continue;
            }
            let ticks = self.world.team_of(a).ticks(step);
            self.world.agents[a as usize].in_flight = Some(step);
            self.sched
                .schedule(Key::Arrival(a), now + ticks)
                .expect("arrivals are in the future");
            return;
        }
    }

    /// MODEL M5.7, M9.1: idle agents of the teams whose jobs the board gained, in agent order;
    /// a woken hunter senses (which may wake others, never itself), then every woken agent
    /// decides once. The acting agent of an arrival has just decided after the event's
    /// changes, so it is not woken by them.
    fn wake_round(&mut self, sink: &mut dyn Sink<Event>, acting: Option<AgentId>) {
        let mut pending = BTreeSet::new();
        self.collect_wakes(&mut pending, acting);
        while let Some(a) = pending.pop_first() {
            if !self.world.agents[a as usize].is_idle() {
                continue;
            }
            sink.record(self.world.now, &Event::Wake { agent: a });
            if self.world.team_of(a).sensor.is_some() && self.sense(a, sink) && self.negotiates(a) {
                self.stop_to_trade(a, sink);
                continue;
            }
            self.decide(a, sink);
            self.advance(a, sink);
            self.collect_wakes(&mut pending, Some(a));
        }
    }

    fn collect_wakes(&mut self, pending: &mut BTreeSet<AgentId>, except: Option<AgentId>) {
        let (hunters, gatherers) = (self.wake_hunters, self.wake_gatherers);
        self.wake_hunters = false;
        self.wake_gatherers = false;
        if !hunters && !gatherers {
            return;
        }
        for agent in &self.world.agents {
            let team = &self.world.teams[agent.team];
            let woken = (hunters && team.hunts()) || (gatherers && team.gathers());
            if woken && agent.is_idle() && Some(agent.id) != except {
                pending.insert(agent.id);
            }
        }
    }

    // ----- the negotiation benchmark (MODEL M8.4, M8.6) --------------------------------------

    /// Whether agent `a` is a hunter of a negotiating mission.
    fn negotiates(&self, a: AgentId) -> bool {
        self.negotiation.is_some() && self.world.agents[a as usize].role == Role::Hunters
    }

    /// The hunter stops where it is and releases its job; its detection event posts the tasks.
    /// A job another hunter has taken over since (M4.4) is lost, not released: its hold is the
    /// other hunter's now, and clearing it would let a third take a locked job.
    fn stop_to_trade(&mut self, h: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        if let Some(job) = self.world.agents[h as usize].job.take() {
            self.cache.drop_plan(h);
            let job_ref = self.job_ref(job.target);
            if self.hold_of(job.target).is_some_and(|hold| hold.agent == h) {
                self.set_hold(job.target, None);
                sink.record(
                    now,
                    &Event::Release {
                        agent: h,
                        job: job_ref,
                    },
                );
                self.wake_hunters = true;
            } else {
                sink.record(
                    now,
                    &Event::Lost {
                        agent: h,
                        job: job_ref,
                    },
                );
            }
        }
        self.world.agents[h as usize].flight = None;
        self.world.agents[h as usize].trading = true;
        sink.record(now, &Event::Stop { agent: h });
    }

    /// The tasks a hunter's sensing saw together join its backlog with their shared c_h.
    fn negotiate_detection(&mut self, h: AgentId, tasks: Vec<TaskId>, sink: &mut dyn Sink<Event>) {
        let travelled = self.world.agents[h as usize].distance;
        let n = self.negotiation.as_mut().expect("negotiating");
        let c_h = travelled - n.detected_at_distance[h as usize];
        n.detected_at_distance[h as usize] = travelled;
        for t in tasks {
            if self.world.tasks.get(t).is_live() && self.world.tasks.get(t).seen_by == Some(h) {
                n.backlog[h as usize].push_back((t, c_h));
            }
        }
        if n.trades[h as usize].is_none() {
            self.post_next(h, sink);
        }
    }

    /// Posts the hunter's next task (credited when posted), or lets it explore on.
    fn post_next(&mut self, h: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        loop {
            let n = self.negotiation.as_mut().expect("negotiating");
            let Some((t, c_h)) = n.backlog[h as usize].pop_front() else {
                // Nothing left to trade: explore on (M8.4).
                self.world.agents[h as usize].trading = false;
                self.decide(h, sink);
                self.advance(h, sink);
                return;
            };
            if !self.world.tasks.get(t).is_live() {
                continue;
            }
            let Some(prices) = n.economics.prices(c_h) else {
                // Not even the whole income pays for the way here: abandoned unposted.
                n.ignored[h as usize].push(t);
                self.world.tasks.get_mut(t).seen_by = None;
                sink.record(now, &Event::Abandon { hunter: h, task: t });
                continue;
            };
            n.trades[h as usize] = Some(Trade {
                task: t,
                prices,
                c_h,
                phase: Phase::Waiting { pause: false },
                waited: 0,
                last_round: now,
            });
            n.posted.push((t, h));
            let agent = &mut self.world.agents[h as usize];
            agent.tasks += 1;
            agent.hunted += 1;
            self.tasks_detected += 1;
            self.world.tasks.get_mut(t).detected_at = Some(now);
            sink.record(
                now,
                &Event::Post {
                    hunter: h,
                    task: t,
                    prices,
                },
            );
            self.sched
                .schedule(Key::Round(h), now + TICKS_PER_UNIT)
                .expect("rounds are in the future");
            self.scan_all(sink);
            return;
        }
    }

    /// One round of a hunter's trade (M8.6): the waiting limit first, then a bargain or an
    /// auction with the gatherers ready for the task.
    fn round(&mut self, h: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let n = self.negotiation.as_mut().expect("negotiating");
        let Some(trade) = n.trades[h as usize].as_mut() else {
            return;
        };
        let task = trade.task;
        match trade.phase {
            Phase::Waiting { pause } => {
                trade.waited += now - trade.last_round;
                trade.last_round = now;
                if trade.waited > n.economics.wait {
                    self.abandon(h, sink);
                    return;
                }
                let ready: Vec<AgentId> = if pause {
                    Vec::new()
                } else {
                    (0..n.ready.len() as AgentId)
                        .filter(|&g| n.ready[g as usize] == Some(task) && !n.in_trade[g as usize])
                        .collect()
                };
                trade.phase = Phase::Waiting { pause: false };
                match ready.len() {
                    0 => {}
                    1 => {
                        let g = ready[0];
                        trade.phase = Phase::Bargaining {
                            gatherer: g,
                            offer: 0,
                        };
                        n.in_trade[g as usize] = true;
                        n.ready[g as usize] = None;
                        self.offer(h, sink);
                        return;
                    }
                    _ => {
                        self.auction(h, ready, sink);
                        return;
                    }
                }
            }
            Phase::Bargaining { .. } => {
                trade.last_round = now;
                self.offer(h, sink);
                return;
            }
        }
        self.sched
            .schedule(Key::Round(h), now + TICKS_PER_UNIT)
            .expect("rounds are in the future");
    }

    /// The next offer of a bargain; after three refusals the hunter waits again.
    fn offer(&mut self, h: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let n = self.negotiation.as_ref().expect("negotiating");
        let trade = n.trades[h as usize].clone().expect("a trade");
        let Phase::Bargaining {
            gatherer: g,
            offer: k,
        } = trade.phase
        else {
            unreachable!("offers are made while bargaining")
        };
        let share = n.economics.offer(&trade.prices, k);
        sink.record(
            now,
            &Event::Offer {
                hunter: h,
                gatherer: g,
                task: trade.task,
                share,
            },
        );
        let d = self.tour(g, Some(trade.task));
        let n = self.negotiation.as_mut().expect("negotiating");
        if n.economics.gatherer_profits(share, d) {
            sink.record(
                now,
                &Event::Accept {
                    gatherer: g,
                    task: trade.task,
                    share,
                },
            );
            self.agree(h, g, sink);
            return;
        }
        sink.record(
            now,
            &Event::Refuse {
                gatherer: g,
                task: trade.task,
            },
        );
        let tr = n.trades[h as usize].as_mut().expect("a trade");
        if k + 1 < 3 {
            tr.phase = Phase::Bargaining {
                gatherer: g,
                offer: k + 1,
            };
        } else {
            tr.phase = Phase::Waiting { pause: true };
            n.in_trade[g as usize] = false;
            self.scan_all(sink);
        }
        self.sched
            .schedule(Key::Round(h), now + TICKS_PER_UNIT)
            .expect("rounds are in the future");
    }

    /// An auction among several ready gatherers, settled in this round (M8.6).
    fn auction(&mut self, h: AgentId, ready: Vec<AgentId>, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let trade = self.negotiation.as_ref().expect("negotiating").trades[h as usize]
            .clone()
            .expect("a trade");
        let mut bids: Vec<(AgentId, f64)> = Vec::new();
        for g in ready {
            let d = self.tour(g, Some(trade.task));
            let n = self.negotiation.as_ref().expect("negotiating");
            if let Some(bid) = n.economics.bid(d) {
                sink.record(
                    now,
                    &Event::Bid {
                        gatherer: g,
                        task: trade.task,
                        bid,
                    },
                );
                bids.push((g, bid));
            }
        }
        let best = bids.iter().map(|b| b.1).fold(f64::NEG_INFINITY, f64::max);
        let tied: Vec<AgentId> = bids.iter().filter(|b| b.1 == best).map(|b| b.0).collect();
        let n = self.negotiation.as_mut().expect("negotiating");
        let winner = match tied.len() {
            0 => None,
            1 => Some(tied[0]),
            // Ties at random, from the hunter's own stream (M7.1).
            k => Some(tied[self.rngs[h as usize].random_range(0..k)]),
        };
        match winner {
            Some(g) if n.economics.hunter_takes(best, trade.c_h) => {
                sink.record(
                    now,
                    &Event::Award {
                        hunter: h,
                        gatherer: g,
                        task: trade.task,
                        bid: best,
                    },
                );
                self.agree(h, g, sink);
            }
            _ => {
                n.trades[h as usize].as_mut().expect("a trade").phase =
                    Phase::Waiting { pause: true };
                self.scan_all(sink);
                self.sched
                    .schedule(Key::Round(h), now + TICKS_PER_UNIT)
                    .expect("rounds are in the future");
            }
        }
    }

    /// An agreement: the task joins the gatherer's queue, and the hunter moves on.
    fn agree(&mut self, h: AgentId, g: AgentId, sink: &mut dyn Sink<Event>) {
        let n = self.negotiation.as_mut().expect("negotiating");
        let trade = n.trades[h as usize].take().expect("a trade");
        n.posted.retain(|&(t, _)| t != trade.task);
        n.in_trade[g as usize] = false;
        for r in n.ready.iter_mut() {
            if *r == Some(trade.task) {
                *r = None;
            }
        }
        self.world.queues[g as usize].push(trade.task);
        self.world.tasks.get_mut(trade.task).hold = Some(Hold {
            agent: g,
            status: HoldStatus::Locked,
        });
        if self.world.agents[g as usize].is_idle() {
            self.decide(g, sink);
            self.advance(g, sink);
        }
        self.scan_all(sink);
        self.sched.cancel(&Key::Round(h));
        self.post_next(h, sink);
    }

    /// The hunter gives the task up after waiting too long: it loses the credit, the task is
    /// undetected again for the others, and this hunter ignores it from now on (M8.6).
    fn abandon(&mut self, h: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let n = self.negotiation.as_mut().expect("negotiating");
        let trade = n.trades[h as usize].take().expect("a trade");
        n.posted.retain(|&(t, _)| t != trade.task);
        n.ignored[h as usize].push(trade.task);
        for r in n.ready.iter_mut() {
            if *r == Some(trade.task) {
                *r = None;
            }
        }
        let task = self.world.tasks.get_mut(trade.task);
        task.seen_by = None;
        task.detected_at = None;
        let agent = &mut self.world.agents[h as usize];
        agent.tasks -= 1;
        agent.hunted -= 1;
        self.tasks_detected -= 1;
        sink.record(
            now,
            &Event::Abandon {
                hunter: h,
                task: trade.task,
            },
        );
        self.scan_all(sink);
        self.post_next(h, sink);
    }

    /// Every free gatherer scans the posted tasks.
    fn scan_all(&mut self, sink: &mut dyn Sink<Event>) {
        let gatherers: Vec<AgentId> = self
            .world
            .agents
            .iter()
            .filter(|a| a.role == Role::Gatherers)
            .map(|a| a.id)
            .collect();
        for g in gatherers {
            self.scan(g, sink);
        }
    }

    /// A free gatherer (no trade in progress, queue not full) signals readiness for the first
    /// waiting task, oldest first, that keeps its queue profitable (M8.4).
    fn scan(&mut self, g: AgentId, sink: &mut dyn Sink<Event>) {
        let n = self.negotiation.as_ref().expect("negotiating");
        if n.in_trade[g as usize] || self.world.queues[g as usize].len() >= n.economics.queue {
            self.negotiation.as_mut().expect("negotiating").ready[g as usize] = None;
            return;
        }
        let waiting: Vec<TaskId> = n
            .posted
            .iter()
            .map(|&(t, _)| t)
            .filter(|&t| n.waiting(t))
            .collect();
        let mut choice = None;
        for t in waiting {
            let d = self.tour(g, Some(t));
            if self
                .negotiation
                .as_ref()
                .expect("negotiating")
                .economics
                .ready(d)
            {
                choice = Some(t);
                break;
            }
        }
        let n = self.negotiation.as_mut().expect("negotiating");
        if n.ready[g as usize] != choice {
            n.ready[g as usize] = choice;
            if let Some(t) = choice {
                sink.record(
                    self.world.now,
                    &Event::Ready {
                        gatherer: g,
                        task: t,
                    },
                );
            }
        }
    }

    /// The length of gatherer `g`'s tour over its queue (and `extra`), nearest first, on its
    /// task map.
    fn tour(&mut self, g: AgentId, extra: Option<TaskId>) -> f64 {
        let kind = self.world.task_map(g);
        let from = self.world.agents[g as usize].pos;
        let mut stops: Vec<CellIndex> = self.world.queues[g as usize]
            .iter()
            .map(|&t| self.world.tasks.get(t).cell)
            .collect();
        stops.extend(extra.map(|t| self.world.tasks.get(t).cell));
        let maps = self.world.maps();
        let cache = &mut self.cache;
        nearest_first_tour(from, &stops, |a, b| cache.distance(&maps, kind, a, b))
    }

    fn outcome(&self, end: Tick) -> RunOutcome {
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
                AgentOutcome {
                    id: a.id,
                    team: a.role,
                    index: a.index,
                    distance: a.distance,
                    tasks: a.tasks,
                    hunted: a.hunted,
                    eta: (a.distance > 0.0).then(|| a.tasks as f64 / a.distance),
                    idle: idle as f64 / unit,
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

/// The cells a step checks for obstacles (M9.6): the cell entered, and for a diagonal the two
/// orthogonal cells it passes.
fn step_cells(grid: &Grid, from: CellIndex, to: CellIndex, diagonal: bool) -> Vec<CellIndex> {
    if !diagonal {
        return vec![to];
    }
    let w = grid.width();
    let (fx, fy) = (from % w, from / w);
    let (tx, ty) = (to % w, to / w);
    vec![fy * w + tx, ty * w + fx, to]
}

/// MODEL M3.1, M9.2: fixed starts as given; `border` and `random` starts distinct across all
/// teams and from fixed starts, drawn in agent order from the starts stream.
/// Cells in `reserved` (placed tasks) are never drawn.
fn place_agents(
    grid: &Grid,
    teams: &[Team],
    reserved: &[CellIndex],
    rng: &mut StreamRng,
) -> Vec<CellIndex> {
    let total: u32 = teams.iter().map(|t| t.count).sum();
    let mut starts = vec![CellIndex::MAX; total as usize];
    let mut used: BTreeSet<CellIndex> = reserved.iter().copied().collect();
    for team in teams {
        if let Start::Cells(cells) = &team.spec.start {
            for (k, a) in team.members().enumerate() {
                let p: Point = if cells.len() == 1 { cells[0] } else { cells[k] };
                let c = grid.index(p).expect("validated start cell");
                starts[a as usize] = c;
                used.insert(c);
            }
        }
    }
    let w = grid.width();
    let h = grid.height();
    let on_border = |c: CellIndex| {
        let (x, y) = (c % w, c / w);
        x == 0 || y == 0 || x == w - 1 || y == h - 1
    };
    for team in teams {
        let border = match team.spec.start {
            Start::Border => true,
            Start::Random => false,
            Start::Cells(_) => continue,
        };
        let mut pool: Vec<CellIndex> = (0..grid.len() as CellIndex)
            .filter(|&c| grid.is_free(c) && (!border || on_border(c)))
            .collect();
        for a in team.members() {
            pool.retain(|c| !used.contains(c));
            assert!(!pool.is_empty(), "validation ensures enough start cells");
            let c = pool[rng.random_range(0..pool.len())];
            starts[a as usize] = c;
            used.insert(c);
        }
    }
    starts
}
