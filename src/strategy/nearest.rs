//! `nearest` (MODEL M8.1): the selectable job of smallest distance — Yamauchi's nearest
//! frontier for hunters, the nearest task for gatherers — with the locking of M4.4 so that two
//! hunters do not chase one frontier. The margins still bound what is seen (R_u) and give the
//! status (locked within R_c, else pending).

use crate::world::agents::JobTarget;
use crate::world::decision::{Choice, DecisionCtx, Plan, Strategy};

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

    fn plan(&mut self, ctx: &mut DecisionCtx<'_>) -> Plan {
        self.choose(ctx).into()
    }
}

impl Nearest {
    /// The job this rule chooses for the agent of `ctx`, or `None` to stay idle.
    pub(crate) fn choose(&mut self, ctx: &mut DecisionCtx<'_>) -> Option<Choice> {
        let team = ctx.team();
        let (hunts, gathers) = (team.hunts(), team.gathers());
        let (rc, ru) = ctx.margins();
        // Generalists (M8.5): a task in the margins first, else a frontier.
        // M9.5: equally near jobs by the team's tie-break (smallest index by default).
        if gathers {
            let tasks = ctx.nearest_tasks(ru);
            if let Some((t, d)) = ctx.break_tie(&tasks) {
                return Some(Choice::by_distance(JobTarget::Task(t), d, rc));
            }
        }
        if hunts {
            let frontiers = ctx.nearest_frontiers(ru);
            if let Some((f, d)) = ctx.break_tie(&frontiers) {
                return Some(Choice::by_distance(JobTarget::Frontier(f), d, rc));
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Point;
    use crate::rng::{stream, Stream};
    use crate::world::board::{Hold, HoldStatus};
    use crate::world::testing::{grid, reveal, world};
    use crate::world::trace::Margin;

    fn p(x: i64, y: i64) -> Point {
        Point::new(x, y)
    }

    #[test]
    fn m8_1_the_nearest_selectable_frontier_is_taken_smallest_index_first() {
        // Hunter A at (1,1) knows the strip (1..4, 1) of an open 9 × 3 board; B at (7,1).
        // Frontiers at distance 1 from A: (1,0) [index 1], (0,1) [9], (1,2) [19].
        let (mut w, mut c) = world(
            grid(&["........."; 3]),
            &[p(1, 1), p(7, 1)],
            (3.0, 6.0),
            &[],
            (3.0, 6.0),
        );
        reveal(&mut w, &[p(1, 1), p(2, 1), p(3, 1), p(4, 1), p(7, 1)]);
        let choose = |w: &crate::world::World, c: &mut crate::world::cache::PathCache| {
            let mut rng = stream(1, Stream::Agent(0));
            let mut ctx = DecisionCtx::new(w, c, 0, &mut rng, false);
            Nearest.choose(&mut ctx)
        };
        let first = choose(&w, &mut c).unwrap();
        assert_eq!(
            (first.job, first.distance, first.margin),
            (JobTarget::Frontier(1), 1.0, Margin::Cpm)
        );
        // Locked by B (M4.4): the nearest selectable ones are then (2,0) and (2,2) at 2.
        for cell in [1, 9, 19] {
            w.board.set_hold(
                cell,
                Some(Hold {
                    agent: 1,
                    status: HoldStatus::Locked,
                }),
            );
        }
        let second = choose(&w, &mut c).unwrap();
        assert_eq!((second.job, second.distance), (JobTarget::Frontier(2), 2.0));
        // Beyond R_c the job is pending (found in the UPM).
        w.teams[0].spec.margins.certain = 1.0;
        assert_eq!(choose(&w, &mut c).unwrap().margin, Margin::Upm);
        // Nothing within R_u: no job.
        w.teams[0].spec.margins.uncertain = 1.5;
        assert_eq!(choose(&w, &mut c), None);
    }

    #[test]
    fn m9_5_random_ties_draw_among_the_equally_near_frontiers_from_the_agents_stream() {
        // As above: (1,0), (0,1) and (1,2) are all at distance 1 from A. With `ties random`
        // each seed's draw is one of them, the same for the same seed, and seeds differ.
        let (mut w, mut c) = world(
            grid(&["........."; 3]),
            &[p(1, 1), p(7, 1)],
            (3.0, 6.0),
            &[],
            (3.0, 6.0),
        );
        reveal(&mut w, &[p(1, 1), p(2, 1), p(3, 1), p(4, 1), p(7, 1)]);
        w.teams[0].spec.ties = crate::model::TieBreak::Random;
        let mut choose = |seed: u64| {
            let mut rng = stream(seed, Stream::Agent(0));
            let mut ctx = DecisionCtx::new(&w, &mut c, 0, &mut rng, false);
            let choice = Nearest.choose(&mut ctx).unwrap();
            (choice.job, choice.distance)
        };
        let mut seen = std::collections::BTreeSet::new();
        for seed in 0..40 {
            let (job, d) = choose(seed);
            assert_eq!(d, 1.0);
            assert_eq!(choose(seed), (job, d), "a draw is a function of the stream");
            let JobTarget::Frontier(f) = job else {
                panic!("{job:?}")
            };
            assert!([1, 9, 19].contains(&f), "{f}");
            seen.insert(f);
        }
        assert_eq!(seen.len(), 3, "every tied frontier is drawn for some seed");
    }

    #[test]
    fn m8_1_a_gatherer_takes_the_nearest_detected_task() {
        // Gatherer at (0,2); tasks at (6,2) [d 6] and (3,2) [d 3]: (3,2), within R_c = 3.
        let (mut w, mut c) = world(
            grid(&[".........."; 5]),
            &[],
            (10.0, 110.0),
            &[p(0, 2)],
            (3.0, 8.0),
        );
        for (x, y) in [(6, 2), (3, 2)] {
            let t = w.tasks.place(w.grid.index(p(x, y)).unwrap(), 0);
            w.tasks.detect(t, 0);
        }
        let mut rng = stream(1, Stream::Agent(0));
        let mut ctx = DecisionCtx::new(&w, &mut c, 0, &mut rng, false);
        let choice = Nearest.choose(&mut ctx).unwrap();
        assert_eq!(
            (choice.job, choice.distance, choice.margin),
            (JobTarget::Task(1), 3.0, Margin::Cpm)
        );
    }
}
