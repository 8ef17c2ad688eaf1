//! MovingAI `.map` files (Sturtevant's benchmark format) and the cell characters shared with
//! inline `ascii` maps.
//!
//! Format: `type octile`, `height H`, `width W`, `map`, then H rows of W cell characters.
//! Cells (MODEL M9.12): `.`, `G`, `S` free; `@`, `O`, `T`, `W` and anything else obstacle.
//! Problems point into the map file itself, with its name, line and column.

use std::sync::Arc;

use crate::diagnostic::{Diagnostic, Location, SourceFile, Span};
use crate::model::grid::{self, Grid, SizeError};

/// Whether a MovingAI cell character is passable (MODEL M9.12).
pub(crate) fn is_free_char(c: char) -> bool {
    matches!(c, '.' | 'G' | 'S')
}

/// Parses a MovingAI map. Returns every problem found, or the grid.
pub fn parse(source: &Arc<SourceFile>) -> Result<Grid, Vec<Diagnostic>> {
    let text: &str = &source.text;
    let at = |start: usize, end: usize| Location::new(source, Span::new(start, end));
    let mut lines = LineIter::new(text);
    let mut diags = Vec::new();

    let mut width: Option<(u64, Span)> = None;
    let mut height: Option<(u64, Span)> = None;
    let mut saw_type = false;
    let mut header_end: Option<Span> = None;

    // Header: `key value` lines in any order until `map`.
    for (span, line) in lines.by_ref() {
        let trimmed = line.trim();
        if trimmed.is_empty() {
            continue;
        }
        let mut words = trimmed.split_whitespace();
        let key = words.next().unwrap_or("");
        let key_start = span.start + (line.len() - line.trim_start().len());
        let key_span = Span::new(key_start, key_start + key.len());
        match key {
            "map" => {
                header_end = Some(key_span);
                break;
            }
            "type" => saw_type = true,
            "width" | "height" => {
                let value = words.next();
                let vstart = value.map_or(key_span.end, |v| {
                    key_span.end + line[key_span.end - span.start..].find(v).unwrap_or(0)
                });
                let vspan = Span::new(vstart, vstart + value.map_or(0, str::len));
                match value.map(str::parse::<u64>) {
                    Some(Ok(n)) => {
                        let slot = if key == "width" {
                            &mut width
                        } else {
                            &mut height
                        };
                        *slot = Some((n, vspan));
                    }
                    _ => diags.push(
                        Diagnostic::error("map::header", format!("`{key}` needs a whole number"))
                            .at(
                                at(vspan.start, vspan.end.max(key_span.end)),
                                "not a whole number",
                            )
                            .with_help(format!("write e.g. `{key} 32`")),
                    ),
                }
            }
            _ => diags.push(
                Diagnostic::error(
                    "map::header",
                    format!("unknown MovingAI header line `{key}`"),
                )
                .at(at(key_span.start, key_span.end), "not a header key")
                .with_help(
                    "a MovingAI map starts with `type octile`, `height H`, `width W` and `map`",
                ),
            ),
        }
    }
    let _ = saw_type; // `type` is informative only; every map here is octile.

    let Some(map_span) = header_end else {
        diags.push(
            Diagnostic::error("map::header", "this is not a MovingAI map: no `map` line")
                .at(at(text.len(), text.len()), "the header ends here")
                .with_help("a MovingAI map has the lines `type octile`, `height H`, `width W`, `map`, then the rows"),
        );
        return Err(diags);
    };
    let (Some((w, wspan)), Some((h, hspan))) = (width, height) else {
        let missing = if width.is_none() { "width" } else { "height" };
        diags.push(
            Diagnostic::error(
                "map::header",
                format!("the map header has no `{missing}` line"),
            )
            .at(at(map_span.start, map_span.end), "rows start here")
            .with_help(format!("add `{missing} N` before `map`")),
        );
        return Err(diags);
    };
    let (w, h) = match grid::check_size(w, h) {
        Ok(size) => size,
        Err(e) => {
            let span = wspan.join(hspan);
            let help = match e {
                SizeError::Empty => "give the map at least one row and one column".to_string(),
                SizeError::TooLarge { .. } => format!(
                    "maps are limited to {} cells a side and {} cells in all",
                    grid::MAX_SIDE,
                    grid::MAX_CELLS
                ),
            };
            diags.push(
                Diagnostic::error("map::size", e.to_string())
                    .at(at(span.start, span.end), "map size")
                    .with_help(help),
            );
            return Err(diags);
        }
    };
    if !diags.is_empty() {
        return Err(diags);
    }

    let mut free = Vec::with_capacity(w as usize * h as usize);
    let mut rows = 0u32;
    let mut last_end = map_span.end;
    let mut row_errors = 0;
    for (span, line) in lines.by_ref() {
        let row = line.trim_end_matches('\r');
        if rows == h {
            if !row.trim().is_empty() {
                diags.push(
                    Diagnostic::error("map::rows", format!("the map has more than its {h} rows"))
                        .at(at(span.start, span.start + row.len()), "an extra row")
                        .with_help(
                            "remove the extra rows or set `height` to the real number of rows",
                        ),
                );
                break;
            }
            continue;
        }
        let count = row.chars().count();
        if count != w as usize {
            row_errors += 1;
            if row_errors <= 5 {
                let (s, e) = if count > w as usize {
                    let cut = row
                        .char_indices()
                        .nth(w as usize)
                        .map_or(row.len(), |(i, _)| i);
                    (span.start + cut, span.start + row.len())
                } else {
                    (span.start + row.len(), span.start + row.len())
                };
                diags.push(
                    Diagnostic::error(
                        "map::rows",
                        format!(
                            "row {} has {count} cells, but the map is {w} wide",
                            rows + 1
                        ),
                    )
                    .at(
                        at(s, e),
                        if count > w as usize {
                            "beyond the width"
                        } else {
                            "the row ends early"
                        },
                    )
                    .with_help(format!(
                        "every row must have exactly `width` = {w} characters"
                    )),
                );
            }
        }
        free.extend(row.chars().take(w as usize).map(is_free_char));
        free.extend(std::iter::repeat_n(
            false,
            (w as usize).saturating_sub(count),
        ));
        rows += 1;
        last_end = span.start + row.len();
    }
    if rows < h {
        diags.push(
            Diagnostic::error(
                "map::rows",
                format!("the map has {rows} rows, but its header says {h}"),
            )
            .at(at(last_end, last_end), "the rows end here")
            .with_help("add the missing rows or set `height` to the real number of rows"),
        );
    }
    if !diags.is_empty() {
        return Err(diags);
    }
    Ok(Grid::from_cells(w, h, free).expect("size checked above"))
}

/// Lines with their byte spans (without the line break).
struct LineIter<'a> {
    text: &'a str,
    pos: usize,
}

impl<'a> LineIter<'a> {
    fn new(text: &'a str) -> Self {
        LineIter { text, pos: 0 }
    }
}

impl<'a> Iterator for LineIter<'a> {
    type Item = (Span, &'a str);

    fn next(&mut self) -> Option<(Span, &'a str)> {
        if self.pos >= self.text.len() {
            return None;
        }
        let rest = &self.text[self.pos..];
        let len = rest.find('\n').unwrap_or(rest.len());
        let span = Span::new(self.pos, self.pos + len);
        self.pos += len + 1;
        Some((span, &rest[..len]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn src(text: &str) -> Arc<SourceFile> {
        SourceFile::new("t.map", text)
    }

    #[test]
    fn parses_cells_with_movingai_meanings() {
        let g = parse(&src("type octile\nheight 2\nwidth 4\nmap\n.G@S\nTW.O\n")).unwrap();
        assert_eq!((g.width(), g.height()), (4, 2));
        let free: Vec<bool> = g.cells().to_vec();
        assert_eq!(free, [true, true, false, true, false, false, true, false]);
    }

    #[test]
    fn crlf_line_ends_are_accepted() {
        let g = parse(&src("type octile\r\nheight 1\r\nwidth 2\r\nmap\r\n..\r\n")).unwrap();
        assert_eq!(g.free_count(), 2);
    }

    #[test]
    fn short_row_is_reported_with_its_line() {
        let e = parse(&src("type octile\nheight 2\nwidth 3\nmap\n...\n..\n")).unwrap_err();
        assert_eq!(e.len(), 1);
        assert_eq!(e[0].position().unwrap(), ("t.map".to_string(), 6, 3));
        assert!(e[0].message.contains("row 2 has 2 cells"));
    }

    #[test]
    fn huge_header_is_a_diagnostic_not_an_allocation() {
        let e = parse(&src(
            "type octile\nheight 4000000000\nwidth 4000000000\nmap\n",
        ))
        .unwrap_err();
        assert_eq!(e[0].code, "map::size");
    }

    #[test]
    fn missing_rows_and_missing_header() {
        let e = parse(&src("type octile\nheight 3\nwidth 1\nmap\n.\n")).unwrap_err();
        assert!(e[0].message.contains("has 1 rows"), "{}", e[0].message);
        let e = parse(&src("")).unwrap_err();
        assert!(e[0].message.contains("no `map` line"));
    }
}
