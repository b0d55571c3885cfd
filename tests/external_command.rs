//! `furnace external --command`: any program that prints one number per measurement is
//! gated like furnace's estimators. A stand-in renderer (awk's generator seeded by the
//! chunk's seed, eight draws discarded, a Box–Muller normal) prints the furnace sphere's closed form plus noise of a chunk's size: the
//! correct one passes, and the same gate at the same budget fails its sibling with a
//! planted relative bias of 2% (the budget resolves 0.5%).

use std::path::Path;
use std::process::Command;

const SUITE: &str = r#"{"name": "command", "seed": 3, "cases": [
  {"name": "furnace", "scene": {"furnace_sphere": {"radius": 1, "le": 1, "albedo": 0.5}},
   "sensors": [{"pinhole": {"position": [0, 0, 0], "forward": [0, 0, 1], "up": [0, 1, 0], "fov_degrees": 60, "width": 1, "height": 1}}],
   "estimators": ["path_nee"], "budget": {"samples": 65536}, "alpha": 1e-4,
   "sensitivity": {"relative_bias": 0.01, "power": 0.9}}]}"#;

/// Runs the stand-in with a relative bias `bias`; returns the report and the exit status.
fn run(dir: &Path, bias: f64) -> (serde_json::Value, i32) {
    let suite = dir.join("command.json");
    std::fs::write(&suite, SUITE).unwrap();
    // σ = 0.5 per sample, so a chunk of spp samples has σ/√spp; the scene file must exist.
    let template = format!(
        "test -f {{scene}} && awk -v s={{seed}} -v n={{spp}} 'BEGIN {{ srand(s); for (i = 0; i < 8; i++) rand(); u = 1 - rand(); v = rand(); printf \"%.17g\\n\", 2.0 * (1 + {bias}) + 0.5 / sqrt(n) * sqrt(-2 * log(u)) * cos(6.283185307179586 * v) }}'"
    );
    let out = dir.join(format!("report-{bias}"));
    let status = Command::new(env!("CARGO_BIN_EXE_furnace"))
        .args(["external"])
        .arg(&suite)
        .args(["--command", &template, "--format", "pbrt-v4", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    let report =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert!(
        out.join("scenes/01-furnace-pinhole0.pbrt").exists(),
        "the scene the command read is kept"
    );
    (report, status.code().unwrap())
}

#[test]
fn a_command_renderer_is_gated_and_its_planted_bias_fails() {
    let dir = tempfile::tempdir().unwrap();
    let (good, status) = run(dir.path(), 0.0);
    let job = &good["cases"][0];
    assert_eq!(job["verdict"], "pass", "{job:#}");
    assert_eq!(status, 0);
    assert_eq!(
        job["samples"], 64,
        "65536 samples per pixel in chunks of 1024"
    );
    assert!(good["renderer"]
        .as_str()
        .unwrap()
        .starts_with("command `test -f"));
    let resolution = job["power"]["resolution"].as_f64().unwrap();
    assert!(resolution < 0.01, "the budget resolves {resolution}");

    let (bad, status) = run(dir.path(), 0.02);
    let job = &bad["cases"][0];
    assert_eq!(job["verdict"], "fail", "{job:#}");
    assert_eq!(status, 1);
}

#[test]
fn a_command_that_prints_the_wrong_count_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let suite = dir.path().join("command.json");
    std::fs::write(&suite, SUITE).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_furnace"))
        .arg("external")
        .arg(&suite)
        .args(["--command", "echo 1 2", "--out"])
        .arg(dir.path().join("r"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("2 values for a sensor of 1 measurements"),
        "{err}"
    );
}
