//! Issue 12, items 1 and 6: recorders on a run that never ends in practice
//! (`tests/hostile/runaway.hgs`, 8 fast random walkers until t = 10^9) and golden traces that
//! are not traces. Every recorder streams in constant memory or stops at a stated budget with
//! a clean exit and a message; none may abort on memory.

use std::path::{Path, PathBuf};
use std::process::Output;

use hgsim::app::{self, Exit, Io};

const RUNAWAY: &str = "tests/hostile/runaway.hgs";

/// An address-space limit far below what the old recorders took for the runs below (they
/// kept every trace line, ~130 bytes each, 400 000 lines at horizon 300), and well above
/// what a streaming command needs (about 10 MB).
const SMALL_MEMORY: &str = "--as=48000000";

fn under_limit(args: &[&str]) -> Output {
    let bin = assert_cmd::cargo::cargo_bin("hgsim");
    std::process::Command::new("prlimit")
        .arg(SMALL_MEMORY)
        .arg(bin)
        .args(args)
        .output()
        .expect("prlimit (util-linux) runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn assert_no_abort(out: &Output) {
    let err = text(&out.stderr);
    assert!(!err.contains("memory allocation"), "aborted: {err}");
    assert!(out.status.code().is_some(), "killed by a signal: {err}");
}

/// Regression: `trace --fingerprint` and `trace --out` kept every event line in memory.
#[test]
fn trace_streams_its_fingerprint_and_its_file_in_constant_memory() {
    let dir = tempfile::tempdir().unwrap();
    let out_file = dir.path().join("long.ron");
    let fp = under_limit(&["trace", RUNAWAY, "--set", "horizon=300", "--fingerprint"]);
    assert_no_abort(&fp);
    assert_eq!(fp.status.code(), Some(0), "{}", text(&fp.stderr));
    let rec = under_limit(&[
        "trace",
        RUNAWAY,
        "--set",
        "horizon=300",
        "--out",
        out_file.to_str().unwrap(),
    ]);
    assert_no_abort(&rec);
    assert_eq!(rec.status.code(), Some(0), "{}", text(&rec.stderr));
    let written = std::fs::read_to_string(&out_file).unwrap();
    let events = hgsim::report::trace::event_lines(&written);
    assert!(events.len() > 300_000, "a long trace: {}", events.len());
    assert_eq!(
        text(&fp.stdout).trim(),
        hgsim::report::trace::fingerprint(events.iter().map(|(_, l)| *l)),
        "the streamed fingerprint is the file's"
    );
    assert!(text(&rec.stderr).contains(&format!("wrote {} events", events.len())));
}

fn in_process(run: impl FnOnce(&mut Io) -> Exit) -> (Exit, String, String) {
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let exit = run(&mut Io {
        stdout: &mut out,
        stderr: &mut err,
        color: false,
        terminal: false,
        verbose: false,
    });
    (exit, text(&out), text(&err))
}

/// Regression: `replay` and `render` recorded until memory ran out ("memory allocation of …
/// bytes failed", 1.7 GB in 15 s). Now the recording stops at its budget (small here, to be
/// quick; the default is `report::budget::DEFAULT_MAX_EVENTS`) and the command exits 2,
/// naming the horizon and the budget, with nothing written.
#[test]
fn replay_and_render_stop_at_their_budget_with_a_message_naming_the_horizon() {
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("r.html");
    let picture = dir.path().join("r.svg");
    let (exit, out, err) = in_process(|io| {
        app::replay::execute(
            &app::replay::ReplayOptions {
                file: PathBuf::from(RUNAWAY),
                overrides: Default::default(),
                run: 0,
                out: page.clone(),
                max_events: Some(20_000),
            },
            io,
        )
    });
    assert_eq!(exit, Exit::Failed, "{out}{err}");
    for want in [
        "run 0 of \"runaway\" is too long to record",
        "of its horizon of 1000000000 time units",
        "more than 20000 events, more than a replay records",
        "--max-events",
        "--set horizon=",
    ] {
        assert!(err.contains(want), "{want}: {err}");
    }
    assert!(!page.exists());
    let (exit, _, err) = in_process(|io| {
        app::render::execute(
            &app::render::RenderOptions {
                file: PathBuf::from(RUNAWAY),
                overrides: Default::default(),
                run: 0,
                at: Some(5.0),
                out: picture.clone(),
                max_events: Some(20_000),
            },
            io,
        )
    });
    assert_eq!(exit, Exit::Failed);
    assert!(err.contains("more than a picture records"), "{err}");
    assert!(!picture.exists());
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "no temporary file left"
    );
}

/// The same run within the budget is recorded as before: the budget only refuses.
#[test]
fn a_run_within_the_budget_is_replayed() {
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("r.html");
    let (exit, out, err) = in_process(|io| {
        app::replay::execute(
            &app::replay::ReplayOptions {
                file: PathBuf::from(RUNAWAY),
                overrides: app::load::Overrides {
                    sets: vec!["horizon=5".into()],
                    ..Default::default()
                },
                run: 0,
                out: page.clone(),
                max_events: Some(20_000),
            },
            io,
        )
    });
    assert_eq!(exit, Exit::Ok, "{err}");
    assert!(err.contains("wrote a replay of run 0"), "{out}{err}");
    assert!(page.exists());
}

fn check_against(golden: &Path) -> Output {
    under_limit(&[
        "trace",
        "tests/golden/cpm-lock.hgs",
        "--check",
        golden.to_str().unwrap(),
    ])
}

/// Regression: `trace --check` read the whole golden file (2.1 GB for 1 GB of zeros, and
/// `/dev/zero` until memory ran out) and echoed its one "line" raw to stderr.
#[test]
fn a_golden_that_is_not_a_trace_is_refused_after_a_bounded_read() {
    let out = check_against(Path::new("/dev/zero"));
    assert_no_abort(&out);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    assert!(err.contains("line 1 is longer than 65536 bytes"), "{err}");
    assert!(err.len() < 1000, "nothing echoed: {} bytes", err.len());
}

/// Regression: a divergent line was shown whole and raw, terminal escapes and all.
#[test]
fn a_divergence_shows_long_lines_cut_and_control_bytes_escaped() {
    let dir = tempfile::tempdir().unwrap();
    let golden = dir.path().join("g.ron");
    let hostile = format!("(t: 0, e: \u{1b}]0;pwned\u{7}{})\n", "y".repeat(5000));
    std::fs::write(&golden, hostile).unwrap();
    let out = check_against(&golden);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(!err.contains('\u{1b}') && !err.contains('\u{7}'), "{err:?}");
    assert!(err.contains("\\u{1b}]0;pwned\\u{7}"), "{err}");
    assert!(err.contains("more bytes)"), "{err}");
    assert!(err.len() < 2000, "cut: {} bytes", err.len());
}
