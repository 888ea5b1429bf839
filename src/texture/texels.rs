//! A bitmap's texel buffer with the statistics renders ask of it, computed once.
//!
//! A render asks a texture for its mean (the albedo of a textured diffuse surface in the
//! classic view and the albedo layer, a plastic's lobe weights, an emitter's power) at every
//! hit that needs it; summing the texels there made a render cost grow with the texture's
//! size (a 512² texture made a 160 × 120 render 330 times slower). The buffer is immutable,
//! so its mean and largest value are taken when it is made, and every later question is a
//! field read: a lookup reads the few texels its filter weighs, and nothing else, whatever
//! the size.
//!
//! 8-bit images keep their codes, one byte a channel, read through a 256-entry table of their
//! linear values: the same floats as decoding each code to a float, in a quarter of the
//! memory. A lookup into a large texture misses the caches whatever it reads; reading a
//! quarter of the bytes spreads it over fewer lines and pages, and an 8k² RGB texture holds
//! 200 MB rather than 800.

use super::huge_pages::on_huge_pages;
use crate::color::Rgb;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

/// Most texels an image may have (2^27, e.g. 16384 × 8192): the texels are kept as 32-bit
/// floats, 1.5 GiB at three channels.
pub const MAX_TEXELS: u64 = 1 << 27;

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

/// Bytes of texels held by every buffer alive in the process (each once, however many
/// bitmaps share it): what the memory estimate counts for textures ([`live_texel_bytes`]).
static LIVE_TEXEL_BYTES: AtomicU64 = AtomicU64::new(0);

/// Bytes of texels the process holds in bitmaps now: the textures and environment maps of
/// every scene loaded and not yet dropped.
pub fn live_texel_bytes() -> u64 {
    LIVE_TEXEL_BYTES.load(Ordering::Relaxed)
}

/// Texel values, `channels.count()` a texel, row-major from the top row.
pub(super) enum Values {
    /// Linear values (16-bit and floating-point images, texels given in memory).
    Linear(Vec<f32>),
    /// 8-bit codes as the file stores them, with the table of their linear values (sRGB
    /// decoded or raw).
    Bytes(Vec<u8>, &'static [f32; 256]),
}

impl Values {
    /// How many values (texels times channels).
    pub(super) fn len(&self) -> usize {
        match self {
            Values::Linear(v) => v.len(),
            Values::Bytes(v, _) => v.len(),
        }
    }

    /// The values at `indices`, in that order, kept in the same form.
    pub(super) fn gather(&self, indices: impl Iterator<Item = usize>) -> Values {
        match self {
            Values::Linear(v) => Values::Linear(indices.map(|i| v[i]).collect()),
            Values::Bytes(v, table) => Values::Bytes(indices.map(|i| v[i]).collect(), table),
        }
    }
}

/// The values as held: boxed, as they never grow.
enum Store {
    Linear(Box<[f32]>),
    Bytes(Box<[u8]>, &'static [f32; 256]),
}

/// Linear texels, row-major from the top row, `channels.count()` values a texel, counted in
/// [`live_texel_bytes`] while they live.
pub(super) struct Texels {
    width: usize,
    height: usize,
    channels: Channels,
    store: Store,
    /// The mean texel colour (a grey texel counts as its value in all three channels).
    mean: Rgb,
    /// The largest value of any channel of any texel.
    max: f32,
    /// Texels fetched by lookups, for the tests that check a lookup's cost does not grow
    /// with the image.
    #[cfg(test)]
    pub(super) reads: AtomicU64,
}

impl Texels {
    /// The buffer of `values`, which must hold `width * height * channels.count()` values.
    pub(super) fn new(width: usize, height: usize, channels: Channels, values: Values) -> Self {
        debug_assert_eq!(values.len(), width * height * channels.count());
        let store = match values {
            Values::Linear(v) => Store::Linear(on_huge_pages(v)),
            Values::Bytes(v, table) => Store::Bytes(on_huge_pages(v), table),
        };
        let mut texels = Self {
            width,
            height,
            channels,
            store,
            mean: Rgb::ZERO,
            max: f32::NEG_INFINITY,
            #[cfg(test)]
            reads: AtomicU64::new(0),
        };
        LIVE_TEXEL_BYTES.fetch_add(texels.bytes(), Ordering::Relaxed);
        // In f64, in row order: the sum of millions of texels keeps its digits.
        let sum =
            (0..width * height).fold(glam::DVec3::ZERO, |s, i| s + texels.texel_at(i).as_dvec3());
        texels.mean = (sum / (width * height) as f64).as_vec3a();
        texels.max = (0..texels.len())
            .map(|i| texels.value(i))
            .fold(f32::NEG_INFINITY, f32::max);
        texels
    }

    /// Bytes the values take.
    pub(super) fn bytes(&self) -> u64 {
        (match &self.store {
            Store::Linear(v) => v.len() * size_of::<f32>(),
            Store::Bytes(v, _) => v.len(),
        }) as u64
    }

    /// How many values (texels times channels).
    fn len(&self) -> usize {
        match &self.store {
            Store::Linear(v) => v.len(),
            Store::Bytes(v, _) => v.len(),
        }
    }

    /// Value `i` of the row-major buffer, linear.
    #[inline]
    fn value(&self, i: usize) -> f32 {
        match &self.store {
            Store::Linear(v) => v[i],
            Store::Bytes(v, table) => table[usize::from(v[i])],
        }
    }

    /// Width in texels.
    #[inline]
    pub(super) fn width(&self) -> usize {
        self.width
    }

    /// Height in texels.
    #[inline]
    pub(super) fn height(&self) -> usize {
        self.height
    }

    /// One or three channels.
    #[inline]
    pub(super) fn channels(&self) -> Channels {
        self.channels
    }

    /// The mean texel colour.
    #[inline]
    pub(super) fn mean(&self) -> Rgb {
        self.mean
    }

    /// The largest channel value.
    #[inline]
    pub(super) fn max(&self) -> f32 {
        self.max
    }

    /// Whether the two hold the same linear values (however each holds them).
    pub(super) fn same_values(&self, other: &Self) -> bool {
        self.len() == other.len() && (0..self.len()).all(|i| self.value(i) == other.value(i))
    }

    /// Counts a lookup's fetch of one texel (tests only).
    #[inline]
    fn count_read(&self) {
        #[cfg(test)]
        self.reads.fetch_add(1, Ordering::Relaxed);
    }

    /// Texel `i` of the row-major buffer as a colour (grey for one channel).
    #[inline]
    fn texel_at(&self, i: usize) -> Rgb {
        match (&self.store, self.channels) {
            (Store::Linear(v), Channels::Grey) => Rgb::splat(v[i]),
            (Store::Linear(v), Channels::Rgb) => Rgb::from_slice(&v[3 * i..3 * i + 3]),
            (Store::Bytes(v, table), Channels::Grey) => Rgb::splat(table[usize::from(v[i])]),
            (Store::Bytes(v, table), Channels::Rgb) => {
                let c = &v[3 * i..3 * i + 3];
                Rgb::new(
                    table[usize::from(c[0])],
                    table[usize::from(c[1])],
                    table[usize::from(c[2])],
                )
            }
        }
    }

    /// The texel in column `x`, row `y`, as a colour (grey for one channel).
    #[inline]
    pub(super) fn texel(&self, x: usize, y: usize) -> Rgb {
        self.count_read();
        self.texel_at(y * self.width + x)
    }

    /// The texel's scalar: its value, or its colour's luminance.
    #[inline]
    pub(super) fn scalar(&self, x: usize, y: usize) -> f32 {
        match self.channels {
            Channels::Grey => {
                self.count_read();
                self.value(y * self.width + x)
            }
            Channels::Rgb => crate::color::mitsuba_luminance(self.texel(x, y)),
        }
    }
}

impl Drop for Texels {
    fn drop(&mut self) {
        LIVE_TEXEL_BYTES.fetch_sub(self.bytes(), Ordering::Relaxed);
    }
}
