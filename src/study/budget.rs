//! Budgets: how many samples a job takes, one type for the gate and for suite files.
//!
//! A bias budget is resolved into a sample count before sampling, from a pilot run on a
//! stream of its own ([`crate::runner::seed::pilot`]): the count at which the one-sample
//! test at level `α/m` per measurement (Bonferroni over the `m` measurements, a
//! conservative stand-in for Holm) rejects a relative bias `b` with power `P`,
//! `N = ((z₁₋α/2m + z_P) σ / (b |I|))²` ([`crate::stats::samples_to_detect`]), for σ 10 %
//! above the pilot's ([`PILOT_MARGIN`]), and at least what the verdict's normality rule
//! needs for the pilot's skewness and share of non-zero samples.

use crate::estimators::{estimate, Estimator};
use crate::runner::{seed, Plan};
use crate::scene::Scene;
use crate::sensors::Sensor;
use crate::stats::{power, samples_to_detect, Accumulator, NormalityRule, StatsError};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::StudyError;

/// The factor on the pilot's standard deviation a plan is made for. The verdict states
/// the power from the run's own σ, which scatters around the pilot's (a pilot of 20 000
/// samples of a light-tailed estimator has σ to within a few per cent), so a plan made
/// for exactly the requested power would fall just short of it in about half the runs
/// and be inconclusive; 10 % more σ (21 % more samples) puts the power reached above
/// the requested one unless the run's σ exceeds the pilot's by 10 %.
pub const PILOT_MARGIN: f64 = 1.1;

/// The further factor on the samples the pilot's skewness asks for. A sample's skewness
/// grows with its size where the tail is heavy (a small pilot rarely holds the largest
/// values), so the run's own skewness, which the verdict reads, exceeds the pilot's:
/// in quick.json's 216 jobs with pilots of 4 096 samples the runs needed up to 1.31×
/// what the pilot's skewness (times [`PILOT_MARGIN`]²) asked for.
pub const SKEW_MARGIN: f64 = 1.5;

/// Samples of a bias budget's pilot unless it says otherwise.
pub const DEFAULT_PILOT_SAMPLES: u64 = 20_000;

/// The power a bias budget plans for unless it says otherwise.
pub const DEFAULT_POWER: f64 = 0.9;

/// How many samples an estimator takes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Budget {
    /// Exactly this many samples (at least 2 per replica).
    Samples(u64),
    /// Sample until this much wall time has passed (not reproducible), at most
    /// `max_samples`.
    WallTime { seconds: f64, max_samples: u64 },
    /// Sample until every measurement's relative standard error is at most
    /// `relative_std_error`, at most `max_samples` (reproducible: checked between rounds
    /// of whole batches).
    TargetRse {
        relative_std_error: f64,
        max_samples: u64,
    },
    /// As many samples as it takes for the test to reject a relative bias `relative` of
    /// any measurement with probability `power` (0.9 by default) at the case's α,
    /// planned from a pilot of `pilot_samples` (20 000 by default), at most
    /// `max_samples` (the report then states the lower power reached).
    Bias {
        relative: f64,
        #[serde(default = "default_power")]
        power: f64,
        max_samples: u64,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pilot_samples: Option<u64>,
    },
}

fn default_power() -> f64 {
    DEFAULT_POWER
}

impl Budget {
    /// The most samples it can take.
    pub fn cap(&self) -> u64 {
        match *self {
            Budget::Samples(n) => n,
            Budget::WallTime { max_samples, .. }
            | Budget::TargetRse { max_samples, .. }
            | Budget::Bias { max_samples, .. } => max_samples,
        }
    }

    /// Whether the same seed gives the same samples (a wall-time budget does not).
    pub fn reproducible(&self) -> bool {
        !matches!(self, Budget::WallTime { .. })
    }
}

/// What a bias budget was resolved to.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BiasPlan {
    /// The relative bias the plan is made to detect.
    pub relative_bias: f64,
    /// The power it was asked for.
    pub target_power: f64,
    /// The largest per-sample relative standard deviation over the measurements with a
    /// non-zero expected value, from the pilot.
    pub relative_std_dev: f64,
    /// The samples that reach `target_power` (before the cap).
    pub needed: u64,
    /// The samples planned: `needed`, capped at the budget's `max_samples`.
    pub samples: u64,
    /// The probability that the test rejects a bias of `relative_bias` in the measurement
    /// with the largest relative standard deviation, at `samples` (Bonferroni level
    /// `α/m` per value).
    pub power: f64,
    /// The pilot's samples.
    pub pilot_samples: u64,
}

impl BiasPlan {
    /// The cap cut the plan short of its power.
    pub fn capped(&self) -> bool {
        self.samples < self.needed
    }
}

/// Runs a pilot of `pilot_samples` on `pilot_seed`'s stream and plans the samples that
/// reject a relative bias `relative_bias` with probability `target_power` at family-wise
/// level `alpha` over the measurements for a standard deviation [`PILOT_MARGIN`] times
/// the pilot's, capped at `max_samples` (at least 2).
#[allow(clippy::too_many_arguments)]
pub fn plan_bias(
    scene: &Scene,
    sensor: &dyn Sensor,
    estimator: &dyn Estimator,
    expected: &[f64],
    relative_bias: f64,
    alpha: f64,
    target_power: f64,
    pilot_seed: u64,
    pilot_samples: u64,
    max_samples: u64,
) -> Result<BiasPlan, StudyError> {
    let pilot = estimate(
        scene,
        sensor,
        estimator,
        &Plan::new(pilot_seed, pilot_samples),
    )?;
    let m = expected.len().max(1);
    let per_value_alpha = alpha / m as f64;
    let relative_std_dev = pilot
        .values
        .iter()
        .zip(expected)
        .filter(|(_, &e)| e != 0.0)
        .map(|(acc, &e)| acc.std_dev() / e.abs())
        .fold(0.0, f64::max);
    let for_power = samples_to_detect(
        relative_bias,
        relative_std_dev * PILOT_MARGIN,
        per_value_alpha,
        target_power,
    )?;
    // Never fewer than the pilot's own samples: a smaller run's skewness and share of
    // contributions scatter more than the pilot's, which was all the plan could see.
    let needed = for_power
        .max(samples_to_judge(&pilot.values, per_value_alpha)?)
        .max(pilot_samples)
        .max(2);
    let samples = needed.min(max_samples).max(2);
    let achieved = power(
        relative_bias,
        relative_std_dev / (samples as f64).sqrt(),
        per_value_alpha,
    )?;
    Ok(BiasPlan {
        relative_bias,
        target_power,
        relative_std_dev,
        needed,
        samples,
        power: achieved,
        pilot_samples,
    })
}

/// The samples at which the verdict's normality rule ([`NormalityRule`](crate::stats::NormalityRule)) lets the t test
/// judge every value, from the pilot: enough for its skewness (measured on the pilot, times
/// [`PILOT_MARGIN`]², since a pilot that missed rare large values underestimates it) and
/// enough non-zero contributions for the pilot's fraction of them, times [`SKEW_MARGIN`].
/// A value exact up to rounding ([`Accumulator::is_constant_up_to_rounding`], as the
/// verdict treats it) asks for the equal samples that rule out a rare second value
/// ([`NormalityRule::min_constant_samples`]); the skewness of its rounding noise says
/// nothing of the estimator.
pub fn samples_to_judge(pilot: &[Accumulator], alpha: f64) -> Result<u64, StatsError> {
    let rule = NormalityRule::default();
    let floor = rule.min_contributions(alpha)?;
    let mut needed = 0.0f64;
    for acc in pilot.iter().filter(|a| a.count() > 1) {
        if acc.is_constant_up_to_rounding() {
            needed = needed.max(rule.min_constant_samples(alpha)? as f64);
            continue;
        }
        let skew =
            rule.min_samples(acc.skewness().abs(), alpha)? * PILOT_MARGIN.powi(2) * SKEW_MARGIN;
        let fraction = acc.nonzero() as f64 / acc.count() as f64;
        let contributions = if fraction > 0.0 && fraction < 1.0 {
            floor as f64 * PILOT_MARGIN / fraction
        } else {
            0.0
        };
        needed = needed.max(skew).max(contributions);
    }
    Ok(needed.ceil() as u64)
}

/// [`plan_bias`] for a job seeded with `job_seed`: the pilot runs on
/// [`seed::pilot`]`(job_seed)`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn plan_job_bias(
    scene: &Scene,
    sensor: &dyn Sensor,
    estimator: &dyn Estimator,
    expected: &[f64],
    budget: &Budget,
    alpha: f64,
    job_seed: u64,
) -> Result<Option<BiasPlan>, StudyError> {
    let Budget::Bias {
        relative,
        power,
        max_samples,
        pilot_samples,
    } = *budget
    else {
        return Ok(None);
    };
    plan_bias(
        scene,
        sensor,
        estimator,
        expected,
        relative,
        alpha,
        power,
        seed::pilot(job_seed),
        pilot_samples.unwrap_or(DEFAULT_PILOT_SAMPLES),
        max_samples,
    )
    .map(Some)
}
