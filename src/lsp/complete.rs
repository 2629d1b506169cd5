//! Completion: task names where a subtask goes, predicates and hooks in conditions,
//! predicates in effects and facts, variables of the clause, keywords.
//!
//! The context is read from the text before the cursor: parsed alone, its lists still open
//! at the cursor are the path from the top-level form to the cursor's list.

use lsp_types::{
    CompletionItem, CompletionItemKind, CompletionParams, CompletionResponse, CompletionTextEdit, TextEdit,
};

use super::index::NameKind;
use super::workspace::{File, Workspace};
use crate::source::{Source, Span};
use crate::syntax::{Arena, Sexp, SexpKind, parse_sexps};

/// What may be written at the cursor.
#[derive(Debug, PartialEq, Eq)]
enum Context {
    /// A top-level form.
    Form,
    /// A domain item's keyword.
    Item,
    /// The head of a literal: predicates, hooks, condition keywords.
    Literal,
    /// The head of an effect or a fact.
    Effect,
    /// The head of a subtask.
    Subtask,
    /// An argument: variables (and nothing else worth offering).
    Argument,
}

const CONDITION_KEYWORDS: &[&str] = &["and", "or", "not", "imply", "forall", "equal", "=", "assign", "bound", "call"];

/// The completions at the cursor.
pub(super) fn completion(ws: &Workspace, p: &CompletionParams) -> Option<CompletionResponse> {
    let file = ws.file(&p.text_document_position.text_document.uri)?;
    let offset = file.offset(p.text_document_position.position) as usize;
    let text = &file.source.text[..offset];
    let word_start = text.rfind(|c: char| c.is_whitespace() || "()\";".contains(c)).map_or(0, |i| i + 1);
    let word = &text[word_start..];
    let replace = file.range(Span::new(word_start, offset));
    let item = |label: String, kind: CompletionItemKind, detail: &str| CompletionItem {
        label: label.clone(),
        kind: Some(kind),
        detail: Some(detail.to_string()),
        text_edit: Some(CompletionTextEdit::Edit(TextEdit { range: replace, new_text: label })),
        ..CompletionItem::default()
    };
    let mut items = Vec::new();
    if word.starts_with('?') {
        for name in variables(file, offset as u32) {
            items.push(item(format!("?{name}"), CompletionItemKind::VARIABLE, "variable"));
        }
        return Some(CompletionResponse::Array(items));
    }
    let keywords = |list: &[&str], items: &mut Vec<CompletionItem>| {
        items.extend(list.iter().map(|k| item(k.to_string(), CompletionItemKind::KEYWORD, "keyword")));
    };
    match context(text, word) {
        Context::Form => keywords(&["defdomain", "defproblem"], &mut items),
        Context::Item => keywords(&[":operator", ":method", ":-"], &mut items),
        Context::Literal => {
            for name in defined(ws, file, NameKind::Predicate) {
                items.push(item(name, CompletionItemKind::FIELD, "predicate"));
            }
            for h in ws.hooks.iter() {
                items.push(item(h.name.as_str().to_string(), CompletionItemKind::FUNCTION, h.doc));
            }
            keywords(CONDITION_KEYWORDS, &mut items);
        }
        Context::Effect => {
            for name in defined(ws, file, NameKind::Predicate) {
                items.push(item(name, CompletionItemKind::FIELD, "predicate"));
            }
        }
        Context::Subtask => {
            for name in defined(ws, file, NameKind::Task) {
                let detail = if name.starts_with('!') { "primitive task" } else { "compound task" };
                items.push(item(name, CompletionItemKind::METHOD, detail));
            }
            keywords(&[":ordered", ":unordered"], &mut items);
        }
        Context::Argument => {
            for name in variables(file, offset as u32) {
                items.push(item(format!("?{name}"), CompletionItemKind::VARIABLE, "variable"));
            }
        }
    }
    Some(CompletionResponse::Array(items))
}

/// The names of a kind in the file's group, sorted, each once.
fn defined(ws: &Workspace, file: &File, kind: NameKind) -> Vec<String> {
    let mut names: Vec<String> = ws
        .group(file)
        .iter()
        .flat_map(|f| f.index.occurrences.iter())
        .filter(|o| o.kind == kind)
        .map(|o| o.name.clone())
        .collect();
    names.sort();
    names.dedup();
    names
}

/// The variables of the clause around the offset.
fn variables(file: &File, offset: u32) -> Vec<String> {
    let mut names: Vec<String> = file
        .index
        .occurrences
        .iter()
        .filter(|o| o.kind == NameKind::Variable && o.scope.is_some_and(|s| s.start <= offset && offset <= s.end))
        .map(|o| o.name.clone())
        .collect();
    names.sort();
    names.dedup();
    names
}

/// The context of the cursor at the end of `text`, where `word` is being typed.
fn context(text: &str, word: &str) -> Context {
    let (source, arena) = (Source::new("completion.htn", text), Arena::default());
    let (sexps, _) = parse_sexps(&source, &arena);
    // The lists still open at the cursor, outermost first.
    let mut path: Vec<&[Sexp]> = Vec::new();
    let mut level: &[Sexp] = &sexps;
    while let Some(last) = level.last() {
        let SexpKind::List(items) = last.kind else { break };
        if text[..last.span.end as usize].ends_with(')') {
            break;
        }
        path.push(items);
        level = items;
    }
    // The index of the cursor's element in each open list.
    let index = |items: &[Sexp], depth: usize| {
        let last = if depth + 1 < path.len() { 1 } else { usize::from(!word.is_empty()) };
        items.len().saturating_sub(last)
    };
    let head = |items: &[Sexp]| items.first().and_then(Sexp::as_symbol).map(str::to_string);
    let Some(top) = path.first() else { return Context::Form };
    let innermost_head = path.last().is_some_and(|items| index(items, path.len() - 1) == 0);
    match head(top).as_deref() {
        Some("defdomain") if path.len() >= 3 => {
            let form = path[2];
            if path.len() == 3 && innermost_head {
                return Context::Item;
            }
            let k = index(form, 2);
            let role = match head(form).as_deref() {
                Some(":operator") => match k {
                    2 => Context::Literal,
                    3 | 4 => Context::Effect,
                    _ => Context::Argument,
                },
                Some(":method") if k >= 2 => method_part(form, k),
                Some(":-") if k >= 2 => Context::Literal,
                _ => Context::Argument,
            };
            nested(role, path.len() - 3, innermost_head)
        }
        Some("defproblem") if path.len() >= 2 => {
            let role = match index(top, 0) {
                3 => Context::Effect,
                4 => Context::Subtask,
                _ => Context::Argument,
            };
            nested(role, path.len() - 1, innermost_head)
        }
        _ if path.len() == 1 && innermost_head => Context::Form,
        _ => Context::Argument,
    }
}

/// Whether element `k` of a method form is a precondition or subtasks: after the head,
/// branches are `[LABEL] PRECONDITION SUBTASKS`.
fn method_part(form: &[Sexp], k: usize) -> Context {
    let mut i = 2;
    while i < form.len().max(k + 1) {
        let labelled = form.get(i).is_some_and(|s| matches!(s.kind, SexpKind::Symbol(x) if x != "nil"));
        let pre = i + usize::from(labelled);
        if k < pre {
            return Context::Argument;
        }
        if k == pre {
            return Context::Literal;
        }
        if k == pre + 1 {
            return Context::Subtask;
        }
        i = pre + 2;
    }
    Context::Argument
}

/// The context `depth` lists inside a part with this role: heads of literals or subtasks at
/// any depth of a condition or network, arguments elsewhere.
fn nested(role: Context, depth: usize, at_head: bool) -> Context {
    match role {
        Context::Literal | Context::Subtask if depth >= 1 && at_head => role,
        Context::Effect if depth >= 2 && at_head => role,
        Context::Literal | Context::Subtask | Context::Effect => Context::Argument,
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_context_follows_the_open_lists() {
        let domain = "(defdomain d ((:method (m ?x) lab ((";
        assert_eq!(context(domain, ""), Context::Literal);
        assert_eq!(context("(defdomain d ((:method (m ?x) lab ((p ?x)) ((mo", "mo"), Context::Subtask);
        assert_eq!(context("(defdomain d ((:operator (!a) () () ((", ""), Context::Effect);
        assert_eq!(context("(defdomain d ((:operator (!a) ((not (", ""), Context::Literal);
        assert_eq!(context("(defdomain d ((", ""), Context::Item);
        assert_eq!(context("(defproblem p d ((on a b)) ((", ""), Context::Subtask);
        assert_eq!(context("(defproblem p d ((", ""), Context::Effect);
        assert_eq!(context("(", ""), Context::Form);
        assert_eq!(context("(defdomain d ((:method (m ?x) ((p ?x)) ((a b", "b"), Context::Argument);
        // A word the reader does not take as an element (an unterminated string) is no trouble.
        assert_eq!(context("(defdomain d ((:method (m ?x) ((\"ab", "ab"), Context::Literal);
    }
}
