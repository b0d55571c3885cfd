//! An irradiance meter: a region `A` on a surface of the scene measuring the mean
//! irradiance over it. `We(x, ω) = 1/|A|` for `x ∈ A` and `ω` in the region's front
//! hemisphere, so `⟨We, Li⟩ = (1/|A|) ∫_A ∫ Li cos θ dσ dA` (operator-formulation note,
//! "starting a measurement from the sensor"). It lies on the surface and occludes nothing.

use super::closed_form::{integrate_measurements, Missing};
use super::error::{ClosedFormError, SensorError};
use super::region::{DiskRegion, PrimitiveRegion, RectangleRegion, Region};
use super::{Connection, Sensor, SensorDeltas, SensorRay, StartImportance};
use crate::scene::named::AnalyticScene;
use crate::scene::shape::{Plane, Shape, ShapePoint};
use crate::scene::{PrimitiveId, Scene, SurfacePoint};
use crate::space::measure::area_to_solid_angle;
use crate::space::sample::{cosine_hemisphere_projected_pdf, sample_cosine_hemisphere};
use crate::space::Frame;
use glam::{DVec2, DVec3};
use std::any::Any;
use std::f64::consts::PI;
use std::sync::Arc;

/// Relative distance from the primitive within which the meter's outline must lie.
const ON_SURFACE_TOLERANCE: f64 = 1e-9;

#[derive(Clone, Debug)]
pub struct IrradianceMeter {
    region: Arc<dyn Region>,
    primitive: PrimitiveId,
    shape: Arc<dyn Shape>,
    area: f64,
    /// The region is the whole primitive ([`Region::whole_shape`] is its shape): points
    /// are sampled on the shape directly and the front normal at a point of the
    /// primitive is the point's own normal (no projection).
    whole: bool,
    /// A shipped flat region, decided once at construction: sampled without dynamic
    /// dispatch, its frame built once. `None` for the whole primitive and for regions
    /// of one's own (their sampler, the shape's projection, their `normal_at`).
    flat: Option<Flat>,
}

/// A shipped region with one front normal, and what its points need on the primitive.
#[derive(Clone, Copy, Debug)]
struct Flat {
    region: Shipped,
    /// `Frame::from_normal` of the front normal (the same for every point), built once;
    /// `frame.n` is the front normal.
    frame: Frame,
    /// The primitive's plane when its projection can be done inline
    /// ([`Shape::plane`]); else the shape's own [`Shape::project`].
    plane: Option<Plane>,
    /// The plane's projection returns each of the region's points unchanged, bit for
    /// bit ([`Plane::fixes_height`] of the region's exact height): it is skipped.
    identity: bool,
}

#[derive(Clone, Copy, Debug)]
enum Shipped {
    Disk(DiskRegion),
    Rectangle(RectangleRegion),
}

impl Flat {
    /// The fast start for `region` on `shape`, if `region` is a shipped flat one.
    fn new<R: Region + 'static>(region: &R, shape: &Arc<dyn Shape>) -> Option<Self> {
        let any = region as &dyn Any;
        let (shipped, normal, height) = if let Some(d) = any.downcast_ref::<DiskRegion>() {
            (Shipped::Disk(*d), d.normal(), d.exact_height())
        } else if let Some(r) = any.downcast_ref::<RectangleRegion>() {
            (Shipped::Rectangle(*r), r.normal(), r.exact_height())
        } else {
            return None;
        };
        let plane = shape.plane();
        let identity = plane.is_some_and(|p| height.is_some_and(|z| p.fixes_height(z)));
        Some(Flat {
            region: shipped,
            frame: Frame::from_normal(normal),
            plane,
            identity,
        })
    }

    /// A point of the region uniform by area, on the primitive `shape`.
    #[inline(always)]
    fn sample_point(&self, shape: &dyn Shape, u: DVec2) -> ShapePoint {
        let p = match &self.region {
            Shipped::Disk(d) => d.sample(u),
            Shipped::Rectangle(r) => r.sample(u),
        };
        match self.plane {
            Some(plane) if self.identity => plane.point(p),
            Some(plane) => plane.point(plane.project(p)),
            None => shape.project(p),
        }
    }
}

impl IrradianceMeter {
    /// A meter on primitive `on` of `scene` covering `region`, which must lie on that
    /// primitive (flat against it; either side may be the front).
    pub fn new(
        scene: &Scene,
        on: PrimitiveId,
        region: impl Region + 'static,
    ) -> Result<Self, SensorError> {
        if on.0 >= scene.primitives().len() {
            return Err(SensorError::CountOutOfRange {
                name: "meter primitive index",
                value: on.0 as u64,
                range: "[0, number of primitives)",
            });
        }
        let shape = scene.primitive(on).shape.clone();
        let scale = region.area().sqrt();
        for p in region.outline() {
            let n = region.normal_at(p);
            let q = shape.project(p);
            let off = (q.point - p).length();
            if off > ON_SURFACE_TOLERANCE * (scale + p.abs().max_element())
                || q.normal.dot(n).abs() < 1.0 - 1e-9
            {
                return Err(SensorError::Configuration {
                    name: "irradiance meter",
                    reason: format!(
                        "its {} does not lie flat on primitive {} ({}): point {p} is {off:.3e} from it",
                        region.name(),
                        on.0,
                        shape.name()
                    ),
                });
            }
        }
        let whole = region.whole_shape().is_some_and(|s| Arc::ptr_eq(s, &shape));
        Ok(Self {
            area: region.area(),
            flat: if whole {
                None
            } else {
                Flat::new(&region, &shape)
            },
            whole,
            region: Arc::new(region),
            primitive: on,
            shape,
        })
    }

    /// `|A|`, the area of the region.
    pub fn area(&self) -> f64 {
        self.area
    }
    /// The region it averages over; its front side is [`Region::normal_at`].
    pub fn region(&self) -> &dyn Region {
        self.region.as_ref()
    }
    /// A meter over the whole surface of primitive `on` (front side along its normal).
    pub fn whole(scene: &Scene, on: PrimitiveId) -> Result<Self, SensorError> {
        if on.0 >= scene.primitives().len() {
            return Err(SensorError::CountOutOfRange {
                name: "meter primitive index",
                value: on.0 as u64,
                range: "[0, number of primitives)",
            });
        }
        Self::new(
            scene,
            on,
            PrimitiveRegion::new(scene.primitive(on).shape.clone()),
        )
    }
    /// The primitive it lies on.
    pub fn primitive(&self) -> PrimitiveId {
        self.primitive
    }

    /// Whether its start skips the projection onto the primitive (for tests).
    #[cfg(test)]
    pub(super) fn skips_projection(&self) -> bool {
        self.flat.is_some_and(|f| f.identity)
    }

    /// A point of the region uniform by area, on the primitive.
    #[inline]
    fn sample_point(&self, u: DVec2) -> SurfacePoint {
        let at = if self.whole {
            self.shape.sample_area(u)
        } else if let Some(f) = &self.flat {
            f.sample_point(self.shape.as_ref(), u)
        } else {
            self.shape.project(self.region.sample(u))
        };
        SurfacePoint::from_shape(at, self.primitive)
    }

    /// The region's front normal at the point `x` of its primitive.
    #[inline]
    fn front_normal(&self, x: &SurfacePoint) -> DVec3 {
        if self.whole {
            x.normal
        } else if let Some(f) = &self.flat {
            f.frame.n
        } else {
            self.region.normal_at(x.point)
        }
    }
}

impl Sensor for IrradianceMeter {
    /// The meter was built on this scene: its primitive is the very shape it was made on.
    fn validate(&self, scene: &Scene) -> Result<(), SensorError> {
        let same = scene
            .primitives()
            .get(self.primitive.0)
            .is_some_and(|p| Arc::ptr_eq(&p.shape, &self.shape));
        if same {
            Ok(())
        } else {
            Err(SensorError::Configuration {
                name: "irradiance meter",
                reason: format!(
                    "it was built on another scene: primitive {} here is not its {}",
                    self.primitive.0,
                    self.shape.name()
                ),
            })
        }
    }

    /// `(1/|A|) ∫_A E(x) dA(x)` with the scene's closed-form irradiance `E`, by
    /// quadrature over [`Region::quadrature_point`]. Refused where the meter faces the
    /// back of its primitive (the scene's `E` is over the primitive's front side).
    fn closed_form(&self, analytic: &dyn AnalyticScene) -> Result<Vec<f64>, ClosedFormError> {
        let scene = analytic.scene();
        self.validate(scene)?;
        integrate_measurements(analytic, 1, |_, u| {
            let (p, weight) = self.region.quadrature_point(u);
            let x = scene.surface_point(self.primitive, p);
            if self.region.normal_at(p).dot(x.normal) < 0.0 {
                return Err(Missing::FacesBack(self.primitive.0));
            }
            analytic
                .irradiance(&x)
                .map(|e| weight * e)
                .ok_or(Missing::Unknown)
        })
    }

    fn name(&self) -> String {
        format!(
            "irradiance meter ({} on primitive {})",
            self.region.name(),
            self.primitive.0
        )
    }
    fn measurements(&self) -> usize {
        1
    }
    fn deltas(&self) -> SensorDeltas {
        SensorDeltas::default()
    }

    /// `x` uniform on `A` (`1/|A|`), `ω` cosine-weighted (`1/π` in `σ⊥`):
    /// `We/p₀ = (1/|A|) / (1/(π|A|)) = π`.
    fn sample_ray(
        &self,
        _measurement: usize,
        u_position: DVec2,
        u_direction: DVec2,
    ) -> Option<SensorRay> {
        // `sample_point` and `front_normal`, each branch once.
        let cosine = |f: &Frame| f.to_world(sample_cosine_hemisphere(u_direction));
        let (x, w) = if self.whole {
            let x = SurfacePoint::from_shape(self.shape.sample_area(u_position), self.primitive);
            (x, cosine(&Frame::from_normal(x.normal)))
        } else if let Some(f) = &self.flat {
            let x = f.sample_point(self.shape.as_ref(), u_position);
            (
                SurfacePoint::from_shape(x, self.primitive),
                cosine(&f.frame),
            )
        } else {
            let p = self.shape.project(self.region.sample(u_position));
            let x = SurfacePoint::from_shape(p, self.primitive);
            (
                x,
                cosine(&Frame::from_normal(self.region.normal_at(x.point))),
            )
        };
        Some(SensorRay {
            ray: x.spawn_unit(w),
            weight: PI,
            measurement: 0,
            start: Some(x),
        })
    }

    /// `We/p_A = 1` in the front hemisphere; direction density `1/π`.
    fn start_importance(&self, start: &SurfacePoint, direction: DVec3) -> Option<StartImportance> {
        let c = self.front_normal(start).dot(direction);
        Some(StartImportance {
            importance: if c > 0.0 { 1.0 } else { 0.0 },
            pdf_projected: cosine_hemisphere_projected_pdf(c),
        })
    }

    fn importance(&self, at: &SurfacePoint, toward_source: DVec3) -> Option<(usize, f64)> {
        (at.primitive == self.primitive
            && self.region.contains(at.point)
            && self.front_normal(at).dot(toward_source) > 0.0)
            .then_some((0, 1.0 / self.area))
    }

    fn connection_pdf(&self, from: DVec3, at: &SurfacePoint) -> f64 {
        if at.primitive != self.primitive || !self.region.contains(at.point) {
            return 0.0;
        }
        let v = at.point - from;
        let d2 = v.length_squared();
        let cos_y = self.front_normal(at).dot(v).abs() / d2.sqrt();
        area_to_solid_angle(1.0 / self.area, d2, cos_y)
    }

    /// `y` uniform on `A`: importance `We cos θ_y / (d² p_A) = cos θ_y / d²`.
    fn sample_connection(&self, from: DVec3, u: DVec2) -> Option<Connection> {
        let y = self.sample_point(u);
        let v = y.point - from;
        let d2 = v.length_squared();
        if d2 == 0.0 {
            return None;
        }
        let distance = d2.sqrt();
        let direction = v / distance;
        let cos_y = -self.front_normal(&y).dot(direction);
        if cos_y <= 0.0 {
            return None;
        }
        Some(Connection {
            point: y.point,
            surface: Some(y),
            direction,
            distance,
            measurement: 0,
            importance: cos_y / d2,
            pdf: Some(area_to_solid_angle(1.0 / self.area, d2, cos_y)),
        })
    }
}
