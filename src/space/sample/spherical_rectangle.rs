//! Directions towards a rectangle, uniform in the solid angle it subtends at a point: the
//! area-preserving parameterisation of Ureña, Fajardo & King, "An Area-Preserving
//! Parametrization for Spherical Rectangles", EGSR 2013 (CGF 32(4)), §3 (the solid angle
//! as the sum of the four inner angles less 2π) and §4 (its inverse, one coordinate at a
//! time).

use super::{Measure, Sampled, Warp};
use glam::{DVec2, DVec3};
use std::f64::consts::TAU;

/// How far from its plane (relative to the rectangle's and the origin's magnitude, in
/// machine epsilons) `origin` must be: a point of the plane sees the rectangle edge-on
/// (solid angle 0), and a point within rounding of it sees a spherical rectangle made of
/// rounding errors.
const PLANE_ULPS: f64 = 64.0;

/// Smallest solid angle sampled (sr). The inner angles sum to `2π + S`, so `S` from them
/// loses about `ε/S` to cancellation (measured against Van Oosterom & Strackee's formula:
/// 1.8e-12 at `S = 1e-4`, 9.5e-10 at 1e-6, 8.6e-8 at 1e-8), and so does the map
/// `S u₀ + k`. Below 1e-6 sr the rectangle is sampled by area, whose density in solid
/// angle is then constant across it to `O(size/distance)`.
pub const MIN_RECTANGLE_SOLID_ANGLE: f64 = 1e-6;

/// The solid angle of the spherical triangle of unit vectors `a, b, c`:
/// `tan(Ω/2) = |a·(b × c)| / (1 + a·b + b·c + c·a)` (Van Oosterom & Strackee, "The Solid
/// Angle of a Plane Triangle", IEEE Trans. Biomed. Eng. BME-30(2), 1983).
pub fn triangle_solid_angle(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let numerator = a.dot(b.cross(c)).abs();
    let denominator = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
    2.0 * numerator.atan2(denominator)
}

/// The rectangle `corner + a e₁ + b e₂` (`e₁ ⟂ e₂`, `a, b ∈ [0, 1]`) seen from `origin`,
/// sampled uniformly in solid angle: density `1/S`. Values are world-space unit directions;
/// [`SphericalRectangle::sample_point`] gives the point on the rectangle itself.
///
/// In the frame of the paper (`x̂ ∥ e₁`, `ŷ ∥ e₂`, `ẑ` away from the rectangle) the
/// rectangle is `[x₀, x₁] × [y₀, y₁] × {z₀}`, `z₀ < 0`.
#[derive(Clone, Copy, Debug)]
pub struct SphericalRectangle {
    origin: DVec3,
    x: DVec3,
    y: DVec3,
    z: DVec3,
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    z0: f64,
    /// `n₀·ẑ` and `n₂·ẑ` of the planes through the origin and the edges `y = y₀`, `y = y₁`.
    b0: f64,
    b1: f64,
    /// `2π − γ₂ − γ₃`, the solid angle's constant part.
    k: f64,
    solid_angle: f64,
}

impl SphericalRectangle {
    /// `None` where the rectangle offers no solid-angle sampling from `origin`: edges not
    /// perpendicular (to 1e-12 relative) or degenerate, `origin` within rounding of the
    /// rectangle's plane, or a solid angle below [`MIN_RECTANGLE_SOLID_ANGLE`]; sample
    /// such a rectangle by area.
    pub fn new(origin: DVec3, corner: DVec3, e1: DVec3, e2: DVec3) -> Option<Self> {
        let (w, h) = (e1.length(), e2.length());
        if !(w > 0.0 && h > 0.0 && e1.dot(e2).abs() <= 1e-12 * w * h) {
            return None;
        }
        let (x, y) = (e1 / w, e2 / h);
        let mut z = x.cross(y);
        let d = corner - origin;
        let mut z0 = d.dot(z);
        let magnitude = origin.abs().max_element() + corner.abs().max_element() + w + h;
        if z0.is_nan() || z0.abs() <= PLANE_ULPS * f64::EPSILON * magnitude {
            return None;
        }
        if z0 > 0.0 {
            z = -z;
            z0 = -z0;
        }
        let (x0, y0) = (d.dot(x), d.dot(y));
        let (x1, y1) = (x0 + w, y0 + h);
        let v00 = DVec3::new(x0, y0, z0);
        let v01 = DVec3::new(x0, y1, z0);
        let v10 = DVec3::new(x1, y0, z0);
        let v11 = DVec3::new(x1, y1, z0);
        let n0 = v00.cross(v10).normalize();
        let n1 = v10.cross(v11).normalize();
        let n2 = v11.cross(v01).normalize();
        let n3 = v01.cross(v00).normalize();
        // The angle between −a and b as atan2(|a × b|, −a·b): accurate near 0 and π, where
        // acos loses half the digits (the corners of a rectangle seen from next to its edge).
        let angle = |a: DVec3, b: DVec3| a.cross(b).length().atan2(-a.dot(b));
        let (g0, g1, g2, g3) = (angle(n0, n1), angle(n1, n2), angle(n2, n3), angle(n3, n0));
        let k = TAU - g2 - g3;
        let solid_angle = g0 + g1 - k;
        (solid_angle >= MIN_RECTANGLE_SOLID_ANGLE && solid_angle.is_finite()).then_some(Self {
            origin,
            x,
            y,
            z,
            x0,
            x1,
            y0,
            y1,
            z0,
            b0: n0.z,
            b1: n2.z,
            k,
            solid_angle,
        })
    }

    /// The solid angle `S` the rectangle subtends.
    pub fn solid_angle(&self) -> f64 {
        self.solid_angle
    }

    /// The point of the rectangle whose direction is drawn by `u`, with density `1/S` in
    /// solid angle at the origin (Ureña et al. 2013, Algorithm 1: `S u₀` of solid angle
    /// fixes `x`, then `y` is uniform in the height `h = y/√(x² + y² + z₀²)`).
    pub fn sample_point(&self, u: DVec2) -> Sampled<DVec3> {
        let au = u.x * self.solid_angle + self.k;
        let fu = (au.cos() * self.b0 - self.b1) / au.sin();
        let cu = (1.0 / (fu * fu + self.b0 * self.b0).sqrt())
            .copysign(fu)
            .clamp(-1.0, 1.0);
        let xu = (-(cu * self.z0) / (1.0 - cu * cu).max(0.0).sqrt()).clamp(self.x0, self.x1);
        let d2 = xu * xu + self.z0 * self.z0;
        let d = d2.sqrt();
        let h0 = self.y0 / (d2 + self.y0 * self.y0).sqrt();
        let h1 = self.y1 / (d2 + self.y1 * self.y1).sqrt();
        let hv = h0 + u.y * (h1 - h0);
        let hv2 = hv * hv;
        let yv = if hv2 < 1.0 - 1e-12 {
            (hv * d / (1.0 - hv2).sqrt()).clamp(self.y0, self.y1)
        } else {
            self.y1
        };
        Sampled {
            value: self.origin + xu * self.x + yv * self.y + self.z0 * self.z,
            pdf: 1.0 / self.solid_angle,
        }
    }
}

impl Warp for SphericalRectangle {
    type Value = DVec3;
    fn measure(&self) -> Measure {
        Measure::SolidAngle
    }
    fn sample(&self, u: DVec2) -> Option<Sampled<DVec3>> {
        let s = self.sample_point(u);
        let w = (s.value - self.origin).normalize();
        w.is_finite().then_some(Sampled {
            value: w,
            pdf: s.pdf,
        })
    }
    /// `1/S` where the ray from the origin along `w` crosses the rectangle.
    fn pdf(&self, w: &DVec3) -> f64 {
        let wz = w.dot(self.z);
        if wz.is_nan() || wz >= 0.0 {
            return 0.0;
        }
        let t = self.z0 / wz;
        let (px, py) = (t * w.dot(self.x), t * w.dot(self.y));
        let slack = 1e-12 * (self.x1 - self.x0 + self.y1 - self.y0);
        let inside = px >= self.x0 - slack
            && px <= self.x1 + slack
            && py >= self.y0 - slack
            && py <= self.y1 + slack;
        if inside {
            1.0 / self.solid_angle
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solid_angle_of_a_square_seen_from_above_its_centre() {
        // A square of side 2 at height 1 above its centre: S = 4 asin(1/3) = 2π/3
        // (Ureña et al.'s eq. for a square; the cube's face from its centre).
        let r = SphericalRectangle::new(
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::ZERO,
            2.0 * DVec3::X,
            2.0 * DVec3::Y,
        )
        .unwrap();
        assert!(
            (r.solid_angle() - TAU / 3.0).abs() < 1e-14,
            "{}",
            r.solid_angle()
        );
        // Corners of u map to the rectangle's corners.
        for (u, corner) in [
            (DVec2::new(0.0, 0.0), DVec3::new(0.0, 0.0, 0.0)),
            (DVec2::new(1.0, 1.0), DVec3::new(2.0, 2.0, 0.0)),
        ] {
            let p = r.sample_point(u).value;
            assert!((p - corner).length() < 1e-9, "{u} → {p}");
        }
    }

    #[test]
    fn no_sampling_from_the_plane_or_of_a_skewed_parallelogram() {
        let (c, e1, e2) = (DVec3::ZERO, DVec3::X, DVec3::Y);
        assert!(SphericalRectangle::new(DVec3::new(0.5, 0.5, 0.0), c, e1, e2).is_none());
        assert!(SphericalRectangle::new(DVec3::new(3.0, 0.5, 0.0), c, e1, e2).is_none());
        assert!(SphericalRectangle::new(DVec3::new(0.5, 0.5, 1.0), c, e1, e1 + e2).is_none());
        // Below the plane the rectangle is seen from its back: the same solid angle.
        let above = SphericalRectangle::new(DVec3::new(0.2, 0.3, 0.7), c, e1, e2).unwrap();
        let below = SphericalRectangle::new(DVec3::new(0.2, 0.3, -0.7), c, e1, e2).unwrap();
        assert!((above.solid_angle() - below.solid_angle()).abs() < 1e-15);
    }
}
