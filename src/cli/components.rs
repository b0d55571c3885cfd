//! `furnace check-sampler` and `furnace check-bsdf`: the component checks of
//! [`crate::components`] on the shipped samplers and BSDFs and on their planted siblings,
//! so that a user sees what a pass and a failure look like (verdicts, worst cells,
//! pictures) before checking their own.

use crate::components::planted::{
    AreaDensityInstead, BsdfDefect, HalfDomain, PdfFactor, PlantedBsdf,
};
use crate::components::{BsdfCheck, ComponentReport, Domain, Pictures, SamplerCheck, Verdict};
use crate::scene::bsdf::{Bsdf, Lambertian, OutgoingLobe, ShadingNormalLambertian};
use crate::scene::shape::{Parallelogram, Shape, Triangle};
use crate::space::sample::{
    CosineHemisphere, DirectionCone, SubtendedPoints, UniformCone, UniformDisk, UniformHemisphere,
    UniformParallelogram, UniformSphere, UniformTriangle, Warp,
};
use glam::DVec3;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

type BoxedWarp = Box<dyn Warp<Value = DVec3>>;

/// A shipped sampler or its planted sibling: name, what it is, its domain and itself.
struct SamplerEntry {
    name: &'static str,
    about: &'static str,
    make: fn() -> (Domain, BoxedWarp),
}

fn disk() -> UniformDisk {
    UniformDisk {
        center: DVec3::new(0.4, -1.0, 2.0),
        normal: DVec3::new(0.3, 0.5, -0.8).normalize(),
        radius: 0.75,
    }
}

/// Where the spherical polygons are seen from.
const SEEN_FROM: DVec3 = DVec3::new(0.3, -0.2, 0.1);

/// A rectangle (perpendicular edges) above [`SEEN_FROM`].
fn rectangle() -> Parallelogram {
    Parallelogram::new(
        DVec3::new(-0.6, 0.4, 1.3),
        DVec3::new(2.0, 0.5, 0.0),
        DVec3::new(-0.3, 1.2, 0.9),
    )
    .expect("a valid rectangle")
}

/// A parallelogram that is not a rectangle.
fn skewed() -> Parallelogram {
    Parallelogram::new(
        DVec3::new(-0.5, 0.2, 1.0),
        DVec3::new(2.0, 0.1, -0.3),
        DVec3::new(0.7, 1.2, 0.4),
    )
    .expect("a valid parallelogram")
}

fn triangle() -> Triangle {
    Triangle::new(
        DVec3::new(0.2, 0.1, 1.3),
        DVec3::new(1.7, 0.4, 0.8),
        DVec3::new(0.5, 1.9, 1.6),
    )
    .expect("a valid triangle")
}

/// The points a shape's solid-angle sampler draws from [`SEEN_FROM`], in area measure
/// (smooth over the shape, checked on its own parameterisation).
fn subtended(shape: &dyn Shape, normal: DVec3) -> SubtendedPoints {
    SubtendedPoints {
        sampler: shape
            .solid_angle_sampler(SEEN_FROM)
            .expect("the shape is seen from off its plane"),
        origin: SEEN_FROM,
        normal,
    }
}

fn parallelogram_domain(p: &Parallelogram) -> Domain {
    let (edge_u, edge_v) = p.edges();
    Domain::parallelogram(&UniformParallelogram {
        corner: p.corner(),
        edge_u,
        edge_v,
    })
}

fn triangle_domain(t: &Triangle) -> Domain {
    let [p0, p1, p2] = t.vertices();
    Domain::triangle(&UniformTriangle { p0, p1, p2 })
}

fn samplers() -> Vec<SamplerEntry> {
    vec![
        SamplerEntry {
            name: "cosine-hemisphere",
            about: "cosine-weighted hemisphere, p_σ = cos θ/π",
            make: || (Domain::hemisphere(DVec3::Z), Box::new(CosineHemisphere)),
        },
        SamplerEntry {
            name: "uniform-hemisphere",
            about: "uniform hemisphere, p_σ = 1/(2π)",
            make: || (Domain::hemisphere(DVec3::Z), Box::new(UniformHemisphere)),
        },
        SamplerEntry {
            name: "uniform-sphere",
            about: "uniform sphere, p_σ = 1/(4π)",
            make: || (Domain::sphere(), Box::new(UniformSphere)),
        },
        SamplerEntry {
            name: "uniform-cone",
            about: "uniform cone 1 − cos θ ≤ 0.3",
            make: || {
                (
                    Domain::cone(DVec3::Z, 0.3),
                    Box::new(UniformCone {
                        one_minus_cos_max: 0.3,
                    }),
                )
            },
        },
        SamplerEntry {
            name: "sphere-solid-angle",
            about: "a sphere of radius 1.1 by its solid angle from outside",
            make: || {
                let s = DirectionCone::of_sphere(
                    DVec3::new(0.3, -0.2, 0.1),
                    DVec3::new(1.3, 0.8, 2.1),
                    1.1,
                )
                .expect("the origin is outside the sphere");
                (Domain::cone(s.axis(), s.one_minus_cos_max()), Box::new(s))
            },
        },
        SamplerEntry {
            name: "uniform-disk",
            about: "uniform disk of radius 0.75 (concentric map)",
            make: || (Domain::disk(&disk()), Box::new(disk())),
        },
        SamplerEntry {
            name: "uniform-triangle",
            about: "uniform triangle (square-root warp)",
            make: || {
                let t = UniformTriangle {
                    p0: DVec3::new(0.2, 0.1, -0.3),
                    p1: DVec3::new(1.7, 0.4, 0.2),
                    p2: DVec3::new(0.5, 1.9, 0.6),
                };
                (Domain::triangle(&t), Box::new(t))
            },
        },
        SamplerEntry {
            name: "uniform-parallelogram",
            about: "uniform parallelogram",
            make: || {
                let p = UniformParallelogram {
                    corner: DVec3::new(-0.5, 0.2, 1.0),
                    edge_u: DVec3::new(2.0, 0.1, -0.3),
                    edge_v: DVec3::new(0.7, 1.2, 0.4),
                };
                (Domain::parallelogram(&p), Box::new(p))
            },
        },
        SamplerEntry {
            name: "spherical-rectangle",
            about: "a rectangle by its solid angle (Ureña, Fajardo & King 2013), as points: p_A = |cos θ_y|/(Ω d²)",
            make: || {
                let r = rectangle();
                (
                    parallelogram_domain(&r),
                    Box::new(subtended(&r, r.normal())),
                )
            },
        },
        SamplerEntry {
            name: "spherical-triangle",
            about: "a triangle by its solid angle (Arvo 1995), as points: p_A = |cos θ_y|/(Ω d²)",
            make: || {
                let t = triangle();
                (triangle_domain(&t), Box::new(subtended(&t, t.normal())))
            },
        },
        SamplerEntry {
            name: "spherical-parallelogram",
            about: "a parallelogram by its solid angle, as two spherical triangles (Arvo 1995)",
            make: || {
                let p = skewed();
                (
                    parallelogram_domain(&p),
                    Box::new(subtended(&p, p.normal())),
                )
            },
        },
        SamplerEntry {
            name: "planted-spherical-rectangle-planar-solid-angle",
            about: "planted: the spherical rectangle with Ω ≈ A cos θ/d² at its centre",
            make: || {
                let r = rectangle();
                let points = subtended(&r, r.normal());
                let v = r.vertices();
                let d = 0.25 * (v[0] + v[1] + v[2] + v[3]) - SEEN_FROM;
                let planar = r.area() * r.normal().dot(d).abs() / d.length().powi(3);
                (
                    parallelogram_domain(&r),
                    Box::new(PdfFactor {
                        warp: points,
                        factor: points.sampler.solid_angle() / planar,
                    }),
                )
            },
        },
        SamplerEntry {
            name: "planted-spherical-triangle-area-pdf",
            about: "planted: the spherical triangle keeping the area density 1/A",
            make: || {
                let t = triangle();
                (
                    triangle_domain(&t),
                    Box::new(AreaDensityInstead {
                        warp: subtended(&t, t.normal()),
                        area: t.area(),
                    }),
                )
            },
        },
        SamplerEntry {
            name: "planted-pdf-factor",
            about: "planted: the cosine hemisphere with its pdf × 0.75",
            make: || {
                (
                    Domain::hemisphere(DVec3::Z),
                    Box::new(PdfFactor {
                        warp: CosineHemisphere,
                        factor: 0.75,
                    }),
                )
            },
        },
        SamplerEntry {
            name: "planted-half-domain",
            about: "planted: the uniform sphere drawing only half its azimuths",
            make: || {
                (
                    Domain::sphere(),
                    Box::new(HalfDomain {
                        warp: UniformSphere,
                    }),
                )
            },
        },
        SamplerEntry {
            name: "planted-disk-half-domain",
            about: "planted: the uniform disk drawing only half of it",
            make: || (Domain::disk(&disk()), Box::new(HalfDomain { warp: disk() })),
        },
    ]
}

/// A shipped BSDF or its planted sibling, with the azimuths its grid needs.
struct BsdfEntry {
    name: &'static str,
    about: &'static str,
    azimuths: &'static [f64],
    make: fn() -> Box<dyn Bsdf>,
}

fn bsdfs() -> Vec<BsdfEntry> {
    vec![
        BsdfEntry {
            name: "lambertian",
            about: "Lambertian, ρ = 0.8",
            azimuths: &[0.0],
            make: || Box::new(Lambertian::new(0.8).expect("valid")),
        },
        BsdfEntry {
            name: "shading-normal",
            about: "Lambertian with a shading normal tilted 0.5 rad towards +x, ρ = 0.7 (non-reciprocal, not energy-conserving)",
            azimuths: &[0.0, 180.0],
            make: || Box::new(ShadingNormalLambertian::new(0.7, 0.5).expect("valid")),
        },
        BsdfEntry {
            name: "outgoing-lobe",
            about: "outgoing cosine-power lobe m = 3, ρ = 0.9 (non-reciprocal)",
            azimuths: &[0.0],
            make: || Box::new(OutgoingLobe::new(0.9, 3.0).expect("valid")),
        },
        BsdfEntry {
            name: "planted-pdf-factor",
            about: "planted: the Lambertian with its pdf × 0.5",
            azimuths: &[0.0],
            make: || {
                Box::new(PlantedBsdf {
                    bsdf: Lambertian::new(0.8).expect("valid"),
                    defect: BsdfDefect::PdfFactor(0.5),
                })
            },
        },
        BsdfEntry {
            name: "planted-half-domain",
            about: "planted: the outgoing lobe sampling only half its azimuths",
            azimuths: &[0.0],
            make: || {
                Box::new(PlantedBsdf {
                    bsdf: OutgoingLobe::new(0.9, 3.0).expect("valid"),
                    defect: BsdfDefect::HalfDomain,
                })
            },
        },
        BsdfEntry {
            name: "planted-adjoint-without-shading-factor",
            about: "planted: the shading-normal Lambertian whose adjoint forgets |ωo·n_s| |ωi·n_g| / (|ωo·n_g| |ωi·n_s|)",
            azimuths: &[0.0, 180.0],
            make: || Box::new(PlantedBsdf::adjoint_without_shading_factor()),
        },
    ]
}

/// The names and descriptions, one a line.
fn listing<'a>(entries: impl Iterator<Item = (&'a str, &'a str)>) -> String {
    entries.map(|(n, a)| format!("  {n:<40} {a}\n")).collect()
}

/// The output folder: `--pictures DIR` or `reports/components`.
fn folder(dir: &Option<PathBuf>) -> PathBuf {
    dir.clone()
        .unwrap_or_else(|| PathBuf::from("reports/components"))
}

/// Where and when pictures go.
fn pictures(dir: PathBuf, always: bool) -> Pictures {
    if always {
        Pictures::Always(dir)
    } else {
        Pictures::OnFailure(dir)
    }
}

/// Prints the report and writes it as `<dir>/<name>.json`; 0 when it passed, 1 when it
/// failed or was inconclusive, 2 when the report cannot be written.
fn finish(report: ComponentReport, dir: &Path) -> ExitCode {
    use std::io::Write;
    let path = dir.join(format!("{}.json", report.file_stem()));
    let json = serde_json::to_string_pretty(&report).expect("a report serialises");
    if let Err(e) = crate::report::write_atomically(&path, json.as_bytes()) {
        return super::bad_input(format!("cannot write {}: {e}", path.display()));
    }
    // A closed pipe (`| head`) is not an error of the check.
    let _ = writeln!(std::io::stdout(), "{report}\n  report: {}", path.display());
    match report.verdict() {
        Verdict::Pass | Verdict::NotApplicable => ExitCode::SUCCESS,
        Verdict::Fail | Verdict::Inconclusive => ExitCode::from(1),
    }
}

/// The arguments of `check-sampler` and `check-bsdf`.
#[derive(Debug, clap::Args)]
pub struct ComponentArgs {
    /// The component (omit it for the list).
    pub name: Option<String>,
    /// Folder of the report (<name>.json) and the pictures [default: reports/components].
    #[arg(long)]
    pub pictures: Option<PathBuf>,
    /// Write the pictures even when every check passes.
    #[arg(long)]
    pub always_pictures: bool,
    /// Seed of the random streams.
    #[arg(long)]
    pub seed: Option<u64>,
}

/// `furnace check-sampler`.
pub fn check_sampler(args: ComponentArgs) -> ExitCode {
    let entries = samplers();
    let list = listing(entries.iter().map(|e| (e.name, e.about)));
    let Some(name) = args.name else {
        print!("samplers (furnace check-sampler NAME):\n{list}");
        return ExitCode::SUCCESS;
    };
    let Some(entry) = entries.iter().find(|e| e.name == name) else {
        return super::bad_input(format!(
            "unknown sampler {name:?}; the samplers are:\n{list}"
        ));
    };
    let (domain, warp) = (entry.make)();
    let dir = folder(&args.pictures);
    let mut check =
        SamplerCheck::new(entry.name, domain).pictures(pictures(dir.clone(), args.always_pictures));
    if let Some(seed) = args.seed {
        check = check.seed(seed);
    }
    match check.check(warp.as_ref()) {
        Ok(report) => finish(report, &dir),
        Err(e) => super::bad_input(e),
    }
}

/// `furnace check-bsdf`.
pub fn check_bsdf(args: ComponentArgs) -> ExitCode {
    let entries = bsdfs();
    let list = listing(entries.iter().map(|e| (e.name, e.about)));
    let Some(name) = args.name else {
        print!("BSDFs (furnace check-bsdf NAME):\n{list}");
        return ExitCode::SUCCESS;
    };
    let Some(entry) = entries.iter().find(|e| e.name == name) else {
        return super::bad_input(format!("unknown BSDF {name:?}; the BSDFs are:\n{list}"));
    };
    let bsdf = (entry.make)();
    let dir = folder(&args.pictures);
    let mut check = BsdfCheck::new()
        .name(entry.name)
        .azimuths_degrees(entry.azimuths)
        .pictures(pictures(dir.clone(), args.always_pictures));
    if let Some(seed) = args.seed {
        check = check.seed(seed);
    }
    match check.check(bsdf.as_ref()) {
        Ok(report) => finish(report, &dir),
        Err(e) => super::bad_input(e),
    }
}
