//! The small harness the command-line tests share: run the `hgsim` binary and read what it
//! left. Every module of the `cli` test binary uses what it needs.

use std::path::Path;
use std::process::Output;

use assert_cmd::Command;

/// Runs the `hgsim` binary with `args` and returns its status and output.
pub fn hgsim(args: &[&str]) -> Output {
    Command::cargo_bin("hgsim")
        .unwrap()
        .args(args)
        .output()
        .unwrap()
}

/// The standard error of a finished command, as text.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The names in `dir`, sorted: what a failed command must not have left behind.
pub fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Every file under `dir` (relative path → bytes), except those whose relative path starts
/// with one of `skip` (journals, whose line order depends on which run finished first; Slurm
/// scripts and logs; …).
pub fn files_except(dir: &Path, skip: &[&str]) -> std::collections::BTreeMap<String, Vec<u8>> {
    fn walk(
        root: &Path,
        dir: &Path,
        skip: &[&str],
        out: &mut std::collections::BTreeMap<String, Vec<u8>>,
    ) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, skip, out);
            } else {
                let rel = p.strip_prefix(root).unwrap().to_string_lossy().into_owned();
                if !skip.iter().any(|s| rel.starts_with(s)) {
                    out.insert(rel, std::fs::read(&p).unwrap());
                }
            }
        }
    }
    let mut out = std::collections::BTreeMap::new();
    walk(dir, dir, skip, &mut out);
    out
}

/// The (point, run) units of a journal's lines, sorted: what a resumed shard must end with.
pub fn journal_units(path: &Path) -> Vec<(u64, u64)> {
    let mut units: Vec<(u64, u64)> = std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            (v["point"].as_u64().unwrap(), v["run"].as_u64().unwrap())
        })
        .collect();
    units.sort();
    units
}
