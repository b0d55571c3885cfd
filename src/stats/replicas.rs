//! Do the replicas' variances agree? A second symptom of a heavy tail (replicas of an
//! infinite-variance estimator see wildly different sample variances) and of replicas
//! that are not identically distributed.
//!
//! Layard (1973, JASA 68, "Robust large-sample tests for homogeneity of variances"): with
//! `yᵢ = ln sᵢ²` and `Var(sᵢ²) = σ⁴ (2/(nᵢ − 1) + κ/nᵢ)` (exact for i.i.d. samples, `κ` the
//! excess kurtosis), the delta method gives `vᵢ = Var(yᵢ) ≈ 2/(nᵢ − 1) + κ/nᵢ`; then
//! `X = Σ wᵢ (yᵢ − ȳ)²`, `wᵢ = 1/vᵢ`, `ȳ = Σwᵢyᵢ/Σwᵢ`, is χ² with `r − 1` degrees of
//! freedom under equal variances. `κ` is the pooled within-replica estimate
//! `κ̂ = N ΣM4ᵢ / (ΣM2ᵢ)² − 3` (Layard's choice), and `yᵢ` carries the first-order bias
//! correction `+ vᵢ/2` (Bartlett & Kendall 1946, JRSS Suppl. 8) so that unequal `nᵢ` do
//! not shift it. With `κ = 0` this is Bartlett's normal-theory test, which rejects
//! skewed finite-variance data far above its level (the tests show it).
//!
//! Measured (`stats::replicas_tests`, 8 replicas × 1000 samples, α = 0.01, 400 seeds):
//! rejections normal 2, exponential 5, 90 % zeros + exponential 2 (all within the level's
//! binomial interval); one replica with 1.3× the standard deviation 400; Bartlett on
//! exponential data 279. **Not a heavy-tail detector**: on Pareto a = 1.5 data the pooled
//! kurtosis absorbs the spread of the replicas' variances and the test rejects at about
//! its level; use [`super::tail::TailSketch`] for tails. What it checks is that replicas
//! are identically distributed (a seeding or merging bug, a replica-dependent estimator).

use super::accumulator::Accumulator;
use super::dist::chi2_sf;
use super::error::{check_alpha, sig, StatsError};
use serde::Serialize;
use std::fmt;

/// Outcome of [`replica_variances_agree`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReplicaVariances {
    /// `X = Σ wᵢ (yᵢ − ȳ)²`.
    pub statistic: f64,
    /// `r − 1`.
    pub dof: f64,
    /// `P(χ²_{r−1} ≥ X)`.
    pub p_value: f64,
    /// The excess kurtosis used (pooled estimate unless given).
    pub kurtosis: f64,
    /// Largest over smallest replica variance.
    pub spread: f64,
    /// Level of the verdict.
    pub alpha: f64,
    /// `p ≥ α`.
    pub agree: bool,
}

/// Tests that the replicas in `replicas` (each with `n ≥ 4` finite samples and a positive
/// variance) share one variance, at level `alpha`. `kurtosis`: the excess kurtosis to
/// assume, or `None` for the pooled estimate (pass `Some(0.0)` for Bartlett's test).
pub fn replica_variances_agree(
    replicas: &[Accumulator],
    alpha: f64,
    kurtosis: Option<f64>,
) -> Result<ReplicaVariances, StatsError> {
    check_alpha(alpha)?;
    if replicas.len() < 2 {
        return Err(StatsError::TooFewSamples {
            needed: 2,
            got: replicas.len() as u64,
        });
    }
    if let Some(a) = replicas.iter().find(|a| a.count() < 4) {
        return Err(StatsError::TooFewSamples {
            needed: 4,
            got: a.count(),
        });
    }
    if replicas.iter().any(|a| a.m2() <= 0.0) {
        return Err(StatsError::Degenerate(
            "a replica has zero sample variance: its log variance is undefined",
        ));
    }
    let kappa = match kurtosis {
        Some(k) if k.is_finite() => k,
        Some(k) => {
            return Err(StatsError::NotFinite {
                what: "kurtosis",
                value: k,
            })
        }
        None => {
            let e = super::normality::common_scale(replicas);
            let n: f64 = replicas.iter().map(|a| a.count() as f64).sum();
            let m2: f64 = replicas.iter().map(|a| a.moment_sums_at(e).0).sum();
            let m4: f64 = replicas.iter().map(|a| a.moment_sums_at(e).2).sum();
            n * m4 / (m2 * m2) - 3.0
        }
    }
    .max(-2.0);
    let (mut sw, mut swy) = (0.0, 0.0);
    let terms: Vec<(f64, f64)> = replicas
        .iter()
        .map(|a| {
            let n = a.count() as f64;
            let v = 2.0 / (n - 1.0) + kappa / n;
            let y = a.ln_variance() + 0.5 * v;
            sw += 1.0 / v;
            swy += y / v;
            (y, v)
        })
        .collect();
    let ybar = swy / sw;
    let statistic: f64 = terms.iter().map(|(y, v)| (y - ybar).powi(2) / v).sum();
    let dof = (replicas.len() - 1) as f64;
    let p_value = chi2_sf(statistic, dof)?;
    let (lo, hi) = replicas
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), a| {
            (lo.min(a.variance()), hi.max(a.variance()))
        });
    Ok(ReplicaVariances {
        statistic,
        dof,
        p_value,
        kurtosis: kappa,
        spread: hi / lo,
        alpha,
        agree: p_value >= alpha,
    })
}

impl fmt::Display for ReplicaVariances {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "replica variances: χ² = {} on {} dof (kurtosis {}), largest/smallest = {}, p = {}",
            sig(self.statistic, 3),
            self.dof,
            sig(self.kurtosis, 2),
            sig(self.spread, 3),
            sig(self.p_value, 2)
        )?;
        if self.agree {
            write!(f, ": consistent")
        } else {
            write!(
                f,
                " < α = {}: the replicas disagree more than a finite-variance estimator \
                 allows (a heavy tail, or replicas not identically distributed)",
                sig(self.alpha, 2)
            )
        }
    }
}
