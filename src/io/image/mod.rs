//! Writing and reading images, with the format chosen by the file extension.
//!
//! Files are written to a temporary name beside the target and renamed into place, so a
//! failed or interrupted write never leaves a half-written image under the requested name, and
//! a viewer watching the file (a checkpointed render) always finds a whole image.
//!
//! OpenEXR output is one part holding several **layers**: the beauty image as the root
//! channels `R`, `G`, `B`, each render layer `NAME` as `NAME.R`, `NAME.G`, `NAME.B` (or `NAME.Y`
//! for a single channel), all 32-bit float — the naming compositors (Nuke, Blender), viewers
//! (tev) and scripts (OpenImageIO) read as layers. Custom header attributes ride along (a
//! part of a split render records there what `caustic merge` needs). PNG and PFM get the
//! beauty image only.

use crate::color::Rgb;
use crate::film::{Image, Layer, LayerPixels};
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

/// The value of a custom header attribute of an OpenEXR file.
#[derive(Clone, Debug, PartialEq)]
pub enum Attribute {
    /// Text (Latin-1; other characters are written as `?`).
    Text(String),
    /// A 32-bit signed integer.
    Int(i32),
    /// A 64-bit float.
    Float(f64),
}

/// Custom header attributes, by name (at most 31 bytes each, as OpenEXR 1.x readers expect).
pub type Attributes = Vec<(String, Attribute)>;

/// Writes `image` to `path` in the format its extension names. `exposure` (in stops) applies
/// to PNG only: the linear formats keep the rendered values.
pub fn write_image(image: &Image, path: &Path, exposure: f32) -> Result<(), ImageError> {
    write_layers(image, &[], &[], path, exposure)
}

/// Writes `image` with its render `layers` and header `attributes` to `path`: all of them to
/// OpenEXR, the beauty image alone to PNG (after `exposure`) and PFM.
pub fn write_layers(
    image: &Image,
    layers: &[Layer],
    attributes: &[(String, Attribute)],
    path: &Path,
    exposure: f32,
) -> Result<(), ImageError> {
    let format = ImageFormat::from_path(path)?;
    let bytes = match format {
        ImageFormat::Png => encode_png(image, exposure, path)?,
        ImageFormat::Exr => encode_exr(image, layers, attributes, path, ExrCompression::Rle)?,
        ImageFormat::Pfm => encode_pfm(image),
    };
    write_atomically(path, &bytes)
}

/// How the pixels of an OpenEXR file are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExrCompression {
    /// Run-length encoded 64×64 tiles: smaller where an image has flat regions (a black
    /// background); what renders write.
    Rle,
    /// Uncompressed scan lines: the fastest to write and read back, at 4 bytes a sample.
    None,
    /// Deflate (zlib) over blocks of 16 scan lines (OpenEXR's `ZIP_COMPRESSION`), lossless:
    /// what parts are written with. Of the lossless codings the exr crate writes, the smallest
    /// for a render's float samples (a 1920×1080 part of 8 passes: 18 bytes a pixel, against
    /// 34 run-length encoded, 30 PIZ and 40 uncompressed), and slower to write than to read.
    Zip,
    /// Wavelet and Huffman coding over 256×256 tiles (OpenEXR's `PIZ_COMPRESSION`), lossless.
    Piz,
}

/// [`write_layers`] for OpenEXR with a chosen compression (the extension must be `.exr`).
pub fn write_exr(
    image: &Image,
    layers: &[Layer],
    attributes: &[(String, Attribute)],
    path: &Path,
    compression: ExrCompression,
) -> Result<(), ImageError> {
    if ImageFormat::from_path(path)? != ImageFormat::Exr {
        return Err(ImageError::UnknownFormat(path.to_path_buf()));
    }
    let bytes = encode_exr(image, layers, attributes, path, compression)?;
    write_atomically(path, &bytes)
}

fn encode_exr(
    image: &Image,
    layers: &[Layer],
    attributes: &[(String, Attribute)],
    path: &Path,
    compression: ExrCompression,
) -> Result<Vec<u8>, ImageError> {
    use exr::prelude::*;
    let encode = |message: String| ImageError::Encode {
        path: path.to_path_buf(),
        message,
    };
    let size = (image.width as usize, image.height as usize);
    let pixels = size.0 * size.1;
    let rgb = |pixels: &[Rgb], c: usize| -> FlatSamples {
        FlatSamples::F32(pixels.iter().map(|p| p[c]).collect())
    };
    let mut channels: Vec<AnyChannel<FlatSamples>> = ["R", "G", "B"]
        .iter()
        .enumerate()
        .map(|(c, name)| AnyChannel::new(*name, rgb(&image.pixels, c)))
        .collect();
    for layer in layers {
        if !crate::film::Layer::valid_name(&layer.name)
            || layers.iter().filter(|l| l.name == layer.name).count() > 1
        {
            return Err(encode(format!(
                "bad or repeated layer name {:?}",
                layer.name
            )));
        }
        if layer.pixels.len() != pixels {
            return Err(encode(format!(
                "layer {} has {} pixels, the image {pixels}",
                layer.name,
                layer.pixels.len()
            )));
        }
        match &layer.pixels {
            LayerPixels::Rgb(p) => {
                for (c, suffix) in ["R", "G", "B"].iter().enumerate() {
                    let name = format!("{}.{suffix}", layer.name);
                    channels.push(AnyChannel::new(name.as_str(), rgb(p, c)));
                }
            }
            LayerPixels::Y(v) => {
                let name = format!("{}.Y", layer.name);
                channels.push(AnyChannel::new(name.as_str(), FlatSamples::F32(v.clone())));
            }
        }
    }
    let mut header = LayerAttributes::default();
    for (name, value) in attributes {
        if name.is_empty() || name.len() > 31 {
            return Err(encode(format!(
                "attribute name {name:?} is not 1 to 31 bytes"
            )));
        }
        let text = |s: &str| {
            Text::new_or_none(
                s.chars()
                    .map(|c| if (c as u32) < 256 { c } else { '?' })
                    .collect::<String>(),
            )
            .unwrap_or_default()
        };
        let value = match value {
            Attribute::Text(s) => AttributeValue::Text(text(s)),
            Attribute::Int(i) => AttributeValue::I32(*i),
            Attribute::Float(f) => AttributeValue::F64(*f),
        };
        header.other.insert(text(name), value);
    }
    let layer = exr::image::Layer::new(
        size,
        header,
        match compression {
            ExrCompression::Rle => Encoding::FAST_LOSSLESS,
            ExrCompression::None => Encoding::UNCOMPRESSED,
            ExrCompression::Zip => Encoding::SMALL_LOSSLESS,
            ExrCompression::Piz => Encoding::SMALL_FAST_LOSSLESS,
        },
        AnyChannels::sort(channels.into()),
    );
    let mut out = std::io::Cursor::new(Vec::new());
    exr::image::Image::from_layer(layer)
        .write()
        .to_buffered(&mut out)
        .map_err(|e| encode(e.to_string()))?;
    let mut bytes = out.into_inner();
    sort_header_attributes(&mut bytes).map_err(encode)?;
    Ok(bytes)
}

/// Puts the header attributes of a single-part OpenEXR file in name order, in place.
///
/// The exr crate writes custom attributes in the iteration order of a `HashMap`, which differs
/// from process to process; sorted, the same image is the same bytes on every run — a part of
/// a split render that is rendered again is the same file, as `cmp` and checksums see. An
/// OpenEXR header is an unordered set of attributes, and sorting keeps its length, so the
/// chunk offsets after it stay right.
fn sort_header_attributes(bytes: &mut [u8]) -> Result<(), String> {
    const MULTIPART: u32 = 0x1000;
    let bad = || "malformed OpenEXR header".to_string();
    let version = u32::from_le_bytes(bytes.get(4..8).ok_or_else(bad)?.try_into().unwrap());
    if version & MULTIPART != 0 {
        return Ok(()); // several headers: never written here
    }
    let nul = |from: usize| -> Result<usize, String> {
        let rest = bytes.get(from..).ok_or_else(bad)?;
        Ok(from + rest.iter().position(|&b| b == 0).ok_or_else(bad)?)
    };
    let start = 8;
    let mut attributes = Vec::new();
    let mut at = start;
    while *bytes.get(at).ok_or_else(bad)? != 0 {
        let name_end = nul(at)?;
        let type_end = nul(name_end + 1)?;
        let size = bytes.get(type_end + 1..type_end + 5).ok_or_else(bad)?;
        let size =
            usize::try_from(i32::from_le_bytes(size.try_into().unwrap())).map_err(|_| bad())?;
        let end = type_end + 5 + size;
        if end > bytes.len() {
            return Err(bad());
        }
        attributes.push((at, name_end, end));
        at = end;
    }
    attributes.sort_by(|a, b| bytes[a.0..a.1].cmp(&bytes[b.0..b.1]));
    let sorted: Vec<u8> = attributes
        .iter()
        .flat_map(|&(from, _, to)| bytes[from..to].iter().copied())
        .collect();
    bytes[start..at].copy_from_slice(&sorted);
    Ok(())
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

/// Largest width or height of an image read (EXR or PFM input to `caustic compare`, later
/// textures): the largest image caustic renders.
pub const MAX_INPUT_IMAGE_SIZE: u32 = crate::io::scene::toml::MAX_IMAGE_SIZE;
/// Most pixels in an image read: 2²⁵ (8192 × 4096), 512 MiB as linear RGB in memory (16
/// bytes a pixel) and 384 MiB more while an EXR is decoded.
pub const MAX_INPUT_IMAGE_PIXELS: u64 = 1 << 25;
/// Largest image file read, in bytes: 2 GiB (an uncompressed 2²⁵-pixel RGBA float EXR is
/// 512 MiB).
pub const MAX_INPUT_IMAGE_FILE_BYTES: u64 = 2 << 30;

/// Reads an image by its extension: `.exr` ([`read_exr`]) or `.pfm` ([`read_pfm`]).
pub fn read_image(path: &Path) -> Result<Image, ReadError> {
    match ImageFormat::from_path(path) {
        Ok(ImageFormat::Exr) => read_exr(path),
        Ok(ImageFormat::Pfm) => read_pfm(path),
        _ => Err(ReadError {
            path: path.to_path_buf(),
            message: "cannot read this format: images are read from .exr or .pfm files".into(),
        }),
    }
}

/// Reads the first RGB(A) layer of an OpenEXR file as a linear image (alpha dropped).
pub fn read_exr(path: &Path) -> Result<Image, ReadError> {
    decode_exr(&read_input(path)?, path)
}

/// Reads a portable float map (`PF` colour or `Pf` grey, either byte order) as a linear image.
pub fn read_pfm(path: &Path) -> Result<Image, ReadError> {
    decode_pfm(&read_input(path)?, path)
}

/// The bytes of an input image, refused unread above [`MAX_INPUT_IMAGE_FILE_BYTES`].
fn read_input(path: &Path) -> Result<Vec<u8>, ReadError> {
    crate::io::read_limited(path, MAX_INPUT_IMAGE_FILE_BYTES).map_err(|e| ReadError {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Checks an input image's size against the limits before its pixels are allocated.
fn check_size(width: u64, height: u64, path: &Path) -> Result<(), ReadError> {
    let limit = u64::from(MAX_INPUT_IMAGE_SIZE);
    let problem = if width == 0 || height == 0 {
        Some("an image must have at least one pixel".to_string())
    } else if width > limit || height > limit {
        Some(format!(
            "an image may be at most {limit} pixels wide and high"
        ))
    } else if width * height > MAX_INPUT_IMAGE_PIXELS {
        Some(format!(
            "an image may have at most {MAX_INPUT_IMAGE_PIXELS} pixels"
        ))
    } else {
        None
    };
    match problem {
        Some(p) => Err(ReadError {
            path: path.to_path_buf(),
            message: format!("the image is {width}x{height}: {p} (the limit of the format)"),
        }),
        None => Ok(()),
    }
}

/// Refuses an image with an infinite or NaN value, naming the first such pixel.
fn check_finite(image: Image, path: &Path) -> Result<Image, ReadError> {
    match image.pixels.iter().position(|p| !p.is_finite()) {
        Some(i) => Err(ReadError {
            path: path.to_path_buf(),
            message: format!(
                "pixel ({}, {}) is not finite ({:?}): input images must hold finite values",
                i % image.width as usize,
                i / image.width as usize,
                image.pixels[i].to_array()
            ),
        }),
        None => Ok(image),
    }
}

/// Reads an OpenEXR header from `bytes` and checks every layer's size against the limits,
/// before any pixel is allocated.
fn check_exr_sizes(bytes: &[u8], path: &Path) -> Result<(), ReadError> {
    let meta = exr::meta::MetaData::read_from_buffered(bytes, false).map_err(|e| ReadError {
        path: path.to_path_buf(),
        message: format!("not a valid OpenEXR file: {e}"),
    })?;
    for header in &meta.headers {
        let size = header.layer_size;
        check_size(size.width() as u64, size.height() as u64, path)?;
    }
    Ok(())
}

/// [`read_exr`] of the bytes of a file; `path` names it in errors. The header is read and its
/// every layer's size checked against the limits before any pixel is allocated.
pub fn decode_exr(bytes: &[u8], path: &Path) -> Result<Image, ReadError> {
    use exr::prelude::*;
    let error = |e: exr::error::Error| ReadError {
        path: path.to_path_buf(),
        message: format!("not a valid OpenEXR file: {e}"),
    };
    check_exr_sizes(bytes, path)?;
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .rgba_channels(
            // Zeroed floats, not a filled `Vec<Rgb>`: the allocator hands out untouched zero
            // pages, so a header that claims a large image over a few bytes of data fails
            // without first writing hundreds of megabytes.
            |resolution, _| {
                (
                    resolution.width(),
                    vec![0.0f32; 3 * resolution.width() * resolution.height()],
                )
            },
            |(width, values): &mut (usize, Vec<f32>),
             position,
             (r, g, b, _a): (f32, f32, f32, f32)| {
                let i = 3 * (position.y() * *width + position.x());
                values[i..i + 3].copy_from_slice(&[r, g, b]);
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_buffered(std::io::Cursor::new(bytes))
        .map_err(error)?;
    let size = image.layer_data.size;
    let (_, values) = image.layer_data.channel_data.pixels;
    let pixels = values
        .chunks_exact(3)
        .map(|c| crate::color::Rgb::new(c[0], c[1], c[2]))
        .collect();
    check_finite(
        crate::film::Image {
            width: size.width() as u32,
            height: size.height() as u32,
            pixels,
        },
        path,
    )
}

/// [`read_pfm`] of the bytes of a file; `path` names it in errors (with the header line at
/// fault).
pub fn decode_pfm(bytes: &[u8], path: &Path) -> Result<Image, ReadError> {
    let error = |line: usize, message: String| ReadError {
        path: path.to_path_buf(),
        message: format!("line {line}: not a valid PFM file: {message}"),
    };
    // The header: three whitespace-separated tokens after the magic, each ended by one
    // whitespace byte (usually a newline); the data follow the last one's.
    let mut at = 0;
    let mut line = 1;
    let mut token = |what: &str| -> Result<(&str, usize), ReadError> {
        while at < bytes.len() && bytes[at].is_ascii_whitespace() {
            line += usize::from(bytes[at] == b'\n');
            at += 1;
        }
        let start = at;
        while at < bytes.len() && !bytes[at].is_ascii_whitespace() && at - start < 32 {
            at += 1;
        }
        let word = std::str::from_utf8(&bytes[start..at]).unwrap_or("");
        if word.is_empty() || at >= bytes.len() || !bytes[at].is_ascii_whitespace() {
            return Err(error(line, format!("expected {what}")));
        }
        let here = line;
        line += usize::from(bytes[at] == b'\n');
        at += 1;
        Ok((word, here))
    };
    let (magic, l) = token("`PF` or `Pf`")?;
    let channels = match magic {
        "PF" => 3,
        "Pf" => 1,
        _ => return Err(error(l, format!("expected `PF` or `Pf`, found {magic:?}"))),
    };
    let dimension = |(word, l): (&str, usize)| {
        word.parse::<u64>()
            .map_err(|_| error(l, format!("expected a width and height, found {word:?}")))
    };
    let width = dimension(token("the width")?)?;
    let height = dimension(token("the height")?)?;
    let (scale_word, l) = token("the scale")?;
    let scale: f32 = scale_word
        .parse()
        .ok()
        .filter(|s: &f32| s.is_finite() && *s != 0.0)
        .ok_or_else(|| {
            error(
                l,
                format!(
                    "expected a non-zero scale (negative: little-endian), found {scale_word:?}"
                ),
            )
        })?;
    check_size(width, height, path)?;
    let data = &bytes[at..];
    let expected = width * height * channels * 4;
    if data.len() as u64 != expected {
        return Err(ReadError {
            path: path.to_path_buf(),
            message: format!(
                "not a valid PFM file: a {width}x{height} {} map holds {expected} bytes of \
                 data, found {}",
                if channels == 3 { "colour" } else { "grey" },
                data.len()
            ),
        });
    }
    let value = |c: &[u8]| {
        let b = [c[0], c[1], c[2], c[3]];
        if scale < 0.0 {
            f32::from_le_bytes(b)
        } else {
            f32::from_be_bytes(b)
        }
    };
    let (width, height) = (width as u32, height as u32);
    let mut image = Image::new(width, height);
    let row_bytes = width as usize * channels as usize * 4;
    // Bottom row first.
    for (row, chunk) in data.chunks_exact(row_bytes).enumerate() {
        let y = height - 1 - row as u32;
        for (x, px) in chunk.chunks_exact(channels as usize * 4).enumerate() {
            let p = if channels == 3 {
                crate::color::Rgb::new(value(&px[0..4]), value(&px[4..8]), value(&px[8..12]))
            } else {
                crate::color::Rgb::splat(value(px))
            };
            image.pixels[(y * width) as usize + x] = p;
        }
    }
    check_finite(image, path)
}

/// An OpenEXR file's beauty image, render layers and custom attributes.
#[derive(Clone, Debug, PartialEq)]
pub struct LayeredImage {
    /// The root `R`, `G`, `B` channels.
    pub image: Image,
    /// Every `NAME.R/.G/.B` or `NAME.Y` layer, sorted by name.
    pub layers: Vec<Layer>,
    /// Custom header attributes (those OpenEXR does not define), sorted by name.
    pub attributes: Attributes,
}

/// What an OpenEXR file's header says, without its pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct ExrHeader {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Every channel's name, sorted.
    pub channels: Vec<String>,
    /// Custom header attributes, sorted by name.
    pub attributes: Attributes,
}

fn read_error(path: &Path, message: impl std::fmt::Display) -> ReadError {
    ReadError {
        path: path.to_path_buf(),
        message: message.to_string(),
    }
}

fn custom_attributes(
    other: &std::collections::HashMap<
        exr::meta::attribute::Text,
        exr::meta::attribute::AttributeValue,
    >,
) -> Attributes {
    use exr::meta::attribute::AttributeValue;
    let mut out: Attributes = other
        .iter()
        .filter_map(|(name, value)| {
            let value = match value {
                AttributeValue::Text(t) => Attribute::Text(t.to_string()),
                AttributeValue::I32(i) => Attribute::Int(*i),
                AttributeValue::F64(f) => Attribute::Float(*f),
                AttributeValue::F32(f) => Attribute::Float(f64::from(*f)),
                _ => return None,
            };
            Some((name.to_string(), value))
        })
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

/// Reads the header of an OpenEXR file only (fast: no pixels are decoded).
pub fn read_exr_header(path: &Path) -> Result<ExrHeader, ReadError> {
    let meta = exr::meta::MetaData::read_from_file(path, false).map_err(|e| read_error(path, e))?;
    let header = meta
        .headers
        .first()
        .ok_or_else(|| read_error(path, "no image in the file"))?;
    let mut channels: Vec<String> = header
        .channels
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    channels.sort();
    Ok(ExrHeader {
        width: header.layer_size.0 as u32,
        height: header.layer_size.1 as u32,
        channels,
        attributes: custom_attributes(&header.own_attributes.other),
    })
}

/// Reads an OpenEXR file of the layout [`write_layers`] writes: root `R`, `G`, `B` and layers
/// `NAME.R/.G/.B` or `NAME.Y` (samples of any type, as 32-bit floats). Other channels are
/// ignored; a file without root `R`, `G`, `B` is refused.
pub fn read_exr_layers(path: &Path) -> Result<LayeredImage, ReadError> {
    let bytes = read_input(path)?;
    check_exr_sizes(&bytes, path)?;
    let image = crate::io::exr_layer::read_first_layer(std::io::Cursor::new(&bytes[..]))
        .map_err(|e| read_error(path, e))?;
    let layer = image.layer_data;
    let (width, height) = (layer.size.0, layer.size.1);
    let mut by_name: std::collections::BTreeMap<String, Vec<f32>> = layer
        .channel_data
        .list
        .into_iter()
        .map(|c| (c.name.to_string(), c.sample_data.values_as_f32().collect()))
        .collect();
    fn take_rgb(
        by_name: &mut std::collections::BTreeMap<String, Vec<f32>>,
        prefix: &str,
    ) -> Option<Vec<Rgb>> {
        let name = |c: &str| format!("{prefix}{c}");
        if !["R", "G", "B"]
            .iter()
            .all(|c| by_name.contains_key(&name(c)))
        {
            return None;
        }
        let r = by_name.remove(&name("R"))?;
        let g = by_name.remove(&name("G"))?;
        let b = by_name.remove(&name("B"))?;
        Some(
            r.into_iter()
                .zip(g)
                .zip(b)
                .map(|((r, g), b)| Rgb::new(r, g, b))
                .collect(),
        )
    }
    let pixels =
        take_rgb(&mut by_name, "").ok_or_else(|| read_error(path, "no R, G, B channels"))?;
    let names: std::collections::BTreeSet<String> = by_name
        .keys()
        .filter_map(|k| k.rsplit_once('.').map(|(layer, _)| layer.to_string()))
        .collect();
    let mut layers = Vec::new();
    for name in names {
        if let Some(rgb) = take_rgb(&mut by_name, &format!("{name}.")) {
            layers.push(crate::film::Layer {
                name,
                pixels: LayerPixels::Rgb(rgb),
            });
        } else if let Some(y) = by_name.remove(&format!("{name}.Y")) {
            layers.push(crate::film::Layer {
                name,
                pixels: LayerPixels::Y(y),
            });
        }
    }
    Ok(LayeredImage {
        image: crate::film::Image {
            width: width as u32,
            height: height as u32,
            pixels,
        },
        layers,
        attributes: custom_attributes(&layer.attributes.other),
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

/// The temporary sibling a write to `path` goes through before it is renamed into place
/// (`.NAME.PID.tmp` beside it): what an interrupted process removes.
pub fn temporary_path(path: &Path) -> Option<PathBuf> {
    let file_name = path.file_name()?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(file_name);
    tmp_name.push(format!(".{}.tmp", std::process::id()));
    Some(path.with_file_name(tmp_name))
}

/// Writes to a temporary sibling file, then renames it over `path`.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), ImageError> {
    let err = |source| ImageError::Write {
        path: path.to_path_buf(),
        source,
    };
    let tmp = temporary_path(path).ok_or_else(|| {
        err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a file name",
        ))
    })?;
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
    fn layers_and_attributes_round_trip_under_their_channel_names() {
        let dir = std::env::temp_dir().join(format!("caustic-exr-layers-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("layers.exr");
        let image = sample_image();
        let albedo: Vec<Rgb> = image.pixels.iter().map(|p| *p * 0.5 + Rgb::X).collect();
        let depth: Vec<f32> = (0..15).map(|i| i as f32 * 1.5).collect();
        let layers = vec![
            Layer {
                name: "albedo".into(),
                pixels: LayerPixels::Rgb(albedo),
            },
            Layer {
                name: "depth".into(),
                pixels: LayerPixels::Y(depth),
            },
        ];
        let attributes = vec![
            ("caustic.count".to_string(), Attribute::Int(-7)),
            ("caustic.name".to_string(), Attribute::Text("scène".into())),
            ("caustic.x".to_string(), Attribute::Float(0.1)),
        ];
        write_layers(&image, &layers, &attributes, &path, 0.0).unwrap();
        let header = read_exr_header(&path).unwrap();
        assert_eq!((header.width, header.height), (5, 3));
        assert_eq!(
            header.channels,
            ["B", "G", "R", "albedo.B", "albedo.G", "albedo.R", "depth.Y"]
        );
        assert_eq!(header.attributes, attributes);
        let back = read_exr_layers(&path).unwrap();
        assert_eq!(back.image, image);
        assert_eq!(back.layers, layers);
        assert_eq!(back.attributes, attributes);
        // The beauty reader used by `compare` sees the root channels.
        assert_eq!(read_exr(&path).unwrap(), image);
        // PNG gets the beauty only; bad layer names are refused.
        let png = dir.join("beauty.png");
        write_layers(&image, &layers, &attributes, &png, 0.0).unwrap();
        assert!(png.exists());
        let bad = vec![Layer {
            name: "a.b".into(),
            pixels: LayerPixels::Y(vec![0.0; 15]),
        }];
        assert!(write_layers(&image, &bad, &[], &dir.join("bad.exr"), 0.0).is_err());
        assert!(!dir.join("bad.exr").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The same image is the same bytes, whatever order the exr crate's `HashMap` gives the
    /// custom attributes (each encode has a map of its own, with its own random order).
    #[test]
    fn exr_bytes_do_not_depend_on_the_attribute_map_order() {
        let image = sample_image();
        let attributes: Vec<(String, Attribute)> = (0..12)
            .map(|i| (format!("caustic.a{i}"), Attribute::Int(i)))
            .collect();
        for compression in [
            ExrCompression::None,
            ExrCompression::Rle,
            ExrCompression::Zip,
            ExrCompression::Piz,
        ] {
            let encode =
                || encode_exr(&image, &[], &attributes, Path::new("x.exr"), compression).unwrap();
            let first = encode();
            for _ in 0..8 {
                assert_eq!(encode(), first, "{compression:?}");
            }
            let dir =
                std::env::temp_dir().join(format!("caustic-exr-order-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let path = dir.join("sorted.exr");
            std::fs::write(&path, &first).unwrap();
            assert_eq!(read_exr(&path).unwrap(), image);
            assert_eq!(read_exr_header(&path).unwrap().attributes.len(), 12);
            std::fs::remove_dir_all(&dir).unwrap();
        }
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
