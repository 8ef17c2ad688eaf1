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
/// assert_eq!(compare(&golden, &t.lines), Ok(None));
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

/// A sink that makes each event's trace line once and hands it on as it comes — to a
/// fingerprint, a writer and a golden comparison, whichever are asked for — so that a trace
/// of any length takes constant memory (issue 12). A failed write stops the mission.
#[derive(Default)]
pub(crate) struct TraceStream<'a> {
    /// Events seen.
    pub events: u64,
    pub fingerprint: Option<Fingerprint>,
    out: Option<&'a mut dyn std::io::Write>,
    write_error: Option<std::io::Error>,
    comparison: Option<GoldenComparison<Box<dyn std::io::BufRead + 'a>>>,
    /// Stop once the comparison is decided (when nothing else needs the rest).
    stop_when_decided: bool,
}

impl<'a> TraceStream<'a> {
    pub(crate) fn with_fingerprint(mut self) -> Self {
        self.fingerprint = Some(Fingerprint::default());
        self
    }

    /// Writes `header` (as comments) now, then each line as it comes.
    pub(crate) fn with_output(mut self, header: &str, out: &'a mut dyn std::io::Write) -> Self {
        let mut text = String::new();
        for h in header.lines() {
            text.push_str("// ");
            text.push_str(h);
            text.push('\n');
        }
        self.write_error = out.write_all(text.as_bytes()).err();
        self.out = Some(out);
        self
    }

    pub(crate) fn with_comparison(mut self, golden: Box<dyn std::io::BufRead + 'a>) -> Self {
        self.comparison = Some(GoldenComparison::new(golden));
        self
    }

    /// Ends the mission early once the golden comparison has found its answer.
    pub(crate) fn stopping_when_decided(mut self) -> Self {
        self.stop_when_decided = true;
        self
    }

    /// The first write error, if any.
    pub(crate) fn take_write_error(&mut self) -> Option<std::io::Error> {
        self.write_error.take()
    }

    /// The golden comparison's outcome (see [`GoldenComparison::finish`]), if one was asked.
    pub(crate) fn finish_comparison(&mut self) -> Option<Result<Option<Divergence>, String>> {
        self.comparison.take().map(GoldenComparison::finish)
    }
}

impl Sink<Event> for TraceStream<'_> {
    fn record(&mut self, at: Tick, event: &Event) {
        self.events += 1;
        let l = line(at, event);
        if let Some(f) = &mut self.fingerprint {
            f.push(&l);
        }
        if let Some(c) = &mut self.comparison {
            c.push(&l);
        }
        if self.write_error.is_none() {
            if let Some(out) = &mut self.out {
                self.write_error = out
                    .write_all(l.as_bytes())
                    .and_then(|()| out.write_all(b"\n"))
                    .err();
            }
        }
    }

    fn wants_stop(&self) -> bool {
        self.write_error.is_some()
            || (self.stop_when_decided && self.comparison.as_ref().is_some_and(|c| c.decided()))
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
pub(crate) fn tick_of(line: &str) -> Option<Tick> {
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
    let mut f = Fingerprint::default();
    for l in lines {
        f.push(l);
    }
    f.hex()
}

/// [`fingerprint`] computed a line at a time, in constant memory (`trace --fingerprint` of a
/// run of any length).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Fingerprint(u64);

impl Default for Fingerprint {
    fn default() -> Fingerprint {
        Fingerprint(0xcbf2_9ce4_8422_2325)
    }
}

impl Fingerprint {
    /// Adds one event line (its end is added too).
    pub fn push(&mut self, line: &str) {
        for b in line.bytes().chain(std::iter::once(b'\n')) {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    pub fn hex(&self) -> String {
        format!("{:016x}", self.0)
    }
}

/// The longest line a golden trace may have, in bytes. Event lines are far shorter (a
/// trace asks for no decision detail); a longer line is not a trace, and reading it whole
/// would let a file of zeros, or `/dev/zero`, take all memory (issue 12).
pub(crate) const MAX_GOLDEN_LINE: usize = 64 * 1024;

/// How many characters of a line a divergence shows before cutting it.
pub(crate) const SHOWN_LINE: usize = 240;

/// A line as a message shows it: control bytes escaped (a golden file's bytes must not
/// drive the terminal) and cut after [`SHOWN_LINE`] characters.
pub fn shown(line: &str) -> String {
    let mut out = String::new();
    for (chars, c) in line.chars().enumerate() {
        if chars == SHOWN_LINE {
            let rest = line.len()
                - line
                    .char_indices()
                    .nth(chars)
                    .map_or(line.len(), |(i, _)| i);
            out.push_str(&format!("… ({rest} more bytes)"));
            break;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// A golden trace read one event line at a time, each line bounded by [`MAX_GOLDEN_LINE`].
pub(crate) struct GoldenReader<R> {
    input: R,
    /// Lines read so far (the 1-based number of the last one).
    line: usize,
    buffer: Vec<u8>,
}

impl<R: std::io::BufRead> GoldenReader<R> {
    pub fn new(input: R) -> GoldenReader<R> {
        GoldenReader {
            input,
            line: 0,
            buffer: Vec::new(),
        }
    }

    /// The next event line with its line number, skipping comments and blank lines; `None`
    /// at the end. Errs on a read error or a line longer than [`MAX_GOLDEN_LINE`].
    pub(crate) fn next_event(&mut self) -> Result<Option<(usize, String)>, String> {
        use std::io::{BufRead, Read};
        loop {
            self.buffer.clear();
            let limit = MAX_GOLDEN_LINE as u64 + 1;
            let n = (&mut self.input)
                .take(limit)
                .read_until(b'\n', &mut self.buffer)
                .map_err(|e| format!("cannot read it: {e}"))?;
            if n == 0 {
                return Ok(None);
            }
            self.line += 1;
            if self.buffer.last() != Some(&b'\n') && n as u64 == limit {
                return Err(format!(
                    "line {} is longer than {MAX_GOLDEN_LINE} bytes, which no trace line is: \
                     this is not an hgsim trace",
                    self.line
                ));
            }
            let text = String::from_utf8_lossy(&self.buffer);
            let l = text.trim_end();
            if !l.is_empty() && !l.starts_with("//") {
                return Ok(Some((self.line, l.to_string())));
            }
        }
    }

    /// How many lines have been read.
    pub(crate) fn lines_read(&self) -> usize {
        self.line
    }
}

/// Compares a run's trace lines, as they come, with a golden trace read as far as needed:
/// memory stays constant whatever the length of either.
pub(crate) struct GoldenComparison<R> {
    golden: GoldenReader<R>,
    index: usize,
    /// The last (up to three) lines equal in both.
    context: std::collections::VecDeque<String>,
    outcome: Option<Result<Divergence, String>>,
}

impl<R: std::io::BufRead> GoldenComparison<R> {
    pub fn new(golden: R) -> GoldenComparison<R> {
        GoldenComparison {
            golden: GoldenReader::new(golden),
            index: 0,
            context: std::collections::VecDeque::new(),
            outcome: None,
        }
    }

    /// Whether a divergence or an error has been found (later lines are not compared).
    pub fn decided(&self) -> bool {
        self.outcome.is_some()
    }

    /// Compares the run's next line.
    pub fn push(&mut self, actual: &str) {
        if self.outcome.is_some() {
            return;
        }
        match self.golden.next_event() {
            Err(e) => self.outcome = Some(Err(e)),
            Ok(Some((_, expected))) if expected == actual => {
                if self.context.len() == 3 {
                    self.context.pop_front();
                }
                self.context.push_back(expected);
                self.index += 1;
            }
            Ok(found) => {
                let golden_line = found
                    .as_ref()
                    .map_or(self.golden.lines_read() + 1, |(n, _)| *n);
                self.outcome = Some(Ok(Divergence {
                    index: self.index,
                    golden_line,
                    expected: found.map(|(_, l)| l),
                    actual: Some(actual.to_string()),
                    context: self.context.iter().cloned().collect(),
                }));
            }
        }
    }

    /// After the run's last line: `Ok(None)` if the traces are equal, the divergence if not,
    /// or why the golden file could not be read.
    pub fn finish(mut self) -> Result<Option<Divergence>, String> {
        if let Some(outcome) = self.outcome.take() {
            return outcome.map(Some);
        }
        match self.golden.next_event()? {
            None => Ok(None),
            Some((n, expected)) => Ok(Some(Divergence {
                index: self.index,
                golden_line: n,
                expected: Some(expected),
                actual: None,
                context: self.context.into_iter().collect(),
            })),
        }
    }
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

/// Compares a golden trace file's events with a run's trace lines; errs when the golden
/// text is not a trace (see [`GoldenReader::next_event`]).
pub fn compare(golden: &str, actual: &[String]) -> Result<Option<Divergence>, String> {
    let mut c = GoldenComparison::new(golden.as_bytes());
    for l in actual {
        c.push(l);
        if c.decided() {
            break;
        }
    }
    c.finish()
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
        assert_eq!(compare(&golden, &same), Ok(None));
        let other: Vec<String> = vec!["(t: 0, a)".into(), "(t: 5, B)".into()];
        let d = compare(&golden, &other).unwrap().unwrap();
        assert_eq!((d.index, d.golden_line, d.tick()), (1, 4, Some(5)));
        assert_eq!(d.context, vec!["(t: 0, a)".to_string()]);
        let shorter: Vec<String> = vec!["(t: 0, a)".into(), "(t: 5, b)".into()];
        let d = compare(&golden, &shorter).unwrap().unwrap();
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

    /// Regression (issue 12): `trace --check` read the whole golden file into memory (2.1 GB
    /// for 1 GB of zeros; `/dev/zero` until memory ran out) and echoed its one "line" raw.
    #[test]
    fn a_golden_of_zeros_is_refused_after_one_bounded_line() {
        let zeros = std::io::Read::take(std::io::repeat(0), 1 << 40);
        let mut c = GoldenComparison::new(std::io::BufReader::new(zeros));
        c.push("(t: 0, e: Arrive(agent:0,cell:(1,1)))");
        let err = c.finish().unwrap_err();
        assert!(err.contains("line 1 is longer than 65536 bytes"), "{err}");
    }

    #[test]
    fn shown_lines_are_cut_and_escape_control_bytes() {
        assert_eq!(shown("a\u{1b}[2Jb\0"), "a\\u{1b}[2Jb\\u{0}");
        let long = "x".repeat(1000);
        let s = shown(&long);
        assert!(s.starts_with(&"x".repeat(SHOWN_LINE)));
        assert!(s.ends_with("… (760 more bytes)"), "{s}");
    }

    #[test]
    fn a_streamed_trace_equals_the_recorded_one() {
        let events = [
            (
                0,
                Event::Arrive {
                    agent: 0,
                    cell: Xy(1, 1),
                },
            ),
            (
                1000,
                Event::Arrive {
                    agent: 1,
                    cell: Xy(2, 1),
                },
            ),
        ];
        let mut recorder = TraceRecorder::default();
        let mut out = Vec::new();
        let golden = file("h", &["(t: 0, e: Arrive(agent:0,cell:(1,1)))".to_string()]);
        let (fp, outcome) = {
            let mut stream = TraceStream::default()
                .with_fingerprint()
                .with_output("h", &mut out)
                .with_comparison(Box::new(golden.as_bytes()));
            for (t, e) in &events {
                stream.record(*t, e);
                recorder.record(*t, e);
            }
            (
                stream.fingerprint.unwrap(),
                stream.finish_comparison().unwrap(),
            )
        };
        assert_eq!(String::from_utf8(out).unwrap(), file("h", &recorder.lines));
        assert_eq!(
            fp.hex(),
            fingerprint(recorder.lines.iter().map(String::as_str))
        );
        let d = outcome.unwrap().unwrap();
        assert_eq!((d.index, d.expected, d.golden_line), (1, None, 3));
    }
}
