//! Requests that change text: rename, the "did you mean" quick fixes, formatting.

use std::collections::HashMap;

use lsp_types::{
    CodeAction, CodeActionKind, CodeActionOrCommand, CodeActionParams, PrepareRenameResponse, RenameParams,
    TextDocumentPositionParams, TextEdit, Uri, WorkspaceEdit,
};

use super::Failure;
use super::index::NameKind;
use super::navigate::{at, same};
use super::workspace::Workspace;
use crate::source::{Span, canonical};
use crate::syntax::format::{Unformattable, format_source};
use crate::syntax::tokens::{TokenKind, tokens};

/// The range of the task, predicate or variable under the cursor, if it can be renamed.
pub(super) fn prepare_rename(ws: &Workspace, p: &TextDocumentPositionParams) -> Result<PrepareRenameResponse, Failure> {
    let (file, o) = at(ws, p).ok_or_else(|| Failure::refused("no task, predicate or variable here"))?;
    if o.kind == NameKind::Hook {
        return Err(Failure::refused(format!(
            "`{}` is a hook: hooks are registered in Rust, not renamed here",
            o.name
        )));
    }
    Ok(PrepareRenameResponse::Range(file.range(o.span)))
}

/// Renames every occurrence, refusing a name that would collide or change what the name is.
// `WorkspaceEdit::changes` is keyed by `Uri`, whose parsing cache is a `Cell`; its hash is
// the text's.
#[allow(clippy::mutable_key_type)]
pub(super) fn rename(ws: &Workspace, p: &RenameParams) -> Result<WorkspaceEdit, Failure> {
    let (file, o) =
        at(ws, &p.text_document_position).ok_or_else(|| Failure::refused("no task, predicate or variable here"))?;
    prepare_rename(ws, &p.text_document_position)?;
    let wanted = canonical(p.new_name.trim());
    let bare = if o.kind == NameKind::Variable { wanted.strip_prefix('?').unwrap_or(&wanted) } else { &wanted };
    if bare.is_empty() || bare.contains(|c: char| c.is_whitespace() || "()\";|".contains(c)) || bare.starts_with('?') {
        return Err(Failure::refused(format!("`{}` is not a name htnc reads as one symbol", p.new_name)));
    }
    if o.kind == NameKind::Task && o.name.starts_with('!') != bare.starts_with('!') {
        return Err(Failure::refused("a primitive task's name starts with `!` and a compound task's does not"));
    }
    if bare == o.name {
        return Ok(WorkspaceEdit::default());
    }
    let probe = super::index::Occurrence { name: bare.to_string(), ..o.clone() };
    if let Some((f, x)) = same(ws, file, &probe).into_iter().next() {
        let what = match o.kind {
            NameKind::Task => "task",
            NameKind::Predicate => "predicate",
            _ => "variable in this clause",
        };
        let (line, col) = f.source.line_col(x.span.start);
        return Err(Failure::refused(format!("there is already a {what} `{bare}` ({}:{line}:{col})", f.source.name)));
    }
    if o.kind == NameKind::Predicate && ws.hooks.iter().any(|h| *h.name.as_str() == *bare) {
        return Err(Failure::refused(format!("`{bare}` is a hook; a predicate of that name would be shadowed by it")));
    }
    let written = if o.kind == NameKind::Variable { format!("?{bare}") } else { p.new_name.trim().to_string() };
    let mut changes: HashMap<Uri, Vec<TextEdit>> = HashMap::new();
    for (f, x) in same(ws, file, o) {
        changes.entry(f.uri.clone()).or_default().push(TextEdit { range: f.range(x.span), new_text: written.clone() });
    }
    Ok(WorkspaceEdit { changes: Some(changes), ..WorkspaceEdit::default() })
}

/// A quick fix for every diagnostic in the range whose help suggests a name.
// `WorkspaceEdit::changes` is keyed by `Uri`, whose parsing cache is a `Cell`; its hash is
// the text's.
#[allow(clippy::mutable_key_type)]
pub(super) fn code_actions(ws: &Workspace, p: &CodeActionParams) -> Option<Vec<CodeActionOrCommand>> {
    let file = ws.file(&p.text_document.uri)?;
    let mut actions = Vec::new();
    for d in file.diagnostics.iter().filter(|d| overlaps(d.range, p.range)) {
        let Some(suggestion) = suggested(&d.message) else { continue };
        let start = file.offset(d.range.start);
        let end = file.offset(d.range.end);
        let Some(name) = name_within(&file.source.text, Span::new(start as usize, end as usize)) else { continue };
        let edit = TextEdit { range: file.range(name), new_text: suggestion.to_string() };
        actions.push(CodeActionOrCommand::CodeAction(CodeAction {
            title: format!("replace `{}` with `{suggestion}`", file.text(name)),
            kind: Some(CodeActionKind::QUICKFIX),
            diagnostics: Some(vec![d.clone()]),
            edit: Some(WorkspaceEdit {
                changes: Some(HashMap::from([(file.uri.clone(), vec![edit])])),
                ..WorkspaceEdit::default()
            }),
            is_preferred: Some(true),
            ..CodeAction::default()
        }));
    }
    Some(actions)
}

fn overlaps(a: lsp_types::Range, b: lsp_types::Range) -> bool {
    a.start <= b.end && b.start <= a.end
}

/// The name in a "did you mean `NAME`?" help line.
fn suggested(message: &str) -> Option<&str> {
    let rest = &message[message.find("did you mean `")? + "did you mean `".len()..];
    rest.split_once('`').map(|(name, _)| name)
}

/// The name a diagnostic's span points at: the span itself if it is one symbol, else the
/// first symbol of the list it covers (the head of an atom).
fn name_within(text: &str, span: Span) -> Option<Span> {
    let all = tokens(&text[..span.end as usize]);
    let inside: Vec<_> = all.iter().filter(|t| t.span.start >= span.start).collect();
    match inside.as_slice() {
        [one] if one.kind == TokenKind::Symbol => Some(one.span),
        [open, name, ..] if open.kind == TokenKind::Open && name.kind == TokenKind::Symbol => Some(name.span),
        _ => None,
    }
}

/// The whole document laid out by `htnc fmt`.
pub(super) fn format(ws: &Workspace, uri: &Uri) -> Result<Option<Vec<TextEdit>>, Failure> {
    let Some(file) = ws.file(uri) else { return Ok(None) };
    match format_source(&file.source) {
        Ok(text) if *text == *file.source.text => Ok(Some(Vec::new())),
        Ok(text) => {
            let whole = file.range(Span::new(0, file.source.text.len()));
            Ok(Some(vec![TextEdit { range: whole, new_text: text }]))
        }
        Err(Unformattable::Syntax(errors)) => {
            Err(Failure::refused(format!("not formatted: {} syntax error(s) to fix first", errors.len())))
        }
        Err(Unformattable::Language(l)) => {
            Err(Failure::refused(format!("not formatted: {} files are left as they are", l.name())))
        }
    }
}
