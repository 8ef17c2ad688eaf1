//! The negotiation benchmark's protocol as the mission drives it (MODEL M8.4, M8.6): stopping
//! to trade, rounds, readiness scans, bargains and auctions, agreements and abandons. The
//! economics are `world::negotiation`'s.

use super::*;

impl Mission {
    /// Whether agent `a` is a hunter of a negotiating mission.
    pub(super) fn negotiates(&self, a: AgentId) -> bool {
        self.negotiation.is_some() && self.world.agents[a as usize].role == Role::Hunters
    }

    /// The hunter stops where it is and releases its job; its detection event posts the tasks.
    /// A job another hunter has taken over since (M4.4) is lost, not released: its hold is the
    /// other hunter's now, and clearing it would let a third take a locked job.
    pub(super) fn stop_to_trade(&mut self, h: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        if let Some(job) = self.world.agents[h as usize].job.take() {
            self.cache.drop_plan(h);
            let job_ref = self.job_ref(job.target);
            if self.hold_of(job.target).is_some_and(|hold| hold.agent == h) {
                self.set_hold(job.target, None);
                sink.record(
                    now,
                    &Event::Release {
                        agent: h,
                        job: job_ref,
                    },
                );
                self.wake_hunters = true;
            } else {
                sink.record(
                    now,
                    &Event::Lost {
                        agent: h,
                        job: job_ref,
                    },
                );
            }
        }
        self.world.agents[h as usize].flight = None;
        self.world.agents[h as usize].trading = true;
        sink.record(now, &Event::Stop { agent: h });
    }

    /// The tasks a hunter's sensing saw together join its backlog with their shared c_h.
    pub(super) fn negotiate_detection(
        &mut self,
        h: AgentId,
        tasks: Vec<TaskId>,
        sink: &mut dyn Sink<Event>,
    ) {
        let travelled = self.world.agents[h as usize].distance;
        let n = self.negotiation.as_mut().expect("negotiating");
        let c_h = travelled - n.detected_at_distance[h as usize];
        n.detected_at_distance[h as usize] = travelled;
        for t in tasks {
            if self.world.tasks.get(t).is_live() && self.world.tasks.get(t).seen_by == Some(h) {
                n.backlog[h as usize].push_back((t, c_h));
            }
        }
        if n.trades[h as usize].is_none() {
            self.post_next(h, sink);
        }
    }

    /// Posts the hunter's next task (credited when posted), or lets it explore on.
    pub(super) fn post_next(&mut self, h: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        loop {
            let n = self.negotiation.as_mut().expect("negotiating");
            let Some((t, c_h)) = n.backlog[h as usize].pop_front() else {
                // Nothing left to trade: explore on (M8.4).
                self.world.agents[h as usize].trading = false;
                self.decide(h, sink);
                self.advance(h, sink);
                return;
            };
            if !self.world.tasks.get(t).is_live() {
                continue;
            }
            let Some(prices) = n.economics.prices(c_h) else {
                // Not even the whole income pays for the way here: abandoned unposted.
                n.ignored[h as usize].push(t);
                self.world.tasks.get_mut(t).seen_by = None;
                sink.record(now, &Event::Abandon { hunter: h, task: t });
                continue;
            };
            n.trades[h as usize] = Some(Trade {
                task: t,
                prices,
                c_h,
                phase: Phase::Waiting { pause: false },
                waited: 0,
                last_round: now,
            });
            n.posted.push((t, h));
            let agent = &mut self.world.agents[h as usize];
            agent.tasks += 1;
            agent.hunted += 1;
            self.tasks_detected += 1;
            self.world.tasks.get_mut(t).detected_at = Some(now);
            sink.record(
                now,
                &Event::Post {
                    hunter: h,
                    task: t,
                    prices,
                },
            );
            self.sched
                .schedule(Key::Round(h), now + TICKS_PER_UNIT)
                .expect("rounds are in the future");
            self.scan_all(sink);
            return;
        }
    }

    /// One round of a hunter's trade (M8.6): the waiting limit first, then a bargain or an
    /// auction with the gatherers ready for the task.
    pub(super) fn round(&mut self, h: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let n = self.negotiation.as_mut().expect("negotiating");
        let Some(trade) = n.trades[h as usize].as_mut() else {
            return;
        };
        let task = trade.task;
        match trade.phase {
            Phase::Waiting { pause } => {
                trade.waited += now - trade.last_round;
                trade.last_round = now;
                if trade.waited > n.economics.wait {
                    self.abandon(h, sink);
                    return;
                }
                let ready: Vec<AgentId> = if pause {
                    Vec::new()
                } else {
                    (0..n.ready.len() as AgentId)
                        .filter(|&g| n.ready[g as usize] == Some(task) && !n.in_trade[g as usize])
                        .collect()
                };
                trade.phase = Phase::Waiting { pause: false };
                match ready.len() {
                    0 => {}
                    1 => {
                        let g = ready[0];
                        trade.phase = Phase::Bargaining {
                            gatherer: g,
                            offer: 0,
                        };
                        n.in_trade[g as usize] = true;
                        n.ready[g as usize] = None;
                        self.offer(h, sink);
                        return;
                    }
                    _ => {
                        self.auction(h, ready, sink);
                        return;
                    }
                }
            }
            Phase::Bargaining { .. } => {
                trade.last_round = now;
                self.offer(h, sink);
                return;
            }
        }
        self.sched
            .schedule(Key::Round(h), now + TICKS_PER_UNIT)
            .expect("rounds are in the future");
    }

    /// The next offer of a bargain; after three refusals the hunter waits again.
    pub(super) fn offer(&mut self, h: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let n = self.negotiation.as_ref().expect("negotiating");
        let trade = n.trades[h as usize].clone().expect("a trade");
        let Phase::Bargaining {
            gatherer: g,
            offer: k,
        } = trade.phase
        else {
            unreachable!("offers are made while bargaining")
        };
        let share = n.economics.offer(&trade.prices, k);
        sink.record(
            now,
            &Event::Offer {
                hunter: h,
                gatherer: g,
                task: trade.task,
                share,
            },
        );
        let d = self.tour(g, Some(trade.task));
        let n = self.negotiation.as_mut().expect("negotiating");
        if n.economics.gatherer_profits(share, d) {
            sink.record(
                now,
                &Event::Accept {
                    gatherer: g,
                    task: trade.task,
                    share,
                },
            );
            self.agree(h, g, sink);
            return;
        }
        sink.record(
            now,
            &Event::Refuse {
                gatherer: g,
                task: trade.task,
            },
        );
        let tr = n.trades[h as usize].as_mut().expect("a trade");
        if k + 1 < 3 {
            tr.phase = Phase::Bargaining {
                gatherer: g,
                offer: k + 1,
            };
        } else {
            tr.phase = Phase::Waiting { pause: true };
            n.in_trade[g as usize] = false;
            self.scan_all(sink);
        }
        self.sched
            .schedule(Key::Round(h), now + TICKS_PER_UNIT)
            .expect("rounds are in the future");
    }

    /// An auction among several ready gatherers, settled in this round (M8.6).
    pub(super) fn auction(&mut self, h: AgentId, ready: Vec<AgentId>, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let trade = self.negotiation.as_ref().expect("negotiating").trades[h as usize]
            .clone()
            .expect("a trade");
        let mut bids: Vec<(AgentId, f64)> = Vec::new();
        for g in ready {
            let d = self.tour(g, Some(trade.task));
            let n = self.negotiation.as_ref().expect("negotiating");
            if let Some(bid) = n.economics.bid(d) {
                sink.record(
                    now,
                    &Event::Bid {
                        gatherer: g,
                        task: trade.task,
                        bid,
                    },
                );
                bids.push((g, bid));
            }
        }
        let best = bids.iter().map(|b| b.1).fold(f64::NEG_INFINITY, f64::max);
        let tied: Vec<AgentId> = bids.iter().filter(|b| b.1 == best).map(|b| b.0).collect();
        let n = self.negotiation.as_mut().expect("negotiating");
        let winner = match tied.len() {
            0 => None,
            1 => Some(tied[0]),
            // Ties at random, from the hunter's own stream (M7.1).
            k => Some(tied[self.rngs[h as usize].random_range(0..k)]),
        };
        match winner {
            Some(g) if n.economics.hunter_takes(best, trade.c_h) => {
                sink.record(
                    now,
                    &Event::Award {
                        hunter: h,
                        gatherer: g,
                        task: trade.task,
                        bid: best,
                    },
                );
                self.agree(h, g, sink);
            }
            _ => {
                n.trades[h as usize].as_mut().expect("a trade").phase =
                    Phase::Waiting { pause: true };
                self.scan_all(sink);
                self.sched
                    .schedule(Key::Round(h), now + TICKS_PER_UNIT)
                    .expect("rounds are in the future");
            }
        }
    }

    /// An agreement: the task joins the gatherer's queue, and the hunter moves on.
    pub(super) fn agree(&mut self, h: AgentId, g: AgentId, sink: &mut dyn Sink<Event>) {
        let n = self.negotiation.as_mut().expect("negotiating");
        let trade = n.trades[h as usize].take().expect("a trade");
        n.posted.retain(|&(t, _)| t != trade.task);
        n.in_trade[g as usize] = false;
        for r in n.ready.iter_mut() {
            if *r == Some(trade.task) {
                *r = None;
            }
        }
        self.world.queues[g as usize].push(trade.task);
        self.world.tasks.get_mut(trade.task).hold = Some(Hold {
            agent: g,
            status: HoldStatus::Locked,
        });
        if self.world.agents[g as usize].is_idle() {
            self.decide(g, sink);
            self.advance(g, sink);
        }
        self.scan_all(sink);
        self.sched.cancel(&Key::Round(h));
        self.post_next(h, sink);
    }

    /// The hunter gives the task up after waiting too long: it loses the credit, the task is
    /// undetected again for the others, and this hunter ignores it from now on (M8.6).
    pub(super) fn abandon(&mut self, h: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        let n = self.negotiation.as_mut().expect("negotiating");
        let trade = n.trades[h as usize].take().expect("a trade");
        n.posted.retain(|&(t, _)| t != trade.task);
        n.ignored[h as usize].push(trade.task);
        for r in n.ready.iter_mut() {
            if *r == Some(trade.task) {
                *r = None;
            }
        }
        let task = self.world.tasks.get_mut(trade.task);
        task.seen_by = None;
        task.detected_at = None;
        let agent = &mut self.world.agents[h as usize];
        agent.tasks -= 1;
        agent.hunted -= 1;
        self.tasks_detected -= 1;
        sink.record(
            now,
            &Event::Abandon {
                hunter: h,
                task: trade.task,
            },
        );
        self.scan_all(sink);
        self.post_next(h, sink);
    }

    /// Every free gatherer scans the posted tasks.
    pub(super) fn scan_all(&mut self, sink: &mut dyn Sink<Event>) {
        let gatherers: Vec<AgentId> = self
            .world
            .agents
            .iter()
            .filter(|a| a.role == Role::Gatherers)
            .map(|a| a.id)
            .collect();
        for g in gatherers {
            self.scan(g, sink);
        }
    }

    /// A free gatherer (no trade in progress, queue not full) signals readiness for the first
    /// waiting task, oldest first, that keeps its queue profitable (M8.4).
    pub(super) fn scan(&mut self, g: AgentId, sink: &mut dyn Sink<Event>) {
        let n = self.negotiation.as_ref().expect("negotiating");
        if n.in_trade[g as usize] || self.world.queues[g as usize].len() >= n.economics.queue {
            self.negotiation.as_mut().expect("negotiating").ready[g as usize] = None;
            return;
        }
        let waiting: Vec<TaskId> = n
            .posted
            .iter()
            .map(|&(t, _)| t)
            .filter(|&t| n.waiting(t))
            .collect();
        let mut choice = None;
        for t in waiting {
            let d = self.tour(g, Some(t));
            if self
                .negotiation
                .as_ref()
                .expect("negotiating")
                .economics
                .ready(d)
            {
                choice = Some(t);
                break;
            }
        }
        let n = self.negotiation.as_mut().expect("negotiating");
        if n.ready[g as usize] != choice {
            n.ready[g as usize] = choice;
            if let Some(t) = choice {
                sink.record(
                    self.world.now,
                    &Event::Ready {
                        gatherer: g,
                        task: t,
                    },
                );
            }
        }
    }

    /// The length of gatherer `g`'s tour over its queue (and `extra`), nearest first, on its
    /// task map.
    pub(super) fn tour(&mut self, g: AgentId, extra: Option<TaskId>) -> f64 {
        let kind = self.world.task_map(g);
        let from = self.world.agents[g as usize].pos;
        let mut stops: Vec<CellIndex> = self.world.queues[g as usize]
            .iter()
            .map(|&t| self.world.tasks.get(t).cell)
            .collect();
        stops.extend(extra.map(|t| self.world.tasks.get(t).cell));
        let maps = self.world.maps();
        let cache = &mut self.cache;
        nearest_first_tour(from, &stops, |a, b| cache.distance(&maps, kind, a, b))
    }

    pub(super) fn outcome(&self, end: Tick) -> RunOutcome {
        let unit = TICKS_PER_UNIT as f64;
        let mut cost = 0.0;
        let agents: Vec<AgentOutcome> = self
            .world
            .agents
            .iter()
            .map(|a| {
                let weight = self.world.teams[a.team].spec.weight;
                cost += weight * a.distance;
                let idle = a.idle_ticks + a.idle_since.map_or(0, |s| end.saturating_sub(s));
                AgentOutcome {
                    id: a.id,
                    team: a.role,
                    index: a.index,
                    distance: a.distance,
                    tasks: a.tasks,
                    hunted: a.hunted,
                    eta: (a.distance > 0.0).then(|| a.tasks as f64 / a.distance),
                    idle: idle as f64 / unit,
                }
            })
            .collect();
        let idle_time = if agents.is_empty() {
            0.0
        } else {
            agents.iter().map(|a| a.idle).sum::<f64>() / agents.len() as f64
        };
        RunOutcome {
            run: self.run,
            seed: self.seed,
            eta_total: (cost > 0.0).then(|| self.tasks_gathered as f64 / cost),
            cost_total: cost,
            tasks_gathered: self.tasks_gathered,
            tasks_detected: self.tasks_detected,
            area_explored: self.area(),
            area_series: self.area_series.clone(),
            gather_delay: (!self.gather_delays.is_empty()).then(|| {
                self.gather_delays.iter().sum::<Tick>() as f64
                    / self.gather_delays.len() as f64
                    / unit
            }),
            idle_time,
            events: self.events,
            end_time: end as f64 / unit,
            agents,
        }
    }
}
