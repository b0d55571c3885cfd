//! [`replica_variances_agree`]: against an independent computation, and calibrated.

use super::accumulator::Accumulator;
use super::binomial::clopper_pearson;
use super::replicas::replica_variances_agree;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

#[test]
fn matches_numpy() {
    // numpy/scipy transcription of the module's formulas on three small replicas.
    let reps = [
        Accumulator::from_slice(&[1.0, 2.0, 4.0, 7.0, 3.5]),
        Accumulator::from_slice(&[0.5, 0.1, 2.2, 1.9, 1.0, 0.3]),
        Accumulator::from_slice(&[5.0, 1.0, 9.0, 2.0]),
    ];
    let r = replica_variances_agree(&reps, 0.01, None).unwrap();
    assert!(
        (r.kurtosis - 0.136_666_179_699_537_87).abs() < 1e-12,
        "{}",
        r.kurtosis
    );
    assert!(
        (r.statistic - 8.810_548_646_765_476).abs() < 1e-11,
        "{}",
        r.statistic
    );
    assert!(
        (r.p_value - 0.012_212_755_710_817_013).abs() < 1e-12,
        "{}",
        r.p_value
    );
    assert!(r.agree && r.dof == 2.0);
    // Bartlett's form (κ = 0): 9.2588506845889356, p = 0.0097603663607995061.
    let b = replica_variances_agree(&reps, 0.01, Some(0.0)).unwrap();
    assert!((b.statistic - 9.258_850_684_588_936).abs() < 1e-11);
    assert!((b.p_value - 0.009_760_366_360_799_506).abs() < 1e-12);
    assert!(!b.agree && b.to_string().contains("disagree"), "{b}");
    // Bad input.
    assert!(replica_variances_agree(&reps[..1], 0.01, None).is_err());
    let flat = [reps[0], Accumulator::from_slice(&[1.0; 5])];
    assert!(replica_variances_agree(&flat, 0.01, None).is_err());
    let short = [reps[0], Accumulator::from_slice(&[1.0, 2.0])];
    assert!(replica_variances_agree(&short, 0.01, None).is_err());
}

fn normal(rng: &mut Pcg64) -> f64 {
    let u = 1.0 - rng.random::<f64>();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * rng.random::<f64>()).cos()
}
fn exponential(rng: &mut Pcg64) -> f64 {
    -(1.0 - rng.random::<f64>()).ln()
}
fn rare_pixel(rng: &mut Pcg64) -> f64 {
    if rng.random::<f64>() < 0.9 {
        0.0
    } else {
        exponential(rng)
    }
}
fn pareto15(rng: &mut Pcg64) -> f64 {
    (1.0 - rng.random::<f64>()).powf(-1.0 / 1.5)
}

/// Rejections at level `alpha` over `seeds` runs of `r` replicas × `n` samples; the first
/// replica's samples are multiplied by `scale`.
fn rejections(
    seeds: u64,
    r: usize,
    n: usize,
    alpha: f64,
    kurtosis: Option<f64>,
    scale: f64,
    draw: &dyn Fn(&mut Pcg64) -> f64,
) -> u64 {
    (0..seeds)
        .filter(|&seed| {
            let mut rng = Pcg64::seed_from_u64(0x7e9_0000 + seed);
            let reps: Vec<Accumulator> = (0..r)
                .map(|i| {
                    let s = if i == 0 { scale } else { 1.0 };
                    (0..n).map(|_| s * draw(&mut rng)).collect()
                })
                .collect();
            !replica_variances_agree(&reps, alpha, kurtosis)
                .unwrap()
                .agree
        })
        .count() as u64
}

/// Default run: 400 seeds of 8 replicas × 1000 samples at α = 0.01 (expect 4 rejections;
/// the bounds hold with probability > 0.999 under the nominal rate).
#[test]
fn calibrated_on_well_behaved_data_and_rejects_unequal_replicas() {
    let (seeds, alpha) = (400, 0.01);
    for (name, draw) in [
        ("normal", &normal as &dyn Fn(&mut Pcg64) -> f64),
        ("exponential", &exponential),
        ("0.9 zeros + Exp", &rare_pixel),
    ] {
        let k = rejections(seeds, 8, 1000, alpha, None, 1.0, draw);
        let (lo, hi) = clopper_pearson(k, seeds, 0.95).unwrap();
        println!("{name}: {k} of {seeds} rejected [{lo:.4}, {hi:.4}]");
        assert!(k <= 13, "{name}: {k}");
    }
    // Sibling 1: without the kurtosis correction (Bartlett), exponential data are rejected
    // far above the level.
    let bartlett = rejections(seeds, 8, 1000, alpha, Some(0.0), 1.0, &exponential);
    println!("exponential, Bartlett: {bartlett} of {seeds}");
    assert!(bartlett > 100, "{bartlett}");
    // Sibling 2: one replica with a 1.3× larger standard deviation (1.69× variance).
    let unequal = rejections(seeds, 8, 1000, alpha, None, 1.3, &normal);
    println!("normal, one replica ×1.3: {unequal} of {seeds}");
    assert!(unequal > 300, "{unequal}");
    // A limitation, pinned: on Pareto a = 1.5 (infinite variance) the pooled kurtosis is
    // huge and absorbs the replicas' spread, so the corrected test stays near its level;
    // it is no heavy-tail detector (that is `TailSketch`'s job). Bartlett's form rejects
    // such data, but also exponential data (above), so it cannot tell the two apart.
    let heavy = rejections(seeds, 8, 1000, alpha, None, 1.0, &pareto15);
    let heavy_bartlett = rejections(seeds, 8, 1000, alpha, Some(0.0), 1.0, &pareto15);
    println!("Pareto a=1.5: {heavy} of {seeds}; Bartlett {heavy_bartlett}");
    assert!(heavy <= 13, "{heavy}");
    assert!(heavy_bartlett > bartlett, "{heavy_bartlett}");
}
