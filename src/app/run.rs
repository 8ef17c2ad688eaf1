//! `hgsim run` (LANGUAGE L4.1–L4.3): a scenario's runs in parallel and their report.

use std::path::PathBuf;

use crate::experiment::runner;
use crate::report::trace::TraceStream;
use crate::report::{Format, Report};

use super::console::{self, Destination};
use super::load::{self, Overrides};
use super::{Exit, Io};

/// Options of `hgsim run`, parsed from the command line by clap.
#[derive(Debug, Clone, clap::Args)]
pub struct RunOptions {
    /// A scenario file (`.hgs`).
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    #[command(flatten)]
    pub overrides: Overrides,
    /// Report format.
    #[arg(short, long, value_name = "FORMAT", default_value = "text")]
    pub format: Format,
    /// Write the report to this file (whole or not at all); `-` is standard output, the
    /// default.
    #[arg(short, long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Also write the event trace of one run to this file, as RON (`-`: standard output).
    #[arg(long, value_name = "FILE")]
    pub trace: Option<PathBuf>,
    /// Which run `--trace` records (from 0).
    #[arg(
        long = "run",
        value_name = "K",
        default_value_t = 0,
        requires = "trace"
    )]
    pub trace_run: u32,
    /// Worker threads [default: one per core].
    #[arg(short, long, value_name = "N", value_parser = super::parse_jobs)]
    pub jobs: Option<usize>,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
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
    let is_stdout = |p: &Option<PathBuf>| p.as_deref().is_some_and(console::is_stdout);
    if is_stdout(&options.trace) && (options.out.is_none() || is_stdout(&options.out)) {
        let _ = writeln!(
            io.stderr,
            "error: the report and the trace cannot both go to standard output: give one of \
             them a file, e.g. `--out report.txt --trace -`"
        );
        return Exit::Invalid;
    }
    // Reserve the output files before any work: an unwritable path fails at once, and
    // nothing appears unless every output is written (LANGUAGE L4.7).
    let reserve = |path: &PathBuf, what: &str, io: &mut Io| match Destination::reserve(path) {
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
    let out = options.out.clone().unwrap_or_else(|| PathBuf::from("-"));
    let mut out_file = match reserve(&out, "report", io) {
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
    let bar = super::progress_bar(scenario.runs as u64, "runs", options.quiet, io);
    let advance = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let outcomes = runner::run_all_observed(
        &scenario,
        scenario.runs,
        options.jobs.unwrap_or(0),
        &advance,
    );
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let outcomes = match outcomes {
        Ok(o) => o,
        Err(e) => {
            let _ = writeln!(io.stderr, "error: {e}");
            return Exit::Failed;
        }
    };
    let report = Report::new(&scenario, &outcomes);
    let text = report.render(options.format);
    let mut trace_events = None;
    if let Some(file) = trace_file.as_mut() {
        let header = super::trace::header(
            &scenario,
            &options.file,
            options.trace_run,
            &options.overrides,
        );
        // Streamed into the pending file (or standard output): a long run's trace is never
        // held in memory (issue 12).
        let (run, write_error, events) = {
            let out: &mut dyn std::io::Write = match file {
                Destination::File(p) => p,
                Destination::Stdout => &mut *io.stdout,
            };
            let mut stream = TraceStream::default().with_output(&header, out);
            let run = runner::run_one(&scenario, options.trace_run, &mut stream);
            (run, stream.take_write_error(), stream.events)
        };
        if let Err(e) = run {
            let _ = writeln!(io.stderr, "error: {e}");
            return Exit::Failed;
        }
        if let Some(e) = write_error {
            let _ = writeln!(
                io.stderr,
                "error: cannot write the trace to {}: {e}",
                file.describe()
            );
            return Exit::Failed;
        }
        trace_events = Some(events);
    }
    if let Err(e) = out_file.write(text.as_bytes(), io) {
        let _ = writeln!(
            io.stderr,
            "error: cannot write the report to {}: {e}",
            out_file.describe()
        );
        return Exit::Failed;
    }
    let mut wrote = Vec::new();
    if let Destination::File(p) = &out_file {
        wrote.push(format!(
            "wrote the report of {} runs to {}",
            scenario.runs,
            p.path().display()
        ));
    }
    if let (Some(Destination::File(p)), Some(n)) = (&trace_file, trace_events) {
        wrote.push(format!(
            "wrote the trace of run {} ({n} events) to {}",
            options.trace_run,
            p.path().display()
        ));
    }
    for file in [trace_file, Some(out_file)].into_iter().flatten() {
        let what = file.describe();
        if let Err(e) = file.commit() {
            let _ = writeln!(io.stderr, "error: cannot write {what}: {e}");
            return Exit::Failed;
        }
    }
    for line in wrote {
        let _ = writeln!(io.stderr, "{line}");
    }
    Exit::Ok
}
