//! The invalid corpus (LANGUAGE L3.2): every file under `tests/invalid/` must fail `check`,
//! and its rendered report (no colour, 80 columns) is stored with its source as an insta
//! snapshot. The snapshot is the specification of that message.
//!
//! `glob!` tests stay alone in this file: insta collects `glob!` failures per process, so in
//! a file with other tests a failure could be blamed on the wrong test (STACK.md).

use hgsim::diagnostic::{render_all, RenderOptions};
use hgsim::lang::check_file;

/// Shows control characters (NUL, …) as escapes so that snapshots stay plain text.
fn printable(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() && c != '\n' && c != '\t' {
                format!("\\u{{{:x}}}", c as u32)
            } else {
                c.to_string()
            }
        })
        .collect()
}

#[test]
fn every_invalid_file_fails_with_its_diagnostics() {
    insta::glob!("invalid/*.hgs", |path| {
        let relative: &std::path::Path = path
            .strip_prefix(env!("CARGO_MANIFEST_DIR"))
            .unwrap_or(path);
        let checked = check_file(relative);
        assert!(
            checked.scenario.is_none() && checked.error_count() > 0,
            "{} must be invalid",
            relative.display()
        );
        for d in &checked.diagnostics {
            if let Some(l) = &d.location {
                assert!(
                    l.span.end <= l.source.text.len(),
                    "span inside the source: {d:?}"
                );
            }
        }
        let bytes = std::fs::read(path).expect("readable");
        let source = String::from_utf8_lossy(&bytes);
        let report = render_all(&checked.diagnostics, RenderOptions::default());
        insta::assert_snapshot!(format!(
            "─── {} ───\n{}\n─── hgsim check ───\n{}",
            relative.display(),
            printable(&source),
            printable(&report)
        ));
    });
}
