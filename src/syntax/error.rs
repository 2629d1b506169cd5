//! Syntax errors: what the reader could not make sense of.

use miette::Diagnostic;
use thiserror::Error;

use crate::source::Span;

/// One syntax error, with the exact span it concerns.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq)]
pub enum SyntaxError {
    /// A `(` without its `)`.
    #[error("this list is never closed")]
    #[diagnostic(
        code(htnc::syntax::unclosed_list),
        help("add the missing `)`; the file ended while this list was still open")
    )]
    UnclosedList {
        /// The opening parenthesis.
        #[label("opened here")]
        span: Span,
    },
    /// A `)` with no list to close.
    #[error("unexpected `)`")]
    #[diagnostic(code(htnc::syntax::stray_close), help("remove it, or add the `(` it was meant to close"))]
    StrayClose {
        /// The parenthesis.
        #[label("nothing to close here")]
        span: Span,
    },
    /// A `"` without its closing `"`.
    #[error("this string is never closed")]
    #[diagnostic(code(htnc::syntax::unterminated_string), help("add the closing `\"`"))]
    UnterminatedString {
        /// The opening quote.
        #[label("string starts here")]
        span: Span,
    },
    /// `#|` without `|#`.
    #[error("this block comment is never closed")]
    #[diagnostic(code(htnc::syntax::unterminated_comment), help("close it with `|#`"))]
    UnterminatedComment {
        /// The `#|`.
        #[label("comment starts here")]
        span: Span,
    },
    /// `?` with no name.
    #[error("a variable needs a name")]
    #[diagnostic(code(htnc::syntax::empty_variable), help("write it as `?name`"))]
    EmptyVariable {
        /// The `?`.
        #[label("nameless variable")]
        span: Span,
    },
    /// A number that does not fit.
    #[error("this number cannot be represented")]
    #[diagnostic(code(htnc::syntax::bad_number), help("integers must fit in 64 bits and floats must be finite"))]
    BadNumber {
        /// The number.
        #[label("out of range")]
        span: Span,
    },
    /// Nesting beyond the reader's limit.
    #[error("lists and block comments are nested more than {limit} deep")]
    #[diagnostic(code(htnc::syntax::too_deep), help("no HTN form needs this depth; check for a runaway `(` or `#|`"))]
    TooDeep {
        /// The first `(` beyond the limit.
        #[label("too deep here")]
        span: Span,
        /// The limit.
        limit: usize,
    },
    /// A form of the wrong shape.
    #[error("expected {expected}, found {found}")]
    #[diagnostic(code(htnc::syntax::unexpected_form))]
    Unexpected {
        /// What the form should be.
        expected: String,
        /// What it is.
        found: String,
        /// Where.
        #[label("here")]
        span: Span,
        /// How to fix it.
        #[help]
        help: Option<String>,
    },
    /// A construct of the language that htnc does not read.
    #[error("htnc does not read {construct}")]
    #[diagnostic(code(htnc::syntax::unsupported))]
    Unsupported {
        /// What it is.
        construct: String,
        /// Where.
        #[label("not supported")]
        span: Span,
        /// What to do instead.
        #[help]
        help: String,
    },
    /// A name used but never declared (an HDDL variable, subtask id or type).
    #[error("{what} `{name}` is not declared")]
    #[diagnostic(code(htnc::syntax::undeclared))]
    Undeclared {
        /// What kind of name.
        what: &'static str,
        /// The name.
        name: String,
        /// Where it is used.
        #[label("used here")]
        span: Span,
        /// How to declare it.
        #[help]
        help: String,
    },
    /// A name declared twice where it must be unique.
    #[error("{what} `{name}` is declared twice")]
    #[diagnostic(code(htnc::syntax::duplicate), help("names compare case-insensitively; rename one of them"))]
    Duplicate {
        /// What kind of name.
        what: &'static str,
        /// The name.
        name: String,
        /// The second declaration.
        #[label(primary, "declared again here")]
        span: Span,
        /// The first.
        #[label("first declared here")]
        first: Span,
    },
    /// One name written with different capitalisations.
    #[error("`{name}` is also written `{first_spelling}`; htnc reads both as one name")]
    #[diagnostic(
        code(htnc::syntax::case_clash),
        severity(Warning),
        help(
            "htnc compares names case-insensitively; plans in the IPC format use the first spelling, `{first_spelling}`"
        )
    )]
    CaseClash {
        /// This spelling.
        name: String,
        /// The spelling seen first.
        first_spelling: String,
        /// This occurrence.
        #[label(primary, "spelled differently here")]
        span: Span,
        /// The first occurrence.
        #[label("first spelled here")]
        first: Span,
    },
}
