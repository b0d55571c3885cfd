//! Power of the two-sided one-sample test, and the sample count a given power needs.
//!
//! For a true shift `δ` of the mean and standard error `s = σ/√N`, the two-sided level-α
//! z test rejects with probability `Φ(δ/s − z) + Φ(−δ/s − z)`, `z = Φ⁻¹(1 − α/2)`; the
//! count that reaches power `1 − β` is `N = ((z + Φ⁻¹(1 − β)) σ/δ)²` (Cohen 1988, §12;
//! any text on sample-size planning).
//!
//! Against a *relative* bias `b` of a measurement `I`: shift `δ = b|I|`. The achieved
//! power, the resolution (the smallest `b` detected with power `P`) and the samples for
//! power `P` solve `Φ(d − z) + Φ(−d − z) = P` for the shift `d` in standard errors
//! ([`detectable_shift`]; both tails kept, so it is exact for the z test). Normal
//! approximation: the t test with `n − 1` degrees of freedom has the z test's power up to
//! `O(1/n)`, a little less for small `n` (its critical value is larger).

use super::dist::{normal_cdf, normal_isf, normal_quantile};
use super::error::{check_alpha, StatsError};

/// The probability that a two-sided level-`alpha` test of the mean rejects when the mean is
/// off by `shift` and the estimate's standard error is `std_error`.
pub fn power(shift: f64, std_error: f64, alpha: f64) -> Result<f64, StatsError> {
    let z = normal_isf(0.5 * alpha)?;
    let d = shift.abs() / std_error;
    Ok(normal_cdf(d - z) + normal_cdf(-d - z))
}

/// The sample count at which a two-sided level-`alpha` test detects a relative bias
/// `relative_shift` of the mean with probability `power`, for an estimator whose
/// per-sample standard deviation is `relative_std_dev` times its mean.
pub fn samples_to_detect(
    relative_shift: f64,
    relative_std_dev: f64,
    alpha: f64,
    power: f64,
) -> Result<u64, StatsError> {
    let z = normal_isf(0.5 * alpha)? + normal_isf(1.0 - power)?;
    let n = (z * relative_std_dev / relative_shift).powi(2);
    Ok(n.ceil().max(2.0) as u64)
}

fn check_power_target(power: f64, alpha: f64) -> Result<(), StatsError> {
    if power > alpha && power < 1.0 {
        Ok(())
    } else {
        Err(StatsError::OutOfRange {
            what: "power",
            value: power,
            range: "(α, 1)",
        })
    }
}

fn check_positive(what: &'static str, value: f64) -> Result<(), StatsError> {
    if !value.is_finite() {
        Err(StatsError::NotFinite { what, value })
    } else if value <= 0.0 {
        Err(StatsError::NotPositive { what, value })
    } else {
        Ok(())
    }
}

/// `|I|`, refusing 0 (a relative bias of 0 is 0: no multiplicative bug can be seen).
fn magnitude(expected: f64) -> Result<f64, StatsError> {
    if !expected.is_finite() {
        return Err(StatsError::NotFinite {
            what: "expected value",
            value: expected,
        });
    }
    if expected == 0.0 {
        return Err(StatsError::Degenerate(
            "expected value 0: a relative bias of it is 0, so no multiplicative bias is detectable",
        ));
    }
    Ok(expected.abs())
}

/// The shift `d` (in standard errors) that the two-sided level-`alpha` z test detects with
/// probability `power`: the root of `Φ(d − z) + Φ(−d − z) = P`, `z = Φ⁻¹(1 − α/2)`, found by
/// bisection on `[0, z + Φ⁻¹(P)]` (the left side is increasing in `d ≥ 0`, equals α at 0).
/// `power ∈ (α, 1)`.
pub fn detectable_shift(alpha: f64, power: f64) -> Result<f64, StatsError> {
    check_alpha(alpha)?;
    check_power_target(power, alpha)?;
    let z = normal_isf(0.5 * alpha)?;
    let f = |d: f64| normal_cdf(d - z) + normal_cdf(-d - z) - power;
    let (mut lo, mut hi) = (0.0f64, (z + normal_quantile(power)?).max(0.0) + 1e-9);
    while f(hi) < 0.0 {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-15 * hi {
            break;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Achieved power of the two-sided level-`alpha` test of `H₀: E = expected` against a true
/// mean `expected·(1 + relative_bias)`, for an estimate with standard error `std_error`:
/// `Φ(d − z) + Φ(−d − z)`, `d = |b·I|/s` (normal approximation).
pub fn achieved_power(
    relative_bias: f64,
    std_error: f64,
    expected: f64,
    alpha: f64,
) -> Result<f64, StatsError> {
    check_alpha(alpha)?;
    check_positive("standard error", std_error)?;
    check_positive("relative bias", relative_bias.abs())?;
    power(relative_bias * magnitude(expected)?, std_error, alpha)
}

/// Resolution: the smallest relative bias `b = d·s/|I|` that the two-sided level-`alpha`
/// test detects with probability `power`, `d` from [`detectable_shift`].
pub fn resolution(
    std_error: f64,
    expected: f64,
    alpha: f64,
    power: f64,
) -> Result<f64, StatsError> {
    check_positive("standard error", std_error)?;
    let i = magnitude(expected)?;
    Ok(detectable_shift(alpha, power)? * std_error / i)
}

/// Samples for power `power` at relative bias `relative_bias`, from the per-sample
/// standard deviation `std_dev` (the estimate's `s·√N`): `N = (d σ / (b|I|))²`, rounded up
/// (at least 2).
pub fn samples_for_power(
    relative_bias: f64,
    std_dev: f64,
    expected: f64,
    alpha: f64,
    power: f64,
) -> Result<f64, StatsError> {
    check_positive("relative bias", relative_bias.abs())?;
    check_positive("standard deviation", std_dev)?;
    let i = magnitude(expected)?;
    let d = detectable_shift(alpha, power)?;
    Ok((d * std_dev / (relative_bias.abs() * i))
        .powi(2)
        .ceil()
        .max(2.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_planned_count_reaches_the_planned_power() {
        let (shift, sd, alpha) = (0.005, 1.3, 1e-4);
        let n = samples_to_detect(shift, sd, alpha, 0.99).unwrap();
        let p = power(shift, sd / (n as f64).sqrt(), alpha).unwrap();
        assert!((0.99..0.9901).contains(&p), "power {p} at N = {n}");
        // One percent fewer samples fall short of the planned power.
        let fewer = n as f64 * 0.99;
        assert!(power(shift, sd / fewer.sqrt(), alpha).unwrap() < 0.99);
    }

    #[test]
    fn no_shift_rejects_at_the_level() {
        let p = power(0.0, 1.0, 1e-4).unwrap();
        assert!((p - 1e-4).abs() < 1e-15, "{p}");
    }

    #[test]
    fn detectable_shift_matches_scipy() {
        // scipy 1.17: brentq(lambda d: norm.cdf(d − z) + norm.cdf(−d − z) − P, 0, 50).
        for (alpha, p, want) in [
            (1e-4, 0.9, 5.172_143_451_957_694_5),
            (0.05, 0.9, 3.241_514_986_806_441_5),
            (0.05, 0.06, 0.294_593_625_770_248_3),
            (1e-8, 0.99, 8.057_076_742_277_133),
            (0.05, 0.5, 1.959_852_920_520_314_1),
        ] {
            let d = detectable_shift(alpha, p).unwrap();
            assert!(
                (d - want).abs() < 1e-12 * want,
                "{alpha} {p}: {d} vs {want}"
            );
            // Round trip through the power.
            assert!((power(d, 1.0, alpha).unwrap() - p).abs() < 1e-13);
        }
        // Sibling: the one-tail approximation z + Φ⁻¹(P) is off where the other tail
        // matters (P near α), so keeping both tails is measurable.
        let one_tail = normal_isf(0.025).unwrap() + normal_quantile(0.06).unwrap();
        assert!(
            (one_tail - 0.294_593_625_770_248_3).abs() > 0.1,
            "{one_tail}"
        );
    }

    #[test]
    fn power_resolution_and_samples_match_scipy() {
        // norm.cdf(d − z) + norm.cdf(−d − z) with d = 0.005·1.885/0.003, α = 1e-4.
        let p = achieved_power(0.005, 0.003, 1.885, 1e-4).unwrap();
        assert!((p - 0.226_951_139_363_665_84).abs() < 1e-12, "{p}");
        let p = achieved_power(-0.01, 0.004, -2.0, 0.05).unwrap();
        assert!((p - 0.998_817_250_703_504_4).abs() < 1e-12, "{p}");
        // (d·1.3/(0.005·0.8))², d = 5.1721434519576945.
        let n = samples_for_power(0.005, 1.3, 0.8, 1e-4, 0.9).unwrap();
        assert_eq!(n, 2_825_582.0);
        // The resolution at that N is the planned bias, and the power there is P.
        let se = 1.3 / n.sqrt();
        let b = resolution(se, 0.8, 1e-4, 0.9).unwrap();
        assert!(b <= 0.005 && b > 0.005 * (1.0 - 1e-6), "{b}");
        assert!((achieved_power(b, se, 0.8, 1e-4).unwrap() - 0.9).abs() < 1e-12);
        // Sibling: at a quarter of the samples the resolution is twice as coarse and the
        // power at 0.5 % is far below 0.9.
        let se4 = 1.3 / (n / 4.0).sqrt();
        assert!((resolution(se4, 0.8, 1e-4, 0.9).unwrap() / b - 2.0).abs() < 1e-9);
        assert!(achieved_power(0.005, se4, 0.8, 1e-4).unwrap() < 0.3);
    }

    #[test]
    fn bad_power_input_names_the_parameter() {
        let e = resolution(0.1, 0.0, 1e-4, 0.9).unwrap_err().to_string();
        assert!(e.contains("expected value 0"), "{e}");
        let e = detectable_shift(1e-4, 1.0).unwrap_err().to_string();
        assert_eq!(e, "power = 1 is out of range: allowed (α, 1)");
        assert!(detectable_shift(0.05, 0.04).is_err());
        assert!(achieved_power(0.01, 0.0, 1.0, 0.05)
            .unwrap_err()
            .to_string()
            .contains("standard error"));
        assert!(samples_for_power(0.0, 1.0, 1.0, 0.05, 0.9).is_err());
        assert!(achieved_power(0.01, 1.0, f64::NAN, 0.05).is_err());
    }
}
