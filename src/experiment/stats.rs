//! Statistics over runs: summaries, a team's fairness (MODEL M7.3) and comparisons (M7.4).
//!
//! - [`Summary`]: n, mean, sample standard deviation and 95% interval of one measure.
//! - [`one_way_anova`]: are the means of k groups (a team's agents) equal? (the paper's §4.1)
//! - [`paired_t_test`]: over runs with common random numbers (M7.1), does `a` differ from `b`
//!   by more than a margin `D_0`? (the paper's §4.3–4.5)
//! - [`welch_t_test`]: the same question for unpaired samples, e.g. teams of different sizes.
//! - [`fairness_test`]: M7.3's choice: ANOVA over a team's agents, or a paired t-test when the
//!   team has two.
//!
//! Every function takes samples as `&[f64]` or `&[Option<f64>]` (anything `Copy` that
//! converts `Into<Option<f64>>`). `None` is an absent value, such as the effectiveness of an
//! agent that never moved (M6.1): it is left out and counted, never read as 0. A present value
//! that is NaN or infinite is a bug upstream and gives [`StatsError::NonFinite`].
//!
//! No result holds a NaN or an infinity, so every result serializes to plain numbers (an
//! absent quantity is `None`, i.e. `null` in JSON). Degenerate inputs (too few values, no
//! variance) give a [`StatsError`] that says what is wrong, never a panic.
//!
//! Critical values and p-values come from `statrs` ([`StudentsT`], [`FisherSnedecor`]).

use serde::Serialize;
use statrs::distribution::{ContinuousCDF, FisherSnedecor, StudentsT};
use thiserror::Error;

pub use crate::model::{Alternative, TestMargin};

/// Why a statistic could not be computed.
///
/// # Example
///
/// ```
/// use hgsim::experiment::stats::{one_way_anova, StatsError};
///
/// // Two agents whose effectiveness never varies: F would be 0 / 0.
/// let err = one_way_anova(&[vec![0.5, 0.5], vec![0.5, 0.5]], 0.05).unwrap_err();
/// assert_eq!(err, StatsError::AllValuesEqual);
/// assert!(err.to_string().contains("all values are equal"));
/// ```
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StatsError {
    /// A present value is NaN or infinite. `sample` is 0 for a single sample or `a`, 1 for
    /// `b`, and the group's index for ANOVA; `index` is the value's position in it.
    #[error("the value at index {index} of sample {sample} is not a finite number")]
    NonFinite { sample: usize, index: usize },
    /// The values are so large that sums of squares overflow `f64`.
    #[error("the values are too large for the statistic to be computed in f64")]
    Overflow,
    #[error("significance level α = {0} is not strictly between 0 and 1")]
    InvalidAlpha(f64),
    /// D_0 must be finite and ≥ 0: the direction of a test is its [`Alternative`] (M7.4).
    #[error(
        "margin D_0 = {0} is not a finite number ≥ 0 (the direction of a test is given by its \
         alternative, not by the margin's sign)"
    )]
    InvalidMargin(f64),
    #[error("ANOVA needs at least 2 groups, got {groups}")]
    TooFewGroups { groups: usize },
    #[error("group {group} has no values (all absent or none recorded)")]
    EmptyGroup { group: usize },
    /// Every group has a single value: there are no within-group degrees of freedom.
    #[error(
        "ANOVA needs more values than groups to estimate the within-group variance \
         ({observations} values in {groups} groups)"
    )]
    NoWithinGroupFreedom { observations: usize, groups: usize },
    /// Each group is constant but the groups differ: F would be infinite.
    #[error("no variance within any group, but the group means differ: F is infinite")]
    NoWithinGroupVariance,
    #[error("all values are equal: there is no variance to test")]
    AllValuesEqual,
    #[error("paired samples differ in length: {a} and {b}")]
    LengthMismatch { a: usize, b: usize },
    #[error(
        "a paired t-test needs at least 2 complete pairs, got {pairs} ({dropped} dropped for \
         an absent value)"
    )]
    TooFewPairs { pairs: usize, dropped: usize },
    #[error("sample {sample} has {n} present values; a t-test needs at least 2")]
    TooFewValues { sample: usize, n: usize },
    /// All paired differences are the same number: their variance is 0 and t is undefined
    /// (0 / 0) or infinite. Reported rather than turned into t = ±∞, which would not
    /// serialize as a number; the difference itself answers the question exactly.
    #[error("all {pairs} paired differences equal {difference}: no variance, so no t-test")]
    ConstantDifferences { pairs: usize, difference: f64 },
    /// Both unpaired samples are constant: the standard error is 0.
    #[error("both samples are constant ({mean_a} and {mean_b}): no variance, so no t-test")]
    ConstantSamples { mean_a: f64, mean_b: f64 },
}

/// The present values of a sample and how many were absent.
fn present<T: Copy + Into<Option<f64>>>(
    values: &[T],
    sample: usize,
) -> Result<(Vec<f64>, usize), StatsError> {
    let mut kept = Vec::with_capacity(values.len());
    let mut absent = 0;
    for (index, value) in values.iter().enumerate() {
        match (*value).into() {
            None => absent += 1,
            Some(x) if x.is_finite() => kept.push(x),
            Some(_) => return Err(StatsError::NonFinite { sample, index }),
        }
    }
    Ok((kept, absent))
}

/// Mean and sum of squared deviations of a non-empty sample. Sums are taken relative to the
/// first value, so that a constant sample gives exactly that value and exactly 0: the
/// zero-variance cases are then detected exactly rather than drowned in rounding noise.
fn mean_and_squares(values: &[f64]) -> Result<(f64, f64), StatsError> {
    let shift = values[0];
    let mean = shift + values.iter().map(|x| x - shift).sum::<f64>() / values.len() as f64;
    let squares: f64 = values.iter().map(|x| (x - mean).powi(2)).sum();
    if mean.is_finite() && squares.is_finite() {
        Ok((mean, squares))
    } else {
        Err(StatsError::Overflow)
    }
}

fn check_alpha(alpha: f64) -> Result<(), StatsError> {
    if alpha > 0.0 && alpha < 1.0 {
        Ok(())
    } else {
        Err(StatsError::InvalidAlpha(alpha))
    }
}

/// The standard Student's t distribution; `df` > 0 is guaranteed by every caller.
fn students_t(df: f64) -> StudentsT {
    StudentsT::new(0.0, 1.0, df).expect("degrees of freedom are positive")
}

/// n, mean, sample standard deviation and 95% confidence interval of one measure.
///
/// `n` counts the present values and `absent` the values left out (M6.1). With `n = 0` there
/// is no mean; with `n < 2` there is no standard deviation and no interval. The interval is
/// `mean ± t(0.975; n − 1) · sd / √n`. Absent quantities serialize as `null`.
///
/// # Example
///
/// ```
/// use hgsim::experiment::stats::Summary;
///
/// let s = Summary::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).unwrap();
/// assert_eq!((s.n, s.mean), (8, Some(5.0)));
/// assert!((s.sd.unwrap() - (32.0_f64 / 7.0).sqrt()).abs() < 1e-12);
///
/// // An agent that never moved has no effectiveness: left out, and counted.
/// let eta = Summary::of(&[Some(0.25), None, Some(0.75)]).unwrap();
/// assert_eq!((eta.n, eta.absent, eta.mean), (2, 1, Some(0.5)));
///
/// let one = Summary::of(&[3.0]).unwrap();
/// assert_eq!((one.sd, one.ci95), (None, None));
/// assert_eq!(
///     serde_json::to_string(&one).unwrap(),
///     r#"{"n":1,"absent":0,"mean":3.0,"sd":null,"ci95":null}"#
/// );
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Summary {
    pub n: usize,
    pub absent: usize,
    pub mean: Option<f64>,
    /// Sample standard deviation (divisor n − 1).
    pub sd: Option<f64>,
    /// 95% confidence interval of the mean, `(low, high)`; a JSON array `[lo, hi]`.
    pub ci95: Option<(f64, f64)>,
}

impl Summary {
    /// Summarises the present values of a sample (`&[f64]` or `&[Option<f64>]`).
    pub fn of<T: Copy + Into<Option<f64>>>(values: &[T]) -> Result<Summary, StatsError> {
        let (values, absent) = present(values, 0)?;
        let n = values.len();
        let mut summary = Summary {
            n,
            absent,
            mean: None,
            sd: None,
            ci95: None,
        };
        if n == 0 {
            return Ok(summary);
        }
        let (mean, squares) = mean_and_squares(&values)?;
        summary.mean = Some(mean);
        if n >= 2 {
            let sd = (squares / (n - 1) as f64).sqrt();
            let half_width = students_t((n - 1) as f64).inverse_cdf(0.975) * sd / (n as f64).sqrt();
            summary.sd = Some(sd);
            summary.ci95 = Some((mean - half_width, mean + half_width));
        }
        Ok(summary)
    }
}

/// One-way analysis of variance over k groups of possibly unequal sizes.
///
/// H0: all group means are equal; H1: some differ. `reject` is `p_value < alpha`, which is the
/// same as `f > f_critical`. For fairness (M7.3) the groups are a team's agents and the values
/// their effectiveness per run.
///
/// # Example
///
/// ```
/// use hgsim::experiment::stats::one_way_anova;
///
/// // The worked example of Wikipedia's "One-way analysis of variance": F = 42 / (68 / 15).
/// let groups = [
///     vec![6.0, 8.0, 4.0, 5.0, 3.0, 4.0],
///     vec![8.0, 12.0, 9.0, 11.0, 6.0, 8.0],
///     vec![13.0, 9.0, 11.0, 8.0, 7.0, 12.0],
/// ];
/// let anova = one_way_anova(&groups, 0.05).unwrap();
/// assert_eq!((anova.df_between, anova.df_within), (2, 15));
/// assert!((anova.f - 630.0 / 68.0).abs() < 1e-12);
/// assert!(anova.reject);
/// assert_eq!(
///     anova.verdict("score", "groups"),
///     "reject H0 at α = 0.05: mean score differs among the 3 groups (F = 9.26 > 3.68, p = 0.0024)"
/// );
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Anova {
    /// Present values per group.
    pub group_sizes: Vec<usize>,
    pub group_means: Vec<f64>,
    /// Absent values left out, over all groups.
    pub absent: usize,
    pub grand_mean: f64,
    pub ss_between: f64,
    pub ss_within: f64,
    /// k − 1.
    pub df_between: usize,
    /// N − k.
    pub df_within: usize,
    pub f: f64,
    pub alpha: f64,
    /// F(1 − α; df_between, df_within).
    pub f_critical: f64,
    pub p_value: f64,
    pub reject: bool,
}

/// One-way ANOVA at significance level `alpha` (MODEL M7.3). Absent values are left out.
///
/// Errors: fewer than 2 groups, a group with no present value, no more values than groups,
/// no variance within the groups ([`StatsError::NoWithinGroupVariance`], or
/// [`StatsError::AllValuesEqual`] when every value is the same).
pub fn one_way_anova<G, T>(groups: &[G], alpha: f64) -> Result<Anova, StatsError>
where
    G: AsRef<[T]>,
    T: Copy + Into<Option<f64>>,
{
    check_alpha(alpha)?;
    if groups.len() < 2 {
        return Err(StatsError::TooFewGroups {
            groups: groups.len(),
        });
    }
    let mut samples = Vec::with_capacity(groups.len());
    let mut absent = 0;
    for (group, values) in groups.iter().enumerate() {
        let (values, group_absent) = present(values.as_ref(), group)?;
        if values.is_empty() {
            return Err(StatsError::EmptyGroup { group });
        }
        absent += group_absent;
        samples.push(values);
    }
    let k = samples.len();
    let observations: usize = samples.iter().map(Vec::len).sum();
    if observations == k {
        return Err(StatsError::NoWithinGroupFreedom {
            observations,
            groups: k,
        });
    }
    let mut group_means = Vec::with_capacity(k);
    let mut ss_within = 0.0;
    for values in &samples {
        let (mean, squares) = mean_and_squares(values)?;
        group_means.push(mean);
        ss_within += squares;
    }
    let all_values: Vec<f64> = samples.iter().flatten().copied().collect();
    let (grand_mean, _) = mean_and_squares(&all_values)?;
    let ss_between: f64 = samples
        .iter()
        .zip(&group_means)
        .map(|(values, mean)| values.len() as f64 * (mean - grand_mean).powi(2))
        .sum();
    if ss_within == 0.0 {
        let first = all_values[0];
        return Err(if all_values.iter().all(|&x| x == first) {
            StatsError::AllValuesEqual
        } else {
            StatsError::NoWithinGroupVariance
        });
    }
    let df_between = k - 1;
    let df_within = observations - k;
    let f = (ss_between / df_between as f64) / (ss_within / df_within as f64);
    if !f.is_finite() {
        return Err(StatsError::Overflow);
    }
    let distribution = FisherSnedecor::new(df_between as f64, df_within as f64)
        .expect("degrees of freedom are positive");
    let f_critical = distribution.inverse_cdf(1.0 - alpha);
    let p_value = distribution.sf(f);
    Ok(Anova {
        group_sizes: samples.iter().map(Vec::len).collect(),
        group_means,
        absent,
        grand_mean,
        ss_between,
        ss_within,
        df_between,
        df_within,
        f,
        alpha,
        f_critical,
        p_value,
        reject: p_value < alpha,
    })
}

impl Anova {
    /// The outcome in words, for reports. `measure` names the values (e.g. `"eta"`) and
    /// `groups` the groups in the plural (e.g. `"hunters"`).
    pub fn verdict(&self, measure: &str, groups: &str) -> String {
        let k = self.group_sizes.len();
        let among = if k == 2 { "between" } else { "among" };
        let claim = format!("mean {measure} differs {among} the {k} {groups}");
        let (f, critical) = comparison_texts(self.f, self.f_critical, self.reject);
        let relation = if self.reject { ">" } else { "≤" };
        let absent = match self.absent {
            0 => String::new(),
            1 => "; 1 absent value left out".to_string(),
            n => format!("; {n} absent values left out"),
        };
        format!(
            "{}{claim} (F = {f} {relation} {critical}, {}{absent})",
            decision(self.reject, self.alpha),
            p_text(self.p_value, self.alpha, self.reject),
        )
    }
}

/// Which t-test produced a [`TTest`], with the counts behind it.
///
/// # Example
///
/// ```
/// use hgsim::experiment::stats::{paired_t_test, Alternative, Design, TestMargin};
///
/// let a = [Some(1.0), Some(2.0), None, Some(4.5)];
/// let b = [Some(0.5), Some(1.0), Some(2.0), Some(3.0)];
/// let test = paired_t_test(&a, &b, Alternative::TwoSided, TestMargin::Absolute(0.0), 0.05)
///     .unwrap();
/// assert_eq!(test.design, Design::Paired { pairs: 3, dropped: 1 });
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "design", rename_all = "snake_case")]
pub enum Design {
    /// Pairs used, and pairs dropped because either value was absent.
    Paired { pairs: usize, dropped: usize },
    /// Present values of each sample, and absent values left out of each.
    Welch {
        n_a: usize,
        n_b: usize,
        absent_a: usize,
        absent_b: usize,
    },
}

/// The result of a t-test of H1 about `mean(a) − mean(b)` against the margin `d0` (M7.4).
///
/// | alternative | H0                      | H1                      | t                       | p             | reject when  |
/// |-------------|-------------------------|-------------------------|-------------------------|---------------|--------------|
/// | `Greater`   | mean(a − b) ≤ D_0       | mean(a − b) > D_0       | (d̄ − D_0) / se          | P(T ≥ t)      | t > t_crit   |
/// | `Less`      | mean(a − b) ≥ −D_0      | mean(a − b) < −D_0      | (d̄ + D_0) / se          | P(T ≤ t)      | t < t_crit   |
/// | `TwoSided`  | mean(a − b) = D_0       | mean(a − b) ≠ D_0       | (d̄ − D_0) / se          | 2 P(T ≥ \|t\|)| \|t\| > t_crit |
///
/// `t_critical` is t(1 − α; df) for `Greater`, −t(1 − α; df) for `Less` and t(1 − α/2; df)
/// for `TwoSided`. `reject` is `p_value < alpha`. With `TestMargin::FractionOfBaseline(f)`,
/// `d0 = f · mean_b`: `b` is the baseline.
///
/// # Example
///
/// ```
/// use hgsim::experiment::stats::{paired_t_test, Alternative, TestMargin};
///
/// // Does μ = 0.4 raise η_t by more than 15% of its value at μ = 0 (the paper's §4.3)?
/// let coordinated = [0.0112, 0.0125, 0.0101, 0.0130, 0.0118, 0.0122];
/// let uncoordinated = [0.0098, 0.0104, 0.0097, 0.0109, 0.0101, 0.0100];
/// let test = paired_t_test(
///     &coordinated,
///     &uncoordinated,
///     Alternative::Greater,
///     TestMargin::FractionOfBaseline(0.15),
///     0.05,
/// )
/// .unwrap();
/// assert!((test.d0 - 0.15 * test.mean_b).abs() < 1e-15);
/// assert_eq!(test.df, 5.0);
/// assert!(test.verdict("eta_total", "mu 0.4", "mu 0").starts_with("retain H0 at α = 0.05"));
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TTest {
    pub design: Design,
    pub alternative: Alternative,
    pub margin: TestMargin,
    /// D_0 in the measure's units.
    pub d0: f64,
    pub mean_a: f64,
    pub mean_b: f64,
    /// d̄: the mean of the paired differences, or `mean_a − mean_b` for Welch.
    pub mean_difference: f64,
    pub standard_error: f64,
    pub t: f64,
    /// n − 1 for a paired test; Welch–Satterthwaite's (fractional) df for Welch.
    pub df: f64,
    pub alpha: f64,
    pub t_critical: f64,
    pub p_value: f64,
    pub reject: bool,
}

/// D_0 in the measure's units (M7.4): absolute, or a fraction of the baseline's mean.
fn margin_value(margin: TestMargin, baseline_mean: f64) -> Result<f64, StatsError> {
    let d0 = match margin {
        TestMargin::Absolute(d0) => d0,
        TestMargin::FractionOfBaseline(fraction) => fraction * baseline_mean,
    };
    if d0.is_finite() && d0 >= 0.0 {
        Ok(d0)
    } else {
        Err(StatsError::InvalidMargin(d0))
    }
}

/// Paired t-test of `a` against the baseline `b`, pair `i` being `(a[i], b[i])`: run `i` of
/// two variants under common random numbers (M7.1, M7.4), or two agents in run `i` (M7.3).
/// A pair with either value absent is dropped and counted in [`Design::Paired`].
///
/// Errors: unequal lengths, fewer than 2 complete pairs, a margin that is negative or not
/// finite, and [`StatsError::ConstantDifferences`] when every difference is the same number.
pub fn paired_t_test<T: Copy + Into<Option<f64>>>(
    a: &[T],
    b: &[T],
    alternative: Alternative,
    margin: TestMargin,
    alpha: f64,
) -> Result<TTest, StatsError> {
    check_alpha(alpha)?;
    if a.len() != b.len() {
        return Err(StatsError::LengthMismatch {
            a: a.len(),
            b: b.len(),
        });
    }
    // Check every present value first, so that a NaN is reported even in a dropped pair.
    let (_, _) = present(a, 0)?;
    let (_, _) = present(b, 1)?;
    let (kept_a, kept_b): (Vec<f64>, Vec<f64>) = a
        .iter()
        .zip(b)
        .filter_map(|(&x, &y)| {
            let (x, y): (Option<f64>, Option<f64>) = (x.into(), y.into());
            Some((x?, y?))
        })
        .unzip();
    let pairs = kept_a.len();
    let dropped = a.len() - pairs;
    if pairs < 2 {
        return Err(StatsError::TooFewPairs { pairs, dropped });
    }
    let differences: Vec<f64> = kept_a.iter().zip(&kept_b).map(|(x, y)| x - y).collect();
    let (mean_a, _) = mean_and_squares(&kept_a)?;
    let (mean_b, _) = mean_and_squares(&kept_b)?;
    let (mean_difference, squares) = mean_and_squares(&differences)?;
    let d0 = margin_value(margin, mean_b)?;
    if squares == 0.0 {
        return Err(StatsError::ConstantDifferences {
            pairs,
            difference: mean_difference,
        });
    }
    let n = pairs as f64;
    let standard_error = (squares / (n - 1.0)).sqrt() / n.sqrt();
    conclude(TTestInputs {
        design: Design::Paired { pairs, dropped },
        alternative,
        margin,
        d0,
        mean_a,
        mean_b,
        mean_difference,
        standard_error,
        df: n - 1.0,
        alpha,
    })
}

/// Welch's t-test for unpaired samples with possibly unequal sizes and variances; the same
/// hypotheses as [`paired_t_test`], with `mean(a) − mean(b)` in place of the mean difference
/// and Welch–Satterthwaite degrees of freedom. Absent values are left out of each sample.
///
/// # Example
///
/// ```
/// use hgsim::experiment::stats::{welch_t_test, Alternative, TestMargin};
///
/// let six_robots = [0.0121, 0.0098, 0.0134, 0.0110, 0.0127, 0.0140, 0.0131];
/// let four_robots = [0.0102, 0.0091, 0.0119, 0.0088, 0.0105];
/// let test = welch_t_test(&six_robots, &four_robots, Alternative::Greater,
///     TestMargin::Absolute(0.0), 0.05).unwrap();
/// assert!(test.reject && test.df > 9.0 && test.df < 10.0);
/// ```
pub fn welch_t_test<T, U>(
    a: &[T],
    b: &[U],
    alternative: Alternative,
    margin: TestMargin,
    alpha: f64,
) -> Result<TTest, StatsError>
where
    T: Copy + Into<Option<f64>>,
    U: Copy + Into<Option<f64>>,
{
    check_alpha(alpha)?;
    let (values_a, absent_a) = present(a, 0)?;
    let (values_b, absent_b) = present(b, 1)?;
    for (sample, values) in [&values_a, &values_b].into_iter().enumerate() {
        if values.len() < 2 {
            return Err(StatsError::TooFewValues {
                sample,
                n: values.len(),
            });
        }
    }
    let (n_a, n_b) = (values_a.len(), values_b.len());
    let (mean_a, squares_a) = mean_and_squares(&values_a)?;
    let (mean_b, squares_b) = mean_and_squares(&values_b)?;
    let d0 = margin_value(margin, mean_b)?;
    if squares_a == 0.0 && squares_b == 0.0 {
        return Err(StatsError::ConstantSamples { mean_a, mean_b });
    }
    // Squared standard errors of each mean.
    let se2_a = squares_a / (n_a - 1) as f64 / n_a as f64;
    let se2_b = squares_b / (n_b - 1) as f64 / n_b as f64;
    let se2 = se2_a + se2_b;
    let df = se2 * se2 / (se2_a * se2_a / (n_a - 1) as f64 + se2_b * se2_b / (n_b - 1) as f64);
    conclude(TTestInputs {
        design: Design::Welch {
            n_a,
            n_b,
            absent_a,
            absent_b,
        },
        alternative,
        margin,
        d0,
        mean_a,
        mean_b,
        mean_difference: mean_a - mean_b,
        standard_error: se2.sqrt(),
        df,
        alpha,
    })
}

/// What both t-tests hand to [`conclude`].
struct TTestInputs {
    design: Design,
    alternative: Alternative,
    margin: TestMargin,
    d0: f64,
    mean_a: f64,
    mean_b: f64,
    mean_difference: f64,
    standard_error: f64,
    df: f64,
    alpha: f64,
}

/// t, critical value, p-value and decision from the sample quantities (see [`TTest`]).
fn conclude(inputs: TTestInputs) -> Result<TTest, StatsError> {
    let TTestInputs {
        design,
        alternative,
        margin,
        d0,
        mean_a,
        mean_b,
        mean_difference,
        standard_error,
        df,
        alpha,
    } = inputs;
    // `Less` tests a shortfall of more than D_0: the boundary of H0 is −D_0 (M7.4).
    let boundary = match alternative {
        Alternative::Greater | Alternative::TwoSided => d0,
        Alternative::Less => -d0,
    };
    let t = (mean_difference - boundary) / standard_error;
    if !t.is_finite() || !df.is_finite() || df <= 0.0 {
        return Err(StatsError::Overflow);
    }
    let distribution = students_t(df);
    let (t_critical, p_value) = match alternative {
        Alternative::Greater => (distribution.inverse_cdf(1.0 - alpha), distribution.sf(t)),
        // −t(1 − α) rather than t(α), so that the two one-sided critical values are exact
        // mirror images.
        Alternative::Less => (-distribution.inverse_cdf(1.0 - alpha), distribution.cdf(t)),
        Alternative::TwoSided => (
            distribution.inverse_cdf(1.0 - alpha / 2.0),
            (2.0 * distribution.sf(t.abs())).min(1.0),
        ),
    };
    Ok(TTest {
        design,
        alternative,
        margin,
        d0,
        mean_a,
        mean_b,
        mean_difference,
        standard_error,
        t,
        df,
        alpha,
        t_critical,
        p_value,
        reject: p_value < alpha,
    })
}

impl TTest {
    /// The outcome in words, for reports: `measure` names the measure (e.g. `"eta_total"`),
    /// `a` and `b` the two samples (e.g. variant names; `b` is the baseline).
    ///
    /// The claim is H1 stated plainly: "exceeds that of b [by more than D_0]" (`Greater`),
    /// "falls short of that of b [by more than D_0]" (`Less`), "differs from that of b"
    /// (`TwoSided`, or "… minus that of b differs from D_0" with a margin). A rejection asserts
    /// the claim; a retention says the evidence is insufficient, never that H0 is proven.
    pub fn verdict(&self, measure: &str, a: &str, b: &str) -> String {
        let by_margin = if self.d0 == 0.0 {
            String::new()
        } else {
            format!(" by more than {}", self.margin_text(b))
        };
        let claim = match self.alternative {
            Alternative::Greater => {
                format!("mean {measure} of {a:?} exceeds that of {b:?}{by_margin}")
            }
            Alternative::Less => {
                format!("mean {measure} of {a:?} falls short of that of {b:?}{by_margin}")
            }
            Alternative::TwoSided if self.d0 == 0.0 => {
                format!("mean {measure} of {a:?} differs from that of {b:?}")
            }
            Alternative::TwoSided => format!(
                "mean {measure} of {a:?} minus that of {b:?} differs from {}",
                self.margin_text(b)
            ),
        };
        let left_out = match self.design {
            Design::Paired { dropped: 0, .. } => String::new(),
            Design::Paired { pairs, dropped } => format!(
                "; {dropped} of {} pairs dropped for an absent value",
                pairs + dropped
            ),
            Design::Welch {
                absent_a, absent_b, ..
            } => {
                let counts: Vec<String> = [(absent_a, a), (absent_b, b)]
                    .into_iter()
                    .filter(|(count, _)| *count > 0)
                    .map(|(count, name)| format!("{count} of {name:?}"))
                    .collect();
                if counts.is_empty() {
                    String::new()
                } else {
                    format!("; absent values left out: {}", counts.join(", "))
                }
            }
        };
        format!(
            "{}{claim} ({}, {}{left_out})",
            decision(self.reject, self.alpha),
            t_comparison(self.alternative, self.t, self.t_critical, self.reject),
            p_text(self.p_value, self.alpha, self.reject),
        )
    }

    /// D_0 as the user gave it: an absolute number, or a percentage of the baseline mean.
    fn margin_text(&self, b: &str) -> String {
        match self.margin {
            TestMargin::Absolute(d0) => format!("{d0}"),
            TestMargin::FractionOfBaseline(fraction) => {
                format!("{}% of the {b:?} mean", trimmed(fraction * 100.0, 4))
            }
        }
    }
}

/// A team's fairness test (MODEL M7.3): one-way ANOVA over its agents, or a paired two-sided
/// t-test with D_0 = 0 over runs when the team has exactly two agents (the paper's §4.1).
///
/// # Example
///
/// ```
/// use hgsim::experiment::stats::{fairness_test, Fairness};
///
/// // Effectiveness of two gatherers in four runs; the second never moved in run 2.
/// let gatherers = [
///     vec![Some(0.011), Some(0.012), Some(0.010), Some(0.013)],
///     vec![Some(0.012), Some(0.011), None, Some(0.012)],
/// ];
/// let fairness = fairness_test(&gatherers, 0.05).unwrap();
/// assert!(matches!(fairness, Fairness::PairedT(_)));
/// assert_eq!(fairness.test_name(), "paired_t");
/// assert!(!fairness.reject());
/// assert!(fairness.verdict("eta", "gatherers").starts_with(
///     "retain H0 at α = 0.05: insufficient evidence that mean eta differs between the 2 gatherers"
/// ));
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "test", rename_all = "snake_case")]
pub enum Fairness {
    Anova(Anova),
    PairedT(TTest),
}

/// The fairness test of a team (MODEL M7.3): `agents[i][k]` is agent `i`'s value in run `k`.
///
/// A team of one agent gives [`StatsError::TooFewGroups`]. With two agents the runs pair
/// their values, so both must have the same number of runs.
pub fn fairness_test<G, T>(agents: &[G], alpha: f64) -> Result<Fairness, StatsError>
where
    G: AsRef<[T]>,
    T: Copy + Into<Option<f64>>,
{
    match agents {
        [first, second] => paired_t_test(
            first.as_ref(),
            second.as_ref(),
            Alternative::TwoSided,
            TestMargin::Absolute(0.0),
            alpha,
        )
        .map(Fairness::PairedT),
        _ => one_way_anova(agents, alpha).map(Fairness::Anova),
    }
}

impl Fairness {
    /// `"anova"` or `"paired_t"`, as in the serialized `test` tag.
    pub fn test_name(&self) -> &'static str {
        match self {
            Fairness::Anova(_) => "anova",
            Fairness::PairedT(_) => "paired_t",
        }
    }

    /// F or t.
    pub fn statistic(&self) -> f64 {
        match self {
            Fairness::Anova(anova) => anova.f,
            Fairness::PairedT(test) => test.t,
        }
    }

    /// Critical F, or two-sided critical t (compare with |t|).
    pub fn critical(&self) -> f64 {
        match self {
            Fairness::Anova(anova) => anova.f_critical,
            Fairness::PairedT(test) => test.t_critical,
        }
    }

    pub fn p_value(&self) -> f64 {
        match self {
            Fairness::Anova(anova) => anova.p_value,
            Fairness::PairedT(test) => test.p_value,
        }
    }

    /// Whether the team is found unfair: H0 (equal means) rejected.
    pub fn reject(&self) -> bool {
        match self {
            Fairness::Anova(anova) => anova.reject,
            Fairness::PairedT(test) => test.reject,
        }
    }

    /// The outcome in words: `measure` e.g. `"eta"`, `team` the agents in the plural.
    pub fn verdict(&self, measure: &str, team: &str) -> String {
        match self {
            Fairness::Anova(anova) => anova.verdict(measure, team),
            Fairness::PairedT(test) => {
                let dropped = match test.design {
                    Design::Paired { pairs, dropped } if dropped > 0 => format!(
                        "; {dropped} of {} runs dropped for an absent value",
                        pairs + dropped
                    ),
                    _ => String::new(),
                };
                format!(
                    "{}mean {measure} differs between the 2 {team} ({}, {}{dropped})",
                    decision(test.reject, test.alpha),
                    t_comparison(test.alternative, test.t, test.t_critical, test.reject),
                    p_text(test.p_value, test.alpha, test.reject),
                )
            }
        }
    }
}

/// The opening of a verdict; a retained H0 is not claimed to be true.
fn decision(reject: bool, alpha: f64) -> String {
    if reject {
        format!("reject H0 at α = {alpha}: ")
    } else {
        format!("retain H0 at α = {alpha}: insufficient evidence that ")
    }
}

/// "t = 2.31 > 1.65", "t = -2.31 < -1.65" or "|t| = 2.31 > 1.97"; the relation shown is the
/// decision's, so the text never contradicts the headline.
fn t_comparison(alternative: Alternative, t: f64, critical: f64, reject: bool) -> String {
    let (name, value, relation) = match (alternative, reject) {
        (Alternative::Greater, true) => ("t", t, ">"),
        (Alternative::Greater, false) => ("t", t, "≤"),
        (Alternative::Less, true) => ("t", t, "<"),
        (Alternative::Less, false) => ("t", t, "≥"),
        (Alternative::TwoSided, true) => ("|t|", t.abs(), ">"),
        (Alternative::TwoSided, false) => ("|t|", t.abs(), "≤"),
    };
    let (value, critical) = comparison_texts(value, critical, reject);
    format!("{name} = {value} {relation} {critical}")
}

/// A statistic and its critical value with 2 decimals, or more (up to 9) when a strict
/// relation between them would otherwise show two equal numbers ("1.65 > 1.65").
fn comparison_texts(value: f64, critical: f64, strict: bool) -> (String, String) {
    let mut decimals = 2;
    loop {
        let texts = (fixed(value, decimals), fixed(critical, decimals));
        if !strict || texts.0 != texts.1 || decimals >= 9 {
            return texts;
        }
        decimals += 1;
    }
}

fn fixed(x: f64, decimals: usize) -> String {
    if x.abs() >= 1e6 {
        format!("{x:.decimals$e}")
    } else {
        format!("{x:.decimals$}")
    }
}

/// "p = …" with 2 significant digits, or more (up to 6) when the rounded number would sit on
/// the other side of α than the decision (`reject` iff p < α): "p = 0.0496", not "p = 0.050".
fn p_text(p: f64, alpha: f64, reject: bool) -> String {
    if p == 0.0 {
        // Underflow: the exact p-value is positive but below f64's range.
        return "p ≈ 0".to_string();
    }
    let mut digits = 2;
    loop {
        let text = significant(p, digits);
        let shown: f64 = text.parse().unwrap_or(p);
        if (shown < alpha) == reject || digits >= 6 {
            return format!("p = {text}");
        }
        digits += 1;
    }
}

/// A positive number with `digits` significant digits: fixed notation from 0.001 up,
/// scientific below.
fn significant(x: f64, digits: usize) -> String {
    if x < 1e-3 {
        format!("{x:.*e}", digits - 1)
    } else {
        let decimals = (digits as i32 - 1 - x.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    }
}

/// `x` with at most `decimals` decimals and no trailing zeros: 15.000000000000002 → "15".
fn trimmed(x: f64, decimals: usize) -> String {
    let text = format!("{x:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALPHA: f64 = 0.05;
    const NO_MARGIN: TestMargin = TestMargin::Absolute(0.0);

    fn paired(a: &[f64], b: &[f64], alternative: Alternative, margin: TestMargin) -> TTest {
        paired_t_test(a, b, alternative, margin, ALPHA).unwrap()
    }

    #[test]
    fn constant_sample_has_exact_mean_and_zero_squares() {
        // 0.1 + 0.1 + 0.1 = 0.30000000000000004: a plain sum would make the mean inexact
        // and the variance positive.
        assert_eq!(mean_and_squares(&[0.1, 0.1, 0.1]), Ok((0.1, 0.0)));
    }

    #[test]
    fn overflowing_values_are_an_error_not_nan() {
        assert_eq!(
            Summary::of(&[f64::MAX, -f64::MAX]),
            Err(StatsError::Overflow)
        );
    }

    #[test]
    fn summary_of_nothing_and_of_one_value() {
        let empty = Summary::of::<f64>(&[]).unwrap();
        assert_eq!(
            (empty.n, empty.mean, empty.sd, empty.ci95),
            (0, None, None, None)
        );
        let all_absent = Summary::of(&[None, None]).unwrap();
        assert_eq!(
            (all_absent.n, all_absent.absent, all_absent.mean),
            (0, 2, None)
        );
        let one = Summary::of(&[Some(2.5)]).unwrap();
        assert_eq!(
            (one.n, one.mean, one.sd, one.ci95),
            (1, Some(2.5), None, None)
        );
    }

    #[test]
    fn summary_of_constant_sample_has_a_point_interval() {
        let s = Summary::of(&[0.3, 0.3, 0.3, 0.3]).unwrap();
        assert_eq!(
            (s.mean, s.sd, s.ci95),
            (Some(0.3), Some(0.0), Some((0.3, 0.3)))
        );
    }

    #[test]
    fn summary_serializes_interval_as_array_and_absence_as_null() {
        let s = Summary::of(&[1.0, 2.0, 3.0]).unwrap();
        let json = serde_json::to_value(s).unwrap();
        assert_eq!(json["ci95"].as_array().map(Vec::len), Some(2));
        assert_eq!(json["sd"], serde_json::json!(1.0));
        let empty = serde_json::to_string(&Summary::of::<f64>(&[]).unwrap()).unwrap();
        assert_eq!(
            empty,
            r#"{"n":0,"absent":0,"mean":null,"sd":null,"ci95":null}"#
        );
    }

    #[test]
    fn non_finite_values_are_reported_with_their_place() {
        assert_eq!(
            Summary::of(&[Some(1.0), None, Some(f64::NAN)]),
            Err(StatsError::NonFinite {
                sample: 0,
                index: 2
            })
        );
        assert_eq!(
            one_way_anova(&[vec![1.0, 2.0], vec![3.0, f64::INFINITY]], ALPHA).unwrap_err(),
            StatsError::NonFinite {
                sample: 1,
                index: 1
            }
        );
        // Reported even when the other value of its pair is absent.
        let a = [Some(1.0), Some(f64::NAN), Some(2.0), Some(4.0)];
        let b = [Some(1.5), None, Some(2.0), Some(3.0)];
        assert_eq!(
            paired_t_test(&a, &b, Alternative::TwoSided, NO_MARGIN, ALPHA).unwrap_err(),
            StatsError::NonFinite {
                sample: 0,
                index: 1
            }
        );
    }

    #[test]
    fn anova_degenerate_inputs_are_errors() {
        let none: [Vec<f64>; 0] = [];
        assert_eq!(
            one_way_anova(&none, ALPHA),
            Err(StatsError::TooFewGroups { groups: 0 })
        );
        assert_eq!(
            one_way_anova(&[vec![1.0, 2.0]], ALPHA),
            Err(StatsError::TooFewGroups { groups: 1 })
        );
        assert_eq!(
            one_way_anova(&[vec![Some(1.0), Some(2.0)], vec![None, None]], ALPHA),
            Err(StatsError::EmptyGroup { group: 1 })
        );
        assert_eq!(
            one_way_anova(&[vec![], vec![1.0]], ALPHA),
            Err(StatsError::EmptyGroup { group: 0 })
        );
        assert_eq!(
            one_way_anova(&[vec![1.0], vec![2.0], vec![4.0]], ALPHA),
            Err(StatsError::NoWithinGroupFreedom {
                observations: 3,
                groups: 3
            })
        );
        assert_eq!(
            one_way_anova(&[vec![1.0, 1.0], vec![2.0, 2.0, 2.0]], ALPHA),
            Err(StatsError::NoWithinGroupVariance)
        );
        assert_eq!(
            one_way_anova(&[vec![0.7, 0.7], vec![0.7], vec![0.7, 0.7, 0.7]], ALPHA),
            Err(StatsError::AllValuesEqual)
        );
        for alpha in [0.0, 1.0, -0.5, f64::NAN] {
            assert!(matches!(
                one_way_anova(&[vec![1.0, 2.0], vec![3.0, 5.0]], alpha),
                Err(StatsError::InvalidAlpha(_))
            ));
        }
    }

    #[test]
    fn anova_with_a_single_value_in_one_group_works() {
        // Unequal sizes down to 1: only the total within-group df must be positive.
        let anova = one_way_anova(&[vec![1.0], vec![2.0, 4.0]], ALPHA).unwrap();
        assert_eq!((anova.df_between, anova.df_within), (1, 1));
        // SS_between = 1 * (1 - 7/3)^2 + 2 * (3 - 7/3)^2 = 8/3, SS_within = 2, F = 4/3.
        assert!((anova.f - 4.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn anova_verdict_on_rejection_counts_absent_values() {
        let groups = [
            vec![Some(1.0), Some(1.2), None, Some(0.9)],
            vec![Some(3.0), Some(3.1), Some(2.8), Some(3.3)],
        ];
        let anova = one_way_anova(&groups, ALPHA).unwrap();
        assert_eq!((anova.absent, anova.group_sizes.clone()), (1, vec![3, 4]));
        assert!(anova.reject);
        let verdict = anova.verdict("eta", "gatherers");
        assert!(
            verdict.starts_with(
                "reject H0 at α = 0.05: mean eta differs between the 2 gatherers (F = "
            ),
            "{verdict}"
        );
        assert!(verdict.ends_with("; 1 absent value left out)"), "{verdict}");
    }

    #[test]
    fn paired_degenerate_inputs_are_errors() {
        assert_eq!(
            paired_t_test(&[1.0, 2.0], &[1.0], Alternative::Greater, NO_MARGIN, ALPHA),
            Err(StatsError::LengthMismatch { a: 2, b: 1 })
        );
        assert_eq!(
            paired_t_test(
                &[Some(1.0), None, Some(3.0)],
                &[Some(2.0), Some(1.0), None],
                Alternative::Greater,
                NO_MARGIN,
                ALPHA
            ),
            Err(StatsError::TooFewPairs {
                pairs: 1,
                dropped: 2
            })
        );
        for margin in [
            TestMargin::Absolute(-0.1),
            TestMargin::Absolute(f64::NAN),
            TestMargin::FractionOfBaseline(-0.15),
        ] {
            assert!(matches!(
                paired_t_test(
                    &[1.0, 2.0, 4.0],
                    &[1.0, 1.5, 2.0],
                    Alternative::Greater,
                    margin,
                    ALPHA
                ),
                Err(StatsError::InvalidMargin(_))
            ));
        }
    }

    /// Zero variance of the differences is an explicit error (documented at
    /// [`StatsError::ConstantDifferences`]): t would be ±∞ or 0/0.
    #[test]
    fn constant_differences_are_an_explicit_error() {
        let b = [1.0, 2.0, 3.0, 4.0];
        let same = paired_t_test(&b, &b, Alternative::TwoSided, NO_MARGIN, ALPHA);
        assert_eq!(
            same,
            Err(StatsError::ConstantDifferences {
                pairs: 4,
                difference: 0.0
            })
        );
        let shifted = [1.5, 2.5, 3.5, 4.5];
        for alternative in [
            Alternative::Greater,
            Alternative::Less,
            Alternative::TwoSided,
        ] {
            assert_eq!(
                paired_t_test(
                    &shifted,
                    &b,
                    alternative,
                    TestMargin::FractionOfBaseline(0.1),
                    ALPHA
                ),
                Err(StatsError::ConstantDifferences {
                    pairs: 4,
                    difference: 0.5
                })
            );
        }
        assert_eq!(
            StatsError::ConstantDifferences {
                pairs: 4,
                difference: 0.5
            }
            .to_string(),
            "all 4 paired differences equal 0.5: no variance, so no t-test"
        );
    }

    #[test]
    fn welch_degenerate_inputs_are_errors() {
        assert_eq!(
            welch_t_test(
                &[1.0, 2.0],
                &[Some(3.0), None],
                Alternative::Greater,
                NO_MARGIN,
                ALPHA
            ),
            Err(StatsError::TooFewValues { sample: 1, n: 1 })
        );
        assert_eq!(
            welch_t_test(
                &[1.0, 1.0],
                &[2.0, 2.0, 2.0],
                Alternative::Less,
                NO_MARGIN,
                ALPHA
            ),
            Err(StatsError::ConstantSamples {
                mean_a: 1.0,
                mean_b: 2.0
            })
        );
        // One constant sample is fine: the other carries the variance.
        let test = welch_t_test(
            &[1.0, 1.0],
            &[2.0, 3.0, 4.0],
            Alternative::Less,
            NO_MARGIN,
            ALPHA,
        )
        .unwrap();
        assert_eq!(test.df, 2.0);
    }

    #[test]
    fn greater_and_less_mirror_each_other() {
        let a = [3.1, 2.9, 3.6, 3.3, 2.8, 3.4];
        let b = [2.7, 2.8, 3.0, 3.1, 2.9, 2.6];
        let margin = TestMargin::Absolute(0.2);
        let greater = paired(&a, &b, Alternative::Greater, margin);
        let less = paired(&b, &a, Alternative::Less, margin);
        assert!((greater.t + less.t).abs() < 1e-12);
        assert!((greater.p_value - less.p_value).abs() < 1e-15);
        assert_eq!(greater.t_critical, -less.t_critical);
        assert_eq!(greater.reject, less.reject);
        // The two-sided p doubles the smaller one-sided p.
        let two_sided = paired(&a, &b, Alternative::TwoSided, margin);
        assert!(greater.p_value < 0.5);
        assert!((two_sided.p_value - 2.0 * greater.p_value).abs() < 1e-15);
        // On the same order of samples, Less tests the boundary −D_0 and Greater +D_0: their
        // t differ by 2 D_0 / se.
        let less_same_order = paired(&a, &b, Alternative::Less, margin);
        let expected_gap = 0.4 / greater.standard_error;
        assert!((less_same_order.t - greater.t - expected_gap).abs() < 1e-9);
    }

    #[test]
    fn verdicts_state_each_alternative() {
        let a = [3.1, 2.9, 3.6, 3.3, 2.8, 3.4];
        let b = [2.7, 2.8, 3.0, 3.1, 2.9, 2.6];
        let greater = paired(&a, &b, Alternative::Greater, NO_MARGIN);
        assert_eq!(
            greater.verdict("eta_total", "eg", "nearest"),
            format!(
                "reject H0 at α = 0.05: mean eta_total of \"eg\" exceeds that of \"nearest\" \
                 (t = {:.2} > {:.2}, p = {})",
                greater.t,
                greater.t_critical,
                significant(greater.p_value, 2)
            )
        );
        let retained = paired(&a, &b, Alternative::Greater, TestMargin::Absolute(0.5));
        assert!(!retained.reject);
        assert!(retained.verdict("eta_total", "eg", "nearest").starts_with(
            "retain H0 at α = 0.05: insufficient evidence that mean eta_total of \"eg\" exceeds \
             that of \"nearest\" by more than 0.5 (t = -"
        ));
        let less = paired(
            &a,
            &b,
            Alternative::Less,
            TestMargin::FractionOfBaseline(0.125),
        );
        assert!(less.verdict("cost_total", "eg", "nearest").starts_with(
            "retain H0 at α = 0.05: insufficient evidence that mean cost_total of \"eg\" falls \
             short of that of \"nearest\" by more than 12.5% of the \"nearest\" mean (t = "
        ));
        assert!(less.verdict("cost_total", "eg", "nearest").contains(" ≥ -"));
        // The same data two-sided: p doubles past α (0.029 one-sided, 0.058 two-sided).
        let two_sided = paired(&a, &b, Alternative::TwoSided, NO_MARGIN);
        assert!(greater.p_value < ALPHA && two_sided.p_value > ALPHA);
        assert_eq!(
            two_sided.verdict("eta_total", "eg", "nearest"),
            format!(
                "retain H0 at α = 0.05: insufficient evidence that mean eta_total of \"eg\" \
                 differs from that of \"nearest\" (|t| = {:.2} ≤ {:.2}, p = 0.058)",
                two_sided.t, two_sided.t_critical
            )
        );
        let shifted = paired(&a, &b, Alternative::TwoSided, TestMargin::Absolute(0.1));
        assert!(shifted.verdict("eta_total", "eg", "nearest").contains(
            "mean eta_total of \"eg\" minus that of \"nearest\" differs from 0.1 (|t| = "
        ));
        // Names are quoted with escapes, so that a quote in a name cannot end the quotation.
        assert!(greater
            .verdict("eta", "say \"hi\"", "b")
            .contains(r#""say \"hi\"""#));
    }

    #[test]
    fn welch_verdict_counts_absent_values_per_sample() {
        let a = [Some(3.1), None, Some(3.6), Some(3.3), None];
        let b = [Some(2.7), Some(2.8), None, Some(3.1)];
        let test = welch_t_test(&a, &b, Alternative::Greater, NO_MARGIN, ALPHA).unwrap();
        assert!(test
            .verdict("eta", "six", "four")
            .ends_with("; absent values left out: 2 of \"six\", 1 of \"four\")"));
    }

    #[test]
    fn fairness_needs_two_agents() {
        assert_eq!(
            fairness_test(&[vec![0.1, 0.2]], ALPHA),
            Err(StatsError::TooFewGroups { groups: 1 })
        );
        let three = fairness_test(&[[1.0, 2.0], [2.0, 3.5], [1.5, 2.0]], ALPHA).unwrap();
        assert_eq!(three.test_name(), "anova");
        let json = serde_json::to_value(&three).unwrap();
        assert_eq!(json["test"], "anova");
    }

    #[test]
    fn t_test_serializes_to_plain_numbers() {
        let test = paired(
            &[1.0, 2.0, 4.0],
            &[1.0, 1.5, 2.0],
            Alternative::Less,
            NO_MARGIN,
        );
        let json = serde_json::to_value(&test).unwrap();
        assert_eq!(
            json["design"],
            serde_json::json!({"design": "paired", "pairs": 3, "dropped": 0})
        );
        assert_eq!(json["alternative"], "Less");
        for field in ["d0", "mean_difference", "t", "df", "t_critical", "p_value"] {
            assert!(json[field].is_f64(), "{field} is {:?}", json[field]);
        }
    }

    #[test]
    fn p_values_show_two_digits_unless_that_contradicts_the_decision() {
        assert_eq!(p_text(0.75, ALPHA, false), "p = 0.75");
        assert_eq!(p_text(1.0, ALPHA, false), "p = 1.0");
        assert_eq!(p_text(0.011, ALPHA, true), "p = 0.011");
        assert_eq!(p_text(0.0023987, ALPHA, true), "p = 0.0024");
        assert_eq!(p_text(1.955e-7, ALPHA, true), "p = 2.0e-7");
        assert_eq!(p_text(0.0, ALPHA, true), "p ≈ 0");
        // 0.0496 rounds to 0.050, which is not below α: more digits.
        assert_eq!(p_text(0.0496, ALPHA, true), "p = 0.0496");
        assert_eq!(p_text(0.04996, ALPHA, true), "p = 0.04996");
        // 0.0504 rounds to 0.050 = α, consistent with retaining (p ≥ α).
        assert_eq!(p_text(0.0504, ALPHA, false), "p = 0.050");
    }

    #[test]
    fn strict_comparisons_never_show_equal_numbers() {
        assert_eq!(
            comparison_texts(1.6542, 1.6538, true),
            ("1.6542".to_string(), "1.6538".to_string())
        );
        assert_eq!(
            comparison_texts(1.6542, 1.6538, false),
            ("1.65".to_string(), "1.65".to_string())
        );
        assert_eq!(fixed(12_345_678.0, 2), "1.23e7");
        assert_eq!(trimmed(0.15 * 100.0, 4), "15");
        assert_eq!(trimmed(12.5, 4), "12.5");
        assert_eq!(trimmed(100.0, 4), "100");
    }
}
