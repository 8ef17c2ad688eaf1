//! `negotiation` (MODEL M8.4; the benchmark of the paper's §4.4, the authors' earlier
//! negotiation-based planner): the rules its agents use between trades.
//!
//! The trades themselves (posting, rounds, offers, auctions, abandons) are a protocol between
//! the teams, driven by the engine (`world::negotiation`, `world::engine`). What is left to the
//! agents' rules: hunters explore by nearest frontier (M8.1), and a gatherer walks to the
//! nearest task of its queue, the tasks it agreed to gather, and stays still when it is empty.

use crate::world::agents::JobTarget;
use crate::world::decision::{Choice, DecisionCtx, Strategy};
use crate::world::trace::Margin;

/// A negotiating gatherer: the nearest task of its queue, locked (it is its own by agreement).
#[derive(Debug, Default, Clone, Copy)]
pub struct QueueNearest;

impl Strategy for QueueNearest {
    fn name(&self) -> &str {
        "negotiation"
    }

    fn choose(&mut self, ctx: &mut DecisionCtx<'_>) -> Option<Choice> {
        let queue = ctx.world().queues[ctx.agent().id as usize].clone();
        let mut best: Option<(u32, u32, f64)> = None;
        for t in queue {
            let cell = ctx.world().tasks.get(t).cell;
            let d = ctx.task_distance(t);
            if best.is_none_or(|b| d < b.2 || (d == b.2 && cell < b.1)) {
                best = Some((t, cell, d));
            }
        }
        let (t, _, d) = best.filter(|b| b.2.is_finite() && b.2 > 0.0)?;
        Some(Choice {
            job: JobTarget::Task(t),
            margin: Margin::Cpm,
            distance: d,
            gain: 1.0 / d,
        })
    }
}
