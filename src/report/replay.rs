//! A mission recorded event by event, and its state rebuilt at any time: what `hgsim replay`
//! (an HTML page) and `hgsim render` (an SVG picture) both show, so that the two agree.
//!
//! The trace has no events for sensing (observations change the board silently), so the
//! recording watches the world itself: [`crate::world::Mission::run_observed`] shows it after
//! time 0 and after every kernel event, and each [`Step`] keeps what changed since the one
//! before (board cells, agents, tasks) together with the trace events of that kernel event. A
//! state is rebuilt by applying the steps in order ([`Recording::snapshot`]); the tests compare
//! it with the engine's own world at the same point. The mission itself is run by
//! [`crate::experiment::runner::run_watched`], as `hgsim run` runs it; this module only
//! records what it is shown.

use std::cell::RefCell;
use std::sync::Arc;

use crate::experiment::runner;
use crate::kernel::{Sink, Tick};
use crate::model::{CellIndex, Grid, Moves, Role, Scenario, TICKS_PER_UNIT};
use crate::report::budget::RecordBudget;
use crate::world::agents::{Agent, AgentId, Job};
use crate::world::board::Known;
use crate::world::tasks::{Task, TaskId};
use crate::world::trace::{Candidate, Event, JobRef, Margin};
use crate::world::{RunOutcome, World};

/// How many of a decision's candidates a recording keeps, the best first: enough to see why a
/// job won, without the hundreds of frontiers a wide uncertainty margin can hold.
pub(crate) const KEPT_CANDIDATES: usize = 8;

/// A team as a replay shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct TeamInfo {
    pub role: Role,
    pub strategy: String,
    /// ρ, the team's cost weight (MODEL M6.2).
    pub weight: f64,
    /// R_c and R_u (MODEL M4.2).
    pub certain: f64,
    pub uncertain: f64,
    pub first: AgentId,
    pub count: u32,
}

/// An agent's identity.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentInfo {
    pub id: AgentId,
    pub role: Role,
    /// Index of its team in [`Recording::teams`].
    pub team: usize,
    /// Number within its team, from 0.
    pub index: u32,
}

impl AgentInfo {
    /// A short label: the team's initial and the number within the team (`H0`, `G1`, `A2`),
    /// as the report's `hunters.0`, `gatherers.1` name them.
    pub fn label(&self) -> String {
        let letter = match self.role {
            Role::Hunters => 'H',
            Role::Gatherers => 'G',
            Role::Generalists => 'A',
        };
        format!("{letter}{}", self.index)
    }
}

/// What a replay shows of an agent at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AgentState {
    /// The last cell it arrived at (MODEL M9.7).
    pub pos: CellIndex,
    /// Travelled distance so far, in cells.
    pub distance: f64,
    /// γ so far: tasks hunted (hunters) or gathered (gatherers, generalists).
    pub tasks: u32,
    /// Tasks detected (generalists; equals `tasks` for hunters).
    pub hunted: u32,
    /// The job it holds; its status says the margin it was found in (locked: CPM, pending: UPM).
    pub job: Option<Job>,
}

impl AgentState {
    pub fn of(agent: &Agent) -> AgentState {
        AgentState {
            pos: agent.pos,
            distance: agent.distance,
            tasks: agent.tasks,
            hunted: agent.hunted,
            job: agent.job,
        }
    }

    /// η so far; absent while the agent has not moved (MODEL M6.1).
    pub fn eta(&self) -> Option<f64> {
        (self.distance > 0.0).then(|| self.tasks as f64 / self.distance)
    }
}

/// Where a task is in its life.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TaskStatus {
    /// In the world, not on the board.
    Undetected,
    /// On the board, a job for gatherers.
    Detected,
    /// Gathered: it has left the world.
    Gathered,
}

impl TaskStatus {
    pub fn of(task: &Task) -> TaskStatus {
        if task.gathered_at.is_some() {
            TaskStatus::Gathered
        } else if task.detected_at.is_some() {
            TaskStatus::Detected
        } else {
            TaskStatus::Undetected
        }
    }
}

/// A decision as a replay explains it (from a `Decide` or `Idle` trace event).
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    pub agent: AgentId,
    /// The job chosen; `None` when the agent found nothing to select and became idle.
    pub job: Option<JobRef>,
    pub margin: Option<Margin>,
    pub distance: f64,
    pub gain: f64,
    /// The agent it took the job over from (MODEL M4.4).
    pub took_from: Option<AgentId>,
    /// How many candidates the rule weighed.
    pub weighed: usize,
    /// The best of them, at most [`KEPT_CANDIDATES`]: the chosen job first, then the others by
    /// highest gain, smaller distance, smaller job index. (The rule treats gains within a
    /// relative 1e-12 as equal, M9.9, so the chosen one can trail another by a rounding.)
    pub best: Vec<Candidate>,
}

/// What one kernel event changed (the first step is time 0's placements and decisions).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Step {
    pub at: Tick,
    /// Cells whose known state or last-seen time changed, in cell-index order. `Free` or
    /// `Obstacle`: seen at `at`, in that state. `Unknown`: decayed, last-seen time unchanged.
    pub cells: Vec<(CellIndex, Known)>,
    /// Agents whose state changed, in agent order, with their new state.
    pub agents: Vec<(AgentId, AgentState)>,
    /// Tasks placed or changed, in task order, with their new status.
    pub tasks: Vec<(TaskId, TaskStatus)>,
    /// The trace events of this kernel event, without decisions' candidate lists.
    pub events: Vec<Event>,
    pub decisions: Vec<Decision>,
}

/// One run of a scenario, recorded for replays and pictures.
#[derive(Debug, Clone)]
pub struct Recording {
    pub scenario: String,
    pub scenario_seed: u64,
    pub run: u32,
    /// The run's own seed (MODEL M7.1).
    pub seed: u64,
    pub grid: Arc<Grid>,
    pub moves: Moves,
    pub horizon: Tick,
    /// When the mission ended: the horizon, or when the last task was gathered (M3.6).
    pub end: Tick,
    /// Decay delay D in ticks (MODEL M3.5), if knowledge decays.
    pub decay: Option<Tick>,
    pub teams: Vec<TeamInfo>,
    pub agents: Vec<AgentInfo>,
    /// Each task's cell, by task id (tasks never move, M3.1).
    pub task_cells: Vec<CellIndex>,
    pub steps: Vec<Step>,
    pub outcome: RunOutcome,
}

/// The state of a mission at one time, rebuilt from a [`Recording`].
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// The last step applied.
    pub step: usize,
    /// The time shown: at or after that step's time, before the next step's.
    pub at: Tick,
    pub width: u32,
    pub height: u32,
    pub known: Vec<Known>,
    pub last_seen: Vec<Tick>,
    pub agents: Vec<AgentState>,
    /// The status of each task placed so far, by task id.
    pub tasks: Vec<TaskStatus>,
}

impl Snapshot {
    /// An unknown cell with a known-free orthogonal neighbour (MODEL M2.3).
    pub fn is_frontier(&self, c: CellIndex) -> bool {
        if self.known[c as usize] != Known::Unknown {
            return false;
        }
        let (w, h) = (self.width, self.height);
        let (x, y) = (c % w, c / w);
        let free = |n: CellIndex| self.known[n as usize] == Known::Free;
        (y > 0 && free(c - w))
            || (x > 0 && free(c - 1))
            || (x + 1 < w && free(c + 1))
            || (y + 1 < h && free(c + w))
    }

    /// γ_t so far.
    pub fn tasks_gathered(&self) -> u32 {
        self.tasks
            .iter()
            .filter(|&&s| s == TaskStatus::Gathered)
            .count() as u32
    }

    /// C_t so far: each team's weight times its agents' distances, summed in agent order as the
    /// engine sums them (MODEL M6.2), so that the end's value is the run's, bit for bit.
    pub fn cost(&self, recording: &Recording) -> f64 {
        let mut cost = 0.0;
        for (a, state) in self.agents.iter().enumerate() {
            cost += recording.teams[recording.agents[a].team].weight * state.distance;
        }
        cost
    }

    /// η_t so far; absent while C_t is 0.
    pub fn eta(&self, recording: &Recording) -> Option<f64> {
        let cost = self.cost(recording);
        (cost > 0.0).then(|| self.tasks_gathered() as f64 / cost)
    }
}

/// Keeps every trace event of a kernel event until the observer takes them, and asks for the
/// candidates of every decision.
/// Stops the mission once the recording's budget is spent (the flag).
struct Collect<'a>(&'a RefCell<Vec<Event>>, &'a std::cell::Cell<bool>);

impl Sink<Event> for Collect<'_> {
    fn record(&mut self, _at: Tick, event: &Event) {
        self.0.borrow_mut().push(event.clone());
    }

    fn wants_detail(&self) -> bool {
        true
    }

    fn wants_stop(&self) -> bool {
        self.1.get()
    }
}

/// The world as of the previous observation, to diff the next one against.
struct Previous {
    known: Vec<Known>,
    last_seen: Vec<Tick>,
    agents: Vec<AgentState>,
    tasks: Vec<TaskStatus>,
}

/// Cells compared at once before looking at single cells: most of a board is unchanged by one
/// event, and a slice comparison skips a block quickly.
const DIFF_BLOCK: usize = 64;

impl Previous {
    fn new(cells: usize) -> Previous {
        Previous {
            known: vec![Known::Unknown; cells],
            last_seen: vec![0; cells],
            agents: Vec::new(),
            tasks: Vec::new(),
        }
    }

    /// What changed in `world` since the last call, as a step (events not yet added). Errs if a
    /// cell changed in a way a step cannot say (seen at another time than now, or seen and
    /// decayed at once), which would be an engine change this module has not followed.
    fn step(&mut self, world: &World) -> Result<Step, String> {
        let at = world.now;
        let mut step = Step {
            at,
            ..Step::default()
        };
        let known = world.board.known_cells();
        let seen = world.board.last_seen_cells();
        let mut start = 0;
        while start < known.len() {
            let end = (start + DIFF_BLOCK).min(known.len());
            if known[start..end] != self.known[start..end]
                || seen[start..end] != self.last_seen[start..end]
            {
                for c in start..end {
                    let (k, s) = (known[c], seen[c]);
                    if k == self.known[c] && s == self.last_seen[c] {
                        continue;
                    }
                    // Sensing sets a cell's true state and last-seen time `now`; a decay
                    // makes it unknown and leaves its last-seen time (MODEL M2.4, M3.5).
                    let ok = match k {
                        Known::Unknown => s == self.last_seen[c],
                        Known::Free | Known::Obstacle => s == at,
                    };
                    if !ok {
                        return Err(format!(
                            "cell {c} changed to {k:?}, last seen at tick {s}, at tick {at}: a replay cannot show this"
                        ));
                    }
                    step.cells.push((c as CellIndex, k));
                    self.known[c] = k;
                    self.last_seen[c] = s;
                }
            }
            start = end;
        }
        for (a, agent) in world.agents.iter().enumerate() {
            let state = AgentState::of(agent);
            if self.agents.get(a) != Some(&state) {
                step.agents.push((agent.id, state));
                if a < self.agents.len() {
                    self.agents[a] = state;
                } else {
                    self.agents.push(state);
                }
            }
        }
        for task in world.tasks.all() {
            let status = TaskStatus::of(task);
            let t = task.id as usize;
            if self.tasks.get(t) != Some(&status) {
                step.tasks.push((task.id, status));
                if t < self.tasks.len() {
                    self.tasks[t] = status;
                } else {
                    self.tasks.push(status);
                }
            }
        }
        Ok(step)
    }
}

/// Candidates by highest gain, then smaller distance, then smaller job (cell index for
/// frontiers, id for tasks; frontiers before tasks).
fn candidate_order(width: u32) -> impl Fn(&Candidate, &Candidate) -> std::cmp::Ordering {
    let key = move |c: &Candidate| match c.job {
        JobRef::Frontier(xy) => (0u8, xy.index(width)),
        JobRef::Task(t) => (1u8, t),
    };
    move |a, b| {
        b.gain
            .total_cmp(&a.gain)
            .then(a.distance.total_cmp(&b.distance))
            .then(key(a).cmp(&key(b)))
    }
}

/// Splits the decisions off a kernel event's trace events.
fn take_decisions(events: &mut [Event], width: u32) -> Vec<Decision> {
    let mut decisions = Vec::new();
    for e in events.iter_mut() {
        match e {
            Event::Decide {
                agent,
                job,
                margin,
                distance,
                gain,
                took_from,
                candidates,
            } => {
                let mut all = candidates.take().unwrap_or_default();
                let weighed = all.len();
                all.sort_by(candidate_order(width));
                if let Some(k) = all
                    .iter()
                    .position(|c| c.job == *job && c.margin == *margin)
                {
                    all[..=k].rotate_right(1);
                }
                all.truncate(KEPT_CANDIDATES);
                decisions.push(Decision {
                    agent: *agent,
                    job: Some(*job),
                    margin: Some(*margin),
                    distance: *distance,
                    gain: *gain,
                    took_from: *took_from,
                    weighed,
                    best: all,
                });
            }
            Event::Idle { agent } => decisions.push(Decision {
                agent: *agent,
                job: None,
                margin: None,
                distance: 0.0,
                gain: 0.0,
                took_from: None,
                weighed: 0,
                best: Vec::new(),
            }),
            _ => {}
        }
    }
    decisions
}

impl Recording {
    /// Runs run `run` of `scenario` and records it: one step for time 0 and one for every kernel
    /// event. The mission is the one `hgsim run` runs (recording asks for decision detail,
    /// which never changes a result).
    pub fn record(scenario: &Scenario, run: u32) -> Result<Recording, String> {
        Recording::record_within(scenario, run, &mut RecordBudget::unlimited(), "a recording")
    }

    /// [`Recording::record`] within a budget: the mission stops when it is spent, and the
    /// error says so (`what` names the output in the message, e.g. "a replay").
    pub(crate) fn record_within(
        scenario: &Scenario,
        run: u32,
        budget: &mut RecordBudget,
        what: &str,
    ) -> Result<Recording, String> {
        let grid = Arc::clone(&scenario.grid);
        let log = RefCell::new(Vec::new());
        let mut previous = Previous::new(grid.len());
        let mut steps: Vec<Step> = Vec::new();
        let mut failure: Option<String> = None;
        let mut agents = Vec::new();
        let stop = std::cell::Cell::new(false);
        let (outcome, mission) = {
            let mut sink = Collect(&log, &stop);
            runner::run_watched(scenario, run, &mut sink, |world| {
                if failure.is_some() {
                    return;
                }

                if agents.is_empty() {
                    agents = world
                        .agents
                        .iter()
                        .map(|a| AgentInfo {
                            id: a.id,
                            role: a.role,
                            team: a.team,
                            index: a.index,
                        })
                        .collect();
                }
                match previous.step(world) {
                    Ok(mut step) => {
                        step.events = std::mem::take(&mut *log.borrow_mut());
                        step.decisions = take_decisions(&mut step.events, grid.width());
                        if budget.admit(&step) {
                            steps.push(step);
                        } else {
                            stop.set(true);
                        }
                    }
                    Err(e) => {
                        failure = Some(e);
                        stop.set(true);
                    }
                }
            })?
        };
        if let Some(e) = failure {
            return Err(e);
        }
        if budget.is_spent() {
            return Err(budget.refusal(&scenario.name, run, scenario.horizon_ticks(), what));
        }
        let world = mission.world();
        let teams = world
            .teams
            .iter()
            .map(|t| TeamInfo {
                role: t.role(),
                strategy: t.spec.strategy.name().to_string(),
                weight: t.spec.weight,
                certain: t.spec.margins.certain,
                uncertain: t.spec.margins.uncertain,
                first: t.first,
                count: t.count,
            })
            .collect();
        Ok(Recording {
            scenario: scenario.name.clone(),
            scenario_seed: scenario.seed,
            run,
            seed: outcome.seed,
            moves: scenario.map.moves,
            horizon: scenario.horizon_ticks(),
            end: (outcome.end_time * TICKS_PER_UNIT as f64).round() as Tick,
            decay: world.decay,
            teams,
            agents,
            task_cells: world.tasks.all().iter().map(|t| t.cell).collect(),
            steps,
            outcome,
            grid,
        })
    }

    pub fn width(&self) -> u32 {
        self.grid.width()
    }

    pub fn height(&self) -> u32 {
        self.grid.height()
    }

    /// The last step at or before tick `t` (step 0, time 0, for any `t`).
    pub(crate) fn step_at(&self, t: Tick) -> usize {
        self.steps.partition_point(|s| s.at <= t).max(1) - 1
    }

    /// The state after step `step` (clamped to the last), shown at that step's time.
    pub fn snapshot(&self, step: usize) -> Snapshot {
        let step = step.min(self.steps.len().saturating_sub(1));
        let cells = self.grid.len();
        let mut snap = Snapshot {
            step,
            at: self.steps.get(step).map_or(0, |s| s.at),
            width: self.width(),
            height: self.height(),
            known: vec![Known::Unknown; cells],
            last_seen: vec![0; cells],
            agents: Vec::with_capacity(self.agents.len()),
            tasks: Vec::new(),
        };
        for s in &self.steps[..=step.min(self.steps.len().saturating_sub(1))] {
            for &(c, k) in &s.cells {
                snap.known[c as usize] = k;
                if k != Known::Unknown {
                    snap.last_seen[c as usize] = s.at;
                }
            }
            for &(a, state) in &s.agents {
                if (a as usize) < snap.agents.len() {
                    snap.agents[a as usize] = state;
                } else {
                    snap.agents.push(state);
                }
            }
            for &(t, status) in &s.tasks {
                if (t as usize) < snap.tasks.len() {
                    snap.tasks[t as usize] = status;
                } else {
                    snap.tasks.push(status);
                }
            }
        }
        snap
    }

    /// The state at tick `t`: after every event at or before `t`.
    pub(crate) fn snapshot_at(&self, t: Tick) -> Snapshot {
        let mut snap = self.snapshot(self.step_at(t));
        snap.at = snap.at.max(t);
        snap
    }

    /// The cells agent `a` stood on from tick `from` to step `step`, in order: where it was at
    /// `from`, then each cell it arrived at.
    pub fn trail(&self, a: AgentId, from: Tick, step: usize) -> Vec<CellIndex> {
        let last = step.min(self.steps.len().saturating_sub(1));
        let mut start = None;
        let mut cells: Vec<CellIndex> = Vec::new();
        for s in &self.steps[..=last] {
            let Some(&(_, state)) = s.agents.iter().find(|(id, _)| *id == a) else {
                continue;
            };
            if s.at <= from {
                start = Some(state.pos);
                continue;
            }
            if cells.is_empty() {
                cells.extend(start);
            }
            if cells.last() != Some(&state.pos) {
                cells.push(state.pos);
            }
        }
        if cells.is_empty() {
            cells.extend(start);
        }
        cells
    }

    /// Agent `a`'s last decision at or before step `step`, with the step it was made in.
    pub fn last_decision(&self, a: AgentId, step: usize) -> Option<(usize, &Decision)> {
        let last = step.min(self.steps.len().saturating_sub(1));
        self.steps[..=last]
            .iter()
            .enumerate()
            .rev()
            .find_map(|(k, s)| {
                s.decisions
                    .iter()
                    .rev()
                    .find(|d| d.agent == a)
                    .map(|d| (k, d))
            })
    }

    /// How many trace events the recording holds.
    pub fn event_count(&self) -> usize {
        self.steps.iter().map(|s| s.events.len()).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnostic::SourceFile;
    use crate::experiment::runner;
    use crate::kernel::NullSink;

    fn scenario(text: &str) -> Scenario {
        let checked =
            crate::lang::check_source(SourceFile::new("test.hgs", text), std::path::Path::new("."));
        checked.scenario.expect("a valid scenario")
    }

    /// Knowledge decays, tasks respawn, moves are 8-connected with walls to bump into: every
    /// kind of board change.
    const BUSY: &str = r#"scenario "busy" {
        seed 7 horizon 150 runs 2
        map { size 24 x 16 moves 8 wall (8, 0) to (8, 11) block (15, 6) to (17, 15) }
        tasks { count 5 respawn }
        knowledge { decay 30 }
        hunters { count 3 sensor 3 margins 4 .. 30 }
        gatherers { count 2 margins 5 .. 30 μ 0.5 }
    }"#;

    /// The world at each observation of run `run`, with the time it was taken at.
    fn observed_worlds(s: &Scenario, run: u32) -> (Vec<World>, RunOutcome) {
        let mut worlds = Vec::new();
        let (outcome, _) =
            runner::run_watched(s, run, &mut NullSink, |w| worlds.push(w.clone())).unwrap();
        (worlds, outcome)
    }

    fn assert_same(snap: &Snapshot, world: &World, what: &str) {
        assert_eq!(snap.known, world.board.known_cells(), "{what}: known cells");
        assert_eq!(
            snap.last_seen,
            world.board.last_seen_cells(),
            "{what}: last-seen times"
        );
        for c in 0..world.grid.len() as CellIndex {
            assert_eq!(
                snap.is_frontier(c),
                world.board.is_frontier(c),
                "{what}: frontier at {c}"
            );
        }
        let agents: Vec<AgentState> = world.agents.iter().map(AgentState::of).collect();
        assert_eq!(snap.agents, agents, "{what}: agents");
        let tasks: Vec<TaskStatus> = world.tasks.all().iter().map(TaskStatus::of).collect();
        assert_eq!(snap.tasks, tasks, "{what}: tasks");
    }

    #[test]
    fn states_rebuilt_at_sample_times_equal_the_engines_world() {
        let s = scenario(BUSY);
        let rec = Recording::record(&s, 1).unwrap();
        let (worlds, outcome) = observed_worlds(&s, 1);
        assert_eq!(rec.steps.len(), worlds.len(), "one step per observation");
        assert_eq!(
            rec.steps.len() as u64,
            outcome.events + 1,
            "time 0 + events"
        );
        assert_eq!(rec.outcome, outcome);
        // Sample times, including 0, one in the middle of a busy stretch, the horizon.
        for t in [0, 1, 17_000, 42_500, 99_999, 100_000, 150_000] {
            let snap = rec.snapshot_at(t);
            // The engine's world at t: after the last event at or before t.
            let k = worlds.iter().rposition(|w| w.now <= t).unwrap();
            assert_eq!(snap.step, k, "t = {t}");
            assert_eq!(snap.at, t);
            assert_same(&snap, &worlds[k], &format!("t = {t}"));
        }
        // And at every step of the run.
        for (k, w) in worlds.iter().enumerate() {
            assert_same(&rec.snapshot(k), w, &format!("step {k}"));
        }
        let end = rec.snapshot_at(rec.end);
        assert_eq!(end.tasks_gathered(), outcome.tasks_gathered);
        assert_eq!(end.cost(&rec), outcome.cost_total, "bit for bit");
        assert_eq!(end.eta(&rec), outcome.eta_total);
        for (a, o) in end.agents.iter().zip(&outcome.agents) {
            assert_eq!(a.distance, o.distance);
            assert_eq!(a.tasks, o.tasks);
            assert_eq!(a.eta(), o.eta);
        }
    }

    #[test]
    fn recording_gives_the_run_of_hgsim_run() {
        // Asking for decision detail must not change the mission (MODEL M7.2).
        let s = scenario(BUSY);
        for run in 0..2 {
            let rec = Recording::record(&s, run).unwrap();
            let plain = runner::run_one(&s, run, &mut NullSink).unwrap();
            assert_eq!(rec.outcome, plain, "run {run}");
        }
    }

    #[test]
    fn every_golden_scenario_is_recorded_exactly() {
        // Each golden scenario shows one behaviour (bumps, decay, takeovers, negotiation-free
        // baselines, generalists, random walks, …): the rebuilt state equals the engine's at
        // every step of each.
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden");
        let mut files: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "hgs"))
            .collect();
        files.sort();
        assert!(files.len() >= 10);
        for f in files {
            let s = crate::lang::check_file(&f)
                .scenario
                .expect("golden is valid");
            let rec = Recording::record(&s, 0).unwrap();
            let (worlds, outcome) = observed_worlds(&s, 0);
            assert_eq!(rec.outcome, outcome, "{}", f.display());
            for (k, w) in worlds.iter().enumerate() {
                assert_same(&rec.snapshot(k), w, &format!("{} step {k}", f.display()));
            }
        }
    }

    #[test]
    fn decisions_keep_the_best_candidates_in_the_order_of_m9_9() {
        let s = scenario(BUSY);
        let rec = Recording::record(&s, 0).unwrap();
        let decisions: Vec<&Decision> = rec.steps.iter().flat_map(|s| &s.decisions).collect();
        assert!(decisions.iter().any(|d| d.weighed > KEPT_CANDIDATES));
        for d in decisions.iter().filter(|d| d.job.is_some()) {
            assert!(d.weighed >= 1 && d.best.len() == d.weighed.min(KEPT_CANDIDATES));
            // The chosen job is the best candidate (ties broken the engine's way).
            assert_eq!(Some(d.best[0].job), d.job, "{d:?}");
            assert_eq!(d.best[0].gain, d.gain);
            for w in d.best[1..].windows(2) {
                assert!(w[0].gain >= w[1].gain);
            }
            assert!(d.best.iter().all(|c| c.gain <= d.gain * (1.0 + 1e-12)));
        }
        // No trace event keeps its candidate list: they live in the decisions.
        for e in rec.steps.iter().flat_map(|s| &s.events) {
            if let Event::Decide { candidates, .. } = e {
                assert!(candidates.is_none());
            }
        }
        let (k, last) = rec.last_decision(0, rec.steps.len() - 1).unwrap();
        assert_eq!(last.agent, 0);
        assert!(rec.steps[k].decisions.contains(last));
    }

    #[test]
    fn trails_follow_the_arrivals() {
        let s = scenario(BUSY);
        let rec = Recording::record(&s, 0).unwrap();
        let (worlds, _) = observed_worlds(&s, 0);
        let last = rec.steps.len() - 1;
        let from = 100_000;
        for a in 0..rec.agents.len() as AgentId {
            let trail = rec.trail(a, from, last);
            // Positions at every observation after `from`, without repeats.
            let k0 = worlds.iter().rposition(|w| w.now <= from).unwrap();
            let mut expected: Vec<CellIndex> = Vec::new();
            for w in &worlds[k0..] {
                let p = w.agents[a as usize].pos;
                if expected.last() != Some(&p) {
                    expected.push(p);
                }
            }
            assert_eq!(trail, expected, "agent {a}");
        }
        assert_eq!(rec.agents[3].label(), "G0");
        assert_eq!(rec.agents[2].label(), "H2");
    }
}
