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

use super::board::Board;
use super::paths::{self, PassMap, Search};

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

    fn run(&self, kind: MapKind, search: &mut Search, moves: Moves, source: CellIndex, limit: f64, stop: Option<CellIndex>) {
        match kind {
            MapKind::Board => search.run(self.board, moves, source, limit, stop),
            MapKind::True => search.run(self.grid, moves, source, limit, stop),
        }
    }

    pub fn passable(&self, kind: MapKind, cell: CellIndex) -> bool {
        match kind {
            MapKind::Board => self.board.passable(cell),
            MapKind::True => self.grid.is_free(cell),
        }
    }
}

/// A dense search remembered with what it was computed for.
#[derive(Debug, Clone)]
pub struct CachedSearch {
    search: Option<Search>,
    kind: MapKind,
    source: CellIndex,
    limit: f64,
    /// Chebyshev radius of the square the result depends on.
    reach: f64,
    version: u64,
    stop: Option<CellIndex>,
}

impl CachedSearch {
    fn empty() -> CachedSearch {
        CachedSearch {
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
        self.search.is_some()
            && self.kind == kind
            && self.source == source
            && self.stop.is_none()
            && self.limit >= limit
            && !maps.changed_near(kind, source, self.reach, self.version)
    }

    /// Makes this a search of radius at least `limit` from `source`, reusing it if possible.
    fn ensure(&mut self, maps: &Maps, moves: Moves, cells: usize, kind: MapKind, source: CellIndex, limit: f64) -> &Search {
        if !self.is_valid_for(maps, kind, source, limit) {
            let search = self.search.get_or_insert_with(|| Search::new(cells));
            maps.run(kind, search, moves, source, limit, None);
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

    /// Makes this a search from `source` that has settled `target` (or found it unreachable),
    /// reusing the previous one if it still holds. Used for path fields from a goal.
    fn ensure_reaching(&mut self, maps: &Maps, moves: Moves, cells: usize, kind: MapKind, source: CellIndex, target: CellIndex) -> &Search {
        let reusable = self.search.as_ref().is_some_and(|s| {
            self.kind == kind
                && self.source == source
                && (s.distance(target).is_some() || self.stop.is_none() && self.limit.is_infinite())
        }) && !maps.changed_near(kind, source, self.reach, self.version);
        if !reusable {
            let search = self.search.get_or_insert_with(|| Search::new(cells));
            maps.run(kind, search, moves, source, f64::INFINITY, Some(target));
            let far = search.reached().last().map_or(0.0, |r| r.1);
            self.kind = kind;
            self.source = source;
            self.limit = f64::INFINITY;
            // An exhausted search (target unreachable) depends on everything it touched.
            self.reach = if search.distance(target).is_some() { far + 2.0 } else { f64::INFINITY };
            self.version = maps.version(kind);
            self.stop = search.distance(target).map(|_| target);
        }
        self.search.as_ref().expect("ensured")
    }
}

/// The cells within a radius of a cell, with their distances.
pub type Ball = Rc<Vec<(CellIndex, f64)>>;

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

/// Connected regions of a map, for the Euclidean metric's "is there a path" question.
#[derive(Debug, Clone, Default)]
struct Components {
    labels: Vec<u32>,
    version: Option<u64>,
}

/// Every distance cache of one mission.
#[derive(Debug, Clone)]
pub struct PathCache {
    moves: Moves,
    metric: DistanceKind,
    cells: usize,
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
}

impl PathCache {
    pub fn new(grid: &Grid, moves: Moves, metric: DistanceKind, agents: usize) -> PathCache {
        let cells = grid.len();
        PathCache {
            moves,
            metric,
            cells,
            width: grid.width(),
            agent_board: vec![CachedSearch::empty(); agents],
            agent_true: vec![CachedSearch::empty(); agents],
            plan: vec![CachedSearch::empty(); agents],
            balls: HashMap::new(),
            scratch: Search::new(cells),
            components: [Components::default(), Components::default()],
        }
    }

    pub fn moves(&self) -> Moves {
        self.moves
    }

    pub fn metric(&self) -> DistanceKind {
        self.metric
    }

    fn euclid(&self, a: CellIndex, b: CellIndex) -> f64 {
        let w = self.width as i64;
        let (ax, ay) = (a as i64 % w, a as i64 / w);
        let (bx, by) = (b as i64 % w, b as i64 / w);
        (((ax - bx).pow(2) + (ay - by).pow(2)) as f64).sqrt()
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

    /// Whether a path joins `a` and `b` (either may be an impassable start cell).
    fn connected(&mut self, maps: &Maps, kind: MapKind, a: CellIndex, b: CellIndex) -> bool {
        if a == b {
            return true;
        }
        let moves = self.moves;
        let labels = self.component_labels(maps, kind);
        // A cell that is not itself passable (a start cell on an unknown obstacle, say) joins
        // the regions of its passable neighbours.
        let regions_of = |c: CellIndex, labels: &[u32]| -> Vec<u32> {
            if labels[c as usize] != u32::MAX {
                return vec![labels[c as usize]];
            }
            let mut buf = [paths::Step { to: 0, diagonal: false }; 8];
            let n = match kind {
                MapKind::Board => paths::steps(maps.board, moves, c, &mut buf),
                MapKind::True => paths::steps(maps.grid, moves, c, &mut buf),
            };
            buf[..n].iter().map(|s| labels[s.to as usize]).collect()
        };
        let ra = regions_of(a, labels);
        let rb = regions_of(b, labels);
        ra.iter().any(|r| rb.contains(r))
    }

    /// The distance from agent `agent` standing on `from` to `to` on map `kind`, where the
    /// caller needs exact answers up to `limit` (beyond it, infinity may be returned).
    pub fn agent_distance(&mut self, maps: &Maps, kind: MapKind, agent: u32, from: CellIndex, to: CellIndex, limit: f64) -> f64 {
        match self.metric {
            DistanceKind::Path => {
                let (moves, cells) = (self.moves, self.cells);
                let slot = match kind {
                    MapKind::Board => &mut self.agent_board[agent as usize],
                    MapKind::True => &mut self.agent_true[agent as usize],
                };
                slot.ensure(maps, moves, cells, kind, from, limit).distance_or_inf(to)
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
    pub fn agent_reach(&mut self, maps: &Maps, kind: MapKind, agent: u32, from: CellIndex, radius: f64) -> Vec<(CellIndex, f64)> {
        match self.metric {
            DistanceKind::Path => {
                let (moves, cells) = (self.moves, self.cells);
                let slot = match kind {
                    MapKind::Board => &mut self.agent_board[agent as usize],
                    MapKind::True => &mut self.agent_true[agent as usize],
                };
                let s = slot.ensure(maps, moves, cells, kind, from, radius);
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
    pub fn ball(&mut self, maps: &Maps, kind: MapKind, centre: CellIndex, radius: f64) -> Ball {
        let key = BallKey {
            kind,
            centre,
            radius_bits: radius.to_bits(),
        };
        if let Some(b) = self.balls.get(&key) {
            if !maps.changed_near(kind, centre, b.reach, b.version) {
                return Rc::clone(&b.cells);
            }
        }
        let cells: Vec<(CellIndex, f64)> = match self.metric {
            DistanceKind::Path => {
                maps.run(kind, &mut self.scratch, self.moves, centre, radius, None);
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
    pub fn plan_field(&mut self, maps: &Maps, kind: MapKind, agent: u32, goal: CellIndex, from: CellIndex) -> &Search {
        let (moves, cells) = (self.moves, self.cells);
        self.plan[agent as usize].ensure_reaching(maps, moves, cells, kind, goal, from)
    }

    /// Forgets an agent's plan field (its job changed).
    pub fn drop_plan(&mut self, agent: u32) {
        self.plan[agent as usize].search.take();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::board::Known;

    #[test]
    fn a_cached_ball_is_recomputed_only_after_a_nearby_passability_change() {
        let grid = Grid::new(40, 40).unwrap();
        let mut board = Board::new(40, 40);
        let mut cache = PathCache::new(&grid, Moves::Four, DistanceKind::Path, 1);
        let maps = Maps { board: &board, grid: &grid };
        let a = cache.ball(&maps, MapKind::Board, 0, 3.0);
        assert_eq!(a.len(), 10, "a 4-connected ball of radius 3 in a corner");
        let b = cache.ball(&maps, MapKind::Board, 0, 3.0);
        assert!(Rc::ptr_eq(&a, &b), "reused");
        // A far obstacle leaves it alone; a near one forces a recomputation.
        board.set_known(39 * 40 + 39, Known::Obstacle);
        let maps = Maps { board: &board, grid: &grid };
        assert!(Rc::ptr_eq(&a, &cache.ball(&maps, MapKind::Board, 0, 3.0)));
        board.set_known(1, Known::Obstacle);
        let maps = Maps { board: &board, grid: &grid };
        let c = cache.ball(&maps, MapKind::Board, 0, 3.0);
        assert!(!Rc::ptr_eq(&a, &c));
        // (0,0); (0,1); (0,2), (1,1); (0,3), (1,2), (2,1): the obstacle at (1,0) cuts the rest.
        assert_eq!(c.len(), 7, "{c:?}");
    }

    #[test]
    fn euclidean_distance_is_infinite_without_a_path() {
        let mut grid = Grid::new(5, 1).unwrap();
        grid.set_free(2, false);
        let board = Board::new(5, 1);
        let mut cache = PathCache::new(&grid, Moves::Four, DistanceKind::Euclidean, 1);
        let maps = Maps { board: &board, grid: &grid };
        assert_eq!(cache.agent_distance(&maps, MapKind::True, 0, 0, 1, 10.0), 1.0);
        assert_eq!(cache.agent_distance(&maps, MapKind::True, 0, 0, 4, 10.0), f64::INFINITY);
        assert_eq!(cache.agent_distance(&maps, MapKind::Board, 0, 0, 4, 10.0), 4.0, "unknown counts as free");
    }
}
