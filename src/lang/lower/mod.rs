//! Lowering: the syntax tree of [`super::ast`] into a [`Scenario`], collecting every problem
//! (LANGUAGE L3.2) instead of stopping at the first.
//!
//! This file owns the file, scenario, `tasks`, `knowledge` and team blocks and what every
//! block shares: which settings exist (read from [`crate::model::settings`]; unknown ones get
//! a "did you mean"), repeated settings (pointing at the first), literals turned into values
//! (points are whole numbers within i64, numbers are finite), and each value handed to
//! [`crate::model::set::apply`] for its kind and range. The map block is lowered in `map.rs`
//! (with map files and inline maps), the experiment block in `experiment.rs`. Then, unless the file
//! had syntax errors (whose recovery could make the rest look wrong), it runs the
//! cross-setting checks of [`crate::model::validate`] and [`crate::model::sweep`].

use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Arc;

mod experiment;
mod extends;
mod map;

pub use extends::MAX_EXTENDS_DEPTH;

use super::ast::*;
use crate::diagnostic::{Diagnostic, Location, SourceFile, Span};
use crate::model::grid;
use crate::model::param::{closest, format_number, unalias};
use crate::model::set;
use crate::model::settings::{self, Block};
use crate::model::{self, ParamPath, Point, Role, Scenario, Subject, TeamParam, TeamSpec, Value};

/// Largest map file `file "…"` may load (a MovingAI map of `MAX_CELLS` cells fits).
pub const MAX_MAP_FILE_BYTES: u64 = 20 << 20;

/// What settings take, for syntax messages ("expected a number"): the most values a setting
/// of `block` named `name` takes and their kind in the user's words (from the registry).
pub(crate) fn setting_shape(block: &str, name: &str) -> Option<(usize, &'static str)> {
    settings::lookup_word(block, name).and_then(|s| s.kind.shape())
}

/// Which blocks a setting name belongs to, for "unknown setting" help.
fn home_of(name: &str) -> Option<String> {
    if unalias(name) == "size" {
        // A statement of the map block, not a setting.
        return Some("the `map` block".to_string());
    }
    let homes = settings::homes(unalias(name));
    let plain: Vec<&str> = homes
        .iter()
        .filter(|b| !matches!(b, Block::Team | Block::Strategy(_)))
        .map(|b| b.word())
        .collect();
    let mut parts = Vec::new();
    match plain.as_slice() {
        [] => {}
        [one] => parts.push(format!("the `{one}` block")),
        [init @ .., last] => parts.push(format!(
            "the {} or `{last}` block",
            init.iter()
                .map(|b| format!("`{b}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    }
    if homes.contains(&Block::Team) {
        parts.push(if parts.is_empty() {
            Block::Team.describe()
        } else {
            "a team block".to_string()
        });
    }
    parts.extend(
        homes
            .iter()
            .filter(|b| matches!(b, Block::Strategy(_)))
            .map(|b| b.describe()),
    );
    (!parts.is_empty()).then(|| parts.join(" or "))
}

/// The names of the settings written in `block` (for a team block, of any team: a setting of
/// another team gets its own message from [`set::apply`]).
fn names_in(block: Block) -> Vec<&'static str> {
    settings::in_block(block, None).map(|s| s.name).collect()
}

/// The result of lowering: the scenario (when nothing is wrong) and every diagnostic.
pub(crate) fn lower(
    file: &File,
    source: &Arc<SourceFile>,
    base_dir: &Path,
    syntax_ok: bool,
    own_path: Option<&Path>,
) -> (Option<Scenario>, Vec<Diagnostic>) {
    // The file itself heads the chain of bases, so that extending it again is a cycle.
    let chain = own_path
        .and_then(|p| std::fs::canonicalize(p).ok())
        .into_iter()
        .collect();
    let mut l = Lowerer::new(source, base_dir, syntax_ok, file, chain);
    let present = l.file(file);
    if !present {
        return (None, l.diags);
    }
    // Cross-setting checks only on a file whose structure was read as written: after a
    // syntax error or a skipped block they would report what recovery left out.
    if syntax_ok && l.structure_ok {
        l.reconcile_shared();
        let mut cross = if l.map_broken {
            model::validate::check(&l.s, None)
        } else {
            model::validate::finish(&mut l.s)
        };
        if !l.experiment_broken {
            cross.extend(model::sweep::check_experiment_structure(&l.s));
            // Variants and sweep points are judged against a valid base scenario only.
            if !l.map_broken && !cross.iter().any(Diagnostic::is_error) {
                cross.extend(model::sweep::check_experiment_points(&l.s));
            }
        }
        // A problem of the merged scenario found in a base's text (a base's wall beyond the
        // size this file set) also names the `extends` that brought the base in.
        if let Some(at) = &l.extends_at {
            for d in &mut cross {
                let located_here = |loc: &Location| Arc::ptr_eq(&loc.source, source);
                let elsewhere = d.location.as_ref().is_some_and(|loc| !located_here(loc));
                if elsewhere && !d.related.iter().any(|(loc, _)| located_here(loc)) {
                    d.related.push((at.clone(), "extended here".to_string()));
                }
            }
        }
        l.diags.extend(cross);
    }
    let ok = syntax_ok && !l.diags.iter().any(Diagnostic::is_error);
    (ok.then_some(l.s), l.diags)
}

struct Lowerer<'a> {
    source: &'a Arc<SourceFile>,
    /// The canonical paths of the files whose `extends` led here, outermost first (this
    /// file's own path last, when it has one): a base met again is a cycle.
    chain: Vec<PathBuf>,
    /// Lowering a base for the file that extends it: the checks that need the whole
    /// scenario (a map at all) wait for the extending file.
    is_base: bool,
    /// A `map` block was lowered, here or in a base.
    map_seen: bool,
    /// Where this file names its base (the path after `extends`).
    extends_at: Option<Location>,
    /// The base could not be loaded or has errors (already reported): the scenario lacks
    /// what it would have given, so checks that would only say so are skipped.
    base_failed: bool,
    base_dir: &'a Path,
    diags: Vec<Diagnostic>,
    s: Scenario,
    /// A map file or inline map could not be read, or the size is bad: the grid cannot be
    /// built, and the checks that need it are skipped rather than giving follow-on errors.
    map_broken: bool,
    /// No block was skipped as misplaced or unknown, and there is one scenario.
    structure_ok: bool,
    /// A `vary`, variant, test or plot could not be read: the experiment-level checks
    /// would report its absence.
    experiment_broken: bool,
    /// The file had no syntax error: a missing block is then really missing, not a casualty
    /// of recovery.
    syntax_ok: bool,
    /// Settings cut short by a syntax error (see [`File::broken_settings`]).
    broken: &'a std::collections::HashSet<usize>,
    /// Misplaced blocks a syntax error already explains (see [`File::explained_misplaced`]).
    explained_misplaced: &'a std::collections::HashSet<usize>,
}

impl<'a> Lowerer<'a> {
    fn new(
        source: &'a Arc<SourceFile>,
        base_dir: &'a Path,
        syntax_ok: bool,
        file: &'a File,
        chain: Vec<PathBuf>,
    ) -> Lowerer<'a> {
        Lowerer {
            source,
            chain,
            is_base: false,
            map_seen: false,
            extends_at: None,
            base_failed: false,
            base_dir,
            diags: Vec::new(),
            s: model::validate::blank_scenario(""),
            map_broken: false,
            structure_ok: true,
            experiment_broken: false,
            syntax_ok,
            broken: &file.broken_settings,
            explained_misplaced: &file.explained_misplaced,
        }
    }
}

/// Where a generic setting is read: the registry block, and the team for team and strategy
/// blocks (whose help offers only what that team accepts).
#[derive(Clone, Copy)]
struct Scope {
    block: Block,
    role: Option<Role>,
}

impl Scope {
    fn of(block: Block) -> Scope {
        Scope { block, role: None }
    }

    /// The parameter path of the setting `name` (canonical, known in this block).
    fn path(self, name: &str) -> ParamPath {
        settings::lookup(self.block, name)
            .and_then(|s| s.path(self.role.unwrap_or(Role::Hunters)))
            .expect("a known setting of a block with paths")
    }
}

/// The strategies' names for help text: "`eg`, `nearest`, … or `negotiation`".
fn strategy_names() -> String {
    let names: Vec<String> = settings::strategies()
        .into_iter()
        .map(|s| format!("`{}`", s.name))
        .collect();
    match names.split_last() {
        Some((last, init)) if !init.is_empty() => format!("{} or {last}", init.join(", ")),
        _ => names.join(""),
    }
}

/// Settings already seen in one block, by canonical name.
type Seen = HashMap<String, Span>;

impl<'a> Lowerer<'a> {
    fn loc(&self, span: Span) -> Location {
        Location::new(self.source, span)
    }

    fn origin(&mut self, subject: Subject, span: Span) {
        let l = self.loc(span);
        self.s.origins.set(subject, l);
    }

    fn error(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// A second block or setting of a kind that may appear once.
    fn repeated(&mut self, what: &str, here: Span, first: Span) {
        let d = Diagnostic::error("hgs::repeated", format!("{what} is given twice"))
            .at(self.loc(here), "given again here")
            .with_related(self.loc(first), "first given here")
            .with_help("keep one of them");
        self.error(d);
    }

    // ------------------------------------------------------------ file

    /// Lowers the items; false if there is no scenario to go on with.
    fn file(&mut self, file: &File) -> bool {
        let mut scenario: Option<&ScenarioBlock> = None;
        let mut experiment: Option<&ExperimentBlock> = None;
        let mut stray = false;
        for item in &file.items {
            match item {
                TopItem::Scenario(b) => match scenario {
                    None => scenario = Some(b),
                    Some(first) => {
                        self.structure_ok = false;
                        let d = Diagnostic::error("hgs::structure", "this file has a second `scenario` block")
                            .at(self.loc(b.frame.keyword.span), "a second scenario")
                            .with_related(self.loc(first.frame.keyword.span), "the first scenario")
                            .with_help("a file holds exactly one scenario (docs/language.md, “Structure”); put the other in its own file");
                        self.error(d);
                    }
                },
                TopItem::Experiment(b) => match experiment {
                    None => experiment = Some(b),
                    Some(first) => {
                        let d = Diagnostic::error("hgs::structure", "this file has a second `experiment` block")
                            .at(self.loc(b.frame.keyword.span), "a second experiment")
                            .with_related(self.loc(first.frame.keyword.span), "the first experiment")
                            .with_help("a file holds at most one experiment (docs/language.md, “Structure”); merge them or split the file");
                        self.error(d);
                    }
                },
                TopItem::Misplaced(m) => {
                    stray = true;
                    self.misplaced(m, "file");
                }
                TopItem::Junk(_) => stray = true,
            }
        }
        let Some(block) = scenario else {
            if !stray {
                let span = Span::new(0, 0);
                let (message, label) = if file.items.is_empty() {
                    ("this file is empty", "nothing but blanks and comments")
                } else {
                    (
                        "this file has no `scenario` block",
                        "expected `scenario \"name\" { … }`",
                    )
                };
                let d = Diagnostic::error("hgs::structure", message)
                    .at(self.loc(span), label)
                    .with_help("the smallest valid file is `scenario \"s\" { map { size 20 x 20 } hunters { count 1 } gatherers { count 1 } }`");
                self.error(d);
            }
            return false;
        };
        self.scenario(block);
        if let Some(e) = experiment {
            self.experiment(e);
        }
        true
    }

    fn misplaced(&mut self, m: &Misplaced, inside: &str) {
        self.structure_ok = false;
        if self.explained_misplaced.contains(&m.name.span.start) {
            // The parser already said which `}` is missing (see `File::explained_misplaced`).
            return;
        }
        let name = m.name.node.as_str();
        let (message, help) = match (inside, name) {
            ("file", "map" | "tasks" | "knowledge" | "hunters" | "gatherers" | "generalists") => (
                format!("a `{name}` block must be inside `scenario \"…\" {{ … }}`"),
                "move it into the scenario block; if it is meant to be there, look for a `}` too many before it".to_string(),
            ),
            ("file", "variant") => (
                "a `variant` block must be inside `experiment { … }`".to_string(),
                "move it into the experiment block".to_string(),
            ),
            ("file", _) => {
                let help = match closest(name, ["scenario".to_string(), "experiment".to_string()]) {
                    Some(c) => format!("did you mean `{c}`? The blocks of a file are `scenario` and `experiment`"),
                    None => "the blocks of a file are `scenario` (one) and `experiment` (at most one)".to_string(),
                };
                (format!("unknown block `{name}`"), help)
            }
            (_, "map" | "tasks" | "knowledge" | "hunters" | "gatherers" | "generalists") => (
                format!("a `{name}` block cannot be inside `{inside}`"),
                format!("blocks of the scenario sit side by side; is a `}}` missing before `{name}`?"),
            ),
            (_, _) => {
                let blocks: &[&str] = match inside {
                    "scenario" => &["map", "tasks", "knowledge", "hunters", "gatherers", "generalists"],
                    "experiment" => &["variant"],
                    _ => &[],
                };
                let near = closest(name, blocks.iter().map(|b| b.to_string()));
                let help = match (near, blocks.is_empty()) {
                    (Some(c), _) => format!("did you mean `{c}`?"),
                    (None, true) => format!("`{inside}` holds settings, not blocks"),
                    (None, false) => format!(
                        "the blocks of `{inside}` are {}",
                        blocks.iter().map(|b| format!("`{b}`")).collect::<Vec<_>>().join(", ")
                    ),
                };
                (format!("unknown block `{name}` in `{inside}`"), help)
            }
        };
        let d = Diagnostic::error("hgs::structure", message)
            .at(self.loc(m.name.span), "this block is skipped")
            .with_help(help);
        self.error(d);
    }

    // ------------------------------------------------------------ values

    /// A literal number that must be finite.
    fn finite(&mut self, n: &NumberLit) -> Option<f64> {
        if n.value.is_finite() {
            return Some(n.value);
        }
        let d = Diagnostic::error("hgs::range", "this number is too large")
            .at(self.loc(n.span), "beyond the range of numbers")
            .with_help("numbers must be below about 1.8e308; no setting takes anything near that");
        self.error(d);
        None
    }

    /// A point whose coordinates are whole numbers within i64.
    fn point(&mut self, p: &PointLit) -> Option<Point> {
        let x = self.coordinate(&p.x)?;
        let y = self.coordinate(&p.y)?;
        Some(Point::new(x, y))
    }

    fn coordinate(&mut self, n: &NumberLit) -> Option<i64> {
        let v = self.finite(n)?;
        // 2^63 is the first value beyond i64; f64 represents it exactly.
        const LIMIT: f64 = 9_223_372_036_854_775_808.0;
        if v.fract() != 0.0 {
            let d = Diagnostic::error("hgs::kind", format!("cell coordinates are whole numbers, not {}", format_number(v)))
                .at(self.loc(n.span), "not whole")
                .with_help("a point names a cell: `(x, y)` with x the column and y the row, from 0 (docs/model.md, “Space and time”)");
            self.error(d);
            return None;
        }
        if !(-LIMIT..LIMIT).contains(&v) {
            let d = Diagnostic::error("hgs::range", "this coordinate is beyond any map")
                .at(self.loc(n.span), "too large")
                .with_help(format!("maps have at most {} cells a side", grid::MAX_SIDE));
            self.error(d);
            return None;
        }
        Some(v as i64)
    }

    /// A literal as a model value; `None` after a diagnostic.
    fn value(&mut self, v: &ValueLit) -> Option<Value> {
        Some(match &v.kind {
            ValueKind::Number(n) => Value::Number(self.finite(n)?),
            ValueKind::Percent(n) => Value::Percent(self.finite(n)? / 100.0),
            ValueKind::Str(s) => Value::Str(s.clone()),
            ValueKind::Point(p) => {
                let p = self.point(p)?;
                Value::Point(p.x, p.y)
            }
            ValueKind::Range(a, b) => {
                let a = self.finite(a);
                let b = self.finite(b);
                Value::Range(a?, b?)
            }
            ValueKind::Word(w) => Value::Word(w.clone()),
            ValueKind::List(items) => {
                let mut out = Vec::with_capacity(items.len());
                let mut ok = true;
                for i in items {
                    match self.value(i) {
                        Some(v) => out.push(v),
                        None => ok = false,
                    }
                }
                if !ok {
                    return None;
                }
                Value::List(out)
            }
        })
    }

    /// Several literals as one value: nothing, one value, or a list.
    fn values(&mut self, vs: &[ValueLit]) -> Option<Value> {
        match vs {
            [one] => self.value(one),
            many => {
                let mut out = Vec::with_capacity(many.len());
                let mut ok = true;
                for v in many {
                    match self.value(v) {
                        Some(v) => out.push(v),
                        None => ok = false,
                    }
                }
                ok.then_some(Value::List(out))
            }
        }
    }

    // ------------------------------------------------------------ settings

    /// Checks a generic setting's name against the settings of `scope` in the registry (after
    /// the Greek aliases), notices repeats, and returns its canonical name and value.
    fn setting(
        &mut self,
        st: &Setting,
        label: &str,
        known: Scope,
        seen: &mut Seen,
    ) -> Option<(String, Value, Span)> {
        if self.broken.contains(&st.span.start) {
            return None;
        }
        let block = known.block.word();
        let raw = st.name.node.as_str();
        let canonical = unalias(raw).to_string();
        if !names_in(known.block).contains(&canonical.as_str()) {
            self.unknown_setting(&st.name, label, known);
            self.split_off(&st.values, label, known);
            return None;
        }
        if let Some(first) = seen.get(&canonical) {
            let first = *first;
            self.repeated(&format!("`{raw}`"), st.name.span, first);
            return None;
        }
        seen.insert(canonical.clone(), st.name.span);
        let mut values: &[ValueLit] = &st.values;
        // A word that begins a line starts a new statement: since every known setting name
        // is a keyword, the parser took it for a value only because it is no known name.
        if let Some(i) = values
            .iter()
            .position(|v| matches!(v.kind, ValueKind::Word(_)) && self.starts_line(v.span.start))
        {
            self.split_off(&values[i..], label, known);
            values = &values[..i];
        }
        // `count 4 spede 1` on one line: a misspelt setting reads as a value of the one
        // before it (the parser cannot tell it from a word value). A word beyond what the
        // setting takes starts another setting: report it as the unknown setting it is.
        if let Some((max, _)) = setting_shape(block, &canonical) {
            if values.len() > max {
                let typo = values
                    .iter()
                    .enumerate()
                    .skip(max)
                    .find_map(|(i, v)| matches!(v.kind, ValueKind::Word(_)).then_some(i));
                if let Some(i) = typo {
                    let ValueKind::Word(w) = &values[i].kind else {
                        unreachable!()
                    };
                    if self.is_unit(values, i) {
                        let d = super::parser::units_diagnostic(
                            &canonical,
                            w,
                            self.loc(values[i].span),
                        );
                        self.error(d);
                    } else {
                        self.unknown_setting(
                            &Spanned::new(w.clone(), values[i].span),
                            label,
                            known,
                        );
                    }
                    values = &values[..i];
                }
            }
        }
        let span = match (values.first(), values.last()) {
            (Some(a), Some(b)) => a.span.join(b.span),
            _ => st.name.span,
        };
        let value = self.values(values)?;
        Some((canonical, value, span))
    }

    /// Whether the word `values[i]` is a unit after the number before it: written against it
    /// (`1000s`) or a common unit word (`1000 s`, `3 cells`), not a misspelt setting.
    fn is_unit(&self, values: &[ValueLit], i: usize) -> bool {
        const UNITS: [&str; 12] = [
            "s", "sec", "secs", "seconds", "ms", "m", "km", "cells", "cell", "units", "steps",
            "ticks",
        ];
        let (Some(prev), ValueKind::Word(w)) =
            (i.checked_sub(1).map(|p| &values[p]), &values[i].kind)
        else {
            return false;
        };
        matches!(prev.kind, ValueKind::Number(_))
            && (prev.span.end == values[i].span.start || UNITS.contains(&w.as_str()))
    }

    /// Whether only blanks stand between the start of the line and `offset`.
    fn starts_line(&self, offset: usize) -> bool {
        let before = &self.source.text[..offset];
        let line = &before[before.rfind('\n').map_or(0, |i| i + 1)..];
        line.trim().is_empty()
    }

    /// Reports the statements that the parser read as values of the setting before them:
    /// each line-starting word is an unknown setting.
    fn split_off(&mut self, rest: &[ValueLit], label: &str, known: Scope) {
        for v in rest {
            if let ValueKind::Word(w) = &v.kind {
                if self.starts_line(v.span.start) {
                    self.unknown_setting(&Spanned::new(w.clone(), v.span), label, known);
                }
            }
        }
    }

    /// An unknown setting, with help that offers only what this block (and team) accepts.
    fn unknown_setting(&mut self, name: &Spanned<String>, block: &str, scope: Scope) {
        let raw = name.node.as_str();
        let offered: Vec<_> = settings::in_block(scope.block, scope.role).collect();
        let known: Vec<&str> = offered.iter().map(|s| s.name).collect();
        let list = known
            .iter()
            .map(|k| format!("`{k}`"))
            .collect::<Vec<_>>()
            .join(", ");
        // A typo of a setting that other teams have: say so rather than offer it here.
        let other_team = scope.role.and_then(|role| {
            let others = settings::in_block(scope.block, None).filter(|s| !s.accepted_by(role));
            let (s, _) = settings::nearest(raw, others)?;
            let teams: Vec<&str> = s.teams.iter().map(|r| r.name()).collect();
            Some(format!(
                "`{}` is not a setting of {}: only {} have it; the settings here are {list}",
                s.name,
                role.name(),
                teams.join(" and ")
            ))
        });
        let help = match (
            settings::did_you_mean(raw, offered.iter().copied()),
            home_of(raw),
        ) {
            _ if raw == "extends" => "`extends` goes in the scenario's header, after its name: `scenario \"name\" extends \"base.hgs\" {` (docs/language.md, “Sharing a base”)".to_string(),
            (Some(c), _) => c,
            (None, _) if other_team.is_some() => other_team.expect("checked"),
            (None, Some(home)) => format!("`{raw}` is a setting of {home}"),
            (None, None) if known.is_empty() => format!("{block} has no settings"),
            (None, None) => format!("the settings here are {list}"),
        };
        let d = Diagnostic::error(
            "hgs::unknown-setting",
            format!("unknown setting `{raw}` in {block}"),
        )
        .at(self.loc(name.span), "unknown setting")
        .with_help(help);
        self.error(d);
    }

    /// Applies a value through the model's per-setting checks, recording where it was written.
    fn apply(&mut self, path: ParamPath, value: &Value, span: Span) -> bool {
        match set::apply(&mut self.s, &path, value) {
            Ok(()) => {
                self.origin(Subject::Param(path), span);
                true
            }
            Err(d) => {
                let d = d.located(self.loc(span));
                self.error(d);
                false
            }
        }
    }

    // ------------------------------------------------------------ scenario

    fn scenario(&mut self, b: &ScenarioBlock) {
        if let Some(ext) = &b.extends {
            self.extend(ext);
        }
        let header = match &b.name {
            Some(BlockName::Str(n)) => b.frame.keyword.span.join(n.span),
            _ => b.frame.keyword.span,
        };
        self.origin(Subject::Scenario, header);
        match &b.name {
            Some(BlockName::Str(n)) => self.s.name = n.node.clone(),
            Some(BlockName::Bad(span)) => {
                let text = &self.source.text[span.start..span.end];
                let d = if text.starts_with('"') {
                    Diagnostic::error("hgs::syntax", "the scenario's name is never closed")
                        .at(
                            self.loc(Span::new(span.start, span.start + 1)),
                            "the string starts here",
                        )
                        .with_help("end it with `\"` before the `{`")
                } else {
                    Diagnostic::error(
                        "hgs::structure",
                        "the scenario's name must be a string in double quotes",
                    )
                    .at(self.loc(*span), "not a string")
                    .with_help(format!(
                        "write `scenario \"{}\" {{`",
                        text.trim().replace('"', "")
                    ))
                };
                self.error(d);
            }
            None => {
                let d = Diagnostic::error("hgs::structure", "the scenario has no name")
                    .at(
                        self.loc(b.frame.keyword.span),
                        "a name in quotes goes after `scenario`",
                    )
                    .with_help("write e.g. `scenario \"confined\" {`");
                self.error(d);
            }
        }
        let mut seen = Seen::new();
        let mut blocks: HashMap<String, Span> = HashMap::new();
        let mut once = |l: &mut Self, name: &str, span: Span| -> bool {
            if let Some(first) = blocks.get(name) {
                l.repeated(&format!("the `{name}` block"), span, *first);
                false
            } else {
                blocks.insert(name.to_string(), span);
                true
            }
        };
        for st in &b.stmts {
            match st {
                ScenarioStmt::Setting(st) => {
                    let scope = Scope::of(Block::Scenario);
                    if let Some((name, value, span)) =
                        self.setting(st, "the `scenario` block", scope, &mut seen)
                    {
                        self.apply(scope.path(&name), &value, span);
                    }
                }
                ScenarioStmt::Map(m) => {
                    if once(self, "map", m.frame.keyword.span) {
                        self.map_seen = true;
                        self.map(m);
                    }
                }
                ScenarioStmt::Settings(sb) => {
                    let kw = sb.frame.keyword.node.clone();
                    if once(self, &kw, sb.frame.keyword.span) {
                        self.settings_block(sb);
                    }
                }
                ScenarioStmt::Team(t) => {
                    let kw = t.frame.keyword.node.clone();
                    if once(self, &kw, t.frame.keyword.span) {
                        self.team(t);
                    }
                }
                ScenarioStmt::Misplaced(m) => self.misplaced(m, "scenario"),
                ScenarioStmt::Junk(_) => {}
            }
        }
        if !self.map_seen && self.syntax_ok && !self.is_base && !self.base_failed {
            self.map_broken = true;
            let d = Diagnostic::error("hgs::map-size", "this scenario has no map")
                .at(self.loc(header), "no `map { … }` block")
                .with_help("add a map, e.g. `map { size 100 x 100 }`");
            self.error(d);
        }
    }

    fn settings_block(&mut self, b: &SettingsBlock) {
        let scope = match b.frame.keyword.node.as_str() {
            "tasks" => Scope::of(Block::Tasks),
            _ => Scope::of(Block::Knowledge),
        };
        let block = scope.block.word();
        let mut seen = Seen::new();
        for st in &b.stmts {
            match st {
                SettingsStmt::Setting(st) => {
                    if let Some((name, value, span)) =
                        self.setting(st, &format!("the `{block}` block"), scope, &mut seen)
                    {
                        let path = scope.path(&name);
                        if path == ParamPath::Setting(Block::Tasks, "place") {
                            // A base's task cells are replaced, not pointed at.
                            self.s
                                .origins
                                .spans
                                .retain(|k, _| !matches!(k, Subject::TaskCell(_)));
                        }
                        if self.apply(path.clone(), &value, span)
                            && path == ParamPath::Setting(Block::Tasks, "place")
                        {
                            for (k, v) in st.values.iter().enumerate() {
                                if matches!(v.kind, ValueKind::Point(_)) {
                                    self.origin(Subject::TaskCell(k), v.span);
                                } else if let ValueKind::List(items) = &v.kind {
                                    for (j, item) in items.iter().enumerate() {
                                        self.origin(Subject::TaskCell(j), item.span);
                                    }
                                }
                            }
                        }
                    }
                }
                SettingsStmt::Misplaced(m) => self.misplaced(m, block),
                SettingsStmt::Junk(_) => {}
            }
        }
    }

    fn team(&mut self, t: &TeamBlock) {
        let role = match t.frame.keyword.node.as_str() {
            "hunters" => Role::Hunters,
            "gatherers" => Role::Gatherers,
            _ => Role::Generalists,
        };
        self.origin(Subject::Team(role), t.frame.keyword.span);
        // A team a base already has is merged into: its settings stay unless written here.
        if self.s.team(role).is_none() {
            let team = TeamSpec::with_defaults(role);
            match role {
                Role::Hunters => self.s.hunters = Some(team),
                Role::Gatherers => self.s.gatherers = Some(team),
                Role::Generalists => self.s.generalists = Some(team),
            }
        }
        let block = role.name();
        let scope = Scope {
            block: Block::Team,
            role: Some(role),
        };
        let mut seen = Seen::new();
        for st in &t.stmts {
            match st {
                TeamStmt::Setting(st) => {
                    let Some((name, value, span)) =
                        self.setting(st, &format!("the `{block}` block"), scope, &mut seen)
                    else {
                        continue;
                    };
                    let path = scope.path(&name);
                    if let ParamPath::Team(_, TeamParam::Setting("strategy")) = path {
                        // `strategy` with no name parses as a setting.
                        let d = Diagnostic::error("hgs::syntax", "`strategy` needs a name")
                            .at(self.loc(st.name.span), "which strategy?")
                            .with_help(format!("write `strategy {}", &strategy_names()[1..]));
                        self.error(d);
                        continue;
                    }
                    let start = path == ParamPath::Team(role, TeamParam::Setting("start"));
                    if start {
                        // A base's start cells are replaced, not pointed at.
                        self.s
                            .origins
                            .spans
                            .retain(|k, _| !matches!(k, Subject::StartCell(r, _) if *r == role));
                    }
                    if self.apply(path, &value, span) && start {
                        for (k, v) in st.values.iter().enumerate() {
                            if matches!(v.kind, ValueKind::Point(_)) {
                                self.origin(Subject::StartCell(role, k), v.span);
                            } else if let ValueKind::List(items) = &v.kind {
                                for (j, item) in items.iter().enumerate() {
                                    self.origin(Subject::StartCell(role, j), item.span);
                                }
                            }
                        }
                    }
                }
                TeamStmt::Strategy(sst) => {
                    if let Some(first) = seen.get("strategy") {
                        let first = *first;
                        self.repeated("`strategy`", sst.keyword, first);
                        continue;
                    }
                    seen.insert("strategy".into(), sst.keyword);
                    let name = sst.name.node.clone();
                    let path = ParamPath::Team(role, TeamParam::Setting("strategy"));
                    if !self.apply(path, &Value::Word(name.clone()), sst.name.span) {
                        continue;
                    }
                    let Some(body) = &sst.settings else { continue };
                    let Some(info) = settings::strategy(&name) else {
                        continue;
                    };
                    let scope = Scope {
                        block: Block::Strategy(info.name),
                        role: Some(role),
                    };
                    let label = format!("`strategy {name}`");
                    let mut seen = Seen::new();
                    for st in &body.stmts {
                        match st {
                            SettingsStmt::Setting(st) => {
                                if let Some((setting, value, span)) =
                                    self.setting(st, &label, scope, &mut seen)
                                {
                                    self.apply(scope.path(&setting), &value, span);
                                }
                            }
                            SettingsStmt::Misplaced(m) => self.misplaced(m, &label),
                            SettingsStmt::Junk(_) => {}
                        }
                    }
                }
                TeamStmt::Misplaced(m) => self.misplaced(m, block),
                TeamStmt::Junk(_) => {}
            }
        }
    }

    /// Shared strategy settings (rows marked `shared`, MODEL M8.6) given by one team only
    /// apply to every team with the strategy. Where two teams give them, `validate` checks
    /// that they agree.
    fn reconcile_shared(&mut self) {
        for info in settings::strategies() {
            let roles: Vec<Role> = info.teams.to_vec();
            for row in info.settings().filter(|row| row.shared) {
                for (i, &first) in roles.iter().enumerate() {
                    for &second in &roles[i + 1..] {
                        self.share_between(row.name, first, second);
                    }
                }
            }
        }
    }

    /// [`Self::reconcile_shared`] for the setting `setting` between two teams.
    fn share_between(&mut self, setting: &str, first: Role, second: Role) {
        let path = |role| {
            Subject::Param(ParamPath::Team(
                role,
                TeamParam::StrategySetting(setting.to_string()),
            ))
        };
        // Where the team gave it: in this file, or in a base.
        let given = |role| {
            self.s
                .origins
                .get(&path(role))
                .map(|l| Arc::ptr_eq(&l.source, self.source))
        };
        // Given by one team, or written here over what a base gave the other team: that
        // value holds for both (docs/language.md, "Sharing a base").
        let (from, to) = match (given(first), given(second)) {
            (Some(_), None) | (Some(true), Some(false)) => (first, second),
            (None, Some(_)) | (Some(false), Some(true)) => (second, first),
            _ => return,
        };
        set::share(&mut self.s, from, Some(setting));
        if let (Some(at), Some(_)) = (
            self.s.origins.get(&path(from)).cloned(),
            self.s.origins.get(&path(to)),
        ) {
            self.s.origins.set(path(to), at);
        }
    }
}

/// Why a file could not be read.
pub(crate) enum ReadError {
    Io(std::io::Error),
    TooLarge,
}

/// Reads at most `limit` bytes; a longer file is an error, found without reading it all.
pub(crate) fn read_limited(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    let file = std::fs::File::open(path).map_err(ReadError::Io)?;
    let mut bytes = Vec::new();
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge);
    }
    Ok(bytes)
}

/// A path as shown in diagnostics: as given, with `/` separators and no leading `./`.
pub(crate) fn display_path(path: &Path) -> String {
    let s = path.to_string_lossy().replace('\\', "/");
    let mut s = s.as_str();
    while let Some(rest) = s.strip_prefix("./") {
        s = rest;
    }
    s.to_string()
}

/// Literal values (of a `--set` flag) as one model value: finite numbers, whole points.
pub(crate) fn literal_values(
    source: &Arc<SourceFile>,
    lits: &[ValueLit],
) -> Result<Value, Vec<Diagnostic>> {
    let empty = File::default();
    let mut l = Lowerer::new(source, Path::new("."), true, &empty, Vec::new());
    match l.values(lits) {
        Some(v) if l.diags.is_empty() => Ok(v),
        _ => Err(l.diags),
    }
}
