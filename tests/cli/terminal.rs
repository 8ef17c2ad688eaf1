//! `hgsim` typed at a terminal: commands run on a real pseudo-terminal (portable-pty), as a
//! person runs them, so that the progress bar is drawn.
//!
//! Regression: on a terminal `hgsim experiment` used to sleep forever after its last run
//! (the main thread held the stderr lock for the whole program while the progress bar's
//! tick thread waited for it), writing no results.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use portable_pty::{native_pty_system, CommandBuilder, PtySize};

use crate::harness::hgsim;

/// What a command did on a pseudo-terminal.
struct Typed {
    code: u32,
    /// Everything the terminal showed (stdout and stderr, as a person sees them).
    screen: String,
}

fn binary() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_hgsim"))
}

/// Runs `hgsim args…` in `cwd` on a fresh 100 × 30 pseudo-terminal; fails the test if it
/// has not finished within `limit` (a hang is the bug this guards against).
fn type_command(args: &[&str], cwd: &Path, limit: Duration) -> Typed {
    let pty = native_pty_system()
        .openpty(PtySize {
            rows: 30,
            cols: 100,
            pixel_width: 0,
            pixel_height: 0,
        })
        .expect("a pseudo-terminal");
    let mut cmd = CommandBuilder::new(binary());
    cmd.args(args);
    cmd.cwd(cwd);
    cmd.env("TERM", "xterm-256color");
    cmd.env_remove("NO_COLOR");
    let mut child = pty.slave.spawn_command(cmd).expect("hgsim starts");
    drop(pty.slave);
    let mut reader = pty
        .master
        .try_clone_reader()
        .expect("the terminal's output");
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let mut bytes = Vec::new();
        let mut buf = [0u8; 4096];
        // Ends with EOF or EIO once the command has exited and the terminal is closed.
        while let Ok(n) = reader.read(&mut buf) {
            if n == 0 {
                break;
            }
            bytes.extend_from_slice(&buf[..n]);
        }
        let _ = tx.send(bytes);
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("the command's status") {
            break status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!(
                "`hgsim {}` did not finish within {limit:?} on a terminal",
                args.join(" ")
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    drop(pty.master);
    let bytes = rx
        .recv_timeout(Duration::from_secs(10))
        .expect("the terminal's output ends once the command has exited");
    Typed {
        code: status.exit_code(),
        screen: String::from_utf8_lossy(&bytes).into_owned(),
    }
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The results in `dir`, without the journal (its line order is the order runs finished in).
fn files(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    crate::harness::files_except(dir, &["shards"])
}

#[test]
fn an_experiment_on_a_terminal_draws_its_progress_bar_and_finishes_with_the_quiet_runs_results() {
    let tmp = tempfile::tempdir().unwrap();
    let file = repo().join("tests/experiments/variants.hgs");
    let typed_dir = tmp.path().join("typed");
    let typed = type_command(
        &[
            "experiment",
            file.to_str().unwrap(),
            "--runs",
            "6",
            "--jobs",
            "1",
            "--out",
            typed_dir.to_str().unwrap(),
        ],
        tmp.path(),
        Duration::from_secs(120),
    );
    assert_eq!(typed.code, 0, "{}", typed.screen);
    assert!(
        typed.screen.contains("runs · ") && typed.screen.contains("elapsed"),
        "the progress bar is drawn on a terminal: {}",
        typed.screen
    );
    assert!(typed.screen.contains("wrote "), "{}", typed.screen);
    let quiet_dir = tmp.path().join("quiet");
    let quiet = hgsim(&[
        "experiment",
        file.to_str().unwrap(),
        "--runs",
        "6",
        "-q",
        "--out",
        quiet_dir.to_str().unwrap(),
    ]);
    assert_eq!(quiet.status.code(), Some(0));
    let (typed_files, quiet_files) = (files(&typed_dir), files(&quiet_dir));
    assert!(typed_files.contains_key("summary.json"));
    assert_eq!(
        typed_files, quiet_files,
        "a terminal changes nothing in the results"
    );
}

#[test]
fn a_run_on_a_terminal_draws_its_progress_bar_and_prints_the_quiet_runs_report() {
    let tmp = tempfile::tempdir().unwrap();
    let file = repo().join("tests/experiments/variants.hgs");
    let report = tmp.path().join("report.json");
    let typed = type_command(
        &[
            "run",
            file.to_str().unwrap(),
            "-n",
            "6",
            "-j",
            "1",
            "-f",
            "json",
            "-o",
            report.to_str().unwrap(),
        ],
        tmp.path(),
        Duration::from_secs(120),
    );
    assert_eq!(typed.code, 0, "{}", typed.screen);
    assert!(
        typed.screen.contains("runs · "),
        "the progress bar: {}",
        typed.screen
    );
    assert!(
        typed.screen.contains("wrote the report of 6 runs to"),
        "`run --out` says what it wrote: {}",
        typed.screen
    );
    let quiet = hgsim(&["run", file.to_str().unwrap(), "-n", "6", "-q", "-f", "json"]);
    assert_eq!(quiet.status.code(), Some(0));
    assert_eq!(std::fs::read(&report).unwrap(), quiet.stdout);
}

/// The `hgsim …` lines of the README's "A tour" and experiments sections.
fn readme_commands() -> Vec<Vec<String>> {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let mut out = Vec::new();
    let mut in_block = false;
    let mut section = String::new();
    for line in readme.lines() {
        if let Some(h) = line
            .strip_prefix("## ")
            .or_else(|| line.strip_prefix("### "))
        {
            section = h.to_string();
        }
        if line.starts_with("```") {
            in_block = !in_block && line.trim() == "```sh";
            continue;
        }
        let wanted = section == "A tour" || section.starts_with("Experiments");
        if in_block && wanted && line.starts_with("hgsim ") {
            let command = line.split(" #").next().unwrap().trim();
            out.push(
                command
                    .split_whitespace()
                    .skip(1)
                    .map(String::from)
                    .collect(),
            );
        }
    }
    out
}

#[test]
fn the_readmes_commands_typed_at_a_terminal_all_succeed() {
    let commands = readme_commands();
    assert!(
        commands.len() >= 8,
        "the README's tour lists its commands: {commands:?}"
    );
    // The commands use paths relative to a checkout and write beside them: run them in a
    // scratch directory that sees the checkout's scenarios, with few runs.
    let tmp = tempfile::tempdir().unwrap();
    for dir in ["scenarios", "tests"] {
        std::os::unix::fs::symlink(repo().join(dir), tmp.path().join(dir)).unwrap();
    }
    for args in commands {
        let mut args: Vec<String> = args
            .into_iter()
            .map(|a| {
                // Globs are the shell's job; expand the one the tour uses.
                if a == "scenarios/paper/*.hgs" {
                    "scenarios/paper/simple.hgs".to_string()
                } else {
                    a
                }
            })
            .collect();
        if let Some(k) = args.iter().position(|a| a == "--runs" || a == "-n") {
            args[k + 1] = "2".to_string();
        } else if matches!(args[0].as_str(), "run" | "experiment") {
            args.splice(1..1, ["-n".to_string(), "2".to_string()]);
        }
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let typed = type_command(&refs, tmp.path(), Duration::from_secs(300));
        assert_eq!(
            typed.code,
            0,
            "`hgsim {}` failed on a terminal:\n{}",
            args.join(" "),
            typed.screen
        );
    }
}
