//! Gate 5 of issue 4 §4: a renderer author's own integrator, written outside `src/`
//! against the public API only, through [`MeasurementEstimator`] and the [`Gate`]
//! builder, in a few lines (the same example is the crate's doctest).
//!
//! The integrator: a path tracer with BSDF sampling and Russian roulette (survival
//! `q = 0.8` from the second bounce; finite variance in these scenes, `ρ²/q < 1`). Its
//! sibling forgets to divide the survivors by `q`. Statistics as in [`super::budget`].

use super::budget::{self, alpha, seed};
use super::cases::{furnace_sphere_cases, split_sphere_cases, Case};
use furnace::estimators::{MeasurementEstimator, PerMeasurement};
use furnace::gate::{Gate, Verdict};
use furnace::scene::bsdf::Transport;
use furnace::scene::Scene;
use furnace::sensors::Sensor;
use glam::DVec2;
use rand::{Rng, RngExt};

/// The renderer author's path tracer.
struct MyPathTracer {
    divide_by_survival: bool,
}

impl MeasurementEstimator for MyPathTracer {
    fn name(&self) -> String {
        format!("my path tracer (divides by q: {})", self.divide_by_survival)
    }
    fn sample_measurement<R: Rng + ?Sized>(
        &self,
        scene: &Scene,
        sensor: &dyn Sensor,
        j: usize,
        rng: &mut R,
    ) -> f64 {
        let mut u = || DVec2::new(rng.random(), rng.random());
        let Some(start) = sensor.sample_ray(j, u(), u()) else {
            return 0.0;
        };
        let (mut ray, mut beta, mut sum) = (start.ray, start.weight, 0.0);
        for depth in 0.. {
            let Some(hit) = scene.intersect(&ray, f64::INFINITY) else {
                break;
            };
            let (x, frame) = (hit.surface, scene.frame(&hit.surface));
            sum += beta * scene.le(&x, -ray.direction);
            let wo = frame.to_local(-ray.direction);
            let Some(s) = scene.bsdf(&x).sample(wo, u(), Transport::Radiance) else {
                break;
            };
            beta *= s.value / s.pdf;
            if depth >= 1 {
                if u().x >= 0.8 {
                    break;
                }
                if self.divide_by_survival {
                    beta /= 0.8;
                }
            }
            ray = x.spawn(frame.to_world(s.direction));
        }
        sum
    }
}

fn gate_my_tracer(case: &Case) {
    let gate = Gate::new(&case.scene, case.sensor.as_ref())
        .expect(case.expected.clone())
        .bias(budget::RELATIVE_BIAS)
        .alpha(alpha())
        .power(budget::POWER)
        .seed(seed(&format!("{} / my path tracer", case.label())));
    let mine = PerMeasurement(MyPathTracer {
        divide_by_survival: true,
    });
    let plan = gate.plan(&mine).unwrap();
    assert!(plan.power() >= budget::POWER, "{plan:?}");
    let good = gate
        .clone()
        .samples(plan.config.plan.samples)
        .check(&mine)
        .unwrap();
    assert_eq!(good.verdict, Verdict::Pass, "{good}");
    let bad = PerMeasurement(MyPathTracer {
        divide_by_survival: false,
    });
    let rejected = gate.samples(plan.config.plan.samples).check(&bad).unwrap();
    assert_eq!(rejected.verdict, Verdict::Fail, "{rejected}");
    println!(
        "GATE | {} | my path tracer | PASS p = {:.3e} (N = {}) | sibling (no division by q): FAIL p = {:.1e}",
        case.label(),
        good.p_value,
        plan.config.plan.samples,
        rejected.p_value
    );
}

/// The cases the renderer author's tracer is gated on: each one gate of a correct
/// estimator (counted by `family::the_family_fits_its_bound`).
pub fn external_cases() -> Vec<Case> {
    vec![
        furnace_sphere_cases()[1].clone(),
        split_sphere_cases()[2].clone(),
    ]
}

#[test]
fn a_renderer_authors_integrator_through_the_public_api() {
    for case in &external_cases() {
        gate_my_tracer(case);
    }
}
