//! The scheduler: one order of events over a keyed queue and fixed-order lanes.

use std::cmp::Reverse;
use std::collections::VecDeque;
use std::hash::Hash;

use priority_queue::PriorityQueue;

/// rustc's Fx hash: event keys and cache keys are tiny integers, for which SipHash (the
/// std default) costs more than the lookup itself; hash flooding is no concern here.
type FxBuildHasher = std::hash::BuildHasherDefault<rustc_hash::FxHasher>;
use super::Tick;

/// Why the kernel refused an operation. Each is a bug in the caller, reported instead of being
/// silently "fixed".
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum KernelError {
    /// An event was scheduled before the current time (a negative delay).
    #[error("event scheduled at tick {at}, before the current tick {now}")]
    InThePast { now: Tick, at: Tick },
    /// A negative delay was asked for.
    #[error("negative delay of {delay} ticks")]
    NegativeDelay { delay: i64 },
    /// A lane event was scheduled earlier than the lane's last one.
    #[error("lane event at tick {at} after one at tick {last}: lanes only take growing times")]
    LaneOutOfOrder { last: Tick, at: Tick },
    /// The tick counter would overflow.
    #[error("tick overflow")]
    Overflow,
}

/// Names a lane of a [`Scheduler`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct LaneId(usize);

/// What [`Scheduler::pop`] delivers.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Fired<K> {
    /// A keyed event.
    Keyed(K),
    /// Slot `index` of a lane.
    Lane(LaneId, usize),
}

/// A FIFO of events with dense integer keys whose times never decrease in scheduling order.
/// Rescheduling a slot appends a new entry and makes the old one stale; stale entries are
/// skipped when they reach the front, so they never fire and never move the clock.
#[derive(Debug, Clone)]
struct Lane {
    /// The sequence number of each slot's live entry, or `NONE`.
    live: Vec<u64>,
    /// The tick of each slot's live entry.
    due: Vec<Tick>,
    fifo: VecDeque<(Tick, u64, u32)>,
    last: Tick,
}

const NONE: u64 = u64::MAX;

impl Lane {
    /// Drops stale entries at the front; returns the live front.
    fn front(&mut self) -> Option<(Tick, u64, u32)> {
        while let Some(&(at, seq, slot)) = self.fifo.front() {
            if self.live[slot as usize] == seq {
                return Some((at, seq, slot));
            }
            self.fifo.pop_front();
        }
        None
    }
}

/// The event order of one simulation: `(tick, sequence number)`, FIFO among equal ticks.
///
/// ```
/// use hgsim::kernel::{Fired, Scheduler};
///
/// let mut s = Scheduler::new();
/// s.schedule("b", 10).unwrap();
/// s.schedule("a", 10).unwrap(); // same tick: runs after "b", which was scheduled first
/// s.schedule("c", 5).unwrap();
/// s.cancel(&"c");               // gone: never fires, never moves the clock
/// assert_eq!(s.pop(), Some((10, Fired::Keyed("b"))));
/// assert_eq!(s.pop(), Some((10, Fired::Keyed("a"))));
/// assert!(s.schedule("late", 3).is_err(), "the past is refused");
/// ```
#[derive(Debug, Clone)]
pub struct Scheduler<K: Hash + Eq> {
    now: Tick,
    next_seq: u64,
    queue: PriorityQueue<K, Reverse<(Tick, u64)>, FxBuildHasher>,
    lanes: Vec<Lane>,
}

impl<K: Hash + Eq + Clone> Default for Scheduler<K> {
    fn default() -> Self {
        Self::new()
    }
}

impl<K: Hash + Eq + Clone> Scheduler<K> {
    /// An empty scheduler at tick 0.
    pub fn new() -> Self {
        Scheduler {
            now: 0,
            next_seq: 0,
            queue: PriorityQueue::with_default_hasher(),
            lanes: Vec::new(),
        }
    }

    /// The current time: the tick of the last event delivered (0 before the first).
    pub fn now(&self) -> Tick {
        self.now
    }

    fn take_seq(&mut self) -> u64 {
        let s = self.next_seq;
        self.next_seq += 1;
        s
    }

    fn check_time(&self, at: Tick) -> Result<(), KernelError> {
        if at < self.now {
            Err(KernelError::InThePast { now: self.now, at })
        } else {
            Ok(())
        }
    }

    /// Schedules `key` at tick `at`, or moves it there if it is pending. A moved event gets a
    /// new sequence number: among events of its tick it now runs after those already queued.
    pub fn schedule(&mut self, key: K, at: Tick) -> Result<(), KernelError> {
        self.check_time(at)?;
        let seq = self.take_seq();
        self.queue.push(key, Reverse((at, seq)));
        Ok(())
    }

    /// Schedules `key` after `delay` ticks. A negative delay is refused.
    pub fn schedule_after(&mut self, key: K, delay: i64) -> Result<(), KernelError> {
        if delay < 0 {
            return Err(KernelError::NegativeDelay { delay });
        }
        let at = self
            .now
            .checked_add(delay as u64)
            .ok_or(KernelError::Overflow)?;
        self.schedule(key, at)
    }

    /// Removes a pending event. Returns whether it was pending.
    pub fn cancel(&mut self, key: &K) -> bool {
        self.queue.remove(key).is_some()
    }

    /// The tick a keyed event is pending for.
    pub fn pending(&self, key: &K) -> Option<Tick> {
        self.queue.get_priority(key).map(|Reverse((at, _))| *at)
    }

    /// Adds a lane of `slots` dense keys `0..slots`.
    pub(crate) fn add_lane(&mut self, slots: usize) -> LaneId {
        self.lanes.push(Lane {
            live: vec![NONE; slots],
            due: vec![0; slots],
            fifo: VecDeque::new(),
            last: 0,
        });
        LaneId(self.lanes.len() - 1)
    }

    /// Schedules (or moves) lane slot `index` to tick `at`. Times must not decrease from one
    /// lane call to the next; that is what makes a lane a FIFO.
    #[inline]
    pub(crate) fn schedule_lane(
        &mut self,
        lane: LaneId,
        index: usize,
        at: Tick,
    ) -> Result<(), KernelError> {
        self.check_time(at)?;
        let last = self.lanes[lane.0].last;
        if at < last {
            return Err(KernelError::LaneOutOfOrder { last, at });
        }
        let seq = self.take_seq();
        let l = &mut self.lanes[lane.0];
        l.last = at;
        l.live[index] = seq;
        l.due[index] = at;
        l.fifo.push_back((at, seq, index as u32));
        Ok(())
    }

    /// Cancels lane slot `index`. Returns whether it was pending.
    pub fn cancel_lane(&mut self, lane: LaneId, index: usize) -> bool {
        let l = &mut self.lanes[lane.0];
        let was = l.live[index] != NONE;
        l.live[index] = NONE;
        was
    }

    /// The tick lane slot `index` is pending for.
    pub fn pending_lane(&self, lane: LaneId, index: usize) -> Option<Tick> {
        let l = &self.lanes[lane.0];
        (l.live[index] != NONE).then(|| l.due[index])
    }

    /// The `(tick, seq)` of the next event and where it lives, without removing it.
    fn next(&mut self) -> Option<((Tick, u64), Option<usize>)> {
        let mut best = self
            .queue
            .peek()
            .map(|(_, Reverse(key))| (*key, None::<usize>));
        for (i, lane) in self.lanes.iter_mut().enumerate() {
            if let Some((at, seq, _)) = lane.front() {
                if best.is_none_or(|(b, _)| (at, seq) < b) {
                    best = Some(((at, seq), Some(i)));
                }
            }
        }
        best
    }

    /// The tick of the next event, if any.
    pub(crate) fn peek_time(&mut self) -> Option<Tick> {
        self.next().map(|((at, _), _)| at)
    }

    /// Delivers the next event and advances the clock to its tick.
    pub fn pop(&mut self) -> Option<(Tick, Fired<K>)> {
        self.pop_until(Tick::MAX)
    }

    /// Delivers the next event if its tick is at most `limit`; otherwise leaves everything,
    /// the clock included, as it is.
    pub(crate) fn pop_until(&mut self, limit: Tick) -> Option<(Tick, Fired<K>)> {
        let ((at, _), lane) = self.next()?;
        if at > limit {
            return None;
        }
        self.now = at;
        match lane {
            None => {
                let (key, _) = self.queue.pop().expect("peeked");
                Some((at, Fired::Keyed(key)))
            }
            Some(i) => {
                let l = &mut self.lanes[i];
                let (_, _, slot) = l.fifo.pop_front().expect("peeked");
                l.live[slot as usize] = NONE;
                Some((at, Fired::Lane(LaneId(i), slot as usize)))
            }
        }
    }

    /// Number of pending events (keyed and lane).
    pub fn len(&self) -> usize {
        self.queue.len()
            + self
                .lanes
                .iter()
                .map(|l| l.live.iter().filter(|&&s| s != NONE).count())
                .sum::<usize>()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn drain(s: &mut Scheduler<u32>) -> Vec<(Tick, Fired<u32>)> {
        std::iter::from_fn(|| s.pop()).collect()
    }

    #[test]
    fn events_run_in_time_order() {
        let mut s = Scheduler::new();
        s.schedule(1, 30).unwrap();
        s.schedule(2, 10).unwrap();
        s.schedule(3, 20).unwrap();
        let order: Vec<_> = drain(&mut s).into_iter().map(|(t, _)| t).collect();
        assert_eq!(order, [10, 20, 30]);
    }

    #[test]
    fn equal_ticks_run_fifo_in_scheduling_order() {
        // MODEL M1.5: events of equal time run in the order in which they were scheduled.
        let mut s = Scheduler::new();
        for k in [5, 3, 9, 1] {
            s.schedule(k, 7).unwrap();
        }
        let keys: Vec<_> = drain(&mut s).into_iter().map(|(_, f)| f).collect();
        assert_eq!(keys, [5, 3, 9, 1].map(Fired::Keyed).to_vec());
    }

    #[test]
    fn rescheduling_moves_an_event_behind_others_of_its_new_tick() {
        let mut s = Scheduler::new();
        s.schedule(1, 5).unwrap();
        s.schedule(2, 5).unwrap();
        s.schedule(1, 5).unwrap(); // same tick, but now scheduled after 2
        s.schedule(3, 9).unwrap();
        s.schedule(3, 2).unwrap(); // moved earlier
        let fired: Vec<_> = drain(&mut s);
        assert_eq!(
            fired,
            vec![
                (2, Fired::Keyed(3)),
                (5, Fired::Keyed(2)),
                (5, Fired::Keyed(1))
            ]
        );
    }

    #[test]
    fn cancelled_events_never_fire_nor_advance_the_clock() {
        let mut s = Scheduler::new();
        s.schedule(1, 100).unwrap();
        s.schedule(2, 50).unwrap();
        assert!(s.cancel(&2));
        assert!(!s.cancel(&2), "cancelling twice reports nothing pending");
        assert_eq!(s.peek_time(), Some(100));
        assert_eq!(s.now(), 0, "peeking and cancelling leave the clock");
        assert_eq!(s.pop(), Some((100, Fired::Keyed(1))));
        assert_eq!(s.pop(), None);
        assert_eq!(s.now(), 100);
    }

    #[test]
    fn the_past_and_negative_delays_are_refused() {
        let mut s = Scheduler::new();
        s.schedule(1, 10).unwrap();
        s.pop();
        assert_eq!(
            s.schedule(2, 9),
            Err(KernelError::InThePast { now: 10, at: 9 })
        );
        assert_eq!(
            s.schedule_after(2, -1),
            Err(KernelError::NegativeDelay { delay: -1 })
        );
        assert!(s.is_empty(), "a refused event is not queued");
        s.schedule_after(2, 0).unwrap();
        assert_eq!(s.pop(), Some((10, Fired::Keyed(2))));
    }

    #[test]
    fn pop_until_leaves_later_events_and_the_clock() {
        let mut s = Scheduler::new();
        s.schedule(1, 10).unwrap();
        s.schedule(2, 20).unwrap();
        assert_eq!(s.pop_until(15), Some((10, Fired::Keyed(1))));
        assert_eq!(s.pop_until(15), None);
        assert_eq!(s.now(), 10);
        assert_eq!(s.pending(&2), Some(20));
    }

    #[test]
    fn lane_slots_reschedule_and_cancel_like_keyed_events() {
        let mut s: Scheduler<u32> = Scheduler::new();
        let lane = s.add_lane(4);
        s.schedule_lane(lane, 2, 10).unwrap();
        s.schedule_lane(lane, 1, 10).unwrap();
        s.schedule_lane(lane, 2, 15).unwrap(); // moved: the entry at 10 is stale
        s.schedule_lane(lane, 3, 15).unwrap();
        assert!(s.cancel_lane(lane, 3));
        assert_eq!(s.pending_lane(lane, 2), Some(15));
        assert_eq!(
            s.schedule_lane(lane, 0, 12),
            Err(KernelError::LaneOutOfOrder { last: 15, at: 12 })
        );
        let fired = drain(&mut s);
        assert_eq!(
            fired,
            vec![(10, Fired::Lane(lane, 1)), (15, Fired::Lane(lane, 2))]
        );
    }

    #[test]
    fn a_stale_lane_entry_does_not_advance_the_clock() {
        let mut s: Scheduler<u32> = Scheduler::new();
        let lane = s.add_lane(1);
        s.schedule_lane(lane, 0, 5).unwrap();
        s.cancel_lane(lane, 0);
        s.schedule(7, 9).unwrap();
        assert_eq!(s.pop_until(6), None);
        assert_eq!(s.now(), 0);
        assert_eq!(s.pop(), Some((9, Fired::Keyed(7))));
    }

    /// One operation of the reference comparison below.
    #[derive(Debug, Clone)]
    enum Op {
        Keyed { key: u8, delay: u16 },
        Lane { slot: u8, extra: u8 },
        CancelKeyed(u8),
        CancelLane(u8),
        Pop,
    }

    fn op() -> impl Strategy<Value = Op> {
        prop_oneof![
            (0u8..6, 0u16..40).prop_map(|(key, delay)| Op::Keyed { key, delay }),
            (0u8..6, 0u8..5).prop_map(|(slot, extra)| Op::Lane { slot, extra }),
            (0u8..6).prop_map(Op::CancelKeyed),
            (0u8..6).prop_map(Op::CancelLane),
            Just(Op::Pop),
        ]
    }

    proptest! {
        /// Lanes are a storage optimisation only: the merged order equals a single reference
        /// queue ordered by (tick, seq) with reschedule-by-key semantics.
        #[test]
        fn lanes_and_queue_merge_into_one_fifo_order(ops in proptest::collection::vec(op(), 1..120)) {
            let mut s: Scheduler<u32> = Scheduler::new();
            let lane = s.add_lane(6);
            // Reference: key -> (tick, seq); keyed keys 0..6, lane slots as 100 + slot.
            let mut reference: std::collections::BTreeMap<u32, (Tick, u64)> = Default::default();
            let mut seq = 0u64;
            let mut now = 0;
            let mut lane_last = 0;
            let pop_ref = |r: &mut std::collections::BTreeMap<u32, (Tick, u64)>| {
                let (&k, &v) = r.iter().min_by_key(|(_, v)| **v)?;
                r.remove(&k);
                Some((v.0, k))
            };
            for op in ops {
                match op {
                    Op::Keyed { key, delay } => {
                        let at = now + delay as u64;
                        s.schedule(key as u32, at).unwrap();
                        reference.insert(key as u32, (at, seq));
                        seq += 1;
                    }
                    Op::Lane { slot, extra } => {
                        let at = (now + 10).max(lane_last) + extra as u64;
                        lane_last = at;
                        s.schedule_lane(lane, slot as usize, at).unwrap();
                        reference.insert(100 + slot as u32, (at, seq));
                        seq += 1;
                    }
                    Op::CancelKeyed(k) => {
                        prop_assert_eq!(s.cancel(&(k as u32)), reference.remove(&(k as u32)).is_some());
                    }
                    Op::CancelLane(k) => {
                        prop_assert_eq!(s.cancel_lane(lane, k as usize), reference.remove(&(100 + k as u32)).is_some());
                    }
                    Op::Pop => {
                        let got = s.pop().map(|(t, f)| match f {
                            Fired::Keyed(k) => (t, k),
                            Fired::Lane(_, i) => (t, 100 + i as u32),
                        });
                        let want = pop_ref(&mut reference);
                        prop_assert_eq!(got, want);
                        if let Some((t, _)) = want { now = t; }
                        prop_assert_eq!(s.now(), now);
                    }
                }
                prop_assert_eq!(s.len(), reference.len());
            }
        }
    }
}
