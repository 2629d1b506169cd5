//! Decomposition trees and intentions, shared by the planner and EXPLAIN.

use crate::ir::{TaskId, Value};

/// A task with arguments; an argument is `None` where EXPLAIN could not determine an
/// ignorable (`?_x`) parameter. Planned tasks are always fully known.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Intention {
    /// The task.
    pub task: TaskId,
    /// Its arguments (kept inline up to four: tables hold many intentions, most of them short).
    pub args: IntentionArgs,
}

impl Intention {
    /// Whether it is `other` wherever its own arguments are known.
    pub fn agrees(&self, other: &Intention) -> bool {
        self.task == other.task && self.args.iter().zip(other.args.iter()).all(|(a, b)| a.is_none() || a == b)
    }
}

/// The arguments of an intention.
pub type IntentionArgs = smallvec::SmallVec<[Option<Value>; 4]>;

/// A decomposition tree: a plan's, or an explanation's covering tree.
#[derive(Clone, Debug, PartialEq)]
pub enum Tree {
    /// An observed action.
    Action {
        /// The action.
        task: Intention,
        /// Its position.
        at: u32,
    },
    /// A compound task.
    Task {
        /// The task.
        task: Intention,
        /// The branch that produced the children.
        branch: String,
        /// First covered observation.
        start: u32,
        /// One past the last (equal to `start` for an empty decomposition).
        end: u32,
        /// Children in order.
        children: Vec<Tree>,
    },
}

impl Tree {
    /// The first observation or action it covers.
    pub fn start(&self) -> u32 {
        match self {
            Tree::Action { at, .. } => *at,
            Tree::Task { start, .. } => *start,
        }
    }

    /// One past the last observation or action it covers.
    pub fn end(&self) -> u32 {
        match self {
            Tree::Action { at, .. } => at + 1,
            Tree::Task { end, .. } => *end,
        }
    }

    /// The positions of the actions it covers, in increasing order.
    pub fn leaves(&self) -> Vec<u32> {
        let mut out = Vec::new();
        let mut stack = vec![self];
        while let Some(t) = stack.pop() {
            match t {
                Tree::Action { at, .. } => out.push(*at),
                Tree::Task { children, .. } => stack.extend(children),
            }
        }
        out.sort_unstable();
        out
    }

    /// Whether its actions are one run with no other action among them.
    pub fn is_contiguous(&self) -> bool {
        self.leaf_count() == self.end() - self.start()
    }

    /// How many actions it covers.
    fn leaf_count(&self) -> u32 {
        let mut count = 0;
        let mut stack = vec![self];
        while let Some(t) = stack.pop() {
            match t {
                Tree::Action { .. } => count += 1,
                Tree::Task { children, .. } => stack.extend(children),
            }
        }
        count
    }

    /// Whether the actions of some node of the tree are not one run (the subtrees of
    /// unordered subtasks interleave). One pass: each node's action count, children first.
    pub fn is_interleaved(&self) -> bool {
        let mut counts: Vec<u32> = Vec::new();
        let mut stack: Vec<(&Tree, bool)> = vec![(self, false)];
        while let Some((t, expanded)) = stack.pop() {
            match t {
                Tree::Action { .. } => counts.push(1),
                Tree::Task { children, .. } if !expanded => {
                    stack.push((t, true));
                    stack.extend(children.iter().map(|c| (c, false)));
                }
                Tree::Task { children, start, end, .. } => {
                    let count = counts.split_off(counts.len() - children.len()).iter().sum::<u32>();
                    if count != end - start {
                        return true;
                    }
                    counts.push(count);
                }
            }
        }
        false
    }
}
