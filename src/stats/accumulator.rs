//! Mergeable streaming moments in O(1) memory.
//!
//! Update: Welford (1962), `δ = x − x̄ₙ₋₁, x̄ₙ = x̄ₙ₋₁ + δ/n, M2ₙ = M2ₙ₋₁ + δ(x − x̄ₙ)`.
//! Merge: Chan, Golub & LeVeque (1979), `M2 = M2ₐ + M2_b + δ² nₐ n_b / n`, `δ = x̄_b − x̄ₐ`.
//! Third and fourth central moments beside them, one-pass and pairwise: Pébay (2008),
//! "Formulas for robust, one-pass parallel computation of covariances and arbitrary-order
//! statistical moments", Sandia SAND2008-6212, eqs. (1.5)–(1.6) (Terriberry 2007 for the
//! push). They are computed from the old mean and M2, beside the original arithmetic, so
//! `count`, `mean`, `M2`, `min`, `max` are bit-identical to the two-moment accumulator.
//!
//! Scaled by a power of two: values far from 1 (an `Le` of 1e300 or 1e-300) are held as
//! `x·2⁻ᵉ`, with `e` a multiple of [`SCALE_STEP`] taken from the first non-zero sample, so
//! that `M2 … M4` neither overflow to ∞ nor underflow to 0. Multiplying by a power of two
//! is exact, so when the first non-zero sample lies within `2^±32` of 1 (`e = 0`), and no
//! later one exceeds it by `2^256` (which would rescale), nothing changes, bit for bit.

use serde::{Deserialize, Serialize};
use std::iter::FromIterator;
use std::ops::{Add, AddAssign};

/// Streaming count, mean, second central moment, min and max of the finite samples, plus
/// the number of non-finite samples (NaN, ±∞), which are counted and never enter the
/// moments.
///
/// An empty accumulator stores `min = max = 0` (so that `Default`, `PartialEq` and JSON
/// round trips are well behaved); the accessors report `NaN` for statistics that are
/// undefined for the current count.
///
/// It also keeps the number of non-zero finite samples and the third and fourth central
/// moment sums `M3 = Σ (xᵢ − x̄)³`, `M4 = Σ (xᵢ − x̄)⁴` (absent from shard files written
/// before they existed: they read as 0 there, see `#[serde(default)]`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Accumulator {
    count: u64,
    non_finite: u64,
    mean: f64,
    m2: f64,
    min: f64,
    max: f64,
    #[serde(default)]
    nonzero: u64,
    #[serde(default)]
    m3: f64,
    #[serde(default)]
    m4: f64,
    /// The moments are of `x·2⁻ᵉ` (see the module documentation); absent (0) in files
    /// written before it existed and whenever it is 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    scale: i32,
}

/// Scale exponents are multiples of this: a first sample within `2^±32` of 1 is held as it
/// is, and no power up to the fourth of a held value near it can leave the range of `f64`.
pub const SCALE_STEP: i32 = 64;

fn is_zero(e: &i32) -> bool {
    *e == 0
}

/// The scale exponent for values like `x ≠ 0`: its binary exponent `⌊log₂|x|⌋` (read
/// from the bits: this runs for every non-zero sample) rounded to a multiple of
/// [`SCALE_STEP`].
#[inline]
fn scale_for(x: f64) -> i32 {
    let e = ((x.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    (e + SCALE_STEP / 2).div_euclid(SCALE_STEP) * SCALE_STEP
}

/// `x·2ᵏ` for any `k` (`ldexp`), in steps that stay within `f64`'s exponents; exact
/// unless the result leaves the range of `f64`.
#[inline]
fn ldexp(mut x: f64, mut k: i32) -> f64 {
    if k == 0 {
        return x;
    }
    const STEP: i32 = 1000;
    while k > STEP {
        x *= 2f64.powi(STEP);
        k -= STEP;
    }
    while k < -STEP {
        x *= 2f64.powi(-STEP);
        k += STEP;
    }
    x * 2f64.powi(k)
}

impl Accumulator {
    /// An empty accumulator.
    pub fn new() -> Self {
        Self::default()
    }

    /// Accumulates the samples of a slice.
    pub fn from_slice(xs: &[f64]) -> Self {
        xs.iter().copied().collect()
    }

    /// Adds one sample (Welford's update). Non-finite samples only bump `non_finite`.
    pub fn push(&mut self, x: f64) {
        if !x.is_finite() {
            self.non_finite += 1;
            return;
        }
        if self.count == 0 {
            self.min = x;
            self.max = x;
        } else {
            self.min = self.min.min(x);
            self.max = self.max.max(x);
        }
        if x != 0.0 {
            let e = scale_for(x);
            if self.nonzero == 0 {
                // Only zeros so far: every moment is 0 in any scale.
                self.scale = e;
            } else if e > self.scale + 4 * SCALE_STEP {
                self.rescale(e);
            }
        }
        self.count += 1;
        self.nonzero += u64::from(x != 0.0);
        let x = ldexp(x, -self.scale);
        let delta = x - self.mean;
        // Pébay (2008) eq. (1.5) with n the new count: δₙ = δ/n, t = δ·δₙ·(n − 1),
        // M4 += t δₙ² (n² − 3n + 3) + 6 δₙ² M2 − 4 δₙ M3, M3 += t δₙ (n − 2) − 3 δₙ M2,
        // both from the old M2 and M3 (so they come before M2's update).
        let n = self.count as f64;
        let delta_n = delta / n;
        let delta_n2 = delta_n * delta_n;
        let t = delta * delta_n * (n - 1.0);
        self.m4 += t * delta_n2 * (n * n - 3.0 * n + 3.0) + 6.0 * delta_n2 * self.m2
            - 4.0 * delta_n * self.m3;
        self.m3 += t * delta_n * (n - 2.0) - 3.0 * delta_n * self.m2;
        self.mean += delta / self.count as f64;
        self.m2 += delta * (x - self.mean);
    }

    /// An accumulator of `n` zeros, exactly what `n` pushes of `0.0` give (and what
    /// merging `n` zeros by doubling gives): count `n`, every moment 0.
    pub fn zeros(n: u64) -> Self {
        Accumulator {
            count: n,
            ..Self::default()
        }
    }

    /// Folds in `n` zero samples at once: the same as [`Accumulator::merge`] with
    /// [`Accumulator::zeros`]`(n)`.
    pub fn merge_zeros(&mut self, n: u64) {
        self.merge(&Self::zeros(n));
    }

    /// Folds `other` into `self` (Chan, Golub & LeVeque 1979 pairwise update).
    pub fn merge(&mut self, other: &Accumulator) {
        self.non_finite += other.non_finite;
        if other.count == 0 {
            return;
        }
        if self.count == 0 {
            let non_finite = self.non_finite;
            *self = *other;
            self.non_finite = non_finite;
            return;
        }
        let mut other = *other;
        if self.nonzero == 0 {
            self.scale = other.scale;
        } else if other.nonzero == 0 {
            other.scale = self.scale;
        } else if self.scale < other.scale {
            self.rescale(other.scale);
        } else if other.scale < self.scale {
            other.rescale(self.scale);
        }
        let na = self.count as f64;
        let nb = other.count as f64;
        let n = na + nb;
        let delta = other.mean - self.mean;
        // Pébay (2008) eq. (1.6), from the old M2ₐ, M3ₐ (so before they are updated):
        // M3 = M3ₐ + M3_b + δ³ nₐn_b(nₐ − n_b)/n² + 3δ(nₐM2_b − n_bM2ₐ)/n,
        // M4 = M4ₐ + M4_b + δ⁴ nₐn_b(nₐ² − nₐn_b + n_b²)/n³ + 6δ²(nₐ²M2_b + n_b²M2ₐ)/n²
        //      + 4δ(nₐM3_b − n_bM3ₐ)/n.
        let d2 = delta * delta;
        let nab = na * nb;
        self.m4 += other.m4
            + d2 * d2 * nab * (na * na - nab + nb * nb) / (n * n * n)
            + 6.0 * d2 * (na * na * other.m2 + nb * nb * self.m2) / (n * n)
            + 4.0 * delta * (na * other.m3 - nb * self.m3) / n;
        self.m3 += other.m3
            + d2 * delta * nab * (na - nb) / (n * n)
            + 3.0 * delta * (na * other.m2 - nb * self.m2) / n;
        self.nonzero += other.nonzero;
        // Weighted form of the mean is the better conditioned one when nₐ ≈ n_b.
        self.mean = if self.count >= other.count {
            self.mean + delta * (nb / n)
        } else {
            other.mean - delta * (na / n)
        };
        self.m2 += other.m2 + delta * delta * (na * nb / n);
        self.count += other.count;
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
    }

    /// The merge of two accumulators, as if all samples had been pushed into one.
    pub fn merged(a: &Accumulator, b: &Accumulator) -> Accumulator {
        let mut out = *a;
        out.merge(b);
        out
    }

    /// Holds the moments at scale exponent `e` instead (exact but for what leaves the
    /// range of `f64`: going to a larger `e`, negligible parts may underflow to 0).
    fn rescale(&mut self, e: i32) {
        let k = self.scale - e;
        self.mean = ldexp(self.mean, k);
        self.m2 = ldexp(self.m2, 2 * k);
        self.m3 = ldexp(self.m3, 3 * k);
        self.m4 = ldexp(self.m4, 4 * k);
        self.scale = e;
    }

    /// The exponent `e` of the power of two the moments are held in (0 when the first
    /// non-zero sample lies within `2^±32` of 1).
    pub fn scale_exponent(&self) -> i32 {
        self.scale
    }

    /// `(M2, M3, M4)` of the samples divided by `2ᵉ`: sums of several accumulators' moments
    /// taken at one common `e` (the largest [`Accumulator::scale_exponent`]) stay finite
    /// where the unscaled ones overflow or underflow.
    pub fn moment_sums_at(&self, e: i32) -> (f64, f64, f64) {
        let k = self.scale - e;
        (
            ldexp(self.m2, 2 * k),
            ldexp(self.m3, 3 * k),
            ldexp(self.m4, 4 * k),
        )
    }

    /// Whether every finite sample is the same (`M2 = 0`; `false` when empty).
    pub fn is_constant(&self) -> bool {
        self.count > 0 && self.m2 == 0.0
    }

    /// Whether the samples are equal up to rounding: constant, or a standard deviation at
    /// most [`super::ROUNDING_TOLERANCE`] of the mean's magnitude (what the verdict calls
    /// exact).
    pub fn is_constant_up_to_rounding(&self) -> bool {
        self.is_constant()
            || (self.count > 1 && self.std_dev() <= super::ROUNDING_TOLERANCE * self.mean().abs())
    }

    /// `ln s²`, finite where `s²` itself overflows or underflows; `NaN` when `n < 2`.
    pub fn ln_variance(&self) -> f64 {
        if self.count < 2 {
            f64::NAN
        } else {
            (self.m2 / (self.count - 1) as f64).ln()
                + 2.0 * self.scale as f64 * std::f64::consts::LN_2
        }
    }

    /// The sample's third standardized moment `(M3/n) / s³`, with `s` the unbiased
    /// standard deviation (scale free); `NaN` when `n < 2` or `M2 = 0`.
    pub fn third_standardized(&self) -> f64 {
        if self.count < 2 || self.m2 <= 0.0 {
            return f64::NAN;
        }
        let n = self.count as f64;
        let s = (self.m2 / (n - 1.0)).sqrt();
        (self.m3 / n) / (s * s * s)
    }

    /// Number of finite samples (the ones that enter the moments).
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Number of non-finite samples (NaN, ±∞) seen.
    pub fn non_finite(&self) -> u64 {
        self.non_finite
    }

    /// Total number of samples pushed, finite or not.
    pub fn total(&self) -> u64 {
        self.count + self.non_finite
    }

    /// Mean of the finite samples; `NaN` when there are none.
    pub fn mean(&self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            ldexp(self.mean, self.scale)
        }
    }

    /// Sum of squared deviations from the mean, `M2 = Σ (xᵢ − x̄)²`; `NaN` when empty
    /// (it may overflow or underflow for values far from 1: see
    /// [`Accumulator::moment_sums_at`]).
    pub fn m2(&self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            ldexp(self.m2, 2 * self.scale)
        }
    }

    /// Unbiased sample variance `s² = M2 / (n − 1)`; `NaN` when `n < 2`.
    pub fn variance(&self) -> f64 {
        if self.count < 2 {
            f64::NAN
        } else {
            ldexp(self.m2 / (self.count - 1) as f64, 2 * self.scale)
        }
    }

    /// Sample standard deviation `s = √s²`; `NaN` when `n < 2`. (Taken in the held
    /// scale, so it is finite where `s²` is not.)
    pub fn std_dev(&self) -> f64 {
        if self.count < 2 {
            f64::NAN
        } else {
            ldexp((self.m2 / (self.count - 1) as f64).sqrt(), self.scale)
        }
    }

    /// Standard error of the mean `s / √n`; `NaN` when `n < 2`.
    pub fn std_error(&self) -> f64 {
        if self.count < 2 {
            f64::NAN
        } else {
            ldexp(
                (self.m2 / (self.count - 1) as f64 / self.count as f64).sqrt(),
                self.scale,
            )
        }
    }

    /// Number of finite samples different from 0 (the contributions of a measurement).
    pub fn nonzero(&self) -> u64 {
        self.nonzero
    }

    /// Third central moment sum `M3 = Σ (xᵢ − x̄)³`; `NaN` when empty.
    pub fn m3(&self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            ldexp(self.m3, 3 * self.scale)
        }
    }

    /// Fourth central moment sum `M4 = Σ (xᵢ − x̄)⁴`; `NaN` when empty.
    pub fn m4(&self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            ldexp(self.m4, 4 * self.scale)
        }
    }

    /// Sample skewness `g₁ = √n M3 / M2^{3/2}` (the moment estimator `m₃/m₂^{3/2}`; Joanes
    /// & Gill 1998, "Comparing measures of sample skewness and kurtosis", The Statistician
    /// 47). `NaN` when `n < 2` or `M2 = 0`.
    pub fn skewness(&self) -> f64 {
        if self.count < 2 || self.m2 <= 0.0 {
            f64::NAN
        } else {
            (self.count as f64).sqrt() * self.m3 / (self.m2 * self.m2.sqrt())
        }
    }

    /// Sample excess kurtosis `g₂ = n M4 / M2² − 3` (moment estimator `m₄/m₂² − 3`; Joanes &
    /// Gill 1998). `NaN` when `n < 2` or `M2 = 0`.
    pub fn excess_kurtosis(&self) -> f64 {
        if self.count < 2 || self.m2 <= 0.0 {
            f64::NAN
        } else {
            self.count as f64 * self.m4 / (self.m2 * self.m2) - 3.0
        }
    }

    /// Smallest finite sample; `NaN` when empty.
    pub fn min(&self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            self.min
        }
    }

    /// Largest finite sample; `NaN` when empty.
    pub fn max(&self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            self.max
        }
    }
}

impl Add for Accumulator {
    type Output = Accumulator;
    fn add(self, rhs: Accumulator) -> Accumulator {
        Accumulator::merged(&self, &rhs)
    }
}

impl AddAssign for Accumulator {
    fn add_assign(&mut self, rhs: Accumulator) {
        self.merge(&rhs);
    }
}

impl Extend<f64> for Accumulator {
    fn extend<I: IntoIterator<Item = f64>>(&mut self, iter: I) {
        for x in iter {
            self.push(x);
        }
    }
}

impl<'a> Extend<&'a f64> for Accumulator {
    fn extend<I: IntoIterator<Item = &'a f64>>(&mut self, iter: I) {
        self.extend(iter.into_iter().copied());
    }
}

impl FromIterator<f64> for Accumulator {
    fn from_iter<I: IntoIterator<Item = f64>>(iter: I) -> Self {
        let mut acc = Accumulator::new();
        acc.extend(iter);
        acc
    }
}

impl<'a> FromIterator<&'a f64> for Accumulator {
    fn from_iter<I: IntoIterator<Item = &'a f64>>(iter: I) -> Self {
        iter.into_iter().copied().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Two-pass reference with exact-ish summation (pairwise sums in f64 are enough for
    /// the sizes used here): mean, then Σ (x − mean)².
    fn two_pass(xs: &[f64]) -> (f64, f64) {
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let m2 = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>();
        (mean, m2)
    }

    /// Values near the ends of f64's range (×2^±1000) give the statistics of the same
    /// values near 1, scaled back: moments, skewness, kurtosis and ln s², also when merged.
    #[test]
    fn values_near_the_ends_of_the_range_keep_their_moments() {
        let xs: Vec<f64> = (0..200)
            .map(|i| 1.0 + ((i * 37) % 101) as f64 / 7.0)
            .collect();
        let base = Accumulator::from_slice(&xs);
        for k in [1000, -1000, 200, -200] {
            let f = 2f64.powi(k / 2) * 2f64.powi(k - k / 2);
            let ys: Vec<f64> = xs.iter().map(|x| x * f).collect();
            let acc = Accumulator::from_slice(&ys);
            let (a, b) = ys.split_at(77);
            let merged = Accumulator::from_slice(a) + Accumulator::from_slice(b);
            for acc in [acc, merged] {
                assert_ne!(acc.scale_exponent(), 0, "{k}");
                let rel = |x: f64, y: f64| ((x - y) / y).abs();
                assert!(rel(acc.mean(), base.mean() * f) < 1e-14, "{k}");
                assert!(rel(acc.std_dev(), base.std_dev() * f) < 1e-13, "{k}");
                assert!(rel(acc.std_error(), base.std_error() * f) < 1e-13, "{k}");
                assert!(rel(acc.skewness(), base.skewness()) < 1e-12, "{k}");
                assert!(
                    rel(acc.excess_kurtosis(), base.excess_kurtosis()) < 1e-12,
                    "{k}"
                );
                let ln = base.ln_variance() + 2.0 * k as f64 * std::f64::consts::LN_2;
                assert!((acc.ln_variance() - ln).abs() < 1e-12, "{k}");
                assert!(!acc.is_constant());
                assert_eq!(acc.nonzero(), 200);
            }
        }
        // Unscaled, the same values lose their spread: the squares leave the range.
        let big: Vec<f64> = xs.iter().map(|x| x * 1e300).collect();
        let naive_m2: f64 = big.iter().map(|x| x * x).sum();
        assert!(naive_m2.is_infinite());
    }

    /// Values near 1 are held unscaled: bit for bit what the arithmetic of the
    /// module documentation gives, and a merge of an extreme part with zeros adopts its scale.
    #[test]
    fn values_near_one_are_not_rescaled() {
        let acc = Accumulator::from_slice(&[0.25, 3.0, 1e-12, 7e15]);
        assert_eq!(acc.scale_exponent(), 0);
        let mut z = Accumulator::zeros(10);
        z.merge(&Accumulator::from_slice(&[1e-300, 2e-300]));
        assert_eq!(z.count(), 12);
        assert!(z.std_dev() > 0.0 && z.std_dev() < 1e-299);
        let mut w = Accumulator::from_slice(&[1e-300, 2e-300]);
        w.merge_zeros(10);
        assert_eq!(w.scale_exponent(), z.scale_exponent());
        assert!(((w.mean() - z.mean()) / z.mean()).abs() < 1e-15);
        assert!(((w.std_dev() - z.std_dev()) / z.std_dev()).abs() < 1e-14);
    }

    #[test]
    fn known_small_sample() {
        let acc = Accumulator::from_slice(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(acc.count(), 8);
        assert_eq!(acc.mean(), 5.0);
        assert!((acc.variance() - 32.0 / 7.0).abs() < 1e-15);
        assert!((acc.std_error() - (32.0 / 7.0 / 8.0f64).sqrt()).abs() < 1e-15);
        assert_eq!(acc.min(), 2.0);
        assert_eq!(acc.max(), 9.0);
    }

    #[test]
    fn wrong_variance_would_be_detected() {
        // Sibling of `known_small_sample`: the population variance (n, not n − 1) is not
        // what `variance` returns.
        let acc = Accumulator::from_slice(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert!((acc.variance() - 4.0).abs() > 0.5);
    }

    #[test]
    fn non_finite_counted_not_mixed_in() {
        let acc = Accumulator::from_slice(&[1.0, f64::NAN, 3.0, f64::INFINITY, -f64::INFINITY]);
        assert_eq!(acc.count(), 2);
        assert_eq!(acc.non_finite(), 3);
        assert_eq!(acc.total(), 5);
        assert_eq!(acc.mean(), 2.0);
        assert_eq!(acc.variance(), 2.0);
        assert_eq!(acc.max(), 3.0);
        let merged = acc + Accumulator::from_slice(&[f64::NAN]);
        assert_eq!(merged.non_finite(), 4);
        let only_bad = Accumulator::from_slice(&[f64::NAN]) + Accumulator::new();
        assert_eq!(only_bad.non_finite(), 1);
        assert!(only_bad.mean().is_nan());
    }

    #[test]
    fn undefined_statistics_are_nan() {
        let empty = Accumulator::new();
        assert!(empty.mean().is_nan() && empty.min().is_nan() && empty.variance().is_nan());
        let one = Accumulator::from_slice(&[3.0]);
        assert_eq!(one.mean(), 3.0);
        assert!(one.variance().is_nan() && one.std_error().is_nan());
    }

    #[test]
    fn empty_merge_is_identity() {
        let acc = Accumulator::from_slice(&[1.5, -2.0, 8.25]);
        assert_eq!(acc + Accumulator::new(), acc);
        assert_eq!(Accumulator::new() + acc, acc);
        let mut a = acc;
        a += Accumulator::default();
        assert_eq!(a, acc);
        // Sibling: merging a non-empty accumulator is not the identity.
        assert_ne!(acc + Accumulator::from_slice(&[0.0]), acc);
    }

    #[test]
    fn serde_round_trip() {
        let acc = Accumulator::from_slice(&[1.0, 2.0, f64::NAN]);
        let json = serde_json::to_string(&acc).unwrap();
        let back: Accumulator = serde_json::from_str(&json).unwrap();
        assert_eq!(back, acc);
        let empty: Accumulator =
            serde_json::from_str(&serde_json::to_string(&Accumulator::new()).unwrap()).unwrap();
        assert_eq!(empty, Accumulator::new());
    }

    #[test]
    fn offset_data_is_stable() {
        // Catastrophic cancellation check: naive Σx² − n x̄² would lose all digits here.
        let xs: Vec<f64> = (0..1000).map(|i| 1e9 + (i % 7) as f64).collect();
        let acc = Accumulator::from_slice(&xs);
        let (mean, m2) = two_pass(&xs);
        assert!((acc.mean() - mean).abs() <= 1e-15 * mean);
        // Condition number κ = |mean| / s ≈ 5e8, so the attainable relative accuracy of M2 is
        // about ε·κ ≈ 1e-7; Welford's stays there.
        assert!((acc.m2() - m2).abs() <= 1e-7 * m2, "{} vs {}", acc.m2(), m2);
        // Sibling: the textbook one-pass Σx² − n·x̄² loses every digit on the same data.
        let n = xs.len() as f64;
        let naive = xs.iter().map(|x| x * x).sum::<f64>() - n * mean * mean;
        assert!((naive - m2).abs() > 1e-3 * m2, "naive {naive} vs {m2}");
    }

    fn data_and_cuts() -> impl Strategy<Value = (Vec<f64>, Vec<usize>)> {
        (
            prop::collection::vec(-1.0f64..1.0, 2..400),
            -1e6f64..1e6,
            1e-3f64..1e3,
        )
            .prop_flat_map(|(u, offset, scale)| {
                let xs: Vec<f64> = u.iter().map(|v| offset + scale * v).collect();
                let n = xs.len();
                (Just(xs), prop::collection::vec(0..=n, 0..20))
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        #[test]
        fn any_batching_gives_the_same_moments((xs, mut cuts) in data_and_cuts(), tree in any::<bool>()) {
            cuts.push(0);
            cuts.push(xs.len());
            cuts.sort_unstable();
            let batches: Vec<Accumulator> = cuts
                .windows(2)
                .map(|w| Accumulator::from_slice(&xs[w[0]..w[1]]))
                .collect();
            let merged = if tree {
                // Pairwise tree reduction, as a parallel reduction would do.
                let mut level = batches.clone();
                while level.len() > 1 {
                    level = level.chunks(2).map(|c| c.iter().fold(Accumulator::new(), |a, b| a + *b)).collect();
                }
                level[0]
            } else {
                batches.iter().fold(Accumulator::new(), |a, b| a + *b)
            };
            let single = Accumulator::from_slice(&xs);
            prop_assert_eq!(merged.count(), single.count());
            prop_assert_eq!(merged.min(), single.min());
            prop_assert_eq!(merged.max(), single.max());
            // The mean's rounding scale is the magnitude of the data, so compare against it
            // (relative to |mean| it is < 1e-12 whenever |mean| is not tiny against the data).
            let scale = xs.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            prop_assert!((merged.mean() - single.mean()).abs() <= 1e-12 * scale.max(f64::MIN_POSITIVE));
            prop_assert!((merged.mean() - single.mean()).abs() <= 1e-12 * single.mean().abs() || single.mean().abs() < 1e-3 * scale);
            // M2's rounding scale is n·eps·(|mean|·spread); relative 1e-9 covers offset/scale
            // up to 1e9 here, and is far below any statistical effect.
            let (_, m2_ref) = two_pass(&xs);
            let tol = 1e-12 * m2_ref + 1e-15 * (xs.len() as f64) * scale * scale;
            prop_assert!((merged.m2() - single.m2()).abs() <= tol, "{} vs {}", merged.m2(), single.m2());
            prop_assert!((single.m2() - m2_ref).abs() <= tol);
        }
    }
}
