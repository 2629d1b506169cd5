//! The files the server knows (the workspace's `.htn` files, with the open ones' unsaved
//! text) and their analysis: each domain checked together with the problem files that use it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use lsp_types::{
    Diagnostic, DiagnosticRelatedInformation, DiagnosticSeverity, Location, NumberOrString,
    TextDocumentContentChangeEvent, Uri,
};

use super::index::FileIndex;
use super::position::LineIndex;
use crate::diagnostics::primary_first;
use crate::hooks::Hooks;
use crate::source::{Language, Source, Span};
use crate::syntax::ast;

/// One file as the server sees it.
pub struct File {
    /// Its URI, as the client spells it.
    pub uri: Uri,
    /// The text (the editor's, when open).
    pub source: Source,
    /// Line starts, for positions.
    pub lines: LineIndex,
    /// What it reads as.
    pub ast: ast::File,
    /// Its names.
    pub index: FileIndex,
    /// The editor's version of it, while open.
    pub version: Option<i32>,
    /// Its diagnostics from the last check of its group.
    pub diagnostics: Vec<Diagnostic>,
}

impl File {
    /// The LSP range of a span of this file.
    pub fn range(&self, span: Span) -> lsp_types::Range {
        self.lines.range(&self.source.text, span)
    }

    /// The byte offset of an LSP position in this file.
    pub fn offset(&self, position: lsp_types::Position) -> u32 {
        self.lines.offset(&self.source.text, position)
    }

    /// The text of a span.
    pub fn text(&self, span: Span) -> &str {
        self.source.slice(span)
    }
}

/// Every known file, by URI.
pub struct Workspace {
    /// The hooks domains may call.
    pub hooks: Hooks,
    files: BTreeMap<String, File>,
}

impl Workspace {
    /// The `.htn` files under the given folders (build output and hidden folders skipped).
    pub fn new(roots: &[PathBuf], hooks: Hooks) -> Workspace {
        let mut ws = Workspace { hooks, files: BTreeMap::new() };
        let mut found = Vec::new();
        for root in roots {
            collect(root, &mut found, 0);
        }
        for path in found {
            if let (Ok(text), Some(uri)) = (std::fs::read_to_string(&path), path_uri(&path)) {
                ws.put(uri, text, None);
            }
        }
        ws.check_all();
        ws
    }

    /// A file by URI.
    pub fn file(&self, uri: &Uri) -> Option<&File> {
        self.files.get(uri.as_str())
    }

    /// Every file.
    pub fn files(&self) -> impl Iterator<Item = &File> {
        self.files.values()
    }

    /// Sets a file's text (opened or edited in the editor, with its version, or read from
    /// disk) and checks its group again; the URIs whose diagnostics may have changed.
    pub fn set(&mut self, uri: Uri, text: String, version: Option<i32>) -> Vec<Uri> {
        let key = uri.as_str().to_string();
        let before = self.group_of(&key);
        self.put(uri, text, version);
        let mut group = self.group_of(&key);
        for k in before {
            if !group.contains(&k) {
                group.push(k);
            }
        }
        self.check(&group);
        group.iter().filter_map(|k| self.files.get(k)).map(|f| f.uri.clone()).collect()
    }

    /// The editor closed a file: it is read from disk again, or forgotten if it is not there.
    pub fn close(&mut self, uri: &Uri) -> Vec<Uri> {
        let on_disk = uri_path(uri).and_then(|p| std::fs::read_to_string(p).ok());
        match on_disk {
            Some(text) => self.set(uri.clone(), text, None),
            None => {
                let group = self.group_of(uri.as_str());
                self.files.remove(uri.as_str());
                self.check(&group);
                let mut changed: Vec<Uri> =
                    group.iter().filter_map(|k| self.files.get(k)).map(|f| f.uri.clone()).collect();
                changed.push(uri.clone());
                changed
            }
        }
    }

    /// A file changed, appeared or went away on disk (the client watches the workspace): an
    /// open document keeps the editor's text, another is read again or forgotten.
    pub fn on_disk(&mut self, uri: Uri) -> Vec<Uri> {
        if self.file(&uri).is_some_and(|f| f.version.is_some()) || !uri.as_str().ends_with(".htn") {
            return Vec::new();
        }
        self.close(&uri)
    }

    /// Applies an editor's changes (whole texts, or ranges replaced in order).
    pub fn change(&mut self, uri: Uri, version: i32, changes: &[TextDocumentContentChangeEvent]) -> Vec<Uri> {
        let mut text = self.file(&uri).map(|f| f.source.text.to_string()).unwrap_or_default();
        for change in changes {
            match change.range {
                Some(range) => {
                    let lines = LineIndex::new(&text);
                    let start = lines.offset(&text, range.start) as usize;
                    let end = (lines.offset(&text, range.end) as usize).max(start);
                    text.replace_range(start..end, &change.text);
                }
                None => text = change.text.clone(),
            }
        }
        self.set(uri, text, Some(version))
    }

    fn put(&mut self, uri: Uri, text: String, version: Option<i32>) {
        let name = uri_path(&uri).map_or_else(|| uri.as_str().to_string(), |p| p.display().to_string());
        let source = Source::new(name, text);
        let ast = crate::syntax::parse(&source).file;
        let index = FileIndex::new(&ast, &self.hooks);
        let lines = LineIndex::new(&source.text);
        let diagnostics = Vec::new();
        self.files.insert(uri.as_str().to_string(), File { uri, source, lines, ast, index, version, diagnostics });
    }

    /// The files checked together with this one (itself first).
    pub fn group(&self, file: &File) -> Vec<&File> {
        self.group_of(file.uri.as_str()).iter().filter_map(|k| self.files.get(k)).collect()
    }

    /// The keys of the files checked together with this one: the domains its problems are
    /// for, and the problem files for its domains, transitively.
    pub fn group_of(&self, key: &str) -> Vec<String> {
        let mut group = vec![key.to_string()];
        let mut i = 0;
        while let Some(k) = group.get(i).cloned() {
            i += 1;
            let Some(file) = self.files.get(&k) else { continue };
            let wanted: Vec<&str> = file.ast.problems.iter().map(|p| p.domain.text.as_str()).collect();
            let defined: Vec<&str> = file.ast.domains.iter().map(|d| d.name.text.as_str()).collect();
            for (other, f) in &self.files {
                if group.contains(other) {
                    continue;
                }
                let defines_wanted = f.ast.domains.iter().any(|d| wanted.contains(&d.name.text.as_str()));
                let wants_defined = f.ast.problems.iter().any(|p| defined.contains(&p.domain.text.as_str()));
                if defines_wanted || wants_defined {
                    group.push(other.clone());
                }
            }
        }
        group
    }

    fn check_all(&mut self) {
        let keys: Vec<String> = self.files.keys().cloned().collect();
        let mut done: Vec<String> = Vec::new();
        for k in keys {
            if !done.contains(&k) {
                let group = self.group_of(&k);
                self.check(&group);
                done.extend(group);
            }
        }
    }

    /// Checks a group of files together and stores each one's diagnostics.
    fn check(&mut self, group: &[String]) {
        let keys: Vec<String> = group.iter().filter(|k| self.files.contains_key(*k)).cloned().collect();
        let sources: Vec<Source> = keys.iter().map(|k| self.files[k].source.clone()).collect();
        // The names of a check are dropped with it: an edit must not grow the process's
        // symbol table.
        let scope = crate::ir::Symbol::scope();
        let loaded = crate::load(sources, &self.hooks);
        let mut per_file: Vec<Vec<Diagnostic>> = vec![Vec::new(); keys.len()];
        for (i, d) in &loaded.diagnostics {
            per_file[*i].push(to_lsp(d, &self.files[&keys[*i]]));
        }
        drop((loaded, scope));
        for (k, diagnostics) in keys.iter().zip(per_file) {
            if let Some(f) = self.files.get_mut(k) {
                f.diagnostics = diagnostics;
            }
        }
    }
}

/// An htnc diagnostic as the protocol's: the primary label's range, the code, the help line
/// appended to the message, and the other labels (with their text) as related information.
fn to_lsp(d: &crate::HtncError, file: &File) -> Diagnostic {
    use miette::Diagnostic as _;
    let labels = primary_first(d);
    let span = |l: &miette::LabeledSpan| Span::new(l.offset(), l.offset() + l.len());
    let range = labels.first().map_or_else(|| file.range(Span::new(0, 0)), |l| file.range(span(l)));
    let severity = match d.severity() {
        Some(miette::Severity::Warning) => DiagnosticSeverity::WARNING,
        Some(miette::Severity::Advice) => DiagnosticSeverity::HINT,
        _ => DiagnosticSeverity::ERROR,
    };
    let mut message = d.to_string();
    if let Some(help) = d.help() {
        message = format!("{message}\nhelp: {help}");
    }
    let related: Vec<DiagnosticRelatedInformation> = labels
        .iter()
        .skip(1)
        .map(|l| DiagnosticRelatedInformation {
            location: Location { uri: file.uri.clone(), range: file.range(span(l)) },
            message: l.label().unwrap_or("here").to_string(),
        })
        .collect();
    Diagnostic {
        range,
        severity: Some(severity),
        code: d.code().map(|c| NumberOrString::String(c.to_string())),
        source: Some("htnc".to_string()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        ..Diagnostic::default()
    }
}

/// Collects `.htn` files, not descending into hidden folders, `target` or `node_modules`.
fn collect(dir: &Path, out: &mut Vec<PathBuf>, depth: usize) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let mut entries: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for path in entries {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        if path.is_dir() {
            if depth < 8 && !name.starts_with('.') && name != "target" && name != "node_modules" {
                collect(&path, out, depth + 1);
            }
        } else if Language::of(name, "") == Language::Htn && name.ends_with(".htn") {
            out.push(path);
        }
    }
}

/// The `file:` URI of a path.
pub fn path_uri(path: &Path) -> Option<Uri> {
    let absolute = std::path::absolute(path).ok()?;
    let mut uri = String::from("file://");
    for b in absolute.to_str()?.bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri.parse().ok()
}

/// The path of a `file:` URI.
pub fn uri_path(uri: &Uri) -> Option<PathBuf> {
    let rest = uri.as_str().strip_prefix("file://")?;
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = bytes.get(i + 1..i + 3).and_then(|h| std::str::from_utf8(h).ok());
        match (bytes[i], hex.and_then(|h| u8::from_str_radix(h, 16).ok())) {
            (b'%', Some(b)) => {
                out.push(b);
                i += 3;
            }
            (b, _) => {
                out.push(b);
                i += 1;
            }
        }
    }
    Some(PathBuf::from(String::from_utf8(out).ok()?))
}
