//! Golden traces (LANGUAGE L4.3, L4.5): small scenarios under `tests/golden/`, each built to
//! show one behaviour of the model, with its whole trace as an insta snapshot.
//!
//! A snapshot is the trace file exactly as `hgsim trace tests/golden/NAME.hgs --out FILE`
//! writes it (header comment with the relative path, then one `(t: TICKS, e: EVENT)` line per
//! event), so any change of behaviour shows up as a snapshot diff. Each test also checks its
//! behaviour on the events themselves, so that it fails when the scenario stops showing the
//! behaviour, not only when the trace changes. Each `.hgs` file says in its opening comment
//! what it shows, with which agents, cells and times.
//!
//! New or changed snapshots: `INSTA_UPDATE=always cargo test --test suite golden_traces::`, then read
//! the diff.

use std::path::Path;

use hgsim::app::load::Overrides;
use hgsim::experiment::runner;
use hgsim::kernel::{Tick, VecSink};
use hgsim::model::{Point, Role, Scenario};
use hgsim::report::trace;
use hgsim::world::paths;
use hgsim::world::trace::{Event, JobRef, Margin, ProtocolEvent, Xy};

/// No golden trace should grow beyond this: they are meant to be read.
const MAX_EVENTS: usize = 300;

/// One golden scenario's run 0: the scenario, its events and its trace file text.
struct Golden {
    scenario: Scenario,
    events: Vec<(Tick, Event)>,
    text: String,
}

fn golden(name: &str) -> Golden {
    let relative = format!("tests/golden/{name}.hgs");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(&relative);
    let checked = hgsim::lang::check_file(&path);
    let scenario = checked
        .scenario
        .unwrap_or_else(|| panic!("{relative} is invalid: {:?}", checked.diagnostics));
    assert_eq!(
        scenario.runs, 1,
        "{relative}: golden scenarios have one run"
    );
    let mut sink = VecSink::<Event>::default();
    runner::run_one(&scenario, 0, &mut sink).unwrap();
    let lines: Vec<String> = sink
        .events
        .iter()
        .map(|(t, e)| trace::line(*t, e))
        .collect();
    assert!(
        lines.len() <= MAX_EVENTS,
        "{relative}: {} events; keep golden traces short",
        lines.len()
    );
    let header =
        hgsim::app::trace::header(&scenario, Path::new(&relative), 0, &Overrides::default());
    Golden {
        text: trace::file(&header, &lines),
        events: sink.events,
        scenario,
    }
}

impl Golden {
    fn margins(&self, role: Role) -> (f64, f64) {
        let m = self.scenario.team(role).expect("team").margins;
        (m.certain, m.uncertain)
    }

    /// Indices of the events that satisfy `f`.
    fn find(&self, f: impl Fn(&Event) -> bool) -> Vec<usize> {
        (0..self.events.len())
            .filter(|&i| f(&self.events[i].1))
            .collect()
    }

    fn first(&self, what: &str, f: impl Fn(&Event) -> bool) -> usize {
        *self
            .find(f)
            .first()
            .unwrap_or_else(|| panic!("no {what} in the trace:\n{}", self.text))
    }

    fn tick(&self, i: usize) -> Tick {
        self.events[i].0
    }

    /// Where `agent` stands just before event `i`: its last arrival (or its start).
    fn position_before(&self, i: usize, agent: u32) -> Xy {
        self.events[..i]
            .iter()
            .rev()
            .find_map(|(_, e)| match e {
                Event::Arrive { agent: a, cell } | Event::Place { agent: a, cell, .. }
                    if *a == agent =>
                {
                    Some(*cell)
                }
                _ => None,
            })
            .unwrap_or_else(|| panic!("agent {agent} is never placed"))
    }

    /// The cell of a task, from its placement.
    fn task_cell(&self, task: u32) -> Xy {
        self.events
            .iter()
            .find_map(|(_, e)| match e {
                Event::Task { task: t, cell } | Event::Spawn { task: t, cell } if *t == task => {
                    Some(*cell)
                }
                _ => None,
            })
            .unwrap_or_else(|| panic!("task {task} is never placed"))
    }

    fn job_cell(&self, job: JobRef) -> Xy {
        match job {
            JobRef::Frontier(c) => c,
            JobRef::Task(t) => self.task_cell(t),
        }
    }

    /// Shortest path length on the true map (the gatherers' planning map, MODEL M2.6).
    fn true_distance(&self, a: Xy, b: Xy) -> f64 {
        let grid = &self.scenario.grid;
        let index = |c: Xy| grid.index(Point::new(c.0 as i64, c.1 as i64)).unwrap();
        paths::distance(grid.as_ref(), self.scenario.map.moves, index(a), index(b)).expect("a path")
    }

    /// The events of one agent, with their indices.
    fn of_agent(&self, agent: u32) -> Vec<(usize, &Event)> {
        self.events
            .iter()
            .enumerate()
            .filter(|(_, (_, e))| agent_of(e) == Some(agent))
            .map(|(i, (_, e))| (i, e))
            .collect()
    }
}

/// The agent an event is about, if any.
fn agent_of(e: &Event) -> Option<u32> {
    e.agent()
}

fn decide_of(e: &Event, who: u32) -> Option<(JobRef, Margin, f64, f64, Option<u32>)> {
    match e {
        Event::Decide {
            agent,
            job,
            margin,
            distance,
            gain,
            took_from,
            ..
        } if *agent == who => Some((*job, *margin, *distance, *gain, *took_from)),
        _ => None,
    }
}

fn is_arrive_of(e: &Event, who: u32) -> bool {
    matches!(e, Event::Arrive { agent, .. } if *agent == who)
}

fn euclidean(a: Xy, b: Xy) -> f64 {
    let dx = a.0 as f64 - b.0 as f64;
    let dy = a.1 as f64 - b.1 as f64;
    (dx * dx + dy * dy).sqrt()
}

const HUNTER: u32 = 0;

#[test]
fn a_pending_task_is_locked_when_the_gatherer_comes_within_its_certainty_radius() {
    // MODEL M4.4, M5.2, M9.8: a UPM job is pending; at the first arrival within R_c it locks.
    let g = golden("cpm-lock");
    let gatherer = 1;
    let (rc, _) = g.margins(Role::Gatherers);
    let decided = g.first("gatherer decision", |e| decide_of(e, gatherer).is_some());
    let (job, margin, distance, _, _) = decide_of(&g.events[decided].1, gatherer).unwrap();
    assert_eq!(margin, Margin::Upm, "the task is first seen beyond R_c");
    assert!(distance > rc, "decided at {distance}, R_c = {rc}");
    let locks = g.find(|e| matches!(e, Event::Lock { .. }));
    assert_eq!(locks.len(), 1, "one lock:\n{}", g.text);
    let lock = locks[0];
    assert_eq!(
        g.events[lock].1,
        Event::Lock {
            agent: gatherer,
            job
        }
    );
    assert!(lock > decided);
    // The lock comes at the first arrival within R_c, not before and not later.
    assert!(is_arrive_of(&g.events[lock - 1].1, gatherer));
    let task = g.job_cell(job);
    let here = g.position_before(lock, gatherer);
    let before = g.position_before(lock - 1, gatherer);
    assert!(g.true_distance(here, task) <= rc, "locked at {here:?}");
    assert!(
        g.true_distance(before, task) > rc,
        "not locked at {before:?}"
    );
    let JobRef::Task(t) = job else {
        panic!("a gatherer's job is a task")
    };
    let gathered = g.first("gather", |e| {
        *e == Event::Gather {
            agent: gatherer,
            task: t,
        }
    });
    assert!(gathered > lock);
    insta::assert_snapshot!("cpm-lock", g.text);
}

#[test]
fn a_closer_hunter_takes_over_a_pending_frontier_and_the_first_holder_loses_it() {
    // MODEL M4.4: a job pending for another agent may be taken by an agent that has it in its
    // CPM; M5.2: the former holder finds it lost at its next arrival.
    let g = golden("upm-takeover");
    let (first, second) = (0, 1);
    let (rc, _) = g.margins(Role::Hunters);
    let pending = g.first("hunter 0's decision", |e| decide_of(e, first).is_some());
    let (job, margin, distance, _, took) = decide_of(&g.events[pending].1, first).unwrap();
    assert_eq!(
        (margin, took),
        (Margin::Upm, None),
        "hunter 0 holds it pending"
    );
    assert!(distance > rc);
    let taken = g.first("hunter 1's decision", |e| decide_of(e, second).is_some());
    let (job1, margin1, distance1, _, took1) = decide_of(&g.events[taken].1, second).unwrap();
    assert_eq!(job1, job, "hunter 1 takes the same frontier");
    assert_eq!(margin1, Margin::Cpm);
    assert!(distance1 <= rc);
    assert_eq!(took1, Some(first), "the decision names the former holder");
    assert!(taken > pending);
    // Hunter 0's next events: it arrives, finds the job lost, and decides anew.
    let after: Vec<&Event> = g
        .of_agent(first)
        .into_iter()
        .filter(|&(i, _)| i > pending)
        .map(|(_, e)| e)
        .collect();
    assert!(is_arrive_of(after[0], first), "{:?}", after[0]);
    assert_eq!(*after[1], Event::Lost { agent: first, job });
    assert!(decide_of(after[2], first).is_some_and(|d| d.0 != job));
    insta::assert_snapshot!("upm-takeover", g.text);
}

#[test]
fn decay_makes_explored_cells_frontiers_again_and_they_are_explored_again() {
    // MODEL M3.5: a cell not seen for D becomes unknown; M2.3: beside a known free cell it is
    // a frontier again; M5.7: that wakes the idle hunter.
    let g = golden("decay-regrowth");
    let decay = hgsim::model::time_to_ticks(g.scenario.knowledge.decay.expect("a decay"));
    let decays = g.find(|e| matches!(e, Event::Decay { .. }));
    assert!(!decays.is_empty());
    assert_eq!(
        g.tick(decays[0]),
        decay,
        "cells seen at t = 0 decay first, at D"
    );
    let idle = g.first("idle hunter", |e| *e == Event::Idle { agent: HUNTER });
    assert!(
        idle < decays[0],
        "the hunter has explored everything before"
    );
    assert_eq!(g.events[decays[0] + 1].1, Event::Wake { agent: HUNTER });
    // Some cell is a job, explored, decays, is a job again and is explored again.
    let mut regrown = Vec::new();
    for &d in &decays {
        let Event::Decay { cell } = g.events[d].1 else {
            unreachable!()
        };
        let job = JobRef::Frontier(cell);
        let done = |e: &Event| *e == Event::Done { agent: HUNTER, job };
        let chosen = |e: &Event| decide_of(e, HUNTER).is_some_and(|x| x.0 == job);
        let before = g.find(done).into_iter().any(|i| i < d);
        let again = g.find(chosen).into_iter().find(|&i| i >= d);
        if let (true, Some(again)) = (before, again) {
            if g.find(done).into_iter().any(|i| i > again) {
                regrown.push(cell);
            }
        }
    }
    assert!(
        regrown.contains(&Xy(5, 0)),
        "cells explored twice: {regrown:?}"
    );
    insta::assert_snapshot!("decay-regrowth", g.text);
}

#[test]
fn in_the_perpetual_mode_every_gather_is_followed_by_a_spawn_and_m_tasks_stay() {
    // MODEL M3.4: "there are always m tasks".
    let g = golden("respawn");
    let m = g.scenario.tasks.count as usize;
    let gathers = g.find(|e| matches!(e, Event::Gather { .. }));
    assert!(gathers.len() >= 3, "{} gathers", gathers.len());
    let mut alive = 0usize;
    let mut next_id = 0u32;
    for (i, (t, e)) in g.events.iter().enumerate() {
        match e {
            Event::Task { task, .. } => {
                assert_eq!(*task, next_id);
                next_id += 1;
                alive += 1;
            }
            Event::Gather { .. } => {
                alive -= 1;
                // The new task comes at once, with the next id.
                let (t2, e2) = &g.events[i + 1];
                assert_eq!(t2, t, "the spawn is at the gather's tick");
                assert!(
                    matches!(e2, Event::Spawn { task, .. } if *task == next_id),
                    "after {e:?} comes {e2:?}"
                );
            }
            Event::Spawn { task, .. } => {
                assert_eq!(*task, next_id);
                next_id += 1;
                alive += 1;
            }
            _ => {}
        }
        // Once the m tasks are placed, m are alive between events (a gather's spawn is the
        // very next event, checked above).
        if next_id as usize >= m && !matches!(e, Event::Gather { .. }) {
            assert_eq!(alive, m, "tasks alive after event {i} ({e:?})");
        }
    }
    insta::assert_snapshot!("respawn", g.text);
}

#[test]
fn an_idle_gatherer_is_woken_by_a_later_detection_and_decides_at_once() {
    // MODEL M5.7: an idle agent is woken, at the time of the event, when the board gains a
    // task; M9.1: the detection's own work, then the wakes, each woken agent deciding once.
    let g = golden("idle-wake");
    let gatherer = 1;
    let own = g.of_agent(gatherer);
    assert!(matches!(own[0].1, Event::Place { .. }));
    assert_eq!(*own[1].1, Event::Idle { agent: gatherer });
    assert_eq!(g.tick(own[1].0), 0, "idle from the start");
    let detect = g.first("detection", |e| matches!(e, Event::Detect { .. }));
    let Event::Detect { ref tasks, .. } = g.events[detect].1 else {
        unreachable!()
    };
    assert!(g.tick(detect) > 0, "the task is found later, by walking");
    assert_eq!(
        own[2].0,
        detect + 1,
        "nothing of the gatherer's before the wake"
    );
    assert_eq!(*own[2].1, Event::Wake { agent: gatherer });
    let (job, ..) = decide_of(own[3].1, gatherer).expect("a decision right after the wake");
    assert_eq!(own[3].0, detect + 2);
    assert_eq!(job, JobRef::Task(tasks[0]));
    assert_eq!(g.tick(own[3].0), g.tick(detect));
    insta::assert_snapshot!("idle-wake", g.text);
}

#[test]
fn a_hunter_bumps_into_a_hidden_pillar_and_walks_around_it_to_the_same_frontier() {
    // MODEL M9.6: before a step the hunter checks the cells it passes and marks true
    // obstacles (sensor 0 sees nothing); M1.3: no corner cutting; M9.5: it re-plans.
    let g = golden("bump-replan");
    let bump = g.first("bump", |e| matches!(e, Event::Bump { .. }));
    let Event::Bump { agent, cell } = g.events[bump].1 else {
        unreachable!()
    };
    assert_eq!(agent, HUNTER);
    let (job, _, distance, _, _) =
        decide_of(&g.events[bump - 1].1, HUNTER).expect("the bump follows a decision");
    assert_eq!(distance, std::f64::consts::SQRT_2, "a diagonal job");
    let target = g.job_cell(job);
    assert_ne!(cell, target, "the pillar is a cell the diagonal passes");
    // Same job, no release: the hunter goes around with two straight steps.
    let next: Vec<(usize, &Event)> = g
        .of_agent(HUNTER)
        .into_iter()
        .filter(|&(i, _)| i > bump)
        .take(3)
        .collect();
    let stop = g.position_before(bump, HUNTER);
    match next.as_slice() {
        [(i1, Event::Arrive { cell: c1, .. }), (i2, Event::Arrive { cell: c2, .. }), (_, done)] => {
            assert_ne!(*c1, target);
            assert_eq!(*c2, target);
            assert_eq!(g.tick(*i1) - g.tick(bump), 1000, "a straight step");
            assert_eq!(g.tick(*i2) - g.tick(*i1), 1000, "a straight step");
            assert_eq!(euclidean(stop, *c1) + euclidean(*c1, *c2), 2.0);
            assert_eq!(**done, Event::Done { agent: HUNTER, job });
        }
        other => panic!("after the bump: {other:?}"),
    }
    // Elsewhere diagonal steps take 1414 ticks (M1.4: √2 · 1000, rounded).
    let arrivals: Vec<Tick> = g
        .of_agent(HUNTER)
        .into_iter()
        .filter(|(_, e)| is_arrive_of(e, HUNTER))
        .map(|(i, _)| g.tick(i))
        .collect();
    assert!(arrivals.windows(2).any(|w| w[1] - w[0] == 1414));
    insta::assert_snapshot!("bump-replan", g.text);
}

#[test]
fn the_coordination_factor_changes_which_task_the_gatherer_takes_first() {
    // MODEL M4.6: a gatherer's gain is κ / (d · Σ) · (1 + μ λ).
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let a = std::fs::read_to_string(dir.join("coordination-0.hgs")).unwrap();
    let b = std::fs::read_to_string(dir.join("coordination-1.hgs")).unwrap();
    let differing: Vec<(&str, &str)> = a.lines().zip(b.lines()).filter(|(x, y)| x != y).collect();
    assert_eq!(a.lines().count(), b.lines().count());
    assert_eq!(
        differing,
        vec![("    coordination 0", "    coordination 1")],
        "the two files differ only in μ"
    );
    let (g0, g1) = (golden("coordination-0"), golden("coordination-1"));
    let gatherer = 1;
    let first_choice = |g: &Golden| {
        let i = g.first("gatherer decision", |e| decide_of(e, gatherer).is_some());
        (i, decide_of(&g.events[i].1, gatherer).unwrap())
    };
    let (i0, (job0, _, d0, gain0, _)) = first_choice(&g0);
    let (i1, (job1, _, d1, gain1, _)) = first_choice(&g1);
    assert_ne!(job0, job1, "μ changes the choice");
    assert_eq!(i0, i1);
    assert_eq!(
        g0.events[..i0],
        g1.events[..i1],
        "the same world until the choice"
    );
    // μ = 0: the nearer task, gain 1/d; μ = 1: a farther one, its gain raised by frontiers.
    assert!(d0 < d1);
    assert!((gain0 - 1.0 / d0).abs() < 1e-12, "{gain0}");
    assert!(gain1 > 1.0 / d1 && gain1 > gain0, "{gain1}");
    // Each still gathers both tasks, in the other order.
    let gathered = |g: &Golden| -> Vec<u32> {
        g.events
            .iter()
            .filter_map(|(_, e)| match e {
                Event::Gather { task, .. } => Some(*task),
                _ => None,
            })
            .collect()
    };
    let (order0, mut order1) = (gathered(&g0), gathered(&g1));
    order1.reverse();
    assert_eq!(order0, order1);
    assert_eq!(order0.len(), 2);
    insta::assert_snapshot!("coordination-0", g0.text);
    insta::assert_snapshot!("coordination-1", g1.text);
}

#[test]
fn speeds_two_and_a_half_interleave_arrivals_every_500_and_2000_ticks() {
    // MODEL M1.4: a step of length 1 takes 1 / v time units; M1.5: equal times run in the
    // order they were scheduled.
    let g = golden("speeds");
    let gatherer = 1;
    let arrivals = |agent: u32| -> Vec<Tick> {
        g.find(|e| is_arrive_of(e, agent))
            .into_iter()
            .map(|i| g.tick(i))
            .collect()
    };
    let (fast, slow) = (arrivals(HUNTER), arrivals(gatherer));
    assert!(fast.len() >= 10 && slow.len() >= 4);
    assert!(fast.windows(2).all(|w| w[1] - w[0] == 500), "{fast:?}");
    assert!(slow.windows(2).all(|w| w[1] - w[0] == 2000), "{slow:?}");
    // Three hunter arrivals strictly between two of the gatherer's, at least once.
    assert!(slow
        .windows(2)
        .any(|w| { fast.iter().filter(|&&t| w[0] < t && t < w[1]).count() == 3 }));
    // At a shared tick the gatherer's arrival, scheduled earlier, comes first.
    let shared = slow
        .iter()
        .find(|t| fast.contains(t))
        .expect("a shared tick");
    let at = |agent: u32| {
        g.find(|e| is_arrive_of(e, agent))
            .into_iter()
            .find(|&i| g.tick(i) == *shared)
            .unwrap()
    };
    assert!(at(gatherer) < at(HUNTER));
    insta::assert_snapshot!("speeds", g.text);
}

#[test]
fn with_euclidean_distance_decisions_measure_straight_lines_while_agents_walk_paths() {
    // MODEL M4.1: `distance euclidean` uses the Euclidean centre distance for decisions.
    let g = golden("euclidean");
    let gatherer = 1;
    let mut longer_walks = 0;
    for (i, (_, e)) in g.events.iter().enumerate() {
        let Event::Decide {
            agent,
            job,
            distance,
            ..
        } = e
        else {
            continue;
        };
        let from = g.position_before(i, *agent);
        let to = g.job_cell(*job);
        let straight = euclidean(from, to);
        assert!(
            (distance - straight).abs() < 1e-12,
            "event {i}: {distance} from {from:?} to {to:?}, Euclidean {straight}"
        );
        if *agent == gatherer && g.true_distance(from, to) > straight + 5.0 {
            longer_walks += 1;
        }
    }
    assert_eq!(longer_walks, 1, "the task behind the wall");
    // The lock comes within R_c by Euclidean distance.
    let (rc, _) = g.margins(Role::Gatherers);
    let lock = g.first("lock", |e| matches!(e, Event::Lock { .. }));
    let Event::Lock { agent, job } = g.events[lock].1 else {
        unreachable!()
    };
    let here = g.position_before(lock, agent);
    assert!(euclidean(here, g.job_cell(job)) <= rc);
    assert!(euclidean(g.position_before(lock - 1, agent), g.job_cell(job)) > rc);
    insta::assert_snapshot!("euclidean", g.text);
}

#[test]
fn without_respawn_the_mission_ends_when_the_last_task_is_gathered() {
    // MODEL M3.6.
    let g = golden("mission-end");
    let m = g.scenario.tasks.count as usize;
    let gathers = g.find(|e| matches!(e, Event::Gather { .. }));
    assert_eq!(gathers.len(), m);
    assert!(g.find(|e| matches!(e, Event::Spawn { .. })).is_empty());
    let end = g.tick(*gathers.last().unwrap());
    assert_eq!(
        g.events.last().unwrap().0,
        end,
        "nothing after the last gather"
    );
    assert!(
        end * 5 < g.scenario.horizon_ticks(),
        "long before the horizon"
    );
    // The hunter was still exploring: its last event is a decision it never finished.
    let hunter = g.of_agent(HUNTER);
    assert!(decide_of(hunter.last().unwrap().1, HUNTER).is_some());
    insta::assert_snapshot!("mission-end", g.text);
}

/// Scenarios under `tests/golden/` that check a behaviour without a snapshot (a known bug's
/// expected behaviour: the trace would record the bug).
const WITHOUT_SNAPSHOT: &[&str] = &["bump-into-target"];

#[test]
fn every_golden_scenario_says_what_it_shows_and_has_its_snapshot() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut names: Vec<String> = std::fs::read_dir(root.join("tests/golden"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "hgs"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert!(names.len() >= 11, "{names:?}");
    for name in &names {
        let text = std::fs::read_to_string(root.join(format!("tests/golden/{name}.hgs"))).unwrap();
        assert!(
            text.starts_with("# Golden trace: ") || text.starts_with("# Trace check"),
            "{name}.hgs opens with the behaviour it shows"
        );
        let snapshot = root.join(format!(
            "tests/suite/snapshots/suite__golden_traces__{name}.snap"
        ));
        assert_eq!(
            snapshot.exists(),
            !WITHOUT_SNAPSHOT.contains(&name.as_str()),
            "{name}: snapshot {}",
            snapshot.display()
        );
    }
}

#[test]
fn a_bump_that_marks_the_target_itself_releases_the_job_at_once() {
    // MODEL M9.6: the agent re-plans after a bump; M5.5: a job without a path is released and
    // the agent decides anew. A known obstacle cannot be entered (M5.4), so once the target
    // itself is marked there is no path to it. With only (1, 3) an obstacle the engine does
    // release at once; with (1, 2) blocked too it walks to (2, 3) and finds the job done there.
    let g = golden("bump-into-target");
    let bump = g.first("bump of the target", |e| {
        *e == Event::Bump {
            agent: HUNTER,
            cell: Xy(1, 3),
        }
    });
    let next = g
        .of_agent(HUNTER)
        .into_iter()
        .find(|&(i, _)| i > bump)
        .expect("something after the bump");
    assert_eq!(
        *next.1,
        Event::Release {
            agent: HUNTER,
            job: JobRef::Frontier(Xy(1, 3)),
        },
        "trace:\n{}",
        g.text
    );
    assert_eq!(g.tick(next.0), g.tick(bump));
}

/// The number of arrivals of `agent` between event `from` and the next event that matches
/// `until` (or the end).
fn arrivals_until(
    g: &Golden,
    agent: u32,
    from: usize,
    until: impl Fn(&Event) -> bool,
) -> (usize, Option<usize>) {
    let mut n = 0;
    for i in from + 1..g.events.len() {
        let e = &g.events[i].1;
        if until(e) {
            return (n, Some(i));
        }
        if is_arrive_of(e, agent) {
            n += 1;
        }
    }
    (n, None)
}

#[test]
fn a_random_walkers_flight_ends_at_an_obstacle_and_a_new_one_is_drawn_at_once() {
    // MODEL M8.2, M8.6.
    let g = golden("random-walk");
    let walker = 0;
    assert!(
        g.find(|e| decide_of(e, walker).is_some()).is_empty(),
        "walkers hold no jobs"
    );
    let flights = g.find(|e| matches!(e, Event::Flight { agent, .. } if *agent == walker));
    assert!(flights.len() >= 5, "{}", g.text);
    let is_flight = |e: &Event| matches!(e, Event::Flight { agent, .. } if *agent == walker);
    let (mut blocked_at_once, mut cut_short) = (0, 0);
    for &f in &flights {
        let Event::Flight { dx, dy, steps, .. } = g.events[f].1 else {
            unreachable!()
        };
        let (walked, next) = arrivals_until(&g, walker, f, is_flight);
        assert!(
            walked <= steps as usize,
            "a flight is never longer than drawn"
        );
        if let Some(next) = next {
            if walked < steps as usize {
                // Ended early: the next cell in the flight's direction is off the grid or an
                // obstacle, and the new flight comes in the same tick.
                assert_eq!(g.tick(next), g.tick(next - 1), "drawn at once");
                let here = g.position_before(next, walker);
                let (nx, ny) = (here.0 as i64 + dx as i64, here.1 as i64 + dy as i64);
                assert!(
                    !g.scenario.grid.is_free_at(Point::new(nx, ny)),
                    "blocked at {here:?} going ({dx},{dy})"
                );
                if walked == 0 {
                    blocked_at_once += 1;
                } else {
                    cut_short += 1;
                }
            }
        }
    }
    assert!(
        blocked_at_once >= 1 && cut_short >= 1,
        "both kinds of end:\n{}",
        g.text
    );
    insta::assert_snapshot!("random-walk", g.text);
}

#[test]
fn a_generalist_gathers_a_task_it_detected_itself() {
    // MODEL M8.5: sensing like a hunter, gathering like a gatherer, in one agent.
    let g = golden("generalist");
    let detects = g.find(|e| matches!(e, Event::Detect { hunter: 0, .. }));
    assert!(!detects.is_empty(), "{}", g.text);
    for d in detects {
        let Event::Detect { tasks, .. } = &g.events[d].1 else {
            unreachable!()
        };
        for &t in tasks {
            let gathered = g.first("its gathering", |e| {
                *e == Event::Gather { agent: 0, task: t }
            });
            assert!(gathered > d);
        }
    }
    insta::assert_snapshot!("generalist", g.text);
}

#[test]
fn nearest_hunters_take_the_nearest_frontier_with_gain_one_over_distance() {
    // MODEL M8.1 (the rule's choices are unit-tested by hand in src/strategy/nearest.rs).
    let g = golden("nearest");
    let decisions = g.find(|e| matches!(e, Event::Decide { .. }));
    assert!(decisions.len() >= 10);
    for i in decisions {
        let Event::Decide { distance, gain, .. } = g.events[i].1 else {
            unreachable!()
        };
        assert!((gain - 1.0 / distance).abs() < 1e-12);
    }
    insta::assert_snapshot!("nearest", g.text);
}

#[test]
fn partitioning_hunters_keep_to_their_own_sides() {
    // MODEL M8.3: agent 0 starts west of the wall and works west, agent 1 east.
    let g = golden("partition");
    let x_of = |who: u32| -> Vec<u32> {
        g.events
            .iter()
            .filter_map(|(_, e)| match decide_of(e, who) {
                Some((JobRef::Frontier(c), ..)) => Some(c.0),
                _ => None,
            })
            .take(5)
            .collect()
    };
    let (west, east) = (x_of(0), x_of(1));
    assert!(
        west.iter().all(|&x| x < 7) && east.iter().all(|&x| x > 7),
        "{west:?} {east:?}"
    );
    assert!(west.windows(2).all(|w| w[1] < w[0]), "west: {west:?}");
    assert!(east.windows(2).all(|w| w[1] > w[0]), "east: {east:?}");
    insta::assert_snapshot!("partition", g.text);
}

// ----- the negotiation benchmark (MODEL M8.4, M8.6) --------------------------------------
//
// The three scenarios share incomes I_h = 10, I_g = 20, I_ex = 10 and the hunter's margins
// α_h = 0, β_h = 1; each test recomputes the rule's numbers from the trace's own positions.

const I_EX: f64 = 10.0;

/// The hunter's p1 for a way `c_h` (α_h = 0, β_h = 1): the smallest p of 0, 0.01, … with
/// `p I_ex − c_h > 0`.
fn p1(c_h: f64) -> f64 {
    (0..=100)
        .map(|i| i as f64 / 100.0)
        .find(|p| p * I_EX - c_h > 0.0)
        .expect("priced")
}

impl Golden {
    /// The distance the agent walked before event `i` (unit steps on a 4-connected row).
    fn walked_before(&self, i: usize, agent: u32) -> f64 {
        let mut at = None;
        let mut walked = 0.0;
        for (_, e) in &self.events[..i] {
            match e {
                Event::Place { agent: a, cell, .. } if *a == agent => at = Some(*cell),
                Event::Arrive { agent: a, cell } if *a == agent => {
                    walked += self.true_distance(at.expect("placed"), *cell);
                    at = Some(*cell);
                }
                _ => {}
            }
        }
        walked
    }

    /// Gatherer `g`'s tour before event `i`: from its cell over `stops`, nearest first.
    fn tour_before(&self, i: usize, g: u32, stops: &[u32]) -> f64 {
        let mut at = self.position_before(i, g);
        let mut left: Vec<Xy> = stops.iter().map(|&t| self.task_cell(t)).collect();
        let mut d = 0.0;
        while !left.is_empty() {
            let (k, step) = left
                .iter()
                .enumerate()
                .map(|(k, &c)| (k, self.true_distance(at, c)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            d += step;
            at = left.remove(k);
        }
        d
    }
}

/// Whether `e` is the trading event `kind` (a protocol event of `strategy/negotiation/`)
/// with these ids.
fn trade(e: &Event, kind: &str, ids: &[(&str, u32)]) -> bool {
    matches!(e, Event::Protocol(p) if p.kind == kind && ids.iter().all(|&(f, id)| p.id(f) == id))
}

/// The protocol event `e` is.
fn protocol(e: &Event) -> &ProtocolEvent {
    match e {
        Event::Protocol(p) => p,
        other => panic!("not a protocol event: {other:?}"),
    }
}

#[test]
fn a_bargain_succeeds_on_the_second_offer_when_the_gatherers_tour_shrinks() {
    let g = golden("negotiation-bargain");
    let k_gatherer = 0.5 * 20.0; // α_g I_g
    let post = g.first("the post of task 1", |e| trade(e, "Post", &[("task", 1)]));
    let prices = protocol(&g.events[post].1).amounts("prices");
    // c_h: the way since the hunter's previous post (of task 0).
    let previous = g.first("the post of task 0", |e| trade(e, "Post", &[("task", 0)]));
    let c_h = g.walked_before(post, 0) - g.walked_before(previous, 0);
    assert_eq!(c_h, 9.0);
    assert_eq!(prices[0], p1(c_h));
    assert_eq!(prices[2], 0.99);
    let offers = g.find(|e| trade(e, "Offer", &[("task", 1)]));
    assert_eq!(offers.len(), 2, "{}", g.text);
    for (k, &i) in offers.iter().enumerate() {
        let share = protocol(&g.events[i].1).amount("share");
        assert!((share - (1.0 - prices[k]) * I_EX).abs() < 1e-12);
        // Task 0 is still in the queue: the tour visits both, nearest first.
        let d = g.tour_before(i, 1, &[0, 1]);
        let accepts = share + k_gatherer - d > 0.0;
        let answer = &g.events[i + 1].1;
        assert_eq!(
            trade(answer, "Accept", &[("task", 1)]),
            accepts,
            "offer {k}: share {share}, tour {d}: {answer:?}"
        );
        assert_eq!(accepts, k == 1, "refused first, accepted second");
        if k == 1 {
            assert_eq!(
                g.tick(i) - g.tick(offers[0]),
                1000,
                "one offer per time unit"
            );
        }
    }
    let gathered: Vec<u32> = g
        .events
        .iter()
        .filter_map(|(_, e)| match e {
            Event::Gather { agent: 1, task } => Some(*task),
            _ => None,
        })
        .collect();
    assert_eq!(gathered, [0, 1], "queued tasks are gathered nearest first");
    insta::assert_snapshot!("negotiation-bargain", g.text);
}

#[test]
fn an_auction_is_won_by_the_highest_bid() {
    let g = golden("negotiation-auction");
    let k_gatherer = 0.25 * 20.0;
    let bids = g.find(|e| trade(e, "Bid", &[]));
    assert_eq!(bids.len(), 2, "{}", g.text);
    let mut best = (u32::MAX, f64::NEG_INFINITY);
    for &i in &bids {
        let p = protocol(&g.events[i].1);
        let (gatherer, bid) = (p.id("gatherer"), p.amount("bid"));
        let d = g.tour_before(i, gatherer, &[0]);
        let smallest_i = (0..=100)
            .find(|&i| i as f64 / 100.0 * I_EX + k_gatherer - d > 0.0)
            .expect("a bid");
        assert!((bid - (1.0 - smallest_i as f64 / 100.0) * I_EX).abs() < 1e-12);
        if bid > best.1 {
            best = (gatherer, bid);
        }
    }
    let award = g.first("the award", |e| trade(e, "Award", &[]));
    let p = protocol(&g.events[award].1);
    let (gatherer, bid) = (p.id("gatherer"), p.amount("bid"));
    assert_eq!((gatherer, bid), best);
    assert_eq!(gatherer, 2, "the farther gatherer bid first and lost");
    g.first("the winner's gather", |e| {
        matches!(e, Event::Gather { agent: 2, task: 0 })
    });
    insta::assert_snapshot!("negotiation-auction", g.text);
}

#[test]
fn a_task_is_abandoned_after_the_waiting_limit_and_its_credit_lost() {
    let g = golden("negotiation-abandon");
    let wait = 3_000;
    let post = g.first("the post", |e| trade(e, "Post", &[("task", 0)]));
    let abandon = g.first("the abandon", |e| {
        trade(e, "Abandon", &[("hunter", 0), ("task", 0)])
    });
    // Rounds one unit apart from one unit after the post; the first round that has waited
    // longer than t_h abandons.
    assert_eq!(g.tick(abandon) - g.tick(post), wait + 1000);
    assert!(g.find(|e| trade(e, "Ready", &[])).is_empty());
    assert_eq!(g.find(|e| trade(e, "Post", &[])).len(), 1);
    assert!(g.find(|e| matches!(e, Event::Gather { .. })).is_empty());
    // The hunter explored on after abandoning.
    assert!(g
        .find(|e| matches!(e, Event::Arrive { agent: 0, .. }))
        .iter()
        .any(|&i| i > abandon));
    let outcome = runner::run_one(&g.scenario, 0, &mut hgsim::kernel::NullSink).unwrap();
    assert_eq!(outcome.tasks_detected, 0, "the credit is lost");
    assert_eq!(outcome.agents[0].tasks, 0);
    insta::assert_snapshot!("negotiation-abandon", g.text);
}

// ----- sensor footprints and tie-breaks (MODEL M2.4, M9.5) --------------------------------

/// The golden scenario `name` run with `--set` flags, its events only.
fn golden_with(name: &str, flags: &[&str]) -> Vec<(Tick, Event)> {
    let mut scenario = golden(name).scenario;
    hgsim::lang::apply_sets(&mut scenario, flags).expect("valid flags");
    let mut sink = VecSink::<Event>::default();
    runner::run_one(&scenario, 0, &mut sink).unwrap();
    sink.events
}

/// The tasks detected at tick 0.
fn detected_at_start(events: &[(Tick, Event)]) -> Vec<u32> {
    events
        .iter()
        .filter(|(t, _)| *t == 0)
        .flat_map(|(_, e)| match e {
            Event::Detect { tasks, .. } => tasks.clone(),
            _ => Vec::new(),
        })
        .collect()
}

#[test]
fn the_platform_footprint_sees_behind_obstacles_and_not_at_distance_r() {
    // MODEL M2.4: task 0 at d = 2 behind the obstacle (1, 0), task 1 at d = 3 in the open.
    let g = golden("sensor-platform");
    assert_eq!(
        detected_at_start(&g.events),
        vec![0],
        "d < 3 without line of sight:\n{}",
        g.text
    );
    let disc = golden_with("sensor-platform", &["hunters.footprint=disc"]);
    assert_eq!(detected_at_start(&disc), vec![1], "d ≤ 3 in line of sight");
    let square = golden_with("sensor-platform", &["hunters.footprint=square"]);
    assert_eq!(detected_at_start(&square), vec![0, 1], "the 7 × 7 square");
    insta::assert_snapshot!("sensor-platform", g.text);
}

#[test]
fn a_gatherer_with_a_sensor_reveals_cells_but_detects_no_task() {
    // MODEL M2.4, M2.5, M3.2: the gatherer (agent 1) sees task 0's cell at time 0; its cells
    // decay at t = 4 (decay 4), before the hunter has been near them; only the hunter detects.
    let g = golden("gatherer-sensor");
    let gatherer = 1;
    let decays_at_4: Vec<Xy> = g
        .events
        .iter()
        .filter_map(|(t, e)| match e {
            Event::Decay { cell } if *t == 4000 && cell.0 >= 8 => Some(*cell),
            _ => None,
        })
        .collect();
    assert!(
        decays_at_4.contains(&Xy(10, 1)) && decays_at_4.contains(&Xy(9, 1)),
        "the gatherer's own cell and the task's cell were observed at 0:\n{}",
        g.text
    );
    let detections = g.find(|e| matches!(e, Event::Detect { .. }));
    assert_eq!(detections.len(), 1, "{}", g.text);
    let Event::Detect { hunter, ref tasks } = g.events[detections[0]].1 else {
        unreachable!()
    };
    assert_eq!((hunter, tasks.clone()), (HUNTER, vec![0]));
    let here = g.position_before(detections[0], HUNTER);
    assert!(euclidean(here, Xy(9, 1)) <= 1.0, "detected from {here:?}");
    assert!(!g
        .find(|e| matches!(e, Event::Gather { agent, .. } if *agent == gatherer))
        .is_empty());
    // Without its sensor nothing near the gatherer is known before the hunter comes.
    let blind = golden_with("gatherer-sensor", &["gatherers.sensor=off"]);
    assert!(
        !blind
            .iter()
            .any(|(t, e)| *t == 4000 && matches!(e, Event::Decay { cell } if cell.0 >= 8)),
        "{blind:?}"
    );
    insta::assert_snapshot!("gatherer-sensor", g.text);
}

/// How many of each hunter's steps were not the smallest-index step towards its job. On an
/// open map the board distance is the Manhattan distance, so the steps on a shortest path are
/// the neighbours one nearer the job (MODEL M9.5).
fn steps_off_index_order(events: &[(Tick, Event)], width: u32, hunters: u32) -> usize {
    let manhattan = |a: Xy, b: Xy| a.0.abs_diff(b.0) + a.1.abs_diff(b.1);
    let index = |c: Xy| c.1 * width + c.0;
    let mut pos: Vec<Option<Xy>> = vec![None; hunters as usize];
    let mut job: Vec<Option<Xy>> = vec![None; hunters as usize];
    let mut off = 0;
    for (_, e) in events {
        match e {
            Event::Place { agent, cell, .. } if *agent < hunters => {
                pos[*agent as usize] = Some(*cell)
            }
            Event::Decide {
                agent,
                job: JobRef::Frontier(f),
                ..
            } if *agent < hunters => job[*agent as usize] = Some(*f),
            Event::Arrive { agent, cell } if *agent < hunters => {
                let a = *agent as usize;
                let (from, to) = (pos[a].unwrap(), job[a].unwrap());
                let nearer = |c: Xy| manhattan(c, to) + 1 == manhattan(from, to);
                assert!(nearer(*cell), "agent {a} stepped off a shortest path");
                let (x, y) = (from.0 as i64, from.1 as i64);
                let first = [(x, y - 1), (x - 1, y), (x + 1, y), (x, y + 1)]
                    .into_iter()
                    .filter(|&(x, y)| x >= 0 && y >= 0)
                    .map(|(x, y)| Xy(x as u32, y as u32))
                    .filter(|&c| nearer(c))
                    .min_by_key(|&c| index(c))
                    .unwrap();
                if first != *cell {
                    off += 1;
                }
                pos[a] = Some(*cell);
            }
            _ => {}
        }
    }
    off
}

#[test]
fn random_ties_draw_among_shortest_steps_and_index_ties_take_the_smallest() {
    // MODEL M9.5: with `ties random` some steps are not the smallest-index one; with the
    // default every step is, and the trace is another.
    let g = golden("random-ties");
    let width = g.scenario.grid.width();
    let drawn = steps_off_index_order(&g.events, width, 2);
    assert!(drawn >= 3, "{drawn} drawn steps:\n{}", g.text);
    let index = golden_with("random-ties", &["hunters.ties=index"]);
    assert_eq!(steps_off_index_order(&index, width, 2), 0);
    assert_ne!(index, g.events);
    insta::assert_snapshot!("random-ties", g.text);
}

#[test]
fn after_a_failed_trade_the_task_is_not_shown_again_and_is_abandoned_at_the_waiting_limit() {
    // MODEL M8.4: three refusals at t = 5, 6, 7; then no readiness and no offer for the task,
    // and the abandon comes at the first round where the waiting exceeds t_h = 6 (t = 13).
    let g = golden("negotiation-failed");
    let refusals = g.find(|e| trade(e, "Refuse", &[]));
    assert_eq!(
        refusals.iter().map(|&i| g.tick(i)).collect::<Vec<_>>(),
        vec![5000, 6000, 7000],
        "{}",
        g.text
    );
    let last = *refusals.last().unwrap();
    let after = g.events[last + 1..]
        .iter()
        .filter(|(_, e)| ["Ready", "Offer", "Bid"].iter().any(|k| trade(e, k, &[])))
        .count();
    assert_eq!(
        after, 0,
        "the failed trade's task was shown again:\n{}",
        g.text
    );
    let abandons = g.find(|e| trade(e, "Abandon", &[("hunter", 0), ("task", 0)]));
    assert_eq!(abandons.len(), 1, "{}", g.text);
    assert_eq!(g.tick(abandons[0]), 13000);
    insta::assert_snapshot!("negotiation-failed", g.text);
}

#[test]
fn a_maps_density_stops_its_scatter_at_the_first_block_that_reaches_it() {
    // LANGUAGE L2.1: 16 of the 80 cells (20%) are obstacles, at most one 2 × 2 block over;
    // they are obstacles of the 40-block map too (the same draws, stopped early); every step
    // lands on a free cell of the density map.
    let g = golden("scatter-density");
    let grid = &g.scenario.grid;
    let obstacles = grid.obstacle_count();
    assert!((16..16 + 4).contains(&obstacles), "{obstacles} obstacles");
    let mut all = g.scenario.clone();
    hgsim::lang::apply_sets(&mut all, &["map.density=off"]).expect("valid flag");
    assert!(
        all.grid.obstacle_count() > 2 * obstacles,
        "40 blocks cover more"
    );
    for y in 0..grid.height() as i64 {
        for x in 0..grid.width() as i64 {
            let p = Point::new(x, y);
            assert!(grid.is_free_at(p) || !all.grid.is_free_at(p), "{p}");
        }
    }
    let arrivals = g.find(|e| matches!(e, Event::Arrive { .. }));
    assert!(arrivals.len() >= 10, "{}", g.text);
    for i in arrivals {
        if let Event::Arrive { cell, .. } = &g.events[i].1 {
            assert!(grid.is_free_at(Point::new(cell.0 as i64, cell.1 as i64)));
        }
    }
    insta::assert_snapshot!("scatter-density", g.text);
}
