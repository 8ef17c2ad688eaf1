//! The true occupancy grid (MODEL M1.1–M1.3): free or obstacle per cell, nothing else.

use serde::{Deserialize, Serialize};

/// Largest accepted side, in cells. Checked before anything is allocated.
pub(crate) const MAX_SIDE: u32 = 8192;
/// Largest accepted number of cells (W × H), checked before anything is allocated.
/// 2^24 cells: a few hundred MB of engine state at most.
pub(crate) const MAX_CELLS: u64 = 1 << 24;

/// A cell index `y * W + x` (MODEL M1.1).
pub type CellIndex = u32;

/// A cell coordinate as users write it: `(x, y)`, x the column from the left, y the row from the
/// top. Signed so that out-of-map points can be represented and reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Point {
    pub x: i64,
    pub y: i64,
}

impl Point {
    pub const fn new(x: i64, y: i64) -> Point {
        Point { x, y }
    }
}

impl std::fmt::Display for Point {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "({}, {})", self.x, self.y)
    }
}

/// Move model (MODEL M1.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum Moves {
    /// 4-connected, each step of length 1 (the authors' platform; the default).
    #[default]
    Four,
    /// 8-connected with octile lengths (√2 diagonals), no corner cutting.
    Eight,
}

impl Moves {
    pub fn count(self) -> u32 {
        match self {
            Moves::Four => 4,
            Moves::Eight => 8,
        }
    }
}

/// Why a grid of the asked size cannot be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SizeError {
    #[error("a map must have at least one row and one column")]
    Empty,
    #[error("{width} × {height} is beyond the size limit ({MAX_SIDE} cells a side, {MAX_CELLS} cells in all)")]
    TooLarge { width: u64, height: u64 },
}

/// Checks a size against the limits, without allocating.
pub(crate) fn check_size(width: u64, height: u64) -> Result<(u32, u32), SizeError> {
    if width == 0 || height == 0 {
        return Err(SizeError::Empty);
    }
    if width > MAX_SIDE as u64
        || height > MAX_SIDE as u64
        || width.saturating_mul(height) > MAX_CELLS
    {
        return Err(SizeError::TooLarge { width, height });
    }
    Ok((width as u32, height as u32))
}

/// The true map: which cells are free. Outside the grid counts as obstacle (M1.2).
///
/// ```
/// use hgsim::model::{Grid, Point};
///
/// let mut g = Grid::new(4, 3).unwrap();
/// g.set_free_at(Point::new(1, 1), false);
/// assert_eq!(g.index(Point::new(1, 1)), Some(5)); // y * W + x (MODEL M1.1)
/// assert_eq!(g.free_count(), 11);
/// assert!(!g.is_free_at(Point::new(-1, 0)), "outside is an obstacle");
/// assert!(Grid::new(4_000_000_000, 4_000_000_000).is_err(), "checked before allocating");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Grid {
    width: u32,
    height: u32,
    free: Vec<bool>,
}

impl Grid {
    /// An all-free grid; fails beyond the size limit.
    pub fn new(width: u64, height: u64) -> Result<Grid, SizeError> {
        let (w, h) = check_size(width, height)?;
        Ok(Grid {
            width: w,
            height: h,
            free: vec![true; w as usize * h as usize],
        })
    }

    /// A grid from rows of booleans (`true` = free). All rows must have `width` entries.
    pub(crate) fn from_cells(width: u32, height: u32, free: Vec<bool>) -> Result<Grid, SizeError> {
        check_size(width as u64, height as u64)?;
        assert_eq!(free.len(), width as usize * height as usize, "cell count");
        Ok(Grid {
            width,
            height,
            free,
        })
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    pub fn len(&self) -> usize {
        self.free.len()
    }

    pub fn is_empty(&self) -> bool {
        self.free.is_empty()
    }

    /// Whether `p` lies on the grid.
    pub fn contains(&self, p: Point) -> bool {
        p.x >= 0 && p.y >= 0 && p.x < self.width as i64 && p.y < self.height as i64
    }

    /// The index of an on-grid point.
    pub fn index(&self, p: Point) -> Option<CellIndex> {
        self.contains(p)
            .then(|| (p.y as u32) * self.width + p.x as u32)
    }

    /// The point of an index.
    pub fn point(&self, i: CellIndex) -> Point {
        Point::new((i % self.width) as i64, (i / self.width) as i64)
    }

    /// Whether the cell is free; off-grid points are obstacles.
    pub fn is_free_at(&self, p: Point) -> bool {
        self.index(p).is_some_and(|i| self.free[i as usize])
    }

    pub(crate) fn is_free(&self, i: CellIndex) -> bool {
        self.free[i as usize]
    }

    pub fn set_free(&mut self, i: CellIndex, free: bool) {
        self.free[i as usize] = free;
    }

    /// Sets an on-grid point; off-grid points are ignored.
    pub fn set_free_at(&mut self, p: Point, free: bool) {
        if let Some(i) = self.index(p) {
            self.free[i as usize] = free;
        }
    }

    /// Sets every cell of the rectangle with corners `(x0, y0)` and `(x1, y1)` (inclusive,
    /// `x0 ≤ x1`, `y0 ≤ y1`), clipped to the grid. A row at a time, so that large map
    /// primitives cost a memset per row.
    pub(crate) fn fill_rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, free: bool) {
        let (w, h) = (self.width as i64, self.height as i64);
        let (x0, x1) = (x0.max(0), x1.min(w - 1));
        let (y0, y1) = (y0.max(0), y1.min(h - 1));
        if x0 > x1 || y0 > y1 {
            return;
        }
        for y in y0..=y1 {
            let row = (y * w) as usize;
            self.free[row + x0 as usize..=row + x1 as usize].fill(free);
        }
    }

    pub fn free_count(&self) -> usize {
        self.free.iter().filter(|&&f| f).count()
    }

    pub fn obstacle_count(&self) -> usize {
        self.len() - self.free_count()
    }

    /// The passability of every cell, by index.
    pub fn cells(&self) -> &[bool] {
        &self.free
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_sizes_are_refused_before_allocation() {
        assert!(matches!(
            Grid::new(4_000_000_000, 4_000_000_000),
            Err(SizeError::TooLarge { .. })
        ));
        assert!(matches!(Grid::new(0, 5), Err(SizeError::Empty)));
        assert!(Grid::new(MAX_SIDE as u64, 2).is_ok());
    }

    #[test]
    fn index_is_row_major_from_top_left() {
        let g = Grid::new(5, 3).unwrap();
        assert_eq!(g.index(Point::new(2, 1)), Some(7));
        assert_eq!(g.point(7), Point::new(2, 1));
        assert_eq!(g.index(Point::new(5, 0)), None);
        assert!(
            !g.is_free_at(Point::new(-1, 0)),
            "outside counts as obstacle (M1.2)"
        );
    }
}
