//! Interned symbols: after lowering, every name is a `Symbol` and nothing compares strings.

use std::fmt;
use std::sync::{LazyLock, RwLock};

use indexmap::IndexSet;

/// An interned, canonical (lower-case) name.
///
/// The table is process-wide and append-only. Symbols are values: problems, observations and
/// plans keep introducing new object names, and one table means any `Symbol` can be compared and
/// printed anywhere without threading an interner through every value. It holds names only,
/// never a domain.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Symbol(u32);

static TABLE: LazyLock<RwLock<IndexSet<&'static str>>> = LazyLock::new(Default::default);

impl Symbol {
    /// Interns a name that is already canonical.
    pub fn intern(name: &str) -> Symbol {
        if let Some(i) = TABLE.read().unwrap_or_else(|e| e.into_inner()).get_index_of(name) {
            return Symbol(i as u32);
        }
        let mut table = TABLE.write().unwrap_or_else(|e| e.into_inner());
        if let Some(i) = table.get_index_of(name) {
            return Symbol(i as u32);
        }
        // Leaked once per distinct name: the table lives as long as the process.
        let (i, _) = table.insert_full(Box::leak(name.to_string().into_boxed_str()));
        Symbol(i as u32)
    }

    /// The name.
    pub fn as_str(self) -> &'static str {
        TABLE
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .get_index(self.0 as usize)
            .copied()
            .unwrap_or("<unknown symbol>")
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
        let s = self.as_str();
        // A name that would not read back as one symbol is printed as a string.
        if s.is_empty() || s.contains(|c: char| c.is_whitespace() || "()\";".contains(c)) {
            write!(f, "{s:?}")
        } else {
            f.write_str(s)
        }
    }
}
