//! `nearest` (MODEL M8.1): the selectable job of smallest distance — Yamauchi's nearest
//! frontier for hunters, the nearest task for gatherers — with the locking of M4.4 so that two
//! hunters do not chase one frontier. The margins still bound what is seen (R_u) and give the
//! status (locked within R_c, else pending).

use crate::world::agents::JobTarget;
use crate::world::decision::{Choice, DecisionCtx, Strategy};
use crate::world::paths::length_le;
use crate::world::trace::Margin;

/// The nearest-job rule.
///
/// ```
/// use hgsim::world::decision::Strategy;
/// assert_eq!(hgsim::strategy::Nearest.name(), "nearest");
/// ```
#[derive(Debug, Default, Clone, Copy)]
pub struct Nearest;

impl Strategy for Nearest {
    fn name(&self) -> &str {
        "nearest"
    }

    fn choose(&mut self, ctx: &mut DecisionCtx<'_>) -> Option<Choice> {
        let team = ctx.team();
        let (hunts, gathers) = (team.hunts(), team.gathers());
        let (rc, ru) = ctx.margins();
        // Generalists (M8.5): a task in the margins first, else a frontier.
        if gathers {
            if let Some(&(t, d)) = ctx.nearest_tasks(ru).first() {
                return Some(choice(JobTarget::Task(t), d, rc));
            }
        }
        if hunts {
            if let Some(&(f, d)) = ctx.nearest_frontiers(ru).first() {
                return Some(choice(JobTarget::Frontier(f), d, rc));
            }
        }
        None
    }
}

fn choice(job: JobTarget, d: f64, rc: f64) -> Choice {
    Choice {
        job,
        margin: if length_le(d, rc) {
            Margin::Cpm
        } else {
            Margin::Upm
        },
        distance: d,
        gain: 1.0 / d,
    }
}
