//! `hgsim replay` as a command (LANGUAGE L4.6, L4.7), without a browser: one self-contained
//! file, the same bytes for the same run, a few MB for the paper's standard mission, and bad
//! input (an invalid scenario, a run beyond the runs, an unwritable `--out`) an error that
//! leaves nothing behind. `browser_replay.rs` opens the pages.

use std::process::Output;

use crate::harness::{hgsim, listing, stderr};

const SMALL: &str = "tests/data/replay/small.hgs";

fn replay(args: &[&str]) -> (Vec<u8>, Output) {
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("r.html");
    let mut all = vec!["replay"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", page.to_str().unwrap()]);
    let out = hgsim(&all);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(listing(dir.path()), ["r.html"], "no temporary file left");
    (std::fs::read(&page).unwrap(), out)
}

#[test]
fn a_replay_is_one_self_contained_page_and_the_same_bytes_every_time() {
    let (a, out) = replay(&[SMALL, "--run", "2"]);
    let (b, _) = replay(&[SMALL, "--run", "2"]);
    assert!(a == b, "same scenario, seed and run: same bytes");
    let text = String::from_utf8(a).unwrap();
    assert!(text.starts_with("<!doctype html>"));
    assert!(text.trim_end().ends_with("</html>"));
    for needle in ["http://", "https://", "src=", "<link", "@import", "url("] {
        assert!(
            !text.contains(needle),
            "the page refers outside itself: {needle}"
        );
    }
    assert!(text.contains(r#""scenario":"small","run":2"#));
    assert!(out.stdout.is_empty(), "messages are not data");
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(
        said.starts_with("wrote a replay of run 2 of \"small\" (") && said.contains(" events, "),
        "{said}"
    );
    let (other_run, _) = replay(&[SMALL, "--run", "1"]);
    let (other_seed, _) = replay(&[SMALL, "--run", "2", "--seed", "6"]);
    assert!(other_run != text.as_bytes() && other_seed != text.as_bytes());
    let (set, _) = replay(&[SMALL, "--set", "hunters.count=3"]);
    assert!(String::from_utf8(set).unwrap().contains(r#""label":"H2""#));
}

#[test]
fn the_papers_standard_mission_fits_in_a_few_megabytes() {
    let (page, _) = replay(&["scenarios/paper/confined.hgs"]);
    assert!(page.len() < 4 << 20, "{} bytes", page.len());
}

#[test]
fn bad_input_exits_with_a_clear_message_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("r.html");
    let page = page.to_str().unwrap();
    // A scenario that does not check: exit 1 and the diagnostics of `hgsim check`.
    let bad = "tests/invalid/negative-values.hgs";
    let out = hgsim(&["replay", bad, "--out", page]);
    let checked = hgsim(&["check", bad]);
    assert_eq!(out.status.code(), Some(1));
    let body = |s: &str| {
        s.lines()
            .take(s.lines().count() - 1)
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(body(&stderr(&out)), body(&stderr(&checked)));
    assert!(stderr(&out).contains("negative-values.hgs:"));
    // A run beyond the runs.
    let out = hgsim(&["replay", SMALL, "--run", "3", "--out", page]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("--run 3 is beyond the scenario's 3 run(s)"),
        "{}",
        stderr(&out)
    );
    // A missing scenario file: exit 2 (an I/O error), naming it.
    let out = hgsim(&["replay", "no/such.hgs", "--out", page]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("no/such.hgs"));
    assert!(listing(dir.path()).is_empty());
    // An unwritable output: a missing directory, or a directory.
    let missing = dir.path().join("missing").join("r.html");
    let out = hgsim(&["replay", SMALL, "--out", missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("cannot write the replay to"));
    assert!(stderr(&out).contains(missing.to_str().unwrap()));
    assert!(listing(dir.path()).is_empty());
    let a_dir = dir.path().join("a-directory");
    std::fs::create_dir(&a_dir).unwrap();
    let out = hgsim(&["replay", SMALL, "--out", a_dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(listing(dir.path()), ["a-directory"]);
    assert!(out.stdout.is_empty());
    // An existing file is replaced only by a whole new one.
    std::fs::write(dir.path().join("old.html"), "old").unwrap();
    let old = dir.path().join("old.html");
    let out = hgsim(&[
        "replay",
        SMALL,
        "--run",
        "9",
        "--out",
        old.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(std::fs::read_to_string(&old).unwrap(), "old");
}
