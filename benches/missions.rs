//! Mission speed on the paper's three scenarios (issue 3's target: the standard confined
//! mission in at most 50 ms median on one thread, release build), and the paper-scale cases
//! of issue 14: large margins on the simple map and large teams on the confined map, each
//! reported as a multiple of its standard mission's cost.
//!
//! ```sh
//! cargo bench --bench missions            # 40 missions per scenario (10 per large case)
//! cargo bench --bench missions -- 200     # more missions
//! ```
//!
//! Prints, per scenario, the median and the 10th/90th percentiles of one mission's wall time
//! on one thread, events per mission and events per second, then the wall time of a batch of
//! runs on one and on two worker threads; then, per large case, its median and its ratio to
//! the median of the standard mission it varies (measured side by side, in one run).

use std::path::Path;
use std::time::Instant;

use hgsim::experiment::runner;
use hgsim::kernel::NullSink;
use hgsim::model::Scenario;

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i]
}

fn load(root: &Path, name: &str, sets: &[&str]) -> Scenario {
    let path = root.join(format!("scenarios/paper/{name}.hgs"));
    let mut scenario = hgsim::lang::check_file(&path)
        .scenario
        .unwrap_or_else(|| panic!("{} does not check", path.display()));
    // The same `--set` overrides as `hgsim run --set`.
    hgsim::lang::apply_sets(&mut scenario, sets)
        .unwrap_or_else(|_| panic!("{name}: the overrides {sets:?} do not check"));
    scenario
}

/// Sorted wall times of runs `0..missions` on one thread, and the events per mission.
fn time(scenario: &Scenario, missions: u32) -> (Vec<f64>, f64) {
    // Warm up caches and the allocator.
    runner::run_one(scenario, 0, &mut NullSink).expect("strategies");
    let mut times = Vec::new();
    let mut events = 0u64;
    for run in 0..missions {
        let t = Instant::now();
        let out = runner::run_one(scenario, run, &mut NullSink).expect("strategies");
        times.push(t.elapsed().as_secs_f64());
        events += out.events;
    }
    times.sort_by(f64::total_cmp);
    (times, events as f64 / missions as f64)
}

fn main() {
    let missions: u32 = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(40);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    println!("{missions} missions per scenario, release build, one thread per mission");
    let mut medians = std::collections::HashMap::new();
    for name in ["simple", "sparse", "confined"] {
        let scenario = load(root, name, &[]);
        let (times, events) = time(&scenario, missions);
        let total: f64 = times.iter().sum();
        medians.insert(name, percentile(&times, 0.5));
        println!(
            "{name:>9}: median {:6.1} ms  (p10 {:5.1}, p90 {:5.1})  {:6.0} events/mission  {:8.0} events/s",
            percentile(&times, 0.5) * 1e3,
            percentile(&times, 0.1) * 1e3,
            percentile(&times, 0.9) * 1e3,
            events,
            events * missions as f64 / total
        );
        if name == "confined" {
            for jobs in [1, 2] {
                let t = Instant::now();
                runner::run_all(&scenario, missions, jobs).expect("strategies");
                println!(
                    "{:>9}  {missions} runs on {jobs} thread(s): {:.2} s",
                    "",
                    t.elapsed().as_secs_f64()
                );
            }
        }
    }
    // Issue 14's targets, as multiples of the standard mission's median.
    let large: [(&str, &str, &[&str], f64); 4] = [
        (
            "simple",
            "margins 136 .. 136",
            &[
                "hunters.margins.certain=136",
                "hunters.margins.uncertain=136",
            ],
            30.0,
        ),
        (
            "confined",
            "8 + 4 agents",
            &["hunters.count=8", "gatherers.count=4"],
            f64::NAN,
        ),
        (
            "confined",
            "16 + 8 agents",
            &["hunters.count=16", "gatherers.count=8"],
            5.0,
        ),
        (
            "confined",
            "64 + 32 agents",
            &["hunters.count=64", "gatherers.count=32"],
            20.0,
        ),
    ];
    let few = missions.div_ceil(4).max(3);
    println!("large cases, {few} missions each:");
    for (name, what, sets, target) in large {
        let (times, _) = time(&load(root, name, sets), few);
        let median = percentile(&times, 0.5);
        let target = if target.is_nan() {
            String::new()
        } else {
            format!(" (target ≤ {target}×)")
        };
        println!(
            "{name:>9} {what:>18}: median {:8.1} ms, {:5.1}× the standard mission{target}",
            median * 1e3,
            median / medians[name]
        );
    }
}
