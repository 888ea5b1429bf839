//! How the progressive integrator renders pass `i` ([`Progressive::render_pass`]): a fresh
//! batch of caustic photons at the radius `r_i`, then camera samples through the path tracer;
//! and its passes behind the shared pass interface ([`ProgressivePasses`]).

use super::tiles::{assemble, render_tiles, tile_sums};
use super::{DOMAIN_PIXELS, PathSample, Progressive, scale};
use crate::film::{Image, Layer};
use crate::integrator::camera_pass::TILE;
use crate::integrator::default_passes;
use crate::integrator::passes::{PassContext, PassImage, PassRenderer, PhaseTimes, RenderStats};
use crate::integrator::pixel_samples::PixelSamples;
use crate::photon::caustic::trace_caustic_pass;
use crate::photon::grid::PhotonGrid;
use crate::progress::Progress;
use crate::scene::Scene;
use std::time::Instant;

/// Renders every pass of `scene` one after the other and returns the mean image with the
/// totals (the pass loop of the command line, with its stopping rules and merges, is
/// [`crate::render`]'s).
pub fn render_all(scene: &Scene, passes: u32, progress: &Progress) -> (Image, RenderTotals) {
    let progressive = Progressive::new(scene);
    let mut image = Image::new(scene.camera.width, scene.camera.height);
    let mut sum = vec![crate::geometry::Vec3::ZERO; image.pixels.len()];
    let mut totals = RenderTotals {
        initial_radius: progressive.initial_radius(),
        ..RenderTotals::default()
    };
    let bar = progress.phase("passes", u64::from(passes));
    for pass in 0..passes {
        let out = progressive
            .render_pass(pass, 1, &Progress::hidden(), &|| false)
            .expect("a pass that is never asked to stop completes");
        for (s, p) in sum.iter_mut().zip(&out.image.pixels) {
            *s += *p;
        }
        totals.passes += 1;
        totals.photons_emitted += out.photons_emitted;
        totals.photons_stored += out.photons_stored;
        totals.final_radius = out.radius;
        bar.inc(1);
    }
    bar.finish();
    let n = passes.max(1) as f32;
    for (p, s) in image.pixels.iter_mut().zip(sum) {
        *p = s / n;
    }
    (image, totals)
}

/// A whole render of `scene`: all of its passes (the scene's `passes`, else its samples per
/// pixel), their mean, and the render's figures.
pub fn render(scene: &Scene, progress: &Progress) -> PassImage {
    let start = Instant::now();
    let settings = &scene.settings;
    let passes = settings
        .passes
        .unwrap_or_else(|| default_passes(settings))
        .max(1);
    let rays_before = crate::counters::rays_traced();
    let (image, totals) = render_all(scene, passes, progress);
    let total_ms = start.elapsed().as_secs_f64() * 1e3;
    PassImage {
        image,
        layers: Vec::new(),
        radius: Some(totals.final_radius),
        radius_contrast: None,
        stats: RenderStats {
            photons_emitted: totals.photons_emitted,
            photons_stored: totals.photons_stored,
            width: scene.camera.width,
            height: scene.camera.height,
            samples_per_pixel: passes,
            threads: rayon::current_num_threads(),
            camera_rays: crate::counters::rays_traced() - rays_before,
            passes: Some(totals.passes),
            initial_radius: Some(totals.initial_radius),
            radius: Some(totals.final_radius),
            times: PhaseTimes {
                camera_pass_ms: total_ms,
                total_ms,
                ..PhaseTimes::default()
            },
            ..RenderStats::default()
        },
    }
}

/// Totals of a progressive render.
#[derive(Clone, Copy, Debug, Default)]
pub struct RenderTotals {
    /// Passes rendered.
    pub passes: u32,
    /// Caustic photons emitted over all passes.
    pub photons_emitted: u64,
    /// Caustic photons stored over all passes.
    pub photons_stored: u64,
    /// The first pass's radius.
    pub initial_radius: f32,
    /// The last pass's radius.
    pub final_radius: f32,
}

/// One pass's image and figures (the combined integrator's passes make one too).
pub struct PassOutput {
    /// The pass's image (the mean of its samples per pixel).
    pub image: Image,
    /// The render layers the scene asks for (`settings.layers`), in that order; the variance
    /// layer is the pass spread's, not a pass's, and is left to the accumulator.
    pub layers: Vec<Layer>,
    /// The caustic radius of the pass.
    pub radius: f32,
    /// Per pixel, the luminance of the caustic map's radius contrast, when the pass uses the
    /// map ([`PassImage::radius_contrast`]).
    pub radius_contrast: Option<Vec<f32>>,
    /// Caustic photons emitted (the combined integrator's: its light paths).
    pub photons_emitted: u64,
    /// Caustic photons stored (the combined integrator's: its light vertices).
    pub photons_stored: u64,
}

impl Progressive<'_> {
    /// Renders pass `pass`: its caustic photons, then one camera sample per pixel (as many as
    /// `samples_per_pass`). `should_stop` is asked once per image tile; once it says yes the
    /// pass is given up (`None`).
    pub fn render_pass(
        &self,
        pass: u32,
        samples_per_pass: u32,
        progress: &Progress,
        should_stop: &(dyn Fn() -> bool + Sync),
    ) -> Option<PassOutput> {
        let scene = self.scene;
        let radius = self.radius(pass);
        let photons = trace_caustic_pass(scene, &self.emissions, pass, self.photons_per_pass);
        let grid = PhotonGrid::build(&photons.photons, &photons.segments, radius);
        // The grid holds its own copy of every photon: the pass's records go before the
        // camera samples are made (memory::progressive_photon_bytes counts on it).
        let (photons_emitted, photons_stored) = (photons.emitted, photons.photons.len() as u64);
        drop(photons);
        let (width, height) = (scene.camera.width, scene.camera.height);
        let spp = samples_per_pass.max(1);
        let tile_count = width.div_ceil(TILE) * height.div_ceil(TILE);
        let bar = progress.phase("camera", u64::from(tile_count));
        let tiles = render_tiles((width, height), should_stop, |corner| {
            let out = self.render_tile(&grid, pass, spp, corner);
            bar.inc(1);
            out
        });
        bar.finish();
        let (image, layers, contrast) = assemble(
            scene.camera.width,
            scene.camera.height,
            &self.layers,
            tiles?,
        );
        Some(PassOutput {
            image,
            layers,
            radius,
            radius_contrast: self.caustic_map.then_some(contrast),
            photons_emitted,
            photons_stored,
        })
    }

    /// The samples of the tile whose corner is `corner` in pass `pass`, row by row: `spp`
    /// camera paths a pixel, their filter-weighted mean.
    fn render_tile(
        &self,
        grid: &PhotonGrid,
        pass: u32,
        spp: u32,
        corner: (u32, u32),
    ) -> Vec<PathSample> {
        let scene = self.scene;
        let size = (scene.camera.width, scene.camera.height);
        let rays = scene.camera.rays();
        let streams = (scene.settings.seed, DOMAIN_PIXELS);
        let samples = PixelSamples::new(&rays, &self.filter, streams, pass, size.0);
        let mut out = tile_sums(&samples, corner, size, spp, |_, ray, rng| {
            self.trace(ray, grid, rng)
        });
        for sum in &mut out {
            scale(sum, 1.0 / spp as f32);
        }
        out
    }
}

/// The passes of the progressive integrator: pass `i` is its pass `i` at one sample per pixel
/// (a fresh batch of caustic photons at the radius `r_i`, then one path-traced sample per
/// pixel). It asks whether to stop once per image tile, so a signal or a time budget drops a
/// pass in flight.
pub struct ProgressivePasses<'a> {
    progressive: Progressive<'a>,
    scene: &'a Scene,
}

impl<'a> ProgressivePasses<'a> {
    /// Passes of `scene` (which prepares the lights' emission and the first radius once).
    pub fn new(scene: &'a Scene) -> Self {
        Self {
            progressive: Progressive::new(scene),
            scene,
        }
    }
}

impl PassRenderer for ProgressivePasses<'_> {
    fn render_pass(&mut self, index: u32, context: &PassContext<'_>) -> Option<PassImage> {
        let size = (self.scene.camera.width, self.scene.camera.height);
        let progressive = &self.progressive;
        one_sample_pass(size, progressive.initial_radius(), || {
            // A pass of one sample per pixel is short: the passes bar is progress enough (and
            // the camera bars of hundreds of passes would pile up).
            progressive.render_pass(index, 1, &Progress::hidden(), &|| context.should_stop())
        })
    }
}

/// A pass of one sample per pixel from `render`, timed and its rays counted, behind the shared
/// pass interface: the progressive and the combined integrators' passes alike. `size` is the
/// image's, `initial_radius` the first pass's radius.
pub(crate) fn one_sample_pass(
    size: (u32, u32),
    initial_radius: f32,
    render: impl FnOnce() -> Option<PassOutput>,
) -> Option<PassImage> {
    let start = Instant::now();
    let rays_before = crate::counters::rays_traced();
    let out = render()?;
    let total_ms = start.elapsed().as_secs_f64() * 1e3;
    Some(PassImage {
        image: out.image,
        layers: out.layers,
        radius: Some(out.radius),
        radius_contrast: out.radius_contrast,
        stats: RenderStats::one_sample_pass(
            size,
            (out.photons_emitted, out.photons_stored),
            (initial_radius, out.radius),
            crate::counters::rays_traced() - rays_before,
            total_ms,
        ),
    })
}
