//! The pest binding of `grammar/hgs.pest`: turns text into the spanned tree of
//! [`super::ast`] and makes the syntax diagnostics (LANGUAGE L3.2 "syntax").
//!
//! Recovery: the grammar's bodies are tolerant, so the parse of a file never fails; each
//! statement it could not read is a `junk` node. For each one this module re-parses that body
//! strictly, starting at the statement before the junk (so that pest knows the context, e.g.
//! that a setting's values were being read), and turns pest's furthest failure into a
//! diagnostic in the user's words: "expected a number, a point or `}`". A file with three
//! broken lines therefore gets three diagnostics.
//!
//! This file binds the grammar and builds the tree; `recovery.rs` turns what did not parse
//! into diagnostics, with their wording.

use std::sync::Arc;

use pest::error::InputLocation;
use pest::iterators::Pair;
use pest::Parser as _;

mod recovery;

use super::ast::*;
use crate::diagnostic::{Diagnostic, Location, SourceFile, Span};
pub(crate) use recovery::units_diagnostic;
use recovery::*;

#[derive(pest_derive::Parser)]
#[grammar = "grammar/hgs.pest"]
pub(crate) struct HgsParser;

/// At most this many syntax errors are reported one by one; the rest are counted in a last
/// diagnostic (a binary file would otherwise give one per line).
pub const MAX_SYNTAX_DIAGNOSTICS: usize = 50;

/// Which body a statement is in: selects the strict rule to re-parse with and the help line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Context {
    File,
    Scenario,
    Tasks,
    Knowledge,
    Team,
    Strategy,
    Map,
    Experiment,
    Variant,
}

impl Context {
    fn strict_rule(self) -> Rule {
        match self {
            Context::File => Rule::file_strict,
            Context::Scenario => Rule::scenario_body_strict,
            Context::Tasks | Context::Knowledge | Context::Strategy => Rule::settings_body_strict,
            Context::Team => Rule::team_body_strict,
            Context::Map => Rule::map_body_strict,
            Context::Experiment => Rule::experiment_body_strict,
            Context::Variant => Rule::variant_body_strict,
        }
    }

    /// What may be written here, for the help line of a syntax error.
    fn help(self) -> &'static str {
        match self {
            Context::File => {
                "a file holds one `scenario \"name\" { … }` block and at most one `experiment { … }` block"
            }
            Context::Scenario => {
                "a scenario holds the settings `seed`, `horizon` and `runs` and the blocks `map`, `tasks`, `knowledge`, `hunters`, `gatherers` and `generalists`"
            }
            Context::Tasks => "the `tasks` block holds `count N` and `respawn [on|off]`",
            Context::Knowledge => {
                "the `knowledge` block holds `decay D` and `distance path|euclidean`"
            }
            Context::Team => {
                "a team block holds settings such as `count 4`, `start border`, `margins 10 .. 110` or `strategy eg`"
            }
            Context::Strategy => {
                "a strategy's block holds its settings, e.g. `flight 20` or `incomes 140 140 140`"
            }
            Context::Map => {
                "the map block holds `size W x H`, `moves 4|8`, `wall A to B [width N]`, `block A to B`, `room A to B door P …`, `free A to B`, `scatter N blocks size a .. b`, `file \"path\"` and `ascii \"\"\"…\"\"\"`"
            }
            Context::Experiment => {
                "an experiment holds `runs N`, `alpha A`, `vary PATH over …`, `variant \"name\" { … }`, `test paired \"a\" > \"b\" [by D]` and `plot MEASURE`"
            }
            Context::Variant => {
                "a variant holds assignments `PATH = VALUE`, e.g. `hunters.strategy = nearest`"
            }
        }
    }

    /// The block whose settings are read here, for [`super::lower::setting_shape`].
    fn block(self) -> &'static str {
        match self {
            Context::File => "file",
            Context::Scenario => "scenario",
            Context::Tasks => "tasks",
            Context::Knowledge => "knowledge",
            Context::Team => "team",
            Context::Strategy => "strategy",
            Context::Map => "map",
            Context::Experiment => "experiment",
            Context::Variant => "variant",
        }
    }
}

fn span_of(p: &Pair<'_, Rule>) -> Span {
    let s = p.as_span();
    Span::new(s.start(), s.end())
}

fn is_word_char(c: char) -> bool {
    c.is_alphanumeric() || c == '_' || c == '-'
}

/// A setting just before a syntax error, to say what it still takes.
#[derive(Debug, Clone)]
struct PrevSetting {
    name: String,
    values: usize,
}

/// Builds the tree and the syntax diagnostics of one source.
struct Builder<'s> {
    source: &'s Arc<SourceFile>,
    text: &'s str,
    diags: Vec<Diagnostic>,
    syntax_errors: usize,
    /// Unclosed blocks, reported at the end unless a broken statement already ran to the end
    /// of the file (an unterminated `"""` swallows the closing braces with it).
    unclosed: Vec<(String, Span)>,
    junk_ran_to_end: bool,
    /// An unterminated string ran over a `}` on its line: the block it closed looks open.
    string_swallowed_brace: std::cell::Cell<bool>,
    broken_settings: std::collections::HashSet<usize>,
}

/// Parses a whole file. Never fails: problems are diagnostics, the tree keeps what was read.
pub(crate) fn parse_file(source: &Arc<SourceFile>) -> (File, Vec<Diagnostic>) {
    let text: &str = &source.text;
    let mut b = Builder {
        source,
        text,
        diags: Vec::new(),
        syntax_errors: 0,
        unclosed: Vec::new(),
        junk_ran_to_end: false,
        string_swallowed_brace: Default::default(),
        broken_settings: Default::default(),
    };
    let file = match HgsParser::parse(Rule::file, text) {
        Ok(mut pairs) => {
            let root = pairs.next().expect("the file rule yields one pair");
            b.file(root)
        }
        Err(e) => {
            // The tolerant grammar always matches; only pest's own limits can stop it.
            let pos = match e.location {
                InputLocation::Pos(p) => p,
                InputLocation::Span((s, _)) => s,
            };
            b.diags.push(
                Diagnostic::error(
                    "hgs::syntax",
                    format!("this file cannot be read: {}", e.variant.message()),
                )
                .at(
                    Location::new(source, Span::new(pos, pos)),
                    "reading stopped here",
                )
                .with_help("simplify the file; see docs/language.md for the limits"),
            );
            File::default()
        }
    };
    let explained_misplaced = b.missing_close_before_block(&file);
    b.finish();
    let file = File {
        broken_settings: std::mem::take(&mut b.broken_settings),
        explained_misplaced,
        ..file
    };
    (file, b.diags)
}

/// Parses one or more values (the `VALUE` of `--set PATH=VALUE`) in `span` of `source`.
pub(crate) fn parse_values(
    source: &Arc<SourceFile>,
    span: Span,
) -> Result<Vec<ValueLit>, Diagnostic> {
    let text = &source.text[span.start..span.end];
    let mut b = Builder {
        source,
        text: &source.text,
        diags: Vec::new(),
        syntax_errors: 0,
        unclosed: Vec::new(),
        junk_ran_to_end: false,
        string_swallowed_brace: Default::default(),
        broken_settings: Default::default(),
    };
    match HgsParser::parse(Rule::value_text, text) {
        Ok(mut pairs) => {
            let root = pairs.next().expect("value_text yields one pair");
            Ok(root
                .into_inner()
                .filter(|p| p.as_rule() == Rule::value)
                .map(|p| b.value_lit(p, span.start))
                .collect())
        }
        Err(e) => {
            let pos = span.start
                + match e.location {
                    InputLocation::Pos(p) => p,
                    InputLocation::Span((s, _)) => s,
                };
            let positives = match &e.variant {
                pest::error::ErrorVariant::ParsingError { positives, .. } => positives.clone(),
                _ => Vec::new(),
            };
            let found_end = pos >= span.end;
            let (found, fspan) = if found_end {
                (
                    "the end of the value".to_string(),
                    Span::new(span.end, span.end),
                )
            } else {
                found_token(&source.text[..span.end], pos)
            };
            let mut words: Vec<String> = Vec::new();
            for r in &positives {
                if let Some(w) = rule_words(*r) {
                    let w = if *r == Rule::EOI {
                        "the end of the value"
                    } else {
                        w
                    };
                    if !words.iter().any(|x| x == w) {
                        words.push(w.to_string());
                    }
                }
            }
            if words.is_empty() {
                words.push("a value".into());
            }
            let help = token_help(&positives).unwrap_or(
                "write the value as in a `.hgs` file, e.g. `0.6`, `10..110`, `(1,1)`, `nearest` or `[0, 0.5, 1]`",
            );
            Err(Diagnostic::error(
                "hgs::syntax",
                format!("expected {}, found {found}", join_or(&words)),
            )
            .at(
                Location::new(source, fspan),
                format!("expected {}", join_or(&words)),
            )
            .with_help(help))
        }
    }
}

impl<'s> Builder<'s> {
    fn loc(&self, span: Span) -> Location {
        Location::new(self.source, span)
    }

    /// Processes a tolerant body: every child is a statement (given to `stmt`) or junk. A block
    /// without a body (its `{` missing) has no statements.
    fn body<T>(
        &mut self,
        body: Option<Pair<'s, Rule>>,
        ctx: Context,
        body_start: usize,
        mut stmt: impl FnMut(&mut Self, Pair<'s, Rule>) -> T,
        junk: impl Fn(Span) -> T,
    ) -> Vec<T> {
        let mut out = Vec::new();
        let Some(body) = body else {
            return out;
        };
        let mut reparse_from = Some(body_start);
        let mut prev_setting: Option<PrevSetting> = None;
        let mut prev_span: Option<Span> = None;
        for child in body.into_inner() {
            let span = span_of(&child);
            match child.as_rule() {
                Rule::junk | Rule::top_junk => {
                    let from = reparse_from.unwrap_or(span.start);
                    if let (Some(_), Some(prev)) = (&prev_setting, prev_span) {
                        if !self.text[prev.end..span.start].contains('\n') {
                            self.broken_settings.insert(prev.start);
                        }
                    }
                    prev_span = None;
                    self.junk_diagnostic(ctx, from, span, prev_setting.take());
                    out.push(junk(span));
                    reparse_from = None;
                }
                Rule::EOI => {}
                _ => {
                    prev_setting = setting_of(&child);
                    prev_span = Some(span);
                    reparse_from = Some(span.start);
                    out.push(stmt(self, child));
                }
            }
        }
        out
    }

    fn file(&mut self, root: Pair<'s, Rule>) -> File {
        let mut items = Vec::new();
        let mut reparse_from = Some(0);
        for child in root.into_inner() {
            let span = span_of(&child);
            match child.as_rule() {
                Rule::item => {
                    reparse_from = Some(span.start);
                    let inner = child.into_inner().next().expect("an item has one child");
                    items.push(match inner.as_rule() {
                        Rule::scenario => TopItem::Scenario(self.scenario(inner)),
                        Rule::experiment => TopItem::Experiment(self.experiment(inner)),
                        _ => TopItem::Misplaced(self.misplaced(inner)),
                    });
                }
                Rule::stray_close => {
                    reparse_from = None;
                    self.syntax_error(
                        Diagnostic::error("hgs::syntax", "unexpected `}`: no block is open here")
                            .at(self.loc(span), "nothing to close")
                            .with_help(
                                "remove it, or look for a `}` too many in the block before it",
                            ),
                    );
                    items.push(TopItem::Junk(span));
                }
                Rule::top_junk => {
                    let from = reparse_from.unwrap_or(span.start);
                    self.junk_diagnostic(Context::File, from, span, None);
                    reparse_from = None;
                    items.push(TopItem::Junk(span));
                }
                _ => {}
            }
        }
        File {
            items,
            broken_settings: Default::default(),
            explained_misplaced: Default::default(),
        }
    }

    /// Reads `keyword … { body close` into a frame; the body pair is returned for the caller.
    fn frame(
        &mut self,
        pair: &Pair<'s, Rule>,
        what: &str,
    ) -> (Frame, Option<BlockName>, Option<Pair<'s, Rule>>) {
        let span = span_of(pair);
        let mut keyword = None;
        let mut name = None;
        let mut open = Span::new(span.start, span.start);
        let mut close = Close::Missing;
        let mut body = None;
        for c in pair.clone().into_inner() {
            match c.as_rule() {
                Rule::kw_scenario
                | Rule::kw_experiment
                | Rule::kw_map
                | Rule::team_kw
                | Rule::settings_block_kw
                | Rule::kw_variant => {
                    keyword = Some(Spanned::new(c.as_str().to_string(), span_of(&c)))
                }
                Rule::block_name => name = Some(self.block_name(c)),
                // Read by `scenario`.
                Rule::extends => {}
                Rule::lbrace => open = span_of(&c),
                Rule::close => {
                    let inner = c.into_inner().next();
                    match inner {
                        Some(p) if p.as_rule() == Rule::rbrace => close = Close::Brace(span_of(&p)),
                        _ => {
                            let label = match &keyword {
                                Some(k) => format!("`{}`", k.node),
                                None => what.to_string(),
                            };
                            self.unclosed.push((label, open));
                        }
                    }
                }
                _ => body = Some(c),
            }
        }
        let keyword = keyword
            .unwrap_or_else(|| Spanned::new(what.to_string(), Span::new(span.start, span.start)));
        (
            Frame {
                keyword,
                open,
                close,
                span,
            },
            name,
            body,
        )
    }

    fn block_name(&mut self, pair: Pair<'s, Rule>) -> BlockName {
        let inner = pair
            .into_inner()
            .next()
            .expect("a block name has one child");
        match inner.as_rule() {
            Rule::string => {
                let span = span_of(&inner);
                BlockName::Str(Spanned::new(unescape(inner.as_str()), span))
            }
            _ => {
                let s = span_of(&inner);
                let trimmed = inner.as_str().trim_end();
                BlockName::Bad(Span::new(s.start, s.start + trimmed.len()))
            }
        }
    }

    fn scenario(&mut self, pair: Pair<'s, Rule>) -> ScenarioBlock {
        let (frame, name, body) = self.frame(&pair, "scenario");
        let extends = pair
            .clone()
            .into_inner()
            .find(|c| c.as_rule() == Rule::extends)
            .map(|e| {
                let span = span_of(&e);
                let mut parts = e.into_inner();
                let keyword = parts.next().map_or(span, |k| span_of(&k));
                let path = parts.next().map(|p| self.block_name(p));
                let end = match &path {
                    Some(BlockName::Str(s)) => s.span.end,
                    Some(BlockName::Bad(s)) => s.end,
                    None => keyword.end,
                };
                Extends {
                    keyword,
                    path,
                    span: Span::new(keyword.start, end),
                }
            });
        let stmts = self.body(
            body,
            Context::Scenario,
            frame.open.end,
            |b, p| {
                let inner = p.into_inner().next().expect("a statement has one child");
                match inner.as_rule() {
                    Rule::map_block => ScenarioStmt::Map(b.map_block(inner)),
                    Rule::settings_block => ScenarioStmt::Settings(b.settings_block(inner)),
                    Rule::team_block => ScenarioStmt::Team(b.team_block(inner)),
                    Rule::misplaced_block => ScenarioStmt::Misplaced(b.misplaced(inner)),
                    _ => ScenarioStmt::Setting(b.setting(inner)),
                }
            },
            ScenarioStmt::Junk,
        );
        ScenarioBlock {
            frame,
            name,
            extends,
            stmts,
        }
    }

    fn settings_block(&mut self, pair: Pair<'s, Rule>) -> SettingsBlock {
        let (frame, _, body) = self.frame(&pair, "settings");
        let ctx = match frame.keyword.node.as_str() {
            "tasks" => Context::Tasks,
            _ => Context::Knowledge,
        };
        let stmts = self.settings_body(body, ctx, frame.open.end);
        SettingsBlock { frame, stmts }
    }

    fn settings_body(
        &mut self,
        body: Option<Pair<'s, Rule>>,
        ctx: Context,
        start: usize,
    ) -> Vec<SettingsStmt> {
        self.body(
            body,
            ctx,
            start,
            |b, p| {
                let inner = p.into_inner().next().expect("a statement has one child");
                match inner.as_rule() {
                    Rule::misplaced_block => SettingsStmt::Misplaced(b.misplaced(inner)),
                    _ => SettingsStmt::Setting(b.setting(inner)),
                }
            },
            SettingsStmt::Junk,
        )
    }

    fn team_block(&mut self, pair: Pair<'s, Rule>) -> TeamBlock {
        let (frame, _, body) = self.frame(&pair, "team");
        let stmts = self.body(
            body,
            Context::Team,
            frame.open.end,
            |b, p| {
                let inner = p.into_inner().next().expect("a statement has one child");
                match inner.as_rule() {
                    Rule::strategy => TeamStmt::Strategy(b.strategy(inner)),
                    Rule::misplaced_block => TeamStmt::Misplaced(b.misplaced(inner)),
                    _ => TeamStmt::Setting(b.setting(inner)),
                }
            },
            TeamStmt::Junk,
        );
        TeamBlock { frame, stmts }
    }

    fn strategy(&mut self, pair: Pair<'s, Rule>) -> StrategyStmt {
        let span = span_of(&pair);
        let mut keyword = Span::new(span.start, span.start);
        let mut name = Spanned::new(String::new(), span);
        let mut open = None;
        let mut close = Close::Missing;
        let mut body = None;
        for c in pair.into_inner() {
            match c.as_rule() {
                Rule::kw_strategy => keyword = span_of(&c),
                Rule::strategy_name => name = Spanned::new(c.as_str().to_string(), span_of(&c)),
                Rule::lbrace => open = Some(span_of(&c)),
                Rule::settings_body => body = Some(c),
                Rule::close => match c.into_inner().next() {
                    Some(p) if p.as_rule() == Rule::rbrace => close = Close::Brace(span_of(&p)),
                    _ => self
                        .unclosed
                        .push((format!("`strategy {}`", name.node), open.unwrap_or(span))),
                },
                _ => {}
            }
        }
        let settings = match (open, body) {
            (Some(open), Some(body)) => {
                let stmts = self.settings_body(Some(body), Context::Strategy, open.end);
                Some(SettingsBlock {
                    frame: Frame {
                        keyword: name.clone(),
                        open,
                        close,
                        span: Span::new(open.start, span.end),
                    },
                    stmts,
                })
            }
            _ => None,
        };
        StrategyStmt {
            keyword,
            name,
            settings,
            span,
        }
    }

    fn map_block(&mut self, pair: Pair<'s, Rule>) -> MapBlock {
        let (frame, _, body) = self.frame(&pair, "map");
        let stmts = self.body(
            body,
            Context::Map,
            frame.open.end,
            |b, p| {
                let inner = p.into_inner().next().expect("a statement has one child");
                b.map_stmt(inner)
            },
            MapStmt::Junk,
        );
        MapBlock { frame, stmts }
    }

    fn map_stmt(&mut self, pair: Pair<'s, Rule>) -> MapStmt {
        let span = span_of(&pair);
        let rule = pair.as_rule();
        if rule == Rule::misplaced_block {
            return MapStmt::Misplaced(self.misplaced(pair));
        }
        if rule == Rule::setting {
            return MapStmt::Setting(self.setting(pair));
        }
        let mut points = Vec::new();
        let mut numbers = Vec::new();
        let mut doors = Vec::new();
        let mut string = None;
        let mut triple = None;
        for c in pair.into_inner() {
            match c.as_rule() {
                Rule::point => points.push(self.point(c, 0)),
                Rule::number => numbers.push(number_lit(&c, 0)),
                Rule::range => {
                    for n in c.into_inner().filter(|n| n.as_rule() == Rule::number) {
                        numbers.push(number_lit(&n, 0));
                    }
                }
                Rule::door => {
                    for p in c.into_inner().filter(|p| p.as_rule() == Rule::point) {
                        doors.push(self.point(p, 0));
                    }
                }
                Rule::string => string = Some(Spanned::new(unescape(c.as_str()), span_of(&c))),
                Rule::triple => {
                    let inner = c.into_inner().next().expect("a triple string has its text");
                    triple = Some(Spanned::new(inner.as_str().to_string(), span_of(&inner)));
                }
                _ => {}
            }
        }
        let mut points = points.into_iter();
        let mut numbers = numbers.into_iter();
        let mut pt = || points.next().expect("the grammar gives the points");
        let mut num = || numbers.next().expect("the grammar gives the numbers");
        match rule {
            Rule::size_decl => MapStmt::Size {
                width: num(),
                height: num(),
                span,
            },
            Rule::wall => MapStmt::Wall {
                from: pt(),
                to: pt(),
                width: numbers.next(),
                span,
            },
            Rule::block_op => MapStmt::Block {
                from: pt(),
                to: pt(),
                span,
            },
            Rule::room => MapStmt::Room {
                from: pt(),
                to: pt(),
                doors,
                span,
            },
            Rule::free_op => MapStmt::Free {
                from: pt(),
                to: pt(),
                span,
            },
            Rule::scatter => MapStmt::Scatter {
                count: num(),
                min: num(),
                max: num(),
                span,
            },
            Rule::file_op => MapStmt::File {
                path: string.expect("the grammar gives the path"),
                span,
            },
            _ => MapStmt::Ascii {
                text: triple.expect("the grammar gives the rows"),
                span,
            },
        }
    }

    fn experiment(&mut self, pair: Pair<'s, Rule>) -> ExperimentBlock {
        let (frame, name, body) = self.frame(&pair, "experiment");
        let stmts = self.body(
            body,
            Context::Experiment,
            frame.open.end,
            |b, p| {
                let inner = p.into_inner().next().expect("a statement has one child");
                b.experiment_stmt(inner)
            },
            ExperimentStmt::Junk,
        );
        ExperimentBlock { frame, name, stmts }
    }

    fn experiment_stmt(&mut self, pair: Pair<'s, Rule>) -> ExperimentStmt {
        let span = span_of(&pair);
        match pair.as_rule() {
            Rule::vary => {
                let mut path = Spanned::new(String::new(), span);
                let mut list = None;
                let mut numbers = Vec::new();
                for c in pair.into_inner() {
                    match c.as_rule() {
                        Rule::path => path = Spanned::new(c.as_str().to_string(), span_of(&c)),
                        Rule::list => {
                            let lspan = span_of(&c);
                            list = Some((self.list_items(c, 0), lspan));
                        }
                        Rule::range => {
                            for n in c.into_inner().filter(|n| n.as_rule() == Rule::number) {
                                numbers.push(number_lit(&n, 0));
                            }
                        }
                        Rule::number => numbers.push(number_lit(&c, 0)),
                        _ => {}
                    }
                }
                let over = match list {
                    Some((items, lspan)) => VaryOver::List(items, lspan),
                    None => {
                        let mut n = numbers.into_iter();
                        VaryOver::Range {
                            from: n.next().expect("a range has two ends"),
                            to: n.next().expect("a range has two ends"),
                            step: n.next().expect("a step"),
                        }
                    }
                };
                ExperimentStmt::Vary(VaryStmt { path, over, span })
            }
            Rule::variant => {
                let (frame, name, body) = self.frame(&pair, "variant");
                let sets = self.body(
                    body,
                    Context::Variant,
                    frame.open.end,
                    |b, p| {
                        let aspan = span_of(&p);
                        let mut path = Spanned::new(String::new(), aspan);
                        let mut values = Vec::new();
                        for c in p.into_inner() {
                            match c.as_rule() {
                                Rule::path => {
                                    path = Spanned::new(c.as_str().to_string(), span_of(&c))
                                }
                                Rule::assigned => {
                                    values = c
                                        .into_inner()
                                        .filter(|v| v.as_rule() == Rule::value)
                                        .map(|v| b.value_lit(v, 0))
                                        .collect()
                                }
                                _ => {}
                            }
                        }
                        VariantStmt::Assign {
                            path,
                            values,
                            span: aspan,
                        }
                    },
                    VariantStmt::Junk,
                );
                ExperimentStmt::Variant(VariantBlock { frame, name, sets })
            }
            Rule::test => {
                let mut strings = Vec::new();
                let mut comparison = Spanned::new(String::new(), span);
                let mut by = None;
                let mut measure = None;
                for c in pair.into_inner() {
                    match c.as_rule() {
                        Rule::string => {
                            strings.push(Spanned::new(unescape(c.as_str()), span_of(&c)))
                        }
                        Rule::comparison => {
                            comparison = Spanned::new(c.as_str().to_string(), span_of(&c))
                        }
                        Rule::number => {
                            let n = number_lit(&c, 0);
                            by = Some(ValueLit {
                                span: n.span,
                                kind: ValueKind::Number(n),
                            })
                        }
                        Rule::percent => by = Some(percent_lit(&c, 0)),
                        Rule::word => {
                            measure = Some(Spanned::new(c.as_str().to_string(), span_of(&c)))
                        }
                        _ => {}
                    }
                }
                let mut s = strings.into_iter();
                ExperimentStmt::Test(TestStmt {
                    a: s.next().expect("a test names two variants"),
                    comparison,
                    b: s.next().expect("a test names two variants"),
                    by,
                    measure,
                    span,
                })
            }
            Rule::plot => {
                let word = pair
                    .into_inner()
                    .find(|c| c.as_rule() == Rule::word)
                    .map(|c| Spanned::new(c.as_str().to_string(), span_of(&c)))
                    .expect("plot names a measure");
                ExperimentStmt::Plot {
                    measure: word,
                    span,
                }
            }
            Rule::misplaced_block => ExperimentStmt::Misplaced(self.misplaced(pair)),
            _ => ExperimentStmt::Setting(self.setting(pair)),
        }
    }

    fn misplaced(&mut self, pair: Pair<'s, Rule>) -> Misplaced {
        let span = span_of(&pair);
        let text = pair.as_str();
        let name_len = text.find(|c: char| !is_word_char(c)).unwrap_or(text.len());
        let closed = pair
            .into_inner()
            .find(|c| c.as_rule() == Rule::close)
            .and_then(|c| c.into_inner().next())
            .is_some_and(|c| c.as_rule() == Rule::rbrace);
        Misplaced {
            name: Spanned::new(
                text[..name_len].to_string(),
                Span::new(span.start, span.start + name_len),
            ),
            span,
            closed,
        }
    }

    fn setting(&mut self, pair: Pair<'s, Rule>) -> Setting {
        let span = span_of(&pair);
        let mut name = Spanned::new(String::new(), span);
        let mut values = Vec::new();
        for c in pair.into_inner() {
            match c.as_rule() {
                Rule::setting_name => name = Spanned::new(c.as_str().to_string(), span_of(&c)),
                Rule::value => values.push(self.value_lit(c, 0)),
                _ => {}
            }
        }
        Setting { name, values, span }
    }

    /// A `value` pair; `offset` is added to spans (for text parsed out of place).
    fn value_lit(&mut self, pair: Pair<'s, Rule>, offset: usize) -> ValueLit {
        let inner = pair.into_inner().next().expect("a value has one child");
        self.value_inner(inner, offset)
    }

    fn value_inner(&mut self, inner: Pair<'s, Rule>, offset: usize) -> ValueLit {
        let s = span_of(&inner);
        let span = Span::new(s.start + offset, s.end + offset);
        let kind = match inner.as_rule() {
            Rule::number => ValueKind::Number(number_lit(&inner, offset)),
            Rule::percent => return percent_lit(&inner, offset),
            Rule::string => ValueKind::Str(unescape(inner.as_str())),
            Rule::point => ValueKind::Point(self.point(inner, offset)),
            Rule::range => {
                let mut n = inner.into_inner().filter(|n| n.as_rule() == Rule::number);
                let a = number_lit(&n.next().expect("a range has two ends"), offset);
                let b = number_lit(&n.next().expect("a range has two ends"), offset);
                ValueKind::Range(a, b)
            }
            Rule::list => ValueKind::List(self.list_items(inner, offset)),
            _ => ValueKind::Word(inner.as_str().to_string()),
        };
        ValueLit { kind, span }
    }

    fn list_items(&mut self, list: Pair<'s, Rule>, offset: usize) -> Vec<ValueLit> {
        list.into_inner()
            .filter(|c| c.as_rule() == Rule::list_item)
            .map(|c| {
                let inner = c.into_inner().next().expect("a list item has one child");
                self.value_inner(inner, offset)
            })
            .collect()
    }

    fn point(&mut self, pair: Pair<'s, Rule>, offset: usize) -> PointLit {
        let s = span_of(&pair);
        let mut n = pair.into_inner().filter(|c| c.as_rule() == Rule::number);
        let x = number_lit(&n.next().expect("a point has x"), offset);
        let y = number_lit(&n.next().expect("a point has y"), offset);
        PointLit {
            x,
            y,
            span: Span::new(s.start + offset, s.end + offset),
        }
    }
}

/// The setting a statement pair is (for the "what it still takes" refinement), if it is one.
fn setting_of(stmt: &Pair<'_, Rule>) -> Option<PrevSetting> {
    let inner = stmt.clone().into_inner().next()?;
    if inner.as_rule() != Rule::setting {
        return None;
    }
    let mut name = None;
    let mut values = 0;
    for c in inner.into_inner() {
        match c.as_rule() {
            Rule::setting_name => name = Some(c.as_str().to_string()),
            Rule::value => values += 1,
            _ => {}
        }
    }
    Some(PrevSetting {
        name: name?,
        values,
    })
}

fn number_lit(pair: &Pair<'_, Rule>, offset: usize) -> NumberLit {
    let text = pair.as_str();
    let s = span_of(pair);
    // The grammar only lets through what Rust's float syntax accepts; huge literals become
    // infinite and are reported by lowering.
    let value = text.parse::<f64>().unwrap_or(f64::INFINITY);
    let decimals = if text.contains(['e', 'E']) {
        None
    } else {
        Some(text.split_once('.').map_or(0, |(_, f)| f.len() as u32))
    };
    NumberLit {
        value,
        span: Span::new(s.start + offset, s.end + offset),
        decimals,
    }
}

fn percent_lit(pair: &Pair<'_, Rule>, offset: usize) -> ValueLit {
    let s = span_of(pair);
    let text = pair.as_str();
    let digits = &text[..text.len() - 1];
    let value = digits.parse::<f64>().unwrap_or(f64::INFINITY);
    let decimals = if digits.contains(['e', 'E']) {
        None
    } else {
        Some(digits.split_once('.').map_or(0, |(_, f)| f.len() as u32))
    };
    ValueLit {
        kind: ValueKind::Percent(NumberLit {
            value,
            span: Span::new(s.start + offset, s.end - 1 + offset),
            decimals,
        }),
        span: Span::new(s.start + offset, s.end + offset),
    }
}

/// The text of a string literal (with its quotes), escapes resolved (LANGUAGE L1).
fn unescape(quoted: &str) -> String {
    let inner = &quoted[1..quoted.len() - 1];
    let mut out = String::with_capacity(inner.len());
    let mut chars = inner.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            if let Some(e) = chars.next() {
                out.push(e);
            }
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> (File, Vec<Diagnostic>) {
        parse_file(&SourceFile::new("t.hgs", text))
    }

    #[test]
    fn smallest_file_parses_without_diagnostics() {
        let (file, diags) = parse(
            "scenario \"s\" { map { size 20 x 20 } hunters { count 1 } gatherers { count 1 } }",
        );
        assert!(diags.is_empty(), "{diags:?}");
        assert_eq!(file.items.len(), 1);
    }

    #[test]
    fn settings_on_one_line_split_at_keywords() {
        let (file, diags) =
            parse("scenario \"s\" { hunters { count 4 start (1, 1) speed 1 strategy eg } }");
        assert!(diags.is_empty(), "{diags:?}");
        let TopItem::Scenario(s) = &file.items[0] else {
            panic!()
        };
        let ScenarioStmt::Team(t) = &s.stmts[0] else {
            panic!()
        };
        assert_eq!(t.stmts.len(), 4);
    }

    #[test]
    fn three_broken_lines_give_three_diagnostics() {
        let (_, diags) = parse(
            "scenario \"s\" {\n  seed $\n  hunters {\n    start (1 2)\n    count 4\n    margins 1 ..\n  }\n}\n",
        );
        assert_eq!(diags.len(), 3, "{diags:#?}");
        let lines: Vec<usize> = diags.iter().map(|d| d.position().unwrap().1).collect();
        assert_eq!(lines, [2, 4, 6]);
        assert!(
            diags[1].message.contains("expected `,`"),
            "{}",
            diags[1].message
        );
    }

    #[test]
    fn expected_lists_use_the_users_words() {
        let (_, diags) = parse("scenario \"s\" {\n  hunters {\n    sensor $\n  }\n}\n");
        assert_eq!(diags.len(), 1, "{diags:#?}");
        assert_eq!(
            diags[0].message,
            "expected a number, a setting or `}`, found `$`"
        );
    }

    #[test]
    fn deep_braces_and_long_lines_do_not_overflow() {
        let deep = format!("scenario \"s\" {{ {} }}", "{".repeat(100_000));
        let (_, diags) = parse(&deep);
        assert!(!diags.is_empty());
        let long = format!("scenario \"s\" {{ seed {} }}", "9".repeat(200_000));
        let (_, diags) = parse(&long);
        assert!(
            diags.is_empty(),
            "a long number is a value; lowering judges it"
        );
    }
}
