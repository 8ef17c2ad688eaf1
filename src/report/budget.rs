//! The budget of a recording (`hgsim replay`, `hgsim render`): how many kernel events one
//! recording may hold. A recording keeps every event (the replay page and the picture need
//! them), so a long run would otherwise grow until memory runs out and the process aborts
//! (issue 12); with a budget it stops at the limit and is refused with a message that
//! names the horizon, the budget and a horizon that fits.
//!
//! The recorder calls [`RecordBudget::admit`] once per recorded step and stops the mission
//! when it returns `false`; everything else lives here.

use crate::kernel::Tick;

use super::replay::{Decision, Step};
use super::svg::time_units;

/// The most memory the recorded steps may take, by [`step_bytes`]: a quarter of a 1 GB
/// machine, leaving room for the page or picture made from them (about as large again)
/// and for the mission itself. Steps vary in size (a wide sensor on a large map changes
/// many cells at once), so the number of events alone would not bound the memory.
pub(crate) const MAX_RECORDING_BYTES: u64 = 256 << 20;

/// The memory a recorded step takes on the heap, approximately: the step and each of its
/// lists (capacity, not length, plus an allocator's header per list), with the slack of
/// the list of steps it joins.
pub(crate) fn step_bytes(step: &Step) -> u64 {
    use std::mem::size_of;
    fn list<T>(v: &Vec<T>) -> usize {
        if v.capacity() == 0 {
            0
        } else {
            v.capacity() * size_of::<T>() + 16
        }
    }
    let decisions: usize = step
        .decisions
        .iter()
        .map(|d: &Decision| list(&d.best))
        .sum();
    (2 * size_of::<Step>()
        + list(&step.cells)
        + list(&step.agents)
        + list(&step.tasks)
        + list(&step.events)
        + list(&step.decisions)
        + decisions) as u64
}

/// The default budget: two million kernel events. A recorded event costs about 200 bytes
/// on the paper's maps, and the replay page about as much again, so a recording at the
/// limit fits in well under 1 GB (`tests/hostile_recorders.rs` runs one under a 1 GB
/// address-space limit). The paper's standard mission has about 8 000 events.
pub const DEFAULT_MAX_EVENTS: u64 = 2_000_000;

/// How many steps a recording may still take.
#[derive(Debug, Clone)]
pub(crate) struct RecordBudget {
    max_events: u64,
    recorded: u64,
    bytes: u64,
    /// The time of the step that went over the budget.
    spent_at: Option<Tick>,
}

impl RecordBudget {
    pub fn new(max_events: u64) -> RecordBudget {
        RecordBudget {
            max_events,
            recorded: 0,
            bytes: 0,
            spent_at: None,
        }
    }

    /// No limit (tests and callers that bound the run themselves).
    pub fn unlimited() -> RecordBudget {
        RecordBudget::new(u64::MAX)
    }

    /// Counts one step (time 0's placements are step 0 and count too); `false` once the
    /// budget of events or of [`MAX_RECORDING_BYTES`] is spent, and from then on.
    pub(crate) fn admit(&mut self, step: &Step) -> bool {
        if self.spent_at.is_some() {
            return false;
        }
        self.recorded += 1;
        self.bytes += step_bytes(step);
        if self.recorded > self.max_events.saturating_add(1) || self.bytes > MAX_RECORDING_BYTES {
            self.spent_at = Some(step.at);
            return false;
        }
        true
    }

    /// Whether a step was refused.
    pub(crate) fn is_spent(&self) -> bool {
        self.spent_at.is_some()
    }

    /// Why the recording was refused, for `what` ("a replay", "a picture"): the run, the
    /// budget, the horizon, and the horizon the budget reached.
    pub(crate) fn refusal(&self, scenario: &str, run: u32, horizon: Tick, what: &str) -> String {
        let at = self.spent_at.unwrap_or(horizon);
        let budget = if self.bytes > MAX_RECORDING_BYTES {
            format!(
                "{} MiB of recorded steps, more than {what} may hold ({} MiB, after {} events)",
                self.bytes >> 20,
                MAX_RECORDING_BYTES >> 20,
                self.recorded - 1
            )
        } else {
            format!(
                "more than {} events, more than {what} records (set with --max-events N, \
                 default {DEFAULT_MAX_EVENTS})",
                self.max_events
            )
        };
        format!(
            "run {run} of \"{}\" is too long to record: by t = {} of its horizon of {} \
             time units it has {budget}; shorten it, e.g. --set horizon={}",
            crate::diagnostic::escape_controls(scenario),
            time_units(at),
            time_units(horizon),
            time_units((at / 2 / 1000 * 1000).max(1000)),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_budget_admits_time_zero_and_max_events_steps_then_refuses_for_good() {
        let step = |t: Tick| Step {
            at: t,
            ..Step::default()
        };
        let mut b = RecordBudget::new(3);
        assert!(
            (0..4).all(|t| b.admit(&step(t * 1000))),
            "time 0 and three events"
        );
        assert!(!b.admit(&step(4000)));
        assert!(!b.admit(&step(5000)), "stays spent");
        let m = b.refusal("s", 2, 1_000_000, "a replay");
        assert!(m.contains("more than 3 events"), "{m}");
        assert!(
            m.contains("by t = 4 of its horizon of 1000 time units"),
            "{m}"
        );
        assert!(m.contains("--set horizon=2"), "{m}");
        assert!(!RecordBudget::unlimited().is_spent());
    }

    #[test]
    fn the_memory_budget_stops_steps_that_are_few_but_large() {
        let big = Step {
            at: 7000,
            cells: vec![(0, crate::world::board::Known::Free); 1 << 20],
            ..Step::default()
        };
        let mut b = RecordBudget::new(DEFAULT_MAX_EVENTS);
        let admitted = (0..1000).take_while(|_| b.admit(&big)).count();
        assert!(admitted > 10 && admitted < 1000, "{admitted}");
        let m = b.refusal("s", 0, 9_000_000, "a picture");
        assert!(
            m.contains("MiB of recorded steps, more than a picture may hold"),
            "{m}"
        );
    }
}
