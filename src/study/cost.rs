//! What a job will cost, said before it runs: a probe of a few samples, timed, scaled to
//! the job's cap. (A furnace of albedo 0.999999 under `q = min(1, β)` walks 10⁶ bounces a
//! path: its 16 000 samples take about half an hour, which a user should hear before,
//! not after.)

use super::{Job, JobPlan};
use crate::estimators::sample_batch_until;
use crate::runner::{seed, Plan};
use std::time::Instant;

/// Samples the probe takes at most.
pub const PROBE_SAMPLES: u64 = 8;
/// Seconds the probe runs at most (a stop inside its batch ends it).
pub const PROBE_SECONDS: f64 = 0.25;

/// The timed probe of a job.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostForecast {
    /// Samples the probe finished (0 when its first ran past [`PROBE_SECONDS`]).
    pub probed: u64,
    /// Its wall time, seconds.
    pub seconds: f64,
    /// The job's cap, samples.
    pub cap: u64,
}

impl CostForecast {
    /// Seconds one sample takes on one thread: the probe's mean, or at least its time
    /// when it was stopped before a sample finished (a lower bound).
    pub fn seconds_per_sample(&self) -> f64 {
        self.seconds / self.probed.max(1) as f64
    }

    /// Forecast seconds of the whole cap over `threads` threads (a lower bound when the
    /// probe was stopped).
    pub fn seconds(&self, threads: usize) -> f64 {
        self.seconds_per_sample() * self.cap as f64 / threads.max(1) as f64
    }

    /// Whether the forecast is only a lower bound (no probe sample finished in time).
    pub fn lower_bound(&self) -> bool {
        self.probed == 0
    }
}

/// Times up to [`PROBE_SAMPLES`] samples of `job` (on the pilot stream; they are thrown
/// away and enter no estimate) and scales them to `plan`'s cap.
pub fn forecast(job: &Job, plan: &JobPlan) -> CostForecast {
    let probe = Plan {
        batch_size: PROBE_SAMPLES,
        ..Plan::new(seed::pilot(job.seed), PROBE_SAMPLES)
    };
    let start = Instant::now();
    let late = || start.elapsed().as_secs_f64() > PROBE_SECONDS;
    let done = sample_batch_until(
        job.scene,
        job.sensor,
        job.estimator,
        &probe,
        job.sampler,
        0,
        &late,
    );
    CostForecast {
        probed: done.map_or(0, |b| b.samples),
        seconds: start.elapsed().as_secs_f64(),
        cap: plan.cap(),
    }
}
