//! Decision rules, one module each behind [`crate::world::decision::Strategy`] (MODEL M4, M8).
//!
//! A rule only chooses; the engine applies the choice. [`for_agents`] builds one rule per agent
//! from a scenario's team settings.

pub mod eg;

use crate::model::{Scenario, StrategySpec};
use crate::world::decision::Strategy;

pub use eg::ExpectedGain;

/// One strategy per agent of the scenario, in agent order.
pub fn for_agents(scenario: &Scenario) -> Result<Vec<Box<dyn Strategy>>, String> {
    let mut out: Vec<Box<dyn Strategy>> = Vec::new();
    for team in scenario.teams() {
        for _ in 0..team.count {
            out.push(build(&team.strategy)?);
        }
    }
    Ok(out)
}

/// The rule for one agent.
pub fn build(spec: &StrategySpec) -> Result<Box<dyn Strategy>, String> {
    match spec {
        StrategySpec::Eg => Ok(Box::new(ExpectedGain)),
        other => Err(format!("strategy `{}` is not available yet", other.name())),
    }
}
