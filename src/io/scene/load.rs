//! Loading a scene file: reading it within its size limit and choosing the reader by
//! extension. Apart from the vocabulary the readers share (`io/scene/mod.rs`: errors, warnings,
//! options) so that the readers, which use it, are not imported back by it.

use super::{LoadError, LoadOptions, Loaded, MAX_SCENE_FILE_BYTES, SceneError, mitsuba, pbrt};
use crate::io::{ReadLimitedError, read_limited};
use std::path::Path;

/// Loads a scene from a path, choosing the reader by extension: `.xml` is a Mitsuba 3 scene
/// ([`mitsuba`](super::mitsuba)), `.pbrt` a pbrt-v4 scene ([`pbrt`](super::pbrt)), anything
/// else the TOML format ([`toml`](super::toml)). Warnings are printed to
/// standard error; [`load_scene_with`] returns them instead.
///
/// A file larger than [`MAX_SCENE_FILE_BYTES`] is refused unread. A file that is not text (not
/// UTF-8) is reported as a [`SceneError`] at the first byte that
/// is not, like any other file that is not a scene, rather than as an I/O failure.
pub fn load_scene(path: &Path) -> Result<crate::scene::Scene, LoadError> {
    let loaded = load_scene_with(path, &LoadOptions::default())?;
    for w in &loaded.warnings {
        eprintln!("warning: {w}");
    }
    Ok(loaded.scene)
}

/// [`load_scene`] with options (the `-D` parameters of a Mitsuba scene), returning the
/// warnings with the scene.
pub fn load_scene_with(path: &Path, options: &LoadOptions) -> Result<Loaded, LoadError> {
    let bytes = match read_limited(path, MAX_SCENE_FILE_BYTES) {
        Ok(bytes) => bytes,
        Err(ReadLimitedError::Io(source)) => {
            return Err(LoadError::Io {
                path: path.to_path_buf(),
                source,
            });
        }
        Err(e @ ReadLimitedError::TooLarge { .. }) => {
            return Err(SceneError::at_offset(path, "", 0, "-", e.to_string()).into());
        }
    };
    parse_scene_bytes_with(bytes, path, options)
}

/// Parses the bytes of a scene file as [`load_scene`] does after reading it: by `path`'s
/// extension, with mesh files looked for beside `path`. The entry point of the fuzz targets
/// and of the corpus test, which feed bytes that were never a file.
pub fn parse_scene_bytes(bytes: Vec<u8>, path: &Path) -> Result<crate::scene::Scene, LoadError> {
    parse_scene_bytes_with(bytes, path, &LoadOptions::default()).map(|l| l.scene)
}

/// [`parse_scene_bytes`] with options, returning the warnings with the scene.
fn parse_scene_bytes_with(
    bytes: Vec<u8>,
    path: &Path,
    options: &LoadOptions,
) -> Result<Loaded, LoadError> {
    let xml = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xml"));
    let pbrt_file = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("pbrt"));
    let text = match String::from_utf8(bytes) {
        Ok(text) => text,
        Err(e) => {
            let valid = e.utf8_error().valid_up_to();
            let prefix = String::from_utf8_lossy(&e.as_bytes()[..valid]);
            let kind = if xml {
                "a Mitsuba scene is an XML text file"
            } else if pbrt_file {
                "a pbrt scene is a text file"
            } else {
                "a scene is a TOML text file"
            };
            return Err(SceneError::at_offset(
                path,
                &prefix,
                valid,
                "-",
                format!("not a text file: byte {valid} is not valid UTF-8 ({kind})"),
            )
            .into());
        }
    };
    if xml {
        Ok(mitsuba::parse_with(text, path, options)?)
    } else {
        if let Some((name, _)) = options.defines.first() {
            let kind = if pbrt_file { "pbrt" } else { "TOML" };
            return Err(SceneError::at_offset(
                path,
                &text,
                0,
                "-",
                format!(
                    "-D {name}=... gives a parameter of Mitsuba scenes (.xml); this {kind} scene has none"
                ),
            )
            .into());
        }
        if pbrt_file {
            return Ok(pbrt::parse_with(text, path)?);
        }
        Ok(Loaded {
            scene: super::toml::parse(&text, path)?,
            warnings: Vec::new(),
        })
    }
}
