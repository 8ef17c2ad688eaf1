//! The journal of a shard: its finished runs as append-only JSON lines, one run per line.
//!
//! A line is written with one `write` call and flushed as soon as its run finishes, so a
//! process killed at any moment leaves whole lines and at most one torn last line (no
//! newline). Opening a journal to resume truncates such a line away, so its run is redone;
//! a damaged line anywhere else is an error, never silently dropped. A run already in the
//! journal twice (identically) counts once. While a process appends, it holds an exclusive
//! lock on the file, so two processes can never write one shard's journal at once.
//!
//! Floats are written in their shortest round-trip form and parsed exactly (serde_json's
//! `float_roundtrip`), so results read back from a journal equal the runs bit for bit.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::plan::Unit;
use crate::world::RunOutcome;

/// One finished run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub point: usize,
    pub run: u32,
    pub outcome: RunOutcome,
}

impl Row {
    pub fn unit(&self) -> Unit {
        Unit {
            point: self.point,
            run: self.run,
        }
    }
}

/// What went wrong with a journal.
#[derive(Debug, thiserror::Error)]
pub enum JournalError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}, line {line}: not a run record ({reason}); the file is damaged: remove it to redo its runs")]
    Damaged {
        path: PathBuf,
        line: usize,
        reason: String,
    },
    #[error("{path}: run {run} of point {point} is recorded twice with different results")]
    Conflict {
        path: PathBuf,
        point: usize,
        run: u32,
    },
    #[error("{path} is in use by another hgsim process (is this shard already running?)")]
    Busy { path: PathBuf },
}

/// The contents of a journal: its rows by unit, and whether its last line was torn.
#[derive(Debug, Default)]
pub struct Contents {
    pub rows: BTreeMap<Unit, Row>,
    /// The byte length of the whole lines (where a torn last line begins).
    pub whole_len: u64,
    pub torn: bool,
}

/// Reads a journal without changing it.
pub fn read(path: &Path) -> Result<Contents, JournalError> {
    let io = |source| JournalError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut bytes = Vec::new();
    File::open(path)
        .and_then(|mut f| f.read_to_end(&mut bytes))
        .map_err(io)?;
    parse(path, &bytes)
}

fn parse(path: &Path, bytes: &[u8]) -> Result<Contents, JournalError> {
    let mut contents = Contents::default();
    let whole_len = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    contents.whole_len = whole_len as u64;
    contents.torn = whole_len < bytes.len();
    // The whole part ends with a newline, so splitting leaves one empty piece at its end.
    let whole = &bytes[..whole_len];
    let lines = whole.split(|&b| b == b'\n');
    for (k, line) in lines
        .enumerate()
        .take(whole.iter().filter(|&&b| b == b'\n').count())
    {
        let row: Row = serde_json::from_slice(line).map_err(|e| JournalError::Damaged {
            path: path.to_path_buf(),
            line: k + 1,
            reason: if line.is_empty() {
                "an empty line".to_string()
            } else {
                e.to_string()
            },
        })?;
        match contents.rows.get(&row.unit()) {
            Some(first) if *first != row => {
                return Err(JournalError::Conflict {
                    path: path.to_path_buf(),
                    point: row.point,
                    run: row.run,
                })
            }
            Some(_) => {}
            None => {
                contents.rows.insert(row.unit(), row);
            }
        }
    }
    Ok(contents)
}

/// A journal open for appending, locked against other writers.
#[derive(Debug)]
pub(crate) struct Journal {
    path: PathBuf,
    file: File,
}

impl Journal {
    /// Opens or creates the journal at `path`, locks it, drops a torn last line, and returns
    /// it with the runs already recorded.
    pub fn open(path: &Path) -> Result<(Journal, Contents), JournalError> {
        let io = |source| JournalError::Io {
            path: path.to_path_buf(),
            source,
        };
        let mut file = OpenOptions::new()
            .read(true)
            .append(true)
            .create(true)
            .open(path)
            .map_err(io)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(JournalError::Busy {
                    path: path.to_path_buf(),
                })
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(io(e)),
        }
        let mut bytes = Vec::new();
        file.seek(SeekFrom::Start(0)).map_err(io)?;
        file.read_to_end(&mut bytes).map_err(io)?;
        let contents = parse(path, &bytes)?;
        if contents.torn {
            file.set_len(contents.whole_len).map_err(io)?;
        }
        Ok((
            Journal {
                path: path.to_path_buf(),
                file,
            },
            contents,
        ))
    }

    /// Appends one run as one whole line, flushed to the operating system at once.
    pub fn append(&mut self, row: &Row) -> Result<(), JournalError> {
        let mut line = serde_json::to_vec(row).expect("rows serialise");
        line.push(b'\n');
        self.file
            .write_all(&line)
            .and_then(|()| self.file.flush())
            .map_err(|source| JournalError::Io {
                path: self.path.clone(),
                source,
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Role;
    use crate::world::AgentOutcome;

    fn row(point: usize, run: u32, eta: f64) -> Row {
        Row {
            point,
            run,
            outcome: RunOutcome {
                run,
                seed: 17 + run as u64,
                eta_total: Some(eta),
                cost_total: 1.0 / 3.0,
                tasks_gathered: 2,
                tasks_detected: 3,
                area_explored: 0.1 + 0.2,
                area_series: vec![0.0, 0.5],
                gather_delay: None,
                idle_time: 1e-300,
                events: 99,
                end_time: 1000.0,
                agents: vec![AgentOutcome {
                    id: 0,
                    team: Role::Hunters,
                    index: 0,
                    distance: 12.5,
                    tasks: 3,
                    hunted: 3,
                    eta: None,
                    idle: 0.0,
                    decisions: Some(crate::world::measures::Decisions {
                        count: 7,
                        candidates: Some(crate::world::measures::CandidateCounts {
                            none: 2,
                            one: 4,
                            several: 1,
                            total: 9,
                        }),
                        idle_no_open_job: 0.1 + 0.2,
                        idle_out_of_reach: 1e-300,
                    }),
                }],
            },
        }
    }

    #[test]
    fn rows_read_back_bit_for_bit() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("j.jsonl");
        let rows = [row(0, 0, 0.1 + 0.7), row(1, 3, std::f64::consts::PI / 7.0)];
        {
            let (mut j, c) = Journal::open(&p).unwrap();
            assert!(c.rows.is_empty());
            for r in &rows {
                j.append(r).unwrap();
            }
        }
        let c = read(&p).unwrap();
        assert_eq!(c.rows.values().cloned().collect::<Vec<_>>(), rows);
        assert!(!c.torn);
    }

    /// A run journalled before the decision measures existed (no `decisions` field) still
    /// reads, with them absent, rather than as a damaged line.
    #[test]
    fn a_run_journalled_without_decision_measures_reads_with_them_absent() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("j.jsonl");
        let mut line = serde_json::to_value(row(0, 0, 0.5)).unwrap();
        line["outcome"]["agents"][0]
            .as_object_mut()
            .unwrap()
            .remove("decisions")
            .expect("the field is written");
        std::fs::write(&p, format!("{line}\n")).unwrap();
        let c = read(&p).unwrap();
        let agent = &c.rows.values().next().unwrap().outcome.agents[0];
        assert_eq!(agent.decisions, None);
        assert_eq!(agent.distance, 12.5);
    }

    /// Regression for the kill -9 case: a partial last line is dropped on resume, then the
    /// journal continues whole.
    #[test]
    fn a_torn_last_line_is_dropped_when_resuming() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("j.jsonl");
        let mut text = serde_json::to_vec(&row(0, 0, 0.5)).unwrap();
        text.push(b'\n');
        let second = serde_json::to_vec(&row(0, 1, 0.25)).unwrap();
        text.extend_from_slice(&second[..second.len() / 2]);
        std::fs::write(&p, &text).unwrap();
        let c = read(&p).unwrap();
        assert!(c.torn);
        assert_eq!(c.rows.len(), 1);
        let (mut j, c) = Journal::open(&p).unwrap();
        assert_eq!(c.rows.len(), 1);
        j.append(&row(0, 1, 0.25)).unwrap();
        drop(j);
        let c = read(&p).unwrap();
        assert!(!c.torn);
        assert_eq!(c.rows.len(), 2);
    }

    #[test]
    fn damage_inside_the_file_is_an_error_not_a_silent_loss() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("j.jsonl");
        let good = serde_json::to_string(&row(0, 0, 0.5)).unwrap();
        std::fs::write(&p, format!("{good}\n{{\"point\": oops}}\n{good}\n")).unwrap();
        let e = read(&p).unwrap_err();
        assert!(matches!(e, JournalError::Damaged { line: 2, .. }), "{e}");
    }

    #[test]
    fn duplicates_count_once_and_conflicts_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("j.jsonl");
        let a = serde_json::to_string(&row(2, 1, 0.5)).unwrap();
        std::fs::write(&p, format!("{a}\n{a}\n")).unwrap();
        assert_eq!(read(&p).unwrap().rows.len(), 1);
        let b = serde_json::to_string(&row(2, 1, 0.75)).unwrap();
        std::fs::write(&p, format!("{a}\n{b}\n")).unwrap();
        assert!(matches!(
            read(&p),
            Err(JournalError::Conflict {
                point: 2,
                run: 1,
                ..
            })
        ));
    }

    #[test]
    fn a_journal_has_one_writer_at_a_time() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("j.jsonl");
        let (_held, _) = Journal::open(&p).unwrap();
        assert!(matches!(Journal::open(&p), Err(JournalError::Busy { .. })));
    }
}
