//! Variants and sweep points (LANGUAGE L2.5): scenarios derived from a base scenario by a list
//! of settings, and the checks of an experiment block.
//!
//! [`Scenario::with_sets`] is what the experiment layer calls for every variant and point: it
//! applies the settings in order with the same per-setting checks as the file
//! ([`super::set::apply`]), rebuilds the grid when the map depends on them (a `scatter` with a
//! new seed, new fixed starts or a new `map.density`), and re-runs the cross-setting checks
//! ([`super::validate::check`]). A sweep point that breaks a rule is skipped, with the reason:
//! [`check_experiment`] reports such points as warnings.

use std::sync::Arc;

use crate::diagnostic::{Diagnostic, Location};

use super::grid::Grid;
use super::limits::{MAX_CHECK_WORK, MAX_RUN_UNITS, MAX_SWEEP_POINTS, MAX_VARIANTS};
use super::param::TeamParam;
use super::set;
use super::settings::Block;
use super::validate::{self, locate, GridFacts};
use super::{Experiment, MapOp, ParamPath, Role, Scenario, Subject, Value};

/// One setting to apply, with where it was written (if anywhere) for diagnostics.
pub(crate) type SetAt = (ParamPath, Value, Option<Location>);

/// The outcome of applying settings: which of them applied, and every problem.
struct Applied {
    scenario: Scenario,
    set_ok: Vec<bool>,
    diagnostics: Vec<Diagnostic>,
}

/// Remembers the facts of the last grid, so that many points on one map count its cells once.
#[derive(Default)]
struct FactsCache(Option<(Arc<Grid>, GridFacts)>);

impl FactsCache {
    fn get(&mut self, grid: &Arc<Grid>) -> GridFacts {
        match &self.0 {
            Some((g, f)) if Arc::ptr_eq(g, grid) => *f,
            _ => {
                let f = GridFacts::of(grid);
                self.0 = Some((Arc::clone(grid), f));
                f
            }
        }
    }
}

impl Scenario {
    /// This scenario with `sets` applied in order, checked as a whole: the variants and sweep
    /// points of an experiment, and `hgsim run --set`. The grid is rebuilt when the map
    /// depends on a changed setting. Errors carry no location unless the base scenario's
    /// origins give one; use [`Scenario::with_sets_at`] to point them at the settings' text.
    pub fn with_sets(&self, sets: &[(ParamPath, Value)]) -> Result<Scenario, Vec<Diagnostic>> {
        let sets: Vec<SetAt> = sets
            .iter()
            .map(|(p, v)| (p.clone(), v.clone(), None))
            .collect();
        self.with_sets_at(&sets)
    }

    /// [`Scenario::with_sets`] with a location per setting: problems with a setting point at
    /// it, and later checks that concern it (e.g. `R_c > R_u`) point there too.
    pub fn with_sets_at(&self, sets: &[SetAt]) -> Result<Scenario, Vec<Diagnostic>> {
        let applied = apply_sets(self, sets, &mut FactsCache::default());
        if applied.diagnostics.iter().any(Diagnostic::is_error) {
            Err(applied.diagnostics)
        } else {
            Ok(applied.scenario)
        }
    }
}

fn apply_sets(base: &Scenario, sets: &[SetAt], cache: &mut FactsCache) -> Applied {
    let mut s = base.clone();
    let mut diagnostics = Vec::new();
    let mut set_ok = Vec::with_capacity(sets.len());
    let mut rebuild = false;
    let has_scatter = s
        .map
        .ops
        .iter()
        .any(|op| matches!(op, MapOp::Scatter { .. }));
    for (path, value, location) in sets {
        let before = s.team_strategy_names();
        match set::apply(&mut s, path, value) {
            Ok(()) => {
                set_ok.push(true);
                if let Some(l) = location {
                    record_origin(&mut s, path, value, l);
                }
                if let ParamPath::Team(role, param) = path {
                    share_after(&mut s, *role, param, &before);
                }
                rebuild |= has_scatter
                    && matches!(
                        path,
                        ParamPath::Setting(Block::Scenario, "seed")
                            | ParamPath::Setting(Block::Map, "density")
                            | ParamPath::Team(_, TeamParam::Setting("start"))
                    );
            }
            Err(d) => {
                set_ok.push(false);
                let at = location
                    .clone()
                    .or_else(|| s.origins.of_param(path).cloned());
                diagnostics.push(d.or_located(at));
            }
        }
    }
    if diagnostics.is_empty() {
        let mut map_ok = true;
        if rebuild {
            let built = validate::rebuild_grid(&mut s);
            map_ok = !built.iter().any(Diagnostic::is_error);
            diagnostics.extend(built.into_iter().filter(Diagnostic::is_error));
        }
        let facts = map_ok.then(|| cache.get(&s.grid));
        diagnostics.extend(validate::check(&s, facts.as_ref()));
    }
    Applied {
        scenario: s,
        set_ok,
        diagnostics,
    }
}

impl Scenario {
    fn team_strategy_names(&self) -> [Option<&'static str>; 3] {
        Role::ALL.map(|r| self.team(r).map(|t| t.strategy.name()))
    }
}

/// Keeps the shared strategy settings (rows marked `shared`, MODEL M8.6) equal after a
/// change: a shared setting set on one team applies to every team with its strategy; a team
/// that starts to use a strategy another team already uses takes that team's.
fn share_after(
    s: &mut Scenario,
    role: Role,
    param: &TeamParam,
    before: &[Option<&'static str>; 3],
) {
    let now = s.team(role).map(|t| t.strategy.name());
    match param {
        TeamParam::StrategySetting(name) if now.is_some_and(|st| set::is_shared(st, name)) => {
            set::share(s, role, Some(name));
        }
        TeamParam::Setting("strategy") => {
            let idx = Role::ALL.iter().position(|r| *r == role).expect("a role");
            if now != before[idx] {
                let other = Role::ALL
                    .into_iter()
                    .find(|r| *r != role && s.team(*r).map(|t| t.strategy.name()) == now);
                if let Some(other) = other {
                    set::share(s, other, None);
                }
            }
        }
        _ => {}
    }
}

/// Points the origins of a setting at where it was (re)written.
fn record_origin(s: &mut Scenario, path: &ParamPath, value: &Value, location: &Location) {
    s.origins
        .set(Subject::Param(path.clone()), location.clone());
    let cells = |value: &Value| match value {
        Value::List(items) => items.len(),
        _ => 1,
    };
    if let ParamPath::Team(role, TeamParam::Setting("start")) = path {
        s.origins
            .spans
            .retain(|k, _| !matches!(k, Subject::StartCell(r, _) if r == role));
        for k in 0..cells(value) {
            s.origins
                .set(Subject::StartCell(*role, k), location.clone());
        }
    }
    if *path == ParamPath::Setting(Block::Tasks, "place") {
        s.origins
            .spans
            .retain(|k, _| !matches!(k, Subject::TaskCell(_)));
        for k in 0..cells(value) {
            s.origins.set(Subject::TaskCell(k), location.clone());
        }
    }
}

impl Experiment {
    /// The number of sweep points: the product of the `vary` lines' lengths (0 without any),
    /// saturating.
    pub fn point_count(&self) -> u64 {
        if self.varies.is_empty() {
            return 0;
        }
        self.varies
            .iter()
            .fold(1u64, |n, v| n.saturating_mul(v.values.len() as u64))
    }

    /// The settings of sweep point `k` (0-based, `k < point_count()`): one value per `vary`
    /// line, the last line varying fastest.
    pub fn point(&self, k: u64) -> Vec<(ParamPath, Value)> {
        self.point_indices(k)
            .into_iter()
            .zip(&self.varies)
            .map(|(i, v)| (v.path.clone(), v.values[i].clone()))
            .collect()
    }

    fn point_indices(&self, mut k: u64) -> Vec<usize> {
        let mut idx = vec![0; self.varies.len()];
        for (slot, v) in idx.iter_mut().zip(&self.varies).rev() {
            let n = v.values.len().max(1) as u64;
            *slot = (k % n) as usize;
            k /= n;
        }
        idx
    }
}

/// The estimated work of rebuilding `s`'s map for one sweep point, in cell writes: 0 when
/// no point rebuilds it (the map depends on the seed, the fixed starts and the density only
/// through `scatter`), else the grid's cells (twice with a density, which counts them) plus
/// every scatter block at its largest.
pub(crate) fn rebuild_work(s: &Scenario, exp: &Experiment) -> u64 {
    let scatter: u64 = s
        .map
        .ops
        .iter()
        .map(|op| match op {
            MapOp::Scatter { count, max, .. } => {
                (*count as u64).saturating_mul(*max as u64 * *max as u64)
            }
            _ => 0,
        })
        .fold(0, u64::saturating_add);
    let has_scatter = s
        .map
        .ops
        .iter()
        .any(|op| matches!(op, MapOp::Scatter { .. }));
    let rebuilds = exp.varies.iter().any(|v| {
        matches!(
            v.path,
            ParamPath::Setting(Block::Scenario, "seed")
                | ParamPath::Setting(Block::Map, "density")
                | ParamPath::Team(_, TeamParam::Setting("start"))
        )
    });
    if has_scatter && rebuilds {
        let density = s.map.density.is_some()
            || exp
                .varies
                .iter()
                .any(|v| v.path == ParamPath::Setting(Block::Map, "density"));
        let counted = if density { s.grid.len() as u64 } else { 0 };
        (s.grid.len() as u64 + counted).saturating_add(scatter)
    } else {
        0
    }
}

/// How many sweep points of `s`'s experiment break a rule and will be skipped (0 without a
/// sweep, or when the sweep is beyond [`MAX_SWEEP_POINTS`] or `check`'s work budget).
pub fn skipped_points(s: &Scenario) -> u64 {
    skipped_point_list(s).len() as u64
}

/// The sweep points of `s`'s experiment that break a rule, each described (`a = 1, b = 2`)
/// with the reason (empty without a sweep, or beyond [`MAX_SWEEP_POINTS`] or `check`'s work
/// budget).
pub(crate) fn skipped_point_list(s: &Scenario) -> Vec<(String, String)> {
    let Some(exp) = &s.experiment else {
        return Vec::new();
    };
    let count = exp.point_count();
    if exp.varies.is_empty()
        || count > MAX_SWEEP_POINTS
        || count.saturating_mul(rebuild_work(s, exp)) > MAX_CHECK_WORK
    {
        return Vec::new();
    }
    let mut cache = FactsCache::default();
    (0..count)
        .filter_map(|k| {
            let point = exp.point(k);
            let sets: Vec<SetAt> = point.iter().cloned().map(|(p, v)| (p, v, None)).collect();
            apply_sets(s, &sets, &mut cache)
                .diagnostics
                .into_iter()
                .find(Diagnostic::is_error)
                .map(|d| (describe_point(&point), d.message))
        })
        .collect()
}

/// A variant name as a file-name part: lowercase ASCII letters and digits, other runs of
/// characters as one `-` (`"Walk fast!"` → `walk-fast`; `variant` when nothing is left).
fn slug(label: &str) -> String {
    let mut out = String::new();
    for c in label.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    let out = out.trim_matches('-').to_string();
    if out.is_empty() {
        "variant".into()
    } else {
        out
    }
}

/// The file-name stems of variants' plots, one per name, all different: a name's slug, or
/// for a name whose slug an earlier variant already has (`"a b"` after `"a-b"`), the slug
/// and `_N` with N its 1-based place (slugs never hold `_`, so this cannot clash).
pub(crate) fn variant_file_stems(names: &[&str]) -> Vec<String> {
    let slugs: Vec<String> = names.iter().map(|n| slug(n)).collect();
    slugs
        .iter()
        .enumerate()
        .map(|(i, s)| {
            if slugs[..i].contains(s) {
                format!("{s}_{}", i + 1)
            } else {
                s.clone()
            }
        })
        .collect()
}

/// Describes a point for messages: `a = 1, b = 2`.
pub(crate) fn describe_point(sets: &[(ParamPath, Value)]) -> String {
    sets.iter()
        .map(|(p, v)| format!("{p} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Checks the experiment block of `s` (LANGUAGE L2.5, L3.2): both
/// [`check_experiment_structure`] and [`check_experiment_points`].
pub fn check_experiment(s: &Scenario) -> Vec<Diagnostic> {
    let mut out = check_experiment_structure(s);
    out.extend(check_experiment_points(s));
    out
}

/// The experiment's shape: it varies parameters or names variants (not both, not neither),
/// its variants have distinct names, and its tests name two different defined variants.
pub(crate) fn check_experiment_structure(s: &Scenario) -> Vec<Diagnostic> {
    let Some(exp) = &s.experiment else {
        return Vec::new();
    };
    let o = &s.origins;
    let mut out = Vec::new();
    if !exp.varies.is_empty() && !exp.variants.is_empty() {
        let mut d = Diagnostic::error(
            "hgs::experiment",
            "an experiment either varies parameters or names variants, not both",
        )
        .or_located(locate(o, &[Subject::Vary(0)]))
        .with_label("a sweep")
        .with_help(
            "split it: one file sweeps with `vary`, another compares `variant`s (docs/language.md, “Experiments”)",
        );
        if let Some(l) = o.get(&Subject::Variant(0)) {
            d = d.with_related(l.clone(), "a variant");
        }
        out.push(d);
    }
    if exp.varies.is_empty() && exp.variants.is_empty() {
        out.push(
            Diagnostic::error(
                "hgs::experiment",
                "this experiment has nothing to vary and no variants",
            )
            .or_located(locate(o, &[Subject::Experiment]))
            .with_label("an empty experiment")
            .with_help(
                "add `vary PATH over …` lines, or `variant \"name\" { … }` blocks to compare",
            ),
        );
    }
    // Runs × points within what one command may do (issue 12).
    let points = if exp.variants.is_empty() {
        exp.point_count()
    } else {
        exp.variants.len() as u64
    };
    let runs = exp.runs.unwrap_or(s.runs) as u64;
    // (Too many points or variants are an error of their own, below.)
    let countable = points <= MAX_SWEEP_POINTS && exp.variants.len() <= MAX_VARIANTS;
    if countable && points.saturating_mul(runs) > MAX_RUN_UNITS {
        out.push(
            Diagnostic::error(
                "hgs::runs",
                format!(
                    "this experiment does {runs} runs of each of {points} {}: {} runs, more than the {MAX_RUN_UNITS} one experiment may do",
                    if exp.variants.is_empty() { "points" } else { "variants" },
                    points.saturating_mul(runs)
                ),
            )
            .or_located(locate(o, &[Subject::Experiment]))
            .with_label("runs × points")
            .with_help("use fewer runs or points, or split the experiment into several files (see the limits in docs/language.md)"),
        );
    }
    // Variants: not too many, with distinct names.
    if exp.variants.len() > MAX_VARIANTS {
        out.push(
            Diagnostic::error(
                "hgs::experiment",
                format!(
                    "this experiment has {} variants, more than {MAX_VARIANTS}",
                    exp.variants.len()
                ),
            )
            .or_located(locate(o, &[Subject::Variant(0), Subject::Experiment]))
            .with_label("too many variants")
            .with_help("split the experiment"),
        );
        return out;
    }
    for (i, v) in exp.variants.iter().enumerate() {
        if let Some(j) = exp.variants[..i].iter().position(|w| w.name == v.name) {
            let mut d = Diagnostic::error(
                "hgs::experiment",
                format!("two variants are named \"{}\"", v.name),
            )
            .or_located(locate(o, &[Subject::Variant(i)]))
            .with_label("named again here")
            .with_help("give every variant its own name");
            if let Some(l) = o.get(&Subject::Variant(j)) {
                d = d.with_related(l.clone(), "first named here");
            }
            out.push(d);
        }
    }
    // Names that differ but read the same as file names (issue 12: their plots once
    // overwrote each other and failed the experiment at its very end).
    let slugs: Vec<String> = exp.variants.iter().map(|v| slug(&v.name)).collect();
    let names: Vec<&str> = exp.variants.iter().map(|v| v.name.as_str()).collect();
    let stems = variant_file_stems(&names);
    for (i, v) in exp.variants.iter().enumerate() {
        let Some(j) = (0..i).find(|&j| slugs[j] == slugs[i]) else {
            continue;
        };
        if exp.variants[j].name == v.name {
            continue; // A repeated name, reported above.
        }
        let mut d = Diagnostic::warning(
            "hgs::variant-files",
            format!(
                "the variants \"{}\" and \"{}\" have the same file name, `{}`",
                exp.variants[j].name, v.name, slugs[i]
            ),
        )
        .or_located(locate(o, &[Subject::Variant(i)]))
        .with_label("this one's plots are named with `_N`")
        .with_help(format!(
            "its plots are plots/agents-{}-TEAM.svg instead; rename it to choose the name",
            stems[i]
        ));
        if let Some(l) = o.get(&Subject::Variant(j)) {
            d = d.with_related(l.clone(), "the first of that file name");
        }
        out.push(d);
    }
    for (i, t) in exp.tests.iter().enumerate() {
        for name in [&t.a, &t.b] {
            if !exp.variants.iter().any(|v| &v.name == name) {
                let known: Vec<String> = exp.variants.iter().map(|v| v.name.clone()).collect();
                let help = match super::param::closest(name, known.iter().cloned()) {
                    Some(c) => format!("did you mean \"{c}\"? A test compares two variants of this experiment"),
                    None if known.is_empty() => "define it with `variant \"name\" { PATH = VALUE … }` (an empty `{ }` is the scenario as written)".to_string(),
                    None => format!("the variants are {}", known.iter().map(|k| format!("\"{k}\"")).collect::<Vec<_>>().join(", ")),
                };
                out.push(
                    Diagnostic::error("hgs::test", format!("the test names the variant \"{name}\", which this experiment does not define"))
                        .or_located(locate(o, &[Subject::Test(i)]))
                        .with_label("no such variant")
                        .with_help(help),
                );
            }
        }
        if t.a == t.b {
            out.push(
                Diagnostic::error(
                    "hgs::test",
                    format!("the test compares the variant \"{}\" with itself", t.a),
                )
                .or_located(locate(o, &[Subject::Test(i)]))
                .with_label("the same variant twice")
                .with_help("a paired test compares two different variants"),
            );
        }
    }
    out
}

/// Each variant checked as a whole (an error if it breaks a rule), each `vary` value valid in
/// some point (an error if not), and a warning for each sweep point that breaks a rule (the
/// point is skipped when the experiment runs). Meant for a base scenario that checks.
pub(crate) fn check_experiment_points(s: &Scenario) -> Vec<Diagnostic> {
    let Some(exp) = &s.experiment else {
        return Vec::new();
    };
    let o = &s.origins;
    let mut out = Vec::new();
    if exp.variants.len() <= MAX_VARIANTS {
        for (i, v) in exp.variants.iter().enumerate() {
            let sets: Vec<SetAt> = v
                .sets
                .iter()
                .enumerate()
                .map(|(k, (p, val))| {
                    (
                        p.clone(),
                        val.clone(),
                        o.get(&Subject::VariantSet(i, k)).cloned(),
                    )
                })
                .collect();
            if let Err(diags) = s.with_sets_at(&sets) {
                for d in diags {
                    let message = format!("in variant \"{}\": {}", v.name, d.message);
                    out.push(Diagnostic { message, ..d });
                }
            }
        }
    }
    out.extend(check_sweep(s, exp));
    out
}

fn check_sweep(s: &Scenario, exp: &Experiment) -> Vec<Diagnostic> {
    let o = &s.origins;
    let mut out = Vec::new();
    if exp.varies.is_empty() || exp.varies.iter().any(|v| v.values.is_empty()) {
        return out;
    }
    let count = exp.point_count();
    if count > MAX_SWEEP_POINTS {
        out.push(
            Diagnostic::error(
                "hgs::sweep",
                format!("this sweep has {count} points, more than {MAX_SWEEP_POINTS}"),
            )
            .or_located(locate(o, &[Subject::Vary(0), Subject::Experiment]))
            .with_label("the product of these `vary` lines")
            .with_help("use fewer values or a larger step, or split the sweep into several files"),
        );
        return out;
    }
    let per_point = rebuild_work(s, exp);
    if count.saturating_mul(per_point) > MAX_CHECK_WORK {
        out.push(
            Diagnostic::error(
                "hgs::check-work",
                format!(
                    "checking this sweep rebuilds the map for each of its {count} points (about \
                     {per_point} cell writes each, as `scatter` depends on the varied setting): \
                     more than the {MAX_CHECK_WORK} `check` spends on a sweep"
                ),
            )
            .or_located(locate(o, &[Subject::Vary(0), Subject::Experiment]))
            .with_label("every point of this sweep rebuilds the map")
            .with_help("use fewer points, a smaller map or fewer `scatter` blocks, or a map `file` (which does not depend on the seed); see the limits in docs/language.md"),
        );
        return out;
    }
    let mut cache = FactsCache::default();
    let mut value_ok: Vec<Vec<bool>> = exp
        .varies
        .iter()
        .map(|v| vec![false; v.values.len()])
        .collect();
    let mut first_error: Vec<Vec<Option<Diagnostic>>> = exp
        .varies
        .iter()
        .map(|v| vec![None; v.values.len()])
        .collect();
    let mut skipped: Vec<(u64, Diagnostic)> = Vec::new();
    // Whether some point with this value of this `vary` line runs.
    let mut value_runs: Vec<Vec<bool>> = exp
        .varies
        .iter()
        .map(|v| vec![false; v.values.len()])
        .collect();
    for k in 0..count {
        let idx = exp.point_indices(k);
        let sets: Vec<SetAt> = idx
            .iter()
            .zip(&exp.varies)
            .enumerate()
            .map(|(i, (&j, v))| {
                (
                    v.path.clone(),
                    v.values[j].clone(),
                    o.get(&Subject::VaryValue(i, j)).cloned(),
                )
            })
            .collect();
        let applied = apply_sets(s, &sets, &mut cache);
        for (i, ok) in applied.set_ok.iter().enumerate() {
            if *ok {
                value_ok[i][idx[i]] = true;
            }
        }
        if let Some(d) = applied.diagnostics.into_iter().find(Diagnostic::is_error) {
            // Remember a per-setting failure for the value it belongs to.
            if let Some(i) = applied.set_ok.iter().position(|ok| !ok) {
                first_error[i][idx[i]].get_or_insert(d.clone());
            }
            skipped.push((k, d));
        } else {
            for (i, &j) in idx.iter().enumerate() {
                value_runs[i][j] = true;
            }
        }
    }
    // A value that fails on its own in every point is a mistake in the file: an error.
    let mut always_bad = Vec::new();
    for (i, oks) in value_ok.iter().enumerate() {
        for (j, ok) in oks.iter().enumerate() {
            if !ok {
                always_bad.push((i, j));
                if let Some(d) = first_error[i][j].take() {
                    out.push(d);
                }
            }
        }
    }
    let skipped: Vec<(u64, Diagnostic)> = skipped
        .into_iter()
        .filter(|(k, _)| {
            let idx = exp.point_indices(*k);
            !always_bad.iter().any(|(i, j)| idx[*i] == *j)
        })
        .collect();
    // A value that is fine on its own but runs in no point breaks a rule together with the
    // file's fixed settings (`vary hunters.margins.certain over 1 .. 300` with R_u = 110):
    // most likely a mistake, so one warning per `vary` line names such values. The other
    // skipped points, where varied settings break a rule together (R_c ≤ R_u cutting a
    // square of margins to a triangle), are the sweep's shape: `check` counts them on its
    // summary line and lists them with `-v`, and the results list them (LANGUAGE L2.5).
    for (i, v) in exp.varies.iter().enumerate() {
        let never: Vec<usize> = (0..v.values.len())
            .filter(|&j| value_ok[i][j] && !value_runs[i][j])
            .collect();
        let Some(&j0) = never.first() else { continue };
        let Some((k, first)) = skipped.iter().find(|(k, _)| exp.point_indices(*k)[i] == j0) else {
            continue;
        };
        let point = describe_point(&exp.point(*k));
        let values = if never.len() == 1 {
            format!("`{} = {}` runs in no point", v.path, v.values[j0])
        } else {
            format!(
                "{} values of `{}` (from {}) run in no point",
                never.len(),
                v.path,
                v.values[j0]
            )
        };
        out.push(Diagnostic {
            severity: crate::diagnostic::Severity::Warning,
            code: "hgs::sweep",
            message: format!(
                "{values}: they break a rule together with the file's settings; the first \
                 point, `{point}`: {}",
                first.message
            ),
            help: Some(format!(
                "{}narrow the sweep, or change the setting it conflicts with; points that break \
                 a rule are not run, and `hgsim check -v` lists every one",
                first
                    .help
                    .as_ref()
                    .map_or(String::new(), |h| format!("{h}; "))
            )),
            ..first.clone()
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{validate::blank_scenario, StrategySpec, TeamSpec, Vary};

    fn base() -> Scenario {
        let mut s = blank_scenario("t");
        s.map.size = Some((20, 20));
        s.hunters = Some(TeamSpec::with_defaults(Role::Hunters));
        s.gatherers = Some(TeamSpec::with_defaults(Role::Gatherers));
        assert!(validate::finish(&mut s).is_empty());
        s
    }

    fn path(p: &str) -> ParamPath {
        p.parse().unwrap()
    }

    #[test]
    fn with_sets_applies_in_order_and_checks_the_whole() {
        let s = base();
        let v = s
            .with_sets(&[
                (path("gatherers.μ"), Value::Number(0.6)),
                (path("hunters.strategy"), Value::Word("nearest".into())),
            ])
            .unwrap();
        assert_eq!(v.gatherers.as_ref().unwrap().coordination, 0.6);
        assert_eq!(v.hunters.as_ref().unwrap().strategy, StrategySpec::Nearest);
        let e = s
            .with_sets(&[(path("hunters.margins.certain"), Value::Number(500.0))])
            .unwrap_err();
        assert_eq!(e[0].code, "hgs::margins");
        // Negotiation on both teams is fine only as a whole.
        let both = [
            (path("hunters.strategy"), Value::Word("negotiation".into())),
            (
                path("gatherers.strategy"),
                Value::Word("negotiation".into()),
            ),
        ];
        assert!(s.with_sets(&both).is_ok());
        assert!(s.with_sets(&both[..1]).is_err());
    }

    #[test]
    fn a_new_seed_rebuilds_a_scattered_map() {
        let mut s = base();
        s.map.ops.push(MapOp::Scatter {
            count: 10,
            min: 1,
            max: 3,
        });
        assert!(validate::finish(&mut s).is_empty());
        let other = s
            .with_sets(&[(
                ParamPath::Setting(Block::Scenario, "seed"),
                Value::Number(99.0),
            )])
            .unwrap();
        assert_ne!(other.grid, s.grid);
        let same = s
            .with_sets(&[(
                ParamPath::Setting(Block::Scenario, "seed"),
                Value::Number(s.seed as f64),
            )])
            .unwrap();
        assert_eq!(same.grid, s.grid);
    }

    #[test]
    fn a_new_density_rebuilds_a_scattered_map_and_bad_densities_are_refused() {
        let mut s = base();
        s.map.ops.push(MapOp::Scatter {
            count: 100,
            min: 1,
            max: 2,
        });
        assert!(validate::finish(&mut s).is_empty());
        let path: ParamPath = "map.density".parse().unwrap();
        let at = |v: Value| s.with_sets(&[(path.clone(), v)]);
        let tenth = at(Value::Percent(0.1)).unwrap();
        assert_eq!(tenth.map.density, Some(0.1));
        assert_ne!(tenth.grid, s.grid, "the grid is rebuilt, and sparser");
        let cells = tenth.grid.len() as f64;
        assert!(tenth.grid.obstacle_count() as f64 >= 0.1 * cells);
        assert_eq!(
            at(Value::Number(0.1)).unwrap().grid,
            tenth.grid,
            "0.1 is 10%"
        );
        let off = at(Value::Word("off".into())).unwrap();
        assert_eq!((off.map.density, &off.grid), (None, &s.grid));
        for bad in [
            Value::Number(1.5),
            Value::Percent(-0.1),
            Value::Word("dense".into()),
        ] {
            let e = at(bad.clone()).unwrap_err();
            assert!(
                e[0].message.contains("map.density"),
                "{bad}: {}",
                e[0].message
            );
        }
    }

    #[test]
    fn points_enumerate_the_cartesian_product_last_line_fastest() {
        let exp = Experiment {
            runs: None,
            varies: vec![
                Vary {
                    path: ParamPath::Setting(Block::Scenario, "seed"),
                    values: vec![Value::Number(1.0), Value::Number(2.0)],
                },
                Vary {
                    path: ParamPath::Setting(Block::Scenario, "horizon"),
                    values: vec![
                        Value::Number(10.0),
                        Value::Number(20.0),
                        Value::Number(30.0),
                    ],
                },
            ],
            variants: vec![],
            tests: vec![],
            plots: vec![],
            alpha: 0.05,
        };
        assert_eq!(exp.point_count(), 6);
        assert_eq!(describe_point(&exp.point(4)), "seed = 2, horizon = 20");
    }

    #[test]
    fn a_swept_value_that_breaks_a_rule_with_a_fixed_setting_is_a_warning() {
        let mut s = base();
        s.experiment = Some(Experiment {
            runs: None,
            varies: vec![Vary {
                path: path("hunters.margins.certain"),
                values: vec![Value::Number(10.0), Value::Number(200.0)],
            }],
            variants: vec![],
            tests: vec![],
            plots: vec![],
            alpha: 0.05,
        });
        let d = check_experiment(&s);
        assert_eq!(d.len(), 1, "{d:#?}");
        assert!(!d[0].is_error());
        assert!(
            d[0].message
                .starts_with("`hunters.margins.certain = 200` runs in no point"),
            "{}",
            d[0].message
        );
    }

    #[test]
    fn points_where_two_swept_settings_break_a_rule_together_are_the_sweeps_shape_not_a_warning() {
        // Regression: `check` of the Figure 6 files printed a warning box per skipped point
        // of the R_c ≤ R_u triangle, which the files skip on purpose.
        let mut s = base();
        let values = || (1..=4).map(|v| Value::Number(v as f64 * 10.0)).collect();
        s.experiment = Some(Experiment {
            runs: None,
            varies: vec![
                Vary {
                    path: path("hunters.margins.certain"),
                    values: values(),
                },
                Vary {
                    path: path("hunters.margins.uncertain"),
                    values: values(),
                },
            ],
            variants: vec![],
            tests: vec![],
            plots: vec![],
            alpha: 0.05,
        });
        assert!(check_experiment(&s).is_empty());
        let skipped = skipped_point_list(&s);
        assert_eq!(skipped.len(), 6, "the lower triangle of a 4 × 4 grid");
        assert_eq!(
            skipped[0].0,
            "hunters.margins.certain = 20, hunters.margins.uncertain = 10"
        );
        assert_eq!(skipped_points(&s), 6);
    }

    #[test]
    fn a_value_bad_in_every_point_is_an_error() {
        let mut s = base();
        s.experiment = Some(Experiment {
            runs: None,
            varies: vec![Vary {
                path: path("gatherers.μ"),
                values: vec![Value::Number(-1.0), Value::Number(0.5)],
            }],
            variants: vec![],
            tests: vec![],
            plots: vec![],
            alpha: 0.05,
        });
        let d = check_experiment(&s);
        assert_eq!(d.len(), 1, "{d:#?}");
        assert!(d[0].is_error());
        assert_eq!(d[0].code, "hgs::negative");
    }
}

#[cfg(test)]
mod file_name_tests {
    use super::*;

    /// Regression (issue 12): `variant "a b"` and `variant "a-b"` wrote the same plot file.
    #[test]
    fn variant_file_stems_are_unique_even_when_names_slug_alike() {
        let stems = variant_file_stems(&["a-b", "a b", "A_B", "eg", "", "!"]);
        assert_eq!(
            stems,
            ["a-b", "a-b_2", "a-b_3", "eg", "variant", "variant_6"]
        );
        let mut unique = stems.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), stems.len());
    }
}
