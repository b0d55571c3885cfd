//! Gating estimates made by another program: independent samples of one measurement
//! (one number per line, or a JSON array), tested by the gate's own one-sample test
//! against a closed form. Non-finite values (`NaN`, `inf`) are counted, and fail the gate.

use super::locate::read_limited;
use crate::estimators::Estimate;
use crate::gate::{judge, GateError, GateReport, Sensitivity};
use crate::stats::Accumulator;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The largest file of estimates read (256 MiB: ten million numbers).
pub const MAX_EXTERNAL_BYTES: u64 = 256 << 20;

/// The numbers read from a file.
#[derive(Clone, Debug, PartialEq)]
pub struct ExternalValues {
    pub file: PathBuf,
    pub values: Vec<f64>,
}

#[derive(Debug, Error)]
pub enum ExternalError {
    #[error("{file}: cannot read: {source}")]
    Read {
        file: PathBuf,
        source: std::io::Error,
    },
    #[error("{file}:{line}: {message}")]
    Parse {
        file: PathBuf,
        line: usize,
        message: String,
    },
    #[error("{file}: no values (give one number per line, or a JSON array of numbers)")]
    Empty { file: PathBuf },
}

fn number(s: &str) -> Option<f64> {
    let s = s.trim();
    s.parse::<f64>().ok()
}

/// Reads a file of numbers: a JSON array (of numbers, or of strings such as `"NaN"`), or
/// one number per line (blank lines and lines starting with `#` are skipped).
pub fn read_values(path: &Path) -> Result<ExternalValues, ExternalError> {
    let file = path.to_owned();
    let text = read_limited(path, MAX_EXTERNAL_BYTES).map_err(|source| ExternalError::Read {
        file: file.clone(),
        source,
    })?;
    let values = if text.trim_start().starts_with('[') {
        let items: Vec<serde_json::Value> =
            serde_json::from_str(&text).map_err(|e| ExternalError::Parse {
                file: file.clone(),
                line: e.line(),
                message: e.to_string(),
            })?;
        items
            .iter()
            .enumerate()
            .map(|(i, v)| {
                v.as_f64()
                    .or_else(|| v.as_str().and_then(number))
                    .ok_or_else(|| ExternalError::Parse {
                        file: file.clone(),
                        line: 1,
                        message: format!("element {i} is {v}, not a number"),
                    })
            })
            .collect::<Result<Vec<_>, _>>()?
    } else {
        text.lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
            .map(|(i, l)| {
                number(l).ok_or_else(|| ExternalError::Parse {
                    file: file.clone(),
                    line: i + 1,
                    message: format!("{:?} is not a number", l.trim()),
                })
            })
            .collect::<Result<Vec<_>, _>>()?
    };
    if values.is_empty() {
        return Err(ExternalError::Empty { file });
    }
    Ok(ExternalValues { file, values })
}

/// The gate's one-sample test of the values' mean against `expected` at level `alpha`.
pub fn check_external(
    values: &ExternalValues,
    expected: f64,
    alpha: f64,
    sensitivity: &Sensitivity,
) -> Result<GateReport, GateError> {
    let acc: Accumulator = values.values.iter().copied().collect();
    let est = Estimate {
        estimator: "external estimates".into(),
        sensor: values.file.display().to_string(),
        terms: 1,
        values: vec![acc],
        samples: values.values.len() as u64,
        seconds: 0.0,
        diagnostics: Vec::new(),
        misplaced: 0,
    };
    judge(est, &[expected], alpha, sensitivity)
}
