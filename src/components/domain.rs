//! Parameterisations `q = (q₀, q₁)` of a sampler's domain, with the density of the domain's
//! measure in `q`, the histogram rectangle of the chi-square test and the support of the
//! normalisation integral (the approach of Mitsuba's `chi2.py`, Jakob et al.).
//!
//! Spherical: `q = (1 − cos θ, φ)` about an axis, `dσ = dq₀ dq₁` and `dσ⊥ = |1 − q₀| dq₀
//! dq₁`; disk: polar `dA = ρ dq₀ dq₁`; triangle: `p = p₀ + s (e₁ + t (e₂ − e₁))`,
//! `dA = 2A s ds dt`; parallelogram: `dA = |u × v| da db`.

use super::ComponentError;
use crate::space::sample::{UniformDisk, UniformParallelogram, UniformTriangle};
use crate::space::{Frame, Measure};
use crate::stats::Chi2Domain;
use glam::DVec3;
use std::f64::consts::PI;

/// Which kind of domain, with its geometry (a closed set).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    /// Directions about `frame.n`.
    Spherical { frame: Frame },
    /// A disk about `center` in the plane of `frame`.
    Disk { center: DVec3, frame: Frame },
    /// A triangle `p0 + s (e1 + t (e2 − e1))`.
    Triangle { p0: DVec3, e1: DVec3, e2: DVec3 },
    /// A parallelogram `corner + a u + b v`.
    Parallelogram { corner: DVec3, u: DVec3, v: DVec3 },
}

/// A sampler's domain as a 2-D parameterisation, with the chi-square histogram over it.
///
/// The histogram rectangle is larger than the support where a sampler could stray (so
/// that samples outside the support land in cells of zero expected count and fail the
/// test), with the support's edges on cell edges.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    kind: Kind,
    histogram: Chi2Domain,
    resolution: [usize; 2],
    support: Chi2Domain,
}

fn rect(x: [f64; 2], y: [f64; 2]) -> Chi2Domain {
    Chi2Domain { x, y }
}

impl Domain {
    /// The hemisphere about `normal` (histogram to `1 − cos θ = 1.9`, 19 × 39 cells).
    pub fn hemisphere(normal: DVec3) -> Self {
        Self::spherical(normal, 1.9, 1.0, [19, 39])
    }

    /// The whole sphere of directions (about `z`, 21 × 41 cells).
    pub fn sphere() -> Self {
        Self::sphere_about(DVec3::Z)
    }

    /// The whole sphere of directions, `θ` measured from `axis` (21 × 41 cells).
    pub fn sphere_about(axis: DVec3) -> Self {
        Self::spherical(axis, 2.0, 2.0, [21, 41])
    }

    /// The cap `1 − cos θ ≤ one_minus_cos_max` about `axis` (histogram to 1.4 times the
    /// cap, capped at 2; 21 × 39 cells).
    pub fn cone(axis: DVec3, one_minus_cos_max: f64) -> Self {
        Self::spherical(
            axis,
            (1.4 * one_minus_cos_max).min(2.0),
            one_minus_cos_max,
            [21, 39],
        )
    }

    fn spherical(
        axis: DVec3,
        histogram_max: f64,
        support_max: f64,
        resolution: [usize; 2],
    ) -> Self {
        Self {
            kind: Kind::Spherical {
                frame: Frame::from_normal(axis.normalize()),
            },
            histogram: rect([0.0, histogram_max], [0.0, 2.0 * PI]),
            resolution,
            support: rect([0.0, support_max], [0.0, 2.0 * PI]),
        }
    }

    /// A disk, in polar coordinates `(ρ, φ)` (histogram to 1.25 R, 25 × 31 cells).
    pub fn disk(disk: &UniformDisk) -> Self {
        Self {
            kind: Kind::Disk {
                center: disk.center,
                frame: Frame::from_normal(disk.normal),
            },
            histogram: rect([0.0, 1.25 * disk.radius], [0.0, 2.0 * PI]),
            resolution: [25, 31],
            support: rect([0.0, disk.radius], [0.0, 2.0 * PI]),
        }
    }

    /// A triangle, in `(s, t)` with `p = p₀ + s (e₁ + t (e₂ − e₁))` (25 × 21 cells).
    pub fn triangle(tri: &UniformTriangle) -> Self {
        Self {
            kind: Kind::Triangle {
                p0: tri.p0,
                e1: tri.p1 - tri.p0,
                e2: tri.p2 - tri.p0,
            },
            histogram: rect([0.0, 1.25], [-0.2, 1.2]),
            resolution: [25, 21],
            support: rect([0.0, 1.0], [0.0, 1.0]),
        }
    }

    /// A parallelogram, in `(a, b)` with `p = corner + a u + b v` (21 × 21 cells).
    pub fn parallelogram(par: &UniformParallelogram) -> Self {
        Self {
            kind: Kind::Parallelogram {
                corner: par.corner,
                u: par.edge_u,
                v: par.edge_v,
            },
            histogram: rect([-0.2, 1.2], [-0.2, 1.2]),
            resolution: [21, 21],
            support: rect([0.0, 1.0], [0.0, 1.0]),
        }
    }

    /// The same domain with another histogram resolution (odd, 3 ..= 401 per axis).
    pub fn with_resolution(mut self, resolution: [usize; 2]) -> Result<Self, ComponentError> {
        for (axis, n) in ["x", "y"].into_iter().zip(resolution) {
            if n % 2 == 0 || !(3..=401).contains(&n) {
                return Err(ComponentError::OutOfRange {
                    field: if axis == "x" {
                        "resolution[0]"
                    } else {
                        "resolution[1]"
                    },
                    value: n.to_string(),
                    allowed: "odd, in [3, 401]",
                });
            }
        }
        self.resolution = resolution;
        Ok(self)
    }

    /// Histogram cells along `q₀` and `q₁`.
    pub fn resolution(&self) -> [usize; 2] {
        self.resolution
    }

    /// The rectangle of the chi-square histogram in `q`.
    pub fn histogram(&self) -> Chi2Domain {
        self.histogram
    }

    /// The rectangle in `q` that the support maps from (for `∫ pdf = 1`).
    pub fn support(&self) -> Chi2Domain {
        self.support
    }

    /// A short description for reports.
    pub fn name(&self) -> &'static str {
        match self.kind {
            Kind::Spherical { .. } => "directions",
            Kind::Disk { .. } => "disk",
            Kind::Triangle { .. } => "triangle",
            Kind::Parallelogram { .. } => "parallelogram",
        }
    }

    /// The names of the coordinates `(q₀, q₁)`, for pictures.
    pub fn axis_names(&self) -> [&'static str; 2] {
        match self.kind {
            Kind::Spherical { .. } => ["1 − cos θ", "φ"],
            Kind::Disk { .. } => ["ρ", "φ"],
            Kind::Triangle { .. } => ["s", "t"],
            Kind::Parallelogram { .. } => ["a", "b"],
        }
    }

    /// The measures a density on this domain may be given in.
    pub fn accepts(&self, measure: Measure) -> Result<(), ComponentError> {
        let ok = match self.kind {
            Kind::Spherical { .. } => measure != Measure::Area,
            _ => measure == Measure::Area,
        };
        if ok {
            Ok(())
        } else {
            Err(ComponentError::Measure {
                domain: self.name(),
                measure,
                allowed: match self.kind {
                    Kind::Spherical { .. } => "solid angle or projected solid angle",
                    _ => "area",
                },
            })
        }
    }

    /// `q` of a value of the domain.
    pub fn coordinates(&self, v: DVec3) -> [f64; 2] {
        match self.kind {
            Kind::Spherical { frame } => {
                let l = frame.to_local(v);
                [0.5 * (v - frame.n).length_squared(), azimuth(l.x, l.y)]
            }
            Kind::Disk { center, frame } => {
                let l = frame.to_local(v - center);
                [l.truncate().length(), azimuth(l.x, l.y)]
            }
            Kind::Triangle { p0, e1, e2 } => {
                let n = e1.cross(e2);
                let d = v - p0;
                let b1 = d.cross(e2).dot(n) / n.length_squared();
                let b2 = e1.cross(d).dot(n) / n.length_squared();
                let s = b1 + b2;
                [s, if s == 0.0 { 0.0 } else { b2 / s }]
            }
            Kind::Parallelogram { corner, u, v: e } => {
                // Least squares in the plane of (u, v).
                let d = v - corner;
                let (uu, uv, vv) = (u.dot(u), u.dot(e), e.dot(e));
                let det = uu * vv - uv * uv;
                let (du, dv) = (d.dot(u), d.dot(e));
                [(vv * du - uv * dv) / det, (uu * dv - uv * du) / det]
            }
        }
    }

    /// The value of the domain at `q`.
    pub fn point(&self, q: [f64; 2]) -> DVec3 {
        match self.kind {
            Kind::Spherical { frame } => {
                let one_minus_cos = q[0];
                let sin = (one_minus_cos * (2.0 - one_minus_cos)).max(0.0).sqrt();
                frame.to_world(DVec3::new(
                    sin * q[1].cos(),
                    sin * q[1].sin(),
                    1.0 - one_minus_cos,
                ))
            }
            Kind::Disk { center, frame } => {
                center + frame.to_world(DVec3::new(q[0] * q[1].cos(), q[0] * q[1].sin(), 0.0))
            }
            Kind::Triangle { p0, e1, e2 } => p0 + q[0] * (e1 + q[1] * (e2 - e1)),
            Kind::Parallelogram { corner, u, v } => corner + q[0] * u + q[1] * v,
        }
    }

    /// `d(measure)/dq` at `q` (call [`Domain::accepts`] first: 0 for a measure the domain
    /// does not accept).
    pub fn jacobian(&self, q: [f64; 2], measure: Measure) -> f64 {
        match (self.kind, measure) {
            (Kind::Spherical { .. }, Measure::SolidAngle) => 1.0,
            (Kind::Spherical { .. }, Measure::ProjectedSolidAngle) => (1.0 - q[0]).abs(),
            (Kind::Disk { .. }, Measure::Area) => q[0],
            (Kind::Triangle { e1, e2, .. }, Measure::Area) => e1.cross(e2).length() * q[0],
            (Kind::Parallelogram { u, v, .. }, Measure::Area) => u.cross(v).length(),
            _ => 0.0,
        }
    }
}

/// `φ ∈ [0, 2π)`.
fn azimuth(x: f64, y: f64) -> f64 {
    let phi = y.atan2(x);
    if phi < 0.0 {
        phi + 2.0 * PI
    } else {
        phi
    }
}
