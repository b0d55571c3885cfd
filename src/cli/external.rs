//! `furnace external`: another renderer run on the exported scenes in independent chunks
//! and judged like furnace's estimators, into the same report as `furnace run`.

use super::export::FormatArg;
use super::progress::Bar;
use super::run::stop_flag;
use super::{bad_input, claim, finish, Inconclusive};
use crate::export::{
    run_external, CommandRenderer, ExternalOptions, Format, Integrator, MitsubaRenderer, Renderer,
};
use crate::report::Report;
use crate::suite::ResolvedSuite;
use std::path::PathBuf;
use std::process::ExitCode;

/// A renderer driven through its API.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum RendererArg {
    /// Mitsuba 3 through its Python API (`pip install mitsuba==3.9.1`).
    Mitsuba3,
}

/// Mitsuba's integrators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum IntegratorArg {
    /// Path tracing with next-event estimation and MIS.
    Path,
    /// Light tracing connected to the sensor.
    Ptracer,
    /// Direct illumination only (judged against the closed form after one bounce).
    Direct,
}

pub struct ExternalArgs {
    pub suite: PathBuf,
    pub renderer: Option<RendererArg>,
    pub command: Option<String>,
    pub format: FormatArg,
    pub variant: String,
    pub integrators: Vec<IntegratorArg>,
    pub spp: u32,
    pub python: Option<PathBuf>,
    pub out: Option<PathBuf>,
    pub seed: Option<u64>,
    pub inconclusive: Inconclusive,
    pub family: Option<crate::gate::RunFamily>,
}

/// The Python that runs Mitsuba: `--python`, `$FURNACE_PYTHON`, the virtual environment
/// that `scripts/mitsuba_venv.sh` makes (`target/mitsuba-venv`, here or in the source
/// tree this binary was built from), or `python3`.
pub fn default_python() -> PathBuf {
    if let Some(p) = std::env::var_os("FURNACE_PYTHON") {
        return p.into();
    }
    let venv = PathBuf::from("target/mitsuba-venv/bin/python");
    let built = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(&venv);
    [venv, built]
        .into_iter()
        .find(|p| p.exists())
        .unwrap_or_else(|| "python3".into())
}

pub fn external(args: ExternalArgs) -> ExitCode {
    let suite = match ResolvedSuite::load(&args.suite) {
        Ok(s) => s,
        Err(e) => return bad_input(e),
    };
    let (label, format, integrators) = match (&args.renderer, &args.command) {
        (Some(_), Some(_)) => return bad_input("give --renderer or --command, not both"),
        (None, None) => {
            return bad_input(
                "give --renderer mitsuba3, or --command 'TEMPLATE {scene} {seed} {spp}'",
            )
        }
        (Some(RendererArg::Mitsuba3), None) => {
            let mut integrators: Vec<Integrator> = args
                .integrators
                .iter()
                .map(|i| match i {
                    IntegratorArg::Path => Integrator::Path,
                    IntegratorArg::Ptracer => Integrator::Ptracer,
                    IntegratorArg::Direct => Integrator::Direct,
                })
                .collect();
            if integrators.is_empty() {
                integrators.push(Integrator::Path);
            }
            (
                format!("mitsuba3 {}", args.variant),
                Format::Mitsuba3,
                integrators,
            )
        }
        (None, Some(_)) => (
            "external".to_string(),
            args.format.format(),
            vec![Integrator::Own],
        ),
    };
    let dir = args.out.clone().unwrap_or_else(|| {
        PathBuf::from("reports").join(match args.renderer {
            Some(_) => format!("{}-mitsuba3-{}", suite.suite.name, args.variant),
            None => format!("{}-external", suite.suite.name),
        })
    });
    let folder = match claim(&dir, true) {
        Ok(f) => f,
        Err(code) => return code,
    };
    // The exported scenes, kept beside the report (a folder a report commit carries over).
    let work = dir.join("scenes");
    let _ = std::fs::remove_dir_all(&work);
    if let Err(e) = std::fs::create_dir_all(&work) {
        return bad_input(format!("cannot create {}: {e}", work.display()));
    }
    let mut renderer: Box<dyn Renderer> = match &args.command {
        Some(t) => Box::new(CommandRenderer::new(t)),
        None => {
            let python = args.python.clone().unwrap_or_else(default_python);
            match MitsubaRenderer::start(&python, &work, &args.variant) {
                Ok(r) => Box::new(r),
                Err(e) => return bad_input(format!("{e}\n(Mitsuba 3 is installed by scripts/mitsuba_venv.sh into target/mitsuba-venv; or give --python)")),
            }
        }
    };
    let stop = stop_flag();
    let options = ExternalOptions {
        seed: args.seed.unwrap_or(suite.suite.seed),
        spp: args.spp,
        integrators,
        label,
        format,
        dictionary: args.command.is_none(),
        work_dir: &work,
        stop: &stop,
        family: args.family,
    };
    let total: u64 = suite
        .cases
        .iter()
        .map(|c| {
            (c.spec.budget.cap().div_ceil(args.spp.max(1) as u64))
                * (c.sensors.len() * options.integrators.len()) as u64
        })
        .sum();
    let bar = Bar::new(total);
    let run = run_external(&suite, renderer.as_mut(), &options, &bar);
    bar.finish();
    let run = match run {
        Ok(r) => r,
        Err(e) => return bad_input(e),
    };
    let mut report = Report::new(&suite, &run);
    report.renderer = Some(format!(
        "{}; one sample is one chunk of {} samples per pixel",
        renderer.version(),
        args.spp
    ));
    finish(&report, &folder, args.inconclusive)
}
