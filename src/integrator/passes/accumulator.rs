//! The running mean and spread of pass images ([`Accumulator`]), and the single-precision
//! form a part file keeps ([`PassStatistics`]). The error estimate read from them is in
//! `error.rs`.

use super::{PassImage, REPLICATES, replicate_of};
use crate::color::{Rgb, sanitize};
use crate::film::{Image, Layer, LayerPixels};
use rayon::prelude::*;

/// The running mean and spread of pass images, per pixel.
#[derive(Clone, Debug)]
pub struct Accumulator {
    pub(super) width: u32,
    pub(super) height: u32,
    pub(super) passes: u64,
    /// Running mean of R, G, B and luminance.
    pub(super) mean: Vec<[f64; 4]>,
    /// Sums of squared deviations from the mean of R, G, B and luminance.
    pub(super) m2: Vec<[f64; 4]>,
    /// Passes in each replicate.
    pub(super) replicate_passes: [u64; REPLICATES],
    /// Per pixel, each replicate's running mean of luminance.
    pub(super) replicate_mean: Vec<[f64; REPLICATES]>,
    /// Per pixel, the running mean of the passes' radius contrast
    /// ([`PassImage::radius_contrast`]) and each replicate's; `None` unless every pass
    /// carried one.
    pub(super) contrast: Option<Vec<[f64; 1 + REPLICATES]>>,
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
    /// Passes in each replicate ([`replicate_passes`](super::replicate_passes) of the pass range).
    pub replicate_passes: [u64; REPLICATES],
    /// Per pixel, the mean of the passes' radius contrast and each replicate's mean of it less
    /// that mean (0 for a replicate without passes), if every pass carried one
    /// ([`PassImage::radius_contrast`]).
    pub radius_contrast: Option<Vec<[f32; 1 + REPLICATES]>>,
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
            contrast: None,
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

    /// Checks size and layers (in any order) against another image's (of `image`'s size, with
    /// `layers`).
    fn check(&self, image: &Image, layers: &[Layer]) -> Result<(), AccumulateError> {
        let (width, height) = (image.width, image.height);
        let layers = layer_shapes(layers);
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
                describe_layers(&layers),
            ));
        }
        Ok(())
    }

    /// Adds the image of pass `index` (Welford's update, per pixel, in `f64`). Non-finite
    /// values, which a pass must not produce, count as 0.
    pub fn add(&mut self, index: u32, pass: &PassImage) -> Result<(), AccumulateError> {
        self.check(&pass.image, &pass.layers)?;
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
        self.update_contrast(n == 1.0, &pass.radius_contrast, |mean, &x| {
            let x = if x.is_finite() { x as f64 } else { 0.0 };
            mean[0] += (x - mean[0]) / n;
            mean[1 + r] += (x - mean[1 + r]) / nr;
        });
        self.update_layers(&pass.layers, |mean, x| {
            let x = if x.is_finite() { x as f64 } else { 0.0 };
            *mean += (x - *mean) / n;
        });
        Ok(())
    }

    /// Folds a pass's (or part's) radius contrast `values` into the per-pixel means with
    /// `update`: the means start with the `first` that has them, and are given up (`None`) as
    /// soon as one lacks them, since a mean over some of the passes would mislead.
    fn update_contrast<T: Sync>(
        &mut self,
        first: bool,
        values: &Option<Vec<T>>,
        update: impl Fn(&mut [f64; 1 + REPLICATES], &T) + Sync + Send,
    ) {
        let pixels = self.mean.len();
        if first && values.is_some() {
            self.contrast = Some(vec![[0.0; 1 + REPLICATES]; pixels]);
        }
        match (&mut self.contrast, values) {
            (Some(means), Some(values)) if values.len() == pixels => {
                means
                    .par_iter_mut()
                    .zip(values.par_iter())
                    .for_each(|(mean, x)| update(mean, x));
            }
            _ => self.contrast = None,
        }
    }

    /// Folds each of `layers` into the running means of the layer of its name with `update`
    /// (of a mean and a value).
    fn update_layers(&mut self, layers: &[Layer], update: impl Fn(&mut f64, f32) + Sync + Send) {
        for sum in &mut self.layers {
            let layer = named(layers, &sum.name);
            let values = layer_values(&layer.pixels);
            sum.mean
                .par_iter_mut()
                .zip(values.par_iter())
                .for_each(|(mean, &x)| update(mean, x));
        }
    }

    /// Adds the statistics of another run of passes, disjoint from those accumulated (Chan,
    /// Golub and LeVeque's pairwise formula: exact up to rounding, in any order).
    pub fn combine(&mut self, other: &PassStatistics) -> Result<(), AccumulateError> {
        self.check(&other.mean, &other.layers)?;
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
        self.update_contrast(na == 0.0, &other.radius_contrast, |mean, t| {
            let m = t[0] as f64;
            mean[0] += (m - mean[0]) * (nb / n);
            for r in 0..REPLICATES {
                let theirs = m + t[1 + r] as f64;
                mean[1 + r] += (theirs - mean[1 + r]) * weights[r];
            }
        });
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
        self.update_layers(&other.layers, |mean, x| {
            *mean += (x as f64 - *mean) * (nb / n)
        });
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
            radius_contrast: self.contrast.as_ref().map(|means| {
                means
                    .iter()
                    .map(|mean| {
                        std::array::from_fn(|k| match k {
                            0 => mean[0] as f32,
                            k if self.replicate_passes[k - 1] > 0 => (mean[k] - mean[0]) as f32,
                            _ => 0.0,
                        })
                    })
                    .collect()
            }),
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
