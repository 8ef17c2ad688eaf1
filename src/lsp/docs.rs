//! Hover texts and completion lists, made from the settings table
//! ([`crate::model::settings`]) so that the editor says what `hgsim check` accepts.

use lsp_types::{CompletionItem, CompletionItemKind, Documentation, MarkupContent, MarkupKind};

use super::context::{Place, Word};
use crate::model::settings::{self, Block, Kind, Setting, StrategyInfo, STRATEGIES};
use crate::model::{Measure, ParamPath, Role};

/// The settings block a place is.
fn block_of(place: &Place) -> Option<(Block, Option<Role>)> {
    Some(match place {
        Place::Top | Place::Variant => return None,
        Place::Scenario => (Block::Scenario, None),
        Place::Map => (Block::Map, None),
        Place::Tasks => (Block::Tasks, None),
        Place::Knowledge => (Block::Knowledge, None),
        Place::Team(role) => (Block::Team, Some(*role)),
        Place::Strategy(role, name) => {
            (Block::Strategy(settings::strategy(name)?.name), Some(*role))
        }
        Place::Experiment => (Block::Experiment, None),
    })
}

fn teams(roles: &[Role]) -> String {
    roles
        .iter()
        .map(|r| r.name())
        .collect::<Vec<_>>()
        .join(", ")
}

/// A setting's documentation in Markdown: what it is, its kind and range, its default and
/// its parameter path.
pub(crate) fn setting_markdown(s: &Setting, role: Option<Role>) -> String {
    let mut out = format!("**`{}`**", s.name);
    if !s.aliases.is_empty() {
        let aliases: Vec<String> = s.aliases.iter().map(|a| format!("`{a}`")).collect();
        out.push_str(&format!(" (also {})", aliases.join(", ")));
    }
    out.push_str(&format!(" — a setting of {}", s.block.describe()));
    if s.block == Block::Team {
        out.push_str(&format!(" for {}", teams(s.teams)));
    }
    out.push_str(&format!("\n\n{}\n\n", s.doc));
    out.push_str(&format!(
        "- kind: {}\n- default: `{}`\n",
        s.kind.describe(),
        s.default
    ));
    let path = match role {
        Some(r) => s.path_text(r.name()),
        None => s.path_pattern(),
    };
    if let Some(path) = path {
        out.push_str(&format!("- path: `{path}`\n"));
    }
    if let Some(r) = role.filter(|&r| !s.accepted_by(r)) {
        out.push_str(&format!("\n`{}` do not take this setting.\n", r.name()));
    }
    out
}

fn strategy_markdown(s: &StrategyInfo) -> String {
    let mut out = format!(
        "**`strategy {}`** — for {}\n\n{}\n",
        s.name,
        teams(s.teams),
        s.doc
    );
    let own: Vec<String> = s
        .settings()
        .map(|x| {
            format!(
                "- `{}`: {} (default `{}`)",
                x.name,
                x.kind.describe(),
                x.default
            )
        })
        .collect();
    if !own.is_empty() {
        out.push_str(&format!(
            "\nIts settings, in `{{ … }}` after its name:\n{}\n",
            own.join("\n")
        ));
    }
    out
}

/// The hover text of `extends` (docs/language.md, "Sharing a base").
const EXTENDS_DOC: &str = "**`extends \"base.hgs\"`**: this scenario builds on a base file \
(its path relative to this file). Settings written here override the base's, one by one; a \
block written here merges into the base's block (map primitives are added after the base's); \
an `experiment` block here replaces the base's. A base may extend another (up to 16 files, no \
cycles). `hgsim check --explain` shows the merged scenario and which file gave each value.";

/// The hover text of a documented word, in Markdown.
pub fn hover(word: &Word) -> Option<String> {
    match word {
        Word::Setting { place, name } => {
            let (block, role) = block_of(place)?;
            let s = settings::lookup(block, name)?;
            Some(setting_markdown(s, role))
        }
        Word::Strategy { name, .. } => settings::strategy(name).map(strategy_markdown),
        Word::Path(text) => {
            let path: ParamPath = text.parse().ok()?;
            let s = settings::by_path(&path)?;
            let role = match path {
                ParamPath::Team(r, _) => Some(r),
                _ => None,
            };
            Some(setting_markdown(s, role))
        }
        Word::Extends => Some(EXTENDS_DOC.to_string()),
        Word::MapFile(_) | Word::BaseFile(_) => None,
    }
}

fn markdown(value: String) -> Option<Documentation> {
    Some(Documentation::MarkupContent(MarkupContent {
        kind: MarkupKind::Markdown,
        value,
    }))
}

fn keyword(label: &str, detail: &str) -> CompletionItem {
    CompletionItem {
        label: label.to_string(),
        kind: Some(CompletionItemKind::KEYWORD),
        detail: Some(detail.to_string()),
        ..CompletionItem::default()
    }
}

fn setting_item(s: &Setting, role: Option<Role>) -> CompletionItem {
    CompletionItem {
        label: s.name.to_string(),
        kind: Some(CompletionItemKind::PROPERTY),
        detail: Some(s.kind.describe()),
        documentation: markdown(setting_markdown(s, role)),
        ..CompletionItem::default()
    }
}

fn value_item(label: &str, detail: String, doc: Option<String>) -> CompletionItem {
    CompletionItem {
        label: label.to_string(),
        kind: Some(CompletionItemKind::ENUM_MEMBER),
        detail: Some(detail),
        documentation: doc.and_then(markdown),
        ..CompletionItem::default()
    }
}

/// Every parameter path `vary` and variants may name, with its setting.
fn paths() -> Vec<(String, &'static Setting, Option<Role>)> {
    let mut out = Vec::new();
    for s in settings::all() {
        match s.block {
            Block::Team | Block::Strategy(_) => {
                let roles: &[Role] = match s.block {
                    Block::Strategy(name) => settings::strategy(name).map_or(&[], |i| i.teams),
                    _ => s.teams,
                };
                for &r in roles {
                    if let Some(p) = s.path_text(r.name()) {
                        out.push((p, s, Some(r)));
                    }
                }
            }
            _ => {
                if let Some(p) = s.path_text("") {
                    out.push((p, s, None));
                }
            }
        }
    }
    out.dedup_by(|a, b| a.0 == b.0);
    out
}

/// The completions at a cursor: `place` is the block it is in, `line` the text of its line
/// before it.
pub fn completions(place: &Place, line: &str) -> Vec<CompletionItem> {
    let mut words: Vec<&str> = line.split_whitespace().collect();
    if !line.ends_with(char::is_whitespace) {
        words.pop(); // the word being typed; the editor filters by it
    }
    let before = words.last().copied();
    let mut out = Vec::new();
    match (place, before) {
        (Place::Team(role), Some("strategy")) => {
            for s in STRATEGIES.iter().filter(|s| s.teams.contains(role)) {
                out.push(value_item(
                    s.name,
                    s.doc.to_string(),
                    Some(strategy_markdown(s)),
                ));
            }
        }
        (Place::Experiment, Some("vary")) | (Place::Variant, None) => {
            for (p, s, role) in paths() {
                out.push(CompletionItem {
                    label: p,
                    kind: Some(CompletionItemKind::FIELD),
                    detail: Some(s.kind.describe()),
                    documentation: markdown(setting_markdown(s, role)),
                    ..CompletionItem::default()
                });
            }
        }
        (Place::Experiment, Some("plot" | "on")) => {
            for m in Measure::ALL {
                out.push(value_item(
                    m.name(),
                    "a measure (docs/model.md, “Measures”)".into(),
                    None,
                ));
            }
        }
        (_, Some(name)) => {
            // A value of the setting just written, where its kind lists the choices.
            let Some((block, _)) = block_of(place) else {
                return out;
            };
            let Some(s) = settings::lookup(block, name) else {
                return out;
            };
            let choices: &[&str] = match s.kind {
                Kind::Choice(words) => words,
                Kind::Switch => &["on", "off"],
                Kind::Start => &["border", "random"],
                Kind::TimeOrOff | Kind::NumberOrOff { .. } => &["off"],
                _ => &[],
            };
            for c in choices {
                out.push(value_item(c, format!("a value of `{}`", s.name), None));
            }
        }
        (_, None) => out = statements(place),
    }
    out
}

/// What may start a statement at `place`: its blocks, statements and settings.
fn statements(place: &Place) -> Vec<CompletionItem> {
    let mut out = Vec::new();
    let blocks: &[(&str, &str)] = match place {
        Place::Top => &[
            ("scenario", "the scenario: `scenario \"name\" { … }`"),
            (
                "experiment",
                "sweeps or variants and tests over the scenario",
            ),
        ],
        Place::Scenario => &[
            (
                "map",
                "the grid: size, moves and primitives (docs/language.md, “The map”)",
            ),
            ("tasks", "how many tasks and where (docs/model.md, “Tasks”)"),
            (
                "knowledge",
                "decay and distances (docs/model.md, “Tasks”, M4.1)",
            ),
            ("hunters", "the team that explores and detects tasks"),
            ("gatherers", "the team that gathers detected tasks"),
            (
                "generalists",
                "one team that hunts and gathers (docs/model.md, “Strategies”)",
            ),
        ],
        Place::Map => &[
            ("size", "`size W x H`"),
            ("wall", "`wall (x, y) to (x, y) [width N]`"),
            ("block", "`block (x, y) to (x, y)`: a filled rectangle"),
            ("room", "`room (x, y) to (x, y) door (x, y) …`"),
            ("free", "`free (x, y) to (x, y)`: carves free cells"),
            ("scatter", "`scatter N blocks size a .. b`"),
            ("file", "`file \"path.map\"`: a MovingAI map"),
            ("ascii", "`ascii \"\"\"…\"\"\"`: an inline map"),
        ],
        Place::Experiment => &[
            ("vary", "`vary PATH over [v, …]` or `over a .. b step s`"),
            ("variant", "`variant \"name\" { PATH = VALUE … }`"),
            ("test", "`test paired \"a\" > \"b\" [by D0] [on MEASURE]`"),
            ("plot", "`plot MEASURE`"),
        ],
        _ => &[],
    };
    for (label, detail) in blocks {
        out.push(keyword(label, detail));
    }
    if let Some((block, role)) = block_of(place) {
        for s in settings::in_block(block, role) {
            out.push(setting_item(s, role));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(items: &[CompletionItem]) -> Vec<&str> {
        items.iter().map(|i| i.label.as_str()).collect()
    }

    #[test]
    fn completion_offers_what_the_block_at_hand_accepts() {
        let team = labels(&completions(&Place::Team(Role::Gatherers), "    "))
            .into_iter()
            .map(String::from)
            .collect::<Vec<_>>();
        assert!(team.contains(&"coordination".to_string()), "{team:?}");
        assert!(
            team.contains(&"sensor".to_string()) && team.contains(&"footprint".to_string()),
            "gatherers may have a sensor (M2.4): {team:?}"
        );
        assert!(
            !team.contains(&"flight".to_string()),
            "not a team setting: {team:?}"
        );
        let hunters = completions(&Place::Team(Role::Hunters), "  str");
        assert!(labels(&hunters).contains(&"sensor"));
        let strategies = completions(&Place::Team(Role::Gatherers), "  strategy ");
        assert_eq!(labels(&strategies), ["eg", "nearest", "negotiation"]);
        let own = completions(
            &Place::Strategy(Role::Hunters, "random-walk".into()),
            "      ",
        );
        assert_eq!(labels(&own), ["flight"]);
        let scenario = completions(&Place::Scenario, "");
        for b in ["map", "tasks", "knowledge", "hunters", "seed", "horizon"] {
            assert!(labels(&scenario).contains(&b), "{b}");
        }
        let distance = completions(&Place::Knowledge, "  distance ");
        assert_eq!(labels(&distance), ["path", "euclidean"]);
        let vary = completions(&Place::Experiment, "  vary ");
        assert!(labels(&vary).contains(&"gatherers.coordination"));
        assert!(labels(&vary).contains(&"hunters.strategy.flight"));
        assert!(labels(&vary).contains(&"gatherers.sensor"));
        assert!(labels(&vary).contains(&"hunters.footprint"));
        assert!(!labels(&vary).contains(&"hunters.coordination"));
    }

    #[test]
    fn hover_shows_doc_kind_range_and_default_from_the_table() {
        let text = hover(&Word::Setting {
            place: Place::Team(Role::Gatherers),
            name: "μ".into(),
        })
        .unwrap();
        let s = settings::lookup(Block::Team, "coordination").unwrap();
        assert!(text.starts_with("**`coordination`**"), "{text}");
        assert!(text.contains(s.doc), "{text}");
        assert!(text.contains(&s.kind.describe()), "{text}");
        assert!(
            text.contains(&format!("- default: `{}`", s.default)),
            "{text}"
        );
        assert!(text.contains("- path: `gatherers.coordination`"), "{text}");
        let path = hover(&Word::Path("hunters.margins.certain".into())).unwrap();
        assert!(path.contains("**`margins.certain`**"), "{path}");
        let strategy = hover(&Word::Strategy {
            role: Role::Hunters,
            name: "negotiation".into(),
        })
        .unwrap();
        assert!(strategy.contains("`incomes`"), "{strategy}");
        assert_eq!(
            hover(&Word::Setting {
                place: Place::Scenario,
                name: "nonsense".into()
            }),
            None
        );
    }
}
