//! Every sampler of `space::sample` against its pdf, three ways (as Mitsuba 0.6's
//! `testcase_chisquare` does): a chi-square goodness-of-fit test of the samples against
//! the pdf, the pdf's integral over its support (must be 1), and, for each drawn sample,
//! the pdf returned with it against the pdf evaluated there (relative 1e-9).
//!
//! Each check has a sibling that pairs a sampler with a deliberately wrong pdf and asserts
//! that the same check, at the same settings, rejects it.
//!
//! False-positive rate: the chi-square tests run at α = 1e-4 each (`Chi2Config::default`),
//! on fixed seeds, so a pass is reproducible bit for bit.

mod warp_check;

use furnace::components::{CheckKind, Domain, SamplerCheck, Verdict};
use furnace::space::sample::{
    CosineHemisphere, DirectionCone, UniformCone, UniformDisk, UniformHemisphere,
    UniformParallelogram, UniformSphere, UniformTriangle, Warp,
};
use furnace::space::Measure;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;
use warp_check::{on_failure, verdict, CHI2_SAMPLES};

/// A named sampler with the domain its checks use.
struct WarpCase {
    name: &'static str,
    warp: Box<dyn Warp<Value = DVec3>>,
    domain: Domain,
}

impl WarpCase {
    fn new(name: &'static str, warp: impl Warp<Value = DVec3> + 'static, domain: Domain) -> Self {
        Self {
            name,
            warp: Box::new(warp),
            domain,
        }
    }

    /// The public driver at the settings of these tests: 200 000 samples, α = 1e-4.
    fn check(
        &self,
        seed: u64,
        kinds: &[CheckKind],
        test: &str,
    ) -> furnace::components::ComponentReport {
        SamplerCheck::new(self.name, self.domain)
            .samples(CHI2_SAMPLES)
            .alpha(1e-4)
            .seed(seed)
            .consistency_draws(10_000)
            .only(kinds)
            .pictures(on_failure(test))
            .check(self.warp.as_ref())
            .unwrap_or_else(|e| panic!("{}: the check could not run: {e}", self.name))
    }
}

fn sphere_solid_angle() -> DirectionCone {
    DirectionCone::of_sphere(DVec3::new(0.3, -0.2, 0.1), DVec3::new(1.3, 0.8, 2.1), 1.1)
        .expect("origin is outside the sphere")
}

fn triangle() -> UniformTriangle {
    UniformTriangle {
        p0: DVec3::new(0.2, 0.1, -0.3),
        p1: DVec3::new(1.7, 0.4, 0.2),
        p2: DVec3::new(0.5, 1.9, 0.6),
    }
}

fn parallelogram() -> UniformParallelogram {
    UniformParallelogram {
        corner: DVec3::new(-0.5, 0.2, 1.0),
        edge_u: DVec3::new(2.0, 0.1, -0.3),
        edge_v: DVec3::new(0.7, 1.2, 0.4),
    }
}

fn disk() -> UniformDisk {
    UniformDisk {
        center: DVec3::new(0.4, -1.0, 2.0),
        normal: DVec3::new(0.3, 0.5, -0.8).normalize(),
        radius: 0.75,
    }
}

/// Every sampler with the parameterisation its checks use.
fn cases() -> Vec<WarpCase> {
    let cone = UniformCone {
        one_minus_cos_max: 0.3,
    };
    let narrow_cone = UniformCone {
        one_minus_cos_max: 1e-7,
    };
    let ssa = sphere_solid_angle();
    vec![
        WarpCase::new(
            "cosine hemisphere",
            CosineHemisphere,
            Domain::hemisphere(DVec3::Z),
        ),
        WarpCase::new(
            "uniform hemisphere",
            UniformHemisphere,
            Domain::hemisphere(DVec3::Z),
        ),
        WarpCase::new("uniform sphere", UniformSphere, Domain::sphere()),
        WarpCase::new("uniform cone", cone, Domain::cone(DVec3::Z, 0.3)),
        WarpCase::new(
            "narrow uniform cone",
            narrow_cone,
            Domain::cone(DVec3::Z, 1e-7),
        ),
        WarpCase::new(
            "sphere by solid angle",
            ssa,
            Domain::cone(ssa.axis(), ssa.one_minus_cos_max()),
        ),
        WarpCase::new("uniform disk", disk(), Domain::disk(&disk())),
        WarpCase::new(
            "uniform triangle",
            triangle(),
            Domain::triangle(&triangle()),
        ),
        WarpCase::new(
            "uniform parallelogram",
            parallelogram(),
            Domain::parallelogram(&parallelogram()),
        ),
    ]
}

/// A sampler paired with a density other than its own.
struct WrongPdf<W, F> {
    warp: W,
    pdf: F,
}

impl<W: Warp<Value = DVec3>, F: Fn(&DVec3) -> f64> Warp for WrongPdf<W, F> {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        self.warp.measure()
    }
    fn sample(&self, u: DVec2) -> Option<furnace::space::sample::Sampled<DVec3>> {
        self.warp.sample(u).map(|mut s| {
            s.pdf = (self.pdf)(&s.value);
            s
        })
    }
    fn pdf(&self, w: &DVec3) -> f64 {
        (self.pdf)(w)
    }
}

/// Each sampler paired with a plausible wrong pdf: the mistake a renderer author makes.
fn wrong_cases() -> Vec<WarpCase> {
    let hemi = Domain::hemisphere(DVec3::Z);
    let ssa = sphere_solid_angle();
    let (d, t, p) = (disk(), triangle(), parallelogram());
    vec![
        // The cosine sampler claimed uniform over the hemisphere (1/(2π) in σ is
        // 1/(2π cos θ) in σ⊥).
        WarpCase::new(
            "cosine sampler with the uniform-hemisphere pdf",
            WrongPdf {
                warp: CosineHemisphere,
                pdf: |w: &DVec3| if w.z > 0.0 { 0.5 / (PI * w.z) } else { 0.0 },
            },
            hemi,
        ),
        WarpCase::new(
            "uniform hemisphere with the cosine pdf",
            WrongPdf {
                warp: UniformHemisphere,
                pdf: |w: &DVec3| w.z.max(0.0) / PI,
            },
            hemi,
        ),
        WarpCase::new(
            "uniform sphere with a tilted pdf",
            WrongPdf {
                warp: UniformSphere,
                pdf: |w: &DVec3| (1.0 + 0.1 * w.z) / (4.0 * PI),
            },
            Domain::sphere(),
        ),
        // The cone from the tangent half-angle atan(r/d) instead of asin(r/d).
        WarpCase::new(
            "sphere by solid angle with the cone of atan(r/d)",
            WrongPdf {
                warp: ssa,
                pdf: {
                    let d = (DVec3::new(1.3, 0.8, 2.1) - DVec3::new(0.3, -0.2, 0.1)).length();
                    let omc = 1.0 - (1.1 / d).atan().cos();
                    let axis = ssa.axis();
                    move |w: &DVec3| {
                        if 1.0 - w.dot(axis) <= omc {
                            1.0 / (2.0 * PI * omc)
                        } else {
                            0.0
                        }
                    }
                },
            },
            Domain::cone(ssa.axis(), ssa.one_minus_cos_max()),
        ),
        // Polar sampling with r = R u has density 1/(2π R ρ) in area.
        WarpCase::new(
            "uniform disk with the linear-radius pdf",
            WrongPdf {
                warp: d,
                pdf: move |x: &DVec3| {
                    let rho = (*x - d.center).length();
                    if rho <= d.radius {
                        1.0 / (2.0 * PI * d.radius * rho)
                    } else {
                        0.0
                    }
                },
            },
            Domain::disk(&d),
        ),
        // The density of barycentrics drawn uniformly on the unit square and folded.
        WarpCase::new(
            "uniform triangle with a density linear in b0",
            WrongPdf {
                warp: t,
                pdf: move |x: &DVec3| {
                    let b0 = barycentric0(&t, *x);
                    if t.pdf(x) > 0.0 {
                        1.5 * (1.0 - b0) / t.area()
                    } else {
                        0.0
                    }
                },
            },
            Domain::triangle(&t),
        ),
        // Area as |u||v|, forgetting the shear.
        WarpCase::new(
            "uniform parallelogram with 1/(|u||v|)",
            WrongPdf {
                warp: p,
                pdf: move |x: &DVec3| {
                    if p.pdf(x) > 0.0 {
                        1.0 / (p.edge_u.length() * p.edge_v.length())
                    } else {
                        0.0
                    }
                },
            },
            Domain::parallelogram(&p),
        ),
    ]
}

fn barycentric0(t: &UniformTriangle, x: DVec3) -> f64 {
    let n = (t.p1 - t.p0).cross(t.p2 - t.p0);
    (t.p1 - x).cross(t.p2 - x).dot(n) / n.length_squared()
}

#[test]
fn every_sampler_fits_its_pdf_by_chi_square() {
    for case in cases() {
        let report = case.check(0xC0FFEE, &[CheckKind::ChiSquare], "samplers-fit");
        println!("{report}");
        assert_eq!(
            verdict(&report, CheckKind::ChiSquare),
            Verdict::Pass,
            "{report}"
        );
    }
}

#[test]
fn chi_square_rejects_every_wrong_pdf() {
    for case in wrong_cases() {
        let report = case.check(0xC0FFEE, &[CheckKind::ChiSquare], "samplers-wrong-pdf");
        println!("{report}");
        assert_eq!(
            verdict(&report, CheckKind::ChiSquare),
            Verdict::Fail,
            "{}: the wrong pdf was accepted: {report}",
            case.name
        );
        assert_eq!(
            report.pictures.len(),
            1,
            "{}: no picture written",
            case.name
        );
        assert!(report.pictures[0].exists());
    }
}

#[test]
fn every_pdf_integrates_to_one() {
    for case in cases() {
        let report = case.check(0xC0FFEE, &[CheckKind::Normalisation], "samplers-norm");
        let check = report.check(CheckKind::Normalisation).unwrap();
        let integral = check.figure.unwrap();
        assert!(
            (integral - 1.0).abs() < 1e-9 && check.verdict == Verdict::Pass,
            "{}: {check}",
            case.name
        );
    }
}

#[test]
fn normalisation_rejects_a_pdf_off_by_a_constant_factor() {
    // The cosine sampler's solid-angle density cos θ/π taken as its density in projected
    // solid angle: ∫ (cos θ/π) dσ⊥ = 2/3, not 1.
    let case = WarpCase::new(
        "cosine sampler with cos θ/π in σ⊥",
        WrongPdf {
            warp: CosineHemisphere,
            pdf: |w: &DVec3| w.z.max(0.0) / PI,
        },
        Domain::hemisphere(DVec3::Z),
    );
    let report = case.check(0xC0FFEE, &[CheckKind::Normalisation], "samplers-norm");
    let check = report.check(CheckKind::Normalisation).unwrap();
    let integral = check.figure.unwrap();
    assert!((integral - 2.0 / 3.0).abs() < 1e-9, "{check}");
    assert_eq!(check.verdict, Verdict::Fail, "{check}");
}

#[test]
fn returned_pdf_matches_pdf_function() {
    for case in cases() {
        let report = case.check(7, &[CheckKind::PdfConsistency], "samplers-consistency");
        let check = report.check(CheckKind::PdfConsistency).unwrap();
        assert!(
            check.verdict == Verdict::Pass && check.figure.unwrap() < 1e-9,
            "{}: {check}",
            case.name
        );
    }
}

/// A sampler that returns its solid-angle density while `pdf()` answers in projected
/// solid angle: the measure confusion the three-way check exists to catch.
struct ReturnsSolidAnglePdf;

impl Warp for ReturnsSolidAnglePdf {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::ProjectedSolidAngle
    }
    fn sample(&self, u: DVec2) -> Option<furnace::space::sample::Sampled<DVec3>> {
        let value = furnace::space::sample::sample_cosine_hemisphere(u);
        Some(furnace::space::sample::Sampled {
            value,
            pdf: furnace::space::sample::cosine_hemisphere_pdf(value.z),
        })
    }
    fn pdf(&self, w: &DVec3) -> f64 {
        CosineHemisphere.pdf(w)
    }
}

#[test]
fn pdf_consistency_rejects_a_sampler_returning_another_measure() {
    let case = WarpCase::new(
        "cosine sampler returning its solid-angle pdf",
        ReturnsSolidAnglePdf,
        Domain::hemisphere(DVec3::Z),
    );
    let report = case.check(7, &[CheckKind::PdfConsistency], "samplers-consistency");
    let check = report.check(CheckKind::PdfConsistency).unwrap();
    assert!(
        check.verdict == Verdict::Fail && check.figure.unwrap() > 1e-9,
        "mismatch went unnoticed: {check}"
    );
}
