//! Semantic tokens from the real reader's tokens and the name index, in the TextMate
//! grammar's vocabulary: comments, strings, numbers, definition and network keywords, logical
//! operators, variables (ignorable `?_x` marked), tasks (primitive ones marked), predicates
//! and hooks.

use lsp_types::{SemanticToken, SemanticTokens, SemanticTokensLegend, SemanticTokensResult, Uri};

use super::index::{NameKind, Role};
use super::workspace::{File, Workspace};
use crate::syntax::tokens::{TokenKind, tokens};

const TYPES: &[&str] =
    &["comment", "string", "number", "keyword", "operator", "parameter", "function", "property", "macro"];
const MODIFIERS: &[&str] = &["declaration", "primitive", "ignored"];

/// The words the reader gives a meaning of its own (`tests/editors.rs` checks this list
/// against the reader), with the logical ones apart.
pub(crate) const KEYWORDS: &[&str] =
    &["defdomain", "defproblem", ":operator", ":method", ":-", ":ordered", ":unordered", "nil", "eval", "call"];
pub(crate) const LOGICAL: &[&str] = &["and", "or", "not", "imply", "forall", "equal", "=", "assign", "bound"];

/// The legend announced at initialisation.
pub(super) fn legend() -> SemanticTokensLegend {
    SemanticTokensLegend {
        token_types: TYPES.iter().map(|t| (*t).into()).collect(),
        token_modifiers: MODIFIERS.iter().map(|m| (*m).into()).collect(),
    }
}

fn type_index(name: &str) -> u32 {
    TYPES.iter().position(|t| *t == name).unwrap_or(0) as u32
}

/// Every classified token of the document.
pub(super) fn full(ws: &Workspace, uri: &Uri) -> Option<SemanticTokensResult> {
    let file = ws.file(uri)?;
    let mut data = Vec::new();
    let mut previous = lsp_types::Position { line: 0, character: 0 };
    for token in tokens(&file.source.text) {
        let Some((kind, modifiers)) = classify(file, token.kind, token.span) else { continue };
        // A token over several lines (a block comment, a string) is sent line by line.
        let text = file.text(token.span);
        let mut start = token.span.start;
        for piece in text.split_inclusive('\n') {
            let length = piece.trim_end_matches(['\n', '\r']).encode_utf16().count() as u32;
            let at = file.lines.position(&file.source.text, start);
            if length > 0 {
                let delta_line = at.line - previous.line;
                let delta_start = if delta_line == 0 { at.character - previous.character } else { at.character };
                data.push(SemanticToken {
                    delta_line,
                    delta_start,
                    length,
                    token_type: kind,
                    token_modifiers_bitset: modifiers,
                });
                previous = at;
            }
            start += piece.len() as u32;
        }
    }
    Some(SemanticTokensResult::Tokens(SemanticTokens { result_id: None, data }))
}

fn classify(file: &File, kind: TokenKind, span: crate::source::Span) -> Option<(u32, u32)> {
    let bit = |m: &str| 1u32 << MODIFIERS.iter().position(|x| *x == m).unwrap_or(0);
    let plain = |name: &str| Some((type_index(name), 0));
    match kind {
        TokenKind::Open | TokenKind::Close => None,
        TokenKind::LineComment | TokenKind::BlockComment => plain("comment"),
        TokenKind::String => plain("string"),
        TokenKind::Number => plain("number"),
        TokenKind::Variable => {
            let ignored = file.text(span).starts_with("?_");
            Some((type_index("parameter"), if ignored { bit("ignored") } else { 0 }))
        }
        TokenKind::Symbol => {
            let word = file.text(span).to_lowercase();
            if KEYWORDS.contains(&word.as_str()) {
                return plain("keyword");
            }
            if LOGICAL.contains(&word.as_str()) {
                return plain("operator");
            }
            let occurrences = &file.index.occurrences;
            let o = occurrences
                .get(occurrences.partition_point(|o| o.span.start < span.start))
                .filter(|o| o.span == span)?;
            let declaration = if o.role == Role::Definition { bit("declaration") } else { 0 };
            Some(match o.kind {
                NameKind::Task if o.name.starts_with('!') => (type_index("function"), declaration | bit("primitive")),
                NameKind::Task => (type_index("function"), declaration),
                NameKind::Predicate => (type_index("property"), declaration),
                NameKind::Hook => (type_index("macro"), 0),
                NameKind::Variable => (type_index("parameter"), declaration),
            })
        }
    }
}
