//! The plan under construction: one arena of tree nodes that is also the agenda.
//!
//! Every task the search has met is a node: pending, an applied action, or a compound task
//! reduced by a method, whose subtasks are its children (a contiguous run of nodes). A
//! pending node is *ready* when its unfinished predecessors, counted within its parent's
//! network, are none; a reduced task's children thereby inherit its predecessors (it was
//! ready) and its successors (they wait for it to finish). Finishing a node decrements its
//! successors' counts, and the last child to finish finishes its parent.
//!
//! The ready nodes are kept in SHOP3's order (its `top-tasks` list): the task worked on
//! leaves the list, and the tasks it makes ready — a reduction's first subtasks, or the
//! successors a finished task releases — join at the end, in declaration order. Every change
//! is logged, so backtracking restores the arena exactly, without copying it.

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
        /// The hash of the state it was reduced in (the loop check).
        state: u64,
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

/// Which tasks may be worked on next, and in which order they are tried.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Ordering {
    /// SHOP2's partial-order decomposition: any ready task, in SHOP3's order, so the
    /// subtrees of unordered subtasks may interleave.
    #[default]
    Interleaved,
    /// The contiguous search first, then, when it has not found the plans asked for, the
    /// interleaved one: the first plan keeps subtrees together when some plan does.
    SubtreeFirst,
    /// Only the ready subtasks of the innermost task being decomposed: each task's subtree
    /// stays one contiguous run of the plan.
    Contiguous,
}

/// The arena with its undo log.
#[derive(Debug, Default)]
pub struct Agenda<'d> {
    /// Every node; 0 is the root.
    pub nodes: Vec<Node<'d>>,
    /// Nodes finished, in order (undone in reverse), each with the place it left in `open`.
    finished: Vec<(u32, u32)>,
    /// Compound nodes with unfinished children, in the order reduced: under the contiguous
    /// order the last is the group worked in.
    open: Vec<u32>,
    /// Ready nodes, in the order they are tried.
    ready: Vec<u32>,
    /// Changes to `ready`, undone in reverse.
    ready_log: Vec<ReadyChange>,
    ordering: Ordering,
}

/// One change to the ready list.
#[derive(Clone, Copy, Debug)]
enum ReadyChange {
    /// A node joined at the end.
    Joined,
    /// A node left from this position.
    Left { slot: u32, at: u32 },
}

/// A point to undo the agenda back to.
#[derive(Clone, Copy, Debug)]
pub struct Mark {
    nodes: usize,
    finished: usize,
    ready_log: usize,
}

impl<'d> Agenda<'d> {
    /// An agenda holding the problem's network of ground tasks.
    pub fn new(root: GroundTask, tasks: Vec<GroundTask>, network: &'d Network, ordering: Ordering) -> Agenda<'d> {
        let mut agenda = Agenda { nodes: Vec::with_capacity(64), ordering, ..Agenda::default() };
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
        Mark { nodes: self.nodes.len(), finished: self.finished.len(), ready_log: self.ready_log.len() }
    }

    /// Whether every task is finished.
    pub fn is_done(&self) -> bool {
        self.nodes[ROOT as usize].done
    }

    /// The tasks that may be worked on next, in the order to try them: every ready task
    /// (interleaved), or the ready children of the innermost open group in declaration order
    /// (contiguous).
    pub fn candidates(&self) -> smallvec::SmallVec<[u32; 4]> {
        match self.ordering {
            Ordering::Interleaved => self.ready.iter().copied().collect(),
            Ordering::Contiguous | Ordering::SubtreeFirst => self.innermost(),
        }
    }

    /// The ready children of the innermost open group, in declaration order.
    fn innermost(&self) -> smallvec::SmallVec<[u32; 4]> {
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

    fn join(&mut self, slot: u32) {
        self.ready.push(slot);
        self.ready_log.push(ReadyChange::Joined);
    }

    /// Takes a task off the ready list: it is being worked on.
    fn leave(&mut self, slot: u32) {
        if let Some(at) = self.ready.iter().rposition(|&r| r == slot) {
            self.ready.remove(at);
            self.ready_log.push(ReadyChange::Left { slot, at: at as u32 });
        }
    }

    /// Applies the action at `slot`: it finishes.
    pub fn finish_action(&mut self, slot: u32) {
        self.leave(slot);
        self.finish(slot);
    }

    /// Makes `slot` compound with these children, in the order of `network`'s tasks, and
    /// finishes it at once when there are none.
    pub fn expand(&mut self, slot: u32, tasks: Vec<GroundTask>, network: &'d Network, started: u64) {
        self.leave(slot);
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
        for c in first..end {
            if self.nodes[c as usize].preds == 0 {
                self.join(c);
            }
        }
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
    fn finish(&mut self, mut slot: u32) {
        loop {
            let node = &mut self.nodes[slot as usize];
            node.done = true;
            let mut left = u32::MAX;
            if node.network.is_some() {
                // Its group is done; under the contiguous order it is the innermost one.
                if let Some(at) = self.open.iter().rposition(|&g| g == slot) {
                    self.open.remove(at);
                    left = at as u32;
                }
            }
            self.finished.push((slot, left));
            if slot == ROOT {
                return;
            }
            let node = &self.nodes[slot as usize];
            let (parent, index) = (node.parent, node.index);
            let group = &self.nodes[parent as usize];
            let first = group.children.start as usize;
            if let Some(network) = group.network {
                for s in network.successors(index as usize) {
                    let next = &mut self.nodes[first + s];
                    next.preds -= 1;
                    if next.preds == 0 {
                        self.join((first + s) as u32);
                    }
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

    /// Undoes every finish and every change to the ready list since `mark`, in reverse.
    pub fn unfinish(&mut self, mark: Mark) {
        while self.ready_log.len() > mark.ready_log {
            match self.ready_log.pop() {
                Some(ReadyChange::Joined) => {
                    self.ready.pop();
                }
                Some(ReadyChange::Left { slot, at }) => self.ready.insert(at as usize, slot),
                None => break,
            }
        }
        while self.finished.len() > mark.finished {
            let Some((slot, left)) = self.finished.pop() else { break };
            let node = &mut self.nodes[slot as usize];
            node.done = false;
            if left != u32::MAX {
                self.open.insert(left as usize, slot);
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
