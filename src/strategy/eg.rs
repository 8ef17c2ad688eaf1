//! The paper's expected-gain rule `eg` for hunters, gatherers and generalists
//! (MODEL M4.3–M4.7, M8.5; the paper's equations 3, 5, 8, 9 and Algorithm 1).

use crate::world::agents::JobTarget;
use crate::world::decision::{best_candidate, Choice, DecisionCtx, Strategy};
use crate::world::paths::length_le;
use crate::world::trace::Margin;

/// The expected-gain rule.
#[derive(Debug, Default, Clone, Copy)]
pub struct ExpectedGain;

impl Strategy for ExpectedGain {
    fn name(&self) -> &str {
        "eg"
    }

    fn choose(&mut self, ctx: &mut DecisionCtx<'_>) -> Option<Choice> {
        let team = ctx.team();
        match (team.hunts(), team.gathers()) {
            (true, false) => choose_frontier(ctx),
            (false, true) => choose_task(ctx),
            // M8.5: a generalist takes a task by the gatherer rule when it has one in its
            // margins, else a frontier by the hunter rule.
            _ => choose_task(ctx).or_else(|| choose_frontier(ctx)),
        }
    }
}

/// A hunter's frontier (M4.6 hunter equations, M4.7): CPM first, then UPM.
pub fn choose_frontier(ctx: &mut DecisionCtx<'_>) -> Option<Choice> {
    let (rc, ru) = ctx.margins();
    let near: Vec<(u32, f64)> = ctx
        .frontiers_within(rc)
        .into_iter()
        .filter(|&(f, d)| d > 0.0 && ctx.frontier_selectable(f, true))
        .collect();
    if !near.is_empty() {
        let mut scored = Vec::with_capacity(near.len());
        for (z, d) in near {
            let n = ctx.frontier_neighbourhood(z, false);
            // EG = λ_z / (d · Σ_{p∈N(z)} CF(p)); the sum is ≥ 1 since z counts the agent.
            let gain = n.jobs as f64 / (d * n.certain.max(1) as f64);
            ctx.record(JobTarget::Frontier(z), Margin::Cpm, d, gain);
            scored.push((z, z, d, gain));
        }
        return best_candidate(&scored).map(|(z, _, d, gain)| Choice {
            job: JobTarget::Frontier(z),
            margin: Margin::Cpm,
            distance: d,
            gain,
        });
    }
    let far: Vec<(u32, f64)> = ctx
        .frontiers_within(ru)
        .into_iter()
        .filter(|&(f, d)| !length_le(d, rc) && ctx.frontier_selectable(f, false))
        .collect();
    let mut scored = Vec::with_capacity(far.len());
    for (z, d) in far {
        let n = ctx.frontier_neighbourhood(z, true);
        // EG = λ_z / (d · Σ_{p∈N(z)} (CF(p) + UF(p))).
        let gain = n.jobs as f64 / (d * n.both.max(1) as f64);
        ctx.record(JobTarget::Frontier(z), Margin::Upm, d, gain);
        scored.push((z, z, d, gain));
    }
    best_candidate(&scored).map(|(z, _, d, gain)| Choice {
        job: JobTarget::Frontier(z),
        margin: Margin::Upm,
        distance: d,
        gain,
    })
}

/// A gatherer's task (M4.6 gatherer equations with μ, M4.7): CPM first, then UPM.
pub fn choose_task(ctx: &mut DecisionCtx<'_>) -> Option<Choice> {
    let (rc, ru) = ctx.margins();
    let mu = ctx.team().spec.coordination;
    let within = ctx.tasks_within(ru);
    for margin in [Margin::Cpm, Margin::Upm] {
        let in_cpm = margin == Margin::Cpm;
        let cands: Vec<(u32, f64)> = within
            .iter()
            .copied()
            .filter(|&(t, d)| length_le(d, rc) == in_cpm && d > 0.0 && ctx.task_selectable(t, in_cpm))
            .collect();
        if cands.is_empty() {
            continue;
        }
        let mut scored = Vec::with_capacity(cands.len());
        for (t, d) in cands {
            let n = ctx.task_neighbourhood(t, !in_cpm);
            let counters = if in_cpm { n.certain } else { n.both };
            // EG = κ_z / (d · Σ counters) · (1 + μ λ_z).
            let gain = n.jobs as f64 / (d * counters.max(1) as f64) * (1.0 + mu * n.frontiers as f64);
            ctx.record(JobTarget::Task(t), margin, d, gain);
            let cell = ctx.world().tasks.get(t).cell;
            scored.push((t, cell, d, gain));
        }
        return best_candidate(&scored).map(|(t, _, d, gain)| Choice {
            job: JobTarget::Task(t),
            margin,
            distance: d,
            gain,
        });
    }
    None
}
