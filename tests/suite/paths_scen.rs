//! 8-connected shortest path lengths reproduce the optimal lengths of the MovingAI `.scen`
//! benchmark files (MODEL M1.3: octile moves without corner cutting).

use std::path::Path;

use hgsim::diagnostic::SourceFile;
use hgsim::lang::movingai;
use hgsim::model::{Grid, Moves, Point};
use std::sync::Arc;

use hgsim::world::paths::{Search, Topology};

fn load(path: &Path) -> Grid {
    let text = std::fs::read_to_string(path).unwrap();
    movingai::parse(&SourceFile::new(path.display().to_string(), text)).unwrap()
}

/// Checks every row of one `.scen` file; returns how many rows were compared.
fn check_scen(scen: &str, map: &str, rel_tol: f64) -> usize {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/maps/movingai");
    let grid = load(&dir.join(map));
    let text = std::fs::read_to_string(dir.join(scen)).unwrap();
    let mut search = Search::new(&Arc::new(Topology::of(&grid, Moves::Eight)));
    let mut rows = 0;
    for line in text.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let f: Vec<&str> = line.split('\t').collect();
        let num = |i: usize| f[i].trim().parse::<i64>().unwrap();
        let (sx, sy, gx, gy) = (num(4), num(5), num(6), num(7));
        let optimal: f64 = f[8].trim().parse().unwrap();
        let s = grid.index(Point::new(sx, sy)).unwrap();
        let g = grid.index(Point::new(gx, gy)).unwrap();
        search.run(&grid, s, f64::INFINITY, Some(g));
        let got = search
            .distance(g)
            .unwrap_or_else(|| panic!("{scen}: no path in {line}"));
        assert!(
            (got - optimal).abs() <= rel_tol * optimal.max(1.0),
            "{scen}: {line}: got {got}, optimal {optimal}"
        );
        rows += 1;
    }
    rows
}

#[test]
fn octile_lengths_match_every_movingai_scenario_file() {
    let files = [
        ("empty-32-32-even-10.scen", "empty-32-32.map", 512),
        ("random-32-32-10-even-10.scen", "random-32-32-10.map", 90),
        ("random-64-64-20-even-10.scen", "random-64-64-20.map", 220),
        ("room-64-64-8-even-1.scen", "room-64-64-8.map", 217),
        ("maze-32-32-2-even-10.scen", "maze-32-32-2.map", 260),
        ("maze-128-128-1-even-1.scen", "maze-128-128-1.map", 2040),
        ("den312d-even-10.scen", "den312d.map", 189),
        ("ht_chantry-even-1.scen", "ht_chantry.map", 460),
        (
            "warehouse-10-20-10-2-1-even-10.scen",
            "warehouse-10-20-10-2-1.map",
            450,
        ),
        ("Berlin_1_256-even-10.scen", "Berlin_1_256.map", 950),
        ("arena.map.scen", "arena.map", 130),
    ];
    for (scen, map, rows) in files {
        assert_eq!(check_scen(scen, map, 1e-6), rows, "{scen}");
    }
    // This file prints 6 significant digits (see its SOURCES.md).
    assert_eq!(check_scen("arena-alt.map.scen", "arena.map", 1e-5), 160);
}
