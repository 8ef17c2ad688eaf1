//! The `hgsim` binary: clap parses the flags straight into the library's option structs
//! (`hgsim::app::*Options`, which derive `clap::Args`), and one call runs the command.

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use hgsim::app::console::Tracked;
use hgsim::app::{self, Exit, Io};

const EXAMPLES: &str = "\
Examples:
  hgsim check scenarios/paper/*.hgs
  hgsim check --explain scenarios/paper/simple.hgs
  hgsim run scenarios/paper/confined.hgs -n 50 --set gatherers.coordination=0.6 -f json
  hgsim experiment scenarios/paper/simple.hgs -o results/fig8a
  hgsim trace tests/golden/respawn.hgs --check tests/golden/respawn.ron
  hgsim replay scenarios/paper/confined.hgs -o confined.html

The language: docs/language.md; what a mission means: docs/model.md.";

#[derive(Parser)]
#[command(
    name = "hgsim",
    version = env!("HGSIM_VERSION"),
    about = "Simulate hunter-and-gatherer multirobot missions",
    long_about = "Simulate hunter-and-gatherer multirobot missions: agile hunters explore an \
                  unknown grid and detect tasks, dexterous gatherers travel to them and complete \
                  them (Dadvar et al., Complexity 2021). Scenarios are `.hgs` files.",
    after_help = EXAMPLES
)]
struct Cli {
    /// Say more: list what is otherwise summed up (e.g. every skipped sweep point).
    #[arg(short, long, global = true)]
    verbose: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Parse and validate scenario files; every problem, with file:line:col and a fix.
    #[command(after_long_help = "\
Examples:
  hgsim check scenarios/paper/*.hgs
  hgsim check --explain scenarios/paper/simple.hgs > simple-explained.hgs

Exit status: 0 when every file is valid, 1 when one is invalid, 2 when one cannot be read.")]
    Check(app::check::CheckOptions),
    /// Run a scenario's missions and report their measures with intervals and fairness tests.
    #[command(after_long_help = "\
Examples:
  hgsim run scenarios/paper/confined.hgs
  hgsim run scenarios/paper/confined.hgs -n 50 --set gatherers.μ=0.6 -f json -o report.json
  hgsim run scenarios/paper/sparse.hgs --trace sparse-run0.ron --run 0

The report goes to standard output unless --out names a file; messages and the progress bar
go to standard error. Exit status: 0 success, 1 invalid input, 2 a failed run or I/O error.")]
    Run(app::run::RunOptions),
    /// Record a run's trace, check it against a golden trace, or print its fingerprint.
    #[command(after_long_help = "\
Examples:
  hgsim trace tests/golden/respawn.hgs -o respawn.ron
  hgsim trace tests/golden/respawn.hgs --check tests/golden/respawn.ron
  hgsim trace scenarios/paper/confined.hgs --fingerprint

Exit status: 0 when the trace matches, 1 at the first difference (which is printed).")]
    Trace(app::trace::TraceOptions),
    /// Run a scenario's experiment block: sweeps or variants, statistics and plots.
    #[command(after_long_help = "\
Examples:
  hgsim experiment scenarios/paper/simple.hgs -o results/fig8a
  hgsim experiment scenarios/paper/figures/fig9-simple.hgs -n 20 -j 2 -o fig9
  hgsim experiment big.hgs -o big --shard 2/4        # one of four shards; then hgsim merge big
  hgsim experiment big.hgs -o big --resume           # continue after an interruption
  hgsim experiment big.hgs -o big --slurm --array 8 --time 02:00:00 --dry-run

DIR receives runs.csv, summary.json and plots/*.svg, all together once every run is done.")]
    Experiment {
        #[command(flatten)]
        options: app::experiment::ExperimentOptions,
        #[command(flatten)]
        slurm: app::slurm::SlurmFlags,
    },
    /// Merge the shards of an experiment's output directory into its results.
    #[command(after_long_help = "\
Example:
  hgsim merge results/fig6a

Exit status 2 names the shards that are missing or incomplete.")]
    Merge(app::merge::MergeOptions),
    /// Write a self-contained HTML page that replays one run.
    #[command(after_long_help = "\
Example:
  hgsim replay scenarios/paper/confined.hgs --run 3 -o confined.html")]
    Replay(app::replay::ReplayOptions),
    /// Draw one run at one time as an SVG picture.
    #[command(after_long_help = "\
Examples:
  hgsim render scenarios/paper/confined.hgs --at 300 -o confined.svg
  hgsim render scenarios/paper/confined.hgs -o - | rsvg-convert > confined.png")]
    Render(app::render::RenderOptions),
    /// Print facts about a map: size, free cells, connected regions, a distance.
    #[command(after_long_help = "\
Examples:
  hgsim map scenarios/maps/dadvar2020-map1.map
  hgsim map scenarios/maps/dadvar2020-map1.map --moves 4 --distance 0,0 99,99")]
    Map(app::map::MapOptions),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // --help and --version print to stdout and succeed; a usage error is invalid
            // input, exit 1 (2 is kept for failed runs and I/O errors).
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 1 } else { 0 });
        }
    };
    // Unlocked handles: each write takes the lock for itself only, so a progress bar's
    // drawing thread can always write to stderr too (holding the lock for the whole
    // program deadlocked `experiment` on a terminal).
    let mut stdout = Tracked::new(std::io::stdout());
    let mut stderr = Tracked::new(std::io::stderr());
    let terminal = std::io::stderr().is_terminal();
    let mut io = Io {
        stdout: &mut stdout,
        stderr: &mut stderr,
        color: terminal && std::env::var_os("NO_COLOR").is_none(),
        terminal,
        verbose: cli.verbose,
    };
    let exit = match cli.command {
        Command::Check(options) => app::check::execute(&options, &mut io),
        Command::Run(options) => app::run::execute(&options, &mut io),
        Command::Trace(options) => app::trace::execute(&options, &mut io),
        Command::Experiment { options, slurm } if slurm.slurm => {
            app::slurm::execute_from_flags(options, slurm, &mut io)
        }
        Command::Experiment { options, .. } => app::experiment::execute(&options, &mut io),
        Command::Merge(options) => app::merge::execute(&options, &mut io),
        Command::Replay(options) => app::replay::execute(&options, &mut io),
        Command::Render(options) => app::render::execute(&options, &mut io),
        Command::Map(options) => app::map::execute(&options, &mut io),
    };
    let mut code = match exit {
        Exit::Ok => 0,
        Exit::Invalid => 1,
        Exit::Failed => 2,
    };
    if let Err(e) = stdout.finish() {
        // The data did not all arrive (a full disk behind `>`): an I/O error, said on
        // stderr, whatever the command thought of its own work.
        let _ = std::io::Write::write_all(
            &mut std::io::stderr(),
            format!("error: cannot write to standard output: {e}\n").as_bytes(),
        );
        code = 2;
    }
    let _ = stderr.finish();
    ExitCode::from(code)
}
