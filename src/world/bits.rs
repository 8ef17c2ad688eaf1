//! Bit-parallel sets of cells and bounded 4-connected reach, for the decisions' hot path.
//!
//! Neighbourhoods (MODEL M4.5) and counters (M4.3) ask "which cells lie within path distance
//! R of z" for many z and R ≤ a few dozen. On a 4-connected grid the cells reachable in k
//! steps are a layered BFS, and one layer of it is a handful of word operations per row of a
//! window around z: shift left, shift right, the rows above and below, masked by passability.
//! A [`Window`] holds such a set for a square of side 2R + 1 ≤ 127 around its centre as one
//! `u128` per row, and counts its intersection with other sets with popcounts.

use crate::model::CellIndex;

/// Largest radius a [`Window`] can hold.
pub const MAX_WINDOW_RADIUS: u32 = 63;

/// A set of cells as one bit per cell, row by row.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BitRows {
    width: u32,
    height: u32,
    words: usize,
    bits: Vec<u64>,
}

impl BitRows {
    /// An empty set (or a full one with `full`).
    pub fn new(width: u32, height: u32, full: bool) -> BitRows {
        let words = (width as usize).div_ceil(64);
        let mut b = BitRows {
            width,
            height,
            words,
            bits: vec![0; words * height as usize],
        };
        if full {
            for c in 0..width * height {
                b.set(c, true);
            }
        }
        b
    }

    /// The set of cells for which `f` holds.
    pub fn from_fn(width: u32, height: u32, f: impl Fn(CellIndex) -> bool) -> BitRows {
        let mut b = BitRows::new(width, height, false);
        for c in 0..width * height {
            if f(c) {
                b.set(c, true);
            }
        }
        b
    }

    #[inline]
    pub fn set(&mut self, cell: CellIndex, on: bool) {
        let (x, y) = (cell % self.width, cell / self.width);
        let i = y as usize * self.words + (x / 64) as usize;
        let m = 1u64 << (x % 64);
        if on {
            self.bits[i] |= m;
        } else {
            self.bits[i] &= !m;
        }
    }

    #[inline]
    pub fn get(&self, cell: CellIndex) -> bool {
        let (x, y) = (cell % self.width, cell / self.width);
        self.bits[y as usize * self.words + (x / 64) as usize] >> (x % 64) & 1 == 1
    }

    /// Bits `x0 .. x0 + len` of row `y` (len ≤ 127), bit 0 for `x0`; cells off the grid read 0.
    #[inline]
    pub fn window_row(&self, y: i64, x0: i64, len: u32) -> u128 {
        self.row_window(y, x0, len)
    }

    #[inline]
    fn row_window(&self, y: i64, x0: i64, len: u32) -> u128 {
        if y < 0 || y >= self.height as i64 {
            return 0;
        }
        let row = &self.bits[y as usize * self.words..(y as usize + 1) * self.words];
        let mut out: u128 = 0;
        // Gather the (up to three) words covering [x0, x0 + len).
        let lo = x0.max(0);
        let hi = (x0 + len as i64).min(self.width as i64);
        if lo >= hi {
            return 0;
        }
        let mut x = lo;
        while x < hi {
            let w = (x / 64) as usize;
            let bit = (x % 64) as u32;
            let take = (64 - bit).min((hi - x) as u32);
            let chunk = (row[w] >> bit)
                & if take == 64 {
                    u64::MAX
                } else {
                    (1u64 << take) - 1
                };
            out |= (chunk as u128) << (x - x0);
            x += take as i64;
        }
        out
    }
}

/// A set of cells within a square window of radius `r` around a centre.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Window {
    cx: i64,
    cy: i64,
    r: u32,
    rows: Vec<u128>,
}

impl Window {
    pub fn empty() -> Window {
        Window {
            cx: 0,
            cy: 0,
            r: 0,
            rows: Vec::new(),
        }
    }

    pub fn radius(&self) -> u32 {
        self.r
    }

    /// Whether the window holds `(x, y)`.
    #[inline]
    pub fn contains_xy(&self, x: i64, y: i64) -> bool {
        let (i, j) = (x - self.cx + self.r as i64, y - self.cy + self.r as i64);
        let side = 2 * self.r as i64 + 1;
        i >= 0 && j >= 0 && i < side && j < side && self.rows[j as usize] >> i & 1 == 1
    }

    /// Number of cells in the window.
    pub fn len(&self) -> u32 {
        self.rows.iter().map(|r| r.count_ones()).sum()
    }

    pub fn is_empty(&self) -> bool {
        self.rows.iter().all(|&r| r == 0)
    }

    /// |self ∩ set|.
    pub fn count_with(&self, set: &BitRows) -> u32 {
        let side = 2 * self.r + 1;
        let x0 = self.cx - self.r as i64;
        let mut n = 0;
        for (j, &row) in self.rows.iter().enumerate() {
            if row != 0 {
                n += (row & set.row_window(self.cy - self.r as i64 + j as i64, x0, side))
                    .count_ones();
            }
        }
        n
    }

    /// |self ∩ set ∩ other|, `other` being a window around another centre.
    pub fn count_with_and(&self, set: &BitRows, other: &Window) -> u32 {
        let side = 2 * self.r + 1;
        let x0 = self.cx - self.r as i64;
        let y0 = self.cy - self.r as i64;
        // Bit i of our row is x0 + i; in `other` that is bit x0 + i - (other.cx - other.r).
        let shift = x0 - (other.cx - other.r as i64);
        let mut n = 0;
        for (j, &row) in self.rows.iter().enumerate() {
            if row == 0 {
                continue;
            }
            let oj = y0 + j as i64 - (other.cy - other.r as i64);
            if oj < 0 || oj >= other.rows.len() as i64 {
                continue;
            }
            let orow = other.rows[oj as usize];
            let aligned = if shift >= 128 || shift <= -128 {
                0
            } else if shift >= 0 {
                orow >> shift
            } else {
                orow << (-shift)
            };
            let both = row & aligned;
            if both != 0 {
                n += (both & set.row_window(y0 + j as i64, x0, side)).count_ones();
            }
        }
        n
    }
}

/// Scratch rows for [`reach4`], kept between calls so that searches do not allocate.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    pass: Vec<u128>,
    frontier: Vec<u128>,
    next: Vec<u128>,
}

/// Fills `out` with the cells within 4-connected path distance `r` of `centre` through cells
/// of `passable` (the centre itself always included). `r ≤ MAX_WINDOW_RADIUS`.
pub fn reach4(passable: &BitRows, centre: CellIndex, r: u32, out: &mut Window) {
    reach4_layers(
        passable,
        centre,
        r,
        out,
        &mut Scratch::default(),
        |_, _, _, _| {},
    );
}

/// [`reach4`] that also reports each layer: `layer(k, y, x0, bits)` gets, for every row of the
/// window, the cells first reached at distance `k` (bit `i` is column `x0 + i`).
pub fn reach4_layers(
    passable: &BitRows,
    centre: CellIndex,
    r: u32,
    out: &mut Window,
    scratch: &mut Scratch,
    mut layer: impl FnMut(u32, i64, i64, u128),
) {
    assert!(r <= MAX_WINDOW_RADIUS, "window radius");
    let (cx, cy) = (
        (centre % passable.width) as i64,
        (centre / passable.width) as i64,
    );
    let side = (2 * r + 1) as usize;
    let x0 = cx - r as i64;
    let y0 = cy - r as i64;
    out.cx = cx;
    out.cy = cy;
    out.r = r;
    out.rows.clear();
    out.rows.resize(side, 0);
    let mask: u128 = (1u128 << side) - 1;
    let Scratch {
        pass,
        frontier,
        next,
    } = scratch;
    pass.clear();
    pass.extend((0..side as i64).map(|j| passable.row_window(y0 + j, x0, side as u32) & mask));
    frontier.clear();
    frontier.resize(side, 0);
    next.clear();
    next.resize(side, 0);
    let centre_row = r as usize;
    frontier[centre_row] = 1u128 << r;
    out.rows[centre_row] = 1u128 << r;
    layer(0, cy, x0, 1u128 << r);
    for k in 1..=r as usize {
        // Layer k lies in rows centre ± k.
        let lo = centre_row - k;
        let hi = centre_row + k;
        let mut any = false;
        for j in lo..=hi {
            let f = frontier[j];
            let mut grow = f << 1 | f >> 1;
            if j > 0 {
                grow |= frontier[j - 1];
            }
            if j + 1 < side {
                grow |= frontier[j + 1];
            }
            let new = grow & pass[j] & !out.rows[j] & mask;
            next[j] = new;
            any |= new != 0;
        }
        for j in lo..=hi {
            out.rows[j] |= next[j];
            if next[j] != 0 {
                layer(k as u32, y0 + j as i64, x0, next[j]);
            }
        }
        std::mem::swap(frontier, next);
        for v in next[lo..=hi].iter_mut() {
            *v = 0;
        }
        if !any {
            break;
        }
    }
}

/// Calls `f(x)` for each set bit of `bits`, bit `i` meaning column `x0 + i`.
#[inline]
pub fn for_each_bit(mut bits: u128, x0: i64, mut f: impl FnMut(i64)) {
    while bits != 0 {
        let i = bits.trailing_zeros();
        f(x0 + i as i64);
        bits &= bits - 1;
    }
}

impl Window {
    /// The cells of the window that are also in `set`, as a window of the same centre.
    pub fn intersect(&self, set: &BitRows) -> Window {
        let mut out = Window::empty();
        self.intersect_into(set, &mut out);
        out
    }

    /// [`Window::intersect`] into an existing window (no allocation once it has grown).
    pub fn intersect_into(&self, set: &BitRows, out: &mut Window) {
        let side = 2 * self.r + 1;
        let x0 = self.cx - self.r as i64;
        let y0 = self.cy - self.r as i64;
        out.cx = self.cx;
        out.cy = self.cy;
        out.r = self.r;
        out.rows.clear();
        out.rows
            .extend(self.rows.iter().enumerate().map(|(j, &row)| {
                if row == 0 {
                    0
                } else {
                    row & set.row_window(y0 + j as i64, x0, side)
                }
            }));
    }

    /// |self ∩ other|, `other` being a window around another centre.
    pub fn count_and(&self, other: &Window) -> u32 {
        let x0 = self.cx - self.r as i64;
        let y0 = self.cy - self.r as i64;
        let shift = x0 - (other.cx - other.r as i64);
        if shift.abs() >= 128 {
            return 0;
        }
        let mut n = 0;
        for (j, &row) in self.rows.iter().enumerate() {
            if row == 0 {
                continue;
            }
            let oj = y0 + j as i64 - (other.cy - other.r as i64);
            if oj < 0 || oj >= other.rows.len() as i64 {
                continue;
            }
            let orow = other.rows[oj as usize];
            let aligned = if shift >= 0 {
                orow >> shift
            } else {
                orow << (-shift)
            };
            n += (row & aligned).count_ones();
        }
        n
    }

    /// Calls `f(x, y)` for every cell of the window.
    pub fn for_each(&self, mut f: impl FnMut(i64, i64)) {
        let x0 = self.cx - self.r as i64;
        let y0 = self.cy - self.r as i64;
        for (j, &row) in self.rows.iter().enumerate() {
            for_each_bit(row, x0, |x| f(x, y0 + j as i64));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Moves, Point};
    use crate::world::paths::{Search, Topology};
    use crate::world::testing::grid;
    use proptest::prelude::*;
    use std::sync::Arc;

    #[test]
    fn reach_matches_a_plain_bfs_around_walls() {
        let g = grid(&[
            "..........",
            ".@@@@@@@..",
            ".@......@.",
            ".@.@@@@.@.",
            "..........",
        ]);
        let pass = BitRows::from_fn(g.width(), g.height(), |c| g.is_free(c));
        let topo = Arc::new(Topology::of(&g, Moves::Four));
        let mut s = Search::new(&topo);
        for centre in [0, 23, 44] {
            for r in [0, 1, 3, 6, 12] {
                let mut w = Window::empty();
                reach4(&pass, centre, r, &mut w);
                s.run(&g, centre, r as f64, None);
                for c in 0..g.len() as u32 {
                    let p = g.point(c);
                    assert_eq!(
                        w.contains_xy(p.x, p.y),
                        s.distance(c).is_some(),
                        "centre {centre} r {r} cell {p}"
                    );
                }
            }
        }
    }

    #[test]
    fn row_windows_cross_word_boundaries() {
        let mut b = BitRows::new(200, 1, false);
        for x in [0u32, 63, 64, 127, 128, 199] {
            b.set(x, true);
        }
        let w = b.row_window(0, 60, 80);
        assert_eq!(w, (1 << 3) | (1 << 4) | (1 << 67) | (1 << 68));
        assert_eq!(b.row_window(0, -5, 10), 1 << 5);
        assert_eq!(b.row_window(1, 0, 10), 0);
    }

    proptest! {
        /// Intersections counted with shifted windows equal the counts over explicit cells.
        #[test]
        fn window_counts_equal_explicit_counts(
            obstacles in proptest::collection::vec((0i64..30, 0i64..20), 0..80),
            marks in proptest::collection::vec((0i64..30, 0i64..20), 0..80),
            a in (0i64..30, 0i64..20), b in (0i64..30, 0i64..20), ra in 0u32..9, rb in 0u32..9,
        ) {
            let mut g = crate::model::Grid::new(30, 20).unwrap();
            for (x, y) in obstacles { g.set_free_at(Point::new(x, y), false); }
            let pass = BitRows::from_fn(30, 20, |c| g.is_free(c));
            let mut set = BitRows::new(30, 20, false);
            for (x, y) in marks { set.set(g.index(Point::new(x, y)).unwrap(), true); }
            let (mut wa, mut wb) = (Window::empty(), Window::empty());
            reach4(&pass, g.index(Point::new(a.0, a.1)).unwrap(), ra, &mut wa);
            reach4(&pass, g.index(Point::new(b.0, b.1)).unwrap(), rb, &mut wb);
            let cells: Vec<Point> = (0..600).map(|c| g.point(c)).collect();
            let n1 = cells.iter().filter(|p| wa.contains_xy(p.x, p.y) && set.get(g.index(**p).unwrap())).count() as u32;
            let n2 = cells.iter().filter(|p| wa.contains_xy(p.x, p.y) && wb.contains_xy(p.x, p.y) && set.get(g.index(**p).unwrap())).count() as u32;
            prop_assert_eq!(wa.count_with(&set), n1);
            prop_assert_eq!(wa.count_with_and(&set, &wb), n2);
            prop_assert_eq!(wa.intersect(&set).count_and(&wb), n2);
            prop_assert_eq!(wa.intersect(&set).len(), n1);
            let mut listed = 0;
            wa.for_each(|x, y| { assert!(wa.contains_xy(x, y)); listed += 1; });
            prop_assert_eq!(listed, wa.len());
        }
    }
}
