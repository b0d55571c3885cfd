//! Reports: what a suite run concluded, as JSON (`report.json`), Markdown (`report.md`)
//! and SVG plots, written as one transaction (a fresh folder moved into place) so that
//! no reader ever sees half a report or a mix of two. Formatting only: every number comes from
//! [`crate::suite`].

pub mod compare;
mod compare_text;
mod folder;
#[cfg(test)]
mod folder_tests;
mod format;
pub mod history;
mod history_plot;
#[cfg(test)]
mod history_tests;
mod markdown;
mod plots;
mod stress;
mod stress_plots;
mod summary;

pub use folder::{committing, write_atomically, OutputError, OutputFolder};
pub use format::{fmt_number, fmt_seconds, plain_text};
pub use history_plot::efficiency_plot;
pub use plots::{error_plot, Against};
pub use stress::{BreakReason, BreakingPoint, StressPoint, SweepSeries, SweepStudy};
pub use stress_plots::{stress_plot, StressAxis};

use crate::gate::Verdict;
use crate::gate::{CaseOutcome, FamilyStatement};
use crate::suite::{ResolvedSuite, SuiteRun};
use serde::Serialize;
use std::path::PathBuf;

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
    /// The renderer that made the estimates, with its version, when it is not furnace
    /// (`furnace external`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub renderer: Option<String>,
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
    /// The suite's sweeps read back in order, with their breaking points (`stress.md`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub sweeps: Vec<SweepStudy>,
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
            renderer: None,
            seed: run.seed,
            partial: run.interrupted,
            shards: run.shards,
            seconds: run.seconds,
            tally,
            family: run.family.clone(),
            cases: run.outcomes.clone(),
            not_run: run.not_run.clone(),
            sweeps: stress::studies(suite, &run.outcomes),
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

    /// The files of the report: plots, `report.json` and `report.md` (name, content).
    pub fn files(&self) -> std::io::Result<Vec<(String, Vec<u8>)>> {
        let mut files = Vec::new();
        let mut plot_files = Vec::new();
        for (g, (case, sensor)) in self.groups().iter().enumerate() {
            let outcomes = self.group(case, *sensor);
            let sensor_kind = outcomes.first().map_or("", |o| o.sensor.as_str());
            let stem = format!("{:02}-{}-{sensor_kind}{sensor}", g + 1, slug(case));
            let mut names = Vec::new();
            // A sweep's cases are plotted against the swept value instead (`stress.md`).
            let swept = self.sweeps.iter().any(|s| s.cases.contains(case));
            for (against, suffix, what) in [
                (Against::Samples, "rmse", "error against samples"),
                (Against::Seconds, "time", "error against time"),
            ] {
                let title = format!("{case} · {sensor_kind}[{sensor}] · {what}");
                if swept {
                    continue;
                }
                if let Some(svg) = error_plot(&title, &outcomes, against) {
                    let name = format!("{stem}.{suffix}.svg");
                    files.push((name.clone(), svg.into_bytes()));
                    names.push(name);
                }
            }
            plot_files.push(((case.clone(), *sensor), names));
        }
        if !self.sweeps.is_empty() {
            files.extend(self.stress_files());
        }
        let json = serde_json::to_vec_pretty(self).map_err(std::io::Error::other)?;
        files.push(("report.json".into(), json));
        let md = markdown::render(self, &plot_files);
        files.push(("report.md".into(), md.into_bytes()));
        Ok(files)
    }

    /// `stress.md` and each sweep's plots (relative bias and tail index, per sensor).
    fn stress_files(&self) -> Vec<(String, Vec<u8>)> {
        let mut files = Vec::new();
        let mut names = Vec::new();
        for (i, st) in self.sweeps.iter().enumerate() {
            let mut sensors: Vec<usize> = st.series.iter().map(|s| s.sensor_index).collect();
            sensors.sort_unstable();
            sensors.dedup();
            let mut mine = Vec::new();
            for sensor in sensors {
                for (axis, suffix) in [(StressAxis::Bias, "bias"), (StressAxis::Tail, "tail")] {
                    if let Some(svg) = stress_plot(st, sensor, axis) {
                        let name = format!(
                            "stress-{:02}-{}-{sensor}.{suffix}.svg",
                            i + 1,
                            slug(&st.name)
                        );
                        files.push((name.clone(), svg.into_bytes()));
                        mine.push(name);
                    }
                }
            }
            names.push(mine);
        }
        files.push((
            "stress.md".into(),
            stress::markdown(&self.sweeps, &names).into_bytes(),
        ));
        files
    }

    /// Writes `report.json`, `report.md` and the plots into the claimed `folder` in one
    /// transaction (see [`OutputFolder::commit`]); returns the files.
    pub fn write(&self, folder: &OutputFolder) -> std::io::Result<Vec<PathBuf>> {
        let files = self.files()?;
        folder.commit(&files)?;
        Ok(files.iter().map(|(n, _)| folder.path().join(n)).collect())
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
