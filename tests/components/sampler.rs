//! A sampler as a renderer author writes one (a Phong lobe through `Warp`, a disk through
//! two closures) and its planted twins: a pdf off by a factor, half the domain ignored.

use super::*;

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
    let e = Domain::sphere().with_resolution([20, 41]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "resolution[0] = 20 is outside odd, in [3, 401]"
    );
}

#[test]
fn a_sampler_declining_draws_its_pdf_accounts_for_fails() {
    // Declines u₀ > 0.9 (the rim of the lobe, cos θ > 0.9^(1/5)) but keeps the full pdf.
    let lobe = PhongLobe {
        n: 4.0,
        bug: LobeBug::None,
    };
    let declining = sampler_from_fns(
        Measure::SolidAngle,
        |u: DVec2| {
            (u.x <= 0.9)
                .then(|| lobe.sample(u).map(|s| (s.value, s.pdf)))
                .flatten()
        },
        |w: &DVec3| lobe.pdf(w),
    );
    let report = sampler_check("my phong lobe, declining a tenth of its draws")
        .check(&declining)
        .unwrap();
    assert_failed_with_picture(&report, CheckKind::ChiSquare);
    let declined = report.chi_square[0].declined;
    assert!((19_000..21_000).contains(&declined), "{report}");
    assert!(
        report.to_string().contains("draws gave no value"),
        "{report}"
    );
}
