//! `hgsim check --explain`: a scenario written back in `.hgs` syntax with every default filled
//! in (LANGUAGE L2.3). Reading the output again gives an equal scenario (tested), so it is
//! also the canonical form of a scenario. Settings that were not in the file are marked
//! `# default`; defaults that depend on the map, and absent settings, are comments.
//!
//! Which settings each block writes, in which order, under which name and with which value
//! is the settings table's: [`settings::in_block`] gives the rows, each row's field its value
//! and its `absent` what stands for a missing one; this file only lays the lines out. The map's
//! size and primitives and the experiment's statements are structure, not settings, and are
//! written here.

use std::fmt::Write;

use crate::model::param::{format_number, TeamParam};
use crate::model::settings::{self, Absent, Block, Field, Kind, Setting};
use crate::model::{
    defaults, Experiment, MapOp, ParamPath, Role, Scenario, Subject, TestMargin, Value,
};

/// The scenario (and its experiment) in `.hgs` syntax, every setting written out.
pub fn explain(s: &Scenario) -> String {
    let mut w = Writer {
        out: String::new(),
        s,
        tag: None,
    };
    w.scenario();
    w.out
}

struct Writer<'a> {
    out: String,
    s: &'a Scenario,
    /// The base that gave what the next line writes, said at its end (`# from BASE`).
    tag: Option<String>,
}

fn string(text: &str) -> String {
    Value::Str(text.to_string()).to_string()
}

/// What `--explain` writes for one setting.
enum Shown {
    /// The value, after the setting's name.
    Value(String),
    /// A comment in its place (a default that depends on the map, an absent setting).
    Comment(String),
    /// Nothing (an empty list).
    Nothing,
}

impl Writer<'_> {
    fn line(&mut self, indent: usize, text: &str) {
        let line = format!("{:indent$}{text}", "", indent = indent * 2);
        match self.tag.take() {
            Some(base) => writeln!(self.out, "{line:<36} # from {base}"),
            None => writeln!(self.out, "{line}"),
        }
        .ok();
    }

    /// A setting line, marked `# default` (in one column) when the file did not give it, or
    /// `# from BASE` when a base of the file gave it (docs/language.md, "Sharing a base").
    fn setting(&mut self, indent: usize, path: &ParamPath, text: String) {
        let subject = Subject::Param(path.clone());
        let given = self.s.origins.get(&subject).is_some();
        self.tag = self.base_of(&subject);
        match self.tag {
            Some(_) => self.line(indent, &text),
            None => self.maybe_default(indent, text, !given),
        }
    }

    /// The base file that wrote `subject`, when that is not the file itself.
    fn base_of(&self, subject: &Subject) -> Option<String> {
        let own = self.s.origins.get(&Subject::Scenario)?;
        let at = self.s.origins.get(subject)?;
        (at.source.name != own.source.name).then(|| at.source.name.clone())
    }

    fn maybe_default(&mut self, indent: usize, text: String, default: bool) {
        if default {
            let line = format!("{:indent$}{text}", "", indent = indent * 2);
            let _ = writeln!(self.out, "{line:<36} # default");
        } else {
            self.line(indent, &text);
        }
    }

    /// The settings of `block` (for a team, those `role` accepts) in the table's order, each
    /// as its name and the scenario's value, or as the comment that stands for it.
    fn block_settings(&mut self, indent: usize, block: Block, role: Option<Role>) {
        for setting in settings::in_block(block, role) {
            let Some(path) = setting.path(role.unwrap_or(Role::Hunters)) else {
                continue;
            };
            if setting.kind == Kind::Strategy {
                self.strategy(role.expect("a team block"));
                continue;
            }
            match self.value(setting, role) {
                Shown::Value(v) => {
                    let text = format!("{} {v}", setting.name);
                    if self.given_in_parts(setting, role) {
                        self.line(indent, &text);
                    } else {
                        self.setting(indent, &path, text);
                    }
                }
                Shown::Comment(c) => self.line(indent, &format!("# {c}")),
                Shown::Nothing => {}
            }
        }
    }

    /// Whether a setting written in parts (`margins.certain`, `margins.uncertain`: the rows
    /// reached by path only whose names extend its name) was given that way: then the whole
    /// is not a default, though the file did not write it whole.
    fn given_in_parts(&self, whole: &Setting, role: Option<Role>) -> bool {
        let prefix = format!("{}.", whole.name);
        settings::all()
            .filter(|part| {
                part.block == whole.block && !part.in_block && part.name.starts_with(&prefix)
            })
            .filter_map(|part| part.path(role.unwrap_or(Role::Hunters)))
            .any(|path| self.s.origins.get(&Subject::Param(path)).is_some())
    }

    /// The scenario's value of `setting` as a file writes it after the setting's name, read
    /// through the setting's field; the row says what stands for a missing value.
    fn value(&self, setting: &Setting, role: Option<Role>) -> Shown {
        let s = self.s;
        let team = role.and_then(|r| s.team(r));
        let got = match setting.field {
            Field::Scenario { get, .. } => get(s),
            Field::Team { get, .. } => match team {
                Some(t) => get(t),
                None => return Shown::Nothing,
            },
            Field::Strategy { get, .. } => match team {
                Some(t) => get(&t.strategy),
                None => return Shown::Nothing,
            },
            Field::Named => match (team, setting.block) {
                (Some(t), Block::Strategy(_)) => t.strategy.value(setting.name).cloned(),
                (Some(t), _) => t.value(setting.name).cloned(),
                (None, _) => return Shown::Nothing,
            },
            Field::Experiment => return Shown::Nothing,
        };
        match (got, setting.absent) {
            (Some(value), _) => Shown::Value(value.written()),
            (None, Absent::Omitted) => Shown::Nothing,
            (None, Absent::Comment(c)) => Shown::Comment(c.to_string()),
            (None, Absent::Default) => {
                Shown::Comment(format!("{}: by default {}", setting.name, setting.default))
            }
            (None, Absent::Computed(comment)) => Shown::Comment(comment(s)),
        }
    }

    fn scenario(&mut self) {
        let s = self.s;
        self.line(
            0,
            &format!(
                "# {}: every setting written out by `hgsim check --explain`;",
                string(&s.name)
            ),
        );
        self.line(
            0,
            "# `# default` marks what the file left to its default (docs/language.md, “Structure”).",
        );
        self.line(0, &format!("scenario {} {{", string(&s.name)));
        self.block_settings(1, Block::Scenario, None);
        self.out.push('\n');
        self.map();
        for block in [Block::Tasks, Block::Knowledge] {
            self.out.push('\n');
            self.line(1, &format!("{} {{", block.word()));
            self.block_settings(2, block, None);
            self.line(1, "}");
        }
        for team in s.teams() {
            self.out.push('\n');
            self.line(1, &format!("{} {{", team.role.name()));
            self.block_settings(2, Block::Team, Some(team.role));
            self.line(1, "}");
        }
        self.line(0, "}");
        if let Some(e) = &s.experiment {
            self.out.push('\n');
            self.tag = self.base_of(&Subject::Experiment);
            self.experiment(e);
        }
    }

    fn map(&mut self) {
        let s = self.s;
        self.line(1, "map {");
        match s.map.size {
            Some((w, h)) => self.line(2, &format!("size {w} x {h}")),
            None => self.line(
                2,
                &format!(
                    "# size {} x {}, from the first map below",
                    s.grid.width(),
                    s.grid.height()
                ),
            ),
        }
        self.block_settings(2, Block::Map, None);
        for (i, op) in s.map.ops.iter().enumerate() {
            self.tag = self.base_of(&Subject::MapOp(i));
            match op {
                MapOp::Wall { from, to, width } if *width == 1 => {
                    self.line(2, &format!("wall {from} to {to}"))
                }
                MapOp::Wall { from, to, width } => {
                    self.line(2, &format!("wall {from} to {to} width {width}"))
                }
                MapOp::Block { from, to } => self.line(2, &format!("block {from} to {to}")),
                MapOp::Free { from, to } => self.line(2, &format!("free {from} to {to}")),
                MapOp::Room { from, to, doors } => {
                    let mut text = format!("room {from} to {to}");
                    for d in doors {
                        let _ = write!(text, " door {d}");
                    }
                    self.line(2, &text);
                }
                MapOp::Scatter { count, min, max } => {
                    self.line(2, &format!("scatter {count} blocks size {min} .. {max}"))
                }
                MapOp::File { path, .. } => {
                    let p = path.to_string_lossy();
                    self.line(2, &format!("file {}", string(&p)));
                }
                MapOp::Ascii { grid } => {
                    self.line(2, "ascii \"\"\"");
                    for y in 0..grid.height() {
                        let row: String = (0..grid.width())
                            .map(|x| {
                                let p = crate::model::Point::new(x as i64, y as i64);
                                if grid.is_free_at(p) {
                                    '.'
                                } else {
                                    '@'
                                }
                            })
                            .collect();
                        self.line(3, &row);
                    }
                    self.line(2, "\"\"\"");
                }
            }
        }
        self.line(1, "}");
    }

    /// `strategy NAME`, or `strategy NAME { … }` with its settings when it has any.
    fn strategy(&mut self, role: Role) {
        let strategy = &self.s.team(role).expect("a team block").strategy;
        let name = strategy.name();
        let path = ParamPath::Team(role, TeamParam::Setting("strategy"));
        let has_settings = settings::strategy(name).is_some_and(|i| i.settings().next().is_some());
        if !has_settings {
            self.setting(2, &path, format!("strategy {name}"));
            return;
        }
        self.line(2, &format!("strategy {name} {{"));
        self.block_settings(3, Block::Strategy(name), Some(role));
        self.line(2, "}");
    }

    /// The experiment's value of its setting `name`, and whether it is the default (the
    /// experiment's settings have no paths, so they are named by the table's names).
    fn experiment_value(&self, e: &Experiment, name: &str) -> (Shown, bool) {
        match name {
            "runs" => match e.runs {
                Some(r) => (Shown::Value(r.to_string()), false),
                None => (
                    Shown::Comment(format!("runs: the scenario's ({})", self.s.runs)),
                    false,
                ),
            },
            "alpha" => (
                Shown::Value(format_number(e.alpha)),
                e.alpha == defaults::ALPHA,
            ),
            _ => (Shown::Nothing, false),
        }
    }

    fn experiment(&mut self, e: &Experiment) {
        self.line(0, "experiment {");
        for setting in settings::in_block(Block::Experiment, None) {
            match self.experiment_value(e, setting.name) {
                (Shown::Value(v), default) => {
                    self.maybe_default(1, format!("{} {v}", setting.name), default)
                }
                (Shown::Comment(c), _) => self.line(1, &format!("# {c}")),
                (Shown::Nothing, _) => {}
            }
        }
        for v in &e.varies {
            self.line(
                1,
                &format!("vary {} over {}", v.path, Value::List(v.values.clone())),
            );
        }
        for v in &e.variants {
            let sets: Vec<String> = v
                .sets
                .iter()
                .map(|(p, val)| format!("{p} = {val}"))
                .collect();
            if sets.is_empty() {
                self.line(1, &format!("variant {} {{ }}", string(&v.name)));
            } else {
                self.line(
                    1,
                    &format!("variant {} {{ {} }}", string(&v.name), sets.join("  ")),
                );
            }
        }
        for t in &e.tests {
            let op = match t.alternative {
                crate::model::Alternative::Greater => ">",
                crate::model::Alternative::Less => "<",
                crate::model::Alternative::TwoSided => "!=",
            };
            let by = match t.margin {
                TestMargin::Absolute(d) => format_number(d),
                TestMargin::FractionOfBaseline(f) => Value::Percent(f).to_string(),
            };
            self.line(
                1,
                &format!(
                    "test paired {} {op} {} by {by} on {}",
                    string(&t.a),
                    string(&t.b),
                    t.measure.name()
                ),
            );
        }
        for p in &e.plots {
            self.line(1, &format!("plot {}", p.measure.name()));
        }
        self.line(0, "}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_experiment_setting_of_the_table_is_written() {
        // A row added to the table's experiment block and not taught here would vanish from
        // `--explain` (and from the canonical form) without this.
        let s = crate::model::validate::blank_scenario("");
        let w = Writer {
            out: String::new(),
            s: &s,
            tag: None,
        };
        let e = Experiment {
            runs: None,
            varies: Vec::new(),
            variants: Vec::new(),
            tests: Vec::new(),
            plots: Vec::new(),
            alpha: defaults::ALPHA,
        };
        for setting in settings::in_block(Block::Experiment, None) {
            let (shown, _) = w.experiment_value(&e, setting.name);
            assert!(!matches!(shown, Shown::Nothing), "{}", setting.name);
        }
    }
}
