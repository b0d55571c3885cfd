//! Named analytic scenes: each is a function of validated parameters and offers the
//! measurements it knows in closed form through [`AnalyticScene`].

mod beam;
mod dielectric_box;
mod dielectric_disk;
mod dielectric_sphere;
mod disk_light;
mod furnace;
mod lambert;
mod point_light;
mod receiver;
mod rect_light;
mod truncated;
mod zoned_sphere;

pub use beam::PlaneUnderBeam;
pub use dielectric_box::{dielectric_box_in_furnace, DielectricBoxInFurnace};
pub use dielectric_disk::{dielectric_disk_in_split_sphere, DielectricDiskInSplitSphere};
pub use dielectric_sphere::{dielectric_sphere_in_furnace, DielectricSphereInFurnace, BALL, WALL};
pub use disk_light::{disk_configuration_factor, PlaneUnderDisk};
pub use furnace::{furnace_box, furnace_sphere, Furnace};
pub use lambert::polygon_irradiance;
pub use point_light::PlaneUnderPointLight;
pub use rect_light::PlaneUnderRectangle;
pub use truncated::{BounceTerm, Truncated};
pub use zoned_sphere::{partly_emitting_sphere, split_sphere, TwoZoneSphere, Zone};

use super::{Scene, SurfacePoint};
use glam::DVec3;

/// A scene with answers in closed form. Each method returns `None` where the scene does
/// not know the answer (e.g. at points of a black light).
pub trait AnalyticScene: Send + Sync {
    fn name(&self) -> &'static str;
    fn scene(&self) -> &Scene;

    /// Exitant radiance `L(x, ω)` (the solution of `L = Le + T L`).
    fn radiance(&self, _x: &SurfacePoint, _direction: DVec3) -> Option<f64> {
        None
    }

    /// The `k`-bounce term `(Tᵏ Le)(x, ω)`.
    fn bounce_radiance(&self, _k: usize, _x: &SurfacePoint, _direction: DVec3) -> Option<f64> {
        None
    }

    /// Irradiance `E(x) = ∫ Li(x, ω) (n·ω) dσ(ω)` over the front hemisphere of `x`.
    fn irradiance(&self, _x: &SurfacePoint) -> Option<f64> {
        None
    }
}

#[cfg(test)]
mod dielectric_box_tests;
#[cfg(test)]
mod dielectric_disk_tests;
#[cfg(test)]
mod dielectric_sphere_tests;
#[cfg(test)]
mod light_quadrature_tests;
#[cfg(test)]
mod radiosity_tests;
