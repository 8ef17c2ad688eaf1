//! Contour lines of a gridded field (marching squares) and round contour levels.
//!
//! The field is sampled at the grid points `(xs[ix], ys[iy])` with value `values[iy][ix]`; each
//! cell of four neighbouring samples is classified corner by corner (a corner is *above* a level
//! when its value is `>=` the level), and the contour crosses a cell edge where one end is above
//! and the other is not, at the linearly interpolated position. A cell whose four corners lie on
//! the same side has no segment; a cell with two crossing edges has one.
//!
//! Saddle cells (two diagonally opposite corners above, the other two below) have four
//! crossings that can be paired two ways. They are resolved by the cell-centre average, the
//! mean of the four corners: when it is above the level the two above corners are taken as
//! connected through the centre, so the segments cut off the two *below* corners; otherwise the
//! segments cut off the two above corners. This is the usual "asymptotic decider"
//! approximation; it keeps neighbouring cells consistent because each edge's crossing depends
//! only on that edge.
//!
//! A cell with a missing (`None`) or non-finite corner, or with a non-finite coordinate, is
//! skipped: no contour is guessed across a hole in the data.

use std::collections::HashMap;

use super::Contour;

/// One of the four edges of a cell, each running from its lower-index corner to its higher one
/// so that two cells sharing an edge compute bit-identical crossing points.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Edge {
    Bottom,
    Right,
    Top,
    Left,
}

/// Contour lines of `values` at each of `levels`, one [`Contour`] per level in the given order
/// (a level outside the data's range, or a non-finite one, gets no segments).
///
/// `values[iy][ix]` is the value at `(xs[ix], ys[iy])`; rows or entries missing from `values`
/// count as `None`. Segments are in data coordinates, in cell order (row by row from `ys[0]`),
/// and are not oriented.
///
/// ```
/// use hgsim::report::plot::contours;
///
/// let xs = [0.0, 1.0, 2.0];
/// let ys = [0.0, 1.0];
/// let z = vec![vec![Some(0.0), Some(1.0), Some(2.0)]; 2];
/// let c = contours(&xs, &ys, &z, &[0.5]);
/// assert_eq!(c[0].segments.len(), 1);
/// let [(x0, _), (x1, _)] = c[0].segments[0];
/// assert_eq!((x0, x1), (0.5, 0.5));
/// ```
pub fn contours(
    xs: &[f64],
    ys: &[f64],
    values: &[Vec<Option<f64>>],
    levels: &[f64],
) -> Vec<Contour> {
    let at = |ix: usize, iy: usize| -> Option<f64> {
        values
            .get(iy)
            .and_then(|row| row.get(ix))
            .copied()
            .flatten()
            .filter(|v| v.is_finite())
    };
    levels
        .iter()
        .map(|&level| {
            let mut segments = Vec::new();
            if level.is_finite() {
                for iy in 0..ys.len().saturating_sub(1) {
                    for ix in 0..xs.len().saturating_sub(1) {
                        let (x0, x1, y0, y1) = (xs[ix], xs[ix + 1], ys[iy], ys[iy + 1]);
                        if ![x0, x1, y0, y1].iter().all(|c| c.is_finite()) {
                            continue;
                        }
                        let (Some(v00), Some(v10), Some(v11), Some(v01)) = (
                            at(ix, iy),
                            at(ix + 1, iy),
                            at(ix + 1, iy + 1),
                            at(ix, iy + 1),
                        ) else {
                            continue;
                        };
                        cell([x0, x1, y0, y1], [v00, v10, v11, v01], level, &mut segments);
                    }
                }
            }
            Contour { level, segments }
        })
        .collect()
}

/// The segments of one cell with corners `[v00, v10, v11, v01]` (counter-clockwise from
/// `(x0, y0)`).
fn cell([x0, x1, y0, y1]: [f64; 4], v: [f64; 4], level: f64, out: &mut Vec<[(f64, f64); 2]>) {
    let [v00, v10, v11, v01] = v;
    let above = v.map(|x| x >= level);
    // Crossing point on an edge, interpolated from its first corner to its second.
    let cross = |e: Edge| -> (f64, f64) {
        let lerp = |p: f64, q: f64, a: f64, b: f64| p + (q - p) * ((level - a) / (b - a));
        match e {
            Edge::Bottom => (lerp(x0, x1, v00, v10), y0),
            Edge::Right => (x1, lerp(y0, y1, v10, v11)),
            Edge::Top => (lerp(x0, x1, v01, v11), y1),
            Edge::Left => (x0, lerp(y0, y1, v00, v01)),
        }
    };
    let crossed: Vec<Edge> = [
        (Edge::Bottom, 0, 1),
        (Edge::Right, 1, 2),
        (Edge::Top, 3, 2),
        (Edge::Left, 0, 3),
    ]
    .into_iter()
    .filter(|&(_, a, b)| above[a] != above[b])
    .map(|(e, _, _)| e)
    .collect();
    match crossed.len() {
        2 => out.push([cross(crossed[0]), cross(crossed[1])]),
        4 => {
            let centre_above = (v00 + v10 + v11 + v01) / 4.0 >= level;
            // Which corners the segments cut off: corner 10 lies between Bottom and Right,
            // 01 between Top and Left, 00 between Left and Bottom, 11 between Right and Top.
            let cut_10_and_01 = above[0] == centre_above;
            let pairs = if cut_10_and_01 {
                [(Edge::Bottom, Edge::Right), (Edge::Top, Edge::Left)]
            } else {
                [(Edge::Left, Edge::Bottom), (Edge::Right, Edge::Top)]
            };
            for (a, b) in pairs {
                out.push([cross(a), cross(b)]);
            }
        }
        _ => {}
    }
}

/// Joins a contour's segments into polylines where they share end points (exactly: shared cell
/// edges give bit-identical points). Deterministic: lines start from the earliest unused
/// segment and grow at both ends.
pub(crate) fn polylines(segments: &[[(f64, f64); 2]]) -> Vec<Vec<(f64, f64)>> {
    let key = |p: (f64, f64)| (p.0.to_bits(), p.1.to_bits());
    // End point → segments touching it, in segment order (lookups only: iteration order of
    // the map never shows in the output).
    let mut touching: HashMap<(u64, u64), Vec<usize>> = HashMap::new();
    for (i, s) in segments.iter().enumerate() {
        for p in s {
            touching.entry(key(*p)).or_default().push(i);
        }
    }
    let mut used = vec![false; segments.len()];
    let mut lines = Vec::new();
    for start in 0..segments.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let mut line = std::collections::VecDeque::from(segments[start].to_vec());
        for forward in [true, false] {
            loop {
                let end = if forward {
                    line[line.len() - 1]
                } else {
                    line[0]
                };
                let next = touching[&key(end)].iter().copied().find(|&j| !used[j]);
                let Some(j) = next else { break };
                used[j] = true;
                let [a, b] = segments[j];
                let other = if key(a) == key(end) { b } else { a };
                if forward {
                    line.push_back(other);
                } else {
                    line.push_front(other);
                }
            }
        }
        lines.push(line.into_iter().collect());
    }
    lines
}

/// Round contour levels strictly inside `(min, max)`: the multiples of the smallest step of the
/// form 1, 2, 2.5 or 5 × 10^k that gives at most `n` of them. In practice that is between about
/// n/2 and n levels, and at least one whenever `n ≥ 1` and `min < max`.
///
/// Empty when `n` is 0, either bound is not finite, `min >= max`, or the range overflows.
/// Levels are computed as `k × m / 10^e` (not by repeated addition), so `0.3` is `0.3`.
///
/// ```
/// use hgsim::report::plot::nice_levels;
///
/// assert_eq!(nice_levels(0.0, 1.0, 7), vec![0.2, 0.4, 0.6, 0.8]);
/// assert_eq!(nice_levels(3.0, 3.0, 7), Vec::<f64>::new());
/// ```
pub fn nice_levels(min: f64, max: f64, n: usize) -> Vec<f64> {
    let range = max - min;
    if n == 0 || !min.is_finite() || !max.is_finite() || range <= 0.0 || !range.is_finite() {
        return Vec::new();
    }
    // Start one decade below the step that would give about n levels, then widen.
    let decade = (range / (n as f64 + 1.0)).log10().floor();
    if !decade.is_finite() {
        // A subnormal range: no level would be distinct from the ends.
        return Vec::new();
    }
    let mut e = decade.clamp(-400.0, 400.0) as i32 - 1;
    loop {
        for m in [1.0, 2.0, 2.5, 5.0] {
            let step = m * 10f64.powi(e);
            if step <= 0.0 || !step.is_finite() {
                continue;
            }
            let first = (min / step).floor() + 1.0;
            let last = (max / step).ceil() - 1.0;
            let count = last - first + 1.0;
            if count <= n as f64 {
                let value = |k: f64| {
                    if e >= 0 {
                        k * m * 10f64.powi(e)
                    } else {
                        k * m / 10f64.powi(-e)
                    }
                };
                return (0..count.max(0.0) as usize)
                    .map(|i| value(first + i as f64))
                    // Guard the ends against rounding in min/step and max/step.
                    .filter(|&v| v > min && v < max)
                    .collect();
            }
        }
        e += 1;
        if e > 400 {
            return Vec::new();
        }
    }
}

/// Decimal places that show the levels of [`nice_levels`] exactly (0 for whole numbers).
pub(crate) fn level_decimals(levels: &[f64]) -> usize {
    (0..=12)
        .find(|&d| {
            levels.iter().all(|&v| {
                let s = format!("{v:.d$}");
                s.parse::<f64>().is_ok_and(|p| p == v)
            })
        })
        .unwrap_or(6)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize, f: impl Fn(f64, f64) -> f64) -> (Vec<f64>, Vec<f64>, Vec<Vec<Option<f64>>>) {
        let xs: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let ys = xs.clone();
        let z = ys
            .iter()
            .map(|&y| xs.iter().map(|&x| Some(f(x, y))).collect())
            .collect();
        (xs, ys, z)
    }

    #[test]
    fn saddle_follows_the_centre_average() {
        // Corners 00 and 11 high (1.0), 10 and 01 low (0.0).
        let xs = [0.0, 1.0];
        let ys = [0.0, 1.0];
        let z = vec![vec![Some(1.0), Some(0.0)], vec![Some(0.0), Some(1.0)]];
        // Centre 0.5 >= 0.4: the high corners connect, segments cut off corners 10 and 01.
        let c = contours(&xs, &ys, &z, &[0.4]);
        let segs = &c[0].segments;
        assert_eq!(segs.len(), 2);
        assert_eq!(segs[0], [(0.6, 0.0), (1.0, 0.4)]);
        assert_eq!(segs[1], [(0.4, 1.0), (0.0, 0.6)]);
        // Centre 0.5 < 0.6: the low corners connect, segments cut off corners 00 and 11.
        let c = contours(&xs, &ys, &z, &[0.6]);
        let segs = &c[0].segments;
        assert_eq!(segs.len(), 2);
        let near =
            |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12;
        assert!(near(segs[0][0], (0.0, 0.4)) && near(segs[0][1], (0.4, 0.0)));
        assert!(near(segs[1][0], (1.0, 0.6)) && near(segs[1][1], (0.6, 1.0)));
    }

    #[test]
    fn polylines_join_a_closed_circle() {
        let (xs, ys, z) = grid(21, |x, y| ((x - 10.0).powi(2) + (y - 10.0).powi(2)).sqrt());
        let c = contours(&xs, &ys, &z, &[5.5]);
        let lines = polylines(&c[0].segments);
        assert_eq!(lines.len(), 1, "one closed ring");
        let line = &lines[0];
        assert_eq!(line.len(), c[0].segments.len() + 1);
        assert_eq!(line[0], line[line.len() - 1]);
    }

    #[test]
    fn level_decimals_are_exact() {
        assert_eq!(level_decimals(&[1.0, 2.0]), 0);
        assert_eq!(level_decimals(&[0.25, 0.5]), 2);
        assert_eq!(level_decimals(&nice_levels(0.0, 1.0, 7)), 1);
    }
}
