//! `partition` (MODEL M8.3; the paper's ref. 20, López-Pérez et al. 2018, scene
//! partitioning): the frontiers are split among the hunters by Voronoi cells in board
//! distance from their current cells (ties to the lower id), recomputed at every decision; a
//! hunter takes the nearest selectable frontier of its own part, or the nearest selectable
//! frontier anywhere if its part has none. Candidates are not bounded by the margins, but the
//! status is: locked within R_c, else pending (M8.6).

use crate::world::agents::JobTarget;
use crate::world::decision::{Choice, DecisionCtx, Strategy};
use crate::world::paths::length_le;
use crate::world::trace::Margin;

/// The scene-partitioning rule.
#[derive(Debug, Default, Clone, Copy)]
pub struct Partition;

impl Strategy for Partition {
    fn name(&self) -> &str {
        "partition"
    }

    fn choose(&mut self, ctx: &mut DecisionCtx<'_>) -> Option<Choice> {
        let (rc, _) = ctx.margins();
        let own = ctx.nearest_own_frontiers();
        let (f, d) = match own.first() {
            Some(&best) => best,
            None => *ctx.nearest_frontiers(f64::INFINITY).first()?,
        };
        Some(Choice {
            job: JobTarget::Frontier(f),
            margin: if length_le(d, rc) {
                Margin::Cpm
            } else {
                Margin::Upm
            },
            distance: d,
            gain: 1.0 / d,
        })
    }
}
