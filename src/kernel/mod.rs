//! The discrete-event kernel: integer time, one event order, keyed events and sinks.
//!
//! The kernel knows nothing of robots. It owns the clock and the order of events
//! (MODEL M1.4–M1.5): events are ordered by `(tick, sequence number)`, so events scheduled for
//! the same tick run in the order in which they were scheduled (FIFO). Every event has a key;
//! scheduling a key that is already pending moves it (it gets a new sequence number, as if
//! scheduled anew), cancelling removes it. A cancelled event is gone: it never fires and never
//! moves the clock. Scheduling before `now` is an error, not something to clamp.
//!
//! For speed there are two kinds of storage behind the one order: a keyed priority queue for
//! events that can be moved or cancelled at any time, and FIFO *lanes* for events whose time
//! only ever grows in the order they are scheduled (e.g. a fixed delay after "now", like
//! knowledge decay). Both draw sequence numbers from one counter and [`Scheduler::pop`] merges
//! them by `(tick, seq)`, so the order is exactly that of a single queue.

mod scheduler;
mod sink;

pub use scheduler::{Fired, KernelError, LaneId, Scheduler};
pub use sink::{NullSink, Sink, VecSink};

/// Simulated time in ticks. One time unit of the model is 1000 ticks (MODEL M1.4).
pub type Tick = u64;
