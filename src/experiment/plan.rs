//! An experiment's plan (LANGUAGE L2.5, L4.4): its points (sweep points or variants), the
//! scenario each point runs or why it is skipped, and the numbered units of work — one per
//! point and run — that shards divide.
//!
//! Units are numbered `point × runs + run`, points in the order the file defines them (a
//! sweep's last `vary` line varying fastest), so the numbering depends only on the scenario
//! file and the command line, never on threads or timing. Every run `k` of every point uses
//! the seed of run `k` (MODEL M7.1): points differ only in their settings, so their runs are
//! paired by common random numbers.

use crate::diagnostic::Diagnostic;
use crate::model::sweep::describe_point;
use crate::model::{Experiment, Measure, ParamPath, Scenario, Value};

/// What an experiment compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// The cartesian product of `vary` lines.
    Sweep,
    /// Named variants.
    Variants,
}

/// One sweep point or variant.
#[derive(Debug, Clone)]
pub struct Point {
    pub index: usize,
    /// The variant's name, or the point's settings (`a = 1, b = 2`).
    pub label: String,
    /// The settings this point applies to the base scenario, in order.
    pub sets: Vec<(ParamPath, Value)>,
    /// The scenario to run, or why the point is skipped (it breaks a rule, L2.5).
    pub scenario: Result<Scenario, String>,
}

/// An experiment ready to run.
#[derive(Debug, Clone)]
pub struct Plan {
    pub kind: Kind,
    pub experiment: Experiment,
    /// The scenario the points derive from (with the command line's settings).
    pub base: Scenario,
    pub points: Vec<Point>,
    /// Runs per point.
    pub runs: u32,
    /// For each point, how many points before it run (not skipped): a unit's position in
    /// the unit order without walking the units.
    running_before: Vec<u64>,
}

/// A unit of work: one run of one point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Unit {
    pub point: usize,
    pub run: u32,
}

impl Plan {
    /// The plan of `scenario`'s experiment block; `runs` overrides the block's `runs`.
    ///
    /// Errors: the scenario has no experiment block.
    pub fn new(scenario: &Scenario, runs: Option<u32>) -> Result<Plan, String> {
        let Some(experiment) = scenario.experiment.clone() else {
            return Err(format!(
                "scenario \"{}\" has no `experiment {{ … }}` block: add one with `vary` lines or \
                 `variant`s (docs/language.md, “Experiments”), or use `hgsim run` for the scenario alone",
                scenario.name
            ));
        };
        let runs = runs.or(experiment.runs).unwrap_or(scenario.runs);
        let kind = if experiment.variants.is_empty() {
            Kind::Sweep
        } else {
            Kind::Variants
        };
        let settings: Vec<(String, Vec<(ParamPath, Value)>)> = match kind {
            Kind::Variants => experiment
                .variants
                .iter()
                .map(|v| (v.name.clone(), v.sets.clone()))
                .collect(),
            Kind::Sweep => (0..experiment.point_count())
                .map(|k| {
                    let sets = experiment.point(k);
                    (describe_point(&sets), sets)
                })
                .collect(),
        };
        let points = settings
            .into_iter()
            .enumerate()
            .map(|(index, (label, sets))| {
                let scenario = scenario.with_sets(&sets).map_err(|d| reasons(&d));
                Point {
                    index,
                    label,
                    sets,
                    scenario,
                }
            })
            .collect();
        let points: Vec<Point> = points;
        let running_before = points
            .iter()
            .scan(0u64, |before, p| {
                let here = *before;
                *before += p.scenario.is_ok() as u64;
                Some(here)
            })
            .collect();
        Ok(Plan {
            kind,
            experiment,
            base: scenario.clone(),
            points,
            runs,
            running_before,
        })
    }

    /// How many units there are: runs × the points that run.
    pub(crate) fn unit_count(&self) -> u64 {
        let running = self.points.iter().filter(|p| p.scenario.is_ok()).count() as u64;
        running * self.runs as u64
    }

    /// The position of `unit` in [`Plan::units`]' order, if it is a unit of this plan.
    pub fn position(&self, unit: Unit) -> Option<u64> {
        self.contains(unit)
            .then(|| self.running_before[unit.point] * self.runs as u64 + unit.run as u64)
    }

    /// Every unit, in order, made as it is asked for (an experiment of millions of runs
    /// never holds a list of them).
    pub fn units(&self) -> impl Iterator<Item = Unit> + '_ {
        self.points
            .iter()
            .filter(|p| p.scenario.is_ok())
            .flat_map(move |p| {
                (0..self.runs).map(move |run| Unit {
                    point: p.index,
                    run,
                })
            })
    }

    /// The unit's number, `point × runs + run`.
    pub fn number(&self, unit: Unit) -> u64 {
        unit.point as u64 * self.runs as u64 + unit.run as u64
    }

    /// Whether `unit` names a run of a point that runs.
    pub fn contains(&self, unit: Unit) -> bool {
        unit.run < self.runs
            && self
                .points
                .get(unit.point)
                .is_some_and(|p| p.scenario.is_ok())
    }

    /// The measures the experiment plots (η_t when it names none).
    pub fn plotted(&self) -> Vec<Measure> {
        if self.experiment.plots.is_empty() {
            vec![Measure::EtaTotal]
        } else {
            let mut v: Vec<Measure> = Vec::new();
            for p in &self.experiment.plots {
                if !v.contains(&p.measure) {
                    v.push(p.measure);
                }
            }
            v
        }
    }

    pub fn skipped(&self) -> impl Iterator<Item = &Point> {
        self.points.iter().filter(|p| p.scenario.is_err())
    }
}

/// The reasons a point breaks the rules, as one line.
fn reasons(diagnostics: &[Diagnostic]) -> String {
    let errors: Vec<String> = diagnostics
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.message.clone())
        .collect();
    errors.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lang;

    fn plan(src: &str) -> Plan {
        let checked = lang::check_source(
            crate::diagnostic::SourceFile::new("t.hgs", src),
            std::path::Path::new("."),
        );
        let s = checked.scenario.expect("valid");
        Plan::new(&s, None).unwrap()
    }

    #[test]
    fn sweep_points_are_the_product_last_line_fastest_and_rule_breakers_are_skipped() {
        let p = plan(
            r#"scenario "s" { runs 3 map { size 10 x 10 } hunters { count 1 margins 5 .. 20 }
               gatherers { count 1 } }
               experiment { runs 2 vary hunters.margins.certain over [10, 30]
                 vary gatherers.coordination over [0, 1] }"#,
        );
        assert_eq!(p.kind, Kind::Sweep);
        assert_eq!(p.runs, 2, "the block's runs win over the scenario's");
        let labels: Vec<&str> = p.points.iter().map(|q| q.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "hunters.margins.certain = 10, gatherers.coordination = 0",
                "hunters.margins.certain = 10, gatherers.coordination = 1",
                "hunters.margins.certain = 30, gatherers.coordination = 0",
                "hunters.margins.certain = 30, gatherers.coordination = 1",
            ]
        );
        // R_c = 30 > R_u = 20 breaks M4.2: both such points are skipped, with the reason.
        assert!(p.points[2]
            .scenario
            .as_ref()
            .is_err_and(|r| r.contains("30")));
        let units: Vec<(usize, u32)> = p.units().map(|u| (u.point, u.run)).collect();
        assert_eq!(units, [(0, 0), (0, 1), (1, 0), (1, 1)]);
        assert_eq!(p.number(Unit { point: 1, run: 1 }), 3);
        assert_eq!(p.unit_count(), 4);
        for (k, u) in p.units().enumerate() {
            assert_eq!(p.position(u), Some(k as u64));
        }
        assert_eq!(p.position(Unit { point: 2, run: 0 }), None);
        assert!(!p.contains(Unit { point: 2, run: 0 }));
    }

    #[test]
    fn variants_keep_their_order_and_names() {
        let p = plan(
            r#"scenario "s" { map { size 10 x 10 } hunters { count 1 } gatherers { count 1 } }
               experiment { runs 4 variant "b" { gatherers.coordination = 0 } variant "a" { } }"#,
        );
        assert_eq!(p.kind, Kind::Variants);
        assert_eq!(p.points[0].label, "b");
        assert_eq!(p.points[1].label, "a");
        assert_eq!(p.units().count(), 8);
        assert_eq!(
            p.points[0]
                .scenario
                .as_ref()
                .unwrap()
                .gatherers
                .as_ref()
                .unwrap()
                .coordination,
            0.0
        );
    }
}
