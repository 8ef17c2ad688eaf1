//! Invariants of the engine over random small scenarios (issue 3): no agent on an obstacle;
//! event times never decrease; each task is detected at most once and gathered at most once,
//! and only after its detection; in the perpetual mode there are always m tasks; travelled
//! distance is the sum of the steps taken; no job is ever locked by two agents (the engine's
//! own invariant check runs after every event); the bit-parallel and plain searches agree.

use std::collections::HashMap;

use hgsim::kernel::VecSink;
use hgsim::model::{
    DistanceKind, Footprint, Grid, Moves, NegotiationSpec, PlanOn, Point, Role, Scenario, Start,
    StrategySpec, TieBreak,
};
use hgsim::world::testing;
use hgsim::world::trace::{Event, Xy};
use hgsim::world::Mission;
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Case {
    width: u32,
    height: u32,
    obstacles: Vec<(u32, u32)>,
    hunters: u32,
    gatherers: u32,
    tasks: u32,
    horizon: f64,
    decay: Option<f64>,
    respawn: bool,
    eight: bool,
    euclid: bool,
    speeds: (f64, f64),
    margins: ((f64, f64), (f64, f64)),
    hunters_plan_true: bool,
    gatherers_plan_board: bool,
    sensor: f64,
    seed: u64,
    /// 0 eg, 1 nearest, 2 partition, 3 random-walk, 4 negotiation for both teams (MODEL M8).
    hunter_rule: u8,
    /// 0 eg, 1 nearest.
    gatherer_rule: u8,
    /// One team of generalists instead of hunters and gatherers (M8.5).
    generalists: bool,
    /// The sensors' footprint for every team (M2.4): 0 disc, 1 platform, 2 square.
    footprint: u8,
    /// Ties by a draw from each agent's stream (M9.5) instead of the smallest index.
    random_ties: bool,
    /// The gatherers' own sensor (M2.4), none by default.
    gatherer_sensor: Option<f64>,
}

fn case() -> impl Strategy<Value = Case> {
    (
        (8u32..20, 6u32..16),
        proptest::collection::vec((0u32..20, 0u32..16), 0..40),
        (1u32..4, 1u32..3, 1u32..7),
        (
            20.0f64..120.0,
            proptest::option::of(5.0f64..60.0),
            any::<bool>(),
        ),
        (any::<bool>(), prop::bool::weighted(0.2)),
        (
            prop::sample::select(vec![0.5, 1.0, 2.0]),
            prop::sample::select(vec![0.5, 1.0, 3.0]),
        ),
        ((1.0f64..6.0, 0.0f64..30.0), (1.0f64..8.0, 0.0f64..30.0)),
        (
            prop::bool::weighted(0.2),
            prop::bool::weighted(0.2),
            prop::sample::select(vec![0.0, 1.0, 2.0, 3.0, 4.5]),
        ),
        (any::<u64>(), 0u8..5, 0u8..2, prop::bool::weighted(0.2)),
        (
            0u8..3,
            prop::bool::weighted(0.3),
            proptest::option::weighted(0.3, prop::sample::select(vec![1.0, 2.0])),
        ),
    )
        .prop_map(
            |(
                (w, h),
                obstacles,
                (hunters, gatherers, tasks),
                (horizon, decay, respawn),
                (eight, euclid),
                speeds,
                (mh, mg),
                (hpt, gpb, sensor),
                (seed, hunter_rule, gatherer_rule, generalists),
                (footprint, random_ties, gatherer_sensor),
            )| Case {
                width: w,
                height: h,
                obstacles: obstacles
                    .into_iter()
                    .filter(|&(x, y)| x < w && y < h)
                    .collect(),
                hunters,
                gatherers,
                tasks,
                horizon,
                decay,
                respawn,
                eight,
                euclid,
                speeds,
                margins: ((mh.0, mh.0 + mh.1), (mg.0, mg.0 + mg.1)),
                hunters_plan_true: hpt,
                gatherers_plan_board: gpb,
                sensor,
                seed,
                hunter_rule,
                gatherer_rule,
                generalists,
                footprint,
                random_ties,
                gatherer_sensor,
            },
        )
}

fn scenario(c: &Case) -> Scenario {
    let mut g = Grid::new(c.width as u64, c.height as u64).unwrap();
    for &(x, y) in &c.obstacles {
        g.set_free_at(Point::new(x as i64, y as i64), false);
    }
    // Keep at least one free cell per agent and task.
    let needed = (c.hunters + c.gatherers + c.tasks) as usize;
    let mut i = 0;
    while g.free_count() < needed {
        g.set_free(i, true);
        i += 1;
    }
    let mut s = testing::scenario(
        g,
        &[Point::new(0, 0)],
        &[Point::new(0, 0)],
        c.tasks,
        c.horizon,
    );
    s.seed = c.seed;
    s.map.moves = if c.eight { Moves::Eight } else { Moves::Four };
    s.knowledge.decay = c.decay;
    s.knowledge.distance = if c.euclid {
        DistanceKind::Euclidean
    } else {
        DistanceKind::Path
    };
    s.tasks.respawn = c.respawn;
    let h = s.hunters.as_mut().unwrap();
    h.count = c.hunters;
    h.start = Start::Random;
    h.speed = c.speeds.0;
    h.sensor = Some(c.sensor);
    h.margins.certain = c.margins.0 .0;
    h.margins.uncertain = c.margins.0 .1;
    if c.hunters_plan_true {
        h.plan = PlanOn::True;
    }
    let g = s.gatherers.as_mut().unwrap();
    g.count = c.gatherers;
    g.start = Start::Random;
    g.speed = c.speeds.1;
    g.margins.certain = c.margins.1 .0;
    g.margins.uncertain = c.margins.1 .1;
    if c.gatherers_plan_board {
        g.plan = PlanOn::Board;
    }
    g.sensor = c.gatherer_sensor;
    for team in [s.hunters.as_mut().unwrap(), s.gatherers.as_mut().unwrap()] {
        team.footprint = Footprint::ALL[c.footprint as usize];
        if c.random_ties {
            team.ties = TieBreak::Random;
        }
    }
    let rule = |n: u8| match n {
        0 => StrategySpec::Eg,
        1 => StrategySpec::Nearest,
        2 => StrategySpec::Partition,
        _ => StrategySpec::RandomWalk { flight: Some(4.0) },
    };
    s.hunters.as_mut().unwrap().strategy = rule(c.hunter_rule);
    s.gatherers.as_mut().unwrap().strategy = rule(c.gatherer_rule);
    if c.hunter_rule == 4 && !c.generalists {
        // Both teams negotiate (M8.6), with incomes small enough that trades also fail.
        let spec = |margins| {
            StrategySpec::Negotiation(NegotiationSpec {
                incomes: [40.0, 40.0, 40.0],
                margins,
                wait: 6.0,
                queue: 2,
            })
        };
        s.hunters.as_mut().unwrap().strategy = spec((0.3, 0.3));
        s.gatherers.as_mut().unwrap().strategy = spec((0.2, 0.2));
    }
    if c.generalists {
        let mut team = s.hunters.take().unwrap();
        let g = s.gatherers.take().unwrap();
        team.role = Role::Generalists;
        team.count += g.count;
        team.plan = PlanOn::Board;
        team.strategy = rule(c.gatherer_rule);
        s.generalists = Some(team);
    }
    s
}

fn run(s: &Scenario, bit_parallel: bool) -> (Vec<(u64, Event)>, hgsim::world::RunOutcome) {
    let mut m = Mission::new(s, 0, hgsim::strategy::for_agents(s).unwrap());
    m.set_checking(true);
    m.set_bit_parallel(bit_parallel);
    let mut sink = VecSink::default();
    let out = m.run(&mut sink);
    (sink.events, out)
}

fn step_length(a: Xy, b: Xy) -> f64 {
    let (dx, dy) = (
        (a.0 as i64 - b.0 as i64).abs(),
        (a.1 as i64 - b.1 as i64).abs(),
    );
    assert!(
        dx <= 1 && dy <= 1 && dx + dy >= 1,
        "a step moves to a neighbour: {a:?} -> {b:?}"
    );
    if dx + dy == 2 {
        std::f64::consts::SQRT_2
    } else {
        1.0
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn missions_keep_their_invariants(c in case()) {
        let s = scenario(&c);
        // The engine checks its own invariants after every event (Mission::set_checking).
        let (events, out) = run(&s, true);
        let mut last = 0;
        let mut detected: HashMap<u32, u64> = HashMap::new();
        let mut gathered: HashMap<u32, u64> = HashMap::new();
        let mut pos: HashMap<u32, Xy> = HashMap::new();
        let mut travelled: HashMap<u32, f64> = HashMap::new();
        let mut live = 0i64;
        for (i, (t, e)) in events.iter().enumerate() {
            prop_assert!(*t >= last, "event times never decrease");
            last = *t;
            match e {
                Event::Place { agent, cell, .. } => { pos.insert(*agent, *cell); }
                Event::Task { .. } => live += 1,
                Event::Spawn { .. } => live += 1,
                Event::Arrive { agent, cell } => {
                    let from = pos[agent];
                    *travelled.entry(*agent).or_default() += step_length(from, *cell);
                    prop_assert!(s.grid.is_free_at(Point::new(cell.0 as i64, cell.1 as i64)), "no agent on an obstacle");
                    pos.insert(*agent, *cell);
                }
                Event::Detect { tasks, .. } => {
                    for task in tasks {
                        prop_assert!(detected.insert(*task, *t).is_none(), "task {task} detected twice");
                    }
                }
                // Negotiation (M8.4): a posted task is detected; an abandoned one is not any more.
                Event::Protocol(p) if p.kind == "Post" => {
                    let task = p.id("task");
                    prop_assert!(detected.insert(task, *t).is_none(), "task {task} posted twice");
                }
                Event::Protocol(p) if p.kind == "Abandon" => {
                    detected.remove(&p.id("task"));
                }
                Event::Gather { task, .. } => {
                    prop_assert!(detected.contains_key(task), "task {task} gathered before detection");
                    prop_assert!(gathered.insert(*task, *t).is_none(), "task {task} gathered twice");
                    live -= 1;
                    // The replacement is placed within the same event (M3.4): the next line.
                    if c.respawn {
                        let next = events.get(i + 1).map(|(_, e)| e);
                        let room = s.grid.free_count() > (c.tasks + c.hunters + c.gatherers) as usize;
                        if room {
                            prop_assert!(matches!(next, Some(Event::Spawn { .. })), "a gathered task is replaced at once");
                        }
                    }
                }
                _ => {}
            }
            if c.respawn && !matches!(e, Event::Gather { .. } | Event::Task { .. }) && live > 0 {
                let room = s.grid.free_count() > (c.tasks + c.hunters + c.gatherers) as usize;
                if room {
                    prop_assert_eq!(live, c.tasks as i64, "m tasks at every event");
                }
            }
        }
        for a in &out.agents {
            let sum = travelled.get(&a.id).copied().unwrap_or(0.0);
            prop_assert!((sum - a.distance).abs() < 1e-9, "agent {}: distance {} vs steps {}", a.id, a.distance, sum);
        }
        prop_assert_eq!(out.tasks_gathered as usize, gathered.len());
    }

    #[test]
    fn bit_parallel_searches_change_nothing(c in case()) {
        let s = scenario(&c);
        let (fast, a) = run(&s, true);
        let (slow, b) = run(&s, false);
        prop_assert_eq!(fast, slow);
        prop_assert_eq!(a, b);
    }
}

/// Found by the property test above: a negotiating hunter that stopped to trade released its
/// frontier although another hunter had taken it over (M4.4), so a third hunter could choose a
/// job locked by the second. The engine's own checks (`set_checking`) panic on that. (Its seed
/// was re-found when failed trades stopped re-opening tasks (MODEL M8.4) and the first case
/// no longer reached the takeover: seed 90 is the first of the same configuration that does.)
#[test]
fn a_trading_hunter_does_not_free_a_lock_taken_from_it() {
    let c = Case {
        width: 19,
        height: 11,
        obstacles: vec![(0, 0), (6, 1), (0, 8)],
        hunters: 3,
        gatherers: 2,
        tasks: 4,
        horizon: 73.014596406694,
        decay: None,
        respawn: true,
        eight: false,
        euclid: false,
        speeds: (1.0, 0.5),
        margins: ((3.460152712343162, 30.280220764185444), (1.0, 1.0)),
        hunters_plan_true: false,
        gatherers_plan_board: false,
        sensor: 1.0,
        seed: 90,
        hunter_rule: 4,
        gatherer_rule: 0,
        generalists: false,
        footprint: 0,
        random_ties: false,
        gatherer_sensor: None,
    };
    let (events, _) = run(&scenario(&c), true);
    // The case is the one that broke: hunter 0 stops to trade after hunter 2 took its frontier.
    let taken = events.iter().any(|(_, e)| {
        matches!(
            e,
            Event::Decide {
                agent: 2,
                took_from: Some(0),
                ..
            }
        )
    });
    let lost_then_stop = events.windows(2).any(|w| {
        matches!(
            (&w[0].1, &w[1].1),
            (Event::Lost { agent: 0, .. }, Event::Stop { agent: 0 })
        )
    });
    assert!(
        taken && lost_then_stop,
        "the case no longer exercises the takeover"
    );
}
