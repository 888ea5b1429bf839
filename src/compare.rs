//! Comparing a render with a reference image: what `caustic compare` and the validation tests
//! report.
//!
//! A particle tracer (Mitsuba's `ptracer`) cannot see glass or mirrors directly: those pixels
//! are black in its images. [`specular_mask`] finds them from the scene's geometry, so that the
//! comparison covers only pixels both renderers can compute.

use crate::color::luminance;
use crate::film::Image;
use crate::scene::Scene;
use serde::Serialize;

/// For each pixel, whether any of `n × n` sub-pixel camera rays sees a surface without a
/// diffuse part (glass, mirror) first, grown by one pixel so that edges blended by the pixel
/// filter are left out too.
pub fn specular_mask(scene: &Scene, n: u32) -> Vec<bool> {
    let (w, h) = (scene.camera.width, scene.camera.height);
    let rays = scene.camera.rays();
    let mut seen = vec![false; (w * h) as usize];
    for y in 0..h {
        for x in 0..w {
            seen[(y * w + x) as usize] = (0..n * n).any(|s| {
                let u = x as f32 + ((s % n) as f32 + 0.5) / n as f32;
                let v = y as f32 + ((s / n) as f32 + 0.5) / n as f32;
                scene
                    .intersect(&rays.ray(u, v, (0.5, 0.5)), f32::INFINITY)
                    .is_some_and(|found| !scene.material_of(found.object).stores_photons())
            });
        }
    }
    let mut grown = seen.clone();
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            if seen[(y * w as i64 + x) as usize] {
                for (dx, dy) in [
                    (-1, 0),
                    (1, 0),
                    (0, -1),
                    (0, 1),
                    (-1, -1),
                    (1, 1),
                    (-1, 1),
                    (1, -1),
                ] {
                    let (nx, ny) = (x + dx, y + dy);
                    if nx >= 0 && ny >= 0 && nx < w as i64 && ny < h as i64 {
                        grown[(ny * w as i64 + nx) as usize] = true;
                    }
                }
            }
        }
    }
    grown
}

/// How two images differ over the pixels compared (luminance throughout).
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// Pixels compared (not masked).
    pub pixels: usize,
    /// Mean of the image over the compared pixels, divided by the reference's.
    pub mean_ratio: f64,
    /// The headline figure: the relative RMSE `sqrt(mean((a − b)²)) / mean(b)` over every
    /// channel of every compared pixel, unclamped and unweighted.
    pub relative_rmse: f64,
    /// Per-pixel relative RMSE, `sqrt(mean(((a − b) / b)²))`, over compared pixels whose
    /// reference is above `threshold`.
    pub rel_rmse: f64,
    /// The same from the median absolute relative error, `median(|a − b| / b) / 0.6745`: what
    /// the RMSE would be for Gaussian errors, blind to a few outliers.
    pub rel_rmse_robust: f64,
    /// Energy-weighted relative RMSE, `sqrt(Σ (a − b)² / Σ b²)`, over all compared pixels.
    pub energy_rel_rmse: f64,
    /// Per-block relative RMSE over 4 × 4 pixel blocks (sums) that are entirely compared and
    /// above 16 × `threshold`.
    pub block_rel_rmse: f64,
}

/// Compares `image` with `reference` over the pixels where `mask` is false (no mask: all).
pub fn compare(
    image: &Image,
    reference: &Image,
    mask: Option<&[bool]>,
    threshold: f32,
) -> Comparison {
    assert_eq!(
        (image.width, image.height),
        (reference.width, reference.height)
    );
    let masked = |i: usize| mask.is_some_and(|m| m[i]);
    let lum = |img: &Image, i: usize| luminance(img.pixels[i]) as f64;
    let n = image.pixels.len();
    let (mut sum_a, mut sum_b, mut err2, mut ref2, mut count) = (0.0, 0.0, 0.0, 0.0, 0usize);
    let mut rel = Vec::new();
    let (mut channel_err2, mut channel_sum) = (0.0f64, 0.0f64);
    for i in 0..n {
        if masked(i) {
            continue;
        }
        for c in 0..3 {
            let (a, b) = (
                f64::from(image.pixels[i][c]),
                f64::from(reference.pixels[i][c]),
            );
            channel_err2 += (a - b) * (a - b);
            channel_sum += b;
        }
        let (a, b) = (lum(image, i), lum(reference, i));
        sum_a += a;
        sum_b += b;
        err2 += (a - b) * (a - b);
        ref2 += b * b;
        count += 1;
        if b > threshold as f64 {
            rel.push((a - b) / b);
        }
    }
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt();
    let mut abs: Vec<f64> = rel.iter().map(|x| x.abs()).collect();
    abs.sort_by(f64::total_cmp);
    let median = abs.get(abs.len() / 2).copied().unwrap_or(0.0);

    let (w, h) = (image.width as usize, image.height as usize);
    let mut block_rel = Vec::new();
    for by in 0..h / 4 {
        for bx in 0..w / 4 {
            let (mut a, mut b, mut ok) = (0.0, 0.0, true);
            for y in by * 4..by * 4 + 4 {
                for x in bx * 4..bx * 4 + 4 {
                    let i = y * w + x;
                    ok &= !masked(i);
                    a += lum(image, i);
                    b += lum(reference, i);
                }
            }
            if ok && b > 16.0 * threshold as f64 {
                block_rel.push((a - b) / b);
            }
        }
    }
    Comparison {
        pixels: count,
        mean_ratio: if sum_b > 0.0 { sum_a / sum_b } else { f64::NAN },
        relative_rmse: if channel_sum > 0.0 {
            (channel_err2 / (3 * count) as f64).sqrt() / (channel_sum / (3 * count) as f64)
        } else {
            f64::NAN
        },
        rel_rmse: rms(&rel),
        rel_rmse_robust: median / 0.6745,
        energy_rel_rmse: if ref2 > 0.0 {
            (err2 / ref2).sqrt()
        } else {
            f64::NAN
        },
        block_rel_rmse: rms(&block_rel),
    }
}

/// Mean luminance over a rectangle of pixels `[x0, x1) × [y0, y1)`, leaving out masked ones.
pub fn region_mean(
    image: &Image,
    mask: Option<&[bool]>,
    (x0, y0, x1, y1): (u32, u32, u32, u32),
) -> f64 {
    let mut sum = 0.0;
    let mut n = 0usize;
    for y in y0..y1.min(image.height) {
        for x in x0..x1.min(image.width) {
            let i = (y * image.width + x) as usize;
            if mask.is_some_and(|m| m[i]) {
                continue;
            }
            sum += luminance(image.pixels[i]) as f64;
            n += 1;
        }
    }
    sum / n.max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::Rgb;

    fn image(values: &[f32]) -> Image {
        Image {
            width: values.len() as u32,
            height: 1,
            pixels: values.iter().map(|v| Rgb::splat(*v)).collect(),
        }
    }

    #[test]
    fn identical_images_have_no_error_and_a_scaled_one_its_scale() {
        let r = image(&[1.0, 2.0, 3.0, 4.0]);
        let c = compare(&r, &r, None, 0.0);
        assert_eq!(c.rel_rmse, 0.0);
        assert_eq!(c.mean_ratio, 1.0);
        let scaled = image(&[1.1, 2.2, 3.3, 4.4]);
        let c = compare(&scaled, &r, None, 0.0);
        assert!((c.rel_rmse - 0.1).abs() < 1e-6);
        // sqrt(mean((0.1 b)²)) / mean(b) = 0.1 · sqrt(7.5) / 2.5.
        assert!((c.relative_rmse - 0.1 * 7.5f64.sqrt() / 2.5).abs() < 1e-6);
        assert!((c.energy_rel_rmse - 0.1).abs() < 1e-6);
        assert!((c.mean_ratio - 1.1).abs() < 1e-6);
    }

    #[test]
    fn masked_pixels_are_left_out() {
        let r = image(&[1.0, 1.0, 1.0]);
        let a = image(&[1.0, 50.0, 1.0]);
        let mask = [false, true, false];
        let c = compare(&a, &r, Some(&mask), 0.0);
        assert_eq!(c.pixels, 2);
        assert_eq!(c.rel_rmse, 0.0);
        assert_eq!(region_mean(&a, Some(&mask), (0, 0, 3, 1)), 1.0);
    }
}
