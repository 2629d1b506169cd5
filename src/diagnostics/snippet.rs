//! The source text miette renders: long lines clipped around the labels on them, and columns
//! counted in characters of the original text.
//!
//! miette pads underlines with `format!("{:width$}")`, whose width cannot exceed `u16::MAX`, so
//! a label far into a long line would make it panic; and it counts the header's column in
//! bytes. A line longer than [`MAX_LINE`] bytes is therefore cut down to windows around the
//! labels it holds (joined by `...`), every label is moved into the cut text, and the header's
//! line and column are computed from the original text, in characters, as editors count.

use std::borrow::Cow;

use miette::{LabeledSpan, MietteError, MietteSpanContents, SourceCode, SourceSpan, SpanContents};

use crate::source::Source;

/// Lines longer than this many bytes are shown clipped.
pub const MAX_LINE: usize = 240;
/// Bytes kept on either side of a label's start and end in a clipped line.
const MARGIN: usize = 60;
/// What stands for a cut-out piece of a line.
const ELISION: &str = "...";

/// A piece of the original text kept in the rendered text.
#[derive(Clone, Copy, Debug)]
struct Piece {
    /// Where it starts in the rendered text.
    rendered: usize,
    /// Where it starts in the original text.
    original: usize,
    /// Its length in bytes.
    len: usize,
}

/// The rendered text of a source for a set of labels, with the map back to the original.
pub struct Snippet<'s> {
    source: &'s Source,
    text: Cow<'s, str>,
    pieces: Vec<Piece>,
}

impl<'s> Snippet<'s> {
    /// The text to render `labels` against (the source itself when no line is too long).
    pub fn new(source: &'s Source, labels: &[LabeledSpan]) -> Snippet<'s> {
        let original = &*source.text;
        if original.split('\n').all(|line| line.len() <= MAX_LINE) {
            let whole = Piece { rendered: 0, original: 0, len: original.len() };
            return Snippet { source, text: Cow::Borrowed(original), pieces: vec![whole] };
        }
        let mut text = String::with_capacity(original.len().min(1 << 16));
        let mut pieces = Vec::new();
        let mut line_start = 0;
        for line in original.split_inclusive('\n') {
            let line_end = line_start + line.len();
            let keep = if line.len() <= MAX_LINE {
                vec![(line_start, line_end)]
            } else {
                windows(original, line_start, line_end, labels)
            };
            for (i, &(from, to)) in keep.iter().enumerate() {
                if i > 0 || from > line_start {
                    text.push_str(ELISION);
                }
                pieces.push(Piece { rendered: text.len(), original: from, len: to - from });
                text.push_str(&original[from..to]);
            }
            if keep.last().is_some_and(|&(_, to)| to < line_end) {
                // Keep the line's end of line, so that line numbers stay right.
                text.push_str(ELISION);
                if line.ends_with('\n') {
                    pieces.push(Piece { rendered: text.len(), original: line_end - 1, len: 1 });
                    text.push('\n');
                }
            }
            line_start = line_end;
        }
        if pieces.is_empty() {
            pieces.push(Piece { rendered: 0, original: 0, len: 0 });
        }
        Snippet { source, text: Cow::Owned(text), pieces }
    }

    /// An offset of the original text in the rendered text (clamped into the nearest piece).
    fn to_rendered(&self, offset: usize) -> usize {
        let i = self.pieces.partition_point(|p| p.original + p.len < offset).min(self.pieces.len() - 1);
        let p = self.pieces[i];
        p.rendered + offset.saturating_sub(p.original).min(p.len)
    }

    /// An offset of the rendered text in the original text.
    fn to_original(&self, offset: usize) -> usize {
        let i = self.pieces.partition_point(|p| p.rendered + p.len < offset).min(self.pieces.len() - 1);
        let p = self.pieces[i];
        p.original + offset.saturating_sub(p.rendered).min(p.len)
    }

    /// A label moved into the rendered text, marked primary or not.
    pub fn label(&self, label: &LabeledSpan, primary: bool) -> LabeledSpan {
        let start = self.to_rendered(label.offset());
        let end = self.to_rendered(label.offset() + label.len()).max(start);
        let span = SourceSpan::new(start.into(), end - start);
        if primary {
            LabeledSpan::new_primary_with_span(label.label().map(str::to_string), span)
        } else {
            LabeledSpan::new_with_span(label.label().map(str::to_string), span)
        }
    }
}

/// The byte ranges of a long line to keep: around the start and end of every label that
/// touches it, merged; the line's beginning when no label does.
fn windows(text: &str, line_start: usize, line_end: usize, labels: &[LabeledSpan]) -> Vec<(usize, usize)> {
    let mut keep: Vec<(usize, usize)> = Vec::new();
    for l in labels {
        for at in [l.offset(), l.offset() + l.len()] {
            if (line_start..=line_end).contains(&at) {
                let from = floor(text, at.saturating_sub(MARGIN).max(line_start));
                let to = ceil(text, (at + MARGIN).min(line_end));
                keep.push((from, to));
            }
        }
    }
    if keep.is_empty() {
        keep.push((line_start, ceil(text, line_start + MAX_LINE)));
    }
    keep.sort_unstable();
    let mut merged: Vec<(usize, usize)> = Vec::with_capacity(keep.len());
    for (from, to) in keep {
        match merged.last_mut() {
            Some(last) if from <= last.1 + ELISION.len() => last.1 = last.1.max(to),
            _ => merged.push((from, to)),
        }
    }
    merged
}

fn floor(text: &str, mut at: usize) -> usize {
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn ceil(text: &str, mut at: usize) -> usize {
    while !text.is_char_boundary(at) {
        at += 1;
    }
    at
}

impl SourceCode for Snippet<'_> {
    fn read_span<'a>(
        &'a self,
        span: &SourceSpan,
        before: usize,
        after: usize,
    ) -> Result<Box<dyn SpanContents<'a> + 'a>, MietteError> {
        let inner = self.text.as_ref().read_span(span, before, after)?;
        // Line and column as the original text counts them, in characters.
        let (line, column) = self.source.line_col(self.to_original(inner.span().offset()) as u32);
        Ok(Box::new(MietteSpanContents::new_named(
            self.source.name.clone(),
            inner.data(),
            *inner.span(),
            line - 1,
            column - 1,
            inner.line_count(),
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_lines_are_clipped_around_labels_and_short_ones_kept() {
        let text = format!("(a b)\n{}x{}\n(c)\n", " ".repeat(70_000), " ".repeat(5_000));
        let source = Source::new("t", text.as_str());
        let x = text.find('x').expect("x");
        let label = LabeledSpan::new_with_span(Some("here".into()), SourceSpan::new(x.into(), 1));
        let snippet = Snippet::new(&source, std::slice::from_ref(&label));
        assert!(snippet.text.len() < 400, "{}", snippet.text.len());
        assert_eq!(snippet.text.lines().count(), 3);
        let moved = snippet.label(&label, true);
        assert_eq!(&snippet.text[moved.offset()..moved.offset() + 1], "x");
        assert!(snippet.text.starts_with("(a b)\n...") && snippet.text.ends_with("...\n(c)\n"));
    }
}
