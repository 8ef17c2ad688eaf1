//! `hgsim render`'s picture: a mission at one time as an SVG written by hand — the true map,
//! what the board knows, tasks, agents with their trails and jobs, a title and a legend.
//!
//! The map is a grid of cells, and most of a row is one colour: each run of equal cells in a
//! row is one `<rect>`, so a 100 × 100 mission is a few hundred rectangles, not 10 000. The
//! colours are [`colours`], which the HTML replay uses too. Elements carry classes (`agent`,
//! `task detected`, …) so that programs and tests can find them.

use std::fmt::Write as _;

use crate::kernel::Tick;
use crate::model::{CellIndex, Role, TICKS_PER_UNIT};
use crate::world::board::{HoldStatus, Known};

use super::replay::{Recording, Snapshot, TaskStatus};

/// The colours of a mission's pictures and replays.
pub mod colours {
    /// A free cell the board does not know.
    pub const UNKNOWN: &str = "#c9ced6";
    /// A true obstacle the board does not know.
    pub const HIDDEN_OBSTACLE: &str = "#8a9099";
    /// A cell known free, just seen.
    pub(crate) const FREE: &str = "#ffffff";
    /// A known obstacle, just seen.
    pub const OBSTACLE: &str = "#2b2f36";
    pub const FRONTIER: &str = "#f2a93b";
    pub const HUNTERS: &str = "#1f6fd1";
    pub const GATHERERS: &str = "#d6402b";
    pub(crate) const GENERALISTS: &str = "#8a45c4";
    pub(crate) const TASK: &str = "#15a34a";
    pub(crate) const GATHERED: &str = "#5b6470";
    pub(crate) const INK: &str = "#1d232b";
    /// How far towards "unknown" a known cell has faded when its decay is due: cells fade as
    /// they age, and turn unknown when they decay (MODEL M3.5).
    pub(crate) const FADE: f64 = 0.75;
}

/// The trail drawn behind each agent: its cells over the last this many ticks.
pub(crate) const TRAIL_TICKS: Tick = 50 * TICKS_PER_UNIT;

/// Steps of fading a picture distinguishes (a replay fades continuously).
const FADE_LEVELS: usize = 4;

/// The colour of a team's agents.
pub(crate) fn team_colour(role: Role) -> &'static str {
    match role {
        Role::Hunters => colours::HUNTERS,
        Role::Gatherers => colours::GATHERERS,
        Role::Generalists => colours::GENERALISTS,
    }
}

/// `a` mixed with `b` by `f` (0: `a`, 1: `b`), both `#rrggbb`.
pub(crate) fn mix(a: &str, b: &str, f: f64) -> String {
    let channel = |s: &str, i: usize| u8::from_str_radix(&s[1 + 2 * i..3 + 2 * i], 16).unwrap_or(0);
    let mut out = String::from("#");
    for i in 0..3 {
        let (x, y) = (channel(a, i) as f64, channel(b, i) as f64);
        let v = (x + (y - x) * f.clamp(0.0, 1.0)).round() as u8;
        let _ = write!(out, "{v:02x}");
    }
    out
}

/// A time in ticks as time units, without trailing zeros (`300`, `12.5`).
pub(crate) fn time_units(t: Tick) -> String {
    let whole = t / TICKS_PER_UNIT;
    let frac = t % TICKS_PER_UNIT;
    if frac == 0 {
        whole.to_string()
    } else {
        let f = format!("{frac:03}");
        format!("{whole}.{}", f.trim_end_matches('0'))
    }
}

/// A number for an attribute: at most two decimals, no trailing zeros.
fn num(x: f64) -> String {
    let s = format!("{x:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// A number for people: four significant digits.
pub fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (3 - x.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Escapes text for XML content and attributes.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\n' && c != '\t' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// The paint of one cell: an index into [`cell_fills`].
fn cell_class(rec: &Recording, snap: &Snapshot, c: CellIndex) -> usize {
    let level = |c: CellIndex| match rec.decay {
        Some(d) if d > 0 => {
            let age = snap.at.saturating_sub(snap.last_seen[c as usize]) as f64 / d as f64;
            ((age * FADE_LEVELS as f64) as usize).min(FADE_LEVELS - 1)
        }
        _ => 0,
    };
    match snap.known[c as usize] {
        Known::Free => 3 + level(c),
        Known::Obstacle => 3 + FADE_LEVELS + level(c),
        Known::Unknown if !rec.grid.is_free(c) => 1,
        Known::Unknown if snap.is_frontier(c) => 2,
        Known::Unknown => 0,
    }
}

/// The fill of each cell class: unknown, hidden obstacle, frontier, known free by age, known
/// obstacle by age.
fn cell_fills() -> Vec<String> {
    let mut fills = vec![
        colours::UNKNOWN.to_string(),
        colours::HIDDEN_OBSTACLE.to_string(),
        colours::FRONTIER.to_string(),
    ];
    let f = |k: usize| colours::FADE * (k as f64 + 0.5) / FADE_LEVELS as f64;
    for k in 0..FADE_LEVELS {
        fills.push(mix(colours::FREE, colours::UNKNOWN, f(k)));
    }
    for k in 0..FADE_LEVELS {
        fills.push(mix(colours::OBSTACLE, colours::HIDDEN_OBSTACLE, f(k)));
    }
    fills
}

/// The marker of an agent centred on `(x, y)` with radius `r`: a triangle for hunters, a
/// square for gatherers, a circle for generalists.
fn agent_shape(role: Role, x: f64, y: f64, r: f64) -> String {
    match role {
        Role::Hunters => format!(
            r#"<path d="M{} {}L{} {}L{} {}Z"/>"#,
            num(x),
            num(y - r * 1.15),
            num(x + r),
            num(y + r * 0.75),
            num(x - r),
            num(y + r * 0.75)
        ),
        Role::Gatherers => format!(
            r#"<rect x="{}" y="{}" width="{}" height="{}"/>"#,
            num(x - r * 0.85),
            num(y - r * 0.85),
            num(r * 1.7),
            num(r * 1.7)
        ),
        Role::Generalists => format!(
            r#"<circle cx="{}" cy="{}" r="{}"/>"#,
            num(x),
            num(y),
            num(r)
        ),
    }
}

fn diamond(x: f64, y: f64, r: f64) -> String {
    format!(
        "M{} {}L{} {}L{} {}L{} {}Z",
        num(x),
        num(y - r),
        num(x + r),
        num(y),
        num(x),
        num(y + r),
        num(x - r),
        num(y)
    )
}

/// The picture of `snap`, a state of `rec`.
pub fn render(rec: &Recording, snap: &Snapshot) -> String {
    let (w, h) = (rec.width(), rec.height());
    let s = (800 / w.max(h)).clamp(1, 24) as f64;
    let (left, top) = (16.0, 64.0);
    let map_w = w as f64 * s;
    let map_h = h as f64 * s;
    let legend_x = left + map_w + 24.0;
    let legend_w = 290.0;
    let legend_h = 330.0;
    let width = legend_x + legend_w;
    let height = (top + map_h + 16.0).max(top + legend_h);
    let centre = |c: CellIndex| ((c % w) as f64 * s + s / 2.0, (c / w) as f64 * s + s / 2.0);
    let mut out = String::with_capacity(64 * 1024);
    let gathered = snap.tasks_gathered();
    let title = format!(
        "{} — run {} — t = {} of {}",
        rec.scenario,
        rec.run,
        time_units(snap.at),
        time_units(rec.horizon)
    );
    let known_free = snap.known.iter().filter(|&&k| k == Known::Free).count();
    let free = rec.grid.free_count().max(1);
    let subtitle = format!(
        "γ_t = {gathered} tasks gathered · C_t = {} · η_t = {} · explored {}% · seed {} (run seed {})",
        short(snap.cost(rec)),
        snap.eta(rec).map_or("–".to_string(), short),
        short(100.0 * known_free as f64 / free as f64),
        rec.scenario_seed,
        rec.seed
    );
    let fills = cell_fills();
    let _ = writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}" font-family="sans-serif" data-time="{}" data-step="{}">"#,
        num(width),
        num(height),
        num(width),
        num(height),
        time_units(snap.at),
        snap.step
    );
    let _ = writeln!(out, "<title>{}</title>", escape(&title));
    let _ = write!(out, "<style>");
    for (k, f) in fills.iter().enumerate() {
        let _ = write!(out, ".c{k}{{fill:{f}}}");
    }
    let stroke = (s / 6.0).max(1.0);
    let _ = write!(
        out,
        ".trail{{fill:none;stroke-width:{sw};stroke-opacity:.55;stroke-linejoin:round;stroke-linecap:round}}\
         .job{{stroke-width:{jw}}}.upm{{stroke-dasharray:{d} {d}}}\
         .task{{stroke:{ink};stroke-width:{tw}}}.detected{{fill:{task}}}\
         .undetected{{fill:{task};fill-opacity:.3;stroke-opacity:.35}}\
         .gathered{{fill:none;stroke:{gathered};stroke-opacity:.7}}\
         .agent{{stroke:#fff;stroke-width:{tw}}}\
         .label{{font-size:{fs}px;font-weight:bold;paint-order:stroke;stroke:#fff;stroke-width:3px}}\
         .margin{{font-size:{ms}px;paint-order:stroke;stroke:#fff;stroke-width:2.5px}}\
         .title{{font-size:18px;font-weight:bold;fill:{ink}}}.sub{{font-size:13px;fill:{ink}}}\
         .legend{{font-size:13px;fill:{ink}}}.head{{font-weight:bold}}",
        sw = num(stroke * 1.5),
        jw = num(stroke),
        d = num(s * 0.6),
        ink = colours::INK,
        task = colours::TASK,
        gathered = colours::GATHERED,
        tw = num((s / 10.0).max(0.8)),
        fs = num((s * 1.4).max(10.0)),
        ms = num((s * 1.1).max(9.0)),
    );
    let _ = writeln!(out, "</style>");
    let _ = writeln!(
        out,
        r##"<rect width="{}" height="{}" fill="#fff"/>"##,
        num(width),
        num(height)
    );
    let _ = writeln!(
        out,
        r#"<text class="title" x="{}" y="26">{}</text>"#,
        num(left),
        escape(&title)
    );
    let _ = writeln!(
        out,
        r#"<text class="sub" x="{}" y="48">{}</text>"#,
        num(left),
        escape(&subtitle)
    );
    let _ = writeln!(
        out,
        r#"<g id="map" transform="translate({},{})">"#,
        num(left),
        num(top)
    );
    // Cells: the background is "unknown"; every other run of equal cells in a row is a rect.
    let _ = writeln!(
        out,
        r#"<g id="cells" shape-rendering="crispEdges"><rect class="c0" width="{}" height="{}"/>"#,
        num(map_w),
        num(map_h)
    );
    for y in 0..h {
        let mut x = 0;
        while x < w {
            let class = cell_class(rec, snap, y * w + x);
            let mut end = x + 1;
            while end < w && cell_class(rec, snap, y * w + end) == class {
                end += 1;
            }
            if class != 0 {
                let _ = write!(
                    out,
                    r#"<rect class="c{class}" x="{}" y="{}" width="{}" height="{}"/>"#,
                    num(x as f64 * s),
                    num(y as f64 * s),
                    num((end - x) as f64 * s),
                    num(s)
                );
            }
            x = end;
        }
        out.push('\n');
    }
    let _ = writeln!(out, "</g>");
    // Tasks: gathered ones as rings, then undetected (dimmed) and detected ones.
    let _ = writeln!(out, r#"<g id="tasks">"#);
    for (t, status) in snap.tasks.iter().enumerate() {
        let (x, y) = centre(rec.task_cells[t]);
        match status {
            TaskStatus::Gathered => {
                let _ = writeln!(
                    out,
                    r#"<circle class="task gathered" data-task="{t}" cx="{}" cy="{}" r="{}"/>"#,
                    num(x),
                    num(y),
                    num((s * 0.3).max(1.5))
                );
            }
            TaskStatus::Undetected | TaskStatus::Detected => {
                let class = if *status == TaskStatus::Detected {
                    "detected"
                } else {
                    "undetected"
                };
                let _ = writeln!(
                    out,
                    r#"<path class="task {class}" data-task="{t}" d="{}"/>"#,
                    diamond(x, y, (s * 0.6).max(3.0))
                );
            }
        }
    }
    let _ = writeln!(out, "</g>");
    // Trails, then jobs, then agents on top.
    let _ = writeln!(out, r#"<g id="trails">"#);
    let from = snap.at.saturating_sub(TRAIL_TICKS);
    for info in &rec.agents {
        let trail = rec.trail(info.id, from, snap.step);
        if trail.len() < 2 {
            continue;
        }
        let points: Vec<String> = trail
            .iter()
            .map(|&c| {
                let (x, y) = centre(c);
                format!("{},{}", num(x), num(y))
            })
            .collect();
        let _ = writeln!(
            out,
            r#"<polyline class="trail" data-agent="{}" stroke="{}" points="{}"/>"#,
            info.id,
            team_colour(info.role),
            points.join(" ")
        );
    }
    let _ = writeln!(out, "</g>");
    let _ = writeln!(out, r#"<g id="jobs">"#);
    for (info, state) in rec.agents.iter().zip(&snap.agents) {
        let Some(job) = state.job else { continue };
        let (x0, y0) = centre(state.pos);
        let (x1, y1) = centre(job.cell);
        let (class, word) = match job.status {
            HoldStatus::Locked => ("cpm", "CPM"),
            HoldStatus::Pending => ("upm", "UPM"),
        };
        let colour = team_colour(info.role);
        let _ = writeln!(
            out,
            r#"<g class="job-of" data-agent="{}"><line class="job {class}" stroke="{colour}" x1="{}" y1="{}" x2="{}" y2="{}"/><circle cx="{}" cy="{}" r="{}" fill="none" stroke="{colour}" stroke-width="{}"/><text class="margin" fill="{colour}" x="{}" y="{}">{word}</text></g>"#,
            info.id,
            num(x0),
            num(y0),
            num(x1),
            num(y1),
            num(x1),
            num(y1),
            num((s * 0.7).max(3.0)),
            num(stroke),
            num(x1 + s * 0.8),
            num(y1 + s * 0.4),
        );
    }
    let _ = writeln!(out, "</g>");
    let _ = writeln!(out, r#"<g id="agents">"#);
    let r = (s * 0.75).max(4.5);
    for (info, state) in rec.agents.iter().zip(&snap.agents) {
        let (x, y) = centre(state.pos);
        let _ = writeln!(
            out,
            r#"<g class="agent {}" data-agent="{}" fill="{}">{}<text class="label" x="{}" y="{}" fill="{}">{}</text></g>"#,
            info.role.name(),
            info.id,
            team_colour(info.role),
            agent_shape(info.role, x, y, r),
            num(x + r * 0.9),
            num(y - r * 0.9),
            team_colour(info.role),
            info.label()
        );
    }
    let _ = writeln!(out, "</g>\n</g>");
    legend(&mut out, rec, legend_x, top, &fills);
    out.push_str("</svg>\n");
    out
}

fn legend(out: &mut String, rec: &Recording, x: f64, top: f64, fills: &[String]) {
    let _ = writeln!(
        out,
        r#"<g id="legend" class="legend" transform="translate({},{})">"#,
        num(x),
        num(top)
    );
    let mut y = 0.0;
    let line = |out: &mut String, y: &mut f64, swatch: String, text: &str| {
        let _ = writeln!(
            out,
            r#"<g transform="translate(0,{})">{swatch}<text x="26" y="12">{}</text></g>"#,
            num(*y),
            escape(text)
        );
        *y += 20.0;
    };
    let cell =
        |fill: &str| format!(r##"<rect width="16" height="16" fill="{fill}" stroke="#999"/>"##);
    let _ = writeln!(out, r#"<text class="head" y="-6">The board</text>"#);
    line(out, &mut y, cell(colours::UNKNOWN), "unknown");
    line(out, &mut y, cell(colours::FRONTIER), "frontier");
    if rec.decay.is_some() {
        line(out, &mut y, cell(&fills[3]), "free, just seen");
        line(
            out,
            &mut y,
            cell(&fills[2 + FADE_LEVELS]),
            &format!(
                "free, fading (decays after {})",
                time_units(rec.decay.unwrap_or(0))
            ),
        );
    } else {
        line(out, &mut y, cell(&fills[3]), "free");
    }
    line(
        out,
        &mut y,
        cell(&fills[3 + FADE_LEVELS]),
        "obstacle, known",
    );
    line(
        out,
        &mut y,
        cell(colours::HIDDEN_OBSTACLE),
        "obstacle, not yet known",
    );
    y += 8.0;
    let task = |class: &str| {
        format!(
            r##"<path d="{}" class="{class}" stroke="{}" stroke-width="1"/>"##,
            diamond(8.0, 8.0, 6.0),
            colours::INK
        )
    };
    line(out, &mut y, task("detected"), "task, detected");
    line(out, &mut y, task("undetected"), "task, not yet detected");
    line(
        out,
        &mut y,
        format!(
            r#"<circle cx="8" cy="8" r="4" fill="none" stroke="{}" stroke-width="1.5"/>"#,
            colours::GATHERED
        ),
        "task, gathered",
    );
    y += 8.0;
    for team in &rec.teams {
        let shape = format!(
            r##"<g fill="{}" stroke="#fff">{}</g>"##,
            team_colour(team.role),
            agent_shape(team.role, 8.0, 8.0, 6.5)
        );
        line(
            out,
            &mut y,
            shape,
            &format!("{} ({}, {})", team.role.name(), team.count, team.strategy),
        );
    }
    line(
        out,
        &mut y,
        format!(
            r#"<line x1="0" y1="8" x2="16" y2="8" stroke="{}" stroke-width="2"/>"#,
            colours::INK
        ),
        "job in the certainty margin (CPM)",
    );
    line(
        out,
        &mut y,
        format!(
            r#"<line x1="0" y1="8" x2="16" y2="8" stroke="{}" stroke-width="2" stroke-dasharray="4 3"/>"#,
            colours::INK
        ),
        "job in the uncertainty margin (UPM)",
    );
    line(
        out,
        &mut y,
        format!(
            r#"<polyline points="0,14 6,6 10,10 16,2" fill="none" stroke="{}" stroke-opacity=".55" stroke-width="3"/>"#,
            colours::INK
        ),
        &format!("trail: the last {} time units", time_units(TRAIL_TICKS)),
    );
    let _ = writeln!(out, "</g>");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helpers_format_for_attributes_and_people() {
        assert_eq!(num(8.0), "8");
        assert_eq!(num(2.345), "2.35");
        assert_eq!(num(-0.001), "0");
        assert_eq!(short(0.012345678), "0.01235");
        assert_eq!(short(1234.5678), "1235");
        assert_eq!(short(3.0), "3");
        assert_eq!(time_units(300_000), "300");
        assert_eq!(time_units(12_500), "12.5");
        assert_eq!(time_units(1), "0.001");
        assert_eq!(mix("#000000", "#ffffff", 0.5), "#808080");
        assert_eq!(escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }
}
