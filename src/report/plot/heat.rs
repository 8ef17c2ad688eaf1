//! Heat maps: one coloured cell per grid point, contour lines labelled with their level, and a
//! colour bar titled with the z label; skipped points are hatched grey cells with a legend
//! swatch saying so.
//!
//! Cells are centred on the sweep points, with edges halfway between neighbours (the end cells
//! extend as far past their point as to their neighbour), so uneven sweeps draw correctly.
//! Contours join the points themselves, so they end half a cell inside the coloured area.
//! Apart from the white background and the white boxes behind contour labels, every `<rect>`
//! in the SVG is a cell (the colour bar and the swatch are polygons), which the tests rely on.
//! A fitted optimum (`HeatMap::optimum`) is a red ringed cross over the cells with its region's
//! outline, clipped to the plot, and a legend entry above the colour bar.

use nalgebra::{Point2, Vector2};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::contour::{level_decimals, polylines};
use super::draw::{self, DrawErr, Root};
use super::{colour, HeatMap, OptimumMark, PlotError, MAX_HEAT_CELLS};

/// Width of the strip right of the plot holding the colour bar and its labels.
const STRIP: i32 = 140;
/// Width of the colour bar itself.
const BAR_W: i32 = 22;
/// Height kept above the colour bar for a fitted optimum's legend entry (three lines).
const FIT_LEGEND_H: i32 = 50;
/// Colour steps drawn in the colour bar.
const RAMP_STEPS: usize = 64;

/// Cell edges around sorted sample points: halfway between neighbours, the ends mirrored; a
/// single point gets a cell of ±10% of its value (±0.5 at zero).
fn edges(v: &[f64]) -> Vec<f64> {
    match v.len() {
        0 => Vec::new(),
        1 => {
            let h = if v[0] != 0.0 { v[0].abs() * 0.1 } else { 0.5 };
            vec![v[0] - h, v[0] + h]
        }
        n => {
            let mut e = Vec::with_capacity(n + 1);
            e.push(v[0] - (v[1] - v[0]) / 2.0);
            e.extend(v.windows(2).map(|w| w[0] + (w[1] - w[0]) / 2.0));
            e.push(v[n - 1] + (v[n - 1] - v[n - 2]) / 2.0);
            e
        }
    }
}

/// Checks that an axis is finite and strictly monotone.
fn check_axis(title: &str, name: &str, v: &[f64]) -> Result<(), PlotError> {
    if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
        return Err(draw::input(
            title,
            format_args!("{name} has a non-finite value {bad}"),
        ));
    }
    let up = v.windows(2).all(|w| w[0] < w[1]);
    let down = v.windows(2).all(|w| w[0] > w[1]);
    if !(up || down) {
        return Err(draw::input(
            title,
            format_args!("{name} must be strictly increasing or strictly decreasing"),
        ));
    }
    let e = edges(v);
    if e.iter().any(|x| !x.is_finite()) {
        return Err(draw::input(
            title,
            format_args!("{name} is too wide to draw (cell edges overflow)"),
        ));
    }
    Ok(())
}

/// Renders a heat map to SVG.
///
/// Errors when `values` does not have one row of `xs.len()` entries per y, when an axis is not
/// finite and strictly monotone, or when the grid has more than [`MAX_HEAT_CELLS`] cells.
/// Non-finite values are skipped like `None`. The contours drawn are `map.contours` (those
/// [`HeatMap::new`] computed, or the caller's own), labelled with their level.
///
/// ```
/// use hgsim::report::plot::{heat_svg, HeatMap};
///
/// let xs = vec![0.0, 1.0, 2.0];
/// let ys = vec![10.0, 20.0];
/// let values = vec![vec![Some(0.0), Some(1.0), Some(2.0)], vec![Some(1.0), None, Some(3.0)]];
/// let map = HeatMap::new("η_t", "μ", "ρ", "η_t (tasks per distance)", xs, ys, values);
/// let svg = heat_svg(&map).unwrap();
/// assert!(svg.contains("skipped"));
/// ```
pub fn heat_svg(map: &HeatMap) -> Result<String, PlotError> {
    let title = &map.title;
    let (nx, ny) = (map.xs.len(), map.ys.len());
    match nx.checked_mul(ny) {
        Some(n) if n <= MAX_HEAT_CELLS => {}
        _ => {
            return Err(draw::input(
                title,
                format_args!(
                    "{nx} × {ny} cells is more than the {MAX_HEAT_CELLS} a heat map draws"
                ),
            ))
        }
    }
    check_axis(title, "xs", &map.xs)?;
    check_axis(title, "ys", &map.ys)?;
    if map.values.len() != ny {
        return Err(draw::input(
            title,
            format_args!("values has {} rows but there are {ny} ys", map.values.len()),
        ));
    }
    if let Some((iy, row)) = map.values.iter().enumerate().find(|(_, r)| r.len() != nx) {
        return Err(draw::input(
            title,
            format_args!(
                "values row {iy} has {} entries but there are {nx} xs",
                row.len()
            ),
        ));
    }
    let finite = || {
        map.values
            .iter()
            .flatten()
            .flatten()
            .copied()
            .filter(|v| v.is_finite())
    };
    let skipped = map
        .values
        .iter()
        .flatten()
        .any(|v| !v.is_some_and(f64::is_finite));
    let (zlo, zhi, any) = match finite().fold(None, |acc: Option<(f64, f64)>, v| {
        Some(acc.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))))
    }) {
        None => (0.0, 1.0, false),
        Some((lo, hi)) if lo < hi && (hi - lo).is_finite() => (lo, hi, true),
        // A constant field: pad the colour range so its value sits in the middle.
        Some((lo, hi)) => {
            let ((a, b), _) = draw::span([lo, hi]);
            (a, b, true)
        }
    };
    let t = |v: f64| ((v - zlo) / (zhi - zlo)).clamp(0.0, 1.0);
    let (ex, ey) = (edges(&map.xs), edges(&map.ys));
    let range = |e: &[f64]| match (e.first(), e.last()) {
        (Some(&a), Some(&b)) => (a.min(b), a.max(b)),
        _ => (0.0, 1.0),
    };
    let levels: Vec<f64> = map.contours.iter().map(|c| c.level).collect();
    let decimals = level_decimals(&levels);

    draw::render(title, |root| {
        let body = draw::title(root, title)?;
        let (bw, _) = body.dim_in_pixel();
        let (plot, strip) = body.split_horizontally(bw as i32 - STRIP);
        let x_area =
            (draw::line_height(draw::LABEL_FONT) + draw::line_height(draw::DESC_FONT) + 22) as u32;
        let (xr, yr) = (range(&ex), range(&ey));
        let c = draw::axes(
            &plot,
            xr,
            yr,
            x_area,
            draw::y_label_area(yr),
            &map.x_label,
            &map.y_label,
            true,
        )?;
        if !any {
            draw::no_data(root, &c)?;
        }

        // Cells.
        for (iy, row) in map.values.iter().enumerate() {
            for (ix, v) in row.iter().enumerate() {
                let a = c.backend_coord(&(ex[ix], ey[iy]));
                let b = c.backend_coord(&(ex[ix + 1], ey[iy + 1]));
                let (l, r) = (a.0.min(b.0), a.0.max(b.0));
                let (top, bottom) = (a.1.min(b.1), a.1.max(b.1));
                match v.filter(|v| v.is_finite()) {
                    Some(v) => root.draw(&Rectangle::new(
                        [(l, top), (r, bottom)],
                        colour::viridis(t(v)).filled(),
                    ))?,
                    None => {
                        root.draw(&Rectangle::new(
                            [(l, top), (r, bottom)],
                            colour::SKIPPED.filled(),
                        ))?;
                        root.draw(&PathElement::new(
                            vec![(l, bottom), (r, top)],
                            colour::HATCH.stroke_width(1),
                        ))?;
                    }
                }
            }
        }

        // Contours: a white halo under a black line keeps them visible on dark and light cells.
        let label_font = draw::SMALL_FONT;
        let mut labels = Vec::new();
        let (px_x, px_y) = c.plotting_area().get_pixel_range();
        let bounds = (px_x.start, px_y.start, px_x.end, px_y.end);
        for contour in &map.contours {
            let segs: Vec<[(f64, f64); 2]> = contour
                .segments
                .iter()
                .filter(|s| s.iter().all(|p| p.0.is_finite() && p.1.is_finite()))
                .copied()
                .collect();
            let lines: Vec<Vec<(i32, i32)>> = polylines(&segs)
                .into_iter()
                .map(|l| l.iter().map(|p| c.backend_coord(p)).collect())
                .collect();
            for l in &lines {
                root.draw(&PathElement::new(l.clone(), WHITE.mix(0.8).stroke_width(3)))?;
            }
            for l in &lines {
                root.draw(&PathElement::new(l.clone(), BLACK.stroke_width(1)))?;
            }
            let text = format!("{:.*}", decimals, contour.level);
            place_labels(&lines, &text, label_font, bounds, &mut labels);
        }
        for label in labels {
            let (x, y) = label.at;
            let ((l, t), (r, b)) = label.rect;
            root.draw(&Rectangle::new([(l, t), (r, b)], WHITE.mix(0.85).filled()))?;
            root.draw(&Text::new(
                label.text,
                (x, y),
                draw::style(label_font, BLACK, HPos::Center, VPos::Center),
            ))?;
        }

        if let Some(mark) = &map.optimum {
            draw_optimum(root, &c, mark, (xr, yr))?;
        }

        // The colour bar, aligned with the plot vertically, its ticks and z label on the right.
        // A fitted optimum's legend entry takes the top of the strip, above the bar.
        let legend_top = if map.optimum.is_some() {
            FIT_LEGEND_H
        } else {
            0
        };
        let bar_area = strip.margin(legend_top, 0, 12, 0);
        let mut bar = ChartBuilder::on(&bar_area)
            .margin_top(8)
            .margin_bottom(8)
            .margin_right(4)
            .x_label_area_size(x_area)
            .right_y_label_area_size(STRIP as u32 - 12 - BAR_W as u32 - 4)
            .build_cartesian_2d(0.0..1.0, zlo..zhi)?;
        let z_fmt = |v: &f64| draw::tick_label(*v, (zlo, zhi));
        bar.configure_mesh()
            .disable_mesh()
            .x_labels(0)
            .y_labels(if draw::tickable((zlo, zhi)) { 8 } else { 0 })
            .axis_style(BLACK)
            .label_style(("sans-serif", draw::LABEL_FONT))
            .axis_desc_style(("sans-serif", draw::DESC_FONT))
            .y_label_formatter(&z_fmt)
            .y_desc(draw::clean(&map.z_label))
            .draw()?;
        for k in 0..RAMP_STEPS {
            let z0 = zlo + (zhi - zlo) * k as f64 / RAMP_STEPS as f64;
            let z1 = zlo + (zhi - zlo) * (k + 1) as f64 / RAMP_STEPS as f64;
            let a = bar.backend_coord(&(0.0, z0));
            let b = bar.backend_coord(&(1.0, z1));
            let fill = colour::viridis((k as f64 + 0.5) / RAMP_STEPS as f64);
            root.draw(&Polygon::new(
                vec![(a.0, a.1), (b.0, a.1), (b.0, b.1), (a.0, b.1)],
                fill.filled(),
            ))?;
        }
        for &level in &levels {
            if level.is_finite() && level > zlo && level < zhi {
                let a = bar.backend_coord(&(0.0, level));
                let b = bar.backend_coord(&(1.0, level));
                root.draw(&PathElement::new(vec![a, b], BLACK.stroke_width(1)))?;
            }
        }

        // Under the colour bar: what the hatched cells are.
        if skipped {
            let (_, y0) = bar.backend_coord(&(0.0, zlo));
            let (x0, _) = bar.backend_coord(&(0.0, zlo));
            let (sx, sy) = (x0, y0 + 14);
            root.draw(&Polygon::new(
                vec![
                    (sx, sy),
                    (sx + BAR_W, sy),
                    (sx + BAR_W, sy + 16),
                    (sx, sy + 16),
                ],
                colour::SKIPPED.filled(),
            ))?;
            root.draw(&PathElement::new(
                vec![(sx, sy + 16), (sx + BAR_W, sy)],
                colour::HATCH.stroke_width(1),
            ))?;
            let lines = draw::wrap("skipped (no value)", STRIP - BAR_W - 20, draw::SMALL_FONT);
            draw::text_lines(
                root,
                &lines,
                (sx + BAR_W + 6, sy),
                draw::SMALL_FONT,
                HPos::Left,
            )?;
        }
        if let Some(mark) = &map.optimum {
            let (x0, _) = bar.backend_coord(&(0.0, zlo));
            let sy = strip.get_base_pixel().1 + 6;
            let (cx, cy) = (x0 + BAR_W / 2, sy + 8);
            optimum_marker(root, (cx, cy))?;
            let (xr, yr) = (range(&ex), range(&ey));
            let shown =
                mark.at.0 >= xr.0 && mark.at.0 <= xr.1 && mark.at.1 >= yr.0 && mark.at.1 <= yr.1;
            let text = if shown {
                mark.label.clone()
            } else {
                format!("{} (off the plot)", mark.label)
            };
            let lines = draw::wrap(&draw::clean(&text), STRIP - BAR_W - 20, draw::SMALL_FONT);
            draw::text_lines(
                root,
                &lines,
                (x0 + BAR_W + 6, sy),
                draw::SMALL_FONT,
                HPos::Left,
            )?;
        }
        Ok(())
    })
}

/// A ringed cross: the fitted optimum's marker, on the plot and in the legend.
fn optimum_marker(root: &Root<'_>, (x, y): (i32, i32)) -> Result<(), DrawErr> {
    root.draw(&Circle::new((x, y), 7, WHITE.mix(0.9).filled()))?;
    root.draw(&Circle::new((x, y), 7, colour::FIT.stroke_width(2)))?;
    root.draw(&PathElement::new(
        vec![(x - 4, y), (x + 4, y)],
        colour::FIT.stroke_width(2),
    ))?;
    root.draw(&PathElement::new(
        vec![(x, y - 4), (x, y + 4)],
        colour::FIT.stroke_width(2),
    ))?;
    Ok(())
}

/// The optimum's region (clipped to the plot's data ranges) as a haloed red outline, and its
/// marker if it lies on the plot.
fn draw_optimum(
    root: &Root<'_>,
    c: &draw::Chart<'_, '_>,
    mark: &OptimumMark,
    ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
) -> Result<(), DrawErr> {
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let region: Vec<Point2<f64>> = mark
        .region
        .iter()
        .filter(|p| finite(p))
        .map(|&(x, y)| Point2::new(x, y))
        .collect();
    let clipped = clip_to_box(&region, Point2::new(x0, y0), Point2::new(x1, y1));
    if clipped.len() >= 2 {
        let mut line: Vec<(i32, i32)> = clipped
            .iter()
            .map(|p| c.backend_coord(&(p.x, p.y)))
            .collect();
        if clipped.len() >= 3 {
            line.push(line[0]);
        }
        root.draw(&PathElement::new(
            line.clone(),
            WHITE.mix(0.8).stroke_width(4),
        ))?;
        root.draw(&PathElement::new(line, colour::FIT.stroke_width(2)))?;
    }
    let (x, y) = mark.at;
    if finite(&mark.at) && x >= x0 && x <= x1 && y >= y0 && y <= y1 {
        optimum_marker(root, c.backend_coord(&(x, y)))?;
    }
    Ok(())
}

/// A polygon clipped to the box from `lo` to `hi` (Sutherland–Hodgman: one half-plane per
/// side). Fewer than three vertices are kept if inside the box and dropped otherwise.
fn clip_to_box(polygon: &[Point2<f64>], lo: Point2<f64>, hi: Point2<f64>) -> Vec<Point2<f64>> {
    if polygon.len() < 3 {
        let inside = |p: &&Point2<f64>| p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y;
        return polygon.iter().filter(inside).copied().collect();
    }
    // Each side as a point on it and its inward normal.
    let sides = [
        (lo, Vector2::new(1.0, 0.0)),
        (hi, Vector2::new(-1.0, 0.0)),
        (lo, Vector2::new(0.0, 1.0)),
        (hi, Vector2::new(0.0, -1.0)),
    ];
    let mut out = polygon.to_vec();
    for (on, normal) in sides {
        let depth = |p: &Point2<f64>| (p - on).dot(&normal);
        let input = std::mem::take(&mut out);
        for (i, b) in input.iter().enumerate() {
            let a = input[(i + input.len() - 1) % input.len()];
            let (da, db) = (depth(&a), depth(b));
            if (da >= 0.0) != (db >= 0.0) {
                out.push(a + (b - a) * (da / (da - db)));
            }
            if db >= 0.0 {
                out.push(*b);
            }
        }
        if out.is_empty() {
            break;
        }
    }
    out
}

/// A contour label: its text, centre and background box in pixels.
struct Label {
    text: String,
    at: (i32, i32),
    rect: ((i32, i32), (i32, i32)),
}

/// Most labels one level gets; lines shorter than [`LABEL_MIN`] pixels get none, except that
/// a level's longest line is labelled from [`LABEL_FIRST`] pixels on.
const LABELS_PER_LEVEL: usize = 3;
const LABEL_MIN: f64 = 100.0;
const LABEL_FIRST: f64 = 40.0;

/// Chooses where to label a level's lines: on the middle half of each long line, at the
/// vertex farthest from the plot's border, skipping places that would cover an earlier label.
fn place_labels(
    lines: &[Vec<(i32, i32)>],
    text: &str,
    font: f64,
    (left, top, right, bottom): (i32, i32, i32, i32),
    placed: &mut Vec<Label>,
) {
    let w = draw::text_width(text, font) / 2 + 3;
    let h = draw::line_height(font) / 2;
    // Cumulative pixel length along each line.
    let arcs: Vec<Vec<f64>> = lines
        .iter()
        .map(|l| {
            let px = |p: (i32, i32)| Point2::new(p.0 as f64, p.1 as f64);
            let mut acc = vec![0.0];
            for p in l.windows(2) {
                let d = nalgebra::distance(&px(p[0]), &px(p[1]));
                acc.push(acc[acc.len() - 1] + d);
            }
            acc
        })
        .collect();
    let mut order: Vec<usize> = (0..lines.len()).collect();
    order.sort_by(|&a, &b| arcs[b][arcs[b].len() - 1].total_cmp(&arcs[a][arcs[a].len() - 1]));
    let mut count = 0;
    for (rank, &i) in order.iter().enumerate() {
        let total = arcs[i][arcs[i].len() - 1];
        let min = if rank == 0 { LABEL_FIRST } else { LABEL_MIN };
        if count == LABELS_PER_LEVEL || total < min {
            break;
        }
        let inset = |(x, y): (i32, i32)| (x - left).min(right - x).min(y - top).min(bottom - y);
        let free = |(x, y): (i32, i32)| {
            placed.iter().all(|o| {
                let ((l, t), (r, b)) = o.rect;
                x + w + 4 < l || x - w - 4 > r || y + h + 4 < t || y - h - 4 > b
            })
        };
        let best = lines[i]
            .iter()
            .zip(&arcs[i])
            .filter(|(_, &s)| s >= total * 0.25 && s <= total * 0.75)
            .map(|(&p, _)| p)
            .filter(|&p| free(p))
            .max_by_key(|&p| inset(p));
        if let Some(at) = best {
            placed.push(Label {
                text: text.to_string(),
                at,
                rect: ((at.0 - w, at.1 - h), (at.0 + w, at.1 + h)),
            });
            count += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contour_labels_never_overlap_even_where_many_levels_crowd_together() {
        // Lines of twelve levels, a few pixels apart, all crossing the plot's middle: the
        // densest place for labels (a steep ridge in a noisy sweep).
        let bounds = (0, 0, 600, 400);
        let mut placed = Vec::new();
        for level in 0..12 {
            let y = 180 + 3 * level;
            let lines = vec![
                (0..=60).map(|k| (10 * k, y)).collect::<Vec<_>>(),
                (0..=40)
                    .map(|k| (300 + 3 * level, 10 * k))
                    .collect::<Vec<_>>(),
            ];
            place_labels(
                &lines,
                &format!("0.0{level}"),
                draw::SMALL_FONT,
                bounds,
                &mut placed,
            );
        }
        assert!(placed.len() >= 2, "some labels fit: {}", placed.len());
        for (i, a) in placed.iter().enumerate() {
            for b in &placed[i + 1..] {
                let ((al, at), (ar, ab)) = a.rect;
                let ((bl, bt), (br, bb)) = b.rect;
                let apart = ar < bl || br < al || ab < bt || bb < at;
                assert!(
                    apart,
                    "`{}` at {:?} overlaps `{}` at {:?}",
                    a.text, a.rect, b.text, b.rect
                );
            }
        }
    }

    #[test]
    fn clipping_a_square_to_a_box_keeps_the_overlap() {
        let p = |x: f64, y: f64| Point2::new(x, y);
        let square = [p(-1.0, -1.0), p(1.0, -1.0), p(1.0, 1.0), p(-1.0, 1.0)];
        let got = clip_to_box(&square, p(0.0, 0.0), p(2.0, 2.0));
        let mut corners: Vec<(f64, f64)> = got.iter().map(|q| (q.x, q.y)).collect();
        corners.sort_by(|a, b| a.partial_cmp(b).unwrap());
        corners.dedup();
        assert_eq!(corners, [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)]);
        assert!(clip_to_box(&square, p(5.0, 5.0), p(6.0, 6.0)).is_empty());
        assert_eq!(clip_to_box(&square, p(-9.0, -9.0), p(9.0, 9.0)), square);
    }

    #[test]
    fn edges_are_midpoints() {
        assert_eq!(edges(&[0.0, 1.0, 3.0]), [-0.5, 0.5, 2.0, 4.0]);
        assert_eq!(edges(&[3.0, 1.0]), [4.0, 2.0, 0.0]);
        assert_eq!(edges(&[10.0]), [9.0, 11.0]);
        assert_eq!(edges(&[0.0]), [-0.5, 0.5]);
        assert!(edges(&[]).is_empty());
    }
}
