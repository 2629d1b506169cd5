//! Intentions and decomposition trees as text and JSON, for plans and explanations alike.

use serde::ser::{SerializeMap, SerializeSeq};
use serde::{Serialize, Serializer};
use serde_json::Value as Json;

use crate::ir::Domain;
use crate::tree::{Intention, Tree};

/// `(name arg …)` with `_` for unknown arguments.
pub fn intention_text(domain: &Domain, i: &Intention) -> String {
    let mut s = format!("({}", domain.tasks[i.task.index()].name);
    for a in i.args.iter() {
        s.push(' ');
        match a {
            Some(v) => s.push_str(&v.to_string()),
            None => s.push('_'),
        }
    }
    s.push(')');
    s
}

/// `[name, arg…]` with `null` for unknown arguments.
pub fn intention_json(domain: &Domain, i: &Intention) -> Json {
    serde_json::to_value(IntentionJson { domain, intention: i }).unwrap_or(Json::Null)
}

/// A tree in the planner's format: `[name, arg…]` for an action,
/// `{"task": [...], "branch": LABEL, "leaves": [i, …], "children": [...]}` for a compound task
/// (`leaves`: the positions of the actions it covers). Written by serde as it is walked, not
/// built as a `serde_json::Value` first: building the values and then writing them was a tenth
/// of a short `explain --format json`.
pub struct TreeJson<'a> {
    domain: &'a Domain,
    tree: Tree,
}

impl<'a> TreeJson<'a> {
    /// A tree of `domain`.
    pub fn new(domain: &'a Domain, tree: Tree) -> Self {
        TreeJson { domain, tree }
    }
}

impl Serialize for TreeJson<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        Node { domain: self.domain, tree: &self.tree }.serialize(s)
    }
}

/// A plan's tree as one node: the single top-level task's tree, or, for several top-level
/// tasks, a root named after the problem with branch `:problem`.
pub struct PlanTreeJson<'a> {
    domain: &'a Domain,
    problem: &'a str,
    trees: &'a [Tree],
}

impl<'a> PlanTreeJson<'a> {
    /// The trees of a plan of `problem`.
    pub fn new(domain: &'a Domain, problem: &'a str, trees: &'a [Tree]) -> Self {
        PlanTreeJson { domain, problem, trees }
    }
}

impl Serialize for PlanTreeJson<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.trees {
            [one] => Node { domain: self.domain, tree: one }.serialize(s),
            many => {
                let children = Children { domain: self.domain, trees: many };
                let mut node = s.serialize_map(Some(3))?;
                node.serialize_entry("task", &[self.problem])?;
                node.serialize_entry("branch", ":problem")?;
                node.serialize_entry("children", &children)?;
                node.end()
            }
        }
    }
}

struct Node<'a> {
    domain: &'a Domain,
    tree: &'a Tree,
}

impl Serialize for Node<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        // Once per tree level, inside serde: the stack may have to grow.
        crate::stack::deep(|| match self.tree {
            Tree::Action { task, .. } => IntentionJson { domain: self.domain, intention: task }.serialize(s),
            Tree::Task { task, branch, children, .. } => {
                let mut node = s.serialize_map(Some(4))?;
                node.serialize_entry("task", &IntentionJson { domain: self.domain, intention: task })?;
                node.serialize_entry("branch", branch)?;
                node.serialize_entry("leaves", &self.tree.leaves())?;
                node.serialize_entry("children", &Children { domain: self.domain, trees: children })?;
                node.end()
            }
        })
    }
}

struct Children<'a> {
    domain: &'a Domain,
    trees: &'a [Tree],
}

impl Serialize for Children<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.trees.iter().map(|tree| Node { domain: self.domain, tree }))
    }
}

/// `[name, arg…]` with `null` for unknown arguments, written by serde.
struct IntentionJson<'a> {
    domain: &'a Domain,
    intention: &'a Intention,
}

impl Serialize for IntentionJson<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut items = s.serialize_seq(Some(1 + self.intention.args.len()))?;
        items.serialize_element(&self.domain.tasks[self.intention.task.index()].name.as_str())?;
        for a in self.intention.args.iter() {
            items.serialize_element(a)?;
        }
        items.end()
    }
}

/// A tree as indented text, one node per line.
pub fn tree_text(domain: &Domain, t: &Tree, depth: usize, out: &mut String) {
    crate::stack::deep(|| tree_text_at(domain, t, depth, out))
}

fn tree_text_at(domain: &Domain, t: &Tree, depth: usize, out: &mut String) {
    let pad = "  ".repeat(depth);
    match t {
        Tree::Action { task, at } => out.push_str(&format!("{pad}{} @{at}\n", intention_text(domain, task))),
        Tree::Task { task, branch, children, .. } => {
            out.push_str(&format!("{pad}{} {} by {branch}\n", intention_text(domain, task), positions(t)));
            for c in children {
                tree_text(domain, c, depth + 1, out);
            }
        }
    }
}

/// DOT statements for a tree inside a cluster; returns the root's node id.
pub fn tree_dot(domain: &Domain, t: &Tree, next: &mut usize, out: &mut String) -> usize {
    crate::stack::deep(|| tree_dot_at(domain, t, next, out))
}

fn tree_dot_at(domain: &Domain, t: &Tree, next: &mut usize, out: &mut String) -> usize {
    let id = *next;
    *next += 1;
    match t {
        Tree::Action { task, at } => {
            let label = format!("{} @{at}", intention_text(domain, task));
            out.push_str(&format!("    n{id} [label={label:?}, shape=ellipse, style=solid];\n"));
        }
        Tree::Task { task, branch, children, .. } => {
            let label = format!("{}\\n{} {branch}", intention_text(domain, task), positions(t));
            out.push_str(&format!("    n{id} [label=\"{}\"];\n", label.replace('"', "\\\"")));
            for c in children {
                let child = tree_dot(domain, c, next, out);
                out.push_str(&format!("    n{id} -> n{child};\n"));
            }
        }
    }
    id
}

/// `[start,end)` for a contiguous node, `{i,j,…}` (its actions' positions) otherwise.
fn positions(t: &Tree) -> String {
    if t.is_contiguous() {
        return format!("[{},{})", t.start(), t.end());
    }
    let leaves: Vec<String> = t.leaves().iter().map(u32::to_string).collect();
    format!("{{{}}}", leaves.join(","))
}
