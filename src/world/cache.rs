//! Distance services for decisions, with caches that board changes invalidate.
//!
//! Decisions dominate a mission's cost (a hunter decides about once per step), so distances
//! are never recomputed when they cannot have changed:
//! - the true map never changes: a search on it is valid for the whole run;
//! - the board's planning map changes only when a cell becomes or stops being a known obstacle
//!   (discovering free cells changes frontiers, not passability), and a change can only affect
//!   searches whose reach it lies in. The board counts changes per block of cells; a cached
//!   search remembers the count it saw and the Chebyshev radius it covered, and is reused
//!   unless a change happened inside that square since.
//!
//! Distances follow MODEL M4.1: path lengths on the planning map, or with `distance euclidean`
//! the Euclidean centre distance between cells that a path connects (M9.10).

use std::collections::HashMap;
use std::rc::Rc;

use crate::model::{CellIndex, DistanceKind, Grid, Moves};

use super::bits::{self, BitRows, Reach};
use super::board::Board;
use super::counts::Counts;
/// rustc's Fx hash: event keys and cache keys are tiny integers, for which SipHash (the
/// std default) costs more than the lookup itself; hash flooding is no concern here.
type FxBuildHasher = std::hash::BuildHasherDefault<rustc_hash::FxHasher>;
use std::sync::Arc;

use super::paths::{self, PassMap, Search, Topology};

/// Which map a distance is taken on (MODEL M2.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MapKind {
    /// The online board: unknown cells count as passable.
    Board,
    /// The true map.
    True,
}

/// The two maps a mission plans on.
#[derive(Clone, Copy)]
pub struct Maps<'a> {
    pub board: &'a Board,
    pub grid: &'a Grid,
}

impl Maps<'_> {
    fn version(&self, kind: MapKind) -> u64 {
        match kind {
            MapKind::Board => self.board.pass_version(),
            MapKind::True => 0,
        }
    }

    fn changed_near(&self, kind: MapKind, centre: CellIndex, radius: f64, version: u64) -> bool {
        match kind {
            MapKind::Board => self.board.changed_near(centre, radius, version),
            MapKind::True => false,
        }
    }

    fn run(
        &self,
        kind: MapKind,
        search: &mut Search,
        source: CellIndex,
        limit: f64,
        stop: Option<CellIndex>,
    ) {
        match kind {
            MapKind::Board => search.run(self.board, source, limit, stop),
            MapKind::True => search.run(self.grid, source, limit, stop),
        }
    }

    /// [`Search::run_toward`] on `kind`.
    fn run_toward(&self, kind: MapKind, search: &mut Search, source: CellIndex, target: CellIndex) {
        match kind {
            MapKind::Board => search.run_toward(self.board, source, target),
            MapKind::True => search.run_toward(self.grid, source, target),
        }
    }

    pub(crate) fn passable(&self, kind: MapKind, cell: CellIndex) -> bool {
        match kind {
            MapKind::Board => self.board.passable(cell),
            MapKind::True => self.grid.is_free(cell),
        }
    }
}

/// A dense search remembered with what it was computed for.
#[derive(Debug, Clone)]
pub(crate) struct CachedSearch {
    search: Option<Search>,
    kind: MapKind,
    source: CellIndex,
    limit: f64,
    /// Chebyshev radius of the square the result depends on.
    reach: f64,
    version: u64,
    stop: Option<CellIndex>,
    /// Cleared when the caller knows the search is of no more use; the allocation stays.
    valid: bool,
}

impl CachedSearch {
    fn empty() -> CachedSearch {
        CachedSearch {
            valid: false,
            search: None,
            kind: MapKind::Board,
            source: 0,
            limit: -1.0,
            reach: 0.0,
            version: 0,
            stop: None,
        }
    }

    fn is_valid_for(&self, maps: &Maps, kind: MapKind, source: CellIndex, limit: f64) -> bool {
        self.valid
            && self.search.is_some()
            && self.kind == kind
            && self.source == source
            && self.stop.is_none()
            && self.limit >= limit
            && !maps.changed_near(kind, source, self.reach, self.version)
    }

    /// Makes this a search of radius at least `limit` from `source`, reusing it if possible.
    fn ensure(
        &mut self,
        maps: &Maps,
        topology: &Arc<Topology>,
        kind: MapKind,
        source: CellIndex,
        limit: f64,
    ) -> &Search {
        if self.is_valid_for(maps, kind, source, limit) {
            // Later checks need only look at changes after this one.
            self.version = maps.version(kind);
        } else {
            let search = self.search.get_or_insert_with(|| Search::new(topology));
            maps.run(kind, search, source, limit, None);
            self.valid = true;
            let far = search.reached().last().map_or(0.0, |r| r.1);
            self.kind = kind;
            self.source = source;
            self.limit = limit;
            self.reach = (far + 2.0).min(limit + 2.0);
            self.version = maps.version(kind);
            self.stop = None;
        }
        self.search.as_ref().expect("ensured")
    }

    /// Whether an aimed field (see [`Search::run_toward`]) that reached its target is still
    /// exactly what it was searched to be after the passability changes since: it settled the
    /// cells S whose length plus Manhattan distance to the target is at most the target's
    /// length d. Every cell on a shortest path to a cell of S is in S (the bound grows by at
    /// most one a step), so a cell blocked outside S lies on none of their shortest paths; and a
    /// path through a newly opened cell with no neighbour in S enters it from a cell outside S,
    /// whose length plus bound already exceeds d, so it shortens nothing in S and brings no cell
    /// into it. Changes near the field that touch neither (the usual case with many hunters
    /// sensing around it) then keep it.
    fn survives_changes(&self, maps: &Maps, kind: MapKind) -> bool {
        /// Longest change log looked through; past it the field is searched anew.
        const MOST_CHANGES: usize = 64;
        let Some(search) = &self.search else {
            return false;
        };
        if kind != MapKind::Board || !search.aimed() || !self.reach.is_finite() {
            return false;
        }
        let changes = maps.board.changes_since(self.version);
        changes.len() <= MOST_CHANGES
            && changes.iter().all(|&(c, blocked)| {
                if blocked {
                    search.distance(c).is_none()
                } else {
                    !search.touches_settled(c)
                }
            })
    }

    /// Makes this a search from `source` that has settled `target` (or found it unreachable),
    /// reusing the previous one if it still holds. Used for path fields from a goal.
    fn ensure_reaching(
        &mut self,
        maps: &Maps,
        topology: &Arc<Topology>,
        kind: MapKind,
        source: CellIndex,
        target: CellIndex,
    ) -> &Search {
        let reusable = self.valid
            && self.search.as_ref().is_some_and(|s| {
                self.kind == kind
                    && self.source == source
                    && (s.distance(target).is_some()
                        || self.stop.is_none() && self.limit.is_infinite())
            })
            && (!maps.changed_near(kind, source, self.reach, self.version)
                || self.survives_changes(maps, kind));
        if reusable {
            self.version = maps.version(kind);
        } else {
            let search = self.search.get_or_insert_with(|| Search::new(topology));
            maps.run_toward(kind, search, source, target);
            self.valid = true;
            // Settled in order of length plus the bound to the target, not of length.
            let far = search.reached().iter().fold(0.0, |m: f64, r| m.max(r.1));
            self.kind = kind;
            self.source = source;
            self.limit = f64::INFINITY;
            // An exhausted search (target unreachable) depends on everything it touched.
            self.reach = if search.distance(target).is_some() {
                far + 2.0
            } else {
                f64::INFINITY
            };
            self.version = maps.version(kind);
            self.stop = search.distance(target).map(|_| target);
        }
        self.search.as_ref().expect("ensured")
    }
}

/// The passable cells of the map `kind` as bit rows: the board's, or the true grid's (kept
/// by the cache, since the true grid never changes).
fn pass_bits<'m>(maps: &'m Maps, true_pass: &'m BitRows, kind: MapKind) -> &'m BitRows {
    match kind {
        MapKind::Board => maps.board.pass_bits(),
        MapKind::True => true_pass,
    }
}

/// The cells within a radius of a cell, with their distances.
pub(crate) type Ball = Rc<Vec<(CellIndex, f64)>>;

#[derive(Debug, Clone)]
struct CachedBall {
    cells: Ball,
    reach: f64,
    version: u64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct BallKey {
    kind: MapKind,
    centre: CellIndex,
    radius_bits: u64,
}

/// Most balls kept at once; beyond it the ball cache is emptied (a crude but bounded policy).
const MAX_BALLS: usize = 8192;

/// Whether a cached reach set still holds, bringing its version up to date if so: a change
/// can only matter within the window (blocks first: cheap), and then only if it touches the
/// reached cells (exact).
fn still_valid(
    maps: &Maps,
    kind: MapKind,
    centre: CellIndex,
    r: u32,
    w: &Reach,
    version: &mut u64,
) -> bool {
    let current = maps.version(kind);
    if *version == current {
        return true;
    }
    let (width, height) = (maps.grid.width(), maps.grid.height());
    // Few changes since the last check (the usual case): look at them directly.
    let few = current - *version <= 32;
    let still = (!few && !maps.changed_near(kind, centre, r as f64 + 1.0, *version))
        || maps
            .board
            .changes_since(*version)
            .iter()
            .all(|&(c, blocked)| {
                let (dx, dy) = (
                    (c % width).abs_diff(centre % width),
                    (c / width).abs_diff(centre / width),
                );
                // Farther than r in Manhattan distance, a cell lies on no path of at most r
                // steps (4-connected: a step changes x + y by one).
                dx + dy > r || !w.affected_by(c, blocked, width, height)
            });
    if still {
        *version = current;
    }
    still
}

/// The cached reach sets of one (map, radius) pair, by centre cell, with the board version
/// each was last known valid at.
type ReachSlot = (MapKind, u32, Vec<Option<(Rc<Reach>, u64)>>);

/// A cached reach set: its map, centre and radius.
type ReachKey = (MapKind, CellIndex, u32);

/// A whole-row reach set (see [`PathCache::whole_rows`]) with every cell's distance from its
/// centre ([`bits::reach4_rows_dist`]), so that passability changes are repaired in it or its
/// search resumed ([`bits::update_rows`]) instead of searched again: at such radii nearly
/// every change lies inside nearly every set, but it changes few of their distances.
#[derive(Debug, Clone)]
struct RowEntry {
    set: Rc<Reach>,
    dist: bits::Distances,
    /// The map version the set is valid at.
    version: u64,
    /// When it was last used (for eviction).
    used: u64,
}

impl RowEntry {
    fn bytes(&self) -> usize {
        let set = match &*self.set {
            Reach::Rows(rows) => rows.len_words() * 8,
            Reach::Window(_) => 0,
        };
        set + self.dist.bytes() + 64
    }
}

/// Most bytes the whole-row reach sets of one mission may hold (a 100 × 100 map's are 16 KB
/// each); past it the least recently used half is dropped.
const ROW_CACHE_BYTES: usize = 24 << 20;

/// Longest change log a whole-row set is repaired or resumed through; past it a new search is
/// cheaper. Measured (instructions, confined.hgs with 16 + 8 / 64 + 32 agents, simple.hgs at
/// 136 .. 136): 256 1.828 / 4.737 / 3.662 G, 64 1.823 / 4.713 / 3.663 G, 32 1.822 / 4.710 /
/// 3.687 G, 16 1.823 / 4.722 / 3.762 G.
const MAX_REPAIR_CHANGES: usize = 64;

/// Connected regions of a map, for the Euclidean metric's "is there a path" question.
#[derive(Debug, Clone, Default)]
struct Components {
    labels: Vec<u32>,
    version: Option<u64>,
}

/// Every distance cache of one mission.
#[derive(Debug, Clone)]
pub struct PathCache {
    topology: Arc<Topology>,
    moves: Moves,
    metric: DistanceKind,
    width: u32,
    /// Per agent: its distances on the board, to the radius last asked for.
    agent_board: Vec<CachedSearch>,
    /// Per agent: its distances on the true map.
    agent_true: Vec<CachedSearch>,
    /// Per agent: the field from its job's cell, for stepping (MODEL M9.5).
    plan: Vec<CachedSearch>,
    balls: HashMap<BallKey, CachedBall>,
    scratch: Search,
    components: [Components; 2],
    /// Bit-parallel reach sets (4-connected path metric only), by map, centre and radius.
    windows: HashMap<ReachKey, (Rc<Reach>, u64), FxBuildHasher>,
    /// The same cache for the few (map, radius) pairs a mission uses most, indexed by cell:
    /// no hashing and no eviction.
    reach_slots: Vec<ReachSlot>,
    true_pass: BitRows,
    scratch_bits: bits::Scratch,
    scratch_rows: bits::RowScratch,
    spare: Reach,
    /// The same for whole-row sets.
    spare_rows: BitRows,
    /// Whole-row reach sets by map, centre and radius, with their distances (bounded).
    rows: HashMap<ReachKey, RowEntry, FxBuildHasher>,
    rows_bytes: usize,
    rows_clock: u64,
    repair: bits::RepairScratch,
    /// The least radius whose reach sets are whole rows though a window would do (see
    /// [`PathCache::whole_rows`]).
    rows_from: u32,
    /// Whether the bit-parallel fast path may be used (tests compare it with the plain one).
    pub(crate) bit_parallel: bool,
    /// Counters of the current decision, by (cell, kind of counter); see [`CounterMemo`].
    pub(crate) memo: CounterMemo,
    /// Per (team, map, radius), how many agents' reach sets hold each cell, kept up to date
    /// as agents move (see [`super::counts`]).
    pub(crate) counts: Counts,
}

/// Per-decision memory of counters (MODEL M4.3), valid for one decision only: positions do not
/// change during a decision, so a job's counters are computed once however many neighbourhoods
/// it belongs to. Dense and stamped, so starting a decision costs nothing.
#[derive(Debug, Clone)]
pub(crate) struct CounterMemo {
    stamp: Vec<u32>,
    value: Vec<(u32, u32)>,
    epoch: u32,
}

impl CounterMemo {
    fn new(cells: usize) -> CounterMemo {
        CounterMemo {
            stamp: vec![0; cells * 4],
            value: vec![(0, 0); cells * 4],
            epoch: 1,
        }
    }

    /// Forgets everything (a new decision).
    pub(crate) fn clear(&mut self) {
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            self.stamp.fill(0);
            self.epoch = 1;
        }
    }

    #[inline]
    fn slot(cell: CellIndex, frontier: bool, both: bool) -> usize {
        cell as usize * 4 + (frontier as usize) * 2 + both as usize
    }

    #[inline]
    pub(crate) fn get(&self, cell: CellIndex, frontier: bool, both: bool) -> Option<(u32, u32)> {
        let i = Self::slot(cell, frontier, both);
        (self.stamp[i] == self.epoch).then(|| self.value[i])
    }

    #[inline]
    pub(crate) fn set(&mut self, cell: CellIndex, frontier: bool, both: bool, v: (u32, u32)) {
        let i = Self::slot(cell, frontier, both);
        self.stamp[i] = self.epoch;
        self.value[i] = v;
    }
}

impl PathCache {
    pub fn new(grid: &Grid, moves: Moves, metric: DistanceKind, agents: usize) -> PathCache {
        let topology = Arc::new(Topology::new(grid.width(), grid.height(), moves));
        PathCache {
            moves,
            metric,
            width: grid.width(),
            agent_board: vec![CachedSearch::empty(); agents],
            agent_true: vec![CachedSearch::empty(); agents],
            plan: vec![CachedSearch::empty(); agents],
            rows: HashMap::default(),
            rows_bytes: 0,
            rows_clock: 0,
            repair: bits::RepairScratch::default(),
            // A window from this radius spans nine tenths of the grid's longer side or more.
            rows_from: (9 * grid.width().max(grid.height())).div_ceil(20),
            balls: HashMap::new(),
            scratch: Search::new(&topology),
            memo: CounterMemo::new(grid.len()),
            counts: Counts::default(),
            windows: HashMap::default(),
            reach_slots: Vec::new(),
            bit_parallel: true,
            scratch_bits: bits::Scratch::default(),
            scratch_rows: bits::RowScratch::default(),
            spare: Reach::Window(bits::Window::empty()),
            spare_rows: BitRows::new(0, 0, false),
            true_pass: BitRows::from_fn(grid.width(), grid.height(), |c| grid.is_free(c)),
            components: [Components::default(), Components::default()],
            topology,
        }
    }

    pub fn moves(&self) -> Moves {
        self.moves
    }

    /// Whether reach sets of radius `r` are kept as whole rows rather than windows: past a
    /// window's radius, and from the radius whose window spans nearly the whole grid. There
    /// whole rows are no larger, and they keep their distances, so that a passability change
    /// is repaired or their search resumed rather than searched anew (on the paper's 100 × 100
    /// maps, instructions with windows and with rows: Figure 6a's point 61 .. 91 at horizon
    /// 300 1.12 G and 0.79 G, 46 .. 106 1.37 G and 1.22 G; but 31 .. 61 0.47 G and 0.58 G).
    pub(crate) fn whole_rows(&self, r: u32) -> bool {
        r > bits::MAX_WINDOW_RADIUS || r >= self.rows_from
    }

    pub(crate) fn metric(&self) -> DistanceKind {
        self.metric
    }

    fn euclid(&self, a: CellIndex, b: CellIndex) -> f64 {
        let w = self.width as i64;
        let (ax, ay) = (a as i64 % w, a as i64 / w);
        let (bx, by) = (b as i64 % w, b as i64 / w);
        (((ax - bx).pow(2) + (ay - by).pow(2)) as f64).sqrt()
    }

    /// The connected region of every cell of `kind` (`u32::MAX` for impassable cells), kept
    /// until its passability changes; the true map's never do.
    pub fn regions(&mut self, maps: &Maps, kind: MapKind) -> &[u32] {
        self.component_labels(maps, kind)
    }

    fn component_labels(&mut self, maps: &Maps, kind: MapKind) -> &[u32] {
        let slot = match kind {
            MapKind::Board => 0,
            MapKind::True => 1,
        };
        let version = maps.version(kind);
        if self.components[slot].version != Some(version) {
            let labels = match kind {
                MapKind::Board => paths::regions(maps.board, self.moves).0,
                MapKind::True => paths::regions(maps.grid, self.moves).0,
            };
            self.components[slot] = Components {
                labels,
                version: Some(version),
            };
        }
        &self.components[slot].labels
    }

    /// Whether a path joins `a` and `b`: both passable and in one region. (Agents always stand
    /// on passable cells of both maps: free on the true map, so never a known obstacle.)
    fn connected(&mut self, maps: &Maps, kind: MapKind, a: CellIndex, b: CellIndex) -> bool {
        let labels = self.component_labels(maps, kind);
        labels[a as usize] != u32::MAX && labels[a as usize] == labels[b as usize]
    }

    /// The distance from agent `agent` standing on `from` to `to` on map `kind`, where the
    /// caller needs exact answers up to `limit` (beyond it, infinity may be returned).
    pub(crate) fn agent_distance(
        &mut self,
        maps: &Maps,
        kind: MapKind,
        agent: u32,
        from: CellIndex,
        to: CellIndex,
        limit: f64,
    ) -> f64 {
        match self.metric {
            DistanceKind::Path => {
                let slot = match kind {
                    MapKind::Board => &mut self.agent_board[agent as usize],
                    MapKind::True => &mut self.agent_true[agent as usize],
                };
                slot.ensure(maps, &self.topology, kind, from, limit)
                    .distance_or_inf(to)
            }
            DistanceKind::Euclidean => {
                let d = self.euclid(from, to);
                if paths::length_le(d, limit) && self.connected(maps, kind, from, to) {
                    d
                } else {
                    f64::INFINITY
                }
            }
        }
    }

    /// The cells within `radius` of agent `agent` standing on `from`, with distances, on `kind`.
    /// Only cells a path reaches are listed (MODEL M9.10).
    pub(crate) fn agent_reach(
        &mut self,
        maps: &Maps,
        kind: MapKind,
        agent: u32,
        from: CellIndex,
        radius: f64,
    ) -> Vec<(CellIndex, f64)> {
        match self.metric {
            DistanceKind::Path => {
                let slot = match kind {
                    MapKind::Board => &mut self.agent_board[agent as usize],
                    MapKind::True => &mut self.agent_true[agent as usize],
                };
                let s = slot.ensure(maps, &self.topology, kind, from, radius);
                s.reached()
                    .iter()
                    .copied()
                    .filter(|&(_, d)| paths::length_le(d, radius))
                    .collect()
            }
            DistanceKind::Euclidean => self.ball(maps, kind, from, radius).to_vec(),
        }
    }

    /// The cells within `radius` of `centre` on `kind`, with distances (cached).
    pub(crate) fn ball(
        &mut self,
        maps: &Maps,
        kind: MapKind,
        centre: CellIndex,
        radius: f64,
    ) -> Ball {
        let key = BallKey {
            kind,
            centre,
            radius_bits: radius.to_bits(),
        };
        if let Some(b) = self.balls.get_mut(&key) {
            if !maps.changed_near(kind, centre, b.reach, b.version) {
                b.version = maps.version(kind);
                return Rc::clone(&b.cells);
            }
        }
        let cells: Vec<(CellIndex, f64)> = match self.metric {
            DistanceKind::Path => {
                maps.run(kind, &mut self.scratch, centre, radius, None);
                self.scratch.reached().to_vec()
            }
            DistanceKind::Euclidean => {
                let w = self.width as i64;
                let h = (maps.grid.len() as i64) / w;
                let (cx, cy) = (centre as i64 % w, centre as i64 / w);
                let r = radius.max(0.0).floor() as i64;
                let mut out = Vec::new();
                for y in (cy - r).max(0)..=(cy + r).min(h - 1) {
                    for x in (cx - r).max(0)..=(cx + r).min(w - 1) {
                        let c = (y * w + x) as CellIndex;
                        let d = self.euclid(centre, c);
                        if paths::length_le(d, radius) && self.connected(maps, kind, centre, c) {
                            out.push((c, d));
                        }
                    }
                }
                out
            }
        };
        let reach = match self.metric {
            // Euclidean balls depend on connectivity, which any change anywhere can alter.
            DistanceKind::Euclidean => f64::INFINITY,
            DistanceKind::Path => cells.last().map_or(0.0, |c| c.1 + 2.0).min(radius + 2.0),
        };
        if self.balls.len() >= MAX_BALLS {
            self.balls.clear();
        }
        let ball = Rc::new(cells);
        self.balls.insert(
            key,
            CachedBall {
                cells: Rc::clone(&ball),
                reach,
                version: maps.version(kind),
            },
        );
        ball
    }

    /// The path field from `goal` that has settled `from`, for agent `agent`'s stepping. Its
    /// distances are path lengths whatever the metric: agents move along paths.
    pub(crate) fn plan_field(
        &mut self,
        maps: &Maps,
        kind: MapKind,
        agent: u32,
        goal: CellIndex,
        from: CellIndex,
    ) -> &Search {
        self.plan[agent as usize].ensure_reaching(maps, &self.topology, kind, goal, from)
    }

    /// Forgets an agent's plan field (its job changed); keeps its memory for the next one.
    pub(crate) fn drop_plan(&mut self, agent: u32) {
        self.plan[agent as usize].valid = false;
    }

    /// The whole-cell radius of the bit-parallel fast path for a distance limit, if it applies:
    /// 4-connected path lengths are whole numbers, so `d ≤ radius` is "within ⌊radius⌋ steps"
    /// (and no path is longer than the number of cells).
    pub(crate) fn fast_radius(&self, radius: f64) -> Option<u32> {
        let r = (radius * (1.0 + paths::LENGTH_TOLERANCE))
            .floor()
            .min(self.topology.cells() as f64);
        (self.bit_parallel
            && self.metric == DistanceKind::Path
            && self.moves == Moves::Four
            && r >= 0.0)
            .then_some(r as u32)
    }

    /// The cells within `r` steps of `centre` on `kind` (cached until a passability change
    /// within its reach).
    pub fn reach(&mut self, maps: &Maps, kind: MapKind, centre: CellIndex, r: u32) -> Rc<Reach> {
        if self.whole_rows(r) {
            return self.row_reach(maps, kind, centre, r);
        }
        const SLOTS: usize = 6;
        let slot = match self
            .reach_slots
            .iter()
            .position(|s| s.0 == kind && s.1 == r)
        {
            Some(i) => Some(i),
            None if self.reach_slots.len() < SLOTS => {
                self.reach_slots
                    .push((kind, r, vec![None; self.topology.cells()]));
                Some(self.reach_slots.len() - 1)
            }
            None => None,
        };
        let entry = match slot {
            Some(i) => self.reach_slots[i].2[centre as usize].as_mut(),
            None => self.windows.get_mut(&(kind, centre, r)),
        };
        if let Some((w, version)) = entry {
            if still_valid(maps, kind, centre, r, w, version) {
                return Rc::clone(w);
            }
            // Searched anew in its own memory when nothing else holds it (a candidate's set
            // usually): no allocation.
            if let Some(Reach::Window(win)) = Rc::get_mut(w) {
                let pass = pass_bits(maps, &self.true_pass, kind);
                bits::reach4_shortcut(pass, centre, r, win, &mut self.scratch_bits);
                *version = maps.version(kind);
                return Rc::clone(w);
            }
        }
        let pass = pass_bits(maps, &self.true_pass, kind);
        let reach = Rc::new(Reach::compute_set(
            pass,
            centre,
            r,
            &mut self.scratch_bits,
            &mut self.scratch_rows,
        ));
        let stored = (Rc::clone(&reach), maps.version(kind));
        match slot {
            Some(i) => self.reach_slots[i].2[centre as usize] = Some(stored),
            None => {
                if self.windows.len() >= 4 * MAX_BALLS {
                    self.windows.clear();
                }
                self.windows.insert((kind, centre, r), stored);
            }
        }
        reach
    }

    /// [`PathCache::reach`] past a window's radius: kept with distances, repaired after
    /// passability changes, and shared by every use of one (map, centre, radius), candidate
    /// neighbourhoods and agents' sets alike.
    fn row_reach(&mut self, maps: &Maps, kind: MapKind, centre: CellIndex, r: u32) -> Rc<Reach> {
        match self.row_entry(maps, kind, centre, r, false) {
            Some(e) => Rc::clone(&e.set),
            None => {
                let pass = pass_bits(maps, &self.true_pass, kind);
                Rc::new(Reach::compute_set(
                    pass,
                    centre,
                    r,
                    &mut self.scratch_bits,
                    &mut self.scratch_rows,
                ))
            }
        }
    }

    /// The kept whole-row reach set of `centre` and radius `r` on `kind`, up to date (repaired,
    /// or searched anew when a repair would cost more); `None` for radii too large to keep
    /// distances of. Its distances are kept once the set is asked for again after a change
    /// (or with `with_distances`): most sets of agents that move on never are, and a search
    /// that writes distances costs twice one that does not.
    fn row_entry(
        &mut self,
        maps: &Maps,
        kind: MapKind,
        centre: CellIndex,
        r: u32,
        with_distances: bool,
    ) -> Option<&RowEntry> {
        if r > bits::MAX_DIST_RADIUS {
            return None;
        }
        let key = (kind, centre, r);
        let current = maps.version(kind);
        self.rows_clock += 1;
        let clock = self.rows_clock;
        let pass = pass_bits(maps, &self.true_pass, kind);
        let mut distances = with_distances;
        let up_to_date = match self.rows.get_mut(&key) {
            Some(e) if with_distances && e.dist.is_empty() => {
                e.used = clock;
                false
            }
            Some(e) if e.version != current && e.dist.is_empty() => {
                e.used = clock;
                distances = true;
                false
            }
            Some(e) => {
                e.used = clock;
                e.version == current || {
                    // Only the board changes (the true map's version stays 0).
                    let changes = maps.board.changes_since(e.version);
                    // A repair costs a few hundred instructions a changed cell, a new search
                    // with distances ~40 a cell, and a repair that gives up has cost its work
                    // for nothing: only small repairs pay (simple.hgs at R = 136, horizon 150:
                    // a sixteenth of the cells 6.28 G instructions, 1/64 5.55 G, 1/1024 5.27 G).
                    let budget = e.dist.cells() / 1024;
                    let repaired = changes.len() <= MAX_REPAIR_CHANGES
                        && match Rc::make_mut(&mut e.set) {
                            Reach::Rows(set) => bits::update_rows(
                                set,
                                &mut e.dist,
                                centre,
                                r,
                                pass,
                                changes,
                                &mut self.repair,
                                &mut self.scratch_rows,
                                budget,
                            ),
                            Reach::Window(_) => false,
                        };
                    if repaired {
                        e.version = current;
                    }
                    distances = true;
                    repaired
                }
            }
            None => false,
        };
        if !up_to_date {
            let (mut set, mut dist) = match self.rows.remove(&key) {
                Some(old) => {
                    self.rows_bytes -= old.bytes();
                    let set = match Rc::try_unwrap(old.set) {
                        Ok(Reach::Rows(rows)) => rows,
                        _ => BitRows::new(1, 1, false),
                    };
                    (set, old.dist)
                }
                None => (BitRows::new(1, 1, false), bits::Distances::default()),
            };
            if distances {
                bits::reach4_rows_dist(
                    pass,
                    centre,
                    r,
                    &mut set,
                    &mut dist,
                    &mut self.scratch_rows,
                );
            } else {
                bits::reach4_rows_set(pass, centre, r, &mut set, &mut self.scratch_rows);
                dist = bits::Distances::default();
            }
            let entry = RowEntry {
                set: Rc::new(Reach::Rows(set)),
                dist,
                version: current,
                used: clock,
            };
            if self.rows_bytes + entry.bytes() > ROW_CACHE_BYTES {
                self.evict_rows();
            }
            self.rows_bytes += entry.bytes();
            self.rows.insert(key, entry);
        }
        self.rows.get(&key)
    }

    /// Drops the least recently used half of the whole-row reach sets.
    fn evict_rows(&mut self) {
        let mut used: Vec<u64> = self.rows.values().map(|e| e.used).collect();
        if used.is_empty() {
            return;
        }
        let mid = used.len() / 2;
        let (_, &mut threshold, _) = used.select_nth_unstable(mid);
        self.rows.retain(|_, e| e.used > threshold);
        self.rows_bytes = self.rows.values().map(RowEntry::bytes).sum();
    }

    /// [`PathCache::reach`] ∩ `set`, in a set whose memory is reused (give it back with
    /// [`PathCache::recycle`]).
    pub(crate) fn masked_reach(
        &mut self,
        maps: &Maps,
        kind: MapKind,
        centre: CellIndex,
        r: u32,
        set: &BitRows,
    ) -> Reach {
        let reach = self.reach(maps, kind, centre, r);
        match &*reach {
            Reach::Window(w) => {
                let mut out = match std::mem::replace(
                    &mut self.spare,
                    Reach::Window(bits::Window::empty()),
                ) {
                    Reach::Window(out) => out,
                    Reach::Rows(_) => bits::Window::empty(),
                };
                w.intersect_into(set, &mut out);
                Reach::Window(out)
            }
            Reach::Rows(rows) => {
                let mut out = self.take_spare_rows();
                rows.intersect_into(set, &mut out);
                Reach::Rows(out)
            }
        }
    }

    /// [`PathCache::masked_reach`] with its number of cells and the number of them in `also`
    /// (0 without), counted as it is made where it is whole rows.
    pub(crate) fn masked_reach_counted(
        &mut self,
        maps: &Maps,
        kind: MapKind,
        centre: CellIndex,
        r: u32,
        set: &BitRows,
        also: Option<&Reach>,
    ) -> (Reach, u32, u32) {
        if let (true, Some(Reach::Rows(also))) = (self.whole_rows(r), also) {
            let reach = self.reach(maps, kind, centre, r);
            if let Reach::Rows(rows) = &*reach {
                let mut out = self.take_spare_rows();
                let (len, shared) = rows.intersect_counting(set, also, &mut out);
                return (Reach::Rows(out), len, shared);
            }
        }
        let out = self.masked_reach(maps, kind, centre, r, set);
        let (len, shared) = (out.len(), also.map_or(0, |a| out.count_and(a)));
        (out, len, shared)
    }

    /// The whole-row set kept for reuse: one such set a candidate at large margins, so not
    /// allocated anew.
    fn take_spare_rows(&mut self) -> BitRows {
        std::mem::replace(&mut self.spare_rows, BitRows::new(0, 0, false))
    }

    /// Returns a set from [`PathCache::masked_reach`] for reuse.
    pub(crate) fn recycle(&mut self, set: Reach) {
        match set {
            Reach::Window(_) => self.spare = set,
            Reach::Rows(rows) => self.spare_rows = rows,
        }
    }

    /// The cells of `set` within `r` steps of `centre` on `kind`, with their distances, in
    /// increasing cell index (one layered bit-parallel search; not cached).
    pub(crate) fn members(
        &mut self,
        maps: &Maps,
        kind: MapKind,
        centre: CellIndex,
        r: u32,
        set: &BitRows,
    ) -> Vec<(CellIndex, f64)> {
        let w = self.width as i64;
        let mut out = Vec::new();
        // Whole rows (see `whole_rows`): the kept set has every distance.
        if self.whole_rows(r) {
            if let Some(entry) = self.row_entry(maps, kind, centre, r, true) {
                if let Reach::Rows(rows) = &*entry.set {
                    rows.for_each_common(set, |c| out.push((c, entry.dist.get(c) as f64)));
                    return out;
                }
            }
        }
        // The members are usually few: find them with the (cached) reach set first, then
        // label only them with the layers of a search.
        let found = self.masked_reach(maps, kind, centre, r, set);
        if let Reach::Window(win) = &found {
            if win.is_diamond() {
                // No obstacle within reach: lengths are Manhattan distances.
                let (cx, cy) = win.centre();
                win.for_each(|x, y| {
                    out.push((
                        (y * w + x) as CellIndex,
                        ((x - cx).abs() + (y - cy).abs()) as f64,
                    ));
                });
                self.recycle(found);
                out.sort_unstable_by_key(|&(c, _)| c);
                return out;
            }
        }
        let rows: Option<Vec<u128>> = match &found {
            Reach::Window(win) if !win.is_empty() => Some(win.rows().to_vec()),
            Reach::Window(_) => {
                self.recycle(found);
                return out;
            }
            Reach::Rows(_) => None,
        };
        self.recycle(found);
        let pass = pass_bits(maps, &self.true_pass, kind);
        let y0 = (centre / self.width) as i64 - r as i64;
        Reach::compute_layers(
            pass,
            centre,
            r,
            &mut self.scratch_bits,
            &mut self.scratch_rows,
            |k, y, x0, layer| {
                let row = match &rows {
                    Some(rows) => rows[(y - y0) as usize] & layer,
                    None => set.window_row(y, x0, 128) & layer,
                };
                bits::for_each_bit(row, x0, |x| out.push(((y * w + x) as CellIndex, k as f64)));
            },
        );
        out.sort_unstable_by_key(|&(c, _)| c);
        out
    }

    /// A search from `sources` on `kind` that stops after the first length at which `visit`
    /// finds something (see [`Search::run_sources`]); not cached.
    pub(crate) fn search_sources(
        &mut self,
        maps: &Maps,
        kind: MapKind,
        sources: &[CellIndex],
        limit: f64,
        visit: impl FnMut(CellIndex, f64, u32) -> bool,
    ) -> Vec<(CellIndex, f64)> {
        match kind {
            MapKind::Board => self.scratch.run_sources(maps.board, sources, limit, visit),
            MapKind::True => self.scratch.run_sources(maps.grid, sources, limit, visit),
        }
    }

    /// The distance between two cells on `kind` (MODEL M4.1; one search, not cached).
    pub fn distance(&mut self, maps: &Maps, kind: MapKind, a: CellIndex, b: CellIndex) -> f64 {
        match self.metric {
            DistanceKind::Path => {
                maps.run(kind, &mut self.scratch, a, f64::INFINITY, Some(b));
                self.scratch.distance_or_inf(b)
            }
            DistanceKind::Euclidean => {
                if self.connected(maps, kind, a, b) {
                    self.euclid(a, b)
                } else {
                    f64::INFINITY
                }
            }
        }
    }

    /// The grid's neighbourhood structure.
    pub fn topology(&self) -> &Arc<Topology> {
        &self.topology
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::board::Known;
    use proptest::prelude::*;

    proptest! {
        /// A stepping field kept through passability changes (`survives_changes`) has the
        /// distances of a new aimed search on the changed board at every cell. Boards up to
        /// two words wide, a few obstacles, then a batch of random cells blocked or opened (the
        /// test below has fields that are kept, and ones that are not).
        #[test]
        fn a_stepping_field_kept_through_changes_is_a_new_search(
            (w, h) in (2u32..100, 2u32..24),
            obstacles in proptest::collection::vec((0u32..100, 0u32..24), 0..60),
            changes in proptest::collection::vec(((0u32..100, 0u32..24), any::<bool>()), 1..12),
            (goal, from) in ((0u32..100, 0u32..24), (0u32..100, 0u32..24)),
        ) {
            let at = |(x, y): (u32, u32)| (y % h) * w + x % w;
            let grid = Grid::new(w as u64, h as u64).unwrap();
            let mut board = Board::new(w, h);
            for &o in &obstacles {
                board.set_known(at(o), Known::Obstacle);
            }
            let (goal, from) = (at(goal), at(from));
            board.set_known(goal, Known::Free);
            board.set_known(from, Known::Free);
            let mut cache = PathCache::new(&grid, Moves::Four, DistanceKind::Path, 1);
            let maps = Maps { board: &board, grid: &grid };
            cache.plan_field(&maps, MapKind::Board, 0, goal, from);
            for &(c, blocked) in &changes {
                let c = at(c);
                if c != goal && c != from {
                    board.set_known(c, if blocked { Known::Obstacle } else { Known::Free });
                }
            }
            let maps = Maps { board: &board, grid: &grid };
            if cache.plan[0].survives_changes(&maps, MapKind::Board) {
                let kept = cache.plan[0].search.as_ref().unwrap();
                let mut fresh = Search::new(&cache.topology);
                fresh.run_toward(&board, goal, from);
                for c in 0..w * h {
                    prop_assert_eq!(kept.distance(c), fresh.distance(c), "cell {}", c);
                }
            }
        }
    }

    #[test]
    fn a_stepping_field_is_kept_when_a_change_beside_it_touches_none_of_its_cells() {
        // On an open 20 × 20 board the field from (2, 10) aimed at (8, 10) settles the cells
        // of the straight row between them (length plus bound = 6) and no others.
        let grid = Grid::new(20, 20).unwrap();
        let mut board = Board::new(20, 20);
        let mut cache = PathCache::new(&grid, Moves::Four, DistanceKind::Path, 1);
        let (goal, from) = (10 * 20 + 2, 10 * 20 + 8);
        let maps = Maps {
            board: &board,
            grid: &grid,
        };
        cache.plan_field(&maps, MapKind::Board, 0, goal, from);
        // Two rows off the field's row: near it, on none of its cells nor next to them.
        board.set_known(12 * 20 + 5, Known::Obstacle);
        let maps = Maps {
            board: &board,
            grid: &grid,
        };
        assert!(maps.changed_near(
            MapKind::Board,
            goal,
            cache.plan[0].reach,
            cache.plan[0].version
        ));
        assert!(cache.plan[0].survives_changes(&maps, MapKind::Board));
        // Next to a settled cell, an opened cell may shorten a path: searched anew.
        board.set_known(12 * 20 + 5, Known::Free);
        board.set_known(11 * 20 + 5, Known::Obstacle);
        board.set_known(11 * 20 + 5, Known::Free);
        let maps = Maps {
            board: &board,
            grid: &grid,
        };
        assert!(!cache.plan[0].survives_changes(&maps, MapKind::Board));
        // A blocked settled cell: searched anew.
        let mut cache = PathCache::new(&grid, Moves::Four, DistanceKind::Path, 1);
        cache.plan_field(&maps, MapKind::Board, 0, goal, from);
        board.set_known(10 * 20 + 5, Known::Obstacle);
        let maps = Maps {
            board: &board,
            grid: &grid,
        };
        assert!(!cache.plan[0].survives_changes(&maps, MapKind::Board));
    }

    #[test]
    fn a_cached_ball_is_recomputed_only_after_a_nearby_passability_change() {
        let grid = Grid::new(40, 40).unwrap();
        let mut board = Board::new(40, 40);
        let mut cache = PathCache::new(&grid, Moves::Four, DistanceKind::Path, 1);
        let maps = Maps {
            board: &board,
            grid: &grid,
        };
        let a = cache.ball(&maps, MapKind::Board, 0, 3.0);
        assert_eq!(a.len(), 10, "a 4-connected ball of radius 3 in a corner");
        let b = cache.ball(&maps, MapKind::Board, 0, 3.0);
        assert!(Rc::ptr_eq(&a, &b), "reused");
        // A far obstacle leaves it alone; a near one forces a recomputation.
        board.set_known(39 * 40 + 39, Known::Obstacle);
        let maps = Maps {
            board: &board,
            grid: &grid,
        };
        assert!(Rc::ptr_eq(&a, &cache.ball(&maps, MapKind::Board, 0, 3.0)));
        board.set_known(1, Known::Obstacle);
        let maps = Maps {
            board: &board,
            grid: &grid,
        };
        let c = cache.ball(&maps, MapKind::Board, 0, 3.0);
        assert!(!Rc::ptr_eq(&a, &c));
        // (0,0); (0,1); (0,2), (1,1); (0,3), (1,2), (2,1): the obstacle at (1,0) cuts the rest.
        assert_eq!(c.len(), 7, "{c:?}");
    }

    #[test]
    fn a_window_set_is_kept_when_a_cell_opens_beyond_its_radius_in_manhattan_distance() {
        // Radius 3 around (10, 10) on an open board: (13, 11) is 4 steps away but next to the
        // reached (13, 10) and (12, 11). Blocked and then unknown again, it changes nothing
        // within 3 steps, and the set is kept; (11, 11), 2 steps away, changes the set.
        let grid = Grid::new(30, 30).unwrap();
        let mut board = Board::new(30, 30);
        let mut cache = PathCache::new(&grid, Moves::Four, DistanceKind::Path, 1);
        let at = |x: u32, y: u32| y * 30 + x;
        let set = |cache: &mut PathCache, board: &Board| {
            let maps = Maps { board, grid: &grid };
            cache.reach(&maps, MapKind::Board, at(10, 10), 3)
        };
        let a = set(&mut cache, &board);
        assert_eq!(a.len(), 25);
        board.set_known(at(13, 11), Known::Obstacle);
        board.set_known(at(13, 11), Known::Unknown);
        let b = set(&mut cache, &board);
        assert!(Rc::ptr_eq(&a, &b), "kept: the opened cell is 4 steps away");
        board.set_known(at(11, 11), Known::Obstacle);
        let c = set(&mut cache, &board);
        assert!(!Rc::ptr_eq(&a, &c));
        assert_eq!(
            c.len(),
            24,
            "the obstacle leaves the set; every other cell goes round it"
        );
    }

    #[test]
    fn a_whole_row_set_is_repaired_after_an_obstacle_inside_it_and_the_cache_stays_bounded() {
        // Radius 100 on a 100 × 100 board: whole rows. A wall seen inside the kept set (and a
        // gap in it decaying to unknown) must give what a new search gives, distances too.
        let grid = Grid::new(100, 100).unwrap();
        let mut board = Board::new(100, 100);
        let mut cache = PathCache::new(&grid, Moves::Four, DistanceKind::Path, 1);
        let centre = 50 * 100 + 20;
        let fresh = |board: &Board| {
            let mut out = BitRows::new(1, 1, false);
            let mut dist = bits::Distances::default();
            bits::reach4_rows_dist(
                board.pass_bits(),
                centre,
                100,
                &mut out,
                &mut dist,
                &mut bits::RowScratch::default(),
            );
            let members: Vec<(CellIndex, f64)> = (0..10_000)
                .filter(|&c| out.get(c) && board.frontier_bits().get(c))
                .map(|c| (c, dist.get(c) as f64))
                .collect();
            (Reach::Rows(out), members)
        };
        for step in 0..4 {
            match step {
                1 => (10..90).for_each(|y| {
                    board.set_known(y * 100 + 40, Known::Obstacle);
                }),
                2 => {
                    board.set_known(50 * 100 + 40, Known::Unknown);
                }
                3 => (0..100).for_each(|y| {
                    board.set_known(y * 100 + 41, Known::Obstacle);
                }),
                _ => {}
            }
            (0..100).for_each(|x| {
                board.set_known(95 * 100 + x, Known::Free);
            });
            let maps = Maps {
                board: &board,
                grid: &grid,
            };
            let (set, members) = fresh(&board);
            let got = cache.members(&maps, MapKind::Board, centre, 100, board.frontier_bits());
            assert_eq!(got, members, "members after step {step}");
            assert_eq!(*cache.reach(&maps, MapKind::Board, centre, 100), set);
        }
        // Many kept sets with distances: the oldest go, the memory stays under its bound.
        let maps = Maps {
            board: &board,
            grid: &grid,
        };
        for c in (0..10_000).step_by(3) {
            cache.members(&maps, MapKind::Board, c, 100, board.frontier_bits());
            assert!(cache.rows_bytes <= ROW_CACHE_BYTES, "{}", cache.rows_bytes);
        }
        assert!(
            cache.rows.len() < 10_000 / 3,
            "evicted: {}",
            cache.rows.len()
        );
    }

    #[test]
    fn euclidean_distance_is_infinite_without_a_path() {
        let mut grid = Grid::new(5, 1).unwrap();
        grid.set_free(2, false);
        let board = Board::new(5, 1);
        let mut cache = PathCache::new(&grid, Moves::Four, DistanceKind::Euclidean, 1);
        let maps = Maps {
            board: &board,
            grid: &grid,
        };
        assert_eq!(
            cache.agent_distance(&maps, MapKind::True, 0, 0, 1, 10.0),
            1.0
        );
        assert_eq!(
            cache.agent_distance(&maps, MapKind::True, 0, 0, 4, 10.0),
            f64::INFINITY
        );
        assert_eq!(
            cache.agent_distance(&maps, MapKind::Board, 0, 0, 4, 10.0),
            4.0,
            "unknown counts as free"
        );
    }
}
