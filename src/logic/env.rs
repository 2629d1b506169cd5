//! Variable bindings with a trail: bind, then undo to a mark, never copy.

use crate::ir::Value;

/// One logic variable.
#[derive(Clone, Debug)]
enum Cell {
    Unbound,
    Bound(Value),
    /// Aliased to an older cell (always a lower index, so popping frames never dangles).
    Ref(usize),
}

/// A stack of variable frames, one per clause being evaluated.
#[derive(Clone, Debug, Default)]
pub struct Env {
    cells: Vec<Cell>,
    trail: Vec<usize>,
}

/// A point to undo back to.
#[derive(Clone, Copy, Debug)]
pub struct Mark(usize);

impl Env {
    /// An empty environment.
    pub fn new() -> Env {
        Env::default()
    }

    /// An empty environment with room for this many variables and bindings.
    pub fn with_capacity(n: usize) -> Env {
        Env { cells: Vec::with_capacity(n), trail: Vec::with_capacity(n) }
    }

    /// Opens a frame of `n` unbound variables; returns its base.
    pub fn push_frame(&mut self, n: usize) -> usize {
        let base = self.cells.len();
        self.cells.resize(base + n, Cell::Unbound);
        base
    }

    /// Closes the frame opened at `base` (after undoing to a mark taken before it opened).
    pub fn pop_frame(&mut self, base: usize) {
        self.cells.truncate(base);
    }

    /// The current point of the trail.
    pub fn mark(&self) -> Mark {
        Mark(self.trail.len())
    }

    /// Undoes every binding made since `mark`.
    pub fn undo(&mut self, mark: Mark) {
        for i in self.trail.drain(mark.0..) {
            if let Some(cell) = self.cells.get_mut(i) {
                *cell = Cell::Unbound;
            }
        }
    }

    /// Follows aliases to the representative cell.
    pub fn deref(&self, mut i: usize) -> usize {
        while let Cell::Ref(j) = self.cells[i] {
            i = j;
        }
        i
    }

    /// The value of a cell, if bound.
    pub fn value(&self, i: usize) -> Option<&Value> {
        match &self.cells[self.deref(i)] {
            Cell::Bound(v) => Some(v),
            _ => None,
        }
    }

    fn set(&mut self, i: usize, cell: Cell) {
        self.cells[i] = cell;
        self.trail.push(i);
    }

    /// Unifies a cell with a value.
    pub fn unify_value(&mut self, i: usize, v: &Value) -> bool {
        let r = self.deref(i);
        match &self.cells[r] {
            Cell::Bound(x) => x == v,
            _ => {
                self.set(r, Cell::Bound(v.clone()));
                true
            }
        }
    }

    /// Binds a variable of the newest frame, or compares it with its value, before anything
    /// in that frame was marked: without a trail entry, since closing the frame discards the
    /// binding anyway. Head unification binds most variables, so this is the common case.
    pub fn bind_in_fresh_frame(&mut self, i: usize, v: &Value) -> bool {
        match &self.cells[i] {
            Cell::Bound(x) => x == v,
            Cell::Unbound => {
                self.cells[i] = Cell::Bound(v.clone());
                true
            }
            Cell::Ref(_) => self.unify_value(i, v),
        }
    }

    /// Unifies two cells.
    pub fn unify_cells(&mut self, a: usize, b: usize) -> bool {
        let (a, b) = (self.deref(a), self.deref(b));
        if a == b {
            return true;
        }
        match (&self.cells[a], &self.cells[b]) {
            (Cell::Bound(x), Cell::Bound(y)) => x == y,
            (Cell::Bound(x), _) => {
                let x = x.clone();
                self.set(b, Cell::Bound(x));
                true
            }
            (_, Cell::Bound(y)) => {
                let y = y.clone();
                self.set(a, Cell::Bound(y));
                true
            }
            _ => {
                let (young, old) = if a > b { (a, b) } else { (b, a) };
                self.set(young, Cell::Ref(old));
                true
            }
        }
    }

    /// The values of a frame's variables (`None` where unbound).
    pub fn frame_values(&self, base: usize, n: usize) -> Vec<Option<Value>> {
        (base..base + n).map(|i| self.value(i).cloned()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fresh_frame_bindings_survive_inner_undos_and_go_with_the_frame() {
        let (a, b) = (Value::sym("a"), Value::sym("b"));
        let mut env = Env::new();
        let outer = env.mark();
        let base = env.push_frame(2);
        assert!(env.bind_in_fresh_frame(base, &a));
        // A repeated variable compares with the value it already has.
        assert!(env.bind_in_fresh_frame(base, &a));
        assert!(!env.bind_in_fresh_frame(base, &b));
        // Backtracking inside the frame undoes later bindings only.
        let inner = env.mark();
        assert!(env.unify_value(base + 1, &b));
        env.undo(inner);
        assert_eq!(env.value(base), Some(&a));
        assert_eq!(env.value(base + 1), None);
        env.undo(outer);
        env.pop_frame(base);
        let again = env.push_frame(2);
        assert_eq!(env.value(again), None);
    }
}
