//! `scenario "x" extends "base.hgs"` (issue 11.7, docs/language.md, "Sharing a base"): what
//! overrides what, chains and their relative paths, where diagnostics point, `--explain`'s
//! merged view, `fmt`, and the paper's converted files, which must lower exactly as the flat
//! files they replaced.

use std::path::{Path, PathBuf};

use hgsim::diagnostic::SourceFile;
use hgsim::lang::{check_file, check_source, explain, fmt::format_source};
use hgsim::model::{MapOp, Moves, Point, Role, Scenario, Start, StrategySpec};

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).unwrap();
    }
    std::fs::write(&path, text).unwrap();
    path
}

fn valid(path: &Path) -> Scenario {
    let checked = check_file(path);
    assert!(
        checked.diagnostics.iter().all(|d| !d.is_error()),
        "{}: {:#?}",
        path.display(),
        checked.diagnostics
    );
    checked.scenario.expect("valid")
}

const BASE: &str = r#"scenario "base" {
  seed 7
  runs 3
  map {
    size 30 x 20
    moves 8
    wall (10, 0) to (10, 9)
  }
  tasks { count 5 }
  hunters {
    count 2
    sensor 4
    margins 5 .. 50
    strategy negotiation { incomes 100 100 100 margins 0.2 0.2 }
  }
  gatherers { count 1 strategy negotiation { wait 20 } }
}

experiment {
  runs 2
  vary gatherers.coordination over [0, 0.5]
  plot eta_total
}
"#;

#[test]
fn settings_override_one_by_one_and_blocks_merge() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "base.hgs", BASE);
    let child = write(
        dir.path(),
        "child.hgs",
        r#"scenario "child" extends "base.hgs" {
  runs 4
  map { block (20, 5) to (21, 6) }
  hunters { count 3 }
}
"#,
    );
    let s = valid(&child);
    let base = valid(&dir.path().join("base.hgs"));
    assert_eq!(s.name, "child", "the name is the extending file's");
    assert_eq!(
        (s.seed, s.runs),
        (7, 4),
        "seed from the base, runs overridden"
    );
    assert_eq!(s.map.size, Some((30, 20)));
    assert_eq!(
        s.map.moves,
        Moves::Eight,
        "a map setting the child leaves stays"
    );
    assert_eq!(
        s.map.ops,
        vec![
            MapOp::Wall {
                from: Point::new(10, 0),
                to: Point::new(10, 9),
                width: 1
            },
            MapOp::Block {
                from: Point::new(20, 5),
                to: Point::new(21, 6)
            }
        ],
        "the child's primitives come after the base's"
    );
    let h = s.team(Role::Hunters).unwrap();
    let bh = base.team(Role::Hunters).unwrap();
    assert_eq!(h.count, 3);
    assert_eq!(
        (h.sensor, h.margins.certain, h.margins.uncertain),
        (Some(4.0), 5.0, 50.0),
        "the team block merges: what the child does not write stays"
    );
    assert_eq!(
        h.strategy, bh.strategy,
        "the strategy and its settings stay"
    );
    assert_eq!(s.gatherers, base.gatherers);
    assert_eq!(
        s.experiment, base.experiment,
        "no experiment here: the base's"
    );
}

#[test]
fn an_experiment_replaces_the_bases_whole() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "base.hgs", BASE);
    let child = write(
        dir.path(),
        "child.hgs",
        "scenario \"child\" extends \"base.hgs\" {}\nexperiment { runs 5 vary hunters.count over [1, 2, 3] }\n",
    );
    let e = valid(&child).experiment.unwrap();
    assert_eq!(e.runs, Some(5));
    assert_eq!(
        e.varies.len(),
        1,
        "not the product with the base's sweep of μ"
    );
    assert!(
        e.plots.is_empty(),
        "the base's plots went with its experiment"
    );
}

#[test]
fn a_strategy_keeps_its_settings_unless_another_is_named() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "base.hgs", BASE);
    let same = write(
        dir.path(),
        "same.hgs",
        "scenario \"same\" extends \"base.hgs\" { hunters { strategy negotiation { margins 0.05 0.05 } } }\n",
    );
    let StrategySpec::Negotiation(n) = valid(&same).team(Role::Hunters).unwrap().strategy else {
        panic!("negotiation")
    };
    assert_eq!(n.margins, (0.05, 0.05));
    assert_eq!(n.incomes, [100.0; 3], "the base's incomes stay");
    // The shared waiting limit written here on the hunters holds for both teams, over the
    // gatherers' `wait 20` of the base (MODEL M8.6: shared by the two teams).
    let wait = write(
        dir.path(),
        "wait.hgs",
        "scenario \"wait\" extends \"base.hgs\" { hunters { strategy negotiation { wait 30 } } }\n",
    );
    let s = valid(&wait);
    for role in [Role::Hunters, Role::Gatherers] {
        let StrategySpec::Negotiation(n) = s.team(role).unwrap().strategy else {
            panic!("negotiation")
        };
        assert_eq!(n.wait, 30.0, "{role:?}");
    }
    let other = write(
        dir.path(),
        "other.hgs",
        "scenario \"other\" extends \"base.hgs\" { hunters { strategy eg } gatherers { strategy eg } }\n",
    );
    assert_eq!(
        valid(&other).team(Role::Hunters).unwrap().strategy,
        StrategySpec::Eg
    );
}

#[test]
fn chains_resolve_each_path_from_its_own_file_and_map_files_follow() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        "maps/tiny.map",
        "type octile\nheight 4\nwidth 6\nmap\n......\n.@@...\n......\n......\n",
    );
    write(
        d,
        "bases/root.hgs",
        "scenario \"root\" { map { file \"../maps/tiny.map\" } tasks { count 3 } hunters { count 1 start (0, 0) } gatherers { count 1 start (5, 3) } }\n",
    );
    write(
        d,
        "bases/mid/mid.hgs",
        "scenario \"mid\" extends \"../root.hgs\" { seed 11 }\n",
    );
    let top = write(
        d,
        "figures/top.hgs",
        "scenario \"top\" extends \"../bases/mid/mid.hgs\" { hunters { count 2 start (0, 0) (0, 1) } }\n",
    );
    let s = valid(&top);
    assert_eq!(s.seed, 11);
    assert_eq!(s.grid.width(), 6);
    assert!(
        !s.grid.is_free_at(Point::new(1, 1)),
        "the map file was read"
    );
    assert_eq!(
        s.team(Role::Hunters).unwrap().start,
        Start::Cells(vec![Point::new(0, 0), Point::new(0, 1)])
    );
    // The merged view stands alone: no `extends`, the map file named from here, and it
    // reads back as an equal scenario from this file's directory.
    let text = explain(&s);
    assert!(!text.contains("extends"), "{text}");
    assert!(
        text.contains("file \"../bases/mid/../../maps/tiny.map\""),
        "{text}"
    );
    let again = check_source(
        SourceFile::new("again.hgs", text.clone()),
        &d.join("figures"),
    );
    assert_eq!(
        again.scenario.as_ref(),
        Some(&s),
        "{text}\n{:#?}",
        again.diagnostics
    );
    // Each value says which file gave it.
    let line = |needle: &str| {
        text.lines()
            .find(|l| l.trim_start().starts_with(needle))
            .unwrap_or_else(|| panic!("`{needle}` in\n{text}"))
            .to_string()
    };
    assert!(
        line("seed 11").ends_with("mid/mid.hgs"),
        "{}",
        line("seed 11")
    );
    assert!(
        line("file ").ends_with("bases/root.hgs"),
        "{}",
        line("file ")
    );
    assert!(
        !line("count 2").contains("# from"),
        "written here: {}",
        line("count 2")
    );
}

#[test]
fn a_base_met_again_is_a_cycle_and_deep_chains_stop() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Text without a path of its own (an editor's buffer): the cycle shows one level down.
    let buffer = check_source(
        SourceFile::new("buffer.hgs", "scenario \"a\" extends \"a.hgs\" {}"),
        d,
    );
    assert!(buffer.scenario.is_none());
    write(d, "a.hgs", "scenario \"a\" extends \"a.hgs\" {}\n");
    let c = check_file(&d.join("a.hgs"));
    assert_eq!(c.error_count(), 1, "{:#?}", c.diagnostics);
    assert!(c.diagnostics[0].message.ends_with("extends itself"));
    // 40 files in a line: refused at the 16th, each read once.
    for k in 0..40 {
        write(
            d,
            &format!("d{k}.hgs"),
            &format!("scenario \"d{k}\" extends \"d{}.hgs\" {{}}\n", k + 1),
        );
    }
    let c = check_file(&d.join("d0.hgs"));
    let d0 = &c.diagnostics[0];
    assert_eq!(c.error_count(), 1, "{:#?}", c.diagnostics);
    assert!(
        d0.message.starts_with("more than 16 files"),
        "{}",
        d0.message
    );
    assert_eq!(d0.position().unwrap().0, dir_name(d, "d15.hgs"));
    assert_eq!(
        d0.related.len(),
        15,
        "one `extended here` per file on the way"
    );
}

fn dir_name(d: &Path, name: &str) -> String {
    d.join(name).to_string_lossy().into_owned()
}

#[test]
fn fmt_keeps_extends() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "base.hgs", BASE);
    let child = write(
        dir.path(),
        "child.hgs",
        "scenario   \"c\"   extends  \"base.hgs\" {  runs 9 }\n",
    );
    let text = std::fs::read_to_string(&child).unwrap();
    let formatted = format_source(&SourceFile::new("child.hgs", text), dir.path()).unwrap();
    assert_eq!(
        formatted,
        "scenario \"c\" extends \"base.hgs\" {\n  runs 9\n}\n"
    );
}

/// The paper's files that repeated a base and now extend it, each with the commit before its
/// conversion. Each must lower to exactly the scenario its flat text did at that commit (golden
/// traces and experiment outputs follow from the scenario).
const CONVERTED: [(&str, &str); 22] = [
    ("scenarios/paper/figures/fig5-fairness.hgs", "2d95bbd"),
    (
        "scenarios/paper/figures/fig6a-hunter-margins.hgs",
        "2d95bbd",
    ),
    (
        "scenarios/paper/figures/fig6a-hunter-margins-full.hgs",
        "2d95bbd",
    ),
    (
        "scenarios/paper/figures/fig6b-gatherer-margins.hgs",
        "2d95bbd",
    ),
    (
        "scenarios/paper/figures/fig6b-gatherer-margins-full.hgs",
        "2d95bbd",
    ),
    ("scenarios/paper/figures/fig8-simple-mu-test.hgs", "2d95bbd"),
    (
        "scenarios/paper/figures/fig8-confined-mu-test.hgs",
        "2d95bbd",
    ),
    ("scenarios/paper/figures/fig8-sparse-mu-test.hgs", "2d95bbd"),
    ("scenarios/paper/figures/fig10-exploration.hgs", "2d95bbd"),
    ("scenarios/paper/figures/fig11-simple.hgs", "2d95bbd"),
    ("scenarios/paper/figures/fig11-confined.hgs", "2d95bbd"),
    ("scenarios/paper/figures/fig11-sparse.hgs", "2d95bbd"),
    (
        "scenarios/paper/figures/fig11-generalists-simple.hgs",
        "2d95bbd",
    ),
    (
        "scenarios/paper/figures/fig11-generalists-confined.hgs",
        "2d95bbd",
    ),
    (
        "scenarios/paper/figures/fig11-generalists-sparse.hgs",
        "2d95bbd",
    ),
    ("scenarios/paper/readings/lanes-simple.hgs", "2d95bbd"),
    ("scenarios/paper/figures/fig9-simple.hgs", "291c7f9"),
    (
        "scenarios/paper/readings/benchmark-margins-simple.hgs",
        "291c7f9",
    ),
    ("scenarios/paper/figures/fig9-sparse.hgs", "291c7f9"),
    (
        "scenarios/paper/readings/benchmark-margins-sparse.hgs",
        "291c7f9",
    ),
    ("scenarios/paper/figures/fig9-confined.hgs", "291c7f9"),
    (
        "scenarios/paper/readings/benchmark-margins-confined.hgs",
        "291c7f9",
    ),
];

#[test]
fn converted_paper_files_lower_as_their_flat_originals() {
    for (path, flat_at) in CONVERTED {
        let inside = std::process::Command::new("git")
            .args(["cat-file", "-e", &format!("{flat_at}^{{commit}}")])
            .output();
        if !inside.is_ok_and(|o| o.status.success()) {
            // A source tarball or a shallow clone: the flat texts are not at hand.
            eprintln!("skipped: commit {flat_at} is not in this checkout");
            return;
        }
        let new = valid(Path::new(path));
        let text = std::process::Command::new("git")
            .args(["show", &format!("{flat_at}:{path}")])
            .output()
            .unwrap();
        assert!(text.status.success(), "{path} at {flat_at}");
        let flat = String::from_utf8(text.stdout).unwrap();
        assert!(
            !flat.contains("extends"),
            "{path} at {flat_at} is the flat text"
        );
        let old = check_source(
            SourceFile::new(path, flat),
            Path::new(path).parent().unwrap(),
        )
        .scenario
        .unwrap_or_else(|| panic!("{path} at {flat_at} was valid"));
        // If a base is changed on purpose, its extending files change with it (that is the
        // point of a base): then this comparison is due to move to that commit.
        assert!(new == old, "{path} no longer lowers as it did at {flat_at}");
        assert!(
            std::fs::read_to_string(path)
                .unwrap()
                .contains(" extends \""),
            "{path} extends its base"
        );
    }
}
