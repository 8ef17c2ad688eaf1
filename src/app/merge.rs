//! `hgsim merge DIR` (LANGUAGE L4.6): checks that every shard of a sharded experiment is
//! complete, then writes the results exactly as an unsharded run would.
//!
//! The plan is rebuilt from the manifest (the scenario file and the command line's settings)
//! and must have the fingerprint the shards ran with; each shard's journal must hold exactly
//! its units, with no torn line. Rows are merged by unit, so the shards' finishing order and
//! the split itself leave no trace in the results.

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::experiment::journal;
use crate::experiment::shard::Shard;

use super::experiment::{finish, journal_path, prepare, read_manifest};
use super::{Exit, Io};

/// Options of `hgsim merge`, parsed from the command line by clap.
#[derive(Debug, Clone, clap::Args)]
pub struct MergeOptions {
    /// The experiment's output directory (its `--out`).
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
}

pub fn execute(options: &MergeOptions, io: &mut Io) -> Exit {
    let dir = &options.dir;
    let manifest = match read_manifest(dir) {
        Ok(Some(m)) => m,
        Ok(None) => {
            let _ = writeln!(
                io.stderr,
                "error: {} holds no experiment (no manifest.json): give the --out directory of \
                 `hgsim experiment`",
                dir.display()
            );
            return Exit::Failed;
        }
        Err(e) => {
            let _ = writeln!(io.stderr, "error: {e}");
            return Exit::Failed;
        }
    };
    let prepared = match prepare(&manifest.file, &manifest.overrides(), manifest.shards, io) {
        Ok(p) => p,
        Err(_) => {
            let _ = writeln!(
                io.stderr,
                "error: cannot rebuild the experiment of {} from {}",
                dir.display(),
                manifest.file.display()
            );
            return Exit::Failed;
        }
    };
    if prepared.manifest.fingerprint != manifest.fingerprint {
        let _ = writeln!(
            io.stderr,
            "error: {} (or its map, or hgsim) changed since the shards ran: the results would \
             mix two experiments; run the shards again",
            manifest.file.display()
        );
        return Exit::Failed;
    }
    let plan = &prepared.plan;
    let mut rows = BTreeMap::new();
    let mut problems = Vec::new();
    for index in 1..=manifest.shards {
        let shard = Shard {
            index,
            count: manifest.shards,
        };
        let path = journal_path(dir, shard);
        if !path.exists() {
            problems.push(format!("shard {shard}: missing ({})", path.display()));
            continue;
        }
        let contents = match journal::read(&path) {
            Ok(c) => c,
            Err(e) => {
                problems.push(format!("shard {shard}: {e}"));
                continue;
            }
        };
        let stray = contents
            .rows
            .keys()
            .filter(|u| !shard.contains(plan, **u))
            .count();
        // Rows are only of this shard's units once the strays are counted out.
        let missing = shard.unit_count(plan) - (contents.rows.len() - stray) as u64;
        if missing > 0 || contents.torn || stray > 0 {
            let mut what = Vec::new();
            if missing > 0 {
                what.push(format!(
                    "{missing} of {} runs missing",
                    shard.unit_count(plan)
                ));
            }
            if contents.torn {
                what.push("a torn last line".to_string());
            }
            if stray > 0 {
                what.push(format!("{stray} runs of other shards"));
            }
            problems.push(format!(
                "shard {shard}: incomplete ({}); run it again with --resume",
                what.join(", ")
            ));
        }
        rows.extend(contents.rows);
    }
    if !problems.is_empty() {
        let _ = writeln!(
            io.stderr,
            "error: cannot merge {}: {} of {} shards are not complete",
            dir.display(),
            problems.len(),
            manifest.shards
        );
        for p in problems {
            let _ = writeln!(io.stderr, "  {p}");
        }
        return Exit::Failed;
    }
    finish(dir, plan, &rows, io)
}
