//! JSON inputs (observations, scenes, corpora): paths to their values (`$.steps[3].state`) and
//! the byte spans those paths name in the text, so that diagnostics point into the file with
//! a line and a column as well as a path.
//!
//! Values are read with serde_json; only when one is wrong is the text parsed a second time,
//! with positions (the `jsonc-parser` crate), to find where it is.

use std::fmt;

use jsonc_parser::ast::Value;
use jsonc_parser::common::Ranged;

use crate::source::Span;

/// serde_json's message without the position it appends (" at line L column C"), for
/// diagnostics that show the position themselves.
pub fn message(e: &serde_json::Error) -> String {
    let text = e.to_string();
    match text.rfind(" at line ") {
        Some(i) if e.line() > 0 => text[..i].to_string(),
        _ => text,
    }
}

/// A path from a document's root to one of its values.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct JsonPath(Vec<Step>);

#[derive(Clone, Debug, PartialEq, Eq)]
enum Step {
    Key(String),
    Index(usize),
}

impl JsonPath {
    /// The root, `$`.
    pub fn root() -> JsonPath {
        JsonPath(Vec::new())
    }

    /// The value under `key` of the object here.
    pub fn key(&self, key: &str) -> JsonPath {
        let mut steps = self.0.clone();
        steps.push(Step::Key(key.to_string()));
        JsonPath(steps)
    }

    /// The `i`-th element of the array here.
    pub fn index(&self, i: usize) -> JsonPath {
        let mut steps = self.0.clone();
        steps.push(Step::Index(i));
        JsonPath(steps)
    }

    /// Where the value lies in `text`: its span, or the span of the nearest enclosing value
    /// that exists (a missing key points at its object). `None` for text that is not JSON.
    pub fn locate(&self, text: &str) -> Option<Span> {
        Locator::new(text).span(self)
    }
}

/// Locates paths in one text, parsing it (once) only when asked to.
pub struct Locator<'a> {
    text: Option<&'a str>,
    ast: std::cell::OnceCell<Option<Value<'a>>>,
}

impl<'a> Locator<'a> {
    /// A locator for `text`.
    pub fn new(text: &'a str) -> Locator<'a> {
        Locator { text: Some(text), ast: std::cell::OnceCell::new() }
    }

    /// A locator without a text: every span is unknown.
    pub fn none() -> Locator<'a> {
        Locator { text: None, ast: std::cell::OnceCell::new() }
    }

    /// The span of the value at `path` (see [`JsonPath::locate`]).
    pub fn span(&self, path: &JsonPath) -> Option<Span> {
        let ast = self.ast.get_or_init(|| {
            let options = jsonc_parser::CollectOptions::default();
            let parsed = jsonc_parser::parse_to_ast(self.text?, &options, &jsonc_parser::ParseOptions::default());
            parsed.ok()?.value
        });
        let mut at = ast.as_ref()?;
        for step in &path.0 {
            let next = match (step, at) {
                (Step::Key(k), Value::Object(o)) => {
                    o.properties.iter().find(|p| p.name.as_str() == k).map(|p| &p.value)
                }
                (Step::Index(i), Value::Array(a)) => a.elements.get(*i),
                _ => None,
            };
            match next {
                Some(v) => at = v,
                None => break,
            }
        }
        let r = at.range();
        Some(Span::new(r.start, r.end))
    }
}

impl fmt::Display for JsonPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("$")?;
        for step in &self.0 {
            match step {
                Step::Key(k) if !k.is_empty() && k.chars().all(|c| c.is_alphanumeric() || c == '_' || c == '-') => {
                    write!(f, ".{k}")?
                }
                Step::Key(k) => write!(f, "[{k:?}]")?,
                Step::Index(i) => write!(f, "[{i}]")?,
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_find_their_values() {
        let text = "{\"steps\": [{\"a\": 1}, {\"a\": [true, \"x y\"]}], \"odd key\": 3}";
        let path = JsonPath::root().key("steps").index(1).key("a").index(1);
        assert_eq!(path.to_string(), "$.steps[1].a[1]");
        let span = path.locate(text).expect("found");
        assert_eq!(&text[span.start as usize..span.end as usize], "\"x y\"");
        // A key that is missing points at its object.
        let missing = JsonPath::root().key("steps").index(0).key("b");
        let span = missing.locate(text).expect("found");
        assert_eq!(&text[span.start as usize..span.end as usize], "{\"a\": 1}");
        assert_eq!(JsonPath::root().key("odd key").to_string(), "$[\"odd key\"]");
        assert_eq!(JsonPath::root().locate("not json ]"), None);
    }
}
