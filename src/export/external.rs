//! `furnace external`: another renderer gated like furnace's own estimators. Each case ×
//! sensor is exported ([`super::export_suite`]), the renderer renders it in independent
//! chunks of `spp` samples per pixel with seeds of their own, and each chunk's mean is one
//! sample of the gate's one-sample test. The chunks come to the study engine as batches
//! of one sample ([`RendererSource`]), so budgets, replicas, curves, verdicts and the
//! report are those of `furnace run`.
//!
//! A case's budget counts renderer samples per pixel: `{"samples": N}` is `⌈N / spp⌉`
//! chunks (at least two per replica). A bias budget plans from a pilot of furnace's own
//! estimator, so it is refused here.

use super::manifest::{export_suite, Entry, Format};
use super::model::Meter;
use super::renderer::{Renderer, RendererError, MAX_SPP_PER_PIXEL};
use super::source::{RendererEstimator, RendererSource, MAX_CHUNKS};
use crate::estimators::Applicability;
use crate::gate::{CaseOutcome, JobLabels, RunFamily};
use crate::runner::seed;
use crate::scene::named::Truncated;
use crate::study::{drive, Budget, Job, JobPlan, Stopped, StudyError};
use crate::suite::{Expected, Observer, ResolvedCase, ResolvedSuite, SuiteRun};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;
use thiserror::Error;

/// An integrator of the renderer's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    /// Mitsuba's `path`: unidirectional path tracing with next-event estimation and MIS,
    /// no depth limit, Russian roulette from depth 5.
    Path,
    /// Mitsuba's `ptracer`: light tracing, each light vertex connected to the sensor.
    Ptracer,
    /// Mitsuba's `direct`: emission and direct illumination, one bounce (judged against
    /// the closed form truncated after one bounce).
    Direct,
    /// Whatever the command runs.
    Own,
}

impl Integrator {
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Path => "path",
            Integrator::Ptracer => "ptracer",
            Integrator::Direct => "direct",
            Integrator::Own => "command",
        }
    }

    /// Mitsuba's description of it (Mitsuba 3.9 chooses the passes of a render itself).
    pub fn mitsuba(self) -> serde_json::Value {
        match self {
            Integrator::Path | Integrator::Own => {
                serde_json::json!({"type": "path", "max_depth": -1, "rr_depth": 5})
            }
            Integrator::Ptracer => {
                serde_json::json!({"type": "ptracer", "max_depth": -1, "rr_depth": 5})
            }
            Integrator::Direct => serde_json::json!({"type": "direct"}),
        }
    }

    /// The bounces it stops after, if it does.
    fn max_bounce(self) -> Option<usize> {
        (self == Integrator::Direct).then_some(1)
    }

    fn applies(self, meter: &Meter) -> Applicability {
        match (self, meter) {
            (Integrator::Ptracer, Meter::Radiance { .. }) => Applicability::not(
                "Mitsuba's ptracer connects light vertices to the sensor, and a radiance meter is a delta in position and direction: no light path can reach it",
            ),
            _ => Applicability::Applies,
        }
    }
}

#[derive(Debug, Error)]
pub enum ExternalError {
    #[error(transparent)]
    Renderer(#[from] RendererError),
    #[error(transparent)]
    Study(#[from] StudyError),
    #[error("case {case:?}: a bias budget plans its samples from a pilot of furnace's own estimator; for another renderer give `samples` or `target_rse` (counted in samples per pixel)")]
    BiasBudget { case: String },
    #[error("--spp {0} is outside [1, {MAX_SPP_PER_PIXEL}] (Mitsuba accumulates a pixel in float32: see `furnace external --help`)")]
    Spp(u32),
    #[error("case {case:?}: {chunks} chunks of {spp} samples per pixel are more than {MAX_CHUNKS}; raise --spp or lower the budget")]
    TooManyChunks { case: String, chunks: u64, spp: u32 },
    #[error("cannot write the exported scenes into {dir}: {source}")]
    Write {
        dir: PathBuf,
        source: std::io::Error,
    },
}

/// How to run the renderer over a suite.
pub struct ExternalOptions<'a> {
    pub seed: u64,
    /// Samples per pixel of one chunk.
    pub spp: u32,
    pub integrators: Vec<Integrator>,
    /// What the job's estimator column says before the integrator (e.g. `mitsuba3 scalar_rgb`).
    pub label: String,
    /// The format of the scene files the renderer reads.
    pub format: Format,
    /// Mitsuba 3's Python dictionary rather than its XML file (the driver loads the
    /// dictionary, whose integrator it sets).
    pub dictionary: bool,
    /// Where the exported scenes are written.
    pub work_dir: &'a Path,
    pub stop: &'a AtomicBool,
    pub family: Option<RunFamily>,
}

/// Chunks of `spp` samples per pixel that `samples` per pixel come to.
fn chunks(samples: u64, spp: u32) -> u64 {
    samples.div_ceil(spp as u64)
}

/// The case's budget counted in chunks.
fn chunk_budget(case: &ResolvedCase, spp: u32) -> Result<Budget, ExternalError> {
    let min = 2 * case.spec.replicas.max(1) as u64;
    let b = match case.spec.budget {
        Budget::Samples(n) => Budget::Samples(chunks(n, spp).max(min)),
        Budget::TargetRse {
            relative_std_error,
            max_samples,
        } => Budget::TargetRse {
            relative_std_error,
            max_samples: chunks(max_samples, spp).max(min),
        },
        Budget::WallTime {
            seconds,
            max_samples,
        } => Budget::WallTime {
            seconds,
            max_samples: chunks(max_samples, spp).max(min),
        },
        Budget::Bias { .. } => {
            return Err(ExternalError::BiasBudget {
                case: case.spec.name.clone(),
            })
        }
    };
    if b.cap() > MAX_CHUNKS {
        return Err(ExternalError::TooManyChunks {
            case: case.spec.name.clone(),
            chunks: b.cap(),
            spp,
        });
    }
    Ok(b)
}

/// What `integrator` is judged against on sensor `k` of `case`, and its source; `Err`
/// with the reason when it cannot be.
fn expected(
    case: &ResolvedCase,
    k: usize,
    integrator: Integrator,
) -> Result<(Vec<f64>, String), String> {
    let s = &case.sensors[k];
    let Some(bounces) = integrator.max_bounce() else {
        return Ok((s.expected.clone(), s.source.clone()));
    };
    if !matches!(case.spec.expected, Expected::ClosedForm) {
        return Err(format!(
            "{} stops after {bounces} bounce, and the case gives the values of the full transport",
            integrator.name()
        ));
    }
    let built = case
        .spec
        .scene
        .recipe()
        .build()
        .map_err(|e| e.to_string())?;
    let analytic = built.analytic.ok_or("the scene has no closed form")?;
    let truncated = Truncated {
        scene: analytic.as_ref(),
        max_bounce: bounces,
    };
    let values = s
        .sensor
        .closed_form(&truncated)
        .map_err(|e| e.to_string())?;
    Ok((
        values,
        format!(
            "closed form truncated after {bounces} bounce (Σₖ₌₀^{bounces} Tᵏ Le): {}",
            case.spec.scene.recipe().closed_form()
        ),
    ))
}

/// Runs the renderer over every case × sensor × integrator of `suite`. The exported
/// scenes are written into `options.work_dir` (with `manifest.json`).
pub fn run_external(
    suite: &ResolvedSuite,
    renderer: &mut dyn Renderer,
    options: &ExternalOptions,
    observer: &dyn Observer,
) -> Result<SuiteRun, ExternalError> {
    if !(1..=MAX_SPP_PER_PIXEL).contains(&options.spp) {
        return Err(ExternalError::Spp(options.spp));
    }
    let budgets = suite
        .cases
        .iter()
        .map(|c| chunk_budget(c, options.spp))
        .collect::<Result<Vec<_>, _>>()?;
    let export = export_suite(suite, options.format);
    let write_err = |source| ExternalError::Write {
        dir: options.work_dir.to_owned(),
        source,
    };
    std::fs::create_dir_all(options.work_dir).map_err(write_err)?;
    for (name, bytes) in &export.files {
        std::fs::write(options.work_dir.join(name), bytes).map_err(write_err)?;
    }
    let start = Instant::now();
    let mut run = SuiteRun::new(options.seed, 1);
    let stop = || options.stop.load(Ordering::Relaxed);
    for case in &suite.cases {
        for (k, sensor) in case.sensors.iter().enumerate() {
            let entry: Option<&Entry> = export
                .manifest
                .exported
                .iter()
                .find(|e| e.case_index == case.index && e.sensor_index == k);
            let skipped = export
                .manifest
                .not_exported
                .iter()
                .find(|s| s.case == case.spec.name && s.sensor_index.is_none_or(|i| i == k));
            for (i, &integrator) in options.integrators.iter().enumerate() {
                let name = format!("{} {}", options.label, integrator.name());
                let job_name = format!("{} / {}[{k}] / {name}", case.spec.name, sensor.kind);
                if run.interrupted || stop() {
                    run.interrupted = true;
                    run.not_run.push(job_name);
                    continue;
                }
                let (values, source, reason) = match (entry, expected(case, k, integrator)) {
                    (None, _) => (
                        sensor.expected.clone(),
                        sensor.source.clone(),
                        Some(format!(
                            "not exported to {}: {}",
                            options.format.name(),
                            skipped.map_or("?", |s| s.reason.as_str())
                        )),
                    ),
                    (Some(_), Err(r)) => (sensor.expected.clone(), sensor.source.clone(), Some(r)),
                    (Some(e), Ok((v, s))) => {
                        let r = match integrator
                            .applies(e.meter.as_ref().expect("an exported entry has its meter"))
                        {
                            Applicability::NotApplicable { reason } => Some(reason),
                            Applicability::Applies => None,
                        };
                        (v, s, r)
                    }
                };
                let estimator = RendererEstimator {
                    name: format!("{name} ({} spp per chunk)", options.spp),
                    applicability: reason
                        .clone()
                        .map_or(Applicability::Applies, Applicability::not),
                };
                let labels = JobLabels {
                    case: case.spec.name.clone(),
                    scene: case.scene_name().into(),
                    sensor: sensor.kind.into(),
                    sensor_index: k,
                    estimator: name.clone(),
                    planted: false,
                    expected_source: source,
                };
                let job = Job {
                    name: &job_name,
                    scene: &case.scene,
                    sensor: sensor.sensor.as_ref(),
                    estimator: &estimator,
                    expected: &values,
                    budget: budgets[case.index],
                    alpha: case.spec.alpha,
                    replicas: case.spec.replicas,
                    batch_size: Some(1),
                    sampler: crate::runner::Sampler::Pseudo,
                    tuning: None,
                    seed: seed::job(
                        options.seed,
                        [case.index as u64, k as u64, (1 << 32) + i as u64],
                    ),
                };
                if let Some(reason) = reason {
                    let o = CaseOutcome::not_applicable(&labels, &job, reason);
                    observer.job_finished(&o);
                    run.outcomes.push(o);
                    continue;
                }
                let entry = entry.expect("applicable jobs are exported");
                let file = options
                    .work_dir
                    .join(match (options.format, options.dictionary) {
                        (Format::Mitsuba3, true) => &entry.files[1],
                        _ => &entry.files[0],
                    });
                renderer.load(&file, &integrator.mitsuba(), entry.measurements)?;
                let plan = JobPlan::new(job.seed, job.replicas, job.budget.cap(), Some(1));
                observer.job_started(&job_name, plan.cap());
                let mut source = RendererSource {
                    renderer,
                    spp: options.spp,
                    measurements: entry.measurements,
                    base: job.seed as u32,
                    batches: plan.batches(),
                    stop: &stop,
                    observer,
                    error: None,
                };
                let job_start = Instant::now();
                let clock = || job_start.elapsed().as_secs_f64();
                let sampled = drive(&job, &plan, &mut source, &clock)?;
                if let Some(e) = source.error {
                    return Err(e.into());
                }
                if stop() {
                    run.interrupted = true;
                }
                if sampled.stopped == Stopped::Interrupted && sampled.samples == 0 {
                    run.not_run.push(job_name);
                    continue;
                }
                let o =
                    CaseOutcome::judged(&labels, &job, &plan, &sampled, &case.spec.sensitivity());
                observer.job_finished(&o);
                run.outcomes.push(o);
            }
        }
    }
    run.conclude(options.family.or(suite.suite.family))?;
    run.seconds = start.elapsed().as_secs_f64();
    Ok(run)
}
