//! Lowering of the `experiment { … }` block (LANGUAGE L2.5): its own settings, `vary` lines
//! and sweep ranges, variants, paired tests and plots.

use super::{Lowerer, Scope, Seen};
use crate::diagnostic::Diagnostic;
use crate::lang::ast::*;
use crate::model::param::{closest, format_number};
use crate::model::settings::Block;
use crate::model::{
    self, set, Alternative, Experiment, Measure, ParamPath, PlotSpec, Subject, TestMargin,
    TestSpec, Value, Variant, Vary,
};

impl Lowerer<'_> {
    pub(super) fn experiment(&mut self, b: &ExperimentBlock) {
        // An experiment replaces a base's as a whole (docs/language.md, "Sharing a base"):
        // none of the base's experiment may still be pointed at.
        self.s.origins.spans.retain(|k, _| {
            !matches!(
                k,
                Subject::Experiment
                    | Subject::Vary(_)
                    | Subject::Variant(_)
                    | Subject::Test(_)
                    | Subject::Plot(_)
                    | Subject::VaryValue(..)
                    | Subject::VariantSet(..)
            )
        });
        self.origin(Subject::Experiment, b.frame.keyword.span);
        if let Some(name) = &b.name {
            let span = match name {
                BlockName::Str(n) => n.span,
                BlockName::Bad(s) => *s,
            };
            let d = Diagnostic::error("hgs::structure", "an experiment has no name")
                .at(self.loc(span), "remove this")
                .with_help(
                    "write `experiment {`; the scenario's name names the experiment's results",
                );
            self.error(d);
        }
        let mut exp = Experiment {
            runs: None,
            varies: Vec::new(),
            variants: Vec::new(),
            tests: Vec::new(),
            plots: Vec::new(),
            alpha: model::defaults::ALPHA,
        };
        let mut seen = Seen::new();
        for st in &b.stmts {
            match st {
                ExperimentStmt::Setting(st) => {
                    let Some((name, value, span)) = self.setting(
                        st,
                        "the `experiment` block",
                        Scope::of(Block::Experiment),
                        &mut seen,
                    ) else {
                        continue;
                    };
                    if name == "runs" {
                        // The same check as the scenario's runs.
                        let mut probe = self.s.clone();
                        match set::apply(
                            &mut probe,
                            &ParamPath::Setting(Block::Scenario, "runs"),
                            &value,
                        ) {
                            Ok(()) => exp.runs = Some(probe.runs),
                            Err(d) => {
                                let d = Diagnostic {
                                    message: d.message.replace("`runs`", "the experiment's `runs`"),
                                    ..d
                                }
                                .located(self.loc(span));
                                self.error(d);
                            }
                        }
                    } else {
                        let a = match value {
                            Value::Number(a) | Value::Percent(a) => Some(a),
                            _ => None,
                        };
                        match a {
                            Some(a) if a > 0.0 && a < 1.0 => exp.alpha = a,
                            _ => {
                                let d = Diagnostic::error("hgs::range", format!("`alpha` must be a significance level between 0 and 1, not {value}"))
                                    .at(self.loc(span), "not in (0, 1)")
                                    .with_help("write e.g. `alpha 0.05` (the paper's level) or `alpha 5%`");
                                self.error(d);
                            }
                        }
                    }
                }
                ExperimentStmt::Vary(v) => {
                    let i = exp.varies.len();
                    match self.vary(v, i) {
                        Some(vary) => {
                            self.origin(Subject::Vary(i), v.span);
                            exp.varies.push(vary);
                        }
                        None => self.experiment_broken = true,
                    }
                }
                ExperimentStmt::Variant(v) => {
                    let i = exp.variants.len();
                    match self.variant(v, i) {
                        Some(variant) => exp.variants.push(variant),
                        None => self.experiment_broken = true,
                    }
                }
                ExperimentStmt::Test(t) => {
                    let i = exp.tests.len();
                    match self.test(t) {
                        Some(test) => {
                            self.origin(Subject::Test(i), t.span);
                            exp.tests.push(test);
                        }
                        None => self.experiment_broken = true,
                    }
                }
                ExperimentStmt::Plot { measure, span } => {
                    let i = exp.plots.len();
                    match self.measure(measure) {
                        Some(m) => {
                            self.origin(Subject::Plot(i), *span);
                            exp.plots.push(PlotSpec { measure: m });
                        }
                        None => self.experiment_broken = true,
                    }
                }
                ExperimentStmt::Misplaced(m) => self.misplaced(m, "experiment"),
                ExperimentStmt::Junk(_) => {}
            }
        }
        self.s.experiment = Some(exp);
    }

    fn param_path(&mut self, path: &Spanned<String>) -> Option<ParamPath> {
        match path.node.parse::<ParamPath>() {
            Ok(p) => Some(p),
            Err(e) => {
                let help = match e.did_you_mean() {
                    Some(help) => help,
                    None => "paths are `seed`, `horizon`, `runs`, `tasks.count`, `tasks.respawn`, `knowledge.decay`, `knowledge.distance`, `map.moves` and `TEAM.count|start|speed|sensor|margins|margins.certain|margins.uncertain|weight|coordination|plan|strategy|strategy.SETTING` (docs/language.md, “Parameter paths”)".to_string(),
                };
                let d = Diagnostic::error(
                    "hgs::path",
                    format!("unknown parameter path `{}`", path.node),
                )
                .at(self.loc(path.span), "not a parameter")
                .with_help(help);
                self.error(d);
                None
            }
        }
    }

    fn vary(&mut self, v: &VaryStmt, i: usize) -> Option<Vary> {
        let path = self.param_path(&v.path);
        let values = match &v.over {
            VaryOver::List(items, span) => {
                if items.is_empty() {
                    let d = Diagnostic::error("hgs::sweep", "`vary` over an empty list")
                        .at(self.loc(*span), "no values")
                        .with_help("give the values to try, e.g. `[0, 0.2, 0.4]`");
                    self.error(d);
                    return None;
                }
                let mut out = Vec::with_capacity(items.len());
                for (k, item) in items.iter().enumerate() {
                    let value = self.value(item)?;
                    self.origin(Subject::VaryValue(i, k), item.span);
                    out.push(value);
                }
                out
            }
            VaryOver::Range { from, to, step } => self.sweep_range(from, to, step, i)?,
        };
        Some(Vary {
            path: path?,
            values,
        })
    }

    /// `a .. b step s`: every `a + k·s` up to `b` (inclusive within 1e-9 of a step), rounded
    /// to the decimals written, so that `0 .. 1 step 0.1` gives 0.3 and not 0.30000000000000004.
    fn sweep_range(
        &mut self,
        from: &NumberLit,
        to: &NumberLit,
        step: &NumberLit,
        i: usize,
    ) -> Option<Vec<Value>> {
        let (a, b, s) = (self.finite(from), self.finite(to), self.finite(step));
        let (a, b, s) = (a?, b?, s?);
        let range_span = from.span.join(step.span);
        if s == 0.0 {
            let d = Diagnostic::error(
                "hgs::sweep",
                "a sweep step of zero never reaches the end of the range",
            )
            .at(self.loc(step.span), "zero step")
            .with_help(format!(
                "give a step with the direction from {} to {}, e.g. `step 1`",
                format_number(a),
                format_number(b)
            ));
            self.error(d);
            return None;
        }
        if (b - a) * s < 0.0 {
            let d = Diagnostic::error(
                "hgs::sweep",
                format!(
                    "a step of {} never gets from {} to {}",
                    format_number(s),
                    format_number(a),
                    format_number(b)
                ),
            )
            .at(self.loc(step.span), "wrong sign")
            .with_help(format!(
                "use `step {}` to go from {} to {}",
                format_number(-s),
                format_number(a),
                format_number(b)
            ));
            self.error(d);
            return None;
        }
        let n = ((b - a) / s + 1e-9).floor() + 1.0;
        if !n.is_finite() || n > model::limits::MAX_SWEEP_POINTS as f64 {
            let d = Diagnostic::error(
                "hgs::sweep",
                format!(
                    "this range has more than {} values",
                    model::limits::MAX_SWEEP_POINTS
                ),
            )
            .at(self.loc(range_span), "too many values")
            .with_help("use a larger step");
            self.error(d);
            return None;
        }
        let decimals = match (from.decimals, to.decimals, step.decimals) {
            (Some(x), Some(y), Some(z)) => Some(x.max(y).max(z).min(15) as i32),
            _ => None,
        };
        let values = (0..n as u64)
            .map(|k| {
                let v = a + k as f64 * s;
                let v = match decimals {
                    Some(d) => {
                        let scale = 10f64.powi(d);
                        (v * scale).round() / scale
                    }
                    None => v,
                };
                Value::Number(v)
            })
            .collect::<Vec<_>>();
        for k in 0..values.len() {
            self.origin(Subject::VaryValue(i, k), range_span);
        }
        Some(values)
    }

    fn variant(&mut self, v: &VariantBlock, i: usize) -> Option<Variant> {
        let name = match &v.name {
            Some(BlockName::Str(n)) => {
                self.origin(Subject::Variant(i), v.frame.keyword.span.join(n.span));
                n.node.clone()
            }
            Some(BlockName::Bad(span)) => {
                let d = Diagnostic::error(
                    "hgs::structure",
                    "a variant's name must be a string in double quotes",
                )
                .at(self.loc(*span), "not a string")
                .with_help("write e.g. `variant \"benchmark\" { … }`");
                self.error(d);
                return None;
            }
            None => {
                let d = Diagnostic::error("hgs::structure", "this variant has no name")
                    .at(self.loc(v.frame.keyword.span), "a name in quotes goes after `variant`")
                    .with_help("write e.g. `variant \"benchmark\" { hunters.strategy = negotiation }`; tests refer to variants by name");
                self.error(d);
                return None;
            }
        };
        let mut sets = Vec::new();
        let mut ok = true;
        for st in &v.sets {
            let VariantStmt::Assign { path, values, .. } = st else {
                continue;
            };
            let p = self.param_path(path);
            let value = self.values(values);
            match (p, value) {
                (Some(p), Some(value)) => {
                    let span = values.first().map_or(path.span, |f| {
                        f.span.join(values.last().expect("non-empty").span)
                    });
                    self.origin(Subject::VariantSet(i, sets.len()), span);
                    sets.push((p, value));
                }
                _ => ok = false,
            }
        }
        ok.then_some(Variant { name, sets })
    }

    fn test(&mut self, t: &TestStmt) -> Option<TestSpec> {
        let alternative = match t.comparison.node.as_str() {
            ">" => Alternative::Greater,
            "<" => Alternative::Less,
            _ => Alternative::TwoSided,
        };
        let margin = match &t.by {
            None => TestMargin::Absolute(0.0),
            Some(v) => {
                let (value, fraction) = match &v.kind {
                    ValueKind::Percent(n) => (self.finite(n)? / 100.0, true),
                    ValueKind::Number(n) => (self.finite(n)?, false),
                    _ => unreachable!("the grammar gives a number or a percentage"),
                };
                if value < 0.0 {
                    let d = Diagnostic::error("hgs::test", "a test's margin D_0 is negative")
                        .at(self.loc(v.span), "negative")
                        .with_help("D_0 ≥ 0 is the least difference to show; the direction is `>` or `<` (docs/model.md, “Runs, seeds and statistics”)");
                    self.error(d);
                    return None;
                }
                if fraction {
                    TestMargin::FractionOfBaseline(value)
                } else {
                    TestMargin::Absolute(value)
                }
            }
        };
        let measure = match &t.measure {
            None => Measure::EtaTotal,
            Some(m) => self.measure(m)?,
        };
        Some(TestSpec {
            a: t.a.node.clone(),
            b: t.b.node.clone(),
            alternative,
            margin,
            measure,
        })
    }

    fn measure(&mut self, m: &Spanned<String>) -> Option<Measure> {
        if let Some(measure) = Measure::from_name(&m.node) {
            return Some(measure);
        }
        let names = Measure::ALL.map(|m| m.name().to_string());
        let help = match closest(&m.node, names.iter().cloned()) {
            Some(c) => format!("did you mean `{c}`?"),
            None => format!(
                "the measures are {}",
                names
                    .iter()
                    .map(|n| format!("`{n}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        };
        let d = Diagnostic::error("hgs::measure", format!("unknown measure `{}`", m.node))
            .at(self.loc(m.span), "not a measure")
            .with_help(help);
        self.error(d);
        None
    }
}
