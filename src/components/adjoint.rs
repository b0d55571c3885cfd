//! `⟨K f, g⟩ = ⟨f, K* g⟩` at one point (the note's adjoint; Veach 1997, §3.7 and ch. 5):
//! `⟨K f, g⟩` by radiance-mode sampling and `⟨f, K* g⟩` by importance-mode sampling with
//! the BSDF's own adjoint kernel, compared by Welch's test.

use super::{Check, CheckKind, Verdict};
use crate::scene::bsdf::{Bsdf, Transport};
use crate::space::sample::sample_cosine_hemisphere;
use crate::stats::{welch_t_test, Accumulator, WelchResult};
use glam::{DVec2, DVec3};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::PI;

/// `f(ω) = |cos θ| e^{1.5 ω·a}` and `g(ω) = |cos θ| e^{1.5 ω·b}`: smooth test functions that
/// vanish at the horizon (so that a shading normal's `1/|cos θ|` keeps finite variance).
fn test_functions() -> (impl Fn(DVec3) -> f64, impl Fn(DVec3) -> f64) {
    let a = DVec3::new(0.8, 0.2, 0.5).normalize();
    let b = DVec3::new(-0.7, 0.4, 0.6).normalize();
    (
        move |w: DVec3| w.z.abs() * (1.5 * w.dot(a)).exp(),
        move |w: DVec3| w.z.abs() * (1.5 * w.dot(b)).exp(),
    )
}

/// A direction uniform in projected solid angle over the sphere (density `1/(2π)` in σ⊥).
fn fixed_direction(rng: &mut Pcg64) -> DVec3 {
    let mut w = sample_cosine_hemisphere(DVec2::new(rng.random(), rng.random()));
    if rng.random::<bool>() {
        w.z = -w.z;
    }
    w
}

/// `⟨K f, g⟩` by radiance-mode sampling (`ωo` fixed, `ωi` sampled, weight value/pdf)
/// against `⟨f, K* g⟩` by importance-mode sampling with the adjoint kernel
/// `f_s*(ωo → ωi) = eval_adjoint(ωo, ωi)`, `n` independent samples each, Welch's test.
pub(crate) fn adjointness<B: Bsdf + ?Sized>(
    bsdf: &B,
    n: usize,
    seeds: [u64; 2],
) -> (WelchResult, [f64; 2]) {
    let (f, g) = test_functions();
    let mut k_side = Accumulator::new();
    let mut rng = Pcg64::seed_from_u64(seeds[0]);
    for _ in 0..n {
        let wo = fixed_direction(&mut rng);
        let u = DVec2::new(rng.random(), rng.random());
        let x = match bsdf.sample(wo, u, Transport::Radiance) {
            Some(s) if s.pdf > 0.0 => g(wo) * f(s.direction) * s.value / s.pdf * 2.0 * PI,
            _ => 0.0,
        };
        k_side.push(x);
    }
    let mut adjoint_side = Accumulator::new();
    let mut rng = Pcg64::seed_from_u64(seeds[1]);
    for _ in 0..n {
        let wi = fixed_direction(&mut rng);
        let u = DVec2::new(rng.random(), rng.random());
        let x = match bsdf.sample(wi, u, Transport::Importance) {
            Some(s) if s.pdf > 0.0 => {
                f(wi) * g(s.direction) * bsdf.eval_adjoint(s.direction, wi) / s.pdf * 2.0 * PI
            }
            _ => 0.0,
        };
        adjoint_side.push(x);
    }
    let means = [k_side.mean(), adjoint_side.mean()];
    let welch = welch_t_test(&k_side, &adjoint_side, 0.5).expect("n ≥ 2 samples per side, α = 0.5");
    (welch, means)
}

/// The adjointness [`Check`] from its test and its Holm-adjusted p-value.
pub(crate) fn adjointness_check(
    welch: &WelchResult,
    means: [f64; 2],
    adjusted_p: f64,
    alpha: f64,
) -> Check {
    let ok = adjusted_p > alpha && welch.non_finite == 0;
    let mut detail = format!(
        "⟨K f, g⟩ = {:.6} (radiance mode, f_s) vs ⟨f, K* g⟩ = {:.6} (importance mode, eval_adjoint): difference {:+.3e} ± {:.2e}, t = {:.2}, p = {:.2e} (adjusted {adjusted_p:.2e}) {} α = {alpha:e}",
        means[0],
        means[1],
        welch.difference,
        welch.std_error,
        welch.statistic,
        welch.p_value,
        if ok { ">" } else { "≤" }
    );
    if !ok {
        detail.push_str(
            "; K* is not the adjoint of K: eval_adjoint(ωo, ωi) must be f_s(ωi → ωo) (for shading normals, f_s times |ωo·n_s| |ωi·n_g| / (|ωo·n_g| |ωi·n_s|), Veach 1997 §5.3), and both modes must sample their own integrals",
        );
    }
    Check {
        kind: CheckKind::Adjointness,
        verdict: if ok { Verdict::Pass } else { Verdict::Fail },
        detail,
        p_value: Some(adjusted_p),
        alpha: Some(alpha),
        figure: Some(welch.difference),
    }
}
