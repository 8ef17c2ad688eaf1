//! Experiment plots: line charts with 95% bands, bar charts with interval whiskers, box plots
//! and heat maps with labelled contours, each rendered to an SVG string; a fitted optimum
//! (`experiment::fit`) can be drawn on line charts and heat maps.
//!
//! This module owns the chart data types and their rendering, and nothing else: no files, no
//! statistics beyond the box-plot quantiles and the contour lines drawn. Every chart is a
//! plain `Serialize` struct, so a caller can put exactly the numbers and text that a picture
//! shows into its JSON summary ("nothing is only in a picture"), and a pure function renders
//! it: same data, same bytes.
//!
//! Conventions shared by all charts:
//! - The canvas is [`WIDTH`] × [`HEIGHT`] pixels; text is plain `<text font-family="sans-serif">`
//!   (plotters' SVG backend, no system fonts needed). User text is escaped for XML, and
//!   characters XML 1.0 forbids (control characters) become U+FFFD, so any string renders.
//! - Missing or non-finite numbers are skipped, never drawn and never an error: a point without
//!   a finite mean, a bar or box without finite statistics, a heat-map cell that is `None`. A
//!   missing interval end (`lo` or `hi`) falls back to the mean. What was skipped is said in
//!   the picture (legend text, "no value" labels, a hatched legend swatch).
//! - An axis whose data have zero range is padded around the value; an axis without data
//!   shows 0 to 1 and the plot says "no data".
//! - Legends: line charts list every series (also a single one); heat maps have a colour bar
//!   titled with `z_label`; for bar and box charts the category labels under the x axis are the
//!   legend, since each bar or box is its own category and a separate key would only repeat
//!   them.
//! - Errors ([`PlotError`]) are for data that cannot mean anything: a heat map whose values do
//!   not match its axes, non-monotone heat-map axes, unordered box statistics, or a grid too
//!   large to draw.

mod colour;
mod contour;
mod draw;
mod heat;
mod line;
mod stats_charts;

use serde::{Deserialize, Serialize};

pub use contour::{contours, nice_levels};
pub use heat::heat_svg;
pub use line::line_svg;
pub use stats_charts::{bar_svg, box_svg};

use crate::experiment::stats::Summary;

/// Canvas width in pixels.
pub(crate) const WIDTH: u32 = 800;
/// Canvas height in pixels.
pub(crate) const HEIGHT: u32 = 560;
/// The largest heat map drawn, in cells (256 × 256); each cell is one SVG element of about
/// 90 bytes.
pub(crate) const MAX_HEAT_CELLS: usize = 65_536;
/// How many levels [`HeatMap::new`] asks [`nice_levels`] for.
pub(crate) const HEAT_LEVELS: usize = 7;

/// Why a chart could not be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// The data cannot be drawn as given; the message says which part and why.
    #[error("chart \"{title}\": {message}")]
    Input { title: String, message: String },
    /// The drawing backend failed (not expected when drawing into a string).
    #[error("drawing chart \"{title}\" failed: {message}")]
    Drawing { title: String, message: String },
}

/// One point of a line: a mean and its 95% interval at `x`.
///
/// `mean: None` (or a non-finite value) skips the point and breaks the line there; a missing
/// `lo` or `hi` falls back to the mean.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Band {
    pub x: f64,
    pub mean: Option<f64>,
    pub lo: Option<f64>,
    pub hi: Option<f64>,
}

impl Band {
    /// A point with its interval.
    pub fn new(x: f64, mean: f64, lo: f64, hi: f64) -> Band {
        Band {
            x,
            mean: Some(mean),
            lo: Some(lo),
            hi: Some(hi),
        }
    }

    /// The mean and 95% interval of a [`Summary`] at `x`.
    pub(crate) fn from_summary(x: f64, summary: &Summary) -> Band {
        Band {
            x,
            mean: summary.mean,
            lo: summary.ci95.map(|c| c.0),
            hi: summary.ci95.map(|c| c.1),
        }
    }
}

/// A named line of points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    pub name: String,
    pub points: Vec<Band>,
}

/// Lines with shaded 95% bands, one per series; points are drawn in increasing `x`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// A fitted quadratic drawn over the series, if the caller fitted one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit: Option<CurveFit>,
}

/// A fitted curve on a line chart: the curve itself (a dark line), a vertical line at its
/// optimum and a grey span over the optimum's confidence interval, with a legend entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveFit {
    /// The legend text, e.g. `quadratic fit, maximum at 0.41 (95%: 0.32–0.50)`.
    pub label: String,
    /// The curve sampled across the x range, in increasing x.
    pub curve: Vec<(f64, f64)>,
    /// Where the optimum is, if the curve has one.
    pub optimum: Option<f64>,
    /// Its confidence interval, if bounded.
    pub interval: Option<(f64, f64)>,
}

/// A fitted optimum on a heat map: a marker at `at` and the outline of its confidence region
/// (a polygon in data coordinates; empty when the region is unbounded), with a legend entry.
/// Both are clipped to the plot; the legend (above the colour bar) says when the marker lies
/// off the plot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OptimumMark {
    pub label: String,
    pub at: (f64, f64),
    pub region: Vec<(f64, f64)>,
}

/// One bar: a mean and its 95% interval. Skipped (labelled "no value") when the mean is
/// missing or not finite.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bar {
    pub label: String,
    pub mean: Option<f64>,
    pub lo: Option<f64>,
    pub hi: Option<f64>,
}

impl Bar {
    /// The mean and 95% interval of a [`Summary`].
    pub(crate) fn from_summary(label: impl Into<String>, summary: &Summary) -> Bar {
        Bar {
            label: label.into(),
            mean: summary.mean,
            lo: summary.ci95.map(|c| c.0),
            hi: summary.ci95.map(|c| c.1),
        }
    }
}

/// Bars from zero to each mean, with whiskers over the interval, in the given order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BarChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub bars: Vec<Bar>,
}

/// The five-number summary of a sample, drawn as a box from `q1` to `q3` with a line at the
/// median and whiskers to the minimum and maximum (no outlier rule: whiskers span all data).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoxStats {
    pub label: String,
    /// Number of finite values summarised.
    pub n: usize,
    pub min: f64,
    pub q1: f64,
    pub median: f64,
    pub q3: f64,
    pub max: f64,
}

impl BoxStats {
    /// Summarises the finite values of a sample (others are ignored); `None` when there are
    /// none.
    ///
    /// Quantiles are "type 7" (Hyndman & Fan 1996; the default of R, NumPy and Excel's
    /// `QUARTILE.INC`): with the n sorted values x₀ ≤ … ≤ xₙ₋₁, the p-quantile is
    /// x_⌊h⌋ + (h − ⌊h⌋)(x_⌊h⌋₊₁ − x_⌊h⌋) with h = (n − 1)p. So the median of an even sample is
    /// the mean of its two middle values, and q1 of `[1, 2, 3, 4]` is 1.75.
    ///
    /// ```
    /// use hgsim::report::plot::BoxStats;
    ///
    /// let b = BoxStats::from_values("a", &[4.0, 1.0, 3.0, 2.0, f64::NAN]).unwrap();
    /// assert_eq!((b.n, b.min, b.q1, b.median, b.q3, b.max), (4, 1.0, 1.75, 2.5, 3.25, 4.0));
    /// ```
    pub fn from_values(label: impl Into<String>, values: &[f64]) -> Option<BoxStats> {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let q = |p: f64| {
            let h = (v.len() - 1) as f64 * p;
            let i = h.floor() as usize;
            match v.get(i + 1) {
                Some(&next) => v[i] + (h - i as f64) * (next - v[i]),
                None => v[i],
            }
        };
        Some(BoxStats {
            label: label.into(),
            n: v.len(),
            min: v[0],
            q1: q(0.25),
            median: q(0.5),
            q3: q(0.75),
            max: v[v.len() - 1],
        })
    }
}

/// Box plots side by side, in the given order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoxChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub boxes: Vec<BoxStats>,
}

/// The contour line of a field at one level, as segments in data coordinates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Contour {
    pub level: f64,
    pub segments: Vec<[(f64, f64); 2]>,
}

/// A field over a grid of sweep points, drawn as coloured cells centred on the points, with
/// labelled contour lines and a colour bar.
///
/// `values[iy][ix]` is the value at `(xs[ix], ys[iy])`; `None` marks a point that was skipped
/// (drawn hatched grey). `xs` and `ys` must be finite and strictly monotone (either direction).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeatMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// Title of the colour bar: what the colour means, with its unit.
    pub z_label: String,
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    pub values: Vec<Vec<Option<f64>>>,
    /// The contour lines drawn; [`HeatMap::new`] computes them at [`nice_levels`] of the data.
    pub contours: Vec<Contour>,
    /// A fitted optimum to mark, if the caller fitted one ([`HeatMap::new`] leaves it out).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimum: Option<OptimumMark>,
}

impl HeatMap {
    /// A heat map with contours at up to [`HEAT_LEVELS`] round levels inside the range of the
    /// finite values.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        z_label: impl Into<String>,
        xs: Vec<f64>,
        ys: Vec<f64>,
        values: Vec<Vec<Option<f64>>>,
    ) -> HeatMap {
        let (lo, hi) = values
            .iter()
            .flatten()
            .flatten()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        let levels = nice_levels(lo, hi, HEAT_LEVELS);
        let contours = contours(&xs, &ys, &values, &levels);
        HeatMap {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            z_label: z_label.into(),
            xs,
            ys,
            values,
            contours,
            optimum: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_by_hand() {
        // n = 5: h = 4p, so q1 = x1, median = x2, q3 = x3 exactly.
        let b = BoxStats::from_values("odd", &[10.0, -2.0, 7.0, 3.0, 5.0]).unwrap();
        assert_eq!(
            (b.min, b.q1, b.median, b.q3, b.max),
            (-2.0, 3.0, 5.0, 7.0, 10.0)
        );
        // n = 6: h(0.25) = 1.25 → 2 + 0.25·(3 − 2); h(0.5) = 2.5; h(0.75) = 3.75.
        let b = BoxStats::from_values("even", &[1.0, 2.0, 3.0, 5.0, 8.0, 13.0]).unwrap();
        assert_eq!((b.q1, b.median, b.q3), (2.25, 4.0, 7.25));
        let one = BoxStats::from_values("one", &[4.5]).unwrap();
        assert_eq!(
            (one.min, one.q1, one.median, one.q3, one.max),
            (4.5, 4.5, 4.5, 4.5, 4.5)
        );
        assert!(BoxStats::from_values("none", &[f64::NAN, f64::INFINITY]).is_none());
        assert!(BoxStats::from_values("empty", &[]).is_none());
    }

    #[test]
    fn bands_from_summaries() {
        let s = Summary::of(&[1.0, 2.0, 3.0]).unwrap();
        let b = Band::from_summary(0.5, &s);
        assert_eq!(b.mean, Some(2.0));
        assert!(b.lo.unwrap() < 2.0 && b.hi.unwrap() > 2.0);
        let empty = Summary::of::<f64>(&[]).unwrap();
        assert_eq!(Bar::from_summary("e", &empty).mean, None);
    }

    #[test]
    fn heat_map_new_finds_levels_inside_the_data() {
        let xs = vec![0.0, 1.0, 2.0];
        let ys = vec![0.0, 1.0];
        let values = vec![
            vec![Some(0.0), Some(5.0), Some(10.0)],
            vec![Some(0.0), None, Some(10.0)],
        ];
        let h = HeatMap::new("t", "x", "y", "z", xs, ys, values);
        assert!(!h.contours.is_empty());
        assert!(h.contours.iter().all(|c| c.level > 0.0 && c.level < 10.0));
    }
}
