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

use super::lookup::UvTransform;
use super::texels::{Texels, Values};
use crate::color::Rgb;
use crate::geometry::Vec2;
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::Arc;

pub use super::texels::{Channels, MAX_TEXELS, TextureError};

/// The parameters of Mitsuba's `bitmap`, read by [`crate::plugin::texture`].
///
#[doc = include_str!("bitmap.md")]
pub const PARAMETERS: &str = include_str!("bitmap.md");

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
    pub expected: String,
}

/// Mitsuba's names of the filter types.
const FILTER_TYPES: &[(&str, FilterType)] = &[
    ("bilinear", FilterType::Bilinear),
    ("nearest", FilterType::Nearest),
];

/// Mitsuba's names of the wrap modes.
const WRAP_MODES: &[(&str, WrapMode)] = &[
    ("repeat", WrapMode::Repeat),
    ("mirror", WrapMode::Mirror),
    ("clamp", WrapMode::Clamp),
];

/// The value `names` gives the name `s`, or the error listing the names there are.
fn by_name<T: Copy>(s: &str, names: &[(&str, T)]) -> Result<T, UnknownName> {
    if let Some(&(_, value)) = names.iter().find(|(name, _)| *name == s) {
        return Ok(value);
    }
    let quoted: Vec<String> = names
        .iter()
        .map(|(name, _)| format!("\"{name}\""))
        .collect();
    let expected = match quoted.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    };
    Err(UnknownName {
        found: s.to_string(),
        expected,
    })
}

impl FromStr for FilterType {
    type Err = UnknownName;

    /// Mitsuba's names (`FILTER_TYPES`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        by_name(s, FILTER_TYPES)
    }
}

impl FromStr for WrapMode {
    type Err = UnknownName;

    /// Mitsuba's names (`WRAP_MODES`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        by_name(s, WRAP_MODES)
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

/// An image texture: linear texels and how to look them up. Clones, and bitmaps read from the
/// same file with the same decoding, share one texel buffer.
#[derive(Clone)]
pub struct Bitmap {
    texels: Arc<Texels>,
    options: BitmapOptions,
    /// The file the texels came from, for messages (`None` for texels given in memory).
    path: Option<PathBuf>,
}

impl PartialEq for Bitmap {
    fn eq(&self, other: &Self) -> bool {
        let (a, b) = (&self.texels, &other.texels);
        a.width() == b.width()
            && a.height() == b.height()
            && a.channels() == b.channels()
            && self.options == other.options
            && (Arc::ptr_eq(a, b) || a.same_values(b))
    }
}

impl fmt::Debug for Bitmap {
    /// A summary: an image has millions of texels.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Bitmap")
            .field("path", &self.path)
            .field("width", &self.width())
            .field("height", &self.height())
            .field("channels", &self.channels())
            .field("options", &self.options)
            .finish()
    }
}

impl Bitmap {
    /// Reads an image file: PNG, JPEG, OpenEXR (`.exr`) or Radiance HDR (`.hdr`, RGBE); the
    /// format is told by the file's first bytes, and its extension where they do not tell.
    /// A file already decoded the same way (`raw` alike) by a bitmap still alive is not read
    /// again: the two share its texels.
    pub fn from_file(path: &Path, options: &BitmapOptions) -> Result<Self, TextureError> {
        let texels = super::cache::shared(path, options.raw, || {
            let (width, height, channels, values) = super::decode::decode_file(path, options.raw)?;
            Ok(at_least_two_texels(width, height, channels, values))
        })?;
        Ok(Self {
            texels,
            options: *options,
            path: Some(path.to_path_buf()),
        })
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
            texels: Arc::new(at_least_two_texels(
                width,
                height,
                channels,
                Values::Linear(texels),
            )),
            options: *options,
            path: None,
        })
    }

    /// Width in texels.
    pub fn width(&self) -> usize {
        self.texels.width()
    }

    /// Height in texels.
    pub fn height(&self) -> usize {
        self.texels.height()
    }

    /// One or three channels.
    pub fn channels(&self) -> Channels {
        self.texels.channels()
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
        self.texels.texel(x, y)
    }

    /// The texel's scalar: its value, or its colour's luminance.
    #[inline]
    fn texel_scalar(&self, x: usize, y: usize) -> f32 {
        self.texels.scalar(x, y)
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
        let (w, h) = (self.width() as i64, self.height() as i64);
        let mode = self.options.wrap_mode;
        match self.options.filter_type {
            FilterType::Nearest => {
                let x = wrap(floor(uv.x * w as f32).0, w, mode);
                let y = wrap(floor(uv.y * h as f32).0, h, mode);
                fetch(self, x, y)
            }
            FilterType::Bilinear => {
                let (px, py) = (uv.x * w as f32 - 0.5, uv.y * h as f32 - 0.5);
                let ((ix, fx), (iy, fy)) = (floor(px), floor(py));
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
        let (w, h) = (self.width() as i64, self.height() as i64);
        let mode = self.options.wrap_mode;
        let (px, py) = (t.x * w as f32 - 0.5, t.y * h as f32 - 0.5);
        let ((ix, fx), (iy, fy)) = (floor(px), floor(py));
        let (w1x, w1y) = (px - fx, py - fy);
        if !(w1x.is_finite() && w1y.is_finite()) {
            return Vec2::ZERO;
        }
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

    /// The mean texel colour (taken once, when the texels were made).
    #[inline]
    pub fn mean(&self) -> Rgb {
        self.texels.mean()
    }

    /// The largest channel value of any texel (taken once, when the texels were made).
    #[inline]
    pub fn max_value(&self) -> f32 {
        self.texels.max()
    }
}

/// The buffer of an image, widened as Mitsuba upsamples an image under 2 texels wide or high
/// to 2 (with a tent filter, which for a single row or column repeats it).
fn at_least_two_texels(width: usize, height: usize, channels: Channels, values: Values) -> Texels {
    if width >= 2 && height >= 2 {
        return Texels::new(width, height, channels, values);
    }
    let (w, h) = (width.max(2), height.max(2));
    let c = channels.count();
    let indices = (0..h).flat_map(|y| {
        (0..w).flat_map(move |x| {
            let i = (y.min(height - 1) * width + x.min(width - 1)) * c;
            i..i + c
        })
    });
    Texels::new(w, h, channels, values.gather(indices))
}

/// `floor(x)` as an index (saturating, and 0 for NaN: such a lookup is garbage either way, and
/// must not fail) and as a float, exactly `x.floor()`. Below 2⁶² in magnitude it is the
/// truncation stepped down for negative fractions, computed inline: without SSE4.1, which the
/// release build does not assume, `f32::floor` is a call into libm, and a bilinear lookup
/// needs two.
#[inline]
fn floor(x: f32) -> (i64, f32) {
    if x.abs() < 4.611_686e18 {
        let t = x as i64;
        // `t` is exact, and so is `i` as a float: an integer this small that is the floor of
        // a float is itself a float.
        let i = t - i64::from(t as f32 > x);
        (i, i as f32)
    } else {
        let f = x.floor();
        (f as i64, f)
    }
}

/// A texel index wrapped into `0..n` as Dr.Jit's `Texture::wrap` does: repeat is the positive
/// remainder; mirror repeats the image flipped every other copy (so index -1 is 0 and n is
/// n - 1); clamp holds the edge.
#[inline]
fn wrap(i: i64, n: i64, mode: WrapMode) -> usize {
    // Inside the image every mode keeps the index; the integer division below is for the
    // lookups beyond its edges.
    if (0..n).contains(&i) {
        return i as usize;
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::srgb_to_linear;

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
        // At u = 1 the last texel meets its wrapped neighbour: texel 0 (repeat), itself
        // (mirror and clamp).
        let right = Vec2::new(1.0, centre(0.0, 0.0).y);
        assert!((b.eval_scalar(right) - 1.5).abs() < 1e-6);
        assert_eq!(c.eval_scalar(right), 3.0);
        assert_eq!(m.eval_scalar(right), 3.0);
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
    fn bilinear_colour_is_the_hand_computed_blend() {
        let (a, b, c, d) = (
            [0.1, 0.2, 0.3],
            [0.9, 0.5, 0.0],
            [0.4, 0.8, 0.6],
            [0.0, 0.3, 1.0],
        );
        let texels = [a, b, c, d].concat();
        let bitmap = Bitmap::from_texels(2, 2, Channels::Rgb, texels, &Default::default()).unwrap();
        // u = 0.4, v = 0.6 are 0.3 and 0.7 of the way from the first texel centres (0.25) to
        // the second (0.75).
        let (wx, wy) = (0.3, 0.7);
        let rgb = |t: [f32; 3]| Rgb::from_slice(&t);
        let want = (rgb(a) * (1.0 - wx) + rgb(b) * wx) * (1.0 - wy)
            + (rgb(c) * (1.0 - wx) + rgb(d) * wx) * wy;
        let got = bitmap.eval_rgb(Vec2::new(0.4, 0.6));
        assert!(
            (got - want).abs().max_element() < 1e-6,
            "{got} against {want}"
        );
        // The scalar lookup of a colour image is the luminance of the blend.
        let lum = bitmap.eval_scalar(Vec2::new(0.4, 0.6));
        assert!((lum - super::super::luminance(want)).abs() < 1e-6);
    }

    /// Issue 18: a lookup reads the texels its filter weighs (4 bilinear, 1 nearest) and the
    /// mean and largest value read none, at every size; counted, not timed.
    #[test]
    fn lookups_read_the_same_texels_whatever_the_size() {
        use std::sync::atomic::Ordering::Relaxed;
        for size in [2usize, 64, 1024] {
            let texels = (0..size * size * 3)
                .map(|i| (i % 251) as f32 / 251.0)
                .collect();
            for (filter_type, per_lookup) in [(FilterType::Bilinear, 4), (FilterType::Nearest, 1)] {
                let options = BitmapOptions {
                    filter_type,
                    ..Default::default()
                };
                let b =
                    Bitmap::from_texels(size, size, Channels::Rgb, Vec::clone(&texels), &options)
                        .unwrap();
                let reads = || b.texels.reads.load(Relaxed);
                let before = reads();
                for k in 0..50 {
                    let uv = Vec2::new(k as f32 * 0.37 - 3.0, 1.0 - k as f32 * 0.11);
                    std::hint::black_box(b.eval_rgb(uv));
                    std::hint::black_box(b.eval_scalar(uv));
                }
                assert_eq!(
                    reads() - before,
                    100 * per_lookup,
                    "{size}² {filter_type:?}"
                );
                let before = reads();
                std::hint::black_box((b.mean(), b.max_value()));
                assert_eq!(reads(), before, "{size}²: mean and max read no texel");
            }
        }
    }

    #[test]
    fn mean_and_largest_value_are_of_all_texels() {
        let b = ramp(BitmapOptions::default());
        // Rows 0..3 of 10 y + x for x in 0..4: mean 10 · 1 + 1.5.
        assert!((b.mean() - Rgb::splat(11.5)).abs().max_element() < 1e-6);
        assert_eq!(b.max_value(), 23.0);
    }

    /// A scratch folder for one test's files.
    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("caustic-bitmap-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn eight_bit_files_are_srgb_decoded_unless_raw() {
        let dir = scratch("srgb");
        let file = dir.join("levels.png");
        image::RgbImage::from_fn(2, 2, |x, y| {
            image::Rgb([0, 64 + 64 * x as u8, 200 + 55 * y as u8])
        })
        .save(&file)
        .unwrap();
        let srgb = Bitmap::from_file(&file, &Default::default()).unwrap();
        let raw = Bitmap::from_file(
            &file,
            &BitmapOptions {
                raw: true,
                ..Default::default()
            },
        )
        .unwrap();
        for (x, y) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            let stored = [0.0, (64 + 64 * x) as f32, (200 + 55 * y) as f32].map(|v| v / 255.0);
            assert_eq!(raw.texel(x, y), Rgb::from_slice(&stored), "raw ({x}, {y})");
            assert_eq!(
                srgb.texel(x, y),
                Rgb::from_slice(&stored.map(srgb_to_linear)),
                "sRGB ({x}, {y})"
            );
        }
        // Held as their codes, a byte a channel, and the mean is of the decoded values.
        assert_eq!((srgb.texels.bytes(), raw.texels.bytes()), (12, 12));
        assert!((raw.mean().y - (64.0 + 32.0) / 255.0).abs() < 1e-6);
        // 16 bits a channel: decoded to floats by the same curve.
        let deep = dir.join("deep.png");
        image::ImageBuffer::<image::Rgb<u16>, _>::from_fn(2, 2, |x, _| {
            image::Rgb([0, 30_000 + 1000 * x as u16, 65_535])
        })
        .save(&deep)
        .unwrap();
        let deep = Bitmap::from_file(&deep, &Default::default()).unwrap();
        let want = [0.0, 31_000.0 / 65_535.0, 1.0].map(srgb_to_linear);
        assert_eq!(deep.texel(1, 0), Rgb::from_slice(&want));
        assert_eq!(deep.texels.bytes(), 2 * 2 * 3 * 4);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_file_opened_twice_is_decoded_once() {
        let dir = scratch("shared");
        let file = dir.join("tile.png");
        let write = |size: u32| {
            image::RgbImage::from_fn(size, size, |x, y| image::Rgb([x as u8, y as u8, 7]))
                .save(&file)
                .unwrap()
        };
        write(4);
        let plain = BitmapOptions::default();
        let first = Bitmap::from_file(&file, &plain).unwrap();
        // The same file by another spelling of its path, looked up another way.
        let other_spelling = dir.join(".").join("tile.png");
        let mirrored = BitmapOptions {
            wrap_mode: WrapMode::Mirror,
            filter_type: FilterType::Nearest,
            ..plain
        };
        let second = Bitmap::from_file(&other_spelling, &mirrored).unwrap();
        assert!(Arc::ptr_eq(&first.texels, &second.texels));
        assert_eq!(second.options().wrap_mode, WrapMode::Mirror);
        // Raw decoding gives other texels: its own buffer.
        let raw = Bitmap::from_file(&file, &BitmapOptions { raw: true, ..plain }).unwrap();
        assert!(!Arc::ptr_eq(&first.texels, &raw.texels));
        // Once no bitmap holds it, the buffer is freed, and the file is read afresh.
        let weak = Arc::downgrade(&first.texels);
        drop((first, second));
        assert!(weak.upgrade().is_none());
        let again = Bitmap::from_file(&file, &plain).unwrap();
        assert_eq!(again.width(), 4);
        // A file rewritten in place is decoded again.
        write(8);
        let rewritten = Bitmap::from_file(&file, &plain).unwrap();
        assert_eq!(rewritten.width(), 8);
        assert!(!Arc::ptr_eq(&again.texels, &rewritten.texels));
        let _ = std::fs::remove_dir_all(&dir);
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
        let e = "wrap".parse::<WrapMode>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "\"wrap\" is not a valid value: must be one of \"repeat\", \"mirror\" or \"clamp\""
        );
    }

    #[test]
    fn missing_and_broken_files_are_named() {
        let dir = scratch("bad");
        // The file `name`, holding `bytes` if given, read: the error, which names the file.
        let refused = |name: &str, bytes: Option<&[u8]>| {
            let path = dir.join(name);
            if let Some(bytes) = bytes {
                std::fs::write(&path, bytes).unwrap();
            }
            let e = Bitmap::from_file(&path, &Default::default()).unwrap_err();
            assert!(
                e.to_string().starts_with(&path.display().to_string()),
                "{e}"
            );
            e
        };
        let e = refused("missing.png", None);
        assert!(matches!(e, TextureError::Io { .. }));
        refused("broken.png", Some(b"\x89PNG\r\n\x1a\nnot really"));
        let e = refused("notes.txt", Some(b"hello"));
        assert!(e.to_string().contains("not an image format"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
