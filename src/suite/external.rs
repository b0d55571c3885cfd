//! Gating estimates made by another program: independent samples of one measurement
//! (one number per line, or a JSON array), tested by the gate's own one-sample test
//! against a closed form. Non-finite values (`NaN`, `inf`) are counted, and fail the gate.

use super::locate::read_limited;
use crate::estimators::Estimate;
use crate::gate::{judge, GateError, GateReport, Sensitivity};
use crate::stats::{confidence_interval, Accumulator};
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
    /// The test's arithmetic lost the values (it is refused, never passed).
    #[error("{file}: cannot be tested: {message}")]
    Precision { file: PathBuf, message: String },
    #[error(transparent)]
    Gate(#[from] GateError),
}

fn number(s: &str) -> Option<f64> {
    let s = s.trim();
    s.parse::<f64>().ok()
}

/// The elements of a JSON array of numbers (or of strings such as `"NaN"`), each with its
/// line: read by a scanner of its own, so that `1e400` is `inf` as it is in a text file
/// (a JSON parser refuses it) and nesting cannot recurse.
fn json_array(text: &str, file: &Path) -> Result<Vec<f64>, ExternalError> {
    let parse = |line: usize, message: String| ExternalError::Parse {
        file: file.to_owned(),
        line,
        message,
    };
    let body = text.trim();
    let inner = body
        .strip_prefix('[')
        .and_then(|b| b.strip_suffix(']'))
        .ok_or_else(|| parse(1, "a JSON array must end with `]`".into()))?;
    let offset = text.len() - text.trim_start().len() + 1;
    let line_at = |i: usize| text[..(offset + i).min(text.len())].matches('\n').count() + 1;
    let mut values = Vec::new();
    let mut start = 0;
    if inner.trim().is_empty() {
        return Ok(values);
    }
    for (k, item) in inner.split(',').enumerate() {
        let at = start + (item.len() - item.trim_start().len());
        start += item.len() + 1;
        let t = item.trim();
        let v = match t.strip_prefix('"').and_then(|t| t.strip_suffix('"')) {
            Some(quoted) => number(quoted),
            None if t.starts_with(|c: char| c == '-' || c.is_ascii_digit()) => number(t),
            None => None,
        };
        values.push(v.ok_or_else(|| {
            parse(
                line_at(at),
                format!(
                    "element {k} is {t:?}, not a number (give numbers, or strings such as \"NaN\")"
                ),
            )
        })?);
    }
    Ok(values)
}

/// Reads a file of numbers: a JSON array (of numbers, or of strings such as `"NaN"`), or
/// one number per line (blank lines and lines starting with `#` are skipped, and a
/// trailing `# comment` is dropped). A UTF-8 byte order mark is accepted; a file over
/// [`MAX_EXTERNAL_BYTES`] is refused.
pub fn read_values(path: &Path) -> Result<ExternalValues, ExternalError> {
    let file = path.to_owned();
    let text = read_limited(path, MAX_EXTERNAL_BYTES).map_err(|source| ExternalError::Read {
        file: file.clone(),
        source,
    })?;
    let values = if text.trim_start().starts_with('[') {
        json_array(&text, path)?
    } else {
        text.lines()
            .enumerate()
            .map(|(i, l)| (i, l.split('#').next().unwrap_or("").trim()))
            .filter(|(_, l)| !l.is_empty())
            .map(|(i, l)| {
                number(l).ok_or_else(|| ExternalError::Parse {
                    file: file.clone(),
                    line: i + 1,
                    message: format!("{l:?} is not a number"),
                })
            })
            .collect::<Result<Vec<_>, _>>()?
    };
    if values.is_empty() {
        return Err(ExternalError::Empty { file });
    }
    Ok(ExternalValues { file, values })
}

/// `2^k` as two factors, each representable even when `2^k` is not (|k| ≤ 2 × 1023).
fn pow2(k: i32) -> (f64, f64) {
    let h = k / 2;
    (2f64.powi(h), 2f64.powi(k - h))
}

/// The gate's one-sample test of the values' mean against `expected` at level `alpha`.
///
/// When the magnitudes are extreme (beyond 2^±256), the values and `expected` are first
/// scaled by a power of two (exactly) so that the largest magnitude is about 1: the test is scale invariant, and the accumulator then
/// neither overflows (1e308 values would make the variance `inf` and the test pass
/// vacuously) nor underflows (1e-300 values would give a zero variance and a false
/// failure). The numbers of the report are scaled back. A mean or variance that is still
/// not finite although every value is refuses the test ([`ExternalError::Precision`]).
pub fn check_external(
    values: &ExternalValues,
    expected: f64,
    alpha: f64,
    sensitivity: &Sensitivity,
) -> Result<GateReport, ExternalError> {
    let largest = values
        .values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .chain(std::iter::once(expected))
        .map(f64::abs)
        .fold(0.0f64, f64::max);
    // Scaled only when the magnitudes are extreme: then the gate's reason, which quotes
    // the scaled numbers, says so.
    let k = if largest > 0.0
        && largest.is_finite()
        && !(2f64.powi(-256)..2f64.powi(256)).contains(&largest)
    {
        largest.log2().floor() as i32
    } else {
        0
    };
    let (down_a, down_b) = pow2(-k);
    let (up_a, up_b) = pow2(k);
    let down = |v: f64| v * down_a * down_b;
    let up = |v: f64| v * up_a * up_b;
    let acc: Accumulator = values.values.iter().map(|&v| down(v)).collect();
    if acc.count() >= 2 && !(acc.mean().is_finite() && acc.variance().is_finite()) {
        return Err(ExternalError::Precision {
            file: values.file.clone(),
            message: format!(
                "the mean ({}) or the variance ({}) of {} finite values is not finite",
                acc.mean(),
                acc.variance(),
                acc.count()
            ),
        });
    }
    let est = Estimate {
        estimator: "external estimates".into(),
        sensor: values.file.display().to_string(),
        terms: 1,
        values: vec![acc],
        tails: Vec::new(),
        samples: values.values.len() as u64,
        seconds: 0.0,
        diagnostics: Vec::new(),
        misplaced: 0,
    };
    let mut report = judge(est, &[down(expected)], alpha, sensitivity)?;
    for t in &mut report.tests {
        // An estimate equal to the expected value to rounding gets p = 1 and no interval
        // from the test; the interval is still the mean's t interval.
        if t.ci_low == t.ci_high && t.std_error > 0.0 && t.std_error.is_finite() {
            if let Ok((lo, hi)) = confidence_interval(&acc, 1.0 - t.alpha) {
                (t.ci_low, t.ci_high) = (lo, hi);
            }
        }
        t.estimate = up(t.estimate);
        t.std_error = up(t.std_error);
        t.expected = up(t.expected);
        t.ci_low = up(t.ci_low);
        t.ci_high = up(t.ci_high);
    }
    report.expected = report.expected.iter().map(|&e| up(e)).collect();
    if k != 0 {
        if let Some(r) = &mut report.reason {
            *r += &format!(" (the numbers of this reason are the values × 2^{}, scaled to keep the arithmetic finite)", -k);
        }
    }
    if let Some(est) = &mut report.estimate {
        est.values = vec![values.values.iter().copied().collect()];
    }
    Ok(report)
}
