//! pbrt-v4 scenes, in the scene description format of
//! <https://pbrt.org/fileformat-v4> (directives `LookAt`, `Scale`, `Camera`, `Sampler`,
//! `Film`, `PixelFilter`, `Integrator`, `WorldBegin`, `AttributeBegin`/`AttributeEnd`,
//! `Translate`, `Rotate`, `ReverseOrientation`, `Material`, `AreaLightSource`,
//! `LightSource`, `Shape`; parameters typed as `"type name" [values]`). pbrt-v4 has no
//! radiance or irradiance meter, so only pinhole cameras are exported.
//!
//! Conventions carried over: pbrt's `perspective` `fov` spans the shorter image axis
//! (furnace's spans the width); its camera space is left-handed, so `Scale -1 1 1` before
//! `LookAt` keeps image columns running along `forward × up`; `ReverseOrientation` turns a
//! sphere's normals inwards (an area light emits on its normal's side); a triangle's
//! normal is `(p1 − p0) × (p2 − p0)`; `diffuse` reflects on both sides.

use super::model::{Lowered, Meter, Unsupported};
use crate::suite::{LightSpec, MaterialSpec, ShapeSpec};
use glam::DVec3;
use std::fmt::Write;

/// The path integrator's depth limit: the truncated Neumann sum differs from the closed
/// form by `ρ^maxdepth`, below 1e-40 for every albedo up to 0.9.
pub const MAX_DEPTH: u32 = 1000;

fn num(v: f64) -> String {
    format!("{v:?}")
}

fn triple(v: DVec3) -> String {
    [v.x, v.y, v.z].map(num).join(" ")
}

/// pbrt's vertical-or-horizontal field of view, in degrees, for furnace's horizontal one.
pub fn pbrt_fov(fov_degrees: f64, width: usize, height: usize) -> f64 {
    if height >= width {
        fov_degrees
    } else {
        let t = (0.5 * fov_degrees.to_radians()).tan() * height as f64 / width as f64;
        2.0 * t.atan().to_degrees()
    }
}

/// The `.pbrt` file for `meter` in `scene`; `header` lines become comments.
pub fn scene_file(
    scene: &Lowered,
    meter: &Meter,
    header: &[String],
    spp: u32,
) -> Result<String, Unsupported> {
    let Meter::Pinhole {
        position,
        forward,
        up,
        fov_degrees,
        width,
        height,
    } = meter
    else {
        return Err(Unsupported(
            "pbrt-v4 has no radiance meter or irradiance meter (its cameras are perspective, orthographic, realistic and spherical); only pinhole cameras are exported".into(),
        ));
    };
    let mut out = String::new();
    for h in header {
        let _ = writeln!(out, "# {h}");
    }
    out += "# Format: pbrt-v4 scene description, https://pbrt.org/fileformat-v4\n";
    out += "# Render: pbrt --spp N --seed S this.pbrt (writes the film's EXR)\n\n";
    out += "Scale -1 1 1  # pbrt's camera space is left-handed: image columns run along forward × up\n";
    let _ = writeln!(
        out,
        "LookAt {}  {}  {}",
        triple(*position),
        triple(*position + *forward),
        triple(*up)
    );
    let _ = writeln!(
        out,
        "Camera \"perspective\" \"float fov\" [ {} ]  # {} degrees across the width",
        num(pbrt_fov(*fov_degrees, *width, *height)),
        num(*fov_degrees)
    );
    let _ = writeln!(
        out,
        "Sampler \"independent\" \"integer pixelsamples\" [ {spp} ]"
    );
    let _ = writeln!(
        out,
        "Integrator \"path\" \"integer maxdepth\" [ {MAX_DEPTH} ]"
    );
    let _ = writeln!(
        out,
        "Film \"rgb\" \"integer xresolution\" [ {width} ] \"integer yresolution\" [ {height} ] \"string filename\" [ \"furnace.exr\" ]"
    );
    out +=
        "PixelFilter \"box\" \"float xradius\" [ 0.5 ] \"float yradius\" [ 0.5 ]\n\nWorldBegin\n";
    for (i, p) in scene.primitives.iter().enumerate() {
        let albedo = match p.material {
            MaterialSpec::Lambertian { albedo } => albedo,
            _ => 0.0,
        };
        let _ = writeln!(out, "\n# primitive {i}\nAttributeBegin");
        let _ = writeln!(
            out,
            "    Material \"diffuse\" \"rgb reflectance\" [ {} ]",
            triple(DVec3::splat(albedo))
        );
        if let Some(le) = p.emission.filter(|&le| le > 0.0) {
            let _ = writeln!(
                out,
                "    AreaLightSource \"diffuse\" \"rgb L\" [ {} ]",
                triple(DVec3::splat(le))
            );
        }
        match p.shape {
            ShapeSpec::Sphere {
                center,
                radius,
                inward,
            } => {
                let _ = writeln!(out, "    Translate {}", triple(center.into()));
                if inward {
                    out += "    ReverseOrientation  # normals point inwards: seen from inside\n";
                }
                let _ = writeln!(
                    out,
                    "    Shape \"sphere\" \"float radius\" [ {} ]",
                    num(radius)
                );
            }
            ShapeSpec::Disk {
                center,
                normal,
                radius,
            } => {
                // pbrt's disk lies in z = 0 with normal +z: turned onto `normal`.
                let n = DVec3::from(normal).normalize();
                let _ = writeln!(out, "    Translate {}", triple(center.into()));
                let axis = DVec3::Z.cross(n);
                if axis.length() > 1e-12 {
                    let angle = n.z.clamp(-1.0, 1.0).acos().to_degrees();
                    let _ = writeln!(
                        out,
                        "    Rotate {} {}",
                        num(angle),
                        triple(axis.normalize())
                    );
                } else if n.z < 0.0 {
                    out += "    Rotate 180.0 1.0 0.0 0.0\n";
                }
                let _ = writeln!(
                    out,
                    "    Shape \"disk\" \"float radius\" [ {} ]",
                    num(radius)
                );
            }
            ShapeSpec::Parallelogram { corner, e1, e2 } => {
                let (c, e1, e2) = (DVec3::from(corner), DVec3::from(e1), DVec3::from(e2));
                let _ = writeln!(
                    out,
                    "    Shape \"trianglemesh\" \"point3 P\" [ {}  {}  {}  {} ] \"integer indices\" [ 0 1 2 0 2 3 ]",
                    triple(c),
                    triple(c + e1),
                    triple(c + e1 + e2),
                    triple(c + e2)
                );
            }
            ShapeSpec::Triangle {
                vertices: [v0, v1, v2],
            } => {
                let _ = writeln!(
                    out,
                    "    Shape \"trianglemesh\" \"point3 P\" [ {}  {}  {} ] \"integer indices\" [ 0 1 2 ]",
                    triple(v0.into()),
                    triple(v1.into()),
                    triple(v2.into())
                );
            }
        }
        out += "AttributeEnd\n";
    }
    for l in &scene.lights {
        match *l {
            LightSpec::Point {
                position,
                intensity,
            } => {
                let _ = writeln!(
                    out,
                    "\nLightSource \"point\" \"rgb I\" [ {} ] \"point3 from\" [ {} ]",
                    triple(DVec3::splat(intensity)),
                    triple(position.into())
                );
            }
            LightSpec::Beam { .. } => {
                return Err(Unsupported(
                    "a collimated beam (see the scene's reason)".into(),
                ))
            }
        }
    }
    Ok(out)
}
