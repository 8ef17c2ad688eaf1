//! A decision rule written outside hgsim, plugged into a mission through the library API.
//!
//! The rule here, "farthest first", sends each hunter to the selectable frontier *farthest*
//! from it within its uncertainty radius, and each gatherer to the nearest task — a rule the
//! paper does not have, which is the point: a new rule is one type implementing
//! `hgsim::world::decision::Strategy`; the engine does the rest (holds and locks, paths,
//! sensing, measures), exactly as for the built-in rules.
//!
//! ```sh
//! cargo run --release --example custom_strategy -- scenarios/paper/confined.hgs 10
//! ```

use std::path::PathBuf;

use hgsim::kernel::NullSink;
use hgsim::strategy::Nearest;
use hgsim::world::agents::JobTarget;
use hgsim::world::decision::{Choice, DecisionCtx, Plan, Strategy};
use hgsim::world::paths::length_le;
use hgsim::world::trace::Margin;
use hgsim::world::{Mission, RunOutcome};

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
    {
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
}

fn mean(outcomes: &[RunOutcome]) -> f64 {
    let etas: Vec<f64> = outcomes.iter().filter_map(|o| o.eta_total).collect();
    etas.iter().sum::<f64>() / etas.len().max(1) as f64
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
    let scenario = hgsim::lang::check_file(&file)
        .scenario
        .unwrap_or_else(|| panic!("{} does not check: run `hgsim check` on it", file.display()));

    let mut custom = Vec::new();
    let mut paper = Vec::new();
    for run in 0..runs {
        // One rule per agent, in agent order: hunters first, then gatherers.
        let mut rules: Vec<Box<dyn Strategy>> = Vec::new();
        for team in scenario.teams() {
            for _ in 0..team.count {
                if team.role == hgsim::model::Role::Hunters {
                    rules.push(Box::new(FarthestFirst));
                } else {
                    rules.push(Box::new(Nearest));
                }
            }
        }
        custom.push(Mission::new(&scenario, run, rules).run(&mut NullSink));
        paper.push(
            hgsim::experiment::runner::run_one(&scenario, run, &mut NullSink)
                .expect("built-in rules"),
        );
    }
    println!(
        "{} over {runs} runs (same seeds, so the same tasks: MODEL M7.1)",
        scenario.name
    );
    println!(
        "  farthest-first hunters, nearest gatherers: mean η_t = {:.5}",
        mean(&custom)
    );
    println!(
        "  the scenario's own rules:                  mean η_t = {:.5}",
        mean(&paper)
    );
}
