//! The commands of the `hgsim` binary, as library functions over validated options.
//!
//! `main.rs` parses flags with clap and calls these; everything a command prints goes through
//! the [`Io`] it is given, so that tests can run commands in-process.

use std::io::Write;

pub mod check;
pub mod completions;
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
    pub stdout: &'a mut dyn Write,
    pub stderr: &'a mut dyn Write,
    /// Colour diagnostics (stderr is a terminal).
    pub color: bool,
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
