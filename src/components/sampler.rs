//! [`SamplerCheck`]: a sampler ([`Warp`], or closures through [`sampler_from_fns`])
//! against its pdf, three ways: Pearson's chi-square of its samples on a [`Domain`],
//! `∫ pdf = 1` over the support by composite Gauss–Legendre quadrature, and the pdf
//! returned with each sample against `pdf()` there (Mitsuba 0.6's `testcase_chisquare`).
//!
//! ```text
//! SamplerCheck::new("my cosine sampler", Domain::hemisphere(DVec3::Z)).assert(&sampler)
//! ```
//!
//! A sampler that returns no value for some `u` is tested on the values it returns (the
//! report counts the declined draws): its pdf must then be the density of those values.

use super::picture::{self, Row};
use super::report::{adjudicate, chi_square_check, holm_adjusted, RawCase};
use super::{
    check_alpha, check_count, check_tolerance, relative_difference, stream_seed, Check, CheckKind,
    ComponentError, ComponentReport, Domain, Histogram, Pictures, Verdict,
};
use crate::space::sample::{Sampled, Warp};
use crate::space::Measure;
use crate::stats::{chi2_test, Chi2Config, Chi2Error};
use glam::{DVec2, DVec3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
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

/// `n` uniform points of `[0, 1)²` from the stream `seed`.
pub(crate) fn uniforms(seed: u64, n: usize) -> impl Iterator<Item = DVec2> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..n).map(move |_| DVec2::new(rng.random(), rng.random()))
}

/// The warp's density in `dq₀ dq₁` at `q`.
pub(crate) fn pdf_in_q<W: Warp<Value = DVec3> + ?Sized>(
    warp: &W,
    domain: &Domain,
    q: [f64; 2],
) -> f64 {
    warp.pdf(&domain.point(q)) * domain.jacobian(q, warp.measure())
}

/// One chi-square case: the raw outcome, the draws that gave no value, and the
/// histogram when `keep` says it is wanted for a picture.
pub(crate) struct CaseRun {
    pub raw: RawCase,
    pub declined: usize,
    pub coordinates: Vec<[f64; 2]>,
}

/// Draws `samples` values and tests them against the pdf on `domain` at `alpha`.
pub(crate) fn run_case<W: Warp<Value = DVec3> + ?Sized>(
    warp: &W,
    domain: &Domain,
    samples: usize,
    seed: u64,
    alpha: f64,
) -> CaseRun {
    let (mut declined, mut impossible) = (0, 0);
    let coordinates: Vec<[f64; 2]> = uniforms(seed, samples)
        .filter_map(|u| {
            let s = warp.sample(u);
            declined += usize::from(s.is_none());
            s
        })
        .map(|s| {
            impossible += usize::from(warp.pdf(&s.value) == 0.0);
            domain.coordinates(s.value)
        })
        .collect();
    let config = Chi2Config {
        resolution: domain.resolution(),
        alpha,
        ..Chi2Config::default()
    };
    let result = chi2_test(&config, &domain.histogram(), &coordinates, |q| {
        pdf_in_q(warp, domain, q)
    });
    let raw = match result {
        Ok(report) => RawCase::Tested(report),
        Err(Chi2Error::NoSamples) => RawCase::Untestable {
            reason: format!("the sampler returned no value for any of {samples} draws"),
            fail: true,
        },
        Err(e @ Chi2Error::Pdf { .. }) => RawCase::Untestable {
            reason: format!("the pdf is invalid in the parameterisation (q₀, q₁): {e}"),
            fail: true,
        },
        Err(Chi2Error::TooFewBins(_)) if impossible > 0 => RawCase::Untestable {
            reason: format!(
                "{impossible} of {} samples landed where pdf() is 0",
                coordinates.len()
            ),
            fail: true,
        },
        Err(Chi2Error::TooFewBins(k)) => RawCase::Untestable {
            reason: format!(
                "only {k} bin(s) of expected count ≥ 5 after pooling: more samples than {} (or a coarser histogram) would settle it",
                coordinates.len()
            ),
            fail: false,
        },
        Err(e @ Chi2Error::TooManyBins(_)) => RawCase::Untestable {
            reason: format!("{e}; a coarser resolution than {:?} would settle it", domain.resolution()),
            fail: false,
        },
        Err(e) => RawCase::Untestable {
            reason: e.to_string(),
            fail: true,
        },
    };
    CaseRun {
        raw,
        declined,
        coordinates,
    }
}

/// `∫ pdf` over the domain's support by a composite Gauss–Legendre rule (8 panels of 16
/// nodes per axis: exact to rounding for polynomial densities of degree ≤ 31).
pub(crate) fn pdf_integral<W: Warp<Value = DVec3> + ?Sized>(warp: &W, domain: &Domain) -> f64 {
    let s = domain.support();
    super::quadrature::Rule::new(16, 8).integrate_2d(s.x, s.y, |q| pdf_in_q(warp, domain, q))
}

/// The normalisation [`Check`] from the integral.
pub(crate) fn normalisation_check(integral: f64, tolerance: f64, over: &str) -> Check {
    let ok = (integral - 1.0).abs() <= tolerance;
    Check {
        kind: CheckKind::Normalisation,
        verdict: if ok { Verdict::Pass } else { Verdict::Fail },
        detail: format!(
            "∫ pdf = {integral:.10} over {over} (|∫ pdf − 1| {} tolerance {tolerance:e}){}",
            if ok { "≤" } else { ">" },
            if ok {
                ""
            } else {
                "; the pdf is off by a factor, or misses part of the domain"
            }
        ),
        p_value: None,
        alpha: None,
        figure: Some(integral),
    }
}

/// The pdf-consistency [`Check`]: the largest relative difference of the returned pdf
/// from `pdf()` over `draws` draws of the stream `seed`.
pub(crate) fn consistency_check<W: Warp<Value = DVec3> + ?Sized>(
    warp: &W,
    draws: usize,
    seed: u64,
    tolerance: f64,
) -> Check {
    let mut worst: Option<(f64, DVec2, DVec3, f64, f64)> = None;
    for u in uniforms(seed, draws) {
        let Some(s) = warp.sample(u) else { continue };
        let p = warp.pdf(&s.value);
        let mut d = relative_difference(s.pdf, p);
        if !d.is_finite() || s.pdf.is_nan() || s.pdf < 0.0 {
            d = f64::INFINITY;
        }
        if worst.is_none_or(|w| d > w.0) {
            worst = Some((d, u, s.value, s.pdf, p));
        }
    }
    let (verdict, detail, figure) = match worst {
        None => (
            Verdict::Inconclusive,
            format!("the sampler returned no value for any of {draws} draws: nothing to compare"),
            None,
        ),
        Some((d, u, v, returned, evaluated)) => {
            let ok = d <= tolerance;
            (
                if ok { Verdict::Pass } else { Verdict::Fail },
                format!(
                    "largest relative difference of the returned pdf from pdf() over {draws} draws: {d:.3e} ({} tolerance {tolerance:e}){}",
                    if ok { "≤" } else { ">" },
                    if ok {
                        String::new()
                    } else {
                        format!(
                            "; at u = ({:.4}, {:.4}), value ({:.4}, {:.4}, {:.4}): returned {returned:.6e}, pdf() {evaluated:.6e} (ratio {:.4})",
                            u.x, u.y, v.x, v.y, v.z, returned / evaluated
                        )
                    }
                ),
                Some(d),
            )
        }
    };
    Check {
        kind: CheckKind::PdfConsistency,
        verdict,
        detail,
        p_value: None,
        alpha: None,
        figure,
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
        let h = Histogram::new(&self.domain, coordinates, |q| {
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
