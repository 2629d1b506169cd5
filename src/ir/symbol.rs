//! Interned symbols: after lowering, every name is a `Symbol` and nothing compares strings.

use std::cell::RefCell;
use std::fmt;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, LazyLock, RwLock};

use indexmap::IndexSet;
use rustc_hash::FxBuildHasher;

/// An interned, canonical (lower-case) name.
///
/// The table is process-wide and append-only. Symbols are values: problems, observations and
/// plans keep introducing new object names, and one table means any `Symbol` can be compared and
/// printed anywhere without threading an interner through every value. It holds names only,
/// never a domain. A long-lived process that checks text as it is typed (the language server)
/// opens a [`SymbolScope`] around each check instead: names new to the table are then kept in
/// the scope, on its thread, and dropped with it.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Symbol(u32);

/// Hashed with Fx, as rustc's interner is: names are short, and SipHash was a quarter of interning.
static TABLE: LazyLock<RwLock<IndexSet<&'static str, FxBuildHasher>>> = LazyLock::new(Default::default);

/// Scoped symbols have the top bit set, a scope generation in the next bits and an index.
const SCOPED: u32 = 1 << 31;
const GENERATION_SHIFT: u32 = 24;
const GENERATIONS: u32 = 1 << (31 - GENERATION_SHIFT);
const INDEX_MASK: u32 = (1 << GENERATION_SHIFT) - 1;

static NEXT_GENERATION: AtomicU32 = AtomicU32::new(0);

struct ScopeTable {
    generation: u32,
    names: IndexSet<Arc<str>, FxBuildHasher>,
}

thread_local! {
    static SCOPE: RefCell<Option<ScopeTable>> = const { RefCell::new(None) };
}

/// While alive, names new to the process-wide table are interned in this scope (on this
/// thread only) and forgotten when it is dropped; a symbol of a dropped scope prints as
/// `<dropped symbol>` and equals no live one. Scopes do not nest: an inner one adds to the
/// outer.
pub struct SymbolScope {
    owner: bool,
}

impl Drop for SymbolScope {
    fn drop(&mut self) {
        if self.owner {
            SCOPE.with(|s| s.borrow_mut().take());
        }
    }
}

/// A symbol's name: borrowed from the process-wide table, or shared with its scope's.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum SymbolName {
    /// A name of the process-wide table.
    Global(&'static str),
    /// A name of a scope.
    Scoped(Arc<str>),
}

impl std::ops::Deref for SymbolName {
    type Target = str;
    fn deref(&self) -> &str {
        match self {
            SymbolName::Global(s) => s,
            SymbolName::Scoped(s) => s,
        }
    }
}

impl SymbolName {
    /// The name, borrowed for as long as the process lives when it can be.
    pub fn into_cow(self) -> std::borrow::Cow<'static, str> {
        match self {
            SymbolName::Global(s) => std::borrow::Cow::Borrowed(s),
            SymbolName::Scoped(s) => std::borrow::Cow::Owned(s.to_string()),
        }
    }
}

impl serde::Serialize for SymbolName {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self)
    }
}

impl AsRef<str> for SymbolName {
    fn as_ref(&self) -> &str {
        self
    }
}

impl PartialEq<str> for SymbolName {
    fn eq(&self, other: &str) -> bool {
        &**self == other
    }
}

impl PartialEq<&str> for SymbolName {
    fn eq(&self, other: &&str) -> bool {
        &**self == *other
    }
}

impl PartialEq<String> for SymbolName {
    fn eq(&self, other: &String) -> bool {
        **self == **other
    }
}

impl fmt::Display for SymbolName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self)
    }
}

impl fmt::Debug for SymbolName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(&**self, f)
    }
}

impl Symbol {
    /// Interns the canonical form of a name as written (in a file, in JSON).
    pub fn intern_canonical(written: &str) -> Symbol {
        Symbol::intern(&crate::source::canonical_cow(written))
    }

    /// Interns a name that is already canonical.
    pub fn intern(name: &str) -> Symbol {
        if let Some(i) = TABLE.read().unwrap_or_else(|e| e.into_inner()).get_index_of(name) {
            return Symbol(i as u32);
        }
        let scoped = SCOPE.with(|s| {
            let mut s = s.borrow_mut();
            let table = s.as_mut()?;
            let (i, _) = match table.names.get_index_of(name) {
                Some(i) => (i, false),
                None => table.names.insert_full(Arc::from(name)),
            };
            // A scope with more names than its index bits can hold interns the rest for good.
            (i as u32 <= INDEX_MASK).then_some(Symbol(SCOPED | (table.generation << GENERATION_SHIFT) | i as u32))
        });
        if let Some(symbol) = scoped {
            return symbol;
        }
        let mut table = TABLE.write().unwrap_or_else(|e| e.into_inner());
        if let Some(i) = table.get_index_of(name) {
            return Symbol(i as u32);
        }
        // Leaked once per distinct name: the table lives as long as the process.
        let (i, _) = table.insert_full(Box::leak(name.to_string().into_boxed_str()));
        Symbol(i as u32)
    }

    /// How many names the process-wide table holds (it only grows; a measure for memory).
    pub fn interned() -> usize {
        TABLE.read().unwrap_or_else(|e| e.into_inner()).len()
    }

    /// Whether the process-wide table holds a name (a scope's names are not in it).
    pub fn is_global(name: &str) -> bool {
        TABLE.read().unwrap_or_else(|e| e.into_inner()).contains(name)
    }

    /// Opens a scope on this thread (see [`SymbolScope`]).
    pub fn scope() -> SymbolScope {
        SCOPE.with(|s| {
            let mut s = s.borrow_mut();
            if s.is_some() {
                return SymbolScope { owner: false };
            }
            let generation = NEXT_GENERATION.fetch_add(1, Ordering::Relaxed) % GENERATIONS;
            *s = Some(ScopeTable { generation, names: IndexSet::default() });
            SymbolScope { owner: true }
        })
    }

    /// The name.
    pub fn as_str(self) -> SymbolName {
        if self.0 & SCOPED == 0 {
            let name = TABLE.read().unwrap_or_else(|e| e.into_inner()).get_index(self.0 as usize).copied();
            return SymbolName::Global(name.unwrap_or("<unknown symbol>"));
        }
        let generation = (self.0 & !SCOPED) >> GENERATION_SHIFT;
        let name = SCOPE.with(|s| {
            let s = s.borrow();
            let table = s.as_ref().filter(|t| t.generation == generation)?;
            table.names.get_index((self.0 & INDEX_MASK) as usize).cloned()
        });
        name.map_or(SymbolName::Global("<dropped symbol>"), SymbolName::Scoped)
    }

    /// True for `!name`, the primitive-task convention.
    pub fn is_primitive(self) -> bool {
        self.as_str().starts_with('!')
    }
}

impl fmt::Debug for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.as_str())
    }
}

impl fmt::Display for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = &*self.as_str();
        // A name that would not read back as one symbol is printed as a string.
        if s.is_empty() || s.contains(|c: char| c.is_whitespace() || "()\";".contains(c)) {
            write!(f, "{s:?}")
        } else {
            f.write_str(s)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scope_keeps_new_names_to_itself_and_forgets_them() {
        let known = Symbol::intern("scope-test-known");
        let (inside, again) = {
            let _scope = Symbol::scope();
            let inside = Symbol::intern("scope-test-new");
            assert_eq!(&*inside.as_str(), "scope-test-new");
            assert_eq!(Symbol::intern("scope-test-new"), inside);
            assert_eq!(Symbol::intern("scope-test-known"), known, "a name already known stays global");
            (inside, Symbol::intern("scope-test-new"))
        };
        assert_eq!(inside, again);
        assert!(!Symbol::is_global("scope-test-new"));
        assert_eq!(&*inside.as_str(), "<dropped symbol>");
        let _next = Symbol::scope();
        assert_ne!(Symbol::intern("scope-test-new"), inside, "a later scope does not revive it");
    }
}
