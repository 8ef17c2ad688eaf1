//! The geometry of map primitives (LANGUAGE L2.1, MODEL M9.4): the map's size, Bresenham
//! lines and thick walls, rectangles and their borders.

use super::super::{MapOp, MapSpec, Point};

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
pub(super) fn rect(a: Point, b: Point) -> (i64, i64, i64, i64) {
    (a.x.min(b.x), a.y.min(b.y), a.x.max(b.x), a.y.max(b.y))
}

/// Whether `p` lies on the border of the rectangle with corners `a`, `b`.
pub fn on_room_border(a: Point, b: Point, p: Point) -> bool {
    let (x0, y0, x1, y1) = rect(a, b);
    let inside = (x0..=x1).contains(&p.x) && (y0..=y1).contains(&p.y);
    inside && (p.x == x0 || p.x == x1 || p.y == y0 || p.y == y1)
}
