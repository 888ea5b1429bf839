//! Repeated renders with median phase timings: what `caustic bench` prints.
//!
//! Timings on shared two-core machines are noisy, so a figure is the median over several runs
//! in one process, never a single run.

use crate::geometry::Ray;
use crate::photon::map::PhotonMap;
use crate::photon::trace::trace_stored;
use crate::progress::Progress;
use crate::render::{PhaseTimes, render};
use crate::scene::Scene;
use serde::Serialize;
use std::time::Instant;

/// Median timings of one scene.
#[derive(Clone, Debug, Serialize)]
pub struct SceneBench {
    /// The scene's name.
    pub scene: String,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Samples per pixel.
    pub samples_per_pixel: u32,
    /// Photons emitted.
    pub photons_emitted: u64,
    /// Photons stored.
    pub photons_stored: u64,
    /// Threads used.
    pub threads: usize,
    /// Runs measured (after one warm-up run).
    pub runs: usize,
    /// Median of each phase over the runs.
    pub median: PhaseTimes,
    /// Fastest and slowest total, for a feel of the noise.
    pub total_min_ms: f64,
    /// Slowest total.
    pub total_max_ms: f64,
    /// Primary camera rays per second (pixels × samples / camera-pass median).
    pub camera_rays_per_second: f64,
    /// Every ray of the camera pass (primary, shadow, reflected, refracted, gather) per second
    /// of it, shading and photon lookups included.
    pub all_rays_per_second: f64,
    /// Photons emitted per second of photon tracing.
    pub photons_per_second: f64,
    /// Caustic photons stored per second of photon tracing.
    pub photons_stored_per_second: f64,
    /// Bytes a stored caustic photon costs (record, position and tree nodes).
    pub bytes_per_photon: Option<f64>,
    /// Caustic-map lookups per second on one thread, at the scene's `gather_count` and
    /// `gather_radius`, at the stored photons' own positions taken in the map's order
    /// (neighbours follow each other, as in a camera pass).
    pub lookups_per_second: Option<f64>,
    /// Peak resident memory of the process while this scene was measured (Linux), in bytes.
    pub peak_memory_bytes: Option<u64>,
    /// Ray casting alone on the bench's threads: a primary ray through every pixel centre and,
    /// where it hits, a shadow ray to every point and spot light, per second (median of three
    /// passes). What the scene's geometry and acceleration structure cost, without shading.
    pub primary_and_shadow_rays_per_second: f64,
}

/// Rays per second of primary rays plus shadow rays to each point and spot light, on the
/// current thread pool (median of three passes over the image).
pub fn ray_rate(scene: &Scene) -> f64 {
    use rayon::prelude::*;
    let rays = scene.camera.rays();
    let lights: Vec<_> = scene.lights.iter().filter_map(|l| l.position()).collect();
    let (width, height) = (scene.camera.width, scene.camera.height);
    scene.intersect(&rays.ray(0.5, 0.5, (0.5, 0.5)), f32::INFINITY); // builds the BVH
    let rates = (0..3)
        .map(|_| {
            let start = Instant::now();
            let traced: u64 = (0..height)
                .into_par_iter()
                .map(|y| {
                    let mut traced = 0u64;
                    for x in 0..width {
                        traced += 1;
                        let ray = rays.ray(x as f32 + 0.5, y as f32 + 0.5, (0.5, 0.5));
                        let Some(found) = scene.intersect(&ray, f32::INFINITY) else {
                            continue;
                        };
                        for &light in &lights {
                            let (shadow, t_max) =
                                Ray::spawn_to(found.hit.point, found.hit.normal, light);
                            traced += 1;
                            std::hint::black_box(scene.occluded(&shadow, t_max));
                        }
                    }
                    traced
                })
                .sum();
            traced as f64 / start.elapsed().as_secs_f64().max(1e-9)
        })
        .collect();
    median(rates)
}

/// Lookups measured by [`lookup_rate`] at most.
const LOOKUP_QUERIES: usize = 200_000;

/// Caustic-map lookups per second on the calling thread, as [`SceneBench::lookups_per_second`]
/// describes (median of three passes); `None` when the scene stores no caustic photons.
pub fn lookup_rate(scene: &Scene) -> Option<f64> {
    let pass = trace_stored(scene, scene.settings.photons, &|_| {});
    let map = PhotonMap::from_stored(pass.caustic);
    if map.is_empty() {
        return None;
    }
    let step = map.len().div_ceil(LOOKUP_QUERIES);
    let queries: Vec<_> = (0..map.len() as u32)
        .step_by(step)
        .map(|i| map.position(i))
        .collect();
    let (k, radius) = (scene.settings.gather_count, scene.settings.gather_radius);
    let mut out = Vec::new();
    let rates = (0..3)
        .map(|_| {
            let start = Instant::now();
            let mut found = 0usize;
            for &q in &queries {
                map.k_nearest_unordered(q, k, radius, &mut out);
                found += out.len();
            }
            std::hint::black_box(found);
            queries.len() as f64 / start.elapsed().as_secs_f64().max(1e-9)
        })
        .collect();
    Some(median(rates))
}

/// Resets the process's peak resident memory (Linux: `/proc/self/clear_refs`), so that
/// [`peak_memory`] reports the peak from now on. Elsewhere it does nothing.
pub fn reset_peak_memory() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// The process's peak resident memory in bytes (Linux `VmHWM`), if the system tells.
pub fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n == 0 {
        0.0
    } else if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// Renders `scene` once to warm up, then `runs` times, on the current thread pool, then
/// measures its lookups on one thread.
pub fn bench_scene(name: &str, scene: &Scene, runs: usize) -> SceneBench {
    reset_peak_memory();
    let hidden = Progress::hidden();
    let warm = render(scene, &hidden);
    let runs = runs.max(1);
    let (times, rays): (Vec<PhaseTimes>, Vec<u64>) = (0..runs)
        .map(|_| {
            let stats = render(scene, &hidden).stats;
            (stats.times, stats.camera_rays)
        })
        .unzip();
    let peak_memory_bytes = peak_memory();
    let pick = |f: fn(&PhaseTimes) -> f64| median(times.iter().map(f).collect());
    let med = PhaseTimes {
        photon_tracing_ms: pick(|t| t.photon_tracing_ms),
        tree_build_ms: pick(|t| t.tree_build_ms),
        camera_pass_ms: pick(|t| t.camera_pass_ms),
        total_ms: pick(|t| t.total_ms),
    };
    let all_rays_per_second = median(
        times
            .iter()
            .zip(&rays)
            .map(|(t, &r)| r as f64 / (t.camera_pass_ms * 1e-3).max(1e-9))
            .collect(),
    );
    let totals = times.iter().map(|t| t.total_ms);
    let stats = warm.stats;
    let primary = stats.width as f64 * stats.height as f64 * stats.samples_per_pixel as f64;
    let tracing_seconds = (med.photon_tracing_ms * 1e-3).max(1e-9);
    SceneBench {
        scene: name.to_string(),
        width: stats.width,
        height: stats.height,
        samples_per_pixel: stats.samples_per_pixel,
        photons_emitted: stats.photons_emitted,
        photons_stored: stats.photons_stored,
        threads: stats.threads,
        runs,
        total_min_ms: totals.clone().fold(f64::INFINITY, f64::min),
        total_max_ms: totals.fold(0.0, f64::max),
        camera_rays_per_second: primary / (med.camera_pass_ms * 1e-3).max(1e-9),
        all_rays_per_second,
        photons_per_second: stats.photons_emitted as f64 / tracing_seconds,
        photons_stored_per_second: stats.photons_stored as f64 / tracing_seconds,
        bytes_per_photon: stats.bytes_per_photon,
        lookups_per_second: rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .ok()
            .and_then(|pool| pool.install(|| lookup_rate(scene))),
        peak_memory_bytes,
        primary_and_shadow_rays_per_second: ray_rate(scene),
        median: med,
    }
}

/// The table `caustic bench` prints.
pub fn format_table(rows: &[SceneBench]) -> String {
    let mut out = String::new();
    out.push_str(
        "| scene | size | spp | threads | photons emitted / stored | photon tracing ms | tree build ms | camera pass ms | total ms (min–max) | primary rays/s | all rays/s | ray casting only, primary + shadow rays/s | photons emitted/s | stored/s | lookups/s (1 thread) | bytes/photon | peak memory |\n",
    );
    out.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    let mega = |x: f64| format!("{:.2} M", x * 1e-6);
    for r in rows {
        let m = &r.median;
        out.push_str(&format!(
            "| {} | {}×{} | {} | {} | {} / {} | {:.1} | {:.1} | {:.1} | {:.1} ({:.1}–{:.1}) | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            r.scene,
            r.width,
            r.height,
            r.samples_per_pixel,
            r.threads,
            r.photons_emitted,
            r.photons_stored,
            m.photon_tracing_ms,
            m.tree_build_ms,
            m.camera_pass_ms,
            m.total_ms,
            r.total_min_ms,
            r.total_max_ms,
            mega(r.camera_rays_per_second),
            mega(r.all_rays_per_second),
            mega(r.primary_and_shadow_rays_per_second),
            mega(r.photons_per_second),
            mega(r.photons_stored_per_second),
            r.lookups_per_second.map_or("–".into(), mega),
            r.bytes_per_photon.map_or("–".into(), |b| format!("{b:.1}")),
            r.peak_memory_bytes
                .map_or("–".into(), |b| format!("{:.0} MiB", b as f64 / (1u64 << 20) as f64)),
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small seed scene: every figure of a bench row is there and plausible.
    #[test]
    fn a_bench_row_reports_every_figure() {
        let source = crate::scenes::find("seed-spheres").unwrap().source;
        let mut scene =
            crate::io::scene::toml::parse(source, std::path::Path::new("seed-spheres.toml"))
                .unwrap();
        scene.camera.width = 64;
        scene.camera.height = 48;
        scene.settings.photons = 20_000;
        let row = bench_scene("seed-spheres", &scene, 1);
        assert_eq!((row.width, row.height, row.runs), (64, 48, 1));
        assert!(row.photons_stored > 0 && row.photons_stored <= row.photons_emitted);
        // Every pixel casts a primary ray, most hit something and cast a shadow ray.
        assert!(row.all_rays_per_second > row.camera_rays_per_second);
        assert!(row.primary_and_shadow_rays_per_second > 0.0);
        assert!(row.photons_stored_per_second > 0.0);
        assert!(row.lookups_per_second.unwrap() > 0.0);
        let bytes = row.bytes_per_photon.unwrap();
        assert!((20.0..21.0).contains(&bytes), "{bytes}");
        if cfg!(target_os = "linux") {
            assert!(row.peak_memory_bytes.unwrap() > 1 << 20);
        }
        let table = format_table(&[row]);
        assert_eq!(table.lines().count(), 3);
        assert!(
            table.lines().all(|l| l.matches('|').count() == 18),
            "{table}"
        );
    }

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), 2.5);
        assert_eq!(median(vec![]), 0.0);
    }
}
