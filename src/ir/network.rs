//! Task networks: the subtasks of a method (or a problem) and the ordering constraints among
//! them, a strict partial order.
//!
//! SHOP2's nested `(:ordered …)` / `(:unordered …)` lists are series-parallel orders and are
//! compiled into this form; HDDL's `:ordering` constraints may be any partial order. The
//! constraints are kept as their transitive reduction (the immediate "before" pairs), which is
//! what the planner's agenda counts, and the series-parallel shape is recovered for printing.

use super::TaskTemplate;

/// A task network.
#[derive(Clone, Debug)]
pub struct Network {
    tasks: Box<[TaskTemplate]>,
    /// Immediate constraints `(before, after)`, sorted: the transitive reduction.
    edges: Box<[(u32, u32)]>,
    /// Per task, the range of its successors in `edges`.
    succ: Box<[std::ops::Range<u32>]>,
}

/// Ordering constraints that contradict each other.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Cycle {
    /// A task on the cycle (index into the network's tasks).
    pub task: usize,
}

/// The series-parallel shape of a network, for printing it the way SHOP2 writes networks.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Shape {
    /// One task (an index).
    Task(usize),
    /// Left to right.
    Ordered(Vec<Shape>),
    /// In any order, interleaved or not.
    Unordered(Vec<Shape>),
}

/// A set of tasks as a bitset.
type Bits = Vec<u64>;

fn bit(bits: &Bits, i: usize) -> bool {
    bits[i / 64] >> (i % 64) & 1 == 1
}

fn set(bits: &mut Bits, i: usize) {
    bits[i / 64] |= 1 << (i % 64);
}

impl Network {
    /// A network of `tasks` with "before" constraints between their indices. Redundant and
    /// repeated constraints are dropped; a cycle is an error.
    pub fn new(tasks: Vec<TaskTemplate>, constraints: &[(usize, usize)]) -> Result<Network, Cycle> {
        let mut direct: Vec<Vec<usize>> = vec![Vec::new(); tasks.len()];
        for &(a, b) in constraints {
            if a == b {
                return Err(Cycle { task: a });
            }
            direct[a].push(b);
        }
        let order = topological(&direct).ok_or_else(|| Cycle { task: first_on_cycle(&direct) })?;
        Ok(Network::reduce(tasks, &direct, &order))
    }

    /// A network whose constraints all point forward (`before < after`), as SHOP2's nested
    /// lists give them: acyclic by construction, so declaration order is a topological one.
    pub fn forward(tasks: Vec<TaskTemplate>, constraints: &[(usize, usize)]) -> Network {
        let mut direct: Vec<Vec<usize>> = vec![Vec::new(); tasks.len()];
        for &(a, b) in constraints {
            debug_assert!(a < b, "a forward constraint");
            if a < b {
                direct[a].push(b);
            }
        }
        let order: Vec<usize> = (0..tasks.len()).collect();
        Network::reduce(tasks, &direct, &order)
    }

    /// The network of `direct` constraints reduced to the immediate ones, given a topological
    /// order of them.
    fn reduce(tasks: Vec<TaskTemplate>, direct: &[Vec<usize>], order: &[usize]) -> Network {
        let n = tasks.len();
        // reach[i]: the tasks that must come after i, transitively.
        let words = n.div_ceil(64);
        let mut reach: Vec<Bits> = vec![vec![0; words]; n];
        for &i in order.iter().rev() {
            let mut r = vec![0; words];
            for &s in &direct[i] {
                set(&mut r, s);
                r.iter_mut().zip(&reach[s]).for_each(|(x, y)| *x |= y);
            }
            reach[i] = r;
        }
        let mut edges = Vec::new();
        for (i, succs) in direct.iter().enumerate() {
            let mut kept: Vec<usize> = succs.clone();
            kept.sort_unstable();
            kept.dedup();
            let redundant = |j: usize| kept.iter().any(|&k| k != j && bit(&reach[k], j));
            let immediate: Vec<usize> = kept.iter().copied().filter(|&j| !redundant(j)).collect();
            edges.extend(immediate.into_iter().map(|j| (i as u32, j as u32)));
        }
        Network::from_reduced(tasks.into(), edges)
    }

    /// Tasks in the order given, each before the next.
    pub fn sequence(tasks: Vec<TaskTemplate>) -> Network {
        let edges = (1..tasks.len()).map(|i| ((i - 1) as u32, i as u32)).collect();
        Network::from_reduced(tasks.into(), edges)
    }

    fn from_reduced(tasks: Box<[TaskTemplate]>, mut edges: Vec<(u32, u32)>) -> Network {
        edges.sort_unstable();
        let mut succ = vec![0..0; tasks.len()];
        for (k, &(a, _)) in edges.iter().enumerate() {
            let r = &mut succ[a as usize];
            if r.start == r.end {
                *r = k as u32..k as u32;
            }
            r.end = k as u32 + 1;
        }
        Network { tasks, edges: edges.into(), succ: succ.into() }
    }

    /// The subtasks, in declaration order.
    pub fn tasks(&self) -> &[TaskTemplate] {
        &self.tasks
    }

    /// The immediate constraints `(before, after)` as task indices.
    pub fn edges(&self) -> &[(u32, u32)] {
        &self.edges
    }

    /// The tasks that come immediately after task `i`.
    pub fn successors(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        let r = self.succ[i].clone();
        self.edges[r.start as usize..r.end as usize].iter().map(|&(_, b)| b as usize)
    }

    /// Per task, how many tasks come immediately before it.
    pub fn predecessor_counts(&self) -> Vec<u32> {
        let mut counts = vec![0; self.tasks.len()];
        for &(_, b) in self.edges.iter() {
            counts[b as usize] += 1;
        }
        counts
    }

    /// Whether the tasks must be done exactly in declaration order.
    pub fn is_sequence(&self) -> bool {
        self.edges.len() + 1 == self.tasks.len().max(1)
            && self.edges.iter().enumerate().all(|(i, &(a, b))| a as usize == i && b as usize == i + 1)
    }

    /// The one order of the tasks the constraints allow, when they order every pair (a total
    /// order, whatever the declaration order); `None` otherwise.
    pub fn total_order(&self) -> Option<Vec<usize>> {
        let mut preds = self.predecessor_counts();
        let mut ready: Vec<usize> = (0..self.tasks.len()).filter(|&i| preds[i] == 0).collect();
        let mut order = Vec::with_capacity(self.tasks.len());
        while let Some(i) = ready.pop() {
            if !ready.is_empty() {
                return None;
            }
            order.push(i);
            for s in self.successors(i) {
                preds[s] -= 1;
                if preds[s] == 0 {
                    ready.push(s);
                }
            }
        }
        Some(order)
    }

    /// Every total order of the tasks that respects the constraints, up to `limit` orders, in
    /// lexicographic order of positions (the first is the declaration order when it is
    /// allowed). Returns the orders and whether the limit cut any off.
    pub fn linearizations(&self, limit: usize) -> (Vec<Vec<usize>>, bool) {
        let mut preds = self.predecessor_counts();
        let mut orders = Vec::new();
        let mut current = Vec::with_capacity(self.tasks.len());
        let mut cut = false;
        self.extend(&mut preds, &mut current, &mut orders, limit, &mut cut);
        (orders, cut)
    }

    fn extend(
        &self,
        preds: &mut [u32],
        current: &mut Vec<usize>,
        orders: &mut Vec<Vec<usize>>,
        limit: usize,
        cut: &mut bool,
    ) {
        if current.len() == self.tasks.len() {
            if orders.len() == limit {
                *cut = true;
            } else {
                orders.push(current.clone());
            }
            return;
        }
        for i in 0..self.tasks.len() {
            if *cut {
                return;
            }
            if preds[i] != 0 || current.contains(&i) {
                continue;
            }
            current.push(i);
            self.successors(i).for_each(|s| preds[s] -= 1);
            self.extend(preds, current, orders, limit, cut);
            self.successors(i).for_each(|s| preds[s] += 1);
            current.pop();
        }
    }

    /// The series-parallel shape of the network, if it has one (every SHOP2 network does).
    pub fn shape(&self) -> Option<Shape> {
        let all: Vec<usize> = (0..self.tasks.len()).collect();
        shape_of(&all, &self.after()?)
    }

    /// The order itself, transitively closed: whether task `a` must come before task `b`.
    pub fn precedence(&self) -> Precedence {
        Precedence(self.after().unwrap_or_default())
    }

    /// Per task, the tasks that must come after it (transitively); `None` on a cycle, which a
    /// constructed network never has.
    fn after(&self) -> Option<Vec<Bits>> {
        let n = self.tasks.len();
        let words = n.div_ceil(64);
        let mut after: Vec<Bits> = vec![vec![0; words]; n];
        let order = topological(&(0..n).map(|i| self.successors(i).collect()).collect::<Vec<_>>())?;
        for &i in order.iter().rev() {
            let succs: Vec<usize> = self.successors(i).collect();
            for s in succs {
                set(&mut after[i], s);
                let (a, b) = (after[s].clone(), &mut after[i]);
                b.iter_mut().zip(a).for_each(|(x, y)| *x |= y);
            }
        }
        Some(after)
    }
}

/// A network's order, transitively closed.
#[derive(Clone, Debug)]
pub struct Precedence(Vec<Bits>);

impl Precedence {
    /// Whether task `a` must come before task `b`.
    pub fn before(&self, a: usize, b: usize) -> bool {
        bit(&self.0[a], b)
    }

    /// Whether neither task must come before the other.
    pub fn unordered(&self, a: usize, b: usize) -> bool {
        a != b && !self.before(a, b) && !self.before(b, a)
    }
}

/// A topological order (smallest index first among the available), or `None` on a cycle.
fn topological(direct: &[Vec<usize>]) -> Option<Vec<usize>> {
    let n = direct.len();
    let mut preds = vec![0usize; n];
    direct.iter().flatten().for_each(|&b| preds[b] += 1);
    let mut ready: std::collections::BTreeSet<usize> = (0..n).filter(|&i| preds[i] == 0).collect();
    let mut order = Vec::with_capacity(n);
    while let Some(i) = ready.pop_first() {
        order.push(i);
        for &s in &direct[i] {
            preds[s] -= 1;
            if preds[s] == 0 {
                ready.insert(s);
            }
        }
    }
    (order.len() == n).then_some(order)
}

/// A task that lies on a cycle of the constraints (the cycle's smallest task left unsorted).
fn first_on_cycle(direct: &[Vec<usize>]) -> usize {
    let n = direct.len();
    let mut preds = vec![0usize; n];
    direct.iter().flatten().for_each(|&b| preds[b] += 1);
    let mut stack: Vec<usize> = (0..n).filter(|&i| preds[i] == 0).collect();
    let mut done = vec![false; n];
    while let Some(i) = stack.pop() {
        done[i] = true;
        for &s in &direct[i] {
            preds[s] -= 1;
            if preds[s] == 0 {
                stack.push(s);
            }
        }
    }
    (0..n).find(|&i| !done[i]).unwrap_or(0)
}

/// The shape of a set of tasks (sorted indices), given for each task the tasks after it.
fn shape_of(tasks: &[usize], after: &[Bits]) -> Option<Shape> {
    if let [one] = tasks {
        return Some(Shape::Task(*one));
    }
    let related = |a: usize, b: usize| bit(&after[a], b) || bit(&after[b], a);
    // Unordered: the parts that no constraint connects.
    let mut component = vec![usize::MAX; tasks.len()];
    let mut parts: Vec<Vec<usize>> = Vec::new();
    for start in 0..tasks.len() {
        if component[start] != usize::MAX {
            continue;
        }
        let mut part = vec![start];
        component[start] = parts.len();
        let mut k = 0;
        while k < part.len() {
            let x = part[k];
            k += 1;
            for y in 0..tasks.len() {
                if component[y] == usize::MAX && related(tasks[x], tasks[y]) {
                    component[y] = parts.len();
                    part.push(y);
                }
            }
        }
        part.sort_unstable();
        parts.push(part.into_iter().map(|i| tasks[i]).collect());
    }
    if parts.len() > 1 {
        return parts.iter().map(|p| shape_of(p, after)).collect::<Option<_>>().map(Shape::Unordered);
    }
    // Ordered: cut wherever everything before precedes everything after.
    let mut pending: Vec<usize> = tasks.to_vec();
    let mut steps = Vec::new();
    while !pending.is_empty() {
        // The smallest prefix (closed under predecessors) that precedes all the rest.
        let mut prefix: Vec<usize> = Vec::new();
        let mut rest = pending.clone();
        loop {
            let pos = rest.iter().position(|&t| rest.iter().all(|&u| u == t || !bit(&after[u], t)))?;
            prefix.push(rest.remove(pos));
            if rest.iter().all(|&r| prefix.iter().all(|&p| bit(&after[p], r))) {
                break;
            }
        }
        prefix.sort_unstable();
        steps.push(prefix);
        pending = rest;
    }
    if steps.len() == 1 {
        // Neither series nor parallel: an N-shaped order, which SHOP2 cannot write.
        return None;
    }
    steps.iter().map(|s| shape_of(s, after)).collect::<Option<_>>().map(Shape::Ordered)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::TaskId;

    fn tasks(n: usize) -> Vec<TaskTemplate> {
        (0..n).map(|i| TaskTemplate { task: TaskId(i as u32), args: Box::new([]), span: Default::default() }).collect()
    }

    fn ids(orders: &[Vec<usize>]) -> Vec<Vec<u32>> {
        orders.iter().map(|o| o.iter().map(|&t| t as u32).collect()).collect()
    }

    #[test]
    fn constraints_are_reduced_and_orders_listed_lexicographically() {
        // 0 < 1 < 2 and the redundant 0 < 2; 3 free.
        let n = Network::new(tasks(4), &[(0, 1), (1, 2), (0, 2), (0, 1)]).expect("acyclic");
        assert_eq!(n.edges(), &[(0, 1), (1, 2)]);
        let (orders, cut) = n.linearizations(100);
        assert!(!cut);
        assert_eq!(ids(&orders), vec![vec![0, 1, 2, 3], vec![0, 1, 3, 2], vec![0, 3, 1, 2], vec![3, 0, 1, 2]]);
        let (few, cut) = n.linearizations(2);
        assert!(cut && few.len() == 2);
        assert!(Network::sequence(tasks(3)).is_sequence() && !n.is_sequence());
        assert!(Network::sequence(tasks(0)).is_sequence() && Network::sequence(tasks(1)).is_sequence());
    }

    #[test]
    fn cycles_are_refused() {
        assert!(Network::new(tasks(3), &[(0, 1), (1, 2), (2, 1)]).is_err());
        assert_eq!(Network::new(tasks(2), &[(1, 1)]).err(), Some(Cycle { task: 1 }));
    }

    #[test]
    fn series_parallel_shapes_are_recovered() {
        // (a (:unordered b (c d)) e)
        let n = Network::new(tasks(5), &[(0, 1), (0, 2), (2, 3), (1, 4), (3, 4)]).expect("acyclic");
        use Shape::*;
        assert_eq!(
            n.shape(),
            Some(Ordered(vec![Task(0), Unordered(vec![Task(1), Ordered(vec![Task(2), Task(3)])]), Task(4)]))
        );
        // N-shaped: 0 < 2, 1 < 2, 1 < 3.
        let n = Network::new(tasks(4), &[(0, 2), (1, 2), (1, 3)]).expect("acyclic");
        assert_eq!(n.shape(), None);
        assert_eq!(Network::new(tasks(2), &[]).expect("free").shape(), Some(Unordered(vec![Task(0), Task(1)])));
    }
}
