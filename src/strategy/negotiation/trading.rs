//! The negotiation benchmark's trading (MODEL M8.4, M8.6) as a [`TeamProtocol`]: hunters stop
//! to trade the tasks they see, post them one at a time, and trade in rounds one time unit
//! apart (bargains with one ready gatherer, auctions among several, abandons after the
//! waiting limit); free gatherers scan the posted tasks for one their queue can afford, and
//! an agreement assigns the task to the gatherer. Its state is a [`Market`], kept by the
//! mission for it.
//!
//! After a failed trade — three refused offers, or an auction whose best bid the hunter cannot
//! take — the task is no longer shown to gatherers: the hunter keeps waiting, round by round,
//! until its waiting limit and then abandons the task (MODEL M8.4, as the authors' platform,
//! which never resets the task's board status). A choice where M8.4 is silent (see
//! `docs/engine.md`): a gatherer's `d` is the length of the tour from its cell over its queue
//! and the candidate task, visiting the nearest first.

use std::collections::VecDeque;

use super::events;
use crate::kernel::Tick;
use crate::model::{CellIndex, Role, TICKS_PER_UNIT};
use crate::rng::RngExt;
use crate::world::agents::AgentId;
use crate::world::tasks::TaskId;
use crate::world::{Ops, TeamProtocol, View};

use super::economics::{nearest_first_tour, Economics};

/// The trading protocol (its state is a [`Market`]).
#[derive(Debug, Default, Clone, Copy)]
pub(crate) struct Trading;

impl TeamProtocol for Trading {
    fn name(&self) -> &str {
        "negotiation"
    }

    /// M8.6: a hunter stops when its own sensing sees new tasks, and releases its job.
    fn stops_on_sighting(&self, view: View<'_>, a: AgentId) -> bool {
        view.world.agents[a as usize].role == Role::Hunters
    }

    /// M8.6: a hunter ignores the tasks it abandoned.
    fn ignores(&self, view: View<'_>, a: AgentId, t: TaskId) -> bool {
        view.state::<Market>().ignores(a, t)
    }

    /// M8.4: gatherers gather only the tasks they agreed to.
    fn may_gather(&self, view: View<'_>, a: AgentId, t: TaskId) -> bool {
        view.world.assigned[a as usize].contains(&t)
    }

    /// The tasks a hunter's sensing saw together join its backlog with their shared c_h.
    fn on_detection(&self, ops: &mut Ops<'_>, h: AgentId, tasks: &[TaskId]) -> bool {
        let travelled = ops.world().agents[h as usize].distance;
        let live_seen: Vec<TaskId> = tasks
            .iter()
            .copied()
            .filter(|&t| {
                let task = ops.world().tasks.get(t);
                task.is_live() && task.seen_by == Some(h)
            })
            .collect();
        let n = ops.state::<Market>();
        let c_h = travelled - n.detected_at_distance[h as usize];
        n.detected_at_distance[h as usize] = travelled;
        for t in live_seen {
            n.backlog[h as usize].push_back((t, c_h));
        }
        if n.trades[h as usize].is_none() {
            post_next(ops, h);
        }
        true
    }

    /// A gatherer's arrival changes its tours: it scans again.
    fn on_arrival(&self, ops: &mut Ops<'_>, a: AgentId) {
        if ops.world().agents[a as usize].role == Role::Gatherers {
            scan(ops, a);
        }
    }

    /// A gatherer whose queue has room again is free (M8.6).
    fn on_gathered(&self, ops: &mut Ops<'_>, a: AgentId, _t: TaskId) {
        scan(ops, a);
    }

    /// A hunter's next round.
    fn on_timer(&self, ops: &mut Ops<'_>, h: AgentId) {
        round(ops, h);
    }
}

/// Posts the hunter's next task (credited when posted), or lets it explore on.
fn post_next(ops: &mut Ops<'_>, h: AgentId) {
    let now = ops.now();
    loop {
        let Some((t, c_h)) = ops.state::<Market>().backlog[h as usize].pop_front() else {
            // Nothing left to trade: explore on (M8.4).
            ops.resume(h);
            return;
        };
        if !ops.world().tasks.get(t).is_live() {
            continue;
        }
        let n = ops.state::<Market>();
        let Some(prices) = n.economics.prices(c_h) else {
            // Not even the whole income pays for the way here: abandoned unposted.
            n.ignored[h as usize].push(t);
            ops.forget_sighting(t);
            ops.record(&events::abandon(h, t));
            continue;
        };
        n.trades[h as usize] = Some(Trade {
            task: t,
            prices,
            c_h,
            phase: Phase::Waiting,
            waited: 0,
            last_round: now,
        });
        n.posted.push((t, h));
        ops.credit_detection(h, t);
        ops.record(&events::post(h, t, prices));
        ops.schedule_timer(h, now + TICKS_PER_UNIT);
        scan_all(ops);
        return;
    }
}
/// One round of a hunter's trade (M8.6): the waiting limit first, then a bargain or an
/// auction with the gatherers ready for the task.
fn round(ops: &mut Ops<'_>, h: AgentId) {
    let now = ops.now();
    let n = ops.state::<Market>();
    let Some(trade) = n.trades[h as usize].as_mut() else {
        return;
    };
    let task = trade.task;
    match trade.phase {
        Phase::Failed => {
            // M8.4: the task is off the market; the hunter only waits out its limit.
            trade.waited += now - trade.last_round;
            trade.last_round = now;
            if trade.waited > n.economics.wait {
                abandon(ops, h);
                return;
            }
        }
        Phase::Waiting => {
            trade.waited += now - trade.last_round;
            trade.last_round = now;
            if trade.waited > n.economics.wait {
                abandon(ops, h);
                return;
            }
            let ready: Vec<AgentId> = (0..n.ready.len() as AgentId)
                .filter(|&g| n.ready[g as usize] == Some(task) && !n.in_trade[g as usize])
                .collect();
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
                    offer(ops, h);
                    return;
                }
                _ => {
                    auction(ops, h, ready);
                    return;
                }
            }
        }
        Phase::Bargaining { .. } => {
            trade.last_round = now;
            offer(ops, h);
            return;
        }
    }
    ops.schedule_timer(h, now + TICKS_PER_UNIT);
}

/// The next offer of a bargain; after three refusals the trade has failed (M8.4).
fn offer(ops: &mut Ops<'_>, h: AgentId) {
    let now = ops.now();
    let n = ops.state::<Market>();
    let trade = n.trades[h as usize].clone().expect("a trade");
    let Phase::Bargaining {
        gatherer: g,
        offer: k,
    } = trade.phase
    else {
        unreachable!("offers are made while bargaining")
    };
    let share = n.economics.offer(&trade.prices, k);
    ops.record(&events::offer(h, g, trade.task, share));
    let d = tour(ops, g, Some(trade.task));
    if ops.state::<Market>().economics.gatherer_profits(share, d) {
        ops.record(&events::accept(g, trade.task, share));
        agree(ops, h, g);
        return;
    }
    ops.record(&events::refuse(g, trade.task));
    let n = ops.state::<Market>();
    let tr = n.trades[h as usize].as_mut().expect("a trade");
    if k + 1 < 3 {
        tr.phase = Phase::Bargaining {
            gatherer: g,
            offer: k + 1,
        };
    } else {
        tr.phase = Phase::Failed;
        n.in_trade[g as usize] = false;
        scan_all(ops);
    }
    ops.schedule_timer(h, now + TICKS_PER_UNIT);
}

/// An auction among several ready gatherers, settled in this round (M8.6).
fn auction(ops: &mut Ops<'_>, h: AgentId, ready: Vec<AgentId>) {
    let now = ops.now();
    let trade = ops.state::<Market>().trades[h as usize]
        .clone()
        .expect("a trade");
    let mut bids: Vec<(AgentId, f64)> = Vec::new();
    for g in ready {
        let d = tour(ops, g, Some(trade.task));
        if let Some(bid) = ops.state::<Market>().economics.bid(d) {
            ops.record(&events::bid(g, trade.task, bid));
            bids.push((g, bid));
        }
    }
    let best = bids.iter().map(|b| b.1).fold(f64::NEG_INFINITY, f64::max);
    let tied: Vec<AgentId> = bids.iter().filter(|b| b.1 == best).map(|b| b.0).collect();
    let winner = match tied.len() {
        0 => None,
        1 => Some(tied[0]),
        // Ties at random, from the hunter's own stream (M7.1).
        k => Some(tied[ops.rng(h).random_range(0..k)]),
    };
    let takes = ops
        .state::<Market>()
        .economics
        .hunter_takes(best, trade.c_h);
    match winner {
        Some(g) if takes => {
            ops.record(&events::award(h, g, trade.task, best));
            agree(ops, h, g);
        }
        _ => {
            ops.state::<Market>().trades[h as usize]
                .as_mut()
                .expect("a trade")
                .phase = Phase::Failed;
            scan_all(ops);
            ops.schedule_timer(h, now + TICKS_PER_UNIT);
        }
    }
}

/// An agreement: the task is assigned to the gatherer (its queue), and the hunter moves on.
fn agree(ops: &mut Ops<'_>, h: AgentId, g: AgentId) {
    let n = ops.state::<Market>();
    let trade = n.trades[h as usize].take().expect("a trade");
    n.posted.retain(|&(t, _)| t != trade.task);
    n.in_trade[g as usize] = false;
    for r in n.ready.iter_mut() {
        if *r == Some(trade.task) {
            *r = None;
        }
    }
    ops.assign(g, trade.task);
    scan_all(ops);
    ops.cancel_timer(h);
    post_next(ops, h);
}

/// The hunter gives the task up after waiting too long: it loses the credit, the task is
/// undetected again for the others, and this hunter ignores it from now on (M8.6).
fn abandon(ops: &mut Ops<'_>, h: AgentId) {
    let n = ops.state::<Market>();
    let trade = n.trades[h as usize].take().expect("a trade");
    n.posted.retain(|&(t, _)| t != trade.task);
    n.ignored[h as usize].push(trade.task);
    for r in n.ready.iter_mut() {
        if *r == Some(trade.task) {
            *r = None;
        }
    }
    ops.withdraw_detection(h, trade.task);
    ops.record(&events::abandon(h, trade.task));
    scan_all(ops);
    post_next(ops, h);
}

/// Every free gatherer scans the posted tasks.
fn scan_all(ops: &mut Ops<'_>) {
    let gatherers: Vec<AgentId> = ops
        .world()
        .agents
        .iter()
        .filter(|a| a.role == Role::Gatherers)
        .map(|a| a.id)
        .collect();
    for g in gatherers {
        scan(ops, g);
    }
}

/// A free gatherer (no trade in progress, queue not full) signals readiness for the first
/// waiting task, oldest first, that keeps its queue profitable (M8.4).
fn scan(ops: &mut Ops<'_>, g: AgentId) {
    let queued = ops.world().assigned[g as usize].len();
    let n = ops.state::<Market>();
    if n.in_trade[g as usize] || queued >= n.economics.queue {
        n.ready[g as usize] = None;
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
        let d = tour(ops, g, Some(t));
        if ops.state::<Market>().economics.ready(d) {
            choice = Some(t);
            break;
        }
    }
    let n = ops.state::<Market>();
    if n.ready[g as usize] != choice {
        n.ready[g as usize] = choice;
        if let Some(t) = choice {
            ops.record(&events::ready(g, t));
        }
    }
}

/// The length of gatherer `g`'s tour over its queue (and `extra`), nearest first, on its
/// task map.
fn tour(ops: &mut Ops<'_>, g: AgentId, extra: Option<TaskId>) -> f64 {
    let world = ops.world();
    let from = world.agents[g as usize].pos;
    let mut stops: Vec<CellIndex> = world.assigned[g as usize]
        .iter()
        .map(|&t| world.tasks.get(t).cell)
        .collect();
    stops.extend(extra.map(|t| world.tasks.get(t).cell));
    nearest_first_tour(from, &stops, |a, b| ops.task_distance(g, a, b))
}

/// Where a hunter's trade of one task stands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Phase {
    /// Posted, waiting for a ready gatherer.
    Waiting,
    /// A trade for it failed: hidden from gatherers, waiting out the limit (M8.4).
    Failed,
    /// Offers to one gatherer: `offer` is the next one to make (0, 1, 2).
    Bargaining { gatherer: AgentId, offer: usize },
}

/// A hunter's trade of one posted task.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Trade {
    pub task: TaskId,
    pub prices: [f64; 3],
    /// Distance travelled since the previous detection (shared by tasks seen together).
    pub c_h: f64,
    pub phase: Phase,
    /// Time spent waiting (not bargaining), over all the task's waiting spells.
    pub waited: Tick,
    pub last_round: Tick,
}

/// The protocol's state for every agent, for one run.
#[derive(Debug, Clone)]
pub(crate) struct Market {
    pub economics: Economics,
    /// Per agent (hunters): the trade in progress.
    pub trades: Vec<Option<Trade>>,
    /// Per agent (hunters): tasks seen and not yet posted, each with its c_h.
    pub backlog: Vec<VecDeque<(TaskId, f64)>>,
    /// Per agent (hunters): tasks it abandoned and ignores from then on.
    pub ignored: Vec<Vec<TaskId>>,
    /// Per agent (hunters): its travelled distance at its previous detection.
    pub detected_at_distance: Vec<f64>,
    /// Posted tasks, oldest first, with their hunters.
    pub posted: Vec<(TaskId, AgentId)>,
    /// Per agent (gatherers): the task it has signalled readiness for.
    pub ready: Vec<Option<TaskId>>,
    /// Per agent (gatherers): in a bargain now.
    pub in_trade: Vec<bool>,
}

impl Market {
    pub(crate) fn new(economics: Economics, agents: usize) -> Market {
        Market {
            economics,
            trades: vec![None; agents],
            backlog: vec![VecDeque::new(); agents],
            ignored: vec![Vec::new(); agents],
            detected_at_distance: vec![0.0; agents],
            posted: Vec::new(),
            ready: vec![None; agents],
            in_trade: vec![false; agents],
        }
    }

    /// Whether hunter `h` ignores task `t` (it abandoned it, M8.6).
    pub(crate) fn ignores(&self, h: AgentId, t: TaskId) -> bool {
        self.ignored[h as usize].contains(&t)
    }

    /// Whether task `t` is posted and waiting (open to readiness).
    pub(crate) fn waiting(&self, t: TaskId) -> bool {
        self.posted.iter().any(|&(task, h)| {
            task == t
                && self.trades[h as usize]
                    .as_ref()
                    .is_some_and(|tr| tr.task == t && tr.phase == Phase::Waiting)
        })
    }
}
