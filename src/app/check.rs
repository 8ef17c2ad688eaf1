//! `hgsim check` (LANGUAGE L3.1). To be written by the language front end.

use std::path::PathBuf;

use super::{Exit, Io};

pub struct CheckOptions {
    pub files: Vec<PathBuf>,
    pub explain: bool,
}

pub fn execute(_options: &CheckOptions, io: &mut Io) -> Exit {
    let _ = writeln!(io.stderr, "hgsim check: not built yet");
    Exit::Failed
}
use std::io::Write;
