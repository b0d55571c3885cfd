//! What a component check found: one [`Check`] per property, the chi-square cases of the
//! grid, and the pictures written, with the verdicts in words.

use super::Verdict;
use crate::stats::{holm_bonferroni, Chi2Report};
use serde::Serialize;
use std::fmt;
use std::path::PathBuf;

/// The properties checked (a closed set).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CheckKind {
    /// Pearson's chi-square of the samples against the pdf.
    ChiSquare,
    /// `∫ pdf = 1` over the support, by quadrature.
    Normalisation,
    /// The pdf returned with a sample against `pdf()` there.
    PdfConsistency,
    /// A BSDF sample's value against `f_s` of its pair (the weight's third leg).
    SampleValue,
    /// `ρ(ωi) ≤ 1` and `albedo()` against its quadrature.
    Energy,
    /// `f_s(ωi → ωo) = f_s(ωo → ωi)`.
    Reciprocity,
    /// `⟨K f, g⟩ = ⟨f, K* g⟩` between the two transport modes.
    Adjointness,
}

impl CheckKind {
    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            CheckKind::ChiSquare => "chi-square",
            CheckKind::Normalisation => "normalisation",
            CheckKind::PdfConsistency => "pdf consistency",
            CheckKind::SampleValue => "sample value",
            CheckKind::Energy => "energy",
            CheckKind::Reciprocity => "reciprocity",
            CheckKind::Adjointness => "adjointness",
        }
    }
}

/// The outcome of one property's check.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    pub kind: CheckKind,
    pub verdict: Verdict,
    /// What was found, in words (the worst cell or direction on failure).
    pub detail: String,
    /// The family's smallest Holm-adjusted p-value, for a statistical check.
    pub p_value: Option<f64>,
    /// The family-wise level of a statistical check.
    pub alpha: Option<f64>,
    /// The measured figure: `∫ pdf`, the worst relative mismatch, the largest albedo.
    pub figure: Option<f64>,
}

impl fmt::Display for Check {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.kind.name(), self.verdict, self.detail)
    }
}

/// One chi-square test of the grid: a sampler, or a BSDF for one given direction and mode.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ChiSquareCase {
    /// Which case, e.g. `given ωo (θ 45°, φ 0°), radiance`.
    pub label: String,
    pub verdict: Verdict,
    /// The test, when it could run.
    pub report: Option<Chi2Report>,
    /// Holm-adjusted p-value in the component's family (1 when untested).
    pub adjusted_p: f64,
    /// Why it could not be tested, or why it failed without a p-value.
    pub reason: Option<String>,
    /// Draws for which the sampler returned no value.
    pub declined: usize,
}

/// A chi-square case before the family's adjustment.
pub(crate) enum RawCase {
    Tested(Chi2Report),
    /// Cannot be tested; `fail` when that is itself a defect.
    Untestable {
        reason: String,
        fail: bool,
    },
}

/// Everything a component check found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComponentReport {
    /// The component's name.
    pub component: String,
    pub checks: Vec<Check>,
    /// The chi-square cases of the grid, in grid order.
    pub chi_square: Vec<ChiSquareCase>,
    /// SVG pictures written.
    pub pictures: Vec<PathBuf>,
}

impl ComponentReport {
    /// `Fail` if any check failed; else `Inconclusive` if any was; else `Pass` if any
    /// passed; else `NotApplicable`.
    pub fn verdict(&self) -> Verdict {
        let has = |v: Verdict| self.checks.iter().any(|c| c.verdict == v);
        if has(Verdict::Fail) {
            Verdict::Fail
        } else if has(Verdict::Inconclusive) {
            Verdict::Inconclusive
        } else if has(Verdict::Pass) {
            Verdict::Pass
        } else {
            Verdict::NotApplicable
        }
    }

    pub fn passed(&self) -> bool {
        self.verdict() == Verdict::Pass
    }

    /// The check of `kind`, if it ran.
    pub fn check(&self, kind: CheckKind) -> Option<&Check> {
        self.checks.iter().find(|c| c.kind == kind)
    }

    /// The file stem of this component's picture and report: its name in lower-case ASCII
    /// words joined by `-`.
    pub fn file_stem(&self) -> String {
        super::picture::slug(&self.component)
    }

    /// The verdict of the check of `kind` (`NotApplicable` when it did not run).
    pub fn verdict_of(&self, kind: CheckKind) -> Verdict {
        self.check(kind)
            .map_or(Verdict::NotApplicable, |c| c.verdict)
    }
}

impl fmt::Display for ComponentReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.component, self.verdict())?;
        for c in &self.checks {
            write!(f, "\n  {c}")?;
        }
        for p in &self.pictures {
            write!(f, "\n  picture: {}", p.display())?;
        }
        Ok(())
    }
}

/// A picture's title: the component, its verdict and the checks that failed.
pub(crate) fn picture_title(name: &str, checks: &[Check]) -> String {
    let failed: Vec<&str> = checks
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| c.kind.name())
        .collect();
    if failed.is_empty() {
        format!("{name}: no check failed")
    } else {
        format!("{name}: FAIL ({})", failed.join(", "))
    }
}

/// Holm over `p` at `alpha`; the adjusted p-values (empty in, empty out).
pub(crate) fn holm_adjusted(p: &[f64], alpha: f64) -> Vec<f64> {
    if p.is_empty() {
        return Vec::new();
    }
    match holm_bonferroni(p, alpha) {
        Ok(h) => h.adjusted,
        // p-values come from the chi-square and t tails, always in [0, 1].
        Err(_) => vec![0.0; p.len()],
    }
}

/// The chi-square cases with their verdicts, from the raw cases and the adjusted
/// p-values of the tested ones (in order).
pub(crate) fn adjudicate(
    raw: Vec<(String, RawCase, usize)>,
    adjusted: &[f64],
    alpha: f64,
) -> Vec<ChiSquareCase> {
    let mut next = adjusted.iter();
    raw.into_iter()
        .map(|(label, case, declined)| match case {
            RawCase::Tested(report) => {
                let adjusted_p = *next.next().unwrap_or(&1.0);
                let certain = report.outside_domain > 0 || report.zero_expected_hit.is_some();
                let verdict = if certain || adjusted_p <= alpha {
                    Verdict::Fail
                } else {
                    Verdict::Pass
                };
                ChiSquareCase {
                    label,
                    verdict,
                    report: Some(report),
                    adjusted_p,
                    reason: None,
                    declined,
                }
            }
            RawCase::Untestable { reason, fail } => ChiSquareCase {
                label,
                verdict: if fail {
                    Verdict::Fail
                } else {
                    Verdict::Inconclusive
                },
                report: None,
                adjusted_p: 1.0,
                reason: Some(reason),
                declined,
            },
        })
        .collect()
}

/// The chi-square [`Check`] of a family of cases.
pub(crate) fn chi_square_check(cases: &[ChiSquareCase], alpha: f64, family: usize) -> Check {
    let failed: Vec<&ChiSquareCase> = cases
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .collect();
    let smallest = cases.iter().map(|c| c.adjusted_p).fold(1.0, f64::min);
    let level = format!(
        "α = {alpha:e} family-wise over {family} test{} (Holm)",
        if family == 1 { "" } else { "s" }
    );
    let (verdict, detail) = if let Some(worst) = failed
        .iter()
        .min_by(|a, b| a.adjusted_p.total_cmp(&b.adjusted_p))
    {
        (
            Verdict::Fail,
            format!(
                "{} of {} cases rejected at {level}; worst: {}",
                failed.len(),
                cases.len(),
                describe_failure(worst)
            ),
        )
    } else if let Some(c) = cases.iter().find(|c| c.verdict == Verdict::Inconclusive) {
        (
            Verdict::Inconclusive,
            format!(
                "{}: {}",
                c.label,
                c.reason.as_deref().unwrap_or("could not be tested")
            ),
        )
    } else {
        (
            Verdict::Pass,
            format!(
                "{} case{} consistent with the pdf; smallest adjusted p = {smallest:.3e} > {level}",
                cases.len(),
                if cases.len() == 1 { "" } else { "s" }
            ),
        )
    };
    Check {
        kind: CheckKind::ChiSquare,
        verdict,
        detail,
        p_value: Some(smallest),
        alpha: Some(alpha),
        figure: None,
    }
}

/// A failing case in words: its statistic and its worst cell with the standardised
/// residual.
fn describe_failure(c: &ChiSquareCase) -> String {
    let Some(r) = &c.report else {
        return format!("{}: {}", c.label, c.reason.as_deref().unwrap_or("failed"));
    };
    let mut s = format!(
        "{}: X² = {:.1} with {} dof, p = {:.2e} (adjusted {:.2e})",
        c.label, r.statistic, r.dof, r.p_value, c.adjusted_p
    );
    if r.outside_domain > 0 {
        s.push_str(&format!(
            "; {} samples outside the domain or NaN",
            r.outside_domain
        ));
    }
    if let Some(z) = &r.zero_expected_hit {
        s.push_str(&format!("; samples where the pdf is 0: {z}"));
    }
    if let Some(w) = r.worst_cells.first() {
        let z = (w.observed - w.expected) / w.expected.sqrt();
        s.push_str(&format!(
            "; worst cell q₀ ∈ [{:.4}, {:.4}], q₁ ∈ [{:.4}, {:.4}]: observed {}, expected {:.1}, residual (O − E)/√E = {z:+.1}",
            w.x[0], w.x[1], w.y[0], w.y[1], w.observed, w.expected
        ));
    }
    if (r.pdf_integral - 1.0).abs() > 1e-3 {
        s.push_str(&format!(
            "; the pdf integrates to {:.6} over the histogram",
            r.pdf_integral
        ));
    }
    if c.declined > 0 {
        s.push_str(&format!("; {} draws gave no value", c.declined));
    }
    s
}
