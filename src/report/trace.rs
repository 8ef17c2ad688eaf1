//! Event traces as RON text, one event per line (LANGUAGE L4.3, L4.5), and their comparison.
//!
//! A line is `(t: TICKS, e: EVENT)`. Lines starting with `//` are comments (the header says
//! which scenario and run a trace is of) and are not compared, so a golden trace does not go
//! stale when only its header would change.

use crate::kernel::{Sink, Tick};
use crate::world::trace::Event;

/// A sink that keeps each event as its trace line.
///
/// ```
/// use hgsim::kernel::Sink;
/// use hgsim::report::trace::{compare, file, TraceRecorder};
/// use hgsim::world::trace::{Event, Xy};
///
/// let mut t = TraceRecorder::default();
/// t.record(1000, &Event::Arrive { agent: 0, cell: Xy(1, 2) });
/// let golden = file("a golden trace", &t.lines);
/// assert!(compare(&golden, &t.lines).is_none());
/// ```
#[derive(Debug, Default, Clone)]
pub struct TraceRecorder {
    pub lines: Vec<String>,
    /// Record every candidate of every decision (large; for replays).
    pub detail: bool,
}

impl Sink<Event> for TraceRecorder {
    fn record(&mut self, at: Tick, event: &Event) {
        self.lines.push(line(at, event));
    }

    fn wants_detail(&self) -> bool {
        self.detail
    }
}

/// The trace line of one event.
pub fn line(at: Tick, event: &Event) -> String {
    format!(
        "(t: {at}, e: {})",
        ron::to_string(event).expect("events serialize")
    )
}

/// A whole trace file: a header comment, then the lines.
pub fn file(header: &str, lines: &[String]) -> String {
    let mut s = String::with_capacity(lines.iter().map(|l| l.len() + 1).sum::<usize>() + 100);
    for h in header.lines() {
        s.push_str("// ");
        s.push_str(h);
        s.push('\n');
    }
    for l in lines {
        s.push_str(l);
        s.push('\n');
    }
    s
}

/// The event lines of a trace file, with their 1-based line numbers in the file.
pub fn event_lines(text: &str) -> Vec<(usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with("//"))
        .collect()
}

/// The tick of a trace line, if it has the `(t: N, …` form.
pub fn tick_of(line: &str) -> Option<Tick> {
    line.strip_prefix("(t: ")?
        .split(',')
        .next()?
        .trim()
        .parse()
        .ok()
}

/// A short hash of a whole trace (FNV-1a, 64 bits, over the event lines and their ends), as
/// 16 hexadecimal digits. Equal traces give equal fingerprints on every platform.
pub fn fingerprint<'a>(lines: impl IntoIterator<Item = &'a str>) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for l in lines {
        for b in l.bytes().chain(std::iter::once(b'\n')) {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

/// Where two traces first differ.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Divergence {
    /// 0-based index of the first differing event.
    pub index: usize,
    /// Line number of that event in the golden file (or of its end).
    pub golden_line: usize,
    pub expected: Option<String>,
    pub actual: Option<String>,
    /// Up to three events before the divergence (equal in both).
    pub context: Vec<String>,
}

impl Divergence {
    /// The tick at the divergence, from whichever side has an event there.
    pub fn tick(&self) -> Option<Tick> {
        self.expected
            .as_deref()
            .and_then(tick_of)
            .or_else(|| self.actual.as_deref().and_then(tick_of))
    }
}

/// Compares a golden trace file's events with a run's trace lines.
pub fn compare(golden: &str, actual: &[String]) -> Option<Divergence> {
    let expected = event_lines(golden);
    let n = expected.len().max(actual.len());
    for i in 0..n {
        let e = expected.get(i).map(|(_, l)| *l);
        let a = actual.get(i).map(|l| l.as_str());
        if e != a {
            let from = i.saturating_sub(3);
            return Some(Divergence {
                index: i,
                golden_line: expected
                    .get(i)
                    .map_or_else(|| golden.lines().count() + 1, |(n, _)| *n),
                expected: e.map(str::to_string),
                actual: a.map(str::to_string),
                context: actual[from..i.min(actual.len())].to_vec(),
            });
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::trace::Xy;

    #[test]
    fn lines_are_one_event_each_in_ron() {
        let l = line(
            2000,
            &Event::Arrive {
                agent: 1,
                cell: Xy(3, 4),
            },
        );
        assert_eq!(l, "(t: 2000, e: Arrive(agent:1,cell:(3,4)))");
        assert_eq!(tick_of(&l), Some(2000));
    }

    #[test]
    fn comparison_finds_the_first_difference_and_ignores_comments() {
        let golden = file(
            "hgsim trace\nscenario x",
            &["(t: 0, a)".into(), "(t: 5, b)".into(), "(t: 9, c)".into()],
        );
        let same: Vec<String> = vec!["(t: 0, a)".into(), "(t: 5, b)".into(), "(t: 9, c)".into()];
        assert_eq!(compare(&golden, &same), None);
        let other: Vec<String> = vec!["(t: 0, a)".into(), "(t: 5, B)".into()];
        let d = compare(&golden, &other).unwrap();
        assert_eq!((d.index, d.golden_line, d.tick()), (1, 4, Some(5)));
        assert_eq!(d.context, vec!["(t: 0, a)".to_string()]);
        let shorter: Vec<String> = vec!["(t: 0, a)".into(), "(t: 5, b)".into()];
        let d = compare(&golden, &shorter).unwrap();
        assert_eq!((d.index, d.actual.as_deref()), (2, None));
    }

    #[test]
    fn fingerprints_change_with_any_event() {
        let a = fingerprint(["(t: 0, a)", "(t: 1, b)"]);
        assert_eq!(a.len(), 16);
        assert_eq!(a, fingerprint(["(t: 0, a)", "(t: 1, b)"]));
        assert_ne!(a, fingerprint(["(t: 0, a)", "(t: 1, c)"]));
        assert_ne!(a, fingerprint(["(t: 0, a)(t: 1, b)"]), "line ends count");
    }
}
