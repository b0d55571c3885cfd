//! The stress report: each sweep's outcomes read back in the order of its values, per
//! sensor and estimator — the relative bias with its interval, the tail diagnostic `k̂` —
//! and the breaking point of each: the first value whose verdict is not a pass, with the
//! gate's own reason (bias, non-finite samples, heavy tail, too few contributions, …).
//! Formatting only: every number is the job's [`CaseOutcome`].

use super::format::{fmt_number, md_text};
use crate::gate::{CaseOutcome, TailShape, Verdict};
use crate::suite::ResolvedSuite;
use serde::Serialize;
use std::fmt::Write;

/// One sweep of a stress study.
#[derive(Clone, Debug, Serialize)]
pub struct SweepStudy {
    /// The name of the sweep's case (each value's case is `"<name> · <parameter> = v"`).
    pub name: String,
    pub parameter: String,
    /// Whether the values are plotted on a logarithmic axis.
    pub logarithmic: bool,
    pub values: Vec<f64>,
    /// The cases of the values, in order.
    pub cases: Vec<String>,
    /// One per sensor and estimator of the case.
    pub series: Vec<SweepSeries>,
}

/// One estimator on one sensor across a sweep's values.
#[derive(Clone, Debug, Serialize)]
pub struct SweepSeries {
    pub sensor: String,
    pub sensor_index: usize,
    pub estimator: String,
    pub planted: bool,
    /// In the sweep's order; values whose case did not run are missing.
    pub points: Vec<StressPoint>,
    /// The first value whose verdict is not a pass; `None`: a pass at every value run.
    pub breaking: Option<BreakingPoint>,
}

/// One job of a sweep: where the estimate lies relative to what it should be.
#[derive(Clone, Debug, Serialize)]
pub struct StressPoint {
    pub value: f64,
    pub verdict: Verdict,
    /// `estimate/expected − 1`, with the confidence interval's ends on the same scale
    /// (`None` where the expected value is 0 or nothing was estimated).
    pub relative_bias: Option<f64>,
    pub bias_low: Option<f64>,
    pub bias_high: Option<f64>,
    pub tail: Option<TailShape>,
    pub non_finite: u64,
    pub samples: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

/// Why a verdict stopped being a pass, read from the gate's outcome.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BreakReason {
    /// A rejection stood: the estimate is off.
    Bias,
    /// Samples came out NaN or ±∞.
    NonFinite,
    /// Contributions went to measurements that do not exist.
    Misplaced,
    /// The tail diagnostic says the variance (or the mean) is infinite.
    HeavyTail,
    /// Too few non-zero samples for the normal approximation.
    FewContributions,
    /// Too skewed for the samples taken.
    Skewed,
    /// Nothing rejected, but too little power to claim a pass.
    Underpowered,
    /// The estimator does not apply.
    NotApplicable,
    /// Inconclusive for another reason (the gate's reason says which).
    Other,
}

impl BreakReason {
    /// The class of a non-pass `outcome`: its verdict and counts first, then the gate's
    /// reason, whose clauses name the test it could not make.
    pub fn of(o: &CaseOutcome) -> Self {
        let reason = o.reason.as_deref().unwrap_or("");
        match o.verdict {
            Verdict::NotApplicable => BreakReason::NotApplicable,
            Verdict::Fail if o.non_finite > 0 => BreakReason::NonFinite,
            Verdict::Fail if o.misplaced > 0 => BreakReason::Misplaced,
            Verdict::Fail => BreakReason::Bias,
            Verdict::Pass => BreakReason::Other,
            Verdict::Inconclusive => {
                if reason.contains("tail index") || reason.contains("variance is infinite") {
                    BreakReason::HeavyTail
                } else if reason.contains("contributed (non-zero)") {
                    BreakReason::FewContributions
                } else if reason.contains("skewness") {
                    BreakReason::Skewed
                } else if reason.contains("the test had") {
                    BreakReason::Underpowered
                } else {
                    BreakReason::Other
                }
            }
        }
    }

    pub fn text(self) -> &'static str {
        match self {
            BreakReason::Bias => "bias",
            BreakReason::NonFinite => "non-finite samples",
            BreakReason::Misplaced => "misplaced contributions",
            BreakReason::HeavyTail => "heavy tail",
            BreakReason::FewContributions => "too few contributions",
            BreakReason::Skewed => "too skewed",
            BreakReason::Underpowered => "too little power",
            BreakReason::NotApplicable => "not applicable",
            BreakReason::Other => "inconclusive",
        }
    }
}

/// Where a series stops passing.
#[derive(Clone, Debug, Serialize)]
pub struct BreakingPoint {
    pub value: f64,
    pub verdict: Verdict,
    pub why: BreakReason,
    /// Whether it fails already at the sweep's first value.
    pub from_start: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

impl StressPoint {
    fn of(value: f64, o: &CaseOutcome) -> Self {
        let rel = |x: Option<f64>| {
            x.filter(|_| o.expected != 0.0 && o.expected.is_finite())
                .map(|x| x / o.expected - 1.0)
                .filter(|r| r.is_finite())
        };
        StressPoint {
            value,
            verdict: o.verdict,
            relative_bias: rel(o.estimate),
            bias_low: rel(o.ci_low),
            bias_high: rel(o.ci_high),
            tail: o.tail,
            non_finite: o.non_finite,
            samples: o.samples,
            reason: o.reason.clone(),
        }
    }

    /// The figure behind a verdict: the bias with its interval, the tail, the counts.
    pub fn figure(&self) -> String {
        let mut parts = Vec::new();
        if let (Some(b), Some(lo), Some(hi)) = (self.relative_bias, self.bias_low, self.bias_high) {
            parts.push(format!("bias {b:+.2e} [{lo:+.2e}, {hi:+.2e}]"));
        }
        if let Some(t) = self.tail {
            parts.push(format!("k̂ = {:.2} ± {:.2}", t.k, t.std_error));
        }
        if self.non_finite > 0 {
            parts.push(format!("{} non-finite", self.non_finite));
        }
        parts.push(format!("N = {}", fmt_number(Some(self.samples as f64), 2)));
        parts.join("; ")
    }
}

/// The sweeps of `suite`, read from `outcomes` (those of cases that did not run are left
/// out).
pub fn studies(suite: &ResolvedSuite, outcomes: &[CaseOutcome]) -> Vec<SweepStudy> {
    let spec = &suite.suite;
    spec.sweeps
        .iter()
        .enumerate()
        .map(|(i, sweep)| {
            let points = spec.sweep_points(i);
            let mut series: Vec<SweepSeries> = Vec::new();
            for (_, p) in &points {
                for o in outcomes.iter().filter(|o| o.case == p.case.name) {
                    let at = match series.iter().position(|s| {
                        s.sensor_index == o.sensor_index && s.estimator == o.estimator
                    }) {
                        Some(k) => k,
                        None => {
                            series.push(SweepSeries {
                                sensor: o.sensor.clone(),
                                sensor_index: o.sensor_index,
                                estimator: o.estimator.clone(),
                                planted: o.planted,
                                points: Vec::new(),
                                breaking: None,
                            });
                            series.len() - 1
                        }
                    };
                    let s = &mut series[at];
                    s.points.push(StressPoint::of(p.value, o));
                    if s.breaking.is_none() && o.verdict != Verdict::Pass {
                        s.breaking = Some(BreakingPoint {
                            value: p.value,
                            verdict: o.verdict,
                            why: BreakReason::of(o),
                            from_start: s.points.len() == 1,
                            reason: o.reason.clone(),
                        });
                    }
                }
            }
            // An estimator that never applies has no breaking point to report.
            series.retain(|s| s.points.iter().any(|p| p.verdict != Verdict::NotApplicable));
            SweepStudy {
                name: sweep.case.name.clone(),
                parameter: sweep.parameter.clone(),
                logarithmic: sweep.values.logarithmic(),
                values: points.iter().map(|(_, p)| p.value).collect(),
                cases: points.iter().map(|(_, p)| p.case.name.clone()).collect(),
                series,
            }
        })
        .collect()
}

fn verdict_text(v: Verdict) -> &'static str {
    match v {
        Verdict::Pass => "pass",
        Verdict::Fail => "**FAIL**",
        Verdict::Inconclusive => "*inconclusive*",
        Verdict::NotApplicable => "n/a",
    }
}

/// Shortens a gate's reason for a table cell (the full text is in `report.json`).
fn short(reason: &str) -> String {
    const MAX: usize = 240;
    if reason.chars().count() <= MAX {
        md_text(reason)
    } else {
        let cut: String = reason.chars().take(MAX).collect();
        format!("{}…", md_text(&cut))
    }
}

/// `stress.md`: per sweep, its plots and every series' verdicts; then the table of
/// breaking points. `plots` names each sweep's plot files (bias, tail) per sensor.
pub fn markdown(studies: &[SweepStudy], plots: &[Vec<String>]) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# Stress study\n");
    let _ = writeln!(
        md,
        "Each sweep runs one case at each value of a parameter. The breaking point of an estimator on a sensor is the first value, in the sweep's order, whose verdict is not a pass; its reason is the gate's. Relative bias is `estimate/expected − 1` with the ends of the 1 − α interval.\n"
    );
    let _ = writeln!(md, "## Breaking points\n");
    let _ = writeln!(
        md,
        "| sweep | sensor | estimator | breaks at | verdict | why | figure there | last pass |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
    for st in studies {
        for s in &st.series {
            let last_pass = s
                .points
                .iter()
                .take_while(|p| p.verdict == Verdict::Pass)
                .last()
                .map_or("—".to_string(), |p| format!("{:e}", p.value));
            let (at, verdict, why, figure) = match &s.breaking {
                None => (
                    "none".into(),
                    "pass at every value".into(),
                    "—".into(),
                    "—".into(),
                ),
                Some(b) => {
                    let p = s.points.iter().find(|p| p.value == b.value);
                    (
                        format!(
                            "{} = {:e}{}",
                            st.parameter,
                            b.value,
                            if b.from_start { " (first value)" } else { "" }
                        ),
                        verdict_text(b.verdict).to_string(),
                        b.why.text().to_string(),
                        p.map_or("—".into(), |p| md_text(&p.figure())),
                    )
                }
            };
            let _ = writeln!(
                md,
                "| {} | {}[{}] | `{}`{} | {at} | {verdict} | {why} | {figure} | {last_pass} |",
                md_text(&st.name),
                s.sensor,
                s.sensor_index,
                s.estimator,
                if s.planted { " (planted)" } else { "" },
            );
        }
    }
    for (i, st) in studies.iter().enumerate() {
        let _ = writeln!(
            md,
            "\n## {} — against {}\n",
            md_text(&st.name),
            md_text(&st.parameter)
        );
        for f in plots.get(i).into_iter().flatten() {
            let _ = writeln!(md, "![{f}]({f})\n");
        }
        let _ = write!(md, "| sensor | estimator |");
        for v in &st.values {
            let _ = write!(md, " {v:e} |");
        }
        let _ = writeln!(md);
        let _ = write!(md, "|---|---|");
        for _ in &st.values {
            let _ = write!(md, "---|");
        }
        let _ = writeln!(md);
        for s in &st.series {
            let _ = write!(
                md,
                "| {}[{}] | `{}` |",
                s.sensor, s.sensor_index, s.estimator
            );
            for v in &st.values {
                let cell = s.points.iter().find(|p| p.value == *v).map_or(
                    "not run".to_string(),
                    |p| match (p.verdict, p.relative_bias) {
                        (Verdict::NotApplicable, _) => "n/a".into(),
                        (verdict, Some(b)) => format!("{} {b:+.1e}", verdict_text(verdict)),
                        (verdict, None) => verdict_text(verdict).into(),
                    },
                );
                let _ = write!(md, " {cell} |");
            }
            let _ = writeln!(md);
        }
        let reasons: Vec<&SweepSeries> =
            st.series.iter().filter(|s| s.breaking.is_some()).collect();
        if !reasons.is_empty() {
            let _ = writeln!(md, "\nThe gate's reasons at the breaking points:\n");
            for s in reasons {
                let b = s.breaking.as_ref().expect("filtered");
                let _ = writeln!(
                    md,
                    "- {}[{}] `{}` at {:e}: {}",
                    s.sensor,
                    s.sensor_index,
                    s.estimator,
                    b.value,
                    short(b.reason.as_deref().unwrap_or("(no reason given)"))
                );
            }
        }
    }
    md
}
