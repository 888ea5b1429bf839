//! Reading scenes: the scene formats, each in a folder of its own (`mitsuba/`, `pbrt/`,
//! `toml/`), and what they share — the located [`SceneError`],
//! the [`LoadOptions`] a command line adds, and [`load_scene`], which picks the reader.

mod load;
pub mod mitsuba;
pub mod pbrt;
pub mod suggest;
pub mod toml;

pub use load::{load_scene, load_scene_with, parse_scene_bytes};

use std::path::{Path, PathBuf};

/// Largest scene file (TOML, Mitsuba XML or pbrt), in bytes: 64 MiB. The largest shipped scene is a
/// few kilobytes; geometry belongs in mesh files. A limit part of the format: a stray `/dev/zero`
/// or a multi-gigabyte file is refused before it is read, not parsed until memory runs out.
pub const MAX_SCENE_FILE_BYTES: u64 = 64 << 20;

/// An error in a scene file, located precisely enough for a user to fix it.
///
/// It displays as `file:line:column: field: message`, the form editors and terminals turn into
/// a link to the spot.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: {field}: {message}")]
pub struct SceneError {
    /// The scene file.
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column, counted in characters (not bytes), as editors count them.
    pub column: usize,
    /// Dotted path of the offending field (`shapes[2].radius`), or `-` for the whole file (a
    /// file that is not TOML at all).
    pub field: String,
    /// What is wrong, and what was expected.
    pub message: String,
}

impl SceneError {
    /// An error about the byte `offset` of `text`, the contents of `file`.
    ///
    /// The offset is turned into a line and a column here, so that readers only ever deal in
    /// the byte spans their parsers report.
    pub fn at_offset(
        file: &Path,
        text: &str,
        offset: usize,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        let (line, column) = line_column(text, offset);
        Self {
            file: file.to_path_buf(),
            line,
            column,
            field: field.into(),
            message: message.into(),
        }
    }
}

/// A setting a reader could not honour exactly and approximated (a sampler type, a film's
/// pixel format): located like a [`SceneError`], reported on standard error, never an error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: {field}: {message}")]
pub struct Warning {
    /// The scene file.
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
    /// Path of the element the setting is on.
    pub field: String,
    /// What is approximated, and how.
    pub message: String,
}

impl From<SceneError> for Warning {
    fn from(e: SceneError) -> Self {
        Self {
            file: e.file,
            line: e.line,
            column: e.column,
            field: e.field,
            message: e.message,
        }
    }
}

/// How to load a scene: what the scene file leaves to the command line.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadOptions {
    /// Mitsuba scenes: the `$name` parameters given as `-D name=value` (as `mitsuba -D`), in
    /// order. They override the scene's `<default>`s.
    pub defines: Vec<(String, String)>,
}

impl LoadOptions {
    /// Adds the parameter of a `-D` argument, `name=value`; an error for a malformed one or a
    /// name given twice.
    pub fn define(&mut self, argument: &str) -> Result<(), String> {
        let Some((name, value)) = argument.split_once('=') else {
            return Err(format!(
                "-D takes name=value, found {argument:?} (as in `-D spp=16`)"
            ));
        };
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(format!(
                "-D {argument}: a parameter name is letters, digits and `_`, found {name:?}"
            ));
        }
        if self.defines.iter().any(|(n, _)| n == name) {
            return Err(format!("-D {name}=... is given twice"));
        }
        self.defines.push((name.to_string(), value.to_string()));
        Ok(())
    }
}

/// A loaded scene with what the reader approximated.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The scene.
    pub scene: crate::scene::Scene,
    /// Settings approximated, each located in the scene file (to print before rendering).
    pub warnings: Vec<Warning>,
}

/// The 1-based line and character column of byte `offset` in `text`.
pub(crate) fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    // Spans always fall on character boundaries; stepping back keeps a stray one safe.
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |nl| nl + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

/// Why a scene could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file was read but is not a valid scene.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// Neither a file nor a built-in scene has that name.
    #[error("no scene file or built-in scene named `{0}` (try `caustic scenes`)")]
    NotFound(String),
}

#[cfg(test)]
mod tests {
    use super::line_column;

    #[test]
    fn lines_and_columns_are_one_based_and_count_characters() {
        let text = "ab\nçd = 1\n";
        assert_eq!(line_column(text, 0), (1, 1));
        assert_eq!(line_column(text, 3), (2, 1));
        // `d` is the fifth byte of line 2 but its second character.
        assert_eq!(line_column(text, 5), (2, 2));
        assert_eq!(line_column(text, text.len()), (3, 1));
    }
}
