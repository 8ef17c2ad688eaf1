//! The negotiation benchmark's economics (MODEL M8.4, M8.6; the authors' earlier planner, the
//! paper's ref. 9): what hunters and gatherers ask, offer, bid and accept, as pure functions,
//! and the length of a gatherer's tour. `trading.rs` drives the trades with them.
//!
//! A choice where M8.4 is silent (see `docs/engine.md`): a gatherer's `d` is the length of the
//! tour from its cell over its queue and the candidate task, visiting the nearest first.

use crate::kernel::Tick;
use crate::model::NegotiationSpec;

/// The settings the protocol uses (incomes, waiting limit and queue capacity are shared, M8.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Economics {
    /// I_h, I_g, I_ex.
    pub incomes: [f64; 3],
    /// α_h, β_h.
    pub hunter_margins: (f64, f64),
    /// α_g, β_g.
    pub gatherer_margins: (f64, f64),
    /// t_h in ticks.
    pub wait: Tick,
    /// q_g.
    pub queue: usize,
}

impl Economics {
    pub(crate) fn new(hunters: &NegotiationSpec, gatherers: &NegotiationSpec) -> Economics {
        Economics {
            incomes: hunters.incomes,
            hunter_margins: hunters.margins,
            gatherer_margins: gatherers.margins,
            wait: crate::model::time_to_ticks(hunters.wait),
            queue: hunters.queue as usize,
        }
    }

    fn i_h(&self) -> f64 {
        self.incomes[0]
    }
    fn i_g(&self) -> f64 {
        self.incomes[1]
    }
    fn i_ex(&self) -> f64 {
        self.incomes[2]
    }

    /// The hunter's profit test for keeping the share `p` of I_ex after travelling `c_h`:
    /// `β_h p I_ex + α_h I_h − c_h > 0`.
    pub(crate) fn hunter_profits(&self, p: f64, c_h: f64) -> bool {
        let (alpha, beta) = self.hunter_margins;
        beta * p * self.i_ex() + alpha * self.i_h() - c_h > 0.0
    }

    /// The hunter's prices `[p1, p2, p3]` (M8.4): p1 the smallest p ∈ {0, 0.01, …, 1} it
    /// profits from, p3 = 0.99, p2 halfway; `None` if no p qualifies (the task is abandoned).
    pub(crate) fn prices(&self, c_h: f64) -> Option<[f64; 3]> {
        let p1 = (0..=100)
            .map(|i| i as f64 / 100.0)
            .find(|&p| self.hunter_profits(p, c_h))?;
        let p3 = 0.99;
        Some([p1, (p1 + p3) / 2.0, p3])
    }

    /// The share of I_ex offered to the gatherer by offer `k` (0, 1, 2): `(1 − p_k) I_ex`.
    pub(crate) fn offer(&self, prices: &[f64; 3], k: usize) -> f64 {
        (1.0 - prices[k]) * self.i_ex()
    }

    /// The gatherer's test for a share `s` with a tour of length `d`: `β_g s + α_g I_g − d > 0`.
    pub(crate) fn gatherer_profits(&self, s: f64, d: f64) -> bool {
        let (alpha, beta) = self.gatherer_margins;
        beta * s + alpha * self.i_g() - d > 0.0
    }

    /// Whether a gatherer with a tour of length `d` is ready for a task: its test with the
    /// whole income, `s = I_ex`.
    pub(crate) fn ready(&self, d: f64) -> bool {
        self.gatherer_profits(self.i_ex(), d)
    }

    /// A gatherer's bid in an auction: the largest share it can leave the hunter,
    /// `(1 − i/100) I_ex` for the smallest i whose share `(i/100) I_ex` passes its test.
    pub(crate) fn bid(&self, d: f64) -> Option<f64> {
        (0..=100)
            .find(|&i| self.gatherer_profits(i as f64 / 100.0 * self.i_ex(), d))
            .map(|i| (1.0 - i as f64 / 100.0) * self.i_ex())
    }

    /// Whether the hunter takes a bid (the share it keeps, in income).
    pub(crate) fn hunter_takes(&self, bid: f64, c_h: f64) -> bool {
        self.hunter_profits(bid / self.i_ex(), c_h)
    }
}

/// The length of a tour from `start` over `stops`, always to the nearest next (ties to the
/// first listed), with the distance function `d`.
pub(crate) fn nearest_first_tour(
    start: u32,
    stops: &[u32],
    mut d: impl FnMut(u32, u32) -> f64,
) -> f64 {
    let mut left: Vec<u32> = stops.to_vec();
    let (mut here, mut total) = (start, 0.0);
    while !left.is_empty() {
        let (i, len) = left.iter().enumerate().map(|(i, &s)| (i, d(here, s))).fold(
            (0, f64::INFINITY),
            |best, c| if c.1 < best.1 { c } else { best },
        );
        total += len;
        here = left.remove(i);
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    fn economics() -> Economics {
        Economics {
            incomes: [140.0, 140.0, 140.0],
            hunter_margins: (0.1, 0.1),
            gatherer_margins: (0.45, 0.45),
            wait: 50_000,
            queue: 1,
        }
    }

    #[test]
    fn m8_4_prices_are_the_smallest_profitable_share_then_halfway_then_0_99() {
        let e = economics();
        // β_h p I_ex + α_h I_h − c_h = 14 p + 14 − c_h > 0: c_h = 20 needs p > 0.43: p1 = 0.43.
        let [p1, p2, p3] = e.prices(20.0).unwrap();
        assert!((p1 - 0.43).abs() < 1e-12 && (p2 - 0.71).abs() < 1e-12 && p3 == 0.99);
        // c_h = 5: even p = 0 profits.
        assert_eq!(e.prices(5.0).unwrap()[0], 0.0);
        // c_h = 28: 14 p + 14 > 28 needs p > 1: abandoned.
        assert_eq!(e.prices(28.0), None);
        // The offers give the gatherer (1 − p) I_ex, most generous first.
        let prices = e.prices(20.0).unwrap();
        assert!((e.offer(&prices, 0) - 79.8).abs() < 1e-9);
        assert!(e.offer(&prices, 1) < e.offer(&prices, 0));
    }

    #[test]
    fn m8_4_gatherers_test_their_share_against_their_tour() {
        let e = economics();
        // 0.45 s + 63 − d > 0.
        assert!(e.gatherer_profits(10.0, 67.0) && !e.gatherer_profits(10.0, 67.5));
        assert!(
            e.ready(125.9) && !e.ready(126.0),
            "ready: with the whole income, 63 + 63 > d"
        );
        // Bid: smallest i with 0.45 · 1.4 i + 63 − d > 0; d = 70 needs i > 11.1: i = 12,
        // leaving the hunter 0.88 · 140.
        assert!((e.bid(70.0).unwrap() - 123.2).abs() < 1e-9);
        assert_eq!(e.bid(126.0), None);
        // The hunter takes a bid it profits from: keeping 123.2 after c_h = 20: 12.32 + 14 > 20.
        assert!(e.hunter_takes(123.2, 20.0) && !e.hunter_takes(50.0, 20.0));
    }

    #[test]
    fn tours_visit_the_nearest_stop_first() {
        // On a line: from 0 over {10, 3}: 3 first (3), then 10 (7): 10.
        let d = |a: u32, b: u32| (a as f64 - b as f64).abs();
        assert_eq!(nearest_first_tour(0, &[10, 3], d), 10.0);
        assert_eq!(nearest_first_tour(5, &[], d), 0.0);
    }
}
