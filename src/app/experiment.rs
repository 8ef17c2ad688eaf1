//! `hgsim experiment` (LANGUAGE L4.4): runs an experiment block's points or variants, or one
//! shard of them, into an output directory that survives interruption.
//!
//! The directory holds
//! - `manifest.json`: what is being run (the scenario file, the command line's settings, a
//!   fingerprint of both, the number of shards), so that a resume, another shard or a merge
//!   can refuse results of a different experiment;
//! - `shards/I-of-N.jsonl`: each shard's journal of finished runs (append-only, see
//!   [`crate::experiment::journal`]);
//! - once every run is in: `runs.csv`, `summary.json` and `plots/*.svg`, built from the
//!   journals alone ([`crate::report::experiment::Results`]) and written whole together.
//!   An unsharded run writes them itself; a sharded one leaves that to `hgsim merge`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::experiment::journal::{self, Journal, Row};
use crate::experiment::plan::{Plan, Unit};
use crate::experiment::runner;
use crate::experiment::shard::{Shard, MAX_SHARDS};
use crate::kernel::NullSink;
use crate::model::limits::MAX_RUN_UNITS;
use crate::report::experiment::Results;

use super::load::{self, Overrides};
use super::output::Pending;
use super::{Exit, Io};

/// Options of `hgsim experiment`, parsed from the command line by clap.
#[derive(Debug, Clone, clap::Args)]
pub struct ExperimentOptions {
    /// A scenario file (`.hgs`) with an `experiment { … }` block.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// `--seed`, `--runs` (runs per point) and `--set`.
    #[command(flatten)]
    pub overrides: Overrides,
    /// Output directory [default: `<file stem>-results`].
    #[arg(short, long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads [default: one per core; with --slurm, --cpus-per-task].
    #[arg(short, long, value_name = "N", value_parser = super::parse_jobs)]
    pub jobs: Option<usize>,
    /// Run only shard I of N (from 1), e.g. `--shard 2/4`; `hgsim merge` joins them.
    #[arg(
        long,
        value_name = "I/N",
        default_value = "1/1",
        hide_default_value = true,
        conflicts_with = "slurm"
    )]
    pub shard: Shard,
    /// Continue in an existing output directory, skipping the runs already done.
    #[arg(long)]
    pub resume: bool,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

/// The format of `manifest.json`.
pub(crate) const MANIFEST_FORMAT: u32 = 1;

/// What an output directory holds the results of.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub(crate) struct Manifest {
    pub format: u32,
    pub hgsim: String,
    pub scenario: String,
    /// The scenario file, absolute.
    pub file: PathBuf,
    /// The command line's `--seed`, `--runs` and `--set`, so a merge can rebuild the plan.
    pub seed: Option<u64>,
    pub runs: Option<u32>,
    pub sets: Vec<String>,
    /// A hash of the version, the file's bytes, the settings above and the map.
    pub fingerprint: String,
    pub points: usize,
    pub runs_per_point: u32,
    pub units: u64,
    pub shards: u32,
}

impl Manifest {
    pub fn overrides(&self) -> Overrides {
        Overrides {
            seed: self.seed,
            runs: self.runs,
            sets: self.sets.clone(),
        }
    }
}

/// The default output directory of a scenario file: `<stem>-results`.
pub(crate) fn default_out(file: &Path) -> PathBuf {
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "experiment".into());
    PathBuf::from(format!("{stem}-results"))
}

/// The journal of a shard inside an output directory.
pub(crate) fn journal_path(dir: &Path, shard: Shard) -> PathBuf {
    dir.join("shards")
        .join(format!("{}.jsonl", shard.file_stem()))
}

/// A scenario file and its settings, loaded, planned and fingerprinted.
pub(crate) struct Prepared {
    pub plan: Plan,
    pub manifest: Manifest,
}

/// Loads `file` with `overrides` and plans its experiment, for `shards` shards. Prints the
/// diagnostics of an invalid file.
pub(crate) fn prepare(
    file: &Path,
    overrides: &Overrides,
    shards: u32,
    io: &mut Io,
) -> Result<Prepared, Exit> {
    let scenario = load::scenario(file, overrides, io)?;
    let plan = match Plan::new(&scenario, overrides.runs) {
        Ok(p) => p,
        Err(e) => {
            let _ = writeln!(io.stderr, "error: {}: {e}", file.display());
            return Err(Exit::Invalid);
        }
    };
    if plan.unit_count() > MAX_RUN_UNITS {
        let _ = writeln!(
            io.stderr,
            "error: {}: {} runs of each of {} points are {} runs, more than the {MAX_RUN_UNITS} \
             one experiment may do: use fewer --runs",
            file.display(),
            plan.runs,
            plan.unit_count() / plan.runs.max(1) as u64,
            plan.unit_count()
        );
        return Err(Exit::Invalid);
    }
    let absolute = std::fs::canonicalize(file).unwrap_or_else(|_| file.to_path_buf());
    let bytes = std::fs::read(file).map_err(|e| {
        let _ = writeln!(io.stderr, "error: cannot read {}: {e}", file.display());
        Exit::Failed
    })?;
    let grid: String = plan
        .base
        .grid
        .cells()
        .iter()
        .map(|&free| if free { '.' } else { '@' })
        .collect();
    let mut lines = vec![
        env!("CARGO_PKG_VERSION").to_string(),
        String::from_utf8_lossy(&bytes).into_owned(),
        format!("{:?} {:?}", overrides.seed, overrides.runs),
        grid,
    ];
    lines.extend(overrides.sets.iter().cloned());
    let fingerprint = crate::report::trace::fingerprint(lines.iter().map(String::as_str));
    let manifest = Manifest {
        format: MANIFEST_FORMAT,
        hgsim: env!("CARGO_PKG_VERSION").to_string(),
        scenario: plan.base.name.clone(),
        file: absolute,
        seed: overrides.seed,
        runs: overrides.runs,
        sets: overrides.sets.clone(),
        fingerprint,
        points: plan.points.len(),
        runs_per_point: plan.runs,
        units: plan.unit_count(),
        shards,
    };
    Ok(Prepared { plan, manifest })
}

/// Reads `DIR/manifest.json`, if there is one.
pub(crate) fn read_manifest(dir: &Path) -> Result<Option<Manifest>, String> {
    let path = dir.join("manifest.json");
    match std::fs::read(&path) {
        Ok(bytes) => {
            let m: Manifest = serde_json::from_slice(&bytes)
                .map_err(|e| format!("{} is not an hgsim manifest: {e}", path.display()))?;
            // Checked before anything loops over them (issue 12: `"shards": 4000000000`
            // made `merge` allocate without bound).
            if m.shards == 0 || m.shards > MAX_SHARDS {
                return Err(format!(
                    "{} is not an hgsim manifest: it names {} shards, and there are 1 to \
                     {MAX_SHARDS}",
                    path.display(),
                    m.shards
                ));
            }
            Ok(Some(m))
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(format!("cannot read {}: {e}", path.display())),
    }
}

fn manifest_text(m: &Manifest) -> String {
    let mut s = serde_json::to_string_pretty(m).expect("manifests serialise");
    s.push('\n');
    s
}

/// Whether two manifests describe the same experiment and split.
fn same_experiment(a: &Manifest, b: &Manifest) -> bool {
    a.fingerprint == b.fingerprint && a.shards == b.shards && a.format == b.format
}

pub fn execute(options: &ExperimentOptions, io: &mut Io) -> Exit {
    let prepared = match prepare(&options.file, &options.overrides, options.shard.count, io) {
        Ok(p) => p,
        Err(exit) => return exit,
    };
    let dir = options
        .out
        .clone()
        .unwrap_or_else(|| default_out(&options.file));
    if let Err((exit, message)) = claim_dir(&dir, &prepared.manifest, options) {
        let _ = writeln!(io.stderr, "error: {message}");
        return exit;
    }
    let shard = options.shard;
    let journal_file = journal_path(&dir, shard);
    let (journal, contents) = match Journal::open(&journal_file) {
        Ok(j) => j,
        Err(e) => {
            let _ = writeln!(io.stderr, "error: {e}");
            return Exit::Failed;
        }
    };
    let plan = &prepared.plan;
    let mine = shard.unit_count(plan);
    if let Some(stray) = contents.rows.keys().find(|u| !shard.contains(plan, **u)) {
        let _ = writeln!(
            io.stderr,
            "error: {} holds run {} of point {}, which is not part of shard {shard}: \
             the journal belongs to another experiment; remove it or use another --out",
            journal_file.display(),
            stray.run,
            stray.point
        );
        return Exit::Failed;
    }
    // Made as they run: a shard of millions of units never lists them (issue 12).
    let todo = shard.units(plan).filter(|u| !contents.rows.contains_key(u));
    let todo_count = mine - contents.rows.len() as u64;
    if contents.torn {
        let _ = writeln!(
            io.stderr,
            "note: {}: dropped a torn last line (an interrupted write); its run is redone",
            journal_file.display()
        );
    }
    if !contents.rows.is_empty() {
        let _ = writeln!(
            io.stderr,
            "resuming shard {shard}: {} of {mine} runs already done",
            contents.rows.len(),
        );
    }
    if let Err(message) = run_units(plan, todo, todo_count, journal, options, io) {
        let _ = writeln!(io.stderr, "error: {message}");
        return Exit::Failed;
    }
    if shard.count > 1 {
        let _ = writeln!(
            io.stderr,
            "shard {shard} done: {mine} runs in {}; when every shard is done: hgsim merge {}",
            journal_file.display(),
            dir.display()
        );
        return Exit::Ok;
    }
    let rows = match journal::read(&journal_file) {
        Ok(c) => c.rows,
        Err(e) => {
            let _ = writeln!(io.stderr, "error: {e}");
            return Exit::Failed;
        }
    };
    finish(&dir, &prepared.plan, &rows, io)
}

/// Makes `dir` this experiment's output directory, or says why it cannot be.
pub(crate) fn claim_dir(
    dir: &Path,
    manifest: &Manifest,
    options: &ExperimentOptions,
) -> Result<(), (Exit, String)> {
    let failed = |e: std::io::Error, what: &Path| {
        (
            Exit::Failed,
            format!("cannot create {}: {e}", what.display()),
        )
    };
    if dir.exists() && !dir.is_dir() {
        return Err((
            Exit::Invalid,
            format!(
                "--out {} is a file, not a directory: choose another --out",
                dir.display()
            ),
        ));
    }
    let existing = read_manifest(dir).map_err(|e| (Exit::Failed, e))?;
    match &existing {
        Some(m) if !same_experiment(m, manifest) => {
            let what = if m.fingerprint == manifest.fingerprint && m.shards == 1 {
                "the same experiment run unsharded".to_string()
            } else if m.fingerprint == manifest.fingerprint {
                format!("the same experiment split into {} shards", m.shards)
            } else {
                format!(
                    "the results of another experiment (scenario \"{}\" from {})",
                    m.scenario,
                    m.file.display()
                )
            };
            return Err((
                Exit::Invalid,
                format!(
                    "{} holds {what}; nothing was changed: choose another --out, or remove it",
                    dir.display()
                ),
            ));
        }
        Some(_) => {
            let journal = journal_path(dir, options.shard);
            if !options.resume && journal.exists() {
                return Err((
                    Exit::Invalid,
                    format!(
                        "{} already holds results of shard {} of this experiment; nothing was \
                         overwritten: add --resume to continue it, or choose another --out",
                        dir.display(),
                        options.shard
                    ),
                ));
            }
        }
        None => {
            let non_empty = std::fs::read_dir(dir)
                .map(|mut d| d.next().is_some())
                .unwrap_or(false);
            if non_empty {
                return Err((
                    Exit::Invalid,
                    format!(
                        "{} is not empty and holds no hgsim experiment; nothing was \
                         overwritten: choose a new or empty --out",
                        dir.display()
                    ),
                ));
            }
        }
    }
    let shards = dir.join("shards");
    std::fs::create_dir_all(&shards).map_err(|e| failed(e, &shards))?;
    if existing.is_none() {
        super::output::write_whole(
            &dir.join("manifest.json"),
            manifest_text(manifest).as_bytes(),
        )
        .map_err(|e| failed(e, &dir.join("manifest.json")))?;
    }
    Ok(())
}

/// Runs `todo` in parallel, appending each finished run to the journal at once.
fn run_units(
    plan: &Plan,
    todo: impl Iterator<Item = Unit> + Send,
    todo_count: u64,
    journal: Journal,
    options: &ExperimentOptions,
    io: &Io,
) -> Result<(), String> {
    let bar = super::progress_bar(todo_count, "runs", options.quiet, io);
    let journal = Mutex::new(journal);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs.unwrap_or(0))
        .build()
        .map_err(|e| format!("cannot start {:?} worker threads: {e}", options.jobs))?;
    let result = pool.install(|| {
        // Bridged from the lazy unit order: which thread takes which unit varies, the
        // results do not (rows are sorted by unit when the results are made).
        todo.par_bridge()
            .try_for_each(|unit| -> Result<(), String> {
                let scenario = plan.points[unit.point]
                    .scenario
                    .as_ref()
                    .expect("units are of points that run");
                let outcome = runner::run_one(scenario, unit.run, &mut NullSink)?;
                let row = Row {
                    point: unit.point,
                    run: unit.run,
                    outcome,
                };
                journal
                    .lock()
                    .expect("no writer panics")
                    .append(&row)
                    .map_err(|e| e.to_string())?;
                if let Some(b) = &bar {
                    b.inc(1);
                }
                Ok(())
            })
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    result
}

/// Writes the results of a complete experiment into `dir` (whole files, together), and
/// prints the points, the tests' verdicts and what was written.
pub fn finish(dir: &Path, plan: &Plan, rows: &BTreeMap<Unit, Row>, io: &mut Io) -> Exit {
    let results = match Results::new(plan, rows) {
        Ok(r) => r,
        Err(e) => {
            let _ = writeln!(io.stderr, "error: {e}");
            return Exit::Failed;
        }
    };
    let mut files: Vec<(PathBuf, Vec<u8>)> = vec![
        (dir.join("runs.csv"), results.csv.clone().into_bytes()),
        (
            dir.join("summary.json"),
            results.summary_json().into_bytes(),
        ),
    ];
    for (name, svg) in &results.svgs {
        files.push((dir.join(name), svg.clone().into_bytes()));
    }
    // Two outputs under one name would overwrite each other: refuse before writing any.
    let mut names: Vec<&PathBuf> = files.iter().map(|(p, _)| p).collect();
    names.sort();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        let _ = writeln!(
            io.stderr,
            "error: two of the results would be written to {}; nothing was written",
            w[0].display()
        );
        return Exit::Failed;
    }
    let mut pending = Vec::new();
    for (path, bytes) in &files {
        let reserved = path
            .parent()
            .map_or(Ok(()), std::fs::create_dir_all)
            .and_then(|()| Pending::create(path))
            .and_then(|mut p| p.write(bytes).map(|()| p));
        match reserved {
            Ok(p) => pending.push(p),
            Err(e) => {
                let _ = writeln!(io.stderr, "error: cannot write {}: {e}", path.display());
                return Exit::Failed;
            }
        }
    }
    // All of them or none: a failed rename takes back the ones already in place, so a
    // resume never finds half a set of results.
    let mut committed: Vec<PathBuf> = Vec::new();
    for p in pending {
        let path = p.path().to_path_buf();
        if let Err(e) = p.commit() {
            for done in &committed {
                let _ = std::fs::remove_file(done);
            }
            let _ = writeln!(
                io.stderr,
                "error: cannot write {}: {e}; none of the results were kept",
                path.display()
            );
            return Exit::Failed;
        }
        committed.push(path);
    }
    print_points(&results, io);
    for line in results.verdicts() {
        let _ = writeln!(io.stderr, "{line}");
    }
    print_skipped(&results, io);
    for line in results.fit_lines() {
        let _ = writeln!(io.stderr, "{line}");
    }
    let _ = writeln!(
        io.stderr,
        "wrote {} (runs.csv, summary.json, {} plot{})",
        dir.display(),
        results.svgs.len(),
        if results.svgs.len() == 1 { "" } else { "s" }
    );
    Exit::Ok
}

/// Points listed one per line before the rest is summed up (all of them with `-v`).
const POINTS_SHOWN: usize = 20;

/// One line per point: its label and the mean η_t with its interval; a large sweep shows
/// its first points and says where the rest are.
fn print_points(results: &Results, io: &mut Io) {
    let s = &results.summary;
    let _ = writeln!(
        io.stderr,
        "experiment \"{}\": {} {}, {} runs each",
        crate::diagnostic::escape_controls(&s.scenario),
        s.points.len(),
        if s.kind == "sweep" {
            "points"
        } else {
            "variants"
        },
        s.runs
    );
    let run: Vec<_> = s.points.iter().filter(|p| p.report.is_some()).collect();
    let shown = if io.verbose { run.len() } else { POINTS_SHOWN };
    for p in run.iter().take(shown) {
        let Some(r) = &p.report else { continue };
        let eta = &r.eta_total;
        let text = match (eta.mean, eta.ci95) {
            (Some(m), Some((lo, hi))) => format!("η_t {m:.5} [{lo:.5}, {hi:.5}]"),
            (Some(m), None) => format!("η_t {m:.5}"),
            _ => "η_t —".to_string(),
        };
        let _ = writeln!(
            io.stderr,
            "  {}: {text}",
            crate::diagnostic::escape_controls(&p.label)
        );
    }
    if run.len() > shown {
        let _ = writeln!(
            io.stderr,
            "  … and {} more points in summary.json (-v lists them all)",
            run.len() - shown
        );
    }
}

/// The points not run: one line each with `-v`, otherwise one line for all of them.
fn print_skipped(results: &Results, io: &mut Io) {
    let skipped = results.skipped();
    match skipped.as_slice() {
        [] => {}
        [(label, reason)] => {
            let _ = writeln!(io.stderr, "skipped {label}: {reason}");
        }
        _ if io.verbose => {
            for (label, reason) in &skipped {
                let _ = writeln!(io.stderr, "skipped {label}: {reason}");
            }
        }
        [(label, reason), ..] => {
            let _ = writeln!(
                io.stderr,
                "skipped {} of {} points, each because it breaks a rule (the first, {label}: \
                 {reason}); summary.json lists them all, and so does -v",
                skipped.len(),
                results.summary.points.len()
            );
        }
    }
}
