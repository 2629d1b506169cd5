//! Static analyses behind the CAUSES table: nullable tasks and how parameters get fixed.

use super::BranchParams;
use crate::ir::{Branch, Cond, Domain, Method, TaskKind, Term, VarId};

/// Per task: can it decompose to nothing? (A least fixed point over methods.)
pub fn nullable(domain: &Domain) -> Vec<bool> {
    let mut nullable = vec![false; domain.tasks.len()];
    loop {
        let mut changed = false;
        for (t, task) in domain.tasks.iter().enumerate() {
            if nullable[t] {
                continue;
            }
            let TaskKind::Compound(methods) = &task.kind else {
                continue;
            };
            let can = methods.iter().any(|m| {
                domain.methods[m.index()]
                    .branches
                    .iter()
                    .any(|b| b.subtasks.tasks().iter().all(|c| nullable[c.task.index()]))
            });
            if can {
                nullable[t] = true;
                changed = true;
            }
        }
        if !changed {
            return nullable;
        }
    }
}

/// The variables a condition binds whenever it holds.
pub fn binds(cond: &Cond) -> Vec<VarId> {
    let mut out = Vec::new();
    collect_binds(cond, &mut out);
    out
}

fn collect_binds(cond: &Cond, out: &mut Vec<VarId>) {
    match cond {
        Cond::And(items) => items.iter().for_each(|c| collect_binds(c, out)),
        Cond::Or(items) => {
            // Only what every alternative binds.
            let mut sets = items.iter().map(binds);
            if let Some(first) = sets.next() {
                let rest: Vec<Vec<VarId>> = sets.collect();
                out.extend(first.into_iter().filter(|v| rest.iter().all(|s| s.contains(v))));
            }
        }
        Cond::Atom(atom) => out.extend(atom.args.iter().filter_map(var)),
        Cond::Equal(a, b) => out.extend([a, b].into_iter().filter_map(var)),
        Cond::Assign(v, _, _) => out.push(*v),
        Cond::Not(_) | Cond::Forall(..) | Cond::Test(_) | Cond::Bound(_) => {}
    }
}

fn var(t: &Term) -> Option<VarId> {
    match t {
        Term::Var(v) => Some(*v),
        _ => None,
    }
}

/// Per task, per parameter: may EXPLAIN leave it unknown? (A least fixed point: a
/// parameter is unknown only if it is ignorable, or the file is read leniently, and no child
/// or precondition fixes it.)
pub fn may_be_unknown(domain: &Domain) -> Vec<Vec<bool>> {
    let lenient = domain.language.lenient_parameters();
    let mut unknown: Vec<Vec<bool>> = domain.tasks.iter().map(|t| vec![false; t.arity]).collect();
    loop {
        let mut changed = false;
        for method in &domain.methods {
            for branch in &method.branches {
                let mut fixed = binds(&branch.pre);
                fixed.extend(fixed_by_children(branch, &unknown));
                for (i, t) in method.head.iter().enumerate() {
                    if let Term::Var(v) = t
                        && !fixed.contains(v)
                        && (lenient || method.vars.is_ignorable(*v))
                        && !unknown[method.task.index()][i]
                    {
                        unknown[method.task.index()][i] = true;
                        changed = true;
                    }
                }
            }
        }
        if !changed {
            return unknown;
        }
    }
}

/// Variables passed to children at positions that are never unknown.
fn fixed_by_children(branch: &Branch, unknown: &[Vec<bool>]) -> Vec<VarId> {
    let mut fixed = Vec::new();
    for child in branch.subtasks.tasks() {
        for (j, a) in child.args.iter().enumerate() {
            if let Term::Var(v) = a
                && !unknown[child.task.index()][j]
            {
                fixed.push(*v);
            }
        }
    }
    fixed
}

/// How a branch's head parameters are learnt, and which non-ignorable ones nothing fixes.
pub struct ParamsReport {
    /// The classification.
    pub params: BranchParams,
    /// Non-ignorable parameters nothing fixes (compile errors for EXPLAIN).
    pub missing: Vec<VarId>,
    /// Non-ignorable parameters nothing fixes, left unknown since the file is read leniently.
    pub lenient: Vec<VarId>,
}

/// Classifies a branch's head parameters. With `lenient` (files read as they are), a
/// parameter nothing fixes is unknown, like an ignorable one, and is reported in `lenient`.
pub fn branch_params(method: &Method, branch: &Branch, unknown: &[Vec<bool>], lenient: bool) -> ParamsReport {
    let pre = binds(&branch.pre);
    let by_children = fixed_by_children(branch, unknown);
    let mut report = ParamsReport { params: BranchParams::default(), missing: Vec::new(), lenient: Vec::new() };
    let mut seen = Vec::new();
    for t in method.head.iter() {
        let Term::Var(v) = t else { continue };
        if seen.contains(v) {
            continue;
        }
        seen.push(*v);
        if by_children.contains(v) {
            report.params.from_children.push(*v);
        } else if pre.contains(v) {
            report.params.from_precondition.push(*v);
        } else if method.vars.is_ignorable(*v) {
            report.params.unknown.push(*v);
        } else if lenient {
            report.params.unknown.push(*v);
            report.lenient.push(*v);
        } else {
            report.missing.push(*v);
        }
    }
    report
}
