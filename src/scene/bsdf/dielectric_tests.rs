//! The smooth dielectric against independent derivations: Fresnel's own angle forms of
//! the amplitude coefficients (Born & Wolf §1.5.2, eqs. 21a–b) for `F`, and the
//! transmitted power `T` from the transmission amplitudes for `F + T = 1`; Snell's law
//! and reversibility of the refracted direction; the masses of both transport modes and
//! generalised reciprocity `f_s(ωi → ωo)/η_o² = f_s(ωo → ωi)/η_i²` (Veach 1997, eq. 5.13).
//! Deterministic: every check is an identity to rounding.

use super::*;
use glam::{DVec2, DVec3};

fn dir(mu: f64, phi: f64) -> DVec3 {
    let s = (1.0 - mu * mu).max(0.0).sqrt();
    DVec3::new(s * phi.cos(), s * phi.sin(), mu)
}

/// `F` and `T` from the angle forms `r_s = −sin(θi − θt)/sin(θi + θt)`,
/// `r_p = tan(θi − θt)/tan(θi + θt)`, `t_s = 2 sin θt cos θi / sin(θi + θt)`,
/// `t_p = t_s / cos(θi − θt)`, `T = (η cos θt / cos θi) (t_s² + t_p²)/2`.
fn fresnel_by_angles(theta_i: f64, eta: f64) -> (f64, f64) {
    let theta_t = (theta_i.sin() / eta).asin();
    let (d, s) = (theta_i - theta_t, theta_i + theta_t);
    let rs = -d.sin() / s.sin();
    let rp = d.tan() / s.tan();
    let ts = 2.0 * theta_t.sin() * theta_i.cos() / s.sin();
    let tp = ts / d.cos();
    let t = eta * theta_t.cos() / theta_i.cos() * 0.5 * (ts * ts + tp * tp);
    (0.5 * (rs * rs + rp * rp), t)
}

#[test]
fn fresnel_matches_the_angle_forms_and_conserves_energy() {
    for eta in [1.33f64, 1.5, 2.4, 1.0 / 1.5, 1.0 / 1.33] {
        let critical = if eta < 1.0 { eta.asin() } else { 1.5 };
        for k in 1..60 {
            let theta_i = critical * k as f64 / 60.0;
            let (r, t) = fresnel_by_angles(theta_i, eta);
            let cos_t = (1.0 - (theta_i.sin() / eta).powi(2)).sqrt();
            let f = fresnel_dielectric(theta_i.cos(), cos_t, eta);
            assert!((f - r).abs() < 1e-12, "η {eta}, θ {theta_i}: {f} vs {r}");
            assert!(
                (r + t - 1.0).abs() < 1e-12,
                "η {eta}, θ {theta_i}: R + T = {}",
                r + t
            );
        }
    }
    // Normal incidence: ((η − 1)/(η + 1))², 0.04 for glass.
    assert!((fresnel_dielectric(1.0, 1.0, 1.5) - 0.04).abs() < 1e-15);
    // Swapping the two cosines swaps |r_s| and |r_p|: the unpolarised F is unchanged, so
    // "the cosine on the wrong side" can only mean the index on the wrong side.
    let (ci, ct) = (1.0f64.cos(), (1.0 - (1.0f64.sin() / 1.5).powi(2)).sqrt());
    assert!((fresnel_dielectric(ct, ci, 1.5) - fresnel_dielectric(ci, ct, 1.5)).abs() < 1e-12);
    // Sibling: from the dense side (cos θ = ct, relative index 1/η), evaluating F as
    // if that cosine were on the thin side (index η) gives another number.
    let right = fresnel_dielectric(ct, ci, 1.0 / 1.5);
    let ct2 = (1.0 - (1.0 - ct * ct) / (1.5 * 1.5)).sqrt();
    let wrong = fresnel_dielectric(ct, ct2, 1.5);
    assert!((right - wrong).abs() > 1e-2, "{right} vs {wrong}");
}

#[test]
fn snell_reversibility_and_total_internal_reflection() {
    let d = SmoothDielectric::new(1.5).unwrap();
    for given in [
        dir(0.9, 0.3),
        dir(0.2, 2.0),
        dir(-0.95, 4.0),
        dir(-0.8, 1.0),
    ] {
        let i = d.interface(given).unwrap();
        let t = i.refracted.unwrap();
        assert!((t.length() - 1.0).abs() < 1e-14);
        assert!(t.z * given.z < 0.0, "refraction crosses the surface");
        // η_given sin θ_given = η_other sin θ_other.
        let sin_g = (1.0 - given.z * given.z).sqrt();
        let sin_t = (1.0 - t.z * t.z).sqrt();
        assert!((sin_g - i.relative_eta * sin_t).abs() < 1e-14);
        let back = d.interface(t).unwrap();
        assert!((back.refracted.unwrap() - given).length() < 1e-14);
        assert!((back.reflectance - i.reflectance).abs() < 1e-14);
        assert_eq!(i.reflected, DVec3::new(-given.x, -given.y, given.z));
    }
    // From the dense side (−z for η = 1.5) beyond the critical angle sin θc = 1/η.
    let tir = d.interface(dir(-0.5, 0.7)).unwrap();
    assert_eq!(tir.reflectance, 1.0);
    assert!(tir.refracted.is_none());
    for mode in [Transport::Radiance, Transport::Importance] {
        for ux in [0.0, 0.5, 0.999] {
            let s = d.sample(dir(-0.5, 0.7), DVec2::new(ux, 0.2), mode).unwrap();
            assert!(s.delta && s.direction.z < 0.0);
            assert_eq!(s.value / s.pdf, 1.0, "TIR keeps everything");
        }
    }
    // Sibling: just inside the critical angle it refracts.
    let mu = (1.0 - 1.0 / (1.5f64 * 1.5)).sqrt() + 1e-3;
    assert!(d.interface(dir(-mu, 0.0)).unwrap().refracted.is_some());
}

#[test]
fn radiance_carries_eta_squared_and_importance_does_not() {
    let d = SmoothDielectric::new(1.5).unwrap();
    for given in [dir(0.9, 0.3), dir(0.3, 2.0), dir(-0.9, 4.0)] {
        let i = d.interface(given).unwrap();
        let f = i.reflectance;
        let refl = DVec2::new(0.5 * f, 0.5);
        let refr = DVec2::new(f + 0.5 * (1.0 - f), 0.5);
        for mode in [Transport::Radiance, Transport::Importance] {
            let r = d.sample(given, refl, mode).unwrap();
            assert_eq!((r.direction, r.value, r.pdf), (i.reflected, f, f));
            let t = d.sample(given, refr, mode).unwrap();
            assert_eq!(t.direction, i.refracted.unwrap());
            assert_eq!(t.pdf, 1.0 - f);
            let expected = match mode {
                // (η_given/η_drawn)² (1 − F).
                Transport::Radiance => (1.0 - f) / (i.relative_eta * i.relative_eta),
                Transport::Importance => 1.0 - f,
            };
            assert!((t.value - expected).abs() < 1e-15, "{mode:?}");
        }
        // Generalised reciprocity: the radiance mass of f_s(ωi → ωo) given ωo = t is the
        // importance mass given ωi = t's refraction times (η_o/η_i)², and the importance
        // mass given the reversed pair is the same 1 − F (F is symmetric).
        let t = i.refracted.unwrap();
        let rad = d.sample(t, refr, Transport::Radiance).unwrap();
        let imp = d.sample(given, refr, Transport::Importance).unwrap();
        let eta_t_over_eta_g = i.relative_eta;
        assert!((rad.direction - given).length() < 1e-14);
        assert!((rad.value - imp.value * eta_t_over_eta_g.powi(2)).abs() < 1e-14);
        // Sibling: the factor is not 1 (the two modes differ for η ≠ 1).
        assert!((rad.value - imp.value).abs() > 0.1 * imp.value);
    }
    assert!(d.is_delta() && !d.is_reciprocal() && d.conserves_energy());
    assert_eq!(d.eval(dir(0.5, 0.0), dir(0.5, 3.0)), 0.0);
    assert_eq!(
        d.pdf(dir(0.5, 0.0), dir(0.5, 3.0), Transport::Radiance),
        0.0
    );
    assert!(SmoothDielectric::new(1.0).unwrap().is_reciprocal());
}

#[test]
fn bad_index_is_an_error_naming_it() {
    for eta in [0.0, -1.5, f64::NAN, f64::INFINITY] {
        let e = SmoothDielectric::new(eta).unwrap_err().to_string();
        assert!(e.contains("relative index η"), "{e}");
    }
    assert!(SmoothDielectric::new(1.5).is_ok());
}
