//! Sensing footprints (MODEL M2.4, M9.3, M9.4).
//!
//! The default sensor of radius `r` observes the cells `q` with `dx² + dy² ≤ r²` whose integer
//! Bresenham line from the sensing cell has no true obstacle strictly between the endpoints.
//! The authors' platform footprint observes `dx² + dy² < r²` and the square `max(|dx|, |dy|)
//! ≤ r`, both without a line-of-sight test. The footprint and each offset's line depend only
//! on the offset, so they are computed once per team; a sensing then costs one obstacle lookup
//! per line cell.

use crate::model::build::bresenham;
use crate::model::{CellIndex, Footprint, Grid, Point};

/// One cell of the sensor disc, relative to the sensing cell, with the cells strictly between.
#[derive(Debug, Clone)]
struct Ray {
    dx: i32,
    dy: i32,
    between: Vec<(i32, i32)>,
}

/// The precomputed footprint of one radius.
///
/// ```
/// use hgsim::model::{Grid, Point};
/// use hgsim::world::sensing::Sensor;
///
/// let mut g = Grid::new(7, 1).unwrap();
/// g.set_free_at(Point::new(2, 0), false);
/// let mut seen = Vec::new();
/// Sensor::new(3.0).observe(&g, 0, &mut seen);
/// assert_eq!(seen, vec![0, 1, 2], "the obstacle is seen, what is behind it is not");
/// ```
#[derive(Debug, Clone)]
pub struct Sensor {
    rays: Vec<Ray>,
}

/// The cells strictly between `(0, 0)` and `(x1, y1)` on the all-octant integer Bresenham
/// line of MODEL M9.4.
pub(crate) fn bresenham_between(x1: i32, y1: i32) -> Vec<(i32, i32)> {
    line(0, 0, x1, y1)
        .into_iter()
        .filter(|&p| p != (0, 0) && p != (x1, y1))
        .collect()
}

/// Every cell of the all-octant integer Bresenham line from `(x0, y0)` to `(x1, y1)`,
/// endpoints included: the map builder's line of MODEL M9.4, so that walls and lines of
/// sight are drawn alike.
pub fn line(x0: i32, y0: i32, x1: i32, y1: i32) -> Vec<(i32, i32)> {
    bresenham(
        Point::new(x0.into(), y0.into()),
        Point::new(x1.into(), y1.into()),
    )
    .map(|p| (p.x as i32, p.y as i32))
    .collect()
}

impl Sensor {
    /// The disc of radius `radius` (cells, ≥ 0) in line of sight, its cells in cell-index
    /// order (row, then column), as M9.3 observes them.
    pub fn new(radius: f64) -> Sensor {
        Sensor::with_footprint(radius, Footprint::Disc)
    }

    /// The footprint `footprint` of radius `radius` (cells, ≥ 0), its cells in cell-index
    /// order. Footprints without line of sight keep no lines, so nothing blocks them.
    pub(crate) fn with_footprint(radius: f64, footprint: Footprint) -> Sensor {
        let r = radius.max(0.0);
        let reach = r.floor() as i32;
        let mut rays = Vec::new();
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let d2 = (dx * dx + dy * dy) as f64;
                let inside = match footprint {
                    Footprint::Disc => d2 <= r * r,
                    Footprint::Platform => d2 < r * r,
                    Footprint::Square => true,
                };
                if !inside {
                    continue;
                }
                let between = match footprint {
                    Footprint::Disc => bresenham_between(dx, dy),
                    Footprint::Platform | Footprint::Square => Vec::new(),
                };
                rays.push(Ray { dx, dy, between });
            }
        }
        Sensor { rays }
    }

    /// Number of cells in the footprint.
    pub fn disc_size(&self) -> usize {
        self.rays.len()
    }

    /// Appends to `out` the cells observed from `at` on the true map `grid`, in cell-index
    /// order. Cells off the grid are not cells and are skipped.
    pub fn observe(&self, grid: &Grid, at: CellIndex, out: &mut Vec<CellIndex>) {
        let w = grid.width() as i32;
        let h = grid.height() as i32;
        let x0 = (at % grid.width()) as i32;
        let y0 = (at / grid.width()) as i32;
        let cells = grid.cells();
        'rays: for ray in &self.rays {
            let (x, y) = (x0 + ray.dx, y0 + ray.dy);
            if x < 0 || y < 0 || x >= w || y >= h {
                continue;
            }
            for &(bx, by) in &ray.between {
                // Cells between two on-grid cells are on the grid (inside their bounding box).
                let c = ((y0 + by) * w + x0 + bx) as usize;
                if !cells[c] {
                    continue 'rays;
                }
            }
            out.push((y * w + x) as CellIndex);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Point;

    #[test]
    fn radius_three_disc_has_29_cells() {
        assert_eq!(Sensor::new(3.0).disc_size(), 29);
        assert_eq!(
            Sensor::new(0.0).disc_size(),
            1,
            "radius 0 sees its own cell"
        );
        assert_eq!(Sensor::new(1.0).disc_size(), 5);
        assert_eq!(Sensor::new(1.5).disc_size(), 9);
    }

    #[test]
    fn m2_4_the_platform_footprint_of_radius_three_is_the_five_by_five_square() {
        let platform = Sensor::with_footprint(3.0, Footprint::Platform);
        assert_eq!(platform.disc_size(), 25, "d < 3: the 5 × 5 square");
        let g = Grid::new(9, 9).unwrap();
        let mut out = Vec::new();
        platform.observe(&g, 4 * 9 + 4, &mut out);
        let expected: Vec<CellIndex> = (2..=6)
            .flat_map(|y| (2..=6).map(move |x| y * 9 + x))
            .collect();
        assert_eq!(out, expected);
        // Radius 1 is the platform gatherers' sensor: their own cell alone.
        assert_eq!(
            Sensor::with_footprint(1.0, Footprint::Platform).disc_size(),
            1
        );
        // Beyond the square, d < 4 is a disc again: (3, 2) is in (13 < 16), (3, 3) is not.
        assert_eq!(
            Sensor::with_footprint(4.0, Footprint::Platform).disc_size(),
            45
        );
        assert_eq!(
            Sensor::with_footprint(3.0, Footprint::Square).disc_size(),
            49
        );
        assert_eq!(
            Sensor::with_footprint(0.0, Footprint::Square).disc_size(),
            1
        );
    }

    #[test]
    fn m2_4_footprints_without_line_of_sight_see_behind_obstacles() {
        // Sensor at x=0, obstacle at x=1: the disc sees (0..=1), the platform's d < 3 sees
        // (0..=2) and the square (0..=3), obstacles or not.
        let mut g = Grid::new(5, 1).unwrap();
        g.set_free_at(Point::new(1, 0), false);
        let seen = |f| {
            let mut out = Vec::new();
            Sensor::with_footprint(3.0, f).observe(&g, 0, &mut out);
            out
        };
        assert_eq!(seen(Footprint::Disc), vec![0, 1]);
        assert_eq!(seen(Footprint::Platform), vec![0, 1, 2]);
        assert_eq!(seen(Footprint::Square), vec![0, 1, 2, 3]);
    }

    #[test]
    fn bresenham_follows_the_m9_4_recipe() {
        // (0,0) -> (3,1): err = 2; e2 = 4 ≥ -1 → x; 4 ≤ 3? no. err = 1: e2 = 2 → x; 2 ≤ 3 → y.
        assert_eq!(line(0, 0, 3, 1), vec![(0, 0), (1, 0), (2, 1), (3, 1)]);
        assert_eq!(line(0, 0, -2, -2), vec![(0, 0), (-1, -1), (-2, -2)]);
        assert_eq!(bresenham_between(0, 3), vec![(0, 1), (0, 2)]);
    }

    #[test]
    fn obstacles_block_the_cells_behind_them_but_are_seen_themselves() {
        // Row: sensor at x=0, obstacle at x=2. Cells 0..=2 seen, x=3 hidden.
        let mut g = Grid::new(5, 1).unwrap();
        g.set_free_at(Point::new(2, 0), false);
        let mut out = Vec::new();
        Sensor::new(3.0).observe(&g, 0, &mut out);
        assert_eq!(out, vec![0, 1, 2]);
    }

    #[test]
    fn observations_come_in_cell_index_order() {
        let g = Grid::new(7, 7).unwrap();
        let mut out = Vec::new();
        Sensor::new(3.0).observe(&g, 3 * 7 + 3, &mut out);
        assert_eq!(out.len(), 29);
        assert!(out.windows(2).all(|w| w[0] < w[1]));
    }
}
