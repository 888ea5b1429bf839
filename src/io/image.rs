//! Writing images, with the format chosen by the file extension.
//!
//! Files are written to a temporary name beside the target and renamed into place, so a
//! failed or interrupted write never leaves a half-written image under the requested name.

use crate::film::Image;
use std::path::{Path, PathBuf};

/// Output formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// 8-bit sRGB PNG (tonemapped by exposure and clamping): for viewing.
    Png,
    /// OpenEXR, 32-bit float linear RGB: for comparison and compositing.
    Exr,
    /// Portable float map, 32-bit float linear RGB (little-endian, bottom row first).
    Pfm,
}

/// Why an image could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// The extension names no supported format.
    #[error("{}: unsupported image format (use .png, .exr or .pfm)", .0.display())]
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
            Some("exr") => Ok(Self::Exr),
            Some("pfm") => Ok(Self::Pfm),
            _ => Err(ImageError::UnknownFormat(path.to_path_buf())),
        }
    }
}

/// Writes `image` to `path` in the format its extension names. `exposure` (in stops) applies
/// to PNG only: the linear formats keep the rendered values.
pub fn write_image(image: &Image, path: &Path, exposure: f32) -> Result<(), ImageError> {
    let format = ImageFormat::from_path(path)?;
    let bytes = match format {
        ImageFormat::Png => encode_png(image, exposure, path)?,
        ImageFormat::Exr => encode_exr(image, path)?,
        ImageFormat::Pfm => encode_pfm(image),
    };
    write_atomically(path, &bytes)
}

fn encode_exr(image: &Image, path: &Path) -> Result<Vec<u8>, ImageError> {
    use exr::prelude::*;
    let width = image.width as usize;
    let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
        let p = image.pixels[y * width + x];
        (p.x, p.y, p.z)
    });
    let mut out = std::io::Cursor::new(Vec::new());
    Image::from_channels((width, image.height as usize), channels)
        .write()
        .to_buffered(&mut out)
        .map_err(|e| ImageError::Encode {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
    Ok(out.into_inner())
}

fn encode_pfm(image: &Image) -> Vec<u8> {
    let mut out = format!("PF\n{} {}\n-1.0\n", image.width, image.height).into_bytes();
    for y in (0..image.height).rev() {
        for x in 0..image.width {
            for v in image.get(x, y).to_array() {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    out
}

/// Why an image could not be read.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct ReadError {
    /// The file.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

/// Reads the first RGB(A) layer of an OpenEXR file as a linear image (alpha dropped).
pub fn read_exr(path: &Path) -> Result<Image, ReadError> {
    use exr::prelude::*;
    let image = read_first_rgba_layer_from_file(
        path,
        |resolution, _| {
            (
                resolution.width(),
                vec![crate::color::Rgb::ZERO; resolution.width() * resolution.height()],
            )
        },
        |(width, pixels): &mut (usize, Vec<crate::color::Rgb>),
         position,
         (r, g, b, _a): (f32, f32, f32, f32)| {
            pixels[position.y() * *width + position.x()] = crate::color::Rgb::new(r, g, b);
        },
    )
    .map_err(|e| ReadError {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let size = image.layer_data.size;
    let (_, pixels) = image.layer_data.channel_data.pixels;
    Ok(crate::film::Image {
        width: size.width() as u32,
        height: size.height() as u32,
        pixels,
    })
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::Rgb;

    fn sample_image() -> Image {
        let mut image = Image::new(5, 3);
        for (i, p) in image.pixels.iter_mut().enumerate() {
            *p = Rgb::new(i as f32 * 0.25, 1e-3 * i as f32, 100.0 - i as f32);
        }
        image
    }

    #[test]
    fn exr_round_trips_linear_values_exactly() {
        let dir = std::env::temp_dir().join(format!("caustic-exr-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("round.exr");
        let image = sample_image();
        write_image(&image, &path, 3.0).unwrap();
        let back = read_exr(&path).unwrap();
        assert_eq!(back, image);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn pfm_is_bottom_row_first_little_endian() {
        let image = sample_image();
        let bytes = encode_pfm(&image);
        let header = b"PF\n5 3\n-1.0\n";
        assert_eq!(&bytes[..header.len()], header);
        let body = &bytes[header.len()..];
        assert_eq!(body.len(), 5 * 3 * 3 * 4);
        // The first pixel stored is the bottom-left one: (0, 2).
        let first = f32::from_le_bytes(body[0..4].try_into().unwrap());
        assert_eq!(first, image.get(0, 2).x);
    }

    #[test]
    fn unknown_extensions_are_refused() {
        assert!(ImageFormat::from_path(Path::new("a.bmp")).is_err());
        assert_eq!(
            ImageFormat::from_path(Path::new("a.EXR")).unwrap(),
            ImageFormat::Exr
        );
    }
}
