//! Line charts: per series a mean line, a shaded band over its 95% interval and a marker at
//! every point, with a legend of the series to the right of the plot. A fitted curve
//! (`LineChart::fit`) is a dark line over the series, a vertical line at its optimum and a grey
//! span over the optimum's interval, with its own entry under the legend.

use plotters::prelude::*;
use plotters::style::text_anchor::HPos;

use super::draw::{self, DrawErr, Root};
use super::{colour, CurveFit, LineChart, PlotError, Series};

/// Space between the legend swatch's left edge and its text.
const SWATCH: i32 = 34;

/// A drawable point: x, mean, lo, hi, all finite.
type Point = (f64, f64, f64, f64);

/// The finite points of a series sorted by x (stable, so equal x keep their order), and how
/// many were skipped.
fn points(series: &Series) -> (Vec<Point>, usize) {
    let mut out: Vec<Point> = series
        .points
        .iter()
        .filter_map(|b| {
            let mean = b.mean.filter(|m| m.is_finite())?;
            if !b.x.is_finite() {
                return None;
            }
            let end = |v: Option<f64>| v.filter(|v| v.is_finite()).unwrap_or(mean);
            let (lo, hi) = (end(b.lo), end(b.hi));
            Some((b.x, mean, lo.min(hi), lo.max(hi)))
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    let skipped = series.points.len() - out.len();
    (out, skipped)
}

/// Legend text of a series: its name, and what of it is not drawn.
fn legend_name(series: &Series, drawn: usize, skipped: usize) -> String {
    let name = draw::clean(&series.name);
    if drawn == 0 {
        format!("{name} (no data)")
    } else if skipped > 0 {
        format!("{name} ({skipped} of {} points skipped)", drawn + skipped)
    } else {
        name
    }
}

/// The marker of series `i` at a pixel: circles for the first seven series, then squares,
/// then triangles, since colours repeat after seven.
fn marker(root: &Root<'_>, i: usize, (x, y): (i32, i32), c: RGBColor) -> Result<(), DrawErr> {
    match (i / colour::SERIES_COLOURS) % 3 {
        0 => root.draw(&Circle::new((x, y), 3, c.filled()))?,
        1 => root.draw(&Rectangle::new(
            [(x - 3, y - 3), (x + 3, y + 3)],
            c.filled(),
        ))?,
        _ => root.draw(&Polygon::new(
            vec![(x, y - 4), (x + 4, y + 3), (x - 4, y + 3)],
            c.filled(),
        ))?,
    }
    Ok(())
}

/// Renders a line chart to SVG.
///
/// Points without a finite x or mean are skipped and break the line (the legend counts them);
/// a missing interval end falls back to the mean; a run of a single point gets a whisker
/// instead of a band. The legend lists every series, in order, also when there is only one.
///
/// ```
/// use hgsim::report::plot::{line_svg, Band, LineChart, Series};
///
/// let chart = LineChart {
///     title: "η_t against μ".into(),
///     x_label: "coordination factor μ".into(),
///     y_label: "η_t (tasks per weighted distance)".into(),
///     series: vec![Series {
///         name: "EG".into(),
///         points: vec![Band::new(0.0, 1.0, 0.8, 1.2), Band::new(1.0, 2.0, 1.7, 2.3)],
///     }],
///     fit: None,
/// };
/// let svg = line_svg(&chart).unwrap();
/// assert!(svg.contains("coordination factor μ"));
/// ```
pub fn line_svg(chart: &LineChart) -> Result<String, PlotError> {
    let data: Vec<(Vec<Point>, usize)> = chart.series.iter().map(points).collect();
    draw::render(&chart.title, |root| {
        let body = draw::title(root, &chart.title)?;
        let (bw, _) = body.dim_in_pixel();
        let names: Vec<String> = chart
            .series
            .iter()
            .zip(&data)
            .map(|(s, (p, skipped))| legend_name(s, p.len(), *skipped))
            .collect();
        let widest = names
            .iter()
            .map(|n| draw::text_width(n, draw::LABEL_FONT))
            .max()
            .unwrap_or(0);
        let legend_w = (widest + SWATCH + 16).clamp(120, 250);
        let (plot, legend_area) = body.split_horizontally(bw as i32 - legend_w);

        let (x, any_x) = draw::span(data.iter().flat_map(|(p, _)| p.iter().map(|q| q.0)));
        let curve = chart.fit.iter().flat_map(|f| f.curve.iter().map(|p| p.1));
        let (y, _) = draw::span(
            data.iter()
                .flat_map(|(p, _)| p.iter().flat_map(|q| [q.1, q.2, q.3]))
                .chain(curve),
        );
        let x_area =
            (draw::line_height(draw::LABEL_FONT) + draw::line_height(draw::DESC_FONT) + 22) as u32;
        let c = draw::axes(
            &plot,
            x,
            y,
            x_area,
            draw::y_label_area(y),
            &chart.x_label,
            &chart.y_label,
            true,
        )?;
        if !any_x {
            draw::no_data(root, &c)?;
        }

        let px = |x: f64, y: f64| c.backend_coord(&(x, y));
        if let Some(fit) = &chart.fit {
            fit_span(root, &c, fit, x)?;
        }
        for (i, (pts, _)) in data.iter().enumerate() {
            let col = colour::series(i);
            // Runs of consecutive drawable points: a skipped point breaks the line.
            for run in runs(&chart.series[i], pts) {
                if run.len() == 1 {
                    let (x, _, lo, hi) = run[0];
                    let (a, b) = (px(x, lo), px(x, hi));
                    root.draw(&PathElement::new(vec![a, b], col.mix(0.6).stroke_width(2)))?;
                    continue;
                }
                let band: Vec<(i32, i32)> = run
                    .iter()
                    .map(|p| px(p.0, p.3))
                    .chain(run.iter().rev().map(|p| px(p.0, p.2)))
                    .collect();
                root.draw(&Polygon::new(band, col.mix(0.18).filled()))?;
                let line: Vec<(i32, i32)> = run.iter().map(|p| px(p.0, p.1)).collect();
                root.draw(&PathElement::new(line, col.stroke_width(2)))?;
            }
            for p in pts {
                marker(root, i, px(p.0, p.1), col)?;
            }
        }

        if let Some(fit) = &chart.fit {
            fit_curve(root, &c, fit, x)?;
            fit_legend(root, &legend_area, legend_w, fit)?;
        }
        legend(root, &legend_area, legend_w, &names)?;
        Ok(())
    })
}

/// The grey span over the optimum's interval, clipped to the x range, behind the series.
fn fit_span(
    root: &Root<'_>,
    c: &draw::Chart<'_, '_>,
    fit: &CurveFit,
    (x0, x1): (f64, f64),
) -> Result<(), DrawErr> {
    let Some((lo, hi)) = fit.interval.filter(|(a, b)| a.is_finite() && b.is_finite()) else {
        return Ok(());
    };
    let (lo, hi) = (lo.min(hi).max(x0), hi.max(lo).min(x1));
    if lo > hi {
        return Ok(());
    }
    let (_, py) = c.plotting_area().get_pixel_range();
    let (a, b) = (c.backend_coord(&(lo, 0.0)).0, c.backend_coord(&(hi, 0.0)).0);
    root.draw(&Rectangle::new(
        [(a.min(b), py.start), (a.max(b).max(a.min(b) + 1), py.end)],
        colour::FIT_CURVE.mix(0.12).filled(),
    ))?;
    Ok(())
}

/// The fitted curve and a vertical line at its optimum if that lies in the x range.
fn fit_curve(
    root: &Root<'_>,
    c: &draw::Chart<'_, '_>,
    fit: &CurveFit,
    (x0, x1): (f64, f64),
) -> Result<(), DrawErr> {
    let line: Vec<(i32, i32)> = fit
        .curve
        .iter()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .map(|p| c.backend_coord(p))
        .collect();
    if line.len() >= 2 {
        root.draw(&PathElement::new(line, colour::FIT_CURVE.stroke_width(1)))?;
    }
    if let Some(x) = fit
        .optimum
        .filter(|x| x.is_finite() && *x >= x0 && *x <= x1)
    {
        let (_, py) = c.plotting_area().get_pixel_range();
        let px = c.backend_coord(&(x, 0.0)).0;
        root.draw(&PathElement::new(
            vec![(px, py.start), (px, py.end)],
            colour::FIT.stroke_width(2),
        ))?;
    }
    Ok(())
}

/// The fit's legend entry at the bottom of the legend area: a swatch of the curve, the
/// optimum's line and its span, and the fit's label.
fn fit_legend(root: &Root<'_>, area: &Root<'_>, width: i32, fit: &CurveFit) -> Result<(), DrawErr> {
    let (lx, ly) = area.get_base_pixel();
    let (_, ah) = area.dim_in_pixel();
    let lines = draw::wrap(
        &draw::clean(&fit.label),
        width - SWATCH - 8,
        draw::SMALL_FONT,
    );
    let lh = draw::line_height(draw::SMALL_FONT);
    let y = ly + ah as i32 - 60 - lines.len() as i32 * lh;
    root.draw(&Rectangle::new(
        [(lx + 10, y - 2), (lx + 22, y + 14)],
        colour::FIT_CURVE.mix(0.12).filled(),
    ))?;
    root.draw(&PathElement::new(
        vec![(lx + 4, y + 10), (lx + 28, y + 2)],
        colour::FIT_CURVE.stroke_width(1),
    ))?;
    root.draw(&PathElement::new(
        vec![(lx + 16, y - 2), (lx + 16, y + 14)],
        colour::FIT.stroke_width(2),
    ))?;
    draw::text_lines(root, &lines, (lx + SWATCH, y), draw::SMALL_FONT, HPos::Left)
}

/// Draws the legend top-aligned with the plot: per series a swatch (band, line, marker) and
/// its name. Names are wrapped when everything fits; otherwise each takes one smaller line,
/// cut with "…"; if even that overflows, the last line says how many series are not listed
/// (the chart's data, and so the JSON summary, still has them all).
fn legend(root: &Root<'_>, area: &Root<'_>, width: i32, names: &[String]) -> Result<(), DrawErr> {
    let (lx, ly) = area.get_base_pixel();
    let (_, ah) = area.dim_in_pixel();
    let avail = ah as i32 - 24;
    let text_w = width - SWATCH - 8;
    let wrapped: Vec<Vec<String>> = names
        .iter()
        .map(|n| draw::wrap(n, text_w, draw::LABEL_FONT))
        .collect();
    let lh = draw::line_height(draw::LABEL_FONT);
    let full: i32 = wrapped.iter().map(|l| l.len() as i32 * lh + 8).sum();
    let (font, rows, shown): (f64, Vec<Vec<String>>, usize) = if full <= avail {
        (draw::LABEL_FONT, wrapped, names.len())
    } else {
        let row = draw::line_height(draw::SMALL_FONT) + 8;
        let fit = (avail / row).max(1) as usize;
        let shown = if names.len() <= fit {
            names.len()
        } else {
            fit - 1
        };
        let rows = names[..shown]
            .iter()
            .map(|n| {
                let mut lines = draw::wrap(n, text_w, draw::SMALL_FONT);
                if lines.len() > 1 {
                    let mut first = lines[0].clone();
                    first.pop();
                    first.push('…');
                    lines = vec![first];
                }
                lines
            })
            .collect();
        (draw::SMALL_FONT, rows, shown)
    };
    let lh = draw::line_height(font);
    let mut y = ly + 16;
    for (i, lines) in rows.iter().enumerate() {
        let col = colour::series(i);
        let cy = y + lh / 2;
        root.draw(&Rectangle::new(
            [(lx + 4, cy - 6), (lx + 28, cy + 6)],
            col.mix(0.18).filled(),
        ))?;
        root.draw(&PathElement::new(
            vec![(lx + 4, cy), (lx + 28, cy)],
            col.stroke_width(2),
        ))?;
        marker(root, i, (lx + 16, cy), col)?;
        draw::text_lines(root, lines, (lx + SWATCH, y), font, HPos::Left)?;
        y += lines.len() as i32 * lh + 8;
    }
    if shown < names.len() {
        let more = format!("… and {} more series", names.len() - shown);
        draw::text_lines(root, &[more], (lx + 4, y), font, HPos::Left)?;
    }
    Ok(())
}

/// Splits a series' drawable points (sorted by x) into runs that no skipped point separates.
fn runs(series: &Series, pts: &[Point]) -> Vec<Vec<Point>> {
    // The xs of skipped points with a finite x: a drawn segment crossing one is broken.
    let gaps: Vec<f64> = series
        .points
        .iter()
        .filter(|b| b.x.is_finite() && !b.mean.is_some_and(|m| m.is_finite()))
        .map(|b| b.x)
        .collect();
    let mut out: Vec<Vec<Point>> = Vec::new();
    for &p in pts {
        let broken = match out.last().and_then(|r| r.last()) {
            Some(prev) => gaps.iter().any(|&g| g >= prev.0 && g <= p.0),
            None => true,
        };
        if broken {
            out.push(vec![p]);
        } else if let Some(run) = out.last_mut() {
            run.push(p);
        }
    }
    out
}
