//! Typed errors for bad input to the tests, and the number formatting their reports share.

use super::dist::DistError;
use thiserror::Error;

/// Bad input to a statistical test or fit.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StatsError {
    /// Significance level not in (0, 1) (or NaN).
    #[error("significance level α = {0} must be in (0, 1)")]
    Alpha(f64),
    /// Confidence level not in (0, 1) (or NaN).
    #[error("confidence level {0} must be in (0, 1)")]
    Level(f64),
    /// Not enough finite samples for the statistic.
    #[error("need at least {needed} finite samples, got {got}")]
    TooFewSamples {
        /// Samples required.
        needed: u64,
        /// Samples given.
        got: u64,
    },
    /// A value that must be finite is not.
    #[error("{what} must be finite, got {value}")]
    NotFinite {
        /// Which input.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A value that must be positive is not.
    #[error("{what} must be > 0, got {value}")]
    NotPositive {
        /// Which input.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A parameter outside its allowed range.
    #[error("{what} = {value} is out of range: allowed {range}")]
    OutOfRange {
        /// Which input.
        what: &'static str,
        /// The offending value.
        value: f64,
        /// The allowed range, e.g. "(0, 1)".
        range: &'static str,
    },
    /// Inputs that must have equal lengths do not.
    #[error("mismatched lengths: {0} vs {1}")]
    LengthMismatch(usize, usize),
    /// A probability outside [0, 1] (or NaN) in the input.
    #[error("p-value {value} at index {index} is not in [0, 1]")]
    PValue {
        /// Position in the input.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The fit is degenerate (e.g. all abscissae equal).
    #[error("degenerate input: {0}")]
    Degenerate(&'static str),
    /// A distribution function rejected its arguments.
    #[error(transparent)]
    Dist(#[from] DistError),
}

pub(crate) fn check_alpha(alpha: f64) -> Result<(), StatsError> {
    if alpha > 0.0 && alpha < 1.0 {
        Ok(())
    } else {
        Err(StatsError::Alpha(alpha))
    }
}

/// `x` with `digits` significant digits, switching to exponent form outside [1e-3, 1e6).
pub(crate) fn sig(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let mag = x.abs().log10().floor() as i32;
    if (-3..6).contains(&mag) {
        let decimals = (digits as i32 - 1 - mag).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        let s = format!("{:.*e}", digits.saturating_sub(1), x);
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    }
}

/// A confidence level as a percentage, e.g. 0.9999 → "99.99%".
pub(crate) fn percent(level: f64) -> String {
    let s = format!("{:.6}", 100.0 * level);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    format!("{s}%")
}

/// The end of a test's explanation: the p-value against α, non-finite samples, verdict.
pub(crate) struct Verdict {
    pub p_value: f64,
    pub alpha: f64,
    pub non_finite: u64,
    pub passed: bool,
    pub pass: &'static str,
    pub fail: &'static str,
}

pub(crate) fn write_verdict(f: &mut std::fmt::Formatter<'_>, v: Verdict) -> std::fmt::Result {
    let cmp = if v.p_value < v.alpha { "<" } else { "≥" };
    write!(
        f,
        ", p = {} {cmp} α = {}",
        sig(v.p_value, 2),
        sig(v.alpha, 2)
    )?;
    if v.non_finite > 0 {
        write!(
            f,
            "; {} non-finite samples (NaN/inf) were produced",
            v.non_finite
        )?;
    }
    if v.passed {
        write!(f, ": {}", v.pass)
    } else if v.non_finite > 0 {
        write!(f, ": FAIL (non-finite values)")
    } else {
        write!(f, ": {}", v.fail)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formatting() {
        assert_eq!(sig(1.234567, 5), "1.2346");
        assert_eq!(sig(2.3e-5, 2), "2.3e-5");
        assert_eq!(sig(1e-4, 2), "1e-4");
        assert_eq!(sig(1234.5678, 3), "1235");
        assert_eq!(percent(0.9999), "99.99%");
        assert_eq!(percent(0.95), "95%");
        assert!(check_alpha(f64::NAN).is_err());
        assert!(check_alpha(1.0).is_err());
        assert!(check_alpha(1e-4).is_ok());
    }
}
