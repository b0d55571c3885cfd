//! The stress study's pieces: sweeps expand into cases (and refuse what they cannot
//! expand, naming the field), the stress report finds each series' breaking point with
//! the gate's reason, a case's roulette rule and depth limit reach its estimators, the
//! bounce terms `Tᵏ Le` are judged against `ρᵏ Le`.

use furnace::gate::Verdict;
use furnace::report::{BreakReason, Report};
use furnace::suite::{run_suite, Quiet, ResolvedSuite, RunOptions, SuiteRun};
use std::path::Path;
use std::sync::atomic::AtomicBool;

fn resolve(text: &str) -> Result<ResolvedSuite, String> {
    ResolvedSuite::from_text(text.to_owned(), Path::new("stress-test.json"))
        .map_err(|e| e.to_string())
}

fn run(suite: &ResolvedSuite) -> SuiteRun {
    let stop = AtomicBool::new(false);
    let options = RunOptions {
        seed: suite.suite.seed,
        stop: &stop,
        family: None,
    };
    run_suite(suite, &options, &Quiet).unwrap()
}

/// A furnace sphere swept in scale, its radius and the meter's position together.
const SCALE: &str = r#"{
  "name": "scale",
  "seed": 4,
  "sweeps": [
    {
      "parameter": "scale",
      "how": "multiply",
      "vary": ["/scene/furnace_sphere/radius", "/sensors/0/radiance_meter/position"],
      "values": {"log_range": {"from": 1e-6, "to": 1e6, "steps": 3}},
      "case": {
        "name": "furnace",
        "scene": {"furnace_sphere": {"radius": 2.0, "le": 1.0, "albedo": 0.5}},
        "sensors": [{"radiance_meter": {"position": [0.2, -0.1, 0.3], "direction": [1, 2, -0.5]}}],
        "estimators": ["path_nee", "planted_pdf_off_by_factor"],
        "budget": {"samples": 20000},
        "alpha": 1e-4,
        "sensitivity": {"relative_bias": 0.05},
        "replicas": 4
      }
    }
  ]
}"#;

#[test]
fn a_sweep_expands_into_named_cases_with_its_fields_scaled() {
    let s = resolve(SCALE).unwrap();
    let names: Vec<&str> = s.cases.iter().map(|c| c.spec.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "furnace · scale = 1e-6",
            "furnace · scale = 1e0",
            "furnace · scale = 1e6"
        ]
    );
    let v = serde_json::to_value(&s.cases[2].spec).unwrap();
    assert_eq!(v["scene"]["furnace_sphere"]["radius"], 2e6);
    assert_eq!(
        v["sensors"][0]["radiance_meter"]["position"],
        serde_json::json!([0.2e6, -0.1e6, 0.3e6])
    );
    // Fields not varied keep the base case's values.
    assert_eq!(v["scene"]["furnace_sphere"]["albedo"], 0.5);
    let points = s.suite.sweep_points(0);
    assert_eq!(points.len(), 3);
    assert_eq!(points[0].1.value, 1e-6);
}

#[test]
fn a_sweep_that_cannot_expand_is_refused_naming_the_field() {
    let bad_pointer = SCALE.replace("/scene/furnace_sphere/radius", "/scene/furnace_sphere/size");
    let e = resolve(&bad_pointer).unwrap_err();
    assert!(
        e.contains("sweeps[0].vary[0]") && e.contains("names no field"),
        "{e}"
    );
    let bad_range = SCALE.replace("\"from\": 1e-6", "\"from\": -1e-6");
    let e = resolve(&bad_range).unwrap_err();
    assert!(e.contains("sweeps[0].values.log_range.to"), "{e}");
    // A value that makes the case invalid names the value.
    let negative = SCALE.replace("\"how\": \"multiply\",", "").replace(
        "\"vary\": [\"/scene/furnace_sphere/radius\", \"/sensors/0/radiance_meter/position\"]",
        "\"vary\": [\"/scene/furnace_sphere/albedo\"]",
    );
    let e = resolve(&negative).unwrap_err();
    assert!(
        e.contains("sweeps[0].case.scene.furnace_sphere.albedo") && e.contains("at scale = 1e0"),
        "{e}"
    );
}

/// The f64 path tracer passes at every scale from 1e-6 to 1e6; the planted bug (each
/// pdf doubled: `L = Le/(1 − ρ/2)`, a third low) breaks at the first value, and the
/// report says bias.
#[test]
fn the_stress_report_finds_breaking_points_with_the_gates_reason() {
    let s = resolve(SCALE).unwrap();
    let run = run(&s);
    let report = Report::new(&s, &run);
    assert_eq!(report.sweeps.len(), 1);
    let study = &report.sweeps[0];
    assert_eq!(study.values, [1e-6, 1.0, 1e6]);
    let series = |name: &str| study.series.iter().find(|s| s.estimator == name).unwrap();
    let good = series("path_nee");
    assert!(
        good.points.iter().all(|p| p.verdict == Verdict::Pass),
        "{good:?}"
    );
    assert!(good.breaking.is_none());
    for p in &good.points {
        let (lo, hi) = (p.bias_low.unwrap(), p.bias_high.unwrap());
        assert!(lo <= 0.0 && 0.0 <= hi, "{p:?}");
    }
    let bug = series("planted_pdf_off_by_factor");
    let b = bug.breaking.as_ref().expect("the planted bug breaks");
    assert_eq!(
        (b.value, b.verdict, b.why),
        (1e-6, Verdict::Fail, BreakReason::Bias)
    );
    assert!(b.from_start);
    let bias = bug.points[0].relative_bias.unwrap();
    assert!((bias + 1.0 / 3.0).abs() < 0.02, "{bias}");
    let files = report.files().unwrap();
    let md = files
        .iter()
        .find(|(n, _)| n == "stress.md")
        .map(|(_, b)| String::from_utf8_lossy(b).into_owned())
        .unwrap();
    assert!(md.contains("| furnace | radiance_meter[0] | `planted_pdf_off_by_factor` (planted) | scale = 1e-6 (first value) | **FAIL** | bias |"), "{md}");
    assert!(md.contains("pass at every value"), "{md}");
    assert!(files.iter().any(|(n, _)| n.ends_with(".bias.svg")));
}

/// A sphere of albedo 0.9 (two zones of their own emission, so that a path's value is
/// not one of a few: a furnace's are, and give no tail to fit) under a constant survival
/// `q` from bounce 0: `q = 0.95` has finite variance, `q = 0.5 ≤ ρ²` infinite, which the
/// roulette diagnostic names and the tail index shows.
const ROULETTE: &str = r#"{
  "name": "roulette",
  "seed": 2,
  "sweeps": [
    {
      "parameter": "q",
      "vary": ["/roulette/on/survival/constant"],
      "values": {"list": [0.95, 0.5]},
      "case": {
        "name": "furnace",
        "scene": {"split_sphere": {"radius": 1.0, "upper": {"le": 1.0, "albedo": 0.9}, "lower": {"le": 0.2, "albedo": 0.9}}},
        "sensors": [{"radiance_meter": {"position": [0.2, -0.1, 0.3], "direction": [1, 2, -0.5]}}],
        "estimators": ["path_bsdf"],
        "budget": {"samples": 40000},
        "alpha": 1e-4,
        "sensitivity": {"relative_bias": 0.2},
        "replicas": 4,
        "roulette": {"on": {"start_depth": 0, "survival": {"constant": 0.9}}}
      }
    }
  ]
}"#;

#[test]
fn the_roulette_rule_is_a_suite_parameter() {
    let s = resolve(ROULETTE).unwrap();
    let names: Vec<String> = s
        .cases
        .iter()
        .map(|c| c.estimators[0].estimator.name())
        .collect();
    assert!(
        names[0].contains("q = 0.95") && names[1].contains("q = 0.5"),
        "{names:?}"
    );
    let run = run(&s);
    let finite = &run.outcomes[0];
    let infinite = &run.outcomes[1];
    assert!(finite.diagnostics.is_empty(), "{:?}", finite.diagnostics);
    assert!(
        infinite
            .diagnostics
            .iter()
            .any(|d| d.contains("variance is infinite")),
        "{:?}",
        infinite.diagnostics
    );
    assert!(
        infinite.tail.unwrap().k > finite.tail.unwrap().k,
        "{:?} vs {:?}",
        infinite.tail,
        finite.tail
    );
    // "off" in a closed scene needs a depth limit.
    let off = ROULETTE.replace(
        "\"roulette\": {\"on\": {\"start_depth\": 0, \"survival\": {\"constant\": 0.9}}}",
        "\"roulette\": \"off\", \"max_depth\": 5",
    );
    let off = off.replace(
        "\"vary\": [\"/roulette/on/survival/constant\"]",
        "\"vary\": [\"/scene/split_sphere/radius\"]",
    );
    let s = resolve(&off).unwrap();
    let e = &s.cases[0].estimators[0];
    assert_eq!(e.estimator.max_depth(), Some(5));
    assert!(
        !e.estimator.name().contains("roulette"),
        "{}",
        e.estimator.name()
    );
    // Planted bugs take no options.
    let planted = ROULETTE.replace("\"path_bsdf\"", "\"planted_pdf_off_by_factor\"");
    let e = resolve(&planted).unwrap_err();
    assert!(
        e.contains("sweeps[0].case.estimators[0]") && e.contains("takes no roulette"),
        "{e}"
    );
}

/// Bounce terms of a furnace (ρ = 0.8, Le = 1): `Tᵏ Le = 0.8ᵏ`, each judged on its own.
const BOUNCES: &str = r#"{
  "name": "bounces",
  "seed": 9,
  "cases": [
    {
      "name": "furnace",
      "scene": {"furnace_sphere": {"radius": 1.0, "le": 1.0, "albedo": 0.8}},
      "sensors": [{"radiance_meter": {"position": [0.2, -0.1, 0.3], "direction": [1, 2, -0.5]}}],
      "estimators": ["path_bsdf", "path_nee"],
      "budget": {"samples": 40000},
      "alpha": 1e-4,
      "sensitivity": {"relative_bias": 0.1},
      "replicas": 4,
      "roulette": "off",
      "max_depth": 4,
      "depth_resolved": true
    }
  ]
}"#;

#[test]
fn bounce_terms_are_judged_against_their_closed_forms() {
    let s = resolve(BOUNCES).unwrap();
    let e = &s.cases[0].estimators[0];
    let (values, source) = e.expected(0, &s.cases[0].sensors[0]);
    let want: Vec<f64> = (0..=4).map(|k| 0.8f64.powi(k)).collect();
    for (v, w) in values.iter().zip(&want) {
        assert!((v - w).abs() < 1e-9, "{values:?}");
    }
    assert_eq!(values.len(), 5);
    assert!(source.contains("bounce term"), "{source}");
    for o in &run(&s).outcomes {
        assert_eq!(o.verdict, Verdict::Pass, "{o:?}");
        assert_eq!(o.measurements, 5, "one value per bounce term");
    }
    // Sibling: the same gate against the terms of ρ = 0.85 (the k-th off by (0.85/0.8)ᵏ,
    // 6 % at k = 1) rejects.
    let wrong = BOUNCES.replace("\"albedo\": 0.8", "\"albedo\": 0.85");
    let mut s2 = resolve(&wrong).unwrap();
    let right = resolve(BOUNCES).unwrap();
    s2.cases[0].scene = right.cases[0].scene.clone();
    for o in &run(&s2).outcomes {
        assert_eq!(o.verdict, Verdict::Fail, "{o:?}");
    }
    // Bounce terms need a depth limit.
    let e = resolve(&BOUNCES.replace("\"max_depth\": 4,", "")).unwrap_err();
    assert!(
        e.contains("depth_resolved") && e.contains("max_depth"),
        "{e}"
    );
}
