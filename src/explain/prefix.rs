//! Unfinished nodes (`explain --prefix`) of a totally ordered domain: intentions whose
//! covering tree has the observations from some position to the last as the leaves of a
//! decomposition not yet finished. (A partially ordered domain's, whose children may
//! interleave, are made with its other nodes in `interleave`.)
//!
//! An unfinished node of a task from `j` covers `[j, n)`: a CAUSES entry whose first `i` kept
//! children are matched, one after another, by nodes covering `[j, n)`, the last of them either
//! a complete node followed by subtasks not yet observed or itself unfinished. The builder
//! completes positions from the last to the first, so once the complete nodes starting at `j`
//! exist, every child such a node needs does: complete ones from `j` on, unfinished ones from
//! later positions, and unfinished ones from `j` itself through a work list (a parent whose
//! only observed child is unfinished).

use super::derive::{self, Place};
use super::table::{self, Budget, Cx, Derivation, Interrupted, NodeId, Parent, Table};
use crate::causes::Prefix;
use crate::logic::Env;
use crate::tree::Intention;

/// Adds every unfinished node starting at `j`, counting its steps in the span builder's `ticks`
/// (a position's own few would never reach a look at the deadline).
pub(super) fn unfinished_at(
    cx: &Cx<'_>,
    table: &mut Table,
    env: &mut Env,
    j: usize,
    budget: Budget,
    ticks: &mut u32,
) -> Result<(), Interrupted> {
    let (chosen, found, work) = (Vec::new(), Vec::new(), Vec::new());
    let mut b = Builder { cx, table, env, j, budget, chosen, found, work, ticks };
    b.walk(j, cx.causes.root())?;
    let mut i = 0;
    while i < b.work.len() {
        let u = b.work[i];
        i += 1;
        if let Some(next) = cx.causes.step(cx.causes.root(), b.table.node(u).intention.task) {
            b.chosen.push(u);
            let r = b.derive_all(next, true);
            b.chosen.pop();
            r?;
        }
    }
    Ok(())
}

struct Builder<'a, 'c> {
    cx: &'a Cx<'c>,
    table: &'a mut Table,
    env: &'a mut Env,
    j: usize,
    budget: Budget,
    ticks: &'a mut u32,
    /// Observed children so far, covering `[j, p)`.
    chosen: Vec<NodeId>,
    found: Vec<Parent>,
    /// Unfinished nodes new at `j`.
    work: Vec<NodeId>,
}

impl Builder<'_, '_> {
    /// Extends `chosen` (covering `[j, p)`) by complete contiguous nodes the trie allows, and
    /// derives unfinished parents where the children end at the last observation or are
    /// followed by an unfinished node from `p`.
    fn walk(&mut self, p: usize, prefix: Prefix) -> Result<(), Interrupted> {
        let (cx, n) = (self.cx, self.cx.obs.len());
        self.budget.tick(self.ticks, 256)?;
        if !self.chosen.is_empty() {
            if p == n {
                return self.derive_all(prefix, false);
            }
            for u in self.table.starting_at(p) {
                let node = self.table.node(u);
                if !node.unfinished {
                    continue;
                }
                let Some(next) = cx.causes.step(prefix, node.intention.task) else { continue };
                self.chosen.push(u);
                let r = self.derive_all(next, true);
                self.chosen.pop();
                r?;
            }
        }
        if self.chosen.len() == cx.causes.max_len {
            return Ok(());
        }
        for c in self.table.starting_at(p) {
            let node = self.table.node(c);
            if node.unfinished || !node.is_contiguous() {
                continue;
            }
            let Some(next) = cx.causes.step(prefix, node.intention.task) else { continue };
            let end = node.end as usize;
            self.chosen.push(c);
            let r = self.walk(end, next);
            self.chosen.pop();
            r?;
        }
        Ok(())
    }

    /// Derives, by every entry that starts with the chosen children's names, the parents that
    /// still have subtasks to do.
    fn derive_all(&mut self, prefix: Prefix, last_unfinished: bool) -> Result<(), Interrupted> {
        let cx = self.cx;
        let i = self.chosen.len();
        for &entry in cx.causes.entries_under(prefix) {
            let e = &cx.causes.entries[entry as usize];
            let pending = last_unfinished || e.children.len() > i || e.elided.iter().any(|&(at, _)| at >= i);
            if pending {
                self.derive(entry)?;
            }
        }
        Ok(())
    }

    fn derive(&mut self, entry: u32) -> Result<(), Interrupted> {
        // A precondition may call a slow hook: counted per derivation, as the spans' are.
        self.budget.tick(self.ticks, 256)?;
        let (cx, j, n) = (self.cx, self.j, self.cx.obs.len());
        // Without interleaving, a parent is reduced just before its first leaf.
        let place = Place { j, k: n, reductions: &[j], pending_after: Some(self.chosen.len()) };
        self.found.clear();
        derive::parents(cx, self.table, self.env, entry, &self.chosen, place, &mut self.found)
            .map_err(Interrupted::Eval)?;
        if self.found.is_empty() {
            return Ok(());
        }
        if !self.table.caused.contains(self.chosen.as_slice()) {
            self.table.caused.insert(table::Children::from_slice(&self.chosen));
        }
        let e = &cx.causes.entries[entry as usize];
        for found in std::mem::take(&mut self.found) {
            let intention = Intention { task: e.parent, args: found.args };
            let derivation =
                Derivation { entry, children: table::Children::from_slice(&self.chosen), empty: found.empty };
            if self.table.has_partial_tree(cx.causes, &intention, (j as u32, n as u32), &derivation) {
                continue;
            }
            let before = self.table.nodes.len();
            let id = table::insert(self.table, intention, (j as u32, n as u32), None, Some(derivation), true);
            if self.table.nodes.len() > before {
                self.work.push(id);
                if self.table.nodes.len() > self.budget.max_nodes {
                    return Err(Interrupted::TooLarge);
                }
            }
        }
        Ok(())
    }
}
