//! `partition` (MODEL M8.3; the paper's ref. 20, López-Pérez et al. 2018, scene
//! partitioning): the frontiers are split among the hunters by Voronoi cells in board
//! distance from their current cells (ties to the lower id), recomputed at every decision; a
//! hunter takes the nearest selectable frontier of its own part, or the nearest selectable
//! frontier anywhere if its part has none. Candidates are not bounded by the margins, but the
//! status is: locked within R_c, else pending (M8.6).

use crate::world::agents::JobTarget;
use crate::world::decision::{Choice, DecisionCtx, Plan, Strategy};

/// The scene-partitioning rule.
#[derive(Debug, Default, Clone, Copy)]
pub struct Partition;

impl Strategy for Partition {
    fn name(&self) -> &str {
        "partition"
    }

    fn plan(&mut self, ctx: &mut DecisionCtx<'_>) -> Plan {
        self.choose(ctx).into()
    }
}

impl Partition {
    /// The job this rule chooses for the agent of `ctx`, or `None` to stay idle.
    pub(crate) fn choose(&mut self, ctx: &mut DecisionCtx<'_>) -> Option<Choice> {
        let (rc, _) = ctx.margins();
        let own = ctx.nearest_own_frontiers();
        // M9.5: equally near frontiers by the team's tie-break.
        let (f, d) = match ctx.break_tie(&own) {
            Some(best) => best,
            None => {
                let all = ctx.nearest_frontiers(f64::INFINITY);
                ctx.break_tie(&all)?
            }
        };
        Some(Choice::by_distance(JobTarget::Frontier(f), d, rc))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Point;
    use crate::rng::{stream, Stream};
    use crate::strategy::Nearest;
    use crate::world::board::{Hold, HoldStatus, Known};
    use crate::world::testing::{grid, reveal, world};
    use crate::world::trace::Margin;
    use crate::world::World;

    fn p(x: i64, y: i64) -> Point {
        Point::new(x, y)
    }

    /// A corridor (row 1 of a 9 × 3 board, walls known above and below columns 1..8): hunter A at
    /// (5,1), B at (6,1), the board knows (2..6, 1). The two frontiers are (1,1), 4 from A and 5
    /// from B, so A's; and (7,1), 2 from A but 1 from B, so B's.
    fn corridor() -> (World, crate::world::cache::PathCache) {
        let (mut w, c) = world(
            grid(&["........."; 3]),
            &[p(5, 1), p(6, 1)],
            (3.0, 20.0),
            &[],
            (3.0, 6.0),
        );
        reveal(&mut w, &[p(2, 1), p(3, 1), p(4, 1), p(5, 1), p(6, 1)]);
        for x in 1..8 {
            for y in [0, 2] {
                let cell = w.grid.index(p(x, y)).unwrap();
                w.board.set_known(cell, Known::Obstacle);
            }
        }
        let mut f = w.board.frontiers().to_vec();
        f.sort();
        assert_eq!(f, [10, 16], "frontiers (1,1) and (7,1)");
        (w, c)
    }

    fn decide(
        w: &World,
        c: &mut crate::world::cache::PathCache,
        agent: u32,
        rule: &mut dyn Strategy,
    ) -> Option<Choice> {
        let mut rng = stream(1, Stream::Agent(agent));
        let mut ctx = DecisionCtx::new(w, c, agent, &mut rng, false);
        rule.plan(&mut ctx).job()
    }

    #[test]
    fn a_frontier_no_path_reaches_is_never_the_nearest_with_euclidean_distances() {
        // Regression (engine_props found it): with `distance euclidean` a frontier walled off
        // on the board has an infinite distance, and the fallback to every frontier at an
        // unbounded radius took it (∞ ≤ ∞), so the hunter chose it, found no path, released
        // it and chose it again (M5.5, M9.10). Here the only frontiers lie behind a known wall.
        let (mut w, _) = world(
            grid(&["......."; 3]),
            &[p(1, 1), p(2, 1)],
            (3.0, 6.0),
            &[],
            (3.0, 6.0),
        );
        let left: Vec<Point> = (0..4).flat_map(|x| (0..3).map(move |y| p(x, y))).collect();
        reveal(&mut w, &left);
        for y in 0..3 {
            let cell = w.grid.index(p(4, y)).unwrap();
            w.board.set_known(cell, Known::Obstacle);
        }
        reveal(&mut w, &[p(5, 1)]);
        assert!(!w.board.frontiers().is_empty(), "frontiers beyond the wall");
        w.metric = crate::model::DistanceKind::Euclidean;
        let mut c = crate::world::cache::PathCache::new(
            &w.grid,
            w.moves,
            crate::model::DistanceKind::Euclidean,
            w.agents.len(),
        );
        let mut rng = stream(1, Stream::Agent(0));
        let mut ctx = DecisionCtx::new(&w, &mut c, 0, &mut rng, false);
        assert_eq!(Partition.choose(&mut ctx), None);
    }

    #[test]
    fn m8_3_a_hunter_keeps_to_its_own_part() {
        let (w, mut c) = corridor();
        // A's own part holds (1,1) only; the nearer (7,1) is B's.
        let a = decide(&w, &mut c, 0, &mut Partition).unwrap();
        assert_eq!((a.job, a.distance), (JobTarget::Frontier(10), 4.0));
        assert_eq!(
            a.margin,
            Margin::Upm,
            "not bounded by the margins, but the status is (M8.6)"
        );
        let b = decide(&w, &mut c, 1, &mut Partition).unwrap();
        assert_eq!((b.job, b.margin), (JobTarget::Frontier(16), Margin::Cpm));
        // The nearest-frontier rule, for contrast, sends A to B's side.
        assert_eq!(
            decide(&w, &mut c, 0, &mut Nearest).unwrap().job,
            JobTarget::Frontier(16)
        );
    }

    #[test]
    fn m8_3_with_nothing_selectable_in_its_part_a_hunter_takes_the_nearest_elsewhere() {
        let (mut w, mut c) = corridor();
        w.board.set_hold(
            10,
            Some(Hold {
                agent: 1,
                status: HoldStatus::Locked,
            }),
        );
        let a = decide(&w, &mut c, 0, &mut Partition).unwrap();
        assert_eq!((a.job, a.distance), (JobTarget::Frontier(16), 2.0));
    }

    #[test]
    fn m8_3_equidistant_frontiers_belong_to_the_lower_id() {
        // A moved to (2,1), B at (6,1), and (4,1) unknown again: a frontier 2 from each, so A's
        // (the lower id). (1,1), A's too, is locked by B; (7,1) is B's.
        let (mut w, mut c) = corridor();
        w.agents[0].pos = w.grid.index(p(2, 1)).unwrap();
        let mid = w.grid.index(p(4, 1)).unwrap();
        w.board.set_known(mid, Known::Unknown);
        w.agents[1].pos = w.grid.index(p(6, 1)).unwrap();
        w.board.set_hold(
            w.grid.index(p(1, 1)).unwrap(),
            Some(Hold {
                agent: 1,
                status: HoldStatus::Locked,
            }),
        );
        let a = decide(&w, &mut c, 0, &mut Partition).unwrap();
        assert_eq!(
            a.job,
            JobTarget::Frontier(mid),
            "the tie goes to the lower id"
        );
        let b = decide(&w, &mut c, 1, &mut Partition).unwrap();
        assert_eq!(b.job, JobTarget::Frontier(16), "B's own part is (7,1)");
    }
}
