//! `hgsim map` (LANGUAGE L4.6): facts about a map — size, free cells, connected regions —
//! and the shortest path length between two cells, printed last on its line.

use std::path::PathBuf;

use crate::diagnostic::SourceFile;
use crate::lang::movingai;
use crate::model::{Grid, Moves, Point};
use crate::world::paths;

use super::load::{self, Overrides};
use super::{Exit, Io};

/// Options of `hgsim map`, parsed from the command line by clap.
#[derive(Debug, Clone, clap::Args)]
pub struct MapOptions {
    /// A MovingAI `.map` file or a `.hgs` scenario.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Move model for regions and distances [default: the scenario's, or 8 for a `.map`].
    #[arg(long, value_name = "4|8", value_parser = ["4", "8"])]
    pub moves: Option<String>,
    /// Shortest path length between two cells, written `X,Y X,Y`.
    #[arg(long, num_args = 2, value_names = ["X,Y", "X,Y"], allow_hyphen_values = true)]
    pub distance: Option<Vec<String>>,
}

fn parse_cell(text: &str) -> Result<Point, String> {
    let parts: Vec<&str> = text
        .trim()
        .trim_start_matches('(')
        .trim_end_matches(')')
        .split(',')
        .collect();
    if let [x, y] = parts.as_slice() {
        if let (Ok(x), Ok(y)) = (x.trim().parse::<i64>(), y.trim().parse::<i64>()) {
            return Ok(Point::new(x, y));
        }
    }
    Err(format!("`{text}` is not a cell: write it as X,Y, e.g. 3,4"))
}

pub fn execute(options: &MapOptions, io: &mut Io) -> Exit {
    let is_movingai = options.file.extension().is_some_and(|e| e == "map");
    let (grid, scenario_moves): (Grid, Moves) = if is_movingai {
        let bytes = match std::fs::read(&options.file) {
            Ok(b) => b,
            Err(e) => {
                let _ = writeln!(
                    io.stderr,
                    "error: cannot read {}: {e}",
                    options.file.display()
                );
                return Exit::Failed;
            }
        };
        let source = SourceFile::new(
            options.file.display().to_string(),
            String::from_utf8_lossy(&bytes).into_owned(),
        );
        match movingai::parse(&source) {
            Ok(g) => (g, Moves::Eight),
            Err(diags) => {
                load::print_diagnostics(io, &diags);
                return Exit::Invalid;
            }
        }
    } else {
        match load::scenario(&options.file, &Overrides::default(), io) {
            Ok(s) => ((*s.grid).clone(), s.map.moves),
            Err(exit) => return exit,
        }
    };
    let moves = match options.moves.as_deref() {
        None => scenario_moves,
        Some("4") => Moves::Four,
        Some("8") => Moves::Eight,
        Some(other) => {
            let _ = writeln!(io.stderr, "error: --moves {other}: use 4 or 8");
            return Exit::Invalid;
        }
    };
    // Judge the cells before printing anything: output is whole or not at all.
    let mut cells = Vec::new();
    for c in options.distance.iter().flatten() {
        let p = match parse_cell(c) {
            Ok(p) => p,
            Err(e) => {
                let _ = writeln!(io.stderr, "error: --distance: {e}");
                return Exit::Invalid;
            }
        };
        match grid.index(p) {
            Some(i) if grid.is_free(i) => cells.push((p, i)),
            Some(_) => {
                let _ = writeln!(io.stderr, "error: --distance: {p} is an obstacle");
                return Exit::Invalid;
            }
            None => {
                let _ = writeln!(
                    io.stderr,
                    "error: --distance: {p} is outside the {} x {} map",
                    grid.width(),
                    grid.height()
                );
                return Exit::Invalid;
            }
        }
    }
    let (_, regions) = paths::regions(&grid, moves);
    let largest = regions.iter().copied().max().unwrap_or(0);
    let mut text = String::new();
    use std::fmt::Write as _;
    let _ = writeln!(text, "map: {}", options.file.display());
    let _ = writeln!(
        text,
        "size: {} x {} ({} cells)",
        grid.width(),
        grid.height(),
        grid.len()
    );
    let _ = writeln!(text, "free cells: {}", grid.free_count());
    let _ = writeln!(text, "obstacle cells: {}", grid.obstacle_count());
    let _ = writeln!(
        text,
        "connected regions ({}-connected): {} (largest {} cells)",
        moves.count(),
        regions.len(),
        largest
    );
    if let [(p, a), (q, b)] = cells.as_slice() {
        let length = paths::distance(&grid, moves, *a, *b);
        let shown = length.map_or("none".to_string(), |d| format!("{d}"));
        let _ = writeln!(text, "distance {p} -> {q}: {shown}");
    }
    if io.stdout.write_all(text.as_bytes()).is_err() {
        return Exit::Failed;
    }
    Exit::Ok
}
