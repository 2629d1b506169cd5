//! `htnc imitate`, `htnc learn` and `htnc scene`: imitation learning from one demonstration.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use htnc::diagnostics::render;
use htnc::imitation::{self, ImitationError, Profile, Scene, demo, generate};
use htnc::output::imitation::View;
use htnc::planner::{self, Status};
use htnc::{Loaded, Source};

use super::CliError;
use super::common::{self, Format};

/// Imitate a demonstration in a new scene: explain, match objects, plan.
#[derive(clap::Args)]
pub struct Imitate {
    /// The domain file.
    domain: PathBuf,
    /// The demonstration: a SMILE file, or any observation file together with --demo-scene.
    demo: PathBuf,
    /// The new scene (JSON, see the README).
    scene: PathBuf,
    /// The demonstration's initial scene (default: reconstructed from the SMILE file).
    #[arg(long)]
    demo_scene: Option<PathBuf>,
    /// The scene profile (default: the domain's, `DOMAIN.scene.json` beside it, if there is one).
    #[arg(long)]
    profile: Option<PathBuf>,
    /// Stop each stage (explaining, choosing a cover, planning) after this many seconds.
    #[arg(long, value_name = "S", value_parser = common::seconds)]
    timeout: Option<Duration>,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// Also report seconds per phase (read, compile, imitate, render): a text line, or
    /// `timings` in the JSON.
    #[arg(long)]
    timings: bool,
}

/// Add the skill a demonstration shows to the domain as a new method.
#[derive(clap::Args)]
pub struct Learn {
    /// The domain file.
    domain: PathBuf,
    /// The demonstration (any observation file).
    demo: PathBuf,
    /// The new skill's task name.
    #[arg(long)]
    name: String,
    /// Where to write the extended domain.
    #[arg(short, long)]
    output: PathBuf,
    /// The scene profile (default: the domain's, `DOMAIN.scene.json` beside it, if there is one).
    #[arg(long)]
    profile: Option<PathBuf>,
}

/// Print a SMILE demonstration's reconstructed initial scene, or a random new one.
#[derive(clap::Args)]
pub struct SceneCmd {
    /// A SMILE demonstration (its rebuilt initial scene is the template), or a scene.
    demo: PathBuf,
    /// Print a new random scene like the demonstration's, drawn with this seed.
    #[arg(long)]
    seed: Option<u64>,
    /// The scene profile whose rules rebuild the demonstration's scene and make new ones (default: none, no rules).
    #[arg(long)]
    profile: Option<PathBuf>,
}

/// The profile given, else the one beside the domain (`baxter.htn` → `baxter.scene.json`),
/// else the default one (no agents, no rules).
fn profile(given: Option<&Path>, domain: Option<&Path>) -> Result<Result<Profile, ExitCode>, CliError> {
    let beside = domain.map(|d| d.with_extension("scene.json")).filter(|p| p.is_file());
    let Some(path) = given.map(Path::to_path_buf).or(beside) else { return Ok(Ok(Profile::default())) };
    let source = common::read(&path)?;
    Ok(Profile::from_json(&source.text).map_err(|e| fail(&e, &source)))
}

fn fail(e: &ImitationError, source: &Source) -> ExitCode {
    eprint!("{}", render(e, source, common::style()));
    ExitCode::from(1)
}

fn read_json(source: &Source) -> Result<serde_json::Value, ExitCode> {
    serde_json::from_str(&source.text)
        .map_err(|e| fail(&ImitationError::Demo(format!("{}: not JSON: {e}", source.name)), source))
}

fn read_scene(path: &Path, profile: &Profile) -> Result<Result<Scene, ExitCode>, CliError> {
    let source = common::read(path)?;
    Ok(Scene::from_json(&source.text, profile).map_err(|errors| {
        for e in &errors {
            eprint!("{}", render(e, &source, common::style()));
        }
        ExitCode::from(1)
    }))
}

fn demo_scene(demo: &Source, given: Option<&Path>, profile: &Profile) -> Result<Result<Scene, ExitCode>, CliError> {
    if let Some(path) = given {
        return read_scene(path, profile);
    }
    Ok(demo::recorded_scene(demo, profile).map_err(|e| fail(&e, demo)))
}

macro_rules! or_exit {
    ($e:expr) => {
        match $e {
            Ok(v) => v,
            Err(code) => return Ok(code),
        }
    };
}

fn domain_error(loaded: &Loaded, d: &htnc::CompiledDomain, e: &ImitationError) -> ExitCode {
    fail(e, &loaded.sources[d.source])
}

impl Imitate {
    pub fn run(self) -> Result<ExitCode, CliError> {
        let mut timings = common::Timings::start();
        let Some(loaded) = common::load_domain_timed(&self.domain, None, &mut timings)? else {
            return Ok(ExitCode::from(1));
        };
        let d = &loaded.domains[0];
        let Some(obs) = common::read_observations(&loaded, d, &self.demo, &[])? else { return Ok(ExitCode::from(1)) };
        let profile = or_exit!(profile(self.profile.as_deref(), Some(&self.domain))?);
        let demo = or_exit!(demo_scene(&common::read(&self.demo)?, self.demo_scene.as_deref(), &profile)?);
        let scene = or_exit!(read_scene(&self.scene, &profile)?);
        timings.lap("read");
        let options = planner::Options { timeout: self.timeout, ..planner::Options::default() };
        let im = match imitation::imitate(d, &obs, &demo, &scene, &profile, &options) {
            Ok(im) => im,
            Err(e) => return Ok(domain_error(&loaded, d, &e)),
        };
        timings.lap("imitate");
        let view = View { domain: &d.domain, imitation: &im };
        let mut out = match self.format {
            Format::Text => view.text(),
            Format::Json if self.timings => timings.json_with(view.json()),
            Format::Json => common::json(&view.json()),
            Format::Dot => view.dot(),
        };
        if self.timings && self.format == Format::Text {
            timings.lap("render");
            out.push_str(&timings.text());
        }
        common::print(&out)?;
        Ok(if im.outcome.status == Status::Found { ExitCode::SUCCESS } else { ExitCode::from(2) })
    }
}

impl Learn {
    pub fn run(self) -> Result<ExitCode, CliError> {
        let Some(loaded) = common::load_domain(&self.domain)? else { return Ok(ExitCode::from(1)) };
        let d = &loaded.domains[0];
        let Some(obs) = common::read_observations(&loaded, d, &self.demo, &[])? else { return Ok(ExitCode::from(1)) };
        let profile = or_exit!(profile(self.profile.as_deref(), Some(&self.domain))?);
        let text = match imitation::learn(d, &loaded.sources[d.source].text, &obs, &self.name, &profile) {
            Ok(t) => t,
            Err(e) => return Ok(domain_error(&loaded, d, &e)),
        };
        // The result must load cleanly before it is written: nothing half-made reaches disk.
        let out =
            htnc::load(vec![Source::new(self.output.display().to_string(), text.as_str())], &htnc::Hooks::builtin());
        if common::report(&out, false) {
            eprintln!("error: the extended domain does not compile; nothing was written");
            return Ok(ExitCode::from(1));
        }
        std::fs::write(&self.output, &text)
            .map_err(|source| CliError::Io { path: self.output.display().to_string(), source })?;
        let learned = out.domains[0].domain.methods.last().map(|m| m.head.len()).unwrap_or(0);
        eprintln!("learned `{}` ({learned} parameters) into {}", self.name, self.output.display());
        Ok(ExitCode::SUCCESS)
    }
}

impl SceneCmd {
    pub fn run(self) -> Result<ExitCode, CliError> {
        let source = common::read(&self.demo)?;
        let json = or_exit!(read_json(&source));
        let profile = or_exit!(profile(self.profile.as_deref(), None)?);
        let scene = if htnc::explain::smile::is_smile(&json) {
            match demo::scene(&json, &profile) {
                Ok(s) => s,
                Err(e) => return Ok(fail(&e, &source)),
            }
        } else {
            or_exit!(read_scene(&self.demo, &profile)?)
        };
        let scene = match self.seed {
            Some(seed) => generate::new_scene(&scene, &profile, seed),
            None => scene,
        };
        let mut out = scene.to_json();
        out.push('\n');
        common::print(&out)?;
        Ok(ExitCode::SUCCESS)
    }
}
