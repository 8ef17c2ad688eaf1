//! The valid corpus: every file under `tests/valid/` and `scenarios/` checks without errors,
//! and `--explain` of each reads back as an equal scenario (LANGUAGE L2.3). A few files have
//! their lowered values asserted: defaults, Greek aliases, percentages, shared settings.

use crate::corpus;

use std::path::Path;

use hgsim::diagnostic::SourceFile;
use hgsim::lang::{check_file, check_source, explain};
use hgsim::model::{
    defaults, Alternative, DistanceKind, Footprint, MapOp, Measure, Moves, ParamPath, PlanOn,
    Point, Role, Scenario, Start, StrategySpec, TestMargin, TieBreak, Value,
};

fn valid(path: &str) -> Scenario {
    let checked = check_file(Path::new(path));
    let errors: Vec<_> = checked
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .collect();
    assert!(errors.is_empty(), "{path}: {errors:#?}");
    checked
        .scenario
        .unwrap_or_else(|| panic!("{path} gives a scenario"))
}

/// Explaining a scenario and reading the text again gives an equal scenario.
fn assert_explain_round_trips(path: &Path, s: &Scenario) {
    let text = explain(s);
    let base = path.parent().unwrap();
    let again = check_source(SourceFile::new("explained.hgs", text.clone()), base);
    let errors: Vec<_> = again.diagnostics.iter().filter(|d| d.is_error()).collect();
    assert!(
        errors.is_empty(),
        "{}:\n{text}\n{errors:#?}",
        path.display()
    );
    assert_eq!(
        again.scenario.as_ref(),
        Some(s),
        "{}:\n{text}",
        path.display()
    );
    // And the explanation is a fixed point.
    assert_eq!(
        explain(again.scenario.as_ref().unwrap()).lines().count(),
        text.lines().count()
    );
}

#[test]
fn every_valid_file_and_every_scenario_checks_and_explains_back() {
    let mut files = Vec::new();
    files.extend(corpus::hgs_files(Path::new("tests/valid")));
    files.extend(corpus::hgs_files(Path::new("scenarios")));
    assert!(files.len() >= 11, "{files:?}");
    for path in &files {
        let s = valid(path.to_str().unwrap());
        assert_explain_round_trips(path, &s);
    }
}

#[test]
fn the_smallest_file_gets_every_default() {
    // LANGUAGE L2.3, verbatim.
    let text = "scenario \"s\" { map { size 20 x 20 } hunters { count 1 } gatherers { count 1 } }";
    let c = check_source(SourceFile::new("s.hgs", text), Path::new("."));
    assert!(c.diagnostics.is_empty(), "{:#?}", c.diagnostics);
    let s = c.scenario.unwrap();
    assert_eq!(
        (s.seed, s.horizon, s.runs),
        (defaults::SEED, 1000.0, defaults::RUNS)
    );
    assert_eq!(
        (s.tasks.count, s.tasks.respawn),
        (25, true),
        "perpetual mode by default"
    );
    assert_eq!(
        s.knowledge.decay, None,
        "knowledge is permanent without `decay`"
    );
    assert_eq!(s.knowledge.distance, DistanceKind::Path);
    assert_eq!(s.map.moves, Moves::Four);
    let h = s.hunters.as_ref().unwrap();
    let g = s.gatherers.as_ref().unwrap();
    assert_eq!((h.count, g.count), (1, 1));
    assert_eq!(
        (h.start.clone(), g.start.clone()),
        (Start::Border, Start::Border)
    );
    assert_eq!((h.plan, g.plan), (PlanOn::Board, PlanOn::True));
    assert_eq!((h.margins.certain, h.margins.uncertain), (10.0, 110.0));
    assert_eq!((g.margins.certain, g.margins.uncertain), (30.0, 40.0));
    assert_eq!(
        (h.weight, g.weight, g.coordination, h.sensor, g.sensor),
        (0.2, 1.0, 0.4, Some(3.0), None)
    );
    assert_eq!(
        (h.footprint, g.footprint),
        (Footprint::Disc, Footprint::Disc)
    );
    assert_eq!((h.ties, g.ties), (TieBreak::Index, TieBreak::Index));
    assert_eq!(
        (h.strategy.clone(), g.strategy.clone()),
        (StrategySpec::Eg, StrategySpec::Eg)
    );
    assert!(
        s.generalists.is_none(),
        "a team exists iff its block is present"
    );
    assert!(s.experiment.is_none());
    assert_eq!(
        (s.grid.width(), s.grid.height(), s.grid.free_count()),
        (20, 20, 400)
    );
}

#[test]
fn team_counts_default_to_the_papers_teams() {
    let text = "scenario \"s\" { map { size 20 x 20 } hunters { } gatherers { } }";
    let s = check_source(SourceFile::new("s.hgs", text), Path::new("."))
        .scenario
        .unwrap();
    assert_eq!(
        (s.hunters.unwrap().count, s.gatherers.unwrap().count),
        (4, 2)
    );
    let text = "scenario \"s\" { map { size 20 x 20 } generalists { } }";
    let s = check_source(SourceFile::new("s.hgs", text), Path::new("."))
        .scenario
        .unwrap();
    assert_eq!(s.generalists.unwrap().count, 6);
}

#[test]
fn the_language_example_lowers_as_written() {
    let s = valid("tests/valid/language-example.hgs");
    assert_eq!((s.name.as_str(), s.seed, s.runs), ("confined", 2021, 200));
    assert_eq!(s.map.moves, Moves::Eight);
    assert_eq!(s.map.ops.len(), 4);
    assert_eq!(
        s.map.ops[0],
        MapOp::Room {
            from: Point::new(0, 0),
            to: Point::new(49, 49),
            doors: vec![Point::new(49, 20), Point::new(25, 49)]
        }
    );
    assert_eq!(s.knowledge.decay, Some(150.0));
    let h = s.hunters.as_ref().unwrap();
    assert_eq!(h.start, Start::Cells(vec![Point::new(1, 1)]));
    assert_eq!(h.sensor, Some(5.0));
    let e = s.experiment.as_ref().unwrap();
    assert_eq!(e.varies.len(), 2);
    assert_eq!(e.varies[1].values.len(), 28, "1 .. 136 step 5");
    assert_eq!(e.varies[1].values[27], Value::Number(136.0));
    assert_eq!(e.point_count(), 6 * 28);
    assert_eq!(e.plots[0].measure, Measure::EtaTotal);
    // The sweep points with R_c > R_u are warnings, not errors (LANGUAGE L2.5).
    let c = check_file(Path::new("tests/valid/language-example.hgs"));
    assert!(c.warning_count() > 0 && c.error_count() == 0);
    assert_eq!(hgsim::model::sweep::skipped_points(&s), 6 * 6);
}

#[test]
fn greek_aliases_and_percentages_lower_to_their_settings() {
    let s = valid("tests/valid/greek-and-percent.hgs");
    assert_eq!(s.horizon, 500.0, "τ is the horizon");
    assert_eq!(s.hunters.as_ref().unwrap().weight, 0.25, "ρ is the weight");
    assert_eq!(
        s.gatherers.as_ref().unwrap().coordination,
        0.7,
        "μ is coordination"
    );
    let e = s.experiment.as_ref().unwrap();
    assert_eq!(e.alpha, 0.05, "alpha 5%");
    let coordination: ParamPath = "gatherers.coordination".parse().unwrap();
    assert_eq!(e.variants[1].sets[0], (coordination, Value::Number(0.0)));
    assert_eq!(
        e.variants[1].sets[1],
        ("horizon".parse().unwrap(), Value::Number(800.0))
    );
    assert_eq!(e.tests[0].margin, TestMargin::FractionOfBaseline(0.15));
    assert_eq!(e.tests[0].alternative, Alternative::Greater);
    assert_eq!(e.tests[1].margin, TestMargin::Absolute(0.002));
    assert_eq!(e.tests[1].alternative, Alternative::TwoSided);
    assert_eq!(e.tests[1].measure, Measure::CostTotal);
}

#[test]
fn shared_negotiation_settings_given_once_apply_to_both_teams() {
    let s = valid("tests/valid/negotiation.hgs");
    let (StrategySpec::Negotiation(h), StrategySpec::Negotiation(g)) = (
        &s.hunters.as_ref().unwrap().strategy,
        &s.gatherers.as_ref().unwrap().strategy,
    ) else {
        panic!("both negotiate")
    };
    assert_eq!(
        (h.incomes, g.incomes),
        ([150.0, 140.0, 130.0], [150.0, 140.0, 130.0])
    );
    assert_eq!((h.wait, g.wait), (40.0, 40.0));
    assert_eq!((h.queue, g.queue), (2, 2));
    assert_eq!(h.margins, (0.2, 0.1), "margins are each team's own");
    assert_eq!(g.margins, defaults::NEGOTIATION_GATHERER_MARGINS);
}

#[test]
fn maps_and_starts_are_built_in_order() {
    let s = valid("tests/valid/maps-and-starts.hgs");
    let g = &s.grid;
    assert_eq!(
        (g.width(), g.height()),
        (32, 32),
        "the size of the first map"
    );
    for (x, y) in [(0, 0), (1, 0), (0, 1), (2, 2)] {
        assert!(g.is_free_at(Point::new(x, y)), "start ({x}, {y}) is free");
    }
    assert!(
        !g.is_free_at(Point::new(3, 0)),
        "the ascii map's `@` at (3, 0)"
    );
    assert!(g.is_free_at(Point::new(24, 20)), "the room's door");
    assert!(!g.is_free_at(Point::new(20, 20)), "the room's corner");
    let h = s.hunters.as_ref().unwrap();
    assert_eq!(h.strategy, StrategySpec::RandomWalk { flight: Some(12.0) });
    assert_eq!(h.plan, PlanOn::True);
    assert_eq!(
        s.team(Role::Gatherers).unwrap().start,
        Start::Cells(vec![Point::new(2, 2)])
    );
}

#[test]
fn the_paper_scenarios_use_section_4_parameters() {
    for (file, mu) in [("simple", 0.4), ("sparse", 0.6), ("confined", 1.0)] {
        let s = valid(&format!("scenarios/paper/{file}.hgs"));
        assert_eq!((s.grid.width(), s.grid.height()), (100, 100), "{file}");
        assert_eq!(
            (s.horizon, s.runs, s.tasks.count, s.tasks.respawn),
            (1000.0, 200, 25, true)
        );
        assert_eq!(s.knowledge.decay, Some(500.0));
        assert_eq!(s.map.moves, Moves::Four);
        let h = s.hunters.as_ref().unwrap();
        let g = s.gatherers.as_ref().unwrap();
        assert_eq!((h.count, g.count, h.sensor), (4, 2, Some(3.0)));
        assert_eq!((h.weight / g.weight, g.coordination), (0.2, mu), "{file}");
        assert_eq!((h.margins.certain, h.margins.uncertain), (10.0, 110.0));
        assert_eq!((g.margins.certain, g.margins.uncertain), (30.0, 40.0));
        assert!(s.grid.obstacle_count() > 0, "{file} has obstacles");
        assert_eq!(
            s.experiment.as_ref().unwrap().point_count(),
            11,
            "μ = 0, 0.1, …, 1"
        );
    }
    let s = valid("scenarios/paper/authors-map1.hgs");
    assert_eq!(s.grid.obstacle_count(), 2952);
}
