//! Painting one primitive each (LANGUAGE L2.1): walls, blocks and free areas, rooms with
//! doors, scattered blocks, and copied maps. Each checks its own arguments, reports what is
//! wrong with the primitive it paints, and spends from the map's work budget.

use crate::diagnostic::Diagnostic;
use crate::rng::RngExt;

use super::super::limits::{MAX_MAP_WORK, MAX_SCATTER_BLOCKS, SCATTER_TRIES};
use super::super::param::format_percent;
use super::super::{Grid, MapOp, Point, Subject};
use super::geometry::{on_room_border, rect, wall_cells};
use super::{Canvas, Flow, MapProblem};

/// Whether an operation's two corner points lie on the map; each one outside is reported.
fn corners_inside(c: &mut Canvas, i: usize, from: Point, to: Point, what: &str) -> bool {
    let mut ok = true;
    for (k, p) in [(0, from), (1, to)] {
        if !c.inside(p) {
            let problem = c.outside(i, k, p, what);
            c.problems.push(problem);
            ok = false;
        }
    }
    ok
}

fn too_much_work(i: usize) -> MapProblem {
    MapProblem::new(
        Subject::MapOp(i),
        Diagnostic::error(
            "hgs::map-work",
            format!("building this map takes more than {MAX_MAP_WORK} cell writes"),
        )
        .with_label("the work budget runs out here")
        .with_help("use fewer or smaller primitives (a large map belongs in a `file`); see the limits in docs/language.md"),
    )
}

/// Spends `n` units of primitive `i`'s work, or reports that the budget ran out.
fn spend(c: &mut Canvas, i: usize, n: u64) -> Result<(), Flow> {
    if c.spend(n) {
        Ok(())
    } else {
        c.problems.push(too_much_work(i));
        Err(Flow::Stop)
    }
}

/// `wall A to B [width N]`.
pub(super) fn wall(c: &mut Canvas, i: usize, from: Point, to: Point, n: u32) -> Flow {
    if !corners_inside(c, i, from, to, "wall") {
        return Flow::Next;
    }
    if n == 0 {
        c.problems.push(MapProblem::new(
            Subject::MapOp(i),
            Diagnostic::error("hgs::range", "a wall must be at least 1 cell wide")
                .with_label("width 0")
                .with_help("leave `width` out for a one-cell wall, or give `width 2` or more"),
        ));
        return Flow::Next;
    }
    let steep = (to.y - from.y).abs() >= (to.x - from.x).abs();
    let shift = n as i64 - 1;
    let (fx, fy) = if steep {
        (from.x + shift, from.y)
    } else {
        (from.x, from.y + shift)
    };
    let (tx, ty) = if steep {
        (to.x + shift, to.y)
    } else {
        (to.x, to.y + shift)
    };
    if !c.inside(Point::new(fx, fy)) || !c.inside(Point::new(tx, ty)) {
        let dir = if steep { "right (+x)" } else { "down (+y)" };
        let (width, height) = (c.width, c.height);
        c.problems.push(MapProblem::new(
            Subject::MapOp(i),
            Diagnostic::error("hgs::map-bounds", format!("this wall, {n} cells wide, reaches outside the {width} × {height} map"))
                .with_label(format!("its copies are shifted {dir} past the edge"))
                .with_help(format!("`width N` thickens a wall by N − 1 copies shifted {dir}; make it thinner or move it")),
        ));
        return Flow::Next;
    }
    let len = (to.x - from.x).abs().max((to.y - from.y).abs()) as u64 + 1;
    if let Err(stop) = spend(c, i, len * n as u64) {
        return stop;
    }
    for p in wall_cells(from, to, n) {
        c.grid.set_free_at(p, false);
    }
    Flow::Next
}

/// `block A to B` (`free` false) and `free A to B` (`free` true).
pub(super) fn area(c: &mut Canvas, i: usize, from: Point, to: Point, free: bool) -> Flow {
    let what = if free { "free area" } else { "block" };
    if !corners_inside(c, i, from, to, what) {
        return Flow::Next;
    }
    let (x0, y0, x1, y1) = rect(from, to);
    if let Err(stop) = spend(c, i, ((x1 - x0 + 1) * (y1 - y0 + 1)) as u64) {
        return stop;
    }
    c.grid.fill_rect(x0, y0, x1, y1, free);
    Flow::Next
}

/// `room A to B door D …`: the border is walls, each door a free cell of the border.
pub(super) fn room(c: &mut Canvas, i: usize, from: Point, to: Point, doors: &[Point]) -> Flow {
    let mut ok = corners_inside(c, i, from, to, "room");
    for (k, d) in doors.iter().enumerate() {
        if !on_room_border(from, to, *d) {
            ok = false;
            c.problems.push(MapProblem::new(
                Subject::MapOpPoint(i, 2 + k),
                Diagnostic::error("hgs::room-door", format!("the door {d} is not on the room's wall"))
                    .with_label("not on the border of the room")
                    .with_help(format!("a door is a cell of the room's border: x is {} or {}, or y is {} or {}, within the corners", from.x.min(to.x), from.x.max(to.x), from.y.min(to.y), from.y.max(to.y))),
            ));
        }
    }
    if !ok {
        return Flow::Next;
    }
    let (x0, y0, x1, y1) = rect(from, to);
    if let Err(stop) = spend(
        c,
        i,
        2 * ((x1 - x0 + 1) + (y1 - y0 + 1)) as u64 + doors.len() as u64,
    ) {
        return stop;
    }
    for x in x0..=x1 {
        c.grid.set_free_at(Point::new(x, y0), false);
        c.grid.set_free_at(Point::new(x, y1), false);
    }
    for y in y0..=y1 {
        c.grid.set_free_at(Point::new(x0, y), false);
        c.grid.set_free_at(Point::new(x1, y), false);
    }
    for d in doors {
        c.grid.set_free_at(*d, true);
    }
    Flow::Next
}

/// `scatter N blocks size a .. b`: blocks drawn from the map stream, never over a fixed start
/// (a block whose every draw covers one is left out, with a warning). With the map's
/// `density D` it stops at the first block after which obstacles cover at least D of the
/// map's cells: the draws are those without `density`, so a sparser map's blocks are the
/// first blocks of a denser one (a sweep over D compares nested maps).
pub(super) fn scatter(
    c: &mut Canvas,
    i: usize,
    count: u32,
    (min, max): (u32, u32),
    density: Option<f64>,
) -> Flow {
    let (width, height) = (c.width, c.height);
    if min == 0 || min > max {
        c.problems.push(MapProblem::new(
            Subject::MapOp(i),
            Diagnostic::error(
                "hgs::scatter",
                format!("scatter block sides `{min} .. {max}` are not a range of sides ≥ 1"),
            )
            .with_label("bad block size")
            .with_help("write the smallest and largest side, at least 1, e.g. `size 2 .. 5`"),
        ));
        return Flow::Next;
    }
    if max > width || max > height {
        c.problems.push(MapProblem::new(
            Subject::MapOp(i),
            Diagnostic::error("hgs::map-bounds", format!("scatter blocks up to {max} cells a side do not fit in the {width} × {height} map"))
                .with_label("blocks too large")
                .with_help(format!("make the largest side at most {}", width.min(height))),
        ));
        return Flow::Next;
    }
    let cells = width as u64 * height as u64;
    if count as u64 > cells.min(MAX_SCATTER_BLOCKS) {
        c.problems.push(MapProblem::new(
            Subject::MapOp(i),
            Diagnostic::error("hgs::scatter", format!("`scatter {count} blocks` is more blocks than this map can take"))
                .with_label("too many blocks")
                .with_help(format!("scatter at most {} blocks here (the map's cell count, and never more than {MAX_SCATTER_BLOCKS})", cells.min(MAX_SCATTER_BLOCKS))),
        ));
        return Flow::Next;
    }
    // Obstacle cells wanted and had, when the map asks for a density.
    let mut fill = match density {
        None => None,
        Some(d) => {
            if let Err(stop) = spend(c, i, cells) {
                return stop;
            }
            let target = (d * cells as f64).ceil() as u64;
            Some((target, c.grid.obstacle_count() as u64))
        }
    };
    let mut skipped = 0u32;
    for _ in 0..count {
        if fill.is_some_and(|(target, had)| had >= target) {
            break;
        }
        let mut placed = None;
        for _ in 0..SCATTER_TRIES {
            // The draw order is part of the language (LANGUAGE L2.1, docs/language.md).
            let bw = c.rng.random_range(min..=max);
            let bh = c.rng.random_range(min..=max);
            let x = c.rng.random_range(0..=width - bw) as i64;
            let y = c.rng.random_range(0..=height - bh) as i64;
            if let Err(stop) = spend(c, i, 1 + c.starts.len() as u64) {
                return stop;
            }
            let covers = c
                .starts
                .iter()
                .any(|p| p.x >= x && p.x < x + bw as i64 && p.y >= y && p.y < y + bh as i64);
            if !covers {
                placed = Some((x, y, bw as i64, bh as i64));
                break;
            }
        }
        match placed {
            Some((x, y, bw, bh)) => {
                if let Err(stop) = spend(c, i, (bw * bh) as u64) {
                    return stop;
                }
                if let Some((_, had)) = fill.as_mut() {
                    *had += free_cells(&c.grid, x, y, bw, bh);
                }
                c.grid.fill_rect(x, y, x + bw - 1, y + bh - 1, false);
            }
            None => skipped += 1,
        }
    }
    if skipped > 0 {
        c.warnings.push(MapProblem::new(
            Subject::MapOp(i),
            Diagnostic::warning("hgs::scatter", format!("{skipped} of {count} scatter blocks were left out: every one of their {SCATTER_TRIES} draws covered a fixed start cell"))
                .with_label("fewer blocks than asked")
                .with_help("use smaller blocks or fewer fixed start cells, or accept the sparser map"),
        ));
    }
    if let (Some((target, had)), Some(d)) = (fill, density) {
        if had < target {
            let reached = had as f64 / cells as f64;
            c.warnings.push(MapProblem::new(
                Subject::MapOp(i),
                Diagnostic::warning("hgs::scatter", format!(
                    "`scatter {count} blocks` made obstacles of {}% of the map's cells, short of the map's `density {}%`",
                    format_percent(reached), format_percent(d)
                ))
                .with_label("too few blocks for the density")
                .with_help("give more blocks (with `density`, N is only the most drawn), e.g. `scatter 10000 blocks`"),
            ));
        }
    }
    Flow::Next
}

/// How many cells of the `bw × bh` rectangle at (x, y) are free.
fn free_cells(g: &Grid, x: i64, y: i64, bw: i64, bh: i64) -> u64 {
    let mut n = 0;
    for yy in y..y + bh {
        for xx in x..x + bw {
            n += g.is_free_at(Point::new(xx, yy)) as u64;
        }
    }
    n
}

/// `file "….map"` and `ascii """…"""`: the map `g` copied from the top-left corner.
pub(super) fn copy(c: &mut Canvas, i: usize, op: &MapOp, g: &Grid) -> Flow {
    let what = if matches!(op, MapOp::File { .. }) {
        "map file"
    } else {
        "inline map"
    };
    let (width, height) = (c.width, c.height);
    if g.width() > width || g.height() > height {
        c.problems.push(MapProblem::new(
            Subject::MapOp(i),
            Diagnostic::error("hgs::map-size", format!("this {what} is {} × {}, larger than the {width} × {height} map", g.width(), g.height()))
                .with_label("does not fit")
                .with_help(format!("make `size` at least {} x {}, or leave `size` out to take the size of the first map", g.width(), g.height())),
        ));
        return Flow::Next;
    }
    if let Err(stop) = spend(c, i, g.len() as u64) {
        return stop;
    }
    for y in 0..g.height() {
        for x in 0..g.width() {
            let p = Point::new(x as i64, y as i64);
            c.grid.set_free_at(p, g.is_free_at(p));
        }
    }
    Flow::Next
}
