//! The `.hgs` TextMate grammar (issue 15 item 3) under a TextMate engine in Rust (syntect).
//!
//! `editors/vscode/syntaxes/hgs.tmLanguage.json` is the grammar (VS Code reads it); syntect,
//! Sublime Text and bat read `.sublime-syntax`, so `editors/hgs.sublime-syntax` is its twin,
//! converted from it here (a test fails if the committed twin differs: rerun with
//! `HGSIM_BLESS=1` to rewrite it). Every bundled scenario highlights without error, and
//! keywords, numbers, strings, comments, settings and strategy names get their scopes; the
//! grammar's setting names are the settings table's. The test also writes an HTML page of a
//! highlighted scenario (the source of `docs/highlighting.png`, see `docs/editors.md`).

use std::path::{Path, PathBuf};

use serde_json::{json, Map, Value};
use syntect::html::{ClassStyle, ClassedHTMLGenerator};
use syntect::parsing::{
    ParseState, ScopeStack, SyntaxDefinition, SyntaxReference, SyntaxSet, SyntaxSetBuilder,
};
use syntect::util::LinesWithEndings;

use crate::corpus;

const GRAMMAR: &str = "editors/vscode/syntaxes/hgs.tmLanguage.json";
const TWIN: &str = "editors/hgs.sublime-syntax";

fn grammar() -> Value {
    serde_json::from_str(&std::fs::read_to_string(GRAMMAR).unwrap()).unwrap()
}

/// One TextMate rule as sublime-syntax rules: `match` stays a match, `begin`/`end` becomes a
/// push into an anonymous context whose first rule is the end (TextMate tries the end first
/// too), `include: "#name"` names a context.
fn rule(r: &Value) -> Value {
    let o = r.as_object().expect("a rule is an object");
    if let Some(inc) = o.get("include") {
        return json!({ "include": inc.as_str().unwrap().trim_start_matches('#') });
    }
    let captures = |key: &str| -> Option<Value> {
        let c = o.get(key)?.as_object()?;
        let mut out = Map::new();
        for (k, v) in c {
            out.insert(k.clone(), v["name"].clone());
        }
        Some(Value::Object(out))
    };
    let mut out = Map::new();
    if let Some(m) = o.get("match") {
        out.insert("match".into(), m.clone());
        if let Some(name) = o.get("name") {
            out.insert("scope".into(), name.clone());
        }
        if let Some(c) = captures("captures") {
            out.insert("captures".into(), c);
        }
        return Value::Object(out);
    }
    let begin = o.get("begin").expect("a rule matches, begins or includes");
    out.insert("match".into(), begin.clone());
    if let Some(c) = captures("beginCaptures") {
        out.insert("captures".into(), c);
    }
    let mut inner = Vec::new();
    if let Some(name) = o.get("name") {
        inner.push(json!({ "meta_scope": name }));
    }
    let mut end = json!({ "match": o["end"], "pop": true });
    if let Some(c) = captures("endCaptures") {
        end["captures"] = c;
    }
    inner.push(end);
    for p in o
        .get("patterns")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
    {
        inner.push(rule(p));
    }
    out.insert("push".into(), Value::Array(inner));
    Value::Object(out)
}

fn context(entry: &Value) -> Value {
    match entry.get("patterns").and_then(Value::as_array) {
        Some(ps) if entry.get("begin").is_none() => Value::Array(ps.iter().map(rule).collect()),
        _ => Value::Array(vec![rule(entry)]),
    }
}

/// The `.sublime-syntax` twin of the TextMate grammar: JSON, which is YAML 1.2, except that
/// capture groups are integer keys there (`1: scope`), not strings.
fn sublime_syntax(g: &Value) -> String {
    let mut contexts = Map::new();
    contexts.insert(
        "main".into(),
        context(&json!({ "patterns": g["patterns"] })),
    );
    for (name, entry) in g["repository"].as_object().unwrap() {
        contexts.insert(name.clone(), context(entry));
    }
    let doc = json!({
        "name": g["name"],
        "scope": g["scopeName"],
        "file_extensions": g["fileTypes"],
        "contexts": contexts,
    });
    format!(
        "%YAML 1.2\n---\n# Generated from {GRAMMAR} by tests/suite/highlight.rs: edit that file, then run\n# `HGSIM_BLESS=1 cargo test --test suite highlight::`.\n{}\n",
        integer_keys(&serde_json::to_string_pretty(&doc).unwrap())
    )
}

/// `"12": ` → `12: ` (only capture groups have all-digit keys).
fn integer_keys(json: &str) -> String {
    json.lines()
        .map(|line| {
            let t = line.trim_start();
            let key = t.strip_prefix('"').and_then(|r| r.split_once("\": "));
            match key {
                Some((k, rest)) if !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()) => {
                    format!("{}{k}: {rest}", &line[..line.len() - t.len()])
                }
                _ => line.to_string(),
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn syntax_set() -> SyntaxSet {
    let text = std::fs::read_to_string(TWIN).unwrap();
    let def = SyntaxDefinition::load_from_str(&text, true, None).expect("the twin loads");
    let mut b = SyntaxSetBuilder::new();
    b.add(def);
    b.build()
}

fn hgs(set: &SyntaxSet) -> &SyntaxReference {
    set.find_syntax_by_extension("hgs")
        .expect("the syntax claims .hgs")
}

/// Each byte range of `text` with the scope stack over it.
fn scopes(set: &SyntaxSet, text: &str) -> Vec<(usize, usize, String)> {
    let mut state = ParseState::new(hgs(set));
    let mut stack = ScopeStack::new();
    let mut out = Vec::new();
    let mut line_start = 0;
    for line in LinesWithEndings::from(text) {
        let ops = state.parse_line(line, set).expect("every line parses");
        let mut at = 0;
        for (pos, op) in ops {
            if pos > at {
                out.push((
                    line_start + at,
                    line_start + pos,
                    stack.to_string().trim_end().to_string(),
                ));
            }
            at = pos;
            stack.apply(&op).expect("the scope operations are balanced");
        }
        if line.len() > at {
            out.push((
                line_start + at,
                line_start + line.len(),
                stack.to_string().trim_end().to_string(),
            ));
        }
        line_start += line.len();
    }
    out
}

/// The scope stack at the first occurrence of `needle` (at its `skip`-th byte) in `text`.
fn scope_at(spans: &[(usize, usize, String)], text: &str, needle: &str, skip: usize) -> String {
    let at = text.find(needle).unwrap_or_else(|| panic!("{needle}")) + skip;
    spans
        .iter()
        .find(|(a, b, _)| *a <= at && at < *b)
        .map(|(_, _, s)| s.clone())
        .unwrap()
}

fn bundled() -> Vec<PathBuf> {
    let mut out = corpus::hgs_files(Path::new("scenarios"));
    out.extend(corpus::hgs_files(Path::new("tests/valid")));
    out
}

#[test]
fn the_sublime_syntax_twin_is_the_converted_grammar() {
    let expected = sublime_syntax(&grammar());
    if std::env::var_os("HGSIM_BLESS").is_some() {
        std::fs::write(TWIN, &expected).unwrap();
    }
    let committed = std::fs::read_to_string(TWIN).unwrap_or_default();
    assert!(
        committed == expected,
        "{TWIN} is not the conversion of {GRAMMAR}: run `HGSIM_BLESS=1 cargo test --test suite highlight::`"
    );
}

#[test]
fn the_grammars_setting_strategy_and_measure_names_are_hgsims() {
    let g = grammar();
    let pattern = g["repository"]["setting"]["match"].as_str().unwrap();
    let inner = &pattern[pattern.find("])(").unwrap() + 3..pattern.rfind(")(?!").unwrap()];
    let mut listed: Vec<&str> = inner.split('|').collect();
    listed.push("strategy"); // its own rule, with the strategy's name
    listed.sort();
    let mut words = hgsim::model::settings::words();
    words.sort();
    assert_eq!(listed, words);
    // Every keyword of the language's grammar that is no setting has a scope of its own.
    let pest = std::fs::read_to_string("grammar/hgs.pest").unwrap();
    let rule = &pest[pest.find("\nkeyword = ").unwrap()..];
    let rule = &rule[..rule.find("~ !(").unwrap()];
    let scoped: String = ["block", "extends", "statement", "strategy"]
        .iter()
        .map(|r| g["repository"][*r]["match"].as_str().unwrap())
        .collect();
    for kw in rule.split('"').skip(1).step_by(2) {
        assert!(
            words.contains(&kw)
                || scoped.contains(&format!("({kw}|"))
                || scoped.contains(&format!("|{kw}|"))
                || scoped.contains(&format!("|{kw})"))
                || scoped.contains(&format!("({kw})")),
            "the keyword `{kw}` of grammar/hgs.pest has no scope in {GRAMMAR}"
        );
    }
    let measures = g["repository"]["measure"]["match"].as_str().unwrap();
    for m in hgsim::model::Measure::ALL {
        assert!(measures.contains(m.name()), "{}", m.name());
    }
    let strategies = g["repository"]["strategy-name"]["match"].as_str().unwrap();
    for s in hgsim::model::settings::STRATEGIES {
        assert!(
            strategies.contains(&format!("|{}|", s.name))
                || strategies.contains(&format!("({}|", s.name))
                || strategies.contains(&format!("|{})", s.name)),
            "{}",
            s.name
        );
    }
}

#[test]
fn every_bundled_scenario_highlights_with_the_right_scopes() {
    let set = syntax_set();
    let files = bundled();
    assert!(files.len() >= 25);
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let spans = scopes(&set, &text);
        // Nothing is left unscoped but whitespace.
        for (a, b, s) in &spans {
            let piece = &text[*a..*b];
            assert!(
                s != "source.hgs" || piece.trim().is_empty(),
                "{}: `{piece}` has no scope",
                path.display()
            );
        }
    }
    let text = std::fs::read_to_string("scenarios/paper/confined.hgs").unwrap();
    let spans = scopes(&set, &text);
    let cases = [
        ("# The paper's", 2, "comment.line.number-sign.hgs"),
        ("scenario \"confined\"", 0, "keyword.control.block.hgs"),
        ("\"confined\"", 3, "string.quoted.double.hgs"),
        ("seed 2021", 0, "variable.other.setting.hgs"),
        ("seed 2021", 6, "constant.numeric.hgs"),
        ("size 100 x 100", 0, "keyword.other.statement.hgs"),
        ("size 100 x 100", 9, "keyword.operator.hgs"),
        ("room (3, 3)", 6, "constant.numeric.hgs"),
        ("door (31, 17)", 0, "keyword.other.statement.hgs"),
        ("margins 10 .. 110", 11, "keyword.operator.hgs"),
        ("strategy eg", 0, "keyword.other.strategy.hgs"),
        ("strategy eg", 9, "support.function.strategy.hgs"),
        ("μ 1.0", 0, "variable.other.setting.hgs"),
        ("start border", 6, "constant.language.hgs"),
        ("gatherers.coordination", 3, "variable.other.path.hgs"),
    ];
    for (needle, skip, scope) in cases {
        let got = scope_at(&spans, &text, needle, skip);
        assert!(
            got.ends_with(scope),
            "`{needle}`+{skip}: {got}, not {scope}"
        );
    }
    // Issue 11.7: a file that extends a base.
    let child = std::fs::read_to_string("scenarios/paper/figures/fig5-fairness.hgs").unwrap();
    let spans = scopes(&set, &child);
    let got = scope_at(&spans, &child, "extends \"../simple.hgs\"", 0);
    assert!(got.ends_with("keyword.control.extends.hgs"), "{got}");
    let got = scope_at(&spans, &child, "\"../simple.hgs\"", 1);
    assert!(got.ends_with("string.quoted.double.hgs"), "{got}");
    let variants = std::fs::read_to_string("scenarios/paper/figures/fig9-simple.hgs").unwrap();
    let spans = scopes(&set, &variants);
    let got = scope_at(&spans, &variants, "= negotiation", 2);
    assert!(got.ends_with("support.function.strategy.hgs"), "{got}");
    let got = scope_at(&spans, &variants, "count 50 # as the paper", 9);
    assert!(
        got.ends_with("comment.line.number-sign.hgs"),
        "a trailing comment: {got}"
    );
    let got = scope_at(&spans, &variants, "plot eta_total", 5);
    assert!(got.ends_with("support.constant.measure.hgs"), "{got}");
    let got = scope_at(&spans, &variants, "by 10%", 5);
    assert!(got.ends_with("constant.numeric.hgs"), "{got}");
    let valid = std::fs::read_to_string("tests/valid/maps-and-starts.hgs").unwrap();
    if let Some(at) = valid.find("\"\"\"") {
        let spans = scopes(&set, &valid);
        let got = spans
            .iter()
            .find(|(a, b, _)| *a <= at + 4 && at + 4 < *b)
            .unwrap()
            .2
            .clone();
        assert!(got.contains("string.quoted.triple.hgs"), "{got}");
    }
}

/// Colours by scope, the way an editor theme would give them.
const CSS: &str = "body { background: #fbfaf7; margin: 0; }
pre { font: 14px/1.45 'DejaVu Sans Mono', monospace; color: #24292e; padding: 18px 22px; margin: 0; }
.comment { color: #6a737d; font-style: italic; }
.string { color: #0a7d32; }
.constant.numeric { color: #b3470f; }
.constant.language { color: #6f42c1; }
.keyword.control { color: #c2185b; font-weight: bold; }
.keyword.other { color: #1565c0; font-weight: bold; }
.keyword.operator { color: #8d6e63; }
.variable.other.setting { color: #00695c; }
.variable.other.path { color: #00838f; font-style: italic; }
.support.function.strategy { color: #6a1b9a; font-weight: bold; }
.support.constant.measure { color: #ad1457; }
.punctuation { color: #757575; }
";

/// The page behind `docs/highlighting.png`: a bundled scenario as the grammar colours it.
pub fn html(set: &SyntaxSet, text: &str) -> String {
    let mut g = ClassedHTMLGenerator::new_with_class_style(hgs(set), set, ClassStyle::Spaced);
    for line in LinesWithEndings::from(text) {
        g.parse_html_for_line_which_includes_newline(line).unwrap();
    }
    format!(
        "<!doctype html>\n<html><head><meta charset=\"utf-8\"><style>\n{CSS}</style></head>\n<body><pre>{}</pre></body></html>\n",
        g.finalize()
    )
}

#[test]
fn the_html_page_of_a_highlighted_scenario_is_written() {
    let set = syntax_set();
    let text = std::fs::read_to_string("scenarios/paper/confined.hgs").unwrap();
    let page = html(&set, &text);
    assert!(
        page.contains("<span class=\"comment line number-sign hgs\">"),
        "{page}"
    );
    assert!(page.contains(">eg</span>"), "{page}");
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("highlight");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("confined.html"), page).unwrap();
}
