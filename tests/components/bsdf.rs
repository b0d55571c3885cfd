//! A BSDF as a renderer author writes one (a Lambertian with a shading normal, and one
//! from closures) and its planted twins: a pdf off by a factor, half the domain ignored,
//! an adjoint without the shading-normal factor, claims it does not meet.

use super::*;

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
            delta: false,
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
fn bad_bsdf_settings_are_named() {
    let e = bsdf_check("x")
        .elevations_degrees(&[95.0])
        .check(&BumpedDiffuse::new(0.5, 0.0))
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "elevations_degrees = 95 is outside [0, 89.9]"
    );
    let e = bsdf_check("x")
        .given_directions(vec![DVec3::new(1.0, 0.0, 0.0)])
        .check(&BumpedDiffuse::new(0.5, 0.0))
        .unwrap_err();
    assert!(
        matches!(e, ComponentError::GivenDirection { index: 0, .. }),
        "{e}"
    );
}
