//! Welch's two-sample t test for comparing two estimators of the same quantity.
//!
//! `t = (x̄ₐ − x̄_b)/√(sₐ²/nₐ + s_b²/n_b)` with the Welch–Satterthwaite degrees of freedom
//! `ν = (sₐ²/nₐ + s_b²/n_b)² / ((sₐ²/nₐ)²/(nₐ−1) + (s_b²/n_b)²/(n_b−1))`, not rounded
//! (Welch 1947, Biometrika 34; Satterthwaite 1946).

use super::accumulator::Accumulator;
use super::dist::{student_t_isf, two_sided_t_p_value};
use super::error::{check_alpha, percent, sig, write_verdict, StatsError, Verdict};
use super::one_sample::equal_to_rounding;
use serde::Serialize;
use std::fmt;

/// Outcome of [`welch_t_test`]. The CI is for `mean_a − mean_b` at level `1 − α`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WelchResult {
    /// Mean of the first estimator.
    pub mean_a: f64,
    /// Mean of the second estimator.
    pub mean_b: f64,
    /// `mean_a − mean_b`.
    pub difference: f64,
    /// Standard error of the difference.
    pub std_error: f64,
    /// `t = difference / std_error` (±∞ for a zero-variance mismatch).
    pub statistic: f64,
    /// Welch–Satterthwaite degrees of freedom (`nₐ + n_b − 2` when both variances are 0).
    pub dof: f64,
    /// Two-sided p-value.
    pub p_value: f64,
    /// Lower end of the CI of the difference.
    pub ci_low: f64,
    /// Upper end of the CI of the difference.
    pub ci_high: f64,
    /// Significance level of the verdict.
    pub alpha: f64,
    /// `p ≥ α` and no non-finite samples on either side.
    pub passed: bool,
    /// Finite samples of the first estimator.
    pub n_a: u64,
    /// Finite samples of the second estimator.
    pub n_b: u64,
    /// Non-finite samples seen on both sides together.
    pub non_finite: u64,
}

/// Welch–Satterthwaite degrees of freedom from the per-side `s²/n` terms.
pub fn welch_satterthwaite_dof(va_n: f64, na: f64, vb_n: f64, nb: f64) -> f64 {
    let sum = va_n + vb_n;
    sum * sum / (va_n * va_n / (na - 1.0) + vb_n * vb_n / (nb - 1.0))
}

/// Tests `H₀: E[A] = E[B]` at level `alpha`. Zero variance on both sides: equal means
/// pass (p = 1), different ones fail (p = 0). Needs ≥ 2 finite samples on each side.
pub fn welch_t_test(
    a: &Accumulator,
    b: &Accumulator,
    alpha: f64,
) -> Result<WelchResult, StatsError> {
    check_alpha(alpha)?;
    for acc in [a, b] {
        if acc.count() < 2 {
            return Err(StatsError::TooFewSamples {
                needed: 2,
                got: acc.count(),
            });
        }
    }
    let (na, nb) = (a.count() as f64, b.count() as f64);
    // In units of the larger standard error, so that squares of values near the ends of
    // f64's range stay finite (the degrees of freedom are scale free).
    let unit = a.std_error().max(b.std_error());
    let unit = if unit > 0.0 { unit } else { 1.0 };
    let (va_n, vb_n) = (
        (a.std_error() / unit).powi(2),
        (b.std_error() / unit).powi(2),
    );
    let se = (va_n + vb_n).sqrt() * unit;
    let difference = a.mean() - b.mean();
    let equal = equal_to_rounding(a.mean(), b.mean());
    let (statistic, dof, p_value, half) = if equal || se == 0.0 {
        let dof = if se == 0.0 {
            na + nb - 2.0
        } else {
            welch_satterthwaite_dof(va_n, na, vb_n, nb)
        };
        let (t, p) = if equal {
            (0.0, 1.0)
        } else {
            (difference.signum() * f64::INFINITY, 0.0)
        };
        (t, dof, p, 0.0)
    } else {
        let t = difference / se;
        let dof = welch_satterthwaite_dof(va_n, na, vb_n, nb);
        (
            t,
            dof,
            two_sided_t_p_value(t, dof)?,
            student_t_isf(0.5 * alpha, dof)? * se,
        )
    };
    let non_finite = a.non_finite() + b.non_finite();
    Ok(WelchResult {
        mean_a: a.mean(),
        mean_b: b.mean(),
        difference,
        std_error: se,
        statistic,
        dof,
        p_value,
        ci_low: difference - half,
        ci_high: difference + half,
        alpha,
        passed: p_value >= alpha && non_finite == 0,
        n_a: a.count(),
        n_b: b.count(),
        non_finite,
    })
}

impl fmt::Display for WelchResult {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "A = {} (n = {}) vs B = {} (n = {}): difference {} ± {} ({} CI [{}, {}]), ",
            sig(self.mean_a, 6),
            self.n_a,
            sig(self.mean_b, 6),
            self.n_b,
            sig(self.difference, 3),
            sig(self.std_error, 2),
            percent(1.0 - self.alpha),
            sig(self.ci_low, 3),
            sig(self.ci_high, 3),
        )?;
        if self.std_error == 0.0 {
            write!(f, "both zero-variance")?;
        } else {
            write!(
                f,
                "{:.2} standard errors (Welch dof {})",
                self.statistic.abs(),
                sig(self.dof, 4)
            )?;
        }
        write_verdict(
            f,
            Verdict {
                p_value: self.p_value,
                alpha: self.alpha,
                non_finite: self.non_finite,
                passed: self.passed,
                pass: "PASS (estimators agree)",
                fail: "FAIL (the estimators converge to different values)",
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn same_mean_passes_different_fails() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        // Two estimators of 1/2 with different variances: U and (U + U')/2.
        let a: Accumulator = (0..50_000).map(|_| rng.random::<f64>()).collect();
        let b: Accumulator = (0..20_000)
            .map(|_| 0.5 * (rng.random::<f64>() + rng.random::<f64>()))
            .collect();
        let r = welch_t_test(&a, &b, 1e-4).unwrap();
        assert!(r.passed, "{r}");
        assert!(r.dof.fract() != 0.0, "dof is not rounded");
        // Sibling: scale B by 1.04 (~10 standard errors).
        let c: Accumulator = (0..20_000)
            .map(|_| 0.52 * (rng.random::<f64>() + rng.random::<f64>()))
            .collect();
        let bad = welch_t_test(&a, &c, 1e-4).unwrap();
        assert!(!bad.passed, "{bad}");
        assert!(bad.to_string().contains("FAIL"));
    }

    #[test]
    fn hand_computed_dof() {
        // a = [1, 2, 3, 4]: s² = 5/3, n = 4; b = [2, 4, 6]: s² = 4, n = 3.
        let a = Accumulator::from_slice(&[1.0, 2.0, 3.0, 4.0]);
        let b = Accumulator::from_slice(&[2.0, 4.0, 6.0]);
        let r = welch_t_test(&a, &b, 0.05).unwrap();
        let (va, vb) = (5.0 / 12.0, 4.0 / 3.0);
        let dof = (va + vb) * (va + vb) / (va * va / 3.0 + vb * vb / 2.0);
        assert!((r.dof - dof).abs() < 1e-14 * dof);
        assert!((r.statistic - (-1.5 / (va + vb).sqrt())).abs() < 1e-14);
    }

    #[test]
    fn zero_variance_both_sides() {
        let a = Accumulator::from_slice(&[2.0; 5]);
        let same = welch_t_test(&a, &Accumulator::from_slice(&[2.0; 3]), 0.01).unwrap();
        assert!(same.passed && same.p_value == 1.0, "{same}");
        let diff = welch_t_test(&a, &Accumulator::from_slice(&[2.5; 3]), 0.01).unwrap();
        assert!(
            !diff.passed && diff.p_value == 0.0 && diff.statistic.is_infinite(),
            "{diff}"
        );
    }

    #[test]
    fn rounding_level_differences_pass_and_larger_ones_do_not() {
        let a = Accumulator::from_slice(&[0.6, 0.6 * (1.0 + 2e-16), 0.6 * (1.0 - 2e-16)]);
        let b = Accumulator::from_slice(&[0.6 * (1.0 + 4e-14); 3]);
        let r = welch_t_test(&a, &b, 1e-4).unwrap();
        assert!(r.passed && r.p_value == 1.0, "{r}");
        let c = Accumulator::from_slice(&[0.6 * (1.0 + 1e-8); 3]);
        assert!(!welch_t_test(&a, &c, 1e-4).unwrap().passed);
    }

    #[test]
    fn one_side_zero_variance_uses_the_other_dof() {
        let a = Accumulator::from_slice(&[1.0; 4]);
        let b = Accumulator::from_slice(&[0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        let r = welch_t_test(&a, &b, 0.01).unwrap();
        assert!((r.dof - 5.0).abs() < 1e-12);
    }

    #[test]
    fn bad_input() {
        let a = Accumulator::from_slice(&[1.0, 2.0]);
        let one = Accumulator::from_slice(&[1.0]);
        assert!(welch_t_test(&a, &one, 0.01).is_err());
        assert!(welch_t_test(&one, &a, 0.01).is_err());
        assert!(welch_t_test(&a, &a, f64::NAN).is_err());
        assert!(welch_t_test(&a, &a, 2.0).is_err());
    }
}
