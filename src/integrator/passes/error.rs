//! The error estimate of accumulated passes: the per-pixel standard error and the image's
//! relative error (see "The error estimate" in [`super`]).

use super::{Accumulator, REPLICATES};
use crate::color::Rgb;
use crate::film::Image;

/// The bias of a pass's density estimate per unit of its radius contrast `D` (the estimate at
/// `r` less that at `r/√2`), for a bias growing as `r^p`: `1 / (1 − 2^(−p/2))`, here with
/// `p = 1`, which is `3.41`. A focal line or an edge narrower than the kernel has a bias that
/// grows as `r` (the share of the kernel spilling over it), smooth light one that grows as
/// `r²` (`p = 2` would give 2), so `p = 1` is right for the sharp caustics where the bias
/// matters and overstates the bias of smooth light 1.7× (the safe side: `--until` renders a
/// little longer). Measured on the glass cylinder's focal line (docs/passes.md): `p = 2`
/// counted a third of the true bias there.
pub const BIAS_PER_CONTRAST: f64 = 1.0 / (1.0 - std::f64::consts::FRAC_1_SQRT_2);

impl Accumulator {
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

    /// The image's estimated relative error, `sqrt(mean(se² + b²)) / mean(m)` on luminance
    /// over the pixels `mask` leaves in (`true` leaves a pixel out; `None`: every pixel), with
    /// `b` the merging radius's bias where the passes measure it (zero elsewhere). `None` with
    /// fewer than two passes, or when the image is black but not noiseless. See the module
    /// documentation for what it estimates.
    pub fn relative_error(&self, mask: Option<&[bool]>) -> Option<f64> {
        let (noise, bias2, mean) = self.error_terms(mask)?;
        let rmse = (noise + bias2).sqrt();
        if mean > 0.0 {
            Some(rmse / mean)
        } else if rmse == 0.0 {
            Some(0.0)
        } else {
            None
        }
    }

    /// The part of [`relative_error`](Self::relative_error) that is the merging radius's bias,
    /// `sqrt(mean(b²)) / mean(m)`: `None` when the passes do not measure it (or with fewer
    /// than two passes, or a black image).
    pub fn relative_bias(&self, mask: Option<&[bool]>) -> Option<f64> {
        self.contrast.as_ref()?;
        let (_, bias2, mean) = self.error_terms(mask)?;
        (mean > 0.0).then(|| bias2.sqrt() / mean)
    }

    /// Over the pixels `mask` leaves in: the mean squared standard error of the mean, the mean
    /// squared bias of merging (≥ 0), and the mean luminance.
    ///
    /// The bias comes from the passes' radius contrast `D` (the merged light at the radius `r`
    /// less the same photons' estimate at `r/√2`): for a bias `c r^p`, `D` has expectation
    /// `c r^p (1 − 2^(−p/2))`, so `b = k D̄` with `k =` [`BIAS_PER_CONTRAST`] estimates the
    /// bias of the mean of the passes (each pass's own radius included). Its square is biased
    /// up by the noise of `D̄`, `k² var(D̄)`, which is taken out, per pixel,
    /// with `var(D̄)` from the replicates' means of `D` (batch means, as for the image); the
    /// sum over the pixels is kept at zero or more.
    fn error_terms(&self, mask: Option<&[bool]>) -> Option<(f64, f64, f64)> {
        if self.passes < 2 {
            return None;
        }
        let n = self.passes as f64;
        let replicates = self.replicate_passes.iter().filter(|&&c| c > 0).count();
        let (mut var, mut bias2, mut mean, mut count) = (0.0f64, 0.0f64, 0.0f64, 0usize);
        for (i, (m, m2)) in self.mean.iter().zip(&self.m2).enumerate() {
            if mask.is_some_and(|mask| mask.get(i).copied().unwrap_or(false)) {
                continue;
            }
            var += if replicates >= 2 {
                // Batch means over the replicates (module documentation).
                self.batch_variance(replicates, m[3], |k| self.replicate_mean[i][k])
            } else {
                // Every pass in one replicate (a part of one pass in every other): the
                // spread of the passes, as for independent passes.
                m2[3].max(0.0) / (n * (n - 1.0))
            };
            if let Some(contrast) = &self.contrast {
                let d = contrast[i][0];
                // The variance of the mean contrast, from the replicates as for the image
                // (the spread of the passes would overstate it, and with it the correction).
                let noise = if replicates >= 2 {
                    self.batch_variance(replicates, d, |k| contrast[i][1 + k])
                } else {
                    0.0
                };
                bias2 += BIAS_PER_CONTRAST * BIAS_PER_CONTRAST * (d * d - noise);
            }
            mean += m[3];
            count += 1;
        }
        if count == 0 {
            return None;
        }
        let count = count as f64;
        Some((var / count, bias2.max(0.0) / count, mean / count))
    }

    /// The variance of a pixel's mean `mean` from its replicates' means (`replicate(k)` for
    /// replicate `k`), as for batch means: `Σ_k n_k (R_k − m)² / ((K − 1) N)` over the `K ≥ 2`
    /// `replicates` that have passes.
    fn batch_variance(
        &self,
        replicates: usize,
        mean: f64,
        replicate: impl Fn(usize) -> f64,
    ) -> f64 {
        let spread: f64 = (0..REPLICATES)
            .map(|k| self.replicate_passes[k] as f64 * (replicate(k) - mean).powi(2))
            .sum();
        spread / ((replicates as f64 - 1.0) * self.passes as f64)
    }
}
