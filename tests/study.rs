//! The study engine through a suite: a bias budget is planned from its pilot, states its
//! power in the outcome, and the same budget rejects a planted bug of the size it is
//! planned for; a run and a merge of its shards are one engine.

use furnace::gate::Verdict;
use furnace::suite::{run_suite, Quiet, ResolvedSuite, RunOptions, SuiteRun};
use std::path::Path;
use std::sync::atomic::AtomicBool;

/// Runs a resolved suite with run seed `seed` and an optional run-level correction.
fn run(suite: &ResolvedSuite, seed: u64, family: Option<furnace::gate::RunFamily>) -> SuiteRun {
    let stop = AtomicBool::new(false);
    let options = RunOptions {
        seed,
        stop: &stop,
        family,
    };
    run_suite(suite, &options, &Quiet).unwrap()
}

/// A furnace sphere (L = Le/(1 − ρ) = 2) with a 1 % bias budget, a correct path tracer
/// and the same one with its cosine left out (a bias far above 1 %).
const BIAS_SUITE: &str = r#"{
  "name": "bias",
  "seed": 3,
  "cases": [
    {
      "name": "furnace",
      "scene": {"furnace_sphere": {"radius": 1.0, "le": 1.0, "albedo": 0.5}},
      "sensors": [{"radiance_meter": {"position": [0.1, 0.2, -0.3], "direction": [0, 1, 0]}}],
      "estimators": ["path_bsdf", "path_nee", "planted_missing_cosine"],
      "budget": {"bias": {"relative": 0.01, "power": 0.9, "max_samples": 2000000, "pilot_samples": 20000}},
      "alpha": 1e-4,
      "replicas": 4
    }
  ]
}"#;

#[test]
fn a_bias_budget_plans_its_power_and_catches_the_bug() {
    let suite = ResolvedSuite::from_text(BIAS_SUITE.into(), Path::new("bias.json")).unwrap();
    let run = run(&suite, 3, None);
    for o in &run.outcomes {
        let plan = o.bias_plan.expect("a bias budget states its plan");
        assert!(!plan.capped(), "{}: {plan:?}", o.estimator);
        assert!(plan.power >= 0.9, "{}: {plan:?}", o.estimator);
        // The samples taken are the planned ones (split into equal replicas).
        assert!(
            o.samples >= plan.samples && o.samples < plan.samples + 4,
            "{o:?}"
        );
        let expected = if o.planted {
            Verdict::Fail
        } else {
            Verdict::Pass
        };
        assert_eq!(o.verdict, expected, "{}: {:?}", o.estimator, o.reason);
    }
    // The bias plan reaches report.json.
    let json = serde_json::to_value(&run.outcomes[0]).unwrap();
    assert!(json["bias_plan"]["power"].as_f64().unwrap() >= 0.9);
}

#[test]
fn a_capped_bias_budget_says_so() {
    let capped = BIAS_SUITE.replace("\"max_samples\": 2000000", "\"max_samples\": 200");
    let suite = ResolvedSuite::from_text(capped, Path::new("capped.json")).unwrap();
    let run = run(&suite, 3, None);
    let o = &run.outcomes[0];
    let plan = o.bias_plan.unwrap();
    assert!(
        plan.capped() && plan.samples == 200 && plan.power < 0.9,
        "{plan:?}"
    );
    assert_eq!(o.stopped, furnace::study::Stopped::Cap);
}

#[test]
fn a_bias_budget_is_checked() {
    for (from, to, field) in [
        (
            "\"relative\": 0.01",
            "\"relative\": 0",
            "budget.bias.relative",
        ),
        ("\"power\": 0.9", "\"power\": 1.5", "budget.bias.power"),
        (
            "\"pilot_samples\": 20000",
            "\"pilot_samples\": 1",
            "budget.bias.pilot_samples",
        ),
    ] {
        let text = BIAS_SUITE.replace(from, to);
        let e = ResolvedSuite::from_text(text, Path::new("bad.json"))
            .expect_err("accepted")
            .to_string();
        assert!(e.contains(field), "{e}");
    }
}

/// A furnace of ρ = 0.6 seen by a walk that stops after 3 bounces: the closed form is
/// the truncated sum Σₖ₌₀³ ρᵏ Le = 2.176, not L = 2.5.
const DEPTH_SUITE: &str = r#"{
  "name": "depth",
  "cases": [
    {
      "name": "furnace, depth 3",
      "scene": {"furnace_sphere": {"radius": 1.0, "le": 1.0, "albedo": 0.6}},
      "sensors": [{"radiance_meter": {"position": [0.1, 0.2, -0.3], "direction": [0, 1, 0]}}],
      "estimators": ["path_bsdf_max_depth_3", "planted_depth_off_by_one", "path_bsdf"],
      "budget": {"samples": 40000},
      "alpha": 1e-4,
      "sensitivity": {"relative_bias": 0.02}
    }
  ]
}"#;

#[test]
fn a_depth_limited_estimator_is_judged_against_the_truncated_sum() {
    let suite = ResolvedSuite::from_text(DEPTH_SUITE.into(), Path::new("depth.json")).unwrap();
    let run = run(&suite, 1, None);
    let [limited, off_by_one, full] = run.outcomes.as_slice() else {
        panic!("three outcomes")
    };
    assert!(
        (limited.expected - 2.176).abs() < 1e-12,
        "{}",
        limited.expected
    );
    assert!(limited.expected_source.contains("truncated after 3"));
    assert_eq!(limited.verdict, Verdict::Pass, "{:?}", limited.reason);
    // The planted off-by-one claims depth 3 and is judged against the same sum: it fails.
    assert!((off_by_one.expected - 2.176).abs() < 1e-12);
    assert_eq!(off_by_one.verdict, Verdict::Fail, "{:?}", off_by_one.reason);
    // The unlimited estimator keeps the full solution.
    assert!((full.expected - 2.5).abs() < 1e-12);
    assert_eq!(full.verdict, Verdict::Pass, "{:?}", full.reason);
}

#[test]
fn a_depth_limited_estimator_without_a_truncated_closed_form_is_refused() {
    let text = DEPTH_SUITE.replace(
        r#"{"radiance_meter": {"position": [0.1, 0.2, -0.3], "direction": [0, 1, 0]}}"#,
        r#"{"irradiance_meter": {"primitive": 0, "region": "whole"}}"#,
    );
    let e = ResolvedSuite::from_text(text, Path::new("depth.json"))
        .expect_err("accepted")
        .to_string();
    assert!(
        e.contains("cases[0].estimators[0]")
            && e.contains("stops after 3 bounces")
            && e.contains("give the expected values"),
        "{e}"
    );
}

/// Six correct jobs at a per-case α of 0.5: chance alone fails some; a run-level Holm at
/// 1e-4 holds the run's false-alarm rate there and fails none, while a planted bug still
/// fails under it.
const FAMILY_SUITE: &str = r#"{
  "name": "family",
  "cases": [
    {
      "name": "furnace",
      "scene": {"furnace_sphere": {"radius": 1.0, "le": 1.0, "albedo": 0.5}},
      "sensors": [
        {"radiance_meter": {"position": [0.1, 0.2, -0.3], "direction": [0, 1, 0]}},
        {"radiance_meter": {"position": [-0.2, 0.1, 0.3], "direction": [1, 0, 0]}},
        {"irradiance_meter": {"primitive": 0, "region": "whole"}}
      ],
      "estimators": ["path_bsdf", "path_uniform", "path_mis_power", "path_nee"],
      "budget": {"samples": 20000},
      "alpha": 0.5,
      "sensitivity": {"relative_bias": 0.2}
    },
    {
      "name": "planted",
      "scene": {"furnace_sphere": {"radius": 1.0, "le": 1.0, "albedo": 0.5}},
      "sensors": [{"radiance_meter": {"position": [0.1, 0.2, -0.3], "direction": [0, 1, 0]}}],
      "estimators": ["planted_missing_cosine"],
      "budget": {"samples": 20000},
      "alpha": 1e-4,
      "sensitivity": {"relative_bias": 0.2}
    }
  ]
}"#;

#[test]
fn a_run_level_correction_holds_the_runs_false_alarm_rate() {
    use furnace::gate::{RunCorrection, RunFamily};
    let suite = ResolvedSuite::from_text(FAMILY_SUITE.into(), Path::new("family.json")).unwrap();
    let fails = |run: &furnace::suite::SuiteRun| {
        run.outcomes
            .iter()
            .filter(|o| !o.planted && o.verdict == Verdict::Fail)
            .count()
    };
    let own = run(&suite, 1, None);
    assert!(
        fails(&own) > 0,
        "at α = 0.5 some of 12 correct jobs fail by chance"
    );
    assert_eq!(own.family.correction, "none");
    assert!(own.family.family_wise > 0.99, "{:?}", own.family);
    let family = RunFamily {
        alpha: 1e-4,
        correction: RunCorrection::Holm,
    };
    let held = run(&suite, 1, Some(family));
    assert_eq!(
        fails(&held),
        0,
        "{:?}",
        held.outcomes.iter().map(|o| &o.reason).collect::<Vec<_>>()
    );
    assert!(held.outcomes.iter().any(|o| o
        .reason
        .as_deref()
        .is_some_and(|r| r.contains("but not by Holm"))));
    let planted = held.outcomes.iter().find(|o| o.planted).unwrap();
    assert_eq!(planted.verdict, Verdict::Fail, "{:?}", planted.reason);
    assert_eq!(held.family.family_wise, 1e-4);
}

/// A correct particle tracer on an irradiance meter of radius 1e-5 under a disk light: no
/// particle lands in 20 000 samples. It used to be "0 ± 0, zero-variance estimator …
/// FAIL"; it cannot be judged, so it is inconclusive and says why.
#[test]
fn a_meter_nobody_hits_is_inconclusive_not_biased() {
    let suite = |radius: f64, estimators: &str| {
        format!(
            r#"{{"name": "tiny-meter", "cases": [{{
              "name": "tiny meter",
              "scene": {{"plane_under_disk": {{"radius": 0.5, "height": 1.5, "le": 2.0, "albedo": 0.7}}}},
              "sensors": [{{"irradiance_meter": {{"primitive": 0, "region": {{"disk": {{"center": [0.3, 0.1, 0], "normal": [0, 0, 1], "radius": {radius}}}}}}}}}],
              "estimators": [{estimators}],
              "budget": {{"samples": 20000}},
              "alpha": 1e-4,
              "sensitivity": {{"relative_bias": 0.5}}
            }}]}}"#
        )
    };
    let tiny =
        ResolvedSuite::from_text(suite(1e-5, r#""particle_bsdf""#), Path::new("t.json")).unwrap();
    let run = run(&tiny, 1, None);
    let o = &run.outcomes[0];
    assert_eq!(o.estimate, Some(0.0), "no particle lands: {o:?}");
    assert_eq!(o.verdict, Verdict::Inconclusive, "{:?}", o.reason);
    let reason = o.reason.as_deref().unwrap();
    assert!(
        reason.contains("0 of 20000 samples contributed"),
        "{reason}"
    );
}

/// A sensor whose expected value is 0 (a meter outside the collimated beam's footprint,
/// which nothing lights) cannot see a multiplicative bias: inconclusive, saying so, never
/// a pass.
#[test]
fn an_expected_value_of_zero_is_inconclusive() {
    let text = r#"{"name": "dark", "cases": [{
      "name": "outside the beam",
      "scene": {"plane_under_beam": {}},
      "sensors": [{"irradiance_meter": {"primitive": 0, "region": {"disk": {"center": [40, 40, 0], "normal": [0, 0, 1], "radius": 0.5}}}}],
      "estimators": ["path_nee"],
      "budget": {"samples": 20000},
      "alpha": 1e-4
    }]}"#;
    let suite = ResolvedSuite::from_text(text.into(), Path::new("dark.json")).unwrap();
    assert_eq!(suite.cases[0].sensors[0].expected, [0.0]);
    let run = run(&suite, 1, None);
    let o = &run.outcomes[0];
    assert_eq!(o.verdict, Verdict::Inconclusive, "{:?}", o.reason);
    assert!(
        o.reason.as_deref().unwrap().contains("cannot detect"),
        "{:?}",
        o.reason
    );
}

/// `Le` near the ends of f64's range (issue 10): the squares of the samples leave the
/// range, so unscaled moments gave `± inf, p = 1` (every planted bug passed) at 1e300 and
/// `± 0, p = 0` (every correct estimator failed) at 1e-300. Held scaled, each verdict is
/// the one `Le` = 1 gives.
#[test]
fn an_emission_near_the_ends_of_the_range_gives_the_verdicts_of_one() {
    let verdicts = |le: &str| -> Vec<(String, Verdict, f64)> {
        let text = format!(
            r#"{{"name": "range", "seed": 1, "cases": [{{"name": "furnace",
            "scene": {{"furnace_sphere": {{"radius": 1.0, "le": {le}, "albedo": 0.5}}}},
            "sensors": [{{"radiance_meter": {{"position": [0.2, -0.1, 0.3], "direction": [1, 2, -0.5]}}}}],
            "estimators": ["path_bsdf", "path_nee", "planted_pdf_off_by_factor"],
            "budget": {{"samples": 20000}}, "alpha": 1e-4,
            "sensitivity": {{"relative_bias": 0.5, "power": 0.9}}}}]}}"#
        );
        let suite = ResolvedSuite::from_text(text, Path::new("range.json")).unwrap();
        run(&suite, 1, None)
            .outcomes
            .iter()
            .map(|o| (o.estimator.clone(), o.verdict, o.p_value))
            .collect()
    };
    let one = verdicts("1.0");
    assert_eq!(
        one.iter().map(|v| v.1).collect::<Vec<_>>(),
        [Verdict::Pass, Verdict::Pass, Verdict::Fail]
    );
    for le in ["1e300", "1e-300", "1e160", "1e-160"] {
        let v = verdicts(le);
        for (a, b) in v.iter().zip(&one) {
            assert_eq!((&a.0, a.1), (&b.0, b.1), "Le = {le}");
            let (pa, pb) = (a.2, b.2);
            assert!(
                (pa - pb).abs() <= 1e-9 * pb.max(1e-300),
                "Le = {le}: p {pa} vs {pb}"
            );
        }
    }
}

/// One case of `plane_under_disk` (radius 0.5, Le 2, ρ 0.7) at `height`, its irradiance
/// over a disk of radius 0.2 under the light, at 20 000 samples.
fn plane_under_disk_at(height: &str) -> Vec<(String, Verdict, Option<String>, f64)> {
    let text = format!(
        r#"{{"name": "aspect", "seed": 1, "cases": [{{"name": "pud",
        "scene": {{"plane_under_disk": {{"radius": 0.5, "height": {height}, "le": 2.0, "albedo": 0.7, "half_size": 10.0}}}},
        "sensors": [{{"irradiance_meter": {{"primitive": 0, "region": {{"disk": {{"center": [0, 0, 0], "normal": [0, 0, 1], "radius": 0.2}}}}}}}}],
        "estimators": ["path_bsdf", "path_nee", "particle_connect"],
        "budget": {{"samples": 20000}}, "alpha": 1e-4,
        "sensitivity": {{"relative_bias": 0.5, "power": 0.9}}}}]}}"#
    );
    let suite = ResolvedSuite::from_text(text, Path::new("aspect.json")).unwrap();
    let expected = suite.cases[0].sensors[0].expected[0];
    run(&suite, 1, None)
        .outcomes
        .iter()
        .map(|o| (o.estimator.clone(), o.verdict, o.reason.clone(), expected))
        .collect()
}

/// Far from its light (h = 10⁸, issue 10) the plane's irradiance is `πL a²/(a² + h²)`
/// ≈ 1.57e-16, which the configuration factor `½(1 − X/√·)` lost to cancellation (it read
/// 0, so every correct connection failed and a planted bug would pass); the light is out
/// of reach of BSDF sampling (it subtends 2.5e-17 sr), which is inconclusive, not a pass
/// of 0 against 0.
#[test]
fn a_light_far_above_its_receiver_keeps_its_closed_form() {
    let v = plane_under_disk_at("1e8");
    let e = v[0].3;
    let exact = std::f64::consts::PI * 2.0 * 0.25 / (0.25 + 1e16);
    assert!(((e - exact) / exact).abs() < 1e-6, "{e} vs {exact}");
    assert_eq!(v[0].1, Verdict::Inconclusive, "{:?}", v[0]);
    assert!(
        v[0].2
            .as_ref()
            .unwrap()
            .contains("0 of 20000 samples contributed"),
        "{:?}",
        v[0]
    );
    assert_eq!(v[1].1, Verdict::Pass, "{:?}", v[1]);
    assert_eq!(v[2].1, Verdict::Pass, "{:?}", v[2]);
}

/// 10⁻⁸ under its light (issue 10), the plane's irradiance is `2π` nearly everywhere,
/// and connections (NEE by area, a light path's connection to the meter) carry
/// `cos θ cos θ'/d²`, which is non-negligible only within ~h of the receiving point: their
/// variance is ∝ (a/h)², and in 20 000 samples none came near (largest sample ≈ 4e-6).
/// The sample cannot tell that from a broken estimator: inconclusive, with the reason,
/// not "biased by 3e10 standard errors". BSDF sampling hits the light: it passes.
#[test]
fn a_receiver_almost_touching_its_light_is_inconclusive_for_connections() {
    let v = plane_under_disk_at("1e-8");
    assert_eq!(v[0].1, Verdict::Pass, "{:?}", v[0]);
    for o in &v[1..] {
        assert_eq!(o.1, Verdict::Inconclusive, "{o:?}");
        assert!(o.2.as_ref().unwrap().contains("no sample reached"), "{o:?}");
    }
}

/// A sphere of radius 1e155 has R² = ∞: its rays hit nothing and its closed form read 0
/// (the answer is 2), so every estimator passed (issue 10). Lengths are refused outside
/// [1e-100, 1e100], naming the field and the range.
#[test]
fn a_length_whose_square_leaves_f64_is_refused() {
    for r in ["1e155", "1e-155"] {
        let text = BIAS_SUITE.replace(r#""radius": 1.0"#, &format!(r#""radius": {r}"#));
        let e = ResolvedSuite::from_text(text, Path::new("bias.json")).unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("cases[0].scene.furnace_sphere")
                && m.contains(&format!("radius R = {r} is outside [1e-100, 1e100]")),
            "{m}"
        );
    }
}

/// Ctrl-C in the middle of a round (issue 10: "a round in progress is thrown away, up to
/// half the work"): the engine folds each group of batches as it finishes, so what
/// finished before the stop is kept (more samples than the last complete round), a batch
/// running at the stop is abandoned at its next sample instead of finishing, and the job is
/// reported interrupted.
#[test]
fn an_interrupted_round_keeps_the_batches_that_finished() {
    use furnace::study::{drive, Budget, Job, Live, Stopped};
    use std::sync::atomic::{AtomicU64, Ordering};
    let suite = ResolvedSuite::from_text(BIAS_SUITE.into(), Path::new("bias.json")).unwrap();
    let case = &suite.cases[0];
    let expected = case.sensors[0].expected.clone();
    let job = Job {
        name: "interrupted",
        scene: &case.scene,
        sensor: case.sensors[0].sensor.as_ref(),
        estimator: case.estimators[0].estimator.as_ref(),
        expected: &expected,
        budget: Budget::Samples(256 * 1000 * 2),
        alpha: 1e-4,
        replicas: 2,
        batch_size: Some(1000),
        seed: 7,
        sampler: Default::default(),
        tuning: None,
    };
    let plan = job.plan().unwrap();
    // Rounds of 1, 1, 2, 4, …, 128 batches per replica: stop once 300 of the 512 batches
    // have finished, inside the last round (batches 128..256 of each replica).
    let finished = AtomicU64::new(0);
    let stop = || finished.load(Ordering::SeqCst) >= 300;
    let sampled = |_n: u64| {
        finished.fetch_add(1, Ordering::SeqCst);
    };
    let mut live = Live::new(&job);
    live.stop = &stop;
    live.sampled = &sampled;
    let out = drive(&job, &plan, &mut live, &|| 0.0).unwrap();
    assert_eq!(out.stopped, Stopped::Interrupted);
    let complete_rounds = plan.samples_in(out.batches) * 2;
    assert_eq!(complete_rounds, 256_000);
    assert!(
        out.samples > complete_rounds && out.samples < 512_000,
        "{} samples kept, {complete_rounds} in complete rounds",
        out.samples
    );
    assert_eq!(out.samples % 1000, 0, "only whole batches are folded");
    let pooled = out.pooled.as_ref().unwrap();
    assert_eq!(pooled.values[0].total(), out.samples);
}

/// A batch answers a stop inside it: the flag is read before every sample.
#[test]
fn a_batch_is_abandoned_when_stopped_inside_it() {
    use furnace::estimators::sample_batch_until;
    use furnace::runner::Plan;
    use std::sync::atomic::{AtomicU64, Ordering};
    let suite = ResolvedSuite::from_text(BIAS_SUITE.into(), Path::new("bias.json")).unwrap();
    let case = &suite.cases[0];
    let plan = Plan {
        batch_size: 100_000,
        ..Plan::new(7, 100_000)
    };
    let checks = AtomicU64::new(0);
    let stop = || checks.fetch_add(1, Ordering::SeqCst) >= 3;
    let (scene, sensor, estimator) = (
        &case.scene,
        case.sensors[0].sensor.as_ref(),
        case.estimators[0].estimator.as_ref(),
    );
    assert!(sample_batch_until(
        scene,
        sensor,
        estimator,
        &plan,
        Default::default(),
        0,
        &stop
    )
    .is_none());
    assert_eq!(
        checks.load(Ordering::SeqCst),
        4,
        "stopped after 3 of 100 000 samples"
    );
    let whole = sample_batch_until(
        scene,
        sensor,
        estimator,
        &plan,
        Default::default(),
        0,
        &|| false,
    )
    .unwrap();
    assert_eq!(whole.samples, 100_000);
}

/// An emission whose answer leaves f64 (Le = 1e308 in a furnace of ρ = 0.5: L = 2e308)
/// is refused naming the scene, not judged against ∞.
#[test]
fn an_answer_beyond_f64_is_refused() {
    let text = BIAS_SUITE.replace(r#""le": 1.0"#, r#""le": 1e308"#);
    let m = ResolvedSuite::from_text(text, Path::new("bias.json"))
        .unwrap_err()
        .to_string();
    assert!(
        m.contains("cases[0].scene.furnace_sphere")
            && m.contains("is inf: it leaves the range of f64"),
        "{m}"
    );
}

/// The issue's "exactly one landing, 11.31 ± 11.31, PASS" (issue 9): a light tracer onto
/// a meter of radius 0.01 lands a handful of particles in 20 000 samples. Over seeds,
/// every such run (one landing included) is inconclusive, saying how few contributed.
#[test]
fn one_landing_is_inconclusive_not_a_pass() {
    let text = r#"{"name": "one", "cases": [{"name": "tiny meter",
      "scene": {"plane_under_disk": {"radius": 0.5, "height": 1.5, "le": 2.0, "albedo": 0.7}},
      "sensors": [{"irradiance_meter": {"primitive": 0, "region": {"disk": {"center": [0.3, 0.1, 0], "normal": [0, 0, 1], "radius": 0.01}}}}],
      "estimators": ["particle_bsdf"], "budget": {"samples": 20000}, "alpha": 1e-4,
      "sensitivity": {"relative_bias": 0.5}}]}"#;
    let suite = ResolvedSuite::from_text(text.into(), Path::new("one.json")).unwrap();
    let mut landings = Vec::new();
    for seed in 1..=12 {
        let run = run(&suite, seed, None);
        let o = &run.outcomes[0];
        assert_eq!(
            o.verdict,
            Verdict::Inconclusive,
            "seed {seed}: {:?}",
            o.reason
        );
        let reason = o.reason.as_deref().unwrap();
        let k: u64 = reason
            .split("only ")
            .nth(1)
            .and_then(|r| r.split(' ').next())
            .and_then(|k| k.parse().ok())
            .unwrap_or_else(|| panic!("seed {seed}: {reason}"));
        assert!(reason.contains(&format!("only {k} of 20000 samples contributed")));
        landings.push(k);
    }
    assert!(
        landings.contains(&1),
        "no seed landed exactly once: {landings:?}"
    );
}

/// Under a sky (a disk light of radius 10⁴ at height 1, E = 0.6π(1 − 10⁻⁸) ≈ 1.885) a
/// correct light tracer or NEE by area reaches the small meter through rare samples: read
/// 3e-8 or 4e-4 against 1.885, they were "FAIL by 1.6e8 standard errors" (issue 9). Their
/// sample variance rests on one or two values (skewness ≈ 100), so neither the t test nor
/// Chebyshev's bound may use it: inconclusive. BSDF sampling sees the sky in every sample
/// (a miss has probability 10⁻⁸): its constant πL lies within what a rare second value
/// explains, and it passes.
#[test]
fn a_sky_reached_by_rare_samples_is_inconclusive_not_biased() {
    let text = r#"{"name": "sky", "seed": 1, "cases": [{"name": "sky",
      "scene": {"plane_under_disk": {"radius": 1e4, "height": 1.0, "le": 0.6, "albedo": 0.7, "half_size": 10.0}},
      "sensors": [{"irradiance_meter": {"primitive": 0, "region": {"disk": {"center": [0, 0, 0], "normal": [0, 0, 1], "radius": 0.2}}}}],
      "estimators": ["path_bsdf", "path_nee", "particle_connect", "particle_mis_power"],
      "budget": {"samples": 20000}, "alpha": 1e-4, "sensitivity": {"relative_bias": 0.5, "power": 0.9}}]}"#;
    let suite = ResolvedSuite::from_text(text.into(), Path::new("sky.json")).unwrap();
    let run = run(&suite, 1, None);
    let o = &run.outcomes;
    assert_eq!(o[0].verdict, Verdict::Pass, "{:?}", o[0].reason);
    for o in &o[1..] {
        assert_eq!(
            o.verdict,
            Verdict::Inconclusive,
            "{}: {:?}",
            o.estimator,
            o.reason
        );
    }
}

/// A sphere of radius 1e-5 resting on the inside of a furnace sphere of radius 2 (every
/// surface ρ = 0.5, Le = 1: L = 2 everywhere). Pure NEE samples the wall by area, whose
/// gap to the small sphere closes as rθ² at the contact: infinite variance, which read
/// −2.1 % at 21 SE and −30 % at 145 SE (FAIL) in the stress study. The scene's contact is
/// declared (`scene::contact`): inconclusive, never a FAIL on the heavy side; BSDF
/// sampling passes.
#[test]
fn nee_at_a_face_to_face_contact_declares_its_infinite_variance() {
    let text = r#"{"name": "contact", "seed": 1, "cases": [{"name": "near contact",
      "scene": {"primitives": {"primitives": [
        {"shape": {"sphere": {"center": [0, 0, 2], "radius": 2, "inward": true}}, "material": {"lambertian": {"albedo": 0.5}}, "emission": 1.0},
        {"shape": {"sphere": {"center": [0, 0, 1e-5], "radius": 1e-5, "inward": false}}, "material": {"lambertian": {"albedo": 0.5}}, "emission": 1.0}],
        "closed": true}},
      "sensors": [{"radiance_meter": {"position": [0.3, 0.0, 1.0], "direction": [-0.3, 0.0, -1.0]}},
                  {"irradiance_meter": {"primitive": 1, "region": "whole"}}],
      "expected": {"given": [{"values": [2.0], "source": "closed furnace"}, {"values": [6.283185307179586], "source": "closed furnace"}]},
      "estimators": ["path_bsdf", "path_nee", "path_nee_solid_angle"],
      "budget": {"samples": 100000}, "alpha": 1e-4, "replicas": 8,
      "sensitivity": {"relative_bias": 0.02, "power": 0.9}}]}"#;
    let suite = ResolvedSuite::from_text(text.into(), Path::new("contact.json")).unwrap();
    for o in &run(&suite, 1, None).outcomes {
        match o.estimator.as_str() {
            "path_bsdf" => assert_eq!(o.verdict, Verdict::Pass, "{o:?}"),
            _ => {
                assert_eq!(
                    o.verdict,
                    Verdict::Inconclusive,
                    "{}: {:?}",
                    o.estimator,
                    o.reason
                );
                assert!(
                    o.diagnostics
                        .iter()
                        .any(|d| d.contains("touch a scattering surface")),
                    "{:?}",
                    o.diagnostics
                );
            }
        }
    }
}
