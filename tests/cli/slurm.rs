//! `hgsim experiment --slurm` without a cluster: the job scripts `--dry-run` writes (absolute
//! paths, shard arguments, shell quoting, the merge's dependency), the manifest written before
//! any task starts, a missing or failing `sbatch`, a fake `sbatch` on PATH for the submit path,
//! bad flags, and the array simulated locally (every task at once, then the merge) against an
//! unsharded run. Also the local faults a Slurm task meets: a shard killed with SIGKILL at
//! random moments and resumed, and a journal cut at random bytes of its last row.
//! `tests/slurm/e2e.sh` runs the same on a real one-node cluster.

use crate::harness;

use crate::harness::journal_units;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command as Process, Output};

use assert_cmd::Command;
use serde_json::Value;

const SWEEP: &str = "tests/experiments/sweep.hgs";
const VARIANTS: &str = "tests/experiments/variants.hgs";

/// `--set` flags with spaces, parentheses, quotes and a `#`: all valid settings, so that the
/// tasks' command line must carry them through a shell unchanged to give the same results.
const SETS: [&str; 3] = [
    "hunters.margins=3 .. 12",
    "gatherers.start=(1, 1)",
    "hunters.margins.certain = 6 # it's \"6\", `$HOME` & more",
];

fn hgsim() -> Command {
    Command::cargo_bin("hgsim").unwrap()
}

fn exe() -> PathBuf {
    assert_cmd::cargo::cargo_bin("hgsim")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The flags every run of the simulated array uses, besides `--slurm` and its own.
fn sweep_flags() -> Vec<String> {
    let mut v = vec!["--seed".into(), "9".into(), "--runs".into(), "3".into()];
    for s in SETS {
        v.push("--set".into());
        v.push(s.into());
    }
    v
}

/// Every file under `dir` (relative path → bytes) except journals, the manifest and the
/// Slurm scripts and logs.
fn results(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    harness::files_except(dir, &["shards", "slurm", "manifest.json"])
}

/// A copy of the sweep in a directory whose name needs quoting.
fn scenario_copy(tmp: &Path) -> PathBuf {
    let dir = tmp.join("my scenarios");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("sweep.hgs");
    std::fs::copy(repo().join(SWEEP), &file).unwrap();
    file
}

fn dry_run(cwd: &Path, file: &str, out: &str, extra: &[&str]) -> Output {
    hgsim()
        .current_dir(cwd)
        .env("PATH", "/nonexistent")
        .args(["experiment", file, "--slurm", "--dry-run", "--out", out])
        .args(sweep_flags())
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn a_dry_run_writes_the_manifest_and_scripts_with_absolute_paths_and_quoted_flags() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().canonicalize().unwrap();
    let file = scenario_copy(&root);
    // Relative paths on the command line; no sbatch on PATH is needed for a dry run.
    let out = dry_run(
        &root,
        "my scenarios/sweep.hgs",
        "results",
        &[
            "--array",
            "3",
            "--partition",
            "short",
            "--time",
            "00:05:00",
            "--cpus-per-task",
            "2",
        ],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let dir = root.join("results");
    assert!(
        text(&out.stderr).contains("nothing submitted"),
        "{}",
        text(&out.stderr)
    );
    assert!(
        stdout.contains(&format!(
            "sbatch --parsable {}/slurm/task.sbatch",
            dir.display()
        )),
        "{stdout}"
    );
    assert!(
        stdout.contains(&format!(
            "sbatch --parsable --dependency=afterok:<array job id> {}/slurm/merge.sbatch",
            dir.display()
        )),
        "{stdout}"
    );

    // The manifest is there before any task runs, for 3 shards; no journal yet.
    let manifest: Value =
        serde_json::from_slice(&std::fs::read(dir.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["shards"], 3);
    assert_eq!(manifest["file"], file.to_str().unwrap());
    assert_eq!(manifest["sets"].as_array().unwrap().len(), SETS.len());
    assert!(dir.join("shards").is_dir());
    assert_eq!(std::fs::read_dir(dir.join("shards")).unwrap().count(), 0);

    let task = std::fs::read_to_string(dir.join("slurm/task.sbatch")).unwrap();
    let d = dir.display();
    for line in [
        "#!/bin/bash".to_string(),
        "#SBATCH --array=0-2".into(),
        "#SBATCH --requeue".into(),
        "#SBATCH --open-mode=append".into(),
        format!("#SBATCH --output={d}/slurm/task-%A_%a.out"),
        "#SBATCH --cpus-per-task=2".into(),
        "#SBATCH --partition=short".into(),
        "#SBATCH --time=00:05:00".into(),
        "shard=$((SLURM_ARRAY_TASK_ID + 1))".into(),
    ] {
        assert!(
            task.lines().any(|l| l == line),
            "no line {line:?} in\n{task}"
        );
    }
    let exec = task.lines().find(|l| l.starts_with("exec ")).unwrap();
    // What the shell reads from the line, word by word (`$shard` is the one expansion).
    let words = shlex::split(exec).expect("a line a shell can read");
    let (exe_text, file_text, d_text) = (
        exe().display().to_string(),
        file.display().to_string(),
        d.to_string(),
    );
    let expected = [
        "exec",
        exe_text.as_str(),
        "experiment",
        file_text.as_str(),
        "--out",
        d_text.as_str(),
        "--shard",
        "$shard/3",
        "--resume",
        "-q",
        "--jobs",
        "2",
        "--seed",
        "9",
        "--runs",
        "3",
        "--set",
        "hunters.margins=3 .. 12",
        "--set",
        "gatherers.start=(1, 1)",
        "--set",
        "hunters.margins.certain = 6 # it's \"6\", `$HOME` & more",
    ];
    assert_eq!(words, expected);
    assert!(
        exec.contains("\"$shard/3\""),
        "the shard number is expanded by the shell: {exec}"
    );
    assert!(Path::new(exe().to_str().unwrap()).is_absolute());

    let merge = std::fs::read_to_string(dir.join("slurm/merge.sbatch")).unwrap();
    assert!(merge.contains(&format!("#SBATCH --output={d}/slurm/merge-%j.out")));
    assert!(merge.contains("#SBATCH --partition=short"));
    assert!(merge.contains("#SBATCH --time=00:05:00"));
    assert!(merge.ends_with(&format!("exec {} merge {d}\n", exe().display())));

    // Default size: min(4, runs); the same directory takes the same experiment again.
    let again = dry_run(
        &root,
        "my scenarios/sweep.hgs",
        "results",
        &["--array", "3"],
    );
    assert!(again.status.success(), "{}", text(&again.stderr));
    let other = dry_run(&root, "my scenarios/sweep.hgs", "four", &[]);
    assert!(other.status.success(), "{}", text(&other.stderr));
    let task = std::fs::read_to_string(root.join("four/slurm/task.sbatch")).unwrap();
    assert!(task.contains("#SBATCH --array=0-3\n"), "{task}");
    assert!(task.contains("#SBATCH --cpus-per-task=1\n") && task.contains("--jobs 1 "));
}

/// Runs the generated task script of every array task again, one after another (as after a
/// requeue of finished tasks), then the merge script, with the environment Slurm gives them.
fn simulate_array(dir: &Path, tasks: u32) {
    let script = dir.join("slurm/task.sbatch");
    let children: Vec<_> = (0..tasks)
        .map(|k| {
            Process::new("bash")
                .arg(&script)
                .env("SLURM_ARRAY_TASK_ID", k.to_string())
                .env("SLURM_JOB_ID", (100 + k).to_string())
                .current_dir("/")
                .output()
        })
        .collect();
    for (k, c) in children.into_iter().enumerate() {
        let c = c.unwrap();
        assert!(
            c.status.success(),
            "task {k}: {}\n{}",
            text(&c.stdout),
            text(&c.stderr)
        );
        assert!(
            text(&c.stderr).contains(&format!("shard {}/{tasks} done", k + 1)),
            "{}",
            text(&c.stderr)
        );
    }
    let merge = Process::new("bash")
        .arg(dir.join("slurm/merge.sbatch"))
        .current_dir("/")
        .output()
        .unwrap();
    assert!(merge.status.success(), "merge: {}", text(&merge.stderr));
}

#[test]
fn the_array_simulated_locally_merges_to_the_unsharded_results() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().canonicalize().unwrap();
    let file = scenario_copy(&root);
    let out = dry_run(&root, file.to_str().unwrap(), "array", &["--array", "3"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let dir = root.join("array");
    let manifest = std::fs::read(dir.join("manifest.json")).unwrap();

    // Every task at once, as Slurm may start them, in the directory whose manifest hgsim
    // wrote: none races to create it, they all resume it.
    let handles: Vec<_> = (0..3u32)
        .map(|k| {
            let script = dir.join("slurm/task.sbatch");
            std::thread::spawn(move || {
                Process::new("bash")
                    .arg(script)
                    .env("SLURM_ARRAY_TASK_ID", k.to_string())
                    .current_dir("/")
                    .output()
                    .unwrap()
            })
        })
        .collect();
    for h in handles {
        let o = h.join().unwrap();
        assert!(o.status.success(), "{}", text(&o.stderr));
    }
    assert_eq!(
        std::fs::read(dir.join("manifest.json")).unwrap(),
        manifest,
        "the tasks keep the manifest"
    );
    assert!(!dir.join("runs.csv").exists(), "tasks do not merge");
    // A task run again (a requeue after it finished) finds its shard complete.
    simulate_array(&dir, 3);

    let whole = root.join("whole");
    let local = hgsim()
        .args(["experiment", file.to_str().unwrap(), "--out"])
        .arg(&whole)
        .args(sweep_flags())
        .output()
        .unwrap();
    assert!(local.status.success(), "{}", text(&local.stderr));
    let (a, b) = (results(&whole), results(&dir));
    assert!(a.contains_key("runs.csv") && a.contains_key("summary.json"));
    assert!(a.keys().any(|k| k.starts_with("plots/")), "{:?}", a.keys());
    assert_eq!(a, b, "merged array = unsharded run, byte for byte");
    // The settings did reach the tasks: R_u = 12 skips R_c = 14 and R_c is swept.
    let csv = String::from_utf8(b["runs.csv"].clone()).unwrap();
    assert_eq!(csv.lines().count(), 1 + 4 * 3, "{csv}");

    // Outside Slurm, the task script says what is wrong.
    let bare = Process::new("bash")
        .arg(dir.join("slurm/task.sbatch"))
        .env_remove("SLURM_ARRAY_TASK_ID")
        .output()
        .unwrap();
    assert!(!bare.status.success());
    assert!(text(&bare.stderr).contains("submit this script with sbatch"));
}

#[test]
fn without_sbatch_on_path_nothing_is_written_or_submitted() {
    let tmp = tempfile::tempdir().unwrap();
    let empty = tmp.path().join("bin");
    std::fs::create_dir(&empty).unwrap();
    let dir = tmp.path().join("out");
    let out = hgsim()
        .env("PATH", &empty)
        .args(["experiment", SWEEP, "--slurm", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains("`sbatch` is not on PATH"), "{err}");
    assert!(err.contains("nothing was written or submitted"), "{err}");
    assert!(err.contains("--dry-run"), "{err}");
    assert!(!dir.exists());
    // An invalid file is invalid input first, sbatch or not.
    let plain = tmp.path().join("plain.hgs");
    std::fs::write(
        &plain,
        r#"scenario "s" { map { size 10 x 10 } hunters { count 1 } gatherers { count 1 } }"#,
    )
    .unwrap();
    let out = hgsim()
        .env("PATH", &empty)
        .arg("experiment")
        .arg(&plain)
        .args(["--slurm", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("no `experiment { … }` block"));
    assert!(!dir.exists());
}

/// A fake `sbatch` that records its arguments and prints job ids, or fails when asked to.
fn fake_sbatch(bin: &Path, log: &Path, fail_on: Option<&str>) {
    std::fs::create_dir_all(bin).unwrap();
    let fail = match fail_on {
        Some(pattern) => format!(
            "case \"$*\" in *{pattern}*) echo 'sbatch: error: Batch job submission failed: \
             Invalid partition name specified' >&2; exit 1;; esac\n"
        ),
        None => String::new(),
    };
    let script = format!(
        "#!/bin/sh\n{fail}printf '%s\\n' \"$*\" >> '{}'\nn=$(wc -l < '{}')\necho \"$((4200 + n));cluster\"\n",
        log.display(),
        log.display()
    );
    let path = bin.join("sbatch");
    std::fs::write(&path, script).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
}

fn submit_with(bin: &Path, dir: &Path, extra: &[&str]) -> Output {
    hgsim()
        .env("PATH", format!("{}:/usr/bin:/bin", bin.display()))
        .args(["experiment", SWEEP, "--slurm", "--out"])
        .arg(dir)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn a_fake_sbatch_sees_the_array_then_the_merge_with_its_dependency() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().canonicalize().unwrap();
    let (bin, log) = (root.join("bin"), root.join("sbatch.log"));
    fake_sbatch(&bin, &log, None);
    let dir = root.join("out");
    let out = submit_with(&bin, &dir, &["--array", "2"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let calls = std::fs::read_to_string(&log).unwrap();
    let d = dir.display();
    assert_eq!(
        calls,
        format!(
            "--parsable {d}/slurm/task.sbatch\n\
             --parsable --dependency=afterok:4201 {d}/slurm/merge.sbatch\n"
        )
    );
    let stderr = text(&out.stderr);
    for want in [
        "submitted job array 4201 (2 tasks",
        "merge job 4202",
        "squeue -j 4201,4202",
        "sacct -j 4201,4202",
        "scontrol requeue 4201_K",
        "scontrol update JobId=4202 Dependency=afterok:4201_0:4201_1",
    ] {
        assert!(stderr.contains(want), "no {want:?} in\n{stderr}");
    }
    assert!(std::fs::read_to_string(dir.join("slurm/task.sbatch"))
        .unwrap()
        .contains("#SBATCH --array=0-1\n"));
}

#[test]
fn a_failing_sbatch_is_reported_with_what_was_and_was_not_submitted() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().canonicalize().unwrap();
    let bin = root.join("bin-array");
    fake_sbatch(&bin, &root.join("a.log"), Some("task.sbatch"));
    let out = submit_with(&bin, &root.join("a"), &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains("the job array was not submitted"), "{err}");
    assert!(err.contains("Invalid partition name"), "{err}");

    let bin = root.join("bin-merge");
    fake_sbatch(&bin, &root.join("m.log"), Some("dependency"));
    let dir = root.join("m");
    let out = submit_with(&bin, &dir, &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(
        err.contains("the job array 4201 was submitted, but its merge job was not"),
        "{err}"
    );
    assert!(
        err.contains(&format!(
            "sbatch --dependency=afterok:4201 {}/slurm/merge.sbatch",
            dir.display()
        )),
        "{err}"
    );
}

#[test]
fn bad_flags_are_refused_and_change_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().canonicalize().unwrap();
    let dir = root.join("out");
    let d = dir.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["--slurm", "--array", "0"], "--array 0"),
        (&["--slurm", "--time", "1:2"], "--time `1:2`"),
        (&["--slurm", "--time", "00:61:00"], "HH:MM:SS"),
        (&["--slurm", "--time", "00:00:00"], "zero"),
        (&["--slurm", "--cpus-per-task", "0"], "--cpus-per-task 0"),
        (&["--slurm", "--partition", "a b"], "--partition"),
        (&["--slurm", "--array", "100"], "only 16 runs"),
        (&["--slurm", "--shard", "1/2"], "--shard"),
        (&["--array", "4"], "--slurm"),
        (&["--dry-run"], "--slurm"),
    ];
    for (flags, want) in cases {
        let out = hgsim()
            .args(["experiment", SWEEP, "--dry-run", "--out", d])
            .args(flags.iter().filter(|f| **f != "--dry-run"))
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(1),
            "{flags:?}: {}",
            text(&out.stderr)
        );
        let err = text(&out.stderr);
        assert!(err.contains(want), "{flags:?}: no {want:?} in {err}");
        assert!(!dir.exists(), "{flags:?} wrote something");
    }

    // A path that Slurm's #SBATCH --output lines cannot carry.
    let spaced = root.join("with space");
    let out = hgsim()
        .args(["experiment", SWEEP, "--slurm", "--dry-run", "--out"])
        .arg(&spaced)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("#SBATCH"),
        "{}",
        text(&out.stderr)
    );
    assert!(!spaced.exists());

    // A directory of something else, or of another experiment, or of another split.
    let busy = root.join("busy");
    std::fs::create_dir(&busy).unwrap();
    std::fs::write(busy.join("notes.txt"), "mine").unwrap();
    let slurm = |file: &str, dir: &Path, extra: &[&str]| {
        hgsim()
            .args(["experiment", file, "--slurm", "--dry-run", "--out"])
            .arg(dir)
            .args(extra)
            .output()
            .unwrap()
    };
    let out = slurm(SWEEP, &busy, &[]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("not empty"));
    assert_eq!(std::fs::read_dir(&busy).unwrap().count(), 1);

    let mine = root.join("mine");
    assert!(slurm(SWEEP, &mine, &["--array", "3"]).status.success());
    let before = std::fs::read(mine.join("manifest.json")).unwrap();
    let out = slurm(VARIANTS, &mine, &[]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("another experiment"));
    let out = slurm(SWEEP, &mine, &["--array", "2"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("split into 3 shards"));
    // Once a shard has begun, submitting again needs --resume.
    std::fs::write(mine.join("shards/2-of-3.jsonl"), "").unwrap();
    let out = slurm(SWEEP, &mine, &["--array", "3"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("--resume"),
        "{}",
        text(&out.stderr)
    );
    assert!(slurm(SWEEP, &mine, &["--array", "3", "--resume"])
        .status
        .success());
    assert_eq!(std::fs::read(mine.join("manifest.json")).unwrap(), before);
}

// ---- Local faults of a shard: what a Slurm task killed or preempted leaves behind. ----

/// A small deterministic generator for kill moments and cut offsets.
fn next(state: &mut u64) -> u64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    *state
}

fn merged_equal_to_whole(whole: &Path, dir: &Path) {
    let out = hgsim().arg("merge").arg(dir).output().unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(results(whole), results(dir));
}

#[test]
fn shards_killed_at_random_moments_resume_and_merge_to_the_unsharded_results() {
    let tmp = tempfile::tempdir().unwrap();
    let runs = ["--runs", "24", "--jobs", "2"];
    let whole = tmp.path().join("whole");
    let started = std::time::Instant::now();
    let out = hgsim()
        .args(["experiment", SWEEP, "--out"])
        .arg(&whole)
        .args(runs)
        .output()
        .unwrap();
    assert!(out.status.success());
    let took = started.elapsed();
    let mut interrupted = 0;
    for seed in [3u64, 17, 2024] {
        let mut rng = seed;
        let dir = tmp.path().join(format!("seed-{seed}"));
        for index in 1..=2 {
            let shard = format!("{index}/2");
            // Kill each shard at a random moment within about its share of the whole run.
            let fraction = 0.05 + (next(&mut rng) % 1000) as f64 / 1000.0 * 0.5;
            let mut child = Process::new(exe())
                .args(["experiment", SWEEP, "--shard", &shard, "--out"])
                .arg(&dir)
                .args(runs)
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::null())
                .spawn()
                .unwrap();
            std::thread::sleep(took.mul_f64(fraction));
            let _ = child.kill(); // SIGKILL
            let _ = child.wait();
            let journal = dir.join(format!("shards/{index}-of-2.jsonl"));
            let before = std::fs::read_to_string(&journal)
                .map(|b| b.lines().count())
                .unwrap_or(0);
            if before < 48 {
                interrupted += 1;
            }
            let mut again = hgsim();
            again
                .args(["experiment", SWEEP, "--shard", &shard, "--out"])
                .arg(&dir)
                .args(runs);
            if dir.join("manifest.json").exists() {
                again.arg("--resume");
            }
            let out = again.output().unwrap();
            assert!(out.status.success(), "{}", text(&out.stderr));
            let units = journal_units(&journal);
            let mut dedup = units.clone();
            dedup.dedup();
            assert_eq!(units, dedup, "seed {seed}, shard {shard}: no run twice");
            assert_eq!(units.len(), 48, "seed {seed}, shard {shard}: none lost");
        }
        merged_equal_to_whole(&whole, &dir);
    }
    assert!(
        interrupted >= 3,
        "the kills should interrupt the shards ({interrupted} of 6 did)"
    );
}

#[test]
fn a_journal_cut_anywhere_in_its_last_row_resumes_to_the_same_results() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    let ok = hgsim()
        .args(["experiment", SWEEP, "--out"])
        .arg(&whole)
        .output()
        .unwrap();
    assert!(ok.status.success());
    let full = tmp.path().join("full");
    for i in 1..=2 {
        let out = hgsim()
            .args(["experiment", SWEEP, "--shard", &format!("{i}/2"), "--out"])
            .arg(&full)
            .output()
            .unwrap();
        assert!(out.status.success());
    }
    let journal = std::fs::read(full.join("shards/2-of-2.jsonl")).unwrap();
    let last_start = journal[..journal.len() - 1]
        .iter()
        .rposition(|&b| b == b'\n')
        .unwrap()
        + 1;
    let mut rng = 99u64;
    // Cut at the row's first byte, its last (the newline missing), and random bytes between.
    let mut cuts = vec![last_start, journal.len() - 1];
    for _ in 0..4 {
        cuts.push(last_start + (next(&mut rng) as usize % (journal.len() - last_start)));
    }
    for cut in cuts {
        let dir = tmp.path().join(format!("cut-{cut}"));
        std::fs::create_dir_all(dir.join("shards")).unwrap();
        for f in ["manifest.json", "shards/1-of-2.jsonl"] {
            std::fs::copy(full.join(f), dir.join(f)).unwrap();
        }
        std::fs::write(dir.join("shards/2-of-2.jsonl"), &journal[..cut]).unwrap();
        // The merge refuses the cut shard and says how to finish it.
        let refused = hgsim().arg("merge").arg(&dir).output().unwrap();
        assert_eq!(refused.status.code(), Some(2), "cut at {cut}");
        assert!(text(&refused.stderr).contains("shard 2/2: incomplete"));
        let out = hgsim()
            .args(["experiment", SWEEP, "--shard", "2/2", "--resume", "--out"])
            .arg(&dir)
            .output()
            .unwrap();
        assert!(out.status.success(), "cut at {cut}: {}", text(&out.stderr));
        assert_eq!(
            journal_units(&dir.join("shards/2-of-2.jsonl")),
            journal_units(&full.join("shards/2-of-2.jsonl")),
            "cut at {cut}: every run once"
        );
        merged_equal_to_whole(&whole, &dir);
    }
}
