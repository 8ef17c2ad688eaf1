//! The statistics module against values computed independently (MODEL M7.3, M7.4).
//!
//! Expected numbers come from three places, each noted at its test:
//! - exact textbook arithmetic (a worked example whose F or sd is a fraction);
//! - `/work/shared/STACK.md`, which records two statrs quantiles checked to 9 digits;
//! - SciPy 1.17.1 (NumPy 2.4.6) on Python 3.11: `scipy.stats.f_oneway`, `ttest_rel`,
//!   `ttest_1samp` (for a margin: H0 mean(a − b) = D_0 is `ttest_1samp(a - b, popmean=D_0)`),
//!   `ttest_ind(..., equal_var=False)`, `t.ppf`, `f.ppf`, printed with `repr(float(x))`.
//!
//! Every comparison is to a relative 1e-9.

use hgsim::experiment::stats::{
    fairness_test, one_way_anova, paired_t_test, welch_t_test, Alternative, Design, Fairness,
    Summary, TestMargin,
};

#[track_caller]
fn close(actual: f64, expected: f64) {
    let tolerance = 1e-9 * expected.abs().max(1e-300);
    assert!(
        (actual - expected).abs() <= tolerance,
        "got {actual:e}, expected {expected:e} (difference {:e})",
        actual - expected
    );
}

// --- Summary -----------------------------------------------------------------------------

/// The textbook sample 2, 4, 4, 4, 5, 5, 7, 9: mean 5, sum of squares 32, sd = √(32/7).
/// Interval: `m ± t.ppf(0.975, 7) * s / sqrt(8)` in SciPy.
#[test]
fn summary_of_textbook_sample() {
    let s = Summary::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).unwrap();
    assert_eq!((s.n, s.absent), (8, 0));
    assert_eq!(s.mean, Some(5.0));
    close(s.sd.unwrap(), (32.0_f64 / 7.0).sqrt());
    close(s.sd.unwrap(), 2.138089935299395);
    let (low, high) = s.ci95.unwrap();
    close(low, 3.21251208176379);
    close(high, 6.787487918236209);
    // t.ppf(0.975, 7) = 2.364624251592784
    close(
        (high - low) / 2.0 * 8.0_f64.sqrt() / s.sd.unwrap(),
        2.364624251592784,
    );
}

/// n = 397, so the interval uses t(0.975; 396) = 1.965972608 (STACK.md; SciPy:
/// 1.9659726084695506). Values `((37 i) mod 101) / 100` for i = 0 … 396.
#[test]
fn summary_interval_uses_t_with_n_minus_1_df() {
    let values: Vec<f64> = (0..397).map(|i| ((37 * i) % 101) as f64 / 100.0).collect();
    let s = Summary::of(&values).unwrap();
    close(s.mean.unwrap(), 0.4992947103274559);
    close(s.sd.unwrap(), 0.2925376714016853);
    let (low, high) = s.ci95.unwrap();
    close(low, 0.47043021229561377);
    close(high, 0.5281592083592981);
    let quantile = (high - low) / 2.0 * 397.0_f64.sqrt() / s.sd.unwrap();
    assert!((quantile - 1.965972608).abs() < 1e-9);
}

/// Absent values are left out (M6.1): the summary of 0.25, 0.75, 0.5, 1.0 (SciPy, df 3).
#[test]
fn summary_leaves_out_absent_values() {
    let s = Summary::of(&[Some(0.25), None, Some(0.75), None, Some(0.5), Some(1.0)]).unwrap();
    assert_eq!((s.n, s.absent), (4, 2));
    close(s.mean.unwrap(), 0.625);
    close(s.sd.unwrap(), 0.3227486121839514);
    let (low, high) = s.ci95.unwrap();
    close(low, 0.11143493580986985);
    close(high, 1.1385650641901301);
}

/// Two values: df = 1, t(0.975; 1) = 12.706204736174694 (SciPy), the hardest quantile.
#[test]
fn summary_of_two_values() {
    let s = Summary::of(&[1.0, 2.0]).unwrap();
    let (low, high) = s.ci95.unwrap();
    close(low, -4.853102368087347);
    close(high, 7.853102368087347);
}

// --- ANOVA -------------------------------------------------------------------------------

/// Wikipedia's "One-way analysis of variance" worked example: SS_between = 84, SS_within =
/// 68, df (2, 15), so F = 42 / (68/15) = 630/68 exactly. SciPy: F = 9.264705882352942,
/// p = 0.0023987773293929083, f.ppf(0.95, 2, 15) = 3.682320343673241.
#[test]
fn anova_textbook_example() {
    let groups = [
        [6.0, 8.0, 4.0, 5.0, 3.0, 4.0],
        [8.0, 12.0, 9.0, 11.0, 6.0, 8.0],
        [13.0, 9.0, 11.0, 8.0, 7.0, 12.0],
    ];
    let anova = one_way_anova(&groups, 0.05).unwrap();
    assert_eq!(anova.group_means, vec![5.0, 9.0, 10.0]);
    close(anova.grand_mean, 8.0);
    close(anova.ss_between, 84.0);
    close(anova.ss_within, 68.0);
    assert_eq!((anova.df_between, anova.df_within), (2, 15));
    close(anova.f, 630.0 / 68.0);
    close(anova.p_value, 0.0023987773293929083);
    close(anova.f_critical, 3.682320343673241);
    assert!(anova.reject);
}

/// Four groups of sizes 5, 7, 4, 6 (η-like values). SciPy `f_oneway`: F = 7.103282318746297,
/// p = 0.0023897876659292063; f.ppf(0.95, 3, 18) = 3.1599075898007243,
/// f.ppf(0.99, 3, 18) = 5.0918895204140115.
#[test]
fn anova_unequal_group_sizes() {
    let groups: [&[f64]; 4] = [
        &[0.0121, 0.0098, 0.0134, 0.0110, 0.0127],
        &[0.0102, 0.0091, 0.0119, 0.0088, 0.0105, 0.0097, 0.0111],
        &[0.0140, 0.0131, 0.0125, 0.0138],
        &[0.0109, 0.0122, 0.0101, 0.0116, 0.0094, 0.0120],
    ];
    let anova = one_way_anova(&groups, 0.05).unwrap();
    assert_eq!(anova.group_sizes, vec![5, 7, 4, 6]);
    for (mean, expected) in anova.group_means.iter().zip([
        0.0118,
        0.010185714285714286,
        0.013349999999999999,
        0.011033333333333332,
    ]) {
        close(*mean, expected);
    }
    assert_eq!((anova.df_between, anova.df_within), (3, 18));
    close(anova.f, 7.103282318746297);
    close(anova.p_value, 0.0023897876659292063);
    close(anova.f_critical, 3.1599075898007243);
    assert!(anova.reject);

    let strict = one_way_anova(&groups, 0.01).unwrap();
    close(strict.f_critical, 5.0918895204140115);
    assert!(strict.reject, "p = 0.0024 < 0.01");
    let stricter = one_way_anova(&groups, 0.001).unwrap();
    assert!(!stricter.reject, "p = 0.0024 > 0.001");
}

/// The paper's design (§4.1): 4 hunters × 100 runs, df (3, 396), F(0.95; 3, 396) =
/// 2.627440770 (STACK.md; SciPy 2.627440769570364). Values `((37 i + 11 g) mod 101) / 100 +
/// 0.02 g` for agent g, run i. SciPy: F = 0.6953900404429402, p = 0.5552951147498331.
#[test]
fn anova_paper_design_four_agents_hundred_runs() {
    let agents: Vec<Vec<f64>> = (0..4)
        .map(|g| {
            (0..100)
                .map(|i| ((37 * i + 11 * g) % 101) as f64 / 100.0 + 0.02 * g as f64)
                .collect()
        })
        .collect();
    let anova = one_way_anova(&agents, 0.05).unwrap();
    assert_eq!((anova.df_between, anova.df_within), (3, 396));
    assert!((anova.f_critical - 2.627440770).abs() < 1e-9);
    close(anova.f_critical, 2.627440769570364);
    close(anova.f, 0.6953900404429402);
    close(anova.p_value, 0.5552951147498331);
    assert!(!anova.reject);
    assert_eq!(
        anova.verdict("eta", "hunters"),
        "retain H0 at α = 0.05: insufficient evidence that mean eta differs among the 4 \
         hunters (F = 0.70 ≤ 2.63, p = 0.56)"
    );
    let fairness = fairness_test(&agents, 0.05).unwrap();
    assert_eq!(fairness.test_name(), "anova");
    close(fairness.statistic(), 0.6953900404429402);
    close(fairness.critical(), 2.627440769570364);
    close(fairness.p_value(), 0.5552951147498331);
}

// --- Paired t-test -----------------------------------------------------------------------

/// Twelve runs of two variants (η-like values); `b` is the baseline.
const A: [f64; 12] = [
    0.0112, 0.0125, 0.0101, 0.0130, 0.0118, 0.0122, 0.0109, 0.0127, 0.0115, 0.0121, 0.0119, 0.0124,
];
const B: [f64; 12] = [
    0.0098, 0.0104, 0.0097, 0.0109, 0.0101, 0.0100, 0.0099, 0.0108, 0.0096, 0.0103, 0.0105, 0.0102,
];

fn paired(
    a: &[f64],
    b: &[f64],
    alternative: Alternative,
    margin: TestMargin,
) -> hgsim::experiment::stats::TTest {
    paired_t_test(a, b, alternative, margin, 0.05).unwrap()
}

/// D_0 = 0: SciPy `ttest_rel(a, b, alternative=…)`: t = 10.654339140872867 for all three;
/// p two-sided 3.910432577633406e-07, greater 1.955216288816703e-07, less
/// 0.9999998044783711. t.ppf(0.975, 11) = 2.200985160091639, t.ppf(0.95, 11) =
/// 1.7958848187040433. A one-sided p computed as two-sided would be twice as large.
#[test]
fn paired_without_margin_matches_ttest_rel() {
    let two_sided = paired(&A, &B, Alternative::TwoSided, TestMargin::Absolute(0.0));
    close(two_sided.mean_difference, 0.001675);
    close(two_sided.t, 10.654339140872867);
    assert_eq!(two_sided.df, 11.0);
    close(two_sided.p_value, 3.910432577633406e-07);
    close(two_sided.t_critical, 2.200985160091639);
    assert!(two_sided.reject);

    let greater = paired(&A, &B, Alternative::Greater, TestMargin::Absolute(0.0));
    close(greater.t, 10.654339140872867);
    close(greater.p_value, 1.955216288816703e-07);
    close(greater.t_critical, 1.7958848187040433);
    assert!(greater.reject);

    let less = paired(&A, &B, Alternative::Less, TestMargin::Absolute(0.0));
    close(less.t, 10.654339140872867);
    close(less.p_value, 0.9999998044783711);
    close(less.t_critical, -1.7958848187040433);
    assert!(!less.reject);
}

/// The paper's §4.3 form: H1 mean(a − b) > D_0 with D_0 = 0.15 · mean(b) = 0.0015275.
/// SciPy `ttest_1samp(a - b, popmean=D0, alternative='greater')`: t = 0.9382179243455215,
/// p = 0.18413817782456576; two-sided p = 0.3682763556491315 (so a one-sided p computed as
/// two-sided fails here, as does a margin left out: t would be 10.65).
#[test]
fn paired_greater_with_fraction_of_baseline_margin() {
    let test = paired(
        &A,
        &B,
        Alternative::Greater,
        TestMargin::FractionOfBaseline(0.15),
    );
    close(test.mean_b, 0.010183333333333334);
    close(test.d0, 0.0015275);
    close(test.t, 0.9382179243455215);
    close(test.p_value, 0.18413817782456576);
    close(test.t_critical, 1.7958848187040433);
    assert!(!test.reject);
    assert_eq!(
        test.verdict("eta_total", "eg", "benchmark"),
        "retain H0 at α = 0.05: insufficient evidence that mean eta_total of \"eg\" exceeds \
         that of \"benchmark\" by more than 15% of the \"benchmark\" mean (t = 0.94 ≤ 1.80, \
         p = 0.18)"
    );

    let two_sided = paired(
        &A,
        &B,
        Alternative::TwoSided,
        TestMargin::FractionOfBaseline(0.15),
    );
    close(two_sided.t, 0.9382179243455215);
    close(two_sided.p_value, 0.3682763556491315);
}

/// `Less` (H1: mean(a − b) < −D_0) with a = B, b = A: is B short of A by more than a margin?
/// SciPy `ttest_1samp(b - a, popmean=-D0, alternative='less')`:
/// - D_0 = 0.10 · mean(A) = 0.0011858333333333332: t = -3.1114910824340174,
///   p = 0.004949550091591052 (reject). With the margin's sign wrong (popmean=+D0):
///   t = -18.197187199311717, p = 7.343521172414193e-10.
/// - D_0 = 0.15 · mean(A) = 0.0017787499999999997: t = 0.6599329467854068,
///   p = 0.7385626913268053 (retain; wrong sign would reject).
/// - D_0 = 0.001 absolute: t = -4.293539653784588, p = 0.000634804990258227.
#[test]
fn paired_less_applies_the_margin_as_minus_d0() {
    let ten = paired(
        &B,
        &A,
        Alternative::Less,
        TestMargin::FractionOfBaseline(0.10),
    );
    close(ten.d0, 0.0011858333333333332);
    close(ten.mean_difference, -0.001675);
    close(ten.t, -3.1114910824340174);
    close(ten.p_value, 0.004949550091591052);
    close(ten.t_critical, -1.7958848187040433);
    assert!(ten.reject);
    assert_eq!(
        ten.verdict("eta_total", "benchmark", "eg"),
        "reject H0 at α = 0.05: mean eta_total of \"benchmark\" falls short of that of \"eg\" \
         by more than 10% of the \"eg\" mean (t = -3.11 < -1.80, p = 0.0049)"
    );

    let fifteen = paired(
        &B,
        &A,
        Alternative::Less,
        TestMargin::FractionOfBaseline(0.15),
    );
    close(fifteen.d0, 0.0017787499999999997);
    close(fifteen.t, 0.6599329467854068);
    close(fifteen.p_value, 0.7385626913268053);
    assert!(!fifteen.reject);

    let absolute = paired(&B, &A, Alternative::Less, TestMargin::Absolute(0.001));
    close(absolute.t, -4.293539653784588);
    close(absolute.p_value, 0.000634804990258227);
    assert_eq!(
        absolute.verdict("eta_total", "benchmark", "eg"),
        "reject H0 at α = 0.05: mean eta_total of \"benchmark\" falls short of that of \"eg\" \
         by more than 0.001 (t = -4.29 < -1.80, p = 6.3e-4)"
    );

    // The same data the other way round: a − b is positive, nowhere near short by 0.001.
    // SciPy `ttest_1samp(a - b, popmean=-0.001, alternative='less')`: t = 17.015138627961147,
    // p = 0.9999999984982793.
    let reversed = paired(&A, &B, Alternative::Less, TestMargin::Absolute(0.001));
    close(reversed.t, 17.015138627961147);
    close(reversed.p_value, 0.9999999984982793);
    assert!(!reversed.reject);
}

/// Pairs 3 and 7 absent (in `a` and in `b` respectively) are dropped before anything else,
/// including the baseline mean of a fractional margin. SciPy on the 10 complete pairs:
/// D0 = 0.0015075, `ttest_1samp(a - b, popmean=D0, alternative='greater')`:
/// t = 0.5624477225623639, p = 0.2937723042000207; t.ppf(0.95, 9) = 1.833112932656237.
#[test]
fn paired_drops_incomplete_pairs() {
    let a: Vec<Option<f64>> = A
        .iter()
        .enumerate()
        .map(|(i, &x)| (i != 3).then_some(x))
        .collect();
    let b: Vec<Option<f64>> = B
        .iter()
        .enumerate()
        .map(|(i, &x)| (i != 7).then_some(x))
        .collect();
    let test = paired_t_test(
        &a,
        &b,
        Alternative::Greater,
        TestMargin::FractionOfBaseline(0.15),
        0.05,
    )
    .unwrap();
    assert_eq!(
        test.design,
        Design::Paired {
            pairs: 10,
            dropped: 2
        }
    );
    assert_eq!(test.df, 9.0);
    close(test.d0, 0.0015075);
    close(test.t, 0.5624477225623639);
    close(test.p_value, 0.2937723042000207);
    close(test.t_critical, 1.833112932656237);
    assert!(test
        .verdict("eta_total", "eg", "benchmark")
        .ends_with("(t = 0.56 ≤ 1.83, p = 0.29; 2 of 12 pairs dropped for an absent value)"));
}

/// Two gatherers over six runs: fairness is a paired two-sided test with D_0 = 0 (M7.3).
/// SciPy `ttest_rel(g1, g2)`: t = 0.385257064264709, p = 0.7158914791775361;
/// t.ppf(0.975, 5) = 2.5705818356363146.
#[test]
fn fairness_of_two_agents_is_a_paired_t_test() {
    let g1 = [0.011, 0.012, 0.010, 0.013, 0.0115, 0.0125];
    let g2 = [0.012, 0.011, 0.0105, 0.012, 0.0118, 0.0119];
    let fairness = fairness_test(&[g1, g2], 0.05).unwrap();
    let Fairness::PairedT(test) = &fairness else {
        panic!("two agents give a paired t-test, got {fairness:?}");
    };
    assert_eq!(test.alternative, Alternative::TwoSided);
    close(fairness.statistic(), 0.385257064264709);
    close(fairness.p_value(), 0.7158914791775361);
    close(fairness.critical(), 2.5705818356363146);
    assert_eq!(
        fairness.verdict("eta", "gatherers"),
        "retain H0 at α = 0.05: insufficient evidence that mean eta differs between the 2 \
         gatherers (|t| = 0.39 ≤ 2.57, p = 0.72)"
    );
}

// --- Welch -------------------------------------------------------------------------------

const WA: [f64; 7] = [0.0121, 0.0098, 0.0134, 0.0110, 0.0127, 0.0140, 0.0131];
const WB: [f64; 5] = [0.0102, 0.0091, 0.0119, 0.0088, 0.0105];

/// SciPy `ttest_ind(wa, wb, equal_var=False, alternative=…)`: t = 2.8129711231204495,
/// df = 9.610403201350941; p two-sided 0.019065663290724483, greater 0.009532831645362241,
/// less 0.9904671683546378; t.ppf(0.975, df) = 2.2404434043725256.
#[test]
fn welch_matches_ttest_ind_unequal_variances() {
    let margin = TestMargin::Absolute(0.0);
    let two_sided = welch_t_test(&WA, &WB, Alternative::TwoSided, margin, 0.05).unwrap();
    close(two_sided.t, 2.8129711231204495);
    close(two_sided.df, 9.610403201350941);
    close(two_sided.p_value, 0.019065663290724483);
    close(two_sided.t_critical, 2.2404434043725256);
    let greater = welch_t_test(&WA, &WB, Alternative::Greater, margin, 0.05).unwrap();
    close(greater.p_value, 0.009532831645362241);
    let less = welch_t_test(&WA, &WB, Alternative::Less, margin, 0.05).unwrap();
    close(less.p_value, 0.9904671683546378);
}

/// Margins in Welch's test. SciPy, shifting one sample by D_0 (which leaves the variances):
/// - Greater, D_0 = 0.10 · mean(wb) = 0.0010100000000000003:
///   `ttest_ind(wa - D0, wb, equal_var=False, alternative='greater')`: t = 1.5215616529606055,
///   p = 0.08015847718124411.
/// - Less with a = wb, b = wa, D_0 = 0.10 · mean(wa) = 0.0012300000000000002:
///   `ttest_ind(wb + D0, wa, equal_var=False, alternative='less')`: t = -1.2402645406485608,
///   p = 0.12215196512164628; t.ppf(0.95, 9.610403201350941) = 1.8199455769824864.
#[test]
fn welch_with_margins() {
    let greater = welch_t_test(
        &WA,
        &WB,
        Alternative::Greater,
        TestMargin::FractionOfBaseline(0.10),
        0.05,
    )
    .unwrap();
    close(greater.d0, 0.0010100000000000003);
    close(greater.t, 1.5215616529606055);
    close(greater.p_value, 0.08015847718124411);
    close(greater.t_critical, 1.8199455769824864);

    let with_absent: Vec<Option<f64>> = WB.iter().copied().map(Some).chain([None]).collect();
    let less = welch_t_test(
        &with_absent,
        &WA,
        Alternative::Less,
        TestMargin::FractionOfBaseline(0.10),
        0.05,
    )
    .unwrap();
    assert_eq!(
        less.design,
        Design::Welch {
            n_a: 5,
            n_b: 7,
            absent_a: 1,
            absent_b: 0
        }
    );
    close(less.d0, 0.0012300000000000002);
    close(less.t, -1.2402645406485608);
    close(less.p_value, 0.12215196512164628);
    close(less.t_critical, -1.8199455769824864);
    assert!(!less.reject);
    assert_eq!(
        less.verdict("eta_total", "four robots", "six robots"),
        "retain H0 at α = 0.05: insufficient evidence that mean eta_total of \"four robots\" \
         falls short of that of \"six robots\" by more than 10% of the \"six robots\" mean \
         (t = -1.24 ≥ -1.82, p = 0.12; absent values left out: 1 of \"four robots\")"
    );
}

// --- The paper's reported numbers ---------------------------------------------------------

/// The critical values the paper prints: F-crit 2.62 for (3, 396) (§4.1, truncated from
/// 2.627), t_{0.05} = 1.65 with 199 df (§4.3) and 1.66 with 99 df (§4.4). SciPy:
/// t.ppf(0.95, 199) = 1.6525467461665633, t.ppf(0.95, 99) = 1.6603911560169906. They come
/// out of the tests as `f_critical` and `t_critical`; here from 200 and 100 pairs.
#[test]
fn critical_values_the_paper_prints() {
    let pairs = |n: usize| -> (Vec<f64>, Vec<f64>) {
        let a = (0..n).map(|i| ((i * 37) % 101) as f64).collect();
        let b = (0..n).map(|i| ((i * 53) % 97) as f64).collect();
        (a, b)
    };
    let (a, b) = pairs(200);
    let test = paired(&a, &b, Alternative::Greater, TestMargin::Absolute(0.0));
    assert_eq!(test.df, 199.0);
    close(test.t_critical, 1.6525467461665633);
    let (a, b) = pairs(100);
    let test = paired(&a, &b, Alternative::Greater, TestMargin::Absolute(0.0));
    assert_eq!(test.df, 99.0);
    close(test.t_critical, 1.6603911560169906);
}
