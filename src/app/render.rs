//! `hgsim render` (LANGUAGE L4.6): an SVG picture of one run at one time.

use std::path::PathBuf;

use crate::kernel::Tick;
use crate::model::time_to_ticks;
use crate::report::budget::{RecordBudget, DEFAULT_MAX_EVENTS};
use crate::report::replay::Recording;
use crate::report::svg::{self, time_units};

use super::console::Destination;
use super::load::{self, Overrides};
use super::{Exit, Io};

/// Options of `hgsim render`, parsed from the command line by clap.
#[derive(Debug, Clone, clap::Args)]
pub struct RenderOptions {
    /// A scenario file (`.hgs`).
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    #[command(flatten)]
    pub overrides: Overrides,
    /// Which run (from 0).
    #[arg(long, value_name = "K", default_value_t = 0)]
    pub run: u32,
    /// The time to show, in time units [default: the mission's end].
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub at: Option<f64>,
    /// The SVG file to write (whole or not at all; `-`: standard output).
    #[arg(short, long, value_name = "FILE")]
    pub out: PathBuf,
    /// The most kernel events the recording behind the picture holds (default 2000000, and
    /// at most 256 MiB of recorded steps); a longer run is refused with a message.
    #[arg(long, value_name = "N")]
    pub max_events: Option<u64>,
}

/// What `record` makes: the file, what it is (for messages) and the recording's budget.
pub(crate) struct Output<'a> {
    pub path: &'a std::path::Path,
    pub what: &'a str,
    pub max_events: Option<u64>,
}

/// Checks the scenario, the run number and the output path, then records the run: the steps
/// `hgsim render` and `hgsim replay` share. Every failure has been reported when it returns
/// `Err`; nothing has been written.
pub(crate) fn record(
    file: &std::path::Path,
    overrides: &Overrides,
    run: u32,
    out: &Output,
    check: impl FnOnce(&crate::model::Scenario, &mut Io) -> Result<(), Exit>,
    io: &mut Io,
) -> Result<(Recording, Destination), Exit> {
    let scenario = load::scenario(file, overrides, io)?;
    if run >= scenario.runs {
        let _ = writeln!(
            io.stderr,
            "error: --run {run} is beyond the scenario's {} run(s) (runs are numbered from 0)",
            scenario.runs
        );
        return Err(Exit::Invalid);
    }
    check(&scenario, io)?;
    let Output {
        path: out,
        what,
        max_events,
    } = *out;
    // Reserve the output before the work: an unwritable path fails at once, and the file
    // appears whole or not at all (LANGUAGE L4.7).
    let pending = match Destination::reserve(out) {
        Ok(p) => p,
        Err(e) => {
            let _ = writeln!(
                io.stderr,
                "error: cannot write the {what} to {}: {e}",
                out.display()
            );
            return Err(Exit::Failed);
        }
    };
    let mut budget = RecordBudget::new(max_events.unwrap_or(DEFAULT_MAX_EVENTS));
    match Recording::record_within(&scenario, run, &mut budget, &format!("a {what}")) {
        Ok(rec) => Ok((rec, pending)),
        Err(e) => {
            let _ = writeln!(io.stderr, "error: {e}");
            Err(Exit::Failed)
        }
    }
}

/// Writes and commits a reserved output.
pub(crate) fn finish(mut pending: Destination, contents: &[u8], what: &str, io: &mut Io) -> Exit {
    let path = pending.describe();
    if let Err(e) = pending.write(contents, io).and_then(|()| pending.commit()) {
        let _ = writeln!(io.stderr, "error: cannot write the {what} to {path}: {e}");
        return Exit::Failed;
    }
    Exit::Ok
}

pub fn execute(options: &RenderOptions, io: &mut Io) -> Exit {
    let mut at: Option<Tick> = None;
    let check = |scenario: &crate::model::Scenario, io: &mut Io| {
        if let Some(t) = options.at {
            if !t.is_finite() || t < 0.0 {
                let _ = writeln!(
                    io.stderr,
                    "error: --at {t} is not a time: give a number of time units from 0 to the horizon ({})",
                    time_units(scenario.horizon_ticks())
                );
                return Err(Exit::Invalid);
            }
            let ticks = time_to_ticks(t);
            if ticks > scenario.horizon_ticks() {
                let _ = writeln!(
                    io.stderr,
                    "error: --at {t} is beyond the horizon of scenario \"{}\" ({} time units)",
                    scenario.name,
                    time_units(scenario.horizon_ticks())
                );
                return Err(Exit::Invalid);
            }
            at = Some(ticks);
        }
        Ok(())
    };
    let (rec, pending) = match record(
        &options.file,
        &options.overrides,
        options.run,
        &Output {
            path: &options.out,
            what: "picture",
            max_events: options.max_events,
        },
        check,
        io,
    ) {
        Ok(r) => r,
        Err(exit) => return exit,
    };
    let t = at.unwrap_or(rec.end);
    let snap = rec.snapshot_at(t);
    let picture = svg::render(&rec, &snap);
    let exit = finish(pending, picture.as_bytes(), "picture", io);
    if exit == Exit::Ok {
        let _ = writeln!(
            io.stderr,
            "wrote run {} of \"{}\" at t = {} to {}",
            rec.run,
            crate::diagnostic::escape_controls(&rec.scenario),
            time_units(t),
            super::console::describe(&options.out)
        );
    }
    exit
}
