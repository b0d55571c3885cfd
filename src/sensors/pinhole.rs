//! A pinhole camera: one measurement per pixel, the mean radiance over the pixel's patch
//! of an image plane at unit distance in front of the pinhole `o`.
//!
//! Normalisation (pbrt-v4 §5.4.1, per pixel): with the plane of area `A` cut into `P`
//! equal pixels of area `A_j = A/P`, pixel `j` measures `I_j = (1/A_j) ∫_{patch j}
//! Li(o, ω(p)) dA(p)`. Since `dA = dσ⊥ / cos⁴θ` at unit distance (`θ` from the optical
//! axis), `We_j(o, ω) = 1/(A_j cos⁴θ)` per unit projected solid angle on pixel `j`'s
//! cone of directions (and a delta in position): `∫ We_j dσ⊥ = 1`, so a uniform
//! radiance `L` reads `L` in every pixel.
//!
//! Conventions: `right = forward × up` (normalised) and the image's up axis
//! `right × forward` (the given `up` only fixes the roll); the image plane point
//! `(x, y)` at unit distance is the direction `forward + x right + y up`, with
//! `|x| ≤ tan(fov/2)` across the width and `|y| ≤ tan(fov/2) height/width`. Pixels are
//! square; columns run left to right (`+x`), rows top to bottom (`−y`), and pixel
//! `j = row · width + col`.

use super::closed_form::{incident_radiance, integrate_measurements, Missing};
use super::error::{finite_point, positive, unit_vector, ClosedFormError, SensorError};
use super::{Connection, Sensor, SensorDeltas, SensorRay};
use crate::scene::named::AnalyticScene;
use crate::space::Ray;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PinholeCamera {
    position: DVec3,
    forward: DVec3,
    right: DVec3,
    up: DVec3,
    fov: f64,
    width: usize,
    height: usize,
    /// Half-extent of the image plane at unit distance: `tan(fov/2)` and its height.
    half_width: f64,
    half_height: f64,
    pixel_area: f64,
    /// A pixel's extent on the image plane, `(2 tan(fov/2)/width, 2 half_height/height)`,
    /// computed once.
    pixel_step: DVec2,
    /// `(2 tan(fov/2), 2 half_height)` and `(width, height)` as floats, for
    /// [`PinholeCamera::we`]'s pixel test, computed once.
    image_extent: DVec2,
    resolution: DVec2,
}

impl PinholeCamera {
    /// A camera at `position` looking along `forward`, `up` fixing the roll; the
    /// horizontal field of view `fov ∈ (0, π)` radians spans `width` pixels; pixels are
    /// square. `width, height ∈ [1, 2²⁰]`.
    pub fn new(
        position: DVec3,
        forward: DVec3,
        up: DVec3,
        fov: f64,
        width: usize,
        height: usize,
    ) -> Result<Self, SensorError> {
        let position = finite_point("camera position", position)?;
        let forward = unit_vector("camera forward", forward)?;
        let up = unit_vector("camera up", up)?;
        if !(fov > 0.0 && fov < PI) {
            return Err(SensorError::OutOfRange {
                name: "camera horizontal field of view (radians)",
                value: fov,
                range: "(0, π)",
            });
        }
        for (name, n) in [
            ("camera resolution width", width),
            ("camera resolution height", height),
        ] {
            if !(1..=1 << 20).contains(&n) {
                return Err(SensorError::CountOutOfRange {
                    name,
                    value: n as u64,
                    range: "[1, 1048576]",
                });
            }
        }
        let right = forward.cross(up);
        if right.length() < 1e-9 {
            return Err(SensorError::Configuration {
                name: "camera up",
                reason: "it is parallel to the forward direction; it must not be".into(),
            });
        }
        let right = right.normalize();
        let half_width = positive("tan(fov/2)", (0.5 * fov).tan())?;
        let half_height = half_width * height as f64 / width as f64;
        let pixel_area = 4.0 * half_width * half_height / (width * height) as f64;
        Ok(Self {
            position,
            forward,
            right,
            up: right.cross(forward),
            fov,
            width,
            height,
            half_width,
            half_height,
            pixel_area,
            pixel_step: DVec2::new(
                2.0 * half_width / width as f64,
                2.0 * half_height / height as f64,
            ),
            image_extent: DVec2::new(2.0 * half_width, 2.0 * half_height),
            resolution: DVec2::new(width as f64, height as f64),
        })
    }

    /// `(width, height)` in pixels.
    pub fn resolution(&self) -> (usize, usize) {
        (self.width, self.height)
    }
    pub fn width(&self) -> usize {
        self.width
    }
    pub fn height(&self) -> usize {
        self.height
    }
    /// The pinhole `o`.
    pub fn position(&self) -> DVec3 {
        self.position
    }
    /// The optical axis, unit.
    pub fn forward(&self) -> DVec3 {
        self.forward
    }
    /// The image's right axis `forward × up`, unit.
    pub fn right(&self) -> DVec3 {
        self.right
    }
    /// The image's up axis `right × forward`, unit (the given `up` made orthogonal to
    /// `forward`).
    pub fn up(&self) -> DVec3 {
        self.up
    }
    /// The horizontal field of view, in radians, as given.
    pub fn fov(&self) -> f64 {
        self.fov
    }
    /// Half the image plane's extent at unit distance: `(tan(fov/2), tan(fov/2) h/w)`.
    pub fn half_extent(&self) -> DVec2 {
        DVec2::new(self.half_width, self.half_height)
    }
    /// Pixel `j`'s patch of the image plane at unit distance, as its corners
    /// `(x₀, y₀)` and `(x₁, y₁)` in the `(right, up)` coordinates (`x₀ < x₁`,
    /// `y₀ < y₁`); `None` for `j ≥ width · height`.
    pub fn pixel_patch(&self, j: usize) -> Option<(DVec2, DVec2)> {
        let (col, row) = (j % self.width, j / self.width);
        if row >= self.height {
            return None;
        }
        let p = self.pixel_step;
        let x0 = -self.half_width + col as f64 * p.x;
        let y1 = self.half_height - row as f64 * p.y;
        Some((DVec2::new(x0, y1 - p.y), DVec2::new(x0 + p.x, y1)))
    }
    /// The unit direction from the pinhole through the point `u ∈ [0, 1)²` of pixel
    /// `j`'s patch (`u.x` rightwards from its left edge, `u.y` downwards from its top
    /// edge), the map [`Sensor::sample_ray`] draws with; `None` for `j ≥ width · height`.
    pub fn pixel_direction(&self, j: usize, u: DVec2) -> Option<DVec3> {
        self.image_direction(j, u).map(DVec3::normalize)
    }

    /// `forward + x right + y up` for the point `u` of pixel `j`'s patch (not unit):
    /// `x = −tan(fov/2) + (col + u₁) Δx`, `y = half_height − (row + u₂) Δy`.
    #[inline]
    fn image_direction(&self, j: usize, u: DVec2) -> Option<DVec3> {
        // One pixel wide (the 1×1 camera): no division for the column and row.
        let (col, row) = if self.width == 1 {
            (0, j)
        } else {
            (j % self.width, j / self.width)
        };
        if row >= self.height {
            return None;
        }
        let (px, py) = (self.pixel_step.x, self.pixel_step.y);
        let x = -self.half_width + (col as f64 + u.x) * px;
        let y = self.half_height - (row as f64 + u.y) * py;
        Some(self.forward + x * self.right + y * self.up)
    }
    /// `A_j`, the area of one pixel's patch of the image plane at unit distance.
    pub fn pixel_area(&self) -> f64 {
        self.pixel_area
    }

    /// `We_j(ω) = 1/(A_j cos⁴θ)` for the pixel `j` whose patch `ω` passes through, with
    /// `j`; `None` behind the camera or off the image.
    pub fn we(&self, direction: DVec3) -> Option<(usize, f64)> {
        self.we_cos(direction).map(|(j, we, _, _)| (j, we))
    }

    /// [`PinholeCamera::we`] with `cos θ = ω·forward/|ω|` and `|ω|` as computed for it.
    #[inline]
    fn we_cos(&self, direction: DVec3) -> Option<(usize, f64, f64, f64)> {
        let z = direction.dot(self.forward);
        if z <= 0.0 {
            return None;
        }
        // Column and row are `⌊c⌋` and `⌊r⌋`; for an integer `n`, `0 ≤ ⌊c⌋ < n` exactly
        // when `0 ≤ c < n` (NaN fails both), and `⌊c⌋ = trunc(c)` for `c ≥ 0`, so the
        // test needs no floor and the cast to an index truncates. The row is not
        // computed for a direction off the image's width.
        let (extent, n) = (self.image_extent, self.resolution);
        let x = direction.dot(self.right) / z;
        let col = (x + self.half_width) / extent.x * n.x;
        if !(col >= 0.0 && col < n.x) {
            return None;
        }
        let y = direction.dot(self.up) / z;
        let row = (self.half_height - y) / extent.y * n.y;
        if !(row >= 0.0 && row < n.y) {
            return None;
        }
        let length = direction.length();
        let cos = z / length;
        // `0 ≤ row, col < 2²⁰`: through `u32`, the cast needs no `u64` range fix-up.
        let j = row as u32 as usize * self.width + col as u32 as usize;
        Some((
            j,
            1.0 / (self.pixel_area * cos * cos * cos * cos),
            cos,
            length,
        ))
    }
}

impl Sensor for PinholeCamera {
    fn name(&self) -> String {
        format!(
            "pinhole camera {}×{} at {}",
            self.width, self.height, self.position
        )
    }
    fn measurements(&self) -> usize {
        self.width * self.height
    }
    fn deltas(&self) -> SensorDeltas {
        SensorDeltas {
            position: true,
            direction: false,
        }
    }

    /// `p` uniform on pixel `j`'s patch, `ω = (p − o)/|p − o|`. Its density in projected
    /// solid angle is `1/(A_j cos⁴θ) = We_j`, so the weight is 1.
    fn sample_ray(
        &self,
        measurement: usize,
        u_position: DVec2,
        _u_direction: DVec2,
    ) -> Option<SensorRay> {
        let d = self.image_direction(measurement, u_position)?;
        Some(SensorRay {
            ray: Ray::new(self.position, d),
            weight: 1.0,
            measurement,
            start: None,
        })
    }

    /// The pixel position alone (the pinhole is a delta in position).
    fn ray_draws(&self) -> (bool, bool) {
        (true, false)
    }

    /// Pixel `j`'s mean of `Li(o, ω(p))` over its patch, by quadrature over the map of
    /// [`Sensor::sample_ray`] (uniform on the patch, weight 1).
    fn closed_form(&self, analytic: &dyn AnalyticScene) -> Result<Vec<f64>, ClosedFormError> {
        integrate_measurements(analytic, self.measurements(), |j, u| {
            match self.sample_ray(j, u, DVec2::splat(0.5)) {
                Some(r) => incident_radiance(analytic, &r.ray)
                    .map(|l| r.weight * l)
                    .ok_or(Missing::Unknown),
                None => Ok(0.0),
            }
        })
    }

    /// The pinhole itself (a delta in position): importance `We_j cos θ / d²`.
    fn sample_connection(&self, from: DVec3, _u: DVec2) -> Option<Connection> {
        let v = from - self.position;
        // `|v| = √(v·v)` and `cos θ = v·forward/|v|`, as `we` computes them.
        let (j, we, cos, distance) = self.we_cos(v)?;
        let d2 = v.length_squared();
        Some(Connection {
            point: self.position,
            surface: None,
            direction: -v / distance,
            distance,
            measurement: j,
            importance: we * cos / d2,
            pdf: None,
        })
    }

    /// The connection goes to the pinhole: no numbers.
    fn connection_draws(&self) -> bool {
        false
    }
}
