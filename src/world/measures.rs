//! What one mission measured (MODEL M6): per agent and for the mission, and what each
//! agent's decisions found (the candidates its rule weighed, why it was idle: issue 11's
//! measures, defined in docs/model.md, "Measures").

use serde::{Deserialize, Serialize};

use crate::kernel::Tick;
use crate::model::{Measure, Role, TICKS_PER_UNIT};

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
    /// What its decisions found; absent in runs recorded before it was measured (an older
    /// experiment journal).
    #[serde(default)]
    pub decisions: Option<Decisions>,
}

/// What one agent's decisions found over a mission (docs/model.md, "Measures").
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Decisions {
    /// How many times its rule was asked for a plan (MODEL M4.7, M5.1, M5.7: after a job
    /// ended, at a wake, at time 0).
    pub count: u32,
    /// How many candidates those decisions weighed; absent for a rule that records none (it
    /// planned a job or a flight without recording a candidate: `nearest`, `partition`,
    /// `random-walk`, the negotiation's rules).
    pub candidates: Option<CandidateCounts>,
    /// Idle time while the board held no open job of its team's kind (no detected task, or
    /// no frontier, that no agent holds), in time units.
    pub idle_no_open_job: f64,
    /// Idle time while the board held an open job of its team's kind that its rule did not
    /// take (for `eg` and `nearest`: every open one beyond R_u, or without a path), in time
    /// units. With `idle_no_open_job` it makes up the agent's idle time.
    pub idle_out_of_reach: f64,
}

/// Decisions by the number of candidates their rule weighed, and the candidates in all.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct CandidateCounts {
    /// Decisions with no candidate (the agent went idle).
    pub none: u32,
    /// Decisions with exactly one candidate: nothing to weigh it against.
    pub one: u32,
    /// Decisions with two or more candidates.
    pub several: u32,
    /// Candidates summed over all decisions.
    pub total: u64,
}

/// An agent's decision measures while its mission runs (the engine keeps one per agent).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DecisionTally {
    count: u32,
    by_candidates: CandidateCounts,
    /// Its rule planned a job or a flight with no candidate recorded: it records none.
    silent: bool,
    /// Since when it has been idle with an open job of its team's kind on the board.
    out_of_reach_since: Option<Tick>,
    out_of_reach_ticks: Tick,
}

impl DecisionTally {
    /// One decision whose rule recorded `weighed` candidates; `acted` when it planned a job
    /// or a flight rather than idleness.
    pub(crate) fn decision(&mut self, weighed: u32, acted: bool) {
        self.count += 1;
        let c = &mut self.by_candidates;
        match weighed {
            0 => c.none += 1,
            1 => c.one += 1,
            _ => c.several += 1,
        }
        c.total += weighed as u64;
        self.silent |= acted && weighed == 0;
    }

    /// The agent's state after an event at `now`: `out_of_reach` when it is idle and the
    /// board holds an open job of its team's kind. Nothing changes between events, so
    /// noting it after each one splits idle time exactly.
    pub(crate) fn note(&mut self, now: Tick, out_of_reach: bool) {
        match (out_of_reach, self.out_of_reach_since) {
            (true, None) => self.out_of_reach_since = Some(now),
            (false, Some(since)) => {
                self.out_of_reach_ticks += now - since;
                self.out_of_reach_since = None;
            }
            _ => {}
        }
    }

    /// The measures at the mission's end `end`, for an agent idle `idle_ticks` in all.
    pub(crate) fn outcome(&self, end: Tick, idle_ticks: Tick) -> Decisions {
        let unit = TICKS_PER_UNIT as f64;
        let out = self.out_of_reach_ticks
            + self
                .out_of_reach_since
                .map_or(0, |since| end.saturating_sub(since));
        Decisions {
            count: self.count,
            candidates: (!self.silent).then_some(self.by_candidates),
            idle_no_open_job: idle_ticks.saturating_sub(out) as f64 / unit,
            idle_out_of_reach: out as f64 / unit,
        }
    }
}

/// A team's decision measures in one run (the sums over its agents), as reports summarise
/// them over runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TeamDecisions {
    /// Decisions of all its agents.
    pub decisions: u32,
    /// The fractions of those decisions with no candidate, one, and two or more; absent when
    /// its rule records no candidates or it made no decision.
    pub no_candidate: Option<f64>,
    pub one_candidate: Option<f64>,
    pub several_candidates: Option<f64>,
    /// Of the decisions with a candidate, the fraction with two or more: how often a choice
    /// was made between jobs (absent also when no decision had a candidate).
    pub several_of_any: Option<f64>,
    /// Mean candidates per decision (absent likewise).
    pub candidates_per_decision: Option<f64>,
    /// Mean idle time per agent with no open job on the board, and with open jobs out of the
    /// rule's reach, in time units.
    pub idle_no_open_job: f64,
    pub idle_out_of_reach: f64,
    /// The fraction of the team's idle time with open jobs out of reach; absent when it was
    /// never idle.
    pub out_of_reach_share: Option<f64>,
    /// The decisions by candidates, summed (absent when its rule records none).
    pub counts: Option<CandidateCounts>,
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
    /// The decision measures of the agents of team `role`, summed; absent when the team has
    /// no agent or the run was recorded before they were measured.
    pub fn team_decisions(&self, role: Role) -> Option<TeamDecisions> {
        let members: Vec<Decisions> = self
            .agents
            .iter()
            .filter(|a| a.team == role)
            .map(|a| a.decisions)
            .collect::<Option<_>>()?;
        if members.is_empty() {
            return None;
        }
        let decisions: u32 = members.iter().map(|d| d.count).sum();
        let counts = members.iter().try_fold(CandidateCounts::default(), |s, d| {
            d.candidates.map(|c| CandidateCounts {
                none: s.none + c.none,
                one: s.one + c.one,
                several: s.several + c.several,
                total: s.total + c.total,
            })
        });
        let of = |k: u32| k as f64 / decisions as f64;
        let measured = counts.filter(|_| decisions > 0);
        let agents = members.len() as f64;
        let no_open: f64 = members.iter().map(|d| d.idle_no_open_job).sum();
        let out: f64 = members.iter().map(|d| d.idle_out_of_reach).sum();
        Some(TeamDecisions {
            decisions,
            no_candidate: measured.map(|c| of(c.none)),
            one_candidate: measured.map(|c| of(c.one)),
            several_candidates: measured.map(|c| of(c.several)),
            several_of_any: measured
                .filter(|c| c.one + c.several > 0)
                .map(|c| c.several as f64 / (c.one + c.several) as f64),
            candidates_per_decision: measured.map(|c| c.total as f64 / decisions as f64),
            idle_no_open_job: no_open / agents,
            idle_out_of_reach: out / agents,
            out_of_reach_share: (no_open + out > 0.0).then(|| out / (no_open + out)),
            counts,
        })
    }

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
