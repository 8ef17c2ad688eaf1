//! `hgsim fmt [--check] FILE…` (issue 15): puts scenario files in the canonical layout of
//! [`crate::lang::fmt`].
//!
//! Without `--check`, each file whose layout differs is rewritten whole (a temporary file and
//! a rename) and named on standard error. With `--check`, nothing is written: the files that
//! would change are named and the exit code is 1, for CI. A file with errors is never touched:
//! it gets `check`'s diagnostics on standard error and the exit code 1 (2 if unreadable).

use std::path::PathBuf;

use super::check::counts;
use super::{output, Exit, Io};
use crate::diagnostic::{render_all, RenderOptions};
use crate::lang::fmt::format_file;

/// Options of `hgsim fmt`, parsed from the command line by clap.
#[derive(Debug, Clone, clap::Args)]
pub struct FmtOptions {
    /// Scenario files (`.hgs`).
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Write nothing: list the files that would change (standard output) and exit 1 if any
    /// would.
    #[arg(long)]
    pub check: bool,
}

pub fn execute(options: &FmtOptions, io: &mut Io) -> Exit {
    let render = RenderOptions {
        color: io.color,
        ..RenderOptions::default()
    };
    let mut exit = Exit::Ok;
    let worse = |e: Exit, exit: &mut Exit| {
        if (e as u8) > (*exit as u8) {
            *exit = e;
        }
    };
    for path in &options.files {
        let name = path.display();
        match format_file(path) {
            Err(diagnostics) => {
                let _ = write!(io.stderr, "{}", render_all(&diagnostics, render));
                let errors = diagnostics.iter().filter(|d| d.is_error()).count();
                let _ = writeln!(
                    io.stderr,
                    "{name}: not formatted: {}",
                    counts(errors, diagnostics.len() - errors)
                );
                let unreadable = diagnostics.iter().any(|d| d.code == "hgs::io");
                worse(
                    if unreadable {
                        Exit::Failed
                    } else {
                        Exit::Invalid
                    },
                    &mut exit,
                );
            }
            Ok((original, formatted)) if original == formatted => {}
            Ok(_) if options.check => {
                let _ = writeln!(io.stdout, "{name}: would be reformatted");
                worse(Exit::Invalid, &mut exit);
            }
            Ok((_, formatted)) => match output::write_whole(path, formatted.as_bytes()) {
                Ok(()) => {
                    let _ = writeln!(io.stderr, "{name}: formatted");
                }
                Err(e) => {
                    let _ = writeln!(io.stderr, "error: cannot write `{name}`: {e}");
                    worse(Exit::Failed, &mut exit);
                }
            },
        }
    }
    exit
}
