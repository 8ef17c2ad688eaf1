//! `hgsim check --explain`: a scenario written back in `.hgs` syntax with every default filled
//! in (LANGUAGE L2.3). Reading the output again gives an equal scenario (tested), so it is
//! also the canonical form of a scenario. Settings that were not in the file are marked
//! `# default`; defaults that depend on the map, and absent settings, are comments.
//!
//! Which settings each block writes, in which order and under which name, is the settings
//! table's ([`settings::in_block`]); this file only says how each value is spelled. The map's
//! size and primitives and the experiment's statements are structure, not settings, and are
//! written here.

use std::fmt::Write;

use crate::model::param::{format_number, TeamParam};
use crate::model::settings::{self, Block};
use crate::model::{
    defaults, DistanceKind, Experiment, Footprint, MapOp, Moves, ParamPath, PlanOn, Point, Role,
    Scenario, Start, StrategySpec, Subject, TestMargin, Value,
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

fn switch(on: bool) -> String {
    if on { "on" } else { "off" }.to_string()
}

fn cells(points: &[Point]) -> String {
    let cells: Vec<String> = points.iter().map(|c| c.to_string()).collect();
    cells.join(" ")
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
            if path == ParamPath::Team(role.unwrap_or(Role::Hunters), TeamParam::Strategy) {
                self.strategy(role.expect("a team block"));
                continue;
            }
            match self.value(&path) {
                Shown::Value(v) => {
                    let text = format!("{} {v}", setting.name);
                    if self.given_in_parts(&path) {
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

    /// Whether a setting written in parts (`margins.certain`, `margins.uncertain`) was given
    /// that way: then the whole is not a default, though the file did not write it whole.
    fn given_in_parts(&self, path: &ParamPath) -> bool {
        let ParamPath::Team(role, TeamParam::Margins) = path else {
            return false;
        };
        [TeamParam::MarginsCertain, TeamParam::MarginsUncertain]
            .into_iter()
            .any(|m| {
                self.s
                    .origins
                    .get(&Subject::Param(ParamPath::Team(*role, m)))
                    .is_some()
            })
    }

    /// The scenario's value of `path` as a file writes it after the setting's name.
    fn value(&self, path: &ParamPath) -> Shown {
        let s = self.s;
        let v = |text: String| Shown::Value(text);
        match path {
            ParamPath::Seed => v(s.seed.to_string()),
            ParamPath::Horizon => v(format_number(s.horizon)),
            ParamPath::Runs => v(s.runs.to_string()),
            ParamPath::TasksCount => v(s.tasks.count.to_string()),
            ParamPath::TasksRespawn => v(switch(s.tasks.respawn)),
            ParamPath::TasksPlace if s.tasks.place.is_empty() => Shown::Nothing,
            ParamPath::TasksPlace => v(cells(&s.tasks.place)),
            ParamPath::KnowledgeDecay => match s.knowledge.decay {
                Some(d) => v(format_number(d)),
                None => Shown::Comment(
                    "no decay: knowledge is permanent (write `decay D` to let it fade)".into(),
                ),
            },
            ParamPath::KnowledgeDistance => v(match s.knowledge.distance {
                DistanceKind::Path => "path".into(),
                DistanceKind::Euclidean => "euclidean".into(),
            }),
            ParamPath::MapMoves => v(match s.map.moves {
                Moves::Four => "4".into(),
                Moves::Eight => "8".into(),
            }),
            ParamPath::MapDensity => match s.map.density {
                Some(d) => v(format!("{}%", crate::model::param::format_percent(d))),
                None => Shown::Nothing,
            },
            ParamPath::Team(role, param) => {
                let Some(t) = s.team(*role) else {
                    return Shown::Nothing;
                };
                match param {
                    TeamParam::Count => v(t.count.to_string()),
                    TeamParam::Start => v(match &t.start {
                        Start::Border => "border".into(),
                        Start::Random => "random".into(),
                        Start::Cells(c) => cells(c),
                    }),
                    TeamParam::Speed => v(format_number(t.speed)),
                    TeamParam::Sensor => v(t.sensor.map_or("off".to_string(), format_number)),
                    // Without a sensor a footprint means nothing: written only if the file
                    // gave one.
                    TeamParam::Footprint
                        if t.sensor.is_none() && t.footprint == Footprint::default() =>
                    {
                        Shown::Nothing
                    }
                    TeamParam::Footprint => v(t.footprint.name().to_string()),
                    TeamParam::Ties => v(t.ties.name().to_string()),
                    TeamParam::Margins => v(format!(
                        "{} .. {}",
                        format_number(t.margins.certain),
                        format_number(t.margins.uncertain)
                    )),
                    TeamParam::MarginsCertain => v(format_number(t.margins.certain)),
                    TeamParam::MarginsUncertain => v(format_number(t.margins.uncertain)),
                    TeamParam::Weight => v(format_number(t.weight)),
                    TeamParam::Coordination => v(format_number(t.coordination)),
                    TeamParam::Plan => v(match t.plan {
                        PlanOn::Board => "board".into(),
                        PlanOn::True => "true".into(),
                    }),
                    TeamParam::Strategy => v(t.strategy.name().to_string()),
                    TeamParam::StrategySetting(name) => self.strategy_value(&t.strategy, name),
                    TeamParam::Named(name) => match t.value(name) {
                        Some(value) => v(value.to_string()),
                        None => settings::by_path(path).map_or(Shown::Nothing, |s| {
                            Shown::Comment(format!("{name}: by default {}", s.default))
                        }),
                    },
                }
            }
        }
    }

    /// The value of the strategy setting `name` of `strategy`.
    fn strategy_value(&self, strategy: &StrategySpec, name: &str) -> Shown {
        let v = |text: String| Shown::Value(text);
        match (strategy, name) {
            (StrategySpec::RandomWalk { flight: Some(l) }, "flight") => v(format_number(*l)),
            (StrategySpec::RandomWalk { flight: None }, "flight") => {
                let g = &self.s.grid;
                let l = g.width().max(g.height()) as f64 / 4.0;
                Shown::Comment(format!(
                    "flight {}: by default the map's larger side / 4 (docs/model.md, “Strategies”)",
                    format_number(l)
                ))
            }
            (StrategySpec::Negotiation(n), "incomes") => {
                let [ih, ig, iex] = n.incomes;
                v(format!(
                    "{} {} {}",
                    format_number(ih),
                    format_number(ig),
                    format_number(iex)
                ))
            }
            (StrategySpec::Negotiation(n), "margins") => v(format!(
                "{} {}",
                format_number(n.margins.0),
                format_number(n.margins.1)
            )),
            (StrategySpec::Negotiation(n), "wait") => v(format_number(n.wait)),
            (StrategySpec::Negotiation(n), "queue") => v(n.queue.to_string()),
            (StrategySpec::Named { .. }, _) => match strategy.value(name) {
                Some(value) => v(value.to_string()),
                None => settings::strategy(strategy.name())
                    .and_then(|i| i.settings().find(|s| s.name == name))
                    .map_or(Shown::Nothing, |s| {
                        Shown::Comment(format!("{name}: by default {}", s.default))
                    }),
            },
            _ => Shown::Nothing,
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
        let path = ParamPath::Team(role, TeamParam::Strategy);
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
