//! The HDDL reader: IPC 2020 HDDL domains and problems into the AST `.htn` files use.
//!
//! Types become the predicate `(:type OBJECT TYPE)` (`source::TYPE_PREDICATE`): a typed
//! parameter is a type literal in its action's or method's precondition, placed after the
//! precondition's positive literals (which bind most parameters cheaply) and before everything
//! else (negations and equalities need ground parameters, which HDDL's grounded semantics gives
//! them). HDDL methods are alternatives, not SHOP's if-then-else, so each becomes a method with
//! one branch labelled by its name. Names are canonical (lower case) like every name htnc
//! reads; the spelling of task, method and object names is kept for plans in the IPC format.

mod cond;
mod domain;
mod problem;

use indexmap::IndexMap;
use smol_str::SmolStr;

use super::ast::{File, Name, Spellings, Typed};
use super::error::SyntaxError;
use super::sexp::{Sexp, SexpKind};
use crate::source::Span;

/// Reads the `(define …)` forms of an HDDL file.
pub fn read_file(sexps: &[Sexp], text: &str, errors: &mut Vec<SyntaxError>) -> File {
    let mut file = File::default();
    for sexp in sexps {
        let mut r = Reader::new(text, errors);
        let items = sexp.as_list().unwrap_or_default();
        let header = items.get(1).and_then(Sexp::as_list).unwrap_or_default();
        let is_define = items.first().and_then(Sexp::as_symbol) == Some("define");
        match (is_define, header.first().and_then(Sexp::as_symbol), header.get(1)) {
            (true, Some("domain"), Some(name)) => {
                if let Some(d) = domain::read(&mut r, sexp, name, &items[2..]) {
                    file.domains.push(d);
                }
            }
            (true, Some("problem"), Some(name)) => {
                if let Some(p) = problem::read(&mut r, sexp, name, &items[2..]) {
                    file.problems.push(p);
                }
            }
            _ => r.unexpected(
                "`(define (domain NAME) …)` or `(define (problem NAME) …)`",
                sexp,
                "an HDDL file holds a domain or a problem",
            ),
        }
    }
    file
}

/// A namespace whose spelling plans must keep.
#[derive(Clone, Copy)]
enum Namespace {
    Task,
    Method,
    Object,
}

/// The reader of one `(define …)` form: errors, and the spelling of its names.
struct Reader<'a> {
    text: &'a str,
    errors: &'a mut Vec<SyntaxError>,
    /// Per namespace: canonical name → (spelling, where first written).
    spellings: [IndexMap<String, (String, Span)>; 3],
    /// Every type a parameter, constant or object names, to check once all are declared.
    used_types: Vec<Name>,
}

impl<'a> Reader<'a> {
    fn new(text: &'a str, errors: &'a mut Vec<SyntaxError>) -> Self {
        Reader { text, errors, spellings: Default::default(), used_types: Vec::new() }
    }

    fn unexpected(&mut self, expected: &str, found: &Sexp, help: &str) {
        self.errors.push(SyntaxError::Unexpected {
            expected: expected.to_string(),
            found: found.describe().to_string(),
            span: found.span,
            help: Some(help.to_string()),
        });
    }

    fn unsupported(&mut self, construct: impl Into<String>, span: Span, help: impl Into<String>) {
        self.errors.push(SyntaxError::Unsupported { construct: construct.into(), span, help: help.into() });
    }

    /// A symbol as a name.
    fn name(&mut self, sexp: &Sexp, what: &str) -> Option<Name> {
        match sexp.kind {
            SexpKind::Symbol(text) => Some(Name { text: text.into(), span: sexp.span }),
            _ => {
                self.unexpected(what, sexp, "HDDL names are symbols");
                None
            }
        }
    }

    /// A name whose spelling is kept (a task, method or object).
    fn spelled(&mut self, ns: Namespace, sexp: &Sexp, what: &str) -> Option<Name> {
        let name = self.name(sexp, what)?;
        let written = self.text.get(sexp.span.start as usize..sexp.span.end as usize).unwrap_or(&name.text);
        let table = &mut self.spellings[ns as usize];
        match table.get(name.text.as_str()) {
            Some((first_spelling, first)) if first_spelling != written => {
                self.errors.push(SyntaxError::CaseClash {
                    name: written.to_string(),
                    first_spelling: first_spelling.clone(),
                    span: sexp.span,
                    first: *first,
                });
            }
            Some(_) => {}
            None => {
                table.insert(name.text.to_string(), (written.to_string(), sexp.span));
            }
        }
        Some(name)
    }

    /// The spellings that differ from the canonical names.
    fn spellings(&mut self) -> Spellings {
        let mut take = |ns: Namespace| -> Vec<(String, String)> {
            std::mem::take(&mut self.spellings[ns as usize])
                .into_iter()
                .filter(|(canonical, (written, _))| canonical != written)
                .map(|(canonical, (written, _))| (canonical, written))
                .collect()
        };
        Spellings { tasks: take(Namespace::Task), methods: take(Namespace::Method), objects: take(Namespace::Object) }
    }

    /// `KEYWORD VALUE …` pairs of a form, each keyword at most once and one of `allowed`.
    fn keywords<'s>(&mut self, items: &'s [Sexp], allowed: &[&'static str], help: &str) -> Keywords<'s> {
        let mut out = Keywords(Vec::new());
        let mut rest = items;
        while let Some(first) = rest.first() {
            let key = match first.as_symbol() {
                Some(k) if k.starts_with(':') => k,
                _ => {
                    self.unexpected("a keyword such as `:parameters`", first, help);
                    rest = &rest[1..];
                    continue;
                }
            };
            let Some(&known) = allowed.iter().find(|a| **a == key) else {
                let help = match crate::suggest::closest(key, allowed.iter().copied()) {
                    Some(s) => format!("did you mean `{s}`? ({help})"),
                    None => help.to_string(),
                };
                self.unsupported(format!("the keyword `{key}` here"), first.span, help);
                rest = rest.get(2..).unwrap_or_default();
                continue;
            };
            let Some(value) = rest.get(1) else {
                self.errors.push(SyntaxError::Unexpected {
                    expected: format!("a value after `{key}`"),
                    found: "the end of the form".to_string(),
                    span: first.span,
                    help: Some(help.to_string()),
                });
                break;
            };
            if let Some((_, _, at)) = out.0.iter().find(|(k, _, _)| *k == known) {
                self.errors.push(SyntaxError::Duplicate {
                    what: "keyword",
                    name: key.to_string(),
                    span: first.span,
                    first: *at,
                });
            } else {
                out.0.push((known, value, first.span));
            }
            rest = &rest[2..];
        }
        out
    }

    /// A typed list `NAME … - TYPE NAME …` of variables (`vars`) or of symbols; untyped names
    /// are of type `object`.
    fn typed_list(&mut self, sexp: &Sexp, vars: bool, ns: Option<Namespace>) -> Option<Vec<Typed>> {
        let what = if vars { "a parameter `?NAME`" } else { "a name" };
        let Some(items) = sexp.as_list() else {
            self.unexpected(
                &format!("a list of {}", if vars { "parameters" } else { "names" }),
                sexp,
                "write `()` for none",
            );
            return None;
        };
        let mut out = Vec::new();
        let mut untyped = 0;
        let mut ok = true;
        let mut i = 0;
        while i < items.len() {
            let item = &items[i];
            if item.as_symbol() == Some("-") {
                let Some(ty) = items.get(i + 1) else {
                    self.unexpected("a type after `-`", item, "write `NAME … - TYPE`");
                    return None;
                };
                if ty.as_list().is_some() {
                    self.unsupported("`(either …)` types", ty.span, "declare a common parent type and use it");
                    ok = false;
                } else if let Some(ty) = self.name(ty, "a type name") {
                    for t in &mut out[untyped..] {
                        let t: &mut Typed = t;
                        t.ty = ty.clone();
                    }
                    self.used_types.push(ty);
                } else {
                    ok = false;
                }
                untyped = out.len();
                i += 2;
                continue;
            }
            let name = match (item.kind, vars, ns) {
                (SexpKind::Variable(v), true, _) => Some(Name { text: v.into(), span: item.span }),
                (SexpKind::Symbol(_), false, Some(ns)) => self.spelled(ns, item, what),
                (SexpKind::Symbol(_), false, None) => self.name(item, what),
                _ => {
                    self.unexpected(what, item, "a typed list is written `NAME … - TYPE …`");
                    None
                }
            };
            match name {
                Some(name) => {
                    let object = Name { text: SmolStr::new_static("object"), span: name.span };
                    out.push(Typed { name, ty: object });
                }
                None => ok = false,
            }
            i += 1;
        }
        ok.then_some(out)
    }

    /// Reports every type used but not declared (`object` always is).
    fn check_types(&mut self, declared: &[Typed]) {
        for used in std::mem::take(&mut self.used_types) {
            // A type named only as a parent (`truck - vehicle`) is declared by that use.
            let known =
                used.text == "object" || declared.iter().any(|t| t.name.text == used.text || t.ty.text == used.text);
            if !known {
                let help = match crate::suggest::closest(&used.text, declared.iter().map(|t| t.name.text.as_str())) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => "declare it in `(:types …)`".to_string(),
                };
                self.errors.push(SyntaxError::Undeclared {
                    what: "type",
                    name: used.text.to_string(),
                    span: used.span,
                    help,
                });
            }
        }
    }
}

/// A form's keyword values.
struct Keywords<'s>(Vec<(&'static str, &'s Sexp<'s>, Span)>);

impl<'s> Keywords<'s> {
    /// The value of the first of these keywords given.
    fn get(&self, keys: &[&str]) -> Option<(&'static str, &'s Sexp<'s>)> {
        self.0.iter().find(|(k, _, _)| keys.contains(k)).map(|&(k, v, _)| (k, v))
    }

    /// The keywords given among these, with their spans.
    fn given(&self, keys: &[&str]) -> Vec<(&'static str, Span)> {
        self.0.iter().filter(|(k, _, _)| keys.contains(k)).map(|&(k, _, s)| (k, s)).collect()
    }
}

/// The items of an `(and …)` list, or the one item when it is not one (`()` is none).
fn conjuncts<'a>(sexp: &'a Sexp<'a>) -> &'a [Sexp<'a>] {
    match sexp.as_list() {
        Some([]) => &[],
        Some([head, rest @ ..]) if head.as_symbol() == Some("and") => rest,
        _ => std::slice::from_ref(sexp),
    }
}
