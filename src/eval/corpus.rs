//! Reading plan corpora (JSON lines in the Monroe corpus format) and fact files.

use std::io::BufRead;

use miette::Diagnostic;
use thiserror::Error;

use crate::explain::{ObservationError, Observations};
use crate::ir::{Domain, Fact, Symbol, Value};
use crate::json::JsonPath;
use crate::tree::Intention;

/// One session of a corpus.
#[derive(Clone, Debug)]
pub struct Session {
    /// `id`.
    pub id: String,
    /// `goal`: the top-level task.
    pub goal: (Symbol, Box<[Value]>),
    /// `actions`.
    pub actions: Vec<(Symbol, Box<[Value]>)>,
    /// `init`: the session's own facts.
    pub init: Vec<Fact>,
    /// `tree`, the true decomposition, when given.
    pub tree: Option<TrueTree>,
    /// `interleaved`, when given.
    pub interleaved: Option<bool>,
    /// `sequential`, when given.
    pub sequential: Option<bool>,
}

/// A node of a session's true tree, as the corpus writes it: `[NAME, ARG…]` for an action,
/// `{"task": [NAME, ARG…], "children": […]}` for a compound task.
#[derive(Clone, Debug)]
pub enum TrueTree {
    /// An action.
    Action((Symbol, Box<[Value]>)),
    /// A compound task and its children, in execution order.
    Task((Symbol, Box<[Value]>), Vec<TrueTree>),
}

impl TrueTree {
    fn from_json(json: &serde_json::Value) -> Result<TrueTree, String> {
        crate::stack::deep(|| {
            if json.is_array() {
                return task(json, &JsonPath::root()).map(TrueTree::Action).map_err(|(_, m)| m);
            }
            let head =
                task(json.get("task").ok_or("a tree node needs `task`")?, &JsonPath::root()).map_err(|(_, m)| m)?;
            let children = json.get("children").and_then(|c| c.as_array()).ok_or("a tree node needs `children`")?;
            let children = children.iter().map(TrueTree::from_json).collect::<Result<_, _>>()?;
            Ok(TrueTree::Task(head, children))
        })
    }
}

impl Session {
    /// The goal as an intention of the domain, if the domain has that task at that arity.
    pub fn goal(&self, domain: &Domain) -> Option<Intention> {
        let task = domain.task(self.goal.0)?;
        (domain.tasks[task.index()].arity == self.goal.1.len())
            .then(|| Intention { task, args: self.goal.1.iter().cloned().map(Some).collect() })
    }

    /// Its actions replayed from its `init` followed by the facts every session shares.
    pub fn replay(&self, domain: &Domain, common: &[Fact]) -> Result<Observations, Vec<ObservationError>> {
        let init: Vec<Fact> = self.init.iter().chain(common).cloned().collect();
        let actions = self.actions.iter().map(|(n, a)| (*n, a.clone(), None)).collect();
        crate::explain::observations::replay(domain, &init, actions)
    }

    /// The goal as `(name arg …)`.
    pub fn goal_text(&self) -> String {
        crate::ir::print::ground(self.goal.0, &self.goal.1)
    }
}

/// Why a corpus or fact file cannot be read.
#[derive(Debug, Error, Diagnostic)]
pub enum CorpusError {
    /// Reading failed.
    #[error("{path}: {source}")]
    #[diagnostic(code(htnc::eval::io))]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// A line or file that does not fit the format.
    #[error("{path}:{line}:{column}: {at}: {message}")]
    #[diagnostic(
        code(htnc::eval::format),
        help(
            "each line is a JSON object with `id`, `goal`, `actions` and `init` (and optionally `tree`, `interleaved`, `sequential`); a fact file is a JSON array of [PREDICATE, ARG…]"
        )
    )]
    Format {
        /// The file.
        path: String,
        /// 1-based line.
        line: usize,
        /// 1-based column (characters).
        column: usize,
        /// Where in the line's JSON value.
        at: String,
        /// What is wrong.
        message: String,
    },
}

/// A problem with a value of one JSON document, and where.
type Wrong = (JsonPath, String);

fn task(json: &serde_json::Value, at: &JsonPath) -> Result<(Symbol, Box<[Value]>), Wrong> {
    let items = json.as_array().ok_or_else(|| (at.clone(), "expected an array [NAME, ARG…]".to_string()))?;
    let name = items.first().and_then(|n| n.as_str()).ok_or_else(|| (at.index(0), "expected a name".to_string()))?;
    let args = items[1..]
        .iter()
        .enumerate()
        .map(|(i, a)| Value::from_json(a).map_err(|e| (at.index(i + 1), e.to_string())))
        .collect::<Result<_, _>>()?;
    Ok((Symbol::intern_canonical(name), args))
}

fn facts(json: &serde_json::Value, at: &JsonPath) -> Result<Vec<Fact>, Wrong> {
    let items = json.as_array().ok_or_else(|| (at.clone(), "expected an array of facts".to_string()))?;
    items.iter().enumerate().map(|(i, f)| task(f, &at.index(i)).map(|(pred, args)| Fact { pred, args })).collect()
}

/// A format error at a value of one document (a line of a corpus, or a whole fact file).
fn format_error(path: &str, text: &str, first_line: usize, (at, message): Wrong) -> CorpusError {
    let offset = at.locate(text).map_or(0, |s| s.start as usize);
    let (line, column) = crate::source::Source::new("", text).line_col(offset as u32);
    CorpusError::Format { path: path.to_string(), line: first_line + line - 1, column, at: at.to_string(), message }
}

/// A JSON syntax error.
fn syntax_error(path: &str, first_line: usize, e: &serde_json::Error) -> CorpusError {
    CorpusError::Format {
        path: path.to_string(),
        line: first_line + e.line() - 1,
        column: e.column(),
        at: "$".to_string(),
        message: crate::json::message(e),
    }
}

/// Reads a JSON array of facts (`[[PREDICATE, ARG…], …]`).
pub fn read_facts(path: &std::path::Path) -> Result<Vec<Fact>, CorpusError> {
    let p = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| CorpusError::Io { path: p.clone(), source })?;
    let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| syntax_error(&p, 1, &e))?;
    facts(&json, &JsonPath::root()).map_err(|w| format_error(&p, &text, 1, w))
}

/// Reads up to `limit` sessions of a JSON-lines corpus; every line that does not fit the
/// format is reported, not only the first.
pub fn read_corpus(path: &std::path::Path, limit: Option<usize>) -> Result<Vec<Session>, Vec<CorpusError>> {
    let p = path.display().to_string();
    let file = std::fs::File::open(path).map_err(|source| vec![CorpusError::Io { path: p.clone(), source }])?;
    parse_corpus(std::io::BufReader::new(file), &p, limit)
}

/// The corpus' sessions from `skip` on, at most `limit` of them (to evaluate on sessions held
/// out from `htnc priors`); the skipped lines are checked too.
pub fn read_corpus_from(
    path: &std::path::Path,
    skip: usize,
    limit: Option<usize>,
) -> Result<Vec<Session>, Vec<CorpusError>> {
    let mut sessions = read_corpus(path, limit.map(|l| l + skip))?;
    sessions.drain(..skip.min(sessions.len()));
    Ok(sessions)
}

/// Reads up to `limit` sessions of JSON lines from a reader; `name` names it in errors.
pub fn parse_corpus(reader: impl BufRead, name: &str, limit: Option<usize>) -> Result<Vec<Session>, Vec<CorpusError>> {
    let p = name.to_string();
    let mut sessions = Vec::new();
    let mut errors = Vec::new();
    for (i, line) in reader.lines().enumerate() {
        if limit.is_some_and(|l| sessions.len() + errors.len() >= l) {
            break;
        }
        let line = line.map_err(|source| vec![CorpusError::Io { path: p.clone(), source }])?;
        if line.trim().is_empty() {
            continue;
        }
        let json: serde_json::Value = match serde_json::from_str(&line) {
            Ok(j) => j,
            Err(e) => {
                errors.push(syntax_error(&p, i + 1, &e));
                continue;
            }
        };
        match session(&json, i + 1) {
            Ok(s) => sessions.push(s),
            Err(w) => errors.push(format_error(&p, &line, i + 1, w)),
        }
    }
    if errors.is_empty() { Ok(sessions) } else { Err(errors) }
}

/// One line's session.
fn session(json: &serde_json::Value, line: usize) -> Result<Session, Wrong> {
    let root = JsonPath::root();
    let get = |k: &str| json.get(k).ok_or_else(|| (root.clone(), format!("no `{k}`")));
    let id = json.get("id").and_then(|v| v.as_str()).map_or_else(|| format!("line-{line}"), str::to_string);
    let goal = task(get("goal")?, &root.key("goal"))?;
    let actions_at = root.key("actions");
    let actions = get("actions")?
        .as_array()
        .ok_or_else(|| (actions_at.clone(), "expected an array of actions".to_string()))?
        .iter()
        .enumerate()
        .map(|(i, a)| task(a, &actions_at.index(i)))
        .collect::<Result<_, _>>()?;
    let init = match json.get("init") {
        Some(init) => facts(init, &root.key("init"))?,
        None => Vec::new(),
    };
    let flag = |k: &str| json.get(k).and_then(|v| v.as_bool());
    let tree = json.get("tree").map(TrueTree::from_json).transpose().map_err(|m| (root.key("tree"), m))?;
    Ok(Session { id, goal, actions, init, tree, interleaved: flag("interleaved"), sequential: flag("sequential") })
}
