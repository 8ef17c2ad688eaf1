//! What one mission measured (MODEL M6): per agent and for the mission.

use serde::{Deserialize, Serialize};

use crate::model::{Measure, Role};

/// One agent's tallies at the end of a mission (MODEL M6.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AgentOutcome {
    pub id: u32,
    pub team: Role,
    /// Number within its team.
    pub index: u32,
    /// Travelled distance c, in cells.
    pub distance: f64,
    /// γ: tasks hunted (hunters) or gathered (gatherers, generalists).
    pub tasks: u32,
    /// Tasks detected (generalists; the same as `tasks` for hunters, 0 for gatherers).
    pub hunted: u32,
    /// η = γ / c; absent for an agent that never moved.
    pub eta: Option<f64>,
    /// Time spent idle (MODEL M5.7), in time units.
    pub idle: f64,
}

/// The measures of one mission (MODEL M6.2, M6.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunOutcome {
    pub run: u32,
    pub seed: u64,
    /// η_t = γ_t / C_t; absent when nothing moved (C_t = 0).
    pub eta_total: Option<f64>,
    /// C_t = ρ_h Σ c_h + ρ_g Σ c_g (+ ρ Σ c of generalists).
    pub cost_total: f64,
    /// γ_t.
    pub tasks_gathered: u32,
    pub tasks_detected: u32,
    /// Fraction of the true map's free cells known free on the board at the end.
    pub area_explored: f64,
    /// The same fraction at each twentieth of the horizon (21 values, from time 0).
    pub area_series: Vec<f64>,
    /// Mean time from detection to gathering over gathered tasks, in time units.
    pub gather_delay: Option<f64>,
    /// Mean idle time per agent, in time units.
    pub idle_time: f64,
    /// Number of events the kernel delivered.
    pub events: u64,
    /// When the mission ended, in time units (the horizon, or earlier without respawn).
    pub end_time: f64,
    pub agents: Vec<AgentOutcome>,
}

impl RunOutcome {
    /// A mission measure by name, as experiments plot and test them.
    pub fn measure(&self, m: Measure) -> Option<f64> {
        match m {
            Measure::EtaTotal => self.eta_total,
            Measure::CostTotal => Some(self.cost_total),
            Measure::TasksGathered => Some(self.tasks_gathered as f64),
            Measure::TasksDetected => Some(self.tasks_detected as f64),
            Measure::AreaExplored => Some(self.area_explored),
            Measure::GatherDelay => self.gather_delay,
            Measure::IdleTime => Some(self.idle_time),
            Measure::Events => Some(self.events as f64),
        }
    }
}
