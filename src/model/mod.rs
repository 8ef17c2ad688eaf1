//! Plain scenario data: what a checked `.hgs` file means, with every default filled in.
//!
//! The language front end (`lang`) produces a [`Scenario`]; the engine (`world`) and the
//! experiment layer read it. Nothing here parses text or does I/O, apart from the grids that
//! map files were loaded into, which the scenario carries by value.

// Problems travel by value as `Diagnostic` (with its label, help and related spans) on the
// error path only, where their size costs nothing that matters; boxing them would only make
// every caller unwrap a box.
#![allow(clippy::result_large_err)]

pub mod build;
pub mod grid;
pub mod limits;
pub mod param;
pub mod set;
pub mod settings;
pub mod sweep;
pub mod validate;

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

pub use grid::{CellIndex, Grid, Moves, Point};
pub use param::{ParamPath, TeamParam, Value};

use crate::diagnostic::Location;

/// Defaults (LANGUAGE L2.3): the paper's where it gives one, else the authors' platform's.
pub mod defaults {
    /// Not given by the paper; any fixed value keeps runs reproducible.
    pub const SEED: u64 = 1;
    /// τ_max = 1000 iterations (paper §4).
    pub(crate) const HORIZON: f64 = 1000.0;
    /// The paper's fairness study ran 100 missions (§4.1).
    pub const RUNS: u32 = 100;
    /// m_p = 25 tasks (paper §4).
    pub(crate) const TASKS: u32 = 25;
    /// "There are always m tasks" (paper §4; MODEL M3.4).
    pub(crate) const RESPAWN: bool = true;
    /// n_h = 4, n_g = 2 (paper §4). Generalists: the same six robots as one team.
    pub const HUNTERS: u32 = 4;
    pub const GATHERERS: u32 = 2;
    pub(crate) const GENERALISTS: u32 = 6;
    /// Cells per time unit: one step per iteration.
    pub(crate) const SPEED: f64 = 1.0;
    /// The authors' platform (MODEL M2.4): hunters and generalists sense with radius 3;
    /// gatherers have no sensor (M2.5).
    pub(crate) const SENSOR: f64 = 3.0;
    /// Hunters' best margins, R_c = 10, R_u = 110 (paper §4.2, Figure 6a).
    pub(crate) const HUNTER_MARGINS: (f64, f64) = (10.0, 110.0);
    /// Gatherers' best margins, R_c = 30, R_u = 40 (paper §4.2, Figure 6b).
    pub(crate) const GATHERER_MARGINS: (f64, f64) = (30.0, 40.0);
    /// Generalists have no margins of their own in the paper; they use the gatherers'
    /// certainty radius and the hunters' uncertainty radius so that they see tasks and
    /// frontiers as far as either specialist would.
    pub(crate) const GENERALIST_MARGINS: (f64, f64) = (30.0, 110.0);
    /// ρ_h / ρ_g = 0.2 (paper §4).
    pub(crate) const HUNTER_WEIGHT: f64 = 0.2;
    pub(crate) const GATHERER_WEIGHT: f64 = 1.0;
    /// One heavy robot type doing both jobs (MODEL M8.5).
    pub(crate) const GENERALIST_WEIGHT: f64 = 1.0;
    /// μ: the paper's optimum on its simple map (§4.3); 0.6 sparse, 1.0 confined.
    pub(crate) const COORDINATION: f64 = 0.4;
    /// Negotiation benchmark (MODEL M8.4).
    pub(crate) const NEGOTIATION_INCOME: f64 = 140.0;
    pub(crate) const NEGOTIATION_HUNTER_MARGINS: (f64, f64) = (0.1, 0.1);
    pub const NEGOTIATION_GATHERER_MARGINS: (f64, f64) = (0.45, 0.45);
    pub(crate) const NEGOTIATION_WAIT: f64 = 50.0;
    pub(crate) const NEGOTIATION_QUEUE: u32 = 1;
    /// Significance level of every test (paper §4: α = 0.05).
    pub(crate) const ALPHA: f64 = 0.05;
}

/// One scenario: everything a mission needs (LANGUAGE L2).
#[derive(Debug, Clone)]
pub struct Scenario {
    pub name: String,
    /// The scenario seed `s` (MODEL M7.1); run `k` derives its own seed from `(s, k)`.
    pub seed: u64,
    /// Horizon T in time units (τ_max).
    pub horizon: f64,
    pub runs: u32,
    pub map: MapSpec,
    /// The map built from [`MapSpec`] for this scenario's seed and fixed starts. Kept in step
    /// with `map`, `seed` and the teams' fixed starts by validation.
    pub grid: Arc<Grid>,
    pub tasks: TaskSpec,
    pub knowledge: KnowledgeSpec,
    pub hunters: Option<TeamSpec>,
    pub gatherers: Option<TeamSpec>,
    pub generalists: Option<TeamSpec>,
    pub experiment: Option<Experiment>,
    /// Where each setting was written, for diagnostics. Defaults have no entry.
    pub origins: Origins,
}

/// Two scenarios are equal when they mean the same: every setting, the map description and
/// the built grid. Where settings were written (`origins`) does not count, so that a scenario
/// and the re-read output of `hgsim check --explain` compare equal.
impl PartialEq for Scenario {
    fn eq(&self, other: &Scenario) -> bool {
        self.name == other.name
            && self.seed == other.seed
            && self.horizon == other.horizon
            && self.runs == other.runs
            && self.map == other.map
            && self.grid == other.grid
            && self.tasks == other.tasks
            && self.knowledge == other.knowledge
            && self.hunters == other.hunters
            && self.gatherers == other.gatherers
            && self.generalists == other.generalists
            && self.experiment == other.experiment
    }
}

impl Scenario {
    /// The present teams in agent order (MODEL M9.1: hunters, then gatherers; generalists
    /// form a team of their own).
    pub fn teams(&self) -> impl Iterator<Item = &TeamSpec> {
        [&self.hunters, &self.gatherers, &self.generalists]
            .into_iter()
            .flatten()
    }

    pub fn team(&self, role: Role) -> Option<&TeamSpec> {
        match role {
            Role::Hunters => self.hunters.as_ref(),
            Role::Gatherers => self.gatherers.as_ref(),
            Role::Generalists => self.generalists.as_ref(),
        }
    }

    pub(crate) fn team_mut(&mut self, role: Role) -> Option<&mut TeamSpec> {
        match role {
            Role::Hunters => self.hunters.as_mut(),
            Role::Gatherers => self.gatherers.as_mut(),
            Role::Generalists => self.generalists.as_mut(),
        }
    }

    /// Horizon in ticks (MODEL M1.4: one time unit is 1000 ticks).
    pub fn horizon_ticks(&self) -> u64 {
        time_to_ticks(self.horizon)
    }
}

/// Ticks per time unit (MODEL M1.4).
pub(crate) const TICKS_PER_UNIT: u64 = 1000;

/// Time units to ticks, rounded half up. Callers validate that `t` is finite and ≥ 0.
pub fn time_to_ticks(t: f64) -> u64 {
    (t * TICKS_PER_UNIT as f64 + 0.5).floor() as u64
}

/// The three kinds of team.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Role {
    Hunters,
    Gatherers,
    Generalists,
}

impl Role {
    /// The block name, also used in parameter paths.
    pub fn name(self) -> &'static str {
        match self {
            Role::Hunters => "hunters",
            Role::Gatherers => "gatherers",
            Role::Generalists => "generalists",
        }
    }

    pub const ALL: [Role; 3] = [Role::Hunters, Role::Gatherers, Role::Generalists];

    /// Whether agents of this role detect tasks and explore frontiers (MODEL M2.4, M2.5,
    /// M3.2). Gatherers given a sensor reveal cells but detect no task.
    pub(crate) fn senses(self) -> bool {
        !matches!(self, Role::Gatherers)
    }
}

/// How the map is made (LANGUAGE L2.1): declarations plus primitives applied in order.
#[derive(Debug, Clone, PartialEq)]
pub struct MapSpec {
    /// `size W x H`; when absent, the size of the first `file` or `ascii` primitive.
    pub size: Option<(u32, u32)>,
    pub moves: Moves,
    /// `density D`: each `scatter` stops at the first block that makes obstacles cover at
    /// least this fraction of the map's cells (its `N blocks` the most it draws); `None`:
    /// every scatter draws its N blocks.
    pub density: Option<f64>,
    pub ops: Vec<MapOp>,
}

/// One map primitive. Later ones paint over earlier ones.
#[derive(Debug, Clone, PartialEq)]
pub enum MapOp {
    /// A Bresenham line of obstacle cells, `width` cells thick.
    Wall { from: Point, to: Point, width: u32 },
    /// A filled rectangle of obstacles, corners inclusive.
    Block { from: Point, to: Point },
    /// A hollow rectangle of obstacles with free door cells on it.
    Room {
        from: Point,
        to: Point,
        doors: Vec<Point>,
    },
    /// A filled rectangle of free cells.
    Free { from: Point, to: Point },
    /// `count` random obstacle rectangles with sides in `min ..= max`, drawn from the
    /// scenario's map stream, never covering a fixed start cell.
    Scatter { count: u32, min: u32, max: u32 },
    /// A MovingAI map, loaded at check time, placed with its top-left corner at (0, 0).
    File { path: PathBuf, grid: Arc<Grid> },
    /// An inline ASCII map, placed with its top-left corner at (0, 0).
    Ascii { grid: Arc<Grid> },
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaskSpec {
    /// m, the number of tasks (always present in the perpetual mode).
    pub count: u32,
    /// The perpetual mode (MODEL M3.4).
    pub respawn: bool,
    /// Cells of the first tasks, placed as written instead of at random (tasks 0, 1, …);
    /// the other `count − place.len()` tasks and every respawn are drawn by M3.1/M3.4.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub place: Vec<Point>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum DistanceKind {
    /// Shortest path length (MODEL M4.1).
    #[default]
    Path,
    /// Euclidean centre distance, still infinite without a path (MODEL M9.10).
    Euclidean,
}

impl DistanceKind {
    /// The word files write.
    pub fn name(self) -> &'static str {
        match self {
            DistanceKind::Path => "path",
            DistanceKind::Euclidean => "euclidean",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KnowledgeSpec {
    /// D in time units; `None` keeps knowledge for ever (MODEL M3.5).
    pub decay: Option<f64>,
    pub distance: DistanceKind,
}

/// Where agents start (MODEL M3.1, M9.2).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum Start {
    /// Distinct random free cells on the map's border (the default).
    Border,
    /// Distinct random free cells anywhere.
    Random,
    /// Given cells: one for all agents, or one per agent in id order.
    Cells(Vec<Point>),
}

/// Which map a team plans its paths on (MODEL M2.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum PlanOn {
    /// The online board: unknown counts as passable (hunters' default).
    Board,
    /// The true map (gatherers' default: they have their own navigation).
    True,
}

impl PlanOn {
    /// The word files write.
    pub fn name(self) -> &'static str {
        match self {
            PlanOn::Board => "board",
            PlanOn::True => "true",
        }
    }
}

/// Certainty and uncertainty radii R_c ≤ R_u (MODEL M4.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Margins {
    pub certain: f64,
    pub uncertain: f64,
}

/// The cells a sensor of radius `r` observes around its cell (MODEL M2.4, M9.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum Footprint {
    /// `dx² + dy² ≤ r²`, each cell in line of sight (the default).
    #[default]
    Disc,
    /// The authors' platform: `dx² + dy² < r²`, no line-of-sight test (for `r = 3` the 5 × 5
    /// square of 25 cells).
    Platform,
    /// `max(|dx|, |dy|) ≤ r`, no line-of-sight test: the (2r + 1)² square.
    Square,
}

impl Footprint {
    pub const ALL: [Footprint; 3] = [Footprint::Disc, Footprint::Platform, Footprint::Square];

    /// The word files write.
    pub fn name(self) -> &'static str {
        match self {
            Footprint::Disc => "disc",
            Footprint::Platform => "platform",
            Footprint::Square => "square",
        }
    }
}

/// How equal choices are broken at the path step and in job choice (MODEL M9.5, M4.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum TieBreak {
    /// The smallest cell index (the default).
    #[default]
    Index,
    /// A uniform draw among the tied, from the agent's own random stream (M7.1).
    Random,
}

impl TieBreak {
    /// The word files write.
    pub fn name(self) -> &'static str {
        match self {
            TieBreak::Index => "index",
            TieBreak::Random => "random",
        }
    }
}

/// A team of identical agents (paper's assumption 3).
#[derive(Debug, Clone, PartialEq)]
pub struct TeamSpec {
    pub role: Role,
    pub count: u32,
    pub start: Start,
    /// Cells per time unit.
    pub speed: f64,
    /// Sensor radius in cells; `None`: no sensor (the gatherers' default, MODEL M2.5).
    pub sensor: Option<f64>,
    /// Which cells the sensor observes (MODEL M2.4).
    pub footprint: Footprint,
    /// How ties are broken at the path step and in job choice (MODEL M9.5).
    pub ties: TieBreak,
    pub margins: Margins,
    /// ρ, the team's cost weight (MODEL M6.2).
    pub weight: f64,
    /// μ, the gatherers' coordination factor (gatherers and generalists).
    pub coordination: f64,
    pub plan: PlanOn,
    pub strategy: StrategySpec,
    /// The values given to team settings whose rows keep them by name (`Field::Named`: no
    /// field of their own here), checked by their rows' kinds; unset ones are absent.
    pub named: Vec<(&'static str, Value)>,
}

impl TeamSpec {
    /// A team with every default of its role.
    pub(crate) fn with_defaults(role: Role) -> TeamSpec {
        use defaults::*;
        let (count, margins, weight, plan) = match role {
            Role::Hunters => (HUNTERS, HUNTER_MARGINS, HUNTER_WEIGHT, PlanOn::Board),
            Role::Gatherers => (GATHERERS, GATHERER_MARGINS, GATHERER_WEIGHT, PlanOn::True),
            Role::Generalists => (
                GENERALISTS,
                GENERALIST_MARGINS,
                GENERALIST_WEIGHT,
                PlanOn::Board,
            ),
        };
        TeamSpec {
            role,
            count,
            start: Start::Border,
            speed: SPEED,
            sensor: (role != Role::Gatherers).then_some(SENSOR),
            footprint: Footprint::Disc,
            ties: TieBreak::Index,
            margins: Margins {
                certain: margins.0,
                uncertain: margins.1,
            },
            weight,
            coordination: COORDINATION,
            plan,
            strategy: StrategySpec::Eg,
            named: Vec::new(),
        }
    }

    /// Gives the team the strategy `name` (a known one) with its defaults for the team;
    /// naming the strategy it already has keeps its settings (`--set hunters.strategy=
    /// negotiation` on a negotiating team changes nothing).
    pub(crate) fn set_strategy(&mut self, name: &str) {
        if self.strategy.name() != name {
            if let Some(strategy) = set::default_strategy(name, self.role) {
                self.strategy = strategy;
            }
        }
    }

    /// The value given to the team setting `name` (one whose row keeps it by name,
    /// `Field::Named`); `None` when unset, and the reader applies the row's default.
    pub fn value(&self, name: &str) -> Option<&Value> {
        self.named.iter().find(|(n, _)| *n == name).map(|(_, v)| v)
    }
}

/// A decision rule and its own settings (MODEL M8, LANGUAGE L2.2).
#[derive(Debug, Clone, PartialEq)]
pub enum StrategySpec {
    /// The paper's expected-gain rule (M4).
    Eg,
    /// Nearest selectable job (M8.1).
    Nearest,
    /// Truncated power-law random walk (M8.2); `flight` is L_max, `None` = larger side / 4.
    RandomWalk { flight: Option<f64> },
    /// Voronoi scene partitioning (M8.3).
    Partition,
    /// The negotiation benchmark (M8.4).
    Negotiation(NegotiationSpec),
    /// Any other rule: one registered at run time (`settings::register_strategy`), or a
    /// built-in of `src/strategy/table.rs` without a variant here, with the values its file
    /// gave its settings (checked against their rows' kinds; unset ones are absent, and the
    /// rule applies its default).
    Named {
        name: &'static str,
        values: Vec<(&'static str, Value)>,
    },
}

impl StrategySpec {
    /// The name as written in files.
    pub fn name(&self) -> &'static str {
        match self {
            StrategySpec::Eg => "eg",
            StrategySpec::Nearest => "nearest",
            StrategySpec::RandomWalk { .. } => "random-walk",
            StrategySpec::Partition => "partition",
            StrategySpec::Negotiation(_) => "negotiation",
            StrategySpec::Named { name, .. } => name,
        }
    }

    /// The value given to the strategy setting `setting`, for rules without a variant of
    /// their own; `None` when unset (or for the rules with variants).
    pub fn value(&self, setting: &str) -> Option<&Value> {
        match self {
            StrategySpec::Named { values, .. } => {
                values.iter().find(|(n, _)| *n == setting).map(|(_, v)| v)
            }
            _ => None,
        }
    }
}

/// Settings of the negotiation benchmark (MODEL M8.4). Incomes, waiting limit and queue
/// capacity are shared by both teams; each team has its own margins (α, β).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NegotiationSpec {
    /// I_h, I_g, I_ex.
    pub incomes: [f64; 3],
    /// α, β of this team.
    pub margins: (f64, f64),
    /// t_h in time units.
    pub wait: f64,
    /// q_g, the gatherers' queue capacity.
    pub queue: u32,
}

/// The experiment block (LANGUAGE L2.5).
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// Runs per point or variant; `None` uses the scenario's runs.
    pub runs: Option<u32>,
    /// `vary` lines; their cartesian product is the set of points.
    pub varies: Vec<Vary>,
    /// Named variants (exclusive with `varies`).
    pub variants: Vec<Variant>,
    pub tests: Vec<TestSpec>,
    pub plots: Vec<PlotSpec>,
    /// Significance level of the tests.
    pub alpha: f64,
}

/// `vary PATH over …`: the values of one parameter, each as the argument list `--set` takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    pub path: ParamPath,
    pub values: Vec<Value>,
}

/// `variant "name" { PATH = VALUE … }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    pub name: String,
    pub sets: Vec<(ParamPath, Value)>,
}

/// Direction of a comparison test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Alternative {
    /// H1: a − b > D_0 (one-sided).
    Greater,
    /// H1: a − b < −D_0 (one-sided).
    Less,
    /// H1: a − b ≠ D_0 (two-sided).
    TwoSided,
}

/// The margin D_0 of a paired test (MODEL M7.4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum TestMargin {
    Absolute(f64),
    /// A fraction of the baseline's (second operand's) mean, e.g. `15%`.
    FractionOfBaseline(f64),
}

/// `test paired "a" > "b" [by D0]`.
#[derive(Debug, Clone, PartialEq)]
pub struct TestSpec {
    pub a: String,
    pub b: String,
    pub alternative: Alternative,
    pub margin: TestMargin,
    pub measure: Measure,
}

/// `plot MEASURE`.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotSpec {
    pub measure: Measure,
}

/// A mission measure that experiments can plot and test (MODEL M6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Measure {
    /// η_t = γ_t / C_t.
    EtaTotal,
    /// C_t.
    CostTotal,
    /// γ_t.
    TasksGathered,
    TasksDetected,
    /// Fraction of free cells known at the horizon.
    AreaExplored,
    /// Mean time from detection to gathering, in time units.
    GatherDelay,
    /// Mean idle time per agent, in time units.
    IdleTime,
    Events,
}

impl Measure {
    pub const ALL: [Measure; 8] = [
        Measure::EtaTotal,
        Measure::CostTotal,
        Measure::TasksGathered,
        Measure::TasksDetected,
        Measure::AreaExplored,
        Measure::GatherDelay,
        Measure::IdleTime,
        Measure::Events,
    ];

    /// The name used in files, CSV headers and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Measure::EtaTotal => "eta_total",
            Measure::CostTotal => "cost_total",
            Measure::TasksGathered => "tasks_gathered",
            Measure::TasksDetected => "tasks_detected",
            Measure::AreaExplored => "area_explored",
            Measure::GatherDelay => "gather_delay",
            Measure::IdleTime => "idle_time",
            Measure::Events => "events",
        }
    }

    pub(crate) fn from_name(name: &str) -> Option<Measure> {
        Measure::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// What a diagnostic about the model can point at.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Subject {
    Param(ParamPath),
    /// The n-th map primitive.
    MapOp(usize),
    /// The k-th point of the n-th map primitive (`from`, `to`, then its doors).
    MapOpPoint(usize, usize),
    /// The k-th cell of a team's `start`.
    StartCell(Role, usize),
    /// The k-th cell of `tasks { place … }`.
    TaskCell(usize),
    /// A team block as a whole.
    Team(Role),
    /// The map block as a whole.
    Map,
    /// The experiment's n-th `vary`, variant or test.
    Vary(usize),
    Variant(usize),
    Test(usize),
    Plot(usize),
    /// The k-th value of the n-th `vary`.
    VaryValue(usize, usize),
    /// The k-th assignment of the n-th variant.
    VariantSet(usize, usize),
    /// The experiment block as a whole.
    Experiment,
    /// The scenario header.
    Scenario,
}

/// Where each setting came from.
#[derive(Debug, Clone, Default)]
pub struct Origins {
    pub spans: HashMap<Subject, Location>,
}

impl Origins {
    pub fn get(&self, subject: &Subject) -> Option<&Location> {
        self.spans.get(subject)
    }

    pub fn set(&mut self, subject: Subject, location: Location) {
        self.spans.insert(subject, location);
    }

    /// The location of the first subject in the list that has one.
    pub fn first(&self, subjects: &[Subject]) -> Option<&Location> {
        subjects.iter().find_map(|s| self.spans.get(s))
    }

    /// Where a setting was written, else its team block, else the scenario header.
    pub(crate) fn of_param(&self, path: &ParamPath) -> Option<&Location> {
        let team = match path {
            ParamPath::Team(role, _) => Some(Subject::Team(*role)),
            _ => None,
        };
        self.spans
            .get(&Subject::Param(path.clone()))
            .or_else(|| team.and_then(|t| self.spans.get(&t)))
            .or_else(|| self.spans.get(&Subject::Scenario))
    }
}
