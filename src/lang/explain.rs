//! `hgsim check --explain`: a scenario written back in `.hgs` syntax with every default filled
//! in (LANGUAGE L2.3). Reading the output again gives an equal scenario (tested), so it is
//! also the canonical form of a scenario. Settings that were not in the file are marked
//! `# default`; defaults that depend on the map, and absent settings, are comments.

use std::fmt::Write;

use crate::model::param::{format_number, TeamParam};
use crate::model::{
    defaults, DistanceKind, Experiment, Footprint, MapOp, Moves, ParamPath, PlanOn, Role, Scenario,
    Start, StrategySpec, Subject, TeamSpec, TestMargin, Value,
};

/// The scenario (and its experiment) in `.hgs` syntax, every setting written out.
pub fn explain(s: &Scenario) -> String {
    let mut w = Writer {
        out: String::new(),
        s,
    };
    w.scenario();
    w.out
}

struct Writer<'a> {
    out: String,
    s: &'a Scenario,
}

fn string(text: &str) -> String {
    Value::Str(text.to_string()).to_string()
}

impl Writer<'_> {
    fn line(&mut self, indent: usize, text: &str) {
        let _ = writeln!(self.out, "{:indent$}{text}", "", indent = indent * 2);
    }

    /// A setting line, marked `# default` (in one column) when the file did not give it.
    fn setting(&mut self, indent: usize, path: &ParamPath, text: String) {
        let given = self.s.origins.get(&Subject::Param(path.clone())).is_some();
        self.maybe_default(indent, text, !given);
    }

    fn maybe_default(&mut self, indent: usize, text: String, default: bool) {
        if default {
            let line = format!("{:indent$}{text}", "", indent = indent * 2);
            let _ = writeln!(self.out, "{line:<36} # default");
        } else {
            self.line(indent, &text);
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
        self.setting(1, &ParamPath::Seed, format!("seed {}", s.seed));
        self.setting(
            1,
            &ParamPath::Horizon,
            format!("horizon {}", format_number(s.horizon)),
        );
        self.setting(1, &ParamPath::Runs, format!("runs {}", s.runs));
        self.out.push('\n');
        self.map();
        self.out.push('\n');
        self.line(1, "tasks {");
        self.setting(
            2,
            &ParamPath::TasksCount,
            format!("count {}", s.tasks.count),
        );
        let respawn = if s.tasks.respawn {
            "respawn on"
        } else {
            "respawn off"
        };
        self.setting(2, &ParamPath::TasksRespawn, respawn.to_string());
        if !s.tasks.place.is_empty() {
            let cells: Vec<String> = s.tasks.place.iter().map(|c| c.to_string()).collect();
            self.setting(
                2,
                &ParamPath::TasksPlace,
                format!("place {}", cells.join(" ")),
            );
        }
        self.line(1, "}");
        self.out.push('\n');
        self.line(1, "knowledge {");
        match s.knowledge.decay {
            Some(d) => self.setting(
                2,
                &ParamPath::KnowledgeDecay,
                format!("decay {}", format_number(d)),
            ),
            None => self.line(
                2,
                "# no decay: knowledge is permanent (write `decay D` to let it fade)",
            ),
        }
        let distance = match s.knowledge.distance {
            DistanceKind::Path => "distance path",
            DistanceKind::Euclidean => "distance euclidean",
        };
        self.setting(2, &ParamPath::KnowledgeDistance, distance.to_string());
        self.line(1, "}");
        for team in s.teams() {
            self.out.push('\n');
            self.team(team);
        }
        self.line(0, "}");
        if let Some(e) = &s.experiment {
            self.out.push('\n');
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
        let moves = match s.map.moves {
            Moves::Four => "moves 4",
            Moves::Eight => "moves 8",
        };
        self.setting(2, &ParamPath::MapMoves, moves.to_string());
        for op in &s.map.ops {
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

    fn team(&mut self, t: &TeamSpec) {
        let role = t.role;
        let p = |param: TeamParam| ParamPath::Team(role, param);
        self.line(1, &format!("{} {{", role.name()));
        self.setting(2, &p(TeamParam::Count), format!("count {}", t.count));
        let start = match &t.start {
            Start::Border => "start border".to_string(),
            Start::Random => "start random".to_string(),
            Start::Cells(cells) => {
                let cells: Vec<String> = cells.iter().map(|c| c.to_string()).collect();
                format!("start {}", cells.join(" "))
            }
        };
        self.setting(2, &p(TeamParam::Start), start);
        self.setting(
            2,
            &p(TeamParam::Speed),
            format!("speed {}", format_number(t.speed)),
        );
        let sensor = t.sensor.map_or("off".to_string(), format_number);
        self.setting(2, &p(TeamParam::Sensor), format!("sensor {sensor}"));
        // Without a sensor a footprint means nothing: written only if the file gave one.
        if t.sensor.is_some() || t.footprint != Footprint::default() {
            self.setting(
                2,
                &p(TeamParam::Footprint),
                format!("footprint {}", t.footprint.name()),
            );
        }
        let margins_given = [
            TeamParam::Margins,
            TeamParam::MarginsCertain,
            TeamParam::MarginsUncertain,
        ]
        .into_iter()
        .any(|m| self.s.origins.get(&Subject::Param(p(m))).is_some());
        let margins = format!(
            "margins {} .. {}",
            format_number(t.margins.certain),
            format_number(t.margins.uncertain)
        );
        if margins_given {
            self.line(2, &margins);
        } else {
            self.setting(2, &p(TeamParam::Margins), margins);
        }
        self.setting(
            2,
            &p(TeamParam::Weight),
            format!("weight {}", format_number(t.weight)),
        );
        if role != Role::Hunters {
            self.setting(
                2,
                &p(TeamParam::Coordination),
                format!("coordination {}", format_number(t.coordination)),
            );
        }
        if role != Role::Generalists {
            let plan = match t.plan {
                PlanOn::Board => "plan board",
                PlanOn::True => "plan true",
            };
            self.setting(2, &p(TeamParam::Plan), plan.to_string());
        }
        self.setting(2, &p(TeamParam::Ties), format!("ties {}", t.ties.name()));
        self.strategy(role, &t.strategy);
        self.line(1, "}");
    }

    fn strategy(&mut self, role: Role, strategy: &StrategySpec) {
        let path = ParamPath::Team(role, TeamParam::Strategy);
        let sub = |name: &str| ParamPath::Team(role, TeamParam::StrategySetting(name.to_string()));
        match strategy {
            StrategySpec::Eg
            | StrategySpec::Nearest
            | StrategySpec::Partition
            | StrategySpec::Registered(_) => {
                self.setting(2, &path, format!("strategy {}", strategy.name()));
            }
            StrategySpec::RandomWalk { flight } => {
                self.line(2, "strategy random-walk {");
                match flight {
                    Some(l) => {
                        self.setting(3, &sub("flight"), format!("flight {}", format_number(*l)))
                    }
                    None => {
                        let g = &self.s.grid;
                        let l = g.width().max(g.height()) as f64 / 4.0;
                        self.line(
                            3,
                            &format!(
                                "# flight {}: by default the map's larger side / 4 (docs/model.md, “Strategies”)",
                                format_number(l)
                            ),
                        );
                    }
                }
                self.line(2, "}");
            }
            StrategySpec::Negotiation(n) => {
                self.line(2, "strategy negotiation {");
                let [ih, ig, iex] = n.incomes;
                let incomes = format!(
                    "incomes {} {} {}",
                    format_number(ih),
                    format_number(ig),
                    format_number(iex)
                );
                self.setting(3, &sub("incomes"), incomes);
                let margins = format!(
                    "margins {} {}",
                    format_number(n.margins.0),
                    format_number(n.margins.1)
                );
                self.setting(3, &sub("margins"), margins);
                self.setting(3, &sub("wait"), format!("wait {}", format_number(n.wait)));
                self.setting(3, &sub("queue"), format!("queue {}", n.queue));
                self.line(2, "}");
            }
        }
    }

    fn experiment(&mut self, e: &Experiment) {
        self.line(0, "experiment {");
        match e.runs {
            Some(r) => self.line(1, &format!("runs {r}")),
            None => self.line(1, &format!("# runs: the scenario's ({})", self.s.runs)),
        }
        let alpha = format!("alpha {}", format_number(e.alpha));
        self.maybe_default(1, alpha, e.alpha == defaults::ALPHA);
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
