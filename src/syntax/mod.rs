//! The syntax stage: text → s-expressions (as `grammar/htn.pest` reads them) → AST with spans. HDDL files are read into
//! the same AST by a reader of their own (`hddl`).
//!
//! This module knows nothing about hooks, tasks or backends; it only reads forms. It reports
//! every error it can and always returns what it understood.

pub mod ast;
mod error;
pub mod format;
mod forms;
#[cfg(test)]
mod grammar;
mod hddl;
mod scan;
mod sexp;
pub mod tokens;

pub use crate::source::canonical;
pub use error::SyntaxError;
pub use sexp::{Arena, Sexp, SexpKind};

use crate::source::{Language, Source};

/// The result of parsing one source: the forms understood and every syntax error.
#[derive(Clone, Debug)]
pub struct Parsed {
    /// Domains and problems that could be read.
    pub file: ast::File,
    /// Every syntax error, in source order.
    pub errors: Vec<SyntaxError>,
}

/// Parses a source into its AST with the reader of its language (`.htn` and SHOP2 forms, or
/// HDDL).
pub fn parse(source: &Source) -> Parsed {
    let mut errors = Vec::new();
    let arena = Arena::default();
    let sexps = sexp::parse_sexps(&source.text, &arena, &mut errors);
    let file = match source.language() {
        Language::Hddl => hddl::read_file(&sexps, &source.text, &mut errors),
        language => forms::read_file(&sexps, language, &mut errors),
    };
    errors.sort_by_key(|e| miette::Diagnostic::labels(e).and_then(|mut l| l.next()).map(|l| l.offset()));
    Parsed { file, errors }
}

/// Parses a text into raw s-expressions (for hand-written observation files), in `arena`.
pub fn parse_sexps<'a>(source: &'a Source, arena: &'a Arena) -> (Vec<Sexp<'a>>, Vec<SyntaxError>) {
    let mut errors = Vec::new();
    let sexps = sexp::parse_sexps(&source.text, arena, &mut errors);
    (sexps, errors)
}

/// Reads one s-expression as a task or fact atom (for observation files).
pub fn read_atom(sexp: &Sexp, what: &str, errors: &mut Vec<SyntaxError>) -> Option<ast::Atom> {
    forms::read_atom(sexp, what, errors)
}
