//! The verdict under randomized quasi-Monte Carlo ([`crate::runner::Sampler::Sobol`]).
//!
//! Within a replica the samples share one scrambled Sobol sequence, so they are not
//! independent: the per-sample variance, skewness and contribution rules of
//! [`super::judge`] do not apply to them. The replicas are independent scramblings, each
//! an unbiased estimate (each scrambled point is uniform); their means `x̄₁ … x̄_R` are
//! what is judged, by Student's t on `R − 1` degrees of freedom, `t = (x̄ − μ)/(s_R/√R)`
//! (Owen 1997, "Monte Carlo variance of scrambled net quadrature", SIAM J. Numer. Anal.
//! 34(5); L'Ecuyer & Lemieux 2002, "Recent advances in randomized quasi-Monte Carlo
//! methods", §3: the interval from independent randomizations). Each replica's mean is a
//! sum over many points, asymptotically normal for scrambled nets (Loh 2003, "On the
//! asymptotic distribution of scrambled net quadrature", Ann. Statist. 31(4)), so the t
//! test on its few replicas is valid; the calibration tests check it
//! (`tests/gates/rqmc.rs`).
//!
//! Power: the normal approximation to the noncentral t with t quantiles, a shift `δ` (in
//! standard errors of the replicas' mean) rejected with probability
//! `≈ T_{R−1}(δ − t_{1−α'/2, R−1})`, so the resolution is `(t_{1−α'/2} + t_{power}) · se/|μ|`
//! at the per-value level `α' = α/m` (Bonferroni, a lower bound on Holm's power).

use super::Verdict;
use super::{
    holm_family, infinite_variance_reason, sample_fault, underpowered_reason, value_name,
    GateError, GateReport, PowerStatement, Sensitivity, ZERO_EXPECTED,
};
use crate::estimators::Estimate;
use crate::stats::{one_sample_t_test, student_t_cdf, student_t_isf, Accumulator, StatsError};

/// The replicas' means of value `i`, as one accumulator of `R` values.
fn replica_means(replicas: &[Vec<Accumulator>], i: usize) -> Accumulator {
    let means: Vec<f64> = replicas.iter().map(|r| r[i].mean()).collect();
    Accumulator::from_slice(&means)
}

/// Tests the replicas' means of each value against `expected` at family-wise `alpha`
/// (Holm), stating the power against `sensitivity`. `est` is the pooled estimate (its
/// non-finite and misplaced counts, diagnostics and sample count); `replicas` each
/// replica's values, replica-major.
pub fn judge_replicas(
    est: Estimate,
    replicas: &[Vec<Accumulator>],
    expected: &[f64],
    alpha: f64,
    sensitivity: &Sensitivity,
) -> Result<GateReport, GateError> {
    if expected.len() != est.values.len() {
        return Err(GateError::ExpectedCount {
            expected: expected.len(),
            values: est.values.len(),
        });
    }
    let r = replicas.len();
    let tests = if r >= 2 && replicas.iter().all(|v| v.len() == expected.len()) {
        expected
            .iter()
            .enumerate()
            .map(|(i, &e)| one_sample_t_test(&replica_means(replicas, i), e, alpha))
            .collect::<Result<Vec<_>, _>>()?
    } else {
        Vec::new()
    };
    let p: Vec<f64> = tests.iter().map(|t| t.p_value).collect();
    let (family_p, rejected) = holm_family(&p, alpha)?;
    let power = replica_power(&tests, expected, alpha, sensitivity, r, est.samples)?;
    let (verdict, reason) = if let Some(fault) = sample_fault(&est) {
        (Verdict::Fail, Some(fault))
    } else if tests.is_empty() {
        (
            Verdict::Inconclusive,
            Some(format!(
                "{r} replicas: the quasi-random sampler's test is Student's t over the replicas' means, which needs at least 2 (use 16 or more)"
            )),
        )
    } else if let Some(&worst) = rejected.first() {
        (
            Verdict::Fail,
            Some(format!(
                "{} of {} values rejected (Student's t over {r} replica means, Holm, family-wise α = {alpha:e}); worst, {}{}",
                rejected.len(),
                tests.len(),
                value_name(&est, worst),
                tests[worst]
            )),
        )
    } else if power.achieved.is_none() {
        (Verdict::Inconclusive, Some(ZERO_EXPECTED.into()))
    } else if let Some(d) = est.diagnostics.iter().find(|d| d.infinite_variance()) {
        (Verdict::Inconclusive, Some(infinite_variance_reason(d)))
    } else if !power.sufficient() {
        let needed = power.needed_samples.map_or("more samples".into(), |n| {
            format!("≤ {:.2e} samples (at the Monte Carlo rate; fewer if the quasi-random error falls faster), or more replicas", n as f64)
        });
        (
            Verdict::Inconclusive,
            Some(underpowered_reason(&power, &needed)),
        )
    } else {
        (Verdict::Pass, None)
    };
    Ok(GateReport {
        estimator: est.estimator.clone(),
        sensor: est.sensor.clone(),
        verdict,
        reason,
        p_value: family_p,
        alpha,
        expected: expected.to_vec(),
        standing: if verdict == Verdict::Fail && !tests.is_empty() {
            rejected.len()
        } else {
            0
        },
        tests,
        power: Some(power),
        unjudged: Vec::new(),
        estimate: Some(est),
    })
}

/// The power of the replica t tests (see the module docs) for the value of largest
/// relative standard error.
fn replica_power(
    tests: &[crate::stats::OneSampleResult],
    expected: &[f64],
    alpha: f64,
    sensitivity: &Sensitivity,
    replicas: usize,
    samples: u64,
) -> Result<PowerStatement, GateError> {
    let per_value = alpha / expected.len().max(1) as f64;
    let dof = replicas.saturating_sub(1).max(1) as f64;
    let critical = student_t_isf(0.5 * per_value, dof).map_err(StatsError::from)?;
    let z = critical + student_t_isf(1.0 - sensitivity.power, dof).map_err(StatsError::from)?;
    let mut worst: Option<f64> = None;
    let mut zero_expected = 0;
    for (t, &e) in tests.iter().zip(expected) {
        if e == 0.0 {
            zero_expected += 1;
            continue;
        }
        let rse = if t.std_error.is_finite() {
            t.std_error / e.abs()
        } else {
            f64::INFINITY
        };
        worst = Some(worst.map_or(rse, |w: f64| w.max(rse)));
    }
    let (achieved, resolution, needed_samples) = match worst {
        None => (None, None, None),
        Some(rse) => {
            let achieved = if rse == 0.0 {
                1.0
            } else if rse.is_finite() {
                student_t_cdf(sensitivity.relative_bias / rse - critical, dof)
                    .map_err(StatsError::from)?
            } else {
                0.0
            };
            let resolution = z * rse;
            let needed = rse.is_finite().then(|| {
                let scale = (resolution / sensitivity.relative_bias).powi(2);
                (samples.max(1) as f64 * scale).ceil().max(2.0) as u64
            });
            (Some(achieved), Some(resolution), needed)
        }
    };
    Ok(PowerStatement {
        relative_bias: sensitivity.relative_bias,
        requested: sensitivity.power,
        achieved,
        resolution,
        needed_samples,
        zero_expected,
    })
}

/// Replicas of a quasi-random gate unless the caller says otherwise: with `R − 1 = 15`
/// degrees of freedom the two-sided t quantile at α = 10⁻⁴ is 5.24 (the normal's 3.89),
/// at 10⁻⁵ 6.50 (against 4.42; with 8 replicas it would be 7.88 and 11.21): a resolution
/// within 1.5× of what the same spread would give the normal test for 16 replicas,
/// against 2.5× for 8 (`rqmc_tests::the_quoted_t_quantiles`).
pub const DEFAULT_SOBOL_REPLICAS: u32 = 16;

/// [`super::check_estimator`] under the Sobol sampler: `config.plan.samples` split into
/// `replicas` independently scrambled replicas (of `config.plan.batch_size` per batch,
/// seeds from `config.plan.seed`), judged by [`judge_replicas`].
pub fn check_quasi_random(
    scene: &crate::scene::Scene,
    sensor: &dyn crate::sensors::Sensor,
    estimator: &dyn crate::estimators::Estimator,
    expected: &[f64],
    config: &super::GateConfig,
    replicas: u32,
) -> Result<GateReport, GateError> {
    use crate::estimators::EstimateError;
    use crate::study::{drive, Budget, Job, Live};
    if let Some(report) = super::preflight(scene, sensor, estimator, expected, config.alpha)? {
        return Ok(report);
    }
    sensor.validate(scene).map_err(EstimateError::from)?;
    let name = estimator.name();
    let job = Job {
        name: &name,
        scene,
        sensor,
        estimator,
        expected,
        budget: Budget::Samples(config.plan.samples),
        alpha: config.alpha,
        replicas: replicas.max(2),
        batch_size: Some(config.plan.batch_size),
        seed: config.plan.seed,
        sampler: crate::runner::Sampler::Sobol,
        tuning: None,
    };
    let plan = job.plan()?;
    let start = std::time::Instant::now();
    let clock = || start.elapsed().as_secs_f64();
    let sampled = drive(&job, &plan, &mut Live::new(&job), &clock)?;
    let Some(est) = sampled.estimate(&job) else {
        return Err(GateError::Stats(StatsError::TooFewSamples {
            needed: 2,
            got: 0,
        }));
    };
    judge_replicas(
        est,
        &sampled.replica_values,
        expected,
        config.alpha,
        &config.sensitivity,
    )
}

#[cfg(test)]
#[path = "rqmc_tests.rs"]
mod tests;
