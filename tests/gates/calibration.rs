//! Gate 4 of issue 4 §4: the gate's false-positive rate is what it claims. On a correct
//! estimator its p-values over many seeds are Uniform(0, 1), so `P(p < α) = α` for
//! every α; the KS test (`stats::ks_uniform`) checks that, at the per-gate α of
//! [`super::budget`] (it is one of the binary's tests of a correct thing).
//!
//! Case: path tracing with BSDF sampling and the default roulette in the furnace
//! sphere (ρ = 0.5), radiance meter, `L = 2`. Each sample is `Le` times a sum of
//! bounded weights over a path whose length has a geometric tail, so the CLT holds well
//! at `N = 4096` (one batch) and the t test's p-value is uniform to within the KS test's
//! resolution at 1000 seeds (`D` ≈ 0.074 at this α, against an Edgeworth error of order
//! skewness/√N ≈ 0.01).
//!
//! Siblings (the same KS test on the same seeds must reject):
//! - a slightly biased estimator, `planted::PdfOffByFactor` with the pdf 0.2% too large
//!   (about two standard errors at N = 4096 under the default roulette, `q = min(1,
//!   β/0.1)` from bounce 1, whose σ is a fifth of the old rule's: 433 of 1000 p-values
//!   fall below 0.05; the 1% of the old rule's time is now rejected at every seed): its
//!   p-values pile up near 0;
//! - the right estimator judged by a wrong test: the t statistic with the variance
//!   underestimated by half (as a batch-means error that counted each batch twice), so
//!   its p-values are too small.

use super::budget::alpha;
use super::cases::furnace_sphere_cases;
use furnace::estimators::planted::PdfOffByFactor;
use furnace::estimators::{Estimator, PathTracer};
use furnace::gate::{check_estimator, GateConfig};
use furnace::runner::Plan;
use furnace::stats::{ks_uniform, two_sided_t_p_value, KsResult};

const SEEDS: u64 = 1000;
const SAMPLES: u64 = 4096;

/// The gate's p-value and its t statistic for each seed.
fn p_values(e: &dyn Estimator) -> Vec<(f64, f64, f64)> {
    let case = &furnace_sphere_cases()[1];
    (0..SEEDS)
        .map(|seed| {
            let config = GateConfig::new(Plan::new(0xCA11_B000 + seed, SAMPLES), alpha());
            let r = check_estimator(
                &case.scene,
                case.sensor.as_ref(),
                e,
                &case.expected,
                &config,
            )
            .unwrap();
            let t = &r.tests[0];
            (r.p_value, t.statistic, t.dof)
        })
        .collect()
}

fn ks(p: &[f64]) -> KsResult {
    ks_uniform(p).unwrap()
}

/// Tests of correct estimators at the per-gate α in this file: the one KS test of the
/// correct estimator's p-values (the planted sibling's is not of a correct one).
pub const GATES: usize = 1;

#[test]
fn p_values_of_a_correct_estimator_are_uniform_and_the_calibration_can_fail() {
    let a = alpha();
    let good = p_values(&PathTracer::bsdf());
    let p: Vec<f64> = good.iter().map(|x| x.0).collect();
    let uniform = ks(&p);
    let rejected = p.iter().filter(|&&x| x < 0.05).count();
    println!(
        "CALIBRATION | correct PT bsdf, {SEEDS} seeds × {SAMPLES} samples | KS D = {:.4}, p = {:.3e} (α = {a:.2e}) | {rejected} of {SEEDS} p-values < 0.05",
        uniform.statistic, uniform.p_value
    );
    assert!(
        uniform.p_value >= a,
        "the gate's p-values are not uniform: {uniform:?}"
    );

    let biased = p_values(&PdfOffByFactor::on(PathTracer::bsdf()).with_factor(1.002));
    let pb: Vec<f64> = biased.iter().map(|x| x.0).collect();
    let kb = ks(&pb);
    println!(
        "CALIBRATION | sibling PdfOffByFactor(1.002) | KS D = {:.4}, p = {:.3e} | {} of {SEEDS} p-values < 0.05",
        kb.statistic,
        kb.p_value,
        pb.iter().filter(|&&x| x < 0.05).count()
    );
    assert!(kb.p_value < a, "a 1% pdf error went unnoticed: {kb:?}");

    let wrong: Vec<f64> = good
        .iter()
        .map(|&(_, t, dof)| two_sided_t_p_value(t * 2f64.sqrt(), dof).unwrap())
        .collect();
    let kw = ks(&wrong);
    println!(
        "CALIBRATION | sibling: variance underestimated by half | KS D = {:.4}, p = {:.3e} | {} of {SEEDS} p-values < 0.05",
        kw.statistic,
        kw.p_value,
        wrong.iter().filter(|&&x| x < 0.05).count()
    );
    assert!(
        kw.p_value < a,
        "a test with half the variance passed calibration: {kw:?}"
    );
}
