//! Checks that relate several settings of a scenario (LANGUAGE L3.2), and keeping the built
//! grid in step with the map description.
//!
//! [`finish`] rebuilds [`Scenario::grid`] from the map description, the seed and the fixed
//! start cells ([`super::build`]) and runs every cross-setting check: the teams the mission
//! needs (MODEL M8.6), `R_c ≤ R_u` (M4.2), negotiation on both teams or neither (M8.6), start
//! cells on free cells of the map (M3.1, M9.2), and room for the tasks (M3.1). Diagnostics are
//! placed through the scenario's [`Origins`](super::Origins).

use std::sync::Arc;

use crate::diagnostic::{Diagnostic, Location};

use super::build::{self, MapProblem};
use super::grid::Grid;
use super::param::{format_number, TeamParam};
use super::settings::{self, Block};
use super::{
    defaults, DistanceKind, KnowledgeSpec, MapOp, MapSpec, Moves, Origins, ParamPath, Point, Role,
    Scenario, Start, Subject, TaskSpec, TeamSpec,
};

/// A scenario with every default and no team, on a placeholder 1 × 1 grid: the starting point
/// of lowering, before the file's settings are applied.
pub(crate) fn blank_scenario(name: &str) -> Scenario {
    Scenario {
        name: name.to_string(),
        seed: defaults::SEED,
        horizon: defaults::HORIZON,
        runs: defaults::RUNS,
        map: MapSpec {
            size: None,
            moves: Moves::default(),
            density: None,
            ops: Vec::new(),
        },
        grid: Arc::new(Grid::new(1, 1).expect("1 × 1 is within the limits")),
        tasks: TaskSpec {
            count: defaults::TASKS,
            respawn: defaults::RESPAWN,
            place: Vec::new(),
        },
        knowledge: KnowledgeSpec {
            decay: None,
            distance: DistanceKind::default(),
        },
        hunters: None,
        gatherers: None,
        generalists: None,
        experiment: None,
        origins: Origins::default(),
    }
}

/// Counts of a grid that the checks need, computed once per grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridFacts {
    pub free: usize,
    /// Free cells with x ∈ {0, W−1} or y ∈ {0, H−1} (MODEL M9.2).
    pub border_free: usize,
}

impl GridFacts {
    pub fn of(grid: &Grid) -> GridFacts {
        let (w, h) = (grid.width() as i64, grid.height() as i64);
        let mut border_free = 0;
        for y in 0..h {
            for x in 0..w {
                let on_border = x == 0 || y == 0 || x == w - 1 || y == h - 1;
                if on_border && grid.is_free_at(Point::new(x, y)) {
                    border_free += 1;
                }
            }
        }
        GridFacts {
            free: grid.free_count(),
            border_free,
        }
    }
}

/// Every cell of every team's `start (x, y) …`, in team order.
pub(crate) fn fixed_starts(s: &Scenario) -> Vec<Point> {
    s.teams()
        .filter_map(|t| match &t.start {
            Start::Cells(cells) => Some(cells.iter().copied()),
            _ => None,
        })
        .flatten()
        .collect()
}

/// Where a subject was written; falls back on the scenario header.
pub(crate) fn locate(origins: &Origins, subjects: &[Subject]) -> Option<Location> {
    origins
        .first(subjects)
        .or_else(|| origins.get(&Subject::Scenario))
        .cloned()
}

fn place(origins: &Origins, p: MapProblem) -> Diagnostic {
    let mut subjects = vec![p.subject.clone()];
    if let Subject::MapOpPoint(i, _) = p.subject {
        subjects.push(Subject::MapOp(i));
    }
    subjects.push(Subject::Map);
    p.diagnostic.or_located(locate(origins, &subjects))
}

/// Rebuilds the grid from the map description. Returns the errors (the grid is then left as
/// it was) and the warnings of building.
pub(crate) fn rebuild_grid(s: &mut Scenario) -> Vec<Diagnostic> {
    let starts = fixed_starts(s);
    match build::build_grid(&s.map, s.seed, &starts) {
        Ok(built) => {
            s.grid = Arc::new(built.grid);
            built
                .warnings
                .into_iter()
                .map(|w| place(&s.origins, w))
                .collect()
        }
        Err(problems) => problems.into_iter().map(|p| place(&s.origins, p)).collect(),
    }
}

/// Rebuilds the grid and runs every cross-setting check. The scenario is usable iff no
/// returned diagnostic is an error.
pub fn finish(s: &mut Scenario) -> Vec<Diagnostic> {
    let mut diags = rebuild_grid(s);
    let map_ok = !diags.iter().any(Diagnostic::is_error);
    let facts = map_ok.then(|| GridFacts::of(&s.grid));
    diags.extend(check(s, facts.as_ref()));
    diags
}

/// The cross-setting checks. `facts` is `None` when the map could not be built: the checks
/// that need the map are then skipped.
pub fn check(s: &Scenario, facts: Option<&GridFacts>) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    check_runs(s, &mut out);
    check_teams(s, &mut out);
    check_sensors(s, &mut out);
    check_density(s, &mut out);
    check_margins(s, &mut out);
    check_shared_strategies(s, &mut out);
    if let Some(facts) = facts {
        check_starts(s, facts, &mut out);
    }
    out
}

/// A scenario's runs within [`super::limits::MAX_RUN_UNITS`] (`hgsim run` keeps them all).
fn check_runs(s: &Scenario, out: &mut Vec<Diagnostic>) {
    use super::limits::MAX_RUN_UNITS;
    if s.runs as u64 > MAX_RUN_UNITS {
        out.push(
            Diagnostic::error(
                "hgs::runs",
                format!("{} runs are more than the {MAX_RUN_UNITS} one command may do", s.runs),
            )
            .or_located(locate(&s.origins, &[Subject::Param(ParamPath::Setting(Block::Scenario, "runs")), Subject::Scenario]))
            .with_label("too many runs")
            .with_help("every run's outcome is kept for the report: use fewer runs, or split them over several seeds (see the limits in docs/language.md)"),
        );
    }
}

fn team_subjects(role: Role, param: TeamParam) -> Vec<Subject> {
    vec![
        Subject::Param(ParamPath::Team(role, param)),
        Subject::Team(role),
    ]
}

fn check_teams(s: &Scenario, out: &mut Vec<Diagnostic>) {
    let o = &s.origins;
    let at = |subjects: &[Subject]| locate(o, subjects);
    let count = |role: Role| s.team(role).map(|t| t.count);
    match (count(Role::Hunters), count(Role::Gatherers), count(Role::Generalists)) {
        (None, None, None) => out.push(
            Diagnostic::error("hgs::team", "this scenario has no team")
                .or_located(at(&[Subject::Scenario]))
                .with_label("no `hunters`, `gatherers` or `generalists` block")
                .with_help("add `hunters { … }` and `gatherers { … }` (the paper's teams), or one `generalists { … }` team (docs/model.md, “Strategies”)"),
        ),
        (h, g, Some(_)) if h.is_some() || g.is_some() => {
            let other = if h.is_some() { Role::Hunters } else { Role::Gatherers };
            let mut d = Diagnostic::error("hgs::team", format!("generalists cannot be mixed with {}", other.name()))
                .or_located(at(&[Subject::Team(Role::Generalists)]))
                .with_label("a generalist team")
                .with_help("generalists form a single team that both hunts and gathers (docs/model.md, “Strategies”, M8.6); remove either the `generalists` block or the hunters and gatherers");
            if let Some(l) = o.get(&Subject::Team(other)) {
                d = d.with_related(l.clone(), format!("the {} are here", other.name()));
            }
            out.push(d);
        }
        (_, _, Some(0)) => out.push(
            Diagnostic::error("hgs::team", "the generalist team has no agents")
                .or_located(at(&team_subjects(Role::Generalists, TeamParam::Setting("count"))))
                .with_label("count 0")
                .with_help("give it at least one agent, e.g. `count 6`"),
        ),
        (_, _, Some(_)) => {}
        (h, g, None) => {
            if g.unwrap_or(0) > 0 && h.unwrap_or(0) == 0 {
                let (subjects, label) = match h {
                    Some(_) => (team_subjects(Role::Hunters, TeamParam::Setting("count")), "no hunters"),
                    None => (vec![Subject::Team(Role::Gatherers)], "these gatherers wait for tasks nobody finds"),
                };
                out.push(
                    Diagnostic::error("hgs::team", "the gatherers have nobody to detect tasks")
                        .or_located(at(&subjects))
                        .with_label(label)
                        .with_help("gatherers do not sense (docs/model.md, “Knowledge: the shared board”): add hunters with at least one agent, e.g. `hunters { count 4 }`"),
                );
            }
            if h.unwrap_or(0) > 0 && g.unwrap_or(0) == 0 {
                let (subjects, label) = match g {
                    Some(_) => (team_subjects(Role::Gatherers, TeamParam::Setting("count")), "no gatherers"),
                    None => (vec![Subject::Team(Role::Hunters)], "these hunters find tasks nobody gathers"),
                };
                out.push(
                    Diagnostic::error("hgs::team", "the hunters have nobody to gather their tasks")
                        .or_located(at(&subjects))
                        .with_label(label)
                        .with_help("only gatherers complete tasks (docs/model.md, “Tasks”): add gatherers with at least one agent, e.g. `gatherers { count 2 }`"),
                );
            }
            if h == Some(0) && g == Some(0) {
                out.push(
                    Diagnostic::error("hgs::team", "both teams have no agents")
                        .or_located(at(&team_subjects(Role::Hunters, TeamParam::Setting("count"))))
                        .with_label("count 0")
                        .with_help("give the hunters and the gatherers at least one agent each"),
                );
            }
        }
    }
}

/// A footprint written for a team without a sensor changes nothing (MODEL M2.4, M2.5).
fn check_sensors(s: &Scenario, out: &mut Vec<Diagnostic>) {
    for team in s.teams().filter(|t| t.sensor.is_none()) {
        let path = ParamPath::Team(team.role, TeamParam::Setting("footprint"));
        if let Some(l) = s.origins.get(&Subject::Param(path.clone())) {
            out.push(
                Diagnostic::warning(
                    "hgs::sensor",
                    format!("`{path}` is given, but the {} have no sensor", team.role.name()),
                )
                .located(l.clone())
                .with_label("no effect")
                .with_help("give the team a sensor radius too, e.g. `sensor 1` (docs/model.md, “Knowledge: the shared board”), or remove the footprint"),
            );
        }
    }
}

/// A `density` without a `scatter` to stop has no effect: a warning, as for a footprint
/// without a sensor.
fn check_density(s: &Scenario, out: &mut Vec<Diagnostic>) {
    let scatters = s
        .map
        .ops
        .iter()
        .any(|op| matches!(op, MapOp::Scatter { .. }));
    if s.map.density.is_none() || scatters {
        return;
    }
    if let Some(l) = s
        .origins
        .get(&Subject::Param(ParamPath::Setting(Block::Map, "density")))
    {
        out.push(
            Diagnostic::warning("hgs::scatter", "the map's `density` is given, but the map has no `scatter`")
                .located(l.clone())
                .with_label("no effect")
                .with_help("`density D` stops each `scatter N blocks size a .. b` once obstacles cover D of the cells: add one, e.g. `scatter 10000 blocks size 2 .. 5`, or remove the density"),
        );
    }
}

fn check_margins(s: &Scenario, out: &mut Vec<Diagnostic>) {
    for team in s.teams() {
        let m = team.margins;
        if m.certain > m.uncertain {
            // The single radii first: they are set later than the pair (by `--set` or a
            // sweep), so they are what made the margins cross.
            let subjects = [
                Subject::Param(ParamPath::Team(
                    team.role,
                    TeamParam::Setting("margins.certain"),
                )),
                Subject::Param(ParamPath::Team(
                    team.role,
                    TeamParam::Setting("margins.uncertain"),
                )),
                Subject::Param(ParamPath::Team(team.role, TeamParam::Setting("margins"))),
                Subject::Team(team.role),
            ];
            out.push(
                Diagnostic::error(
                    "hgs::margins",
                    format!(
                        "the {}' certainty radius R_c = {} is larger than their uncertainty radius R_u = {}",
                        team.role.name(),
                        format_number(m.certain),
                        format_number(m.uncertain)
                    ),
                )
                .or_located(locate(&s.origins, &subjects))
                .with_label("R_c > R_u")
                .with_help("the margins are `R_c .. R_u` with R_c ≤ R_u (docs/model.md, “Margins, counters and expected gain”), e.g. `margins 10 .. 110`"),
            );
        }
    }
}

/// Strategies across teams (MODEL M8.6): a strategy that its teams must use together is
/// used by all of them or none, and teams with the same strategy hold its shared settings
/// (rows marked `shared`) the same. The rows say which; nothing here names a rule.
fn check_shared_strategies(s: &Scenario, out: &mut Vec<Diagnostic>) {
    let teams: Vec<&TeamSpec> = s.teams().collect();
    for (i, a) in teams.iter().enumerate() {
        for b in &teams[i + 1..] {
            let (sa, sb) = (a.strategy.name(), b.strategy.name());
            if sa == sb {
                shared_settings_agree(s, a, b, out);
            } else if let Some(lone) = alone(a, b).or_else(|| alone(b, a)) {
                out.push(used_alone(s, lone.0, lone.1));
            }
        }
    }
}

/// `(user, other)` when `user`'s strategy must be used together and `other` may but does not.
fn alone<'t>(user: &'t TeamSpec, other: &'t TeamSpec) -> Option<(&'t TeamSpec, &'t TeamSpec)> {
    let info = settings::strategy(user.strategy.name())?;
    (info.together().is_some() && info.teams.contains(&other.role)).then_some((user, other))
}

fn used_alone(s: &Scenario, user: &TeamSpec, other: &TeamSpec) -> Diagnostic {
    let name = user.strategy.name();
    let together = settings::strategy(name)
        .and_then(|i| i.together())
        .expect("`alone` checked it");
    let strategy_at = |role: Role| {
        locate(
            &s.origins,
            &team_subjects(role, TeamParam::Setting("strategy")),
        )
    };
    let mut d = Diagnostic::error(
        together.code,
        format!(
            "the {} {} but the {} use `{}`",
            user.role.name(),
            together.verb,
            other.role.name(),
            other.strategy.name()
        ),
    )
    .or_located(strategy_at(user.role))
    .with_label(together.label)
    .with_help(format!(
        "{}: give the {} `strategy {name}` too, or neither",
        together.why,
        other.role.name()
    ));
    if let Some(l) = s.origins.get(&Subject::Param(ParamPath::Team(
        other.role,
        TeamParam::Setting("strategy"),
    ))) {
        d = d.with_related(l.clone(), format!("the {}' strategy", other.role.name()));
    }
    d
}

/// The shared settings of the strategy teams `a` and `b` both use, given differently.
fn shared_settings_agree(s: &Scenario, a: &TeamSpec, b: &TeamSpec, out: &mut Vec<Diagnostic>) {
    let name = a.strategy.name();
    let Some(info) = settings::strategy(name) else {
        return;
    };
    let code = info.together().map_or("hgs::shared", |t| t.code);
    for row in info.settings().filter(|row| row.shared) {
        if row.strategy_value(&a.strategy) == row.strategy_value(&b.strategy) {
            continue;
        }
        let setting = row.name;
        let subject = |role| {
            Subject::Param(ParamPath::Team(
                role,
                TeamParam::StrategySetting(setting.to_string()),
            ))
        };
        let (ra, rb) = (a.role, b.role);
        let mut d = Diagnostic::error(
            code,
            format!(
                "the {} and the {} give different {name} `{setting}`",
                ra.name(),
                rb.name()
            ),
        )
        .or_located(locate(
            &s.origins,
            &[subject(rb), subject(ra), Subject::Team(rb)],
        ))
        .with_label(format!("the {}' value", rb.name()))
        .with_help(format!("`{setting}` is shared by both teams (docs/model.md, “Strategies”): give it once, or give both teams the same value"));
        if let (Some(_), Some(l)) = (s.origins.get(&subject(rb)), s.origins.get(&subject(ra))) {
            d = d.with_related(l.clone(), format!("the {}' value", ra.name()));
        }
        out.push(d);
    }
}

fn check_starts(s: &Scenario, facts: &GridFacts, out: &mut Vec<Diagnostic>) {
    let grid = &s.grid;
    let (w, h) = (grid.width(), grid.height());
    let mut on_border = 0u64;
    let mut anywhere = 0u64;
    let mut fixed: Vec<Point> = Vec::new();
    let mut first_border_team = None;
    for team in s.teams() {
        let start_subjects = team_subjects(team.role, TeamParam::Setting("start"));
        match &team.start {
            Start::Border => {
                on_border += team.count as u64;
                first_border_team.get_or_insert(team.role);
            }
            Start::Random => anywhere += team.count as u64,
            Start::Cells(cells) => {
                if cells.len() != 1 && cells.len() != team.count as usize {
                    out.push(
                        Diagnostic::error(
                            "hgs::start",
                            format!(
                                "`start` gives {} cells for {} {}",
                                cells.len(),
                                team.count,
                                team.role.name()
                            ),
                        )
                        .or_located(locate(&s.origins, &start_subjects))
                        .with_label(format!("{} cells", cells.len()))
                        .with_help(format!(
                            "give one cell for all {} agents or exactly one per agent ({})",
                            team.count, team.count
                        )),
                    );
                }
                for (k, p) in cells.iter().enumerate() {
                    let mut subjects = vec![Subject::StartCell(team.role, k)];
                    subjects.extend(start_subjects.iter().cloned());
                    let at = locate(&s.origins, &subjects);
                    if !grid.contains(*p) {
                        out.push(
                            Diagnostic::error(
                                "hgs::start",
                                format!("the start cell {p} is outside the {w} × {h} map"),
                            )
                            .or_located(at)
                            .with_label("outside the map")
                            .with_help(format!(
                                "cells run from (0, 0) to ({}, {}) (docs/model.md, “Space and time”)",
                                w - 1,
                                h - 1
                            )),
                        );
                    } else if !grid.is_free_at(*p) {
                        out.push(
                            Diagnostic::error("hgs::start", format!("the start cell {p} is an obstacle"))
                                .or_located(at)
                                .with_label("on an obstacle")
                                .with_help("agents start on free cells (docs/model.md, “Tasks”): move the start, or free the cell with `free A to B`"),
                        );
                    } else {
                        fixed.push(*p);
                    }
                }
            }
        }
    }
    // Placed tasks keep their cells: `border` and `random` starts are drawn from the rest.
    let mut placed: Vec<Point> = s
        .tasks
        .place
        .iter()
        .copied()
        .filter(|p| grid.contains(*p) && grid.is_free_at(*p))
        .collect();
    placed.sort();
    placed.dedup();
    let placed_on_border = placed
        .iter()
        .filter(|p| p.x == 0 || p.y == 0 || p.x == w as i64 - 1 || p.y == h as i64 - 1)
        .count();
    let border_free = facts.border_free.saturating_sub(placed_on_border);
    let free_for_starts = facts.free.saturating_sub(placed.len());
    if on_border as usize > border_free {
        let role = first_border_team.expect("some team starts on the border");
        out.push(
            Diagnostic::error(
                "hgs::start",
                format!("{on_border} agents start on the border, but the map's border has only {border_free} free cells"),
            )
            .or_located(locate(&s.origins, &team_subjects(role, TeamParam::Setting("start"))))
            .with_label("`start border` (the default)")
            .with_help("border starts take distinct free cells with x ∈ {0, W−1} or y ∈ {0, H−1} (docs/model.md, “Order, ties and edge cases”): free some border cells, or write `start random` or `start (x, y)`"),
        );
    } else if (on_border + anywhere) as usize > free_for_starts {
        out.push(
            Diagnostic::error(
                "hgs::start",
                format!(
                    "{} agents need distinct start cells, but the map has only {} free cells",
                    on_border + anywhere,
                    free_for_starts
                ),
            )
            .or_located(locate(&s.origins, &[Subject::Map]))
            .with_label("too small for these teams")
            .with_help("use fewer agents or a map with more free cells"),
        );
    }
    fixed.sort();
    fixed.dedup();
    let taken = fixed.len() as u64 + on_border + anywhere;
    let room = (facts.free as u64).saturating_sub(taken);
    if s.tasks.count as u64 > room {
        out.push(
            Diagnostic::error(
                "hgs::tasks",
                format!("{} tasks do not fit: the map has {} free cells and the agents' start cells take {taken}", s.tasks.count, facts.free),
            )
            .or_located(locate(&s.origins, &[Subject::Param(ParamPath::Setting(Block::Tasks, "count")), Subject::Map]))
            .with_label(format!("at most {room} tasks fit"))
            .with_help("tasks go on distinct free cells that are not start cells (docs/model.md, “Tasks”): use fewer tasks or a larger map"),
        );
    }
    check_placed_tasks(s, &fixed, out);
}

/// `tasks { place … }`: each cell on the map, free, no agent's fixed start and not placed
/// twice, and no more cells than tasks (MODEL M3.1 holds for placed tasks too).
fn check_placed_tasks(s: &Scenario, fixed_starts: &[Point], out: &mut Vec<Diagnostic>) {
    let grid = &s.grid;
    let (w, h) = (grid.width(), grid.height());
    let place = &s.tasks.place;
    let subjects = |k: usize| {
        vec![
            Subject::TaskCell(k),
            Subject::Param(ParamPath::Setting(Block::Tasks, "place")),
        ]
    };
    if place.len() as u64 > s.tasks.count as u64 {
        out.push(
            Diagnostic::error(
                "hgs::tasks",
                format!(
                    "`place` gives {} cells but there are only {} tasks",
                    place.len(),
                    s.tasks.count
                ),
            )
            .or_located(locate(&s.origins, &[Subject::Param(ParamPath::Setting(Block::Tasks, "place"))]))
            .with_label(format!("{} cells", place.len()))
            .with_help(format!(
                "placed cells are those of the first tasks: raise `count` to at least {}, or place fewer",
                place.len()
            )),
        );
    }
    for (k, p) in place.iter().enumerate() {
        let at = locate(&s.origins, &subjects(k));
        let problem = if !grid.contains(*p) {
            Some((
                format!("the task cell {p} is outside the {w} × {h} map"),
                "outside the map",
                format!(
                    "cells run from (0, 0) to ({}, {}) (docs/model.md, “Space and time”)",
                    w - 1,
                    h - 1
                ),
            ))
        } else if !grid.is_free_at(*p) {
            Some((
                format!("the task cell {p} is an obstacle"),
                "on an obstacle",
                "tasks lie on free cells (docs/model.md, “Tasks”): move the task, or free the cell with `free A to B`".to_string(),
            ))
        } else if fixed_starts.contains(p) {
            Some((
                format!("the task cell {p} is an agent's start cell"),
                "a start cell",
                "tasks lie on cells that are no agent's start cell (docs/model.md, “Tasks”): move the task or the start".to_string(),
            ))
        } else if place[..k].contains(p) {
            Some((
                format!("the task cell {p} is placed twice"),
                "placed before",
                "each task has a cell of its own (docs/model.md, “Tasks”): remove the repeat"
                    .to_string(),
            ))
        } else {
            None
        };
        if let Some((message, label, help)) = problem {
            out.push(
                Diagnostic::error("hgs::tasks", message)
                    .or_located(at)
                    .with_label(label)
                    .with_help(help),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{MapOp, TeamSpec};

    fn two_teams() -> Scenario {
        let mut s = blank_scenario("t");
        s.map.size = Some((10, 10));
        s.hunters = Some(TeamSpec::with_defaults(Role::Hunters));
        s.gatherers = Some(TeamSpec::with_defaults(Role::Gatherers));
        s.tasks.count = 5;
        s
    }

    fn codes(d: &[Diagnostic]) -> Vec<&str> {
        d.iter().map(|d| d.code).collect()
    }

    #[test]
    fn a_default_two_team_scenario_checks() {
        let mut s = two_teams();
        assert!(finish(&mut s).is_empty());
        assert_eq!(s.grid.len(), 100);
    }

    #[test]
    fn grid_facts_count_border_cells_once() {
        let g = Grid::new(4, 3).unwrap();
        assert_eq!(
            GridFacts::of(&g),
            GridFacts {
                free: 12,
                border_free: 10
            }
        );
        let g = Grid::new(1, 5).unwrap();
        assert_eq!(GridFacts::of(&g).border_free, 5);
    }

    #[test]
    fn missing_teams_are_named() {
        let mut s = two_teams();
        s.gatherers = None;
        let d = finish(&mut s);
        assert_eq!(codes(&d), ["hgs::team"]);
        assert!(d[0].message.contains("nobody to gather"));
        s.gatherers = Some(TeamSpec::with_defaults(Role::Gatherers));
        s.hunters.as_mut().unwrap().count = 0;
        let d = finish(&mut s);
        assert!(d[0].message.contains("nobody to detect"), "{d:?}");
        s.generalists = Some(TeamSpec::with_defaults(Role::Generalists));
        assert!(finish(&mut s)[0].message.contains("cannot be mixed"));
    }

    #[test]
    fn margins_and_one_sided_negotiation_are_errors() {
        let mut s = two_teams();
        s.hunters.as_mut().unwrap().margins.certain = 200.0;
        s.gatherers.as_mut().unwrap().strategy =
            crate::model::set::default_strategy("negotiation", Role::Gatherers).unwrap();
        assert_eq!(codes(&finish(&mut s)), ["hgs::margins", "hgs::negotiation"]);
    }

    #[test]
    fn starts_must_be_free_cells_on_the_map() {
        let mut s = two_teams();
        s.map.ops.push(MapOp::Block {
            from: Point::new(0, 0),
            to: Point::new(1, 1),
        });
        s.hunters.as_mut().unwrap().start = Start::Cells(vec![Point::new(1, 1)]);
        s.gatherers.as_mut().unwrap().start =
            Start::Cells(vec![Point::new(3, 3), Point::new(10, 3)]);
        let d = finish(&mut s);
        assert_eq!(codes(&d), ["hgs::start", "hgs::start"], "{d:#?}");
        assert!(d[0].message.contains("obstacle"));
        assert!(d[1].message.contains("outside"));
    }

    #[test]
    fn border_starts_need_free_border_cells_and_tasks_need_room() {
        let mut s = two_teams();
        s.map.ops.push(MapOp::Block {
            from: Point::new(0, 0),
            to: Point::new(9, 9),
        });
        s.map.ops.push(MapOp::Free {
            from: Point::new(0, 0),
            to: Point::new(1, 0),
        });
        let d = finish(&mut s);
        assert_eq!(codes(&d), ["hgs::start", "hgs::tasks"], "{d:#?}");
        s.map.ops.pop();
        s.map.ops.push(MapOp::Free {
            from: Point::new(0, 0),
            to: Point::new(9, 0),
        });
        s.tasks.count = 4;
        assert!(
            finish(&mut s).is_empty(),
            "6 starts + 4 tasks fill 10 free cells"
        );
        s.tasks.count = 5;
        assert_eq!(codes(&finish(&mut s)), ["hgs::tasks"]);
    }
}
