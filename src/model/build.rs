//! Building the true grid from a map description (LANGUAGE L2.1; MODEL M1.1, M9.4).
//!
//! [`build_grid`] is a pure function of the [`MapSpec`], the scenario seed (for `scatter`) and
//! the fixed start cells (which `scatter` never covers): the same inputs give the same grid,
//! so a `--set seed=…` or a sweep over starts rebuilds exactly what the file would. Primitives
//! apply in order, later ones over earlier ones. Problems are returned with the [`Subject`]
//! they concern; the caller turns subjects into source locations.

use crate::diagnostic::Diagnostic;
use crate::rng::{map_stream, RngExt};

use super::grid::{self, Grid, SizeError};
use super::limits::{MAX_MAP_OPS, MAX_MAP_WORK, MAX_SCATTER_BLOCKS, SCATTER_TRIES};
use super::{MapOp, MapSpec, Point, Subject};

/// A problem with the map, and what it concerns.
#[derive(Debug, Clone)]
pub struct MapProblem {
    pub subject: Subject,
    pub diagnostic: Diagnostic,
}

impl MapProblem {
    fn new(subject: Subject, diagnostic: Diagnostic) -> MapProblem {
        MapProblem {
            subject,
            diagnostic,
        }
    }
}

/// A built grid with the warnings building it gave (e.g. scatter blocks skipped).
#[derive(Debug, Clone)]
pub struct BuiltMap {
    pub grid: Grid,
    pub warnings: Vec<MapProblem>,
}

/// The map's size: `size W x H` if declared, else the size of the first `file` or `ascii`.
pub fn map_size(map: &MapSpec) -> Option<(u32, u32)> {
    map.size.or_else(|| {
        map.ops.iter().find_map(|op| match op {
            MapOp::File { grid, .. } | MapOp::Ascii { grid } => Some((grid.width(), grid.height())),
            _ => None,
        })
    })
}

/// The cells of the all-octant integer Bresenham line from `a` to `b`, both included, in order
/// from `a` (MODEL M9.4: `err = dx − dy; e2 = 2·err; step x if e2 ≥ −dy; step y if e2 ≤ dx`).
/// Coordinates are taken as i128 internally so that no pair of i64 points can overflow.
pub fn bresenham(a: Point, b: Point) -> impl Iterator<Item = Point> {
    let (x1, y1) = (b.x as i128, b.y as i128);
    let dx = (x1 - a.x as i128).abs();
    let dy = (y1 - a.y as i128).abs();
    let sx = if a.x <= b.x { 1 } else { -1 };
    let sy = if a.y <= b.y { 1 } else { -1 };
    let mut x = a.x as i128;
    let mut y = a.y as i128;
    let mut err = dx - dy;
    let mut done = false;
    std::iter::from_fn(move || {
        if done {
            return None;
        }
        let here = Point::new(x as i64, y as i64);
        if x == x1 && y == y1 {
            done = true;
        } else {
            let e2 = 2 * err;
            if e2 >= -dy {
                err -= dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
        }
        Some(here)
    })
}

/// The cells of `wall A to B width N`: the Bresenham line and N − 1 copies shifted by
/// +1 … +(N − 1) in x when the line is steep (|dy| ≥ |dx|), in y otherwise (LANGUAGE L2.1).
pub fn wall_cells(from: Point, to: Point, width: u32) -> Vec<Point> {
    let steep = (to.y - from.y).unsigned_abs() >= (to.x - from.x).unsigned_abs();
    let line: Vec<Point> = bresenham(from, to).collect();
    let mut cells = Vec::with_capacity(line.len() * width as usize);
    for k in 0..width as i64 {
        cells.extend(line.iter().map(|p| {
            if steep {
                Point::new(p.x + k, p.y)
            } else {
                Point::new(p.x, p.y + k)
            }
        }));
    }
    cells
}

/// The corners of a rectangle given by two opposite corners in either order.
fn rect(a: Point, b: Point) -> (i64, i64, i64, i64) {
    (a.x.min(b.x), a.y.min(b.y), a.x.max(b.x), a.y.max(b.y))
}

/// Whether `p` lies on the border of the rectangle with corners `a`, `b`.
pub fn on_room_border(a: Point, b: Point, p: Point) -> bool {
    let (x0, y0, x1, y1) = rect(a, b);
    let inside = (x0..=x1).contains(&p.x) && (y0..=y1).contains(&p.y);
    inside && (p.x == x0 || p.x == x1 || p.y == y0 || p.y == y1)
}

struct Painter {
    grid: Grid,
    work: u64,
}

impl Painter {
    /// Counts `n` units of work; false once the budget is spent.
    fn spend(&mut self, n: u64) -> bool {
        self.work = self.work.saturating_add(n);
        self.work <= MAX_MAP_WORK
    }

    fn fill(&mut self, a: Point, b: Point, free: bool) {
        let (x0, y0, x1, y1) = rect(a, b);
        self.grid.fill_rect(x0, y0, x1, y1, free);
    }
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

/// Builds the grid. `fixed_starts` are the cells of every team's `start (x, y) …`.
pub fn build_grid(
    map: &MapSpec,
    seed: u64,
    fixed_starts: &[Point],
) -> Result<BuiltMap, Vec<MapProblem>> {
    let mut problems = Vec::new();
    let mut warnings = Vec::new();
    if map.ops.len() > MAX_MAP_OPS {
        problems.push(MapProblem::new(
            Subject::Map,
            Diagnostic::error(
                "hgs::map-work",
                format!(
                    "this map has {} primitives, more than {MAX_MAP_OPS}",
                    map.ops.len()
                ),
            )
            .with_label("too many primitives")
            .with_help("a map this detailed belongs in a MovingAI `file`"),
        ));
        return Err(problems);
    }
    let Some((width, height)) = map_size(map) else {
        problems.push(MapProblem::new(
            Subject::Map,
            Diagnostic::error("hgs::map-size", "the map has no size")
                .with_label("no `size`, `file` or `ascii` in this map")
                .with_help("declare it, e.g. `size 100 x 100`, or load a map with `file \"….map\"` or `ascii \"\"\"…\"\"\"`"),
        ));
        return Err(problems);
    };
    let grid = match Grid::new(width as u64, height as u64) {
        Ok(g) => g,
        Err(e) => {
            problems.push(MapProblem::new(Subject::Map, size_diagnostic(&e)));
            return Err(problems);
        }
    };
    let (w, h) = (width as i64, height as i64);
    let inside = |p: Point| p.x >= 0 && p.y >= 0 && p.x < w && p.y < h;
    let outside = |i: usize, k: usize, p: Point, what: &str| {
        MapProblem::new(
            Subject::MapOpPoint(i, k),
            Diagnostic::error(
                "hgs::map-bounds",
                format!("this {what} reaches outside the {width} × {height} map"),
            )
            .with_label(format!("{p} is outside"))
            .with_help(format!(
                "cells run from (0, 0) to ({}, {}) (docs/model.md, “Space and time”)",
                w - 1,
                h - 1
            )),
        )
    };
    let mut painter = Painter { grid, work: 0 };
    let mut rng = map_stream(seed);
    let starts: Vec<Point> = {
        let mut v: Vec<Point> = fixed_starts
            .iter()
            .copied()
            .filter(|p| inside(*p))
            .collect();
        v.sort();
        v.dedup();
        v
    };

    for (i, op) in map.ops.iter().enumerate() {
        match op {
            MapOp::Wall { from, to, width: n } => {
                let mut bad = false;
                for (k, p) in [(0, *from), (1, *to)] {
                    if !inside(p) {
                        problems.push(outside(i, k, p, "wall"));
                        bad = true;
                    }
                }
                if bad {
                    continue;
                }
                if *n == 0 {
                    problems.push(MapProblem::new(
                        Subject::MapOp(i),
                        Diagnostic::error("hgs::range", "a wall must be at least 1 cell wide")
                            .with_label("width 0")
                            .with_help(
                                "leave `width` out for a one-cell wall, or give `width 2` or more",
                            ),
                    ));
                    continue;
                }
                let steep = (to.y - from.y).abs() >= (to.x - from.x).abs();
                let shift = *n as i64 - 1;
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
                if !inside(Point::new(fx, fy)) || !inside(Point::new(tx, ty)) {
                    let dir = if steep { "right (+x)" } else { "down (+y)" };
                    problems.push(MapProblem::new(
                        Subject::MapOp(i),
                        Diagnostic::error("hgs::map-bounds", format!("this wall, {n} cells wide, reaches outside the {width} × {height} map"))
                            .with_label(format!("its copies are shifted {dir} past the edge"))
                            .with_help(format!("`width N` thickens a wall by N − 1 copies shifted {dir}; make it thinner or move it")),
                    ));
                    continue;
                }
                let len = (to.x - from.x).abs().max((to.y - from.y).abs()) as u64 + 1;
                if !painter.spend(len * *n as u64) {
                    problems.push(too_much_work(i));
                    break;
                }
                for p in wall_cells(*from, *to, *n) {
                    painter.grid.set_free_at(p, false);
                }
            }
            MapOp::Block { from, to } | MapOp::Free { from, to } => {
                let what = if matches!(op, MapOp::Block { .. }) {
                    "block"
                } else {
                    "free area"
                };
                let mut bad = false;
                for (k, p) in [(0, *from), (1, *to)] {
                    if !inside(p) {
                        problems.push(outside(i, k, p, what));
                        bad = true;
                    }
                }
                if bad {
                    continue;
                }
                let (x0, y0, x1, y1) = rect(*from, *to);
                if !painter.spend(((x1 - x0 + 1) * (y1 - y0 + 1)) as u64) {
                    problems.push(too_much_work(i));
                    break;
                }
                painter.fill(*from, *to, matches!(op, MapOp::Free { .. }));
            }
            MapOp::Room { from, to, doors } => {
                let mut bad = false;
                for (k, p) in [(0, *from), (1, *to)] {
                    if !inside(p) {
                        problems.push(outside(i, k, p, "room"));
                        bad = true;
                    }
                }
                for (k, d) in doors.iter().enumerate() {
                    if !on_room_border(*from, *to, *d) {
                        bad = true;
                        problems.push(MapProblem::new(
                            Subject::MapOpPoint(i, 2 + k),
                            Diagnostic::error("hgs::room-door", format!("the door {d} is not on the room's wall"))
                                .with_label("not on the border of the room")
                                .with_help(format!("a door is a cell of the room's border: x is {} or {}, or y is {} or {}, within the corners", from.x.min(to.x), from.x.max(to.x), from.y.min(to.y), from.y.max(to.y))),
                        ));
                    }
                }
                if bad {
                    continue;
                }
                let (x0, y0, x1, y1) = rect(*from, *to);
                if !painter.spend(2 * ((x1 - x0 + 1) + (y1 - y0 + 1)) as u64 + doors.len() as u64) {
                    problems.push(too_much_work(i));
                    break;
                }
                for x in x0..=x1 {
                    painter.grid.set_free_at(Point::new(x, y0), false);
                    painter.grid.set_free_at(Point::new(x, y1), false);
                }
                for y in y0..=y1 {
                    painter.grid.set_free_at(Point::new(x0, y), false);
                    painter.grid.set_free_at(Point::new(x1, y), false);
                }
                for d in doors {
                    painter.grid.set_free_at(*d, true);
                }
            }
            MapOp::Scatter { count, min, max } => {
                if *min == 0 || min > max {
                    problems.push(MapProblem::new(
                        Subject::MapOp(i),
                        Diagnostic::error(
                            "hgs::scatter",
                            format!(
                                "scatter block sides `{min} .. {max}` are not a range of sides ≥ 1"
                            ),
                        )
                        .with_label("bad block size")
                        .with_help(
                            "write the smallest and largest side, at least 1, e.g. `size 2 .. 5`",
                        ),
                    ));
                    continue;
                }
                if *max > width || *max > height {
                    problems.push(MapProblem::new(
                        Subject::MapOp(i),
                        Diagnostic::error("hgs::map-bounds", format!("scatter blocks up to {max} cells a side do not fit in the {width} × {height} map"))
                            .with_label("blocks too large")
                            .with_help(format!("make the largest side at most {}", width.min(height))),
                    ));
                    continue;
                }
                let cells = width as u64 * height as u64;
                if *count as u64 > cells.min(MAX_SCATTER_BLOCKS) {
                    problems.push(MapProblem::new(
                        Subject::MapOp(i),
                        Diagnostic::error("hgs::scatter", format!("`scatter {count} blocks` is more blocks than this map can take"))
                            .with_label("too many blocks")
                            .with_help(format!("scatter at most {} blocks here (the map's cell count, and never more than {MAX_SCATTER_BLOCKS})", cells.min(MAX_SCATTER_BLOCKS))),
                    ));
                    continue;
                }
                let mut skipped = 0u32;
                let mut out_of_budget = false;
                for _ in 0..*count {
                    let mut placed = None;
                    for _ in 0..SCATTER_TRIES {
                        // The draw order is part of the language (LANGUAGE L2.1, docs/language.md).
                        let bw = rng.random_range(*min..=*max);
                        let bh = rng.random_range(*min..=*max);
                        let x = rng.random_range(0..=width - bw) as i64;
                        let y = rng.random_range(0..=height - bh) as i64;
                        if !painter.spend(1 + starts.len() as u64) {
                            out_of_budget = true;
                            break;
                        }
                        let covers = starts.iter().any(|p| {
                            p.x >= x && p.x < x + bw as i64 && p.y >= y && p.y < y + bh as i64
                        });
                        if !covers {
                            placed = Some((x, y, bw as i64, bh as i64));
                            break;
                        }
                    }
                    if out_of_budget {
                        break;
                    }
                    match placed {
                        Some((x, y, bw, bh)) => {
                            if !painter.spend((bw * bh) as u64) {
                                out_of_budget = true;
                                break;
                            }
                            painter.fill(
                                Point::new(x, y),
                                Point::new(x + bw - 1, y + bh - 1),
                                false,
                            );
                        }
                        None => skipped += 1,
                    }
                }
                if out_of_budget {
                    problems.push(too_much_work(i));
                    break;
                }
                if skipped > 0 {
                    warnings.push(MapProblem::new(
                        Subject::MapOp(i),
                        Diagnostic::warning("hgs::scatter", format!("{skipped} of {count} scatter blocks were left out: every one of their {SCATTER_TRIES} draws covered a fixed start cell"))
                            .with_label("fewer blocks than asked")
                            .with_help("use smaller blocks or fewer fixed start cells, or accept the sparser map"),
                    ));
                }
            }
            MapOp::File { grid: g, .. } | MapOp::Ascii { grid: g } => {
                let what = if matches!(op, MapOp::File { .. }) {
                    "map file"
                } else {
                    "inline map"
                };
                if g.width() > width || g.height() > height {
                    problems.push(MapProblem::new(
                        Subject::MapOp(i),
                        Diagnostic::error("hgs::map-size", format!("this {what} is {} × {}, larger than the {width} × {height} map", g.width(), g.height()))
                            .with_label("does not fit")
                            .with_help(format!("make `size` at least {} x {}, or leave `size` out to take the size of the first map", g.width(), g.height())),
                    ));
                    continue;
                }
                if !painter.spend(g.len() as u64) {
                    problems.push(too_much_work(i));
                    break;
                }
                for y in 0..g.height() {
                    for x in 0..g.width() {
                        let p = Point::new(x as i64, y as i64);
                        painter.grid.set_free_at(p, g.is_free_at(p));
                    }
                }
            }
        }
    }
    if problems.is_empty() {
        Ok(BuiltMap {
            grid: painter.grid,
            warnings,
        })
    } else {
        Err(problems)
    }
}

/// The diagnostic of a size beyond the limits (LANGUAGE L3.2 "a map beyond the size limit").
pub fn size_diagnostic(e: &SizeError) -> Diagnostic {
    match e {
        SizeError::Empty => Diagnostic::error("hgs::map-size", e.to_string())
            .with_label("empty map")
            .with_help("give the map at least one row and one column"),
        SizeError::TooLarge { .. } => Diagnostic::error("hgs::map-size", e.to_string())
            .with_label("too large")
            .with_help(format!(
                "maps are limited to {} cells a side and {} cells in all",
                grid::MAX_SIDE,
                grid::MAX_CELLS
            )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Moves;
    use std::sync::Arc;

    fn spec(size: (u32, u32), ops: Vec<MapOp>) -> MapSpec {
        MapSpec {
            size: Some(size),
            moves: Moves::Four,
            ops,
        }
    }

    fn obstacles(g: &Grid) -> Vec<Point> {
        (0..g.len() as u32)
            .filter(|&i| !g.is_free(i))
            .map(|i| g.point(i))
            .collect()
    }

    #[test]
    fn bresenham_follows_model_m9_4() {
        let cells: Vec<Point> = bresenham(Point::new(0, 0), Point::new(4, 2)).collect();
        // Worked by hand with M9.4's rule: dx = 4, dy = 2, err starts at 2.
        let expected = [(0, 0), (1, 1), (2, 1), (3, 2), (4, 2)].map(|(x, y)| Point::new(x, y));
        assert_eq!(cells, expected);
        let back: Vec<Point> = bresenham(Point::new(3, 3), Point::new(3, 0)).collect();
        assert_eq!(back.len(), 4);
        assert_eq!(back[3], Point::new(3, 0));
        assert_eq!(bresenham(Point::new(2, 2), Point::new(2, 2)).count(), 1);
    }

    #[test]
    fn wall_width_shifts_steep_lines_in_x_and_flat_lines_in_y() {
        let steep = wall_cells(Point::new(1, 0), Point::new(1, 2), 2);
        assert_eq!(steep.len(), 6);
        assert!(steep.contains(&Point::new(2, 2)));
        let flat = wall_cells(Point::new(0, 1), Point::new(3, 1), 3);
        assert!(flat.contains(&Point::new(3, 3)));
        assert!(!flat.iter().any(|p| p.x > 3));
        let g = build_grid(
            &spec(
                (5, 5),
                vec![MapOp::Wall {
                    from: Point::new(0, 1),
                    to: Point::new(4, 1),
                    width: 2,
                }],
            ),
            1,
            &[],
        )
        .unwrap()
        .grid;
        assert_eq!(g.obstacle_count(), 10);
        assert!(!g.is_free_at(Point::new(4, 2)));
    }

    #[test]
    fn rooms_are_hollow_with_free_doors() {
        let op = MapOp::Room {
            from: Point::new(4, 4),
            to: Point::new(0, 0),
            doors: vec![Point::new(2, 0), Point::new(4, 3)],
        };
        let g = build_grid(&spec((6, 6), vec![op]), 1, &[]).unwrap().grid;
        assert_eq!(g.obstacle_count(), 16 - 2);
        assert!(g.is_free_at(Point::new(2, 2)), "inside is free");
        assert!(
            g.is_free_at(Point::new(2, 0)) && g.is_free_at(Point::new(4, 3)),
            "doors are free"
        );
        assert!(!g.is_free_at(Point::new(0, 0)));
    }

    #[test]
    fn a_door_off_the_wall_is_a_problem() {
        let op = MapOp::Room {
            from: Point::new(0, 0),
            to: Point::new(4, 4),
            doors: vec![Point::new(2, 2)],
        };
        let e = build_grid(&spec((6, 6), vec![op]), 1, &[]).unwrap_err();
        assert_eq!(e[0].subject, Subject::MapOpPoint(0, 2));
    }

    #[test]
    fn later_primitives_paint_over_earlier_ones() {
        let ops = vec![
            MapOp::Block {
                from: Point::new(0, 0),
                to: Point::new(3, 3),
            },
            MapOp::Free {
                from: Point::new(1, 1),
                to: Point::new(2, 2),
            },
        ];
        let g = build_grid(&spec((4, 4), ops), 1, &[]).unwrap().grid;
        assert_eq!(g.obstacle_count(), 12);
    }

    #[test]
    fn out_of_map_points_are_reported_with_their_subject() {
        let ops = vec![MapOp::Block {
            from: Point::new(0, 0),
            to: Point::new(10, 2),
        }];
        let e = build_grid(&spec((5, 5), ops), 1, &[]).unwrap_err();
        assert_eq!(e.len(), 1);
        assert_eq!(e[0].subject, Subject::MapOpPoint(0, 1));
        let ops = vec![MapOp::Wall {
            from: Point::new(4, 0),
            to: Point::new(4, 4),
            width: 2,
        }];
        let e = build_grid(&spec((5, 5), ops), 1, &[]).unwrap_err();
        assert_eq!(e[0].subject, Subject::MapOp(0));
    }

    #[test]
    fn scatter_is_reproducible_and_avoids_fixed_starts() {
        let ops = vec![MapOp::Scatter {
            count: 40,
            min: 2,
            max: 5,
        }];
        let starts: Vec<Point> = (0..20)
            .map(|k| Point::new(k * 5 % 50, k * 7 % 50))
            .collect();
        let a = build_grid(&spec((50, 50), ops.clone()), 7, &starts)
            .unwrap()
            .grid;
        let b = build_grid(&spec((50, 50), ops.clone()), 7, &starts)
            .unwrap()
            .grid;
        let c = build_grid(&spec((50, 50), ops), 8, &starts).unwrap().grid;
        assert_eq!(a, b, "same seed, same map");
        assert_ne!(a, c, "another seed, another map");
        assert!(a.obstacle_count() > 0);
        for p in &starts {
            assert!(a.is_free_at(*p), "{p} is a start and must stay free");
        }
    }

    #[test]
    fn scatter_draws_in_the_documented_order() {
        // One block on a 10 × 10 map: width, height, x, y from the map stream, in that order.
        let mut rng = map_stream(3);
        let bw = rng.random_range(1u32..=3);
        let bh = rng.random_range(1u32..=3);
        let x = rng.random_range(0..=10 - bw) as i64;
        let y = rng.random_range(0..=10 - bh) as i64;
        let g = build_grid(
            &spec(
                (10, 10),
                vec![MapOp::Scatter {
                    count: 1,
                    min: 1,
                    max: 3,
                }],
            ),
            3,
            &[],
        )
        .unwrap()
        .grid;
        let mut expected = Vec::new();
        for yy in y..y + bh as i64 {
            for xx in x..x + bw as i64 {
                expected.push(Point::new(xx, yy));
            }
        }
        assert_eq!(obstacles(&g), expected);
    }

    #[test]
    fn scatter_that_cannot_avoid_starts_skips_with_a_warning() {
        let ops = vec![MapOp::Scatter {
            count: 3,
            min: 2,
            max: 2,
        }];
        let starts: Vec<Point> = (0..2)
            .flat_map(|y| (0..2).map(move |x| Point::new(x, y)))
            .collect();
        let built = build_grid(&spec((2, 2), ops), 1, &starts).unwrap();
        assert_eq!(built.grid.obstacle_count(), 0);
        assert_eq!(built.warnings.len(), 1);
        assert!(built.warnings[0].diagnostic.message.contains("3 of 3"));
    }

    #[test]
    fn huge_scatter_is_refused_before_any_work() {
        let ops = vec![MapOp::Scatter {
            count: 4_000_000_000,
            min: 1,
            max: 2,
        }];
        let e = build_grid(&spec((100, 100), ops), 1, &[]).unwrap_err();
        assert_eq!(e[0].diagnostic.code, "hgs::scatter");
    }

    #[test]
    fn the_work_of_building_is_bounded() {
        // Each block paints 2^24 cells; the budget of 2^28 runs out at the 17th.
        let full = MapOp::Block {
            from: Point::new(0, 0),
            to: Point::new(8191, 2047),
        };
        let e = build_grid(&spec((8192, 2048), vec![full; 40]), 1, &[]).unwrap_err();
        assert_eq!(e[0].diagnostic.code, "hgs::map-work");
        assert_eq!(e[0].subject, Subject::MapOp(16));
    }

    #[test]
    fn size_comes_from_the_first_map_when_not_declared() {
        let small = Arc::new(Grid::from_cells(2, 1, vec![true, false]).unwrap());
        let map = MapSpec {
            size: None,
            moves: Moves::Four,
            ops: vec![MapOp::Ascii { grid: small }],
        };
        let g = build_grid(&map, 1, &[]).unwrap().grid;
        assert_eq!((g.width(), g.height(), g.obstacle_count()), (2, 1, 1));
        let none = MapSpec {
            size: None,
            moves: Moves::Four,
            ops: vec![],
        };
        assert_eq!(
            build_grid(&none, 1, &[]).unwrap_err()[0].diagnostic.code,
            "hgs::map-size"
        );
    }
}
