//! How `caustic merge` scales with the number of parts: its wall time grows by a fixed cost a
//! part, its peak memory not at all (the merge is streamed). The measurement behind
//! docs/distributed.md; heavy (gigabytes of parts), so ignored:
//!
//! ```text
//! cargo test --release --test integration merge_scaling::merge_time -- --ignored --nocapture
//! ```
//!
//! `MERGE_SCALING` picks the sizes and part counts, `WxH:N,N,...` separated by `;` (default
//! `1920x1080:4,16,64;480x270:10,100,1000`: at most 5.3 GB of parts at once, uncompressed);
//! `MERGE_SCALING_DIR` the folder (default under `target/`); `CAUSTIC` the binary (default: the
//! one cargo built with the test). The parts of one count are written, merged and removed before
//! the next.

use caustic::film::Image;
use caustic::integrator::passes::{Accumulator, PassImage, RenderStats};
use caustic::io::part::PartHeader;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Writes `count` parts of two passes each, `w × h`, of one synthetic render (also used by
/// `passes::merge_memory_does_not_grow_with_the_number_of_parts`).
pub(crate) fn write_parts(dir: &Path, w: u32, h: u32, count: u32) -> Vec<PathBuf> {
    (0..count)
        .map(|k| {
            let mut acc = Accumulator::new(w, h, &[]);
            for pass in 0..2 {
                let mut image = Image::new(w, h);
                for (i, p) in image.pixels.iter_mut().enumerate() {
                    let v = ((i as u32).wrapping_mul(2_654_435_761) ^ (k * 2 + pass)) as f32
                        / u32::MAX as f32;
                    *p = caustic::color::Rgb::new(v, 0.5 * v, 1.0 - v);
                }
                acc.add(
                    k * 2 + pass,
                    &PassImage {
                        image,
                        layers: vec![],
                        radius: None,
                        radius_contrast: None,
                        stats: RenderStats::default(),
                    },
                )
                .unwrap();
            }
            let header = PartHeader {
                format: caustic::io::part::FORMAT,
                version: env!("CARGO_PKG_VERSION").into(),
                scene: "synthetic".into(),
                scene_digest: "0".into(),
                settings_digest: "0".into(),
                seed: 0,
                range: 2 * k..2 * k + 2,
                planned: 2 * count,
                error_estimate: None,
            };
            let path = dir.join(format!("part-{k:06}.exr"));
            caustic::io::part::write_part(&path, &header, &acc.statistics()).unwrap();
            path
        })
        .collect()
}

/// Has this test binary write the parts in a process of its own (the ignored test
/// [`helper_writes_the_parts_of_merge_scaling`]), so that this process stays small.
fn write_parts_elsewhere(dir: &Path, w: u32, h: u32, count: u32) -> Vec<PathBuf> {
    let status = Command::new(std::env::current_exe().unwrap())
        .args([
            "--ignored",
            "--exact",
            "helper_writes_the_parts_of_merge_scaling",
        ])
        .env(HELPER, format!("{w} {h} {count} {}", dir.display()))
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success(), "writing the parts failed");
    let mut parts: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .collect();
    parts.sort();
    assert_eq!(parts.len(), count as usize);
    parts
}

/// What [`write_parts_elsewhere`] asks for: `W H COUNT DIR`.
const HELPER: &str = "MERGE_SCALING_WRITE_PARTS";

/// Not a test: the process [`write_parts_elsewhere`] starts, writing the parts it names in
/// [`HELPER`]; without that variable (run on its own) it says so and fails.
#[test]
#[ignore]
fn helper_writes_the_parts_of_merge_scaling() {
    let job = std::env::var(HELPER).expect("run by merge_time_grows_..., which sets the job");
    let mut words = job.splitn(4, ' ');
    let mut number = || words.next().unwrap().parse::<u32>().unwrap();
    let (w, h, count) = (number(), number(), number());
    let dir = PathBuf::from(words.next().unwrap());
    write_parts(&dir, w, h, count);
}

/// Least-squares line through `(x, y)`: (intercept, slope).
fn fit(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    let slope = sxy / sxx;
    (my - slope * mx, slope)
}

#[test]
#[ignore]
fn merge_time_grows_by_a_fixed_cost_a_part_and_memory_not_at_all() {
    let binary = std::env::var("CAUSTIC").unwrap_or_else(|_| env!("CARGO_BIN_EXE_caustic").into());
    let plan = std::env::var("MERGE_SCALING")
        .unwrap_or_else(|_| "1920x1080:4,16,64;480x270:10,100,1000".into());
    let root = std::env::var("MERGE_SCALING_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|_| Path::new(env!("CARGO_TARGET_TMPDIR")).join("merge-scaling"));
    for size in plan.split(';') {
        let (dims, counts) = size.split_once(':').expect("WxH:N,N,...");
        let (w, h) = dims.split_once('x').expect("WxH");
        let (w, h): (u32, u32) = (w.parse().unwrap(), h.parse().unwrap());
        let counts: Vec<u32> = counts.split(',').map(|c| c.parse().unwrap()).collect();
        let mut points = Vec::new();
        let mut peaks = Vec::new();
        for &count in &counts {
            let dir = root.join(format!("{w}x{h}-{count}"));
            let _ = std::fs::remove_dir_all(&dir);
            std::fs::create_dir_all(&dir).unwrap();
            let parts = write_parts_elsewhere(&dir, w, h, count);
            let bytes: u64 = parts
                .iter()
                .map(|p| std::fs::metadata(p).unwrap().len())
                .sum();
            let out = dir.join("merged.exr");
            let mut args = vec!["merge", "-o", out.to_str().unwrap()];
            args.extend(parts.iter().map(|p| p.to_str().unwrap()));
            let (time, peak) = crate::common::measured(&binary, &args);
            eprintln!(
                "{w}x{h}: {count:>5} parts ({:.2} GB): {:>7.2} s, {:>6.1} ms a part, peak {:.0} MB",
                bytes as f64 / 1e9,
                time.as_secs_f64(),
                time.as_secs_f64() * 1e3 / count as f64,
                peak as f64 / 1e6
            );
            points.push((count as f64, time.as_secs_f64()));
            peaks.push(peak);
            std::fs::remove_dir_all(&dir).unwrap();
        }
        let (fixed, per_part) = fit(&points);
        eprintln!(
            "{w}x{h}: time = {fixed:.2} s + {:.1} ms x parts ({:.1} ns a pixel a part); \
             1000 parts: {:.0} s",
            per_part * 1e3,
            per_part * 1e9 / (w as f64 * h as f64),
            fixed + 1000.0 * per_part
        );
        let (low, high) = (peaks[0], *peaks.last().unwrap());
        assert!(
            high as f64 <= 1.1 * low as f64,
            "{w}x{h}: peak memory grew from {low} bytes ({} parts) to {high} ({} parts)",
            counts[0],
            counts.last().unwrap()
        );
    }
}

/// What [`merged_image_is_the_mean_of_its_parts`] checks: `DIR` holds `part-*.exr` and their
/// merge, `image.exr`.
const CHECK: &str = "MERGE_CHECK_DIR";

/// Checks a merge of real parts (docs/distributed.md's 1000 parts of 1920×1080) against its
/// parts, independently of the merge's own arithmetic: the merged mean is the passes' sum over
/// their count (summed naively in double precision, a part counting for its passes), the merged
/// squared deviations are the sum of squares less the count times the mean squared, and the
/// header holds the parts' whole range. Heavy (it reads every part again), so ignored:
///
/// ```text
/// MERGE_CHECK_DIR=PARTS cargo test --release --test integration merge_scaling::merged_image -- --ignored --nocapture
/// ```
#[test]
#[ignore]
fn merged_image_is_the_mean_of_its_parts() {
    let dir = PathBuf::from(std::env::var(CHECK).expect("MERGE_CHECK_DIR: parts and image.exr"));
    let mut parts: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy();
            name.starts_with("part-") && name.ends_with(".exr")
        })
        .collect();
    parts.sort();
    assert!(!parts.is_empty(), "no part-*.exr in {}", dir.display());
    let (merged_header, merged) = caustic::io::part::read_part(&dir.join("image.exr")).unwrap();
    let pixels = merged.mean.pixels.len();
    // Per pixel and channel: the sum of the passes' values and of their squares.
    let mut sum = vec![0f64; 3 * pixels];
    let mut squares = vec![0f64; 3 * pixels];
    let mut passes = 0u64;
    let mut end = 0;
    for part in &parts {
        let (header, s) = caustic::io::part::read_part(part).unwrap();
        let n = s.passes as f64;
        for i in 0..pixels {
            for c in 0..3 {
                let mean = s.mean.pixels[i][c] as f64 + s.mean_residual[i][c] as f64;
                sum[3 * i + c] += n * mean;
                squares[3 * i + c] += s.sqdev[i][c] as f64 + n * mean * mean;
            }
        }
        passes += s.passes;
        end = end.max(header.range.end);
    }
    assert_eq!(merged.passes, passes);
    assert_eq!(merged_header.range, 0..end);
    let n = passes as f64;
    let (mut worst_mean, mut worst_sqdev) = (0f64, 0f64);
    for i in 0..pixels {
        for c in 0..3 {
            let mean = sum[3 * i + c] / n;
            let got = merged.mean.pixels[i][c] as f64 + merged.mean_residual[i][c] as f64;
            // Single precision's rounding of the sums' terms: 1e-7 of the largest.
            let scale = (squares[3 * i + c] / n).sqrt();
            let error = (got - mean).abs() / scale.max(f64::MIN_POSITIVE);
            assert!(
                error <= 1e-6,
                "pixel {i}, channel {c}: mean {got} against {mean}"
            );
            worst_mean = worst_mean.max(error);
            let sqdev = (squares[3 * i + c] - n * mean * mean).max(0.0);
            let got = merged.sqdev[i][c] as f64;
            // The sum of squares cancels: its error is about 1e-7 of the squares themselves.
            let error = (got - sqdev).abs() / squares[3 * i + c].max(f64::MIN_POSITIVE);
            assert!(
                error <= 1e-6,
                "pixel {i}, channel {c}: sqdev {got} against {sqdev}"
            );
            worst_sqdev = worst_sqdev.max(error);
        }
    }
    eprintln!(
        "{} parts, {passes} passes, {pixels} pixels: merged mean within {worst_mean:.1e} of the \
         passes' mean (of their RMS), squared deviations within {worst_sqdev:.1e} (of the sum \
         of squares)",
        parts.len()
    );
}
