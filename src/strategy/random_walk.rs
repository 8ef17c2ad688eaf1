//! `random-walk` (MODEL M8.2, M8.6; the paper's ref. 41, Pang et al. 2021, a truncated
//! random walk): a hunter draws a direction uniformly among its move directions, then a
//! flight length `L = 1 / (1 − u (1 − 1/L_max))` from one uniform `u` (a power law
//! `p(L) ∝ L⁻²` truncated to `[1, L_max]`), and walks `max(1, ⌊L/ℓ⌋)` steps of length `ℓ` in
//! that direction. The engine ends a flight at the grid's edge, at an obstacle of the
//! hunter's planning map, or at a bump, and asks for the next one at once. Walkers hold no jobs.

use crate::model::Moves;
use crate::rng::RngExt;
use crate::world::decision::{Choice, DecisionCtx, Flight, Strategy};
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

    fn choose(&mut self, _ctx: &mut DecisionCtx<'_>) -> Option<Choice> {
        None
    }

    fn walks(&self) -> bool {
        true
    }

    fn flight(&mut self, ctx: &mut DecisionCtx<'_>) -> Option<Flight> {
        let directions: &[(i32, i32)] = match ctx.world().moves {
            Moves::Four => &FOUR,
            Moves::Eight => &EIGHT,
        };
        // The direction first, then the length (M8.6).
        let (dx, dy) = directions[ctx.rng().random_range(0..directions.len())];
        let u: f64 = ctx.rng().random();
        let step_length = if dx != 0 && dy != 0 { SQRT2 } else { 1.0 };
        Some(Flight {
            dx,
            dy,
            steps: Self::flight_steps(u, self.max_flight, step_length),
        })
    }
}
