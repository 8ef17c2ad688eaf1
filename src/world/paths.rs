//! Shortest paths on grids (MODEL M1.3, M4.1, M9.5, M9.9).
//!
//! Moves are 4-connected (steps of length 1) or 8-connected (diagonals of length √2, allowed
//! only when both orthogonal cells they pass are passable: no corner cutting). A search is a
//! bounded BFS (4-connected) or Dijkstra (8-connected) from one source that stops at a length
//! limit; its results stay readable in the [`Search`] until the next run, so one search serves
//! many distance lookups. Octile lengths are kept as step counts `(a, b)` and compared as
//! `a + b·√2`, so equal paths have bit-identical lengths whatever order they were found in.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::sync::Arc;

use crate::model::{CellIndex, Grid, Moves};

/// √2, the length of a diagonal step.
pub(crate) const SQRT2: f64 = std::f64::consts::SQRT_2;

/// Path lengths within this relative difference are equal (MODEL M9.9).
pub(crate) const LENGTH_TOLERANCE: f64 = 1e-9;

/// `a ≤ b`, with lengths within [`LENGTH_TOLERANCE`] counted as equal.
#[inline]
pub fn length_le(a: f64, b: f64) -> bool {
    // An infinite length is "no path": only ever ≤ another infinity.
    a <= b || (a.is_finite() && (a - b) <= LENGTH_TOLERANCE * a.abs().max(b.abs()))
}

/// Whether two lengths are equal within [`LENGTH_TOLERANCE`].
#[inline]
pub(crate) fn length_eq(a: f64, b: f64) -> bool {
    length_le(a, b) && length_le(b, a)
}

/// A map to plan on: which cells may be entered.
pub trait PassMap {
    fn width(&self) -> u32;
    fn height(&self) -> u32;
    fn passable(&self, cell: CellIndex) -> bool;
}

impl PassMap for Grid {
    #[inline]
    fn width(&self) -> u32 {
        Grid::width(self)
    }
    #[inline]
    fn height(&self) -> u32 {
        Grid::height(self)
    }
    #[inline]
    fn passable(&self, cell: CellIndex) -> bool {
        self.is_free(cell)
    }
}

/// One allowed step: the cell entered and whether it is diagonal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Step {
    pub to: CellIndex,
    pub diagonal: bool,
}

impl Step {
    /// The step's length: 1 or √2.
    #[inline]
    pub fn length(self) -> f64 {
        if self.diagonal {
            SQRT2
        } else {
            1.0
        }
    }
}

/// The static neighbourhood structure of a grid size and move model: each cell's on-grid
/// neighbours, precomputed once so that searches spend their time on passability only.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Topology {
    width: u32,
    height: u32,
    moves: Moves,
    /// `k` entries per cell (4 or 8), `NONE` off the grid, in increasing cell index.
    neighbours: Vec<CellIndex>,
    k: usize,
}

const NONE: CellIndex = CellIndex::MAX;

impl Topology {
    pub fn new(width: u32, height: u32, moves: Moves) -> Topology {
        let offsets: &[(i64, i64)] = match moves {
            Moves::Four => &[(0, -1), (-1, 0), (1, 0), (0, 1)],
            Moves::Eight => &[
                (-1, -1),
                (0, -1),
                (1, -1),
                (-1, 0),
                (1, 0),
                (-1, 1),
                (0, 1),
                (1, 1),
            ],
        };
        let (w, h) = (width as i64, height as i64);
        let mut neighbours = Vec::with_capacity(width as usize * height as usize * offsets.len());
        for y in 0..h {
            for x in 0..w {
                for &(dx, dy) in offsets {
                    let (nx, ny) = (x + dx, y + dy);
                    neighbours.push(if nx >= 0 && ny >= 0 && nx < w && ny < h {
                        (ny * w + nx) as CellIndex
                    } else {
                        NONE
                    });
                }
            }
        }
        Topology {
            width,
            height,
            moves,
            neighbours,
            k: offsets.len(),
        }
    }

    pub fn of(map: &(impl PassMap + ?Sized), moves: Moves) -> Topology {
        Topology::new(map.width(), map.height(), moves)
    }

    pub fn moves(&self) -> Moves {
        self.moves
    }

    /// The on-grid neighbours of a cell (`NONE` off the grid), ignoring passability.
    #[inline]
    pub(crate) fn neighbours_of(&self, cell: CellIndex) -> &[CellIndex] {
        &self.neighbours[cell as usize * self.k..(cell as usize + 1) * self.k]
    }

    pub fn cells(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// The allowed steps out of `cell` on `map`, in increasing index of the cell entered (the
    /// order M9.5's "smallest cell index" tie-break reads them in). Returns how many.
    #[inline]
    pub fn steps<M: PassMap + ?Sized>(
        &self,
        map: &M,
        cell: CellIndex,
        out: &mut [Step; 8],
    ) -> usize {
        let row = &self.neighbours[cell as usize * self.k..(cell as usize + 1) * self.k];
        let open = |c: CellIndex| c != NONE && map.passable(c);
        let mut n = 0;
        if self.k == 4 {
            for &c in row {
                if open(c) {
                    out[n] = Step {
                        to: c,
                        diagonal: false,
                    };
                    n += 1;
                }
            }
        } else {
            let (up, left, right, down) = (open(row[1]), open(row[3]), open(row[4]), open(row[6]));
            let allowed = [
                up && left,
                up,
                up && right,
                left,
                right,
                down && left,
                down,
                down && right,
            ];
            for i in 0..8 {
                let diagonal = matches!(i, 0 | 2 | 5 | 7);
                let ok = if diagonal {
                    allowed[i] && open(row[i])
                } else {
                    allowed[i]
                };
                if ok {
                    out[n] = Step {
                        to: row[i],
                        diagonal,
                    };
                    n += 1;
                }
            }
        }
        n
    }
}

/// Reusable state of one bounded shortest-path search over a grid of a fixed size.
///
/// ```
/// use std::sync::Arc;
/// use hgsim::model::{Grid, Moves, Point};
/// use hgsim::world::paths::{next_step, Search, Topology};
///
/// let mut g = Grid::new(3, 3).unwrap();
/// g.set_free_at(Point::new(1, 1), false);
/// let mut field = Search::new(&Arc::new(Topology::of(&g, Moves::Eight)));
/// field.run(&g, 8, f64::INFINITY, None); // from the goal (2, 2)
/// assert_eq!(field.distance(0), Some(4.0), "around the middle: no corner cutting");
/// assert_eq!(next_step(&g, &field, 0).unwrap().to, 1, "smallest index first (M9.5)");
/// ```
///
/// After [`Search::run`], [`Search::distance`] answers for every cell in O(1) and
/// [`Search::reached`] lists the cells within the limit in the order they were settled
/// (non-decreasing length).
#[derive(Debug, Clone)]
pub struct Search {
    topology: Arc<Topology>,
    /// For searches from several sources: the index of each cell's nearest source.
    owner: Vec<u32>,
    /// Octile step counts (straight, diagonal) of the best path found.
    counts: Vec<(u32, u32)>,
    stamp: Vec<u32>,
    settled_stamp: Vec<u32>,
    epoch: u32,
    reached: Vec<(CellIndex, f64)>,
    heap: BinaryHeap<Reverse<(OrdLen, CellIndex)>>,
    /// The cells of the current and the next level of [`Search::run_toward`].
    levels: [Vec<CellIndex>; 2],
    source: Option<CellIndex>,
    limit: f64,
}

/// A length ordered totally, for the heap.
#[derive(Debug, Clone, Copy, PartialEq)]
struct OrdLen(f64);
impl Eq for OrdLen {}
impl PartialOrd for OrdLen {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for OrdLen {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

#[inline]
fn octile(counts: (u32, u32)) -> f64 {
    counts.0 as f64 + counts.1 as f64 * SQRT2
}

impl Search {
    /// A search over grids of the topology's size and move model.
    pub fn new(topology: &Arc<Topology>) -> Search {
        let cells = topology.cells();
        Search {
            owner: Vec::new(),
            topology: Arc::clone(topology),
            counts: vec![(0, 0); cells],
            stamp: vec![0; cells],
            settled_stamp: vec![0; cells],
            epoch: 0,
            reached: Vec::new(),
            heap: BinaryHeap::new(),
            levels: [Vec::new(), Vec::new()],
            source: None,
            limit: 0.0,
        }
    }

    /// The source of the last run.
    pub fn source(&self) -> Option<CellIndex> {
        self.source
    }

    /// The limit of the last run.
    pub fn limit(&self) -> f64 {
        self.limit
    }

    fn next_epoch(&mut self) {
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            self.stamp.fill(0);
            self.settled_stamp.fill(0);
            self.epoch = 1;
        }
    }

    /// Finds every cell within `limit` of `source` (the source itself at 0, whether or not
    /// it is passable). With `stop_at`, stops as soon as that cell is settled.
    pub fn run<M: PassMap + ?Sized>(
        &mut self,
        map: &M,
        source: CellIndex,
        limit: f64,
        stop_at: Option<CellIndex>,
    ) {
        self.next_epoch();
        self.reached.clear();
        self.source = Some(source);
        self.limit = limit;
        let e = self.epoch;
        self.stamp[source as usize] = e;
        self.counts[source as usize] = (0, 0);
        let mut buf = [Step {
            to: 0,
            diagonal: false,
        }; 8];
        let topology = Arc::clone(&self.topology);
        match topology.moves() {
            Moves::Four => {
                // Breadth-first: a cell's distance is final when it is discovered, so the list
                // of reached cells doubles as the queue. Lengths are whole numbers here.
                let max_steps = if limit.is_finite() {
                    (limit * (1.0 + LENGTH_TOLERANCE))
                        .floor()
                        .clamp(0.0, u32::MAX as f64) as u32
                } else {
                    u32::MAX
                };
                self.settled_stamp[source as usize] = e;
                self.reached.reserve(topology.cells());
                self.reached.push((source, 0.0));
                let neighbours = &topology.neighbours;
                // Layer by layer: cells head..end are at `steps` from the source.
                let (mut head, mut steps) = (0, 0u32);
                'layers: while head < self.reached.len() && steps < max_steps {
                    let end = self.reached.len();
                    let next = steps + 1;
                    let nd = next as f64;
                    while head < end {
                        let c = self.reached[head].0;
                        head += 1;
                        if stop_at == Some(c) {
                            break 'layers;
                        }
                        let row: &[CellIndex; 4] = neighbours[c as usize * 4..c as usize * 4 + 4]
                            .try_into()
                            .expect("four neighbours");
                        for &t in row {
                            if t != NONE && self.settled_stamp[t as usize] != e && map.passable(t) {
                                self.settled_stamp[t as usize] = e;
                                self.counts[t as usize] = (next, 0);
                                self.reached.push((t, nd));
                            }
                        }
                    }
                    steps = next;
                }
            }
            Moves::Eight => {
                self.heap.clear();
                self.heap.push(Reverse((OrdLen(0.0), source)));
                while let Some(Reverse((OrdLen(d), c))) = self.heap.pop() {
                    if self.settled_stamp[c as usize] == e {
                        continue;
                    }
                    self.settled_stamp[c as usize] = e;
                    self.reached.push((c, d));
                    if stop_at == Some(c) {
                        break;
                    }
                    let base = self.counts[c as usize];
                    let n = topology.steps(map, c, &mut buf);
                    for s in &buf[..n] {
                        let t = s.to as usize;
                        if self.settled_stamp[t] == e {
                            continue;
                        }
                        let cand = if s.diagonal {
                            (base.0, base.1 + 1)
                        } else {
                            (base.0 + 1, base.1)
                        };
                        let len = octile(cand);
                        if !length_le(len, limit) {
                            continue;
                        }
                        if self.stamp[t] != e || len < octile(self.counts[t]) {
                            self.stamp[t] = e;
                            self.counts[t] = cand;
                            self.heap.push(Reverse((OrdLen(len), s.to)));
                        }
                    }
                }
            }
        }
    }

    /// A search from `source` aimed at `target`, for stepping along a shortest path (MODEL
    /// M9.5): it settles, with their exact lengths, every cell `c` with
    /// `d(source, c) + h(c) ≤ d(source, target)`, `h` being a lower bound of the length from `c`
    /// to `target` — so every cell on a shortest path from `source` to `target`, and from any
    /// settled cell every step on a shortest path back to `source` (`h` drops by at most one a
    /// step). That is all [`next_step`] and [`shortest_steps`] read, for `target` and for any
    /// settled cell, so they answer as after [`Search::run`] to `target`, from far fewer cells.
    /// If `target` is unreachable every cell reachable from `source` is settled, as by a full
    /// search.
    ///
    /// On a 4-connected grid this is A* with the Manhattan distance as `h`, level by level in
    /// `f = length + h` (a step changes `f` by 0 or 2, so a level needs no priority queue);
    /// with diagonal moves it is [`Search::run`] with `stop_at`.
    pub fn run_toward<M: PassMap + ?Sized>(
        &mut self,
        map: &M,
        source: CellIndex,
        target: CellIndex,
    ) {
        let topology = Arc::clone(&self.topology);
        if topology.moves() != Moves::Four {
            return self.run(map, source, f64::INFINITY, Some(target));
        }
        self.next_epoch();
        self.reached.clear();
        self.source = Some(source);
        self.limit = f64::INFINITY;
        let e = self.epoch;
        let w = map.width() as i64;
        let (tx, ty) = (target as i64 % w, target as i64 / w);
        let h = |c: CellIndex| {
            ((c as i64 % w) - tx).unsigned_abs() + ((c as i64 / w) - ty).unsigned_abs()
        };
        self.stamp[source as usize] = e;
        self.counts[source as usize] = (0, 0);
        let [mut level, mut next] = std::mem::take(&mut self.levels);
        level.clear();
        next.clear();
        level.push(source);
        let mut f = h(source);
        let neighbours = &topology.neighbours;
        loop {
            let mut found = false;
            while let Some(c) = level.pop() {
                if self.settled_stamp[c as usize] == e {
                    continue;
                }
                self.settled_stamp[c as usize] = e;
                let g = self.counts[c as usize].0;
                self.reached.push((c, g as f64));
                found |= c == target;
                let row: &[CellIndex; 4] = neighbours[c as usize * 4..c as usize * 4 + 4]
                    .try_into()
                    .expect("four neighbours");
                for &t in row {
                    if t == NONE || self.settled_stamp[t as usize] == e || !map.passable(t) {
                        continue;
                    }
                    if self.stamp[t as usize] != e || g + 1 < self.counts[t as usize].0 {
                        self.stamp[t as usize] = e;
                        self.counts[t as usize] = (g + 1, 0);
                        // h changes by one a step: f stays (towards the target) or grows by 2.
                        if (g + 1) as u64 + h(t) == f {
                            level.push(t);
                        } else {
                            next.push(t);
                        }
                    }
                }
            }
            // The target's level is finished: every cell with f ≤ d(source, target) is settled.
            if found || next.is_empty() {
                break;
            }
            std::mem::swap(&mut level, &mut next);
            f += 2;
        }
        self.levels = [level, next];
    }

    /// A search from several sources at once, in non-decreasing length, that calls
    /// `visit(cell, length, owner)` as each cell is settled, `owner` being the index in `sources`
    /// of its nearest source (ties to the smaller index: a Voronoi partition). When `visit`
    /// returns `true` the search finishes the cells of that length and stops, so that every
    /// cell found at the smallest length is seen. Returns the cells found, in settling order.
    pub(crate) fn run_sources<M: PassMap + ?Sized>(
        &mut self,
        map: &M,
        sources: &[CellIndex],
        limit: f64,
        mut visit: impl FnMut(CellIndex, f64, u32) -> bool,
    ) -> Vec<(CellIndex, f64)> {
        self.next_epoch();
        self.reached.clear();
        self.source = sources.first().copied();
        self.limit = limit;
        if self.owner.len() != self.counts.len() {
            self.owner = vec![0; self.counts.len()];
        }
        let e = self.epoch;
        let topology = Arc::clone(&self.topology);
        let mut found: Vec<(CellIndex, f64)> = Vec::new();
        let mut found_at: Option<f64> = None;
        let mut buf = [Step {
            to: 0,
            diagonal: false,
        }; 8];
        let mut settle = |this: &mut Search, c: CellIndex, d: f64| -> bool {
            if let Some(f) = found_at {
                if !length_le(d, f) {
                    return false;
                }
            }
            if visit(c, d, this.owner[c as usize]) {
                found_at.get_or_insert(d);
                found.push((c, d));
            }
            true
        };
        match topology.moves() {
            Moves::Four => {
                for (i, &s) in sources.iter().enumerate() {
                    if self.settled_stamp[s as usize] != e {
                        self.settled_stamp[s as usize] = e;
                        self.counts[s as usize] = (0, 0);
                        self.owner[s as usize] = i as u32;
                        self.reached.push((s, 0.0));
                    }
                }
                let mut head = 0;
                while head < self.reached.len() {
                    let (c, d) = self.reached[head];
                    head += 1;
                    if !settle(self, c, d) {
                        break;
                    }
                    if !length_le(d + 1.0, limit) {
                        continue;
                    }
                    let next = d as u32 + 1;
                    let own = self.owner[c as usize];
                    for &t in topology.neighbours_of(c) {
                        if t == NONE || !map.passable(t) {
                            continue;
                        }
                        if self.settled_stamp[t as usize] != e {
                            self.settled_stamp[t as usize] = e;
                            self.counts[t as usize] = (next, 0);
                            self.owner[t as usize] = own;
                            self.reached.push((t, next as f64));
                        } else if self.counts[t as usize].0 == next && own < self.owner[t as usize]
                        {
                            // Reached at the same length from a smaller source: it owns it.
                            self.owner[t as usize] = own;
                        }
                    }
                }
            }
            Moves::Eight => {
                self.heap.clear();
                for (i, &s) in sources.iter().enumerate() {
                    if self.stamp[s as usize] != e {
                        self.stamp[s as usize] = e;
                        self.counts[s as usize] = (0, 0);
                        self.owner[s as usize] = i as u32;
                        self.heap.push(Reverse((OrdLen(0.0), s)));
                    }
                }
                while let Some(Reverse((OrdLen(d), c))) = self.heap.pop() {
                    if self.settled_stamp[c as usize] == e {
                        continue;
                    }
                    self.settled_stamp[c as usize] = e;
                    self.reached.push((c, d));
                    if !settle(self, c, d) {
                        break;
                    }
                    let base = self.counts[c as usize];
                    let own = self.owner[c as usize];
                    let n = topology.steps(map, c, &mut buf);
                    for s in &buf[..n] {
                        let t = s.to as usize;
                        if self.settled_stamp[t] == e {
                            continue;
                        }
                        let cand = if s.diagonal {
                            (base.0, base.1 + 1)
                        } else {
                            (base.0 + 1, base.1)
                        };
                        let len = octile(cand);
                        if !length_le(len, limit) {
                            continue;
                        }
                        if self.stamp[t] != e || len < octile(self.counts[t]) {
                            self.stamp[t] = e;
                            self.counts[t] = cand;
                            self.owner[t] = own;
                            self.heap.push(Reverse((OrdLen(len), s.to)));
                        } else if cand == self.counts[t] && own < self.owner[t] {
                            self.owner[t] = own;
                        }
                    }
                }
            }
        }
        found
    }

    /// The index of the nearest source of `cell` in the last [`Search::run_sources`].
    pub fn owner(&self, cell: CellIndex) -> Option<u32> {
        (self.settled_stamp[cell as usize] == self.epoch && !self.owner.is_empty())
            .then(|| self.owner[cell as usize])
    }

    /// The length from the last run's source to `cell`, if it was settled within the limit.
    #[inline]
    pub fn distance(&self, cell: CellIndex) -> Option<f64> {
        (self.settled_stamp[cell as usize] == self.epoch)
            .then(|| octile(self.counts[cell as usize]))
    }

    /// Whether `cell` or one of its neighbours was settled by the last run.
    pub(crate) fn touches_settled(&self, cell: CellIndex) -> bool {
        let settled = |c: CellIndex| c != NONE && self.settled_stamp[c as usize] == self.epoch;
        settled(cell)
            || self
                .topology
                .neighbours_of(cell)
                .iter()
                .any(|&c| settled(c))
    }

    /// Whether [`Search::run_toward`] aims its search (4-connected moves; with diagonal ones it
    /// is a full search): it then settles exactly the cells whose length plus Manhattan
    /// distance to its target is at most the target's length.
    pub(crate) fn aimed(&self) -> bool {
        self.topology.moves() == Moves::Four
    }

    /// The length to `cell`, or infinity.
    #[inline]
    pub(crate) fn distance_or_inf(&self, cell: CellIndex) -> f64 {
        self.distance(cell).unwrap_or(f64::INFINITY)
    }

    /// Cells within the limit of the last run, in the order they were settled.
    pub fn reached(&self) -> &[(CellIndex, f64)] {
        &self.reached
    }
}

/// The next step from `from` along a shortest path to the source of `field` (a search run from
/// the goal): the allowed step whose cell is on a shortest path, smallest cell index first
/// (MODEL M9.5). `None` if `from` was not reached or is the goal itself.
pub fn next_step<M: PassMap + ?Sized>(map: &M, field: &Search, from: CellIndex) -> Option<Step> {
    let here = field.distance(from)?;
    if here == 0.0 {
        return None;
    }
    let mut buf = [Step {
        to: 0,
        diagonal: false,
    }; 8];
    let n = field.topology.steps(map, from, &mut buf);
    buf[..n].iter().copied().find(|s| {
        field
            .distance(s.to)
            .is_some_and(|d| length_eq(d + s.length(), here))
    })
}

/// Every allowed step from `from` on a shortest path to the source of `field`, in increasing
/// cell index, written to `out`; returns how many (0 if `from` was not reached or is the
/// goal). [`next_step`] is the first of them; a random tie-break draws among them (M9.5).
pub(crate) fn shortest_steps<M: PassMap + ?Sized>(
    map: &M,
    field: &Search,
    from: CellIndex,
    out: &mut [Step; 8],
) -> usize {
    let Some(here) = field.distance(from).filter(|&d| d > 0.0) else {
        return 0;
    };
    let mut buf = *out;
    let n = field.topology.steps(map, from, &mut buf);
    let mut k = 0;
    for s in &buf[..n] {
        if field
            .distance(s.to)
            .is_some_and(|d| length_eq(d + s.length(), here))
        {
            out[k] = *s;
            k += 1;
        }
    }
    k
}

/// The shortest path length between two cells, `None` without a path.
pub fn distance<M: PassMap + ?Sized>(
    map: &M,
    moves: Moves,
    a: CellIndex,
    b: CellIndex,
) -> Option<f64> {
    let mut s = Search::new(&Arc::new(Topology::of(map, moves)));
    s.run(map, a, f64::INFINITY, Some(b));
    s.distance(b)
}

/// Connected regions of passable cells: a label per cell (`u32::MAX` for blocked cells) and
/// the size of each region, regions numbered in order of their smallest cell index.
pub fn regions<M: PassMap + ?Sized>(map: &M, moves: Moves) -> (Vec<u32>, Vec<usize>) {
    let cells = map.width() as usize * map.height() as usize;
    let mut label = vec![u32::MAX; cells];
    let mut sizes = Vec::new();
    let mut stack = Vec::new();
    let mut buf = [Step {
        to: 0,
        diagonal: false,
    }; 8];
    let topology = Topology::of(map, moves);
    for start in 0..cells as CellIndex {
        if label[start as usize] != u32::MAX || !map.passable(start) {
            continue;
        }
        let id = sizes.len() as u32;
        let mut size = 0;
        label[start as usize] = id;
        stack.push(start);
        while let Some(c) = stack.pop() {
            size += 1;
            let n = topology.steps(map, c, &mut buf);
            for s in &buf[..n] {
                if label[s.to as usize] == u32::MAX {
                    label[s.to as usize] = id;
                    stack.push(s.to);
                }
            }
        }
        sizes.push(size);
    }
    (label, sizes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Point;

    fn grid(rows: &[&str]) -> Grid {
        let h = rows.len() as u32;
        let w = rows[0].len() as u32;
        let cells = rows
            .iter()
            .flat_map(|r| r.chars().map(|c| c == '.'))
            .collect();
        Grid::from_cells(w, h, cells).unwrap()
    }

    fn idx(g: &Grid, x: i64, y: i64) -> CellIndex {
        g.index(Point::new(x, y)).unwrap()
    }

    #[test]
    fn no_path_is_never_within_a_limit() {
        assert!(!length_le(f64::INFINITY, 10.0));
        assert!(length_le(f64::INFINITY, f64::INFINITY));
        assert!(length_le(10.0 + 1e-12, 10.0), "equal within the tolerance");
        assert!(!length_le(10.001, 10.0));
        assert!(length_eq(3.0 * SQRT2, SQRT2 + SQRT2 + SQRT2));
    }

    #[test]
    fn four_connected_lengths_go_around_walls() {
        let g = grid(&["....", ".@@.", "...."]);
        assert_eq!(
            distance(&g, Moves::Four, idx(&g, 0, 1), idx(&g, 3, 1)),
            Some(5.0)
        );
        assert_eq!(
            distance(&g, Moves::Four, idx(&g, 0, 0), idx(&g, 3, 2)),
            Some(5.0)
        );
    }

    #[test]
    fn eight_connected_lengths_are_octile_without_corner_cutting() {
        let open = grid(&["...", "...", "..."]);
        let d = distance(&open, Moves::Eight, idx(&open, 0, 0), idx(&open, 2, 2)).unwrap();
        assert!((d - 2.0 * SQRT2).abs() < 1e-12);
        // A diagonal past an obstacle corner is forbidden (M1.3): (0,0) -> (1,1) with (1,0)
        // blocked must go around: down then right, length 2.
        let g = grid(&[".@", ".."]);
        assert_eq!(
            distance(&g, Moves::Eight, idx(&g, 0, 0), idx(&g, 1, 1)),
            Some(2.0)
        );
    }

    #[test]
    fn no_path_is_none_and_regions_count_components() {
        let g = grid(&[".@.", ".@.", ".@."]);
        assert_eq!(
            distance(&g, Moves::Four, idx(&g, 0, 0), idx(&g, 2, 0)),
            None
        );
        let (labels, sizes) = regions(&g, Moves::Eight);
        assert_eq!(sizes, vec![3, 3]);
        assert_eq!(labels[idx(&g, 1, 1) as usize], u32::MAX);
        let diag = grid(&[".@", "@."]);
        assert_eq!(regions(&diag, Moves::Eight).1.len(), 2, "no corner cutting");
    }

    #[test]
    fn bounded_search_stops_at_the_limit() {
        let g = grid(&["......"]);
        let mut s = Search::new(&Arc::new(Topology::of(&g, Moves::Four)));
        s.run(&g, 0, 3.0, None);
        assert_eq!(s.reached().len(), 4);
        assert_eq!(s.distance(3), Some(3.0));
        assert_eq!(s.distance(4), None);
    }

    #[test]
    fn several_sources_split_the_map_with_ties_to_the_smaller_index() {
        // A 5 × 1 corridor with sources at x = 0 (index 0) and x = 4 (index 1): x = 2 is
        // equally far from both and goes to source 0; x = 3 to source 1.
        for moves in [Moves::Four, Moves::Eight] {
            let g = grid(&["....."]);
            let mut s = Search::new(&Arc::new(Topology::of(&g, moves)));
            s.run_sources(&g, &[0, 4], f64::INFINITY, |_, _, _| false);
            let owners: Vec<u32> = (0..5).map(|c| s.owner(c).unwrap()).collect();
            assert_eq!(owners, [0, 0, 0, 1, 1], "{moves:?}");
            assert_eq!(s.distance(2), Some(2.0));
        }
    }

    #[test]
    fn a_search_with_a_visitor_stops_after_the_first_length_found() {
        // From (0,0) on an open 4 × 4 grid, looking for cells of index 5, 8 and 15: 5 = (1,1)
        // and 8 = (0,2) are both at length 2; 15 at length 6 is never reached.
        let g = grid(&["....", "....", "....", "...."]);
        let mut s = Search::new(&Arc::new(Topology::of(&g, Moves::Four)));
        let mut found = s.run_sources(&g, &[0], f64::INFINITY, |c, _, _| [5, 8, 15].contains(&c));
        found.sort_by_key(|f| f.0);
        assert_eq!(found, vec![(5, 2.0), (8, 2.0)]);
        assert!(s.distance(15).is_none(), "the search stopped");
    }

    #[test]
    fn next_step_takes_the_smallest_index_on_a_shortest_path() {
        // From (0,0) to (1,1) on an open 4-connected grid both (1,0) [index 1] and (0,1)
        // [index 3] are on shortest paths: M9.5 takes index 1.
        let g = grid(&["...", "...", "..."]);
        let mut field = Search::new(&Arc::new(Topology::of(&g, Moves::Four)));
        field.run(&g, idx(&g, 1, 1), f64::INFINITY, None);
        let s = next_step(&g, &field, idx(&g, 0, 0)).unwrap();
        assert_eq!(s.to, 1);
        assert!(next_step(&g, &field, idx(&g, 1, 1)).is_none());
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(400))]
        /// A search aimed at the agent steps it as a full search would (MODEL M9.5): at every
        /// cell of its walk to the goal the same next step and the same set of shortest steps,
        /// with the field reused along the walk as `PathCache` reuses it (while the walker's
        /// cell is settled); and when the agent is cut off from the goal, the same distances
        /// everywhere. Both move models, grids up to three words wide, a fifth of cells blocked.
        #[test]
        fn a_search_aimed_at_the_agent_steps_it_as_a_full_search(
            (w, h) in (1u32..140, 1u32..30),
            moves in proptest::sample::select(vec![Moves::Four, Moves::Eight]),
            blocked in proptest::collection::vec(proptest::bool::weighted(0.2), 4200),
            (goal, from) in (0u32..4200, 0u32..4200),
        ) {
            let cells = (w * h) as usize;
            let g = Grid::from_cells(w, h, blocked[..cells].iter().map(|b| !b).collect()).unwrap();
            let (goal, mut from) = (goal % cells as u32, from % cells as u32);
            let topology = Arc::new(Topology::of(&g, moves));
            let mut full = Search::new(&topology);
            let mut aimed = Search::new(&topology);
            full.run(&g, goal, f64::INFINITY, Some(from));
            aimed.run_toward(&g, goal, from);
            proptest::prop_assert_eq!(aimed.distance(from), full.distance(from));
            if full.distance(from).is_none() {
                for c in 0..cells as u32 {
                    proptest::prop_assert_eq!(aimed.distance(c), full.distance(c), "cell {}", c);
                }
            }
            for _ in 0..cells {
                if aimed.distance(from).is_none() {
                    aimed.run_toward(&g, goal, from);
                }
                full.run(&g, goal, f64::INFINITY, Some(from));
                let (mut a, mut b) = ([Step { to: 0, diagonal: false }; 8], [Step { to: 0, diagonal: false }; 8]);
                let (na, nb) = (shortest_steps(&g, &aimed, from, &mut a), shortest_steps(&g, &full, from, &mut b));
                proptest::prop_assert_eq!(&a[..na], &b[..nb], "from {}", from);
                let step = next_step(&g, &aimed, from);
                proptest::prop_assert_eq!(step, next_step(&g, &full, from));
                match step {
                    Some(s) => from = s.to,
                    None => break,
                }
            }
        }
    }
}
