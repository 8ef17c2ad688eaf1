//! The `.hgs` language (LANGUAGE L1–L3): the grammar binding ([`parser`]), the spanned syntax
//! tree ([`ast`]), lowering into [`crate::model`] with diagnostics ([`lower`]), the
//! `--explain` writer ([`explain()`]), MovingAI map files ([`movingai`]), and the entry points
//! the rest of hgsim calls: [`check_file`], [`check_source`], [`apply_set`], [`apply_sets`],
//! [`parse_value`].

// Problems travel by value as `Diagnostic` (with its label, help and related spans) on the
// error path only, where their size costs nothing that matters; boxing them would only make
// every caller unwrap a box.
#![allow(clippy::result_large_err)]

pub mod ast;
mod explain;
pub mod fmt;
mod lower;
pub mod movingai;
mod parser;

use std::path::Path;
use std::sync::Arc;

pub use explain::explain;
pub use lower::{MAX_EXTENDS_DEPTH, MAX_MAP_FILE_BYTES};
pub use parser::MAX_SYNTAX_DIAGNOSTICS;

use crate::diagnostic::{Diagnostic, Location, SourceFile, Span};
use crate::model::sweep::SetAt;
use crate::model::{ParamPath, Scenario, Value};

/// Largest `.hgs` source accepted, in bytes (1 MiB): bounds the parse tree of any input to a
/// few hundred MB at most. Larger maps belong in a MovingAI `file`.
pub const MAX_SOURCE_BYTES: usize = 1 << 20;

/// At most this many diagnostics are reported for one file; the rest are counted in one
/// last diagnostic.
pub const MAX_DIAGNOSTICS: usize = 100;
/// The code of the line that stands for the diagnostics beyond [`MAX_DIAGNOSTICS`].
pub(crate) const MORE_CODE: &str = "hgs::more";

/// The outcome of checking a scenario file.
#[derive(Debug, Clone)]
pub struct Checked {
    /// The scenario, `Some` iff no diagnostic is an error (warnings may be present).
    pub scenario: Option<Scenario>,
    /// Every problem found, errors and warnings, in the order found (the first
    /// [`MAX_DIAGNOSTICS`], then one `hgs::more` line for the rest).
    pub diagnostics: Vec<Diagnostic>,
    /// The errors and warnings beyond [`MAX_DIAGNOSTICS`], counted but not kept.
    pub hidden_errors: usize,
    pub hidden_warnings: usize,
}

impl Checked {
    fn failed(diagnostic: Diagnostic) -> Checked {
        Checked {
            scenario: None,
            diagnostics: vec![diagnostic],
            hidden_errors: 0,
            hidden_warnings: 0,
        }
    }

    /// Whether the file could not be read at all (an I/O error, exit 2 by LANGUAGE L4.7,
    /// rather than invalid input).
    pub(crate) fn is_unreadable(&self) -> bool {
        self.diagnostics.iter().any(|d| d.code == "hgs::io")
    }

    /// How many problems are errors, shown or not (issue 12: the summary once said "101
    /// errors" for 49,999).
    pub fn error_count(&self) -> usize {
        self.shown().filter(|d| d.is_error()).count() + self.hidden_errors
    }

    /// How many problems are warnings, shown or not.
    pub fn warning_count(&self) -> usize {
        self.shown().filter(|d| !d.is_error()).count() + self.hidden_warnings
    }

    /// How many problems are shown (without the `hgs::more` line).
    pub(crate) fn shown_count(&self) -> usize {
        self.shown().count()
    }

    fn shown(&self) -> impl Iterator<Item = &Diagnostic> {
        self.diagnostics.iter().filter(|d| d.code != MORE_CODE)
    }
}

/// Parses, lowers and validates a `.hgs` text (LANGUAGE L3). `base_dir` is where `file "…"`
/// paths are resolved (the directory of the `.hgs` file). Never panics: every problem, from
/// a stray byte to a sweep point that breaks a rule, is a diagnostic.
pub fn check_source(source: Arc<SourceFile>, base_dir: &Path) -> Checked {
    check_text(source, base_dir, None)
}

/// [`check_source`] of the text of the file at `own_path` (when known), so that a base
/// extending that file again is found as a cycle at once.
fn check_text(source: Arc<SourceFile>, base_dir: &Path, own_path: Option<&Path>) -> Checked {
    if source.text.len() > MAX_SOURCE_BYTES {
        return Checked::failed(
            Diagnostic::error(
                "hgs::file",
                format!(
                    "`{}` is {} bytes, more than the {} MiB a scenario file may have",
                    source.name,
                    source.text.len(),
                    MAX_SOURCE_BYTES >> 20
                ),
            )
            .with_help(
                "put large maps in a MovingAI `file \"….map\"` instead of an inline `ascii` map",
            ),
        );
    }
    let (file, mut diagnostics) = parser::parse_file(&source);
    let syntax_ok = diagnostics.is_empty();
    let (scenario, more) = lower::lower(&file, &source, base_dir, syntax_ok, own_path);
    diagnostics.extend(more);
    let ok = !diagnostics.iter().any(Diagnostic::is_error);
    let (mut hidden_errors, mut hidden_warnings) = (0, 0);
    if diagnostics.len() > MAX_DIAGNOSTICS {
        let rest = diagnostics.split_off(MAX_DIAGNOSTICS);
        let errors = rest.iter().filter(|d| d.is_error()).count();
        hidden_errors = errors;
        hidden_warnings = rest.len() - errors;
        let message = format!(
            "{} more problems ({errors} errors) are not shown",
            rest.len()
        );
        diagnostics.push(
            if errors > 0 {
                Diagnostic::error(MORE_CODE, message)
            } else {
                Diagnostic::warning(MORE_CODE, message)
            }
            .with_help("fix the problems above and check again"),
        );
    }
    Checked {
        scenario: if ok { scenario } else { None },
        diagnostics,
        hidden_errors,
        hidden_warnings,
    }
}

/// The spanned syntax tree of a text and its syntax diagnostics, for editor tooling
/// ([`crate::lsp`]), which needs to know where things are even in a file being typed.
pub fn parse(source: &Arc<SourceFile>) -> (ast::File, Vec<Diagnostic>) {
    parser::parse_file(source)
}

/// Reads and checks a `.hgs` file. The file's name in diagnostics is `path` as given;
/// `file "…"` paths are relative to its directory. An unreadable file, one larger than
/// [`MAX_SOURCE_BYTES`] or one that is not UTF-8 gives a diagnostic.
pub fn check_file(path: &Path) -> Checked {
    let name = lower::display_path(path);
    let bytes = match lower::read_limited(path, MAX_SOURCE_BYTES as u64) {
        Ok(b) => b,
        Err(lower::ReadError::Io(e)) => {
            return Checked::failed(
                Diagnostic::error("hgs::io", format!("cannot read `{name}`: {e}"))
                    .with_help("check the path and the file's permissions"),
            )
        }
        Err(lower::ReadError::TooLarge) => return Checked::failed(
            Diagnostic::error(
                "hgs::file",
                format!(
                    "`{name}` is larger than the {} MiB a scenario file may have",
                    MAX_SOURCE_BYTES >> 20
                ),
            )
            .with_help(
                "put large maps in a MovingAI `file \"….map\"` instead of an inline `ascii` map",
            ),
        ),
    };
    let text = match String::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => {
            // The lossy text equals the original up to the first bad byte, so the offset holds.
            let at = e.utf8_error().valid_up_to();
            let source = SourceFile::new(
                name.clone(),
                String::from_utf8_lossy(e.as_bytes()).into_owned(),
            );
            return Checked::failed(
                Diagnostic::error("hgs::file", format!("`{name}` is not UTF-8 text"))
                    .at(
                        Location::new(&source, Span::new(at, at + 1)),
                        "this byte is not UTF-8",
                    )
                    .with_help("`.hgs` files are UTF-8 (docs/language.md, “Lexical rules”); save the file as UTF-8"),
            );
        }
    };
    let base = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => Path::new(".").to_path_buf(),
    };
    check_text(SourceFile::new(name, text), &base, Some(path))
}

/// Parses a value in `.hgs` syntax: `0.6`, `15%`, `"s"`, `(1, 2)`, `10..110`, `nearest`,
/// `[0, 0.5]`; several values one after another (`140 140 140`, `(1,1) (2,2)`) make a list.
/// Diagnostics point into a source named `value`.
pub fn parse_value(text: &str) -> Result<Value, Diagnostic> {
    let source = SourceFile::new("value", text);
    let span = Span::new(0, text.len());
    value_in(&source, span).map_err(|mut d| d.remove(0))
}

fn value_in(source: &Arc<SourceFile>, span: Span) -> Result<Value, Vec<Diagnostic>> {
    let lits = parser::parse_values(source, span).map_err(|d| vec![d])?;
    lower::literal_values(source, &lits)
}

/// Reads one `--set PATH=VALUE` flag into a setting with its location in a source named
/// `--set` holding the flag.
fn read_flag(flag: &str) -> Result<SetAt, Vec<Diagnostic>> {
    let source = SourceFile::new("--set", flag);
    let Some(eq) = flag.find('=') else {
        return Err(vec![Diagnostic::error(
            "hgs::set",
            format!("`--set {flag}` has no `=`"),
        )
        .at(
            Location::new(&source, Span::new(0, flag.len())),
            "expected `PATH=VALUE`",
        )
        .with_help(
            "write e.g. `--set gatherers.coordination=0.6` or `--set hunters.margins=10..110`",
        )]);
    };
    let raw_path = &flag[..eq];
    let lead = raw_path.len() - raw_path.trim_start().len();
    let path_span = Span::new(lead, lead + raw_path.trim().len());
    let path = match raw_path.trim().parse::<ParamPath>() {
        Ok(p) => Ok(p),
        Err(e) => {
            let help = match e.did_you_mean() {
                Some(help) => help,
                None => "see the parameter paths in docs/language.md, “Parameter paths”, e.g. `hunters.margins.certain`"
                    .to_string(),
            };
            Err(Diagnostic::error(
                "hgs::path",
                format!("unknown parameter path `{}`", raw_path.trim()),
            )
            .at(Location::new(&source, path_span), "not a parameter")
            .with_help(help))
        }
    };
    let value_span = Span::new(eq + 1, flag.len());
    let value = if flag[eq + 1..].trim().is_empty() {
        Err(vec![Diagnostic::error(
            "hgs::set",
            format!("`--set {flag}` has no value"),
        )
        .at(
            Location::new(&source, Span::new(eq, eq + 1)),
            "a value goes after `=`",
        )
        .with_help("write e.g. `--set knowledge.decay=150`")])
    } else {
        value_in(&source, value_span)
    };
    match (path, value) {
        (Ok(p), Ok(v)) => {
            let text = &flag[eq + 1..];
            let lead = text.len() - text.trim_start().len();
            let at = Span::new(eq + 1 + lead, eq + 1 + text.trim_end().len());
            Ok((p, v, Some(Location::new(&source, at))))
        }
        (p, v) => {
            let mut diags = Vec::new();
            if let Err(d) = p {
                diags.push(d);
            }
            if let Err(ds) = v {
                diags.extend(ds);
            }
            Err(diags)
        }
    }
}

/// Applies one `hgsim run --set PATH=VALUE` flag: the value is read in `.hgs` syntax, checked
/// like the same setting in a file, then the whole scenario is checked again and the grid is
/// rebuilt if the map depends on the setting. Diagnostics point into a source named `--set`
/// holding the flag. On error the scenario is unchanged.
///
/// Cross-setting checks run after this one flag: to change settings that are only valid
/// together (e.g. `hunters.strategy=negotiation` and `gatherers.strategy=negotiation`, MODEL
/// M8.6), use [`apply_sets`], which checks once after all flags.
pub fn apply_set(scenario: &mut Scenario, flag: &str) -> Result<(), Vec<Diagnostic>> {
    apply_sets(scenario, &[flag])
}

/// Applies several `--set` flags in order and checks the scenario once, after all of them.
/// Every flag is read first, so that every malformed flag is reported. On error the scenario
/// is unchanged.
pub fn apply_sets<S: AsRef<str>>(
    scenario: &mut Scenario,
    flags: &[S],
) -> Result<(), Vec<Diagnostic>> {
    let mut sets = Vec::with_capacity(flags.len());
    let mut diags = Vec::new();
    for flag in flags {
        match read_flag(flag.as_ref()) {
            Ok(set) => sets.push(set),
            Err(ds) => diags.extend(ds),
        }
    }
    if !diags.is_empty() {
        return Err(diags);
    }
    *scenario = scenario.with_sets_at(&sets)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Role, StrategySpec};

    const SMALL: &str =
        "scenario \"s\" { map { size 20 x 20 } hunters { count 1 } gatherers { count 1 } }";

    fn small() -> Scenario {
        let c = check_source(SourceFile::new("s.hgs", SMALL), Path::new("."));
        assert!(c.diagnostics.is_empty(), "{:#?}", c.diagnostics);
        c.scenario.unwrap()
    }

    #[test]
    fn parse_value_reads_every_kind() {
        assert_eq!(parse_value("0.6").unwrap(), Value::Number(0.6));
        assert_eq!(parse_value("15%").unwrap(), Value::Percent(0.15));
        assert_eq!(parse_value("10..110").unwrap(), Value::Range(10.0, 110.0));
        assert_eq!(parse_value("(1, -2)").unwrap(), Value::Point(1, -2));
        assert_eq!(
            parse_value("random-walk").unwrap(),
            Value::Word("random-walk".into())
        );
        assert_eq!(
            parse_value("140 140 140").unwrap(),
            Value::List(vec![Value::Number(140.0); 3])
        );
        assert_eq!(
            parse_value("\"a\\\"b\"").unwrap(),
            Value::Str("a\"b".into())
        );
        let e = parse_value("(1 2)").unwrap_err();
        assert_eq!(e.message, "expected `,`, found `2`");
        assert!(parse_value("(1.5, 2)").is_err());
    }

    #[test]
    fn apply_set_changes_one_setting_and_rechecks() {
        let mut s = small();
        apply_set(&mut s, "gatherers.μ=0.6").unwrap();
        assert_eq!(s.gatherers.as_ref().unwrap().coordination, 0.6);
        apply_set(&mut s, "hunters.margins=10..110").unwrap();
        apply_set(&mut s, "knowledge.decay=150").unwrap();
        assert_eq!(s.knowledge.decay, Some(150.0));
        apply_set(&mut s, "hunters.strategy=nearest").unwrap();
        assert_eq!(s.hunters.as_ref().unwrap().strategy, StrategySpec::Nearest);
        let before = s.clone();
        let e = apply_set(&mut s, "hunters.margins.certain=500").unwrap_err();
        assert_eq!(e[0].code, "hgs::margins");
        assert_eq!(e[0].position().unwrap(), ("--set".to_string(), 1, 25));
        assert_eq!(s, before, "a refused flag changes nothing");
    }

    #[test]
    fn apply_set_names_the_flag_in_its_diagnostics() {
        let mut s = small();
        let e = apply_set(&mut s, "hunters.margin.certain=5").unwrap_err();
        assert_eq!(e[0].code, "hgs::path");
        assert_eq!(e[0].location.as_ref().unwrap().source.name, "--set");
        assert!(e[0]
            .help
            .as_deref()
            .unwrap()
            .contains("hunters.margins.certain"));
        let e = apply_set(&mut s, "gatherers.speed=fast").unwrap_err();
        assert_eq!(e[0].code, "hgs::kind");
        let e = apply_set(&mut s, "hunters.count").unwrap_err();
        assert!(e[0].message.contains("has no `=`"));
        // MODEL M2.4: gatherers may have a sensor; hunters may not go without one.
        apply_set(&mut s, "gatherers.sensor=1").unwrap();
        assert_eq!(s.team(Role::Gatherers).unwrap().sensor, Some(1.0));
        let e = apply_set(&mut s, "hunters.sensor=off").unwrap_err();
        assert_eq!(e[0].code, "hgs::sensor");
        assert!(e[0].message.contains("find tasks by sensing"), "{e:?}");
        assert_eq!(e[0].location.as_ref().unwrap().source.name, "--set");
    }

    /// The first error's help of checking `text`.
    fn first_help(text: &str) -> String {
        let checked = check_source(SourceFile::new("t.hgs", text), Path::new("."));
        let d = checked
            .diagnostics
            .iter()
            .find(|d| d.is_error())
            .expect("an error");
        d.help.clone().unwrap_or_default()
    }

    #[test]
    fn set_gatherers_mu_suggests_the_alias_not_gatherers_count() {
        // Issue 16.5: `mu` is one edit nearer `count`'s neighbours than `coordination`.
        let mut s = small();
        let e = apply_set(&mut s, "gatherers.mu=0.6").unwrap_err();
        assert_eq!(
            e[0].help.as_deref(),
            Some("did you mean `gatherers.μ` (`gatherers.coordination`)?")
        );
    }

    #[test]
    fn did_you_mean_in_a_block_offers_aliases() {
        let help = first_help(
            "scenario \"s\" { map { size 20 x 20 } hunters { count 1 } gatherers { count 1 mu 0.6 } }",
        );
        assert_eq!(help, "did you mean `μ` (`coordination`)?");
    }

    #[test]
    fn a_hunters_block_does_not_offer_the_gatherers_coordination() {
        // Before the registry, the hunters' help offered `coordination`, then refused it.
        let help = first_help(
            "scenario \"s\" { map { size 20 x 20 } hunters { count 1 coordinaton 0.6 } gatherers { count 1 } }",
        );
        assert!(
            help.starts_with("`coordination` is not a setting of hunters: only gatherers and generalists have it"),
            "{help}"
        );
        let help = first_help(
            "scenario \"s\" { map { size 20 x 20 } hunters { count 1 frobnicate 0.6 } gatherers { count 1 } }",
        );
        assert!(help.starts_with("the settings here are"), "{help}");
        assert!(
            !help.contains("coordination") && help.contains("`sensor`"),
            "{help}"
        );
    }

    #[test]
    fn generalists_capabilities_are_settings_of_their_team() {
        // MODEL M8.5: count, sensor (radius and footprint) and margins; a gatherer-like
        // generalist has the gatherers' margins and a sensor of radius 1.
        let text = "scenario \"g\" { map { size 20 x 20 } generalists { count 2 sensor 1 footprint platform margins 30 .. 40 } }";
        let checked = check_source(SourceFile::new("g.hgs", text), Path::new("."));
        assert!(checked.diagnostics.is_empty(), "{:?}", checked.diagnostics);
        let s = checked.scenario.unwrap();
        let g = s.team(Role::Generalists).unwrap();
        assert_eq!((g.count, g.sensor), (2, Some(1.0)));
        assert_eq!(g.footprint, crate::model::Footprint::Platform);
        assert_eq!((g.margins.certain, g.margins.uncertain), (30.0, 40.0));
        let mut s = s;
        let e = apply_set(&mut s, "generalists.sensor=off").unwrap_err();
        assert_eq!(
            e[0].code, "hgs::sensor",
            "generalists find tasks by sensing"
        );
    }

    #[test]
    fn a_negotiation_margin_is_swept_alone_by_its_path() {
        // The platform draws α_h and β_h each from U(0, 0.15) (issue 11): one path each.
        let mut s = small();
        apply_sets(
            &mut s,
            &[
                "hunters.strategy=negotiation",
                "gatherers.strategy=negotiation",
                "hunters.strategy.margins.alpha=0.15",
                "hunters.strategy.margins.beta=5%",
            ],
        )
        .unwrap();
        let StrategySpec::Negotiation(h) = s.team(Role::Hunters).unwrap().strategy else {
            panic!()
        };
        assert_eq!(h.margins, (0.15, 0.05));
        let StrategySpec::Negotiation(g) = s.team(Role::Gatherers).unwrap().strategy else {
            panic!()
        };
        assert_eq!(g.margins, (0.45, 0.45), "per team, not shared");
        let path: crate::model::ParamPath = "hunters.strategy.margins.alpha".parse().unwrap();
        assert_eq!(path.to_string(), "hunters.strategy.margins.alpha");
        let e = apply_set(&mut s, "hunters.strategy.margins.alpha=2").unwrap_err();
        assert_eq!(e[0].code, "hgs::range");
    }

    #[test]
    fn apply_sets_checks_once_after_all_flags() {
        let mut s = small();
        assert!(apply_set(&mut s, "hunters.strategy=negotiation").is_err());
        apply_sets(
            &mut s,
            &[
                "hunters.strategy=negotiation",
                "gatherers.strategy=negotiation",
                "hunters.strategy.wait=20",
            ],
        )
        .unwrap();
        let StrategySpec::Negotiation(g) = s.team(Role::Gatherers).unwrap().strategy else {
            panic!()
        };
        assert_eq!(
            g.wait, 20.0,
            "the waiting limit is shared (docs/model.md, “Strategies”)"
        );
    }

    #[test]
    fn explain_reads_back_as_an_equal_scenario() {
        let s = small();
        let text = explain(&s);
        let again = check_source(
            SourceFile::new("explained.hgs", text.clone()),
            Path::new("."),
        );
        assert!(
            again.diagnostics.is_empty(),
            "{text}\n{:#?}",
            again.diagnostics
        );
        assert_eq!(again.scenario.unwrap(), s, "{text}");
        assert!(text.contains("count 25"), "{text}");
        assert!(text.contains("# default"), "{text}");
    }

    #[test]
    fn a_density_explains_as_a_percentage_and_without_a_scatter_is_a_located_warning() {
        let src =
            "scenario \"s\" { map { size 20 x 20 density 12.5% scatter 400 blocks size 1 .. 2 } \
                   hunters { count 1 } gatherers { count 1 } }";
        let c = check_source(SourceFile::new("s.hgs", src), Path::new("."));
        assert!(c.diagnostics.is_empty(), "{:#?}", c.diagnostics);
        let s = c.scenario.unwrap();
        assert_eq!(s.map.density, Some(0.125));
        assert_eq!(
            s.grid.obstacle_count(),
            50,
            "the 50th cell stops the scatter: 12.5% of 400"
        );
        assert!(
            explain(&s).contains("    density 12.5%\n"),
            "{}",
            explain(&s)
        );

        let src = "scenario \"s\" { map { size 20 x 20 density 10% } hunters { count 1 } gatherers { count 1 } }";
        let c = check_source(SourceFile::new("s.hgs", src), Path::new("."));
        assert!(c.scenario.is_some(), "a warning, not an error");
        let w = &c.diagnostics[0];
        assert!(
            !w.is_error() && w.message.contains("no `scatter`"),
            "{w:#?}"
        );
        let at = w.location.as_ref().expect("located at the setting");
        assert_eq!(&src[at.span.start..at.span.end], "10%", "the value written");
    }
}
