//! The single-precision twin of a shape: what a renderer that stores its geometry in
//! `f32` computes. Rays are rounded to `f32` before they are cast, the hit point is
//! `o + t ω` evaluated in `f32` (not re-projected onto the surface), with its offset
//! bound taken in `f32` ulps (Wächter & Binder, Ray Tracing Gems 2019, ch. 6, in single
//! precision): every vertex a path finds by casting a ray carries single-precision
//! error. Projections and area samples keep their exact points (they also place sensors
//! and evaluate closed forms, the measuring device, not the renderer under test) but
//! take the offset bound in `f32` ulps too, so that the rays spawned from them, cast in
//! `f32`, leave the surface's side as a renderer's would. The f64
//! shapes and their hot path are untouched; a suite selects the twin with
//! `"precision": "f32"`.

use super::{max_abs, Shape, ShapeHit, ShapePoint};
use crate::space::sample::DirectionCone;
use crate::space::Ray;
use glam::{DVec2, DVec3, Vec3};
use std::sync::Arc;

/// The same safety factor as the f64 offset ([`super::offset_bound`]), in `f32` ulps.
const OFFSET_ULPS: f64 = 64.0;

/// A shape seen through single-precision arithmetic; see the module docs.
#[derive(Debug)]
pub struct SinglePrecision {
    inner: Arc<dyn Shape>,
}

fn round(v: DVec3) -> Vec3 {
    v.as_vec3()
}

impl SinglePrecision {
    /// The twin of `inner`.
    pub fn wrap(inner: &Arc<dyn Shape>) -> Arc<dyn Shape> {
        Arc::new(Self {
            inner: inner.clone(),
        })
    }

    /// A point of the inner shape at `point`, with an offset bound in `f32` ulps of
    /// the larger of its magnitude and the inner shape's own (recovered from its bound).
    fn single(&self, at: ShapePoint, point: DVec3) -> ShapePoint {
        let size = at.error / (OFFSET_ULPS * f64::EPSILON);
        ShapePoint {
            point,
            normal: round(at.normal).normalize().as_dvec3(),
            error: OFFSET_ULPS * f32::EPSILON as f64 * max_abs(point).max(size),
        }
    }
}

impl SinglePrecision {
    /// An exact point and normal of the inner shape with the `f32` offset bound.
    fn exact(&self, at: ShapePoint) -> ShapePoint {
        ShapePoint {
            error: self.single(at, at.point).error,
            ..at
        }
    }
}

impl Shape for SinglePrecision {
    fn intersect(&self, ray: &Ray, t_max: f64) -> Option<ShapeHit> {
        let (o, d) = (round(ray.origin), round(ray.direction).normalize());
        let rounded = Ray {
            origin: o.as_dvec3(),
            direction: d.as_dvec3(),
        };
        let hit = self.inner.intersect(&rounded, t_max)?;
        let t = hit.t as f32;
        if t as f64 >= t_max || t <= 0.0 {
            return None;
        }
        // The hit point as f32 arithmetic computes it: `o + t ω`, rounded at every step.
        let point = o + t * d;
        Some(ShapeHit {
            t: t as f64,
            at: self.single(hit.at, point.as_dvec3()),
        })
    }

    fn area(&self) -> f64 {
        self.inner.area()
    }

    fn project(&self, p: DVec3) -> ShapePoint {
        self.exact(self.inner.project(p))
    }

    fn sample_area(&self, u: DVec2) -> ShapePoint {
        self.exact(self.inner.sample_area(u))
    }

    fn pdf_area(&self) -> f64 {
        self.inner.pdf_area()
    }

    fn bounding_cone(&self, from: DVec3) -> Option<DirectionCone> {
        self.inner.bounding_cone(round(from).as_dvec3())
    }

    fn name(&self) -> &'static str {
        self.inner.name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::shape::{Orientation, Sphere};

    /// The twin's hit lies on the f32 grid, off the sphere by about an f32 ulp (not an
    /// f64 one), and its offset bound covers that; the f64 sphere's hit is on it to f64.
    #[test]
    fn hits_are_single_precision_and_their_bound_covers_them() {
        let sphere: Arc<dyn Shape> =
            Arc::new(Sphere::new(DVec3::ZERO, 1.0, Orientation::Inward).unwrap());
        let twin = SinglePrecision::wrap(&sphere);
        let mut worst = (0.0_f64, 0.0_f64);
        for i in 0..200 {
            let a = i as f64 * 0.7;
            let ray = Ray::new(
                DVec3::new(0.1, -0.2, 0.05),
                DVec3::new(a.cos(), a.sin(), 0.3 * (1.7 * a).sin()),
            );
            let exact = sphere.intersect(&ray, f64::INFINITY).unwrap();
            let single = twin.intersect(&ray, f64::INFINITY).unwrap();
            let off = (single.at.point.length() - 1.0).abs();
            assert!(off <= single.at.error, "{off} > {}", single.at.error);
            assert_eq!(single.at.point, single.at.point.as_vec3().as_dvec3());
            worst.0 = worst.0.max(off);
            worst.1 = worst.1.max((exact.at.point.length() - 1.0).abs());
        }
        assert!(worst.0 > 1e-9, "the twin is f32: {worst:?}");
        assert!(worst.1 < 1e-15, "the sphere is f64: {worst:?}");
    }
}
