//! The reader of `.htn` text and the s-expression tree it produces, with spans.

use smol_str::SmolStr;

use super::error::SyntaxError;
use super::scan::{MAX_NESTING, Scan, comment_end, is_delimiter, number_shape, scan};
use crate::source::{Span, canonical_cow, string_close};

/// One s-expression with its span.
#[derive(Clone, Debug, PartialEq)]
pub struct Sexp {
    /// What it is.
    pub kind: SexpKind,
    /// Where it is.
    pub span: Span,
}

/// The kinds of s-expression.
#[derive(Clone, Debug, PartialEq)]
pub enum SexpKind {
    /// `( … )`.
    List(Vec<Sexp>),
    /// A bare symbol, already in canonical (lower-case) form.
    Symbol(SmolStr),
    /// `?name`, canonical form without the `?`.
    Variable(SmolStr),
    /// An integer literal.
    Int(i64),
    /// A floating-point literal.
    Float(f64),
    /// `"text"`, a symbol whose name may hold spaces; canonical (lower-case) form.
    String(SmolStr),
}

impl Sexp {
    /// The symbol's name, if this is a symbol or a string.
    pub fn as_symbol(&self) -> Option<&str> {
        match &self.kind {
            SexpKind::Symbol(s) | SexpKind::String(s) => Some(s),
            _ => None,
        }
    }

    /// The items, if this is a list.
    pub fn as_list(&self) -> Option<&[Sexp]> {
        match &self.kind {
            SexpKind::List(items) => Some(items),
            _ => None,
        }
    }

    /// A short description for "expected …, found …" messages.
    pub fn describe(&self) -> &'static str {
        match &self.kind {
            SexpKind::List(items) if items.is_empty() => "an empty list",
            SexpKind::List(_) => "a list",
            SexpKind::Symbol(_) => "a symbol",
            SexpKind::Variable(_) => "a variable",
            SexpKind::Int(_) | SexpKind::Float(_) => "a number",
            SexpKind::String(_) => "a string",
        }
    }
}

/// Parses a whole text into its top-level s-expressions, collecting every syntax error.
pub fn parse_sexps(text: &str, errors: &mut Vec<SyntaxError>) -> Vec<Sexp> {
    scanned(text, errors).map_or_else(Vec::new, |text| read(text, errors))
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
fn read(text: &str, errors: &mut Vec<SyntaxError>) -> Vec<Sexp> {
    let bytes = text.as_bytes();
    // The items of every open list, outermost first, on one stack: a list's items move into a
    // vector of their exact length when it closes, instead of each list growing its own.
    let mut items: Vec<Sexp> = Vec::new();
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
                Sexp { kind: SexpKind::List(items.split_off(first)), span: Span::new(at, i) }
            }
            b'"' => {
                let Some(end) = string_close(bytes, i) else {
                    errors.push(SyntaxError::UnterminatedString { span: Span::new(i, i + 1) });
                    i = bytes.len();
                    continue;
                };
                i = end;
                Sexp {
                    kind: SexpKind::String(SmolStr::new(canonical_cow(&unescape(&text[start + 1..end - 1])))),
                    span: Span::new(start, end),
                }
            }
            // The byte order mark is whitespace between tokens, though not a delimiter.
            0xEF if text[i..].starts_with('\u{feff}') => {
                i += '\u{feff}'.len_utf8();
                continue;
            }
            _ => {
                i = bytes[i..].iter().position(|&b| is_delimiter(b)).map_or(bytes.len(), |n| i + n);
                let span = Span::new(start, i);
                let Some(kind) = atom(&text[start..i], span, errors) else { continue };
                Sexp { kind, span }
            }
        };
        if open.is_empty() { top.push(sexp) } else { items.push(sexp) }
    }
    // A list still open at the end runs to it, innermost first, as the grammar's `close = &EOI`.
    while let Some((at, first)) = open.pop() {
        errors.push(SyntaxError::UnclosedList { span: Span::new(at, at + 1) });
        let sexp = Sexp { kind: SexpKind::List(items.split_off(first)), span: Span::new(at, bytes.len()) };
        if open.is_empty() { top.push(sexp) } else { items.push(sexp) }
    }
    top
}

/// What an atom of the grammar is: a number if all of it is one, a variable if it starts with
/// `?`, else a symbol.
pub(super) fn atom(text: &str, span: Span, errors: &mut Vec<SyntaxError>) -> Option<SexpKind> {
    if let Some(name) = text.strip_prefix('?') {
        if name.is_empty() {
            errors.push(SyntaxError::EmptyVariable { span });
            return None;
        }
        return Some(SexpKind::Variable(SmolStr::new(canonical_cow(name))));
    }
    let Some(looks_float) = number_shape(text) else {
        return Some(SexpKind::Symbol(SmolStr::new(canonical_cow(text))));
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

    fn kinds(text: &str) -> (Vec<SexpKind>, usize) {
        let mut errors = Vec::new();
        let sexps = parse_sexps(text, &mut errors);
        (sexps.into_iter().map(|s| s.kind).collect(), errors.len())
    }

    #[test]
    fn atoms_are_numbers_only_when_all_of_them_is_one() {
        let sym = |s: &str| SexpKind::Symbol(s.into());
        let (got, errors) = kinds("1 -2 +3 1.5 -2.5e3 1E+2 1.e5 1.5e 1e 1.2.3 12abc + - . e5 Foo");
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
        let (got, errors) = kinds("?x ?Long-Name ?1 ? (a?b)");
        assert_eq!(errors, 1, "the nameless `?` is an error");
        assert_eq!(
            got,
            [
                SexpKind::Variable("x".into()),
                SexpKind::Variable("long-name".into()),
                SexpKind::Variable("1".into()),
                SexpKind::List(vec![Sexp { kind: SexpKind::Symbol("a?b".into()), span: Span::new(20, 23) }]),
            ]
        );
    }

    #[test]
    fn numbers_that_do_not_fit_are_refused() {
        assert_eq!(kinds("99999999999999999999 1e999 7"), (vec![SexpKind::Int(7)], 2));
    }
}
