//! Diagnostics: one problem, where it is, and how to fix it.
//!
//! Every layer that can reject input (the language front end, map loading, `--set` flags,
//! model validation) reports through [`Diagnostic`]. A diagnostic owns an `Arc` of the source
//! text it points into, so diagnostics from different files (a `.hgs` file and the MovingAI map
//! it loads, or a `--set` flag) can be rendered side by side. Rendering goes through miette.

use std::fmt;
use std::sync::Arc;

/// A named text that diagnostics point into: a file, or a command-line flag.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SourceFile {
    /// The name shown to the user (a path as given, or e.g. `--set`).
    pub name: String,
    /// The whole text. Non-UTF-8 input is converted lossily before it gets here.
    pub text: Arc<str>,
}

impl SourceFile {
    /// Wraps a text under a name.
    pub fn new(name: impl Into<String>, text: impl Into<Arc<str>>) -> Arc<SourceFile> {
        Arc::new(SourceFile {
            name: name.into(),
            text: text.into(),
        })
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = &self.text[..floor_char_boundary(&self.text, offset)];
        let line = before.matches('\n').count() + 1;
        let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        (line, col)
    }
}

fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    while i > 0 && !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// A byte range in a [`SourceFile`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Span {
    pub start: usize,
    pub end: usize,
}

impl Span {
    pub fn new(start: usize, end: usize) -> Span {
        Span {
            start,
            end: end.max(start),
        }
    }

    /// The smallest span covering both.
    pub fn join(self, other: Span) -> Span {
        Span::new(self.start.min(other.start), self.end.max(other.end))
    }

    pub fn len(&self) -> usize {
        self.end - self.start
    }

    pub fn is_empty(&self) -> bool {
        self.start == self.end
    }
}

/// A span inside a particular source.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    pub source: Arc<SourceFile>,
    pub span: Span,
}

impl Location {
    pub fn new(source: &Arc<SourceFile>, span: Span) -> Location {
        Location {
            source: Arc::clone(source),
            span,
        }
    }
}

/// How bad a problem is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// The input cannot be used.
    Error,
    /// The input can be used but something in it will not do what it seems to say
    /// (e.g. a sweep point that breaks a rule and will be skipped).
    Warning,
}

/// One problem with its location, a label for the span, and a help line.
///
/// ```
/// use hgsim::diagnostic::{render, Diagnostic, Location, RenderOptions, SourceFile, Span};
///
/// let src = SourceFile::new("s.hgs", "hunters { speed -1 }");
/// let d = Diagnostic::error("hgs::speed", "a speed must be positive")
///     .at(Location::new(&src, Span::new(16, 18)), "negative")
///     .with_help("write e.g. `speed 1`");
/// assert_eq!(d.position(), Some(("s.hgs".to_string(), 1, 17)));
/// assert!(render(&d, RenderOptions::default()).contains("help: write e.g. `speed 1`"));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    pub severity: Severity,
    /// A stable short code, e.g. `hgs::syntax` or `hgs::margins`.
    pub code: &'static str,
    /// The headline: what is wrong.
    pub message: String,
    /// Where; `None` for problems that belong to no text (e.g. a file that cannot be read).
    pub location: Option<Location>,
    /// Text drawn under the span.
    pub label: String,
    /// How to fix it.
    pub help: Option<String>,
    /// Secondary locations, e.g. "first set here" for a repeated setting.
    pub related: Vec<(Location, String)>,
}

impl Diagnostic {
    /// An error with no location yet.
    pub fn error(code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            code,
            message: message.into(),
            location: None,
            label: String::new(),
            help: None,
            related: Vec::new(),
        }
    }

    /// A warning with no location yet.
    pub fn warning(code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(code, message)
        }
    }

    /// Points the diagnostic at a span with a label.
    pub fn at(mut self, location: Location, label: impl Into<String>) -> Diagnostic {
        self.location = Some(location);
        self.label = label.into();
        self
    }

    /// Points the diagnostic at a location and keeps its label: for problems found where the
    /// text was not known (model-level checks), located afterwards by the caller.
    pub(crate) fn located(mut self, location: Location) -> Diagnostic {
        self.location = Some(location);
        self
    }

    /// Points the diagnostic at `location` unless it already has a location.
    pub(crate) fn or_located(self, location: Option<Location>) -> Diagnostic {
        match (&self.location, location) {
            (None, Some(l)) => self.located(l),
            _ => self,
        }
    }

    pub(crate) fn with_label(mut self, label: impl Into<String>) -> Diagnostic {
        self.label = label.into();
        self
    }

    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    pub(crate) fn with_related(
        mut self,
        location: Location,
        label: impl Into<String>,
    ) -> Diagnostic {
        self.related.push((location, label.into()));
        self
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// `file:line:col` of the primary span, for one-line summaries and tests.
    pub fn position(&self) -> Option<(String, usize, usize)> {
        self.location.as_ref().map(|l| {
            let (line, col) = l.source.line_col(l.span.start);
            (l.source.name.clone(), line, col)
        })
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Diagnostic {}

/// miette needs a `SourceCode` that knows its name; this adapts a [`SourceFile`].
#[derive(Debug)]
struct MietteSource(Arc<SourceFile>);

/// Characters of a long line shown on each side of a span; the rest of the line is left out,
/// so that a diagnostic in a 200 KB line prints a snippet, not the line.
const SNIPPET_MARGIN: usize = 60;

impl miette::SourceCode for MietteSource {
    fn read_span<'a>(
        &'a self,
        span: &miette::SourceSpan,
        before: usize,
        after: usize,
    ) -> Result<Box<dyn miette::SpanContents<'a> + 'a>, miette::MietteError> {
        let text: &str = &self.0.text;
        let inner = text.read_span(span, before, after)?;
        let (start, len) = (inner.span().offset(), inner.span().len());
        if let Some((w0, w1)) = clip_window(
            text,
            span.offset(),
            span.offset() + span.len(),
            start,
            start + len,
        ) {
            // One line, much longer than the span: show a window of it. Its line is the span's
            // line; its column is where the window starts.
            let (line, col) = self.0.line_col(w0);
            let column = if w0 == start { inner.column() } else { col - 1 };
            return Ok(Box::new(miette::MietteSpanContents::new_named(
                self.0.name.clone(),
                &text.as_bytes()[w0..w1],
                miette::SourceSpan::new(w0.into(), w1 - w0),
                line - 1,
                column,
                1,
            )));
        }
        Ok(Box::new(miette::MietteSpanContents::new_named(
            self.0.name.clone(),
            inner.data(),
            *inner.span(),
            inner.line(),
            inner.column(),
            inner.line_count(),
        )))
    }
}

/// The window `[w0, w1)` of `data_start .. data_end` to show for a span that lies on one long
/// line, or `None` when the snippet is short enough (or spans lines) to show as it is.
fn clip_window(
    text: &str,
    s0: usize,
    s1: usize,
    data_start: usize,
    data_end: usize,
) -> Option<(usize, usize)> {
    if data_end.saturating_sub(data_start) <= 4 * SNIPPET_MARGIN + s1.saturating_sub(s0) {
        return None;
    }
    let s0 = floor_char_boundary(text, s0.min(text.len()));
    let s1 = floor_char_boundary(text, s1.min(text.len())).max(s0);
    let line_start = text[..s0].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[s0..].find('\n').map_or(text.len(), |i| s0 + i);
    if s1 > line_end {
        return None;
    }
    let w0 = floor_char_boundary(
        text,
        s0.saturating_sub(SNIPPET_MARGIN)
            .max(line_start)
            .max(data_start),
    );
    let mut w1 = (s1 + SNIPPET_MARGIN).min(line_end).min(data_end);
    while w1 < text.len() && !text.is_char_boundary(w1) {
        w1 += 1;
    }
    Some((w0, w1))
}

/// The miette view of a diagnostic. Kept separate so that [`Diagnostic`] stays plain data.
struct Report<'a> {
    diagnostic: &'a Diagnostic,
    source: Option<MietteSource>,
}

impl fmt::Debug for Report<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self.diagnostic, f)
    }
}

impl fmt::Display for Report<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.diagnostic.message)
    }
}

impl std::error::Error for Report<'_> {}

impl miette::Diagnostic for Report<'_> {
    fn code<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        Some(Box::new(self.diagnostic.code))
    }

    fn severity(&self) -> Option<miette::Severity> {
        Some(match self.diagnostic.severity {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
        })
    }

    fn help<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        self.diagnostic
            .help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }

    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        self.source.as_ref().map(|s| s as &dyn miette::SourceCode)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = miette::LabeledSpan> + '_>> {
        let loc = self.diagnostic.location.as_ref()?;
        let mut labels = vec![miette::LabeledSpan::new_primary_with_span(
            Some(self.diagnostic.label.clone()).filter(|l| !l.is_empty()),
            visible_span(&loc.source.text, loc.span),
        )];
        for (related, text) in &self.diagnostic.related {
            // miette draws labels of one source only; related spans elsewhere go in the help.
            if Arc::ptr_eq(&related.source, &loc.source) {
                labels.push(miette::LabeledSpan::new_with_span(
                    Some(text.clone()),
                    visible_span(&loc.source.text, related.span),
                ));
            }
        }
        Some(Box::new(labels.into_iter()))
    }
}

/// miette draws nothing for a zero-width span at the end of the input (or on a line break);
/// move such spans onto the last visible character before them, and widen empty spans to one
/// character so that there is always something to underline.
fn visible_span(text: &str, span: Span) -> miette::SourceSpan {
    let len = text.len();
    let mut start = floor_char_boundary(text, span.start.min(len));
    let mut end = floor_char_boundary(text, span.end.min(len)).max(start);
    if start == end {
        let rest = &text[start..];
        match rest.chars().next() {
            Some(c) if c != '\n' && c != '\r' => end = start + c.len_utf8(),
            _ => {
                // At end of input or of a line: step back to the last non-blank character.
                let before = text[..start].trim_end();
                if let Some(c) = before.chars().next_back() {
                    start = before.len() - c.len_utf8();
                    end = before.len();
                }
            }
        }
    }
    // A label over a long stretch of one line (e.g. a hundred thousand values) is drawn
    // under its first part only, so that the snippet around it stays short.
    if end - start > 4 * SNIPPET_MARGIN && !text[start..end].contains('\n') {
        end = floor_char_boundary(text, start + 2 * SNIPPET_MARGIN);
    }
    miette::SourceSpan::new(start.into(), end - start)
}

/// How to render diagnostics.
#[derive(Debug, Clone, Copy)]
pub struct RenderOptions {
    /// Use ANSI colours (for terminals).
    pub color: bool,
    /// Wrap width in columns.
    pub width: usize,
}

impl Default for RenderOptions {
    /// No colour, 80 columns: the form stored in snapshots.
    fn default() -> Self {
        RenderOptions {
            color: false,
            width: 80,
        }
    }
}

/// Renders one diagnostic as miette's graphical report.
pub fn render(diagnostic: &Diagnostic, options: RenderOptions) -> String {
    let theme = if options.color {
        miette::GraphicalTheme::unicode()
    } else {
        miette::GraphicalTheme::unicode_nocolor()
    };
    let handler = miette::GraphicalReportHandler::new_themed(theme)
        .with_width(options.width)
        .with_links(false);
    let report = Report {
        diagnostic,
        source: diagnostic
            .location
            .as_ref()
            .map(|l| MietteSource(Arc::clone(&l.source))),
    };
    let mut out = String::new();
    if handler.render_report(&mut out, &report).is_err() {
        // Rendering into a String cannot fail on I/O; fall back to the plain message.
        out = format!("{}: {}\n", diagnostic.code, diagnostic.message);
    }
    for (related, text) in &diagnostic.related {
        let same = diagnostic
            .location
            .as_ref()
            .is_some_and(|l| Arc::ptr_eq(&l.source, &related.source));
        if !same {
            let (line, col) = related.source.line_col(related.span.start);
            out.push_str(&format!(
                "  note: {text} ({}:{line}:{col})\n",
                related.source.name
            ));
        }
    }
    out
}

/// Renders several diagnostics, separated by blank lines, in the order given.
pub fn render_all(diagnostics: &[Diagnostic], options: RenderOptions) -> String {
    diagnostics
        .iter()
        .map(|d| render(d, options))
        .collect::<Vec<_>>()
        .join("\n")
}

/// `text` with control characters escaped (`\u{1b}`), for printing names that come from a
/// file onto a terminal: an escape sequence in a scenario or variant name must not reach it
/// raw (issue 12).
pub(crate) fn escape_controls(text: &str) -> std::borrow::Cow<'_, str> {
    if !text.chars().any(char::is_control) {
        return std::borrow::Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    std::borrow::Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_are_escaped_and_plain_text_is_kept() {
        assert_eq!(escape_controls("a\u{1b}[31mb\n"), "a\\u{1b}[31mb\\n");
        assert!(matches!(
            escape_controls("confined μ"),
            std::borrow::Cow::Borrowed("confined μ")
        ));
    }

    #[test]
    fn line_col_counts_characters_not_bytes() {
        let src = SourceFile::new("f", "ab\nμx y");
        assert_eq!(src.line_col(0), (1, 1));
        assert_eq!(src.line_col(3), (2, 1));
        // 'μ' is two bytes; 'x' is the second character of line 2.
        assert_eq!(src.line_col(5), (2, 2));
    }

    #[test]
    fn empty_span_at_end_of_input_moves_onto_last_character() {
        let s = visible_span("abc  \n", Span::new(6, 6));
        assert_eq!((s.offset(), s.len()), (2, 1));
    }

    #[test]
    fn long_lines_are_shown_as_a_window_around_the_span() {
        let line = format!("seed {} $ }}", "1 ".repeat(50_000));
        let src = SourceFile::new("long.hgs", line.clone());
        let at = line.find('$').unwrap();
        let d = Diagnostic::error("hgs::syntax", "unexpected `$`")
            .at(Location::new(&src, Span::new(at, at + 1)), "here");
        let text = render(&d, RenderOptions::default());
        assert!(text.len() < 2_000, "{} bytes", text.len());
        assert!(text.contains(&format!("long.hgs:1:{}", at + 1)), "{text}");
        let wide = Diagnostic::error("hgs::kind", "too many values")
            .at(Location::new(&src, Span::new(5, at)), "values");
        assert!(render(&wide, RenderOptions::default()).len() < 2_000);
    }

    #[test]
    fn rendering_names_file_line_and_column() {
        let src = SourceFile::new("x.hgs", "scenario \"s\" {\n  seed -1\n}\n");
        let d = Diagnostic::error("hgs::value", "seed must be a whole number ≥ 0")
            .at(Location::new(&src, Span::new(22, 24)), "negative")
            .with_help("write e.g. `seed 1`");
        let text = render(&d, RenderOptions::default());
        assert!(text.contains("x.hgs:2:8"), "{text}");
        assert!(text.contains("negative"), "{text}");
        assert!(text.contains("help: write e.g. `seed 1`"), "{text}");
        assert!(!text.contains('\u{1b}'), "no colour codes: {text}");
    }
}
