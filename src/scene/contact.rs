//! Where an emitter meets a scattering surface at an angle: there next-event estimation
//! by area has infinite variance. From `x` at distance `d` from the shared edge, a point
//! `y` of the emitter at distance `d′` from it and `r` from `x` contributes
//! `∝ Le cos θx cos θy |A| / r² = Le d d′ |A| / r⁴` per area sample (perpendicular faces);
//! its second moment over `y` grows like `1/d²`, and over receiving points that reach
//! the edge `∫ dd / d²` diverges.

use super::model::Scene;
use super::PrimitiveId;
use glam::DVec2;

/// Grid points along each parameter of a shape's area sampling, edges included.
const GRID: usize = 17;

/// Pairs `(emitter, surface)` of distinct primitives that touch where they can see each
/// other: a point of the emitter's parameter grid (edges included) lies on the scattering
/// surface (to `1e-9` of the emitter's size) and their normals there are not the same
/// (at an angle, as a box's walls, or face to face, as a sphere resting on a wall, whose
/// gap closes as `rθ²` and the second moment as `∫ θ⁻³ dθ`). Black surfaces do not
/// scatter and are left out.
pub fn emitters_meeting_surfaces(scene: &Scene) -> Vec<Contact> {
    let prims = scene.primitives();
    let mut out = Vec::new();
    for (e, emitter) in prims.iter().enumerate() {
        if emitter.emission.is_none() {
            continue;
        }
        let size = emitter.shape.area().sqrt().max(f64::MIN_POSITIVE);
        for (s, surface) in prims.iter().enumerate() {
            if s == e || surface.bsdf.albedo(glam::DVec3::Z) <= 0.0 {
                continue;
            }
            let contact = (0..GRID * GRID).find_map(|k| {
                let u = DVec2::new(
                    (k % GRID) as f64 / (GRID - 1) as f64,
                    (k / GRID) as f64 / (GRID - 1) as f64,
                );
                let p = emitter.shape.sample_area(u);
                let q = surface.shape.project(p.point);
                // Coplanar neighbours facing the same way (a plane cut in two) cannot
                // see each other; any other contact, at an angle or face to face (a
                // sphere resting on a wall), can.
                let near = (q.point - p.point).length() <= 1e-9 * size;
                (near && p.normal.dot(q.normal) < 1.0 - 1e-9).then_some(Contact {
                    emitter: PrimitiveId(e),
                    surface: PrimitiveId(s),
                    at: p.point,
                    normal: p.normal,
                    size,
                })
            });
            out.extend(contact);
        }
    }
    out
}

/// Where an emitter touches a scattering surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    pub emitter: PrimitiveId,
    pub surface: PrimitiveId,
    /// A point of the emitter where they touch, and its normal there.
    pub at: glam::DVec3,
    pub normal: glam::DVec3,
    /// `√|A|` of the emitter.
    pub size: f64,
}

impl Contact {
    /// A point just off the emitter at the contact (`10⁻⁶` of its size along its normal):
    /// where to ask how a light sampler treats the emitter near the contact.
    pub fn just_off(&self) -> glam::DVec3 {
        self.at + 1e-6 * self.size * self.normal
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::named::{furnace_box, furnace_sphere, AnalyticScene, PlaneUnderDisk};
    use glam::DVec3;

    /// The box's faces meet their four neighbours; a sphere meets nothing but itself;
    /// a disk above a plane touches nothing; a sphere resting on the inside of another
    /// touches it face to face, and both emit: two pairs.
    #[test]
    fn box_faces_meet_their_neighbours_and_nothing_else_touches() {
        let b = furnace_box(DVec3::new(1.0, 2.0, 0.5), 1.0, 0.5).unwrap();
        let pairs = emitters_meeting_surfaces(b.scene());
        assert_eq!(pairs.len(), 6 * 4, "{pairs:?}");
        let s = furnace_sphere(1.0, 1.0, 0.5).unwrap();
        assert!(emitters_meeting_surfaces(s.scene()).is_empty());
        let d = PlaneUnderDisk::new(0.5, 1.5, 2.0, 0.7, 10.0).unwrap();
        assert!(emitters_meeting_surfaces(d.scene()).is_empty());
        use crate::scene::bsdf::Lambertian;
        use crate::scene::emitter::DiffuseEmission;
        use crate::scene::shape::{Orientation, Sphere};
        use crate::scene::{Primitive, SceneBuilder};
        let mut b = SceneBuilder::new();
        for (c, r, o) in [
            (2.0, 2.0, Orientation::Inward),
            (1e-3, 1e-3, Orientation::Outward),
        ] {
            let shape = Sphere::new(DVec3::new(0.0, 0.0, c), r, o).unwrap();
            let p = Primitive::new(shape, Lambertian::new(0.5).unwrap());
            b.add(p.emitting(DiffuseEmission::new(1.0).unwrap()));
        }
        let resting = b.build().unwrap();
        assert_eq!(emitters_meeting_surfaces(&resting).len(), 2);
    }
}
