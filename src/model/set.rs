//! Applying one value to one setting, with the checks that need nothing but that value
//! (LANGUAGE L2.4, L3.2): its kind, its range, and whether the setting exists for that team
//! and strategy. The file's settings, `variant` assignments, sweep points and `--set` flags
//! all go through [`apply`], so that each is judged by the same rules.
//!
//! Diagnostics made here have a label but no location: the caller knows where the value was
//! written and places them with [`Diagnostic::located`]. Checks that relate several settings
//! (`R_c ≤ R_u`, teams present, starts on the map) are in [`super::validate`].

use super::limits::*;
use super::param::{closest, format_number, TeamParam, Value};
use super::settings::Kind;
use super::{
    defaults, settings, DistanceKind, Footprint, Moves, NegotiationSpec, ParamPath, PlanOn, Point,
    Role, Scenario, Start, StrategySpec, TeamSpec, TieBreak,
};
use crate::diagnostic::Diagnostic;

/// Whether `role` may use the strategy `name` (MODEL M8.2, M8.3, M8.5), by the registry.
pub fn strategy_allowed(role: Role, name: &str) -> bool {
    settings::strategy(name).is_some_and(|s| s.teams.contains(&role))
}

/// The settings of a strategy (LANGUAGE L2.2), by the registry.
pub(crate) fn strategy_settings(name: &str) -> Vec<&'static str> {
    settings::strategy(name).map_or(Vec::new(), |s| s.settings().map(|s| s.name).collect())
}

/// Words in backquotes, joined with commas and `last` ("`a`, `b` or `c`").
pub(crate) fn join_quoted<'a>(words: impl IntoIterator<Item = &'a str>, last: &str) -> String {
    let quoted: Vec<String> = words.into_iter().map(|w| format!("`{w}`")).collect();
    match quoted.split_last() {
        Some((tail, init)) if !init.is_empty() => format!("{} {last} {tail}", init.join(", ")),
        _ => quoted.concat(),
    }
}

/// The negotiation settings both teams share (MODEL M8.6).
pub(crate) const SHARED_NEGOTIATION: [&str; 3] = ["incomes", "wait", "queue"];

/// A strategy with its defaults for a team (MODEL M8.2, M8.4).
pub(crate) fn default_strategy(name: &str, role: Role) -> Option<StrategySpec> {
    Some(match name {
        "eg" => StrategySpec::Eg,
        "nearest" => StrategySpec::Nearest,
        "random-walk" => StrategySpec::RandomWalk { flight: None },
        "partition" => StrategySpec::Partition,
        "negotiation" => StrategySpec::Negotiation(default_negotiation(role)),
        _ => StrategySpec::Named {
            name: settings::strategy(name)?.name,
            values: Vec::new(),
        },
    })
}

/// The negotiation benchmark's defaults (MODEL M8.4): the margins depend on the team.
pub(crate) fn default_negotiation(role: Role) -> NegotiationSpec {
    NegotiationSpec {
        incomes: [defaults::NEGOTIATION_INCOME; 3],
        margins: match role {
            Role::Gatherers => defaults::NEGOTIATION_GATHERER_MARGINS,
            _ => defaults::NEGOTIATION_HUNTER_MARGINS,
        },
        wait: defaults::NEGOTIATION_WAIT,
        queue: defaults::NEGOTIATION_QUEUE,
    }
}

/// Applies `value` to the setting `path` of `s`. On error `s` is unchanged.
pub fn apply(s: &mut Scenario, path: &ParamPath, value: &Value) -> Result<(), Diagnostic> {
    let name = path.to_string();
    match path {
        ParamPath::Seed => {
            s.seed = whole(value, &name, 0, MAX_SEED, "a whole number ≥ 0, e.g. `2021`")?;
        }
        ParamPath::Horizon => {
            let t = number(value, &name, "a number of time units, e.g. `1000`")?;
            s.horizon = time_span(t, &name, "horizon", MAX_HORIZON)?;
        }
        ParamPath::Runs => s.runs = runs(value, &name)?,
        ParamPath::TasksCount => {
            s.tasks.count = whole(
                value,
                &name,
                0,
                u32::MAX as u64,
                "a whole number, e.g. `25`",
            )? as u32;
        }
        ParamPath::TasksRespawn => s.tasks.respawn = switch(value, &name)?,
        ParamPath::TasksPlace => s.tasks.place = task_cells(value, &name)?,
        ParamPath::KnowledgeDecay => s.knowledge.decay = decay(value, &name)?,
        ParamPath::KnowledgeDistance => {
            s.knowledge.distance = match word(value, &name, &["path", "euclidean"])? {
                "path" => DistanceKind::Path,
                _ => DistanceKind::Euclidean,
            }
        }
        ParamPath::MapMoves => s.map.moves = moves(value, &name)?,
        ParamPath::MapDensity => s.map.density = density(value, &name)?,
        ParamPath::Team(role, param) => {
            let Some(team) = s.team_mut(*role) else {
                return Err(Diagnostic::error(
                    "hgs::team",
                    format!("`{name}` names the {} team, but this scenario has none", role.name()),
                )
                .with_label("no such team")
                .with_help(format!(
                    "a team exists only if the scenario has a `{} {{ … }}` block; add one to the file",
                    role.name()
                )));
            };
            team_setting(team, *role, param, value, &name)?;
        }
    }
    Ok(())
}

fn team_setting(
    team: &mut TeamSpec,
    role: Role,
    param: &TeamParam,
    value: &Value,
    name: &str,
) -> Result<(), Diagnostic> {
    match param {
        TeamParam::Count => {
            team.count = whole(
                value,
                name,
                0,
                MAX_TEAM_COUNT as u64,
                "a whole number of agents, e.g. `4`",
            )? as u32;
        }
        TeamParam::Start => team.start = start(value, name)?,
        TeamParam::Speed => {
            let v = number(value, name, "a number of cells per time unit, e.g. `1`")?;
            if v < 0.0 {
                return Err(negative(
                    name,
                    v,
                    "a speed is a positive number of cells per time unit",
                ));
            }
            if v == 0.0 {
                return Err(Diagnostic::error("hgs::speed", format!("`{name}` is zero: these agents would never move"))
                    .with_label("zero speed")
                    .with_help("give a positive number of cells per time unit, e.g. `1` (one step per time unit)"));
            }
            team.speed = within(v, name, MIN_SPEED, MAX_SPEED, "cells per time unit")?;
        }
        TeamParam::Sensor => {
            if matches!(value, Value::Word(w) if w == "off" || w == "none") {
                if role != Role::Gatherers {
                    return Err(Diagnostic::error(
                        "hgs::sensor",
                        format!("`{name}` is off, but {} find tasks by sensing", role.name()),
                    )
                    .with_label("no sensor")
                    .with_help(
                        "only gatherers may go without a sensor (docs/model.md, “Knowledge: the shared board”); give a radius in cells, e.g. `3`",
                    ));
                }
                team.sensor = None;
                return Ok(());
            }
            let r = number(
                value,
                name,
                "a radius in cells, e.g. `3` (or `off`: no sensor, gatherers only)",
            )?;
            if r < 0.0 {
                return Err(negative(
                    name,
                    r,
                    "a sensor radius is a number of cells ≥ 0",
                ));
            }
            team.sensor = Some(within(r, name, 0.0, MAX_RADIUS, "cells")?);
        }
        TeamParam::Footprint => {
            let choices: Vec<&str> = Footprint::ALL.iter().map(|f| f.name()).collect();
            let w = word(value, name, &choices)?;
            team.footprint = Footprint::ALL
                .into_iter()
                .find(|f| f.name() == w)
                .expect("a listed footprint");
        }
        TeamParam::Ties => {
            team.ties = match word(value, name, &["index", "random"])? {
                "index" => TieBreak::Index,
                _ => TieBreak::Random,
            };
        }
        TeamParam::Margins => {
            let (c, u) = match value {
                Value::Range(c, u) => (*c, *u),
                other => {
                    return Err(kind_error(
                        name,
                        "a range `R_c .. R_u`",
                        other,
                        "the certainty and uncertainty radii as a range, e.g. `10 .. 110`",
                    ))
                }
            };
            team.margins.certain = margin(c, name, "R_c")?;
            team.margins.uncertain = margin(u, name, "R_u")?;
        }
        TeamParam::MarginsCertain => {
            let v = number(value, name, "a radius in cells, e.g. `10`")?;
            team.margins.certain = margin(v, name, "R_c")?;
        }
        TeamParam::MarginsUncertain => {
            let v = number(value, name, "a radius in cells, e.g. `110`")?;
            team.margins.uncertain = margin(v, name, "R_u")?;
        }
        TeamParam::Weight => {
            let v = number(value, name, "a cost weight ρ ≥ 0, e.g. `0.2`")?;
            if v < 0.0 {
                return Err(negative(
                    name,
                    v,
                    "a cost weight ρ is a number ≥ 0 (the paper uses ρ_h / ρ_g = 0.2)",
                ));
            }
            team.weight = within(v, name, 0.0, MAX_AMOUNT, "")?;
        }
        TeamParam::Coordination => {
            if role == Role::Hunters {
                return Err(not_for_team(
                    name,
                    "μ is the gatherers' coordination factor, hunters have none (docs/model.md, “Margins, counters and expected gain”)",
                    "Remove it, or give it to `gatherers` or `generalists`",
                ));
            }
            let v = number(value, name, "a coordination factor μ ≥ 0, e.g. `0.4`")?;
            if v < 0.0 {
                return Err(negative(
                    name,
                    v,
                    "the coordination factor μ is a number ≥ 0 (docs/model.md, “Margins, counters and expected gain”); the paper uses 0 to 1",
                ));
            }
            team.coordination = within(v, name, 0.0, MAX_AMOUNT, "")?;
        }
        TeamParam::Plan => {
            if role == Role::Generalists {
                return Err(not_for_team(name, "generalists walk to frontiers on the board and to tasks on the true map (docs/model.md, “Strategies”)", "Remove it: `plan` is a setting of hunters and gatherers"));
            }
            team.plan = match word(value, name, &["board", "true"])? {
                "board" => PlanOn::Board,
                _ => PlanOn::True,
            };
        }
        TeamParam::Strategy => {
            let w = match value {
                Value::Word(w) => w.as_str(),
                other => {
                    return Err(kind_error(
                        name,
                        "a strategy name",
                        other,
                        &format!(
                            "one of {}",
                            join_quoted(settings::strategies().into_iter().map(|s| s.name), "or")
                        ),
                    ))
                }
            };
            let names = || settings::strategies().into_iter().map(|s| s.name);
            let Some(info) = settings::strategy(w) else {
                let mut d = Diagnostic::error("hgs::strategy", format!("unknown strategy `{w}`"))
                    .with_label("not a strategy");
                d = match closest(w, names().map(str::to_string)) {
                    Some(c) => d.with_help(format!("did you mean `{c}`?")),
                    None => d.with_help(format!(
                        "the strategies are {} (docs/model.md, “Strategies”)",
                        join_quoted(names(), "and")
                    )),
                };
                return Err(d);
            };
            if !info.teams.contains(&role) {
                let why = info.why_not;
                let allowed = join_quoted(
                    settings::strategies()
                        .into_iter()
                        .filter(|s| s.teams.contains(&role))
                        .map(|s| s.name),
                    "or",
                );
                return Err(Diagnostic::error(
                    "hgs::strategy",
                    format!("{} cannot use the strategy `{w}`", role.name()),
                )
                .with_label(format!("not a strategy for {}", role.name()))
                .with_help(format!("{why}; {} use {allowed}", role.name())));
            }
            // Naming the strategy it already has keeps its settings (`--set hunters.strategy=
            // negotiation` on a negotiating team changes nothing); another starts from defaults.
            if team.strategy.name() != w {
                team.strategy = default_strategy(w, role).expect("checked above");
            }
        }
        TeamParam::StrategySetting(setting) => {
            strategy_setting(&mut team.strategy, setting, value, name)?
        }
        TeamParam::Named(setting) => {
            let row = settings::by_path(&ParamPath::Team(role, param.clone()))
                .expect("a named team path has its row");
            if !row.teams.contains(&role) {
                let teams: Vec<&str> = row.teams.iter().map(|r| r.name()).collect();
                return Err(not_for_team(
                    name,
                    &format!("`{setting}` is a setting of {}", teams.join(", ")),
                    &format!("Remove it: {} have no `{setting}`", role.name()),
                ));
            }
            let checked = of_kind(row.kind, value, name)?;
            match team.named.iter_mut().find(|(n, _)| n == setting) {
                Some(slot) => slot.1 = checked,
                None => team.named.push((row.name, checked)),
            }
        }
    }
    Ok(())
}

fn strategy_setting(
    strategy: &mut StrategySpec,
    setting: &str,
    value: &Value,
    name: &str,
) -> Result<(), Diagnostic> {
    let known = strategy_settings(strategy.name());
    if !known.contains(&setting) {
        let what = format!("the strategy `{}`", strategy.name());
        let d = Diagnostic::error(
            "hgs::unknown-setting",
            format!("{what} has no setting `{setting}`"),
        )
        .with_label("unknown setting");
        return Err(if known.is_empty() {
            d.with_help(format!(
                "`{}` has no settings of its own; remove it",
                strategy.name()
            ))
        } else {
            let list = known
                .iter()
                .map(|k| format!("`{k}`"))
                .collect::<Vec<_>>()
                .join(", ");
            match closest(setting, known.iter().map(|k| k.to_string())) {
                Some(c) => d.with_help(format!("did you mean `{c}`? Its settings are {list}")),
                None => d.with_help(format!("its settings are {list}")),
            }
        });
    }
    match (strategy, setting) {
        (StrategySpec::RandomWalk { flight }, "flight") => {
            let l = number(value, name, "the longest flight L_max in cells, e.g. `25`")?;
            if !(1.0..=MAX_RADIUS).contains(&l) {
                return Err(Diagnostic::error("hgs::range", format!("`{name}` must be at least 1, not {}", format_number(l)))
                    .with_label("out of range")
                    .with_help("L_max is the longest flight of the truncated power law, at least 1 cell (docs/model.md, “Strategies”)"));
            }
            *flight = Some(l);
        }
        (StrategySpec::Negotiation(n), "incomes") => {
            let v = numbers(
                value,
                name,
                3,
                "three incomes `I_h I_g I_ex`, e.g. `140 140 140`",
            )?;
            for &i in &v {
                if i < 0.0 {
                    return Err(negative(
                        name,
                        i,
                        "incomes are amounts ≥ 0 (docs/model.md, “Strategies”)",
                    ));
                }
                within(i, name, 0.0, MAX_AMOUNT, "")?;
            }
            n.incomes = [v[0], v[1], v[2]];
        }
        (StrategySpec::Negotiation(n), "margins") => {
            let v = fractions(value, name, 2, "two fractions `α β`, e.g. `0.1 0.1`")?;
            n.margins = (v[0], v[1]);
        }
        (StrategySpec::Negotiation(n), "margins.alpha") => {
            n.margins.0 = fractions(value, name, 1, "a fraction α, e.g. `0.1`")?[0];
        }
        (StrategySpec::Negotiation(n), "margins.beta") => {
            n.margins.1 = fractions(value, name, 1, "a fraction β, e.g. `0.1`")?[0];
        }
        (StrategySpec::Negotiation(n), "wait") => {
            let t = number(value, name, "a waiting limit in time units, e.g. `50`")?;
            if t < 0.0 {
                return Err(negative(
                    name,
                    t,
                    "the waiting limit t_h is a number of time units ≥ 0",
                ));
            }
            n.wait = within(t, name, 0.0, MAX_HORIZON, "time units")?;
        }
        (StrategySpec::Negotiation(n), "queue") => {
            n.queue = whole(
                value,
                name,
                1,
                MAX_QUEUE as u64,
                "a queue capacity q_g ≥ 1, e.g. `1`",
            )? as u32;
        }
        (StrategySpec::Named { name: rule, values }, _) => {
            let row = settings::strategy(rule)
                .and_then(|i| i.settings().find(|s| s.name == setting))
                .expect("a known setting of a known strategy");
            let checked = of_kind(row.kind, value, name)?;
            match values.iter_mut().find(|(n, _)| *n == row.name) {
                Some(slot) => slot.1 = checked,
                None => values.push((row.name, checked)),
            }
        }
        _ => unreachable!("every known strategy setting is handled"),
    }
    Ok(())
}

/// `value` checked against `kind` alone (its shape and range, from the setting's row), in
/// its canonical form: numbers as numbers (fractions and levels without `%`), words as
/// words, `off` as the word `off`. This is how the settings of a rule without a
/// `StrategySpec` variant of its own are checked.
pub(crate) fn of_kind(kind: Kind, value: &Value, name: &str) -> Result<Value, Diagnostic> {
    let off = matches!(value, Value::Word(w) if w == "off");
    let example = kind.describe();
    let list = |v: Vec<f64>| match v[..] {
        [one] => Value::Number(one),
        _ => Value::List(v.into_iter().map(Value::Number).collect()),
    };
    Ok(match kind {
        Kind::Whole { min, max } => Value::Number(whole(value, name, min, max, &example)? as f64),
        Kind::NumberOrOff { .. } | Kind::TimeOrOff if off => Value::Word("off".into()),
        Kind::Number { min, max, unit } | Kind::NumberOrOff { min, max, unit } => Value::Number(
            within(number(value, name, &example)?, name, min, max, unit)?,
        ),
        Kind::TimeOrOff => {
            let t = number(value, name, &example)?;
            Value::Number(time_span(t, name, "time", MAX_HORIZON)?)
        }
        Kind::Level => {
            let level = match value {
                Value::Percent(p) => *p,
                other => number(other, name, &example)?,
            };
            if !(level > 0.0 && level < 1.0) {
                return Err(kind_error(
                    name,
                    "a level strictly between 0 and 1",
                    value,
                    "e.g. `0.05` or `5%`",
                ));
            }
            Value::Number(level)
        }
        Kind::Switch => Value::Word(if switch(value, name)? { "on" } else { "off" }.into()),
        Kind::Choice(words) => Value::Word(word(value, name, words)?.to_string()),
        Kind::Numbers(n) => list(numbers(value, name, n, &example)?),
        Kind::Fractions(n) => list(fractions(value, name, n, &example)?),
        Kind::Range => match value {
            Value::Range(a, b) if a.is_finite() && b.is_finite() && a <= b => value.clone(),
            other => {
                return Err(kind_error(
                    name,
                    "a range `a .. b` with a ≤ b",
                    other,
                    "e.g. `10 .. 110`",
                ))
            }
        },
        Kind::Cells | Kind::Start | Kind::Strategy => {
            return Err(Diagnostic::error(
                "hgs::kind",
                format!("`{name}` has a kind that only its own block reads"),
            )
            .with_label("not a strategy setting's kind")
            .with_help("a strategy's settings are numbers, words, switches, ranges or levels"))
        }
    })
}

/// Copies the shared negotiation settings (MODEL M8.6: incomes, waiting limit and queue) of
/// `from`'s strategy to the other specialist team, if both negotiate. `only` restricts the
/// copy to one setting.
pub(crate) fn share_negotiation(s: &mut Scenario, from: Role, only: Option<&str>) {
    let other = match from {
        Role::Hunters => Role::Gatherers,
        Role::Gatherers => Role::Hunters,
        Role::Generalists => return,
    };
    let source = match s.team(from).map(|t| &t.strategy) {
        Some(StrategySpec::Negotiation(n)) => *n,
        _ => return,
    };
    if let Some(StrategySpec::Negotiation(n)) = s.team_mut(other).map(|t| &mut t.strategy) {
        for setting in SHARED_NEGOTIATION {
            if only.is_none_or(|o| o == setting) {
                match setting {
                    "incomes" => n.incomes = source.incomes,
                    "wait" => n.wait = source.wait,
                    _ => n.queue = source.queue,
                }
            }
        }
    }
}

// ---------------------------------------------------------------- value kinds

/// What a value is, in the user's words, with the value itself when short.
pub fn describe(v: &Value) -> String {
    match v {
        Value::List(items) if items.is_empty() => "nothing".into(),
        Value::List(items) => format!("{} values", items.len()),
        Value::Word(w) => format!("the word `{w}`"),
        Value::Str(_) => "a string".into(),
        other => format!("{} `{other}`", other.kind()),
    }
}

/// A wrong kind of value (LANGUAGE L3.2).
pub(crate) fn kind_error(name: &str, expected: &str, found: &Value, help: &str) -> Diagnostic {
    let (message, label) = match found {
        Value::List(items) if items.is_empty() => (
            format!("`{name}` needs {expected}"),
            "the value is missing here".to_string(),
        ),
        Value::List(items) => (
            format!("`{name}` takes {expected}, found {} values", items.len()),
            format!("{} values", items.len()),
        ),
        other => (
            format!("`{name}` takes {expected}, not {}", describe(other)),
            format!("{} here", other.kind()),
        ),
    };
    Diagnostic::error("hgs::kind", message)
        .with_label(label)
        .with_help(format!("write {help}"))
}

fn negative(name: &str, v: f64, help: &str) -> Diagnostic {
    Diagnostic::error(
        "hgs::negative",
        format!("`{name}` is negative ({})", format_number(v)),
    )
    .with_label("negative")
    .with_help(help.to_string())
}

fn not_for_team(name: &str, why: &str, help: &str) -> Diagnostic {
    Diagnostic::error(
        "hgs::unknown-setting",
        format!("`{name}` is not a setting of this team"),
    )
    .with_label("not for this team")
    .with_help(format!("{why}. {help}"))
}

fn within(v: f64, name: &str, min: f64, max: f64, unit: &str) -> Result<f64, Diagnostic> {
    if (min..=max).contains(&v) {
        return Ok(v);
    }
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    Err(Diagnostic::error(
        "hgs::range",
        format!(
            "`{name}` is {}, outside {} ..= {}{unit}",
            format_number(v),
            format_number(min),
            format_number(max)
        ),
    )
    .with_label("out of range")
    .with_help(format!(
        "give a value from {} to {}{unit} (see the limits in docs/language.md)",
        format_number(min),
        format_number(max)
    )))
}

/// One number.
pub fn number(v: &Value, name: &str, example: &str) -> Result<f64, Diagnostic> {
    match v {
        Value::Number(n) if n.is_finite() => Ok(*n),
        Value::Number(_) => Err(Diagnostic::error(
            "hgs::range",
            format!("`{name}` is not a finite number"),
        )
        .with_label("too large")
        .with_help(format!("write {example}"))),
        other => Err(kind_error(name, "a number", other, example)),
    }
}

/// Exactly `n` numbers, written one after another or as a list.
fn numbers(v: &Value, name: &str, n: usize, example: &str) -> Result<Vec<f64>, Diagnostic> {
    let items: Vec<&Value> = match v {
        Value::List(items) => items.iter().collect(),
        one => vec![one],
    };
    if items.len() != n || items.iter().any(|i| !matches!(i, Value::Number(_))) {
        let expected = format!("{n} numbers");
        return Err(match v {
            Value::List(items) if items.len() != n && !items.is_empty() => Diagnostic::error(
                "hgs::kind",
                format!("`{name}` takes {expected}, found {} values", items.len()),
            )
            .with_label(format!("{} values", items.len()))
            .with_help(format!("write {example}")),
            other
                if !matches!(other, Value::List(_))
                    && n > 1
                    && matches!(other, Value::Number(_)) =>
            {
                Diagnostic::error("hgs::kind", format!("`{name}` takes {expected}, found one"))
                    .with_label("one value")
                    .with_help(format!("write {example}"))
            }
            other => {
                let bad = items
                    .iter()
                    .find(|i| !matches!(i, Value::Number(_)))
                    .copied()
                    .unwrap_or(other);
                kind_error(name, &expected, bad, example)
            }
        });
    }
    items.iter().map(|i| number(i, name, example)).collect()
}

/// `map.density`: a fraction of the map's cells in [0, 1] (a number or a percentage), or `off`.
fn density(v: &Value, name: &str) -> Result<Option<f64>, Diagnostic> {
    if matches!(v, Value::Word(w) if w == "off") {
        return Ok(None);
    }
    let example = "a fraction of the map's cells, e.g. `15%` or `0.15`, or `off`";
    let d = match v {
        Value::Percent(p) => *p,
        other => number(other, name, example)?,
    };
    if !(0.0..=1.0).contains(&d) {
        return Err(Diagnostic::error(
            "hgs::range",
            format!(
                "`{name}` must be a fraction from 0 to 1 of the map's cells, found {}",
                format_number(d)
            ),
        )
        .with_label("not a fraction")
        .with_help(format!("write {example}")));
    }
    Ok(Some(d))
}

/// Exactly `n` fractions in [0, 1], as numbers or percentages.
fn fractions(v: &Value, name: &str, n: usize, example: &str) -> Result<Vec<f64>, Diagnostic> {
    let as_number = |i: &Value| match i {
        Value::Percent(p) => Value::Number(*p),
        other => other.clone(),
    };
    let normal = match v {
        Value::List(items) => Value::List(items.iter().map(as_number).collect()),
        one => as_number(one),
    };
    let values = numbers(&normal, name, n, example)?;
    for &f in &values {
        if !(0.0..=1.0).contains(&f) {
            return Err(Diagnostic::error(
                "hgs::range",
                format!(
                    "`{name}` must be fractions from 0 to 1, found {}",
                    format_number(f)
                ),
            )
            .with_label("not a fraction")
            .with_help(format!("write {example} (or percentages such as `10%`)")));
        }
    }
    Ok(values)
}

/// A whole number in `min ..= max`.
pub fn whole(v: &Value, name: &str, min: u64, max: u64, example: &str) -> Result<u64, Diagnostic> {
    let n = number(v, name, example)?;
    if n.fract() != 0.0 {
        return Err(Diagnostic::error(
            "hgs::kind",
            format!("`{name}` must be a whole number, not {}", format_number(n)),
        )
        .with_label("not whole")
        .with_help(format!("write {example}")));
    }
    if n < min as f64 || n > max as f64 {
        let code = if n < 0.0 {
            "hgs::negative"
        } else {
            "hgs::range"
        };
        return Err(Diagnostic::error(
            code,
            format!("`{name}` is {}, outside {min} ..= {max}", format_number(n)),
        )
        .with_label("out of range")
        .with_help(format!("write {example}")));
    }
    Ok(n as u64)
}

fn runs(v: &Value, name: &str) -> Result<u32, Diagnostic> {
    if matches!(v, Value::Number(n) if *n == 0.0) {
        return Err(Diagnostic::error(
            "hgs::runs",
            format!("`{name}` is zero: nothing would be run"),
        )
        .with_label("zero runs")
        .with_help("give at least one run, e.g. `200` as in the paper's Section 4"));
    }
    Ok(whole(
        v,
        name,
        1,
        u32::MAX as u64,
        "a whole number of runs ≥ 1, e.g. `200`",
    )? as u32)
}

/// A time span: positive and at least one tick.
fn time_span(t: f64, name: &str, what: &str, max: f64) -> Result<f64, Diagnostic> {
    if t <= 0.0 {
        return Err(Diagnostic::error(
            "hgs::range",
            format!("`{name}` must be positive, not {}", format_number(t)),
        )
        .with_label("not positive")
        .with_help(format!("the {what} is a positive number of time units")));
    }
    if t < MIN_TIME {
        return Err(Diagnostic::error(
            "hgs::range",
            format!("`{name}` is shorter than one tick ({MIN_TIME} time units)"),
        )
        .with_label("shorter than a tick")
        .with_help(
            "times are kept in ticks of 1/1000 time unit (docs/model.md, “Space and time”)",
        ));
    }
    within(t, name, MIN_TIME, max, "time units")
}

fn decay(v: &Value, name: &str) -> Result<Option<f64>, Diagnostic> {
    if matches!(v, Value::Word(w) if w == "off" || w == "none") {
        return Ok(None);
    }
    let d = number(
        v,
        name,
        "a number of time units, e.g. `500` (or `off` for permanent knowledge)",
    )?;
    if d <= 0.0 {
        return Err(Diagnostic::error("hgs::decay", format!("`{name}` must be positive, not {}", format_number(d)))
            .with_label("not positive")
            .with_help("the decay D is the time after which an unobserved cell becomes unknown again, at least one tick (docs/model.md, “Tasks”); leave it out (or write `off`) for permanent knowledge"));
    }
    Ok(Some(time_span(d, name, "decay", MAX_HORIZON)?))
}

fn switch(v: &Value, name: &str) -> Result<bool, Diagnostic> {
    match v {
        Value::List(items) if items.is_empty() => Ok(true),
        Value::Word(w) if w == "on" || w == "true" => Ok(true),
        Value::Word(w) if w == "off" || w == "false" => Ok(false),
        other => Err(kind_error(name, "`on` or `off`", other, "`on` (or nothing) for the perpetual mode, `off` to end the mission when all tasks are gathered")),
    }
}

fn moves(v: &Value, name: &str) -> Result<Moves, Diagnostic> {
    match v {
        Value::Number(n) if *n == 4.0 => Ok(Moves::Four),
        Value::Number(n) if *n == 8.0 => Ok(Moves::Eight),
        Value::Number(n) => Err(Diagnostic::error("hgs::range", format!("`{name}` must be 4 or 8, not {}", format_number(*n)))
            .with_label("not 4 or 8")
            .with_help("write `4` for 4-connected moves (the default) or `8` for 8-connected octile moves (docs/model.md, “Space and time”)")),
        other => Err(kind_error(name, "`4` or `8`", other, "`4` or `8`")),
    }
}

/// One of the listed words.
fn word<'a>(v: &Value, name: &str, choices: &[&'a str]) -> Result<&'a str, Diagnostic> {
    let list = choices
        .iter()
        .map(|c| format!("`{c}`"))
        .collect::<Vec<_>>()
        .join(" or ");
    match v {
        Value::Word(w) => match choices.iter().find(|c| **c == w) {
            Some(c) => Ok(c),
            None => {
                let d =
                    Diagnostic::error("hgs::kind", format!("`{name}` must be {list}, not `{w}`"))
                        .with_label("not a choice");
                Err(match closest(w, choices.iter().map(|c| c.to_string())) {
                    Some(c) => d.with_help(format!("did you mean `{c}`?")),
                    None => d.with_help(format!("write {list}")),
                })
            }
        },
        other => Err(kind_error(name, &list, other, &list)),
    }
}

fn margin(v: f64, name: &str, which: &str) -> Result<f64, Diagnostic> {
    if !v.is_finite() {
        return Err(Diagnostic::error(
            "hgs::range",
            format!("{which} of `{name}` is not a finite number"),
        )
        .with_label("too large")
        .with_help("margins are radii in cells"));
    }
    if v < 0.0 {
        return Err(negative(
            name,
            v,
            "margins are radii in cells ≥ 0 (docs/model.md, “Margins, counters and expected gain”)",
        ));
    }
    within(v, name, 0.0, MAX_RADIUS, "cells")
}

fn task_cells(v: &Value, name: &str) -> Result<Vec<Point>, Diagnostic> {
    let help = "one cell `(x, y)` per placed task, e.g. `place (3, 4) (10, 2)`";
    match v {
        Value::Point(x, y) => Ok(vec![Point::new(*x, *y)]),
        Value::List(items) if !items.is_empty() => items
            .iter()
            .map(|item| match item {
                Value::Point(x, y) => Ok(Point::new(*x, *y)),
                other => Err(kind_error(name, "cells `(x, y)`", other, help)),
            })
            .collect(),
        other => Err(kind_error(name, "cells `(x, y)`", other, help)),
    }
}

fn start(v: &Value, name: &str) -> Result<Start, Diagnostic> {
    let help =
        "`border` (the default), `random`, one cell `(x, y)` for all agents, or one cell per agent";
    match v {
        Value::Word(w) if w == "border" => Ok(Start::Border),
        Value::Word(w) if w == "random" => Ok(Start::Random),
        Value::Point(x, y) => Ok(Start::Cells(vec![Point::new(*x, *y)])),
        Value::List(items) if !items.is_empty() => {
            let mut cells = Vec::with_capacity(items.len());
            for item in items {
                match item {
                    Value::Point(x, y) => cells.push(Point::new(*x, *y)),
                    other => return Err(kind_error(name, "cells `(x, y)`", other, help)),
                }
            }
            Ok(Start::Cells(cells))
        }
        Value::Word(w) => {
            let d = Diagnostic::error(
                "hgs::kind",
                format!("`{name}` must be `border`, `random` or cells, not `{w}`"),
            )
            .with_label("not a start");
            Err(
                match closest(w, ["border".to_string(), "random".to_string()]) {
                    Some(c) => d.with_help(format!("did you mean `{c}`?")),
                    None => d.with_help(format!("write {help}")),
                },
            )
        }
        other => Err(kind_error(name, "`border`, `random` or cells", other, help)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::TeamParam;

    fn team_path(role: Role, p: TeamParam) -> ParamPath {
        ParamPath::Team(role, p)
    }

    fn scenario() -> Scenario {
        crate::model::validate::blank_scenario("t")
    }

    #[test]
    fn negative_speed_and_zero_speed_have_their_own_messages() {
        let mut s = scenario();
        s.hunters = Some(TeamSpec::with_defaults(Role::Hunters));
        let e = apply(
            &mut s,
            &team_path(Role::Hunters, TeamParam::Speed),
            &Value::Number(-1.0),
        )
        .unwrap_err();
        assert_eq!(e.code, "hgs::negative");
        let e = apply(
            &mut s,
            &team_path(Role::Hunters, TeamParam::Speed),
            &Value::Number(0.0),
        )
        .unwrap_err();
        assert_eq!(e.code, "hgs::speed");
    }

    #[test]
    fn renaming_a_strategy_resets_its_settings_but_naming_it_again_keeps_them() {
        let mut s = scenario();
        s.hunters = Some(TeamSpec::with_defaults(Role::Hunters));
        let strategy = team_path(Role::Hunters, TeamParam::Strategy);
        let flight = team_path(Role::Hunters, TeamParam::StrategySetting("flight".into()));
        apply(&mut s, &strategy, &Value::Word("random-walk".into())).unwrap();
        apply(&mut s, &flight, &Value::Number(20.0)).unwrap();
        apply(&mut s, &strategy, &Value::Word("random-walk".into())).unwrap();
        assert_eq!(
            s.hunters.as_ref().unwrap().strategy,
            StrategySpec::RandomWalk { flight: Some(20.0) }
        );
        apply(&mut s, &strategy, &Value::Word("eg".into())).unwrap();
        let e = apply(&mut s, &flight, &Value::Number(20.0)).unwrap_err();
        assert!(
            e.message.contains("has no setting `flight`"),
            "{}",
            e.message
        );
    }

    #[test]
    fn strategies_are_checked_against_the_team() {
        let mut s = scenario();
        s.gatherers = Some(TeamSpec::with_defaults(Role::Gatherers));
        let e = apply(
            &mut s,
            &team_path(Role::Gatherers, TeamParam::Strategy),
            &Value::Word("random-walk".into()),
        )
        .unwrap_err();
        assert!(
            e.message
                .contains("gatherers cannot use the strategy `random-walk`"),
            "{}",
            e.message
        );
        let e = apply(
            &mut s,
            &team_path(Role::Gatherers, TeamParam::Strategy),
            &Value::Word("nearst".into()),
        )
        .unwrap_err();
        assert!(e.help.unwrap().contains("did you mean `nearest`"));
    }

    #[test]
    fn a_path_to_an_absent_team_is_refused() {
        let mut s = scenario();
        let e = apply(
            &mut s,
            &team_path(Role::Generalists, TeamParam::Count),
            &Value::Number(3.0),
        )
        .unwrap_err();
        assert_eq!(e.code, "hgs::team");
    }

    #[test]
    fn shared_negotiation_settings_are_copied_to_the_other_team() {
        let mut s = scenario();
        let mut h = TeamSpec::with_defaults(Role::Hunters);
        let mut g = TeamSpec::with_defaults(Role::Gatherers);
        h.strategy = default_strategy("negotiation", Role::Hunters).unwrap();
        g.strategy = default_strategy("negotiation", Role::Gatherers).unwrap();
        s.hunters = Some(h);
        s.gatherers = Some(g);
        let incomes = team_path(Role::Hunters, TeamParam::StrategySetting("incomes".into()));
        let v = Value::List(vec![
            Value::Number(1.0),
            Value::Number(2.0),
            Value::Number(3.0),
        ]);
        apply(&mut s, &incomes, &v).unwrap();
        share_negotiation(&mut s, Role::Hunters, Some("incomes"));
        let StrategySpec::Negotiation(n) = s.gatherers.as_ref().unwrap().strategy else {
            panic!()
        };
        assert_eq!(n.incomes, [1.0, 2.0, 3.0]);
        assert_eq!(
            n.margins,
            defaults::NEGOTIATION_GATHERER_MARGINS,
            "margins are the team's own"
        );
    }

    #[test]
    fn a_rule_without_a_variant_has_its_settings_checked_by_their_rows_kinds() {
        // The checks `StrategySpec::Named` settings get, from the kinds of their rows.
        let n = |x| Value::Number(x);
        let queue = Kind::Whole { min: 1, max: 9 };
        assert_eq!(of_kind(queue, &n(3.0), "q").unwrap(), n(3.0));
        assert!(of_kind(queue, &n(0.0), "q")
            .unwrap_err()
            .message
            .contains("outside 1 ..= 9"));
        assert!(of_kind(queue, &n(2.5), "q").is_err(), "not whole");
        let flight = Kind::Number {
            min: 1.0,
            max: 10.0,
            unit: "cells",
        };
        assert!(of_kind(flight, &n(11.0), "f").is_err());
        let margins = Kind::Fractions(2);
        assert_eq!(
            of_kind(
                margins,
                &Value::List(vec![Value::Percent(0.1), n(0.5)]),
                "m"
            )
            .unwrap(),
            Value::List(vec![n(0.1), n(0.5)])
        );
        assert!(of_kind(margins, &n(0.5), "m").is_err(), "one of two");
        let radius = Kind::NumberOrOff {
            min: 0.0,
            max: 5.0,
            unit: "cells",
        };
        assert_eq!(
            of_kind(radius, &Value::Word("off".into()), "r").unwrap(),
            Value::Word("off".into())
        );
        assert!(of_kind(Kind::Choice(&["a", "b"]), &Value::Word("c".into()), "w").is_err());
        assert_eq!(
            of_kind(Kind::Switch, &Value::List(vec![]), "s").unwrap(),
            Value::Word("on".into())
        );
    }

    #[test]
    fn respawn_reads_bare_on_and_off() {
        let mut s = scenario();
        apply(&mut s, &ParamPath::TasksRespawn, &Value::Word("off".into())).unwrap();
        assert!(!s.tasks.respawn);
        apply(&mut s, &ParamPath::TasksRespawn, &Value::List(vec![])).unwrap();
        assert!(s.tasks.respawn);
    }

    #[test]
    fn huge_counts_are_out_of_range_not_truncated() {
        let mut s = scenario();
        s.hunters = Some(TeamSpec::with_defaults(Role::Hunters));
        let e = apply(
            &mut s,
            &team_path(Role::Hunters, TeamParam::Count),
            &Value::Number(1e300),
        )
        .unwrap_err();
        assert_eq!(e.code, "hgs::range");
    }
}
