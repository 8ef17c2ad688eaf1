//! Loads a scenario, runs it from Rust and prints its measures.
//!
//! ```sh
//! cargo run --release --example run_mission -- scenarios/paper/confined.hgs 20
//! ```

use std::path::PathBuf;

use hgsim::experiment::runner;
use hgsim::report::{Format, Report};

fn main() {
    let mut args = std::env::args().skip(1);
    let file = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "scenarios/paper/confined.hgs".into()),
    );
    let runs: u32 = args
        .next()
        .map_or(10, |r| r.parse().expect("a number of runs"));

    // Check the file; diagnostics come back as data, to print or inspect.
    let checked = hgsim::lang::check_file(&file);
    let Some(mut scenario) = checked.scenario else {
        for d in &checked.diagnostics {
            eprint!("{}", hgsim::diagnostic::render(d, Default::default()));
        }
        std::process::exit(1);
    };
    // Change a setting the way `--set` does.
    hgsim::lang::apply_set(&mut scenario, &format!("runs={runs}")).expect("a valid setting");

    // One mission, in detail.
    let first = runner::run_one(&scenario, 0, &mut hgsim::kernel::NullSink).expect("strategies");
    println!(
        "run 0: η_t = {:?}, C_t = {:.1}, γ_t = {}, {} events",
        first.eta_total, first.cost_total, first.tasks_gathered, first.events
    );
    for a in &first.agents {
        println!(
            "  {} {}: distance {:.1}, tasks {}, η {:?}",
            a.team.name(),
            a.index,
            a.distance,
            a.tasks,
            a.eta
        );
    }

    // All runs in parallel, summarised as `hgsim run` does.
    let outcomes = runner::run_all(&scenario, scenario.runs, 0).expect("strategies");
    let report = Report::new(&scenario, &outcomes);
    let eta = report.eta_total;
    println!(
        "\n{} runs: mean η_t {:?}, 95% interval {:?}",
        report.runs, eta.mean, eta.ci95
    );
    print!("{}", report.render(Format::Text));
}
