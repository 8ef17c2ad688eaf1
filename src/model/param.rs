//! Parameter paths (LANGUAGE L2.4) and the values settings take.
//!
//! A path names one setting of a scenario, as `vary`, `variant` and `--set` write it:
//! `hunters.margins.certain`, `knowledge.decay`, `gatherers.μ`. Paths are parsed here so that
//! every user of them accepts the same spellings (Greek aliases included).

use std::fmt;
use std::str::FromStr;

use super::settings::{self, Block, Target, SETTINGS};
use super::{Point, Role};

/// A setting of a team, as the last part of a path.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TeamParam {
    /// A team setting: the name of its row in the settings table (`count`, `margins.certain`,
    /// `strategy`). The row says how its value is checked and where it is kept (a typed field
    /// of `TeamSpec`, or by name in `TeamSpec::named`), so a new team setting needs no variant.
    Setting(&'static str),
    /// A setting of the team's strategy (`hunters.strategy.flight`).
    StrategySetting(String),
}

/// A path to one setting (LANGUAGE L2.4, plus `tasks.respawn`, `map.moves`, `map.density` and strategy
/// settings, which the contract's list does not forbid and sweeps need).
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ParamPath {
    /// A setting outside the teams: its row's block and name (`Tasks`, `count` is
    /// `tasks.count`), so a new setting needs no variant.
    Setting(Block, &'static str),
    Team(Role, TeamParam),
}

impl ParamPath {
    /// Every path a team accepts (and every scenario-wide path), in the settings registry's
    /// order: for "did you mean" help and documentation. Strategy settings are not listed.
    pub(crate) fn all_fixed() -> Vec<ParamPath> {
        let mut v = Vec::new();
        for s in SETTINGS {
            match &s.target {
                Target::Fixed => v.push(ParamPath::Setting(s.block, s.name)),
                Target::Team => {
                    for role in Role::ALL.into_iter().filter(|r| s.teams.contains(r)) {
                        v.push(ParamPath::Team(role, TeamParam::Setting(s.name)));
                    }
                }
                Target::StrategySetting | Target::None => {}
            }
        }
        v
    }
}

impl fmt::Display for ParamPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let ParamPath::Team(role, TeamParam::StrategySetting(name)) = self {
            return write!(f, "{}.strategy.{name}", role.name());
        }
        let team = match self {
            ParamPath::Team(role, _) => role.name(),
            _ => "",
        };
        let text = settings::by_path(self).and_then(|setting| setting.path_text(team));
        match (text, self) {
            (Some(text), _) => f.write_str(&text),
            // A path built by hand with no row (parsed paths always have one): its words as
            // given, so that the diagnostic refusing it can name it.
            (None, ParamPath::Setting(block, name)) if *block == Block::Scenario => {
                f.write_str(name)
            }
            (None, ParamPath::Setting(block, name)) => write!(f, "{}.{name}", block.word()),
            (None, ParamPath::Team(_, TeamParam::Setting(name))) => write!(f, "{team}.{name}"),
            (None, ParamPath::Team(_, TeamParam::StrategySetting(name))) => {
                write!(f, "{team}.strategy.{name}")
            }
        }
    }
}

/// Why a path string names no setting.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown parameter path `{path}`")]
pub struct UnknownPath {
    pub path: String,
    /// The closest known path, if one is close, in its canonical spelling.
    pub suggestion: Option<String>,
    /// When the typo is closest to an alias (`gatherers.mu` to `gatherers.μ`), that spelling.
    pub alias: Option<String>,
}

impl UnknownPath {
    /// The "did you mean" help, if there is a close path.
    pub(crate) fn did_you_mean(&self) -> Option<String> {
        let c = self.suggestion.as_ref()?;
        Some(match &self.alias {
            Some(a) => format!("did you mean `{a}` (`{c}`)?"),
            None => format!("did you mean `{c}`?"),
        })
    }
}

/// Greek aliases of LANGUAGE L1, applied to one path segment or setting name (the aliases
/// are declared in the settings registry).
pub(crate) fn unalias(word: &str) -> &str {
    settings::unalias(word)
}

impl FromStr for ParamPath {
    type Err = UnknownPath;

    fn from_str(s: &str) -> Result<ParamPath, UnknownPath> {
        let parts: Vec<&str> = s.split('.').map(unalias).collect();
        let joined = parts.join(".");
        let role = parts
            .first()
            .and_then(|team| Role::ALL.into_iter().find(|r| r.name() == *team));
        let path = match (role, &parts[..]) {
            // `TEAM.strategy.NAME`, or a path-only part of one (`margins.alpha`).
            (Some(role), [_, "strategy", name @ ..])
                if !name.is_empty() && name.iter().all(|n| !n.is_empty()) =>
            {
                Some(ParamPath::Team(
                    role,
                    TeamParam::StrategySetting(name.join(".")),
                ))
            }
            (Some(role), [_, rest @ ..]) => {
                let tail = rest.join(".");
                SETTINGS.iter().find_map(|st| match &st.target {
                    Target::Team if st.name == tail => {
                        Some(ParamPath::Team(role, TeamParam::Setting(st.name)))
                    }
                    _ => None,
                })
            }
            _ => SETTINGS.iter().find_map(|st| match &st.target {
                Target::Fixed if st.path_text("").as_deref() == Some(joined.as_str()) => {
                    Some(ParamPath::Setting(st.block, st.name))
                }
                _ => None,
            }),
        };
        path.ok_or_else(|| suggest_path(s))
    }
}

/// The closest path to `typo`, among every path in its canonical spelling and with its
/// aliases, Latin spellings included (`gatherers.mu` is closest to `gatherers.μ`, which is
/// `gatherers.coordination`).
fn suggest_path(typo: &str) -> UnknownPath {
    let limit = (typo.chars().count() / 3).max(1);
    // (distance, canonical, alias shown)
    let mut best: Option<(usize, String, Option<String>)> = None;
    for path in ParamPath::all_fixed() {
        let canonical = path.to_string();
        let setting = settings::by_path(&path).expect("listed paths have rows");
        let prefix = canonical
            .strip_suffix(setting.name)
            .expect("a path ends with its setting's name");
        for (spelling, alias) in setting.spellings() {
            if !settings::comparable(typo, &format!("{prefix}{spelling}")) {
                continue;
            }
            let d = edit_distance(typo, &format!("{prefix}{spelling}"));
            let better = best
                .as_ref()
                .is_none_or(|(bd, bc, _)| d < *bd || (d == *bd && canonical < *bc));
            if d <= limit && better {
                best = Some((d, canonical.clone(), alias.map(|a| format!("{prefix}{a}"))));
            }
        }
    }
    UnknownPath {
        path: typo.to_string(),
        suggestion: best.as_ref().map(|b| b.1.clone()),
        alias: best.and_then(|b| b.2),
    }
}

/// The candidate closest to `word` by edit distance, if it is close enough to be a typo.
pub(crate) fn closest(word: &str, candidates: impl IntoIterator<Item = String>) -> Option<String> {
    let limit = (word.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (edit_distance(word, &c), c))
        .filter(|(d, _)| *d <= limit)
        .min_by(|a, b| a.0.cmp(&b.0).then_with(|| a.1.cmp(&b.1)))
        .map(|(_, c)| c)
}

/// Edit distance over characters where swapping two neighbours counts as one edit (the
/// optimal-string-alignment distance), so that `spede` is one edit from `speed`.
pub(crate) fn edit_distance(a: &str, b: &str) -> usize {
    strsim::osa_distance(a, b)
}

/// A value as written in a file or a flag, before it is checked against a setting.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// `12`, `0.4`, `1e-3`, `-2`. The text is kept for messages and `--explain`.
    Number(f64),
    /// `15%`, stored as the fraction 0.15.
    Percent(f64),
    /// `"…"` with escapes resolved.
    Str(String),
    /// `(x, y)`.
    Point(i64, i64),
    /// `a .. b`.
    Range(f64, f64),
    /// A bare word: `border`, `eg`, `random-walk`, `path`.
    Word(String),
    /// Several values: `[a, b]` or values written one after another (`(1,1) (2,2)`).
    List(Vec<Value>),
}

impl Value {
    /// What kind of value this is, in the user's words ("a number", "a word", …).
    pub fn kind(&self) -> &'static str {
        match self {
            Value::Number(_) => "a number",
            Value::Percent(_) => "a percentage",
            Value::Str(_) => "a string",
            Value::Point(..) => "a point",
            Value::Range(..) => "a range",
            Value::Word(_) => "a word",
            Value::List(_) => "a list",
        }
    }
}

/// Readers of values in the canonical form a setting's check gives them (`super::set::check`),
/// for the rows' setters, and writers of typed fields back into values, for their getters.
impl Value {
    /// The number of a checked number, fraction or level (a percentage as its fraction).
    pub(crate) fn number(&self) -> f64 {
        match self {
            Value::Number(n) | Value::Percent(n) => *n,
            _ => f64::NAN,
        }
    }

    /// The numbers of a checked list of numbers (one number alone is a list of one).
    pub(crate) fn numbers(&self) -> Vec<f64> {
        match self {
            Value::List(items) => items.iter().map(Value::number).collect(),
            one => vec![one.number()],
        }
    }

    /// A checked number-or-`off`: `None` for `off`.
    pub(crate) fn number_or_off(&self) -> Option<f64> {
        match self {
            Value::Word(_) => None,
            other => Some(other.number()),
        }
    }

    /// The word of a checked choice or switch; empty for anything else.
    pub(crate) fn word(&self) -> &str {
        match self {
            Value::Word(w) => w,
            _ => "",
        }
    }

    /// The cells of a checked list of points (one point alone is a list of one).
    pub(crate) fn points(&self) -> Vec<Point> {
        let point = |v: &Value| match v {
            Value::Point(x, y) => Some(Point::new(*x, *y)),
            _ => None,
        };
        match self {
            Value::List(items) => items.iter().filter_map(point).collect(),
            one => point(one).into_iter().collect(),
        }
    }

    /// `on` or `off`.
    pub(crate) fn switch(on: bool) -> Value {
        Value::Word(if on { "on" } else { "off" }.into())
    }

    /// Cells as a list of points.
    pub(crate) fn points_of(cells: &[Point]) -> Value {
        Value::List(cells.iter().map(|c| Value::Point(c.x, c.y)).collect())
    }

    /// Numbers as a list.
    pub(crate) fn numbers_of(numbers: &[f64]) -> Value {
        Value::List(numbers.iter().copied().map(Value::Number).collect())
    }

    /// The value as a block writes it after the setting's name: a list's items one after
    /// another (`140 140 140`, `(1, 2) (3, 4)`), anything else as it reads back.
    pub(crate) fn written(&self) -> String {
        match self {
            Value::List(items) => items
                .iter()
                .map(Value::to_string)
                .collect::<Vec<_>>()
                .join(" "),
            other => other.to_string(),
        }
    }
}

impl fmt::Display for Value {
    /// Writes the value back in `.hgs` syntax.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Number(n) => write!(f, "{}", format_number(*n)),
            Value::Percent(p) => write!(f, "{}%", format_percent(*p)),
            Value::Str(s) => {
                f.write_str("\"")?;
                for c in s.chars() {
                    match c {
                        '"' => f.write_str("\\\"")?,
                        '\\' => f.write_str("\\\\")?,
                        c => write!(f, "{c}")?,
                    }
                }
                f.write_str("\"")
            }
            Value::Point(x, y) => write!(f, "({x}, {y})"),
            Value::Range(a, b) => write!(f, "{} .. {}", format_number(*a), format_number(*b)),
            Value::Word(w) => f.write_str(w),
            Value::List(items) => {
                f.write_str("[")?;
                for (i, v) in items.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{v}")?;
                }
                f.write_str("]")
            }
        }
    }
}

/// Formats a number the shortest way that reads back the same (`0.4`, `1000`, `1e-7`).
pub(crate) fn format_number(n: f64) -> String {
    if n == n.trunc() && n.abs() < 1e15 {
        format!("{}", n as i64)
    } else if n.is_finite() && n.abs() >= 1e15 {
        // `1e300`, not three hundred digits; Rust's `{:e}` is shortest and reads back.
        format!("{n:e}")
    } else {
        format!("{n}")
    }
}

/// Formats a fraction as a percentage that reads back (divided by 100) as the same fraction:
/// `0.15` → `15`, `0.333` → `33.3`.
pub(crate) fn format_percent(p: f64) -> String {
    let x = p * 100.0;
    if !x.is_finite() {
        return format!("{x}");
    }
    for precision in 0..=17 {
        let s = format!("{x:.precision$}");
        if s.parse::<f64>().is_ok_and(|v| v / 100.0 == p) {
            return s;
        }
    }
    // Some fractions (1/3) have no decimal d with d / 100 == p at x itself: try the shortest
    // forms of the neighbouring doubles.
    for step in 1..=4u64 {
        for candidate in [
            f64::from_bits(x.to_bits() + step),
            f64::from_bits(x.to_bits() - step),
        ] {
            let s = format!("{candidate}");
            if s.parse::<f64>().is_ok_and(|v| v / 100.0 == p) {
                return s;
            }
        }
    }
    format!("{x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_round_trip_and_accept_greek_aliases() {
        for p in ParamPath::all_fixed() {
            let s = p.to_string();
            assert_eq!(s.parse::<ParamPath>().unwrap(), p, "{s}");
        }
        assert_eq!(
            "gatherers.μ".parse::<ParamPath>().unwrap(),
            ParamPath::Team(Role::Gatherers, TeamParam::Setting("coordination"))
        );
        assert_eq!(
            "τ".parse::<ParamPath>().unwrap(),
            ParamPath::Setting(Block::Scenario, "horizon")
        );
        assert_eq!(
            "hunters.strategy.flight".parse::<ParamPath>().unwrap(),
            ParamPath::Team(Role::Hunters, TeamParam::StrategySetting("flight".into()))
        );
    }

    #[test]
    fn unknown_paths_suggest_the_closest() {
        let e = "hunters.margin.certain".parse::<ParamPath>().unwrap_err();
        assert_eq!(e.suggestion.as_deref(), Some("hunters.margins.certain"));
        let e = "nothing.like.it.at.all".parse::<ParamPath>().unwrap_err();
        assert_eq!(e.suggestion, None);
    }

    #[test]
    fn an_ascii_spelling_of_a_greek_alias_suggests_the_alias_not_another_setting() {
        // Before the registry, `gatherers.mu` suggested `gatherers.count` (issue 16.5).
        let e = "gatherers.mu".parse::<ParamPath>().unwrap_err();
        assert_eq!(e.suggestion.as_deref(), Some("gatherers.coordination"));
        assert_eq!(e.alias.as_deref(), Some("gatherers.μ"));
        assert_eq!(
            e.did_you_mean().as_deref(),
            Some("did you mean `gatherers.μ` (`gatherers.coordination`)?")
        );
        // A plain typo of the canonical name still suggests the name alone.
        let e = "gatherers.coordinaton".parse::<ParamPath>().unwrap_err();
        assert_eq!(
            e.did_you_mean().as_deref(),
            Some("did you mean `gatherers.coordination`?")
        );
    }

    #[test]
    fn a_swap_of_neighbours_is_one_edit() {
        assert_eq!(edit_distance("spede", "speed"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(
            closest("cuont", ["count".to_string(), "start".to_string()]).as_deref(),
            Some("count")
        );
    }

    #[test]
    fn values_print_in_file_syntax() {
        assert_eq!(Value::Percent(0.15).to_string(), "15%");
        for p in [0.333, 0.07, 0.125, 0.15, 0.3, 0.12345678901234] {
            let text = format_percent(p);
            assert_eq!(text.parse::<f64>().unwrap() / 100.0, p, "{text}");
        }
        assert_eq!(Value::Range(10.0, 110.0).to_string(), "10 .. 110");
        assert_eq!(format_number(1e300), "1e300");
        assert_eq!(format_number(-2.5), "-2.5");
        assert_eq!(format_number(1e300).parse::<f64>().unwrap(), 1e300);
        assert_eq!(Value::Str("a\"b".into()).to_string(), "\"a\\\"b\"");
    }
}
