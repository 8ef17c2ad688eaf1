//! `hgsim replay` (LANGUAGE L4.6): one run as a self-contained HTML page that replays it.

use std::path::PathBuf;

use crate::report::html;

use super::load::Overrides;
use super::render::{finish, record, Output};
use super::{Exit, Io};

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
    /// The most kernel events the replay records (default 2000000, and at most 256 MiB of
    /// recorded steps); a longer run is refused with a message.
    #[arg(long, value_name = "N")]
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
            io.stderr,
            "wrote a replay of run {} of \"{}\" ({} events, {}) to {}",
            rec.run,
            crate::diagnostic::escape_controls(&rec.scenario),
            rec.outcome.events,
            html::size_words(page.len()),
            super::console::describe(&options.out)
        );
    }
    exit
}
