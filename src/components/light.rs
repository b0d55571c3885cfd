//! [`LightCheck`]: a light-sampling strategy ([`LightSampling`]) checked from a point
//! against the shape it claims to sample, in solid angle at that point.
//!
//! The sampled points are seen as directions `ω = (y − x)/|y − x|` from `x`, whose density
//! in solid angle is `p_σ` at the first point of the shape along `ω` (Veach 1997, §4.2.3).
//! The checks: chi-square of the directions on a cap about the shape; `∫ p_σ dσ =
//! ∫ p_σ(y) |cos θ_y| / |x − y|² dA(y) = 1` over the points `x` sees, by quadrature over
//! the shape's own uniform area parameterisation ([`Shape::sample_area`], density
//! `1/|A|`); and the returned pdf against [`LightSampling::pdf`].
//!
//! A strategy that returns points the shape hides from `x` (the far side of a sphere
//! sampled by area) cannot be told apart from the near side by direction: its chi-square
//! is inconclusive, and should be checked from where `x` sees every point (a planar
//! shape, or a sphere sampled in its cone).

use super::driver::{allow_sub_probability, normalisation_check, pdf_in_q, run_case};
use super::picture::{self, Row};
use super::quadrature::Rule;
use super::report::{adjudicate, chi_square_check, holm_adjusted, picture_title, RawCase};
use super::{
    check_alpha, check_count, relative_difference, stream_seed, Check, CheckKind, ComponentError,
    ComponentReport, Domain, Histogram, Pictures, Verdict,
};
use crate::estimators::lights::EmitterSampling;
use crate::scene::shape::Shape;
use crate::scene::shape::ShapePoint;
use crate::space::sample::{Sampled, Warp};
use crate::space::{Measure, Ray};
use glam::{DVec2, DVec3};

/// A strategy that samples a point on a shape as seen from a point, in solid angle at
/// that point: what a renderer author's light sampler implements to be checked. furnace's
/// own strategies ([`EmitterSampling`], a closed set) implement it.
pub trait LightSampling {
    /// A point `y` on `shape` seen from `from`, with its density `p_σ` in solid angle at
    /// `from`; `None` when it declines the draw.
    fn sample(&self, shape: &dyn Shape, from: DVec3, u: DVec2) -> Option<(ShapePoint, f64)>;
    /// `p_σ` of the point `point` (normal `normal`) of `shape` seen from `from`.
    fn pdf(&self, shape: &dyn Shape, from: DVec3, point: DVec3, normal: DVec3) -> f64;
    /// How reports name it.
    fn name(&self) -> String;
}

impl LightSampling for EmitterSampling {
    fn sample(&self, shape: &dyn Shape, from: DVec3, u: DVec2) -> Option<(ShapePoint, f64)> {
        EmitterSampling::sample(self, shape, from, u)
    }
    fn pdf(&self, shape: &dyn Shape, from: DVec3, point: DVec3, normal: DVec3) -> f64 {
        EmitterSampling::pdf(self, shape, from, point, normal)
    }
    fn name(&self) -> String {
        EmitterSampling::name(self)
    }
}

/// Directions from `from` to the points a strategy samples on a shape.
struct LightWarp<'a, S: ?Sized> {
    sampling: &'a S,
    shape: &'a dyn Shape,
    from: DVec3,
}

impl<S: LightSampling + ?Sized> Warp for LightWarp<'_, S> {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::SolidAngle
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        let (p, pdf) = self.sampling.sample(self.shape, self.from, u)?;
        let d = p.point - self.from;
        (d.length_squared() > 0.0).then(|| Sampled {
            value: d.normalize(),
            pdf,
        })
    }
    /// `p_σ` at the first point of the shape along `ω` (0 if it misses).
    fn pdf(&self, w: &DVec3) -> f64 {
        let ray = Ray {
            origin: self.from,
            direction: *w,
        };
        self.shape
            .intersect(&ray, f64::INFINITY)
            .map_or(0.0, |hit| {
                self.sampling
                    .pdf(self.shape, self.from, hit.at.point, hit.at.normal)
            })
    }
}

impl<S: LightSampling + ?Sized> LightWarp<'_, S> {
    /// Whether no point of the shape lies between `from` and `y`.
    fn visible(&self, y: DVec3) -> bool {
        let d = y - self.from;
        let distance = d.length();
        let ray = Ray {
            origin: self.from,
            direction: d / distance,
        };
        // Hidden only behind a strictly nearer point (a ray that grazes the rim and
        // misses is not hidden).
        self.shape
            .intersect(&ray, distance * (1.0 - 1e-7))
            .is_none()
    }
}

/// Checks of light sampling from a point under construction. Defaults as for
/// [`super::SamplerCheck`]: 200 000 samples at α = 1e-4, seed `0x11647`, 10 000 draws
/// for pdf consistency (relative 1e-9); normalisation to 1e-6 (an 8-point rule on 8
/// panels per axis, refined to 1 % of the tolerance, over each of the four triangles of
/// the shape's area parameterisation: Duffy's map, which follows the disk's concentric
/// map; inconclusive where its error estimate stays above the tolerance).
pub struct LightCheck<'a> {
    shape: &'a dyn Shape,
    from: DVec3,
    samples: usize,
    alpha: f64,
    seed: u64,
    consistency_draws: usize,
    pdf_tolerance: f64,
    normalisation_tolerance: f64,
    pictures: Pictures,
}

impl<'a> LightCheck<'a> {
    /// Sampling `shape` as seen from the point `from` (off the shape).
    pub fn new(shape: &'a dyn Shape, from: DVec3) -> Self {
        Self {
            shape,
            from,
            samples: 200_000,
            alpha: 1e-4,
            seed: 0x11647,
            consistency_draws: 10_000,
            pdf_tolerance: 1e-9,
            normalisation_tolerance: 1e-6,
            pictures: Pictures::Never,
        }
    }
    pub fn samples(mut self, n: usize) -> Self {
        self.samples = n;
        self
    }
    pub fn alpha(mut self, alpha: f64) -> Self {
        self.alpha = alpha;
        self
    }
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    pub fn normalisation_tolerance(mut self, t: f64) -> Self {
        self.normalisation_tolerance = t;
        self
    }
    pub fn pictures(mut self, pictures: Pictures) -> Self {
        self.pictures = pictures;
        self
    }

    /// A cap about the shape as seen from `from`: its bounding cone, or the cap of a
    /// 33 × 33 grid of its area samples widened by 10 %, up to the whole sphere (from near
    /// a plane the directions span more than a hemisphere about their mean).
    fn domain(&self) -> Result<Domain, ComponentError> {
        if let Some(cone) = self.shape.bounding_cone(self.from) {
            return Ok(Domain::cone(cone.axis(), cone.one_minus_cos_max()));
        }
        let dirs: Vec<DVec3> = (0..=32)
            .flat_map(|i| (0..=32).map(move |j| DVec2::new(i as f64 / 32.0, j as f64 / 32.0)))
            .map(|u| {
                (self
                    .shape
                    .sample_area(u.min(DVec2::splat(1.0 - 1e-12)))
                    .point
                    - self.from)
                    .normalize()
            })
            .filter(|d| d.is_finite())
            .collect();
        let axis = dirs.iter().copied().sum::<DVec3>().normalize();
        if !axis.is_finite() {
            return Err(ComponentError::OutOfRange {
                field: "from",
                value: format!("{}", self.from),
                allowed: "a point from which the directions to the shape have a mean direction",
            });
        }
        let omc = dirs.iter().map(|d| 1.0 - d.dot(axis)).fold(0.0, f64::max);
        Ok(Domain::cone(axis, (1.1 * omc).min(2.0)))
    }

    /// `∫ p_σ dσ` and over what: `∫ p_σ(y) |cos θ_y| / |x − y|² dA(y)` in the shape's area
    /// parameterisation when `from` sees all of a 33 × 33 grid of its points (a smooth
    /// integrand), else `∫ p_σ dσ` over the cap in `(1 − cos θ, φ)` with `p_σ` at the first
    /// point along each direction (smooth inside a sphere's exact cone).
    fn integral<S: LightSampling + ?Sized>(
        &self,
        sampling: &S,
        domain: &Domain,
    ) -> (f64, f64, &'static str) {
        let warp = LightWarp {
            sampling,
            shape: self.shape,
            from: self.from,
        };
        let rule = Rule::new(16, 8);
        let grid =
            (0..=32).flat_map(|i| (0..=32).map(move |j| DVec2::new(i as f64, j as f64) / 32.0));
        let sees_all = grid
            .map(|u| {
                self.shape
                    .sample_area(u.min(DVec2::splat(1.0 - 1e-12)))
                    .point
            })
            .all(|y| warp.visible(y));
        if !sees_all {
            let s = domain.support();
            return (
                rule.integrate_2d(s.x, s.y, |q| pdf_in_q(&warp, domain, q)),
                0.0,
                "the cap about the shape, by direction",
            );
        }
        let area_pdf = self.shape.pdf_area();
        // The quadrature's own error at a hundredth of what the check tolerates.
        let tol = 0.01 * self.normalisation_tolerance;
        let integrand = |q: [f64; 2]| {
            let y = self.shape.sample_area(DVec2::new(q[0], q[1]));
            let d = y.point - self.from;
            let d2 = d.length_squared();
            let cos = y.normal.dot(d).abs() / d2.sqrt();
            sampling.pdf(self.shape, self.from, y.point, y.normal) * cos / (d2 * area_pdf)
        };
        let (integral, error) = Rule::new(8, 8).integrate_unit_square_by_triangles(integrand, tol);
        (integral, error, "the shape, by its area parameterisation")
    }

    /// Runs the three checks on `sampling`.
    pub fn check<S: LightSampling + ?Sized>(
        &self,
        sampling: &S,
    ) -> Result<ComponentReport, ComponentError> {
        check_alpha(self.alpha)?;
        check_count("samples", self.samples, 1, "[1, 2³²]")?;
        let name = format!(
            "{} sampling of a {} from ({:.3}, {:.3}, {:.3})",
            sampling.name(),
            self.shape.name(),
            self.from.x,
            self.from.y,
            self.from.z
        );
        let domain = self.domain()?;
        let warp = LightWarp {
            sampling,
            shape: self.shape,
            from: self.from,
        };
        let mut run = run_case(&warp, &domain, self.samples, self.seed, self.alpha);
        let hidden = super::driver::uniforms(self.seed, self.samples)
            .filter_map(|u| sampling.sample(self.shape, self.from, u))
            .filter(|(p, _)| !warp.visible(p.point))
            .count();
        if hidden > 0 {
            run.raw = RawCase::Untestable {
                reason: format!(
                    "{hidden} of {} sampled points are hidden by the shape itself from ({:.3}, {:.3}, {:.3}): a direction histogram cannot tell them from the points in front; check from a point that sees every point of the shape",
                    self.samples, self.from.x, self.from.y, self.from.z
                ),
                fail: false,
            };
        }
        let adjusted = match &run.raw {
            RawCase::Tested(r) => holm_adjusted(&[r.p_value], self.alpha),
            RawCase::Untestable { .. } => Vec::new(),
        };
        let cases = adjudicate(
            vec![(name.clone(), run.raw, run.declined)],
            &adjusted,
            self.alpha,
        );
        let chi2 = chi_square_check(&cases, self.alpha, 1);
        let (integral, error, over) = self.integral(sampling, &domain);
        let tolerance = self.normalisation_tolerance;
        let mut normalisation = normalisation_check(integral, tolerance, over);
        if error > tolerance && (integral - 1.0).abs() <= tolerance + error {
            normalisation.verdict = Verdict::Inconclusive;
            normalisation.detail.push_str(&format!(
                "; but the quadrature's own error estimate, {error:.1e}, exceeds the tolerance (a peak of cos θ/d² it did not resolve): check from farther from the shape"
            ));
        }
        if hidden > 0 && normalisation.verdict == Verdict::Fail {
            normalisation.verdict = Verdict::Inconclusive;
            normalisation.detail.push_str(
                "; but the strategy samples points hidden from this point, whose density by direction is not p_σ at the first point: check from a point that sees the whole shape",
            );
        }
        allow_sub_probability(&mut normalisation, run.declined, self.samples);
        let consistency = self.consistency(sampling);
        let checks = vec![chi2, normalisation, consistency];
        let mut pictures = Vec::new();
        if let Some(dir) = self
            .pictures
            .folder(checks.iter().any(|c| c.verdict == Verdict::Fail))
        {
            let h = Histogram::new(&domain, &run.coordinates, self.samples, |q| {
                pdf_in_q(&warp, &domain, q)
            });
            let rows = [Row {
                label: format!("{name}: directions in the cap about the shape"),
                histogram: &h,
            }];
            pictures.push(picture::write(
                dir,
                &name,
                &picture_title(&name, &checks),
                &rows,
            )?);
        }
        Ok(ComponentReport {
            component: name,
            checks,
            chi_square: cases,
            pictures,
        })
    }

    /// The returned pdf against [`LightSampling::pdf`] at the returned point.
    fn consistency<S: LightSampling + ?Sized>(&self, sampling: &S) -> Check {
        let mut worst: Option<(f64, f64, f64)> = None;
        for u in super::driver::uniforms(stream_seed(self.seed, 1), self.consistency_draws) {
            let Some((p, pdf)) = sampling.sample(self.shape, self.from, u) else {
                continue;
            };
            let q = sampling.pdf(self.shape, self.from, p.point, p.normal);
            let mut d = relative_difference(pdf, q);
            if !d.is_finite() {
                d = f64::INFINITY;
            }
            if worst.is_none_or(|w| d > w.0) {
                worst = Some((d, pdf, q));
            }
        }
        let (verdict, detail, figure) = match worst {
            None => (
                Verdict::Inconclusive,
                "the strategy returned no point for any draw".to_owned(),
                None,
            ),
            Some((d, returned, evaluated)) => {
                let ok = d <= self.pdf_tolerance;
                (
                    if ok { Verdict::Pass } else { Verdict::Fail },
                    format!(
                        "largest relative difference of the returned pdf from pdf() over {} draws: {d:.3e} ({} tolerance {:e}){}",
                        self.consistency_draws,
                        if ok { "≤" } else { ">" },
                        self.pdf_tolerance,
                        if ok { String::new() } else { format!("; returned {returned:.6e}, pdf() {evaluated:.6e}") }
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
}
