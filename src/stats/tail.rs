//! The largest values of a measurement, kept exactly and mergeably, and the tail index
//! fitted to them.
//!
//! [`TailSketch`] keeps the `K` largest finite values in a min-heap: a value below the
//! current `K`-th largest costs one comparison. The top `K` of a union is the top `K` of
//! the two tops, so merging is exact and the kept multiset (hence every fit) is
//! bit-identical for any batching, thread count or sharding.
//!
//! The fit ([`TailSketch::tail_fit`]) follows Pareto-smoothed importance sampling (Vehtari,
//! Simpson, Gelman, Yao & Gabry, "Pareto Smoothed Importance Sampling", JMLR 25, 2024): the
//! generalized Pareto shape `k` of the exceedances over the `(M+1)`-th largest value,
//! `M = min(K − 1, ⌊3√N⌋, ⌊N/5⌋)`, by Zhang & Stephens (2009, Technometrics 51, "A new and
//! efficient estimation method for the generalized Pareto distribution"), with PSIS'
//! weakly informative prior `k ← (M k + 10·½)/(M + 10)`. A distribution with tail
//! `P(X > x) ∝ x^{−a}` has `k = 1/a`; its variance is infinite when `k > 1/2`, and PSIS
//! calls `k > 0.7` unreliable. The asymptotic standard error of the shape is
//! `(1 + k)/√M` (maximum likelihood, Smith 1985, Biometrika 72; Hosking & Wallis 1987,
//! Technometrics 29), to which Zhang & Stephens' estimator is close in efficiency.
//!
//! Zhang & Stephens over Hill's estimator: the generalized Pareto fit is invariant to a
//! shift of the data (Hill's `(1/M) Σ ln(X₍ᵢ₎/X₍M+1₎)` is not, and needs positive values),
//! and it is what PSIS calibrated its `1/2` and `0.7` thresholds on.
//!
//! The flag rule and its calibration are in [`HEAVY_TAIL_K`] and [`DEEP_TAIL_LEN`]; use
//! [`TailSketch::diagnose`].

use super::error::StatsError;
pub use super::gpd::{zhang_stephens, NoTailFit, TailDiagnosis, TailFit};
use serde::{Deserialize, Serialize};
use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

/// The smallest capacity of a [`TailSketch`].
pub const MIN_CAPACITY: usize = 16;
/// The largest capacity of a [`TailSketch`].
pub const MAX_CAPACITY: usize = 1 << 20;
/// The fewest samples a tail fit accepts: `⌊3√N⌋` and `⌊N/5⌋` are then ≥ 20.
pub const MIN_FIT_SAMPLES: u64 = 100;
/// The fewest distinct strictly positive exceedances a tail fit accepts.
pub const MIN_EXCEEDANCES: usize = 10;

/// The flag rule: a measurement is diagnosed heavy-tailed (variance likely infinite, the
/// t interval not valid) when its fitted shape `k̂ > HEAVY_TAIL_K = 1/2`, PSIS' boundary.
///
/// Calibration, `K = 1024`, 1000 seeds each, flag counts (Clopper–Pearson 95 %):
///
/// | data (true k)              | N = 4096 | N = 65 536 |
/// |----------------------------|----------|------------|
/// | uniform (−1)               | 0 [0, 0.37 %] | 0 [0, 0.37 %] |
/// | exponential (0)            | 0 | 0 |
/// | log-normal σ = 1 (0; k̂ ≈ 0.25) | 3 [0.06 %, 0.9 %] | 0 |
/// | 90 % zeros + exponential (0) | 0 | 0 |
/// | Pareto a = 1.8 (0.556)     | 712 [68 %, 74 %] | 839 [81 %, 86 %] |
/// | Pareto a = 1.5 (0.667)     | 920 [90 %, 93 %] | 999 |
/// | Pareto a = 2 (0.5, log-divergent variance) | 505 | 505 |
/// | Pareto a = 2.5 (0.4, finite) | 128 | 23 |
/// | log-normal σ = 1.5 (0; k̂ ≈ 0.4) | 270 | 10 |
///
/// Reproduce with `cargo test --release --lib stats::tail_tests::calibration -- --ignored
/// --nocapture` (≈ 1 min; it also prints thresholds 0.45 … 0.7). With a fixed threshold
/// the flag rate tends to 1 for every k > 1/2 and to 0 for every k < 1/2 as N grows (the
/// s.e. of k̂ is (1 + k)/√M, M ≈ 3√N); the price is that the boundary case k = 1/2 — the
/// log-divergent second moment `∫ds/s²` near a shared edge, typical of renderers — is
/// flagged about half the time at any N, and tails just below 1/2 or pre-asymptotically
/// heavy (log-normal σ = 1.5) are flagged often at small N. A margin (0.55: log-normal
/// σ = 1 at 1 in 1000, Pareto 1.8 at 52 %) trades detection near 1/2 for fewer flags;
/// since a flag only makes the verdict inconclusive, the boundary itself is used.
///
/// Capacity: keep `K ≥ 256`. With `K = 64` (M = 63) log-normal σ = 1 is diagnosed heavy in
/// 17/500 (N = 4096) and 15/500 (N = 65 536) seeds; with `K = 256`, 2/500 and 0/500, Pareto
/// a = 1.8 363/500 and 356/500 (`stats::tail_tests::capacity_choice`). 256 values cost
/// 2 KiB per measurement (32 MiB for a 128 × 128 camera).
///
/// On the furnace box's estimators with [`TailSketch::diagnose`] (`examples/
/// tail_calibration.rs`, K = 1024; counts of seeds diagnosed heavy, as of the deep look's
/// veto, at 8631b09): area NEE on a radiance meter (infinite variance) 160/200 at N = 4096
/// (by the `M` fit; 166 without the veto), 0/100 at 16 384, 42/100 at 65 536 (the deep
/// look), 100/100 at 2²⁰ (the `M` fit, before the deep look existed); area NEE on a wall
/// and light tracing connected to a wall (infinite variance) 200/200, 100/100 (LT 99/100),
/// 100/100; NEE by solid angle, BSDF path tracing (radiance, wall) and MIS (finite) 0 of
/// 200/100/100 each (BSDF sampling gives no fit at all: its values take few distinct
/// values). NEE's
/// infinite-variance component is rare (about the top 0.1 % of samples), so at N ≈ 16 384
/// it is neither in the `M` fit's bulk nor numerous enough for the deep look. (The
/// replicas' variance check, `stats::replicas`, does not help here: its kurtosis
/// correction absorbs a heavy tail.)
pub const HEAVY_TAIL_K: f64 = 0.5;

/// The deep look of [`TailSketch::diagnose`]: the fit to the 64 largest values, flagged
/// when `k̂₆₄ − 2·s.e. > 1/2` (one-sided, z = 2), and vetoing a flag of the fit at `M`
/// when `k̂₆₄ + 3·s.e. < 0` (a finite upper end).
///
/// Why: a renderer's infinite-variance component can be rare. Next-event estimation by
/// area in the furnace box (`examples/tail_calibration.rs`) has its heavy part in about
/// the top 0.1 % of samples; PSIS' `M = 3√N` (1.2 % at N = 65 536) fits the light bulk
/// below it (k̂ median 0.16, flagged 0/100), while the top 64 are flagged 42/100. The
/// 2-s.e. margin keeps the second look from adding false flags: on the synthetic set of
/// [`HEAVY_TAIL_K`] it flagged 0 of 1000 of every finite-variance case at N = 4096 and
/// 65 536 (`stats::tail_tests::two_looks`).
///
/// The veto: a power law `P(X > x) ∝ x^{−a}` has `k = 1/a > 0` at every depth, so a top 64
/// with a significantly negative shape (a finite upper end) is not one, whatever the fit
/// at `M` says; that fit then straddles the bend of a bounded tail, a crowd of values just
/// under an edge and a few spread above it. The particle tracer's MIS estimate on the
/// quick suite's tilted-rectangle meter is such a bounded sum (a bounded term, plus a
/// bounded landing in 2 % of the samples; variance 0.136 at every N): at N = 4096 its
/// `M = 192` fit reads k̂ ≈ 0.96 (median of 400 seeds, a probe at de88564; 65 % of them in
/// (½, 1), the rest dismissed by the gate as k̂ ≥ 1), its top 64 k̂₆₄ ≈ −0.57 (−0.30 at the
/// 97.5th percentile); the veto clears 395 of the 400 (`z = 2`: 398; `z = 4`: 386). The
/// quick suite's own seed (k̂ = 0.97, inconclusive before the veto) passes with it.
/// Calibration (`stats::tail_tests::calibration`, K = 1024, 1000 seeds, seeds diagnosed
/// heavy without → with the veto, Clopper–Pearson 95 %):
///
/// | data (true k)               | N = 4096 | N = 65 536 |
/// |-----------------------------|----------|------------|
/// | Pareto a = 1.8 (0.556)      | 712 → 712 [68 %, 74 %] | 839 → 839 [81 %, 86 %] |
/// | Pareto a = 1.5 (0.667)      | 920 → 920 [90 %, 94 %] | 999 → 999 [99.4 %, 100 %] |
/// | Pareto a = 2 (0.5)          | 505 → 505 | 505 → 505 |
/// | rare heavy component (1)    | 6 → 6 | 512 → 512 [48 %, 54 %] |
/// | crowd + spread: 98 % U[0, 1), 2 % U[1, 1.4) (finite) | 997 → 0 [0, 0.37 %] | 0 → 0 |
///
/// and unchanged for every other case of [`HEAVY_TAIL_K`]'s table. A veto at
/// `k̂₆₄ + 2·s.e. < 1/2` (the deep flag's mirror) would take 2, 4, 2 (N = 4096) and 16,
/// 5, 5 (N = 65 536) seeds of Pareto a = 1.8, 1.5, 2 (`two_looks`), and 77 of the 181
/// flagged seeds of next-event estimation on the furnace box's radiance meter at
/// N = 4096 (measured at de88564; its top 64 often look light: its heavy part is rarer
/// than 64/N); this one
/// takes none of the synthetic seeds and 6 of the 166 (at 8631b09), none at N = 16 384 or
/// 65 536, none of the other infinite-variance cases, and none that failed the t test.
pub const DEEP_TAIL_LEN: usize = 64;

/// A value ordered by `f64::total_cmp`, for the heap.
#[derive(Clone, Copy, Debug)]
struct Key(f64);

impl PartialEq for Key {
    fn eq(&self, other: &Self) -> bool {
        self.0.total_cmp(&other.0) == Ordering::Equal
    }
}
impl Eq for Key {}
impl PartialOrd for Key {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Key {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// The `K` largest finite values of a stream and the number of finite values seen.
/// Memory O(K); serialized as `{capacity, count, non_finite, largest}` with `largest`
/// sorted in decreasing order.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(into = "SketchRepr", try_from = "SketchRepr")]
pub struct TailSketch {
    capacity: usize,
    count: u64,
    non_finite: u64,
    heap: BinaryHeap<Reverse<Key>>,
}

#[derive(Serialize, Deserialize)]
struct SketchRepr {
    capacity: usize,
    count: u64,
    #[serde(default)]
    non_finite: u64,
    largest: Vec<f64>,
}

impl From<TailSketch> for SketchRepr {
    fn from(s: TailSketch) -> Self {
        SketchRepr {
            capacity: s.capacity,
            count: s.count,
            non_finite: s.non_finite,
            largest: s.largest(),
        }
    }
}

impl TryFrom<SketchRepr> for TailSketch {
    type Error = StatsError;
    fn try_from(r: SketchRepr) -> Result<Self, StatsError> {
        let mut s = TailSketch::new(r.capacity)?;
        if r.largest.len() > r.capacity || r.largest.len() as u64 > r.count {
            return Err(StatsError::Degenerate(
                "tail sketch holds more values than its capacity or count",
            ));
        }
        if let Some(&value) = r.largest.iter().find(|x| !x.is_finite()) {
            return Err(StatsError::NotFinite {
                what: "tail sketch value",
                value,
            });
        }
        s.heap
            .extend(r.largest.into_iter().map(|x| Reverse(Key(x))));
        s.count = r.count;
        s.non_finite = r.non_finite;
        Ok(s)
    }
}

impl PartialEq for TailSketch {
    fn eq(&self, other: &Self) -> bool {
        let bits =
            |s: &TailSketch| -> Vec<u64> { s.largest().iter().map(|x| x.to_bits()).collect() };
        self.capacity == other.capacity
            && self.count == other.count
            && self.non_finite == other.non_finite
            && bits(self) == bits(other)
    }
}

impl TailSketch {
    /// An empty sketch keeping the `capacity` largest values,
    /// `capacity ∈ [MIN_CAPACITY, MAX_CAPACITY]` = [16, 2²⁰].
    pub fn new(capacity: usize) -> Result<Self, StatsError> {
        if !(MIN_CAPACITY..=MAX_CAPACITY).contains(&capacity) {
            return Err(StatsError::OutOfRange {
                what: "tail sketch capacity",
                value: capacity as f64,
                range: "[16, 1048576]",
            });
        }
        Ok(TailSketch {
            capacity,
            count: 0,
            non_finite: 0,
            heap: BinaryHeap::with_capacity(capacity),
        })
    }

    /// Adds one value; non-finite values are only counted.
    #[inline]
    pub fn push(&mut self, x: f64) {
        if !x.is_finite() {
            self.non_finite += 1;
            return;
        }
        self.count += 1;
        if self.heap.len() < self.capacity {
            self.heap.push(Reverse(Key(x)));
        } else if let Some(mut min) = self.heap.peek_mut() {
            if x > min.0 .0 {
                *min = Reverse(Key(x));
            }
        }
    }

    /// Adds `n` zeros at once (what pushing them one by one gives, in O(min(n, K) log K)).
    pub fn push_zeros(&mut self, n: u64) {
        let pushes = n.min(self.capacity as u64);
        for _ in 0..pushes {
            self.push(0.0);
        }
        self.count += n - pushes;
    }

    /// Folds `other` in: the top `K` of the union, `K` the smaller of the two capacities
    /// (sketches of one measurement share theirs).
    pub fn merge(&mut self, other: &TailSketch) {
        self.count += other.count;
        self.non_finite += other.non_finite;
        self.capacity = self.capacity.min(other.capacity);
        for &Reverse(Key(x)) in other.heap.iter() {
            if self.heap.len() < self.capacity {
                self.heap.push(Reverse(Key(x)));
            } else if let Some(mut min) = self.heap.peek_mut() {
                if x > min.0 .0 {
                    *min = Reverse(Key(x));
                }
            }
        }
        while self.heap.len() > self.capacity {
            self.heap.pop();
        }
    }

    /// The capacity `K`.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Number of finite values seen.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Number of non-finite values seen (never kept).
    pub fn non_finite(&self) -> u64 {
        self.non_finite
    }

    /// The kept values, largest first (at most `K`).
    pub fn largest(&self) -> Vec<f64> {
        let mut v: Vec<f64> = self.heap.iter().map(|r| r.0 .0).collect();
        v.sort_unstable_by(|a, b| b.total_cmp(a));
        v
    }

    /// The tail length `M = min(K − 1, ⌊3√N⌋, ⌊N/5⌋)` used by the fit (PSIS' rule).
    pub fn tail_len(&self) -> usize {
        let n = self.count as f64;
        let m = (3.0 * n.sqrt()).floor().min((n / 5.0).floor());
        (m as usize).min(self.capacity - 1)
    }

    /// The generalized Pareto fit to the exceedances over the `(M+1)`-th largest value,
    /// `M` = [`tail_len`](Self::tail_len), or why there is none.
    pub fn tail_fit(&self) -> Result<TailFit, NoTailFit> {
        self.tail_fit_at(self.tail_len())
    }

    /// The heavy-tail diagnosis: the fit at `M` (flag `k̂ > 1/2`, [`HEAVY_TAIL_K`]) and, when
    /// `M > 64`, the deep look at the 64 largest ([`DEEP_TAIL_LEN`]). Heavy if the deep look
    /// flags (`k̂₆₄ − 2 s.e. > 1/2`), or if the fit at `M` flags and the deep look does not
    /// contradict it (`k̂₆₄ + 3 s.e. < 0`, a finite upper end, vetoes: a power law has none
    /// at any depth).
    pub fn diagnose(&self) -> Result<TailDiagnosis, NoTailFit> {
        let fit = self.tail_fit()?;
        let deep = if fit.tail_len > DEEP_TAIL_LEN {
            self.tail_fit_at(DEEP_TAIL_LEN).ok()
        } else {
            None
        };
        let deep_heavy = deep
            .as_ref()
            .is_some_and(|d| d.k - 2.0 * d.std_error > HEAVY_TAIL_K);
        let deep_light = deep.as_ref().is_some_and(|d| d.k + 3.0 * d.std_error < 0.0);
        Ok(TailDiagnosis {
            heavy: deep_heavy || (fit.heavy() && !deep_light),
            deep_heavy,
            deep_light,
            fit,
            deep,
        })
    }

    /// The fit to the `m` largest values' exceedances over the `(m+1)`-th (an experiment's
    /// hook: the flag rule of [`HEAVY_TAIL_K`] is calibrated for `m` = `tail_len()` only).
    /// `m` is clamped to `[MIN_EXCEEDANCES, min(K, N) − 1]`.
    pub fn tail_fit_at(&self, m: usize) -> Result<TailFit, NoTailFit> {
        if self.count < MIN_FIT_SAMPLES {
            return Err(NoTailFit::TooFewSamples {
                count: self.count,
                needed: MIN_FIT_SAMPLES,
            });
        }
        let m = m
            .max(MIN_EXCEEDANCES)
            .min(self.capacity.min(self.count as usize) - 1);
        let top = self.largest();
        let threshold = top[m];
        let mut y: Vec<f64> = top[..m]
            .iter()
            .map(|x| x - threshold)
            .filter(|&d| d > 0.0)
            .collect();
        let distinct = 1 + y.windows(2).filter(|w| w[0] != w[1]).count();
        if y.is_empty() || distinct < MIN_EXCEEDANCES {
            return Err(NoTailFit::FewExceedances {
                exceedances: if y.is_empty() { 0 } else { distinct },
                tail_len: m,
                threshold,
                needed: MIN_EXCEEDANCES,
            });
        }
        y.reverse(); // ascending
                     // In units of the largest exceedance: the fit is scale-equivariant (k̂ scale free,
                     // σ̂ in y's units), and its products and logs then stay well inside f64 for
                     // values near its ends (an Le of 1e±300).
        let unit = y[y.len() - 1];
        y.iter_mut().for_each(|v| *v /= unit);
        let (k, sigma) = zhang_stephens(&y);
        let sigma = sigma * unit;
        let k = (y.len() as f64 * k + 10.0 * 0.5) / (y.len() as f64 + 10.0);
        Ok(TailFit {
            k,
            sigma,
            std_error: (1.0 + k).abs() / (y.len() as f64).sqrt(),
            exceedances: y.len(),
            tail_len: m,
            threshold,
            count: self.count,
        })
    }
}
