//! Shared by the CLI and shard tests: a tiny suite, scratch folders, and reports with
//! their timing fields taken out (the only numbers that may differ between runs).

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Two cases, tiny budgets: a sample-count budget and a target-RSE budget that stops
/// before its cap, with a camera (several measurements) and a not-applicable pair.
pub const TINY: &str = r#"{
  "name": "tiny",
  "seed": 5,
  "cases": [
    {
      "name": "furnace",
      "scene": {"furnace_sphere": {"radius": 1.0, "le": 1.0, "albedo": 0.5}},
      "sensors": [
        {"radiance_meter": {"position": [0.2, -0.1, 0.3], "direction": [1, 2, -0.5]}},
        {"irradiance_meter": {"primitive": 0, "region": "whole"}}
      ],
      "estimators": ["path_nee", "particle_connect"],
      "budget": {"samples": 24000},
      "alpha": 1e-4,
      "sensitivity": {"relative_bias": 0.2},
      "replicas": 3,
      "batch_size": 128
    },
    {
      "name": "disk",
      "scene": {"plane_under_disk": {}},
      "sensors": [{"pinhole": {"position": [0, 0, 1], "forward": [0, 0, -1], "up": [0, 1, 0], "fov_degrees": 33.4, "width": 2, "height": 2}}],
      "estimators": ["path_nee", "particle_connect"],
      "budget": {"target_rse": {"relative_std_error": 0.01, "max_samples": 100000}},
      "alpha": 1e-4,
      "sensitivity": {"relative_bias": 0.25},
      "replicas": 4,
      "batch_size": 256
    }
  ]
}"#;

/// A fresh scratch folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("furnace-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `text` to `dir/name` and returns the path.
pub fn file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Runs the built `furnace` binary in `dir`.
pub fn furnace(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_furnace"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the furnace binary runs")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The JSON with every measured time (and the shard count) removed.
pub fn without_timing(mut v: serde_json::Value) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                for key in [
                    "seconds",
                    "thread_seconds",
                    "time_per_sample",
                    "efficiency",
                    "tuning_seconds",
                    "shards",
                ] {
                    m.remove(key);
                }
                m.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    strip(&mut v);
    v
}

pub fn read_json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}
