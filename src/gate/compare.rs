//! Two estimators of the same measurements against each other, by Welch's test on
//! independent runs: the measurement identity `⟨We, Li⟩ = ⟨Wi, Le⟩` in numbers when one
//! is a path tracer and the other its adjoint twin.

use super::holm_family;
use super::{GateConfig, GateError, Verdict};
use crate::estimators::{Applicability, Estimate, Estimator};
use crate::runner::Plan;
use crate::scene::Scene;
use crate::sensors::Sensor;
use crate::stats::{welch_t_test, WelchResult};
use serde::Serialize;
use std::fmt;

/// The result of [`compare_estimators`].
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    pub a: String,
    pub b: String,
    pub verdict: Verdict,
    pub reason: Option<String>,
    /// The smallest Holm-adjusted p-value over the measurements.
    pub p_value: f64,
    pub alpha: f64,
    pub tests: Vec<WelchResult>,
}

impl fmt::Display for Comparison {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} against {}: {:?}", self.a, self.b, self.verdict)?;
        match (&self.reason, self.tests.as_slice()) {
            (Some(reason), _) => write!(f, ": {reason}"),
            (None, [test]) => write!(f, ": {test}"),
            (None, tests) => write!(
                f,
                ": {} values, family p = {:.3e}",
                tests.len(),
                self.p_value
            ),
        }
    }
}

/// Runs `a` and `b` on independent streams with the same plan and tests each measurement
/// for equal means (Welch's t test, Welch–Satterthwaite degrees of freedom), Holm over
/// the measurements at family-wise level `config.alpha`.
pub fn compare_estimators(
    scene: &Scene,
    sensor: &dyn Sensor,
    a: &dyn Estimator,
    b: &dyn Estimator,
    config: &GateConfig,
) -> Result<Comparison, GateError> {
    let plan_b = Plan {
        seed: crate::runner::seed::second(config.plan.seed),
        ..config.plan
    };
    compare_with_plans(scene, sensor, a, b, &config.plan, &plan_b, config.alpha)
}

/// [`compare_estimators`] with a plan of its own for each estimator (e.g. the allocation
/// of [`super::plan_comparison`]); the plans must use different seeds.
pub fn compare_with_plans(
    scene: &Scene,
    sensor: &dyn Sensor,
    a: &dyn Estimator,
    b: &dyn Estimator,
    plan_a: &Plan,
    plan_b: &Plan,
    alpha: f64,
) -> Result<Comparison, GateError> {
    let not_applicable = |reason: String| Comparison {
        a: a.name(),
        b: b.name(),
        verdict: Verdict::NotApplicable,
        reason: Some(reason),
        p_value: 1.0,
        alpha,
        tests: Vec::new(),
    };
    for e in [a, b] {
        if let Applicability::NotApplicable { reason } = e.applies(scene, sensor) {
            return Ok(not_applicable(format!("{}: {reason}", e.name())));
        }
    }
    let ea = super::run_plan(scene, sensor, a, plan_a, alpha)?;
    let eb = super::run_plan(scene, sensor, b, plan_b, alpha)?;
    judge_pair(&ea, &eb, alpha)
}

fn judge_pair(ea: &Estimate, eb: &Estimate, alpha: f64) -> Result<Comparison, GateError> {
    if ea.values.len() != eb.values.len() {
        return Err(GateError::ExpectedCount {
            expected: ea.values.len(),
            values: eb.values.len(),
        });
    }
    let tests = ea
        .values
        .iter()
        .zip(&eb.values)
        .map(|(x, y)| welch_t_test(x, y, alpha))
        .collect::<Result<Vec<_>, _>>()?;
    let p: Vec<f64> = tests.iter().map(|t| t.p_value).collect();
    let (family_p, rejected) = holm_family(&p, alpha)?;
    let non_finite = ea.non_finite() + eb.non_finite();
    let reason = if non_finite > 0 {
        Some(format!("{non_finite} non-finite samples (NaN or ±∞)"))
    } else if let Some(e) = [ea, eb].into_iter().find(|e| e.misplaced > 0) {
        Some(format!("{}: {}", e.estimator, super::misplaced_reason(e)))
    } else {
        rejected.first().map(|&worst| {
            format!(
                "{} of {} values differ (Holm, family-wise α = {alpha:e}); worst, value {worst}: {}",
                rejected.len(),
                tests.len(),
                tests[worst]
            )
        })
    };
    Ok(Comparison {
        a: ea.estimator.clone(),
        b: eb.estimator.clone(),
        verdict: Verdict::from_reason(&reason),
        reason,
        p_value: family_p,
        alpha,
        tests,
    })
}
