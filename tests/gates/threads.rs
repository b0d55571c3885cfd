//! Gate 6 of issue 4 §4: a gate's result is bit-identical for any number of threads
//! (the runner draws batch `b` from a stream keyed by `(seed, b)` alone and merges in
//! batch order). The same gates run in rayon pools of 1 and 2 threads; every p-value,
//! mean, variance and count must agree bit for bit.

use super::budget::alpha;
use super::cases::{lobe_furnace_cases, rectangle_light_cases};
use furnace::estimators::{ParticleTracer, PathTracer};
use furnace::gate::{check_estimator, compare_estimators, GateConfig, GateReport};
use furnace::runner::Plan;

/// Everything a gate reports that a thread count could change, as bits.
fn bits(r: &GateReport) -> Vec<u64> {
    let mut out = vec![r.p_value.to_bits()];
    for t in &r.tests {
        out.extend([
            t.p_value.to_bits(),
            t.statistic.to_bits(),
            t.estimate.to_bits(),
        ]);
    }
    for a in &r.estimate.as_ref().unwrap().values {
        out.extend([a.count(), a.mean().to_bits(), a.m2().to_bits()]);
    }
    out
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn gates_are_bit_identical_in_pools_of_one_and_two_threads() {
    let rect = &rectangle_light_cases()[2];
    let lobe = &lobe_furnace_cases()[2];
    // 2 pixels each, 5 batches of 4096 with a short last one.
    let run = |seed| {
        let config = GateConfig::new(Plan::new(seed, 18_000), alpha());
        let a = check_estimator(
            &rect.scene,
            rect.sensor.as_ref(),
            &PathTracer::mis_power(),
            &rect.expected,
            &config,
        )
        .unwrap();
        let b = check_estimator(
            &lobe.scene,
            lobe.sensor.as_ref(),
            &ParticleTracer::connect(),
            &lobe.expected,
            &config,
        )
        .unwrap();
        let c = compare_estimators(
            &lobe.scene,
            lobe.sensor.as_ref(),
            &PathTracer::mis_power(),
            &ParticleTracer::connect(),
            &config,
        )
        .unwrap();
        let mut v = bits(&a);
        v.extend(bits(&b));
        v.push(c.p_value.to_bits());
        v.extend(c.tests.iter().map(|t| t.statistic.to_bits()));
        v
    };
    let one = in_pool(1, || run(77));
    let two = in_pool(2, || run(77));
    assert_eq!(one.len(), two.len());
    assert_eq!(one, two, "results differ between 1 and 2 threads");
    // The comparison sees a change of stream (so it is not comparing constants).
    assert_ne!(one, in_pool(2, || run(78)));
    println!(
        "THREADS | {} values bit-identical in pools of 1 and 2 threads",
        one.len()
    );
}
