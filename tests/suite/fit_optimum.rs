//! The fitted optimum of a sweep (`experiment::fit`): on synthetic data with a known optimum
//! the 95% region holds it in at least 90% of seeds; the coefficients equal numpy's `lstsq`;
//! degenerate designs give their diagnostics.

use hgsim::experiment::fit::{fit_one, fit_two, hull_contains, FitError, Kind, BOOTSTRAP_SEED};
use hgsim::rng::{RngExt, StreamRng};
use nalgebra::Point2;
use rand::SeedableRng;

/// A normal deviate by Box–Muller.
fn normal(rng: &mut StreamRng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A tilted bowl with its maximum at (3, 5): value 1 there.
fn bowl(x: f64, y: f64) -> f64 {
    let (dx, dy) = (x - 3.0, y - 5.0);
    1.0 - dx * dx / 8.0 - dy * dy / 12.0 + 0.03 * dx * dy
}

fn grid_runs(seed: u64, sd: f64, runs: usize) -> (Vec<Point2<f64>>, Vec<f64>) {
    let mut rng = StreamRng::seed_from_u64(seed);
    let mut at = Vec::new();
    let mut values = Vec::new();
    for xi in 0..7 {
        for yi in 0..9 {
            let (x, y) = (xi as f64, 1.0 + yi as f64);
            for _ in 0..runs {
                at.push(Point2::new(x, y));
                values.push(bowl(x, y) + sd * normal(&mut rng));
            }
        }
    }
    (at, values)
}

#[test]
fn two_parameter_region_covers_the_true_maximum_in_90_percent_of_seeds() {
    let seeds = 100;
    let mut covered = 0;
    for seed in 0..seeds {
        let (at, values) = grid_runs(seed, 0.3, 5);
        let fit = fit_two(&at, &values, BOOTSTRAP_SEED).unwrap();
        let s = fit.stationary.as_ref().unwrap();
        assert_eq!(s.kind, Kind::Maximum, "seed {seed}");
        let region = fit.region.as_ref().expect("a bounded region");
        let hull: Vec<Point2<f64>> = region
            .outline
            .iter()
            .map(|p| Point2::new(p[0], p[1]))
            .collect();
        if hull_contains(&hull, &Point2::new(3.0, 5.0), 0.0) {
            covered += 1;
        }
    }
    eprintln!("covered {covered} of {seeds}");
    assert!(covered >= 90, "covered {covered} of {seeds}");
}

#[test]
fn one_parameter_interval_covers_the_true_maximum_in_90_percent_of_seeds() {
    let seeds = 200;
    let mut covered = 0;
    for seed in 0..seeds {
        let mut rng = StreamRng::seed_from_u64(1000 + seed);
        let mut xs = Vec::new();
        let mut values = Vec::new();
        for j in 0..11 {
            let x = j as f64 / 10.0;
            for _ in 0..5 {
                xs.push(x);
                values.push(1.0 - 2.0 * (x - 0.4).powi(2) + 0.1 * normal(&mut rng));
            }
        }
        let fit = fit_one(&xs, &values, BOOTSTRAP_SEED).unwrap();
        assert_eq!(fit.stationary.as_ref().unwrap().kind, Kind::Maximum);
        let r = fit.region.as_ref().expect("a bounded interval");
        assert!(r.outline.is_empty() && r.lo.len() == 1);
        if r.lo[0] <= 0.4 && 0.4 <= r.hi[0] {
            covered += 1;
        }
    }
    eprintln!("covered {covered} of {seeds}");
    assert!(covered * 10 >= seeds * 9, "covered {covered} of {seeds}");
}

/// The data of `two_parameter_data` in tests/data/fit/lstsq_reference.py.
fn two_parameter_data() -> (Vec<Point2<f64>>, Vec<f64>) {
    let mut at = Vec::new();
    let mut values = Vec::new();
    let mut i = 0;
    for x in [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0f64] {
        for y in [10.0, 30.0, 50.0, 70.0, 90.0f64] {
            if x > y + 20.0 {
                continue;
            }
            for k in 0..3 {
                let v = 0.02 - 1e-6 * (x - 30.0).powi(2) - 2e-6 * (y - 60.0).powi(2)
                    + 5e-7 * x * y
                    + 0.003 * (1.7 * i as f64 + 0.3 * k as f64).sin();
                at.push(Point2::new(x, y));
                values.push(v);
                i += 1;
            }
        }
    }
    (at, values)
}

/// The data of `one_parameter_data` in tests/data/fit/lstsq_reference.py.
fn one_parameter_data() -> (Vec<f64>, Vec<f64>) {
    let mut xs = Vec::new();
    let mut values = Vec::new();
    let mut i = 0;
    for j in 0..11 {
        let x = j as f64 / 10.0;
        for _ in 0..4 {
            xs.push(x);
            values.push(0.5 + 0.8 * x - 0.9 * x * x + 0.05 * (2.3 * i as f64).cos());
            i += 1;
        }
    }
    (xs, values)
}

fn assert_close(name: &str, got: &[f64], want: &[f64], rel: f64) {
    assert_eq!(got.len(), want.len(), "{name}");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= rel * w.abs(),
            "{name}[{k}]: got {g:e}, numpy says {w:e}"
        );
    }
}

#[test]
fn coefficients_r_squared_and_residual_sd_equal_numpys_lstsq() {
    // Printed by `python3 tests/data/fit/lstsq_reference.py` (numpy 2.4.6).
    let (at, values) = two_parameter_data();
    let fit = fit_two(&at, &values, BOOTSTRAP_SEED).unwrap();
    assert_eq!((fit.runs, fit.points), (78, 26));
    assert_close(
        "two-parameter coefficients",
        &fit.coefficients,
        &[
            0.012099185644277052,
            5.924575425204382e-05,
            0.00023596500204079785,
            -1.0583277722953613e-06,
            5.869976136837404e-07,
            -2.006112561987157e-06,
        ],
        1e-9,
    );
    assert_close(
        "two-parameter R²",
        &[fit.r_squared],
        &[0.4241035629085007],
        1e-9,
    );
    assert_close(
        "two-parameter residual sd",
        &[fit.residual_sd],
        &[0.0022037082233797335],
        1e-9,
    );

    let (xs, values) = one_parameter_data();
    let fit = fit_one(&xs, &values, BOOTSTRAP_SEED).unwrap();
    assert_close(
        "one-parameter coefficients",
        &fit.coefficients,
        &[0.5037998332819424, 0.7874840353661446, -0.8921761496292435],
        1e-9,
    );
    assert_close(
        "one-parameter R²",
        &[fit.r_squared],
        &[0.8542983270763437],
        1e-9,
    );
    assert_close(
        "one-parameter residual sd",
        &[fit.residual_sd],
        &[0.03656472694551303],
        1e-9,
    );
    // The stationary point of b₀ + b₁x + b₂x² is −b₁ / 2b₂, and the fitted value there.
    let s = fit.stationary.as_ref().unwrap();
    let c = &fit.coefficients;
    assert_eq!(s.kind, Kind::Maximum);
    assert_close("x*", &s.at, &[-c[1] / (2.0 * c[2])], 1e-12);
    assert_close("f(x*)", &[s.value], &[fit.value_at(&s.at)], 1e-12);
    assert!(s.inside);
}

#[test]
fn the_two_parameter_stationary_point_zeroes_the_gradient() {
    let (at, values) = two_parameter_data();
    let fit = fit_two(&at, &values, BOOTSTRAP_SEED).unwrap();
    let s = fit.stationary.as_ref().unwrap();
    let c = &fit.coefficients;
    let (x, y) = (s.at[0], s.at[1]);
    let gx = c[1] + 2.0 * c[3] * x + c[4] * y;
    let gy = c[2] + c[4] * x + 2.0 * c[5] * y;
    assert!(
        gx.abs() < 1e-12 && gy.abs() < 1e-12,
        "gradient ({gx:e}, {gy:e})"
    );
    // Hessian [[2b₃, b₄], [b₄, 2b₅]] negative definite: a maximum.
    assert!(c[3] < 0.0 && 4.0 * c[3] * c[5] - c[4] * c[4] > 0.0);
    assert_eq!(s.kind, Kind::Maximum);
}

#[test]
fn the_same_runs_give_the_same_fit_and_region() {
    let (at, values) = grid_runs(7, 0.3, 3);
    let a = fit_two(&at, &values, BOOTSTRAP_SEED).unwrap();
    let b = fit_two(&at, &values, BOOTSTRAP_SEED).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.bootstrap.replicates, 1000);
    assert!(a.bootstrap.same_kind >= 950);
}

#[test]
fn too_few_points_for_a_quadratic_is_an_error_that_says_how_many_it_needs() {
    let at: Vec<Point2<f64>> = [(0., 0.), (1., 0.), (2., 0.), (0., 1.), (1., 1.)]
        .iter()
        .flat_map(|&(x, y)| [Point2::new(x, y); 2])
        .collect();
    let values: Vec<f64> = (0..at.len()).map(|i| i as f64).collect();
    let e = fit_two(&at, &values, BOOTSTRAP_SEED).unwrap_err();
    assert_eq!(
        e,
        FitError::TooFewPoints {
            points: 5,
            parameters: 2,
            needed: 6
        }
    );
    assert_eq!(
        e.to_string(),
        "only 5 distinct points with a value; a quadratic in 2 parameters needs at least 6"
    );
    let e = fit_one(&[1.0, 1.0, 2.0, 2.0], &[1.0, 2.0, 3.0, 4.0], BOOTSTRAP_SEED).unwrap_err();
    assert!(
        matches!(
            e,
            FitError::TooFewPoints {
                points: 2,
                needed: 3,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn one_run_per_point_and_no_more_points_than_terms_leaves_no_residual() {
    let e = fit_one(&[0.0, 1.0, 2.0], &[1.0, 3.0, 2.0], BOOTSTRAP_SEED).unwrap_err();
    assert_eq!(e, FitError::TooFewRuns { runs: 3, terms: 3 });
    assert!(e.to_string().contains("no residual is left"), "{e}");
}

#[test]
fn an_axis_with_two_values_cannot_carry_a_square() {
    let at: Vec<Point2<f64>> = (0..2)
        .flat_map(|x| (0..5).map(move |y| Point2::new(x as f64, y as f64)))
        .flat_map(|p| [p, p])
        .collect();
    let values: Vec<f64> = (0..at.len()).map(|i| (i % 7) as f64).collect();
    let e = fit_two(&at, &values, BOOTSTRAP_SEED).unwrap_err();
    assert_eq!(
        e,
        FitError::TooFewValues {
            axis: "x",
            values: 2
        }
    );
    assert_eq!(
        e.to_string(),
        "x takes only 2 distinct values; a quadratic in it needs 3"
    );
}

#[test]
fn points_on_one_line_are_collinear() {
    // Six values on the diagonal x = y: x², xy and y² are the same column.
    let at: Vec<Point2<f64>> = (0..6)
        .flat_map(|k| [Point2::new(k as f64, k as f64); 2])
        .collect();
    let values: Vec<f64> = (0..at.len()).map(|i| ((i * 37) % 11) as f64).collect();
    let e = fit_two(&at, &values, BOOTSTRAP_SEED).unwrap_err();
    assert_eq!(e, FitError::Collinear);
    assert!(e.to_string().contains("rank-deficient"), "{e}");
}

#[test]
fn constant_and_non_finite_values_are_errors() {
    let xs: Vec<f64> = (0..8).map(|i| (i % 4) as f64).collect();
    assert_eq!(
        fit_one(&xs, &[2.0; 8], BOOTSTRAP_SEED),
        Err(FitError::AllEqual)
    );
    let mut v: Vec<f64> = (0..8).map(f64::from).collect();
    v[5] = f64::NAN;
    assert_eq!(
        fit_one(&xs, &v, BOOTSTRAP_SEED),
        Err(FitError::NonFinite { index: 5 })
    );
    assert!(matches!(
        fit_one(&xs, &v[..3], BOOTSTRAP_SEED),
        Err(FitError::LengthMismatch {
            given: 8,
            values: 3
        })
    ));
}

#[test]
fn a_saddle_is_reported_and_gets_no_region() {
    let mut rng = StreamRng::seed_from_u64(3);
    let mut at = Vec::new();
    let mut values = Vec::new();
    for x in -3..=3 {
        for y in -3..=3 {
            for _ in 0..3 {
                let (x, y) = (x as f64, y as f64);
                at.push(Point2::new(x, y));
                values.push(x * x - y * y + 0.2 * normal(&mut rng));
            }
        }
    }
    let fit = fit_two(&at, &values, BOOTSTRAP_SEED).unwrap();
    let s = fit.stationary.as_ref().unwrap();
    assert_eq!(s.kind, Kind::Saddle);
    assert!(s.at[0].abs() < 0.5 && s.at[1].abs() < 0.5, "{:?}", s.at);
    assert!(fit.optimum().is_none() && fit.region.is_none());
    assert!(fit.region_note.as_deref().unwrap().contains("saddle"));
}

#[test]
fn a_plane_has_no_stationary_point() {
    let mut at = Vec::new();
    let mut values = Vec::new();
    for x in 0..5 {
        for y in 0..5 {
            for k in 0..2 {
                at.push(Point2::new(x as f64, y as f64));
                values.push(2.0 * x as f64 - y as f64 + 0.5 * k as f64);
            }
        }
    }
    let fit = fit_two(&at, &values, BOOTSTRAP_SEED).unwrap();
    assert!(fit.stationary.is_none() && fit.region.is_none());
    assert!(fit
        .region_note
        .as_deref()
        .unwrap()
        .contains("no unique stationary point"));
}

#[test]
fn a_maximum_beyond_the_sweep_is_outside() {
    // The bowl's maximum (3, 5) lies left of the swept x = 4 … 8.
    let mut rng = StreamRng::seed_from_u64(11);
    let mut at = Vec::new();
    let mut values = Vec::new();
    for x in 4..=8 {
        for y in 1..=9 {
            for _ in 0..4 {
                let (x, y) = (x as f64, y as f64);
                at.push(Point2::new(x, y));
                values.push(bowl(x, y) + 0.05 * normal(&mut rng));
            }
        }
    }
    let fit = fit_two(&at, &values, BOOTSTRAP_SEED).unwrap();
    let s = fit.optimum().unwrap();
    assert_eq!(s.kind, Kind::Maximum);
    assert!(!s.inside);
    assert!(
        (s.at[0] - 3.0).abs() < 1.0 && (s.at[1] - 5.0).abs() < 1.0,
        "{:?}",
        s.at
    );
    assert!(!fit.region.as_ref().unwrap().inside);
}

#[test]
fn a_maximum_in_a_skipped_corner_is_outside_the_points_run() {
    // Only points with x ≥ y + 2 were run (as Figure 6 runs only R_c ≤ R_u): the maximum
    // (3, 5) lies inside the swept box but in the triangle no run covers.
    let mut rng = StreamRng::seed_from_u64(12);
    let mut at = Vec::new();
    let mut values = Vec::new();
    for x in 0..=10 {
        for y in 0..=10 {
            if x < y + 2 {
                continue;
            }
            for _ in 0..4 {
                let (x, y) = (x as f64, y as f64);
                at.push(Point2::new(x, y));
                values.push(bowl(x, y) + 0.05 * normal(&mut rng));
            }
        }
    }
    let fit = fit_two(&at, &values, BOOTSTRAP_SEED).unwrap();
    let s = fit.optimum().unwrap();
    assert!(s.at[0] > 0.0 && s.at[0] < 10.0 && s.at[1] > 0.0 && s.at[1] < 10.0);
    assert!(!s.inside, "{:?}", s.at);
}

#[test]
fn a_lack_of_fit_test_tells_a_wrong_shape_from_noise() {
    // A quadratic bowl plus noise: no lack of fit. A sharp peak (|x| + |y|) the quadratic
    // cannot follow: lack of fit.
    let mut rng = StreamRng::seed_from_u64(5);
    let mut at = Vec::new();
    let (mut smooth, mut sharp) = (Vec::new(), Vec::new());
    for x in -4..=4 {
        for y in -4..=4 {
            for _ in 0..4 {
                let (x, y) = (x as f64, y as f64);
                at.push(Point2::new(x, y));
                let e = 0.1 * normal(&mut rng);
                smooth.push(-(x * x) / 8.0 - y * y / 8.0 + e);
                sharp.push(-(x.abs() + y.abs()) + if x == 0.0 && y == 0.0 { 3.0 } else { 0.0 } + e);
            }
        }
    }
    let good = fit_two(&at, &smooth, BOOTSTRAP_SEED).unwrap();
    let bad = fit_two(&at, &sharp, BOOTSTRAP_SEED).unwrap();
    let (g, b) = (good.lack_of_fit.unwrap(), bad.lack_of_fit.unwrap());
    assert_eq!((g.df_lack, g.df_pure), (81 - 6, 324 - 81));
    // At α = 0.001 the right shape is not rejected (this seed gives p ≈ 0.003, checked with
    // numpy on the same values); the wrong one is, by far.
    assert!(g.p_value > 0.001, "{g:?}");
    assert!(b.p_value < 1e-6, "{b:?}");
}
