//! The camera pass of the integrators whose pass is a whole render (`whitted`,
//! `photon_mapping`): every sample of every pixel through a radiance function, tile by tile in
//! parallel. Its tile size is the one every integrator hands out work in; it lives here, below
//! both the integrators and [`crate::render`], so neither reaches up into the other for it.

use super::passes::PassContext;
use crate::camera::CameraRays;
use crate::color::sanitize;
use crate::film::Image;
use crate::geometry::{Ray, Vec3};
use crate::photon::map::Neighbor;
use crate::sampling::{Rng, hammersley};
use crate::scene::Scene;
use rayon::prelude::*;

/// Side of the square image tiles a camera pass hands out to threads.
pub const TILE: u32 = 16;

/// Random-stream domain of the camera pass.
const DOMAIN_PIXELS: u64 = 2;

/// A rendered tile: its corner, its pixels row by row, and the rays it traced.
type Tile = (u32, u32, Vec<Vec3>, u64);

/// Runs `radiance` for every sample of every pixel, tile by tile in parallel, and returns the
/// image with the number of rays traced. Each pixel's samples come from a generator seeded by
/// the pixel's coordinates, so the image does not depend on how tiles are spread over threads.
/// `None` if `context` said to stop (asked once per tile).
pub fn camera_pass<F>(scene: &Scene, context: &PassContext<'_>, radiance: F) -> Option<(Image, u64)>
where
    F: Fn(&Ray, &mut Rng, &mut Vec<Neighbor>) -> Vec3 + Sync,
{
    let (width, height) = (scene.camera.width, scene.camera.height);
    let rays = scene.camera.rays();
    let tiles_x = width.div_ceil(TILE);
    let tiles_y = height.div_ceil(TILE);
    let bar = context.progress.phase("camera", (tiles_x * tiles_y) as u64);
    let tiles: Option<Vec<Tile>> = (0..tiles_x * tiles_y)
        .into_par_iter()
        .map_init(Vec::new, |scratch, tile| {
            if context.should_stop() {
                return None;
            }
            let x0 = (tile % tiles_x) * TILE;
            let y0 = (tile / tiles_x) * TILE;
            let rays_before = crate::counters::rays_traced();
            let out = render_tile(scene, &rays, (x0, y0), &radiance, scratch);
            bar.inc(1);
            Some((x0, y0, out, crate::counters::rays_traced() - rays_before))
        })
        .collect();
    bar.finish_and_clear();
    let tiles = tiles?;
    let mut image = Image::new(width, height);
    let mut rays_traced = 0;
    for (x0, y0, pixels, tile_rays) in tiles {
        rays_traced += tile_rays;
        let tile_width = (x0 + TILE).min(width) - x0;
        for (i, p) in pixels.into_iter().enumerate() {
            let x = x0 + i as u32 % tile_width;
            let y = y0 + i as u32 / tile_width;
            image.pixels[(y * width + x) as usize] = p;
        }
    }
    Some((image, rays_traced))
}

/// The pixels of the tile whose corner is `(x0, y0)`, row by row: the mean of each pixel's
/// stratified samples.
fn render_tile<F>(
    scene: &Scene,
    rays: &CameraRays,
    (x0, y0): (u32, u32),
    radiance: &F,
    scratch: &mut Vec<Neighbor>,
) -> Vec<Vec3>
where
    F: Fn(&Ray, &mut Rng, &mut Vec<Neighbor>) -> Vec3 + Sync,
{
    let (width, height) = (scene.camera.width, scene.camera.height);
    let spp = scene.settings.samples_per_pixel.max(1);
    let seed = scene.settings.seed;
    let x1 = (x0 + TILE).min(width);
    let y1 = (y0 + TILE).min(height);
    let mut out = Vec::with_capacity(((x1 - x0) * (y1 - y0)) as usize);
    for y in y0..y1 {
        for x in x0..x1 {
            let pixel = y as u64 * width as u64 + x as u64;
            let mut rng = Rng::for_item(seed, DOMAIN_PIXELS, pixel);
            let offset = (rng.next_f32(), rng.next_f32());
            let mut sum = Vec3::ZERO;
            for s in 0..spp {
                let (u, v) = if spp == 1 {
                    (0.5, 0.5)
                } else {
                    hammersley(s, spp, offset)
                };
                // A lens sample only for cameras that use one, so that the others' random
                // sequences stay as they were.
                let lens = if rays.uses_lens_sample() {
                    (rng.next_f32(), rng.next_f32())
                } else {
                    (0.5, 0.5)
                };
                let ray = rays.ray(x as f32 + u, y as f32 + v, lens);
                sum += sanitize(radiance(&ray, &mut rng, scratch));
            }
            out.push(sum / spp as f32);
        }
    }
    out
}
