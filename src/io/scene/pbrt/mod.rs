//! pbrt-v4 scene files (`.pbrt`), for the subset documented in `docs/pbrt.md`.
//!
//! The reader follows pbrt-v4's own scene builder: directives are read in order, each acting
//! on the graphics state (the current transform, material, area light and orientation) that
//! `AttributeBegin`/`AttributeEnd` save and restore; the camera is placed by the transform in
//! force at `Camera`, the world by the transforms at each `Shape` and `LightSource`. Materials,
//! textures, shapes and lights become caustic's (materials through the same plugin
//! constructors as Mitsuba's, [`crate::plugin::bsdf`]), each with pbrt's meaning: its
//! left-handed camera, its `fov` on the shorter image axis, its lights' photometric
//! normalisation and `power`, its two-sided materials.
//!
//! Anything outside the subset (an unknown directive, type or parameter) is an error at its
//! file, line and column, never silently dropped; every approximation is a warning of its own.

mod camera;
mod directives;
mod envmap;
mod lights;
mod materials;
mod params;
mod shapes;
mod sources;
mod spectra;
mod state;
mod textures;
mod tokens;
mod transform;

pub use sources::MAX_INCLUDE_DEPTH;

use super::{Loaded, SceneError, Warning};
use std::path::Path;

/// Parses a pbrt-v4 scene whose text is `text`; `file` names it in errors, and the files it
/// names (includes, meshes, images, spectra) are found relative to its folder, as pbrt-v4
/// finds them relative to the folder of the file it was started on.
pub fn parse_with(text: String, file: &Path) -> Result<Loaded, SceneError> {
    let mut reader = state::Reader::new(file, text);
    match reader.run() {
        Ok(scene) => {
            let warnings = reader
                .warnings
                .iter()
                .map(|(site, message)| {
                    Warning::from(reader.sources.error(&site.problem(message.clone())))
                })
                .collect();
            Ok(Loaded { scene, warnings })
        }
        Err(p) => Err(reader.sources.error(&p)),
    }
}
