//! A gate's budget from the bias it must catch: a pilot run measures the estimator's
//! relative standard deviation, and the sample count follows from the power of the
//! one-sample test (`stats::power`); for a comparison of two estimators, from the
//! standard deviation of their difference.

use super::{GateConfig, GateError};
use crate::estimators::{estimate, Estimator};
use crate::runner::{seed, Plan};
use crate::scene::Scene;
use crate::sensors::Sensor;
use crate::stats::{power, samples_to_detect};
use crate::study::{plan_bias, BiasPlan};
use serde::Serialize;

/// A gate's plan: the sampling plan and level, and what its budget was planned for.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct GatePlan {
    pub config: GateConfig,
    /// The pilot's plan (`None` for a fixed budget).
    pub bias: Option<BiasPlan>,
}

impl GatePlan {
    /// The power the plan reaches against its bias (`NaN` for a fixed budget).
    pub fn power(&self) -> f64 {
        self.bias.map_or(f64::NAN, |b| b.power)
    }
}

/// Runs a pilot of `pilot_samples` (on a stream of its own, [`seed::pilot`], so the
/// gate's own samples stay independent of the choice of their number) and returns the
/// plan whose gate rejects a relative bias `relative_bias` of any one value with
/// probability at least `power`, at family-wise level `alpha`, capped at `max_samples`
/// ([`plan_bias`]). The estimator is taken as given (tune it first, as the check will
/// sample it: [`crate::study::tune`]).
#[allow(clippy::too_many_arguments)]
pub fn plan_for_bias(
    scene: &Scene,
    sensor: &dyn Sensor,
    estimator: &dyn Estimator,
    expected: &[f64],
    relative_bias: f64,
    alpha: f64,
    target_power: f64,
    seed: u64,
    pilot_samples: u64,
    max_samples: u64,
) -> Result<GatePlan, GateError> {
    let bias = plan_bias(
        scene,
        sensor,
        estimator,
        expected,
        relative_bias,
        alpha,
        target_power,
        seed::pilot(seed),
        pilot_samples,
        max_samples,
    )?;
    Ok(GatePlan {
        config: GateConfig {
            plan: Plan::new(seed, bias.samples),
            alpha,
            sensitivity: super::Sensitivity {
                relative_bias,
                power: target_power,
            },
        },
        bias: Some(bias),
    })
}

/// The budget of a comparison ([`super::compare_with_plans`]): a plan per estimator.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ComparisonPlan {
    pub a: Plan,
    pub b: Plan,
    pub alpha: f64,
    /// The relative difference of the means the plan is made to detect.
    pub relative_bias: f64,
    /// The largest relative standard error of the difference over the measurements,
    /// `√(σₐ²/Nₐ + σ_b²/N_b)/|μ|`, from the pilots.
    pub relative_std_error: f64,
    /// The probability that the comparison rejects a relative difference of
    /// `relative_bias` in that measurement (Bonferroni level `α/m` per value).
    pub power: f64,
}

/// The plan for [`super::compare_with_plans`]: pilots of both estimators (on streams of
/// their own) measure `σₐ` and `σ_b` per measurement, the samples are shared in the
/// ratio `Nₐ/N_b = σₐ/σ_b` (which minimises `Nₐ + N_b` for a given standard error of
/// the difference; it uses no timings, so the plan is the same on every machine), and
/// the counts are the smallest at which Welch's test, at Bonferroni level `α/m` per
/// value, rejects a relative difference `relative_bias` of the means with probability
/// `target_power` (normal approximation), each capped at `max_samples`.
#[allow(clippy::too_many_arguments)]
pub fn plan_comparison(
    scene: &Scene,
    sensor: &dyn Sensor,
    a: &dyn Estimator,
    b: &dyn Estimator,
    relative_bias: f64,
    alpha: f64,
    target_power: f64,
    seed: u64,
    pilot_samples: u64,
    max_samples: u64,
) -> Result<ComparisonPlan, GateError> {
    let pa = estimate(
        scene,
        sensor,
        a,
        &Plan::new(seed::pilot(seed), pilot_samples),
    )?;
    let pb = estimate(
        scene,
        sensor,
        b,
        &Plan::new(seed::second_pilot(seed), pilot_samples),
    )?;
    if pa.values.len() != pb.values.len() {
        return Err(GateError::ExpectedCount {
            expected: pa.values.len(),
            values: pb.values.len(),
        });
    }
    let m = pa.values.len().max(1);
    let per_value_alpha = alpha / m as f64;
    // Per measurement: relative σₐ, σ_b.
    let sigmas: Vec<(f64, f64)> = pa
        .values
        .iter()
        .zip(&pb.values)
        .filter_map(|(x, y)| {
            let mu = 0.5 * (x.mean() + y.mean()).abs();
            (mu > 0.0).then(|| (x.std_dev() / mu, y.std_dev() / mu))
        })
        .collect();
    // The ratio from the measurement with the largest σₐ + σ_b.
    let (sa, sb) =
        sigmas
            .iter()
            .copied()
            .fold((0.0, 0.0), |w, s| if s.0 + s.1 > w.0 + w.1 { s } else { w });
    let share_a = if sa + sb > 0.0 { sa / (sa + sb) } else { 0.5 };
    // With Nₐ = share_a N and N_b = (1 − share_a) N, the standard error of the
    // difference is σ_eff/√N with σ_eff² = σₐ²/share_a + σ_b²/(1 − share_a).
    let sigma_eff = |(x, y): (f64, f64)| {
        let ta = if x > 0.0 {
            x * x / share_a.max(1e-12)
        } else {
            0.0
        };
        let tb = if y > 0.0 {
            y * y / (1.0 - share_a).max(1e-12)
        } else {
            0.0
        };
        (ta + tb).sqrt()
    };
    let worst = sigmas.iter().map(|&s| sigma_eff(s)).fold(0.0, f64::max);
    let total = samples_to_detect(relative_bias, worst, per_value_alpha, target_power)?;
    let count = |share: f64| ((share * total as f64).ceil() as u64).clamp(2, max_samples);
    let (na, nb) = (count(share_a), count(1.0 - share_a));
    let relative_std_error = sigmas
        .iter()
        .map(|&(x, y)| (x * x / na as f64 + y * y / nb as f64).sqrt())
        .fold(0.0, f64::max);
    let achieved = power(relative_bias, relative_std_error, per_value_alpha)?;
    Ok(ComparisonPlan {
        a: Plan::new(seed, na),
        b: Plan::new(seed::second(seed), nb),
        alpha,
        relative_bias,
        relative_std_error,
        power: achieved,
    })
}
