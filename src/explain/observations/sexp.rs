//! The s-expression form of observations: `(observations (init FACT …) (actions TASK …))`, for
//! hand-written files.

use super::{ObservationError, Observations, replay};
use crate::ir::{Domain, Fact, Symbol, Value};
use crate::source::{Source, Span};
use crate::syntax::{self, SyntaxError, ast};

/// Reads the s-expression form `(observations (init FACT…) (actions TASK…))`.
pub fn read_sexp(source: &Source, domain: &Domain, background: &[Fact]) -> Result<Observations, Vec<ObservationError>> {
    let arena = syntax::Arena::default();
    let (sexps, syntax_errors) = syntax::parse_sexps(source, &arena);
    let mut errors: Vec<SyntaxError> = syntax_errors;
    let form_help = "write `(observations (init FACT …) (actions TASK …))`";
    let mut init = Vec::new();
    let mut actions = Vec::new();
    match sexps.as_slice() {
        [form] if form.as_list().and_then(|l| l.first()).and_then(|h| h.as_symbol()) == Some("observations") => {
            for part in &form.as_list().expect("a list")[1..] {
                let items = part.as_list().unwrap_or(&[]);
                let (head, rest) = match items.split_first() {
                    Some((h, r)) => (h.as_symbol(), r),
                    None => (None, items),
                };
                match head {
                    Some("init") => {
                        for f in rest {
                            if let Some(a) = syntax::read_atom(f, "a fact `(PREDICATE ARG …)`", &mut errors) {
                                match ground(&a) {
                                    Some(args) => init.push(Fact { pred: Symbol::intern(&a.name.text), args }),
                                    None => errors.push(not_ground(&a)),
                                }
                            }
                        }
                    }
                    Some("actions") => {
                        for t in rest {
                            if let Some(a) = syntax::read_atom(t, "an action `(!NAME ARG …)`", &mut errors) {
                                match ground(&a) {
                                    Some(args) => actions.push((Symbol::intern(&a.name.text), args, Some(a.span))),
                                    None => errors.push(not_ground(&a)),
                                }
                            }
                        }
                    }
                    _ => errors.push(SyntaxError::Unexpected {
                        expected: "`(init …)` or `(actions …)`".to_string(),
                        found: part.describe().to_string(),
                        span: part.span,
                        help: Some(form_help.to_string()),
                    }),
                }
            }
        }
        _ => errors.push(SyntaxError::Unexpected {
            expected: "one `(observations …)` form".to_string(),
            found: format!("{} form(s)", sexps.len()),
            span: Span::new(0, source.text.len().min(1)),
            help: Some(form_help.to_string()),
        }),
    }
    if !errors.is_empty() {
        return Err(errors.into_iter().map(ObservationError::Syntax).collect());
    }
    replay(domain, &super::with_background(background, init), actions)
}

fn ground(atom: &ast::Atom) -> Option<Box<[Value]>> {
    atom.args
        .iter()
        .map(|t| match t {
            ast::Term::Symbol(n) => Some(Value::sym(&n.text)),
            ast::Term::Int(i, _) => Some(Value::Int(*i)),
            ast::Term::Float(f, _) => Some(Value::Float(*f)),
            _ => None,
        })
        .collect()
}

fn not_ground(atom: &ast::Atom) -> SyntaxError {
    SyntaxError::Unexpected {
        expected: "constants".to_string(),
        found: "a variable or call".to_string(),
        span: atom.span,
        help: Some("observed facts and actions are ground".to_string()),
    }
}
