//! Issue 12, items 2, 4, 7 and 8: inputs that checked valid and then aborted, overwrote
//! results, took hours, or reached the terminal raw. Each test is named for what broke.

use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::{Duration, Instant};

use assert_cmd::Command;

fn hgsim(args: &[&str]) -> Output {
    Command::cargo_bin("hgsim")
        .unwrap()
        .args(args)
        .timeout(Duration::from_secs(120))
        .output()
        .unwrap()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A diagnostic's text with miette's wrapping undone: one space between words.
fn unwrapped(text: &str) -> String {
    text.replace('│', " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

fn file(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

const SMALL: &str = "horizon 20 map { size 10 x 10 } hunters { count 1 } gatherers { count 1 }";

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// Regression (item 2): `runs 4000000000` with a 10-point sweep passed `check`, and
/// `experiment` aborted listing every unit, leaving a manifest behind.
#[test]
fn runs_times_points_beyond_the_limit_are_refused_by_check_and_leave_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let f = file(
        dir.path(),
        "many.hgs",
        &format!(
            "scenario \"many\" {{ {SMALL} }}\nexperiment {{ runs 4000000000 vary gatherers.coordination over 0 .. 0.9 step 0.1 }}\n"
        ),
    );
    let check = hgsim(&["check", s(&f)]);
    assert_eq!(check.status.code(), Some(1));
    let err = unwrapped(&text(&check.stderr));
    assert!(
        err.contains(
            "4000000000 runs of each of 10 points: 40000000000 runs, more than the 1000000"
        ),
        "{err}"
    );
    let out = dir.path().join("out");
    let exp = hgsim(&["experiment", s(&f), "--out", s(&out)]);
    assert_eq!(exp.status.code(), Some(1), "{}", text(&exp.stderr));
    assert!(!out.exists(), "no manifest left behind");

    // The same limit holds for `--runs` on the command line, and for `hgsim run`.
    let ok = file(
        dir.path(),
        "ok.hgs",
        &format!(
            "scenario \"ok\" {{ {SMALL} }}\nexperiment {{ runs 2 vary gatherers.coordination over [0, 1] }}\n"
        ),
    );
    let exp = hgsim(&["experiment", s(&ok), "--runs", "600000", "--out", s(&out)]);
    assert_eq!(exp.status.code(), Some(1));
    assert!(
        text(&exp.stderr).contains("more than the 1000000"),
        "{}",
        text(&exp.stderr)
    );
    assert!(!out.exists());
    let run = hgsim(&["run", s(&ok), "--runs", "4000000000"]);
    assert_eq!(run.status.code(), Some(1));
    assert!(text(&run.stderr).contains("more than the 1000000 one command may do"));
}

/// Regression (item 4): `variant "a b"` and `variant "a-b"` checked fine, then wrote the
/// same plot file and failed at the very end, after some results were committed.
#[test]
fn variants_whose_names_make_the_same_file_name_get_distinct_plots_and_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let f = file(
        dir.path(),
        "v.hgs",
        &format!(
            "scenario \"v\" {{ {SMALL} }}\nexperiment {{\n  runs 2\n  variant \"a-b\" {{ }}\n  variant \"a b\" {{ gatherers.coordination = 1 }}\n}}\n"
        ),
    );
    let check = hgsim(&["check", s(&f)]);
    assert_eq!(check.status.code(), Some(0), "{}", text(&check.stderr));
    let err = unwrapped(&text(&check.stderr));
    assert!(
        err.contains("the variants \"a-b\" and \"a b\" have the same file name, `a-b`"),
        "{err}"
    );
    assert!(
        err.contains("v.hgs:5:3"),
        "the second variant's span: {err}"
    );
    assert!(
        err.contains("the first of that file name"),
        "the first's: {err}"
    );
    assert!(err.contains("plots/agents-a-b_2-TEAM.svg"), "{err}");
    let out = dir.path().join("out");
    let exp = hgsim(&["experiment", s(&f), "--out", s(&out)]);
    assert_eq!(exp.status.code(), Some(0), "{}", text(&exp.stderr));
    for plot in [
        "plots/agents-a-b-hunters.svg",
        "plots/agents-a-b_2-hunters.svg",
        "plots/agents-a-b-gatherers.svg",
        "plots/agents-a-b_2-gatherers.svg",
    ] {
        assert!(out.join(plot).is_file(), "{plot}");
    }
}

/// Regression (item 7): a sweep over the seed of a large scattered map rebuilt the map for
/// every point (0.07 s each; 100 000 points would have taken two hours).
#[test]
fn a_sweep_that_would_rebuild_a_large_map_for_every_point_is_refused_quickly() {
    let dir = tempfile::tempdir().unwrap();
    let f = file(
        dir.path(),
        "big.hgs",
        "scenario \"big\" {\n  map { size 4096 x 4096 scatter 100000 blocks size 2 .. 5 }\n  hunters { count 1 }\n  gatherers { count 1 }\n}\nexperiment { vary seed over 1 .. 200 step 1 }\n",
    );
    let started = Instant::now();
    let check = hgsim(&["check", s(&f)]);
    let took = started.elapsed();
    assert_eq!(check.status.code(), Some(1), "{}", text(&check.stderr));
    let err = unwrapped(&text(&check.stderr));
    assert!(
        err.contains("rebuilds the map for each of its 200 points"),
        "{err}"
    );
    assert!(err.contains("more than the 2147483648"), "{err}");
    assert!(took < Duration::from_secs(30), "took {took:?}");
}

/// Regression (item 8): a seed above 2^53 was silently rounded (2^53 + 1 ran as 2^53).
#[test]
fn seeds_that_a_number_cannot_hold_exactly_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let f = file(
        dir.path(),
        "seed.hgs",
        &format!("scenario \"s\" {{ seed 9007199254740993 {SMALL} }}\n"),
    );
    let check = hgsim(&["check", s(&f)]);
    assert_eq!(check.status.code(), Some(1));
    assert!(text(&check.stderr).contains("outside 0 ..= 9007199254740991"));
    let ok = file(
        dir.path(),
        "ok.hgs",
        &format!("scenario \"s\" {{ {SMALL} }}\n"),
    );
    let run = hgsim(&["run", s(&ok), "--seed", "9007199254740993"]);
    assert_eq!(run.status.code(), Some(1), "{}", text(&run.stderr));
    let exact = hgsim(&[
        "run",
        s(&ok),
        "--seed",
        "9007199254740991",
        "--format",
        "json",
    ]);
    assert_eq!(exact.status.code(), Some(0), "{}", text(&exact.stderr));
    assert!(text(&exact.stdout).contains("9007199254740991"));
}

/// Regression (item 8): escape bytes in a scenario name reached the terminal raw.
#[test]
fn terminal_escapes_in_names_are_printed_escaped() {
    let dir = tempfile::tempdir().unwrap();
    let f = file(
        dir.path(),
        "esc.hgs",
        &format!("scenario \"x\u{1b}]0;pwned\u{7}\u{1b}[2J\" {{ {SMALL} runs 2 }}\n"),
    );
    for args in [vec!["check", s(&f)], vec!["run", s(&f)]] {
        let out = hgsim(&args);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        let all = format!("{}{}", text(&out.stdout), text(&out.stderr));
        assert!(
            !all.contains('\u{1b}') && !all.contains('\u{7}'),
            "{args:?}: {all:?}"
        );
        assert!(
            all.contains("x\\u{1b}]0;pwned\\u{7}\\u{1b}[2J"),
            "{args:?}: {all}"
        );
    }
}

/// Regression (item 8): a manifest naming 4 000 000 000 shards made `merge` loop and
/// allocate over all of them.
#[test]
fn a_manifest_with_absurd_shards_is_refused_by_merge_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let f = file(
        dir.path(),
        "m.hgs",
        &format!(
            "scenario \"m\" {{ {SMALL} }}\nexperiment {{ runs 2 vary gatherers.coordination over [0, 1] }}\n"
        ),
    );
    let out = dir.path().join("out");
    let shard = hgsim(&["experiment", s(&f), "--out", s(&out), "--shard", "1/2"]);
    assert_eq!(shard.status.code(), Some(0), "{}", text(&shard.stderr));
    let manifest = out.join("manifest.json");
    let edited = std::fs::read_to_string(&manifest)
        .unwrap()
        .replace("\"shards\": 2", "\"shards\": 4000000000");
    std::fs::write(&manifest, edited).unwrap();
    let started = Instant::now();
    let merge = hgsim(&["merge", s(&out)]);
    assert!(started.elapsed() < Duration::from_secs(20));
    assert_ne!(merge.status.code(), Some(0));
    assert!(
        text(&merge.stderr).contains("names 4000000000 shards, and there are 1 to 100000"),
        "{}",
        text(&merge.stderr)
    );
}

/// Regression (item 8): `runs.csv` cells that begin with `=`, `+`, `-`, `@` were written
/// as they are, and spreadsheets ran them as formulas.
#[test]
fn variant_names_that_look_like_formulas_are_neutralised_in_runs_csv() {
    let dir = tempfile::tempdir().unwrap();
    let f = file(
        dir.path(),
        "csv.hgs",
        &format!(
            "scenario \"c\" {{ {SMALL} }}\nexperiment {{ runs 1 variant \"=HYPERLINK(1)\" {{ }} variant \"@x\" {{ }} variant \"ok\" {{ }} }}\n"
        ),
    );
    let out = dir.path().join("out");
    let exp = hgsim(&["experiment", s(&f), "--out", s(&out)]);
    assert_eq!(exp.status.code(), Some(0), "{}", text(&exp.stderr));
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let cells: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(cells, ["'=HYPERLINK(1)", "'@x", "ok"], "{csv}");
}

/// Issue 11.7: bases given by `extends` are read like any input. A chain of generated files
/// as long as anyone likes, a file extending itself, a base larger than the source limit, a
/// directory, a device and bytes that are no text each get a diagnostic, at once, exit 1.
#[test]
fn hostile_bases_of_extends_are_refused_at_once_without_panic() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for k in 0..1000 {
        file(
            d,
            &format!("c{k}.hgs"),
            &format!("scenario \"c{k}\" extends \"c{}.hgs\" {{}}\n", k + 1),
        );
    }
    file(
        d,
        "self.hgs",
        "scenario \"self\" extends \"./self.hgs\" {}\n",
    );
    let huge = format!(
        "scenario \"huge\" {{ {SMALL} }}\n#{}\n",
        "x".repeat(hgsim::lang::MAX_SOURCE_BYTES)
    );
    file(d, "huge.hgs", &huge);
    file(d, "to-huge.hgs", "scenario \"t\" extends \"huge.hgs\" {}\n");
    std::fs::create_dir(d.join("folder.hgs")).unwrap();
    file(
        d,
        "to-folder.hgs",
        "scenario \"t\" extends \"folder.hgs\" {}\n",
    );
    file(
        d,
        "to-device.hgs",
        "scenario \"t\" extends \"/dev/zero\" {}\n",
    );
    std::fs::write(d.join("noise.hgs"), [0u8, 159, 146, 150, 255, 10, 123, 125]).unwrap();
    file(
        d,
        "to-noise.hgs",
        "scenario \"t\" extends \"noise.hgs\" {}\n",
    );
    let cases = [
        ("c0.hgs", "more than 16 files in a chain of `extends`"),
        ("self.hgs", "extends itself"),
        (
            "to-huge.hgs",
            "is larger than the 1 MiB a scenario file may have",
        ),
        ("to-folder.hgs", "cannot read the base"),
        ("to-device.hgs", "is not a `.hgs` scenario file"),
        ("to-noise.hgs", "is not UTF-8 text"),
    ];
    for (name, message) in cases {
        let start = Instant::now();
        let out = hgsim(&["check", s(&d.join(name))]);
        let err = unwrapped(&text(&out.stderr));
        assert_eq!(out.status.code(), Some(1), "{name}: {err}");
        assert!(err.contains(message), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "{name} took {:?}",
            start.elapsed()
        );
    }
}
