//! How the progressive integrator renders pass `i` ([`Progressive::render_pass`]): a fresh
//! batch of caustic photons at the radius `r_i`, then camera samples through the path tracer;
//! and its passes behind the shared pass interface ([`ProgressivePasses`]).

use super::{DOMAIN_PIXELS, PathSample, Progressive, accumulate, scale};
use crate::color::Rgb;
use crate::film::{Image, Layer, LayerKind, LayerPixels};
use crate::integrator::camera_pass::TILE;
use crate::integrator::default_passes;
use crate::integrator::passes::{PassContext, PassImage, PassRenderer, PhaseTimes, RenderStats};
use crate::integrator::pixel_samples::PixelSamples;
use crate::photon::caustic::trace_caustic_pass;
use crate::photon::grid::PhotonGrid;
use crate::progress::Progress;
use crate::scene::Scene;
use rayon::prelude::*;
use std::time::Instant;

/// A rendered tile: its corner and its pixels' samples row by row.
type Tile = (u32, u32, Vec<PathSample>);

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

/// One pass's image and figures.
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
    /// Caustic photons emitted.
    pub photons_emitted: u64,
    /// Caustic photons stored.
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
        let tiles_x = width.div_ceil(TILE);
        let tiles_y = height.div_ceil(TILE);
        let spp = samples_per_pass.max(1);
        let bar = progress.phase("camera", u64::from(tiles_x * tiles_y));
        let tiles: Option<Vec<Tile>> = (0..tiles_x * tiles_y)
            .into_par_iter()
            .map(|tile| {
                if should_stop() {
                    return None;
                }
                let x0 = (tile % tiles_x) * TILE;
                let y0 = (tile / tiles_x) * TILE;
                let out = self.render_tile(&grid, pass, spp, (x0, y0));
                bar.inc(1);
                Some((x0, y0, out))
            })
            .collect();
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

    /// The samples of the tile whose corner is `(x0, y0)` in pass `pass`, row by row: `spp`
    /// camera paths a pixel, their filter-weighted mean.
    fn render_tile(
        &self,
        grid: &PhotonGrid,
        pass: u32,
        spp: u32,
        (x0, y0): (u32, u32),
    ) -> Vec<PathSample> {
        let scene = self.scene;
        let (width, height) = (scene.camera.width, scene.camera.height);
        let rays = scene.camera.rays();
        let samples = PixelSamples::new(
            &rays,
            &self.filter,
            (scene.settings.seed, DOMAIN_PIXELS),
            pass,
            width,
        );
        let x1 = (x0 + TILE).min(width);
        let y1 = (y0 + TILE).min(height);
        let mut out = Vec::with_capacity(((x1 - x0) * (y1 - y0)) as usize);
        for y in y0..y1 {
            for x in x0..x1 {
                let mut sum = PathSample::default();
                samples.for_each((x, y), spp, |ray, weight, rng| {
                    let sample = self.trace(ray, grid, rng);
                    accumulate(&mut sum, &sample, weight);
                });
                scale(&mut sum, 1.0 / spp as f32);
                out.push(sum);
            }
        }
        out
    }
}

/// A pass's image and render layers (`layers`, the variance layer left to the accumulator)
/// from its tiles of samples, each tile its corner and its pixels row by row, and the
/// luminance of each pixel's [`PathSample::radius_contrast`]: the progressive and the
/// combined integrators' passes alike.
pub(crate) fn assemble(
    width: u32,
    height: u32,
    layers: &[LayerKind],
    tiles: Vec<(u32, u32, Vec<PathSample>)>,
) -> (Image, Vec<Layer>, Vec<f32>) {
    let mut image = Image::new(width, height);
    let n = image.pixels.len();
    let mut contrast = vec![0.0; n];
    let kinds: Vec<LayerKind> = (layers.iter().copied())
        .filter(|k| *k != LayerKind::Variance)
        .collect();
    let mut layers: Vec<Layer> = kinds
        .iter()
        .map(|k| Layer {
            name: k.name().to_string(),
            pixels: if *k == LayerKind::Depth {
                LayerPixels::Y(vec![0.0; n])
            } else {
                LayerPixels::Rgb(vec![Rgb::ZERO; n])
            },
        })
        .collect();
    for (x0, y0, samples) in tiles {
        let tile_width = (x0 + TILE).min(width) - x0;
        for (i, s) in samples.into_iter().enumerate() {
            let x = x0 + i as u32 % tile_width;
            let y = y0 + i as u32 / tile_width;
            let p = (y * width + x) as usize;
            image.pixels[p] = s.beauty();
            contrast[p] = crate::color::luminance(s.radius_contrast);
            for (layer, kind) in layers.iter_mut().zip(&kinds) {
                match &mut layer.pixels {
                    LayerPixels::Y(values) => values[p] = s.depth,
                    LayerPixels::Rgb(values) => values[p] = s.layer(*kind),
                }
            }
        }
    }
    (image, layers, contrast)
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
        let start = Instant::now();
        let rays_before = crate::counters::rays_traced();
        // A pass of one sample per pixel is short: the passes bar is progress enough (and the
        // camera bars of hundreds of passes would pile up).
        let out = self
            .progressive
            .render_pass(index, 1, &Progress::hidden(), &|| context.should_stop())?;
        let total_ms = start.elapsed().as_secs_f64() * 1e3;
        Some(PassImage {
            image: out.image,
            layers: out.layers,
            radius: Some(out.radius),
            radius_contrast: out.radius_contrast,
            stats: RenderStats::one_sample_pass(
                (self.scene.camera.width, self.scene.camera.height),
                (out.photons_emitted, out.photons_stored),
                (self.progressive.initial_radius(), out.radius),
                crate::counters::rays_traced() - rays_before,
                total_ms,
            ),
        })
    }
}
