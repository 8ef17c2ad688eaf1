//! Plans and steps (MODEL M4.7, M5, M9.5, M9.6): asking a strategy for a plan, applying it
//! (a job, a flight, idleness), planning the next step, bumps, and stepping flights.

use super::*;
use crate::model::TieBreak;

impl Mission {
    /// MODEL M4.7 / M5.1 for an agent without a job.
    pub(super) fn decide(&mut self, a: AgentId, sink: &mut dyn Sink<Event>) {
        debug_assert!(self.world.agents[a as usize].job.is_none());
        // M4.6: a gatherer standing on a selectable task gathers it without a decision.
        if self.world.team_of(a).gathers() {
            let pos = self.world.agents[a as usize].pos;
            if let Some(t) = self.world.tasks.at(pos) {
                let task = self.world.tasks.get(t);
                let free = task
                    .hold
                    .is_none_or(|h| h.agent == a || h.status == HoldStatus::Pending);
                // A team protocol may restrict what its gatherers gather.
                let agreed = self.may_gather(a, t);
                if task.is_detected() && free && agreed {
                    self.gather(a, t, sink);
                }
            }
        }
        let detail = sink.wants_detail();
        let (plan, candidates, weighed) = {
            let mut ctx = DecisionCtx::new(
                &self.world,
                &mut self.cache,
                a,
                &mut self.rngs[a as usize],
                detail,
            );
            let plan = self.strategies[a as usize].plan(&mut ctx);
            (plan, ctx.take_candidates(), ctx.weighed())
        };
        let acted = !matches!(plan, Plan::Idle);
        self.world.agents[a as usize].tally.decision(weighed, acted);
        match plan {
            Plan::Job(choice) => self.take_job(a, choice, candidates, sink),
            Plan::Flight(flight) => self.start_flight(a, flight, sink),
            Plan::Idle => {
                self.world.agents[a as usize].flight = None;
                self.go_idle(a, sink);
            }
        }
    }

    /// Agent `a` has nothing to do: it waits, counting idle time from now if it was not idle
    /// already, until a board change wakes it.
    pub(super) fn go_idle(&mut self, a: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        self.world.agents[a as usize].idle_since.get_or_insert(now);
        sink.record(now, &Event::Idle { agent: a });
    }

    /// M9.6: whether a step from `pos` meets an obstacle the agent did not know of, in the next
    /// cell or, for a diagonal, the two cells it passes. Each such cell is observed and
    /// recorded as a bump.
    pub(super) fn bumps(
        &mut self,
        a: AgentId,
        pos: CellIndex,
        step: paths::Step,
        sink: &mut dyn Sink<Event>,
    ) -> bool {
        let now = self.world.now;
        let mut bumped = false;
        for c in step_cells(&self.world.grid, pos, step.to, step.diagonal) {
            if !self.world.grid.is_free(c) {
                self.observe_cell(c, now);
                sink.record(
                    now,
                    &Event::Bump {
                        agent: a,
                        cell: self.xy(c),
                    },
                );
                bumped = true;
            }
        }
        bumped
    }

    /// The agent starts the flight `f` its rule planned: it is no longer idle.
    pub(super) fn start_flight(&mut self, a: AgentId, f: Flight, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let agent = &mut self.world.agents[a as usize];
        agent.flight = Some(f);
        if let Some(since) = agent.idle_since.take() {
            agent.idle_ticks += now - since;
        }
        sink.record(
            now,
            &Event::Flight {
                agent: a,
                dx: f.dx,
                dy: f.dy,
                steps: f.steps,
            },
        );
    }

    /// The next step of the agent's flight (MODEL M9.6): a step off the grid or into an
    /// obstacle of its planning map ends the flight, and so does a bump (which marks the
    /// obstacle); its rule plans again at once. An agent boxed in on every side is idle after
    /// a bounded number of plans, until the board changes.
    pub(super) fn advance_flight(&mut self, a: AgentId, sink: &mut dyn Sink<Event>) {
        const MAX_PLANS: u32 = 64;
        let now = self.world.now;
        let kind = self.world.frontier_path_map(a);
        let mut plans = 0;
        loop {
            let Some(flight) = self.world.agents[a as usize].flight else {
                // A rule may plan a job when a flight ends.
                if self.world.agents[a as usize].job.is_some() {
                    return self.advance(a, sink);
                }
                return;
            };
            let pos = self.world.agents[a as usize].pos;
            let step = (flight.steps > 0)
                .then(|| self.flight_step(kind, pos, flight.dx, flight.dy))
                .flatten();
            let Some(step) = step else {
                // The flight is over or blocked: plan the next move now.
                self.world.agents[a as usize].flight = None;
                plans += 1;
                if plans > MAX_PLANS {
                    return self.go_idle(a, sink);
                }
                self.decide(a, sink);
                continue;
            };
            if self.bumps(a, pos, step, sink) {
                self.world.agents[a as usize].flight = Some(Flight { steps: 0, ..flight });
                continue;
            }
            let ticks = self.world.team_of(a).ticks(step);
            let agent = &mut self.world.agents[a as usize];
            agent.in_flight = Some(step);
            agent.flight = Some(Flight {
                steps: flight.steps - 1,
                ..flight
            });
            self.sched
                .schedule(Key::Arrival(a), now + ticks)
                .expect("arrivals are in the future");
            return;
        }
    }

    /// The step from `pos` in direction `(dx, dy)` if the planning map allows it (on the grid,
    /// not an obstacle, and for a diagonal both cells it passes open).
    pub(super) fn flight_step(
        &self,
        kind: MapKind,
        pos: CellIndex,
        dx: i32,
        dy: i32,
    ) -> Option<paths::Step> {
        let (w, h) = (
            self.world.grid.width() as i64,
            self.world.grid.height() as i64,
        );
        let (x, y) = ((pos % w as u32) as i64, (pos / w as u32) as i64);
        let (nx, ny) = (x + dx as i64, y + dy as i64);
        if nx < 0 || ny < 0 || nx >= w || ny >= h {
            return None;
        }
        let maps = self.world.maps();
        let cell = |cx: i64, cy: i64| (cy * w + cx) as CellIndex;
        let to = cell(nx, ny);
        let diagonal = dx != 0 && dy != 0;
        let open = maps.passable(kind, to)
            && (!diagonal
                || (maps.passable(kind, cell(nx, y)) && maps.passable(kind, cell(x, ny))));
        open.then_some(paths::Step { to, diagonal })
    }

    pub(super) fn take_job(
        &mut self,
        a: AgentId,
        choice: Choice,
        candidates: Option<Vec<crate::world::trace::Candidate>>,
        sink: &mut dyn Sink<Event>,
    ) {
        let now = self.world.now;
        let status = match choice.margin {
            Margin::Cpm => HoldStatus::Locked,
            Margin::Upm => HoldStatus::Pending,
        };
        let cell = match choice.job {
            JobTarget::Frontier(c) => c,
            JobTarget::Task(t) => self.world.tasks.get(t).cell,
        };
        let before = self.hold_of(choice.job);
        let took_from = before.filter(|h| h.agent != a).map(|h| h.agent);
        self.set_hold(choice.job, Some(Hold { agent: a, status }));
        let agent = &mut self.world.agents[a as usize];
        agent.job = Some(Job {
            target: choice.job,
            cell,
            status,
        });
        agent.flight = None;
        if let Some(since) = agent.idle_since.take() {
            agent.idle_ticks += now - since;
        }
        self.cache.drop_plan(a);
        sink.record(
            now,
            &Event::Decide {
                agent: a,
                job: self.job_ref(choice.job),
                margin: choice.margin,
                distance: choice.distance,
                gain: choice.gain,
                took_from,
                candidates,
            },
        );
    }

    /// Plans the next step towards the agent's job and schedules its arrival (M5.1, M9.5,
    /// M9.6); releases jobs without a path (M5.5).
    pub(super) fn advance(&mut self, a: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        // Each bump marks a new obstacle, and a released job has no path and so is not
        // selectable again (M9.10): this ends. The bound only guards against a bug.
        if self.world.agents[a as usize].job.is_none()
            && self.world.agents[a as usize].flight.is_some()
        {
            return self.advance_flight(a, sink);
        }
        let mut releases = 0;
        loop {
            let Some(job) = self.world.agents[a as usize].job else {
                return;
            };
            let kind = self.world.path_map(a, job.target);
            let pos = self.world.agents[a as usize].pos;
            let maps = self.world.maps();
            // A job on a cell that cannot be entered (M5.4) has no path, wherever the agent is:
            // e.g. a frontier the agent's own bump has just marked as an obstacle.
            let random_ties = self.world.team_of(a).spec.ties == TieBreak::Random;
            let step = if !maps.passable(kind, job.cell) {
                None
            } else if random_ties {
                // M9.5: a draw among the shortest steps, from the agent's own stream.
                let field = self.cache.plan_field(&maps, kind, a, job.cell, pos);
                let mut steps = [paths::Step {
                    to: 0,
                    diagonal: false,
                }; 8];
                let n = match kind {
                    MapKind::Board => {
                        paths::shortest_steps(&self.world.board, field, pos, &mut steps)
                    }
                    MapKind::True => {
                        paths::shortest_steps(self.world.grid.as_ref(), field, pos, &mut steps)
                    }
                };
                match n {
                    0 => None,
                    1 => Some(steps[0]),
                    _ => Some(steps[self.rngs[a as usize].random_range(0..n)]),
                }
            } else {
                let field = self.cache.plan_field(&maps, kind, a, job.cell, pos);
                match kind {
                    MapKind::Board => paths::next_step(&self.world.board, field, pos),
                    MapKind::True => paths::next_step(self.world.grid.as_ref(), field, pos),
                }
            };
            let Some(step) = step else {
                // M5.5: no path (or, impossibly, already there): release and decide anew.
                self.set_hold(job.target, None);
                self.world.agents[a as usize].job = None;
                self.cache.drop_plan(a);
                sink.record(
                    now,
                    &Event::Release {
                        agent: a,
                        job: self.job_ref(job.target),
                    },
                );
                match job.target {
                    JobTarget::Frontier(_) => self.wake_hunters = true,
                    JobTarget::Task(_) => self.wake_gatherers = true,
                }
                releases += 1;
                if releases > 64 {
                    debug_assert!(false, "agent {a} keeps choosing jobs without a path");
                    return self.go_idle(a, sink);
                }
                self.decide(a, sink);
                continue;
            };
            // M9.6: check the next cell and, for a diagonal, the two cells it passes.
            if self.bumps(a, pos, step, sink) {
                continue;
            }
            let ticks = self.world.team_of(a).ticks(step);
            self.world.agents[a as usize].in_flight = Some(step);
            self.sched
                .schedule(Key::Arrival(a), now + ticks)
                .expect("arrivals are in the future");
            return;
        }
    }

    /// MODEL M5.7, M9.1: idle agents of the teams whose jobs the board gained, in agent order;
    /// a woken hunter senses (which may wake others, never itself), then every woken agent
    /// decides once. The acting agent of an arrival has just decided after the event's
    /// changes, so it is not woken by them.
    pub(super) fn wake_round(&mut self, sink: &mut dyn Sink<Event>, acting: Option<AgentId>) {
        let mut pending = BTreeSet::new();
        self.collect_wakes(&mut pending, acting);
        while let Some(a) = pending.pop_first() {
            if !self.world.agents[a as usize].is_idle() {
                continue;
            }
            sink.record(self.world.now, &Event::Wake { agent: a });
            if self.world.team_of(a).sensor.is_some()
                && self.sense(a, sink)
                && self.stops_on_sighting(a)
            {
                self.pause(a, sink);
                continue;
            }
            self.decide(a, sink);
            self.advance(a, sink);
            self.collect_wakes(&mut pending, Some(a));
        }
    }

    pub(super) fn collect_wakes(
        &mut self,
        pending: &mut BTreeSet<AgentId>,
        except: Option<AgentId>,
    ) {
        let (hunters, gatherers) = (self.wake_hunters, self.wake_gatherers);
        self.wake_hunters = false;
        self.wake_gatherers = false;
        if !hunters && !gatherers {
            return;
        }
        for agent in &self.world.agents {
            let team = &self.world.teams[agent.team];
            let woken = (hunters && team.hunts()) || (gatherers && team.gathers());
            if woken && agent.is_idle() && Some(agent.id) != except {
                pending.insert(agent.id);
            }
        }
    }
}

/// The cells a step checks for obstacles (M9.6): the cell entered, and for a diagonal the two
/// orthogonal cells it passes.
pub(super) fn step_cells(
    grid: &Grid,
    from: CellIndex,
    to: CellIndex,
    diagonal: bool,
) -> Vec<CellIndex> {
    if !diagonal {
        return vec![to];
    }
    let w = grid.width();
    let (fx, fy) = (from % w, from / w);
    let (tx, ty) = (to % w, to / w);
    vec![fy * w + tx, ty * w + fx, to]
}
