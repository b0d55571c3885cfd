//! Reports: what a suite run concluded, as JSON (`report.json`), Markdown (`report.md`)
//! and SVG plots, each written atomically (a temporary file, then a rename) so that no
//! reader ever sees half a file. Formatting only: every number comes from
//! [`crate::suite`].

mod format;
mod markdown;
mod plots;
mod summary;

pub use format::{fmt_number, fmt_seconds};
pub use plots::{error_plot, Against};

use crate::gate::Verdict;
use crate::gate::{CaseOutcome, FamilyStatement};
use crate::suite::{ResolvedSuite, SuiteRun};
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Counts of verdicts.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Tally {
    pub pass: usize,
    pub fail: usize,
    pub inconclusive: usize,
    pub not_applicable: usize,
    pub not_run: usize,
}

/// The JSON report of one suite run.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    pub furnace_version: String,
    pub suite: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    pub suite_file: String,
    pub seed: u64,
    /// Interrupted: `cases` holds what finished; `not_run` what did not start.
    pub partial: bool,
    /// How many shards the run was merged from (1: unsharded).
    pub shards: u64,
    pub seconds: f64,
    pub tally: Tally,
    /// The run's false-alarm rate and the correction that holds it.
    pub family: FamilyStatement,
    pub cases: Vec<CaseOutcome>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub not_run: Vec<String>,
}

impl Report {
    pub fn new(suite: &ResolvedSuite, run: &SuiteRun) -> Self {
        let mut tally = Tally {
            not_run: run.not_run.len(),
            ..Tally::default()
        };
        for c in &run.outcomes {
            match c.verdict {
                Verdict::Pass => tally.pass += 1,
                Verdict::Fail => tally.fail += 1,
                Verdict::Inconclusive => tally.inconclusive += 1,
                Verdict::NotApplicable => tally.not_applicable += 1,
            }
        }
        Self {
            furnace_version: env!("CARGO_PKG_VERSION").into(),
            suite: suite.suite.name.clone(),
            description: suite.suite.description.clone(),
            suite_file: suite.file.display().to_string(),
            seed: run.seed,
            partial: run.interrupted,
            shards: run.shards,
            seconds: run.seconds,
            tally,
            family: run.family.clone(),
            cases: run.outcomes.clone(),
            not_run: run.not_run.clone(),
        }
    }

    /// Every applicable case passed, and every case ran.
    pub fn all_passed(&self) -> bool {
        self.tally.fail == 0 && !self.partial
    }

    /// The outcomes of case `case`'s sensor `sensor`, in estimator order.
    fn group(&self, case: &str, sensor: usize) -> Vec<&CaseOutcome> {
        self.cases
            .iter()
            .filter(|c| c.case == case && c.sensor_index == sensor)
            .collect()
    }

    /// Each case's (case, sensor) pairs in report order.
    fn groups(&self) -> Vec<(String, usize)> {
        let mut out: Vec<(String, usize)> = Vec::new();
        for c in &self.cases {
            let key = (c.case.clone(), c.sensor_index);
            if !out.contains(&key) {
                out.push(key);
            }
        }
        out
    }

    /// The summary table printed at the end of a run.
    pub fn summary(&self) -> String {
        summary::table(self)
    }

    /// Writes `report.json`, `report.md` and the plots into `dir`; returns the files.
    pub fn write(&self, dir: &Path) -> std::io::Result<Vec<PathBuf>> {
        std::fs::create_dir_all(dir)?;
        let mut written = Vec::new();
        let mut plot_files = Vec::new();
        for (g, (case, sensor)) in self.groups().iter().enumerate() {
            let outcomes = self.group(case, *sensor);
            let sensor_kind = outcomes.first().map_or("", |o| o.sensor.as_str());
            let stem = format!("{:02}-{}-{sensor_kind}{sensor}", g + 1, slug(case));
            let mut files = Vec::new();
            for (against, suffix, what) in [
                (Against::Samples, "rmse", "error against samples"),
                (Against::Seconds, "time", "error against time"),
            ] {
                let title = format!("{case} · {sensor_kind}[{sensor}] · {what}");
                if let Some(svg) = error_plot(&title, &outcomes, against) {
                    let name = format!("{stem}.{suffix}.svg");
                    let path = dir.join(&name);
                    write_atomically(&path, svg.as_bytes())?;
                    written.push(path);
                    files.push(name);
                }
            }
            plot_files.push(((case.clone(), *sensor), files));
        }
        let json = serde_json::to_vec_pretty(self).map_err(std::io::Error::other)?;
        let path = dir.join("report.json");
        write_atomically(&path, &json)?;
        written.push(path);
        let md = markdown::render(self, &plot_files);
        let path = dir.join("report.md");
        write_atomically(&path, md.as_bytes())?;
        written.push(path);
        Ok(written)
    }
}

/// A file-name-safe form of a case name.
fn slug(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    while s.contains("--") {
        s = s.replace("--", "-");
    }
    s.trim_matches('-').chars().take(48).collect()
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, flushed to
/// disk, then renamed over `path`.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("report");
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let mut file = std::fs::File::create(&tmp)?;
    file.write_all(bytes)?;
    file.sync_all()?;
    drop(file);
    std::fs::rename(&tmp, path)
}
