//! Protecting what a render reads from what it writes: an output path is refused, before any
//! work, if it is a directory or names one of the render's input files (the scene, its meshes;
//! later its textures and a merge's parts), under any spelling (`./a/../scene.exr`, a symbolic
//! or hard link). Images themselves are always written to a temporary name and renamed into
//! place ([`crate::io::image::write_image`]), so a failed write leaves no partial file either.

use crate::geometry::shape::Shape;
use crate::scene::Scene;
use std::path::{Path, PathBuf};

/// The files `scene` was read from: `scene_file` (if it was read from a file) and every mesh's.
pub fn input_files(scene: &Scene, scene_file: Option<&Path>) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = scene_file.map(Path::to_path_buf).into_iter().collect();
    for object in &scene.objects {
        if let Shape::Mesh(mesh) = &object.shape
            && let Some(source) = mesh.source()
            && !files.iter().any(|f| f == source)
        {
            files.push(source.to_path_buf());
        }
    }
    files
}

/// Why an output path cannot be written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum OutputError {
    /// The path is a directory.
    #[error("{}: the output is a directory; give a file name, such as {}", .0.display(), .0.join("out.png").display())]
    Directory(PathBuf),
    /// The path is one of the inputs.
    #[error("{}: the output would overwrite the input file {}", output.display(), input.display())]
    Input {
        /// The output path as given.
        output: PathBuf,
        /// The input it names.
        input: PathBuf,
    },
}

/// Checks that `output` may be written: not a directory, and none of `inputs`.
pub fn check_output(output: &Path, inputs: &[PathBuf]) -> Result<(), OutputError> {
    if output.is_dir() {
        return Err(OutputError::Directory(output.to_path_buf()));
    }
    match inputs.iter().find(|input| same_file(output, input)) {
        Some(input) => Err(OutputError::Input {
            output: output.to_path_buf(),
            input: input.clone(),
        }),
        None => Ok(()),
    }
}

/// Whether `a` and `b` name the same file: the same device and inode if both exist (hard and
/// symbolic links included), else the same absolute path once `.`, `..` and links in their
/// directories are resolved.
fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return ma.dev() == mb.dev() && ma.ino() == mb.ino();
        }
    }
    match (resolved(a), resolved(b)) {
        (Some(a), Some(b)) => a == b,
        _ => false,
    }
}

/// `path` made absolute with its directory's links resolved (the file itself need not exist).
fn resolved(path: &Path) -> Option<PathBuf> {
    if let Ok(p) = path.canonicalize() {
        return Some(p);
    }
    let name = path.file_name()?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    Some(dir.canonicalize().ok()?.join(name))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_are_recognised_under_other_spellings() {
        let dir = std::env::temp_dir().join(format!("caustic-output-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        let scene = dir.join("scene.toml");
        std::fs::write(&scene, "x").unwrap();
        let inputs = vec![scene.clone()];
        let roundabout = dir.join("sub").join("..").join("scene.toml");
        assert!(matches!(
            check_output(&roundabout, &inputs),
            Err(OutputError::Input { .. })
        ));
        #[cfg(unix)]
        {
            let link = dir.join("link.png");
            std::os::unix::fs::symlink(&scene, &link).unwrap();
            assert!(check_output(&link, &inputs).is_err());
            let hard = dir.join("hard.exr");
            std::fs::hard_link(&scene, &hard).unwrap();
            assert!(check_output(&hard, &inputs).is_err());
        }
        assert_eq!(
            check_output(&dir, &inputs),
            Err(OutputError::Directory(dir.clone()))
        );
        assert_eq!(check_output(&dir.join("new.png"), &inputs), Ok(()));
        assert_eq!(check_output(&dir.join("sub/new.png"), &inputs), Ok(()));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
