//! What an estimator draws its uniforms from: [`Generator`], separated from what draws
//! them (the estimators take `&mut Generator` and call `rand`'s `RngExt` on it, as on any
//! generator).
//!
//! A batch has one generator; each path of a sample takes its own
//! ([`Generator::for_path`]), seeded by one draw of the batch's, so a path that uses more
//! or fewer numbers (a skip switched on) leaves every other path bit-identical.

use rand::{Rng, SeedableRng, TryRng};
use rand_pcg::Pcg64;
use std::convert::Infallible;

/// The stream an estimator draws from: a PCG64 stream (Melissa O'Neill, "PCG: A Family
/// of Simple Fast Space-Efficient Statistically Good Algorithms for Random Number
/// Generation", 2014) keyed by [`super::seed`].
#[derive(Clone, Debug)]
pub struct Generator {
    stream: Stream,
}

#[derive(Clone, Debug)]
enum Stream {
    Pseudo(Pcg64),
}

/// The PCG increment of every path's generator (any odd constant: the paths differ by
/// their state, drawn from the batch's stream).
const PATH_STREAM: u128 = 0x0a02_bdbf_7bb3_c0a7_ac28_fa16_a64a_bf96;

impl Generator {
    /// A pseudo-random generator drawing from `rng`.
    pub fn pseudo(rng: Pcg64) -> Self {
        Self {
            stream: Stream::Pseudo(rng),
        }
    }

    /// The generator of the next path of the current sample: one draw of this one seeds
    /// it.
    pub fn for_path(&mut self) -> Generator {
        match &mut self.stream {
            Stream::Pseudo(rng) => {
                let low = u128::from(rng.next_u64());
                let state = (u128::from(rng.next_u64()) << 64) | low;
                Generator::pseudo(Pcg64::new(state, PATH_STREAM))
            }
        }
    }

    /// Marks the start of the batch's next sample (the engine calls it before each).
    pub fn next_sample(&mut self) {}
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
        })
    }

    #[inline]
    fn try_next_u64(&mut self) -> Result<u64, Infallible> {
        Ok(match &mut self.stream {
            Stream::Pseudo(rng) => rng.next_u64(),
        })
    }

    fn try_fill_bytes(&mut self, dst: &mut [u8]) -> Result<(), Infallible> {
        match &mut self.stream {
            Stream::Pseudo(rng) => rng.fill_bytes(dst),
        }
        Ok(())
    }
}
