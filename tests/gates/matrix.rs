//! Gate 1 of issue 4 §4: every scene × sensor × estimator of the matrix ([`cases`])
//! against its closed form, each with a planted sibling that the same gate rejects at the
//! same budget (gate 3), and every pair that does not apply asserted `NotApplicable`
//! with the reason expected from the scene's and sensor's deltas.
//!
//! Estimators that are the same computation on a case (e.g. BSDF sampling and uniform
//! projected sampling of a Lambertian surface; MIS and plain next-event estimation when
//! the only lights are deltas; MIS of connections and landings on a pinhole, where no
//! particle lands) are run once: a pilot of one batch on the same stream is compared bit
//! for bit, and the gate of the first of each group of identical estimators covers the
//! others (printed as `≡ <first>`).
//!
//! Statistics: see [`super::budget`] (Šidák-split α ≈ 5.0e-5 per gate, power 0.9
//! against a 1% bias, asserted per gate).

use super::budget::{self, achieved_power, alpha, seed};
use super::cases::*;
use furnace::estimators::planted::*;
use furnace::estimators::{
    estimate, Applicability, BySolidAngle, Estimator, ParticleTracer, PathTracer,
};
use furnace::gate::{check_estimator, plan_for_bias, GateConfig, GateReport, Verdict};
use furnace::runner::{Plan, Sampler};
use furnace::sensors::Sensor;
use furnace::study::samples_to_judge;
use std::sync::Arc;

/// A planted sibling: a defective estimator, or (where no estimator defect changes the
/// number) the correct estimator on a defective sensor.
pub enum Sibling {
    Estimator(Box<dyn Estimator>),
    Sensor(Arc<dyn Sensor>),
}

impl Sibling {
    fn name(&self) -> String {
        match self {
            Sibling::Estimator(e) => e.name(),
            Sibling::Sensor(s) => s.name(),
        }
    }
}

fn est(e: impl Estimator + 'static) -> Sibling {
    Sibling::Estimator(Box::new(e))
}

/// Where the planted MIS defect (the power heuristic for one strategy, the balance
/// heuristic for the other) biases the estimate by at least 1%. Its two weights sum to
/// `p₁²/(p₁² + p₂²) + p₂/(p₁ + p₂)`, which is 1 where `p₁ = p₂` and 1 ± 0.2 elsewhere.
/// Inside a sphere that emits everywhere the two densities are equal (area sampling
/// seen from the sphere's own wall is `cos θ/π`, like cosine sampling), so the defect
/// changes nothing in the furnace spheres; elsewhere its excess and deficit partly
/// cancel. Measured relative biases (200 000 samples, `pilot::sibling_table`): paths —
/// box −5.3% (meter), −1.8% (radiance), −1.9% (camera); partly emitting +14%, +3.9%,
/// +3.9%; split +1.5%, +1.0% (camera +0.44%: not used); disk −5.0%, −4.6%, −3.4%;
/// rectangle +10.6%, +12.8%, +12.4%. Particles on meters — box +5.8%, partly +6.8%,
/// split +13%, disk −5.0%, point light +10.8%, lobe furnace −1.0%; furnace sphere 0,
/// rectangle +0.19% (not used). Elsewhere the MIS estimators' siblings drop the
/// connection's cosine (≥ +25% everywhere).
fn mis_defect_bites(case: &Case, short: &str) -> bool {
    let scene = |p: &str| case.scene_name.starts_with(p);
    let camera = case.sensor.deltas().position && !case.sensor.deltas().direction;
    if short.starts_with("PT") {
        scene("furnace box")
            || scene("partly emitting")
            || (scene("split sphere") && !camera)
            || scene("plane under a disk")
            || scene("plane under a tilted rectangle")
    } else {
        !case.sensor.deltas().position
            && (scene("furnace box")
                || scene("partly emitting")
                || scene("split sphere")
                || scene("plane under a disk")
                || scene("plane under a point")
                || scene("furnace sphere with the non-reciprocal"))
    }
}

/// The planted sibling of estimator `short` on `case`: a defect of the estimator's own
/// work that changes its mean on this case (measured: `pilot::sibling_table`).
/// - Path tracing without NEE: the pdf taken twice as large (`PdfOffByFactor`); on a
///   plane meter, where such a path only draws the meter's ray and meets the light, the
///   meter's cosine counted twice ([`super::planted_sensor`]).
/// - NEE: the receiver's cosine dropped from the light sample (`MissingCosine`); by
///   solid angle, emission counted twice (`EmissionCountedTwice`) where lights have area.
/// - MIS: the weights that do not sum to one where that biases by ≥ 1%
///   ([`mis_defect_bites`]), else `MissingCosine`.
/// - Particles without connections: `PdfOffByFactor`, or on a plane meter (the particle
///   lands before it scatters) the planted meter. With the non-reciprocal lobe inside a
///   sphere the forward-BSDF defect is *unbiased* for a meter: the walk's weights
///   `ρ lobe(θ_c)/lobe(θ_n)` telescope (each chord leaves and meets the wall at the same
///   angle) to `ρᵏ lobe(θ₁)/lobe(θ_k)`, whose factors have mean 1 each; so there too
///   `PdfOffByFactor`.
/// - Particles with connections: emission (landings) counted twice on meters, the
///   connection's cosine dropped on cameras, and the forward BSDF on the camera in the
///   lobe furnace (−12%).
pub fn sibling(case: &Case, short: &str) -> Sibling {
    let f = case.scene.features();
    let area = f.area_lights;
    let reciprocal = f.reciprocal;
    let lands = !case.sensor.deltas().position;
    let mis = mis_defect_bites(case, short);
    let plane_meter = case.planted_sensor.clone();
    match short {
        "PT uniform" | "PT bsdf" | "LT uniform" | "LT bsdf" if plane_meter.is_some() => {
            Sibling::Sensor(plane_meter.unwrap())
        }
        "PT uniform" => est(PdfOffByFactor::on(PathTracer::uniform())),
        "PT bsdf" => est(PdfOffByFactor::on(PathTracer::bsdf())),
        "PT nee" => est(MissingCosine::on(PathTracer::nee())),
        "PT nee-sa" if area => est(EmissionCountedTwice::on(
            PathTracer::nee().with_emitter_sampling(BySolidAngle),
        )),
        "PT nee-sa" => est(MissingCosine::on(
            PathTracer::nee().with_emitter_sampling(BySolidAngle),
        )),
        "PT mis-balance" if mis => est(MisWeightsNotSummingToOne::on(PathTracer::mis_balance())),
        "PT mis-balance" => est(MissingCosine::on(PathTracer::mis_balance())),
        "PT mis-power" if mis => est(MisWeightsNotSummingToOne::on(PathTracer::mis_power())),
        "PT mis-power" => est(MissingCosine::on(PathTracer::mis_power())),
        "LT uniform" => est(PdfOffByFactor::on(ParticleTracer::uniform())),
        "LT bsdf" => est(PdfOffByFactor::on(ParticleTracer::bsdf())),
        "LT connect" if !reciprocal && !lands => {
            est(ForwardBsdfInAdjoint::on(ParticleTracer::connect()))
        }
        "LT connect" if lands => est(EmissionCountedTwice::on(ParticleTracer::connect())),
        "LT connect" => est(MissingCosine::on(ParticleTracer::connect())),
        "LT mis-balance" if mis => {
            est(MisWeightsNotSummingToOne::on(ParticleTracer::mis_balance()))
        }
        "LT mis-balance" => est(MissingCosine::on(ParticleTracer::mis_balance())),
        "LT mis-power" if mis => est(MisWeightsNotSummingToOne::on(ParticleTracer::mis_power())),
        "LT mis-power" => est(MissingCosine::on(ParticleTracer::mis_power())),
        _ => panic!("no sibling for {short}"),
    }
}

/// Why `short` cannot see `case`, from the scene's lights and the sensor's deltas alone
/// (independently of the estimators' own `applies`): the words the reason must contain.
pub fn expected_not_applicable(case: &Case, short: &str) -> Option<&'static str> {
    let f = case.scene.features();
    let d = case.sensor.deltas();
    let next_event = !(short.ends_with("uniform") || short.ends_with("bsdf"));
    if short.starts_with("PT") {
        if next_event {
            None
        } else if f.delta_position_lights {
            Some("point light (a delta in position), which a path without next-event estimation never hits")
        } else if f.delta_direction_lights {
            Some("collimated beam (a delta in direction), which a path without next-event estimation never hits")
        } else {
            None
        }
    } else if d.direction {
        Some("is a delta in position and direction: no particle lands on it and no connection reaches it")
    } else if d.position && !next_event {
        Some("is a delta in position: a particle never hits it, and this tracer makes no connection to the sensor")
    } else {
        None
    }
}

/// Pairs of the matrix that are not gated like the others, with why.
pub enum Exception {
    /// The estimator's variance is infinite on this case, so the t test's level and power
    /// do not hold at any budget: the gate must say so itself (inconclusive, from the
    /// normality rule or the tail diagnosis), at [`INFINITE_VARIANCE_SAMPLES`].
    InfiniteVariance(&'static str),
}

/// The budget of the known infinite-variance pairs: a pass-sized budget of an ordinary
/// gate, at which their skewness (≈ 50–200 at 10⁵ samples) keeps the t test from judging.
pub const INFINITE_VARIANCE_SAMPLES: u64 = 65_536;

/// Sampling by area a surface that meets another at an edge (the box's walls): with `x`
/// at distance `s` from the edge and `y` on the other wall, `G = cos θx cos θy / d²`
/// grows like `1/d²`, the second moment of `G/p_A` given `x` like `1/s²`, and its mean
/// over vertices `x` that reach every distance from the edge (all bounces do) diverges.
/// (Next-event estimation by solid angle samples the walls as spherical rectangles, with
/// the bounded weight `f cos θx Ω`, and is gated like the others: 100/100 seeds PASS at
/// 65 536 samples, tail index k̂ median 0.36 (radiance) and −0.13 (wall), where by area it
/// was 91/100 and 100/100 INCONCLUSIVE; `examples/verdict_calibration.rs`,
/// `examples/tail_calibration.rs`.)
const BOX_EDGE_VARIANCE: &str = "infinite variance: sampling by area the walls of a box, which meet at edges, gives G/p_A a second moment growing as 1/s² at distance s from an edge (the t test's level and power need a finite variance)";

pub fn exception(case: &Case, short: &str) -> Option<Exception> {
    let in_box = case.scene_name.starts_with("furnace box");
    let connects_to_wall = in_box && !case.sensor.deltas().position;
    match short {
        "PT nee" if in_box => Some(Exception::InfiniteVariance(BOX_EDGE_VARIANCE)),
        "LT connect" if connects_to_wall => Some(Exception::InfiniteVariance(BOX_EDGE_VARIANCE)),
        _ => None,
    }
}

/// One gate's outcome, for the summary.
pub struct Row {
    pub case: String,
    pub estimator: String,
    pub outcome: String,
}

fn fingerprint(case: &Case, e: &dyn Estimator) -> Vec<[u64; 3]> {
    let r = estimate(
        &case.scene,
        case.sensor.as_ref(),
        e,
        &Plan::new(seed(&case.label()), 4096),
    )
    .unwrap();
    r.values
        .iter()
        .map(|a| [a.count(), a.mean().to_bits(), a.m2().to_bits()])
        .collect()
}

/// Plans, runs and checks one gate and its sibling; panics with the reports unless the
/// correct estimator passes, the plan reaches the power, and the sibling fails.
/// How many times its own plan a gate's budget may grow so that its planted twin can be
/// judged by the t test (see [`gate_with_sibling`]).
const TWIN_FLOOR_FACTOR: u64 = 8;

/// Samples of the planted twin's pilot: enough for its skewness to show (it only sets a
/// floor, never the power).
const TWIN_PILOT: u64 = 8_192;

pub fn gate_with_sibling(
    case: &Case,
    label: &str,
    e: &dyn Estimator,
    expected: &[f64],
    sib: &Sibling,
) -> (GateConfig, GateReport, GateReport) {
    let a = alpha();
    let gate_seed = seed(&format!("{} / {label}", case.label()));
    // Tuned first, as `Gate::check` tunes (its free choices, e.g. a roulette threshold
    // chosen per job); the sibling as its base would be, the defect kept.
    let tune = |e: &dyn Estimator, sensor: &dyn Sensor| {
        furnace::study::tune(&case.scene, sensor, e, gate_seed, Sampler::Pseudo)
    };
    let tuned = tune(e, case.sensor.as_ref());
    let e = tuned.estimator(e);
    let tuned_sibling = match sib {
        Sibling::Estimator(s) => Some(tune(s.as_ref(), case.sensor.as_ref())),
        Sibling::Sensor(_) => None,
    };
    let plan = plan_for_bias(
        &case.scene,
        case.sensor.as_ref(),
        e,
        expected,
        budget::RELATIVE_BIAS,
        a,
        budget::POWER,
        gate_seed,
        budget::PILOT,
        budget::MAX_SAMPLES,
    )
    .unwrap();
    // The budget should also let the gate judge the planted twin: a twin more skewed
    // than the estimator (or with fewer contributions) may need more samples before the
    // t test can judge it (the verdict's normality rule). Its pilot, on a stream of its
    // own, says what that rule needs (`study::samples_to_judge`; its power is not
    // planned, since its bias is the bug's, not the claim's), and the budget rises to it
    // when that costs at most `TWIN_FLOOR_FACTOR` times the gate's own plan. A twin that
    // asks for more (the next-event twins whose missing cosine weighs rare grazing
    // samples, up to 600× the plan) must fail by the rules that judge without the t
    // test, and the assert below checks that it does.
    let (twin_estimator, twin_sensor) = match sib {
        Sibling::Estimator(s) => (
            tuned_sibling
                .as_ref()
                .map_or(s.as_ref(), |t| t.estimator(s.as_ref())),
            case.sensor.as_ref(),
        ),
        Sibling::Sensor(s) => (e, s.as_ref()),
    };
    let twin_seed = seed(&format!("{} / {label} / planted twin", case.label()));
    let twin_pilot = estimate(
        &case.scene,
        twin_sensor,
        twin_estimator,
        &Plan::new(twin_seed, TWIN_PILOT),
    )
    .unwrap();
    let twin_needs =
        samples_to_judge(&twin_pilot.values, a / expected.len().max(1) as f64).unwrap();
    let own = plan.config.plan.samples;
    let twin_floor = if twin_needs <= TWIN_FLOOR_FACTOR * own {
        twin_needs
    } else {
        0
    };
    let mut plan = plan;
    plan.config.plan.samples = plan
        .config
        .plan
        .samples
        .max(twin_floor)
        .max(budget::MIN_SAMPLES);
    assert!(
        plan.power() >= budget::POWER,
        "{} / {label}: the budget is capped at {} samples, power {:.3} < {}",
        case.label(),
        plan.config.plan.samples,
        plan.power(),
        budget::POWER
    );
    let good =
        check_estimator(&case.scene, case.sensor.as_ref(), e, expected, &plan.config).unwrap();
    assert_eq!(
        good.verdict,
        Verdict::Pass,
        "{} / {label}: {good}",
        case.label()
    );
    let bad = check_estimator(
        &case.scene,
        twin_sensor,
        twin_estimator,
        expected,
        &plan.config,
    )
    .unwrap();
    assert_eq!(
        bad.verdict,
        Verdict::Fail,
        "{} / {label}: planted sibling {} not rejected: {bad}",
        case.label(),
        sib.name()
    );
    (plan.config, good, bad)
}

fn outcome(
    config: &GateConfig,
    good: &GateReport,
    bad: &GateReport,
    sib: &Sibling,
    expected: &[f64],
) -> String {
    let power = good
        .estimate
        .as_ref()
        .map_or(f64::NAN, |e| achieved_power(e, expected, config.alpha));
    let secs = |r: &GateReport| r.estimate.as_ref().map_or(0.0, |e| e.seconds);
    format!(
        "PASS p = {:.3e} (N = {}, power {:.3}, {:.2} s) | sibling {}: FAIL p = {:.1e} ({:.2} s)",
        good.p_value,
        config.plan.samples,
        power,
        secs(good),
        sib.name().split(" — ").next().unwrap_or_default(),
        bad.p_value,
        secs(bad)
    )
}

/// Runs the matrix on `cases`: gates, siblings, not-applicable pairs; returns the rows.
pub fn run_cases(cases: Vec<Case>) -> Vec<Row> {
    let mut rows = Vec::new();
    for case in &cases {
        let mut groups: Vec<(Vec<[u64; 3]>, &'static str)> = Vec::new();
        for n in estimators() {
            let e = n.estimator.as_ref();
            let applies = e.applies(&case.scene, case.sensor.as_ref());
            let expected_na = expected_not_applicable(case, n.short);
            match (&applies, expected_na) {
                (Applicability::NotApplicable { reason }, Some(words)) => {
                    assert!(
                        reason.contains(words),
                        "{} / {}: {reason}",
                        case.label(),
                        n.short
                    );
                    let config = GateConfig::new(Plan::new(1, 2), alpha());
                    let r = check_estimator(
                        &case.scene,
                        case.sensor.as_ref(),
                        e,
                        &case.expected,
                        &config,
                    )
                    .unwrap();
                    assert_eq!(r.verdict, Verdict::NotApplicable);
                    assert_eq!(r.reason.as_deref(), Some(reason.as_str()));
                    rows.push(Row {
                        case: case.label(),
                        estimator: n.short.into(),
                        outcome: format!("NOT APPLICABLE: {reason}"),
                    });
                    continue;
                }
                (Applicability::Applies, None) => {}
                (a, x) => panic!(
                    "{} / {}: applicability {a:?}, expected not applicable because: {x:?}",
                    case.label(),
                    n.short
                ),
            }
            let fp = fingerprint(case, e);
            if let Some((_, first)) = groups.iter().find(|(g, _)| *g == fp) {
                rows.push(Row {
                    case: case.label(),
                    estimator: n.short.into(),
                    outcome: format!("≡ {first} (bit-identical pilot; its gate covers this one)"),
                });
                continue;
            }
            groups.push((fp, n.short));
            match exception(case, n.short) {
                Some(Exception::InfiniteVariance(why)) => {
                    // The verdict must see it: inconclusive (the normality rule or the tail
                    // diagnosis), never a pass it cannot back nor a false alarm.
                    let config = GateConfig::new(
                        Plan::new(
                            seed(&format!("{} / {}", case.label(), n.short)),
                            INFINITE_VARIANCE_SAMPLES,
                        ),
                        alpha(),
                    );
                    let r = check_estimator(
                        &case.scene,
                        case.sensor.as_ref(),
                        e,
                        &case.expected,
                        &config,
                    )
                    .unwrap();
                    assert_eq!(
                        r.verdict,
                        Verdict::Inconclusive,
                        "{} / {}: known infinite variance ({why}), yet: {r}",
                        case.label(),
                        n.short
                    );
                    rows.push(Row {
                        case: case.label(),
                        estimator: n.short.into(),
                        outcome: format!(
                            "INCONCLUSIVE as it should be (N = {INFINITE_VARIANCE_SAMPLES}): {}",
                            r.reason.unwrap_or_default()
                        ),
                    });
                    continue;
                }
                None => {}
            }
            let sib = sibling(case, n.short);
            let (config, good, bad) = gate_with_sibling(case, n.short, e, &case.expected, &sib);
            rows.push(Row {
                case: case.label(),
                estimator: n.short.into(),
                outcome: outcome(&config, &good, &bad, &sib, &case.expected),
            });
        }
    }
    rows
}

/// Prints the rows as `GATE | scene | sensor | estimator | outcome` (the sensor by its
/// kind; the full names are in the cases).
pub fn print(rows: &[Row]) {
    for r in rows {
        let (scene, sensor) = r.case.split_once(" / ").unwrap_or((&r.case, ""));
        let kind = ["irradiance meter", "radiance meter", "pinhole camera"]
            .into_iter()
            .find(|k| sensor.starts_with(k))
            .unwrap_or(sensor);
        let scene: String = scene.split(" (").next().unwrap_or(scene).into();
        println!("GATE | {scene} | {kind} | {} | {}", r.estimator, r.outcome);
    }
}

/// The number of gates of correct estimators that [`run_cases`] runs on `cases`
/// (applicable pairs less duplicates and exceptions), for the family count.
pub fn count_gates(cases: &[Case]) -> usize {
    let mut n = 0;
    for case in cases {
        let mut seen: Vec<Vec<[u64; 3]>> = Vec::new();
        for e in estimators() {
            if e.estimator
                .applies(&case.scene, case.sensor.as_ref())
                .applies()
            {
                let fp = fingerprint(case, e.estimator.as_ref());
                if !seen.contains(&fp) {
                    seen.push(fp);
                    // The known infinite-variance pairs are gated too (they must come out
                    // inconclusive, and a false FAIL counts against the family).
                    n += 1;
                }
            }
        }
    }
    n
}

#[test]
fn furnace_sphere_matrix() {
    print(&run_cases(furnace_sphere_cases()));
}

#[test]
fn furnace_box_matrix() {
    print(&run_cases(furnace_box_cases()));
}

#[test]
fn partly_emitting_sphere_matrix() {
    print(&run_cases(partly_emitting_cases()));
}

#[test]
fn split_sphere_matrix() {
    print(&run_cases(split_sphere_cases()));
}

#[test]
fn disk_light_matrix() {
    print(&run_cases(disk_light_cases()));
}

#[test]
fn rectangle_light_matrix() {
    print(&run_cases(rectangle_light_cases()));
}

#[test]
fn point_light_matrix() {
    print(&run_cases(point_light_cases()));
}

#[test]
fn beam_matrix() {
    print(&run_cases(beam_cases()));
}

#[test]
fn non_reciprocal_furnace_matrix() {
    print(&run_cases(lobe_furnace_cases()));
}
