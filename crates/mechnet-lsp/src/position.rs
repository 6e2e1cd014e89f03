//! Byte offsets and LSP positions: a line and a column in UTF-16 code units, as the protocol
//! counts them by default.

use lsp_types::{Position, Range};

/// Where each line of a text starts, so that a position costs a binary search and a walk
/// along one line.
#[derive(Clone, Debug)]
pub struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    /// The index of `text`.
    pub fn new(text: &str) -> LineIndex {
        LineIndex { starts: std::iter::once(0).chain(text.match_indices('\n').map(|(i, _)| i + 1)).collect() }
    }

    /// The position of byte `offset` of `text` (clamped to the text, and back to a character
    /// boundary).
    pub fn position(&self, text: &str, offset: usize) -> Position {
        let mut at = offset.min(text.len());
        while !text.is_char_boundary(at) {
            at -= 1;
        }
        let line = self.starts.partition_point(|&s| s <= at) - 1;
        let column = text[self.starts[line]..at].encode_utf16().count();
        Position::new(line as u32, column as u32)
    }

    /// The range of bytes `start..end` of `text`.
    pub fn range(&self, text: &str, bytes: std::ops::Range<usize>) -> Range {
        Range::new(self.position(text, bytes.start), self.position(text, bytes.end))
    }

    /// The byte offset of `position` in `text`: a column past the line's end is its end (before
    /// the line break), and one inside a surrogate pair is the character's start.
    pub fn offset(&self, text: &str, position: Position) -> usize {
        let Some(&start) = self.starts.get(position.line as usize) else {
            return text.len();
        };
        let end = self.starts.get(position.line as usize + 1).map_or(text.len(), |&next| next - 1);
        let line = &text[start..end.max(start)];
        let line = line.strip_suffix('\r').unwrap_or(line);
        let mut units = 0usize;
        for (i, c) in line.char_indices() {
            units += c.len_utf16();
            if units > position.character as usize {
                return start + i;
            }
        }
        start + line.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_count_utf16_units_and_round_trip() {
        // `é` is one UTF-16 unit in two bytes; `𝑘` is two units in four bytes.
        let text = "# é 𝑘 comment\nparam k = 1\r\nnetwork n = spring(k)";
        let index = LineIndex::new(text);
        let k = text.find("k =").expect("k");
        assert_eq!(index.position(text, k), Position::new(1, 6));
        let after = text.find(" comment").expect("comment");
        // `# é 𝑘` is 1 + 1 + 1 + 1 + 2 units.
        assert_eq!(index.position(text, after), Position::new(0, 6));
        for offset in (0..=text.len()).filter(|&o| text.is_char_boundary(o)) {
            let p = index.position(text, offset);
            let back = index.offset(text, p);
            // The `\r` of a CRLF is no position of its own: it maps to the line's end.
            assert!(back == offset || &text[back..offset] == "\r", "{offset} → {p:?} → {back}");
        }
        // Past the end of a line, the line's end; past the last line, the text's end.
        assert_eq!(index.offset(text, Position::new(1, 99)), text.find("\r\n").expect("crlf"));
        assert_eq!(index.offset(text, Position::new(9, 0)), text.len());
        // Inside the surrogate pair: the character's start.
        assert_eq!(index.offset(text, Position::new(0, 5)), text.find('𝑘').expect("k"));
    }
}
