//! The commands of the `hgsim` binary, as library functions over validated options.
//!
//! `main.rs` parses flags with clap and calls these; everything a command prints goes through
//! the [`Io`] it is given, so that tests can run commands in-process.

use std::io::Write;

pub mod check;
pub mod completions;
pub mod console;
pub mod experiment;
pub mod fmt;
pub mod load;
pub mod lsp;
pub mod map;
pub mod merge;
pub mod output;
pub mod render;
pub mod replay;
pub mod run;
pub mod slurm;
pub mod trace;

/// Where a command writes.
pub struct Io<'a> {
    /// Data: reports, traces, `--explain`, fingerprints, files written to `-`.
    pub stdout: &'a mut dyn Write,
    /// Messages: diagnostics, errors, what was written, verdicts, progress.
    pub stderr: &'a mut dyn Write,
    /// Colour diagnostics (stderr is a terminal).
    pub color: bool,
    /// Standard error is an interactive terminal: progress bars may be drawn on it.
    pub terminal: bool,
    /// `-v`: list what is otherwise summed up (e.g. every skipped sweep point).
    pub verbose: bool,
}

/// The most worker threads `--jobs` takes: far above any core count, and low enough that
/// starting them cannot exhaust the machine (`--jobs 100000` used to hang).
pub(crate) const MAX_JOBS: usize = 1024;

/// Parses `--jobs N`: 0 (one per core) to [`MAX_JOBS`].
pub(crate) fn parse_jobs(text: &str) -> Result<usize, String> {
    let n: usize = text
        .parse()
        .map_err(|_| format!("`{text}` is not a number of threads, e.g. `--jobs 4`"))?;
    if n > MAX_JOBS {
        return Err(format!(
            "{n} worker threads are more than hgsim starts (at most {MAX_JOBS}); \
             leave --jobs out for one per core"
        ));
    }
    Ok(n)
}

/// A progress bar on standard error: `len` steps of `what`, with the time left. `None`
/// unless standard error is a terminal and the command is not quiet.
pub(crate) fn progress_bar(
    len: u64,
    what: &str,
    quiet: bool,
    io: &Io,
) -> Option<indicatif::ProgressBar> {
    if quiet || !io.terminal || len == 0 {
        return None;
    }
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(len),
        indicatif::ProgressDrawTarget::stderr(),
    );
    let style = indicatif::ProgressStyle::with_template(&format!(
        "{{bar:40}} {{pos}}/{{len}} {what} · {{elapsed}} elapsed · about {{eta}} left"
    ))
    .expect("a valid template");
    bar.set_style(style);
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    Some(bar)
}

/// Exit codes (LANGUAGE L4.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    /// Success.
    Ok = 0,
    /// Invalid input (with diagnostics) or a failed check.
    Invalid = 1,
    /// A failed run or an I/O error.
    Failed = 2,
}
