//! The camera work of the progressive and the combined integrators' passes, tile by tile:
//! the tiles rendered in parallel, then assembled into the pass's image and layers. Both
//! integrators hand out and gather their camera samples alike, so the code is here once.

use super::{PathSample, accumulate};
use crate::color::Rgb;
use crate::film::{Image, Layer, LayerKind, LayerPixels};
use crate::geometry::Ray;
use crate::integrator::camera_pass::TILE;
use crate::integrator::pixel_samples::PixelSamples;
use crate::sampling::Rng;
use rayon::prelude::*;

/// A rendered tile: its corner and its pixels' samples row by row.
pub(crate) type Tile = (u32, u32, Vec<PathSample>);

/// Every tile of a `width × height` image from `render_tile` (given the tile's corner), in
/// parallel and in tile order; `None` once `should_stop`, asked before each tile, says so.
pub(crate) fn render_tiles(
    (width, height): (u32, u32),
    should_stop: &(dyn Fn() -> bool + Sync),
    render_tile: impl Fn((u32, u32)) -> Vec<PathSample> + Sync,
) -> Option<Vec<Tile>> {
    let tiles_x = width.div_ceil(TILE);
    let tiles_y = height.div_ceil(TILE);
    (0..tiles_x * tiles_y)
        .into_par_iter()
        .map(|tile| {
            if should_stop() {
                return None;
            }
            let x0 = (tile % tiles_x) * TILE;
            let y0 = (tile / tiles_x) * TILE;
            Some((x0, y0, render_tile((x0, y0))))
        })
        .collect()
}

/// The samples of the tile whose corner is `(x0, y0)` in a `width × height` image, row by row:
/// each pixel's `spp` samples of `trace` (given the pixel, the camera ray and the sample's
/// stream) summed with their filter weights; a mean is the caller's to take.
pub(crate) fn tile_sums(
    samples: &PixelSamples<'_>,
    (x0, y0): (u32, u32),
    (width, height): (u32, u32),
    spp: u32,
    trace: impl Fn((u32, u32), &Ray, &mut Rng) -> PathSample,
) -> Vec<PathSample> {
    let x1 = (x0 + TILE).min(width);
    let y1 = (y0 + TILE).min(height);
    let mut out = Vec::with_capacity(((x1 - x0) * (y1 - y0)) as usize);
    for y in y0..y1 {
        for x in x0..x1 {
            let mut sum = PathSample::default();
            samples.for_each((x, y), spp, |ray, weight, rng| {
                let sample = trace((x, y), ray, rng);
                accumulate(&mut sum, &sample, weight);
            });
            out.push(sum);
        }
    }
    out
}

/// A pass's image and render layers (`layers`, the variance layer left to the accumulator)
/// from its tiles of samples, each tile its corner and its pixels row by row, and the
/// luminance of each pixel's [`PathSample::radius_contrast`]: the progressive and the
/// combined integrators' passes alike.
pub(crate) fn assemble(
    width: u32,
    height: u32,
    layers: &[LayerKind],
    tiles: Vec<Tile>,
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
