//! Shared drawing: the canvas, the title, axes and their ranges, text handling, and the error
//! glue between plotters and [`PlotError`].
//!
//! Everything past the axes is drawn in pixel coordinates on the root area (the chart context
//! only maps data to pixels), so the legends, labels and markers of all charts follow one set
//! of rules and no element depends on plotters' clipping.

use std::fmt::Display;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{colour, PlotError, HEIGHT, WIDTH};

/// A plotters root area drawing into a string.
pub(super) type Root<'s> = DrawingArea<SVGBackend<'s>, Shift>;
/// A chart over two `f64` axes.
pub(super) type Chart<'a, 's> =
    ChartContext<'a, SVGBackend<'s>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Font sizes as plotters takes them; the SVG gets `size / 1.24` px.
pub(super) const TITLE_FONT: f64 = 24.0;
pub(super) const DESC_FONT: f64 = 18.0;
pub(super) const LABEL_FONT: f64 = 15.0;
pub(super) const SMALL_FONT: f64 = 13.0;

/// A drawing failure before it knows which chart it belongs to.
pub(super) struct DrawErr(String);

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for DrawErr {
    fn from(e: DrawingAreaErrorKind<E>) -> DrawErr {
        DrawErr(e.to_string())
    }
}

/// Renders a chart: a white canvas, `draw` on it, and the finished SVG text.
pub(super) fn render(
    title: &str,
    draw: impl FnOnce(&Root<'_>) -> Result<(), DrawErr>,
) -> Result<String, PlotError> {
    let failed = |e: DrawErr| PlotError::Drawing {
        title: title.to_string(),
        message: e.0,
    };
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| failed(e.into()))?;
        draw(&root).map_err(failed)?;
        root.present().map_err(|e| failed(e.into()))?;
    }
    Ok(buf)
}

/// An input error of the chart titled `title`.
pub(super) fn input(title: &str, message: impl Display) -> PlotError {
    PlotError::Input {
        title: title.to_string(),
        message: message.to_string(),
    }
}

/// User text made safe for one line of SVG: characters XML 1.0 does not allow become U+FFFD,
/// and line breaks and tabs become spaces (an SVG `<text>` would collapse them anyway).
/// plotters escapes `<`, `>`, `&` and quotes itself.
pub(super) fn clean(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            '\t' | '\n' | '\r' => ' ',
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => '\u{FFFD}',
            c => c,
        })
        .collect()
}

/// Estimated width in pixels of `s` at plotters font `size`: sans-serif glyphs average about
/// 0.6 em (wide fonts like DejaVu Sans), and counting characters, not bytes, keeps Greek
/// letters from doubling (plotters' own estimate counts bytes).
pub(super) fn text_width(s: &str, size: f64) -> i32 {
    (s.chars().count() as f64 * 0.6 * size / 1.24).ceil() as i32
}

/// Line height in pixels at plotters font `size`.
pub(super) fn line_height(size: f64) -> i32 {
    (size / 1.24 * 1.25).ceil() as i32
}

/// Splits `s` into lines no wider than `max_px` at `size`, breaking at spaces where it can and
/// inside words where it must. Always at least one line.
pub(super) fn wrap(s: &str, max_px: i32, size: f64) -> Vec<String> {
    let per_line = ((max_px as f64) / (0.6 * size / 1.24)).floor().max(4.0) as usize;
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in s.split(' ') {
        let mut word: Vec<char> = word.chars().collect();
        loop {
            let used = line.chars().count();
            let need = word.len() + usize::from(used > 0);
            if used + need <= per_line {
                if used > 0 {
                    line.push(' ');
                }
                line.extend(word.iter());
                break;
            }
            if used > 0 {
                lines.push(std::mem::take(&mut line));
                continue;
            }
            // A word longer than a line: cut it.
            let rest = word.split_off(per_line);
            lines.push(word.iter().collect());
            word = rest;
        }
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(line);
    }
    lines
}

/// A text style with an anchor.
pub(super) fn style(size: f64, colour: RGBColor, h: HPos, v: VPos) -> TextStyle<'static> {
    ("sans-serif", size)
        .into_font()
        .color(&colour)
        .pos(Pos::new(h, v))
}

/// Draws lines of text starting at `(x, y)` (top of the first line), one below the other.
pub(super) fn text_lines(
    root: &Root<'_>,
    lines: &[String],
    (x, y): (i32, i32),
    size: f64,
    h: HPos,
) -> Result<(), DrawErr> {
    let st = style(size, BLACK, h, VPos::Top);
    for (k, line) in lines.iter().enumerate() {
        root.draw(&Text::new(
            line.clone(),
            (x, y + k as i32 * line_height(size)),
            st.clone(),
        ))?;
    }
    Ok(())
}

/// Draws the (wrapped) title centred at the top and returns the area below it.
pub(super) fn title<'s>(root: &Root<'s>, title: &str) -> Result<Root<'s>, DrawErr> {
    let lines = wrap(&clean(title), WIDTH as i32 - 40, TITLE_FONT);
    text_lines(
        root,
        &lines,
        (WIDTH as i32 / 2, 12),
        TITLE_FONT,
        HPos::Center,
    )?;
    let used = 12 + lines.len() as i32 * line_height(TITLE_FONT) + 4;
    Ok(root
        .clone()
        .shrink((0, used), (WIDTH, HEIGHT.saturating_sub(used as u32))))
}

/// The range of an axis: the finite values padded by 5% on each side; a zero range is padded
/// around its value (±10% of it, or ±1 at zero); no values give 0 to 1. The flag says whether
/// any value was finite.
pub(super) fn span(values: impl IntoIterator<Item = f64>) -> ((f64, f64), bool) {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return ((0.0, 1.0), false);
    }
    let range = hi - lo;
    let pad = if range > 0.0 {
        range * 0.05
    } else if lo != 0.0 {
        lo.abs() * 0.1
    } else {
        1.0
    };
    let (a, b) = (lo - pad, hi + pad);
    if a < b && a.is_finite() && b.is_finite() {
        ((a, b), true)
    } else if lo < hi {
        // The padding overflows (ends near ±f64::MAX): draw the data's own range.
        ((lo, hi), true)
    } else {
        // A zero range whose padding vanished (subnormal values).
        ((lo - 1.0, hi + 1.0), true)
    }
}

/// Formats tick values of an axis spanning `range`: enough decimals to tell ticks apart,
/// trailing zeros dropped, and scientific notation for very large or small magnitudes.
pub(super) fn tick_label(v: f64, (lo, hi): (f64, f64)) -> String {
    let range = (hi - lo).abs();
    let magnitude = lo.abs().max(hi.abs());
    if v == 0.0 {
        return "0".into();
    }
    if !(1e-3..1e6).contains(&magnitude) {
        let s = format!("{v:.3e}");
        // 1.500e3 → 1.5e3
        return match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m)),
            None => s,
        };
    }
    let decimals = if range > 0.0 {
        (2.0 - range.log10().floor()).clamp(0.0, 9.0) as usize
    } else {
        3
    };
    let s = trim_zeros(&format!("{v:.decimals$}"));
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

/// Width in pixels of a left label area holding the y tick labels of `range` and the rotated
/// axis description.
pub(super) fn y_label_area(range: (f64, f64)) -> u32 {
    let (lo, hi) = range;
    let widest = [
        lo,
        hi,
        (lo + hi) / 2.0,
        lo + (hi - lo) * 0.15,
        hi - (hi - lo) * 0.15,
    ]
    .iter()
    .map(|&v| text_width(&tick_label(v, range), LABEL_FONT))
    .max()
    .unwrap_or(0);
    (widest + 14 + line_height(DESC_FONT) + 8) as u32
}

/// Builds a chart over `x` × `y` in `area` with the given label areas and draws its frame:
/// light grid, axes, tick labels and the two axis descriptions. `x_ticks: false` leaves the x
/// axis without tick labels (categorical charts label it themselves).
#[allow(clippy::too_many_arguments)]
pub(super) fn axes<'a, 's>(
    area: &'a Root<'s>,
    x: (f64, f64),
    y: (f64, f64),
    x_area: u32,
    y_area: u32,
    x_desc: &str,
    y_desc: &str,
    x_ticks: bool,
) -> Result<Chart<'a, 's>, DrawErr> {
    let mut chart = ChartBuilder::on(area)
        .margin_top(8)
        .margin_right(16)
        .margin_left(8)
        .margin_bottom(8)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    let x_fmt = |v: &f64| tick_label(*v, x);
    let y_fmt = |v: &f64| tick_label(*v, y);
    let (x_desc, y_desc) = (clean(x_desc), clean(y_desc));
    let mut mesh = chart.configure_mesh();
    mesh.light_line_style(WHITE)
        .bold_line_style(colour::GRID)
        .axis_style(BLACK)
        .label_style(("sans-serif", LABEL_FONT))
        .axis_desc_style(("sans-serif", DESC_FONT))
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt);
    if tickable(y) {
        mesh.y_labels(8);
    } else {
        mesh.y_labels(0).disable_y_mesh();
    }
    if x_ticks && tickable(x) {
        mesh.x_labels(8);
    } else {
        mesh.x_labels(0).disable_x_mesh();
    }
    mesh.draw()?;
    Ok(chart)
}

/// Whether plotters can place ticks on an axis over `range`. Its tick search never ends when
/// the width overflows, is subnormal, or is below the values' float resolution; such an axis
/// is drawn without ticks (the values are in the JSON summary all the same).
pub(super) fn tickable((lo, hi): (f64, f64)) -> bool {
    let width = hi - lo;
    let magnitude = lo.abs().max(hi.abs());
    width.is_finite() && (1e-280..=1e280).contains(&width) && width >= magnitude * 1e-12
}

/// Says "no data" in the middle of a chart's plotting area.
pub(super) fn no_data(root: &Root<'_>, chart: &Chart<'_, '_>) -> Result<(), DrawErr> {
    let (x, y) = (chart.x_range(), chart.y_range());
    let (px, py) = chart.backend_coord(&((x.start + x.end) / 2.0, (y.start + y.end) / 2.0));
    root.draw(&Text::new(
        "no data",
        (px, py),
        style(
            DESC_FONT,
            RGBColor(0x66, 0x66, 0x66),
            HPos::Center,
            VPos::Center,
        ),
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_breaks_at_spaces_and_inside_long_words() {
        let per = |n: usize| (n as f64 * 0.6 * 15.0 / 1.24).ceil() as i32;
        assert_eq!(
            wrap("alpha beta gamma", per(11), 15.0),
            ["alpha beta", "gamma"]
        );
        assert_eq!(wrap("abcdefghij", per(4), 15.0), ["abcd", "efgh", "ij"]);
        assert_eq!(wrap("", per(4), 15.0), [""]);
        assert_eq!(wrap("μμμμ ηη", per(4), 15.0), ["μμμμ", "ηη"]);
    }

    #[test]
    fn clean_replaces_what_xml_forbids() {
        assert_eq!(clean("a\u{0}b\nc\u{1b}"), "a\u{FFFD}b c\u{FFFD}");
        assert_eq!(clean("μ < η & ρ"), "μ < η & ρ");
    }

    #[test]
    fn spans_pad_and_never_collapse() {
        assert_eq!(span([1.0, 3.0]), ((0.9, 3.1), true));
        assert_eq!(span([0.0, 0.0]), ((-1.0, 1.0), true));
        assert_eq!(span([5.0]), ((4.5, 5.5), true));
        assert_eq!(span([-5.0]), ((-5.5, -4.5), true));
        assert_eq!(span([f64::NAN, f64::INFINITY]), ((0.0, 1.0), false));
        assert_eq!(span([-f64::MAX, f64::MAX]), ((-f64::MAX, f64::MAX), true));
    }

    #[test]
    fn axes_too_wide_or_too_narrow_for_ticks_are_recognised() {
        assert!(tickable((0.0, 1.0)));
        assert!(tickable((-1e9, 1e9)));
        assert!(!tickable((-f64::MAX, f64::MAX)));
        assert!(!tickable((0.0, 5e-324)));
        assert!(!tickable((1e300, 1e300 * (1.0 + 1e-15))));
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(0.30000000000000004, (0.0, 1.0)), "0.3");
        assert_eq!(tick_label(-0.0001, (-1.0, 1.0)), "0");
        assert_eq!(tick_label(250.0, (0.0, 1000.0)), "250");
        assert_eq!(tick_label(1.5e7, (0.0, 2e7)), "1.5e7");
        assert_eq!(tick_label(2.5e-5, (0.0, 1e-4)), "2.5e-5");
    }
}
