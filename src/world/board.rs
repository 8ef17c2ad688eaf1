//! The online board (MODEL M2): what the team knows of each cell and when it was last seen,
//! the frontier set kept incrementally, and who holds which frontier.
//!
//! The board also counts changes of *passability* (a cell becoming or ceasing to be a known
//! obstacle), per block of cells, so that cached path searches can tell cheaply whether a
//! change could have touched them.

use crate::kernel::Tick;
use crate::model::CellIndex;

use super::bits::BitRows;
use super::paths::PassMap;

/// What the board knows of a cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Known {
    Unknown,
    Free,
    Obstacle,
}

/// The status of a held job (MODEL M4.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum HoldStatus {
    /// Held by an agent that found it in its uncertainty margin: others may take it over.
    Pending,
    /// Held by an agent that found it in its certainty margin: nobody else may take it.
    Locked,
}

/// Who holds a job, and how.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Hold {
    pub agent: u32,
    pub status: HoldStatus,
}

/// Side of the square blocks of cells over which passability changes are tracked.
pub(crate) const BLOCK: u32 = 4;

/// What a change of one cell did to the frontier set and to passability.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Change {
    /// Cells that became frontiers.
    pub new_frontiers: u32,
    /// Whether the cell's passability (for board planning) changed.
    pub passability: bool,
}

/// The shared board.
///
/// ```
/// use hgsim::world::board::{Board, Known};
///
/// let mut b = Board::new(3, 3);
/// let change = b.set_known(4, Known::Free); // the centre
/// assert_eq!(change.new_frontiers, 4, "its orthogonal neighbours (MODEL M2.3)");
/// assert!(b.is_frontier(1) && !b.is_frontier(0));
/// ```
#[derive(Debug, Clone)]
pub struct Board {
    width: u32,
    height: u32,
    known: Vec<Known>,
    last_seen: Vec<Tick>,
    /// Number of known-free orthogonal neighbours of each cell.
    free_neighbours: Vec<u8>,
    /// Position of each frontier in `frontiers`, or `u32::MAX`.
    frontier_pos: Vec<u32>,
    frontiers: Vec<CellIndex>,
    holds: Vec<Option<Hold>>,
    known_free: usize,
    /// Passability changes so far, and the count at each block's last change.
    pass_changes: u64,
    block_changed: Vec<u64>,
    blocks_wide: u32,
    /// Bit sets mirroring `known != Obstacle` and the frontier set, for bit-parallel searches.
    pass_bits: BitRows,
    frontier_bits: BitRows,
    /// The unknown cells, as bits (where tasks respawn, MODEL M3.4).
    unknown_bits: BitRows,
    /// Every passability change in order: the cell and whether it became an obstacle. Change
    /// number `v` (1-based, as `pass_version` counts) is `pass_log[v - 1]`.
    pass_log: Vec<(CellIndex, bool)>,
}

impl Board {
    /// An all-unknown board (MODEL M2.2).
    pub fn new(width: u32, height: u32) -> Board {
        let cells = width as usize * height as usize;
        let blocks_wide = width.div_ceil(BLOCK);
        let blocks_high = height.div_ceil(BLOCK);
        Board {
            width,
            height,
            known: vec![Known::Unknown; cells],
            last_seen: vec![0; cells],
            free_neighbours: vec![0; cells],
            frontier_pos: vec![u32::MAX; cells],
            frontiers: Vec::new(),
            holds: vec![None; cells],
            known_free: 0,
            pass_changes: 0,
            block_changed: vec![0; blocks_wide as usize * blocks_high as usize],
            blocks_wide,
            pass_bits: BitRows::new(width, height, true),
            frontier_bits: BitRows::new(width, height, false),
            unknown_bits: BitRows::new(width, height, true),
            pass_log: Vec::new(),
        }
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    #[inline]
    pub fn known(&self, c: CellIndex) -> Known {
        self.known[c as usize]
    }

    #[inline]
    pub fn last_seen(&self, c: CellIndex) -> Tick {
        self.last_seen[c as usize]
    }

    /// Every cell's known state, in cell-index order (for replays, which compare whole boards).
    pub(crate) fn known_cells(&self) -> &[Known] {
        &self.known
    }

    /// Every cell's last-seen time, in cell-index order (0 for cells never seen).
    pub(crate) fn last_seen_cells(&self) -> &[Tick] {
        &self.last_seen
    }

    /// The current frontiers (MODEL M2.3), in no particular order.
    #[inline]
    pub fn frontiers(&self) -> &[CellIndex] {
        &self.frontiers
    }

    #[inline]
    pub fn is_frontier(&self, c: CellIndex) -> bool {
        self.frontier_pos[c as usize] != u32::MAX
    }

    /// Number of cells known to be free.
    pub(crate) fn known_free(&self) -> usize {
        self.known_free
    }

    /// The holder of the frontier job at `c`, if any.
    #[inline]
    pub fn hold(&self, c: CellIndex) -> Option<Hold> {
        self.holds[c as usize]
    }

    pub(crate) fn set_hold(&mut self, c: CellIndex, hold: Option<Hold>) {
        self.holds[c as usize] = hold;
    }

    /// The orthogonal neighbours of a cell.
    fn orthogonal(&self, c: CellIndex) -> impl Iterator<Item = CellIndex> {
        let w = self.width;
        let h = self.height;
        let (x, y) = (c % w, c / w);
        [
            (y > 0).then(|| c - w),
            (x > 0).then(|| c - 1),
            (x + 1 < w).then(|| c + 1),
            (y + 1 < h).then(|| c + w),
        ]
        .into_iter()
        .flatten()
    }

    fn refresh_frontier(&mut self, c: CellIndex, change: &mut Change) {
        let should =
            self.known[c as usize] == Known::Unknown && self.free_neighbours[c as usize] > 0;
        let is = self.is_frontier(c);
        if should && !is {
            self.frontier_pos[c as usize] = self.frontiers.len() as u32;
            self.frontiers.push(c);
            self.frontier_bits.set(c, true);
            change.new_frontiers += 1;
        } else if !should && is {
            let pos = self.frontier_pos[c as usize] as usize;
            self.frontiers.swap_remove(pos);
            if let Some(&moved) = self.frontiers.get(pos) {
                self.frontier_pos[moved as usize] = pos as u32;
            }
            self.frontier_pos[c as usize] = u32::MAX;
            self.frontier_bits.set(c, false);
        }
    }

    /// Sets a cell's known state, keeping frontiers, counts and passability epochs in step.
    /// Returns what changed. Does not touch `last_seen`.
    pub fn set_known(&mut self, c: CellIndex, state: Known) -> Change {
        let mut change = Change::default();
        let old = self.known[c as usize];
        if old == state {
            return change;
        }
        self.known[c as usize] = state;
        if (old == Known::Unknown) != (state == Known::Unknown) {
            self.unknown_bits.set(c, state == Known::Unknown);
        }
        if (old == Known::Obstacle) != (state == Known::Obstacle) {
            change.passability = true;
            self.pass_bits.set(c, state != Known::Obstacle);
            self.pass_changes += 1;
            self.pass_log.push((c, state == Known::Obstacle));
            let b = self.block_of(c);
            self.block_changed[b] = self.pass_changes;
        }
        let was_free = old == Known::Free;
        let is_free = state == Known::Free;
        if was_free != is_free {
            if is_free {
                self.known_free += 1;
            } else {
                self.known_free -= 1;
            }
            let neighbours: [Option<CellIndex>; 4] = {
                let mut it = self.orthogonal(c);
                [it.next(), it.next(), it.next(), it.next()]
            };
            for n in neighbours.into_iter().flatten() {
                if is_free {
                    self.free_neighbours[n as usize] += 1;
                } else {
                    self.free_neighbours[n as usize] -= 1;
                }
                self.refresh_frontier(n, &mut change);
            }
        }
        self.refresh_frontier(c, &mut change);
        change
    }

    /// The passability changes after `version`: each cell with whether it became an obstacle.
    pub(crate) fn changes_since(&self, version: u64) -> &[(CellIndex, bool)] {
        &self.pass_log[version as usize..]
    }

    /// The board's planning map as bits: set where not known to be an obstacle.
    pub(crate) fn pass_bits(&self) -> &BitRows {
        &self.pass_bits
    }

    /// The unknown cells as bits.
    pub(crate) fn unknown_bits(&self) -> &BitRows {
        &self.unknown_bits
    }

    /// The frontier set as bits.
    pub(crate) fn frontier_bits(&self) -> &BitRows {
        &self.frontier_bits
    }

    /// Records that a cell was seen now.
    #[inline]
    pub fn touch(&mut self, c: CellIndex, now: Tick) {
        self.last_seen[c as usize] = now;
    }

    fn block_of(&self, c: CellIndex) -> usize {
        let (x, y) = (c % self.width, c / self.width);
        ((y / BLOCK) * self.blocks_wide + x / BLOCK) as usize
    }

    /// The number of passability changes so far: a version of the board's planning map.
    #[inline]
    pub(crate) fn pass_version(&self) -> u64 {
        self.pass_changes
    }

    /// Whether any passability change after `version` happened within Chebyshev distance
    /// `radius` of `centre` (a superset of the cells a search of that radius can reach).
    pub(crate) fn changed_near(&self, centre: CellIndex, radius: f64, version: u64) -> bool {
        if self.pass_changes == version {
            return false;
        }
        let r = if radius.is_finite() {
            radius.ceil().max(0.0) as u64
        } else {
            u64::MAX
        };
        let (x, y) = ((centre % self.width) as u64, (centre / self.width) as u64);
        let x0 = x.saturating_sub(r) / BLOCK as u64;
        let y0 = y.saturating_sub(r) / BLOCK as u64;
        let x1 = x.saturating_add(r).min(self.width as u64 - 1) / BLOCK as u64;
        let y1 = y.saturating_add(r).min(self.height as u64 - 1) / BLOCK as u64;
        for by in y0..=y1 {
            let row = by as usize * self.blocks_wide as usize;
            for bx in x0..=x1 {
                if self.block_changed[row + bx as usize] > version {
                    return true;
                }
            }
        }
        false
    }
}

/// The board as a planning map: everything not known to be an obstacle is passable
/// (MODEL M2.6: unknown cells are assumed free).
impl PassMap for Board {
    #[inline]
    fn width(&self) -> u32 {
        self.width
    }
    #[inline]
    fn height(&self) -> u32 {
        self.height
    }
    #[inline]
    fn passable(&self, cell: CellIndex) -> bool {
        self.known[cell as usize] != Known::Obstacle
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frontiers_are_unknown_cells_next_to_known_free_ones() {
        // M2.3 on a 3 × 3 board: revealing the centre makes its four orthogonal neighbours
        // frontiers, not the diagonal ones.
        let mut b = Board::new(3, 3);
        let ch = b.set_known(4, Known::Free);
        assert_eq!(ch.new_frontiers, 4);
        let mut f = b.frontiers().to_vec();
        f.sort();
        assert_eq!(f, [1, 3, 5, 7]);
        // A frontier that becomes known stops being one; an obstacle is not passable.
        let ch = b.set_known(1, Known::Obstacle);
        assert!(ch.passability);
        assert!(!b.is_frontier(1));
        assert!(!b.passable(1));
        // Decay of the centre (back to unknown): its neighbours lose their only free
        // neighbour, and the centre itself has no known-free neighbour, so no frontiers.
        b.set_known(4, Known::Unknown);
        assert!(b.frontiers().is_empty());
        assert_eq!(b.known_free(), 0);
    }

    #[test]
    fn a_decayed_cell_next_to_known_free_cells_is_a_frontier_again() {
        let mut b = Board::new(3, 1);
        b.set_known(0, Known::Free);
        b.set_known(1, Known::Free);
        b.set_known(2, Known::Free);
        assert!(b.frontiers().is_empty());
        let ch = b.set_known(1, Known::Unknown);
        assert_eq!(ch.new_frontiers, 1);
        assert!(b.is_frontier(1));
    }

    #[test]
    fn passability_changes_are_tracked_per_block() {
        let mut b = Board::new(40, 40);
        let v = b.pass_version();
        b.set_known(0, Known::Free);
        assert!(
            !b.changed_near(0, 5.0, v),
            "free cells do not change board passability"
        );
        b.set_known(39 * 40 + 39, Known::Obstacle);
        assert!(
            b.changed_near(36 * 40 + 39, 3.0, v),
            "a change within the radius"
        );
        assert!(
            !b.changed_near(39 * 40 + 20, 3.0, v),
            "a change in another block"
        );
        assert!(
            !b.changed_near(0, 10.0, v),
            "a far change does not touch a near search"
        );
        assert!(b.changed_near(0, f64::INFINITY, v));
    }
}
