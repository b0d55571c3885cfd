//! Output folders as transactions.
//!
//! A run first [`claims`](OutputFolder::claim) its output folder: it takes an exclusive
//! lock (a sibling file `.<folder>.lock` holding the owner's pid, so that a second run
//! into the same folder is refused naming the first), and checks everything that would
//! make the write fail later (a file where the folder should be, a folder that cannot be
//! written, a name too long, the home folder or the root) — before any sampling.
//!
//! A report is then [`committed`](OutputFolder::commit) as one transaction: every file is
//! written into a fresh sibling folder with a random name (created exclusively, so a link
//! planted there cannot redirect a write), and the new folder is exchanged with the old
//! one in one step (Linux `renameat2`; elsewhere the old folder is moved aside and the new
//! one into its place), so a reader sees the old report or the new one, never a mix, and
//! no file of an earlier report (a stale plot) survives beside the new one. Anything in
//! the folder that is not a report file (the shard folders of a merged run) is carried
//! over. On every failure path the temporaries are removed and the old report is left as
//! it was. Single files (a shard's `shard.json`) are written through an exclusively
//! created temporary with a random name and renamed over the target, which replaces a
//! link at the target instead of writing through it.

use std::fs::{File, OpenOptions};
use std::io::{Read, Write};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use thiserror::Error;

/// Why an output folder cannot be used.
#[derive(Debug, Error)]
pub enum OutputError {
    #[error("--out {}: names no folder (give a folder name such as reports/mine)", .0.display())]
    NoName(PathBuf),
    #[error("--out {}: is a file, not a folder", .0.display())]
    IsFile(PathBuf),
    #[error("--out {}: is a symbolic link; give the folder it points to", .0.display())]
    Symlink(PathBuf),
    #[error("--out {}: {entry}: give a folder of its own for the report, such as reports/mine", .dir.display())]
    Foreign { dir: PathBuf, entry: String },
    #[error("--out {}: another furnace process{} is writing into it (its lock is {}); wait for it to finish or give another --out", .dir.display(), .pid.map(|p| format!(" (pid {p})")).unwrap_or_default(), .lock.display())]
    Locked {
        dir: PathBuf,
        lock: PathBuf,
        pid: Option<u32>,
    },
    #[error("--out {}: cannot {action}: {source}", .dir.display())]
    Io {
        dir: PathBuf,
        action: &'static str,
        source: std::io::Error,
    },
}

/// A claimed output folder: the lock is held until this is dropped.
#[derive(Debug)]
pub struct OutputFolder {
    dir: PathBuf,
    parent: PathBuf,
    /// The prefix of this folder's temporaries in `parent` (`.<name>.`).
    prefix: String,
    lock_path: PathBuf,
    lock: Option<File>,
}

/// Set while a report is being committed: a second Ctrl-C then waits for the commit.
static COMMITTING: AtomicBool = AtomicBool::new(false);

/// Whether a report is being moved into place right now.
pub fn committing() -> bool {
    COMMITTING.load(Ordering::SeqCst)
}

/// The names a report writes into its folder (replaced by a commit).
fn is_report_file(name: &str) -> bool {
    matches!(
        name,
        "report.json" | "report.md" | "bench.jsonl" | "compare.md" | "compare.json"
    ) || name.ends_with(".svg")
}

/// FNV-1a (64 bits), for a short stand-in of a long name.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

impl OutputFolder {
    /// Claims `dir` for a run: locks it, and checks that it can be written, before any
    /// sampling. `report`: the folder will receive a report (it may hold only report
    /// files, hidden files and folders); otherwise it receives single files.
    pub fn claim(dir: &Path, report: bool) -> Result<Self, OutputError> {
        let io = |action: &'static str| {
            let dir = dir.to_owned();
            move |source| OutputError::Io {
                dir,
                action,
                source,
            }
        };
        let name = dir
            .file_name()
            .ok_or_else(|| OutputError::NoName(dir.to_owned()))?
            .to_string_lossy()
            .into_owned();
        let parent = match dir.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
            _ => PathBuf::from("."),
        };
        match std::fs::symlink_metadata(dir) {
            Ok(m) if m.file_type().is_symlink() => return Err(OutputError::Symlink(dir.into())),
            Ok(m) if !m.is_dir() => return Err(OutputError::IsFile(dir.into())),
            _ => {}
        }
        std::fs::create_dir_all(&parent).map_err(io("create its parent folder"))?;
        // Hidden siblings: `.<name>.lock` and `.<name>.new-XXXXXX`; a long name is
        // replaced by its hash so that they stay within the file system's limit.
        let stem = if name.len() > 200 {
            format!("furnace-{:016x}", fnv1a(name.as_bytes()))
        } else {
            name.clone()
        };
        let mut folder = Self {
            dir: dir.to_owned(),
            prefix: format!(".{stem}."),
            lock_path: parent.join(format!(".{stem}.lock")),
            parent,
            lock: None,
        };
        folder.lock()?;
        // Temporaries of an earlier run into this folder that was killed: ours now.
        if let Ok(entries) = std::fs::read_dir(&folder.parent) {
            for e in entries.flatten() {
                let n = e.file_name().to_string_lossy().into_owned();
                if let Some(rest) = n.strip_prefix(&folder.prefix) {
                    if rest.starts_with("new-") || rest.starts_with("old-") {
                        let _ = std::fs::remove_dir_all(e.path());
                    }
                }
            }
        }
        std::fs::create_dir_all(dir).map_err(io("create it"))?;
        if report {
            let canonical = std::fs::canonicalize(dir).map_err(io("resolve it"))?;
            let home = std::env::var_os("HOME").and_then(|h| std::fs::canonicalize(h).ok());
            if canonical == Path::new("/") || home.is_some_and(|h| h == canonical) {
                return Err(OutputError::Foreign {
                    dir: dir.to_owned(),
                    entry: "(it is the root or the home folder)".into(),
                });
            }
            // Everything but the report files (folders, hidden files, a log the user
            // redirected there) is carried over by a commit, never removed; report files
            // are replaced.
            // The commit writes a sibling folder and renames: try both now.
            let probe = folder.temp_dir("new-").map_err(io("write beside it"))?;
            drop(probe);
        } else {
            let probe = tempfile::Builder::new()
                .prefix(".furnace-probe-")
                .tempfile_in(dir)
                .map_err(io("write into it"))?;
            drop(probe);
        }
        Ok(folder)
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    fn temp_dir(&self, kind: &str) -> std::io::Result<tempfile::TempDir> {
        tempfile::Builder::new()
            .prefix(&format!("{}{kind}", self.prefix))
            .tempdir_in(&self.parent)
    }

    /// Takes the lock file: created exclusively when absent; when present, opened
    /// without creating and checked to be the regular file the path names (not a link).
    fn lock(&mut self) -> Result<(), OutputError> {
        let io = |action: &'static str| {
            let dir = self.dir.clone();
            move |source| OutputError::Io {
                dir,
                action,
                source,
            }
        };
        for _ in 0..8 {
            let mut file = match OpenOptions::new()
                .read(true)
                .write(true)
                .create_new(true)
                .open(&self.lock_path)
            {
                Ok(f) => f,
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    match OpenOptions::new()
                        .read(true)
                        .write(true)
                        .open(&self.lock_path)
                    {
                        Ok(f) => f,
                        // Removed by its owner in between: try again.
                        Err(e) if e.kind() == std::io::ErrorKind::NotFound => continue,
                        Err(e) => return Err(io("open its lock file")(e)),
                    }
                }
                Err(e) => return Err(io("create its lock file")(e)),
            };
            match file.try_lock() {
                Ok(()) => {}
                Err(std::fs::TryLockError::WouldBlock) => {
                    let mut text = String::new();
                    let _ = file.read_to_string(&mut text);
                    return Err(OutputError::Locked {
                        dir: self.dir.clone(),
                        lock: self.lock_path.clone(),
                        pid: text.trim().parse().ok(),
                    });
                }
                Err(std::fs::TryLockError::Error(e)) => return Err(io("lock it")(e)),
            }
            // The path must still name the file we locked (its owner removes it when
            // done) and must not be a link.
            let opened = file.metadata().map_err(io("lock it"))?;
            match std::fs::symlink_metadata(&self.lock_path) {
                Ok(m) if m.file_type().is_symlink() => {
                    return Err(io("lock it")(std::io::Error::other(format!(
                        "{} is a symbolic link",
                        self.lock_path.display()
                    ))))
                }
                Ok(m) if m.ino() == opened.ino() && m.dev() == opened.dev() => {}
                _ => continue,
            }
            file.set_len(0).map_err(io("lock it"))?;
            write!(file, "{}", std::process::id()).map_err(io("lock it"))?;
            self.lock = Some(file);
            return Ok(());
        }
        Err(io("lock it")(std::io::Error::other(
            "its lock file keeps changing",
        )))
    }

    /// Replaces the folder's report by `files` (name, content) in one transaction.
    pub fn commit(&self, files: &[(String, Vec<u8>)]) -> std::io::Result<()> {
        COMMITTING.store(true, Ordering::SeqCst);
        let result = self.commit_inner(files);
        COMMITTING.store(false, Ordering::SeqCst);
        result
    }

    fn commit_inner(&self, files: &[(String, Vec<u8>)]) -> std::io::Result<()> {
        let new = self.temp_dir("new-")?;
        for (name, bytes) in files {
            let mut f = OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(new.path().join(name))?;
            f.write_all(bytes)?;
            f.sync_all()?;
        }
        // Carry over what is not a report file (shard folders, lock files).
        let mut carried: Vec<std::ffi::OsString> = Vec::new();
        let put_back = |carried: &[std::ffi::OsString]| {
            for n in carried {
                let _ = std::fs::rename(new.path().join(n), self.dir.join(n));
            }
        };
        let exists = self.dir.is_dir();
        if exists {
            for e in std::fs::read_dir(&self.dir)? {
                let n = e?.file_name();
                if is_report_file(&n.to_string_lossy()) {
                    continue;
                }
                if let Err(e) = std::fs::rename(self.dir.join(&n), new.path().join(&n)) {
                    put_back(&carried);
                    return Err(e);
                }
                carried.push(n);
            }
        }
        if exists {
            // One atomic exchange where the system has it (Linux `renameat2`): a reader
            // sees the old folder or the new one at every instant.
            if exchange(new.path(), &self.dir).is_ok() {
                // `new` now holds the previous report: removed when it drops.
                return Ok(());
            }
        }
        // Elsewhere, two renames: the old folder aside, the new one into place (for an
        // instant between them the folder is absent, never mixed).
        let old = if exists {
            let old = match self.temp_dir("old-") {
                Ok(o) => o,
                Err(e) => {
                    put_back(&carried);
                    return Err(e);
                }
            };
            // Renaming a folder over an empty one replaces it.
            if let Err(e) = std::fs::rename(&self.dir, old.path()) {
                put_back(&carried);
                return Err(e);
            }
            Some(old)
        } else {
            None
        };
        if let Err(e) = std::fs::rename(new.path(), &self.dir) {
            if let Some(old) = &old {
                let _ = std::fs::rename(old.path(), &self.dir);
            }
            put_back(&carried);
            return Err(e);
        }
        // `new` is now the folder: keep it; `old` (the previous report) is removed.
        let _ = new.keep();
        drop(old);
        Ok(())
    }

    /// Writes one file into the folder atomically (see [`write_atomically`]).
    pub fn write_file(&self, name: &str, bytes: &[u8]) -> std::io::Result<PathBuf> {
        let path = self.dir.join(name);
        write_atomically(&path, bytes)?;
        Ok(path)
    }
}

impl Drop for OutputFolder {
    fn drop(&mut self) {
        if let Some(file) = self.lock.take() {
            // Removed while still locked: a process that opened it before checks that
            // the path still names what it locked, and tries again.
            let _ = std::fs::remove_file(&self.lock_path);
            drop(file);
        }
    }
}

/// Exchanges two paths atomically (Linux `renameat2(RENAME_EXCHANGE)`).
#[cfg(any(target_os = "linux", target_os = "android"))]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use rustix::fs::{renameat_with, RenameFlags, CWD};
    renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE).map_err(std::io::Error::from)
}

#[cfg(not(any(target_os = "linux", target_os = "android")))]
fn exchange(_: &Path, _: &Path) -> std::io::Result<()> {
    Err(std::io::Error::from(std::io::ErrorKind::Unsupported))
}

/// Writes `bytes` to `path` atomically: an exclusively created temporary with a random
/// name in the same folder, flushed to disk, then renamed over `path` (a link at `path`
/// is replaced, never written through). The temporary is removed on failure.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(dir)?;
    let mut tmp = tempfile::Builder::new()
        .prefix(".furnace-")
        .suffix(".tmp")
        .tempfile_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}
