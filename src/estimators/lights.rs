//! Sampling the scene's area emitters for next-event estimation: choosing an emitter in
//! proportion to its power `Φ = π Le A` (for uniform diffuse emitters; any positive
//! choice probability is unbiased), then a point on it by an [`EmitterSampling`], with
//! the density in solid angle at the receiving point (Veach 1997, §9.2 and §4.2.3;
//! pbrt-v4 §12.2 and §6.2). Delta lights are not sampled: next-event estimation sums
//! them (see [`crate::scene::Scene::delta_lights`]).

use crate::scene::shape::{Shape, ShapePoint};
use crate::scene::{Scene, SurfacePoint};
use crate::space::measure::area_to_solid_angle;
use crate::space::sample::Warp;
use crate::space::Ray;
use glam::{DVec2, DVec3};

/// How a point of one emitter is drawn as seen from a point `from`. A closed set,
/// dispatched by tag (as pbrt-v4's tagged pointers are).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EmitterSampling {
    /// Uniform by area (`1/|A|`), converted to solid angle: `p_σ = d² / (|A| |cos θ_y|)`
    /// (Veach 1997, §4.2.3).
    #[default]
    ByArea,
    /// Uniform in the solid angle the shape subtends where it offers that exactly
    /// ([`Shape::solid_angle_sampler`]: a rectangle by Ureña, Fajardo & King, EGSR 2013;
    /// a triangle, or a parallelogram as two, by Arvo, SIGGRAPH 1995), else in its
    /// bounding cone where it has one (a sphere seen from outside: exact; a disk: the
    /// cone of its bounding sphere), by area elsewhere (pbrt-v4, §6.2). With the weight
    /// `f cos θx / p_σ = f cos θx Ω` bounded, next-event estimation onto walls that meet
    /// at an edge keeps a finite variance (by area, `1/d²` near the edge makes it
    /// infinite).
    BySolidAngle,
}

impl EmitterSampling {
    /// Whether it samples `shape` by area as seen from `from` (by area always; by solid
    /// angle where the shape offers neither an exact sampler nor a bounding cone there):
    /// the decision [`EmitterSampling::sample`] and [`EmitterSampling::pdf`] take.
    pub fn by_area_from(&self, shape: &dyn Shape, from: DVec3) -> bool {
        match self {
            EmitterSampling::ByArea => true,
            EmitterSampling::BySolidAngle => {
                shape.solid_angle_sampler(from).is_none() && shape.bounding_cone(from).is_none()
            }
        }
    }

    /// A point of `shape` and its density in solid angle at `from`; `None` when this `u`
    /// gives no point (e.g. a direction of a bounding cone that misses the shape).
    pub fn sample(&self, shape: &dyn Shape, from: DVec3, u: DVec2) -> Option<(ShapePoint, f64)> {
        match self {
            EmitterSampling::ByArea => by_area_sample(shape, from, u),
            EmitterSampling::BySolidAngle => {
                if let Some(exact) = shape.solid_angle_sampler(from) {
                    let s = exact.sample_point(u)?;
                    return Some((shape.project(s.value), s.pdf));
                }
                match shape.bounding_cone(from) {
                    Some(cone) => {
                        let s = cone.sample(u)?;
                        let hit = shape.intersect(
                            &Ray {
                                origin: from,
                                direction: s.value,
                            },
                            f64::INFINITY,
                        )?;
                        Some((hit.at, s.pdf))
                    }
                    None => by_area_sample(shape, from, u),
                }
            }
        }
    }

    /// The density in solid angle at `from` of drawing `point` (with normal `normal`).
    pub fn pdf(&self, shape: &dyn Shape, from: DVec3, point: DVec3, normal: DVec3) -> f64 {
        match self {
            EmitterSampling::ByArea => by_area_pdf(shape, from, point, normal),
            EmitterSampling::BySolidAngle => {
                let w = (point - from).normalize();
                if let Some(exact) = shape.solid_angle_sampler(from) {
                    return exact.pdf(&w);
                }
                match shape.bounding_cone(from) {
                    Some(cone) => cone.pdf(&w),
                    None => by_area_pdf(shape, from, point, normal),
                }
            }
        }
    }

    pub fn name(&self) -> String {
        match self {
            EmitterSampling::ByArea => "area",
            EmitterSampling::BySolidAngle => "solid angle",
        }
        .into()
    }
}

fn by_area_sample(shape: &dyn Shape, from: DVec3, u: DVec2) -> Option<(ShapePoint, f64)> {
    let p = shape.sample_area(u);
    let pdf = by_area_pdf(shape, from, p.point, p.normal);
    positive_finite(pdf).then_some((p, pdf))
}

/// `0 < p < ∞` (false for NaN), as `p > 0` and `0·p = 0` (NaN at `p = ∞`): two
/// comparisons, where `p.is_finite()` or `p < ∞` compiles to a classification of the bits.
#[inline(always)]
fn positive_finite(p: f64) -> bool {
    p > 0.0 && p * 0.0 == 0.0
}

fn by_area_pdf(shape: &dyn Shape, from: DVec3, point: DVec3, normal: DVec3) -> f64 {
    by_area_pdf_of(shape.pdf_area(), from, point, normal)
}

/// `p_σ = p_A d² / |cos θ_y|` (`area_to_solid_angle`) for a point of area density
/// `pdf_area` (0 at `from` itself).
#[inline(always)]
fn by_area_pdf_of(pdf_area: f64, from: DVec3, point: DVec3, normal: DVec3) -> f64 {
    let d = point - from;
    let d2 = d.length_squared();
    if d2 == 0.0 {
        return 0.0;
    }
    area_to_solid_angle(pdf_area, d2, normal.dot(d) / d2.sqrt())
}

/// A point on an area emitter drawn from `from`.
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    pub point: SurfacePoint,
    /// Unit direction from `from` to the point.
    pub direction: DVec3,
    pub distance: f64,
    /// `Le(y, −ω)` towards `from`.
    pub le: f64,
    /// Density in solid angle at `from`, the choice of emitter included.
    pub pdf: f64,
}

/// Draws an emitter and a point on it as seen from `from`.
#[inline]
pub fn sample_area_light(
    scene: &Scene,
    sampling: EmitterSampling,
    from: DVec3,
    u_select: f64,
    u: DVec2,
) -> Option<LightSample> {
    let (id, pmf) = scene.select_emitter(u_select)?;
    let shape = scene.primitive(id).shape.as_ref();
    // By area the solid-angle density comes from the distance and direction computed
    // here once (what `by_area_pdf` gives, without a second square root).
    let (p, pdf) = match sampling {
        EmitterSampling::ByArea => (shape.sample_area(u), None),
        EmitterSampling::BySolidAngle => {
            let (p, pdf) = sampling.sample(shape, from, u)?;
            (p, Some(pdf))
        }
    };
    let point = SurfacePoint::from_shape(p, id);
    let v = point.point - from;
    let d2 = v.length_squared();
    if d2 == 0.0 {
        return None;
    }
    let distance = d2.sqrt();
    let direction = v / distance;
    // `cos θ_y = n·ω`, read by the density by area and by a uniform front-side `Le`.
    let cos_y = point.normal.dot(direction);
    let pdf = match pdf {
        Some(pdf) => pdf,
        None => {
            let pdf = area_to_solid_angle(scene.pdf_area(id), d2, cos_y);
            if !positive_finite(pdf) {
                return None;
            }
            pdf
        }
    };
    // `Le(y, −ω)`, with `n·(−ω) = −cos θ_y` exactly (each product negated).
    let le = match scene.radiance(id).at_cos(-cos_y) {
        Some(le) => le,
        // A copy, so that `point` itself need not live in memory for its address.
        None => scene.le(&{ point }, -direction),
    };
    Some(LightSample {
        point,
        direction,
        distance,
        le,
        pdf: pmf * pdf,
    })
}

/// The density in solid angle at `from` with which [`sample_area_light`] draws the
/// emitter point `at` (0 when `at` is not on a samplable emitter). By area it reads the
/// scene's cached `1/|A|` ([`Scene::pdf_area`], the shape's own [`Shape::pdf_area`]) with
/// no call.
pub fn area_light_pdf(
    scene: &Scene,
    sampling: EmitterSampling,
    from: DVec3,
    at: &SurfacePoint,
) -> f64 {
    let pmf = scene.emitter_pmf(at.primitive);
    if pmf == 0.0 {
        return 0.0;
    }
    if sampling == EmitterSampling::ByArea {
        return pmf * by_area_pdf_of(scene.pdf_area(at.primitive), from, at.point, at.normal);
    }
    let shape = scene.primitive(at.primitive).shape.as_ref();
    pmf * sampling.pdf(shape, from, at.point, at.normal)
}

/// Whether [`sample_area_light`] reads `u_select`: not where at most one area emitter has
/// power, so that a tracer then draws no number for the choice.
#[inline]
pub fn chooses_emitter(scene: &Scene) -> bool {
    scene.single_emitter().is_none() && scene.area_emitter_power() > 0.0
}

/// Whether next-event estimation has anything to sample: an area emitter with power or
/// a delta light.
pub fn has_samplable_light(scene: &Scene) -> bool {
    !scene.delta_lights().is_empty() || scene.area_emitter_power() > 0.0
}
