//! Image files decoded to linear texels: the readers behind [`Bitmap::from_file`].
//!
//! PNG, JPEG and BMP (8 or 16 bits a channel) are sRGB-encoded and decoded to linear values
//! unless `raw` is set, as Mitsuba 3's `bitmap` plugin does; OpenEXR and Radiance HDR are
//! linear already. Greyscale images keep one channel, colour images three; alpha is dropped.
//!
//! [`Bitmap::from_file`]: super::Bitmap::from_file

use super::texels::Values;
use super::texels::{Channels, MAX_TEXELS, TextureError};
use crate::io::exr_layer::read_first_layer;
use std::path::Path;
use std::sync::LazyLock;

/// An image decoded: width, height, channels and the texels, row-major from the top row.
pub(super) type Decoded = (usize, usize, Channels, Values);

/// The sRGB transfer curve decoded: an encoded value in [0, 1] to linear (IEC 61966-2-1).
pub fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

/// The linear value of each 8-bit code: `srgb_to_linear(v / 255)`, or `v / 255` when `raw`.
/// 8-bit texels are kept as their codes and read through this table, the very floats decoding
/// them one by one would give.
pub(super) fn byte_table(raw: bool) -> &'static [f32; 256] {
    static SRGB: LazyLock<[f32; 256]> =
        LazyLock::new(|| std::array::from_fn(|v| srgb_to_linear(v as f32 / 255.0)));
    static RAW: LazyLock<[f32; 256]> = LazyLock::new(|| std::array::from_fn(|v| v as f32 / 255.0));
    if raw { &RAW } else { &SRGB }
}

/// Reads an image file: PNG, JPEG, BMP, OpenEXR or Radiance HDR; the format is told by the
/// file's first bytes, and its extension where they do not tell. A texel that is not a finite
/// number is an error (it would poison every estimate the texture enters).
pub(super) fn decode_file(path: &Path, raw: bool) -> Result<Decoded, TextureError> {
    let is_exr = std::fs::File::open(path)
        .and_then(|mut f| {
            let mut magic = [0u8; 4];
            use std::io::Read;
            Ok(f.read(&mut magic)? == 4 && magic == [0x76, 0x2f, 0x31, 0x01])
        })
        .map_err(|source| TextureError::Io {
            path: path.to_path_buf(),
            source,
        })?;
    let (width, height, channels, texels) = if is_exr {
        read_exr(path)?
    } else {
        read_image(path, raw)?
    };
    let non_finite = match &texels {
        Values::Linear(values) => values.iter().position(|v| !v.is_finite()),
        Values::Bytes(..) => None,
    };
    if let Some(i) = non_finite {
        let texel = i / channels.count();
        return Err(TextureError::NonFinite {
            path: path.to_path_buf(),
            x: texel % width,
            y: texel / width,
        });
    }
    Ok((width, height, channels, texels))
}

/// Decodes a PNG, JPEG, BMP or Radiance HDR file through the `image` crate (BMP: Mitsuba reads
/// it, and its test scenes light shapes with one).
fn read_image(path: &Path, raw: bool) -> Result<Decoded, TextureError> {
    use image::DynamicImage as D;
    let decode = |e: image::ImageError| match e {
        image::ImageError::IoError(source) => TextureError::Io {
            path: path.to_path_buf(),
            source,
        },
        image::ImageError::Unsupported(_) => TextureError::Decode {
            path: path.to_path_buf(),
            message: format!(
                "not an image format caustic reads (PNG, JPEG, BMP, OpenEXR, Radiance HDR): {e}"
            ),
        },
        e => TextureError::Decode {
            path: path.to_path_buf(),
            message: format!("not a valid image: {e}"),
        },
    };
    let bytes = std::fs::read(path).map_err(|source| TextureError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    // Radiance HDR files begin `#?RADIANCE`, but some writers (Mitsuba's among them) put
    // `#?RGBE`, which the decoder refuses: read those as the first.
    let bytes = match bytes.strip_prefix(b"#?") {
        Some(rest) if !rest.starts_with(b"RADIANCE") => {
            let line_end = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
            [b"#?RADIANCE".as_slice(), &rest[line_end..]].concat()
        }
        _ => bytes,
    };
    let open = || {
        image::ImageReader::new(std::io::Cursor::new(bytes.as_slice()))
            .with_guessed_format()
            .map_err(|source| TextureError::Io {
                path: path.to_path_buf(),
                source,
            })
    };
    let (width, height) = open()?.into_dimensions().map_err(decode)?;
    if u64::from(width) * u64::from(height) > MAX_TEXELS {
        return Err(TextureError::TooLarge {
            path: path.to_path_buf(),
            width: width.into(),
            height: height.into(),
        });
    }
    let mut reader = open()?;
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(MAX_TEXELS * 16);
    reader.limits(limits);
    let image = reader.decode().map_err(decode)?;
    let (w, h) = (image.width() as usize, image.height() as usize);
    // 8 and 16 bits: sRGB-encoded unless raw (8 bits kept as codes, read through
    // `byte_table`). Floats: linear.
    let to_linear = |v: f32| if raw { v } else { srgb_to_linear(v) };
    let sixteen = |v: u16| to_linear(f32::from(v) / 65535.0);
    let codes = |codes: Vec<u8>| Values::Bytes(codes, byte_table(raw));
    let linear = Values::Linear;
    let (channels, texels): (Channels, Values) = match image {
        D::ImageLuma8(b) => (Channels::Grey, codes(b.into_raw())),
        D::ImageLumaA8(b) => (Channels::Grey, codes(b.pixels().map(|p| p.0[0]).collect())),
        D::ImageRgb8(b) => (Channels::Rgb, codes(b.into_raw())),
        D::ImageRgba8(b) => (
            Channels::Rgb,
            codes(b.pixels().flat_map(|p| [p.0[0], p.0[1], p.0[2]]).collect()),
        ),
        D::ImageLuma16(b) => (
            Channels::Grey,
            linear(b.pixels().map(|p| sixteen(p.0[0])).collect()),
        ),
        D::ImageLumaA16(b) => (
            Channels::Grey,
            linear(b.pixels().map(|p| sixteen(p.0[0])).collect()),
        ),
        D::ImageRgb16(b) => (
            Channels::Rgb,
            linear(b.pixels().flat_map(|p| p.0.map(sixteen)).collect()),
        ),
        D::ImageRgba16(b) => (
            Channels::Rgb,
            linear(
                b.pixels()
                    .flat_map(|p| [p.0[0], p.0[1], p.0[2]].map(sixteen))
                    .collect(),
            ),
        ),
        D::ImageRgb32F(b) => (Channels::Rgb, linear(b.into_raw())),
        D::ImageRgba32F(b) => (
            Channels::Rgb,
            linear(b.pixels().flat_map(|p| [p.0[0], p.0[1], p.0[2]]).collect()),
        ),
        other => (Channels::Rgb, linear(other.into_rgb32f().into_raw())),
    };
    Ok((w, h, channels, texels))
}

/// Reads the first layer of an OpenEXR file: its `R`, `G`, `B` channels, or a `Y` channel
/// alone (greyscale); `A` and other channels are ignored. Values are linear.
fn read_exr(path: &Path) -> Result<Decoded, TextureError> {
    let fail = |message: String| TextureError::Decode {
        path: path.to_path_buf(),
        message,
    };
    let meta = exr::meta::MetaData::read_from_file(path, false)
        .map_err(|e| fail(format!("not a valid OpenEXR file: {e}")))?;
    let header = meta
        .headers
        .first()
        .ok_or_else(|| fail("the OpenEXR file has no layer".into()))?;
    let size = header.layer_size;
    if size.area() as u64 > MAX_TEXELS {
        return Err(TextureError::TooLarge {
            path: path.to_path_buf(),
            width: size.width() as u64,
            height: size.height() as u64,
        });
    }
    // As exr's `from_file` reads: the file buffered.
    let image = std::fs::File::open(path)
        .map_err(exr::error::Error::from)
        .and_then(|file| read_first_layer(std::io::BufReader::new(file)))
        .map_err(|e| fail(format!("not a valid OpenEXR file: {e}")))?;
    let layer = image.layer_data;
    let (w, h) = (layer.size.width(), layer.size.height());
    let channel = |name: &str| {
        layer
            .channel_data
            .list
            .iter()
            .find(|c| c.name.eq(name))
            .map(|c| c.sample_data.values_as_f32().collect::<Vec<f32>>())
    };
    match (channel("R"), channel("G"), channel("B"), channel("Y")) {
        (Some(r), Some(g), Some(b), _) => {
            let texels = (0..w * h).flat_map(|i| [r[i], g[i], b[i]]).collect();
            Ok((w, h, Channels::Rgb, Values::Linear(texels)))
        }
        (_, _, _, Some(y)) => Ok((w, h, Channels::Grey, Values::Linear(y))),
        _ => {
            let names: Vec<String> = layer
                .channel_data
                .list
                .iter()
                .map(|c| c.name.to_string())
                .collect();
            Err(fail(format!(
                "the first layer has channels {}; a texture needs R, G and B, or Y",
                names.join(", ")
            )))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_decoding_follows_the_formula() {
        crate::color::assert_keeps_black_and_white(srgb_to_linear);
        // The linear segment and the power segment meet at 0.04045.
        assert!((srgb_to_linear(0.04045) - 0.04045 / 12.92).abs() < 1e-7);
        let v: f32 = 128.0 / 255.0;
        assert!((srgb_to_linear(v) - ((v + 0.055) / 1.055).powf(2.4)).abs() < 1e-7);
        // Round trip with the encoder the PNG writer uses.
        for i in 0..=255 {
            let v = i as f32 / 255.0;
            assert!((crate::color::linear_to_srgb(srgb_to_linear(v)) - v).abs() < 1e-5);
        }
    }
}
