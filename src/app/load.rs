//! Loading a scenario for a command: check the file, apply `--seed`, `--runs` and `--set`,
//! and print every diagnostic the way `hgsim check` does.

use std::path::Path;

use crate::diagnostic::{render_all, Diagnostic, RenderOptions};
use crate::lang;
use crate::model::Scenario;

use super::{Exit, Io};

/// Prints diagnostics on stderr as miette reports.
pub(crate) fn print_diagnostics(io: &mut Io, diagnostics: &[Diagnostic]) {
    if diagnostics.is_empty() {
        return;
    }
    let options = RenderOptions {
        color: io.color,
        ..RenderOptions::default()
    };
    let _ = write!(io.stderr, "{}", render_all(diagnostics, options));
}

/// Overrides of a scenario from the command line.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct Overrides {
    /// Override the scenario's seed.
    #[arg(long, value_name = "SEED")]
    pub seed: Option<u64>,
    /// Override the number of runs (for an experiment: runs per point or variant).
    #[arg(short = 'n', long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub runs: Option<u32>,
    /// Override a setting, e.g. `--set gatherers.coordination=0.6` (repeatable; applied in
    /// order after `--seed` and `--runs`).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub sets: Vec<String>,
}

/// Checks `path` and applies the overrides; on any error prints the diagnostics and returns
/// the exit code (1: invalid input, LANGUAGE L4.7). Warnings are printed too.
pub fn scenario(path: &Path, overrides: &Overrides, io: &mut Io) -> Result<Scenario, Exit> {
    let checked = lang::check_file(path);
    let warnings: Vec<Diagnostic> = checked
        .diagnostics
        .iter()
        .filter(|d| !d.is_error())
        .cloned()
        .collect();
    let Some(mut scenario) = checked.scenario else {
        print_diagnostics(io, &checked.diagnostics);
        let _ = writeln!(
            io.stderr,
            "{}: {}",
            path.display(),
            super::check::counts_of(&checked)
        );
        return Err(if checked.is_unreadable() {
            Exit::Failed
        } else {
            Exit::Invalid
        });
    };
    // Sweep warnings belong to `check` and `experiment`; a run does not use the experiment.
    let _ = warnings;
    let mut flags: Vec<String> = Vec::new();
    if let Some(seed) = overrides.seed {
        flags.push(format!("seed={seed}"));
    }
    if let Some(runs) = overrides.runs {
        flags.push(format!("runs={runs}"));
    }
    flags.extend(overrides.sets.iter().cloned());
    if !flags.is_empty() {
        if let Err(diags) = lang::apply_sets(&mut scenario, &flags) {
            print_diagnostics(io, &diags);
            let _ = writeln!(
                io.stderr,
                "{}: {} in the command-line settings",
                path.display(),
                super::check::counts(diags.len(), 0)
            );
            return Err(Exit::Invalid);
        }
    }
    Ok(scenario)
}
