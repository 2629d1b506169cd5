//! Reading plan corpora (JSON lines in the Monroe corpus format) and fact files.

use std::io::BufRead;

use miette::Diagnostic;
use thiserror::Error;

use crate::ir::{Domain, Fact, Symbol, Value};
use crate::source::canonical;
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
                return task(json, "tree").map(TrueTree::Action);
            }
            let head = task(json.get("task").ok_or("a tree node needs `task`")?, "tree")?;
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
    #[error("{path}:{line}: {message}")]
    #[diagnostic(
        code(htnc::eval::format),
        help(
            "each line is a JSON object with `id`, `goal`, `actions` and `init` (and optionally `tree`, `interleaved`, `sequential`)"
        )
    )]
    Format {
        /// The file.
        path: String,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
}

fn task(json: &serde_json::Value, what: &str) -> Result<(Symbol, Box<[Value]>), String> {
    let items = json.as_array().ok_or_else(|| format!("`{what}` must be an array [NAME, ARG…]"))?;
    let name = items.first().and_then(|n| n.as_str()).ok_or_else(|| format!("`{what}` must start with a name"))?;
    let args = items[1..]
        .iter()
        .map(|a| Value::from_json(a).map_err(|e| format!("`{what}`: {e}")))
        .collect::<Result<_, _>>()?;
    Ok((Symbol::intern(&canonical(name)), args))
}

fn facts(json: &serde_json::Value, what: &str) -> Result<Vec<Fact>, String> {
    let items = json.as_array().ok_or_else(|| format!("`{what}` must be an array of facts"))?;
    items.iter().map(|f| task(f, what).map(|(pred, args)| Fact { pred, args })).collect()
}

/// Reads a JSON array of facts (`[[PREDICATE, ARG…], …]`).
pub fn read_facts(path: &std::path::Path) -> Result<Vec<Fact>, CorpusError> {
    let p = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| CorpusError::Io { path: p.clone(), source })?;
    let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| CorpusError::Format {
        path: p.clone(),
        line: e.line(),
        message: e.to_string(),
    })?;
    facts(&json, "facts").map_err(|message| CorpusError::Format { path: p, line: 1, message })
}

/// Reads up to `limit` sessions of a JSON-lines corpus.
pub fn read_corpus(path: &std::path::Path, limit: Option<usize>) -> Result<Vec<Session>, CorpusError> {
    let p = path.display().to_string();
    let file = std::fs::File::open(path).map_err(|source| CorpusError::Io { path: p.clone(), source })?;
    let mut sessions = Vec::new();
    for (i, line) in std::io::BufReader::new(file).lines().enumerate() {
        if limit.is_some_and(|l| sessions.len() >= l) {
            break;
        }
        let line = line.map_err(|source| CorpusError::Io { path: p.clone(), source })?;
        if line.trim().is_empty() {
            continue;
        }
        let err = |message: String| CorpusError::Format { path: p.clone(), line: i + 1, message };
        let json: serde_json::Value = serde_json::from_str(&line).map_err(|e| err(e.to_string()))?;
        let id = json.get("id").and_then(|v| v.as_str()).map_or_else(|| format!("line-{}", i + 1), str::to_string);
        let goal = task(json.get("goal").ok_or_else(|| err("no `goal`".to_string()))?, "goal").map_err(err)?;
        let actions = json
            .get("actions")
            .and_then(|a| a.as_array())
            .ok_or_else(|| err("no `actions` array".to_string()))?
            .iter()
            .map(|a| task(a, "actions"))
            .collect::<Result<_, _>>()
            .map_err(err)?;
        let init = match json.get("init") {
            Some(init) => facts(init, "init").map_err(err)?,
            None => Vec::new(),
        };
        let flag = |k: &str| json.get(k).and_then(|v| v.as_bool());
        let tree = json.get("tree").map(TrueTree::from_json).transpose().map_err(err)?;
        sessions.push(Session {
            id,
            goal,
            actions,
            init,
            tree,
            interleaved: flag("interleaved"),
            sequential: flag("sequential"),
        });
    }
    Ok(sessions)
}
