//! `hgsim trace` as a command (LANGUAGE L4.5, L4.7): recording a trace, checking a run against
//! a golden trace (exit 1 at the first divergence), fingerprints, and bad input.

use crate::harness::{command as hgsim, stderr, stdout};

use std::path::Path;
use std::process::Output;

const GOLDEN: &str = "tests/golden/cpm-lock.hgs";

fn trace(args: &[&str]) -> Output {
    hgsim().arg("trace").args(args).output().unwrap()
}

/// Records the golden scenario's trace into `dir` and returns its path.
fn record(dir: &Path) -> std::path::PathBuf {
    let path = dir.join("golden.ron");
    let out = trace(&[GOLDEN, "--out", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stderr(&out).starts_with("wrote "), "{}", stderr(&out));
    assert!(stdout(&out).is_empty(), "messages are not data");
    path
}

#[test]
fn a_recorded_trace_is_the_golden_snapshot_of_its_scenario() {
    // The golden-trace snapshots are exactly what `hgsim trace --out` writes.
    let dir = tempfile::tempdir().unwrap();
    let recorded = std::fs::read_to_string(record(dir.path())).unwrap();
    let snapshot =
        std::fs::read_to_string("tests/suite/snapshots/suite__golden_traces__cpm-lock.snap")
            .unwrap();
    // An insta snapshot: a `---` header of metadata, then the body.
    let body = snapshot.splitn(3, "---\n").nth(2).unwrap();
    assert_eq!(recorded.trim_end(), body.trim_end());
}

#[test]
fn check_passes_on_a_freshly_recorded_golden_trace() {
    let dir = tempfile::tempdir().unwrap();
    let golden = record(dir.path());
    let out = trace(&[GOLDEN, "--check", golden.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(stderr(&out).contains("trace matches"), "{}", stderr(&out));
    assert!(out.stdout.is_empty());
}

#[test]
fn check_fails_with_exit_1_at_the_first_changed_event_naming_index_tick_and_both_lines() {
    let dir = tempfile::tempdir().unwrap();
    let golden = record(dir.path());
    let text = std::fs::read_to_string(&golden).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    // The gatherer's first step, (15, 9) -> (14, 9) at t = 1000, claimed to go elsewhere.
    let actual = "(t: 1000, e: Arrive(agent:1,cell:(14,9)))";
    let line = lines.iter().position(|l| l == actual).expect("the step");
    let expected = actual.replace("(14,9)", "(15,8)");
    lines[line] = expected.clone();
    std::fs::write(&golden, lines.join("\n") + "\n").unwrap();
    let events_before = lines[..line]
        .iter()
        .filter(|l| !l.starts_with("//"))
        .count();

    let out = trace(&[GOLDEN, "--check", golden.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(
        err.contains(&format!(
            "at event {events_before} (tick 1000, line {} of the golden file)",
            line + 1
        )),
        "{err}"
    );
    assert!(err.contains(&format!("expected: {expected}")), "{err}");
    assert!(err.contains(&format!("actual:   {actual}")), "{err}");
    assert!(
        err.contains(golden.to_str().unwrap()),
        "names the golden file: {err}"
    );
}

#[test]
fn check_reports_a_golden_trace_that_ends_early() {
    let dir = tempfile::tempdir().unwrap();
    let golden = record(dir.path());
    let text = std::fs::read_to_string(&golden).unwrap();
    let shorter: Vec<&str> = text.lines().take(text.lines().count() - 1).collect();
    std::fs::write(&golden, shorter.join("\n") + "\n").unwrap();
    let out = trace(&[GOLDEN, "--check", golden.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("expected: (end of trace)"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn comments_in_a_golden_trace_are_not_compared() {
    let dir = tempfile::tempdir().unwrap();
    let golden = record(dir.path());
    let text = std::fs::read_to_string(&golden).unwrap();
    let edited = format!(
        "// recorded by hand, long ago\n{}",
        text.replacen("hgsim", "HGSIM", 1)
    );
    std::fs::write(&golden, edited).unwrap();
    let out = trace(&[GOLDEN, "--check", golden.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}

#[test]
fn the_fingerprint_is_stable_and_changes_with_the_seed() {
    let fingerprint = |args: &[&str]| {
        let out = trace(&[&[GOLDEN, "--fingerprint"], args].concat());
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let f = stdout(&out).trim().to_string();
        assert_eq!(f.len(), 16, "{f}");
        assert!(f.chars().all(|c| c.is_ascii_hexdigit()), "{f}");
        f
    };
    let (a, b) = (fingerprint(&[]), fingerprint(&[]));
    assert_eq!(a, b, "two invocations, one fingerprint");
    assert_ne!(
        a,
        fingerprint(&["--set", "seed=2"]),
        "another seed, another trace"
    );
    // It is the hash of the recorded trace's events.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(record(dir.path())).unwrap();
    let events = hgsim::report::trace::event_lines(&text);
    assert_eq!(
        a,
        hgsim::report::trace::fingerprint(events.iter().map(|(_, l)| *l))
    );
}

#[test]
fn trace_without_an_action_exits_1_and_says_what_to_give() {
    let out = trace(&[GOLDEN]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    for flag in ["--out", "--check", "--fingerprint"] {
        assert!(err.contains(flag), "{err}");
    }
    assert!(out.stdout.is_empty());
}

#[test]
fn checking_against_a_missing_golden_trace_exits_2_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no-such-golden.ron");
    let out = trace(&[GOLDEN, "--check", missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains(missing.to_str().unwrap()),
        "{}",
        stderr(&out)
    );
}

#[test]
fn recording_into_a_missing_directory_exits_2_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing").join("golden.ron");
    let out = trace(&[GOLDEN, "--out", missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains(missing.to_str().unwrap()));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn a_run_beyond_the_scenarios_runs_exits_1() {
    let out = trace(&[GOLDEN, "--run", "1", "--fingerprint"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("--run 1"), "{}", stderr(&out));
    assert!(out.stdout.is_empty());
}
