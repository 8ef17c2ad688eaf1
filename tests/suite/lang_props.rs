//! Robustness properties (LANGUAGE L3.3): no input makes the front end panic, and every
//! input yields either a scenario (no errors) or at least one error, with every diagnostic's
//! span inside the text it points into. Inputs: arbitrary strings, token soups that reach deep
//! into the grammar, and byte mutations of the valid files; plus `--set` flags and values.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use hgsim::diagnostic::{Diagnostic, SourceFile};
use hgsim::lang::{apply_set, check_source, parse_value, Checked};
use proptest::prelude::*;

fn assert_well_formed(checked: &Checked, text: &str) {
    let errors = checked.error_count();
    assert_eq!(
        checked.scenario.is_some(),
        errors == 0,
        "a scenario iff no error: {:#?}",
        checked.diagnostics
    );
    for d in &checked.diagnostics {
        assert_span_inside(d);
        // Rendering must not panic either.
        let _ = hgsim::diagnostic::render(d, Default::default());
    }
    let _ = text;
}

fn assert_span_inside(d: &Diagnostic) {
    if let Some(l) = &d.location {
        assert!(
            l.span.start <= l.span.end && l.span.end <= l.source.text.len(),
            "{d:#?}"
        );
    }
    for (l, _) in &d.related {
        assert!(l.span.end <= l.source.text.len(), "{d:#?}");
    }
}

fn check(text: &str, base: &Path) -> Checked {
    let checked = check_source(SourceFile::new("p.hgs", text), base);
    assert_well_formed(&checked, text);
    checked
}

/// The valid files, as seeds for mutation, with the directory their `file` paths start from.
fn seeds() -> Vec<(Vec<u8>, PathBuf)> {
    let mut out = Vec::new();
    for dir in ["tests/valid", "scenarios/paper"] {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for p in entries {
            if p.extension().is_some_and(|e| e == "hgs") {
                out.push((std::fs::read(&p).unwrap(), PathBuf::from(dir)));
            }
        }
    }
    out
}

const TOKENS: &[&str] = &[
    "scenario",
    "extends",
    "experiment",
    "map",
    "tasks",
    "knowledge",
    "hunters",
    "gatherers",
    "generalists",
    "{",
    "}",
    "\"s\"",
    "\"",
    "\"\"\"",
    "size",
    "20",
    "x",
    "wall",
    "block",
    "room",
    "door",
    "free",
    "scatter",
    "blocks",
    "file",
    "ascii",
    "to",
    "width",
    "(1, 1)",
    "(",
    ")",
    ",",
    "..",
    "1 .. 9",
    "count",
    "start",
    "border",
    "random",
    "speed",
    "sensor",
    "margins",
    "weight",
    "μ",
    "ρ",
    "τ",
    "coordination",
    "plan",
    "strategy",
    "eg",
    "negotiation",
    "random-walk",
    "flight",
    "incomes",
    "vary",
    "over",
    "step",
    "[",
    "]",
    "variant",
    "=",
    "test",
    "paired",
    ">",
    "!=",
    "by",
    "15%",
    "plot",
    "eta_total",
    "-3",
    "1e400",
    "0",
    "#",
    "\n",
    "seed",
    "runs",
    "respawn",
    "off",
    "decay",
    "hunters.count",
    "99999999999999999999",
];

fn token_soup() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(TOKENS), 0..80).prop_map(|t| t.join(" "))
}

#[derive(Debug, Clone)]
enum Mutation {
    Insert(usize, u8),
    Delete(usize),
    Replace(usize, u8),
    Duplicate(usize, usize),
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Insert(i, b)),
        any::<usize>().prop_map(Mutation::Delete),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Replace(i, b)),
        (any::<usize>(), 0usize..200).prop_map(|(i, n)| Mutation::Duplicate(i, n)),
        any::<usize>().prop_map(Mutation::Truncate),
    ]
}

fn mutate(mut bytes: Vec<u8>, mutations: &[Mutation]) -> Vec<u8> {
    for m in mutations {
        let n = bytes.len().max(1);
        match *m {
            Mutation::Insert(i, b) => bytes.insert(i % (bytes.len() + 1), b),
            Mutation::Delete(i) if !bytes.is_empty() => {
                bytes.remove(i % n);
            }
            Mutation::Replace(i, b) if !bytes.is_empty() => bytes[i % n] = b,
            Mutation::Duplicate(i, len) if !bytes.is_empty() => {
                let start = i % n;
                let end = (start + len).min(bytes.len());
                let piece = bytes[start..end].to_vec();
                bytes.splice(start..start, piece);
            }
            Mutation::Truncate(i) => bytes.truncate(i % (bytes.len() + 1)),
            _ => {}
        }
    }
    bytes
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn arbitrary_text_never_panics(text in any::<String>()) {
        check(&text, Path::new("."));
    }

    #[test]
    fn token_soups_never_panic(text in token_soup()) {
        check(&text, Path::new("."));
    }

    #[test]
    fn mutated_valid_files_never_panic(
        which in any::<prop::sample::Index>(),
        mutations in prop::collection::vec(mutation(), 1..6),
    ) {
        let seeds = seeds();
        let (bytes, base) = &seeds[which.index(seeds.len())];
        let text = String::from_utf8_lossy(&mutate(bytes.clone(), &mutations)).into_owned();
        check(&text, base);
    }

    #[test]
    fn set_flags_and_values_never_panic(flag in "[a-zμ.=0-9 ,()\\[\\]%-]{0,40}") {
        let mut s = check("scenario \"s\" { map { size 20 x 20 } hunters { count 1 } gatherers { count 1 } }", Path::new("."))
            .scenario
            .unwrap();
        if let Err(diags) = apply_set(&mut s, &flag) {
            prop_assert!(!diags.is_empty());
            for d in &diags {
                assert_span_inside(d);
                prop_assert_eq!(d.location.as_ref().map(|l| l.source.name.as_str()), Some("--set"));
            }
        }
        if let Err(d) = parse_value(&flag) {
            assert_span_inside(&d);
        }
    }
}

#[test]
fn pathological_inputs_are_diagnostics() {
    let base = Path::new(".");
    let deep = format!("scenario \"s\" {{ {} }}", "{".repeat(100_000));
    assert!(check(&deep, base).error_count() > 0);
    let long_line = format!("scenario \"s\" {{ map {{ size 20 x 20 }} hunters {{ count 1 }} gatherers {{ count 1 }} # {} }}", "x".repeat(200_000));
    assert!(
        check(&long_line, base).error_count() > 0,
        "the comment swallows the closing brace"
    );
    let long_value = format!("scenario \"s\" {{ seed {} }}", "9".repeat(200_000));
    assert!(check(&long_value, base).error_count() > 0);
    let many_values = format!("scenario \"s\" {{ seed {} }}", "1 ".repeat(100_000));
    assert!(check(&many_values, base).error_count() > 0);
    let binary: String = (0..5000u32)
        .map(|i| char::from_u32(i % 0xD7FF).unwrap_or('x'))
        .collect();
    assert!(check(&binary, base).error_count() > 0);
    assert!(check("", base).error_count() > 0);
    assert!(check("\0\0\0", base).error_count() > 0);
    let garbage_lines = "@@ ~~ !!\n".repeat(10_000);
    let c = check(&garbage_lines, base);
    assert_eq!(
        c.diagnostics.len(),
        hgsim::lang::MAX_SYNTAX_DIAGNOSTICS + 1,
        "capped, then counted"
    );
    let too_big = "#".repeat(hgsim::lang::MAX_SOURCE_BYTES + 1);
    assert_eq!(check(&too_big, base).diagnostics[0].code, "hgs::file");
}

#[test]
fn huge_sizes_and_counts_are_bounded() {
    let base = Path::new(".");
    for text in [
        "scenario \"s\" { map { size 4000000000 x 4000000000 } hunters { count 1 } gatherers { count 1 } }",
        "scenario \"s\" { map { size 100 x 100 scatter 4000000000 blocks size 1 .. 2 } hunters { count 1 } gatherers { count 1 } }",
        "scenario \"s\" { map { size 20 x 20 } hunters { count 1e300 } gatherers { count 1 } }",
        "scenario \"s\" { map { size 20 x 20 } hunters { count 1 start (1e30, 5) } gatherers { count 1 } }",
        "scenario \"s\" { map { size 8192 x 2048 block (0, 0) to (8191, 2047) block (0, 0) to (8191, 2047) } hunters { count 1 start random } gatherers { count 1 start random } }",
    ] {
        let c = check(text, base);
        assert!(c.error_count() > 0, "{text}");
    }
    // A big sweep is checked quickly and its skipped points are summed up, not listed: one
    // warning for the vary line whose values 111 .. 300 never run (R_u = 110).
    let sweep = "scenario \"s\" { map { size 20 x 20 } hunters { count 1 } gatherers { count 1 } }\
                 experiment { runs 10 vary hunters.margins.certain over 0 .. 300 step 1 vary seed over 1 .. 100 step 1 }";
    let c = check(sweep, base);
    assert!(c.scenario.is_some());
    assert_eq!(c.warning_count(), 1);
}

#[test]
fn sources_are_shared_not_copied_per_diagnostic() {
    let text = "scenario \"s\" {\n seed x\n horizon y\n runs z\n map { size 20 x 20 } hunters { count 1 } gatherers { count 1 } }";
    let c = check(text, Path::new("."));
    assert_eq!(c.error_count(), 3);
    let first = c.diagnostics[0].location.as_ref().unwrap();
    for d in &c.diagnostics[1..] {
        assert!(Arc::ptr_eq(
            &first.source,
            &d.location.as_ref().unwrap().source
        ));
    }
}
