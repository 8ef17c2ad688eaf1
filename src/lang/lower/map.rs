//! Lowering of the `map { … }` block (LANGUAGE L2.1): the size, the primitives with their
//! points, map files (MovingAI, read with a size limit) and inline ASCII maps.

use std::path::PathBuf;
use std::sync::Arc;

use super::{display_path, read_limited, Lowerer, ReadError, Scope, Seen, MAX_MAP_FILE_BYTES};
use crate::diagnostic::{Diagnostic, Location, SourceFile, Span};
use crate::lang::ast::*;
use crate::lang::movingai;
use crate::model::grid::{self, Grid};
use crate::model::param::format_number;
use crate::model::settings::Block;
use crate::model::{self, MapOp, Point, Subject};

impl Lowerer<'_> {
    pub(super) fn map(&mut self, m: &MapBlock) {
        self.origin(Subject::Map, m.frame.keyword.span);
        let mut seen = Seen::new();
        let mut size_span: Option<Span> = None;
        for st in &m.stmts {
            let index = self.s.map.ops.len();
            let op = match st {
                MapStmt::Size {
                    width,
                    height,
                    span,
                } => {
                    if let Some(first) = size_span {
                        self.repeated("the map `size`", *span, first);
                        continue;
                    }
                    size_span = Some(*span);
                    let (Some(w), Some(h)) = (self.side(width), self.side(height)) else {
                        self.map_broken = true;
                        continue;
                    };
                    match grid::check_size(w, h) {
                        Ok(size) => self.s.map.size = Some(size),
                        Err(e) => {
                            self.map_broken = true;
                            let d = model::build::size_diagnostic(&e).located(self.loc(*span));
                            self.error(d);
                        }
                    }
                    continue;
                }
                MapStmt::Setting(st) => {
                    let scope = Scope::of(Block::Map);
                    if let Some((name, value, span)) =
                        self.setting(st, "the `map` block", scope, &mut seen)
                    {
                        self.apply(scope.path(&name), &value, span);
                    }
                    continue;
                }
                MapStmt::Misplaced(mp) => {
                    self.misplaced(mp, "map");
                    continue;
                }
                MapStmt::Junk(_) => continue,
                MapStmt::Wall {
                    from,
                    to,
                    width,
                    span,
                } => {
                    let pts = self.points(index, &[from, to]);
                    let n = match width {
                        None => Some(1),
                        Some(n) => self
                            .whole(
                                n,
                                1,
                                grid::MAX_SIDE as u64,
                                "a wall's width",
                                "e.g. `width 2`",
                            )
                            .map(|n| n as u32),
                    };
                    let (Some(p), Some(n)) = (pts, n) else {
                        continue;
                    };
                    self.origin(Subject::MapOp(index), *span);
                    MapOp::Wall {
                        from: p[0],
                        to: p[1],
                        width: n,
                    }
                }
                MapStmt::Block { from, to, span } | MapStmt::Free { from, to, span } => {
                    let Some(p) = self.points(index, &[from, to]) else {
                        continue;
                    };
                    self.origin(Subject::MapOp(index), *span);
                    if matches!(st, MapStmt::Block { .. }) {
                        MapOp::Block {
                            from: p[0],
                            to: p[1],
                        }
                    } else {
                        MapOp::Free {
                            from: p[0],
                            to: p[1],
                        }
                    }
                }
                MapStmt::Room {
                    from,
                    to,
                    doors,
                    span,
                } => {
                    let mut all = vec![from, to];
                    all.extend(doors.iter());
                    let Some(p) = self.points(index, &all) else {
                        continue;
                    };
                    self.origin(Subject::MapOp(index), *span);
                    MapOp::Room {
                        from: p[0],
                        to: p[1],
                        doors: p[2..].to_vec(),
                    }
                }
                MapStmt::Scatter {
                    count,
                    min,
                    max,
                    span,
                } => {
                    let c = self.whole(
                        count,
                        0,
                        u32::MAX as u64,
                        "the number of scatter blocks",
                        "e.g. `scatter 40 blocks size 2 .. 5`",
                    );
                    let a = self.whole(
                        min,
                        1,
                        grid::MAX_SIDE as u64,
                        "a scatter block's side",
                        "sides of at least 1, e.g. `size 2 .. 5`",
                    );
                    let b = self.whole(
                        max,
                        1,
                        grid::MAX_SIDE as u64,
                        "a scatter block's side",
                        "sides of at least 1, e.g. `size 2 .. 5`",
                    );
                    let (Some(c), Some(a), Some(b)) = (c, a, b) else {
                        continue;
                    };
                    self.origin(Subject::MapOp(index), *span);
                    MapOp::Scatter {
                        count: c as u32,
                        min: a as u32,
                        max: b as u32,
                    }
                }
                MapStmt::File { path, span } => {
                    let Some(grid) = self.map_file(path) else {
                        self.map_broken = true;
                        continue;
                    };
                    self.origin(Subject::MapOp(index), *span);
                    MapOp::File {
                        path: PathBuf::from(&path.node),
                        grid: Arc::new(grid),
                    }
                }
                MapStmt::Ascii { text, span } => {
                    let Some(grid) = self.ascii(text, *span) else {
                        self.map_broken = true;
                        continue;
                    };
                    self.origin(Subject::MapOp(index), *span);
                    MapOp::Ascii {
                        grid: Arc::new(grid),
                    }
                }
            };
            self.s.map.ops.push(op);
        }
    }

    /// A map side: a whole number from 1; huge ones are checked against the size limit.
    fn side(&mut self, n: &NumberLit) -> Option<u64> {
        let v = self.finite(n)?;
        if v.fract() != 0.0 || v < 1.0 {
            let d = Diagnostic::error(
                "hgs::map-size",
                format!(
                    "a map side must be a whole number of cells ≥ 1, not {}",
                    format_number(v)
                ),
            )
            .at(self.loc(n.span), "not a side")
            .with_help("write e.g. `size 100 x 100`");
            self.error(d);
            return None;
        }
        // Sides beyond u64 are certainly beyond the limit; saturate so check_size says so.
        Some(if v >= u64::MAX as f64 {
            u64::MAX
        } else {
            v as u64
        })
    }

    fn whole(
        &mut self,
        n: &NumberLit,
        min: u64,
        max: u64,
        what: &str,
        example: &str,
    ) -> Option<u64> {
        let v = self.finite(n)?;
        if v.fract() != 0.0 || v < min as f64 || v > max as f64 {
            let d = Diagnostic::error(
                "hgs::range",
                format!(
                    "{what} must be a whole number from {min} to {max}, not {}",
                    format_number(v)
                ),
            )
            .at(self.loc(n.span), "out of range")
            .with_help(format!("write {example}"));
            self.error(d);
            return None;
        }
        Some(v as u64)
    }

    /// Converts a primitive's points, recording each one's span as `MapOpPoint(index, k)`.
    fn points(&mut self, index: usize, pts: &[&PointLit]) -> Option<Vec<Point>> {
        let mut out = Vec::with_capacity(pts.len());
        let mut ok = true;
        for (k, p) in pts.iter().enumerate() {
            match self.point(p) {
                Some(q) => {
                    self.origin(Subject::MapOpPoint(index, k), p.span);
                    out.push(q);
                }
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// Loads `file "path"` (relative to the `.hgs` file's directory).
    fn map_file(&mut self, path: &Spanned<String>) -> Option<Grid> {
        let full = self.base_dir.join(&path.node);
        let shown = display_path(&full);
        let bytes = match read_limited(&full, MAX_MAP_FILE_BYTES) {
            Ok(b) => b,
            Err(ReadError::Io(e)) => {
                let d = Diagnostic::error(
                    "hgs::map-file",
                    format!("cannot read the map file `{shown}`: {e}"),
                )
                .at(self.loc(path.span), "this file")
                .with_help("the path is relative to the directory of this `.hgs` file");
                self.error(d);
                return None;
            }
            Err(ReadError::TooLarge) => {
                let d = Diagnostic::error(
                    "hgs::map-file",
                    format!(
                        "the map file `{shown}` is larger than {} MiB",
                        MAX_MAP_FILE_BYTES >> 20
                    ),
                )
                .at(self.loc(path.span), "too large")
                .with_help(format!(
                    "maps are limited to {} cells a side and {} cells in all",
                    grid::MAX_SIDE,
                    grid::MAX_CELLS
                ));
                self.error(d);
                return None;
            }
        };
        let text = match String::from_utf8(bytes) {
            Ok(t) => t,
            Err(e) => {
                let at = e.utf8_error().valid_up_to();
                let lossy = String::from_utf8_lossy(e.as_bytes()).into_owned();
                let map_source = SourceFile::new(shown.clone(), lossy);
                let d = Diagnostic::error("hgs::map-file", format!("the map file `{shown}` is not UTF-8 text"))
                    .at(Location::new(&map_source, Span::new(at, at + 1)), "not UTF-8")
                    .with_related(self.loc(path.span), "loaded here")
                    .with_help("a MovingAI map is plain text: `type octile`, `height H`, `width W`, `map`, then the rows");
                self.error(d);
                return None;
            }
        };
        let map_source = SourceFile::new(shown, text);
        match movingai::parse(&map_source) {
            Ok(g) => Some(g),
            Err(ds) => {
                for d in ds {
                    let d = d.with_related(self.loc(path.span), "loaded here");
                    self.error(d);
                }
                None
            }
        }
    }

    /// Reads an inline `ascii """…"""` map: the non-blank lines, trimmed, are its rows.
    fn ascii(&mut self, text: &Spanned<String>, stmt: Span) -> Option<Grid> {
        let mut rows: Vec<(Span, &str)> = Vec::new();
        let mut offset = text.span.start;
        for line in text.node.split('\n') {
            let trimmed = line.trim();
            if !trimmed.is_empty() {
                let lead = line.len() - line.trim_start().len();
                rows.push((
                    Span::new(offset + lead, offset + lead + trimmed.len()),
                    trimmed,
                ));
            }
            offset += line.len() + 1;
        }
        let Some(first) = rows.first() else {
            let d = Diagnostic::error("hgs::ascii", "this inline map has no rows")
                .at(self.loc(stmt), "empty")
                .with_help("write its rows between the quotes: `.` free, `@` obstacle");
            self.error(d);
            return None;
        };
        let width = first.1.chars().count();
        let height = rows.len();
        if let Err(e) = grid::check_size(width as u64, height as u64) {
            let d = model::build::size_diagnostic(&e).located(self.loc(stmt));
            self.error(d);
            return None;
        }
        let mut free = Vec::with_capacity(width * height);
        let mut ok = true;
        for (k, (span, row)) in rows.iter().enumerate() {
            let n = row.chars().count();
            if n != width {
                ok = false;
                let d = Diagnostic::error("hgs::ascii", format!("row {} of this inline map has {n} cells, but the first row has {width}", k + 1))
                    .at(self.loc(*span), format!("{n} cells"))
                    .with_help("every row of an inline map has the same number of cells (`.` free, `@` obstacle)");
                self.error(d);
                continue;
            }
            free.extend(row.chars().map(movingai::is_free_char));
        }
        if !ok {
            return None;
        }
        Some(Grid::from_cells(width as u32, height as u32, free).expect("size checked above"))
    }
}
