//! `hgsim run` as a command (LANGUAGE L4.1–L4.3, L4.7): deterministic reports whatever the
//! number of threads (MODEL M7.2), the report's shape and self-consistency, and bad input.

use std::path::Path;
use std::process::Output;
use std::sync::OnceLock;

use assert_cmd::Command;
use serde_json::Value;

fn hgsim() -> Command {
    Command::cargo_bin("hgsim").unwrap()
}

const SIMPLE: &str = "scenarios/paper/simple.hgs";
/// A one-run scenario that runs in milliseconds.
const QUICK: &str = "tests/golden/cpm-lock.hgs";

fn run(args: &[&str]) -> Output {
    hgsim().arg("run").args(args).output().unwrap()
}

fn stdout(out: &Output) -> String {
    String::from_utf8(out.stdout.clone()).unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8(out.stderr.clone()).unwrap()
}

/// Names of the entries of a directory, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// `simple.hgs`, 6 runs, JSON, one thread, with the trace of run 0: the reference output
/// several tests compare with (computed once).
struct Reference {
    report: Vec<u8>,
    trace: Vec<u8>,
}

/// The JSON report and trace of six runs of the simple map on `jobs` worker threads.
fn report_and_trace(jobs: &str) -> Reference {
    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("trace.ron");
    let out = run(&[
        SIMPLE,
        "--runs",
        "6",
        "--format",
        "json",
        "--jobs",
        jobs,
        "--trace",
        trace.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    Reference {
        report: out.stdout,
        trace: std::fs::read(&trace).unwrap(),
    }
}

fn reference() -> &'static Reference {
    static REFERENCE: OnceLock<Reference> = OnceLock::new();
    REFERENCE.get_or_init(|| report_and_trace("1"))
}

fn reference_json() -> Value {
    serde_json::from_slice(&reference().report).unwrap()
}

// ----- determinism (MODEL M7.2) ------------------------------------------------------------

#[test]
fn json_reports_and_traces_are_byte_identical_on_one_thread_and_on_two() {
    let two = report_and_trace("2");
    let reference = reference();
    assert!(two.report == reference.report, "the JSON reports differ");
    assert!(two.trace.len() > 10_000, "a real trace");
    assert!(two.trace == reference.trace, "the trace files differ");
}

/// `simple.hgs`, 6 runs, CSV: the report on `jobs` threads.
fn csv_report(jobs: &str) -> Vec<u8> {
    let out = run(&[SIMPLE, "--runs", "6", "--format", "csv", "--jobs", jobs]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    out.stdout
}

fn reference_csv() -> &'static [u8] {
    static CSV: OnceLock<Vec<u8>> = OnceLock::new();
    CSV.get_or_init(|| csv_report("1"))
}

#[test]
fn csv_reports_are_byte_identical_on_one_thread_and_on_two() {
    assert!(csv_report("2") == reference_csv(), "the CSV reports differ");
}

#[test]
fn two_invocations_with_the_same_seed_agree_and_another_seed_gives_other_runs() {
    let report = |seed: &str| {
        let out = run(&[SIMPLE, "--runs", "2", "--format", "json", "--seed", seed]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        out.stdout
    };
    let (a, b, c) = (report("99"), report("99"), report("100"));
    assert!(a == b, "same seed, different reports");
    let per_run = |bytes: &[u8]| -> Value {
        let mut v: Value = serde_json::from_slice(bytes).unwrap();
        for r in v["per_run"].as_array_mut().unwrap() {
            r.as_object_mut().unwrap().remove("seed");
        }
        v["per_run"].clone()
    };
    assert_ne!(per_run(&a), per_run(&c), "another seed, other missions");
}

// ----- the report (LANGUAGE L4.2) ----------------------------------------------------------

fn summary_fields(v: &Value, what: &str) {
    for key in ["mean", "sd", "ci95"] {
        assert!(v.get(key).is_some(), "{what} has no `{key}`: {v}");
    }
    if let (Some(mean), Some(ci)) = (v["mean"].as_f64(), v["ci95"].as_array()) {
        assert_eq!(ci.len(), 2, "{what}: ci95 is [lo, hi]");
        let (lo, hi) = (ci[0].as_f64().unwrap(), ci[1].as_f64().unwrap());
        assert!(lo <= mean && mean <= hi, "{what}: {lo} ≤ {mean} ≤ {hi}");
    }
}

/// Mean and sample standard deviation of the present values.
fn mean_sd(values: &[Option<f64>]) -> (f64, f64) {
    let xs: Vec<f64> = values.iter().flatten().copied().collect();
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    (mean, sd)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

#[test]
fn the_json_report_has_every_field_of_l4_2() {
    let r = reference_json();
    assert_eq!(r["scenario"], "simple");
    assert_eq!(r["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(r["seed"], 2021);
    assert_eq!(r["runs"], 6);
    for m in ["eta_total", "cost_total", "tasks_gathered"] {
        summary_fields(&r[m], m);
    }
    let teams = r["teams"].as_array().unwrap();
    let names: Vec<&str> = teams.iter().map(|t| t["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["hunters", "gatherers"]);
    let sizes: Vec<usize> = teams
        .iter()
        .map(|t| t["agents"].as_array().unwrap().len())
        .collect();
    assert_eq!(sizes, [4, 2]);
    for t in teams {
        for a in t["agents"].as_array().unwrap() {
            for m in ["eta", "distance", "tasks"] {
                summary_fields(&a[m], m);
            }
        }
    }
    let fairness = r["fairness"].as_array().unwrap();
    for team in ["hunters", "gatherers"] {
        assert!(fairness.iter().any(|f| f["team"] == team), "{team}");
    }
    for f in fairness {
        for key in ["test", "statistic", "critical", "p"] {
            assert!(f.get(key).is_some(), "fairness has no `{key}`: {f}");
        }
        let p = f["p"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&p));
    }
    let tests: Vec<&str> = fairness
        .iter()
        .map(|f| f["test"].as_str().unwrap())
        .collect();
    assert!(
        tests.contains(&"anova") && tests.contains(&"paired_t"),
        "{tests:?}"
    );
    let per_run = r["per_run"].as_array().unwrap();
    assert_eq!(per_run.len(), 6);
    for (k, row) in per_run.iter().enumerate() {
        assert_eq!(row["run"], k);
        for key in [
            "seed",
            "eta_total",
            "cost_total",
            "tasks_gathered",
            "events",
            "teams",
        ] {
            assert!(row.get(key).is_some(), "per_run has no `{key}`");
        }
        let agents = row["teams"][1]["agents"].as_array().unwrap();
        for key in ["eta", "distance", "tasks"] {
            assert!(agents[0].get(key).is_some(), "per-run agent has no `{key}`");
        }
    }
}

#[test]
fn the_json_report_can_be_recomputed_from_its_own_runs() {
    let r = reference_json();
    let per_run = r["per_run"].as_array().unwrap();
    let column =
        |key: &str| -> Vec<Option<f64>> { per_run.iter().map(|row| row[key].as_f64()).collect() };
    for key in ["eta_total", "cost_total", "tasks_gathered"] {
        let (mean, sd) = mean_sd(&column(key));
        let m = r[key]["mean"].as_f64().unwrap();
        let s = r[key]["sd"].as_f64().unwrap();
        assert!(close(m, mean), "{key}: mean {m}, recomputed {mean}");
        assert!(close(s, sd), "{key}: sd {s}, recomputed {sd}");
    }
    // Per agent, from each run's team rows.
    for (t, team) in r["teams"].as_array().unwrap().iter().enumerate() {
        for (a, agent) in team["agents"].as_array().unwrap().iter().enumerate() {
            for key in ["eta", "distance", "tasks"] {
                let values: Vec<Option<f64>> = per_run
                    .iter()
                    .map(|row| row["teams"][t]["agents"][a][key].as_f64())
                    .collect();
                let (mean, _) = mean_sd(&values);
                let m = agent[key]["mean"].as_f64().unwrap();
                assert!(close(m, mean), "team {t} agent {a} {key}: {m} vs {mean}");
            }
        }
    }
    // C_t = ρ_h Σ c_h + ρ_g Σ c_g (MODEL M6.2), run by run.
    let weights: Vec<f64> = r["teams"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["weight"].as_f64().unwrap())
        .collect();
    for row in per_run {
        let cost: f64 = (0..2)
            .map(|t| {
                weights[t]
                    * row["teams"][t]["agents"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|a| a["distance"].as_f64().unwrap())
                        .sum::<f64>()
            })
            .sum();
        assert!(close(cost, row["cost_total"].as_f64().unwrap()), "{row}");
    }
}

#[test]
fn the_text_report_shows_the_mission_measures_and_a_fairness_verdict_per_team() {
    let out = run(&[SIMPLE, "--runs", "3"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(
        text.starts_with("scenario \"simple\": 3 runs, seed 2021"),
        "{text}"
    );
    for measure in ["η_t", "C_t", "γ_t"] {
        assert!(
            text.lines()
                .any(|l| l.trim_start().starts_with(measure) && l.contains('[')),
            "no {measure} line with an interval:\n{text}"
        );
    }
    let fairness: Vec<&str> = text
        .lines()
        .skip_while(|l| !l.starts_with("fairness"))
        .skip(1)
        .collect();
    for team in ["hunters", "gatherers"] {
        assert!(
            fairness
                .iter()
                .any(|l| l.trim_start().starts_with(team) && l.contains("H0")),
            "no verdict for {team}:\n{text}"
        );
    }
}

#[test]
fn the_csv_report_has_a_header_and_one_row_per_run_matching_the_json() {
    let mut reader = csv::Reader::from_reader(reference_csv());
    let header: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_string)
        .collect();
    assert_eq!(
        header[..5],
        ["run", "seed", "eta_total", "cost_total", "tasks_gathered"]
    );
    assert!(header.contains(&"gatherers.1.distance".to_string()));
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 6);
    let json = reference_json();
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), header.len());
        let expected = &json["per_run"][k];
        assert_eq!(row[0], k.to_string());
        assert_eq!(row[1], expected["seed"].to_string());
        let cost: f64 = row[3].parse().unwrap();
        assert_eq!(cost, expected["cost_total"].as_f64().unwrap());
        assert_eq!(row[4], expected["tasks_gathered"].to_string());
    }
}

// ----- bad input (LANGUAGE L4.7) -----------------------------------------------------------

#[test]
fn an_invalid_scenario_gets_the_diagnostics_of_check_and_exit_1() {
    let file = "tests/invalid/negative-values.hgs";
    let ran = run(&[file]);
    let checked = hgsim().args(["check", file]).output().unwrap();
    assert_eq!(ran.status.code(), Some(1));
    assert_eq!(checked.status.code(), Some(1));
    assert!(ran.stdout.is_empty());
    let (r, c) = (stderr(&ran), stderr(&checked));
    // The last line counts the errors (`3 error(s)` and `3 errors`); the rest is the same.
    let body = |s: &str| s.lines().collect::<Vec<_>>()[..s.lines().count() - 1].join("\n");
    assert_eq!(body(&r), body(&c));
    assert!(body(&r).contains("`hunters.weight` is negative"), "{r}");
    for last in [r.lines().last().unwrap(), c.lines().last().unwrap()] {
        assert!(last.starts_with(&format!("{file}: 3 error")), "{last}");
    }
}

#[test]
fn a_bad_set_flag_is_a_diagnostic_pointing_into_the_flag_and_exit_1() {
    for (flag, message) in [
        ("nosuch.path=1", "unknown parameter path `nosuch.path`"),
        (
            "gatherers.coordination=abc",
            "`gatherers.coordination` takes a number",
        ),
        (
            "gatherers.coordination=-1",
            "`gatherers.coordination` is negative",
        ),
        ("hunters.margins=50..20", "is larger than their uncertainty"),
    ] {
        let out = run(&[QUICK, "--set", flag]);
        assert_eq!(out.status.code(), Some(1), "--set {flag}");
        assert!(out.stdout.is_empty(), "--set {flag}: no report");
        let err = stderr(&out);
        assert!(err.contains(message), "--set {flag}:\n{err}");
        assert!(err.contains("[--set:1:"), "the source is the flag:\n{err}");
        assert!(err.contains(flag), "the flag is shown:\n{err}");
    }
}

#[test]
fn an_unwritable_out_exits_2_naming_the_path_and_leaves_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing").join("report.json");
    let out = run(&[
        QUICK,
        "--format",
        "json",
        "--out",
        missing.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains(missing.to_str().unwrap()),
        "{}",
        stderr(&out)
    );
    assert!(listing(dir.path()).is_empty(), "{:?}", listing(dir.path()));

    let a_dir = dir.path().join("a-directory");
    std::fs::create_dir(&a_dir).unwrap();
    let out = run(&[QUICK, "--out", a_dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains(a_dir.to_str().unwrap()),
        "{}",
        stderr(&out)
    );
    assert_eq!(listing(dir.path()), ["a-directory"], "no temporary file");
    assert!(listing(&a_dir).is_empty());
    assert!(out.stdout.is_empty(), "the report goes to --out or nowhere");
}

#[test]
fn an_unwritable_trace_exits_2_naming_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing").join("trace.ron");
    let out = run(&[QUICK, "--trace", missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains(missing.to_str().unwrap()),
        "{}",
        stderr(&out)
    );
    assert!(listing(dir.path()).is_empty());
}

#[test]
fn a_traced_run_beyond_the_scenarios_runs_exits_1_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("trace.ron");
    let out = run(&[
        QUICK,
        "--runs",
        "2",
        "--trace",
        trace.to_str().unwrap(),
        "--run",
        "2",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(err.contains("--run 2") && err.contains("2 run"), "{err}");
    assert!(out.stdout.is_empty());
    assert!(listing(dir.path()).is_empty());
    // The last run is fine.
    let out = run(&[
        QUICK,
        "--runs",
        "2",
        "--trace",
        trace.to_str().unwrap(),
        "--run",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = std::fs::read_to_string(&trace).unwrap();
    assert!(
        text.starts_with("// hgsim trace of scenario \"cpm-lock\""),
        "{text}"
    );
    assert!(text.lines().next().unwrap().contains("run 1 of seed 1"));
}

#[test]
fn a_malformed_flag_value_is_invalid_input_and_exits_1() {
    for args in [
        [QUICK, "--format", "xml"],
        [QUICK, "--runs", "0"],
        [QUICK, "--jobs", "many"],
    ] {
        let out = run(&args);
        assert!(!out.stderr.is_empty(), "{args:?}: a message");
        assert_eq!(out.status.code(), Some(1), "{args:?}: {}", stderr(&out));
    }
}
