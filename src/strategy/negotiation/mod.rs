//! `negotiation` (MODEL M8.4; the benchmark of the paper's §4.4, the authors' earlier
//! negotiation-based planner): a team protocol and the rules its agents use between trades.
//!
//! The trades themselves (posting, rounds, offers, auctions, abandons) are [`Trading`], a
//! [`crate::world::TeamProtocol`] between the teams (`trading.rs`), priced by the pure
//! [`Economics`] (`economics.rs`), and recorded as its own trace events (`events.rs`). What is left to the agents' rules: hunters explore by
//! nearest frontier (M8.1), and a gatherer walks to the nearest task of its queue, the tasks
//! the protocol assigned to it, and stays still when it is empty.

mod economics;
mod events;
mod trading;

use std::sync::Arc;

use crate::model::{Scenario, StrategySpec};
use crate::world::agents::JobTarget;
use crate::world::decision::{Choice, DecisionCtx, Plan, Strategy};
use crate::world::trace::Margin;
use crate::world::Protocol;

pub(crate) use economics::Economics;
use trading::Market;
pub(crate) use trading::Trading;

/// A negotiating gatherer: the nearest task of its queue, locked (it is its own by agreement).
#[derive(Debug, Default, Clone, Copy)]
pub struct QueueNearest;

impl Strategy for QueueNearest {
    fn name(&self) -> &str {
        "negotiation"
    }

    fn plan(&mut self, ctx: &mut DecisionCtx<'_>) -> Plan {
        let queue = ctx.assigned().to_vec();
        let mut best: Option<(u32, u32, f64)> = None;
        for t in queue {
            let cell = ctx.world().tasks.get(t).cell;
            let d = ctx.task_distance(t);
            if best.is_none_or(|b| d < b.2 || (d == b.2 && cell < b.1)) {
                best = Some((t, cell, d));
            }
        }
        best.filter(|b| b.2.is_finite() && b.2 > 0.0)
            .map(|(t, _, d)| Choice {
                job: JobTarget::Task(t),
                margin: Margin::Cpm,
                distance: d,
                gain: 1.0 / d,
            })
            .into()
    }
}

/// The trading protocol of a run of `scenario`, when both its teams negotiate (the
/// settings of M8.6 are the hunters' incomes, waiting limit and queue, and each team's
/// margins); `None` otherwise, and the agents' rules alone then run.
pub(crate) fn protocol(scenario: &Scenario) -> Option<Protocol> {
    let (Some(StrategySpec::Negotiation(h)), Some(StrategySpec::Negotiation(g))) = (
        scenario.hunters.as_ref().map(|t| &t.strategy),
        scenario.gatherers.as_ref().map(|t| &t.strategy),
    ) else {
        return None;
    };
    let agents = scenario.teams().map(|t| t.count as usize).sum();
    Some(Protocol::new(
        Arc::new(Trading),
        Box::new(Market::new(Economics::new(h, g), agents)),
    ))
}
