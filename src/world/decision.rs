//! What a decision rule sees and what it returns.
//!
//! A [`Strategy`] is asked to [`Strategy::plan`] for an agent that holds no job and has no
//! step in flight: a job to hold, a flight to walk, or idleness. It reads the world through a
//! [`DecisionCtx`]: the board, the tasks, the agents, the selectability of jobs (MODEL M4.4),
//! their distances (M4.1), the counters CF/UF (M4.3), neighbourhoods (M4.5), and the shared
//! choices every rule may build on (the nearest jobs, M8.1; the agent's Voronoi part, M8.3).
//! The engine applies the plan (status, holds, paths, steps): rules differ only in what they
//! choose, which is what makes comparisons between them fair (MODEL M8).

use rand::RngExt;

use crate::kernel::Tick;
use crate::model::{CellIndex, DistanceKind, TieBreak};
use crate::rng::StreamRng;

use super::agents::{Agent, AgentId, JobTarget, Team};
use super::board::HoldStatus;
use super::cache::{MapKind, PathCache};
use super::paths::length_le;
use super::tasks::TaskId;
use super::trace::{Candidate, JobRef, Margin, Xy};
use super::World;

/// A decision rule, one instance per agent (so each may keep its own state and draws from its
/// agent's own random stream, MODEL M7.1).
pub trait Strategy: Send {
    /// The rule's name, as scenario files write it.
    fn name(&self) -> &str;

    /// What the agent of `ctx`, which holds no job and has no step in flight, does next.
    fn plan(&mut self, ctx: &mut DecisionCtx<'_>) -> Plan;
}

/// What a rule plans for its agent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Plan {
    /// Hold this job; the engine walks to it (MODEL M4.7, M5).
    Job(Choice),
    /// Walk this flight, holding no job; the engine asks again when it ends (MODEL M8.2).
    Flight(Flight),
    /// Stay idle until a change of the board wakes the agent (MODEL M5.7).
    Idle,
}

impl Plan {
    /// The chosen job, if the plan is one.
    pub fn job(self) -> Option<Choice> {
        match self {
            Plan::Job(c) => Some(c),
            _ => None,
        }
    }
}

impl From<Option<Choice>> for Plan {
    /// A job if there is one, else idleness: how the job-taking rules plan.
    fn from(choice: Option<Choice>) -> Plan {
        choice.map_or(Plan::Idle, Plan::Job)
    }
}

/// A straight walk (MODEL M8.2, M8.6): `steps` steps of `(dx, dy)`, each component one of
/// −1, 0 and 1. The engine ends it early at the grid's edge, at an obstacle of the agent's
/// planning map or at a bump.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Flight {
    pub dx: i32,
    pub dy: i32,
    pub steps: u32,
}

/// A chosen job.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Choice {
    pub job: JobTarget,
    /// In which margin the job was found: it becomes locked (CPM) or pending (UPM) (M4.7).
    pub margin: Margin,
    /// The distance to the job (M4.1).
    pub distance: f64,
    /// The rule's score of the job (the expected gain for `eg`), for traces.
    pub gain: f64,
}

impl Choice {
    /// A distance-only choice of `job` at distance `d`: in the CPM within `rc`, else the
    /// UPM, gain `1 / d` (the nearest-first rules of M8.1 and M8.3).
    pub fn by_distance(job: JobTarget, d: f64, rc: f64) -> Choice {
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
}

/// Sizes and counter sums of a neighbourhood (MODEL M4.5).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Neighbourhood {
    /// λ_z for frontiers, κ_z for tasks: jobs of the same kind within R_c, `z` included.
    pub jobs: u32,
    /// The counter sum over those jobs the gain of the margin asked for divides by (M4.6):
    /// Σ CF for a job in the CPM, Σ (CF + UF) for one in the UPM.
    pub counters: u32,
    /// λ_z of a task: frontiers within R_c on the board (0 for frontiers).
    pub frontiers: u32,
}

/// The world as one decision sees it.
pub struct DecisionCtx<'a> {
    world: &'a World,
    cache: &'a mut PathCache,
    agent: AgentId,
    rng: &'a mut StreamRng,
    candidates: Option<Vec<Candidate>>,
    /// How many candidates the rule has recorded (kept with or without detail: a measure).
    weighed: u32,
}

impl<'a> DecisionCtx<'a> {
    /// A context for `agent`'s decision. `detail` asks to record every candidate weighed.
    pub fn new(
        world: &'a World,
        cache: &'a mut PathCache,
        agent: AgentId,
        rng: &'a mut StreamRng,
        detail: bool,
    ) -> Self {
        cache.memo.clear();
        cache.counts.new_decision();
        DecisionCtx {
            world,
            cache,
            agent,
            rng,
            candidates: detail.then(Vec::new),
            weighed: 0,
        }
    }

    pub fn world(&self) -> &World {
        self.world
    }

    pub fn now(&self) -> Tick {
        self.world.now
    }

    /// The deciding agent.
    pub fn agent(&self) -> &Agent {
        &self.world.agents[self.agent as usize]
    }

    /// The deciding agent's team.
    pub fn team(&self) -> &Team {
        self.world.team_of(self.agent)
    }

    /// The deciding agent's own random stream (MODEL M7.1).
    pub fn rng(&mut self) -> &mut StreamRng {
        self.rng
    }

    /// One of `tied` (equal choices in increasing cell index) by the team's tie-break
    /// (MODEL M9.5, M4.7): the first, or a uniform draw from the agent's own stream. A single
    /// choice draws nothing, so the stream moves only where a tie is broken.
    pub fn break_tie<T: Copy>(&mut self, tied: &[T]) -> Option<T> {
        match (self.team().spec.ties, tied.len()) {
            (_, 0) => None,
            (TieBreak::Random, n) if n > 1 => Some(tied[self.rng.random_range(0..n)]),
            _ => Some(tied[0]),
        }
    }

    /// The tasks the team's protocol assigned to the deciding agent, in assignment order.
    pub fn assigned(&self) -> &[TaskId] {
        &self.world.assigned[self.agent as usize]
    }

    /// The team's certainty and uncertainty radii.
    pub fn margins(&self) -> (f64, f64) {
        let m = self.team().spec.margins;
        (m.certain, m.uncertain)
    }

    /// Whether a trace asked to see every candidate.
    pub fn wants_candidates(&self) -> bool {
        self.candidates.is_some()
    }

    /// Records a candidate the rule weighed (kept only when the trace asked for detail; always
    /// counted, for the decision measures of `world::measures`).
    pub fn record(&mut self, job: JobTarget, margin: Margin, distance: f64, gain: f64) {
        self.weighed += 1;
        if let Some(c) = self.candidates.as_mut() {
            let job = match job {
                JobTarget::Frontier(cell) => JobRef::Frontier(Xy::of(&self.world.grid, cell)),
                JobTarget::Task(t) => JobRef::Task(t),
            };
            c.push(Candidate {
                job,
                margin,
                distance,
                gain,
            });
        }
    }

    /// Counts a candidate the rule weighed and set aside without its full score, as one that
    /// cannot win (only when no trace asked to see every candidate, which wants its score).
    pub fn pass_over(&mut self) {
        debug_assert!(
            self.candidates.is_none(),
            "a traced candidate needs its score"
        );
        self.weighed += 1;
    }

    /// How many candidates the rule has recorded in this decision.
    pub fn weighed(&self) -> u32 {
        self.weighed
    }

    /// The recorded candidates.
    pub fn take_candidates(&mut self) -> Option<Vec<Candidate>> {
        self.candidates.take()
    }

    /// Frontiers within `radius` of the deciding agent, with their distances. Distances to
    /// frontiers are taken on the board (MODEL M4.1); unreachable frontiers are absent (M9.10).
    pub fn frontiers_within(&mut self, radius: f64) -> Vec<(CellIndex, f64)> {
        let mut out = self.frontiers_on_board(radius);
        if let Some(reachable) = self.true_reachable() {
            out.retain(|&(f, _)| reachable(f));
        }
        out
    }

    /// M9.10 for agents that walk to frontiers on the true map (a scenario option): a frontier
    /// that no path on the true map reaches is not selectable. `None` when the agent walks on
    /// the board, where every frontier a board search finds is reachable.
    fn true_reachable(&mut self) -> Option<impl Fn(CellIndex) -> bool + 'static> {
        if self.world.frontier_path_map(self.agent) != MapKind::True {
            return None;
        }
        let maps = self.world.maps();
        let pos = self.agent().pos;
        let labels: std::rc::Rc<[u32]> = self.cache.regions(&maps, MapKind::True).into();
        let mine = labels[pos as usize];
        Some(move |c: CellIndex| mine != u32::MAX && labels[c as usize] == mine)
    }

    fn frontiers_on_board(&mut self, radius: f64) -> Vec<(CellIndex, f64)> {
        let maps = self.world.maps();
        let me = self.agent();
        let (id, pos) = (me.id, me.pos);
        let board = &self.world.board;
        // One cached bit-parallel reach set and its members' distances (the layers of a window
        // search, or the distances a whole-row set keeps, shared with the agent's own set).
        if let Some(r) = self.cache.fast_radius(radius) {
            return self
                .cache
                .members(&maps, MapKind::Board, pos, r, board.frontier_bits());
        }
        if board.frontiers().len() * 4 < (radius * radius).min(1e12) as usize {
            // Few frontiers: look each up rather than list the whole disc.
            let mut out: Vec<(CellIndex, f64)> = Vec::new();
            for &f in board.frontiers() {
                let d = self
                    .cache
                    .agent_distance(&maps, MapKind::Board, id, pos, f, radius);
                if d.is_finite() && length_le(d, radius) {
                    out.push((f, d));
                }
            }
            out.sort_unstable_by_key(|&(f, _)| f);
            out
        } else {
            let mut out: Vec<(CellIndex, f64)> = self
                .cache
                .agent_reach(&maps, MapKind::Board, id, pos, radius)
                .into_iter()
                .filter(|&(c, _)| board.is_frontier(c))
                .collect();
            out.sort_unstable_by_key(|&(c, _)| c);
            out
        }
    }

    /// The nearest selectable frontiers within `radius` (MODEL M8.1): every one at the
    /// smallest board distance, with that distance, in increasing cell index.
    pub fn nearest_frontiers(&mut self, radius: f64) -> Vec<(CellIndex, f64)> {
        let (rc, _) = self.margins();
        if self.cache.metric() == DistanceKind::Euclidean {
            // Not shortest-first on the board: take the frontiers within reach and the least.
            let all: Vec<(CellIndex, f64)> = self
                .frontiers_within(radius)
                .into_iter()
                .filter(|&(f, d)| d > 0.0 && self.frontier_selectable(f, length_le(d, rc)))
                .collect();
            return least(all);
        }
        let reachable = self.true_reachable();
        let maps = self.world.maps();
        let (me, pos) = (self.agent, self.agent().pos);
        let board = &self.world.board;
        let mut found =
            self.cache
                .search_sources(&maps, MapKind::Board, &[pos], radius, |c, d, _| {
                    d > 0.0
                        && board.is_frontier(c)
                        && selectable(board.hold(c), me, length_le(d, rc))
                        && reachable.as_ref().is_none_or(|r| r(c))
                });
        found.sort_unstable_by_key(|f| f.0);
        found
    }

    /// The nearest selectable detected tasks within `radius` on the agent's task map (M8.1).
    pub fn nearest_tasks(&mut self, radius: f64) -> Vec<(TaskId, f64)> {
        let (rc, _) = self.margins();
        let all: Vec<(TaskId, f64)> = self
            .tasks_within(radius)
            .into_iter()
            .filter(|&(t, d)| d > 0.0 && self.task_selectable(t, length_le(d, rc)))
            .collect();
        let tasks = &self.world.tasks;
        let best = least(all.iter().map(|&(t, d)| (tasks.get(t).cell, d)).collect());
        best.iter()
            .map(|&(cell, d)| (tasks.at(cell).expect("a live task"), d))
            .collect()
    }

    /// The frontiers of the deciding hunter's own part (MODEL M8.3): the Voronoi cells of the
    /// team's current positions in board distance, ties to the lower id. Returns the nearest
    /// selectable ones of its part, with their distance (not bounded by the margins, M8.6).
    pub fn nearest_own_frontiers(&mut self) -> Vec<(CellIndex, f64)> {
        let (rc, _) = self.margins();
        let maps = self.world.maps();
        let team = self.team();
        let sources: Vec<CellIndex> = team
            .members()
            .map(|a| self.world.agents[a as usize].pos)
            .collect();
        let mine = self.agent - team.first;
        let reachable = self.true_reachable();
        let (me, board) = (self.agent, &self.world.board);
        let mut found = self.cache.search_sources(
            &maps,
            MapKind::Board,
            &sources,
            f64::INFINITY,
            |c, d, owner| {
                owner == mine
                    && d > 0.0
                    && board.is_frontier(c)
                    && selectable(board.hold(c), me, length_le(d, rc))
                    && reachable.as_ref().is_none_or(|r| r(c))
            },
        );
        found.sort_unstable_by_key(|f| f.0);
        found
    }

    /// The distance from the deciding agent to task `t` on its task map (M4.1), unbounded.
    pub fn task_distance(&mut self, t: TaskId) -> f64 {
        let maps = self.world.maps();
        let kind = self.world.task_map(self.agent);
        let (me, pos) = (self.agent, self.agent().pos);
        let cell = self.world.tasks.get(t).cell;
        self.cache
            .agent_distance(&maps, kind, me, pos, cell, f64::INFINITY)
    }

    /// Detected tasks within `radius` of the deciding agent on its team's planning map.
    pub fn tasks_within(&mut self, radius: f64) -> Vec<(TaskId, f64)> {
        let maps = self.world.maps();
        let kind = self.world.task_map(self.agent);
        let me = self.agent();
        let (id, pos) = (me.id, me.pos);
        let mut out = Vec::new();
        for &t in self.world.tasks.detected() {
            let cell = self.world.tasks.get(t).cell;
            let d = self
                .cache
                .agent_distance(&maps, kind, id, pos, cell, radius);
            if d.is_finite() && length_le(d, radius) {
                out.push((t, d));
            }
        }
        out
    }

    /// Whether the deciding agent may select the frontier job at `cell` (MODEL M4.4): open,
    /// its own, or pending for another agent and within its own CPM.
    pub fn frontier_selectable(&self, cell: CellIndex, in_cpm: bool) -> bool {
        selectable(self.world.board.hold(cell), self.agent, in_cpm)
    }

    /// Whether some frontier of the board is selectable outside the deciding agent's CPM
    /// (MODEL M4.4: open, or held by the agent itself), at any distance.
    pub fn any_frontier_selectable_in_upm(&self) -> bool {
        let board = &self.world.board;
        board
            .frontiers()
            .iter()
            .any(|&f| selectable(board.hold(f), self.agent, false))
    }

    /// Whether the deciding agent may select task `t` (MODEL M4.4).
    pub fn task_selectable(&self, t: TaskId, in_cpm: bool) -> bool {
        selectable(self.world.tasks.get(t).hold, self.agent, in_cpm)
    }

    /// CF and CF + UF of a job cell (MODEL M4.3): how many agents of the deciding agent's team
    /// have it within R_c, and within R_u. `both` computes the second (else it is 0).
    fn counters(&mut self, cell: CellIndex, frontier: bool, both: bool) -> (u32, u32) {
        if let Some(c) = self.cache.memo.get(cell, frontier, both) {
            return c;
        }
        let (rc, ru) = self.margins();
        let maps = self.world.maps();
        // Distances to frontiers are board distances; to tasks, on the team's planning map.
        let kind = if frontier {
            MapKind::Board
        } else {
            self.world.task_map(self.agent)
        };
        let w = self.world.grid.width() as i64;
        let (cx, cy) = (cell as i64 % w, cell as i64 / w);
        let team = self.team().members();
        let reach = if both { ru } else { rc };
        let (mut cf, mut cfuf) = (0, 0);
        for a in team {
            let pos = self.world.agents[a as usize].pos;
            let (ax, ay) = (pos as i64 % w, pos as i64 / w);
            // Chebyshev distance is a lower bound of path length under both move models.
            let cheb = (ax - cx).abs().max((ay - cy).abs()) as f64;
            if !length_le(cheb, reach) {
                continue;
            }
            let d = self.cache.agent_distance(&maps, kind, a, pos, cell, reach);
            if length_le(d, rc) {
                cf += 1;
            }
            if both && length_le(d, ru) {
                cfuf += 1;
            }
        }
        self.cache.memo.set(cell, frontier, both, (cf, cfuf));
        (cf, cfuf)
    }

    /// The neighbourhood of frontier `z` (MODEL M4.5): frontiers within R_c of it on the board,
    /// and the sum of their counters for a candidate in the UPM (`upm`: CF + UF) or the CPM.
    pub fn frontier_neighbourhood(&mut self, z: CellIndex, upm: bool) -> Neighbourhood {
        let (rc, _) = self.margins();
        if let Some(r) = self.cache.fast_radius(rc) {
            return self.fast_neighbourhood(MapKind::Board, z, r, upm, true);
        }
        let maps = self.world.maps();
        let ball = self.cache.ball(&maps, MapKind::Board, z, rc);
        let mut n = Neighbourhood::default();
        for &(p, _) in ball.iter() {
            if self.world.board.is_frontier(p) {
                n.jobs += 1;
                let (cf, cfuf) = self.counters(p, true, upm);
                n.counters += if upm { cfuf } else { cf };
            }
        }
        n
    }

    /// Whether a bound that sets a frontier candidate aside before its counter sum pays (see
    /// [`Self::frontier_neighbourhood_if`]): with bit-parallel sets, for a candidate in the CPM
    /// (the deciding agent's share is an intersection of two sets of radius R_c), and in the
    /// UPM only when the neighbourhoods are whole rows, whose sums cost a whole-grid
    /// intersection an agent (with windows the share, over the agent's whole-row B(R_u), would
    /// cost more than the sum it may spare).
    pub fn gain_bound_pays(&self, upm: bool) -> bool {
        let (rc, _) = self.margins();
        self.cache
            .fast_radius(rc)
            .is_some_and(|r| !upm || self.cache.whole_rows(r))
    }

    /// Whether a bound on a CPM candidate's gain by its distance alone, before its
    /// neighbourhood, pays: with bit-parallel sets whose neighbourhoods are whole rows (a
    /// search over the grid each; with windows it would set aside a few candidates in a
    /// hundred).
    pub fn gain_ceiling_pays(&self) -> bool {
        let (rc, _) = self.margins();
        self.cache
            .fast_radius(rc)
            .is_some_and(|r| self.cache.whole_rows(r))
    }

    /// [`PathCache::fast_radius`]: the integer radius of bit-parallel reach sets for a margin.
    pub fn fast_radius(&self, radius: f64) -> Option<u32> {
        self.cache.fast_radius(radius)
    }

    /// [`Self::frontier_neighbourhood`] for a rule that needs it only when `keep(λ_z, own)`
    /// holds, `own` being the deciding agent's own share of the counter sum (|N(z) ∩ B(R_c)|
    /// of its own set, or B(R_u) with `upm`), which the sum is at least: `None`, the sum not
    /// taken, when it does not. Always the neighbourhood where the sets are not bit-parallel.
    pub fn frontier_neighbourhood_if(
        &mut self,
        z: CellIndex,
        upm: bool,
        keep: impl FnOnce(u32, u32) -> bool,
    ) -> Option<Neighbourhood> {
        let (rc, ru) = self.margins();
        let (Some(r), Some(set_r)) = (
            self.cache.fast_radius(rc),
            self.cache.fast_radius(if upm { ru } else { rc }),
        ) else {
            return Some(self.frontier_neighbourhood(z, upm));
        };
        let (maps, pos) = (self.world.maps(), self.agent().pos);
        let own_set = self.cache.reach(&maps, MapKind::Board, pos, set_r);
        self.fast_neighbourhood_if(MapKind::Board, z, r, upm, true, Some(&own_set), keep)
    }

    /// Neighbourhood sums with bit-parallel reach sets (4-connected path lengths): the jobs are
    /// the cells of `jobs` within `r` steps of `z` on `kind`; Σ CF(p) = Σ over the team's
    /// agents a of |N(z) ∩ B_a(R_c)|, or Σ (CF + UF) likewise with B_a(R_u) when `upm`.
    /// Agents too far to reach any job of N(z) are skipped (Chebyshev distance bounds path
    /// length from below).
    fn fast_neighbourhood(
        &mut self,
        kind: MapKind,
        z: CellIndex,
        r: u32,
        upm: bool,
        frontiers: bool,
    ) -> Neighbourhood {
        self.fast_neighbourhood_if(kind, z, r, upm, frontiers, None, |_, _| true)
            .expect("kept")
    }

    /// [`Self::fast_neighbourhood`] when `keep(|N(z)|, |N(z) ∩ own|)` holds (0 for the second
    /// without `own`), else `None` (the sums not taken).
    #[allow(clippy::too_many_arguments)]
    fn fast_neighbourhood_if(
        &mut self,
        kind: MapKind,
        z: CellIndex,
        r: u32,
        upm: bool,
        frontiers: bool,
        own: Option<&super::bits::Reach>,
        keep: impl FnOnce(u32, u32) -> bool,
    ) -> Option<Neighbourhood> {
        let maps = self.world.maps();
        let jobs = if frontiers {
            self.world.board.frontier_bits()
        } else {
            self.world.tasks.detected_bits()
        };
        let (nz, n_jobs, n_own) = self
            .cache
            .masked_reach_counted(&maps, kind, z, r, jobs, own);
        let n = keep(n_jobs, n_own).then(|| self.sum_over(&nz, n_jobs, kind, z, r, upm, frontiers));
        self.cache.recycle(nz);
        n
    }

    /// The sums of [`Self::fast_neighbourhood`] over the jobs `nz` of a neighbourhood (`jobs`
    /// of them).
    #[allow(clippy::too_many_arguments)]
    fn sum_over(
        &mut self,
        nz: &super::bits::Reach,
        jobs: u32,
        kind: MapKind,
        z: CellIndex,
        r: u32,
        upm: bool,
        frontiers: bool,
    ) -> Neighbourhood {
        let (_, ru) = self.margins();
        let mut n = Neighbourhood {
            jobs,
            ..Neighbourhood::default()
        };
        if n.jobs == 0 {
            return n;
        }
        if !upm {
            n.counters = self.counted_sum(kind, z, r, r, nz);
            return n;
        }
        // Wide R_u (the paper's 110) sets are whole rows, one layer-free bit-parallel search
        // per agent position, a fraction of a plain search.
        match self.cache.fast_radius(ru) {
            Some(rb) => n.counters = self.counted_sum(kind, z, r, rb, nz),
            None => {
                let mut cells = Vec::new();
                nz.for_each_cell(self.world.grid.width(), |c| cells.push(c));
                for p in cells {
                    n.counters += self.counters(p, frontiers, true).1;
                }
            }
        }
        n
    }

    /// Σ over the team's agents a of |`nz` ∩ B_a(`set_r`)|, `nz` lying within `nz_r` steps of
    /// `z` on `kind`: read from the team's kept counts ([`super::counts::SetCounts::sum_near`]).
    fn counted_sum(
        &mut self,
        kind: MapKind,
        z: CellIndex,
        nz_r: u32,
        set_r: u32,
        nz: &super::bits::Reach,
    ) -> u32 {
        self.with_team_counts(kind, set_r, |counts, agents, epoch, sets| {
            counts.sum_near(agents, z, nz_r, set_r, nz, epoch, |_, p| sets.get(p))
        })
    }

    /// CF(p) (MODEL M4.3) of each of `cells`, frontiers within R_c of the deciding agent on
    /// the board, from the team's kept counts of sets of radius R_c
    /// ([`super::counts::SetCounts::per_cell`]); `None` where the sets are not
    /// bit-parallel.
    pub fn frontier_counters_near(&mut self, cells: &[(CellIndex, f64)]) -> Option<Vec<u32>> {
        let (rc, _) = self.margins();
        let r = self.cache.fast_radius(rc)?;
        let pos = self.agent().pos;
        Some(
            self.with_team_counts(MapKind::Board, r, |counts, agents, epoch, sets| {
                counts.sync_near(agents, pos, r, r, epoch, |_, p| sets.get(p));
                let per_cell = counts.per_cell();
                cells.iter().map(|&(c, _)| per_cell[c as usize]).collect()
            }),
        )
    }

    /// How many frontiers of the board lie within R_c of the deciding agent, and the Manhattan
    /// distances from it of the others (which bound their path lengths from below), for where
    /// the agent's set of radius R_c is whole rows; `None` elsewhere.
    pub fn frontiers_around(&mut self) -> Option<(u32, Vec<u32>)> {
        let (rc, _) = self.margins();
        let r = self.cache.fast_radius(rc)?;
        let (maps, pos) = (self.world.maps(), self.agent().pos);
        let own = self.cache.reach(&maps, MapKind::Board, pos, r);
        let super::bits::Reach::Rows(own) = &*own else {
            return None;
        };
        let frontiers = self.world.board.frontier_bits();
        let w = self.world.grid.width() as i64;
        let (x, y) = (pos as i64 % w, pos as i64 / w);
        let mut outside = Vec::new();
        frontiers.for_each_minus(own, |c| {
            outside.push(((c as i64 % w - x).abs() + (c as i64 / w - y).abs()) as u32)
        });
        Some((frontiers.count_and(own), outside))
    }

    /// `read` applied to the team's kept counts of sets of radius `set_r` on `kind`, with the
    /// team's agents (index in the team, position), the decision's number and the agents'
    /// sets.
    fn with_team_counts<T>(
        &mut self,
        kind: MapKind,
        set_r: u32,
        read: impl FnOnce(
            &mut super::counts::SetCounts,
            TeamPositions<'_>,
            u64,
            &mut TeamSets<'_, '_>,
        ) -> T,
    ) -> T {
        let maps = self.world.maps();
        let team = self.team();
        let (first, members) = (team.first, team.members());
        let grid = &self.world.grid;
        let epoch = self.cache.counts.decision();
        // Out of the cache while its sets are fetched into it (both live in the cache).
        let mut counts = std::mem::take(&mut self.cache.counts);
        let agents = TeamPositions {
            agents: &self.world.agents,
            first,
            members: members.clone(),
        };
        let windows = !self.cache.whole_rows(set_r);
        let mut sets = TeamSets {
            cache: &mut *self.cache,
            maps: &maps,
            kind,
            r: set_r,
        };
        let out = read(
            counts.of(
                (first, kind, set_r),
                grid.width(),
                grid.len(),
                members.len(),
                windows,
            ),
            agents,
            epoch,
            &mut sets,
        );
        self.cache.counts = counts;
        out
    }

    /// The neighbourhood of task `z` (MODEL M4.5): detected tasks within R_c of it on the team's
    /// planning map with their counter sum (CF + UF with `upm`, else CF), and the frontiers
    /// within R_c on the board (λ_z).
    pub fn task_neighbourhood(&mut self, z: TaskId, upm: bool) -> Neighbourhood {
        let (rc, _) = self.margins();
        let kind = self.world.task_map(self.agent);
        let cell = self.world.tasks.get(z).cell;
        if let Some(r) = self.cache.fast_radius(rc) {
            let mut n = self.fast_neighbourhood(kind, cell, r, upm, false);
            let maps = self.world.maps();
            n.frontiers = self
                .cache
                .reach(&maps, MapKind::Board, cell, r)
                .masked(self.world.board.frontier_bits())
                .len();
            return n;
        }
        let maps = self.world.maps();
        let mut n = Neighbourhood::default();
        let near_tasks: Vec<CellIndex> = {
            let ball = self.cache.ball(&maps, kind, cell, rc);
            let tasks = &self.world.tasks;
            ball.iter()
                .filter(|&&(c, _)| tasks.at(c).is_some_and(|t| tasks.get(t).is_detected()))
                .map(|&(c, _)| c)
                .collect()
        };
        for c in near_tasks {
            n.jobs += 1;
            let (cf, cfuf) = self.counters(c, false, upm);
            n.counters += if upm { cfuf } else { cf };
        }
        let frontier_ball = self.cache.ball(&maps, MapKind::Board, cell, rc);
        n.frontiers = frontier_ball
            .iter()
            .filter(|&&(c, _)| self.world.board.is_frontier(c))
            .count() as u32;
        n
    }
}

/// The entries of smallest length (lengths within the tolerance are equal), in increasing
/// cell index.
fn least(mut all: Vec<(CellIndex, f64)>) -> Vec<(CellIndex, f64)> {
    let min = all.iter().map(|c| c.1).fold(f64::INFINITY, f64::min);
    all.retain(|c| super::paths::length_eq(c.1, min));
    all.sort_unstable_by_key(|c| c.0);
    all
}

/// MODEL M4.4: open; held by `me`; or pending for another and within `me`'s CPM.
fn selectable(hold: Option<super::board::Hold>, me: AgentId, in_cpm: bool) -> bool {
    match hold {
        None => true,
        Some(h) if h.agent == me => true,
        Some(h) => in_cpm && h.status == HoldStatus::Pending,
    }
}

/// Picks the best of scored candidates (MODEL M4.7, M9.9): the highest score, scores within a
/// relative 1e-12 of the best counting as equal; then the smaller distance (lengths within
/// 1e-9 relative equal); then the smaller cell index.
pub fn best_candidate<T: Copy>(
    cands: &[(T, CellIndex, f64, f64)],
) -> Option<(T, CellIndex, f64, f64)> {
    best_candidates(cands).first().copied()
}

/// Every candidate tied for best by score and then distance (as [`best_candidate`] weighs
/// them), in increasing cell index: what a tie-break chooses among (MODEL M9.5).
pub fn best_candidates<T: Copy>(
    cands: &[(T, CellIndex, f64, f64)],
) -> Vec<(T, CellIndex, f64, f64)> {
    let best = cands.iter().map(|c| c.3).fold(f64::NEG_INFINITY, f64::max);
    if cands.is_empty() {
        return Vec::new();
    }
    let threshold = if best.is_infinite() {
        best
    } else {
        best * (1.0 - 1e-12)
    };
    let tied = cands.iter().filter(|c| c.3 >= threshold);
    let nearest = tied.clone().map(|c| c.2).fold(f64::INFINITY, f64::min);
    let mut out: Vec<_> = tied
        .filter(|c| super::paths::length_eq(c.2, nearest) || c.2 <= nearest)
        .copied()
        .collect();
    // Stable: equal cells keep their order, as `min_by_key` took the first.
    out.sort_by_key(|c| c.1);
    out
}

/// A team's agents as (index in the team, position), for its kept counts.
struct TeamPositions<'a> {
    agents: &'a [Agent],
    first: AgentId,
    members: std::ops::Range<AgentId>,
}

impl Iterator for TeamPositions<'_> {
    type Item = (usize, CellIndex);

    fn next(&mut self) -> Option<(usize, CellIndex)> {
        let a = self.members.next()?;
        Some(((a - self.first) as usize, self.agents[a as usize].pos))
    }
}

/// The reach sets of one radius on one map of a team's agents, from the cache.
struct TeamSets<'c, 'm> {
    cache: &'c mut PathCache,
    maps: &'c super::cache::Maps<'m>,
    kind: MapKind,
    r: u32,
}

impl TeamSets<'_, '_> {
    fn get(&mut self, pos: CellIndex) -> std::rc::Rc<super::bits::Reach> {
        self.cache.reach(self.maps, self.kind, pos, self.r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn best_candidates_are_the_score_and_distance_ties_in_cell_order() {
        // (payload, cell, distance, gain): 0 and 3 tie on gain and distance; 1 is farther;
        // 2 scores less. The first of the ties is `best_candidate`'s answer (M4.7, M9.9).
        let c = [
            (0, 9, 2.0, 0.5),
            (1, 4, 3.0, 0.5),
            (2, 1, 2.0, 0.25),
            (3, 7, 2.0 * (1.0 + 1e-12), 0.5 * (1.0 - 1e-13)),
        ];
        let tied: Vec<i32> = best_candidates(&c).iter().map(|t| t.0).collect();
        assert_eq!(tied, vec![3, 0]);
        assert_eq!(best_candidate(&c).map(|t| t.0), Some(3));
        assert!(best_candidates::<i32>(&[]).is_empty());
    }

    #[test]
    fn ties_go_to_the_nearer_then_the_smaller_cell_index() {
        // (payload, cell, distance, gain)
        let c = [
            (0, 9, 2.0, 0.5),
            (1, 4, 3.0, 0.5),
            (2, 7, 2.0, 0.5 * (1.0 - 1e-13)),
        ];
        assert_eq!(
            best_candidate(&c).unwrap().0,
            2,
            "gains within 1e-12 tie; d 2 beats 3; cell 7 beats 9"
        );
        let c = [(0, 9, 2.0, 0.5), (1, 4, 3.0, 0.6)];
        assert_eq!(
            best_candidate(&c).unwrap().0,
            1,
            "a clearly higher gain wins"
        );
        let none: [(u8, u32, f64, f64); 0] = [];
        assert!(best_candidate(&none).is_none());
    }

    #[test]
    fn selectability_follows_m4_4() {
        use super::super::board::Hold;
        let pending = Some(Hold {
            agent: 1,
            status: HoldStatus::Pending,
        });
        let locked = Some(Hold {
            agent: 1,
            status: HoldStatus::Locked,
        });
        assert!(selectable(None, 0, false));
        assert!(selectable(locked, 1, false), "own job");
        assert!(
            !selectable(locked, 0, true),
            "never a job locked by another"
        );
        assert!(selectable(pending, 0, true), "takeover from within the CPM");
        assert!(!selectable(pending, 0, false), "no takeover from the UPM");
    }
}
