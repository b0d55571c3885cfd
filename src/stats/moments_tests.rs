//! The third and fourth moments and the non-zero count of [`Accumulator`], and the proof
//! that adding them left the original count, mean, M2, min and max bit-identical.

use super::accumulator::Accumulator;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// The accumulator as it was before M3, M4 and the non-zero count (Welford push, Chan et
/// al. merge), kept verbatim as the reference for bit-identity.
#[derive(Clone, Copy, Default)]
struct Old {
    count: u64,
    mean: f64,
    m2: f64,
    min: f64,
    max: f64,
}

impl Old {
    fn push(&mut self, x: f64) {
        if self.count == 0 {
            self.min = x;
            self.max = x;
        } else {
            self.min = self.min.min(x);
            self.max = self.max.max(x);
        }
        self.count += 1;
        let delta = x - self.mean;
        self.mean += delta / self.count as f64;
        self.m2 += delta * (x - self.mean);
    }

    fn merge(&mut self, other: &Old) {
        if other.count == 0 {
            return;
        }
        if self.count == 0 {
            *self = *other;
            return;
        }
        let na = self.count as f64;
        let nb = other.count as f64;
        let n = na + nb;
        let delta = other.mean - self.mean;
        self.mean = if self.count >= other.count {
            self.mean + delta * (nb / n)
        } else {
            other.mean - delta * (na / n)
        };
        self.m2 += other.m2 + delta * delta * (na * nb / n);
        self.count += other.count;
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
    }

    fn bits(&self) -> [u64; 5] {
        [
            self.count,
            self.mean.to_bits(),
            self.m2.to_bits(),
            self.min.to_bits(),
            self.max.to_bits(),
        ]
    }
}

fn bits(a: &Accumulator) -> [u64; 5] {
    [
        a.count(),
        a.mean().to_bits(),
        a.m2().to_bits(),
        a.min().to_bits(),
        a.max().to_bits(),
    ]
}

/// A skewed camera-pixel-like sample: 0 w.p. 0.7, else a log-normal value.
fn pixel_values(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            if rng.random::<f64>() < 0.7 {
                0.0
            } else {
                let u: f64 = rng.random::<f64>().max(1e-300);
                (3.0 * (-2.0 * u.ln()).sqrt() * rng.random::<f64>()).exp()
            }
        })
        .collect()
}

/// The old doubling merge of `n` zeros, as `estimators::splats::zeros` does it.
fn old_zeros(mut n: u64) -> Old {
    let mut out = Old::default();
    let mut power = Old::default();
    power.push(0.0);
    while n > 0 {
        if n & 1 == 1 {
            out.merge(&power);
        }
        let p = power;
        power.merge(&p);
        n >>= 1;
    }
    out
}

#[test]
fn original_moments_are_bit_identical() {
    let xs = pixel_values(5000, 7);
    let mut old = Old::default();
    let mut new = Accumulator::new();
    for &x in &xs {
        old.push(x);
        new.push(x);
        assert_eq!(old.bits(), bits(&new));
    }
    // Merges in uneven batches (both branches of the weighted mean), then zeros.
    let mut rng = Pcg64::seed_from_u64(8);
    let (mut old_sum, mut new_sum) = (Old::default(), Accumulator::new());
    let mut i = 0;
    while i < xs.len() {
        let len = rng.random_range(1..700).min(xs.len() - i);
        let mut o = Old::default();
        xs[i..i + len].iter().for_each(|&x| o.push(x));
        old_sum.merge(&o);
        new_sum.merge(&Accumulator::from_slice(&xs[i..i + len]));
        assert_eq!(old_sum.bits(), bits(&new_sum));
        i += len;
    }
    for n in [1u64, 3, 1000, 123_457] {
        old_sum.merge(&old_zeros(n));
        new_sum.merge_zeros(n);
        assert_eq!(old_sum.bits(), bits(&new_sum), "after {n} zeros");
    }
    // Sibling: a reordered mean update (x̄ + δ/n computed as (x̄·(n−1) + x)/n) is not
    // bit-identical on the same data, so the comparison above can fail.
    let (mut count, mut mean) = (0u64, 0.0f64);
    let mut differs = 0;
    for (k, &x) in xs.iter().enumerate() {
        count += 1;
        mean = (mean * (count - 1) as f64 + x) / count as f64;
        let mut o = Old::default();
        xs[..=k].iter().for_each(|&v| o.push(v));
        differs += usize::from(o.mean.to_bits() != mean.to_bits());
        if k > 300 {
            break;
        }
    }
    assert!(differs > 0);
}

#[test]
fn zeros_at_once_equal_zeros_pushed_and_doubled() {
    for n in [0u64, 1, 2, 5, 64, 1001] {
        let mut pushed = Accumulator::new();
        (0..n).for_each(|_| pushed.push(0.0));
        assert_eq!(Accumulator::zeros(n), pushed, "n = {n}");
        let mut a = Accumulator::from_slice(&[2.0, 0.0, 5.0]);
        let mut b = a;
        a.merge_zeros(n);
        (0..n).for_each(|_| b.push(0.0));
        assert_eq!(a.count(), b.count());
        assert_eq!(a.nonzero(), 2);
        assert!((a.m3() - b.m3()).abs() <= 1e-12 * b.m3().abs().max(1.0));
        assert!((a.m4() - b.m4()).abs() <= 1e-12 * b.m4().abs().max(1.0));
    }
}

#[test]
fn hand_computed_higher_moments() {
    // x = 1, 2, 3, 4, 10: x̄ = 4, deviations −3, −2, −1, 0, 6:
    // M2 = 50, M3 = 180, M4 = 1394, g₁ = √5·180/50^{3/2}, g₂ = 5·1394/50² − 3.
    let acc = Accumulator::from_slice(&[1.0, 2.0, 3.0, 4.0, 10.0]);
    assert!((acc.m3() - 180.0).abs() < 1e-12, "{}", acc.m3());
    assert!((acc.m4() - 1394.0).abs() < 1e-11, "{}", acc.m4());
    let g1 = 5f64.sqrt() * 180.0 / 50f64.powf(1.5);
    assert!((acc.skewness() - g1).abs() < 1e-14);
    assert!((acc.excess_kurtosis() - (5.0 * 1394.0 / 2500.0 - 3.0)).abs() < 1e-14);
    assert_eq!(acc.nonzero(), 5);
    // The same through a merge of [1, 2] and [3, 4, 10].
    let m = Accumulator::from_slice(&[1.0, 2.0]) + Accumulator::from_slice(&[3.0, 4.0, 10.0]);
    assert!((m.m3() - 180.0).abs() < 1e-12 && (m.m4() - 1394.0).abs() < 1e-11);
    // Sibling: the merge without Pébay's cross terms (M3 = M3ₐ + M3_b) is far off.
    let a = Accumulator::from_slice(&[1.0, 2.0]);
    let b = Accumulator::from_slice(&[3.0, 4.0, 10.0]);
    assert!((a.m3() + b.m3() - 180.0).abs() > 10.0);
    // Symmetric data have no skewness; undefined cases are NaN.
    assert_eq!(Accumulator::from_slice(&[1.0, 2.0, 3.0]).skewness(), 0.0);
    assert!(Accumulator::from_slice(&[2.0; 4]).skewness().is_nan());
    assert!(Accumulator::new().m3().is_nan());
}

#[test]
fn higher_moments_match_two_pass_under_any_batching() {
    let xs = pixel_values(4000, 9);
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let (m3, m4) = xs.iter().fold((0.0, 0.0), |(a, b), x| {
        let d = x - mean;
        (a + d * d * d, b + d * d * d * d)
    });
    let single = Accumulator::from_slice(&xs);
    let mut rng = Pcg64::seed_from_u64(10);
    let mut batched = Accumulator::new();
    let mut i = 0;
    while i < xs.len() {
        let len = rng.random_range(1..300).min(xs.len() - i);
        batched += Accumulator::from_slice(&xs[i..i + len]);
        i += len;
    }
    for acc in [single, batched] {
        assert!(
            (acc.m3() - m3).abs() <= 1e-10 * m3.abs(),
            "{} vs {m3}",
            acc.m3()
        );
        assert!((acc.m4() - m4).abs() <= 1e-10 * m4, "{} vs {m4}", acc.m4());
        assert_eq!(
            acc.nonzero(),
            xs.iter().filter(|&&x| x != 0.0).count() as u64
        );
    }
    // Exponential data: g₁ → 2, g₂ → 6 (s.e. ≈ √(6·… )/√n, loose bounds at n = 2e5).
    let mut rng = Pcg64::seed_from_u64(11);
    let e: Accumulator = (0..200_000)
        .map(|_| -(1.0 - rng.random::<f64>()).ln())
        .collect();
    assert!((e.skewness() - 2.0).abs() < 0.15, "{}", e.skewness());
    assert!(
        (e.excess_kurtosis() - 6.0).abs() < 2.0,
        "{}",
        e.excess_kurtosis()
    );
}

#[test]
fn shard_files_without_the_new_fields_still_read() {
    let json = r#"{"count":3,"non_finite":0,"mean":2.0,"m2":2.0,"min":1.0,"max":3.0}"#;
    let acc: Accumulator = serde_json::from_str(json).unwrap();
    assert_eq!(
        (acc.count(), acc.mean(), acc.m3(), acc.nonzero()),
        (3, 2.0, 0.0, 0)
    );
    let full = Accumulator::from_slice(&[1.0, 0.0, 7.5]);
    let back: Accumulator = serde_json::from_str(&serde_json::to_string(&full).unwrap()).unwrap();
    assert_eq!(back, full);
}

/// Per-sample cost of the push, old (two moments) and new (four moments and the non-zero
/// count): `cargo test --release --lib stats::moments_tests::push_cost -- --ignored
/// --nocapture`. Prints; a timing is not asserted on a shared machine.
#[test]
#[ignore]
fn push_cost() {
    let xs = pixel_values(1 << 20, 12);
    let reps = 50;
    let t = std::time::Instant::now();
    let mut old = Old::default();
    for _ in 0..reps {
        xs.iter().for_each(|&x| old.push(std::hint::black_box(x)));
    }
    let old_ns = t.elapsed().as_secs_f64() * 1e9 / (reps * xs.len()) as f64;
    let t = std::time::Instant::now();
    let mut new = Accumulator::new();
    for _ in 0..reps {
        xs.iter().for_each(|&x| new.push(std::hint::black_box(x)));
    }
    let new_ns = t.elapsed().as_secs_f64() * 1e9 / (reps * xs.len()) as f64;
    println!(
        "push: old {old_ns:.2} ns, new {new_ns:.2} ns ({} {})",
        old.mean,
        new.mean()
    );
}
