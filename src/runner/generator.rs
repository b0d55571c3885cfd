//! What an estimator draws its uniforms from: [`Generator`], separated from what draws
//! them (the estimators take `&mut Generator` and call `rand`'s `RngExt` on it, as on any
//! generator).
//!
//! A batch has one generator; each path of a sample takes its own
//! ([`Generator::for_path`]), so a path that uses more or fewer numbers (a skip switched
//! on) leaves every other path bit-identical.
//!
//! Two samplers ([`Sampler`]): pseudo-random (PCG64), and randomized quasi-Monte Carlo,
//! where draw `d` of sample `i` is coordinate `d` of point `i` of an Owen-scrambled Sobol
//! sequence (Burley 2020, "Practical Hash-based Owen Scrambling", JCGT 9(4), through the
//! `sobol_burley` crate's parts), one independent scrambling per replica.

use super::seed;
use rand::{Rng, SeedableRng, TryRng};
use rand_pcg::{Pcg64, Pcg64Mcg};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use sobol_burley::parts::{self, Int4};
use std::convert::Infallible;
use std::sync::OnceLock;

/// Where a job's uniforms come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Sampler {
    /// PCG64 streams: samples independent, the per-sample statistics valid.
    #[default]
    Pseudo,
    /// Owen-scrambled Sobol points, one scrambling per replica: within a replica the
    /// samples are dependent (that is the point: for a smooth integrand in `s`
    /// dimensions the RMSE falls as `N^(−3/2) (log N)^((s−1)/2)`, Owen 1997), so only the
    /// replicas' means are independent, and the interval comes from their spread
    /// (Student t on `R − 1` degrees of freedom).
    Sobol,
}

impl Sampler {
    /// `pseudo` or `sobol`, as suites spell it.
    pub fn name(self) -> &'static str {
        match self {
            Sampler::Pseudo => "pseudo",
            Sampler::Sobol => "sobol",
        }
    }
}

/// The stream an estimator draws from: a PCG64 stream (Melissa O'Neill, "PCG: A Family
/// of Simple Fast Space-Efficient Statistically Good Algorithms for Random Number
/// Generation", 2014) keyed by [`super::seed`], or a scrambled Sobol point.
#[derive(Clone, Debug)]
pub struct Generator {
    stream: Stream,
}

#[derive(Clone, Debug)]
enum Stream {
    Pseudo(Pcg64),
    Sobol(Sobol),
}

/// The PCG increment of every path's generator (any odd constant: the paths differ by
/// their state, drawn from the batch's stream).
const PATH_STREAM: u128 = 0x0a02_bdbf_7bb3_c0a7_ac28_fa16_a64a_bf96;

/// Scrambled Sobol dimensions a path draws before it pads with pseudo-random numbers.
/// 64 covers the first bounces of any estimator here (a camera's pixel position and a
/// next-event bounce take 2 + 5 or so each), where most of the integrand's variation
/// lies; deeper bounces carry a weight of `ρᵏ` and gain little from stratification, and
/// the high dimensions of a Sobol sequence have the weakest low-dimensional projections
/// (sobol_burley has 256).
pub const DIMENSIONS: u32 = 64;

/// Points in one scrambled block: sobol_burley's sequence length, 2¹⁶.
pub const BLOCK: u64 = 1 << 16;

/// The state of a quasi-random stream: point `index` of the replica's sequence, under
/// the scrambling `key`.
#[derive(Clone, Debug)]
struct Sobol {
    /// The replica's seed: each block's scrambling derives from it.
    seed: u64,
    /// The current sample's index within the replica.
    index: u64,
    /// No sample begun yet: the first [`Generator::next_sample`] stays at `index`.
    fresh: bool,
    /// This stream's scrambling key: a batch's stream, the current block's (from which its
    /// paths' keys derive); a path's, its own.
    key: u64,
    /// The point index within the block, bit-reversed and shuffled (Burley's
    /// index scrambling, keyed by the low half of `key`), computed at the first draw
    /// (a batch's stream moves from sample to sample, but only its paths draw).
    shuffled: Option<u32>,
    /// The next dimension to draw.
    dim: u32,
    /// Paths taken in the current sample.
    paths: u64,
    /// The pseudo-random stream past [`DIMENSIONS`], made when first needed.
    pad: Option<Pcg64Mcg>,
    /// Draws of dimensions `4⌊dim/4⌋ …` ([`Sobol::draw`]; computed four at a time, by
    /// SIMD where there is some).
    cache: [u64; 4],
}

impl Sobol {
    fn at(seed: u64, index: u64, key: u64) -> Self {
        Self {
            seed,
            index,
            fresh: false,
            key,
            shuffled: None,
            dim: 0,
            paths: 0,
            pad: None,
            cache: [0; 4],
        }
    }

    /// The next dimension's draw, or `None` past [`DIMENSIONS`]: its coordinate in the
    /// top 32 bits, a hash of it in the low 32 (so an `f64` uniform keeps 53 bits of
    /// resolution; the top bits alone set which of the 2³² strata it lies in, so it stays
    /// uniform). [`Sobol::next_u32`] takes the coordinate alone.
    #[inline]
    fn draw(&mut self) -> Option<u64> {
        let d = self.dim;
        if d >= DIMENSIONS {
            return None;
        }
        self.dim += 1;
        if d.is_multiple_of(4) {
            self.fill(d);
        }
        Some(self.cache[(d % 4) as usize])
    }

    /// Computes the draws of dimensions `d … d + 3` into the cache. Kept out of line, so
    /// that the generator's draw, pseudo-random or not, stays small enough to inline.
    #[inline(never)]
    fn fill(&mut self, d: u32) {
        let (key, index) = (self.key, self.index);
        let shuffled = *self.shuffled.get_or_insert_with(|| shuffle(key, index));
        let sobol = sobol_int4_rev(shuffled, d / 4);
        // One nested (Owen) scrambling per dimension, keyed by the high half of
        // `key` (distinct dimensions give distinct keys: the multiplier is odd).
        let high = (self.key >> 32) as u32;
        let keys: [u32; 4] =
            std::array::from_fn(|k| high ^ (d + k as u32).wrapping_mul(0x9c8f_2d3b));
        let scramble = parts::hash_int4(keys.into());
        let c = parts::owen_scramble_int4_rev(sobol, scramble).reverse_bits();
        // The low halves, `hash(c ^ key ^ (d + 1))` for dimension `d`.
        let low = self.key as u32;
        let salts: [u32; 4] = std::array::from_fn(|k| low ^ (d + 1 + k as u32));
        let lows: [u32; 4] = parts::hash_int4(c ^ salts.into()).into();
        let c: [u32; 4] = c.into();
        self.cache = std::array::from_fn(|k| (u64::from(c[k]) << 32) | u64::from(lows[k]));
    }

    fn pad(&mut self) -> &mut Pcg64Mcg {
        let (key, index) = (self.key, self.index);
        self.pad.get_or_insert_with(|| seed::sobol_pad(key, index))
    }

    #[inline]
    fn next_u32(&mut self) -> u32 {
        match self.draw() {
            Some(c) => (c >> 32) as u32,
            None => self.pad().next_u32(),
        }
    }

    #[inline]
    fn next_u64(&mut self) -> u64 {
        match self.draw() {
            Some(c) => c,
            None => self.pad().next_u64(),
        }
    }

    fn next_sample(&mut self) {
        if self.fresh {
            self.fresh = false;
        } else {
            self.index += 1;
        }
        // A new block (every 2¹⁶ samples) takes a scrambling of its own.
        let key = if self.index.is_multiple_of(BLOCK) {
            seed::sobol_block(self.seed, self.index / BLOCK)
        } else {
            self.key
        };
        *self = Sobol::at(self.seed, self.index, key);
    }
}

/// `parts::sobol_int4_rev(index_rev, set)` by two table reads. The unscrambled Sobol point
/// is linear over GF(2) in the index bits (Sobol' 1967: the XOR of one direction vector
/// per set bit), and sobol_burley reads the index's top 16 bits only, so it is the XOR
/// of the points of its two top bytes, each tabulated once from the crate's own function.
#[inline]
fn sobol_int4_rev(index_rev: u32, set: u32) -> Int4 {
    let table = SOBOL_BYTES.get_or_init(|| {
        (0..DIMENSIONS / 4)
            .flat_map(|set| {
                (0..2u32).flat_map(move |byte| {
                    (0..256u32).map(move |b| parts::sobol_int4_rev(b << (24 - 8 * byte), set))
                })
            })
            .collect()
    });
    let at = (set * 512) as usize;
    table[at + (index_rev >> 24) as usize] ^ table[at + 256 + ((index_rev >> 16) & 0xff) as usize]
}

/// [`sobol_int4_rev`]'s table: for each set of four dimensions, the points of the index's
/// top byte `b` (as `b·2²⁴`), then of its second byte (as `b·2¹⁶`).
static SOBOL_BYTES: OnceLock<Vec<Int4>> = OnceLock::new();

/// Burley's index shuffle: the point index within its block, bit-reversed, under a
/// nested scrambling keyed by the low half of `key` (it permutes the points of each
/// power-of-two prefix of the block among themselves, so each prefix stays a net).
#[inline]
fn shuffle(key: u64, index: u64) -> u32 {
    let within = (index % BLOCK) as u32;
    parts::owen_scramble_rev(within.reverse_bits(), parts::hash(key as u32 ^ 0x79c6_8e4a))
}

impl Generator {
    /// A pseudo-random generator drawing from `rng`.
    pub fn pseudo(rng: Pcg64) -> Self {
        Self {
            stream: Stream::Pseudo(rng),
        }
    }

    /// The quasi-random generator of a replica seeded with `seed`, at its sample `start`
    /// (the first [`Generator::next_sample`] begins that sample).
    pub fn sobol(seed: u64, start: u64) -> Self {
        let mut s = Sobol::at(seed, start, seed::sobol_block(seed, start / BLOCK));
        s.fresh = true;
        Self {
            stream: Stream::Sobol(s),
        }
    }

    /// The generator of batch `b` of `plan` under `sampler`: the batch's PCG64 stream, or
    /// the replica's Sobol sequence from the batch's first sample.
    pub fn for_batch(sampler: Sampler, plan: &super::Plan, b: u64) -> Self {
        match sampler {
            Sampler::Pseudo => Generator::pseudo(super::batch_rng(plan.seed, b)),
            Sampler::Sobol => Generator::sobol(plan.seed, b * plan.batch_size),
        }
    }

    /// The generator of the next path of the current sample: for a pseudo-random one,
    /// one draw of this one seeds it; for a quasi-random one, the same point under the
    /// path's own scrambling ([`seed::sobol_path`]), from dimension 0.
    pub fn for_path(&mut self) -> Generator {
        match &mut self.stream {
            Stream::Pseudo(rng) => {
                let low = u128::from(rng.next_u64());
                let state = (u128::from(rng.next_u64()) << 64) | low;
                Generator::pseudo(Pcg64::new(state, PATH_STREAM))
            }
            Stream::Sobol(s) => {
                let key = seed::sobol_path(s.key, s.paths);
                s.paths += 1;
                Generator {
                    stream: Stream::Sobol(Sobol::at(s.seed, s.index, key)),
                }
            }
        }
    }

    /// Marks the start of the batch's next sample (the engine calls it before each): a
    /// quasi-random stream moves to its next point, dimension 0.
    #[inline]
    pub fn next_sample(&mut self) {
        if let Stream::Sobol(s) = &mut self.stream {
            s.next_sample();
        }
    }
}

impl From<Pcg64> for Generator {
    fn from(rng: Pcg64) -> Self {
        Generator::pseudo(rng)
    }
}

/// Seeds a pseudo-random generator, as `Pcg64`'s seeding does (for tests and for
/// renderers that call an estimator outside the engine).
impl SeedableRng for Generator {
    type Seed = <Pcg64 as SeedableRng>::Seed;

    fn from_seed(seed: Self::Seed) -> Self {
        Generator::pseudo(Pcg64::from_seed(seed))
    }
}

impl TryRng for Generator {
    type Error = Infallible;

    #[inline]
    fn try_next_u32(&mut self) -> Result<u32, Infallible> {
        Ok(match &mut self.stream {
            Stream::Pseudo(rng) => rng.next_u32(),
            Stream::Sobol(s) => s.next_u32(),
        })
    }

    #[inline]
    fn try_next_u64(&mut self) -> Result<u64, Infallible> {
        Ok(match &mut self.stream {
            Stream::Pseudo(rng) => rng.next_u64(),
            Stream::Sobol(s) => s.next_u64(),
        })
    }

    fn try_fill_bytes(&mut self, dst: &mut [u8]) -> Result<(), Infallible> {
        match &mut self.stream {
            Stream::Pseudo(rng) => rng.fill_bytes(dst),
            Stream::Sobol(s) => {
                for chunk in dst.chunks_mut(8) {
                    let bytes = s.next_u64().to_le_bytes();
                    chunk.copy_from_slice(&bytes[..chunk.len()]);
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
#[path = "generator_tests.rs"]
mod tests;
