//! Tasks (MODEL M3): where they are, who saw them first, who holds them, when they were
//! detected and gathered.

use crate::kernel::Tick;
use crate::model::CellIndex;

use super::bits::BitRows;
use super::board::Hold;

/// Tasks are numbered in order of placement, from 0.
pub type TaskId = u32;

const NO_TASK: u32 = u32::MAX;

/// One task over its whole life.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    pub id: TaskId,
    pub cell: CellIndex,
    pub placed_at: Tick,
    /// The first hunter whose sensing saw it (MODEL M3.2), set at sensing time.
    pub seen_by: Option<u32>,
    /// When its detection event ran and it appeared on the board.
    pub detected_at: Option<Tick>,
    pub gathered_at: Option<Tick>,
    /// Who holds it as a job (MODEL M4.4).
    pub hold: Option<Hold>,
}

impl Task {
    /// On the board and not yet gathered: a job for gatherers.
    pub(crate) fn is_detected(&self) -> bool {
        self.detected_at.is_some() && self.gathered_at.is_none()
    }

    pub(crate) fn is_live(&self) -> bool {
        self.gathered_at.is_none()
    }
}

/// Every task of a mission, the live ones indexed by cell.
#[derive(Debug, Clone)]
pub struct Tasks {
    all: Vec<Task>,
    at_cell: Vec<u32>,
    /// Detected, not yet gathered tasks, in increasing id.
    detected: Vec<TaskId>,
    /// The cells of `detected`, as bits.
    detected_bits: BitRows,
    live: usize,
}

impl Tasks {
    pub fn new(width: u32, height: u32) -> Tasks {
        let cells = width as usize * height as usize;
        Tasks {
            all: Vec::new(),
            at_cell: vec![NO_TASK; cells],
            detected: Vec::new(),
            detected_bits: BitRows::new(width, height, false),
            live: 0,
        }
    }

    /// Places a new task on a cell that holds none.
    pub fn place(&mut self, cell: CellIndex, now: Tick) -> TaskId {
        debug_assert_eq!(self.at_cell[cell as usize], NO_TASK);
        let id = self.all.len() as TaskId;
        self.all.push(Task {
            id,
            cell,
            placed_at: now,
            seen_by: None,
            detected_at: None,
            gathered_at: None,
            hold: None,
        });
        self.at_cell[cell as usize] = id;
        self.live += 1;
        id
    }

    /// The live task on a cell.
    #[inline]
    pub fn at(&self, cell: CellIndex) -> Option<TaskId> {
        let t = self.at_cell[cell as usize];
        (t != NO_TASK).then_some(t)
    }

    #[inline]
    pub fn get(&self, id: TaskId) -> &Task {
        &self.all[id as usize]
    }

    #[inline]
    pub(crate) fn get_mut(&mut self, id: TaskId) -> &mut Task {
        &mut self.all[id as usize]
    }

    /// Puts a task on the board.
    pub fn detect(&mut self, id: TaskId, now: Tick) {
        let t = &mut self.all[id as usize];
        debug_assert!(t.detected_at.is_none() && t.is_live());
        t.detected_at = Some(now);
        self.detected_bits.set(t.cell, true);
        let pos = self.detected.partition_point(|&d| d < id);
        self.detected.insert(pos, id);
    }

    /// Takes a detected task off the board, for a task that leaves the board without being
    /// gathered.
    pub fn undetect(&mut self, id: TaskId) {
        let t = &mut self.all[id as usize];
        t.detected_at = None;
        t.seen_by = None;
        t.hold = None;
        self.detected_bits.set(t.cell, false);
        self.detected.retain(|&d| d != id);
    }

    /// Removes a gathered task from the board and the world.
    pub fn gather(&mut self, id: TaskId, now: Tick) {
        let t = &mut self.all[id as usize];
        debug_assert!(t.is_live());
        t.gathered_at = Some(now);
        t.hold = None;
        self.at_cell[t.cell as usize] = NO_TASK;
        self.detected_bits.set(t.cell, false);
        self.detected.retain(|&d| d != id);
        self.live -= 1;
    }

    /// The cells of the live tasks (placed, not gathered), in task order.
    pub(crate) fn live_cells(&self) -> impl Iterator<Item = CellIndex> + '_ {
        self.all.iter().filter(|t| t.is_live()).map(|t| t.cell)
    }

    /// The detected, not yet gathered tasks, in increasing id.
    #[inline]
    pub fn detected(&self) -> &[TaskId] {
        &self.detected
    }

    /// The cells of the detected tasks, as bits.
    pub(crate) fn detected_bits(&self) -> &BitRows {
        &self.detected_bits
    }

    /// Number of tasks in the world now.
    pub fn live(&self) -> usize {
        self.live
    }

    /// Every task ever placed.
    pub fn all(&self) -> &[Task] {
        &self.all
    }
}
