//! Running an estimator over a plan: one batch at a time ([`sample_batch`], the unit of
//! parallel work, of sharding and of every fold), and a whole plan ([`estimate`]):
//! per-measurement accumulators, non-finite counts, wall time and the configuration's
//! diagnostics. Both fold finished batches in batch order, so a plan gives the same bits
//! here and in the study engine that runs replicas of it ([`crate::study`]).

use super::estimator::{Applicability, Estimator};
use super::splats::Splats;
use crate::runner::{self, Batch, Generator, Plan, RunError, Sampler, Tally};
use crate::scene::Scene;
use crate::sensors::{Sensor, SensorError};
use crate::stats::{Accumulator, TailSketch};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::time::Instant;
use thiserror::Error;

/// A warning about an estimator's configuration that the report should show.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Diagnostic {
    /// A Russian roulette rule whose survival probability `q` is at or below the square
    /// of the per-bounce throughput factor `ρ`: each step multiplies the second moment
    /// by `ρ²/q ≥ 1`, so the estimator's variance is infinite.
    InfiniteVariance {
        rule: String,
        survival: f64,
        factor: f64,
    },
    /// Next-event estimation that samples by area emitters touching scattering surfaces
    /// ([`crate::scene::contact`]): the geometry term's `1/r²` there makes the variance
    /// infinite.
    EdgeOfEmitter {
        /// Emitter–surface pairs that meet.
        pairs: usize,
    },
    /// What the job's tuning pilot did (the estimator it sampled, or why it kept the
    /// defaults): a note, not a warning.
    Tuning { note: String },
}

impl Diagnostic {
    /// Whether it declares the estimator's variance infinite (then no interval is valid,
    /// and the gate does not pass it).
    pub fn infinite_variance(&self) -> bool {
        matches!(
            self,
            Diagnostic::InfiniteVariance { .. } | Diagnostic::EdgeOfEmitter { .. }
        )
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Diagnostic::InfiniteVariance {
                rule,
                survival,
                factor,
            } => write!(
                f,
                "Russian roulette {rule}: survival q = {survival} ≤ ρ² = {} for the per-bounce factor ρ = {factor}; the second moment grows by ρ²/q ≥ 1 per bounce, so the variance is infinite",
                factor * factor
            ),
            Diagnostic::EdgeOfEmitter { pairs } => write!(
                f,
                "next-event estimation sampling by area emitters that touch a scattering surface ({pairs} emitter–surface pairs: at an edge, or face to face): from a point at distance d of the contact the contribution's second moment grows as 1/d², so the variance is infinite (sample the emitters by solid angle, or combine with BSDF sampling by MIS)"
            ),
            Diagnostic::Tuning { note } => f.write_str(note),
        }
    }
}

/// The result of [`estimate`].
#[derive(Clone, Debug, Serialize)]
pub struct Estimate {
    pub estimator: String,
    pub sensor: String,
    /// Values per measurement (see [`Estimator::terms`]).
    pub terms: usize,
    /// One accumulator per measurement and term, measurement-major, each over all samples.
    pub values: Vec<Accumulator>,
    /// The largest per-sample values, for the tail diagnosis: one sketch per value, or
    /// one over all values of a sensor of many (see [`Splats::finish_tails`]); empty when
    /// the estimate was not sampled here (numbers from elsewhere).
    #[serde(skip)]
    pub tails: Vec<TailSketch>,
    pub samples: u64,
    pub seconds: f64,
    pub diagnostics: Vec<Diagnostic>,
    /// Contributions the estimator sent to a measurement that does not exist.
    pub misplaced: u64,
}

impl Estimate {
    /// Number of measurements.
    pub fn measurements(&self) -> usize {
        self.values.len() / self.terms
    }
    /// Measurement `j` (its total; term 0 when depth-resolved).
    pub fn measurement(&self, j: usize) -> &Accumulator {
        &self.values[j * self.terms]
    }
    /// The `k`-bounce term of measurement `j`.
    pub fn bounce(&self, j: usize, k: usize) -> &Accumulator {
        &self.values[j * self.terms + k]
    }
    /// Non-finite samples over all measurements.
    pub fn non_finite(&self) -> u64 {
        self.values.iter().map(|a| a.non_finite()).sum()
    }
    /// Wall time per sample (each sample covers every measurement).
    pub fn seconds_per_sample(&self) -> f64 {
        self.seconds / self.samples.max(1) as f64
    }
}

#[derive(Debug, Error, PartialEq)]
pub enum EstimateError {
    #[error("{estimator} does not apply to {sensor}: {reason}")]
    NotApplicable {
        estimator: String,
        sensor: String,
        reason: String,
    },
    #[error("sensor: {0}")]
    Sensor(#[from] SensorError),
    #[error("run: {0}")]
    Run(#[from] RunError),
}

/// What one batch leaves behind (what a shard writes out, batch by batch).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BatchTally {
    /// One accumulator per measurement (and bounce term), over the batch's samples.
    pub values: Vec<Accumulator>,
    /// Contributions sent to a measurement that does not exist.
    pub misplaced: u64,
    /// Time spent on the batch by the thread that sampled it ([`sample_batch`] measures
    /// wall time; the study engine's live source records the thread's CPU time).
    pub seconds: f64,
    /// The largest per-sample values ([`Splats::finish_tails`]).
    #[serde(default)]
    pub tails: Vec<TailSketch>,
}

impl Tally for BatchTally {
    fn merge(&mut self, other: &Self) {
        self.values.merge(&other.values);
        for (a, b) in self.tails.iter_mut().zip(&other.tails) {
            a.merge(b);
        }
        self.misplaced += other.misplaced;
        self.seconds += other.seconds;
    }
}

/// A batch's index, sample count and tally.
pub type BatchRecord = Batch<BatchTally>;

/// Samples batch `b` of `plan` from the runner's pseudo-random stream for that batch, and
/// times it.
pub fn sample_batch(
    scene: &Scene,
    sensor: &dyn Sensor,
    estimator: &dyn Estimator,
    plan: &Plan,
    b: u64,
) -> BatchRecord {
    sample_batch_until(scene, sensor, estimator, plan, Sampler::Pseudo, b, &|| {
        false
    })
    .expect("a batch that is never stopped finishes")
}

/// [`sample_batch`], abandoned (`None`) when `stop` turns true, which it reads before
/// every sample (one relaxed atomic load behind a call, against a path's hundreds of
/// nanoseconds): a batch of long walks (albedo 0.999999: 10⁶ bounces a path) answers
/// Ctrl-C within one path, not minutes later. An abandoned batch is never folded:
/// a batch is the unit the seed derivation and the merges are defined on. `sampler` says
/// where the uniforms come from ([`Generator::for_batch`]).
pub fn sample_batch_until(
    scene: &Scene,
    sensor: &dyn Sensor,
    estimator: &dyn Estimator,
    plan: &Plan,
    sampler: Sampler,
    b: u64,
    stop: &dyn Fn() -> bool,
) -> Option<BatchRecord> {
    let (n, terms) = (sensor.measurements(), estimator.terms().max(1));
    let start = Instant::now();
    let mut rng = Generator::for_batch(sampler, plan, b);
    let mut splats = Splats::new(n, terms);
    let samples = plan.batch_len(b);
    for _ in 0..samples {
        if stop() {
            return None;
        }
        splats.begin();
        rng.next_sample();
        estimator.sample(scene, sensor, &mut rng, &mut splats);
        splats.end();
    }
    Some(Batch {
        index: b,
        samples,
        tally: BatchTally {
            values: splats.finish(),
            misplaced: splats.misplaced(),
            seconds: start.elapsed().as_secs_f64(),
            tails: splats.finish_tails(),
        },
    })
}

/// Runs `plan` (deterministic for any thread count, see [`crate::runner`]): its batches
/// ([`sample_batch`]) folded in batch order.
pub fn estimate(
    scene: &Scene,
    sensor: &dyn Sensor,
    estimator: &dyn Estimator,
    plan: &Plan,
) -> Result<Estimate, EstimateError> {
    sensor.validate(scene)?;
    if let Applicability::NotApplicable { reason } = estimator.applies(scene, sensor) {
        return Err(EstimateError::NotApplicable {
            estimator: estimator.name(),
            sensor: sensor.name(),
            reason,
        });
    }
    let terms = estimator.terms().max(1);
    let start = Instant::now();
    let batches = plan.shard_batches(runner::Shard::WHOLE)?;
    let mut total = BatchTally {
        values: vec![Accumulator::new(); sensor.measurements() * terms],
        misplaced: 0,
        seconds: 0.0,
        tails: Vec::new(),
    };
    let mut samples = 0;
    let mut first = true;
    runner::in_order(
        batches,
        runner::BATCHES_IN_FLIGHT,
        |&b| sample_batch(scene, sensor, estimator, plan, b),
        |_, batch| {
            samples += batch.samples;
            if first {
                total = batch.tally;
                first = false;
            } else {
                total.merge(&batch.tally);
            }
        },
        &|| false,
    );
    Ok(Estimate {
        estimator: estimator.name(),
        sensor: sensor.name(),
        terms,
        values: total.values,
        tails: total.tails,
        samples,
        seconds: start.elapsed().as_secs_f64(),
        diagnostics: estimator.diagnostics(scene, sensor),
        misplaced: total.misplaced,
    })
}
