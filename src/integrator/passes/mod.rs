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
//!   estimate blurs by its radius) the spread of the passes sees the noise, not the bias.
//!   So an integrator that merges may measure its bias too (below), and the estimate is then
//!   `sqrt(mean(se² + b²)) / mean(m)`. The progressive integrator's photon map does not
//!   measure it: its bias falls as its radius shrinks, unseen by the estimate; with a
//!   fixed-radius k-nearest map (`"photon-mapping"`, where one pass is a whole render) the
//!   bias never falls at all, however small the estimate gets.
//!
//! ## The merging radius's bias
//!
//! A kernel estimate of radius `r` blurs the light it estimates; where the light varies
//! smoothly its bias is `c r²` (`c` from the light's curvature at the point). A pass of the
//! progressive integrator (its caustic map) or the combined one (`vcm`) also returns, per pixel, its **radius contrast**
//! ([`PassImage::radius_contrast`]): what its merges added less what the same light vertices,
//! with the same weights, add at the radius `r/√2` — a kernel twice as tall over half the
//! area. For a bias `c r^p` its expectation is `c r^p (1 − 2^(−p/2))`, so `b = k D̄`, with
//! `k =` [`BIAS_PER_CONTRAST`] `= 1/(1 − 1/√2)` for `p = 1` (a focal line or an edge narrower
//! than the kernel; smooth light has `p = 2` and is overcounted 1.7×), estimates the bias of
//! the mean image (each pass at its own radius). `b²` is biased up by the contrast's own
//! noise, `k² var(D̄)`, which is subtracted per pixel (from the replicates' means of the
//! contrast, as for the image) before the sum over the pixels is taken, kept at zero or more
//! (docs/passes.md has what was measured on a glass rod's focal line).
//! The JSON summary reports the bias part as `bias_estimate`. Parts carry the contrast's
//! mean and its replicates' (`radius_contrast`, `radius_contrast_replicate0`, `…1` layers), so
//! a merge keeps it.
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

mod accumulator;
mod error;
mod pass;
mod repeated;
mod replicates;
mod run;
mod schedule;
mod stats;
#[cfg(test)]
mod tests;

pub use accumulator::{AccumulateError, Accumulator, PassStatistics};
pub use error::BIAS_PER_CONTRAST;
pub use pass::{PassContext, PassImage, PassRenderer};
pub use repeated::{RepeatedScene, WholeRender, WholeRenders};
pub use replicates::{REPLICATES, index_in_replicate, pass_seed, replicate_of, replicate_passes};
pub use run::{PassUpdate, RunError, RunOutcome, run};
pub use schedule::{MAX_PASSES, MIN_PASSES_FOR_ESTIMATE, Schedule, StopReason};
pub use stats::{PhaseTimes, RenderStats};
