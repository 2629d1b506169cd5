//! Hover, go to definition, find references and the document outline.

use lsp_types::{
    DocumentSymbol, DocumentSymbolResponse, GotoDefinitionParams, GotoDefinitionResponse, Hover, HoverContents,
    HoverParams, Location, MarkupContent, MarkupKind, ReferenceParams, SymbolKind, TextDocumentPositionParams, Uri,
};

use super::index::{NameKind, Occurrence, Outline, Role};
use super::workspace::{File, Workspace};
use crate::source::Span;
use crate::syntax::ast::{Item, Network};

/// The file and the name under the cursor.
pub(super) fn at<'w>(ws: &'w Workspace, p: &TextDocumentPositionParams) -> Option<(&'w File, &'w Occurrence)> {
    let file = ws.file(&p.text_document.uri)?;
    let occurrence = file.index.at(file.offset(p.position))?;
    Some((file, occurrence))
}

/// Every occurrence of the same name: a task or predicate across the group, a variable in its
/// clause.
pub(super) fn same<'w>(ws: &'w Workspace, file: &'w File, o: &Occurrence) -> Vec<(&'w File, &'w Occurrence)> {
    let files = if o.kind == NameKind::Variable { vec![file] } else { ws.group(file) };
    let mut out = Vec::new();
    for f in files {
        for x in &f.index.occurrences {
            if x.kind == o.kind && x.name == o.name && x.scope == o.scope {
                out.push((f, x));
            }
        }
    }
    out
}

fn location(file: &File, span: Span) -> Location {
    Location { uri: file.uri.clone(), range: file.range(span) }
}

/// Where the name under the cursor is defined: a task's operator or methods, a predicate's
/// axioms and add effects, a variable's first occurrence in its clause.
pub(super) fn definition(ws: &Workspace, p: &GotoDefinitionParams) -> Option<GotoDefinitionResponse> {
    let (file, o) = at(ws, &p.text_document_position_params)?;
    let defs: Vec<Location> = same(ws, file, o)
        .into_iter()
        .filter(|(_, x)| x.role == Role::Definition)
        .map(|(f, x)| location(f, x.span))
        .collect();
    (!defs.is_empty()).then_some(GotoDefinitionResponse::Array(defs))
}

/// Every occurrence of the name under the cursor (definitions only when asked for).
pub(super) fn references(ws: &Workspace, p: &ReferenceParams) -> Option<Vec<Location>> {
    let (file, o) = at(ws, &p.text_document_position)?;
    let with_definitions = p.context.include_declaration;
    let refs = same(ws, file, o)
        .into_iter()
        .filter(|(_, x)| with_definitions || x.role == Role::Reference)
        .map(|(f, x)| location(f, x.span))
        .collect();
    Some(refs)
}

/// Markdown about the name under the cursor.
pub(super) fn hover(ws: &Workspace, p: &HoverParams) -> Option<Hover> {
    let (file, o) = at(ws, &p.text_document_position_params)?;
    let text = match o.kind {
        NameKind::Task => task_hover(ws, file, &o.name),
        NameKind::Predicate => predicate_hover(ws, file, &o.name),
        NameKind::Hook => hook_hover(ws, &o.name),
        NameKind::Variable => {
            let clause = o.scope.map(|s| one_line(file.text(s))).unwrap_or_default();
            format!("variable `?{}` of\n```htn\n{}\n```", o.name, shorten(&clause, 100))
        }
    };
    Some(Hover {
        contents: HoverContents::Markup(MarkupContent { kind: MarkupKind::Markdown, value: text }),
        range: Some(file.range(o.span)),
    })
}

fn task_hover(ws: &Workspace, file: &File, name: &str) -> String {
    let mut signature = None;
    let mut lines = Vec::new();
    let mut docs = Vec::new();
    for f in ws.group(file) {
        for item in f.ast.domains.iter().flat_map(|d| &d.items) {
            match item {
                Item::Operator(op) if op.head.name.text == name => {
                    signature.get_or_insert_with(|| one_line(f.text(op.head.span)));
                    docs.extend(doc_comment(f, op.span));
                    let list = |atoms: &[crate::syntax::ast::Atom]| {
                        atoms.iter().map(|a| one_line(f.text(a.span))).collect::<Vec<_>>().join(" ")
                    };
                    lines.push(format!("- operator; precondition `{}`", shorten(&one_line(f.text(op.pre.span())), 80)));
                    lines.push(format!("- deletes `({})`, adds `({})`", list(&op.delete), list(&op.add)));
                }
                Item::Method(m) if m.head.name.text == name => {
                    signature.get_or_insert_with(|| one_line(f.text(m.head.span)));
                    docs.extend(doc_comment(f, m.span));
                    for (i, b) in m.branches.iter().enumerate() {
                        let label =
                            b.label.as_ref().map_or_else(|| format!("branch {}", i + 1), |l| l.text.to_string());
                        let pre = shorten(&one_line(f.text(b.pre.span())), 80);
                        lines.push(format!("- `{label}`: `{pre}` → {}", subtask_names(&b.subtasks)));
                    }
                }
                _ => {}
            }
        }
    }
    let signature = signature.unwrap_or_else(|| format!("({name} …)"));
    let mut out = format!("```htn\n{signature}\n```\n");
    if lines.is_empty() {
        out.push_str("\nno operator or method defines this task\n");
    }
    push_docs(&mut out, &docs);
    out.push('\n');
    out.push_str(&lines.join("\n"));
    out
}

fn subtask_names(n: &Network) -> String {
    let mut names = Vec::new();
    fn walk(n: &Network, out: &mut Vec<String>) {
        match n {
            Network::Task(a) => out.push(format!("`{}`", a.name.text)),
            Network::Ordered(items, _) | Network::Unordered(items, _) => items.iter().for_each(|i| walk(i, out)),
            Network::Partial { tasks, .. } => out.extend(tasks.iter().map(|a| format!("`{}`", a.name.text))),
        }
    }
    walk(n, &mut names);
    if names.is_empty() { "nothing".to_string() } else { names.join(", ") }
}

fn predicate_hover(ws: &Workspace, file: &File, name: &str) -> String {
    let mut lines = Vec::new();
    let mut docs = Vec::new();
    let mut arity = None;
    for f in ws.group(file) {
        for item in f.ast.domains.iter().flat_map(|d| &d.items) {
            match item {
                Item::Axiom(ax) if ax.head.name.text == name => {
                    arity.get_or_insert(ax.head.args.len());
                    docs.extend(doc_comment(f, ax.span));
                    lines.push(format!("- proved by the axiom `{}`", one_line(f.text(ax.head.span))));
                }
                Item::Operator(op) => {
                    for a in op.add.iter().filter(|a| a.name.text == name) {
                        arity.get_or_insert(a.args.len());
                        lines.push(format!("- added by `{}`: `{}`", op.head.name.text, one_line(f.text(a.span))));
                    }
                }
                _ => {}
            }
        }
    }
    let arity = arity.map_or_else(String::new, |n| format!("/{n}"));
    let mut out = format!("predicate `{name}`{arity}\n");
    push_docs(&mut out, &docs);
    if lines.is_empty() {
        lines.push("- no axiom or effect produces it: it holds only where an initial state says so".to_string());
    }
    out.push('\n');
    out.push_str(&lines.join("\n"));
    out
}

fn hook_hover(ws: &Workspace, name: &str) -> String {
    match ws.hooks.iter().find(|h| *h.name.as_str() == *name) {
        Some(h) => {
            let kind = format!("{:?}", h.kind()).to_lowercase();
            format!("{kind} hook `{name}`, {} argument(s)\n\n{}", h.arity, h.doc)
        }
        None => format!("hook `{name}` (not registered)"),
    }
}

fn push_docs(out: &mut String, docs: &[String]) {
    if !docs.is_empty() {
        out.push('\n');
        out.push_str(&docs.join("\n"));
        out.push('\n');
    }
}

/// The `;;` comment lines directly above a definition, without their semicolons.
fn doc_comment(file: &File, span: Span) -> Vec<String> {
    let before = &file.source.text[..span.start as usize];
    let mut lines: Vec<&str> = before.lines().collect();
    // The definition's own line, up to the definition.
    if !before.ends_with('\n') {
        lines.pop();
    }
    let mut docs: Vec<String> = Vec::new();
    for line in lines.iter().rev() {
        let t = line.trim();
        if !t.starts_with(";;") {
            break;
        }
        docs.push(t.trim_start_matches(';').trim().to_string());
    }
    docs.reverse();
    docs
}

/// A form's text on one line.
fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn shorten(text: &str, width: usize) -> String {
    if text.chars().count() <= width {
        return text.to_string();
    }
    let cut: String = text.chars().take(width).collect();
    format!("{cut}…")
}

/// The file's domains (with their operators, methods and axioms) and problems.
pub(super) fn document_symbols(ws: &Workspace, uri: &Uri) -> Option<DocumentSymbolResponse> {
    let file = ws.file(uri)?;
    let symbols = file.index.outline.iter().map(|o| symbol(file, o)).collect();
    Some(DocumentSymbolResponse::Nested(symbols))
}

#[allow(deprecated)]
fn symbol(file: &File, o: &Outline) -> DocumentSymbol {
    let kind = match o.what {
        "domain" => SymbolKind::MODULE,
        "problem" => SymbolKind::OBJECT,
        "operator" => SymbolKind::FUNCTION,
        "method" => SymbolKind::METHOD,
        "axiom" => SymbolKind::PROPERTY,
        _ => SymbolKind::ENUM_MEMBER,
    };
    let children: Vec<DocumentSymbol> = o.children.iter().map(|c| symbol(file, c)).collect();
    DocumentSymbol {
        name: o.name.clone(),
        detail: Some(o.what.to_string()),
        kind,
        tags: None,
        deprecated: None,
        range: file.range(o.span),
        selection_range: file.range(o.name_span),
        children: (!children.is_empty()).then_some(children),
    }
}
