//! The BSDF checks beside the chi-square test, each over the grid of given directions:
//! the sample's value and pdf against `eval_pair` and `pdf`, `∫ p⊥ dσ⊥ = 1`, the
//! directional albedo `ρ(ωi) = ∫ f_s(ωi → ωo) |cos θo| dσ(ωo)` (≤ 1 where the BSDF claims
//! to conserve energy, and equal to `albedo()`), and Helmholtz reciprocity where it is
//! claimed (Veach 1997, §3.7).

use super::quadrature::Rule;
use super::{relative_difference, Check, CheckKind, ComponentError, Verdict};
use crate::scene::bsdf::{Bsdf, Transport};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// A given direction of the grid with its name.
#[derive(Clone, Debug)]
pub(crate) struct Given {
    pub direction: DVec3,
    pub label: String,
}

impl Given {
    pub(crate) fn new(direction: DVec3) -> Self {
        let theta = direction.z.clamp(-1.0, 1.0).acos().to_degrees();
        let mut phi = direction.y.atan2(direction.x).to_degrees();
        if phi < 0.0 {
            phi += 360.0;
        }
        Self {
            direction,
            label: format!("θ {theta:.1}°, φ {phi:.1}°"),
        }
    }

    /// `given ωo (θ …, φ …), radiance`: the fixed direction of `mode`.
    pub(crate) fn case_label(&self, mode: Transport) -> String {
        match mode {
            Transport::Radiance => format!("given ωo ({}), radiance (samples ωi)", self.label),
            Transport::Importance => {
                format!("given ωi ({}), importance (samples ωo)", self.label)
            }
        }
    }
}

/// The given directions: `explicit` if given, else elevations × azimuths in degrees
/// (elevation 0 takes the first azimuth only); each a unit vector off the horizon.
pub(crate) fn grid(
    explicit: Option<&[DVec3]>,
    elevations: &[f64],
    azimuths: &[f64],
) -> Result<Vec<Given>, ComponentError> {
    let directions = match explicit {
        Some(d) => d.to_vec(),
        None => {
            let mut d = Vec::new();
            for &theta in elevations {
                if !(0.0..=89.9).contains(&theta) {
                    return Err(ComponentError::OutOfRange {
                        field: "elevations_degrees",
                        value: theta.to_string(),
                        allowed: "[0, 89.9]",
                    });
                }
                let azimuths = if theta == 0.0 {
                    &azimuths[..azimuths.len().min(1)]
                } else {
                    azimuths
                };
                for &phi in azimuths {
                    let (t, p) = (theta.to_radians(), phi.to_radians());
                    d.push(DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos()));
                }
            }
            d
        }
    };
    if directions.is_empty() {
        return Err(ComponentError::OutOfRange {
            field: "given directions",
            value: "none".into(),
            allowed: "at least one elevation and one azimuth",
        });
    }
    for (index, w) in directions.iter().enumerate() {
        if !(w.is_finite() && (w.length() - 1.0).abs() < 1e-9 && w.z != 0.0) {
            return Err(ComponentError::GivenDirection {
                index,
                direction: format!("{w}"),
            });
        }
    }
    Ok(directions.into_iter().map(Given::new).collect())
}

fn verdict(ok: bool) -> Verdict {
    if ok {
        Verdict::Pass
    } else {
        Verdict::Fail
    }
}

fn deterministic(kind: CheckKind, verdict: Verdict, detail: String, figure: f64) -> Check {
    Check {
        kind,
        verdict,
        detail,
        p_value: None,
        alpha: None,
        figure: Some(figure),
    }
}

/// The sample's value against `eval_pair` and its pdf against `pdf()`, on a 64 × 64
/// stratified grid of `u` per case: `(value check, pdf check)`.
pub(crate) fn sample_value_and_pdf<B: Bsdf + ?Sized>(
    bsdf: &B,
    cases: &[(Given, Transport)],
    value_tolerance: f64,
    pdf_tolerance: f64,
) -> (Check, Check) {
    // (difference, case, u, returned, evaluated)
    type Worst = Option<(f64, usize, DVec2, f64, f64)>;
    let (mut value, mut pdf): (Worst, Worst) = (None, None);
    let mut drawn = 0usize;
    for (k, (given, mode)) in cases.iter().enumerate() {
        for i in 0..64 {
            for j in 0..64 {
                let u = DVec2::new((i as f64 + 0.5) / 64.0, (j as f64 + 0.5) / 64.0);
                let Some(s) = bsdf.sample(given.direction, u, *mode) else {
                    continue;
                };
                drawn += 1;
                let f = bsdf.eval_pair(given.direction, s.direction, *mode);
                let p = bsdf.pdf(given.direction, s.direction, *mode);
                for (slot, returned, evaluated) in [(&mut value, s.value, f), (&mut pdf, s.pdf, p)]
                {
                    let mut d = relative_difference(returned, evaluated);
                    if !d.is_finite() {
                        d = f64::INFINITY;
                    }
                    if slot.is_none_or(|w| d > w.0) {
                        *slot = Some((d, k, u, returned, evaluated));
                    }
                }
            }
        }
    }
    let make = |kind: CheckKind, worst: Worst, tolerance: f64, what: &str, against: &str| {
        let Some((d, k, u, returned, evaluated)) = worst else {
            return Check {
                kind,
                verdict: Verdict::Inconclusive,
                detail: "the BSDF returned no sample for any given direction: nothing to compare"
                    .into(),
                p_value: None,
                alpha: None,
                figure: None,
            };
        };
        let ok = d <= tolerance;
        let mut detail = format!(
            "largest relative difference of the sample's {what} from {against} over {drawn} samples: {d:.3e} ({} tolerance {tolerance:e})",
            if ok { "≤" } else { ">" }
        );
        if !ok {
            detail.push_str(&format!(
                "; worst at {}, u = ({:.4}, {:.4}): returned {returned:.6e}, {against} {evaluated:.6e}",
                cases[k].0.case_label(cases[k].1),
                u.x,
                u.y
            ));
        }
        deterministic(kind, verdict(ok), detail, d)
    };
    (
        make(
            CheckKind::SampleValue,
            value,
            value_tolerance,
            "value f_s",
            "eval_pair",
        ),
        make(
            CheckKind::PdfConsistency,
            pdf,
            pdf_tolerance,
            "pdf",
            "pdf()",
        ),
    )
}

/// `∫_{S²} pdf(given, ω) |cos θ| dσ = 1` per case (24-point rule on 8 panels per axis
/// per hemisphere).
pub(crate) fn normalisation<B: Bsdf + ?Sized>(
    bsdf: &B,
    cases: &[(Given, Transport)],
    tolerance: f64,
) -> Check {
    let rule = Rule::new(24, 8);
    let (mut worst, mut at, mut integral) = (-1.0f64, 0, 1.0);
    for (k, (given, mode)) in cases.iter().enumerate() {
        let q = rule.integrate_sphere(|w| bsdf.pdf(given.direction, w, *mode) * w.z.abs());
        let d = (q - 1.0).abs();
        if d > worst || d.is_nan() {
            (worst, at, integral) = (d, k, q);
        }
    }
    let ok = worst <= tolerance;
    let mut detail = format!(
        "∫ p⊥ dσ⊥ over the sphere, worst over {} cases: {integral:.10} (|∫ − 1| {} tolerance {tolerance:e})",
        cases.len(),
        if ok { "≤" } else { ">" }
    );
    if !ok {
        detail.push_str(&format!(
            "; at {}: the pdf is off by a factor, or the sampler leaves part of its domain",
            cases[at].0.case_label(cases[at].1)
        ));
    }
    deterministic(CheckKind::Normalisation, verdict(ok), detail, integral)
}

/// The directional albedo by quadrature at every given direction taken as `ωi`.
pub(crate) fn energy<B: Bsdf + ?Sized>(bsdf: &B, given: &[Given], tolerance: f64) -> Check {
    let rule = Rule::new(24, 4);
    let mut largest = (f64::NEG_INFINITY, 0);
    let mut mismatch = (0.0f64, 0, 0.0, 0.0);
    for (k, g) in given.iter().enumerate() {
        let wi = g.direction;
        let q = rule.integrate_sphere(|wo| bsdf.eval(wi, wo) * wo.z.abs());
        let claimed = bsdf.albedo(wi);
        if q > largest.0 {
            largest = (q, k);
        }
        let d = (q - claimed).abs() / q.abs().max(1.0);
        if d > mismatch.0 || d.is_nan() {
            mismatch = (d, k, q, claimed);
        }
    }
    let (rho, at) = largest;
    if mismatch.0.is_nan() || mismatch.0 > tolerance {
        let (_, k, q, claimed) = mismatch;
        return deterministic(
            CheckKind::Energy,
            Verdict::Fail,
            format!(
                "albedo() = {claimed:.8} but ∫ f_s |cos θo| dσ = {q:.8} at ωi ({}) (tolerance {tolerance:e})",
                given[k].label
            ),
            q,
        );
    }
    if !bsdf.conserves_energy() {
        return deterministic(
            CheckKind::Energy,
            Verdict::NotApplicable,
            format!(
                "the BSDF does not claim to conserve energy (largest albedo {rho:.6} at ωi ({})); albedo() matches its quadrature",
                given[at].label
            ),
            rho,
        );
    }
    let ok = rho <= 1.0 + tolerance;
    deterministic(
        CheckKind::Energy,
        verdict(ok),
        format!(
            "largest directional albedo {rho:.8} at ωi ({}) {} 1 + {tolerance:e}{}; albedo() matches its quadrature",
            given[at].label,
            if ok { "≤" } else { ">" },
            if ok { "" } else { ": it claims to conserve energy and does not" }
        ),
        rho,
    )
}

/// Directions off the horizon spread over the sphere (a Fibonacci lattice, 2 × 24).
fn spread() -> Vec<DVec3> {
    let golden = PI * (3.0 - 5f64.sqrt());
    (0..48)
        .map(|i| {
            let z = 1.0 - (i as f64 + 0.5) / 24.0;
            let z = if z.abs() < 1e-3 { 1e-3 } else { z };
            let s = (1.0 - z * z).max(0.0).sqrt();
            let phi = golden * i as f64;
            DVec3::new(s * phi.cos(), s * phi.sin(), z)
        })
        .collect()
}

/// `f_s(a → b) = f_s(b → a)` for every given direction `a` and 48 spread directions `b`.
pub(crate) fn reciprocity<B: Bsdf + ?Sized>(bsdf: &B, given: &[Given], tolerance: f64) -> Check {
    let mut worst = (0.0f64, DVec3::ZERO, DVec3::ZERO, 0.0, 0.0);
    for g in given {
        for b in spread() {
            let (ab, ba) = (bsdf.eval(g.direction, b), bsdf.eval(b, g.direction));
            let d = relative_difference(ab, ba);
            if d > worst.0 || d.is_nan() {
                worst = (d, g.direction, b, ab, ba);
            }
        }
    }
    let (d, a, b, ab, ba) = worst;
    let at = format!(
        "a = ({:.3}, {:.3}, {:.3}), b = ({:.3}, {:.3}, {:.3}): f_s(a → b) = {ab:.6e}, f_s(b → a) = {ba:.6e}",
        a.x, a.y, a.z, b.x, b.y, b.z
    );
    if !bsdf.is_reciprocal() {
        return deterministic(
            CheckKind::Reciprocity,
            Verdict::NotApplicable,
            format!("the BSDF does not claim reciprocity (largest relative difference {d:.3e}, at {at})"),
            d,
        );
    }
    let ok = d <= tolerance;
    let mut detail = format!(
        "largest relative difference of f_s(a → b) from f_s(b → a) over {} pairs: {d:.3e} ({} tolerance {tolerance:e})",
        given.len() * 48,
        if ok { "≤" } else { ">" }
    );
    if !ok {
        detail.push_str(&format!("; it claims reciprocity; worst at {at}"));
    }
    deterministic(CheckKind::Reciprocity, verdict(ok), detail, d)
}
