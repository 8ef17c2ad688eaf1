//! `hgsim replay` end to end in headless Chromium: the page opens from disk with networking
//! off, plays to the end, and shows exactly the numbers `hgsim run --format json` reports for
//! the same run; a screenshot at a chosen time shows the map; frames draw well within 16 ms on
//! the paper's standard mission; and the page logs no error.
//!
//! The page writes what it shows into `#hgsim-state` (data attributes) and records any error
//! there too; `--dump-dom` after a virtual-time budget reads it back. Chromium is found on the
//! PATH (`chromium`, as Debian's package installs it) or at `HGSIM_CHROMIUM`; without it these
//! tests fail, unless `HGSIM_SKIP_BROWSER=1` says to skip them.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

const SMALL: &str = "tests/data/replay/small.hgs";

/// The browser, or `None` when the tests are to be skipped.
fn chromium() -> Option<PathBuf> {
    if std::env::var_os("HGSIM_SKIP_BROWSER").is_some_and(|v| v == "1") {
        eprintln!("HGSIM_SKIP_BROWSER=1: skipping the browser test");
        return None;
    }
    if let Some(p) = std::env::var_os("HGSIM_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser", "google-chrome"] {
            let p = dir.join(name);
            if p.is_file() {
                return Some(p);
            }
        }
    }
    panic!(
        "the replay's browser test needs Chromium, and none was found on the PATH: install it \
         (Debian: `apt-get install chromium`; .ci/run does), point HGSIM_CHROMIUM at it, or set \
         HGSIM_SKIP_BROWSER=1 to skip this test"
    );
}

/// What a headless run printed.
struct Browser {
    stdout: String,
    stderr: String,
}

/// Runs headless Chromium as root can, on a fresh profile, with networking off.
fn browse(chrome: &Path, args: &[&str], url: &str) -> Browser {
    let profile = tempfile::tempdir().unwrap();
    let mut child = Command::new(chrome)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-default-apps",
            "--disable-extensions",
            "--no-first-run",
            "--no-default-browser-check",
            "--mute-audio",
            "--hide-scrollbars",
            // No network: every proxied request goes nowhere, and no name resolves.
            "--proxy-server=127.0.0.1:9",
            "--host-resolver-rules=MAP * ~NOTFOUND",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(args)
        .arg(url)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", chrome.display()));
    // Read both pipes on threads so that a chatty browser never blocks.
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let out_thread = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut out, &mut s).ok();
        s
    });
    let err_thread = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut err, &mut s).ok();
        s
    });
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if start.elapsed() > Duration::from_secs(90) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("headless Chromium did not finish within 90 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    Browser {
        stdout: out_thread.join().unwrap(),
        stderr: err_thread.join().unwrap(),
    }
}

/// Fails on anything the page logged to the console (it logs nothing when all is well).
fn assert_no_console_messages(b: &Browser) {
    let logged: Vec<&str> = b
        .stderr
        .lines()
        .filter(|l| l.contains("CONSOLE") || l.contains("Uncaught"))
        .collect();
    assert!(
        logged.is_empty(),
        "the page logged to the console:\n{}",
        logged.join("\n")
    );
}

/// The attributes of the page's `#hgsim-state` element in a dumped DOM.
fn state(dom: &str) -> std::collections::BTreeMap<String, String> {
    let start = dom
        .find("<div id=\"hgsim-state\"")
        .unwrap_or_else(|| panic!("no #hgsim-state in the page:\n{dom}"));
    let tag = &dom[start..start + dom[start..].find('>').unwrap()];
    let mut attrs = std::collections::BTreeMap::new();
    let mut rest = tag;
    while let Some(eq) = rest.find("=\"") {
        let name = rest[..eq].rsplit(' ').next().unwrap().to_string();
        let after = &rest[eq + 2..];
        let end = after.find('"').unwrap();
        let value = after[..end]
            .replace("&quot;", "\"")
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&amp;", "&");
        attrs.insert(name, value);
        rest = &after[end + 1..];
    }
    attrs
}

fn hgsim(args: &[&str]) -> std::process::Output {
    let out = assert_cmd::Command::cargo_bin("hgsim")
        .unwrap()
        .args(args)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "hgsim {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A replay of `scenario`'s run `run` in a new temporary directory.
fn replay(scenario: &str, run: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("replay.html");
    hgsim(&[
        "replay",
        scenario,
        "--run",
        run,
        "--out",
        page.to_str().unwrap(),
    ]);
    (dir, page)
}

fn file_url(p: &Path) -> String {
    format!("file://{}", p.canonicalize().unwrap().display())
}

#[test]
fn played_to_the_end_the_page_shows_the_numbers_of_hgsim_run() {
    let Some(chrome) = chromium() else { return };
    let (_dir, page) = replay(SMALL, "1");
    // Play at 20 time units per second: the page's own playing loop, frame by frame, in
    // virtual time (the budget is virtual; it passes in about a second).
    let b = browse(
        &chrome,
        &["--virtual-time-budget=60000", "--dump-dom"],
        &format!("{}#play&speed=20", file_url(&page)),
    );
    assert_no_console_messages(&b);
    let s = state(&b.stdout);
    assert_eq!(s.get("data-errors"), None, "errors on the page");
    assert_eq!(s.get("data-ended").map(String::as_str), Some("1"), "{s:?}");
    let report: Value =
        serde_json::from_slice(&hgsim(&["run", SMALL, "--format", "json"]).stdout).unwrap();
    let row = &report["per_run"][1];
    assert_eq!(row["run"], 1);
    // The final time: the horizon (tasks respawn, so the mission runs to it).
    let time: f64 = s["data-time"].parse().unwrap();
    assert_eq!(time, report["horizon"].as_f64().unwrap());
    assert_eq!(
        s["data-gathered"].parse::<u64>().unwrap(),
        row["tasks_gathered"].as_u64().unwrap()
    );
    // Each agent's distance and tasks, bit for bit, in agent order.
    let agents: Vec<&Value> = row["teams"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|t| t["agents"].as_array().unwrap())
        .collect();
    let distances: Vec<f64> = s["data-distances"]
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    let tasks: Vec<u64> = s["data-tasks"]
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(distances.len(), agents.len());
    for (k, a) in agents.iter().enumerate() {
        assert_eq!(distances[k], a["distance"].as_f64().unwrap(), "agent {k}");
        assert_eq!(tasks[k], a["tasks"].as_u64().unwrap(), "agent {k}");
    }
    assert!(
        distances.iter().any(|d| d.fract() != 0.0),
        "8-connected moves: √2 steps"
    );
    assert_eq!(
        s["data-cost"].parse::<f64>().unwrap(),
        row["cost_total"].as_f64().unwrap()
    );
    assert_eq!(
        s["data-eta"].parse::<f64>().unwrap(),
        row["eta_total"].as_f64().unwrap()
    );
    assert_eq!(
        s["data-step"].parse::<u64>().unwrap(),
        row["events"].as_u64().unwrap(),
        "the last step is the last event"
    );
}

#[test]
fn a_screenshot_at_a_chosen_time_shows_the_map() {
    let Some(chrome) = chromium() else { return };
    let (dir, page) = replay(SMALL, "0");
    let png = dir.path().join("shot.png");
    let b = browse(
        &chrome,
        &[
            "--virtual-time-budget=5000",
            "--window-size=1000,700",
            &format!("--screenshot={}", png.display()),
        ],
        &format!("{}#t=60&agent=0", file_url(&page)),
    );
    assert_no_console_messages(&b);
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&png).expect("a screenshot"),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (1000, 700));
    let channels = info.color_type.samples();
    assert!(channels >= 3);
    let pixels: Vec<[u8; 3]> = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    let near = |p: &[u8; 3], hex: &str| {
        let c = |i: usize| u8::from_str_radix(&hex[1 + 2 * i..3 + 2 * i], 16).unwrap();
        (0..3).all(|i| p[i].abs_diff(c(i)) <= 3)
    };
    let count = |hex: &str| pixels.iter().filter(|p| near(p, hex)).count();
    // The map's own colours cover a good part of the picture: unknown and frontier cells, true
    // obstacles (the wall and block, seen or not).
    let unknown = count(hgsim::report::svg::colours::UNKNOWN);
    let frontier = count(hgsim::report::svg::colours::FRONTIER);
    let obstacles = count(hgsim::report::svg::colours::HIDDEN_OBSTACLE)
        + count(hgsim::report::svg::colours::OBSTACLE);
    assert!(unknown > 5_000, "{unknown} unknown pixels");
    assert!(frontier > 200, "{frontier} frontier pixels");
    assert!(obstacles > 500, "{obstacles} obstacle pixels");
    let distinct: std::collections::BTreeSet<[u8; 3]> = pixels.iter().copied().collect();
    assert!(
        distinct.len() > 50,
        "not a blank page: {} colours",
        distinct.len()
    );
}

#[test]
fn frames_of_the_papers_standard_mission_draw_well_within_16_ms() {
    let Some(chrome) = chromium() else { return };
    let (_dir, page) = replay("scenarios/paper/confined.hgs", "0");
    let size = std::fs::metadata(&page).unwrap().len();
    assert!(size < 4 << 20, "{size} bytes: at most a few MB");
    // Real time this once (no virtual budget): the page draws frames across the mission, each
    // forced onto the canvas, and reports their times.
    let b = browse(
        &chrome,
        &["--window-size=1400,900", "--dump-dom"],
        &format!("{}#bench=120", file_url(&page)),
    );
    assert_no_console_messages(&b);
    let s = state(&b.stdout);
    assert_eq!(s.get("data-errors"), None);
    let median: f64 = s["data-frame-median"].parse().unwrap();
    let mean: f64 = s["data-frame-mean"].parse().unwrap();
    eprintln!(
        "confined.hgs replay: {size} bytes; frame median {median:.2} ms, mean {mean:.2} ms, max {} ms",
        s["data-frame-max"]
    );
    assert!(median < 16.0, "median frame {median} ms");
}

#[test]
fn keys_buttons_and_the_slider_step_seek_and_play_and_an_agent_shows_its_decision() {
    let Some(chrome) = chromium() else { return };
    let (dir, page) = replay(SMALL, "0");
    // A copy of the page with a script that uses its controls as a person would (DOM events)
    // and notes what the page then shows.
    let driver = r##"<script>
(function () {
  const s = document.getElementById("hgsim-state");
  const notes = [];
  const note = (what) => notes.push(what + "=" + s.getAttribute("data-step") + "@" + s.getAttribute("data-time"));
  const key = (k, shift) => document.dispatchEvent(new KeyboardEvent("keydown", { key: k, shiftKey: !!shift, bubbles: true }));
  note("start");
  key("ArrowRight"); note("right");
  key("ArrowRight"); note("right2");
  key("ArrowLeft"); note("left");
  key("End"); note("end");
  key("ArrowLeft", true); note("shiftleft");
  key("Home"); note("home");
  document.getElementById("b-fwd").click(); note("fwd");
  document.getElementById("b-end").click(); note("bend");
  document.getElementById("b-back").click(); note("bback");
  const slider = document.getElementById("slider");
  slider.value = "60000"; slider.dispatchEvent(new Event("input")); note("slider");
  key(" "); notes.push("playing=" + s.getAttribute("data-playing"));
  key(" "); notes.push("paused=" + s.getAttribute("data-playing"));
  document.querySelector("#agents tbody tr:nth-child(3)").click();
  notes.push("decision=" + document.getElementById("decision").textContent.replace(/[=;]/g, " "));
  s.setAttribute("data-script", notes.join(";"));
})();
</script></body>"##;
    let html = std::fs::read_to_string(&page).unwrap();
    let driven = dir.path().join("driven.html");
    std::fs::write(&driven, html.replacen("</body>", driver, 1)).unwrap();
    let b = browse(
        &chrome,
        &["--virtual-time-budget=2000", "--dump-dom"],
        &file_url(&driven),
    );
    assert_no_console_messages(&b);
    let s = state(&b.stdout);
    assert_eq!(s.get("data-errors"), None);
    let notes: std::collections::BTreeMap<&str, &str> = s["data-script"]
        .split(';')
        .map(|n| n.split_once('=').unwrap())
        .collect();
    let at = |what: &str| -> (u64, f64) {
        let (step, time) = notes[what].split_once('@').unwrap();
        (step.parse().unwrap(), time.parse().unwrap())
    };
    let report: Value =
        serde_json::from_slice(&hgsim(&["run", SMALL, "--runs", "1", "--format", "json"]).stdout)
            .unwrap();
    let events = report["per_run"][0]["events"].as_u64().unwrap();
    assert_eq!(at("start"), (0, 0.0));
    assert_eq!(at("right").0, 1, "→ is one event forward");
    assert_eq!(at("right2").0, 2);
    assert_eq!(at("left"), at("right"), "← is one event back");
    assert_eq!(at("end"), (events, 120.0), "End is the mission's end");
    assert_eq!(at("shiftleft").1, 110.0, "shift ← is 10 time units back");
    assert_eq!(at("home"), (0, 0.0));
    assert_eq!(at("fwd").0, 1, "the forward button");
    assert_eq!(at("bend").0, events, "the end button");
    assert_eq!(at("bback").0, events - 1, "the back button");
    let (step, time) = at("slider");
    assert_eq!(time, 60.0, "the slider seeks");
    assert!(step > 1 && step < events);
    assert_eq!(notes["playing"], "1", "space plays");
    assert_eq!(notes["paused"], "0", "space pauses");
    let decision = notes["decision"];
    assert!(
        decision.contains("G0 took task") && decision.contains("expected gain"),
        "the third agent, G0, explains its last decision: {decision}"
    );
}
