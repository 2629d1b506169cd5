//! Deterministic dumps of the two compiled tables, as text and as JSON.

use serde::Serialize;

use crate::causes::Causes;
use crate::ir::print::Printer;
use crate::ir::{Domain, TaskKind, Term, VarId, Vars};

/// The planner table as text.
pub fn planner_text(domain: &Domain) -> String {
    let primitive = domain.tasks.iter().filter(|t| matches!(t.kind, TaskKind::Primitive(_))).count();
    let mut out = format!(
        ";; planner table of `{}`: {} tasks ({} primitive, {} compound), {} methods, {} axioms\n",
        domain.name,
        domain.tasks.len(),
        primitive,
        domain.tasks.len() - primitive,
        domain.methods.len(),
        domain.axioms.len()
    );
    for task in &domain.tasks {
        out.push('\n');
        match &task.kind {
            TaskKind::Primitive(op) => {
                let op = &domain.operators[op.index()];
                let p = Printer { domain, vars: &op.vars };
                out.push_str(&format!("{} operator\n", head(&p, task.name, &op.head)));
                out.push_str(&format!("  pre    {}\n", p.cond(&op.pre)));
                out.push_str(&format!(
                    "  delete ({})\n",
                    op.delete.iter().map(|a| p.cond(&crate::ir::Cond::Atom(a.clone()))).collect::<Vec<_>>().join(" ")
                ));
                out.push_str(&format!(
                    "  add    ({})\n",
                    op.add.iter().map(|a| p.cond(&crate::ir::Cond::Atom(a.clone()))).collect::<Vec<_>>().join(" ")
                ));
                out.push_str(&format!("  cost   {}\n", p.term(&op.cost)));
            }
            TaskKind::Compound(methods) => {
                out.push_str(&format!(
                    "({}) {} method{}\n",
                    name_with_arity(task.name, task.arity),
                    methods.len(),
                    if methods.len() == 1 { "" } else { "s" }
                ));
                for (i, &m) in methods.iter().enumerate() {
                    let method = &domain.methods[m.index()];
                    let p = Printer { domain, vars: &method.vars };
                    out.push_str(&format!("  method {} {}\n", i + 1, head(&p, task.name, &method.head)));
                    for (b, branch) in method.branches.iter().enumerate() {
                        out.push_str(&format!("    branch {}\n", domain.branch_label(m, b)));
                        out.push_str(&format!("      pre      {}\n", p.cond(&branch.pre)));
                        out.push_str(&format!("      subtasks {}\n", p.network(&branch.subtasks)));
                    }
                }
            }
        }
    }
    if !domain.axioms.is_empty() {
        out.push_str("\naxioms\n");
        for ax in &domain.axioms {
            let p = Printer { domain, vars: &ax.vars };
            out.push_str(&format!("  {}\n", head(&p, domain.predicates[ax.pred.index()].name, &ax.head)));
            for (i, (label, tail)) in ax.branches.iter().enumerate() {
                let label = label.map_or_else(|| (i + 1).to_string(), |l| l.to_string());
                out.push_str(&format!("    {label}: {}\n", p.cond(tail)));
            }
        }
    }
    out
}

fn name_with_arity(name: crate::ir::Symbol, arity: usize) -> String {
    format!("{name}/{arity}")
}

fn head(p: &Printer<'_>, name: crate::ir::Symbol, args: &[Term]) -> String {
    let mut s = format!("({name}");
    for a in args {
        s.push(' ');
        s.push_str(&p.term(a));
    }
    s.push(')');
    s
}

fn var_list(vars: &Vars, ids: &[VarId]) -> String {
    if ids.is_empty() {
        return "-".to_string();
    }
    ids.iter().map(|v| format!("?{}", vars.names[v.0 as usize])).collect::<Vec<_>>().join(" ")
}

/// The CAUSES table as text.
pub fn causes_text(domain: &Domain, causes: &Causes) -> String {
    let nullable: Vec<String> =
        domain.tasks.iter().enumerate().filter(|(i, _)| causes.nullable[*i]).map(|(_, t)| t.name.to_string()).collect();
    let mut out = format!(
        ";; CAUSES of `{}`: {} child sequences, {} entries, M = {}\n;; nullable tasks: {}\n",
        domain.name,
        causes.by_children.len(),
        causes.entries.len(),
        causes.max_len,
        if nullable.is_empty() { "(none)".to_string() } else { nullable.join(" ") }
    );
    for (key, ids) in &causes.by_children {
        let names: Vec<String> = key.iter().map(|t| domain.tasks[t.index()].name.to_string()).collect();
        out.push_str(&format!("\n<{}>\n", names.join(" ")));
        for &id in ids {
            let e = &causes.entries[id as usize];
            let method = &domain.methods[e.method.index()];
            let p = Printer { domain, vars: &method.vars };
            let params = &causes.params[e.method.index()][e.branch];
            out.push_str(&format!(
                "  {} by {}\n",
                head(&p, domain.tasks[e.parent.index()].name, &method.head),
                domain.branch_label(e.method, e.branch)
            ));
            out.push_str(&format!(
                "    children  {}\n",
                e.children.iter().map(|c| p.task(c)).collect::<Vec<_>>().join(" ")
            ));
            if !e.elided.is_empty() {
                let elided: Vec<String> = e.elided.iter().map(|(at, t)| format!("{}@{at}", p.task(t))).collect();
                out.push_str(&format!("    empty     {}\n", elided.join(" ")));
            }
            out.push_str(&format!(
                "    params    children: {}; precondition: {}; unknown: {}\n",
                var_list(&method.vars, &params.from_children),
                var_list(&method.vars, &params.from_precondition),
                var_list(&method.vars, &params.unknown)
            ));
        }
    }
    out
}

/// The planner table as JSON.
#[derive(Serialize)]
pub struct PlannerJson {
    domain: String,
    tasks: Vec<TaskJson>,
    axioms: Vec<AxiomJson>,
}

#[derive(Serialize)]
struct TaskJson {
    name: String,
    arity: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    operator: Option<OperatorJson>,
    #[serde(skip_serializing_if = "Option::is_none")]
    methods: Option<Vec<MethodJson>>,
}

#[derive(Serialize)]
struct OperatorJson {
    head: String,
    pre: String,
    delete: Vec<String>,
    add: Vec<String>,
    cost: String,
}

#[derive(Serialize)]
struct MethodJson {
    head: String,
    branches: Vec<BranchJson>,
}

#[derive(Serialize)]
struct BranchJson {
    label: String,
    pre: String,
    subtasks: String,
}

#[derive(Serialize)]
struct AxiomJson {
    head: String,
    branches: Vec<String>,
}

/// Builds the JSON form of the planner table.
pub fn planner_json(domain: &Domain) -> PlannerJson {
    let tasks = domain
        .tasks
        .iter()
        .map(|task| match &task.kind {
            TaskKind::Primitive(op) => {
                let op = &domain.operators[op.index()];
                let p = Printer { domain, vars: &op.vars };
                let atoms = |atoms: &[crate::ir::Atom]| {
                    atoms.iter().map(|a| p.cond(&crate::ir::Cond::Atom(a.clone()))).collect()
                };
                TaskJson {
                    name: task.name.to_string(),
                    arity: task.arity,
                    operator: Some(OperatorJson {
                        head: head(&p, task.name, &op.head),
                        pre: p.cond(&op.pre),
                        delete: atoms(&op.delete),
                        add: atoms(&op.add),
                        cost: p.term(&op.cost),
                    }),
                    methods: None,
                }
            }
            TaskKind::Compound(methods) => TaskJson {
                name: task.name.to_string(),
                arity: task.arity,
                operator: None,
                methods: Some(
                    methods
                        .iter()
                        .map(|&m| {
                            let method = &domain.methods[m.index()];
                            let p = Printer { domain, vars: &method.vars };
                            MethodJson {
                                head: head(&p, task.name, &method.head),
                                branches: method
                                    .branches
                                    .iter()
                                    .enumerate()
                                    .map(|(b, br)| BranchJson {
                                        label: domain.branch_label(m, b),
                                        pre: p.cond(&br.pre),
                                        subtasks: p.network(&br.subtasks),
                                    })
                                    .collect(),
                            }
                        })
                        .collect(),
                ),
            },
        })
        .collect();
    let axioms = domain
        .axioms
        .iter()
        .map(|ax| {
            let p = Printer { domain, vars: &ax.vars };
            AxiomJson {
                head: head(&p, domain.predicates[ax.pred.index()].name, &ax.head),
                branches: ax.branches.iter().map(|(_, c)| p.cond(c)).collect(),
            }
        })
        .collect();
    PlannerJson { domain: domain.name.to_string(), tasks, axioms }
}

/// The CAUSES table as JSON.
#[derive(Serialize)]
pub struct CausesJson {
    domain: String,
    #[serde(rename = "M")]
    max_len: usize,
    nullable: Vec<String>,
    sequences: Vec<SequenceJson>,
}

#[derive(Serialize)]
struct SequenceJson {
    children: Vec<String>,
    causes: Vec<EntryJson>,
}

#[derive(Serialize)]
struct EntryJson {
    parent: String,
    branch: String,
    children: Vec<String>,
    empty: Vec<(String, usize)>,
    from_children: Vec<String>,
    from_precondition: Vec<String>,
    unknown: Vec<String>,
}

/// Builds the JSON form of the CAUSES table.
pub fn causes_json(domain: &Domain, causes: &Causes) -> CausesJson {
    let names = |vars: &Vars, ids: &[VarId]| ids.iter().map(|v| format!("?{}", vars.names[v.0 as usize])).collect();
    CausesJson {
        domain: domain.name.to_string(),
        max_len: causes.max_len,
        nullable: domain
            .tasks
            .iter()
            .enumerate()
            .filter(|(i, _)| causes.nullable[*i])
            .map(|(_, t)| t.name.to_string())
            .collect(),
        sequences: causes
            .by_children
            .iter()
            .map(|(key, ids)| SequenceJson {
                children: key.iter().map(|t| domain.tasks[t.index()].name.to_string()).collect(),
                causes: ids
                    .iter()
                    .map(|&id| {
                        let e = &causes.entries[id as usize];
                        let method = &domain.methods[e.method.index()];
                        let p = Printer { domain, vars: &method.vars };
                        let params = &causes.params[e.method.index()][e.branch];
                        EntryJson {
                            parent: head(&p, domain.tasks[e.parent.index()].name, &method.head),
                            branch: domain.branch_label(e.method, e.branch),
                            children: e.children.iter().map(|c| p.task(c)).collect(),
                            empty: e.elided.iter().map(|(at, t)| (p.task(t), *at)).collect(),
                            from_children: names(&method.vars, &params.from_children),
                            from_precondition: names(&method.vars, &params.from_precondition),
                            unknown: names(&method.vars, &params.unknown),
                        }
                    })
                    .collect(),
            })
            .collect(),
    }
}
