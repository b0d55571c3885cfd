//! A run's result is bit-identical for any number of threads, and the shards of a run
//! merge to exactly the result of one run.

use furnace::runner::{batch_rng, merge_batches, run, run_shard, Plan, RunError, Shard};
use furnace::stats::Accumulator;
use rand::RngExt;
use rand_pcg::Pcg64;

/// A sample with a heavy-ish tail, so that rounding differences would show in M2.
fn sample(rng: &mut Pcg64, acc: &mut Accumulator) {
    let u: f64 = rng.random();
    acc.push(1.0 / (u + 1e-3).sqrt());
}

fn plan() -> Plan {
    Plan {
        seed: 42,
        samples: 100_003,
        batch_size: 1000,
    }
}

fn bits(a: &Accumulator) -> [u64; 5] {
    [
        a.count(),
        a.mean().to_bits(),
        a.variance().to_bits(),
        a.min().to_bits(),
        a.max().to_bits(),
    ]
}

fn run_on(threads: usize) -> Accumulator {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| run(&plan(), Accumulator::new, sample).unwrap())
}

#[test]
fn bit_identical_for_any_thread_count() {
    let one = run_on(1);
    assert_eq!(one.count(), 100_003);
    for threads in [2, 3, 8] {
        assert_eq!(bits(&one), bits(&run_on(threads)), "{threads} threads");
    }
}

#[test]
fn shards_merge_to_the_unsharded_result() {
    let whole = run_on(2);
    for count in [2, 3, 7, 101, 150] {
        let mut batches = Vec::new();
        // Shards in reverse order, as they might come back from a cluster.
        for index in (0..count).rev() {
            batches.extend(
                run_shard(&plan(), Shard { index, count }, Accumulator::new, sample).unwrap(),
            );
        }
        let merged = merge_batches(batches).unwrap();
        assert_eq!(bits(&whole), bits(&merged), "{count} shards");
    }
}

#[test]
fn a_missing_or_repeated_shard_is_refused() {
    let shard =
        |index| run_shard(&plan(), Shard { index, count: 3 }, Accumulator::new, sample).unwrap();
    let mut gap = shard(0);
    gap.extend(shard(2));
    assert!(matches!(merge_batches(gap), Err(RunError::MissingBatch(_))));
    let mut twice = shard(1);
    twice.extend(shard(1));
    assert!(matches!(
        merge_batches(twice),
        Err(RunError::DuplicateBatch(_))
    ));
    assert!(matches!(
        run_shard(
            &plan(),
            Shard { index: 3, count: 3 },
            Accumulator::new,
            sample
        ),
        Err(RunError::BadShard { .. })
    ));
}

#[test]
fn a_different_seed_gives_a_different_run() {
    let a = run(&plan(), Accumulator::new, sample).unwrap();
    let b = run(&Plan { seed: 43, ..plan() }, Accumulator::new, sample).unwrap();
    assert_ne!(a.mean().to_bits(), b.mean().to_bits());
}

#[test]
fn batch_streams_differ() {
    let first: Vec<u64> = (0..64).map(|b| batch_rng(7, b).random()).collect();
    let mut sorted = first.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(
        sorted.len(),
        first.len(),
        "two batches began with the same draw"
    );
}

#[test]
fn a_zero_batch_size_is_an_error_not_a_panic() {
    let plan = Plan {
        batch_size: 0,
        ..plan()
    };
    assert_eq!(plan.batch_count(), 0);
    assert!(matches!(
        run(&plan, Accumulator::new, sample),
        Err(RunError::EmptyBatch(_))
    ));
}
