//! Gates on the walk's options in the furnace sphere (ρ = 0.5, `Tᵏ Le = ρᵏ Le`), each
//! with the planted sibling of that option: Russian roulette that does not divide by
//! the survival probability, and a depth limit off by one, pinned to the bounce by the
//! depth-resolved mode (the extra bounce's light goes to a term that does not exist,
//! which the gate reports as light beyond the depth limit).
//!
//! The depth-resolved gates run without roulette (every path reaches the depth limit),
//! so that the last bounce term is as well sampled as the first; with BSDF sampling in
//! this Lambertian furnace every path then carries exactly `ρᵏ Le` in term `k`, so that
//! gate is exact up to rounding (`stats::ROUNDING_TOLERANCE`), and its sibling fails by
//! the light it sends beyond the limit.
//!
//! The roulette whose threshold a job's pilot chooses (`ChosenThreshold`) is gated with
//! the same planted sibling, tuned as its base would be: the choice is the estimator's,
//! the defect stays.
//!
//! Statistics as in [`super::budget`].

use super::cases::*;
use super::matrix::{gate_with_sibling, print, Row, Sibling};
use furnace::estimators::planted::{DepthOffByOne, RouletteNotDivided};
use furnace::estimators::{Estimator, ParticleTracer, PathTracer};

/// One walk gate: the case (sensor `sensor` of the furnace sphere's cases), the
/// estimator, its expected values and its sibling.
pub struct WalkGate {
    pub label: &'static str,
    /// Which scene: the furnace sphere, or the split sphere (whose bounce terms differ
    /// by zone, so that every estimator has sampling error in every term).
    pub split: bool,
    /// The sensor: index into the scene's cases (meter, radiance meter, camera).
    pub sensor: usize,
    pub estimator: Box<dyn Estimator>,
    pub sibling: Box<dyn Estimator>,
    pub expected: Expected,
}

/// Which closed form of the case a walk gate checks.
pub enum Expected {
    /// `L`.
    Total,
    /// `Σ_{k ≤ K} Tᵏ Le`.
    UpTo(usize),
    /// The bounce terms `0..=K`.
    Bounces(usize),
}

const METER: usize = 0;
const RADIANCE: usize = 1;
const CAMERA: usize = 2;

/// An estimator and its planted twin: `plant` applied to a copy of it.
fn planted<T: Estimator + Clone + 'static, P: Estimator + 'static>(
    base: T,
    plant: fn(T) -> P,
) -> (Box<dyn Estimator>, Box<dyn Estimator>) {
    (Box::new(base.clone()), Box::new(plant(base)))
}

pub fn walk_gates() -> Vec<WalkGate> {
    let k = FURNACE_BOUNCES;
    let roulette = || Some(constant_roulette());
    let gate = |label,
                split,
                sensor,
                (estimator, sibling): (Box<dyn Estimator>, Box<dyn Estimator>),
                expected| WalkGate {
        label,
        split,
        sensor,
        estimator,
        sibling,
        expected,
    };
    vec![
        gate(
            "PT bsdf, roulette q = 0.6 from bounce 1",
            false,
            RADIANCE,
            planted(
                PathTracer::bsdf().with_roulette(roulette()),
                RouletteNotDivided::on,
            ),
            Expected::Total,
        ),
        gate(
            "PT bsdf, default roulette",
            false,
            RADIANCE,
            (
                Box::new(PathTracer::bsdf()),
                Box::new(RouletteNotDivided::new()),
            ),
            Expected::Total,
        ),
        gate(
            "LT bsdf, roulette q = 0.6 from bounce 1",
            false,
            METER,
            planted(
                ParticleTracer::bsdf().with_roulette(roulette()),
                RouletteNotDivided::on,
            ),
            Expected::Total,
        ),
        gate(
            "PT nee, roulette threshold chosen per job",
            false,
            RADIANCE,
            planted(
                PathTracer::nee().with_roulette(efficient_roulette()),
                RouletteNotDivided::on,
            ),
            Expected::Total,
        ),
        gate(
            "LT connect, roulette threshold chosen per job",
            false,
            CAMERA,
            planted(
                ParticleTracer::connect().with_roulette(efficient_roulette()),
                RouletteNotDivided::on,
            ),
            Expected::Total,
        ),
        gate(
            "PT bsdf, at most 3 bounces",
            false,
            RADIANCE,
            (
                Box::new(PathTracer::bsdf().with_max_depth(Some(3))),
                Box::new(DepthOffByOne::new()),
            ),
            Expected::UpTo(3),
        ),
        gate(
            "PT bsdf, no roulette, depth-resolved to 4 bounces (exact)",
            false,
            RADIANCE,
            planted(
                PathTracer::bsdf().with_roulette(None).depth_resolved(k),
                DepthOffByOne::on,
            ),
            Expected::Bounces(k),
        ),
        gate(
            "PT bsdf, no roulette, depth-resolved to 4 bounces",
            true,
            RADIANCE,
            planted(
                PathTracer::bsdf().with_roulette(None).depth_resolved(k),
                DepthOffByOne::on,
            ),
            Expected::Bounces(k),
        ),
        gate(
            "PT mis-power, no roulette, depth-resolved to 4 bounces",
            true,
            CAMERA,
            planted(
                PathTracer::mis_power()
                    .with_roulette(None)
                    .depth_resolved(k),
                DepthOffByOne::on,
            ),
            Expected::Bounces(k),
        ),
        gate(
            "PT nee, no roulette, depth-resolved to 4 bounces",
            true,
            METER,
            planted(
                PathTracer::nee().with_roulette(None).depth_resolved(k),
                DepthOffByOne::on,
            ),
            Expected::Bounces(k),
        ),
        gate(
            "LT connect, no roulette, depth-resolved to 4 bounces",
            true,
            METER,
            planted(
                ParticleTracer::connect()
                    .with_roulette(None)
                    .depth_resolved(k),
                DepthOffByOne::on,
            ),
            Expected::Bounces(k),
        ),
    ]
}

fn expected(case: &Case, e: &Expected) -> Vec<f64> {
    match *e {
        Expected::Total => case.expected.clone(),
        Expected::UpTo(k) => case.bounces.iter().map(|b| b[..=k].iter().sum()).collect(),
        Expected::Bounces(k) => case.bounce_expected(k + 1),
    }
}

#[test]
fn walk_options_in_the_furnace() {
    let (furnace, split) = (furnace_sphere_cases(), split_sphere_cases());
    let mut rows = Vec::new();
    for g in walk_gates() {
        let case = if g.split {
            &split[g.sensor]
        } else {
            &furnace[g.sensor]
        };
        let x = expected(case, &g.expected);
        let sib = Sibling::Estimator(g.sibling);
        let (config, good, bad) = gate_with_sibling(case, g.label, g.estimator.as_ref(), &x, &sib);
        if g.label.contains("chosen per job") {
            // The gate sampled the tuned estimator, and its sibling as tuned.
            for r in [&good, &bad] {
                let name = &r.estimate.as_ref().unwrap().estimator;
                assert!(name.contains("chosen for this job by a pilot"), "{name}");
            }
        }
        if let Expected::Bounces(k) = g.expected {
            // The off-by-one is pinned to the bounce: the reason names the depth limit.
            let why = bad.reason.as_deref().unwrap_or_default();
            assert!(
                why.contains(&format!("beyond its depth limit {k}")),
                "{g:?}: {why}",
                g = g.label
            );
        }
        rows.push(Row {
            case: case.label(),
            estimator: g.label.into(),
            outcome: format!(
                "PASS p = {:.3e} (N = {}, {} values, {:.2} s) | sibling {}: FAIL: {}",
                good.p_value,
                config.plan.samples,
                x.len(),
                good.estimate.as_ref().map_or(0.0, |e| e.seconds),
                bad.estimator.split(" — ").next().unwrap_or_default(),
                bad.reason.as_deref().unwrap_or_default()
            ),
        });
    }
    print(&rows);
}
