//! A bitmap's texel buffer with the statistics renders ask of it, computed once.
//!
//! A render asks a texture for its mean (the albedo of a textured diffuse surface in the
//! classic view and the albedo layer, a plastic's lobe weights, an emitter's power) at every
//! hit that needs it; summing the texels there made a render cost grow with the texture's
//! size (a 512² texture made a 160 × 120 render 350 times slower, a 2k² one 5700 times). The
//! buffer is immutable, so its mean and largest value are taken when it is made, and every
//! later question is a field read: a lookup reads the few texels its filter weighs, and
//! nothing else, whatever the size.

use super::bitmap::Channels;
use crate::color::Rgb;
use std::sync::atomic::{AtomicU64, Ordering};

/// Bytes of texels held by every buffer alive in the process (each once, however many
/// bitmaps share it): what the memory estimate counts for textures ([`live_texel_bytes`]).
static LIVE_TEXEL_BYTES: AtomicU64 = AtomicU64::new(0);

/// Bytes of texels the process holds in bitmaps now: the textures and environment maps of
/// every scene loaded and not yet dropped.
pub fn live_texel_bytes() -> u64 {
    LIVE_TEXEL_BYTES.load(Ordering::Relaxed)
}

/// Linear texels, row-major from the top row, `channels.count()` values a texel, counted in
/// [`live_texel_bytes`] while they live.
pub(super) struct Texels {
    width: usize,
    height: usize,
    channels: Channels,
    values: Box<[f32]>,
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
    pub(super) fn new(width: usize, height: usize, channels: Channels, values: Vec<f32>) -> Self {
        debug_assert_eq!(values.len(), width * height * channels.count());
        LIVE_TEXEL_BYTES.fetch_add((values.len() * size_of::<f32>()) as u64, Ordering::Relaxed);
        let c = channels.count();
        let texel = |i: usize| match channels {
            Channels::Grey => Rgb::splat(values[i]),
            Channels::Rgb => Rgb::from_slice(&values[c * i..c * i + c]),
        };
        // In f64, in row order: the sum of millions of texels keeps its digits.
        let sum = (0..width * height).fold(glam::DVec3::ZERO, |s, i| s + texel(i).as_dvec3());
        let mean = (sum / (width * height) as f64).as_vec3a();
        let max = values.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        Self {
            width,
            height,
            channels,
            values: values.into_boxed_slice(),
            mean,
            max,
            #[cfg(test)]
            reads: AtomicU64::new(0),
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

    /// All values, row-major (for comparisons and the widening of tiny images, never for a
    /// lookup).
    pub(super) fn values(&self) -> &[f32] {
        &self.values
    }

    /// Counts a lookup's fetch of one texel (tests only).
    #[inline]
    fn count_read(&self) {
        #[cfg(test)]
        self.reads.fetch_add(1, Ordering::Relaxed);
    }

    /// The texel in column `x`, row `y`, as a colour (grey for one channel).
    #[inline]
    pub(super) fn texel(&self, x: usize, y: usize) -> Rgb {
        self.count_read();
        let i = y * self.width + x;
        match self.channels {
            Channels::Grey => Rgb::splat(self.values[i]),
            Channels::Rgb => Rgb::from_slice(&self.values[3 * i..3 * i + 3]),
        }
    }

    /// The texel's scalar: its value, or its colour's luminance.
    #[inline]
    pub(super) fn scalar(&self, x: usize, y: usize) -> f32 {
        match self.channels {
            Channels::Grey => {
                self.count_read();
                self.values[y * self.width + x]
            }
            Channels::Rgb => super::luminance(self.texel(x, y)),
        }
    }
}

impl Drop for Texels {
    fn drop(&mut self) {
        LIVE_TEXEL_BYTES.fetch_sub(
            (self.values.len() * size_of::<f32>()) as u64,
            Ordering::Relaxed,
        );
    }
}
