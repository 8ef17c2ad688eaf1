//! Reports of a scenario's runs (LANGUAGE L4.1–L4.2): what `hgsim run` prints or writes.
//!
//! A [`Report`] is built from the per-run outcomes alone and carries them (`per_run`), so every
//! statistic in it can be recomputed from the report. It renders as text for people, or as
//! JSON, RON and CSV for programs.

pub mod budget;
pub mod experiment;
pub mod html;
pub mod plot;
pub mod replay;
pub mod svg;
pub mod trace;

use std::fmt::Write as _;

use serde::Serialize;

use crate::experiment::stats::{self, Fairness, Summary};
use crate::model::{defaults, Role, Scenario};
use crate::world::measures::TeamDecisions;
use crate::world::RunOutcome;

/// Output formats of `hgsim run`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    Text,
    Json,
    Ron,
    Csv,
}

impl std::str::FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Format, String> {
        match s {
            "text" => Ok(Format::Text),
            "json" => Ok(Format::Json),
            "ron" => Ok(Format::Ron),
            "csv" => Ok(Format::Csv),
            other => Err(format!(
                "unknown format `{other}`: use text, json, ron or csv"
            )),
        }
    }
}

/// The `format` field of a JSON or RON report.
pub(crate) const REPORT_FORMAT: &str = "hgsim-report";
/// The `format_version` field of a JSON or RON report.
pub(crate) const REPORT_FORMAT_VERSION: u32 = 1;

/// What a team's per-agent `tasks` counts (MODEL M6.1): tasks hunted (detected) for
/// hunters, tasks gathered for gatherers and generalists.
pub fn tasks_counted(role: Role) -> &'static str {
    match role {
        Role::Hunters => "detected",
        Role::Gatherers | Role::Generalists => "gathered",
    }
}

/// One agent over all runs.
#[derive(Debug, Clone, Serialize)]
pub struct AgentReport {
    /// Number within its team.
    pub index: u32,
    pub eta: Summary,
    pub distance: Summary,
    pub tasks: Summary,
    /// Idle time in time units.
    pub idle: Summary,
}

/// One team over all runs.
#[derive(Debug, Clone, Serialize)]
pub struct TeamReport {
    pub name: String,
    /// What each agent's `tasks` counts: `detected` (hunters) or `gathered` (gatherers and
    /// generalists, whose detections are `hunted` in the trace; MODEL M6.1, M8.6).
    pub tasks_counted: String,
    pub strategy: String,
    pub weight: f64,
    pub agents: Vec<AgentReport>,
    /// What the team's decisions found, per run (docs/model.md, "Measures").
    pub decisions: DecisionReport,
}

/// A team's decision measures over runs: each a summary of one value per run.
#[derive(Debug, Clone, Serialize)]
pub struct DecisionReport {
    /// Decisions of all the team's agents.
    pub decisions: Summary,
    /// Fractions of the decisions whose rule weighed no candidate, one, two or more (absent
    /// in every run for a rule that records no candidates).
    pub no_candidate: Summary,
    pub one_candidate: Summary,
    pub several_candidates: Summary,
    /// Of the decisions with a candidate, the fraction with two or more.
    pub several_of_any: Summary,
    pub candidates_per_decision: Summary,
    /// Idle time per agent with no open job of the team's kind on the board, and with open
    /// jobs its rule did not take (out of its reach), in time units.
    pub idle_no_open_job: Summary,
    pub idle_out_of_reach: Summary,
    /// The fraction of the team's idle time with open jobs out of reach.
    pub out_of_reach_share: Summary,
}

impl DecisionReport {
    fn of(runs: &[Option<TeamDecisions>]) -> DecisionReport {
        let pick = |f: &dyn Fn(&TeamDecisions) -> Option<f64>| {
            summary(
                &runs
                    .iter()
                    .map(|r| r.as_ref().and_then(f))
                    .collect::<Vec<_>>(),
            )
        };
        DecisionReport {
            decisions: pick(&|d| Some(d.decisions as f64)),
            no_candidate: pick(&|d| d.no_candidate),
            one_candidate: pick(&|d| d.one_candidate),
            several_candidates: pick(&|d| d.several_candidates),
            several_of_any: pick(&|d| d.several_of_any),
            candidates_per_decision: pick(&|d| d.candidates_per_decision),
            idle_no_open_job: pick(&|d| Some(d.idle_no_open_job)),
            idle_out_of_reach: pick(&|d| Some(d.idle_out_of_reach)),
            out_of_reach_share: pick(&|d| d.out_of_reach_share),
        }
    }
}

/// Per-team columns of `hgsim run --format csv` and of an experiment's `runs.csv`, each after
/// `TEAM.`: the team's decisions, those with no candidate, one, two or more (counts), the
/// mean candidates per decision, and idle time per agent with no open job and with open jobs
/// out of reach (docs/model.md, "Measures").
pub(crate) const TEAM_DECISION_COLUMNS: [&str; 7] = [
    "decisions",
    "decisions_0",
    "decisions_1",
    "decisions_2plus",
    "candidates_per_decision",
    "idle_no_open_job",
    "idle_out_of_reach",
];

/// The cells of [`TEAM_DECISION_COLUMNS`] for one team in one run (empty where absent).
pub(crate) fn team_decision_cells(d: Option<&TeamDecisions>) -> Vec<String> {
    let Some(d) = d else {
        return vec![String::new(); TEAM_DECISION_COLUMNS.len()];
    };
    let counts = d.counts.filter(|_| d.decisions > 0);
    let count = |f: fn(&crate::world::measures::CandidateCounts) -> u32| {
        counts.map(|c| f(&c).to_string()).unwrap_or_default()
    };
    vec![
        d.decisions.to_string(),
        count(|c| c.none),
        count(|c| c.one),
        count(|c| c.several),
        d.candidates_per_decision
            .map(|x| x.to_string())
            .unwrap_or_default(),
        d.idle_no_open_job.to_string(),
        d.idle_out_of_reach.to_string(),
    ]
}

/// A team's fairness test (MODEL M7.3).
#[derive(Debug, Clone, Serialize)]
pub struct FairnessReport {
    pub team: String,
    /// `anova` or `paired_t`; `none` when the test cannot be made (the reason says why).
    pub test: String,
    pub statistic: Option<f64>,
    pub critical: Option<f64>,
    pub p: Option<f64>,
    pub reject: Option<bool>,
    pub verdict: String,
}

/// One agent in one run.
#[derive(Debug, Clone, Serialize)]
pub struct RunAgent {
    pub eta: Option<f64>,
    pub distance: f64,
    pub tasks: u32,
}

/// One team in one run.
#[derive(Debug, Clone, Serialize)]
pub struct RunTeam {
    pub name: String,
    pub agents: Vec<RunAgent>,
    /// What its decisions found (absent for a run recorded before it was measured).
    pub decisions: Option<TeamDecisions>,
}

/// One run.
#[derive(Debug, Clone, Serialize)]
pub struct RunRow {
    pub run: u32,
    pub seed: u64,
    pub eta_total: Option<f64>,
    pub cost_total: f64,
    pub tasks_gathered: u32,
    pub tasks_detected: u32,
    pub area_explored: f64,
    pub gather_delay: Option<f64>,
    pub idle_time: f64,
    pub events: u64,
    pub teams: Vec<RunTeam>,
}

/// The report of a scenario's runs.
///
/// ```
/// use hgsim::report::{Format, Report};
///
/// let scenario = hgsim::lang::check_source(
///     hgsim::diagnostic::SourceFile::new("s.hgs",
///         r#"scenario "s" { horizon 40 runs 3 map { size 10 x 10 } hunters { count 2 } gatherers { count 1 } }"#),
///     std::path::Path::new("."),
/// ).scenario.unwrap();
/// let outcomes = hgsim::experiment::runner::run_all(&scenario, scenario.runs, 1).unwrap();
/// let report = Report::new(&scenario, &outcomes);
/// assert_eq!(report.per_run.len(), 3);
/// let json: serde_json::Value = serde_json::from_str(&report.render(Format::Json)).unwrap();
/// assert!(json["eta_total"]["ci95"].is_array() || json["eta_total"]["ci95"].is_null());
/// ```
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// What this document is, for programs that read it: always [`REPORT_FORMAT`].
    pub format: &'static str,
    /// The layout's version, [`REPORT_FORMAT_VERSION`]: raised when a field changes meaning
    /// or goes away (new fields may appear without it).
    pub format_version: u32,
    pub scenario: String,
    /// The hgsim version that made the report.
    pub version: String,
    pub seed: u64,
    pub runs: u32,
    pub horizon: f64,
    pub eta_total: Summary,
    pub cost_total: Summary,
    pub tasks_gathered: Summary,
    pub tasks_detected: Summary,
    pub area_explored: Summary,
    pub gather_delay: Summary,
    pub idle_time: Summary,
    pub events: Summary,
    pub teams: Vec<TeamReport>,
    pub fairness: Vec<FairnessReport>,
    pub per_run: Vec<RunRow>,
}

fn summary<T: Copy + Into<Option<f64>>>(values: &[T]) -> Summary {
    // Outcomes hold finite numbers only; a failure here would be an engine bug.
    Summary::of(values).expect("finite measures")
}

impl Report {
    /// Builds the report of `outcomes` (in run order) of `scenario`.
    pub fn new(scenario: &Scenario, outcomes: &[RunOutcome]) -> Report {
        let pick = |f: &dyn Fn(&RunOutcome) -> Option<f64>| -> Summary {
            summary(&outcomes.iter().map(f).collect::<Vec<_>>())
        };
        let mut teams = Vec::new();
        let mut fairness = Vec::new();
        let mut first = 0usize;
        for team in scenario.teams() {
            let n = team.count as usize;
            let members = first..first + n;
            first += n;
            let agents: Vec<AgentReport> = members
                .clone()
                .enumerate()
                .map(|(k, a)| {
                    let of = |f: &dyn Fn(&crate::world::AgentOutcome) -> Option<f64>| {
                        summary(&outcomes.iter().map(|o| f(&o.agents[a])).collect::<Vec<_>>())
                    };
                    AgentReport {
                        index: k as u32,
                        eta: of(&|x| x.eta),
                        distance: of(&|x| Some(x.distance)),
                        tasks: of(&|x| Some(x.tasks as f64)),
                        idle: of(&|x| Some(x.idle)),
                    }
                })
                .collect();
            let etas: Vec<Vec<Option<f64>>> = members
                .clone()
                .map(|a| outcomes.iter().map(|o| o.agents[a].eta).collect())
                .collect();
            fairness.extend(fairness_reports(team.role, &etas));
            let decided: Vec<Option<TeamDecisions>> = outcomes
                .iter()
                .map(|o| o.team_decisions(team.role))
                .collect();
            teams.push(TeamReport {
                name: team.role.name().to_string(),
                tasks_counted: tasks_counted(team.role).to_string(),
                strategy: team.strategy.name().to_string(),
                weight: team.weight,
                agents,
                decisions: DecisionReport::of(&decided),
            });
        }
        let per_run = outcomes
            .iter()
            .map(|o| {
                let mut first = 0usize;
                let teams = scenario
                    .teams()
                    .map(|t| {
                        let n = t.count as usize;
                        let agents = o.agents[first..first + n]
                            .iter()
                            .map(|a| RunAgent {
                                eta: a.eta,
                                distance: a.distance,
                                tasks: a.tasks,
                            })
                            .collect();
                        first += n;
                        RunTeam {
                            name: t.role.name().to_string(),
                            agents,
                            decisions: o.team_decisions(t.role),
                        }
                    })
                    .collect();
                RunRow {
                    run: o.run,
                    seed: o.seed,
                    eta_total: o.eta_total,
                    cost_total: o.cost_total,
                    tasks_gathered: o.tasks_gathered,
                    tasks_detected: o.tasks_detected,
                    area_explored: o.area_explored,
                    gather_delay: o.gather_delay,
                    idle_time: o.idle_time,
                    events: o.events,
                    teams,
                }
            })
            .collect();
        Report {
            format: REPORT_FORMAT,
            format_version: REPORT_FORMAT_VERSION,
            scenario: scenario.name.clone(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            seed: scenario.seed,
            runs: outcomes.len() as u32,
            horizon: scenario.horizon,
            eta_total: pick(&|o| o.eta_total),
            cost_total: pick(&|o| Some(o.cost_total)),
            tasks_gathered: pick(&|o| Some(o.tasks_gathered as f64)),
            tasks_detected: pick(&|o| Some(o.tasks_detected as f64)),
            area_explored: pick(&|o| Some(o.area_explored)),
            gather_delay: pick(&|o| o.gather_delay),
            idle_time: pick(&|o| Some(o.idle_time)),
            events: pick(&|o| Some(o.events as f64)),
            teams,
            fairness,
            per_run,
        }
    }

    /// Renders the report in a format.
    pub fn render(&self, format: Format) -> String {
        match format {
            Format::Text => self.text(),
            Format::Json => {
                let mut s = serde_json::to_string_pretty(self).expect("reports serialize");
                s.push('\n');
                s
            }
            Format::Ron => {
                // Present optional numbers as plain numbers, as JSON does (`None` where
                // JSON has `null`), not as `Some(0.0117)`.
                let config = ron::ser::PrettyConfig::default()
                    .extensions(ron::extensions::Extensions::IMPLICIT_SOME);
                let mut s = ron::ser::to_string_pretty(self, config).expect("reports serialize");
                s.push('\n');
                s
            }
            Format::Csv => self.csv(),
        }
    }

    /// One row per run: the mission measures, then every agent's η, distance and tasks, then
    /// each team's decision measures.
    fn csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut header: Vec<String> = [
            "run",
            "seed",
            "eta_total",
            "cost_total",
            "tasks_gathered",
            "tasks_detected",
            "area_explored",
            "gather_delay",
            "idle_time",
            "events",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        for t in &self.teams {
            for a in &t.agents {
                for m in ["eta", "distance", t.tasks_counted.as_str()] {
                    header.push(format!("{}.{}.{m}", t.name, a.index));
                }
            }
        }
        for t in &self.teams {
            header.extend(
                TEAM_DECISION_COLUMNS
                    .iter()
                    .map(|c| format!("{}.{c}", t.name)),
            );
        }
        w.write_record(&header).expect("in memory");
        let opt = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
        for r in &self.per_run {
            let mut row = vec![
                r.run.to_string(),
                r.seed.to_string(),
                opt(r.eta_total),
                r.cost_total.to_string(),
                r.tasks_gathered.to_string(),
                r.tasks_detected.to_string(),
                r.area_explored.to_string(),
                opt(r.gather_delay),
                r.idle_time.to_string(),
                r.events.to_string(),
            ];
            for t in &r.teams {
                for a in &t.agents {
                    row.push(opt(a.eta));
                    row.push(a.distance.to_string());
                    row.push(a.tasks.to_string());
                }
            }
            for t in &r.teams {
                row.extend(team_decision_cells(t.decisions.as_ref()));
            }
            w.write_record(&row).expect("in memory");
        }
        String::from_utf8(w.into_inner().expect("in memory")).expect("utf-8")
    }

    fn text(&self) -> String {
        let mut s = String::new();
        let runs = if self.runs == 1 {
            "1 run".to_string()
        } else {
            format!("{} runs", self.runs)
        };
        let _ = writeln!(
            s,
            "scenario \"{}\": {runs}, seed {}, horizon {} (hgsim {})",
            crate::diagnostic::escape_controls(&self.scenario),
            self.seed,
            self.horizon,
            self.version
        );
        let _ = writeln!(s);
        summary_rows(
            &mut s,
            "mission",
            &[
                ("η_t   effectiveness", &self.eta_total),
                ("C_t   weighted distance", &self.cost_total),
                ("γ_t   tasks gathered", &self.tasks_gathered),
                ("      tasks detected", &self.tasks_detected),
                ("      area explored", &self.area_explored),
                ("      detection → gathering", &self.gather_delay),
                ("      idle time per agent", &self.idle_time),
                ("      events", &self.events),
            ],
        );
        for t in &self.teams {
            let _ = writeln!(s);
            let _ = writeln!(
                s,
                "{} ({}, ρ = {}){:>width$}",
                t.name,
                t.strategy,
                t.weight,
                "",
                width = 0
            );
            let _ = writeln!(
                s,
                "  {:<8}{:>12}{:>24}{:>12}{:>12}{:>10}",
                "agent", "η", "95% interval", "distance", t.tasks_counted, "idle"
            );
            for a in &t.agents {
                let _ = writeln!(
                    s,
                    "  {:<8}{:>12}{:>24}{:>12}{:>12}{:>10}",
                    a.index,
                    num(a.eta.mean),
                    interval(a.eta.ci95),
                    num(a.distance.mean),
                    num(a.tasks.mean),
                    num(a.idle.mean)
                );
            }
            decision_rows(&mut s, &t.decisions);
        }
        if !self.fairness.is_empty() {
            let _ = writeln!(s);
            let _ = writeln!(
                s,
                "fairness of each team's η (one-way ANOVA; a paired t-test for two agents)"
            );
            for f in &self.fairness {
                let test = match f.test.as_str() {
                    "anova" => "one-way ANOVA",
                    "paired_t" => "paired t-test",
                    _ => "no test",
                };
                let _ = writeln!(s, "  {} ({test}): {}", f.team, f.verdict);
            }
        }
        s
    }
}

/// A table of summaries in the text report: a heading with the columns, then one row each.
fn summary_rows(s: &mut String, heading: &str, rows: &[(&str, &Summary)]) {
    let _ = writeln!(s, "{heading:<28}{:>12}{:>12}   95% interval", "mean", "sd");
    for (name, sm) in rows {
        let _ = writeln!(
            s,
            "  {:<26}{:>12}{:>12}   {}",
            name,
            num(sm.mean),
            num(sm.sd),
            interval(sm.ci95)
        );
    }
}

/// A team's decision measures in the text report, under its agents (docs/model.md,
/// "Measures").
fn decision_rows(s: &mut String, d: &DecisionReport) {
    summary_rows(
        s,
        "  decisions (team, per run)",
        &[
            ("  decisions", &d.decisions),
            ("  no candidate (share)", &d.no_candidate),
            ("  one candidate (share)", &d.one_candidate),
            ("  two or more (share)", &d.several_candidates),
            ("  two or more / any", &d.several_of_any),
            ("  candidates per decision", &d.candidates_per_decision),
            ("  idle, no open job", &d.idle_no_open_job),
            ("  idle, jobs out of reach", &d.idle_out_of_reach),
            ("  out of reach / idle", &d.out_of_reach_share),
        ],
    );
    if d.candidates_per_decision.n == 0 && d.decisions.mean.is_some_and(|m| m > 0.0) {
        let _ = writeln!(s, "    (its rule records no candidates)");
    }
}

/// Fairness reports of one team: a one-way ANOVA over its agents, and a paired t-test when it
/// has two (MODEL M7.3).
fn fairness_reports(role: Role, etas: &[Vec<Option<f64>>]) -> Vec<FairnessReport> {
    let team = role.name().to_string();
    let none = |reason: String| FairnessReport {
        team: team.clone(),
        test: "none".into(),
        statistic: None,
        critical: None,
        p: None,
        reject: None,
        verdict: reason,
    };
    if etas.len() < 2 {
        return vec![none(format!("no test: a team of {} agent", etas.len()))];
    }
    let of = |result: Result<Fairness, stats::StatsError>, name: &str| match result {
        Ok(f) => FairnessReport {
            team: team.clone(),
            test: f.test_name().into(),
            statistic: Some(f.statistic()),
            critical: Some(f.critical()),
            p: Some(f.p_value()),
            reject: Some(f.reject()),
            verdict: f.verdict("η", &team),
        },
        Err(e) => none(format!("no {name}: {e}")),
    };
    let mut out = vec![of(
        stats::one_way_anova(etas, defaults::ALPHA).map(Fairness::Anova),
        "ANOVA",
    )];
    if etas.len() == 2 {
        out.push(of(
            stats::fairness_test(etas, defaults::ALPHA),
            "paired t-test",
        ));
    }
    out
}

/// A number for the text report: 4 significant digits, or `—` when absent.
fn num(v: Option<f64>) -> String {
    match v {
        None => "—".into(),
        Some(0.0) => "0".into(),
        Some(x) if x.abs() >= 1e4 || x == x.trunc() && x.abs() < 1e4 => format!("{:.1}", x),
        Some(x) => {
            let digits = (3 - x.abs().log10().floor() as i32).clamp(0, 8) as usize;
            format!("{:.*}", digits, x)
        }
    }
}

fn interval(ci: Option<(f64, f64)>) -> String {
    match ci {
        None => "—".into(),
        Some((lo, hi)) => format!("[{}, {}]", num(Some(lo)), num(Some(hi))),
    }
}
