//! BSDF sampling checked as Mitsuba 0.6 checks it, three ways, through the public
//! `furnace::components::BsdfCheck` driver: a chi-square fit of the sampled directions
//! against the BSDF's pdf (in projected solid angle), the pdf returned with each sample
//! against the pdf evaluated there, and the value returned with each sample against `f_s`
//! evaluated for the pair in the sampled transport mode. The pdfs' normalisation is
//! checked by quadrature in `scene::bsdf::sampling_tests` (and by `BsdfCheck`).
//!
//! False-positive rate: α = 1e-4 family-wise over each BSDF's 3 given directions × 2
//! modes (Holm), 200 000 samples per case, fixed seeds; value and pdf to 1e-9 relative.

mod warp_check;

use furnace::components::{BsdfCheck, CheckKind, Domain, SamplerCheck, Verdict};
use furnace::scene::bsdf::{
    Bsdf, BsdfSample, Lambertian, OutgoingLobe, ShadingNormalLambertian, Transport,
};
use furnace::space::sample::{Sampled, Warp};
use furnace::space::Measure;
use glam::{DVec2, DVec3};
use warp_check::{on_failure, verdict, CHI2_SAMPLES};

fn given_directions() -> [DVec3; 3] {
    [
        DVec3::new(0.0, 0.0, 1.0),
        DVec3::new(0.6, 0.3, 0.5).normalize(),
        DVec3::new(0.99, 0.0, 0.08).normalize(),
    ]
}

fn bsdfs() -> Vec<(&'static str, Box<dyn Bsdf>)> {
    vec![
        ("lambertian", Box::new(Lambertian::new(0.8).unwrap())),
        (
            "shading-normal lambertian",
            Box::new(ShadingNormalLambertian::new(0.7, 0.5).unwrap()),
        ),
        (
            "outgoing lobe m = 3",
            Box::new(OutgoingLobe::new(0.9, 3.0).unwrap()),
        ),
        (
            "outgoing lobe m = 20",
            Box::new(OutgoingLobe::new(0.9, 20.0).unwrap()),
        ),
    ]
}

/// The public driver at these tests' settings, for the checks `kinds`.
fn check(name: &str, kinds: &[CheckKind]) -> BsdfCheck {
    BsdfCheck::new()
        .name(name)
        .given_directions(given_directions())
        .modes(&[Transport::Radiance, Transport::Importance])
        .samples(CHI2_SAMPLES)
        .alpha(1e-4)
        .seed(0xB5DF)
        .only(kinds)
        .pictures(on_failure("bsdf-sampling"))
}

#[test]
fn bsdf_sampling_fits_its_pdf_by_chi_square() {
    for (name, bsdf) in bsdfs() {
        let report = check(name, &[CheckKind::ChiSquare])
            .check(bsdf.as_ref())
            .unwrap();
        println!("{report}");
        assert_eq!(report.chi_square.len(), 6);
        assert_eq!(
            verdict(&report, CheckKind::ChiSquare),
            Verdict::Pass,
            "{report}"
        );
    }
}

/// The lobe's sampler for `Radiance` (which samples `ωi` uniformly in `σ⊥`, since `f_s`
/// does not depend on `ωi`) paired with its `Importance` pdf (∝ cos^(m+1) θo): the mix-up
/// of the two transport modes.
#[test]
fn chi_square_rejects_a_sampler_paired_with_the_other_modes_pdf() {
    struct SwappedModes(OutgoingLobe);
    impl Warp for SwappedModes {
        type Value = DVec3;
        fn measure(&self) -> Measure {
            Measure::ProjectedSolidAngle
        }
        fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
            self.0
                .sample(DVec3::Z, u, Transport::Radiance)
                .map(|s| Sampled {
                    value: s.direction,
                    pdf: self.pdf(&s.direction),
                })
        }
        fn pdf(&self, w: &DVec3) -> f64 {
            self.0.pdf(DVec3::Z, *w, Transport::Importance)
        }
    }
    let report = SamplerCheck::new(
        "lobe: radiance sampler, importance pdf",
        Domain::hemisphere(DVec3::Z),
    )
    .samples(CHI2_SAMPLES)
    .alpha(1e-4)
    .seed(0xB5DF)
    .only(&[CheckKind::ChiSquare])
    .pictures(on_failure("bsdf-sampling"))
    .check(&SwappedModes(OutgoingLobe::new(0.9, 3.0).unwrap()))
    .unwrap();
    assert_eq!(
        verdict(&report, CheckKind::ChiSquare),
        Verdict::Fail,
        "the swapped pdf was accepted: {report}"
    );
}

#[test]
fn returned_value_and_pdf_match_evaluation() {
    for (name, bsdf) in bsdfs() {
        let report = check(name, &[CheckKind::SampleValue, CheckKind::PdfConsistency])
            .check(bsdf.as_ref())
            .unwrap();
        assert!(report.passed(), "{report}");
        for kind in [CheckKind::SampleValue, CheckKind::PdfConsistency] {
            assert!(
                report.check(kind).unwrap().figure.unwrap() < 1e-9,
                "{report}"
            );
        }
    }
}

/// The lobe whose importance-mode sample returns `f_s(ωi → ωo)` with the arguments in the
/// radiance order, `f_s(sampled → given)`: for the non-reciprocal lobe the value is wrong.
#[derive(Debug)]
struct ForwardValue(OutgoingLobe);

impl Bsdf for ForwardValue {
    fn eval(&self, wi: DVec3, wo: DVec3) -> f64 {
        self.0.eval(wi, wo)
    }
    fn sample(&self, given: DVec3, u: DVec2, mode: Transport) -> Option<BsdfSample> {
        self.0.sample(given, u, mode).map(|mut s| {
            if mode == Transport::Importance {
                s.value = self.0.eval(s.direction, given);
            }
            s
        })
    }
    fn pdf(&self, given: DVec3, sampled: DVec3, mode: Transport) -> f64 {
        self.0.pdf(given, sampled, mode)
    }
    fn albedo(&self, wi: DVec3) -> f64 {
        self.0.albedo(wi)
    }
    fn is_reciprocal(&self) -> bool {
        false
    }
    fn name(&self) -> &'static str {
        "lobe returning the forward value in importance mode"
    }
}

#[test]
fn value_check_rejects_the_forward_bsdf_in_importance_mode() {
    let report = check(
        "lobe, forward value",
        &[CheckKind::SampleValue, CheckKind::PdfConsistency],
    )
    .check(&ForwardValue(OutgoingLobe::new(0.9, 3.0).unwrap()))
    .unwrap();
    let value = report.check(CheckKind::SampleValue).unwrap();
    assert!(
        value.verdict == Verdict::Fail && value.figure.unwrap() > 1e-3,
        "the forward value went unnoticed: {value}"
    );
    // Its pdf is right: only the value check fails.
    assert_eq!(verdict(&report, CheckKind::PdfConsistency), Verdict::Pass);
}
