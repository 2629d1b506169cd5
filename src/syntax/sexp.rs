//! The reader of `.htn` text and the s-expression tree it produces, with spans.
//!
//! A tree lives in an [`Arena`] and borrows from it and from the text: its lists are slices
//! allocated in one bump arena, and names are the text's own bytes unless lower-casing changed
//! them. Reading allocates a few chunks instead of one vector per list, and dropping a tree
//! frees those chunks instead of walking it (a fifth of checking Monroe went to the lists'
//! allocations and frees).

use std::borrow::Cow;

use bumpalo::Bump;

use super::error::SyntaxError;
use super::scan::{MAX_NESTING, Scan, comment_end, is_delimiter, number_shape, scan};
use crate::source::{Span, canonical, canonical_cow, string_close};

/// Where the trees of one reading live; dropping it frees them all at once.
#[derive(Debug, Default)]
pub struct Arena(Bump);

impl Arena {
    /// A name as read: the text's own bytes when already canonical, else a copy in the arena.
    pub(super) fn name<'a>(&'a self, name: Cow<'a, str>) -> &'a str {
        match name {
            Cow::Borrowed(text) => text,
            Cow::Owned(changed) => self.0.alloc_str(&changed),
        }
    }

    /// A list's items, moved into the arena.
    pub(super) fn list<'a>(&'a self, items: impl ExactSizeIterator<Item = Sexp<'a>>) -> &'a [Sexp<'a>] {
        self.0.alloc_slice_fill_iter(items)
    }
}

/// One s-expression with its span.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sexp<'a> {
    /// What it is.
    pub kind: SexpKind<'a>,
    /// Where it is.
    pub span: Span,
}

/// The kinds of s-expression.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SexpKind<'a> {
    /// `( … )`.
    List(&'a [Sexp<'a>]),
    /// A bare symbol, already in canonical (lower-case) form.
    Symbol(&'a str),
    /// `?name`, canonical form without the `?`.
    Variable(&'a str),
    /// An integer literal.
    Int(i64),
    /// A floating-point literal.
    Float(f64),
    /// `"text"`, a symbol whose name may hold spaces; canonical (lower-case) form.
    String(&'a str),
}

impl<'a> Sexp<'a> {
    /// The symbol's name, if this is a symbol or a string.
    pub fn as_symbol(&self) -> Option<&'a str> {
        match self.kind {
            SexpKind::Symbol(s) | SexpKind::String(s) => Some(s),
            _ => None,
        }
    }

    /// The items, if this is a list.
    pub fn as_list(&self) -> Option<&'a [Sexp<'a>]> {
        match self.kind {
            SexpKind::List(items) => Some(items),
            _ => None,
        }
    }

    /// A short description for "expected …, found …" messages.
    pub fn describe(&self) -> &'static str {
        match &self.kind {
            SexpKind::List([]) => "an empty list",
            SexpKind::List(_) => "a list",
            SexpKind::Symbol(_) => "a symbol",
            SexpKind::Variable(_) => "a variable",
            SexpKind::Int(_) | SexpKind::Float(_) => "a number",
            SexpKind::String(_) => "a string",
        }
    }
}

/// Parses a whole text into its top-level s-expressions, collecting every syntax error.
pub fn parse_sexps<'a>(text: &'a str, arena: &'a Arena, errors: &mut Vec<SyntaxError>) -> Vec<Sexp<'a>> {
    scanned(text, errors).map_or_else(Vec::new, |text| read(text, arena, errors))
}

/// The part of the text to read after the pre-scan: all of it, the part before an unclosed
/// `#|`, or nothing when it nests too deep (each reported).
pub(super) fn scanned<'t>(text: &'t str, errors: &mut Vec<SyntaxError>) -> Option<&'t str> {
    match scan(text) {
        Scan::Clean => Some(text),
        Scan::TooDeep(span) => {
            errors.push(SyntaxError::TooDeep { span, limit: MAX_NESTING });
            None
        }
        Scan::UnterminatedComment(at) => {
            errors.push(SyntaxError::UnterminatedComment { span: Span::new(at, at + 2) });
            Some(&text[..at])
        }
    }
}

/// Reads the text as `grammar/htn.pest` does, in one pass with a stack of open lists instead of
/// pest's recursive rules: compiling Monroe spent 45% of its instructions in pest's
/// bookkeeping. `syntax::grammar`'s tests hold the two to the same trees and errors.
fn read<'a>(text: &'a str, arena: &'a Arena, errors: &mut Vec<SyntaxError>) -> Vec<Sexp<'a>> {
    let bytes = text.as_bytes();
    // The items of every open list, outermost first, on one stack: a list's items move into the
    // arena, as a slice of their exact length, when it closes.
    let mut items: Vec<Sexp<'a>> = Vec::new();
    // Each open list: where its `(` is and where its items start on the stack.
    let mut open: Vec<(usize, usize)> = Vec::new();
    let mut top = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let start = i;
        let sexp = match bytes[i] {
            b' ' | b'\t' | b'\n' | b'\r' => {
                i += 1;
                continue;
            }
            b';' => {
                i = bytes[i..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |n| i + n);
                continue;
            }
            b'#' if bytes.get(i + 1) == Some(&b'|') => {
                match comment_end(bytes, i, usize::MAX) {
                    Ok(end) => i = end,
                    Err(_) => {
                        errors.push(SyntaxError::UnterminatedComment { span: Span::new(i, i + 2) });
                        i = bytes.len();
                    }
                }
                continue;
            }
            b'(' => {
                open.push((i, items.len()));
                i += 1;
                continue;
            }
            b')' => {
                i += 1;
                let Some((at, first)) = open.pop() else {
                    errors.push(SyntaxError::StrayClose { span: Span::new(start, i) });
                    continue;
                };
                Sexp { kind: SexpKind::List(arena.list(items.drain(first..))), span: Span::new(at, i) }
            }
            b'"' => {
                let Some(end) = string_close(bytes, i) else {
                    errors.push(SyntaxError::UnterminatedString { span: Span::new(i, i + 1) });
                    i = bytes.len();
                    continue;
                };
                i = end;
                let raw = &text[start + 1..end - 1];
                let name = match raw.contains('\\') {
                    true => Cow::Owned(canonical(&unescape(raw))),
                    false => canonical_cow(raw),
                };
                Sexp { kind: SexpKind::String(arena.name(name)), span: Span::new(start, end) }
            }
            // The byte order mark is whitespace between tokens, though not a delimiter.
            0xEF if text[i..].starts_with('\u{feff}') => {
                i += '\u{feff}'.len_utf8();
                continue;
            }
            _ => {
                i = bytes[i..].iter().position(|&b| is_delimiter(b)).map_or(bytes.len(), |n| i + n);
                let span = Span::new(start, i);
                let Some(kind) = atom(&text[start..i], arena, span, errors) else { continue };
                Sexp { kind, span }
            }
        };
        if open.is_empty() { top.push(sexp) } else { items.push(sexp) }
    }
    // A list still open at the end runs to it, innermost first, as the grammar's `close = &EOI`.
    while let Some((at, first)) = open.pop() {
        errors.push(SyntaxError::UnclosedList { span: Span::new(at, at + 1) });
        let sexp = Sexp { kind: SexpKind::List(arena.list(items.drain(first..))), span: Span::new(at, bytes.len()) };
        if open.is_empty() { top.push(sexp) } else { items.push(sexp) }
    }
    top
}

/// What an atom of the grammar is: a number if all of it is one, a variable if it starts with
/// `?`, else a symbol.
pub(super) fn atom<'a>(
    text: &'a str,
    arena: &'a Arena,
    span: Span,
    errors: &mut Vec<SyntaxError>,
) -> Option<SexpKind<'a>> {
    if let Some(name) = text.strip_prefix('?') {
        if name.is_empty() {
            errors.push(SyntaxError::EmptyVariable { span });
            return None;
        }
        return Some(SexpKind::Variable(arena.name(canonical_cow(name))));
    }
    let Some(looks_float) = number_shape(text) else {
        return Some(SexpKind::Symbol(arena.name(canonical_cow(text))));
    };
    match (looks_float, text.parse::<i64>()) {
        (false, Ok(i)) => Some(SexpKind::Int(i)),
        // An integer that does not fit is refused, not silently rounded to a float.
        (false, Err(_)) => {
            errors.push(SyntaxError::BadNumber { span });
            None
        }
        _ => match text.parse::<f64>() {
            Ok(f) if f.is_finite() => Some(SexpKind::Float(f)),
            _ => {
                errors.push(SyntaxError::BadNumber { span });
                None
            }
        },
    }
}

pub(super) fn unescape(raw: &str) -> String {
    let mut out = String::with_capacity(raw.len());
    let mut chars = raw.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            match chars.next() {
                Some('n') => out.push('\n'),
                Some('t') => out.push('\t'),
                Some(other) => out.push(other),
                None => {}
            }
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds<'a>(text: &'a str, arena: &'a Arena) -> (Vec<SexpKind<'a>>, usize) {
        let mut errors = Vec::new();
        let sexps = parse_sexps(text, arena, &mut errors);
        (sexps.into_iter().map(|s| s.kind).collect(), errors.len())
    }

    #[test]
    fn atoms_are_numbers_only_when_all_of_them_is_one() {
        let sym = SexpKind::Symbol;
        let arena = Arena::default();
        let (got, errors) = kinds("1 -2 +3 1.5 -2.5e3 1E+2 1.e5 1.5e 1e 1.2.3 12abc + - . e5 Foo", &arena);
        assert_eq!(errors, 0);
        assert_eq!(
            got,
            [
                SexpKind::Int(1),
                SexpKind::Int(-2),
                SexpKind::Int(3),
                SexpKind::Float(1.5),
                SexpKind::Float(-2500.0),
                SexpKind::Float(100.0),
                sym("1.e5"),
                sym("1.5e"),
                sym("1e"),
                sym("1.2.3"),
                sym("12abc"),
                sym("+"),
                sym("-"),
                sym("."),
                sym("e5"),
                sym("foo"),
            ]
        );
    }

    #[test]
    fn variables_start_with_a_question_mark_and_need_a_name() {
        let arena = Arena::default();
        let (got, errors) = kinds("?x ?Long-Name ?1 ? (a?b)", &arena);
        assert_eq!(errors, 1, "the nameless `?` is an error");
        assert_eq!(
            got,
            [
                SexpKind::Variable("x"),
                SexpKind::Variable("long-name"),
                SexpKind::Variable("1"),
                SexpKind::List(&[Sexp { kind: SexpKind::Symbol("a?b"), span: Span::new(20, 23) }]),
            ]
        );
    }

    #[test]
    fn numbers_that_do_not_fit_are_refused() {
        let arena = Arena::default();
        assert_eq!(kinds("99999999999999999999 1e999 7", &arena), (vec![SexpKind::Int(7)], 2));
    }
}
