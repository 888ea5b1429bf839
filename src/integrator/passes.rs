//! Passes: the boundary every integrator renders through, the schedule that decides how many
//! passes run, and the accumulation of their images with an estimate of the remaining error.
//!
//! A render is a sequence of independent **passes**. Pass `i` is a function of the scene, its
//! settings, the seed and `i` only — never of how many passes the run plans, which thread
//! renders what, or what earlier passes produced — and yields one image (plus any named render
//! layers). The image after `N` passes is the mean of the `N` pass images. So passes can be
//! stopped at any time, continued later, and split over machines (`--pass-range`, then
//! `caustic merge`), and the spread of the pass images says how noisy their mean still is.
//!
//! # The error estimate
//!
//! Per pixel and channel, with pass values `x_1 … x_N` and their mean `m`, the accumulator
//! keeps `m` and the sum of squared deviations `M2 = Σ (x_i − m)²` (Welford's update in `f64`;
//! Chan et al.'s formula combines two such pairs exactly, which is what a merge does). Then
//! - the sample variance of one pass is `s² = M2 / (N − 1)`,
//! - the **standard error** of the mean, `se = s / √N = sqrt(M2 / (N (N − 1)))`, is the
//!   expected distance between the `N`-pass image and the image of infinitely many passes
//!   (`--error-image` writes it per pixel and channel);
//! - the image's **relative error estimate** is `sqrt(mean(se²)) / mean(m)` over the pixels,
//!   on luminance, with `se²` the variance of the mean estimated from independent
//!   *replicates* (below). It estimates the relative RMSE `sqrt(mean((a − b)²)) / mean(b)` of the image `a` against
//!   `b`, the expectation of the estimator — *not* against the true image. For an unbiased
//!   estimator the two agree; for a consistent but biased one (photon maps: the density
//!   estimate blurs by its radius) it sees the noise, not the bias. A progressive photon map
//!   whose radius shrinks pass after pass has a bias that falls too, but which this estimate
//!   does not measure; with a fixed-radius k-nearest map (`"photon-mapping"`, where one pass is
//!   a whole render) the bias never falls at all, however small the estimate gets.
//!
//! ## Replicates
//!
//! The passes of one run are not independent samples of one distribution: the progressive
//! integrator stratifies each pixel's camera samples over the passes (quasi-random points), so
//! the mean of `N` passes integrates the variation over a pixel's area far better than `N`
//! independent passes would, and `se` from the spread of the pass images overstates its error
//! (about 2× on the point-light caustic scenes of `tests/until.rs`, where the caustic varies
//! within a pixel). So the passes are dealt into [`REPLICATES`] independent replicates — pass
//! `i` into replicate 0, 1, 1, 0, 0, 1, 1, 0, … ([`replicate_of`]), each with its own randomisation of
//! the stratification ([`index_in_replicate`] is its point) — and the accumulator keeps each
//! replicate's mean luminance `R_r` over its `n_r` passes. The variance of the image's mean is
//! then estimated as for batch means, `Σ_r n_r (R_r − m)² / ((K − 1) N)` over the `K`
//! replicates that have passes, which is unbiased whatever the correlation inside a replicate
//! (and equals `M2 / (N (N − 1))` while every replicate holds at most one pass). With two
//! replicates a pixel's figure has one degree of freedom, but the image's estimate averages it
//! over every pixel. The per-pixel standard error (`--error-image`, the `variance` layer) keeps
//! the spread of the passes, which is smooth per pixel and errs on the safe side.
//!
//! The estimate needs `N ≥ 2`. With few passes it is itself noisy and, for the heavy-tailed
//! distributions of caustic paths (a rare path carries a lot of energy), biased low: most runs
//! of a few passes have not yet seen the rare bright samples that make up much of the
//! variance. `--until` therefore trusts it only from [`MIN_PASSES_FOR_ESTIMATE`] passes on.
//!
//! # The schedule
//!
//! [`run`] renders passes `start, start + 1, …` until the first of: the end of the range, the
//! time budget (a pass is started only if the mean pass time so far says it fits; one in
//! flight at the deadline is dropped), the error target (checked after every pass from
//! [`MIN_PASSES_FOR_ESTIMATE`] on), or a cancellation. The first pass always runs to the end,
//! so a run always has an image; later passes may be dropped mid-way, as an integrator that
//! polls [`PassContext::should_stop`] returns `None`.

use crate::color::{Rgb, sanitize};
use crate::film::{Image, Layer, LayerPixels};
use crate::progress::Progress;
use crate::sampling::mix64;
use crate::scene::{Integrator, RenderSettings};
use rayon::prelude::*;
use serde::Serialize;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Most passes a render may plan (so that a pass index and a count fit every file field).
pub use crate::io::scene::toml::MAX_PASSES;

/// Passes `"whitted"` and `"photon-mapping"` run when neither the command line nor the scene
/// says: one, since one of their passes is a whole render at the scene's samples per pixel and
/// photon counts (more passes average independent whole renders).
pub const DEFAULT_PASSES: u32 = 1;

/// Passes `--until` waits for before it trusts the error estimate. With fewer, the sample
/// variance of heavy-tailed caustic paths is most often an underestimate (the rare bright
/// samples have not yet turned up), and the estimate's own relative spread per pixel is about
/// `sqrt(2 / (N − 1))`: 53 % at 8 passes, against 100 % at 3.
pub const MIN_PASSES_FOR_ESTIMATE: u32 = 8;

/// The passes a render runs when neither the command line nor the scene says: for
/// `"progressive"`, whose pass takes one sample per pixel, the scene's samples per pixel; for
/// the others [`DEFAULT_PASSES`].
pub fn default_passes(settings: &RenderSettings) -> u32 {
    match settings.integrator {
        Integrator::Progressive => settings.samples_per_pixel.max(1),
        Integrator::Whitted | Integrator::PhotonMapping => DEFAULT_PASSES,
    }
}

/// Independent replicates the passes of a run are dealt into (see the module documentation):
/// two, the fewest that estimate a variance, because every replicate more costs the image
/// some of its stratification.
pub const REPLICATES: usize = 2;

/// The replicate pass `index` belongs to: 0, 1, 1, 0, 0, 1, 1, 0, … (the low bit of its Gray
/// code). Each pair of passes `2j, 2j + 1` gives one to each replicate, and in every block of
/// four the two replicates' pass indices have the same sum, so a trend over the passes — the
/// progressive photon map's radius, hence its blur, shrinks pass after pass — falls on both
/// replicates alike instead of showing up as a difference between them.
pub fn replicate_of(index: u32) -> usize {
    ((index ^ (index >> 1)) & 1) as usize
}

/// Where pass `index` stands within its replicate: the index of its point in the
/// replicate's stratified sequence.
pub fn index_in_replicate(index: u32) -> u32 {
    index / REPLICATES as u32
}

/// Passes of `range` in each replicate.
pub fn replicate_passes(range: std::ops::Range<u32>) -> [u64; REPLICATES] {
    // Passes below `end` in each replicate: two of each in every whole block of four, then
    // the pattern 0, 1, 1 of a block's start.
    let below = |end: u32| -> [u64; REPLICATES] {
        let blocks = u64::from(end / 4) * 2;
        let (a, b) = match end % 4 {
            0 => (0, 0),
            1 => (1, 0),
            2 => (1, 1),
            _ => (1, 2),
        };
        [blocks + a, blocks + b]
    };
    let (hi, lo) = (below(range.end), below(range.start.min(range.end)));
    [hi[0] - lo[0], hi[1] - lo[1]]
}

/// The seed of pass `index` of a render seeded by `seed`: `seed` itself for pass 0 (so that a
/// one-pass render is the render the seed always gave), a strong mix of both otherwise.
pub fn pass_seed(seed: u64, index: u32) -> u64 {
    if index == 0 {
        seed
    } else {
        mix64(seed ^ mix64(u64::from(index).wrapping_add(0x243f_6a88_85a3_08d3)))
    }
}

/// Wall-clock time of each phase, in milliseconds.
#[derive(Clone, Debug, Default, Serialize)]
pub struct PhaseTimes {
    /// Tracing photons from the lights.
    pub photon_tracing_ms: f64,
    /// Building the kd-tree and illumination maps.
    pub tree_build_ms: f64,
    /// Tracing camera rays.
    pub camera_pass_ms: f64,
    /// Everything, from the first photon to the last pixel.
    pub total_ms: f64,
}

impl PhaseTimes {
    fn add(&mut self, other: &PhaseTimes) {
        self.photon_tracing_ms += other.photon_tracing_ms;
        self.tree_build_ms += other.tree_build_ms;
        self.camera_pass_ms += other.camera_pass_ms;
        self.total_ms += other.total_ms;
    }
}

/// What a render (or a pass of one) reports besides its image.
#[derive(Clone, Debug, Default, Serialize)]
pub struct RenderStats {
    /// Photons emitted by all lights.
    pub photons_emitted: u64,
    /// Photons stored in the caustic map.
    pub photons_stored: u64,
    /// Photons stored in the global map (physically based mode with the global map on).
    pub global_photons_stored: u64,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Samples per pixel (of one pass).
    pub samples_per_pixel: u32,
    /// Threads used.
    pub threads: usize,
    /// Rays the camera pass traced: primary, shadow, reflected, refracted and gather rays.
    pub camera_rays: u64,
    /// Bytes a caustic-map photon costs (record, position and tree), if any were stored.
    pub bytes_per_photon: Option<f64>,
    /// Progressive mode: passes rendered.
    pub passes: Option<u32>,
    /// Progressive mode: the first pass's caustic radius (world units).
    pub initial_radius: Option<f32>,
    /// Progressive mode: the last pass's caustic radius (world units).
    pub radius: Option<f32>,
    /// Phase timings.
    pub times: PhaseTimes,
}

impl RenderStats {
    /// Adds the counts and times of another pass (sizes and thread counts are kept).
    pub fn add(&mut self, pass: &RenderStats) {
        self.photons_emitted += pass.photons_emitted;
        self.photons_stored += pass.photons_stored;
        self.global_photons_stored += pass.global_photons_stored;
        self.camera_rays += pass.camera_rays;
        self.width = pass.width;
        self.height = pass.height;
        self.samples_per_pixel = pass.samples_per_pixel;
        self.threads = pass.threads;
        self.bytes_per_photon = pass.bytes_per_photon.or(self.bytes_per_photon);
        if let Some(n) = pass.passes {
            self.passes = Some(self.passes.unwrap_or(0) + n);
        }
        self.initial_radius = self.initial_radius.or(pass.initial_radius);
        self.radius = pass.radius.or(self.radius);
        self.times.add(&pass.times);
    }
}

/// One finished pass.
#[derive(Clone, Debug)]
pub struct PassImage {
    /// The pass's image: finite, non-negative linear values.
    pub image: Image,
    /// Named render layers of the same size (the same names every pass).
    pub layers: Vec<Layer>,
    /// The radius of the pass's caustic estimate in world units, if it has one: for a
    /// progressive photon map the radius `r_i` of this pass; for a k-nearest estimate the
    /// largest radius it may gather over.
    pub radius: Option<f32>,
    /// Counts and timings of the pass.
    pub stats: RenderStats,
}

/// What a pass may look at while it renders.
pub struct PassContext<'a> {
    /// Where its phases report progress.
    pub progress: &'a Progress,
    cancel: Option<&'a AtomicBool>,
    deadline: Option<Instant>,
    droppable: bool,
}

impl<'a> PassContext<'a> {
    /// A context that never asks the pass to stop.
    pub fn new(progress: &'a Progress) -> Self {
        Self {
            progress,
            cancel: None,
            deadline: None,
            droppable: false,
        }
    }

    /// Whether the pass should give up now (and return `None`): the render was cancelled or
    /// is past its time budget, and this pass is not the first (which always completes).
    /// Cheap enough to ask once per image tile.
    pub fn should_stop(&self) -> bool {
        self.droppable
            && (self.cancel.is_some_and(|c| c.load(Ordering::Relaxed))
                || self.deadline.is_some_and(|d| Instant::now() >= d))
    }
}

/// The boundary an integrator renders passes through.
///
/// Contract:
/// - `render_pass(i, ..)` depends on the scene and settings the renderer was made from, the
///   seed, and `i` only (use [`pass_seed`] or the seed and `i` directly for every random
///   stream); it must not depend on the thread count, on earlier calls, or on how many passes
///   the run plans. Passes may be asked for in any order and any subset (`--pass-range`).
/// - It returns `None` only after [`PassContext::should_stop`] said so (the pass is dropped);
///   otherwise an image of the scene's size with finite values, and every pass the same
///   layers.
/// - Per-pass figures that vary with `i` (the radius of a progressive photon map) are reported
///   in [`PassImage::radius`].
///
/// `&mut self` lets a renderer keep buffers from pass to pass; what it keeps must not change
/// any pass's result.
pub trait PassRenderer {
    /// Renders pass `index`, or gives up when `context` says to stop.
    fn render_pass(&mut self, index: u32, context: &PassContext<'_>) -> Option<PassImage>;
}

/// The running mean and spread of pass images, per pixel.
#[derive(Clone, Debug)]
pub struct Accumulator {
    width: u32,
    height: u32,
    passes: u64,
    /// Running mean of R, G, B and luminance.
    mean: Vec<[f64; 4]>,
    /// Sums of squared deviations from the mean of R, G, B and luminance.
    m2: Vec<[f64; 4]>,
    /// Passes in each replicate.
    replicate_passes: [u64; REPLICATES],
    /// Per pixel, each replicate's running mean of luminance.
    replicate_mean: Vec<[f64; REPLICATES]>,
    layers: Vec<LayerMean>,
}

#[derive(Clone, Debug)]
struct LayerMean {
    name: String,
    channels: usize,
    mean: Vec<f64>,
}

/// The statistics of a run of passes in the single-precision form a file keeps: what a part
/// of a render carries so that parts can be merged into the image of the whole run, with its
/// standard error.
#[derive(Clone, Debug, PartialEq)]
pub struct PassStatistics {
    /// Passes summarised.
    pub passes: u64,
    /// Mean of the pass images.
    pub mean: Image,
    /// What the mean's single precision leaves out: `mean + mean_residual`, summed in `f64`,
    /// is the mean to about 1e-14 of its value. Without it, the deviations between part
    /// means that a merge adds to the squared deviations would carry the means' rounding
    /// (1e-7 of the value): a large error in the spread of a pixel whose passes nearly agree.
    pub mean_residual: Vec<Rgb>,
    /// Per pixel, the sum of squared deviations of the pass images' R, G and B from their
    /// mean.
    pub sqdev: Vec<Rgb>,
    /// The same for luminance.
    pub sqdev_luminance: Vec<f32>,
    /// Passes in each replicate ([`replicate_passes`] of the pass range).
    pub replicate_passes: [u64; REPLICATES],
    /// Per pixel, each replicate's mean luminance less the mean luminance of all the passes
    /// (0 for a replicate without passes): small numbers, which single precision keeps to
    /// about 1e-7 of the spread rather than of the value.
    pub replicate_deviation: Vec<[f32; REPLICATES]>,
    /// Mean of each render layer.
    pub layers: Vec<Layer>,
}

/// Why statistics could not be combined.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum AccumulateError {
    /// Image sizes differ.
    #[error("the images are {0}x{1} and {2}x{3}")]
    Size(u32, u32, u32, u32),
    /// Layer names or kinds differ.
    #[error("the render layers differ ({0} against {1})")]
    Layers(String, String),
    /// A buffer's length does not match the image size.
    #[error("a layer or statistics buffer has {0} values, not {1}")]
    Length(usize, usize),
}

fn describe_layers(layers: &[(String, usize)]) -> String {
    if layers.is_empty() {
        return "none".into();
    }
    layers
        .iter()
        .map(|(n, c)| format!("{n}{}", if *c == 1 { ".Y" } else { ".RGB" }))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Accumulator {
    /// An empty accumulator for images of `width × height` with the given layers (names and
    /// channel counts).
    pub fn new(width: u32, height: u32, layers: &[(String, usize)]) -> Self {
        let n = width as usize * height as usize;
        Self {
            width,
            height,
            passes: 0,
            mean: vec![[0.0; 4]; n],
            m2: vec![[0.0; 4]; n],
            replicate_passes: [0; REPLICATES],
            replicate_mean: vec![[0.0; REPLICATES]; n],
            layers: layers
                .iter()
                .map(|(name, channels)| LayerMean {
                    name: name.clone(),
                    channels: *channels,
                    mean: vec![0.0; n * channels],
                })
                .collect(),
        }
    }

    /// An empty accumulator shaped like `pass`.
    pub fn like(pass: &PassImage) -> Self {
        Self::new(
            pass.image.width,
            pass.image.height,
            &layer_shapes(&pass.layers),
        )
    }

    /// Image width.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Image height.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Passes accumulated.
    pub fn passes(&self) -> u64 {
        self.passes
    }

    /// Names and channel counts of the layers.
    pub fn layer_shapes(&self) -> Vec<(String, usize)> {
        self.layers
            .iter()
            .map(|l| (l.name.clone(), l.channels))
            .collect()
    }

    /// Checks size and layers (in any order) against another image's.
    fn check(
        &self,
        width: u32,
        height: u32,
        layers: &[(String, usize)],
    ) -> Result<(), AccumulateError> {
        if (width, height) != (self.width, self.height) {
            return Err(AccumulateError::Size(
                self.width,
                self.height,
                width,
                height,
            ));
        }
        let mut ours = self.layer_shapes();
        let mut theirs = layers.to_vec();
        ours.sort();
        theirs.sort();
        if ours != theirs {
            return Err(AccumulateError::Layers(
                describe_layers(&ours),
                describe_layers(layers),
            ));
        }
        Ok(())
    }

    /// Adds the image of pass `index` (Welford's update, per pixel, in `f64`). Non-finite
    /// values, which a pass must not produce, count as 0.
    pub fn add(&mut self, index: u32, pass: &PassImage) -> Result<(), AccumulateError> {
        self.check(
            pass.image.width,
            pass.image.height,
            &layer_shapes(&pass.layers),
        )?;
        let pixels = self.mean.len();
        if let Some(bad) = pass.layers.iter().find(|l| l.pixels.len() != pixels) {
            return Err(AccumulateError::Length(bad.pixels.len(), pixels));
        }
        self.passes += 1;
        let n = self.passes as f64;
        let r = replicate_of(index);
        self.replicate_passes[r] += 1;
        let nr = self.replicate_passes[r] as f64;
        self.mean
            .par_iter_mut()
            .zip(self.m2.par_iter_mut())
            .zip(self.replicate_mean.par_iter_mut())
            .zip(pass.image.pixels.par_iter())
            .for_each(|(((mean, m2), replicate), &p)| {
                let p = sanitize(p);
                let rgb = [p.x as f64, p.y as f64, p.z as f64];
                let x = [rgb[0], rgb[1], rgb[2], luminance64(rgb)];
                for c in 0..4 {
                    let delta = x[c] - mean[c];
                    mean[c] += delta / n;
                    m2[c] += delta * (x[c] - mean[c]);
                }
                replicate[r] += (x[3] - replicate[r]) / nr;
            });
        for sum in &mut self.layers {
            let layer = named(&pass.layers, &sum.name);
            let values = layer_values(&layer.pixels);
            sum.mean
                .par_iter_mut()
                .zip(values.par_iter())
                .for_each(|(mean, &x)| {
                    let x = if x.is_finite() { x as f64 } else { 0.0 };
                    *mean += (x - *mean) / n;
                });
        }
        Ok(())
    }

    /// Adds the statistics of another run of passes, disjoint from those accumulated (Chan,
    /// Golub and LeVeque's pairwise formula: exact up to rounding, in any order).
    pub fn combine(&mut self, other: &PassStatistics) -> Result<(), AccumulateError> {
        self.check(
            other.mean.width,
            other.mean.height,
            &layer_shapes(&other.layers),
        )?;
        let pixels = self.mean.len();
        for len in [
            other.mean_residual.len(),
            other.sqdev.len(),
            other.sqdev_luminance.len(),
            other.replicate_deviation.len(),
            other.mean.pixels.len(),
        ]
        .into_iter()
        .chain(other.layers.iter().map(|l| l.pixels.len()))
        {
            if len != pixels {
                return Err(AccumulateError::Length(len, pixels));
            }
        }
        if other.passes == 0 {
            return Ok(());
        }
        let (na, nb) = (self.passes as f64, other.passes as f64);
        let n = na + nb;
        self.passes += other.passes;
        // Each replicate's share of its combined passes that `other` brings.
        let weights: [f64; REPLICATES] = std::array::from_fn(|r| {
            let total = self.replicate_passes[r] + other.replicate_passes[r];
            if total == 0 {
                0.0
            } else {
                other.replicate_passes[r] as f64 / total as f64
            }
        });
        for (ours, theirs) in self.replicate_passes.iter_mut().zip(other.replicate_passes) {
            *ours += theirs;
        }
        self.mean
            .par_iter_mut()
            .zip(self.m2.par_iter_mut())
            .zip(self.replicate_mean.par_iter_mut())
            .zip(
                other
                    .mean
                    .pixels
                    .par_iter()
                    .zip(other.mean_residual.par_iter()),
            )
            .zip(
                other
                    .sqdev
                    .par_iter()
                    .zip(other.sqdev_luminance.par_iter())
                    .zip(other.replicate_deviation.par_iter()),
            )
            .for_each(
                |((((mean, m2), replicate), (&pm, &pr)), ((&ps, &psy), deviation))| {
                    let rgb = [
                        pm.x as f64 + pr.x as f64,
                        pm.y as f64 + pr.y as f64,
                        pm.z as f64 + pr.z as f64,
                    ];
                    let xm = [rgb[0], rgb[1], rgb[2], luminance64(rgb)];
                    let xs = [ps.x as f64, ps.y as f64, ps.z as f64, psy as f64];
                    for c in 0..4 {
                        let delta = xm[c] - mean[c];
                        mean[c] += delta * (nb / n);
                        m2[c] += xs[c] + delta * delta * (na * nb / n);
                    }
                    for r in 0..REPLICATES {
                        let theirs = xm[3] + deviation[r] as f64;
                        replicate[r] += (theirs - replicate[r]) * weights[r];
                    }
                },
            );
        for sum in &mut self.layers {
            let layer = named(&other.layers, &sum.name);
            let values = layer_values(&layer.pixels);
            sum.mean
                .par_iter_mut()
                .zip(values.par_iter())
                .for_each(|(mean, &x)| *mean += (x as f64 - *mean) * (nb / n));
        }
        Ok(())
    }

    /// The mean of the passes: the rendered image.
    pub fn image(&self) -> Image {
        Image {
            width: self.width,
            height: self.height,
            pixels: self
                .mean
                .iter()
                .map(|m| Rgb::new(m[0] as f32, m[1] as f32, m[2] as f32))
                .collect(),
        }
    }

    /// The mean of each render layer.
    pub fn layers(&self) -> Vec<Layer> {
        self.layers
            .iter()
            .map(|l| Layer {
                name: l.name.clone(),
                pixels: match l.channels {
                    1 => LayerPixels::Y(l.mean.iter().map(|&v| v as f32).collect()),
                    _ => LayerPixels::Rgb(
                        l.mean
                            .chunks_exact(3)
                            .map(|c| Rgb::new(c[0] as f32, c[1] as f32, c[2] as f32))
                            .collect(),
                    ),
                },
            })
            .collect()
    }

    /// The `variance` render layer: each pixel's variance of the mean over the passes (the
    /// standard error squared); zero with a single pass, which has no spread.
    pub fn variance_layer(&self) -> Layer {
        let pixels = match self.standard_error() {
            Some(se) => se.pixels.iter().map(|e| *e * *e).collect(),
            None => vec![Rgb::ZERO; self.mean.len()],
        };
        Layer {
            name: crate::film::LayerKind::Variance.name().to_string(),
            pixels: LayerPixels::Rgb(pixels),
        }
    }

    /// Per pixel and channel, the standard error of the mean, `sqrt(M2 / (N (N − 1)))`; `None`
    /// with fewer than two passes.
    pub fn standard_error(&self) -> Option<Image> {
        if self.passes < 2 {
            return None;
        }
        let n = self.passes as f64;
        let scale = 1.0 / (n * (n - 1.0));
        Some(Image {
            width: self.width,
            height: self.height,
            pixels: self
                .m2
                .iter()
                .map(|m| {
                    let se = |v: f64| (v.max(0.0) * scale).sqrt() as f32;
                    Rgb::new(se(m[0]), se(m[1]), se(m[2]))
                })
                .collect(),
        })
    }

    /// The image's estimated relative error, `sqrt(mean(se²)) / mean(m)` on luminance over the
    /// pixels `mask` leaves in (`true` leaves a pixel out; `None`: every pixel). `None` with
    /// fewer than two passes, or when the image is black but not noiseless. See the module
    /// documentation for what it estimates.
    pub fn relative_error(&self, mask: Option<&[bool]>) -> Option<f64> {
        if self.passes < 2 {
            return None;
        }
        let n = self.passes as f64;
        let replicates = self.replicate_passes.iter().filter(|&&c| c > 0).count();
        let (mut var, mut mean, mut count) = (0.0f64, 0.0f64, 0usize);
        for (i, (m, m2)) in self.mean.iter().zip(&self.m2).enumerate() {
            if mask.is_some_and(|mask| mask.get(i).copied().unwrap_or(false)) {
                continue;
            }
            var += if replicates >= 2 {
                // Batch means over the replicates (module documentation).
                let r = &self.replicate_mean[i];
                let spread: f64 = (0..REPLICATES)
                    .map(|k| self.replicate_passes[k] as f64 * (r[k] - m[3]).powi(2))
                    .sum();
                spread / ((replicates as f64 - 1.0) * n)
            } else {
                // Every pass in one replicate (a part of one pass in every other): the
                // spread of the passes, as for independent passes.
                m2[3].max(0.0) / (n * (n - 1.0))
            };
            mean += m[3];
            count += 1;
        }
        if count == 0 {
            return None;
        }
        let rmse = (var / count as f64).sqrt();
        let mean = mean / count as f64;
        if mean > 0.0 {
            Some(rmse / mean)
        } else if rmse == 0.0 {
            Some(0.0)
        } else {
            None
        }
    }

    /// The statistics in the single-precision form a part file keeps.
    pub fn statistics(&self) -> PassStatistics {
        PassStatistics {
            passes: self.passes,
            mean: self.image(),
            mean_residual: self
                .mean
                .iter()
                .map(|m| {
                    let lo = |v: f64| (v - v as f32 as f64) as f32;
                    Rgb::new(lo(m[0]), lo(m[1]), lo(m[2]))
                })
                .collect(),
            sqdev: self
                .m2
                .iter()
                .map(|m| Rgb::new(m[0] as f32, m[1] as f32, m[2] as f32))
                .collect(),
            sqdev_luminance: self.m2.iter().map(|m| m[3] as f32).collect(),
            replicate_passes: self.replicate_passes,
            replicate_deviation: self
                .replicate_mean
                .iter()
                .zip(&self.mean)
                .map(|(r, m)| {
                    std::array::from_fn(|k| {
                        if self.replicate_passes[k] > 0 {
                            (r[k] - m[3]) as f32
                        } else {
                            0.0
                        }
                    })
                })
                .collect(),
            layers: self.layers(),
        }
    }
}

/// Rec. 709 luminance in double precision, with the weights of [`luminance`]: the mean of
/// the luminances is the luminance of the means, so a merge can derive it.
#[inline]
fn luminance64(rgb: [f64; 3]) -> f64 {
    0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]
}

/// The layer named `name` (which [`Accumulator::check`] has made sure is there).
fn named<'a>(layers: &'a [Layer], name: &str) -> &'a Layer {
    layers
        .iter()
        .find(|l| l.name == name)
        .expect("layers checked")
}

fn layer_shapes(layers: &[Layer]) -> Vec<(String, usize)> {
    layers
        .iter()
        .map(|l| (l.name.clone(), l.pixels.channels()))
        .collect()
}

/// A layer's values, channel after channel within each pixel.
fn layer_values(pixels: &LayerPixels) -> std::borrow::Cow<'_, [f32]> {
    match pixels {
        LayerPixels::Y(v) => std::borrow::Cow::Borrowed(v),
        LayerPixels::Rgb(v) => {
            std::borrow::Cow::Owned(v.iter().flat_map(|p| p.to_array()).collect())
        }
    }
}

/// When a run of passes stops.
#[derive(Clone, Debug)]
pub struct Schedule {
    /// The first pass to render.
    pub start: u32,
    /// One past the last pass to render; `None`: no limit (a time budget or error target, or
    /// a cancellation, ends the run).
    pub end: Option<u32>,
    /// Time budget: passes are started only while they fit.
    pub time: Option<Duration>,
    /// Error target: stop once the relative error estimate is at most this.
    pub until: Option<f64>,
    /// Passes before the error target is trusted.
    pub min_passes: u32,
    /// Set from anywhere (another thread, a signal handler) to stop after the pass in flight,
    /// or during it from the second pass on.
    pub cancel: Option<Arc<AtomicBool>>,
}

impl Schedule {
    /// Exactly the passes `range`.
    pub fn range(range: std::ops::Range<u32>) -> Self {
        Self {
            start: range.start,
            end: Some(range.end),
            time: None,
            until: None,
            min_passes: MIN_PASSES_FOR_ESTIMATE,
            cancel: None,
        }
    }

    fn cancelled(&self) -> bool {
        self.cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
    }
}

/// Why a run of passes ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopReason {
    /// Every pass of the range was rendered.
    Completed,
    /// The next pass would not have fitted into the time budget (or did not, and was dropped).
    Time,
    /// The error estimate reached the target.
    ErrorTarget,
    /// Cancelled (Ctrl-C, a signal, the library's flag).
    Interrupted,
}

/// What [`run`] tells its observer after each pass.
pub struct PassUpdate<'a> {
    /// Everything accumulated so far.
    pub accumulator: &'a Accumulator,
    /// The passes accumulated so far: `start .. start + accumulator.passes()`.
    pub range: std::ops::Range<u32>,
    /// The pass just finished.
    pub pass: &'a PassImage,
    /// Its wall-clock time in milliseconds.
    pub pass_ms: f64,
    /// Time since the run started.
    pub elapsed: Duration,
    /// The relative error estimate now (from two passes on).
    pub error_estimate: Option<f64>,
}

/// A finished run of passes.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    /// The accumulated passes.
    pub accumulator: Accumulator,
    /// The passes rendered: `start .. start + accumulator.passes()`.
    pub range: std::ops::Range<u32>,
    /// Why the run ended.
    pub stop: StopReason,
    /// The radius the last pass reported.
    pub radius: Option<f32>,
    /// Counts and phase times summed over the passes.
    pub stats: RenderStats,
    /// Wall-clock time of each pass, in milliseconds.
    pub pass_ms: Vec<f64>,
    /// Wall-clock time of the whole run, in milliseconds.
    pub total_ms: f64,
}

impl RunOutcome {
    /// The relative error estimate over all pixels.
    pub fn error_estimate(&self) -> Option<f64> {
        self.accumulator.relative_error(None)
    }
}

/// Why a run produced nothing.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The renderer dropped its first pass although it was not asked to stop.
    #[error("the integrator returned no image for pass {0}")]
    NoFirstPass(u32),
    /// A pass did not fit the others.
    #[error("pass {index}: {source}")]
    Pass {
        /// The pass.
        index: u32,
        /// What did not fit.
        source: AccumulateError,
    },
}

/// Renders passes by `schedule`, calling `on_pass` after each one. See the module
/// documentation for the order of the stopping rules.
pub fn run(
    renderer: &mut dyn PassRenderer,
    schedule: &Schedule,
    progress: &Progress,
    on_pass: &mut dyn FnMut(&PassUpdate<'_>),
) -> Result<RunOutcome, RunError> {
    let start = Instant::now();
    let deadline = schedule.time.map(|t| start + t);
    let planned = schedule
        .end
        .map(|e| u64::from(e.saturating_sub(schedule.start)));
    let bar = progress.passes(planned);
    let mut accumulator: Option<Accumulator> = None;
    let mut stats = RenderStats::default();
    let mut pass_ms = Vec::new();
    let mut radius = None;
    let mut index = schedule.start;
    let stop = loop {
        if schedule.end.is_some_and(|end| index >= end) || index >= MAX_PASSES {
            break StopReason::Completed;
        }
        let done = pass_ms.len();
        if done > 0 {
            if schedule.cancelled() {
                break StopReason::Interrupted;
            }
            if let Some(budget) = schedule.time {
                let mean = pass_ms.iter().sum::<f64>() / done as f64;
                if start.elapsed().as_secs_f64() * 1e3 + mean > budget.as_secs_f64() * 1e3 {
                    break StopReason::Time;
                }
            }
        }
        let context = PassContext {
            progress,
            cancel: schedule.cancel.as_deref(),
            deadline,
            droppable: done > 0,
        };
        let pass_start = Instant::now();
        let Some(pass) = renderer.render_pass(index, &context) else {
            if done == 0 {
                return Err(RunError::NoFirstPass(index));
            }
            break if schedule.cancelled() {
                StopReason::Interrupted
            } else {
                StopReason::Time
            };
        };
        let ms = pass_start.elapsed().as_secs_f64() * 1e3;
        let acc = accumulator.get_or_insert_with(|| Accumulator::like(&pass));
        acc.add(index, &pass)
            .map_err(|source| RunError::Pass { index, source })?;
        pass_ms.push(ms);
        stats.add(&pass.stats);
        radius = pass.radius;
        let error_estimate = acc.relative_error(None);
        bar.inc(1);
        if let Some(e) = error_estimate {
            bar.set_message(format!("error {:.2} %", 100.0 * e));
        }
        on_pass(&PassUpdate {
            accumulator: acc,
            range: schedule.start..index + 1,
            pass: &pass,
            pass_ms: ms,
            elapsed: start.elapsed(),
            error_estimate,
        });
        index += 1;
        if let (Some(target), Some(e)) = (schedule.until, error_estimate)
            && acc.passes() >= u64::from(schedule.min_passes.max(2))
            && e <= target
        {
            break StopReason::ErrorTarget;
        }
    };
    bar.finish();
    let accumulator = accumulator.ok_or(RunError::NoFirstPass(schedule.start))?;
    let total_ms = start.elapsed().as_secs_f64() * 1e3;
    stats.times.total_ms = total_ms;
    Ok(RunOutcome {
        range: schedule.start..schedule.start + accumulator.passes() as u32,
        accumulator,
        stop,
        radius,
        stats,
        pass_ms,
        total_ms,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::luminance;

    /// Pass images of a known distribution: pixel `p`'s value in pass `i` is
    /// `truth[p] + sigma · g(i, p)` with `g` standard normal, from its own stream per pass.
    struct Gaussian {
        width: u32,
        height: u32,
        truth: Vec<f32>,
        sigma: f32,
        seed: u64,
    }

    impl Gaussian {
        fn new(width: u32, height: u32, sigma: f32) -> Self {
            let truth = (0..width * height)
                .map(|p| 0.5 + (p % 7) as f32 * 0.25)
                .collect();
            Self {
                width,
                height,
                truth,
                sigma,
                seed: 3,
            }
        }
    }

    fn normal(rng: &mut crate::sampling::Rng) -> f32 {
        // Box–Muller.
        let u = 1.0 - rng.next_f32();
        let v = rng.next_f32();
        (-2.0 * u.ln()).sqrt() * (std::f32::consts::TAU * v).cos()
    }

    impl PassRenderer for Gaussian {
        fn render_pass(&mut self, index: u32, _: &PassContext<'_>) -> Option<PassImage> {
            let mut rng = crate::sampling::Rng::for_item(pass_seed(self.seed, index), 9, 0);
            let pixels = self
                .truth
                .iter()
                .map(|&t| Rgb::splat(t + self.sigma * normal(&mut rng)))
                .collect();
            let depth = (0..self.width * self.height)
                .map(|p| p as f32 + index as f32)
                .collect();
            Some(PassImage {
                image: Image {
                    width: self.width,
                    height: self.height,
                    pixels,
                },
                layers: vec![Layer {
                    name: "depth".into(),
                    pixels: LayerPixels::Y(depth),
                }],
                radius: Some(1.0 / (index + 1) as f32),
                stats: RenderStats::default(),
            })
        }
    }

    fn run_range(renderer: &mut dyn PassRenderer, range: std::ops::Range<u32>) -> RunOutcome {
        run(
            renderer,
            &Schedule::range(range),
            &Progress::hidden(),
            &mut |_| {},
        )
        .unwrap()
    }

    #[test]
    fn welford_agrees_with_the_two_pass_formulas() {
        let mut g = Gaussian::new(4, 3, 0.3);
        let passes: Vec<PassImage> = (0..9)
            .map(|i| {
                g.render_pass(i, &PassContext::new(&Progress::hidden()))
                    .unwrap()
            })
            .collect();
        let out = run_range(&mut g, 0..9);
        let acc = &out.accumulator;
        let n = passes.len() as f64;
        for p in 0..12 {
            let xs: Vec<f64> = passes.iter().map(|x| x.image.pixels[p].x as f64).collect();
            let mean = xs.iter().sum::<f64>() / n;
            let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
            assert!((acc.image().pixels[p].x as f64 - mean).abs() < 1e-6);
            let se = acc.standard_error().unwrap().pixels[p].x as f64;
            assert!(
                (se - (var / n).sqrt()).abs() < 1e-6,
                "{se} {}",
                (var / n).sqrt()
            );
            let depth: f64 = (0..9).map(|i| p as f64 + i as f64).sum::<f64>() / n;
            let LayerPixels::Y(d) = &acc.layers()[0].pixels else {
                panic!("depth is a Y layer")
            };
            assert!((d[p] as f64 - depth).abs() < 1e-5);
        }
        assert_eq!(out.radius, Some(1.0 / 9.0));
        assert_eq!(out.range, 0..9);
    }

    #[test]
    fn combining_runs_equals_one_run() {
        let mut g = Gaussian::new(5, 4, 0.2);
        let whole = run_range(&mut g, 0..10).accumulator;
        for cuts in [
            vec![0, 10],
            vec![0, 1, 10],
            vec![0, 3, 7, 10],
            vec![0, 5, 6, 9, 10],
        ] {
            // The parts in reverse order: the combination must not depend on it.
            let mut parts: Vec<PassStatistics> = cuts
                .windows(2)
                .map(|w| run_range(&mut g, w[0]..w[1]).accumulator.statistics())
                .collect();
            parts.reverse();
            let mut merged = Accumulator::new(5, 4, &[("depth".into(), 1)]);
            for part in &parts {
                merged.combine(part).unwrap();
            }
            assert_eq!(merged.passes(), 10);
            let (a, b) = (merged.image(), whole.image());
            let (sa, sb) = (
                merged.standard_error().unwrap(),
                whole.standard_error().unwrap(),
            );
            for p in 0..20 {
                let close = |x: f32, y: f32| (x - y).abs() <= 1e-6 * y.abs().max(1e-3);
                assert!(close(a.pixels[p].x, b.pixels[p].x), "{cuts:?} pixel {p}");
                assert!(close(sa.pixels[p].y, sb.pixels[p].y), "{cuts:?} pixel {p}");
            }
            let (ea, eb) = (
                merged.relative_error(None).unwrap(),
                whole.relative_error(None).unwrap(),
            );
            assert!((ea - eb).abs() <= 1e-6 * eb, "{ea} {eb}");
        }
    }

    /// On pass images of known spread, the estimate is the true relative RMSE of the mean
    /// against the truth: `sigma / sqrt(N) / mean(truth)`, and the measured one agrees.
    #[test]
    fn the_estimate_tracks_the_known_error() {
        let sigma = 0.4;
        let mut g = Gaussian::new(32, 32, sigma);
        let mean_truth = g.truth.iter().map(|&t| t as f64).sum::<f64>() / 1024.0;
        for n in [4u32, 16, 64] {
            let out = run_range(&mut g, 0..n);
            let expected = sigma as f64 / (n as f64).sqrt() / mean_truth;
            let estimate = out.error_estimate().unwrap();
            let image = out.accumulator.image();
            let true_error = (image
                .pixels
                .iter()
                .zip(&g.truth)
                .map(|(a, &t)| (luminance(*a) as f64 - t as f64).powi(2))
                .sum::<f64>()
                / 1024.0)
                .sqrt()
                / mean_truth;
            // 1024 pixels, two replicates: the estimate's own spread is about sqrt(2 / 1024).
            assert!(
                (estimate / expected - 1.0).abs() < 0.2,
                "N {n}: {estimate} vs {expected}"
            );
            assert!(
                (true_error / expected - 1.0).abs() < 0.15,
                "N {n}: {true_error} vs {expected}"
            );
        }
    }

    /// Passes stratified over a pixel as the progressive integrator's camera samples are:
    /// pass `i` looks at point `index_in_replicate(i)` of a base-2 radical inverse rotated per
    /// pixel and replicate, through a pixel half dark and half bright (an edge). The mean of
    /// such passes converges far faster than their spread says.
    struct Stratified {
        width: u32,
        height: u32,
    }

    impl Stratified {
        fn value(&self, pixel: u32, index: u32) -> f32 {
            let replicate = replicate_of(index) as u64;
            let mut rotation =
                crate::sampling::Rng::for_item(11, 3, u64::from(pixel) ^ (replicate << 48));
            let u = crate::sampling::radical_inverse_2(index_in_replicate(index));
            let u = (u + rotation.next_f32()).fract();
            // The edge sits at a different place in every pixel; the truth is 2 (1 − e).
            let edge = 0.2 + 0.6 * (pixel % 13) as f32 / 12.0;
            if u < edge { 0.0 } else { 2.0 }
        }
    }

    impl PassRenderer for Stratified {
        fn render_pass(&mut self, index: u32, _: &PassContext<'_>) -> Option<PassImage> {
            let pixels = (0..self.width * self.height)
                .map(|p| Rgb::splat(self.value(p, index)))
                .collect();
            Some(PassImage {
                image: Image {
                    width: self.width,
                    height: self.height,
                    pixels,
                },
                layers: vec![],
                radius: None,
                stats: RenderStats::default(),
            })
        }
    }

    /// On stratified passes the estimate from the replicates tracks the true error of the
    /// mean (here 3 to 10 times below what the spread of the passes would say).
    #[test]
    fn the_estimate_tracks_the_error_of_stratified_passes() {
        let mut s = Stratified {
            width: 32,
            height: 32,
        };
        let truth: Vec<f64> = (0..1024)
            .map(|p| {
                let edge = 0.2 + 0.6 * (p % 13) as f64 / 12.0;
                2.0 * (1.0 - edge)
            })
            .collect();
        let mean_truth = truth.iter().sum::<f64>() / 1024.0;
        for n in [8u32, 32, 128] {
            let out = run_range(&mut s, 0..n);
            let acc = &out.accumulator;
            let estimate = acc.relative_error(None).unwrap();
            let image = acc.image();
            let true_error = (image
                .pixels
                .iter()
                .zip(&truth)
                .map(|(a, &t)| (a.x as f64 - t).powi(2))
                .sum::<f64>()
                / 1024.0)
                .sqrt()
                / mean_truth;
            // What the spread of the passes says, as if they were independent.
            let spread = {
                let se = acc.standard_error().unwrap();
                (se.pixels.iter().map(|e| (e.x as f64).powi(2)).sum::<f64>() / 1024.0).sqrt()
                    / mean_truth
            };
            assert!(spread > 2.0 * true_error, "N {n}: {spread} vs {true_error}");
            assert!(
                (0.75..=1.33).contains(&(estimate / true_error)),
                "N {n}: estimate {estimate}, true error {true_error}"
            );
        }
    }

    #[test]
    fn replicate_passes_count_each_replicates_indices() {
        for start in 0..7u32 {
            for end in start..12 {
                let counts = replicate_passes(start..end);
                for (r, &c) in counts.iter().enumerate() {
                    let expected = (start..end).filter(|&i| replicate_of(i) == r).count();
                    assert_eq!(c, expected as u64, "{start}..{end} replicate {r}");
                }
            }
        }
    }

    #[test]
    fn until_stops_at_the_target_and_not_before_the_minimum() {
        let sigma = 0.4;
        let mut g = Gaussian::new(32, 32, sigma);
        let mean_truth = g.truth.iter().map(|&t| t as f64).sum::<f64>() / 1024.0;
        let target = 0.02;
        let schedule = Schedule {
            end: None,
            until: Some(target),
            ..Schedule::range(0..0)
        };
        let out = run(&mut g, &schedule, &Progress::hidden(), &mut |_| {}).unwrap();
        assert_eq!(out.stop, StopReason::ErrorTarget);
        let n = out.accumulator.passes() as f64;
        // (sigma / (target · mean))² passes are needed.
        let needed = (sigma as f64 / (target * mean_truth)).powi(2);
        assert!((n / needed - 1.0).abs() < 0.15, "{n} passes for {needed}");
        assert!(out.error_estimate().unwrap() <= target);
        // A loose target is still not trusted before the minimum.
        let loose = Schedule {
            until: Some(10.0),
            ..schedule.clone()
        };
        let out = run(&mut g, &loose, &Progress::hidden(), &mut |_| {}).unwrap();
        assert_eq!(out.accumulator.passes(), u64::from(MIN_PASSES_FOR_ESTIMATE));
    }

    /// A renderer whose passes take a known time and that honours `should_stop`.
    struct Slow {
        inner: Gaussian,
        pass: Duration,
        dropped: u32,
        /// Raise this flag when the pass of this index starts (a signal arriving while it is
        /// in flight, at a known moment).
        cancel_during: Option<(u32, Arc<AtomicBool>)>,
    }

    impl PassRenderer for Slow {
        fn render_pass(&mut self, index: u32, context: &PassContext<'_>) -> Option<PassImage> {
            if let Some((at, flag)) = &self.cancel_during
                && *at == index
            {
                flag.store(true, Ordering::Relaxed);
            }
            let start = Instant::now();
            while start.elapsed() < self.pass {
                if context.should_stop() {
                    self.dropped += 1;
                    return None;
                }
                std::thread::sleep(Duration::from_millis(1));
            }
            self.inner.render_pass(index, context)
        }
    }

    #[test]
    fn a_time_budget_runs_the_passes_that_fit() {
        let mut slow = Slow {
            inner: Gaussian::new(2, 2, 0.1),
            pass: Duration::from_millis(40),
            dropped: 0,
            cancel_during: None,
        };
        let schedule = Schedule {
            end: None,
            time: Some(Duration::from_millis(300)),
            ..Schedule::range(0..0)
        };
        let start = Instant::now();
        let out = run(&mut slow, &schedule, &Progress::hidden(), &mut |_| {}).unwrap();
        let took = start.elapsed();
        assert_eq!(out.stop, StopReason::Time);
        // Seven 40 ms passes fit into 300 ms (fewer on a loaded machine, never more).
        let n = out.accumulator.passes();
        assert!((3..=7).contains(&n), "{n} passes");
        assert!(took < Duration::from_millis(340), "{took:?}");
    }

    #[test]
    fn the_first_pass_always_completes_and_later_ones_are_dropped_on_cancel() {
        let cancel = Arc::new(AtomicBool::new(true));
        let mut slow = Slow {
            inner: Gaussian::new(2, 2, 0.1),
            pass: Duration::from_millis(20),
            dropped: 0,
            cancel_during: None,
        };
        let schedule = Schedule {
            cancel: Some(cancel.clone()),
            ..Schedule::range(0..100)
        };
        let out = run(&mut slow, &schedule, &Progress::hidden(), &mut |_| {}).unwrap();
        assert_eq!(out.accumulator.passes(), 1);
        assert_eq!(out.stop, StopReason::Interrupted);
        assert_eq!(slow.dropped, 0);

        // Cancelled while the third pass is in flight: it is dropped, two remain.
        cancel.store(false, Ordering::Relaxed);
        slow.cancel_during = Some((2, cancel.clone()));
        let out = run(&mut slow, &schedule, &Progress::hidden(), &mut |_| {}).unwrap();
        assert_eq!(out.stop, StopReason::Interrupted);
        assert_eq!(out.accumulator.passes(), 2);
        assert_eq!(slow.dropped, 1);
    }

    #[test]
    fn pass_seeds_differ_and_pass_zero_keeps_the_seed() {
        assert_eq!(pass_seed(42, 0), 42);
        let seeds: std::collections::HashSet<u64> = (0..1000).map(|i| pass_seed(42, i)).collect();
        assert_eq!(seeds.len(), 1000);
        assert_ne!(pass_seed(1, 1), pass_seed(2, 1));
    }

    #[test]
    fn a_black_noiseless_image_has_zero_error_and_mismatches_are_refused() {
        let mut acc = Accumulator::new(2, 1, &[]);
        let black = PassImage {
            image: Image::new(2, 1),
            layers: vec![],
            radius: None,
            stats: RenderStats::default(),
        };
        acc.add(0, &black).unwrap();
        assert_eq!(acc.relative_error(None), None);
        acc.add(1, &black).unwrap();
        assert_eq!(acc.relative_error(None), Some(0.0));
        let wrong = PassImage {
            image: Image::new(3, 1),
            ..black.clone()
        };
        assert_eq!(acc.add(2, &wrong), Err(AccumulateError::Size(2, 1, 3, 1)));
        let layered = PassImage {
            layers: vec![Layer {
                name: "albedo".into(),
                pixels: LayerPixels::Rgb(vec![Rgb::ONE; 2]),
            }],
            ..black
        };
        assert!(matches!(
            acc.add(2, &layered),
            Err(AccumulateError::Layers(..))
        ));
    }
}
