//! The verdict on a finished estimate: pass, fail or inconclusive, with the reason, and
//! the power the test had.
//!
//! A pass must mean the test could have failed: it states its power against the
//! relative bias it claims to catch ([`Sensitivity`]), and a pass whose power falls
//! short of the power asked for is [`Verdict::Inconclusive`], with the samples that
//! would settle it. Power is that of the two-sided test at the Bonferroni level `α/m`
//! per value (a lower bound on Holm's), for the measurement with the largest relative
//! standard error, in the normal approximation ([`crate::stats::power`]).

use super::{
    holm_family, infinite_variance_reason, sample_fault, underpowered_reason, value_name,
    GateError, GateReport, Verdict, ZERO_EXPECTED,
};
use crate::estimators::Estimate;
use crate::stats::{
    detectable_shift, one_sample_t_test, pooled_skewness, power, CannotJudge, Judgeable,
    NormalityRule, ROUNDING_TOLERANCE,
};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::fmt;

/// What a pass claims to be able to see: a relative bias `relative_bias` of any one
/// value rejected with probability at least `power`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Sensitivity {
    /// In (0, 1); 0.005 by default.
    pub relative_bias: f64,
    /// In (0, 1); 0.9 by default.
    #[serde(default = "default_power")]
    pub power: f64,
}

fn default_power() -> f64 {
    0.9
}

impl Default for Sensitivity {
    fn default() -> Self {
        Self {
            relative_bias: 0.005,
            power: 0.9,
        }
    }
}

/// The power a test had, from the run's own standard errors and sample count.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PowerStatement {
    /// The relative bias the power is stated against.
    pub relative_bias: f64,
    /// The power asked for.
    pub requested: f64,
    /// The probability that a bias of `relative_bias` in the least resolved value would
    /// have been rejected; `None` when no value has a non-zero expected value.
    pub achieved: Option<f64>,
    /// The smallest relative bias rejected with probability `requested` (the test's
    /// resolution); `None` as for `achieved`.
    pub resolution: Option<f64>,
    /// The samples at which `relative_bias` is rejected with probability `requested`
    /// (`None` as for `achieved`).
    pub needed_samples: Option<u64>,
    /// Values whose expected value is 0: a multiplicative bias leaves them 0, so their
    /// test cannot see one.
    pub zero_expected: usize,
}

impl PowerStatement {
    /// The test had the power it was asked for.
    pub fn sufficient(&self) -> bool {
        self.achieved.is_some_and(|p| p >= self.requested)
    }
}

impl fmt::Display for PowerStatement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.achieved, self.resolution) {
            (Some(p), Some(r)) => write!(
                f,
                "power {p:.3} against a relative bias of {:e} (resolution {r:.2e} at power {})",
                self.relative_bias, self.requested
            ),
            _ => write!(f, "no power against a multiplicative bias"),
        }
    }
}

/// The power of the tests of `est` against `sensitivity` at family-wise `alpha` over its
/// values.
pub fn power_statement(
    est: &Estimate,
    expected: &[f64],
    alpha: f64,
    sensitivity: &Sensitivity,
) -> Result<PowerStatement, GateError> {
    let m = expected.len().max(1);
    let per_value = alpha / m as f64;
    // The shift (in standard errors) rejected with the requested power, both tails.
    let z = detectable_shift(per_value, sensitivity.power)?;
    let mut worst: Option<f64> = None;
    let mut zero_expected = 0;
    for (acc, &e) in est.values.iter().zip(expected) {
        if e == 0.0 {
            zero_expected += 1;
            continue;
        }
        let se = acc.std_error();
        let relative = if se.is_finite() {
            se / e.abs()
        } else {
            f64::INFINITY
        };
        worst = Some(worst.map_or(relative, |w: f64| w.max(relative)));
    }
    let (achieved, resolution, needed_samples) = match worst {
        None => (None, None, None),
        Some(rse) => {
            let achieved = if rse == 0.0 {
                1.0
            } else if rse.is_finite() {
                power(sensitivity.relative_bias, rse, per_value)?
            } else {
                0.0
            };
            let resolution = z * rse;
            let needed = if rse.is_finite() {
                let scale = (resolution / sensitivity.relative_bias).powi(2);
                Some((est.samples.max(1) as f64 * scale).ceil().max(2.0) as u64)
            } else {
                None
            };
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

/// Values whose reasons [`Unjudged`] spells out (the rest are counted, their reason left
/// empty).
pub const REASONS_KEPT: usize = 16;

/// Why one value cannot be judged by the t test.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Unjudged {
    /// The value (measurement-major, as in [`Estimate::values`]).
    pub index: usize,
    /// In words, with what would settle it (empty past the first [`REASONS_KEPT`]).
    pub reason: String,
    /// For a shape the normal approximation cannot yet reach (skewness, few
    /// contributions, a heavy tail): the sign of the skewness, whose side of the
    /// studentized tail is the light one. `None` for a constant sample or too few samples.
    pub skew_sign: Option<f64>,
    /// Too few samples, or all equal but too few to call exact: nothing about this value
    /// can be concluded, whatever its deviation (a constant sample has no standard error).
    pub unusable: bool,
    /// Whether the sample variance rests on enough values for Chebyshev's bound
    /// ([`robust_t`]) to use it: `n/(g₂ + 3) ≥` [`FOUNDED_VARIANCE`].
    pub founded: bool,
}

/// The fewest effective values, `n/(g₂ + 3)` (`g₂` the sample excess kurtosis), a sample
/// variance must rest on before Chebyshev's bound may use it: the relative standard error
/// of `s²` is `√((κ − 1)/n)`, `κ = g₂ + 3`, so 100 keeps it near 0.1. A sky dome sampled by
/// area (skewness 135, `n/κ ≈ 1`) has its variance from one value, and a deviation of
/// 6 600 such standard errors proves nothing.
pub const FOUNDED_VARIANCE: f64 = 100.0;

/// Whether `acc`'s variance rests on at least [`FOUNDED_VARIANCE`] effective values.
fn variance_founded(acc: &crate::stats::Accumulator) -> bool {
    let kappa = acc.excess_kurtosis() + 3.0;
    kappa.is_finite() && acc.count() as f64 >= FOUNDED_VARIANCE * kappa.max(1.0)
}

impl Unjudged {
    /// Whether a rejection of this value with statistic `t` stands although the t test
    /// cannot judge it: on the light side of the studentized mean, or beyond
    /// [`robust_t`].
    ///
    /// Hall (1987, Ann. Probab. 15) gives the studentized mean's one-sided tails
    /// `P(T ≤ −z) = Φ(−z) + γ₁(2z² + 1)φ(z)/(6√n) + O(1/n)` and `P(T ≥ z) = Φ(−z) −
    /// γ₁(2z² + 1)φ(z)/(6√n) + O(1/n)`: for right-skewed samples (`γ₁ > 0`) a large
    /// value lifts the mean and its standard error together, so `T` is left-skewed and
    /// its right tail lighter than normal. A rejection with `t` of the sign of `γ₁` is
    /// therefore conservative to first order (what the normality rule guards against is
    /// the other side: a sample that missed the rare large values, whose mean and
    /// standard error are both too low). Under a heavy tail the same self-normalisation
    /// holds beyond the expansion: one value `X` large enough to dominate moves `x̄` by
    /// `X/n` and `s` by `X/√n`, so it moves `t` by about 1, not more; a large `t` on the
    /// side of the skewness takes many large values, i.e. a shifted mean (de la Peña, Lai
    /// & Shao, *Self-Normalized Processes*, 2009, ch. 2).
    pub fn rejection_stands(&self, t: f64, per_value_alpha: f64) -> bool {
        if self.unusable || !t.is_finite() {
            return false;
        }
        let light_side = self
            .skew_sign
            .is_some_and(|s| s != 0.0 && t.signum() == s.signum());
        light_side || (self.founded && t.abs() >= robust_t(per_value_alpha))
    }
}

/// `|t|` beyond which a rejection stands even where the t test's normal approximation is
/// not valid: Chebyshev's inequality `P(|x̄ − μ| ≥ k σ/√n) ≤ 1/k²` needs no shape, so a
/// value `k ≥ 1/√α'` standard errors off is rejected at level `α'` whatever its
/// skewness or contributions. (It uses the sample σ; under a heavy tail, whose sample σ
/// is mostly too small, such a rejection is of an estimate that is too far off for the
/// missing large values to explain only when it lies above the expected value. Both
/// directions are taken here; the reason says which.)
pub fn robust_t(per_value_alpha: f64) -> f64 {
    1.0 / per_value_alpha.sqrt()
}

/// Tests a finished estimate against `expected` at family-wise level `alpha`, stating
/// the power against `sensitivity`.
///
/// Each value is first asked whether the t test may judge it ([`NormalityRule`](crate::stats::NormalityRule) at the
/// per-value level `α/m`: enough samples for its skewness — the larger of its own and
/// its sensor's pooled skewness —, enough non-zero contributions, a zero variance that is
/// evidence rather than luck) and whether its tail is heavy ([`TailSketch::diagnose`](crate::stats::TailSketch::diagnose):
/// infinite variance makes the interval invalid).
///
/// Fail: non-finite samples, contributions to values that do not exist, or a value
/// rejected (Holm) that can be judged, or that cannot but whose rejection stands
/// ([`Unjudged::rejection_stands`]: on the light side of its skewness, or beyond
/// [`robust_t`]).
/// Inconclusive: no value rejected, but some value cannot be judged, the test lacked the
/// power asked for, or no value could see a multiplicative bias (every expected value
/// 0). Pass: none of these.
pub fn judge(
    est: Estimate,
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
    let non_finite = est.non_finite();
    let tests = match est
        .values
        .iter()
        .zip(expected)
        .map(|(acc, &e)| one_sample_t_test(acc, e, alpha))
        .collect::<Result<Vec<_>, _>>()
    {
        Ok(tests) => tests,
        // A value with too few finite samples to test: the non-finite ones are the reason.
        Err(_) if non_finite > 0 => Vec::new(),
        Err(e) => return Err(e.into()),
    };
    let p: Vec<f64> = tests.iter().map(|t| t.p_value).collect();
    let (family_p, rejected) = holm_family(&p, alpha)?;
    let power = power_statement(&est, expected, alpha, sensitivity)?;
    let per_value = alpha / expected.len().max(1) as f64;
    let thresholds = NormalityRule::default().at_level(per_value)?;
    let unjudged = unjudged_values(&est, expected, &thresholds);
    // `unjudged` is in value order: a binary search, not a scan per rejection (a camera
    // can have a million of each).
    let is_unjudged = |i: usize| {
        unjudged
            .binary_search_by_key(&i, |u| u.index)
            .ok()
            .map(|k| &unjudged[k])
    };
    let rare = thresholds.rare_value;
    // Rejections that stand: judged ones, and unjudged ones beyond the robust bound; not
    // a constant sample within what a rare second value could explain.
    // A declared infinite variance leaves only the light side of each value's skewness:
    // there a large t takes many large values (see [`Unjudged::rejection_stands`]); on
    // the other side the missing large values explain any deviation.
    let infinite = est.diagnostics.iter().any(|d| d.infinite_variance());
    let light_side = |i: usize| {
        let g = est.values[i].third_standardized();
        g != 0.0 && !g.is_nan() && tests[i].statistic.signum() == g.signum()
    };
    let standing: Vec<usize> = rejected
        .iter()
        .copied()
        .filter(|&i| {
            is_unjudged(i).is_none_or(|u| u.rejection_stands(tests[i].statistic, per_value))
                && !within_a_rare_value(&est.values[i], expected[i], rare)
                && (!infinite || light_side(i))
        })
        .collect();
    let name = |i: usize| value_name(&est, i);
    let (verdict, reason) = if let Some(fault) = sample_fault(&est) {
        (Verdict::Fail, Some(fault))
    } else if let Some(&worst) = standing.first() {
        let robust = match is_unjudged(worst) {
            Some(u) if u.founded && tests[worst].statistic.abs() >= robust_t(per_value) => format!(
                " (the t test cannot judge this value — {} — but it lies {:.0} standard errors off, beyond Chebyshev's bound {:.0} at α/m, which needs no normal approximation)",
                u.reason,
                tests[worst].statistic.abs(),
                robust_t(per_value)
            ),
            Some(u) => format!(
                " (the t test cannot judge this value's other side — {} — but this deviation lies on the side of its skewness, where the studentized mean's tail is lighter than normal, so the rejection is conservative)",
                u.reason
            ),
            None => String::new(),
        };
        (
            Verdict::Fail,
            Some(format!(
                "{} of {} values rejected (Holm, family-wise α = {alpha:e}); worst, {}{}{robust}",
                standing.len(),
                tests.len(),
                name(worst),
                tests[worst]
            )),
        )
    } else if power.achieved.is_none() {
        (Verdict::Inconclusive, Some(ZERO_EXPECTED.into()))
    } else if let Some(d) = est.diagnostics.iter().find(|d| d.infinite_variance()) {
        (Verdict::Inconclusive, Some(infinite_variance_reason(d)))
    } else if let Some(first) = unjudged.first() {
        (
            Verdict::Inconclusive,
            Some(format!(
                "{} of {} values cannot be judged by the t test; first, {}{}",
                unjudged.len(),
                tests.len(),
                name(first.index),
                first.reason
            )),
        )
    } else if !power.sufficient() {
        let needed = power.needed_samples.map_or("more samples".into(), |n| {
            format!("≈ {:.2e} samples", n as f64)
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
        tests,
        power: Some(power),
        standing: standing.len(),
        unjudged,
        estimate: Some(est),
    })
}

/// Whether a constant sample (all `n` values equal, to rounding) lies within `ε`
/// (relative) of the expected value: `n` equal samples rule out a second value only of
/// probability ≥ `ε` (the normality rule's `rare_value`), and one of smaller probability
/// `p` moves the mean by `p·(v₂ − v₁)`: a zero, by up to `ε` of the value. (Under a sky of
/// radius 10⁴ at height 1 a cosine-sampled ray misses it with probability 10⁻⁸: 20 000
/// samples all read `πL`, the answer `πL(1 − 10⁻⁸)`.)
fn within_a_rare_value(acc: &crate::stats::Accumulator, expected: f64, rare: f64) -> bool {
    let x = acc.mean();
    let constant = acc.is_constant() || acc.std_dev() <= ROUNDING_TOLERANCE * x.abs();
    constant && (x - expected).abs() <= rare * x.abs().max(expected.abs())
}

/// No sample came within [`REACH`] of the expected value's magnitude.
pub const REACH: f64 = 1e-3;

/// Why a value whose every sample lies below `REACH·|expected|` in magnitude can be judged
/// by no test: its mean cannot reach the expected value unless values far larger than any
/// drawn exist, and whether they do (a correct estimator whose mass lies in events this
/// budget never drew: a receiver 10⁻⁸ under its light, a sky dome reached by few light
/// paths) or not (an estimator that misses nearly all of it) is not in the sample. A
/// correct estimate's mean reaches its expected value, so its largest sample does too:
/// this never holds back a pass.
fn out_of_reach(acc: &crate::stats::Accumulator, expected: f64) -> Option<String> {
    let largest = acc.max().abs().max(acc.min().abs());
    (expected != 0.0 && acc.count() > 0 && largest < REACH * expected.abs()).then(|| {
        format!(
            "no sample reached {REACH:e} of the expected value (largest |sample| {largest:.3e} against {expected:.4e}): the estimate's mass would lie in values this budget never drew, or the estimator misses nearly all of it; the sample cannot tell which (a strategy that samples where the contribution is, or a far larger budget, settles it)",
                    )
    })
}

/// The values the t test cannot judge: by the normality rule at the per-value level, or
/// by a heavy tail.
fn unjudged_values(
    est: &Estimate,
    expected: &[f64],
    thresholds: &crate::stats::Thresholds,
) -> Vec<Unjudged> {
    let m = est.values.len().max(1);
    let pooled = if m > 1 {
        pooled_skewness(&est.values).abs()
    } else {
        f64::NAN
    };
    // A spread at rounding level (an exact estimator) has no tail to fit: the fit to
    // rounding noise is meaningless.
    let rounding = |acc: &crate::stats::Accumulator| {
        let sd = acc.std_dev();
        sd.is_nan() || sd <= ROUNDING_TOLERANCE * acc.mean().abs()
    };
    let all_rounding = est.values.iter().all(rounding);
    let heavy: Vec<Option<String>> = est
        .tails
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let exact = if est.tails.len() == est.values.len() {
                rounding(&est.values[i])
            } else {
                all_rounding
            };
            // Nor has a tail whose largest values agree to rounding (a bounded estimator
            // whose top values are one level plus rounding noise).
            let top = t.largest();
            let flat = match (top.first(), top.last()) {
                (Some(&hi), Some(&lo)) => (hi - lo).is_nan() || hi - lo <= 1e-9 * hi.abs(),
                _ => true,
            };
            // And a fitted k̂ ≥ 1 (an infinite mean) contradicts the finite integral every
            // estimator here estimates: such a fit is broken by ties or discrete values,
            // not a diagnosis.
            match t.diagnose() {
                Ok(d) if d.heavy && !exact && !flat => {
                    let shallow = d.fit.heavy() && d.fit.k < 1.0;
                    let deep = d.deep_heavy && d.deep.as_ref().is_some_and(|f| f.k < 1.0);
                    (shallow || deep).then(|| d.to_string())
                }
                _ => None,
            }
        })
        .collect();
    let tail_of = |i: usize| -> Option<&String> {
        if heavy.len() == est.values.len() {
            heavy[i].as_ref()
        } else {
            heavy.first().and_then(|h| h.as_ref())
        }
    };
    let mut out = Vec::new();
    for (i, acc) in est.values.iter().enumerate() {
        let skew = if pooled.is_nan() {
            f64::NAN
        } else {
            pooled.max(acc.skewness().abs())
        };
        // The side of the skewness: the sign of the value's own third moment.
        let m3 = acc.third_standardized();
        let side = if m3 > 0.0 {
            1.0
        } else if m3 < 0.0 {
            -1.0
        } else {
            0.0
        };
        // A spread at rounding level is a constant sample too (the rule tests M2 = 0).
        let rounding_constant =
            acc.nonzero() > 0 && !acc.is_constant() && acc.is_constant_up_to_rounding();
        let judged = if rounding_constant && acc.count() < thresholds.min_constant_samples {
            Judgeable::CannotJudge(CannotJudge::ConstantSample {
                count: acc.count(),
                needed: thresholds.min_constant_samples,
                rare: thresholds.rare_value,
            })
        } else {
            thresholds.judge(acc, skew)
        };
        let unusable = matches!(
            judged,
            Judgeable::CannotJudge(
                CannotJudge::TooFewSamples { .. } | CannotJudge::ConstantSample { .. }
            )
        );
        // Few or no contributions say more than the size of the ones there are.
        let few = matches!(
            judged,
            Judgeable::CannotJudge(
                CannotJudge::TooFewSamples { .. } | CannotJudge::FewContributions { .. }
            )
        );
        // A sample that never reached the expected value is unusable whatever its shape.
        let entry = if let Some(reason) = out_of_reach(acc, expected[i]).filter(|_| !few) {
            Some((reason, None, true, false))
        } else {
            let unjudged = match judged {
                Judgeable::CannotJudge(
                    why @ (CannotJudge::Skewed { .. } | CannotJudge::FewContributions { .. }),
                ) => Some((why.to_string(), Some(side))),
                Judgeable::CannotJudge(why) => Some((why.to_string(), None)),
                _ => tail_of(i).map(|r| (r.clone(), None)),
            };
            // A heavy tail adds its diagnosis; the side of the skewness stays the light one
            // (see [`Unjudged::rejection_stands`]).
            let unjudged = match (unjudged, tail_of(i)) {
                (Some((reason, Some(s))), Some(tail)) => {
                    Some((format!("{reason}; {tail}"), Some(s)))
                }
                (Some((reason, None)), Some(_)) if tail_of(i).is_some_and(|t| t == &reason) => {
                    Some((reason, Some(side)))
                }
                (u, _) => u,
            };
            unjudged.map(|(reason, sign)| (reason, sign, unusable, variance_founded(acc)))
        };
        if let Some((reason, skew_sign, unusable, founded)) = entry {
            // Reasons in words for the first few (a camera may have a million values).
            let reason = if out.len() < REASONS_KEPT {
                reason
            } else {
                String::new()
            };
            out.push(Unjudged {
                index: i,
                reason,
                skew_sign,
                unusable,
                founded,
            });
        }
    }
    out
}

#[cfg(test)]
mod rare_value_tests {
    use super::{variance_founded, within_a_rare_value};
    use crate::stats::Accumulator;

    /// A constant sample is let through only within ε = 1e-3 of its expected value: the
    /// sky's πL against πL(1 − 1e-8) passes, a constant 0.5 % off (the default
    /// sensitivity's bias) does not.
    #[test]
    fn a_rare_second_value_explains_only_up_to_its_probability() {
        let constant = Accumulator::from_slice(&[std::f64::consts::PI; 20_000]);
        assert!(within_a_rare_value(
            &constant,
            std::f64::consts::PI * (1.0 - 1e-8),
            1e-3
        ));
        assert!(!within_a_rare_value(
            &constant,
            std::f64::consts::PI * 1.005,
            1e-3
        ));
        let spread = Accumulator::from_slice(&[1.0, 2.0, 3.0]);
        assert!(
            !within_a_rare_value(&spread, 2.0 + 1e-9, 1e-3),
            "not constant"
        );
    }

    /// Chebyshev's bound is allowed a variance founded on ≥ 100 effective values only:
    /// 20 000 normal-ish values are; one huge value among 20 000 zeros-and-ones is not.
    #[test]
    fn a_variance_resting_on_one_value_is_not_founded() {
        let even: Vec<f64> = (0..20_000).map(|i| (i % 7) as f64).collect();
        assert!(variance_founded(&Accumulator::from_slice(&even)));
        let mut one = vec![1.0; 20_000];
        one[17] = 1e6;
        assert!(!variance_founded(&Accumulator::from_slice(&one)));
    }
}
