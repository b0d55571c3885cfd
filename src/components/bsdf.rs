//! [`BsdfCheck`]: a BSDF checked over a grid of given directions (elevations, and
//! azimuths for anisotropic ones) in both transport modes.
//!
//! ```text
//! BsdfCheck::new().pictures(Pictures::OnFailure(dir)).assert(&my_bsdf)
//! ```
//!
//! Statistical tests (the chi-square of every case and the adjointness test) form one
//! family: Holm's procedure holds the probability that a correct BSDF fails any of them
//! to α. The other checks are deterministic, with stated tolerances.

use super::bsdf_checks::{self as checks, Given};
use super::driver::{allow_sub_probability, pdf_in_q, run_case};
use super::picture::{self, Row};
use super::report::{adjudicate, chi_square_check, holm_adjusted, picture_title, RawCase};
use super::{
    check_alpha, check_count, check_tolerance, stream_seed, CheckKind, ComponentError,
    ComponentReport, Domain, Histogram, Pictures, Verdict,
};
use crate::scene::bsdf::{Bsdf, Transport};
use crate::space::sample::{Sampled, Warp};
use crate::space::Measure;
use glam::{DVec2, DVec3};
use std::path::{Path, PathBuf};

/// Directions a BSDF samples for a fixed `given` direction, as a [`Warp`] (densities in
/// projected solid angle).
pub(crate) struct BsdfWarp<'a, B: ?Sized> {
    pub bsdf: &'a B,
    pub given: DVec3,
    pub mode: Transport,
}

impl<B: Bsdf + ?Sized> Warp for BsdfWarp<'_, B> {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::ProjectedSolidAngle
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        self.bsdf.sample(self.given, u, self.mode).map(|s| Sampled {
            value: s.direction,
            pdf: s.pdf,
        })
    }
    fn pdf(&self, w: &DVec3) -> f64 {
        self.bsdf.pdf(self.given, *w, self.mode)
    }
}

/// At most this many rows (failing cases, worst first) in one picture.
pub const MAX_PICTURE_ROWS: usize = 8;

/// Checks of a BSDF under construction. Defaults: given directions at elevations 0°, 40°
/// and 75° and azimuth 0°, both modes, 200 000 chi-square samples per case on the
/// hemisphere of the given direction, family-wise α = 1e-4, seed `0xB5DF`, 100 000
/// samples per side for adjointness; tolerances: value and pdf 1e-9 (relative),
/// normalisation 1e-5 (what the quadrature reaches for pdfs with kinks), albedo 1e-6,
/// reciprocity 1e-12; no pictures.
#[derive(Clone, Debug)]
pub struct BsdfCheck {
    name: Option<String>,
    elevations: Vec<f64>,
    azimuths: Vec<f64>,
    given: Option<Vec<DVec3>>,
    modes: Vec<Transport>,
    samples: usize,
    adjoint_samples: usize,
    alpha: f64,
    seed: u64,
    value_tolerance: f64,
    pdf_tolerance: f64,
    normalisation_tolerance: f64,
    energy_tolerance: f64,
    reciprocity_tolerance: f64,
    pictures: Pictures,
    kinds: Vec<CheckKind>,
    whole_sphere: bool,
}

impl Default for BsdfCheck {
    fn default() -> Self {
        Self::new()
    }
}

impl BsdfCheck {
    pub fn new() -> Self {
        Self {
            name: None,
            elevations: vec![0.0, 40.0, 75.0],
            azimuths: vec![0.0],
            given: None,
            modes: vec![Transport::Radiance, Transport::Importance],
            samples: 200_000,
            adjoint_samples: 100_000,
            alpha: 1e-4,
            seed: 0xB5DF,
            value_tolerance: 1e-9,
            pdf_tolerance: 1e-9,
            normalisation_tolerance: 1e-5,
            energy_tolerance: 1e-6,
            reciprocity_tolerance: 1e-12,
            pictures: Pictures::Never,
            kinds: vec![
                CheckKind::ChiSquare,
                CheckKind::Normalisation,
                CheckKind::SampleValue,
                CheckKind::PdfConsistency,
                CheckKind::Energy,
                CheckKind::Reciprocity,
                CheckKind::Adjointness,
            ],
            whole_sphere: false,
        }
    }
    /// Histograms over the whole sphere of directions (for BSDFs that transmit) instead
    /// of the hemisphere of the given direction (19 × 39 cells to `1 − cos θ = 1.9`).
    pub fn whole_sphere(mut self, yes: bool) -> Self {
        self.whole_sphere = yes;
        self
    }
    /// The chi-square domain for the given direction `g`.
    fn domain_of(&self, g: DVec3) -> Domain {
        let axis = DVec3::Z * g.z.signum();
        if self.whole_sphere {
            Domain::sphere_about(axis)
        } else {
            Domain::hemisphere(axis)
        }
    }
    /// The name in reports and picture files (default: [`Bsdf::name`]).
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.name = Some(name.into());
        self
    }
    /// Elevations `θ` of the given directions from the normal, in degrees, in [0, 89.9].
    pub fn elevations_degrees(mut self, theta: &[f64]) -> Self {
        self.elevations = theta.to_vec();
        self
    }
    /// Azimuths `φ` of the given directions, in degrees (more than one for anisotropic
    /// BSDFs; elevation 0 takes only the first).
    pub fn azimuths_degrees(mut self, phi: &[f64]) -> Self {
        self.azimuths = phi.to_vec();
        self
    }
    /// Explicit given directions (unit, `z ≠ 0`), instead of the elevation × azimuth grid.
    pub fn given_directions(mut self, directions: impl Into<Vec<DVec3>>) -> Self {
        self.given = Some(directions.into());
        self
    }
    pub fn modes(mut self, modes: &[Transport]) -> Self {
        self.modes = modes.to_vec();
        self
    }
    /// Chi-square samples per case.
    pub fn samples(mut self, n: usize) -> Self {
        self.samples = n;
        self
    }
    /// Samples per side of the adjointness test.
    pub fn adjoint_samples(mut self, n: usize) -> Self {
        self.adjoint_samples = n;
        self
    }
    /// The probability that a correct BSDF fails any statistical test (Holm).
    pub fn alpha(mut self, alpha: f64) -> Self {
        self.alpha = alpha;
        self
    }
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    /// Tolerance of `|∫ p⊥ dσ⊥ − 1|`.
    pub fn normalisation_tolerance(mut self, t: f64) -> Self {
        self.normalisation_tolerance = t;
        self
    }
    /// Tolerance of the albedo's quadrature (against 1 and against `albedo()`).
    pub fn energy_tolerance(mut self, t: f64) -> Self {
        self.energy_tolerance = t;
        self
    }
    pub fn pictures(mut self, pictures: Pictures) -> Self {
        self.pictures = pictures;
        self
    }
    /// Runs only these checks (all by default).
    pub fn only(mut self, kinds: &[CheckKind]) -> Self {
        self.kinds = kinds.to_vec();
        self
    }

    /// The given directions of the grid.
    fn grid(&self) -> Result<Vec<Given>, ComponentError> {
        checks::grid(self.given.as_deref(), &self.elevations, &self.azimuths)
    }

    fn validate(&self) -> Result<(), ComponentError> {
        check_alpha(self.alpha)?;
        check_count("samples", self.samples, 1, "[1, 2³²]")?;
        check_count("adjoint_samples", self.adjoint_samples, 2, "[2, 2³²]")?;
        check_tolerance("normalisation_tolerance", self.normalisation_tolerance)?;
        check_tolerance("energy_tolerance", self.energy_tolerance)?;
        if self.modes.is_empty() {
            return Err(ComponentError::OutOfRange {
                field: "modes",
                value: "none".into(),
                allowed: "radiance, importance or both",
            });
        }
        Ok(())
    }

    /// Runs the checks on `bsdf`.
    pub fn check<B: Bsdf + ?Sized>(&self, bsdf: &B) -> Result<ComponentReport, ComponentError> {
        self.validate()?;
        let given = self.grid()?;
        let name = self.name.clone().unwrap_or_else(|| bsdf.name().to_owned());
        let cases: Vec<(Given, Transport)> = self
            .modes
            .iter()
            .flat_map(|&m| given.iter().map(move |g| (g.clone(), m)))
            .collect();
        let wants = |k: CheckKind| self.kinds.contains(&k);

        // The statistical family: chi-square cases, then adjointness.
        let mut raw = Vec::new();
        let mut coordinates = Vec::new();
        let mut p = Vec::new();
        if wants(CheckKind::ChiSquare) {
            for (k, (g, mode)) in cases.iter().enumerate() {
                let warp = BsdfWarp {
                    bsdf,
                    given: g.direction,
                    mode: *mode,
                };
                let run = run_case(
                    &warp,
                    &self.domain_of(g.direction),
                    self.samples,
                    stream_seed(self.seed, k as u64),
                    self.alpha,
                );
                if let RawCase::Tested(r) = &run.raw {
                    p.push(r.p_value);
                }
                raw.push((g.case_label(*mode), run.raw, run.declined));
                // Kept only for pictures.
                coordinates.push(if self.pictures == Pictures::Never {
                    Vec::new()
                } else {
                    run.coordinates
                });
            }
        }
        let adjoint = wants(CheckKind::Adjointness).then(|| {
            super::adjoint::adjointness(
                bsdf,
                self.adjoint_samples,
                [
                    stream_seed(self.seed, 1 << 20),
                    stream_seed(self.seed, (1 << 20) + 1),
                ],
            )
        });
        if let Some((welch, _)) = &adjoint {
            p.push(welch.p_value);
        }
        let family = p.len();
        let adjusted = holm_adjusted(&p, self.alpha);

        let mut checks = Vec::new();
        let mut chi_square = Vec::new();
        if wants(CheckKind::ChiSquare) {
            chi_square = adjudicate(raw, &adjusted, self.alpha);
            checks.push(chi_square_check(&chi_square, self.alpha, family));
        }
        if wants(CheckKind::Normalisation) {
            let mut check = checks::normalisation(bsdf, &cases, self.normalisation_tolerance);
            let declined = chi_square.iter().map(|c| c.declined).sum();
            allow_sub_probability(&mut check, declined, self.samples * chi_square.len());
            checks.push(check);
        }
        if wants(CheckKind::SampleValue) || wants(CheckKind::PdfConsistency) {
            let (value, pdf) = checks::sample_value_and_pdf(
                bsdf,
                &cases,
                self.value_tolerance,
                self.pdf_tolerance,
            );
            if wants(CheckKind::SampleValue) {
                checks.push(value);
            }
            if wants(CheckKind::PdfConsistency) {
                checks.push(pdf);
            }
        }
        if wants(CheckKind::Energy) {
            checks.push(checks::energy(bsdf, &given, self.energy_tolerance));
        }
        if wants(CheckKind::Reciprocity) {
            checks.push(checks::reciprocity(
                bsdf,
                &given,
                self.reciprocity_tolerance,
            ));
        }
        if let Some((welch, means)) = adjoint {
            let adjusted_p = *adjusted.last().unwrap_or(&1.0);
            checks.push(super::adjoint::adjointness_check(
                &welch, means, adjusted_p, self.alpha,
            ));
        }
        let failed = checks.iter().any(|c| c.verdict == Verdict::Fail);
        let mut pictures = Vec::new();
        if let Some(dir) = self.pictures.folder(failed) {
            if !chi_square.is_empty() {
                let title = picture_title(&name, &checks);
                let path = self.picture(
                    bsdf,
                    (&name, &title),
                    &cases,
                    &chi_square,
                    &coordinates,
                    dir,
                )?;
                pictures.push(path);
            }
        }
        Ok(ComponentReport {
            component: name,
            checks,
            chi_square,
            pictures,
        })
    }

    /// One row per failing chi-square case, worst first (every case when pictures are
    /// always wanted, or when another check failed), at most [`MAX_PICTURE_ROWS`].
    fn picture<B: Bsdf + ?Sized>(
        &self,
        bsdf: &B,
        (name, title): (&str, &str),
        cases: &[(Given, Transport)],
        outcomes: &[super::ChiSquareCase],
        coordinates: &[Vec<[f64; 2]>],
        dir: &Path,
    ) -> Result<PathBuf, ComponentError> {
        let any_failed = outcomes.iter().any(|c| c.verdict == Verdict::Fail);
        let all = matches!(self.pictures, Pictures::Always(_)) || !any_failed;
        let mut order: Vec<usize> = (0..outcomes.len())
            .filter(|&k| all || outcomes[k].verdict == Verdict::Fail)
            .collect();
        order.sort_by(|&a, &b| outcomes[a].adjusted_p.total_cmp(&outcomes[b].adjusted_p));
        order.truncate(MAX_PICTURE_ROWS);
        let histograms: Vec<Histogram> = order
            .iter()
            .map(|&k| {
                let (g, mode) = &cases[k];
                let domain = self.domain_of(g.direction);
                let warp = BsdfWarp {
                    bsdf,
                    given: g.direction,
                    mode: *mode,
                };
                Histogram::new(&domain, &coordinates[k], self.samples, |q| {
                    pdf_in_q(&warp, &domain, q)
                })
            })
            .collect();
        let rows: Vec<Row> = order
            .iter()
            .zip(&histograms)
            .map(|(&k, h)| Row {
                label: format!(
                    "{}: {}, adjusted p = {:.2e}",
                    outcomes[k].label, outcomes[k].verdict, outcomes[k].adjusted_p
                ),
                histogram: h,
            })
            .collect();
        picture::write(dir, name, title, &rows)
    }

    /// [`BsdfCheck::check`] for `cargo test`: panics with the report unless no check
    /// failed or was inconclusive (checks the BSDF claims nothing for are not applicable).
    pub fn assert<B: Bsdf + ?Sized>(&self, bsdf: &B) -> ComponentReport {
        let report = self
            .check(bsdf)
            .unwrap_or_else(|e| panic!("the BSDF check could not run: {e}"));
        assert!(report.passed(), "{report}");
        report
    }
}
