//! A glass interface between two black emitting hemispheres: the sphere of radius `R`
//! about the origin is cut at its equator into an upper cap emitting `Le₊` and a lower
//! cap emitting `Le₋`, both black (albedo 0); a [`SmoothDielectric`] disk of radius
//! `r < R` in the plane `z = 0` (normal `+z`) separates air above from glass of index `n`
//! below (relative index `η = n`). A configuration whose answer depends on the Fresnel
//! reflectance itself, not only on `R + T = 1` as in the furnaces.
//!
//! Radiance leaving a point of the disk along `ω` at angle `θ` from the normal: its
//! mirror ray goes back into the same half (to the cap on that side, which sends its `Le`
//! and reflects nothing) and its refracted ray into the other half (Veach 1997, §5.2 for
//! the factor `(η_o/η_i)²`; `F` the exact unpolarised Fresnel reflectance, Walter et al.
//! 2007, eq. 22):
//! - into the air (`θ` from `+z`): `F Le₊ + (1 − F) Le₋ / n²`;
//! - into the glass: `F Le₋ + n² (1 − F) Le₊`, and `Le₋` beyond the critical angle
//!   `sin θ > 1/n` (total internal reflection).
//!
//! A radiance meter whose ray meets the disk reads that; one whose ray meets a cap reads
//! the cap's `Le`. Checked with Fresnel's angle forms in `dielectric_disk_tests.rs`.

use super::AnalyticScene;
use crate::scene::bsdf::{Lambertian, SmoothDielectric};
use crate::scene::check;
use crate::scene::emitter::DiffuseEmission;
use crate::scene::error::{SceneError, SceneResult};
use crate::scene::shape::{Disk, Orientation, Sphere};
use crate::scene::{Primitive, Scene, SceneBuilder, SurfacePoint};
use glam::DVec3;

/// The upper cap is primitive 0, the lower cap 1, the disk 2.
#[derive(Clone, Debug)]
pub struct DielectricDiskInSplitSphere {
    scene: Scene,
    le_top: f64,
    le_bottom: f64,
    dielectric: SmoothDielectric,
}

/// Sphere `radius > 0`; `le_top`, `le_bottom ≥ 0`; disk radius in `(0, radius)`; glass
/// index `n ∈ [0.01, 100]` below the disk.
pub fn dielectric_disk_in_split_sphere(
    radius: f64,
    le_top: f64,
    le_bottom: f64,
    disk_radius: f64,
    index: f64,
) -> SceneResult<DielectricDiskInSplitSphere> {
    let radius = check::length("sphere radius R", radius)?;
    let le_top = check::non_negative("upper radiance Le₊", le_top)?;
    let le_bottom = check::non_negative("lower radiance Le₋", le_bottom)?;
    let disk_radius = check::length("disk radius r", disk_radius)?;
    let index = check::within("refractive index n", index, 1e-2, 100.0, "[0.01, 100]")?;
    if disk_radius >= radius * (1.0 - 1e-6) {
        return Err(SceneError::Configuration {
            name: "dielectric disk",
            reason: format!("its radius {disk_radius} must be below the sphere's radius {radius}"),
        });
    }
    let dielectric = SmoothDielectric::new(index)?;
    let mut b = SceneBuilder::new();
    for (axis, le) in [(DVec3::Z, le_top), (-DVec3::Z, le_bottom)] {
        b.add(
            Primitive::new(
                Sphere::cap(DVec3::ZERO, radius, axis, 0.0, Orientation::Inward)?,
                Lambertian::new(0.0)?,
            )
            .emitting(DiffuseEmission::new(le)?),
        );
    }
    b.add(Primitive::new(
        Disk::new(DVec3::ZERO, DVec3::Z, disk_radius)?,
        dielectric,
    ));
    b.closed(true).unoccluded(false);
    Ok(DielectricDiskInSplitSphere {
        scene: b.build()?,
        le_top,
        le_bottom,
        dielectric,
    })
}

impl DielectricDiskInSplitSphere {
    /// Radiance leaving the disk along the world direction `w` (see the module docs).
    pub fn disk_radiance(&self, w: DVec3) -> Option<f64> {
        let i = self.dielectric.interface(w.normalize())?;
        let n2 = self.dielectric.eta() * self.dielectric.eta();
        let f = i.reflectance;
        Some(if w.z > 0.0 {
            f * self.le_top + (1.0 - f) * self.le_bottom / n2
        } else {
            f * self.le_bottom + (1.0 - f) * n2 * self.le_top
        })
    }
}

impl AnalyticScene for DielectricDiskInSplitSphere {
    fn name(&self) -> &'static str {
        "dielectric disk in split sphere"
    }
    fn scene(&self) -> &Scene {
        &self.scene
    }
    fn radiance(&self, x: &SurfacePoint, direction: DVec3) -> Option<f64> {
        let front = x.normal.dot(direction) > 0.0;
        match (x.primitive.0, front) {
            (0, true) => Some(self.le_top),
            (1, true) => Some(self.le_bottom),
            (0 | 1, false) => Some(0.0),
            _ => self.disk_radiance(direction),
        }
    }
}
