//! `furnace compare BASE NEW`: two benchmark runs, each a `furnace bench` output folder
//! (its `bench.jsonl`) or a commit in a history file, compared job by job
//! ([`crate::report::compare`]); writes `compare.md`, `compare.json` and
//! `efficiency.svg`, and exits 1 when a job got slower or an estimate changed.

use super::{bad_input, claim, print_out};
use crate::report::compare::{compare as compare_runs, CompareOptions};
use crate::report::efficiency_plot;
use crate::report::history::{History, Run};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

pub struct CompareArgs {
    pub base: String,
    pub new: String,
    pub history: Option<PathBuf>,
    pub out: Option<PathBuf>,
    pub options: CompareOptions,
}

/// `A=B` of `--pair`.
pub fn parse_pair(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((a, b)) if !a.trim().is_empty() && !b.trim().is_empty() => {
            Ok((a.trim().to_owned(), b.trim().to_owned()))
        }
        _ => Err(format!(
            "{s:?} is not BASE_ESTIMATOR=NEW_ESTIMATOR (e.g. path_bsdf=planted_slowdown)"
        )),
    }
}

/// The history file: `--history`, or the only one in `reports/history/`.
fn history_path(given: Option<&Path>) -> Result<PathBuf, String> {
    if let Some(p) = given {
        return Ok(p.to_owned());
    }
    let dir = Path::new("reports/history");
    let files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| {
            d.flatten()
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|e| e == "jsonl"))
                .collect()
        })
        .unwrap_or_default();
    match files.as_slice() {
        [one] => Ok(one.clone()),
        [] => Err(format!(
            "no history in {}: give --history FILE, or folders written by furnace bench",
            dir.display()
        )),
        _ => Err(format!(
            "{} holds several histories: name one with --history",
            dir.display()
        )),
    }
}

/// A run: the last one in a folder's `bench.jsonl` (or a `.jsonl` file), else the last
/// run of that commit in the history.
fn locate(
    what: &str,
    history: &mut Option<(PathBuf, History)>,
    given: Option<&Path>,
    warnings: &mut Vec<String>,
) -> Result<Run, String> {
    let path = Path::new(what);
    let file = if path.is_dir() {
        Some(path.join("bench.jsonl"))
    } else if path.is_file() {
        Some(path.to_owned())
    } else {
        None
    };
    if let Some(file) = file {
        let h = History::read(&file).map_err(|e| e.to_string())?;
        warnings.extend(
            h.warnings
                .iter()
                .map(|w| format!("{}: {w}", file.display())),
        );
        return h
            .runs
            .last()
            .cloned()
            .ok_or_else(|| format!("{}: no complete benchmark run in it", file.display()));
    }
    if history.is_none() {
        let p = history_path(given)?;
        let h = History::read(&p).map_err(|e| e.to_string())?;
        warnings.extend(h.warnings.iter().map(|w| format!("{}: {w}", p.display())));
        *history = Some((p, h));
    }
    let (p, h) = history.as_ref().expect("read above");
    h.at_commit(what).cloned().ok_or_else(|| {
        format!(
            "{what:?} is neither a folder written by furnace bench nor a commit (≥ 4 characters of it) in {}",
            p.display()
        )
    })
}

pub fn compare(args: CompareArgs) -> ExitCode {
    let mut history = None;
    let mut warnings = Vec::new();
    let given = args.history.as_deref();
    let base = match locate(&args.base, &mut history, given, &mut warnings) {
        Ok(r) => r,
        Err(e) => return bad_input(format!("BASE: {e}")),
    };
    let new = match locate(&args.new, &mut history, given, &mut warnings) {
        Ok(r) => r,
        Err(e) => return bad_input(format!("NEW: {e}")),
    };
    let mut cmp = match compare_runs(&base, &new, &args.options) {
        Ok(c) => c,
        Err(e) => return bad_input(e),
    };
    cmp.warnings.extend(warnings);
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("reports/compare"));
    let folder = match claim(&dir, true) {
        Ok(f) => f,
        Err(code) => return code,
    };
    // The plot: the last run of each commit in the history on the new run's machine,
    // or the two runs.
    if history.is_none() {
        if let Some(h) = given.and_then(|p| History::read(p).ok()) {
            history = given.map(|p| (p.to_owned(), h));
        }
    }
    let mut runs: Vec<Run> = Vec::new();
    if let Some((_, h)) = &history {
        for r in &h.runs {
            if args.options.across_machines || r.header.machine == new.header.machine {
                runs.retain(|o| {
                    o.header.commit != r.header.commit || o.header.dirty != r.header.dirty
                });
                runs.push(r.clone());
            }
        }
    }
    if runs.len() < 2 {
        runs = vec![base.clone(), new.clone()];
    }
    let keys: Vec<String> = cmp.jobs.iter().map(|j| j.job.clone()).collect();
    let title = format!("{} · efficiency across commits", base.header.suite);
    let mut files = Vec::new();
    let plot = efficiency_plot(&title, &runs, &keys, &args.options.pairs);
    if let Some(svg) = &plot {
        files.push(("efficiency.svg".to_owned(), svg.clone().into_bytes()));
    }
    files.push((
        "compare.md".to_owned(),
        cmp.markdown(plot.as_ref().map(|_| "efficiency.svg"))
            .into_bytes(),
    ));
    match serde_json::to_vec_pretty(&cmp) {
        Ok(j) => files.push(("compare.json".to_owned(), j)),
        Err(e) => return bad_input(e),
    }
    let table = cmp.table();
    if let Err(e) = folder.commit(&files) {
        print_out(&table);
        return bad_input(format!(
            "cannot write into {}: {e} (nothing there was changed)",
            dir.display()
        ));
    }
    print_out(&format!(
        "{table}written: {}\n",
        dir.join("compare.md").display()
    ));
    if cmp.regressed() {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

/// `furnace compare`'s arguments.
#[derive(Debug, clap::Args)]
pub struct CompareCli {
    /// The base run: a furnace bench output folder, or a commit in the history.
    base: String,
    /// The new run, likewise.
    new: String,
    /// The history file commits are looked up in and plotted from [default: the only file in reports/history/].
    #[arg(long)]
    history: Option<PathBuf>,
    /// Output folder for compare.md, compare.json, efficiency.svg [default: reports/compare/].
    #[arg(long)]
    out: Option<PathBuf>,
    /// A job is slower when its efficiency fell by more than this factor with significance.
    #[arg(long, default_value_t = crate::report::compare::DEFAULT_SLOWER)]
    slower: f64,
    /// Family-wise false-alarm rate over the jobs, of each test (efficiency, estimates).
    #[arg(long, default_value_t = crate::report::compare::DEFAULT_ALPHA)]
    alpha: f64,
    /// Relative standard deviation by which a whole run's times may be off on a shared machine (added to each run's time uncertainty; 0 trusts the repeats alone).
    #[arg(long, default_value_t = crate::report::compare::DEFAULT_DRIFT)]
    drift: f64,
    /// Compare runs timed on different machines (with a warning).
    #[arg(long)]
    across_machines: bool,
    /// BASE_ESTIMATOR=NEW_ESTIMATOR: compare the base run's jobs of one estimator with the new run's of another (repeatable).
    #[arg(long, value_parser = parse_pair)]
    pair: Vec<(String, String)>,
}

impl From<CompareCli> for CompareArgs {
    fn from(c: CompareCli) -> Self {
        Self {
            base: c.base,
            new: c.new,
            history: c.history,
            out: c.out,
            options: CompareOptions {
                slower: c.slower,
                alpha: c.alpha,
                drift: c.drift,
                across_machines: c.across_machines,
                pairs: c.pair,
            },
        }
    }
}
