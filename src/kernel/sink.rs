//! Sinks: where events leave the simulation. Traces, replays and statistics are sinks.

use super::Tick;

/// Receives every recorded event with its time. The simulation never reads back from a sink.
pub trait Sink<E> {
    fn record(&mut self, at: Tick, event: &E);

    /// Whether the sink wants expensive optional detail (e.g. every candidate a decision
    /// weighed). Producers skip building such detail when it returns `false`.
    fn wants_detail(&self) -> bool {
        false
    }

    /// Whether the sink cannot take more (a recording's budget is spent, an output failed):
    /// the producer then stops early, and what it returns is incomplete and to be
    /// discarded. Asked after each kernel event; never true for a sink that keeps up.
    fn wants_stop(&self) -> bool {
        false
    }
}

/// Discards everything; the sink of plain runs.
#[derive(Debug, Default, Clone, Copy)]
pub struct NullSink;

impl<E> Sink<E> for NullSink {
    #[inline]
    fn record(&mut self, _at: Tick, _event: &E) {}
}

/// Keeps every event in memory, in order.
///
/// ```
/// use hgsim::kernel::{Sink, VecSink};
///
/// let mut sink = VecSink::default();
/// sink.record(1000, &"arrived");
/// assert_eq!(sink.events, vec![(1000, "arrived")]);
/// ```
#[derive(Debug, Clone)]
pub struct VecSink<E> {
    pub events: Vec<(Tick, E)>,
    pub detail: bool,
}

impl<E> Default for VecSink<E> {
    fn default() -> Self {
        VecSink {
            events: Vec::new(),
            detail: false,
        }
    }
}

impl<E: Clone> Sink<E> for VecSink<E> {
    fn record(&mut self, at: Tick, event: &E) {
        self.events.push((at, event.clone()));
    }

    fn wants_detail(&self) -> bool {
        self.detail
    }
}

impl<E, S: Sink<E> + ?Sized> Sink<E> for &mut S {
    #[inline]
    fn record(&mut self, at: Tick, event: &E) {
        (**self).record(at, event)
    }

    fn wants_detail(&self) -> bool {
        (**self).wants_detail()
    }

    fn wants_stop(&self) -> bool {
        (**self).wants_stop()
    }
}
