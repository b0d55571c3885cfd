//! A glass cube in a furnace: an axis-aligned [`SmoothDielectric`] box of index `n`
//! (faces outward: air on the front side, relative index `η = n`) inside the furnace
//! sphere of radius `R` whose wall emits `Le` and reflects with Lambertian albedo `ρ`.
//!
//! The closed form is the ball's ([`super::DielectricSphereInFurnace`]): a lossless
//! interface of any shape reproduces the uniform field `L∞ = Le/(1 − ρ)` in the air and
//! `n² L∞` in the glass (`L/η²` invariant; Veach 1997, §5.2), and the Neumann series
//! reaches it on every ray that leads to the wall. In a box the magnitudes `|d_x|, |d_y|,
//! |d_z|` of a direction survive every reflection off its faces, and a face of normal
//! `x` reflects totally iff `|d_x| < cos θc = √(1 − 1/n²)`. So a glass ray is trapped
//! (Neumann value 0) iff all three are below `cos θc`; otherwise it meets a face it can
//! leave by infinitely often and its value is `n² L∞`. Unlike in a ball, rays that reach
//! the wall do reflect totally on the other faces (a ray in along `x` hits the `y` and `z`
//! faces at grazing angles): this is the scene in which total internal reflection
//! matters. Irradiance on the wall and on the box's outer faces: `π L∞`.

use super::AnalyticScene;
use crate::scene::bsdf::{Lambertian, SmoothDielectric};
use crate::scene::check;
use crate::scene::emitter::DiffuseEmission;
use crate::scene::error::{SceneError, SceneResult};
use crate::scene::shape::{AxisAlignedBox, Orientation, Sphere};
use crate::scene::{Primitive, Scene, SceneBuilder, SurfacePoint};
use glam::DVec3;
use std::f64::consts::PI;
use std::sync::Arc;

/// The wall is primitive 0, the box's six faces primitives 1–6.
#[derive(Clone, Debug)]
pub struct DielectricBoxInFurnace {
    scene: Scene,
    le: f64,
    albedo: f64,
    index: f64,
}

/// A furnace sphere of `radius` about the origin (`Le ≥ 0`, `ρ ∈ [0, 1)`) holding the
/// glass box `[min, max]` of index `n ∈ [0.01, 100]`, whose corners must lie strictly
/// inside the wall.
pub fn dielectric_box_in_furnace(
    radius: f64,
    le: f64,
    albedo: f64,
    min: DVec3,
    max: DVec3,
    index: f64,
) -> SceneResult<DielectricBoxInFurnace> {
    let le = check::non_negative("radiance Le", le)?;
    let albedo = check::below_one("albedo ρ", albedo)?;
    let radius = check::length("furnace radius R", radius)?;
    let index = check::within("refractive index n", index, 1e-2, 100.0, "[0.01, 100]")?;
    let aabox = AxisAlignedBox::new(min, max, Orientation::Outward)?;
    let far = min.abs().max(max.abs()).length();
    if far >= radius * (1.0 - 1e-6) {
        return Err(SceneError::Configuration {
            name: "dielectric box",
            reason: format!(
                "its corners reach {far} from the centre: it must lie strictly inside the furnace of radius {radius}"
            ),
        });
    }
    let mut b = SceneBuilder::new();
    b.add(
        Primitive::new(
            Sphere::new(DVec3::ZERO, radius, Orientation::Inward)?,
            Lambertian::new(albedo)?,
        )
        .emitting(DiffuseEmission::new(le)?),
    );
    b.add_box(&aabox, Arc::new(SmoothDielectric::new(index)?), None);
    b.closed(true).unoccluded(false);
    Ok(DielectricBoxInFurnace {
        scene: b.build()?,
        le,
        albedo,
        index,
    })
}

impl DielectricBoxInFurnace {
    /// `L∞ = Le/(1 − ρ)`.
    pub fn air_radiance(&self) -> f64 {
        self.le / (1.0 - self.albedo)
    }
    /// `n² L∞`.
    pub fn glass_radiance(&self) -> f64 {
        self.index * self.index * self.air_radiance()
    }
    /// Whether a glass ray along `d` is trapped: every `|d_i| < √(1 − 1/n²)` (`n > 1`).
    pub fn trapped(&self, d: DVec3) -> bool {
        let d = d.normalize();
        let cos_c = (1.0 - 1.0 / (self.index * self.index)).max(0.0).sqrt();
        self.index > 1.0 && d.abs().max_element() < cos_c
    }
}

impl AnalyticScene for DielectricBoxInFurnace {
    fn name(&self) -> &'static str {
        "dielectric box in furnace"
    }
    fn scene(&self) -> &Scene {
        &self.scene
    }
    fn radiance(&self, x: &SurfacePoint, direction: DVec3) -> Option<f64> {
        let front = x.normal.dot(direction) > 0.0;
        Some(match (x.primitive.0, front) {
            (0, true) => self.air_radiance(),
            (0, false) => 0.0,
            (_, true) => self.air_radiance(),
            (_, false) if self.trapped(direction) => 0.0,
            (_, false) => self.glass_radiance(),
        })
    }
    /// `π L∞` on the wall and on the box's outer faces.
    fn irradiance(&self, _x: &SurfacePoint) -> Option<f64> {
        Some(PI * self.air_radiance())
    }
}
