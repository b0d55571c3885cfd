//! Johnson's (1978) skewness-corrected t test.
//!
//! Johnson, "Modified t tests and confidence intervals for asymmetrical populations", JASA
//! 73: `t₁ = [(x̄ − μ₀) + μ̂₃/(6 s² n) + μ̂₃ (x̄ − μ₀)²/(3 s⁴)] / (s/√n)`, `μ̂₃ = M3/n`,
//! referred to Student's t with `n − 1` degrees of freedom. It removes the `O(n^{−1/2})`
//! skewness term of the t statistic's Edgeworth expansion (Hall 1987), which is what
//! makes the plain t test's two tails unequal for skewed data. It does not help when the
//! sample has missed the rare values that make the skewness (then `μ̂₃` is small too), and
//! `t₁` is not monotone in `x̄` far from `μ₀` (Hall 1992, JRSS B 54): use it beside
//! [`super::normality::NormalityRule`], not instead.

use super::accumulator::Accumulator;
use super::dist::two_sided_t_p_value;
use super::error::{check_alpha, StatsError};
use serde::Serialize;

/// Outcome of [`johnson_t_test`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JohnsonT {
    /// `t₁`.
    pub statistic: f64,
    /// The plain `t = (x̄ − μ₀)/(s/√n)`, for comparison.
    pub plain: f64,
    /// `n − 1`.
    pub dof: f64,
    /// Two-sided p-value of `t₁`.
    pub p_value: f64,
    /// `p ≥ α`.
    pub passed: bool,
}

/// Johnson's test of `H₀: E[X] = expected` at two-sided level `alpha`; needs `n ≥ 3` and a
/// positive sample variance.
pub fn johnson_t_test(
    acc: &Accumulator,
    expected: f64,
    alpha: f64,
) -> Result<JohnsonT, StatsError> {
    check_alpha(alpha)?;
    if !expected.is_finite() {
        return Err(StatsError::NotFinite {
            what: "expected value",
            value: expected,
        });
    }
    let n = acc.count();
    if n < 3 {
        return Err(StatsError::TooFewSamples { needed: 3, got: n });
    }
    if acc.is_constant() {
        return Err(StatsError::Degenerate("zero sample variance"));
    }
    // In units of s (so values near the ends of f64's range neither overflow nor
    // underflow): with d̃ = d/s and γ = μ̂₃/s³, t₁ = √n d̃ + γ/(6√n) + √n γ d̃²/3.
    let nf = n as f64;
    let root_n = nf.sqrt();
    let d = (acc.mean() - expected) / acc.std_dev();
    let gamma = acc.third_standardized();
    let plain = root_n * d;
    let statistic = plain + gamma / (6.0 * root_n) + root_n * gamma * d * d / 3.0;
    let dof = nf - 1.0;
    let p_value = two_sided_t_p_value(statistic, dof)?;
    Ok(JohnsonT {
        statistic,
        plain,
        dof,
        p_value,
        passed: p_value >= alpha,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::dist::student_t_isf;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn hand_computed() {
        // x = 1, 2, 3, 4, 10 vs 3: x̄ = 4, s² = 12.5, μ̂₃ = 180/5 = 36, d = 1,
        // t₁ = (1 + 36/(6·12.5·5) + 36/(3·156.25)) / √2.5 = (1 + 0.096 + 0.0768)/1.5811388.
        let acc = Accumulator::from_slice(&[1.0, 2.0, 3.0, 4.0, 10.0]);
        let j = johnson_t_test(&acc, 3.0, 0.05).unwrap();
        assert!(
            (j.statistic - 1.1728 / 2.5f64.sqrt()).abs() < 1e-14,
            "{}",
            j.statistic
        );
        assert!((j.plain - 1.0 / 2.5f64.sqrt()).abs() < 1e-14);
        assert!(johnson_t_test(&Accumulator::from_slice(&[1.0, 2.0]), 1.0, 0.05).is_err());
        assert!(johnson_t_test(&Accumulator::from_slice(&[1.0; 4]), 1.0, 0.05).is_err());
    }

    /// Exponential samples, n = 20, 20 000 seeds, one-sided 2.5 % tails: the plain t test's
    /// lower tail is far heavier than 2.5 % and its upper far lighter; Johnson's are closer.
    #[test]
    fn evens_the_tails_on_skewed_data() {
        let (n, seeds) = (20, 20_000u64);
        let crit = student_t_isf(0.025, (n - 1) as f64).unwrap();
        let mut rng = rand_pcg::Pcg64::seed_from_u64(1978);
        let (mut plain, mut johnson) = ([0u32; 2], [0u32; 2]);
        for _ in 0..seeds {
            let acc: Accumulator = (0..n).map(|_| -(1.0 - rng.random::<f64>()).ln()).collect();
            let j = johnson_t_test(&acc, 1.0, 0.05).unwrap();
            plain[0] += u32::from(j.plain < -crit);
            plain[1] += u32::from(j.plain > crit);
            johnson[0] += u32::from(j.statistic < -crit);
            johnson[1] += u32::from(j.statistic > crit);
        }
        println!("n = 20 exponential, {seeds} seeds, tails below/above (nominal 500 each): plain {plain:?}, Johnson {johnson:?}");
        let off = |t: [u32; 2]| (t[0] as f64 - 500.0).abs() + (t[1] as f64 - 500.0).abs();
        // Sibling: the plain t test's tails are measurably unequal (binomial s.d. ≈ 22).
        assert!(plain[0] > plain[1] + 300, "{plain:?}");
        assert!(off(johnson) < 0.6 * off(plain), "{plain:?} {johnson:?}");
    }
}
