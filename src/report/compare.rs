//! Comparing two benchmark runs job by job: did an estimator get slower to a given error,
//! and did an estimate move.
//!
//! - **Efficiency.** The ratio `E_new/E_base` of `E = 1/(σ² t)`, with a two-sided interval
//!   on the log scale: `ln r = ln s²_b − ln s²_n + ln t̄_b − ln t̄_n`, each variance term
//!   by the delta method on the fourth moment, each time term from its run's `K` timing
//!   repeats plus `drift²` (a whole run's times off by a change of load, which its
//!   repeats cannot see), Student's t with Satterthwaite's degrees of freedom
//!   ([`super::history::log_interval`]); when both runs drew the same samples (one
//!   seed, the same estimate and variance to the last bit) the variance ratio is exactly
//!   1 and only the time terms remain. The level is `1 − α/m` over the `m` jobs
//!   (Bonferroni). A job is *slower* when the whole interval lies below `1/threshold`,
//!   *faster* when it lies above `threshold`.
//! - **Estimates.** Welch's t test of equal means (Welch 1947), Holm-corrected over the
//!   jobs at family-wise `α`: a rejection is an *estimate change*, a behaviour change
//!   even where every gate passes. Runs of the same seed give bit-identical estimates
//!   when nothing changed (`t = 0`).

use super::history::{log_interval, JobStats, Run, RunHeader};
use crate::stats::{holm_bonferroni, two_sided_t_p_value, welch_satterthwaite_dof};
use serde::Serialize;
use std::fmt;
use thiserror::Error;

/// How two runs are compared.
#[derive(Clone, Debug, PartialEq)]
pub struct CompareOptions {
    /// A job is slower when its efficiency fell by more than this factor, with
    /// significance (and faster when it rose by more).
    pub slower: f64,
    /// Family-wise false-alarm rate over the jobs, for each of the two tests.
    pub alpha: f64,
    /// The relative standard deviation by which a whole run's times may be off on a
    /// shared machine (a change of load between two runs, which the repeats of one run
    /// cannot see): added to each run's `Var(ln t̃)` as `drift²`.
    pub drift: f64,
    /// Compare runs timed on different machines (with a warning).
    pub across_machines: bool,
    /// `(base estimator, new estimator)`: jobs of the first in the base run are compared
    /// with the same case and sensor's jobs of the second in the new run.
    pub pairs: Vec<(String, String)>,
}

impl Default for CompareOptions {
    fn default() -> Self {
        Self {
            slower: DEFAULT_SLOWER,
            alpha: DEFAULT_ALPHA,
            drift: DEFAULT_DRIFT,
            across_machines: false,
            pairs: Vec::new(),
        }
    }
}

/// The default threshold: 10 % less efficient.
pub const DEFAULT_SLOWER: f64 = 1.1;
/// The default family-wise α of each test.
pub const DEFAULT_ALPHA: f64 = 0.01;
/// The default drift: 5 %, above the 1.6–4.7 % measured between back-to-back runs of one
/// build on two shared cores (`tests/bench_tracking.rs` and the README say how).
pub const DEFAULT_DRIFT: f64 = 0.05;

/// What changed in a job.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Change {
    Faster,
    Slower,
    Unchanged,
    EstimateChanged,
}

impl fmt::Display for Change {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Change::Faster => "faster",
            Change::Slower => "slower",
            Change::Unchanged => "unchanged",
            Change::EstimateChanged => "estimate changed",
        })
    }
}

/// One job compared.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JobComparison {
    /// The base job's key (`case · sensor[i] · estimator`).
    pub job: String,
    /// The new run's estimator, when paired with another one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub paired_with: Option<String>,
    pub base_efficiency: Option<f64>,
    pub new_efficiency: Option<f64>,
    /// Both runs drew the same samples (same seed, estimate and variance to the last
    /// bit): the variance ratio is exactly 1, and the interval is the time's alone.
    pub same_samples: bool,
    /// `E_new / E_base` and its interval at level `level`.
    pub ratio: Option<f64>,
    pub interval: Option<[f64; 2]>,
    pub level: f64,
    pub base_estimate: f64,
    pub new_estimate: f64,
    /// Welch's t, its degrees of freedom, and its p-value raw and Holm-adjusted.
    pub t: f64,
    pub dof: f64,
    pub p_value: f64,
    pub p_adjusted: f64,
    pub change: Change,
}

/// Two runs compared.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    pub base: RunHeader,
    pub new: RunHeader,
    pub slower: f64,
    pub alpha: f64,
    pub jobs: Vec<JobComparison>,
    /// Jobs in one run only.
    pub only_base: Vec<String>,
    pub only_new: Vec<String>,
    pub warnings: Vec<String>,
}

#[derive(Debug, Error, PartialEq)]
pub enum CompareError {
    #[error("--slower {0} is outside (1, ∞)")]
    Threshold(f64),
    #[error("--alpha {0} is outside (0, 1)")]
    Alpha(f64),
    #[error("--drift {0} is outside [0, 1)")]
    Drift(f64),
    #[error("the runs were timed on different machines ({0}); timings compare only on one (--across-machines compares them anyway)")]
    Machines(String),
    #[error("the runs have no job in common")]
    Disjoint,
}

/// The method statement `compare.md` gives.
pub const METHOD: &str = "Efficiency is `1/(σ² t)`: σ² the per-sample variance of the pooled samples of all repeats, t the CPU seconds per sample (the sampling threads', `CLOCK_THREAD_CPUTIME_ID`), the median over the K timing repeats (a repeat slowed by the machine's load does not move it). The ratio's interval is a delta method on the log scale: `Var(ln s²) ≈ (g₂ + 3 − (n−3)/(n−1))/n` from the samples' fourth moment (g₂ the excess kurtosis), `Var(ln t̃) ≈ (π/2) s_t²/(K t̃²)` from the repeats (s_t = 1.4826 MAD) plus `drift²` for a change of the machine's load between runs (which the repeats cannot see; `--drift`, 5 % by default), summed over both runs (when both drew the same samples, from one seed, to the last bit, the variance ratio is exactly 1 and only the time terms remain), with Student's t at Satterthwaite's degrees of freedom, at level `1 − α/m` over the m jobs (Bonferroni). A job is slower when the whole interval is below 1/threshold, faster when it is above the threshold. The estimates are compared by Welch's t test, Holm-corrected over the jobs at family-wise α; a rejection is an estimate change, whatever the efficiency.";

/// Compares `new` with `base` job by job.
pub fn compare(
    base: &Run,
    new: &Run,
    options: &CompareOptions,
) -> Result<Comparison, CompareError> {
    if !(options.slower > 1.0 && options.slower.is_finite()) {
        return Err(CompareError::Threshold(options.slower));
    }
    if !(options.alpha > 0.0 && options.alpha < 1.0) {
        return Err(CompareError::Alpha(options.alpha));
    }
    if !(options.drift >= 0.0 && options.drift < 1.0) {
        return Err(CompareError::Drift(options.drift));
    }
    let mut warnings = Vec::new();
    if base.header.machine != new.header.machine {
        let what = machine_difference(&base.header, &new.header);
        if !options.across_machines {
            return Err(CompareError::Machines(what));
        }
        warnings.push(format!(
            "timed on different machines ({what}): the efficiency ratios mix the code's change with the machines'"
        ));
    }
    if base.header.suite_digest != new.header.suite_digest {
        warnings.push(format!(
            "the suite files differ (digest {} against {}): jobs are matched by case, sensor and estimator",
            base.header.suite_digest, new.header.suite_digest
        ));
    }
    let new_key = |j: &JobStats| -> String {
        let base_name = options
            .pairs
            .iter()
            .find(|(_, n)| *n == j.estimator)
            .map_or(j.estimator.as_str(), |(b, _)| b.as_str());
        JobStats {
            estimator: base_name.to_owned(),
            ..j.clone()
        }
        .key()
    };
    let mut matched: Vec<(&JobStats, &JobStats)> = Vec::new();
    let mut only_base = Vec::new();
    for b in &base.jobs {
        match new.jobs.iter().find(|n| new_key(n) == b.key()) {
            Some(n) => matched.push((b, n)),
            None => only_base.push(b.key()),
        }
    }
    let only_new: Vec<String> = new
        .jobs
        .iter()
        .filter(|n| !base.jobs.iter().any(|b| b.key() == new_key(n)))
        .map(|n| n.key())
        .collect();
    if matched.is_empty() {
        return Err(CompareError::Disjoint);
    }
    let m = matched.len();
    let welch: Vec<(f64, f64, f64)> = matched.iter().map(|(b, n)| welch(b, n)).collect();
    let p: Vec<f64> = welch.iter().map(|w| w.2).collect();
    let holm =
        holm_bonferroni(&p, options.alpha).map_err(|_| CompareError::Alpha(options.alpha))?;
    let per_job = options.alpha / m as f64;
    let jobs = matched
        .iter()
        .zip(&welch)
        .enumerate()
        .map(|(i, ((b, n), &(t, dof, p_value)))| {
            // Same seeds, and the same samples to the last bit: the same variance.
            let same_samples = base.header.seed == new.header.seed
                && b.samples == n.samples
                && b.estimate.to_bits() == n.estimate.to_bits()
                && b.variance.to_bits() == n.variance.to_bits();
            let (ratio, interval) = ratio(b, n, same_samples, options.drift, per_job);
            let change = if holm.rejected[i] {
                Change::EstimateChanged
            } else {
                match interval {
                    Some([_, hi]) if hi < 1.0 / options.slower => Change::Slower,
                    Some([lo, _]) if lo > options.slower => Change::Faster,
                    _ => Change::Unchanged,
                }
            };
            JobComparison {
                job: b.key(),
                same_samples,
                paired_with: (n.estimator != b.estimator).then(|| n.estimator.clone()),
                base_efficiency: b.efficiency,
                new_efficiency: n.efficiency,
                ratio,
                interval,
                level: 1.0 - per_job,
                base_estimate: b.estimate,
                new_estimate: n.estimate,
                t,
                dof,
                p_value,
                p_adjusted: holm.adjusted[i],
                change,
            }
        })
        .collect();
    Ok(Comparison {
        base: base.header.clone(),
        new: new.header.clone(),
        slower: options.slower,
        alpha: options.alpha,
        jobs,
        only_base,
        only_new,
        warnings,
    })
}

/// Which fields of two machine fingerprints differ.
fn machine_difference(a: &RunHeader, b: &RunHeader) -> String {
    let (a, b) = (&a.machine, &b.machine);
    let mut out = Vec::new();
    let mut field = |name: &str, x: String, y: String| {
        if x != y {
            out.push(format!("{name} {x:?} / {y:?}"));
        }
    };
    field("cpu", a.cpu.clone(), b.cpu.clone());
    field("cores", a.cores.to_string(), b.cores.to_string());
    field("threads", a.threads.to_string(), b.threads.to_string());
    field("os", a.os.clone(), b.os.clone());
    field("rustc", a.rustc.clone(), b.rustc.clone());
    field("furnace", a.furnace.clone(), b.furnace.clone());
    out.join(", ")
}

/// Welch's t, its degrees of freedom and its two-sided p-value for equal means. Both
/// standard errors 0: equal estimates give p = 1, different ones p = 0.
fn welch(b: &JobStats, n: &JobStats) -> (f64, f64, f64) {
    let (vb, vn) = (b.std_error * b.std_error, n.std_error * n.std_error);
    let d = n.estimate - b.estimate;
    if vb + vn == 0.0 || !(vb + vn).is_finite() {
        let p = if d == 0.0 { 1.0 } else { 0.0 };
        return (if d == 0.0 { 0.0 } else { f64::INFINITY }, f64::INFINITY, p);
    }
    let t = d / (vb + vn).sqrt();
    let dof = welch_satterthwaite_dof(vb, b.samples as f64, vn, n.samples as f64);
    let p = two_sided_t_p_value(t, dof).unwrap_or(if t == 0.0 { 1.0 } else { 0.0 });
    (t, dof, p)
}

/// `E_new/E_base` and its two-sided `1 − alpha` interval (see the module).
/// With `same_samples` (both runs drew the same samples: the variance ratio is exactly
/// 1), only the time terms remain.
fn ratio(
    b: &JobStats,
    n: &JobStats,
    same_samples: bool,
    drift: f64,
    alpha: f64,
) -> (Option<f64>, Option<[f64; 2]>) {
    let (Some(eb), Some(en)) = (b.efficiency, n.efficiency) else {
        return (None, None);
    };
    let r = en / eb;
    let drift = (drift * drift, f64::INFINITY);
    let mut parts = vec![b.log_time_var(), n.log_time_var(), drift, drift];
    if !same_samples {
        parts.push((b.log_variance_var, f64::INFINITY));
        parts.push((n.log_variance_var, f64::INFINITY));
    }
    let h = log_interval(&parts, alpha);
    (Some(r), h.map(|h| [r * (-h).exp(), r * h.exp()]))
}

impl Comparison {
    /// A job got slower with significance, or an estimate changed: the exit status is 1.
    pub fn regressed(&self) -> bool {
        self.jobs
            .iter()
            .any(|j| matches!(j.change, Change::Slower | Change::EstimateChanged))
    }

    /// How many jobs ended in `change`.
    pub fn count(&self, change: Change) -> usize {
        self.jobs.iter().filter(|j| j.change == change).count()
    }
}
