//! The `hgsim` binary: parses flags and calls the library's commands (`hgsim::app`).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use hgsim::app::{self, Exit, Io};

#[derive(Parser)]
#[command(
    name = "hgsim",
    version,
    about = "Simulate hunter-and-gatherer multirobot missions"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Settings that change the scenario for this invocation only.
#[derive(Args, Clone)]
struct ScenarioFlags {
    /// Override the scenario's seed.
    #[arg(long)]
    seed: Option<u64>,
    /// Override a setting, e.g. `--set gatherers.coordination=0.6` (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    sets: Vec<String>,
}

#[derive(Subcommand)]
enum Command {
    /// Parse and validate scenario files (LANGUAGE L3).
    Check {
        /// Scenario files (`.hgs`).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print each scenario with every default filled in.
        #[arg(long)]
        explain: bool,
    },
    /// Run a scenario's missions and report their measures (LANGUAGE L4.1).
    Run {
        /// A scenario file (`.hgs`).
        file: PathBuf,
        /// Override the number of runs.
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
        runs: Option<u32>,
        #[command(flatten)]
        scenario: ScenarioFlags,
        /// Report format.
        #[arg(long, default_value = "text", value_parser = ["text", "json", "ron", "csv"])]
        format: String,
        /// Write the report to this file (whole or not at all) instead of standard output.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write the event trace of one run to this file, as RON (LANGUAGE L4.3).
        #[arg(long)]
        trace: Option<PathBuf>,
        /// Which run `--trace` records (from 0).
        #[arg(long, default_value_t = 0, requires = "trace")]
        run: u32,
        /// Worker threads (0: one per core).
        #[arg(long, default_value_t = 0)]
        jobs: usize,
    },
    /// Record a run's trace, check it against a golden trace, or print its fingerprint.
    Trace {
        /// A scenario file (`.hgs`).
        file: PathBuf,
        /// Which run (from 0).
        #[arg(long, default_value_t = 0)]
        run: u32,
        #[command(flatten)]
        scenario: ScenarioFlags,
        /// Write the trace to this file.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Compare the trace with this golden trace; exit 1 at the first difference.
        #[arg(long)]
        check: Option<PathBuf>,
        /// Print a short hash of the whole trace.
        #[arg(long)]
        fingerprint: bool,
    },
    /// Run a scenario's experiment block: sweeps or variants, statistics and plots (L4.4).
    Experiment {
        /// A scenario file (`.hgs`) with an `experiment { … }` block.
        file: PathBuf,
        /// Output directory (default: `<file stem>-results`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override the runs per point or variant.
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
        runs: Option<u32>,
        #[command(flatten)]
        scenario: ScenarioFlags,
        /// Worker threads (0: one per core; with --slurm, per task, default --cpus-per-task).
        #[arg(long)]
        jobs: Option<usize>,
        /// Run only shard I of N (from 1), e.g. `--shard 2/4`; `hgsim merge` joins them.
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
        /// Continue in an existing output directory, skipping the runs already done.
        #[arg(long)]
        resume: bool,
        /// No progress bar.
        #[arg(long, short)]
        quiet: bool,
        /// Submit the experiment to Slurm: a job array of shards and a merge job after them.
        #[arg(long, conflicts_with = "shard")]
        slurm: bool,
        /// With --slurm: the number of array tasks (shards); default min(4, runs).
        #[arg(long, value_name = "N", requires = "slurm")]
        array: Option<u32>,
        /// With --slurm: the partition to submit to.
        #[arg(long, value_name = "P", requires = "slurm")]
        partition: Option<String>,
        /// With --slurm: each job's time limit, HH:MM:SS or D-HH:MM:SS.
        #[arg(long, value_name = "HH:MM:SS", requires = "slurm")]
        time: Option<String>,
        /// With --slurm: CPUs per array task (default 1), also its worker threads.
        #[arg(long, value_name = "C", requires = "slurm")]
        cpus_per_task: Option<u32>,
        /// With --slurm: write the manifest and job scripts, print the sbatch commands, submit
        /// nothing.
        #[arg(long, requires = "slurm")]
        dry_run: bool,
    },
    /// Merge the shards of an experiment's output directory into its results (L4.6).
    Merge {
        /// The experiment's output directory.
        dir: PathBuf,
    },
    /// Write a self-contained HTML page that replays one run (LANGUAGE L4.6).
    Replay {
        /// A scenario file (`.hgs`).
        file: PathBuf,
        /// Which run (from 0).
        #[arg(long, default_value_t = 0)]
        run: u32,
        #[command(flatten)]
        scenario: ScenarioFlags,
        /// The HTML file to write (whole or not at all).
        #[arg(long)]
        out: PathBuf,
    },
    /// Draw one run at one time as an SVG picture (LANGUAGE L4.6).
    Render {
        /// A scenario file (`.hgs`).
        file: PathBuf,
        /// Which run (from 0).
        #[arg(long, default_value_t = 0)]
        run: u32,
        /// The time to show, in time units (default: the mission's end).
        #[arg(long, allow_hyphen_values = true)]
        at: Option<f64>,
        #[command(flatten)]
        scenario: ScenarioFlags,
        /// The SVG file to write (whole or not at all).
        #[arg(long)]
        out: PathBuf,
    },
    /// Print facts about a map: size, free cells, connected regions, a distance.
    Map {
        /// A MovingAI `.map` file or a `.hgs` scenario.
        file: PathBuf,
        /// Move model for regions and distances (default: the scenario's, or 8 for `.map`).
        #[arg(long, value_parser = ["4", "8"])]
        moves: Option<String>,
        /// Shortest path length between two cells, written `X,Y X,Y`.
        #[arg(long, num_args = 2, value_names = ["X,Y", "X,Y"], allow_hyphen_values = true)]
        distance: Option<Vec<String>>,
    },
}

fn overrides(flags: ScenarioFlags, runs: Option<u32>) -> app::load::Overrides {
    app::load::Overrides {
        seed: flags.seed,
        runs,
        sets: flags.sets,
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // --help and --version print to stdout and succeed; a usage error is invalid
            // input, exit 1 (LANGUAGE L4.7 keeps 2 for failed runs and I/O errors).
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 1 } else { 0 });
        }
    };
    let mut stdout = std::io::stdout().lock();
    let mut stderr = std::io::stderr().lock();
    let color = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    let mut io = Io {
        stdout: &mut stdout,
        stderr: &mut stderr,
        color,
    };
    let exit = match cli.command {
        Command::Check { files, explain } => {
            app::check::execute(&app::check::CheckOptions { files, explain }, &mut io)
        }
        Command::Run {
            file,
            runs,
            scenario,
            format,
            out,
            trace,
            run,
            jobs,
        } => app::run::execute(
            &app::run::RunOptions {
                file,
                overrides: overrides(scenario, runs),
                format: format.parse().expect("clap checked the format"),
                out,
                trace,
                trace_run: run,
                jobs,
            },
            &mut io,
        ),
        Command::Trace {
            file,
            run,
            scenario,
            out,
            check,
            fingerprint,
        } => {
            let mut actions = Vec::new();
            if let Some(p) = out {
                actions.push(app::trace::TraceAction::Record(p));
            }
            if let Some(p) = check {
                actions.push(app::trace::TraceAction::Check(p));
            }
            if fingerprint {
                actions.push(app::trace::TraceAction::Fingerprint);
            }
            if actions.is_empty() {
                let _ = std::io::Write::write_all(
                    io.stderr,
                    b"error: say what to do with the trace: --out FILE, --check GOLDEN or --fingerprint\n",
                );
                Exit::Invalid
            } else {
                app::trace::execute(
                    &app::trace::TraceOptions {
                        file,
                        overrides: overrides(scenario, None),
                        run,
                        actions,
                    },
                    &mut io,
                )
            }
        }
        Command::Experiment {
            file,
            out,
            runs,
            scenario,
            jobs,
            shard: _,
            resume,
            quiet,
            slurm,
            array,
            partition,
            time,
            cpus_per_task,
            dry_run,
        } if slurm => {
            let binary = match std::env::current_exe() {
                Ok(p) => p,
                Err(e) => {
                    let _ = writeln!(io.stderr, "error: cannot find the hgsim binary's path: {e}");
                    return ExitCode::from(2);
                }
            };
            let _ = quiet;
            let flags = app::slurm::SlurmFlags {
                array,
                partition,
                time,
                cpus_per_task,
                jobs,
                dry_run,
            };
            match app::slurm::SlurmOptions::new(
                file,
                overrides(scenario, runs),
                out,
                resume,
                flags,
                binary,
            ) {
                Ok(options) => app::slurm::execute(&options, &mut io),
                Err(e) => {
                    let _ = writeln!(io.stderr, "error: {e}");
                    Exit::Invalid
                }
            }
        }
        Command::Experiment {
            file,
            out,
            runs,
            scenario,
            jobs,
            shard,
            resume,
            quiet,
            ..
        } => {
            let shard = match shard.as_deref().map(str::parse).transpose() {
                Ok(s) => s.unwrap_or(hgsim::experiment::shard::Shard::WHOLE),
                Err(e) => {
                    let _ = writeln!(io.stderr, "error: --shard {e}");
                    return ExitCode::from(1);
                }
            };
            app::experiment::execute(
                &app::experiment::ExperimentOptions {
                    file,
                    overrides: overrides(scenario, runs),
                    out,
                    jobs: jobs.unwrap_or(0),
                    shard,
                    resume,
                    progress: !quiet && std::io::stderr().is_terminal(),
                },
                &mut io,
            )
        }
        Command::Merge { dir } => app::merge::execute(&app::merge::MergeOptions { dir }, &mut io),
        Command::Replay {
            file,
            run,
            scenario,
            out,
        } => app::replay::execute(
            &app::replay::ReplayOptions {
                file,
                overrides: overrides(scenario, None),
                run,
                out,
                max_events: None,
            },
            &mut io,
        ),
        Command::Render {
            file,
            run,
            at,
            scenario,
            out,
        } => app::render::execute(
            &app::render::RenderOptions {
                file,
                overrides: overrides(scenario, None),
                run,
                at,
                out,
                max_events: None,
            },
            &mut io,
        ),
        Command::Map {
            file,
            moves,
            distance,
        } => app::map::execute(
            &app::map::MapOptions {
                file,
                moves,
                distance,
            },
            &mut io,
        ),
    };
    ExitCode::from(match exit {
        Exit::Ok => 0,
        Exit::Invalid => 1,
        Exit::Failed => 2,
    })
}
