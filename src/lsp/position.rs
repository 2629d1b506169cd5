//! Byte offsets ↔ LSP positions (a line and a column in UTF-16 code units, the protocol's
//! default encoding).

use lsp_types::{Position, Range};

use crate::source::Span;

/// The start of every line of one text.
#[derive(Clone, Debug)]
pub struct LineIndex {
    starts: Vec<u32>,
}

impl LineIndex {
    /// Indexes a text.
    pub fn new(text: &str) -> LineIndex {
        let starts = std::iter::once(0).chain(text.match_indices('\n').map(|(i, _)| i as u32 + 1)).collect();
        LineIndex { starts }
    }

    /// The position of a byte offset (clamped to the text, moved back to a character start).
    pub fn position(&self, text: &str, offset: u32) -> Position {
        let mut offset = (offset as usize).min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.starts.partition_point(|&s| s as usize <= offset) - 1;
        let start = self.starts[line] as usize;
        let character = text[start..offset].encode_utf16().count() as u32;
        Position { line: line as u32, character }
    }

    /// The byte offset of a position; a column past the line's end means its end, a line past
    /// the text's end the text's end.
    pub fn offset(&self, text: &str, position: Position) -> u32 {
        let Some(&start) = self.starts.get(position.line as usize) else { return text.len() as u32 };
        let end = self.starts.get(position.line as usize + 1).map_or(text.len(), |&e| e as usize - 1);
        let line = &text[start as usize..end];
        let mut units = 0u32;
        for (i, c) in line.char_indices() {
            if units >= position.character {
                return start + i as u32;
            }
            units += c.len_utf16() as u32;
        }
        end as u32
    }

    /// The range of a span.
    pub fn range(&self, text: &str, span: Span) -> Range {
        Range { start: self.position(text, span.start), end: self.position(text, span.end) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_count_utf16_units() {
        let text = "(a ?é)\n;; 𝄞 x\n";
        let ix = LineIndex::new(text);
        let x = text.find('x').expect("x") as u32;
        assert_eq!(ix.position(text, x), Position { line: 1, character: 6 });
        assert_eq!(ix.offset(text, Position { line: 1, character: 6 }), x);
        assert_eq!(ix.offset(text, Position { line: 0, character: 99 }), 7, "the end of the line");
        assert_eq!(ix.offset(text, Position { line: 9, character: 0 }), text.len() as u32);
    }
}
