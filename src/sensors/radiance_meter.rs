//! A radiance meter: the radiance `Li(p, ω)` arriving at a point `p` from the direction
//! `ω` (pointing towards where the light comes from), i.e. `L(x_M(p, ω), −ω)`.
//! `We = δ(x − p) δ(ω − ω_m)`: a delta in position and direction, so only paths traced
//! from it can see it (operator-formulation note, "which to use depends on Le and We").

use super::closed_form::incident_radiance;
use super::error::{finite_point, unit_vector, ClosedFormError, SensorError};
use super::{Connection, Sensor, SensorDeltas, SensorRay};
use crate::scene::named::AnalyticScene;
use crate::scene::{PrimitiveId, Scene, SurfacePoint};
use crate::space::Ray;
use glam::{DVec2, DVec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadianceMeter {
    position: DVec3,
    direction: DVec3,
    on: Option<SurfacePoint>,
}

impl RadianceMeter {
    /// A meter at a point `p` off every surface, looking along `direction`.
    pub fn new(position: DVec3, direction: DVec3) -> Result<Self, SensorError> {
        Ok(Self {
            position: finite_point("radiance meter position", position)?,
            direction: unit_vector("radiance meter direction", direction)?,
            on: None,
        })
    }

    /// A meter at the point of primitive `on` nearest `position`, looking along
    /// `direction` (its ray is spawned off the surface, so it measures the radiance
    /// arriving there from `direction`).
    pub fn on_surface(
        scene: &Scene,
        on: PrimitiveId,
        position: DVec3,
        direction: DVec3,
    ) -> Result<Self, SensorError> {
        if on.0 >= scene.primitives().len() {
            return Err(SensorError::CountOutOfRange {
                name: "radiance meter primitive index",
                value: on.0 as u64,
                range: "[0, number of primitives)",
            });
        }
        let mut m = Self::new(position, direction)?;
        let x = scene.surface_point(on, m.position);
        m.position = x.point;
        m.on = Some(x);
        Ok(m)
    }

    /// `p`: where it measures (on its surface, for [`RadianceMeter::on_surface`]).
    pub fn position(&self) -> DVec3 {
        self.position
    }
    /// `ω`, unit: the direction it looks in, towards where the light comes from.
    pub fn direction(&self) -> DVec3 {
        self.direction
    }
    /// The surface point it sits on, for a meter made by [`RadianceMeter::on_surface`].
    pub fn surface(&self) -> Option<SurfacePoint> {
        self.on
    }
}

impl Sensor for RadianceMeter {
    fn name(&self) -> String {
        format!(
            "radiance meter at {} looking along {}",
            self.position, self.direction
        )
    }
    fn measurements(&self) -> usize {
        1
    }
    fn deltas(&self) -> SensorDeltas {
        SensorDeltas {
            position: true,
            direction: true,
        }
    }
    /// The one ray `(p, ω_m)`; `We/p₀ = 1` (both deltas cancel).
    fn sample_ray(
        &self,
        _measurement: usize,
        _u_position: DVec2,
        _u_direction: DVec2,
    ) -> Option<SensorRay> {
        let ray = match &self.on {
            Some(x) => x.spawn(self.direction),
            None => Ray::new(self.position, self.direction),
        };
        Some(SensorRay {
            ray,
            weight: 1.0,
            measurement: 0,
            start: None,
        })
    }
    /// `Li(p, ω)` along its one ray (both deltas: no quadrature).
    fn closed_form(&self, analytic: &dyn AnalyticScene) -> Result<Vec<f64>, ClosedFormError> {
        let start = self.sample_ray(0, DVec2::splat(0.5), DVec2::splat(0.5));
        let value = start.map_or(Some(0.0), |r| incident_radiance(analytic, &r.ray));
        value.map(|v| vec![v]).ok_or(ClosedFormError::Unknown {
            scene: analytic.name(),
            measurement: 0,
        })
    }
    /// Its one ray reads no numbers.
    fn ray_draws(&self) -> (bool, bool) {
        (false, false)
    }
    /// No connection can reach a delta in direction.
    fn sample_connection(&self, _from: DVec3, _u: DVec2) -> Option<Connection> {
        None
    }
}
