//! One pass: what an integrator returns ([`PassImage`]), what it may look at while it
//! renders ([`PassContext`]), and the contract it renders under ([`PassRenderer`]).

use super::RenderStats;
use crate::film::{Image, Layer};
use crate::progress::Progress;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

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
    /// Per pixel, the luminance of what the pass's merging (density estimation) added less
    /// what the same photons add at a radius smaller by √2, if the integrator merges and
    /// measures it: signed, and twice its expectation is the bias the radius gives the pass
    /// when that bias grows as the radius squared (see "The error estimate" in [`super`]).
    pub radius_contrast: Option<Vec<f32>>,
    /// Counts and timings of the pass.
    pub stats: RenderStats,
}

/// What a pass may look at while it renders.
pub struct PassContext<'a> {
    /// Where its phases report progress.
    pub progress: &'a Progress,
    pub(super) cancel: Option<&'a AtomicBool>,
    pub(super) deadline: Option<Instant>,
    pub(super) droppable: bool,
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
///   seed, and `i` only (use [`pass_seed`](super::pass_seed) or the seed and `i` directly for every random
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
