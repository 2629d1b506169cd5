//! Source files and byte spans into them.

use std::borrow::Cow;
use std::sync::Arc;

/// The canonical form of a symbol: SHOP reads symbols case-insensitively, so htnc folds them
/// to lower case (Unicode lower-casing) where text enters (files, JSON, registered hook names),
/// and nothing later compares case.
pub fn canonical(text: &str) -> String {
    canonical_cow(text).into_owned()
}

/// The canonical form, borrowed when the text is in it already.
pub fn canonical_cow(text: &str) -> Cow<'_, str> {
    // Most names are lower-case ASCII already, and copying them is far cheaper than Unicode
    // lower-casing, which goes character by character.
    if text.bytes().all(|b| b.is_ascii() && !b.is_ascii_uppercase()) {
        Cow::Borrowed(text)
    } else {
        Cow::Owned(text.to_lowercase())
    }
}

/// One past the closing quote of the string opening at `start` (the end of the text when it
/// is never closed). `.htn` strings and JSON strings quote and escape alike (`"`, `\\`).
pub fn string_end(bytes: &[u8], start: usize) -> usize {
    string_close(bytes, start).unwrap_or(bytes.len())
}

/// One past the closing quote of the string opening at `start`, if it is closed: a `\\` at
/// the very end escapes nothing, so the string is not.
pub fn string_close(bytes: &[u8], start: usize) -> Option<usize> {
    let mut i = start + 1;
    while i < bytes.len() {
        match bytes[i] {
            b'\\' => i += 2,
            b'"' => return Some(i + 1),
            _ => i += 1,
        }
    }
    None
}

/// One past the JSON number or literal (`true`, `false`, `null`) starting at `start`: the next
/// delimiter or whitespace, or the end of the text.
pub fn json_scalar_end(bytes: &[u8], start: usize) -> usize {
    let ends = |c: &u8| matches!(c, b',' | b':' | b'[' | b']' | b'{' | b'}' | b'"' | b' ' | b'\n' | b'\r' | b'\t');
    bytes[start..].iter().position(ends).map_or(bytes.len(), |n| start + n)
}

/// The language a file is written in, which decides its reader and a few rules of checking.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Language {
    /// htnc's own SHOP-like language (`.htn`).
    #[default]
    Htn,
    /// A SHOP2 file read as it is (`.shop`, `.shop2`, `.shop3`, `.lisp`): the same forms, with
    /// SHOP2's leniency (undefined subtasks fail when reached, Lisp functions through `call`).
    Shop2,
    /// HDDL, the input language of the IPC HTN tracks (`.hddl`, or text starting `(define`).
    Hddl,
}

impl Language {
    /// The language of a file, by its extension and, failing that, its first form.
    pub fn of(name: &str, text: &str) -> Language {
        let ext = std::path::Path::new(name).extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("hddl") => Language::Hddl,
            _ if starts_with_define(text) => Language::Hddl,
            Some("shop" | "shop2" | "shop3" | "lisp") => Language::Shop2,
            _ => Language::Htn,
        }
    }

    /// Whether a name that neither subtasks nor preconditions fix may stay unknown to EXPLAIN
    /// (files we read as they are; htnc's own language asks for `?_x` instead).
    pub fn lenient_parameters(self) -> bool {
        self != Language::Htn
    }

    /// The language's name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Language::Htn => "htnc",
            Language::Shop2 => "SHOP2",
            Language::Hddl => "HDDL",
        }
    }
}

/// Whether the first form of a text (after blanks and `;` comments) is `(define …`.
fn starts_with_define(text: &str) -> bool {
    let mut rest = text.trim_start_matches('\u{feff}');
    loop {
        rest = rest.trim_start();
        match rest.strip_prefix(';') {
            Some(comment) => rest = comment.split_once('\n').map_or("", |(_, r)| r),
            None => break,
        }
    }
    let Some(after) = rest.strip_prefix('(') else { return false };
    let after = after.trim_start();
    let (Some(word), Some(next)) = (after.get(..6), after.get(6..)) else { return false };
    word.eq_ignore_ascii_case("define") && next.chars().next().is_none_or(|c| c.is_whitespace() || c == '(')
}

/// The predicate HDDL's types become: `(:type OBJECT TYPE)` holds for an object's type and each
/// of its ancestors. No HDDL predicate can be named so, since HDDL names start with a letter.
pub const TYPE_PREDICATE: &str = ":type";

/// A named source text (a `.htn` file, a problem file, an observation file).
#[derive(Clone, Debug)]
pub struct Source {
    /// The name shown in diagnostics: a path as the user gave it, never made absolute.
    pub name: String,
    /// The whole text.
    pub text: Arc<str>,
}

impl Source {
    /// A source from a name and its text.
    pub fn new(name: impl Into<String>, text: impl Into<Arc<str>>) -> Self {
        Source { name: name.into(), text: text.into() }
    }

    /// Reads a file; the name is the path exactly as given.
    pub fn read(path: &std::path::Path) -> std::io::Result<Self> {
        let text = std::fs::read_to_string(path)?;
        Ok(Source::new(path.display().to_string(), text))
    }

    /// The language the text is written in.
    pub fn language(&self) -> Language {
        Language::of(&self.name, &self.text)
    }

    /// The text a span covers.
    pub fn slice(&self, span: Span) -> &str {
        &self.text[span.start as usize..span.end as usize]
    }

    /// The 1-based line and column (in characters, as editors count) of a byte offset.
    pub fn line_col(&self, offset: u32) -> (usize, usize) {
        let mut at = (offset as usize).min(self.text.len());
        while !self.text.is_char_boundary(at) {
            at -= 1;
        }
        let before = &self.text[..at];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |nl| nl + 1);
        (line, before[line_start..].chars().count() + 1)
    }
}

/// A half-open byte range `[start, end)` into one source.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Span {
    /// First byte.
    pub start: u32,
    /// One past the last byte.
    pub end: u32,
}

impl Span {
    /// A span from byte offsets.
    pub fn new(start: usize, end: usize) -> Self {
        Span { start: start as u32, end: end as u32 }
    }

    /// The smallest span holding both.
    pub fn to(self, other: Span) -> Span {
        Span { start: self.start.min(other.start), end: self.end.max(other.end) }
    }
}

impl From<Span> for miette::SourceSpan {
    fn from(span: Span) -> Self {
        miette::SourceSpan::new((span.start as usize).into(), (span.end - span.start) as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::{Source, canonical};

    #[test]
    fn canonical_names_are_lower_case_in_unicode_and_ascii_alike() {
        for (text, expected) in
            [("pick-up", "pick-up"), ("Pick-UP", "pick-up"), ("ÄPFEL", "äpfel"), ("ΣΊΣΥΦΟΣ", "σίσυφος")]
        {
            assert_eq!(canonical(text), expected);
        }
    }

    #[test]
    fn columns_count_characters_and_lines_start_at_one() {
        let source = Source::new("t", "(a b)\n(ä ?x)");
        assert_eq!(source.line_col(0), (1, 1));
        assert_eq!(source.line_col(3), (1, 4));
        // `?` is byte 10 of the text but the fourth character of its line.
        assert_eq!(source.line_col(10), (2, 4));
        // Inside a multi-byte character: the character's own column.
        assert_eq!(source.line_col(8), (2, 2));
    }
}
