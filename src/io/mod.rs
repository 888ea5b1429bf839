//! Reading scenes and writing images.

pub mod image;
pub mod scene_toml;

use std::path::{Path, PathBuf};

/// An error in a scene file, located precisely enough for a user to fix it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: {field}: {message}")]
pub struct SceneError {
    /// The scene file.
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// Dotted path of the offending field (`shapes[2].radius`), or `-` for the whole file.
    pub field: String,
    /// What is wrong.
    pub message: String,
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

/// Loads a scene from a path, choosing the reader by extension.
pub fn load_scene(path: &Path) -> Result<crate::scene::Scene, LoadError> {
    let text = std::fs::read_to_string(path).map_err(|source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(scene_toml::parse(&text, path)?)
}
