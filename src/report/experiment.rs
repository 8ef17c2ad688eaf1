//! The results of an experiment (LANGUAGE L4.4): one CSV row per run, a JSON summary per
//! point with the tests' results, and the plots — built from the plan and the finished runs
//! alone, with no I/O, so an unsharded run and a merge of shards give the same bytes.
//!
//! Rows are ordered by unit (point, then run) whatever order they finished in. Every number
//! and every piece of text a plot shows is also in the summary (`plots[].chart`). A numeric
//! sweep of one or two parameters also gets a fitted quadratic per plotted measure
//! (`experiment::fit`, `fits[]`), drawn on its line chart or heat map.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::experiment::fit::{self, Fit, Kind as FitKind};
use crate::experiment::journal::Row;
use crate::experiment::plan::{Kind, Plan, Point, Unit};
use crate::experiment::stats::{self, Summary, TTest};
use crate::model::sweep::variant_file_stems;
use crate::model::{Alternative, Measure, ParamPath, TestMargin, TestSpec};
use crate::world::RunOutcome;

use super::plot::{
    self, Band, Bar, BarChart, BoxChart, BoxStats, CurveFit, HeatMap, LineChart, OptimumMark,
    Series,
};
use super::svg::short;
use super::{team_decision_cells, Report, TEAM_DECISION_COLUMNS};

/// Columns of the measures in `runs.csv`, after the point's columns, `run` and `seed`; each
/// team's decision columns follow them (`TEAM.decisions`, … [`TEAM_DECISION_COLUMNS`]).
pub(crate) const MEASURE_COLUMNS: [&str; 9] = [
    "eta_total",
    "cost_total",
    "tasks_gathered",
    "tasks_detected",
    "area_explored",
    "gather_delay",
    "idle_time",
    "events",
    "end_time",
];

/// One point's results.
#[derive(Debug, Clone, Serialize)]
pub struct PointSummary {
    pub index: usize,
    pub label: String,
    /// The settings of the point, `[path, value]` in order.
    pub settings: Vec<[String; 2]>,
    /// Why the point was not run (it breaks a rule), if it was not.
    pub skipped: Option<String>,
    /// The point's report: every measure's summary, per team and agent, fairness tests.
    /// Absent for a skipped point.
    pub report: Option<Report>,
}

/// A test of the experiment block, with its result or why it could not be made.
#[derive(Debug, Clone, Serialize)]
pub struct TestSummary {
    /// The test as written, e.g. `paired "eg" > "benchmark" by 15% on eta_total`.
    pub test: String,
    pub a: String,
    pub b: String,
    pub measure: String,
    pub result: Option<TTest>,
    pub verdict: String,
    /// The same test against the toughest variant of the baseline's family, when the family
    /// has more than one variant (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub against_best: Option<AgainstBest>,
}

/// A test repeated against the best of the baseline's family: the variants, other than the
/// test's first, that set the same parameters as the baseline (to other values) — a sweep
/// written out as variants, such as Figure 9's benchmark over its margins. "Best" is the
/// toughest baseline for the test's direction: the highest mean of the measure for `>` and
/// `!=`, the lowest for `<` (the first in file order on a tie). It is chosen from the same
/// runs the test uses, so its mean is biased towards the extreme: a test of `a > best` that
/// rejects H0 does so against a baseline that is, if anything, flattered.
#[derive(Debug, Clone, Serialize)]
pub struct AgainstBest {
    /// The best variant (it may be the baseline itself).
    pub b: String,
    /// How many variants the family has, the baseline included.
    pub family: usize,
    pub result: Option<TTest>,
    pub verdict: String,
}

/// A plot: its file under the output directory and everything it shows.
#[derive(Debug, Clone, Serialize)]
pub struct PlotSummary {
    pub file: String,
    pub measure: String,
    pub chart: Chart,
}

/// The data of a plot.
#[derive(Debug, Clone, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Chart {
    Line(LineChart),
    Bar(BarChart),
    Box(BoxChart),
    Heat(HeatMap),
}

/// The summary of an experiment (`summary.json`).
#[derive(Debug, Clone, Serialize)]
pub struct ExperimentSummary {
    pub scenario: String,
    pub version: String,
    /// `sweep` or `variants`.
    pub kind: String,
    pub seed: u64,
    pub runs: u32,
    pub alpha: f64,
    /// The varied parameters and their values, for a sweep.
    pub varies: Vec<VarySummary>,
    pub points: Vec<PointSummary>,
    pub tests: Vec<TestSummary>,
    pub plots: Vec<PlotSummary>,
    /// Per plotted measure of a numeric sweep of one or two parameters, the fitted quadratic
    /// and its optimum (absent for variants and other sweeps).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub fits: Vec<FitSummary>,
}

/// A quadratic response surface fitted to one measure's per-run values over a sweep.
#[derive(Debug, Clone, Serialize)]
pub struct FitSummary {
    pub measure: String,
    /// The fitted parameters: `x` first, then `y`. `x` is the last `vary` line, the line
    /// chart's and heat map's horizontal axis; `y` the first, the heat map's vertical axis.
    pub parameters: Vec<String>,
    /// Runs left out because the measure is absent in them (e.g. η_t of a run that gathered
    /// nothing at no cost, MODEL M6.1).
    pub runs_without_value: usize,
    /// The fit, or `null` when none could be made (`reason` says why).
    pub fit: Option<Fit>,
    pub reason: Option<String>,
}

/// A `vary` line.
#[derive(Debug, Clone, Serialize)]
pub struct VarySummary {
    pub path: String,
    pub values: Vec<String>,
}

/// Everything an experiment writes, as text.
#[derive(Debug, Clone)]
pub struct Results {
    pub summary: ExperimentSummary,
    pub csv: String,
    /// `(file under the output directory, SVG)`.
    pub svgs: Vec<(String, String)>,
}

impl Results {
    /// The results of `plan` from its finished runs; `rows` must hold every unit of the plan.
    pub fn new(plan: &Plan, rows: &BTreeMap<Unit, Row>) -> Result<Results, String> {
        let outcomes = outcomes_by_point(plan, rows)?;
        let points: Vec<PointSummary> = plan
            .points
            .iter()
            .map(|p| PointSummary {
                index: p.index,
                label: p.label.clone(),
                settings: p
                    .sets
                    .iter()
                    .map(|(path, v)| [path.to_string(), v.to_string()])
                    .collect(),
                skipped: p.scenario.as_ref().err().cloned(),
                report: p.scenario.as_ref().ok().map(|s| {
                    let mut r = Report::new(s, &outcomes[p.index]);
                    // The runs are in runs.csv; the summary keeps the statistics.
                    r.per_run.clear();
                    r
                }),
            })
            .collect();
        let tests = plan
            .experiment
            .tests
            .iter()
            .map(|t| test_summary(plan, &outcomes, t))
            .collect();
        let mut plots = Vec::new();
        let mut svgs = Vec::new();
        let mut fits = Vec::new();
        for measure in plan.plotted() {
            let fitted = fit_of(plan, &outcomes, measure);
            for (file, mut chart) in charts(plan, &outcomes, measure) {
                if let Some(f) = &fitted {
                    draw_fit(&mut chart, f);
                }
                let svg = match &chart {
                    Chart::Line(c) => plot::line_svg(c),
                    Chart::Bar(c) => plot::bar_svg(c),
                    Chart::Box(c) => plot::box_svg(c),
                    Chart::Heat(c) => plot::heat_svg(c),
                }
                .map_err(|e| format!("cannot draw {file}: {e}"))?;
                svgs.push((file.clone(), svg));
                plots.push(PlotSummary {
                    file,
                    measure: measure.name().to_string(),
                    chart,
                });
            }
            fits.extend(fitted);
        }
        if plan.kind == Kind::Variants {
            let labels: Vec<&str> = plan.points.iter().map(|p| p.label.as_str()).collect();
            let stems = variant_file_stems(&labels);
            for p in &plan.points {
                let Ok(scenario) = &p.scenario else { continue };
                for (team, c) in agents_charts(plan, scenario, &p.label, &outcomes[p.index]) {
                    let file = format!("plots/agents-{}-{team}.svg", stems[p.index]);
                    let svg = plot::box_svg(&c).map_err(|e| format!("cannot draw {file}: {e}"))?;
                    svgs.push((file.clone(), svg));
                    plots.push(PlotSummary {
                        file,
                        measure: "eta".to_string(),
                        chart: Chart::Box(c),
                    });
                }
            }
        }
        let summary = ExperimentSummary {
            scenario: plan.base.name.clone(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            kind: match plan.kind {
                Kind::Sweep => "sweep",
                Kind::Variants => "variants",
            }
            .to_string(),
            seed: plan.base.seed,
            runs: plan.runs,
            alpha: plan.experiment.alpha,
            varies: plan
                .experiment
                .varies
                .iter()
                .map(|v| VarySummary {
                    path: v.path.to_string(),
                    values: v.values.iter().map(|x| x.to_string()).collect(),
                })
                .collect(),
            points,
            tests,
            plots,
            fits,
        };
        Ok(Results {
            csv: runs_csv(plan, &outcomes),
            summary,
            svgs,
        })
    }

    /// `summary.json`, pretty-printed.
    pub(crate) fn summary_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(&self.summary).expect("summaries serialise");
        s.push('\n');
        s
    }

    /// The lines printed at the end of an experiment: each test's verdict, and after it the
    /// verdict against the best of the baseline's family where there is one.
    pub fn verdicts(&self) -> Vec<String> {
        let mut lines = Vec::new();
        for t in &self.summary.tests {
            lines.push(format!("{}: {}", t.test, t.verdict));
            if let Some(best) = &t.against_best {
                let which = if best.b == t.b {
                    format!("\"{}\" is itself the best", t.b)
                } else {
                    format!("the best is \"{}\"", best.b)
                };
                lines.push(format!(
                    "  against the best of the {} variants that set what \"{}\" sets ({which}): {}",
                    best.family, t.b, best.verdict
                ));
            }
        }
        lines
    }

    /// The points that were not run, as `(label, reason)`.
    pub fn skipped(&self) -> Vec<(&str, &str)> {
        self.summary
            .points
            .iter()
            .filter_map(|p| p.skipped.as_deref().map(|r| (p.label.as_str(), r)))
            .collect()
    }
}

impl Results {
    /// The lines printed for the fitted optima: one per fit, saying where the optimum is,
    /// whether it lies inside the points run, and its 95% region (or why there is none).
    pub(crate) fn fit_lines(&self) -> Vec<String> {
        self.summary.fits.iter().map(fit_line).collect()
    }
}

fn fit_line(f: &FitSummary) -> String {
    let over = f.parameters.join(" × ");
    let Some(fit) = &f.fit else {
        return format!(
            "fit of {} over {over}: none, {}",
            f.measure,
            f.reason.as_deref().unwrap_or("")
        );
    };
    let coords = |v: &[f64]| {
        f.parameters
            .iter()
            .zip(v)
            .map(|(p, x)| format!("{p} = {}", short(*x)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let lof = fit
        .lack_of_fit
        .as_ref()
        .map(|l| format!(", lack of fit p = {}", short(l.p_value)))
        .unwrap_or_default();
    let head = format!(
        "fit of {} over {over}: quadratic, {} runs at {} points, R² {:.3}{lof}",
        f.measure, fit.runs, fit.points, fit.r_squared
    );
    let at = match &fit.stationary {
        None => "no unique stationary point".to_string(),
        Some(s) => format!(
            "{} at {} (fitted {}), {} the points run",
            s.kind.name(),
            coords(&s.at),
            short(s.value),
            if s.inside { "inside" } else { "outside" }
        ),
    };
    let region = match (&fit.region, &fit.region_note) {
        (Some(r), _) => {
            let spans = f
                .parameters
                .iter()
                .zip(r.lo.iter().zip(&r.hi))
                .map(|(p, (lo, hi))| format!("{p} {}–{}", short(*lo), short(*hi)))
                .collect::<Vec<_>>()
                .join(", ");
            format!(
                "; {:.0}% region {spans}{}",
                r.level * 100.0,
                if r.inside {
                    ""
                } else {
                    " (reaches outside the points run)"
                }
            )
        }
        (None, Some(note)) if fit.optimum().is_some() => format!("; no 95% region: {note}"),
        _ => String::new(),
    };
    format!("{head}; {at}{region}")
}

/// The quadratic fit of measure `m` over a numeric sweep of one or two parameters, from every
/// run with a value; `None` for variants and for other sweeps.
fn fit_of(plan: &Plan, outcomes: &[Vec<RunOutcome>], m: Measure) -> Option<FitSummary> {
    let varies = &plan.experiment.varies;
    let numeric_line = |k: usize| varies[k].values.iter().all(|v| numeric(v).is_some());
    if plan.kind != Kind::Sweep
        || !(1..=2).contains(&varies.len())
        || !(0..varies.len()).all(numeric_line)
    {
        return None;
    }
    let (xl, yl) = (varies.len() - 1, 0);
    let mut at = Vec::new();
    let mut values = Vec::new();
    let mut missing = 0;
    for p in plan.points.iter().filter(|p| p.scenario.is_ok()) {
        let idx = point_indices(plan, p.index);
        let coord = |k: usize| numeric(&varies[k].values[idx[k]]).expect("numeric");
        let (x, y) = (coord(xl), if varies.len() == 2 { coord(yl) } else { 0.0 });
        for o in &outcomes[p.index] {
            match measure_of(o, m) {
                Some(v) => {
                    at.push(nalgebra::Point2::new(x, y));
                    values.push(v);
                }
                None => missing += 1,
            }
        }
    }
    let result = if varies.len() == 1 {
        let xs: Vec<f64> = at.iter().map(|q| q.x).collect();
        fit::fit_one(&xs, &values, fit::BOOTSTRAP_SEED)
    } else {
        fit::fit_two(&at, &values, fit::BOOTSTRAP_SEED)
    };
    let mut parameters = vec![varies[xl].path.to_string()];
    if varies.len() == 2 {
        parameters.push(varies[yl].path.to_string());
    }
    Some(FitSummary {
        measure: m.name().to_string(),
        parameters,
        runs_without_value: missing,
        reason: result.as_ref().err().map(|e| e.to_string()),
        fit: result.ok(),
    })
}

/// Puts a fit on its chart: the optimum and region on a heat map; the curve, optimum and
/// interval on a one-parameter line chart.
fn draw_fit(chart: &mut Chart, f: &FitSummary) {
    let Some(fit) = &f.fit else { return };
    let optimum = fit.optimum();
    let what = |kind: FitKind| format!("fitted {}", kind.name());
    match chart {
        Chart::Heat(map) if fit.parameters == 2 => {
            let Some(s) = optimum else { return };
            let region = fit.region.as_ref();
            map.optimum = Some(OptimumMark {
                // Short: it is wrapped into the colour bar's strip; the numbers are in `fits`.
                label: format!(
                    "{}, {}",
                    what(s.kind),
                    if region.is_some() {
                        "95% region"
                    } else {
                        "no 95% region"
                    }
                ),
                at: (s.at[0], s.at[1]),
                region: region
                    .map(|r| r.outline.iter().map(|p| (p[0], p[1])).collect())
                    .unwrap_or_default(),
            });
        }
        Chart::Line(line) if fit.parameters == 1 && line.series.len() == 1 => {
            let xs = line.series[0].points.iter().map(|b| b.x);
            let lo = xs.clone().fold(f64::INFINITY, f64::min);
            let hi = xs.fold(f64::NEG_INFINITY, f64::max);
            if lo >= hi {
                return;
            }
            const SAMPLES: usize = 64;
            let curve = (0..=SAMPLES)
                .map(|k| {
                    let x = lo + (hi - lo) * k as f64 / SAMPLES as f64;
                    (x, fit.value_at(&[x]))
                })
                .collect();
            let interval = fit.region.as_ref().map(|r| (r.lo[0], r.hi[0]));
            let label = match (optimum, interval) {
                (Some(s), Some((a, b))) => format!(
                    "quadratic fit, {} at {} (95%: {}–{})",
                    s.kind.name(),
                    short(s.at[0]),
                    short(a),
                    short(b)
                ),
                (Some(s), None) => format!(
                    "quadratic fit, {} at {} (no bounded 95% interval)",
                    s.kind.name(),
                    short(s.at[0])
                ),
                (None, _) => "quadratic fit, no optimum".to_string(),
            };
            line.fit = Some(CurveFit {
                label,
                curve,
                optimum: optimum.map(|s| s.at[0]),
                interval: optimum.and(interval),
            });
        }
        _ => {}
    }
}

/// Each point's outcomes in run order (empty for skipped points).
fn outcomes_by_point(
    plan: &Plan,
    rows: &BTreeMap<Unit, Row>,
) -> Result<Vec<Vec<RunOutcome>>, String> {
    let mut out: Vec<Vec<RunOutcome>> = vec![Vec::new(); plan.points.len()];
    for unit in plan.units() {
        let row = rows.get(&unit).ok_or_else(|| {
            format!(
                "run {} of point {} ({}) is missing",
                unit.run, unit.point, plan.points[unit.point].label
            )
        })?;
        out[unit.point].push(row.outcome.clone());
    }
    Ok(out)
}

/// The value of a measure in one run.
pub(crate) fn measure_of(o: &RunOutcome, m: Measure) -> Option<f64> {
    o.measure(m)
}

/// A text cell as spreadsheets should read it: one that begins with `=`, `+`, `-`, `@`, a
/// tab or a carriage return would be taken for a formula, so it gets a leading `'` (the
/// OWASP advice; issue 12). Only names written by the user are text cells: numbers,
/// negative ones included, are written as they are.
pub(crate) fn spreadsheet_safe(text: &str) -> String {
    if text.starts_with(['=', '+', '-', '@', '\t', '\r']) {
        format!("'{text}")
    } else {
        text.to_string()
    }
}

fn runs_csv(plan: &Plan, outcomes: &[Vec<RunOutcome>]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["point".to_string()];
    match plan.kind {
        Kind::Variants => header.push("variant".into()),
        Kind::Sweep => header.extend(plan.experiment.varies.iter().map(|v| v.path.to_string())),
    }
    header.push("run".into());
    header.push("seed".into());
    header.extend(MEASURE_COLUMNS.iter().map(|s| s.to_string()));
    // The base scenario's teams: every point has the same ones (a point changes settings).
    let roles: Vec<crate::model::Role> = plan.base.teams().map(|t| t.role).collect();
    for role in &roles {
        header.extend(
            TEAM_DECISION_COLUMNS
                .iter()
                .map(|c| format!("{}.{c}", role.name())),
        );
    }
    w.write_record(&header).expect("in memory");
    let opt = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    for p in &plan.points {
        for o in &outcomes[p.index] {
            let mut row = vec![p.index.to_string()];
            match plan.kind {
                Kind::Variants => row.push(spreadsheet_safe(&p.label)),
                Kind::Sweep => row.extend(p.sets.iter().map(|(_, v)| v.to_string())),
            }
            row.push(o.run.to_string());
            row.push(o.seed.to_string());
            row.push(opt(o.eta_total));
            row.push(o.cost_total.to_string());
            row.push(o.tasks_gathered.to_string());
            row.push(o.tasks_detected.to_string());
            row.push(o.area_explored.to_string());
            row.push(opt(o.gather_delay));
            row.push(o.idle_time.to_string());
            row.push(o.events.to_string());
            row.push(o.end_time.to_string());
            for &role in &roles {
                row.extend(team_decision_cells(o.team_decisions(role).as_ref()));
            }
            w.write_record(&row).expect("in memory");
        }
    }
    String::from_utf8(w.into_inner().expect("in memory")).expect("utf-8")
}

/// The test as the user reads it.
fn describe_test(t: &TestSpec) -> String {
    let op = match t.alternative {
        Alternative::Greater => ">",
        Alternative::Less => "<",
        Alternative::TwoSided => "!=",
    };
    let by = match t.margin {
        TestMargin::Absolute(0.0) => String::new(),
        TestMargin::Absolute(d) => format!(" by {d}"),
        TestMargin::FractionOfBaseline(f) => {
            format!(" by {}%", crate::model::param::format_percent(f))
        }
    };
    format!(
        "paired \"{}\" {op} \"{}\"{by} on {}",
        t.a,
        t.b,
        t.measure.name()
    )
}

fn test_summary(plan: &Plan, outcomes: &[Vec<RunOutcome>], t: &TestSpec) -> TestSummary {
    let (result, verdict) = paired(plan, outcomes, t, &t.b);
    TestSummary {
        test: describe_test(t),
        a: t.a.clone(),
        b: t.b.clone(),
        measure: t.measure.name().to_string(),
        result,
        verdict,
        against_best: against_best(plan, outcomes, t),
    }
}

/// The paired test `t` with `b` as its baseline: the result, and the verdict or why there is
/// no test.
fn paired(
    plan: &Plan,
    outcomes: &[Vec<RunOutcome>],
    t: &TestSpec,
    b: &str,
) -> (Option<TTest>, String) {
    let values = |name: &str| -> Result<Vec<Option<f64>>, String> {
        let p = plan
            .points
            .iter()
            .find(|p| p.label == name)
            .ok_or_else(|| format!("no variant \"{name}\""))?;
        if let Err(reason) = &p.scenario {
            return Err(format!("variant \"{name}\" was skipped: {reason}"));
        }
        Ok(outcomes[p.index]
            .iter()
            .map(|o| measure_of(o, t.measure))
            .collect())
    };
    let result = values(&t.a).and_then(|a| {
        let b = values(b)?;
        stats::paired_t_test(&a, &b, t.alternative, t.margin, plan.experiment.alpha)
            .map_err(|e| format!("no test: {e}"))
    });
    match result {
        Ok(r) => {
            let verdict = r.verdict(t.measure.name(), &t.a, b);
            (Some(r), verdict)
        }
        Err(reason) => (None, reason),
    }
}

/// The parameters a variant sets, each once, in a fixed order.
fn set_paths(p: &Point) -> Vec<&ParamPath> {
    let mut v: Vec<&ParamPath> = p.sets.iter().map(|(path, _)| path).collect();
    v.sort();
    v.dedup();
    v
}

/// `t` against the best of its baseline's family ([`AgainstBest`]), if the family has more
/// than one variant that ran.
fn against_best(plan: &Plan, outcomes: &[Vec<RunOutcome>], t: &TestSpec) -> Option<AgainstBest> {
    let baseline = plan.points.iter().find(|p| p.label == t.b)?;
    let family: Vec<_> = plan
        .points
        .iter()
        .filter(|p| p.label != t.a && p.scenario.is_ok() && set_paths(p) == set_paths(baseline))
        .collect();
    if family.len() < 2 {
        return None;
    }
    let mean = |p: &Point| summary_of(&outcomes[p.index], t.measure).mean;
    let tougher = |x: f64, than: f64| match t.alternative {
        Alternative::Less => x < than,
        Alternative::Greater | Alternative::TwoSided => x > than,
    };
    let mut best: Option<(&Point, f64)> = None;
    for p in &family {
        if let Some(m) = mean(p) {
            if best.is_none_or(|(_, b)| tougher(m, b)) {
                best = Some((p, m));
            }
        }
    }
    let (best, _) = best?;
    let (result, verdict) = paired(plan, outcomes, t, &best.label);
    Some(AgainstBest {
        b: best.label.clone(),
        family: family.len(),
        result,
        verdict,
    })
}

/// A measure's axis label, with its unit.
pub(crate) fn measure_label(m: Measure) -> &'static str {
    match m {
        Measure::EtaTotal => "η_t (tasks per unit of weighted distance)",
        Measure::CostTotal => "C_t (weighted distance, cells)",
        Measure::TasksGathered => "γ_t (tasks gathered)",
        Measure::TasksDetected => "tasks detected",
        Measure::AreaExplored => "area explored (fraction of free cells)",
        Measure::GatherDelay => "detection to gathering (time units)",
        Measure::IdleTime => "idle time per agent (time units)",
        Measure::Events => "events per mission",
    }
}

/// A measure in words for titles: its symbol where the paper has one.
pub(crate) fn measure_words(m: Measure) -> &'static str {
    match m {
        Measure::EtaTotal => "effectiveness η_t",
        Measure::CostTotal => "weighted distance C_t",
        Measure::TasksGathered => "tasks gathered γ_t",
        Measure::TasksDetected => "tasks detected",
        Measure::AreaExplored => "area explored",
        Measure::GatherDelay => "time from detection to gathering",
        Measure::IdleTime => "idle time per agent",
        Measure::Events => "events per mission",
    }
}

/// A parameter's axis label in words, with its symbol and unit where it has them:
/// `gatherers.coordination` is "gatherers' coordination factor μ". Read from the path's
/// written form, so that every path has a label (an unknown one is shown as written).
pub(crate) fn param_label(p: &ParamPath) -> String {
    let text = p.to_string();
    let (team, setting) = match text.split_once('.') {
        Some((t, rest)) if ["hunters", "gatherers", "generalists"].contains(&t) => (Some(t), rest),
        _ => (None, text.as_str()),
    };
    let words = match (team.is_some(), setting) {
        (false, "seed") => "seed",
        (false, "horizon") => "horizon τ (time units)",
        (false, "runs") => "runs",
        (false, "tasks.count") => "number of tasks m",
        (false, "knowledge.decay") => "decay time D (time units)",
        (false, "knowledge.distance") => "distance",
        (false, "map.moves") => "moves",
        (true, "count") => "number of agents",
        (true, "speed") => "speed (cells per time unit)",
        (true, "sensor") => "sensor radius (cells)",
        (true, "margins.certain") => "certainty margin R_c (cells)",
        (true, "margins.uncertain") => "uncertainty margin R_u (cells)",
        (true, "weight") => "cost weight ρ",
        (true, "coordination") => "coordination factor μ",
        (true, "strategy") => "strategy",
        _ => return text,
    };
    match team {
        Some(t) => format!("{t}' {words}"),
        None => words.to_string(),
    }
}

/// The numeric value of a sweep value, if it has one.
fn numeric(v: &crate::model::Value) -> Option<f64> {
    match v {
        crate::model::Value::Number(x) | crate::model::Value::Percent(x) => Some(*x),
        _ => None,
    }
}

fn summary_of(outcomes: &[RunOutcome], m: Measure) -> Summary {
    Summary::of(
        &outcomes
            .iter()
            .map(|o| measure_of(o, m))
            .collect::<Vec<_>>(),
    )
    .expect("finite measures")
}

fn band(x: f64, s: &Summary) -> Option<Band> {
    s.mean.map(|_| Band::from_summary(x, s))
}

/// The plots of one measure: a line chart with interval bands for one varied parameter (one
/// line per value of the others when a second one is not numeric), a heat map with contours
/// for two numeric ones, bars and boxes for variants.
fn charts(plan: &Plan, outcomes: &[Vec<RunOutcome>], m: Measure) -> Vec<(String, Chart)> {
    let file = m.name();
    let name = measure_words(m);
    let y_label = measure_label(m).to_string();
    let title_of = |what: &str| format!("{} — {what}", plan.base.name);
    match plan.kind {
        Kind::Variants => {
            let run = |p: &&Point| p.scenario.is_ok();
            let bars = plan
                .points
                .iter()
                .filter(run)
                .map(|p| Bar::from_summary(p.label.clone(), &summary_of(&outcomes[p.index], m)))
                .collect();
            let boxes = plan
                .points
                .iter()
                .filter(run)
                .filter_map(|p| {
                    let values: Vec<f64> = outcomes[p.index]
                        .iter()
                        .filter_map(|o| measure_of(o, m))
                        .collect();
                    BoxStats::from_values(&p.label, &values)
                })
                .collect();
            vec![
                (
                    format!("plots/{file}.svg"),
                    Chart::Bar(BarChart {
                        title: title_of(&format!("mean {name} with 95% interval per variant")),
                        x_label: "variant".into(),
                        y_label: y_label.clone(),
                        bars,
                    }),
                ),
                (
                    format!("plots/{file}-box.svg"),
                    Chart::Box(BoxChart {
                        title: title_of(&format!("{name} over runs per variant")),
                        x_label: "variant".into(),
                        y_label,
                        boxes,
                    }),
                ),
            ]
        }
        Kind::Sweep => {
            let varies = &plan.experiment.varies;
            let all_numeric = |k: usize| varies[k].values.iter().all(|v| numeric(v).is_some());
            if varies.len() == 2 && all_numeric(0) && all_numeric(1) {
                let xs: Vec<f64> = varies[1].values.iter().filter_map(numeric).collect();
                let ys: Vec<f64> = varies[0].values.iter().filter_map(numeric).collect();
                let mut values = vec![vec![None; xs.len()]; ys.len()];
                for p in &plan.points {
                    if p.scenario.is_ok() {
                        let (iy, ix) = (p.index / xs.len(), p.index % xs.len());
                        values[iy][ix] = summary_of(&outcomes[p.index], m).mean;
                    }
                }
                let chart = HeatMap::new(
                    title_of(&format!("mean {name}")),
                    param_label(&varies[1].path),
                    param_label(&varies[0].path),
                    y_label,
                    xs,
                    ys,
                    values,
                );
                return vec![(format!("plots/{file}.svg"), Chart::Heat(chart))];
            }
            // The x axis is the last numeric `vary` line (else the last line, as categories);
            // every combination of the other lines is one series.
            let x_line = (0..varies.len())
                .rev()
                .find(|&k| all_numeric(k))
                .unwrap_or(varies.len() - 1);
            let numeric_x = all_numeric(x_line);
            let mut series: BTreeMap<Vec<usize>, Series> = BTreeMap::new();
            let mut order: Vec<Vec<usize>> = Vec::new();
            for p in &plan.points {
                let idx = point_indices(plan, p.index);
                let key: Vec<usize> = idx
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| *k != x_line)
                    .map(|(_, i)| *i)
                    .collect();
                let label = if varies.len() == 1 {
                    name.to_string()
                } else {
                    varies
                        .iter()
                        .enumerate()
                        .filter(|(k, _)| *k != x_line)
                        .map(|(k, v)| format!("{} = {}", v.path, v.values[idx[k]]))
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                let entry = series.entry(key.clone()).or_insert_with(|| {
                    order.push(key.clone());
                    Series {
                        name: label,
                        points: Vec::new(),
                    }
                });
                if p.scenario.is_ok() {
                    let xi = idx[x_line];
                    let x = if numeric_x {
                        numeric(&varies[x_line].values[xi]).expect("numeric")
                    } else {
                        xi as f64
                    };
                    if let Some(b) = band(x, &summary_of(&outcomes[p.index], m)) {
                        entry.points.push(b);
                    }
                }
            }
            let series: Vec<Series> = order
                .into_iter()
                .map(|k| series.remove(&k).expect("a series"))
                .collect();
            if !numeric_x && series.len() == 1 {
                let bars = series[0]
                    .points
                    .iter()
                    .map(|b| Bar {
                        label: varies[x_line].values[b.x as usize].to_string(),
                        mean: b.mean,
                        lo: b.lo,
                        hi: b.hi,
                    })
                    .collect();
                return vec![(
                    format!("plots/{file}.svg"),
                    Chart::Bar(BarChart {
                        title: title_of(&format!("mean {name} with 95% interval")),
                        x_label: param_label(&varies[x_line].path),
                        y_label,
                        bars,
                    }),
                )];
            }
            vec![(
                format!("plots/{file}.svg"),
                Chart::Line(LineChart {
                    title: title_of(&format!("mean {name} with 95% interval")),
                    x_label: param_label(&varies[x_line].path),
                    y_label,
                    series,
                    fit: None,
                }),
            )]
        }
    }
}

/// The value index of each `vary` line at point `k` (the last line varying fastest).
fn point_indices(plan: &Plan, mut k: usize) -> Vec<usize> {
    let varies = &plan.experiment.varies;
    let mut idx = vec![0; varies.len()];
    for (slot, v) in idx.iter_mut().zip(varies).rev() {
        let n = v.values.len().max(1);
        *slot = k % n;
        k /= n;
    }
    idx
}

/// Each agent's η over the runs of one variant, one chart per team: the fairness picture
/// (the paper's Figure 5).
fn agents_charts(
    plan: &Plan,
    scenario: &crate::model::Scenario,
    label: &str,
    outcomes: &[RunOutcome],
) -> Vec<(&'static str, BoxChart)> {
    let mut charts = Vec::new();
    let mut first = 0usize;
    for team in scenario.teams() {
        let boxes = (0..team.count as usize)
            .filter_map(|k| {
                let values: Vec<f64> = outcomes
                    .iter()
                    .filter_map(|o| o.agents[first + k].eta)
                    .collect();
                BoxStats::from_values(format!("{} {k}", team.role.name()), &values)
            })
            .collect();
        first += team.count as usize;
        charts.push((
            team.role.name(),
            BoxChart {
                title: format!(
                    "{} — η of each of the {} over the runs (variant \"{label}\")",
                    plan.base.name,
                    team.role.name()
                ),
                x_label: "agent".into(),
                y_label: "η (tasks per unit of distance)".into(),
                boxes,
            },
        ));
    }
    charts
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Role;
    use crate::world::AgentOutcome;

    /// A plan of four variants: "b low" and "b high" set the same parameter (a family),
    /// "other" sets another one, "eg" none.
    fn family_plan() -> Plan {
        let src = r#"scenario "s" { map { size 10 x 10 } hunters { count 1 } gatherers { count 1 } }
            experiment { runs 4
              variant "eg" { }
              variant "b low" { gatherers.coordination = 0.1 }
              variant "b high" { gatherers.coordination = 0.9 }
              variant "other" { hunters.strategy = nearest }
              test paired "eg" > "b low"
              test paired "eg" < "b high"
              test paired "other" > "eg" }"#;
        let checked = crate::lang::check_source(
            crate::diagnostic::SourceFile::new("t.hgs", src),
            std::path::Path::new("."),
        );
        Plan::new(&checked.scenario.expect("valid"), None).unwrap()
    }

    fn row(point: usize, run: u32, eta: f64) -> (Unit, Row) {
        let agent = |id: u32, team| AgentOutcome {
            id,
            team,
            index: 0,
            distance: 10.0,
            tasks: 1,
            hunted: 1,
            eta: Some(0.1),
            idle: 0.0,
            decisions: None,
        };
        let outcome = RunOutcome {
            run,
            seed: run as u64,
            eta_total: Some(eta),
            cost_total: 10.0,
            tasks_gathered: 1,
            tasks_detected: 1,
            area_explored: 0.5,
            area_series: vec![0.0, 0.5],
            gather_delay: None,
            idle_time: 0.0,
            events: 10,
            end_time: 100.0,
            agents: vec![agent(0, Role::Hunters), agent(1, Role::Gatherers)],
        };
        (
            Unit { point, run },
            Row {
                point,
                run,
                outcome,
            },
        )
    }

    #[test]
    fn a_test_is_repeated_against_the_toughest_variant_of_its_baselines_family() {
        let plan = family_plan();
        let etas: [[f64; 4]; 4] = [
            [5.0, 6.0, 7.0, 8.5],  // eg
            [1.0, 2.0, 3.0, 4.0],  // b low
            [3.0, 4.5, 5.0, 6.5],  // b high: the family's highest mean
            [9.0, 9.5, 9.0, 10.0], // other
        ];
        let rows: BTreeMap<Unit, Row> = (0..4)
            .flat_map(|p| (0..4).map(move |r| row(p, r as u32, etas[p][r])))
            .collect();
        let results = Results::new(&plan, &rows).unwrap();
        let tests = &results.summary.tests;

        // `>`: the toughest baseline is the family's highest mean, "b high", not the "b low"
        // written; the repeated test is exactly the paired test against it.
        let best = tests[0].against_best.as_ref().expect("a family of two");
        assert_eq!((best.b.as_str(), best.family), ("b high", 2));
        let by_hand = stats::paired_t_test(
            &etas[0].map(Some),
            &etas[2].map(Some),
            Alternative::Greater,
            TestMargin::Absolute(0.0),
            0.05,
        )
        .unwrap();
        let got = best.result.as_ref().unwrap();
        assert_eq!((got.t, got.mean_b), (by_hand.t, by_hand.mean_b));
        assert_ne!(got.t, tests[0].result.as_ref().unwrap().t);

        // `<`: the toughest is the lowest mean, "b low"; the baseline "b high" is not it.
        let best = tests[1].against_best.as_ref().unwrap();
        assert_eq!(best.b, "b low");

        // "eg"'s family, "other" excepted, is "eg" alone: no repeat.
        assert!(tests[2].against_best.is_none());

        let lines = results.verdicts();
        assert_eq!(lines.len(), 5, "{lines:#?}");
        assert!(lines[1].starts_with(
            "  against the best of the 2 variants that set what \"b low\" sets (the best is \"b high\"): "
        ), "{}", lines[1]);
        assert!(lines[1].ends_with(&best_verdict(&results, 0)));
        // The summary keeps the field only where there is a family.
        let json = results.summary_json();
        assert_eq!(json.matches("\"against_best\"").count(), 2);
    }

    fn best_verdict(r: &Results, test: usize) -> String {
        r.summary.tests[test]
            .against_best
            .as_ref()
            .unwrap()
            .verdict
            .clone()
    }

    #[test]
    fn the_baseline_that_is_its_familys_best_is_named_as_such() {
        let plan = family_plan();
        let rows: BTreeMap<Unit, Row> = (0..4)
            .flat_map(|p| {
                (0..4u32).map(move |r| {
                    row(
                        p,
                        r,
                        [4.0, 3.0, 1.0, 2.0][p] + r as f64 * 0.5 + (p as u32 * r) as f64 * 0.1,
                    )
                })
            })
            .collect();
        let results = Results::new(&plan, &rows).unwrap();
        let best = results.summary.tests[0].against_best.as_ref().unwrap();
        assert_eq!(best.b, "b low");
        assert_eq!(best.verdict, results.summary.tests[0].verdict);
        assert!(results.verdicts()[1].contains("(\"b low\" is itself the best)"));
    }
}
