//! Intentions and decomposition trees as text and JSON, for plans and explanations alike.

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
    let mut items = vec![Json::String(domain.tasks[i.task.index()].name.to_string())];
    items.extend(
        i.args.iter().map(|a| a.as_ref().map_or(Json::Null, |v| serde_json::to_value(v).unwrap_or(Json::Null))),
    );
    Json::Array(items)
}

/// A tree in the planner's format: `[name, arg…]` for an action,
/// `{"task": [...], "branch": LABEL, "leaves": [i, …], "children": [...]}` for a compound task
/// (`leaves`: the positions of the actions it covers).
pub fn tree_json(domain: &Domain, t: &Tree) -> Json {
    crate::stack::deep(|| match t {
        Tree::Action { task, .. } => intention_json(domain, task),
        Tree::Task { task, branch, children, .. } => node_json(
            intention_json(domain, task),
            branch,
            Some(t.leaves()),
            children.iter().map(|c| tree_json(domain, c)).collect(),
        ),
    })
}

/// A compound node's object, its members in the documented order. Built member by member:
/// `serde_json::json!` would copy each child's value (it serialises its arguments), once per
/// level, which made a deep tree's JSON cubic in its depth.
pub fn node_json(task: Json, branch: &str, leaves: Option<Vec<u32>>, children: Vec<Json>) -> Json {
    let mut node = serde_json::Map::new();
    node.insert("task".to_string(), task);
    node.insert("branch".to_string(), Json::from(branch));
    if let Some(leaves) = leaves {
        node.insert("leaves".to_string(), Json::from(leaves));
    }
    node.insert("children".to_string(), Json::Array(children));
    Json::Object(node)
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
