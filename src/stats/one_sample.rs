//! One-sample Student t test of a Monte Carlo estimate against a known value.
//!
//! `t = (x̄ − μ₀)/(s/√n)` with `n − 1` degrees of freedom, two-sided `p = 2 S_{n−1}(|t|)`,
//! CI `x̄ ± t_{1−α/2, n−1} s/√n` (Student 1908; any statistics text, e.g. Casella & Berger
//! §8.3, §9.2).

use super::accumulator::Accumulator;
use super::dist::{student_t_isf, two_sided_t_p_value};
use super::error::{check_alpha, percent, sig, write_verdict, StatsError, Verdict};
use serde::Serialize;
use std::fmt;

/// Outcome of [`one_sample_t_test`]. The confidence interval is at level `1 − α`, so it
/// excludes `expected` exactly when `p < α`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OneSampleResult {
    /// Sample mean of the estimator.
    pub estimate: f64,
    /// Standard error of the mean `s/√n`.
    pub std_error: f64,
    /// The known (closed-form) value.
    pub expected: f64,
    /// `t = (estimate − expected)/std_error` (±∞ for a zero-variance mismatch).
    pub statistic: f64,
    /// Degrees of freedom `n − 1`.
    pub dof: f64,
    /// Two-sided p-value.
    pub p_value: f64,
    /// Lower end of the `1 − α` confidence interval.
    pub ci_low: f64,
    /// Upper end of the `1 − α` confidence interval.
    pub ci_high: f64,
    /// Significance level of the verdict.
    pub alpha: f64,
    /// `p ≥ α` and no non-finite samples.
    pub passed: bool,
    /// Finite samples used.
    pub count: u64,
    /// Non-finite samples seen (any makes the test fail).
    pub non_finite: u64,
}

/// Two-sided t interval `x̄ ± t_{(1+level)/2, n−1} s/√n` for the mean at `level ∈ (0, 1)`.
pub fn confidence_interval(acc: &Accumulator, level: f64) -> Result<(f64, f64), StatsError> {
    if !(level > 0.0 && level < 1.0) {
        return Err(StatsError::Level(level));
    }
    if acc.count() < 2 {
        return Err(StatsError::TooFewSamples {
            needed: 2,
            got: acc.count(),
        });
    }
    let half = student_t_isf(0.5 * (1.0 - level), (acc.count() - 1) as f64)? * acc.std_error();
    Ok((acc.mean() - half, acc.mean() + half))
}

/// The relative difference below which an estimate and its expected value are taken as
/// equal to floating-point rounding, whatever the standard error says. An estimator that
/// is exact up to rounding (next-event estimation of a collimated beam inside its
/// footprint; MIS in a sphere that emits everywhere) has a "standard error" made of
/// rounding noise, and each sample's rounding (tens of operations, each ≤ 2⁻⁵³) repeats in
/// every sample, so the mean of millions of them carries a systematic relative error that
/// the t test would "detect" (seen: 6e-14 on a depth-resolved furnace term whose standard
/// error was 2e-15). Summation over N samples can add up to ~N·2⁻⁵³ (5e-10 at N = 5e6 in
/// the worst case, ~√N·2⁻⁵³ typically). 1e-10 covers what the gates meet and is 10⁷·⁷
/// below the smallest bias a gate is planned to catch (5e-3).
pub const ROUNDING_TOLERANCE: f64 = 1e-10;

/// Whether `a` and `b` agree to [`ROUNDING_TOLERANCE`].
pub fn equal_to_rounding(a: f64, b: f64) -> bool {
    (a - b).abs() <= ROUNDING_TOLERANCE * a.abs().max(b.abs())
}

/// Tests `H₀: E[X] = expected` at level `alpha`. An estimate equal to `expected` up to
/// [`ROUNDING_TOLERANCE`] passes (p = 1); otherwise a zero-variance estimator fails
/// (p = 0) and any other gets the t test. Needs ≥ 2 finite samples.
pub fn one_sample_t_test(
    acc: &Accumulator,
    expected: f64,
    alpha: f64,
) -> Result<OneSampleResult, StatsError> {
    check_alpha(alpha)?;
    if !expected.is_finite() {
        return Err(StatsError::NotFinite {
            what: "expected value",
            value: expected,
        });
    }
    let n = acc.count();
    if n < 2 {
        return Err(StatsError::TooFewSamples { needed: 2, got: n });
    }
    let dof = (n - 1) as f64;
    let estimate = acc.mean();
    let se = acc.std_error();
    let diff = estimate - expected;
    let (statistic, p_value, half) = if equal_to_rounding(estimate, expected) {
        (0.0, 1.0, 0.0)
    } else if se == 0.0 {
        (diff.signum() * f64::INFINITY, 0.0, 0.0)
    } else {
        let t = diff / se;
        (
            t,
            two_sided_t_p_value(t, dof)?,
            student_t_isf(0.5 * alpha, dof)? * se,
        )
    };
    Ok(OneSampleResult {
        estimate,
        std_error: se,
        expected,
        statistic,
        dof,
        p_value,
        ci_low: estimate - half,
        ci_high: estimate + half,
        alpha,
        passed: p_value >= alpha && acc.non_finite() == 0,
        count: n,
        non_finite: acc.non_finite(),
    })
}

impl fmt::Display for OneSampleResult {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "estimate {} ± {} ({} CI [{}, {}]; standard error {}, n = {}) vs expected {}: ",
            sig(self.estimate, 6),
            sig(0.5 * (self.ci_high - self.ci_low), 2),
            percent(1.0 - self.alpha),
            sig(self.ci_low, 6),
            sig(self.ci_high, 6),
            sig(self.std_error, 2),
            self.count,
            sig(self.expected, 6),
        )?;
        if self.std_error == 0.0 {
            write!(f, "zero-variance estimator, ")?;
            if self.statistic == 0.0 {
                write!(f, "equal to rounding")?;
            } else {
                write!(f, "differs by {}", sig(self.estimate - self.expected, 3))?;
            }
        } else if self.statistic == 0.0 && self.estimate != self.expected {
            write!(f, "equal to rounding")?;
        } else {
            write!(f, "differs by {:.2} standard errors", self.statistic.abs())?;
        }
        write_verdict(
            f,
            Verdict {
                p_value: self.p_value,
                alpha: self.alpha,
                non_finite: self.non_finite,
                passed: self.passed,
                pass: "PASS",
                fail: "FAIL (estimator biased, or expected value wrong)",
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn uniform_samples(n: usize, seed: u64) -> Accumulator {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        (0..n).map(|_| rng.random::<f64>()).collect()
    }

    #[test]
    fn unbiased_estimate_passes_and_biased_fails() {
        let acc = uniform_samples(100_000, 1);
        let ok = one_sample_t_test(&acc, 0.5, 1e-4).unwrap();
        assert!(ok.passed, "{ok}");
        assert!(ok.ci_low < 0.5 && 0.5 < ok.ci_high);
        assert!(ok.to_string().ends_with("PASS"), "{ok}");
        // Sibling: a 1% bias is ~5 standard errors at n = 1e5.
        let bad = one_sample_t_test(&acc, 0.505, 1e-4).unwrap();
        assert!(!bad.passed && bad.p_value < 1e-8, "{bad}");
        assert!(bad.to_string().contains("FAIL"), "{bad}");
        assert!(!(bad.ci_low < 0.505 && 0.505 < bad.ci_high));
    }

    #[test]
    fn hand_computed_statistic() {
        // x = 1..=5: mean 3, s² = 2.5, se = √0.5; vs 2: t = √2, dof 4.
        let acc = Accumulator::from_slice(&[1.0, 2.0, 3.0, 4.0, 5.0]);
        let r = one_sample_t_test(&acc, 2.0, 0.05).unwrap();
        assert!((r.statistic - 2f64.sqrt()).abs() < 1e-14);
        assert_eq!(r.dof, 4.0);
        // scipy.stats.ttest_1samp([1,2,3,4,5], 2).pvalue
        assert!(
            (r.p_value - 0.230_199_641_080_498_9).abs() < 1e-12,
            "{}",
            r.p_value
        );
        let (lo, hi) = confidence_interval(&acc, 0.95).unwrap();
        assert!((lo - r.ci_low).abs() < 1e-14 && (hi - r.ci_high).abs() < 1e-14);
    }

    #[test]
    fn zero_variance() {
        let acc = Accumulator::from_slice(&[0.25; 10]);
        let same = one_sample_t_test(&acc, 0.25, 1e-4).unwrap();
        assert!(
            same.passed && same.p_value == 1.0 && same.statistic == 0.0,
            "{same}"
        );
        let diff = one_sample_t_test(&acc, 0.25 + 1e-9, 1e-4).unwrap();
        assert!(!diff.passed && diff.p_value == 0.0 && diff.statistic == f64::NEG_INFINITY);
        assert!(diff.to_string().contains("zero-variance"), "{diff}");
    }

    #[test]
    fn rounding_level_differences_pass_and_larger_ones_do_not() {
        // A correct estimator whose spread is rounding noise: mean off by ~3e-14 relative
        // and a standard error 10× smaller, which the t test alone would reject.
        let xs: Vec<f64> = (0..1000)
            .map(|i| 0.6 * (1.0 + 3e-14 + 3e-14 * ((i % 7) as f64 - 3.0) / 3.0))
            .collect();
        let acc = Accumulator::from_slice(&xs);
        let t = one_sample_t_test(&acc, 0.6, 1e-4).unwrap();
        assert!(t.passed && t.p_value == 1.0, "{t}");
        // The same spread around a mean off by 1e-8 relative is a real difference.
        let off: Vec<f64> = xs.iter().map(|x| x * (1.0 + 1e-8)).collect();
        let t = one_sample_t_test(&Accumulator::from_slice(&off), 0.6, 1e-4).unwrap();
        assert!(!t.passed, "{t}");
    }

    #[test]
    fn non_finite_samples_fail() {
        let mut acc = uniform_samples(1000, 2);
        let clean = one_sample_t_test(&acc, 0.5, 1e-4).unwrap();
        assert!(clean.passed);
        acc.push(f64::NAN);
        let r = one_sample_t_test(&acc, 0.5, 1e-4).unwrap();
        assert!(!r.passed && r.non_finite == 1, "{r}");
        assert!(r.to_string().contains("non-finite"));
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let acc = uniform_samples(10, 3);
        assert!(matches!(
            one_sample_t_test(&acc, 0.5, f64::NAN),
            Err(StatsError::Alpha(a)) if a.is_nan()
        ));
        assert!(one_sample_t_test(&acc, 0.5, 0.0).is_err());
        assert!(one_sample_t_test(&acc, f64::INFINITY, 0.01).is_err());
        let one = Accumulator::from_slice(&[1.0]);
        assert_eq!(
            one_sample_t_test(&one, 1.0, 0.01),
            Err(StatsError::TooFewSamples { needed: 2, got: 1 })
        );
        assert!(confidence_interval(&acc, 1.0).is_err());
    }
}
