//! Deliberately wrong components, each wrapping a correct one: what the checks must
//! reject (and what `furnace check-sampler` / `check-bsdf` show failing). Each carries its
//! defect as data; none is used in production.

use crate::scene::bsdf::{Bsdf, BsdfSample, ShadingNormalLambertian, Transport};
use crate::space::sample::{Sampled, Warp};
use crate::space::Measure;
use glam::{DVec2, DVec3};

/// A sampler whose pdf (returned and evaluated) is `factor` times the true one.
#[derive(Clone, Copy, Debug)]
pub struct PdfFactor<W> {
    pub warp: W,
    pub factor: f64,
}

impl<W: Warp<Value = DVec3>> Warp for PdfFactor<W> {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        self.warp.measure()
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        self.warp.sample(u).map(|s| Sampled {
            value: s.value,
            pdf: s.pdf * self.factor,
        })
    }
    fn pdf(&self, v: &DVec3) -> f64 {
        self.warp.pdf(v) * self.factor
    }
}

/// A sampler of points by the solid angle their shape subtends (in area measure,
/// [`crate::space::sample::SubtendedPoints`]) whose pdf, returned and evaluated, is the
/// uniform area density `1/A`: area sampling's density kept after switching to sampling
/// by solid angle.
#[derive(Clone, Copy, Debug)]
pub struct AreaDensityInstead<W> {
    pub warp: W,
    /// The shape's area `A`.
    pub area: f64,
}

impl<W: Warp<Value = DVec3>> Warp for AreaDensityInstead<W> {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        self.warp.measure()
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        self.warp.sample(u).map(|s| Sampled {
            value: s.value,
            pdf: 1.0 / self.area,
        })
    }
    fn pdf(&self, v: &DVec3) -> f64 {
        if self.warp.pdf(v) > 0.0 {
            1.0 / self.area
        } else {
            0.0
        }
    }
}

/// A sampler that uses `u₁/2` for `u₁`: it ignores half its domain while its pdf claims
/// all of it.
#[derive(Clone, Copy, Debug)]
pub struct HalfDomain<W> {
    pub warp: W,
}

impl<W: Warp<Value = DVec3>> Warp for HalfDomain<W> {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        self.warp.measure()
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        self.warp.sample(DVec2::new(u.x, 0.5 * u.y))
    }
    fn pdf(&self, v: &DVec3) -> f64 {
        self.warp.pdf(v)
    }
}

/// What a planted BSDF gets wrong (a closed set).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BsdfDefect {
    /// `pdf()` and the returned pdf are `factor` times the true density.
    PdfFactor(f64),
    /// Sampling uses `u₁/2` for `u₁`: half the directions are never drawn.
    HalfDomain,
    /// `eval_adjoint(ωi, ωo) = f_s(ωi → ωo)`: the adjoint taken as the BSDF itself, which
    /// for shading normals forgets the factor `|ωo·n_s| |ωi·n_g| / (|ωo·n_g| |ωi·n_s|)`.
    ForwardAdjoint,
}

/// A correct BSDF with a planted defect.
#[derive(Clone, Copy, Debug)]
pub struct PlantedBsdf<B> {
    pub bsdf: B,
    pub defect: BsdfDefect,
}

impl PlantedBsdf<ShadingNormalLambertian> {
    /// The shading-normal Lambertian (ρ = 0.7, tilt 0.5) whose adjoint forgets the
    /// shading-normal factor.
    pub fn adjoint_without_shading_factor() -> Self {
        Self {
            bsdf: ShadingNormalLambertian::new(0.7, 0.5).expect("valid parameters"),
            defect: BsdfDefect::ForwardAdjoint,
        }
    }
}

impl<B: Bsdf> Bsdf for PlantedBsdf<B> {
    fn eval(&self, wi: DVec3, wo: DVec3) -> f64 {
        self.bsdf.eval(wi, wo)
    }
    fn eval_adjoint(&self, wi: DVec3, wo: DVec3) -> f64 {
        match self.defect {
            BsdfDefect::ForwardAdjoint => self.bsdf.eval(wi, wo),
            _ => self.bsdf.eval_adjoint(wi, wo),
        }
    }
    fn sample(&self, given: DVec3, u: DVec2, mode: Transport) -> Option<BsdfSample> {
        match self.defect {
            BsdfDefect::PdfFactor(k) => self.bsdf.sample(given, u, mode).map(|mut s| {
                s.pdf *= k;
                s
            }),
            BsdfDefect::HalfDomain => self.bsdf.sample(given, DVec2::new(u.x, 0.5 * u.y), mode),
            BsdfDefect::ForwardAdjoint => self.bsdf.sample(given, u, mode),
        }
    }
    fn pdf(&self, given: DVec3, sampled: DVec3, mode: Transport) -> f64 {
        let p = self.bsdf.pdf(given, sampled, mode);
        match self.defect {
            BsdfDefect::PdfFactor(k) => k * p,
            _ => p,
        }
    }
    fn eval_pair(&self, given: DVec3, sampled: DVec3, mode: Transport) -> f64 {
        self.bsdf.eval_pair(given, sampled, mode)
    }
    fn albedo(&self, wi: DVec3) -> f64 {
        self.bsdf.albedo(wi)
    }
    fn is_reciprocal(&self) -> bool {
        self.bsdf.is_reciprocal()
    }
    fn conserves_energy(&self) -> bool {
        self.bsdf.conserves_energy()
    }
    fn is_black(&self) -> bool {
        self.bsdf.is_black()
    }
    fn name(&self) -> &'static str {
        match self.defect {
            BsdfDefect::PdfFactor(_) => "planted: pdf off by a factor",
            BsdfDefect::HalfDomain => "planted: sampling ignores half its domain",
            BsdfDefect::ForwardAdjoint => "planted: adjoint without the shading-normal factor",
        }
    }
}
