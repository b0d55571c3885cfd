use super::*;
use rand::RngExt;

/// The first `n` samples' draws `0..dims` (one path per sample when `path`).
fn points(seed: u64, start: u64, n: usize, dims: usize, path: bool) -> Vec<Vec<u64>> {
    let mut g = Generator::sobol(seed, start);
    (0..n)
        .map(|_| {
            g.next_sample();
            let mut p = if path { g.for_path() } else { g.clone() };
            (0..dims).map(|_| p.next_u64()).collect()
        })
        .collect()
}

/// A power-of-two prefix of 2^m points is a (0, m, 1)-net in each scrambled dimension:
/// one point in each interval `[k/2^m, (k + 1)/2^m)` (the Sobol sequence's and, under
/// Owen scrambling and Burley's index shuffle, the randomized one's).
#[test]
fn every_scrambled_dimension_is_stratified() {
    let m = 10;
    for path in [false, true] {
        let pts = points(7, 0, 1 << m, DIMENSIONS as usize, path);
        for d in 0..DIMENSIONS as usize {
            let mut seen = vec![false; 1 << m];
            for p in &pts {
                seen[(p[d] >> (64 - m)) as usize] = true;
            }
            assert!(seen.iter().all(|&s| s), "dimension {d} (path {path})");
        }
    }
}

/// Dimensions 0 and 1 form a (0, m, 2)-net: every elementary box of `2^a × 2^(m − a)`
/// holds one point (Sobol's first two dimensions are a (0, 2)-sequence).
#[test]
fn the_first_two_dimensions_are_a_two_dimensional_net() {
    let m = 8;
    let pts = points(11, 0, 1 << m, 2, true);
    for a in 0..=m {
        let mut seen = vec![false; 1 << m];
        for p in &pts {
            let top = |u: u64, bits: u32| u.checked_shr(64 - bits).unwrap_or(0);
            let (x, y) = (top(p[0], a), top(p[1], m - a));
            seen[((x << (m - a)) | y) as usize] = true;
        }
        assert!(seen.iter().all(|&s| s), "boxes 2^{a} × 2^{}", m - a);
    }
}

/// A batch starting at sample `s` continues the replica's sequence exactly.
#[test]
fn batches_continue_the_sequence() {
    let whole = points(3, 0, 96, 8, true);
    let tail = points(3, 64, 32, 8, true);
    assert_eq!(&whole[64..], &tail[..]);
}

/// Replicas, paths and blocks are scrambled independently; past the scrambled
/// dimensions the draws are pseudo-random and still in [0, 1).
#[test]
fn replicas_paths_blocks_and_padding_differ() {
    assert_ne!(points(1, 0, 4, 4, true), points(2, 0, 4, 4, true));
    let mut g = Generator::sobol(1, 0);
    g.next_sample();
    let (mut a, mut b) = (g.for_path(), g.for_path());
    assert_ne!(a.next_u64(), b.next_u64());
    // Sample 0 of block 0 and of block 1 (a new scrambling).
    assert_ne!(points(1, 0, 1, 4, true), points(1, BLOCK, 1, 4, true));
    let deep = points(5, 0, 64, DIMENSIONS as usize + 8, true);
    let pads: Vec<u64> = deep.iter().map(|p| p[DIMENSIONS as usize + 3]).collect();
    let distinct: std::collections::HashSet<_> = pads.iter().collect();
    assert_eq!(distinct.len(), pads.len());
    let mut g = Generator::sobol(5, 0);
    g.next_sample();
    for _ in 0..200 {
        let u: f64 = g.random();
        assert!((0.0..1.0).contains(&u));
    }
}

/// An `f64` drawn from a scrambled coordinate integrates `u` over a prefix of 2^12
/// points to within one stratum; its low bits are filled (not a multiple of 2⁻³²).
#[test]
fn f64_uniforms_keep_their_resolution() {
    let mut g = Generator::sobol(9, 0);
    let n = 1 << 12;
    let mut sum = 0.0;
    let mut fine = 0;
    for _ in 0..n {
        g.next_sample();
        let u: f64 = g.for_path().random();
        sum += u;
        fine += usize::from((u * 2f64.powi(32)).fract() != 0.0);
    }
    assert!((sum / n as f64 - 0.5).abs() < 1.0 / n as f64);
    assert!(fine > n * 9 / 10);
}

/// Pseudo-random batches are what they were: the batch's PCG64 stream.
#[test]
fn pseudo_batches_are_the_pcg_streams() {
    let plan = crate::runner::Plan::new(5, 100);
    let mut g = Generator::for_batch(Sampler::Pseudo, &plan, 1);
    let mut r = crate::runner::batch_rng(5, 1);
    g.next_sample();
    assert_eq!(g.next_u64(), r.next_u64());
}

/// The four-at-a-time coordinates are the one-at-a-time ones: `parts::sobol_rev` under
/// the same scrambling (Burley's construction, dimension by dimension).
#[test]
fn four_dimensions_at_once_are_each_dimension() {
    let mut g = Generator::sobol(13, 100);
    g.next_sample();
    let mut p = g.for_path();
    let Stream::Sobol(s) = &p.stream else {
        unreachable!()
    };
    let (shuffled, high) = (super::shuffle(s.key, s.index), (s.key >> 32) as u32);
    for d in 0..DIMENSIONS {
        let one = parts::owen_scramble_rev(
            parts::sobol_rev(shuffled, d),
            parts::hash(high ^ d.wrapping_mul(0x9c8f_2d3b)),
        )
        .reverse_bits();
        assert_eq!(p.next_u32(), one, "dimension {d}");
    }
}

/// The tabulated Sobol point is sobol_burley's, for every index of a block (its top 16
/// bits) and every set of four dimensions a path draws.
#[test]
fn tabulated_points_are_the_crates() {
    for set in 0..DIMENSIONS / 4 {
        for top in 0..1u32 << 16 {
            let index_rev = (top << 16) | (top.wrapping_mul(0x9e37) & 0xffff);
            let ours: [u32; 4] = super::sobol_int4_rev(index_rev, set).into();
            let theirs: [u32; 4] = parts::sobol_int4_rev(index_rev, set).into();
            assert_eq!(ours, theirs, "set {set}, index {index_rev:#x}");
        }
    }
}

/// A 64-bit draw is the coordinate in the top half and `hash(c ^ key ^ (d + 1))` in the
/// low half for dimension `d` (the rule the four-at-a-time fill keeps, pinned here).
#[test]
fn the_low_half_of_a_draw_is_the_hash_of_its_coordinate() {
    let mut g = Generator::sobol(3, 77);
    g.next_sample();
    let p = g.for_path();
    let (mut wide, mut narrow) = (p.clone(), p);
    let Stream::Sobol(s) = &wide.stream else {
        unreachable!()
    };
    let key = s.key as u32;
    for d in 0..DIMENSIONS {
        let x = wide.next_u64();
        let c = narrow.next_u32();
        assert_eq!((x >> 32) as u32, c, "dimension {d}");
        assert_eq!(x as u32, parts::hash(c ^ key ^ (d + 1)), "dimension {d}");
    }
}
