//! Rules registered from outside the crate (`strategy::registry::register`): scenario text,
//! `--set` and checking know their names, missions build them, and a registered team protocol
//! is driven at its hooks. In their own test binary, since registering lasts for the process.

use std::path::Path;
use std::sync::Arc;

use hgsim::diagnostic::SourceFile;
use hgsim::experiment::runner;
use hgsim::kernel::{NullSink, VecSink};
use hgsim::model::settings::StrategyInfo;
use hgsim::model::{Role, Scenario};
use hgsim::strategy::registry;
use hgsim::strategy::Nearest;
use hgsim::world::agents::AgentId;
use hgsim::world::decision::{DecisionCtx, Plan, Strategy};
use hgsim::world::tasks::TaskId;
use hgsim::world::trace::Event;
use hgsim::world::{Protocol, TeamProtocol, View};

/// A hunters' rule that never moves.
struct StandStill;

impl Strategy for StandStill {
    fn name(&self) -> &str {
        "stand-still"
    }
    fn plan(&mut self, _ctx: &mut DecisionCtx<'_>) -> Plan {
        Plan::Idle
    }
}

/// A protocol under which hunters' sensing ignores every task.
struct Blind;

impl TeamProtocol for Blind {
    fn name(&self) -> &str {
        "blind-nearest"
    }
    fn ignores(&self, view: View<'_>, a: AgentId, _t: TaskId) -> bool {
        view.world.agents[a as usize].role == Role::Hunters
    }
}

fn register_all() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        registry::register(
            StrategyInfo {
                name: "stand-still",
                teams: &[Role::Hunters],
                why_not: "standing still is for hunters in this test",
                doc: "Never moves.",
            },
            |_, _, _| Box::new(StandStill),
            None,
        )
        .unwrap();
        registry::register(
            StrategyInfo {
                name: "blind-nearest",
                teams: &[Role::Hunters, Role::Gatherers],
                why_not: "",
                doc: "Nearest jobs, with hunters blind to tasks.",
            },
            |_, _, _| Box::new(Nearest),
            Some(|_| Some(Protocol::new(Arc::new(Blind), Box::new(())))),
        )
        .unwrap();
    });
}

const OPEN: &str = r#"scenario "open" {
  horizon 300
  map { size 16 x 16 }
  tasks { count 4 }
  hunters { count 2 strategy HUNTERS }
  gatherers { count 1 strategy GATHERERS }
}"#;

fn check(hunters: &str, gatherers: &str) -> hgsim::lang::Checked {
    register_all();
    let text = OPEN
        .replace("HUNTERS", hunters)
        .replace("GATHERERS", gatherers);
    hgsim::lang::check_source(SourceFile::new("open.hgs", text), Path::new("."))
}

fn scenario(hunters: &str, gatherers: &str) -> Scenario {
    let c = check(hunters, gatherers);
    c.scenario
        .unwrap_or_else(|| panic!("{hunters}/{gatherers}: {:#?}", c.diagnostics))
}

#[test]
fn a_registered_rule_named_in_scenario_text_drives_its_team() {
    let s = scenario("stand-still", "nearest");
    let mut trace = VecSink::<Event>::default();
    let out = runner::run_one(&s, 0, &mut trace).unwrap();
    let hunters: Vec<_> = out
        .agents
        .iter()
        .filter(|a| a.team == Role::Hunters)
        .collect();
    assert!(hunters.iter().all(|a| a.distance == 0.0), "{hunters:?}");
    assert!(!trace
        .events
        .iter()
        .any(|(_, e)| matches!(e, Event::Decide { agent, .. } if *agent < 2)));
    // The built-in rule on the same scenario moves: the name, not a default, chose the rule.
    let eg = runner::run_one(&scenario("eg", "nearest"), 0, &mut NullSink).unwrap();
    assert!(eg.agents[0].distance > 0.0);
}

#[test]
fn set_takes_a_registered_name_and_checking_holds_it_to_its_teams() {
    let mut s = scenario("eg", "eg");
    hgsim::lang::apply_sets(&mut s, &["hunters.strategy=stand-still"]).unwrap();
    assert_eq!(s.hunters.as_ref().unwrap().strategy.name(), "stand-still");

    let wrong = check("eg", "stand-still");
    let d = &wrong.diagnostics[0];
    assert_eq!(d.message, "gatherers cannot use the strategy `stand-still`");
    let help = d.help.as_deref().unwrap();
    assert!(
        help.starts_with("standing still is for hunters in this test"),
        "{help}"
    );
    assert!(
        help.contains("`blind-nearest`"),
        "allowed names list it: {help}"
    );

    let typo = check("stand-stil", "eg");
    assert_eq!(
        typo.diagnostics[0].help.as_deref(),
        Some("did you mean `stand-still`?")
    );
}

#[test]
fn a_registered_protocol_is_driven_at_its_hooks() {
    let s = scenario("blind-nearest", "blind-nearest");
    let blind = runner::run_one(&s, 0, &mut NullSink).unwrap();
    assert_eq!(blind.tasks_detected, 0, "hunters ignore every task");
    let seeing = runner::run_one(&scenario("nearest", "nearest"), 0, &mut NullSink).unwrap();
    assert!(
        seeing.tasks_detected > 0,
        "the same scenario detects without it"
    );
}

#[test]
fn taken_and_malformed_names_are_refused() {
    register_all();
    let info = |name| StrategyInfo {
        name,
        teams: &[Role::Hunters],
        why_not: "",
        doc: "",
    };
    let build = |_: &_, _, _: &_| -> Box<dyn Strategy> { Box::new(Nearest) };
    for (name, why) in [
        ("eg", "exists already"),
        ("stand-still", "exists already"),
        ("Farthest", "not a strategy name"),
        ("far first", "not a strategy name"),
    ] {
        let err = registry::register(info(name), build, None)
            .err()
            .unwrap_or_else(|| panic!("`{name}` was accepted"));
        assert!(err.contains(why), "{name}: {err}");
    }
}

#[test]
fn the_syntax_help_for_a_missing_strategy_name_lists_registered_names() {
    register_all();
    let text = OPEN.replace("HUNTERS", "5").replace("GATHERERS", "nearest");
    let c = hgsim::lang::check_source(SourceFile::new("open.hgs", text), Path::new("."));
    let help = c.diagnostics[0].help.as_deref().unwrap();
    assert!(
        help.starts_with("name the strategy: `strategy eg`, `nearest`"),
        "{help}"
    );
    assert!(help.ends_with("`stand-still` or `blind-nearest`"), "{help}");
}
