//! Suite files: the shipped suites resolve; malformed suites are refused before any
//! sampling, with a message that names the file, the line and the field.

use furnace::suite::{ResolvedSuite, Suite};
use std::path::Path;

#[test]
fn the_shipped_suites_resolve() {
    for file in [
        "suites/quick.json",
        "suites/standard.json",
        "suites/planted.json",
        "suites/stress.json",
        "suites/stress-dynamic-range.json",
        "suites/rqmc.json",
    ] {
        let s = ResolvedSuite::load(Path::new(file)).unwrap_or_else(|e| panic!("{e}"));
        assert!(!s.cases.is_empty());
        for c in &s.cases {
            for sensor in &c.sensors {
                assert_eq!(sensor.expected.len(), sensor.sensor.measurements());
                assert!(sensor.expected.iter().all(|v| v.is_finite()));
            }
        }
    }
}

fn refusal(text: &str) -> String {
    ResolvedSuite::from_text(text.into(), Path::new("bad.json"))
        .expect_err("a malformed suite was accepted")
        .to_string()
}

/// A valid suite, one case per line so that errors have distinct lines.
const GOOD: &str = r#"{
  "name": "x",
  "cases": [
    {
      "name": "c",
      "scene": {"furnace_sphere": {"radius": 1.0, "le": 1.0, "albedo": 0.5}},
      "sensors": [{"radiance_meter": {"position": [0, 0, 0], "direction": [1, 0, 0]}}],
      "estimators": ["path_uniform"],
      "budget": {"samples": 100},
      "alpha": 1e-4
    }
  ]
}"#;

fn with(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "{from}");
    GOOD.replace(from, to)
}

#[test]
fn the_good_suite_is_good() {
    ResolvedSuite::from_text(GOOD.into(), Path::new("good.json")).unwrap();
}

#[test]
fn bad_json_names_the_line() {
    let msg = refusal(&with(
        "\"estimators\": [\"path_uniform\"],",
        "\"estimators\": [,],",
    ));
    assert!(msg.starts_with("bad.json:8:"), "{msg}");
    assert!(msg.contains("field `cases[0].estimators"), "{msg}");
    assert!(msg.contains("expected value"), "{msg}");
}

#[test]
fn an_unknown_field_is_named_with_its_line() {
    let msg = refusal(&with("\"alpha\": 1e-4", "\"alpha\": 1e-4, \"colour\": 1"));
    assert!(msg.starts_with("bad.json:10:"), "{msg}");
    assert!(msg.contains("unknown field `colour`"), "{msg}");
    assert!(msg.contains("field `cases[0].colour`"), "{msg}");
    let msg = refusal(&with(
        "\"radius\": 1.0,",
        "\"radius\": 1.0, \"radious\": 2,",
    ));
    assert!(msg.contains("unknown field `radious`"), "{msg}");
    assert!(
        msg.contains("cases[0].scene.furnace_sphere.radious"),
        "{msg}"
    );
}

#[test]
fn an_unknown_scene_is_named() {
    let msg = refusal(&with("furnace_sphere", "furnace_cube"));
    assert!(msg.starts_with("bad.json:6:"), "{msg}");
    assert!(msg.contains("unknown variant `furnace_cube`"), "{msg}");
    assert!(
        msg.contains("plane_under_disk"),
        "the known names are listed: {msg}"
    );
}

#[test]
fn an_unknown_estimator_is_named() {
    let msg = refusal(&with("path_uniform", "magic"));
    assert!(msg.starts_with("bad.json:8:"), "{msg}");
    assert!(msg.contains("unknown estimator `magic`"), "{msg}");
    assert!(msg.contains("field `cases[0].estimators[0]`"), "{msg}");
}

#[test]
fn an_unknown_sensor_is_named() {
    let msg = refusal(&with("radiance_meter", "lux_meter"));
    assert!(msg.starts_with("bad.json:7:"), "{msg}");
    assert!(msg.contains("unknown variant `lux_meter`"), "{msg}");
}

#[test]
fn a_missing_field_is_named() {
    let msg = refusal(&with("\"budget\": {\"samples\": 100},", ""));
    assert!(msg.contains("missing field `budget`"), "{msg}");
    assert!(msg.contains("field `cases[0]`"), "{msg}");
}

#[test]
fn out_of_range_parameters_name_the_field_line_and_range() {
    for (from, to, line, field, range) in [
        (
            "\"albedo\": 0.5",
            "\"albedo\": 1.5",
            6,
            "cases[0].scene.furnace_sphere.albedo",
            "[0, 1)",
        ),
        (
            "\"radius\": 1.0",
            "\"radius\": -2",
            6,
            "cases[0].scene.furnace_sphere.radius",
            "(0, ∞)",
        ),
        (
            "\"alpha\": 1e-4",
            "\"alpha\": 1.5",
            10,
            "cases[0].alpha",
            "(0, 1)",
        ),
        (
            "\"samples\": 100",
            "\"samples\": 1",
            9,
            "cases[0].budget.samples",
            "[16,",
        ),
        (
            "\"direction\": [1, 0, 0]",
            "\"direction\": [0, 0, 0]",
            7,
            "cases[0].sensors[0].radiance_meter.direction",
            "non-zero",
        ),
    ] {
        let msg = refusal(&with(from, to));
        assert!(msg.starts_with(&format!("bad.json:{line}:")), "{msg}");
        assert!(msg.contains(&format!("field `{field}`")), "{msg}");
        assert!(msg.contains(range), "{msg}");
    }
}

#[test]
fn a_non_finite_number_is_refused_with_its_line() {
    let msg = refusal(&with("\"le\": 1.0", "\"le\": 1e999"));
    assert!(msg.starts_with("bad.json:6:"), "{msg}");
    assert!(msg.contains("number out of range"), "{msg}");
    assert!(msg.contains("cases[0].scene.furnace_sphere.le"), "{msg}");
    let msg = refusal(&with("\"le\": 1.0", "\"le\": NaN"));
    assert!(msg.starts_with("bad.json:6:"), "{msg}");
}

#[test]
fn an_empty_suite_and_duplicate_names_are_refused() {
    let msg = refusal(r#"{"name": "x", "cases": []}"#);
    assert!(
        msg.contains("field `cases`: the suite has no cases"),
        "{msg}"
    );
    let case = &GOOD[GOOD.find("    {").unwrap()..GOOD.rfind("  ]").unwrap()];
    let twice = GOOD.replace(case, &format!("{},\n{case}", case.trim_end()));
    let msg = refusal(&twice);
    assert!(msg.contains("field `cases[1].name`"), "{msg}");
    assert!(msg.contains("names must be unique"), "{msg}");
    let msg = refusal(&with(
        "[\"path_uniform\"]",
        "[\"path_uniform\", \"path_nee\", \"path_uniform\"]",
    ));
    assert!(
        msg.contains("field `cases[0].estimators[2]`: `path_uniform` is listed twice"),
        "{msg}"
    );
}

#[test]
fn problems_found_when_resolving_name_the_field() {
    // A meter that does not lie on the primitive it names.
    let msg = refusal(&with(
        "{\"radiance_meter\": {\"position\": [0, 0, 0], \"direction\": [1, 0, 0]}}",
        "{\"irradiance_meter\": {\"primitive\": 0, \"region\": {\"disk\": {\"center\": [0, 0, 0.5], \"normal\": [0, 0, 1], \"radius\": 0.1}}}}",
    ));
    assert!(msg.starts_with("bad.json:7:"), "{msg}");
    assert!(
        msg.contains("field `cases[0].sensors[0].irradiance_meter`"),
        "{msg}"
    );
    assert!(msg.contains("does not lie flat on primitive 0"), "{msg}");
    // A scene without a closed form needs given values.
    let msg = refusal(&with(
        "{\"furnace_sphere\": {\"radius\": 1.0, \"le\": 1.0, \"albedo\": 0.5}}",
        "{\"primitives\": {\"primitives\": [{\"shape\": {\"sphere\": {\"center\": [0,0,0], \"radius\": 2, \"inward\": true}}, \"material\": \"black\", \"emission\": 1}], \"closed\": true}}",
    ));
    assert!(msg.contains("field `cases[0].expected`"), "{msg}");
    assert!(msg.contains("has no closed form"), "{msg}");
    // A closed enclosure of albedo 1 keeps all its light: its walks never end (issue 10).
    let msg = refusal(&with(
        "{\"furnace_sphere\": {\"radius\": 1.0, \"le\": 1.0, \"albedo\": 0.5}}",
        "{\"primitives\": {\"primitives\": [{\"shape\": {\"sphere\": {\"center\": [0,0,0], \"radius\": 2, \"inward\": true}}, \"material\": {\"lambertian\": {\"albedo\": 1.0}}, \"emission\": 1}], \"closed\": true}}",
    ));
    assert!(
        msg.contains("field `cases[0].scene.primitives.closed`"),
        "{msg}"
    );
    assert!(msg.contains("never ends"), "{msg}");
    // Given values must match the sensors.
    let msg = refusal(&with(
        "\"alpha\": 1e-4",
        "\"alpha\": 1e-4, \"expected\": {\"given\": [{\"values\": [1, 2], \"source\": \"me\"}]}",
    ));
    assert!(
        msg.contains("field `cases[0].expected.given[0].values`"),
        "{msg}"
    );
    assert!(
        msg.contains("2 values for a sensor of 1 measurements"),
        "{msg}"
    );
}

#[test]
fn parse_keeps_what_it_reads() {
    let s = Suite::parse(GOOD, Path::new("good.json")).unwrap();
    assert_eq!(s.seed, 1);
    assert_eq!(s.cases[0].replicas, 8);
    assert_eq!(s.cases[0].estimators[0].as_str(), "path_uniform");
}

#[test]
fn the_readme_example_is_a_valid_suite() {
    let readme = std::fs::read_to_string("README.md").unwrap();
    let start = readme
        .find("```json\n")
        .expect("a JSON example in the README")
        + 8;
    let end = start + readme[start..].find("```").unwrap();
    let s = ResolvedSuite::from_text(readme[start..end].into(), Path::new("README.md"))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.cases.len(), 3);
    assert_eq!(s.cases[2].sensors[0].expected, vec![4.0]);
}
