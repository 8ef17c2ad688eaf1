//! The settings registry: every setting of a scenario and an experiment, declared once.
//!
//! One row of [`SETTINGS`] gives a setting's name and aliases, the block it is written in
//! (and for team settings, which teams accept it), the kind and range of its value, its
//! default, the parameter path `vary`/`variant`/`--set` write (LANGUAGE L2.4), and a one-line
//! description. Everything that names settings reads this table: path parsing and printing
//! ([`super::param`]), the lowering's lists of known settings and "did you mean" help, the
//! shapes that syntax messages report, `docs/settings.md` (generated, checked by a test), and
//! the grammar's keyword list (checked by a test). A row also says how a value is judged
//! beyond its kind (its [`Check`]: the words of its help and its [`Rule`]s), where it is kept
//! (its [`Field`]: the typed scenario field the engine reads, through a getter and a setter,
//! or by name), what `--explain` writes when it is unset ([`Absent`]), and, for a strategy's
//! setting, whether both teams of the strategy hold it the same (`shared`); the one generic
//! application of a value, [`super::set::apply`], and `--explain` read those.
//!
//! The strategies a team block may name are [`STRATEGIES`], with their settings: the
//! declaring columns of the one row per rule in `src/strategy/table.rs`, whose constructor
//! columns `crate::strategy::registry` reads (see that file: the model compiles no rule).
//! [`all`] is every setting, the strategies' included.

use super::limits::*;
use super::param::{format_number, ParamPath, TeamParam, Value};
use super::{
    defaults, DistanceKind, Footprint, Margins, Moves, NegotiationSpec, PlanOn, Role, Scenario,
    Start, StrategySpec, TeamSpec, TieBreak,
};

/// The block a setting is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Block {
    Scenario,
    Tasks,
    Knowledge,
    Map,
    /// A team block (`hunters`, `gatherers`, `generalists`); [`Setting::teams`] says which.
    Team,
    /// `strategy NAME { … }`, the settings of one strategy.
    Strategy(&'static str),
    Experiment,
}

impl Block {
    /// The block's word as the parser names its contexts (`team` and `strategy` for every
    /// team and strategy).
    pub fn word(self) -> &'static str {
        match self {
            Block::Scenario => "scenario",
            Block::Tasks => "tasks",
            Block::Knowledge => "knowledge",
            Block::Map => "map",
            Block::Team => "team",
            Block::Strategy(_) => "strategy",
            Block::Experiment => "experiment",
        }
    }

    /// The block in the user's words, as in "a setting of the `tasks` block".
    pub fn describe(self) -> String {
        match self {
            Block::Team => "a team block (`hunters`, `gatherers`, `generalists`)".to_string(),
            Block::Strategy(name) => format!("`strategy {name} {{ … }}`"),
            other => format!("the `{}` block", other.word()),
        }
    }
}

/// The kind of value a setting takes, with its range where it has one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// A whole number in `min ..= max`.
    Whole { min: u64, max: u64 },
    /// A number in `min ..= max` (a lower bound of 0 may be exclusive: see the doc line).
    Number {
        min: f64,
        max: f64,
        unit: &'static str,
    },
    /// A number of time units, or `off`.
    TimeOrOff,
    /// A number in `min ..= max`, or `off` (none).
    NumberOrOff {
        min: f64,
        max: f64,
        unit: &'static str,
    },
    /// A significance level in (0, 1), as a number or a percentage.
    Level,
    /// `on` or `off` (a bare setting means `on`).
    Switch,
    /// One of the listed words (or numbers, for `moves`).
    Choice(&'static [&'static str]),
    /// Cells `(x, y)`, written one after another.
    Cells,
    /// `border`, `random`, or cells.
    Start,
    /// A range `a .. b`, each end in `min ..= max`.
    Range {
        min: f64,
        max: f64,
        unit: &'static str,
    },
    /// Exactly `count` numbers, one after another, each in `0 ..= max`.
    Numbers { count: usize, max: f64 },
    /// Exactly this many fractions in [0, 1] (numbers or percentages).
    Fractions(usize),
    /// A strategy's name, from [`STRATEGIES`], with an optional block of its settings.
    Strategy,
}

impl Kind {
    /// The most values the setting takes and what one of them is, for syntax messages
    /// ("expected a number"); `None` for `strategy`, which has a statement of its own.
    pub fn shape(self) -> Option<(usize, &'static str)> {
        Some(match self {
            Kind::Whole { .. }
            | Kind::Number { .. }
            | Kind::NumberOrOff { .. }
            | Kind::TimeOrOff
            | Kind::Level => (1, "a number"),
            Kind::Switch => (1, "`on` or `off`"),
            Kind::Choice(["path", "euclidean"]) => (1, "`path` or `euclidean`"),
            Kind::Choice(["4", "8"]) => (1, "`4` or `8`"),
            Kind::Choice(["board", "true"]) => (1, "`board` or `true`"),
            Kind::Choice(["disc", "platform", "square"]) => (1, "`disc`, `platform` or `square`"),
            Kind::Choice(["index", "random"]) => (1, "`index` or `random`"),
            Kind::Choice(_) => (1, "a word"),
            Kind::Cells | Kind::Start => (usize::MAX, "a point `(x, y)`"),
            Kind::Range { .. } => (1, "a range `a .. b`"),
            Kind::Numbers { count: n, .. } | Kind::Fractions(n) => (n, "a number"),
            Kind::Strategy => return None,
        })
    }

    /// The kind and range in words, for documentation and hover help.
    pub fn describe(self) -> String {
        use super::param::format_number as n;
        match self {
            Kind::Whole { min, max } => format!("whole number, {min} ..= {max}"),
            Kind::Number { min, max, unit: "" } => {
                format!("number, {} ..= {}", n(min), n(max))
            }
            Kind::Number { min, max, unit } => format!("number, {} ..= {} {unit}", n(min), n(max)),
            Kind::TimeOrOff => format!(
                "number of time units, {} ..= {}, or `off`",
                n(MIN_TIME),
                n(MAX_HORIZON)
            ),
            Kind::NumberOrOff { min, max, unit } => {
                format!("number, {} ..= {} {unit}, or `off`", n(min), n(max))
            }
            Kind::Level => "number or percentage, strictly between 0 and 1".to_string(),
            Kind::Switch => "`on` or `off` (alone: `on`)".to_string(),
            Kind::Choice(words) => words
                .iter()
                .map(|w| format!("`{w}`"))
                .collect::<Vec<_>>()
                .join(" or "),
            Kind::Cells => "cells `(x, y)`, one after another".to_string(),
            Kind::Start => {
                "`border`, `random`, one cell `(x, y)` or one cell per agent".to_string()
            }
            Kind::Range { .. } => "range `a .. b`".to_string(),
            Kind::Numbers { count: k, .. } => format!("{k} numbers ≥ 0"),
            Kind::Fractions(k) => format!("{k} fractions, 0 ..= 1 (numbers or percentages)"),
            Kind::Strategy => format!(
                "strategy name: {}",
                STRATEGIES
                    .iter()
                    .map(|s| format!("`{}`", s.name))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
    }
}

/// A refusal beyond a kind's shape and range, with the words of its message (LANGUAGE L3.2).
/// A row's rules are tried in order, after its value is read as a number (for numeric kinds)
/// and before the kind's range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// A negative number is refused (`hgs::negative`) with this help.
    NotNegative(&'static str),
    /// Zero is refused with a message of its own: "`NAME` is zero: {means}".
    NotZero {
        code: &'static str,
        means: &'static str,
        label: &'static str,
        help: &'static str,
    },
    /// A span of time: positive (else `code`, with `help`) and at least one tick.
    TimeSpan {
        code: &'static str,
        help: &'static str,
    },
    /// Out of the kind's range is "`NAME` must be at least MIN", with this help.
    AtLeast(&'static str),
    /// A fraction from 0 to 1 (a number or a percentage) of what `of` says.
    FractionOf(&'static str),
    /// `off` (or `none`) only for `teams`; another team's is "`NAME` is off, but TEAM {but}".
    OffOnlyFor {
        teams: &'static [Role],
        but: &'static str,
        label: &'static str,
        help: &'static str,
    },
    /// A range whose ends messages name (`R_c .. R_u`), each end checked by the kind's
    /// bounds, a ≤ b left to the cross-setting checks.
    Ends(&'static str, &'static str),
    /// Why a team outside [`Setting::teams`] has no such setting, and what to do instead.
    NotFor {
        why: &'static str,
        help: &'static str,
    },
}

/// How a value is judged beyond its kind: what help says to write, and the row's rules.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Check {
    /// What to write, as help says it after "write ": "a number of cells per time unit, e.g.
    /// `1`". Empty: the kind's own words.
    pub example: &'static str,
    pub rules: &'static [Rule],
}

impl Check {
    /// No rules; help in the kind's words (the settings of rules kept by name).
    pub const PLAIN: Check = Check {
        example: "",
        rules: &[],
    };
}

/// Where a setting's value is kept: a typed field of the scenario the engine reads, reached
/// through a getter and a setter over checked values (see `super::set::check` for the
/// canonical form each kind gives), or a list of values kept by name.
#[derive(Clone, Copy)]
pub enum Field {
    /// A field of the scenario (its tasks, knowledge or map).
    Scenario {
        get: fn(&Scenario) -> Option<Value>,
        set: fn(&mut Scenario, &Value),
    },
    /// A field of a team.
    Team {
        get: fn(&TeamSpec) -> Option<Value>,
        set: fn(&mut TeamSpec, &Value),
    },
    /// A field of the team's strategy (of its `StrategySpec` variant).
    Strategy {
        get: fn(&StrategySpec) -> Option<Value>,
        set: fn(&mut StrategySpec, &Value),
    },
    /// Kept by name: in `TeamSpec::named` for a team setting, in `StrategySpec::Named` for a
    /// strategy's; its reader applies the row's default when it is unset.
    Named,
    /// Not kept in the scenario: the experiment block's own settings, which its lowering reads.
    Experiment,
}

impl std::fmt::Debug for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Field::Scenario { .. } => "Field::Scenario",
            Field::Team { .. } => "Field::Team",
            Field::Strategy { .. } => "Field::Strategy",
            Field::Named => "Field::Named",
            Field::Experiment => "Field::Experiment",
        })
    }
}

/// What `check --explain` writes for a setting whose getter has no value.
#[derive(Debug, Clone, Copy)]
pub enum Absent {
    /// Nothing (an empty list, a footprint without a sensor).
    Omitted,
    /// This comment in its place.
    Comment(&'static str),
    /// "NAME: by default DEFAULT", from the row.
    Default,
    /// A comment made from the scenario (a default that depends on the map).
    Computed(fn(&Scenario) -> String),
}

/// What a setting's parameter path is.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// A path of its own (`seed`, `tasks.count`): `ParamPath::Setting` of its block and name.
    Fixed,
    /// `TEAM.<…>` for each team in [`Setting::teams`].
    Team,
    /// `TEAM.strategy.NAME` for a team whose strategy has the setting.
    StrategySetting,
    /// No path: only written in its block (the experiment's own settings).
    None,
}

/// One setting.
#[derive(Debug, Clone)]
pub struct Setting {
    /// The word that starts it in its block; for a setting reached by path only, the path's
    /// tail (`margins.certain`).
    pub name: &'static str,
    /// Other spellings accepted wherever the name is (LANGUAGE L1's Greek letters).
    pub aliases: &'static [&'static str],
    pub block: Block,
    /// The teams whose blocks (or paths) accept it; for other blocks, empty.
    pub teams: &'static [Role],
    /// Whether it is written in its block; `false`: only through its path.
    pub in_block: bool,
    pub kind: Kind,
    /// The default, in `.hgs` syntax or words (LANGUAGE L2.3).
    pub default: &'static str,
    pub target: Target,
    /// One line: what it means, with the model rule it belongs to.
    pub doc: &'static str,
    /// How a value is judged beyond its kind.
    pub check: Check,
    /// Where the value is kept.
    pub field: Field,
    /// What `--explain` writes when the field has no value.
    pub absent: Absent,
    /// A strategy setting whose value both teams that use the strategy must hold the same
    /// (set on one, it applies to both; given differently by both, it is an error).
    pub shared: bool,
}

impl Setting {
    /// Whether `word` is this setting's name or one of its aliases.
    pub(crate) fn is_called(&self, word: &str) -> bool {
        self.name == word || self.aliases.contains(&word)
    }

    /// The spellings a typo is compared with: the name, each alias, and each Greek alias in
    /// Latin letters (`mu` for `μ`), each with the alias it stands for.
    pub(crate) fn spellings(&self) -> Vec<(&'static str, Option<&'static str>)> {
        let mut out = vec![(self.name, None)];
        for &alias in self.aliases {
            out.push((alias, Some(alias)));
            if let Some((_, latin)) = LATIN.iter().find(|(greek, _)| *greek == alias) {
                out.push((latin, Some(alias)));
            }
        }
        out
    }

    /// Whether a block of `role` accepts it (always, for settings outside team blocks).
    pub(crate) fn accepted_by(&self, role: Role) -> bool {
        self.block != Block::Team || self.teams.contains(&role)
    }

    /// The parameter path of this setting for `role` (ignored for settings outside team and
    /// strategy blocks); `None` for settings without a path.
    pub fn path(&self, role: Role) -> Option<ParamPath> {
        match &self.target {
            Target::Fixed => Some(ParamPath::Setting(self.block, self.name)),
            Target::Team => Some(ParamPath::Team(role, TeamParam::Setting(self.name))),
            Target::StrategySetting => Some(ParamPath::Team(
                role,
                TeamParam::StrategySetting(self.name.to_string()),
            )),
            Target::None => None,
        }
    }

    /// Its path as text, with `team` as the first segment of team paths.
    pub(crate) fn path_text(&self, team: &str) -> Option<String> {
        match &self.target {
            Target::Fixed if self.block == Block::Scenario => Some(self.name.to_string()),
            Target::Fixed => Some(format!("{}.{}", self.block.word(), self.name)),
            Target::Team => Some(format!("{team}.{}", self.name)),
            Target::StrategySetting => Some(format!("{team}.strategy.{}", self.name)),
            Target::None => None,
        }
    }

    /// The value `strategy` holds for this setting of it (`None`: unset, or not its rule's).
    pub(crate) fn strategy_value(&self, strategy: &StrategySpec) -> Option<Value> {
        match self.field {
            Field::Strategy { get, .. } => get(strategy),
            Field::Named => strategy.value(self.name).cloned(),
            _ => None,
        }
    }

    /// Makes `strategy` hold `value` (a checked value, or `None`: unset) for this setting.
    pub(crate) fn set_strategy_value(&self, strategy: &mut StrategySpec, value: Option<&Value>) {
        match (self.field, strategy, value) {
            (Field::Strategy { set, .. }, strategy, Some(v)) => set(strategy, v),
            (Field::Named, StrategySpec::Named { values, .. }, Some(v)) => {
                match values.iter_mut().find(|(n, _)| *n == self.name) {
                    Some(slot) => slot.1 = v.clone(),
                    None => values.push((self.name, v.clone())),
                }
            }
            (Field::Named, StrategySpec::Named { values, .. }, None) => {
                values.retain(|(n, _)| *n != self.name)
            }
            _ => {}
        }
    }

    /// Its path as documentation writes it: `TEAM.` for any team.
    pub(crate) fn path_pattern(&self) -> Option<String> {
        self.path_text("TEAM")
    }
}

/// Greek aliases as a user without the key would type them.
const LATIN: &[(&str, &str)] = &[("μ", "mu"), ("µ", "mu"), ("ρ", "rho"), ("τ", "tau")];

const ALL_TEAMS: &[Role] = &[Role::Hunters, Role::Gatherers, Role::Generalists];
const GATHERING: &[Role] = &[Role::Gatherers, Role::Generalists];
const SPECIALISTS: &[Role] = &[Role::Hunters, Role::Gatherers];

/// Help for a negative margin, shared by the margins and their parts.
const MARGINS_NOT_NEGATIVE: &str =
    "margins are radii in cells ≥ 0 (docs/model.md, “Margins, counters and expected gain”)";

/// Every setting, in the order `check --explain` and `docs/settings.md` write them.
pub(crate) static SETTINGS: &[Setting] = &[
    // ---------------------------------------------------------------- scenario
    Setting {
        name: "seed",
        aliases: &[],
        block: Block::Scenario,
        teams: &[],
        in_block: true,
        kind: Kind::Whole { min: 0, max: MAX_SEED },
        default: "1",
        target: Target::Fixed,
        doc: "The scenario seed s; run k draws from its own stream of (s, k) (docs/model.md, “Runs, seeds and statistics”).",
        check: Check { example: "a whole number ≥ 0, e.g. `2021`", rules: &[] },
        field: Field::Scenario {
            get: |s| Some(Value::Number(s.seed as f64)),
            set: |s, v| s.seed = v.number() as u64,
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "horizon",
        aliases: &["τ"],
        block: Block::Scenario,
        teams: &[],
        in_block: true,
        kind: Kind::Number { min: MIN_TIME, max: MAX_HORIZON, unit: "time units" },
        default: "1000",
        target: Target::Fixed,
        doc: "The mission's horizon T = τ_max in time units; the mission stops there (docs/model.md, “Space and time”).",
        check: Check { example: "a number of time units, e.g. `1000`", rules: &[Rule::TimeSpan { code: "hgs::range", help: "the horizon is a positive number of time units" }] },
        field: Field::Scenario {
            get: |s| Some(Value::Number(s.horizon)),
            set: |s, v| s.horizon = v.number(),
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "runs",
        aliases: &[],
        block: Block::Scenario,
        teams: &[],
        in_block: true,
        kind: Kind::Whole { min: 1, max: u32::MAX as u64 },
        default: "100",
        target: Target::Fixed,
        doc: "How many missions `hgsim run` runs, run k with its own seed (docs/model.md, “Runs, seeds and statistics”).",
        check: Check { example: "a whole number of runs ≥ 1, e.g. `200`", rules: &[Rule::NotZero { code: "hgs::runs", means: "nothing would be run", label: "zero runs", help: "give at least one run, e.g. `200` as in the paper's Section 4" }] },
        field: Field::Scenario {
            get: |s| Some(Value::Number(s.runs as f64)),
            set: |s, v| s.runs = v.number() as u32,
        },
        absent: Absent::Omitted,
        shared: false,
    },
    // ---------------------------------------------------------------- map
    Setting {
        name: "moves",
        aliases: &[],
        block: Block::Map,
        teams: &[],
        in_block: true,
        kind: Kind::Choice(&["4", "8"]),
        default: "4",
        target: Target::Fixed,
        doc: "4-connected moves, or 8-connected octile moves (docs/model.md, “Space and time”).",
        check: Check { example: "`4` for 4-connected moves (the default) or `8` for 8-connected octile moves (docs/model.md, “Space and time”)", rules: &[] },
        field: Field::Scenario {
            get: |s| Some(Value::Number(s.map.moves.count() as f64)),
            set: |s, v| s.map.moves = if v.number() == 8.0 { Moves::Eight } else { Moves::Four },
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting { name: "density", aliases: &[], block: Block::Map, teams: &[], in_block: true, kind: Kind::NumberOrOff { min: 0.0, max: 1.0, unit: "of the cells (or a percentage)" }, default: "off", target: Target::Fixed,
        doc: "Each `scatter` stops at the first block that makes obstacles cover this fraction of the map's cells, its N blocks the most it draws; the same draws as without it, so sparser maps are parts of denser ones (docs/language.md, “The map”).",
        check: Check { example: "a fraction of the map's cells, e.g. `15%` or `0.15`, or `off`", rules: &[Rule::FractionOf(" of the map's cells")] },
        field: Field::Scenario {
            get: |s| s.map.density.map(Value::Percent),
            set: |s, v| s.map.density = v.number_or_off(),
        },
        absent: Absent::Omitted,
        shared: false,
    },
    // ---------------------------------------------------------------- tasks
    Setting {
        name: "count",
        aliases: &[],
        block: Block::Tasks,
        teams: &[],
        in_block: true,
        kind: Kind::Whole { min: 0, max: u32::MAX as u64 },
        default: "25",
        target: Target::Fixed,
        doc: "m, the number of tasks on the map (docs/model.md, “Tasks”).",
        check: Check { example: "a whole number, e.g. `25`", rules: &[] },
        field: Field::Scenario {
            get: |s| Some(Value::Number(s.tasks.count as f64)),
            set: |s, v| s.tasks.count = v.number() as u32,
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "respawn",
        aliases: &[],
        block: Block::Tasks,
        teams: &[],
        in_block: true,
        kind: Kind::Switch,
        default: "on",
        target: Target::Fixed,
        doc: "The perpetual mode: a gathered task reappears at a random free cell, so there are always m (docs/model.md, “Tasks”).",
        check: Check { example: "`on` (or nothing) for the perpetual mode, `off` to end the mission when all tasks are gathered", rules: &[] },
        field: Field::Scenario {
            get: |s| Some(Value::switch(s.tasks.respawn)),
            set: |s, v| s.tasks.respawn = v.word() == "on",
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "place",
        aliases: &[],
        block: Block::Tasks,
        teams: &[],
        in_block: true,
        kind: Kind::Cells,
        default: "none: every task at a random free cell",
        target: Target::Fixed,
        doc: "Cells of the first tasks, placed as written; the rest and every respawn are drawn (docs/model.md, “Tasks”).",
        check: Check { example: "one cell `(x, y)` per placed task, e.g. `place (3, 4) (10, 2)`", rules: &[] },
        field: Field::Scenario {
            get: |s| (!s.tasks.place.is_empty()).then(|| Value::points_of(&s.tasks.place)),
            set: |s, v| s.tasks.place = v.points(),
        },
        absent: Absent::Omitted,
        shared: false,
    },
    // ---------------------------------------------------------------- knowledge
    Setting {
        name: "decay",
        aliases: &[],
        block: Block::Knowledge,
        teams: &[],
        in_block: true,
        kind: Kind::TimeOrOff,
        default: "off",
        target: Target::Fixed,
        doc: "D: a cell not observed for D time units becomes unknown again (docs/model.md, “Tasks”).",
        check: Check { example: "a number of time units, e.g. `500` (or `off` for permanent knowledge)", rules: &[Rule::TimeSpan { code: "hgs::decay", help: "the decay D is the time after which an unobserved cell becomes unknown again, at least one tick (docs/model.md, “Tasks”); leave it out (or write `off`) for permanent knowledge" }] },
        field: Field::Scenario {
            get: |s| s.knowledge.decay.map(Value::Number),
            set: |s, v| s.knowledge.decay = v.number_or_off(),
        },
        absent: Absent::Comment("no decay: knowledge is permanent (write `decay D` to let it fade)"),
        shared: false,
    },
    Setting {
        name: "distance",
        aliases: &[],
        block: Block::Knowledge,
        teams: &[],
        in_block: true,
        kind: Kind::Choice(&["path", "euclidean"]),
        default: "path",
        target: Target::Fixed,
        doc: "The distance decisions use: shortest path length, or Euclidean (still infinite without a path) (docs/model.md, “Margins, counters and expected gain”, M9.10).",
        check: Check { example: "", rules: &[] },
        field: Field::Scenario {
            get: |s| Some(Value::Word(s.knowledge.distance.name().into())),
            set: |s, v| s.knowledge.distance = if v.word() == "euclidean" { DistanceKind::Euclidean } else { DistanceKind::Path },
        },
        absent: Absent::Omitted,
        shared: false,
    },
    // ---------------------------------------------------------------- teams
    Setting {
        name: "count",
        aliases: &[],
        block: Block::Team,
        teams: ALL_TEAMS,
        in_block: true,
        kind: Kind::Whole { min: 0, max: MAX_TEAM_COUNT as u64 },
        default: "hunters 4, gatherers 2, generalists 6",
        target: Target::Team,
        doc: "How many agents the team has (n_h, n_g).",
        check: Check { example: "a whole number of agents, e.g. `4`", rules: &[] },
        field: Field::Team {
            get: |t| Some(Value::Number(t.count as f64)),
            set: |t, v| t.count = v.number() as u32,
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "start",
        aliases: &[],
        block: Block::Team,
        teams: ALL_TEAMS,
        in_block: true,
        kind: Kind::Start,
        default: "border",
        target: Target::Team,
        doc: "Where agents start: distinct random border cells, random cells, or given cells (docs/model.md, “Tasks”, M9.2).",
        check: Check { example: "`border` (the default), `random`, one cell `(x, y)` for all agents, or one cell per agent", rules: &[] },
        field: Field::Team {
            get: |t| Some(match &t.start { Start::Border => Value::Word("border".into()), Start::Random => Value::Word("random".into()), Start::Cells(c) => Value::points_of(c) }),
            set: |t, v| t.start = match v { Value::Word(w) if w == "border" => Start::Border, Value::Word(_) => Start::Random, cells => Start::Cells(cells.points()) },
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "speed",
        aliases: &[],
        block: Block::Team,
        teams: ALL_TEAMS,
        in_block: true,
        kind: Kind::Number { min: MIN_SPEED, max: MAX_SPEED, unit: "cells per time unit" },
        default: "1",
        target: Target::Team,
        doc: "Cells per time unit; a step takes 1/speed, rounded to ticks (docs/model.md, “Space and time”, M9.11).",
        check: Check { example: "a number of cells per time unit, e.g. `1`", rules: &[Rule::NotNegative("a speed is a positive number of cells per time unit"), Rule::NotZero { code: "hgs::speed", means: "these agents would never move", label: "zero speed", help: "give a positive number of cells per time unit, e.g. `1` (one step per time unit)" }] },
        field: Field::Team {
            get: |t| Some(Value::Number(t.speed)),
            set: |t, v| t.speed = v.number(),
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "sensor",
        aliases: &[],
        block: Block::Team,
        teams: ALL_TEAMS,
        in_block: true,
        kind: Kind::NumberOrOff { min: 0.0, max: MAX_RADIUS, unit: "cells" },
        default: "hunters 3, gatherers off, generalists 3",
        target: Target::Team,
        doc: "Sensor radius r in cells, or `off`; gatherers given one reveal cells but detect no task (docs/model.md, “Knowledge: the shared board”, M2.4, M2.5).",
        check: Check { example: "a radius in cells, e.g. `3` (or `off`: no sensor, gatherers only)", rules: &[Rule::OffOnlyFor { teams: &[Role::Gatherers], but: "find tasks by sensing", label: "no sensor", help: "only gatherers may go without a sensor (docs/model.md, “Knowledge: the shared board”); give a radius in cells, e.g. `3`" }, Rule::NotNegative("a sensor radius is a number of cells ≥ 0")] },
        field: Field::Team {
            get: |t| Some(t.sensor.map_or(Value::Word("off".into()), Value::Number)),
            set: |t, v| t.sensor = v.number_or_off(),
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "footprint",
        aliases: &[],
        block: Block::Team,
        teams: ALL_TEAMS,
        in_block: true,
        kind: Kind::Choice(&["disc", "platform", "square"]),
        default: "disc",
        target: Target::Team,
        doc: "The cells a sensor observes: `disc` d ≤ r in line of sight, `platform` d < r with no line of sight (the authors' platform), `square` max(|dx|, |dy|) ≤ r with no line of sight (docs/model.md, “Knowledge: the shared board”, M2.4).",
        check: Check { example: "", rules: &[] },
        field: Field::Team {
            get: |t| (t.sensor.is_some() || t.footprint != Footprint::default()).then(|| Value::Word(t.footprint.name().into())),
            set: |t, v| t.footprint = Footprint::ALL.into_iter().find(|f| f.name() == v.word()).unwrap_or_default(),
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "margins",
        aliases: &[],
        block: Block::Team,
        teams: ALL_TEAMS,
        in_block: true,
        kind: Kind::Range { min: 0.0, max: MAX_RADIUS, unit: "cells" },
        default: "hunters 10 .. 110, gatherers 30 .. 40, generalists 30 .. 110",
        target: Target::Team,
        doc: "The certainty and uncertainty radii R_c .. R_u, with R_c ≤ R_u (docs/model.md, “Margins, counters and expected gain”).",
        check: Check { example: "the certainty and uncertainty radii as a range, e.g. `10 .. 110`", rules: &[Rule::Ends("R_c", "R_u"), Rule::NotNegative(MARGINS_NOT_NEGATIVE)] },
        field: Field::Team {
            get: |t| Some(Value::Range(t.margins.certain, t.margins.uncertain)),
            set: |t, v| if let Value::Range(c, u) = v { t.margins = Margins { certain: *c, uncertain: *u } },
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "margins.certain",
        aliases: &[],
        block: Block::Team,
        teams: ALL_TEAMS,
        in_block: false,
        kind: Kind::Number { min: 0.0, max: MAX_RADIUS, unit: "cells" },
        default: "hunters 10, gatherers 30, generalists 30",
        target: Target::Team,
        doc: "R_c alone, for sweeps (docs/model.md, “Margins, counters and expected gain”).",
        check: Check { example: "a radius in cells, e.g. `10`", rules: &[Rule::NotNegative(MARGINS_NOT_NEGATIVE)] },
        field: Field::Team {
            get: |t| Some(Value::Number(t.margins.certain)),
            set: |t, v| t.margins.certain = v.number(),
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "margins.uncertain",
        aliases: &[],
        block: Block::Team,
        teams: ALL_TEAMS,
        in_block: false,
        kind: Kind::Number { min: 0.0, max: MAX_RADIUS, unit: "cells" },
        default: "hunters 110, gatherers 40, generalists 110",
        target: Target::Team,
        doc: "R_u alone, for sweeps (docs/model.md, “Margins, counters and expected gain”).",
        check: Check { example: "a radius in cells, e.g. `110`", rules: &[Rule::NotNegative(MARGINS_NOT_NEGATIVE)] },
        field: Field::Team {
            get: |t| Some(Value::Number(t.margins.uncertain)),
            set: |t, v| t.margins.uncertain = v.number(),
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "weight",
        aliases: &["ρ"],
        block: Block::Team,
        teams: ALL_TEAMS,
        in_block: true,
        kind: Kind::Number { min: 0.0, max: MAX_AMOUNT, unit: "" },
        default: "hunters 0.2, gatherers 1, generalists 1",
        target: Target::Team,
        doc: "ρ, the team's cost weight per unit of path (docs/model.md, “Measures”).",
        check: Check { example: "a cost weight ρ ≥ 0, e.g. `0.2`", rules: &[Rule::NotNegative("a cost weight ρ is a number ≥ 0 (the paper uses ρ_h / ρ_g = 0.2)")] },
        field: Field::Team {
            get: |t| Some(Value::Number(t.weight)),
            set: |t, v| t.weight = v.number(),
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "coordination",
        aliases: &["μ", "µ"],
        block: Block::Team,
        teams: GATHERING,
        in_block: true,
        kind: Kind::Number { min: 0.0, max: MAX_AMOUNT, unit: "" },
        default: "0.4",
        target: Target::Team,
        doc: "μ, the gatherers' coordination factor: a gatherer's gain is multiplied by 1 + μ λ_z, λ_z the frontiers near z (docs/model.md, “Margins, counters and expected gain”).",
        check: Check { example: "a coordination factor μ ≥ 0, e.g. `0.4`", rules: &[Rule::NotFor { why: "μ is the gatherers' coordination factor, hunters have none (docs/model.md, “Margins, counters and expected gain”)", help: "Remove it, or give it to `gatherers` or `generalists`" }, Rule::NotNegative("the coordination factor μ is a number ≥ 0 (docs/model.md, “Margins, counters and expected gain”); the paper uses 0 to 1")] },
        field: Field::Team {
            get: |t| Some(Value::Number(t.coordination)),
            set: |t, v| t.coordination = v.number(),
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "plan",
        aliases: &[],
        block: Block::Team,
        teams: SPECIALISTS,
        in_block: true,
        kind: Kind::Choice(&["board", "true"]),
        default: "hunters board, gatherers true",
        target: Target::Team,
        doc: "The map paths are planned on: the online board (unknown counts as free) or the true map (docs/model.md, “Knowledge: the shared board”).",
        check: Check { example: "", rules: &[Rule::NotFor { why: "generalists walk to frontiers on the board and to tasks on the true map (docs/model.md, “Strategies”)", help: "Remove it: `plan` is a setting of hunters and gatherers" }] },
        field: Field::Team {
            get: |t| Some(Value::Word(t.plan.name().into())),
            set: |t, v| t.plan = if v.word() == "true" { PlanOn::True } else { PlanOn::Board },
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "ties",
        aliases: &[],
        block: Block::Team,
        teams: ALL_TEAMS,
        in_block: true,
        kind: Kind::Choice(&["index", "random"]),
        default: "index",
        target: Target::Team,
        doc: "How equal choices are broken at the path step and in job choice: the smallest cell index, or a draw from the agent's own random stream (docs/model.md, “Order, ties and edge cases”, M9.5).",
        check: Check { example: "", rules: &[] },
        field: Field::Team {
            get: |t| Some(Value::Word(t.ties.name().into())),
            set: |t, v| t.ties = if v.word() == "random" { TieBreak::Random } else { TieBreak::Index },
        },
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "strategy",
        aliases: &[],
        block: Block::Team,
        teams: ALL_TEAMS,
        in_block: true,
        kind: Kind::Strategy,
        default: "eg",
        target: Target::Team,
        doc: "The team's decision rule, `strategy NAME { settings }` (docs/model.md, “Margins, counters and expected gain”, M8).",
        check: Check { example: "", rules: &[] },
        field: Field::Team {
            get: |t| Some(Value::Word(t.strategy.name().into())),
            set: |t, v| t.set_strategy(v.word()),
        },
        absent: Absent::Omitted,
        shared: false,
    },
    // ---------------------------------------------------------------- experiment
    Setting {
        name: "runs",
        aliases: &[],
        block: Block::Experiment,
        teams: &[],
        in_block: true,
        kind: Kind::Whole { min: 1, max: u32::MAX as u64 },
        default: "the scenario's `runs`",
        target: Target::None,
        doc: "Runs per point or variant, with common random numbers across them (docs/model.md, “Runs, seeds and statistics”).",
        check: Check { example: "a whole number of runs ≥ 1, e.g. `200`", rules: &[] },
        field: Field::Experiment,
        absent: Absent::Omitted,
        shared: false,
    },
    Setting {
        name: "alpha",
        aliases: &[],
        block: Block::Experiment,
        teams: &[],
        in_block: true,
        kind: Kind::Level,
        default: "0.05",
        target: Target::None,
        doc: "The significance level α of every interval and test (docs/model.md, “Runs, seeds and statistics”, M7.4).",
        check: Check { example: "", rules: &[] },
        field: Field::Experiment,
        absent: Absent::Omitted,
        shared: false,
    },
];

/// A strategy a team block may name (MODEL M8, LANGUAGE L2.2). Its settings are the rows of
/// [`SETTINGS`] in `Block::Strategy(name)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrategyInfo {
    pub name: &'static str,
    /// The teams that may use it.
    pub teams: &'static [Role],
    /// Why other teams may not, for the error message.
    pub why_not: &'static str,
    pub doc: &'static str,
}

impl StrategyInfo {
    /// Its settings, in table order.
    pub fn settings(&self) -> impl Iterator<Item = &'static Setting> {
        let own = STRATEGIES.iter().position(|s| s.name == self.name);
        own.map_or(&[][..], |i| STRATEGY_SETTINGS[i]).iter()
    }

    /// The strategy with its defaults for `role`: its own `StrategySpec` variant, or
    /// `StrategySpec::Named` with no values.
    pub(crate) fn spec(&'static self, role: Role) -> StrategySpec {
        let own = STRATEGIES.iter().position(|s| s.name == self.name);
        match own.and_then(|i| STRATEGY_SPECS[i]) {
            Some(spec) => spec(role),
            None => StrategySpec::Named {
                name: self.name,
                values: Vec::new(),
            },
        }
    }

    /// Whether all its teams must use it together, with the words of the error when only
    /// some do (`None` for registered strategies).
    pub fn together(&self) -> Option<&'static Together> {
        let own = STRATEGIES.iter().position(|s| s.name == self.name)?;
        STRATEGY_TOGETHER[own].as_ref()
    }
}

/// A rule that every team it may drive must use, if one does (the negotiation benchmark's
/// sellers and buyers, MODEL M8.6), with the words of the error when only one does: "the
/// hunters {verb} but the gatherers use `eg`", and help "{why}: give the gatherers `strategy
/// NAME` too, or neither".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Together {
    /// The code of that error, and of shared settings given differently.
    pub code: &'static str,
    pub verb: &'static str,
    pub label: &'static str,
    pub why: &'static str,
}

/// The built-in strategies, in the order messages list them: the declaring columns of
/// `src/strategy/table.rs`, whose macro drops the constructor columns unexpanded (so this
/// module names no rule type), and their settings.
macro_rules! strategy_table {
    ($({
        name: $name:literal,
        teams: $teams:expr,
        why_not: $why_not:literal,
        doc: $doc:literal,
        settings: $settings:expr,
        spec: $spec:expr,
        together: $together:expr,
        build: $build:expr,
        protocol: $protocol:expr $(,)?
    }),* $(,)?) => {
        /// The built-in strategies, in the order messages list them (`src/strategy/table.rs`).
        pub static STRATEGIES: &[StrategyInfo] = &[$(StrategyInfo {
            name: $name,
            teams: $teams,
            why_not: $why_not,
            doc: $doc,
        }),*];

        /// The settings of each of [`STRATEGIES`], in the same order.
        static STRATEGY_SETTINGS: &[&[Setting]] = &[$($settings),*];

        /// The `StrategySpec` with its defaults for a team, of each of [`STRATEGIES`] that
        /// has a variant of its own.
        static STRATEGY_SPECS: &[Option<fn(Role) -> StrategySpec>] = &[$($spec),*];

        /// Whether each of [`STRATEGIES`] must be used by all its teams together.
        static STRATEGY_TOGETHER: &[Option<Together>] = &[$($together),*];
    };
}

include!("../strategy/table.rs");

/// Every setting: [`SETTINGS`], then the built-in strategies' settings in table order.
pub fn all() -> impl Iterator<Item = &'static Setting> {
    SETTINGS
        .iter()
        .chain(STRATEGY_SETTINGS.iter().flat_map(|s| s.iter()))
}

/// Strategies registered at run time ([`register_strategy`]), after the built-ins.
static REGISTERED: std::sync::RwLock<Vec<&'static StrategyInfo>> =
    std::sync::RwLock::new(Vec::new());

fn registered() -> Vec<&'static StrategyInfo> {
    REGISTERED.read().unwrap_or_else(|e| e.into_inner()).clone()
}

/// The strategy called `name`: a built-in or a registered one.
pub fn strategy(name: &str) -> Option<&'static StrategyInfo> {
    STRATEGIES
        .iter()
        .find(|s| s.name == name)
        .or_else(|| registered().into_iter().find(|s| s.name == name))
}

/// Every strategy a file may name, in the order messages list them: the built-ins, then the
/// registered ones in registration order.
pub fn strategies() -> Vec<&'static StrategyInfo> {
    STRATEGIES.iter().chain(registered()).collect()
}

/// Makes a strategy declared outside the crate nameable in scenario files, `--set` and
/// messages, for the rest of the process (`crate::strategy::register` pairs it with its
/// rule). It has no settings of its own. The name must be a word of lower-case letters, digits
/// and `-`, starting with a letter, and not already taken.
pub(crate) fn register_strategy(info: StrategyInfo) -> Result<&'static StrategyInfo, String> {
    let name = info.name;
    let word = name.starts_with(|c: char| c.is_ascii_lowercase())
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-');
    if !word {
        return Err(format!(
            "`{name}` is not a strategy name: use lower-case letters, digits and `-`, starting with a letter"
        ));
    }
    if info.teams.is_empty() {
        return Err(format!(
            "the strategy `{name}` names no team that may use it"
        ));
    }
    let mut all = REGISTERED.write().unwrap_or_else(|e| e.into_inner());
    if STRATEGIES
        .iter()
        .chain(all.iter().copied())
        .any(|s| s.name == name)
    {
        return Err(format!("a strategy called `{name}` exists already"));
    }
    let info: &'static StrategyInfo = Box::leak(Box::new(info));
    all.push(info);
    Ok(info)
}

/// The setting written `name` (or an alias) in `block`; for team blocks, whichever team.
pub fn lookup(block: Block, name: &str) -> Option<&'static Setting> {
    all().find(|s| s.block == block && s.in_block && s.is_called(name))
}

/// The setting written `name` in a block the parser calls `word` (`team`, `strategy`: any
/// team or strategy), for the shapes of syntax messages.
pub(crate) fn lookup_word(word: &str, name: &str) -> Option<&'static Setting> {
    all().find(|s| s.block.word() == word && s.in_block && s.is_called(name))
}

/// The setting a parameter path names.
pub(crate) fn by_path(path: &ParamPath) -> Option<&'static Setting> {
    all().find(|s| match (&s.target, path) {
        (Target::Fixed, ParamPath::Setting(block, name)) => s.block == *block && s.name == *name,
        (Target::Team, ParamPath::Team(_, TeamParam::Setting(n))) => s.name == *n,
        (Target::StrategySetting, ParamPath::Team(_, TeamParam::StrategySetting(n))) => s.name == n,
        _ => false,
    })
}

/// The settings written in `block` (for a team block, those `role` accepts), in table order.
pub fn in_block(block: Block, role: Option<Role>) -> impl Iterator<Item = &'static Setting> {
    all().filter(move |s| s.block == block && s.in_block && role.is_none_or(|r| s.accepted_by(r)))
}

/// The canonical name of a setting or path segment written with an alias (`μ` →
/// `coordination`); other words unchanged.
pub(crate) fn unalias(word: &str) -> &str {
    all()
        .find(|s| s.aliases.contains(&word))
        .map_or(word, |s| s.name)
}

/// The setting among `candidates` nearest to the typo `typo`, compared with every spelling
/// of each (see [`Setting::spellings`]), with the alias it was nearest to, if any.
pub fn nearest<'a>(
    typo: &str,
    candidates: impl IntoIterator<Item = &'a Setting>,
) -> Option<(&'a Setting, Option<&'static str>)> {
    let limit = (typo.chars().count() / 3).max(1);
    let mut best: Option<(usize, &Setting, Option<&str>)> = None;
    for s in candidates {
        for (spelling, alias) in s.spellings() {
            if !comparable(typo, spelling) {
                continue;
            }
            let d = super::param::edit_distance(typo, spelling);
            // Nearer wins; at equal distance the first name in alphabetical order, and a
            // name before its aliases.
            let better = best.is_none_or(|(bd, bs, _)| d < bd || (d == bd && s.name < bs.name));
            if d <= limit && better {
                best = Some((d, s, alias));
            }
        }
    }
    best.map(|(_, s, alias)| (s, alias))
}

/// Whether a typo may be taken for `spelling`: a one-letter Greek alias is one edit from
/// every one-letter word, so only a non-ASCII typo is compared with it (`x` is not `τ`).
pub(crate) fn comparable(typo: &str, spelling: &str) -> bool {
    spelling.chars().count() > 1 || !typo.is_ascii()
}

/// "did you mean …?" for a setting name `typo` among `candidates`; an alias is offered with
/// its name ("did you mean `μ` (`coordination`)?").
pub(crate) fn did_you_mean<'a>(
    typo: &str,
    candidates: impl IntoIterator<Item = &'a Setting>,
) -> Option<String> {
    let (s, alias) = nearest(typo, candidates)?;
    Some(match alias {
        Some(a) => format!("did you mean `{a}` (`{}`)?", s.name),
        None => format!("did you mean `{}`?", s.name),
    })
}

/// The blocks that have a setting called `name`, for "`decay` is a setting of …" help.
pub(crate) fn homes(name: &str) -> Vec<Block> {
    let mut out: Vec<Block> = Vec::new();
    for s in all().filter(|s| s.in_block && s.is_called(name)) {
        if !out.contains(&s.block) {
            out.push(s.block);
        }
    }
    out
}

/// Every setting name and alias written in blocks: the words the grammar must treat as
/// keywords so that a new setting on the same line ends the previous one's values.
pub fn words() -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Vec::new();
    for s in all().filter(|s| s.in_block) {
        for w in std::iter::once(s.name).chain(s.aliases.iter().copied()) {
            if !out.contains(&w) {
                out.push(w);
            }
        }
    }
    out
}

/// `docs/settings.md`: the reference page of every setting, made from the table (a test
/// checks that the checked-in page equals this).
pub fn reference_page() -> String {
    use std::fmt::Write;
    let mut out = String::from(
        "# Settings reference\n\n\
         Generated from `src/model/settings.rs`; do not edit by hand: after changing the table, \
         run `UPDATE_SETTINGS_DOC=1 cargo test --lib settings` to rewrite it.\n\
         Every setting of a `.hgs` file, the block it is written in, its value, its default and \
         the parameter path that `vary`, `variant` and `--set` use (`TEAM` is `hunters`, \
         `gatherers` or `generalists`). `docs/language.md` describes the language, \
         `docs/model.md` the rules cited.\n",
    );
    let sections: [(Block, &str); 6] = [
        (Block::Scenario, "`scenario \"name\" { … }`"),
        (Block::Map, "`map { … }`"),
        (Block::Tasks, "`tasks { … }`"),
        (Block::Knowledge, "`knowledge { … }`"),
        (
            Block::Team,
            "Team blocks: `hunters`, `gatherers`, `generalists`",
        ),
        (Block::Experiment, "`experiment { … }`"),
    ];
    let row = |out: &mut String, s: &Setting, teams: bool| {
        let mut name = format!("`{}`", s.name);
        for a in s.aliases {
            let _ = write!(name, ", `{a}`");
        }
        if !s.in_block {
            name.push_str(" (path only)");
        }
        let path = s
            .path_pattern()
            .map_or("—".to_string(), |p| format!("`{p}`"));
        let _ = write!(
            out,
            "| {name} | {} | {} | {path} |",
            s.kind.describe(),
            s.default
        );
        if teams {
            let t: Vec<&str> = s.teams.iter().map(|r| r.name()).collect();
            let _ = write!(out, " {} |", t.join(", "));
        }
        let _ = writeln!(out, " {} |", s.doc);
    };
    for (block, title) in sections {
        let teams = block == Block::Team;
        let _ = writeln!(out, "\n## {title}\n");
        if teams {
            out.push_str("| setting | value | default | path | teams | meaning |\n");
            out.push_str("|---|---|---|---|---|---|\n");
        } else {
            out.push_str("| setting | value | default | path | meaning |\n");
            out.push_str("|---|---|---|---|---|\n");
        }
        for s in SETTINGS.iter().filter(|s| s.block == block) {
            row(&mut out, s, teams);
        }
    }
    out.push_str("\n## Strategies\n\n`strategy NAME { settings }` in a team block.\n\n");
    out.push_str("| strategy | teams | meaning |\n|---|---|---|\n");
    for st in STRATEGIES {
        let t: Vec<&str> = st.teams.iter().map(|r| r.name()).collect();
        let _ = writeln!(out, "| `{}` | {} | {} |", st.name, t.join(", "), st.doc);
    }
    for st in STRATEGIES {
        let settings: Vec<&Setting> = st.settings().collect();
        if settings.is_empty() {
            continue;
        }
        let _ = writeln!(out, "\n### `strategy {} {{ … }}`\n", st.name);
        out.push_str("| setting | value | default | path | teams | meaning |\n");
        out.push_str("|---|---|---|---|---|---|\n");
        for s in settings {
            row(&mut out, s, true);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The quoted words of the grammar rule `rule = @{ ( "a" | "b" … ) ~ … }`.
    fn grammar_words(rule: &str) -> Vec<String> {
        let grammar = include_str!("../../grammar/hgs.pest");
        let start = grammar
            .find(&format!("\n{rule} "))
            .unwrap_or_else(|| panic!("rule {rule}"));
        let body = &grammar[start..];
        let body = &body[..body.find("~ !(").expect("the rule's word list ends")];
        body.split('"')
            .skip(1)
            .step_by(2)
            .map(str::to_string)
            .collect()
    }

    #[test]
    fn the_grammars_keywords_are_its_statement_words_and_the_registrys_settings() {
        let structural = grammar_words("structural");
        let mut expected: Vec<String> = structural.clone();
        for w in words() {
            if !expected.iter().any(|e| e == w) {
                expected.push(w.to_string());
            }
        }
        let mut keywords = grammar_words("keyword");
        keywords.sort();
        expected.sort();
        assert_eq!(
            keywords, expected,
            "grammar/hgs.pest's `keyword` rule must list the structural words and every \
             setting name and alias of SETTINGS"
        );
    }

    #[test]
    fn docs_settings_md_is_generated_from_the_table() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/settings.md");
        let page = reference_page();
        if std::env::var_os("UPDATE_SETTINGS_DOC").is_some() {
            std::fs::write(&path, &page).expect("write docs/settings.md");
        }
        let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            on_disk == page,
            "docs/settings.md is stale: run `UPDATE_SETTINGS_DOC=1 cargo test --lib settings`"
        );
    }

    #[test]
    fn every_path_names_exactly_one_setting() {
        for s in all() {
            for role in s.teams.iter().copied().chain([Role::Hunters]) {
                if let Some(p) = s.path(role) {
                    assert!(by_path(&p).is_some_and(|r| std::ptr::eq(r, s)), "{p}");
                }
            }
        }
    }

    #[test]
    fn every_path_the_code_names_is_a_row() {
        // Paths are named by their rows (`TeamParam::Setting("start")`,
        // `ParamPath::Setting(Block::Tasks, "place")`); a typo in the code would name no
        // setting, so every such literal in src/ is checked against the table here.
        fn sources(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
            for entry in std::fs::read_dir(dir).expect("src/ reads").flatten() {
                let path = entry.path();
                if path.is_dir() {
                    sources(&path, out);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    out.push(path);
                }
            }
        }
        let mut files = Vec::new();
        sources(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
            &mut files,
        );
        let blocks = [
            ("Scenario", Block::Scenario),
            ("Map", Block::Map),
            ("Tasks", Block::Tasks),
            ("Knowledge", Block::Knowledge),
        ];
        let team = concat!("TeamParam::Setting", "(\"");
        let fixed = concat!("ParamPath::Setting", "(Block::");
        let mut seen = 0;
        for file in files {
            let text = std::fs::read_to_string(&file).expect("a source reads");
            let at = |what: &str| format!("{}: {what}", file.display());
            for (i, _) in text.match_indices(team) {
                let rest = &text[i + team.len()..];
                let name = &rest[..rest.find('"').expect("a closing quote")];
                let row = SETTINGS
                    .iter()
                    .find(|s| s.block == Block::Team && s.name == name);
                assert!(
                    row.is_some(),
                    "{}",
                    at(&format!("`{name}` is no team setting"))
                );
                seen += 1;
            }
            for (i, _) in text.match_indices(fixed) {
                let rest = &text[i + fixed.len()..];
                let (word, rest) = rest.split_once(", \"").expect("a block and a name");
                let name = &rest[..rest.find('"').expect("a closing quote")];
                let block = blocks.iter().find(|(w, _)| *w == word).map(|b| b.1);
                let row = SETTINGS.iter().find(|s| {
                    Some(s.block) == block && s.name == name && s.target == Target::Fixed
                });
                assert!(
                    row.is_some(),
                    "{}",
                    at(&format!("`{word}` `{name}` is no setting"))
                );
                seen += 1;
            }
        }
        assert!(seen > 40, "{seen} paths found");
    }

    #[test]
    fn a_one_letter_word_is_not_taken_for_a_greek_alias() {
        // `horizon 1000s` once suggested `τ` for the `s`.
        assert_eq!(did_you_mean("s", in_block(Block::Scenario, None)), None);
        assert_eq!(
            did_you_mean("ν", in_block(Block::Team, Some(Role::Gatherers))).as_deref(),
            Some("did you mean `μ` (`coordination`)?")
        );
    }

    #[test]
    fn names_are_unique_within_a_block() {
        let every: Vec<&Setting> = all().collect();
        for (i, a) in every.iter().enumerate() {
            for b in &every[i + 1..] {
                if a.block == b.block {
                    assert!(!b.is_called(a.name), "{} twice in {:?}", a.name, a.block);
                    for alias in a.aliases {
                        assert!(!b.is_called(alias), "{alias} twice in {:?}", a.block);
                    }
                }
            }
        }
    }

    #[test]
    fn a_block_lists_only_what_its_team_accepts() {
        let hunters: Vec<&str> = in_block(Block::Team, Some(Role::Hunters))
            .map(|s| s.name)
            .collect();
        assert!(!hunters.contains(&"coordination"), "{hunters:?}");
        assert!(hunters.contains(&"sensor"));
        let gatherers: Vec<&str> = in_block(Block::Team, Some(Role::Gatherers))
            .map(|s| s.name)
            .collect();
        assert!(gatherers.contains(&"coordination") && gatherers.contains(&"sensor"));
    }

    #[test]
    fn strategy_settings_belong_to_teams_that_may_use_the_strategy() {
        for s in all() {
            if let Block::Strategy(name) = s.block {
                let st = strategy(name).expect("a known strategy");
                assert!(s.teams.iter().all(|r| st.teams.contains(r)), "{}", s.name);
            }
        }
    }
}
