//! `hgsim trace` (LANGUAGE L4.5): record a run's trace, compare it with a golden trace, or
//! print its fingerprint.

use std::path::{Path, PathBuf};

use crate::experiment::runner;
use crate::model::Scenario;
use crate::report::trace::{self, TraceRecorder};

use super::console;
use super::load::{self, Overrides};
use super::output::write_whole;
use super::{Exit, Io};

/// What `hgsim trace` does with the trace.
#[derive(Debug, Clone)]
pub enum TraceAction {
    /// Write it to a file.
    Record(PathBuf),
    /// Compare it with a golden trace file.
    Check(PathBuf),
    /// Print its fingerprint.
    Fingerprint,
}

/// Options of `hgsim trace`, parsed from the command line by clap: at least one of
/// `--out`, `--check` and `--fingerprint`, done in that order.
#[derive(Debug, Clone, clap::Args)]
#[command(group(clap::ArgGroup::new("action").required(true).multiple(true).args(["out", "check", "fingerprint"])))]
pub struct TraceOptions {
    /// A scenario file (`.hgs`).
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    #[command(flatten)]
    pub overrides: Overrides,
    /// Which run (from 0).
    #[arg(long, value_name = "K", default_value_t = 0)]
    pub run: u32,
    /// Write the trace to this file (`-`: standard output).
    #[arg(short, long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Compare the trace with this golden trace; exit 1 at the first difference.
    #[arg(long, value_name = "GOLDEN")]
    pub check: Option<PathBuf>,
    /// Print a short hash of the whole trace.
    #[arg(long)]
    pub fingerprint: bool,
}

impl TraceOptions {
    /// What to do with the trace, in order.
    pub fn actions(&self) -> Vec<TraceAction> {
        let mut actions = Vec::new();
        if let Some(p) = &self.out {
            actions.push(TraceAction::Record(p.clone()));
        }
        if let Some(p) = &self.check {
            actions.push(TraceAction::Check(p.clone()));
        }
        if self.fingerprint {
            actions.push(TraceAction::Fingerprint);
        }
        actions
    }
}

/// The header comment of a trace file: what it is a trace of. Not compared.
pub fn header(scenario: &Scenario, file: &Path, run: u32, overrides: &Overrides) -> String {
    let mut h = format!(
        "hgsim trace of scenario \"{}\" ({}), run {run} of seed {}",
        scenario.name,
        file.display(),
        scenario.seed
    );
    for s in &overrides.sets {
        h.push_str(&format!("\n--set {s}"));
    }
    h.push_str("\none event per line: (t: TICKS, e: EVENT); 1000 ticks = 1 time unit");
    h
}

pub fn execute(options: &TraceOptions, io: &mut Io) -> Exit {
    let scenario = match load::scenario(&options.file, &options.overrides, io) {
        Ok(s) => s,
        Err(exit) => return exit,
    };
    if options.run >= scenario.runs {
        let _ = writeln!(
            io.stderr,
            "error: --run {} is beyond the scenario's {} run(s) (runs are numbered from 0)",
            options.run, scenario.runs
        );
        return Exit::Invalid;
    }
    let mut recorder = TraceRecorder::default();
    if let Err(e) = runner::run_one(&scenario, options.run, &mut recorder) {
        let _ = writeln!(io.stderr, "error: {e}");
        return Exit::Failed;
    }
    let mut exit = Exit::Ok;
    for action in &options.actions() {
        match action {
            TraceAction::Record(path) => {
                let text = trace::file(
                    &header(&scenario, &options.file, options.run, &options.overrides),
                    &recorder.lines,
                );
                if console::is_stdout(path) {
                    let _ = io.stdout.write_all(text.as_bytes());
                    continue;
                }
                if let Err(e) = write_whole(path, text.as_bytes()) {
                    let _ = writeln!(
                        io.stderr,
                        "error: cannot write the trace to {}: {e}",
                        path.display()
                    );
                    return Exit::Failed;
                }
                let _ = writeln!(
                    io.stderr,
                    "wrote {} events to {}",
                    recorder.lines.len(),
                    path.display()
                );
            }
            TraceAction::Fingerprint => {
                let _ = writeln!(
                    io.stdout,
                    "{}",
                    trace::fingerprint(recorder.lines.iter().map(String::as_str))
                );
            }
            TraceAction::Check(path) => {
                let golden = match std::fs::read_to_string(path) {
                    Ok(g) => g,
                    Err(e) => {
                        let _ = writeln!(
                            io.stderr,
                            "error: cannot read the golden trace {}: {e}",
                            path.display()
                        );
                        return Exit::Failed;
                    }
                };
                match trace::compare(&golden, &recorder.lines) {
                    None => {
                        let _ = writeln!(
                            io.stderr,
                            "trace matches {} ({} events)",
                            path.display(),
                            recorder.lines.len()
                        );
                    }
                    Some(d) => {
                        let tick = d.tick().map_or("?".to_string(), |t| t.to_string());
                        let _ = writeln!(
                            io.stderr,
                            "trace differs from {} at event {} (tick {tick}, line {} of the golden file):",
                            path.display(),
                            d.index,
                            d.golden_line
                        );
                        for c in &d.context {
                            let _ = writeln!(io.stderr, "    {c}");
                        }
                        let _ = writeln!(
                            io.stderr,
                            "  expected: {}",
                            d.expected.as_deref().unwrap_or("(end of trace)")
                        );
                        let _ = writeln!(
                            io.stderr,
                            "  actual:   {}",
                            d.actual.as_deref().unwrap_or("(end of trace)")
                        );
                        exit = Exit::Invalid;
                    }
                }
            }
        }
    }
    exit
}
