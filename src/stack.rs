//! Recursion over trees of any depth on any thread.
//!
//! Plans and covering trees are as deep as a recursive method makes them (a plan of 10,000
//! actions by right recursion is a tree 10,000 deep), and a library caller's thread may have a
//! 2 MiB stack. Functions that recurse once per tree level call [`deep`], which continues on
//! a fresh heap-allocated stack segment (the `stacker` crate, as rustc does) when little stack
//! is left.

/// Stack left below which [`deep`] switches to a new segment.
const RED_ZONE: usize = 64 * 1024;
/// The size of each new segment.
const SEGMENT: usize = 1024 * 1024;

/// Runs `f`, on a new stack segment if the current one is nearly used up.
pub fn deep<R>(f: impl FnOnce() -> R) -> R {
    stacker::maybe_grow(RED_ZONE, SEGMENT, f)
}
