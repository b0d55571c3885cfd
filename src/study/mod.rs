//! The study engine: one way to sample a job and keep what its verdict and its curves
//! need, under the gate, `furnace run`, `furnace merge` and shards alike.
//!
//! A [`Job`] (scene, sensor, estimator, expected values, budget, α, replicas, seed) is
//! planned ([`Job::plan`]: the budget's cap split into replicas, a bias budget sized by
//! its pilot), then [`drive`]n in rounds of batches from a [`Source`] ([`Live`]
//! sampling, or [`Recorded`] batches of shards), folded into one streaming tally per
//! replica. Rounds double (1, 2, 4, … batches per replica) or follow a target error
//! ([`next_round`]); the decision depends only on what finished rounds merged to, so a
//! merge of shards replays the unsharded run's rounds to the last bit. Seeds come from
//! [`crate::runner::seed`].
//!
//! Depends on [`crate::estimators`], [`crate::sensors`], [`crate::scene`],
//! [`crate::runner`] and [`crate::stats`]; the verdicts are the gate's
//! ([`crate::gate`]), one layer up.

mod budget;
mod clock;
mod cost;
mod engine;
mod job;
mod plan;
mod schedule;
mod tune;

pub(crate) use budget::plan_job_bias;
pub use budget::{
    plan_bias, samples_to_judge, BiasPlan, Budget, DEFAULT_PILOT_SAMPLES, DEFAULT_POWER,
    PILOT_MARGIN,
};
pub use clock::{cpu_timed, thread_cpu_seconds};
pub use cost::{forecast, CostForecast, PROBE_SAMPLES, PROBE_SECONDS};
pub use engine::{drive, CurvePoint, Live, Recorded, Sampled, Source, ROUNDING};
pub use job::Job;
pub use plan::{JobPlan, Streams};
pub use schedule::{next_round, relative_std_error, Stopped};
pub use tune::{tune, tune_job, TunedEstimator, Tuning};

use crate::estimators::EstimateError;
use crate::runner::RunError;
use crate::stats::StatsError;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum StudyError {
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Estimate(#[from] EstimateError),
    #[error(transparent)]
    Stats(#[from] StatsError),
}
