//! The gate on a correct estimator and on the same estimator with a planted bias of the
//! size its plan claims to catch.

use super::*;
use crate::estimators::{Applicability, Estimator, PathTracer, Splats};
use crate::scene::named::{furnace_sphere, AnalyticScene};
use crate::sensors::RadianceMeter;
use crate::Generator;
use glam::DVec3;

/// A path tracer whose every sample is off by a relative `bias`.
struct Biased {
    inner: PathTracer,
    bias: f64,
}

impl Estimator for Biased {
    fn name(&self) -> String {
        format!("path tracer × (1 + {})", self.bias)
    }
    fn applies(&self, _scene: &Scene, _sensor: &dyn Sensor) -> Applicability {
        Applicability::Applies
    }
    fn sample(&self, scene: &Scene, sensor: &dyn Sensor, rng: &mut Generator, out: &mut Splats) {
        for j in 0..sensor.measurements() {
            let mut splats = Splats::new(sensor.measurements(), 1);
            splats.begin();
            self.inner.sample(scene, sensor, rng, &mut splats);
            splats.end();
            out.add(j, (1.0 + self.bias) * splats.finish()[j].mean());
        }
    }
}

#[test]
fn the_planned_gate_passes_the_correct_estimator_and_rejects_a_half_percent_bias() {
    let furnace = furnace_sphere(1.0, 1.0, 0.5).unwrap();
    let meter = RadianceMeter::new(DVec3::new(0.1, 0.2, -0.3), DVec3::new(0.0, 1.0, 1.0)).unwrap();
    let expected = [furnace.equilibrium_radiance()];
    let pt = PathTracer::bsdf();
    let plan = plan_for_bias(
        furnace.scene(),
        &meter,
        &pt,
        &expected,
        0.005,
        1e-4,
        0.99,
        11,
        10_000,
        10_000_000,
    )
    .unwrap();
    assert!(plan.power() >= 0.99, "{plan:?}");
    let good = check_estimator(furnace.scene(), &meter, &pt, &expected, &plan.config).unwrap();
    assert!(good.passed(), "{good}");
    let bad = Biased {
        inner: PathTracer::bsdf(),
        bias: 0.005,
    };
    let report = check_estimator(furnace.scene(), &meter, &bad, &expected, &plan.config).unwrap();
    assert_eq!(report.verdict, Verdict::Fail, "{report}");
    println!("{plan:?}\n{good}\n{report}");
}

#[test]
fn an_all_nan_value_fails_with_its_reason_rather_than_erroring() {
    use crate::stats::Accumulator;
    let est = Estimate {
        tails: Vec::new(),
        estimator: "all NaN".into(),
        sensor: "meter".into(),
        terms: 1,
        values: vec![Accumulator::from_slice(&[f64::NAN; 10])],
        samples: 10,
        seconds: 0.0,
        diagnostics: Vec::new(),
        misplaced: 0,
    };
    let report =
        judge(est, &[1.0], 1e-4, &Sensitivity::default()).expect("a verdict, not an error");
    assert_eq!(report.verdict, Verdict::Fail);
    assert!(report.reason.unwrap().contains("10 non-finite"));
}
