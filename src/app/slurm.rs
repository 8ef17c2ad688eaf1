//! `hgsim experiment FILE --slurm`: runs an experiment as a Slurm job array of shards and a
//! merge job that waits for them.
//!
//! What is written into the output directory `DIR` before anything is submitted:
//! - `manifest.json` for `N` shards, exactly as the first shard would write it. Written here,
//!   not by the tasks, because `N` tasks starting together on an empty directory would race to
//!   create it (and a task finding a non-empty directory without a manifest refuses it). The
//!   tasks then find a matching manifest and only resume.
//! - `shards/`, where each task appends its journal.
//! - `slurm/task.sbatch`: the array `0-(N-1)`; task `K` runs
//!   `hgsim experiment FILE --out DIR --shard $((K+1))/N --resume -q` with the same `--seed`,
//!   `--runs` and `--set` flags. Every path is absolute (the running binary, the scenario file
//!   canonicalized, so the map files it names resolve as they did here, and `DIR`). It is
//!   `--requeue`able and logs with `--open-mode=append` into `slurm/task-<array job>_<task>.out`:
//!   a task that is requeued (preempted, its node lost, `scontrol requeue`) runs again from
//!   the start of its script, and `--resume` makes that a continuation of its shard, since the
//!   journal keeps every finished run.
//! - `slurm/merge.sbatch`: `hgsim merge DIR`, submitted with `--dependency=afterok:<array>`,
//!   so it starts once every task has succeeded and writes the results an unsharded run
//!   writes (`runs.csv`, `summary.json`, `plots/`).
//!
//! Then `sbatch --parsable` submits the array and the merge job, and the job ids are printed
//! with the `squeue`/`sacct` commands that follow them; `--dry-run` stops before submitting
//! and prints the commands instead.
//!
//! Requeues and failures: a task requeued while it runs (`scontrol requeue A_K`, preemption)
//! stays part of the array, and the merge job keeps waiting. A task that failed or was
//! cancelled can be requeued too (`scontrol requeue A_K`) and resumes its shard, but Slurm has
//! marked the merge job's `afterok:A` as failed by then and never re-checks it (the job pends
//! as `DependencyNeverSatisfied`): re-arm it with `scontrol update JobId=M
//! Dependency=afterok:A_0:…:A_(N-1)`, task by task, which Slurm evaluates afresh (printed at
//! submission; `tests/slurm/e2e.sh` does exactly this). Slurm delays a requeued job's start by
//! about two minutes; `scontrol update JobId=A_K StartTime=now` starts it at once.
//!
//! Choices: the array has `min(4, runs)` tasks unless `--array N` says otherwise (more tasks
//! than runs would leave tasks with nothing to do, and is refused); every task asks for
//! `--cpus-per-task` CPUs (default 1) and runs that many worker threads unless `--jobs` is
//! given; the options that name no path (`--partition`, `--time`, `--cpus-per-task`) are
//! `#SBATCH` lines, so the scripts can be resubmitted by hand unchanged. `DIR` appears in
//! `#SBATCH --output` lines, which Slurm parses itself (with `%` patterns), so it may not hold
//! white space, quotes, `%`, `\` or `#`; the scenario file and the binary may be anywhere.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::experiment::shard::{Shard, MAX_SHARDS};

use super::experiment::{claim_dir, default_out, journal_path, prepare, ExperimentOptions};
use super::load::Overrides;
use super::output::Pending;
use super::{Exit, Io};

/// The number of array tasks when `--array` is not given (fewer when there are fewer runs).
pub(crate) const DEFAULT_ARRAY: u32 = 4;

/// `--slurm`'s flags as given on the command line, before validation (clap parses them
/// under their own heading of `hgsim experiment --help`).
#[derive(Debug, Clone, Default, clap::Args)]
#[command(next_help_heading = "Slurm")]
pub struct SlurmFlags {
    /// Submit the experiment to Slurm: a job array of shards and a merge job after them.
    #[arg(long)]
    pub slurm: bool,
    /// The number of array tasks (shards) [default: min(4, runs)].
    #[arg(long, value_name = "N", requires = "slurm")]
    pub array: Option<u32>,
    /// The partition to submit to.
    #[arg(long, value_name = "PARTITION", requires = "slurm")]
    pub partition: Option<String>,
    /// Each job's time limit, `HH:MM:SS` or `D-HH:MM:SS`.
    #[arg(long, value_name = "HH:MM:SS", requires = "slurm")]
    pub time: Option<String>,
    /// CPUs per array task, also its worker threads [default: 1].
    #[arg(long, value_name = "N", requires = "slurm")]
    pub cpus_per_task: Option<u32>,
    /// `--jobs` given explicitly (worker threads per task); set from `hgsim experiment`'s
    /// own `--jobs`.
    #[arg(skip)]
    pub jobs: Option<usize>,
    /// Write the manifest and job scripts, print the sbatch commands, submit nothing.
    #[arg(long, requires = "slurm")]
    pub dry_run: bool,
}

/// Validated options of `hgsim experiment --slurm`.
#[derive(Debug, Clone)]
pub struct SlurmOptions {
    pub file: PathBuf,
    pub overrides: Overrides,
    pub out: Option<PathBuf>,
    /// Array tasks; `None`: `min(DEFAULT_ARRAY, runs)`.
    pub array: Option<u32>,
    pub partition: Option<String>,
    /// A Slurm time limit, checked to be `[D-]HH:MM:SS`.
    pub time: Option<String>,
    pub cpus_per_task: u32,
    /// Worker threads of each task.
    pub jobs: usize,
    pub resume: bool,
    pub dry_run: bool,
    /// The `hgsim` binary the tasks run (absolute).
    pub binary: PathBuf,
}

impl SlurmOptions {
    /// Checks the flags; the message says what is wrong and how to write it.
    pub fn new(
        file: PathBuf,
        overrides: Overrides,
        out: Option<PathBuf>,
        resume: bool,
        flags: SlurmFlags,
        binary: PathBuf,
    ) -> Result<SlurmOptions, String> {
        if let Some(n) = flags.array {
            if n == 0 || n > MAX_SHARDS {
                return Err(format!(
                    "--array {n}: a job array needs 1 to {MAX_SHARDS} tasks, e.g. `--array 8`"
                ));
            }
        }
        if let Some(p) = &flags.partition {
            let ok = !p.is_empty()
                && p.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_-.,".contains(c));
            if !ok {
                return Err(format!(
                    "--partition `{p}` is not a partition name: use letters, digits, `_`, `-`, \
                     `.` (or a comma-separated list), as `sinfo -s` lists them"
                ));
            }
        }
        if let Some(t) = &flags.time {
            check_time(t)?;
        }
        let cpus_per_task =
            match flags.cpus_per_task {
                Some(0) => return Err(
                    "--cpus-per-task 0: a task needs at least one CPU, e.g. `--cpus-per-task 2`"
                        .to_string(),
                ),
                Some(c) => c,
                None => 1,
            };
        if !binary.is_absolute() {
            return Err(format!(
                "the hgsim binary's path {} is not absolute",
                binary.display()
            ));
        }
        Ok(SlurmOptions {
            file,
            overrides,
            out,
            array: flags.array,
            partition: flags.partition,
            time: flags.time,
            cpus_per_task,
            jobs: flags.jobs.unwrap_or(cpus_per_task as usize),
            resume,
            dry_run: flags.dry_run,
            binary,
        })
    }
}

/// Accepts `HH:MM:SS` and `D-HH:MM:SS` (minutes and seconds below 60).
fn check_time(t: &str) -> Result<(), String> {
    let bad = || {
        format!(
            "--time `{t}` is not a time limit: write HH:MM:SS or D-HH:MM:SS, e.g. \
             `--time 02:30:00` or `--time 1-12:00:00`"
        )
    };
    let (days, clock) = match t.split_once('-') {
        Some((d, rest)) => (Some(d), rest),
        None => (None, t),
    };
    let digits = |s: &str| !s.is_empty() && s.len() <= 6 && s.bytes().all(|b| b.is_ascii_digit());
    if let Some(d) = days {
        if !digits(d) {
            return Err(bad());
        }
    }
    let parts: Vec<&str> = clock.split(':').collect();
    if parts.len() != 3 || !parts.iter().all(|p| digits(p)) {
        return Err(bad());
    }
    let (m, s): (u32, u32) = (
        parts[1].parse().map_err(|_| bad())?,
        parts[2].parse().map_err(|_| bad())?,
    );
    if m >= 60 || s >= 60 || parts[1].len() != 2 || parts[2].len() != 2 {
        return Err(bad());
    }
    if t.bytes().all(|b| b == b'0' || b == b':' || b == b'-') {
        return Err(format!(
            "--time `{t}`: a time limit of zero lets no task run; give at least a second"
        ));
    }
    Ok(())
}

/// Quotes `s` for a POSIX shell (shlex): as it is when it holds only safe characters,
/// otherwise quoted so that the shell reads back exactly `s`.
pub(crate) fn shell_quote(s: &str) -> String {
    // shlex refuses only NUL, which neither a command-line argument nor a path can hold.
    shlex::try_quote(s).map_or_else(
        |_| format!("'{}'", s.replace(['\0', '\''], "")),
        |q| q.into_owned(),
    )
}

/// The characters Slurm's `#SBATCH` lines and file-name patterns cannot carry.
fn unsafe_in_directive(path: &str) -> Option<char> {
    path.chars()
        .find(|c| c.is_whitespace() || c.is_control() || "\"'%\\#".contains(*c))
}

fn utf8<'a>(path: &'a Path, what: &str) -> Result<&'a str, String> {
    path.to_str().ok_or_else(|| {
        format!(
            "{what} {} is not UTF-8, which a job script cannot name reliably: move it",
            path.display()
        )
    })
}

/// The two scripts, and what is needed to submit them.
#[derive(Debug, Clone)]
pub struct Scripts {
    pub task: String,
    pub merge: String,
    pub tasks: u32,
}

/// Writes the scripts' text. `file`, `dir` and `binary` are absolute.
pub fn scripts(
    options: &SlurmOptions,
    scenario: &str,
    file: &Path,
    dir: &Path,
    tasks: u32,
) -> Result<Scripts, String> {
    let binary = utf8(&options.binary, "the hgsim binary")?;
    let file = utf8(file, "the scenario file")?;
    let dir_text = utf8(dir, "the output directory")?;
    let name: String = scenario
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "_-.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .take(40)
        .collect();
    let mut common = Vec::new();
    if let Some(p) = &options.partition {
        common.push(format!("#SBATCH --partition={p}"));
    }
    if let Some(t) = &options.time {
        common.push(format!("#SBATCH --time={t}"));
    }
    let mut flags = vec![
        "--out".to_string(),
        shell_quote(dir_text),
        "--shard".to_string(),
        format!("\"$shard/{tasks}\""),
        "--resume".to_string(),
        "-q".to_string(),
        "--jobs".to_string(),
        options.jobs.to_string(),
    ];
    if let Some(seed) = options.overrides.seed {
        flags.push(format!("--seed {seed}"));
    }
    if let Some(runs) = options.overrides.runs {
        flags.push(format!("--runs {runs}"));
    }
    for s in &options.overrides.sets {
        flags.push(format!("--set {}", shell_quote(s)));
    }
    let version = env!("CARGO_PKG_VERSION");
    let mut task = vec![
        "#!/bin/bash".to_string(),
        format!("# Written by hgsim {version} (hgsim experiment --slurm): shard K+1 of {tasks}"),
        format!("# of experiment \"{name}\" for array task K. Submitted by hgsim with"),
        "#   sbatch --parsable task.sbatch".to_string(),
        "# A requeued task runs this again from the start and resumes its shard's journal."
            .to_string(),
        format!("#SBATCH --job-name=hgsim-{name}"),
        format!("#SBATCH --array=0-{}", tasks - 1),
        "#SBATCH --requeue".to_string(),
        "#SBATCH --open-mode=append".to_string(),
        format!("#SBATCH --output={dir_text}/slurm/task-%A_%a.out"),
        format!("#SBATCH --cpus-per-task={}", options.cpus_per_task),
    ];
    task.extend(common.iter().cloned());
    task.extend([
        "set -eu".to_string(),
        ": \"${SLURM_ARRAY_TASK_ID:?is not set: submit this script with sbatch, it is a job array}\""
            .to_string(),
        "shard=$((SLURM_ARRAY_TASK_ID + 1))".to_string(),
        "echo \"hgsim: shard $shard/".to_string() + &tasks.to_string()
            + " on $(hostname) at $(date -u +%FT%TZ) (job ${SLURM_JOB_ID:-?}, restart ${SLURM_RESTART_COUNT:-0})\"",
        format!(
            "exec {} experiment {} {}",
            shell_quote(binary),
            shell_quote(file),
            flags.join(" ")
        ),
    ]);
    let mut merge = vec![
        "#!/bin/bash".to_string(),
        format!(
            "# Written by hgsim {version} (hgsim experiment --slurm): merges the {tasks} shards"
        ),
        format!(
            "# of experiment \"{name}\" once every array task succeeded. Submitted by hgsim with"
        ),
        "#   sbatch --parsable --dependency=afterok:<array job id> merge.sbatch".to_string(),
        format!("#SBATCH --job-name=hgsim-{name}-merge"),
        "#SBATCH --requeue".to_string(),
        "#SBATCH --open-mode=append".to_string(),
        format!("#SBATCH --output={dir_text}/slurm/merge-%j.out"),
        "#SBATCH --cpus-per-task=1".to_string(),
    ];
    merge.extend(common);
    merge.extend([
        "set -eu".to_string(),
        format!(
            "exec {} merge {}",
            shell_quote(binary),
            shell_quote(dir_text)
        ),
    ]);
    let join = |lines: Vec<String>| {
        let mut s = lines.join("\n");
        s.push('\n');
        s
    };
    Ok(Scripts {
        task: join(task),
        merge: join(merge),
        tasks,
    })
}

/// Finds `name` as an executable on `PATH`.
fn on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| {
            use std::os::unix::fs::PermissionsExt;
            std::fs::metadata(p)
                .map(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
                .unwrap_or(false)
        })
}

/// Makes `path` absolute against the working directory, without touching the file system.
fn absolute(path: &Path) -> Result<PathBuf, String> {
    if path.is_absolute() {
        return Ok(path.to_path_buf());
    }
    std::env::current_dir()
        .map(|d| d.join(path))
        .map_err(|e| format!("cannot find the working directory: {e}"))
}

/// `hgsim experiment --slurm`: validates the Slurm flags together with the experiment's
/// options, then [`execute`]s. The tasks run this very binary.
pub fn execute_from_flags(experiment: ExperimentOptions, flags: SlurmFlags, io: &mut Io) -> Exit {
    let binary = match std::env::current_exe() {
        Ok(p) => p,
        Err(e) => {
            let _ = writeln!(io.stderr, "error: cannot find the hgsim binary's path: {e}");
            return Exit::Failed;
        }
    };
    let flags = SlurmFlags {
        jobs: experiment.jobs,
        ..flags
    };
    match SlurmOptions::new(
        experiment.file,
        experiment.overrides,
        experiment.out,
        experiment.resume,
        flags,
        binary,
    ) {
        Ok(options) => execute(&options, io),
        Err(e) => {
            let _ = writeln!(io.stderr, "error: {e}");
            Exit::Invalid
        }
    }
}

pub fn execute(options: &SlurmOptions, io: &mut Io) -> Exit {
    let fail = |io: &mut Io, exit: Exit, message: String| {
        let _ = writeln!(io.stderr, "error: {message}");
        exit
    };
    let mut prepared = match prepare(&options.file, &options.overrides, 1, io) {
        Ok(p) => p,
        Err(exit) => return exit,
    };
    let units = prepared.manifest.units;
    let tasks = match options.array {
        Some(n) if u64::from(n) > units => {
            return fail(
                io,
                Exit::Invalid,
                format!(
                    "--array {n}: the experiment has only {units} runs, so some tasks would have \
                     nothing to do: give --array {units} or fewer"
                ),
            )
        }
        Some(n) => n,
        None => u64::from(DEFAULT_ARRAY).min(units).max(1) as u32,
    };
    prepared.manifest.shards = tasks;
    let file = prepared.manifest.file.clone();
    if !file.is_absolute() {
        return fail(
            io,
            Exit::Failed,
            format!(
                "cannot find the absolute path of {}",
                options.file.display()
            ),
        );
    }
    let out = options
        .out
        .clone()
        .unwrap_or_else(|| default_out(&options.file));
    let dir = match absolute(&out) {
        Ok(d) => d,
        Err(e) => return fail(io, Exit::Failed, e),
    };
    let directive_check = |dir: &Path| -> Result<(), String> {
        let text = utf8(dir, "the output directory")?;
        match unsafe_in_directive(text) {
            Some(c) => Err(format!(
                "--out {text}: Slurm's #SBATCH --output lines cannot hold {c:?} in a path: \
                 choose an --out without white space, quotes, `%`, `\\` or `#`"
            )),
            None => Ok(()),
        }
    };
    if let Err(e) = directive_check(&dir) {
        return fail(io, Exit::Invalid, e);
    }
    // Resubmitting into a directory whose shards have begun is a resume, as with one shard.
    if !options.resume {
        if let Some(j) = (1..=tasks)
            .map(|index| {
                journal_path(
                    &dir,
                    Shard {
                        index,
                        count: tasks,
                    },
                )
            })
            .find(|p| p.exists())
        {
            if super::experiment::read_manifest(&dir)
                .ok()
                .flatten()
                .is_some_and(|m| m.fingerprint == prepared.manifest.fingerprint)
            {
                return fail(
                    io,
                    Exit::Invalid,
                    format!(
                        "{} already holds results of this experiment ({}); nothing was \
                         overwritten: add --resume to submit the array again and continue it, \
                         or choose another --out",
                        dir.display(),
                        j.display()
                    ),
                );
            }
        }
    }
    for (path, what) in [
        (&options.binary, "the hgsim binary"),
        (&file, "the scenario file"),
    ] {
        if let Err(e) = utf8(path, what) {
            return fail(io, Exit::Invalid, e);
        }
    }
    // Before anything is written: without sbatch nothing could be submitted.
    let sbatch = on_path("sbatch");
    if sbatch.is_none() && !options.dry_run {
        let message = "`sbatch` is not on PATH, so nothing was written or submitted: run this \
                       on a Slurm login node (or bring up a local one with \
                       scripts/slurm-local.sh up), or add --dry-run to write the job scripts only";
        return fail(io, Exit::Failed, message.to_string());
    }
    let sbatch = if options.dry_run { None } else { sbatch };
    let claim = ExperimentOptions {
        file: options.file.clone(),
        overrides: options.overrides.clone(),
        out: Some(dir.clone()),
        jobs: Some(options.jobs),
        shard: Shard {
            index: 1,
            count: tasks,
        },
        resume: true,
        quiet: true,
    };
    if let Err((exit, message)) = claim_dir(&dir, &prepared.manifest, &claim) {
        return fail(io, exit, message);
    }
    let dir = std::fs::canonicalize(&dir).unwrap_or(dir);
    if let Err(e) = directive_check(&dir) {
        return fail(io, Exit::Invalid, e);
    }
    let scripts = match scripts(options, &prepared.manifest.scenario, &file, &dir, tasks) {
        Ok(s) => s,
        Err(e) => return fail(io, Exit::Invalid, e),
    };
    let slurm_dir = dir.join("slurm");
    let task_path = slurm_dir.join("task.sbatch");
    let merge_path = slurm_dir.join("merge.sbatch");
    if let Err(e) = write_scripts(
        &slurm_dir,
        &[(&task_path, &scripts.task), (&merge_path, &scripts.merge)],
    ) {
        return fail(io, Exit::Failed, e);
    }
    let _ = writeln!(
        io.stderr,
        "wrote {} ({} shards of {units} runs) and the job scripts {} and {}",
        dir.join("manifest.json").display(),
        tasks,
        task_path.display(),
        merge_path.display()
    );
    let Some(sbatch) = sbatch else {
        let _ = writeln!(
            io.stderr,
            "dry run: nothing submitted; the commands on standard output would submit it"
        );
        let _ = writeln!(
            io.stdout,
            "sbatch --parsable {}",
            shell_quote(&task_path.to_string_lossy())
        );
        let _ = writeln!(
            io.stdout,
            "sbatch --parsable --dependency=afterok:<array job id> {}",
            shell_quote(&merge_path.to_string_lossy())
        );
        return Exit::Ok;
    };
    let array = match submit(&sbatch, &[], &task_path) {
        Ok(id) => id,
        Err(e) => {
            return fail(
                io,
                Exit::Failed,
                format!("the job array was not submitted: {e}"),
            )
        }
    };
    let dependency = format!("--dependency=afterok:{array}");
    let merge = match submit(&sbatch, &[&dependency], &merge_path) {
        Ok(id) => id,
        Err(e) => {
            return fail(
                io,
                Exit::Failed,
                format!(
                    "the job array {array} was submitted, but its merge job was not: {e}; \
                     submit it by hand: sbatch {dependency} {}",
                    shell_quote(&merge_path.to_string_lossy())
                ),
            )
        }
    };
    let _ = writeln!(
        io.stderr,
        "submitted job array {array} ({tasks} tasks, logs in {}) and merge job {merge} \
         (after every task succeeded)",
        slurm_dir.display()
    );
    let _ = writeln!(io.stderr, "follow them: squeue -j {array},{merge}");
    let _ = writeln!(
        io.stderr,
        "afterwards:  sacct -j {array},{merge}   (where accounting is on); results in {} when \
         job {merge} is done",
        dir.display()
    );
    let _ = writeln!(
        io.stderr,
        "if a task fails or is cancelled: scontrol requeue {array}_K (it resumes its shard); \
         the merge job then stays DependencyNeverSatisfied, so re-arm it:"
    );
    let _ = writeln!(
        io.stderr,
        "  scontrol update JobId={merge} Dependency={}",
        rearm(&array, tasks)
    );
    let _ = writeln!(
        io.stderr,
        "  (or run hgsim merge {} once every task is done)",
        shell_quote(&dir.to_string_lossy())
    );
    Exit::Ok
}

/// The dependency that re-arms a merge job after a task failed: `afterok` on each task.
/// (`afterok:ARRAY` stays failed once any task of the array failed, even after a requeue.)
pub(crate) fn rearm(array: &str, tasks: u32) -> String {
    if tasks > 64 {
        return format!(
            "afterok:{array}_0:{array}_1:…:{array}_{} (every task)",
            tasks - 1
        );
    }
    let ids: Vec<String> = (0..tasks).map(|k| format!("{array}_{k}")).collect();
    format!("afterok:{}", ids.join(":"))
}

/// Writes the scripts whole and together, executable.
fn write_scripts(slurm_dir: &Path, files: &[(&PathBuf, &String)]) -> Result<(), String> {
    std::fs::create_dir_all(slurm_dir)
        .map_err(|e| format!("cannot create {}: {e}", slurm_dir.display()))?;
    let mut pending = Vec::new();
    for (path, text) in files {
        let mut p =
            Pending::create(path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        p.write(text.as_bytes())
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        pending.push(p);
    }
    for p in pending {
        let path = p.path().to_path_buf();
        p.commit()
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755));
    }
    Ok(())
}

/// Runs `sbatch --parsable ARGS SCRIPT` and returns the job id it prints (`ID` or
/// `ID;CLUSTER`).
fn submit(sbatch: &Path, args: &[&str], script: &Path) -> Result<String, String> {
    let output = Command::new(sbatch)
        .arg("--parsable")
        .args(args)
        .arg(script)
        .output()
        .map_err(|e| format!("cannot run {}: {e}", sbatch.display()))?;
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    if !output.status.success() {
        return Err(format!(
            "sbatch failed ({}): {}",
            output.status,
            stderr.trim()
        ));
    }
    let id = stdout
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .and_then(|l| l.split(';').next())
        .unwrap_or("");
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        return Err(format!(
            "sbatch printed no job id (stdout: {:?}, stderr: {:?})",
            stdout.trim(),
            stderr.trim()
        ));
    }
    Ok(id.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_survives_a_shell() {
        assert_eq!(shell_quote("plain/path-1.hgs"), "plain/path-1.hgs");
        assert_eq!(shell_quote(""), "''");
        for s in [
            "a b",
            "it's",
            "$HOME `x` \"q\" \\ ;|&",
            "名前",
            "-x",
            "a\nb",
        ] {
            let out = Command::new("sh")
                .arg("-c")
                .arg(format!("printf %s {}", shell_quote(s)))
                .output()
                .unwrap();
            assert_eq!(String::from_utf8(out.stdout).unwrap(), s);
        }
    }

    #[test]
    fn time_limits() {
        for ok in ["00:00:01", "02:30:00", "100:00:00", "1-12:00:00"] {
            assert!(check_time(ok).is_ok(), "{ok}");
        }
        for bad in [
            "",
            "1:2",
            "10",
            "00:60:00",
            "00:00:60",
            "a-01:00:00",
            "00:00:00",
            "1:2:3",
        ] {
            assert!(check_time(bad).is_err(), "{bad}");
        }
    }
}
