//! Counters kept up to date as agents move: per (team, map, radius), how many of the team's
//! agents have each cell within that radius (the CF and CF + UF of MODEL M4.3, per cell).
//!
//! A neighbourhood's counter sum Σ_{p∈N(z)} CF(p) (M4.5, M4.6) is Σ_a |N(z) ∩ B_a(R_c)|. Rather
//! than intersecting N(z) with every agent's reach set at every decision, [`SetCounts`] holds,
//! per cell, the number of agents whose counted set holds it, and the sum is then a lookup per
//! job of N(z). An agent's counted set is swapped for its current one only when it differs (the
//! agent moved, or a passability change reached its set) and only when a decision reads cells
//! it could cover; the swap touches the cells that enter or leave, not the whole set. So the
//! counts are exact for whatever they are read at, never a stale snapshot (see
//! [`SetCounts::sum_near`]). Where the sets are windows (radii up to 44 on the paper's maps)
//! the counts are not kept at all: a sum is an intersection with each agent whose set can reach
//! N(z), usually the deciding agent alone at R_c = 10.

use std::rc::Rc;

use crate::model::CellIndex;

use super::bits::Reach;
use super::cache::MapKind;

/// Most agents in a team for which a whole-row set's sum is taken as one intersection per
/// agent rather than a lookup per cell (both exact; see [`SetCounts::sum_near`]).
const ROWS_INTERSECTED_UP_TO: usize = 8;

/// What one [`SetCounts`] counts: a team (by its first agent), the map, the sets' radius.
pub(crate) type CountsKey = (u32, MapKind, u32);

/// A team's counter sums over its agents' reach sets of one radius: per cell, the number of
/// agents whose counted set holds it (whole-row sets), or intersections with the agents' sets
/// fetched once a decision (windows; see [`SetCounts::sum_near`]).
#[derive(Debug, Clone)]
pub(crate) struct SetCounts {
    key: CountsKey,
    width: u32,
    per_cell: Vec<u32>,
    /// Per agent of the team (by index from the team's first): the set whose cells are
    /// counted, with its centre.
    counted: Vec<Option<(CellIndex, Rc<Reach>)>>,
    /// Per agent: the decision (see [`Counts::new_decision`]) in which its counted set was
    /// last made its current one.
    checked: Vec<u64>,
    /// The cells around which the counts are exact in the current decision (see
    /// [`SetCounts::sum_near`]).
    synced: SyncedBox,
    /// Per agent: its current set as fetched in a decision (by number) for a sum of
    /// intersections, apart from the counts (see [`SetCounts::sum_of_intersections`]).
    fetched: Vec<Option<(u64, Rc<Reach>)>>,
    /// Whether the agents' sets are windows (not whole rows): sums are then intersections.
    windows: bool,
}

/// A box of cells in diagonal coordinates (u = x + y, v = x − y; inclusive bounds, possibly
/// past the grid) in one decision; empty in any other decision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct SyncedBox {
    epoch: u64,
    u0: i64,
    v0: i64,
    u1: i64,
    v1: i64,
}

impl SyncedBox {
    /// Whether `other` (of the same decision) lies inside this box.
    fn holds(&self, other: &SyncedBox) -> bool {
        self.epoch == other.epoch
            && self.u0 <= other.u0
            && self.v0 <= other.v0
            && other.u1 <= self.u1
            && other.v1 <= self.v1
    }

    /// The smallest box holding both (`other` alone if this one is of another decision).
    fn union(&self, other: SyncedBox) -> SyncedBox {
        if self.epoch != other.epoch {
            return other;
        }
        SyncedBox {
            epoch: other.epoch,
            u0: self.u0.min(other.u0),
            v0: self.v0.min(other.v0),
            u1: self.u1.max(other.u1),
            v1: self.v1.max(other.v1),
        }
    }

    fn contains(&self, u: i64, v: i64) -> bool {
        self.u0 <= u && u <= self.u1 && self.v0 <= v && v <= self.v1
    }
}

impl SetCounts {
    fn new(key: CountsKey, width: u32, cells: usize, agents: usize, windows: bool) -> SetCounts {
        SetCounts {
            key,
            width,
            per_cell: vec![0; cells],
            counted: vec![None; agents],
            checked: vec![0; agents],
            synced: SyncedBox::default(),
            fetched: vec![None; agents],
            windows,
        }
    }

    /// The centre of agent `i`'s counted set, if one is counted.
    fn counted_centre(&self, i: usize) -> Option<CellIndex> {
        self.counted[i].as_ref().map(|(c, _)| *c)
    }

    /// Makes `set` (centred on `centre`) agent `i`'s counted set, in decision `epoch`: the
    /// cells that leave lose one, the cells that enter gain one.
    fn swap_in(&mut self, i: usize, centre: CellIndex, set: Rc<Reach>, epoch: u64) {
        self.checked[i] = epoch;
        if let Some((_, old)) = &self.counted[i] {
            if Rc::ptr_eq(old, &set) {
                return;
            }
        }
        let old = self.counted[i].take();
        self.apply(old.as_ref().map(|(_, s)| &**s), Some(&set));
        self.counted[i] = Some((centre, set));
    }

    /// Stops counting agent `i`'s set (its cells lose one).
    fn remove(&mut self, i: usize) {
        if let Some((_, old)) = self.counted[i].take() {
            self.apply(Some(&old), None);
        }
        self.checked[i] = 0;
    }

    /// Σ over the agents a of |`nz` ∩ B_a|, B_a being `current(i, pos)`, agent `i`'s set of
    /// radius `set_r` at its position (`agents`: index and position), `nz` lying within
    /// `nz_r` steps of `z`, all on a 4-connected grid (so a set of radius r lies within
    /// Manhattan distance r of its centre).
    ///
    /// Exact because of what the counts keep true in decision `epoch` (positions and the board
    /// do not change during one) for a box of cells, the *synced* box, taken in the diagonal
    /// coordinates u = x + y, v = x − y (where a Manhattan ball is a square): every agent
    /// standing in it has its current set counted, and every counted set centred in it is
    /// current. A set of radius `set_r` that shares a cell with `nz` is centred within
    /// Manhattan distance `nz_r + set_r` of `z`; when that square lies in the synced box,
    /// every counted set that can touch `nz` is current and every current one that can is
    /// counted. Otherwise the box grows to hold the square first (the agents in the grown box
    /// brought up to date, stale sets centred in it dropped): a few times a decision, as its
    /// jobs lie near the agent.
    ///
    /// Where the agents' sets are windows the sum is taken as intersections instead, with the
    /// sets that can reach `nz` ([`SetCounts::sum_of_intersections`]): at R_c = 10 a lookup a
    /// job and the swaps of the sets cost more (the standard confined mission 245.8 M
    /// instructions through the counts, 236.1 M as intersections; 64 + 32 agents within 0.1%
    /// either way). For a team of up to [`ROWS_INTERSECTED_UP_TO`] agents a whole-row `nz` is
    /// intersected with every counted set.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn sum_near(
        &mut self,
        agents: impl Iterator<Item = (usize, CellIndex)>,
        z: CellIndex,
        nz_r: u32,
        set_r: u32,
        nz: &Reach,
        epoch: u64,
        current: impl FnMut(usize, CellIndex) -> Rc<Reach>,
    ) -> u32 {
        if self.windows && matches!(nz, Reach::Window(_)) {
            return self.sum_of_intersections(agents, z, nz_r + set_r, nz, epoch, current);
        }
        self.sync_near(agents, z, nz_r, set_r, epoch, current);
        match nz {
            // Σ_c∈nz per_cell[c] is Σ_i |nz ∩ counted_i| by definition; for a set of whole rows
            // (large margins: hundreds of jobs) a few agents' intersections, a popcount a word,
            // cost less than a lookup a job.
            Reach::Rows(_) if self.counted.len() <= ROWS_INTERSECTED_UP_TO => self
                .counted
                .iter()
                .flatten()
                .map(|(_, set)| nz.count_and(set))
                .sum(),
            _ => self.sum_over(nz),
        }
    }

    /// Σ_a |`nz` ∩ B_a| over the agents standing within Manhattan distance `reach` of `z`
    /// (`nz_r + set_r`: no other agent's set can share a cell with `nz`, see
    /// [`SetCounts::sum_near`]), each B_a fetched once in decision `epoch` (positions and the
    /// board do not change during one). The counts are neither read nor changed.
    fn sum_of_intersections(
        &mut self,
        agents: impl Iterator<Item = (usize, CellIndex)>,
        z: CellIndex,
        reach: u32,
        nz: &Reach,
        epoch: u64,
        mut current: impl FnMut(usize, CellIndex) -> Rc<Reach>,
    ) -> u32 {
        let w = self.width;
        let (zx, zy) = (z % w, z / w);
        let mut n = 0;
        for (i, pos) in agents {
            if (pos % w).abs_diff(zx) + (pos / w).abs_diff(zy) > reach {
                continue;
            }
            let fetched = &mut self.fetched[i];
            let set = match fetched {
                Some((e, set)) if *e == epoch => set,
                _ => &fetched.insert((epoch, current(i, pos))).1,
            };
            n += nz.count_and(set);
        }
        n
    }

    /// Per cell, how many agents' sets hold it (CF or CF + UF of MODEL M4.3, by the sets'
    /// radius): exact at the cells within `nz_r` steps of `z` after
    /// [`SetCounts::sync_near`]`(…, z, nz_r, …)` in the current decision, as the sums of
    /// [`SetCounts::sum_near`] are.
    pub(crate) fn per_cell(&self) -> &[u32] {
        &self.per_cell
    }

    /// Grows the synced box of decision `epoch` to hold what a set within `nz_r` steps of `z`
    /// needs (see [`SetCounts::sum_near`]).
    pub(crate) fn sync_near(
        &mut self,
        agents: impl Iterator<Item = (usize, CellIndex)>,
        z: CellIndex,
        nz_r: u32,
        set_r: u32,
        epoch: u64,
        mut current: impl FnMut(usize, CellIndex) -> Rc<Reach>,
    ) {
        let w = self.width as i64;
        let diagonal = |c: CellIndex| {
            let (x, y) = (c as i64 % w, c as i64 / w);
            (x + y, x - y)
        };
        let (zu, zv) = diagonal(z);
        let reach = nz_r as i64 + set_r as i64;
        let need = SyncedBox {
            epoch,
            u0: zu - reach,
            v0: zv - reach,
            u1: zu + reach,
            v1: zv + reach,
        };
        if !self.synced.holds(&need) {
            let grown = self.synced.union(need);
            let inside = |c: CellIndex| {
                let (u, v) = diagonal(c);
                grown.contains(u, v)
            };
            for (i, pos) in agents {
                if inside(pos) {
                    if self.checked[i] != epoch {
                        self.swap_in(i, pos, current(i, pos), epoch);
                    }
                } else if self.counted_centre(i).is_some_and(inside) {
                    self.remove(i);
                }
            }
            self.synced = grown;
        }
    }

    /// Σ over the cells of `set` of their counts.
    fn sum_over(&self, set: &Reach) -> u32 {
        let mut n = 0;
        set.for_each_cell(self.width, |c| n += self.per_cell[c as usize]);
        n
    }

    /// Replaces `old`'s cells by `new`'s in the counts, touching only the cells in one of them
    /// when both are whole rows (windows are not counted: see [`SetCounts::sum_near`]).
    fn apply(&mut self, old: Option<&Reach>, new: Option<&Reach>) {
        let (per_cell, width) = (&mut self.per_cell, self.width);
        let mut change = |c: CellIndex, gained: bool| {
            let n = &mut per_cell[c as usize];
            if gained {
                *n += 1;
            } else {
                debug_assert!(*n > 0, "a cell leaves a set it was not counted in");
                *n -= 1;
            }
        };
        match (old, new) {
            (Some(Reach::Rows(a)), Some(Reach::Rows(b))) => a.for_each_difference(b, change),
            (old, new) => {
                if let Some(old) = old {
                    old.for_each_cell(width, |c| change(c, false));
                }
                if let Some(new) = new {
                    new.for_each_cell(width, |c| change(c, true));
                }
            }
        }
    }
}

/// Every [`SetCounts`] of a mission, a few at most (teams × maps × radii a rule asks for).
#[derive(Debug, Clone, Default)]
pub(crate) struct Counts {
    all: Vec<SetCounts>,
    /// The current decision's number, from 1 (positions and the board change only between
    /// decisions).
    decision: u64,
}

impl Counts {
    /// Starts a new decision: what was brought up to date in the last one may be stale.
    pub(crate) fn new_decision(&mut self) {
        self.decision += 1;
    }

    /// The current decision's number.
    pub(crate) fn decision(&self) -> u64 {
        self.decision
    }

    /// The counts of `key`, made empty on first use (`agents` in the team, `cells` in the grid,
    /// the sets `windows` or whole rows).
    pub(crate) fn of(
        &mut self,
        key: CountsKey,
        width: u32,
        cells: usize,
        agents: usize,
        windows: bool,
    ) -> &mut SetCounts {
        let i = match self.all.iter().position(|c| c.key == key) {
            Some(i) => i,
            None => {
                self.all
                    .push(SetCounts::new(key, width, cells, agents, windows));
                self.all.len() - 1
            }
        };
        &mut self.all[i]
    }
}

#[cfg(test)]
mod tests {
    //! The counts against the plain way: after any sequence of moves and passability changes,
    //! each cell's count is the number of counted sets holding it, and a sum over a set is the
    //! sum of its intersections with the agents' sets.
    use super::*;
    use crate::world::bits::{BitRows, RowScratch, Scratch, MAX_WINDOW_RADIUS};
    use proptest::prelude::*;

    fn set_of(pass: &BitRows, centre: CellIndex, r: u32) -> Rc<Reach> {
        Rc::new(Reach::compute_set(
            pass,
            centre,
            r,
            &mut Scratch::default(),
            &mut RowScratch::default(),
        ))
    }

    /// A cheap deterministic stream of draws below `n` (xorshift), for long random scripts.
    fn draws(seed: u64) -> impl FnMut(u64) -> u64 {
        let mut rng = seed | 1;
        move |n: u64| {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            rng % n.max(1)
        }
    }

    fn brute(width: u32, cells: usize, sets: &[Option<Rc<Reach>>]) -> Vec<u32> {
        let mut n = vec![0; cells];
        for s in sets.iter().flatten() {
            s.for_each_cell(width, |c| n[c as usize] += 1);
        }
        n
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        /// Agents move (one step or a jump), obstacles appear and go, agents are removed and
        /// come back; windows (radii to 63) and whole rows (past 63) alike.
        #[test]
        fn counts_equal_the_sum_of_the_agents_sets(
            (width, height) in (3u32..140, 3u32..40),
            r in prop::sample::select(vec![0u32, 1, 3, 10, 31, 62, 63, 64, 70, 136]),
            agents in 1usize..6,
            seed in any::<u64>(),
            steps in 1usize..40,
        ) {
            let cells = (width * height) as usize;
            let mut next = draws(seed);
            let mut pass = BitRows::new(width, height, false);
            for c in 0..width * height {
                pass.set(c, next(5) != 0);
            }
            let mut counts = Counts::default();
            let key = (0, MapKind::Board, r);
            let mut pos: Vec<CellIndex> =
                (0..agents).map(|_| next(cells as u64) as CellIndex).collect();
            let mut current: Vec<Option<Rc<Reach>>> = vec![None; agents];
            let mut centre: Vec<CellIndex> = vec![CellIndex::MAX; agents];
            for step in 0..steps {
                let epoch = step as u64 + 1;
                match next(4) {
                    0 => {
                        let c = next(cells as u64) as CellIndex;
                        pass.set(c, !pass.get(c));
                    }
                    1 => {
                        let a = next(agents as u64) as usize;
                        let (x, y) = (pos[a] % width, pos[a] / width);
                        pos[a] = match next(4) {
                            0 if x + 1 < width => pos[a] + 1,
                            1 if x > 0 => pos[a] - 1,
                            2 if y + 1 < height => pos[a] + width,
                            3 if y > 0 => pos[a] - width,
                            _ => next(cells as u64) as CellIndex,
                        };
                    }
                    _ => {}
                }
                let c = counts.of(key, width, cells, agents, r <= MAX_WINDOW_RADIUS);
                for a in 0..agents {
                    if next(6) == 0 {
                        c.remove(a);
                        current[a] = None;
                        prop_assert!(c.counted_centre(a).is_none());
                    } else if !pass.get(pos[a]) {
                        // Keep the old set now and then (a stale one is still exact for it).
                        if next(2) == 0 {
                            c.remove(a);
                            current[a] = None;
                        }
                    } else {
                        // Now and then the same set again (the cache handing back its Rc).
                        let s = match (&current[a], centre[a]) {
                            (Some(s), c) if c == pos[a] && next(3) == 0 => Rc::clone(s),
                            _ => set_of(&pass, pos[a], r),
                        };
                        centre[a] = pos[a];
                        c.swap_in(a, pos[a], Rc::clone(&s), epoch);
                        prop_assert_eq!(c.checked[a], epoch);
                        prop_assert_eq!(c.counted_centre(a), Some(pos[a]));
                        current[a] = Some(s);
                    }
                }
                prop_assert_eq!(&c.per_cell, &brute(width, cells, &current));
                // A sum over a set (a neighbourhood's jobs) is Σ_a |set ∩ B_a|.
                let probe_centre = next(cells as u64) as CellIndex;
                if pass.get(probe_centre) {
                    let mut jobs = BitRows::new(width, height, false);
                    for c in 0..width * height {
                        jobs.set(c, next(3) == 0);
                    }
                    let probe = set_of(&pass, probe_centre, r.min(20)).masked(&jobs);
                    let plain: u32 = current.iter().flatten().map(|s| probe.count_and(s)).sum();
                    prop_assert_eq!(c.sum_over(&probe), plain);
                }
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]
        /// The sums a decision reads equal the plain Σ_a |N(z) ∩ B_a| however the agents moved
        /// since (steps and jumps, so that counted sets are left behind near z while their
        /// agents are far) and however many decisions read them, at several z each; so do the
        /// counts of the cells near z one by one (`per_cell` after `sync_near`).
        #[test]
        fn sums_near_a_job_equal_the_plain_sums_after_any_moves(
            (width, height) in (3u32..140, 3u32..40),
            (nz_r, set_r) in prop::sample::select(vec![(0u32, 0u32), (2, 3), (3, 3), (10, 10), (10, 70), (63, 63), (70, 70), (5, 136)]),
            agents in 1usize..12,
            seed in any::<u64>(),
            decisions in 1u64..30,
        ) {
            let cells = (width * height) as usize;
            let mut next = draws(seed);
            let mut pass = BitRows::new(width, height, true);
            for _ in 0..cells / 6 {
                pass.set(next(cells as u64) as CellIndex, false);
            }
            let mut counts = Counts::default();
            let c = counts.of((0, MapKind::Board, set_r), width, cells, agents, set_r <= MAX_WINDOW_RADIUS);
            let free = |c: CellIndex, pass: &BitRows| pass.get(c);
            let mut pos: Vec<CellIndex> = Vec::new();
            while pos.len() < agents {
                let p = next(cells as u64) as CellIndex;
                if free(p, &pass) {
                    pos.push(p);
                }
            }
            for epoch in 1..=decisions {
                // A passability change now and then: sets are then searched anew.
                if next(3) == 0 {
                    let c = next(cells as u64) as CellIndex;
                    if !pos.contains(&c) {
                        pass.set(c, !pass.get(c));
                    }
                }
                for p in pos.iter_mut() {
                    let (x, y) = (*p % width, *p / width);
                    let to = match next(6) {
                        0 if x + 1 < width => *p + 1,
                        1 if x > 0 => *p - 1,
                        2 if y + 1 < height => *p + width,
                        3 if y > 0 => *p - width,
                        4 => next(cells as u64) as CellIndex,
                        _ => *p,
                    };
                    if free(to, &pass) {
                        *p = to;
                    }
                }
                let jobs = {
                    let mut j = BitRows::new(width, height, false);
                    for c in 0..width * height {
                        j.set(c, next(3) == 0);
                    }
                    j
                };
                for _ in 0..3 {
                    let z = next(cells as u64) as CellIndex;
                    if !free(z, &pass) {
                        continue;
                    }
                    let nz = set_of(&pass, z, nz_r).masked(&jobs);
                    let sets: Vec<Rc<Reach>> = pos.iter().map(|&p| set_of(&pass, p, set_r)).collect();
                    let plain: u32 = sets.iter().map(|s| nz.count_and(s)).sum();
                    // Each cell within nz_r of z is counted as often as the agents' sets hold it.
                    let near = set_of(&pass, z, nz_r);
                    let agents = pos.iter().copied().enumerate();
                    c.sync_near(agents, z, nz_r, set_r, epoch, |_, p| set_of(&pass, p, set_r));
                    let per_cell = c.per_cell().to_vec();
                    let mut cells = Vec::new();
                    near.for_each_cell(width, |cell| cells.push(cell));
                    for cell in cells {
                        let holding = sets.iter().filter(|s| s.contains(cell, width)).count() as u32;
                        prop_assert_eq!(per_cell[cell as usize], holding, "decision {} cell {} near z = {}", epoch, cell, z);
                    }
                    let agents = pos.iter().copied().enumerate();
                    let summed = c.sum_near(agents, z, nz_r, set_r, &nz, epoch, |_, p| set_of(&pass, p, set_r));
                    prop_assert_eq!(summed, plain, "decision {} at z = {}", epoch, z);
                }
            }
        }
    }

    #[test]
    fn an_agent_one_past_the_synced_box_is_counted_for_the_job_that_needs_it() {
        // Radii 2 (jobs) and 3 (sets): a set touches a job's cells from at most 5 steps away.
        // Two first jobs next to the last one grow the synced box to all but one diagonal of
        // the square the last job needs (u = x + y or v = x − y one short on one side), and the
        // agent stands on that diagonal, 5 steps from the last job: it must be brought in.
        // Both ways of summing: through the counts and their synced box (as for whole rows),
        // and as intersections with the sets within 5 steps (as for windows).
        let (width, nz_r, set_r) = (30u32, 2, 3);
        let pass = BitRows::new(width, width, true);
        let jobs = BitRows::new(width, width, true);
        let at = |x: i64, y: i64| (y * width as i64 + x) as CellIndex;
        let (zx, zy) = (15, 15);
        // (agent's offset from the last job, the first two jobs' offsets)
        let cases = [
            ((3, 2), [(-1, 0), (0, -1)]), // u one short above
            ((-3, -2), [(1, 0), (0, 1)]), // u one short below
            ((3, -2), [(-1, 0), (0, 1)]), // v one short above
            ((-3, 2), [(1, 0), (0, -1)]), // v one short below
        ];
        for (((ax, ay), firsts), windows) in cases.into_iter().flat_map(|c| [(c, false), (c, true)])
        {
            let agent = [(0, at(zx + ax, zy + ay))];
            let mut counts = Counts::default();
            let c = counts.of((0, MapKind::Board, set_r), width, 900, 1, windows);
            let current = |_: usize, p: CellIndex| set_of(&pass, p, set_r);
            for (fx, fy) in firsts {
                let z = at(zx + fx, zy + fy);
                let nz = set_of(&pass, z, nz_r).masked(&jobs);
                assert_eq!(
                    c.sum_near(agent.into_iter(), z, nz_r, set_r, &nz, 1, current),
                    0
                );
            }
            let nz = set_of(&pass, at(zx, zy), nz_r).masked(&jobs);
            let plain = nz.count_and(&set_of(&pass, agent[0].1, set_r));
            assert!(plain > 0, "agent at ({ax}, {ay})");
            let summed = c.sum_near(agent.into_iter(), at(zx, zy), nz_r, set_r, &nz, 1, current);
            assert_eq!(summed, plain, "agent at ({ax}, {ay}), windows {windows}");
        }
    }
}
