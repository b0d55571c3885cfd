//! The floors: each estimator as a bare loop written against its scene's geometry, in
//! f64 with `glam::DVec3`, drawing from the library's [`Generator`] with the same
//! per-path stream rule (`rng.for_path()`), the same sensor-ray sampling, the same
//! BSDF sampling (cosine-weighted by the concentric map, Shirley & Chiu 1997, with the
//! library's sines and cosines, `furnace::space::sample::sin_cos_octant`, in the
//! frame of Duff et al., JCGT 2017), the same light sampling (uniform by area on the
//! one emitter) and the same roulette (the library's default, `q = min(1, β/t)` from
//! [`START_DEPTH`], [`THRESHOLD`]): the same
//! estimator, so the same mean and σ, without traits, splats or scene loops.
//!
//! What a floor knows and the library cannot: its scene has one emitter (no selection
//! draw), ray directions are unit (`a = 1` in the quadratic), the receiving plane never
//! sees itself (only the disk is intersected from it), the plane's frame is the world's.
//! Where what a traced ray finds carries weight 0 (the disk after next-event estimation
//! on the plane) the floor still traces it, as the estimator does (kept by `black_box`).

use furnace::space::sample::{sin_cos_octant, sin_cos_turns};
use furnace::Generator;
use glam::DVec3;
use rand::RngExt;
use std::f64::consts::{FRAC_1_PI, FRAC_PI_4, PI};

/// The library's default roulette: played from this bounce on…
const START_DEPTH: usize = furnace::estimators::RussianRoulette::DEFAULT_START_DEPTH;
/// …with survival `q = min(1, β/THRESHOLD)`.
const THRESHOLD: f64 = furnace::estimators::RussianRoulette::DEFAULT_THRESHOLD;
use std::hint::black_box;

/// Sum and sum of squares of per-path values.
#[derive(Clone, Copy, Debug, Default)]
pub struct Tally {
    pub n: u64,
    pub sum: f64,
    pub sum2: f64,
}

impl Tally {
    #[inline(always)]
    pub fn push(&mut self, y: f64) {
        self.n += 1;
        self.sum += y;
        self.sum2 += y * y;
    }
    pub fn mean(&self) -> f64 {
        self.sum / self.n as f64
    }
    /// The per-path standard deviation.
    pub fn sigma(&self) -> f64 {
        let m = self.mean();
        ((self.sum2 / self.n as f64 - m * m) * self.n as f64 / (self.n - 1) as f64)
            .max(0.0)
            .sqrt()
    }
    pub fn std_error(&self) -> f64 {
        self.sigma() / (self.n as f64).sqrt()
    }
}

#[inline(always)]
fn u01(r: &mut Generator) -> f64 {
    r.random()
}

/// Shirley & Chiu's concentric map of `[0, 1)²` onto the unit disk.
#[inline(always)]
fn concentric(u0: f64, u1: f64) -> (f64, f64) {
    let (ax, ay) = (2.0 * u0 - 1.0, 2.0 * u1 - 1.0);
    if ax == 0.0 && ay == 0.0 {
        return (0.0, 0.0);
    }
    // θ = φ, or θ = π/2 − φ (cos and sin swapped), with |φ| ≤ π/4.
    if ax.abs() > ay.abs() {
        let (s, c) = sin_cos_octant(FRAC_PI_4 * (ay / ax));
        (ax * c, ax * s)
    } else {
        let (s, c) = sin_cos_octant(FRAC_PI_4 * (ax / ay));
        (ay * s, ay * c)
    }
}

/// Cosine-weighted direction about `+z` (Malley's method).
#[inline(always)]
fn cosine(r: &mut Generator) -> DVec3 {
    let (x, y) = concentric(u01(r), u01(r));
    DVec3::new(x, y, (1.0 - x * x - y * y).max(0.0).sqrt())
}

/// `v` in the frame of unit `n` (Duff et al. 2017, listing 3).
#[inline(always)]
fn to_world(n: DVec3, v: DVec3) -> DVec3 {
    let sign = 1.0_f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    let s = DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    let t = DVec3::new(b, sign + n.y * n.y * a, -n.y);
    v.x * s + v.y * t + v.z * n
}

/// A point uniform on the sphere of radius `radius` about the origin (`cos θ = 1 − 2u₀`)
/// and its inward normal.
#[inline(always)]
fn sphere_point(radius: f64, r: &mut Generator) -> (DVec3, DVec3) {
    let omc = 2.0 * u01(r);
    let sin_theta = (omc * (2.0 - omc)).max(0.0).sqrt();
    let (s, c) = sin_cos_turns(u01(r));
    let w = DVec3::new(sin_theta * c, sin_theta * s, 1.0 - omc);
    (radius * w, -w)
}

/// The furnace sphere (inward, Lambertian `ρ`, emitting `Le`) seen by an irradiance
/// meter over the whole sphere.
#[derive(Clone, Copy, Debug)]
pub struct Furnace {
    pub radius: f64,
    pub le: f64,
    pub rho: f64,
    pub nee: bool,
}

impl Furnace {
    /// Next-event estimation from `p` (inward normal `n`) with `f_s` on the front side:
    /// `f Le |cos θx| |cos θy| A / d²`.
    #[inline(always)]
    fn direct(&self, p: DVec3, n: DVec3, f: f64, r: &mut Generator) -> f64 {
        let (yp, ny) = sphere_point(self.radius, r);
        let v = yp - p;
        let d2 = v.length_squared();
        if d2 == 0.0 {
            return 0.0;
        }
        let dir = v / d2.sqrt();
        let cos_y = ny.dot(dir);
        let cos_x = n.dot(dir);
        if cos_y >= 0.0 || cos_x <= 0.0 {
            return 0.0;
        }
        let area = 4.0 * PI * self.radius * self.radius;
        f * self.le * cos_x * (-cos_y) * area / d2
    }

    /// One path's value.
    #[inline(never)]
    pub fn path(&self, rng: &mut Generator) -> f64 {
        let mut r = rng.for_path();
        let radius = self.radius;
        let (mut p, mut n) = sphere_point(radius, &mut r);
        let mut d = to_world(n, cosine(&mut r));
        let eps = 64.0 * f64::EPSILON * radius;
        // y = y0 + β₀ Σ β_k (…), β relative to β₀ = π.
        let mut y0 = 0.0;
        if self.nee {
            y0 = self.direct(p, n, 1.0, &mut r);
        }
        let f = self.rho * FRAC_1_PI;
        let mut sum = 0.0;
        let mut beta = 1.0;
        let mut depth = 0;
        loop {
            let o = p + eps * n;
            // Haines et al. 2019: stable quadratic with unit direction (a = 1).
            let b = o.dot(d);
            let perp = o - b * d;
            let disc = radius * radius - perp.length_squared();
            if disc < 0.0 {
                break;
            }
            let c = o.length_squared() - radius * radius;
            let q = -b - disc.sqrt().copysign(b);
            let (t0, t1) = (q, c / q);
            let (t0, t1) = if t0 > t1 { (t1, t0) } else { (t0, t1) };
            let t = if t0 > 0.0 { t0 } else { t1 };
            if t.is_nan() || t <= 0.0 {
                break;
            }
            p = o + t * d;
            n = -p / radius;
            if self.nee {
                sum += beta * self.direct(p, n, f, &mut r);
            } else if n.dot(d) < 0.0 {
                sum += beta * self.le;
            }
            d = to_world(n, cosine(&mut r));
            beta *= self.rho;
            depth += 1;
            if depth >= START_DEPTH {
                let q = (beta / THRESHOLD).min(1.0);
                if u01(&mut r) >= q {
                    break;
                }
                beta /= q;
            }
        }
        y0 + PI * sum
    }
}

/// The plane `z = 0` (Lambertian) under a disk light of radius `a` at height `h`
/// facing down (black, radiance `L0`), seen by an irradiance meter on the disk of
/// radius `meter` about the origin.
#[derive(Clone, Copy, Debug)]
pub struct Plane {
    pub a: f64,
    pub h: f64,
    pub l0: f64,
    pub meter: f64,
    pub scale: f64,
    pub nee: bool,
}

impl Plane {
    #[inline(never)]
    pub fn path(&self, rng: &mut Generator) -> f64 {
        let mut r = rng.for_path();
        let (x, y) = concentric(u01(&mut r), u01(&mut r));
        let p = DVec3::new(self.meter * x, self.meter * y, 0.0);
        let w = cosine(&mut r);
        let mut value = 0.0;
        if self.nee {
            let (lx, ly) = concentric(u01(&mut r), u01(&mut r));
            let v = DVec3::new(self.a * lx, self.a * ly, self.h) - p;
            let d2 = v.length_squared();
            let cos = v.z / d2.sqrt();
            if cos > 0.0 {
                value += self.l0 * cos * cos * (PI * self.a * self.a) / d2;
            }
        }
        // The sensor ray against the disk (the plane never sees itself).
        let eps = 64.0 * f64::EPSILON * (p.abs().max_element() + self.scale);
        let o = p + DVec3::new(0.0, 0.0, eps);
        let t = (self.h - o.z) / w.z;
        let hit = o + t * w;
        let found = t > 0.0 && hit.x * hit.x + hit.y * hit.y <= self.a * self.a;
        if self.nee {
            black_box(found);
        } else if found {
            value += PI * self.l0;
        }
        value
    }
}
