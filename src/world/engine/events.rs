//! The kernel's events as the mission handles them (MODEL M1.5, M5.2, M9.8): arrivals,
//! detections, decays, and the wakes of idle agents after each (M5.7, M9.1).

use super::*;

impl Mission {
    pub(super) fn arrival(&mut self, a: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let agent = &mut self.world.agents[a as usize];
        let step = agent
            .in_flight
            .take()
            .expect("an arrival has a step in flight");
        agent.pos = step.to;
        agent.distance += step.length();
        agent.steps += 1;
        sink.record(
            now,
            &Event::Arrive {
                agent: a,
                cell: self.xy(step.to),
            },
        );
        let saw_tasks = self.world.team_of(a).sensor.is_some() && self.sense(a, sink);
        if saw_tasks && self.stops_on_sighting(a) {
            // The protocol stops the agent at a sighting (it acts on what was seen).
            self.pause(a, sink);
            return;
        }
        self.with_protocol(sink, |p, ops| p.on_arrival(ops, a));
        self.check_job(a, sink);
        let agent = &self.world.agents[a as usize];
        let flying = agent.flight.is_some_and(|f| f.steps > 0);
        if agent.job.is_none() && !flying {
            self.decide(a, sink);
        }
        self.advance(a, sink);
    }

    /// MODEL M9.8: lost, then done, then a pending job within R_c becomes locked.
    pub(super) fn check_job(&mut self, a: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let Some(job) = self.world.agents[a as usize].job else {
            return;
        };
        let holder = self.hold_of(job.target);
        let job_ref = self.job_ref(job.target);
        if holder.is_none_or(|h| h.agent != a) {
            self.world.agents[a as usize].job = None;
            self.cache.drop_plan(a);
            sink.record(
                now,
                &Event::Lost {
                    agent: a,
                    job: job_ref,
                },
            );
            return;
        }
        match job.target {
            JobTarget::Frontier(f) => {
                if !self.world.board.is_frontier(f) {
                    self.world.board.set_hold(f, None);
                    self.world.agents[a as usize].job = None;
                    self.cache.drop_plan(a);
                    sink.record(
                        now,
                        &Event::Done {
                            agent: a,
                            job: job_ref,
                        },
                    );
                    return;
                }
            }
            JobTarget::Task(t) => {
                if self.world.agents[a as usize].pos == self.world.tasks.get(t).cell {
                    self.gather(a, t, sink);
                    return;
                }
            }
        }
        if job.status == HoldStatus::Pending {
            let rc = self.world.team_of(a).spec.margins.certain;
            let d = self.job_distance(a, job, rc);
            if length_le(d, rc) {
                self.set_hold(
                    job.target,
                    Some(Hold {
                        agent: a,
                        status: HoldStatus::Locked,
                    }),
                );
                if let Some(j) = self.world.agents[a as usize].job.as_mut() {
                    j.status = HoldStatus::Locked;
                }
                sink.record(
                    now,
                    &Event::Lock {
                        agent: a,
                        job: job_ref,
                    },
                );
            }
        }
    }

    /// The distance from an agent to its job as decisions measure it (MODEL M4.1).
    pub(super) fn job_distance(&mut self, a: AgentId, job: Job, limit: f64) -> f64 {
        let maps = self.world.maps();
        let pos = self.world.agents[a as usize].pos;
        let kind = match job.target {
            JobTarget::Frontier(_) => MapKind::Board,
            JobTarget::Task(_) => self.world.task_map(a),
        };
        if self.world.metric == DistanceKind::Path && kind == self.world.path_map(a, job.target) {
            // The path field the agent steps by is a search from its job on the same map: it
            // holds this distance already (and is needed for the next step anyway).
            return self
                .cache
                .plan_field(&maps, kind, a, job.cell, pos)
                .distance_or_inf(pos);
        }
        self.cache
            .agent_distance(&maps, kind, a, pos, job.cell, limit)
    }

    pub(super) fn hold_of(&self, target: JobTarget) -> Option<Hold> {
        match target {
            JobTarget::Frontier(f) => self.world.board.hold(f),
            JobTarget::Task(t) => {
                let task = self.world.tasks.get(t);
                if task.is_live() {
                    task.hold
                } else {
                    None
                }
            }
        }
    }

    pub(super) fn set_hold(&mut self, target: JobTarget, hold: Option<Hold>) {
        match target {
            JobTarget::Frontier(f) => self.world.board.set_hold(f, hold),
            JobTarget::Task(t) => self.world.tasks.get_mut(t).hold = hold,
        }
    }

    pub(super) fn detection(&mut self, id: u32, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let (hunter, tasks) = std::mem::take(&mut self.detections[id as usize]);
        if self.with_protocol(sink, |p, ops| p.on_detection(ops, hunter, &tasks)) == Some(true) {
            return;
        }
        let mut shown = Vec::new();
        for t in tasks {
            if self.world.tasks.get(t).is_live() && self.world.tasks.get(t).detected_at.is_none() {
                self.world.tasks.detect(t, now);
                shown.push(t);
            }
        }
        if shown.is_empty() {
            return;
        }
        let h = &mut self.world.agents[hunter as usize];
        h.hunted += shown.len() as u32;
        if h.role == Role::Hunters {
            h.tasks += shown.len() as u32;
        }
        self.tasks_detected += shown.len() as u32;
        sink.record(
            now,
            &Event::Detect {
                hunter,
                tasks: shown,
            },
        );
        self.wake_gatherers = true;
    }

    pub(super) fn decay(&mut self, cell: CellIndex, sink: &mut dyn Sink<Event>) {
        if self.world.board.known(cell) == Known::Unknown {
            return;
        }
        let change = self.world.board.set_known(cell, Known::Unknown);
        sink.record(
            self.world.now,
            &Event::Decay {
                cell: self.xy(cell),
            },
        );
        if change.new_frontiers > 0 {
            self.wake_hunters = true;
        }
    }
}
