//! Covering trees: a node's first derivation followed down to the observations, with the
//! empty decompositions of elided nullable children put back where they stand.

use std::ops::ControlFlow;

use super::Observations;
use super::empty::{may_be_empty, not_followed};
use super::table::{NodeId, Table};
use crate::causes::Causes;
use crate::ir::Domain;
use crate::logic::{Env, Evaluator, State, Stop};
use crate::tree::{Intention, Tree};

/// The covering tree of a node. Arguments a node leaves unknown are filled in from its
/// ancestors where their bindings determine them: a parent that knows `?crew` tells the child
/// it passed `?crew` to.
pub fn tree(domain: &Domain, causes: &Causes, obs: &Observations, table: &Table, node: NodeId) -> Tree {
    subtree(domain, causes, obs, table, node, table.node(node).intention.clone())
}

fn subtree(domain: &Domain, causes: &Causes, obs: &Observations, table: &Table, node: NodeId, task: Intention) -> Tree {
    crate::stack::deep(|| subtree_at(domain, causes, obs, table, node, task))
}

fn subtree_at(
    domain: &Domain,
    causes: &Causes,
    obs: &Observations,
    table: &Table,
    node: NodeId,
    task: Intention,
) -> Tree {
    let n = table.node(node);
    let Some(d) = n.derivations.first() else {
        return Tree::Action { task, at: n.start };
    };
    let entry = &causes.entries[d.entry as usize];
    let known = refine(domain, entry, &task, d.children.iter().map(|&c| &table.node(c).intention), &d.empty);
    let mut known = known.into_iter();
    let mut children = Vec::with_capacity(d.children.len() + d.empty.len());
    let mut elided = entry.elided.iter().peekable();
    let mut kept = known.by_ref().take(d.children.len()).collect::<Vec<_>>().into_iter();
    let mut empties = known;
    for i in 0..=d.children.len() {
        let at = d.children.get(i).map_or(n.end, |&c| table.node(c).start);
        // An unfinished node's elided children after its last observed one are still to do.
        let observed = !n.unfinished || i < d.children.len();
        while observed && elided.next_if(|(before, _)| *before == i).is_some() {
            let child = empties.next().expect("one intention per elided child");
            children.push(empty_tree(domain, &causes.nullable, &obs.states, child, at));
        }
        if let Some(&c) = d.children.get(i) {
            children.push(subtree(domain, causes, obs, table, c, kept.next().expect("one intention per child")));
        }
    }
    Tree::Task { task, branch: domain.branch_label(entry.method, entry.branch), start: n.start, end: n.end, children }
}

/// The intentions of a derivation's kept children, then of its elided ones, with unknown
/// arguments filled in by unifying the method's head with the (refined) parent and its
/// subtask templates with the children.
fn refine<'a>(
    domain: &Domain,
    entry: &crate::causes::CauseEntry,
    parent: &Intention,
    kept: impl Iterator<Item = &'a Intention>,
    empty: &[super::table::Args],
) -> Vec<Intention> {
    let method = &domain.methods[entry.method.index()];
    let state = State::new(domain);
    let eval = Evaluator::new(domain, &state);
    let mut env = Env::new();
    let base = env.push_frame(method.vars.len());
    let bind = |terms: &[crate::ir::Term], args: &[Option<crate::ir::Value>], env: &mut Env| {
        for (t, a) in terms.iter().zip(args) {
            if let Some(v) = a {
                // A failed unification leaves the argument as the table has it.
                let _ = eval.unify_with(env, t, base, v);
            }
        }
    };
    bind(&method.head, &parent.args, &mut env);
    let kept: Vec<&Intention> = kept.collect();
    for (template, child) in entry.children.iter().zip(&kept) {
        bind(&template.args, &child.args, &mut env);
    }
    let fill = |template: &crate::ir::TaskTemplate, args: &[Option<crate::ir::Value>], env: &Env| Intention {
        task: template.task,
        args: template
            .args
            .iter()
            .zip(args)
            .map(|(t, a)| a.clone().or_else(|| eval.try_value(env, t, base).ok().flatten()))
            .collect(),
    };
    let mut out: Vec<Intention> = entry.children.iter().zip(&kept).map(|(t, c)| fill(t, &c.args, &env)).collect();
    out.extend(entry.elided.iter().zip(empty).map(|((_, t), a)| fill(t, a, &env)));
    out
}

/// The empty decomposition of a nullable task standing before observation `at`: the first
/// method whose first applicable branch (if-then-else) has only empty children, in the state
/// there or, for a subtask of an interleaved parent reduced earlier, the latest state before.
fn empty_tree(domain: &Domain, nullable: &[bool], states: &[State], task: Intention, at: u32) -> Tree {
    let found = (0..=at as usize)
        .rev()
        .find_map(|p| find_empty(&Empty { domain, nullable, state: &states[p], at }, &task, 0, &mut Vec::new()));
    let (branch, children) = found.unwrap_or_else(|| ("(empty)".to_string(), Vec::new()));
    Tree::Task { task, branch, start: at, end: at, children }
}

/// Where an empty decomposition is looked for.
struct Empty<'a> {
    domain: &'a Domain,
    nullable: &'a [bool],
    state: &'a State,
    at: u32,
}

/// The first empty decomposition of `task`; `chain` holds the ground tasks being decomposed
/// (one that needs itself to be empty is cut, as in `empty::empty`).
fn find_empty(
    e: &Empty<'_>,
    task: &Intention,
    depth: usize,
    chain: &mut Vec<Intention>,
) -> Option<(String, Vec<Tree>)> {
    let domain = e.domain;
    if not_followed(domain, task.task, depth) {
        return None;
    }
    let ground = task.args.iter().all(Option::is_some);
    if ground && chain.contains(task) {
        return None;
    }
    if ground {
        chain.push(task.clone());
    }
    let found = first_empty(e, task, depth, chain);
    if ground {
        chain.pop();
    }
    found
}

fn first_empty(
    e: &Empty<'_>,
    task: &Intention,
    depth: usize,
    chain: &mut Vec<Intention>,
) -> Option<(String, Vec<Tree>)> {
    let domain = e.domain;
    let eval = Evaluator::new(domain, e.state);
    for &m in domain.methods_of(task.task) {
        let method = &domain.methods[m.index()];
        let mut env = Env::new();
        let base = env.push_frame(method.vars.len());
        let head_ok = method.head.iter().zip(task.args.iter()).all(|(t, a)| match a {
            Some(v) => eval.unify_with(&mut env, t, base, v).unwrap_or(false),
            None => true,
        });
        if !head_ok {
            continue;
        }
        for (b, branch) in method.branches.iter().enumerate() {
            let templates = branch.subtasks.tasks();
            let possible = may_be_empty(templates, e.nullable);
            let mut any = false;
            let mut result = None;
            let _ = eval.satisfy(&mut env, &branch.pre, base, &mut |env| {
                any = true;
                if !possible {
                    return ControlFlow::Break(Stop::Done);
                }
                let kids: Vec<Intention> = templates
                    .iter()
                    .map(|t| Intention {
                        task: t.task,
                        args: t.args.iter().map(|a| eval.try_value(env, a, base).ok().flatten()).collect(),
                    })
                    .collect();
                let trees: Option<Vec<Tree>> = kids
                    .into_iter()
                    .map(|k| {
                        find_empty(e, &k, depth + 1, chain).map(|(branch, children)| Tree::Task {
                            task: k,
                            branch,
                            start: e.at,
                            end: e.at,
                            children,
                        })
                    })
                    .collect();
                match trees {
                    Some(trees) => {
                        result = Some((domain.branch_label(m, b), trees));
                        ControlFlow::Break(Stop::Done)
                    }
                    None => ControlFlow::Continue(()),
                }
            });
            if result.is_some() {
                return result;
            }
            if any {
                break;
            }
        }
    }
    None
}
