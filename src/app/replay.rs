//! `hgsim replay` (LANGUAGE L4.6): one run as a self-contained HTML page that replays it.

use std::path::PathBuf;

use crate::report::html;

use super::load::Overrides;
use super::render::{finish, record};
use super::{Exit, Io};

/// The most kernel events a replay holds: a page beyond this would be too large to open
/// comfortably (the paper's standard mission has about 8 000).
pub const MAX_EVENTS: u64 = 2_000_000;

/// Validated options of `hgsim replay`.
#[derive(Debug, Clone)]
pub struct ReplayOptions {
    pub file: PathBuf,
    pub overrides: Overrides,
    pub run: u32,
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
            io.stdout,
            "wrote a replay of run {} of \"{}\" ({} events, {}) to {}",
            rec.run,
            rec.scenario,
            rec.outcome.events,
            html::size_words(page.len()),
            options.out.display()
        );
    }
    exit
}
