//! `hgsim replay`'s page: one self-contained HTML file (the template `replay.html`, its
//! script and styles inline, no network) with a [`Recording`] embedded as compact JSON.
//!
//! The JSON is columnar and delta-encoded, so that the paper's standard mission (100 × 100,
//! horizon 1000, some 8 000 events) stays within a few megabytes: per step its time as a
//! difference, and flat arrays of board cells, agent and task changes with a count per step.
//! The page rebuilds states exactly as [`Recording::snapshot`] does (the format is described
//! at [`data`]; the tests decode it in Rust too). Everything is written in a fixed order with
//! fixed number formats (serde_json's): the same recording gives the same bytes.

use serde::ser::{SerializeSeq, Serializer};
use serde::Serialize;

use crate::model::{CellIndex, Moves, Role, TICKS_PER_UNIT};
use crate::world::board::{HoldStatus, Known};
use crate::world::trace::{Event, JobRef, Margin, Naming, Xy};

use super::replay::{Recording, TaskStatus};
use super::svg::{colours, escape, short, team_colour, TRAIL_TICKS};

const TEMPLATE: &str = include_str!("replay.html");

/// The format name the page checks.
pub(crate) const FORMAT: &str = "hgsim-replay/1";

/// The page replaying `rec`.
pub fn page(rec: &Recording) -> String {
    let title = format!(
        "hgsim replay — {} — run {} (seed {})",
        rec.scenario, rec.run, rec.scenario_seed
    );
    let data = data(rec);
    // The template has each marker exactly once (a test checks it).
    TEMPLATE
        .replacen("__HGSIM_TITLE__", &escape(&title), 1)
        .replacen("__HGSIM_DATA__", &data, 1)
}

/// A number rounded to four significant digits for display (gains, candidate distances);
/// `None` (JSON `null`) when not finite.
fn rounded(x: f64) -> Option<f64> {
    x.is_finite()
        .then(|| short(x).parse().expect("`short` writes a number"))
}

/// A job as one integer: a frontier cell `c` is `2c`, task `t` is `2t + 1`.
fn job_code(rec: &Recording, job: JobRef) -> i64 {
    match job {
        JobRef::Frontier(xy) => 2 * xy.index(rec.width()) as i64,
        JobRef::Task(t) => 2 * t as i64 + 1,
    }
}

fn margin_code(m: Margin) -> i32 {
    match m {
        Margin::Cpm => 1,
        Margin::Upm => 0,
    }
}

/// The page's data, field by field (see [`data`]); serialised by serde_json.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct PageData<'a> {
    format: &'static str,
    scenario: &'a str,
    run: u32,
    seed: u64,
    /// The run's own seed, as text: it does not fit a JavaScript number.
    run_seed: String,
    width: u32,
    height: u32,
    moves: u8,
    tpu: u64,
    horizon: u64,
    end: u64,
    decay: Option<u64>,
    trail: u64,
    fade: f64,
    colours: Colours,
    teams: Vec<TeamData<'a>>,
    agents: Vec<AgentData>,
    grid: Vec<u32>,
    task_cells: &'a [CellIndex],
    dt: Vec<u64>,
    cn: Vec<usize>,
    cc: Vec<u64>,
    an: Vec<usize>,
    ac: Flat<AgentChange>,
    kn: Vec<usize>,
    kc: Vec<u32>,
    ev: Vec<String>,
    dc: Vec<DecisionRow>,
}

#[derive(Serialize)]
struct Colours {
    unknown: &'static str,
    hidden: &'static str,
    free: &'static str,
    obstacle: &'static str,
    frontier: &'static str,
    task: &'static str,
    gathered: &'static str,
    ink: &'static str,
}

#[derive(Serialize)]
struct TeamData<'a> {
    name: &'static str,
    role: &'static str,
    strategy: &'a str,
    colour: &'static str,
    weight: f64,
    rc: f64,
    ru: f64,
    first: u32,
    count: u32,
}

#[derive(Serialize)]
struct AgentData {
    id: u32,
    team: usize,
    index: u32,
    label: String,
}

/// Records written one after another into one flat JSON array, which the page reads by
/// stride: much smaller than an array or object per record.
struct Flat<T>(Vec<T>);

/// An agent's changed state at a step: 7 numbers.
struct AgentChange {
    agent: u32,
    cell: CellIndex,
    /// Exact (shortest round-trip form), so that the page's end equals the run's report.
    distance: f64,
    tasks: u32,
    hunted: u32,
    job: i64,
    status: u8,
}

impl Serialize for Flat<AgentChange> {
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        let mut seq = ser.serialize_seq(Some(7 * self.0.len()))?;
        for c in &self.0 {
            seq.serialize_element(&c.agent)?;
            seq.serialize_element(&c.cell)?;
            seq.serialize_element(&c.distance)?;
            seq.serialize_element(&c.tasks)?;
            seq.serialize_element(&c.hunted)?;
            seq.serialize_element(&c.job)?;
            seq.serialize_element(&c.status)?;
        }
        seq.end()
    }
}

/// A candidate of a decision: job, margin, distance, gain.
type CandidateRow = (i64, i32, Option<f64>, Option<f64>);

/// One decision: `[step, agent, job, margin, distance, gain, took_from, weighed, [job,
/// margin, distance, gain, …]]`.
struct DecisionRow {
    step: usize,
    agent: u32,
    job: i64,
    margin: i32,
    distance: Option<f64>,
    gain: Option<f64>,
    took_from: i64,
    weighed: usize,
    best: Vec<CandidateRow>,
}

/// A decision's candidates, flat.
struct Candidates<'a>(&'a [CandidateRow]);

impl Serialize for Candidates<'_> {
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        let mut seq = ser.serialize_seq(Some(4 * self.0.len()))?;
        for (job, margin, distance, gain) in self.0 {
            seq.serialize_element(job)?;
            seq.serialize_element(margin)?;
            seq.serialize_element(distance)?;
            seq.serialize_element(gain)?;
        }
        seq.end()
    }
}

impl Serialize for DecisionRow {
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        let mut seq = ser.serialize_seq(Some(9))?;
        seq.serialize_element(&self.step)?;
        seq.serialize_element(&self.agent)?;
        seq.serialize_element(&self.job)?;
        seq.serialize_element(&self.margin)?;
        seq.serialize_element(&self.distance)?;
        seq.serialize_element(&self.gain)?;
        seq.serialize_element(&self.took_from)?;
        seq.serialize_element(&self.weighed)?;
        seq.serialize_element(&Candidates(&self.best))?;
        seq.end()
    }
}

/// The recording as the page reads it. Fields (times in ticks, cells as indices `y·W + x`):
/// - `width`, `height`, `moves`, `tpu` (ticks per time unit), `horizon`, `end`, `decay`
///   (or null); `grid`: run lengths of free and obstacle cells in index order, free first.
/// - `teams` (`name`, `strategy`, `weight`, `rc`, `ru`, `first`, `count`), `agents` (`id`,
///   `team`, `index`, `label`), `taskCells` (each task's cell by id).
/// - Per step `k`: `dt[k]`, its time minus the previous step's; `cn[k]` board cells in `cc`,
///   each `3·δ + s` with `δ` the cell minus the step's previous cell (0 before the first) and
///   `s` 0 = decayed to unknown, 1 = seen free, 2 = seen obstacle (seen: last seen now);
///   `an[k]` agent changes in `ac`, 7 numbers each: agent, cell, distance, tasks, hunted, job
///   (-1 none, `2c` frontier `c`, `2t + 1` task `t`), status (1 locked/CPM, 0 pending/UPM);
///   `kn[k]` task changes in `kc`, 2 numbers each: task, status (0 undetected, 1 detected,
///   2 gathered); `ev[k]`, the step's trace events in words.
/// - `dc`: decisions, each `[step, agent, job (-1: idle), margin (1 CPM, 0 UPM, -1), distance,
///   gain, took_from (-1), weighed, [job, margin, distance, gain, …]]` with the kept candidates.
pub fn data(rec: &Recording) -> String {
    let teams = rec
        .teams
        .iter()
        .map(|t| TeamData {
            name: t.role.name(),
            role: match t.role {
                Role::Hunters => "hunter",
                Role::Gatherers => "gatherer",
                Role::Generalists => "generalist",
            },
            strategy: &t.strategy,
            colour: team_colour(t.role),
            weight: t.weight,
            rc: t.certain,
            ru: t.uncertain,
            first: t.first,
            count: t.count,
        })
        .collect();
    let agents = rec
        .agents
        .iter()
        .map(|a| AgentData {
            id: a.id,
            team: a.team,
            index: a.index,
            label: a.label(),
        })
        .collect();
    // The true map as run lengths, free cells first.
    let mut grid = Vec::new();
    let mut free = true;
    let mut n = 0u32;
    for &cell_free in rec.grid.cells() {
        if cell_free == free {
            n += 1;
        } else {
            grid.push(n);
            free = cell_free;
            n = 1;
        }
    }
    grid.push(n);
    let mut prev = 0;
    let dt = rec
        .steps
        .iter()
        .map(|s| {
            let d = s.at - prev;
            prev = s.at;
            d
        })
        .collect();
    let cc = rec
        .steps
        .iter()
        .flat_map(|s| {
            let mut prev = 0;
            s.cells.iter().map(move |&(c, k)| {
                let code = 3 * (c - prev) as u64
                    + match k {
                        Known::Unknown => 0,
                        Known::Free => 1,
                        Known::Obstacle => 2,
                    };
                prev = c;
                code
            })
        })
        .collect();
    let ac = rec
        .steps
        .iter()
        .flat_map(|s| {
            s.agents.iter().map(|(a, st)| {
                let (job, status) = match st.job {
                    None => (-1i64, 0),
                    Some(j) => (
                        match j.target {
                            crate::world::agents::JobTarget::Frontier(c) => 2 * c as i64,
                            crate::world::agents::JobTarget::Task(t) => 2 * t as i64 + 1,
                        },
                        match j.status {
                            HoldStatus::Locked => 1,
                            HoldStatus::Pending => 0,
                        },
                    ),
                };
                AgentChange {
                    agent: *a,
                    cell: st.pos,
                    distance: st.distance,
                    tasks: st.tasks,
                    hunted: st.hunted,
                    job,
                    status,
                }
            })
        })
        .collect();
    let kc = rec
        .steps
        .iter()
        .flat_map(|s| {
            s.tasks.iter().flat_map(|&(t, status)| {
                [
                    t,
                    match status {
                        TaskStatus::Undetected => 0,
                        TaskStatus::Detected => 1,
                        TaskStatus::Gathered => 2,
                    },
                ]
            })
        })
        .collect();
    let ev = rec
        .steps
        .iter()
        .map(|s| {
            let words: Vec<String> = s.events.iter().map(|e| describe(rec, e)).collect();
            words.join("; ")
        })
        .collect();
    let dc = rec
        .steps
        .iter()
        .enumerate()
        .flat_map(|(k, s)| {
            s.decisions.iter().map(move |d| DecisionRow {
                step: k,
                agent: d.agent,
                job: d.job.map_or(-1, |j| job_code(rec, j)),
                margin: d.margin.map_or(-1, margin_code),
                distance: rounded(d.distance),
                gain: rounded(d.gain),
                took_from: d.took_from.map_or(-1, i64::from),
                weighed: d.weighed,
                best: d
                    .best
                    .iter()
                    .map(|c| {
                        (
                            job_code(rec, c.job),
                            margin_code(c.margin),
                            rounded(c.distance),
                            rounded(c.gain),
                        )
                    })
                    .collect(),
            })
        })
        .collect();
    let page = PageData {
        format: FORMAT,
        scenario: &rec.scenario,
        run: rec.run,
        seed: rec.scenario_seed,
        run_seed: rec.seed.to_string(),
        width: rec.width(),
        height: rec.height(),
        moves: match rec.moves {
            Moves::Four => 4,
            Moves::Eight => 8,
        },
        tpu: TICKS_PER_UNIT,
        horizon: rec.horizon,
        end: rec.end,
        decay: rec.decay,
        trail: TRAIL_TICKS,
        fade: colours::FADE,
        colours: Colours {
            unknown: colours::UNKNOWN,
            hidden: colours::HIDDEN_OBSTACLE,
            free: colours::FREE,
            obstacle: colours::OBSTACLE,
            frontier: colours::FRONTIER,
            task: colours::TASK,
            gathered: colours::GATHERED,
            ink: colours::INK,
        },
        teams,
        agents,
        grid,
        task_cells: &rec.task_cells,
        dt,
        cn: rec.steps.iter().map(|s| s.cells.len()).collect(),
        cc,
        an: rec.steps.iter().map(|s| s.agents.len()).collect(),
        ac: Flat(ac),
        kn: rec.steps.iter().map(|s| s.tasks.len()).collect(),
        kc,
        ev,
        dc,
    };
    // `<` can only stand inside a JSON string, where `\u003c` means the same: then the data
    // never holds `</script>`, whatever a scenario's name says.
    serde_json::to_string(&page)
        .expect("the page's data serialises")
        .replace('<', "\\u003c")
}

fn cell(xy: Xy) -> String {
    format!("({}, {})", xy.0, xy.1)
}

fn job(j: JobRef) -> String {
    match j {
        JobRef::Frontier(xy) => format!("frontier {}", cell(xy)),
        JobRef::Task(t) => format!("task {t}"),
    }
}

fn margin(m: Margin) -> &'static str {
    match m {
        Margin::Cpm => "CPM",
        Margin::Upm => "UPM",
    }
}

/// One trace event in words, with agents by their labels.
pub fn describe(rec: &Recording, e: &Event) -> String {
    let who = |a: u32| {
        rec.agents
            .get(a as usize)
            .map_or_else(|| format!("agent {a}"), |i| i.label())
    };
    match e {
        Event::Place { agent, cell: c, .. } => format!("{} placed at {}", who(*agent), cell(*c)),
        Event::Task { task, cell: c } => format!("task {task} placed at {}", cell(*c)),
        Event::Spawn { task, cell: c } => format!("task {task} spawns at {}", cell(*c)),
        Event::Detect { hunter, tasks } => {
            let list: Vec<String> = tasks.iter().map(|t| t.to_string()).collect();
            let s = if tasks.len() == 1 { "" } else { "s" };
            format!("{} detects task{s} {}", who(*hunter), list.join(", "))
        }
        Event::Decide {
            agent,
            job: j,
            margin: m,
            took_from,
            ..
        } => {
            let from = took_from.map_or(String::new(), |f| format!(", taking it from {}", who(f)));
            format!("{} takes {} ({}){from}", who(*agent), job(*j), margin(*m))
        }
        Event::Flight {
            agent,
            dx,
            dy,
            steps,
        } => format!("{} flies {steps} steps towards ({dx}, {dy})", who(*agent)),
        Event::Idle { agent } => format!("{} is idle", who(*agent)),
        Event::Wake { agent } => format!("{} wakes", who(*agent)),
        Event::Arrive { agent, cell: c } => format!("{} arrives at {}", who(*agent), cell(*c)),
        Event::Lock { agent, job: j } => format!("{} locks {}", who(*agent), job(*j)),
        Event::Lost { agent, job: j } => format!("{} lost {}", who(*agent), job(*j)),
        Event::Done { agent, job: j } => format!("{} is done with {}", who(*agent), job(*j)),
        Event::Release { agent, job: j } => format!("{} releases {}", who(*agent), job(*j)),
        Event::Gather { agent, task } => format!("{} gathers task {task}", who(*agent)),
        Event::Bump { agent, cell: c } => format!("{} bumps into {}", who(*agent), cell(*c)),
        Event::Decay { cell: c } => format!("{} decays", cell(*c)),
        Event::Stop { agent } => format!("{} stops to trade", who(*agent)),
        // A protocol's own events say themselves what they mean.
        Event::Protocol(p) => (p.words)(
            p,
            &Naming {
                agent: &who,
                amount: &short,
            },
        ),
    }
}

/// A short description of a page for the command's message: its size in kB or MB.
pub(crate) fn size_words(bytes: usize) -> String {
    if bytes >= 1 << 20 {
        format!("{:.1} MB", bytes as f64 / (1 << 20) as f64)
    } else {
        format!("{} kB", bytes.div_ceil(1024))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnostic::SourceFile;
    use crate::model::Scenario;
    use crate::report::replay::{AgentState, Snapshot};
    use crate::world::agents::{Job, JobTarget};
    use serde_json::Value;

    fn scenario(text: &str) -> Scenario {
        crate::lang::check_source(SourceFile::new("t.hgs", text), std::path::Path::new("."))
            .scenario
            .expect("valid")
    }

    const BUSY: &str = r#"scenario "busy </script><b>" {
        seed 11 horizon 120 runs 1
        map { size 20 x 14 moves 8 wall (7, 0) to (7, 9) }
        tasks { count 4 respawn }
        knowledge { decay 25 }
        hunters { count 2 sensor 3 margins 4 .. 30 }
        gatherers { count 2 margins 5 .. 30 }
    }"#;

    fn embedded(page: &str) -> Value {
        let open = r#"<script type="application/json" id="replay-data">"#;
        let start = page.find(open).expect("data element") + open.len();
        let end = start + page[start..].find("</script>").expect("its end");
        serde_json::from_str(&page[start..end]).expect("the data is JSON")
    }

    fn ints(v: &Value) -> Vec<i64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_i64().unwrap())
            .collect()
    }

    /// Decodes the page's data the way its script does, and returns the state after each step.
    fn decode(d: &Value, rec: &Recording) -> Vec<Snapshot> {
        let (w, h) = (
            d["width"].as_u64().unwrap() as u32,
            d["height"].as_u64().unwrap() as u32,
        );
        let dt = ints(&d["dt"]);
        let (cn, cc) = (ints(&d["cn"]), ints(&d["cc"]));
        let (an, ac) = (&d["an"], d["ac"].as_array().unwrap());
        let (kn, kc) = (ints(&d["kn"]), ints(&d["kc"]));
        let mut snap = Snapshot {
            step: 0,
            at: 0,
            width: w,
            height: h,
            known: vec![Known::Unknown; (w * h) as usize],
            last_seen: vec![0; (w * h) as usize],
            agents: Vec::new(),
            tasks: Vec::new(),
        };
        let (mut ci, mut ai, mut ki) = (0, 0, 0);
        let mut out = Vec::new();
        let mut t = 0;
        for k in 0..dt.len() {
            t += dt[k] as u64;
            snap.step = k;
            snap.at = t;
            let mut prev = 0;
            for _ in 0..cn[k] {
                let code = cc[ci];
                ci += 1;
                prev += code / 3;
                let c = prev as usize;
                snap.known[c] = [Known::Unknown, Known::Free, Known::Obstacle][(code % 3) as usize];
                if code % 3 != 0 {
                    snap.last_seen[c] = t;
                }
            }
            for _ in 0..an[k].as_u64().unwrap() {
                let f = |i: usize| &ac[ai + i];
                let a = f(0).as_u64().unwrap() as usize;
                let job = f(5).as_i64().unwrap();
                let status = if f(6).as_i64().unwrap() == 1 {
                    HoldStatus::Locked
                } else {
                    HoldStatus::Pending
                };
                let job = (job >= 0).then(|| {
                    let (target, cell) = if job % 2 == 0 {
                        (JobTarget::Frontier(job as u32 / 2), job as u32 / 2)
                    } else {
                        let t = (job as u32 - 1) / 2;
                        (JobTarget::Task(t), rec.task_cells[t as usize])
                    };
                    Job {
                        target,
                        cell,
                        status,
                    }
                });
                let state = AgentState {
                    pos: f(1).as_u64().unwrap() as u32,
                    distance: f(2).as_f64().unwrap(),
                    tasks: f(3).as_u64().unwrap() as u32,
                    hunted: f(4).as_u64().unwrap() as u32,
                    job,
                };
                if a < snap.agents.len() {
                    snap.agents[a] = state;
                } else {
                    snap.agents.push(state);
                }
                ai += 7;
            }
            for _ in 0..kn[k] {
                let (task, status) = (kc[ki] as usize, kc[ki + 1]);
                let status = [
                    TaskStatus::Undetected,
                    TaskStatus::Detected,
                    TaskStatus::Gathered,
                ][status as usize];
                if task < snap.tasks.len() {
                    snap.tasks[task] = status;
                } else {
                    snap.tasks.push(status);
                }
                ki += 2;
            }
            out.push(snap.clone());
        }
        out
    }

    #[test]
    fn the_pages_data_rebuilds_every_state_of_the_recording() {
        let rec = Recording::record(&scenario(BUSY), 0).unwrap();
        let page = page(&rec);
        let d = embedded(&page);
        assert_eq!(d["format"], FORMAT);
        assert_eq!(d["end"].as_u64().unwrap(), rec.end);
        // The true map, from its run lengths.
        let mut cells = Vec::new();
        let mut free = true;
        for n in ints(&d["grid"]) {
            cells.extend(std::iter::repeat_n(free, n as usize));
            free = !free;
        }
        assert_eq!(cells, rec.grid.cells());
        let states = decode(&d, &rec);
        assert_eq!(states.len(), rec.steps.len());
        for (k, s) in states.iter().enumerate() {
            assert_eq!(*s, rec.snapshot(k), "step {k}");
        }
        // Decisions point at real steps and agents; their candidates come in fours.
        for dc in d["dc"].as_array().unwrap() {
            let dc = dc.as_array().unwrap();
            assert!((dc[0].as_u64().unwrap() as usize) < rec.steps.len());
            assert!((dc[1].as_u64().unwrap() as usize) < rec.agents.len());
            assert_eq!(dc[8].as_array().unwrap().len() % 4, 0);
        }
        assert_eq!(d["ev"].as_array().unwrap().len(), rec.steps.len());
    }

    #[test]
    fn the_page_is_self_contained_and_its_name_cannot_close_the_script() {
        let rec = Recording::record(&scenario(BUSY), 0).unwrap();
        let page = page(&rec);
        assert_eq!(TEMPLATE.matches("__HGSIM_DATA__").count(), 1);
        assert_eq!(TEMPLATE.matches("__HGSIM_TITLE__").count(), 1);
        assert!(!page.contains("__HGSIM_"));
        // Nothing is fetched: no URLs, no external scripts, styles, images or fonts.
        for needle in [
            "http:", "https:", "src=", "<link", "@import", "url(", "fetch(",
        ] {
            assert!(!page.contains(needle), "the page contains {needle}");
        }
        // Only the two script elements of the template end a script.
        assert_eq!(page.matches("</script>").count(), 2);
        assert!(page.contains("busy \\u003c/script>\\u003cb>"));
        assert!(page.contains("<title>hgsim replay — busy &lt;/script&gt;&lt;b&gt;"));
        assert_eq!(embedded(&page)["scenario"], "busy </script><b>");
    }

    #[test]
    fn the_same_run_gives_the_same_bytes() {
        let s = scenario(BUSY);
        let a = page(&Recording::record(&s, 0).unwrap());
        let b = page(&Recording::record(&s, 0).unwrap());
        assert!(a == b);
    }

    #[test]
    fn events_are_described_with_agent_labels() {
        let rec = Recording::record(&scenario(BUSY), 0).unwrap();
        let e = Event::Decide {
            agent: 2,
            job: JobRef::Task(3),
            margin: Margin::Upm,
            distance: 4.0,
            gain: 0.5,
            took_from: Some(3),
            candidates: None,
        };
        assert_eq!(
            describe(&rec, &e),
            "G0 takes task 3 (UPM), taking it from G1"
        );
        let e = Event::Arrive {
            agent: 1,
            cell: Xy(3, 4),
        };
        assert_eq!(describe(&rec, &e), "H1 arrives at (3, 4)");
        assert_eq!(size_words(1536), "2 kB");
        assert_eq!(size_words(3 << 20), "3.0 MB");
    }
}
