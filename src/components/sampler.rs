//! [`SamplerCheck`]: a sampler ([`Warp`], or closures through [`sampler_from_fns`])
//! against its pdf, three ways: Pearson's chi-square of its samples on a [`Domain`],
//! `∫ pdf = 1` over the support by composite Gauss–Legendre quadrature, and the pdf
//! returned with each sample against `pdf()` there (Mitsuba 0.6's `testcase_chisquare`).
//!
//! ```text
//! SamplerCheck::new("my cosine sampler", Domain::hemisphere(DVec3::Z)).assert(&sampler)
//! ```
//!
//! A sampler that returns no value for some `u` has a sub-probability density (a declined
//! draw contributes 0 to an estimate `f/p`): the expected counts are `N ∫_cell pdf` over
//! all `N` draws, the declined draws are one more bin of expected count `N (1 − ∫ pdf)`,
//! and `∫ pdf = 1` is then not applicable.

use super::driver::{
    allow_sub_probability, consistency_check, normalisation_check, pdf_in_q, pdf_integral, run_case,
};
use super::picture::{self, Row};
use super::report::{adjudicate, chi_square_check, holm_adjusted, RawCase};
use super::{
    check_alpha, check_count, check_tolerance, stream_seed, CheckKind, ComponentError,
    ComponentReport, Domain, Histogram, Pictures, Verdict,
};
use crate::space::sample::{Sampled, Warp};
use crate::space::Measure;
use glam::{DVec2, DVec3};
use std::path::{Path, PathBuf};

/// A sampler made of closures: `sample(u) → (value, pdf)` (or `None`) and `pdf(value)`,
/// densities in `measure`.
pub struct FnSampler<S, P> {
    measure: Measure,
    sample: S,
    pdf: P,
}

/// Wraps closures as a [`Warp`] for [`SamplerCheck`].
pub fn sampler_from_fns<S, P>(measure: Measure, sample: S, pdf: P) -> FnSampler<S, P>
where
    S: Fn(DVec2) -> Option<(DVec3, f64)>,
    P: Fn(&DVec3) -> f64,
{
    FnSampler {
        measure,
        sample,
        pdf,
    }
}

impl<S, P> Warp for FnSampler<S, P>
where
    S: Fn(DVec2) -> Option<(DVec3, f64)>,
    P: Fn(&DVec3) -> f64,
{
    type Value = DVec3;
    fn measure(&self) -> Measure {
        self.measure
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        (self.sample)(u).map(|(value, pdf)| Sampled { value, pdf })
    }
    fn pdf(&self, value: &DVec3) -> f64 {
        (self.pdf)(value)
    }
}

/// Checks of a sampler under construction. Defaults: 200 000 chi-square samples at
/// α = 1e-4, seed `0xC0FFEE`, 10 000 draws for pdf consistency (relative tolerance 1e-9),
/// normalisation to 1e-9, no pictures.
#[derive(Clone, Debug)]
pub struct SamplerCheck {
    name: String,
    domain: Domain,
    samples: usize,
    alpha: f64,
    seed: u64,
    consistency_draws: usize,
    pdf_tolerance: f64,
    normalisation_tolerance: f64,
    pictures: Pictures,
    kinds: Vec<CheckKind>,
}

impl SamplerCheck {
    pub fn new(name: impl Into<String>, domain: Domain) -> Self {
        Self {
            name: name.into(),
            domain,
            samples: 200_000,
            alpha: 1e-4,
            seed: 0xC0FFEE,
            consistency_draws: 10_000,
            pdf_tolerance: 1e-9,
            normalisation_tolerance: 1e-9,
            pictures: Pictures::Never,
            kinds: vec![
                CheckKind::ChiSquare,
                CheckKind::Normalisation,
                CheckKind::PdfConsistency,
            ],
        }
    }
    /// Samples drawn for the chi-square test.
    pub fn samples(mut self, n: usize) -> Self {
        self.samples = n;
        self
    }
    /// The probability that a correct sampler fails the chi-square test.
    pub fn alpha(mut self, alpha: f64) -> Self {
        self.alpha = alpha;
        self
    }
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    /// Draws compared for pdf consistency.
    pub fn consistency_draws(mut self, n: usize) -> Self {
        self.consistency_draws = n;
        self
    }
    /// Relative tolerance of the returned pdf against `pdf()`.
    pub fn pdf_tolerance(mut self, t: f64) -> Self {
        self.pdf_tolerance = t;
        self
    }
    /// Tolerance of `|∫ pdf − 1|` (the quadrature's accuracy for the density at hand).
    pub fn normalisation_tolerance(mut self, t: f64) -> Self {
        self.normalisation_tolerance = t;
        self
    }
    pub fn pictures(mut self, pictures: Pictures) -> Self {
        self.pictures = pictures;
        self
    }
    /// Runs only these checks (all three by default).
    pub fn only(mut self, kinds: &[CheckKind]) -> Self {
        self.kinds = kinds.to_vec();
        self
    }

    fn validate(&self, measure: Measure) -> Result<(), ComponentError> {
        check_alpha(self.alpha)?;
        check_count("samples", self.samples, 1, "[1, 2³²]")?;
        check_count("consistency_draws", self.consistency_draws, 1, "[1, 2³²]")?;
        check_tolerance("pdf_tolerance", self.pdf_tolerance)?;
        check_tolerance("normalisation_tolerance", self.normalisation_tolerance)?;
        self.domain.accepts(measure)
    }

    /// Runs the checks on `warp`.
    pub fn check<W: Warp<Value = DVec3> + ?Sized>(
        &self,
        warp: &W,
    ) -> Result<ComponentReport, ComponentError> {
        self.validate(warp.measure())?;
        let mut checks = Vec::new();
        let mut chi_square = Vec::new();
        let mut pictures = Vec::new();
        let mut drawn = None;
        for kind in &self.kinds {
            match kind {
                CheckKind::ChiSquare => {
                    let run = run_case(warp, &self.domain, self.samples, self.seed, self.alpha);
                    let adjusted = match &run.raw {
                        RawCase::Tested(r) => holm_adjusted(&[r.p_value], self.alpha),
                        RawCase::Untestable { .. } => Vec::new(),
                    };
                    let cases = adjudicate(
                        vec![(self.name.clone(), run.raw, run.declined)],
                        &adjusted,
                        self.alpha,
                    );
                    checks.push(chi_square_check(&cases, self.alpha, 1));
                    drawn = Some(run.coordinates);
                    chi_square = cases;
                }
                CheckKind::Normalisation => checks.push(normalisation_check(
                    pdf_integral(warp, &self.domain),
                    self.normalisation_tolerance,
                    "the support",
                )),
                CheckKind::PdfConsistency => checks.push(consistency_check(
                    warp,
                    self.consistency_draws,
                    stream_seed(self.seed, 1),
                    self.pdf_tolerance,
                )),
                _ => {}
            }
        }
        if let (Some(case), Some(norm)) = (
            chi_square.first(),
            checks
                .iter_mut()
                .find(|c| c.kind == CheckKind::Normalisation),
        ) {
            allow_sub_probability(norm, case.declined, self.samples);
        }
        let failed = checks.iter().any(|c| c.verdict == Verdict::Fail);
        if let (Some(dir), Some(coordinates)) = (self.pictures.folder(failed), &drawn) {
            let title = super::report::picture_title(&self.name, &checks);
            pictures.push(self.picture(warp, coordinates, dir, &title)?);
        }
        Ok(ComponentReport {
            component: self.name.clone(),
            checks,
            chi_square,
            pictures,
        })
    }

    fn picture<W: Warp<Value = DVec3> + ?Sized>(
        &self,
        warp: &W,
        coordinates: &[[f64; 2]],
        dir: &Path,
        title: &str,
    ) -> Result<PathBuf, ComponentError> {
        let h = Histogram::new(&self.domain, coordinates, self.samples, |q| {
            pdf_in_q(warp, &self.domain, q)
        });
        picture::write(
            dir,
            &self.name,
            title,
            &[Row {
                label: format!("{}: {} samples", self.name, coordinates.len()),
                histogram: &h,
            }],
        )
    }

    /// [`SamplerCheck::check`] for `cargo test`: panics with the report unless every
    /// check passes.
    pub fn assert<W: Warp<Value = DVec3> + ?Sized>(&self, warp: &W) -> ComponentReport {
        let report = self
            .check(warp)
            .unwrap_or_else(|e| panic!("the sampler check could not run: {e}"));
        assert!(report.passed(), "{report}");
        report
    }
}
