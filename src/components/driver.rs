//! The one driver every component check runs through: draws from a [`Warp`], the
//! chi-square case on a [`Domain`] (Pearson 1900, via [`crate::stats::chi2_test`]), `∫ pdf`
//! over the support by composite Gauss–Legendre quadrature, and the returned pdf against
//! `pdf()`.

use super::report::RawCase;
use super::{relative_difference, Check, CheckKind, Domain, Verdict};
use crate::space::sample::Warp;
use crate::stats::{chi2_sf, chi2_test, Chi2Config, Chi2Error, Chi2Report};
use glam::{DVec2, DVec3};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// `n` uniform points of `[0, 1)²` from the stream `seed`.
pub(crate) fn uniforms(seed: u64, n: usize) -> impl Iterator<Item = DVec2> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..n).map(move |_| DVec2::new(rng.random(), rng.random()))
}

/// The warp's density in `dq₀ dq₁` at `q`.
pub(crate) fn pdf_in_q<W: Warp<Value = DVec3> + ?Sized>(
    warp: &W,
    domain: &Domain,
    q: [f64; 2],
) -> f64 {
    warp.pdf(&domain.point(q)) * domain.jacobian(q, warp.measure())
}

/// One chi-square case: the raw outcome, the draws that gave no value, and the
/// histogram when `keep` says it is wanted for a picture.
pub(crate) struct CaseRun {
    pub raw: RawCase,
    pub declined: usize,
    pub coordinates: Vec<[f64; 2]>,
}

/// Draws `samples` values and tests them against the pdf on `domain` at `alpha`.
pub(crate) fn run_case<W: Warp<Value = DVec3> + ?Sized>(
    warp: &W,
    domain: &Domain,
    samples: usize,
    seed: u64,
    alpha: f64,
) -> CaseRun {
    let (mut declined, mut impossible) = (0, 0);
    let coordinates: Vec<[f64; 2]> = uniforms(seed, samples)
        .filter_map(|u| {
            let s = warp.sample(u);
            declined += usize::from(s.is_none());
            s
        })
        .map(|s| {
            impossible += usize::from(warp.pdf(&s.value) == 0.0);
            domain.coordinates(s.value)
        })
        .collect();
    let config = Chi2Config {
        resolution: domain.resolution(),
        alpha,
        ..Chi2Config::default()
    };
    // Expected counts are N ∫_cell pdf over all N draws, declined ones included: a
    // sampler that may return no value has a sub-probability density (a declined draw
    // contributes 0 to an estimator f/p, unbiased only if p is the density over all draws).
    let scale = samples as f64 / coordinates.len().max(1) as f64;
    let result = chi2_test(&config, &domain.histogram(), &coordinates, |q| {
        scale * pdf_in_q(warp, domain, q)
    });
    let raw = match result {
        Ok(report) if declined == 0 => RawCase::Tested(report),
        Ok(report) => with_declined_bin(report, samples, declined, scale),
        Err(Chi2Error::NoSamples) => RawCase::Untestable {
            reason: format!("the sampler returned no value for any of {samples} draws"),
            fail: true,
        },
        Err(e @ Chi2Error::Pdf { .. }) => RawCase::Untestable {
            reason: format!("the pdf is invalid in the parameterisation (q₀, q₁): {e}"),
            fail: true,
        },
        Err(Chi2Error::TooFewBins(_)) if impossible > 0 => RawCase::Untestable {
            reason: format!(
                "{impossible} of {} samples landed where pdf() is 0",
                coordinates.len()
            ),
            fail: true,
        },
        Err(Chi2Error::TooFewBins(k)) => RawCase::Untestable {
            reason: format!(
                "only {k} bin(s) of expected count ≥ 5 after pooling: more samples than {} (or a coarser histogram) would settle it",
                coordinates.len()
            ),
            fail: false,
        },
        Err(e @ Chi2Error::TooManyBins(_)) => RawCase::Untestable {
            reason: format!("{e}; a coarser resolution than {:?} would settle it", domain.resolution()),
            fail: false,
        },
        Err(e) => RawCase::Untestable {
            reason: e.to_string(),
            fail: true,
        },
    };
    CaseRun {
        raw,
        declined,
        coordinates,
    }
}

/// The chi-square with the declined draws as one more bin of the partition of the `N`
/// draws: `E = N (1 − ∫ pdf)`, `X² += (D − E)²/E`, one more degree of freedom (Pearson's
/// statistic over a multinomial partition).
fn with_declined_bin(mut report: Chi2Report, draws: usize, declined: usize, scale: f64) -> RawCase {
    let n = draws as f64;
    report.pdf_integral /= scale;
    let expected = n * (1.0 - report.pdf_integral);
    let d = declined as f64;
    if expected.is_nan() || expected <= 0.0 {
        return RawCase::Untestable {
            reason: format!(
                "{declined} of {draws} draws gave no value while the pdf integrates to {:.6} over the histogram: a pdf that accounts for every draw leaves none to decline",
                report.pdf_integral
            ),
            fail: true,
        };
    }
    report.statistic += (d - expected) * (d - expected) / expected;
    report.dof += 1;
    match chi2_sf(report.statistic, report.dof as f64) {
        Ok(p) => {
            report.p_value = p;
            report.passed = p >= report.alpha
                && report.outside_domain == 0
                && report.zero_expected_hit.is_none();
            RawCase::Tested(report)
        }
        Err(e) => RawCase::Untestable {
            reason: e.to_string(),
            fail: false,
        },
    }
}

/// `∫ pdf` over the domain's support by a composite Gauss–Legendre rule (8 panels of 16
/// nodes per axis: exact to rounding for polynomial densities of degree ≤ 31).
pub(crate) fn pdf_integral<W: Warp<Value = DVec3> + ?Sized>(warp: &W, domain: &Domain) -> f64 {
    let s = domain.support();
    super::quadrature::Rule::new(16, 8).integrate_2d(s.x, s.y, |q| pdf_in_q(warp, domain, q))
}

/// The normalisation [`Check`] from the integral.
pub(crate) fn normalisation_check(integral: f64, tolerance: f64, over: &str) -> Check {
    let ok = (integral - 1.0).abs() <= tolerance;
    Check {
        kind: CheckKind::Normalisation,
        verdict: if ok { Verdict::Pass } else { Verdict::Fail },
        detail: format!(
            "∫ pdf = {integral:.10} over {over} (|∫ pdf − 1| {} tolerance {tolerance:e}){}",
            if ok { "≤" } else { ">" },
            if ok {
                ""
            } else {
                "; the pdf is off by a factor, or misses part of the domain"
            }
        ),
        p_value: None,
        alpha: None,
        figure: Some(integral),
    }
}

/// A sampler that declined `declined` of `draws` draws has a sub-probability density:
/// `∫ pdf` is then `P(value)`, not 1, and the chi-square's declined bin tests it, so a
/// normalisation "failure" is not applicable.
pub(crate) fn allow_sub_probability(check: &mut Check, declined: usize, draws: usize) {
    if declined > 0 && check.verdict == Verdict::Fail {
        let fraction = declined as f64 / draws as f64;
        check.verdict = Verdict::NotApplicable;
        check.detail = format!(
            "∫ pdf = {:.10}, not 1, but the sampler declined {declined} of {draws} draws: a sub-density integrates to P(value) (observed 1 − {fraction:.6} = {:.6}), which the chi-square tests with the declined draws as one more bin",
            check.figure.unwrap_or(f64::NAN),
            1.0 - fraction
        );
    }
}

/// The pdf-consistency [`Check`]: the largest relative difference of the returned pdf
/// from `pdf()` over `draws` draws of the stream `seed`.
pub(crate) fn consistency_check<W: Warp<Value = DVec3> + ?Sized>(
    warp: &W,
    draws: usize,
    seed: u64,
    tolerance: f64,
) -> Check {
    let mut worst: Option<(f64, DVec2, DVec3, f64, f64)> = None;
    for u in uniforms(seed, draws) {
        let Some(s) = warp.sample(u) else { continue };
        let p = warp.pdf(&s.value);
        let mut d = relative_difference(s.pdf, p);
        if !d.is_finite() || s.pdf.is_nan() || s.pdf < 0.0 {
            d = f64::INFINITY;
        }
        if worst.is_none_or(|w| d > w.0) {
            worst = Some((d, u, s.value, s.pdf, p));
        }
    }
    let (verdict, detail, figure) = match worst {
        None => (
            Verdict::Inconclusive,
            format!("the sampler returned no value for any of {draws} draws: nothing to compare"),
            None,
        ),
        Some((d, u, v, returned, evaluated)) => {
            let ok = d <= tolerance;
            (
                if ok { Verdict::Pass } else { Verdict::Fail },
                format!(
                    "largest relative difference of the returned pdf from pdf() over {draws} draws: {d:.3e} ({} tolerance {tolerance:e}){}",
                    if ok { "≤" } else { ">" },
                    if ok {
                        String::new()
                    } else {
                        format!(
                            "; at u = ({:.4}, {:.4}), value ({:.4}, {:.4}, {:.4}): returned {returned:.6e}, pdf() {evaluated:.6e} (ratio {:.4})",
                            u.x, u.y, v.x, v.y, v.z, returned / evaluated
                        )
                    }
                ),
                Some(d),
            )
        }
    };
    Check {
        kind: CheckKind::PdfConsistency,
        verdict,
        detail,
        p_value: None,
        alpha: None,
        figure,
    }
}
