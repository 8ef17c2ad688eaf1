//! Decision rules, one module each behind [`crate::world::decision::Strategy`] (MODEL M4, M8).
//!
//! A rule only chooses; the engine applies the choice. [`registry`] is the table of rules
//! (name, teams, settings, constructor); [`for_agents`] builds one rule per agent from a
//! scenario's team settings by looking each team's strategy up in it.

pub mod eg;
pub mod nearest;
pub mod negotiation;
pub mod partition;
pub mod random_walk;
pub mod registry;

use crate::model::{Role, Scenario, StrategySpec};
use crate::world::decision::Strategy;
use crate::world::Rules;

pub use eg::ExpectedGain;
pub use nearest::Nearest;
pub use negotiation::QueueNearest;
pub use partition::Partition;
pub use random_walk::RandomWalk;
pub use registry::{registry, Rule};

/// The rules of one run of the scenario: one strategy per agent, in agent order, and the team
/// protocol of the first team whose strategy has one that applies.
pub fn for_agents(scenario: &Scenario) -> Result<Rules, String> {
    let larger_side = scenario.grid.width().max(scenario.grid.height()) as f64;
    let mut agents: Vec<Box<dyn Strategy>> = Vec::new();
    let mut protocol = None;
    for team in scenario.teams() {
        for _ in 0..team.count {
            agents.push(build_for(&team.strategy, team.role, larger_side)?);
        }
        if protocol.is_none() {
            protocol = registry::rule(team.strategy.name())
                .and_then(|r| r.protocol)
                .and_then(|build| build(scenario));
        }
    }
    Ok(Rules { agents, protocol })
}

/// The rule for one agent, on a map whose larger side is 100 (see [`build_on`]).
pub fn build(spec: &StrategySpec) -> Result<Box<dyn Strategy>, String> {
    build_on(spec, 100.0)
}

/// The rule for one agent on a map whose larger side is `larger_side` cells (the random
/// walk's default L_max is a quarter of it, MODEL M8.2).
pub(crate) fn build_on(spec: &StrategySpec, larger_side: f64) -> Result<Box<dyn Strategy>, String> {
    build_for(spec, Role::Hunters, larger_side)
}

/// The rule for one agent of a team with role `role` (negotiating hunters explore by nearest
/// frontier, negotiating gatherers walk their queues, MODEL M8.4).
pub(crate) fn build_for(
    spec: &StrategySpec,
    role: Role,
    larger_side: f64,
) -> Result<Box<dyn Strategy>, String> {
    let rule = registry::rule(spec.name())
        .ok_or_else(|| format!("no rule implements the strategy `{}`", spec.name()))?;
    Ok((rule.build)(
        spec,
        role,
        &registry::BuildCtx { larger_side },
    ))
}
