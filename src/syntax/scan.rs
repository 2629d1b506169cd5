//! A linear pre-scan of the text, token by token as the grammar reads it, that enforces the
//! reader's one depth rule and finds an unterminated block comment before pest does.
//!
//! pest parses recursively, so nesting must be bounded before it runs: lists and block comments
//! count together, since both are recursive rules. And a `#|` that is never closed makes the
//! grammar's nested-comment rule backtrack exponentially before it falls back to the
//! unterminated-comment rule, so the scan finds it first and the parser only sees the text
//! before it. Strings, line comments and symbols are skipped as the grammar reads them, so
//! parentheses inside them do not count.
//!
//! The lexical rules the reader and the token list share live here too: where an atom ends,
//! where a string (`source::string_end`, which the JSON layout uses too) or block comment ends,
//! and which atoms are numbers.

use crate::source::Span;
pub(super) use crate::source::string_end;

/// Lists and block comments nested deeper than this are refused.
pub const MAX_NESTING: usize = 256;

/// What the scan found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scan {
    /// Nothing in the way: parse the whole text.
    Clean,
    /// The nesting limit is passed at this `(` or `#|`.
    TooDeep(Span),
    /// A block comment starts here and is never closed: parse only the text before it.
    UnterminatedComment(usize),
}

/// Whitespace as the grammar skips it; `\u{feff}` too, though it does not end a symbol.
pub(super) fn is_space(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\r' | '\n' | '\u{feff}')
}

pub(super) fn is_delimiter(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n' | b'(' | b')' | b'"' | b';')
}

/// Whether a whole atom is a number, `[+-]?DIGITS(.DIGITS)?([eE][+-]?DIGITS)?`, and if so
/// whether it has a fraction or an exponent (a float).
pub(super) fn number_shape(word: &str) -> Option<bool> {
    let digits = |s: &str| s.len() - s.trim_start_matches(|c: char| c.is_ascii_digit()).len();
    let rest = word.strip_prefix(['+', '-']).unwrap_or(word);
    let whole = digits(rest);
    if whole == 0 {
        return None;
    }
    let mut rest = &rest[whole..];
    let mut float = false;
    if let Some(fraction) = rest.strip_prefix('.') {
        let n = digits(fraction);
        if n == 0 {
            return None;
        }
        rest = &fraction[n..];
        float = true;
    }
    if let Some(exponent) = rest.strip_prefix(['e', 'E']) {
        let exponent = exponent.strip_prefix(['+', '-']).unwrap_or(exponent);
        let n = digits(exponent);
        if n == 0 {
            return None;
        }
        rest = &exponent[n..];
        float = true;
    }
    rest.is_empty().then_some(float)
}

/// Scans the whole text once.
pub fn scan(text: &str) -> Scan {
    let bytes = text.as_bytes();
    let mut lists = 0usize;
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'(' => {
                lists += 1;
                if lists > MAX_NESTING {
                    return Scan::TooDeep(Span::new(i, i + 1));
                }
                i += 1;
            }
            b')' => {
                lists = lists.saturating_sub(1);
                i += 1;
            }
            b';' => i = bytes[i..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |p| i + p),
            b'"' => i = string_end(bytes, i),
            b'#' if bytes.get(i + 1) == Some(&b'|') => match comment_end(bytes, i, MAX_NESTING - lists) {
                Ok(end) => i = end,
                Err(scan) => return scan,
            },
            _ => {
                let c = text[i..].chars().next().unwrap_or(' ');
                if is_space(c) {
                    i += c.len_utf8();
                } else {
                    // A number, variable or symbol runs to the next delimiter.
                    i += bytes[i..].iter().position(|&b| is_delimiter(b)).unwrap_or(bytes.len() - i);
                }
            }
        }
    }
    Scan::Clean
}

/// One past the `|#` closing the block comment opening at `start`, nested comments included;
/// `room` is how many levels of nesting (itself included) the limit still allows.
pub(super) fn comment_end(bytes: &[u8], start: usize, room: usize) -> Result<usize, Scan> {
    let mut depth = 0usize;
    let mut i = start;
    while i + 1 < bytes.len() {
        match (bytes[i], bytes[i + 1]) {
            (b'#', b'|') => {
                depth += 1;
                if depth > room {
                    return Err(Scan::TooDeep(Span::new(i, i + 2)));
                }
                i += 2;
            }
            (b'|', b'#') => {
                depth -= 1;
                i += 2;
                if depth == 0 {
                    return Ok(i);
                }
            }
            _ => i += 1,
        }
    }
    Err(Scan::UnterminatedComment(start))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parentheses_in_strings_and_comments_do_not_count() {
        let text = format!("\"{}\" ; {}\n#| {} |# (a)", "(".repeat(300), "(".repeat(300), "(".repeat(300));
        assert_eq!(scan(&text), Scan::Clean);
    }

    #[test]
    fn lists_and_comments_share_one_limit() {
        let lists = "(".repeat(MAX_NESTING + 1);
        assert_eq!(scan(&lists), Scan::TooDeep(Span::new(MAX_NESTING, MAX_NESTING + 1)));
        let comments = "#|".repeat(100_000);
        assert!(matches!(scan(&comments), Scan::TooDeep(_)));
        let mixed = format!("{}{}", "(".repeat(200), "#| ".repeat(57));
        assert!(matches!(scan(&mixed), Scan::TooDeep(_)));
        let fits = format!("{}{}{}", "(".repeat(200), "#| ".repeat(56), " |#".repeat(56));
        assert_eq!(scan(&fits), Scan::Clean);
    }

    #[test]
    fn an_unclosed_comment_is_found_where_it_starts() {
        assert_eq!(scan("(a) #| #| |# b"), Scan::UnterminatedComment(4));
        // Inside a symbol, `#|` is part of the symbol.
        assert_eq!(scan("a#|b c"), Scan::Clean);
    }
}
