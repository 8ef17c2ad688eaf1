//! Mission speed on the paper's three scenarios (issue 3's target: the standard confined
//! mission in at most 50 ms median on one thread, release build).
//!
//! ```sh
//! cargo bench --bench missions            # 40 missions per scenario
//! cargo bench --bench missions -- 200     # more missions
//! ```
//!
//! Prints, per scenario, the median and the 10th/90th percentiles of one mission's wall time
//! on one thread, events per mission and events per second, then the wall time of a batch of
//! runs on one and on two worker threads.

use std::path::Path;
use std::time::Instant;

use hgsim::experiment::runner;
use hgsim::kernel::NullSink;

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i]
}

fn main() {
    let missions: u32 = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(40);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    println!("{missions} missions per scenario, release build, one thread per mission");
    for name in ["simple", "sparse", "confined"] {
        let path = root.join(format!("scenarios/paper/{name}.hgs"));
        let scenario = hgsim::lang::check_file(&path)
            .scenario
            .unwrap_or_else(|| panic!("{} does not check", path.display()));
        // Warm up caches and the allocator.
        runner::run_one(&scenario, 0, &mut NullSink).expect("strategies");
        let mut times = Vec::new();
        let mut events = 0u64;
        for run in 0..missions {
            let t = Instant::now();
            let out = runner::run_one(&scenario, run, &mut NullSink).expect("strategies");
            times.push(t.elapsed().as_secs_f64());
            events += out.events;
        }
        times.sort_by(f64::total_cmp);
        let total: f64 = times.iter().sum();
        println!(
            "{name:>9}: median {:6.1} ms  (p10 {:5.1}, p90 {:5.1})  {:6.0} events/mission  {:8.0} events/s",
            percentile(&times, 0.5) * 1e3,
            percentile(&times, 0.1) * 1e3,
            percentile(&times, 0.9) * 1e3,
            events as f64 / missions as f64,
            events as f64 / total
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
}
