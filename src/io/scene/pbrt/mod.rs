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
mod lights;
mod materials;
mod params;
mod shapes;
mod spectra;
mod textures;
mod tokens;

use super::{Loaded, SceneError, Warning};
use crate::geometry::Vec3;
use crate::plugin::{Problem, Read, Site};
use std::path::{Path, PathBuf};

/// Most files an `Include`/`Import` chain may nest: deeper is taken for a loop.
pub const MAX_INCLUDE_DEPTH: usize = 32;

/// Parses a pbrt-v4 scene whose text is `text`; `file` names it in errors, and the files it
/// names (includes, meshes, images, spectra) are found relative to its folder, as pbrt-v4
/// finds them relative to the folder of the file it was started on.
pub fn parse_with(text: String, file: &Path) -> Result<Loaded, SceneError> {
    let mut reader = directives::Reader::new(file, text);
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

/// A file of the scene: where it is and its text.
struct Source {
    path: PathBuf,
    text: String,
}

/// The files read so far, numbered as [`Site`]s number them.
struct Sources {
    files: Vec<Source>,
    /// The folder relative paths are resolved in: the main file's.
    base: PathBuf,
}

impl Sources {
    /// The located error a problem is.
    fn error(&self, p: &Problem) -> SceneError {
        let source = &self.files[p.site.file as usize];
        SceneError::at_offset(
            &source.path,
            &source.text,
            p.site.offset,
            p.site.field.clone(),
            p.message.clone(),
        )
    }

    /// The path a scene names (given at `at`): absolute, or relative to the main file's folder.
    fn resolve(&self, name: &str, at: &Site) -> Read<PathBuf> {
        if name.is_empty() {
            return Err(at.problem("the file name is empty"));
        }
        let path = Path::new(name);
        let full = if path.is_absolute() {
            path.to_path_buf()
        } else {
            self.base.join(path)
        };
        if !full.is_file() {
            return Err(at.problem(format!(
                "cannot find the file {} (pbrt-v4 resolves relative names in the folder of the \
                 scene file it is given)",
                full.display()
            )));
        }
        Ok(full)
    }

    /// The text of the file at `path` (found at `at`), within the scene file size limit.
    fn read_text(&self, path: &Path, at: &Site) -> Read<String> {
        let bytes = crate::io::read_limited(path, super::MAX_SCENE_FILE_BYTES)
            .map_err(|e| at.problem(format!("cannot read {}: {e}", path.display())))?;
        String::from_utf8(bytes).map_err(|e| {
            at.problem(format!(
                "{} is not a text file: byte {} is not valid UTF-8",
                path.display(),
                e.utf8_error().valid_up_to()
            ))
        })
    }

    /// The wavelength–value pairs of the spectrum file `name`.
    fn spectrum_file(&self, name: &str, at: &Site) -> Read<Vec<(f64, f64)>> {
        let path = self.resolve(name, at)?;
        let text = self.read_text(&path, at)?;
        spectra::parse_spectrum_file(&text).map_err(|m| {
            at.problem(format!(
                "{}: {m} (a spectrum is a named one such as \"metal-Cu-eta\", pairs, or a file)",
                path.display()
            ))
        })
    }
}

/// A point transformed by a 4×4 matrix that may be projective (pbrt's transforms are).
fn apply_point(m: &glam::Mat4, p: Vec3) -> Vec3 {
    Vec3::from(m.project_point3(p.into()))
}

/// A direction transformed by the linear part of a matrix.
fn apply_vector(m: &glam::Mat4, v: Vec3) -> Vec3 {
    Vec3::from(m.transform_vector3(v.into()))
}
