//! Exact binomial confidence intervals, for stating measured rates (flag rates, false
//! alarms) with their uncertainty.
//!
//! Clopper & Pearson (1934, Biometrika 26): for `k` successes in `n` trials at level
//! `1 − a`, `[B(a/2; k, n − k + 1), B(1 − a/2; k + 1, n − k)]` with `B(p; α, β)` the beta
//! quantile, and the ends 0 and 1 when `k = 0` and `k = n`.

use super::error::StatsError;
use statrs::distribution::{Beta, ContinuousCDF};

/// The Clopper–Pearson interval of a binomial proportion `successes / trials` at
/// confidence `level ∈ (0, 1)`.
pub fn clopper_pearson(successes: u64, trials: u64, level: f64) -> Result<(f64, f64), StatsError> {
    if !(level > 0.0 && level < 1.0) {
        return Err(StatsError::Level(level));
    }
    if trials == 0 {
        return Err(StatsError::TooFewSamples { needed: 1, got: 0 });
    }
    if successes > trials {
        return Err(StatsError::OutOfRange {
            what: "successes",
            value: successes as f64,
            range: "[0, trials]",
        });
    }
    let a = 1.0 - level;
    let (k, n) = (successes as f64, trials as f64);
    let quantile = |p: f64, x: f64, y: f64| -> Result<f64, StatsError> {
        let b = Beta::new(x, y).map_err(|_| StatsError::Degenerate("beta parameters"))?;
        Ok(b.inverse_cdf(p))
    };
    let lo = if successes == 0 {
        0.0
    } else {
        quantile(0.5 * a, k, n - k + 1.0)?
    };
    let hi = if successes == trials {
        1.0
    } else {
        quantile(1.0 - 0.5 * a, k + 1.0, n - k)?
    };
    Ok((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_scipy() {
        // scipy.stats.beta.ppf, 95 %.
        for (k, n, lo, hi) in [
            (0u64, 200u64, 0.0, 0.018_275_340_355_136_24),
            (
                3,
                1000,
                0.000_619_099_931_649_571_3,
                0.008_742_023_238_478_303,
            ),
            (712, 1000, 0.682_838_113_283_807_3, 0.739_907_792_899_220_7),
            (10, 10, 0.691_502_892_181_239_2, 1.0),
        ] {
            let (l, h) = clopper_pearson(k, n, 0.95).unwrap();
            assert!(
                (l - lo).abs() <= 1e-9 * lo.max(1e-300) + 1e-15,
                "{k}/{n}: {l} vs {lo}"
            );
            assert!((h - hi).abs() <= 1e-9 * hi, "{k}/{n}: {h} vs {hi}");
        }
        // Sibling: the Wald interval k/n ± 1.96√(k(n−k)/n)/n is [0, 0] at k = 0.
        assert!(clopper_pearson(0, 200, 0.95).unwrap().1 > 0.01);
        assert!(clopper_pearson(3, 2, 0.95).is_err());
        assert!(clopper_pearson(1, 0, 0.95).is_err());
        assert!(clopper_pearson(1, 2, 1.0).is_err());
    }
}
