//! `hgsim trace` (LANGUAGE L4.5): record a run's trace, compare it with a golden trace, or
//! print its fingerprint.

use std::path::{Path, PathBuf};

use crate::experiment::runner;
use crate::model::Scenario;
use crate::report::trace::{self, TraceStream};

use super::console;
use super::load::{self, Overrides};
use super::output::Pending;
use super::{Exit, Io};

/// What `hgsim trace` does with the trace.
#[derive(Debug, Clone)]
pub(crate) enum TraceAction {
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
    pub(crate) fn actions(&self) -> Vec<TraceAction> {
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
    // Everything streams (issue 12): the trace goes to its pending file (or standard
    // output), the fingerprint and the golden comparison take it a line at a time, and
    // nothing holds the whole trace.
    let actions = options.actions();
    let mut record: Option<Pending> = None;
    let mut to_stdout = false;
    let mut golden: Option<std::fs::File> = None;
    for action in &actions {
        match action {
            TraceAction::Record(path) if console::is_stdout(path) => to_stdout = true,
            TraceAction::Record(path) => match Pending::create(path) {
                Ok(p) => record = Some(p),
                Err(e) => {
                    let _ = writeln!(
                        io.stderr,
                        "error: cannot write the trace to {}: {e}",
                        path.display()
                    );
                    return Exit::Failed;
                }
            },
            TraceAction::Check(path) => match std::fs::File::open(path) {
                Ok(f) => golden = Some(f),
                Err(e) => {
                    let _ = writeln!(
                        io.stderr,
                        "error: cannot read the golden trace {}: {e}",
                        path.display()
                    );
                    return Exit::Failed;
                }
            },
            TraceAction::Fingerprint => {}
        }
    }
    let only_checking = actions.iter().all(|a| matches!(a, TraceAction::Check(_)));
    let header = header(&scenario, &options.file, options.run, &options.overrides);
    let (events, fingerprint, comparison, write_error, run) = {
        let mut stream = TraceStream::default();
        if options.fingerprint {
            stream = stream.with_fingerprint();
        }
        if let Some(p) = record.as_mut() {
            stream = stream.with_output(&header, p);
        } else if to_stdout {
            stream = stream.with_output(&header, &mut *io.stdout);
        }
        if let Some(f) = golden.take() {
            stream = stream.with_comparison(Box::new(std::io::BufReader::new(f)));
            if only_checking {
                stream = stream.stopping_when_decided();
            }
        }
        let run = runner::run_one(&scenario, options.run, &mut stream);
        (
            stream.events,
            stream.fingerprint,
            stream.finish_comparison(),
            stream.take_write_error(),
            run,
        )
    };
    if let Err(e) = run {
        let _ = writeln!(io.stderr, "error: {e}");
        return Exit::Failed;
    }
    let mut exit = Exit::Ok;
    for action in &actions {
        match action {
            TraceAction::Record(path) => {
                if let Some(e) = write_error {
                    let _ = writeln!(
                        io.stderr,
                        "error: cannot write the trace to {}: {e}",
                        console::describe(path)
                    );
                    return Exit::Failed;
                }
                if let Some(pending) = record.take() {
                    if let Err(e) = pending.commit() {
                        let _ = writeln!(
                            io.stderr,
                            "error: cannot write the trace to {}: {e}",
                            path.display()
                        );
                        return Exit::Failed;
                    }
                    let _ = writeln!(io.stderr, "wrote {events} events to {}", path.display());
                }
            }
            TraceAction::Fingerprint => {
                if let Some(f) = fingerprint {
                    let _ = writeln!(io.stdout, "{}", f.hex());
                }
            }
            TraceAction::Check(path) => {
                let Some(outcome) = &comparison else { continue };
                match outcome {
                    Err(e) => {
                        let _ =
                            writeln!(io.stderr, "error: the golden trace {}: {e}", path.display());
                        return if e.starts_with("cannot read") {
                            Exit::Failed
                        } else {
                            Exit::Invalid
                        };
                    }
                    Ok(None) => {
                        let _ = writeln!(
                            io.stderr,
                            "trace matches {} ({events} events)",
                            path.display()
                        );
                    }
                    Ok(Some(d)) => {
                        let tick = d.tick().map_or("?".to_string(), |t| t.to_string());
                        let _ = writeln!(
                            io.stderr,
                            "trace differs from {} at event {} (tick {tick}, line {} of the golden file):",
                            path.display(),
                            d.index,
                            d.golden_line
                        );
                        for c in &d.context {
                            let _ = writeln!(io.stderr, "    {}", trace::shown(c));
                        }
                        let end = "(end of trace)".to_string();
                        let _ = writeln!(
                            io.stderr,
                            "  expected: {}",
                            d.expected.as_deref().map_or(end.clone(), trace::shown)
                        );
                        let _ = writeln!(
                            io.stderr,
                            "  actual:   {}",
                            d.actual.as_deref().map_or(end, trace::shown)
                        );
                        exit = Exit::Invalid;
                    }
                }
            }
        }
    }
    exit
}
