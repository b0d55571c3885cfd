//! A renderer author's own sampler, BSDF and light sampling, written as they would be
//! outside furnace and checked through `furnace::components`: each passes, and each
//! planted sibling (a pdf off by a factor, a sampler that ignores half its domain, an
//! adjoint without the shading-normal factor, a light pdf left in area measure) fails at
//! the same settings, with its picture written under `target/tmp/component-pictures/`.
//!
//! False-positive rates: α = 1e-4 for each sampler's chi-square test; α = 1e-4
//! family-wise (Holm) over each BSDF's 6 chi-square cases and its adjointness test;
//! fixed seeds, so every verdict here is reproducible bit for bit.

use furnace::components::LightSampling;
use furnace::components::{
    bsdf_from_fns, sampler_from_fns, BsdfCheck, CheckKind, ComponentError, ComponentReport, Domain,
    LightCheck, Pictures, SamplerCheck, Verdict,
};
use furnace::estimators::BySolidAngle;
use furnace::scene::bsdf::{Bsdf, BsdfSample, Transport};
use furnace::scene::shape::{
    Disk, Orientation, Parallelogram, Shape, ShapePoint, Sphere, Triangle,
};
use furnace::space::sample::{Sampled, UniformDisk, Warp};
use furnace::space::Measure;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;
use std::path::PathBuf;

fn pictures() -> Pictures {
    Pictures::OnFailure(
        PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join("component-pictures")
            .join("components"),
    )
}

fn assert_failed_with_picture(report: &ComponentReport, kind: CheckKind) {
    assert_eq!(report.verdict_of(kind), Verdict::Fail, "{report}");
    assert_eq!(report.pictures.len(), 1, "no picture: {report}");
    assert!(report.pictures[0].exists(), "{report}");
    println!("{report}");
}

#[path = "components/bsdf.rs"]
mod bsdf;
#[path = "components/light.rs"]
mod light;
#[path = "components/sampler.rs"]
mod sampler;
