//! The fast paths of decisions against the plain searches at paper scale (issue 14): large
//! margins (whole-row reach sets past the 63-cell window, R_u past the map's side), many agents,
//! obstacles that decay and are seen again inside cached reach sets, on maps wide enough that
//! windows and whole rows both occur. Every mission must give the same trace and outcome with
//! `Mission::set_bit_parallel(true)` as with the plain breadth-first searches.

use hgsim::kernel::VecSink;
use hgsim::model::{Grid, Point, Scenario, Start};
use hgsim::world::testing;
use hgsim::world::Mission;
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Case {
    width: u32,
    height: u32,
    /// Walls across the map with one gap each (detours longer than Manhattan distances), and
    /// scattered obstacles as a percentage of cells.
    walls: Vec<(u32, bool)>,
    density: u32,
    hunters: u32,
    gatherers: u32,
    margins: (f64, f64),
    decay: Option<f64>,
    horizon: f64,
    seed: u64,
}

fn case() -> impl Strategy<Value = Case> {
    (
        (64u32..132, 16u32..50),
        proptest::collection::vec((0u32..140, any::<bool>()), 0..4),
        0u32..25,
        (1u32..16, 1u32..6),
        (
            prop::sample::select(vec![3.0, 10.0, 40.0, 61.0, 64.0, 70.0, 136.0]),
            prop::sample::select(vec![0.0, 30.0, 100.0, 200.0]),
        ),
        proptest::option::weighted(0.8, 3.0f64..40.0),
        (20.0f64..60.0, any::<u64>()),
    )
        .prop_map(
            |(
                (width, height),
                walls,
                density,
                (hunters, gatherers),
                (rc, extra),
                decay,
                (horizon, seed),
            )| Case {
                width,
                height,
                walls,
                density,
                hunters,
                gatherers,
                margins: (rc, rc + extra),
                decay,
                horizon,
                seed,
            },
        )
}

fn scenario(c: &Case) -> Scenario {
    let mut g = Grid::new(c.width as u64, c.height as u64).unwrap();
    let mut state = c.seed | 1;
    for cell in 0..c.width * c.height {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        if state % 100 < c.density as u64 {
            g.set_free(cell, false);
        }
    }
    for &(at, across) in &c.walls {
        if across {
            let (y, gap) = (at % c.height, at % c.width);
            for x in (0..c.width).filter(|&x| x != gap) {
                g.set_free_at(Point::new(x as i64, y as i64), false);
            }
        } else {
            let (x, gap) = (at % c.width, at % c.height);
            for y in (0..c.height).filter(|&y| y != gap) {
                g.set_free_at(Point::new(x as i64, y as i64), false);
            }
        }
    }
    let mut s = testing::scenario(g, &[Point::new(0, 0)], &[Point::new(0, 0)], 12, c.horizon);
    s.seed = c.seed;
    s.knowledge.decay = c.decay;
    s.tasks.respawn = true;
    for (team, count) in [
        (s.hunters.as_mut().unwrap(), c.hunters),
        (s.gatherers.as_mut().unwrap(), c.gatherers),
    ] {
        team.count = count;
        team.start = Start::Random;
        team.margins.certain = c.margins.0;
        team.margins.uncertain = c.margins.1;
    }
    s
}

fn run(
    s: &Scenario,
    bit_parallel: bool,
) -> (
    Vec<(u64, hgsim::world::trace::Event)>,
    hgsim::world::RunOutcome,
) {
    let mut m = Mission::new(s, 0, hgsim::strategy::for_agents(s).unwrap());
    m.set_bit_parallel(bit_parallel);
    let mut sink = VecSink::default();
    let out = m.run(&mut sink);
    (sink.events, out)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn large_margins_many_agents_and_decay_change_nothing(c in case()) {
        let s = scenario(&c);
        let (fast, a) = run(&s, true);
        let (slow, b) = run(&s, false);
        prop_assert!(fast.len() > 10, "the mission did something");
        prop_assert_eq!(fast, slow);
        prop_assert_eq!(a, b);
    }
}

/// The paper's confined map with the large cases: 16 hunters and 8 gatherers, margins
/// 70 .. 136 (whole-row reach sets for both counters) and a mid point of the Figure 6a grid,
/// 61 .. 106 (windows wider than 64 columns), with a short decay so that obstacles decay and
/// are seen again inside cached reach sets.
#[test]
fn the_confined_map_at_paper_scale_is_unchanged_by_the_fast_paths() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper/confined.hgs");
    let base = hgsim::lang::check_file(std::path::Path::new(path))
        .scenario
        .expect("the confined scenario checks");
    for (hunters, gatherers, rc, ru, decay) in [
        (16, 8, 10.0, 110.0, 30.0),
        (4, 2, 70.0, 136.0, 20.0),
        (4, 2, 61.0, 106.0, 20.0),
    ] {
        let mut s = base.clone();
        s.horizon = 50.0;
        s.knowledge.decay = Some(decay);
        let h = s.hunters.as_mut().unwrap();
        h.count = hunters;
        h.margins.certain = rc;
        h.margins.uncertain = ru;
        s.gatherers.as_mut().unwrap().count = gatherers;
        let (fast, a) = run(&s, true);
        let (slow, b) = run(&s, false);
        assert!(a.events > 200, "{hunters}+{gatherers}: {} events", a.events);
        assert_eq!(fast, slow, "{hunters}+{gatherers} margins {rc}..{ru}");
        assert_eq!(a, b);
    }
}
