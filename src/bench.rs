//! Repeated renders with median phase timings: what `caustic bench` prints.
//!
//! Timings on shared two-core machines are noisy, so a figure is the median over several runs
//! in one process, never a single run.

use crate::progress::Progress;
use crate::render::{PhaseTimes, render};
use crate::scene::Scene;
use serde::Serialize;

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
    /// Photons emitted per second of photon tracing.
    pub photons_per_second: f64,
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

/// Renders `scene` once to warm up, then `runs` times, on the current thread pool.
pub fn bench_scene(name: &str, scene: &Scene, runs: usize) -> SceneBench {
    let hidden = Progress::hidden();
    let warm = render(scene, &hidden);
    let runs = runs.max(1);
    let times: Vec<PhaseTimes> = (0..runs)
        .map(|_| render(scene, &hidden).stats.times)
        .collect();
    let pick = |f: fn(&PhaseTimes) -> f64| median(times.iter().map(f).collect());
    let med = PhaseTimes {
        photon_tracing_ms: pick(|t| t.photon_tracing_ms),
        tree_build_ms: pick(|t| t.tree_build_ms),
        camera_pass_ms: pick(|t| t.camera_pass_ms),
        total_ms: pick(|t| t.total_ms),
    };
    let totals = times.iter().map(|t| t.total_ms);
    let stats = warm.stats;
    let rays = stats.width as f64 * stats.height as f64 * stats.samples_per_pixel as f64;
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
        camera_rays_per_second: rays / (med.camera_pass_ms * 1e-3).max(1e-9),
        photons_per_second: stats.photons_emitted as f64 / (med.photon_tracing_ms * 1e-3).max(1e-9),
        median: med,
    }
}

/// The table `caustic bench` prints.
pub fn format_table(rows: &[SceneBench]) -> String {
    let mut out = String::new();
    out.push_str(
        "| scene | size | spp | threads | photons emitted / stored | photon tracing ms | tree build ms | camera pass ms | total ms (min–max) | camera rays/s | photons/s |\n",
    );
    out.push_str("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        let m = &r.median;
        out.push_str(&format!(
            "| {} | {}×{} | {} | {} | {} / {} | {:.1} | {:.1} | {:.1} | {:.1} ({:.1}–{:.1}) | {:.2} M | {:.1} M |\n",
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
            r.camera_rays_per_second * 1e-6,
            r.photons_per_second * 1e-6,
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::median;

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), 2.5);
        assert_eq!(median(vec![]), 0.0);
    }
}
