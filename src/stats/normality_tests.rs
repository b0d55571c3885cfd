//! [`NormalityRule`]: thresholds against scipy, the reasons it gives, and its calibration
//! on a skewed camera, a tiny-budget furnace and a planted bias.

use super::accumulator::Accumulator;
use super::dist::normal_isf;
use super::normality::{pooled_skewness, CannotJudge, Judgeable, NormalityRule, Thresholds};
use super::one_sample::{equal_to_rounding, one_sample_t_test};
use super::student_t::student_t_isf;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

#[test]
fn thresholds_match_scipy() {
    let rule = NormalityRule::default();
    // ((2z² + 1) φ(z) / (6 r Φ(−z)))² by scipy.stats.norm, r = 1.
    for (alpha, want) in [
        (0.05, 11.445_759_300_776_88),
        (1e-4, 461.466_902_448_763_96),
        (1e-4 / 16_384.0, 4_670.277_629_375_184),
    ] {
        let c = rule.min_samples(1.0, alpha).unwrap();
        assert!((c - want).abs() < 1e-9 * want, "{alpha}: {c} vs {want}");
    }
    // Cochran's 25 γ₁² is r = 0.677 at α = 0.05 (scipy: 24.972801853639805).
    let cochran = NormalityRule {
        tail_error: 0.677,
        ..rule
    };
    assert!((cochran.min_samples(2.0, 0.05).unwrap() / 4.0 - 24.972_801_853_639_805).abs() < 1e-9);
    // scipy: (gamma.sf(m + z√m, m) + gamma.cdf(m − z√m, m))/α at α = 1e-4.
    let z = normal_isf(0.5e-4).unwrap();
    for (m, want) in [
        (100u64, 2.280_499_106_096_885),
        (280, 1.464_478_276_381_768),
        (1000, 1.130_927_141_914_452_6),
    ] {
        let r = NormalityRule::contribution_level_ratio(m, z, 1e-4);
        assert!((r - want).abs() < 1e-9 * want, "{m}: {r} vs {want}");
    }
    // The least m within 1.5×: scipy's linear search gives 260 and 3841.
    assert_eq!(rule.min_contributions(1e-4).unwrap(), 260);
    assert_eq!(rule.min_contributions(1e-4 / 16_384.0).unwrap(), 3841);
    assert_eq!(rule.min_contributions(0.05).unwrap(), 2);
    // ⌈ln(1e4)/1e-3⌉.
    assert_eq!(rule.min_constant_samples(1e-4).unwrap(), 9211);
    // Bad input names the parameter.
    let bad = NormalityRule {
        rare_value: 1.5,
        ..rule
    };
    assert_eq!(
        bad.at_level(0.01).unwrap_err().to_string(),
        "rare value probability ε = 1.5 is out of range: allowed (0, 1)"
    );
    assert!(rule.at_level(0.0).is_err());
}

fn cannot(j: Judgeable) -> CannotJudge {
    match j {
        Judgeable::CannotJudge(c) => c,
        other => panic!("expected cannot judge, got {other:?}"),
    }
}

#[test]
fn reasons_in_words() {
    let t = NormalityRule::default().at_level(1e-4).unwrap();
    // One landing in 20 000 samples.
    let mut one = Accumulator::from_slice(&[11.31]);
    one.merge_zeros(19_999);
    let c = cannot(t.judge(&one, f64::NAN));
    assert_eq!(
        c.to_string(),
        "only 1 of 20000 samples contributed (non-zero): the normal approximation at this \
         level needs ≥ 260"
    );
    // No landing at all.
    assert!(matches!(
        cannot(t.judge(&Accumulator::zeros(20_000), f64::NAN)),
        CannotJudge::FewContributions { nonzero: 0, .. }
    ));
    // Sixteen equal values (tiny-budget furnace NEE), and enough of them.
    let c = cannot(t.judge(&Accumulator::from_slice(&[1.875; 16]), f64::NAN));
    assert!(c.to_string().starts_with("all 16 samples are equal"), "{c}");
    let many: Accumulator = std::iter::repeat_n(1.875, 9211).collect();
    assert_eq!(t.judge(&many, f64::NAN), Judgeable::Constant);
    // Skewness 12 at α = 0.05 needs ⌈(3.3832·12)²⌉ = 1649 (11.4458·144 = 1648.2).
    let t05 = NormalityRule::default().at_level(0.05).unwrap();
    let acc = Accumulator::from_slice(&[1.0, 2.0, 3.0, 4.0, 10.0]);
    let c = cannot(t05.judge(&acc, 12.0));
    assert_eq!(
        c.to_string(),
        "skewness 12 needs N ≥ 1649 for the t test at this level (have 5)"
    );
    // Sibling: the same accumulator with no skewness passed is judged by the t test, and
    // so is a plain uniform sample at α = 1e-4.
    assert_eq!(t05.judge(&acc, 0.0), Judgeable::TTest);
    let mut rng = Pcg64::seed_from_u64(1);
    let u: Accumulator = (0..5000).map(|_| rng.random::<f64>()).collect();
    assert_eq!(t.judge(&u, f64::NAN), Judgeable::TTest);
    assert!(matches!(
        cannot(t.judge(&Accumulator::from_slice(&[1.0]), 0.0)),
        CannotJudge::TooFewSamples { count: 1 }
    ));
}

/// The outcome of a measurement under a rule.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Outcome {
    Pass,
    Fail,
    CannotJudge,
}

/// The gate's present behaviour: `one_sample_t_test` alone (zero variance ⇒ exact).
fn plain(acc: &Accumulator, expected: f64, alpha: f64) -> Outcome {
    if one_sample_t_test(acc, expected, alpha).unwrap().passed {
        Outcome::Pass
    } else {
        Outcome::Fail
    }
}

/// The t test where the rule allows it.
fn ruled(acc: &Accumulator, expected: f64, t: &Thresholds, skew: f64) -> Outcome {
    match t.judge(acc, skew) {
        Judgeable::CannotJudge(_) => Outcome::CannotJudge,
        Judgeable::Constant if equal_to_rounding(acc.mean(), expected) => Outcome::Pass,
        Judgeable::Constant => Outcome::Fail,
        Judgeable::TTest => plain(acc, expected, t.alpha),
    }
}

/// A pixel of `n` samples: 0 w.p. 1 − p, else Exp(1) w.p. 1 − q and Exp(mean L) w.p. q
/// (rare large values). Non-zero positions by geometric gaps, zeros merged at once (as
/// `Splats` does).
fn firefly_pixel(rng: &mut Pcg64, n: u64, p: f64, q: f64, big: f64) -> Accumulator {
    let mut acc = Accumulator::new();
    let log_miss = (-p).ln_1p();
    let mut pos = 0u64;
    loop {
        let u = 1.0 - rng.random::<f64>();
        pos += (u.ln() / log_miss).floor() as u64 + 1;
        if pos > n {
            break;
        }
        let e = -(1.0 - rng.random::<f64>()).ln();
        acc.push(if rng.random::<f64>() < q { big * e } else { e });
    }
    let zeros = n - acc.count();
    acc.merge_zeros(zeros);
    acc
}

struct CameraTally {
    /// Runs with a FAIL: plain t, own-skewness rule, pooled rule.
    fails: [u64; 3],
    /// Pixels the own and the pooled rule cannot judge, summed over runs.
    cannot: [u64; 2],
    runs: u64,
    pixels: u64,
    /// The pooled skewness of the last run.
    pooled: f64,
}

/// One camera of `pixels` pixels × `n` samples per run over `seeds` runs, judged with Holm
/// at family-wise `alpha`; `pixel(rng)` draws one pixel, `expected` its true mean.
fn camera(
    seeds: u64,
    pixels: usize,
    alpha: f64,
    expected: f64,
    pixel: &dyn Fn(&mut Pcg64) -> Accumulator,
) -> CameraTally {
    let rule = NormalityRule::default()
        .at_level(alpha / pixels as f64)
        .unwrap();
    let mut tally = CameraTally {
        fails: [0; 3],
        cannot: [0; 2],
        runs: seeds,
        pixels: pixels as u64,
        pooled: f64::NAN,
    };
    for seed in 0..seeds {
        let mut rng = Pcg64::seed_from_u64(0xca3e_0000 + seed);
        let accs: Vec<Accumulator> = (0..pixels).map(|_| pixel(&mut rng)).collect();
        let pooled = pooled_skewness(&accs);
        tally.pooled = pooled;
        // Holm rejects some pixel of a family of m iff its smallest p ≤ α/m, i.e. iff some
        // |t| ≥ t_{1−α/(2m)}; the family is the pixels a rule judges.
        let holm_fails = |judged: &[&Accumulator]| -> bool {
            if judged.is_empty() {
                return false;
            }
            let dof = (judged[0].count() - 1) as f64;
            let crit = student_t_isf(0.5 * alpha / judged.len() as f64, dof).unwrap();
            judged.iter().any(|a| {
                let se = a.std_error();
                if se == 0.0 {
                    !equal_to_rounding(a.mean(), expected)
                } else {
                    ((a.mean() - expected) / se).abs() >= crit
                }
            })
        };
        let all: Vec<&Accumulator> = accs.iter().collect();
        tally.fails[0] += u64::from(holm_fails(&all));
        for (r, skew) in [(0usize, None), (1, Some(pooled))] {
            let mut judged = Vec::new();
            for a in &accs {
                let g = skew.map_or(f64::NAN, |p: f64| p.abs().max(a.skewness().abs()));
                match rule.judge(a, g) {
                    Judgeable::CannotJudge(_) => tally.cannot[r] += 1,
                    _ => judged.push(a),
                }
            }
            tally.fails[r + 1] += u64::from(holm_fails(&judged));
        }
    }
    tally
}

fn firefly_camera(seeds: u64) -> CameraTally {
    // p = 0.1, q = 0.01, L = 100: mean p((1 − q) + qL) = 0.199, skewness ≈ 66 (E X² = 20.2, E X³ = 6000.6).
    camera(seeds, 16_384, 1e-4, 0.199, &|r| {
        firefly_pixel(r, 256, 0.1, 0.01, 100.0)
    })
}

fn print(name: &str, t: &CameraTally) {
    println!(
        "{name}: runs with a FAIL of {} — plain t {}, own-skewness rule {}, pooled rule {}; \
         pixels not judged of {} — own {}, pooled {}; pooled skewness {:.1}",
        t.runs,
        t.fails[0],
        t.fails[1],
        t.fails[2],
        t.runs * t.pixels,
        t.cannot[0],
        t.cannot[1],
        t.pooled
    );
}

#[test]
fn skewed_camera_fails_the_plain_t_test_and_not_the_rule() {
    let t = firefly_camera(10);
    print("firefly camera", &t);
    assert_eq!(t.fails[1..], [0, 0]);
    // Sibling: the plain t test fails correct runs (the 2–4 pixels per image).
    assert!(t.fails[0] >= 5, "plain t fails {}", t.fails[0]);
}

/// The calibration over 200 seeds: `cargo test --release --lib
/// stats::normality_tests::calibration -- --ignored --nocapture`.
#[test]
#[ignore]
fn calibration() {
    print("firefly camera", &firefly_camera(200));
    print("uniform camera", &uniform_camera(200, 1.0));
    print("uniform camera, 5 % bias", &uniform_camera(200, 1.05));
    let tiny = scalar_runs(100_000, 16, 1e-4, 2.875, &furnace_nee);
    println!(
        "tiny furnace, 100000 runs: plain FAIL {}, rule FAIL {}, rule cannot judge {}",
        tiny[0], tiny[1], tiny[2]
    );
    let ok = scalar_runs(1000, 20_000, 1e-4, 1.0, &exponential);
    let bad = scalar_runs(1000, 20_000, 1e-4, 1.0, &|r| 1.05 * exponential(r));
    println!("exponential N=20000, 1000 runs [plain FAIL, rule FAIL, cannot]: correct {ok:?}, 5 % bias {bad:?}");
}

/// A well-behaved camera: every sample `scale·(0.9 + 0.2 U)`, 256 per pixel, skewness 0.
fn uniform_camera(seeds: u64, scale: f64) -> CameraTally {
    camera(seeds, 16_384, 1e-4, 1.0, &|r| {
        (0..256)
            .map(|_| scale * (0.9 + 0.2 * r.random::<f64>()))
            .collect()
    })
}

#[test]
fn well_behaved_camera_is_judged_and_a_planted_bias_fails() {
    let ok = uniform_camera(2, 1.0);
    print("uniform camera", &ok);
    assert_eq!(ok.fails, [0, 0, 0]);
    // Most pixels are judged (own |g₁| has s.e. ≈ 0.09 at n = 256 against a bound 0.234).
    assert!(ok.cannot[1] < ok.runs * ok.pixels / 20, "{}", ok.cannot[1]);
    // Sibling: a 5 % multiplicative bias (14 standard errors per pixel) fails every run
    // under every rule.
    let bad = uniform_camera(2, 1.05);
    print("uniform camera, 5 % bias", &bad);
    assert_eq!(bad.fails, [2, 2, 2]);
}

/// Runs of one scalar measurement: (plain FAILs, rule FAILs, rule cannot-judge).
fn scalar_runs(
    seeds: u64,
    n: usize,
    alpha: f64,
    expected: f64,
    draw: &dyn Fn(&mut Pcg64) -> f64,
) -> [u64; 3] {
    let t = NormalityRule::default().at_level(alpha).unwrap();
    let mut out = [0u64; 3];
    for seed in 0..seeds {
        let mut rng = Pcg64::seed_from_u64(0x5ca1_0000 + seed);
        let acc: Accumulator = (0..n).map(|_| draw(&mut rng)).collect();
        out[0] += u64::from(plain(&acc, expected, alpha) == Outcome::Fail);
        match ruled(&acc, expected, &t, f64::NAN) {
            Outcome::Fail => out[1] += 1,
            Outcome::CannotJudge => out[2] += 1,
            Outcome::Pass => {}
        }
    }
    out
}

fn exponential(rng: &mut Pcg64) -> f64 {
    -(1.0 - rng.random::<f64>()).ln()
}

/// Tiny-budget furnace NEE: 1.875 w.p. 0.9, else 1.875 + 10·Exp(1); mean 2.875.
fn furnace_nee(rng: &mut Pcg64) -> f64 {
    if rng.random::<f64>() < 0.9 {
        1.875
    } else {
        1.875 + 10.0 * exponential(rng)
    }
}

#[test]
fn tiny_budget_and_planted_bias_on_a_scalar() {
    // 16 samples: all equal w.p. 0.9¹⁶ = 18.5 %, which the zero-variance rule fails.
    let tiny = scalar_runs(2000, 16, 1e-4, 2.875, &furnace_nee);
    println!(
        "tiny furnace, 2000 runs: plain FAIL {}, rule FAIL {}, rule cannot judge {}",
        tiny[0], tiny[1], tiny[2]
    );
    assert!(tiny[0] > 300, "{tiny:?}");
    assert_eq!(tiny[1], 0);
    // Exponential samples, N = 20 000 ≥ 461·4 (judged): correct passes, a 5 % bias
    // (7 standard errors) fails under both.
    let ok = scalar_runs(50, 20_000, 1e-4, 1.0, &exponential);
    let bad = scalar_runs(50, 20_000, 1e-4, 1.0, &|r| 1.05 * exponential(r));
    println!("exponential N=20000, 50 runs: correct {ok:?}, 5 % bias {bad:?}");
    assert_eq!(ok, [0, 0, 0]);
    assert_eq!(bad, [50, 50, 0]);
}
