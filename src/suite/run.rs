//! Running a resolved suite: every case × sensor × estimator ("job") in order, each
//! driven by the study engine in rounds of batches over all its replicas, stopping
//! between rounds when the budget is met or Ctrl-C asked to, and judged by the gate. A
//! sharded run does its share of every job's batches instead and leaves them for
//! [`super::merge_shards`], which drives the same engine over the recorded batches.

use super::resolve::{ResolvedCase, ResolvedSuite};
use crate::estimators::Applicability;
use crate::gate::{apply_family, CaseOutcome, FamilyStatement, JobLabels, RunFamily};
use crate::runner::{seed, Shard};
use crate::study::{
    drive, forecast, tune_job, CostForecast, Job, JobPlan, Live, Source, Stopped, StudyError,
};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;
use thiserror::Error;

/// Hears about a run's progress (the command line draws a progress bar from it).
pub trait Observer: Sync {
    /// A job starts; it takes at most `cap` samples.
    fn job_started(&self, _label: &str, _cap: u64) {}
    /// A batch of `samples` samples finished.
    fn sampled(&self, _samples: u64) {}
    /// A job's cost, forecast from a probe before it samples (see [`crate::study::forecast`]).
    fn job_forecast(&self, _label: &str, _forecast: &CostForecast) {}
    /// A job finished (or does not apply).
    fn job_finished(&self, _outcome: &CaseOutcome) {}
}

/// An observer that ignores everything.
pub struct Quiet;
impl Observer for Quiet {}

/// The run's seed and its stop flag (set by Ctrl-C).
pub struct RunOptions<'a> {
    pub seed: u64,
    pub stop: &'a AtomicBool,
    /// A run-level correction overriding the suite's `family`.
    pub family: Option<RunFamily>,
}

/// What a run (or a merge of shards) concluded.
#[derive(Clone, Debug)]
pub struct SuiteRun {
    pub seed: u64,
    pub outcomes: Vec<CaseOutcome>,
    /// Ctrl-C stopped it: `outcomes` holds what finished.
    pub interrupted: bool,
    /// Jobs not started because of the interruption.
    pub not_run: Vec<String>,
    pub seconds: f64,
    /// How many shards it was merged from (1: an unsharded run).
    pub shards: u64,
    /// The run's false-alarm rate and the correction that holds it.
    pub family: FamilyStatement,
}

impl SuiteRun {
    /// A run of nothing yet.
    pub fn new(seed: u64, shards: u64) -> Self {
        Self {
            seed,
            outcomes: Vec::new(),
            interrupted: false,
            not_run: Vec::new(),
            seconds: 0.0,
            shards,
            family: FamilyStatement {
                correction: "none".into(),
                jobs: 0,
                family_wise: 0.0,
            },
        }
    }

    /// Applies the suite's run-level correction (or `family`, which overrides it) and
    /// states the run's false-alarm rate.
    pub fn conclude(&mut self, family: Option<RunFamily>) -> Result<(), StudyError> {
        self.family = apply_family(&mut self.outcomes, family)?;
        Ok(())
    }
}

#[derive(Debug, Error)]
pub enum SuiteRunError {
    #[error(transparent)]
    Study(#[from] StudyError),
    #[error("case {case:?} has a wall-time budget, which cannot be split into shards reproducibly; give it a sample count, a target relative standard error or a bias")]
    WallTimeShard { case: String },
}

/// Which job of a suite: its case and the places of its sensor and estimator there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct JobKey {
    pub case: usize,
    pub sensor: usize,
    pub estimator: usize,
}

/// One job of a suite, resolved once: its key, name, report labels and applicability.
pub struct SuiteJob<'s> {
    pub key: JobKey,
    pub name: String,
    pub labels: JobLabels,
    pub case: &'s ResolvedCase,
    pub applicability: Applicability,
    /// The job's seed under the run's seed ([`seed::job`]).
    pub seed: u64,
}

impl<'s> SuiteJob<'s> {
    fn new(case: &'s ResolvedCase, sensor: usize, estimator: usize, run_seed: u64) -> Self {
        let (s, e) = (&case.sensors[sensor], &case.estimators[estimator]);
        let (_, source) = e.expected(sensor, s);
        Self {
            key: JobKey {
                case: case.index,
                sensor,
                estimator,
            },
            name: format!("{} / {}[{sensor}] / {}", case.spec.name, s.kind, e.name),
            labels: JobLabels {
                case: case.spec.name.clone(),
                scene: case.scene_name().into(),
                sensor: s.kind.into(),
                sensor_index: sensor,
                estimator: e.name.into(),
                planted: e.planted,
                expected_source: source.to_owned(),
            },
            case,
            applicability: e.estimator.applies(&case.scene, s.sensor.as_ref()),
            seed: seed::job(
                run_seed,
                [case.index as u64, sensor as u64, estimator as u64],
            ),
        }
    }

    /// The study engine's view of it.
    pub fn job(&self) -> Job<'_> {
        let (s, e) = (
            &self.case.sensors[self.key.sensor],
            &self.case.estimators[self.key.estimator],
        );
        Job {
            name: &self.name,
            scene: &self.case.scene,
            sensor: s.sensor.as_ref(),
            estimator: e.estimator.as_ref(),
            expected: e.expected(self.key.sensor, s).0,
            budget: self.case.spec.budget,
            alpha: self.case.spec.alpha,
            replicas: self.case.spec.replicas,
            batch_size: self.case.spec.batch_size,
            seed: self.seed,
            sampler: self.case.spec.sampler,
            tuning: None,
        }
    }

    /// The outcome of a job that does not apply.
    pub fn not_applicable(&self, reason: String) -> CaseOutcome {
        CaseOutcome::not_applicable(&self.labels, &self.job(), reason)
    }

    /// Drives the job over `source` and judges it; `None` when it was interrupted before
    /// any sample.
    pub fn conclude(
        &self,
        job: &Job,
        plan: &JobPlan,
        source: &mut dyn Source,
        clock: &dyn Fn() -> f64,
    ) -> Result<Option<CaseOutcome>, StudyError> {
        let sampled = drive(job, plan, source, clock)?;
        if sampled.stopped == Stopped::Interrupted && sampled.samples == 0 {
            return Ok(None);
        }
        Ok(Some(CaseOutcome::judged(
            &self.labels,
            job,
            plan,
            &sampled,
            &self.case.spec.sensitivity(),
        )))
    }
}

/// Every job of the suite under run seed `seed`, in report order.
pub fn jobs(suite: &ResolvedSuite, seed: u64) -> Vec<SuiteJob<'_>> {
    suite
        .cases
        .iter()
        .flat_map(|c| {
            (0..c.sensors.len()).flat_map(move |s| {
                (0..c.estimators.len()).map(move |e| SuiteJob::new(c, s, e, seed))
            })
        })
        .collect()
}

/// Runs every job of `suite`.
pub fn run_suite(
    suite: &ResolvedSuite,
    options: &RunOptions,
    observer: &dyn Observer,
) -> Result<SuiteRun, StudyError> {
    let start = Instant::now();
    let mut run = SuiteRun::new(options.seed, 1);
    let stop = || options.stop.load(Ordering::Relaxed);
    let sampled = |n| observer.sampled(n);
    for sj in jobs(suite, options.seed) {
        if run.interrupted || stop() {
            run.interrupted = true;
            run.not_run.push(sj.name);
            continue;
        }
        let outcome = match &sj.applicability {
            Applicability::NotApplicable { reason } => sj.not_applicable(reason.clone()),
            Applicability::Applies => {
                // Tuned first: the budget, the forecast and the samples are all the
                // tuned estimator's, and a wall-time budget's clock starts after.
                let tuned = tune_job(&sj.job());
                let job = tuned.job(sj.job());
                let plan = job.plan()?;
                observer.job_forecast(&sj.name, &forecast(&job, &plan));
                observer.job_started(&sj.name, plan.cap());
                let job_start = Instant::now();
                let clock = || job_start.elapsed().as_secs_f64();
                let mut source = Live {
                    stop: &stop,
                    sampled: &sampled,
                    ..Live::new(&job)
                };
                let outcome = sj.conclude(&job, &plan, &mut source, &clock)?;
                if stop() {
                    run.interrupted = true;
                }
                match outcome {
                    Some(o) => o,
                    None => {
                        run.not_run.push(sj.name);
                        continue;
                    }
                }
            }
        };
        observer.job_finished(&outcome);
        run.outcomes.push(outcome);
    }
    run.conclude(options.family.or(suite.suite.family))?;
    run.seconds = start.elapsed().as_secs_f64();
    Ok(run)
}

/// The samples a run (or one shard of it) takes at most: its progress bar's length. A
/// bias budget counts at its cap (its plan needs the pilot).
pub fn planned_samples(suite: &ResolvedSuite, seed: u64, shard: Option<Shard>) -> u64 {
    jobs(suite, seed)
        .iter()
        .filter(|sj| sj.applicability.applies())
        .map(|sj| {
            let job = sj.job();
            let plan = JobPlan::new(job.seed, job.replicas, job.budget.cap(), job.batch_size);
            match shard {
                None => plan.cap(),
                Some(sh) => plan
                    .replica(0)
                    .shard_batches(sh)
                    .map(|b| {
                        (plan.samples_in(b.end) - plan.samples_in(b.start)) * plan.replicas as u64
                    })
                    .unwrap_or(0),
            }
        })
        .sum()
}
