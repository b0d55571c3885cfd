//! `furnace check`: the gate's one-sample test on estimates made elsewhere.

use super::{bad_input, exit_status, print_out, Inconclusive};
use crate::gate::Sensitivity;
use crate::gate::Verdict;
use crate::suite::{check_external, read_values, ExternalError};
use std::path::Path;
use std::process::ExitCode;

pub fn check(
    expected: f64,
    file: &Path,
    alpha: f64,
    sensitivity: Sensitivity,
    inconclusive: Inconclusive,
) -> ExitCode {
    if !expected.is_finite() {
        return bad_input(format!("--expected {expected}: it must be a finite number"));
    }
    if !(alpha > 0.0 && alpha < 1.0) {
        return bad_input(format!("--alpha {alpha} is outside (0, 1)"));
    }
    for (flag, v) in [
        ("--bias", sensitivity.relative_bias),
        ("--power", sensitivity.power),
    ] {
        if !(v > 0.0 && v < 1.0) {
            return bad_input(format!("{flag} {v} is outside (0, 1)"));
        }
    }
    let values = match read_values(file) {
        Ok(v) => v,
        Err(e) => return bad_input(e),
    };
    let report = match check_external(&values, expected, alpha, &sensitivity) {
        Ok(r) => r,
        Err(e @ ExternalError::Gate(_)) => return bad_input(format!("{}: {e}", file.display())),
        Err(e) => return bad_input(e),
    };
    let mut out = format!("verdict: {}\n", report.verdict);
    let non_finite = values.values.iter().filter(|v| !v.is_finite()).count();
    if non_finite > 0 {
        out += &format!(
            "p-value: none (the {non_finite} non-finite values fail the test whatever the finite ones say)\n"
        );
    } else {
        out += &format!("p-value: {:.6e}\n", report.p_value);
    }
    if let Some(t) = report.tests.first() {
        out += &format!(
            "estimate: {} ± {} (standard error), n = {}{}\n",
            num(t.estimate),
            num(t.std_error),
            t.count,
            if t.non_finite > 0 {
                format!(", {} non-finite", t.non_finite)
            } else {
                String::new()
            }
        );
        out += &format!(
            "interval: [{}, {}] at level {}\n",
            num(t.ci_low),
            num(t.ci_high),
            1.0 - alpha
        );
        out += &format!("expected: {}\n", num(expected));
    }
    if let Some(p) = &report.power {
        out += &format!("{p}\n");
    }
    if let Some(r) = &report.reason {
        out += &format!("reason: {r}\n");
    }
    print_out(&out);
    exit_status(
        report.verdict == Verdict::Fail,
        report.verdict == Verdict::Inconclusive,
        inconclusive,
    )
}

/// A number as its shortest round-trip decimal, in scientific notation when it is huge
/// or tiny (never 300 digits).
pub(crate) fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}
