#![doc = include_str!("../ARCHITECTURE.md")]

// The tests' parser generated from the grammar (`syntax::grammar`) is built without pest's `std`
// feature, and its code names `alloc`.
#[cfg(test)]
extern crate alloc;

pub mod builtins;
pub mod causes;
pub mod check;
pub mod deadline;
pub mod diagnostics;
pub mod eval;
pub mod explain;
pub mod geometry;
pub mod hooks;
pub mod imitation;
pub mod ir;
pub mod json;
pub mod lisp;
pub mod logic;
#[cfg(feature = "lsp")]
pub mod lsp;
pub mod output;
pub mod pipeline;
pub mod planner;
pub mod recognize;
pub mod source;
pub mod stack;
pub mod suggest;
pub mod syntax;
pub mod tree;
pub mod verify;

pub use diagnostics::HtncError;
pub use hooks::Hooks;
pub use pipeline::{CompiledDomain, Loaded, load};
pub use source::Source;
