//! Issue 15: the gates of refraction, on the glass ball in the furnace
//! (`dielectric_sphere_in_furnace`: furnace `R = 1`, `Le = 1`, `ρ = 0.5`; ball of index
//! `n = 1.5`, radius 0.45, about `(0.1, 0.05, 0)`): radiance `L∞ = 2` in the air and
//! `n² L∞ = 4.5` in the glass, irradiance `π L∞` on the wall and on the ball's inner
//! surface (closed forms checked by an independent Neumann iteration in
//! `scene::named::dielectric_sphere_tests`).
//!
//! Statistics as in [`super::budget`]: each gate at the Šidák-split per-gate α
//! (≈ 5.0e-5; the gates are counted in `family.rs` by [`dielectric_gate_count`]), its
//! budget planned from a pilot so that a 1% relative bias is rejected with power 0.9
//! (asserted), fixed seeds from the gate's label. Every gate's planted siblings run at
//! the same plan and must be rejected.
//!
//! Which bug shows where. Entering and leaving the ball multiply a walk by inverse
//! factors, so an η² defect shows only on a sensor inside the glass; and any
//! reflectance `F` with `R + T = 1` keeps the furnace uniform (the module docs of the
//! scene), so path tracing, which scatters by the reflectance of the direction it is
//! given, is blind to a wrong Fresnel here. The particle tracer is not: it scatters by
//! the reflectance of the side it comes from, and a wrong one changes how often the
//! particle meets the glass side. Hence the dielectric siblings sit on the particle
//! tracer and the ball's inner meter (where no connection can be made: every vertex
//! before a landing is a delta one, so it is a landing estimator). Total internal
//! reflection happens in a ball only on chords trapped forever, which no walk from the
//! wall reaches: `TirAsAbsorption` is gated on the glass box
//! (`dielectric_box_in_furnace`, [`box_cases`]), where rays that reach the wall do
//! reflect totally. And a wrong Fresnel is also shown to path tracing on the glass disk
//! between two black emitting hemispheres (`dielectric_disk_in_split_sphere`,
//! [`disk_cases`]), whose radiance is `F` itself (not only `R + T = 1`).
//!
//! Path tracers are not run on the ball's inner meter: its rays along trapped chords
//! (incidence beyond the critical angle) reflect with weight 1 forever, and roulette with
//! `q = min(1, β)` never ends them.

use super::budget::{self, achieved_power, alpha, seed};
use super::cases::Case;
use furnace::estimators::planted::{
    EmissionCountedTwice, EtaSquaredInBothModes, EtaSquaredMissingInAdjoint,
    FresnelCosineWrongSide, MissingCosine, PdfOffByFactor, TirAsAbsorption,
};
use furnace::estimators::{estimate, Applicability, Estimator, ParticleTracer, PathTracer};
use furnace::gate::{
    check_estimator, compare_with_plans, plan_comparison, plan_for_bias, GateConfig, Verdict,
};
use furnace::runner::Plan;
use furnace::scene::named::{
    dielectric_box_in_furnace, dielectric_disk_in_split_sphere, dielectric_sphere_in_furnace,
    AnalyticScene, BALL, WALL,
};
use furnace::sensors::{IrradianceMeter, RadianceMeter, Sensor};
use glam::DVec3;
use std::f64::consts::PI;
use std::sync::Arc;

const NAME: &str = "dielectric sphere in furnace (R 1, Le 1, ρ 0.5; n 1.5, a 0.45)";

/// The four sensors: outside radiance, inside radiance (a chord at distance 0.15 < a/n
/// = 0.3 from the centre), wall irradiance, ball inner-surface irradiance.
pub fn dielectric_cases() -> [Case; 4] {
    let center = DVec3::new(0.1, 0.05, 0.0);
    let s = dielectric_sphere_in_furnace(1.0, 1.0, 0.5, center, 0.45, 1.5).unwrap();
    let l = s.air_radiance();
    let scene = s.scene().clone();
    let case = |sensor: Arc<dyn Sensor>, expected: Vec<f64>| Case {
        scene_name: NAME,
        scene: scene.clone(),
        sensor,
        expected,
        bounces: Vec::new(),
        planted_sensor: None,
    };
    let outside = RadianceMeter::new(
        DVec3::new(0.0, 0.0, -0.8),
        center - DVec3::new(0.0, 0.0, -0.8),
    )
    .unwrap();
    let inside_at = center + DVec3::new(0.15, 0.0, 0.0);
    let inside_dir = DVec3::new(0.0, 1.0, 0.2);
    assert!(!s.trapped(inside_at, inside_dir));
    let inside = RadianceMeter::new(inside_at, inside_dir).unwrap();
    let expected = |sensor: &dyn Sensor| sensor.closed_form(&s).unwrap();
    let sensors: [Arc<dyn Sensor>; 4] = [
        Arc::new(outside),
        Arc::new(inside),
        Arc::new(IrradianceMeter::whole(&scene, WALL).unwrap()),
        Arc::new(IrradianceMeter::whole(&scene, BALL).unwrap()),
    ];
    // The sensors' own closed forms (through `AnalyticScene`) against the scene's.
    let hand = [l, s.glass_radiance(), PI * l, PI * l];
    let mut i = 0;
    sensors.map(|sensor| {
        let e = expected(sensor.as_ref());
        assert!(
            (e[0] - hand[i]).abs() < 1e-12 * hand[i],
            "{}: {e:?} vs {}",
            sensor.name(),
            hand[i]
        );
        i += 1;
        case(sensor, e)
    })
}

const BOX_NAME: &str =
    "dielectric box in furnace (R 1, Le 1, ρ 0.5; n 1.5, [−0.3, 0.35] × [−0.25, 0.3] × [−0.35, 0.25])";

/// The glass box (`dielectric_box_in_furnace`): a radiance meter in the glass along
/// `(0.8, 0.55, 0.24)`, which leaves by an `x` face (`|d_x| = 0.8 > cos θc = 0.745`) and
/// reflects totally off the `y` and `z` faces (`n² L∞ = 4.5`; with total internal
/// reflection as absorption the series gives 3.99, −11%: `dielectric_box_tests`), and the
/// wall's irradiance meter (`π L∞`).
pub fn box_cases() -> [Case; 2] {
    let (min, max) = (DVec3::new(-0.3, -0.25, -0.35), DVec3::new(0.35, 0.3, 0.25));
    let s = dielectric_box_in_furnace(1.0, 1.0, 0.5, min, max, 1.5).unwrap();
    let scene = s.scene().clone();
    let d = DVec3::new(0.8, 0.55, 0.24);
    assert!(!s.trapped(d));
    let sensors: [Arc<dyn Sensor>; 2] = [
        Arc::new(RadianceMeter::new(DVec3::new(0.02, 0.03, -0.04), d).unwrap()),
        Arc::new(IrradianceMeter::whole(&scene, WALL).unwrap()),
    ];
    let hand = [s.glass_radiance(), PI * s.air_radiance()];
    let mut i = 0;
    sensors.map(|sensor| {
        let e = sensor.closed_form(&s).unwrap();
        assert!(
            (e[0] - hand[i]).abs() < 1e-12 * hand[i],
            "{}: {e:?}",
            sensor.name()
        );
        i += 1;
        Case {
            scene_name: BOX_NAME,
            scene: scene.clone(),
            sensor,
            expected: e,
            bounces: Vec::new(),
            planted_sensor: None,
        }
    })
}

const DISK_NAME: &str = "dielectric disk in split sphere (R 1, Le₊ 1, Le₋ 3; n 1.5, r 0.95)";

/// The glass disk between two black emitting hemispheres (`dielectric_disk_in_split_sphere`):
/// a radiance meter in the air looking down onto the disk, and one in the glass looking up
/// at 40° from the normal (inside the critical angle 41.8°), where the glass side's
/// Fresnel reflectance `F = 0.245` differs from the air side's `0.050` at the same angle:
/// `F Le₋ + n² (1 − F) Le₊ = 2.434` against 2.29 with the wrong side's (−6%).
pub fn disk_cases() -> [Case; 2] {
    let s = dielectric_disk_in_split_sphere(1.0, 1.0, 3.0, 0.95, 1.5).unwrap();
    let scene = s.scene().clone();
    let t = 40f64.to_radians();
    let sensors: [Arc<dyn Sensor>; 2] = [
        Arc::new(
            RadianceMeter::new(DVec3::new(0.1, 0.0, 0.3), DVec3::new(0.3, 0.1, -1.0)).unwrap(),
        ),
        Arc::new(
            RadianceMeter::new(
                DVec3::new(-0.2, 0.05, -0.3),
                DVec3::new(t.sin(), 0.0, t.cos()),
            )
            .unwrap(),
        ),
    ];
    sensors.map(|sensor| {
        let e = sensor.closed_form(&s).unwrap();
        Case {
            scene_name: DISK_NAME,
            scene: scene.clone(),
            sensor,
            expected: e,
            bounces: Vec::new(),
            planted_sensor: None,
        }
    })
}

/// The sphere's four cases, the box's two, the disk's two.
fn all_dielectric_cases() -> Vec<Case> {
    dielectric_cases()
        .into_iter()
        .chain(box_cases())
        .chain(disk_cases())
        .collect()
}

type Gate = (
    usize,
    &'static str,
    Box<dyn Estimator>,
    Vec<Box<dyn Estimator>>,
);

/// The gated pairs: (sensor index, short name, estimator, planted siblings).
fn gates() -> Vec<Gate> {
    fn b(e: impl Estimator + 'static) -> Box<dyn Estimator> {
        Box::new(e)
    }
    vec![
        (
            0,
            "PT bsdf",
            b(PathTracer::bsdf()),
            vec![b(PdfOffByFactor::on(PathTracer::bsdf()))],
        ),
        (
            0,
            "PT mis-power",
            b(PathTracer::mis_power()),
            vec![b(MissingCosine::on(PathTracer::mis_power()))],
        ),
        (
            1,
            "PT bsdf",
            b(PathTracer::bsdf()),
            vec![b(PdfOffByFactor::on(PathTracer::bsdf()))],
        ),
        (
            1,
            "PT nee",
            b(PathTracer::nee()),
            vec![b(MissingCosine::on(PathTracer::nee()))],
        ),
        (
            1,
            "PT mis-power",
            b(PathTracer::mis_power()),
            vec![b(MissingCosine::on(PathTracer::mis_power()))],
        ),
        (
            2,
            "PT mis-power",
            b(PathTracer::mis_power()),
            vec![b(MissingCosine::on(PathTracer::mis_power()))],
        ),
        (
            2,
            "LT connect",
            b(ParticleTracer::connect()),
            vec![b(EmissionCountedTwice::on(ParticleTracer::connect()))],
        ),
        (
            3,
            "LT connect",
            b(ParticleTracer::connect()),
            vec![
                b(EtaSquaredMissingInAdjoint::new()),
                b(EtaSquaredInBothModes::new()),
                b(FresnelCosineWrongSide::new()),
            ],
        ),
        (
            4,
            "PT bsdf",
            b(PathTracer::bsdf()),
            vec![
                b(TirAsAbsorption::new()),
                b(PdfOffByFactor::on(PathTracer::bsdf())),
            ],
        ),
        (
            4,
            "PT mis-power",
            b(PathTracer::mis_power()),
            vec![
                b(TirAsAbsorption::on(PathTracer::mis_power())),
                b(MissingCosine::on(PathTracer::mis_power())),
            ],
        ),
        (
            5,
            "LT connect",
            b(ParticleTracer::connect()),
            vec![b(EmissionCountedTwice::on(ParticleTracer::connect()))],
        ),
        (
            6,
            "PT bsdf",
            b(PathTracer::bsdf()),
            vec![b(PdfOffByFactor::on(PathTracer::bsdf()))],
        ),
        (
            7,
            "PT bsdf",
            b(PathTracer::bsdf()),
            vec![b(FresnelCosineWrongSide::on(PathTracer::bsdf()))],
        ),
    ]
}

/// The tests of correct estimators in this file, for `family.rs`: the closed-form
/// gates and the one identity comparison.
pub fn dielectric_gate_count() -> usize {
    gates().len() + 1
}

fn run_gate(index: usize) {
    let cases = all_dielectric_cases();
    let (s, short, e, siblings) = gates().swap_remove(index);
    let case = &cases[s];
    let label = format!("{} / {short}", case.label());
    let a = alpha();
    let mut plan = plan_for_bias(
        &case.scene,
        case.sensor.as_ref(),
        e.as_ref(),
        &case.expected,
        budget::RELATIVE_BIAS,
        a,
        budget::POWER,
        seed(&label),
        budget::PILOT,
        budget::MAX_SAMPLES,
    )
    .unwrap();
    plan.config.plan.samples = plan.config.plan.samples.max(budget::MIN_SAMPLES);
    assert!(
        plan.power() >= budget::POWER,
        "{label}: power {:.3}",
        plan.power()
    );
    let config: &GateConfig = &plan.config;
    let good = check_estimator(
        &case.scene,
        case.sensor.as_ref(),
        e.as_ref(),
        &case.expected,
        config,
    )
    .unwrap();
    assert_eq!(good.verdict, Verdict::Pass, "{label}: {good}");
    let est = good.estimate.as_ref().unwrap();
    let mut line = format!(
        "GATE | {} | {} | {short} | PASS p = {:.3e} (N = {}, mean {:.5} vs {:.5}, power {:.3})",
        case.scene_name.split(" (").next().unwrap_or_default(),
        case.sensor.name(),
        good.p_value,
        config.plan.samples,
        est.values[0].mean(),
        case.expected[0],
        achieved_power(est, &case.expected, config.alpha)
    );
    for sib in &siblings {
        let bad = check_estimator(
            &case.scene,
            case.sensor.as_ref(),
            sib.as_ref(),
            &case.expected,
            config,
        )
        .unwrap();
        let mean = bad
            .estimate
            .as_ref()
            .map_or(f64::NAN, |e| e.values[0].mean());
        assert_eq!(
            bad.verdict,
            Verdict::Fail,
            "{label}: planted {} not rejected: {bad}",
            sib.name()
        );
        line += &format!(
            " | sibling {}: FAIL p = {:.1e} (mean {mean:.5})",
            sib.name().split(" — ").next().unwrap_or_default(),
            bad.p_value
        );
    }
    println!("{line}");
}

#[test]
fn dielectric_outside_radiance_path_bsdf() {
    run_gate(0);
}
#[test]
fn dielectric_outside_radiance_path_mis_power() {
    run_gate(1);
}
#[test]
fn dielectric_inside_radiance_path_bsdf() {
    run_gate(2);
}
#[test]
fn dielectric_inside_radiance_path_nee() {
    run_gate(3);
}
#[test]
fn dielectric_inside_radiance_path_mis_power() {
    run_gate(4);
}
#[test]
fn dielectric_wall_irradiance_path_mis_power() {
    run_gate(5);
}
#[test]
fn dielectric_wall_irradiance_particle_connect() {
    run_gate(6);
}
#[test]
fn dielectric_inner_irradiance_particle_connect_and_eta_fresnel_siblings() {
    run_gate(7);
}

#[test]
fn dielectric_box_inside_radiance_path_bsdf_and_tir_sibling() {
    run_gate(8);
}
#[test]
fn dielectric_box_inside_radiance_path_mis_power_and_tir_sibling() {
    run_gate(9);
}
#[test]
fn dielectric_box_wall_irradiance_particle_connect() {
    run_gate(10);
}

#[test]
fn dielectric_disk_air_radiance_path_bsdf() {
    run_gate(11);
}
#[test]
fn dielectric_disk_glass_radiance_path_bsdf_and_fresnel_sibling() {
    run_gate(12);
}

#[test]
fn uniform_sampling_and_particles_on_radiance_meters_do_not_apply() {
    let cases = dielectric_cases();
    for case in &cases[..2] {
        for (e, words) in [
            (
                Box::new(PathTracer::uniform()) as Box<dyn Estimator>,
                "delta BSDF (a smooth dielectric)",
            ),
            (
                Box::new(ParticleTracer::uniform()),
                "delta BSDF (a smooth dielectric)",
            ),
            (
                Box::new(ParticleTracer::connect()),
                "delta in position and direction",
            ),
        ] {
            match e.applies(&case.scene, case.sensor.as_ref()) {
                Applicability::NotApplicable { reason } => {
                    assert!(reason.contains(words), "{}: {reason}", e.name());
                    let r = check_estimator(
                        &case.scene,
                        case.sensor.as_ref(),
                        e.as_ref(),
                        &case.expected,
                        &GateConfig::new(Plan::new(1, 2), alpha()),
                    )
                    .unwrap();
                    assert_eq!(r.verdict, Verdict::NotApplicable);
                    println!(
                        "GATE | dielectric sphere | {} | {} | NOT APPLICABLE: {reason}",
                        case.sensor.name(),
                        e.name()
                    );
                }
                Applicability::Applies => panic!("{} applies on {}", e.name(), case.sensor.name()),
            }
        }
    }
    // Sibling: the BSDF-sampling tracer does apply, and its estimate is not the
    // all-zero one uniform sampling would give through the glass.
    let inside = &cases[1];
    assert!(PathTracer::bsdf()
        .applies(&inside.scene, inside.sensor.as_ref())
        .applies());
    let r = estimate(
        &inside.scene,
        inside.sensor.as_ref(),
        &PathTracer::bsdf(),
        &Plan::new(3, 4096),
    )
    .unwrap();
    assert!(r.values[0].mean() > 3.0, "{}", r.values[0].mean());
}

/// The measurement identity through the glass, on the wall meter: path tracing (MIS,
/// power) against particle tracing (MIS, balance), Welch's test at the planned budget;
/// sibling: the particle side with the connection's cosine dropped.
#[test]
fn dielectric_identity_path_vs_particle_on_the_wall() {
    let case = &dielectric_cases()[2];
    let path = PathTracer::mis_power();
    let particles = ParticleTracer::mis_balance();
    let label = format!("{} / identity PT mis-power vs LT mis-balance", case.label());
    let plan = plan_comparison(
        &case.scene,
        case.sensor.as_ref(),
        &path,
        &particles,
        budget::RELATIVE_BIAS,
        alpha(),
        budget::POWER,
        seed(&label),
        budget::PILOT,
        budget::MAX_SAMPLES,
    )
    .unwrap();
    assert!(plan.power >= budget::POWER, "{label}: {plan:?}");
    let pa = Plan {
        samples: plan.a.samples.max(budget::MIN_SAMPLES),
        ..plan.a
    };
    let pb = Plan {
        samples: plan.b.samples.max(budget::MIN_SAMPLES),
        ..plan.b
    };
    let compare = |a: &dyn Estimator, b: &dyn Estimator| {
        compare_with_plans(
            &case.scene,
            case.sensor.as_ref(),
            a,
            b,
            &pa,
            &pb,
            plan.alpha,
        )
        .unwrap()
    };
    let good = compare(&path, &particles);
    assert_eq!(good.verdict, Verdict::Pass, "{label}: {good}");
    let planted = MissingCosine::on(ParticleTracer::mis_balance());
    let bad = compare(&path, &planted);
    assert_eq!(bad.verdict, Verdict::Fail, "{label}: {bad}");
    println!(
        "GATE | dielectric sphere | {} | identity PT mis-power = LT mis-balance | PASS p = {:.3e} (N = {} + {}, power {:.3}) | sibling MissingCosine (LT): FAIL p = {:.1e}",
        case.sensor.name(),
        good.p_value,
        pa.samples,
        pb.samples,
        plan.power,
        bad.p_value
    );
}
