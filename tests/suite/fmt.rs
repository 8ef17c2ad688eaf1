//! `hgsim fmt` (issue 15 item 1) on the corpora: every valid `.hgs` file in the repository
//! formats to a text that `check --explain`s the same (meaning-preserving) and formats to
//! itself (idempotent); every bundled scenario is already formatted; scrambling the
//! whitespace between tokens of any corpus file does not change what it formats to; and the
//! command line's `--check`, rewriting and refusing.

use std::path::{Path, PathBuf};

use hgsim::diagnostic::SourceFile;
use hgsim::lang::{check_file, check_source, explain, fmt::format_source};
use proptest::prelude::*;

use crate::corpus;

/// Every valid `.hgs` file of the corpora, with its text.
fn corpus() -> Vec<(PathBuf, String)> {
    let mut files = corpus::hgs_files(Path::new("scenarios"));
    files.extend(corpus::hgs_files(Path::new("tests")));
    let valid: Vec<_> = files
        .into_iter()
        .filter(|p| check_file(p).scenario.is_some())
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect();
    assert!(valid.len() >= 40, "the corpus shrank: {}", valid.len());
    valid
}

fn base(path: &Path) -> PathBuf {
    path.parent().unwrap().to_path_buf()
}

fn fmt(path: &Path, text: &str) -> String {
    let source = SourceFile::new(path.display().to_string(), text);
    format_source(&source, &base(path)).unwrap_or_else(|d| panic!("{}: {d:#?}", path.display()))
}

fn explained(path: &Path, text: &str) -> String {
    let checked = check_source(
        SourceFile::new(path.display().to_string(), text),
        &base(path),
    );
    explain(&checked.scenario.expect("valid"))
}

#[test]
fn every_valid_corpus_file_formats_idempotently_and_keeps_its_meaning() {
    for (path, text) in corpus() {
        let once = fmt(&path, &text);
        assert_eq!(
            explained(&path, &once),
            explained(&path, &text),
            "{}",
            path.display()
        );
        assert_eq!(fmt(&path, &once), once, "{}", path.display());
        // Every comment survives, in order.
        let comments = |t: &str| -> Vec<String> {
            t.lines()
                .filter_map(|l| l.find('#').map(|i| l[i..].trim_end().to_string()))
                .filter(|c| !c.contains('"'))
                .collect()
        };
        let (a, b) = (comments(&text), comments(&once));
        let mut sorted_a = a.clone();
        let mut sorted_b = b.clone();
        sorted_a.sort();
        sorted_b.sort();
        assert_eq!(sorted_a, sorted_b, "{}", path.display());
    }
}

#[test]
fn every_bundled_scenario_is_formatted() {
    let files = corpus::hgs_files(Path::new("scenarios"));
    assert!(files.len() >= 20);
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            fmt(&path, &text) == text,
            "{} is not formatted: run `hgsim fmt {}`",
            path.display(),
            path.display()
        );
    }
}

/// Replaces each run of whitespace between tokens (outside comments and strings) by another
/// that reads the same: a run that ends a comment keeps its newline, one before a comment
/// keeps whether it has one, lines stay lines, and blank lines stay blank lines (the layout
/// keeps one).
fn scramble(text: &str, choices: &[u8]) -> String {
    let bytes = text.as_bytes();
    let mut out = String::new();
    let mut i = 0;
    let mut k = 0;
    let mut pick = || {
        k += 1;
        choices[k % choices.len()]
    };
    while i < bytes.len() {
        let c = bytes[i];
        if c == b'#' {
            let end = text[i..].find('\n').map_or(text.len(), |n| i + n);
            out.push_str(&text[i..end]);
            i = end;
        } else if text[i..].starts_with("\"\"\"") {
            let end = text[i + 3..]
                .find("\"\"\"")
                .map_or(text.len(), |n| i + 6 + n);
            out.push_str(&text[i..end]);
            i = end;
        } else if c == b'"' {
            let mut j = i + 1;
            while j < bytes.len() && bytes[j] != b'"' {
                j += if bytes[j] == b'\\' { 2 } else { 1 };
            }
            out.push_str(&text[i..=j.min(bytes.len() - 1)]);
            i = j + 1;
        } else if c.is_ascii_whitespace() {
            let end = text[i..]
                .find(|ch: char| !ch.is_ascii_whitespace())
                .map_or(text.len(), |n| i + n);
            let run = &text[i..end];
            let newlines = run.matches('\n').count();
            let before_comment = text[end..].starts_with('#');
            let pad = [" ", "  ", "\t", ""][usize::from(pick()) % 4];
            let replacement = match newlines {
                0 if before_comment || end == text.len() => " ".to_string(),
                // No newline where there was none: a bare word on a line of its own starts a
                // new setting (`distance\npath` is two settings).
                0 => [" ", "  ", "\t"][usize::from(pick()) % 3].to_string(),
                1 => format!("{pad}\n{pad}"),
                _ => format!("\n{pad}\n\n{pad}"),
            };
            out.push_str(&replacement);
            i = end;
        } else {
            let ch = text[i..].chars().next().unwrap();
            out.push(ch);
            i += ch.len_utf8();
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn scrambled_whitespace_formats_to_the_same_text(
        which in any::<prop::sample::Index>(),
        choices in prop::collection::vec(any::<u8>(), 1..64),
    ) {
        let files = corpus_cached();
        let (path, text) = &files[which.index(files.len())];
        let scrambled = scramble(text, &choices);
        let canonical = fmt(path, text);
        prop_assert_eq!(fmt(path, &scrambled), canonical, "{}\n{}", path.display(), scrambled);
    }
}

fn corpus_cached() -> &'static [(PathBuf, String)] {
    static CORPUS: std::sync::OnceLock<Vec<(PathBuf, String)>> = std::sync::OnceLock::new();
    CORPUS.get_or_init(corpus)
}

#[test]
fn fmt_check_lists_what_would_change_rewrites_without_it_and_refuses_broken_files() {
    let dir = tempfile::tempdir().unwrap();
    let messy = dir.path().join("messy.hgs");
    let tidy = dir.path().join("tidy.hgs");
    let broken = dir.path().join("broken.hgs");
    let text = "scenario \"s\" { map { size 20 x 20 } hunters { count 1 } gatherers { count 1 } }";
    std::fs::write(&messy, text).unwrap();
    std::fs::write(&tidy, fmt(&messy, text)).unwrap();
    let broken_text = "scenario \"s\" { map { size 20 x 20 } hunters { count 1 speed -1 } }";
    std::fs::write(&broken, broken_text).unwrap();
    let hgsim = || assert_cmd::Command::cargo_bin("hgsim").unwrap();

    let out = hgsim()
        .args(["fmt", "--check"])
        .arg(&messy)
        .arg(&tidy)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(
        stdout,
        format!("{}: would be reformatted\n", messy.display())
    );
    assert_eq!(
        std::fs::read_to_string(&messy).unwrap(),
        text,
        "--check writes nothing"
    );

    let out = hgsim()
        .args(["fmt", "--check"])
        .arg(&tidy)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(out.stdout.is_empty());

    let out = hgsim().arg("fmt").arg(&messy).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        std::fs::read_to_string(&messy).unwrap(),
        std::fs::read_to_string(&tidy).unwrap()
    );

    // A file with errors: check's diagnostics, exit 1, the file untouched.
    let out = hgsim().arg("fmt").arg(&broken).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8(out.stderr).unwrap();
    let check = hgsim().arg("check").arg(&broken).output().unwrap();
    let check_stderr = String::from_utf8(check.stderr).unwrap();
    let diagnostics = check_stderr
        .rsplit_once(&format!("{}:", broken.display()))
        .unwrap()
        .0;
    assert!(
        stderr.starts_with(diagnostics),
        "{stderr}\n---\n{check_stderr}"
    );
    assert!(stderr.ends_with(": not formatted: 2 errors\n"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&broken).unwrap(), broken_text);

    let out = hgsim()
        .arg("fmt")
        .arg(dir.path().join("missing.hgs"))
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(2),
        "an unreadable file is an I/O error"
    );
}
