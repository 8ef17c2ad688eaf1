//! `hgsim map` (LANGUAGE L4.6). To be written with the path module.

use std::path::PathBuf;

use super::{Exit, Io};

pub struct MapOptions {
    pub file: PathBuf,
    pub moves: Option<String>,
    pub distance: Option<Vec<String>>,
}

pub fn execute(_options: &MapOptions, io: &mut Io) -> Exit {
    let _ = writeln!(io.stderr, "hgsim map: not built yet");
    Exit::Failed
}
use std::io::Write;
