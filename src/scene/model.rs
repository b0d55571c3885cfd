//! The scene: primitives (shape, BSDF, optional emission), delta lights, ray casting
//! `x_M(x, ω)` and the per-point quantities `Le(x, ω)` and `f_s(x, ωi → ωo)`.

use super::bsdf::{Bsdf, Lambertian};
use super::emitter::{DeltaIncidence, DeltaLight, Emission};
use super::features::SceneFeatures;
use super::shape::{Shape, ShapeHit};
use super::surface::{Hit, PrimitiveId, SurfacePoint};
use crate::space::{Frame, Ray};
use glam::{DVec2, DVec3};
use std::sync::Arc;

/// A shape with its material and, if it emits, its emission.
#[derive(Clone, Debug)]
pub struct Primitive {
    pub shape: Arc<dyn Shape>,
    pub bsdf: Arc<dyn Bsdf>,
    pub emission: Option<Arc<dyn Emission>>,
}

impl Primitive {
    pub fn new(shape: impl Shape + 'static, bsdf: impl Bsdf + 'static) -> Self {
        Self {
            shape: Arc::new(shape),
            bsdf: Arc::new(bsdf),
            emission: None,
        }
    }

    /// `Φ = π Le(n, n) |A|`: the power of a uniform diffuse emitter, 0 for a non-emitter.
    pub fn power(&self) -> f64 {
        self.emission.as_ref().map_or(0.0, |e| {
            std::f64::consts::PI * e.radiance(DVec3::Z, DVec3::Z) * self.shape.area()
        })
    }

    pub fn emitting(mut self, emission: impl Emission + 'static) -> Self {
        self.emission = Some(Arc::new(emission));
        self
    }
}

/// A primitive's emission as [`Scene::le`] evaluates it, read at build: none, uniform
/// diffuse (`Le` where `n·ω > 0`, else 0: [`Emission::uniform_front`]) without a call,
/// or any other through its [`Emission`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Radiance {
    Black,
    Front(f64),
    Other,
}

impl Radiance {
    /// `Le` leaving along a direction at `n·ω = cos` to the normal, where it is known
    /// without the emission (`None`: [`Radiance::Other`], ask the [`Emission`]).
    #[inline]
    pub(crate) fn at_cos(self, cos: f64) -> Option<f64> {
        match self {
            Radiance::Front(le) => Some(if cos > 0.0 { le } else { 0.0 }),
            Radiance::Black => Some(0.0),
            Radiance::Other => None,
        }
    }

    pub(crate) fn of(p: &Primitive) -> Self {
        match &p.emission {
            None => Radiance::Black,
            Some(e) => e.uniform_front().map_or(Radiance::Other, Radiance::Front),
        }
    }
}

/// What a walk reads of a primitive at every vertex, read once at build so that a
/// bounce takes it with one lookup and no call: its [`Radiance`], whether
/// [`Scene::select_emitter`] can pick it (`Φ_k / Σ Φ ≠ 0`), and its BSDF's
/// [`Bsdf::is_black`] and [`Bsdf::is_delta`], and the BSDF by value where it is the
/// built-in [`Lambertian`] ([`Bsdf::as_lambertian`]), whose calls then inline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct VertexInfo {
    pub(crate) radiance: Radiance,
    pub(crate) selectable: bool,
    pub(crate) black: bool,
    pub(crate) delta: bool,
    pub(crate) lambertian: Option<Lambertian>,
}

/// A scene; build one with [`crate::scene::SceneBuilder`] or take a named scene.
#[derive(Clone, Debug)]
pub struct Scene {
    pub(crate) primitives: Vec<Primitive>,
    pub(crate) delta_lights: Vec<Arc<dyn DeltaLight>>,
    pub(crate) features: SceneFeatures,
    /// Cumulative areas, for choosing a primitive proportionally to area.
    pub(crate) area_cdf: Vec<f64>,
    /// Each primitive's emitted power [`Primitive::power`], and their running sum, for
    /// choosing an emitter proportionally to power without a pass over the scene.
    pub(crate) power: Vec<f64>,
    pub(crate) power_cdf: Vec<f64>,
    /// `Φ_k / Σ Φ` of each primitive (0 for a non-emitter, and for all when nothing
    /// emits), and the last primitive of non-zero power: [`Scene::select_emitter`]'s
    /// choice and probability without a pass or a division per call.
    pub(crate) pmf: Vec<f64>,
    pub(crate) last_emitter: Option<usize>,
    /// The one emitter and its probability when exactly one primitive has power `> 0`
    /// and every other `= 0` (and `Σ Φ > 0`): the choice of [`Scene::select_emitter`] for
    /// every `u ≥ 0` without the search.
    pub(crate) single_emitter: Option<(PrimitiveId, f64)>,
    /// Each primitive's [`VertexInfo`] (its `radiance` for [`Scene::le`]; its
    /// `selectable` agrees with `pmf`).
    pub(crate) vertex_info: Vec<VertexInfo>,
    /// Each primitive's [`Shape::pdf_area`], read once (light sampling by area needs it
    /// per sample).
    pub(crate) pdf_area: Vec<f64>,
    /// `Σ Φ` over the delta lights.
    pub(crate) delta_power: f64,
}

impl Scene {
    pub fn primitives(&self) -> &[Primitive] {
        &self.primitives
    }
    #[inline]
    pub fn primitive(&self, id: PrimitiveId) -> &Primitive {
        &self.primitives[id.0]
    }
    pub fn delta_lights(&self) -> &[Arc<dyn DeltaLight>] {
        &self.delta_lights
    }
    pub fn features(&self) -> &SceneFeatures {
        &self.features
    }
    /// `|M|`, the total area of all primitives.
    pub fn total_area(&self) -> f64 {
        *self.area_cdf.last().unwrap_or(&0.0)
    }

    /// The emitted power of primitive `id` ([`Primitive::power`]).
    pub fn emitter_power(&self, id: PrimitiveId) -> f64 {
        self.power[id.0]
    }

    /// `Σ Φ` over the area emitters.
    #[inline]
    pub fn area_emitter_power(&self) -> f64 {
        *self.power_cdf.last().unwrap_or(&0.0)
    }

    /// `Σ Φ` over the delta lights.
    pub fn delta_light_power(&self) -> f64 {
        self.delta_power
    }

    /// The one area emitter and its probability (1) when exactly one primitive emits:
    /// then [`Scene::select_emitter`] reads no number.
    pub fn single_emitter(&self) -> Option<(PrimitiveId, f64)> {
        self.single_emitter
    }

    /// An area emitter chosen with probability `Φ_k / Σ Φ` by `u ∈ [0, 1)`, with that
    /// probability; `None` when nothing emits.
    #[inline]
    pub fn select_emitter(&self, u: f64) -> Option<(PrimitiveId, f64)> {
        // One emitter (so `Σ Φ > 0`): the search below would find it for every `u ≥ 0`.
        if let Some(one) = self.single_emitter {
            if u >= 0.0 {
                return Some(one);
            }
        }
        let total = self.area_emitter_power();
        let emits = total > 0.0;
        if !emits {
            return None;
        }
        let target = u * total;
        // The first primitive whose running sum passes the target: never one of zero power.
        let last = self.last_emitter?;
        let k = self.power_cdf.partition_point(|&c| c <= target).min(last);
        Some((PrimitiveId(k), self.pmf[k]))
    }

    /// `1/|A|` of primitive `id` ([`Shape::pdf_area`]).
    #[inline]
    pub fn pdf_area(&self, id: PrimitiveId) -> f64 {
        self.pdf_area[id.0]
    }

    /// The probability that [`Scene::select_emitter`] picks `id`.
    #[inline]
    pub fn emitter_pmf(&self, id: PrimitiveId) -> f64 {
        self.pmf[id.0]
    }

    /// A point of `M` uniform by area: primitive `k` chosen with probability `A_k/|M|`
    /// by `u_select`, then a point on it by `u`. Returns the point and its area density
    /// `1/|M|`.
    pub fn sample_surface(&self, u_select: f64, u: DVec2) -> Option<(SurfacePoint, f64)> {
        let total = self.total_area();
        if total <= 0.0 {
            return None;
        }
        let target = u_select * total;
        let k = self
            .area_cdf
            .partition_point(|&c| c <= target)
            .min(self.primitives.len() - 1);
        let p = self.primitives[k].shape.sample_area(u);
        Some((SurfacePoint::from_shape(p, PrimitiveId(k)), 1.0 / total))
    }

    /// The same scene with every primitive's shape replaced by `f` of it (a twin of the
    /// same area: materials, emitters, lights and features are kept).
    pub fn map_shapes(&self, f: impl Fn(&Arc<dyn Shape>) -> Arc<dyn Shape>) -> Scene {
        let mut out = self.clone();
        for p in &mut out.primitives {
            p.shape = f(&p.shape);
        }
        out.pdf_area = out.primitives.iter().map(|p| p.shape.pdf_area()).collect();
        out
    }

    /// The first hit with `t ∈ (0, t_max)` over all primitives (the nearest shape hit
    /// kept with its index, the [`Hit`] built once).
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f64) -> Option<Hit> {
        if let [p] = self.primitives.as_slice() {
            return p
                .shape
                .intersect(ray, t_max)
                .map(|h| Hit::from_shape(h, PrimitiveId(0)));
        }
        let mut best: Option<(ShapeHit, usize)> = None;
        let mut t_max = t_max;
        for (i, p) in self.primitives.iter().enumerate() {
            if let Some(h) = p.shape.intersect(ray, t_max) {
                t_max = h.t;
                best = Some((h, i));
            }
        }
        best.map(|(h, i)| Hit::from_shape(h, PrimitiveId(i)))
    }

    /// Ray casting `x_M(x, ω)` from a surface point (Veach 1997, §4.2; the note's `G`).
    pub fn cast(&self, from: &SurfacePoint, direction: DVec3) -> Option<Hit> {
        self.intersect(&from.spawn(direction), f64::INFINITY)
    }

    /// Mutual visibility `V(x, y)`.
    pub fn visible(&self, a: &SurfacePoint, b: &SurfacePoint) -> bool {
        let (ray, t_max) = a.spawn_to(b);
        t_max > 0.0 && self.intersect(&ray, t_max).is_none()
    }

    /// Whether nothing blocks the segment from `x` along unit `direction` up to `distance`
    /// (`∞`: the whole ray). `x` lies on one of the scene's primitives (a path vertex):
    /// then in a scene of one closed convex primitive, a segment to a point it
    /// [`Shape::encloses`] is a piece of a chord, unblocked without a ray. Otherwise an
    /// any-hit query along the spawned ray.
    pub fn unoccluded(&self, from: &SurfacePoint, direction: DVec3, distance: f64) -> bool {
        let finite = distance.is_finite();
        if let [p] = self.primitives.as_slice() {
            if finite && p.shape.encloses(from.point + direction * distance) {
                return true;
            }
        }
        let ray = from.spawn(direction);
        let t_max = if finite {
            distance - (ray.origin - from.point).dot(ray.direction)
        } else {
            f64::INFINITY
        };
        !self.occluded(&ray, t_max)
    }

    /// Whether some primitive has a hit with `t ∈ (0, t_max)` (any hit: the first found
    /// ends the search, no hit point is kept).
    #[inline]
    fn occluded(&self, ray: &Ray, t_max: f64) -> bool {
        self.primitives
            .iter()
            .any(|p| p.shape.intersect(ray, t_max).is_some())
    }

    /// The point of primitive `id` nearest `p`, as a [`SurfacePoint`].
    pub fn surface_point(&self, id: PrimitiveId, p: DVec3) -> SurfacePoint {
        SurfacePoint::from_shape(self.primitives[id.0].shape.project(p), id)
    }

    /// The local frame of the geometric normal at `x`, in which BSDFs are evaluated.
    #[inline]
    pub fn frame(&self, x: &SurfacePoint) -> Frame {
        Frame::from_normal(x.normal)
    }

    /// Emitted radiance `Le(x, ω)`.
    #[inline]
    pub fn le(&self, x: &SurfacePoint, direction: DVec3) -> f64 {
        self.le_at(self.vertex_info(x.primitive), x, direction)
    }

    /// [`Scene::le`] through the primitive's [`Emission`] (out of line: uniform diffuse
    /// emission, the common case, needs no call).
    #[cold]
    #[inline(never)]
    fn le_by_emission(&self, x: &SurfacePoint, direction: DVec3) -> f64 {
        self.primitives[x.primitive.0]
            .emission
            .as_ref()
            .map_or(0.0, |e| e.radiance(x.normal, direction))
    }

    /// [`Scene::le`] with the primitive's [`VertexInfo`] already read.
    #[inline]
    pub(crate) fn le_at(&self, info: &VertexInfo, x: &SurfacePoint, direction: DVec3) -> f64 {
        match info.radiance.at_cos(x.normal.dot(direction)) {
            Some(le) => le,
            None => self.le_by_emission(x, direction),
        }
    }

    /// Primitive `id`'s [`VertexInfo`].
    #[inline]
    pub(crate) fn vertex_info(&self, id: PrimitiveId) -> &VertexInfo {
        &self.vertex_info[id.0]
    }

    /// How [`Scene::le`] evaluates primitive `id`'s emission.
    #[inline]
    pub(crate) fn radiance(&self, id: PrimitiveId) -> Radiance {
        self.vertex_info[id.0].radiance
    }

    #[inline]
    pub fn bsdf(&self, x: &SurfacePoint) -> &dyn Bsdf {
        self.primitives[x.primitive.0].bsdf.as_ref()
    }

    /// `f_s(x, ωi → ωo)` for world directions.
    pub fn f_s(&self, x: &SurfacePoint, wi: DVec3, wo: DVec3) -> f64 {
        let frame = self.frame(x);
        self.bsdf(x).eval(frame.to_local(wi), frame.to_local(wo))
    }

    /// The irradiance that the delta lights deliver to `x` (occlusion included):
    /// `Σ E⊥ |n·ωi| V`.
    pub fn delta_irradiance(&self, x: &SurfacePoint) -> f64 {
        self.delta_lights
            .iter()
            .filter_map(|l| l.incidence(x.point))
            .filter(|inc: &DeltaIncidence| self.unoccluded(x, inc.direction, inc.distance))
            .map(|inc| inc.irradiance_normal * x.normal.dot(inc.direction).abs())
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use crate::scene::bsdf::Black;
    use crate::scene::emitter::DiffuseEmission;
    use crate::scene::shape::Disk;
    use crate::scene::{Primitive, PrimitiveId, SceneBuilder, SurfacePoint};
    use glam::DVec3;

    fn disk(z: f64) -> Disk {
        Disk::new(DVec3::new(0.0, 0.0, z), -DVec3::Z, 0.5).unwrap()
    }

    /// The one-emitter shortcut returns what the search over the running sums returns,
    /// and the cached uniform `Le` what the emission's own `radiance` returns.
    #[test]
    fn one_emitter_and_uniform_le_agree_with_the_general_paths() {
        let mut b = SceneBuilder::new();
        b.add(Primitive::new(disk(0.0), Black));
        b.add(Primitive::new(disk(1.0), Black).emitting(DiffuseEmission::new(2.5).unwrap()));
        b.add(Primitive::new(disk(2.0), Black));
        let scene = b.build().unwrap();
        assert_eq!(scene.single_emitter, Some((PrimitiveId(1), 1.0)));
        let mut general = scene.clone();
        general.single_emitter = None;
        for info in &mut general.vertex_info {
            info.radiance = super::Radiance::Other;
        }
        for i in 0..=1000 {
            let u = i as f64 / 1000.0 * (1.0 - f64::EPSILON);
            assert_eq!(scene.select_emitter(u), general.select_emitter(u));
        }
        let x = SurfacePoint {
            point: DVec3::new(0.0, 0.0, 1.0),
            normal: -DVec3::Z,
            error: 0.0,
            primitive: PrimitiveId(1),
        };
        for w in [-DVec3::Z, DVec3::Z, DVec3::X, DVec3::new(0.0, 0.6, -0.8)] {
            assert_eq!(scene.le(&x, w), general.le(&x, w));
            assert_eq!(
                scene.le_at(scene.vertex_info(x.primitive), &x, w),
                scene.le(&x, w)
            );
        }
        // Each primitive's cached vertex facts agree with what they are read from.
        for (k, p) in scene.primitives().iter().enumerate() {
            let info = scene.vertex_info(PrimitiveId(k));
            assert_eq!(info.radiance, super::Radiance::of(p));
            assert_eq!(info.selectable, scene.emitter_pmf(PrimitiveId(k)) != 0.0);
            assert_eq!(info.black, p.bsdf.is_black());
            assert_eq!(info.delta, p.bsdf.is_delta());
            assert_eq!(
                info.lambertian,
                p.bsdf.as_lambertian(crate::sealed::Only).copied()
            );
        }
        let mut b = SceneBuilder::new();
        b.add(Primitive::new(disk(0.0), Black).emitting(DiffuseEmission::new(1.0).unwrap()));
        b.add(Primitive::new(disk(1.0), Black).emitting(DiffuseEmission::new(1.0).unwrap()));
        assert_eq!(b.build().unwrap().single_emitter, None);
    }
}
