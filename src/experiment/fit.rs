//! Fitted optima over numeric sweeps: a quadratic response surface fitted by least squares to
//! the per-run values of one or two swept parameters, its stationary point, the fit's R² and
//! lack of fit, and a bootstrap 95% confidence region for the optimum.
//!
//! Why per-run values and not point means: every run is an observation, so points with fewer
//! runs (or runs whose measure is absent, MODEL M6.1) weigh less, and the replicates at each
//! point give the pure error that the lack-of-fit test compares the fit's misfit with.
//!
//! The model is `f = b₀ + b₁x + b₂x²` for one parameter and
//! `f = b₀ + b₁x + b₂y + b₃x² + b₄xy + b₅y²` for two. It is solved by a Householder QR decomposition of
//! the design matrix (nalgebra) in coordinates scaled to [−1, 1] over the points run, which keeps the
//! design well conditioned whatever the parameters' units; the coefficients are reported back in
//! the parameters' own units.
//!
//! The confidence region comes from a wild bootstrap over the residuals: each of
//! [`REPLICATES`] resamples keeps the fitted values and multiplies each run's
//! leverage-adjusted residual by a random sign (Rademacher weights, from a fixed seed), refits
//! and finds its stationary point. The wild bootstrap keeps every run at its own point and so
//! respects residual variances that differ between points (they do: a degenerate corner of a
//! sweep has almost none). The region is the smallest set of stationary points of the same kind
//! as the estimate (maximum or minimum) that holds 95% of the resamples, chosen by Mahalanobis
//! distance from the estimate (its shape estimated from the nearest half, so a few resamples
//! whose optimum flies off do not distort it), and drawn as their convex hull; for one
//! parameter it is the interval they span. When fewer than 95% of the resamples even have an
//! optimum of that kind, the data do not bound it and no region is given (`region_note` says so).
//!
//! "Inside" means inside the convex hull of the points run: for a sweep with skipped points
//! (Figure 6's R_c ≤ R_u, MODEL M4.2) that is the triangle the model is defined on, not the box.

use std::collections::BTreeMap;

use nalgebra::{DMatrix, DVector, Matrix2, Point2, Vector2};
use rand::{Rng, SeedableRng};
use serde::Serialize;
use statrs::distribution::{ContinuousCDF, FisherSnedecor};
use thiserror::Error;

use crate::rng::StreamRng;

/// Bootstrap resamples behind a confidence region.
pub(crate) const REPLICATES: usize = 1000;
/// The confidence level of the region.
pub(crate) const LEVEL: f64 = 0.95;
/// The bootstrap's fixed seed, so the same runs always give the same region.
pub const BOOTSTRAP_SEED: u64 = 0x6667_6974_2d62_6f6f;

/// A diagonal entry of R below this fraction of the largest makes the design rank-deficient.
const RANK_TOLERANCE: f64 = 1e-10;
/// A Hessian eigenvalue below this fraction of the largest coefficient counts as zero.
const FLAT_TOLERANCE: f64 = 1e-9;
/// How far (in coordinates scaled to [−1, 1]) a point may lie outside the hull and still count
/// as inside it: a grid corner must not flip to "outside" by rounding.
const INSIDE_TOLERANCE: f64 = 1e-9;

/// Why no quadratic could be fitted.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FitError {
    #[error("{given} coordinates for {values} values")]
    LengthMismatch { given: usize, values: usize },
    #[error("the value or coordinate of run {index} is not a finite number")]
    NonFinite { index: usize },
    #[error(
        "only {points} distinct point{} with a value; a quadratic in {parameters} parameter{} \
         needs at least {needed}",
        plural(*points), plural(*parameters)
    )]
    TooFewPoints {
        points: usize,
        parameters: usize,
        needed: usize,
    },
    #[error(
        "{runs} run{} with a value for {terms} coefficients: no residual is left to estimate \
         the noise (run more than one run per point)",
        plural(*runs)
    )]
    TooFewRuns { runs: usize, terms: usize },
    #[error("{axis} takes only {values} distinct value{}; a quadratic in it needs 3", plural(*values))]
    TooFewValues { axis: &'static str, values: usize },
    #[error(
        "the points run do not determine a quadratic surface (they lie on one line or conic, so \
         the design matrix is rank-deficient); sweep a full grid"
    )]
    Collinear,
    #[error("every run has the same value: there is nothing to fit")]
    AllEqual,
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

/// What the stationary point of the fitted quadratic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    Maximum,
    Minimum,
    /// Curving up along one direction and down along the other: no optimum.
    Saddle,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Maximum => "maximum",
            Kind::Minimum => "minimum",
            Kind::Saddle => "saddle point",
        }
    }
}

/// The point where the fitted quadratic's gradient vanishes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stationary {
    /// Its coordinates, one per parameter, in the parameters' units.
    pub at: Vec<f64>,
    pub kind: Kind,
    /// The fitted value there.
    pub value: f64,
    /// Whether it lies inside the convex hull of the points run (for one parameter: between the
    /// smallest and largest value run).
    pub inside: bool,
}

/// The 95% confidence region of the optimum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Region {
    pub level: f64,
    /// Per parameter, the smallest and largest coordinate in the region.
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
    /// For two parameters, the region's outline: its convex hull, counter-clockwise, as
    /// `[x, y]` pairs (fewer than 3 when the resampled optima coincide). Empty for one.
    pub outline: Vec<[f64; 2]>,
    /// Whether the whole region lies inside the points run.
    pub inside: bool,
}

/// The F-test of the quadratic against the point means: does the surface miss the means by
/// more than the runs at each point scatter?
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LackOfFit {
    pub f: f64,
    /// Distinct points minus coefficients.
    pub df_lack: usize,
    /// Runs minus distinct points.
    pub df_pure: usize,
    pub p_value: f64,
}

/// How the region was made.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bootstrap {
    pub method: &'static str,
    pub replicates: usize,
    pub seed: u64,
    /// Resamples whose fitted quadratic has a stationary point of the estimate's kind.
    pub same_kind: usize,
}

/// A fitted quadratic response surface.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fit {
    /// 1 or 2.
    pub parameters: usize,
    /// The model's terms, `1, x, x²` or `1, x, y, x², xy, y²`.
    pub terms: Vec<&'static str>,
    /// The least-squares coefficients of `terms`, in the parameters' own units.
    pub coefficients: Vec<f64>,
    /// Runs fitted (those with a value) and the distinct points among them.
    pub runs: usize,
    pub points: usize,
    /// 1 − SSE / SST over the runs. Run-to-run noise keeps it well below 1 even for a right
    /// model; `lack_of_fit` says whether the shape is right.
    pub r_squared: f64,
    /// √(SSE / (runs − terms)).
    pub residual_sd: f64,
    /// Absent when no point has two runs or there are no more points than terms.
    pub lack_of_fit: Option<LackOfFit>,
    /// Absent when the quadratic has no unique stationary point (a ridge or a plane).
    pub stationary: Option<Stationary>,
    pub region: Option<Region>,
    /// Why there is no region, when there is none.
    pub region_note: Option<String>,
    pub bootstrap: Bootstrap,
}

impl Fit {
    /// The fitted value at `x` (one coordinate per parameter).
    pub fn value_at(&self, x: &[f64]) -> f64 {
        let t = terms(self.parameters, x[0], x.get(1).copied().unwrap_or(0.0));
        t.iter().zip(&self.coefficients).map(|(a, b)| a * b).sum()
    }

    /// The stationary point if it is a maximum or a minimum.
    pub fn optimum(&self) -> Option<&Stationary> {
        self.stationary.as_ref().filter(|s| s.kind != Kind::Saddle)
    }
}

/// The design row of a point: the terms of the quadratic.
fn terms(parameters: usize, x: f64, y: f64) -> Vec<f64> {
    if parameters == 1 {
        vec![1.0, x, x * x]
    } else {
        vec![1.0, x, y, x * x, x * y, y * y]
    }
}

/// An affine map of one axis onto [−1, 1] over the values run.
#[derive(Debug, Clone, Copy)]
struct Scale {
    mid: f64,
    half: f64,
}

impl Scale {
    fn of(v: impl Iterator<Item = f64> + Clone) -> Scale {
        let lo = v.clone().fold(f64::INFINITY, f64::min);
        let hi = v.fold(f64::NEG_INFINITY, f64::max);
        let half = (hi - lo) / 2.0;
        Scale {
            mid: lo + half,
            half: if half > 0.0 { half } else { 1.0 },
        }
    }
    fn to(self, x: f64) -> f64 {
        (x - self.mid) / self.half
    }
    fn from(self, u: f64) -> f64 {
        self.mid + self.half * u
    }
}

/// Fits `f = b₀ + b₁x + b₂x²` to runs at `xs` with `values`.
pub fn fit_one(xs: &[f64], values: &[f64], seed: u64) -> Result<Fit, FitError> {
    let at: Vec<Point2<f64>> = xs.iter().map(|&x| Point2::new(x, 0.0)).collect();
    fit(1, &at, values, seed)
}

/// Fits `f = b₀ + b₁x + b₂y + b₃x² + b₄xy + b₅y²` to runs at `at` with `values`.
pub fn fit_two(at: &[Point2<f64>], values: &[f64], seed: u64) -> Result<Fit, FitError> {
    fit(2, at, values, seed)
}

/// The stationary point of a quadratic in scaled coordinates, from its coefficients, and what
/// it is; `None` when the Hessian is singular (no unique stationary point). A curvature is
/// zero when it is negligible beside the largest coefficient or beside `size`, the size of the
/// values fitted: a measure that does not depend on the parameters at all fits a plane whose
/// coefficients are rounding noise, and that noise has no stationary point worth reporting.
fn stationary_of(parameters: usize, c: &[f64], size: f64) -> Option<(Vector2<f64>, Kind)> {
    let scale = c[1..].iter().fold(size, |m, v| m.max(v.abs()));
    let flat = |l: f64| l.abs() <= FLAT_TOLERANCE * scale || scale == 0.0;
    if parameters == 1 {
        // f' = b₁ + 2 b₂ x.
        if flat(c[2]) {
            return None;
        }
        let kind = if c[2] < 0.0 {
            Kind::Maximum
        } else {
            Kind::Minimum
        };
        return Some((Vector2::new(-c[1] / (2.0 * c[2]), 0.0), kind));
    }
    // ∇f = g + H p = 0 with g = (b₁, b₂), H = [[2b₃, b₄], [b₄, 2b₅]].
    let h = Matrix2::new(2.0 * c[3], c[4], c[4], 2.0 * c[5]);
    let eig = h.symmetric_eigenvalues();
    let (l1, l2) = (eig[0], eig[1]);
    if flat(l1) || flat(l2) {
        return None;
    }
    let p = -h.try_inverse()? * Vector2::new(c[1], c[2]);
    let kind = match (l1 < 0.0, l2 < 0.0) {
        (true, true) => Kind::Maximum,
        (false, false) => Kind::Minimum,
        _ => Kind::Saddle,
    };
    p.iter().all(|v| v.is_finite()).then_some((p, kind))
}

fn fit(parameters: usize, at: &[Point2<f64>], values: &[f64], seed: u64) -> Result<Fit, FitError> {
    if at.len() != values.len() {
        return Err(FitError::LengthMismatch {
            given: at.len(),
            values: values.len(),
        });
    }
    if let Some(index) = (0..values.len())
        .find(|&i| !(values[i].is_finite() && at[i].x.is_finite() && at[i].y.is_finite()))
    {
        return Err(FitError::NonFinite { index });
    }
    let n = values.len();
    let p = if parameters == 1 { 3 } else { 6 };
    // Runs grouped by point (exact coordinates), for the count and the pure error.
    let mut groups: BTreeMap<(u64, u64), Vec<usize>> = BTreeMap::new();
    for (i, q) in at.iter().enumerate() {
        groups
            .entry((q.x.to_bits(), q.y.to_bits()))
            .or_default()
            .push(i);
    }
    let m = groups.len();
    if m < p {
        return Err(FitError::TooFewPoints {
            points: m,
            parameters,
            needed: p,
        });
    }
    if n <= p {
        return Err(FitError::TooFewRuns { runs: n, terms: p });
    }
    for (axis, pick) in [("x", 0usize), ("y", 1)].into_iter().take(parameters) {
        let mut v: Vec<u64> = at.iter().map(|q| q[pick].to_bits()).collect();
        v.sort_unstable();
        v.dedup();
        if v.len() < 3 {
            return Err(FitError::TooFewValues {
                axis,
                values: v.len(),
            });
        }
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    let sst: f64 = values.iter().map(|v| (v - mean).powi(2)).sum();
    if sst == 0.0 {
        return Err(FitError::AllEqual);
    }

    let (sx, sy) = (
        Scale::of(at.iter().map(|q| q.x)),
        Scale::of(at.iter().map(|q| q.y)),
    );
    let scaled: Vec<Point2<f64>> = at
        .iter()
        .map(|q| Point2::new(sx.to(q.x), sy.to(q.y)))
        .collect();
    let design = DMatrix::from_fn(n, p, |i, j| terms(parameters, scaled[i].x, scaled[i].y)[j]);
    // Householder QR: exact in a fixed number of steps (no iteration that could fail to
    // converge), and the design has only 3 or 6 well-scaled columns.
    let qr = design.qr();
    let (q, r) = (qr.q(), qr.r());
    let diag = r.diagonal().abs();
    if diag.min() <= RANK_TOLERANCE * diag.max() {
        return Err(FitError::Collinear);
    }
    // β = R⁻¹ Qᵀ y; ŷ = Q Qᵀ y.
    let y = DVector::from_column_slice(values);
    let to_coefficients = |qty: &DVector<f64>| {
        r.solve_upper_triangular(qty)
            .expect("R has a non-zero diagonal")
    };
    let qty = q.tr_mul(&y);
    let coef = to_coefficients(&qty);
    let fitted = &q * &qty;
    let residuals = &y - &fitted;
    let sse = residuals.norm_squared();
    let r_squared = (1.0 - sse / sst).max(0.0);
    let residual_sd = (sse / (n - p) as f64).sqrt();

    let lack_of_fit = {
        let pure: f64 = groups
            .values()
            .map(|g| {
                let mu = g.iter().map(|&i| values[i]).sum::<f64>() / g.len() as f64;
                g.iter().map(|&i| (values[i] - mu).powi(2)).sum::<f64>()
            })
            .sum();
        let (df_lack, df_pure) = (m - p, n - m);
        (df_lack > 0 && df_pure > 0 && pure > 0.0)
            .then(|| {
                let f = ((sse - pure).max(0.0) / df_lack as f64) / (pure / df_pure as f64);
                let dist = FisherSnedecor::new(df_lack as f64, df_pure as f64).ok()?;
                Some(LackOfFit {
                    f,
                    df_lack,
                    df_pure,
                    p_value: (1.0 - dist.cdf(f)).clamp(0.0, 1.0),
                })
            })
            .flatten()
    };

    let unscale = |q: Vector2<f64>| Point2::new(sx.from(q.x), sy.from(q.y));
    let hull = convex_hull(
        &groups
            .keys()
            .map(|&(a, b)| scaled_point(a, b, sx, sy))
            .collect::<Vec<_>>(),
    );
    let inside = |q: Vector2<f64>| {
        if parameters == 1 {
            (-1.0 - INSIDE_TOLERANCE..=1.0 + INSIDE_TOLERANCE).contains(&q.x)
        } else {
            hull_contains(&hull, &Point2::from(q), INSIDE_TOLERANCE)
        }
    };
    let size = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let estimate = stationary_of(parameters, coef.as_slice(), size);
    let stationary = estimate.map(|(q, kind)| {
        let pt = unscale(q);
        let at: Vec<f64> = pt.coords.iter().take(parameters).copied().collect();
        let value = terms(parameters, q.x, q.y)
            .iter()
            .zip(coef.iter())
            .map(|(a, b)| a * b)
            .sum();
        Stationary {
            at,
            kind,
            value,
            inside: inside(q),
        }
    });

    // The wild bootstrap (see the module's comment).
    let adjusted: Vec<f64> = (0..n)
        .map(|i| {
            let h: f64 = q.row(i).norm_squared();
            if 1.0 - h > 1e-9 {
                residuals[i] / (1.0 - h).sqrt()
            } else {
                0.0
            }
        })
        .collect();
    let mut rng = StreamRng::seed_from_u64(seed);
    let mut resampled: Vec<Option<Vector2<f64>>> = Vec::with_capacity(REPLICATES);
    let mut noise = DVector::zeros(n);
    for _ in 0..REPLICATES {
        let mut bits = 0u64;
        for (i, e) in adjusted.iter().enumerate() {
            if i % 64 == 0 {
                bits = rng.next_u64();
            }
            noise[i] = if bits >> (i % 64) & 1 == 1 { *e } else { -*e };
        }
        let c = &coef + to_coefficients(&q.tr_mul(&noise));
        let q = stationary_of(parameters, c.as_slice(), size)
            .filter(|(_, k)| estimate.is_some_and(|(_, e)| e == *k))
            .map(|(q, _)| q);
        resampled.push(q);
    }
    let same_kind = resampled.iter().flatten().count();
    let needed = (LEVEL * REPLICATES as f64).ceil() as usize;
    let (region, region_note) = match estimate {
        None => (
            None,
            Some("the fitted quadratic has no unique stationary point (a ridge or a plane)".into()),
        ),
        Some((_, Kind::Saddle)) => (
            None,
            Some("the fitted quadratic has a saddle point, which is no optimum".into()),
        ),
        Some((_, kind)) if same_kind < needed => (
            None,
            Some(format!(
                "only {same_kind} of {REPLICATES} bootstrap resamples have a {}: the data do \
                 not bound the optimum at {:.0}%",
                kind.name(),
                LEVEL * 100.0
            )),
        ),
        Some((centre, _)) => {
            let chosen = nearest(parameters, centre, &resampled, needed);
            let pts: Vec<Point2<f64>> = chosen.iter().map(|q| unscale(*q)).collect();
            let lo = (0..parameters)
                .map(|k| pts.iter().map(|q| q[k]).fold(f64::INFINITY, f64::min))
                .collect();
            let hi = (0..parameters)
                .map(|k| pts.iter().map(|q| q[k]).fold(f64::NEG_INFINITY, f64::max))
                .collect();
            let outline = if parameters == 2 {
                convex_hull(&pts).iter().map(|q| [q.x, q.y]).collect()
            } else {
                Vec::new()
            };
            let all_inside = chosen.iter().all(|q| inside(*q));
            (
                Some(Region {
                    level: LEVEL,
                    lo,
                    hi,
                    outline,
                    inside: all_inside,
                }),
                None,
            )
        }
    };

    Ok(Fit {
        parameters,
        terms: if parameters == 1 {
            vec!["1", "x", "x²"]
        } else {
            vec!["1", "x", "y", "x²", "xy", "y²"]
        },
        coefficients: unscaled_coefficients(parameters, coef.as_slice(), sx, sy),
        runs: n,
        points: m,
        r_squared,
        residual_sd,
        lack_of_fit,
        stationary,
        region,
        region_note,
        bootstrap: Bootstrap {
            method: "wild bootstrap: residuals over √(1 − leverage), times random signs",
            replicates: REPLICATES,
            seed,
            same_kind,
        },
    })
}

fn scaled_point(xbits: u64, ybits: u64, sx: Scale, sy: Scale) -> Point2<f64> {
    Point2::new(sx.to(f64::from_bits(xbits)), sy.to(f64::from_bits(ybits)))
}

/// The `k` resampled stationary points nearest `centre` in Mahalanobis distance, its shape
/// estimated from the nearest half in a first, Euclidean-scaled pass.
fn nearest(
    parameters: usize,
    centre: Vector2<f64>,
    resampled: &[Option<Vector2<f64>>],
    k: usize,
) -> Vec<Vector2<f64>> {
    let pts: Vec<Vector2<f64>> = resampled.iter().flatten().copied().collect();
    let by = |metric: &Matrix2<f64>, pts: &[Vector2<f64>]| {
        let mut v: Vec<(f64, Vector2<f64>)> = pts
            .iter()
            .map(|q| {
                let d = q - centre;
                ((d.transpose() * metric * d)[0], *q)
            })
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v.into_iter().map(|(_, q)| q).collect::<Vec<_>>()
    };
    let metric_of = |pts: &[Vector2<f64>]| {
        if parameters == 1 || pts.len() < 3 {
            return Matrix2::identity();
        }
        let n = pts.len() as f64;
        let mean = pts.iter().sum::<Vector2<f64>>() / n;
        let cov = pts
            .iter()
            .map(|q| (q - mean) * (q - mean).transpose())
            .sum::<Matrix2<f64>>()
            / (n - 1.0);
        match cov.try_inverse() {
            Some(inv) if inv.symmetric_eigenvalues().iter().all(|l| *l > 0.0) => inv,
            _ => Matrix2::identity(),
        }
    };
    let first = by(&metric_of(&pts), &pts);
    let half = &first[..first.len().div_ceil(2)];
    let mut out = by(&metric_of(half), &pts);
    out.truncate(k);
    out
}

/// The convex hull of points, counter-clockwise from the lowest-leftmost, without collinear
/// vertices (Andrew's monotone chain). One or two points give themselves.
pub(crate) fn convex_hull(points: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let mut p: Vec<Point2<f64>> = points.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let turn = |o: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>| (a - o).perp(&(b - o));
    let mut hull: Vec<Point2<f64>> = Vec::with_capacity(2 * p.len());
    for pass in [&p[..], &p.iter().rev().copied().collect::<Vec<_>>()[..]] {
        let start = hull.len();
        for q in pass {
            while hull.len() >= start + 2
                && turn(&hull[hull.len() - 2], &hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(*q);
        }
        hull.pop();
    }
    hull
}

/// Whether `q` lies in the convex polygon `hull` (counter-clockwise), or within `tolerance`
/// of it. A hull of fewer than 3 vertices contains only points within `tolerance` of it.
pub fn hull_contains(hull: &[Point2<f64>], q: &Point2<f64>, tolerance: f64) -> bool {
    match hull.len() {
        0 => false,
        1 => nalgebra::distance(&hull[0], q) <= tolerance,
        2 => segment_distance(&hull[0], &hull[1], q) <= tolerance,
        n => (0..n).all(|i| {
            let (a, b) = (hull[i], hull[(i + 1) % n]);
            let edge = b - a;
            edge.perp(&(q - a)) >= -tolerance * edge.norm()
        }),
    }
}

fn segment_distance(a: &Point2<f64>, b: &Point2<f64>, q: &Point2<f64>) -> f64 {
    let ab = b - a;
    let t = if ab.norm_squared() > 0.0 {
        ((q - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    nalgebra::distance(&(a + ab * t), q)
}

/// Coefficients of the quadratic in scaled coordinates `u = (x − mₓ)/sₓ`, `v = (y − m_y)/s_y`
/// rewritten in `x` and `y`.
fn unscaled_coefficients(parameters: usize, c: &[f64], sx: Scale, sy: Scale) -> Vec<f64> {
    let (mx, kx) = (sx.mid, 1.0 / sx.half);
    if parameters == 1 {
        // c₀ + c₁ kx (x − mx) + c₂ kx² (x − mx)².
        let a2 = c[2] * kx * kx;
        return vec![
            c[0] - c[1] * kx * mx + a2 * mx * mx,
            c[1] * kx - 2.0 * a2 * mx,
            a2,
        ];
    }
    let (my, ky) = (sy.mid, 1.0 / sy.half);
    let (a3, a4, a5) = (c[3] * kx * kx, c[4] * kx * ky, c[5] * ky * ky);
    vec![
        c[0] - c[1] * kx * mx - c[2] * ky * my + a3 * mx * mx + a4 * mx * my + a5 * my * my,
        c[1] * kx - 2.0 * a3 * mx - a4 * my,
        c[2] * ky - 2.0 * a5 * my - a4 * mx,
        a3,
        a4,
        a5,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_a_square_with_inner_and_edge_points() {
        let pts: Vec<Point2<f64>> = [(0., 0.), (2., 0.), (2., 2.), (0., 2.), (1., 1.), (1., 0.)]
            .iter()
            .map(|&(x, y)| Point2::new(x, y))
            .collect();
        let h = convex_hull(&pts);
        let got: Vec<(f64, f64)> = h.iter().map(|p| (p.x, p.y)).collect();
        assert_eq!(got, [(0., 0.), (2., 0.), (2., 2.), (0., 2.)]);
        assert!(hull_contains(&h, &Point2::new(1.0, 1.0), 0.0));
        assert!(hull_contains(&h, &Point2::new(2.0, 1.0), 0.0));
        assert!(!hull_contains(&h, &Point2::new(2.1, 1.0), 1e-9));
    }

    #[test]
    fn unscaling_keeps_the_function() {
        let sx = Scale {
            mid: 10.0,
            half: 4.0,
        };
        let sy = Scale {
            mid: -3.0,
            half: 0.5,
        };
        let c = [0.3, -1.2, 2.0, 0.7, -0.4, 1.1];
        let a = unscaled_coefficients(2, &c, sx, sy);
        for &(x, y) in &[(6.0, -3.5), (14.0, -2.5), (11.0, -3.1)] {
            let scaled: f64 = terms(2, sx.to(x), sy.to(y))
                .iter()
                .zip(&c)
                .map(|(t, b)| t * b)
                .sum();
            let plain: f64 = terms(2, x, y).iter().zip(&a).map(|(t, b)| t * b).sum();
            assert!((scaled - plain).abs() < 1e-9, "{scaled} vs {plain}");
        }
    }
}
