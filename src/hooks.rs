//! Hooks: Rust functions registered by name and called from `.htn` conditions and terms.
//!
//! A registry is built before compiling, so an unknown hook or a wrong arity is a compile
//! error, not a run-time surprise.

use std::fmt;
use std::sync::Arc;

use indexmap::IndexMap;

use crate::ir::{Symbol, Value};

/// What a hook is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HookKind {
    /// Returns a boolean; used as a precondition literal.
    Test,
    /// Returns a value; used as a term (in `assign`, as an argument).
    Function,
}

/// How many arguments a hook takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Arity {
    /// At least this many.
    pub min: usize,
    /// At most this many (`None`: any number).
    pub max: Option<usize>,
}

impl Arity {
    /// Exactly `n` arguments.
    pub const fn exactly(n: usize) -> Arity {
        Arity { min: n, max: Some(n) }
    }

    /// `n` or more arguments.
    pub const fn at_least(n: usize) -> Arity {
        Arity { min: n, max: None }
    }

    /// Whether `n` arguments fit.
    pub fn accepts(self, n: usize) -> bool {
        n >= self.min && self.max.is_none_or(|m| n <= m)
    }
}

impl fmt::Display for Arity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.max {
            Some(m) if m == self.min => write!(f, "{m}"),
            Some(m) => write!(f, "{} to {m}", self.min),
            None => write!(f, "{} or more", self.min),
        }
    }
}

/// Why a hook could not compute its result, in the hook's own words.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct HookError(pub String);

/// A hook registered under a name that is already taken.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "a hook named `{0}` is already registered (use `Hooks::replace_test` or `Hooks::replace_function` to replace it)"
)]
pub struct DuplicateHook(pub String);

/// The Rust side of a test hook.
pub type TestFn = dyn Fn(&[Value]) -> Result<bool, HookError> + Send + Sync;

/// The Rust side of a function hook.
pub type FunctionFn = dyn Fn(&[Value]) -> Result<Value, HookError> + Send + Sync;

/// What a hook runs: a test answers true or false, a function computes a value.
#[derive(Clone)]
pub enum Implementation {
    /// A test.
    Test(Arc<TestFn>),
    /// A function.
    Function(Arc<FunctionFn>),
}

/// A registered hook.
pub struct Hook {
    /// Its name in `.htn` files.
    pub name: Symbol,
    /// Accepted argument counts.
    pub arity: Arity,
    /// One line for `htnc hooks` and the README.
    pub doc: &'static str,
    /// What it runs.
    pub f: Implementation,
}

impl Hook {
    /// Test or function.
    pub fn kind(&self) -> HookKind {
        match self.f {
            Implementation::Test(_) => HookKind::Test,
            Implementation::Function(_) => HookKind::Function,
        }
    }
}

impl fmt::Debug for Hook {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Hook({} /{} {:?})", self.name, self.arity, self.kind())
    }
}

/// The hooks a domain may call, by name.
#[derive(Clone, Debug, Default)]
pub struct Hooks {
    by_name: IndexMap<Symbol, Arc<Hook>>,
}

impl Hooks {
    /// An empty registry (not even arithmetic).
    pub fn empty() -> Hooks {
        Hooks::default()
    }

    /// The built-in hooks: arithmetic, comparisons, lists, and geometry.
    pub fn builtin() -> Hooks {
        let mut hooks = Hooks::empty();
        let registered = crate::builtins::register(&mut hooks).and_then(|()| crate::geometry::register(&mut hooks));
        // The built-in names are distinct (a unit test checks it), so this cannot fail.
        debug_assert!(registered.is_ok(), "{registered:?}");
        hooks
    }

    /// Registers a test hook (a precondition literal); a name already taken is refused.
    pub fn test(
        &mut self,
        name: &str,
        arity: Arity,
        doc: &'static str,
        f: impl Fn(&[Value]) -> Result<bool, HookError> + Send + Sync + 'static,
    ) -> Result<&mut Self, DuplicateHook> {
        self.fresh(name)?;
        Ok(self.put(name, arity, doc, Implementation::Test(Arc::new(f))))
    }

    /// Registers a function hook (a term); a name already taken is refused.
    pub fn function(
        &mut self,
        name: &str,
        arity: Arity,
        doc: &'static str,
        f: impl Fn(&[Value]) -> Result<Value, HookError> + Send + Sync + 'static,
    ) -> Result<&mut Self, DuplicateHook> {
        self.fresh(name)?;
        Ok(self.put(name, arity, doc, Implementation::Function(Arc::new(f))))
    }

    /// Registers a test hook, replacing any hook of that name.
    pub fn replace_test(
        &mut self,
        name: &str,
        arity: Arity,
        doc: &'static str,
        f: impl Fn(&[Value]) -> Result<bool, HookError> + Send + Sync + 'static,
    ) -> &mut Self {
        self.put(name, arity, doc, Implementation::Test(Arc::new(f)))
    }

    /// Registers a function hook, replacing any hook of that name.
    pub fn replace_function(
        &mut self,
        name: &str,
        arity: Arity,
        doc: &'static str,
        f: impl Fn(&[Value]) -> Result<Value, HookError> + Send + Sync + 'static,
    ) -> &mut Self {
        self.put(name, arity, doc, Implementation::Function(Arc::new(f)))
    }

    /// Refuses a name that is taken.
    fn fresh(&self, name: &str) -> Result<(), DuplicateHook> {
        let sym = Symbol::intern(&crate::source::canonical(name));
        match self.by_name.contains_key(&sym) {
            true => Err(DuplicateHook(sym.as_str().to_string())),
            false => Ok(()),
        }
    }

    fn put(&mut self, name: &str, arity: Arity, doc: &'static str, f: Implementation) -> &mut Self {
        let name = Symbol::intern(&crate::source::canonical(name));
        self.by_name.insert(name, Arc::new(Hook { name, arity, doc, f }));
        self
    }

    /// The hook of this name.
    pub fn get(&self, name: Symbol) -> Option<&Arc<Hook>> {
        self.by_name.get(&name)
    }

    /// Every hook, in registration order.
    pub fn iter(&self) -> impl Iterator<Item = &Arc<Hook>> {
        self.by_name.values()
    }
}
