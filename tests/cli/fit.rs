//! The fitted optimum of an experiment end to end (`hgsim experiment`, `experiment::fit`):
//! `summary.json`'s `fits`, the printed line of each fit (on standard error, with the
//! verdicts), and the marks on the heat map and line chart agree with each other; sweeps a
//! quadratic cannot be fitted to say why.

use std::path::Path;

use assert_cmd::Command;
use hgsim::report::plot::{heat_svg, HeatMap, OptimumMark};
use serde_json::Value;

/// Runs an experiment and returns what it printed on standard error.
fn run(file: &str, dir: &Path) -> String {
    let out = Command::cargo_bin("hgsim")
        .unwrap()
        .args(["experiment", file, "--jobs", "1", "-q", "--out"])
        .arg(dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stderr).unwrap()
}

fn summary(dir: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap()
}

/// The text of an SVG's `<text>` elements joined by spaces (wrapped legend lines rejoined).
fn texts(svg: &str) -> String {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .flat_map(str::split_whitespace)
        .collect::<Vec<_>>()
        .join(" ")
}

fn fit_for<'a>(s: &'a Value, measure: &str) -> &'a Value {
    s["fits"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["measure"] == measure)
        .unwrap_or_else(|| panic!("no fit of {measure}"))
}

fn chart_for<'a>(s: &'a Value, file: &str) -> &'a Value {
    &s["plots"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["file"] == file)
        .unwrap()["chart"]
}

/// The fit's red (colour::FIT) strokes in an SVG.
fn red_strokes(svg: &str) -> usize {
    svg.matches("stroke=\"#E41A1C\"").count()
}

#[test]
fn a_two_parameter_sweep_reports_its_fitted_optimum_on_the_heat_map_and_in_print() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("grid");
    let printed = run("tests/experiments/fit-grid.hgs", &dir);
    let s = summary(&dir);

    let eta = fit_for(&s, "eta_total");
    assert_eq!(
        eta["parameters"],
        serde_json::json!(["gatherers.weight", "hunters.weight"])
    );
    let fit = &eta["fit"];
    // 25 points × 3 runs, every run with a value or counted as without.
    let runs = fit["runs"].as_u64().unwrap() + eta["runs_without_value"].as_u64().unwrap();
    assert_eq!(runs, 75);
    assert_eq!(fit["points"], 25);
    assert_eq!(fit["terms"].as_array().unwrap().len(), 6);
    let r2 = fit["r_squared"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&r2));
    let st = &fit["stationary"];
    assert_eq!(st["kind"], "minimum");
    assert_eq!(st["inside"], true);
    assert_eq!(fit["region"], Value::Null);
    assert!(fit["region_note"]
        .as_str()
        .unwrap()
        .contains("bootstrap resamples"));

    // The heat map marks the same point, and says it has no bounded region.
    let chart = chart_for(&s, "plots/eta_total.svg");
    assert_eq!(chart["optimum"]["at"][0], st["at"][0]);
    assert_eq!(chart["optimum"]["at"][1], st["at"][1]);
    assert_eq!(chart["optimum"]["region"], serde_json::json!([]));
    let svg = std::fs::read_to_string(dir.join("plots/eta_total.svg")).unwrap();
    assert!(
        texts(&svg).contains("fitted minimum, no 95% region"),
        "{}",
        texts(&svg)
    );
    // The ringed cross on the plot and in the legend: a circle and two strokes each.
    assert_eq!(red_strokes(&svg), 6);

    // tasks_gathered does not depend on the weights: a plane, nothing marked.
    let tg = fit_for(&s, "tasks_gathered");
    assert_eq!(tg["fit"]["stationary"], Value::Null);
    assert!(chart_for(&s, "plots/tasks_gathered.svg")
        .get("optimum")
        .is_none());
    let svg = std::fs::read_to_string(dir.join("plots/tasks_gathered.svg")).unwrap();
    assert_eq!(red_strokes(&svg), 0);

    let lines: Vec<&str> = printed
        .lines()
        .filter(|l| l.starts_with("fit of"))
        .collect();
    assert_eq!(lines.len(), 2, "{printed}");
    assert!(lines[0].starts_with(
        "fit of eta_total over gatherers.weight × hunters.weight: quadratic, 75 runs at 25 points"
    ));
    assert!(
        lines[0].contains("minimum at gatherers.weight = "),
        "{}",
        lines[0]
    );
    assert!(
        lines[0].contains("inside the points run; no 95% region: only "),
        "{}",
        lines[0]
    );
    assert!(
        lines[1].ends_with("; no unique stationary point"),
        "{}",
        lines[1]
    );
}

#[test]
fn a_one_parameter_sweep_draws_the_fitted_curve_and_its_interval() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("line");
    let printed = run("tests/experiments/fit-line.hgs", &dir);
    let s = summary(&dir);
    let fit = &fit_for(&s, "eta_total")["fit"];
    assert_eq!(fit["terms"], serde_json::json!(["1", "x", "x²"]));
    let st = &fit["stationary"];
    assert_eq!(st["kind"], "minimum");
    let (lo, hi) = (
        fit["region"]["lo"][0].as_f64().unwrap(),
        fit["region"]["hi"][0].as_f64().unwrap(),
    );
    let x = st["at"][0].as_f64().unwrap();
    assert!(lo <= x && x <= hi, "{lo} {x} {hi}");

    let chart = chart_for(&s, "plots/eta_total.svg");
    let drawn = &chart["fit"];
    assert_eq!(drawn["optimum"], st["at"][0]);
    assert_eq!(drawn["interval"], serde_json::json!([lo, hi]));
    // The curve is the fitted quadratic across the swept ρ = 0 … 1.
    let c: Vec<f64> = fit["coefficients"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let curve = drawn["curve"].as_array().unwrap();
    assert_eq!(curve.first().unwrap()[0], 0.0);
    assert_eq!(curve.last().unwrap()[0], 1.0);
    for p in curve {
        let (x, y) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
        assert!((y - (c[0] + c[1] * x + c[2] * x * x)).abs() < 1e-12);
    }
    let svg = std::fs::read_to_string(dir.join("plots/eta_total.svg")).unwrap();
    let label = drawn["label"].as_str().unwrap();
    assert!(label.starts_with("quadratic fit, minimum at "), "{label}");
    // Wrapping may cut the label inside a word: compare without spaces.
    let squeeze = |t: &str| t.split_whitespace().collect::<String>();
    assert!(
        squeeze(&texts(&svg)).contains(&squeeze(label)),
        "{}",
        texts(&svg)
    );
    // The red vertical line at the optimum, and the one in the legend swatch.
    assert_eq!(red_strokes(&svg), 2);

    let line = printed
        .lines()
        .find(|l| l.starts_with("fit of eta_total"))
        .unwrap();
    assert!(line.contains("% region hunters.weight "), "{line}");
}

#[test]
fn a_sweep_too_small_for_a_quadratic_says_why() {
    // tests/experiments/sweep.hgs: 2 × 3 points, the two with R_c = 14 > R_u skipped (MODEL
    // M4.2): 4 points.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("small");
    let printed = run("tests/experiments/sweep.hgs", &dir);
    let s = summary(&dir);
    let f = fit_for(&s, "eta_total");
    assert_eq!(f["fit"], Value::Null);
    assert_eq!(f["runs_without_value"], 0);
    let reason =
        "only 4 distinct points with a value; a quadratic in 2 parameters needs at least 6";
    assert_eq!(f["reason"], reason);
    assert!(
        printed.contains(&format!(
            "fit of eta_total over hunters.margins.certain × gatherers.coordination: none, {reason}"
        )),
        "{printed}"
    );
}

#[test]
fn variants_get_no_fits() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("variants");
    let printed = run("tests/experiments/variants.hgs", &dir);
    assert!(summary(&dir).get("fits").is_none());
    assert!(!printed.contains("fit of"));
}

fn grid_map(mark: OptimumMark) -> HeatMap {
    let xs = vec![0.0, 1.0, 2.0, 3.0];
    let ys = vec![0.0, 1.0, 2.0];
    let values = (0..3)
        .map(|y| (0..4).map(|x| Some((x * y) as f64)).collect())
        .collect();
    let mut map = HeatMap::new("fit", "x", "y", "z", xs, ys, values);
    map.optimum = Some(mark);
    map
}

#[test]
fn the_region_outline_is_drawn_closed_and_clipped_to_the_plot() {
    let inside = grid_map(OptimumMark {
        label: "fitted maximum, 95% region".into(),
        at: (1.5, 1.0),
        region: vec![(1.0, 0.5), (2.0, 0.5), (2.0, 1.5), (1.0, 1.5)],
    });
    let svg = heat_svg(&inside).unwrap();
    assert!(texts(&svg).contains("fitted maximum, 95% region"));
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let outlines: Vec<Vec<&str>> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some("#E41A1C"))
        .map(|n| n.attribute("points").unwrap().split_whitespace().collect())
        .collect();
    // The outline (4 corners, closed) and the marker's two strokes, twice (plot, legend).
    let closed: Vec<&Vec<&str>> = outlines.iter().filter(|p| p.len() == 5).collect();
    assert_eq!(closed.len(), 1, "{outlines:?}");
    assert_eq!(closed[0][0], closed[0][4]);

    // A region reaching past the plot is clipped; a marker off the plot is said to be.
    let off = grid_map(OptimumMark {
        label: "fitted maximum, 95% region".into(),
        at: (9.0, 1.0),
        region: vec![(2.0, 0.5), (12.0, 0.5), (12.0, 1.5), (2.0, 1.5)],
    });
    let svg = heat_svg(&off).unwrap();
    assert!(
        texts(&svg).contains("fitted maximum, 95% region (off the plot)"),
        "{}",
        texts(&svg)
    );
    let unclipped = heat_svg(&grid_map(OptimumMark {
        label: "fitted maximum, 95% region".into(),
        at: (9.0, 1.0),
        region: vec![(2.0, 0.5), (3.5, 0.5), (3.5, 1.5), (2.0, 1.5)],
    }))
    .unwrap();
    // The clipped outline ends at the plot's right edge (x = 3.5, the last cell's edge), so
    // it is the same picture as the region cut there by hand.
    let outline = |svg: &str| {
        let doc = roxmltree::Document::parse(svg).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some("#E41A1C"))
            .map(|n| n.attribute("points").unwrap().to_string())
            .next()
            .unwrap()
    };
    let sorted = |s: String| {
        let mut v: Vec<String> = s.split_whitespace().map(String::from).collect();
        v.sort();
        v.dedup();
        v
    };
    assert_eq!(sorted(outline(&svg)), sorted(outline(&unclipped)));
}
