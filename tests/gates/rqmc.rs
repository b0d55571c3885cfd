//! Randomized quasi-Monte Carlo (the `"sobol"` sampler): its verdict is calibrated, it
//! rejects the planted bugs at the budget a correct estimator passes, and its error falls
//! faster than Monte Carlo's.
//!
//! Under the Sobol sampler the gate tests the replicas' means by Student's t on `R − 1`
//! degrees of freedom (`gate::judge_replicas`). Cases: the plane under a disk light
//! (`radius 0.5, height 1.5, Le 2, ρ 0.7`), next-event estimation, a radiance meter and a
//! 1×1 camera, at direct lighting (`max_depth` 1: the pixel jitter and the light sample,
//! a smooth integrand in 2 or 4 dimensions; at full depth this scene has no second
//! bounce, the disk being black); and the furnace sphere of albedo 0.9, whose walks of
//! ten bounces on average run past the 64 scrambled dimensions and pad with PCG, cut by
//! roulette (the test that padding keeps the estimate unbiased and the replicas
//! independent).
//!
//! False-positive rates: each KS test of a correct estimator's p-values and each gate of
//! a correct estimator runs at the binary's per-gate α ([`super::budget::alpha`]),
//! counted in [`GATES`]. The siblings (which must reject) are the KS test of a 1 %
//! biased estimator's p-values, of the correct estimator judged by the per-sample t test
//! (which ignores that the samples of a replica are dependent: its p-values pile up near
//! 1), and of the replica t with half its variance; and the gate at the same budget on
//! three planted bugs.

use super::budget::alpha;
use furnace::gate::{CaseOutcome, Verdict};
use furnace::stats::{ks_uniform, one_sample_t_test, two_sided_t_p_value};
use furnace::study::{tune_job, Live};
use furnace::suite::{jobs, ResolvedSuite};
use std::path::Path;

/// Tests of correct estimators at the per-gate α here: three KS tests (direct radiance
/// meter, direct 1×1 camera, furnace sphere radiance meter) and two gates (meter and
/// camera at the planted siblings' budget).
pub const GATES: usize = 5;

const SCENE: &str = r#"{"plane_under_disk": {"radius": 0.5, "height": 1.5, "le": 2.0, "albedo": 0.7, "half_size": 10.0}}"#;
const METER: &str = r#"{"radiance_meter": {"position": [0.0, 0.0, 0.5], "direction": [0, 0, -1]}}"#;
const CAMERA: &str = r#"{"pinhole": {"position": [0, 0, 1], "forward": [0, 0, -1], "up": [0, 1, 0], "fov_degrees": 33.4, "width": 1, "height": 1}}"#;

/// The furnace sphere of albedo 0.9 (`L = Le/(1 − ρ) = 10`): walks of ten bounces on
/// average, many past the 64 scrambled dimensions.
const FURNACE: &str = r#"{"furnace_sphere": {"radius": 1.0, "le": 1.0, "albedo": 0.9}}"#;
const FURNACE_METER: &str =
    r#"{"radiance_meter": {"position": [0.2, -0.1, 0.3], "direction": [1, 2, -0.5]}}"#;

/// A suite of one case of the plane under a disk under the Sobol sampler.
fn suite(sensors: &[&str], estimators: &[&str], extra: &str, samples: u64) -> ResolvedSuite {
    suite_in(SCENE, sensors, estimators, extra, samples)
}

/// A suite of one case of `scene` under the Sobol sampler.
fn suite_in(
    scene: &str,
    sensors: &[&str],
    estimators: &[&str],
    extra: &str,
    samples: u64,
) -> ResolvedSuite {
    let estimators: Vec<String> = estimators.iter().map(|e| format!("\"{e}\"")).collect();
    let text = format!(
        r#"{{"name": "rqmc-test", "cases": [{{"name": "plane", "scene": {scene}, "sensors": [{}], "estimators": [{}], "budget": {{"samples": {samples}}}, "alpha": {:e}, "sensitivity": {{"relative_bias": 0.005, "power": 0.9}}, "replicas": 16, "sampler": "sobol"{extra}}}]}}"#,
        sensors.join(", "),
        estimators.join(", "),
        alpha()
    );
    ResolvedSuite::from_text(text, Path::new("rqmc-test.json")).unwrap()
}

/// Every job of `suite` run under `seed` and judged.
fn outcomes(suite: &ResolvedSuite, seed: u64) -> Vec<CaseOutcome> {
    jobs(suite, seed)
        .iter()
        .map(|sj| {
            // As `run_suite` does: tuned first (a free choice, if the estimator has one).
            let tuned = tune_job(&sj.job());
            let job = tuned.job(sj.job());
            let plan = job.plan().unwrap();
            sj.conclude(&job, &plan, &mut Live::new(&job), &|| 0.0)
                .unwrap()
                .unwrap()
        })
        .collect()
}

const SEEDS: u64 = 400;
/// 16 replicas × 512 samples.
const SAMPLES: u64 = 8192;
/// 16 replicas × 128 samples in the ρ = 0.9 furnace, whose paths are long (about 30
/// bounces under the default roulette, so past the Sobol dimensions into the padding):
/// a quarter of the direct cases' budget keeps its cost near theirs, and its relative
/// standard error per seed (about 0.2 %) still puts the planted 1 % bias 4–5 standard
/// errors off, so the KS test over 400 seeds rejects it.
const FURNACE_SAMPLES: u64 = 2048;

fn ks_p(p: &[f64]) -> f64 {
    ks_uniform(p).unwrap().p_value
}

/// The replica t test's p-values of a correct estimator are uniform over seeds; the
/// per-sample test's are not (it is invalid here), nor those of a biased estimator, nor
/// those of the replica t with half its variance.
#[test]
fn rqmc_p_values_are_calibrated_and_the_calibration_can_fail() {
    let a = alpha();
    let direct = suite(
        &[METER, CAMERA],
        &["path_nee"],
        r#", "max_depth": 1"#,
        SAMPLES,
    );
    let full = suite_in(
        FURNACE,
        &[FURNACE_METER],
        &["path_nee", "planted_pdf_off_by_1_percent"],
        "",
        FURNACE_SAMPLES,
    );
    // p-values per job: [direct meter, direct camera, furnace meter, furnace planted].
    let mut p = vec![Vec::new(); 4];
    let mut per_sample = Vec::new();
    let mut half = Vec::new();
    for seed in 0..SEEDS {
        let run = 0xC0DE_5EED_0000 + seed;
        for (k, o) in outcomes(&direct, run)
            .into_iter()
            .chain(outcomes(&full, run))
            .enumerate()
        {
            p[k].push(o.p_value);
            if k == 0 {
                let pooled = o.first_moments.unwrap();
                per_sample.push(one_sample_t_test(&pooled, o.expected, a).unwrap().p_value);
                let t = (o.estimate.unwrap() - o.expected) / o.std_error.unwrap();
                let dof = (o.replicas - 1) as f64;
                half.push(two_sided_t_p_value(t * 2f64.sqrt(), dof).unwrap());
            }
        }
    }
    let names = [
        "direct, radiance meter",
        "direct, 1×1 camera",
        "furnace sphere ρ = 0.9, radiance meter",
    ];
    let budgets = [SAMPLES, SAMPLES, FURNACE_SAMPLES];
    for ((name, p), samples) in names.iter().zip(&p).zip(budgets) {
        let ks = ks_uniform(p).unwrap();
        let low = p.iter().filter(|&&x| x < 0.05).count();
        println!(
            "RQMC CALIBRATION | path_nee {name}, {SEEDS} seeds × 16 replicas × {} | KS D = {:.4}, p = {:.3e} (α = {a:.2e}) | {low} of {SEEDS} p-values < 0.05",
            samples / 16,
            ks.statistic,
            ks.p_value
        );
        assert!(
            ks.p_value >= a,
            "{name}: the RQMC p-values are not uniform: {ks:?}"
        );
    }
    let siblings = [
        (
            "planted_pdf_off_by_1_percent, furnace sphere ρ = 0.9",
            &p[3],
        ),
        ("per-sample t test on the pooled samples", &per_sample),
        ("replica t with half its variance", &half),
    ];
    for (name, p) in siblings {
        let ks = ks_p(p);
        println!("RQMC CALIBRATION | sibling {name} | KS p = {ks:.3e}");
        assert!(
            ks < a,
            "sibling {name} passed calibration (KS p = {ks:.3e})"
        );
    }
}

/// At one fixed budget (16 replicas × 4096) and seed, the correct estimator passes with
/// the power asked for, and each planted bug fails, on the meter and on the camera.
#[test]
fn rqmc_gate_rejects_the_planted_bugs_at_the_budget_a_correct_estimator_passes() {
    let planted = [
        "planted_missing_cosine",
        "planted_pdf_off_by_factor",
        "planted_emission_counted_twice",
    ];
    let mut names = vec!["path_nee"];
    names.extend(planted);
    let s = suite(&[METER, CAMERA], &names, "", 16 * 4096);
    for o in outcomes(&s, 0x51B0_0001) {
        println!(
            "RQMC GATE | {} on {} | {} | p = {:.3e} | resolution {:?} | {}",
            o.estimator,
            o.sensor,
            o.verdict,
            o.p_value,
            o.power.and_then(|p| p.resolution),
            o.reason.clone().unwrap_or_default()
        );
        if o.planted {
            assert_eq!(o.verdict, Verdict::Fail, "{} was not caught", o.estimator);
        } else {
            assert_eq!(o.verdict, Verdict::Pass, "{:?}", o.reason);
        }
    }
}

/// The error slope of `suites/rqmc.json`'s Sobol case (16 replicas × 2¹⁶, direct
/// lighting): ≤ −0.9 on the radiance meter and on the 1×1 camera at the file's seed (a
/// fixed-seed measurement, not a statistical gate: the slope's own 95 % interval is
/// printed; Owen-scrambled nets on a smooth integrand give `−1.5` up to logs, Monte
/// Carlo `−0.5`), both cases passing.
#[test]
fn rqmc_error_slope_on_the_plane_under_a_disk() {
    let s = ResolvedSuite::load(Path::new("suites/rqmc.json")).unwrap();
    for o in outcomes(&s, s.suite.seed) {
        let fit = o.convergence.expect("a slope");
        println!(
            "RQMC SLOPE | {} | {} | slope {:.3} [{:.3}, {:.3}] | {}",
            o.case, o.sensor, fit.slope, fit.ci_low, fit.ci_high, o.verdict
        );
        assert_eq!(o.verdict, Verdict::Pass, "{:?}", o.reason);
        // The sibling: the same check on the same case's pseudo-random run (the Monte
        // Carlo rate, slope ≈ −0.5) must not be met, or it could not tell RQMC apart.
        match o.sampler {
            furnace::runner::Sampler::Sobol => {
                assert!(fit.slope <= -0.9, "{}: slope {}", o.sensor, fit.slope)
            }
            furnace::runner::Sampler::Pseudo => assert!(
                fit.slope > -0.9,
                "{}: the pseudo-random run meets the RQMC slope, slope {}",
                o.sensor,
                fit.slope
            ),
        }
    }
}

/// A target error under the Sobol sampler is measured on the replicas' means (the
/// per-sample standard error of dependent samples overstates it): it stops as soon as
/// that error is met, long before a pseudo-random run would (a fixed-seed measurement).
#[test]
fn rqmc_target_error_is_the_replicas() {
    let budget = r#"{"target_rse": {"relative_std_error": 0.0001, "max_samples": 4194304}}"#;
    let text = std::fs::read_to_string("suites/rqmc.json")
        .unwrap()
        .replace(r#"{"samples": 1048576}"#, budget);
    let s = ResolvedSuite::from_text(text, Path::new("rqmc.json")).unwrap();
    let out = outcomes(&s, s.suite.seed);
    for o in &out {
        let rse = o.std_error.unwrap() / o.estimate.unwrap();
        println!(
            "RQMC TARGET | {} | {} | {} samples, relative standard error {rse:.2e}",
            o.case, o.sensor, o.samples
        );
        assert!(rse <= 1e-4, "{rse}");
    }
    let samples = |sampler: &str, sensor: &str| {
        out.iter()
            .find(|o| o.case.ends_with(sampler) && o.sensor == sensor)
            .unwrap()
            .samples
    };
    for sensor in ["radiance_meter", "pinhole"] {
        assert!(
            samples("sobol", sensor) < samples("pseudo", sensor),
            "{sensor}"
        );
    }
}
