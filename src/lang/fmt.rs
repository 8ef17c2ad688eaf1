//! `hgsim fmt`: the one canonical layout of a `.hgs` file (issue 15 item 1).
//!
//! The layout: two spaces of indentation a block level, one statement a line (`count 4 start
//! (1, 1)` becomes two lines), single spaces between tokens except inside `(x, y)` and `[a, b]`,
//! `{` at the end of its block's first line and `}` alone on its last, at most one blank line
//! in a row, one blank line between top-level blocks, and a final newline. Where the order of
//! blocks carries no meaning it is fixed: the scenario before the experiment, and in a
//! scenario its own settings, then `map`, `tasks`, `knowledge`, `hunters`, `gatherers`,
//! `generalists`. Map primitives (applied in order, L2.1), sweeps (their product's order names
//! the points) and everything else keep their order. Comments stay where they stand: a comment
//! on a statement's line stays on it, a comment on a line of its own stays above the
//! statement it preceded (and moves with it), comments before a `}` stay at the block's end.
//!
//! Only whitespace and comments move: every token is copied as written (numbers keep their
//! digits, strings their escapes, `ascii` maps every byte). Files with errors are refused with
//! `check`'s diagnostics, and every result is checked before it is returned: it must read back
//! without errors to the same `check --explain` text, or formatting fails with a diagnostic
//! instead of changing what the file means.

use std::path::Path;
use std::sync::Arc;

use super::ast::{
    ExperimentStmt, File, MapStmt, ScenarioStmt, SettingsBlock, SettingsStmt, TeamStmt, TopItem,
    VariantStmt,
};
use super::{check_file, check_source, explain, lower, parser, Checked};
use crate::diagnostic::{Diagnostic, Location, SourceFile, Span};

/// Spaces per block level.
const INDENT: usize = 2;
/// Extra indentation of a statement's continuation line (after a comment inside it).
const CONTINUATION: usize = 4;

/// Formats a `.hgs` text. `base_dir` is where its `file "…"` paths are resolved (as for
/// [`check_source`]). A file with errors gives `check`'s diagnostics and is not formatted.
pub fn format_source(source: &Arc<SourceFile>, base_dir: &Path) -> Result<String, Vec<Diagnostic>> {
    let original = check_source(Arc::clone(source), base_dir);
    format_checked(source, base_dir, &original)
}

/// Reads and formats a `.hgs` file: `(original text, formatted text)`. Unreadable files and
/// files with errors give the diagnostics `hgsim check` gives.
pub(crate) fn format_file(path: &Path) -> Result<(String, String), Vec<Diagnostic>> {
    let checked = check_file(path);
    if checked.scenario.is_none() {
        return Err(checked.diagnostics);
    }
    // `check_file` read it as UTF-8 within the size limit a moment ago.
    let name = lower::display_path(path);
    let text = std::fs::read_to_string(path).map_err(|e| {
        vec![
            Diagnostic::error("hgs::io", format!("cannot read `{name}`: {e}"))
                .with_help("check the path and the file's permissions"),
        ]
    })?;
    let source = SourceFile::new(name, text.clone());
    let base = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => Path::new(".").to_path_buf(),
    };
    let formatted = format_checked(&source, &base, &checked)?;
    Ok((text, formatted))
}

fn format_checked(
    source: &Arc<SourceFile>,
    base_dir: &Path,
    original: &Checked,
) -> Result<String, Vec<Diagnostic>> {
    let Some(scenario) = &original.scenario else {
        return Err(original.diagnostics.clone());
    };
    let (file, syntax) = parser::parse_file(source);
    if !syntax.is_empty() {
        return Err(syntax);
    }
    let formatted = layout(&source.text, &file).map_err(|at| {
        vec![internal(
            source,
            at,
            "the formatter met text it does not know how to lay out",
        )]
    })?;
    // The guard of "meaning-preserving": never hand back a text that means something else.
    let again = check_source(
        SourceFile::new(source.name.clone(), formatted.clone()),
        base_dir,
    );
    match again.scenario {
        Some(s) if explain(&s) == explain(scenario) => Ok(formatted),
        _ => Err(vec![internal(
            source,
            Span::new(0, 0),
            "formatting this file would change what it means",
        )]),
    }
}

fn internal(source: &Arc<SourceFile>, at: Span, message: &str) -> Diagnostic {
    Diagnostic::error("hgs::fmt", message.to_string())
        .at(Location::new(source, at), "here")
        .with_help("the file is left as it is; please report this file as a bug in `hgsim fmt`")
}

/// The formatted text of a file that parsed without syntax errors. `Err` carries the span of
/// text the layout cannot place (only ever reached through a bug: valid files have none).
fn layout(text: &str, file: &File) -> Result<String, Span> {
    let items = file
        .items
        .iter()
        .map(|item| {
            let (span, rank, body) = match item {
                TopItem::Scenario(s) => (s.frame.span, 0, Some(scenario_body(s)?)),
                TopItem::Experiment(e) => (e.frame.span, 1, Some(experiment_body(e)?)),
                TopItem::Misplaced(m) => return Err(m.span),
                TopItem::Junk(s) => return Err(*s),
            };
            Ok(Stmt { span, rank, body })
        })
        .collect::<Result<Vec<_>, Span>>()?;
    let mut w = Writer {
        text,
        out: String::new(),
    };
    w.items(&items, 0, Span::new(0, text.len()), true, true)?;
    let mut out = w.out.trim_end().to_string();
    if !out.is_empty() {
        out.push('\n');
    }
    Ok(out)
}

/// A statement: a line of tokens, or a block (a header of tokens, then a body in braces).
struct Stmt {
    span: Span,
    /// Sort key where the order of a body's statements is fixed; equal keys keep their order.
    rank: u8,
    body: Option<Body>,
}

/// A block's braces and statements.
struct Body {
    open: Span,
    close: Span,
    stmts: Vec<Stmt>,
    /// Whether the statements are put in [`Stmt::rank`] order.
    reorder: bool,
}

fn line(span: Span) -> Stmt {
    Stmt {
        span,
        rank: 0,
        body: None,
    }
}

fn close_span(close: &super::ast::Close, frame_span: Span) -> Result<Span, Span> {
    match close {
        super::ast::Close::Brace(s) => Ok(*s),
        super::ast::Close::Missing => Err(frame_span),
    }
}

fn scenario_body(s: &super::ast::ScenarioBlock) -> Result<Body, Span> {
    let stmts = s
        .stmts
        .iter()
        .map(|stmt| {
            Ok(match stmt {
                ScenarioStmt::Setting(set) => line(set.span),
                ScenarioStmt::Map(m) => Stmt {
                    span: m.frame.span,
                    rank: 1,
                    body: Some(Body {
                        open: m.frame.open,
                        close: close_span(&m.frame.close, m.frame.span)?,
                        stmts: m.stmts.iter().map(map_stmt).collect::<Result<_, _>>()?,
                        reorder: false,
                    }),
                },
                ScenarioStmt::Settings(b) => Stmt {
                    rank: if b.frame.keyword.node == "tasks" {
                        2
                    } else {
                        3
                    },
                    ..settings_block(b)?
                },
                ScenarioStmt::Team(t) => Stmt {
                    span: t.frame.span,
                    rank: match t.frame.keyword.node.as_str() {
                        "hunters" => 4,
                        "gatherers" => 5,
                        _ => 6,
                    },
                    body: Some(Body {
                        open: t.frame.open,
                        close: close_span(&t.frame.close, t.frame.span)?,
                        stmts: t
                            .stmts
                            .iter()
                            .map(|stmt| match stmt {
                                TeamStmt::Setting(set) => Ok(line(set.span)),
                                TeamStmt::Strategy(st) => Ok(match &st.settings {
                                    None => line(st.span),
                                    Some(b) => Stmt {
                                        span: st.span,
                                        ..settings_block(b)?
                                    },
                                }),
                                TeamStmt::Misplaced(m) => Err(m.span),
                                TeamStmt::Junk(s) => Err(*s),
                            })
                            .collect::<Result<_, _>>()?,
                        reorder: false,
                    }),
                },
                ScenarioStmt::Misplaced(m) => return Err(m.span),
                ScenarioStmt::Junk(s) => return Err(*s),
            })
        })
        .collect::<Result<_, _>>()?;
    Ok(Body {
        open: s.frame.open,
        close: close_span(&s.frame.close, s.frame.span)?,
        stmts,
        reorder: true,
    })
}

fn settings_block(b: &SettingsBlock) -> Result<Stmt, Span> {
    Ok(Stmt {
        span: b.frame.span,
        rank: 0,
        body: Some(Body {
            open: b.frame.open,
            close: close_span(&b.frame.close, b.frame.span)?,
            stmts: b
                .stmts
                .iter()
                .map(|stmt| match stmt {
                    SettingsStmt::Setting(set) => Ok(line(set.span)),
                    SettingsStmt::Misplaced(m) => Err(m.span),
                    SettingsStmt::Junk(s) => Err(*s),
                })
                .collect::<Result<_, _>>()?,
            reorder: false,
        }),
    })
}

fn map_stmt(stmt: &MapStmt) -> Result<Stmt, Span> {
    Ok(line(match stmt {
        MapStmt::Size { span, .. }
        | MapStmt::Wall { span, .. }
        | MapStmt::Block { span, .. }
        | MapStmt::Room { span, .. }
        | MapStmt::Free { span, .. }
        | MapStmt::Scatter { span, .. }
        | MapStmt::File { span, .. }
        | MapStmt::Ascii { span, .. } => *span,
        MapStmt::Setting(set) => set.span,
        MapStmt::Misplaced(m) => return Err(m.span),
        MapStmt::Junk(s) => return Err(*s),
    }))
}

fn experiment_body(e: &super::ast::ExperimentBlock) -> Result<Body, Span> {
    let stmts = e
        .stmts
        .iter()
        .map(|stmt| {
            Ok(match stmt {
                ExperimentStmt::Vary(v) => line(v.span),
                ExperimentStmt::Test(t) => line(t.span),
                ExperimentStmt::Plot { span, .. } => line(*span),
                ExperimentStmt::Setting(set) => line(set.span),
                ExperimentStmt::Variant(v) => Stmt {
                    span: v.frame.span,
                    rank: 0,
                    body: Some(Body {
                        open: v.frame.open,
                        close: close_span(&v.frame.close, v.frame.span)?,
                        stmts: v
                            .sets
                            .iter()
                            .map(|set| match set {
                                VariantStmt::Assign { span, .. } => Ok(line(*span)),
                                VariantStmt::Junk(s) => Err(*s),
                            })
                            .collect::<Result<_, _>>()?,
                        reorder: false,
                    }),
                },
                ExperimentStmt::Misplaced(m) => return Err(m.span),
                ExperimentStmt::Junk(s) => return Err(*s),
            })
        })
        .collect::<Result<_, _>>()?;
    Ok(Body {
        open: e.frame.open,
        close: close_span(&e.frame.close, e.frame.span)?,
        stmts,
        reorder: false,
    })
}

/// What stands between two statements: comments and blank lines.
#[derive(Debug, Default, PartialEq)]
struct Gap {
    /// A comment on the line of the text before the gap.
    trailing: Option<String>,
    /// The lines after it, blank runs collapsed into one `None`.
    lines: Vec<Option<String>>,
}

/// Reads the text between two statements (or a brace and a statement). `after_token`: the
/// gap follows a token, so a comment before its first newline trails that token. `Err` if
/// the gap holds anything but whitespace and comments.
fn gap(text: &str, span: Span, after_token: bool) -> Result<Gap, Span> {
    let mut g = Gap::default();
    let mut newlines = 0; // since the last comment, or the start
    let mut at = span.start;
    while at < span.end {
        let rest = &text[at..span.end];
        let c = rest.chars().next().expect("at is on a char boundary");
        if c == '#' {
            let end = rest.find('\n').unwrap_or(rest.len());
            let comment = rest[..end].trim_end().to_string();
            if after_token && newlines == 0 && at == first_non_blank(text, span) {
                g.trailing = Some(comment);
            } else {
                if newlines > 1 {
                    g.lines.push(None);
                }
                g.lines.push(Some(comment));
            }
            newlines = 0;
            at += end;
        } else if c.is_whitespace() || c == '\u{FEFF}' {
            newlines += usize::from(c == '\n');
            at += c.len_utf8();
        } else {
            return Err(Span::new(at, at + c.len_utf8()));
        }
    }
    if newlines > 1 {
        g.lines.push(None); // a blank line before what follows
    }
    Ok(g)
}

fn first_non_blank(text: &str, span: Span) -> usize {
    let s = &text[span.start..span.end];
    span.start
        + (s.len()
            - s.trim_start_matches(|c: char| c.is_whitespace() || c == '\u{FEFF}')
                .len())
}

/// A statement with the comments that belong to it.
struct Placed<'s> {
    above: Vec<Option<String>>,
    stmt: &'s Stmt,
    trailing: Option<String>,
}

struct Writer<'a> {
    text: &'a str,
    out: String,
}

impl Writer<'_> {
    fn pad(&mut self, indent: usize) {
        self.out.extend(std::iter::repeat_n(' ', indent));
    }

    fn comment_lines(&mut self, lines: &[Option<String>], indent: usize) {
        for l in lines {
            if let Some(c) = l {
                self.pad(indent);
                self.out.push_str(c);
            }
            self.out.push('\n');
        }
    }

    /// Writes the statements of a body (or the file's items) whose text runs over `inside`
    /// (from after `{` to before `}`), each line ending in a newline; the `{` is already
    /// written. `top`: the file level, where blocks are kept one blank line apart.
    fn items(
        &mut self,
        stmts: &[Stmt],
        indent: usize,
        inside: Span,
        reorder: bool,
        top: bool,
    ) -> Result<(), Span> {
        let mut placed: Vec<Placed> = Vec::with_capacity(stmts.len());
        let mut from = inside.start;
        let mut opening_comment = None;
        for stmt in stmts {
            let span = self.extent(stmt);
            let g = gap(
                self.text,
                Span::new(from, stmt.span.start),
                !top || !placed.is_empty(),
            )?;
            match placed.last_mut() {
                Some(p) => p.trailing = g.trailing,
                None => opening_comment = g.trailing,
            }
            from = span.end;
            placed.push(Placed {
                above: g.lines,
                stmt,
                trailing: None,
            });
        }
        let end = gap(
            self.text,
            Span::new(from, inside.end),
            !top || !placed.is_empty(),
        )?;
        match placed.last_mut() {
            Some(p) => p.trailing = end.trailing,
            None => opening_comment = end.trailing,
        }
        if let Some(c) = opening_comment {
            self.out.push(' ');
            self.out.push_str(&c);
        }
        if !top {
            self.out.push('\n');
        }
        if reorder {
            placed.sort_by_key(|p| p.stmt.rank);
        }
        let mut closing = end.lines;
        if placed.is_empty() {
            while closing.first() == Some(&None) {
                closing.remove(0);
            }
        }
        for (i, mut p) in placed.into_iter().enumerate() {
            if i == 0 {
                while p.above.first() == Some(&None) {
                    p.above.remove(0);
                }
            } else if top && p.above.first() != Some(&None) {
                p.above.insert(0, None);
            }
            self.comment_lines(&p.above, indent);
            self.stmt(p.stmt, indent)?;
            if let Some(c) = &p.trailing {
                self.out.push(' ');
                self.out.push_str(c);
            }
            self.out.push('\n');
        }
        while closing.last() == Some(&None) {
            closing.pop();
        }
        self.comment_lines(&closing, indent);
        Ok(())
    }

    /// Where a statement's tokens are. A statement that ends in optional values (`setting =
    /// { name ~ value* }`, `room … door*`) has a span that runs over the whitespace and
    /// comments after its last token (pest skips them before it tries another value): those
    /// belong to the gap after it.
    fn extent(&self, stmt: &Stmt) -> Span {
        if stmt.body.is_some() {
            return stmt.span;
        }
        let toks = lex(&self.text[stmt.span.start..stmt.span.end]);
        let end = toks
            .iter()
            .rev()
            .find(|t| t.kind != Kind::Comment)
            .map_or(0, |t| t.at + t.text.len());
        Span::new(stmt.span.start, stmt.span.start + end)
    }

    /// Writes one statement from its indentation to its last token, without a newline.
    fn stmt(&mut self, stmt: &Stmt, indent: usize) -> Result<(), Span> {
        self.pad(indent);
        let Some(body) = &stmt.body else {
            self.tokens(self.extent(stmt), indent);
            return Ok(());
        };
        if self.tokens(Span::new(stmt.span.start, body.open.start), indent) {
            self.out.push('\n');
            self.pad(indent + CONTINUATION);
            self.out.push('{');
        } else {
            self.out.push_str(" {");
        }
        let inner = Span::new(body.open.end, body.close.start);
        if body.stmts.is_empty() && self.text[inner.start..inner.end].trim().is_empty() {
            self.out.push('}');
            return Ok(());
        }
        self.items(&body.stmts, indent + INDENT, inner, body.reorder, false)?;
        self.pad(indent);
        self.out.push('}');
        Ok(())
    }

    /// Writes the tokens of `span` with canonical spacing. A comment inside (rare: between
    /// the values of one setting) ends the line; the statement goes on, further indented.
    /// Returns whether the last token is a comment.
    fn tokens(&mut self, span: Span, indent: usize) -> bool {
        let toks = lex(&self.text[span.start..span.end]);
        let mut prev: Option<&Token> = None;
        for (i, t) in toks.iter().enumerate() {
            if t.kind == Kind::Comma && toks.get(i + 1).is_some_and(|n| n.text == "]") {
                continue; // a trailing comma in a list means nothing
            }
            match prev {
                Some(p) if p.kind == Kind::Comment => {
                    self.out.push('\n');
                    self.pad(indent + CONTINUATION);
                }
                Some(p) if spaced(p, t) => self.out.push(' '),
                _ => {}
            }
            self.out.push_str(t.text);
            prev = Some(t);
        }
        prev.is_some_and(|p| p.kind == Kind::Comment)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Open,
    Close,
    Comma,
    Comment,
    Other,
}

#[derive(Debug)]
struct Token<'a> {
    kind: Kind,
    /// Byte offset in the lexed text.
    at: usize,
    text: &'a str,
}

fn spaced(prev: &Token, next: &Token) -> bool {
    prev.kind != Kind::Open && !matches!(next.kind, Kind::Close | Kind::Comma)
}

fn is_word_start(c: char) -> bool {
    c.is_alphabetic() || c == '_'
}

fn is_word_char(c: char) -> bool {
    c.is_alphabetic() || c.is_ascii_digit() || c == '_' || c == '-'
}

/// Splits the text of one statement (already known to parse) into tokens, the way the grammar
/// reads them (`grammar/hgs.pest`'s `number`, `word`, `path`, strings and punctuation).
fn lex(text: &str) -> Vec<Token<'_>> {
    let bytes = text.as_bytes();
    let mut toks = Vec::new();
    let mut i = 0;
    let digit_at = |j: usize| bytes.get(j).is_some_and(u8::is_ascii_digit);
    while i < text.len() {
        let c = text[i..].chars().next().expect("i is on a char boundary");
        let start = i;
        let kind;
        if c.is_whitespace() || c == '\u{FEFF}' {
            i += c.len_utf8();
            continue;
        } else if c == '#' {
            i = text[i..].find('\n').map_or(text.len(), |n| i + n);
            toks.push(Token {
                at: start,
                kind: Kind::Comment,
                text: text[start..i].trim_end(),
            });
            continue;
        } else if text[i..].starts_with("\"\"\"") {
            i = text[i + 3..]
                .find("\"\"\"")
                .map_or(text.len(), |n| i + 3 + n + 3);
            kind = Kind::Other;
        } else if c == '"' {
            i += 1;
            while i < text.len() && bytes[i] != b'"' && bytes[i] != b'\n' {
                i += if bytes[i] == b'\\' && i + 1 < text.len() {
                    2
                } else {
                    1
                };
            }
            i = (i + 1).min(text.len());
            kind = Kind::Other;
        } else if c.is_ascii_digit() || (c == '-' && digit_at(i + 1)) {
            i += 1;
            while digit_at(i) {
                i += 1;
            }
            if bytes.get(i) == Some(&b'.') && digit_at(i + 1) {
                i += 1;
                while digit_at(i) {
                    i += 1;
                }
            }
            if matches!(bytes.get(i), Some(b'e' | b'E')) {
                let sign = usize::from(matches!(bytes.get(i + 1), Some(b'+' | b'-')));
                if digit_at(i + 1 + sign) {
                    i += 1 + sign;
                    while digit_at(i) {
                        i += 1;
                    }
                }
            }
            if bytes.get(i) == Some(&b'%') {
                i += 1;
            }
            kind = Kind::Other;
        } else if is_word_start(c) {
            // `size 100 x100` reads as `100`, `x`, `100` (pest's `times` is not atomic).
            if c == 'x' && digit_at(i + 1) {
                i += 1;
            } else {
                loop {
                    while let Some(ch) = text[i..].chars().next().filter(|&ch| is_word_char(ch)) {
                        i += ch.len_utf8();
                    }
                    let after_dot = text[i..].strip_prefix('.').and_then(|r| r.chars().next());
                    if after_dot.is_some_and(is_word_start) {
                        i += 1;
                    } else {
                        break;
                    }
                }
            }
            kind = Kind::Other;
        } else if text[i..].starts_with("..") || text[i..].starts_with("!=") {
            i += 2;
            kind = Kind::Other;
        } else {
            i += c.len_utf8();
            kind = match c {
                '(' | '[' => Kind::Open,
                ')' | ']' => Kind::Close,
                ',' => Kind::Comma,
                _ => Kind::Other,
            };
        }
        toks.push(Token {
            at: start,
            kind,
            text: &text[start..i],
        });
    }
    toks
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fmt(text: &str) -> String {
        match format_source(&SourceFile::new("t.hgs", text), Path::new(".")) {
            Ok(t) => t,
            Err(d) => panic!("{text}\n{d:#?}"),
        }
    }

    const TEAMS: &str = "hunters { count 1 } gatherers { count 1 }";

    #[test]
    fn one_statement_a_line_with_canonical_spacing() {
        let text = format!(
            "scenario \"s\" {{ map {{ size 20x20 wall (1,1) to( 5 , 1 )width 2 }} {TEAMS} }}\n\
             experiment {{ vary gatherers.μ over [0,0.5 ,1,] runs 2 }}"
        );
        assert_eq!(
            fmt(&text),
            "scenario \"s\" {\n  map {\n    size 20 x 20\n    wall (1, 1) to (5, 1) width 2\n  }\n\
             \x20 hunters {\n    count 1\n  }\n  gatherers {\n    count 1\n  }\n}\n\n\
             experiment {\n  vary gatherers.μ over [0, 0.5, 1]\n  runs 2\n}\n"
        );
    }

    #[test]
    fn several_settings_on_one_line_become_one_a_line() {
        let out = fmt(
            "scenario \"s\" { map { size 20 x 20 } hunters { count 2 start (1, 1) speed 1 } \
             gatherers { count 1 } }",
        );
        assert!(
            out.contains("  hunters {\n    count 2\n    start (1, 1)\n    speed 1\n  }\n"),
            "{out}"
        );
    }

    #[test]
    fn comments_stay_where_they_stand() {
        let text = "# header\n\nscenario \"s\" { # opening\n  map {\n    size 20 x 20 # trailing\n\n\n    # own line\n    block (1, 1) to (2, 2)\n    # last in map\n  } # after map\n  hunters { count 1 }\n  gatherers { count 1 }\n  # end of scenario\n}\n# end of file\n";
        let out = fmt(text);
        assert_eq!(
            out,
            "# header\n\nscenario \"s\" { # opening\n  map {\n    size 20 x 20 # trailing\n\n    # own line\n    block (1, 1) to (2, 2)\n    # last in map\n  } # after map\n  hunters {\n    count 1\n  }\n  gatherers {\n    count 1\n  }\n  # end of scenario\n}\n# end of file\n"
        );
    }

    #[test]
    fn blocks_take_their_fixed_order_and_carry_their_comments() {
        let text = "experiment { runs 2 vary hunters.count over [1, 2] }\nscenario \"s\" {\n  # the gatherers\n  gatherers { count 1 }\n  hunters { count 1 }\n  map { size 20 x 20 }\n  knowledge { decay 10 }\n  tasks { count 3 }\n  seed 7\n}\n";
        let out = fmt(text);
        assert_eq!(
            out,
            "scenario \"s\" {\n  seed 7\n  map {\n    size 20 x 20\n  }\n  tasks {\n    count 3\n  }\n  knowledge {\n    decay 10\n  }\n  hunters {\n    count 1\n  }\n  # the gatherers\n  gatherers {\n    count 1\n  }\n}\n\nexperiment {\n  runs 2\n  vary hunters.count over [1, 2]\n}\n"
        );
    }

    #[test]
    fn map_primitives_and_sweeps_keep_their_order() {
        let text = format!(
            "scenario \"s\" {{ map {{ size 20 x 20 free (0, 0) to (3, 3) block (0, 0) to (5, 5) }} {TEAMS} }}\nexperiment {{ vary hunters.count over [1, 2] vary gatherers.count over [2, 1] }}"
        );
        let out = fmt(&text);
        let free = out.find("free").unwrap();
        assert!(free < out.find("block").unwrap(), "{out}");
        assert!(out.find("hunters.count").unwrap() < out.find("gatherers.count").unwrap());
    }

    #[test]
    fn tokens_are_copied_as_written() {
        let text = "scenario \"a \\\"b\\\" \\\\\" {\n  map {\n    ascii \"\"\"\n..@@\n..@.\"\"\"\n  }\n  tasks { count 1 }\n  hunters { count 1 weight 1e-1 margins 10..20 }\n  gatherers { count 1 μ 0.4 }\n}\n";
        let out = fmt(text);
        assert!(out.contains("scenario \"a \\\"b\\\" \\\\\" {"), "{out}");
        assert!(
            out.contains("    ascii \"\"\"\n..@@\n..@.\"\"\"\n"),
            "{out}"
        );
        assert!(out.contains("weight 1e-1\n"), "{out}");
        assert!(out.contains("margins 10 .. 20\n"), "{out}");
        assert!(out.contains("μ 0.4\n"), "{out}");
    }

    #[test]
    fn strategy_and_variant_blocks_open_one_setting_a_line() {
        let text = "scenario \"s\" { map { size 20 x 20 } hunters { count 1 strategy random-walk { flight 20 } } gatherers { count 1 } }\nexperiment { variant \"a\" { } variant \"b\" { hunters.count = 2 gatherers.count = 2 } test paired \"a\" > \"b\" by 15% }";
        let out = fmt(text);
        assert!(
            out.contains("    strategy random-walk {\n      flight 20\n    }\n"),
            "{out}"
        );
        assert!(out.contains("  variant \"a\" {}\n"), "{out}");
        assert!(
            out.contains(
                "  variant \"b\" {\n    hunters.count = 2\n    gatherers.count = 2\n  }\n"
            ),
            "{out}"
        );
        assert!(
            out.contains("  test paired \"a\" > \"b\" by 15%\n"),
            "{out}"
        );
    }

    #[test]
    fn a_comment_inside_a_statement_ends_its_line() {
        let text = "scenario \"s\" { map { size 20 x 20 } hunters { count 2 start (1, 1) # first\n (2, 2) } gatherers { count 1 } }";
        let out = fmt(text);
        assert!(
            out.contains("    start (1, 1) # first\n        (2, 2)\n"),
            "{out}"
        );
        assert_eq!(fmt(&out), out);
    }

    #[test]
    fn formatting_twice_is_formatting_once() {
        for text in [
            "scenario \"s\" { map { size 20 x 20 } hunters { count 1 } gatherers { count 1 } }",
            "\n\n# a\n\n\n# b\nscenario \"s\" {\r\n\r\n map { size 20 x 20 } # m\n\n\n hunters { count 1 }\n\n gatherers { count 1 } # g\n\n\n}\n\n\n# z\n\n",
            "scenario \"s\" # name\n{ map { size 20 x 20 } hunters # h\n { count 1 } gatherers { count 1 } }",
        ] {
            let once = fmt(text);
            assert_eq!(fmt(&once), once, "{text:?}");
        }
    }

    #[test]
    fn a_file_with_errors_is_refused_with_checks_diagnostics() {
        let text = "scenario \"s\" { map { size 20 x 20 } hunters { count 1 speed -1 } gatherers { count 1 } }";
        let source = SourceFile::new("t.hgs", text);
        let err = format_source(&source, Path::new(".")).unwrap_err();
        let checked = check_source(Arc::clone(&source), Path::new("."));
        assert_eq!(err, checked.diagnostics);
        let err = format_source(&SourceFile::new("t.hgs", "scenario {"), Path::new("."));
        assert!(err.unwrap_err().iter().any(|d| d.code == "hgs::syntax"));
    }
}
