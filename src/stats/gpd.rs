//! The generalized Pareto fit of a tail (Zhang & Stephens 2009) and the words of its
//! diagnosis; the sketch that feeds it is [`super::tail::TailSketch`].

use super::error::sig;
use super::tail::HEAVY_TAIL_K;
use serde::Serialize;
use std::fmt;
use thiserror::Error;

/// Zhang & Stephens (2009) estimate `(k, σ)` of the generalized Pareto distribution
/// `F(y) = 1 − (1 + k y/σ)^{−1/k}` from exceedances `y > 0` sorted ascending: the posterior
/// mean of `θ = −k/σ` over the grid `θⱼ = 1/y₍ₘ₎ + (1 − √(g/(j − ½)))/(3 y*)`, `g = 30 + ⌊√m⌋`,
/// `y*` the first quartile, weighted by the profile likelihood
/// `m (ln(−θ/k(θ)) − k(θ) − 1)`, `k(θ) = mean ln(1 − θ y)`; then `k = mean ln(1 − θ̂ y)`,
/// `σ = −k/θ̂` (their §3; here `k > 0` is a heavy tail, as in PSIS).
pub fn zhang_stephens(y: &[f64]) -> (f64, f64) {
    let m = y.len();
    let mf = m as f64;
    let grid = 30 + (mf.sqrt().floor() as usize);
    let quartile = y[((mf / 4.0 + 0.5).floor() as usize).max(1) - 1];
    let y_max = y[m - 1];
    let mean_log = |theta: f64| y.iter().map(|&v| (-theta * v).ln_1p()).sum::<f64>() / mf;
    let thetas: Vec<f64> = (1..=grid)
        .map(|j| 1.0 / y_max + (1.0 - (grid as f64 / (j as f64 - 0.5)).sqrt()) / (3.0 * quartile))
        .collect();
    let log_lik: Vec<f64> = thetas
        .iter()
        .map(|&t| {
            let k = mean_log(t);
            let l = mf * ((-t / k).ln() - k - 1.0);
            if l.is_nan() {
                f64::NEG_INFINITY
            } else {
                l
            }
        })
        .collect();
    let top = log_lik.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let weights: Vec<f64> = log_lik.iter().map(|l| (l - top).exp()).collect();
    let total: f64 = weights.iter().sum();
    let theta = thetas.iter().zip(&weights).map(|(t, w)| t * w).sum::<f64>() / total;
    let k = mean_log(theta);
    (k, -k / theta)
}

/// A generalized Pareto fit to a measurement's largest values.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TailFit {
    /// Shape `k̂` (tail exponent `1/k̂` when positive); `> 1/2`: infinite variance.
    pub k: f64,
    /// Scale `σ̂` of the exceedances.
    pub sigma: f64,
    /// Asymptotic standard error `(1 + k̂)/√M` of `k̂`.
    pub std_error: f64,
    /// Strictly positive exceedances the fit used (`M` less ties at the threshold).
    pub exceedances: usize,
    /// Tail length `M`.
    pub tail_len: usize,
    /// The `(M+1)`-th largest value.
    pub threshold: f64,
    /// Finite values seen `N`.
    pub count: u64,
}

impl TailFit {
    /// Whether the rule of [`HEAVY_TAIL_K`] flags the tail as heavy (variance likely
    /// infinite, the t interval not valid).
    pub fn heavy(&self) -> bool {
        self.k > HEAVY_TAIL_K
    }
}

impl fmt::Display for TailFit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "tail index k̂ ≈ {} ± {} (Pareto fit to the {} largest of {} values",
            sig(self.k, 2),
            sig(self.std_error, 1),
            self.exceedances,
            self.count
        )?;
        if self.k > 0.0 {
            write!(f, "; tail exponent 1/k̂ ≈ {}", sig(1.0 / self.k, 2))?;
        }
        write!(f, "): ")?;
        if self.k >= 1.0 {
            write!(
                f,
                "the mean itself may be infinite; the interval is not valid"
            )
        } else if self.heavy() {
            write!(f, "the variance is infinite, the interval is not valid")
        } else if self.k > 0.5 {
            write!(
                f,
                "the variance may be infinite (k̂ > 1/2, below the flag threshold {HEAVY_TAIL_K})"
            )
        } else {
            write!(f, "no sign of infinite variance")
        }
    }
}

/// The outcome of [`TailSketch::diagnose`](super::tail::TailSketch::diagnose).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TailDiagnosis {
    /// The fit at `M = min(K − 1, 3√N, N/5)`.
    pub fit: TailFit,
    /// The fit to the 64 largest values, when `M > 64` and it exists.
    pub deep: Option<TailFit>,
    /// The deep look flags (`k̂₆₄ − 2 s.e. > 1/2`).
    pub deep_heavy: bool,
    /// The deep look finds a finite upper end (`k̂₆₄ + 3 s.e. < 0`): it vetoes a flag at `M`.
    pub deep_light: bool,
    /// The deep look flags, or the fit at `M` flags without the deep look's veto: the
    /// variance is likely infinite, the interval not valid.
    pub heavy: bool,
}

impl fmt::Display for TailDiagnosis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.deep {
            Some(d) if self.deep_heavy && !self.fit.heavy() => write!(
                f,
                "the {} largest values have tail index k̂ ≈ {} ± {} (tail exponent ≈ {}), \
                 significantly above 1/2: a rare infinite-variance component, the interval \
                 is not valid (the {} largest give k̂ ≈ {})",
                d.exceedances,
                sig(d.k, 2),
                sig(d.std_error, 1),
                sig(1.0 / d.k, 2),
                self.fit.exceedances,
                sig(self.fit.k, 2)
            ),
            Some(d) if self.deep_light && self.fit.heavy() => write!(
                f,
                "the {} largest of {} values have tail index k̂ ≈ {} ± {}, but the {} largest \
                 k̂ ≈ {} ± {}, significantly below 0 (a finite upper end): the wider fit \
                 straddles the bend of a bounded tail (a crowd of values below a few spread \
                 above them), not a power law, which is heavy at every depth; no consistent \
                 sign of infinite variance",
                self.fit.exceedances,
                self.fit.count,
                sig(self.fit.k, 2),
                sig(self.fit.std_error, 1),
                d.exceedances,
                sig(d.k, 2),
                sig(d.std_error, 1)
            ),
            _ => write!(f, "{}", self.fit),
        }
    }
}

/// Why a measurement's tail cannot be fitted.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum NoTailFit {
    /// Fewer samples than a fit needs.
    #[error("only {count} samples; a tail fit needs at least {needed}")]
    TooFewSamples {
        /// Finite values seen.
        count: u64,
        /// The minimum, [`MIN_FIT_SAMPLES`](super::tail::MIN_FIT_SAMPLES).
        needed: u64,
    },
    /// Too few of the largest values exceed the threshold (most are tied with it: a
    /// measurement with few non-zero values, or one taking few distinct values).
    #[error(
        "only {exceedances} distinct values among the {tail_len} largest exceed the threshold \
         {} (a fit needs {needed}): too few distinct large values to judge the tail",
        sig(*threshold, 3)
    )]
    FewExceedances {
        /// Distinct values strictly above the threshold.
        exceedances: usize,
        /// Tail length `M`.
        tail_len: usize,
        /// The `(M+1)`-th largest value.
        threshold: f64,
        /// The minimum, [`MIN_EXCEEDANCES`](super::tail::MIN_EXCEEDANCES).
        needed: usize,
    },
}
