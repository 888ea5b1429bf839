//! The closed set of integrators as one value: [`Prepared`] holds the chosen integrator's pass
//! renderer and dispatches the pass contract to it; [`render`] is a whole render by any of
//! them. Apart from the integrators' folders so that they, which read the limits in the
//! module's root, are not imported back by it.

use super::passes::{PassContext, PassImage, PassRenderer, WholeRenders};
use super::photon_mapping;
use super::progressive::{self, ProgressivePasses};
use super::vcm::{self, VcmPasses};
use super::whitted;
use crate::progress::Progress;
use crate::scene::{Integrator, Scene};

/// The scene's integrator, prepared for its passes: the closed set of integrators (see the
/// module documentation).
pub enum Prepared<'a> {
    /// The seed's Whitted ray tracer; a pass is a whole render.
    Whitted(WholeRenders),
    /// Photon mapping with a final gather; a pass is a whole render.
    PhotonMapping(WholeRenders),
    /// Path tracing with a progressive caustic map; a pass is one sample per pixel.
    Progressive(ProgressivePasses<'a>),
    /// Vertex connection and merging; a pass is one light path and one camera path per pixel.
    /// Boxed: its state (RGB and spectral buffers) is twice the others', and a prepared
    /// integrator is made once per render, so the indirection costs nothing.
    Vcm(Box<VcmPasses<'a>>),
}

impl<'a> Prepared<'a> {
    /// The integrator `scene` asks for, prepared for its passes.
    pub fn new(scene: &'a Scene) -> Self {
        match scene.settings.integrator {
            Integrator::Whitted => Self::Whitted(WholeRenders::new(scene, whitted::render)),
            Integrator::PhotonMapping => {
                Self::PhotonMapping(WholeRenders::new(scene, photon_mapping::render))
            }
            Integrator::Progressive => Self::Progressive(ProgressivePasses::new(scene)),
            Integrator::Vcm => Self::Vcm(Box::new(VcmPasses::new(scene))),
        }
    }
}

impl PassRenderer for Prepared<'_> {
    fn render_pass(&mut self, index: u32, context: &PassContext<'_>) -> Option<PassImage> {
        match self {
            Self::Whitted(passes) => passes.render_pass(index, context),
            Self::PhotonMapping(passes) => passes.render_pass(index, context),
            Self::Progressive(passes) => passes.render_pass(index, context),
            Self::Vcm(passes) => passes.render_pass(index, context),
        }
    }
}

/// A whole render of `scene` by its integrator, on the current rayon thread pool: for
/// `"progressive"` the mean of all of the scene's passes; for the others one pass — pass 0,
/// with the scene's own seed — which is a whole render.
pub fn render(scene: &Scene, progress: &Progress) -> PassImage {
    let context = PassContext::new(progress);
    let never = "a pass that is never asked to stop completes";
    match scene.settings.integrator {
        Integrator::Whitted => whitted::render(scene, &context).expect(never),
        Integrator::PhotonMapping => photon_mapping::render(scene, &context).expect(never),
        Integrator::Progressive => progressive::render(scene, progress),
        Integrator::Vcm => vcm::render(scene, progress),
    }
}
