//! [`TailSketch`]: exact merging, the Zhang–Stephens fit against an independent
//! implementation, the reasons for no fit, and the calibration of the heavy-tail flag.

use super::tail::{zhang_stephens, NoTailFit, TailSketch, DEEP_TAIL_LEN, HEAVY_TAIL_K};
use crate::stats::clopper_pearson;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// Exceedances from numpy (`default_rng(1)`, Pareto a = 1.5 minus 1, rounded to 1e-6).
const PARETO_40: [f64; 40] = [
    0.612926, 6.413972, 0.109357, 6.2383, 0.282931, 0.443378, 2.229591, 0.420275, 0.701886,
    0.018805, 1.543729, 0.673639, 0.305672, 1.816408, 0.272308, 0.496025, 0.100699, 0.410604,
    0.16375, 0.224857, 1.522296, 0.245306, 0.556811, 12.916191, 7.794492, 1.363508, 0.68113,
    0.241264, 0.123842, 9.34031, 0.622348, 0.085562, 0.917854, 1.716766, 0.88305, 4.268112,
    0.027298, 0.650949, 0.506775, 0.043853,
];
const UNIFORM_25: [f64; 25] = [
    0.641328, 0.852633, 0.592941, 0.260097, 0.839882, 0.509496, 0.510889, 0.75303, 0.147922,
    0.819627, 0.683287, 0.787097, 0.191616, 0.802364, 0.191324, 0.081553, 0.855227, 0.861283,
    0.876537, 0.47191, 0.274048, 0.007092, 0.645721, 0.719909, 0.835569,
];

fn sorted(xs: &[f64]) -> Vec<f64> {
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    v
}

#[test]
fn zhang_stephens_matches_an_independent_implementation() {
    // A numpy transcription of loo's `gpdfit` (R package loo 2.x, the PSIS reference):
    // (k, σ) before the prior = (0.73913051871929647, 0.64768408540817546) and
    // (−1.5929034237026287, 1.4146613267899926).
    let (k, s) = zhang_stephens(&sorted(&PARETO_40));
    assert!((k - 0.739_130_518_719_296_5).abs() < 1e-12, "{k}");
    assert!((s - 0.647_684_085_408_175_5).abs() < 1e-12, "{s}");
    let (k, s) = zhang_stephens(&sorted(&UNIFORM_25));
    assert!((k + 1.592_903_423_702_628_7).abs() < 1e-12, "{k}");
    assert!((s - 1.414_661_326_789_992_6).abs() < 1e-12, "{s}");
    // Sibling: the unsorted input (the quartile and maximum taken from wrong places) is
    // not the same fit.
    let (k_bad, _) = zhang_stephens(&PARETO_40);
    assert!((k_bad - 0.739_130_518_719_296_5).abs() > 1e-3, "{k_bad}");
}

fn pareto(a: f64) -> impl Fn(&mut Pcg64) -> f64 {
    move |rng| (1.0 - rng.random::<f64>()).powf(-1.0 / a)
}
fn exponential(rng: &mut Pcg64) -> f64 {
    -(1.0 - rng.random::<f64>()).ln()
}
fn lognormal(rng: &mut Pcg64) -> f64 {
    // Box–Muller, one of the pair.
    let u = 1.0 - rng.random::<f64>();
    let v: f64 = rng.random();
    ((-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()).exp()
}
fn uniform(rng: &mut Pcg64) -> f64 {
    rng.random()
}
/// A skewed camera pixel: 0 w.p. 0.9, else exponential.
fn rare_pixel(rng: &mut Pcg64) -> f64 {
    if rng.random::<f64>() < 0.9 {
        0.0
    } else {
        exponential(rng)
    }
}

fn sketch_of(n: usize, capacity: usize, seed: u64, draw: &dyn Fn(&mut Pcg64) -> f64) -> TailSketch {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut s = TailSketch::new(capacity).unwrap();
    for _ in 0..n {
        s.push(draw(&mut rng));
    }
    s
}

#[test]
fn merging_is_exact_for_any_grouping() {
    let mut rng = Pcg64::seed_from_u64(3);
    let draw = pareto(1.5);
    let xs: Vec<f64> = (0..20_000).map(|_| draw(&mut rng) - 1.3).collect();
    let mut whole = TailSketch::new(256).unwrap();
    xs.iter().for_each(|&x| whole.push(x));
    for batch in [1usize, 7, 1000, 4096] {
        // Batches merged in reverse order, and as a pairwise tree.
        let parts: Vec<TailSketch> = xs
            .chunks(batch)
            .map(|c| {
                let mut s = TailSketch::new(256).unwrap();
                c.iter().for_each(|&x| s.push(x));
                s
            })
            .collect();
        let mut reversed = TailSketch::new(256).unwrap();
        parts.iter().rev().for_each(|p| reversed.merge(p));
        let mut level = parts;
        while level.len() > 1 {
            level = level
                .chunks(2)
                .map(|c| {
                    let mut s = c[0].clone();
                    c[1..].iter().for_each(|p| s.merge(p));
                    s
                })
                .collect();
        }
        assert_eq!(reversed, whole, "batch {batch}");
        assert_eq!(level[0], whole, "batch {batch}");
        assert_eq!(reversed.tail_fit(), whole.tail_fit());
    }
    // The sketch is the top K exactly.
    let mut all = xs.clone();
    all.sort_by(|a, b| b.total_cmp(a));
    assert_eq!(whole.largest(), all[..256].to_vec());
    // Sibling: a sketch missing one batch is a different sketch.
    let mut partial = TailSketch::new(256).unwrap();
    xs[1000..].iter().for_each(|&x| partial.push(x));
    assert_ne!(partial, whole);
}

#[test]
fn zeros_at_once_and_serde() {
    let mut a = sketch_of(300, 64, 4, &rare_pixel);
    let mut b = a.clone();
    a.push_zeros(10_000);
    (0..10_000).for_each(|_| b.push(0.0));
    assert_eq!(a, b);
    let mut neg = TailSketch::new(16).unwrap();
    [-3.0, -1.0, f64::NAN].iter().for_each(|&x| neg.push(x));
    neg.push_zeros(40);
    assert_eq!(neg.largest(), vec![0.0; 16]);
    assert_eq!((neg.count(), neg.non_finite()), (42, 1));
    let json = serde_json::to_string(&a).unwrap();
    let back: TailSketch = serde_json::from_str(&json).unwrap();
    assert_eq!(back, a);
    let bad = r#"{"capacity":16,"count":1,"largest":[1.0,2.0]}"#;
    assert!(serde_json::from_str::<TailSketch>(bad).is_err());
    assert_eq!(
        TailSketch::new(8).unwrap_err().to_string(),
        "tail sketch capacity = 8 is out of range: allowed [16, 1048576]"
    );
}

#[test]
fn no_fit_says_why() {
    let few = sketch_of(50, 64, 5, &exponential);
    assert_eq!(
        few.tail_fit(),
        Err(NoTailFit::TooFewSamples {
            count: 50,
            needed: 100
        })
    );
    // One contribution in 20 000 samples, and an all-zero measurement.
    let mut one = TailSketch::new(256).unwrap();
    one.push(11.31);
    one.push_zeros(19_999);
    let e = one.tail_fit().unwrap_err();
    assert!(
        matches!(e, NoTailFit::FewExceedances { exceedances: 1, .. }),
        "{e}"
    );
    assert!(
        e.to_string()
            .starts_with("only 1 distinct values among the 255 largest exceed the threshold 0"),
        "{e}"
    );
    let mut zero = TailSketch::new(64).unwrap();
    zero.push_zeros(5000);
    assert!(matches!(
        zero.tail_fit(),
        Err(NoTailFit::FewExceedances { exceedances: 0, .. })
    ));
    // A discrete measurement with three values (a furnace NEE drawing 1.875 mostly).
    let mut rng = Pcg64::seed_from_u64(6);
    let mut discrete = TailSketch::new(256).unwrap();
    for _ in 0..10_000 {
        let u: f64 = rng.random();
        discrete.push(if u < 0.98 {
            1.875
        } else if u < 0.99 {
            2.5
        } else {
            3.0
        });
    }
    assert!(discrete.tail_fit().is_err());
    // Sibling: the same sketch with a continuous tail fits.
    assert!(sketch_of(10_000, 256, 7, &exponential).tail_fit().is_ok());
}

#[test]
fn the_shape_of_a_pareto_tail_is_recovered() {
    // a = 2 (k = 1/2), N = 1e5, K = 1024: M = 948 and s.e. ≈ 1.5/√948 ≈ 0.05.
    let fit = sketch_of(100_000, 1024, 8, &pareto(2.0))
        .tail_fit()
        .unwrap();
    assert_eq!(fit.tail_len, 948);
    assert!((fit.k - 0.5).abs() < 3.0 * fit.std_error, "{fit}");
    // Shifted data have the same shape (location invariance): same exceedances up to
    // rounding.
    let shifted = sketch_of(100_000, 1024, 8, &|r: &mut Pcg64| pareto(2.0)(r) + 100.0);
    assert!((shifted.tail_fit().unwrap().k - fit.k).abs() < 1e-9);
    // Sibling: an exponential tail (k = 0) is far from 1/2 at the same budget.
    let exp = sketch_of(100_000, 1024, 8, &exponential)
        .tail_fit()
        .unwrap();
    assert!(
        exp.k.abs() < 3.0 * exp.std_error && exp.k < 0.5 - 5.0 * exp.std_error,
        "{exp}"
    );
}

/// A rare heavy component: exponential bulk, and w.p. 1e-3 a Pareto a = 1 value ×2 —
/// like next-event estimation near an edge.
fn rare_heavy(rng: &mut Pcg64) -> f64 {
    if rng.random::<f64>() < 1e-3 {
        2.0 * pareto(1.0)(rng)
    } else {
        exponential(rng)
    }
}

#[test]
fn the_deep_look_finds_a_rare_heavy_component() {
    let (mut at_m, mut diagnosed) = (0, 0);
    for seed in 0..50 {
        let s = sketch_of(65_536, 1024, 2000 + seed, &rare_heavy);
        let d = s.diagnose().unwrap();
        at_m += u64::from(d.fit.heavy());
        diagnosed += u64::from(d.heavy);
        if d.deep_heavy && !d.fit.heavy() && seed < 50 {
            assert!(
                d.to_string().contains("a rare infinite-variance component"),
                "{d}"
            );
            assert_eq!(d.deep.as_ref().unwrap().tail_len, DEEP_TAIL_LEN);
        }
    }
    println!(
        "rare heavy component, 50 seeds at N = 65536: flagged at M {at_m}, by diagnose {diagnosed}"
    );
    // Sibling: the PSIS-length fit alone misses most of them.
    // Measured 0 and 27 of 50; the bounds leave room for a change of seeds.
    assert!(
        diagnosed >= 15 && at_m + 10 <= diagnosed,
        "{at_m} {diagnosed}"
    );
}

/// A bounded crowd and spread, the shape of the particle tracer's MIS estimate on the quick
/// suite's tilted-rectangle meter (a bounded term, plus a bounded landing in 2 % of the
/// samples): 98 % uniform on [0, 1), 2 % uniform on [1, 1.4). Its variance is finite, but
/// at N = 4096 the M = 192 largest are ~110 values within 3 % under the edge 1 and ~80
/// spread above it, which a Pareto fit reads as k̂ ≈ 0.9; the 64 largest (the spread
/// alone) read k̂ ≈ −0.8.
fn crowd_and_spread(rng: &mut Pcg64) -> f64 {
    if rng.random::<f64>() < 0.02 {
        1.0 + 0.4 * rng.random::<f64>()
    } else {
        rng.random()
    }
}

/// Seeds of `seeds` at `n`, K = 1024, diagnosed heavy before the deep look's veto (either look
/// flags: the rule before it) and by [`TailSketch::diagnose`].
fn veto_counts(n: usize, seeds: u64, draw: &dyn Fn(&mut Pcg64) -> f64) -> (u64, u64) {
    let (mut before, mut after) = (0, 0);
    for seed in 0..seeds {
        let Ok(d) = sketch_of(n, 1024, 3000 + seed, draw).diagnose() else {
            continue;
        };
        before += u64::from(d.fit.heavy() || d.deep_heavy);
        after += u64::from(d.heavy);
        if d.fit.heavy() && !d.heavy {
            assert!(d.deep_light, "{d}");
            assert!(
                d.to_string()
                    .ends_with("no consistent sign of infinite variance"),
                "{d}"
            );
        }
    }
    (before, after)
}

#[test]
fn the_deep_look_vetoes_a_bounded_crowd_and_spread() {
    let (before, after) = veto_counts(4096, 100, &crowd_and_spread);
    println!(
        "crowd and spread, 100 seeds at N = 4096: {before} heavy without the veto, {after} with it"
    );
    // Measured 100 and 0 of 100 (1000 seeds of `calibration`: 997 and 0).
    assert!(before >= 80 && after <= 2, "{before} {after}");
    // Sibling: a Pareto tail (a = 1.5, k = 2/3) at the same N and seeds keeps its flags —
    // its 64 largest are as heavy as its 192 largest.
    let (before, after) = veto_counts(4096, 100, &pareto(1.5));
    println!(
        "Pareto a = 1.5, 100 seeds at N = 4096: {before} heavy without the veto, {after} with it"
    );
    // Measured 94 and 94 of 100 (1000 seeds of `calibration`: 920 and 920).
    assert!(after >= 85 && before - after <= 2, "{before} {after}");
}

#[test]
fn diagnosis_in_words() {
    let heavy = sketch_of(65_536, 1024, 9, &pareto(0.8)).tail_fit().unwrap();
    assert!(heavy.heavy());
    let text = heavy.to_string();
    assert!(text.contains("the mean itself may be infinite"), "{text}");
    let fine = sketch_of(65_536, 1024, 9, &uniform).tail_fit().unwrap();
    assert!(
        !fine.heavy() && fine.to_string().ends_with("no sign of infinite variance"),
        "{fine}"
    );
}

/// Flag rate of `HEAVY_TAIL_K` (and, for the report, of other thresholds) over `seeds`.
fn flag_rates(
    n: usize,
    capacity: usize,
    seeds: u64,
    draw: &dyn Fn(&mut Pcg64) -> f64,
    thresholds: &[f64],
) -> (Vec<u64>, Vec<f64>) {
    let mut flags = vec![0u64; thresholds.len()];
    let mut ks = Vec::new();
    for seed in 0..seeds {
        let k = sketch_of(n, capacity, 1000 + seed, draw)
            .tail_fit()
            .map_or(f64::NAN, |f| f.k);
        ks.push(k);
        for (f, t) in flags.iter_mut().zip(thresholds) {
            *f += u64::from(k > *t);
        }
    }
    ks.sort_by(f64::total_cmp);
    (flags, ks)
}

type Case = (&'static str, Box<dyn Fn(&mut Pcg64) -> f64>, bool);

fn cases() -> Vec<Case> {
    vec![
        ("uniform", Box::new(uniform), false),
        ("exponential", Box::new(exponential), false),
        ("lognormal σ=1", Box::new(lognormal), false),
        ("0.9 zeros + Exp", Box::new(rare_pixel), false),
        ("Pareto a=1.8", Box::new(pareto(1.8)), true),
        ("Pareto a=1.5", Box::new(pareto(1.5)), true),
    ]
}

/// The calibration table: `cargo test --release --lib stats::tail_tests::calibration --
/// --ignored --nocapture` (200 seeds each at N = 4096 and 65 536, K = 1024; ~1 min).
#[test]
#[ignore]
fn calibration() {
    let thresholds = [0.45, 0.5, 0.55, 0.6, 0.7];
    let mut all = cases();
    all.push((
        "lognormal σ=1.5",
        Box::new(|r: &mut Pcg64| lognormal(r).powf(1.5)),
        false,
    ));
    all.push(("Pareto a=2.5", Box::new(pareto(2.5)), false));
    all.push(("Pareto a=2", Box::new(pareto(2.0)), true));
    all.push(("rare heavy", Box::new(rare_heavy), true));
    all.push(("crowd+spread", Box::new(crowd_and_spread), false));
    for n in [4096usize, 65_536] {
        for (name, draw, _) in all.iter() {
            let seeds = 1000;
            let (flags, ks) = flag_rates(n, 1024, seeds, draw.as_ref(), &thresholds);
            let q = |p: f64| ks[((p * seeds as f64) as usize).min(ks.len() - 1)];
            println!(
                "N={n:6} {name:16} k̂ median {:.3} [5%,95%] [{:.3}, {:.3}] flags>{thresholds:?}: {flags:?} of {seeds}",
                q(0.5),
                q(0.05),
                q(0.95)
            );
            // `diagnose` without the deep look's veto (either look flags) and with it.
            let (mut before, mut after) = (0u64, 0u64);
            for seed in 0..seeds {
                if let Ok(d) = sketch_of(n, 1024, 1000 + seed, draw.as_ref()).diagnose() {
                    before += u64::from(d.fit.heavy() || d.deep_heavy);
                    after += u64::from(d.heavy);
                }
            }
            let ci = |c: u64| {
                let (lo, hi) = clopper_pearson(c, seeds, 0.95).unwrap();
                format!("{c} [{:.1} %, {:.1} %]", 100.0 * lo, 100.0 * hi)
            };
            println!(
                "N={n:6} {name:16} diagnosed heavy of {seeds}: without the veto {}, with it {}",
                ci(before),
                ci(after)
            );
        }
    }
    let _ = HEAVY_TAIL_K;
}

/// The short calibration run by default: 100 seeds at N = 4096, K = 1024 (a subset of the
/// table in [`HEAVY_TAIL_K`]'s documentation).
#[test]
fn flags_infinite_variance_and_not_finite_variance() {
    for (name, draw, heavy) in cases() {
        let (flags, _) = flag_rates(4096, 1024, 100, draw.as_ref(), &[HEAVY_TAIL_K]);
        let diagnosed = (0..100)
            .filter(|s| {
                sketch_of(4096, 1024, 1000 + s, draw.as_ref())
                    .diagnose()
                    .is_ok_and(|d| d.heavy)
            })
            .count();
        println!(
            "{name}: {} of 100 flagged at M, {diagnosed} by diagnose",
            flags[0]
        );
        // The deep look adds no flag to these (1000 seeds: none), and its veto takes
        // none away (1000 seeds: none).
        assert!(
            diagnosed as u64 <= flags[0] && flags[0] - diagnosed as u64 <= 2,
            "{name}: {diagnosed} {}",
            flags[0]
        );
        if heavy {
            // Pareto a = 1.8 (k = 0.556) and 1.5 (k = 0.667): 71 % and 92 % over 1000 seeds.
            assert!(flags[0] >= 55, "{name}: {}", flags[0]);
        } else {
            // Well-behaved: at most 3 in 1000 over 1000 seeds.
            assert!(flags[0] <= 1, "{name}: {}", flags[0]);
        }
    }
}

/// An experiment, not the rule: flag rates of k̂ > 1/2 at the tail length `M/4` beside
/// `M`, and of either (`cargo test --release --lib stats::tail_tests::two_looks --
/// --ignored --nocapture`).
#[test]
#[ignore]
fn two_looks() {
    let mut all = cases();
    all.push((
        "lognormal σ=1.5",
        Box::new(|r: &mut Pcg64| lognormal(r).powf(1.5)),
        false,
    ));
    all.push(("Pareto a=2", Box::new(pareto(2.0)), true));
    all.push(("rare heavy", Box::new(rare_heavy), true));
    all.push(("crowd+spread", Box::new(crowd_and_spread), false));
    for n in [4096usize, 65_536] {
        for (name, draw, _) in all.iter() {
            let seeds = 1000u64;
            let (mut at_m, mut at_quarter, mut either) = (0, 0, 0);
            let mut vetoed = [0u64; 4];
            for seed in 0..seeds {
                let s = sketch_of(n, 1024, 1000 + seed, draw.as_ref());
                let a = s.tail_fit().is_ok_and(|f| f.heavy());
                let deep = s.tail_fit_at(64.min(s.tail_len()));
                let b = deep.as_ref().is_ok_and(|f| f.k - 2.0 * f.std_error > 0.5);
                let rules = [(0.5, 2.0), (0.5, 3.0), (0.0, 2.0), (0.0, 3.0)];
                for (v, (below, z)) in vetoed.iter_mut().zip(rules) {
                    let light = deep.as_ref().is_ok_and(|f| f.k + z * f.std_error < below);
                    *v += u64::from(a && light);
                }
                at_m += u64::from(a);
                at_quarter += u64::from(b);
                either += u64::from(a || b);
            }
            println!("N={n:6} {name:16} flags of {seeds}: k̂(M) > 1/2 {at_m}, k̂(64) − 2 s.e. > 1/2 {at_quarter}, either {either}; k̂(M) > 1/2 with k̂(64) + z s.e. < b, (b, z) = (½, 2), (½, 3), (0, 2), (0, 3): {vetoed:?}");
        }
    }
}

/// Flag rates of `diagnose` for smaller capacities (a camera cannot afford K = 1024 per
/// pixel): `cargo test --release --lib stats::tail_tests::capacity_choice -- --ignored
/// --nocapture`.
#[test]
#[ignore]
fn capacity_choice() {
    for capacity in [64usize, 256] {
        for n in [4096usize, 65_536] {
            for (name, draw, _) in cases() {
                let seeds = 500u64;
                let flags = (0..seeds)
                    .filter(|&s| {
                        sketch_of(n, capacity, 1000 + s, draw.as_ref())
                            .diagnose()
                            .is_ok_and(|d| d.heavy)
                    })
                    .count();
                println!("K={capacity:4} N={n:6} {name:16} diagnosed heavy {flags} of {seeds}");
            }
        }
    }
}
