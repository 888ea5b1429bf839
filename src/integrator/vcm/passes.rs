//! How the combined integrator renders pass `i`: the light paths (with their light-tracing
//! splats) and their merging grid at the radius `r_i`, then one camera path per pixel; and its
//! passes behind the shared pass interface ([`VcmPasses`]).

use super::band::{Band, RgbBand, SpectralBand};
use super::grid::VertexGrid;
use super::light_path::{LightPaths, Splat};
use super::{Component, DOMAIN_CAMERA, Vcm};
use crate::color::Rgb;
use crate::film::{Image, Layer, LayerKind, LayerPixels};
use crate::integrator::camera_pass::TILE;
use crate::integrator::default_passes;
use crate::integrator::passes::{PassContext, PassImage, PassRenderer, RenderStats};
use crate::integrator::pixel_samples::PixelSamples;
use crate::integrator::progressive::{PathSample, accumulate, assemble};
use crate::progress::Progress;
use crate::scene::Scene;
use crate::spectrum::sampled::Sampled;
use rayon::prelude::*;
use std::time::Instant;

/// A rendered tile: its corner and its pixels' samples row by row.
type Tile = (u32, u32, Vec<PathSample>);

/// One pass's image and figures.
struct PassOutput {
    image: Image,
    layers: Vec<Layer>,
    radius: f32,
    radius_contrast: Option<Vec<f32>>,
    light_paths: u64,
    light_vertices: u64,
}

/// The light paths' buffers, kept from pass to pass, of the band the passes carry light in.
#[derive(Default)]
struct Buffers {
    rgb: LightPaths<Rgb>,
    spectral: LightPaths<Sampled>,
}

impl Vcm<'_> {
    /// Renders pass `pass`, in RGB or at the pass's wavelengths (`vcm/band.rs`); `None` once
    /// `should_stop` (asked per image tile) says so.
    fn render_pass(
        &mut self,
        pass: u32,
        buffers: &mut Buffers,
        should_stop: &(dyn Fn() -> bool + Sync),
    ) -> Option<PassOutput> {
        // Spectral mode does not follow media (`Scene::check_spectral` refuses the scene).
        if self.scene.settings.spectral && !self.volumetric {
            let band = SpectralBand::for_pass(self, pass);
            self.render_pass_in(&band, pass, &mut buffers.spectral, should_stop)
        } else {
            self.render_pass_in(&RgbBand, pass, &mut buffers.rgb, should_stop)
        }
    }

    /// Renders pass `pass` with light carried in `band`'s terms.
    fn render_pass_in<B: Band>(
        &mut self,
        band: &B,
        pass: u32,
        lights: &mut LightPaths<B::Value>,
        should_stop: &(dyn Fn() -> bool + Sync),
    ) -> Option<PassOutput> {
        let radius = self.begin_pass(pass);
        let this = &*self;
        if this.volumetric {
            if this.techniques.merge {
                let radii = (radius, this.volume_radius(pass));
                this.trace_medium_photons(pass, radii, &mut lights.media);
            }
        } else {
            this.trace_light_paths(band, pass, lights);
        }
        let points: &[crate::geometry::Vec3] = if this.techniques.merge && !this.volumetric {
            &lights.points
        } else {
            &[]
        };
        let grid = VertexGrid::build(points, radius);
        let (width, height) = (this.scene.camera.width, this.scene.camera.height);
        let tiles_x = width.div_ceil(TILE);
        let tiles_y = height.div_ceil(TILE);
        let tiles: Option<Vec<Tile>> = (0..tiles_x * tiles_y)
            .into_par_iter()
            .map(|tile| {
                if should_stop() {
                    return None;
                }
                let x0 = (tile % tiles_x) * TILE;
                let y0 = (tile / tiles_x) * TILE;
                Some((
                    x0,
                    y0,
                    this.render_tile(band, lights, &grid, pass, (x0, y0)),
                ))
            })
            .collect();
        let light_vertices = lights.vertex_count() as u64;
        tiles.map(|tiles| {
            let (width, height) = (this.scene.camera.width, this.scene.camera.height);
            let (mut image, mut layers, contrast) =
                assemble(width, height, &this.scene.settings.layers, tiles);
            this.apply_splats(lights.splats(), &mut image, &mut layers);
            PassOutput {
                image,
                layers,
                radius,
                radius_contrast: this.techniques.merge.then_some(contrast),
                light_paths: this.light_paths,
                light_vertices,
            }
        })
    }

    /// The samples of the tile whose corner is `(x0, y0)`, row by row: one camera path a
    /// pixel, placed as the progressive integrator places its samples.
    fn render_tile<B: Band>(
        &self,
        band: &B,
        lights: &LightPaths<B::Value>,
        grid: &VertexGrid,
        pass: u32,
        (x0, y0): (u32, u32),
    ) -> Vec<PathSample> {
        let scene = self.scene;
        let (width, height) = (scene.camera.width, scene.camera.height);
        let samples = PixelSamples::new(
            &self.rays,
            &self.filter,
            (scene.settings.seed, DOMAIN_CAMERA),
            pass,
            width,
        );
        let x1 = (x0 + TILE).min(width);
        let y1 = (y0 + TILE).min(height);
        let mut out = Vec::with_capacity(((x1 - x0) * (y1 - y0)) as usize);
        for y in y0..y1 {
            for x in x0..x1 {
                let pixel = u64::from(y) * u64::from(width) + u64::from(x);
                let own = match self.light_paths {
                    0 => usize::MAX,
                    n => (pixel % n) as usize,
                };
                let mut sum = PathSample::default();
                samples.for_each((x, y), 1, |ray, weight, rng| {
                    let sample = self.trace_camera(band, ray, lights, own, grid, rng);
                    accumulate(&mut sum, &sample, weight);
                });
                out.push(sum);
            }
        }
        out
    }

    /// Adds light tracing's splats, in path order, to the image and to the layers of their
    /// components, each spread over the pixels the reconstruction filter reaches.
    fn apply_splats<'s>(
        &self,
        splats: impl Iterator<Item = &'s Splat>,
        image: &mut Image,
        layers: &mut [Layer],
    ) {
        let settings = &self.scene.settings;
        let (width, height) = (image.width as i64, image.height as i64);
        let reach = self.filter.radius();
        let slots: Vec<Option<Component>> = (settings.layers.iter())
            .filter(|k| **k != LayerKind::Variance)
            .map(|k| match k {
                LayerKind::Direct => Some(Component::Direct),
                LayerKind::Indirect => Some(Component::Indirect),
                LayerKind::Caustic => Some(Component::Caustic),
                _ => None,
            })
            .collect();
        for splat in splats {
            let x_lo = ((splat.x - reach - 0.5).floor() as i64).max(0);
            let x_hi = ((splat.x + reach - 0.5).ceil() as i64).min(width - 1);
            let y_lo = ((splat.y - reach - 0.5).floor() as i64).max(0);
            let y_hi = ((splat.y + reach - 0.5).ceil() as i64).min(height - 1);
            for py in y_lo..=y_hi {
                for px in x_lo..=x_hi {
                    let w = self
                        .filter
                        .splat_weight(splat.x - (px as f32 + 0.5), splat.y - (py as f32 + 0.5));
                    if w == 0.0 {
                        continue;
                    }
                    let p = (py * width + px) as usize;
                    let value = splat.value * w;
                    image.pixels[p] += value;
                    for (layer, slot) in layers.iter_mut().zip(&slots) {
                        if *slot == Some(splat.component)
                            && let LayerPixels::Rgb(values) = &mut layer.pixels
                        {
                            values[p] += value;
                        }
                    }
                }
            }
        }
    }
}

/// The passes of the combined integrator: pass `i` is its light paths and one camera path per
/// pixel at the radius `r_i`. It asks whether to stop once per image tile.
pub struct VcmPasses<'a> {
    vcm: Vcm<'a>,
    scene: &'a Scene,
    /// The light paths' buffers, kept from pass to pass (what they hold is each pass's own).
    lights: Buffers,
}

impl<'a> VcmPasses<'a> {
    /// Passes of `scene` (which prepares its lights and the first radius once).
    pub fn new(scene: &'a Scene) -> Self {
        Self {
            vcm: Vcm::new(scene),
            scene,
            lights: Buffers::default(),
        }
    }
}

impl PassRenderer for VcmPasses<'_> {
    fn render_pass(&mut self, index: u32, context: &PassContext<'_>) -> Option<PassImage> {
        let start = Instant::now();
        let rays_before = crate::counters::rays_traced();
        let out = self
            .vcm
            .render_pass(index, &mut self.lights, &|| context.should_stop())?;
        let total_ms = start.elapsed().as_secs_f64() * 1e3;
        Some(PassImage {
            image: out.image,
            layers: out.layers,
            radius: Some(out.radius),
            radius_contrast: out.radius_contrast,
            stats: RenderStats::one_sample_pass(
                (self.scene.camera.width, self.scene.camera.height),
                (out.light_paths, out.light_vertices),
                (self.vcm.initial_radius(), out.radius),
                crate::counters::rays_traced() - rays_before,
                total_ms,
            ),
        })
    }
}

/// A whole render of `scene`: all of its passes (the scene's `passes`, else its samples per
/// pixel), their mean, and the render's figures.
pub fn render(scene: &Scene, progress: &Progress) -> PassImage {
    let settings = &scene.settings;
    let passes = settings
        .passes
        .unwrap_or_else(|| default_passes(settings))
        .max(1);
    let mut renderer = VcmPasses::new(scene);
    let context = PassContext::new(progress);
    let bar = progress.phase("passes", u64::from(passes));
    let mut total: Option<PassImage> = None;
    for pass in 0..passes {
        let out = renderer
            .render_pass(pass, &context)
            .expect("a pass that is never asked to stop completes");
        match &mut total {
            None => total = Some(out),
            Some(t) => {
                for (a, b) in t.image.pixels.iter_mut().zip(&out.image.pixels) {
                    *a += *b;
                }
                t.stats.add(&out.stats);
                t.radius = out.radius;
            }
        }
        bar.inc(1);
    }
    bar.finish();
    let mut total = total.expect("at least one pass");
    let k = 1.0 / passes as f32;
    for p in &mut total.image.pixels {
        *p *= k;
    }
    // A whole render is the image; layers come from the pass machinery (`--layers`).
    total.layers = Vec::new();
    total.stats.samples_per_pixel = passes;
    total
}
