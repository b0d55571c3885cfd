//! The `furnace` binary: what it writes, its exit codes, and its messages on bad input.

mod common;

use common::*;
use std::time::Duration;

#[test]
fn run_writes_the_report_and_its_plots_and_exits_0() {
    let dir = scratch("run");
    file(&dir, "tiny.json", TINY);
    let o = furnace(&dir, &["run", "tiny.json", "--seed", "5"]);
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("estimate ± CI") && out.contains("passed, 0 failed"),
        "{out}"
    );
    let report = read_json(&dir.join("reports/tiny/report.json"));
    assert_eq!(report["seed"], 5);
    assert_eq!(report["furnace_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(report["partial"], false);
    let cases = report["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 6);
    for c in cases {
        for key in [
            "case",
            "scene",
            "sensor",
            "estimator",
            "samples",
            "estimate",
            "std_error",
            "expected",
            "p_value",
            "verdict",
            "seconds",
        ] {
            assert!(c.get(key).is_some(), "{key} missing from {c}");
        }
    }
    let na = cases
        .iter()
        .find(|c| c["verdict"] == "not_applicable")
        .unwrap();
    assert!(na["reason"]
        .as_str()
        .unwrap()
        .contains("delta in position and direction"));
    let md = std::fs::read_to_string(dir.join("reports/tiny/report.md")).unwrap();
    assert!(
        md.contains("| estimator | verdict | estimate | expected | p-value |"),
        "{md}"
    );
    assert!(md.contains("1/(σ²t)") && md.contains("slope"), "{md}");
    let svgs: Vec<_> = std::fs::read_dir(dir.join("reports/tiny"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    assert_eq!(svgs.len(), 6, "{svgs:?}");
    for p in &svgs {
        let svg = std::fs::read_to_string(p).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("relative RMSE"),
            "{}",
            p.display()
        );
        assert!(md.contains(p.file_name().unwrap().to_str().unwrap()));
    }
    // No temporary files are left behind.
    assert!(std::fs::read_dir(dir.join("reports/tiny"))
        .unwrap()
        .all(|e| !e.unwrap().file_name().to_string_lossy().ends_with(".tmp")));
}

#[test]
fn planted_bugs_fail_the_run_and_the_report_says_why() {
    let dir = scratch("planted");
    let suite = std::fs::canonicalize("suites/planted.json").unwrap();
    let o = furnace(&dir, &["run", suite.to_str().unwrap(), "--out", "out"]);
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("FAIL"));
    let report = read_json(&dir.join("out/report.json"));
    let failed: Vec<_> = report["cases"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["verdict"] == "fail")
        .collect();
    assert_eq!(failed.len(), 6);
    for c in &failed {
        assert_eq!(c["planted"], true, "{c}");
        assert!(c["estimator"].as_str().unwrap().starts_with("planted_"));
        // A rejection by so many standard errors, or, for an estimator with no variance
        // (the depth-limit case: within 3 bounces at ρ = 0.6 the throughput stays above
        // the default roulette's threshold, so every sample is the same), by its value.
        let why = c["reason"].as_str().unwrap();
        assert!(
            why.contains("standard errors")
                || (c["variance"] == 0.0 && why.contains("zero-variance estimator")),
            "{c}"
        );
    }
    let md = std::fs::read_to_string(dir.join("out/report.md")).unwrap();
    assert!(md.contains("`planted_missing_cosine` fails: "), "{md}");
    assert!(md.contains("(planted bug)"));
}

#[test]
fn a_malformed_suite_exits_2_naming_file_line_and_field() {
    let dir = scratch("bad");
    let bad = TINY.replace("\"albedo\": 0.5", "\"albedo\": 2.5");
    file(&dir, "bad.json", &bad);
    let o = furnace(&dir, &["run", "bad.json"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("bad.json:7:")
            && err.contains("field `cases[0].scene.furnace_sphere.albedo`: 2.5 is outside [0, 1)"),
        "{err}"
    );
    assert!(
        !dir.join("reports").exists(),
        "nothing may be written for a bad suite"
    );
    let o = furnace(&dir, &["run", "missing.json"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("missing.json: cannot read"),
        "{}",
        stderr(&o)
    );
    let o = furnace(&dir, &["run", "bad.json", "--shard", "3/3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("is not I/N with 0 ≤ I < N"),
        "{}",
        stderr(&o)
    );
    let wall = TINY.replace(
        "{\"samples\": 24000}",
        "{\"wall_time\": {\"seconds\": 1, \"max_samples\": 6000}}",
    );
    file(&dir, "wall.json", &wall);
    let o = furnace(&dir, &["run", "wall.json", "--shard", "0/2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("wall-time budget"), "{}", stderr(&o));
}

/// Normal-ish numbers around `mean` from a fixed linear congruential generator.
fn values(n: usize, mean: f64) -> Vec<f64> {
    let mut s: u64 = 12345;
    (0..n)
        .map(|_| {
            let mut sum = 0.0;
            for _ in 0..4 {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                sum += (s >> 11) as f64 / (1u64 << 53) as f64;
            }
            mean + (sum - 2.0)
        })
        .collect()
}

#[test]
fn check_gates_estimates_from_another_program() {
    let dir = scratch("check");
    let lines: String = values(400, 3.0).iter().map(|v| format!("{v}\n")).collect();
    file(&dir, "good.txt", &format!("# from my renderer\n{lines}"));
    // 400 estimates of σ ≈ 0.58 resolve a relative bias of about 5 %: a pass claims 10 %.
    let o = furnace(
        &dir,
        &["check", "--expected", "3", "good.txt", "--bias", "0.1"],
    );
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("verdict: PASS")
            && out.contains("p-value: ")
            && out.contains("interval: [")
            && out.contains("power 1.000 against a relative bias of 1e-1"),
        "{out}"
    );
    // The same numbers cannot see the default 0.5 %: inconclusive (exit 3), saying what
    // would settle it; `--inconclusive` maps that to a pass or a failure.
    let o = furnace(&dir, &["check", "--expected", "3", "good.txt"]);
    assert_eq!(o.status.code(), Some(3), "{}", stdout(&o));
    assert!(
        stdout(&o).contains("verdict: INCONCLUSIVE")
            && stdout(&o).contains("samples for power 0.9"),
        "{}",
        stdout(&o)
    );
    for (rule, code) in [("pass", 0), ("fail", 1), ("status", 3)] {
        let o = furnace(
            &dir,
            &[
                "check",
                "--expected",
                "3",
                "good.txt",
                "--inconclusive",
                rule,
            ],
        );
        assert_eq!(o.status.code(), Some(code), "{rule}: {}", stdout(&o));
    }
    let json = serde_json::to_string(&values(400, 3.2)).unwrap();
    file(&dir, "biased.json", &json);
    let o = furnace(
        &dir,
        &["check", "--expected", "3", "biased.json", "--alpha", "1e-3"],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stdout(&o));
    assert!(stdout(&o).contains("verdict: FAIL"));
    file(&dir, "nan.txt", &format!("{lines}NaN\n"));
    let o = furnace(&dir, &["check", "--expected", "3", "nan.txt"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stdout(&o).contains("1 non-finite"), "{}", stdout(&o));
    file(&dir, "junk.txt", "1.0\n2.0\nthree\n");
    let o = furnace(&dir, &["check", "--expected", "3", "junk.txt"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("junk.txt:3: \"three\" is not a number"),
        "{}",
        stderr(&o)
    );
    let o = furnace(
        &dir,
        &["check", "--expected", "3", "good.txt", "--alpha", "2"],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--alpha 2 is outside (0, 1)"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn list_schema_and_help() {
    let dir = scratch("list");
    let o = furnace(&dir, &["list"]);
    assert_eq!(o.status.code(), Some(0));
    let out = stdout(&o);
    for want in [
        "NAMED SCENES",
        "furnace_sphere",
        "albedo = 0.5",
        "SENSORS",
        "pinhole",
        "ESTIMATORS",
        "planted_missing_cosine",
        "APPLICABILITY",
        "WHY NOT",
        "delta in position",
    ] {
        assert!(out.contains(want), "{want} missing from `furnace list`");
    }
    let o = furnace(&dir, &["schema"]);
    assert_eq!(stdout(&o), furnace::suite::schema_text());
    for cmd in ["run", "merge", "list", "check", "schema"] {
        let o = furnace(&dir, &[cmd, "--help"]);
        assert_eq!(o.status.code(), Some(0), "{cmd}");
        assert!(
            stdout(&o).contains("Example"),
            "`furnace {cmd} --help` has no example"
        );
    }
}

#[test]
fn ctrl_c_writes_a_partial_report() {
    let dir = scratch("interrupt");
    let long = TINY
        .replace(
            "{\"samples\": 24000}",
            "{\"wall_time\": {\"seconds\": 60, \"max_samples\": 100000000000}}",
        )
        .replace("\"batch_size\": 128", "\"batch_size\": 4096");
    file(&dir, "long.json", &long);
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_furnace"))
        .args(["run", "long.json", "--out", "out"])
        .current_dir(&dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    let killed = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}{}", stdout(&o), stderr(&o));
    let report = read_json(&dir.join("out/report.json"));
    assert_eq!(report["partial"], true);
    assert!(!report["not_run"].as_array().unwrap().is_empty());
    let md = std::fs::read_to_string(dir.join("out/report.md")).unwrap();
    assert!(md.contains("**Partial report**"));
}

#[test]
fn a_run_without_the_power_it_claims_is_inconclusive_and_exits_3() {
    let dir = scratch("inconclusive");
    // The tiny suite's furnace claims 20 %: at 0.1 % its 6 000 samples have no power.
    file(
        &dir,
        "strict.json",
        &TINY.replacen("\"relative_bias\": 0.2}", "\"relative_bias\": 0.001}", 1),
    );
    let o = furnace(&dir, &["run", "strict.json"]);
    assert_eq!(o.status.code(), Some(3), "{}{}", stdout(&o), stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("inconclusive") && out.contains("needs ≈"),
        "{out}"
    );
    let report = read_json(&dir.join("reports/tiny/report.json"));
    let inconclusive = report["cases"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["verdict"] == "inconclusive")
        .count();
    assert!(inconclusive > 0 && report["tally"]["inconclusive"] == inconclusive);
    for (rule, code) in [("pass", 0), ("fail", 1)] {
        let o = furnace(&dir, &["run", "strict.json", "--inconclusive", rule]);
        assert_eq!(o.status.code(), Some(code), "{rule}");
    }
}
