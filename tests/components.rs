//! A renderer author's own sampler, BSDF and light sampling, written as they would be
//! outside furnace and checked through `furnace::components`: each passes, and each
//! planted sibling (a pdf off by a factor, a sampler that ignores half its domain, an
//! adjoint without the shading-normal factor, a light pdf left in area measure) fails at
//! the same settings, with its picture written under `target/tmp/component-pictures/`.
//!
//! False-positive rates: α = 1e-4 for each sampler's chi-square test; α = 1e-4
//! family-wise (Holm) over each BSDF's 6 chi-square cases and its adjointness test;
//! fixed seeds, so every verdict here is reproducible bit for bit.

use furnace::components::{
    bsdf_from_fns, sampler_from_fns, BsdfCheck, CheckKind, ComponentError, ComponentReport, Domain,
    LightCheck, Pictures, SamplerCheck, Verdict,
};
use furnace::estimators::{BySolidAngle, EmitterSampling};
use furnace::scene::bsdf::{Bsdf, BsdfSample, Transport};
use furnace::scene::shape::{Disk, Orientation, Shape, ShapePoint, Sphere};
use furnace::space::sample::{Sampled, UniformDisk, Warp};
use furnace::space::Measure;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;
use std::path::PathBuf;

fn pictures() -> Pictures {
    Pictures::OnFailure(
        PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join("component-pictures")
            .join("components"),
    )
}

fn assert_failed_with_picture(report: &ComponentReport, kind: CheckKind) {
    assert_eq!(report.verdict_of(kind), Verdict::Fail, "{report}");
    assert_eq!(report.pictures.len(), 1, "no picture: {report}");
    assert!(report.pictures[0].exists(), "{report}");
    println!("{report}");
}

// ---------------------------------------------------------------- a sampler

/// What my lobe sampler gets wrong, for its planted siblings.
#[derive(Clone, Copy, Debug, PartialEq)]
enum LobeBug {
    None,
    /// The normalisation `n/(2π)` instead of `(n + 1)/(2π)`.
    ForgetsThePlusOne,
    /// `φ = π u₁`: only half the azimuths are drawn.
    HalfTheAzimuths,
}

/// My Phong lobe about `z`: `p_σ = (n + 1)/(2π) cos^n θ`, drawn by
/// `cos θ = u₀^(1/(n+1))`, `φ = 2π u₁`.
struct PhongLobe {
    n: f64,
    bug: LobeBug,
}

impl PhongLobe {
    fn density(&self, cos: f64) -> f64 {
        if cos <= 0.0 {
            return 0.0;
        }
        let norm = match self.bug {
            LobeBug::ForgetsThePlusOne => self.n,
            _ => self.n + 1.0,
        };
        norm / (2.0 * PI) * cos.powf(self.n)
    }
}

impl Warp for PhongLobe {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::SolidAngle
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        let cos = u.x.powf(1.0 / (self.n + 1.0));
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        let phi = match self.bug {
            LobeBug::HalfTheAzimuths => PI * u.y,
            _ => 2.0 * PI * u.y,
        };
        let value = DVec3::new(sin * phi.cos(), sin * phi.sin(), cos);
        Some(Sampled {
            value,
            pdf: self.density(cos),
        })
    }
    fn pdf(&self, w: &DVec3) -> f64 {
        self.density(w.z)
    }
}

/// The settings every sampler here is checked at.
fn sampler_check(name: &str) -> SamplerCheck {
    SamplerCheck::new(name, Domain::hemisphere(DVec3::Z))
        .samples(200_000)
        .alpha(1e-4)
        .seed(2024)
        .pictures(pictures())
}

#[test]
fn my_lobe_sampler_passes() {
    let report = sampler_check("my phong lobe")
        .check(&PhongLobe {
            n: 4.0,
            bug: LobeBug::None,
        })
        .unwrap();
    println!("{report}");
    assert!(report.passed(), "{report}");
    assert!(report.pictures.is_empty());
}

#[test]
fn my_lobe_sampler_with_its_pdf_off_by_a_factor_fails() {
    let report = sampler_check("my phong lobe, pdf off by n/(n+1)")
        .check(&PhongLobe {
            n: 4.0,
            bug: LobeBug::ForgetsThePlusOne,
        })
        .unwrap();
    assert_failed_with_picture(&report, CheckKind::ChiSquare);
    let norm = report.check(CheckKind::Normalisation).unwrap();
    assert_eq!(norm.verdict, Verdict::Fail);
    assert!((norm.figure.unwrap() - 0.8).abs() < 1e-9, "{norm}");
}

#[test]
fn my_lobe_sampler_ignoring_half_its_domain_fails() {
    let report = sampler_check("my phong lobe, half the azimuths")
        .check(&PhongLobe {
            n: 4.0,
            bug: LobeBug::HalfTheAzimuths,
        })
        .unwrap();
    assert_failed_with_picture(&report, CheckKind::ChiSquare);
    // Its pdf is normalised and consistent: only the histogram sees the missing half.
    assert_eq!(report.verdict_of(CheckKind::Normalisation), Verdict::Pass);
    assert_eq!(report.verdict_of(CheckKind::PdfConsistency), Verdict::Pass);
}

/// A disk sampler written as two closures: `r = R √u₀`, `φ = 2π u₁` (or `π u₁`).
fn disk_from_closures(azimuth_range: f64) -> impl Warp<Value = DVec3> {
    let radius = 0.8;
    sampler_from_fns(
        Measure::Area,
        move |u: DVec2| {
            let (r, phi) = (radius * u.x.sqrt(), azimuth_range * u.y);
            Some((
                DVec3::new(r * phi.cos(), r * phi.sin(), 0.0),
                1.0 / (PI * radius * radius),
            ))
        },
        move |x: &DVec3| {
            if x.truncate().length() <= radius && x.z == 0.0 {
                1.0 / (PI * radius * radius)
            } else {
                0.0
            }
        },
    )
}

fn disk_domain() -> Domain {
    Domain::disk(&UniformDisk {
        center: DVec3::ZERO,
        normal: DVec3::Z,
        radius: 0.8,
    })
}

#[test]
fn a_sampler_from_closures_passes_and_its_half_domain_twin_fails() {
    let check = SamplerCheck::new("my disk from closures", disk_domain())
        .samples(200_000)
        .alpha(1e-4)
        .seed(2024)
        .pictures(pictures());
    let good = check.check(&disk_from_closures(2.0 * PI)).unwrap();
    assert!(good.passed(), "{good}");
    let half = SamplerCheck::new("my disk from closures, half the azimuths", disk_domain())
        .samples(200_000)
        .alpha(1e-4)
        .seed(2024)
        .pictures(pictures())
        .check(&disk_from_closures(PI))
        .unwrap();
    assert_failed_with_picture(&half, CheckKind::ChiSquare);
}

// ---------------------------------------------------------------- a BSDF

/// My Lambertian with a shading normal `n_s = (sin α, 0, cos α)`: `f_s(ωi → ωo) =
/// (ρ/π) |ωi·n_s| / |ωi·n_g|` (Veach 1997, §5.3), sampled cosine-weighted about `n_g` in
/// both modes, with the adjoint `f_s*(ωi → ωo) = f_s(ωo → ωi)`.
#[derive(Debug)]
struct BumpedDiffuse {
    rho: f64,
    ns: DVec3,
    /// Planted: `eval_adjoint = eval`, forgetting the shading-normal factor.
    forgets_adjoint_factor: bool,
    /// Planted: the pdf of the whole sphere, 1/(2π), for the hemisphere's 1/π.
    pdf_factor: f64,
    /// Planted: `u₁/2` for `u₁`.
    half_domain: bool,
    /// Planted: claims reciprocity and energy conservation whatever its shading normal.
    overclaims: bool,
}

impl BumpedDiffuse {
    fn new(rho: f64, tilt: f64) -> Self {
        Self {
            rho,
            ns: DVec3::new(tilt.sin(), 0.0, tilt.cos()),
            forgets_adjoint_factor: false,
            pdf_factor: 1.0,
            half_domain: false,
            overclaims: false,
        }
    }
    fn ratio(&self, w: DVec3) -> f64 {
        w.dot(self.ns).abs() / w.z.abs()
    }
}

impl Bsdf for BumpedDiffuse {
    fn eval(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z * wo.z > 0.0 {
            self.rho / PI * self.ratio(wi)
        } else {
            0.0
        }
    }
    fn eval_adjoint(&self, wi: DVec3, wo: DVec3) -> f64 {
        if self.forgets_adjoint_factor {
            self.eval(wi, wo)
        } else {
            // f_s(ωi → ωo) · |ωo·n_s| |ωi·n_g| / (|ωo·n_g| |ωi·n_s|) = f_s(ωo → ωi).
            self.eval(wo, wi)
        }
    }
    fn sample(&self, given: DVec3, u: DVec2, mode: Transport) -> Option<BsdfSample> {
        if given.z == 0.0 {
            return None;
        }
        let u = if self.half_domain {
            DVec2::new(u.x, 0.5 * u.y)
        } else {
            u
        };
        let (r, phi) = (u.x.sqrt(), 2.0 * PI * u.y);
        let z = (1.0 - u.x).max(0.0).sqrt().copysign(given.z);
        let w = DVec3::new(r * phi.cos(), r * phi.sin(), z);
        let pdf = self.pdf(given, w, mode);
        (pdf > 0.0).then(|| BsdfSample {
            direction: w,
            value: self.eval_pair(given, w, mode),
            pdf,
        })
    }
    fn pdf(&self, given: DVec3, sampled: DVec3, _mode: Transport) -> f64 {
        if given.z * sampled.z > 0.0 {
            self.pdf_factor / PI
        } else {
            0.0
        }
    }
    fn albedo(&self, wi: DVec3) -> f64 {
        if wi.z == 0.0 {
            0.0
        } else {
            self.rho * self.ratio(wi)
        }
    }
    fn is_reciprocal(&self) -> bool {
        self.overclaims || self.ns == DVec3::Z
    }
    fn conserves_energy(&self) -> bool {
        self.is_reciprocal()
    }
    fn name(&self) -> &'static str {
        "my bumped diffuse"
    }
}

/// The settings every BSDF here is checked at: elevations 0°, 40°, 75° at azimuths 0° and
/// 180° (the shading normal tilts towards +x), both modes.
fn bsdf_check(name: &str) -> BsdfCheck {
    BsdfCheck::new()
        .name(name)
        .elevations_degrees(&[0.0, 40.0, 75.0])
        .azimuths_degrees(&[0.0, 180.0])
        .samples(200_000)
        .adjoint_samples(100_000)
        .alpha(1e-4)
        .seed(77)
        .pictures(pictures())
}

#[test]
fn my_flat_diffuse_passes_every_check() {
    let report = bsdf_check("my flat diffuse")
        .check(&BumpedDiffuse::new(0.8, 0.0))
        .unwrap();
    println!("{report}");
    assert!(report.passed(), "{report}");
    assert_eq!(report.chi_square.len(), 10);
    for kind in [
        CheckKind::ChiSquare,
        CheckKind::Normalisation,
        CheckKind::SampleValue,
        CheckKind::PdfConsistency,
        CheckKind::Energy,
        CheckKind::Reciprocity,
        CheckKind::Adjointness,
    ] {
        assert_eq!(report.verdict_of(kind), Verdict::Pass, "{kind:?}: {report}");
    }
}

#[test]
fn my_bumped_diffuse_passes_and_claims_neither_energy_nor_reciprocity() {
    let report = bsdf_check("my bumped diffuse")
        .check(&BumpedDiffuse::new(0.7, 0.5))
        .unwrap();
    println!("{report}");
    assert!(report.passed(), "{report}");
    assert_eq!(report.verdict_of(CheckKind::Adjointness), Verdict::Pass);
    assert_eq!(report.verdict_of(CheckKind::Energy), Verdict::NotApplicable);
    assert_eq!(
        report.verdict_of(CheckKind::Reciprocity),
        Verdict::NotApplicable
    );
}

#[test]
fn my_bumped_diffuse_without_the_adjoint_factor_fails_adjointness() {
    let mut bsdf = BumpedDiffuse::new(0.7, 0.5);
    bsdf.forgets_adjoint_factor = true;
    let report = bsdf_check("my bumped diffuse, adjoint without the shading-normal factor")
        .check(&bsdf)
        .unwrap();
    assert_failed_with_picture(&report, CheckKind::Adjointness);
    // Its sampling is right: only the adjoint is wrong.
    assert_eq!(report.verdict_of(CheckKind::ChiSquare), Verdict::Pass);
    assert_eq!(report.verdict_of(CheckKind::SampleValue), Verdict::Pass);
}

#[test]
fn my_diffuse_with_its_pdf_off_by_a_factor_fails() {
    let mut bsdf = BumpedDiffuse::new(0.8, 0.0);
    bsdf.pdf_factor = 0.5;
    let report = bsdf_check("my flat diffuse, pdf 1/(2π)")
        .check(&bsdf)
        .unwrap();
    assert_failed_with_picture(&report, CheckKind::ChiSquare);
    assert_eq!(report.verdict_of(CheckKind::Normalisation), Verdict::Fail);
}

#[test]
fn my_diffuse_sampling_half_its_domain_fails() {
    let mut bsdf = BumpedDiffuse::new(0.8, 0.0);
    bsdf.half_domain = true;
    let report = bsdf_check("my flat diffuse, half the azimuths")
        .check(&bsdf)
        .unwrap();
    assert_failed_with_picture(&report, CheckKind::ChiSquare);
    assert_eq!(report.verdict_of(CheckKind::Normalisation), Verdict::Pass);
}

#[test]
fn whole_sphere_histograms_pass_my_diffuse_and_fail_its_half_domain_twin() {
    let check = bsdf_check("my flat diffuse, whole sphere")
        .whole_sphere(true)
        .only(&[CheckKind::ChiSquare]);
    let good = check.check(&BumpedDiffuse::new(0.8, 0.0)).unwrap();
    assert!(good.passed(), "{good}");
    let mut bsdf = BumpedDiffuse::new(0.8, 0.0);
    bsdf.half_domain = true;
    let bad = check
        .name("my flat diffuse, whole sphere, half the azimuths")
        .check(&bsdf)
        .unwrap();
    assert_failed_with_picture(&bad, CheckKind::ChiSquare);
}

/// A Lambertian of albedo 0.8 as three closures, with its pdf scaled by `k`.
fn diffuse_from_closures(k: f64) -> impl Bsdf {
    let pdf = move |given: DVec3, w: DVec3, _: Transport| {
        if given.z * w.z > 0.0 {
            k / PI
        } else {
            0.0
        }
    };
    bsdf_from_fns(
        |wi: DVec3, wo: DVec3| if wi.z * wo.z > 0.0 { 0.8 / PI } else { 0.0 },
        move |given: DVec3, u: DVec2, mode: Transport| {
            let (r, phi) = (u.x.sqrt(), 2.0 * PI * u.y);
            let z = (1.0 - u.x).max(0.0).sqrt().copysign(given.z);
            let w = DVec3::new(r * phi.cos(), r * phi.sin(), z);
            Some((w, pdf(given, w, mode)))
        },
        pdf,
    )
    .reciprocal()
    .conserving_energy()
}

#[test]
fn a_bsdf_from_closures_passes_and_its_pdf_factor_twin_fails() {
    let good = bsdf_check("diffuse from closures")
        .check(&diffuse_from_closures(1.0))
        .unwrap();
    assert!(good.passed(), "{good}");
    let bad = bsdf_check("diffuse from closures, pdf × 1.25")
        .check(&diffuse_from_closures(1.25))
        .unwrap();
    assert_failed_with_picture(&bad, CheckKind::ChiSquare);
    assert_eq!(bad.verdict_of(CheckKind::Normalisation), Verdict::Fail);
}

#[test]
fn my_bumped_diffuse_claiming_reciprocity_and_energy_conservation_fails_both() {
    let mut bsdf = BumpedDiffuse::new(0.7, 0.5);
    bsdf.overclaims = true;
    let report = bsdf_check("my bumped diffuse, overclaiming")
        .only(&[CheckKind::Energy, CheckKind::Reciprocity])
        .check(&bsdf)
        .unwrap();
    println!("{report}");
    assert_eq!(
        report.verdict_of(CheckKind::Energy),
        Verdict::Fail,
        "{report}"
    );
    assert_eq!(
        report.verdict_of(CheckKind::Reciprocity),
        Verdict::Fail,
        "{report}"
    );
    // The largest albedo on the grid, ρ |ωi·n_s| / |ωi·n_g| at θ = 75°, φ = 0°.
    let rho = report.check(CheckKind::Energy).unwrap().figure.unwrap();
    let wi = DVec3::new(75f64.to_radians().sin(), 0.0, 75f64.to_radians().cos());
    assert!((rho - 0.7 * bsdf.ratio(wi)).abs() < 1e-9, "{report}");
}

#[test]
fn too_few_samples_to_test_is_inconclusive_and_says_what_would_settle_it() {
    let report = sampler_check("my phong lobe, 3 samples")
        .samples(3)
        .only(&[CheckKind::ChiSquare])
        .check(&PhongLobe {
            n: 4.0,
            bug: LobeBug::None,
        })
        .unwrap();
    println!("{report}");
    assert_eq!(report.verdict(), Verdict::Inconclusive, "{report}");
    assert!(
        report.to_string().contains("more samples than 3"),
        "{report}"
    );
    // The same 3 samples against a pdf that is zero where they land still fail.
    let report = sampler_check("my phong lobe, 3 samples, half its pdf")
        .samples(3)
        .only(&[CheckKind::ChiSquare])
        .check(&sampler_from_fns(
            Measure::SolidAngle,
            |u: DVec2| {
                PhongLobe {
                    n: 4.0,
                    bug: LobeBug::None,
                }
                .sample(u)
                .map(|s| (s.value, s.pdf))
            },
            |w: &DVec3| if w.z > 2.0 { 1.0 } else { 0.0 },
        ))
        .unwrap();
    assert_eq!(report.verdict(), Verdict::Fail, "{report}");
}

// ---------------------------------------------------------------- light sampling

/// My light sampler: uniform by area on any shape, its density converted to solid angle
/// at the receiving point, `p_σ = |x − y|² / (|A| |cos θ_y|)` (or, planted, left as `1/|A|`).
#[derive(Debug)]
struct MyAreaSampling {
    converts: bool,
}

impl EmitterSampling for MyAreaSampling {
    fn sample(&self, shape: &dyn Shape, from: DVec3, u: DVec2) -> Option<(ShapePoint, f64)> {
        let p = shape.sample_area(u);
        let pdf = self.pdf(shape, from, p.point, p.normal);
        (pdf > 0.0 && pdf.is_finite()).then_some((p, pdf))
    }
    fn pdf(&self, shape: &dyn Shape, from: DVec3, point: DVec3, normal: DVec3) -> f64 {
        let d = point - from;
        let d2 = d.length_squared();
        let cos = normal.dot(d).abs() / d2.sqrt();
        if self.converts {
            d2 / (shape.area() * cos)
        } else {
            1.0 / shape.area()
        }
    }
    fn name(&self) -> String {
        if self.converts {
            "my area".into()
        } else {
            "my area, pdf left in area measure".into()
        }
    }
}

fn disk_light() -> Disk {
    Disk::new(DVec3::new(0.2, 0.1, 1.5), DVec3::new(0.1, 0.0, -1.0), 0.5).unwrap()
}

fn light_check(shape: &dyn Shape) -> LightCheck<'_> {
    LightCheck::new(shape, DVec3::new(0.3, -0.2, 0.0))
        .samples(200_000)
        .alpha(1e-4)
        .seed(5)
        .pictures(pictures())
}

#[test]
fn my_light_sampler_passes_and_its_area_pdf_twin_fails() {
    let disk = disk_light();
    let good = light_check(&disk)
        .check(&MyAreaSampling { converts: true })
        .unwrap();
    println!("{good}");
    assert!(good.passed(), "{good}");
    let bad = light_check(&disk)
        .check(&MyAreaSampling { converts: false })
        .unwrap();
    assert_failed_with_picture(&bad, CheckKind::ChiSquare);
    assert_eq!(bad.verdict_of(CheckKind::Normalisation), Verdict::Fail);
}

#[test]
fn sphere_sampling_in_its_cone_passes_and_by_area_is_inconclusive() {
    let sphere = Sphere::new(DVec3::new(0.5, 0.4, 2.0), 0.6, Orientation::Outward).unwrap();
    let cone = light_check(&sphere).check(&BySolidAngle).unwrap();
    println!("{cone}");
    assert!(cone.passed(), "{cone}");
    // By area, half the points are on the far side: directions cannot tell them apart.
    let area = light_check(&sphere)
        .check(&MyAreaSampling { converts: true })
        .unwrap();
    println!("{area}");
    assert_eq!(
        area.verdict_of(CheckKind::ChiSquare),
        Verdict::Inconclusive,
        "{area}"
    );
    assert!(
        area.to_string().contains("hidden by the shape itself"),
        "{area}"
    );
}

#[test]
fn bad_settings_are_named() {
    let lobe = PhongLobe {
        n: 4.0,
        bug: LobeBug::None,
    };
    let e = sampler_check("lobe").alpha(1.5).check(&lobe).unwrap_err();
    assert_eq!(e.to_string(), "alpha = 1.5 is outside (0, 1)");
    let e = SamplerCheck::new("lobe on a disk", disk_domain())
        .check(&lobe)
        .unwrap_err();
    assert!(matches!(e, ComponentError::Measure { .. }), "{e}");
    let e = bsdf_check("x")
        .elevations_degrees(&[95.0])
        .check(&BumpedDiffuse::new(0.5, 0.0))
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "elevations_degrees = 95 is outside [0, 89.9]"
    );
    let e = Domain::sphere().with_resolution([20, 41]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "resolution[0] = 20 is outside odd, in [3, 401]"
    );
}
