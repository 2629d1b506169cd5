//! Reading plans to verify: the IPC 2020 plan format (any number of `==>` … `<==` blocks), or
//! htnc's own JSON plan output. A line that cannot be read makes the plan invalid, with its
//! line number; it never stops the reader.

use serde_json::Value as Json;

use super::{Arg, Decomposition, Hierarchy, Line, Violation};
use crate::ir::Value;
use crate::json::{JsonPath, Locator};
use crate::source::Source;

/// Why a plan file cannot be read at all.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unreadable(pub String);

/// The plans of a file: JSON when it parses as JSON, else the IPC format.
pub fn plans(source: &Source) -> Result<Vec<Hierarchy>, Unreadable> {
    let text = source.text.trim_start();
    if text.starts_with('{') {
        let json: Json = serde_json::from_str(&source.text)
            .map_err(|e| Unreadable(format!("{}: not JSON: {}", source.name, crate::json::message(&e))))?;
        return from_json(&json, source);
    }
    Ok(from_ipc(source))
}

/// The blocks of an IPC plan file. Without any `==>`, one plan with that violation.
fn from_ipc(source: &Source) -> Vec<Hierarchy> {
    let mut plans = Vec::new();
    let mut current: Option<Hierarchy> = None;
    for (i, raw) in source.text.lines().enumerate() {
        let line = i + 1;
        let text = raw.trim();
        if text == "==>" {
            plans.extend(current.take());
            current = Some(Hierarchy::new(line, true));
            continue;
        }
        let Some(plan) = current.as_mut() else { continue };
        if text == "<==" {
            plans.extend(current.take());
            continue;
        }
        if text.is_empty() || text.starts_with(';') {
            continue;
        }
        read_line(plan, text, line);
    }
    plans.extend(current);
    if plans.is_empty() {
        let mut plan = Hierarchy::new(1, true);
        plan.violations
            .push(Violation { line: 1, message: "no `==>` line: this is not a plan in the IPC format".into() });
        plans.push(plan);
    }
    plans
}

fn read_line(plan: &mut Hierarchy, text: &str, line: usize) {
    let mut words = text.split_whitespace();
    let first = words.next().unwrap_or_default();
    if first == "root" {
        match words.map(str::parse::<usize>).collect::<Result<Vec<_>, _>>() {
            Ok(ids) if plan.roots.is_none() => plan.roots = Some((ids, line)),
            Ok(_) => plan.violations.push(Violation { line, message: "a second `root` line".into() }),
            Err(_) => plan.violations.push(Violation { line, message: "`root` lists ids, which are numbers".into() }),
        }
        return;
    }
    let Ok(id) = first.parse::<usize>() else {
        let message = format!("expected `ID NAME ARG…`, `root ID…` or `<==`, found `{}`", clip(text));
        plan.violations.push(Violation { line, message });
        return;
    };
    let rest = text[first.len()..].trim();
    let (task, decomposition) = match rest.split_once("->") {
        Some((task, method)) => {
            let mut parts = method.split_whitespace();
            let Some(name) = parts.next() else {
                plan.violations.push(Violation { line, message: "a method name must follow `->`".into() });
                return;
            };
            let Ok(subtasks) = parts.map(str::parse::<usize>).collect::<Result<Vec<_>, _>>() else {
                plan.violations
                    .push(Violation { line, message: "the subtasks after the method are ids, numbers".into() });
                return;
            };
            (task, Some(Decomposition { method: name.to_string(), subtasks, in_method_order: true }))
        }
        None => (rest, None),
    };
    // `(drive a b)` and `drive[a,b]` are accepted forms of `drive a b`.
    let task = task.trim().trim_start_matches('(').trim_end_matches(')').replace(['[', ']', ','], " ");
    let mut words = task.split_whitespace();
    let Some(name) = words.next() else {
        plan.violations.push(Violation { line, message: format!("task {id} has no name") });
        return;
    };
    let args = words.map(|w| Arg::Text(w.to_string())).collect();
    let entry = Line { id, name: name.to_string(), args, line, decomposition };
    if entry.decomposition.is_none() {
        plan.actions.push(plan.lines.len());
    }
    plan.lines.push(entry);
}

fn clip(text: &str) -> String {
    let mut out: String = text.chars().take(60).collect();
    if out.len() < text.len() {
        out.push('…');
    }
    out
}

/// htnc's JSON plans: `htnc plan --format json` output (every plan of `plans`), or one plan
/// object `{"actions": …, "tree": …}`.
fn from_json(json: &Json, source: &Source) -> Result<Vec<Hierarchy>, Unreadable> {
    let locator = Locator::new(&source.text);
    let line = |path: &JsonPath| locator.span(path).map_or(1, |s| source.line_col(s.start).0);
    let (objects, base) = match json.get("plans") {
        Some(Json::Array(plans)) => (plans.iter().collect::<Vec<_>>(), JsonPath::root().key("plans")),
        Some(_) => return Err(Unreadable(format!("{}: `plans` is not an array", source.name))),
        None => (vec![json], JsonPath::root()),
    };
    let mut out = Vec::new();
    for (k, plan) in objects.iter().enumerate() {
        let at = if json.get("plans").is_some() { base.index(k) } else { base.clone() };
        let mut h = Hierarchy::new(line(&at), false);
        let Some(Json::Array(actions)) = plan.get("actions") else {
            return Err(Unreadable(format!("{}: {at} has no `actions` array", source.name)));
        };
        for (i, a) in actions.iter().enumerate() {
            let path = at.key("actions").index(i);
            match task_of(a) {
                Some((name, args)) => {
                    h.actions.push(h.lines.len());
                    h.lines.push(Line { id: i, name, args, line: line(&path), decomposition: None });
                }
                None => h
                    .violations
                    .push(Violation { line: line(&path), message: format!("{path} is not `[NAME, ARG…]`") }),
            }
        }
        if let Some(tree) = plan.get("tree") {
            json_tree(&mut h, tree, &at.key("tree"), &line);
        }
        out.push(h);
    }
    Ok(out)
}

fn task_of(json: &Json) -> Option<(String, Vec<Arg>)> {
    let items = json.as_array()?;
    let name = items.first()?.as_str()?.to_string();
    let args =
        items[1..].iter().map(|a| Value::from_json_with_matrices(a).ok().map(Arg::Value)).collect::<Option<_>>()?;
    Some((name, args))
}

/// A JSON tree's nodes as lines: its leaves are the actions, in order; a root named after the
/// problem (branch `:problem`) lists the top-level tasks.
fn json_tree(h: &mut Hierarchy, tree: &Json, path: &JsonPath, line: &dyn Fn(&JsonPath) -> usize) {
    let mut next_leaf = 0;
    let mut next_id = h.lines.len().max(h.actions.len());
    let root_line = line(path);
    let top: Vec<(Json, JsonPath)> = match tree.get("branch").and_then(Json::as_str) {
        Some(":problem") => match tree.get("children").and_then(Json::as_array) {
            Some(c) => c.iter().enumerate().map(|(i, t)| (t.clone(), path.key("children").index(i))).collect(),
            None => Vec::new(),
        },
        _ => vec![(tree.clone(), path.clone())],
    };
    let mut roots = Vec::new();
    // (node, path, parent line index) in pre-order, without recursion.
    let mut stack: Vec<(Json, JsonPath, Option<usize>)> = top.into_iter().rev().map(|(t, p)| (t, p, None)).collect();
    while let Some((node, at, parent)) = stack.pop() {
        let id = if node.is_array() {
            let leaf = next_leaf;
            next_leaf += 1;
            match h.lines.get(leaf) {
                Some(l) => l.id,
                None => {
                    h.violations
                        .push(Violation { line: line(&at), message: format!("{at}: more leaves than actions") });
                    continue;
                }
            }
        } else {
            let Some((name, args)) = node.get("task").and_then(task_of) else {
                h.violations.push(Violation { line: line(&at), message: format!("{at} is not a tree node") });
                continue;
            };
            let method = node.get("branch").and_then(Json::as_str).unwrap_or_default().to_string();
            let id = next_id;
            next_id += 1;
            let decomposition = Some(Decomposition { method, subtasks: Vec::new(), in_method_order: false });
            h.lines.push(Line { id, name, args, line: line(&at), decomposition });
            let children = node.get("children").and_then(Json::as_array).cloned().unwrap_or_default();
            for (i, c) in children.into_iter().enumerate().rev() {
                stack.push((c, at.key("children").index(i), Some(h.lines.len() - 1)));
            }
            id
        };
        match parent {
            Some(p) => {
                if let Some(d) = h.lines[p].decomposition.as_mut() {
                    d.subtasks.push(id);
                }
            }
            None => roots.push(id),
        }
    }
    // Children were pushed in reverse, so each list came out in order; leaves were numbered in
    // pre-order, which is the order of the actions.
    h.roots = Some((roots, root_line));
}
