//! The pest parser and the s-expression tree it produces, with spans.

use pest::Parser as _;
use pest_derive::Parser;

use super::error::SyntaxError;
use super::scan::{MAX_NESTING, Scan, number_shape, scan};
use crate::source::{Span, canonical};

#[derive(Parser)]
#[grammar = "../grammar/htn.pest"]
struct HtnParser;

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
    Symbol(String),
    /// `?name`, canonical form without the `?`.
    Variable(String),
    /// An integer literal.
    Int(i64),
    /// A floating-point literal.
    Float(f64),
    /// `"text"`, a symbol whose name may hold spaces; canonical (lower-case) form.
    String(String),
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
    let text = match scan(text) {
        Scan::Clean => text,
        Scan::TooDeep(span) => {
            errors.push(SyntaxError::TooDeep { span, limit: MAX_NESTING });
            return Vec::new();
        }
        Scan::UnterminatedComment(at) => {
            errors.push(SyntaxError::UnterminatedComment { span: Span::new(at, at + 2) });
            &text[..at]
        }
    };
    let pairs = match HtnParser::parse(Rule::file, text) {
        Ok(pairs) => pairs,
        Err(err) => {
            // The grammar accepts every input (the fuzz targets check it), so this is a bug
            // in it: say so, at the place pest names.
            let (start, end) = match err.location {
                pest::error::InputLocation::Pos(p) => (p, p),
                pest::error::InputLocation::Span((s, e)) => (s, e),
            };
            errors.push(SyntaxError::Unexpected {
                expected: "text the grammar accepts".to_string(),
                found: err.variant.message().into_owned(),
                span: Span::new(start, end),
                help: Some("the reader should accept any text; please report this input as a bug".to_string()),
            });
            return Vec::new();
        }
    };
    let mut out = Vec::new();
    for pair in pairs.flatten().take(1).flat_map(|file| file.into_inner()) {
        if let Some(sexp) = convert(pair, errors) {
            out.push(sexp);
        }
    }
    out
}

fn convert(pair: pest::iterators::Pair<'_, Rule>, errors: &mut Vec<SyntaxError>) -> Option<Sexp> {
    let s = pair.as_span();
    let span = Span::new(s.start(), s.end());
    let kind = match pair.as_rule() {
        Rule::list => {
            let mut items = Vec::new();
            for inner in pair.into_inner() {
                if inner.as_rule() == Rule::close {
                    if inner.as_str().is_empty() {
                        errors.push(SyntaxError::UnclosedList {
                            span: Span::new(span.start as usize, span.start as usize + 1),
                        });
                    }
                } else if let Some(sexp) = convert(inner, errors) {
                    items.push(sexp);
                }
            }
            SexpKind::List(items)
        }
        Rule::atom => atom(pair.as_str(), span, errors)?,
        Rule::string => {
            let raw = pair.into_inner().next().map_or("", |p| p.as_str());
            SexpKind::String(canonical(&unescape(raw)))
        }
        Rule::stray_close => {
            errors.push(SyntaxError::StrayClose { span });
            return None;
        }
        Rule::unterminated_string => {
            errors.push(SyntaxError::UnterminatedString {
                span: Span::new(span.start as usize, span.start as usize + 1),
            });
            return None;
        }
        Rule::unterminated_comment => {
            errors.push(SyntaxError::UnterminatedComment {
                span: Span::new(span.start as usize, span.start as usize + 2),
            });
            return None;
        }
        _ => return None,
    };
    Some(Sexp { kind, span })
}

/// What an atom of the grammar is: a number if all of it is one, a variable if it starts with
/// `?`, else a symbol.
fn atom(text: &str, span: Span, errors: &mut Vec<SyntaxError>) -> Option<SexpKind> {
    if let Some(name) = text.strip_prefix('?') {
        if name.is_empty() {
            errors.push(SyntaxError::EmptyVariable { span });
            return None;
        }
        return Some(SexpKind::Variable(canonical(name)));
    }
    let Some(looks_float) = number_shape(text) else { return Some(SexpKind::Symbol(canonical(text))) };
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

fn unescape(raw: &str) -> String {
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
        let sym = |s: &str| SexpKind::Symbol(s.to_string());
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
                SexpKind::Variable("x".to_string()),
                SexpKind::Variable("long-name".to_string()),
                SexpKind::Variable("1".to_string()),
                SexpKind::List(vec![Sexp { kind: SexpKind::Symbol("a?b".to_string()), span: Span::new(20, 23) }]),
            ]
        );
    }

    #[test]
    fn numbers_that_do_not_fit_are_refused() {
        assert_eq!(kinds("99999999999999999999 1e999 7"), (vec![SexpKind::Int(7)], 2));
    }
}
