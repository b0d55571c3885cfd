//! The statistics shared by every gate of this binary: the false-positive rate, split
//! over the gates; the bias the budgets are planned to catch, and with what power.
//!
//! **False positives.** Every test of a correct estimator in this binary (closed-form
//! gates, comparisons of adjoint twins, the calibration's KS test, the integration
//! test's gate) runs at the per-test level `α = 1 − (1 − α_F)^(1/G)` (Šidák) with the
//! family-wise `α_F = 1e-2` and `G = GATE_BOUND = 220` ≥ the number of such tests
//! (counted by `family::the_family_fits_its_bound`): `α ≈ 4.6e-5` per gate, so a
//! correct library fails this binary with probability at most 1e-2 (Šidák's bound
//! holds for independent tests, and the gates use independent streams). Within a
//! gate, Holm's procedure controls the family of its measurements and bounce terms at
//! that `α`.
//!
//! **Power.** Each gate's budget comes from a pilot of `PILOT` samples on a stream of
//! its own (`gate::plan_for_bias`): the count at which the one-sample test, at level
//! `α/m` for each of `m` values, rejects a relative bias of 1% of the value with the
//! largest relative standard deviation with probability `POWER` = 0.9 (normal
//! approximation). Every gate asserts that its plan reaches that power (no plan is
//! capped below it), and prints the power its own run achieves with the standard
//! deviation it measured.
//!
//! **Why 1%.** The claim is what the planted siblings demonstrate: the smallest planted
//! bias a sibling must be rejected at is 1.0% (the MIS-weight defect in the lobe
//! furnace; the others are 1.5% to factors of two), and a claim below the smallest
//! demonstrated bug rests on the power formula alone. Until December 2026 the claim was
//! 0.5%, which costs `(0.01/0.005)² = 4` times the samples of every planned gate (the
//! binary ran 142 s on a quiet machine; at 1%, with the plan below, about a quarter).
//! Renderers that need a finer claim ask for it with `GateBuilder::bias`.

use furnace::stats::sidak_alpha;

pub const FAMILY_ALPHA: f64 = 1e-2;
pub const GATE_BOUND: usize = 220;
pub const RELATIVE_BIAS: f64 = 0.01;
pub const POWER: f64 = 0.9;
pub const PILOT: u64 = 10_000;
pub const MAX_SAMPLES: u64 = 40_000_000;
/// At least one batch, and for the estimators the pilot finds exact (zero variance)
/// enough equal samples for the verdict to call them exact: `ln(1/α')/ε` with ε = 1e-3
/// (`stats::NormalityRule`) is 9 899 at the per-gate α' = 5e-5, 11 508 at α'/5 (five
/// bounce terms).
pub const MIN_SAMPLES: u64 = 16_384;

/// The per-gate level.
pub fn alpha() -> f64 {
    sidak_alpha(FAMILY_ALPHA, GATE_BOUND).unwrap()
}

/// A fixed seed from a gate's name (FNV-1a), so that every gate has its own stream and
/// renaming nothing changes nothing.
pub fn seed(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The power a run achieved: the probability that the level-`α/m` test of its worst value
/// rejects a 1% bias, with the standard error it measured.
pub fn achieved_power(est: &furnace::estimators::Estimate, expected: &[f64], alpha: f64) -> f64 {
    let m = expected.len() as f64;
    est.values
        .iter()
        .zip(expected)
        .filter(|(_, &e)| e != 0.0)
        .map(|(a, &e)| {
            furnace::stats::power(RELATIVE_BIAS * e.abs(), a.std_error(), alpha / m).unwrap()
        })
        .fold(1.0, f64::min)
}
