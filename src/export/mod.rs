//! Export to other renderers, and gating them: a suite's scenes and sensors written in
//! Mitsuba 3's and pbrt-v4's own formats with their expected values and a manifest
//! (`manifest`), and another renderer run on them in independent chunks whose means are
//! judged by the gate like furnace's own estimators (`external`, over a renderer process
//! from `renderer` whose chunks `source` hands to the study engine). What a format
//! cannot say is reported per case with the reason.
//!
//! Sits on [`crate::suite`] (it reads resolved suites), beside [`crate::report`], below
//! [`crate::cli`].

mod external;
mod manifest;
mod mitsuba;
mod model;
mod pbrt;
mod renderer;
mod source;

pub use external::{run_external, ExternalError, ExternalOptions, Integrator};
pub use manifest::{export_suite, Entry, Export, Format, Manifest, Skipped};
pub use mitsuba::{
    python as mitsuba_python, scene_tree as mitsuba_tree, xml as mitsuba_xml, Node, Value,
};
pub use model::{
    lower_scene, lower_sensor, scene_for, Lowered, Meter, MeterRegion, Unsupported, HOST_OFFSET,
};
pub use pbrt::{pbrt_fov, scene_file as pbrt_scene, MAX_DEPTH as PBRT_MAX_DEPTH};
pub use renderer::{
    ChunkValues, CommandRenderer, MitsubaRenderer, Renderer, RendererError, MAX_SPP_PER_PIXEL,
};

#[cfg(test)]
mod tests;
