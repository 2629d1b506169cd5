//! Causal probabilities: a method-choice model and the total probability of every covering
//! tree of every node, summed exactly over the table.
//!
//! A tree's probability is the prior of its root's task times, for each of its nodes with
//! children, the probability that its task is refined by the branch that produced them. The
//! children an entry elides (empty decompositions) and the subtasks an unfinished tree has not
//! done yet are not scored: nothing was observed of them. A node's *inside* probability is the
//! sum over its trees; a derivation's children have fewer leaves than their parent unless the
//! derivation has one child, so nodes are done by leaf count, and single-child derivations
//! among nodes over the same leaves (which may form cycles: `a` causes `b` causes `a`) are
//! summed over the trees in which no node repeats on a path.

use rustc_hash::FxHashMap;

use super::table::{Node, NodeId, Table};
use crate::causes::Causes;
use crate::ir::Domain;

/// The method-choice model.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// Per task: the prior probability that it is a top-level goal.
    pub goal: Vec<f64>,
    /// Per method, per branch: the probability that its task is refined by that branch.
    pub branch: Vec<Vec<f64>>,
}

impl Model {
    /// Every task equally likely as a goal; each task's branches (over all its methods)
    /// equally likely.
    pub fn uniform(domain: &Domain) -> Model {
        let goal = vec![1.0 / domain.tasks.len().max(1) as f64; domain.tasks.len()];
        let branch = domain
            .methods
            .iter()
            .map(|m| {
                let of_task =
                    domain.methods_of(m.task).iter().map(|&o| domain.methods[o.index()].branches.len()).sum::<usize>();
                vec![1.0 / of_task.max(1) as f64; m.branches.len()]
            })
            .collect();
        Model { goal, branch }
    }

    /// The weight of a node as a root: its task's prior times its inside probability.
    pub fn root_weight(&self, table: &Table, inside: &[f64], id: NodeId) -> f64 {
        self.goal[table.node(id).intention.task.index()] * inside[id as usize]
    }
}

/// Every node's inside probability.
pub fn inside(table: &Table, causes: &Causes, model: &Model) -> Vec<f64> {
    let p = |entry: u32| {
        let e = &causes.entries[entry as usize];
        model.branch[e.method.index()][e.branch]
    };
    let mut order: Vec<NodeId> = (0..table.nodes.len() as NodeId).collect();
    // Fewer leaves first; nodes over the same leaves next to each other.
    order.sort_by(|&a, &b| {
        let (x, y) = (table.node(a), table.node(b));
        (leaf_count(x), leaves_key(x), a).cmp(&(leaf_count(y), leaves_key(y), b))
    });
    let mut value = vec![0.0; table.nodes.len()];
    let mut i = 0;
    while i < order.len() {
        // One group: nodes over the same leaves, linked by single-child derivations.
        let key = leaves_key(table.node(order[i]));
        let mut end = i + 1;
        while end < order.len() && leaves_key(table.node(order[end])) == key {
            end += 1;
        }
        let group = &order[i..end];
        // What each node gets from derivations with several children (all done) or as an
        // observation; then the single-child derivations within the group.
        let mut base: FxHashMap<NodeId, f64> = FxHashMap::default();
        let mut unary: FxHashMap<NodeId, Vec<(NodeId, f64)>> = FxHashMap::default();
        for &id in group {
            let node = table.node(id);
            let mut b = if node.derivations.is_empty() { 1.0 } else { 0.0 };
            for d in &node.derivations {
                if d.children.len() == 1 && leaves_key(table.node(d.children[0])) == key {
                    unary.entry(id).or_default().push((d.children[0], p(d.entry)));
                } else {
                    b += p(d.entry) * d.children.iter().map(|&c| value[c as usize]).product::<f64>();
                }
            }
            base.insert(id, b);
        }
        if unary.is_empty() {
            for &id in group {
                value[id as usize] = base[&id];
            }
        } else if let Some(topo) = topological(group, &unary) {
            // No cycle: every tree is a simple path already; sum children before parents.
            for &id in topo.iter().rev() {
                let via: f64 =
                    unary.get(&id).map_or(0.0, |next| next.iter().map(|&(c, p)| p * value[c as usize]).sum());
                value[id as usize] = base[&id] + via;
            }
        } else {
            for &id in group {
                value[id as usize] = simple_paths(id, &base, &unary, &mut Vec::new());
            }
        }
        i = end;
    }
    value
}

/// The inside probability of `id` over trees in which no node of its group repeats on a path.
/// Groups are a handful of nodes: the sum is taken path by path.
fn simple_paths(
    id: NodeId,
    base: &FxHashMap<NodeId, f64>,
    unary: &FxHashMap<NodeId, Vec<(NodeId, f64)>>,
    path: &mut Vec<NodeId>,
) -> f64 {
    let mut total = base.get(&id).copied().unwrap_or(0.0);
    let Some(next) = unary.get(&id) else { return total };
    path.push(id);
    for &(child, p) in next {
        if !path.contains(&child) {
            total += p * simple_paths(child, base, unary, path);
        }
    }
    path.pop();
    total
}

/// The group's nodes, parents before the children they derive from, if no cycle links them.
fn topological(group: &[NodeId], unary: &FxHashMap<NodeId, Vec<(NodeId, f64)>>) -> Option<Vec<NodeId>> {
    let mut indegree: FxHashMap<NodeId, usize> = group.iter().map(|&id| (id, 0)).collect();
    for next in unary.values() {
        for (c, _) in next {
            *indegree.get_mut(c)? += 1;
        }
    }
    let mut ready: Vec<NodeId> = group.iter().copied().filter(|id| indegree[id] == 0).collect();
    let mut out = Vec::with_capacity(group.len());
    while let Some(id) = ready.pop() {
        out.push(id);
        for (c, _) in unary.get(&id).map_or(&[][..], |v| v.as_slice()) {
            let d = indegree.get_mut(c)?;
            *d -= 1;
            if *d == 0 {
                ready.push(*c);
            }
        }
    }
    (out.len() == group.len()).then_some(out)
}

fn leaf_count(node: &Node) -> u32 {
    match &node.leaves {
        None => node.end - node.start,
        Some(bits) => bits.iter().map(|b| b.count_ones()).sum(),
    }
}

/// What makes two nodes cover the same observations.
fn leaves_key(node: &Node) -> (u32, u32, Option<&[u64]>) {
    (node.start, node.end, node.leaves.as_deref())
}
