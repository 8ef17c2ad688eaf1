//! The paper's expected-gain rule `eg` for hunters, gatherers and generalists
//! (MODEL M4.3–M4.7, M8.5; the paper's equations 3, 5, 8, 9 and Algorithm 1).

use crate::world::agents::JobTarget;
use crate::world::decision::{best_candidates, Choice, DecisionCtx, Plan, Strategy};
use crate::world::paths::length_le;
use crate::world::trace::Margin;

/// The expected-gain rule.
///
/// ```
/// use hgsim::strategy::{build, ExpectedGain};
/// use hgsim::world::decision::Strategy;
///
/// assert_eq!(ExpectedGain.name(), "eg");
/// assert_eq!(build(&hgsim::model::StrategySpec::Eg).unwrap().name(), "eg");
/// ```
#[derive(Debug, Default, Clone, Copy)]
pub struct ExpectedGain;

impl Strategy for ExpectedGain {
    fn name(&self) -> &str {
        "eg"
    }

    fn plan(&mut self, ctx: &mut DecisionCtx<'_>) -> Plan {
        self.choose(ctx).into()
    }
}

impl ExpectedGain {
    /// The job this rule chooses for the agent of `ctx`, or `None` to stay idle.
    pub(crate) fn choose(&mut self, ctx: &mut DecisionCtx<'_>) -> Option<Choice> {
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
pub(crate) fn choose_frontier(ctx: &mut DecisionCtx<'_>) -> Option<Choice> {
    let (rc, ru) = ctx.margins();
    let within_rc = ctx.frontiers_within(rc);
    // Every known frontier near the agent, selectable or not, for the gain ceiling (not when a
    // trace wants every candidate's score, as `best_frontier` then scores them all).
    let known = (ctx.gain_ceiling_pays() && !ctx.wants_candidates()).then(|| within_rc.clone());
    let near: Vec<(u32, f64)> = within_rc
        .into_iter()
        .filter(|&(f, d)| d > 0.0 && ctx.frontier_selectable(f, true))
        .collect();
    if !near.is_empty() {
        let ceiling = known.and_then(|known| GainCeiling::new(ctx, &known));
        return best_frontier(ctx, near, Margin::Cpm, ceiling);
    }
    // In its UPM an agent may select only open frontiers and its own (M4.4: a frontier pending
    // for another is selectable only in its CPM). With none on the board the UPM offers
    // nothing, whatever the distances, so its search of radius R_u is spared: most UPM
    // decisions of large teams, whose idle hunters are woken by jobs others take (M5.7).
    if !ctx.any_frontier_selectable_in_upm() {
        return None;
    }
    let far: Vec<(u32, f64)> = ctx
        .frontiers_within(ru)
        .into_iter()
        .filter(|&(f, d)| !length_le(d, rc) && ctx.frontier_selectable(f, false))
        .collect();
    best_frontier(ctx, far, Margin::Upm, None)
}

/// A bound on a CPM candidate's expected gain that needs neither its neighbourhood nor its
/// sum, by its distance alone (MODEL M4.5, M4.6), for whole-row neighbourhoods (large R_c,
/// where the neighbourhood is a search of R_c layers over the whole grid).
///
/// A candidate z at distance d from the deciding agent has in its neighbourhood only frontiers
/// within R_c + d of the agent, and among them every frontier p with d(agent, p) ≤ R_c − d
/// (the triangle inequality on the board, both ways). So λ_z ≤ U(d), the frontiers within R_c
/// of the agent and those beyond whose Manhattan distance is at most R_c + d, and the sum
/// Σ_{p∈N(z)} CF(p) is at least J(d), the sum of CF over the known frontiers within R_c − d of
/// the agent: EG ≤ U(d) / (d · max(J(d), 1)), floating-point quotients and products being
/// monotone. With R_c a large part of the grid the neighbourhoods of all candidates overlap in
/// most of their frontiers, so the gain mostly falls with d and most candidates cannot reach
/// the nearest ones' gains.
struct GainCeiling {
    /// The frontiers within R_c of the agent.
    inside: u32,
    /// Index m: how many of the others lie within Manhattan distance m of the agent (the last
    /// entry for any larger m).
    outside_within: Vec<u32>,
    radius: u32,
    /// Index k ≤ R_c: the sum of CF over the known frontiers within k steps of the agent.
    cf_within: Vec<u64>,
}

impl GainCeiling {
    /// For a decision with `known` frontiers within R_c of the agent (with their distances)
    /// where it pays ([`DecisionCtx::gain_ceiling_pays`]). Distances are path lengths there,
    /// whole numbers: both sums are by distance.
    fn new(ctx: &mut DecisionCtx<'_>, known: &[(u32, f64)]) -> Option<GainCeiling> {
        let (rc, _) = ctx.margins();
        let radius = ctx.fast_radius(rc)?;
        let counters = ctx.frontier_counters_near(known)?;
        let mut cf_within = vec![0u64; radius as usize + 1];
        for (&(_, d), cf) in known.iter().zip(counters) {
            cf_within[(d as usize).min(radius as usize)] += cf as u64;
        }
        running_sums(&mut cf_within);
        let (inside, outside) = ctx.frontiers_around()?;
        let mut outside_within = vec![0u32; outside.iter().max().map_or(1, |&m| m as usize + 1)];
        for m in outside {
            outside_within[m as usize] += 1;
        }
        running_sums(&mut outside_within);
        Some(GainCeiling {
            inside,
            outside_within,
            radius,
            cf_within,
        })
    }

    /// The bound for a candidate at distance `d` (a whole number, at least 1).
    fn at(&self, d: f64) -> f64 {
        let d_steps = d as u64;
        let sum = match (self.radius as u64).checked_sub(d_steps) {
            Some(k) => self.cf_within[k as usize],
            None => 0,
        };
        let last = self.outside_within.len() as u64 - 1;
        let within = self.outside_within[(self.radius as u64 + d_steps).min(last) as usize];
        (self.inside + within) as f64 / (d * sum.max(1) as f64)
    }
}

/// Sorts candidates (cell, distance) by distance, then cell: many of them in one pass by whole
/// distances when every distance is one and the cells come in increasing order (as the members
/// of a whole-row set do; stable, so each distance keeps them in that order), else by
/// comparison.
fn sort_nearest_first(candidates: &mut Vec<(u32, f64)>) {
    // A few candidates (small margins) sort faster in place than into buckets.
    let buckets = candidates.len() >= 64
        && candidates
            .iter()
            .all(|&(_, d)| d.fract() == 0.0 && (0.0..65536.0).contains(&d))
        && candidates.windows(2).all(|w| w[0].0 < w[1].0);
    if !buckets {
        candidates.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        return;
    }
    let longest = candidates
        .iter()
        .map(|&(_, d)| d as usize)
        .max()
        .unwrap_or(0);
    // Where each distance's candidates start.
    let mut start = vec![0usize; longest + 2];
    for &(_, d) in candidates.iter() {
        start[d as usize + 1] += 1;
    }
    running_sums(&mut start);
    let mut sorted = vec![(0, 0.0); candidates.len()];
    for &c in candidates.iter() {
        let at = &mut start[c.1 as usize];
        sorted[*at] = c;
        *at += 1;
    }
    *candidates = sorted;
}

/// Each entry becomes the sum of those up to it.
fn running_sums<T: Copy + std::ops::AddAssign>(v: &mut [T]) {
    for i in 1..v.len() {
        let before = v[i - 1];
        v[i] += before;
    }
}

/// The frontier of highest expected gain among `candidates` (with their distances), all in
/// `margin` (M4.6, M4.7):
/// EG = λ_z / (d · Σ_{p∈N(z)} CF(p)) in the CPM, λ_z / (d · Σ_{p∈N(z)} (CF(p) + UF(p))) in the
/// UPM; the sum is ≥ 1 since z counts the agent.
///
/// Where the bound pays ([`DecisionCtx::gain_bound_pays`]: CPM candidates, and UPM ones with
/// wide neighbourhoods), unless a trace wants every candidate's score, the nearest are scored
/// first and a candidate whose gain cannot reach the best so far within the tie tolerance is
/// set aside before its counter sum: the sum is at least the deciding agent's own share of it,
/// so λ_z / (d · own) bounds the gain from above (floating-point products and quotients are
/// monotone), and the threshold it is held to is at most [`best_candidates`]'. So the
/// candidates set aside are never among the best or their ties, and the choice is the one of
/// scoring them all. (UPM candidates with window-sized neighbourhoods are all scored: there
/// the own share costs more than the sums it spares, 16 + 8 agents on confined.hgs 1.93 G
/// instructions scoring them all, 2.08 G with the bound.)
fn best_frontier(
    ctx: &mut DecisionCtx<'_>,
    mut candidates: Vec<(u32, f64)>,
    margin: Margin,
    ceiling: Option<GainCeiling>,
) -> Option<Choice> {
    let upm = margin == Margin::Upm;
    let prune = ctx.gain_bound_pays(upm) && !ctx.wants_candidates();
    if prune {
        sort_nearest_first(&mut candidates);
    }
    let mut best = f64::NEG_INFINITY;
    let mut scored = Vec::with_capacity(candidates.len());
    for (z, d) in candidates {
        let n = if prune {
            // As best_candidates' threshold, from a best no greater than the final one.
            let floor = best * (1.0 - 1e-12);
            if ceiling.as_ref().is_some_and(|c| c.at(d) < floor) {
                ctx.pass_over();
                continue;
            }
            let Some(n) = ctx.frontier_neighbourhood_if(z, upm, |jobs, own| {
                jobs as f64 / (d * own.max(1) as f64) >= floor
            }) else {
                ctx.pass_over();
                continue;
            };
            n
        } else {
            ctx.frontier_neighbourhood(z, upm)
        };
        let gain = n.jobs as f64 / (d * n.counters.max(1) as f64);
        best = best.max(gain);
        ctx.record(JobTarget::Frontier(z), margin, d, gain);
        scored.push((z, z, d, gain));
    }
    ctx.break_tie(&best_candidates(&scored))
        .map(|(z, _, d, gain)| Choice {
            job: JobTarget::Frontier(z),
            margin,
            distance: d,
            gain,
        })
}

/// A gatherer's task (M4.6 gatherer equations with μ, M4.7): CPM first, then UPM.
pub(crate) fn choose_task(ctx: &mut DecisionCtx<'_>) -> Option<Choice> {
    let (rc, ru) = ctx.margins();
    let mu = ctx.team().spec.coordination;
    let within = ctx.tasks_within(ru);
    for margin in [Margin::Cpm, Margin::Upm] {
        let in_cpm = margin == Margin::Cpm;
        let cands: Vec<(u32, f64)> = within
            .iter()
            .copied()
            .filter(|&(t, d)| {
                length_le(d, rc) == in_cpm && d > 0.0 && ctx.task_selectable(t, in_cpm)
            })
            .collect();
        if cands.is_empty() {
            continue;
        }
        let mut scored = Vec::with_capacity(cands.len());
        for (t, d) in cands {
            let n = ctx.task_neighbourhood(t, !in_cpm);
            // EG = κ_z / (d · Σ counters) · (1 + μ λ_z).
            let gain =
                n.jobs as f64 / (d * n.counters.max(1) as f64) * (1.0 + mu * n.frontiers as f64);
            ctx.record(JobTarget::Task(t), margin, d, gain);
            let cell = ctx.world().tasks.get(t).cell;
            scored.push((t, cell, d, gain));
        }
        return ctx
            .break_tie(&best_candidates(&scored))
            .map(|(t, _, d, gain)| Choice {
                job: JobTarget::Task(t),
                margin,
                distance: d,
                gain,
            });
    }
    None
}

#[cfg(test)]
mod tests {
    //! Hand-computed decisions, one per rule. Every case is checked with the bit-parallel
    //! neighbourhood searches and with the plain ones.
    use super::*;
    use crate::model::Point;
    use crate::rng::{stream, Stream};
    use crate::world::board::{Hold, HoldStatus};
    use crate::world::cache::PathCache;
    use crate::world::testing::{grid, reveal, world};
    use crate::world::World;

    fn p(x: i64, y: i64) -> Point {
        Point::new(x, y)
    }

    fn decide(world: &World, cache: &mut PathCache, agent: u32) -> Option<Choice> {
        let mut rng = stream(1, Stream::Agent(agent));
        let mut ctx = DecisionCtx::new(world, cache, agent, &mut rng, false);
        ExpectedGain.choose(&mut ctx)
    }

    /// A random board for [`random_board`]: sides 8–127 × 4–19, obstacles, one to four
    /// hunters, runs of revealed cells, and an R_c from a few cells to past a window's 63.
    #[allow(clippy::type_complexity)]
    fn board_case() -> impl proptest::strategy::Strategy<
        Value = (
            (usize, usize),
            Vec<(usize, usize)>,
            Vec<(usize, usize)>,
            Vec<(usize, usize, usize)>,
            f64,
        ),
    > {
        (
            (8usize..128, 4usize..20),
            proptest::collection::vec((0usize..128, 0usize..20), 0..120),
            proptest::collection::vec((0usize..128, 0usize..20), 1..5),
            proptest::collection::vec((0usize..128, 0usize..20, 1usize..40), 1..10),
            proptest::sample::select(vec![2.0, 5.0, 10.0, 30.0, 64.0, 70.0, 90.0]),
        )
    }

    /// A board `w` × `h` with `obstacles`, hunters at `hunters` with margins `margins`, and
    /// the free cells of the runs `seen` (and the hunters' cells) revealed; coordinates modulo
    /// the sides.
    fn random_board(
        (w, h): (usize, usize),
        obstacles: &[(usize, usize)],
        hunters: &[(usize, usize)],
        seen: &[(usize, usize, usize)],
        margins: (f64, f64),
    ) -> (World, PathCache, Vec<Point>) {
        let starts: Vec<Point> = hunters
            .iter()
            .map(|&(x, y)| p((x % w) as i64, (y % h) as i64))
            .collect();
        let mut rows = vec![vec!['.'; w]; h];
        for &(x, y) in obstacles {
            let (x, y) = (x % w, y % h);
            if !starts.contains(&p(x as i64, y as i64)) {
                rows[y][x] = '#';
            }
        }
        let rows: Vec<String> = rows.into_iter().map(|r| r.into_iter().collect()).collect();
        let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
        let (mut world, cache) = world(grid(&rows), &starts, margins, &[], (30.0, 40.0));
        let mut cells = starts.clone();
        for &(x, y, run) in seen {
            for i in 0..run {
                let (x, y) = ((x + i) % w, y % h);
                if rows[y].as_bytes()[x] == b'.' {
                    cells.push(p(x as i64, y as i64));
                }
            }
        }
        reveal(&mut world, &cells);
        (world, cache, starts)
    }

    proptest::proptest! {
        /// Candidates sorted nearest first come in the order of (distance, cell), whether
        /// sorted by whole distances (cells in increasing order) or by comparison (fractional
        /// distances, cells out of order).
        #[test]
        fn candidates_sorted_nearest_first_are_in_distance_then_cell_order(
            cells in proptest::collection::btree_set(0u32..5000, 0..300),
            distances in proptest::collection::vec(1u32..200, 300),
            fractional in proptest::bool::ANY,
            shuffled in proptest::bool::ANY,
        ) {
            let mut candidates: Vec<(u32, f64)> = cells
                .iter()
                .zip(&distances)
                .map(|(&c, &d)| (c, d as f64 + if fractional { 0.5 } else { 0.0 }))
                .collect();
            if shuffled {
                candidates.reverse();
            }
            let mut expected = candidates.clone();
            expected.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
            sort_nearest_first(&mut candidates);
            proptest::prop_assert_eq!(candidates, expected);
        }
    }

    proptest::proptest! {
        /// The gain ceiling bounds every CPM candidate's expected gain from above, whatever
        /// the candidate's distance: open and obstructed boards, one to four hunters, R_c
        /// from a few cells to past a window's 63 (the ceiling is made for whole-row
        /// neighbourhoods, which small boards have from small radii on).
        #[test]
        fn the_gain_ceiling_bounds_every_cpm_gain(
            ((w, h), obstacles, hunters, seen, rc) in board_case(),
        ) {
            let (world, mut cache, starts) =
                random_board((w, h), &obstacles, &hunters, &seen, (rc, rc));
            for agent in 0..starts.len() as u32 {
                let mut rng = stream(1, Stream::Agent(agent));
                let mut ctx = DecisionCtx::new(&world, &mut cache, agent, &mut rng, false);
                let known = ctx.frontiers_within(rc);
                let Some(ceiling) = GainCeiling::new(&mut ctx, &known) else {
                    continue;
                };
                for &(z, d) in known.iter().filter(|&&(_, d)| d > 0.0) {
                    let n = ctx.frontier_neighbourhood(z, false);
                    let gain = n.jobs as f64 / (d * n.counters.max(1) as f64);
                    proptest::prop_assert!(
                        gain <= ceiling.at(d),
                        "hunter {} candidate {} at {}: gain {} above {}",
                        agent, z, d, gain, ceiling.at(d)
                    );
                }
            }
        }
    }

    proptest::proptest! {
        /// The candidates the gain bound sets aside change no choice: a decision without a
        /// trace gives the choice (and counts the candidates) a decision that scores every
        /// one, as for a trace, does. Window-sized and wide neighbourhoods (R_c past a window's
        /// 63 cells), open and obstructed boards (symmetric ones tie often), CPM and UPM
        /// decisions, one to four hunters, ties by index or drawn at random.
        #[test]
        fn candidates_set_aside_by_the_gain_bound_change_no_choice(
            ((w, h), obstacles, hunters, seen, rc) in board_case(),
            extra in proptest::sample::select(vec![0.0, 20.0, 60.0]),
            random_ties in proptest::bool::ANY,
        ) {
            let (mut world, mut cache, starts) =
                random_board((w, h), &obstacles, &hunters, &seen, (rc, rc + extra));
            if random_ties {
                // Ties drawn at random (M9.9): the tied set itself must be the same.
                world.teams[0].spec.ties = crate::model::TieBreak::Random;
            }
            for agent in 0..starts.len() as u32 {
                let mut pick = |detail: bool| {
                    let mut rng = stream(1, Stream::Agent(agent));
                    let mut ctx = DecisionCtx::new(&world, &mut cache, agent, &mut rng, detail);
                    let choice = ExpectedGain.choose(&mut ctx);
                    (choice, ctx.weighed())
                };
                let (bounded, scored_all) = (pick(false), pick(true));
                proptest::prop_assert_eq!(bounded, scored_all, "hunter {}", agent);
            }
        }
    }

    fn both_ways(world: &World, cache: &mut PathCache, agent: u32) -> Option<Choice> {
        let fast = decide(world, cache, agent);
        cache.bit_parallel = false;
        let slow = decide(world, cache, agent);
        cache.bit_parallel = true;
        assert_eq!(fast, slow, "the bit-parallel and plain searches must agree");
        fast
    }

    /// Two hunters on an open 9 × 3 board; hunter A at (1,1) knows the strip (1..4, 1),
    /// hunter B at (7,1) its own cell. 14 frontiers (MODEL M2.3).
    fn strip(rc: f64, ru: f64) -> (World, PathCache) {
        let (mut w, c) = world(
            grid(&["........."; 3]),
            &[p(1, 1), p(7, 1)],
            (rc, ru),
            &[],
            (30.0, 40.0),
        );
        reveal(&mut w, &[p(1, 1), p(2, 1), p(3, 1), p(4, 1), p(7, 1)]);
        assert_eq!(w.board.frontiers().len(), 14);
        (w, c)
    }

    #[test]
    fn m4_6_hunter_cpm_gain_is_lambda_over_distance_times_summed_cf() {
        // R_c = 3. For z = (1,0) at d = 1: N(z) = {(1,0), (0,1), (1,2), (2,0), (2,2), (3,0),
        // (4,0)}, λ = 7; CF is 1 for each but (4,0), which no hunter has within 3: ΣCF = 6.
        // EG = 7 / (1 · 6). (1,2) ties by symmetry at the same d; the smaller index wins (M4.7).
        let (w, mut c) = strip(3.0, 6.0);
        let choice = both_ways(&w, &mut c, 0).unwrap();
        assert_eq!(choice.job, JobTarget::Frontier(1));
        assert_eq!(choice.margin, Margin::Cpm);
        assert_eq!(choice.distance, 1.0);
        assert!((choice.gain - 7.0 / 6.0).abs() < 1e-12, "{}", choice.gain);
    }

    #[test]
    fn m4_5_neighbourhoods_and_m4_3_counters_count_every_hunter() {
        // z = (3,0): N(z) = {(1,0), (2,0), (2,2), (3,0), (3,2), (4,0), (4,2), (5,1)}, λ = 8;
        // CF: (4,0), (4,2) have none; (5,1) is within 3 of B only; the rest of A: ΣCF = 6.
        let (w, mut c) = strip(3.0, 6.0);
        let mut rng = stream(1, Stream::Agent(0));
        let mut ctx = DecisionCtx::new(&w, &mut c, 0, &mut rng, false);
        let n = ctx.frontier_neighbourhood(3, false);
        assert_eq!((n.jobs, n.counters), (8, 6));
        // With R_u = 6, CF + UF of (5,1) counts both hunters (d 4 and 2).
        let n = ctx.frontier_neighbourhood(9 + 5, true);
        // N((5,1)) within 3: (3,0), (3,2), (4,0), (4,2), (5,1), (6,1), (7,0), (7,2), (8,1).
        assert_eq!(n.jobs, 9);
        // Within 6 of A: (3,0) 3, (3,2) 3, (4,0) 4, (4,2) 4, (5,1) 4, (6,1) 5; of B: all but
        // (3,0) and (3,2) (5 each: also within 6). So every one counts B, six count A.
        assert_eq!(n.counters, 9 + 6);
    }

    #[test]
    fn m9_9_with_every_cpm_job_locked_by_others_the_upm_is_used() {
        // R_c = 1, R_u = 4; A's CPM frontiers (1,0), (0,1), (1,2) are locked by B. UPM:
        // z = (2,0) at d = 2 has N(z) = {(1,0), (2,0), (3,0)}, each within R_u of A only:
        // EG = 3 / (2 · 3) = 0.5 (M4.6 hunter UPM), tied with (2,2); the smaller index wins.
        let (mut w, mut c) = strip(1.0, 4.0);
        for cell in [1, 9, 19] {
            w.board.set_hold(
                cell,
                Some(Hold {
                    agent: 1,
                    status: HoldStatus::Locked,
                }),
            );
        }
        let choice = both_ways(&w, &mut c, 0).unwrap();
        assert_eq!(choice.job, JobTarget::Frontier(2));
        assert_eq!(choice.margin, Margin::Upm);
        assert!((choice.gain - 0.5).abs() < 1e-12, "{}", choice.gain);
    }

    #[test]
    fn m4_4_a_pending_job_in_the_cpm_may_be_taken_over_but_not_a_locked_one() {
        let (mut w, mut c) = strip(3.0, 6.0);
        w.board.set_hold(
            1,
            Some(Hold {
                agent: 1,
                status: HoldStatus::Pending,
            }),
        );
        assert_eq!(
            both_ways(&w, &mut c, 0).unwrap().job,
            JobTarget::Frontier(1),
            "takeover"
        );
        // Locked: (1,0) and its twin (1,2) are out; next best is (0,1): N = 5 frontiers, ΣCF 5,
        // d 1: EG 1, above (2,0)'s 8 / (2 · 7).
        w.board.set_hold(
            1,
            Some(Hold {
                agent: 1,
                status: HoldStatus::Locked,
            }),
        );
        w.board.set_hold(
            19,
            Some(Hold {
                agent: 1,
                status: HoldStatus::Locked,
            }),
        );
        let choice = both_ways(&w, &mut c, 0).unwrap();
        assert_eq!(choice.job, JobTarget::Frontier(9));
        assert!((choice.gain - 1.0).abs() < 1e-12);
    }

    #[test]
    fn m4_4_the_upm_offers_only_open_frontiers_and_the_agents_own() {
        // R_c = 1, R_u = 4. Every frontier locked by B: A finds nothing, near or far (the UPM's
        // search is then skipped, which must not hide what A may still select).
        let (mut w, mut c) = strip(1.0, 4.0);
        let locked = Some(Hold {
            agent: 1,
            status: HoldStatus::Locked,
        });
        for f in w.board.frontiers().to_vec() {
            w.board.set_hold(f, locked);
        }
        assert_eq!(both_ways(&w, &mut c, 0), None);
        // A's own pending job at (2,0), in its UPM (d = 2), is selectable again (M4.4) …
        w.board.set_hold(
            2,
            Some(Hold {
                agent: 0,
                status: HoldStatus::Pending,
            }),
        );
        let choice = both_ways(&w, &mut c, 0).unwrap();
        assert_eq!(
            (choice.job, choice.margin),
            (JobTarget::Frontier(2), Margin::Upm)
        );
        // … and so is an open one; one pending for B there is not (outside A's CPM).
        w.board.set_hold(2, None);
        assert_eq!(
            both_ways(&w, &mut c, 0).unwrap().job,
            JobTarget::Frontier(2)
        );
        w.board.set_hold(
            2,
            Some(Hold {
                agent: 1,
                status: HoldStatus::Pending,
            }),
        );
        assert_eq!(both_ways(&w, &mut c, 0), None);
    }

    /// Gatherers G1 at (0,2) and G2 at (9,2) on an open 10 × 5 map, R_c = 3, R_u = 6, μ = 0.5;
    /// tasks detected at (2,2), (3,2), (6,2); the board knows (2,4), whose frontiers are
    /// (1,4), (3,4) and (2,3).
    fn tasks_case() -> (World, PathCache) {
        let (mut w, c) = world(
            grid(&[".........."; 5]),
            &[],
            (10.0, 110.0),
            &[p(0, 2), p(9, 2)],
            (3.0, 6.0),
        );
        w.teams[0].spec.coordination = 0.5;
        reveal(&mut w, &[p(2, 4)]);
        for (x, y) in [(2, 2), (3, 2), (6, 2)] {
            let t = w.tasks.place(w.grid.index(p(x, y)).unwrap(), 0);
            w.tasks.detect(t, 0);
        }
        (w, c)
    }

    #[test]
    fn m4_6_gatherer_cpm_gain_with_coordination() {
        // z = (2,2) at d = 2: tasks within 3 are (2,2) and (3,2), κ = 2, each with CF 1 (G1
        // only): ΣCF = 2; frontiers within 3 on the board: all three, λ = 3.
        // EG = 2 / (2 · 2) · (1 + 0.5 · 3) = 1.25, above (3,2)'s 3 / (3 · 3) · (1 + 0.5 · 2).
        let (w, mut c) = tasks_case();
        let choice = both_ways(&w, &mut c, 0).unwrap();
        assert_eq!(choice.job, JobTarget::Task(0));
        assert_eq!((choice.margin, choice.distance), (Margin::Cpm, 2.0));
        assert!((choice.gain - 1.25).abs() < 1e-12, "{}", choice.gain);
    }

    #[test]
    fn m4_6_gatherer_upm_gain_and_m4_2_margin_bounds() {
        // G2's only CPM task (6,2) is locked by G1. (3,2) is at d = 6 = R_u: in the UPM
        // (M4.2); (2,2) at 7 is ignored. N((3,2)) = all three tasks; CF + UF: (2,2) G1 only,
        // (3,2) and (6,2) both: Σ = 5; λ = 2. EG = 3 / (6 · 5) · (1 + 0.5 · 2) = 0.2.
        let (mut w, mut c) = tasks_case();
        w.tasks.get_mut(2).hold = Some(Hold {
            agent: 0,
            status: HoldStatus::Locked,
        });
        let choice = both_ways(&w, &mut c, 1).unwrap();
        assert_eq!(choice.job, JobTarget::Task(1));
        assert_eq!((choice.margin, choice.distance), (Margin::Upm, 6.0));
        assert!((choice.gain - 0.2).abs() < 1e-12, "{}", choice.gain);
        // μ = 0 removes the coordination term: 3 / (6 · 5).
        w.teams[0].spec.coordination = 0.0;
        let choice = both_ways(&w, &mut c, 1).unwrap();
        assert!((choice.gain - 0.1).abs() < 1e-12, "{}", choice.gain);
    }

    #[test]
    fn m4_7_nothing_within_the_margins_means_no_choice() {
        let (w, mut c) = tasks_case();
        let (mut w2, mut c2) = (w.clone(), c.clone());
        // Move both gatherers' tasks out of reach: only (6,2) detected, gatherer 0 at d 6 > R_u?
        // (d = 6 = R_u is in the UPM), so use R_u = 5.
        w2.teams[0].spec.margins.uncertain = 5.0;
        w2.tasks.gather(0, 0);
        w2.tasks.gather(1, 0);
        assert_eq!(both_ways(&w2, &mut c2, 0), None);
        assert!(both_ways(&w, &mut c, 0).is_some());
    }
}
