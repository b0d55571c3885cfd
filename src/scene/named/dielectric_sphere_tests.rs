//! The glass ball in the furnace by an independent route: a Neumann iteration of the
//! transport equation reduced by symmetry (a centred ball: the wall's radiance is uniform,
//! the radiance about the ball depends only on the incidence angle), with a Fresnel
//! reflectance written from Fresnel's angle forms `r_s = −sin(θ₁ − θ₂)/sin(θ₁ + θ₂)`,
//! `r_p = tan(θ₁ − θ₂)/tan(θ₁ + θ₂)` (Born & Wolf §1.5.2), not from the BSDF's code.
//!
//! From a wall point a direction at angle `ψ` from the centre direction hits the ball
//! (`ψ < α`, `sin α = a/R`) at incidence `θ₁`, `sin θ₁ = (R/a) sin ψ`, and refracts to
//! `θ₂`, `sin θ₂ = sin θ₁/n`; inside, the chord meets the surface at `θ₂` again. With
//! `W` the wall's radiance, `A(ψ)` the radiance leaving the ball towards the wall and
//! `B(ψ)` the radiance along the glass chord, one bounce of `L = Le + K G L` is
//! `W ← Le + (ρ/π) E`, `E = π W + 2π ∫₀^α (A − W) cos ψ sin ψ dψ`,
//! `A ← F W + (1 − F) B/n²`, `B ← F B + n² (1 − F) W`.
//! Started from 0 its iterates are the partial sums of the Neumann series.

use super::*;
use crate::scene::error::SceneResult;
use crate::scene::SurfacePoint;
use glam::DVec3;
use std::f64::consts::PI;

fn fresnel_by_angles(t1: f64, t2: f64) -> f64 {
    if t1 == 0.0 {
        return 0.0; // replaced by the normal-incidence value below where it matters
    }
    let rs = -(t1 - t2).sin() / (t1 + t2).sin();
    let rp = (t1 - t2).tan() / (t1 + t2).tan();
    0.5 * (rs * rs + rp * rp)
}

#[test]
fn neumann_iteration_confirms_the_closed_forms() {
    let (radius, le, rho, a, n) = (1.0, 1.3, 0.6, 0.45, 1.5);
    let scene = dielectric_sphere_in_furnace(radius, le, rho, DVec3::ZERO, a, n).unwrap();
    let m = 4000;
    let alpha = (a / radius).asin();
    let dpsi = alpha / m as f64;
    let psi: Vec<f64> = (0..m).map(|i| (i as f64 + 0.5) * dpsi).collect();
    let fres: Vec<f64> = psi
        .iter()
        .map(|&p| {
            let t1 = ((radius / a) * p.sin()).min(1.0).asin();
            let t2 = (t1.sin() / n).asin();
            fresnel_by_angles(t1, t2)
        })
        .collect();
    let (mut w, mut aa, mut bb) = (0.0, vec![0.0; m], vec![0.0; m]);
    for _ in 0..400 {
        let e = PI * w
            + 2.0
                * PI
                * (0..m)
                    .map(|i| (aa[i] - w) * psi[i].cos() * psi[i].sin() * dpsi)
                    .sum::<f64>();
        let new_a: Vec<f64> = (0..m)
            .map(|i| fres[i] * w + (1.0 - fres[i]) * bb[i] / (n * n))
            .collect();
        let new_b: Vec<f64> = (0..m)
            .map(|i| fres[i] * bb[i] + n * n * (1.0 - fres[i]) * w)
            .collect();
        w = le + rho / PI * e;
        aa = new_a;
        bb = new_b;
    }
    let l_inf = le / (1.0 - rho);
    assert!((scene.air_radiance() - l_inf).abs() < 1e-15);
    assert!((w - l_inf).abs() < 1e-9 * l_inf, "wall {w} vs {l_inf}");
    for i in (0..m).step_by(97) {
        assert!(
            (aa[i] - l_inf).abs() < 1e-9 * l_inf,
            "A({}) = {}",
            psi[i],
            aa[i]
        );
        assert!(
            (bb[i] - n * n * l_inf).abs() < 1e-9 * n * n * l_inf,
            "B = {}",
            bb[i]
        );
    }
    assert!((scene.glass_radiance() - n * n * l_inf).abs() < 1e-12);
    // Irradiance on the glass side: 2π (R/(a n))² ∫ B sin ψ cos ψ dψ (sin²θ₂ = (R/(a n))² sin²ψ).
    let e_in = 2.0
        * PI
        * (radius / (a * n)).powi(2)
        * (0..m)
            .map(|i| bb[i] * psi[i].sin() * psi[i].cos() * dpsi)
            .sum::<f64>();
    let x = scene.scene().surface_point(BALL, DVec3::new(0.0, 0.0, a));
    let closed = scene.irradiance(&x).unwrap();
    assert!((e_in - closed).abs() < 1e-6 * closed, "{e_in} vs {closed}");
    // Sibling: glass radiance without the η² (the planted bugs' answer) is far off.
    assert!((bb[0] - l_inf).abs() > 0.5 * l_inf);
}

#[test]
fn closed_forms_by_side_and_chord() {
    let s =
        dielectric_sphere_in_furnace(2.0, 1.0, 0.5, DVec3::new(0.2, 0.0, 0.0), 0.8, 1.5).unwrap();
    let wall = s.scene().surface_point(WALL, DVec3::new(0.0, 0.0, 2.0));
    assert_eq!(s.radiance(&wall, DVec3::new(0.1, 0.0, -1.0)), Some(2.0));
    let top = s.scene().surface_point(BALL, DVec3::new(0.2, 0.0, 0.8));
    // Out into the air.
    assert_eq!(
        s.radiance(&top, DVec3::new(0.3, 0.0, 1.0).normalize()),
        Some(2.0)
    );
    // Into the glass along a chord through the centre, and along a trapped chord.
    assert_eq!(s.radiance(&top, -DVec3::Z), Some(4.5));
    let grazing = DVec3::new(1.0, 0.0, -0.1).normalize();
    assert!(s.trapped(top.point, grazing));
    assert_eq!(s.radiance(&top, grazing), Some(0.0));
    assert!(s.scene().features().delta_bsdfs && s.scene().features().occlusion);
    let ball = s.scene().primitive(BALL);
    assert!(ball.bsdf.is_delta());
    let _: &SurfacePoint = &top;
    // Sibling: the plain furnace has no delta BSDF.
    let f = furnace_sphere(1.0, 1.0, 0.5).unwrap();
    assert!(!f.scene().features().delta_bsdfs);
}

#[test]
fn bad_parameters_name_themselves() {
    let e = |r: SceneResult<DielectricSphereInFurnace>| r.unwrap_err().to_string();
    let c = DVec3::ZERO;
    assert!(
        e(dielectric_sphere_in_furnace(1.0, 1.0, 0.5, c, 0.5, 0.0)).contains("refractive index n")
    );
    assert!(e(dielectric_sphere_in_furnace(
        1.0,
        1.0,
        0.5,
        c,
        0.5,
        f64::NAN
    ))
    .contains("refractive index n"));
    assert!(e(dielectric_sphere_in_furnace(1.0, 1.0, 0.5, c, -0.5, 1.5)).contains("ball radius a"));
    assert!(e(dielectric_sphere_in_furnace(
        1.0,
        1.0,
        0.5,
        DVec3::X * 0.6,
        0.5,
        1.5
    ))
    .contains("inside the furnace"));
    assert!(e(dielectric_sphere_in_furnace(1.0, 1.0, 1.0, c, 0.5, 1.5)).contains("albedo ρ"));
    assert!(dielectric_sphere_in_furnace(1.0, 1.0, 0.5, c, 0.5, 1.5).is_ok());
}
