//! `furnace check`: the gate's one-sample test on estimates made elsewhere.

use super::{bad_input, exit_status, Inconclusive};
use crate::gate::Sensitivity;
use crate::gate::Verdict;
use crate::suite::{check_external, read_values};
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
        Err(e) => return bad_input(format!("{}: {e}", file.display())),
    };
    println!("verdict: {}", report.verdict);
    println!("p-value: {:.6e}", report.p_value);
    if let Some(t) = report.tests.first() {
        println!(
            "estimate: {} ± {} (standard error), n = {}{}",
            t.estimate,
            t.std_error,
            t.count,
            if t.non_finite > 0 {
                format!(", {} non-finite", t.non_finite)
            } else {
                String::new()
            }
        );
        println!(
            "interval: [{}, {}] at level {}",
            t.ci_low,
            t.ci_high,
            1.0 - alpha
        );
        println!("expected: {expected}");
    }
    if let Some(p) = &report.power {
        println!("{p}");
    }
    if let Some(r) = &report.reason {
        println!("reason: {r}");
    }
    exit_status(
        report.verdict == Verdict::Fail,
        report.verdict == Verdict::Inconclusive,
        inconclusive,
    )
}
