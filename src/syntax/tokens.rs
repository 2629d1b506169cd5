//! The text as a flat list of tokens, comments included, read as the grammar reads it: what
//! the formatter lays out and what an editor colours. Unlike the reader it keeps comments and
//! the exact text of every token, and it never fails: an unterminated string or block comment
//! runs to the end of the text.

use super::scan::{comment_end, is_delimiter, is_space, number_shape, string_end};
use crate::source::Span;

/// What a token is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TokenKind {
    /// `(`.
    Open,
    /// `)`.
    Close,
    /// `; …` to the end of the line.
    LineComment,
    /// `#| … |#`, nested ones included.
    BlockComment,
    /// `"…"`.
    String,
    /// `?name`.
    Variable,
    /// An integer or a float.
    Number,
    /// Any other symbol.
    Symbol,
}

impl TokenKind {
    /// Whether the token is a comment.
    pub fn is_comment(self) -> bool {
        matches!(self, TokenKind::LineComment | TokenKind::BlockComment)
    }
}

/// One token with its span.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Token {
    /// What it is.
    pub kind: TokenKind,
    /// Where it is.
    pub span: Span,
}

/// Every token of the text, in order.
pub fn tokens(text: &str) -> Vec<Token> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let (kind, end) = match bytes[i] {
            b'(' => (TokenKind::Open, i + 1),
            b')' => (TokenKind::Close, i + 1),
            b';' => {
                (TokenKind::LineComment, bytes[i..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |p| i + p))
            }
            b'"' => (TokenKind::String, string_end(bytes, i).min(bytes.len())),
            b'#' if bytes.get(i + 1) == Some(&b'|') => {
                (TokenKind::BlockComment, comment_end(bytes, i, usize::MAX).unwrap_or(bytes.len()))
            }
            _ => {
                let c = text[i..].chars().next().unwrap_or(' ');
                // Only the grammar's whitespace: a no-break space or a vertical tab starts a
                // symbol, and skipping it would drop it from the formatted text.
                if is_space(c) {
                    i += c.len_utf8();
                    continue;
                }
                let end = bytes[i..].iter().position(|&b| is_delimiter(b)).map_or(bytes.len(), |p| i + p);
                (word_kind(&text[i..end]), end)
            }
        };
        out.push(Token { kind, span: Span::new(i, end) });
        i = end;
    }
    out
}

/// A variable, a number or a symbol, as the reader tells the grammar's atoms apart.
fn word_kind(word: &str) -> TokenKind {
    if word.starts_with('?') {
        TokenKind::Variable
    } else if number_shape(word).is_some() {
        TokenKind::Number
    } else {
        TokenKind::Symbol
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<(TokenKind, &str)> {
        tokens(text).into_iter().map(|t| (t.kind, &text[t.span.start as usize..t.span.end as usize])).collect()
    }

    #[test]
    fn comments_strings_and_words_are_told_apart() {
        use TokenKind::*;
        let text = "(a ?x ?_y 1 -2.5e3 1a \"s (t)\" ; c (d\n #| x #| y |# |# b)";
        assert_eq!(
            kinds(text),
            [
                (Open, "("),
                (Symbol, "a"),
                (Variable, "?x"),
                (Variable, "?_y"),
                (Number, "1"),
                (Number, "-2.5e3"),
                (Symbol, "1a"),
                (String, "\"s (t)\""),
                (LineComment, "; c (d"),
                (BlockComment, "#| x #| y |# |#"),
                (Symbol, "b"),
                (Close, ")"),
            ]
        );
    }

    #[test]
    fn unterminated_strings_and_comments_run_to_the_end() {
        assert_eq!(kinds("(a \"b c")[2], (TokenKind::String, "\"b c"));
        assert_eq!(kinds("a #| b #| |#")[1], (TokenKind::BlockComment, "#| b #| |#"));
        assert_eq!(kinds("a#|b"), [(TokenKind::Symbol, "a#|b")]);
    }

    #[test]
    fn only_the_grammars_whitespace_separates_tokens() {
        let text = "\u{feff}(\u{a0}x \u{0b}y\u{2003}z)";
        assert_eq!(
            kinds(text),
            [
                (TokenKind::Open, "("),
                (TokenKind::Symbol, "\u{a0}x"),
                (TokenKind::Symbol, "\u{0b}y\u{2003}z"),
                (TokenKind::Close, ")")
            ]
        );
    }
}
