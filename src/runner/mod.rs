//! Deterministic parallel sampling.
//!
//! A run of `N` samples is cut into batches of a fixed size. Batch `b` draws from its own
//! PCG stream, keyed by `(seed, b)` alone, and batch results are merged in batch order.
//! So a run's result is bit-identical for any number of threads, and a run split into
//! shards (`i` of `n`, on as many machines) merges to exactly the result of one run.

pub mod generator;
pub mod seed;

pub use generator::{Generator, Sampler};

use crate::stats::Accumulator;
use rand_pcg::Pcg64;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::ops::Range;
use thiserror::Error;

/// What a sample writes into: merged batch by batch, in batch order.
pub trait Tally: Clone + Send {
    /// Folds `other` (the later batch) into `self`.
    fn merge(&mut self, other: &Self);
}

impl Tally for Accumulator {
    fn merge(&mut self, other: &Self) {
        Accumulator::merge(self, other);
    }
}

impl<T: Tally> Tally for Vec<T> {
    /// Element-wise; both sides must have the same length (one tally per pixel or bounce).
    fn merge(&mut self, other: &Self) {
        debug_assert_eq!(self.len(), other.len());
        for (a, b) in self.iter_mut().zip(other) {
            a.merge(b);
        }
    }
}

impl<T: Tally, const N: usize> Tally for [T; N] {
    fn merge(&mut self, other: &Self) {
        for (a, b) in self.iter_mut().zip(other) {
            a.merge(b);
        }
    }
}

/// Samples per batch unless a plan says otherwise: large enough that scheduling costs
/// nothing, small enough that two cores stay busy on a few hundred thousand samples.
pub const DEFAULT_BATCH_SIZE: u64 = 4096;

/// How many samples, cut into batches of what size, drawn from which seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Plan {
    pub seed: u64,
    pub samples: u64,
    pub batch_size: u64,
}

/// Shard `index` of `count`: a contiguous range of a plan's batches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl Shard {
    /// The whole run.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };
}

#[derive(Debug, Error, PartialEq, Eq)]
pub enum RunError {
    #[error("batch size must be at least 1, got {0}")]
    EmptyBatch(u64),
    #[error("shard index {index} must be below the shard count {count} (count ≥ 1)")]
    BadShard { index: u64, count: u64 },
    #[error("batch {0} appears twice among the merged batches")]
    DuplicateBatch(u64),
    #[error("batch {0} is missing among the merged batches")]
    MissingBatch(u64),
    #[error("no batches to merge")]
    NothingToMerge,
}

impl Plan {
    pub fn new(seed: u64, samples: u64) -> Self {
        Self {
            seed,
            samples,
            batch_size: DEFAULT_BATCH_SIZE,
        }
    }

    /// `⌈N / batch size⌉` (0 for a batch size of 0, which [`Plan::shard_batches`] refuses).
    pub fn batch_count(&self) -> u64 {
        if self.batch_size == 0 {
            0
        } else {
            self.samples.div_ceil(self.batch_size)
        }
    }

    /// The sample count of batch `b` (the last one may be short).
    pub fn batch_len(&self, b: u64) -> u64 {
        let start = b * self.batch_size;
        self.batch_size.min(self.samples.saturating_sub(start))
    }

    /// The batches of `shard`: `[i B / n, (i + 1) B / n)` for `B` batches.
    pub fn shard_batches(&self, shard: Shard) -> Result<Range<u64>, RunError> {
        if self.batch_size == 0 {
            return Err(RunError::EmptyBatch(0));
        }
        if shard.count == 0 || shard.index >= shard.count {
            return Err(RunError::BadShard {
                index: shard.index,
                count: shard.count,
            });
        }
        let b = self.batch_count() as u128;
        let (i, n) = (shard.index as u128, shard.count as u128);
        Ok((i * b / n) as u64..((i + 1) * b / n) as u64)
    }
}

/// One batch's result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Batch<T> {
    pub index: u64,
    pub samples: u64,
    pub tally: T,
}

pub use seed::batch_rng;

/// Runs the batches `range` of `plan` on the current rayon pool. `init` makes an empty
/// tally; `sample` draws one sample from the batch's generator into the batch's tally
/// (the per-sample path: it should neither allocate nor lock).
pub fn run_batches<T, I, F>(plan: &Plan, range: Range<u64>, init: I, sample: F) -> Vec<Batch<T>>
where
    T: Tally,
    I: Fn() -> T + Sync,
    F: Fn(&mut Pcg64, &mut T) + Sync,
{
    range
        .into_par_iter()
        .map(|b| {
            let mut rng = batch_rng(plan.seed, b);
            let mut tally = init();
            let samples = plan.batch_len(b);
            for _ in 0..samples {
                sample(&mut rng, &mut tally);
            }
            Batch {
                index: b,
                samples,
                tally,
            }
        })
        .collect()
}

/// Runs one shard of `plan`.
pub fn run_shard<T, I, F>(
    plan: &Plan,
    shard: Shard,
    init: I,
    sample: F,
) -> Result<Vec<Batch<T>>, RunError>
where
    T: Tally,
    I: Fn() -> T + Sync,
    F: Fn(&mut Pcg64, &mut T) + Sync,
{
    let range = plan.shard_batches(shard)?;
    Ok(run_batches(plan, range, init, sample))
}

/// Merges batches in batch order, whatever order they arrive in (from shards, from
/// threads). Fails if a batch appears twice or one between the first and last is missing.
pub fn merge_batches<T: Tally>(mut batches: Vec<Batch<T>>) -> Result<T, RunError> {
    batches.sort_by_key(|b| b.index);
    let mut iter = batches.into_iter();
    let first = iter.next().ok_or(RunError::NothingToMerge)?;
    let (mut last, mut total) = (first.index, first.tally);
    for b in iter {
        if b.index == last {
            return Err(RunError::DuplicateBatch(b.index));
        }
        if b.index != last + 1 {
            return Err(RunError::MissingBatch(last + 1));
        }
        total.merge(&b.tally);
        last = b.index;
    }
    Ok(total)
}

/// Work items computed at once by [`in_order`] unless its caller says fewer: enough to
/// keep every core busy, few enough that memory stays bounded by this many results
/// whatever the sample count.
pub const BATCHES_IN_FLIGHT: usize = 64;

/// Computes `work(item)` for every item on the current rayon pool, `group` items at a
/// time, and hands each result to `fold` in the items' order, so the fold sees the same
/// sequence whatever the thread count, in memory bounded by `group` results (the items
/// are drawn from the iterator one group at a time, never collected whole). Stops before
/// the next group (returning `false`) once `stop()` says so; the groups already folded
/// stay folded.
pub fn in_order<K, V, W, F>(
    items: impl Iterator<Item = K>,
    group: usize,
    work: W,
    mut fold: F,
    stop: &dyn Fn() -> bool,
) -> bool
where
    K: Sync,
    V: Send,
    W: Fn(&K) -> V + Sync,
    F: FnMut(&K, V),
{
    let mut items = items.peekable();
    let group = group.max(1);
    while items.peek().is_some() {
        if stop() {
            return false;
        }
        let keys: Vec<K> = items.by_ref().take(group).collect();
        let results: Vec<V> = keys.par_iter().map(&work).collect();
        for (k, v) in keys.iter().zip(results) {
            fold(k, v);
        }
    }
    true
}

/// Runs all of `plan` and merges it: the result is the same for any thread count.
///
/// Batches run in groups of [`BATCHES_IN_FLIGHT`] ([`in_order`]), each folded into the
/// running total in batch order as soon as the group is done: the same sequence of
/// merges as [`merge_batches`] over all batches, so the same bits, in bounded memory.
pub fn run<T, I, F>(plan: &Plan, init: I, sample: F) -> Result<T, RunError>
where
    T: Tally,
    I: Fn() -> T + Sync,
    F: Fn(&mut Pcg64, &mut T) + Sync,
{
    if plan.samples == 0 {
        return Ok(init());
    }
    let all = plan.shard_batches(Shard::WHOLE)?;
    let mut total: Option<T> = None;
    let one = |&b: &u64| {
        let mut rng = batch_rng(plan.seed, b);
        let mut tally = init();
        for _ in 0..plan.batch_len(b) {
            sample(&mut rng, &mut tally);
        }
        tally
    };
    in_order(
        all,
        BATCHES_IN_FLIGHT,
        one,
        |_, t| match &mut total {
            None => total = Some(t),
            Some(total) => total.merge(&t),
        },
        &|| false,
    );
    total.ok_or(RunError::NothingToMerge)
}
