//! `random-walk` (MODEL M8.2, M8.6; the paper's ref. 41, Pang et al. 2021, a truncated
//! random walk): a hunter draws a direction uniformly among its move directions, then a
//! flight length `L = 1 / (1 − u (1 − 1/L_max))` from one uniform `u` (a power law
//! `p(L) ∝ L⁻²` truncated to `[1, L_max]`), and walks `max(1, ⌊L/ℓ⌋)` steps of length `ℓ` in
//! that direction. The engine walks the flight ([`Plan::Flight`]), ends it at the grid's edge,
//! at an obstacle of the hunter's planning map, or at a bump, and asks for the next one at
//! once. Walkers hold no jobs.

use crate::model::{Moves, StrategySpec};
use crate::rng::RngExt;
use crate::world::decision::{DecisionCtx, Flight, Plan, Strategy};
use crate::world::paths::SQRT2;

/// The move directions in a fixed order (increasing index of the cell entered).
const FOUR: [(i32, i32); 4] = [(0, -1), (-1, 0), (1, 0), (0, 1)];
const EIGHT: [(i32, i32); 8] = [
    (-1, -1),
    (0, -1),
    (1, -1),
    (-1, 0),
    (1, 0),
    (-1, 1),
    (0, 1),
    (1, 1),
];

/// The truncated random walk.
///
/// ```
/// use hgsim::strategy::RandomWalk;
/// // L = 1 / (1 − u (1 − 1/L_max)): u = 0 gives L = 1; L_max = 25, u = 0.99 gives 20.16.
/// assert_eq!(RandomWalk::flight_steps(0.0, 25.0, 1.0), 1);
/// assert_eq!(RandomWalk::flight_steps(0.99, 25.0, 1.0), 20);
/// assert_eq!(RandomWalk::flight_steps(0.99, 25.0, std::f64::consts::SQRT_2), 14, "diagonal steps");
/// ```
#[derive(Debug, Clone, Copy)]
pub struct RandomWalk {
    /// L_max, in cells.
    pub max_flight: f64,
}

impl RandomWalk {
    /// The walk `strategy random-walk { flight L }` asks for; without `flight`, L_max is a
    /// quarter of the map's larger side (MODEL M8.2), and never below one cell.
    pub(crate) fn for_spec(spec: &StrategySpec, ctx: &super::registry::BuildCtx) -> RandomWalk {
        let flight = match spec {
            StrategySpec::RandomWalk { flight } => *flight,
            _ => None,
        };
        RandomWalk {
            max_flight: flight.unwrap_or(ctx.larger_side / 4.0).max(1.0),
        }
    }

    /// The steps of a flight for the uniform draw `u` (M8.6): `max(1, ⌊L/ℓ⌋)` with
    /// `L = 1 / (1 − u (1 − 1/L_max))`.
    pub fn flight_steps(u: f64, max_flight: f64, step_length: f64) -> u32 {
        let l = 1.0 / (1.0 - u * (1.0 - 1.0 / max_flight));
        let steps = (l / step_length).floor();
        if steps.is_finite() {
            steps.clamp(1.0, u32::MAX as f64) as u32
        } else {
            max_flight.max(1.0) as u32
        }
    }
}

impl Strategy for RandomWalk {
    fn name(&self) -> &str {
        "random-walk"
    }

    fn plan(&mut self, ctx: &mut DecisionCtx<'_>) -> Plan {
        let directions: &[(i32, i32)] = match ctx.world().moves {
            Moves::Four => &FOUR,
            Moves::Eight => &EIGHT,
        };
        // The direction first, then the length (M8.6).
        let (dx, dy) = directions[ctx.rng().random_range(0..directions.len())];
        let u: f64 = ctx.rng().random();
        let step_length = if dx != 0 && dy != 0 { SQRT2 } else { 1.0 };
        Plan::Flight(Flight {
            dx,
            dy,
            steps: Self::flight_steps(u, self.max_flight, step_length),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Point;
    use crate::rng::{stream, Stream};
    use crate::world::testing::{grid, world};

    #[test]
    fn m8_6_a_flight_draws_its_direction_then_its_length_from_the_agents_stream() {
        let (w, mut c) = world(
            grid(&["........"; 8]),
            &[Point::new(3, 3)],
            (10.0, 110.0),
            &[],
            (3.0, 6.0),
        );
        let mut rng = stream(9, Stream::Agent(0));
        let mut copy = rng.clone();
        let mut ctx = DecisionCtx::new(&w, &mut c, 0, &mut rng, false);
        let Plan::Flight(f) = RandomWalk { max_flight: 25.0 }.plan(&mut ctx) else {
            panic!("a walker plans flights")
        };
        let d = FOUR[copy.random_range(0..4)];
        let u: f64 = copy.random();
        assert_eq!((f.dx, f.dy), d);
        assert_eq!(f.steps, RandomWalk::flight_steps(u, 25.0, 1.0));
        assert!(f.steps >= 1 && f.steps <= 25);
    }

    #[test]
    fn flight_lengths_follow_the_truncated_power_law() {
        // P(L ≥ x) for p(L) ∝ L⁻² on [1, L_max] is (1/x − 1/L_max) / (1 − 1/L_max); with
        // L_max = 25 and whole steps, P(steps ≥ 2) = (1/2 − 1/25) / (24/25) = 0.479166…
        let n = 20_000;
        let long = (0..n)
            .filter(|&i| RandomWalk::flight_steps((i as f64 + 0.5) / n as f64, 25.0, 1.0) >= 2)
            .count();
        let share = long as f64 / n as f64;
        assert!((share - 0.4791666).abs() < 1e-3, "{share}");
    }
}
