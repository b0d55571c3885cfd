//! Directions towards a triangle, uniform in the solid angle it subtends at a point:
//! Arvo, "Stratified Sampling of Spherical Triangles", SIGGRAPH 1995, §2 (the sub-triangle
//! `A B Ĉ` of area `u₀ Ω` found in closed form, then a point of the arc `B Ĉ` uniform in
//! `cos`); and a parallelogram as two such triangles.

use super::{Measure, Sampled, Warp};
use glam::{DVec2, DVec3};

/// Smallest solid angle sampled (sr). Arvo's map loses `√ε ≈ 1.5e-8` rad in the arc `AĈ`
/// (`Ĉ` is formed from `q = cos |AĈ|`), which on a triangle of angular size `θ ≈ √Ω`
/// moves samples by `1.5e-8/θ` of its size: 5e-7 at 1e-3 sr. Smaller triangles are
/// sampled by area, whose density is then nearly uniform in solid angle anyway.
pub const MIN_TRIANGLE_SOLID_ANGLE: f64 = 1e-3;

/// Relative distance from its plane that `origin` must keep (as for the rectangle).
const PLANE_ULPS: f64 = 64.0;

/// The triangle `(p₀, p₁, p₂)` seen from `origin`, sampled uniformly in solid angle:
/// density `1/Ω`. Values are world-space unit directions;
/// [`SphericalTriangle::sample_point`] gives the point on the triangle.
#[derive(Clone, Copy, Debug)]
pub struct SphericalTriangle {
    origin: DVec3,
    /// The unit directions `A, B, C` to the vertices.
    a: DVec3,
    b: DVec3,
    c: DVec3,
    /// The plane `n·p = n·p₀` of the triangle, for the point along a direction.
    n: DVec3,
    p0: DVec3,
    /// The inner angle `α` at `A` (its cosine and sine) and `cos c = A·B`.
    cos_alpha: f64,
    sin_alpha: f64,
    cos_c: f64,
    /// `normalize(C − (C·A) A)`: the direction of the arc `AC` at `A`.
    c_perp: DVec3,
    solid_angle: f64,
}

impl SphericalTriangle {
    /// `None` where the triangle offers no solid-angle sampling from `origin`: `origin`
    /// within rounding of its plane, or a solid angle below [`MIN_TRIANGLE_SOLID_ANGLE`].
    pub fn new(origin: DVec3, p0: DVec3, p1: DVec3, p2: DVec3) -> Option<Self> {
        let normal = (p1 - p0).cross(p2 - p0);
        let n = normal / normal.length();
        let magnitude = origin.abs().max_element()
            + p0.abs().max_element()
            + p1.abs().max_element()
            + p2.abs().max_element();
        let height = (p0 - origin).dot(n);
        if height.is_nan() || height.abs() <= PLANE_ULPS * f64::EPSILON * magnitude {
            return None;
        }
        let (da, db, dc) = (p0 - origin, p1 - origin, p2 - origin);
        let (la, lb, lc) = (da.length(), db.length(), dc.length());
        let (a, b, c) = (da / la, db / lb, dc / lc);
        // Van Oosterom & Strackee with the triple product a·(b × c) as the height over the
        // plane times the triangle's doubled area: exact as the origin nears the plane,
        // where the triple product of unit vectors cancels.
        let triple = height.abs() * normal.length() / (la * lb * lc);
        let solid_angle = 2.0 * triple.atan2(1.0 + a.dot(b) + b.dot(c) + c.dot(a));
        if solid_angle.is_nan() || solid_angle < MIN_TRIANGLE_SOLID_ANGLE {
            return None;
        }
        // α is the angle between the planes through A and B and through A and C.
        let (n_ab, n_ac) = (a.cross(b).normalize(), a.cross(c).normalize());
        let cos_alpha = n_ab.dot(n_ac).clamp(-1.0, 1.0);
        let sin_alpha = n_ab.cross(n_ac).length().min(1.0);
        let c_perp = (c - c.dot(a) * a).normalize();
        let ok = [cos_alpha, sin_alpha].iter().all(|v| v.is_finite()) && c_perp.is_finite();
        ok.then_some(Self {
            origin,
            a,
            b,
            c,
            n,
            p0,
            cos_alpha,
            sin_alpha,
            cos_c: a.dot(b),
            c_perp,
            solid_angle,
        })
    }

    /// The solid angle `Ω` the triangle subtends.
    pub fn solid_angle(&self) -> f64 {
        self.solid_angle
    }

    /// The unit direction drawn by `u` (Arvo 1995, Fig. 2), density `1/Ω`.
    pub fn sample_direction(&self, u: DVec2) -> DVec3 {
        let area = u.x * self.solid_angle;
        let (s, t) = (area - self.cos_alpha.acos()).sin_cos();
        let (cos_a, sin_a) = (self.cos_alpha, self.sin_alpha);
        let uu = t - cos_a;
        let v = s + sin_a * self.cos_c;
        let q = (((v * t - uu * s) * cos_a - v) / ((v * s + uu * t) * sin_a)).clamp(-1.0, 1.0);
        let c_hat = q * self.a + (1.0 - q * q).max(0.0).sqrt() * self.c_perp;
        let z = 1.0 - u.y * (1.0 - c_hat.dot(self.b));
        let towards = c_hat - c_hat.dot(self.b) * self.b;
        let len = towards.length();
        if len == 0.0 {
            return self.b;
        }
        (z * self.b + (1.0 - z * z).max(0.0).sqrt() * (towards / len)).normalize()
    }

    /// The point of the triangle's plane along unit `w` from the origin.
    fn point_along(&self, w: DVec3) -> Option<DVec3> {
        let t = (self.p0 - self.origin).dot(self.n) / w.dot(self.n);
        (t > 0.0 && t.is_finite()).then(|| self.origin + t * w)
    }

    /// The point of the triangle drawn by `u`, density `1/Ω` in solid angle.
    pub fn sample_point(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        let value = self.point_along(self.sample_direction(u))?;
        Some(Sampled {
            value,
            pdf: 1.0 / self.solid_angle,
        })
    }

    /// Whether unit `w` points into the spherical triangle (on the inner side of the
    /// three great circles, to 1e-12).
    fn contains(&self, w: DVec3) -> bool {
        let orientation = self.a.dot(self.b.cross(self.c)).signum();
        [(self.a, self.b), (self.b, self.c), (self.c, self.a)]
            .iter()
            .all(|&(p, q)| orientation * w.dot(p.cross(q)) >= -1e-12)
    }
}

impl Warp for SphericalTriangle {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::SolidAngle
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        Some(Sampled {
            value: self.sample_direction(u),
            pdf: 1.0 / self.solid_angle,
        })
    }
    fn pdf(&self, w: &DVec3) -> f64 {
        if self.contains(*w) {
            1.0 / self.solid_angle
        } else {
            0.0
        }
    }
}

/// A parallelogram `corner + a e₁ + b e₂` that is not a rectangle (Ureña's map needs
/// perpendicular edges) as the two spherical triangles `(p₀, p₁, p₂)` and `(p₀, p₂, p₃)`,
/// one chosen in proportion to its solid angle: uniform in the solid angle of the whole,
/// density `1/(Ω₁ + Ω₂)`.
#[derive(Clone, Copy, Debug)]
pub struct SphericalParallelogram {
    halves: [SphericalTriangle; 2],
}

impl SphericalParallelogram {
    /// `None` where either half offers no solid-angle sampling (see
    /// [`SphericalTriangle::new`]).
    pub fn new(origin: DVec3, corner: DVec3, e1: DVec3, e2: DVec3) -> Option<Self> {
        let (p1, p2, p3) = (corner + e1, corner + e1 + e2, corner + e2);
        Some(Self {
            halves: [
                SphericalTriangle::new(origin, corner, p1, p2)?,
                SphericalTriangle::new(origin, corner, p2, p3)?,
            ],
        })
    }

    pub fn solid_angle(&self) -> f64 {
        self.halves[0].solid_angle + self.halves[1].solid_angle
    }

    /// The half chosen by `u₀` and `u` rescaled for it.
    fn choose(&self, u: DVec2) -> (&SphericalTriangle, DVec2) {
        let p = self.halves[0].solid_angle / self.solid_angle();
        if u.x < p {
            (&self.halves[0], DVec2::new(u.x / p, u.y))
        } else {
            let v = ((u.x - p) / (1.0 - p)).min(1.0 - f64::EPSILON / 2.0);
            (&self.halves[1], DVec2::new(v, u.y))
        }
    }

    /// The point of the parallelogram drawn by `u`, density `1/(Ω₁ + Ω₂)`.
    pub fn sample_point(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        let (half, v) = self.choose(u);
        let value = half.point_along(half.sample_direction(v))?;
        Some(Sampled {
            value,
            pdf: 1.0 / self.solid_angle(),
        })
    }
}

impl Warp for SphericalParallelogram {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::SolidAngle
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        let (half, v) = self.choose(u);
        Some(Sampled {
            value: half.sample_direction(v),
            pdf: 1.0 / self.solid_angle(),
        })
    }
    fn pdf(&self, w: &DVec3) -> f64 {
        if self.halves.iter().any(|h| h.contains(*w)) {
            1.0 / self.solid_angle()
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn an_octant_subtends_its_eighth_and_samples_inside_it() {
        // The triangle (x, y, z) from the origin: the octant, Ω = 4π/8.
        let t = SphericalTriangle::new(DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z).unwrap();
        assert!((t.solid_angle() - PI / 2.0).abs() < 1e-14);
        for i in 0..100 {
            let u = DVec2::new((i as f64 + 0.5) / 100.0, (i as f64 * 0.618_034).fract());
            let w = t.sample_direction(u);
            assert!(
                w.min_element() >= -1e-12 && (w.length() - 1.0).abs() < 1e-12,
                "{w}"
            );
            let p = t.sample_point(u).unwrap().value;
            assert!((p.x + p.y + p.z - 1.0).abs() < 1e-12 && p.min_element() >= -1e-12);
        }
        // u₀ = 1 reaches C's side: the far arc B C.
        let w = t.sample_direction(DVec2::new(1.0, 0.5));
        assert!(w.x.abs() < 1e-9, "{w}");
        assert!(
            SphericalTriangle::new(DVec3::new(0.2, 0.2, 0.6), DVec3::X, DVec3::Y, DVec3::Z)
                .is_none()
        );
    }
}
