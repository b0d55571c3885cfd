//! Each sensor's importance is normalised as documented, by deterministic quadrature;
//! sampled rays carry `We/p₀`; connections carry `We cos θ_y/(d² p_A)`; bad parameters
//! are named with their range.

use super::*;
use crate::scene::named::{furnace_sphere, AnalyticScene, PlaneUnderDisk};
use crate::scene::PrimitiveId;
use crate::space::Frame;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// `∫_{S²} g(ω) dσ(ω)` by the midpoint rule in `(cos θ, φ)` about `axis`, with `cos θ`
/// restricted to `[mu_min, 1]` (where `g` vanishes outside).
fn sphere_quadrature(axis: DVec3, mu_min: f64, n: usize, g: impl Fn(DVec3, f64) -> f64) -> f64 {
    let f = Frame::from_normal(axis);
    let (dmu, dphi) = ((1.0 - mu_min) / n as f64, 2.0 * PI / n as f64);
    let mut sum = 0.0;
    for i in 0..n {
        let mu = mu_min + (i as f64 + 0.5) * dmu;
        let s = (1.0 - mu * mu).max(0.0).sqrt();
        for k in 0..n {
            let phi = (k as f64 + 0.5) * dphi;
            sum += g(f.to_world(DVec3::new(s * phi.cos(), s * phi.sin(), mu)), mu);
        }
    }
    sum * dmu * dphi
}

fn plane_scene() -> PlaneUnderDisk {
    PlaneUnderDisk::new(0.5, 1.5, 2.0, 0.7, 10.0).unwrap()
}

#[test]
fn irradiance_meter_integrates_to_pi() {
    let s = plane_scene();
    let regions: Vec<(Box<dyn Region>, f64)> = vec![
        (
            Box::new(DiskRegion::new(DVec3::new(0.2, -0.1, 0.0), DVec3::Z, 0.3).unwrap()),
            0.3,
        ),
        (
            Box::new(RectangleRegion::square_xy(DVec3::new(0.2, -0.1, 0.0), 0.25).unwrap()),
            0.25,
        ),
    ];
    for (region, half) in regions {
        let name = region.name();
        let area = region.area();
        let m = IrradianceMeter::new(s.scene(), PrimitiveId(0), DiskOrRect(region)).unwrap();
        // ⟨We, 1⟩ = ∫_A ∫_{H²} We cos θ dσ dA = π, over the bounding square of the region.
        let n = 400;
        let h = 2.0 * half / n as f64;
        let directional = sphere_quadrature(DVec3::Z, -1.0, 64, |w, mu| {
            let x = s
                .scene()
                .surface_point(PrimitiveId(0), DVec3::new(0.2, -0.1, 0.0));
            m.importance(&x, w).map_or(0.0, |(_, we)| we * mu.abs())
        });
        let mut covered = 0.0;
        for a in 0..n {
            for b in 0..n {
                let p = DVec3::new(
                    0.2 - half + (a as f64 + 0.5) * h,
                    -0.1 - half + (b as f64 + 0.5) * h,
                    0.0,
                );
                let x = s.scene().surface_point(PrimitiveId(0), p);
                covered += m.importance(&x, DVec3::Z).map_or(0.0, |(_, we)| we) * h * h;
            }
        }
        let total = covered * directional * area;
        assert!((total - PI).abs() < 5e-3, "{name}: ⟨We, 1⟩ = {total}");
        assert!((directional - PI / area).abs() < 1e-12);
        // ∫_A We dA = 1 (a meter that forgot the 1/|A| would give |A|).
        assert!((covered - 1.0).abs() < 5e-3, "{name}: ∫ We dA = {covered}");
        // Rays: weight π = We/p₀; the start vertex agrees.
        let r = m
            .sample_ray(0, DVec2::new(0.3, 0.7), DVec2::new(0.1, 0.9))
            .unwrap();
        let si = m
            .start_importance(r.start.as_ref().unwrap(), r.ray.direction)
            .unwrap();
        assert_eq!(r.weight, PI);
        assert!((si.importance / si.pdf_projected - r.weight).abs() < 1e-12);
        // Connections: importance = cos θ_y/d², density d²/(|A| cos θ_y).
        let from = DVec3::new(0.5, 0.4, 1.2);
        let c = m.sample_connection(from, DVec2::new(0.4, 0.6)).unwrap();
        let cos_y = -c.direction.z;
        assert!((c.importance - cos_y / (c.distance * c.distance)).abs() < 1e-12);
        assert!((c.pdf.unwrap() - c.distance * c.distance / (area * cos_y)).abs() < 1e-9);
        let at = c.surface.unwrap();
        assert!((m.connection_pdf(from, &at) - c.pdf.unwrap()).abs() < 1e-9);
        assert!(m
            .sample_connection(DVec3::new(0.0, 0.0, -1.0), DVec2::splat(0.5))
            .is_none());
    }
}

/// A boxed region as a region (so the test can loop over kinds).
#[derive(Debug)]
struct DiskOrRect(Box<dyn Region>);
impl Region for DiskOrRect {
    fn area(&self) -> f64 {
        self.0.area()
    }
    fn normal_at(&self, p: DVec3) -> DVec3 {
        self.0.normal_at(p)
    }
    fn sample(&self, u: DVec2) -> DVec3 {
        self.0.sample(u)
    }
    fn contains(&self, p: DVec3) -> bool {
        self.0.contains(p)
    }
    fn outline(&self) -> Vec<DVec3> {
        self.0.outline()
    }
    fn name(&self) -> String {
        self.0.name()
    }
}

#[test]
fn meter_must_lie_on_its_primitive() {
    let s = plane_scene();
    let off = IrradianceMeter::new(
        s.scene(),
        PrimitiveId(0),
        DiskRegion::new(DVec3::new(0.0, 0.0, 0.1), DVec3::Z, 0.3).unwrap(),
    );
    let e = off.unwrap_err().to_string();
    assert!(e.contains("does not lie flat on primitive 0"), "{e}");
    let tilted = IrradianceMeter::new(
        s.scene(),
        PrimitiveId(0),
        DiskRegion::new(DVec3::ZERO, DVec3::X, 0.3).unwrap(),
    );
    assert!(tilted.is_err());
    let e = IrradianceMeter::whole(s.scene(), PrimitiveId(7))
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "meter primitive index = 7 is outside [0, number of primitives)"
    );
    let e = DiskRegion::new(DVec3::ZERO, DVec3::Z, -1.0)
        .unwrap_err()
        .to_string();
    assert_eq!(e, "meter radius = -1 is outside (0, ∞)");
    let f = furnace_sphere(2.0, 1.0, 0.5).unwrap();
    let whole = IrradianceMeter::whole(f.scene(), PrimitiveId(0)).unwrap();
    assert!((whole.area() - 16.0 * PI).abs() < 1e-12);
}

#[test]
fn pinhole_pixels_integrate_to_one() {
    let forward = DVec3::new(0.3, -0.2, -1.0).normalize();
    let cam = PinholeCamera::new(DVec3::new(1.0, 2.0, 3.0), forward, DVec3::Y, 1.2, 4, 3).unwrap();
    let p = cam.measurements();
    let mut per_pixel = vec![0.0; p];
    // Directions only reach the image inside the cone through its corners.
    let t = (0.6f64).tan();
    let corner = (1.0 / (1.0 + t * t + (t * 0.75) * (t * 0.75))).sqrt();
    let mu_min = corner - 1e-3;
    let n = 1500;
    let (dmu, dphi) = ((1.0 - mu_min) / n as f64, 2.0 * PI / n as f64);
    let f = Frame::from_normal(forward);
    for i in 0..n {
        let mu = mu_min + (i as f64 + 0.5) * dmu;
        let s = (1.0 - mu * mu).sqrt();
        for k in 0..n {
            let phi = (k as f64 + 0.5) * dphi;
            let w = f.to_world(DVec3::new(s * phi.cos(), s * phi.sin(), mu));
            if let Some((j, we)) = cam.we(w) {
                // dσ⊥ = cos θ dσ about the optical axis.
                per_pixel[j] += we * mu * dmu * dphi;
            }
        }
    }
    for (j, v) in per_pixel.iter().enumerate() {
        assert!((v - 1.0).abs() < 1e-2, "pixel {j}: ∫ We dσ⊥ = {v}");
    }
    let total: f64 = per_pixel.iter().sum();
    assert!((total - p as f64).abs() < 2e-3 * p as f64, "Σ = {total}");
    // Rays land in their own pixel with weight 1; connections carry We cos θ / d².
    for j in 0..p {
        let r = cam
            .sample_ray(j, DVec2::new(0.37, 0.81), DVec2::ZERO)
            .unwrap();
        assert_eq!(r.weight, 1.0);
        assert_eq!(cam.we(r.ray.direction).unwrap().0, j);
        let x = cam.position() + 2.5 * r.ray.direction;
        let c = cam.sample_connection(x, DVec2::ZERO).unwrap();
        assert_eq!(c.measurement, j);
        let (_, we) = cam.we(r.ray.direction).unwrap();
        let cos = r.ray.direction.dot(forward);
        assert!((c.importance - we * cos / 6.25).abs() < 1e-12 * c.importance);
    }
    assert!(cam
        .sample_connection(cam.position() - forward, DVec2::ZERO)
        .is_none());
    assert!(cam.sample_ray(p, DVec2::ZERO, DVec2::ZERO).is_none());
}

#[test]
fn bad_camera_parameters_are_named() {
    let new = |fov: f64, w: usize, h: usize, up: DVec3| {
        PinholeCamera::new(DVec3::ZERO, DVec3::Z, up, fov, w, h)
    };
    let e = new(1.0, 0, 3, DVec3::Y).unwrap_err().to_string();
    assert_eq!(e, "camera resolution width = 0 is outside [1, 1048576]");
    let e = new(1.0, 3, 0, DVec3::Y).unwrap_err().to_string();
    assert_eq!(e, "camera resolution height = 0 is outside [1, 1048576]");
    let e = new(f64::NAN, 3, 3, DVec3::Y).unwrap_err().to_string();
    assert_eq!(
        e,
        "camera horizontal field of view (radians) = NaN is outside (0, π)"
    );
    let e = new(PI, 3, 3, DVec3::Y).unwrap_err().to_string();
    assert!(e.contains("outside (0, π)"));
    let e = new(1.0, 3, 3, DVec3::Z).unwrap_err().to_string();
    assert!(e.contains("parallel to the forward direction"), "{e}");
    let e = PinholeCamera::new(DVec3::ZERO, DVec3::ZERO, DVec3::Y, 1.0, 2, 2)
        .unwrap_err()
        .to_string();
    assert_eq!(e, "camera forward = [0, 0, 0] must be finite and non-zero");
}

#[test]
fn radiance_meter_is_a_delta_in_both() {
    let m = RadianceMeter::new(DVec3::new(0.0, 0.0, 0.5), DVec3::new(0.0, 0.0, -2.0)).unwrap();
    assert_eq!(
        m.deltas(),
        SensorDeltas {
            position: true,
            direction: true
        }
    );
    let r = m
        .sample_ray(0, DVec2::splat(0.3), DVec2::splat(0.9))
        .unwrap();
    assert_eq!(
        (r.weight, r.ray.direction, r.ray.origin),
        (1.0, -DVec3::Z, DVec3::new(0.0, 0.0, 0.5))
    );
    assert!(m.sample_connection(DVec3::ZERO, DVec2::ZERO).is_none());
    let x = plane_scene()
        .scene()
        .surface_point(PrimitiveId(0), DVec3::ZERO);
    assert!(m.importance(&x, DVec3::Z).is_none());
    let e = RadianceMeter::new(DVec3::new(f64::INFINITY, 0.0, 0.0), DVec3::Z)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("radiance meter position = [inf, 0, 0]"),
        "{e}"
    );
    let s = plane_scene();
    let on = RadianceMeter::on_surface(
        s.scene(),
        PrimitiveId(0),
        DVec3::new(0.1, 0.1, 0.0),
        DVec3::Z,
    )
    .unwrap();
    assert!(
        on.sample_ray(0, DVec2::ZERO, DVec2::ZERO)
            .unwrap()
            .ray
            .origin
            .z
            > 0.0
    );
}

#[test]
fn a_meter_is_refused_on_a_scene_it_was_not_built_on() {
    let a = furnace_sphere(1.0, 1.0, 0.5).unwrap();
    let b = furnace_sphere(2.0, 1.0, 0.5).unwrap();
    let meter = IrradianceMeter::whole(a.scene(), PrimitiveId(0)).unwrap();
    assert!(meter.validate(a.scene()).is_ok());
    let err = meter.validate(b.scene()).unwrap_err().to_string();
    assert!(err.contains("built on another scene"), "{err}");
    // A whole-primitive region of one sphere does not lie on another.
    let other = PrimitiveRegion::new(b.scene().primitive(PrimitiveId(0)).shape.clone());
    let err = IrradianceMeter::new(a.scene(), PrimitiveId(0), other)
        .unwrap_err()
        .to_string();
    assert!(err.contains("does not lie flat"), "{err}");
}

/// The shipped regions' fast start (sampler without dispatch, frame built once, projection
/// skipped where it is the identity) draws, bit for bit, what the general path draws:
/// the same region behind a wrapper the meter does not recognise.
#[test]
fn flat_meter_starts_match_the_general_path() {
    use crate::scene::bsdf::Lambertian;
    use crate::scene::shape::{Disk, Parallelogram};
    use crate::scene::{Primitive, SceneBuilder};
    let mut b = SceneBuilder::new();
    // z = 0 facing +z (the projection is the identity), z = 0.25 facing −z, and tilted.
    let (corner, tilt) = (
        DVec3::new(-2.0, -2.0, 0.0),
        DVec3::new(0.3, -0.2, 1.0).normalize(),
    );
    let square = Parallelogram::new(corner, 4.0 * DVec3::X, 4.0 * DVec3::Y).unwrap();
    let low = Disk::new(DVec3::new(0.0, 0.0, 0.25), -DVec3::Z, 2.0).unwrap();
    let tilted = Disk::new(DVec3::new(0.1, 0.2, 3.0), tilt, 2.0).unwrap();
    b.add(Primitive::new(square, Lambertian::new(0.5).unwrap()));
    b.add(Primitive::new(low, Lambertian::new(0.5).unwrap()));
    b.add(Primitive::new(tilted, Lambertian::new(0.5).unwrap()));
    let scene = b.build().unwrap();
    let disk = |c: DVec3, n: DVec3, r: f64| DiskRegion::new(c, n, r).unwrap();
    let square = |c: DVec3, h: f64| RectangleRegion::square_xy(c, h).unwrap();
    let disks = [
        (0, disk(DVec3::new(0.2, -0.1, 0.0), DVec3::Z, 0.3)),
        (0, disk(DVec3::ZERO, -DVec3::Z, 0.4)),
        (1, disk(DVec3::new(0.1, 0.0, 0.25), -DVec3::Z, 0.5)),
        (2, disk(DVec3::new(0.1, 0.2, 3.0), tilt, 0.7)),
    ];
    let squares = [
        (0, square(DVec3::new(0.2, -0.1, 0.0), 0.25)),
        (1, square(DVec3::new(0.0, 0.3, 0.25), 0.5)),
    ];
    let mut pairs = Vec::new();
    for (on, d) in disks {
        let on = PrimitiveId(on);
        let general = IrradianceMeter::new(&scene, on, DiskOrRect(Box::new(d))).unwrap();
        pairs.push((general, IrradianceMeter::new(&scene, on, d).unwrap()));
    }
    for (on, q) in squares {
        let on = PrimitiveId(on);
        let general = IrradianceMeter::new(&scene, on, DiskOrRect(Box::new(q))).unwrap();
        pairs.push((general, IrradianceMeter::new(&scene, on, q).unwrap()));
    }
    // On z = 0 facing +z the projection is skipped; elsewhere it is kept.
    let skipped: Vec<bool> = pairs.iter().map(|(_, m)| m.skips_projection()).collect();
    assert_eq!(skipped, [true, true, false, false, true, false]);
    assert!(pairs.iter().all(|(g, _)| !g.skips_projection()));
    let from = DVec3::new(0.3, 0.1, 1.0);
    for (general, shipped) in &pairs {
        let name = general.name();
        for i in 0..500 {
            let u = DVec2::new((i as f64 * 0.618034) % 1.0, (i as f64 * 0.414214) % 1.0);
            let v = DVec2::new((i as f64 * 0.7548777) % 1.0, (i as f64 * 0.5698403) % 1.0);
            // Debug prints the sign of zero: the comparison is bit for bit.
            let a = format!("{:?}", general.sample_ray(0, u, v));
            assert_eq!(
                a,
                format!("{:?}", shipped.sample_ray(0, u, v)),
                "{name}, u = {u}"
            );
            let c = format!("{:?}", general.sample_connection(from, u));
            assert_eq!(
                c,
                format!("{:?}", shipped.sample_connection(from, u)),
                "{name}"
            );
            let x = shipped.sample_ray(0, u, v).unwrap().start.unwrap();
            for w in [v.extend(0.5).normalize(), -v.extend(0.5).normalize()] {
                assert_eq!(
                    general.start_importance(&x, w),
                    shipped.start_importance(&x, w)
                );
                assert_eq!(general.importance(&x, w), shipped.importance(&x, w));
            }
            assert_eq!(
                general.connection_pdf(from, &x),
                shipped.connection_pdf(from, &x)
            );
        }
    }
}

/// A sensor that says its connection reads no numbers gives the same connection for any
/// `u` (a tracer then passes it none), and its rays do not depend on the pairs it says it
/// does not read; the irradiance meter, which samples a point of its region and a
/// direction, says it reads them all.
#[test]
fn what_a_sensor_says_it_does_not_read_does_not_move_it() {
    let meter = RadianceMeter::new(DVec3::new(0.1, 0.2, 0.0), DVec3::Z).unwrap();
    assert_eq!(meter.ray_draws(), (false, false));
    let us = [DVec2::ZERO, DVec2::new(0.3, 0.9), DVec2::new(0.999, 0.001)];
    let r = meter.sample_ray(0, DVec2::ZERO, DVec2::ZERO);
    assert!(r.is_some());
    for (a, b) in us.iter().zip(us.iter().rev()) {
        assert_eq!(meter.sample_ray(0, *a, *b), r);
    }
    let cam =
        PinholeCamera::new(DVec3::new(0.0, 0.0, 0.5), -DVec3::Z, DVec3::Y, 1.2, 3, 2).unwrap();
    assert!(!cam.connection_draws());
    assert_eq!(cam.ray_draws(), (true, false));
    for j in 0..cam.measurements() {
        for p in us {
            let r = cam.sample_ray(j, p, DVec2::ZERO);
            assert!(r.is_some());
            for d in us {
                assert_eq!(cam.sample_ray(j, p, d), r);
            }
        }
    }
    let mut reached = 0;
    for i in 0..200 {
        let t = i as f64 / 200.0;
        let from = DVec3::new(1.3 * t - 0.6, 0.4 - 0.9 * t, 0.0);
        let c = cam.sample_connection(from, DVec2::ZERO);
        for u in [DVec2::new(0.3, 0.9), DVec2::new(0.999, 0.001)] {
            assert_eq!(cam.sample_connection(from, u), c, "from {from}, u {u}");
        }
        reached += usize::from(c.is_some());
    }
    assert!(
        (50..200).contains(&reached),
        "{reached} of 200 points reach the image"
    );
    let f = furnace_sphere(1.0, 1.0, 0.5).unwrap();
    let meter = IrradianceMeter::whole(f.scene(), PrimitiveId(0)).unwrap();
    assert!(meter.connection_draws());
    assert_eq!(meter.ray_draws(), (true, true));
}
