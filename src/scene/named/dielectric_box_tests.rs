//! The glass box by an independent route: a glass ray followed face to face through the
//! box by its own geometry, with Fresnel's angle forms (Born & Wolf §1.5.2) for the
//! reflectance, summing the Neumann series `Σ_j n² (1 − R_j) Π_{k<j} R_k L∞` of what comes
//! in from the air at each face (`R = 1` where it reflects totally), 4000 faces deep.

use super::*;
use glam::DVec3;

fn reflectance_from_glass(cos1: f64, n: f64) -> f64 {
    let t1 = cos1.acos();
    let s2 = n * t1.sin();
    if s2 >= 1.0 {
        return 1.0;
    }
    let t2 = s2.asin();
    if t1 == 0.0 {
        return ((n - 1.0) / (n + 1.0)).powi(2);
    }
    let rs = -(t1 - t2).sin() / (t1 + t2).sin();
    let rp = (t1 - t2).tan() / (t1 + t2).tan();
    0.5 * (rs * rs + rp * rp)
}

fn chord_sum(min: DVec3, max: DVec3, mut p: DVec3, d: DVec3, n: f64, l_air: f64) -> f64 {
    let mut d = d.normalize();
    let (mut sum, mut weight) = (0.0, 1.0);
    for _ in 0..4000 {
        let t = |i: usize| {
            if d[i] > 0.0 {
                (max[i] - p[i]) / d[i]
            } else if d[i] < 0.0 {
                (min[i] - p[i]) / d[i]
            } else {
                f64::INFINITY
            }
        };
        let (k, tk) =
            (0..3)
                .map(|i| (i, t(i)))
                .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        p += tk * d;
        let r = reflectance_from_glass(d[k].abs(), n);
        sum += weight * (1.0 - r) * n * n * l_air;
        weight *= r;
        d[k] = -d[k];
    }
    sum
}

#[test]
fn face_to_face_sums_confirm_the_closed_form() {
    let (min, max) = (DVec3::new(-0.3, -0.25, -0.35), DVec3::new(0.35, 0.3, 0.25));
    let s = dielectric_box_in_furnace(1.0, 1.0, 0.5, min, max, 1.5).unwrap();
    let l = s.air_radiance();
    let p = DVec3::new(0.02, 0.03, -0.04);
    for d in [
        DVec3::new(1.0, 0.3, 0.2),
        DVec3::new(-0.2, 0.95, 0.1),
        DVec3::new(0.1, -0.3, -1.0),
    ] {
        assert!(!s.trapped(d));
        let sum = chord_sum(min, max, p, d, 1.5, l);
        assert!(
            (sum - s.glass_radiance()).abs() < 1e-9 * sum,
            "{d}: {sum} vs {}",
            s.glass_radiance()
        );
    }
    // A trapped direction (every |d_i| < cos θc = 0.745): the sum is 0, as is the closed form.
    let d = DVec3::new(0.6, 0.55, 0.58);
    assert!(s.trapped(d));
    assert_eq!(chord_sum(min, max, p, d, 1.5, l), 0.0);
    let x = s
        .scene()
        .surface_point(crate::scene::PrimitiveId(1), DVec3::new(-0.3, 0.0, 0.0));
    let into_glass = if x.normal.x < 0.0 {
        DVec3::X
    } else {
        -DVec3::X
    };
    assert_eq!(s.radiance(&x, into_glass), Some(s.glass_radiance()));
    assert_eq!(s.radiance(&x, -into_glass), Some(l));
    // Sibling: the series with total internal reflection taken as absorption (R = 0
    // beyond the critical angle) misses most of it.
    let lossy = {
        let mut d = DVec3::new(0.8, 0.55, 0.24).normalize();
        let (mut p, mut sum, mut w) = (p, 0.0, 1.0);
        for _ in 0..4000 {
            let t = |i: usize| {
                if d[i] > 0.0 {
                    (max[i] - p[i]) / d[i]
                } else {
                    (min[i] - p[i]) / d[i]
                }
            };
            let (k, tk) =
                (0..3)
                    .map(|i| (i, t(i)))
                    .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
            p += tk * d;
            let r = reflectance_from_glass(d[k].abs(), 1.5);
            let (r, lost) = if r == 1.0 { (0.0, true) } else { (r, false) };
            if !lost {
                sum += w * (1.0 - r) * 1.5 * 1.5 * l;
            }
            w *= r;
            d[k] = -d[k];
        }
        sum
    };
    println!(
        "TIR as absorption on d = (0.8, 0.55, 0.24): {lossy} vs {}",
        s.glass_radiance()
    );
    assert!(lossy < 0.95 * s.glass_radiance(), "{lossy}");
}

#[test]
fn box_parameters_are_checked() {
    let (min, max) = (DVec3::splat(-0.3), DVec3::splat(0.3));
    let e = dielectric_box_in_furnace(1.0, 1.0, 0.5, min, max, -1.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("refractive index n"), "{e}");
    let e = dielectric_box_in_furnace(1.0, 1.0, 0.5, DVec3::splat(-0.7), DVec3::splat(0.7), 1.5)
        .unwrap_err()
        .to_string();
    assert!(e.contains("inside the furnace"), "{e}");
    assert!(dielectric_box_in_furnace(1.0, 1.0, 0.5, min, max, 1.5).is_ok());
}
