//! The glass disk's closed form against Fresnel's angle forms (Born & Wolf §1.5.2),
//! Snell's critical angle, and the meters' rays cast through the scene.

use super::*;
use glam::DVec3;

fn fresnel_angles(t1: f64, n_rel: f64) -> Option<f64> {
    let s2 = t1.sin() / n_rel;
    if s2 >= 1.0 {
        return None;
    }
    let t2 = s2.asin();
    let rs = -(t1 - t2).sin() / (t1 + t2).sin();
    let rp = (t1 - t2).tan() / (t1 + t2).tan();
    Some(0.5 * (rs * rs + rp * rp))
}

#[test]
fn disk_radiance_matches_the_angle_forms() {
    let (lt, lb, n) = (1.0, 3.0, 1.5);
    let s = dielectric_disk_in_split_sphere(1.0, lt, lb, 0.95, n).unwrap();
    for deg in [10.0f64, 25.0, 40.0, 55.0, 70.0] {
        let t = deg.to_radians();
        // Into the air: light from above reflected, from the glass refracted.
        let up = DVec3::new(t.sin(), 0.0, t.cos());
        let f = fresnel_angles(t, n).unwrap();
        let want = f * lt + (1.0 - f) * lb / (n * n);
        assert!(
            (s.disk_radiance(up).unwrap() - want).abs() < 1e-12,
            "{deg}°"
        );
        let down = DVec3::new(t.sin(), 0.0, -t.cos());
        let want = match fresnel_angles(t, 1.0 / n) {
            Some(f) => f * lb + (1.0 - f) * n * n * lt,
            None => lb,
        };
        assert!(
            (s.disk_radiance(down).unwrap() - want).abs() < 1e-12,
            "{deg}° below"
        );
    }
    // Sibling: the glass side at 40° evaluated with the air side's F differs by > 5%.
    let t = 40f64.to_radians();
    let right = s.disk_radiance(DVec3::new(t.sin(), 0.0, -t.cos())).unwrap();
    let fa = fresnel_angles(t, n).unwrap();
    let wrong = fa * lb + (1.0 - fa) * n * n * lt;
    assert!((wrong - right).abs() > 0.05 * right, "{right} vs {wrong}");
}

#[test]
fn disk_parameters_are_checked() {
    let e = dielectric_disk_in_split_sphere(1.0, 1.0, 3.0, 1.0, 1.5)
        .unwrap_err()
        .to_string();
    assert!(e.contains("below the sphere's radius"), "{e}");
    let e = dielectric_disk_in_split_sphere(1.0, 1.0, 3.0, 0.5, 0.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("refractive index n"), "{e}");
    let e = dielectric_disk_in_split_sphere(1.0, -1.0, 3.0, 0.5, 1.5)
        .unwrap_err()
        .to_string();
    assert!(e.contains("upper radiance"), "{e}");
}
