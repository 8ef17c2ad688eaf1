//! The team-level hook: rules that act between decisions (on a sighting, an arrival, a
//! detection, a gathering, a timer) and the engine-owned operations they act through.
//!
//! A [`TeamProtocol`] is stateless logic shared by every run; its per-run state is a value it
//! owns, kept by the mission and handed back on every call ([`Ops::state`], [`View::state`]).
//! Keeping the state apart from the logic is what lets a hook call an operation that decides
//! for an agent, whose gathering calls a hook again (an agreement whose gatherer stands on
//! the task), without two borrows of one protocol.

use std::any::Any;
use std::sync::Arc;

use super::*;

/// A rule that acts between decisions for a whole scenario (the strategies' table says which
/// rules have one). Queries get a read-only [`View`]; the `on_*` hooks act on the
/// mission only through [`Ops`]. Every method has a default that leaves the engine's own
/// behaviour alone.
pub trait TeamProtocol: Send + Sync {
    /// The rule's name, as scenario files write it.
    fn name(&self) -> &str;

    /// Whether agent `a`, whose sensing has just seen tasks no one had seen, stops: it
    /// releases its job and is paused (no decision, no step) until [`Ops::resume`].
    fn stops_on_sighting(&self, view: View<'_>, a: AgentId) -> bool {
        let _ = (view, a);
        false
    }

    /// Whether agent `a`'s sensing ignores task `t` (it is not seen by it).
    fn ignores(&self, view: View<'_>, a: AgentId, t: TaskId) -> bool {
        let _ = (view, a, t);
        false
    }

    /// Whether agent `a`, deciding while it stands on the selectable task `t`, gathers it
    /// without a decision (MODEL M4.6).
    fn may_gather(&self, view: View<'_>, a: AgentId, t: TaskId) -> bool {
        let _ = (view, a, t);
        true
    }

    /// The detection event of tasks `hunter` saw together (MODEL M3.2). `true` takes them
    /// over: the engine then neither detects them nor credits the hunter.
    fn on_detection(&self, ops: &mut Ops<'_>, hunter: AgentId, tasks: &[TaskId]) -> bool {
        let _ = (ops, hunter, tasks);
        false
    }

    /// Agent `a` has arrived and sensed, and did not stop; it decides and steps after this.
    fn on_arrival(&self, ops: &mut Ops<'_>, a: AgentId) {
        let _ = (ops, a);
    }

    /// Agent `a` gathered task `t`, which has left the tasks and its assignment.
    fn on_gathered(&self, ops: &mut Ops<'_>, a: AgentId, t: TaskId) {
        let _ = (ops, a, t);
    }

    /// Agent `a`'s timer ([`Ops::schedule_timer`]) fired.
    fn on_timer(&self, ops: &mut Ops<'_>, a: AgentId) {
        let _ = (ops, a);
    }
}

/// A protocol ready for one run: its logic and its state.
pub struct Protocol {
    rule: Arc<dyn TeamProtocol>,
    state: Box<dyn Any + Send>,
}

impl Protocol {
    /// `rule` with a fresh per-run `state` (which its hooks read back by type).
    pub fn new(rule: Arc<dyn TeamProtocol>, state: Box<dyn Any + Send>) -> Protocol {
        Protocol { rule, state }
    }

    /// The rule's name.
    pub fn name(&self) -> &str {
        self.rule.name()
    }
}

/// What a protocol's queries see: the world and the protocol's own state.
#[derive(Clone, Copy)]
pub struct View<'a> {
    pub world: &'a World,
    state: &'a (dyn Any + Send),
}

impl<'a> View<'a> {
    /// The protocol's state, as its constructor made it.
    pub fn state<T: 'static>(&self) -> &'a T {
        self.state
            .downcast_ref()
            .expect("a protocol reads the state it was built with")
    }
}

/// The engine-owned operations a protocol acts through, and what it may read.
pub struct Ops<'a> {
    mission: &'a mut Mission,
    sink: &'a mut dyn Sink<Event>,
}

impl Ops<'_> {
    pub fn world(&self) -> &World {
        &self.mission.world
    }

    pub fn now(&self) -> Tick {
        self.mission.world.now
    }

    /// The protocol's state, as its constructor made it.
    pub fn state<T: 'static>(&mut self) -> &mut T {
        self.mission
            .protocol
            .as_mut()
            .expect("a protocol is running")
            .state
            .downcast_mut()
            .expect("a protocol reads the state it was built with")
    }

    /// Agent `a`'s own random stream (MODEL M7.1).
    pub fn rng(&mut self, a: AgentId) -> &mut StreamRng {
        &mut self.mission.rngs[a as usize]
    }

    /// Records a trace event now.
    pub fn record(&mut self, event: &Event) {
        self.sink.record(self.mission.world.now, event);
    }

    /// Fires [`TeamProtocol::on_timer`] for `a` at tick `at` (later than now), replacing a
    /// timer it already has.
    pub(crate) fn schedule_timer(&mut self, a: AgentId, at: Tick) {
        self.mission
            .sched
            .schedule(Key::Timer(a), at)
            .expect("timers are in the future");
    }

    /// Cancels `a`'s timer, if it has one.
    pub(crate) fn cancel_timer(&mut self, a: AgentId) {
        self.mission.sched.cancel(&Key::Timer(a));
    }

    /// The distance between two cells on agent `a`'s task map (MODEL M4.1).
    pub(crate) fn task_distance(&mut self, a: AgentId, from: CellIndex, to: CellIndex) -> f64 {
        let m = &mut *self.mission;
        let kind = m.world.task_map(a);
        m.cache.distance(&m.world.maps(), kind, from, to)
    }

    /// Assigns task `t` to agent `a`: it joins `a`'s assigned tasks, held locked by `a` until
    /// gathered; an idle `a` decides and steps at once.
    pub(crate) fn assign(&mut self, a: AgentId, t: TaskId) {
        let m = &mut *self.mission;
        m.world.assigned[a as usize].push(t);
        m.world.tasks.get_mut(t).hold = Some(Hold {
            agent: a,
            status: HoldStatus::Locked,
        });
        if m.world.agents[a as usize].is_idle() {
            m.decide(a, self.sink);
            m.advance(a, self.sink);
        }
    }

    /// Ends agent `a`'s pause: it decides and steps at once.
    pub fn resume(&mut self, a: AgentId) {
        let m = &mut *self.mission;
        m.world.agents[a as usize].paused = false;
        m.decide(a, self.sink);
        m.advance(a, self.sink);
    }

    /// Credits `hunter` with detecting task `t` now (its tallies and the mission's), without
    /// showing it to the gatherers: the protocol assigns it.
    pub(crate) fn credit_detection(&mut self, hunter: AgentId, t: TaskId) {
        let m = &mut *self.mission;
        let agent = &mut m.world.agents[hunter as usize];
        agent.tasks += 1;
        agent.hunted += 1;
        m.tasks_detected += 1;
        m.world.tasks.get_mut(t).detected_at = Some(m.world.now);
    }

    /// Takes back [`Ops::credit_detection`]: `t` is undetected and unseen again.
    pub(crate) fn withdraw_detection(&mut self, hunter: AgentId, t: TaskId) {
        let m = &mut *self.mission;
        let task = m.world.tasks.get_mut(t);
        task.seen_by = None;
        task.detected_at = None;
        let agent = &mut m.world.agents[hunter as usize];
        agent.tasks -= 1;
        agent.hunted -= 1;
        m.tasks_detected -= 1;
    }

    /// Task `t` is unseen again: the next sensing to see it may report it (MODEL M3.2).
    pub(crate) fn forget_sighting(&mut self, t: TaskId) {
        self.mission.world.tasks.get_mut(t).seen_by = None;
    }
}

impl Mission {
    /// The protocol's read-only view, if one runs.
    fn protocol_view(&self) -> Option<(&dyn TeamProtocol, View<'_>)> {
        self.protocol.as_ref().map(|p| {
            (
                &*p.rule,
                View {
                    world: &self.world,
                    state: &*p.state,
                },
            )
        })
    }

    /// Calls a hook of the running protocol, if any, with the engine's operations.
    pub(super) fn with_protocol<R>(
        &mut self,
        sink: &mut dyn Sink<Event>,
        hook: impl FnOnce(&dyn TeamProtocol, &mut Ops<'_>) -> R,
    ) -> Option<R> {
        let rule = Arc::clone(&self.protocol.as_ref()?.rule);
        Some(hook(
            &*rule,
            &mut Ops {
                mission: self,
                sink,
            },
        ))
    }

    /// [`TeamProtocol::stops_on_sighting`].
    pub(super) fn stops_on_sighting(&self, a: AgentId) -> bool {
        self.protocol_view()
            .is_some_and(|(p, view)| p.stops_on_sighting(view, a))
    }

    /// [`TeamProtocol::ignores`].
    pub(super) fn ignores(&self, a: AgentId, t: TaskId) -> bool {
        self.protocol_view()
            .is_some_and(|(p, view)| p.ignores(view, a, t))
    }

    /// [`TeamProtocol::may_gather`].
    pub(super) fn may_gather(&self, a: AgentId, t: TaskId) -> bool {
        self.protocol_view()
            .is_none_or(|(p, view)| p.may_gather(view, a, t))
    }

    /// The agent stops where it is and releases its job, paused until its protocol resumes
    /// it. A job another agent has taken over since (M4.4) is lost, not released: its hold is
    /// the other's now, and clearing it would let a third take a locked job.
    pub(super) fn pause(&mut self, a: AgentId, sink: &mut dyn Sink<Event>) {
        let now = self.world.now;
        if let Some(job) = self.world.agents[a as usize].job.take() {
            self.cache.drop_plan(a);
            let job_ref = self.job_ref(job.target);
            if self.hold_of(job.target).is_some_and(|hold| hold.agent == a) {
                self.set_hold(job.target, None);
                sink.record(
                    now,
                    &Event::Release {
                        agent: a,
                        job: job_ref,
                    },
                );
                match job.target {
                    JobTarget::Frontier(_) => self.wake_hunters = true,
                    JobTarget::Task(_) => self.wake_gatherers = true,
                }
            } else {
                sink.record(
                    now,
                    &Event::Lost {
                        agent: a,
                        job: job_ref,
                    },
                );
            }
        }
        self.world.agents[a as usize].flight = None;
        self.world.agents[a as usize].paused = true;
        sink.record(now, &Event::Stop { agent: a });
    }
}
