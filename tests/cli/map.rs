//! `hgsim map` as a command (LANGUAGE L4.6, L4.7): map facts, and shortest path lengths checked
//! against the MovingAI benchmark's optimal lengths (MODEL M1.3) and against hand computations.

use std::path::{Path, PathBuf};
use std::process::Output;

use assert_cmd::Command;

fn hgsim() -> Command {
    Command::cargo_bin("hgsim").unwrap()
}

const MOVINGAI: &str = "tests/data/maps/movingai";

fn map(args: &[&str]) -> Output {
    hgsim().arg("map").args(args).output().unwrap()
}

fn stdout(out: &Output) -> String {
    String::from_utf8(out.stdout.clone()).unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8(out.stderr.clone()).unwrap()
}

/// The length `hgsim map --distance A B` prints last, on the last line.
fn distance(args: &[&str]) -> f64 {
    let out = map(args);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", stderr(&out));
    let text = stdout(&out);
    let last = text.lines().last().unwrap();
    assert!(last.starts_with("distance "), "{last}");
    last.split_whitespace()
        .last()
        .unwrap()
        .parse()
        .unwrap_or_else(|e| panic!("{last}: {e}"))
}

/// A MovingAI map's rows (after the `map` line), read independently of hgsim.
fn rows(path: &Path) -> Vec<Vec<bool>> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .skip_while(|l| l.trim() != "map")
        .skip(1)
        .filter(|l| !l.is_empty())
        .map(|l| l.chars().map(|c| matches!(c, '.' | 'G' | 'S')).collect())
        .collect()
}

/// Connected regions of free cells by 4-neighbour flood fill. Without corner cutting a
/// diagonal step joins cells that are also joined through an orthogonal one, so 8-connected
/// regions are the same (MODEL M1.3).
fn regions(free: &[Vec<bool>]) -> (usize, usize) {
    let (h, w) = (free.len(), free[0].len());
    let mut seen = vec![vec![false; w]; h];
    let (mut count, mut largest) = (0, 0);
    for y in 0..h {
        for x in 0..w {
            if !free[y][x] || seen[y][x] {
                continue;
            }
            count += 1;
            let mut size = 0;
            let mut stack = vec![(x, y)];
            seen[y][x] = true;
            while let Some((cx, cy)) = stack.pop() {
                size += 1;
                let neighbours = [
                    (cx.wrapping_sub(1), cy),
                    (cx + 1, cy),
                    (cx, cy.wrapping_sub(1)),
                    (cx, cy + 1),
                ];
                for (nx, ny) in neighbours {
                    if nx < w && ny < h && free[ny][nx] && !seen[ny][nx] {
                        seen[ny][nx] = true;
                        stack.push((nx, ny));
                    }
                }
            }
            largest = usize::max(largest, size);
        }
    }
    (count, largest)
}

#[test]
fn a_movingai_map_prints_its_size_free_cells_and_regions() {
    for name in ["arena.map", "random-32-32-10.map", "Berlin_1_256.map"] {
        let path = Path::new(MOVINGAI).join(name);
        let free = rows(&path);
        let (h, w) = (free.len(), free[0].len());
        let n_free: usize = free.iter().map(|r| r.iter().filter(|&&f| f).count()).sum();
        let (count, largest) = regions(&free);
        for moves in ["4", "8"] {
            let out = map(&[path.to_str().unwrap(), "--moves", moves]);
            assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
            let text = stdout(&out);
            for line in [
                format!("size: {w} x {h} ({} cells)", w * h),
                format!("free cells: {n_free}"),
                format!("obstacle cells: {}", w * h - n_free),
                format!("connected regions ({moves}-connected): {count} (largest {largest} cells)"),
            ] {
                assert!(
                    text.lines().any(|l| l == line),
                    "{name}: no `{line}`:\n{text}"
                );
            }
        }
    }
}

#[test]
fn octile_lengths_match_the_optimal_lengths_of_every_movingai_scenario_file() {
    let mut scen_files: Vec<PathBuf> = std::fs::read_dir(MOVINGAI)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "scen"))
        .collect();
    scen_files.sort();
    assert_eq!(scen_files.len(), 12, "the files of SOURCES.md");
    for scen in &scen_files {
        let file_name = scen.file_name().unwrap().to_string_lossy().into_owned();
        // `arena-alt.map.scen` prints 6 significant digits (SOURCES.md).
        let tolerance = if file_name == "arena-alt.map.scen" {
            1e-5
        } else {
            1e-6
        };
        let text = std::fs::read_to_string(scen).unwrap();
        let lines: Vec<&str> = text
            .lines()
            .skip(1)
            .filter(|l| !l.trim().is_empty())
            .collect();
        assert!(lines.len() >= 15, "{file_name}");
        // About 15 rows spread over the file, first and last included.
        let picks: Vec<usize> = (0..15).map(|k| k * (lines.len() - 1) / 14).collect();
        for &i in &picks {
            let f: Vec<&str> = lines[i].split('\t').collect();
            assert_eq!(f.len(), 9, "{file_name}: {}", lines[i]);
            // The map is named by its base name (`arena-alt` writes `maps/dao/arena.map`).
            let map_name = Path::new(f[1]).file_name().unwrap();
            let map_path = Path::new(MOVINGAI).join(map_name);
            let (start, goal) = (format!("{},{}", f[4], f[5]), format!("{},{}", f[6], f[7]));
            let optimal: f64 = f[8].trim().parse().unwrap();
            let got = distance(&[map_path.to_str().unwrap(), "--distance", &start, &goal]);
            assert!(
                (got - optimal).abs() <= tolerance * optimal.max(1.0),
                "{file_name} row {i}: {start} -> {goal}: hgsim {got}, optimal {optimal}"
            );
        }
    }
}

/// A 5 × 3 map with one obstacle at (1, 1).
fn small_map(dir: &Path) -> PathBuf {
    let path = dir.join("small.map");
    std::fs::write(
        &path,
        "type octile\nheight 3\nwidth 5\nmap\n.....\n.@...\n.....\n",
    )
    .unwrap();
    path
}

#[test]
fn moves_4_gives_the_4_connected_length_and_a_map_file_defaults_to_8() {
    let dir = tempfile::tempdir().unwrap();
    let path = small_map(dir.path());
    let path = path.to_str().unwrap();
    // (0, 0) -> (4, 2): 4 + 2 straight steps. Octile: the obstacle (1, 1) forbids the
    // diagonals (0, 0) -> (1, 1), (1, 0) -> (2, 1) and (0, 1) -> (1, 2) (no corner cutting), so
    // the best is (1, 0), (2, 0) straight, then (3, 1), (4, 2) diagonally: 2 + 2√2.
    assert_eq!(
        distance(&[path, "--moves", "4", "--distance", "0,0", "4,2"]),
        6.0
    );
    let octile = distance(&[path, "--distance", "0,0", "4,2"]);
    assert!(
        (octile - (2.0 + 2.0 * 2f64.sqrt())).abs() < 1e-12,
        "{octile}"
    );
    assert_eq!(
        distance(&[path, "--moves", "8", "--distance", "0,0", "4,2"]),
        octile
    );
}

#[test]
fn a_scenario_file_gives_its_own_map_and_moves() {
    // cpm-lock.hgs: an open 16 × 10 room, 4-connected by default.
    let open = "tests/golden/cpm-lock.hgs";
    assert_eq!(distance(&[open, "--distance", "0,0", "15,9"]), 24.0);
    let octile = distance(&[open, "--moves", "8", "--distance", "0,0", "15,9"]);
    assert!(
        (octile - (6.0 + 9.0 * 2f64.sqrt())).abs() < 1e-12,
        "{octile}"
    );
    // bump-replan.hgs: 8-connected, a pillar at (1, 2) blocks the diagonal (1, 1) -> (2, 2),
    // so (0, 0) -> (3, 3) takes 2 straight steps and 2 diagonals, not 3 diagonals.
    let pillar = "tests/golden/bump-replan.hgs";
    let out = map(&[pillar]);
    assert!(stdout(&out).contains("free cells: 119"), "{}", stdout(&out));
    let around = distance(&[pillar, "--distance", "0,0", "3,3"]);
    assert!(
        (around - (2.0 + 2.0 * 2f64.sqrt())).abs() < 1e-12,
        "{around}"
    );
    assert_eq!(
        distance(&[pillar, "--moves", "4", "--distance", "0,0", "3,3"]),
        6.0
    );
}

#[test]
fn an_obstacle_or_a_cell_off_the_map_exits_1_with_a_message() {
    let arena = Path::new(MOVINGAI).join("arena.map");
    let arena = arena.to_str().unwrap();
    // (19, 26) is free (a start of arena.map.scen); (0, 0) is an obstacle; (49, 3) is off.
    for (cell, message) in [
        ("0,0", "(0, 0) is an obstacle"),
        ("49,3", "(49, 3) is outside the 49 x 49 map"),
        ("19,-1", "(19, -1) is outside"),
        ("nineteen", "`nineteen` is not a cell"),
    ] {
        let out = map(&[arena, "--distance", "19,26", cell]);
        assert_eq!(out.status.code(), Some(1), "{cell}");
        assert!(stderr(&out).contains(message), "{cell}: {}", stderr(&out));
    }
}

#[test]
fn a_rejected_distance_prints_no_map_facts() {
    let arena = Path::new(MOVINGAI).join("arena.map");
    let out = map(&[arena.to_str().unwrap(), "--distance", "19,26", "0,0"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(stdout(&out), "", "stderr: {}", stderr(&out));
}

#[test]
fn an_unreadable_map_file_exits_2_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no-such.map");
    let out = map(&[missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains(missing.to_str().unwrap()),
        "{}",
        stderr(&out)
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn a_malformed_map_file_exits_1_with_a_diagnostic_at_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ragged.map");
    // The second row (line 6 of the file) is one cell short.
    std::fs::write(
        &path,
        "type octile\nheight 3\nwidth 5\nmap\n.....\n.@..\n.....\n",
    )
    .unwrap();
    let out = map(&[path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(err.contains(&format!("{}:6:", path.display())), "{err}");
    assert!(
        err.contains("row 2 has 4 cells, but the map is 5 wide"),
        "{err}"
    );
    assert!(out.stdout.is_empty());

    let path = dir.path().join("misspelt.map");
    std::fs::write(&path, "type octile\nheigth 3\nwidth 5\nmap\n.....\n").unwrap();
    let out = map(&[path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(err.contains(&format!("{}:2:1", path.display())), "{err}");
    assert!(
        err.contains("unknown MovingAI header line `heigth`"),
        "{err}"
    );
}
