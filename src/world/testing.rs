//! Small scenarios built in code, for unit tests and benchmarks that must not depend on the
//! language front end.

use std::sync::Arc;

use crate::model::{
    defaults, DistanceKind, Grid, KnowledgeSpec, MapSpec, Moves, Origins, Point, Role, Scenario,
    Start, TaskSpec, TeamSpec,
};

/// A grid from rows of `.` (free) and `@` (obstacle).
pub fn grid(rows: &[&str]) -> Grid {
    let h = rows.len() as u32;
    let w = rows[0].chars().count() as u32;
    let cells = rows
        .iter()
        .flat_map(|r| r.chars().map(|c| c == '.'))
        .collect();
    Grid::from_cells(w, h, cells).expect("test grid")
}

/// A scenario on `grid` with `hunters` hunters and `gatherers` gatherers at the given start
/// cells (one per agent), `tasks` tasks, the horizon in time units and paper defaults otherwise.
pub fn scenario(
    grid: Grid,
    hunters: &[Point],
    gatherers: &[Point],
    tasks: u32,
    horizon: f64,
) -> Scenario {
    let team = |role: Role, starts: &[Point]| {
        (!starts.is_empty()).then(|| TeamSpec {
            count: starts.len() as u32,
            start: Start::Cells(starts.to_vec()),
            ..TeamSpec::with_defaults(role)
        })
    };
    Scenario {
        name: "test".into(),
        seed: 7,
        horizon,
        runs: 1,
        map: MapSpec {
            size: Some((grid.width(), grid.height())),
            moves: Moves::Four,
            density: None,
            ops: Vec::new(),
        },
        grid: Arc::new(grid),
        tasks: TaskSpec {
            count: tasks,
            respawn: defaults::RESPAWN,
            place: Vec::new(),
        },
        knowledge: KnowledgeSpec {
            decay: None,
            distance: DistanceKind::Path,
        },
        hunters: team(Role::Hunters, hunters),
        gatherers: team(Role::Gatherers, gatherers),
        generalists: None,
        experiment: None,
        origins: Origins::default(),
    }
}

use crate::model::Margins;
use crate::world::agents::{step_ticks, Agent, Team};
use crate::world::board::{Board, Known};
use crate::world::cache::PathCache;
use crate::world::paths::SQRT2;
use crate::world::sensing::Sensor;
use crate::world::tasks::Tasks;
use crate::world::World;

/// A world at time 0 with an all-unknown board and agents at the given cells, for testing
/// decisions on a board state set up by hand.
pub fn world(
    grid: Grid,
    hunters: &[Point],
    hunter_margins: (f64, f64),
    gatherers: &[Point],
    gatherer_margins: (f64, f64),
) -> (World, PathCache) {
    let mut teams = Vec::new();
    let mut agents = Vec::new();
    let mut first = 0;
    for (role, starts, (rc, ru)) in [
        (Role::Hunters, hunters, hunter_margins),
        (Role::Gatherers, gatherers, gatherer_margins),
    ] {
        if starts.is_empty() {
            continue;
        }
        let spec = TeamSpec {
            count: starts.len() as u32,
            start: Start::Cells(starts.to_vec()),
            margins: Margins {
                certain: rc,
                uncertain: ru,
            },
            ..TeamSpec::with_defaults(role)
        };
        let team_index = teams.len();
        for (k, p) in starts.iter().enumerate() {
            agents.push(Agent {
                id: first + k as u32,
                role,
                team: team_index,
                index: k as u32,
                pos: grid.index(*p).expect("start on the grid"),
                job: None,
                in_flight: None,
                paused: false,
                flight: None,
                idle_since: None,
                idle_ticks: 0,
                distance: 0.0,
                steps: 0,
                tasks: 0,
                hunted: 0,
                tally: Default::default(),
            });
        }
        teams.push(Team {
            sensor: spec
                .sensor
                .map(|r| Sensor::with_footprint(r, spec.footprint)),
            step_ticks: (step_ticks(1.0, spec.speed), step_ticks(SQRT2, spec.speed)),
            first,
            count: spec.count,
            spec,
        });
        first += starts.len() as u32;
    }
    let agents_n = agents.len();
    let cache = PathCache::new(&grid, Moves::Four, DistanceKind::Path, agents_n);
    let world = World {
        moves: Moves::Four,
        metric: DistanceKind::Path,
        board: Board::new(grid.width(), grid.height()),
        tasks: Tasks::new(grid.width(), grid.height()),
        agents,
        teams,
        now: 0,
        decay: None,
        respawn: false,
        task_count: 0,
        assigned: vec![Vec::new(); agents_n],
        grid: Arc::new(grid),
    };
    (world, cache)
}

/// Marks the given cells known free on the board.
pub fn reveal(world: &mut World, cells: &[Point]) {
    for p in cells {
        let c = world.grid.index(*p).expect("on the grid");
        world.board.set_known(c, Known::Free);
    }
}
