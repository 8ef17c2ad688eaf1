//! Colours of the plots: viridis for heat maps (colorous has the exact map, which reads in
//! greyscale print and for colour-blind readers) and a qualitative palette for series.

use plotters::style::RGBColor;

/// Viridis at `t` in `[0, 1]`; values outside (or NaN) are clamped to the ends.
pub(crate) fn viridis(t: f64) -> RGBColor {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let c = colorous::VIRIDIS.eval_continuous(t);
    RGBColor(c.r, c.g, c.b)
}

/// Okabe–Ito's colour-blind-safe palette without its yellow, which vanishes on white paper.
const SERIES: [RGBColor; 7] = [
    RGBColor(0x00, 0x72, 0xB2),
    RGBColor(0xD5, 0x5E, 0x00),
    RGBColor(0x00, 0x9E, 0x73),
    RGBColor(0xCC, 0x79, 0xA7),
    RGBColor(0xE6, 0x9F, 0x00),
    RGBColor(0x56, 0xB4, 0xE9),
    RGBColor(0x00, 0x00, 0x00),
];

/// The colour of series `i`; colours repeat after seven series (markers then change shape).
pub(crate) fn series(i: usize) -> RGBColor {
    SERIES[i % SERIES.len()]
}

/// Number of distinct series colours.
pub(crate) const SERIES_COLOURS: usize = SERIES.len();

/// Fill of bars and boxes (the first series colour).
pub(crate) const BAR: RGBColor = SERIES[0];
/// Cells of a heat map that have no value.
pub(crate) const SKIPPED: RGBColor = RGBColor(0xDD, 0xDD, 0xDD);
/// The hatch drawn across skipped cells.
pub(crate) const HATCH: RGBColor = RGBColor(0x88, 0x88, 0x88);
/// Grid lines and frames.
pub(crate) const GRID: RGBColor = RGBColor(0xE4, 0xE4, 0xE4);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_ends_and_monotone_lightness() {
        assert_eq!(viridis(0.0), RGBColor(0x44, 0x01, 0x54));
        assert_eq!(viridis(1.0), RGBColor(0xFD, 0xE7, 0x25));
        assert_eq!(viridis(-3.0), viridis(0.0));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
        let luma = |c: RGBColor| 0.299 * c.0 as f64 + 0.587 * c.1 as f64 + 0.114 * c.2 as f64;
        let mut last = -1.0;
        for k in 0..=100 {
            let l = luma(viridis(k as f64 / 100.0));
            assert!(l >= last, "lightness falls at {k}");
            last = l;
        }
    }
}
