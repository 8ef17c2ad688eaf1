//! `hgsim experiment` and `hgsim merge` as commands (LANGUAGE L4.4, L4.6, L4.7): the files an
//! experiment writes and their agreement with `hgsim run`, determinism whatever the threads,
//! shards merged equal to one unsharded run byte for byte, interrupted runs resumed equal to
//! uninterrupted ones, and bad input.

use crate::harness::{command as hgsim, text};

use crate::harness;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

const SWEEP: &str = "tests/experiments/sweep.hgs";
const VARIANTS: &str = "tests/experiments/variants.hgs";

fn experiment(args: &[&str]) -> Output {
    hgsim().arg("experiment").args(args).output().unwrap()
}

/// Every file under `dir` (relative path → bytes), except the shard journals, whose line
/// order depends on which run finished first.
fn results(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    harness::files_except(dir, &["shards"])
}

fn run_into(file: &str, dir: &Path, extra: &[&str]) -> Output {
    let mut args = vec![file, "--out", dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = experiment(&args);
    assert!(
        out.status.success(),
        "hgsim experiment {args:?} failed:\n{}",
        text(&out.stderr)
    );
    out
}

fn csv_rows(dir: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(dir.join("runs.csv")).unwrap();
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

fn summary(dir: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn a_sweep_writes_rows_summaries_and_plots_that_agree_with_hgsim_run() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    let out = run_into(SWEEP, &dir, &["--jobs", "2"]);
    assert!(out.stdout.is_empty(), "messages go to stderr");
    let stderr = text(&out.stderr);
    assert!(stderr.contains("skipped"), "{stderr}");

    let (header, rows) = csv_rows(&dir);
    assert_eq!(
        header[..5],
        [
            "point",
            "gatherers.coordination",
            "hunters.margins.certain",
            "run",
            "seed"
        ]
    );
    assert!(header.contains(&"eta_total".to_string()));
    // 2 × 3 points; R_c = 14 > R_u = 12 breaks M4.2 at two of them: 4 points × 4 runs.
    assert_eq!(rows.len(), 16);
    let keys: Vec<(usize, u32)> = rows
        .iter()
        .map(|r| (r[0].parse().unwrap(), r[3].parse().unwrap()))
        .collect();
    let mut sorted = keys.clone();
    sorted.sort();
    assert_eq!(keys, sorted, "rows in point, run order");

    // Point 4 is μ = 1, R_c = 6: its rows are `hgsim run` with those settings.
    let run = hgsim()
        .args([
            "run",
            SWEEP,
            "--runs",
            "4",
            "--set",
            "gatherers.coordination=1",
            "--set",
            "hunters.margins.certain=6",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", text(&run.stderr));
    let report: Value = serde_json::from_slice(&run.stdout).unwrap();
    let eta_col = header.iter().position(|h| h == "eta_total").unwrap();
    let point4: Vec<&Vec<String>> = rows.iter().filter(|r| r[0] == "4").collect();
    assert_eq!(point4.len(), 4);
    for (k, row) in point4.iter().enumerate() {
        let expected = &report["per_run"][k];
        assert_eq!(
            row[4],
            expected["seed"].to_string(),
            "common random numbers"
        );
        let eta: f64 = row[eta_col].parse().unwrap();
        assert_eq!(eta, expected["eta_total"].as_f64().unwrap());
    }

    let s = summary(&dir);
    assert_eq!(s["kind"], "sweep");
    assert_eq!(s["points"].as_array().unwrap().len(), 6);
    let skipped: Vec<&Value> = s["points"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| !p["skipped"].is_null())
        .collect();
    assert_eq!(skipped.len(), 2);
    assert!(skipped[0]["skipped"].as_str().unwrap().contains("14"));
    // The summary's mean is the mean of the CSV's rows.
    let p4 = &s["points"][4]["report"];
    let mean: f64 = point4
        .iter()
        .map(|r| r[eta_col].parse::<f64>().unwrap())
        .sum::<f64>()
        / 4.0;
    assert!((p4["eta_total"]["mean"].as_f64().unwrap() - mean).abs() < 1e-15);
    assert_eq!(p4["eta_total"], report["eta_total"]);
    assert_eq!(p4["fairness"], report["fairness"]);
    // Each team's decision measures: runs.csv's columns are `hgsim run`'s per-run values, and
    // the summary's are `hgsim run`'s summaries (issue 11).
    for (t, team) in ["hunters", "gatherers"].iter().enumerate() {
        let col = |name: &str| {
            let name = format!("{team}.{name}");
            header
                .iter()
                .position(|h| *h == name)
                .unwrap_or_else(|| panic!("{name}"))
        };
        for (k, row) in point4.iter().enumerate() {
            let expected = &report["per_run"][k]["teams"][t]["decisions"];
            assert_eq!(row[col("decisions")], expected["decisions"].to_string());
            assert_eq!(
                row[col("decisions_0")],
                expected["counts"]["none"].to_string()
            );
            assert_eq!(
                row[col("decisions_2plus")],
                expected["counts"]["several"].to_string()
            );
            let idle: f64 = row[col("idle_out_of_reach")].parse().unwrap();
            assert_eq!(idle, expected["idle_out_of_reach"].as_f64().unwrap());
        }
        assert_eq!(p4["teams"][t]["decisions"], report["teams"][t]["decisions"]);
        assert!(
            p4["teams"][t]["decisions"]["decisions"]["mean"]
                .as_f64()
                .unwrap()
                > 0.0
        );
    }

    // Two numeric parameters: a heat map per plotted measure, whose numbers are in the JSON.
    let plots = s["plots"].as_array().unwrap();
    assert_eq!(plots.len(), 2);
    assert_eq!(plots[0]["file"], "plots/eta_total.svg");
    assert_eq!(plots[0]["chart"]["kind"], "heat");
    let cell = &plots[0]["chart"]["values"][1][1];
    assert_eq!(
        cell.as_f64().unwrap(),
        s["points"][4]["report"]["eta_total"]["mean"]
            .as_f64()
            .unwrap()
    );
    for p in plots {
        let svg = std::fs::read_to_string(dir.join(p["file"].as_str().unwrap())).unwrap();
        roxmltree::Document::parse(&svg).expect("SVG is XML");
        assert!(svg.contains(p["chart"]["title"].as_str().unwrap()));
    }
}

#[test]
fn results_are_the_same_whatever_the_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    run_into(SWEEP, &a, &["--jobs", "1"]);
    run_into(SWEEP, &b, &["--jobs", "2"]);
    assert_eq!(results(&a), results(&b));
}

#[test]
fn merged_shards_equal_the_unsharded_run_byte_for_byte() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    run_into(SWEEP, &whole, &[]);
    let sharded = tmp.path().join("sharded");
    // Shards in reverse order, each on its own: the order they ran in leaves no trace.
    for i in [3, 1, 2] {
        let shard = format!("{i}/3");
        let out = run_into(SWEEP, &sharded, &["--shard", &shard, "--jobs", "1"]);
        assert!(text(&out.stderr).contains("hgsim merge"));
    }
    assert!(
        !sharded.join("runs.csv").exists(),
        "shards do not merge themselves"
    );
    let merged = hgsim()
        .args(["merge", sharded.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(merged.status.success(), "{}", text(&merged.stderr));
    let mut a = results(&whole);
    let mut b = results(&sharded);
    // The manifests differ in the number of shards only.
    let (ma, mb) = (a.remove("manifest.json"), b.remove("manifest.json"));
    assert_ne!(ma, mb);
    assert_eq!(a, b);
    assert_eq!(text(&merged.stderr), {
        // The merge says what the unsharded run said.
        let again = tmp.path().join("again");
        text(&run_into(SWEEP, &again, &[]).stderr)
            .replace(again.to_str().unwrap(), sharded.to_str().unwrap())
    });
}

#[test]
fn a_merge_names_the_missing_and_incomplete_shards() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    run_into(SWEEP, &dir, &["--shard", "1/3"]);
    run_into(SWEEP, &dir, &["--shard", "2/3"]);
    // Shard 2 loses its last run, as if killed before writing it.
    let j2 = dir.join("shards/2-of-3.jsonl");
    let body = std::fs::read_to_string(&j2).unwrap();
    let kept: Vec<&str> = body.lines().collect();
    std::fs::write(&j2, format!("{}\n", kept[..kept.len() - 1].join("\n"))).unwrap();
    let out = hgsim()
        .args(["merge", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains("shard 3/3: missing"), "{err}");
    assert!(err.contains("shard 2/3: incomplete (1 of"), "{err}");
    assert!(!dir.join("runs.csv").exists(), "nothing written");
}

/// The units of an unsharded run's journal in order (what a resumed run must end with).
fn journal_units(dir: &Path) -> Vec<(u64, u64)> {
    harness::journal_units(&dir.join("shards/1-of-1.jsonl"))
}

#[test]
fn a_resumed_run_redoes_a_torn_line_and_ends_as_an_uninterrupted_one() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    run_into(SWEEP, &whole, &[]);
    let cut = tmp.path().join("cut");
    std::fs::create_dir_all(cut.join("shards")).unwrap();
    std::fs::copy(whole.join("manifest.json"), cut.join("manifest.json")).unwrap();
    // The first 5 runs, then half of the 6th: a kill in the middle of a write.
    let body = std::fs::read_to_string(whole.join("shards/1-of-1.jsonl")).unwrap();
    let lines: Vec<&str> = body.lines().collect();
    let mut partial = lines[..5].join("\n");
    partial.push('\n');
    partial.push_str(&lines[5][..lines[5].len() / 2]);
    std::fs::write(cut.join("shards/1-of-1.jsonl"), partial).unwrap();

    let refused = experiment(&[SWEEP, "--out", cut.to_str().unwrap()]);
    assert_eq!(refused.status.code(), Some(1), "no --resume: refused");
    let out = run_into(SWEEP, &cut, &["--resume"]);
    let err = text(&out.stderr);
    assert!(err.contains("torn last line"), "{err}");
    assert!(err.contains("5 of 16 runs already done"), "{err}");
    assert_eq!(results(&whole), results(&cut));
    let units = journal_units(&cut);
    let mut dedup = units.clone();
    dedup.dedup();
    assert_eq!(units, dedup, "no run twice");
    assert_eq!(units.len(), 16, "none lost");
    // Resuming a finished experiment changes nothing.
    run_into(SWEEP, &cut, &["--resume"]);
    assert_eq!(results(&whole), results(&cut));
}

#[test]
fn a_run_killed_at_chosen_journal_lengths_resumes_to_the_uninterrupted_results() {
    // Regression: kills timed at fractions of a measured wall time missed on a loaded
    // machine ("the kills should interrupt the runs (1 did)"); kills triggered by the
    // journal's own progress land mid-way on any machine.
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    run_into(SWEEP, &whole, &["--runs", "30", "--jobs", "2"]);
    let total = 4 * 30;
    let exe = assert_cmd::cargo::cargo_bin("hgsim");
    for (k, at) in [0, 7, 45, 90].into_iter().enumerate() {
        let dir = tmp.path().join(format!("killed-{k}"));
        let journal = dir.join("shards/1-of-1.jsonl");
        let mut child = std::process::Command::new(&exe)
            .args(["experiment", SWEEP, "--runs", "30", "--jobs", "2", "--out"])
            .arg(&dir)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let lines = || {
            std::fs::read(&journal)
                .map(|b| b.iter().filter(|&&c| c == b'\n').count())
                .ok()
        };
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(300);
        while lines().is_none_or(|n| n < at) {
            assert!(
                child.try_wait().unwrap().is_none(),
                "the experiment ended before its journal held {at} runs"
            );
            assert!(std::time::Instant::now() < deadline, "no progress");
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        let _ = child.kill(); // SIGKILL: no chance to clean up
        let _ = child.wait();
        let done_before = lines().unwrap_or(0);
        assert!(
            done_before < total,
            "killed at {at} runs, before the end ({done_before} of {total} were done)"
        );
        run_into(SWEEP, &dir, &["--runs", "30", "--resume"]);
        assert_eq!(
            results(&whole),
            results(&dir),
            "killed after {done_before} of {total} runs"
        );
        assert_eq!(journal_units(&dir).len(), total, "none lost, none doubled");
    }
}

#[test]
fn variants_are_compared_by_paired_tests_with_verdicts() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    let out = run_into(VARIANTS, &dir, &[]);
    let stderr = text(&out.stderr);
    let (header, rows) = csv_rows(&dir);
    assert_eq!(header[..4], ["point", "variant", "run", "seed"]);
    assert_eq!(rows.len(), 18);
    let eta_col = header.iter().position(|h| h == "eta_total").unwrap();
    let of = |name: &str| -> Vec<f64> {
        rows.iter()
            .filter(|r| r[1] == name)
            .map(|r| r[eta_col].parse().unwrap())
            .collect()
    };
    // The first test by hand: paired differences, their mean and standard error.
    let (a, b) = (of("eg"), of("walk"));
    let d: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x - y).collect();
    let n = d.len() as f64;
    let mean = d.iter().sum::<f64>() / n;
    let sd = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let t = mean / (sd / n.sqrt());
    let s = summary(&dir);
    let tests = s["tests"].as_array().unwrap();
    assert_eq!(tests.len(), 3);
    assert_eq!(tests[0]["test"], "paired \"eg\" > \"walk\" on eta_total");
    let got = tests[0]["result"]["t"].as_f64().unwrap();
    assert!((got - t).abs() < 1e-9 * t.abs().max(1.0), "{got} vs {t}");
    assert_eq!(tests[0]["result"]["df"].as_f64().unwrap(), 5.0);
    assert_eq!(tests[2]["measure"], "tasks_gathered");
    for test in tests {
        let verdict = test["verdict"].as_str().unwrap();
        assert!(stderr.contains(verdict), "verdicts are printed: {verdict}");
    }
    // Variants get bars and boxes per plotted measure.
    let files: Vec<&str> = s["plots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["file"].as_str().unwrap())
        .collect();
    assert!(files.contains(&"plots/eta_total.svg"), "{files:?}");
    assert!(files.contains(&"plots/eta_total-box.svg"), "{files:?}");
    assert!(files.contains(&"plots/agents-eg-hunters.svg"), "{files:?}");
    assert!(
        files.contains(&"plots/agents-walk-gatherers.svg"),
        "{files:?}"
    );
    for f in files {
        roxmltree::Document::parse(&std::fs::read_to_string(dir.join(f)).unwrap()).unwrap();
    }
}

fn scratch_file(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

#[test]
fn bad_input_gets_a_clear_message_and_changes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let plain = scratch_file(
        tmp.path(),
        "plain.hgs",
        r#"scenario "s" { map { size 10 x 10 } hunters { count 1 } gatherers { count 1 } }"#,
    );
    let out = experiment(&[plain.to_str().unwrap(), "--out", "unused"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("no `experiment { … }` block"));

    let empty = scratch_file(
        tmp.path(),
        "empty.hgs",
        r#"scenario "s" { map { size 10 x 10 } hunters { count 1 } gatherers { count 1 } }
           experiment { runs 2 }"#,
    );
    let out = experiment(&[empty.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("nothing to vary"));

    let unknown = scratch_file(
        tmp.path(),
        "unknown.hgs",
        r#"scenario "s" { map { size 10 x 10 } hunters { count 1 } gatherers { count 1 } }
           experiment { vary seed over [1, 2] plot effectiveness }"#,
    );
    let out = experiment(&[unknown.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains("effectiveness") && err.contains("unknown.hgs:2:"),
        "{err}"
    );

    for bad in ["0/0", "3/2", "x"] {
        let out = experiment(&[SWEEP, "--shard", bad, "--out", "unused"]);
        assert_eq!(out.status.code(), Some(1), "--shard {bad}");
        assert!(
            text(&out.stderr).contains("--shard"),
            "{}",
            text(&out.stderr)
        );
    }
    assert!(!Path::new("unused").exists());

    // An existing directory that is not an experiment's: refused, left as it was.
    let busy = tmp.path().join("busy");
    std::fs::create_dir(&busy).unwrap();
    std::fs::write(busy.join("notes.txt"), "mine").unwrap();
    let out = experiment(&[SWEEP, "--out", busy.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("not empty"));
    assert_eq!(
        std::fs::read_dir(&busy).unwrap().count(),
        1,
        "nothing written"
    );

    // Results of this experiment without --resume, or of another one: refused.
    let done = tmp.path().join("done");
    run_into(SWEEP, &done, &[]);
    let before = results(&done);
    let out = experiment(&[SWEEP, "--out", done.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("--resume"));
    let out = experiment(&[VARIANTS, "--out", done.to_str().unwrap(), "--resume"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("another experiment"));
    let out = experiment(&[SWEEP, "--out", done.to_str().unwrap(), "--shard", "1/2"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("run unsharded"));
    assert_eq!(results(&done), before, "nothing overwritten");

    let out = hgsim()
        .args(["merge", tmp.path().to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("no manifest.json"));
}
