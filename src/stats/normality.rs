//! Whether the t test may judge a mean: enough samples for its skewness, enough non-zero
//! contributions, and a zero variance that is evidence rather than luck.
//!
//! * **Skewness** (a Cochran-type rule at any level). The studentized mean's one-sided
//!   tail has the Edgeworth expansion `P(T ≤ −z) = Φ(−z) + γ₁(2z² + 1)φ(z)/(6√n) + O(1/n)`
//!   (Hall 1987, Ann. Probab. 15, "Edgeworth expansion for Student's t statistic under
//!   minimal moment conditions"; the expansion behind Johnson 1978, JASA 73). Asking the
//!   heavier tail's first-order relative error to stay below `r` gives
//!   `n ≥ (γ₁ (2z² + 1) φ(z) / (6 r Φ(−z)))²`, `z = Φ⁻¹(1 − α/2)`. At α = 0.05 and r = 0.677
//!   this is Cochran's `n > 25 γ₁²` (Cochran 1977, *Sampling Techniques*, §2.15); the
//!   default r = 1 allows the heavier tail twice its share (the lighter tail loses about as
//!   much, so the two-sided level stays α to first order and ≤ 1.5 α at worst). At the
//!   per-pixel level of a 16 384-pixel Holm family at 1e-4 (z = 5.81) it asks
//!   `n ≥ 4670 γ₁²`, at α = 1e-4 `n ≥ 461 γ₁²`.
//! * **Contributions.** A mean of `N` samples of which `m` are non-zero behaves like the
//!   sum of `m` contributions. Modelling them as exponential (a right-skewed positive
//!   shape; heavier shapes are caught by the skewness rule), the standardized mean of `m`
//!   is `(G − m)/√m`, `G ~ Gamma(m)`, whose two-sided tail at `z` is
//!   `Q(m, m + z√m) + P(m, m − z√m)`. The floor is the least `m` at which that stays within
//!   1.5× α: 260 at α = 1e-4, 3841 at α = 6.1e-9 (checked against scipy), 1 at α = 0.05
//!   (then the floor 2 applies).
//! * **Zero variance.** If a non-degenerate estimator takes a value other than its mode
//!   with probability ≥ ε, `N` equal samples happen with probability ≤ `(1 − ε)^N ≤ e^{−εN}`;
//!   so `N ≥ ln(1/δ)/ε` equal samples show a zero-variance estimator with error ≤ δ. We take
//!   δ = α and ε = 1e-3 (`N ≥ 9211` at α = 1e-4): fewer equal samples cannot be judged.
//!
//! Exact check of the contribution model (scipy, two-sided level over nominal for `m`
//! exponential contributions, known variance): at α = 1e-4, m = 30: 5.1, 100: 2.3,
//! 500: 1.26, 1000: 1.13; at α = 6.1e-9, m = 1000: 3.1, 5000: 1.38. The heavier (upper)
//! tail alone is 10× nominal at m = 30, α = 1e-4: a mean of few contributions is far from
//! normal at the levels the gates use.
//!
//! Calibration (`stats::normality_tests`; `cargo test --release --lib
//! stats::normality_tests::calibration -- --ignored --nocapture`, ≈ 100 s):
//! * skewed camera (16 384 pixels × 256 samples, 0 w.p. 0.9, else Exp(1), 1 % of those ×100;
//!   skewness ≈ 66), Holm at family-wise 1e-4, 200 seeds: plain t FAILs 200/200 correct
//!   runs; with the rule 0/200 (95 % interval [0, 1.8 %]), every pixel "cannot judge"
//!   (with skewness 66, n ≥ 4670·66² ≈ 2e7 per pixel);
//! * well-behaved camera (samples 0.9 + 0.2 U), 200 seeds: 0/200 FAILs, 0.94 % of pixels
//!   not judged (their own |g₁| exceeds the bound 0.234 by noise); with a planted 5 %
//!   bias every rule FAILs 200/200;
//! * tiny-budget furnace (16 samples, 1.875 w.p. 0.9), 100 000 seeds at α = 1e-4: plain
//!   t / zero-variance rule FAILs 27 144 (27 %); the rule 0 ([0, 3.7e-5]), all "cannot
//!   judge";
//! * exponential samples, N = 20 000, α = 1e-4, 1000 seeds: correct 0 FAILs under both;
//!   5 % bias 997/1000 under both (the rule judges every run).
//!
//! Which skewness to pass: a sample that missed the rare large values underestimates its
//! own skewness (that is how a skewed pixel fails), so pass the larger of the
//! measurement's own `|g₁|` (over all replicas merged) and [`pooled_skewness`] of its
//! sensor when the sensor's measurements share a shape (a camera's pixels).

use super::accumulator::Accumulator;
use super::dist::{normal_isf, normal_pdf, normal_sf};
use super::error::{check_alpha, sig, StatsError};
use serde::Serialize;
use statrs::function::gamma::{gamma_lr, gamma_ur};
use thiserror::Error;

/// The thresholds of [`Thresholds::judge`]; the defaults are justified in the module
/// documentation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct NormalityRule {
    /// `r`: the largest first-order relative error of the heavier one-sided tail (1).
    pub tail_error: f64,
    /// The largest ratio of the actual to the nominal two-sided level for `m` exponential
    /// contributions (1.5).
    pub contribution_ratio: f64,
    /// `ε`: the smallest probability of a second value we rule out (1e-3).
    pub rare_value: f64,
}

impl Default for NormalityRule {
    fn default() -> Self {
        NormalityRule {
            tail_error: 1.0,
            contribution_ratio: 1.5,
            rare_value: 1e-3,
        }
    }
}

/// What [`NormalityRule::judge`] allows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum Judgeable {
    /// The t test's normal approximation is valid at the level asked.
    TTest,
    /// Every sample is equal, and there are enough of them to call the estimator
    /// zero-variance (compare the value with the expected one to rounding).
    Constant,
    /// The t test cannot judge: the verdict is inconclusive, for this reason.
    CannotJudge(CannotJudge),
}

/// Why the t test cannot judge a mean, and what would resolve it.
#[derive(Clone, Debug, Error, PartialEq, Serialize)]
pub enum CannotJudge {
    /// Fewer than two finite samples.
    #[error("only {count} finite samples: the t test needs 2")]
    TooFewSamples {
        /// Finite samples.
        count: u64,
    },
    /// Too few non-zero contributions for the normal approximation.
    #[error(
        "only {nonzero} of {count} samples contributed (non-zero): the normal approximation \
         at this level needs ≥ {needed}"
    )]
    FewContributions {
        /// Non-zero samples.
        nonzero: u64,
        /// Finite samples.
        count: u64,
        /// The floor at this level.
        needed: u64,
    },
    /// Too skewed for the number of samples.
    #[error("skewness {} needs N ≥ {} for the t test at this level (have {count})", sig(*skewness, 2), sig(*needed, 2))]
    Skewed {
        /// The skewness judged.
        skewness: f64,
        /// Finite samples.
        count: u64,
        /// Samples needed.
        needed: f64,
    },
    /// Every sample is equal but there are too few to rule out a second value.
    #[error(
        "all {count} samples are equal: too few to call the estimator zero-variance (needs ≥ \
         {needed} equal samples to rule out a second value of probability ≥ {rare})"
    )]
    ConstantSample {
        /// Finite samples.
        count: u64,
        /// Equal samples needed.
        needed: u64,
        /// `ε`.
        rare: f64,
    },
}

impl NormalityRule {
    fn check(&self) -> Result<(), StatsError> {
        let ok = |x: f64| x.is_finite() && x > 0.0;
        if !ok(self.tail_error) {
            return Err(StatsError::NotPositive {
                what: "tail error r",
                value: self.tail_error,
            });
        }
        if !(self.contribution_ratio.is_finite() && self.contribution_ratio > 1.0) {
            return Err(StatsError::OutOfRange {
                what: "contribution ratio",
                value: self.contribution_ratio,
                range: "(1, ∞)",
            });
        }
        if !(self.rare_value > 0.0 && self.rare_value < 1.0) {
            return Err(StatsError::OutOfRange {
                what: "rare value probability ε",
                value: self.rare_value,
                range: "(0, 1)",
            });
        }
        Ok(())
    }

    /// Samples the skewness rule needs: `(γ₁ (2z² + 1) φ(z) / (6 r Φ(−z)))²` at two-sided
    /// level `alpha`.
    pub fn min_samples(&self, skewness: f64, alpha: f64) -> Result<f64, StatsError> {
        check_alpha(alpha)?;
        self.check()?;
        if !skewness.is_finite() {
            return Err(StatsError::NotFinite {
                what: "skewness",
                value: skewness,
            });
        }
        let z = normal_isf(0.5 * alpha)?;
        let c = (2.0 * z * z + 1.0) * normal_pdf(z) / (6.0 * self.tail_error * normal_sf(z));
        Ok((c * skewness).powi(2))
    }

    /// The two-sided level of the standardized mean of `m` exponential contributions at
    /// the critical value `z`, over its nominal value `alpha`.
    pub fn contribution_level_ratio(m: u64, z: f64, alpha: f64) -> f64 {
        let mf = m as f64;
        let upper = gamma_ur(mf, mf + z * mf.sqrt());
        let lower_x = mf - z * mf.sqrt();
        let lower = if lower_x > 0.0 {
            gamma_lr(mf, lower_x)
        } else {
            0.0
        };
        (upper + lower) / alpha
    }

    /// The floor on non-zero contributions at two-sided level `alpha`: the least `m ≥ 2`
    /// whose [`contribution_level_ratio`](Self::contribution_level_ratio) is within
    /// `contribution_ratio` (bisection; the ratio decreases in `m` from where it matters).
    pub fn min_contributions(&self, alpha: f64) -> Result<u64, StatsError> {
        check_alpha(alpha)?;
        self.check()?;
        let z = normal_isf(0.5 * alpha)?;
        let ok = |m: u64| Self::contribution_level_ratio(m, z, alpha) <= self.contribution_ratio;
        let (mut lo, mut hi) = (1u64, 2u64);
        while !ok(hi) {
            lo = hi;
            hi *= 2;
            if hi > 1 << 40 {
                return Err(StatsError::Degenerate("no contribution floor below 2⁴⁰"));
            }
        }
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if ok(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Ok(hi.max(2))
    }

    /// Equal samples that establish a zero variance at error `δ = alpha`: `⌈ln(1/α)/ε⌉`.
    pub fn min_constant_samples(&self, alpha: f64) -> Result<u64, StatsError> {
        check_alpha(alpha)?;
        self.check()?;
        Ok((-(alpha.ln()) / self.rare_value).ceil() as u64)
    }

    /// The thresholds at two-sided level `alpha` (the per-test level the verdict is taken
    /// at: `α/m` for the first step of Holm over `m`), computed once for many measurements.
    pub fn at_level(&self, alpha: f64) -> Result<Thresholds, StatsError> {
        let z = normal_isf(0.5 * alpha)?;
        Ok(Thresholds {
            alpha,
            skew_factor: (2.0 * z * z + 1.0) * normal_pdf(z)
                / (6.0 * self.tail_error * normal_sf(z)),
            min_contributions: self.min_contributions(alpha)?,
            min_constant_samples: self.min_constant_samples(alpha)?,
            rare_value: self.rare_value,
        })
    }

    /// [`Thresholds::judge`] at level `alpha`.
    pub fn judge(
        &self,
        acc: &Accumulator,
        skewness: f64,
        alpha: f64,
    ) -> Result<Judgeable, StatsError> {
        Ok(self.at_level(alpha)?.judge(acc, skewness))
    }
}

/// [`NormalityRule`] at one level.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Thresholds {
    /// The two-sided per-test level.
    pub alpha: f64,
    /// `c` of the skewness rule `n ≥ (c γ₁)²`.
    pub skew_factor: f64,
    /// Non-zero contributions needed when some samples are zero.
    pub min_contributions: u64,
    /// Equal samples that establish a zero variance.
    pub min_constant_samples: u64,
    /// `ε`.
    pub rare_value: f64,
}

impl Thresholds {
    /// Whether the t test may judge the mean in `acc`, whose skewness is taken as
    /// `|skewness|` (NaN: the accumulator's own; see the module documentation). In order:
    /// fewer than 2 samples; all samples equal and non-zero (zero-variance if there are
    /// [`min_constant_samples`](Self::min_constant_samples) of them); some samples zero and
    /// fewer than [`min_contributions`](Self::min_contributions) non-zero (all zero
    /// included); then the skewness rule.
    pub fn judge(&self, acc: &Accumulator, skewness: f64) -> Judgeable {
        let count = acc.count();
        if count < 2 {
            return Judgeable::CannotJudge(CannotJudge::TooFewSamples { count });
        }
        let nonzero = acc.nonzero();
        if acc.is_constant() && nonzero > 0 {
            return if count >= self.min_constant_samples {
                Judgeable::Constant
            } else {
                Judgeable::CannotJudge(CannotJudge::ConstantSample {
                    count,
                    needed: self.min_constant_samples,
                    rare: self.rare_value,
                })
            };
        }
        if nonzero < count && nonzero < self.min_contributions {
            return Judgeable::CannotJudge(CannotJudge::FewContributions {
                nonzero,
                count,
                needed: self.min_contributions,
            });
        }
        let g = if skewness.is_nan() {
            acc.skewness().abs()
        } else {
            skewness.abs()
        };
        let needed = (self.skew_factor * g).powi(2);
        if needed.is_nan() || (count as f64) < needed {
            return Judgeable::CannotJudge(CannotJudge::Skewed {
                skewness: g,
                count,
                needed: needed.ceil(),
            });
        }
        Judgeable::TTest
    }
}

/// The largest scale exponent of the non-empty accumulators (0 when none): moment sums
/// taken there stay finite (see [`Accumulator::moment_sums_at`]).
pub fn common_scale(accs: &[Accumulator]) -> i32 {
    accs.iter()
        .filter(|a| a.nonzero() > 0)
        .map(Accumulator::scale_exponent)
        .max()
        .unwrap_or(0)
}

/// The skewness of measurements that share a shape, each about its own mean:
/// `√N ΣM3ᵢ / (ΣM2ᵢ)^{3/2}`, `N = Σnᵢ` (the pooled within-group third and second moments,
/// as a one-way layout pools variances). Large measurements weigh more. `NaN` when
/// `ΣM2 = 0`.
pub fn pooled_skewness(accs: &[Accumulator]) -> f64 {
    let e = common_scale(accs);
    let (mut n, mut m2, mut m3) = (0u64, 0.0f64, 0.0f64);
    for a in accs.iter().filter(|a| a.count() > 0) {
        let (a2, a3, _) = a.moment_sums_at(e);
        n += a.count();
        m2 += a2;
        m3 += a3;
    }
    if m2 > 0.0 {
        (n as f64).sqrt() * m3 / (m2 * m2.sqrt())
    } else {
        f64::NAN
    }
}
