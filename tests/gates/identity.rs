//! Gate 2 of issue 4 §4: the measurement identity `⟨We, Li⟩ = ⟨Wi, Le⟩` in numbers.
//! On every case of the matrix where a particle tracer applies (meters and cameras),
//! path tracing (MIS, power heuristic) and its adjoint twin (MIS of connections and
//! landings on meters; connections on cameras, where no particle lands) run on
//! independent streams and are compared by Welch's test per measurement (Holm over
//! the measurements), without using the closed form.
//!
//! Budget: `gate::plan_comparison`, from pilots of both: samples shared in the ratio of
//! the two standard deviations, so that a relative difference of 1% is rejected with
//! power 0.9 at the per-gate α of [`super::budget`].
//!
//! Sibling: the same comparison, at the same budget, with the particle side planted
//! (the defect of [`super::matrix::sibling`] for that estimator on that case: e.g. the
//! forward BSDF in the adjoint walk on the camera in the non-reciprocal furnace). On the
//! beam's meter a particle lands before it scatters or connects, so no particle defect
//! changes it: there the path side drops the cosine of its light sample instead.

use super::budget::{self, alpha, seed};
use super::cases::*;
use super::matrix::{print, sibling, Row, Sibling};
use furnace::estimators::planted::MissingCosine;
use furnace::estimators::{Estimator, ParticleTracer, PathTracer};
use furnace::gate::{compare_with_plans, plan_comparison, Verdict};

/// The particle tracer compared on `case`: MIS where particles land, connections where
/// they cannot.
fn adjoint_short(case: &Case) -> &'static str {
    if case.sensor.deltas().position {
        "LT connect"
    } else {
        "LT mis-balance"
    }
}

fn adjoint(short: &str) -> Box<dyn Estimator> {
    match short {
        "LT connect" => Box::new(ParticleTracer::connect()),
        _ => Box::new(ParticleTracer::mis_balance()),
    }
}

/// The identity cases: every case on which a particle tracer with connections applies.
pub fn identity_cases() -> Vec<Case> {
    all_cases()
        .into_iter()
        .filter(|c| {
            ParticleTracer::connect()
                .applies(&c.scene, c.sensor.as_ref())
                .applies()
        })
        .collect()
}

fn run(cases: Vec<Case>) -> Vec<Row> {
    let mut rows = Vec::new();
    for case in &cases {
        let path = PathTracer::mis_power();
        let lt = adjoint_short(case);
        let particles = adjoint(lt);
        let label = format!("{} / identity PT mis-power vs {lt}", case.label());
        let plan = plan_comparison(
            &case.scene,
            case.sensor.as_ref(),
            &path,
            particles.as_ref(),
            budget::RELATIVE_BIAS,
            alpha(),
            budget::POWER,
            seed(&label),
            budget::PILOT,
            budget::MAX_SAMPLES,
        )
        .unwrap();
        let (pa, pb) = (
            furnace::runner::Plan {
                samples: plan.a.samples.max(budget::MIN_SAMPLES),
                ..plan.a
            },
            furnace::runner::Plan {
                samples: plan.b.samples.max(budget::MIN_SAMPLES),
                ..plan.b
            },
        );
        assert!(plan.power >= budget::POWER, "{label}: {plan:?}");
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
        let good = compare(&path, particles.as_ref());
        assert_eq!(good.verdict, Verdict::Pass, "{label}: {good}");
        let beam_meter =
            case.scene_name.contains("collimated beam") && !case.sensor.deltas().position;
        let (bad, planted) = if beam_meter {
            let planted = MissingCosine::on(PathTracer::mis_power());
            (compare(&planted, particles.as_ref()), planted.name())
        } else {
            let Sibling::Estimator(planted) = sibling(case, lt) else {
                panic!("{label}: the particle sibling is a sensor");
            };
            (compare(&path, planted.as_ref()), planted.name())
        };
        assert_eq!(
            bad.verdict,
            Verdict::Fail,
            "{label}: planted {planted} not rejected: {bad}"
        );
        rows.push(Row {
            case: case.label(),
            estimator: format!("PT mis-power = {lt}"),
            outcome: format!(
                "PASS p = {:.3e} (N = {} + {}, power {:.3}) | sibling {}: FAIL p = {:.1e}",
                good.p_value,
                pa.samples,
                pb.samples,
                plan.power,
                planted.split(" — ").next().unwrap_or_default(),
                bad.p_value
            ),
        });
    }
    rows
}

#[test]
fn path_tracing_agrees_with_particle_tracing_in_enclosures() {
    let cases = identity_cases()
        .into_iter()
        .filter(|c| !c.scene_name.starts_with("plane"))
        .collect();
    print(&run(cases));
}

#[test]
fn path_tracing_agrees_with_particle_tracing_under_lights() {
    let cases = identity_cases()
        .into_iter()
        .filter(|c| c.scene_name.starts_with("plane"))
        .collect();
    print(&run(cases));
}
