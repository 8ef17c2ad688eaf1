//! A decision rule written outside hgsim, registered by name and then used by that name in
//! scenario text, through the library API.
//!
//! The rule here, "farthest first", sends each hunter to the selectable frontier *farthest*
//! from it within its uncertainty radius — a rule the paper does not have, which is the
//! point: a new rule is one type implementing `hgsim::world::decision::Strategy` and one call
//! of `hgsim::strategy::registry::register`; from then on `.hgs` files, `--set` and `check`
//! know its name (and say so when a team may not use it), and the engine does the rest
//! (holds and locks, paths, sensing, measures), exactly as for the built-in rules.
//!
//! ```sh
//! cargo run --release --example custom_strategy -- scenarios/paper/confined.hgs 10
//! ```

use std::path::{Path, PathBuf};

use hgsim::diagnostic::SourceFile;
use hgsim::experiment::runner;
use hgsim::kernel::NullSink;
use hgsim::model::settings::StrategyInfo;
use hgsim::model::Role;
use hgsim::world::agents::JobTarget;
use hgsim::world::decision::{Choice, DecisionCtx, Plan, Strategy};
use hgsim::world::paths::length_le;
use hgsim::world::trace::Margin;
use hgsim::world::RunOutcome;

/// Hunters: the farthest selectable frontier within R_u (ties to the smaller cell index).
struct FarthestFirst;

impl Strategy for FarthestFirst {
    fn name(&self) -> &str {
        "farthest-first"
    }

    fn plan(&mut self, ctx: &mut DecisionCtx<'_>) -> Plan {
        farthest(ctx).into()
    }
}

fn farthest(ctx: &mut DecisionCtx<'_>) -> Option<Choice> {
    let (rc, ru) = ctx.margins();
    // Frontiers within R_u with their board distances (MODEL M4.1), in cell order.
    let candidates = ctx.frontiers_within(ru);
    let (cell, d) = candidates
        .into_iter()
        .filter(|&(f, d)| d > 0.0 && ctx.frontier_selectable(f, length_le(d, rc)))
        .fold(None, |best: Option<(u32, f64)>, c| match best {
            Some(b) if b.1 >= c.1 => Some(b),
            _ => Some(c),
        })?;
    let margin = if length_le(d, rc) {
        Margin::Cpm
    } else {
        Margin::Upm
    };
    ctx.record(JobTarget::Frontier(cell), margin, d, d);
    Some(Choice {
        job: JobTarget::Frontier(cell),
        margin,
        distance: d,
        gain: d,
    })
}

/// A small scenario that names the new rule in its own text.
const SMALL: &str = r#"scenario "farthest" {
  horizon 200
  map { size 30 x 30 room (5, 5) to (24, 24) door (14, 5) }
  tasks { count 6 }
  hunters { count 3 strategy farthest-first }
  gatherers { count 2 strategy nearest }
}"#;

fn mean(outcomes: &[RunOutcome]) -> f64 {
    let etas: Vec<f64> = outcomes.iter().filter_map(|o| o.eta_total).collect();
    etas.iter().sum::<f64>() / etas.len().max(1) as f64
}

fn check(name: &str, text: &str) -> hgsim::lang::Checked {
    hgsim::lang::check_source(SourceFile::new(name, text), Path::new("."))
}

fn main() {
    let mut args = std::env::args().skip(1);
    let file = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "scenarios/paper/confined.hgs".into()),
    );
    let runs: u32 = args
        .next()
        .map_or(5, |r| r.parse().expect("a number of runs"));

    // One call makes the name known to the language and the rule known to missions.
    hgsim::strategy::registry::register(
        StrategyInfo {
            name: "farthest-first",
            teams: &[Role::Hunters],
            why_not: "farthest first chooses frontiers; it is a hunters' strategy",
            doc: "The farthest selectable frontier within R_u (an example rule).",
        },
        |_, _, _| Box::new(FarthestFirst),
        None,
    )
    .expect("a new name");

    // Scenario text names it like any built-in strategy...
    let small = check("farthest.hgs", SMALL)
        .scenario
        .expect("the registered name checks");
    let outcome = runner::run_one(&small, 0, &mut NullSink).expect("a registered rule");
    println!(
        "farthest.hgs: {} tasks gathered, area explored {:.0}%",
        outcome.tasks_gathered,
        100.0 * outcome.area_explored
    );
    // ...and checking holds it to its teams, with the registered reason.
    let wrong = check(
        "wrong.hgs",
        &SMALL.replace("strategy nearest", "strategy farthest-first"),
    );
    let message = wrong
        .diagnostics
        .first()
        .map(|d| format!("{}: {}", d.message, d.help.clone().unwrap_or_default()))
        .expect("gatherers may not use a hunters' strategy");
    println!("gatherers naming it: {message}");

    // On a scenario file, `--set` takes the name too.
    let paper = hgsim::lang::check_file(&file)
        .scenario
        .unwrap_or_else(|| panic!("{} does not check: run `hgsim check` on it", file.display()));
    let mut custom = paper.clone();
    hgsim::lang::apply_sets(&mut custom, &["hunters.strategy=farthest-first"])
        .expect("the registered name is a strategy for hunters");
    let custom_runs: Vec<RunOutcome> = (0..runs)
        .map(|run| runner::run_one(&custom, run, &mut NullSink).expect("a registered rule"))
        .collect();
    let paper_runs: Vec<RunOutcome> = (0..runs)
        .map(|run| runner::run_one(&paper, run, &mut NullSink).expect("built-in rules"))
        .collect();
    println!(
        "{} over {runs} runs (same seeds, so the same tasks: MODEL M7.1)",
        paper.name
    );
    println!(
        "  hunters.strategy=farthest-first: mean η_t = {:.5}",
        mean(&custom_runs)
    );
    println!(
        "  the scenario's own rules:        mean η_t = {:.5}",
        mean(&paper_runs)
    );
}
