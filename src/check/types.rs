//! HDDL's type hierarchy: each type's ancestors, for the `(:type OBJECT TYPE)` facts of a
//! problem's objects and the domain's constants.

use indexmap::IndexMap;

use super::CheckError;
use crate::ir::{Symbol, Types};
use crate::syntax::ast;

/// The types of a domain's declarations; a type among its own ancestors is an error.
pub fn lower(decls: &ast::Declarations, errors: &mut Vec<CheckError>) -> Types {
    let object = Symbol::intern("object");
    let mut parents: IndexMap<Symbol, Vec<Symbol>> = IndexMap::new();
    parents.insert(object, Vec::new());
    for t in &decls.types {
        let (child, parent) = (Symbol::intern(&t.name.text), Symbol::intern(&t.ty.text));
        parents.entry(parent).or_default();
        let of_child = parents.entry(child).or_default();
        if child != object && child != parent && !of_child.contains(&parent) {
            of_child.push(parent);
        }
    }
    let mut types = Types::default();
    for (&t, _) in &parents {
        let mut ancestors = vec![t];
        let mut i = 0;
        while i < ancestors.len() {
            for &p in &parents[&ancestors[i]] {
                if p == t {
                    let at = decls.types.iter().find(|d| *d.name.text == *t.as_str()).map(|d| d.name.span);
                    errors.push(CheckError::TypeCycle { name: t.to_string(), span: at.unwrap_or_default() });
                } else if !ancestors.contains(&p) {
                    ancestors.push(p);
                }
            }
            i += 1;
        }
        if !ancestors.contains(&object) {
            ancestors.push(object);
        }
        types.ancestors.insert(t, ancestors.into());
    }
    types.constants =
        decls.constants.iter().map(|c| (Symbol::intern(&c.name.text), Symbol::intern(&c.ty.text))).collect();
    types
}
