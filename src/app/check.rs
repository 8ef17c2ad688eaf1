//! `hgsim check FILE… [--explain]` (LANGUAGE L3.1): parses and validates scenario files.
//!
//! A valid file gets a one-line summary on standard error (and with `--explain` the scenario
//! with every default filled in on standard output, so that `check --explain f > g.hgs` gives
//! a valid file); an invalid one gets every diagnostic on standard error, then a count line.
//! Warnings are shown for valid files too. All files are checked; the exit code is 1 if any
//! is invalid.

use std::path::PathBuf;

use super::{Exit, Io};
use crate::diagnostic::{render_all, RenderOptions};
use crate::lang;
use crate::model::{Role, Scenario};

/// Options of `hgsim check`, parsed from the command line by clap.
#[derive(Debug, Clone, clap::Args)]
pub struct CheckOptions {
    /// Scenario files (`.hgs`).
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Print each scenario with every default filled in, as a valid `.hgs` file.
    #[arg(long)]
    pub explain: bool,
}

pub fn execute(options: &CheckOptions, io: &mut Io) -> Exit {
    let render = RenderOptions {
        color: io.color,
        ..RenderOptions::default()
    };
    let mut exit = Exit::Ok;
    for path in &options.files {
        let checked = lang::check_file(path);
        let name = path.display();
        if !checked.diagnostics.is_empty() {
            let _ = write!(io.stderr, "{}", render_all(&checked.diagnostics, render));
        }
        match &checked.scenario {
            Some(s) => {
                let _ = writeln!(io.stderr, "{name}: ok: {}", summary(s));
                print_skipped(s, io);
                if options.explain {
                    let _ = write!(io.stdout, "{}", lang::explain(s));
                }
            }
            None => {
                // An unreadable file is an I/O error (2); the worst outcome wins.
                if checked.is_unreadable() {
                    exit = Exit::Failed;
                } else if exit == Exit::Ok {
                    exit = Exit::Invalid;
                }
                let _ = writeln!(io.stderr, "{name}: {}", counts_of(&checked));
            }
        }
    }
    exit
}

/// With `-v`: every sweep point that will be skipped, with its reason.
fn print_skipped(s: &Scenario, io: &mut Io) {
    if !io.verbose {
        return;
    }
    for (point, reason) in crate::model::sweep::skipped_point_list(s) {
        let _ = writeln!(io.stderr, "  skipped {point}: {reason}");
    }
}

fn plural(n: u64, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// A count with thousands separated by commas (`49,999`).
pub(crate) fn grouped(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// [`counts`] of a checked file, saying how many were shown when not all were.
pub(crate) fn counts_of(checked: &lang::Checked) -> String {
    let mut s = counts(checked.error_count(), checked.warning_count());
    if checked.hidden_errors + checked.hidden_warnings > 0 {
        s.push_str(&format!(", the first {} shown", checked.shown_count()));
    }
    s
}

/// `N errors[, M warnings]`, as the last line after a file's diagnostics.
pub fn counts(errors: usize, warnings: usize) -> String {
    let count = |n: usize, one: &str, many: &str| {
        format!("{} {}", grouped(n as u64), if n == 1 { one } else { many })
    };
    let mut s = count(errors, "error", "errors");
    if warnings > 0 {
        s.push_str(&format!(", {}", count(warnings, "warning", "warnings")));
    }
    s
}

/// One line: name, map, teams, tasks, runs, and the experiment's points or variants.
pub fn summary(s: &Scenario) -> String {
    let g = &s.grid;
    let teams: Vec<String> = s
        .teams()
        .map(|t| match t.role {
            Role::Hunters => plural(t.count as u64, "hunter", "hunters"),
            Role::Gatherers => plural(t.count as u64, "gatherer", "gatherers"),
            Role::Generalists => plural(t.count as u64, "generalist", "generalists"),
        })
        .collect();
    let tasks = format!(
        "{} ({})",
        plural(s.tasks.count as u64, "task", "tasks"),
        if s.tasks.respawn {
            "respawn"
        } else {
            "no respawn"
        }
    );
    let mut line = format!(
        "scenario \"{}\", map {} × {} with {} free cells, {}, {}, {}",
        crate::diagnostic::escape_controls(&s.name),
        g.width(),
        g.height(),
        g.free_count(),
        teams.join(" + "),
        tasks,
        plural(s.runs as u64, "run", "runs")
    );
    if let Some(e) = &s.experiment {
        let runs = e.runs.map_or(String::new(), |r| {
            format!(", {}", plural(r as u64, "run", "runs"))
        });
        if e.varies.is_empty() {
            line.push_str(&format!(
                "; experiment: {}, {}{runs}",
                plural(e.variants.len() as u64, "variant", "variants"),
                plural(e.tests.len() as u64, "test", "tests")
            ));
        } else {
            let skipped = crate::model::sweep::skipped_points(s);
            let skipped = if skipped > 0 {
                format!(
                    " ({skipped} skipped, where the varied settings break a rule together; \
                     -v lists them)"
                )
            } else {
                String::new()
            };
            line.push_str(&format!(
                "; experiment: {}{skipped}{runs}",
                plural(e.point_count(), "point", "points")
            ));
        }
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(files: &[&str], explain: bool) -> (Exit, String, String) {
        let mut out = Vec::new();
        let mut err = Vec::new();
        let exit = {
            let mut io = Io {
                stdout: &mut out,
                stderr: &mut err,
                color: false,
                terminal: false,
                verbose: false,
            };
            let options = CheckOptions {
                files: files.iter().map(PathBuf::from).collect(),
                explain,
            };
            execute(&options, &mut io)
        };
        (
            exit,
            String::from_utf8(out).unwrap(),
            String::from_utf8(err).unwrap(),
        )
    }

    #[test]
    fn a_missing_file_is_an_io_error_with_a_message_naming_it() {
        // LANGUAGE L4.7: exit 2 for an I/O error.
        let (exit, out, err) = run(&["no/such/file.hgs"], false);
        assert_eq!(exit, Exit::Failed);
        assert!(out.is_empty());
        assert!(err.contains("cannot read `no/such/file.hgs`"), "{err}");
        assert!(err.contains("no/such/file.hgs: 1 error"), "{err}");
    }

    /// Regression (issue 12): 49,999 errors were summed up as "101 errors".
    #[test]
    fn the_summary_counts_every_error_and_says_how_many_were_shown() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("many.hgs");
        let mut text = String::from("scenario \"s\" {\n");
        for k in 0..49_999 {
            text.push_str(&format!("  bogus{k} 1\n"));
        }
        text.push_str("  map { size 20 x 20 } hunters { count 1 } gatherers { count 1 }\n}\n");
        std::fs::write(&path, text).unwrap();
        let (exit, _, err) = run(&[path.to_str().unwrap()], false);
        assert_eq!(exit, Exit::Invalid);
        let last = err.lines().last().unwrap();
        assert!(
            last.ends_with("many.hgs: 49,999 errors, the first 100 shown"),
            "{last}"
        );
        assert_eq!(grouped(1_234_567), "1,234,567");
        assert_eq!(grouped(999), "999");
    }
}
