//! `hgsim check` as a command (LANGUAGE L3.1, L4.7): summaries, every diagnostic and a count
//! line on standard error (standard output is for `--explain`'s data only), exit 0 when all
//! files are valid and 1 when any is not.

use assert_cmd::Command;

fn hgsim() -> Command {
    Command::cargo_bin("hgsim").unwrap()
}

#[test]
fn a_valid_file_prints_a_one_line_summary_and_exits_0() {
    let out = hgsim()
        .args(["check", "tests/valid/smallest.hgs"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(
        stderr,
        "tests/valid/smallest.hgs: ok: scenario \"s\", map 20 × 20 with 400 free cells, \
         1 hunter + 1 gatherer, 25 tasks (respawn), 100 runs\n"
    );
    assert!(out.stdout.is_empty(), "a message is not data");
}

#[test]
fn an_experiment_summary_counts_points_and_skipped_points() {
    let out = hgsim()
        .args(["check", "tests/valid/sweep-with-skipped-points.hgs"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "warnings do not fail the check");
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("experiment: 9 points (3 skipped, where the varied settings break a rule together; -v lists them), 10 runs"),
        "{stderr}"
    );
    assert_eq!(
        stderr.matches('⚠').count(),
        1,
        "one warning for the value that never runs, not one per point: {stderr}"
    );
    assert!(
        stderr.contains("`hunters.margins.certain = 60` runs in no point"),
        "{stderr}"
    );
    assert!(
        !stderr.contains('\u{1b}'),
        "no colour when standard error is not a terminal"
    );
}

#[test]
fn an_invalid_file_prints_every_diagnostic_and_a_count_and_exits_1() {
    let out = hgsim()
        .args(["check", "tests/invalid/negative-values.hgs"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    let stderr = String::from_utf8(out.stderr).unwrap();
    for needle in [
        "`hunters.weight` is negative",
        "`hunters.speed` is negative",
        "`hunters.sensor` is negative",
    ] {
        assert!(stderr.contains(needle), "{needle}: {stderr}");
    }
    assert!(
        stderr.contains("tests/invalid/negative-values.hgs:6:12"),
        "{stderr}"
    );
    assert!(
        stderr.ends_with("tests/invalid/negative-values.hgs: 3 errors\n"),
        "{stderr}"
    );
}

#[test]
fn several_files_are_all_checked_and_one_invalid_file_fails_the_run() {
    let out = hgsim()
        .args([
            "check",
            "tests/invalid/zero-speed.hgs",
            "tests/valid/smallest.hgs",
            "tests/invalid/no-team.hgs",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("\ntests/valid/smallest.hgs: ok:"),
        "{stderr}"
    );
    assert!(
        stderr.contains("tests/invalid/zero-speed.hgs: 1 error"),
        "{stderr}"
    );
    assert!(
        stderr.contains("tests/invalid/no-team.hgs: 1 error"),
        "{stderr}"
    );
}

#[test]
fn explain_prints_the_scenario_with_its_defaults() {
    let out = hgsim()
        .args(["check", "--explain", "tests/valid/smallest.hgs"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(stdout.contains("scenario \"s\" {"), "{stdout}");
    assert!(stdout.contains("respawn on"), "{stdout}");
    assert!(stdout.contains("strategy eg"), "{stdout}");
    assert!(stdout.contains("# default"), "{stdout}");
    assert!(
        !stdout.contains(": ok:"),
        "`check --explain f > g.hgs` writes the scenario alone: {stdout}"
    );
}

#[test]
fn verbose_lists_every_skipped_sweep_point_with_its_reason() {
    let out = hgsim()
        .args(["check", "-v", "tests/valid/sweep-with-skipped-points.hgs"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let stderr = String::from_utf8(out.stderr).unwrap();
    let listed: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("  skipped "))
        .collect();
    assert_eq!(listed.len(), 3, "{stderr}");
    assert!(
        listed[0].contains("hunters.margins.certain = 60"),
        "{stderr}"
    );
    assert!(listed[0].contains("larger than"), "the reason: {stderr}");
}

#[test]
fn a_swept_value_that_never_runs_is_one_warning_for_its_vary_line() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("s.hgs");
    std::fs::write(
        &file,
        "scenario \"s\" { map { size 20 x 20 } hunters { count 1 margins 10 .. 50 } gatherers { count 1 } }\n\
         experiment { vary hunters.margins.certain over 10 .. 90 step 10 vary seed over [1, 2] }\n",
    )
    .unwrap();
    let out = hgsim().arg("check").arg(&file).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.matches('⚠').count(), 1, "{stderr}");
    assert!(
        stderr.contains("4 values of `hunters.margins.certain` (from 60) run in no point"),
        "{stderr}"
    );
}

#[test]
fn an_unreadable_file_is_an_io_error_and_named() {
    // LANGUAGE L4.7: 2 is for I/O errors; a file that cannot be read is not invalid input.
    let out = hgsim()
        .args(["check", "tests/no-such-file.hgs"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("cannot read `tests/no-such-file.hgs`"),
        "{stderr}"
    );
}
