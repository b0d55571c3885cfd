//! The engine: a job's rounds of batches over all its replicas, from a source of batches
//! (sampled live, or recorded by shards), folded as they come into one streaming tally
//! per replica and measurement.
//!
//! Memory is `O(replicas × measurements + log batches)`, whatever the sample count: a
//! replica keeps its running tally, and at the prefix points the curve reports (1, 2, 4, …
//! batches) only the aggregates the curve needs. Each replica's batches are folded in
//! batch order, and the replicas are pooled in replica order, so every number is the
//! same for any thread count and any split into shards.

use super::clock::cpu_timed;
use super::{next_round, JobPlan, Stopped, StudyError};
use crate::estimators::{sample_batch_until, BatchRecord, BatchTally, Estimate, Estimator};
use crate::runner::{self, RunError, Sampler, Tally};
use crate::scene::Scene;
use crate::sensors::Sensor;
use crate::stats::Accumulator;
use serde::{Deserialize, Serialize};

use super::Job;

/// Relative errors at or below this are rounding: the estimator is exact.
pub const ROUNDING: f64 = 1e-12;

/// Bytes of batch tallies the live source holds at once (besides the replicas' tallies):
/// it samples fewer batches at a time when each is large (a camera of many pixels).
const IN_FLIGHT_BYTES: usize = 32 << 20;

/// One point of the convergence curve: after `samples` samples per replica.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CurvePoint {
    pub samples: u64,
    /// `√(mean over replicas and measurements of (estimate − expected)²)`.
    pub rmse: f64,
    /// `rmse` over the root mean square of the expected values (`None` when they are 0).
    pub relative_rmse: Option<f64>,
    /// Mean CPU time per replica to get there (the sampling threads', summed over batches).
    pub seconds: f64,
}

impl CurvePoint {
    /// The error is above rounding (and finite): it can go on a log axis.
    pub fn resolved(&self) -> bool {
        let e = self.relative_rmse.unwrap_or(self.rmse);
        e.is_finite()
            && e > if self.relative_rmse.is_some() {
                ROUNDING
            } else {
                0.0
            }
    }
}

/// Where a job's batches come from.
pub trait Source {
    /// Hands batches `[from, to)` of every replica to `fold` (each replica's in batch
    /// order); `Ok(false)` if it was interrupted (what was handed over stays folded).
    fn round(
        &mut self,
        plan: &JobPlan,
        from: u64,
        to: u64,
        fold: &mut dyn FnMut(u32, BatchRecord) -> Result<(), StudyError>,
    ) -> Result<bool, StudyError>;
}

/// Samples the batches on the current rayon pool, each timed by the CPU time of the
/// thread that sampled it ([`cpu_timed`]).
pub struct Live<'a> {
    pub scene: &'a Scene,
    pub sensor: &'a dyn Sensor,
    pub estimator: &'a dyn Estimator,
    /// Checked between groups of batches: `true` stops the round.
    pub stop: &'a (dyn Fn() -> bool + Sync),
    /// Told the sample count of every finished batch.
    pub sampled: &'a (dyn Fn(u64) + Sync),
}

impl<'a> Live<'a> {
    pub fn new(job: &Job<'a>) -> Self {
        Self {
            scene: job.scene,
            sensor: job.sensor,
            estimator: job.estimator,
            stop: &|| false,
            sampled: &|_| {},
        }
    }

    /// Batches sampled at once: as many as [`IN_FLIGHT_BYTES`] allows, at most
    /// [`runner::BATCHES_IN_FLIGHT`], and never fewer than one per thread (a pool wider
    /// than that bound takes one each). The group's size never changes the result.
    fn group(&self) -> usize {
        let cells = self.sensor.measurements() * self.estimator.terms().max(1);
        let bytes = (cells * std::mem::size_of::<Accumulator>()).max(1);
        (IN_FLIGHT_BYTES / bytes)
            .min(runner::BATCHES_IN_FLIGHT)
            .max(rayon::current_num_threads())
    }
}

impl Source for Live<'_> {
    fn round(
        &mut self,
        plan: &JobPlan,
        from: u64,
        to: u64,
        fold: &mut dyn FnMut(u32, BatchRecord) -> Result<(), StudyError>,
    ) -> Result<bool, StudyError> {
        // Batch-major, so that an interruption leaves the replicas within one batch of
        // each other.
        let items = (from..to).flat_map(|b| (0..plan.replicas).map(move |r| (r, b)));
        let mut failed = None;
        // A replica whose batch was abandoned mid-way (a stop inside it) folds none of its
        // later batches: a replica's batches are folded in order, without gaps.
        let mut broken = vec![false; plan.replicas as usize];
        let complete = runner::in_order(
            items,
            self.group(),
            |&(r, b)| {
                // The batch's time is the CPU time of the thread that sampled it.
                let (rec, cpu) = cpu_timed(|| {
                    sample_batch_until(
                        self.scene,
                        self.sensor,
                        self.estimator,
                        &plan.replica(r),
                        plan.sampler,
                        b,
                        self.stop,
                    )
                });
                let rec = rec.map(|mut rec| {
                    rec.tally.seconds = cpu;
                    rec
                });
                if let Some(rec) = &rec {
                    (self.sampled)(rec.samples);
                }
                rec
            },
            |&(r, _), rec| match rec {
                Some(rec) if failed.is_none() && !broken[r as usize] => {
                    if let Err(e) = fold(r, rec) {
                        failed = Some(e);
                    }
                }
                Some(_) => {}
                None => broken[r as usize] = true,
            },
            self.stop,
        );
        match failed {
            Some(e) => Err(e),
            None => Ok(complete && !broken.contains(&true)),
        }
    }
}

/// Batches recorded earlier (by the shards of a run), per replica in batch order.
pub struct Recorded {
    pub replicas: Vec<Vec<BatchRecord>>,
}

impl Source for Recorded {
    fn round(
        &mut self,
        plan: &JobPlan,
        from: u64,
        to: u64,
        fold: &mut dyn FnMut(u32, BatchRecord) -> Result<(), StudyError>,
    ) -> Result<bool, StudyError> {
        for r in 0..plan.replicas {
            let batches = self
                .replicas
                .get(r as usize)
                .ok_or(StudyError::Run(RunError::MissingBatch(from)))?;
            for b in from..to {
                let rec = batches
                    .get(b as usize)
                    .ok_or(StudyError::Run(RunError::MissingBatch(b)))?;
                fold(r, rec.clone())?;
            }
        }
        Ok(true)
    }
}

/// One replica's running tally and its curve aggregates.
#[derive(Clone, Debug, Default)]
struct Replica {
    tally: Option<BatchTally>,
    batches: u64,
    samples: u64,
    /// At 1, 2, 4, … batches: `(batches, Σ (mean − expected)², measurements, seconds)`.
    prefixes: Vec<(u64, f64, usize, f64)>,
}

impl Replica {
    fn fold(&mut self, rec: BatchRecord, expected: &[f64]) -> Result<(), StudyError> {
        if rec.index != self.batches {
            return Err(StudyError::Run(if rec.index < self.batches {
                RunError::DuplicateBatch(rec.index)
            } else {
                RunError::MissingBatch(self.batches)
            }));
        }
        match &mut self.tally {
            None => self.tally = Some(rec.tally),
            Some(t) => t.merge(&rec.tally),
        }
        self.batches += 1;
        self.samples += rec.samples;
        if self.batches.is_power_of_two() {
            let (sq, k, seconds) = self.squared_error(expected);
            self.prefixes.push((self.batches, sq, k, seconds));
        }
        Ok(())
    }

    fn squared_error(&self, expected: &[f64]) -> (f64, usize, f64) {
        let Some(t) = &self.tally else {
            return (0.0, 0, 0.0);
        };
        let unit = error_unit(expected);
        let mut sq = 0.0;
        let mut k = 0;
        for (a, e) in t.values.iter().zip(expected) {
            sq += ((a.mean() - e) / unit).powi(2);
            k += 1;
        }
        (sq, k, t.seconds)
    }
}

/// The unit squared errors are summed in: the power of two nearest the largest expected
/// value (1 when they are all 0), so that the squares of values near the ends of f64's
/// range (an `Le` of 1e±300) neither overflow nor underflow. A power of two: exact.
fn error_unit(expected: &[f64]) -> f64 {
    let largest = expected
        .iter()
        .map(|e| e.abs())
        .filter(|e| e.is_finite())
        .fold(0.0f64, f64::max);
    if largest > 0.0 {
        2f64.powi(largest.log2().round() as i32)
    } else {
        1.0
    }
}

/// The replicas' tallies merged in replica order: the pooled estimate.
fn pool<'r>(replicas: impl Iterator<Item = &'r BatchTally>) -> Option<BatchTally> {
    let mut pooled: Option<BatchTally> = None;
    for t in replicas {
        match &mut pooled {
            None => pooled = Some(t.clone()),
            Some(p) => p.merge(t),
        }
    }
    pooled
}

/// Under the Sobol sampler, what a target error is measured on: per value, the replicas'
/// means as one accumulator (its standard error `s_R/√R` is that of the estimate; the
/// per-sample one, of dependent samples, overstates it by orders of magnitude).
fn replica_means(replicas: &[Replica]) -> Vec<Accumulator> {
    let tallies: Vec<&BatchTally> = replicas.iter().filter_map(|r| r.tally.as_ref()).collect();
    let values = tallies.first().map_or(0, |t| t.values.len());
    (0..values)
        .map(|i| {
            let means: Vec<f64> = tallies.iter().map(|t| t.values[i].mean()).collect();
            Accumulator::from_slice(&means)
        })
        .collect()
}

/// Sensors of at most this many values (measurements × terms) keep each replica's values
/// for the check that the replicas' variances agree.
pub const REPLICA_CHECK_VALUES: usize = 16;

/// What the engine sampled for a job.
#[derive(Clone, Debug)]
pub struct Sampled {
    /// Every replica pooled; `None` when nothing was sampled.
    pub pooled: Option<BatchTally>,
    /// Each replica's values (replica-major), when there are ≥ 2 replicas and at most
    /// [`REPLICA_CHECK_VALUES`] values or the Sobol sampler; empty otherwise.
    pub replica_values: Vec<Vec<Accumulator>>,
    pub samples: u64,
    /// Batches per replica in the last complete round.
    pub batches: u64,
    pub stopped: Stopped,
    /// The error across replicas after 1, 2, 4, … batches and after the last.
    pub curve: Vec<CurvePoint>,
    /// Wall time of the sampling.
    pub seconds: f64,
}

impl Sampled {
    /// The pooled estimate as the gate judges it (`None` when nothing was sampled).
    pub fn estimate(&self, job: &Job) -> Option<Estimate> {
        let pooled = self.pooled.as_ref()?;
        Some(Estimate {
            estimator: job.estimator.name(),
            sensor: job.sensor.name(),
            terms: job.estimator.terms().max(1),
            values: pooled.values.clone(),
            tails: pooled.tails.clone(),
            samples: self.samples,
            seconds: self.seconds,
            diagnostics: job.estimator.diagnostics(job.scene, job.sensor),
            misplaced: pooled.misplaced,
        })
    }

    /// CPU time per sample (the sampling threads', summed over batches).
    pub fn time_per_sample(&self) -> Option<f64> {
        let p = self.pooled.as_ref()?;
        Some(p.seconds / self.samples.max(1) as f64)
    }
}

/// Runs the rounds of `job` under `plan`, taking batches from `source`, until the budget
/// is met, the cap is reached or the source is interrupted. `clock` gives the seconds
/// since the job started (a wall-time budget reads it; a merge of shards gives 0).
pub fn drive(
    job: &Job,
    plan: &JobPlan,
    source: &mut dyn Source,
    clock: &dyn Fn() -> f64,
) -> Result<Sampled, StudyError> {
    let expected = job.expected;
    let mut replicas = vec![Replica::default(); plan.replicas as usize];
    let capped = plan.bias.is_some_and(|b| b.capped());
    let wants_pooled = matches!(job.budget, super::Budget::TargetRse { .. });
    let mut done = 0;
    let stopped = loop {
        let pooled = if wants_pooled && plan.sampler == Sampler::Sobol {
            replica_means(&replicas)
        } else if wants_pooled {
            pool(replicas.iter().filter_map(|r| r.tally.as_ref()))
                .map(|p| p.values)
                .unwrap_or_default()
        } else {
            Vec::new()
        };
        let target = match next_round(
            &job.budget,
            plan.batches(),
            done,
            &pooled,
            expected,
            clock(),
            capped,
        ) {
            Ok(t) => t,
            Err(stopped) => break stopped,
        };
        let complete = source.round(plan, done, target, &mut |r, rec| {
            replicas[r as usize].fold(rec, expected)
        })?;
        if !complete {
            break Stopped::Interrupted;
        }
        done = target;
    };
    let curve = curve(plan, &replicas, done, expected);
    let samples = replicas.iter().map(|r| r.samples).sum();
    // Each replica's own values, for the check that their variances agree (a sensor of a
    // few measurements; a camera's pixels are judged on the pooled tally alone).
    // Under the Sobol sampler the replicas' means are what the verdict tests: kept for
    // every sensor.
    let replica_values = if replicas.len() >= 2
        && replicas.iter().all(|r| {
            r.tally.as_ref().is_some_and(|t| {
                plan.sampler == Sampler::Sobol || t.values.len() <= REPLICA_CHECK_VALUES
            })
        }) {
        replicas
            .iter()
            .filter_map(|r| r.tally.as_ref().map(|t| t.values.clone()))
            .collect()
    } else {
        Vec::new()
    };
    // Pooled in replica order, each replica's tally dropped as soon as it is merged.
    let mut pooled: Option<BatchTally> = None;
    for t in replicas.into_iter().filter_map(|r| r.tally) {
        match &mut pooled {
            None => pooled = Some(t),
            Some(p) => p.merge(&t),
        }
    }
    Ok(Sampled {
        pooled,
        replica_values,
        samples,
        batches: done,
        stopped,
        curve,
        seconds: clock(),
    })
}

/// The curve: each prefix point below `done` that every replica reached, then `done`.
fn curve(plan: &JobPlan, replicas: &[Replica], done: u64, expected: &[f64]) -> Vec<CurvePoint> {
    if done == 0 || replicas.is_empty() {
        return Vec::new();
    }
    let unit = error_unit(expected);
    let scale =
        (expected.iter().map(|e| (e / unit).powi(2)).sum::<f64>() / expected.len() as f64).sqrt();
    let point = |samples: u64, parts: &mut dyn Iterator<Item = (f64, usize, f64)>| {
        let (mut sq, mut k, mut seconds) = (0.0, 0usize, 0.0);
        for (s, n, t) in parts {
            sq += s;
            k += n;
            seconds += t;
        }
        let rmse = (sq / k.max(1) as f64).sqrt();
        CurvePoint {
            samples,
            rmse: rmse * unit,
            relative_rmse: (scale > 0.0).then(|| rmse / scale),
            seconds: seconds / replicas.len() as f64,
        }
    };
    let mut out = Vec::new();
    for (i, &(c, ..)) in replicas[0].prefixes.iter().enumerate() {
        if c >= done {
            break;
        }
        let mut parts = replicas
            .iter()
            .filter_map(|r| r.prefixes.get(i))
            .map(|&(_, s, n, t)| (s, n, t));
        out.push(point(plan.samples_in(c), &mut parts));
    }
    if replicas.iter().all(|r| r.batches == done) {
        let mut parts = replicas.iter().map(|r| r.squared_error(expected));
        out.push(point(plan.samples_in(done), &mut parts));
    }
    out
}
