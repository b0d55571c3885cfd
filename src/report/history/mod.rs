//! Benchmark history: what `furnace bench` measured of each job at one commit, one JSON
//! object per line in `reports/history/<suite>.jsonl`, appended and never rewritten.
//!
//! A run of `K` repeats (the suite's seed, then `K − 1` seeds of their own) is pooled per
//! job: the estimate and the per-sample variance `σ²` over all `K·N` samples, the CPU
//! time per sample `t` as the median of the `K` repeats' with their robust spread (a
//! repeat slowed by the machine's load does not move it). Efficiency is
//! `1/(σ² t)` (Veach 1997, §2.4.3). Its interval is a delta-method one on the log scale:
//! `Var(ln s²) ≈ (g₂ + 3 − (n−3)/(n−1))/n` from the fourth moment (`g₂` the excess
//! kurtosis; Casella & Berger 2002, ex. 5.8 for `Var s²`), `Var(ln t̃) ≈ (π/2) s_t²/(K t̃²)`,
//! Student's t with Satterthwaite's degrees of freedom (the variance term's are `≈ ∞`).
//!
//! The file survives a crash or a full disk: a run's lines go out in one `write` to a
//! file opened with `O_APPEND`, then `fsync`; a short write is cut back off. A reader
//! ignores a torn last line, an unreadable line and a run with lines missing, each with
//! a warning, and never loses the lines before them.

mod file;
mod provenance;

pub use file::{append, History, HistoryError, MAX_HISTORY_BYTES};
pub use provenance::{git_commit, iso_date};

use crate::gate::{CaseOutcome, Verdict};
use crate::stats::{student_t_isf, Accumulator};
use serde::{Deserialize, Serialize};

/// Level of the intervals a history records.
pub const HISTORY_LEVEL: f64 = 0.95;

/// Where a timing was taken: timings compare only between runs with the same one.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Machine {
    /// The CPU model (`/proc/cpuinfo`'s `model name`).
    pub cpu: String,
    /// Cores the process may use.
    pub cores: usize,
    /// Worker threads the run sampled with.
    pub threads: usize,
    /// Operating system and architecture.
    pub os: String,
    /// The compiler that built furnace.
    pub rustc: String,
    pub furnace: String,
}

/// What every line of one run shares.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunHeader {
    /// Unique per run (its lines carry it, so a run with lines missing is seen).
    pub run: String,
    pub commit: String,
    /// The work tree had changes not in `commit`.
    #[serde(default)]
    pub dirty: bool,
    /// UTC, ISO 8601.
    pub date: String,
    pub machine: Machine,
    pub suite: String,
    /// FNV-1a of the suite file's text.
    pub suite_digest: String,
    pub seed: u64,
    /// Timing repeats `K`.
    pub repeats: u32,
}

impl RunHeader {
    /// The commit, shortened to 10 characters, with `+` when the work tree was dirty.
    pub fn label(&self) -> String {
        let c: String = self.commit.chars().take(10).collect();
        if self.dirty {
            format!("{c}+")
        } else {
            c
        }
    }
}

/// One job's numbers pooled over a run's repeats.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JobStats {
    pub case: String,
    /// The sensor's kind and its place in the case.
    pub sensor: String,
    pub sensor_index: usize,
    /// The estimator's name in the suite.
    pub estimator: String,
    /// The gate's verdict at the suite's seed (what `furnace run` says).
    pub verdict: Verdict,
    /// Samples over all repeats (`K·N`) of measurement 0 (a camera's first pixel).
    pub samples: u64,
    pub estimate: f64,
    pub std_error: f64,
    /// Per-sample variance `σ²` and its interval at [`HISTORY_LEVEL`].
    pub variance: f64,
    pub variance_interval: Option<[f64; 2]>,
    /// `Var(ln s²)` by the delta method (what a comparison combines).
    pub log_variance_var: f64,
    /// Median over the repeats of the CPU seconds per sample.
    pub time_per_sample: f64,
    /// The repeats' spread around it: `1.4826 · MAD` (the standard deviation for normal
    /// timings), or their standard deviation when the MAD is 0.
    pub time_spread: f64,
    /// Each repeat's CPU seconds per sample.
    pub times: Vec<f64>,
    /// `1/(σ² t)` (none when `σ² = 0`: an exact estimator) and its interval.
    pub efficiency: Option<f64>,
    pub efficiency_interval: Option<[f64; 2]>,
}

impl JobStats {
    /// `case · sensor[i] · estimator`: how jobs are matched across runs.
    pub fn key(&self) -> String {
        format!(
            "{} · {}[{}] · {}",
            self.case, self.sensor, self.sensor_index, self.estimator
        )
    }

    /// `Var(ln t̃)` of the median time and its degrees of freedom `K − 1` (infinite
    /// variance with one repeat): the median of `K` normal values has variance
    /// `≈ (π/2) σ²/K` (Kendall & Stuart, *The Advanced Theory of Statistics* I, §10.10).
    pub fn log_time_var(&self) -> (f64, f64) {
        let k = self.times.len();
        if k < 2 || self.time_per_sample <= 0.0 {
            return (f64::INFINITY, 1.0);
        }
        let rel = self.time_spread / self.time_per_sample;
        (
            std::f64::consts::FRAC_PI_2 * rel * rel / k as f64,
            (k - 1) as f64,
        )
    }

    /// Pools one job's outcomes over the repeats (the first at the suite's seed); `None`
    /// when it did not apply or took no samples.
    pub fn pooled(repeats: &[&CaseOutcome]) -> Option<Self> {
        let first = repeats.first()?;
        let mut acc: Option<Accumulator> = None;
        let mut times = Vec::with_capacity(repeats.len());
        for o in repeats {
            let m = o.first_moments?;
            match &mut acc {
                None => acc = Some(m),
                Some(a) => a.merge(&m),
            }
            times.push(o.time_per_sample?);
        }
        let acc = acc?;
        let n = acc.count();
        if n < 2 {
            return None;
        }
        let variance = acc.variance();
        let nf = n as f64;
        let g2 = acc.excess_kurtosis();
        let log_variance_var = if variance > 0.0 && g2.is_finite() {
            ((g2 + 3.0 - (nf - 3.0) / (nf - 1.0)) / nf).max(0.0)
        } else {
            0.0
        };
        let (t, spread) = robust_time(&times);
        let mut out = Self {
            case: first.case.clone(),
            sensor: first.sensor.clone(),
            sensor_index: first.sensor_index,
            estimator: first.estimator.clone(),
            verdict: first.verdict,
            samples: n,
            estimate: acc.mean(),
            std_error: acc.std_error(),
            variance,
            variance_interval: None,
            log_variance_var,
            time_per_sample: t,
            time_spread: spread,
            times,
            efficiency: None,
            efficiency_interval: None,
        };
        if variance > 0.0 {
            let z = student_t_isf((1.0 - HISTORY_LEVEL) / 2.0, f64::INFINITY).ok()?;
            let h = z * log_variance_var.sqrt();
            out.variance_interval = Some([variance * (-h).exp(), variance * h.exp()]);
        }
        if variance > 0.0 && t > 0.0 {
            let e = 1.0 / (variance * t);
            out.efficiency = Some(e);
            out.efficiency_interval = log_interval(
                &[(log_variance_var, f64::INFINITY), out.log_time_var()],
                1.0 - HISTORY_LEVEL,
            )
            .map(|h| [e * (-h).exp(), e * h.exp()]);
        }
        Some(out)
    }
}

/// The time per sample of a run and its spread, robust to a repeat slowed by the
/// machine (a shared machine's load comes and goes: one repeat in five taking 1.3–1.5×
/// the others' time was seen here): the median of the repeats' times and `1.4826 · MAD`
/// (normal-consistent), or their standard deviation where the MAD is 0 (too few
/// distinct times).
fn robust_time(times: &[f64]) -> (f64, f64) {
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let n = v.len();
        if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        }
    };
    if times.is_empty() {
        return (f64::NAN, 0.0);
    }
    let t = median(&mut times.to_vec());
    if times.len() < 2 {
        return (t, 0.0);
    }
    let mad = median(&mut times.iter().map(|x| (x - t).abs()).collect());
    let spread = if mad > 0.0 {
        1.4826 * mad
    } else {
        let k = times.len() as f64;
        let mean = times.iter().sum::<f64>() / k;
        (times.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (k - 1.0)).sqrt()
    };
    (t, spread)
}

/// The half-width on the log scale of a two-sided `1 − alpha` interval of a sum of
/// independent log-scale estimates with variances `vᵢ` and degrees of freedom `νᵢ`:
/// `t_{ν*} √Σvᵢ`, `ν* = (Σvᵢ)²/Σ(vᵢ²/νᵢ)` (Satterthwaite 1946, Biometrics Bulletin 2).
/// `None` when a variance is infinite (a single timing repeat).
pub fn log_interval(parts: &[(f64, f64)], alpha: f64) -> Option<f64> {
    let v: f64 = parts.iter().map(|p| p.0).sum();
    if !v.is_finite() {
        return None;
    }
    let denominator: f64 = parts
        .iter()
        .filter(|p| p.1.is_finite())
        .map(|p| p.0 * p.0 / p.1)
        .sum();
    let dof = if denominator > 0.0 {
        v * v / denominator
    } else {
        f64::INFINITY
    };
    let t = student_t_isf(alpha / 2.0, dof).ok()?;
    Some(t * v.sqrt())
}

/// One history line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JobRecord {
    #[serde(flatten)]
    pub header: RunHeader,
    /// This line's place among the run's `jobs` lines.
    pub job_index: usize,
    pub jobs: usize,
    #[serde(flatten)]
    pub job: JobStats,
}

/// A run read back: its header and its jobs, in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub header: RunHeader,
    pub jobs: Vec<JobStats>,
}

impl Run {
    /// The lines of this run, in order.
    pub fn records(&self) -> Vec<JobRecord> {
        self.jobs
            .iter()
            .enumerate()
            .map(|(i, j)| JobRecord {
                header: self.header.clone(),
                job_index: i,
                jobs: self.jobs.len(),
                job: j.clone(),
            })
            .collect()
    }

    /// The run's lines as the bytes one append writes.
    pub fn lines(&self) -> Result<Vec<u8>, HistoryError> {
        let mut out = Vec::new();
        for r in self.records() {
            serde_json::to_writer(&mut out, &r).map_err(HistoryError::Encode)?;
            out.push(b'\n');
        }
        Ok(out)
    }

    /// The run of `header` from the suite runs of its repeats (the same jobs in the same
    /// order; the first at the suite's seed): one [`JobStats`] per job that took samples.
    pub fn from_repeats(header: RunHeader, repeats: &[crate::suite::SuiteRun]) -> Self {
        let jobs = match repeats.first() {
            None => Vec::new(),
            Some(first) => (0..first.outcomes.len())
                .filter_map(|i| {
                    let o = &first.outcomes[i];
                    let same: Vec<&CaseOutcome> = repeats
                        .iter()
                        .filter_map(|r| r.outcomes.get(i))
                        .filter(|p| {
                            p.case == o.case
                                && p.sensor_index == o.sensor_index
                                && p.estimator == o.estimator
                        })
                        .collect();
                    (same.len() == repeats.len())
                        .then(|| JobStats::pooled(&same))
                        .flatten()
                })
                .collect(),
        };
        Self { header, jobs }
    }

    /// The commit, shortened, with `+` when the work tree was dirty.
    pub fn label(&self) -> String {
        self.header.label()
    }
}
