//! Data on standard output, messages on standard error, `-` for standard output, and write
//! errors that are not swallowed: what a pipeline of commands relies on.

use std::process::{Command, Stdio};

use crate::harness::{hgsim, stderr};

const SMALL: &str = "tests/data/replay/small.hgs";

#[test]
fn a_picture_written_to_standard_output_is_the_picture_alone() {
    // Regression: `render --out /dev/stdout` ended with "wrote run 0 …" after `</svg>`.
    for out in ["-", "/dev/stdout"] {
        let r = hgsim(&["render", SMALL, "--at", "20", "--out", out]);
        assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
        let svg = String::from_utf8(r.stdout.clone()).unwrap();
        assert!(svg.trim_end().ends_with("</svg>"), "--out {out}: {svg}");
        roxmltree::Document::parse(&svg).expect("the picture parses on its own");
        assert!(stderr(&r).contains("wrote run 0"), "{}", stderr(&r));
    }
}

#[test]
fn a_replay_and_a_trace_go_to_standard_output_with_a_dash() {
    let r = hgsim(&["replay", SMALL, "-o", "-"]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    let page = String::from_utf8(r.stdout.clone()).unwrap();
    assert!(
        page.to_ascii_lowercase().starts_with("<!doctype html>"),
        "{}",
        &page[..80]
    );
    assert!(page.trim_end().ends_with("</html>"));
    assert!(stderr(&r).contains("to standard output"), "{}", stderr(&r));

    let t = hgsim(&["trace", SMALL, "-o", "-"]);
    assert_eq!(t.status.code(), Some(0), "{}", stderr(&t));
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("t.ron");
    let f = hgsim(&["trace", SMALL, "-o", file.to_str().unwrap()]);
    assert_eq!(f.status.code(), Some(0));
    assert_eq!(t.stdout, std::fs::read(&file).unwrap());
}

#[test]
fn run_with_a_trace_on_standard_output_needs_the_report_in_a_file() {
    let r = hgsim(&["run", SMALL, "-n", "2", "--trace", "-"]);
    assert_eq!(r.status.code(), Some(1));
    assert!(r.stdout.is_empty());
    assert!(stderr(&r).contains("cannot both go to standard output"));
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("r.json");
    let r = hgsim(&[
        "run",
        SMALL,
        "-n",
        "2",
        "-f",
        "json",
        "-o",
        report.to_str().unwrap(),
        "--trace",
        "-",
    ]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    assert!(String::from_utf8_lossy(&r.stdout).contains("(t: 0, e: Place("));
    assert!(stderr(&r).contains("wrote the report of 2 runs to"));
}

/// Runs `hgsim args…` with standard output on `/dev/full` (every write fails: no space).
fn to_full_disk(args: &[&str]) -> std::process::Output {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .expect("/dev/full");
    Command::new(env!("CARGO_BIN_EXE_hgsim"))
        .args(args)
        .stdout(Stdio::from(full))
        .output()
        .unwrap()
}

#[test]
fn a_full_disk_behind_standard_output_is_an_io_error_for_every_command() {
    // Regression: `check --explain f > g.hgs` on a full disk "succeeded" (exit 0), and
    // `run` failed with exit 2 but said nothing.
    for args in [
        &["check", "--explain", SMALL][..],
        &["trace", SMALL, "--fingerprint"],
        &["run", SMALL, "-n", "2"],
        &["map", "scenarios/maps/dadvar2020-map1.map"],
        &["render", SMALL, "-o", "-"],
    ] {
        let out = to_full_disk(args);
        assert_eq!(out.status.code(), Some(2), "hgsim {args:?}");
        let err = stderr(&out);
        assert!(
            err.contains("error: cannot write to standard output"),
            "hgsim {args:?}: {err}"
        );
    }
}

#[test]
fn a_closed_pipe_is_not_an_error() {
    // As `hgsim check --explain f | head -1` does: the reader goes away early.
    let mut child = Command::new(env!("CARGO_BIN_EXE_hgsim"))
        .args(["check", "--explain", SMALL])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(!stderr(&out).contains("error"), "{}", stderr(&out));
}

#[test]
fn too_many_worker_threads_are_refused_at_once() {
    // Regression: `--jobs 100000` hung starting threads.
    for cmd in ["run", "experiment"] {
        let out = hgsim(&[cmd, SMALL, "--jobs", "100000"]);
        assert_eq!(out.status.code(), Some(1), "{cmd}");
        let err = stderr(&out);
        assert!(err.contains("at most 1024"), "{cmd}: {err}");
    }
}

#[test]
fn the_json_report_names_its_format_and_ron_writes_plain_numbers() {
    let json = hgsim(&["run", SMALL, "-n", "2", "-f", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(v["format"], "hgsim-report");
    assert_eq!(v["format_version"], 1);
    assert_eq!(v["teams"][0]["tasks_counted"], "detected");
    assert_eq!(v["teams"][1]["tasks_counted"], "gathered");
    let ron = hgsim(&["run", SMALL, "-n", "2", "-f", "ron"]);
    let text = String::from_utf8(ron.stdout).unwrap();
    assert!(
        !text.contains("Some("),
        "RON writes numbers as JSON does: {text}"
    );
    let eta = v["eta_total"]["mean"].as_f64().unwrap();
    assert!(
        text.contains(&format!("mean: {eta}")),
        "the same number as JSON's ({eta})"
    );
}

#[test]
fn the_text_and_csv_reports_name_what_each_teams_tasks_are() {
    let text = hgsim(&["run", SMALL, "-n", "2"]);
    let text = String::from_utf8(text.stdout).unwrap();
    assert!(text.contains("detected"), "{text}");
    assert!(text.contains("gathered"), "{text}");
    let csv = hgsim(&["run", SMALL, "-n", "2", "-f", "csv"]);
    let header = String::from_utf8(csv.stdout)
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_string();
    assert!(header.contains("hunters.0.detected"), "{header}");
    assert!(header.contains("gatherers.0.gathered"), "{header}");
    assert!(!header.contains(".tasks"), "{header}");
}

#[test]
fn version_names_the_commit_it_was_built_from() {
    let out = hgsim(&["--version"]);
    let v = String::from_utf8(out.stdout).unwrap();
    assert!(
        v.starts_with(&format!("hgsim {}", env!("CARGO_PKG_VERSION"))),
        "{v}"
    );
    if std::path::Path::new(".git").exists() {
        // A commit of this checkout (not necessarily HEAD: a commit made while the binary
        // was building is newer than the one it names).
        let commit = v
            .split_once('(')
            .and_then(|(_, rest)| rest.split_once(')'))
            .map(|(c, _)| c.to_string())
            .unwrap_or_else(|| panic!("no commit in {v:?}"));
        assert!(
            commit.chars().all(|c| c.is_ascii_hexdigit()) && commit.len() >= 7,
            "{v}"
        );
        let known = Command::new("git")
            .args(["cat-file", "-e", &format!("{commit}^{{commit}}")])
            .status()
            .unwrap();
        assert!(known.success(), "{commit} is a commit of this checkout");
    }
}

#[test]
fn help_says_what_each_value_is_and_names_no_internal_rule_numbers() {
    let top = String::from_utf8(hgsim(&["--help"]).stdout).unwrap();
    assert!(top.contains("Examples:"), "{top}");
    for cmd in [
        "check",
        "run",
        "trace",
        "experiment",
        "merge",
        "replay",
        "render",
        "map",
    ] {
        let help = String::from_utf8(hgsim(&[cmd, "--help"]).stdout).unwrap();
        assert!(help.contains("Example"), "{cmd}: {help}");
        for internal in ["LANGUAGE L", "MODEL M", "(L4", "(L2"] {
            assert!(
                !help.contains(internal),
                "{cmd} --help names {internal}: {help}"
            );
        }
    }
    let run = String::from_utf8(hgsim(&["run", "--help"]).stdout).unwrap();
    for flag in [
        "-n, --runs <N>",
        "-j, --jobs <N>",
        "-o, --out <FILE>",
        "-q, --quiet",
        "<PATH=VALUE>",
        "<FILE>",
    ] {
        assert!(run.contains(flag), "run --help lacks {flag}: {run}");
    }
    let exp = String::from_utf8(hgsim(&["experiment", "--help"]).stdout).unwrap();
    assert!(exp.contains("-o, --out <DIR>"), "{exp}");
    let slurm = exp.find("Slurm:").expect("a Slurm heading");
    for flag in [
        "--array",
        "--partition",
        "--time",
        "--cpus-per-task",
        "--dry-run",
    ] {
        assert!(
            exp[slurm..].contains(flag),
            "{flag} under the Slurm heading: {exp}"
        );
    }
    // --jobs's default is said the same way wherever it appears.
    assert!(run.contains("[default: one per core]"), "{run}");
    assert!(exp.contains("[default: one per core"), "{exp}");
}
