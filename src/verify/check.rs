//! Names and structure: every line resolved to a ground task of the domain, and the lines one
//! tree per task of the problem's network.

use rustc_hash::{FxHashMap, FxHashSet};

use super::{Arg, Hierarchy, Line, Violation, replay};
use crate::ir::names::{HddlNames, object_name};
use crate::ir::{Domain, GroundTask, Problem, Symbol, TaskId, TaskKind, Value};
use crate::source::{Language, TYPE_PREDICATE, canonical};

/// The plan's lines as trees: each line's children (line indices) and its action position.
pub(super) struct Forest {
    /// The problem's tasks, in the order the root line lists them.
    pub roots: Vec<usize>,
    /// Per line, the lines of its subtasks in the order listed.
    pub children: Vec<Vec<usize>>,
    /// Per line, its position in the plan when it is an action.
    pub position: Vec<Option<usize>>,
}

/// Every violation of validity of one plan (none: valid). Unreadable lines are reported
/// first, and make the rest unknowable.
pub fn verify(domain: &Domain, problem: &Problem, plan: &Hierarchy) -> Vec<Violation> {
    if !plan.violations.is_empty() {
        return plan.violations.clone();
    }
    let mut out = Vec::new();
    let names = HddlNames::of(domain);
    let Some(forest) = structure(plan, &mut out) else { return out };
    let resolver = Resolver::new(domain, problem, plan.strict, &names);
    let top = top_line(plan);
    let mut tasks = Vec::with_capacity(plan.lines.len());
    for (i, line) in plan.lines.iter().enumerate() {
        if Some(i) == top {
            tasks.push(GroundTask { task: TaskId(u32::MAX), args: Box::new([]) });
            continue;
        }
        match resolver.task(line) {
            Ok(t) => tasks.push(t),
            Err(message) => {
                out.push(Violation { line: line.line, message });
                tasks.push(GroundTask { task: TaskId(u32::MAX), args: Box::new([]) });
            }
        }
    }
    if out.is_empty() {
        replay::check(domain, problem, plan, &tasks, &forest, &names, &mut out);
    }
    out
}

/// The line of an artificial `__top` task decomposed by `__top_method` that the root line
/// lists alone (a convention of the format: its subtasks are the problem's tasks).
fn top_line(plan: &Hierarchy) -> Option<usize> {
    let (roots, _) = plan.roots.as_ref()?;
    let [only] = roots[..] else { return None };
    plan.lines.iter().position(|l| {
        l.id == only && l.name == "__top" && l.decomposition.as_ref().is_some_and(|d| d.method == "__top_method")
    })
}

/// Ids resolved to lines; every line reached exactly once from the roots.
fn structure(plan: &Hierarchy, out: &mut Vec<Violation>) -> Option<Forest> {
    let mut by_id: FxHashMap<usize, usize> = FxHashMap::default();
    for (i, l) in plan.lines.iter().enumerate() {
        if let Some(&first) = by_id.get(&l.id) {
            let message = format!("id {} is used twice (first on line {})", l.id, plan.lines[first].line);
            out.push(Violation { line: l.line, message });
        } else {
            by_id.insert(l.id, i);
        }
    }
    let Some((root_ids, root_line)) = &plan.roots else {
        out.push(Violation { line: plan.start, message: "the plan has no `root` line".into() });
        return None;
    };
    let top = top_line(plan);
    let root_ids = match top {
        Some(t) => plan.lines[t].decomposition.as_ref().map(|d| d.subtasks.clone()).unwrap_or_default(),
        None => root_ids.clone(),
    };
    let resolve = |id: usize, at: usize, out: &mut Vec<Violation>| match by_id.get(&id) {
        Some(&i) => Some(i),
        None => {
            out.push(Violation { line: at, message: format!("task {id} is listed, but no line describes it") });
            None
        }
    };
    let root_at = top.map_or(*root_line, |t| plan.lines[t].line);
    let roots: Vec<usize> = root_ids.iter().filter_map(|&id| resolve(id, root_at, out)).collect();
    let mut children = vec![Vec::new(); plan.lines.len()];
    for (i, l) in plan.lines.iter().enumerate() {
        if let Some(d) = &l.decomposition
            && Some(i) != top
        {
            children[i] = d.subtasks.iter().filter_map(|&id| resolve(id, l.line, out)).collect();
        }
    }
    // Each line reached once: a second parent (or a cycle) is a violation.
    let mut parent: Vec<Option<usize>> = vec![None; plan.lines.len()];
    let mut reached = vec![false; plan.lines.len()];
    let mut stack: Vec<(usize, Option<usize>)> = roots.iter().rev().map(|&r| (r, None)).collect();
    while let Some((i, from)) = stack.pop() {
        if reached[i] {
            let twice = match (parent[i], from) {
                (Some(a), Some(b)) => format!("the subtasks of tasks {} and {}", plan.lines[a].id, plan.lines[b].id),
                _ => "the root line and the subtasks of a task".to_string(),
            };
            let message = format!("task {} is listed twice: among {twice}", plan.lines[i].id);
            out.push(Violation { line: plan.lines[i].line, message });
            continue;
        }
        reached[i] = true;
        parent[i] = from;
        stack.extend(children[i].iter().rev().map(|&c| (c, Some(i))));
    }
    for (i, l) in plan.lines.iter().enumerate() {
        // A line whose id an earlier line took is reported as such already.
        if !reached[i] && Some(i) != top && by_id.get(&l.id) == Some(&i) {
            let message = format!("task {} is not part of the hierarchy: no method and no root lists it", l.id);
            out.push(Violation { line: l.line, message });
        }
    }
    let mut position = vec![None; plan.lines.len()];
    for (k, &a) in plan.actions.iter().enumerate() {
        position[a] = Some(k);
    }
    out.is_empty().then_some(Forest { roots, children, position })
}

/// Resolves names as written to the domain's tasks and the problem's objects.
struct Resolver<'a> {
    domain: &'a Domain,
    problem: &'a Problem,
    names: &'a HddlNames,
    /// Whether spelling must match exactly (the IPC format of an HDDL domain).
    strict: bool,
    /// For HDDL, the objects the problem and domain declare.
    objects: FxHashSet<Symbol>,
}

impl<'a> Resolver<'a> {
    fn new(domain: &'a Domain, problem: &'a Problem, strict: bool, names: &'a HddlNames) -> Self {
        let hddl = domain.language == Language::Hddl;
        let ty = Symbol::intern(TYPE_PREDICATE);
        let objects = problem
            .facts
            .iter()
            .filter(|f| hddl && f.pred == ty)
            .filter_map(|f| match f.args.first() {
                Some(Value::Sym(s)) => Some(*s),
                _ => None,
            })
            .collect();
        Resolver { domain, problem, names, strict: strict && hddl, objects }
    }

    fn task(&self, line: &Line) -> Result<GroundTask, String> {
        let task = self.task_id(&line.name)?;
        let def = &self.domain.tasks[task.index()];
        let name = self.names.task(task);
        match (&def.kind, &line.decomposition) {
            (TaskKind::Primitive(_), Some(_)) => return Err(format!("`{name}` is an action: it has no methods")),
            (TaskKind::Compound(_), None) => {
                return Err(format!(
                    "`{name}` is a compound task: its line must say how it is decomposed (`-> METHOD …`)"
                ));
            }
            _ => {}
        }
        if def.arity != line.args.len() {
            return Err(format!("`{name}` takes {} argument(s), {} given", def.arity, line.args.len()));
        }
        let args = line.args.iter().map(|a| self.arg(a)).collect::<Result<Box<[Value]>, String>>()?;
        Ok(GroundTask { task, args })
    }

    fn task_id(&self, written: &str) -> Result<TaskId, String> {
        let wanted = canonical(written);
        let ids = (0..self.domain.tasks.len()).map(|t| TaskId(t as u32));
        let mut loose = None;
        for t in ids {
            let hddl = self.names.task(t);
            if hddl == written {
                return Ok(t);
            }
            if canonical(hddl) == wanted || *self.domain.tasks[t.index()].name.as_str() == *wanted {
                loose.get_or_insert(t);
            }
        }
        match loose {
            Some(t) if self.strict => Err(format!(
                "`{written}` is spelled `{}` in the domain; names in the IPC format are case-sensitive",
                self.names.task(t)
            )),
            Some(t) => Ok(t),
            None => {
                let all = (0..self.domain.tasks.len()).map(|t| self.names.task(TaskId(t as u32)));
                let hint = crate::suggest::closest(written, all).map(|s| format!(" (did you mean `{s}`?)"));
                Err(format!("`{written}` is not a task of the domain{}", hint.unwrap_or_default()))
            }
        }
    }

    fn arg(&self, arg: &Arg) -> Result<Value, String> {
        let written = match arg {
            Arg::Value(v) => return Ok(v.clone()),
            Arg::Text(w) => w,
        };
        if self.domain.language != Language::Hddl {
            if let Ok(i) = written.parse::<i64>() {
                return Ok(Value::Int(i));
            }
            if let Ok(f) = written.parse::<f64>()
                && f.is_finite()
            {
                return Ok(Value::Float(f));
            }
            return Ok(Value::Sym(Symbol::intern_canonical(written)));
        }
        let v = Value::Sym(Symbol::intern_canonical(written));
        let Value::Sym(s) = v else { unreachable!("a symbol") };
        if !self.objects.contains(&s) {
            return Err(format!("`{written}` is not an object of the problem or a constant of the domain"));
        }
        match object_name(self.domain, Some(self.problem), &v) {
            Some(spelled) if self.strict && spelled != *written => Err(format!(
                "`{written}` is spelled `{spelled}` in the problem; names in the IPC format are case-sensitive"
            )),
            _ => Ok(v),
        }
    }
}
