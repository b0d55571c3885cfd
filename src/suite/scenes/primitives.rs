//! A scene from a list of primitives, materials and emitters. It has no closed form: a
//! case on it gives its expected values (with their source).

use super::{BuiltScene, SceneRecipe};
use crate::scene::bsdf::{
    Black, Bsdf, Lambertian, OutgoingLobe, ShadingNormalLambertian, SmoothDielectric,
};
use crate::scene::emitter::{CollimatedBeam, DiffuseEmission, Emission, PointLight};
use crate::scene::shape::{Disk, Orientation, Parallelogram, Shape, Sphere, Triangle};
use crate::scene::{Primitive, SceneBuilder, SceneError};
use crate::suite::error::{check, FieldError};
use crate::suite::locate::JsonPath;
use crate::suite::sensors::{RadianceMeterSpec, SensorSpec};
use glam::DVec3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A scene built from primitives and lights.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CustomScene {
    pub primitives: Vec<PrimitiveSpec>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub lights: Vec<LightSpec>,
    /// Declares that every ray leaving a surface hits a surface (an enclosure).
    #[serde(default)]
    pub closed: bool,
    /// Declares that no surface can block the segment between two others (skips
    /// visibility tests).
    #[serde(default)]
    pub unoccluded: bool,
}

impl Default for CustomScene {
    fn default() -> Self {
        Self {
            primitives: vec![PrimitiveSpec {
                shape: ShapeSpec::Sphere {
                    center: [0.0; 3],
                    radius: 1.0,
                    inward: true,
                },
                material: MaterialSpec::Lambertian { albedo: 0.5 },
                emission: Some(1.0),
            }],
            lights: Vec::new(),
            closed: true,
            unoccluded: true,
        }
    }
}

/// A shape with its material and optional uniform diffuse emission.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PrimitiveSpec {
    pub shape: ShapeSpec,
    pub material: MaterialSpec,
    /// Emitted radiance `Le`, in [0, ∞), on the side of the normal.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub emission: Option<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeSpec {
    Sphere {
        center: [f64; 3],
        radius: f64,
        /// Normals point inwards (seen from inside).
        #[serde(default)]
        inward: bool,
    },
    Disk {
        center: [f64; 3],
        normal: [f64; 3],
        radius: f64,
    },
    /// `corner + a e1 + b e2`, `a, b ∈ [0, 1]`; normal `e1 × e2`.
    Parallelogram {
        corner: [f64; 3],
        e1: [f64; 3],
        e2: [f64; 3],
    },
    /// Normal `(v1 − v0) × (v2 − v0)`.
    Triangle { vertices: [[f64; 3]; 3] },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum MaterialSpec {
    Black,
    Lambertian {
        /// In [0, 1].
        albedo: f64,
    },
    /// A non-reciprocal lobe about the outgoing direction (see `scene::bsdf`).
    OutgoingLobe {
        albedo: f64,
        exponent: f64,
    },
    /// A Lambertian BSDF with a shading normal tilted by `tilt_degrees` (not reciprocal).
    ShadingNormal {
        albedo: f64,
        tilt_degrees: f64,
    },
    /// A smooth dielectric interface (a delta BSDF: specular reflection and refraction)
    /// of relative index `eta` = index behind the normal / index in front, in [0.01, 100].
    Dielectric {
        eta: f64,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum LightSpec {
    /// An isotropic point light of intensity `intensity`.
    Point { position: [f64; 3], intensity: f64 },
    /// A collimated beam of irradiance `irradiance` and radius `radius`.
    Beam {
        origin: [f64; 3],
        direction: [f64; 3],
        radius: f64,
        irradiance: f64,
    },
}

fn v3(a: [f64; 3]) -> DVec3 {
    DVec3::from_array(a)
}

impl ShapeSpec {
    fn check(&self, at: &JsonPath) -> Result<(), FieldError> {
        match self {
            ShapeSpec::Sphere { center, radius, .. } => {
                let at = at.key("sphere");
                check::point(&at, "center", *center)?;
                check::positive(&at, "radius", *radius)
            }
            ShapeSpec::Disk {
                center,
                normal,
                radius,
            } => check::disk(&at.key("disk"), *center, *normal, *radius),
            ShapeSpec::Parallelogram { corner, e1, e2 } => {
                check::parallelogram(&at.key("parallelogram"), *corner, *e1, *e2)
            }
            ShapeSpec::Triangle { vertices } => {
                let at = at.key("triangle").key("vertices");
                for (i, v) in vertices.iter().enumerate() {
                    check::point(&at, &i.to_string(), *v)
                        .map_err(|e| FieldError::new(at.index(i), e.message))?;
                }
                Ok(())
            }
        }
    }

    fn build(&self) -> Result<Arc<dyn Shape>, SceneError> {
        Ok(match self {
            ShapeSpec::Sphere {
                center,
                radius,
                inward,
            } => {
                let o = if *inward {
                    Orientation::Inward
                } else {
                    Orientation::Outward
                };
                Arc::new(Sphere::new(v3(*center), *radius, o)?)
            }
            ShapeSpec::Disk {
                center,
                normal,
                radius,
            } => Arc::new(Disk::new(v3(*center), v3(*normal), *radius)?),
            ShapeSpec::Parallelogram { corner, e1, e2 } => {
                Arc::new(Parallelogram::new(v3(*corner), v3(*e1), v3(*e2))?)
            }
            ShapeSpec::Triangle {
                vertices: [a, b, c],
            } => Arc::new(Triangle::new(v3(*a), v3(*b), v3(*c))?),
        })
    }
}

impl MaterialSpec {
    fn check(&self, at: &JsonPath) -> Result<(), FieldError> {
        match self {
            MaterialSpec::Black => Ok(()),
            MaterialSpec::Lambertian { albedo } => {
                check::albedo(&at.key("lambertian"), "albedo", *albedo)
            }
            MaterialSpec::OutgoingLobe { albedo, exponent } => {
                check::albedo(&at.key("outgoing_lobe"), "albedo", *albedo)?;
                check::within(
                    &at.key("outgoing_lobe"),
                    "exponent",
                    *exponent,
                    |v| (0.0..=1000.0).contains(&v),
                    "[0, 1000]",
                )
            }
            MaterialSpec::ShadingNormal {
                albedo,
                tilt_degrees,
            } => {
                let at = at.key("shading_normal");
                check::albedo(&at, "albedo", *albedo)?;
                check::within(
                    &at,
                    "tilt_degrees",
                    *tilt_degrees,
                    |v| (0.0..90.0).contains(&v),
                    "[0, 90)",
                )
            }
            MaterialSpec::Dielectric { eta } => check::within(
                &at.key("dielectric"),
                "eta",
                *eta,
                |v| (1e-2..=100.0).contains(&v),
                "[0.01, 100]",
            ),
        }
    }

    fn build(&self) -> Result<Arc<dyn Bsdf>, SceneError> {
        Ok(match self {
            MaterialSpec::Black => Arc::new(Black),
            MaterialSpec::Lambertian { albedo } => Arc::new(Lambertian::new(*albedo)?),
            MaterialSpec::OutgoingLobe { albedo, exponent } => {
                Arc::new(OutgoingLobe::new(*albedo, *exponent)?)
            }
            MaterialSpec::ShadingNormal {
                albedo,
                tilt_degrees,
            } => Arc::new(ShadingNormalLambertian::new(
                *albedo,
                tilt_degrees.to_radians(),
            )?),
            MaterialSpec::Dielectric { eta } => Arc::new(SmoothDielectric::new(*eta)?),
        })
    }
}

impl SceneRecipe for CustomScene {
    fn closed_form(&self) -> &'static str {
        "none: the case gives its expected values and their source"
    }

    fn check(&self, at: &JsonPath) -> Result<(), FieldError> {
        if self.primitives.is_empty() && self.lights.is_empty() {
            return Err(FieldError::new(
                at.key("primitives"),
                "the scene has no primitives and no lights; add at least one",
            ));
        }
        for (i, p) in self.primitives.iter().enumerate() {
            let at = at.key("primitives").index(i);
            p.shape.check(&at.key("shape"))?;
            p.material.check(&at.key("material"))?;
            if let Some(le) = p.emission {
                check::non_negative(&at, "emission", le)?;
            }
        }
        // A closed enclosure that keeps all its light has an infinite answer, and a walk
        // in it never ends (the default roulette q = min(1, β/0.1) keeps every path of β = 1).
        let lossless = |m: &MaterialSpec| match m {
            MaterialSpec::Black => false,
            MaterialSpec::Lambertian { albedo }
            | MaterialSpec::OutgoingLobe { albedo, .. }
            | MaterialSpec::ShadingNormal { albedo, .. } => *albedo >= 1.0,
            MaterialSpec::Dielectric { .. } => true,
        };
        if self.closed
            && !self.primitives.is_empty()
            && self.primitives.iter().all(|p| lossless(&p.material))
        {
            return Err(FieldError::new(
                at.key("closed"),
                "a closed scene whose every surface has albedo 1 (or is a dielectric) keeps all its light: the answer is infinite and a path in it never ends; give some surface an albedo below 1, or open the scene (\"closed\": false)",
            ));
        }
        for (i, l) in self.lights.iter().enumerate() {
            let at = at.key("lights").index(i);
            match l {
                LightSpec::Point {
                    position,
                    intensity,
                } => {
                    check::point(&at.key("point"), "position", *position)?;
                    check::non_negative(&at.key("point"), "intensity", *intensity)?;
                }
                LightSpec::Beam {
                    origin,
                    direction,
                    radius,
                    irradiance,
                } => {
                    let at = at.key("beam");
                    check::point(&at, "origin", *origin)?;
                    check::direction(&at, "direction", *direction)?;
                    check::positive(&at, "radius", *radius)?;
                    check::non_negative(&at, "irradiance", *irradiance)?;
                }
            }
        }
        Ok(())
    }

    fn build(&self) -> Result<BuiltScene, SceneError> {
        let mut b = SceneBuilder::new();
        for p in &self.primitives {
            b.add(Primitive {
                shape: p.shape.build()?,
                bsdf: p.material.build()?,
                emission: match p.emission {
                    Some(le) => Some(Arc::new(DiffuseEmission::new(le)?) as Arc<dyn Emission>),
                    None => None,
                },
            });
        }
        for l in &self.lights {
            match l {
                LightSpec::Point {
                    position,
                    intensity,
                } => {
                    b.add_light(PointLight::new(v3(*position), *intensity)?);
                }
                LightSpec::Beam {
                    origin,
                    direction,
                    radius,
                    irradiance,
                } => {
                    b.add_light(CollimatedBeam::new(
                        v3(*origin),
                        v3(*direction),
                        *radius,
                        *irradiance,
                    )?);
                }
            }
        }
        b.closed(self.closed).unoccluded(self.unoccluded);
        Ok(BuiltScene {
            scene: b.build()?,
            analytic: None,
        })
    }

    fn example_sensors(&self) -> Vec<SensorSpec> {
        vec![SensorSpec::RadianceMeterSpec(RadianceMeterSpec::default())]
    }
}
