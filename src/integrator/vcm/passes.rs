//! How the combined integrator renders pass `i`: the light paths (with their light-tracing
//! splats) and their merging grid at the radius `r_i`, then one camera path per pixel; and its
//! passes behind the shared pass interface ([`VcmPasses`]).

use super::band::{Band, RgbBand, SpectralBand};
use super::grid::VertexGrid;
use super::light_path::{LightPaths, Splat};
use super::{Component, DOMAIN_CAMERA, Vcm};
use crate::color::Rgb;
use crate::film::{Image, Layer, LayerKind, LayerPixels};
use crate::integrator::default_passes;
use crate::integrator::passes::{PassContext, PassImage, PassRenderer};
use crate::integrator::pixel_samples::PixelSamples;
use crate::integrator::progressive::{
    PassOutput, PathSample, assemble, one_sample_pass, render_tiles, tile_sums,
};
use crate::progress::Progress;
use crate::scene::Scene;
use crate::spectrum::sampled::Sampled;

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
        let tiles = render_tiles((width, height), should_stop, |corner| {
            this.render_tile(band, lights, &grid, pass, corner)
        });
        let light_vertices = lights.vertex_count() as u64;
        tiles.map(|tiles| {
            let (mut image, mut layers, contrast) =
                assemble(width, height, &this.scene.settings.layers, tiles);
            this.apply_splats(lights.splats(), &mut image, &mut layers);
            PassOutput {
                image,
                layers,
                radius,
                radius_contrast: this.techniques.merge.then_some(contrast),
                photons_emitted: this.light_paths,
                photons_stored: light_vertices,
            }
        })
    }

    /// The samples of the tile whose corner is `corner`, row by row: one camera path a
    /// pixel, placed as the progressive integrator places its samples.
    fn render_tile<B: Band>(
        &self,
        band: &B,
        lights: &LightPaths<B::Value>,
        grid: &VertexGrid,
        pass: u32,
        corner: (u32, u32),
    ) -> Vec<PathSample> {
        let scene = self.scene;
        let size = (scene.camera.width, scene.camera.height);
        let streams = (scene.settings.seed, DOMAIN_CAMERA);
        let samples = PixelSamples::new(&self.rays, &self.filter, streams, pass, size.0);
        // The light path the camera paths of pixel (x, y) connect to: the pixels take the
        // pass's light paths in turn (none to take without light paths).
        let own_path = |(x, y): (u32, u32)| {
            let pixel = u64::from(y) * u64::from(size.0) + u64::from(x);
            match self.light_paths {
                0 => usize::MAX,
                n => (pixel % n) as usize,
            }
        };
        tile_sums(&samples, corner, size, 1, |pixel, ray, rng| {
            self.trace_camera(band, ray, lights, own_path(pixel), grid, rng)
        })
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
        let size = (self.scene.camera.width, self.scene.camera.height);
        let (vcm, lights) = (&mut self.vcm, &mut self.lights);
        one_sample_pass(size, vcm.initial_radius(), || {
            vcm.render_pass(index, lights, &|| context.should_stop())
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
