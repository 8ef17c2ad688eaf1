//! Map loading (LANGUAGE L2.1 `file`, MODEL M9.12): every map under `tests/data/maps/` loads
//! with the right size and obstacle count, directly and through a scenario's `file "…"`; and
//! problems in a map file point into that file with its name, line and column.
//!
//! The expected counts were made independently of hgsim, with a one-off
//! `awk '… gsub(/[.GS]/, "") …'` over the rows (every character other than `.`, `G`, `S` is an
//! obstacle), and agree with a Python count.

use std::path::Path;

use hgsim::diagnostic::SourceFile;
use hgsim::lang::{check_file, check_source, movingai};

/// (file, width, height, obstacle cells)
const MAPS: [(&str, u32, u32, usize); 12] = [
    ("authors/dadvar2020-map1.map", 100, 100, 2952),
    ("movingai/Berlin_1_256.map", 256, 256, 17996),
    ("movingai/arena.map", 49, 49, 347),
    ("movingai/den312d.map", 65, 81, 2820),
    ("movingai/empty-32-32.map", 32, 32, 0),
    ("movingai/ht_chantry.map", 162, 141, 15381),
    ("movingai/maze-128-128-1.map", 128, 128, 8193),
    ("movingai/maze-32-32-2.map", 32, 32, 358),
    ("movingai/random-32-32-10.map", 32, 32, 102),
    ("movingai/random-64-64-20.map", 64, 64, 826),
    ("movingai/room-64-64-8.map", 64, 64, 864),
    ("movingai/warehouse-10-20-10-2-1.map", 161, 63, 4444),
];

#[test]
fn every_test_map_parses_with_its_size_and_obstacles() {
    for (file, w, h, obstacles) in MAPS {
        let path = Path::new("tests/data/maps").join(file);
        let text = std::fs::read_to_string(&path).unwrap();
        let grid = movingai::parse(&SourceFile::new(file, text))
            .unwrap_or_else(|d| panic!("{file}: {d:#?}"));
        assert_eq!((grid.width(), grid.height()), (w, h), "{file}");
        assert_eq!(grid.obstacle_count(), obstacles, "{file}");
    }
}

#[test]
fn every_test_map_loads_through_a_scenario_file_statement() {
    for (file, w, h, obstacles) in MAPS {
        // Random starts: some of these maps have no free border cell.
        let text = format!(
            "scenario \"m\" {{ map {{ file \"maps/{file}\" }} tasks {{ count 5 }} \
             hunters {{ count 1 start random }} gatherers {{ count 1 start random }} }}"
        );
        let c = check_source(SourceFile::new("m.hgs", text), Path::new("tests/data"));
        assert!(c.diagnostics.is_empty(), "{file}: {:#?}", c.diagnostics);
        let s = c.scenario.unwrap();
        assert_eq!((s.grid.width(), s.grid.height()), (w, h), "{file}");
        assert_eq!(s.grid.obstacle_count(), obstacles, "{file}");
    }
}

#[test]
fn map_file_problems_point_into_the_map_file() {
    let dir = tempfile::tempdir().unwrap();
    let map = "type octile\nheight 2\nwidth 4\nmap\n....\n..@@@\n";
    std::fs::write(dir.path().join("bad.map"), map).unwrap();
    let hgs = dir.path().join("s.hgs");
    std::fs::write(
        &hgs,
        "scenario \"s\" {\n  map { file \"bad.map\" }\n  hunters { count 1 }\n  gatherers { count 1 }\n}\n",
    )
    .unwrap();
    let c = check_file(&hgs);
    assert!(c.scenario.is_none());
    assert_eq!(c.diagnostics.len(), 1, "{:#?}", c.diagnostics);
    let d = &c.diagnostics[0];
    let (name, line, col) = d.position().unwrap();
    assert!(name.ends_with("bad.map"), "{name}");
    assert_eq!(
        (line, col),
        (6, 5),
        "the fifth cell of the second row is beyond the width"
    );
    assert!(d.message.contains("row 2 has 5 cells"), "{}", d.message);
    // The statement that loaded it is named too.
    let (related, _) = &d.related[0];
    assert!(related.source.name.ends_with("s.hgs"));
    assert_eq!(related.source.line_col(related.span.start), (2, 14));
}

#[test]
fn map_file_header_problems_are_reported_with_their_line() {
    let text = "type octile\nheight 2\nwidht 4\nmap\n....\n....\n";
    let e = movingai::parse(&SourceFile::new("h.map", text)).unwrap_err();
    assert_eq!(e[0].position().unwrap(), ("h.map".to_string(), 3, 1));
    assert!(e[0].message.contains("widht"));
}

#[test]
fn the_sparse_density_family_holds_sparse_hgs_own_map_and_nests() {
    // scenarios/paper/sparse-density.hgs at its own density 8.28% is sparse.hgs's 70-block
    // map, cell for cell; its densest point (25%) keeps every obstacle of it.
    let family = check_file(Path::new("scenarios/paper/sparse-density.hgs"))
        .scenario
        .expect("valid");
    let sparse = check_file(Path::new("scenarios/paper/sparse.hgs"))
        .scenario
        .expect("valid");
    assert_eq!(family.grid, sparse.grid);
    let path: hgsim::model::ParamPath = "map.density".parse().unwrap();
    let densest = family
        .with_sets(&[(path, hgsim::model::Value::Percent(0.25))])
        .expect("valid");
    let cells = densest.grid.len();
    assert!(densest.grid.obstacle_count() * 4 >= cells);
    for (i, &free) in sparse.grid.cells().iter().enumerate() {
        assert!(free || !densest.grid.cells()[i], "cell {i}");
    }
}
