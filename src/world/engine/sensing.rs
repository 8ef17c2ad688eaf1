//! What changes the board and the tasks (MODEL M2.4, M3.2–M3.5): sensing, gathering and
//! spawning.

use super::*;

impl Mission {
    /// MODEL M2.4, M9.3: observe the footprint in cell-index order; tasks seen for the first
    /// time are detected together in one detection event at the current tick. Gatherers
    /// given a sensor reveal cells but detect no task (M3.2; the platform's gatherers too).
    pub(super) fn sense(&mut self, a: AgentId, _sink: &mut dyn Sink<Event>) -> bool {
        let now = self.world.now;
        let pos = self.world.agents[a as usize].pos;
        let mut observed = std::mem::take(&mut self.observed);
        observed.clear();
        let team = self.world.agents[a as usize].team;
        self.world.teams[team]
            .sensor
            .as_ref()
            .expect("sensing agent")
            .observe(&self.world.grid, pos, &mut observed);
        let detects = self.world.teams[team].hunts();
        let mut seen = Vec::new();
        for &q in &observed {
            self.observe_cell(q, now);
            if let Some(t) = self.world.tasks.at(q).filter(|_| detects) {
                // A team protocol may have its agents ignore some tasks.
                let ignored = self.ignores(a, t);
                let task = self.world.tasks.get_mut(t);
                if task.seen_by.is_none() && !ignored {
                    task.seen_by = Some(a);
                    seen.push(t);
                }
            }
        }
        self.observed = observed;
        if seen.is_empty() {
            return false;
        }
        let id = self.detections.len() as u32;
        self.detections.push((a, seen));
        self.sched
            .schedule(Key::Detection(id), now)
            .expect("a detection is scheduled now");
        true
    }

    /// A cell takes its true state and last-seen time `now` (M2.4), with a new decay (M3.5).
    pub(super) fn observe_cell(&mut self, q: CellIndex, now: Tick) {
        let truth = if self.world.grid.is_free(q) {
            Known::Free
        } else {
            Known::Obstacle
        };
        self.world.board.touch(q, now);
        let change = self.world.board.set_known(q, truth);
        if change.new_frontiers > 0 {
            self.wake_hunters = true;
        }
        if let (Some(d), Some(lane)) = (self.world.decay, self.decay_lane) {
            self.sched
                .schedule_lane(lane, q as usize, now + d)
                .expect("decays are scheduled in time order");
        }
    }

    /// MODEL M3.3, M3.4: the gatherer is credited, the task leaves, a new one is placed.
    pub(super) fn gather(&mut self, a: AgentId, t: TaskId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let detected_at = self.world.tasks.get(t).detected_at.unwrap_or(now);
        self.world.tasks.gather(t, now);
        self.gather_delays.push(now - detected_at);
        self.tasks_gathered += 1;
        let agent = &mut self.world.agents[a as usize];
        agent.tasks += 1;
        if agent.job.is_some_and(|j| j.target == JobTarget::Task(t)) {
            agent.job = None;
        }
        self.cache.drop_plan(a);
        sink.record(now, &Event::Gather { agent: a, task: t });
        if self.world.respawn {
            self.respawn(sink);
        }
        self.world.assigned[a as usize].retain(|&q| q != t);
        self.with_protocol(sink, |p, ops| p.on_gathered(ops, a, t));
    }

    /// A new task uniformly on a free cell that is unknown on the board and holds no task
    /// and no agent; any free cell without task or agent if none is unknown; none if neither.
    pub(super) fn respawn(&mut self, sink: &mut dyn Sink<Event>) {
        let mut pool = std::mem::replace(&mut self.spawn_pool, BitRows::new(1, 1, false));
        let taken: Vec<CellIndex> = (self.world.agents.iter().map(|a| a.pos))
            .chain(self.world.tasks.live_cells())
            .collect();
        let n = spawn_pool(
            &mut pool,
            self.world.board.unknown_bits(),
            &self.free_bits,
            &taken,
        );
        // The draw is over the pool's size and picks by rank in cell order, as M3.4 and the
        // golden traces fix it.
        let cell = (n > 0).then(|| {
            let k = self.task_rng.random_range(0..n as usize);
            pool.nth(k as u32).expect("a rank below the pool's size")
        });
        self.spawn_pool = pool;
        let Some(cell) = cell else {
            return;
        };
        let id = self.world.tasks.place(cell, self.world.now);
        sink.record(
            self.world.now,
            &Event::Spawn {
                task: id,
                cell: self.xy(cell),
            },
        );
    }
}

/// Fills `pool` with the cells a task may respawn on (MODEL M3.4): the free cells that are
/// unknown on the board, or every free cell if none is, without the `taken` cells (agents and
/// live tasks); returns its size.
fn spawn_pool(pool: &mut BitRows, unknown: &BitRows, free: &BitRows, taken: &[CellIndex]) -> u32 {
    pool.assign_and(unknown, free);
    for &c in taken {
        pool.set(c, false);
    }
    let n = pool.count();
    if n > 0 {
        return n;
    }
    pool.assign_and(free, free);
    for &c in taken {
        pool.set(c, false);
    }
    pool.count()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The pool holds, rank by rank, the cells the list of allowed cells in increasing
        /// index held (the draw picks `pool[k]`), with its fallback to every free cell.
        #[test]
        fn the_spawn_pool_ranks_the_allowed_cells_in_cell_order(
            (w, h) in (1u32..150, 1u32..20),
            cells in proptest::collection::vec((any::<bool>(), proptest::bool::weighted(0.3)), 3000),
            taken in proptest::collection::vec(0u32..3000, 0..40),
        ) {
            let n = (w * h) as usize;
            let free = BitRows::from_fn(w, h, |c| cells[c as usize].0);
            let unknown = BitRows::from_fn(w, h, |c| cells[c as usize].1);
            let taken: Vec<CellIndex> = taken.into_iter().map(|c| c % n as u32).collect();
            let allowed = |c: CellIndex| free.get(c) && !taken.contains(&c);
            let mut plain: Vec<CellIndex> =
                (0..n as u32).filter(|&c| unknown.get(c) && allowed(c)).collect();
            if plain.is_empty() {
                plain = (0..n as u32).filter(|&c| allowed(c)).collect();
            }
            let mut pool = BitRows::new(1, 1, false);
            let size = spawn_pool(&mut pool, &unknown, &free, &taken);
            prop_assert_eq!(size as usize, plain.len());
            for (k, &c) in plain.iter().enumerate() {
                prop_assert_eq!(pool.nth(k as u32), Some(c));
            }
            prop_assert_eq!(pool.nth(size), None);
        }
    }
}
