//! The sensors a suite can place: their parameters and how they are built. The closed
//! form of their measurements in an analytic scene is the sensor's own
//! ([`crate::sensors::Sensor::closed_form`]).

use super::error::{check, FieldError};
use super::locate::JsonPath;
use super::registry::registry;
use crate::scene::named::AnalyticScene;
use crate::scene::{PrimitiveId, Scene};
use crate::sensors::{
    DiskRegion, IrradianceMeter, PinholeCamera, RadianceMeter, RectangleRegion, Sensor, SensorError,
};
use glam::DVec3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A built sensor.
pub struct BuiltSensor {
    pub sensor: Box<dyn Sensor>,
}

impl BuiltSensor {
    /// The closed form of every measurement, or why it is not known
    /// ([`Sensor::closed_form`]).
    pub fn closed_form(&self, analytic: &dyn AnalyticScene) -> Result<Vec<f64>, String> {
        self.sensor.closed_form(analytic).map_err(|e| e.to_string())
    }
}

/// What each sensor kind does.
pub trait SensorRecipe {
    /// What it measures, in words (for `furnace list`).
    fn summary(&self) -> &'static str;
    fn check(&self, at: &JsonPath) -> Result<(), FieldError>;
    fn build(&self, scene: &Scene) -> Result<BuiltSensor, SensorError>;
}

registry! {
    /// A sensor: where a measurement `I = ⟨We, Li⟩` is taken.
    pub enum SensorSpec: dyn SensorRecipe {
        /// The radiance arriving at a point from one direction (a delta in position and direction).
        "radiance_meter" => RadianceMeterSpec(RadianceMeterSpec),
        /// The mean irradiance over a region of a primitive.
        "irradiance_meter" => IrradianceMeterSpec(IrradianceMeterSpec),
        /// A pinhole camera: the mean radiance over each pixel (a delta in position).
        "pinhole" => PinholeSpec(PinholeSpec),
    }
}

fn v3(a: [f64; 3]) -> DVec3 {
    DVec3::from_array(a)
}

/// A radiance meter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RadianceMeterSpec {
    /// Where the meter is.
    pub position: [f64; 3],
    /// The direction it looks in (towards where the light comes from); any length.
    pub direction: [f64; 3],
    /// Put the meter on this primitive (at its point nearest `position`) instead of in
    /// free space.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub on_primitive: Option<usize>,
}

impl Default for RadianceMeterSpec {
    fn default() -> Self {
        Self {
            position: [0.2, -0.1, 0.3],
            direction: [1.0, 2.0, -0.5],
            on_primitive: None,
        }
    }
}

impl SensorRecipe for RadianceMeterSpec {
    fn summary(&self) -> &'static str {
        "Li(p, ω): radiance arriving at `position` from `direction`"
    }
    fn check(&self, at: &JsonPath) -> Result<(), FieldError> {
        check::point(at, "position", self.position)?;
        check::direction(at, "direction", self.direction)
    }
    fn build(&self, scene: &Scene) -> Result<BuiltSensor, SensorError> {
        let (p, d) = (v3(self.position), v3(self.direction));
        let meter = match self.on_primitive {
            Some(i) => RadianceMeter::on_surface(scene, PrimitiveId(i), p, d)?,
            None => RadianceMeter::new(p, d)?,
        };
        Ok(BuiltSensor {
            sensor: Box::new(meter),
        })
    }
}

/// The region of a primitive an irradiance meter averages over.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum RegionSpec {
    /// A disk lying on the primitive.
    Disk {
        center: [f64; 3],
        /// The front side's normal.
        normal: [f64; 3],
        radius: f64,
    },
    /// The parallelogram `corner + a e1 + b e2`, `a, b ∈ [0, 1]`, front normal `e1 × e2`.
    Rectangle {
        corner: [f64; 3],
        e1: [f64; 3],
        e2: [f64; 3],
    },
    /// The whole primitive, front side along its normal.
    Whole,
}

/// An irradiance meter on a primitive.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct IrradianceMeterSpec {
    /// Index of the primitive it lies on (0 is the receiving plane of every
    /// "plane under a light" scene).
    pub primitive: usize,
    pub region: RegionSpec,
}

impl Default for IrradianceMeterSpec {
    fn default() -> Self {
        Self {
            primitive: 0,
            region: RegionSpec::Disk {
                center: [0.0; 3],
                normal: [0.0, 0.0, 1.0],
                radius: 0.25,
            },
        }
    }
}

impl SensorRecipe for IrradianceMeterSpec {
    fn summary(&self) -> &'static str {
        "(1/|A|) ∫_A E dA: mean irradiance over a region of a primitive"
    }
    fn check(&self, at: &JsonPath) -> Result<(), FieldError> {
        let at = at.key("region");
        match &self.region {
            RegionSpec::Disk {
                center,
                normal,
                radius,
            } => check::disk(&at.key("disk"), *center, *normal, *radius),
            RegionSpec::Rectangle { corner, e1, e2 } => {
                check::parallelogram(&at.key("rectangle"), *corner, *e1, *e2)
            }
            RegionSpec::Whole => Ok(()),
        }
    }
    fn build(&self, scene: &Scene) -> Result<BuiltSensor, SensorError> {
        let id = PrimitiveId(self.primitive);
        let meter = match &self.region {
            RegionSpec::Disk {
                center,
                normal,
                radius,
            } => IrradianceMeter::new(
                scene,
                id,
                DiskRegion::new(v3(*center), v3(*normal), *radius)?,
            )?,
            RegionSpec::Rectangle { corner, e1, e2 } => IrradianceMeter::new(
                scene,
                id,
                RectangleRegion::new(v3(*corner), v3(*e1), v3(*e2))?,
            )?,
            RegionSpec::Whole => IrradianceMeter::whole(scene, id)?,
        };
        Ok(BuiltSensor {
            sensor: Box::new(meter),
        })
    }
}

/// A pinhole camera.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PinholeSpec {
    pub position: [f64; 3],
    /// The optical axis.
    pub forward: [f64; 3],
    /// Fixes the roll; must not be parallel to `forward`.
    pub up: [f64; 3],
    /// Horizontal field of view in degrees, in (0, 180).
    pub fov_degrees: f64,
    /// Pixels across, in [1, 1048576].
    pub width: usize,
    /// Pixels down, in [1, 1048576].
    pub height: usize,
}

impl Default for PinholeSpec {
    fn default() -> Self {
        Self {
            position: [0.0, 0.0, 1.0],
            forward: [0.0, 0.0, -1.0],
            up: [0.0, 1.0, 0.0],
            fov_degrees: 33.4,
            width: 2,
            height: 2,
        }
    }
}

impl SensorRecipe for PinholeSpec {
    fn summary(&self) -> &'static str {
        "mean radiance over each pixel's patch of the image plane"
    }
    fn check(&self, at: &JsonPath) -> Result<(), FieldError> {
        check::point(at, "position", self.position)?;
        check::direction(at, "forward", self.forward)?;
        check::direction(at, "up", self.up)?;
        check::within(
            at,
            "fov_degrees",
            self.fov_degrees,
            |v| v > 0.0 && v < 180.0,
            "(0, 180)",
        )?;
        for (field, n) in [("width", self.width), ("height", self.height)] {
            if !(1..=1 << 20).contains(&n) {
                return Err(FieldError::new(
                    at.key(field),
                    format!("{n} is outside [1, 1048576]"),
                ));
            }
        }
        Ok(())
    }
    fn build(&self, _scene: &Scene) -> Result<BuiltSensor, SensorError> {
        let cam = PinholeCamera::new(
            v3(self.position),
            v3(self.forward),
            v3(self.up),
            self.fov_degrees.to_radians(),
            self.width,
            self.height,
        )?;
        Ok(BuiltSensor {
            sensor: Box::new(cam),
        })
    }
}
