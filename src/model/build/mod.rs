//! Building the true grid from a map description (LANGUAGE L2.1; MODEL M1.1, M9.4).
//!
//! [`build_grid`] is a pure function of the [`MapSpec`], the scenario seed (for `scatter`) and
//! the fixed start cells (which `scatter` never covers): the same inputs give the same grid,
//! so a `--set seed=…` or a sweep over starts rebuilds exactly what the file would. Primitives
//! apply in order, later ones over earlier ones. Problems are returned with the [`Subject`]
//! they concern; the caller turns subjects into source locations.

//!
//! This file holds the driver and what it returns; `geometry.rs` the shapes of primitives,
//! `primitives.rs` the painting of each.

mod geometry;
mod primitives;

use crate::diagnostic::Diagnostic;
use crate::rng::{map_stream, StreamRng};

use super::grid::{self, Grid, SizeError};
use super::limits::{MAX_MAP_OPS, MAX_MAP_WORK};
use super::{MapOp, MapSpec, Point, Subject};

pub use geometry::{bresenham, map_size, on_room_border, wall_cells};

/// A problem with the map, and what it concerns.
#[derive(Debug, Clone)]
pub(crate) struct MapProblem {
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
pub(crate) struct BuiltMap {
    pub grid: Grid,
    pub warnings: Vec<MapProblem>,
}

/// The grid being painted, with the work spent on it and what was found wrong.
struct Canvas {
    grid: Grid,
    width: u32,
    height: u32,
    work: u64,
    /// The map stream, which `scatter` draws from in primitive order.
    rng: StreamRng,
    /// The fixed start cells on the map, sorted, which `scatter` never covers.
    starts: Vec<Point>,
    problems: Vec<MapProblem>,
    warnings: Vec<MapProblem>,
}

/// After a primitive: go on with the next, or stop (the work budget ran out).
enum Flow {
    Next,
    Stop,
}

impl Canvas {
    /// Counts `n` units of work; false once the budget is spent.
    fn spend(&mut self, n: u64) -> bool {
        self.work = self.work.saturating_add(n);
        self.work <= MAX_MAP_WORK
    }

    fn inside(&self, p: Point) -> bool {
        p.x >= 0 && p.y >= 0 && p.x < self.width as i64 && p.y < self.height as i64
    }

    /// Point `k` of primitive `i`, a `what`, is outside the map.
    fn outside(&self, i: usize, k: usize, p: Point, what: &str) -> MapProblem {
        let (width, height) = (self.width, self.height);
        MapProblem::new(
            Subject::MapOpPoint(i, k),
            Diagnostic::error(
                "hgs::map-bounds",
                format!("this {what} reaches outside the {width} × {height} map"),
            )
            .with_label(format!("{p} is outside"))
            .with_help(format!(
                "cells run from (0, 0) to ({}, {}) (docs/model.md, “Space and time”)",
                width - 1,
                height - 1
            )),
        )
    }
}

/// The empty grid the map's primitives paint on, or why there is none: too many primitives,
/// no size, or a size beyond the limits.
fn blank(map: &MapSpec) -> Result<Grid, MapProblem> {
    if map.ops.len() > MAX_MAP_OPS {
        return Err(MapProblem::new(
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
    }
    let Some((width, height)) = map_size(map) else {
        return Err(MapProblem::new(
            Subject::Map,
            Diagnostic::error("hgs::map-size", "the map has no size")
                .with_label("no `size`, `file` or `ascii` in this map")
                .with_help("declare it, e.g. `size 100 x 100`, or load a map with `file \"….map\"` or `ascii \"\"\"…\"\"\"`"),
        ));
    };
    Grid::new(width as u64, height as u64)
        .map_err(|e| MapProblem::new(Subject::Map, size_diagnostic(&e)))
}

/// Builds the grid. `fixed_starts` are the cells of every team's `start (x, y) …`.
pub(crate) fn build_grid(
    map: &MapSpec,
    seed: u64,
    fixed_starts: &[Point],
) -> Result<BuiltMap, Vec<MapProblem>> {
    let grid = blank(map).map_err(|p| vec![p])?;
    let (width, height) = (grid.width(), grid.height());
    let mut canvas = Canvas {
        grid,
        width,
        height,
        work: 0,
        rng: map_stream(seed),
        starts: Vec::new(),
        problems: Vec::new(),
        warnings: Vec::new(),
    };
    let mut starts: Vec<Point> = fixed_starts
        .iter()
        .copied()
        .filter(|p| canvas.inside(*p))
        .collect();
    starts.sort();
    starts.dedup();
    canvas.starts = starts;
    for (i, op) in map.ops.iter().enumerate() {
        let c = &mut canvas;
        let flow = match op {
            MapOp::Wall { from, to, width } => primitives::wall(c, i, *from, *to, *width),
            MapOp::Block { from, to } => primitives::area(c, i, *from, *to, false),
            MapOp::Free { from, to } => primitives::area(c, i, *from, *to, true),
            MapOp::Room { from, to, doors } => primitives::room(c, i, *from, *to, doors),
            MapOp::Scatter { count, min, max } => {
                primitives::scatter(c, i, *count, (*min, *max), map.density)
            }
            MapOp::File { grid, .. } | MapOp::Ascii { grid } => primitives::copy(c, i, op, grid),
        };
        if let Flow::Stop = flow {
            break;
        }
    }
    if canvas.problems.is_empty() {
        Ok(BuiltMap {
            grid: canvas.grid,
            warnings: canvas.warnings,
        })
    } else {
        Err(canvas.problems)
    }
}

/// The diagnostic of a size beyond the limits (LANGUAGE L3.2 "a map beyond the size limit").
pub(crate) fn size_diagnostic(e: &SizeError) -> Diagnostic {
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
    use crate::rng::RngExt;
    use std::sync::Arc;

    fn spec(size: (u32, u32), ops: Vec<MapOp>) -> MapSpec {
        MapSpec {
            size: Some(size),
            moves: Moves::Four,
            density: None,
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

    /// The sparse map's scatter (`scatter N blocks size 2 .. 5` on 100 × 100) with a density.
    fn dense(count: u32, density: Option<f64>) -> BuiltMap {
        let mut map = spec(
            (100, 100),
            vec![MapOp::Scatter {
                count,
                min: 2,
                max: 5,
            }],
        );
        map.density = density;
        build_grid(&map, 2021, &[]).unwrap()
    }

    #[test]
    fn density_stops_scatter_at_the_first_block_that_reaches_it_and_the_maps_nest() {
        let mut sparser: Option<Grid> = None;
        for d in [0.05, 0.10, 0.15, 0.20, 0.25] {
            let built = dense(10_000, Some(d));
            assert!(built.warnings.is_empty(), "{d}: reached, no warning");
            let g = built.grid;
            let fraction = g.obstacle_count() as f64 / g.len() as f64;
            // At least D, and over it by less than one block of at most 5 × 5.
            assert!(
                fraction >= d && fraction < d + 25.0 / 10_000.0,
                "{d}: {fraction}"
            );
            if let Some(s) = &sparser {
                for p in obstacles(s) {
                    assert!(
                        !g.is_free_at(p),
                        "{d}: the sparser map's obstacle {p} is free"
                    );
                }
            }
            sparser = Some(g);
        }
        // Without a density the same draws give N blocks: 70 blocks are the 70-block map, and
        // a density that 70 blocks do not reach gives that map with a warning.
        let plain = dense(70, None);
        assert!(plain.warnings.is_empty());
        let short = dense(70, Some(0.9));
        assert_eq!(short.grid, plain.grid);
        assert_eq!(short.warnings.len(), 1);
        let message = &short.warnings[0].diagnostic.message;
        assert!(
            message.contains("short of the map's `density 90%`"),
            "{message}"
        );
        // Density 0 draws nothing.
        assert_eq!(dense(70, Some(0.0)).grid.obstacle_count(), 0);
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
            density: None,
            ops: vec![MapOp::Ascii { grid: small }],
        };
        let g = build_grid(&map, 1, &[]).unwrap().grid;
        assert_eq!((g.width(), g.height(), g.obstacle_count()), (2, 1, 1));
        let none = MapSpec {
            size: None,
            moves: Moves::Four,
            density: None,
            ops: vec![],
        };
        assert_eq!(
            build_grid(&none, 1, &[]).unwrap_err()[0].diagnostic.code,
            "hgs::map-size"
        );
    }
}
