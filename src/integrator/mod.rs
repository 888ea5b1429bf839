//! The integrators: how a scene becomes pixel values, pass by pass.
//!
//! # The interface
//!
//! The integrators are a **closed set**, chosen by the scene's
//! [`Integrator`] setting and prepared for one scene as a
//! [`Prepared`]: an `enum` with one variant per integrator, each holding that integrator's
//! pass renderer, and a `match` per operation. An enum rather than a `dyn` trait because the
//! set is closed (every integrator lives in this crate and is named in the scene formats),
//! because the compiler then lists every place a new integrator must be handled (a missing
//! arm does not compile, where a trait object would fall back silently), and because the
//! dispatch is static — once per pass here, but the same rule (pbrt-v4's tagged handles) holds
//! in the hot loops of the BSDFs and lights. What the variants share is one small trait, the
//! pass contract [`passes::PassRenderer`]: render pass `i`, or give up when asked to stop.
//!
//! An integrator provides, in a folder of its own:
//! - a **pass renderer** (`ProgressivePasses`, `VcmPasses`; [`passes::WholeRenders`] of its
//!   whole render for `whitted` and `photon_mapping`) implementing [`passes::PassRenderer`]: pass `i` depends on the scene, its seed and `i`
//!   only (see the contract there), so the shared machinery can run any subset of passes,
//!   stop them on time, error or cancellation, and merge parts;
//! - a **whole render** (`render`): what [`crate::render::render`] returns for it — for
//!   `whitted` and `photon_mapping` their pass 0, for `progressive` the mean of all of the
//!   scene's passes;
//! - its **default pass count** ([`default_passes`]).
//!
//! The pass machinery — the schedule (`--passes`, `--time`, `--until`, `--pass-range`), the
//! accumulator with its replicates and error estimate, cancellation — is [`passes`], shared by
//! all and knowing none of them. [`camera_pass`] is the tiled camera pass and the tile size
//! every integrator hands out work in; [`photon_maps`] the photon phase of the integrators whose
//! pass is a whole render. Next-event estimation asks the lights themselves
//! ([`crate::light::Light::sample_li`], [`crate::light::Light::pdf_li`]).
//!
//! # Adding an integrator
//!
//! The combined integrator ([`vcm`], vertex connection and merging) was added so, and the next
//! one would be too:
//! 1. a folder `src/integrator/NAME/` with its radiance code and a `passes.rs` holding its
//!    pass renderer (for `vcm`, `VcmPasses`: pass `i`'s light paths, their merging grid at the
//!    radius `r_i`, then the camera paths; random streams from `(seed, i)`, camera samples
//!    dealt into replicates by [`passes::replicate_of`]);
//! 2. a variant in [`crate::scene::Integrator`] and in [`Prepared`]; the compiler then points
//!    at every `match` to complete: [`Prepared::new`], the pass dispatch, [`render`],
//!    [`default_passes`], the command line's and the scene readers' names, the memory model;
//! 3. nothing in [`passes`] or [`crate::render`]: the schedule, the error estimate and parts
//!    work for it as they are.

pub mod camera_pass;
pub mod passes;
pub mod photon_mapping;
pub mod photon_maps;
mod pixel_samples;
mod prepared;
pub mod progressive;
pub mod vcm;
pub mod whitted;

pub use prepared::{Prepared, render};

use crate::scene::{Integrator, RenderSettings};

/// Deepest recursion of camera rays (`max_depth`). Camera rays recurse on the stack, and
/// contributions past a few dozen bounces are invisible; the progressive integrator reads a
/// depth of this much as unbounded.
pub const MAX_DEPTH: u32 = 64;

/// Passes `"whitted"` and `"photon-mapping"` run when neither the command line nor the scene
/// says: one, since one of their passes is a whole render at the scene's samples per pixel and
/// photon counts (more passes average independent whole renders).
pub const DEFAULT_PASSES: u32 = 1;

/// The passes a render runs when neither the command line nor the scene says: for
/// `"progressive"`, whose pass takes one sample per pixel, the scene's samples per pixel; for
/// the others [`DEFAULT_PASSES`].
pub fn default_passes(settings: &RenderSettings) -> u32 {
    match settings.integrator {
        Integrator::Progressive | Integrator::Vcm => settings.samples_per_pixel.max(1),
        Integrator::Whitted | Integrator::PhotonMapping => DEFAULT_PASSES,
    }
}
