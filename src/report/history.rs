//! Benchmark history: what `furnace bench` measured of each job at one commit, one JSON
//! object per line in `reports/history/<suite>.jsonl`, appended and never rewritten.
//!
//! A run of `K` repeats (the suite's seed, then `K − 1` seeds of their own) is pooled per
//! job: the estimate and the per-sample variance `σ²` over all `K·N` samples, the CPU
//! time per sample `t` as the mean of the `K` repeats' with their spread. Efficiency is
//! `1/(σ² t)` (Veach 1997, §2.4.3). Its interval is a delta-method one on the log scale:
//! `Var(ln s²) ≈ (g₂ + 3 − (n−3)/(n−1))/n` from the fourth moment (`g₂` the excess
//! kurtosis; Casella & Berger 2002, ex. 5.8 for `Var s²`), `Var(ln t̄) ≈ s_t²/(K t̄²)`,
//! Student's t with Satterthwaite's degrees of freedom (the variance term's are `≈ ∞`).
//!
//! The file survives a crash or a full disk: a run's lines go out in one `write` to a
//! file opened with `O_APPEND`, then `fsync`; a short write is cut back off. A reader
//! ignores a torn last line, an unreadable line and a run with lines missing, each with
//! a warning, and never loses the lines before them.

use crate::gate::{CaseOutcome, Verdict};
use crate::stats::{student_t_isf, Accumulator};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Level of the intervals a history records.
pub const HISTORY_LEVEL: f64 = 0.95;

/// The largest history file read (256 MiB: ≈ 10⁵ runs of a dozen jobs).
pub const MAX_HISTORY_BYTES: u64 = 256 << 20;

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

impl Machine {
    /// This machine, sampling with `threads` threads.
    pub fn this(threads: usize) -> Self {
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|t| {
                t.lines()
                    .find(|l| l.starts_with("model name"))
                    .and_then(|l| l.split_once(':'))
                    .map(|(_, v)| v.trim().to_owned())
            })
            .unwrap_or_else(|| "unknown".into());
        Self {
            cpu,
            cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
            threads,
            os: format!("{}-{}", std::env::consts::OS, std::env::consts::ARCH),
            rustc: env!("FURNACE_RUSTC_VERSION").into(),
            furnace: env!("CARGO_PKG_VERSION").into(),
        }
    }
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
    /// Mean over the repeats of the CPU seconds per sample.
    pub time_per_sample: f64,
    /// Standard deviation of the repeats' CPU seconds per sample.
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

    /// `Var(ln t̄)` and its degrees of freedom `K − 1` (infinite variance with one repeat).
    pub fn log_time_var(&self) -> (f64, f64) {
        let k = self.times.len();
        if k < 2 || self.time_per_sample <= 0.0 {
            return (f64::INFINITY, 1.0);
        }
        let rel = self.time_spread / self.time_per_sample;
        (rel * rel / k as f64, (k - 1) as f64)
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
        let k = times.len() as f64;
        let t = times.iter().sum::<f64>() / k;
        let spread = if times.len() > 1 {
            (times.iter().map(|x| (x - t).powi(2)).sum::<f64>() / (k - 1.0)).sqrt()
        } else {
            0.0
        };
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
        let c: String = self.header.commit.chars().take(10).collect();
        if self.header.dirty {
            format!("{c}+")
        } else {
            c
        }
    }
}

/// A history file's complete runs, in the order they were appended, and what was skipped.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct History {
    pub runs: Vec<Run>,
    /// Lines or runs ignored, and why.
    pub warnings: Vec<String>,
}

impl History {
    /// Reads `text` (a history file's content); never fails: what cannot be read is
    /// skipped with a warning.
    pub fn parse(text: &str) -> Self {
        let mut out = History::default();
        let mut lines: Vec<&str> = text.split('\n').collect();
        // Text after the last newline is a line whose write did not finish.
        if let Some(last) = lines.pop() {
            if !last.trim().is_empty() {
                out.warnings.push(format!(
                    "line {}: torn (no end of line: a write that did not finish), ignored",
                    lines.len() + 1
                ));
            }
        }
        let mut open: Option<(RunHeader, usize, Vec<JobStats>, usize)> = None;
        let close = |open: &mut Option<(RunHeader, usize, Vec<JobStats>, usize)>,
                     out: &mut History| {
            if let Some((header, jobs, got, line)) = open.take() {
                if got.len() == jobs {
                    out.runs.push(Run { header, jobs: got });
                } else {
                    out.warnings.push(format!(
                        "line {line}: run {} has {} of its {jobs} lines, ignored",
                        header.run,
                        got.len()
                    ));
                }
            }
        };
        for (i, line) in lines.iter().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let record: JobRecord = match serde_json::from_str(line) {
                Ok(r) => r,
                Err(e) => {
                    out.warnings
                        .push(format!("line {}: unreadable ({e}), ignored", i + 1));
                    continue;
                }
            };
            let continues = open.as_ref().is_some_and(|(h, jobs, got, _)| {
                h.run == record.header.run && record.jobs == *jobs && record.job_index == got.len()
            });
            if !continues {
                close(&mut open, &mut out);
                if record.job_index != 0 {
                    out.warnings.push(format!(
                        "line {}: run {} starts at its line {} of {}, ignored",
                        i + 1,
                        record.header.run,
                        record.job_index + 1,
                        record.jobs
                    ));
                    continue;
                }
                open = Some((record.header, record.jobs, Vec::new(), i + 1));
            }
            if let Some((_, _, got, _)) = &mut open {
                got.push(record.job);
            }
        }
        close(&mut open, &mut out);
        out
    }

    /// Reads the history file at `path`.
    pub fn read(path: &Path) -> Result<Self, HistoryError> {
        let io = |source| HistoryError::Io {
            path: path.to_owned(),
            source,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let mut bytes = Vec::new();
        use std::io::Read;
        file.take(MAX_HISTORY_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(io)?;
        if bytes.len() as u64 > MAX_HISTORY_BYTES {
            return Err(HistoryError::TooLarge {
                path: path.to_owned(),
            });
        }
        Ok(Self::parse(&String::from_utf8_lossy(&bytes)))
    }

    /// The last run whose commit starts with `prefix` (at least 4 characters, or the
    /// whole commit).
    pub fn at_commit(&self, prefix: &str) -> Option<&Run> {
        self.runs.iter().rev().find(|r| {
            (prefix.len() >= 4 || prefix == r.header.commit) && r.header.commit.starts_with(prefix)
        })
    }
}

#[derive(Debug, Error)]
pub enum HistoryError {
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: wrote {written} of {of} bytes ({source}); the partial line was cut off again, the earlier lines are intact", path.display())]
    Short {
        path: PathBuf,
        written: usize,
        of: usize,
        source: std::io::Error,
    },
    #[error("{}: larger than {} MiB", path.display(), MAX_HISTORY_BYTES >> 20)]
    TooLarge { path: PathBuf },
    #[error("cannot encode a history line: {0}")]
    Encode(serde_json::Error),
}

/// Appends `run`'s lines to the history file at `path` (made, with its folder, if
/// missing): one `write` with `O_APPEND`, then `fsync`. If the file does not end in a
/// newline (a torn line from an earlier crash), the lines start on a new one, so the
/// fragment stays a line of its own that readers skip. A short write (a full disk, a
/// file-size limit) is cut back off and reported: earlier lines are never touched.
pub fn append(path: &Path, run: &Run) -> Result<(), HistoryError> {
    use std::os::unix::fs::FileExt;
    let io = |source| HistoryError::Io {
        path: path.to_owned(),
        source,
    };
    let mut bytes = run.lines()?;
    let created = !path.exists();
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let mut file = std::fs::OpenOptions::new()
        .read(true)
        .append(true)
        .create(true)
        .open(path)
        .map_err(io)?;
    let before = file.metadata().map_err(io)?.len();
    if before > 0 {
        let mut last = [0u8];
        file.read_exact_at(&mut last, before - 1).map_err(io)?;
        if last[0] != b'\n' {
            bytes.insert(0, b'\n');
        }
    }
    let result = match file.write(&bytes) {
        Ok(n) if n == bytes.len() => Ok(()),
        Ok(n) => Err((n, std::io::Error::from(std::io::ErrorKind::StorageFull))),
        Err(e) => Err((0, e)),
    };
    if let Err((written, source)) = result {
        // Cut off what this write left, unless another writer appended after it.
        if written > 0 && file.metadata().map(|m| m.len()).ok() == Some(before + written as u64) {
            let _ = file.set_len(before);
            let _ = file.sync_all();
        }
        return Err(HistoryError::Short {
            path: path.to_owned(),
            written,
            of: bytes.len(),
            source,
        });
    }
    file.sync_all().map_err(io)?;
    if created {
        // The new file's name is durable only once its folder is synced.
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            if let Ok(d) = std::fs::File::open(dir) {
                let _ = d.sync_all();
            }
        }
    }
    Ok(())
}

/// The current commit of the git repository around the working folder, and whether the
/// work tree has changes; `None` outside a repository (or without git).
pub fn git_commit() -> Option<(String, bool)> {
    let out = std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .stderr(std::process::Stdio::null())
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let commit = String::from_utf8(out.stdout).ok()?.trim().to_owned();
    let dirty = std::process::Command::new("git")
        .args(["status", "--porcelain", "--untracked-files=no"])
        .stderr(std::process::Stdio::null())
        .output()
        .ok()
        .is_some_and(|o| o.status.success() && !o.stdout.is_empty());
    Some((commit, dirty))
}

/// A UTC time as ISO 8601 (`2026-12-15T12:00:00Z`), from seconds since 1970: the civil
/// date by Hinnant's `civil_from_days` ("chrono-Compatible Low-Level Date Algorithms").
pub fn iso_date(unix_seconds: u64) -> String {
    let days = (unix_seconds / 86_400) as i64;
    let secs = unix_seconds % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        secs / 3600,
        secs / 60 % 60,
        secs % 60
    )
}
