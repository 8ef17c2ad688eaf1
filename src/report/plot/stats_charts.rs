//! Categorical charts: bars with interval whiskers and box plots, one category per slot.
//!
//! The category labels, wrapped to their slot (at most four lines), stand under the x axis and
//! are the legend (each bar or box is its own category; a separate key would repeat them). A
//! category without a value keeps its slot and says "no value".

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::draw::{self, DrawErr, Root};
use super::{colour, BarChart, BoxChart, BoxStats, PlotError};

/// Half the width of a bar or box, in slots.
const HALF: f64 = 0.32;
/// Most lines a category label takes under the axis; a longer label ends in "…" (the chart's
/// data keep it whole).
const MAX_LABEL_LINES: usize = 4;
/// Half the width of a whisker cap, in slots.
const CAP: f64 = 0.12;

/// The frame of a categorical chart: title, axes over `n` slots and `y`, and the wrapped
/// category labels under the x axis. Calls `body` with the chart to draw the categories.
fn categorical(
    root: &Root<'_>,
    (title, x_desc, y_desc): (&str, &str, &str),
    labels: &[String],
    y: (f64, f64),
    any: bool,
    body: impl FnOnce(&draw::Chart<'_, '_>) -> Result<(), DrawErr>,
) -> Result<(), DrawErr> {
    let area = draw::title(root, title)?;
    let (aw, _) = area.dim_in_pixel();
    let y_area = draw::y_label_area(y);
    let n = labels.len().max(1);
    // The plot's width is the area's less the y label area and the margins (see draw::axes).
    let slot = ((aw as i32 - y_area as i32 - 24) / n as i32).max(8);
    let wrapped: Vec<Vec<String>> = labels
        .iter()
        .map(|l| {
            let mut lines = draw::wrap(&draw::clean(l), slot - 6, draw::LABEL_FONT);
            if lines.len() > MAX_LABEL_LINES {
                lines.truncate(MAX_LABEL_LINES);
                let last = &mut lines[MAX_LABEL_LINES - 1];
                last.pop();
                last.push('…');
            }
            lines
        })
        .collect();
    let rows = wrapped.iter().map(Vec::len).max().unwrap_or(1) as i32;
    let lh = draw::line_height(draw::LABEL_FONT);
    let x_area = (10 + rows * lh + draw::line_height(draw::DESC_FONT) + 12) as u32;
    let x = (-0.5, n as f64 - 0.5);
    let c = draw::axes(&area, x, y, x_area, y_area, x_desc, y_desc, false)?;
    for (i, lines) in wrapped.iter().enumerate() {
        let (px, py) = c.backend_coord(&(i as f64, y.0));
        draw::text_lines(root, lines, (px, py + 8), draw::LABEL_FONT, HPos::Center)?;
    }
    if !any {
        draw::no_data(root, &c)?;
    }
    body(&c)
}

/// Says "no value" at the bottom of slot `i`.
fn no_value(root: &Root<'_>, c: &draw::Chart<'_, '_>, i: usize) -> Result<(), DrawErr> {
    let y = c.y_range();
    let (px, py) = c.backend_coord(&(i as f64, y.start));
    root.draw(&Text::new(
        "no value",
        (px, py - 6),
        draw::style(
            draw::SMALL_FONT,
            RGBColor(0x66, 0x66, 0x66),
            HPos::Center,
            VPos::Bottom,
        ),
    ))?;
    Ok(())
}

/// A vertical whisker from `lo` to `hi` at slot `i` with caps at both ends.
fn whisker(
    root: &Root<'_>,
    c: &draw::Chart<'_, '_>,
    i: f64,
    lo: f64,
    hi: f64,
) -> Result<(), DrawErr> {
    let st = BLACK.stroke_width(2);
    root.draw(&PathElement::new(
        vec![c.backend_coord(&(i, lo)), c.backend_coord(&(i, hi))],
        st,
    ))?;
    for v in [lo, hi] {
        root.draw(&PathElement::new(
            vec![
                c.backend_coord(&(i - CAP, v)),
                c.backend_coord(&(i + CAP, v)),
            ],
            st,
        ))?;
    }
    Ok(())
}

/// Renders a bar chart to SVG: a bar from zero to each mean (so the y axis always shows 0) and
/// a whisker over its interval; a missing interval end falls back to the mean.
///
/// ```
/// use hgsim::report::plot::{bar_svg, Bar, BarChart};
///
/// let chart = BarChart {
///     title: "η_t by strategy".into(),
///     x_label: "strategy".into(),
///     y_label: "η_t".into(),
///     bars: vec![Bar { label: "EG".into(), mean: Some(1.5), lo: Some(1.2), hi: Some(1.8) }],
/// };
/// assert!(bar_svg(&chart).unwrap().contains("EG"));
/// ```
pub fn bar_svg(chart: &BarChart) -> Result<String, PlotError> {
    // (mean, lo, hi) of each drawable bar.
    let bars: Vec<Option<(f64, f64, f64)>> = chart
        .bars
        .iter()
        .map(|b| {
            let mean = b.mean.filter(|m| m.is_finite())?;
            let end = |v: Option<f64>| v.filter(|v| v.is_finite()).unwrap_or(mean);
            let (lo, hi) = (end(b.lo), end(b.hi));
            Some((mean, lo.min(hi), lo.max(hi)))
        })
        .collect();
    let labels: Vec<String> = chart.bars.iter().map(|b| b.label.clone()).collect();
    let (y, any) = draw::span(
        bars.iter()
            .flatten()
            .flat_map(|&(m, lo, hi)| [m, lo, hi])
            .chain(std::iter::once(0.0)),
    );
    let any = any && bars.iter().any(Option::is_some);
    draw::render(&chart.title, |root| {
        categorical(
            root,
            (&chart.title, &chart.x_label, &chart.y_label),
            &labels,
            y,
            any,
            |c| {
                for (i, bar) in bars.iter().enumerate() {
                    let Some((mean, lo, hi)) = *bar else {
                        no_value(root, c, i)?;
                        continue;
                    };
                    let x = i as f64;
                    let a = c.backend_coord(&(x - HALF, 0.0));
                    let b = c.backend_coord(&(x + HALF, mean));
                    let (top, bottom) = (a.1.min(b.1), a.1.max(b.1));
                    root.draw(&Rectangle::new(
                        [(a.0, top), (b.0, bottom.max(top + 1))],
                        colour::BAR.filled(),
                    ))?;
                    if hi > lo {
                        whisker(root, c, x, lo, hi)?;
                    }
                }
                // The zero line the bars stand on.
                let x = c.x_range();
                root.draw(&PathElement::new(
                    vec![
                        c.backend_coord(&(x.start, 0.0)),
                        c.backend_coord(&(x.end, 0.0)),
                    ],
                    BLACK.stroke_width(1),
                ))?;
                Ok(())
            },
        )
    })
}

/// Renders box plots to SVG: a box from q1 to q3 with a line at the median, whiskers to the
/// minimum and maximum. A box with a non-finite statistic is skipped ("no value"); one whose
/// statistics are out of order (min ≤ q1 ≤ median ≤ q3 ≤ max fails) is an error.
pub fn box_svg(chart: &BoxChart) -> Result<String, PlotError> {
    let finite = |b: &BoxStats| {
        [b.min, b.q1, b.median, b.q3, b.max]
            .iter()
            .all(|v| v.is_finite())
    };
    for b in chart.boxes.iter().filter(|b| finite(b)) {
        if !(b.min <= b.q1 && b.q1 <= b.median && b.median <= b.q3 && b.q3 <= b.max) {
            return Err(draw::input(
                &chart.title,
                format_args!(
                    "box \"{}\" is not ordered: min {} ≤ q1 {} ≤ median {} ≤ q3 {} ≤ max {} fails",
                    b.label, b.min, b.q1, b.median, b.q3, b.max
                ),
            ));
        }
    }
    let labels: Vec<String> = chart.boxes.iter().map(|b| b.label.clone()).collect();
    let (y, any) = draw::span(
        chart
            .boxes
            .iter()
            .filter(|b| finite(b))
            .flat_map(|b| [b.min, b.max]),
    );
    draw::render(&chart.title, |root| {
        categorical(
            root,
            (&chart.title, &chart.x_label, &chart.y_label),
            &labels,
            y,
            any,
            |c| {
                for (i, b) in chart.boxes.iter().enumerate() {
                    if !finite(b) {
                        no_value(root, c, i)?;
                        continue;
                    }
                    let x = i as f64;
                    // Whiskers first, so the box covers their inner ends.
                    for (from, to) in [(b.q3, b.max), (b.q1, b.min)] {
                        root.draw(&PathElement::new(
                            vec![c.backend_coord(&(x, from)), c.backend_coord(&(x, to))],
                            BLACK.stroke_width(1),
                        ))?;
                        root.draw(&PathElement::new(
                            vec![
                                c.backend_coord(&(x - CAP, to)),
                                c.backend_coord(&(x + CAP, to)),
                            ],
                            BLACK.stroke_width(2),
                        ))?;
                    }
                    let a = c.backend_coord(&(x - HALF, b.q1));
                    let z = c.backend_coord(&(x + HALF, b.q3));
                    let (top, bottom) = (a.1.min(z.1), a.1.max(z.1).max(a.1.min(z.1) + 1));
                    root.draw(&Rectangle::new(
                        [(a.0, top), (z.0, bottom)],
                        colour::BAR.mix(0.35).filled(),
                    ))?;
                    root.draw(&Rectangle::new(
                        [(a.0, top), (z.0, bottom)],
                        colour::BAR.stroke_width(2),
                    ))?;
                    root.draw(&PathElement::new(
                        vec![
                            c.backend_coord(&(x - HALF, b.median)),
                            c.backend_coord(&(x + HALF, b.median)),
                        ],
                        BLACK.stroke_width(3),
                    ))?;
                }
                Ok(())
            },
        )
    })
}
