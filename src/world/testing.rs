//! Small scenarios built in code, for unit tests and benchmarks that must not depend on the
//! language front end.

use std::sync::Arc;

use crate::model::{
    defaults, DistanceKind, Grid, KnowledgeSpec, MapSpec, Moves, Origins, Point, Role, Scenario, Start, TaskSpec,
    TeamSpec,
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
pub fn scenario(grid: Grid, hunters: &[Point], gatherers: &[Point], tasks: u32, horizon: f64) -> Scenario {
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
            ops: Vec::new(),
        },
        grid: Arc::new(grid),
        tasks: TaskSpec {
            count: tasks,
            respawn: defaults::RESPAWN,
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
