//! The table of decision rules: for each strategy a `.hgs` file may name, the rule that
//! implements it. A built-in rule is one row of `src/strategy/table.rs` (name, teams, why not,
//! doc, settings with kinds and defaults, constructors), read twice: [`crate::model::settings`]
//! keeps the declaring columns, which checking reads, and this module the constructors (of one
//! agent's rule, and of the team protocol for the rules that have one), so that building a
//! run's rules is a lookup. Rules from outside the crate join with [`register`].
//!
//! ```
//! use hgsim::strategy::registry;
//! let walk = registry::rule("random-walk").unwrap();
//! assert_eq!(walk.info().teams, &[hgsim::model::Role::Hunters]);
//! let flight = walk.settings().next().unwrap();
//! assert_eq!((flight.name, flight.default), ("flight", "the map's larger side / 4"));
//! ```

use super::{negotiation, ExpectedGain, Nearest, Partition, QueueNearest, RandomWalk};
use std::sync::RwLock;

use crate::model::settings::{self, Setting, StrategyInfo};
use crate::model::{Role, Scenario, StrategySpec};
use crate::world::decision::Strategy;
use crate::world::Protocol;

/// What a constructor may read besides the strategy's own settings.
#[derive(Debug, Clone, Copy)]
pub struct BuildCtx {
    /// The map's larger side in cells (the random walk's default L_max is a quarter of it).
    pub larger_side: f64,
}

/// One strategy's row: its name, the constructor of one agent's rule, and the constructor
/// of its team protocol if it has one.
pub struct Rule {
    pub name: &'static str,
    /// The rule for one agent of a team of `role`, from the team's strategy settings.
    pub build: fn(&StrategySpec, Role, &BuildCtx) -> Box<dyn Strategy>,
    /// The team protocol of a run of a scenario whose teams use this strategy, if it needs one
    /// then (a protocol acts between decisions, [`crate::world::TeamProtocol`]).
    pub protocol: Option<fn(&Scenario) -> Option<Protocol>>,
}

impl Rule {
    /// Its name, teams and documentation, as checking knows them.
    pub fn info(&self) -> &'static StrategyInfo {
        settings::strategy(self.name).expect("every rule is declared in model::settings")
    }

    /// Its settings with kinds and defaults, in the order files write them.
    pub fn settings(&self) -> impl Iterator<Item = &'static Setting> {
        self.info().settings()
    }
}

/// The constructor columns of `src/strategy/table.rs`; its declaring columns are
/// `model::settings`'s, so both read one row per rule.
macro_rules! strategy_table {
    ($({
        name: $name:literal,
        teams: $teams:expr,
        why_not: $why_not:literal,
        doc: $doc:literal,
        settings: $settings:expr,
        spec: $spec:expr,
        together: $together:expr,
        build: $build:expr,
        protocol: $protocol:expr $(,)?
    }),* $(,)?) => {
        /// The built-in rules, in the order of [`settings::STRATEGIES`].
        static RULES: &[Rule] = &[$(Rule {
            name: $name,
            build: $build,
            protocol: $protocol,
        }),*];
    };
}

include!("table.rs");

/// Rules registered at run time ([`register`]), after the built-ins.
static REGISTERED: RwLock<Vec<&'static Rule>> = RwLock::new(Vec::new());

fn registered() -> Vec<&'static Rule> {
    REGISTERED.read().unwrap_or_else(|e| e.into_inner()).clone()
}

/// The table of rules: the built-ins, then the registered ones in registration order.
pub fn registry() -> Vec<&'static Rule> {
    RULES.iter().chain(registered()).collect()
}

/// The rule called `name`.
pub fn rule(name: &str) -> Option<&'static Rule> {
    RULES
        .iter()
        .find(|r| r.name == name)
        .or_else(|| registered().into_iter().find(|r| r.name == name))
}

/// Adds a rule written outside the crate: from now on scenario files, `--set` and `check`
/// accept `info.name` for the teams `info.teams` (its `why_not` says why not for the others),
/// and missions build `build` for each agent of a team that names it (with `protocol`'s
/// protocol if it has one). A registered strategy has no settings of its own. Fails if the
/// name is not a strategy name or is taken.
///
/// ```
/// use hgsim::model::{settings::StrategyInfo, Role};
/// use hgsim::strategy::{registry, Nearest};
///
/// registry::register(
///     StrategyInfo {
///         name: "nearest-too",
///         teams: &[Role::Hunters],
///         why_not: "it is a doc example",
///         doc: "Nearest frontier, under another name.",
///     },
///     |_, _, _| Box::new(Nearest),
///     None,
/// )
/// .unwrap();
/// assert!(registry::rule("nearest-too").is_some());
/// assert!(registry::register(*registry::rule("eg").unwrap().info(), |_, _, _| Box::new(Nearest), None).is_err());
/// ```
pub fn register(
    info: StrategyInfo,
    build: fn(&StrategySpec, Role, &BuildCtx) -> Box<dyn Strategy>,
    protocol: Option<fn(&Scenario) -> Option<Protocol>>,
) -> Result<&'static Rule, String> {
    let mut all = REGISTERED.write().unwrap_or_else(|e| e.into_inner());
    let info = settings::register_strategy(info)?;
    let rule: &'static Rule = Box::leak(Box::new(Rule {
        name: info.name,
        build,
        protocol,
    }));
    all.push(rule);
    Ok(rule)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_declared_strategy_has_exactly_one_rule_and_no_rule_is_undeclared() {
        let declared: Vec<&str> = settings::STRATEGIES.iter().map(|s| s.name).collect();
        let built: Vec<&str> = RULES.iter().map(|r| r.name).collect();
        assert_eq!(declared, built);
    }

    #[test]
    fn each_rule_builds_the_rule_of_its_name() {
        let ctx = BuildCtx { larger_side: 100.0 };
        for spec in [
            StrategySpec::Eg,
            StrategySpec::Nearest,
            StrategySpec::RandomWalk { flight: None },
            StrategySpec::Partition,
        ] {
            let r = rule(spec.name()).unwrap();
            assert_eq!((r.build)(&spec, Role::Hunters, &ctx).name(), spec.name());
        }
    }
}
