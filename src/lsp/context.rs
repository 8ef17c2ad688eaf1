//! What stands at a cursor in a `.hgs` text, read from the spanned syntax tree (which the
//! tolerant grammar builds even for a file being typed): the block the cursor is in, and the
//! setting name, strategy name, parameter path or map file path under it.

use crate::diagnostic::Span;
use crate::lang::ast::{
    BlockName, ExperimentStmt, File, Frame, MapStmt, ScenarioStmt, Setting, SettingsStmt, TeamStmt,
    TopItem, VariantStmt,
};
use crate::model::Role;

/// The innermost block around a cursor.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Place {
    /// Outside every block.
    Top,
    Scenario,
    Map,
    Tasks,
    Knowledge,
    Team(Role),
    /// `strategy NAME { … }` in a team block.
    Strategy(Role, String),
    Experiment,
    Variant,
}

/// A word under the cursor that has documentation.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Word {
    /// A setting's name in the block at `place`.
    Setting { place: Place, name: String },
    /// The name after `strategy`.
    Strategy { role: Role, name: String },
    /// A parameter path (`vary`, a variant's assignment).
    Path(String),
    /// The path of `file "…"` in a map block, as written.
    MapFile(String),
    /// The `extends` keyword of a scenario's header.
    Extends,
    /// The path after `extends`, as written (relative to the document).
    BaseFile(String),
}

fn inside(frame: &Frame, offset: usize) -> bool {
    let end = match frame.close {
        crate::lang::ast::Close::Brace(s) => s.start,
        crate::lang::ast::Close::Missing => usize::MAX,
    };
    frame.open.end <= offset && offset <= end
}

fn on(span: Span, offset: usize) -> bool {
    span.start <= offset && offset <= span.end
}

fn role_of(keyword: &str) -> Role {
    match keyword {
        "hunters" => Role::Hunters,
        "gatherers" => Role::Gatherers,
        _ => Role::Generalists,
    }
}

/// The block around `offset`.
pub fn place(file: &File, offset: usize) -> Place {
    locate(file, offset).0
}

/// The word with documentation at `offset`, if any.
pub fn word(file: &File, offset: usize) -> Option<Word> {
    locate(file, offset).1
}

fn setting_word(place: &Place, s: &Setting, offset: usize) -> Option<Word> {
    on(s.name.span, offset).then(|| Word::Setting {
        place: place.clone(),
        name: s.name.node.clone(),
    })
}

fn locate(file: &File, offset: usize) -> (Place, Option<Word>) {
    for item in &file.items {
        if let TopItem::Scenario(s) = item {
            if let Some(ext) = &s.extends {
                if on(ext.keyword, offset) {
                    return (Place::Top, Some(Word::Extends));
                }
                if let Some(BlockName::Str(path)) = &ext.path {
                    if on(path.span, offset) {
                        return (Place::Top, Some(Word::BaseFile(path.node.clone())));
                    }
                }
            }
        }
        match item {
            TopItem::Scenario(s) if inside(&s.frame, offset) => {
                let here = Place::Scenario;
                for stmt in &s.stmts {
                    match stmt {
                        ScenarioStmt::Setting(set) => {
                            if let Some(w) = setting_word(&here, set, offset) {
                                return (here, Some(w));
                            }
                        }
                        ScenarioStmt::Map(m) if inside(&m.frame, offset) => {
                            let here = Place::Map;
                            for stmt in &m.stmts {
                                match stmt {
                                    MapStmt::Setting(set) => {
                                        if let Some(w) = setting_word(&here, set, offset) {
                                            return (here, Some(w));
                                        }
                                    }
                                    MapStmt::File { path, .. } if on(path.span, offset) => {
                                        return (here, Some(Word::MapFile(path.node.clone())));
                                    }
                                    _ => {}
                                }
                            }
                            return (here, None);
                        }
                        ScenarioStmt::Settings(b) if inside(&b.frame, offset) => {
                            let here = if b.frame.keyword.node == "tasks" {
                                Place::Tasks
                            } else {
                                Place::Knowledge
                            };
                            for stmt in &b.stmts {
                                if let SettingsStmt::Setting(set) = stmt {
                                    if let Some(w) = setting_word(&here, set, offset) {
                                        return (here, Some(w));
                                    }
                                }
                            }
                            return (here, None);
                        }
                        ScenarioStmt::Team(t) if inside(&t.frame, offset) => {
                            let role = role_of(&t.frame.keyword.node);
                            let here = Place::Team(role);
                            for stmt in &t.stmts {
                                match stmt {
                                    TeamStmt::Setting(set) => {
                                        if let Some(w) = setting_word(&here, set, offset) {
                                            return (here, Some(w));
                                        }
                                    }
                                    TeamStmt::Strategy(st) => {
                                        if on(st.name.span, offset) || on(st.keyword, offset) {
                                            let name = st.name.node.clone();
                                            return (here, Some(Word::Strategy { role, name }));
                                        }
                                        if let Some(b) = &st.settings {
                                            if inside(&b.frame, offset) {
                                                let here =
                                                    Place::Strategy(role, st.name.node.clone());
                                                for stmt in &b.stmts {
                                                    if let SettingsStmt::Setting(set) = stmt {
                                                        if let Some(w) =
                                                            setting_word(&here, set, offset)
                                                        {
                                                            return (here, Some(w));
                                                        }
                                                    }
                                                }
                                                return (here, None);
                                            }
                                        }
                                    }
                                    _ => {}
                                }
                            }
                            return (here, None);
                        }
                        _ => {}
                    }
                }
                return (here, None);
            }
            TopItem::Experiment(e) if inside(&e.frame, offset) => {
                let here = Place::Experiment;
                for stmt in &e.stmts {
                    match stmt {
                        ExperimentStmt::Setting(set) => {
                            if let Some(w) = setting_word(&here, set, offset) {
                                return (here, Some(w));
                            }
                        }
                        ExperimentStmt::Vary(v) if on(v.path.span, offset) => {
                            return (here, Some(Word::Path(v.path.node.clone())));
                        }
                        ExperimentStmt::Variant(v) if inside(&v.frame, offset) => {
                            for set in &v.sets {
                                if let VariantStmt::Assign { path, .. } = set {
                                    if on(path.span, offset) {
                                        return (
                                            Place::Variant,
                                            Some(Word::Path(path.node.clone())),
                                        );
                                    }
                                }
                            }
                            return (Place::Variant, None);
                        }
                        _ => {}
                    }
                }
                return (here, None);
            }
            _ => {}
        }
    }
    (Place::Top, None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnostic::SourceFile;

    fn at(text: &str, marker: &str) -> (File, usize) {
        let offset = text.find(marker).unwrap();
        let (file, _) = crate::lang::parse(&SourceFile::new("t.hgs", text));
        (file, offset)
    }

    #[test]
    fn the_place_is_the_innermost_block() {
        let text = "scenario \"s\" {\n  seed 1\n  map { size 9 x 9 file \"m.map\" }\n  tasks { count 2 }\n  gatherers {\n    μ 0.5\n    strategy negotiation { wait 5 }\n    \n  }\n}\nexperiment { vary hunters.count over [1] variant \"v\" { hunters.speed = 2 } }\n";
        let (file, _) = at(text, "");
        let cases = [
            ("seed", Place::Scenario),
            ("size", Place::Map),
            ("count 2", Place::Tasks),
            ("μ", Place::Team(Role::Gatherers)),
            (
                "wait",
                Place::Strategy(Role::Gatherers, "negotiation".into()),
            ),
            ("vary", Place::Experiment),
            ("hunters.speed", Place::Variant),
        ];
        for (marker, want) in cases {
            assert_eq!(place(&file, text.find(marker).unwrap()), want, "{marker}");
        }
        let blank = text.find("    \n").unwrap() + 4;
        assert_eq!(place(&file, blank), Place::Team(Role::Gatherers));
        assert_eq!(place(&file, 0), Place::Top);
        assert_eq!(
            word(&file, text.find("μ").unwrap()),
            Some(Word::Setting {
                place: Place::Team(Role::Gatherers),
                name: "μ".into()
            })
        );
        assert_eq!(
            word(&file, text.find("negotiation").unwrap() + 3),
            Some(Word::Strategy {
                role: Role::Gatherers,
                name: "negotiation".into()
            })
        );
        assert_eq!(
            word(&file, text.find("m.map").unwrap()),
            Some(Word::MapFile("m.map".into()))
        );
        assert_eq!(
            word(&file, text.find("hunters.count").unwrap() + 9),
            Some(Word::Path("hunters.count".into()))
        );
        assert_eq!(word(&file, text.find("9 x").unwrap()), None);
    }

    #[test]
    fn an_unclosed_block_being_typed_still_has_a_place() {
        let text = "scenario \"s\" {\n  hunters {\n    count 1\n    ";
        let (file, _) = at(text, "");
        assert_eq!(place(&file, text.len()), Place::Team(Role::Hunters));
    }
}
