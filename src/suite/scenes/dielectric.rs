//! `dielectric_sphere_in_furnace` and `dielectric_box_in_furnace`: a smooth dielectric
//! ball or box inside the furnace sphere (issue 15; closed forms in
//! [`crate::scene::named::DielectricSphereInFurnace`] and
//! [`crate::scene::named::DielectricBoxInFurnace`]).

use super::{BuiltScene, SceneRecipe};
use crate::scene::named::{
    dielectric_box_in_furnace, dielectric_disk_in_split_sphere, dielectric_sphere_in_furnace,
};
use crate::scene::SceneError;
use crate::suite::error::{check, FieldError};
use crate::suite::locate::JsonPath;
use crate::suite::sensors::{IrradianceMeterSpec, RadianceMeterSpec, RegionSpec, SensorSpec};
use glam::DVec3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// `dielectric_sphere_in_furnace`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct DielectricSphereSpec {
    /// The furnace's radius, in (0, ∞).
    pub radius: f64,
    /// Emitted radiance of the wall, in [0, ∞).
    pub le: f64,
    /// Lambertian albedo of the wall, in [0, 1).
    pub albedo: f64,
    /// Centre of the ball (primitive 1); `|ball_center| + ball_radius < radius`.
    pub ball_center: [f64; 3],
    /// Radius of the ball, in (0, radius).
    pub ball_radius: f64,
    /// Refractive index of the ball relative to the air around it, in [0.01, 100].
    pub index: f64,
}

impl Default for DielectricSphereSpec {
    fn default() -> Self {
        Self {
            radius: 1.0,
            le: 1.0,
            albedo: 0.5,
            ball_center: [0.1, 0.05, 0.0],
            ball_radius: 0.45,
            index: 1.5,
        }
    }
}

impl SceneRecipe for DielectricSphereSpec {
    fn closed_form(&self) -> &'static str {
        "L = Le/(1 − ρ) in the air, n² Le/(1 − ρ) in the glass (0 on chords trapped by total internal reflection); E = π Le/(1 − ρ) on the wall and on the ball's inner side"
    }
    fn check(&self, at: &JsonPath) -> Result<(), FieldError> {
        check::positive(at, "radius", self.radius)?;
        check::non_negative(at, "le", self.le)?;
        check::albedo_below_one(at, "albedo", self.albedo)?;
        check::point(at, "ball_center", self.ball_center)?;
        check::positive(at, "ball_radius", self.ball_radius)?;
        check::within(
            at,
            "index",
            self.index,
            |n| (1e-2..=100.0).contains(&n),
            "[0.01, 100]",
        )?;
        let reach = DVec3::from(self.ball_center).length() + self.ball_radius;
        if reach >= self.radius * (1.0 - 1e-6) {
            return Err(FieldError::new(
                at.key("ball_radius"),
                format!(
                    "the ball reaches {reach} from the centre: it must lie strictly inside the furnace (|ball_center| + ball_radius < radius = {})",
                    self.radius
                ),
            ));
        }
        Ok(())
    }
    fn build(&self) -> Result<BuiltScene, SceneError> {
        Ok(BuiltScene::analytic(dielectric_sphere_in_furnace(
            self.radius,
            self.le,
            self.albedo,
            DVec3::from(self.ball_center),
            self.ball_radius,
            self.index,
        )?))
    }
    /// A meter in the air looking at the ball, one in the glass on a chord at
    /// `a/(2 max(n, 1))` from its centre (never trapped: that needs `b > a/n`), and irradiance
    /// meters on the wall and on the ball's inner side (particle tracers only: a path
    /// started there on a trapped chord reflects forever).
    fn example_sensors(&self) -> Vec<SensorSpec> {
        let c = DVec3::from(self.ball_center);
        let outside = DVec3::new(
            0.0,
            0.0,
            -0.5 * (self.radius + c.length() + self.ball_radius),
        );
        let inside = c + DVec3::new(self.ball_radius / (2.0 * self.index.max(1.0)), 0.0, 0.0);
        vec![
            SensorSpec::RadianceMeterSpec(RadianceMeterSpec {
                position: outside.to_array(),
                direction: (c - outside).to_array(),
                on_primitive: None,
            }),
            SensorSpec::RadianceMeterSpec(RadianceMeterSpec {
                position: inside.to_array(),
                direction: [0.0, 1.0, 0.2],
                on_primitive: None,
            }),
            SensorSpec::IrradianceMeterSpec(IrradianceMeterSpec {
                primitive: 0,
                region: RegionSpec::Whole,
            }),
        ]
    }
}

/// `dielectric_box_in_furnace`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct DielectricBoxSpec {
    /// The furnace's radius, in (0, ∞).
    pub radius: f64,
    /// Emitted radiance of the wall, in [0, ∞).
    pub le: f64,
    /// Lambertian albedo of the wall, in [0, 1).
    pub albedo: f64,
    /// The box's lowest corner (its faces are primitives 1–6).
    pub min: [f64; 3],
    /// The box's highest corner; every corner strictly inside the furnace.
    pub max: [f64; 3],
    /// Refractive index of the box relative to the air around it, in [0.01, 100].
    pub index: f64,
}

impl Default for DielectricBoxSpec {
    fn default() -> Self {
        Self {
            radius: 1.0,
            le: 1.0,
            albedo: 0.5,
            min: [-0.3, -0.25, -0.35],
            max: [0.35, 0.3, 0.25],
            index: 1.5,
        }
    }
}

impl SceneRecipe for DielectricBoxSpec {
    fn closed_form(&self) -> &'static str {
        "L = Le/(1 − ρ) in the air, n² Le/(1 − ρ) in the glass (0 where every |d_i| < √(1 − 1/n²): trapped by total internal reflection); E = π Le/(1 − ρ) on the wall"
    }
    fn check(&self, at: &JsonPath) -> Result<(), FieldError> {
        check::positive(at, "radius", self.radius)?;
        check::non_negative(at, "le", self.le)?;
        check::albedo_below_one(at, "albedo", self.albedo)?;
        check::point(at, "min", self.min)?;
        check::point(at, "max", self.max)?;
        check::within(
            at,
            "index",
            self.index,
            |n| (1e-2..=100.0).contains(&n),
            "[0.01, 100]",
        )?;
        let (lo, hi) = (DVec3::from(self.min), DVec3::from(self.max));
        if !hi.cmpgt(lo).all() {
            return Err(FieldError::new(
                at.key("max"),
                format!("{hi} must exceed min = {lo} in every coordinate"),
            ));
        }
        let far = lo.abs().max(hi.abs()).length();
        if far >= self.radius * (1.0 - 1e-6) {
            return Err(FieldError::new(
                at.key("max"),
                format!(
                    "the box's corners reach {far} from the centre: it must lie strictly inside the furnace (radius = {})",
                    self.radius
                ),
            ));
        }
        Ok(())
    }
    fn build(&self) -> Result<BuiltScene, SceneError> {
        Ok(BuiltScene::analytic(dielectric_box_in_furnace(
            self.radius,
            self.le,
            self.albedo,
            DVec3::from(self.min),
            DVec3::from(self.max),
            self.index,
        )?))
    }
    /// A meter in the glass at the box's centre along `(0.8, 0.55, 0.24)` for `n < 1.6`
    /// (it leaves by an `x` face, `0.8 > √(1 − 1/n²)`, and reflects totally off the
    /// others), along `(1, 0.05, 0.03)` above (never trapped); and the wall's irradiance
    /// meter.
    fn example_sensors(&self) -> Vec<SensorSpec> {
        let c = 0.5 * (DVec3::from(self.min) + DVec3::from(self.max));
        vec![
            SensorSpec::RadianceMeterSpec(RadianceMeterSpec {
                position: c.to_array(),
                direction: if self.index < 1.6 {
                    [0.8, 0.55, 0.24]
                } else {
                    [1.0, 0.05, 0.03]
                },
                on_primitive: None,
            }),
            SensorSpec::IrradianceMeterSpec(IrradianceMeterSpec {
                primitive: 0,
                region: RegionSpec::Whole,
            }),
        ]
    }
}

/// `dielectric_disk_in_split_sphere`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct DielectricDiskSpec {
    /// The sphere's radius, in (0, ∞).
    pub radius: f64,
    /// Emitted radiance of the upper (air) hemisphere, primitive 0, in [0, ∞); black.
    pub le_top: f64,
    /// Emitted radiance of the lower (glass) hemisphere, primitive 1, in [0, ∞); black.
    pub le_bottom: f64,
    /// Radius of the dielectric disk (primitive 2) in the plane z = 0, in (0, radius).
    pub disk_radius: f64,
    /// Refractive index of the glass below the disk relative to the air above, in [0.01, 100].
    pub index: f64,
}

impl Default for DielectricDiskSpec {
    fn default() -> Self {
        Self {
            radius: 1.0,
            le_top: 1.0,
            le_bottom: 3.0,
            disk_radius: 0.95,
            index: 1.5,
        }
    }
}

impl SceneRecipe for DielectricDiskSpec {
    fn closed_form(&self) -> &'static str {
        "a cap's Le on the walls; off the disk into the air F Le₊ + (1 − F) Le₋/n², into the glass F Le₋ + n² (1 − F) Le₊ (Le₋ beyond the critical angle)"
    }
    fn check(&self, at: &JsonPath) -> Result<(), FieldError> {
        check::positive(at, "radius", self.radius)?;
        check::non_negative(at, "le_top", self.le_top)?;
        check::non_negative(at, "le_bottom", self.le_bottom)?;
        check::within(
            at,
            "disk_radius",
            self.disk_radius,
            |r| r > 0.0 && r < self.radius * (1.0 - 1e-6),
            "(0, radius)",
        )?;
        check::within(
            at,
            "index",
            self.index,
            |n| (1e-2..=100.0).contains(&n),
            "[0.01, 100]",
        )
    }
    fn build(&self) -> Result<BuiltScene, SceneError> {
        Ok(BuiltScene::analytic(dielectric_disk_in_split_sphere(
            self.radius,
            self.le_top,
            self.le_bottom,
            self.disk_radius,
            self.index,
        )?))
    }
    /// A meter in the air looking down onto the disk and one in the glass looking up at
    /// 40° from the normal.
    fn example_sensors(&self) -> Vec<SensorSpec> {
        let (r, d) = (self.radius, self.disk_radius);
        let t = 40f64.to_radians();
        vec![
            SensorSpec::RadianceMeterSpec(RadianceMeterSpec {
                position: [0.1 * d, 0.0, 0.3 * r],
                direction: [0.3, 0.1, -1.0],
                on_primitive: None,
            }),
            SensorSpec::RadianceMeterSpec(RadianceMeterSpec {
                position: [-0.2 * d, 0.05 * d, -0.2 * d / t.tan()],
                direction: [t.sin(), 0.0, t.cos()],
                on_primitive: None,
            }),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field_of(e: FieldError) -> String {
        e.field.to_string()
    }

    #[test]
    fn parameters_are_checked_naming_the_field() {
        let at = JsonPath::root();
        let good = DielectricSphereSpec::default();
        assert!(good.check(&at).is_ok());
        assert!(good.build().is_ok());
        for (spec, field) in [
            (
                DielectricSphereSpec {
                    index: 0.0,
                    ..good.clone()
                },
                "index",
            ),
            (
                DielectricSphereSpec {
                    index: f64::NAN,
                    ..good.clone()
                },
                "index",
            ),
            (
                DielectricSphereSpec {
                    ball_radius: -1.0,
                    ..good.clone()
                },
                "ball_radius",
            ),
            (
                DielectricSphereSpec {
                    ball_radius: 0.95,
                    ..good.clone()
                },
                "ball_radius",
            ),
            (
                DielectricSphereSpec {
                    albedo: 1.0,
                    ..good.clone()
                },
                "albedo",
            ),
        ] {
            let e = spec.check(&at).unwrap_err();
            assert!(
                field_of(e.clone()).contains(field),
                "{field}: {}",
                e.message
            );
        }
        let good = DielectricDiskSpec::default();
        assert!(good.check(&at).is_ok());
        assert!(good.build().is_ok());
        for (spec, field) in [
            (
                DielectricDiskSpec {
                    disk_radius: 1.0,
                    ..good.clone()
                },
                "disk_radius",
            ),
            (
                DielectricDiskSpec {
                    index: 0.0,
                    ..good.clone()
                },
                "index",
            ),
            (
                DielectricDiskSpec {
                    le_top: -1.0,
                    ..good.clone()
                },
                "le_top",
            ),
        ] {
            let e = spec.check(&at).unwrap_err();
            assert!(
                field_of(e.clone()).contains(field),
                "{field}: {}",
                e.message
            );
        }
        let good = DielectricBoxSpec::default();
        assert!(good.check(&at).is_ok());
        assert!(good.build().is_ok());
        for (spec, field) in [
            (
                DielectricBoxSpec {
                    index: -1.5,
                    ..good.clone()
                },
                "index",
            ),
            (
                DielectricBoxSpec {
                    max: [0.9, 0.3, 0.25],
                    ..good.clone()
                },
                "max",
            ),
            (
                DielectricBoxSpec {
                    max: [-0.4, 0.3, 0.25],
                    ..good.clone()
                },
                "max",
            ),
        ] {
            let e = spec.check(&at).unwrap_err();
            assert!(
                field_of(e.clone()).contains(field),
                "{field}: {}",
                e.message
            );
        }
    }
}
