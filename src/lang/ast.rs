//! The spanned syntax tree of a `.hgs` file (LANGUAGE L1, L2), as the tolerant grammar reads
//! it. Every node keeps its byte span so that lowering can point at exactly what is wrong.
//!
//! Statements that did not parse are kept as [`Junk`] (their syntax diagnostic is made when
//! the tree is built); blocks in the wrong place are kept as [`Misplaced`]. Nothing here
//! checks meaning: that is [`super::lower`]'s job.

use crate::diagnostic::Span;

/// A piece of text with its span.
#[derive(Debug, Clone, PartialEq)]
pub struct Spanned<T> {
    pub node: T,
    pub span: Span,
}

impl<T> Spanned<T> {
    pub fn new(node: T, span: Span) -> Spanned<T> {
        Spanned { node, span }
    }
}

/// A whole file: its top-level items in order.
#[derive(Debug, Clone, Default)]
pub struct File {
    pub items: Vec<TopItem>,
    /// Start offsets of the settings that a syntax error cuts short on their own line (e.g.
    /// `start (1 1)` reads as `start` and broken text): lowering skips them, so that the
    /// syntax error is not followed by a second, misleading error about the same setting.
    pub broken_settings: std::collections::HashSet<usize>,
    /// Start offsets of the misplaced blocks that a syntax error already explains (a block
    /// of the scenario inside another because that one's `}` is missing): lowering skips
    /// them without a diagnostic of their own.
    pub explained_misplaced: std::collections::HashSet<usize>,
}

#[derive(Debug, Clone)]
pub enum TopItem {
    Scenario(ScenarioBlock),
    Experiment(ExperimentBlock),
    Misplaced(Misplaced),
    /// Text that is not an item (its syntax diagnostic is already made).
    Junk(Span),
}

/// How a block ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Close {
    /// Its `}`.
    Brace(Span),
    /// The file ended first.
    Missing,
}

/// What every block has: the keyword that opens it, its `{` and how it ends.
#[derive(Debug, Clone)]
pub struct Frame {
    /// The keyword (`scenario`, `hunters`, …) as written.
    pub keyword: Spanned<String>,
    pub open: Span,
    pub close: Close,
    /// From the keyword to the closing brace.
    pub span: Span,
}

/// The name after `scenario` or `variant`.
#[derive(Debug, Clone)]
pub enum BlockName {
    /// A string, escapes resolved.
    Str(Spanned<String>),
    /// Something else before the `{` (e.g. a bare word or an unterminated string).
    Bad(Span),
}

#[derive(Debug, Clone)]
pub struct ScenarioBlock {
    pub frame: Frame,
    pub name: Option<BlockName>,
    /// `extends "base.hgs"` after the name: the base this scenario builds on.
    pub extends: Option<Extends>,
    pub stmts: Vec<ScenarioStmt>,
}

/// `extends "path"` in a scenario's header (docs/language.md, "Sharing a base").
#[derive(Debug, Clone)]
pub struct Extends {
    pub keyword: Span,
    /// The base's path; `None` when nothing follows `extends`.
    pub path: Option<BlockName>,
    /// From the keyword to the end of the path.
    pub span: Span,
}

#[derive(Debug, Clone)]
pub enum ScenarioStmt {
    Map(MapBlock),
    /// `tasks { … }` or `knowledge { … }`.
    Settings(SettingsBlock),
    Team(TeamBlock),
    Setting(Setting),
    Misplaced(Misplaced),
    Junk(Span),
}

/// A block of generic settings: `tasks`, `knowledge`, or a strategy's settings.
#[derive(Debug, Clone)]
pub struct SettingsBlock {
    pub frame: Frame,
    pub stmts: Vec<SettingsStmt>,
}

#[derive(Debug, Clone)]
pub enum SettingsStmt {
    Setting(Setting),
    Misplaced(Misplaced),
    Junk(Span),
}

#[derive(Debug, Clone)]
pub struct TeamBlock {
    pub frame: Frame,
    pub stmts: Vec<TeamStmt>,
}

#[derive(Debug, Clone)]
pub enum TeamStmt {
    Strategy(StrategyStmt),
    Setting(Setting),
    Misplaced(Misplaced),
    Junk(Span),
}

/// `strategy NAME` or `strategy NAME { settings }` (LANGUAGE L2.2).
#[derive(Debug, Clone)]
pub struct StrategyStmt {
    pub keyword: Span,
    pub name: Spanned<String>,
    pub settings: Option<SettingsBlock>,
    pub span: Span,
}

#[derive(Debug, Clone)]
pub struct MapBlock {
    pub frame: Frame,
    pub stmts: Vec<MapStmt>,
}

/// A map statement (LANGUAGE L2.1).
#[derive(Debug, Clone)]
pub enum MapStmt {
    Size {
        width: NumberLit,
        height: NumberLit,
        span: Span,
    },
    Wall {
        from: PointLit,
        to: PointLit,
        width: Option<NumberLit>,
        span: Span,
    },
    Block {
        from: PointLit,
        to: PointLit,
        span: Span,
    },
    Room {
        from: PointLit,
        to: PointLit,
        doors: Vec<PointLit>,
        span: Span,
    },
    Free {
        from: PointLit,
        to: PointLit,
        span: Span,
    },
    Scatter {
        count: NumberLit,
        min: NumberLit,
        max: NumberLit,
        span: Span,
    },
    File {
        path: Spanned<String>,
        span: Span,
    },
    /// `ascii """…"""`: the text between the quotes and where it starts.
    Ascii {
        text: Spanned<String>,
        span: Span,
    },
    Setting(Setting),
    Misplaced(Misplaced),
    Junk(Span),
}

#[derive(Debug, Clone)]
pub struct ExperimentBlock {
    pub frame: Frame,
    /// An experiment takes no name; kept to say so.
    pub name: Option<BlockName>,
    pub stmts: Vec<ExperimentStmt>,
}

#[derive(Debug, Clone)]
pub enum ExperimentStmt {
    Vary(VaryStmt),
    Variant(VariantBlock),
    Test(TestStmt),
    Plot {
        measure: Spanned<String>,
        span: Span,
    },
    Setting(Setting),
    Misplaced(Misplaced),
    Junk(Span),
}

/// `vary PATH over [v, …]` or `vary PATH over a .. b step s` (LANGUAGE L2.5).
#[derive(Debug, Clone)]
pub struct VaryStmt {
    pub path: Spanned<String>,
    pub over: VaryOver,
    pub span: Span,
}

#[derive(Debug, Clone)]
pub enum VaryOver {
    List(Vec<ValueLit>, Span),
    Range {
        from: NumberLit,
        to: NumberLit,
        step: NumberLit,
    },
}

/// `variant "name" { PATH = VALUE … }`.
#[derive(Debug, Clone)]
pub struct VariantBlock {
    pub frame: Frame,
    pub name: Option<BlockName>,
    pub sets: Vec<VariantStmt>,
}

#[derive(Debug, Clone)]
pub enum VariantStmt {
    Assign {
        path: Spanned<String>,
        values: Vec<ValueLit>,
        span: Span,
    },
    Junk(Span),
}

/// `test paired "a" > "b" [by D0] [on MEASURE]`.
#[derive(Debug, Clone)]
pub struct TestStmt {
    pub a: Spanned<String>,
    /// `>`, `<` or `!=`.
    pub comparison: Spanned<String>,
    pub b: Spanned<String>,
    pub by: Option<ValueLit>,
    pub measure: Option<Spanned<String>>,
    pub span: Span,
}

/// A generic setting: `name value*`.
#[derive(Debug, Clone)]
pub struct Setting {
    pub name: Spanned<String>,
    pub values: Vec<ValueLit>,
    pub span: Span,
}

impl Setting {
    /// The span of the values, or of the name when there are none.
    pub fn values_span(&self) -> Span {
        match (self.values.first(), self.values.last()) {
            (Some(a), Some(b)) => a.span.join(b.span),
            _ => self.name.span,
        }
    }
}

/// A block in the wrong place or with an unknown name, skipped as a whole.
#[derive(Debug, Clone)]
pub struct Misplaced {
    pub name: Spanned<String>,
    pub span: Span,
    /// Whether its `}` was found before the end of the file.
    pub closed: bool,
}

/// A number as written; `value` may be infinite for literals beyond f64 (a diagnostic later).
#[derive(Debug, Clone, PartialEq)]
pub struct NumberLit {
    pub value: f64,
    pub span: Span,
    /// Digits after the decimal point as written (`None` with an exponent), used to round
    /// sweep values (`0 .. 1 step 0.1` gives `0.3`, not `0.30000000000000004`).
    pub decimals: Option<u32>,
}

/// `(x, y)` as written, coordinates not yet checked to be whole.
#[derive(Debug, Clone, PartialEq)]
pub struct PointLit {
    pub x: NumberLit,
    pub y: NumberLit,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ValueLit {
    pub kind: ValueKind,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ValueKind {
    Number(NumberLit),
    /// `15%`: the number as written (15), not yet divided by 100.
    Percent(NumberLit),
    Str(String),
    Point(PointLit),
    Range(NumberLit, NumberLit),
    Word(String),
    List(Vec<ValueLit>),
}
