//! Family-wise error control across a suite of tests.
//!
//! Holm (1979, Scand. J. Statist. 6) step-down: with `p₍₁₎ ≤ … ≤ p₍ₘ₎`, adjusted
//! `p̃₍ᵢ₎ = maxⱼ≤ᵢ min(1, (m − j + 1) p₍ⱼ₎)`, reject where `p̃ ≤ α`. Šidák (1967, JASA 62)
//! per-test level `1 − (1 − α)^{1/m}`, computed as `−expm1(ln1p(−α)/m)`.
//!
//! Over a whole run: each job's family (e.g. a camera's pixels) contributes its family
//! p-value `min(1, m·p₍₁₎)` ([`family_p_value`]: the smallest Holm-adjusted p, a valid
//! p-value for "no hypothesis of the family is false"), and the run corrects those
//! ([`correct`]): Holm (any dependence), Holm–Šidák (step-down Šidák, `p̃₍ᵢ₎ = maxⱼ≤ᵢ
//! 1 − (1 − p₍ⱼ₎)^{m−j+1}`; Holland & Copenhaver 1987, Biometrics 43; valid for
//! independent or positively dependent tests), or none (each job at α; the run's rate is
//! then [`family_wise_rate`] `1 − (1 − α)^m` for independent jobs: 1.4 % for 144 jobs at
//! 1e-4).

use super::error::{check_alpha, StatsError};
use serde::{Deserialize, Serialize};

/// Outcome of [`holm_bonferroni`], in the order of the input p-values.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HolmResult {
    /// Holm-adjusted p-values (compare each with the family-wise α).
    pub adjusted: Vec<f64>,
    /// Whether each hypothesis is rejected at family-wise level α.
    pub rejected: Vec<bool>,
    /// The family-wise level used.
    pub alpha: f64,
}

impl HolmResult {
    /// Indices of the rejected hypotheses.
    pub fn rejected_indices(&self) -> Vec<usize> {
        (0..self.rejected.len())
            .filter(|&i| self.rejected[i])
            .collect()
    }
}

fn check_p_values(p_values: &[f64]) -> Result<(), StatsError> {
    if p_values.is_empty() {
        return Err(StatsError::TooFewSamples { needed: 1, got: 0 });
    }
    match p_values.iter().position(|p| !(0.0..=1.0).contains(p)) {
        Some(index) => Err(StatsError::PValue {
            index,
            value: p_values[index],
        }),
        None => Ok(()),
    }
}

/// Holm–Bonferroni step-down procedure at family-wise level `alpha`.
pub fn holm_bonferroni(p_values: &[f64], alpha: f64) -> Result<HolmResult, StatsError> {
    check_alpha(alpha)?;
    check_p_values(p_values)?;
    let m = p_values.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| p_values[a].total_cmp(&p_values[b]));
    let mut adjusted = vec![0.0; m];
    let mut running = 0.0f64;
    for (rank, &i) in order.iter().enumerate() {
        running = running.max(((m - rank) as f64 * p_values[i]).min(1.0));
        adjusted[i] = running;
    }
    let rejected = adjusted.iter().map(|&p| p <= alpha).collect();
    Ok(HolmResult {
        adjusted,
        rejected,
        alpha,
    })
}

/// Šidák per-test level `1 − (1 − α)^{1/m}` giving family-wise level `alpha` over `m`
/// independent tests.
pub fn sidak_alpha(alpha: f64, m: usize) -> Result<f64, StatsError> {
    check_alpha(alpha)?;
    if m == 0 {
        return Err(StatsError::TooFewSamples { needed: 1, got: 0 });
    }
    Ok(-((-alpha).ln_1p() / m as f64).exp_m1())
}

/// Šidák-adjusted p-value `1 − (1 − p)^m` (compare with the family-wise α).
pub fn sidak_adjusted_p(p: f64, m: usize) -> Result<f64, StatsError> {
    check_p_values(&[p])?;
    if m == 0 {
        return Err(StatsError::TooFewSamples { needed: 1, got: 0 });
    }
    Ok(-(m as f64 * (-p).ln_1p()).exp_m1())
}

/// The smallest Holm-adjusted p-value of a family, `min(1, m·minᵢ pᵢ)`: the family's
/// p-value for the hypothesis that none of its nulls is false (Bonferroni).
pub fn family_p_value(p_values: &[f64]) -> Result<f64, StatsError> {
    check_p_values(p_values)?;
    let min = p_values.iter().copied().fold(1.0f64, f64::min);
    Ok((p_values.len() as f64 * min).min(1.0))
}

/// The family-wise false-alarm rate `1 − (1 − α)^m` of `m` independent tests each at level
/// `alpha` (`−expm1(m·ln1p(−α))`).
pub fn family_wise_rate(alpha: f64, m: usize) -> Result<f64, StatsError> {
    check_alpha(alpha)?;
    sidak_adjusted_p(alpha, m)
}

/// A correction for multiple tests over a run's jobs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Correction {
    /// Holm (1979) step-down Bonferroni: valid under any dependence.
    Holm,
    /// Holm–Šidák step-down: a little more power; independent or positively dependent
    /// tests.
    HolmSidak,
    /// No correction: each test at α (the run's rate is [`family_wise_rate`]).
    None,
}

impl Correction {
    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Correction::Holm => "Holm",
            Correction::HolmSidak => "Holm–Šidák",
            Correction::None => "none",
        }
    }

    /// Adjusted p-values, in the order of the input (compare each with the family-wise α).
    pub fn adjust(self, p_values: &[f64]) -> Result<Vec<f64>, StatsError> {
        check_p_values(p_values)?;
        let m = p_values.len();
        match self {
            Correction::None => Ok(p_values.to_vec()),
            Correction::Holm => Ok(holm_bonferroni(p_values, 0.5)?.adjusted),
            Correction::HolmSidak => {
                let mut order: Vec<usize> = (0..m).collect();
                order.sort_by(|&a, &b| p_values[a].total_cmp(&p_values[b]));
                let mut adjusted = vec![0.0; m];
                let mut running = 0.0f64;
                for (rank, &i) in order.iter().enumerate() {
                    let q = -((m - rank) as f64 * (-p_values[i]).ln_1p()).exp_m1();
                    running = running.max(q.min(1.0));
                    adjusted[i] = running;
                }
                Ok(adjusted)
            }
        }
    }
}

/// Outcome of [`correct`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Corrected {
    /// The correction used.
    pub correction: Correction,
    /// The level: family-wise for Holm and Holm–Šidák, per test for none.
    pub alpha: f64,
    /// Adjusted p-values, in input order.
    pub adjusted: Vec<f64>,
    /// `adjusted ≤ alpha`.
    pub rejected: Vec<bool>,
    /// The run's family-wise false-alarm rate: `alpha` under a correction,
    /// `1 − (1 − α)^m` (independent tests) without.
    pub family_wise: f64,
}

/// Applies `correction` to a run's (job) p-values at level `alpha`.
pub fn correct(
    p_values: &[f64],
    alpha: f64,
    correction: Correction,
) -> Result<Corrected, StatsError> {
    check_alpha(alpha)?;
    let adjusted = correction.adjust(p_values)?;
    let rejected = adjusted.iter().map(|&p| p <= alpha).collect();
    let family_wise = match correction {
        Correction::None => family_wise_rate(alpha, p_values.len())?,
        _ => alpha,
    };
    Ok(Corrected {
        correction,
        alpha,
        adjusted,
        rejected,
        family_wise,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holm_textbook_example() {
        // m = 4, α = 0.05: sorted p 0.01, 0.02, 0.03, 0.5 → adjusted 0.04, 0.06, 0.06, 0.5.
        let r = holm_bonferroni(&[0.03, 0.5, 0.01, 0.02], 0.05).unwrap();
        let want = [0.06, 0.5, 0.04, 0.06];
        for (a, w) in r.adjusted.iter().zip(want) {
            assert!((a - w).abs() < 1e-15, "{:?}", r.adjusted);
        }
        assert_eq!(r.rejected_indices(), vec![2]);
        // Sibling: plain per-test α = 0.05 would have rejected three of them.
        assert_eq!(
            [0.03, 0.5, 0.01, 0.02]
                .iter()
                .filter(|&&p| p <= 0.05)
                .count(),
            3
        );
    }

    #[test]
    fn holm_caps_at_one_and_rejects_none_for_large_p() {
        let r = holm_bonferroni(&[0.9, 0.8], 0.05).unwrap();
        assert_eq!(r.adjusted, vec![1.0, 1.0]);
        assert!(r.rejected.iter().all(|&x| !x));
    }

    #[test]
    fn sidak_is_accurate_for_tiny_alpha_and_large_m() {
        // 1 − (1 − α)^(1/m) ≈ α/m + (m−1)α²/(2m²): the naive form loses ~all digits here.
        let (alpha, m) = (1e-12, 1000);
        let a = sidak_alpha(alpha, m).unwrap();
        let approx = alpha / m as f64 + (m - 1) as f64 * alpha * alpha / (2.0 * (m * m) as f64);
        assert!(((a - approx) / approx).abs() < 1e-15);
        let naive = 1.0 - (1.0 - alpha).powf(1.0 / m as f64);
        assert!(((naive - approx) / approx).abs() > 1e-6, "naive {naive}");
        // Round trip: adjusting the per-test level gives back α.
        assert!((sidak_adjusted_p(a, m).unwrap() - alpha).abs() < 1e-26);
        assert!((sidak_alpha(0.05, 1).unwrap() - 0.05).abs() < 1e-17);
    }

    #[test]
    fn bad_input() {
        assert!(holm_bonferroni(&[], 0.05).is_err());
        assert_eq!(
            holm_bonferroni(&[0.1, f64::NAN], 0.05)
                .unwrap_err()
                .to_string(),
            "p-value NaN at index 1 is not in [0, 1]"
        );
        assert!(holm_bonferroni(&[1.5], 0.05).is_err());
        assert!(holm_bonferroni(&[0.5], f64::NAN).is_err());
        assert!(sidak_alpha(0.05, 0).is_err());
        assert!(sidak_alpha(-0.1, 3).is_err());
        assert!(sidak_adjusted_p(2.0, 3).is_err());
    }

    #[test]
    fn family_p_value_and_rate() {
        assert_eq!(family_p_value(&[0.3, 0.001, 0.5]).unwrap(), 0.003);
        assert_eq!(family_p_value(&[0.6, 0.9]).unwrap(), 1.0);
        assert!(family_p_value(&[]).is_err());
        // 144 jobs at 1e-4: 1 − (1 − 1e-4)^144 = 0.014296... (the 1.4 %).
        let r = family_wise_rate(1e-4, 144).unwrap();
        assert!((r - 0.014_297_525_630_911_365).abs() < 1e-16, "{r}");
    }

    #[test]
    fn holm_sidak_by_hand() {
        // Sorted p 0.01, 0.02, 0.03, 0.5 with m = 4: 1 − 0.99⁴, 1 − 0.98³, 1 − 0.97², 0.5
        // → 0.03940399, 0.058808, 0.0591 (running max), 0.5.
        let adj = Correction::HolmSidak
            .adjust(&[0.03, 0.5, 0.01, 0.02])
            .unwrap();
        let want = [0.0591, 0.5, 0.039_403_99, 0.058_808];
        for (a, w) in adj.iter().zip(want) {
            assert!((a - w).abs() < 1e-15, "{adj:?}");
        }
        // Never more conservative than Holm.
        let holm = Correction::Holm.adjust(&[0.03, 0.5, 0.01, 0.02]).unwrap();
        assert!(adj.iter().zip(&holm).all(|(s, h)| s <= h));
        let c = correct(&[0.03, 0.5, 0.01, 0.02], 0.05, Correction::None).unwrap();
        assert_eq!(c.rejected, vec![true, false, true, true]);
        assert!((c.family_wise - (1.0 - 0.95f64.powi(4))).abs() < 1e-15);
        assert_eq!(Correction::HolmSidak.name(), "Holm–Šidák");
        assert_eq!(
            serde_json::to_string(&Correction::HolmSidak).unwrap(),
            "\"holm_sidak\""
        );
        assert!(correct(&[0.1], 0.0, Correction::Holm).is_err());
    }

    /// A run of 144 jobs, job j a family of 1 + j % 16 independent null p-values, judged at
    /// α = 0.05 (so the rate is measurable): each job's family p-value, then the run's
    /// correction. 2000 runs: the corrected run fails at ≤ α (binomial interval), the
    /// uncorrected one at ≈ 1 − 0.95¹⁴⁴.
    #[test]
    fn suite_family_wise_rate_holds() {
        use rand::{RngExt, SeedableRng};
        let (runs, alpha) = (2000u64, 0.05);
        let mut rng = rand_pcg::Pcg64::seed_from_u64(144);
        let mut fails = [0u64; 3];
        for _ in 0..runs {
            let jobs: Vec<f64> = (0..144)
                .map(|j| {
                    let ps: Vec<f64> = (0..1 + j % 16).map(|_| rng.random::<f64>()).collect();
                    family_p_value(&ps).unwrap()
                })
                .collect();
            for (f, c) in
                fails
                    .iter_mut()
                    .zip([Correction::Holm, Correction::HolmSidak, Correction::None])
            {
                *f += u64::from(
                    correct(&jobs, alpha, c)
                        .unwrap()
                        .rejected
                        .iter()
                        .any(|&r| r),
                );
            }
        }
        println!("runs failed of {runs} (Holm, Holm–Šidák, none): {fails:?}");
        for f in &fails[..2] {
            // Consistent with a rate ≤ α: the interval's lower end is below α.
            let (lo, _) = super::super::binomial::clopper_pearson(*f, runs, 0.95).unwrap();
            assert!(lo <= alpha, "{fails:?}");
        }
        assert!(fails[0] <= fails[1], "{fails:?}");
        // Sibling: no run-level correction fails nearly every correct run.
        assert!(fails[2] as f64 > 0.99 * runs as f64, "{fails:?}");
    }
}
