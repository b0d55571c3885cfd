//! A glass ball in a furnace: a [`SmoothDielectric`] sphere of index `n` and radius `a`
//! (anywhere inside) within the furnace sphere of radius `R` whose wall emits `Le` and
//! reflects with Lambertian albedo `ρ`.
//!
//! Why the furnace survives the glass (Veach 1997, §5.2): `L/η²` is invariant along rays
//! and across a lossless interface. Suppose `L = L∞ = Le/(1 − ρ)` in the air and
//! `L = n² L∞` in the glass. At the interface, radiance leaving into either side along
//! `ωo` is `F Li(mirror) + (η_o/η_i)² (1 − F) Li(refracted)`; with `Li = η_i² L∞` on each
//! side this is `F η_o² L∞ + (1 − F) η_o² L∞ = η_o² L∞` for every `F`: the uniform field
//! is reproduced. The wall then sees `L∞` in every direction, so `Le + ρ L∞ = L∞` holds
//! too: the assumption solves `L = Le + K G L`.
//!
//! It is the Neumann-series solution `Σ Tᵏ Le` (what every estimator computes) only on
//! rays that reach the wall. A chord of the ball whose incidence angle exceeds the
//! critical `sin θc = 1/n` meets the surface at that same angle forever (the sphere keeps
//! a chord's impact parameter), so total internal reflection traps it and the series
//! gives it 0. Hence, with `b` the chord's distance from the ball's centre:
//! - radiance in the air: `L∞` (a radiance meter outside the ball);
//! - radiance in the glass: `n² L∞` where `b < a/n`, 0 where `b > a/n`;
//! - irradiance on the furnace wall: `π L∞`;
//! - irradiance on the ball's inner surface (its front side: the ball is built facing
//!   inward, relative index `η = 1/n`): `∫_{θ < θc} n² L∞ cos θ dσ = π n² sin²θc L∞ = π L∞`.
//!
//! The checks by an independent route, a Neumann iteration over the chord angle with a
//! Fresnel written from Fresnel's angle forms, are in `dielectric_sphere_tests.rs`.

use super::AnalyticScene;
use crate::scene::bsdf::{Lambertian, SmoothDielectric};
use crate::scene::check;
use crate::scene::emitter::DiffuseEmission;
use crate::scene::error::{SceneError, SceneResult};
use crate::scene::shape::{Orientation, Sphere};
use crate::scene::{Primitive, PrimitiveId, Scene, SceneBuilder, SurfacePoint};
use glam::DVec3;
use std::f64::consts::PI;

/// The wall is primitive 0, the ball primitive 1.
#[derive(Clone, Debug)]
pub struct DielectricSphereInFurnace {
    scene: Scene,
    le: f64,
    albedo: f64,
    index: f64,
    center: DVec3,
    ball_radius: f64,
}

/// The wall's primitive.
pub const WALL: PrimitiveId = PrimitiveId(0);
/// The ball's primitive (its normal faces inward: front = glass side).
pub const BALL: PrimitiveId = PrimitiveId(1);

/// A furnace sphere of `radius` about the origin (`Le ≥ 0`, `ρ ∈ [0, 1)`) holding a
/// dielectric ball of index `n ∈ [0.01, 100]` and radius `ball_radius > 0` about `center`,
/// which must lie inside the wall with a margin: `|center| + ball_radius < radius`.
pub fn dielectric_sphere_in_furnace(
    radius: f64,
    le: f64,
    albedo: f64,
    center: DVec3,
    ball_radius: f64,
    index: f64,
) -> SceneResult<DielectricSphereInFurnace> {
    let le = check::non_negative("radiance Le", le)?;
    let albedo = check::below_one("albedo ρ", albedo)?;
    let radius = check::length("furnace radius R", radius)?;
    let ball_radius = check::length("ball radius a", ball_radius)?;
    let index = check::within("refractive index n", index, 1e-2, 100.0, "[0.01, 100]")?;
    let center = check::finite_vector("ball centre", center)?;
    if center.length() + ball_radius >= radius * (1.0 - 1e-6) {
        return Err(SceneError::Configuration {
            name: "dielectric ball",
            reason: format!(
                "its centre {center} and radius {ball_radius} must put it strictly inside the furnace of radius {radius} (|centre| + a < R)"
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
    // Facing inward, the glass is on the front (+z) side: η = η₋/η₊ = 1/n.
    b.add(Primitive::new(
        Sphere::new(center, ball_radius, Orientation::Inward)?,
        SmoothDielectric::new(1.0 / index)?,
    ));
    // The ball shadows the wall from itself.
    b.closed(true).unoccluded(false);
    Ok(DielectricSphereInFurnace {
        scene: b.build()?,
        le,
        albedo,
        index,
        center,
        ball_radius,
    })
}

impl DielectricSphereInFurnace {
    /// `L∞ = Le/(1 − ρ)`, the radiance in the air.
    pub fn air_radiance(&self) -> f64 {
        self.le / (1.0 - self.albedo)
    }
    /// `n² L∞`, the radiance in the glass on chords that reach the wall.
    pub fn glass_radiance(&self) -> f64 {
        self.index * self.index * self.air_radiance()
    }
    pub fn index(&self) -> f64 {
        self.index
    }
    pub fn center(&self) -> DVec3 {
        self.center
    }
    pub fn ball_radius(&self) -> f64 {
        self.ball_radius
    }
    /// Whether the line through `p` along `d` inside the ball is trapped by total
    /// internal reflection: its distance `b` from the centre exceeds `a/n` (for `n > 1`).
    pub fn trapped(&self, p: DVec3, d: DVec3) -> bool {
        let b = (p - self.center).cross(d.normalize()).length();
        self.index > 1.0 && b * self.index > self.ball_radius
    }
}

impl AnalyticScene for DielectricSphereInFurnace {
    fn name(&self) -> &'static str {
        "dielectric sphere in furnace"
    }
    fn scene(&self) -> &Scene {
        &self.scene
    }
    fn radiance(&self, x: &SurfacePoint, direction: DVec3) -> Option<f64> {
        let front = x.normal.dot(direction) > 0.0;
        Some(match (x.primitive, front) {
            (WALL, true) => self.air_radiance(),
            (WALL, false) => 0.0,
            // Leaving the ball's surface into the air.
            (_, false) => self.air_radiance(),
            // Into the glass, along a chord: trapped or fed from the wall.
            (_, true) => {
                if self.trapped(x.point, direction) {
                    0.0
                } else {
                    self.glass_radiance()
                }
            }
        })
    }
    /// `π L∞` on the wall and on the ball's glass side (see the module docs).
    fn irradiance(&self, _x: &SurfacePoint) -> Option<f64> {
        Some(PI * self.air_radiance())
    }
}
