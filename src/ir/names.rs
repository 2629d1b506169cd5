//! The names a domain's tasks, methods and objects have in HDDL, for plans in the IPC format
//! and for `htnc export hddl`, so that a plan htnc writes verifies against the domain it
//! exports.
//!
//! An HDDL file keeps its own spelling. For SHOP's languages a primitive task loses its `!`,
//! and each branch is named by its label when no earlier branch has it, else by
//! `TASK-LABEL` (an unlabelled branch by `TASK-M-B`), made unique with a number. HDDL names
//! start with a letter and hold letters, digits, `-` and `_`: a name that is not one is
//! reported, never rewritten.

use rustc_hash::{FxHashMap, FxHashSet};

use super::{Domain, MethodId, Problem, TaskId, Value};

/// HDDL names of one domain's tasks and branches.
#[derive(Clone, Debug)]
pub struct HddlNames {
    tasks: Vec<String>,
    /// Per method, per branch.
    branches: Vec<Vec<String>>,
}

/// Whether a name is an HDDL name.
pub fn is_hddl_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
}

impl HddlNames {
    /// The names of a domain's tasks and branches.
    pub fn of(domain: &Domain) -> HddlNames {
        let tasks = (0..domain.tasks.len())
            .map(|t| {
                let name = domain.task_spelling(TaskId(t as u32));
                name.strip_prefix('!').unwrap_or(&name).to_string()
            })
            .collect::<Vec<_>>();
        let mut taken: FxHashSet<String> = FxHashSet::default();
        let mut branches = Vec::with_capacity(domain.methods.len());
        for (m, method) in domain.methods.iter().enumerate() {
            let task = &tasks[method.task.index()];
            let nth = domain.methods_of(method.task).iter().position(|&x| x.index() == m).unwrap_or(0) + 1;
            let mut names = Vec::with_capacity(method.branches.len());
            for (b, branch) in method.branches.iter().enumerate() {
                let label = branch
                    .label
                    .map(|l| domain.spelling.methods.get(&l).map_or_else(|| l.as_str().to_string(), |s| s.to_string()));
                let mut name = label.clone().unwrap_or_else(|| format!("{task}-{nth}-{}", b + 1));
                if taken.contains(&name.to_lowercase()) && label.is_some() {
                    name = format!("{task}-{name}");
                }
                let base = name.clone();
                let mut k = 2;
                while taken.contains(&name.to_lowercase()) {
                    name = format!("{base}-{k}");
                    k += 1;
                }
                taken.insert(name.to_lowercase());
                names.push(name);
            }
            branches.push(names);
        }
        HddlNames { tasks, branches }
    }

    /// A task's name.
    pub fn task(&self, task: TaskId) -> &str {
        &self.tasks[task.index()]
    }

    /// A branch's method name.
    pub fn branch(&self, method: MethodId, branch: usize) -> &str {
        &self.branches[method.index()][branch]
    }

    /// Pairs of tasks that would share one HDDL name (`!go` and `go`).
    pub fn clashes(&self) -> Vec<(TaskId, TaskId)> {
        let mut first: FxHashMap<String, TaskId> = FxHashMap::default();
        let mut out = Vec::new();
        for (t, name) in self.tasks.iter().enumerate() {
            let id = TaskId(t as u32);
            match first.get(&name.to_lowercase()) {
                Some(&other) => out.push((other, id)),
                None => {
                    first.insert(name.to_lowercase(), id);
                }
            }
        }
        out
    }
}

/// How a value is written as an argument in HDDL: a symbol in the file's spelling; `None` for a
/// value that is not a symbol with an HDDL name (numbers, lists, matrices, poses).
pub fn object_name(domain: &Domain, problem: Option<&Problem>, v: &Value) -> Option<String> {
    let Value::Sym(s) = v else { return None };
    let spelled = problem
        .and_then(|p| p.spelling.get(s))
        .or_else(|| domain.spelling.objects.get(s))
        .map_or_else(|| s.as_str().into_cow(), |w| (**w).into());
    is_hddl_name(&spelled).then(|| spelled.into_owned())
}
