//! Where things are, in the protocol's terms: byte offsets ↔ LSP positions (UTF-16 code units
//! by default, UTF-8 bytes when the editor offers them) and `file:` URIs ↔ paths.

use std::path::{Path, PathBuf};

use lsp_types::{Position, Range, Uri};

use crate::diagnostic::Span;

/// How a position's `character` counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Encoding {
    Utf8,
    Utf16,
}

impl Encoding {
    fn width(self, c: char) -> usize {
        match self {
            Encoding::Utf8 => c.len_utf8(),
            Encoding::Utf16 => c.len_utf16(),
        }
    }
}

/// The position of byte `offset` of `text` (clamped to the text, floored to a character).
pub fn position(text: &str, offset: usize, enc: Encoding) -> Position {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = before.matches('\n').count();
    let character = before[line_start..]
        .chars()
        .map(|c| enc.width(c))
        .sum::<usize>();
    Position::new(line as u32, character as u32)
}

pub fn range(text: &str, span: Span, enc: Encoding) -> Range {
    Range::new(
        position(text, span.start, enc),
        position(text, span.end, enc),
    )
}

/// The byte offset of `pos` in `text`. A position past a line's end is that line's end; past
/// the last line, the text's end (as the protocol asks).
pub fn offset(text: &str, pos: Position, enc: Encoding) -> usize {
    let mut line_start = 0;
    for _ in 0..pos.line {
        match text[line_start..].find('\n') {
            Some(i) => line_start += i + 1,
            None => return text.len(),
        }
    }
    let line_end = text[line_start..]
        .find('\n')
        .map_or(text.len(), |i| line_start + i);
    let mut units = 0usize;
    for (i, c) in text[line_start..line_end].char_indices() {
        if units >= pos.character as usize {
            return line_start + i;
        }
        units += enc.width(c);
    }
    line_end
}

/// The path of a `file:` URI (percent-escapes decoded); `None` for other schemes.
pub(crate) fn uri_to_path(uri: &Uri) -> Option<PathBuf> {
    let rest = uri.as_str().strip_prefix("file://")?;
    // `file:///p` (empty host) or `file://localhost/p`.
    let path = rest.strip_prefix("localhost").unwrap_or(rest);
    if !path.starts_with('/') {
        return None;
    }
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |b: u8| (b as char).to_digit(16);
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            if let (Some(h), Some(l)) = (hex(bytes[i + 1]), hex(bytes[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    Some(PathBuf::from(String::from_utf8(out).ok()?))
}

/// The `file:` URI of an absolute path, escaping what a URI path may not hold.
pub(crate) fn path_to_uri(path: &Path) -> Option<Uri> {
    let text = path.to_str()?;
    let mut out = String::from("file://");
    for b in text.bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~!$&'()*+,;=:@".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_and_positions_round_trip_in_both_encodings() {
        let text = "a\nμ𝄞b\n\nend";
        for enc in [Encoding::Utf8, Encoding::Utf16] {
            for (i, _) in text.char_indices().chain([(text.len(), ' ')]) {
                assert_eq!(offset(text, position(text, i, enc), enc), i, "{enc:?} {i}");
            }
        }
        // `b` after μ (1 UTF-16 unit, 2 bytes) and 𝄞 (2 units, 4 bytes).
        let b = text.find('b').unwrap();
        assert_eq!(position(text, b, Encoding::Utf16), Position::new(1, 3));
        assert_eq!(position(text, b, Encoding::Utf8), Position::new(1, 6));
        assert_eq!(offset(text, Position::new(1, 99), Encoding::Utf16), b + 1);
        assert_eq!(
            offset(text, Position::new(9, 0), Encoding::Utf16),
            text.len()
        );
    }

    #[test]
    fn file_uris_and_paths_convert_both_ways() {
        let p = Path::new("/tmp/a dir/ré.hgs");
        let uri = path_to_uri(p).unwrap();
        assert_eq!(uri.as_str(), "file:///tmp/a%20dir/r%C3%A9.hgs");
        assert_eq!(uri_to_path(&uri).unwrap(), p);
        let other: Uri = "untitled:Untitled-1".parse().unwrap();
        assert_eq!(uri_to_path(&other), None);
    }
}
