//! Correctness gates: an estimator's measurements against their closed forms, and two
//! estimators of the same measurements against each other.
//!
//! A gate runs a fixed [`Plan`] (so its result is bit-identical for any thread count),
//! tests every measurement with the one-sample t test, and controls the family-wise
//! false-positive rate over the measurements (pixels, bounce terms) with Holm's step-down
//! procedure (Holm 1979), valid whatever the dependence between them. A failing gate says
//! why in words: which measurement, by how many standard errors, at what p-value; or that
//! samples were not finite; or that the estimator sent light to bounce terms beyond its
//! depth limit (or to measurements that do not exist). An estimate equal to its closed
//! form up to [`crate::stats::ROUNDING_TOLERANCE`] passes whatever its standard error (an exact
//! estimator's "standard error" is rounding noise).
//!
//! Budgets: [`plan_for_bias`] (and [`plan_comparison`] for two estimators) size a plan
//! from a pilot so that a given relative bias is rejected with a given power; [`Gate`]
//! wraps planning and checking in a builder for a renderer author's own integrator.
//!
//! Depends on [`crate::estimators`], [`crate::sensors`], [`crate::scene`], [`crate::stats`].

mod builder;
mod compare;
mod family;
mod judge;
mod outcome;
mod plan;
mod rqmc;

pub use builder::Gate;
pub use compare::{compare_estimators, compare_with_plans, Comparison};
pub use family::{apply_family, FamilyStatement, RunCorrection, RunFamily};
pub use judge::{judge, power_statement, robust_t, PowerStatement, Sensitivity, Unjudged};
pub use outcome::{CaseOutcome, JobLabels, MeasurementOutcome, TailShape, SLOPE_LEVEL};
pub use plan::{plan_comparison, plan_for_bias, ComparisonPlan, GatePlan};
pub use rqmc::{check_quasi_random, judge_replicas, DEFAULT_SOBOL_REPLICAS};

use crate::estimators::{Applicability, Estimate, EstimateError, Estimator};
use crate::runner::Plan;
use crate::scene::Scene;
use crate::sensors::Sensor;
use crate::stats::{holm_bonferroni, OneSampleResult, StatsError};
use crate::study::{drive, Budget, Job, JobPlan, Live, StudyError};
use serde::{Deserialize, Serialize};
use std::fmt;
use thiserror::Error;

/// What a gate concluded: one of four, each with its reason where it has one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The test could have failed (it had the power it states) and did not.
    Pass,
    /// The estimate differs from the expected value by more than chance allows at α.
    Fail,
    /// The test cannot decide: too little power, too few contributions, or a diagnosis
    /// (heavy tails) that makes its interval invalid; the reason says what would settle it.
    Inconclusive,
    /// The estimator cannot see the scene through the sensor.
    NotApplicable,
}

impl Verdict {
    /// The word a person reads: `PASS`, `FAIL`, `INCONCLUSIVE`, `NOT APPLICABLE`.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Pass => "PASS",
            Verdict::Fail => "FAIL",
            Verdict::Inconclusive => "INCONCLUSIVE",
            Verdict::NotApplicable => "NOT APPLICABLE",
        }
    }
    /// The short lower-case label of tables: `pass`, `FAIL`, `inconclusive`, `n/a`.
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Pass => "pass",
            Verdict::Fail => "FAIL",
            Verdict::Inconclusive => "inconclusive",
            Verdict::NotApplicable => "n/a",
        }
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.word())
    }
}

/// How a gate samples, at what family-wise level it rejects, and what a pass must be
/// able to see.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GateConfig {
    pub plan: Plan,
    /// The probability that a correct estimator fails this gate (over all its measurements).
    pub alpha: f64,
    /// The bias a pass claims to catch, and with what power.
    pub sensitivity: Sensitivity,
}

impl GateConfig {
    /// `plan` at level `alpha`, a pass claiming the default [`Sensitivity`] (0.5 % with
    /// power 0.9).
    pub fn new(plan: Plan, alpha: f64) -> Self {
        Self {
            plan,
            alpha,
            sensitivity: Sensitivity::default(),
        }
    }
}

#[derive(Debug, Error)]
pub enum GateError {
    #[error("{expected} expected values given for {values} measured values")]
    ExpectedCount { expected: usize, values: usize },
    #[error("expected value {index} is {value}: it must be finite")]
    ExpectedNotFinite { index: usize, value: f64 },
    #[error(transparent)]
    Estimate(#[from] EstimateError),
    #[error(transparent)]
    Stats(#[from] StatsError),
    #[error(transparent)]
    Study(#[from] StudyError),
}

/// The result of [`check_estimator`].
#[derive(Clone, Debug, Serialize)]
pub struct GateReport {
    pub estimator: String,
    pub sensor: String,
    pub verdict: Verdict,
    /// Why the gate failed or does not apply, in words; `None` when it passed.
    pub reason: Option<String>,
    /// The family's p-value: the smallest Holm-adjusted p-value over the measurements
    /// (1 when not applicable).
    pub p_value: f64,
    pub alpha: f64,
    /// What was measured; `None` when the estimator does not apply.
    pub estimate: Option<Estimate>,
    /// The closed forms, aligned with `estimate.values`.
    pub expected: Vec<f64>,
    /// One test per value of `estimate.values`.
    pub tests: Vec<OneSampleResult>,
    /// The power the tests had against the bias a pass claims to catch (`None` when not
    /// applicable).
    pub power: Option<PowerStatement>,
    /// The values the t test cannot judge, and why.
    pub unjudged: Vec<Unjudged>,
    /// Rejections that stand (0 when none did, or nothing was tested).
    pub standing: usize,
}

impl GateReport {
    pub fn passed(&self) -> bool {
        self.verdict == Verdict::Pass
    }
}

impl fmt::Display for GateReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} on {}: {}", self.estimator, self.sensor, self.verdict)?;
        if let Some(reason) = &self.reason {
            write!(f, ": {reason}")?;
        } else if let [test] = self.tests.as_slice() {
            write!(f, ": {test}")?;
        } else {
            write!(
                f,
                ": {} values, family p = {:.3e} ≥ α = {:e}",
                self.tests.len(),
                self.p_value,
                self.alpha
            )?;
        }
        if let (Verdict::Pass, Some(power)) = (self.verdict, &self.power) {
            write!(f, "; {power}")?;
        }
        Ok(())
    }
}

/// Checks `estimator`'s measurements of `sensor` in `scene` against `expected` (one value
/// per measurement, or per measurement and bounce term for a depth-resolved estimator,
/// measurement-major, as in [`Estimate::values`]).
///
/// An estimator that cannot see the scene gets [`Verdict::NotApplicable`], not a failure.
/// Non-finite samples fail the gate. It samples `estimator` as given: one with free
/// choices (a roulette threshold chosen per job) is tuned by [`Gate::check`], or by
/// [`crate::study::tune`] before this.
pub fn check_estimator(
    scene: &Scene,
    sensor: &dyn Sensor,
    estimator: &dyn Estimator,
    expected: &[f64],
    config: &GateConfig,
) -> Result<GateReport, GateError> {
    if let Some(report) = preflight(scene, sensor, estimator, expected, config.alpha)? {
        return Ok(report);
    }
    let est = run_plan(scene, sensor, estimator, &config.plan, config.alpha)?;
    judge(est, expected, config.alpha, &config.sensitivity)
}

/// Samples `plan` through the study engine as a job of one replica.
pub(crate) fn run_plan(
    scene: &Scene,
    sensor: &dyn Sensor,
    estimator: &dyn Estimator,
    plan: &Plan,
    alpha: f64,
) -> Result<Estimate, GateError> {
    sensor.validate(scene).map_err(EstimateError::from)?;
    let name = estimator.name();
    let job = Job {
        name: &name,
        scene,
        sensor,
        estimator,
        expected: &[],
        budget: Budget::Samples(plan.samples),
        alpha,
        replicas: 1,
        batch_size: Some(plan.batch_size),
        seed: plan.seed,
        sampler: crate::runner::Sampler::Pseudo,
        tuning: None,
    };
    let start = std::time::Instant::now();
    let clock = || start.elapsed().as_secs_f64();
    let sampled = drive(&job, &JobPlan::single(*plan), &mut Live::new(&job), &clock)?;
    let mut est = sampled.estimate(&job).unwrap_or_else(|| Estimate {
        estimator: name.clone(),
        sensor: sensor.name(),
        terms: estimator.terms().max(1),
        values: vec![
            crate::stats::Accumulator::new();
            sensor.measurements() * estimator.terms().max(1)
        ],
        tails: Vec::new(),
        samples: 0,
        seconds: 0.0,
        diagnostics: estimator.diagnostics(scene, sensor),
        misplaced: 0,
    });
    est.seconds = clock();
    Ok(est)
}

/// Holm's step-down procedure over a family of p-values at level `alpha`: the family's
/// p-value (its smallest adjusted p-value; 0 for an empty family, which has nothing to
/// pass on) and the rejected members, most significant first.
pub(crate) fn holm_family(p: &[f64], alpha: f64) -> Result<(f64, Vec<usize>), GateError> {
    if p.is_empty() {
        return Ok((0.0, Vec::new()));
    }
    let holm = holm_bonferroni(p, alpha)?;
    let mut rejected = holm.rejected_indices();
    rejected.sort_by(|&a, &b| holm.adjusted[a].total_cmp(&holm.adjusted[b]));
    Ok((holm.adjusted.iter().copied().fold(1.0, f64::min), rejected))
}

impl Verdict {
    /// `Fail` when there is a reason to fail, else `Pass`.
    pub(crate) fn from_reason(reason: &Option<String>) -> Self {
        if reason.is_some() {
            Verdict::Fail
        } else {
            Verdict::Pass
        }
    }
}

/// Why a job fails whatever its test says: non-finite samples, or contributions to
/// values that do not exist ([`misplaced_reason`]); `None` when neither.
fn sample_fault(est: &Estimate) -> Option<String> {
    let non_finite = est.non_finite();
    if non_finite > 0 {
        Some(format!(
            "{non_finite} non-finite samples (NaN or ±∞) among {} samples",
            est.samples
        ))
    } else if est.misplaced > 0 {
        Some(misplaced_reason(est))
    } else {
        None
    }
}

/// How a reason names value `i` of `est` (`""` for a sensor's only value).
fn value_name(est: &Estimate, i: usize) -> String {
    let (j, k) = (i / est.terms, i % est.terms);
    match (est.measurements(), est.terms) {
        (1, 1) => String::new(),
        (_, 1) => format!("measurement {j}: "),
        _ => format!("measurement {j}, bounce {k}: "),
    }
}

/// Why a test of values that are all 0 is inconclusive.
const ZERO_EXPECTED: &str = "every expected value is 0: a multiplicative bias of any size leaves them 0, so this test cannot detect one (measure something the estimator can see)";

/// Why no rejection is a pass neither where the estimator declares an infinite variance.
fn infinite_variance_reason(d: &crate::estimators::Diagnostic) -> String {
    format!("no value rejected, but the estimator's variance is infinite here, so no interval is valid: {d}")
}

/// Why no rejection is no pass at less power than asked for; `needed` says what would
/// settle it.
fn underpowered_reason(power: &PowerStatement, needed: &str) -> String {
    format!(
        "no value rejected, but the test had {power} < {} asked for: needs {needed} for power {} at a relative bias of {:e}",
        power.requested, power.requested, power.relative_bias
    )
}

/// The checks before sampling: every expected value finite (else an error), and the
/// estimator able to see the scene (else the `NotApplicable` report, returned as is).
fn preflight(
    scene: &Scene,
    sensor: &dyn Sensor,
    estimator: &dyn Estimator,
    expected: &[f64],
    alpha: f64,
) -> Result<Option<GateReport>, GateError> {
    if let Some((index, &value)) = expected.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(GateError::ExpectedNotFinite { index, value });
    }
    Ok(match estimator.applies(scene, sensor) {
        Applicability::NotApplicable { reason } => Some(GateReport {
            estimator: estimator.name(),
            sensor: sensor.name(),
            verdict: Verdict::NotApplicable,
            reason: Some(reason),
            p_value: 1.0,
            alpha,
            estimate: None,
            expected: expected.to_vec(),
            tests: Vec::new(),
            power: None,
            unjudged: Vec::new(),
            standing: 0,
        }),
        Applicability::Applies => None,
    })
}

/// Why an estimate whose estimator wrote to terms or measurements that do not exist
/// fails: with a depth limit `K` in depth-resolved mode that is light beyond bounce `K`.
fn misplaced_reason(est: &Estimate) -> String {
    let terms = if est.terms > 1 {
        format!(
            " (it reports bounces 0..={}, so these are bounces beyond its depth limit {})",
            est.terms - 1,
            est.terms - 1
        )
    } else {
        String::new()
    };
    format!(
        "{} contributions went to bounce terms or measurements that do not exist{terms}",
        est.misplaced
    )
}

/// [`check_estimator`] for `cargo test`: panics with the gate's explanation unless it
/// passes (a not-applicable pair panics too: a test that asserts nothing is a defect).
pub fn assert_unbiased(
    scene: &Scene,
    sensor: &dyn Sensor,
    estimator: &dyn Estimator,
    expected: &[f64],
    config: &GateConfig,
) -> GateReport {
    let report = check_estimator(scene, sensor, estimator, expected, config)
        .unwrap_or_else(|e| panic!("the gate could not run: {e}"));
    assert!(report.passed(), "{report}");
    report
}

#[cfg(test)]
mod tests;
