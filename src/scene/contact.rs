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

/// Pairs `(emitter, surface)` of distinct primitives that touch at an angle: a point of
/// the emitter's boundary grid lies on the scattering surface (to `1e-9` of the scene's
/// size) and their normals there are not parallel. Black surfaces do not scatter and are
/// left out.
pub fn emitters_meeting_surfaces(scene: &Scene) -> Vec<(PrimitiveId, PrimitiveId)> {
    let prims = scene.primitives();
    let mut out = Vec::new();
    for (e, emitter) in prims.iter().enumerate() {
        if emitter.emission.is_none() {
            continue;
        }
        let size = emitter.shape.area().sqrt();
        for (s, surface) in prims.iter().enumerate() {
            if s == e || surface.bsdf.albedo(glam::DVec3::Z) <= 0.0 {
                continue;
            }
            let touching = (0..GRID * GRID).any(|k| {
                let u = DVec2::new(
                    (k % GRID) as f64 / (GRID - 1) as f64,
                    (k / GRID) as f64 / (GRID - 1) as f64,
                );
                let p = emitter.shape.sample_area(u);
                let q = surface.shape.project(p.point);
                let near = (q.point - p.point).length() <= 1e-9 * size.max(f64::MIN_POSITIVE);
                near && p.normal.dot(q.normal).abs() < 1.0 - 1e-9
            });
            if touching {
                out.push((PrimitiveId(e), PrimitiveId(s)));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::named::{furnace_box, furnace_sphere, AnalyticScene, PlaneUnderDisk};
    use glam::DVec3;

    /// The box's faces meet their four neighbours; a sphere meets nothing but itself;
    /// a disk above a plane touches nothing.
    #[test]
    fn box_faces_meet_their_neighbours_and_nothing_else_touches() {
        let b = furnace_box(DVec3::new(1.0, 2.0, 0.5), 1.0, 0.5).unwrap();
        let pairs = emitters_meeting_surfaces(b.scene());
        assert_eq!(pairs.len(), 6 * 4, "{pairs:?}");
        let s = furnace_sphere(1.0, 1.0, 0.5).unwrap();
        assert!(emitters_meeting_surfaces(s.scene()).is_empty());
        let d = PlaneUnderDisk::new(0.5, 1.5, 2.0, 0.7, 10.0).unwrap();
        assert!(emitters_meeting_surfaces(d.scene()).is_empty());
    }
}
