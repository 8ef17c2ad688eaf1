//! Applying one value to one setting, with the checks that need nothing but that value
//! (LANGUAGE L2.4, L3.2): its kind, its range, and whether the setting exists for that team
//! and strategy. The file's settings, `variant` assignments, sweep points and `--set` flags
//! all go through [`apply`], so that each is judged by the same rules: those of the
//! setting's row in the settings table (its kind, its [`Rule`]s and the words of its help),
//! and written through the row's [`Field`]. Nothing here names a setting.
//!
//! Diagnostics made here have a label but no location: the caller knows where the value was
//! written and places them with [`Diagnostic::located`]. Checks that relate several settings
//! (`R_c ≤ R_u`, teams present, starts on the map) are in [`super::validate`].

use super::limits::*;
use super::param::{closest, format_number, TeamParam, Value};
use super::settings::{Block, Check, Field, Kind, Rule, Setting};
use super::{settings, ParamPath, Point, Role, Scenario, Start, StrategySpec};
use crate::diagnostic::Diagnostic;

/// Whether `role` may use the strategy `name` (MODEL M8.2, M8.3, M8.5), by the registry.
pub fn strategy_allowed(role: Role, name: &str) -> bool {
    settings::strategy(name).is_some_and(|s| s.teams.contains(&role))
}

/// Words in backquotes, joined with commas and `last` ("`a`, `b` or `c`").
pub(crate) fn join_quoted<'a>(words: impl IntoIterator<Item = &'a str>, last: &str) -> String {
    let quoted: Vec<String> = words.into_iter().map(|w| format!("`{w}`")).collect();
    match quoted.split_last() {
        Some((tail, init)) if !init.is_empty() => format!("{} {last} {tail}", init.join(", ")),
        _ => quoted.concat(),
    }
}

/// A strategy with its defaults for a team (MODEL M8), from its row.
pub(crate) fn default_strategy(name: &str, role: Role) -> Option<StrategySpec> {
    settings::strategy(name).map(|info| info.spec(role))
}

/// The row of a path. Paths parsed from text always have one; a path a library user built
/// by hand (`ParamPath::Setting(block, "typo")`) gets a diagnostic, not a panic.
fn row_of(path: &ParamPath, name: &str) -> Result<&'static settings::Setting, Diagnostic> {
    settings::by_path(path).ok_or_else(|| {
        Diagnostic::error("hgs::path", format!("`{name}` is not a setting"))
            .with_label("unknown setting")
            .with_help("build paths by parsing them (`\"tasks.count\".parse::<ParamPath>()`)")
    })
}

/// Applies `value` to the setting `path` of `s`. On error `s` is unchanged.
///
/// One loop over the table for every setting: the path's row (for a strategy setting, the
/// row of the team's strategy) judges the value by its kind and rules ([`check`]), and its
/// field's setter writes the checked value into the scenario.
pub fn apply(s: &mut Scenario, path: &ParamPath, value: &Value) -> Result<(), Diagnostic> {
    let name = path.to_string();
    let ParamPath::Team(role, param) = path else {
        let row = row_of(path, &name)?;
        let checked = check(row, value, &name, None)?;
        if let Field::Scenario { set, .. } = row.field {
            set(s, &checked);
        }
        return Ok(());
    };
    let role = *role;
    let Some(team) = s.team_mut(role) else {
        return Err(Diagnostic::error(
            "hgs::team",
            format!(
                "`{name}` names the {} team, but this scenario has none",
                role.name()
            ),
        )
        .with_label("no such team")
        .with_help(format!(
            "a team exists only if the scenario has a `{} {{ … }}` block; add one to the file",
            role.name()
        )));
    };
    let row = match param {
        TeamParam::StrategySetting(setting) => strategy_row(&team.strategy, setting)?,
        _ => row_of(path, &name)?,
    };
    let checked = check(row, value, &name, Some(role))?;
    match row.field {
        Field::Team { set, .. } => set(team, &checked),
        Field::Strategy { set, .. } => set(&mut team.strategy, &checked),
        Field::Named => {
            let values = match (&mut team.strategy, row.block) {
                (StrategySpec::Named { values, .. }, Block::Strategy(_)) => values,
                _ => &mut team.named,
            };
            match values.iter_mut().find(|(n, _)| *n == row.name) {
                Some(slot) => slot.1 = checked,
                None => values.push((row.name, checked)),
            }
        }
        Field::Scenario { .. } | Field::Experiment => {}
    }
    Ok(())
}

/// The row of the setting `setting` of `strategy`, or why it has none.
fn strategy_row(strategy: &StrategySpec, setting: &str) -> Result<&'static Setting, Diagnostic> {
    let rows: Vec<&'static Setting> =
        settings::strategy(strategy.name()).map_or(Vec::new(), |s| s.settings().collect());
    if let Some(row) = rows.iter().find(|s| s.name == setting) {
        return Ok(row);
    }
    let known: Vec<&str> = rows.iter().map(|s| s.name).collect();
    let what = format!("the strategy `{}`", strategy.name());
    let d = Diagnostic::error(
        "hgs::unknown-setting",
        format!("{what} has no setting `{setting}`"),
    )
    .with_label("unknown setting");
    Err(if known.is_empty() {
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
    })
}

/// `value` judged as a value of the setting `row`, written `name`, for the team `role`:
/// whether the team has the setting, then the row's kind and rules. The result is the
/// canonical form the row's setter reads: numbers as numbers (fractions and levels without
/// `%`; a `FractionOf` as a percentage, the way `--explain` writes it), `off` as the word
/// `off`, choices and switches as their words (numbers chosen from numbers as numbers),
/// cells as a list of points, `border` and `random` as words, ranges as ranges.
pub(crate) fn check(
    row: &Setting,
    value: &Value,
    name: &str,
    role: Option<Role>,
) -> Result<Value, Diagnostic> {
    if let (Some(role), Block::Team) = (role, row.block) {
        if !row.teams.contains(&role) {
            let own = row.check.rules.iter().find_map(|r| match r {
                Rule::NotFor { why, help } => Some((why.to_string(), help.to_string())),
                _ => None,
            });
            let (why, help) = own.unwrap_or_else(|| {
                let teams: Vec<&str> = row.teams.iter().map(|r| r.name()).collect();
                (
                    format!("`{}` is a setting of {}", row.name, teams.join(", ")),
                    format!("Remove it: {} have no `{}`", role.name(), row.name),
                )
            });
            return Err(not_for_team(name, &why, &help));
        }
    }
    judge(row.kind, &row.check, value, name, role)
}

/// `value` checked against `kind` alone (its shape and range), in the canonical form of
/// [`check`], help in the kind's words.
#[cfg(test)]
fn of_kind(kind: Kind, value: &Value, name: &str) -> Result<Value, Diagnostic> {
    judge(kind, &Check::PLAIN, value, name, None)
}

/// The kind's shape, the rules in order, then the kind's range.
fn judge(
    kind: Kind,
    check: &Check,
    value: &Value,
    name: &str,
    role: Option<Role>,
) -> Result<Value, Diagnostic> {
    let rules = check.rules;
    let example = if check.example.is_empty() {
        kind.describe()
    } else {
        check.example.to_string()
    };
    let example = example.as_str();
    let off = matches!(value, Value::Word(w) if w == "off" || w == "none");
    let fraction_of = rules.iter().find_map(|r| match r {
        Rule::FractionOf(of) => Some(*of),
        _ => None,
    });
    let list = |v: Vec<f64>| match v[..] {
        [one] => Value::Number(one),
        _ => Value::List(v.into_iter().map(Value::Number).collect()),
    };
    Ok(match kind {
        Kind::Whole { min, max } => {
            let n = number(value, name, example)?;
            number_rules(n, rules, name)?;
            Value::Number(whole_of(n, name, min, max, example)? as f64)
        }
        Kind::NumberOrOff { .. } | Kind::TimeOrOff if off => {
            for rule in rules {
                if let Rule::OffOnlyFor {
                    teams,
                    but,
                    label,
                    help,
                } = rule
                {
                    if let Some(role) = role.filter(|r| !teams.contains(r)) {
                        return Err(Diagnostic::error(
                            "hgs::sensor",
                            format!("`{name}` is off, but {} {but}", role.name()),
                        )
                        .with_label(*label)
                        .with_help(*help));
                    }
                }
            }
            Value::Word("off".into())
        }
        Kind::Number { min, max, unit } | Kind::NumberOrOff { min, max, unit } => {
            let v = match (fraction_of, value) {
                (Some(_), Value::Percent(p)) => *p,
                _ => number(value, name, example)?,
            };
            number_rules(v, rules, name)?;
            if let Some(of) = fraction_of {
                if !(0.0..=1.0).contains(&v) {
                    return Err(Diagnostic::error(
                        "hgs::range",
                        format!(
                            "`{name}` must be a fraction from 0 to 1{of}, found {}",
                            format_number(v)
                        ),
                    )
                    .with_label("not a fraction")
                    .with_help(format!("write {example}")));
                }
            }
            for rule in rules {
                if let Rule::AtLeast(help) = rule {
                    if !(min..=max).contains(&v) {
                        return Err(Diagnostic::error(
                            "hgs::range",
                            format!(
                                "`{name}` must be at least {}, not {}",
                                format_number(min),
                                format_number(v)
                            ),
                        )
                        .with_label("out of range")
                        .with_help(*help));
                    }
                }
            }
            let v = within(v, name, min, max, unit)?;
            if fraction_of.is_some() {
                Value::Percent(v)
            } else {
                Value::Number(v)
            }
        }
        Kind::TimeOrOff => {
            let t = number(value, name, example)?;
            if !rules.iter().any(|r| matches!(r, Rule::TimeSpan { .. })) {
                time_span(
                    t,
                    name,
                    "hgs::range",
                    "the time is a positive number of time units",
                )?;
            }
            number_rules(t, rules, name)?;
            Value::Number(within(t, name, MIN_TIME, MAX_HORIZON, "time units")?)
        }
        Kind::Level => {
            let level = match value {
                Value::Percent(p) => *p,
                other => number(other, name, example)?,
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
        Kind::Switch => Value::switch(switch(value, name, example)?),
        Kind::Choice(words) if words.iter().all(|w| w.parse::<f64>().is_ok()) => {
            // Numbers to choose from (`moves 4`): a number not listed is out of range.
            let quoted = join_quoted(words.iter().copied(), "or");
            match value {
                Value::Number(n) => match words.iter().find(|w| **w == format_number(*n)) {
                    Some(_) => Value::Number(*n),
                    None => {
                        let plain = words.join(" or ");
                        return Err(Diagnostic::error(
                            "hgs::range",
                            format!("`{name}` must be {plain}, not {}", format_number(*n)),
                        )
                        .with_label(format!("not {plain}"))
                        .with_help(format!("write {example}")));
                    }
                },
                other => return Err(kind_error(name, &quoted, other, &quoted)),
            }
        }
        Kind::Choice(words) => Value::Word(word(value, name, words)?.to_string()),
        Kind::Numbers { count, max } => {
            let v = numbers(value, name, count, example)?;
            for &n in &v {
                number_rules(n, rules, name)?;
                within(n, name, 0.0, max, "")?;
            }
            list(v)
        }
        Kind::Fractions(n) => list(fractions(value, name, n, example)?),
        Kind::Range { min, max, unit } => {
            let ends = rules.iter().find_map(|r| match r {
                Rule::Ends(a, b) => Some((*a, *b)),
                _ => None,
            });
            let (a, b) = match (value, ends) {
                (Value::Range(a, b), Some(_)) => (*a, *b),
                (Value::Range(a, b), None) if a.is_finite() && b.is_finite() && a <= b => (*a, *b),
                (other, Some((ea, eb))) => {
                    return Err(kind_error(
                        name,
                        &format!("a range `{ea} .. {eb}`"),
                        other,
                        example,
                    ))
                }
                (other, None) => {
                    return Err(kind_error(
                        name,
                        "a range `a .. b` with a ≤ b",
                        other,
                        "e.g. `10 .. 110`",
                    ))
                }
            };
            let (ea, eb) = ends.unwrap_or(("a", "b"));
            for (end, which) in [(a, ea), (b, eb)] {
                if !end.is_finite() {
                    return Err(Diagnostic::error(
                        "hgs::range",
                        format!("{which} of `{name}` is not a finite number"),
                    )
                    .with_label("too large")
                    .with_help(format!("write {example}")));
                }
                number_rules(end, rules, name)?;
                within(end, name, min, max, unit)?;
            }
            Value::Range(a, b)
        }
        Kind::Cells => Value::points_of(&cells(value, name, example)?),
        Kind::Start => match start(value, name, example)? {
            Start::Border => Value::Word("border".into()),
            Start::Random => Value::Word("random".into()),
            Start::Cells(c) => Value::points_of(&c),
        },
        Kind::Strategy => Value::Word(strategy_name(value, name, role)?.into()),
    })
}

/// The rules that judge one number, in the row's order.
fn number_rules(v: f64, rules: &[Rule], name: &str) -> Result<(), Diagnostic> {
    for rule in rules {
        match *rule {
            Rule::NotNegative(help) if v < 0.0 => return Err(negative(name, v, help)),
            Rule::NotZero {
                code,
                means,
                label,
                help,
            } if v == 0.0 => {
                return Err(
                    Diagnostic::error(code, format!("`{name}` is zero: {means}"))
                        .with_label(label)
                        .with_help(help),
                )
            }
            Rule::TimeSpan { code, help } => time_span(v, name, code, help)?,
            _ => {}
        }
    }
    Ok(())
}

/// A strategy's name that `role` may use (MODEL M8, LANGUAGE L2.2).
fn strategy_name(
    value: &Value,
    name: &str,
    role: Option<Role>,
) -> Result<&'static str, Diagnostic> {
    let names = || settings::strategies().into_iter().map(|s| s.name);
    let w = match value {
        Value::Word(w) => w.as_str(),
        other => {
            return Err(kind_error(
                name,
                "a strategy name",
                other,
                &format!("one of {}", join_quoted(names(), "or")),
            ))
        }
    };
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
    if let Some(role) = role.filter(|r| !info.teams.contains(r)) {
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
    Ok(info.name)
}

/// Copies the shared settings (rows marked `shared`, such as the negotiation benchmark's
/// incomes, waiting limit and queue, MODEL M8.6) of `from`'s strategy to every other team
/// that uses the same strategy. `only` restricts the copy to one setting.
pub(crate) fn share(s: &mut Scenario, from: Role, only: Option<&str>) {
    let Some(strategy) = s.team(from).map(|t| t.strategy.clone()) else {
        return;
    };
    let Some(info) = settings::strategy(strategy.name()) else {
        return;
    };
    let shared: Vec<(&Setting, Option<Value>)> = info
        .settings()
        .filter(|row| row.shared && only.is_none_or(|o| o == row.name))
        .map(|row| (row, row.strategy_value(&strategy)))
        .collect();
    for role in Role::ALL.into_iter().filter(|r| *r != from) {
        if let Some(team) = s
            .team_mut(role)
            .filter(|t| t.strategy.name() == strategy.name())
        {
            for (row, value) in &shared {
                row.set_strategy_value(&mut team.strategy, value.as_ref());
            }
        }
    }
}

/// Whether `setting` of the strategy `name` is one both its teams hold the same.
pub(crate) fn is_shared(name: &str, setting: &str) -> bool {
    settings::strategy(name)
        .is_some_and(|info| info.settings().any(|row| row.shared && row.name == setting))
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

/// A number that must be whole and in `min ..= max`.
fn whole_of(n: f64, name: &str, min: u64, max: u64, example: &str) -> Result<u64, Diagnostic> {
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

/// A time span: positive (else `code`, with `help`) and at least one tick.
fn time_span(t: f64, name: &str, code: &'static str, help: &str) -> Result<(), Diagnostic> {
    if t <= 0.0 {
        return Err(Diagnostic::error(
            code,
            format!("`{name}` must be positive, not {}", format_number(t)),
        )
        .with_label("not positive")
        .with_help(help.to_string()));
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
    Ok(())
}

fn switch(v: &Value, name: &str, example: &str) -> Result<bool, Diagnostic> {
    match v {
        Value::List(items) if items.is_empty() => Ok(true),
        Value::Word(w) if w == "on" || w == "true" => Ok(true),
        Value::Word(w) if w == "off" || w == "false" => Ok(false),
        other => Err(kind_error(name, "`on` or `off`", other, example)),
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

/// Cells `(x, y)`, one or more.
fn cells(v: &Value, name: &str, help: &str) -> Result<Vec<Point>, Diagnostic> {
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

fn start(v: &Value, name: &str, help: &str) -> Result<Start, Diagnostic> {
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
    use crate::model::{defaults, TeamParam, TeamSpec};

    fn team_path(role: Role, p: TeamParam) -> ParamPath {
        ParamPath::Team(role, p)
    }

    fn scenario() -> Scenario {
        crate::model::validate::blank_scenario("t")
    }

    #[test]
    fn a_hand_built_path_without_a_row_is_a_diagnostic_not_a_panic() {
        // Regression: `apply` once expected every path to have a row, and `ParamPath` is
        // public, so a library user's typo panicked.
        let mut s = scenario();
        s.hunters = Some(TeamSpec::with_defaults(Role::Hunters));
        let before = s.clone();
        // Through a constant: `settings`' test of the paths the code names rightly refuses
        // a literal typo.
        const TYPO: &str = "bogus";
        for path in [
            ParamPath::Setting(crate::model::settings::Block::Tasks, TYPO),
            team_path(Role::Hunters, TeamParam::Setting(TYPO)),
        ] {
            let e = apply(&mut s, &path, &Value::Number(1.0)).unwrap_err();
            assert_eq!(e.code, "hgs::path");
            assert!(e.message.contains("bogus"), "{}", e.message);
        }
        assert!(s == before, "a refused path leaves the scenario unchanged");
    }

    #[test]
    fn negative_speed_and_zero_speed_have_their_own_messages() {
        let mut s = scenario();
        s.hunters = Some(TeamSpec::with_defaults(Role::Hunters));
        let e = apply(
            &mut s,
            &team_path(Role::Hunters, TeamParam::Setting("speed")),
            &Value::Number(-1.0),
        )
        .unwrap_err();
        assert_eq!(e.code, "hgs::negative");
        let e = apply(
            &mut s,
            &team_path(Role::Hunters, TeamParam::Setting("speed")),
            &Value::Number(0.0),
        )
        .unwrap_err();
        assert_eq!(e.code, "hgs::speed");
    }

    #[test]
    fn renaming_a_strategy_resets_its_settings_but_naming_it_again_keeps_them() {
        let mut s = scenario();
        s.hunters = Some(TeamSpec::with_defaults(Role::Hunters));
        let strategy = team_path(Role::Hunters, TeamParam::Setting("strategy"));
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
            &team_path(Role::Gatherers, TeamParam::Setting("strategy")),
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
            &team_path(Role::Gatherers, TeamParam::Setting("strategy")),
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
            &team_path(Role::Generalists, TeamParam::Setting("count")),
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
        share(&mut s, Role::Hunters, Some("incomes"));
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
        apply(
            &mut s,
            &ParamPath::Setting(Block::Tasks, "respawn"),
            &Value::Word("off".into()),
        )
        .unwrap();
        assert!(!s.tasks.respawn);
        apply(
            &mut s,
            &ParamPath::Setting(Block::Tasks, "respawn"),
            &Value::List(vec![]),
        )
        .unwrap();
        assert!(s.tasks.respawn);
    }

    /// A value of `kind` other than the defaults, for the round trip below.
    fn another(kind: Kind) -> Option<Value> {
        let n = Value::Number;
        Some(match kind {
            Kind::Whole { min, max } if min < max => n((min + 1) as f64),
            Kind::Number { min, max, .. } | Kind::NumberOrOff { min, max, .. } => {
                n(min.max(0.0) + (max - min.max(0.0)) / 3.0)
            }
            Kind::TimeOrOff => n(123.0),
            Kind::Choice(words) => match words[words.len() - 1].parse::<f64>() {
                Ok(number) => n(number),
                Err(_) => Value::Word(words[words.len() - 1].into()),
            },
            Kind::Switch => Value::Word("off".into()),
            Kind::Range { min, .. } => Value::Range(min + 1.0, min + 2.0),
            Kind::Numbers { count, .. } => Value::List(vec![n(7.0); count]),
            Kind::Fractions(count) => Value::List(vec![n(0.25); count]),
            Kind::Cells | Kind::Start => Value::List(vec![Value::Point(1, 2), Value::Point(3, 4)]),
            _ => return None,
        })
    }

    #[test]
    fn every_rows_getter_reads_back_what_its_setter_wrote() {
        // A getter and a setter that disagree would make `--explain` (the canonical form)
        // lose or change a value; each row's default and another value go round.
        let mut checked = 0;
        for row in settings::all() {
            let roles: Vec<Role> = match row.block {
                Block::Team | Block::Strategy(_) => row.teams.to_vec(),
                _ => vec![Role::Hunters],
            };
            for role in roles {
                let mut s = scenario();
                for r in Role::ALL {
                    let mut t = TeamSpec::with_defaults(r);
                    if let Block::Strategy(name) = row.block {
                        t.set_strategy(name);
                    }
                    match r {
                        Role::Hunters => s.hunters = Some(t),
                        Role::Gatherers => s.gatherers = Some(t),
                        Role::Generalists => s.generalists = Some(t),
                    }
                }
                let Some(path) = row.path(role) else { continue };
                let get = |s: &Scenario| -> Option<Value> {
                    let t = s.team(role).unwrap();
                    match row.field {
                        Field::Scenario { get, .. } => get(s),
                        Field::Team { get, .. } => get(t),
                        Field::Strategy { get, .. } => get(&t.strategy),
                        Field::Named | Field::Experiment => None,
                    }
                };
                let values = get(&s).into_iter().chain(another(row.kind));
                for value in values {
                    let canonical = check(row, &value, "x", Some(role))
                        .unwrap_or_else(|e| panic!("{path} = {value}: {}", e.message));
                    apply(&mut s, &path, &value).unwrap();
                    assert_eq!(
                        get(&s).map(|v| v.written()),
                        Some(canonical.written()),
                        "{path} = {value}"
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 50, "{checked} round trips");
    }

    #[test]
    fn a_setting_refused_for_a_team_says_why_in_its_rows_words() {
        let mut s = scenario();
        s.hunters = Some(TeamSpec::with_defaults(Role::Hunters));
        let e = apply(
            &mut s,
            &team_path(Role::Hunters, TeamParam::Setting("coordination")),
            &Value::Number(0.5),
        )
        .unwrap_err();
        assert_eq!(e.code, "hgs::unknown-setting");
        assert!(
            e.help.unwrap().contains("hunters have none"),
            "the coordination row's own reason"
        );
        let e = apply(
            &mut s,
            &team_path(Role::Hunters, TeamParam::Setting("sensor")),
            &Value::Word("off".into()),
        )
        .unwrap_err();
        assert_eq!(e.code, "hgs::sensor");
        assert_eq!(
            e.message,
            "`hunters.sensor` is off, but hunters find tasks by sensing"
        );
    }

    #[test]
    fn huge_counts_are_out_of_range_not_truncated() {
        let mut s = scenario();
        s.hunters = Some(TeamSpec::with_defaults(Role::Hunters));
        let e = apply(
            &mut s,
            &team_path(Role::Hunters, TeamParam::Setting("count")),
            &Value::Number(1e300),
        )
        .unwrap_err();
        assert_eq!(e.code, "hgs::range");
    }
}
