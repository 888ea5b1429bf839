//! Mitsuba's `bitmap` texture: an image file looked up by texture coordinates.
//!
//! Loading follows Mitsuba 3's `bitmap` plugin: PNG and JPEG (8 or 16 bits a channel) are
//! sRGB-encoded and decoded to linear values unless `raw` is set; OpenEXR and Radiance HDR are
//! linear already. Greyscale images keep one channel (and give grey colours), colour images
//! keep three; an alpha channel is dropped. An image narrower or lower than 2 texels has its
//! single row or column repeated to 2, as Mitsuba's upsampling of such images gives.
//!
//! Lookups are Mitsuba's (Dr.Jit's `Texture`): `uv` is mapped by `to_uv`, scaled by the
//! resolution; row 0 is the top of the image (`v = 0`), column 0 its left (`u = 0`). Nearest
//! lookups take the texel containing the point, bilinear ones weigh the four texels whose
//! centres surround it, and texel indices outside the image wrap by `wrap_mode`.

use super::{UvTransform, luminance};
use crate::color::Rgb;
use crate::geometry::Vec2;
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

/// Most texels an image may have (2^27, e.g. 16384 × 8192): the texels are kept as 32-bit
/// floats, 1.5 GiB at three channels.
pub const MAX_TEXELS: u64 = 1 << 27;

/// How texels are interpolated (Mitsuba's `filter_type`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FilterType {
    /// Bilinear interpolation between the four nearest texel centres (`bilinear`, default).
    #[default]
    Bilinear,
    /// The texel the point falls in (`nearest`).
    Nearest,
}

/// What lookups outside `[0, 1]²` see (Mitsuba's `wrap_mode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum WrapMode {
    /// The image tiles the plane (`repeat`, default).
    #[default]
    Repeat,
    /// The image tiles the plane, every other copy mirrored (`mirror`).
    Mirror,
    /// The edge texels extend outwards (`clamp`).
    Clamp,
}

/// A name that is not one of an option's values, with the values that are.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("\"{found}\" is not a valid value: must be one of {expected}")]
pub struct UnknownName {
    /// What was given.
    pub found: String,
    /// The valid values, quoted and listed.
    pub expected: &'static str,
}

impl FromStr for FilterType {
    type Err = UnknownName;

    /// Mitsuba's names: `bilinear`, `nearest`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "bilinear" => Ok(Self::Bilinear),
            "nearest" => Ok(Self::Nearest),
            _ => Err(UnknownName {
                found: s.to_string(),
                expected: "\"bilinear\" or \"nearest\"",
            }),
        }
    }
}

impl FromStr for WrapMode {
    type Err = UnknownName;

    /// Mitsuba's names: `repeat`, `mirror`, `clamp`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "repeat" => Ok(Self::Repeat),
            "mirror" => Ok(Self::Mirror),
            "clamp" => Ok(Self::Clamp),
            _ => Err(UnknownName {
                found: s.to_string(),
                expected: "\"repeat\", \"mirror\" or \"clamp\"",
            }),
        }
    }
}

/// The parameters of a bitmap texture besides its file (Mitsuba's names and defaults).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BitmapOptions {
    /// `filter_type`.
    pub filter_type: FilterType,
    /// `wrap_mode`.
    pub wrap_mode: WrapMode,
    /// `to_uv`.
    pub to_uv: UvTransform,
    /// `raw`: keep 8- and 16-bit values as stored (no sRGB decoding), for normal maps and
    /// other data that are not colours.
    pub raw: bool,
}

/// Why a texture could not be made. Every variant names the file, so a scene reader only adds
/// the element and line that asked for it.
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    /// The file could not be opened or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not an image caustic can read, or is damaged.
    #[error("{}: {message}", path.display())]
    Decode {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The image is larger than [`MAX_TEXELS`].
    #[error("{}: {width} × {height} texels is more than the {MAX_TEXELS} a texture may have", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Width in texels.
        width: u64,
        /// Height in texels.
        height: u64,
    },
    /// A texel holds an infinite or NaN value (floating-point formats only).
    #[error("{}: texel ({x}, {y}) (column, row from the top) is not a finite number", path.display())]
    NonFinite {
        /// The file.
        path: PathBuf,
        /// Column.
        x: usize,
        /// Row, from the top.
        y: usize,
    },
    /// Texels given in memory do not fit the stated size.
    #[error("{found} values for {width} × {height} texels of {channels} channel(s)")]
    TexelCount {
        /// How many values were given.
        found: usize,
        /// Width.
        width: usize,
        /// Height.
        height: usize,
        /// Channels a texel.
        channels: usize,
    },
}

/// Channels a texel holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channels {
    /// Greyscale: one value.
    Grey,
    /// Linear RGB.
    Rgb,
}

impl Channels {
    /// Values a texel.
    pub fn count(self) -> usize {
        match self {
            Channels::Grey => 1,
            Channels::Rgb => 3,
        }
    }
}

/// Bytes of texels held by every bitmap alive in the process (each buffer once, however many
/// clones share it): what the memory estimate counts for textures ([`live_texel_bytes`]).
static LIVE_TEXEL_BYTES: AtomicU64 = AtomicU64::new(0);

/// Bytes of texels the process holds in bitmaps now: the textures and environment maps of
/// every scene loaded and not yet dropped.
pub fn live_texel_bytes() -> u64 {
    LIVE_TEXEL_BYTES.load(Ordering::Relaxed)
}

/// A bitmap's texel buffer, counted in [`LIVE_TEXEL_BYTES`] while it lives.
struct Texels(Box<[f32]>);

impl Texels {
    fn new(texels: Vec<f32>) -> Arc<Self> {
        LIVE_TEXEL_BYTES.fetch_add((texels.len() * size_of::<f32>()) as u64, Ordering::Relaxed);
        Arc::new(Self(texels.into_boxed_slice()))
    }
}

impl Drop for Texels {
    fn drop(&mut self) {
        LIVE_TEXEL_BYTES.fetch_sub((self.0.len() * size_of::<f32>()) as u64, Ordering::Relaxed);
    }
}

impl std::ops::Deref for Texels {
    type Target = [f32];
    fn deref(&self) -> &[f32] {
        &self.0
    }
}

/// An image texture: linear texels and how to look them up.
#[derive(Clone)]
pub struct Bitmap {
    width: usize,
    height: usize,
    channels: Channels,
    /// Row-major from the top row, `channels.count()` values a texel; shared between clones.
    texels: Arc<Texels>,
    options: BitmapOptions,
    /// The file the texels came from, for messages (`None` for texels given in memory).
    path: Option<PathBuf>,
}

impl PartialEq for Bitmap {
    fn eq(&self, other: &Self) -> bool {
        self.width == other.width
            && self.height == other.height
            && self.channels == other.channels
            && self.options == other.options
            && (Arc::ptr_eq(&self.texels, &other.texels) || self.texels[..] == other.texels[..])
    }
}

impl fmt::Debug for Bitmap {
    /// A summary: an image has millions of texels.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Bitmap")
            .field("path", &self.path)
            .field("width", &self.width)
            .field("height", &self.height)
            .field("channels", &self.channels)
            .field("options", &self.options)
            .finish()
    }
}

/// The sRGB transfer curve decoded: an encoded value in [0, 1] to linear (IEC 61966-2-1).
pub fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

impl Bitmap {
    /// Reads an image file: PNG, JPEG, OpenEXR (`.exr`) or Radiance HDR (`.hdr`, RGBE); the
    /// format is told by the file's first bytes, and its extension where they do not tell.
    pub fn from_file(path: &Path, options: &BitmapOptions) -> Result<Self, TextureError> {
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
            read_image(path, options.raw)?
        };
        let mut bitmap = Self::from_texels(width, height, channels, texels, options)
            .expect("the readers return one value per texel and channel");
        bitmap.path = Some(path.to_path_buf());
        if let Some(i) = bitmap.texels.iter().position(|v| !v.is_finite()) {
            let texel = i / channels.count();
            return Err(TextureError::NonFinite {
                path: path.to_path_buf(),
                x: texel % width,
                y: texel / width,
            });
        }
        Ok(bitmap.at_least_two_texels())
    }

    /// A bitmap of linear texels given in memory, row-major from the top row.
    pub fn from_texels(
        width: usize,
        height: usize,
        channels: Channels,
        texels: Vec<f32>,
        options: &BitmapOptions,
    ) -> Result<Self, TextureError> {
        if width == 0 || height == 0 || texels.len() != width * height * channels.count() {
            return Err(TextureError::TexelCount {
                found: texels.len(),
                width,
                height,
                channels: channels.count(),
            });
        }
        Ok(Self {
            width,
            height,
            channels,
            texels: Texels::new(texels),
            options: *options,
            path: None,
        }
        .at_least_two_texels())
    }

    /// Mitsuba upsamples an image under 2 texels wide or high to 2 (with a tent filter, which
    /// for a single row or column repeats it); so does this.
    fn at_least_two_texels(self) -> Self {
        if self.width >= 2 && self.height >= 2 {
            return self;
        }
        let (w, h) = (self.width.max(2), self.height.max(2));
        let c = self.channels.count();
        let mut texels = Vec::with_capacity(w * h * c);
        for y in 0..h {
            for x in 0..w {
                let i = (y.min(self.height - 1) * self.width + x.min(self.width - 1)) * c;
                texels.extend_from_slice(&self.texels[i..i + c]);
            }
        }
        Self {
            width: w,
            height: h,
            texels: Texels::new(texels),
            ..self
        }
    }

    /// Width in texels.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in texels.
    pub fn height(&self) -> usize {
        self.height
    }

    /// One or three channels.
    pub fn channels(&self) -> Channels {
        self.channels
    }

    /// The lookup parameters.
    pub fn options(&self) -> &BitmapOptions {
        &self.options
    }

    /// The file the texels were read from, if any.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// The texel in column `x`, row `y` (from the top), as a colour (grey for one channel).
    #[inline]
    pub fn texel(&self, x: usize, y: usize) -> Rgb {
        let i = y * self.width + x;
        match self.channels {
            Channels::Grey => Rgb::splat(self.texels[i]),
            Channels::Rgb => Rgb::from_slice(&self.texels[3 * i..3 * i + 3]),
        }
    }

    /// The texel's scalar: its value, or its colour's luminance.
    #[inline]
    fn texel_scalar(&self, x: usize, y: usize) -> f32 {
        match self.channels {
            Channels::Grey => self.texels[y * self.width + x],
            Channels::Rgb => luminance(self.texel(x, y)),
        }
    }

    /// The colour at `uv`.
    #[inline]
    pub fn eval_rgb(&self, uv: Vec2) -> Rgb {
        self.lookup(uv, Self::texel, |a, w| a * w)
    }

    /// The scalar at `uv`: a greyscale image's value, a colour image's luminance (Mitsuba's
    /// `eval_1`, which takes the luminance of the interpolated colour: the same, luminance
    /// being linear).
    #[inline]
    pub fn eval_scalar(&self, uv: Vec2) -> f32 {
        self.lookup(uv, Self::texel_scalar, |a, w| a * w)
    }

    /// Filtered lookup of `fetch`ed texels at `uv`, weighted by `scale`.
    #[inline]
    fn lookup<T>(
        &self,
        uv: Vec2,
        fetch: impl Fn(&Self, usize, usize) -> T,
        scale: impl Fn(T, f32) -> T,
    ) -> T
    where
        T: std::ops::Add<Output = T>,
    {
        let uv = if self.options.to_uv.is_identity() {
            uv
        } else {
            self.options.to_uv.apply(uv)
        };
        let (w, h) = (self.width as i64, self.height as i64);
        let mode = self.options.wrap_mode;
        match self.options.filter_type {
            FilterType::Nearest => {
                let x = wrap(floor_index(uv.x * w as f32), w, mode);
                let y = wrap(floor_index(uv.y * h as f32), h, mode);
                fetch(self, x, y)
            }
            FilterType::Bilinear => {
                let (px, py) = (uv.x * w as f32 - 0.5, uv.y * h as f32 - 0.5);
                let (fx, fy) = (px.floor(), py.floor());
                let (ix, iy) = (floor_index(px), floor_index(py));
                // NaN coordinates weigh texel (0, 0) by NaN: made 0 below.
                let (w1x, w1y) = (px - fx, py - fy);
                let (w1x, w1y) = if w1x.is_finite() && w1y.is_finite() {
                    (w1x, w1y)
                } else {
                    (0.0, 0.0)
                };
                let (x0, x1) = (wrap(ix, w, mode), wrap(ix.saturating_add(1), w, mode));
                let (y0, y1) = (wrap(iy, h, mode), wrap(iy.saturating_add(1), h, mode));
                let row = |y: usize| {
                    scale(fetch(self, x0, y), 1.0 - w1x) + scale(fetch(self, x1, y), w1x)
                };
                scale(row(y0), 1.0 - w1y) + scale(row(y1), w1y)
            }
        }
    }

    /// The gradient of [`Self::eval_scalar`] with respect to `u` and `v`, as Mitsuba's
    /// `eval_1_grad` computes it for a bump map: the derivative of the bilinear interpolation
    /// of the four texels around `uv` (zero with nearest filtering, which is piecewise
    /// constant). Like Mitsuba, a `to_uv` map enters through its transpose before the
    /// per-axis scale by the resolution, which is the exact chain rule when the map is
    /// diagonal or the image square.
    pub fn eval_scalar_grad(&self, uv: Vec2) -> Vec2 {
        if self.options.filter_type == FilterType::Nearest {
            return Vec2::ZERO;
        }
        let t = if self.options.to_uv.is_identity() {
            uv
        } else {
            self.options.to_uv.apply(uv)
        };
        let (w, h) = (self.width as i64, self.height as i64);
        let mode = self.options.wrap_mode;
        let (px, py) = (t.x * w as f32 - 0.5, t.y * h as f32 - 0.5);
        let (w1x, w1y) = (px - px.floor(), py - py.floor());
        if !(w1x.is_finite() && w1y.is_finite()) {
            return Vec2::ZERO;
        }
        let (ix, iy) = (floor_index(px), floor_index(py));
        let (x0, x1) = (wrap(ix, w, mode), wrap(ix.saturating_add(1), w, mode));
        let (y0, y1) = (wrap(iy, h, mode), wrap(iy.saturating_add(1), h, mode));
        let f00 = self.texel_scalar(x0, y0);
        let f10 = self.texel_scalar(x1, y0);
        let f01 = self.texel_scalar(x0, y1);
        let f11 = self.texel_scalar(x1, y1);
        // Partial derivatives with respect to the texel coordinates.
        let dx = (1.0 - w1y) * (f10 - f00) + w1y * (f11 - f01);
        let dy = (1.0 - w1x) * (f01 - f00) + w1x * (f11 - f10);
        let [a, b] = self.options.to_uv.rows;
        Vec2::new(
            (a[0] * dx + b[0] * dy) * w as f32,
            (a[1] * dx + b[1] * dy) * h as f32,
        )
    }

    /// The mean texel colour.
    pub fn mean(&self) -> Rgb {
        let mut sum = glam::DVec3::ZERO;
        for y in 0..self.height {
            for x in 0..self.width {
                sum += self.texel(x, y).as_dvec3();
            }
        }
        (sum / (self.width * self.height) as f64).as_vec3a()
    }

    /// The largest channel value of any texel.
    pub fn max_value(&self) -> f32 {
        self.texels
            .iter()
            .copied()
            .fold(f32::NEG_INFINITY, f32::max)
    }
}

/// `floor(x)` as an index, saturating (and 0 for NaN: such a lookup is garbage either way, and
/// must not fail).
#[inline]
fn floor_index(x: f32) -> i64 {
    x.floor() as i64
}

/// A texel index wrapped into `0..n` as Dr.Jit's `Texture::wrap` does: repeat is the positive
/// remainder; mirror repeats the image flipped every other copy (so index -1 is 0 and n is
/// n - 1); clamp holds the edge.
#[inline]
fn wrap(i: i64, n: i64, mode: WrapMode) -> usize {
    (match mode {
        WrapMode::Clamp => i.clamp(0, n - 1),
        WrapMode::Repeat => i.rem_euclid(n),
        WrapMode::Mirror => {
            let copy = i.div_euclid(n);
            let r = i.rem_euclid(n);
            if copy % 2 == 0 { r } else { n - 1 - r }
        }
    }) as usize
}

/// Decodes a PNG, JPEG, BMP or Radiance HDR file through the `image` crate (BMP: Mitsuba reads
/// it, and its test scenes light shapes with one).
fn read_image(path: &Path, raw: bool) -> Result<(usize, usize, Channels, Vec<f32>), TextureError> {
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
    // 8 and 16 bits: sRGB-encoded unless raw. Floats: linear.
    let to_linear = |v: f32| if raw { v } else { srgb_to_linear(v) };
    let eight = |v: u8| to_linear(f32::from(v) / 255.0);
    let sixteen = |v: u16| to_linear(f32::from(v) / 65535.0);
    let (channels, texels): (Channels, Vec<f32>) = match image {
        D::ImageLuma8(b) => (Channels::Grey, b.pixels().map(|p| eight(p.0[0])).collect()),
        D::ImageLumaA8(b) => (Channels::Grey, b.pixels().map(|p| eight(p.0[0])).collect()),
        D::ImageLuma16(b) => (
            Channels::Grey,
            b.pixels().map(|p| sixteen(p.0[0])).collect(),
        ),
        D::ImageLumaA16(b) => (
            Channels::Grey,
            b.pixels().map(|p| sixteen(p.0[0])).collect(),
        ),
        D::ImageRgb8(b) => (
            Channels::Rgb,
            b.pixels().flat_map(|p| p.0.map(eight)).collect(),
        ),
        D::ImageRgba8(b) => (
            Channels::Rgb,
            b.pixels()
                .flat_map(|p| [p.0[0], p.0[1], p.0[2]].map(eight))
                .collect(),
        ),
        D::ImageRgb16(b) => (
            Channels::Rgb,
            b.pixels().flat_map(|p| p.0.map(sixteen)).collect(),
        ),
        D::ImageRgba16(b) => (
            Channels::Rgb,
            b.pixels()
                .flat_map(|p| [p.0[0], p.0[1], p.0[2]].map(sixteen))
                .collect(),
        ),
        D::ImageRgb32F(b) => (Channels::Rgb, b.into_raw()),
        D::ImageRgba32F(b) => (
            Channels::Rgb,
            b.pixels().flat_map(|p| [p.0[0], p.0[1], p.0[2]]).collect(),
        ),
        other => (Channels::Rgb, other.into_rgb32f().into_raw()),
    };
    Ok((w, h, channels, texels))
}

/// Reads the first layer of an OpenEXR file: its `R`, `G`, `B` channels, or a `Y` channel
/// alone (greyscale); `A` and other channels are ignored. Values are linear.
fn read_exr(path: &Path) -> Result<(usize, usize, Channels, Vec<f32>), TextureError> {
    use exr::prelude::*;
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
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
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
            Ok((w, h, Channels::Rgb, texels))
        }
        (_, _, _, Some(y)) => Ok((w, h, Channels::Grey, y)),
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

    /// A 4 × 3 greyscale bitmap whose texel (x, y) is 10 y + x.
    fn ramp(options: BitmapOptions) -> Bitmap {
        let texels = (0..3)
            .flat_map(|y| (0..4).map(move |x| (10 * y + x) as f32))
            .collect();
        Bitmap::from_texels(4, 3, Channels::Grey, texels, &options).unwrap()
    }

    fn centre(x: f32, y: f32) -> Vec2 {
        Vec2::new((x + 0.5) / 4.0, (y + 0.5) / 3.0)
    }

    #[test]
    fn texel_centres_give_the_texels_exactly() {
        for filter_type in [FilterType::Bilinear, FilterType::Nearest] {
            let b = ramp(BitmapOptions {
                filter_type,
                ..Default::default()
            });
            for y in 0..3 {
                for x in 0..4 {
                    let v = b.eval_scalar(centre(x as f32, y as f32));
                    assert_eq!(v, (10 * y + x) as f32, "{filter_type:?} ({x}, {y})");
                }
            }
        }
    }

    #[test]
    fn bilinear_interpolates_between_centres() {
        let b = ramp(BitmapOptions::default());
        // A quarter of the way from (1, 0) to (2, 1): 1 + 0.25 + 10 * 0.75.
        let v = b.eval_scalar(centre(1.25, 0.75));
        assert!((v - 8.75).abs() < 1e-5, "{v}");
        // Nearest stays on the texel until its edge.
        let n = ramp(BitmapOptions {
            filter_type: FilterType::Nearest,
            ..Default::default()
        });
        assert_eq!(n.eval_scalar(centre(1.49, 0.49)), 1.0);
        assert_eq!(n.eval_scalar(centre(1.51, 0.49)), 2.0);
    }

    #[test]
    fn scalar_gradients_are_the_bilinear_slopes() {
        // The ramp rises by 1 a texel in x (4 texels over u) and 10 in y (3 over v).
        let b = ramp(BitmapOptions::default());
        let g = b.eval_scalar_grad(centre(1.3, 0.6));
        assert!((g - Vec2::new(4.0, 30.0)).length() < 1e-4, "{g}");
        // Against a central difference of the lookup itself, inside a texel cell.
        let at = centre(2.2, 1.7);
        let e = 1e-3;
        let fd = Vec2::new(
            (b.eval_scalar(at + Vec2::new(e, 0.0)) - b.eval_scalar(at - Vec2::new(e, 0.0)))
                / (2.0 * e),
            (b.eval_scalar(at + Vec2::new(0.0, e)) - b.eval_scalar(at - Vec2::new(0.0, e)))
                / (2.0 * e),
        );
        assert!((b.eval_scalar_grad(at) - fd).length() < 1e-2, "{fd}");
        // A diagonal to_uv scales the slopes by its factors.
        let scaled = ramp(BitmapOptions {
            to_uv: UvTransform::from_matrix3([[2.0, 0.0, 0.0], [0.0, 3.0, 0.0], [0.0, 0.0, 1.0]]),
            ..Default::default()
        });
        let g = scaled.eval_scalar_grad(Vec2::new(0.3, 0.2));
        assert!((g - Vec2::new(8.0, 90.0)).length() < 1e-3, "{g}");
        let nearest = ramp(BitmapOptions {
            filter_type: FilterType::Nearest,
            ..Default::default()
        });
        assert_eq!(nearest.eval_scalar_grad(centre(1.3, 0.6)), Vec2::ZERO);
        assert_eq!(b.eval_scalar_grad(Vec2::new(f32::NAN, 0.5)), Vec2::ZERO);
    }

    #[test]
    fn wrap_modes_at_the_edges() {
        let at = |wrap_mode, x: f32| {
            let b = ramp(BitmapOptions {
                wrap_mode,
                filter_type: FilterType::Nearest,
                ..Default::default()
            });
            b.eval_scalar(centre(x, 0.0))
        };
        // Texels -2, -1 | 0 1 2 3 | 4, 5 along row 0.
        let xs = [-2.0, -1.0, 4.0, 5.0, 8.0, -5.0];
        let got = |mode| xs.map(|x| at(mode, x));
        assert_eq!(got(WrapMode::Repeat), [2.0, 3.0, 0.0, 1.0, 0.0, 3.0]);
        assert_eq!(got(WrapMode::Mirror), [1.0, 0.0, 3.0, 2.0, 0.0, 3.0]);
        assert_eq!(got(WrapMode::Clamp), [0.0, 0.0, 3.0, 3.0, 3.0, 0.0]);
        // Bilinear at u = 0 averages the first texel with its wrapped neighbour.
        let b = ramp(BitmapOptions::default());
        assert!((b.eval_scalar(Vec2::new(0.0, centre(0.0, 0.0).y)) - 1.5).abs() < 1e-6);
        let c = ramp(BitmapOptions {
            wrap_mode: WrapMode::Clamp,
            ..Default::default()
        });
        assert_eq!(c.eval_scalar(Vec2::new(0.0, centre(0.0, 0.0).y)), 0.0);
        let m = ramp(BitmapOptions {
            wrap_mode: WrapMode::Mirror,
            ..Default::default()
        });
        assert_eq!(m.eval_scalar(Vec2::new(0.0, centre(0.0, 0.0).y)), 0.0);
        // Mirror index sequence against Dr.Jit's formula.
        for i in -13i64..13 {
            let n = 4;
            let shifted = if i < 0 { i + 1 } else { i };
            let div = shifted / n;
            let mut r = i - div * n;
            if r < 0 {
                r += n;
            }
            let drjit = if ((div & 1) == 0) ^ (i < 0) {
                r
            } else {
                n - 1 - r
            };
            assert_eq!(wrap(i, n, WrapMode::Mirror) as i64, drjit, "index {i}");
        }
    }

    #[test]
    fn bad_coordinates_give_finite_values() {
        let b = ramp(BitmapOptions::default());
        for uv in [
            Vec2::new(f32::NAN, 0.5),
            Vec2::new(f32::INFINITY, -f32::INFINITY),
            Vec2::splat(1e30),
        ] {
            assert!(b.eval_scalar(uv).is_finite(), "{uv}");
        }
    }

    #[test]
    fn srgb_decoding_follows_the_formula() {
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-6);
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

    #[test]
    fn tiny_images_are_widened_to_two_texels() {
        let b = Bitmap::from_texels(
            1,
            3,
            Channels::Rgb,
            vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9],
            &BitmapOptions::default(),
        )
        .unwrap();
        assert_eq!((b.width(), b.height()), (2, 3));
        assert_eq!(b.texel(1, 2), b.texel(0, 2));
        assert!(
            Bitmap::from_texels(2, 2, Channels::Grey, vec![0.0; 3], &Default::default()).is_err()
        );
    }

    #[test]
    fn option_names_parse_as_mitsuba_spells_them() {
        assert_eq!("nearest".parse(), Ok(FilterType::Nearest));
        assert_eq!("mirror".parse(), Ok(WrapMode::Mirror));
        let e = "linear".parse::<FilterType>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "\"linear\" is not a valid value: must be one of \"bilinear\" or \"nearest\""
        );
    }

    #[test]
    fn missing_and_broken_files_are_named() {
        let dir = std::env::temp_dir().join(format!("caustic-bitmap-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let missing = dir.join("missing.png");
        let e = Bitmap::from_file(&missing, &Default::default()).unwrap_err();
        assert!(matches!(e, TextureError::Io { .. }));
        assert!(
            e.to_string().starts_with(&missing.display().to_string()),
            "{e}"
        );
        let broken = dir.join("broken.png");
        std::fs::write(&broken, b"\x89PNG\r\n\x1a\nnot really").unwrap();
        let e = Bitmap::from_file(&broken, &Default::default()).unwrap_err();
        assert!(
            e.to_string().starts_with(&broken.display().to_string()),
            "{e}"
        );
        let text = dir.join("notes.txt");
        std::fs::write(&text, b"hello").unwrap();
        let e = Bitmap::from_file(&text, &Default::default()).unwrap_err();
        assert!(e.to_string().contains("not an image format"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
