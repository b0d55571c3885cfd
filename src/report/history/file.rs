//! The history file: one append of a run's lines (`O_APPEND`, one `write`, `fsync`, a
//! short write cut back off), and a reader that skips what a crash left.

use super::{JobRecord, JobStats, Run, RunHeader};
use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The largest history file read (256 MiB: ≈ 10⁵ runs of a dozen jobs).
pub const MAX_HISTORY_BYTES: u64 = 256 << 20;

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
