//! The whole front end over a set of files: parse, check, lower problems, compile CAUSES.

use crate::causes::{self, Causes};
use crate::check;
use crate::diagnostics::HtncError;
use crate::hooks::Hooks;
use crate::ir::{self, Symbol};
use crate::source::{Language, Source};
use crate::syntax::{self, ast};

/// A domain compiled to both tables.
#[derive(Clone, Debug)]
pub struct CompiledDomain {
    /// The checked IR, which is also the planner table.
    pub domain: ir::Domain,
    /// The inverted table for EXPLAIN.
    pub causes: Causes,
    /// Index of the source it came from.
    pub source: usize,
}

/// A checked problem.
#[derive(Clone, Debug)]
pub struct LoadedProblem {
    /// The problem.
    pub problem: ir::Problem,
    /// Index into `Loaded::domains`.
    pub domain: usize,
    /// Index of the source it came from.
    pub source: usize,
}

/// Everything loaded from a set of files.
#[derive(Debug)]
pub struct Loaded {
    /// The files, in the order given.
    pub sources: Vec<Source>,
    /// Domains that compiled without error.
    pub domains: Vec<CompiledDomain>,
    /// Problems that checked without error.
    pub problems: Vec<LoadedProblem>,
    /// Every diagnostic, with the index of its source, files in order, each in source order.
    pub diagnostics: Vec<(usize, HtncError)>,
}

impl Loaded {
    /// The problems read from the source of this name (the path as given).
    pub fn problems_from(&self, name: &str) -> impl Iterator<Item = &LoadedProblem> {
        self.problems.iter().filter(move |p| self.sources[p.source].name == name)
    }

    /// Whether any diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(|(_, d)| !d.is_warning())
    }

    /// The domain of this name.
    pub fn domain(&self, name: Symbol) -> Option<&CompiledDomain> {
        self.domains.iter().find(|d| d.domain.name == name)
    }
}

/// Parses and checks every file; problems are checked against the domains among them, and
/// their facts count as producers of predicates for the domain's "can never hold" warning. A
/// source given twice (same name, same text) is read once.
///
/// ```
/// use htnc::explain::{Options, Parsimony, explain, observations};
/// use htnc::{Hooks, Source, load};
///
/// let domain = "(defdomain toy ((:operator (!g) () () ()) (:operator (!m) () () ())
///                              (:method (p) () ((!g) (!m)))))";
/// let loaded = load(vec![Source::new("toy.htn", domain)], &Hooks::builtin());
/// assert!(!loaded.has_errors());
/// let d = &loaded.domains[0];
/// let obs = observations::read(&Source::new("obs.json", r#"{"actions": [["!g"], ["!m"]]}"#), &d.domain).unwrap();
/// let e = explain(&d.domain, &d.causes, &obs, &Options { parsimony: Parsimony::TopLevel, ..Options::default() }).unwrap();
/// assert_eq!(e.counts.top_level, Some(htnc::explain::Count::ONE)); // <p>: <!g !m> is mid-level, p causes it
/// ```
pub fn load(sources: Vec<Source>, hooks: &Hooks) -> Loaded {
    let mut diagnostics: Vec<(usize, HtncError)> = Vec::new();
    let mut files = Vec::with_capacity(sources.len());
    for (i, source) in sources.iter().enumerate() {
        // A file given twice (`htnc plan f.htn f.htn`, a domain and its problems in one file)
        // is read once.
        if sources[..i].iter().any(|s| s.name == source.name && s.text == source.text) {
            files.push(ast::File::default());
            continue;
        }
        let parsed = syntax::parse(source);
        diagnostics.extend(parsed.errors.into_iter().map(|e| (i, e.into())));
        files.push(parsed.file);
    }
    let problems: Vec<(usize, &ast::Problem)> =
        files.iter().enumerate().flat_map(|(i, f)| f.problems.iter().map(move |p| (i, p))).collect();
    let mut domains = Vec::new();
    let mut defined: Vec<(&str, usize)> = Vec::new();
    for (i, file) in files.iter().enumerate() {
        for d in &file.domains {
            if let Some(&(_, first)) = defined.iter().find(|(name, _)| *name == d.name.text) {
                let first_file = sources[first].name.clone();
                let e =
                    check::CheckError::DuplicateDomain { name: d.name.text.to_string(), span: d.name.span, first_file };
                diagnostics.push((i, e.into()));
                continue;
            }
            defined.push((&d.name.text, i));
            let mine: Vec<&ast::Problem> =
                problems.iter().filter(|(_, p)| p.domain.text == d.name.text).map(|(_, p)| *p).collect();
            let facts: Vec<(Symbol, usize)> = mine
                .iter()
                .flat_map(|p| p.facts.iter().map(|f| (Symbol::intern(&f.name.text), f.args.len())))
                .collect();
            // SHOP2 files call Lisp functions; htnc's own language keeps those names free.
            let lisp;
            let hooks = if d.language == Language::Shop2 {
                let mut with = hooks.clone();
                crate::lisp::register(&mut with);
                lisp = with;
                &lisp
            } else {
                hooks
            };
            let checked = check::lower(d, hooks, (!mine.is_empty()).then_some(facts.as_slice()));
            diagnostics.extend(checked.diagnostics.into_iter().map(|e| (i, e.into())));
            if let Some(domain) = checked.domain {
                let compiled = causes::compile(&domain);
                let failed = compiled.diagnostics.iter().any(|e| !e.is_warning());
                diagnostics.extend(compiled.diagnostics.into_iter().map(|e| (i, e.into())));
                if !failed {
                    domains.push(CompiledDomain { domain, causes: compiled.causes, source: i });
                }
            }
        }
    }
    let mut loaded_problems = Vec::new();
    let known: Vec<&str> = files.iter().flat_map(|f| f.domains.iter().map(|d| d.name.text.as_str())).collect();
    for (i, p) in problems {
        let mut di = domains.iter().position(|d| *d.domain.name.as_str() == *p.domain.text);
        // IPC problems sometimes name another domain than the one they come with: with one
        // domain given, an HDDL problem is checked against it, with a warning.
        if di.is_none() && p.language == Language::Hddl && known.len() == 1 && domains.len() == 1 {
            let domain = domains[0].domain.name.to_string();
            let (problem, named) = (p.name.text.to_string(), p.domain.text.to_string());
            diagnostics
                .push((i, check::CheckError::ProblemDomainName { problem, named, domain, span: p.domain.span }.into()));
            di = Some(0);
        }
        let Some(di) = di else {
            // A domain that failed to compile has its own diagnostics; do not pile on.
            if !known.contains(&p.domain.text.as_str()) {
                let help = match crate::suggest::closest(&p.domain.text, known.iter().copied()) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => "give the domain file too, e.g. `htnc check DOMAIN.htn PROBLEM.htn`".to_string(),
                };
                diagnostics.push((
                    i,
                    check::CheckError::UnknownDomain {
                        problem: p.name.text.to_string(),
                        name: p.domain.text.to_string(),
                        span: p.domain.span,
                        help,
                    }
                    .into(),
                ));
            }
            continue;
        };
        match check::lower_problem(p, &domains[di].domain, hooks) {
            Ok(problem) => loaded_problems.push(LoadedProblem { problem, domain: di, source: i }),
            Err(errs) => diagnostics.extend(errs.into_iter().map(|e| (i, e.into()))),
        }
    }
    diagnostics
        .sort_by_key(|(i, d)| (*i, miette::Diagnostic::labels(d).and_then(|mut l| l.next()).map_or(0, |l| l.offset())));
    Loaded { sources, domains, problems: loaded_problems, diagnostics }
}

/// Reads the problems of one more source against a domain compiled before, so that an embedder
/// plans many problems without compiling the domain again. As [`load`] does, an HDDL problem
/// that names another domain is read against this one, with a warning; any other problem for
/// another domain is an error. Returns the problems that checked and every diagnostic.
pub fn load_problems(domain: &CompiledDomain, source: &Source, hooks: &Hooks) -> (Vec<ir::Problem>, Vec<HtncError>) {
    let parsed = syntax::parse(source);
    let mut diagnostics: Vec<HtncError> = parsed.errors.into_iter().map(Into::into).collect();
    let mut problems = Vec::new();
    let name = domain.domain.name.as_str();
    for p in &parsed.file.problems {
        if *p.domain.text != *name {
            let (problem, named, span) = (p.name.text.to_string(), p.domain.text.to_string(), p.domain.span);
            if p.language != Language::Hddl {
                let help = format!("this domain is `{name}`: name it in the problem");
                diagnostics.push(check::CheckError::UnknownDomain { problem, name: named, span, help }.into());
                continue;
            }
            diagnostics
                .push(check::CheckError::ProblemDomainName { problem, named, domain: name.to_string(), span }.into());
        }
        match check::lower_problem(p, &domain.domain, hooks) {
            Ok(problem) => problems.push(problem),
            Err(errs) => diagnostics.extend(errs.into_iter().map(Into::into)),
        }
    }
    (problems, diagnostics)
}
