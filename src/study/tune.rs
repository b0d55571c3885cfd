//! A job's tuning: the estimator's free choices ([`Estimator::tuned`], e.g. the roulette
//! threshold of [`crate::estimators::ChosenThreshold`]) made by a pilot on a stream of
//! the job's own ([`seed::tuning`]), before the job is planned or sampled, so that its
//! budget, forecast and samples are all the tuned estimator's, and the choice is the
//! same for every thread count and shard.

use super::clock::cpu_timed;
use super::Job;
use crate::estimators::{Estimator, Tuned, TuningJob, TUNING_SAMPLES};
use crate::runner::{seed, Sampler};
use crate::scene::Scene;
use crate::sensors::Sensor;
use serde::{Deserialize, Serialize};

/// What a job's tuning pilot did, for the report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tuning {
    /// A sentence: the estimator as the pilot tuned it, or why it kept the defaults.
    pub note: String,
    /// The pilot's CPU time: a one-off cost, in no per-sample time or efficiency.
    pub seconds: f64,
}

/// A job's estimator after its tuning pilot.
pub struct TunedEstimator {
    tuned: Option<Box<dyn Estimator>>,
    /// What the pilot did; `None` when the estimator has nothing to choose.
    pub tuning: Option<Tuning>,
}

impl TunedEstimator {
    /// The estimator to plan and sample with: the tuned one, or `original`.
    pub fn estimator<'a>(&'a self, original: &'a dyn Estimator) -> &'a dyn Estimator {
        self.tuned.as_deref().unwrap_or(original)
    }

    /// `job` with the tuned estimator and what its pilot did.
    pub fn job<'a>(&'a self, job: Job<'a>) -> Job<'a> {
        Job {
            estimator: self.estimator(job.estimator),
            tuning: self.tuning.as_ref(),
            ..job
        }
    }
}

/// Tunes `estimator` for `scene` and `sensor` in a job seeded with `seed` whose uniforms
/// come from `sampler` (nothing for a pair it does not apply to).
pub fn tune(
    scene: &Scene,
    sensor: &dyn Sensor,
    estimator: &dyn Estimator,
    seed: u64,
    sampler: Sampler,
) -> TunedEstimator {
    let none = TunedEstimator {
        tuned: None,
        tuning: None,
    };
    if !estimator.applies(scene, sensor).applies() {
        return none;
    }
    let job = TuningJob {
        seed: seed::tuning(seed),
        sampler,
    };
    let (tuned, seconds) = cpu_timed(|| estimator.tuned(scene, sensor, job));
    let (tuned, note) = match tuned {
        Tuned::Nothing => return none,
        Tuned::Chosen(e) => {
            let note = format!(
                "sampled as the job's pilot tuned it ({TUNING_SAMPLES} samples per candidate, on a stream of its own): {}",
                e.name()
            );
            (Some(e), note)
        }
        Tuned::Kept(why) => (
            None,
            format!("the job's pilot kept the estimator's defaults: {why}"),
        ),
    };
    TunedEstimator {
        tuned,
        tuning: Some(Tuning { note, seconds }),
    }
}

/// [`tune`] for `job`.
pub fn tune_job(job: &Job) -> TunedEstimator {
    tune(job.scene, job.sensor, job.estimator, job.seed, job.sampler)
}
