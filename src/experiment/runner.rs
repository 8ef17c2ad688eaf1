//! Running a scenario's missions: one per run, in parallel, results in run order.
//!
//! Each run is independent and seeded from `(scenario seed, run)` alone (MODEL M7.1), and
//! results are collected by run index, so the outcome is the same whatever the number of
//! threads (M7.2).

use rayon::prelude::*;

use crate::kernel::{NullSink, Sink};
use crate::model::Scenario;
use crate::strategy;
use crate::world::trace::Event;
use crate::world::{run_mission, Mission, RunOutcome, World};

/// Runs run `run` of a scenario with its own strategies, reporting events to `sink`.
pub fn run_one(
    scenario: &Scenario,
    run: u32,
    sink: &mut dyn Sink<Event>,
) -> Result<RunOutcome, String> {
    let strategies = strategy::for_agents(scenario)?;
    Ok(run_mission(scenario, run, strategies, sink))
}

/// Runs run `run` of a scenario with its own strategies like [`run_one`], showing the world
/// to `observe` after time 0 and after every kernel event (see [`Mission::run_observed`]):
/// what replays and pictures record. Returns the outcome and the mission, whose world is the
/// one at the end.
pub(crate) fn run_watched(
    scenario: &Scenario,
    run: u32,
    sink: &mut dyn Sink<Event>,
    observe: impl FnMut(&World),
) -> Result<(RunOutcome, Mission), String> {
    let strategies = strategy::for_agents(scenario)?;
    let mut mission = Mission::new(scenario, run, strategies);
    let outcome = mission.run_observed(sink, observe);
    Ok((outcome, mission))
}

/// Runs runs `0 .. runs` on `jobs` threads (0: one per core) and returns them in run order.
///
/// ```
/// let scenario = hgsim::lang::check_source(
///     hgsim::diagnostic::SourceFile::new("s.hgs",
///         r#"scenario "s" { horizon 30 map { size 10 x 10 } hunters { count 1 } gatherers { count 1 } }"#),
///     std::path::Path::new("."),
/// ).scenario.unwrap();
/// let one = hgsim::experiment::runner::run_all(&scenario, 4, 1).unwrap();
/// let two = hgsim::experiment::runner::run_all(&scenario, 4, 2).unwrap();
/// assert_eq!(one, two, "the same whatever the thread count (MODEL M7.2)");
/// ```
pub fn run_all(scenario: &Scenario, runs: u32, jobs: usize) -> Result<Vec<RunOutcome>, String> {
    run_all_observed(scenario, runs, jobs, &|| {})
}

/// [`run_all`], calling `finished` once after each run (from the worker that ran it), e.g. to
/// advance a progress bar.
pub(crate) fn run_all_observed(
    scenario: &Scenario,
    runs: u32,
    jobs: usize,
    finished: &(dyn Fn() + Sync),
) -> Result<Vec<RunOutcome>, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| format!("cannot start {jobs} worker threads: {e}"))?;
    pool.install(|| {
        (0..runs)
            .into_par_iter()
            .map(|run| {
                let outcome = run_one(scenario, run, &mut NullSink);
                finished();
                outcome
            })
            .collect()
    })
}
