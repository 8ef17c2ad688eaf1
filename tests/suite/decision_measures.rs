//! What decisions found (issue 11; docs/model.md, "Measures"): decisions, the candidates each
//! weighed, and idle time split into "no open job on the board" and "open jobs out of the
//! rule's reach", checked on small scenarios whose numbers are known by hand, against every
//! golden scenario's trace, and in the reports that show them.

use std::path::Path;

use hgsim::diagnostic::SourceFile;
use hgsim::experiment::runner;
use hgsim::kernel::{Tick, VecSink};
use hgsim::model::{Role, Scenario};
use hgsim::report::{Format, Report};
use hgsim::world::measures::{CandidateCounts, Decisions};
use hgsim::world::trace::Event;
use hgsim::world::RunOutcome;

/// The golden `idle-wake` corridor (tests/golden/idle-wake.hgs): row 0 from (0, 0) to
/// (15, 0), then column 15 down to (15, 9); the hunter (sensor 1) starts at (0, 0), seed 2
/// puts the one task at (7, 0), and the hunter detects it at t = 6. `gatherers` is the
/// gatherers' block.
fn corridor(horizon: u32, gatherers: &str) -> Scenario {
    let text = format!(
        r#"scenario "corridor" {{
  seed 2
  horizon {horizon}
  runs 1
  map {{
    ascii """
    ................
    @@@@@@@@@@@@@@@.
    @@@@@@@@@@@@@@@.
    @@@@@@@@@@@@@@@.
    @@@@@@@@@@@@@@@.
    @@@@@@@@@@@@@@@.
    @@@@@@@@@@@@@@@.
    @@@@@@@@@@@@@@@.
    @@@@@@@@@@@@@@@.
    @@@@@@@@@@@@@@@.
    """
  }}
  tasks {{ count 1 respawn off }}
  hunters {{ count 1 start (0, 0) sensor 1 margins 3 .. 40 }}
  gatherers {{ {gatherers} }}
}}"#
    );
    let checked = hgsim::lang::check_source(SourceFile::new("corridor.hgs", text), Path::new("."));
    checked
        .scenario
        .unwrap_or_else(|| panic!("{:?}", checked.diagnostics))
}

fn run(scenario: &Scenario, detail: bool) -> (RunOutcome, Vec<(Tick, Event)>) {
    let mut sink = VecSink::<Event> {
        detail,
        ..VecSink::default()
    };
    let outcome = runner::run_one(scenario, 0, &mut sink).unwrap();
    (outcome, sink.events)
}

fn decisions(o: &RunOutcome, agent: usize) -> Decisions {
    o.agents[agent].decisions.expect("measured")
}

fn counts(none: u32, one: u32, several: u32, total: u64) -> Option<CandidateCounts> {
    Some(CandidateCounts {
        none,
        one,
        several,
        total,
    })
}

#[test]
fn a_task_detected_beyond_the_gatherers_r_u_makes_the_rest_of_its_idle_time_out_of_reach() {
    // The gatherer at (15, 9) with R_u = 10: the task at (7, 0) is 17 steps away. At t = 0
    // no task is detected (no candidate; idle with no open job); the detection at t = 6 wakes
    // it and it finds nothing within R_u (no candidate), so from t = 6 to the horizon 60 the
    // board holds an open task out of its reach: 6 + 54 units, two decisions, no candidate.
    let (o, events) = run(
        &corridor(60, "count 1 start (15, 9) margins 3 .. 10"),
        false,
    );
    let g = decisions(&o, 1);
    assert_eq!(g.count, 2);
    assert_eq!(g.candidates, counts(2, 0, 0, 0));
    assert_eq!((g.idle_no_open_job, g.idle_out_of_reach), (6.0, 54.0));
    assert_eq!(o.agents[1].idle, 60.0);
    // The hunter decides at t = 0 and at each of its 24 arrivals (every one ends its
    // frontier); having explored the whole corridor at t = 24 it finds no frontier (its one
    // decision without a candidate) and is idle to the end with no open job: 36 units.
    let h = decisions(&o, 0);
    assert_eq!(h.count, 25);
    assert_eq!(h.candidates.unwrap().none, 1);
    assert_eq!((h.idle_no_open_job, h.idle_out_of_reach), (36.0, 0.0));
    let idle_at = events
        .iter()
        .find(|(_, e)| matches!(e, Event::Idle { agent: 0 }))
        .unwrap()
        .0;
    assert_eq!(idle_at, 24_000);
    let team = o.team_decisions(Role::Gatherers).unwrap();
    assert_eq!(team.out_of_reach_share, Some(0.9));
    assert_eq!(team.several_of_any, None, "no decision had a candidate");
}

#[test]
fn a_task_held_by_another_gatherer_is_no_open_job() {
    // Two gatherers, (15, 9) and (15, 8), R_c = 3, R_u = 40. The detection at t = 6 wakes
    // both: gatherer 1 (first in agent order) takes the task, 17 steps away, pending (UPM);
    // gatherer 2, 16 steps away, may not take over a pending task from its UPM (M4.4): no
    // candidate. Gatherer 1 gathers at t = 23, which ends the mission. So gatherer 2 is idle
    // 23 units with no open job (the board's one task is held), none out of reach.
    let (o, _) = run(
        &corridor(60, "count 2 start (15, 9) (15, 8) margins 3 .. 40"),
        false,
    );
    assert_eq!(o.end_time, 23.0);
    let taker = decisions(&o, 1);
    // t = 0 (nothing detected), t = 6 (one candidate), t = 23 after gathering (nothing).
    assert_eq!((taker.count, taker.candidates), (3, counts(2, 1, 0, 1)));
    assert_eq!(
        (taker.idle_no_open_job, taker.idle_out_of_reach),
        (6.0, 0.0)
    );
    let other = decisions(&o, 2);
    assert_eq!((other.count, other.candidates), (2, counts(2, 0, 0, 0)));
    assert_eq!(
        (other.idle_no_open_job, other.idle_out_of_reach),
        (23.0, 0.0)
    );
}

#[test]
fn two_tasks_in_the_gatherers_margins_are_two_candidates() {
    // tests/golden/coordination-0.hgs: both tasks are detected at t = 0 and wake the
    // gatherer, which weighs both in its UPM (two candidates), then the other one alone after
    // the first gather (one), and nothing after the second (which ends the mission). Its
    // first decision at t = 0 comes before the detection event (M9.2, M9.3): no candidate.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/coordination-0.hgs");
    let scenario = hgsim::lang::check_file(&path).scenario.unwrap();
    let (o, _) = run(&scenario, false);
    let g = decisions(&o, 1);
    assert_eq!((g.count, g.candidates), (4, counts(2, 1, 1, 3)));
    let team = o.team_decisions(Role::Gatherers).unwrap();
    assert_eq!(
        (
            team.no_candidate,
            team.one_candidate,
            team.several_candidates
        ),
        (Some(0.5), Some(0.25), Some(0.25))
    );
    assert_eq!(team.several_of_any, Some(0.5));
    assert_eq!(team.candidates_per_decision, Some(0.75));
}

/// Every golden scenario: each decision is one `Decide`, `Flight` or `Idle` event of its
/// agent, and, in a trace with every candidate recorded, the decisions by candidates are the
/// lengths of the `Decide` events' lists (an `Idle` or a `Flight` weighed none). A rule that
/// records no candidates has them absent, never zeros.
#[test]
fn the_decision_counts_agree_with_every_golden_trace() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "hgs"))
        .collect();
    files.sort();
    assert!(files.len() >= 20);
    let (mut with_counts, mut without) = (0, 0);
    for file in &files {
        let scenario = hgsim::lang::check_file(file).scenario.unwrap();
        let (plain, _) = run(&scenario, false);
        let (o, events) = run(&scenario, true);
        assert_eq!(plain, o, "{file:?}: detail changes no measure");
        for (a, agent) in o.agents.iter().enumerate() {
            let d = agent.decisions.unwrap();
            let mut traced = CandidateCounts::default();
            let mut unrecorded = false;
            for (_, e) in &events {
                let n = match e {
                    Event::Decide {
                        agent, candidates, ..
                    } if *agent as usize == a => {
                        let n = candidates.as_ref().map_or(0, Vec::len) as u32;
                        unrecorded |= n == 0;
                        n
                    }
                    Event::Flight { agent, .. } if *agent as usize == a => {
                        unrecorded = true;
                        0
                    }
                    Event::Idle { agent } if *agent as usize == a => 0,
                    _ => continue,
                };
                match n {
                    0 => traced.none += 1,
                    1 => traced.one += 1,
                    _ => traced.several += 1,
                }
                traced.total += n as u64;
            }
            let name = format!("{}: agent {a}", file.display());
            assert_eq!(d.count, traced.none + traced.one + traced.several, "{name}");
            if unrecorded {
                assert_eq!(d.candidates, None, "{name}");
                without += 1;
            } else {
                assert_eq!(d.candidates, Some(traced), "{name}");
                with_counts += 1;
            }
            let idle = d.idle_no_open_job + d.idle_out_of_reach;
            assert!(
                (idle - agent.idle).abs() < 1e-9,
                "{name}: the split adds up"
            );
        }
    }
    assert!(with_counts > 10 && without > 3, "{with_counts} / {without}");
}

#[test]
fn the_run_reports_show_each_teams_decisions() {
    let scenario = corridor(60, "count 1 start (15, 9) margins 3 .. 10");
    let outcomes = runner::run_all(&scenario, 1, 1).unwrap();
    let report = Report::new(&scenario, &outcomes);
    let text = report.render(Format::Text);
    for line in [
        "    decisions                        2.0           —   —",
        "    no candidate (share)             1.0           —   —",
        "    idle, no open job                6.0           —   —",
        "    idle, jobs out of reach         54.0           —   —",
        "    out of reach / idle           0.9000           —   —",
    ] {
        assert!(text.contains(line), "no line {line:?} in\n{text}");
    }
    let json: serde_json::Value = serde_json::from_str(&report.render(Format::Json)).unwrap();
    let gatherers = &json["teams"][1]["decisions"];
    assert_eq!(gatherers["idle_out_of_reach"]["mean"], 54.0);
    assert_eq!(gatherers["no_candidate"]["mean"], 1.0);
    let run = &json["per_run"][0]["teams"][1]["decisions"];
    assert_eq!(run["decisions"], 2);
    assert_eq!(run["counts"]["none"], 2);
    let csv = report.render(Format::Csv);
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let row = reader.records().next().unwrap().unwrap();
    let cell = |name: &str| {
        let k = header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name}"));
        row[k].to_string()
    };
    assert_eq!(cell("gatherers.decisions"), "2");
    assert_eq!(cell("gatherers.decisions_0"), "2");
    assert_eq!(cell("gatherers.decisions_2plus"), "0");
    assert_eq!(cell("gatherers.idle_no_open_job"), "6");
    assert_eq!(cell("gatherers.idle_out_of_reach"), "54");
    assert_eq!(cell("hunters.decisions"), "25");
}

#[test]
fn a_rule_that_records_no_candidates_reports_them_absent_not_zero() {
    let scenario = corridor(60, "count 1 start (15, 9) margins 3 .. 40 strategy nearest");
    let outcomes = runner::run_all(&scenario, 1, 1).unwrap();
    let g = decisions(&outcomes[0], 1);
    assert_eq!(g.candidates, None);
    assert!(g.count >= 2);
    let report = Report::new(&scenario, &outcomes);
    let d = &report.teams[1].decisions;
    assert_eq!(
        (
            d.candidates_per_decision.n,
            d.candidates_per_decision.absent
        ),
        (0, 1)
    );
    assert!(report
        .render(Format::Text)
        .contains("(its rule records no candidates)"));
    let csv = report.render(Format::Csv);
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let row = reader.records().next().unwrap().unwrap();
    let k = header
        .iter()
        .position(|h| h == "gatherers.decisions_0")
        .unwrap();
    assert_eq!(&row[k], "", "absent, not 0");
}
