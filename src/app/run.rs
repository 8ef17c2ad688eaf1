//! `hgsim run` (LANGUAGE L4.1–L4.3): a scenario's runs in parallel and their report.

use std::path::PathBuf;

use crate::experiment::runner;
use crate::report::trace::{self, TraceRecorder};
use crate::report::{Format, Report};

use super::load::{self, Overrides};
use super::output::write_whole;
use super::{Exit, Io};

/// Validated options of `hgsim run`.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub file: PathBuf,
    pub overrides: Overrides,
    pub format: Format,
    /// Write the report here instead of standard output.
    pub out: Option<PathBuf>,
    /// Write the trace of run `trace_run` here.
    pub trace: Option<PathBuf>,
    pub trace_run: u32,
    /// Worker threads; 0 uses every core.
    pub jobs: usize,
}

pub fn execute(options: &RunOptions, io: &mut Io) -> Exit {
    let scenario = match load::scenario(&options.file, &options.overrides, io) {
        Ok(s) => s,
        Err(exit) => return exit,
    };
    if options.trace.is_some() && options.trace_run >= scenario.runs {
        let _ = writeln!(
            io.stderr,
            "error: --run {} is beyond the scenario's {} run(s) (runs are numbered from 0)",
            options.trace_run, scenario.runs
        );
        return Exit::Invalid;
    }
    let outcomes = match runner::run_all(&scenario, scenario.runs, options.jobs) {
        Ok(o) => o,
        Err(e) => {
            let _ = writeln!(io.stderr, "error: {e}");
            return Exit::Failed;
        }
    };
    let report = Report::new(&scenario, &outcomes);
    let text = report.render(options.format);
    if let Some(path) = &options.trace {
        let mut recorder = TraceRecorder::default();
        if let Err(e) = runner::run_one(&scenario, options.trace_run, &mut recorder) {
            let _ = writeln!(io.stderr, "error: {e}");
            return Exit::Failed;
        }
        let header = super::trace::header(
            &scenario,
            &options.file,
            options.trace_run,
            &options.overrides,
        );
        if let Err(e) = write_whole(path, trace::file(&header, &recorder.lines).as_bytes()) {
            let _ = writeln!(
                io.stderr,
                "error: cannot write the trace to {}: {e}",
                path.display()
            );
            return Exit::Failed;
        }
    }
    match &options.out {
        Some(path) => {
            if let Err(e) = write_whole(path, text.as_bytes()) {
                let _ = writeln!(
                    io.stderr,
                    "error: cannot write the report to {}: {e}",
                    path.display()
                );
                return Exit::Failed;
            }
        }
        None => {
            if io.stdout.write_all(text.as_bytes()).is_err() {
                return Exit::Failed;
            }
        }
    }
    Exit::Ok
}
