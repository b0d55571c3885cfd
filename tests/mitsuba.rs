//! Mitsuba 3 (pinned at 3.9.1) gated end to end: `furnace external` exports the suites'
//! scenes (the furnace sphere, a plane under a disk light: radiance meter, irradiance
//! meter, 1×1 camera; a 2×2 camera under a tilted rectangle light), renders them with
//! Mitsuba's `path` and `ptracer` in chunks of independent seeds, and judges the chunk
//! means with the gate. Each verdict is compared with the one recorded below with its
//! explanation; a changed verdict fails the test, naming it.
//!
//! Mitsuba comes from the virtual environment `scripts/mitsuba_venv.sh` makes under
//! `target/mitsuba-venv` (`.ci/run` runs it first; here it is run again, which does
//! nothing when Mitsuba is already there, and installs it on a fresh clone). Without
//! python3, venv and PyPI the test fails with the script's message: it never passes
//! without having run Mitsuba. `FURNACE_PYTHON` points it at another Python with Mitsuba.

use furnace::export::{export_suite, Format, MitsubaRenderer, Renderer};
use furnace::suite::ResolvedSuite;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The Python with Mitsuba 3.9.1: installed on first use.
fn python() -> PathBuf {
    if let Some(p) = std::env::var_os("FURNACE_PYTHON") {
        return p.into();
    }
    let out = Command::new("scripts/mitsuba_venv.sh")
        .output()
        .expect("scripts/mitsuba_venv.sh runs");
    assert!(
        out.status.success(),
        "scripts/mitsuba_venv.sh could not install Mitsuba 3.9.1 into target/mitsuba-venv (it needs python3 with venv and pip, and PyPI):\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    PathBuf::from(String::from_utf8(out.stdout).unwrap().trim())
}

/// What each job concluded, recorded with why: (case, sensor index, integrator, verdict).
/// The fails were each traced to Mitsuba 3.9.1 (not the export nor the harness):
const SCALAR_VERDICTS: &[(&str, usize, &str, &str, &str)] = &[
    ("furnace sphere", 0, "path", "fail",
     "Mitsuba's sphere: +0.4% at radius 1 (0 at radius 0.1 and 10, +0.3% at 100; the furnace box passes): the bias appears from the second bounce on, on rays leaving the sphere's surface"),
    ("furnace sphere", 0, "ptracer", "not_applicable", "no light path reaches a radiance meter"),
    ("furnace sphere", 1, "path", "fail", "the same sphere bias, +0.8%"),
    ("furnace sphere", 1, "ptracer", "fail",
     "Mitsuba's irradiancemeter::sample_direction returns the weight π whatever the distance and angle (not We·cos/pdf): ×8.4 here"),
    ("furnace sphere", 2, "path", "fail", "the same sphere bias, +0.8%"),
    ("furnace sphere", 2, "ptracer", "pass", "light tracing: its 1% resolution does not see the 0.4% sphere bias"),
    ("plane under a disk light", 0, "path", "pass", ""),
    ("plane under a disk light", 0, "ptracer", "not_applicable", "no light path reaches a radiance meter"),
    ("plane under a disk light", 1, "path", "pass", ""),
    ("plane under a disk light", 1, "ptracer", "fail", "irradiancemeter::sample_direction again: ×7.7 here"),
    ("plane under a disk light", 2, "path", "pass", ""),
    ("plane under a disk light", 2, "ptracer", "pass", ""),
];

const CAMERA_VERDICTS: &[(&str, usize, &str, &str, &str)] = &[(
    "plane under a tilted rectangle light",
    0,
    "path",
    "pass",
    "rows and columns differ by ≈ 10%: a flipped or mirrored image would fail",
)];

/// The LLVM variant at 16 384 samples per pixel a chunk (a JIT render call costs ≈ 3 ms of
/// tracing, so small chunks would spend the budget on calls; float32 accumulation stays
/// unbiased there, its rounding errors of random sign adding to ≈ λ√k·2⁻²⁴ ≈ 4e-5 with
/// λ = 5, Higham & Mary, SIAM J. Sci. Comput. 41(5), 2019). Its sphere bias is smaller
/// (+0.1%); `a|b`: either, for a bias at the edge of the budget's resolution.
const LLVM_VERDICTS: &[(&str, usize, &str, &str, &str)] = &[
    (
        "furnace sphere",
        0,
        "path",
        "pass|fail",
        "Mitsuba's sphere again, +0.04% here: at the edge of the resolution (8e-4)",
    ),
    (
        "furnace sphere",
        0,
        "ptracer",
        "not_applicable",
        "no light path reaches a radiance meter",
    ),
    (
        "furnace sphere",
        1,
        "path",
        "fail",
        "the sphere bias, +0.1%",
    ),
    (
        "furnace sphere",
        1,
        "ptracer",
        "fail",
        "irradiancemeter::sample_direction: ×8.4",
    ),
    (
        "furnace sphere",
        2,
        "path",
        "fail",
        "the sphere bias, +0.1%",
    ),
    ("furnace sphere", 2, "ptracer", "pass", ""),
    ("plane under a disk light", 0, "path", "pass", ""),
    (
        "plane under a disk light",
        0,
        "ptracer",
        "not_applicable",
        "no light path reaches a radiance meter",
    ),
    ("plane under a disk light", 1, "path", "pass", ""),
    (
        "plane under a disk light",
        1,
        "ptracer",
        "fail",
        "irradiancemeter::sample_direction: ×7.7",
    ),
    ("plane under a disk light", 2, "path", "pass", ""),
    ("plane under a disk light", 2, "ptracer", "pass", ""),
];

/// Runs `furnace external` and returns its report and exit status.
fn external(suite: &str, out: &Path, args: &[&str]) -> (Value, i32) {
    let status = Command::new(env!("CARGO_BIN_EXE_furnace"))
        .args(["external", suite, "--renderer", "mitsuba3", "--out"])
        .arg(out)
        .arg("--python")
        .arg(python())
        .args(args)
        .status()
        .expect("furnace runs");
    let text = std::fs::read_to_string(out.join("report.json")).expect("a report is written");
    assert!(out.join("report.md").exists());
    (
        serde_json::from_str(&text).unwrap(),
        status.code().unwrap_or(-1),
    )
}

/// Prints the closing table and compares it with `expected`.
fn check(report: &Value, expected: &[(&str, usize, &str, &str, &str)]) {
    let renderer = report["renderer"].as_str().unwrap_or_default();
    assert!(
        renderer.starts_with("Mitsuba 3.9.1"),
        "the report names the renderer: {renderer:?}"
    );
    let cases = report["cases"].as_array().unwrap();
    println!("{renderer}\n| case | sensor | integrator | estimate | expected | z | verdict |\n|---|---|---|---|---|---|---|");
    let mut wrong = Vec::new();
    for c in cases {
        let integrator = c["estimator"]
            .as_str()
            .unwrap()
            .rsplit(' ')
            .next()
            .unwrap()
            .to_string();
        let (case, k, verdict) = (
            c["case"].as_str().unwrap(),
            c["sensor_index"].as_u64().unwrap() as usize,
            c["verdict"].as_str().unwrap(),
        );
        let z = match (c["estimate"].as_f64(), c["std_error"].as_f64()) {
            (Some(e), Some(s)) if s > 0.0 => {
                format!("{:+.1}", (e - c["expected"].as_f64().unwrap()) / s)
            }
            _ => "—".into(),
        };
        println!(
            "| {case} | {}[{k}] | {integrator} | {} | {} | {z} | {verdict} |",
            c["sensor"].as_str().unwrap(),
            c["estimate"],
            c["expected"]
        );
        match expected
            .iter()
            .find(|e| e.0 == case && e.1 == k && e.2 == integrator)
        {
            Some(e) if e.3.split('|').any(|v| v == verdict) => {}
            Some(e) => wrong.push(format!(
                "{case} / sensor {k} / {integrator}: {verdict}, recorded {} ({}); reason: {}",
                e.3, e.4, c["reason"]
            )),
            None => wrong.push(format!(
                "{case} / sensor {k} / {integrator}: no recorded verdict"
            )),
        }
    }
    assert_eq!(cases.len(), expected.len(), "one job per recorded verdict");
    assert!(wrong.is_empty(), "verdicts changed:\n{}", wrong.join("\n"));
}

#[test]
fn mitsuba_scalar_rgb_path_and_ptracer_on_the_exported_scenes() {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("mitsuba-scalar");
    let (report, status) = external(
        "suites/mitsuba.json",
        &out,
        &["--integrator", "path", "--integrator", "ptracer"],
    );
    check(&report, SCALAR_VERDICTS);
    assert_eq!(status, 1, "a failed job exits 1");
}

#[test]
fn mitsuba_images_are_not_flipped() {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("mitsuba-camera");
    let (report, status) = external(
        "suites/mitsuba-camera.json",
        &out,
        &["--integrator", "path"],
    );
    check(&report, CAMERA_VERDICTS);
    assert_eq!(status, 0);
}

/// The same scenes on the LLVM variant, which needs libLLVM ≥ 16 (`apt-get install
/// libllvm19`), not on the CI machine: `cargo test --release --test mitsuba -- --ignored`.
#[test]
#[ignore = "needs libLLVM >= 16 for Mitsuba's llvm_ad_rgb (apt-get install libllvm19)"]
fn mitsuba_llvm_ad_rgb_path_and_ptracer_on_the_exported_scenes() {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("mitsuba-llvm");
    let (report, _) = external(
        "suites/mitsuba.json",
        &out,
        &[
            "--variant",
            "llvm_ad_rgb",
            "--spp",
            "16384",
            "--integrator",
            "path",
            "--integrator",
            "ptracer",
        ],
    );
    check(&report, LLVM_VERDICTS);
}

/// The XML file and the Python dictionary of every exported scene are one scene: at the
/// same seed and samples they render the same values (to float32 rounding of the film).
#[test]
fn the_xml_file_and_the_dictionary_render_alike() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("mitsuba-xml");
    std::fs::create_dir_all(&dir).unwrap();
    let mut mi = MitsubaRenderer::start(&python(), &dir, "scalar_rgb").unwrap();
    for suite in ["suites/mitsuba.json", "suites/mitsuba-camera.json"] {
        let export = export_suite(
            &ResolvedSuite::load(Path::new(suite)).unwrap(),
            Format::Mitsuba3,
        );
        for (name, bytes) in &export.files {
            std::fs::write(dir.join(name), bytes).unwrap();
        }
        for e in &export.manifest.exported {
            let path = serde_json::json!({"type": "path", "max_depth": -1, "rr_depth": 5});
            mi.load(&dir.join(&e.files[1]), &path, e.measurements)
                .unwrap();
            let dict = mi.render(64, &[77]).unwrap().values.remove(0);
            let xml = mi.render_xml(&dir.join(&e.files[0]), 64, 77).unwrap();
            for (a, b) in dict.iter().zip(&xml) {
                assert!(
                    (a - b).abs() <= 1e-6 * a.abs().max(1e-3),
                    "{}: the dictionary renders {dict:?}, the XML {xml:?}",
                    e.files[0]
                );
            }
            assert!(dict.iter().all(|v| *v > 0.0), "{}: {dict:?}", e.files[0]);
        }
    }
}
