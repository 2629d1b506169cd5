//! What several subcommands share: reading files, printing diagnostics, output formats.

use std::io::IsTerminal;
use std::mem::ManuallyDrop;
use std::path::{Path, PathBuf};
use std::time::Duration;

use htnc::diagnostics::{Style, render};
use htnc::explain::{ObservationError, Observations};
use htnc::ir::Fact;
use htnc::pipeline::LoadedProblem;
use htnc::{CompiledDomain, Hooks, Loaded, Source};

use super::CliError;

/// Output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Readable text.
    Text,
    /// JSON.
    Json,
    /// Graphviz DOT.
    Dot,
}

/// Parses a time limit in seconds (clap's value parser for every duration flag), as
/// [`htnc::deadline::timeout`] reads one.
pub fn seconds(text: &str) -> Result<Duration, String> {
    let t: f64 = text.trim().parse().map_err(|_| format!("`{text}` is not a number of seconds"))?;
    htnc::deadline::timeout(t)
        .ok_or_else(|| format!("a time limit is a finite number of seconds, at least 0, not `{text}`"))
}

/// Reads a file as a source named by the path as given.
pub fn read(path: &Path) -> Result<Source, CliError> {
    Source::read(path).map_err(|source| CliError::Io { path: path.display().to_string(), source })
}

/// What a command loads, never freed: the process ends soon after and the kernel takes the
/// memory back at once, where dropping a compiled domain's tables and an observed run's states
/// took 1-4% of a command's instructions (3.7% of checking Monroe).
pub type Kept<T> = ManuallyDrop<T>;

/// Loads files with the built-in hooks.
pub fn load(paths: &[PathBuf]) -> Result<Kept<Loaded>, CliError> {
    load_timed(paths, &mut Timings::start())
}

/// `load`, timing the reading and the compiling.
pub fn load_timed(paths: &[PathBuf], timings: &mut Timings) -> Result<Kept<Loaded>, CliError> {
    let sources = paths.iter().map(|p| read(p)).collect::<Result<Vec<_>, _>>()?;
    timings.lap("read");
    let loaded = htnc::load(sources, &Hooks::builtin());
    timings.lap("compile");
    Ok(ManuallyDrop::new(loaded))
}

/// Seconds per phase of one command, for `--timings`: each lap is the time since the last.
#[derive(Debug)]
pub struct Timings {
    last: std::time::Instant,
    phases: Vec<(&'static str, f64)>,
}

impl Timings {
    /// Starts the clock.
    pub fn start() -> Timings {
        Timings { last: std::time::Instant::now(), phases: Vec::new() }
    }

    /// Adds the time since the last lap to `phase`.
    pub fn lap(&mut self, phase: &'static str) {
        let now = std::time::Instant::now();
        let seconds = (now - self.last).as_secs_f64();
        self.last = now;
        match self.phases.iter_mut().find(|(p, _)| *p == phase) {
            Some((_, s)) => *s += seconds,
            None => self.phases.push((phase, seconds)),
        }
    }

    /// `{"read": S, "compile": S, …}`.
    pub fn json(&self) -> serde_json::Value {
        self.phases.iter().map(|(p, s)| (p.to_string(), serde_json::json!(s))).collect::<serde_json::Map<_, _>>().into()
    }

    /// `timings: read S s, compile S s, …`.
    pub fn text(&self) -> String {
        let parts: Vec<String> = self.phases.iter().map(|(p, s)| format!("{p} {s:.6} s")).collect();
        format!("timings: {}\n", parts.join(", "))
    }

    /// Renders `value` (a JSON object) with the timings (the render phase closed first) under
    /// `timings`. The object's text gets one more member: going through a `serde_json::Value`
    /// would turn counts past 64 bits into floats.
    pub fn json_with(&mut self, value: impl serde::Serialize) -> String {
        let compact = serde_json::to_string(&value);
        self.lap("render");
        let timings = self.json().to_string();
        match compact {
            Ok(text) => htnc::output::pretty::layout(&match text.strip_suffix('}') {
                Some("{") => format!("{{\"timings\":{timings}}}"),
                Some(members) => format!("{members},\"timings\":{timings}}}"),
                None => text,
            }),
            Err(e) => json_error(&e),
        }
    }
}

/// The style for stderr: fancy on a terminal, plain when piped.
pub fn style() -> Style {
    if std::io::stderr().is_terminal() { Style { fancy: true, width: 100 } } else { Style::PLAIN }
}

/// Prints the diagnostics to stderr (notes only when `notes`); returns whether any was an
/// error.
pub fn report(loaded: &Loaded, notes: bool) -> bool {
    let style = style();
    for (i, d) in &loaded.diagnostics {
        if notes || miette::Diagnostic::severity(d) != Some(miette::Severity::Advice) {
            eprint!("{}", render(d, &loaded.sources[*i], style));
        }
    }
    loaded.has_errors()
}
/// The problem of a file to work on: the one named, or the file's only one.
pub fn choose_problem<'l>(loaded: &'l Loaded, file: &Path, name: Option<&str>) -> Result<&'l LoadedProblem, CliError> {
    let from_file: Vec<&LoadedProblem> = loaded.problems_from(&file.display().to_string()).collect();
    let chosen = match name {
        Some(n) => from_file.iter().find(|p| p.problem.name.as_str() == htnc::syntax::canonical(n)),
        None if from_file.len() == 1 => from_file.first(),
        None if from_file.is_empty() => None,
        None => {
            let names: Vec<String> = from_file.iter().map(|p| p.problem.name.to_string()).collect();
            return Err(CliError::Usage(format!(
                "{} holds {} problems ({}); choose one with --name",
                file.display(),
                names.len(),
                names.join(", ")
            )));
        }
    };
    chosen.copied().ok_or_else(|| CliError::Usage(format!("no such problem in {}", file.display())))
}

/// Loads one domain file; `None` when its diagnostics (printed) include an error.
pub fn load_domain(path: &Path) -> Result<Option<Kept<Loaded>>, CliError> {
    load_domain_with(path, None)
}

/// Loads a domain file, and a problem file with it if given; `None` when the diagnostics
/// (printed) include an error.
pub fn load_domain_with(path: &Path, problem: Option<&Path>) -> Result<Option<Kept<Loaded>>, CliError> {
    load_domain_timed(path, problem, &mut Timings::start())
}

/// `load_domain_with`, timing the reading and the compiling.
pub fn load_domain_timed(
    path: &Path,
    problem: Option<&Path>,
    timings: &mut Timings,
) -> Result<Option<Kept<Loaded>>, CliError> {
    let mut paths = vec![path.to_path_buf()];
    paths.extend(problem.map(Path::to_path_buf));
    let loaded = load_timed(&paths, timings)?;
    if report(&loaded, false) {
        return Ok(None);
    }
    if loaded.domains.is_empty() {
        return Err(CliError::Usage(format!("{} holds no domain", path.display())));
    }
    Ok(Some(loaded))
}

/// Reads observations for a domain; `None` when the file's diagnostics (printed) stop it.
pub fn read_observations(
    loaded: &Loaded,
    d: &CompiledDomain,
    path: &Path,
    background: &[Fact],
) -> Result<Option<Kept<Observations>>, CliError> {
    let source = read(path)?;
    match htnc::explain::observations::read_in(&source, &d.domain, background) {
        Ok(obs) => Ok(Some(ManuallyDrop::new(obs))),
        Err(errors) => {
            for e in &errors {
                match e {
                    // A condition failed: its span is in the domain, not the observations.
                    ObservationError::Eval { step, source: cause } => {
                        eprintln!("htnc::observations::eval: while replaying action {step} of {}:", source.name);
                        eprint!("{}", render(cause, &loaded.sources[d.source], style()));
                    }
                    other => eprint!("{}", render(other, &source, style())),
                }
            }
            Ok(None)
        }
    }
}

/// Pretty JSON with a final newline (arrays of scalars on one line: `htnc::output::pretty`).
pub fn json(value: &impl serde::Serialize) -> String {
    htnc::output::pretty::pretty(value).unwrap_or_else(|e| json_error(&e))
}

/// `{"error": MESSAGE}`, for output that could not be serialised.
fn json_error(e: &serde_json::Error) -> String {
    htnc::output::pretty::layout(&serde_json::json!({ "error": e.to_string() }).to_string())
}

/// Writes command output to stdout. A closed pipe (`htnc … | head`) ends output quietly.
pub fn print(out: &str) -> Result<(), CliError> {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    match stdout.write_all(out.as_bytes()).and_then(|()| stdout.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(CliError::Io { path: "standard output".to_string(), source: e })
        }
        _ => Ok(()),
    }
}

/// How the planner orders its choices: `--ordering` and `--satisfier-order`.
#[derive(clap::Args, Clone, Copy, Debug)]
pub struct Choices {
    /// `interleaved`: SHOP2's partial-order decomposition, any ready task next in SHOP3's
    /// order (the subtrees of unordered subtasks may interleave; the default, and for HDDL:
    /// `subtree-first`, the same with the innermost task's subtasks tried first);
    /// `contiguous`: each task's subtree one run.
    #[arg(long, value_enum)]
    ordering: Option<OrderingArg>,
    /// The order of a condition's satisfiers: `declaration` (axioms as written) or `shop3`
    /// (later axioms first, as SHOP3 proves them); default: `shop3` for a SHOP2 file read as
    /// it is, `declaration` otherwise.
    #[arg(long, value_enum, value_name = "ORDER")]
    satisfier_order: Option<SatisfierArg>,
    /// Prune a compound task that recurs below itself with the same arguments in the same
    /// state (on by default for HDDL domains).
    #[arg(long, overrides_with = "no_loop_check")]
    loop_check: bool,
    /// Do not prune recurring tasks, even in an HDDL domain.
    #[arg(long)]
    no_loop_check: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum OrderingArg {
    Interleaved,
    SubtreeFirst,
    Contiguous,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum SatisfierArg {
    Declaration,
    Shop3,
}

impl Choices {
    /// The planner's ordering, when given.
    pub fn ordering(&self) -> Option<htnc::planner::Ordering> {
        self.ordering.map(|o| match o {
            OrderingArg::Interleaved => htnc::planner::Ordering::Interleaved,
            OrderingArg::SubtreeFirst => htnc::planner::Ordering::SubtreeFirst,
            OrderingArg::Contiguous => htnc::planner::Ordering::Contiguous,
        })
    }

    /// Whether to check for loops, when given.
    pub fn loop_check(&self) -> Option<bool> {
        if self.loop_check {
            Some(true)
        } else if self.no_loop_check {
            Some(false)
        } else {
            None
        }
    }

    /// The satisfier order, when given.
    pub fn satisfiers(&self) -> Option<htnc::logic::SatisfierOrder> {
        self.satisfier_order.map(|s| match s {
            SatisfierArg::Declaration => htnc::logic::SatisfierOrder::Declaration,
            SatisfierArg::Shop3 => htnc::logic::SatisfierOrder::Shop3,
        })
    }
}
