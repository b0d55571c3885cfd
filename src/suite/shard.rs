//! Shards: what one shard of a run writes (its per-batch accumulators of every job, with
//! the suite's text and the seed), and the merge that replays the unsharded run's rounds
//! over them, so that the merged report has the unsharded report's numbers to the last bit.

use super::error::SuiteError;
use super::resolve::ResolvedSuite;
use super::run::{jobs, Observer, RunOptions, SuiteRun, SuiteRunError};
use crate::estimators::{Applicability, BatchRecord};
use crate::runner::{RunError, Shard};
use crate::study::{tune_job, Job, Recorded, StudyError, Tuning};
use crate::study::{Live, Source};
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::atomic::Ordering;
use std::time::Instant;
use thiserror::Error;

/// The format tag of a shard file (2: with digests).
pub const SHARD_FORMAT: &str = "furnace-shard-3";

/// The largest shard file read (2 GiB: `furnace run --shard` refuses a shard whose
/// records and JSON would take more).
pub const MAX_SHARD_BYTES: u64 = 2 << 30;

/// FNV-1a (64 bits) of `bytes`, as 16 hex digits: a digest that detects an edited or
/// corrupted file (not a signature: whoever edits the file can recompute it).
pub fn fnv1a_hex(bytes: &[u8]) -> String {
    let h = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    });
    format!("{h:016x}")
}

/// One shard's output (`shard.json`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ShardFile {
    pub format: String,
    pub furnace_version: String,
    pub suite_file: String,
    pub suite_text: String,
    /// [`fnv1a_hex`] of `suite_text`.
    #[serde(default)]
    pub suite_digest: String,
    pub seed: u64,
    pub shard: Shard,
    /// Interrupted: it cannot be merged.
    pub partial: bool,
    pub seconds: f64,
    pub jobs: Vec<ShardJob>,
    /// [`fnv1a_hex`] of the file's JSON with this field empty ([`ShardFile::seal`]).
    #[serde(default)]
    pub digest: String,
}

/// One job's batches in this shard, per replica, in batch order.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ShardJob {
    pub case: usize,
    pub sensor: usize,
    pub estimator: usize,
    pub name: String,
    pub seconds: f64,
    pub replicas: Vec<Vec<BatchRecord>>,
    /// What the job's tuning pilot chose, if the estimator has free choices (every shard
    /// runs the same pilot, from the job's seed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tuning: Option<Tuning>,
}

impl ShardFile {
    pub fn new(suite: &ResolvedSuite, seed: u64, shard: Shard) -> Self {
        Self {
            format: SHARD_FORMAT.into(),
            furnace_version: env!("CARGO_PKG_VERSION").into(),
            suite_file: suite.file.display().to_string(),
            suite_text: suite.text.clone(),
            suite_digest: fnv1a_hex(suite.text.as_bytes()),
            seed,
            shard,
            partial: false,
            seconds: 0.0,
            jobs: Vec::new(),
            digest: String::new(),
        }
    }

    /// The digest of the file's content (its JSON with `digest` empty).
    pub fn content_digest(&self) -> String {
        let mut c = self.clone();
        c.digest.clear();
        fnv1a_hex(&serde_json::to_vec(&c).unwrap_or_default())
    }

    /// Sets the digests, just before the file is written.
    pub fn seal(&mut self) {
        self.suite_digest = fnv1a_hex(self.suite_text.as_bytes());
        self.digest = self.content_digest();
    }

    /// Reads a shard file: at most [`MAX_SHARD_BYTES`], its format checked, and its
    /// digests (of the content and of the suite text) verified, every error naming `path`.
    pub fn read(path: &Path) -> Result<Self, MergeError> {
        let name = path.display().to_string();
        let text = super::locate::read_limited(path, MAX_SHARD_BYTES)
            .map_err(|e| MergeError::Read(name.clone(), e))?;
        let file: ShardFile = serde_json::from_str(&text).map_err(|e| {
            // Name the format first when that is what is wrong.
            match serde_json::from_str::<FormatOnly>(&text) {
                Ok(f) if f.format != SHARD_FORMAT => MergeError::Format(name.clone(), f.format),
                _ => MergeError::NotShard(name.clone(), e.to_string()),
            }
        })?;
        if file.format != SHARD_FORMAT {
            return Err(MergeError::Format(name, file.format));
        }
        if file.digest.is_empty() || file.digest != file.content_digest() {
            return Err(MergeError::Digest(name, "its content"));
        }
        if file.suite_digest != fnv1a_hex(file.suite_text.as_bytes()) {
            return Err(MergeError::Digest(name, "its suite text"));
        }
        Ok(file)
    }
}

/// Just the format tag of a shard file.
#[derive(Deserialize)]
struct FormatOnly {
    format: String,
}

#[derive(Debug, Error)]
pub enum MergeError {
    #[error("nothing to merge: give the shard outputs")]
    NoShards,
    #[error("{0}: cannot read: {1}")]
    Read(String, std::io::Error),
    #[error("{0}: not a furnace shard file: {1}")]
    NotShard(String, String),
    #[error("{0}: not a furnace shard file of this version (format {1:?}; this furnace reads {SHARD_FORMAT:?}: run the shard again)")]
    Format(String, String),
    #[error(
        "{0}: {1} does not match its digest: the file was edited or damaged; run the shard again"
    )]
    Digest(String, &'static str),
    #[error("{0}: {1}")]
    Invalid(String, String),
    #[error("shard {index} of {count}: the index must be below the count")]
    ShardOutOfRange { index: u64, count: u64 },
    #[error("shard {index} of {count} was interrupted and is partial; run it again")]
    Partial { index: u64, count: u64 },
    #[error("the shards do not belong to one run: {0}")]
    Mismatch(String),
    #[error("shard {index} of {count} is missing")]
    MissingShard { index: u64, count: u64 },
    #[error("shard {index} of {count} appears twice")]
    DuplicateShard { index: u64, count: u64 },
    #[error("the suite the shards carry is no longer valid: {0}")]
    Suite(#[from] SuiteError),
    #[error("job {job}, replica {replica}: {source}")]
    Batches {
        job: String,
        replica: usize,
        source: RunError,
    },
    #[error("job {job}: {source}")]
    Study { job: String, source: StudyError },
}

fn check_shards(shards: &[(String, ShardFile)]) -> Result<(), MergeError> {
    let (_, first) = shards.first().ok_or(MergeError::NoShards)?;
    let count = first.shard.count;
    let mut seen = std::collections::BTreeSet::new();
    for (name, s) in shards {
        if s.format != SHARD_FORMAT {
            return Err(MergeError::Format(name.clone(), s.format.clone()));
        }
        if s.shard.count == 0 || s.shard.index >= s.shard.count {
            return Err(MergeError::ShardOutOfRange {
                index: s.shard.index,
                count: s.shard.count,
            });
        }
        if s.partial {
            return Err(MergeError::Partial {
                index: s.shard.index,
                count: s.shard.count,
            });
        }
        if !(s.seconds.is_finite() && s.seconds >= 0.0) {
            return Err(MergeError::Invalid(
                name.clone(),
                format!("`seconds` is {}, not a duration", s.seconds),
            ));
        }
        let differs = [
            (
                s.furnace_version != first.furnace_version,
                "furnace versions differ",
            ),
            (s.suite_text != first.suite_text, "suite files differ"),
            (s.seed != first.seed, "seeds differ"),
            (s.shard.count != count, "shard counts differ"),
        ];
        if let Some((_, what)) = differs.iter().find(|(d, _)| *d) {
            return Err(MergeError::Mismatch((*what).into()));
        }
        if !seen.insert(s.shard.index) {
            return Err(MergeError::DuplicateShard {
                index: s.shard.index,
                count,
            });
        }
    }
    if seen.len() as u64 != count {
        // The first index not seen (the set is sorted, and holds fewer than `count`).
        let missing = seen
            .iter()
            .enumerate()
            .find(|&(i, &x)| i as u64 != x)
            .map_or(seen.len() as u64, |(i, _)| i as u64);
        return Err(MergeError::MissingShard {
            index: missing,
            count,
        });
    }
    Ok(())
}

/// Checks one job's part in one shard against the plan: the replicas, and every batch's
/// index (in this shard's range), sample count (the plan's) and tally length.
fn check_part(
    name: &str,
    job: &str,
    part: &ShardJob,
    plan: &crate::study::JobPlan,
    shard: Shard,
    values: usize,
) -> Result<(), MergeError> {
    let bad = |m: String| MergeError::Invalid(name.to_owned(), format!("job {job}: {m}"));
    if part.replicas.len() != plan.replicas as usize {
        return Err(bad(format!(
            "{} replicas where the plan has {}",
            part.replicas.len(),
            plan.replicas
        )));
    }
    if !(part.seconds.is_finite() && part.seconds >= 0.0) {
        return Err(bad(format!("`seconds` is {}", part.seconds)));
    }
    for (r, batches) in part.replicas.iter().enumerate() {
        let rp = plan.replica(r as u32);
        let range = rp.shard_batches(shard).map_err(|e| bad(e.to_string()))?;
        for b in batches {
            if !range.contains(&b.index) {
                return Err(bad(format!(
                    "replica {r}: batch {} is not one of shard {} of {}'s batches {}..{}",
                    b.index, shard.index, shard.count, range.start, range.end
                )));
            }
            let samples = rp.batch_len(b.index);
            if b.samples != samples {
                return Err(bad(format!(
                    "replica {r}: batch {} has {} samples where the plan has {samples}",
                    b.index, b.samples
                )));
            }
            if b.tally.values.len() != values {
                return Err(bad(format!(
                    "replica {r}: batch {} has {} tallies where the job has {values} values",
                    b.index,
                    b.tally.values.len()
                )));
            }
            for acc in &b.tally.values {
                if acc.total() != b.samples || acc.m2() < 0.0 {
                    return Err(bad(format!(
                        "replica {r}: batch {} has a tally of {} samples (m2 {}) in a batch of {}",
                        b.index,
                        acc.total(),
                        acc.m2(),
                        b.samples
                    )));
                }
            }
            if !(b.tally.seconds.is_finite() && b.tally.seconds >= 0.0) {
                return Err(bad(format!(
                    "replica {r}: batch {} has `seconds` {}",
                    b.index, b.tally.seconds
                )));
            }
        }
    }
    Ok(())
}

/// Merges the outputs of every shard of one run into what the unsharded run gives.
/// `family` overrides the suite's run-level correction.
pub fn merge_shards(
    shards: Vec<ShardFile>,
    family: Option<crate::gate::RunFamily>,
) -> Result<(ResolvedSuite, SuiteRun), MergeError> {
    let named = shards
        .into_iter()
        .map(|s| (format!("shard {} of {}", s.shard.index, s.shard.count), s))
        .collect();
    merge_named_shards(named, family)
}

/// As [`merge_shards`], with each shard named (by its path) in errors.
pub fn merge_named_shards(
    shards: Vec<(String, ShardFile)>,
    family: Option<crate::gate::RunFamily>,
) -> Result<(ResolvedSuite, SuiteRun), MergeError> {
    check_shards(&shards)?;
    let first = &shards[0].1;
    let suite = ResolvedSuite::from_text(first.suite_text.clone(), Path::new(&first.suite_file))?;
    let seed = first.seed;
    let mut run = SuiteRun::new(seed, first.shard.count);
    run.seconds = shards.iter().map(|(_, s)| s.seconds).sum();
    let all = jobs(&suite, seed);
    // Every job a shard carries is one of the suite's, once.
    for (name, f) in &shards {
        let mut keys = std::collections::BTreeSet::new();
        for j in &f.jobs {
            let key = (j.case, j.sensor, j.estimator);
            let known = all.iter().any(|sj| {
                (sj.key.case, sj.key.sensor, sj.key.estimator) == key && sj.applicability.applies()
            });
            if !known {
                return Err(MergeError::Invalid(
                    name.clone(),
                    format!("job {key:?} (case, sensor, estimator) is not an applicable job of the suite"),
                ));
            }
            if !keys.insert(key) {
                return Err(MergeError::Invalid(
                    name.clone(),
                    format!("job {key:?} (case, sensor, estimator) appears twice"),
                ));
            }
        }
    }
    for sj in all {
        if let Applicability::NotApplicable { reason } = &sj.applicability {
            run.outcomes.push(sj.not_applicable(reason.clone()));
            continue;
        }
        let study_error = |source| MergeError::Study {
            job: sj.name.clone(),
            source,
        };
        // The merge tunes the job as its shards did (the plan of a bias budget is the
        // tuned estimator's), and every shard must have made the same choice.
        let tuned = tune_job(&sj.job());
        let job = tuned.job(sj.job());
        let plan = job.plan().map_err(study_error)?;
        let values = job.expected.len();
        let mut parts: Vec<(&String, &ShardJob)> = Vec::new();
        for (name, f) in &shards {
            for j in f.jobs.iter().filter(|j| {
                (j.case, j.sensor, j.estimator) == (sj.key.case, sj.key.sensor, sj.key.estimator)
            }) {
                // Tuned differently, a shard samples another estimator (and may plan
                // another budget): refused before its batches are looked at. The choice
                // is floating-point arithmetic on the same build and machine kind; a
                // shard from another may split a near-tie.
                if j.tuning.as_ref().map(|t| &t.note) != tuned.tuning.as_ref().map(|t| &t.note) {
                    return Err(MergeError::Mismatch(format!(
                        "{name}: job {} was tuned differently from how this furnace tunes it (a shard of another build or machine?); run it again with this one",
                        sj.name
                    )));
                }
                check_part(name, &sj.name, j, &plan, f.shard, values)?;
                parts.push((name, j));
            }
        }
        let mut replicas: Vec<Vec<BatchRecord>> = vec![Vec::new(); plan.replicas as usize];
        for (_, part) in &parts {
            for (r, batches) in part.replicas.iter().enumerate() {
                replicas[r].extend(batches.iter().cloned());
            }
        }
        for (r, batches) in replicas.iter_mut().enumerate() {
            batches.sort_by_key(|b| b.index);
            let duplicate = batches
                .windows(2)
                .find(|w| w[0].index == w[1].index)
                .map(|w| RunError::DuplicateBatch(w[0].index));
            let missing = || {
                (0..plan.batches())
                    .find(|&b| batches.get(b as usize).map(|x| x.index) != Some(b))
                    .map(RunError::MissingBatch)
            };
            if let Some(source) = duplicate.or_else(missing) {
                return Err(MergeError::Batches {
                    job: sj.name.clone(),
                    replica: r,
                    source,
                });
            }
        }
        let no_clock = || 0.0;
        // Every shard ran the job's pilot: the same choice, paid once each.
        let merged = tuned.tuning.clone().map(|t| Tuning {
            seconds: parts
                .iter()
                .filter_map(|(_, p)| p.tuning.as_ref())
                .map(|t| t.seconds)
                .sum(),
            ..t
        });
        let job = Job {
            tuning: merged.as_ref(),
            ..job
        };
        let mut source = Recorded { replicas };
        let mut outcome = sj
            .conclude(&job, &plan, &mut source, &no_clock)
            .map_err(study_error)?
            .expect("recorded batches are never interrupted");
        outcome.seconds = parts.iter().map(|(_, p)| p.seconds).sum();
        run.outcomes.push(outcome);
    }
    run.conclude(family.or(suite.suite.family))
        .map_err(|source| MergeError::Study {
            job: "the run's family-wise correction".into(),
            source,
        })?;
    Ok((suite, run))
}

/// Runs shard `shard` of every job: its range of each replica's batches, up to the cap.
pub fn run_shard(
    suite: &ResolvedSuite,
    shard: Shard,
    options: &RunOptions,
    observer: &dyn Observer,
) -> Result<ShardFile, SuiteRunError> {
    if let Some(c) = suite.cases.iter().find(|c| !c.budget().reproducible()) {
        return Err(SuiteRunError::WallTimeShard {
            case: c.spec.name.clone(),
        });
    }
    let start = Instant::now();
    let mut file = ShardFile::new(suite, options.seed, shard);
    let stop = || options.stop.load(Ordering::Relaxed);
    let sampled = |n| observer.sampled(n);
    for sj in jobs(suite, options.seed) {
        if !sj.applicability.applies() {
            continue;
        }
        let tuned = tune_job(&sj.job());
        let job = tuned.job(sj.job());
        let plan = job.plan()?;
        let range = plan
            .replica(0)
            .shard_batches(shard)
            .map_err(StudyError::from)?;
        observer.job_started(
            &sj.name,
            (plan.samples_in(range.end) - plan.samples_in(range.start)) * plan.replicas as u64,
        );
        let job_start = Instant::now();
        let mut replicas: Vec<Vec<BatchRecord>> = vec![Vec::new(); plan.replicas as usize];
        let mut source = Live {
            stop: &stop,
            sampled: &sampled,
            ..Live::new(&job)
        };
        let complete = source.round(&plan, range.start, range.end, &mut |r, rec| {
            replicas[r as usize].push(rec);
            Ok(())
        })?;
        if !complete {
            file.partial = true;
            break;
        }
        file.jobs.push(ShardJob {
            case: sj.key.case,
            sensor: sj.key.sensor,
            estimator: sj.key.estimator,
            name: sj.name.clone(),
            seconds: job_start.elapsed().as_secs_f64(),
            tuning: tuned.tuning.clone(),
            replicas,
        });
    }
    file.seconds = start.elapsed().as_secs_f64();
    Ok(file)
}
