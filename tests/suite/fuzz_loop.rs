//! The bounded mutation loop over the fuzz target's entry point (`fuzz/entry.rs`), run by
//! `cargo test` on every change, so that CI exercises what `cargo fuzz run check` does on a
//! machine without a nightly toolchain: the valid files of `tests/valid` and `scenarios/`
//! mutated byte by byte and token by token from a fixed seed, each through checking,
//! rendering, the `--explain` round trip and a short mission, for a bounded time
//! (`HGSIM_FUZZ_SECONDS`, default 20).

#[path = "../../fuzz/entry.rs"]
mod entry;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use rand::{Rng, RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// The seed corpus: every `.hgs` under the given directories.
fn corpus() -> Vec<(Vec<u8>, PathBuf)> {
    fn walk(dir: &Path, out: &mut Vec<(Vec<u8>, PathBuf)>) {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|e| e == "hgs")
                // The paper's full-resolution sweeps (thousands of points) take seconds each
                // to check in a debug build: the loop's time goes to small inputs instead.
                && !p.to_string_lossy().ends_with("-full.hgs")
            {
                out.push((std::fs::read(&p).unwrap(), dir.to_path_buf()));
            }
        }
    }
    let mut out = Vec::new();
    walk(Path::new("tests/valid"), &mut out);
    walk(Path::new("scenarios"), &mut out);
    out
}

const TOKENS: &[&str] = &[
    "scenario",
    "extends",
    "experiment",
    "map",
    "tasks",
    "knowledge",
    "hunters",
    "gatherers",
    "generalists",
    "{",
    "}",
    "(",
    ")",
    ",",
    "\"",
    "\"\"\"",
    "size",
    "x",
    "0",
    "1",
    "-1",
    "1e9",
    "1e300",
    "0.5",
    "15%",
    "..",
    "step",
    "over",
    "[",
    "]",
    "vary",
    "variant",
    "test",
    "paired",
    "runs",
    "seed",
    "horizon",
    "count",
    "start",
    "speed",
    "sensor",
    "margins",
    "weight",
    "coordination",
    "strategy",
    "random-walk",
    "negotiation",
    "partition",
    "scatter",
    "blocks",
    "wall",
    "block",
    "room",
    "door",
    "free",
    "ascii",
    "file",
    "to",
    "width",
    "moves",
    "density",
    "8",
    "respawn",
    "decay",
    "μ",
    "ρ",
    "τ",
    "#",
    "\n",
    "=",
    "\u{1b}",
    "\\",
];

/// One mutation of `bytes`, sometimes spliced with `other`.
fn mutate(rng: &mut impl Rng, bytes: &mut Vec<u8>, other: &[u8]) {
    let at = |rng: &mut dyn FnMut(usize) -> usize, len: usize| rng(len + 1);
    let mut pick = |n: usize| if n == 0 { 0 } else { rng.random_range(0..n) };
    let len = bytes.len();
    match pick(6) {
        0 if len > 0 => {
            let i = pick(len);
            bytes[i] = pick(256) as u8;
        }
        1 => {
            let i = at(&mut pick, len);
            let t = TOKENS[pick(TOKENS.len())];
            let spaced = format!(" {t} ");
            bytes.splice(i..i, spaced.bytes());
        }
        2 if len > 0 => {
            let i = pick(len);
            let n = pick((len - i).min(64)) + 1;
            bytes.drain(i..i + n);
        }
        3 if len > 0 => {
            let i = pick(len);
            let n = pick((len - i).min(64)) + 1;
            let copy: Vec<u8> = bytes[i..i + n].to_vec();
            let j = at(&mut pick, len);
            bytes.splice(j..j, copy);
        }
        4 if !other.is_empty() => {
            let i = pick(other.len());
            let n = pick((other.len() - i).min(200)) + 1;
            let j = at(&mut pick, len);
            bytes.splice(j..j, other[i..i + n].iter().copied());
        }
        _ => {
            // A number made extreme: the digits at a random place become huge or zero.
            let digits = ["0", "4294967296", "99999999999", "1e308", "-0", "0.0001"];
            let i = at(&mut pick, len);
            bytes.splice(i..i, digits[pick(digits.len())].bytes());
        }
    }
}

#[test]
fn mutated_scenarios_never_break_the_checker_the_explainer_or_a_short_run() {
    let seconds: u64 = std::env::var("HGSIM_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let corpus = corpus();
    assert!(corpus.len() >= 10, "the seed corpus: {}", corpus.len());
    // The seeds themselves first: each must pass as it is.
    for (bytes, base) in &corpus {
        assert!(entry::check_everything(bytes, base), "a seed is valid");
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(12);
    let deadline = Instant::now() + Duration::from_secs(seconds);
    let (mut executions, mut valid) = (0u64, 0u64);
    let mut slowest = (Duration::ZERO, 0u64);
    while Instant::now() < deadline {
        let (seed, base) = &corpus[rng.random_range(0..corpus.len())];
        let other = &corpus[rng.random_range(0..corpus.len())].0;
        let mut input = seed.clone();
        for _ in 0..rng.random_range(1..=8) {
            mutate(&mut rng, &mut input, other);
        }
        let started = Instant::now();
        let outcome = std::panic::catch_unwind(|| entry::check_everything(&input, base));
        let took = started.elapsed();
        if took > slowest.0 {
            slowest = (took, executions);
            if took > Duration::from_secs(2) {
                let _ = std::fs::write(std::env::temp_dir().join("hgsim-fuzz-slowest.hgs"), &input);
            }
        }
        if outcome.is_err() {
            let kept = std::env::temp_dir().join(format!("hgsim-fuzz-{executions}.hgs"));
            let _ = std::fs::write(&kept, &input);
            panic!(
                "input {executions} (from a seed in {}) broke a promise; it is kept in {}:\n{}",
                base.display(),
                kept.display(),
                String::from_utf8_lossy(&input)
            );
        }
        executions += 1;
        if let Ok(true) = outcome {
            valid += 1;
        }
    }
    eprintln!(
        "fuzz loop: {executions} executions in {seconds} s, {valid} of them valid scenarios; \
         the slowest input ({}) took {:?}",
        slowest.1, slowest.0
    );
    assert!(executions > 100, "the loop ran: {executions}");
}
