//! The plan under construction: one arena of tree nodes that is also the agenda.
//!
//! Every task the search has met is a node: pending, an applied action, or a compound task
//! reduced by a method, whose subtasks are its children (a contiguous run of nodes). The
//! agenda is the pending nodes whose unfinished predecessors, counted within their parent's
//! network, are none. Finishing a node decrements its successors' counts, and the last
//! child to finish finishes its parent. Every change is logged, so backtracking restores the
//! arena exactly, without copying it.

use std::ops::Range;

use crate::ir::{GroundTask, MethodId, Network};

/// The virtual root: its children are the problem's tasks.
pub const ROOT: u32 = 0;

/// What a node has become.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    /// Not worked on yet.
    Pending,
    /// An applied action, the `at`-th of the plan.
    Action {
        /// Its position in the plan.
        at: u32,
    },
    /// Reduced by a method's branch when `at` actions had been planned.
    Compound {
        /// The method.
        method: MethodId,
        /// Its branch.
        branch: usize,
        /// Actions planned before the reduction.
        at: u32,
    },
}

/// One task of the plan's tree.
#[derive(Clone, Debug)]
pub struct Node<'d> {
    /// The ground task.
    pub task: GroundTask,
    /// What it has become.
    pub kind: Kind,
    /// Its parent node.
    pub parent: u32,
    /// Its position in the parent's network.
    pub index: u32,
    /// Depth in the tree (the problem's tasks are at 0).
    pub depth: u32,
    /// When it was worked on, in search steps (orders children by execution).
    pub started: u64,
    /// Unfinished immediate predecessors in the parent's network.
    preds: u32,
    /// Finished: applied, or every child finished.
    pub done: bool,
    /// For a compound node: its children and their network.
    pub children: Range<u32>,
    network: Option<&'d Network>,
    /// Children not yet finished.
    open: u32,
}

/// The arena with its undo log.
#[derive(Debug, Default)]
pub struct Agenda<'d> {
    /// Every node; 0 is the root.
    pub nodes: Vec<Node<'d>>,
    /// Nodes finished, in order (undone in reverse).
    finished: Vec<u32>,
    /// Compound nodes with unfinished children, innermost last: the top is the group the
    /// contiguous order works in.
    open: Vec<u32>,
}

/// A point to undo the agenda back to.
#[derive(Clone, Copy, Debug)]
pub struct Mark {
    nodes: usize,
    finished: usize,
}

impl<'d> Agenda<'d> {
    /// An agenda holding the problem's network of ground tasks.
    pub fn new(root: GroundTask, tasks: Vec<GroundTask>, network: &'d Network) -> Agenda<'d> {
        let mut agenda = Agenda { nodes: Vec::with_capacity(64), finished: Vec::new(), open: Vec::new() };
        agenda.nodes.push(Node {
            task: root,
            kind: Kind::Pending,
            parent: ROOT,
            index: 0,
            depth: 0,
            started: 0,
            preds: 0,
            done: false,
            children: 0..0,
            network: None,
            open: 0,
        });
        agenda.expand(ROOT, tasks, network, 0);
        agenda
    }

    /// The current point.
    pub fn mark(&self) -> Mark {
        Mark { nodes: self.nodes.len(), finished: self.finished.len() }
    }

    /// Whether every task is finished.
    pub fn is_done(&self) -> bool {
        self.nodes[ROOT as usize].done
    }

    /// The tasks that may be worked on next, in declaration order: the pending children
    /// without unfinished predecessors of the innermost open group (each task's subtree is
    /// kept contiguous).
    pub fn candidates(&self) -> smallvec::SmallVec<[u32; 4]> {
        let Some(&group) = self.open.last() else { return smallvec::SmallVec::new() };
        self.nodes[group as usize]
            .children
            .clone()
            .filter(|&c| {
                let n = &self.nodes[c as usize];
                n.preds == 0 && matches!(n.kind, Kind::Pending)
            })
            .collect()
    }

    /// Makes `slot` compound with these children, in the order of `network`'s tasks, and
    /// finishes it at once when there are none.
    pub fn expand(&mut self, slot: u32, tasks: Vec<GroundTask>, network: &'d Network, started: u64) {
        let first = self.nodes.len() as u32;
        let depth = if slot == ROOT { 0 } else { self.nodes[slot as usize].depth + 1 };
        let preds = network.predecessor_counts();
        for (i, (task, preds)) in tasks.into_iter().zip(preds).enumerate() {
            self.nodes.push(Node {
                task,
                kind: Kind::Pending,
                parent: slot,
                index: i as u32,
                depth,
                started,
                preds,
                done: false,
                children: 0..0,
                network: None,
                open: 0,
            });
        }
        let end = self.nodes.len() as u32;
        let node = &mut self.nodes[slot as usize];
        node.children = first..end;
        node.network = Some(network);
        node.open = node.children.len() as u32;
        self.open.push(slot);
        if node.open == 0 {
            self.finish(slot);
        }
    }

    /// Finishes a node, and every ancestor whose last child it was.
    pub fn finish(&mut self, mut slot: u32) {
        loop {
            self.finished.push(slot);
            let node = &mut self.nodes[slot as usize];
            node.done = true;
            if node.network.is_some() {
                // A compound node finishes when its group does: it is the innermost open one.
                debug_assert_eq!(self.open.last(), Some(&slot));
                self.open.pop();
            }
            if slot == ROOT {
                return;
            }
            let (parent, index) = (node.parent, node.index);
            let group = &self.nodes[parent as usize];
            let first = group.children.start;
            if let Some(network) = group.network {
                for s in network.successors(index as usize) {
                    self.nodes[(first as usize) + s].preds -= 1;
                }
            }
            let group = &mut self.nodes[parent as usize];
            group.open -= 1;
            if group.open > 0 {
                return;
            }
            slot = parent;
        }
    }

    /// Undoes every finish since `mark`, in reverse.
    pub fn unfinish(&mut self, mark: Mark) {
        while self.finished.len() > mark.finished {
            let Some(slot) = self.finished.pop() else { break };
            let node = &mut self.nodes[slot as usize];
            node.done = false;
            if node.network.is_some() {
                self.open.push(slot);
            }
            if slot != ROOT {
                let (parent, index) = (node.parent, node.index);
                let group = &mut self.nodes[parent as usize];
                group.open += 1;
                let first = group.children.start;
                if let Some(network) = group.network {
                    for s in network.successors(index as usize) {
                        self.nodes[(first as usize) + s].preds += 1;
                    }
                }
            }
        }
    }

    /// Undoes the expansion of `slot` made at `mark`, and everything since.
    pub fn unexpand(&mut self, slot: u32, mark: Mark) {
        self.unfinish(mark);
        debug_assert_eq!(self.open.last(), Some(&slot));
        self.open.pop();
        let node = &mut self.nodes[slot as usize];
        node.children = 0..0;
        node.network = None;
        node.open = 0;
        self.nodes.truncate(mark.nodes);
    }
}
