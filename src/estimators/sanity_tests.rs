//! One quick check per estimator family against a closed form (fixed seed, small
//! budget): |mean − exact| ≤ 4.5 standard errors, i.e. α ≈ 7e-6 two-sided per check
//! under the normal approximation.

use super::*;
use crate::runner::Plan;
use crate::scene::named::{furnace_sphere, AnalyticScene, PlaneUnderDisk};
use crate::scene::PrimitiveId;
use crate::sensors::{DiskRegion, IrradianceMeter, RadianceMeter};
use glam::DVec3;
use rand::RngExt;

const Z: f64 = 4.5;

fn check(e: &Estimate, j: usize, exact: f64) {
    let a = e.measurement(j);
    let z = (a.mean() - exact) / a.std_error();
    println!(
        "{} / {}: {} ± {} vs {exact} (z = {z:.2}, {:.2} µs/sample)",
        e.estimator,
        e.sensor,
        a.mean(),
        a.std_error(),
        1e6 * e.seconds_per_sample()
    );
    assert_eq!(a.non_finite(), 0);
    assert!(z.abs() < Z, "{}: z = {z}", e.estimator);
}

#[test]
fn path_tracers_in_the_furnace() {
    let f = furnace_sphere(1.0, 1.0, 0.6).unwrap();
    let meter = RadianceMeter::new(DVec3::new(0.2, -0.1, 0.3), DVec3::new(1.0, 2.0, -0.5)).unwrap();
    for pt in [
        PathTracer::uniform(),
        PathTracer::bsdf(),
        PathTracer::nee(),
        PathTracer::mis_power(),
        // Every vertex lies on the emitting sphere itself: solid-angle sampling must fall
        // back to area sampling there (it read 1.31 for 2.0 when it did not).
        PathTracer::nee().with_emitter_sampling(BySolidAngle),
        PathTracer::mis_balance().with_emitter_sampling(BySolidAngle),
    ] {
        let e = estimate(f.scene(), &meter, &pt, &Plan::new(7, 20_000)).unwrap();
        check(&e, 0, f.equilibrium_radiance());
    }
}

#[test]
fn path_tracers_under_a_disk_light() {
    let s = PlaneUnderDisk::new(0.5, 1.5, 2.0, 0.7, 10.0).unwrap();
    let meter = IrradianceMeter::new(
        s.scene(),
        PrimitiveId(0),
        DiskRegion::new(DVec3::ZERO, DVec3::Z, 1e-3).unwrap(),
    )
    .unwrap();
    let exact = s.irradiance_at(glam::DVec2::ZERO);
    for pt in [
        PathTracer::uniform(),
        PathTracer::nee(),
        PathTracer::nee().with_emitter_sampling(BySolidAngle),
        PathTracer::mis_balance(),
    ] {
        let e = estimate(s.scene(), &meter, &pt, &Plan::new(3, 20_000)).unwrap();
        check(&e, 0, exact);
    }
}

#[test]
fn every_family_on_the_whole_furnace_sphere() {
    // Mean irradiance over the whole inside of the sphere: E = π Le/(1 − ρ).
    let f = furnace_sphere(1.0, 1.0, 0.5).unwrap();
    let meter = IrradianceMeter::whole(f.scene(), PrimitiveId(0)).unwrap();
    let exact = f
        .irradiance(&f.scene().surface_point(PrimitiveId(0), DVec3::Z))
        .unwrap();
    let estimators: Vec<Box<dyn Estimator>> = vec![
        Box::new(PathTracer::uniform()),
        Box::new(PathTracer::mis_power()),
        Box::new(ParticleTracer::uniform()),
        Box::new(ParticleTracer::bsdf()),
        Box::new(ParticleTracer::connect()),
        Box::new(ParticleTracer::mis_balance()),
    ];
    for e in estimators {
        let r = estimate(f.scene(), &meter, e.as_ref(), &Plan::new(11, 20_000)).unwrap();
        check(&r, 0, exact);
    }
}

/// `(1/|A|) ∫_A E dA` over a disk of radius `r` on the axis: `(2/r²) ∫₀ʳ E(s) s ds` by
/// composite Simpson (2000 panels; E is smooth).
fn mean_irradiance_on_axis_disk(s: &PlaneUnderDisk, r: f64) -> f64 {
    let n = 2000;
    let h = r / n as f64;
    let g = |t: f64| s.irradiance_at(glam::DVec2::new(t, 0.0)) * t;
    let mut sum = g(0.0) + g(r);
    for i in 1..n {
        sum += g(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    2.0 / (r * r) * sum * h / 3.0
}

#[test]
fn particle_tracers_under_a_disk_light() {
    let s = PlaneUnderDisk::new(0.5, 1.5, 2.0, 0.7, 10.0).unwrap();
    let meter = IrradianceMeter::new(
        s.scene(),
        PrimitiveId(0),
        DiskRegion::new(DVec3::ZERO, DVec3::Z, 0.4).unwrap(),
    )
    .unwrap();
    let exact = mean_irradiance_on_axis_disk(&s, 0.4);
    let estimators: Vec<Box<dyn Estimator>> = vec![
        Box::new(ParticleTracer::bsdf()),
        Box::new(ParticleTracer::connect()),
        Box::new(ParticleTracer::mis_power()),
        Box::new(PathTracer::mis_balance()),
    ];
    for e in estimators {
        let r = estimate(s.scene(), &meter, e.as_ref(), &Plan::new(5, 40_000)).unwrap();
        check(&r, 0, exact);
    }
}

#[test]
fn pinhole_pixels_by_paths_and_by_particles() {
    // A 2×2 camera under the disk at height 1 looking straight down: the image plane at
    // unit distance maps 1:1 onto the receiver, so pixel (i, j) reads the mean of
    // L = ρ E/π over one quadrant square [0, t]² (t = tan(fov/2)), by the midpoint rule.
    let s = PlaneUnderDisk::new(0.5, 1.5, 2.0, 0.7, 10.0).unwrap();
    let fov = 2.0 * 0.3f64.atan();
    let cam = crate::sensors::PinholeCamera::new(
        DVec3::new(0.0, 0.0, 1.0),
        -DVec3::Z,
        DVec3::Y,
        fov,
        2,
        2,
    )
    .unwrap();
    let n = 400;
    let h = 0.3 / n as f64;
    let mut sum = 0.0;
    for a in 0..n {
        for b in 0..n {
            let p = glam::DVec2::new((a as f64 + 0.5) * h, (b as f64 + 0.5) * h);
            sum += s.irradiance_at(p);
        }
    }
    let exact = 0.7 * sum / (n * n) as f64 / std::f64::consts::PI;
    for e in [
        &PathTracer::nee() as &dyn Estimator,
        &ParticleTracer::connect(),
    ] {
        let r = estimate(s.scene(), &cam, e, &Plan::new(9, 20_000)).unwrap();
        for j in 0..4 {
            check(&r, j, exact);
        }
    }
}

#[test]
fn depth_resolved_furnace_gives_rho_to_the_k() {
    let f = furnace_sphere(1.0, 1.0, 0.6).unwrap();
    let meter = RadianceMeter::new(DVec3::new(0.2, -0.1, 0.3), DVec3::new(1.0, 2.0, -0.5)).unwrap();
    let k_max = 4;
    let estimators: Vec<Box<dyn Estimator>> = vec![
        Box::new(PathTracer::bsdf().depth_resolved(k_max)),
        Box::new(PathTracer::mis_balance().depth_resolved(k_max)),
    ];
    for e in estimators {
        let r = estimate(f.scene(), &meter, e.as_ref(), &Plan::new(5, 20_000)).unwrap();
        assert_eq!(r.terms, k_max + 1);
        for k in 0..=k_max {
            let a = r.bounce(0, k);
            let exact = f.bounce(k);
            let z = (a.mean() - exact) / a.std_error().max(1e-12);
            println!(
                "{} k = {k}: {} ± {} vs {exact}",
                r.estimator,
                a.mean(),
                a.std_error()
            );
            assert!(
                z.abs() < Z || (a.mean() - exact).abs() < 1e-12,
                "k = {k}: z = {z}"
            );
        }
    }
    // Particles: the whole-sphere meter's bounce k is π ρᵏ Le, without variance here.
    let whole = IrradianceMeter::whole(f.scene(), PrimitiveId(0)).unwrap();
    let r = estimate(
        f.scene(),
        &whole,
        &ParticleTracer::connect()
            .with_roulette(None)
            .depth_resolved(k_max),
        &Plan::new(5, 2_000),
    )
    .unwrap();
    for k in 0..=k_max {
        let exact = std::f64::consts::PI * f.bounce(k);
        assert!(
            (r.bounce(0, k).mean() - exact).abs() < 1e-12 * exact,
            "k = {k}"
        );
    }
}

#[test]
fn roulette_rules_are_unbiased_and_diagnosed() {
    let f = furnace_sphere(1.0, 1.0, 0.6).unwrap();
    let meter = RadianceMeter::new(DVec3::new(0.2, -0.1, 0.3), DVec3::new(1.0, 2.0, -0.5)).unwrap();
    for rr in [
        RussianRoulette::new(0, ConstantSurvival { q: 0.8 }),
        RussianRoulette::new(1, ThroughputSurvival),
        RussianRoulette::new(0, ThresholdSurvival { threshold: 0.3 }),
        RussianRoulette::default(),
    ] {
        let pt = PathTracer::bsdf().with_roulette(Some(rr));
        let e = estimate(f.scene(), &meter, &pt, &Plan::new(13, 20_000)).unwrap();
        assert!(e.diagnostics.is_empty());
        check(&e, 0, f.equilibrium_radiance());
    }
    // q = 0.3 ≤ ρ² = 0.36: still unbiased in expectation, but its variance is infinite,
    // and the estimate says so.
    let pt = PathTracer::bsdf()
        .with_roulette(Some(RussianRoulette::new(0, ConstantSurvival { q: 0.3 })));
    let e = estimate(f.scene(), &meter, &pt, &Plan::new(13, 1_000)).unwrap();
    assert!(
        matches!(e.diagnostics[..], [Diagnostic::InfiniteVariance { .. }]),
        "{:?}",
        e.diagnostics
    );
}

/// A renderer author's own estimator in a few lines: the lecture's version 0.1 for one
/// measurement at a time, through [`MeasurementEstimator`] and [`PerMeasurement`].
struct LectureV01;

impl MeasurementEstimator for LectureV01 {
    fn name(&self) -> String {
        "my path tracer v0.1".into()
    }
    fn sample_measurement<R: rand::Rng + ?Sized>(
        &self,
        scene: &crate::scene::Scene,
        sensor: &dyn crate::sensors::Sensor,
        j: usize,
        rng: &mut R,
    ) -> f64 {
        let (u1, u2) = (
            glam::DVec2::new(rng.random(), rng.random()),
            glam::DVec2::new(rng.random(), rng.random()),
        );
        let Some(sr) = sensor.sample_ray(j, u1, u2) else {
            return 0.0;
        };
        let (mut ray, mut beta, mut total) = (sr.ray, sr.weight, 0.0);
        while let Some(hit) = scene.intersect(&ray, f64::INFINITY) {
            let x = hit.surface;
            total += beta * scene.le(&x, -ray.direction);
            let frame = crate::space::Frame::from_normal(x.normal);
            let wi = frame.to_world(crate::space::sample::sample_cosine_hemisphere(
                glam::DVec2::new(rng.random(), rng.random()),
            ));
            beta *= std::f64::consts::PI * scene.f_s(&x, wi, -ray.direction);
            if rng.random::<f64>() >= 0.9 {
                break;
            }
            beta /= 0.9;
            ray = x.spawn(wi);
        }
        total
    }
}

#[test]
fn an_external_estimator_is_a_few_lines() {
    let f = furnace_sphere(1.0, 1.0, 0.6).unwrap();
    let meter = RadianceMeter::new(DVec3::new(0.2, -0.1, 0.3), DVec3::new(1.0, 2.0, -0.5)).unwrap();
    let e = estimate(
        f.scene(),
        &meter,
        &PerMeasurement(LectureV01),
        &Plan::new(3, 20_000),
    )
    .unwrap();
    check(&e, 0, f.equilibrium_radiance());
}

/// `sample_measurement` takes any generator, sized or not (`R: Rng + ?Sized`, as
/// `rand::distr::Distribution` does): through `&mut dyn Rng` the same stream gives
/// the same samples, bit for bit, as through the concrete `Pcg64`.
#[test]
fn a_measurement_estimator_takes_any_generator() {
    use rand::{Rng, SeedableRng};
    let f = furnace_sphere(1.0, 1.0, 0.6).unwrap();
    let meter = RadianceMeter::new(DVec3::new(0.2, -0.1, 0.3), DVec3::Z).unwrap();
    let mut concrete = rand_pcg::Pcg64::seed_from_u64(9);
    let mut inner = rand_pcg::Pcg64::seed_from_u64(9);
    let erased: &mut dyn Rng = &mut inner;
    let a: Vec<f64> = (0..200)
        .map(|_| LectureV01.sample_measurement(f.scene(), &meter, 0, &mut concrete))
        .collect();
    let b: Vec<f64> = (0..200)
        .map(|_| LectureV01.sample_measurement(f.scene(), &meter, 0, erased))
        .collect();
    assert!(a.iter().any(|&v| v > 0.0), "{a:?}");
    assert_eq!(
        a.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        b.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
}

#[test]
fn sphere_light_by_solid_angle() {
    // A sphere light of radius r, centre at height d above the origin of a plane:
    // E(0) = π Le (r/d)² (Howell's catalogue, element to a sphere above its horizon).
    use crate::scene::bsdf::{Black, Lambertian};
    use crate::scene::emitter::DiffuseEmission;
    use crate::scene::shape::{Orientation, Parallelogram, Sphere};
    use crate::scene::{Primitive, SceneBuilder};
    let (r, d, le) = (0.3, 1.0, 2.0);
    let mut b = SceneBuilder::new();
    b.add(Primitive::new(
        Parallelogram::new(
            DVec3::new(-5.0, -5.0, 0.0),
            DVec3::X * 10.0,
            DVec3::Y * 10.0,
        )
        .unwrap(),
        Lambertian::new(0.5).unwrap(),
    ));
    b.add(
        Primitive::new(
            Sphere::new(DVec3::new(0.0, 0.0, d), r, Orientation::Outward).unwrap(),
            Black,
        )
        .emitting(DiffuseEmission::new(le).unwrap()),
    );
    b.unoccluded(true);
    let scene = b.build().unwrap();
    let meter = IrradianceMeter::new(
        &scene,
        PrimitiveId(0),
        DiskRegion::new(DVec3::ZERO, DVec3::Z, 1e-4).unwrap(),
    )
    .unwrap();
    let exact = std::f64::consts::PI * le * (r / d) * (r / d);
    let by_area = estimate(&scene, &meter, &PathTracer::nee(), &Plan::new(1, 20_000)).unwrap();
    let by_cone = estimate(
        &scene,
        &meter,
        &PathTracer::nee().with_emitter_sampling(BySolidAngle),
        &Plan::new(1, 20_000),
    )
    .unwrap();
    check(&by_area, 0, exact);
    check(&by_cone, 0, exact);
    // Uniform in the sphere's cone is far better than uniform on its area (half of which
    // faces away).
    assert!(by_cone.measurement(0).std_error() < 0.5 * by_area.measurement(0).std_error());
    let mis = estimate(
        &scene,
        &meter,
        &PathTracer::mis_power().with_emitter_sampling(BySolidAngle),
        &Plan::new(1, 20_000),
    )
    .unwrap();
    check(&mis, 0, exact);
}
