//! Seeds: the one place where streams are derived. Every generator furnace draws from is
//! keyed here, from the run's seed down to one batch:
//!
//! ```text
//! run seed ──job──▶ job seed ──replica r──▶ replica seed ──batch b──▶ PCG64 stream
//!                       │                        └──block k──▶ Sobol scramble ──path j──▶ path scramble
//!                       ├──pilot──▶ pilot seed (the bias budget's pilot run)
//!                       └──tuning──▶ tuning seed (the pilot that makes an estimator's
//!                                    free choices for the job, e.g. its roulette)
//! ```
//!
//! (The Sobol branch is the quasi-random sampler's, [`super::generator::Sampler::Sobol`]:
//! one scramble per block of 2¹⁶ samples of a replica, one per path of a sample, and a
//! pseudo-random stream past the scrambled dimensions.)
//!
//! Shard merging and the thread-count independence of every result rest on these
//! functions returning the same bits forever: `tests` pins their outputs (golden values,
//! as rand's `value_stability` tests do). Changing any of them changes every number that
//! furnace reports for a given seed.

use rand::SeedableRng;
use rand_pcg::{Pcg64, Pcg64Mcg};

/// SplitMix64's output function (Steele, Lea & Flood, "Fast Splittable Pseudorandom
/// Number Generators", OOPSLA 2014): a bijective mix of 64 bits.
pub fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of a job (case, sensor, estimator) of a run seeded with `run`: each key
/// folded in by `s ← mix(s ⊕ mix(k))`.
pub fn job(run: u64, key: [u64; 3]) -> u64 {
    key.iter().fold(mix(run), |s, &k| mix(s ^ mix(k)))
}

/// The run seed of timing repeat `k` of a benchmark of a suite seeded with `run`: the
/// suite's own seed for `k = 0` (what `furnace run` samples), a stream of its own after.
pub fn repeat(run: u64, k: u32) -> u64 {
    if k == 0 {
        run
    } else {
        mix(run ^ mix(0xBE4C_0000 + k as u64))
    }
}

/// The seed of replica `r` of a job seeded with `job`.
pub fn replica(job: u64, r: u32) -> u64 {
    mix(job ^ mix(0x5EED_0000 + r as u64))
}

/// The seed of the pilot run that sizes a bias budget: a stream of its own, so the
/// samples that are judged stay independent of how many of them were chosen.
pub fn pilot(seed: u64) -> u64 {
    seed ^ 0x9110_7000_0000_0001
}

/// The seed of the pilot that makes an estimator's free choices for a job (its roulette
/// threshold, say): a stream of its own, so the job's samples stay independent of the
/// choice.
pub fn tuning(seed: u64) -> u64 {
    mix(seed ^ 0x70E5_7000_0000_0007)
}

/// The seed of the second estimator of a comparison, independent of the first's.
pub fn second(seed: u64) -> u64 {
    seed ^ 0x5DEE_CE66_D1CE_5EED
}

/// The seed of the second estimator's pilot in a comparison.
pub fn second_pilot(seed: u64) -> u64 {
    pilot(seed) ^ 0xB
}

/// The generator of batch `b` of a run seeded with `seed`: its 256-bit PCG seed (state
/// and stream) is four SplitMix64 outputs keyed by `(seed, b)`, so no two batches share
/// a state or a stream.
pub fn batch_rng(seed: u64, batch: u64) -> Pcg64 {
    let key = mix(seed) ^ mix(batch.wrapping_mul(0xD1B5_4A32_D192_ED03));
    let mut bytes = [0u8; 32];
    for (k, chunk) in bytes.chunks_exact_mut(8).enumerate() {
        chunk.copy_from_slice(&mix(key.wrapping_add(k as u64)).to_le_bytes());
    }
    Pcg64::from_seed(bytes)
}

/// The scramble key of block `k` (samples `[k·2¹⁶, (k + 1)·2¹⁶)`) of the Sobol sequence
/// of a replica seeded with `seed`: each block is an independent Owen scrambling.
pub fn sobol_block(seed: u64, block: u64) -> u64 {
    mix(seed ^ mix(0x50B0_1000_0000_0000 ^ block))
}

/// The scramble key of path `j` of a sample whose stream has key `key`: the paths of a
/// sample (a camera's pixels) see the same point index, each under its own scrambling.
pub fn sobol_path(key: u64, path: u64) -> u64 {
    mix(key ^ mix(0x9A7B_0000_0000_0000 ^ path))
}

/// The pseudo-random stream that pads point `index` of the stream keyed `key` past its
/// scrambled dimensions (an MCG of 128 bits: its state is two SplitMix64 outputs).
pub fn sobol_pad(key: u64, index: u64) -> Pcg64Mcg {
    let k = mix(key ^ mix(0x9AD0_0000_0000_0000 ^ index));
    Pcg64Mcg::new((u128::from(mix(k)) << 64) | u128::from(mix(k ^ 1)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    /// Golden values: these outputs must never change (shards written by one build are
    /// merged by another, and reports are compared across commits by seed).
    #[test]
    fn derivations_are_pinned() {
        let got = [
            mix(0),
            mix(1),
            job(1, [0, 0, 0]),
            job(7, [3, 1, 4]),
            replica(job(1, [0, 0, 0]), 0),
            replica(job(1, [0, 0, 0]), 31),
            pilot(1),
            second(1),
            second_pilot(1),
            tuning(1),
        ];
        let pinned = GOLDEN;
        assert_eq!(got, pinned, "seed derivation changed: {got:#018x?}");
    }

    /// A benchmark's repeat 0 is the suite's own run; the others are pinned (checked
    /// against the Python SplitMix64 of the golden values below).
    #[test]
    fn repeats_are_pinned() {
        assert_eq!(repeat(1, 0), 1);
        assert_eq!(
            [repeat(1, 1), repeat(7, 4)],
            [0xf0f3_8bf0_53b3_b2a2, 0x3ce3_8d76_8e77_6751]
        );
    }

    #[test]
    fn batch_streams_are_pinned() {
        let mut first = batch_rng(1, 0);
        let mut other = batch_rng(1, 1);
        let got = [first.next_u64(), first.next_u64(), other.next_u64()];
        assert_eq!(got, GOLDEN_STREAM, "batch stream changed: {got:#018x?}");
    }

    #[test]
    fn sobol_derivations_are_pinned() {
        let mut pad = sobol_pad(1, 2);
        let got = [
            sobol_block(1, 0),
            sobol_block(1, 1),
            sobol_path(1, 0),
            sobol_path(1, 7),
            pad.next_u64(),
        ];
        assert_eq!(
            got, GOLDEN_SOBOL,
            "Sobol scramble derivation changed: {got:#018x?}"
        );
    }

    /// Checked against an independent SplitMix64 in Python (`mix(0)` is SplitMix64's
    /// well-known first output from state 0).
    const GOLDEN: [u64; 10] = [
        0xe220_a839_7b1d_cdaf,
        0x910a_2dec_8902_5cc1,
        0x0936_eb4e_e2ce_635c,
        0xb8bc_7b6f_7c70_ead8,
        0x0087_283b_6f7c_d31f,
        0x0e47_8e40_c202_fdc4,
        0x9110_7000_0000_0000,
        0x5dee_ce66_d1ce_5eec,
        0x9110_7000_0000_000b,
        0x0fd0_7efd_f636_4c75,
    ];
    /// `sobol_block`, `sobol_path` and the first output of `sobol_pad(1, 2)`, checked
    /// against an independent SplitMix64 and MCG128-XSL-RR in Python.
    const GOLDEN_SOBOL: [u64; 5] = [
        0xcef9_11c4_f9ff_6f35,
        0x9fd5_3291_c627_1055,
        0x5051_c25b_4c42_092c,
        0x646b_7775_70b3_0dea,
        2_491_686_184_913_126_263,
    ];
    /// The first outputs of PCG64 (rand_pcg's `Lcg128Xsl64`) on batches 0 and 1 of seed 1.
    const GOLDEN_STREAM: [u64; 3] = [
        0xf9bc_5fd5_e0eb_fff9,
        0x6073_0fba_9ca8_aef9,
        0x894f_1eac_a97a_b1fa,
    ];
}
