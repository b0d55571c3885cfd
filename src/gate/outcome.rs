//! What one job concluded: the gate's verdict on the pooled replicas, the per-sample
//! variance, cost and efficiency, and the convergence of the error measured across
//! replicas. Pure statistics, from what the study engine sampled: the report only
//! formats these.

use super::{judge, judge_replicas, PowerStatement, Sensitivity, Verdict};
use crate::runner::Sampler;
use crate::stats::{efficiency, loglog_slope, Accumulator, SlopeFit};
use crate::study::{BiasPlan, CurvePoint, Job, JobPlan, Sampled, Stopped};
use serde::Serialize;

/// Level of the convergence slope's confidence interval.
pub const SLOPE_LEVEL: f64 = 0.95;

/// How a report names a job and what it belongs to.
#[derive(Clone, Debug, PartialEq)]
pub struct JobLabels {
    pub case: String,
    pub scene: String,
    /// The sensor's kind; `sensor_index` is its place in the case.
    pub sensor: String,
    pub sensor_index: usize,
    pub estimator: String,
    /// A deliberately wrong estimator.
    pub planted: bool,
    /// Where the expected values come from.
    pub expected_source: String,
}

/// One measurement (a pixel) of a multi-measurement sensor.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeasurementOutcome {
    pub estimate: f64,
    pub std_error: f64,
    pub expected: f64,
    pub p_value: f64,
}

/// One estimator on one sensor of one case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseOutcome {
    pub case: String,
    pub scene: String,
    /// The sensor's kind; `sensor_index` is its place in the case.
    pub sensor: String,
    pub sensor_index: usize,
    pub sensor_description: String,
    pub estimator: String,
    /// A deliberately wrong estimator.
    pub planted: bool,
    pub verdict: Verdict,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    pub samples: u64,
    pub replicas: u32,
    /// Where the uniforms came from; under `sobol` the interval, p-value and resolution
    /// are Student's t over the replicas' means (`variance` and `efficiency` stay
    /// per-sample figures, which under RQMC do not give the error).
    pub sampler: Sampler,
    pub stopped: Stopped,
    pub non_finite: u64,
    pub misplaced: u64,
    /// How many measurements the sensor takes; the fields below are those of the one
    /// with the smallest p-value, `measurement`.
    pub measurements: usize,
    pub measurement: usize,
    pub estimate: Option<f64>,
    pub std_error: Option<f64>,
    /// The confidence interval at level `1 − alpha`.
    pub ci_low: Option<f64>,
    pub ci_high: Option<f64>,
    pub expected: f64,
    pub expected_source: String,
    /// Holm-adjusted over the sensor's measurements.
    pub p_value: f64,
    pub alpha: f64,
    /// Per-sample variance `σ²`.
    pub variance: Option<f64>,
    /// Wall time of the job (all threads).
    pub seconds: f64,
    /// CPU time of the threads that sampled, summed over all batches
    /// (`CLOCK_THREAD_CPUTIME_ID`: not the time a shared machine gave to others).
    pub thread_seconds: f64,
    /// `thread_seconds / samples`: CPU seconds per sample.
    pub time_per_sample: Option<f64>,
    /// `1/(σ² t)`, `t` the CPU time per sample.
    pub efficiency: Option<f64>,
    /// CPU time of the pilot that tuned the estimator for this job (its roulette
    /// threshold, [`crate::estimators::ChosenThreshold`]), summed over the shards that
    /// ran it: a one-off cost, in none of `seconds`, `thread_seconds`, `time_per_sample`
    /// and `efficiency`. Absent when there was nothing to tune.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tuning_seconds: Option<f64>,
    /// The pooled moments of measurement 0 (what `furnace bench` tracks across commits:
    /// the same measurement in every run, whichever the gate reported). Not in
    /// `report.json`.
    #[serde(skip)]
    pub first_moments: Option<Accumulator>,
    /// What a bias budget planned: the bias, the power asked for and reached, the
    /// samples needed and planned (`None` for other budgets).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bias_plan: Option<BiasPlan>,
    /// The power the test had against the bias a pass claims to catch.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub power: Option<PowerStatement>,
    /// Whether the verdict was the test's to make, and what it made: `Some(true)` a
    /// rejection stood, `Some(false)` every value was judged and none was rejected;
    /// `None` otherwise (not applicable, non-finite or misplaced samples, values the t test
    /// cannot judge). A run-level correction re-decides only the `Some` ones.
    #[serde(skip)]
    pub tested: Option<bool>,
    /// Slope of `ln RMSE` against `ln N` (−1/2 for Monte Carlo) with its interval.
    pub convergence: Option<SlopeFit>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub convergence_note: Option<String>,
    pub curve: Vec<CurvePoint>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub values: Vec<MeasurementOutcome>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub diagnostics: Vec<String>,
    /// The tail diagnostic of `measurement`'s largest samples: the generalized Pareto
    /// shape `k̂` (`> 1/2`: the variance is likely infinite) with its standard error;
    /// `None` where no tail was fitted (too few samples, a bounded or exact estimator).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tail: Option<TailShape>,
}

/// A tail's generalized Pareto shape `k̂` and its asymptotic standard error.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TailShape {
    pub k: f64,
    pub std_error: f64,
}

impl CaseOutcome {
    fn blank(
        labels: &JobLabels,
        job: &Job,
        verdict: Verdict,
        reason: Option<String>,
        stopped: Stopped,
    ) -> Self {
        CaseOutcome {
            case: labels.case.clone(),
            scene: labels.scene.clone(),
            sensor: labels.sensor.clone(),
            sensor_index: labels.sensor_index,
            sensor_description: job.sensor.name(),
            estimator: labels.estimator.clone(),
            planted: labels.planted,
            verdict,
            reason,
            samples: 0,
            replicas: job.replicas,
            sampler: job.sampler,
            stopped,
            non_finite: 0,
            misplaced: 0,
            measurements: job.expected.len(),
            measurement: 0,
            estimate: None,
            std_error: None,
            ci_low: None,
            ci_high: None,
            expected: job.expected.first().copied().unwrap_or(f64::NAN),
            expected_source: labels.expected_source.clone(),
            p_value: 1.0,
            alpha: job.alpha,
            variance: None,
            seconds: 0.0,
            thread_seconds: 0.0,
            time_per_sample: None,
            efficiency: None,
            tuning_seconds: None,
            first_moments: None,
            bias_plan: None,
            power: None,
            tested: None,
            convergence: None,
            convergence_note: None,
            curve: Vec::new(),
            values: Vec::new(),
            diagnostics: Vec::new(),
            tail: None,
        }
    }

    /// The outcome of an estimator that does not apply.
    pub fn not_applicable(labels: &JobLabels, job: &Job, reason: String) -> Self {
        Self::blank(
            labels,
            job,
            Verdict::NotApplicable,
            Some(reason),
            Stopped::NotRun,
        )
    }

    /// The outcome of what the engine sampled for `job` under `plan`.
    pub fn judged(
        labels: &JobLabels,
        job: &Job,
        plan: &JobPlan,
        sampled: &Sampled,
        sensitivity: &Sensitivity,
    ) -> Self {
        let mut out = Self::blank(labels, job, Verdict::Fail, None, sampled.stopped);
        out.bias_plan = plan.bias;
        let (Some(pooled), Some(est)) = (&sampled.pooled, sampled.estimate(job)) else {
            out.reason = Some("no samples were taken".into());
            return out;
        };
        let samples = sampled.samples;
        out.samples = samples;
        out.seconds = sampled.seconds;
        out.thread_seconds = pooled.seconds;
        out.first_moments = pooled.values.first().copied();
        out.non_finite = est.non_finite();
        out.misplaced = pooled.misplaced;
        out.diagnostics = est.diagnostics.iter().map(|d| d.to_string()).collect();
        if let Some(t) = job.tuning {
            out.tuning_seconds = Some(t.seconds);
            out.diagnostics.push(t.note.clone());
        }
        if pooled.misplaced > 0 {
            out.diagnostics.push(format!(
                "{} contributions went to measurements that do not exist",
                pooled.misplaced
            ));
        }
        let t = pooled.seconds / samples.max(1) as f64;
        out.time_per_sample = Some(t);
        let est_clean = est.non_finite() == 0 && est.misplaced == 0;
        // One sketch per value, or one over all values of a sensor of many.
        let (tails, per_value) = (est.tails.clone(), est.tails.len() == est.values.len());
        let quasi = plan.sampler == Sampler::Sobol;
        let judged = if quasi {
            judge_replicas(
                est,
                &sampled.replica_values,
                job.expected,
                job.alpha,
                sensitivity,
            )
        } else {
            judge(est, job.expected, job.alpha, sensitivity)
        };
        match judged {
            Ok(mut g) => {
                let mut unstable = false;
                // The replicas' variance check is of per-sample variances: not under RQMC.
                if g.verdict == Verdict::Pass && !quasi {
                    if let Some(why) = replicas_disagree(&sampled.replica_values, job.alpha) {
                        g.verdict = Verdict::Inconclusive;
                        g.reason = Some(why);
                        unstable = true;
                    }
                }
                out.verdict = g.verdict;
                out.reason = g.reason.clone();
                out.p_value = g.p_value;
                out.power = g.power;
                out.tested = if est_clean && g.standing > 0 {
                    Some(true)
                } else if est_clean
                    && !unstable
                    && g.unjudged.is_empty()
                    && g.power.is_some_and(|p| p.achieved.is_some())
                {
                    Some(false)
                } else {
                    None
                };
                let worst = (0..g.tests.len())
                    .min_by(|&a, &b| g.tests[a].p_value.total_cmp(&g.tests[b].p_value))
                    .unwrap_or(0);
                if let Some(test) = g.tests.get(worst) {
                    out.measurement = worst;
                    out.estimate = Some(test.estimate);
                    out.std_error = Some(test.std_error);
                    out.ci_low = Some(test.ci_low);
                    out.ci_high = Some(test.ci_high);
                    out.expected = test.expected;
                }
                if g.tests.len() > 1 {
                    out.values = g
                        .tests
                        .iter()
                        .map(|t| MeasurementOutcome {
                            estimate: t.estimate,
                            std_error: t.std_error,
                            expected: t.expected,
                            p_value: t.p_value,
                        })
                        .collect();
                }
            }
            Err(err) => {
                out.reason = Some(format!("the test could not be made: {err}"));
                out.estimate = pooled.values.first().map(|a| a.mean());
            }
        }
        if let Some(acc) = pooled
            .values
            .get(out.measurement.min(pooled.values.len().saturating_sub(1)))
        {
            // A variance that leaves f64's range (values near 1e±300: σ² ≈ 1e±600) is
            // absent, never a silent ∞ or 0; the verdict is taken in the accumulator's
            // own scale and is unaffected.
            let variance = acc.variance();
            let representable = variance.is_finite() && (variance > 0.0 || acc.is_constant());
            out.variance = representable.then_some(variance);
            out.efficiency = representable
                .then(|| efficiency(variance, t).ok())
                .flatten();
        }
        let sketch = if per_value {
            tails.get(out.measurement)
        } else {
            tails.first()
        };
        out.tail = sketch
            .and_then(|t| t.tail_fit().ok())
            .filter(|f| f.k.is_finite())
            .map(|f| TailShape {
                k: f.k,
                std_error: f.std_error,
            });
        out.curve = sampled.curve.clone();
        let (n, rmse): (Vec<f64>, Vec<f64>) = out
            .curve
            .iter()
            .filter(|p| p.resolved())
            .map(|p| (p.samples as f64, p.rmse))
            .unzip();
        match loglog_slope(&n, &rmse, SLOPE_LEVEL) {
            Ok(fit) => out.convergence = Some(fit),
            Err(err) => {
                out.convergence_note = Some(if out.curve.iter().all(|p| !p.resolved()) {
                    "exact: the error is at rounding level at every sample count".into()
                } else {
                    format!("no slope: {err}")
                })
            }
        }
        out
    }
}

/// Why a pass is not one when its replicas disagree on the variance: Layard's (1973)
/// kurtosis-robust test of equal variances over each value's replicas, Holm at `alpha`
/// over the values ([`crate::stats::replica_variances_agree`]). Replicas that estimate one
/// variance agree but for a false alarm at `alpha`; ones that do not (a variance that
/// grows with the sample, as an infinite one does) make the pooled interval invalid.
/// `None` when they agree, or cannot be tested (fewer than 2 replicas, a constant one).
fn replicas_disagree(replicas: &[Vec<crate::stats::Accumulator>], alpha: f64) -> Option<String> {
    use crate::stats::{correct, replica_variances_agree, Correction};
    let values = replicas.first()?.len();
    let mut tests = Vec::new();
    for i in 0..values {
        let of_value: Vec<_> = replicas.iter().filter_map(|r| r.get(i).copied()).collect();
        // A spread at rounding level (an exact estimator) has no variance to compare.
        let rounding = of_value
            .iter()
            .any(|a| a.std_dev() <= crate::stats::ROUNDING_TOLERANCE * a.mean().abs());
        if rounding {
            continue;
        }
        if let Ok(t) = replica_variances_agree(&of_value, alpha, None) {
            tests.push((i, t));
        }
    }
    let p: Vec<f64> = tests.iter().map(|(_, t)| t.p_value).collect();
    let corrected = correct(&p, alpha, Correction::Holm).ok()?;
    let worst = (0..tests.len())
        .filter(|&k| corrected.rejected[k])
        .min_by(|&a, &b| p[a].total_cmp(&p[b]))?;
    let (i, t) = &tests[worst];
    Some(format!(
        "no value rejected, but the {} replicas disagree on the variance of value {i} (Layard's test: χ² = {:.1} on {} degrees of freedom, p = {:.2e} < α = {alpha:e}; largest over smallest replica variance {:.2}): the sample variance is not stable, so the interval is not valid (a heavy tail, or too few samples per replica; more samples per replica settle it)",
        replicas.len(),
        t.statistic,
        t.dof,
        t.p_value,
        t.spread
    ))
}

#[cfg(test)]
mod replica_tests {
    use super::replicas_disagree;
    use crate::stats::Accumulator;
    use rand::{RngExt, SeedableRng};

    fn replica(seed: u64, scale: f64) -> Vec<Accumulator> {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        vec![(0..4000).map(|_| scale * rng.random::<f64>()).collect()]
    }

    /// Replicas of one variance agree; one replica of twice the spread is caught, and
    /// the reason says what settles it.
    #[test]
    fn replicas_of_unequal_variance_are_caught() {
        let same: Vec<_> = (0..8).map(|r| replica(r, 1.0)).collect();
        assert_eq!(replicas_disagree(&same, 1e-4), None);
        let mut odd = same.clone();
        odd[3] = replica(3, 2.0);
        let why = replicas_disagree(&odd, 1e-4).expect("a replica of 4× the variance");
        assert!(
            why.contains("replicas disagree on the variance of value 0"),
            "{why}"
        );
        assert_eq!(
            replicas_disagree(&same[..1], 1e-4),
            None,
            "one replica: no test"
        );
    }
}
