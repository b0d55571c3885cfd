//! The summary table printed at the end of a run.

use super::format::{fmt_number, fmt_resolution, plain_text};
use super::Report;
use crate::gate::Verdict;
use std::fmt::Write;

fn clip(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_owned()
    } else {
        let mut t: String = s.chars().take(n - 1).collect();
        t.push('…');
        t
    }
}

pub fn table(report: &Report) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<30} {:<18} {:<22} {:>26} {:>12} {:>10} {:>10}  verdict",
        "case",
        "sensor",
        "estimator",
        "estimate ± CI half-width",
        "expected",
        "p-value",
        "resolution"
    );
    for c in &report.cases {
        let est = match (c.estimate, c.ci_low, c.ci_high) {
            (Some(e), Some(lo), Some(hi)) => format!(
                "{} ± {}",
                fmt_number(Some(e), 7),
                fmt_number(Some(0.5 * (hi - lo)), 2)
            ),
            (e, _, _) => fmt_number(e, 7),
        };
        let p = match c.verdict {
            Verdict::NotApplicable => "—".into(),
            _ => format!("{:.2e}", c.p_value),
        };
        let verdict = c.verdict.label();
        let _ = writeln!(
            out,
            "{:<30} {:<18} {:<22} {:>26} {:>12} {:>10} {:>10}  {verdict}",
            clip(&plain_text(&c.case), 30),
            clip(&format!("{}[{}]", c.sensor, c.sensor_index), 18),
            clip(&c.estimator, 22),
            est,
            fmt_number(Some(c.expected), 7),
            p,
            fmt_resolution(c.power.as_ref())
        );
        if matches!(c.verdict, Verdict::Fail | Verdict::Inconclusive) {
            if let Some(r) = &c.reason {
                let _ = writeln!(out, "    {}", plain_text(r));
            }
        }
    }
    let _ = writeln!(
        out,
        "± is the half-width of the 1 − α confidence interval of each row's α (the interval a reason quotes as CI); resolution is the smallest relative bias the test rejects with the power asked for"
    );
    let t = &report.tally;
    let f = &report.family;
    let _ = writeln!(
        out,
        "run: a correct build fails some job with probability {:.2e} ({} over {} tested jobs{})",
        f.family_wise,
        if f.correction == "none" {
            "each job at its case's α, 1 − Π(1 − αᵢ)".to_string()
        } else {
            format!("{} correction", f.correction)
        },
        f.jobs,
        if f.correction == "none" {
            "; --family-alpha holds it at one α"
        } else {
            ""
        }
    );
    let _ = writeln!(
        out,
        "{} passed, {} failed, {} inconclusive, {} not applicable{}{}",
        t.pass,
        t.fail,
        t.inconclusive,
        t.not_applicable,
        if t.not_run > 0 {
            format!(", {} not run", t.not_run)
        } else {
            String::new()
        },
        if report.partial {
            " (partial: interrupted)"
        } else {
            ""
        }
    );
    out
}
