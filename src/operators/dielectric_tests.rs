//! Adjointness of `K` with the smooth dielectric (α = 1e-4, fixed seeds, as in
//! `adjointness_tests`): `⟨K f, g⟩ = ⟨f, K* g⟩` where `K*` scatters with the importance
//! masses (refraction `1 − F`) and `K` with the radiance masses (`(η_o/η_i)² (1 − F)`).
//! The change of variables `dσ⊥(ωo) = (η_i/η_o)² dσ⊥(ωi)` of a refraction turns one into
//! the other (Veach 1997, §5.2). Sibling: `K` in place of `K*` (the radiance factor
//! carried into the adjoint) is rejected at the same budget, for `η = 1.5` and `1/1.5`.

use super::test_support::*;
use super::*;
use crate::scene::bsdf::SmoothDielectric;
use glam::DVec3;

const N: usize = 100_000;

fn pairs() -> Vec<(TestFunction, TestFunction)> {
    vec![
        (
            test_function(DVec3::new(2.0, 1.0, 0.5), DVec3::new(0.3, -0.5, 0.4), 1),
            test_function(DVec3::new(-1.0, 3.0, 1.0), DVec3::new(0.1, 0.2, 0.9), 4),
        ),
        (
            test_function(DVec3::new(0.0, 0.5, 4.0), DVec3::new(0.0, 0.0, -0.8), 3),
            test_function(DVec3::new(1.5, -2.0, 0.0), DVec3::new(-0.7, 0.1, -0.2), 1),
        ),
    ]
}

#[test]
fn k_adjoint_holds_for_the_dielectric() {
    for eta in [1.5, 1.0 / 1.5] {
        let scene = scene_with(SmoothDielectric::new(eta).unwrap());
        let sampler = RaySampler::new(&scene, Sides::Both);
        for (i, (f, h)) in pairs().iter().enumerate() {
            let c = compare_inner_products(
                sampler,
                (&k(&scene, f), h),
                (f, &k_adjoint(&scene, h)),
                N,
                400 + i as u64,
            );
            assert_equal(
                &format!("dielectric η {eta:.3}, pair {i}: ⟨Kf, g⟩ = ⟨f, K*g⟩"),
                &c,
            );
        }
    }
}

#[test]
fn k_in_place_of_k_adjoint_is_rejected_for_the_dielectric() {
    for eta in [1.5, 1.0 / 1.5] {
        let scene = scene_with(SmoothDielectric::new(eta).unwrap());
        let sampler = RaySampler::new(&scene, Sides::Both);
        for (i, (f, h)) in pairs().iter().enumerate() {
            let c = compare_inner_products(
                sampler,
                (&k(&scene, f), h),
                (f, &k(&scene, h)),
                N,
                400 + i as u64,
            );
            assert_rejected(
                &format!("dielectric η {eta:.3}, pair {i}: ⟨Kf, g⟩ vs ⟨f, Kg⟩"),
                &c,
            );
        }
    }
}
