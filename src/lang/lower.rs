//! Lowering: the syntax tree of [`super::ast`] into a [`Scenario`], collecting every problem
//! (LANGUAGE L3.2) instead of stopping at the first.
//!
//! Per block this module knows which settings exist (unknown ones get a "did you mean"),
//! notices repeated settings (pointing at the first), turns literals into values (points are
//! whole numbers within i64, numbers are finite), loads map files and inline maps, and hands
//! each value to [`crate::model::set::apply`] for its kind and range. Then, unless the file
//! had syntax errors (whose recovery could make the rest look wrong), it runs the
//! cross-setting checks of [`crate::model::validate`] and [`crate::model::sweep`].

use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::ast::*;
use super::movingai;
use crate::diagnostic::{Diagnostic, Location, SourceFile, Span};
use crate::model::grid::{self, Grid};
use crate::model::param::{closest, format_number, unalias};
use crate::model::set;
use crate::model::settings::{self, Block};
use crate::model::{
    self, Alternative, Experiment, MapOp, Measure, ParamPath, PlotSpec, Point, Role, Scenario,
    Subject, TeamParam, TeamSpec, TestMargin, TestSpec, Value, Variant, Vary,
};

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
) -> (Option<Scenario>, Vec<Diagnostic>) {
    let mut l = Lowerer {
        source,
        base_dir,
        diags: Vec::new(),
        s: model::validate::blank_scenario(""),
        map_broken: false,
        structure_ok: true,
        experiment_broken: false,
        syntax_ok,
        broken: &file.broken_settings,
        explained_misplaced: &file.explained_misplaced,
    };
    let present = l.file(file);
    if !present {
        return (None, l.diags);
    }
    // Cross-setting checks only on a file whose structure was read as written: after a
    // syntax error or a skipped block they would report what recovery left out.
    if syntax_ok && l.structure_ok {
        l.reconcile_negotiation();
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
        l.diags.extend(cross);
    }
    let ok = syntax_ok && !l.diags.iter().any(Diagnostic::is_error);
    (ok.then_some(l.s), l.diags)
}

struct Lowerer<'a> {
    source: &'a Arc<SourceFile>,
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
    let names: Vec<String> = settings::STRATEGIES
        .iter()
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
                            .with_help("a file holds exactly one scenario (LANGUAGE L2); put the other in its own file");
                        self.error(d);
                    }
                },
                TopItem::Experiment(b) => match experiment {
                    None => experiment = Some(b),
                    Some(first) => {
                        let d = Diagnostic::error("hgs::structure", "this file has a second `experiment` block")
                            .at(self.loc(b.frame.keyword.span), "a second experiment")
                            .with_related(self.loc(first.frame.keyword.span), "the first experiment")
                            .with_help("a file holds at most one experiment (LANGUAGE L2); merge them or split the file");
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
                .with_help("a point names a cell: `(x, y)` with x the column and y the row, from 0 (MODEL M1.1)");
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
        let mut map_seen = false;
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
                        map_seen = true;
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
        if !map_seen && self.syntax_ok {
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
                        if self.apply(path.clone(), &value, span) && path == ParamPath::TasksPlace {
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
        let team = TeamSpec::with_defaults(role);
        match role {
            Role::Hunters => self.s.hunters = Some(team),
            Role::Gatherers => self.s.gatherers = Some(team),
            Role::Generalists => self.s.generalists = Some(team),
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
                    if let ParamPath::Team(_, TeamParam::Strategy) = path {
                        // `strategy` with no name parses as a setting.
                        let d = Diagnostic::error("hgs::syntax", "`strategy` needs a name")
                            .at(self.loc(st.name.span), "which strategy?")
                            .with_help(format!("write `strategy {}", &strategy_names()[1..]));
                        self.error(d);
                        continue;
                    }
                    let start = path == ParamPath::Team(role, TeamParam::Start);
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
                    let path = ParamPath::Team(role, TeamParam::Strategy);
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

    /// Shared negotiation settings given by one team only apply to both (MODEL M8.6). Where
    /// both give them, `validate` checks that they agree.
    fn reconcile_negotiation(&mut self) {
        for setting in set::SHARED_NEGOTIATION {
            let given = |role| {
                self.s
                    .origins
                    .get(&Subject::Param(ParamPath::Team(
                        role,
                        TeamParam::StrategySetting(setting.to_string()),
                    )))
                    .is_some()
            };
            match (given(Role::Hunters), given(Role::Gatherers)) {
                (true, false) => set::share_negotiation(&mut self.s, Role::Hunters, Some(setting)),
                (false, true) => {
                    set::share_negotiation(&mut self.s, Role::Gatherers, Some(setting))
                }
                _ => {}
            }
        }
    }

    // ------------------------------------------------------------ map

    fn map(&mut self, m: &MapBlock) {
        self.origin(Subject::Map, m.frame.keyword.span);
        let mut seen = Seen::new();
        let mut size_span: Option<Span> = None;
        for st in &m.stmts {
            let index = self.s.map.ops.len();
            let op = match st {
                MapStmt::Size {
                    width,
                    height,
                    span,
                } => {
                    if let Some(first) = size_span {
                        self.repeated("the map `size`", *span, first);
                        continue;
                    }
                    size_span = Some(*span);
                    let (Some(w), Some(h)) = (self.side(width), self.side(height)) else {
                        self.map_broken = true;
                        continue;
                    };
                    match grid::check_size(w, h) {
                        Ok(size) => self.s.map.size = Some(size),
                        Err(e) => {
                            self.map_broken = true;
                            let d = model::build::size_diagnostic(&e).located(self.loc(*span));
                            self.error(d);
                        }
                    }
                    continue;
                }
                MapStmt::Setting(st) => {
                    let scope = Scope::of(Block::Map);
                    if let Some((name, value, span)) =
                        self.setting(st, "the `map` block", scope, &mut seen)
                    {
                        self.apply(scope.path(&name), &value, span);
                    }
                    continue;
                }
                MapStmt::Misplaced(mp) => {
                    self.misplaced(mp, "map");
                    continue;
                }
                MapStmt::Junk(_) => continue,
                MapStmt::Wall {
                    from,
                    to,
                    width,
                    span,
                } => {
                    let pts = self.points(index, &[from, to]);
                    let n = match width {
                        None => Some(1),
                        Some(n) => self
                            .whole(
                                n,
                                1,
                                grid::MAX_SIDE as u64,
                                "a wall's width",
                                "e.g. `width 2`",
                            )
                            .map(|n| n as u32),
                    };
                    let (Some(p), Some(n)) = (pts, n) else {
                        continue;
                    };
                    self.origin(Subject::MapOp(index), *span);
                    MapOp::Wall {
                        from: p[0],
                        to: p[1],
                        width: n,
                    }
                }
                MapStmt::Block { from, to, span } | MapStmt::Free { from, to, span } => {
                    let Some(p) = self.points(index, &[from, to]) else {
                        continue;
                    };
                    self.origin(Subject::MapOp(index), *span);
                    if matches!(st, MapStmt::Block { .. }) {
                        MapOp::Block {
                            from: p[0],
                            to: p[1],
                        }
                    } else {
                        MapOp::Free {
                            from: p[0],
                            to: p[1],
                        }
                    }
                }
                MapStmt::Room {
                    from,
                    to,
                    doors,
                    span,
                } => {
                    let mut all = vec![from, to];
                    all.extend(doors.iter());
                    let Some(p) = self.points(index, &all) else {
                        continue;
                    };
                    self.origin(Subject::MapOp(index), *span);
                    MapOp::Room {
                        from: p[0],
                        to: p[1],
                        doors: p[2..].to_vec(),
                    }
                }
                MapStmt::Scatter {
                    count,
                    min,
                    max,
                    span,
                } => {
                    let c = self.whole(
                        count,
                        0,
                        u32::MAX as u64,
                        "the number of scatter blocks",
                        "e.g. `scatter 40 blocks size 2 .. 5`",
                    );
                    let a = self.whole(
                        min,
                        1,
                        grid::MAX_SIDE as u64,
                        "a scatter block's side",
                        "sides of at least 1, e.g. `size 2 .. 5`",
                    );
                    let b = self.whole(
                        max,
                        1,
                        grid::MAX_SIDE as u64,
                        "a scatter block's side",
                        "sides of at least 1, e.g. `size 2 .. 5`",
                    );
                    let (Some(c), Some(a), Some(b)) = (c, a, b) else {
                        continue;
                    };
                    self.origin(Subject::MapOp(index), *span);
                    MapOp::Scatter {
                        count: c as u32,
                        min: a as u32,
                        max: b as u32,
                    }
                }
                MapStmt::File { path, span } => {
                    let Some(grid) = self.map_file(path) else {
                        self.map_broken = true;
                        continue;
                    };
                    self.origin(Subject::MapOp(index), *span);
                    MapOp::File {
                        path: PathBuf::from(&path.node),
                        grid: Arc::new(grid),
                    }
                }
                MapStmt::Ascii { text, span } => {
                    let Some(grid) = self.ascii(text, *span) else {
                        self.map_broken = true;
                        continue;
                    };
                    self.origin(Subject::MapOp(index), *span);
                    MapOp::Ascii {
                        grid: Arc::new(grid),
                    }
                }
            };
            self.s.map.ops.push(op);
        }
    }

    /// A map side: a whole number from 1; huge ones are checked against the size limit.
    fn side(&mut self, n: &NumberLit) -> Option<u64> {
        let v = self.finite(n)?;
        if v.fract() != 0.0 || v < 1.0 {
            let d = Diagnostic::error(
                "hgs::map-size",
                format!(
                    "a map side must be a whole number of cells ≥ 1, not {}",
                    format_number(v)
                ),
            )
            .at(self.loc(n.span), "not a side")
            .with_help("write e.g. `size 100 x 100`");
            self.error(d);
            return None;
        }
        // Sides beyond u64 are certainly beyond the limit; saturate so check_size says so.
        Some(if v >= u64::MAX as f64 {
            u64::MAX
        } else {
            v as u64
        })
    }

    fn whole(
        &mut self,
        n: &NumberLit,
        min: u64,
        max: u64,
        what: &str,
        example: &str,
    ) -> Option<u64> {
        let v = self.finite(n)?;
        if v.fract() != 0.0 || v < min as f64 || v > max as f64 {
            let d = Diagnostic::error(
                "hgs::range",
                format!(
                    "{what} must be a whole number from {min} to {max}, not {}",
                    format_number(v)
                ),
            )
            .at(self.loc(n.span), "out of range")
            .with_help(format!("write {example}"));
            self.error(d);
            return None;
        }
        Some(v as u64)
    }

    /// Converts a primitive's points, recording each one's span as `MapOpPoint(index, k)`.
    fn points(&mut self, index: usize, pts: &[&PointLit]) -> Option<Vec<Point>> {
        let mut out = Vec::with_capacity(pts.len());
        let mut ok = true;
        for (k, p) in pts.iter().enumerate() {
            match self.point(p) {
                Some(q) => {
                    self.origin(Subject::MapOpPoint(index, k), p.span);
                    out.push(q);
                }
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// Loads `file "path"` (relative to the `.hgs` file's directory).
    fn map_file(&mut self, path: &Spanned<String>) -> Option<Grid> {
        let full = self.base_dir.join(&path.node);
        let shown = display_path(&full);
        let bytes = match read_limited(&full, MAX_MAP_FILE_BYTES) {
            Ok(b) => b,
            Err(ReadError::Io(e)) => {
                let d = Diagnostic::error(
                    "hgs::map-file",
                    format!("cannot read the map file `{shown}`: {e}"),
                )
                .at(self.loc(path.span), "this file")
                .with_help("the path is relative to the directory of this `.hgs` file");
                self.error(d);
                return None;
            }
            Err(ReadError::TooLarge) => {
                let d = Diagnostic::error(
                    "hgs::map-file",
                    format!(
                        "the map file `{shown}` is larger than {} MiB",
                        MAX_MAP_FILE_BYTES >> 20
                    ),
                )
                .at(self.loc(path.span), "too large")
                .with_help(format!(
                    "maps are limited to {} cells a side and {} cells in all",
                    grid::MAX_SIDE,
                    grid::MAX_CELLS
                ));
                self.error(d);
                return None;
            }
        };
        let text = match String::from_utf8(bytes) {
            Ok(t) => t,
            Err(e) => {
                let at = e.utf8_error().valid_up_to();
                let lossy = String::from_utf8_lossy(e.as_bytes()).into_owned();
                let map_source = SourceFile::new(shown.clone(), lossy);
                let d = Diagnostic::error("hgs::map-file", format!("the map file `{shown}` is not UTF-8 text"))
                    .at(Location::new(&map_source, Span::new(at, at + 1)), "not UTF-8")
                    .with_related(self.loc(path.span), "loaded here")
                    .with_help("a MovingAI map is plain text: `type octile`, `height H`, `width W`, `map`, then the rows");
                self.error(d);
                return None;
            }
        };
        let map_source = SourceFile::new(shown, text);
        match movingai::parse(&map_source) {
            Ok(g) => Some(g),
            Err(ds) => {
                for d in ds {
                    let d = d.with_related(self.loc(path.span), "loaded here");
                    self.error(d);
                }
                None
            }
        }
    }

    /// Reads an inline `ascii """…"""` map: the non-blank lines, trimmed, are its rows.
    fn ascii(&mut self, text: &Spanned<String>, stmt: Span) -> Option<Grid> {
        let mut rows: Vec<(Span, &str)> = Vec::new();
        let mut offset = text.span.start;
        for line in text.node.split('\n') {
            let trimmed = line.trim();
            if !trimmed.is_empty() {
                let lead = line.len() - line.trim_start().len();
                rows.push((
                    Span::new(offset + lead, offset + lead + trimmed.len()),
                    trimmed,
                ));
            }
            offset += line.len() + 1;
        }
        let Some(first) = rows.first() else {
            let d = Diagnostic::error("hgs::ascii", "this inline map has no rows")
                .at(self.loc(stmt), "empty")
                .with_help("write its rows between the quotes: `.` free, `@` obstacle");
            self.error(d);
            return None;
        };
        let width = first.1.chars().count();
        let height = rows.len();
        if let Err(e) = grid::check_size(width as u64, height as u64) {
            let d = model::build::size_diagnostic(&e).located(self.loc(stmt));
            self.error(d);
            return None;
        }
        let mut free = Vec::with_capacity(width * height);
        let mut ok = true;
        for (k, (span, row)) in rows.iter().enumerate() {
            let n = row.chars().count();
            if n != width {
                ok = false;
                let d = Diagnostic::error("hgs::ascii", format!("row {} of this inline map has {n} cells, but the first row has {width}", k + 1))
                    .at(self.loc(*span), format!("{n} cells"))
                    .with_help("every row of an inline map has the same number of cells (`.` free, `@` obstacle)");
                self.error(d);
                continue;
            }
            free.extend(row.chars().map(movingai::is_free_char));
        }
        if !ok {
            return None;
        }
        Some(Grid::from_cells(width as u32, height as u32, free).expect("size checked above"))
    }

    // ------------------------------------------------------------ experiment

    fn experiment(&mut self, b: &ExperimentBlock) {
        self.origin(Subject::Experiment, b.frame.keyword.span);
        if let Some(name) = &b.name {
            let span = match name {
                BlockName::Str(n) => n.span,
                BlockName::Bad(s) => *s,
            };
            let d = Diagnostic::error("hgs::structure", "an experiment has no name")
                .at(self.loc(span), "remove this")
                .with_help(
                    "write `experiment {`; the scenario's name names the experiment's results",
                );
            self.error(d);
        }
        let mut exp = Experiment {
            runs: None,
            varies: Vec::new(),
            variants: Vec::new(),
            tests: Vec::new(),
            plots: Vec::new(),
            alpha: model::defaults::ALPHA,
        };
        let mut seen = Seen::new();
        for st in &b.stmts {
            match st {
                ExperimentStmt::Setting(st) => {
                    let Some((name, value, span)) = self.setting(
                        st,
                        "the `experiment` block",
                        Scope::of(Block::Experiment),
                        &mut seen,
                    ) else {
                        continue;
                    };
                    if name == "runs" {
                        // The same check as the scenario's runs.
                        let mut probe = self.s.clone();
                        match set::apply(&mut probe, &ParamPath::Runs, &value) {
                            Ok(()) => exp.runs = Some(probe.runs),
                            Err(d) => {
                                let d = Diagnostic {
                                    message: d.message.replace("`runs`", "the experiment's `runs`"),
                                    ..d
                                }
                                .located(self.loc(span));
                                self.error(d);
                            }
                        }
                    } else {
                        let a = match value {
                            Value::Number(a) | Value::Percent(a) => Some(a),
                            _ => None,
                        };
                        match a {
                            Some(a) if a > 0.0 && a < 1.0 => exp.alpha = a,
                            _ => {
                                let d = Diagnostic::error("hgs::range", format!("`alpha` must be a significance level between 0 and 1, not {value}"))
                                    .at(self.loc(span), "not in (0, 1)")
                                    .with_help("write e.g. `alpha 0.05` (the paper's level) or `alpha 5%`");
                                self.error(d);
                            }
                        }
                    }
                }
                ExperimentStmt::Vary(v) => {
                    let i = exp.varies.len();
                    match self.vary(v, i) {
                        Some(vary) => {
                            self.origin(Subject::Vary(i), v.span);
                            exp.varies.push(vary);
                        }
                        None => self.experiment_broken = true,
                    }
                }
                ExperimentStmt::Variant(v) => {
                    let i = exp.variants.len();
                    match self.variant(v, i) {
                        Some(variant) => exp.variants.push(variant),
                        None => self.experiment_broken = true,
                    }
                }
                ExperimentStmt::Test(t) => {
                    let i = exp.tests.len();
                    match self.test(t) {
                        Some(test) => {
                            self.origin(Subject::Test(i), t.span);
                            exp.tests.push(test);
                        }
                        None => self.experiment_broken = true,
                    }
                }
                ExperimentStmt::Plot { measure, span } => {
                    let i = exp.plots.len();
                    match self.measure(measure) {
                        Some(m) => {
                            self.origin(Subject::Plot(i), *span);
                            exp.plots.push(PlotSpec { measure: m });
                        }
                        None => self.experiment_broken = true,
                    }
                }
                ExperimentStmt::Misplaced(m) => self.misplaced(m, "experiment"),
                ExperimentStmt::Junk(_) => {}
            }
        }
        self.s.experiment = Some(exp);
    }

    fn param_path(&mut self, path: &Spanned<String>) -> Option<ParamPath> {
        match path.node.parse::<ParamPath>() {
            Ok(p) => Some(p),
            Err(e) => {
                let help = match e.did_you_mean() {
                    Some(help) => help,
                    None => "paths are `seed`, `horizon`, `runs`, `tasks.count`, `tasks.respawn`, `knowledge.decay`, `knowledge.distance`, `map.moves` and `TEAM.count|start|speed|sensor|margins|margins.certain|margins.uncertain|weight|coordination|plan|strategy|strategy.SETTING` (LANGUAGE L2.4)".to_string(),
                };
                let d = Diagnostic::error(
                    "hgs::path",
                    format!("unknown parameter path `{}`", path.node),
                )
                .at(self.loc(path.span), "not a parameter")
                .with_help(help);
                self.error(d);
                None
            }
        }
    }

    fn vary(&mut self, v: &VaryStmt, i: usize) -> Option<Vary> {
        let path = self.param_path(&v.path);
        let values = match &v.over {
            VaryOver::List(items, span) => {
                if items.is_empty() {
                    let d = Diagnostic::error("hgs::sweep", "`vary` over an empty list")
                        .at(self.loc(*span), "no values")
                        .with_help("give the values to try, e.g. `[0, 0.2, 0.4]`");
                    self.error(d);
                    return None;
                }
                let mut out = Vec::with_capacity(items.len());
                for (k, item) in items.iter().enumerate() {
                    let value = self.value(item)?;
                    self.origin(Subject::VaryValue(i, k), item.span);
                    out.push(value);
                }
                out
            }
            VaryOver::Range { from, to, step } => self.sweep_range(from, to, step, i)?,
        };
        Some(Vary {
            path: path?,
            values,
        })
    }

    /// `a .. b step s`: every `a + k·s` up to `b` (inclusive within 1e-9 of a step), rounded
    /// to the decimals written, so that `0 .. 1 step 0.1` gives 0.3 and not 0.30000000000000004.
    fn sweep_range(
        &mut self,
        from: &NumberLit,
        to: &NumberLit,
        step: &NumberLit,
        i: usize,
    ) -> Option<Vec<Value>> {
        let (a, b, s) = (self.finite(from), self.finite(to), self.finite(step));
        let (a, b, s) = (a?, b?, s?);
        let range_span = from.span.join(step.span);
        if s == 0.0 {
            let d = Diagnostic::error(
                "hgs::sweep",
                "a sweep step of zero never reaches the end of the range",
            )
            .at(self.loc(step.span), "zero step")
            .with_help(format!(
                "give a step with the direction from {} to {}, e.g. `step 1`",
                format_number(a),
                format_number(b)
            ));
            self.error(d);
            return None;
        }
        if (b - a) * s < 0.0 {
            let d = Diagnostic::error(
                "hgs::sweep",
                format!(
                    "a step of {} never gets from {} to {}",
                    format_number(s),
                    format_number(a),
                    format_number(b)
                ),
            )
            .at(self.loc(step.span), "wrong sign")
            .with_help(format!(
                "use `step {}` to go from {} to {}",
                format_number(-s),
                format_number(a),
                format_number(b)
            ));
            self.error(d);
            return None;
        }
        let n = ((b - a) / s + 1e-9).floor() + 1.0;
        if !n.is_finite() || n > model::limits::MAX_SWEEP_POINTS as f64 {
            let d = Diagnostic::error(
                "hgs::sweep",
                format!(
                    "this range has more than {} values",
                    model::limits::MAX_SWEEP_POINTS
                ),
            )
            .at(self.loc(range_span), "too many values")
            .with_help("use a larger step");
            self.error(d);
            return None;
        }
        let decimals = match (from.decimals, to.decimals, step.decimals) {
            (Some(x), Some(y), Some(z)) => Some(x.max(y).max(z).min(15) as i32),
            _ => None,
        };
        let values = (0..n as u64)
            .map(|k| {
                let v = a + k as f64 * s;
                let v = match decimals {
                    Some(d) => {
                        let scale = 10f64.powi(d);
                        (v * scale).round() / scale
                    }
                    None => v,
                };
                Value::Number(v)
            })
            .collect::<Vec<_>>();
        for k in 0..values.len() {
            self.origin(Subject::VaryValue(i, k), range_span);
        }
        Some(values)
    }

    fn variant(&mut self, v: &VariantBlock, i: usize) -> Option<Variant> {
        let name = match &v.name {
            Some(BlockName::Str(n)) => {
                self.origin(Subject::Variant(i), v.frame.keyword.span.join(n.span));
                n.node.clone()
            }
            Some(BlockName::Bad(span)) => {
                let d = Diagnostic::error(
                    "hgs::structure",
                    "a variant's name must be a string in double quotes",
                )
                .at(self.loc(*span), "not a string")
                .with_help("write e.g. `variant \"benchmark\" { … }`");
                self.error(d);
                return None;
            }
            None => {
                let d = Diagnostic::error("hgs::structure", "this variant has no name")
                    .at(self.loc(v.frame.keyword.span), "a name in quotes goes after `variant`")
                    .with_help("write e.g. `variant \"benchmark\" { hunters.strategy = negotiation }`; tests refer to variants by name");
                self.error(d);
                return None;
            }
        };
        let mut sets = Vec::new();
        let mut ok = true;
        for st in &v.sets {
            let VariantStmt::Assign { path, values, .. } = st else {
                continue;
            };
            let p = self.param_path(path);
            let value = self.values(values);
            match (p, value) {
                (Some(p), Some(value)) => {
                    let span = values.first().map_or(path.span, |f| {
                        f.span.join(values.last().expect("non-empty").span)
                    });
                    self.origin(Subject::VariantSet(i, sets.len()), span);
                    sets.push((p, value));
                }
                _ => ok = false,
            }
        }
        ok.then_some(Variant { name, sets })
    }

    fn test(&mut self, t: &TestStmt) -> Option<TestSpec> {
        let alternative = match t.comparison.node.as_str() {
            ">" => Alternative::Greater,
            "<" => Alternative::Less,
            _ => Alternative::TwoSided,
        };
        let margin = match &t.by {
            None => TestMargin::Absolute(0.0),
            Some(v) => {
                let (value, fraction) = match &v.kind {
                    ValueKind::Percent(n) => (self.finite(n)? / 100.0, true),
                    ValueKind::Number(n) => (self.finite(n)?, false),
                    _ => unreachable!("the grammar gives a number or a percentage"),
                };
                if value < 0.0 {
                    let d = Diagnostic::error("hgs::test", "a test's margin D_0 is negative")
                        .at(self.loc(v.span), "negative")
                        .with_help("D_0 ≥ 0 is the least difference to show; the direction is `>` or `<` (MODEL M7.4)");
                    self.error(d);
                    return None;
                }
                if fraction {
                    TestMargin::FractionOfBaseline(value)
                } else {
                    TestMargin::Absolute(value)
                }
            }
        };
        let measure = match &t.measure {
            None => Measure::EtaTotal,
            Some(m) => self.measure(m)?,
        };
        Some(TestSpec {
            a: t.a.node.clone(),
            b: t.b.node.clone(),
            alternative,
            margin,
            measure,
        })
    }

    fn measure(&mut self, m: &Spanned<String>) -> Option<Measure> {
        if let Some(measure) = Measure::from_name(&m.node) {
            return Some(measure);
        }
        let names = Measure::ALL.map(|m| m.name().to_string());
        let help = match closest(&m.node, names.iter().cloned()) {
            Some(c) => format!("did you mean `{c}`?"),
            None => format!(
                "the measures are {}",
                names
                    .iter()
                    .map(|n| format!("`{n}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        };
        let d = Diagnostic::error("hgs::measure", format!("unknown measure `{}`", m.node))
            .at(self.loc(m.span), "not a measure")
            .with_help(help);
        self.error(d);
        None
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
    let mut l = Lowerer {
        source,
        base_dir: Path::new("."),
        diags: Vec::new(),
        s: model::validate::blank_scenario(""),
        map_broken: false,
        structure_ok: true,
        experiment_broken: false,
        syntax_ok: true,
        broken: &Default::default(),
        explained_misplaced: &Default::default(),
    };
    match l.values(lits) {
        Some(v) if l.diags.is_empty() => Ok(v),
        _ => Err(l.diags),
    }
}
