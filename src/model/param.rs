//! Parameter paths (LANGUAGE L2.4) and the values settings take.
//!
//! A path names one setting of a scenario, as `vary`, `variant` and `--set` write it:
//! `hunters.margins.certain`, `knowledge.decay`, `gatherers.μ`. Paths are parsed here so that
//! every user of them accepts the same spellings (Greek aliases included).

use std::fmt;
use std::str::FromStr;

use super::Role;

/// A setting of a team, as the last part of a path.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TeamParam {
    Count,
    Start,
    Speed,
    Sensor,
    /// Both radii at once, `R_c .. R_u`.
    Margins,
    MarginsCertain,
    MarginsUncertain,
    Weight,
    Coordination,
    Plan,
    Strategy,
    /// A setting of the team's strategy (`hunters.strategy.flight`).
    StrategySetting(String),
}

/// A path to one setting (LANGUAGE L2.4, plus `tasks.respawn`, `map.moves` and strategy
/// settings, which the contract's list does not forbid and sweeps need).
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ParamPath {
    Seed,
    Horizon,
    Runs,
    TasksCount,
    TasksRespawn,
    TasksPlace,
    KnowledgeDecay,
    KnowledgeDistance,
    MapMoves,
    Team(Role, TeamParam),
}

impl ParamPath {
    /// Every fixed path, for "did you mean" help and documentation.
    pub fn all_fixed() -> Vec<ParamPath> {
        let mut v = vec![
            ParamPath::Seed,
            ParamPath::Horizon,
            ParamPath::Runs,
            ParamPath::TasksCount,
            ParamPath::TasksRespawn,
            ParamPath::TasksPlace,
            ParamPath::KnowledgeDecay,
            ParamPath::KnowledgeDistance,
            ParamPath::MapMoves,
        ];
        for role in Role::ALL {
            for p in [
                TeamParam::Count,
                TeamParam::Start,
                TeamParam::Speed,
                TeamParam::Sensor,
                TeamParam::Margins,
                TeamParam::MarginsCertain,
                TeamParam::MarginsUncertain,
                TeamParam::Weight,
                TeamParam::Coordination,
                TeamParam::Plan,
                TeamParam::Strategy,
            ] {
                v.push(ParamPath::Team(role, p));
            }
        }
        v
    }
}

impl fmt::Display for ParamPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamPath::Seed => f.write_str("seed"),
            ParamPath::Horizon => f.write_str("horizon"),
            ParamPath::Runs => f.write_str("runs"),
            ParamPath::TasksCount => f.write_str("tasks.count"),
            ParamPath::TasksRespawn => f.write_str("tasks.respawn"),
            ParamPath::TasksPlace => f.write_str("tasks.place"),
            ParamPath::KnowledgeDecay => f.write_str("knowledge.decay"),
            ParamPath::KnowledgeDistance => f.write_str("knowledge.distance"),
            ParamPath::MapMoves => f.write_str("map.moves"),
            ParamPath::Team(role, p) => {
                let tail = match p {
                    TeamParam::Count => "count",
                    TeamParam::Start => "start",
                    TeamParam::Speed => "speed",
                    TeamParam::Sensor => "sensor",
                    TeamParam::Margins => "margins",
                    TeamParam::MarginsCertain => "margins.certain",
                    TeamParam::MarginsUncertain => "margins.uncertain",
                    TeamParam::Weight => "weight",
                    TeamParam::Coordination => "coordination",
                    TeamParam::Plan => "plan",
                    TeamParam::Strategy => "strategy",
                    TeamParam::StrategySetting(s) => {
                        return write!(f, "{}.strategy.{s}", role.name())
                    }
                };
                write!(f, "{}.{tail}", role.name())
            }
        }
    }
}

/// Why a path string names no setting.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown parameter path `{path}`")]
pub struct UnknownPath {
    pub path: String,
    /// The closest known path, if one is close.
    pub suggestion: Option<String>,
}

/// Greek aliases of LANGUAGE L1, applied to one path segment or setting name.
pub fn unalias(word: &str) -> &str {
    match word {
        "μ" | "µ" => "coordination",
        "ρ" => "weight",
        "τ" => "horizon",
        w => w,
    }
}

impl FromStr for ParamPath {
    type Err = UnknownPath;

    fn from_str(s: &str) -> Result<ParamPath, UnknownPath> {
        let parts: Vec<&str> = s.split('.').map(unalias).collect();
        let path = match parts.as_slice() {
            ["seed"] => Some(ParamPath::Seed),
            ["horizon"] => Some(ParamPath::Horizon),
            ["runs"] => Some(ParamPath::Runs),
            ["tasks", "count"] => Some(ParamPath::TasksCount),
            ["tasks", "respawn"] => Some(ParamPath::TasksRespawn),
            ["tasks", "place"] => Some(ParamPath::TasksPlace),
            ["knowledge", "decay"] => Some(ParamPath::KnowledgeDecay),
            ["knowledge", "distance"] => Some(ParamPath::KnowledgeDistance),
            ["map", "moves"] => Some(ParamPath::MapMoves),
            [team, rest @ ..] => {
                let role = Role::ALL.into_iter().find(|r| r.name() == *team);
                let param = match rest {
                    ["count"] => Some(TeamParam::Count),
                    ["start"] => Some(TeamParam::Start),
                    ["speed"] => Some(TeamParam::Speed),
                    ["sensor"] => Some(TeamParam::Sensor),
                    ["margins"] => Some(TeamParam::Margins),
                    ["margins", "certain"] => Some(TeamParam::MarginsCertain),
                    ["margins", "uncertain"] => Some(TeamParam::MarginsUncertain),
                    ["weight"] => Some(TeamParam::Weight),
                    ["coordination"] => Some(TeamParam::Coordination),
                    ["plan"] => Some(TeamParam::Plan),
                    ["strategy"] => Some(TeamParam::Strategy),
                    ["strategy", name] if !name.is_empty() => {
                        Some(TeamParam::StrategySetting(name.to_string()))
                    }
                    _ => None,
                };
                role.zip(param).map(|(r, p)| ParamPath::Team(r, p))
            }
            [] => None,
        };
        path.ok_or_else(|| UnknownPath {
            path: s.to_string(),
            suggestion: closest(s, ParamPath::all_fixed().iter().map(|p| p.to_string())),
        })
    }
}

/// The candidate closest to `word` by edit distance, if it is close enough to be a typo.
pub fn closest(word: &str, candidates: impl IntoIterator<Item = String>) -> Option<String> {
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
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let width = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * width];
    for i in 0..=a.len() {
        d[i * width] = i;
    }
    for (j, cell) in d.iter_mut().enumerate().take(width) {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[(i - 1) * width + j] + 1)
                .min(d[i * width + j - 1] + 1)
                .min(d[(i - 1) * width + j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[(i - 2) * width + j - 2] + 1);
            }
            d[i * width + j] = best;
        }
    }
    d[a.len() * width + b.len()]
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
pub fn format_number(n: f64) -> String {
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
pub fn format_percent(p: f64) -> String {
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
            ParamPath::Team(Role::Gatherers, TeamParam::Coordination)
        );
        assert_eq!("τ".parse::<ParamPath>().unwrap(), ParamPath::Horizon);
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
