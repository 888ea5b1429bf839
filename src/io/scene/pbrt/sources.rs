//! The files of a pbrt scene: the main one and those it includes, numbered as the reader's
//! sites number them, and how the names a scene gives are found and read.

use crate::io::scene::SceneError;
use crate::plugin::{Problem, Read, Site};
use std::path::{Path, PathBuf};

/// Most files an `Include`/`Import` chain may nest: deeper is taken for a loop.
pub const MAX_INCLUDE_DEPTH: usize = 32;

/// A file of the scene: where it is and its text.
pub(super) struct Source {
    pub path: PathBuf,
    pub text: String,
}

/// The files read so far, numbered as [`Site`]s number them.
pub(super) struct Sources {
    pub files: Vec<Source>,
    /// The folder relative paths are resolved in: the main file's.
    pub base: PathBuf,
}

impl Sources {
    /// The located error a problem is.
    pub fn error(&self, p: &Problem) -> SceneError {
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
    pub fn resolve(&self, name: &str, at: &Site) -> Read<PathBuf> {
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
    pub fn read_text(&self, path: &Path, at: &Site) -> Read<String> {
        let bytes = crate::io::read_limited(path, crate::io::scene::MAX_SCENE_FILE_BYTES)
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
    pub fn spectrum_file(&self, name: &str, at: &Site) -> Read<Vec<(f64, f64)>> {
        let path = self.resolve(name, at)?;
        let text = self.read_text(&path, at)?;
        super::spectra::parse_spectrum_file(&text).map_err(|m| {
            at.problem(format!(
                "{}: {m} (a spectrum is a named one such as \"metal-Cu-eta\", pairs, or a file)",
                path.display()
            ))
        })
    }
}
