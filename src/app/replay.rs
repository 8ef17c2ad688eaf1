//! `hgsim replay` (LANGUAGE L4.6): one run as a self-contained HTML page that replays it.

use std::path::PathBuf;

use crate::report::html;

use super::load::Overrides;
use super::render::{finish, record, Output};
use super::{Exit, Io};

/// Validated options of `hgsim replay`.
#[derive(Debug, Clone)]
pub struct ReplayOptions {
    pub file: PathBuf,
    pub overrides: Overrides,
    pub run: u32,
    pub out: PathBuf,
    /// The most kernel events the replay records; `None`:
    /// [`crate::report::budget::DEFAULT_MAX_EVENTS`]. (Flag to wire: `--max-events N`.)
    pub max_events: Option<u64>,
}

pub fn execute(options: &ReplayOptions, io: &mut Io) -> Exit {
    let (rec, pending) = match record(
        &options.file,
        &options.overrides,
        options.run,
        &Output {
            path: &options.out,
            what: "replay",
            max_events: options.max_events,
        },
        |_, _| Ok(()),
        io,
    ) {
        Ok(r) => r,
        Err(exit) => return exit,
    };
    let page = html::page(&rec);
    let exit = finish(pending, page.as_bytes(), "replay", io);
    if exit == Exit::Ok {
        let _ = writeln!(
            io.stdout,
            "wrote a replay of run {} of \"{}\" ({} events, {}) to {}",
            rec.run,
            crate::diagnostic::escape_controls(&rec.scenario),
            rec.outcome.events,
            html::size_words(page.len()),
            options.out.display()
        );
    }
    exit
}
