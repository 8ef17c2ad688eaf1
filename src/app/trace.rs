//! `hgsim trace` (LANGUAGE L4.5): record a run's trace, compare it with a golden trace, or
//! print its fingerprint.

use std::path::{Path, PathBuf};

use crate::experiment::runner;
use crate::model::Scenario;
use crate::report::trace::{self, TraceRecorder};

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

#[derive(Debug, Clone)]
pub struct TraceOptions {
    pub file: PathBuf,
    pub overrides: Overrides,
    pub run: u32,
    pub actions: Vec<TraceAction>,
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
    for action in &options.actions {
        match action {
            TraceAction::Record(path) => {
                let text = trace::file(
                    &header(&scenario, &options.file, options.run, &options.overrides),
                    &recorder.lines,
                );
                if let Err(e) = write_whole(path, text.as_bytes()) {
                    let _ = writeln!(
                        io.stderr,
                        "error: cannot write the trace to {}: {e}",
                        path.display()
                    );
                    return Exit::Failed;
                }
                let _ = writeln!(
                    io.stdout,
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
                            io.stdout,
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
