//! Writing images, with the format chosen by the file extension.
//!
//! Files are written to a temporary name beside the target and renamed into place, so a
//! failed or interrupted write never leaves a half-written image under the requested name.

use crate::film::Image;
use std::path::{Path, PathBuf};

/// Output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// 8-bit sRGB PNG (tonemapped by exposure and clamping).
    Png,
}

/// Why an image could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// The extension names no supported format.
    #[error("{}: unsupported image format (use .png)", .0.display())]
    UnknownFormat(PathBuf),
    /// Writing failed.
    #[error("{}: {source}", path.display())]
    Write {
        /// The target file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Encoding failed.
    #[error("{}: {message}", path.display())]
    Encode {
        /// The target file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
}

impl ImageFormat {
    /// The format a path's extension asks for.
    pub fn from_path(path: &Path) -> Result<Self, ImageError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref()
        {
            Some("png") => Ok(Self::Png),
            _ => Err(ImageError::UnknownFormat(path.to_path_buf())),
        }
    }
}

/// Writes `image` to `path` in the format its extension names.
pub fn write_image(image: &Image, path: &Path, exposure: f32) -> Result<(), ImageError> {
    let format = ImageFormat::from_path(path)?;
    let bytes = match format {
        ImageFormat::Png => encode_png(image, exposure, path)?,
    };
    write_atomically(path, &bytes)
}

fn encode_png(image: &Image, exposure: f32, path: &Path) -> Result<Vec<u8>, ImageError> {
    let mut out = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut out);
    image::ImageEncoder::write_image(
        encoder,
        &image.to_srgb8(exposure),
        image.width,
        image.height,
        image::ExtendedColorType::Rgb8,
    )
    .map_err(|e| ImageError::Encode {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    Ok(out)
}

/// Writes to a temporary sibling file, then renames it over `path`.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), ImageError> {
    let err = |source| ImageError::Write {
        path: path.to_path_buf(),
        source,
    };
    let file_name = path.file_name().ok_or_else(|| {
        err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a file name",
        ))
    })?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(file_name);
    tmp_name.push(format!(".{}.tmp", std::process::id()));
    let tmp = path.with_file_name(tmp_name);
    if let Err(e) = std::fs::write(&tmp, bytes) {
        let _ = std::fs::remove_file(&tmp);
        return Err(err(e));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        err(e)
    })
}
