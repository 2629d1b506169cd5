//! One error type over every phase, and deterministic rendering of diagnostics.

mod snippet;

use miette::{Diagnostic, GraphicalReportHandler, GraphicalTheme};
use thiserror::Error;

use crate::causes::CausesError;
use crate::check::CheckError;
use crate::logic::EvalError;
use crate::source::Source;
use crate::syntax::SyntaxError;

/// A diagnostic from any phase.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq)]
pub enum HtncError {
    /// Reading the text.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Syntax(#[from] SyntaxError),
    /// Checking names, arities, bindings.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Check(#[from] CheckError),
    /// Inverting methods for EXPLAIN.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Causes(#[from] CausesError),
    /// Evaluating conditions.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Eval(#[from] EvalError),
}

impl HtncError {
    /// True for warnings.
    pub fn is_warning(&self) -> bool {
        matches!(self.severity(), Some(miette::Severity::Warning | miette::Severity::Advice))
    }
}

/// How rendered diagnostics look.
#[derive(Clone, Copy, Debug)]
pub struct Style {
    /// Colours and Unicode box drawing (for terminals); off gives stable plain text.
    pub fancy: bool,
    /// Line width.
    pub width: usize,
}

impl Style {
    /// The stable style of snapshots and pipes: no colour, ASCII, 100 columns.
    pub const PLAIN: Style = Style { fancy: false, width: 100 };
}

/// Renders one diagnostic against its source.
pub fn render(diagnostic: &dyn Diagnostic, source: &Source, style: Style) -> String {
    let theme = if style.fancy { GraphicalTheme::unicode() } else { GraphicalTheme::none() };
    // Names of SHOP domains are hyphenated (`tree-blocking-road`): a line breaks between
    // words, never inside a name at one of its hyphens. Words are what spaces separate:
    // finding Unicode line-break opportunities cost more than checking the whole domain's
    // effects (0.1 M instructions for one paragraph of Monroe's advice), and a name or path
    // is better kept whole at a `/` or a `(` too.
    let handler = GraphicalReportHandler::new_themed(theme)
        .with_width(style.width)
        .with_links(false)
        .with_word_separator(textwrap::WordSeparator::AsciiSpace)
        .with_word_splitter(textwrap::WordSplitter::NoHyphenation);
    let labels = primary_first(diagnostic);
    let snippet = snippet::Snippet::new(source, &labels);
    // The first label is the one the header's position refers to.
    let labels = labels.iter().enumerate().map(|(i, l)| snippet.label(l, i == 0)).collect();
    let with_source = WithSource { inner: diagnostic, source: &snippet, labels };
    let mut out = String::new();
    if handler.render_report(&mut out, &with_source).is_err() {
        out = format!("{diagnostic}\n");
    }
    out
}

/// A diagnostic as JSON, for editors and other tools: `file`, `severity` (`error`, `warning`
/// or `advice`), `code`, `message`, `help` (or null), and `labels`, each with its `message`,
/// `primary` (the offending site, listed first) and `start`/`end` positions (`offset` in
/// bytes, 1-based `line` and `column` in characters).
pub fn to_json(diagnostic: &dyn Diagnostic, source: &Source) -> serde_json::Value {
    let position = |offset: usize| {
        let (line, column) = source.line_col(offset as u32);
        serde_json::json!({ "offset": offset, "line": line, "column": column })
    };
    let labels: Vec<serde_json::Value> = primary_first(diagnostic)
        .iter()
        .enumerate()
        .map(|(i, l)| {
            serde_json::json!({
                "message": l.label(),
                "primary": i == 0,
                "start": position(l.offset()),
                "end": position(l.offset() + l.len()),
            })
        })
        .collect();
    let severity = match diagnostic.severity() {
        Some(miette::Severity::Warning) => "warning",
        Some(miette::Severity::Advice) => "advice",
        Some(miette::Severity::Error) | None => "error",
    };
    serde_json::json!({
        "file": source.name,
        "severity": severity,
        "code": diagnostic.code().map(|c| c.to_string()),
        "message": diagnostic.to_string(),
        "help": diagnostic.help().map(|h| h.to_string()),
        "labels": labels,
    })
}

/// The labels of a diagnostic with the primary one first: the one marked primary, else (as
/// miette renders it) the first one written.
pub fn primary_first(diagnostic: &dyn Diagnostic) -> Vec<miette::LabeledSpan> {
    let mut labels: Vec<miette::LabeledSpan> = diagnostic.labels().into_iter().flatten().collect();
    if let Some(i) = labels.iter().position(|l| l.primary()) {
        labels[..=i].rotate_right(1);
    }
    labels
}

/// A diagnostic paired with the text it is rendered against, its labels moved into that text.
struct WithSource<'a> {
    inner: &'a dyn Diagnostic,
    source: &'a snippet::Snippet<'a>,
    labels: Vec<miette::LabeledSpan>,
}

impl std::fmt::Debug for WithSource<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(self.inner, f)
    }
}

impl std::fmt::Display for WithSource<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(self.inner, f)
    }
}

impl std::error::Error for WithSource<'_> {}

impl Diagnostic for WithSource<'_> {
    fn code<'b>(&'b self) -> Option<Box<dyn std::fmt::Display + 'b>> {
        self.inner.code()
    }
    fn severity(&self) -> Option<miette::Severity> {
        self.inner.severity()
    }
    fn help<'b>(&'b self) -> Option<Box<dyn std::fmt::Display + 'b>> {
        self.inner.help()
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = miette::LabeledSpan> + '_>> {
        (!self.labels.is_empty()).then(|| Box::new(self.labels.iter().cloned()) as Box<dyn Iterator<Item = _>>)
    }
    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        Some(self.source)
    }
}
