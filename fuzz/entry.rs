//! The one entry point that the fuzz target (`fuzz/fuzz_targets/check.rs`) and the bounded
//! mutation loop run under `cargo test` (`tests/suite/fuzz_loop.rs`) both drive: a scenario text
//! through everything `hgsim check` and a short `hgsim run` do with it. It panics, which
//! is what a fuzzer reports, when any step breaks a promise (LANGUAGE L3.3: no input makes
//! hgsim panic, hang or allocate without bound).

use std::path::Path;

use hgsim::diagnostic::{render_all, RenderOptions, SourceFile};
use hgsim::lang::{check_source, explain};

/// The largest scenario the entry point also runs (cells, agents, horizon in time units):
/// small enough that one input takes milliseconds.
const RUN_CELLS: usize = 64 * 64;
const RUN_AGENTS: u32 = 16;
const RUN_HORIZON: f64 = 30.0;
/// Agents × speed × horizon: about how many moves the short mission makes.
const RUN_STEPS: f64 = 2_000.0;

/// Source → diagnostics → rendering → `--explain` round trip → a short mission when small.
/// `base` is where `file "…"` paths start. Returns whether the text was a valid scenario.
pub fn check_everything(data: &[u8], base: &Path) -> bool {
    let Ok(text) = std::str::from_utf8(data) else {
        return false; // `check_file` refuses non-UTF-8 before this point.
    };
    let checked = check_source(SourceFile::new("fuzz.hgs", text), base);
    // Every diagnostic's spans lie inside the text, and every one renders.
    for d in &checked.diagnostics {
        if let Some(l) = &d.location {
            assert!(l.span.start <= l.span.end, "{d:#?}");
            assert!(l.span.end <= l.source.text.len(), "{d:#?}");
        }
        for (l, _) in &d.related {
            assert!(l.span.end <= l.source.text.len(), "{d:#?}");
        }
    }
    assert!(checked.diagnostics.len() <= hgsim::lang::MAX_DIAGNOSTICS + 1);
    let rendered = render_all(&checked.diagnostics, RenderOptions::default());
    assert_eq!(rendered.is_empty(), checked.diagnostics.is_empty());
    assert_eq!(
        checked.scenario.is_some(),
        !checked.diagnostics.iter().any(|d| d.is_error()),
        "a scenario iff no error"
    );
    let Some(scenario) = checked.scenario else {
        return false;
    };
    // `--explain` reads back as the same scenario, and is a fixed point.
    let explained = explain(&scenario);
    let again = check_source(SourceFile::new("explained.hgs", explained.clone()), base);
    let errors: Vec<String> = again
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.message.clone())
        .collect();
    assert!(
        errors.is_empty(),
        "--explain does not check:\n{explained}\n{errors:#?}"
    );
    let again = again.scenario.expect("no errors");
    assert!(
        again == scenario,
        "--explain reads back differently:\n{explained}"
    );
    // Settings once left to their defaults are now written, so only the `# default`
    // remarks may differ.
    assert_eq!(
        explain(&again).lines().count(),
        explained.lines().count(),
        "--explain is a fixed point"
    );
    // A short mission when the scenario is small: it must end, and its trace must be the
    // same twice (MODEL M7.1).
    let agents: u32 = scenario.teams().map(|t| t.count).sum();
    let fastest = scenario.teams().map(|t| t.speed).fold(0.0, f64::max);
    let steps = agents as f64 * fastest * scenario.horizon.min(RUN_HORIZON);
    if scenario.grid.len() <= RUN_CELLS && agents <= RUN_AGENTS && steps <= RUN_STEPS {
        let mut short = scenario;
        let horizon = format!("horizon={}", short.horizon.min(RUN_HORIZON));
        if hgsim::lang::apply_sets(&mut short, &[horizon]).is_err() {
            return true;
        }
        let trace = |s: &hgsim::model::Scenario| {
            let mut t = hgsim::report::trace::TraceRecorder::default();
            hgsim::experiment::runner::run_one(s, 0, &mut t).map(|o| (o, t.lines))
        };
        if let Ok(first) = trace(&short) {
            let second = trace(&short).expect("ran once");
            assert!(
                first == second,
                "a run is a function of its scenario and seed"
            );
        }
    }
    true
}
