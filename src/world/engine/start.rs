//! Time 0 (MODEL M3.1, M9.2): agents placed, the first tasks, the first sensing and
//! decisions.

use super::*;

impl Mission {
    pub(super) fn start(&mut self, sink: &mut dyn Sink<Event>) {
        let grid = Arc::clone(&self.world.grid);
        let mut start_rng = rng::stream(self.seed, Stream::Starts);
        let starts = place_agents(&grid, &self.world.teams, &self.placed, &mut start_rng);
        for (team_index, team) in self.world.teams.iter().enumerate() {
            for (k, a) in team.members().enumerate() {
                self.world.agents.push(Agent {
                    id: a,
                    role: team.role(),
                    team: team_index,
                    index: k as u32,
                    pos: starts[a as usize],
                    job: None,
                    in_flight: None,
                    flight: None,
                    paused: false,
                    idle_since: None,
                    idle_ticks: 0,
                    distance: 0.0,
                    steps: 0,
                    tasks: 0,
                    hunted: 0,
                    tally: Default::default(),
                });
            }
        }
        for a in &self.world.agents {
            sink.record(
                0,
                &Event::Place {
                    agent: a.id,
                    team: a.role,
                    cell: Xy::of(&grid, a.pos),
                },
            );
        }
        // M3.1: m tasks on distinct free cells that are no agent's start cell; the placed
        // ones first, as written, then the rest drawn from the tasks stream.
        for &cell in &self.placed {
            let id = self.world.tasks.place(cell, 0);
            sink.record(
                0,
                &Event::Task {
                    task: id,
                    cell: Xy::of(&grid, cell),
                },
            );
        }
        let mut candidates: Vec<CellIndex> = (0..grid.len() as CellIndex)
            .filter(|&c| grid.is_free(c) && !starts.contains(&c) && !self.placed.contains(&c))
            .collect();
        let drawn = (self.world.task_count as usize).saturating_sub(self.placed.len());
        let m = drawn.min(candidates.len());
        for i in 0..m {
            let j = self.task_rng.random_range(i..candidates.len());
            candidates.swap(i, j);
            let cell = candidates[i];
            let id = self.world.tasks.place(cell, 0);
            sink.record(
                0,
                &Event::Task {
                    task: id,
                    cell: Xy::of(&grid, cell),
                },
            );
        }
        let ids: Vec<AgentId> = self.world.agents.iter().map(|a| a.id).collect();
        let mut saw = vec![false; ids.len()];
        for &a in &ids {
            if self.world.team_of(a).sensor.is_some() {
                saw[a as usize] = self.sense(a, sink);
            }
        }
        for &a in &ids {
            if saw[a as usize] && self.stops_on_sighting(a) {
                self.pause(a, sink);
                continue;
            }
            self.decide(a, sink);
            self.advance(a, sink);
        }
        // Nobody was idle before time 0: the first decisions need no wake round.
        self.wake_hunters = false;
        self.wake_gatherers = false;
    }
}

/// MODEL M3.1, M9.2: fixed starts as given; `border` and `random` starts distinct across all
/// teams and from fixed starts, drawn in agent order from the starts stream.
/// Cells in `reserved` (placed tasks) are never drawn.
pub(super) fn place_agents(
    grid: &Grid,
    teams: &[Team],
    reserved: &[CellIndex],
    rng: &mut StreamRng,
) -> Vec<CellIndex> {
    let total: u32 = teams.iter().map(|t| t.count).sum();
    let mut starts = vec![CellIndex::MAX; total as usize];
    let mut used: BTreeSet<CellIndex> = reserved.iter().copied().collect();
    for team in teams {
        if let Start::Cells(cells) = &team.spec.start {
            for (k, a) in team.members().enumerate() {
                let p: Point = if cells.len() == 1 { cells[0] } else { cells[k] };
                let c = grid.index(p).expect("validated start cell");
                starts[a as usize] = c;
                used.insert(c);
            }
        }
    }
    let w = grid.width();
    let h = grid.height();
    let on_border = |c: CellIndex| {
        let (x, y) = (c % w, c / w);
        x == 0 || y == 0 || x == w - 1 || y == h - 1
    };
    for team in teams {
        let border = match team.spec.start {
            Start::Border => true,
            Start::Random => false,
            Start::Cells(_) => continue,
        };
        let mut pool: Vec<CellIndex> = (0..grid.len() as CellIndex)
            .filter(|&c| grid.is_free(c) && (!border || on_border(c)))
            .collect();
        for a in team.members() {
            pool.retain(|c| !used.contains(c));
            assert!(!pool.is_empty(), "validation ensures enough start cells");
            let c = pool[rng.random_range(0..pool.len())];
            starts[a as usize] = c;
            used.insert(c);
        }
    }
    starts
}
