//! `hgsim run` (LANGUAGE L4.1–L4.3): a scenario's runs in parallel and their report.

use std::path::PathBuf;

use crate::experiment::runner;
use crate::report::trace::TraceStream;
use crate::report::{Format, Report};

use super::load::{self, Overrides};
use super::output::Pending;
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
    // Reserve the output files before any work: an unwritable path fails at once, and
    // nothing appears unless every output is written (LANGUAGE L4.7).
    let reserve = |path: &PathBuf, what: &str, io: &mut Io| match Pending::create(path) {
        Ok(p) => Ok(p),
        Err(e) => {
            let _ = writeln!(
                io.stderr,
                "error: cannot write the {what} to {}: {e}",
                path.display()
            );
            Err(Exit::Failed)
        }
    };
    let mut out_file = match options
        .out
        .as_ref()
        .map(|p| reserve(p, "report", io))
        .transpose()
    {
        Ok(f) => f,
        Err(exit) => return exit,
    };
    let mut trace_file = match options
        .trace
        .as_ref()
        .map(|p| reserve(p, "trace", io))
        .transpose()
    {
        Ok(f) => f,
        Err(exit) => return exit,
    };
    let outcomes = match runner::run_all(&scenario, scenario.runs, options.jobs) {
        Ok(o) => o,
        Err(e) => {
            let _ = writeln!(io.stderr, "error: {e}");
            return Exit::Failed;
        }
    };
    let report = Report::new(&scenario, &outcomes);
    let text = report.render(options.format);
    if let Some(file) = trace_file.as_mut() {
        let header = super::trace::header(
            &scenario,
            &options.file,
            options.trace_run,
            &options.overrides,
        );
        // Streamed into the pending file: a long run's trace is never held in memory.
        let (run, write_error) = {
            let mut stream = TraceStream::default().with_output(&header, file);
            let run = runner::run_one(&scenario, options.trace_run, &mut stream);
            (run, stream.take_write_error())
        };
        if let Err(e) = run {
            let _ = writeln!(io.stderr, "error: {e}");
            return Exit::Failed;
        }
        if let Some(e) = write_error {
            let _ = writeln!(
                io.stderr,
                "error: cannot write the trace to {}: {e}",
                file.path().display()
            );
            return Exit::Failed;
        }
    }
    if let Some(file) = out_file.as_mut() {
        if let Err(e) = file.write(text.as_bytes()) {
            let _ = writeln!(
                io.stderr,
                "error: cannot write the report to {}: {e}",
                file.path().display()
            );
            return Exit::Failed;
        }
    }
    for file in [trace_file, out_file].into_iter().flatten() {
        let path = file.path().to_path_buf();
        if let Err(e) = file.commit() {
            let _ = writeln!(io.stderr, "error: cannot write {}: {e}", path.display());
            return Exit::Failed;
        }
    }
    if options.out.is_none() && io.stdout.write_all(text.as_bytes()).is_err() {
        return Exit::Failed;
    }
    Exit::Ok
}
