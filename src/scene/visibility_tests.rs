//! Mutual visibility `V(x, y)` of points that see each other is never lost to rounding:
//! a small sphere (radius 1e-6 to 1 times the scene's scale) anywhere in a box of side
//! 20 × scale, at scales 1e-6 to 1e6, seen from a point on a far wall and from another
//! point of the sphere itself (inside). The shadow ray's end tolerance must cover the
//! rounding of the segment (its origin's magnitude and length), not only the target's
//! own coordinates: a receiver of radius 1e-3 at the origin, seen from 1 away, was
//! reported occluded by itself (issue 11).

use super::bsdf::Lambertian;
use super::shape::{Orientation, Parallelogram, Shape, Sphere};
use super::{Primitive, PrimitiveId, SceneBuilder, SurfacePoint};
use crate::space::sample::sample_uniform_sphere;
use glam::{DVec2, DVec3};
use proptest::prelude::*;

fn scale() -> impl Strategy<Value = f64> {
    (-6.0..6.0f64).prop_map(|e| 10f64.powf(e))
}

/// Radius relative to the scale, log-uniform in [1e-6, 1].
fn relative_radius() -> impl Strategy<Value = f64> {
    (-6.0..0.0f64).prop_map(|e| 10f64.powf(e))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// From a point of a wall to the near side of a sphere seen from outside.
    #[test]
    fn a_sphere_point_facing_a_wall_point_is_visible_from_it(
        s in scale(), r in relative_radius(), c in prop::array::uniform3(-1.0..1.0f64),
        near_origin in any::<bool>(), u in prop::array::uniform4(0.0..1.0f64),
    ) {
        // Half the cases put the sphere within 1e-3 × scale of the origin, where its
        // coordinates (and so its own error bound) are far smaller than the wall's.
        let center = DVec3::from(c) * s * if near_origin { 1e-3 } else { 5.0 };
        let radius = r * s;
        let sphere = Sphere::new(center, radius, Orientation::Outward).unwrap();
        let wall = Parallelogram::new(
            DVec3::new(-10.0, -10.0, -10.0) * s,
            DVec3::new(20.0, 0.0, 0.0) * s,
            DVec3::new(0.0, 20.0, 0.0) * s,
        ).unwrap();
        let bsdf = Lambertian::new(0.5).unwrap();
        let mut b = SceneBuilder::new();
        b.add(Primitive::new(wall, bsdf));
        b.add(Primitive::new(sphere, bsdf));
        let scene = b.build().unwrap();
        let x = SurfacePoint::from_shape(wall.sample_area(DVec2::new(u[0], u[1])), PrimitiveId(0));
        // A point of the sphere's hemisphere facing x.
        let mut w = sample_uniform_sphere(DVec2::new(u[2], u[3]));
        if w.dot(x.point - center) < 0.0 {
            w = -w;
        }
        let y = SurfacePoint::from_shape(sphere.project(center + radius * w), PrimitiveId(1));
        // Only points that see each other by the exact geometry (x outside y's tangent plane).
        prop_assume!(y.normal.dot(x.point - y.point) > 1e-6 * (x.point - y.point).length());
        prop_assert!(scene.visible(&x, &y), "x = {} y = {} (r = {radius:e})", x.point, y.point);
        prop_assert!(scene.visible(&y, &x), "y = {} x = {} (r = {radius:e})", y.point, x.point);
    }

    /// Between two points of a sphere seen from inside (every chord is unobstructed).
    #[test]
    fn two_points_inside_a_sphere_see_each_other(
        s in scale(), r in relative_radius(), c in prop::array::uniform3(-1.0..1.0f64),
        near_origin in any::<bool>(), u in prop::array::uniform4(0.0..1.0f64),
    ) {
        let center = DVec3::from(c) * s * if near_origin { 1e-3 } else { 5.0 };
        let radius = r * s;
        let sphere = Sphere::new(center, radius, Orientation::Inward).unwrap();
        let mut b = SceneBuilder::new();
        b.add(Primitive::new(sphere, Lambertian::new(0.5).unwrap()));
        let scene = b.build().unwrap();
        let x = SurfacePoint::from_shape(sphere.sample_area(DVec2::new(u[0], u[1])), PrimitiveId(0));
        let y = SurfacePoint::from_shape(sphere.sample_area(DVec2::new(u[2], u[3])), PrimitiveId(0));
        prop_assume!((x.point - y.point).length() > 1e-6 * radius);
        prop_assert!(scene.visible(&x, &y), "x = {} y = {} (r = {radius:e})", x.point, y.point);
    }
}
