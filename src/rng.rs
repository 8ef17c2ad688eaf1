//! Seeds and random streams (MODEL M7.1).
//!
//! Run `k` of a scenario with seed `s` gets a seed derived from `(s, k)` alone. Each kind of
//! randomness draws from its own stream, so that changing one strategy's draws never moves
//! the tasks another variant sees (common random numbers). The map's `scatter` draws from the
//! scenario's map stream, which depends on `s` only: every run of a scenario has the same map.

use rand::SeedableRng;
pub use rand::{Rng, RngExt};
use rand_xoshiro::Xoshiro256PlusPlus;

/// The generator behind every stream: xoshiro256++, seeded through SplitMix64.
pub type StreamRng = Xoshiro256PlusPlus;

/// The independent streams of one run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stream {
    /// Agents' random and border start cells.
    Starts,
    /// Initial task placement and respawns.
    Tasks,
    /// The own randomness of the strategy of agent `n` (agents numbered in agent order).
    Agent(u32),
}

/// SplitMix64's finaliser: a bijective mix of 64 bits.
pub(crate) fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The seed of run `run` of a scenario with seed `scenario_seed` (MODEL M7.1).
pub(crate) fn run_seed(scenario_seed: u64, run: u64) -> u64 {
    mix64(mix64(scenario_seed) ^ run.wrapping_mul(0xd1b5_4a32_d192_ed03))
}

/// A stream of a run: the run seed's generator, jumped 2^128 steps once per stream number so
/// that streams never overlap.
pub fn stream(run_seed: u64, which: Stream) -> StreamRng {
    let jumps = match which {
        Stream::Starts => 0,
        Stream::Tasks => 1,
        Stream::Agent(n) => 2 + n as u64,
    };
    let mut rng = StreamRng::seed_from_u64(run_seed);
    for _ in 0..jumps {
        rng.jump();
    }
    rng
}

/// The scenario's map stream (LANGUAGE L2.1 `scatter`): from the scenario seed alone.
pub(crate) fn map_stream(scenario_seed: u64) -> StreamRng {
    let mut rng = StreamRng::seed_from_u64(mix64(scenario_seed ^ 0x6d61_705f_7374_726d));
    rng.long_jump();
    rng
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let s = run_seed(2021, 3);
        assert_eq!(s, run_seed(2021, 3));
        assert_ne!(s, run_seed(2021, 4));
        assert_ne!(s, run_seed(2022, 3));
        let a: u64 = stream(s, Stream::Tasks).random();
        let b: u64 = stream(s, Stream::Tasks).random();
        let c: u64 = stream(s, Stream::Starts).random();
        let d: u64 = stream(s, Stream::Agent(0)).random();
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert_ne!(a, d);
    }
}
