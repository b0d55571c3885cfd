//! Planar regions on a surface of the scene, over which an irradiance meter averages.
//! Each samples points uniformly by area (density `1/|A|`, from [`crate::space::sample`]).

use super::error::{finite_point, positive, unit_vector, SensorError};
use crate::scene::shape::Shape;
use crate::space::sample::{
    sample_uniform_disk_concentric, UniformDisk, UniformParallelogram, Warp,
};
use crate::space::Frame;
use glam::{DVec2, DVec3};
use std::fmt::Debug;
use std::sync::Arc;

/// A flat region with a front side.
pub trait Region: Send + Sync + Debug {
    /// `|A|`.
    fn area(&self) -> f64;
    /// Unit normal of the front side at the point `p` of the region.
    fn normal_at(&self, p: DVec3) -> DVec3;
    /// A point uniform by area (density `1/|A|`).
    fn sample(&self, u: DVec2) -> DVec3;
    /// Whether `p` lies in the region (within rounding of its plane).
    fn contains(&self, p: DVec3) -> bool;
    /// Points that must lie on the surface the region is placed on (centre and rim).
    fn outline(&self) -> Vec<DVec3>;
    fn name(&self) -> String;

    /// A smooth map `u ↦ (p(u), w(u))` from `[0, 1)²` onto the region, for quadrature of
    /// closed forms over it: `(1/|A|) ∫_A g dA = ∫_{[0,1)²} w(u) g(p(u)) du` (`w` is the
    /// map's area element over `|A|`). The default is [`Region::sample`] with `w = 1`,
    /// right for a sampler uniform by area that is smooth in `u`.
    fn quadrature_point(&self, u: DVec2) -> (DVec3, f64) {
        (self.sample(u), 1.0)
    }

    /// The shape the region is the whole of, if it is one ([`PrimitiveRegion`]): its
    /// points are the shape's, its front normal the shape's normal.
    fn whole_shape(&self) -> Option<&Arc<dyn Shape>> {
        None
    }
}

/// A disk of radius `r` about `center` with front normal `normal`.
#[derive(Clone, Copy, Debug)]
pub struct DiskRegion {
    warp: UniformDisk,
    /// The frame of the normal, built once ([`UniformDisk`]'s sampling, without
    /// rebuilding it per point).
    frame: Frame,
}

impl DiskRegion {
    pub fn new(center: DVec3, normal: DVec3, radius: f64) -> Result<Self, SensorError> {
        let warp = UniformDisk {
            center: finite_point("meter centre", center)?,
            normal: unit_vector("meter normal", normal)?,
            radius: positive("meter radius", radius)?,
        };
        Ok(Self {
            warp,
            frame: Frame::from_normal(warp.normal),
        })
    }
    pub fn center(&self) -> DVec3 {
        self.warp.center
    }
    /// The front side's unit normal.
    pub fn normal(&self) -> DVec3 {
        self.warp.normal
    }
    pub fn radius(&self) -> f64 {
        self.warp.radius
    }

    /// The `z` that every point of [`Region::sample`] has exactly, when the frame's
    /// tangents have `s_z = t_z = 0`: `z = c_z + ((d₁ s_z + d₂ t_z) + 0·n_z)` adds a
    /// signed zero to `c_z`, which is `c_z` for `c_z ≠ 0`, `+0` for `c_z = +0`, and `+0`
    /// for `c_z = −0` when `n_z > 0` (the zero added is then `+0`).
    pub(crate) fn exact_height(&self) -> Option<f64> {
        let (f, cz) = (&self.frame, self.warp.center.z);
        if f.s.z != 0.0 || f.t.z != 0.0 {
            None
        } else if cz != 0.0 {
            Some(cz)
        } else {
            (cz.to_bits() == 0 || f.n.z > 0.0).then_some(0.0)
        }
    }
}

impl Region for DiskRegion {
    fn area(&self) -> f64 {
        1.0 / self.warp.area_pdf()
    }
    fn normal_at(&self, _p: DVec3) -> DVec3 {
        self.warp.normal
    }
    /// [`UniformDisk`]'s point, in the frame built once.
    #[inline]
    fn sample(&self, u: DVec2) -> DVec3 {
        let d = self.warp.radius * sample_uniform_disk_concentric(u);
        self.warp.center + self.frame.to_world(d.extend(0.0))
    }
    fn contains(&self, p: DVec3) -> bool {
        self.warp.pdf(&p) > 0.0
    }
    fn outline(&self) -> Vec<DVec3> {
        let f = crate::space::Frame::from_normal(self.warp.normal);
        let r = self.warp.radius;
        let c = self.warp.center;
        vec![c, c + r * f.s, c - r * f.s, c + r * f.t, c - r * f.t]
    }
    fn name(&self) -> String {
        format!("disk of radius {}", self.warp.radius)
    }
    /// Polar coordinates `p = c + R s (cos φ t₁ + sin φ t₂)`, `s = u₁`, `φ = 2π u₂`, with
    /// `w = 2s` (the area element `R² s ds dφ` over `πR²`): smooth in `u`, unlike the
    /// area-uniform `s = √u₁`.
    fn quadrature_point(&self, u: DVec2) -> (DVec3, f64) {
        let f = crate::space::Frame::from_normal(self.warp.normal);
        let (c, r) = (self.warp.center, self.warp.radius);
        let (s, phi) = (u.x, 2.0 * std::f64::consts::PI * u.y);
        (c + r * s * (phi.cos() * f.s + phi.sin() * f.t), 2.0 * s)
    }
}

/// The parallelogram `corner + a e₁ + b e₂`, `a, b ∈ [0, 1]`; front normal `e₁ × e₂`.
#[derive(Clone, Copy, Debug)]
pub struct RectangleRegion {
    warp: UniformParallelogram,
    normal: DVec3,
}

impl RectangleRegion {
    pub fn new(corner: DVec3, e1: DVec3, e2: DVec3) -> Result<Self, SensorError> {
        let corner = finite_point("meter corner", corner)?;
        let e1 = finite_point("meter edge e₁", e1)?;
        let e2 = finite_point("meter edge e₂", e2)?;
        let cross = e1.cross(e2);
        positive("meter area |e₁ × e₂|", cross.length())?;
        Ok(Self {
            warp: UniformParallelogram {
                corner,
                edge_u: e1,
                edge_v: e2,
            },
            normal: cross.normalize(),
        })
    }

    /// The axis-aligned square `[c − s, c + s]² × {z}` facing `+z`.
    pub fn square_xy(center: DVec3, half_size: f64) -> Result<Self, SensorError> {
        let s = positive("meter half-size", half_size)?;
        Self::new(
            center - DVec3::new(s, s, 0.0),
            DVec3::new(2.0 * s, 0.0, 0.0),
            DVec3::new(0.0, 2.0 * s, 0.0),
        )
    }
    pub fn corner(&self) -> DVec3 {
        self.warp.corner
    }
    /// The edge `e₁` (`a` runs along it).
    pub fn e1(&self) -> DVec3 {
        self.warp.edge_u
    }
    /// The edge `e₂` (`b` runs along it).
    pub fn e2(&self) -> DVec3 {
        self.warp.edge_v
    }
    /// The front side's unit normal `e₁ × e₂ / |e₁ × e₂|`.
    pub fn normal(&self) -> DVec3 {
        self.normal
    }

    /// The `z` that every point of [`Region::sample`] has exactly (`u ∈ [0, 1)²`), when
    /// `e₁_z = e₂_z = 0`: `z = (p₀_z + u₁ e₁_z) + u₂ e₂_z` is `p₀_z` for `p₀_z ≠ 0` and
    /// `+0` for `p₀_z = +0`.
    pub(crate) fn exact_height(&self) -> Option<f64> {
        let (cz, a, b) = (self.warp.corner.z, self.warp.edge_u.z, self.warp.edge_v.z);
        if a != 0.0 || b != 0.0 {
            None
        } else if cz != 0.0 {
            Some(cz)
        } else {
            (cz.to_bits() == 0).then_some(0.0)
        }
    }
}

impl Region for RectangleRegion {
    fn area(&self) -> f64 {
        self.warp.area()
    }
    fn normal_at(&self, _p: DVec3) -> DVec3 {
        self.normal
    }
    #[inline]
    fn sample(&self, u: DVec2) -> DVec3 {
        self.warp.sample(u).map_or(self.warp.corner, |s| s.value)
    }
    fn contains(&self, p: DVec3) -> bool {
        self.warp.pdf(&p) > 0.0
    }
    fn outline(&self) -> Vec<DVec3> {
        let (c, a, b) = (self.warp.corner, self.warp.edge_u, self.warp.edge_v);
        vec![c + 0.5 * (a + b), c, c + a, c + b, c + a + b]
    }
    fn name(&self) -> String {
        format!("rectangle of area {}", self.area())
    }
    /// `p = corner + u₁ e₁ + u₂ e₂`, `w = 1`.
    fn quadrature_point(&self, u: DVec2) -> (DVec3, f64) {
        let (c, a, b) = (self.warp.corner, self.warp.edge_u, self.warp.edge_v);
        (c + u.x * a + u.y * b, 1.0)
    }
}

/// The whole surface of one primitive, front side along its normal (e.g. the inside of
/// the furnace sphere); sampled by the shape's area sampler.
#[derive(Clone, Debug)]
pub struct PrimitiveRegion {
    shape: Arc<dyn Shape>,
}

impl PrimitiveRegion {
    pub fn new(shape: Arc<dyn Shape>) -> Self {
        Self { shape }
    }
    pub fn shape(&self) -> &Arc<dyn Shape> {
        &self.shape
    }
}

impl Region for PrimitiveRegion {
    fn area(&self) -> f64 {
        self.shape.area()
    }
    fn normal_at(&self, p: DVec3) -> DVec3 {
        self.shape.project(p).normal
    }
    fn sample(&self, u: DVec2) -> DVec3 {
        self.shape.sample_area(u).point
    }
    /// Every point of the primitive (the meter checks the primitive itself).
    fn contains(&self, _p: DVec3) -> bool {
        true
    }
    /// A few points of the primitive, so that a meter on the wrong primitive is refused.
    fn outline(&self) -> Vec<DVec3> {
        [(0.1, 0.2), (0.5, 0.5), (0.9, 0.7), (0.3, 0.95)]
            .map(|(a, b)| self.shape.sample_area(DVec2::new(a, b)).point)
            .to_vec()
    }
    fn name(&self) -> String {
        format!("whole {}", self.shape.name())
    }
    fn whole_shape(&self) -> Option<&Arc<dyn Shape>> {
        Some(&self.shape)
    }
}
