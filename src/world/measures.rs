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
    /// How many candidates those decisions weighed (what the rule handed to
    /// `DecisionCtx::record`); absent for a rule that records none: it planned a job or a
    /// flight without recording a candidate (docs/model.md says which rules do).
    pub candidates: Option<CandidateCounts>,
    /// Idle time while the board held no open job of its team's kind (no detected task, or
    /// no frontier, that no agent holds), in time units.
    pub idle_no_open_job: f64,
    /// Idle time while the board held an open job of its team's kind that its rule did not
    /// take (for a rule bounded by the margins: every open one beyond R_u, or without a
    /// path), in time units. With `idle_no_open_job` it makes up the agent's idle time.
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::NullSink;
    use crate::world::World;

    #[test]
    fn a_tally_counts_decisions_by_candidates_and_a_rule_that_records_none_is_absent() {
        let mut t = DecisionTally::default();
        t.decision(0, false);
        t.decision(1, true);
        t.decision(5, true);
        let d = t.outcome(0, 0);
        assert_eq!(d.count, 3);
        let counts = CandidateCounts {
            none: 1,
            one: 1,
            several: 1,
            total: 6,
        };
        assert_eq!(d.candidates, Some(counts));
        // Idling with nothing recorded is a decision without a candidate, not silence.
        t.decision(0, false);
        assert!(t.outcome(0, 0).candidates.is_some());
        // A job planned with nothing recorded: the rule does not record its candidates.
        t.decision(0, true);
        assert_eq!(t.outcome(0, 0).candidates, None);
        assert_eq!(t.outcome(0, 0).count, 5);
    }

    #[test]
    fn idle_time_out_of_reach_runs_from_the_event_that_opened_it_to_the_one_that_closed_it() {
        let mut t = DecisionTally::default();
        for (now, out) in [
            (1000, false),
            (2000, true),
            (2500, true),
            (4000, false),
            (7000, true),
        ] {
            t.note(now, out);
        }
        // [2000, 4000) and [7000, 10000) out of reach: 5 units; the rest of 9 idle: 4.
        let d = t.outcome(10_000, 9000);
        assert_eq!((d.idle_out_of_reach, d.idle_no_open_job), (5.0, 4.0));
    }

    fn agent(team: Role, decisions: Option<Decisions>) -> AgentOutcome {
        AgentOutcome {
            id: 0,
            team,
            index: 0,
            distance: 1.0,
            tasks: 0,
            hunted: 0,
            eta: Some(0.0),
            idle: decisions.map_or(0.0, |d| d.idle_no_open_job + d.idle_out_of_reach),
            decisions,
        }
    }

    fn outcome(agents: Vec<AgentOutcome>) -> RunOutcome {
        RunOutcome {
            run: 0,
            seed: 0,
            eta_total: None,
            cost_total: 0.0,
            tasks_gathered: 0,
            tasks_detected: 0,
            area_explored: 0.0,
            area_series: Vec::new(),
            gather_delay: None,
            idle_time: 0.0,
            events: 0,
            end_time: 0.0,
            agents,
        }
    }

    #[test]
    fn a_teams_decisions_are_its_agents_summed_and_shared_out() {
        let g = |none, one, several, total, idle: (f64, f64)| {
            Some(Decisions {
                count: none + one + several,
                candidates: Some(CandidateCounts {
                    none,
                    one,
                    several,
                    total: total as u64,
                }),
                idle_no_open_job: idle.0,
                idle_out_of_reach: idle.1,
            })
        };
        let o = outcome(vec![
            agent(Role::Hunters, None),
            agent(Role::Gatherers, g(3, 4, 1, 7, (10.0, 50.0))),
            agent(Role::Gatherers, g(1, 0, 1, 3, (0.0, 20.0))),
        ]);
        let d = o.team_decisions(Role::Gatherers).unwrap();
        assert_eq!(d.decisions, 10);
        assert_eq!(
            (d.no_candidate, d.one_candidate, d.several_candidates),
            (Some(0.4), Some(0.4), Some(0.2))
        );
        assert_eq!(d.several_of_any, Some(2.0 / 6.0));
        assert_eq!(d.candidates_per_decision, Some(1.0));
        assert_eq!((d.idle_no_open_job, d.idle_out_of_reach), (5.0, 35.0));
        assert_eq!(d.out_of_reach_share, Some(70.0 / 80.0));
        // A team recorded before the measures existed, and an absent team: no measures.
        assert_eq!(o.team_decisions(Role::Hunters), None);
        assert_eq!(o.team_decisions(Role::Generalists), None);
        // One agent whose rule records nothing makes the team's candidates absent.
        let silent = Decisions {
            candidates: None,
            ..g(0, 2, 0, 2, (0.0, 0.0)).unwrap()
        };
        let o = outcome(vec![agent(Role::Gatherers, Some(silent))]);
        let d = o.team_decisions(Role::Gatherers).unwrap();
        assert_eq!(
            (d.decisions, d.no_candidate, d.candidates_per_decision),
            (2, None, None)
        );
        assert_eq!(d.out_of_reach_share, None, "never idle");
    }

    /// The reference: whether the board holds a job of the agent's team's kind that nobody
    /// holds, from every task and every cell (not the engine's lists). A task is on the
    /// board when its cell is in the board's detected set: a task a team protocol credits to
    /// its hunter without showing it is detected but not on the board.
    fn open_job(w: &World, a: usize) -> bool {
        let team = &w.teams[w.agents[a].team];
        let on_board = w.tasks.detected_bits();
        let task = w
            .tasks
            .all()
            .iter()
            .any(|t| t.is_live() && on_board.get(t.cell) && t.hold.is_none());
        let frontier =
            (0..w.grid.len() as u32).any(|c| w.board.is_frontier(c) && w.board.hold(c).is_none());
        (team.gathers() && task) || (team.hunts() && frontier)
    }

    /// Idle time split by an integration over the world as it stands after every event, for
    /// rules of every kind: it must equal the engine's split to the tick.
    #[test]
    fn the_idle_split_equals_an_integration_of_the_board_between_events() {
        // (file, --set flags, whether some agent is idle with open jobs out of reach)
        let cases: [(&str, &[&str], bool); 5] = [
            ("scenarios/paper/simple.hgs", &["horizon=300"], true),
            (
                "scenarios/paper/confined.hgs",
                &["horizon=300", "gatherers.margins.uncertain=30"],
                true,
            ),
            (
                "scenarios/paper/simple.hgs",
                &[
                    "horizon=300",
                    "gatherers.strategy=nearest",
                    "hunters.strategy=random-walk",
                ],
                true,
            ),
            (
                "scenarios/paper/simple.hgs",
                &[
                    "horizon=300",
                    "hunters.strategy=negotiation",
                    "gatherers.strategy=negotiation",
                ],
                false,
            ),
            (
                "scenarios/paper/figures/fig11-generalists-simple.hgs",
                &["horizon=200"],
                false,
            ),
        ];
        for (file, sets, expect_out) in cases {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
            let mut scenario = crate::lang::check_file(&path).scenario.expect(file);
            crate::lang::apply_sets(&mut scenario, sets).expect("valid sets");
            let n = scenario.teams().map(|t| t.count as usize).sum();
            let (mut idle, mut out) = (vec![0u64; n], vec![0u64; n]);
            let mut last: Option<(Tick, Vec<(bool, bool)>)> = None;
            let mut step = |w: &World, now: Tick, last: &mut Option<(Tick, Vec<(bool, bool)>)>| {
                if let Some((t, states)) = last.as_ref() {
                    for (a, &(was_idle, was_open)) in states.iter().enumerate() {
                        idle[a] += if was_idle { now - t } else { 0 };
                        out[a] += if was_idle && was_open { now - t } else { 0 };
                    }
                }
                let states = (0..w.agents.len())
                    .map(|a| {
                        let is_idle = w.agents[a].idle_since.is_some();
                        (is_idle, is_idle && open_job(w, a))
                    })
                    .collect();
                *last = Some((now, states));
            };
            let (outcome, mission) =
                crate::experiment::runner::run_watched(&scenario, 0, &mut NullSink, |w| {
                    step(w, w.now, &mut last)
                })
                .unwrap();
            let end = (outcome.end_time * TICKS_PER_UNIT as f64).round() as Tick;
            step(mission.world(), end, &mut last);
            let mut any_out = false;
            for (a, agent) in outcome.agents.iter().enumerate() {
                let d = agent.decisions.expect("measured");
                let ticks = |x: f64| (x * TICKS_PER_UNIT as f64).round() as u64;
                assert_eq!(
                    ticks(agent.idle),
                    idle[a],
                    "{file} {sets:?}: agent {a}'s idle"
                );
                assert_eq!(
                    (ticks(d.idle_no_open_job), ticks(d.idle_out_of_reach)),
                    (idle[a] - out[a], out[a]),
                    "{file} {sets:?}: agent {a}"
                );
                any_out |= out[a] > 0;
            }
            assert_eq!(
                any_out, expect_out,
                "{file} {sets:?}: idle time out of reach"
            );
        }
    }
}
