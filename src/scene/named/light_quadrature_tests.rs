//! Each plane-under-a-light closed form against an independent 2-D Gauss–Legendre
//! quadrature of `E(x) = ∫_light L cos θx cos θy / |x − y|² dA(y)` over the light's area.
//! Delta lights are checked through area lights that are exactly equivalent to them on
//! the plane: a uniform sphere of radius `ε` and radiance `I/(πε²)` (Howell's catalogue,
//! element to a sphere wholly above its horizon: `F = (ε/d)² cos θ`), and a disk facing
//! the point, subtending a cone of half-angle `α`, of radiance `E0/(π sin²α)`
//! (projected solid angle of such a cone: `π sin²α cos θ`). Agreement: relative 1e-10.

use super::*;
use crate::scene::emitter::{CollimatedBeam, PointLight};
use crate::scene::quadrature::integrate_2d;
use crate::scene::shape::Shape;
use crate::scene::SurfacePoint;
use crate::space::Frame;
use glam::{DVec2, DVec3};
use std::f64::consts::{FRAC_1_PI, PI};

const TOLERANCE: f64 = 1e-10;

/// `L cos θx cos θy / r²` from `y` (normal `ny`) to `x` (normal `+z`), 0 when either
/// surface faces away.
fn kernel(x: DVec3, y: DVec3, ny: DVec3, l: f64) -> f64 {
    let d = y - x;
    let r2 = d.length_squared();
    let cx = d.z.max(0.0);
    let cy = (-ny.dot(d)).max(0.0);
    l * cx * cy / (r2 * r2)
}

/// Quadrature over a disk of `radius` about `c` with normal `n` and radiance `l`.
fn disk_quadrature(x: DVec3, c: DVec3, n: DVec3, radius: f64, l: f64) -> f64 {
    let f = Frame::from_normal(n);
    integrate_2d(
        |r, phi| {
            let y = c + r * (phi.cos() * f.s + phi.sin() * f.t);
            r * kernel(x, y, n, l)
        },
        (0.0, radius),
        (0.0, 2.0 * PI),
        20,
        24,
    )
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn on_plane(scene: &dyn AnalyticScene, p: DVec3) -> SurfacePoint {
    scene.scene().surface_point(crate::scene::PrimitiveId(0), p)
}

#[test]
fn disk_light_on_and_off_axis() {
    let mut worst: f64 = 0.0;
    for (a, h) in [(1.0, 1.0), (0.5, 2.0), (2.0, 0.3), (0.5, 1e8), (1e-3, 1e4)] {
        let s = PlaneUnderDisk::new(a, h, 3.0, 0.6, 20.0).unwrap();
        // On the axis: E = π L0 a²/(a² + h²).
        let axis = s.irradiance_at(DVec2::ZERO);
        assert!(relative(axis, PI * 3.0 * a * a / (a * a + h * h)) < 1e-14);
        for r in [0.0, 0.3 * a, 0.999 * a, a, 1.7 * a, 5.0 * a] {
            let p = DVec3::new(r * 0.6, r * 0.8, 0.0);
            let closed = s.irradiance(&on_plane(&s, p)).unwrap();
            let quad = disk_quadrature(p, s.light().center(), s.light().normal(), a, 3.0);
            worst = worst.max(relative(closed, quad));
            assert!(
                relative(closed, quad) < TOLERANCE,
                "a={a} h={h} r={r}: {closed} vs {quad}"
            );
            let x = on_plane(&s, p);
            let l = s
                .radiance(&x, DVec3::new(0.2, 0.0, 1.0).normalize())
                .unwrap();
            assert!(relative(l, 0.6 * closed * FRAC_1_PI) < 1e-14);
            assert_eq!(s.radiance(&x, -DVec3::Z), Some(0.0));
        }
    }
    println!("plane under disk: worst relative difference from quadrature {worst:.2e}");
}

#[test]
fn rectangle_light_parallel_and_tilted() {
    let mut worst: f64 = 0.0;
    for tilt in [0.0, 0.4, 1.0, -1.3] {
        let s = PlaneUnderRectangle::tilted(1.5, 0.8, 1.2, tilt, 2.0, 0.5, 20.0).unwrap();
        let light = *s.light();
        let (e1, e2) = light.edges();
        for p in [
            DVec3::ZERO,
            DVec3::new(0.3, -0.2, 0.0),
            DVec3::new(2.0, 1.5, 0.0),
            DVec3::new(-0.1, 3.0, 0.0),
            DVec3::new(0.0, -3.0, 0.0),
        ] {
            let closed = s.irradiance(&on_plane(&s, p)).unwrap();
            let quad = integrate_2d(
                |a, b| {
                    light.area() * kernel(p, light.corner() + a * e1 + b * e2, light.normal(), 2.0)
                },
                (0.0, 1.0),
                (0.0, 1.0),
                20,
                4,
            );
            if quad == 0.0 {
                assert_eq!(closed, 0.0, "tilt {tilt}, p {p}: behind the light");
                continue;
            }
            worst = worst.max(relative(closed, quad));
            assert!(
                relative(closed, quad) < TOLERANCE,
                "tilt {tilt}, p {p}: {closed} vs {quad}"
            );
        }
    }
    println!("plane under rectangle: worst relative difference from quadrature {worst:.2e}");
}

#[test]
fn point_light_equals_small_uniform_sphere() {
    let intensity = 5.0;
    let c = DVec3::new(0.3, -0.4, 1.5);
    let s = PlaneUnderPointLight::new(PointLight::new(c, intensity).unwrap(), 0.7, 20.0).unwrap();
    let eps = 0.05;
    let l = intensity / (PI * eps * eps);
    let mut worst: f64 = 0.0;
    for p in [
        DVec3::ZERO,
        DVec3::new(0.3, -0.4, 0.0),
        DVec3::new(-2.0, 3.0, 0.0),
    ] {
        let closed = s.irradiance(&on_plane(&s, p)).unwrap();
        // The cap of the sphere facing p: cos ψ ∈ [ε/D, 1] about the axis towards p.
        let axis = (p - c).normalize();
        let f = Frame::from_normal(axis);
        let cos_max = eps / (p - c).length();
        let quad = integrate_2d(
            |z, phi| {
                let sn = (1.0 - z * z).sqrt();
                let ny = f.to_world(DVec3::new(sn * phi.cos(), sn * phi.sin(), z));
                eps * eps * kernel(p, c + eps * ny, ny, l)
            },
            (cos_max, 1.0),
            (0.0, 2.0 * PI),
            20,
            4,
        );
        worst = worst.max(relative(closed, quad));
        assert!(
            relative(closed, quad) < TOLERANCE,
            "p {p}: {closed} vs {quad}"
        );
    }
    println!("plane under point light: worst relative difference from quadrature {worst:.2e}");
}

#[test]
fn collimated_beam_equals_distant_facing_disk() {
    let e0 = 4.0;
    let d = DVec3::new(0.5, 0.2, -1.0).normalize();
    let beam = CollimatedBeam::new(DVec3::new(0.0, 0.0, 5.0), d, 1.0, e0).unwrap();
    let s = PlaneUnderBeam::new(beam, 0.4, 20.0).unwrap();
    let centre = DVec3::new(0.0, 0.0, 5.0) + d * (5.0 / -d.z);
    let mut worst: f64 = 0.0;
    for p in [centre, centre + DVec3::new(0.3, -0.2, 0.0)] {
        let closed = s.irradiance(&on_plane(&s, p)).unwrap();
        assert!(relative(closed, e0 * -d.z) < 1e-14);
        let (a, dist) = (0.1, 3.0);
        let sin2 = a * a / (a * a + dist * dist);
        let quad = disk_quadrature(p, p - dist * d, d, a, e0 / (PI * sin2));
        worst = worst.max(relative(closed, quad));
        assert!(
            relative(closed, quad) < TOLERANCE,
            "p {p}: {closed} vs {quad}"
        );
    }
    assert_eq!(
        s.irradiance(&on_plane(&s, centre + DVec3::new(1.5, 0.0, 0.0))),
        Some(0.0)
    );
    println!("plane under beam: worst relative difference from quadrature {worst:.2e}");
}

#[test]
fn bad_named_scene_parameters_are_named() {
    let e = PlaneUnderDisk::new(1.0, -1.0, 1.0, 0.5, 10.0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "disk height h = -1 is outside [1e-100, 1e100] (a length whose square stays inside f64)"
    );
    let e = PlaneUnderDisk::new(1.0, 1.0, -2.0, 0.5, 10.0).unwrap_err();
    assert_eq!(e.to_string(), "radiance Le = -2 is outside [0, ∞)");
    let e = PlaneUnderDisk::new(1.0, 1.0, 1.0, 1.2, 10.0).unwrap_err();
    assert_eq!(e.to_string(), "plane albedo ρ = 1.2 is outside [0, 1]");
    let e = PlaneUnderRectangle::tilted(1.0, 4.0, 1.0, 1.2, 1.0, 0.5, 10.0).unwrap_err();
    assert!(e.to_string().starts_with("rectangle light: vertex"), "{e}");
    let e = PlaneUnderPointLight::new(PointLight::new(DVec3::ZERO, 1.0).unwrap(), 0.5, 1.0)
        .unwrap_err();
    assert_eq!(e.to_string(), "point light height z = 0 is outside (0, ∞)");
    let e = furnace_sphere(1.0, 1.0, 1.0).unwrap_err();
    assert_eq!(e.to_string(), "albedo ρ = 1 is outside [0, 1)");
    let e = furnace_box(DVec3::new(1.0, -1.0, 1.0), 1.0, 0.5).unwrap_err();
    assert_eq!(
        e.to_string(),
        "box size y = -1 is outside [1e-100, 1e100] (a length whose square stays inside f64)"
    );
    let e = split_sphere(
        1.0,
        Zone {
            le: 1.0,
            albedo: 1.0,
        },
        Zone {
            le: 1.0,
            albedo: 1.0,
        },
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "area-weighted albedo ⟨ρ⟩ = 1 is outside [0, 1)"
    );
    let e = partly_emitting_sphere(1.0, 4.0, 1.0, 0.5).unwrap_err();
    assert_eq!(e.to_string(), "cap angle θc = 4 is outside (0, π)");
}
