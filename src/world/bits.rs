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

/// Words per row: two for every grid up to 128 cells wide, so that such a row always reads
/// as one `u128`.
fn words_per_row(width: u32) -> usize {
    (width as usize).div_ceil(64).max(2)
}

/// Defines `$name`, which runs `$portable` compiled for AVX2 when the processor has it
/// (detected at run time; the build stays portable), else `$portable` as it is, and that AVX2
/// copy `$avx2`. Only for loops of integer operations, whose result is the same either way; the
/// crate's only `unsafe` is here.
macro_rules! avx2_or_portable {
    ($(#[$doc:meta])* fn $name:ident, $avx2:ident = $portable:ident($($arg:ident: $ty:ty),*) -> $ret:ty) => {
        $(#[$doc])*
        #[inline]
        fn $name($($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the processor supports AVX2, checked just above.
                return unsafe { $avx2($($arg),*) };
            }
            $portable($($arg),*)
        }

        #[doc = concat!("[`", stringify!($name), "`] compiled for AVX2.")]
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        fn $avx2($($arg: $ty),*) -> $ret {
            $portable($($arg),*)
        }
    };
}

/// A set of cells as one bit per cell, row by row (by default of a grid of no cells).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct BitRows {
    width: u32,
    height: u32,
    words: usize,
    bits: Vec<u64>,
}

impl BitRows {
    /// An empty set (or a full one with `full`).
    pub fn new(width: u32, height: u32, full: bool) -> BitRows {
        let words = words_per_row(width);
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

    /// [`BitRows::window_row`] for the `n` rows from `y0`, appended to `out`: the shift and
    /// the mask are worked out once for all of them.
    pub fn window_rows(&self, y0: i64, x0: i64, len: u32, n: usize, out: &mut Vec<u128>) {
        out.reserve(n);
        if self.words != 2 || len == 0 || x0 >= 128 || x0 <= -128 {
            out.extend((0..n as i64).map(|j| self.row_window(y0 + j, x0, len)));
            return;
        }
        let mask = if len < 128 {
            (1u128 << len) - 1
        } else {
            u128::MAX
        };
        let (right, shift) = (x0 >= 0, x0.unsigned_abs() as u32);
        // Rows off the grid read 0; the others are shifted and masked, over slices of known
        // lengths (no bounds tests in the loop).
        let start = out.len();
        out.resize(start + n, 0);
        let h = self.height as i64;
        let (lo, hi) = (y0.clamp(0, h), (y0 + n as i64).clamp(0, h));
        if lo < hi {
            let dst = &mut out[start + (lo - y0) as usize..start + (hi - y0) as usize];
            let src = &self.bits[2 * lo as usize..2 * hi as usize];
            for (o, pair) in dst.iter_mut().zip(src.chunks_exact(2)) {
                let row = pair[0] as u128 | (pair[1] as u128) << 64;
                *o = if right { row >> shift } else { row << shift } & mask;
            }
        }
    }

    #[inline]
    fn row_window(&self, y: i64, x0: i64, len: u32) -> u128 {
        if y < 0 || y >= self.height as i64 || len == 0 {
            return 0;
        }
        let start = y as usize * self.words;
        let mask = if len < 128 {
            (1u128 << len) - 1
        } else {
            u128::MAX
        };
        if self.words == 2 {
            // Grids up to 128 cells wide: the whole row is one u128.
            let row = self.bits[start] as u128 | (self.bits[start + 1] as u128) << 64;
            let v = if x0 >= 128 || x0 <= -128 {
                0
            } else if x0 >= 0 {
                row >> x0
            } else {
                row << (-x0)
            };
            return v & mask;
        }
        let row = &self.bits[start..start + self.words];
        let word = |i: i64| -> u128 {
            if i >= 0 && (i as usize) < row.len() {
                row[i as usize] as u128
            } else {
                0
            }
        };
        // Bits [x0, x0 + 128) of the row from the (up to three) words covering them.
        let w0 = x0.div_euclid(64);
        let b = x0.rem_euclid(64) as u32;
        let low = word(w0) | word(w0 + 1) << 64;
        let mut v = low >> b;
        if b > 0 {
            v |= word(w0 + 2) << (128 - b);
        }
        v & mask
    }
}

/// A set of cells within a square window of radius `r` around a centre.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Window {
    cx: i64,
    cy: i64,
    r: u32,
    rows: Vec<u128>,
    /// Set when the window is a whole obstacle-free diamond (see [`reach4_shortcut`]): then
    /// every cell's path distance from the centre is its Manhattan distance.
    diamond: bool,
}

impl Window {
    pub fn empty() -> Window {
        Window {
            cx: 0,
            cy: 0,
            r: 0,
            rows: Vec::new(),
            diamond: false,
        }
    }

    /// Whether the set is an obstacle-free diamond, so that path distances from the centre
    /// are Manhattan distances.
    pub fn is_diamond(&self) -> bool {
        self.diamond
    }

    /// The centre `(x, y)`.
    pub fn centre(&self) -> (i64, i64) {
        (self.cx, self.cy)
    }

    pub fn radius(&self) -> u32 {
        self.r
    }

    /// The rows of the window, top to bottom; bit `i` of a row is column `cx − r + i`.
    pub fn rows(&self) -> &[u128] {
        &self.rows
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
        let (x0, y0) = (self.cx - self.r as i64, self.cy - self.r as i64);
        if set.words == 2 && x0.abs() < 128 {
            // Grids up to 128 columns: a grid row is one u128, shifted to the window's columns
            // in a loop over the rows both hold, without bounds tests.
            let first = (-y0).max(0);
            let end = (self.rows.len() as i64).min(set.height as i64 - y0);
            if first >= end {
                return 0;
            }
            let ours = &self.rows[first as usize..end as usize];
            let grid = &set.bits[2 * (first + y0) as usize..2 * (end + y0) as usize];
            let pairs = ours.iter().zip(grid.chunks_exact(2));
            let row = |p: &[u64]| p[0] as u128 | (p[1] as u128) << 64;
            return if x0 >= 0 {
                pairs.map(|(&a, p)| (a & row(p) >> x0).count_ones()).sum()
            } else {
                pairs.map(|(&a, p)| (a & row(p) << -x0).count_ones()).sum()
            };
        }
        // Row by row, skipping empty rows (a neighbourhood's jobs are usually few).
        let mut n = 0;
        for (j, &row) in self.rows.iter().enumerate() {
            if row != 0 {
                n += (row & set.row_window(y0 + j as i64, x0, side)).count_ones();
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
    /// The diamond |dx| + |dy| ≤ r of the last radius, as window rows.
    diamond: Vec<u128>,
    /// Low and high words of passability and of the sets within k − 1 and k steps, for
    /// windows wider than 64 columns ([`grow_window_halves`]).
    halves: [Vec<u64>; 6],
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

/// [`reach4`] with a shortcut: when no obstacle lies inside the diamond |dx| + |dy| ≤ r,
/// the reach is that diamond clipped to the grid (a monotone path to any of its cells stays
/// inside it), and no search is needed.
pub fn reach4_shortcut(
    passable: &BitRows,
    centre: CellIndex,
    r: u32,
    out: &mut Window,
    scratch: &mut Scratch,
) {
    assert!(r <= MAX_WINDOW_RADIUS, "window radius");
    let (cx, cy) = (
        (centre % passable.width) as i64,
        (centre / passable.width) as i64,
    );
    let side = 2 * r + 1;
    let (x0, y0) = (cx - r as i64, cy - r as i64);
    let lo = x0.max(0);
    let hi = (x0 + side as i64).min(passable.width as i64);
    let in_grid_cols: u128 = if lo < hi {
        ((1u128 << (hi - lo)) - 1) << (lo - x0)
    } else {
        0
    };
    out.rows.clear();
    out.rows.reserve_exact(side as usize);
    scratch.pass.clear();
    passable.window_rows(y0, x0, side, side as usize, &mut scratch.pass);
    if scratch.diamond.len() != side as usize {
        scratch.diamond = (0..side)
            .map(|j| {
                let spread = r - j.abs_diff(r);
                ((1u128 << (2 * spread + 1)) - 1) << (r - spread)
            })
            .collect();
    }
    let (pass, diamond) = (
        &scratch.pass[..side as usize],
        &scratch.diamond[..side as usize],
    );
    out.rows.extend(
        pass.iter()
            .zip(diamond)
            .map(|(&pass, &diamond)| diamond & pass),
    );
    // Any obstacle in the diamond, on the grid: off-grid rows and columns read as obstacles
    // but do not count.
    let on_grid =
        (-y0).max(0) as usize..(passable.height as i64 - y0).clamp(0, side as i64) as usize;
    let blocked = pass[on_grid.clone()]
        .iter()
        .zip(&diamond[on_grid])
        .fold(0, |acc, (&pass, &diamond)| acc | (diamond & !pass));
    let clear = blocked & in_grid_cols == 0;
    out.cx = cx;
    out.cy = cy;
    out.r = r;
    out.diamond = clear;
    if !clear {
        search_window(centre, r, out, scratch, |_, _, _, _| {});
    }
}

/// [`reach4`] that also reports each layer: `layer(k, y, x0, bits)` gets, for every row of the
/// window, the cells first reached at distance `k` (bit `i` is column `x0 + i`).
pub fn reach4_layers(
    passable: &BitRows,
    centre: CellIndex,
    r: u32,
    out: &mut Window,
    scratch: &mut Scratch,
    layer: impl FnMut(u32, i64, i64, u128),
) {
    assert!(r <= MAX_WINDOW_RADIUS, "window radius");
    let (cx, cy) = (
        (centre % passable.width) as i64,
        (centre / passable.width) as i64,
    );
    let side = 2 * r + 1;
    let (x0, y0) = (cx - r as i64, cy - r as i64);
    out.cx = cx;
    out.cy = cy;
    out.r = r;
    out.diamond = false;
    scratch.pass.clear();
    passable.window_rows(y0, x0, side, side as usize, &mut scratch.pass);
    search_window(centre, r, out, scratch, layer);
}

/// The layered search of [`reach4_layers`] over the passability rows already in `scratch.pass`
/// and the centre already in `out`: the set within k steps is the set within k − 1 steps
/// grown by one step through passable cells, over the window's rows cy ± k only (both sets
/// are empty outside them), until k = r or a layer adds nothing. Windows of at most 64
/// columns run on `u64` rows, wider ones on `u128`.
fn search_window(
    centre: CellIndex,
    r: u32,
    out: &mut Window,
    scratch: &mut Scratch,
    layer: impl FnMut(u32, i64, i64, u128),
) {
    let _ = centre;
    let side = 2 * r as usize + 1;
    let (y0, x0) = (out.cy - r as i64, out.cx - r as i64);
    if side <= 64 {
        grow_window_u64(&scratch.pass, r, &mut out.rows, y0, x0, layer);
    } else {
        grow_window_halves(
            &scratch.pass,
            r,
            &mut out.rows,
            y0,
            x0,
            &mut scratch.halves,
            layer,
        );
    }
}

/// The layered growth of [`search_window`] for windows wider than 64 columns: each `u128` row
/// as its low and high words in separate arrays, so that a layer is one [`grow_band`] (on
/// 256-bit vectors where the processor has them; the same bits as shifting `u128` rows, which
/// [`grow_window_u128`] does, one row at a time). The band of a layer is cut to the rows of the
/// window inside the grid, `rows_in_grid`: the others have no passable cell and stay empty.
fn grow_window_halves(
    pass: &[u128],
    r: u32,
    rows: &mut Vec<u128>,
    y0: i64,
    x0: i64,
    halves: &mut [Vec<u64>; 6],
    mut layer: impl FnMut(u32, i64, i64, u128),
) {
    let side = 2 * r as usize + 1;
    debug_assert!(pass.len() == side && r <= MAX_WINDOW_RADIUS);
    let [pl, ph, sl, sh, tl, th] = halves;
    pl.clear();
    pl.extend(pass.iter().map(|&v| v as u64));
    ph.clear();
    ph.extend(pass.iter().map(|&v| (v >> 64) as u64));
    // The sets within k − 1 and k steps, each with a zero row above and below the window:
    // row j's neighbours are entries j and j + 2, without bounds tests.
    for v in [&mut *sl, &mut *sh, &mut *tl, &mut *th] {
        v.clear();
        v.resize(side + 2, 0);
    }
    // Window rows j with a passable cell lie in first ..= last (rows off the grid have none).
    let first = pass.iter().position(|&v| v != 0).unwrap_or(side);
    let last = pass.iter().rposition(|&v| v != 0).unwrap_or(0);
    let c = r as usize;
    sl[c + 1] = 1 << r;
    layer(0, y0 + c as i64, x0, 1u128 << r);
    for k in 1..=c {
        // Rows c ± k, within the rows that have passable cells (the others stay empty; the
        // centre's row always counts, as the centre is in the set even when an obstacle).
        let lo = (c - k).max(first.min(c));
        let hi = (c + k).min(last.max(c));
        let n = hi + 1 - lo;
        let (fl, fh) = (&sl[lo..lo + n + 2], &sh[lo..lo + n + 2]);
        let (xl, xh) = (&mut tl[lo + 1..lo + n + 1], &mut th[lo + 1..lo + n + 1]);
        if grow_band(fl, fh, xl, xh, &pl[lo..lo + n], &ph[lo..lo + n]) == 0 {
            break; // Nothing new: the set is saturated (and t is stale).
        }
        for i in 0..n {
            let (g, cur) = (
                xl[i] as u128 | (xh[i] as u128) << 64,
                fl[i + 1] as u128 | (fh[i + 1] as u128) << 64,
            );
            let new = g & !cur;
            if new != 0 {
                layer(k as u32, y0 + (lo + i) as i64, x0, new);
            }
        }
        std::mem::swap(sl, tl);
        std::mem::swap(sh, th);
    }
    rows.clear();
    rows.extend(
        sl[1..=side]
            .iter()
            .zip(&sh[1..=side])
            .map(|(&l, &h)| l as u128 | (h as u128) << 64),
    );
}

macro_rules! grow_window {
    ($name:ident, $word:ty, $rows:expr, $step:ident) => {
        /// The layered growth of [`search_window`] on rows of this word width: `pass` holds the
        /// window's passability rows (bits past the window's side clear); `layer(k, y, x0,
        /// bits)` gets, row by row, the cells first reached at distance `k`.
        fn $name(
            pass: &[u128],
            r: u32,
            rows: &mut Vec<u128>,
            y0: i64,
            x0: i64,
            mut layer: impl FnMut(u32, i64, i64, u128),
        ) {
            const ROWS: usize = $rows;
            let side = 2 * r as usize + 1;
            debug_assert!(side + 9 <= ROWS && pass.len() == side);
            let mut p = [0 as $word; ROWS];
            for (q, &v) in p.iter_mut().zip(pass) {
                *q = v as $word;
            }
            // The sets within k − 1 and k steps, each with a zero row above and below the
            // window: row j's neighbours are entries j and j + 2, without bounds tests.
            let mut buf = [0 as $word; 2 * ROWS];
            let (a, b) = buf.split_at_mut(ROWS);
            let (mut s, mut t) = (a, b);
            let c = r as usize;
            s[c + 1] = 1 << r;
            layer(0, y0 + c as i64, x0, 1u128 << r);
            for k in 1..=c {
                // Rows c ± k of the window, as slices of known lengths (no bounds tests).
                let (lo, n) = (c - k, 2 * k + 1);
                // Whole blocks of eight rows (the vector loop's, with no remainder): the rows
                // past the band stay empty, as no row of the set is next to them.
                let m = n.next_multiple_of(8);
                if $step(
                    &s[lo..lo + m + 2],
                    &mut t[lo + 1..lo + m + 1],
                    &p[lo..lo + m],
                ) == 0
                {
                    break; // Nothing new: the set is saturated (and t is stale).
                }
                let (src, dst) = (&s[lo..lo + n + 2], &t[lo + 1..lo + n + 1]);
                for (i, (&g, &cur)) in dst.iter().zip(&src[1..n + 1]).enumerate() {
                    let new = g & !cur;
                    if new != 0 {
                        layer(k as u32, y0 + (lo + i) as i64, x0, new as u128);
                    }
                }
                std::mem::swap(&mut s, &mut t);
            }
            rows.clear();
            rows.extend(s[1..=side].iter().map(|&v| v as u128));
        }
    };
}

grow_window!(grow_window_u64, u64, 74, grow_step_u64);
// The one-row-at-a-time build of wide windows, kept as the reference of [`grow_window_halves`].
#[cfg(test)]
grow_window!(grow_window_u128, u128, 138, grow_step_portable);

avx2_or_portable! {
    /// One layer of [`grow_window_u64`] over `dst.len()` rows: `dst` becomes the rows within
    /// one step of `src` (the same rows with one above and one below) through `pass`;
    /// returns the bits that grew. On 256-bit vectors where the processor has them.
    fn grow_step_u64, grow_step_u64_avx2 = grow_step_portable(
        src: &[u64],
        dst: &mut [u64],
        pass: &[u64]
    ) -> u64
}

/// [`grow_step_u64`] for any word (and the body of its AVX2 version).
#[inline(always)]
fn grow_step_portable<W>(src: &[W], dst: &mut [W], pass: &[W]) -> W
where
    W: Copy
        + Default
        + PartialEq
        + std::ops::BitOr<Output = W>
        + std::ops::BitAnd<Output = W>
        + std::ops::BitXor<Output = W>
        + std::ops::BitOrAssign
        + std::ops::Shl<u32, Output = W>
        + std::ops::Shr<u32, Output = W>,
{
    let n = dst.len();
    let (src, pass) = (&src[..n + 2], &pass[..n]);
    let mut grew = W::default();
    for i in 0..n {
        let cur = src[i + 1];
        // The centre stays in the set even when it is an obstacle.
        let g = ((cur | cur << 1 | cur >> 1 | src[i] | src[i + 2]) & pass[i]) | cur;
        dst[i] = g;
        grew |= g ^ cur;
    }
    grew
}

/// Scratch rows for [`reach4_rows`] and [`reach4_rows_set`].
#[derive(Debug, Clone, Default)]
pub struct RowScratch {
    frontier: Vec<u64>,
    next: Vec<u64>,
    wide: [Vec<u128>; 3],
    frontier_wide: Vec<u128>,
    /// Low and high words of passability, frontier, next frontier and seen rows.
    halves: [Vec<u64>; 8],
}

impl BitRows {
    /// Makes this the empty set of a `width` × `height` grid, reusing its memory.
    pub fn reset(&mut self, width: u32, height: u32) {
        self.width = width;
        self.height = height;
        self.words = words_per_row(width);
        self.bits.clear();
        self.bits.resize(self.words * height as usize, 0);
    }

    /// Words of memory the set holds.
    pub fn len_words(&self) -> usize {
        self.bits.len()
    }

    /// Calls `f(cell)` for every cell of self ∩ `other` (a set of the same grid), in
    /// increasing cell index.
    pub fn for_each_common(&self, other: &BitRows, mut f: impl FnMut(CellIndex)) {
        let words = self.words;
        for (i, (a, b)) in self.bits.iter().zip(&other.bits).enumerate() {
            let mut bits = a & b;
            while bits != 0 {
                let x = (i % words) * 64 + bits.trailing_zeros() as usize;
                f(((i / words) * self.width as usize + x) as CellIndex);
                bits &= bits - 1;
            }
        }
    }

    /// self ∩ `other` (a set of the same grid) into `out`, reusing its memory.
    pub fn intersect_into(&self, other: &BitRows, out: &mut BitRows) {
        out.width = self.width;
        out.height = self.height;
        out.words = self.words;
        out.bits.clear();
        out.bits
            .extend(self.bits.iter().zip(&other.bits).map(|(a, b)| a & b));
    }

    /// Calls `f(cell, in_other)` for every cell in exactly one of self and `other` (a set of
    /// the same grid), `in_other` saying which, in increasing cell index.
    pub fn for_each_difference(&self, other: &BitRows, mut f: impl FnMut(CellIndex, bool)) {
        let words = self.words;
        for (i, (a, b)) in self.bits.iter().zip(&other.bits).enumerate() {
            let mut bits = a ^ b;
            while bits != 0 {
                let bit = bits.trailing_zeros();
                let x = (i % words) * 64 + bit as usize;
                f(
                    ((i / words) * self.width as usize + x) as CellIndex,
                    b >> bit & 1 == 1,
                );
                bits &= bits - 1;
            }
        }
    }

    /// Calls `f(cell)` for every cell of self not in `other` (a set of the same grid), in
    /// increasing cell index.
    pub fn for_each_minus(&self, other: &BitRows, mut f: impl FnMut(CellIndex)) {
        let words = self.words;
        for (i, (a, b)) in self.bits.iter().zip(&other.bits).enumerate() {
            let mut bits = a & !b;
            while bits != 0 {
                let x = (i % words) * 64 + bits.trailing_zeros() as usize;
                f(((i / words) * self.width as usize + x) as CellIndex);
                bits &= bits - 1;
            }
        }
    }

    /// Makes this `a ∩ b` (two sets of one grid), reusing its memory.
    pub fn assign_and(&mut self, a: &BitRows, b: &BitRows) {
        self.width = a.width;
        self.height = a.height;
        self.words = a.words;
        self.bits.clear();
        self.bits
            .extend(a.bits.iter().zip(&b.bits).map(|(x, y)| x & y));
    }

    /// Number of cells.
    pub fn count(&self) -> u32 {
        self.bits.iter().map(|b| b.count_ones()).sum()
    }

    /// The cell of rank `n` (from 0) in increasing cell index, if the set has more than `n`.
    pub fn nth(&self, mut n: u32) -> Option<CellIndex> {
        for (i, &word) in self.bits.iter().enumerate() {
            let ones = word.count_ones();
            if n >= ones {
                n -= ones;
                continue;
            }
            let mut bits = word;
            for _ in 0..n {
                bits &= bits - 1;
            }
            let x = (i % self.words) * 64 + bits.trailing_zeros() as usize;
            return Some(((i / self.words) * self.width as usize + x) as CellIndex);
        }
        None
    }

    /// |self ∩ other ∩ window| is computed by [`Window::count_with`]; this is |self ∩ other|.
    ///
    /// The intersections of neighbourhood sums at large margins, whole grids each: on 256-bit
    /// vectors where the processor has them (detected once at run time, as [`grow_band`]).
    pub fn count_and(&self, other: &BitRows) -> u32 {
        count_words_and(&self.bits, &other.bits)
    }
}

impl BitRows {
    /// self ∩ `other` (a set of the same grid) into `out`, reusing its memory, with
    /// |self ∩ other| and |self ∩ other ∩ `also`| counted in the same pass (a neighbourhood's
    /// jobs and the deciding agent's share of them, at large margins).
    pub fn intersect_counting(
        &self,
        other: &BitRows,
        also: &BitRows,
        out: &mut BitRows,
    ) -> (u32, u32) {
        out.width = self.width;
        out.height = self.height;
        out.words = self.words;
        // Every word is written below: no need to clear a set of the right length first.
        out.bits.resize(self.bits.len(), 0);
        and_counting(&self.bits, &other.bits, &also.bits, &mut out.bits)
    }
}

avx2_or_portable! {
    /// out_i = a_i ∩ b_i, with Σ |out_i| and Σ |out_i ∩ c_i| ([`BitRows::intersect_counting`]).
    fn and_counting, and_counting_avx2 = and_counting_portable(a: &[u64], b: &[u64], c: &[u64], out: &mut [u64]) -> (u32, u32)
}

/// [`and_counting`] for any processor (and the body of its AVX2 version).
#[inline(always)]
fn and_counting_portable(a: &[u64], b: &[u64], c: &[u64], out: &mut [u64]) -> (u32, u32) {
    let n = out.len();
    let (a, b, c) = (&a[..n], &b[..n], &c[..n]);
    let (mut all, mut shared) = (0, 0);
    for i in 0..n {
        let x = a[i] & b[i];
        out[i] = x;
        all += x.count_ones();
        shared += (x & c[i]).count_ones();
    }
    (all, shared)
}

avx2_or_portable! {
    /// Σ |a_i ∩ b_i| over two sets' words ([`BitRows::count_and`]).
    fn count_words_and, count_and_avx2 = count_and_portable(a: &[u64], b: &[u64]) -> u32
}

/// [`BitRows::count_and`] for any processor (and the body of its AVX2 version).
#[inline(always)]
fn count_and_portable(a: &[u64], b: &[u64]) -> u32 {
    a.iter().zip(b).map(|(a, b)| (a & b).count_ones()).sum()
}

/// [`reach4_layers`] for any radius, over whole rows of the grid: fills `out` with the cells
/// within 4-connected path distance `r` of `centre` through `passable`, and reports each new
/// layer `k` word by word as `layer(k, y, x0, bits)` (bit `i` is column `x0 + i`).
pub fn reach4_rows(
    passable: &BitRows,
    centre: CellIndex,
    r: u32,
    out: &mut BitRows,
    scratch: &mut RowScratch,
    mut layer: impl FnMut(u32, i64, i64, u64),
) {
    let (w, h, words) = (passable.width, passable.height, passable.words);
    out.reset(w, h);
    if words <= 2 {
        return reach4_rows_narrow(passable, centre, r, out, scratch, layer);
    }
    let RowScratch { frontier, next, .. } = scratch;
    frontier.clear();
    frontier.resize(words * h as usize, 0);
    next.clear();
    next.resize(words * h as usize, 0);
    let (cx, cy) = ((centre % w) as usize, (centre / w) as usize);
    let ci = cy * words + cx / 64;
    frontier[ci] = 1u64 << (cx % 64);
    out.bits[ci] = frontier[ci];
    layer(0, cy as i64, (cx / 64 * 64) as i64, frontier[ci]);
    let last_mask = if w % 64 == 0 {
        u64::MAX
    } else {
        (1u64 << (w % 64)) - 1
    };
    let (mut lo, mut hi) = (cy, cy);
    for k in 1..=r {
        // Layer k lies in rows cy ± k.
        let (nlo, nhi) = (lo.saturating_sub(1), (hi + 1).min(h as usize - 1));
        let mut any = false;
        for y in nlo..=nhi {
            let row = y * words;
            for q in 0..words {
                let f = frontier[row + q];
                let left_in = if q > 0 {
                    frontier[row + q - 1] >> 63
                } else {
                    0
                };
                let right_in = if q + 1 < words {
                    frontier[row + q + 1] << 63
                } else {
                    0
                };
                let mut grow = f << 1 | left_in | f >> 1 | right_in;
                if y > 0 {
                    grow |= frontier[row - words + q];
                }
                if y + 1 < h as usize {
                    grow |= frontier[row + words + q];
                }
                let mut new = grow & passable.bits[row + q] & !out.bits[row + q];
                if q + 1 == words {
                    new &= last_mask;
                }
                next[row + q] = new;
                any |= new != 0;
            }
        }
        for y in lo..=hi {
            for q in 0..words {
                frontier[y * words + q] = 0;
            }
        }
        for y in nlo..=nhi {
            for q in 0..words {
                let i = y * words + q;
                let new = next[i];
                if new != 0 {
                    out.bits[i] |= new;
                    layer(k, y as i64, (q * 64) as i64, new);
                }
                frontier[i] = new;
                next[i] = 0;
            }
        }
        lo = nlo;
        hi = nhi;
        if !any {
            break;
        }
    }
}

/// The set of [`reach4_rows`] without its layers: the cells within 4-connected path distance
/// `r` of `centre` through `passable`, for any radius.
///
/// Large margins (R_c > [`MAX_WINDOW_RADIUS`]) make this the hot path: a whole-map search
/// for every candidate frontier. On grids of at most 128 columns the low and high words of
/// the rows are kept in separate arrays and no layer is reported, so that one layer is a
/// loop without branches over rows that the compiler vectorises; the search stops as soon
/// as a layer adds nothing (the component is exhausted).
pub fn reach4_rows_set(
    passable: &BitRows,
    centre: CellIndex,
    r: u32,
    out: &mut BitRows,
    scratch: &mut RowScratch,
) {
    if passable.words != 2 {
        return reach4_rows(passable, centre, r, out, scratch, |_, _, _, _| {});
    }
    grow_rows_halves(passable, centre, r, out, scratch, |_, _, _, _, _, _| {});
}

/// The search of [`reach4_rows_set`] on grids of two words a row, calling
/// `layer(k, lo, low, high, old_low, old_high)` after layer `k`: the rows from `lo` of the set
/// within `k` steps and of the set within `k − 1` steps (their difference is layer `k`).
#[inline(always)]
fn grow_rows_halves(
    passable: &BitRows,
    centre: CellIndex,
    r: u32,
    out: &mut BitRows,
    scratch: &mut RowScratch,
    layer: impl FnMut(u32, usize, &[u64], &[u64], &[u64], &[u64]),
) {
    let w = passable.width as usize;
    load_halves(passable, scratch);
    let [_, _, sl, sh, ..] = &mut scratch.halves;
    let (cx, cy) = (centre as usize % w, centre as usize / w);
    if cx < 64 {
        sl[cy + 1] = 1 << cx;
    } else {
        sh[cy + 1] = 1 << (cx - 64);
    }
    grow_halves_from(passable, centre, 1, r, out, scratch, layer);
}

/// Readies `scratch` for [`grow_halves_from`] on `passable` (two words a row): its low and
/// high words of passability, and empty sets.
fn load_halves(passable: &BitRows, scratch: &mut RowScratch) {
    let (w, h) = (passable.width as usize, passable.height as usize);
    let [pl, ph, sl, sh, tl, th, _, _] = &mut scratch.halves;
    let (lmask, hmask) = match w {
        0..64 => ((1u64 << w) - 1, 0),
        64..128 => (u64::MAX, (1u64 << (w - 64)) - 1),
        _ => (u64::MAX, u64::MAX),
    };
    pl.clear();
    pl.extend(passable.bits.iter().step_by(2).map(|&b| b & lmask));
    ph.clear();
    ph.extend(passable.bits.iter().skip(1).step_by(2).map(|&b| b & hmask));
    // The set within k steps, and the next one. Each has a zero row above and below the
    // grid: row y's neighbours are entries y and y + 2, without bounds tests.
    for v in [&mut *sl, &mut *sh, &mut *tl, &mut *th] {
        v.clear();
        v.resize(h + 2, 0);
    }
}

/// The layers `from ..= r` of [`grow_rows_halves`], the set within `from − 1` steps of
/// `centre` being in the scratch's third and fourth halves (rows 1 ..= height, after
/// [`load_halves`]); the set within `r` steps (or less, once saturated) goes to `out`.
#[inline(always)]
fn grow_halves_from(
    passable: &BitRows,
    centre: CellIndex,
    from: u32,
    r: u32,
    out: &mut BitRows,
    scratch: &mut RowScratch,
    mut layer: impl FnMut(u32, usize, &[u64], &[u64], &[u64], &[u64]),
) {
    let (w, h) = (passable.width as usize, passable.height as usize);
    out.reset(passable.width, passable.height);
    let [pl, ph, sl, sh, tl, th, _, _] = &mut scratch.halves;
    let cy = centre as usize / w;
    for k in from as usize..=r as usize {
        // Within k steps is within one step of the set within k − 1 steps, which lies in rows
        // cy ± (k − 1): only rows cy ± k change, and both sets are zero outside them.
        let (lo, hi) = (cy.saturating_sub(k), (cy + k).min(h - 1));
        let n = hi + 1 - lo;
        let (fl, fh) = (&sl[lo..lo + n + 2], &sh[lo..lo + n + 2]);
        let (xl, xh) = (&mut tl[lo + 1..lo + n + 1], &mut th[lo + 1..lo + n + 1]);
        let (pl, ph) = (&pl[lo..lo + n], &ph[lo..lo + n]);
        if grow_band(fl, fh, xl, xh, pl, ph) == 0 {
            break; // Nothing new: the set is saturated.
        }
        layer(k as u32, lo, xl, xh, &fl[1..n + 1], &fh[1..n + 1]);
        std::mem::swap(sl, tl);
        std::mem::swap(sh, th);
    }
    for y in 0..h {
        out.bits[2 * y] = sl[y + 1];
        out.bits[2 * y + 1] = sh[y + 1];
    }
}

avx2_or_portable! {
    /// One layer of [`grow_rows_halves`] over a band of `n` rows: `xl`, `xh` (low and high
    /// words) become the rows within one step of `fl`, `fh` (the band with a row above and
    /// below it) through `pl`, `ph`; returns the bits that grew (zero when the set is
    /// saturated). The hot loop at large margins, on 256-bit vectors where the processor has
    /// them.
    fn grow_band, grow_band_avx2 = grow_band_portable(
        fl: &[u64],
        fh: &[u64],
        xl: &mut [u64],
        xh: &mut [u64],
        pl: &[u64],
        ph: &[u64]
    ) -> u64
}

/// [`grow_band`] for any processor (and the body of its AVX2 version).
#[inline(always)]
fn grow_band_portable(
    fl: &[u64],
    fh: &[u64],
    xl: &mut [u64],
    xh: &mut [u64],
    pl: &[u64],
    ph: &[u64],
) -> u64 {
    let n = xl.len();
    let (fl, fh, xh, pl, ph) = (&fl[..n + 2], &fh[..n + 2], &mut xh[..n], &pl[..n], &ph[..n]);
    let mut grew = 0u64;
    for i in 0..n {
        let (l, hw) = (fl[i + 1], fh[i + 1]);
        let gl = (l | l << 1 | l >> 1 | hw << 63 | fl[i] | fl[i + 2]) & pl[i];
        let gh = (hw | hw << 1 | hw >> 1 | l >> 63 | fh[i] | fh[i + 2]) & ph[i];
        // The centre is in the set even when it is an obstacle.
        let (gl, gh) = (gl | l, gh | hw);
        xl[i] = gl;
        xh[i] = gh;
        grew |= (gl ^ l) | (gh ^ hw);
    }
    grew
}

/// The distance [`reach4_rows_dist`] gives a cell that its set does not hold.
pub const UNREACHED: u16 = u16::MAX;

/// Largest radius whose distances [`reach4_rows_dist`] can keep.
pub const MAX_DIST_RADIUS: u32 = u16::MAX as u32 - 2;

/// Every cell's path distance from a search's centre, as bit planes: plane p (1 ≤ p < 16)
/// holds bit p of every cell's distance and plane 0 the cells reached; bit 0 needs no plane,
/// as a 4-connected step changes the parity of x + y. Word q of row y of plane p is entry
/// `(p · words + q) · height + y`, so that a plane's half rows are contiguous for the layers
/// of [`grow_rows_halves`]. A layer of a search costs a few word operations a row, where one
/// `u16` a cell cost a write a cell; a read costs a word a plane, and only the few cells that
/// repairs and members look at are read.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Distances {
    planes: Vec<u64>,
    width: u32,
    height: u32,
    words: usize,
    /// Planes 0 .. count (bits of r + 1 at most).
    count: usize,
    /// Parity of the centre's x + y.
    parity: u32,
}

impl Distances {
    /// Empty planes for a search within `r` steps of `centre` on a `width` × `height` grid.
    fn reset(&mut self, width: u32, height: u32, centre: CellIndex, r: u32) {
        self.width = width;
        self.height = height;
        self.words = words_per_row(width);
        self.count = (32 - (r + 1).leading_zeros()) as usize;
        self.parity = (centre % width + centre / width) & 1;
        self.planes.clear();
        self.planes
            .resize(self.count * self.words * height as usize, 0);
    }

    /// Whether no distances are kept (a default value).
    pub fn is_empty(&self) -> bool {
        self.planes.is_empty()
    }

    /// Cells of the grid.
    pub fn cells(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// Bytes of memory held.
    pub fn bytes(&self) -> usize {
        self.planes.capacity() * 8
    }

    #[inline]
    fn at(&self, c: CellIndex) -> (usize, u32, u32) {
        let (x, y) = (c % self.width, c / self.width);
        let first = (x / 64) as usize * self.height as usize + y as usize;
        (first, x % 64, (x + y + self.parity) & 1)
    }

    /// The distance of cell `c`, or [`UNREACHED`].
    #[inline]
    pub fn get(&self, c: CellIndex) -> u16 {
        let (first, bit, parity) = self.at(c);
        let stride = self.words * self.height as usize;
        if self.planes[first] >> bit & 1 == 0 {
            return UNREACHED;
        }
        let mut d = parity as u16;
        for p in 1..self.count {
            d |= ((self.planes[p * stride + first] >> bit & 1) as u16) << p;
        }
        d
    }

    /// The least distance of the reached cells of `cells` (words row by row as in
    /// [`BitRows`], nonzero only in `rows`), or `u32::MAX` if none is reached: bit by bit from
    /// the highest, keeping the cells that can still hold the least, a few word operations a
    /// row and plane.
    fn least_in(&self, cells: &[u64], rows: &[u32], left: &mut Vec<(u32, usize, u64)>) -> u32 {
        let (h, words) = (self.height as usize, self.words);
        let stride = words * h;
        let word = |p: usize, y: u32, q: usize| self.planes[p * stride + q * h + y as usize];
        // Bit 0 of a distance is the parity of the cell's x + y (see `Distances::at`).
        let even = |y: u32| {
            if (y + self.parity) & 1 == 0 {
                0x5555_5555_5555_5555u64
            } else {
                0xAAAA_AAAA_AAAA_AAAAu64
            }
        };
        left.clear();
        for &y in rows {
            for q in 0..words {
                let c = cells[y as usize * words + q] & word(0, y, q);
                if c != 0 {
                    left.push((y, q, c));
                }
            }
        }
        if left.is_empty() {
            return u32::MAX;
        }
        let mut least = 0u32;
        for p in (0..self.count).rev() {
            let zero = |y: u32, q: usize| {
                if p == 0 {
                    even(y)
                } else {
                    !word(p, y, q)
                }
            };
            if left.iter().any(|&(y, q, c)| c & zero(y, q) != 0) {
                for (y, q, c) in left.iter_mut() {
                    *c &= zero(*y, *q);
                }
            } else {
                least |= 1 << p;
            }
        }
        least
    }

    /// Sets the distance of cell `c` (of the parity of its offset from the centre, as every
    /// path length is), or [`UNREACHED`].
    #[inline]
    pub fn set(&mut self, c: CellIndex, d: u16) {
        let (first, bit, parity) = self.at(c);
        let stride = self.words * self.height as usize;
        let d = if d == UNREACHED {
            self.planes[first] &= !(1 << bit);
            0
        } else {
            debug_assert_eq!(
                u32::from(d) & 1,
                parity,
                "a path length to cell {c} of the wrong parity"
            );
            debug_assert!(
                (u32::from(d) >> self.count) == 0,
                "distance {d} past the planes"
            );
            self.planes[first] |= 1 << bit;
            d
        };
        for p in 1..self.count {
            let word = &mut self.planes[p * stride + first];
            *word = *word & !(1 << bit) | u64::from(d >> p & 1) << bit;
        }
    }
}

/// [`reach4_rows_set`] that also keeps every cell's path distance from `centre` in `dist`
/// ([`UNREACHED`] past `r` or out of reach), so that [`repair_rows`] can bring the set up to
/// date after passability changes. `r` is at most [`MAX_DIST_RADIUS`].
pub fn reach4_rows_dist(
    passable: &BitRows,
    centre: CellIndex,
    r: u32,
    out: &mut BitRows,
    dist: &mut Distances,
    scratch: &mut RowScratch,
) {
    debug_assert!(r <= MAX_DIST_RADIUS);
    let (h, words) = (passable.height as usize, passable.words);
    dist.reset(passable.width, passable.height, centre, r);
    let stride = words * h;
    if words != 2 {
        // A cell's layer k goes into the planes of k's bits (not the hot path).
        let planes = &mut dist.planes;
        reach4_rows(passable, centre, r, out, scratch, |k, y, x0, bits| {
            let first = (x0 as usize / 64) * h + y as usize;
            let mut mask = k >> 1;
            while mask != 0 {
                let p = mask.trailing_zeros() as usize + 1;
                mask &= mask - 1;
                planes[p * stride + first] |= bits;
            }
        });
        for y in 0..h {
            for q in 0..words {
                planes[q * h + y] = out.bits[y * words + q];
            }
        }
        return;
    }
    load_halves(passable, scratch);
    let (cx, cy) = (centre % passable.width, centre / passable.width);
    let [_, _, sl, sh, ..] = &mut scratch.halves;
    if cx < 64 {
        sl[cy as usize + 1] = 1 << cx;
    } else {
        sh[cy as usize + 1] = 1 << (cx - 64);
    }
    dist_layers_from(passable, centre, 1, r, out, dist, scratch);
}

/// The layers `from ..= r` of [`reach4_rows_dist`] on a grid of two words a row (see
/// [`grow_halves_from`]): the set within `from − 1` steps is in the scratch's halves, and the
/// planes hold what that set's cells must end with, each XORed with the bits of `from`
/// (no cell reached yet for `from = 1`: the centre's distance 0 has no bits).
fn dist_layers_from(
    passable: &BitRows,
    centre: CellIndex,
    from: u32,
    r: u32,
    out: &mut BitRows,
    dist: &mut Distances,
    scratch: &mut RowScratch,
) {
    let h = passable.height as usize;
    // Plane p is the XOR of the sets within k steps at every k where bit p of k differs from
    // that of k + 1, and of the final set if bit p of (last layer + 1) is 1: a cell first
    // reached at d is in the sets within k ≥ d steps, and the number of XORs it takes then
    // has the parity of bit p of d (for a cell already in the set within `from − 1` steps,
    // of bit p of `from`).
    let planes = &mut dist.planes;
    let mut last = from - 1;
    grow_halves_from(
        passable,
        centre,
        from,
        r,
        out,
        scratch,
        |k, lo, low, high, _, _| {
            last = k;
            xor_into_planes(planes, h, lo, (k ^ (k + 1)) >> 1, low, high);
        },
    );
    // The final set, rows 1 ..= h of the search's own (padded) rows, is also plane 0.
    let [_, _, final_low, final_high, ..] = &scratch.halves;
    xor_into_planes(
        planes,
        h,
        0,
        (last + 1) >> 1,
        &final_low[1..=h],
        &final_high[1..=h],
    );
    planes[..h].copy_from_slice(&final_low[1..=h]);
    planes[h..2 * h].copy_from_slice(&final_high[1..=h]);
}

avx2_or_portable! {
    /// XORs the rows from `lo` of a set (low and high words) into the planes of [`Distances`]
    /// whose bit is set in `mask` (bit q is plane q + 1): on 256-bit vectors where the
    /// processor has them, as [`grow_band`].
    fn xor_into_planes, xor_into_planes_avx2 = xor_into_planes_portable(
        planes: &mut [u64],
        h: usize,
        lo: usize,
        mask: u32,
        low: &[u64],
        high: &[u64]
    ) -> ()
}

/// [`xor_into_planes`] for any processor (and the body of its AVX2 version).
#[inline(always)]
fn xor_into_planes_portable(
    planes: &mut [u64],
    h: usize,
    lo: usize,
    mut mask: u32,
    low: &[u64],
    high: &[u64],
) {
    while mask != 0 {
        let p = mask.trailing_zeros() as usize + 1;
        mask &= mask - 1;
        let base = p * 2 * h + lo;
        for (d, s) in planes[base..base + low.len()].iter_mut().zip(low) {
            *d ^= s;
        }
        let base = base + h;
        for (d, s) in planes[base..base + high.len()].iter_mut().zip(high) {
            *d ^= s;
        }
    }
}

/// Scratch memory of [`repair_rows`].
#[derive(Debug, Clone, Default)]
pub struct RepairScratch {
    queued: Vec<u32>,
    affected: Vec<u32>,
    epoch: u32,
    spread: std::collections::VecDeque<(u16, CellIndex)>,
    cells: Vec<CellIndex>,
    seeds: Vec<(u16, CellIndex)>,
    blocked: Vec<CellIndex>,
    opened: Vec<CellIndex>,
    /// Cells with their distance and membership before a repair changed them.
    undo: Vec<(CellIndex, u16, bool)>,
    /// The cells [`first_changed_layer`] reads (rows of words as in [`BitRows`]), and their rows.
    near_blocked: Vec<u64>,
    near_opened: Vec<u64>,
    rows: Vec<u32>,
    /// The words [`Distances::least_in`] still looks at.
    left: Vec<(u32, usize, u64)>,
}

impl RepairScratch {
    /// Sorts what `changes` changed into `blocked` and `opened`: a cell's state before its
    /// first change (passable if that change blocked it) against its state in `passable`
    /// (a cell toggled back and forth changed nothing). The centre's changes change nothing:
    /// it belongs to its set whatever its passability.
    fn net_changes(
        &mut self,
        changes: &[(CellIndex, bool)],
        centre: CellIndex,
        passable: &BitRows,
    ) {
        let epoch = self.next_epoch((passable.width * passable.height) as usize);
        let RepairScratch {
            queued,
            blocked,
            opened,
            ..
        } = self;
        blocked.clear();
        opened.clear();
        for &(c, became_blocked) in changes {
            if c == centre || queued[c as usize] == epoch {
                continue;
            }
            queued[c as usize] = epoch;
            let (before, now) = (became_blocked, passable.get(c));
            if before && !now {
                blocked.push(c);
            } else if !before && now {
                opened.push(c);
            }
        }
    }

    /// How many cells the net changes hold (after [`RepairScratch::net_changes`]).
    fn net_count(&self) -> usize {
        self.blocked.len() + self.opened.len()
    }

    /// A new mark for the cells of a `cells`-cell grid.
    fn next_epoch(&mut self, cells: usize) -> u32 {
        if self.queued.len() < cells {
            self.queued.resize(cells, 0);
            self.affected.resize(cells, 0);
        }
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            self.queued.fill(0);
            self.affected.fill(0);
            self.epoch = 1;
        }
        self.epoch
    }
}

/// Takes the entries of `seeds` (sorted) and of `spread` (pushed in nondecreasing order) in
/// nondecreasing order of distance: with unit steps, a Dijkstra without a heap.
#[inline]
fn next_in_order(
    seeds: &[(u16, CellIndex)],
    next_seed: &mut usize,
    spread: &mut std::collections::VecDeque<(u16, CellIndex)>,
) -> Option<(u16, CellIndex)> {
    let from_seed = match (seeds.get(*next_seed), spread.front()) {
        (Some(s), Some(q)) => s.0 <= q.0,
        (Some(_), None) => true,
        (None, Some(_)) => false,
        (None, None) => return None,
    };
    if from_seed {
        *next_seed += 1;
        Some(seeds[*next_seed - 1])
    } else {
        spread.pop_front()
    }
}

/// Brings a reach set of [`reach4_rows_dist`] (its cells `set` and distances `dist`, within
/// `r` steps of `centre`) up to date after the passability changes `changes` (in order, each a
/// cell with whether it became an obstacle); `passable` is the map after all of them.
///
/// Only what changed counts (a cell toggled back and forth changed nothing), and only cells
/// whose distance changes are visited (exact, as a dynamic breadth-first search):
/// - new obstacles, all at once: a reached cell with a neighbour one step nearer that is
///   neither new obstacle nor itself lost keeps its distance; the cells left without one
///   (found in order of distance) take the shortest way round from the cells that kept
///   theirs (a Dijkstra over them alone), or drop out past `r`;
/// - then each new passable cell: it takes its nearest neighbour's distance + 1 if that is
///   within `r`, and the decrease spreads breadth-first through the cells it shortens (the
///   cells still to be opened count as obstacles until their turn).
///
/// The centre belongs to the set whatever its passability (as in [`reach4_rows_set`]), so a
/// change of it changes nothing. Returns false, leaving `set` and `dist` as they were, when
/// more than `budget` cells would change: then a new search (or [`resume_rows`]) is cheaper.
#[allow(clippy::too_many_arguments)]
pub fn repair_rows(
    set: &mut BitRows,
    dist: &mut Distances,
    centre: CellIndex,
    r: u32,
    passable: &BitRows,
    changes: &[(CellIndex, bool)],
    scratch: &mut RepairScratch,
    budget: usize,
) -> bool {
    scratch.net_changes(changes, centre, passable);
    repair_net_changes(set, dist, r, passable, scratch, budget)
}

/// [`repair_rows`] for the changes [`RepairScratch::net_changes`] has sorted into `scratch`.
fn repair_net_changes(
    set: &mut BitRows,
    dist: &mut Distances,
    r: u32,
    passable: &BitRows,
    scratch: &mut RepairScratch,
    budget: usize,
) -> bool {
    let (w, h) = (passable.width, passable.height);
    let cells = (w * h) as usize;
    let neighbours = |c: CellIndex| -> [CellIndex; 4] {
        let (x, y) = (c % w, c / w);
        [
            if y > 0 { c - w } else { CellIndex::MAX },
            if x > 0 { c - 1 } else { CellIndex::MAX },
            if x + 1 < w { c + 1 } else { CellIndex::MAX },
            if y + 1 < h { c + w } else { CellIndex::MAX },
        ]
    };
    let r16 = r.min(MAX_DIST_RADIUS) as u16;
    let mut work = 0usize;
    // Each cell's distance and membership before the repair first changes them, so that a
    // repair that gives up leaves the set as it found it.
    scratch.undo.clear();
    macro_rules! keep {
        ($undo:expr, $c:expr) => {{
            let c = $c;
            $undo.push((c, dist.get(c), set.get(c)));
        }};
    }
    macro_rules! give_up {
        ($undo:expr) => {{
            for &(c, d, held) in $undo.iter().rev() {
                dist.set(c, d);
                set.set(c, held);
            }
            return false;
        }};
    }
    if !scratch.blocked.is_empty() {
        let epoch = scratch.next_epoch(cells);
        let RepairScratch {
            queued,
            affected,
            spread,
            cells: lost,
            seeds,
            blocked,
            undo,
            ..
        } = &mut *scratch;
        // The cells that lose every shortest path, in order of distance from the successors
        // of the new obstacles.
        seeds.clear();
        for &b in blocked.iter() {
            let k = dist.get(b);
            if k == UNREACHED {
                continue;
            }
            keep!(undo, b);
            dist.set(b, UNREACHED);
            set.set(b, false);
            for n in neighbours(b) {
                if n != CellIndex::MAX && dist.get(n) == k + 1 && queued[n as usize] != epoch {
                    queued[n as usize] = epoch;
                    seeds.push((k + 1, n));
                }
            }
        }
        seeds.sort_unstable();
        spread.clear();
        lost.clear();
        let mut next_seed = 0;
        while let Some((dy, y)) = next_in_order(seeds, &mut next_seed, spread) {
            if dist.get(y) != dy {
                continue; // itself a new obstacle
            }
            let supported = neighbours(y).into_iter().any(|p| {
                p != CellIndex::MAX && dist.get(p) == dy - 1 && affected[p as usize] != epoch
            });
            if supported {
                continue;
            }
            affected[y as usize] = epoch;
            lost.push(y);
            work += 1;
            if work > budget {
                give_up!(undo);
            }
            for s in neighbours(y) {
                if s != CellIndex::MAX && dist.get(s) == dy + 1 && queued[s as usize] != epoch {
                    queued[s as usize] = epoch;
                    spread.push_back((dy + 1, s));
                }
            }
        }
        // Their new distances: from the cells that kept theirs, then among themselves.
        for &a in lost.iter() {
            keep!(undo, a);
            dist.set(a, UNREACHED);
        }
        seeds.clear();
        for &a in lost.iter() {
            let best = neighbours(a)
                .into_iter()
                .filter(|&p| p != CellIndex::MAX && affected[p as usize] != epoch)
                .map(|p| dist.get(p))
                .min()
                .unwrap_or(UNREACHED);
            if best < r16 {
                dist.set(a, best + 1);
                seeds.push((best + 1, a));
            }
        }
        seeds.sort_unstable();
        spread.clear();
        let mut next_seed = 0;
        while let Some((d, a)) = next_in_order(seeds, &mut next_seed, spread) {
            if d != dist.get(a) || d >= r16 {
                continue;
            }
            for b in neighbours(a) {
                if b != CellIndex::MAX && affected[b as usize] == epoch && d + 1 < dist.get(b) {
                    dist.set(b, d + 1);
                    spread.push_back((d + 1, b));
                }
            }
        }
        for &a in lost.iter() {
            set.set(a, dist.get(a) != UNREACHED);
        }
    }
    if !scratch.opened.is_empty() {
        // Cells still to be opened are marked: obstacles until their turn.
        let pending = scratch.next_epoch(cells);
        let RepairScratch {
            queued,
            spread,
            opened,
            undo,
            ..
        } = &mut *scratch;
        for &u in opened.iter() {
            queued[u as usize] = pending;
        }
        for &u in opened.iter() {
            queued[u as usize] = 0;
            let m = neighbours(u)
                .into_iter()
                .filter(|&n| n != CellIndex::MAX)
                .map(|n| dist.get(n))
                .min()
                .unwrap_or(UNREACHED);
            if m >= r16 || m + 1 >= dist.get(u) {
                continue;
            }
            keep!(undo, u);
            dist.set(u, m + 1);
            set.set(u, true);
            spread.clear();
            spread.push_back((m + 1, u));
            while let Some((d, x)) = spread.pop_front() {
                if d >= r16 {
                    continue;
                }
                for y in neighbours(x) {
                    if y != CellIndex::MAX
                        && d + 1 < dist.get(y)
                        && passable.get(y)
                        && queued[y as usize] != pending
                    {
                        keep!(undo, y);
                        dist.set(y, d + 1);
                        set.set(y, true);
                        spread.push_back((d + 1, y));
                        work += 1;
                        if work > budget {
                            give_up!(undo);
                        }
                    }
                }
            }
        }
    }
    true
}

/// Most net changes per cell of a repair's budget for which [`update_rows`] tries a repair:
/// repairs that gave up met 25 net changes on average, those that held 3 (confined.hgs, 16 + 8
/// and 64 + 32 agents, budget 9 cells), and one that gives up has cost its work for nothing.
/// Measured (instructions): four spares 3.1% with 64 + 32 agents and 0.8% with 16 + 8; two and
/// three cost simple.hgs at 136 .. 136 1.1% and 0.6%, whose repairs meet more changes.
const REPAIR_CHANGES_PER_BUDGET: usize = 4;

/// Brings a reach set of [`reach4_rows_dist`] (its cells `set` and distances `dist`, within
/// `r` steps of `centre`) up to date after the passability changes `changes` (as in
/// [`repair_rows`]; `passable` is the map after all of them), the cheaper of two exact ways:
/// nothing when no change lies within reach; a [`repair_rows`] within `budget` cells, which
/// pays when few distances change (tried only for a few net changes a cell of budget, see
/// [`REPAIR_CHANGES_PER_BUDGET`]); else the search resumed at the first layer the changes
/// can alter ([`resume_rows`]), which pays when they lie far out. Returns false, leaving
/// `set` and `dist` as they were, when neither pays (a repair over budget with changes near
/// the centre, or on a grid of more than two words a row): then search anew.
#[allow(clippy::too_many_arguments)]
pub fn update_rows(
    set: &mut BitRows,
    dist: &mut Distances,
    centre: CellIndex,
    r: u32,
    passable: &BitRows,
    changes: &[(CellIndex, bool)],
    repair: &mut RepairScratch,
    scratch: &mut RowScratch,
    budget: usize,
) -> bool {
    let k0 = first_changed_layer(dist, centre, passable, changes, repair);
    if k0 > r {
        return true; // Nothing within r steps changed.
    }
    if repair.net_count() <= REPAIR_CHANGES_PER_BUDGET.saturating_mul(budget.max(1))
        && repair_net_changes(set, dist, r, passable, repair, budget)
    {
        return true;
    }
    // Resumed early, a search costs about what a new one does, plus reading the planes.
    if passable.words == 2 && k0 > RESUME_AFTER {
        resume_rows(set, dist, centre, r, k0, passable, scratch);
        return true;
    }
    false
}

/// Fewest layers a resumed search skips for [`update_rows`] to resume it rather than search
/// anew: a search's first layers are its cheapest (few rows), and an agent's own set mostly
/// changes next to it (the obstacles it sees), where resuming saves nothing. Measured
/// (simple.hgs at R = 136, horizon 150 / confined.hgs with 16 + 8 agents, instructions): 8
/// 2.810 / 2.056 G, 16 2.800 / 2.054 G, 32 2.785 / 2.052 G, 48 2.800 / 2.053 G; no resuming
/// 2.918 / 2.048 G.
const RESUME_AFTER: u32 = 32;

/// The first layer of a search of [`reach4_rows_dist`] (distances `dist` from `centre`) that
/// the passability changes `changes` can alter, `passable` being the map after them: the
/// least of the old distances of the cells that became obstacles and of 1 + the least old
/// distance next to each cell that opened (`u32::MAX` when none is reached).
///
/// A cell within k0 − 1 steps before is so now, at the same distance, and no other cell is:
/// its old shortest path has no new obstacle (each lies k0 or more steps out), and a new path
/// shorter than k0 would enter a newly opened cell from a cell it reaches through the old map,
/// which puts that cell k0 or more steps out.
fn first_changed_layer(
    dist: &Distances,
    centre: CellIndex,
    passable: &BitRows,
    changes: &[(CellIndex, bool)],
    repair: &mut RepairScratch,
) -> u32 {
    let (w, h) = (passable.width, passable.height);
    repair.net_changes(changes, centre, passable);
    // The cells whose distances bound k0, as bits of the rows they lie in: the new obstacles,
    // and the neighbours of the opened cells (whose bound is one more).
    let words = passable.words;
    let RepairScratch {
        blocked,
        opened,
        near_blocked,
        near_opened,
        rows,
        left,
        ..
    } = repair;
    for m in [&mut *near_blocked, &mut *near_opened] {
        m.clear();
        m.resize(words * h as usize, 0);
    }
    rows.clear();
    let mut mark = |m: &mut Vec<u64>, c: CellIndex| {
        let (x, y) = (c % w, c / w);
        let i = y as usize * words + (x / 64) as usize;
        if m[i] == 0 {
            rows.push(y);
        }
        m[i] |= 1 << (x % 64);
    };
    for &b in blocked.iter() {
        mark(near_blocked, b);
    }
    for &o in opened.iter() {
        let (x, y) = (o % w, o / w);
        let near = [
            (y > 0).then(|| o - w),
            (x > 0).then(|| o - 1),
            (x + 1 < w).then(|| o + 1),
            (y + 1 < h).then(|| o + w),
        ];
        for n in near.into_iter().flatten() {
            mark(near_opened, n);
        }
    }
    rows.sort_unstable();
    rows.dedup();
    let least_blocked = dist.least_in(near_blocked, rows, left);
    let least_opened = dist.least_in(near_opened, rows, left);
    least_blocked.min(least_opened.saturating_add(1))
}

/// The search of [`reach4_rows_dist`] (cells `set`, distances `dist`, within `r` steps of
/// `centre`, on a grid of two words a row) resumed at layer `k0` on the map `passable`, `k0`
/// being at most the first layer its changes alter ([`first_changed_layer`]), so that the
/// old set within k0 − 1 steps, read off the planes, is the new one: what a new search gives,
/// for the layers k0 ..= r of one and a few word operations a row and plane.
fn resume_rows(
    set: &mut BitRows,
    dist: &mut Distances,
    centre: CellIndex,
    r: u32,
    k0: u32,
    passable: &BitRows,
    scratch: &mut RowScratch,
) {
    debug_assert!(passable.words == 2 && (1..=r).contains(&k0));
    let h = passable.height as usize;
    // The set within k0 − 1 steps: a bit-sliced d ≤ k0 − 1 over the reached cells (bit 0 of a
    // distance is the parity of the cell's x + y). Each kept cell's planes are XORed with the
    // bits of k0, which the resumed layers XOR back in.
    load_halves(passable, scratch);
    let [_, _, sl, sh, _, _, below, equal] = &mut scratch.halves;
    let (count, parity, stride) = (dist.count, dist.parity, 2 * h);
    let within = k0 - 1;
    let planes = &mut dist.planes;
    // Row by row within a plane's half rows (contiguous), so that the loops vectorise.
    for (q, kept_rows) in [&mut sl[1..=h], &mut sh[1..=h]].into_iter().enumerate() {
        below.clear();
        below.resize(h, 0);
        equal.clear();
        equal.resize(h, u64::MAX);
        for p in (0..count).rev() {
            let take = within >> p & 1 == 1;
            for y in 0..h {
                let bits = if p == 0 {
                    if (y as u32 + parity) & 1 == 0 {
                        0xAAAA_AAAA_AAAA_AAAA
                    } else {
                        0x5555_5555_5555_5555
                    }
                } else {
                    planes[p * stride + q * h + y]
                };
                if take {
                    below[y] |= equal[y] & !bits;
                    equal[y] &= bits;
                } else {
                    equal[y] &= !bits;
                }
            }
        }
        let reached = &planes[q * h..(q + 1) * h];
        for ((kept, reached), (below, equal)) in kept_rows
            .iter_mut()
            .zip(reached)
            .zip(below.iter().zip(equal.iter()))
        {
            *kept = (below | equal) & reached;
        }
        for p in 1..count {
            let flip = if k0 >> p & 1 == 1 { u64::MAX } else { 0 };
            let plane = &mut planes[p * stride + q * h..p * stride + (q + 1) * h];
            for (word, kept) in plane.iter_mut().zip(kept_rows.iter()) {
                *word = (*word ^ flip) & kept;
            }
        }
    }
    dist_layers_from(passable, centre, k0, r, set, dist, scratch);
}

/// [`reach4_rows`] for grids of at most 128 columns: every row is one `u128`, and only the
/// rows next to the last layer are visited.
fn reach4_rows_narrow(
    passable: &BitRows,
    centre: CellIndex,
    r: u32,
    out: &mut BitRows,
    scratch: &mut RowScratch,
    mut layer: impl FnMut(u32, i64, i64, u64),
) {
    let (w, h, words) = (
        passable.width as usize,
        passable.height as usize,
        passable.words,
    );
    let row = |bits: &[u64], y: usize| -> u128 {
        let lo = bits[y * words] as u128;
        if words == 2 {
            lo | (bits[y * words + 1] as u128) << 64
        } else {
            lo
        }
    };
    let [pass, frontier, seen] = &mut scratch.wide;
    pass.clear();
    pass.extend((0..h).map(|y| row(&passable.bits, y)));
    frontier.clear();
    frontier.resize(h, 0);
    seen.clear();
    seen.resize(h, 0);
    let mask: u128 = if w == 128 {
        u128::MAX
    } else {
        (1u128 << w) - 1
    };
    let (cx, cy) = (centre as usize % w, centre as usize / w);
    frontier[cy] = 1u128 << cx;
    seen[cy] = frontier[cy];
    macro_rules! report {
        ($k:expr, $y:expr, $bits:expr) => {{
            let bits: u128 = $bits;
            if bits as u64 != 0 {
                layer($k, $y as i64, 0, bits as u64);
            }
            if (bits >> 64) as u64 != 0 {
                layer($k, $y as i64, 64, (bits >> 64) as u64);
            }
        }};
    }
    report!(0, cy, frontier[cy]);
    let (mut lo, mut hi) = (cy, cy);
    let new_rows = &mut scratch.frontier_wide;
    new_rows.clear();
    new_rows.resize(h, 0);
    for k in 1..=r {
        let (nlo, nhi) = (lo.saturating_sub(1), (hi + 1).min(h - 1));
        let (mut first, mut last) = (usize::MAX, 0);
        for y in nlo..=nhi {
            let f = frontier[y];
            let mut grow = f << 1 | f >> 1;
            if y > 0 {
                grow |= frontier[y - 1];
            }
            if y + 1 < h {
                grow |= frontier[y + 1];
            }
            let new = grow & pass[y] & !seen[y] & mask;
            new_rows[y] = new;
            if new != 0 {
                first = first.min(y);
                last = last.max(y);
            }
        }
        for y in nlo..=nhi {
            let new = new_rows[y];
            frontier[y] = new;
            if new != 0 {
                seen[y] |= new;
                report!(k, y, new);
            }
        }
        if first == usize::MAX {
            break;
        }
        lo = first;
        hi = last;
    }
    for (y, &v) in seen.iter().enumerate() {
        out.bits[y * words] = v as u64;
        if words == 2 {
            out.bits[y * words + 1] = (v >> 64) as u64;
        }
    }
}

/// A reach set of any radius: a [`Window`] when it fits one, else whole rows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Reach {
    Window(Window),
    Rows(BitRows),
}

impl Reach {
    /// The cells within 4-connected path distance `r` of `centre` through `passable`.
    pub fn compute(
        passable: &BitRows,
        centre: CellIndex,
        r: u32,
        scratch: &mut Scratch,
        rows: &mut RowScratch,
    ) -> Reach {
        if r <= MAX_WINDOW_RADIUS {
            return Reach::compute_layers(passable, centre, r, scratch, rows, |_, _, _, _| {});
        }
        let mut out = BitRows::new(1, 1, false);
        reach4_rows_set(passable, centre, r, &mut out, rows);
        Reach::Rows(out)
    }

    /// [`Reach::compute`], reporting each layer as `layer(k, y, x0, bits)` (bit `i` of `bits`
    /// is column `x0 + i`; up to 128 bits).
    pub fn compute_layers(
        passable: &BitRows,
        centre: CellIndex,
        r: u32,
        scratch: &mut Scratch,
        rows: &mut RowScratch,
        mut layer: impl FnMut(u32, i64, i64, u128),
    ) -> Reach {
        if r <= MAX_WINDOW_RADIUS {
            let mut w = Window::empty();
            reach4_layers(passable, centre, r, &mut w, scratch, layer);
            Reach::Window(w)
        } else {
            let mut out = BitRows::new(1, 1, false);
            reach4_rows(passable, centre, r, &mut out, rows, |k, y, x0, bits| {
                layer(k, y, x0, bits as u128)
            });
            Reach::Rows(out)
        }
    }

    /// [`Reach::compute`] without layers, taking [`reach4_shortcut`] when it can.
    pub fn compute_set(
        passable: &BitRows,
        centre: CellIndex,
        r: u32,
        scratch: &mut Scratch,
        rows: &mut RowScratch,
    ) -> Reach {
        if r <= MAX_WINDOW_RADIUS {
            let mut w = Window::empty();
            reach4_shortcut(passable, centre, r, &mut w, scratch);
            Reach::Window(w)
        } else {
            Reach::compute(passable, centre, r, scratch, rows)
        }
    }

    /// self ∩ set.
    pub fn masked(&self, set: &BitRows) -> Reach {
        match self {
            Reach::Window(w) => Reach::Window(w.intersect(set)),
            Reach::Rows(r) => {
                let mut out = r.clone();
                for (a, b) in out.bits.iter_mut().zip(&set.bits) {
                    *a &= b;
                }
                Reach::Rows(out)
            }
        }
    }

    /// Number of cells.
    pub fn len(&self) -> u32 {
        match self {
            Reach::Window(w) => w.len(),
            Reach::Rows(r) => r.count_and(r),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether the set holds cell `c` of a grid `width` wide.
    pub fn contains(&self, c: CellIndex, width: u32) -> bool {
        match self {
            Reach::Window(w) => w.contains_xy((c % width) as i64, (c / width) as i64),
            Reach::Rows(r) => r.get(c),
        }
    }

    /// Whether a passability change of cell `c` (to an obstacle if `blocked`) can change this
    /// reach set of a 4-connected search: a new obstacle matters only on a reached cell, a
    /// new passable cell only next to one.
    pub fn affected_by(&self, c: CellIndex, blocked: bool, width: u32, height: u32) -> bool {
        if blocked {
            return self.contains(c, width);
        }
        let (x, y) = (c % width, c / width);
        (y > 0 && self.contains(c - width, width))
            || (x > 0 && self.contains(c - 1, width))
            || (x + 1 < width && self.contains(c + 1, width))
            || (y + 1 < height && self.contains(c + width, width))
    }

    /// |self ∩ other|.
    pub fn count_and(&self, other: &Reach) -> u32 {
        match (self, other) {
            (Reach::Window(a), Reach::Window(b)) => a.count_and(b),
            (Reach::Window(a), Reach::Rows(b)) | (Reach::Rows(b), Reach::Window(a)) => {
                a.count_with(b)
            }
            (Reach::Rows(a), Reach::Rows(b)) => a.count_and(b),
        }
    }

    /// Calls `f(cell)` for every cell, `width` being the grid's.
    pub fn for_each_cell(&self, width: u32, mut f: impl FnMut(CellIndex)) {
        match self {
            Reach::Window(w) => w.for_each(|x, y| f((y * width as i64 + x) as CellIndex)),
            Reach::Rows(r) => {
                for y in 0..r.height as usize {
                    for q in 0..r.words {
                        let mut b = r.bits[y * r.words + q];
                        while b != 0 {
                            let x = q * 64 + b.trailing_zeros() as usize;
                            f((y * width as usize + x) as CellIndex);
                            b &= b - 1;
                        }
                    }
                }
            }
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
    /// Whether the window's rows (2r + 1 columns, so r < 32) fit one 64-bit word.
    fn fits_one_word(&self) -> bool {
        self.r < 32
    }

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
        out.diamond = self.diamond;
        out.rows.clear();
        if set.words == 2 && x0.abs() < 128 {
            // Grids up to 128 columns (a candidate's jobs at every decision): each grid row is
            // one u128, shifted to the window's columns and masked by our row in one pass over
            // the rows inside the grid (our rows hold no column past the side).
            out.rows.resize(self.rows.len(), 0);
            let first = (-y0).max(0);
            let end = (self.rows.len() as i64).min(set.height as i64 - y0);
            if first < end {
                let (first, end) = (first as usize, end as usize);
                let grid =
                    &set.bits[2 * (first as i64 + y0) as usize..2 * (end as i64 + y0) as usize];
                let rows = out.rows[first..end]
                    .iter_mut()
                    .zip(self.rows[first..end].iter().zip(grid.chunks_exact(2)));
                let row = |p: &[u64]| p[0] as u128 | (p[1] as u128) << 64;
                if x0 >= 0 && self.fits_one_word() {
                    // Only the low word of the shifted row can meet ours.
                    rows.for_each(|(o, (&a, p))| *o = (a as u64 & (row(p) >> x0) as u64) as u128);
                } else if x0 >= 0 {
                    rows.for_each(|(o, (&a, p))| *o = a & row(p) >> x0);
                } else {
                    rows.for_each(|(o, (&a, p))| *o = a & row(p) << -x0);
                }
            }
            return;
        }
        set.window_rows(y0, x0, side, self.rows.len(), &mut out.rows);
        for (o, &row) in out.rows.iter_mut().zip(&self.rows) {
            *o &= row;
        }
    }

    /// |self ∩ other|, `other` being a window around another centre.
    pub fn count_and(&self, other: &Window) -> u32 {
        let x0 = self.cx - self.r as i64;
        let y0 = self.cy - self.r as i64;
        let shift = x0 - (other.cx - other.r as i64);
        if shift.abs() >= 128 {
            return 0;
        }
        // Our row j is row j + dy of `other`: only the rows both hold count, as slices of one
        // length (no bounds tests), with the shift's direction chosen once (the hot loop of
        // neighbourhood sums at margins of a few dozen cells).
        let dy = y0 - (other.cy - other.r as i64);
        let first = (-dy).max(0);
        let end = (self.rows.len() as i64).min(other.rows.len() as i64 - dy);
        if first >= end {
            return 0;
        }
        let ours = &self.rows[first as usize..end as usize];
        let theirs = &other.rows[(first + dy) as usize..(end + dy) as usize];
        let pairs = ours.iter().zip(theirs);
        // When our rows fit one word, only the low word of their shifted row can meet them.
        match (shift >= 0, self.fits_one_word()) {
            (true, true) => pairs
                .map(|(&a, &b)| (a as u64 & (b >> shift) as u64).count_ones())
                .sum(),
            (true, false) => pairs.map(|(&a, &b)| (a & b >> shift).count_ones()).sum(),
            (false, true) => pairs
                .map(|(&a, &b)| (a as u64 & (b << -shift) as u64).count_ones())
                .sum(),
            (false, false) => pairs.map(|(&a, &b)| (a & b << -shift).count_ones()).sum(),
        }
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
    fn distance_planes_hold_the_last_layer_at_a_radius_one_below_a_power_of_two() {
        // The planes' last transition (r to r + 1) reaches plane log2(r + 1): a search that runs
        // its full radius must have room for it and still read every distance right.
        let pass = BitRows::new(128, 3, true);
        let (mut set, mut dist, mut scratch) = (
            BitRows::new(1, 1, false),
            Distances::default(),
            RowScratch::default(),
        );
        for r in [1u32, 3, 7, 15, 31, 63, 127] {
            reach4_rows_dist(&pass, 0, r, &mut set, &mut dist, &mut scratch);
            for c in 0..3 * 128u32 {
                let manhattan = c % 128 + c / 128;
                let want = if manhattan <= r {
                    manhattan as u16
                } else {
                    UNREACHED
                };
                assert_eq!(dist.get(c), want, "cell {c} at radius {r}");
            }
        }
    }

    /// A `w` × `h` grid with `obstacles` and long walls with one gap each (a row if `across`,
    /// else a column, through the gap), coordinates taken modulo the grid's size.
    fn walled_grid(
        w: u32,
        h: u32,
        obstacles: &[(u32, u32)],
        walls: &[(u32, u32, bool)],
    ) -> crate::model::Grid {
        let mut g = crate::model::Grid::new(w as u64, h as u64).unwrap();
        for &(x, y) in obstacles {
            g.set_free_at(Point::new((x % w) as i64, (y % h) as i64), false);
        }
        for &(x, y, across) in walls {
            let (x, y) = (x % w, y % h);
            if across {
                (0..w)
                    .filter(|&i| i != x)
                    .for_each(|i| g.set_free_at(Point::new(i as i64, y as i64), false));
            } else {
                (0..h)
                    .filter(|&j| j != y)
                    .for_each(|j| g.set_free_at(Point::new(x as i64, j as i64), false));
            }
        }
        g
    }

    proptest! {
        /// The diamond shortcut gives the same set as the search, and when it applies the
        /// path lengths are the Manhattan distances.
        #[test]
        fn the_shortcut_equals_the_search(
            obstacles in proptest::collection::vec((0i64..40, 0i64..30), 0..30),
            centre in (0i64..40, 0i64..30), r in 0u32..14,
        ) {
            let mut g = crate::model::Grid::new(40, 30).unwrap();
            for (x, y) in obstacles { g.set_free_at(Point::new(x, y), false); }
            let pass = BitRows::from_fn(40, 30, |c| g.is_free(c));
            let c = g.index(Point::new(centre.0, centre.1)).unwrap();
            let (mut short, mut plain) = (Window::empty(), Window::empty());
            reach4_shortcut(&pass, c, r, &mut short, &mut Scratch::default());
            reach4(&pass, c, r, &mut plain);
            prop_assert_eq!(short.rows(), plain.rows());
            if short.is_diamond() {
                let topo = Arc::new(Topology::of(&g, Moves::Four));
                let mut s = Search::new(&topo);
                s.run(&g, c, r as f64, None);
                short.for_each(|x, y| {
                    let d = s.distance(g.index(Point::new(x, y)).unwrap()).unwrap();
                    assert_eq!(d, ((x - centre.0).abs() + (y - centre.1).abs()) as f64);
                });
            }
        }
    }

    proptest! {
        /// The window search's set and layers equal a plain BFS's cells and lengths, for
        /// every window radius (u64 rows up to 31, u128 rows past it), dense or sparse
        /// obstacles, centres on obstacles and near the edges, and radii past saturation.
        #[test]
        fn window_layers_equal_a_plain_bfs(
            (w, h) in prop_oneof![(1u32..40, 1u32..40), (60u32..140, 60u32..140)],
            density in 0u32..60,
            seed in any::<u64>(),
            at in (0u32..140, 0u32..140),
            r in prop_oneof![0u32..32, 32u32..=MAX_WINDOW_RADIUS],
        ) {
            let mut g = crate::model::Grid::new(w as u64, h as u64).unwrap();
            let mut state = seed | 1;
            for c in 0..w * h {
                state ^= state << 13; state ^= state >> 7; state ^= state << 17;
                if (state % 100) < density as u64 { g.set_free(c, false); }
            }
            let centre = g.index(Point::new((at.0 % w) as i64, (at.1 % h) as i64)).unwrap();
            let pass = BitRows::from_fn(w, h, |c| g.is_free(c));
            let mut layers = std::collections::HashMap::new();
            let mut win = Window::empty();
            let mut scratch = Scratch::default();
            reach4_layers(&pass, centre, r, &mut win, &mut scratch, |k, y, x0, bits| {
                for_each_bit(bits, x0, |x| {
                    assert!(layers.insert((y * w as i64 + x) as u32, k).is_none(), "one layer a cell");
                });
            });
            let mut short = Window::empty();
            reach4_shortcut(&pass, centre, r, &mut short, &mut scratch);
            let topo = Arc::new(Topology::of(&g, Moves::Four));
            let mut s = Search::new(&topo);
            s.run(&g, centre, r as f64, None);
            for c in 0..g.len() as u32 {
                let p = g.point(c);
                prop_assert_eq!(win.contains_xy(p.x, p.y), s.distance(c).is_some(), "cell {}", c);
                prop_assert_eq!(short.contains_xy(p.x, p.y), s.distance(c).is_some(), "cell {}", c);
                prop_assert_eq!(layers.get(&c).map(|&k| k as f64), s.distance(c), "layer of {}", c);
            }
        }
    }

    proptest! {
        /// Windows wider than 64 columns grow on low and high words ([`grow_window_halves`],
        /// one [`grow_band`] a layer, its band cut to the rows inside the grid): the same rows
        /// and the same layers, in the same order, as the `u128` rows grown one at a time, with
        /// windows past every edge of the grid, walls with gaps and centres on obstacles.
        #[test]
        fn a_wide_window_grows_alike_on_halves_and_u128_rows(
            (w, h) in prop_oneof![(1u32..40, 1u32..40), (40u32..140, 40u32..140)],
            obstacles in proptest::collection::vec((0u32..140, 0u32..140), 0..400),
            walls in proptest::collection::vec((0u32..140, 0u32..140, any::<bool>()), 0..4),
            at in (0u32..140, 0u32..140),
            r in 32u32..=MAX_WINDOW_RADIUS,
        ) {
            // Long walls with one gap make detours longer than the Manhattan distance.
            let g = walled_grid(w, h, &obstacles, &walls);
            let pass = BitRows::from_fn(w, h, |c| g.is_free(c));
            let centre = g.index(Point::new((at.0 % w) as i64, (at.1 % h) as i64)).unwrap();
            let (cx, cy) = ((centre % w) as i64, (centre / w) as i64);
            let (x0, y0, side) = (cx - r as i64, cy - r as i64, 2 * r + 1);
            let mut rows = Vec::new();
            pass.window_rows(y0, x0, side, side as usize, &mut rows);
            let (mut halves, mut wide) = (Vec::new(), Vec::new());
            let (mut layers_halves, mut layers_wide) = (Vec::new(), Vec::new());
            let mut scratch = Scratch::default();
            // Twice with one scratch: what a search leaves behind must not leak into the next.
            for _ in 0..2 {
                layers_halves.clear();
                grow_window_halves(&rows, r, &mut halves, y0, x0, &mut scratch.halves, |k, y, x, b| {
                    layers_halves.push((k, y, x, b))
                });
            }
            grow_window_u128(&rows, r, &mut wide, y0, x0, |k, y, x, b| layers_wide.push((k, y, x, b)));
            prop_assert_eq!(&halves, &wide);
            prop_assert_eq!(&layers_halves, &layers_wide);
        }
    }

    #[test]
    fn whole_row_reach_matches_a_plain_bfs_on_wide_maps() {
        // 150 columns: three words a row, with walls across word boundaries.
        let mut rows = vec![String::from(".").repeat(150); 7];
        rows[3] = format!("{}{}", "@".repeat(140), "..........");
        rows[1].replace_range(63..66, "@@@");
        let refs: Vec<&str> = rows.iter().map(|r| r.as_str()).collect();
        let g = grid(&refs);
        let pass = BitRows::from_fn(g.width(), g.height(), |c| g.is_free(c));
        let topo = Arc::new(Topology::of(&g, Moves::Four));
        let mut s = Search::new(&topo);
        let (mut out, mut scratch) = (BitRows::new(1, 1, false), RowScratch::default());
        for centre in [0, 64, 149, 5 * 150 + 70] {
            for r in [0, 2, 40, 70, 300] {
                let mut layers = std::collections::HashMap::new();
                reach4_rows(
                    &pass,
                    centre,
                    r,
                    &mut out,
                    &mut scratch,
                    |k, y, x0, bits| {
                        let mut b = bits;
                        while b != 0 {
                            let x = x0 + b.trailing_zeros() as i64;
                            layers.insert((y * 150 + x) as u32, k);
                            b &= b - 1;
                        }
                    },
                );
                s.run(&g, centre, r as f64, None);
                for c in 0..g.len() as u32 {
                    assert_eq!(
                        out.get(c),
                        s.distance(c).is_some(),
                        "centre {centre} r {r} cell {c}"
                    );
                    assert_eq!(
                        layers.get(&c).map(|&k| k as f64),
                        s.distance(c),
                        "layer of {c}"
                    );
                }
            }
        }
    }

    proptest! {
        /// The layer-free whole-row search gives the cells a plain BFS reaches within r, on
        /// grids of one, two and three words a row, with obstacles, from the edges, and with
        /// radii past the window's and past the component's extent (saturation).
        #[test]
        fn the_row_set_equals_a_plain_bfs(
            (w, h) in prop_oneof![(1u32..64, 1u32..40), (64u32..=128, 1u32..40), (129u32..150, 1u32..8)],
            obstacles in proptest::collection::vec((0u32..150, 0u32..40), 0..400),
            walls in proptest::collection::vec((0u32..150, 0u32..40, any::<bool>()), 0..4),
            at in (0u32..150, 0u32..40),
            r in prop_oneof![0u32..8, 60u32..70, 100u32..300, Just(127), Just(255), Just(u32::MAX / 2)],
        ) {
            // Long walls with one gap make detours longer than the Manhattan distance.
            let g = walled_grid(w, h, &obstacles, &walls);
            let centre = g.index(Point::new((at.0 % w) as i64, (at.1 % h) as i64)).unwrap();
            let pass = BitRows::from_fn(w, h, |c| g.is_free(c));
            let (mut out, mut scratch) = (BitRows::new(1, 1, false), RowScratch::default());
            // Twice with one scratch: what a search leaves behind must not leak into the next.
            for _ in 0..2 {
                reach4_rows_set(&pass, centre, r, &mut out, &mut scratch);
                let topo = Arc::new(Topology::of(&g, Moves::Four));
                let mut s = Search::new(&topo);
                s.run(&g, centre, r as f64, None);
                for c in 0..g.len() as u32 {
                    prop_assert_eq!(out.get(c), s.distance(c).is_some(), "cell {} of {}x{} r {}", c, w, h, r);
                }
                let mut layered = BitRows::new(1, 1, false);
                reach4_rows(&pass, centre, r, &mut layered, &mut scratch, |_, _, _, _| {});
                prop_assert_eq!(&out, &layered);
                // The search that keeps distances: the same cells, each at its BFS distance
                // (the centre at 0 even when it is an obstacle, as the set holds it).
                if r <= MAX_DIST_RADIUS {
                    let (mut with_dist, mut dist) = (BitRows::new(1, 1, false), Distances::default());
                    reach4_rows_dist(&pass, centre, r, &mut with_dist, &mut dist, &mut scratch);
                    prop_assert_eq!(&with_dist, &out);
                    prop_assert_eq!(dist.cells(), g.len());
                    for c in 0..g.len() as u32 {
                        let want = if c == centre { Some(0.0) } else { s.distance(c) };
                        let got = (dist.get(c) != UNREACHED).then(|| dist.get(c) as f64);
                        prop_assert_eq!(got, want, "distance of cell {} of {}x{} r {}", c, w, h, r);
                    }
                }
            }
        }

        #[test]
        fn a_band_grows_alike_on_every_instruction_set(
            rows in proptest::collection::vec((any::<u64>(), any::<u64>(), any::<u64>(), any::<u64>()), 1..40),
        ) {
            // Random sets and passability, band edges included: the AVX2 build of one layer
            // (taken at run time where the processor has it) against the portable loop.
            let n = rows.len();
            let mut f = vec![(0u64, 0u64); n + 2];
            for (i, &(a, b, _, _)) in rows.iter().enumerate() {
                f[i + 1] = (a & b.rotate_left(7), b & a.rotate_left(13));
            }
            let (fl, fh): (Vec<u64>, Vec<u64>) = f.into_iter().unzip();
            let (pl, ph): (Vec<u64>, Vec<u64>) = rows.iter().map(|&(_, _, c, d)| (c | d, c ^ d)).unzip();
            let (mut xl, mut xh) = (vec![0; n], vec![0; n]);
            let (mut yl, mut yh) = (vec![0; n], vec![0; n]);
            let grew = grow_band(&fl, &fh, &mut xl, &mut xh, &pl, &ph);
            let grew_portable = grow_band_portable(&fl, &fh, &mut yl, &mut yh, &pl, &ph);
            prop_assert_eq!((grew, &xl, &xh), (grew_portable, &yl, &yh));
        }

        #[test]
        fn intersections_count_alike_on_every_instruction_set(
            words in proptest::collection::vec((any::<u64>(), any::<u64>()), 0..300),
        ) {
            // Any length (vectors of four words and the tail), against the plain sum of
            // popcounts and the portable loop.
            let (a, b): (Vec<u64>, Vec<u64>) = words.into_iter().unzip();
            let plain: u32 = a.iter().zip(&b).map(|(x, y)| (x & y).count_ones()).sum();
            let n = a.len() as u32;
            let (sa, sb) = (
                BitRows { width: 64, height: n, words: 1, bits: a.clone() },
                BitRows { width: 64, height: n, words: 1, bits: b.clone() },
            );
            prop_assert_eq!(sa.count_and(&sb), plain);
            prop_assert_eq!(count_and_portable(&a, &b), plain);
        }

        #[test]
        fn sets_go_into_distance_planes_alike_on_every_instruction_set(
            planes in proptest::collection::vec(any::<u64>(), 16 * 2 * 40),
            rows in proptest::collection::vec((any::<u64>(), any::<u64>()), 1..40),
            lo in 0usize..40,
            mask in 0u32..1 << 15,
        ) {
            // The AVX2 build (taken at run time where the processor has it) against the
            // portable loop, at every band offset and set of planes.
            let (low, high): (Vec<u64>, Vec<u64>) = rows.into_iter().unzip();
            let lo = lo % (41 - low.len());
            let (mut fast, mut portable) = (planes.clone(), planes);
            xor_into_planes(&mut fast, 40, lo, mask, &low, &high);
            xor_into_planes_portable(&mut portable, 40, lo, mask, &low, &high);
            prop_assert_eq!(fast, portable);
        }
    }

    /// A repair test's grid (one, two or three words a row), obstacles, centre, radius (small,
    /// around a window's, past the grid), batches of toggles (see [`toggle`]) and budget.
    #[allow(clippy::type_complexity)]
    fn repair_case() -> impl Strategy<
        Value = (
            u32,
            u32,
            Vec<(u32, u32)>,
            (u32, u32),
            u32,
            Vec<Vec<(u32, u32, u32)>>,
            usize,
        ),
    > {
        (
            prop_oneof![
                (1u32..64, 1u32..30),
                (64u32..=128, 1u32..40),
                (129u32..150, 1u32..8)
            ],
            proptest::collection::vec((0u32..150, 0u32..40), 0..300),
            (0u32..150, 0u32..40),
            prop_oneof![0u32..8, 20u32..70, 100u32..300],
            proptest::collection::vec(
                proptest::collection::vec((0u32..150, 0u32..40, 0u32..4), 1..12),
                1..6,
            ),
            prop_oneof![Just(usize::MAX), 0usize..40],
        )
            .prop_map(|((w, h), obstacles, at, r, batches, budget)| {
                (w, h, obstacles, at, r, batches, budget)
            })
    }

    /// After a repair or update that said `ok` with `budget`: one that gave up (only with a
    /// bounded budget) left the set and distances as they were `before`, and they become the
    /// new search's (`fresh`) for the next batch; one that did not equals the new search.
    /// Returns `ok`.
    #[allow(clippy::too_many_arguments)]
    fn matches_new_search(
        ok: bool,
        budget: usize,
        before: (BitRows, Distances),
        set: &mut BitRows,
        dist: &mut Distances,
        fresh: BitRows,
        fresh_dist: Distances,
        changes: &[(CellIndex, bool)],
    ) -> Result<bool, TestCaseError> {
        if !ok {
            prop_assert!(budget < usize::MAX, "only a bounded repair gives up");
            prop_assert_eq!(
                &(set.clone(), dist.clone()),
                &before,
                "giving up changes nothing"
            );
            *set = fresh;
            *dist = fresh_dist;
            return Ok(false);
        }
        prop_assert_eq!(&*set, &fresh, "cells after {:?}", changes);
        prop_assert_eq!(&*dist, &fresh_dist, "distances after {:?}", changes);
        Ok(true)
    }

    /// The passability of a `w` × `h` grid with `obstacles` (coordinates taken modulo the
    /// sides) and the free cell `at` (likewise), for the repair tests.
    fn map_with_centre(
        w: u32,
        h: u32,
        obstacles: &[(u32, u32)],
        at: (u32, u32),
    ) -> (BitRows, CellIndex) {
        let mut g = crate::model::Grid::new(w as u64, h as u64).unwrap();
        for &(x, y) in obstacles {
            g.set_free_at(Point::new((x % w) as i64, (y % h) as i64), false);
        }
        let centre = g
            .index(Point::new((at.0 % w) as i64, (at.1 % h) as i64))
            .unwrap();
        g.set_free(centre, true);
        (BitRows::from_fn(w, h, |c| g.is_free(c)), centre)
    }

    /// The cells within `r` steps of `centre` through `pass` and their distances, searched
    /// anew ([`reach4_rows_dist`]).
    fn searched(
        pass: &BitRows,
        centre: CellIndex,
        r: u32,
        scratch: &mut RowScratch,
    ) -> (BitRows, Distances) {
        let (mut set, mut dist) = (BitRows::new(1, 1, false), Distances::default());
        reach4_rows_dist(pass, centre, r, &mut set, &mut dist, scratch);
        (set, dist)
    }

    /// Toggles the cells of `batch` in `pass` and returns the changes (each entry a cell, or
    /// a short run of neighbours: walls seen at once; coordinates modulo the sides).
    fn toggle(pass: &mut BitRows, batch: &[(u32, u32, u32)]) -> Vec<(CellIndex, bool)> {
        let (w, h) = (pass.width, pass.height);
        let mut changes = Vec::new();
        for &(x, y, run) in batch {
            for j in 0..=run {
                let c = (y % h) * w + (x + j) % w;
                let blocked = pass.get(c);
                pass.set(c, !blocked);
                changes.push((c, blocked));
            }
        }
        changes
    }

    proptest! {
        /// A whole-row reach set repaired after passability changes equals a new search on
        /// the changed map, cells and distances: obstacles appearing inside the set (walls
        /// closing a gap, cells cut off, detours past the radius), obstacles removed (decay),
        /// changes of the centre, one cell toggled twice in one batch, neighbours changed in
        /// one batch, on grids of one, two and three words a row; a repair that runs out of
        /// budget says so and leaves the set as it was. The new search's distances are a
        /// plain BFS's.
        #[test]
        fn repaired_row_sets_equal_new_searches(
            (w, h, obstacles, at, r, batches, budget) in repair_case(),
        ) {
            let (mut pass, centre) = map_with_centre(w, h, &obstacles, at);
            let mut scratch = RowScratch::default();
            let (mut set, mut dist) = searched(&pass, centre, r, &mut scratch);
            let mut repair = RepairScratch::default();
            for batch in batches {
                let changes = toggle(&mut pass, &batch);
                let before = (set.clone(), dist.clone());
                let ok = repair_rows(&mut set, &mut dist, centre, r, &pass, &changes, &mut repair, budget);
                let (fresh, fresh_dist) = searched(&pass, centre, r, &mut scratch);
                if !matches_new_search(ok, budget, before, &mut set, &mut dist, fresh, fresh_dist, &changes)? {
                    continue;
                }
                if pass.get(centre) {
                    let mut now = crate::model::Grid::new(w as u64, h as u64).unwrap();
                    (0..w * h).for_each(|c| now.set_free(c, pass.get(c)));
                    let topo = Arc::new(Topology::of(&now, Moves::Four));
                    let mut s = Search::new(&topo);
                    s.run(&now, centre, r as f64, None);
                    for c in 0..w * h {
                        let d = (dist.get(c) != UNREACHED).then(|| dist.get(c) as f64);
                        prop_assert_eq!(d, s.distance(c), "cell {}", c);
                    }
                }
            }
        }
    }

    proptest! {
        /// A whole-row reach set brought up to date after passability changes
        /// ([`update_rows`]: nothing, a repair, or the search resumed) equals a new search on
        /// the changed map, cells and every plane of its distances; so does the search resumed
        /// at any layer up to the first the changes alter. Obstacles appear inside the set
        /// (near the centre, at the edge of the radius, past it) and vanish (decay), the centre
        /// changes, cells toggle twice in one batch, runs of neighbours change in one batch,
        /// batch after batch on the updated planes; repairs with and without a budget; grids
        /// of one, two and three words a row.
        #[test]
        fn updated_and_resumed_row_sets_equal_new_searches(
            (w, h, obstacles, at, r, batches, budget) in repair_case(),
            earlier in 0u32..1000,
        ) {
            let (mut pass, centre) = map_with_centre(w, h, &obstacles, at);
            let mut scratch = RowScratch::default();
            let (mut set, mut dist) = searched(&pass, centre, r, &mut scratch);
            let mut repair = RepairScratch::default();
            for batch in batches {
                let changes = toggle(&mut pass, &batch);
                let (fresh, fresh_dist) = searched(&pass, centre, r, &mut scratch);
                if w > 64 && w <= 128 {
                    // Resumed at a layer no later than the first the changes alter.
                    let k0 = first_changed_layer(&dist, centre, &pass, &changes, &mut repair);
                    if k0 <= r {
                        let k = 1 + earlier % k0;
                        let (mut resumed, mut resumed_dist) = (set.clone(), dist.clone());
                        resume_rows(&mut resumed, &mut resumed_dist, centre, r, k, &pass, &mut scratch);
                        prop_assert_eq!(&resumed, &fresh, "cells resumed at {} of {}", k, k0);
                        prop_assert_eq!(&resumed_dist, &fresh_dist, "distances resumed at {} of {}", k, k0);
                    }
                }
                let before = (set.clone(), dist.clone());
                let ok = update_rows(&mut set, &mut dist, centre, r, &pass, &changes, &mut repair, &mut scratch, budget);
                matches_new_search(ok, budget, before, &mut set, &mut dist, fresh, fresh_dist, &changes)?;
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
        /// Intersections counted with shifted windows equal the counts over explicit cells, for
        /// small windows and windows wider than the grid (shifts up to 126 columns).
        #[test]
        fn window_counts_equal_explicit_counts(
            obstacles in proptest::collection::vec((0i64..30, 0i64..20), 0..80),
            marks in proptest::collection::vec((0i64..30, 0i64..20), 0..80),
            a in (0i64..30, 0i64..20), b in (0i64..30, 0i64..20),
            ra in prop_oneof![0u32..9, 20u32..=MAX_WINDOW_RADIUS],
            rb in prop_oneof![0u32..9, 20u32..=MAX_WINDOW_RADIUS],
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
            // Whole-row reach sets agree with windows in every combination.
            let (mut rows, mut scr) = (RowScratch::default(), Scratch::default());
            let ra_rows = {
                let mut o = BitRows::new(1, 1, false);
                reach4_rows(&pass, g.index(Point::new(a.0, a.1)).unwrap(), ra, &mut o, &mut rows, |_, _, _, _| {});
                Reach::Rows(o)
            };
            let rb_win = Reach::compute(&pass, g.index(Point::new(b.0, b.1)).unwrap(), rb, &mut scr, &mut rows);
            // Intersected into reused memory (first with another set): what `masked` gives.
            if let Reach::Rows(rows) = &ra_rows {
                let mut into = BitRows::new(0, 0, false);
                rows.intersect_into(&pass, &mut into);
                rows.intersect_into(&set, &mut into);
                prop_assert_eq!(&Reach::Rows(into), &ra_rows.masked(&set));
            }
            prop_assert_eq!(ra_rows.masked(&set).count_and(&rb_win), n2);
            prop_assert_eq!(rb_win.count_and(&ra_rows.masked(&set)), n2);
            prop_assert_eq!(ra_rows.masked(&set).len(), n1);
            let mut cells = 0;
            ra_rows.for_each_cell(30, |c| { assert!(wa.contains_xy(c as i64 % 30, c as i64 / 30)); cells += 1; });
            prop_assert_eq!(cells, wa.len());
            let mut listed = 0;
            wa.for_each(|x, y| { assert!(wa.contains_xy(x, y)); listed += 1; });
            prop_assert_eq!(listed, wa.len());
        }
    }
}
