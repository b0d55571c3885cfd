//! Starting a particle at a light, for particle (light) tracers: the emission sampling
//! that [`super::ParticleTracer`] uses, public for a renderer's own light tracer
//! (operator-formulation note, "starting from a light"; Veach 1997, §4.A and §10.3).
//!
//! A light is chosen in proportion to its power `Φ` (`P(light) = Φ_light / Σ Φ`), then
//! - on a diffuse area emitter: `x` uniform by area (`p_A = 1/|A|`) and `ω`
//!   cosine-weighted on its front side (`p_σ(ω) = cos θ / π` in solid angle), so the ray
//!   `r = (x, ω)` has density `p_μ(r) = P(light) p_A(x) / π` with respect to the
//!   throughput measure `dμ = cos θ dA dσ`, and weight `Le(r) / p_μ(r) = π Le / (P(light)
//!   p_A)`;
//! - on a delta light: its own [`crate::scene::emitter::DeltaLight::sample_emission`],
//!   weight `Φ-density / p` over `P(light)`.
//!
//! Either way `E[weight · Wi(r)] = ⟨Wi, Le⟩ = I`, and with uniform diffuse emitters every
//! particle carries the scene's whole power `Σ Φ`. Area emitters are taken to emit on the
//! side of their normal (as [`crate::scene::emitter::DiffuseEmission`] does) and to be
//! uniform in choosing them.

use crate::scene::emitter::DeltaKind;
use crate::scene::{Scene, SurfacePoint};
use crate::space::sample::{cosine_hemisphere_pdf, sample_cosine_hemisphere};
use crate::space::{Frame, Ray};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Where a particle started, for connecting that vertex to the sensor (bounce 0 of a
/// particle tracer with connections: `scale · Le · |cos θ| · We-connection` for a
/// surface origin, `scale · I(ω) · We-connection` for a point light).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParticleOrigin {
    /// On an area emitter; `scale = 1/(P(light) p_A(x))`, the inverse of the origin's
    /// density by area (the light's choice included).
    Surface { x: SurfacePoint, scale: f64 },
    /// At the point light of index `light` in [`Scene::delta_lights`];
    /// `scale = 1/P(light)`.
    Point {
        position: DVec3,
        light: usize,
        scale: f64,
    },
    /// A delta in direction: its origin cannot be connected to anything.
    Beam,
}

/// A particle leaving a light: see the [module docs](self) for its density and weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Particle {
    /// The first ray, `r = (x, ω)`: from the light's point along its unit direction.
    pub ray: Ray,
    /// `Le(r) / p_μ(r)` (area emitters) or `Φ-density / p` (delta lights): the particle's
    /// starting throughput, in watts.
    pub weight: f64,
    pub origin: ParticleOrigin,
    /// The density of the first direction in solid angle at the origin, `cos θ / π` on an
    /// area emitter (0: a delta in direction), for MIS of later landings.
    pub direction_pdf: f64,
}

/// `Σ Φ` over area emitters and delta lights: what [`sample_particle`] chooses lights by.
pub fn total_power(scene: &Scene) -> f64 {
    scene.area_emitter_power() + scene.delta_light_power()
}

/// Whether [`sample_particle`] reads `u_select`: not in a scene of one light (one area
/// emitter and no delta light, or one delta light and no emitter), where a tracer then
/// draws no number for the choice.
pub fn chooses_light(scene: &Scene) -> bool {
    let lights = scene.delta_lights().len();
    match scene.single_emitter() {
        Some(_) => lights > 0,
        None => scene.area_emitter_power() > 0.0 || lights > 1,
    }
}

/// Draws a particle from the scene's lights with three uniform numbers in `[0, 1)`: one
/// to choose the light (by power), two pairs for the position and the direction. `None`
/// when the scene emits nothing or the chosen light cannot be sampled.
///
/// The density and weight are in the [module docs](self): `p_μ = P(light) p_A / π` in
/// the throughput measure for a diffuse area emitter, weight `Le / p_μ`, so the mean of
/// `weight · Wi(ray)` is the measurement `⟨Wi, Le⟩`.
///
/// ```
/// use furnace::estimators::emission::{sample_particle, ParticleOrigin};
/// use furnace::scene::named::{AnalyticScene, PlaneUnderDisk};
/// use glam::DVec2;
///
/// let s = PlaneUnderDisk::new(0.5, 1.5, 2.0, 0.7, 10.0).unwrap();
/// let p = sample_particle(s.scene(), 0.3, DVec2::new(0.1, 0.7), DVec2::new(0.4, 0.2)).unwrap();
/// // A uniform diffuse disk: every particle carries the light's whole power π Le A.
/// let phi = std::f64::consts::PI * 2.0 * std::f64::consts::PI * 0.25;
/// assert!((p.weight - phi).abs() < 1e-12 * phi);
/// assert!(matches!(p.origin, ParticleOrigin::Surface { .. }));
/// assert!(p.ray.direction.z < 0.0); // the disk faces down
/// ```
pub fn sample_particle(
    scene: &Scene,
    u_select: f64,
    u_position: DVec2,
    u_direction: DVec2,
) -> Option<Particle> {
    let total = total_power(scene);
    if total <= 0.0 {
        return None;
    }
    let target = u_select * total;
    let area = scene.area_emitter_power();
    if target < area {
        // Given that an area emitter is chosen, `target / area` is uniform in [0, 1).
        let (id, pmf_area) = scene.select_emitter(target / area)?;
        let pmf = pmf_area * area / total;
        let shape = &scene.primitive(id).shape;
        let x = SurfacePoint::from_shape(shape.sample_area(u_position), id);
        let local = sample_cosine_hemisphere(u_direction);
        let w = Frame::from_normal(x.normal).to_world(local);
        // `1/|A|` cached at build (the shape's own `pdf_area`, without the call).
        let scale = 1.0 / (pmf * scene.pdf_area(id));
        return Some(Particle {
            ray: x.spawn_unit(w),
            weight: PI * scene.le(&x, w) * scale,
            origin: ParticleOrigin::Surface { x, scale },
            direction_pdf: cosine_hemisphere_pdf(local.z),
        });
    }
    let mut acc = area;
    for (i, l) in scene.delta_lights().iter().enumerate() {
        let phi = l.power();
        if phi <= 0.0 {
            continue;
        }
        acc += phi;
        if target < acc || i + 1 == scene.delta_lights().len() {
            let pmf = phi / total;
            let e = l.sample_emission(u_position, u_direction)?;
            let origin = match l.kind() {
                DeltaKind::Position => ParticleOrigin::Point {
                    position: e.origin,
                    light: i,
                    scale: 1.0 / pmf,
                },
                DeltaKind::Direction => ParticleOrigin::Beam,
            };
            return Some(Particle {
                ray: Ray::new(e.origin, e.direction),
                weight: e.weight / pmf,
                origin,
                direction_pdf: e.direction_pdf.unwrap_or(0.0),
            });
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::bsdf::Black;
    use crate::scene::emitter::{DiffuseEmission, PointLight};
    use crate::scene::shape::Disk;
    use crate::scene::{Primitive, SceneBuilder};

    /// Two disks of different power and a point light. With uniform diffuse emitters and
    /// lights chosen by power, every particle carries the whole `Σ Φ` (its weight is
    /// `Φ_k / P(k)`), and stratified choices pick each light in proportion to its power;
    /// a weight left undivided by `P(light)` (or by `p_A`) breaks the first check.
    #[test]
    fn every_particle_carries_the_whole_power() {
        let mut b = SceneBuilder::new();
        for (z, r, le) in [(1.0, 0.5, 2.0), (2.0, 0.25, 3.0)] {
            b.add(
                Primitive::new(
                    Disk::new(DVec3::new(0.0, 0.0, z), -DVec3::Z, r).unwrap(),
                    Black,
                )
                .emitting(DiffuseEmission::new(le).unwrap()),
            );
        }
        b.add_light(PointLight::new(DVec3::new(0.0, 0.0, 3.0), 0.5).unwrap());
        let scene = b.build().unwrap();
        let phi = [PI * 2.0 * PI * 0.25, PI * 3.0 * PI * 0.0625, 4.0 * PI * 0.5];
        let total: f64 = phi.iter().sum();
        assert!((total_power(&scene) - total).abs() < 1e-12 * total);
        let n = 3000;
        let mut counts = [0usize; 3];
        for i in 0..n {
            let u = (i as f64 + 0.5) / n as f64;
            let uv = DVec2::new(
                ((i * 7 % 13) as f64 + 0.5) / 13.0,
                ((i * 5 % 11) as f64 + 0.5) / 11.0,
            );
            let p = sample_particle(&scene, u, uv, DVec2::new(uv.y, uv.x)).unwrap();
            assert!((p.weight - total).abs() < 1e-12 * total, "{p:?}");
            let k = match p.origin {
                ParticleOrigin::Surface { x, scale } => {
                    let k = x.primitive.0;
                    let area = PI * [0.25, 0.0625][k];
                    let pmf = phi[k] / total;
                    assert!((scale - area / pmf).abs() < 1e-12 * scale, "{p:?}");
                    assert!(p.ray.direction.z < 0.0, "emits downwards: {p:?}");
                    let cos = -p.ray.direction.z;
                    assert!((p.direction_pdf - cos / PI).abs() < 1e-12);
                    k
                }
                ParticleOrigin::Point { light, .. } => {
                    assert_eq!(light, 0);
                    assert_eq!(p.ray.origin, DVec3::new(0.0, 0.0, 3.0));
                    2
                }
                ParticleOrigin::Beam => unreachable!("no beam in the scene"),
            };
            counts[k] += 1;
        }
        for k in 0..3 {
            let expected = n as f64 * phi[k] / total;
            assert!((counts[k] as f64 - expected).abs() <= 1.0, "{counts:?}");
        }
        assert!(chooses_light(&scene));
    }

    /// With one light there is nothing to choose: the particle is the same for every
    /// `u_select` (so a tracer draws none); two lights, or a light and an emitter, are
    /// chosen between.
    #[test]
    fn one_light_reads_no_selection_number() {
        let disk = |z: f64| {
            Primitive::new(
                Disk::new(DVec3::new(0.0, 0.0, z), -DVec3::Z, 0.5).unwrap(),
                Black,
            )
            .emitting(DiffuseEmission::new(2.0).unwrap())
        };
        let point = || PointLight::new(DVec3::new(0.0, 0.0, 3.0), 0.5).unwrap();
        let mut b = SceneBuilder::new();
        b.add(disk(1.0));
        b.add(Primitive::new(
            Disk::new(DVec3::ZERO, DVec3::Z, 5.0).unwrap(),
            Black,
        ));
        let one_emitter = b.build().unwrap();
        let mut b = SceneBuilder::new();
        b.add(Primitive::new(
            Disk::new(DVec3::ZERO, DVec3::Z, 5.0).unwrap(),
            Black,
        ));
        b.add_light(point());
        let one_point = b.build().unwrap();
        for scene in [&one_emitter, &one_point] {
            assert!(!chooses_light(scene));
            let (uv, w) = (DVec2::new(0.3, 0.7), DVec2::new(0.6, 0.2));
            let p = sample_particle(scene, 0.0, uv, w);
            assert!(p.is_some());
            for u in [0.25, 0.5, 0.999] {
                assert_eq!(sample_particle(scene, u, uv, w), p);
            }
        }
        let mut b = SceneBuilder::new();
        b.add(disk(1.0));
        b.add_light(point());
        assert!(chooses_light(&b.build().unwrap()));
        let mut b = SceneBuilder::new();
        b.add_light(point());
        b.add_light(point());
        assert!(chooses_light(&b.build().unwrap()));
        let mut b = SceneBuilder::new();
        b.add(disk(1.0));
        b.add(disk(2.0));
        let two = b.build().unwrap();
        assert!(chooses_light(&two));
        assert!(super::super::lights::chooses_emitter(&two));
        assert!(!super::super::lights::chooses_emitter(&one_emitter));
        assert!(!super::super::lights::chooses_emitter(&one_point));
    }
}
