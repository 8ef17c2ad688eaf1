//! `hgsim render` as a command (LANGUAGE L4.6, L4.7): the SVG is well-formed XML with one
//! marker per agent and per task, its numbers agree with `hgsim run`, the same run gives the
//! same bytes, and bad input (`--at` beyond the horizon, a run beyond the runs, an invalid
//! scenario, an unwritable `--out`) is an error that leaves nothing behind.

use std::process::Output;

use crate::harness::{hgsim, listing, stderr};
use serde_json::Value;

const SMALL: &str = "tests/data/replay/small.hgs";

fn render(extra: &[&str]) -> (String, Output) {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("picture.svg");
    let mut args = vec!["render", SMALL, "--out", svg.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = hgsim(&args);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    (std::fs::read_to_string(&svg).unwrap(), out)
}

/// Elements whose `class` attribute holds every one of `classes`.
fn count(doc: &roxmltree::Document, classes: &[&str]) -> usize {
    doc.descendants()
        .filter(|n| {
            n.attribute("class").is_some_and(|c| {
                let have: Vec<&str> = c.split_whitespace().collect();
                classes.iter().all(|want| have.contains(want))
            })
        })
        .count()
}

fn run_json(run: &str) -> Value {
    let out = hgsim(&["run", SMALL, "--runs", "3", "--format", "json"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    v["per_run"][run.parse::<usize>().unwrap()].clone()
}

#[test]
fn the_picture_at_the_end_is_xml_with_a_marker_per_agent_and_task() {
    let (svg, out) = render(&["--run", "1"]);
    let doc = roxmltree::Document::parse(&svg).expect("the SVG is well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(
        root.tag_name().namespace(),
        Some("http://www.w3.org/2000/svg")
    );
    assert_eq!(
        root.attribute("data-time"),
        Some("120"),
        "the default is the end"
    );
    // Two hunters and two gatherers, each with a label.
    assert_eq!(count(&doc, &["agent"]), 4);
    assert_eq!(count(&doc, &["agent", "hunters"]), 2);
    assert_eq!(count(&doc, &["agent", "gatherers"]), 2);
    let labels: Vec<&str> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("label"))
        .filter_map(|n| n.text())
        .collect();
    assert_eq!(labels, ["H0", "H1", "G0", "G1"]);
    // The perpetual mode keeps six tasks in the world; the gathered ones are shown too, and
    // they are the run's γ_t.
    let live = count(&doc, &["task", "undetected"]) + count(&doc, &["task", "detected"]);
    assert_eq!(live, 6);
    let row = run_json("1");
    assert_eq!(
        count(&doc, &["task", "gathered"]) as u64,
        row["tasks_gathered"].as_u64().unwrap()
    );
    let title = doc
        .descendants()
        .find(|n| n.has_tag_name("title"))
        .and_then(|n| n.text())
        .unwrap();
    assert_eq!(title, "small — run 1 — t = 120 of 120");
    assert!(svg.contains(&format!("γ_t = {} tasks gathered", row["tasks_gathered"])));
    // A legend, and cells coalesced into runs (far fewer rects than the 600 cells).
    assert!(doc
        .descendants()
        .any(|n| n.attribute("id") == Some("legend")));
    let rects = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("cells"))
        .unwrap()
        .children()
        .filter(|n| n.has_tag_name("rect"))
        .count();
    assert!((2..300).contains(&rects), "{rects} rects");
    assert!(String::from_utf8_lossy(&out.stderr).contains("at t = 120"));
    assert!(out.stdout.is_empty(), "messages are not data");
}

#[test]
fn a_picture_at_a_time_shows_that_time_and_is_the_same_every_time() {
    let (a, _) = render(&["--at", "30.5"]);
    let (b, _) = render(&["--at", "30.5"]);
    assert!(a == b, "the same run and time give the same bytes");
    let doc = roxmltree::Document::parse(&a).unwrap();
    assert_eq!(doc.root_element().attribute("data-time"), Some("30.5"));
    let (c, _) = render(&["--at", "0"]);
    let doc0 = roxmltree::Document::parse(&c).unwrap();
    assert_eq!(
        count(&doc0, &["task", "gathered"]),
        0,
        "nothing gathered at 0"
    );
    assert_ne!(a, c);
    // Trails and jobs are drawn once agents have moved and chosen.
    assert!(count(&doc, &["trail"]) >= 1);
    assert!(count(&doc, &["job"]) >= 1);
}

#[test]
fn at_beyond_the_horizon_is_invalid_input_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("p.svg");
    for at in ["120.001", "5000", "-1", "NaN"] {
        let out = hgsim(&["render", SMALL, "--at", at, "--out", svg.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(1), "--at {at}: {}", stderr(&out));
        let err = stderr(&out);
        assert!(err.starts_with("error: --at "), "{err}");
        assert!(err.contains("120"), "the message names the horizon: {err}");
        assert!(listing(dir.path()).is_empty(), "--at {at}: nothing written");
    }
    let out = hgsim(&[
        "render",
        SMALL,
        "--at",
        "5000",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert!(
        stderr(&out).contains("beyond the horizon"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn bad_input_exits_with_a_clear_message_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("p.svg");
    let svg = svg.to_str().unwrap();
    // A run beyond the runs.
    let out = hgsim(&["render", SMALL, "--run", "3", "--out", svg]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("--run 3 is beyond the scenario's 3 run(s)"));
    // A scenario that does not check: the diagnostics of `hgsim check`.
    let bad = "tests/invalid/negative-values.hgs";
    let out = hgsim(&["render", bad, "--out", svg]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("`hunters.weight` is negative"),
        "{}",
        stderr(&out)
    );
    assert!(
        stderr(&out).contains("negative-values.hgs:"),
        "file:line:col"
    );
    // A bad --set.
    let out = hgsim(&["render", SMALL, "--set", "nosuch=1", "--out", svg]);
    assert_eq!(out.status.code(), Some(1));
    assert!(listing(dir.path()).is_empty());
    // An unwritable output: exit 2, naming the path.
    let missing = dir.path().join("no").join("p.svg");
    let out = hgsim(&["render", SMALL, "--out", missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains(missing.to_str().unwrap()));
    assert!(listing(dir.path()).is_empty());
    // Without --out: a usage error.
    let out = hgsim(&["render", SMALL]);
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn overrides_change_the_picture() {
    let (plain, _) = render(&[]);
    let (other, _) = render(&["--seed", "99"]);
    assert_ne!(plain, other);
    let (fewer, _) = render(&["--set", "tasks.count=2"]);
    let doc = roxmltree::Document::parse(&fewer).unwrap();
    assert_eq!(
        count(&doc, &["task", "undetected"]) + count(&doc, &["task", "detected"]),
        2
    );
}
