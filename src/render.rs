//! One render, end to end: photon pass, photon map, camera pass, with phase timings.

use crate::color::sanitize;
use crate::film::Image;
use crate::geometry::shape::Shape;
use crate::geometry::{Aabb, Vec3};
use crate::integrator::photon::{Maps, PhotonMapping};
use crate::integrator::whitted::{Caustics, Whitted};
use crate::light::Light;
use crate::photon::illumination::IlluminationMap;
use crate::photon::map::PhotonMap;
use crate::photon::trace::trace_photons;
use crate::progress::Progress;
use crate::sampling::{Rng, hammersley};
use crate::scene::{Integrator, Scene};
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

/// Side of the square image tiles the camera pass hands out to threads.
pub const TILE: u32 = 16;

/// Random-stream domain of the camera pass.
const DOMAIN_PIXELS: u64 = 2;

/// Wall-clock time of each phase, in milliseconds.
#[derive(Clone, Debug, Default, Serialize)]
pub struct PhaseTimes {
    /// Tracing photons from the lights.
    pub photon_tracing_ms: f64,
    /// Building the kd-tree and illumination maps.
    pub tree_build_ms: f64,
    /// Tracing camera rays.
    pub camera_pass_ms: f64,
    /// Everything, from the first photon to the last pixel.
    pub total_ms: f64,
}

/// What a render reports besides its image.
#[derive(Clone, Debug, Default, Serialize)]
pub struct RenderStats {
    /// Photons emitted by all lights.
    pub photons_emitted: u64,
    /// Photons stored in the caustic map.
    pub photons_stored: u64,
    /// Photons stored in the global map (physically based mode with the global map on).
    pub global_photons_stored: u64,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Samples per pixel.
    pub samples_per_pixel: u32,
    /// Threads used.
    pub threads: usize,
    /// Rays the camera pass traced: primary, shadow, reflected, refracted and gather rays.
    pub camera_rays: u64,
    /// Bytes a caustic-map photon costs (record, position and tree), if any were stored.
    pub bytes_per_photon: Option<f64>,
    /// Progressive mode: passes rendered.
    pub passes: Option<u32>,
    /// Progressive mode: the first pass's caustic radius (world units).
    pub initial_radius: Option<f32>,
    /// Progressive mode: the last pass's caustic radius (world units).
    pub radius: Option<f32>,
    /// Phase timings.
    pub times: PhaseTimes,
}

/// A finished render.
pub struct Rendered {
    /// The linear image.
    pub image: Image,
    /// Counts and timings.
    pub stats: RenderStats,
}

fn millis(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

/// Renders `scene` on the current rayon thread pool.
pub fn render(scene: &Scene, progress: &Progress) -> Rendered {
    let start = Instant::now();
    let settings = &scene.settings;
    if settings.integrator == Integrator::Progressive {
        let passes = settings.passes.unwrap_or(settings.samples_per_pixel).max(1);
        let rays_before = crate::counters::rays_traced();
        let (image, totals) = crate::integrator::progressive::render_all(scene, passes, progress);
        let total_ms = millis(start);
        return Rendered {
            image,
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
        };
    }

    let global_photons = if settings.integrator == Integrator::PhotonMapping && settings.global_map
    {
        settings.global_photons
    } else {
        0
    };
    let bar = progress.phase("photons", settings.photons + global_photons);
    let pass = trace_photons(scene, settings.photons, &|n| bar.inc(n));
    bar.finish();
    let photon_tracing_ms = millis(start);

    let build_start = Instant::now();
    let illumination = build_illumination_maps(scene, &pass.photons, &pass.objects);
    let photons_stored = pass.photons.len() as u64;
    let global_photons_stored = pass.global.len() as u64;
    let physical = settings.integrator == Integrator::PhotonMapping;
    let (map, global) = rayon::join(
        || PhotonMap::build(pass.photons),
        || (physical && settings.global_map).then(|| PhotonMap::build(pass.global)),
    );
    let tree_build_ms = millis(build_start);

    let camera_start = Instant::now();
    let (image, camera_rays) = match settings.integrator {
        Integrator::Whitted => {
            let whitted = Whitted::new(
                scene,
                Caustics {
                    map: &map,
                    illumination: &illumination,
                },
            );
            camera_pass(scene, progress, |ray, _rng, scratch| {
                whitted.radiance(ray, scratch)
            })
        }
        Integrator::Progressive => unreachable!("rendered above"),
        Integrator::PhotonMapping => {
            let pm = PhotonMapping::new(
                scene,
                Maps {
                    caustic: &map,
                    global: global.as_ref(),
                },
            );
            camera_pass(scene, progress, |ray, rng, scratch| {
                pm.radiance(ray, rng, scratch)
            })
        }
    };
    let camera_pass_ms = millis(camera_start);
    let bytes_per_photon = map.bytes_per_photon();

    Rendered {
        image,
        stats: RenderStats {
            photons_emitted: pass.emitted,
            photons_stored,
            global_photons_stored,
            width: scene.camera.width,
            height: scene.camera.height,
            samples_per_pixel: settings.samples_per_pixel,
            threads: rayon::current_num_threads(),
            camera_rays,
            bytes_per_photon,
            passes: None,
            initial_radius: None,
            radius: None,
            times: PhaseTimes {
                photon_tracing_ms,
                tree_build_ms,
                camera_pass_ms,
                total_ms: millis(start),
            },
        },
    }
}

/// The illumination map of every plane that asks for one (indexed like the scene's objects).
pub fn build_illumination_maps(
    scene: &Scene,
    photons: &[crate::photon::Photon],
    objects: &[u32],
) -> Vec<Option<IlluminationMap>> {
    let rays = scene.camera.rays();
    let bounds = scene.bounds();
    let (focus, limit) = if bounds.is_empty() {
        (scene.camera.look_at, 1e3)
    } else {
        let lights = scene
            .lights
            .iter()
            .filter_map(Light::position)
            .fold(bounds, Aabb::grow);
        (bounds.center(), 2.0 * (lights.max - lights.min).length())
    };
    let mut maps: Vec<Option<IlluminationMap>> = scene
        .objects
        .iter()
        .map(|o| match (&o.shape, o.map_scale) {
            (Shape::Plane(plane), Some(scale)) => Some(IlluminationMap::over_visible_extent(
                plane,
                scale,
                &rays,
                (scene.camera.width, scene.camera.height),
                focus,
                limit,
            )),
            _ => None,
        })
        .collect();
    for (photon, &object) in photons.iter().zip(objects) {
        if let Some(Some(map)) = maps.get_mut(object as usize) {
            map.splat(photon);
        }
    }
    maps
}

/// Runs `radiance` for every sample of every pixel, tile by tile in parallel, and returns the
/// image with the number of rays traced. Each pixel's samples come from a generator seeded by
/// the pixel's coordinates, so the image does not depend on how tiles are spread over threads.
pub fn camera_pass<F>(scene: &Scene, progress: &Progress, radiance: F) -> (Image, u64)
where
    F: Fn(&crate::geometry::Ray, &mut Rng, &mut Vec<crate::photon::map::Neighbor>) -> Vec3 + Sync,
{
    let (width, height) = (scene.camera.width, scene.camera.height);
    let spp = scene.settings.samples_per_pixel.max(1);
    let seed = scene.settings.seed;
    let rays = scene.camera.rays();
    let tiles_x = width.div_ceil(TILE);
    let tiles_y = height.div_ceil(TILE);
    let bar = progress.phase("camera", (tiles_x * tiles_y) as u64);
    let tiles: Vec<(u32, u32, Vec<Vec3>, u64)> = (0..tiles_x * tiles_y)
        .into_par_iter()
        .map_init(Vec::new, |scratch, tile| {
            let x0 = (tile % tiles_x) * TILE;
            let y0 = (tile / tiles_x) * TILE;
            let x1 = (x0 + TILE).min(width);
            let y1 = (y0 + TILE).min(height);
            let mut out = Vec::with_capacity(((x1 - x0) * (y1 - y0)) as usize);
            let rays_before = crate::counters::rays_traced();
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
                        // A lens sample only for cameras that use one, so that the others'
                        // random sequences stay as they were.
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
            bar.inc(1);
            (x0, y0, out, crate::counters::rays_traced() - rays_before)
        })
        .collect();
    bar.finish();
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
    (image, rays_traced)
}
