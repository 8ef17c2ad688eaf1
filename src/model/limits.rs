//! The bounds every setting is checked against (LANGUAGE L3.3: no input may make hgsim
//! allocate or work without bound). Documented in `docs/language.md`; the grid's own limits
//! are [`super::grid::MAX_SIDE`] and [`super::grid::MAX_CELLS`].

/// Seeds are kept exact in the f64 values of the language: at most 2^53 − 1. Every whole
/// number up to it is exact, and any larger literal rounds to 2^53 or more, so a seed that
/// would be silently rounded (2^53 + 1 reads as 2^53) is refused instead (issue 12).
pub(crate) const MAX_SEED: u64 = (1 << 53) - 1;
/// Largest horizon in time units (10^12 ticks).
pub(crate) const MAX_HORIZON: f64 = 1e9;
/// One tick, the smallest positive time (MODEL M1.4): decays and horizons are at least this.
pub(crate) const MIN_TIME: f64 = 0.001;
/// Largest number of agents in one team.
pub(crate) const MAX_TEAM_COUNT: u32 = 10_000;
/// Slowest and fastest speed in cells per time unit: a step takes at most 10^6 ticks and the
/// rounding of M9.11 stays meaningful.
pub(crate) const MIN_SPEED: f64 = 0.001;
pub(crate) const MAX_SPEED: f64 = 1000.0;
/// Largest sensor radius, margin and random-walk flight, in cells (beyond any map's diagonal).
pub(crate) const MAX_RADIUS: f64 = 1e6;
/// Largest income of the negotiation benchmark and largest weight or coordination factor.
pub(crate) const MAX_AMOUNT: f64 = 1e12;
/// Largest queue capacity of the negotiation benchmark.
pub(crate) const MAX_QUEUE: u32 = 10_000;
/// Most points of one experiment (the product of its `vary` lines) and most variants.
pub(crate) const MAX_SWEEP_POINTS: u64 = 100_000;
pub(crate) const MAX_VARIANTS: usize = 10_000;
/// Most map primitives in one map.
pub(crate) const MAX_MAP_OPS: usize = 100_000;
/// Most blocks one `scatter` may draw (and never more than the map has cells).
pub(crate) const MAX_SCATTER_BLOCKS: u64 = 1_000_000;
/// How often `scatter` redraws a block that covers a fixed start cell before skipping it.
pub(crate) const SCATTER_TRIES: u32 = 100;
/// The work budget of building one map, in cell writes and start-cell tests: 2^28.
pub(crate) const MAX_MAP_WORK: u64 = 1 << 28;
/// Most runs one command may do: a scenario's `runs` for `hgsim run`, and runs × points (or
/// variants) for `hgsim experiment`. Every run's outcome is kept for the report (about 1 KB
/// with the paper's teams, more with large teams), so this bounds a report at about 1 GB;
/// past it `check` says so (issue 12: `runs 4000000000` passed `check` and then aborted).
pub(crate) const MAX_RUN_UNITS: u64 = 1_000_000;
/// The work `check` may spend rebuilding maps for a sweep's points (in estimated cell writes,
/// see `model::sweep::rebuild_work`): about eight times a map at [`MAX_MAP_WORK`], a few
/// seconds. A sweep over the seed or the starts rebuilds a scattered map for every point
/// (issue 12: 100 000 points of a 4096² map would have taken two hours).
pub(crate) const MAX_CHECK_WORK: u64 = 1 << 31;
