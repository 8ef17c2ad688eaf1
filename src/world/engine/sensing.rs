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
        let grid = &self.world.grid;
        let mut occupied: Vec<CellIndex> = self.world.agents.iter().map(|a| a.pos).collect();
        occupied.sort_unstable();
        // Agents are few: test them last, on the cells that pass the cheap tests.
        let allowed = |c: CellIndex| {
            grid.is_free(c)
                && self.world.tasks.at(c).is_none()
                && occupied.binary_search(&c).is_err()
        };
        let unknown: Vec<CellIndex> = (0..grid.len() as CellIndex)
            .filter(|&c| self.world.board.known(c) == Known::Unknown && allowed(c))
            .collect();
        let pool = if unknown.is_empty() {
            (0..grid.len() as CellIndex)
                .filter(|&c| allowed(c))
                .collect()
        } else {
            unknown
        };
        if pool.is_empty() {
            return;
        }
        let cell = pool[self.task_rng.random_range(0..pool.len())];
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
