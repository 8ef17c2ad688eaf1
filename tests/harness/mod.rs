//! The small harness the command-line tests share: run the `hgsim` binary and read what it
//! left. Each test crate includes it with `mod harness;` and uses what it needs.
#![allow(dead_code)]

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
