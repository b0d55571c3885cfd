//! Smoke checks that each planted bug bites: a small budget puts it at |z| ≥ 6 from the
//! closed form (or from a Monte Carlo reference, whose own error the z here leaves out, so
//! these checks are lenient). The gates proper, each planted bug beside its correct
//! sibling at the same plan with a stated level and power, are in `tests/gates`.

use super::planted::*;
use super::*;
use crate::runner::Plan;
use crate::scene::bsdf::{Black, OutgoingLobe};
use crate::scene::emitter::DiffuseEmission;
use crate::scene::named::{furnace_sphere, AnalyticScene, PlaneUnderDisk};
use crate::scene::shape::{Disk, Parallelogram};
use crate::scene::{Primitive, PrimitiveId, Scene, SceneBuilder};
use crate::sensors::{DiskRegion, IrradianceMeter, PinholeCamera, RadianceMeter, Sensor};
use glam::DVec3;

fn z(scene: &Scene, sensor: &dyn Sensor, e: &dyn Estimator, samples: u64, exact: f64) -> f64 {
    let r = estimate(scene, sensor, e, &Plan::new(21, samples)).unwrap();
    let a = r.measurement(0);
    let z = (a.mean() - exact) / a.std_error();
    println!(
        "{}: {} ± {} vs {exact}: z = {z:.1}",
        r.estimator,
        a.mean(),
        a.std_error()
    );
    z
}

fn caught(z: f64) {
    assert!(z.abs() >= 6.0, "planted bug not caught: z = {z}");
}

#[test]
fn furnace_bugs() {
    let f = furnace_sphere(1.0, 1.0, 0.6).unwrap();
    let s = f.scene();
    let meter = RadianceMeter::new(DVec3::new(0.1, 0.2, -0.3), DVec3::new(0.3, -1.0, 0.2)).unwrap();
    let exact = f.equilibrium_radiance();
    caught(z(s, &meter, &MissingCosine::new(), 5_000, exact));
    caught(z(s, &meter, &PdfOffByFactor::new(), 5_000, exact));
    caught(z(
        s,
        &meter,
        &PdfOffByFactor::new().with_factor(1.1),
        20_000,
        exact,
    ));
    caught(z(s, &meter, &RouletteNotDivided::new(), 5_000, exact));
    caught(z(s, &meter, &EmissionCountedTwice::new(), 5_000, exact));
    let limited: f64 = (0..=3).map(|k| f.bounce(k)).sum();
    // The correct sibling: within 3 bounces at ρ = 0.6 the throughput stays ≥ 0.216, above
    // the default roulette's threshold 0.1, so no path is played and every sample is the
    // exact sum (standard error 0): the test is |mean − exact| < 4.5 σ̂, or within
    // rounding when σ̂ = 0.
    let r = estimate(
        s,
        &meter,
        &PathTracer::bsdf().with_max_depth(Some(3)),
        &Plan::new(21, 5_000),
    )
    .unwrap();
    let a = r.measurement(0);
    assert!(
        (a.mean() - limited).abs() < (4.5 * a.std_error()).max(1e-12 * limited),
        "{} ± {} vs {limited}",
        a.mean(),
        a.std_error()
    );
    caught(z(s, &meter, &DepthOffByOne::new(), 5_000, limited));
}

#[test]
fn mis_weights_that_do_not_sum_to_one() {
    let s = PlaneUnderDisk::new(0.8, 1.0, 2.0, 0.7, 10.0).unwrap();
    let meter = IrradianceMeter::new(
        s.scene(),
        PrimitiveId(0),
        DiskRegion::new(DVec3::ZERO, DVec3::Z, 1e-3).unwrap(),
    )
    .unwrap();
    let exact = s.irradiance_at(glam::DVec2::ZERO);
    caught(z(
        s.scene(),
        &meter,
        &MisWeightsNotSummingToOne::new(),
        20_000,
        exact,
    ));
    let particle = MisWeightsNotSummingToOne::on(ParticleTracer::mis_balance());
    let big = IrradianceMeter::new(
        s.scene(),
        PrimitiveId(0),
        DiskRegion::new(DVec3::ZERO, DVec3::Z, 0.5).unwrap(),
    )
    .unwrap();
    let e = estimate(
        s.scene(),
        &big,
        &ParticleTracer::mis_balance(),
        &Plan::new(2, 40_000),
    )
    .unwrap();
    let reference = e.measurement(0).mean();
    caught(z(s.scene(), &big, &particle, 40_000, reference));
}

/// A Lambertian-free receiver: the non-reciprocal outgoing lobe under a disk light.
fn lobe_under_disk() -> Scene {
    let mut b = SceneBuilder::new();
    b.add(Primitive::new(
        Parallelogram::new(
            DVec3::new(-5.0, -5.0, 0.0),
            DVec3::X * 10.0,
            DVec3::Y * 10.0,
        )
        .unwrap(),
        OutgoingLobe::new(0.9, 4.0).unwrap(),
    ));
    b.add(
        Primitive::new(
            Disk::new(DVec3::new(0.0, 0.0, 1.0), -DVec3::Z, 0.5).unwrap(),
            Black,
        )
        .emitting(DiffuseEmission::new(2.0).unwrap()),
    );
    b.unoccluded(true);
    b.build().unwrap()
}

#[test]
fn forward_bsdf_in_the_adjoint_walk() {
    let scene = lobe_under_disk();
    // An oblique pixel: the lobe's cos⁴θo differs from its adjoint's cos⁴θi there.
    let cam = PinholeCamera::new(
        DVec3::new(1.2, 0.0, 0.6),
        DVec3::new(-1.2, 0.0, -0.6),
        DVec3::Z,
        0.3,
        1,
        1,
    )
    .unwrap();
    let paths = estimate(&scene, &cam, &PathTracer::nee(), &Plan::new(4, 20_000)).unwrap();
    let reference = paths.measurement(0).mean();
    let twin = ParticleTracer::connect();
    let zt = z(&scene, &cam, &twin, 20_000, reference);
    assert!(zt.abs() < 4.5, "adjoint twins disagree: z = {zt}");
    caught(z(
        &scene,
        &cam,
        &ForwardBsdfInAdjoint::new(),
        20_000,
        reference,
    ));
    // With a reciprocal BSDF the same defect is harmless (the sibling).
    let s = PlaneUnderDisk::new(0.5, 1.0, 2.0, 0.7, 10.0).unwrap();
    let p = estimate(s.scene(), &cam, &PathTracer::nee(), &Plan::new(4, 20_000)).unwrap();
    let harmless = z(
        s.scene(),
        &cam,
        &ForwardBsdfInAdjoint::new(),
        20_000,
        p.measurement(0).mean(),
    );
    assert!(harmless.abs() < 4.5, "z = {harmless}");
}

#[test]
fn names_say_planted() {
    assert!(MissingCosine::new()
        .name()
        .starts_with("planted::MissingCosine — path tracing"));
    assert!(ForwardBsdfInAdjoint::new()
        .name()
        .starts_with("planted::ForwardBsdfInAdjoint — particle"));
    let _ = furnace_sphere(1.0, 1.0, 0.5).unwrap().scene().features();
}

#[test]
fn planted_status_is_data() {
    assert_eq!(PathTracer::nee().planted(), None);
    assert_eq!(ParticleTracer::mis_power().planted(), None);
    let on_particles = MissingCosine::on(ParticleTracer::connect());
    assert_eq!(on_particles.planted(), Some(PlantedBug::MissingCosine));
    let boxed: Box<dyn Estimator> = Box::new(PdfOffByFactor::new().with_factor(1.1));
    assert_eq!(
        (&boxed.as_ref()).planted(),
        Some(PlantedBug::PdfOffByFactor { factor: 1.1 })
    );
    assert_eq!(
        DepthOffByOne::new().planted().map(|b| b.to_string()),
        Some("DepthOffByOne".to_string())
    );
}
