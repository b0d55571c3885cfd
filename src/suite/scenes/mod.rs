//! The scenes a suite can name: each named analytic scene with its parameters (defaults
//! in `Default`), or a scene built from a list of primitives ([`primitives`]).

mod dielectric;
mod enclosures;
mod planes;
mod primitives;

pub use dielectric::{DielectricBoxSpec, DielectricDiskSpec, DielectricSphereSpec};
pub use enclosures::{
    FurnaceBoxSpec, FurnaceSphereSpec, PartlyEmittingSphereSpec, SplitSphereSpec, ZoneSpec,
};
pub use planes::{
    PlaneUnderBeamSpec, PlaneUnderDiskSpec, PlaneUnderPointLightSpec, PlaneUnderRectangleSpec,
};
pub use primitives::{CustomScene, LightSpec, MaterialSpec, PrimitiveSpec, ShapeSpec};

use super::error::FieldError;
use super::locate::JsonPath;
use super::registry::registry;
use super::sensors::SensorSpec;
use crate::scene::named::AnalyticScene;
use crate::scene::{Scene, SceneError};

/// A built scene, with its closed forms when it has them.
pub struct BuiltScene {
    pub scene: Scene,
    pub analytic: Option<Box<dyn AnalyticScene>>,
}

impl BuiltScene {
    pub(crate) fn analytic(a: impl AnalyticScene + 'static) -> Self {
        Self {
            scene: a.scene().clone(),
            analytic: Some(Box::new(a)),
        }
    }
}

/// What each scene kind does.
pub trait SceneRecipe {
    /// Its closed form, in one line (for `furnace list` and the README).
    fn closed_form(&self) -> &'static str;
    /// Parameter ranges, naming the field.
    fn check(&self, at: &JsonPath) -> Result<(), FieldError>;
    fn build(&self) -> Result<BuiltScene, SceneError>;
    /// Sensors that fit this scene (for `furnace list` and the shipped suites).
    fn example_sensors(&self) -> Vec<SensorSpec>;
}

registry! {
    /// A scene: a named analytic scene with its parameters, or a list of primitives.
    pub enum SceneSpec: dyn SceneRecipe {
        /// The inside of a sphere whose wall emits `le` and reflects with albedo `albedo`.
        "furnace_sphere" => FurnaceSphere(FurnaceSphereSpec),
        /// The inside of the box [0, size] whose walls emit `le` and reflect with `albedo`.
        "furnace_box" => FurnaceBox(FurnaceBoxSpec),
        /// A sphere split at its equator into two zones of their own emission and albedo.
        "split_sphere" => SplitSphere(SplitSphereSpec),
        /// A sphere whose cap emits; all of it reflects with one albedo.
        "partly_emitting_sphere" => PartlyEmittingSphere(PartlyEmittingSphereSpec),
        /// A Lambertian plane under a parallel, coaxial disk light.
        "plane_under_disk" => PlaneUnderDisk(PlaneUnderDiskSpec),
        /// A Lambertian plane under a rectangle light, possibly tilted.
        "plane_under_rectangle" => PlaneUnderRectangle(PlaneUnderRectangleSpec),
        /// A Lambertian plane under an isotropic point light.
        "plane_under_point_light" => PlaneUnderPointLight(PlaneUnderPointLightSpec),
        /// A Lambertian plane under a collimated beam.
        "plane_under_beam" => PlaneUnderBeam(PlaneUnderBeamSpec),
        /// A smooth dielectric ball (index `index`) inside the furnace sphere.
        "dielectric_sphere_in_furnace" => DielectricSphereInFurnace(DielectricSphereSpec),
        /// A smooth dielectric axis-aligned box (index `index`) inside the furnace sphere.
        "dielectric_box_in_furnace" => DielectricBoxInFurnace(DielectricBoxSpec),
        /// A smooth dielectric disk between two black emitting hemispheres (glass below).
        "dielectric_disk_in_split_sphere" => DielectricDiskInSplitSphere(DielectricDiskSpec),
        /// A scene from a list of primitives, materials and emitters: no closed form, so the
        /// case gives its expected values.
        "primitives" => Primitives(CustomScene),
    }
}
