//! `hgsim replay` (LANGUAGE L4.6): one run as a self-contained HTML page that replays it.

use std::path::PathBuf;

use crate::report::html;

use super::load::Overrides;
use super::render::{finish, record};
use super::{Exit, Io};

/// The most kernel events a replay holds: a page beyond this would be too large to open
/// comfortably (the paper's standard mission has about 8 000).
pub const MAX_EVENTS: u64 = 2_000_000;

/// Options of `hgsim replay`, parsed from the command line by clap.
#[derive(Debug, Clone, clap::Args)]
pub struct ReplayOptions {
    /// A scenario file (`.hgs`).
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    #[command(flatten)]
    pub overrides: Overrides,
    /// Which run (from 0).
    #[arg(long, value_name = "K", default_value_t = 0)]
    pub run: u32,
    /// The HTML file to write (whole or not at all; `-`: standard output).
    #[arg(short, long, value_name = "FILE")]
    pub out: PathBuf,
}

pub fn execute(options: &ReplayOptions, io: &mut Io) -> Exit {
    let (rec, pending) = match record(
        &options.file,
        &options.overrides,
        options.run,
        &options.out,
        "replay",
        |_, _| Ok(()),
        io,
    ) {
        Ok(r) => r,
        Err(exit) => return exit,
    };
    if rec.outcome.events > MAX_EVENTS {
        let _ = writeln!(
            io.stderr,
            "error: run {} of \"{}\" has {} events, more than a replay holds ({MAX_EVENTS}); shorten it, e.g. --set horizon=…",
            rec.run, rec.scenario, rec.outcome.events
        );
        return Exit::Invalid;
    }
    let page = html::page(&rec);
    let exit = finish(pending, page.as_bytes(), "replay", io);
    if exit == Exit::Ok {
        let _ = writeln!(
            io.stderr,
            "wrote a replay of run {} of \"{}\" ({} events, {}) to {}",
            rec.run,
            rec.scenario,
            rec.outcome.events,
            html::size_words(page.len()),
            super::console::describe(&options.out)
        );
    }
    exit
}
