//! The Mitsuba 3 references of `tests/reference/` and the comparisons the validation,
//! convergence and `--until` tests make with them; and what many test files do alike: a fresh
//! scratch folder, a file written into it, the `caustic` binary run on the command line.
#![allow(dead_code)]

use caustic::color::{Rgb, luminance};
use caustic::compare::{Comparison, compare, specular_mask};
use caustic::film::Image;
use caustic::io::image::read_exr;
use caustic::io::scene::load_scene;
use caustic::scene::Scene;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Side of the pixel blocks the CI-budget comparisons average over.
pub const BLOCK: u32 = 4;

/// A reference scene, its Mitsuba image and what its JSON records of that image's noise.
pub struct Reference {
    /// The scene, as caustic loads it (Mitsuba scenes map to the progressive integrator).
    pub scene: Scene,
    /// Mitsuba's image.
    pub image: Image,
    /// Pixels the reference cannot see (camera rays meeting glass or a mirror first).
    pub mask: Vec<bool>,
    /// The reference's own noise in the headline metric, `relative_rmse_noise`.
    pub noise: f64,
    /// The same over `BLOCK × BLOCK` block means: `noise` times the ratio of the block to the
    /// pixel noise the script measured between the same two halves (`noise_4x4_blocks` and
    /// `noise`, about 1/4 in all four references, as for independent pixels).
    pub block_noise: f64,
}

impl Reference {
    /// Loads `tests/reference/NAME.{xml,exr,json}`.
    pub fn load(name: &str) -> Self {
        let scene = load_scene(Path::new(&format!("tests/reference/{name}.xml"))).unwrap();
        let image = read_exr(Path::new(&format!("tests/reference/{name}.exr"))).unwrap();
        let text = std::fs::read_to_string(format!("tests/reference/{name}.json")).unwrap();
        let json: serde_json::Value = serde_json::from_str(&text).unwrap();
        let noise = json["relative_rmse_noise"]
            .as_f64()
            .unwrap_or_else(|| panic!("{name}.json records no relative_rmse_noise"));
        let ratio = json["noise_4x4_blocks"]["halves_rel_rmse"]
            .as_f64()
            .unwrap()
            / json["noise"]["halves_rel_rmse"].as_f64().unwrap();
        assert!(BLOCK == 4 && ratio > 0.0 && ratio < 1.0, "{name}: {ratio}");
        let mask = specular_mask(&scene, 4);
        Self {
            scene,
            image,
            mask,
            noise,
            block_noise: noise * ratio,
        }
    }
}

/// The image of `BLOCK × BLOCK` block means: with the references' box pixel filter, exactly
/// the image a camera of `1/BLOCK` the resolution sees.
pub fn blocks(image: &Image) -> Image {
    let (w, h) = (image.width / BLOCK, image.height / BLOCK);
    let mut pixels = Vec::with_capacity((w * h) as usize);
    for by in 0..h {
        for bx in 0..w {
            let mut sum = Rgb::ZERO;
            for y in by * BLOCK..(by + 1) * BLOCK {
                for x in bx * BLOCK..(bx + 1) * BLOCK {
                    sum += image.pixels[(y * image.width + x) as usize];
                }
            }
            pixels.push(sum / (BLOCK * BLOCK) as f32);
        }
    }
    Image {
        width: w,
        height: h,
        pixels,
    }
}

/// The blocks that hold any masked pixel.
pub fn block_mask(mask: &[bool], width: u32) -> Vec<bool> {
    let height = mask.len() as u32 / width;
    let mut out = Vec::new();
    for by in 0..height / BLOCK {
        for bx in 0..width / BLOCK {
            out.push(
                (by * BLOCK..(by + 1) * BLOCK).any(|y| {
                    (bx * BLOCK..(bx + 1) * BLOCK).any(|x| mask[(y * width + x) as usize])
                }),
            );
        }
    }
    out
}

/// `sqrt(mean((a − b)²)) / mean(b)` on luminance over the pixels `mask` leaves in: what the
/// render's error estimate estimates.
pub fn luminance_relative_rmse(a: &Image, b: &Image, mask: &[bool]) -> f64 {
    let (mut err2, mut sum, mut n) = (0.0f64, 0.0f64, 0usize);
    for ((x, y), masked) in a.pixels.iter().zip(&b.pixels).zip(mask) {
        if *masked {
            continue;
        }
        let (x, y) = (f64::from(luminance(*x)), f64::from(luminance(*y)));
        err2 += (x - y) * (x - y);
        sum += y;
        n += 1;
    }
    (err2 / n as f64).sqrt() / (sum / n as f64)
}

/// Least-squares slope of `ys` against `xs`.
pub fn slope(xs: &[f64], ys: &[f64]) -> f64 {
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// The pixel-wise mean of two independent renders of one scene: its noise in a relative RMSE
/// is about that of `a` against `b`, halved.
pub fn mean_of(a: &Image, b: &Image) -> Image {
    Image {
        width: a.width,
        height: a.height,
        pixels: a
            .pixels
            .iter()
            .zip(&b.pixels)
            .map(|(x, y)| (*x + *y) * 0.5)
            .collect(),
    }
}

/// The error a render may show against a reference: the two noises added in quadrature, and
/// 5 % for what neither covers (the references' own bias, the filters' differences).
pub fn allowed_error(sigma_ref: f64, sigma_ours: f64) -> f64 {
    (sigma_ref * sigma_ref + sigma_ours * sigma_ours).sqrt() + 0.05
}

/// Two independent renders of a reference's scene, their mean judged against the reference.
pub struct TwoRenders {
    /// The pixel-wise mean of the two ([`mean_of`]).
    pub mean: Image,
    /// The mean against the reference.
    pub comparison: Comparison,
    /// Our noise in the metric judged: the mean of two renders has σ ≈ rmse(a − b) / 2.
    pub sigma_ours: f64,
    /// The error allowed in that metric ([`allowed_error`]).
    pub allowed: f64,
}

/// Renders `a` and `b` of one scene against `reference` over the pixels `mask` leaves in, in
/// the metric `metric` picks of a [`Comparison`], the reference's own noise in it `sigma_ref`.
pub fn two_renders_against(
    (a, b): (&Image, &Image),
    reference: &Image,
    mask: &[bool],
    sigma_ref: f64,
    metric: fn(&Comparison) -> f64,
) -> TwoRenders {
    let sigma_ours = metric(&compare(a, b, Some(mask), 0.0)) / 2.0;
    let mean = mean_of(a, b);
    let comparison = compare(&mean, reference, Some(mask), 0.0);
    TwoRenders {
        mean,
        comparison,
        sigma_ours,
        allowed: allowed_error(sigma_ref, sigma_ours),
    }
}

/// A render against its reference: the image means within 2 % (`mean_ratio`, ours over
/// theirs), and the relative RMSE `error` under `allowed` ([`allowed_error`]).
#[track_caller]
pub fn assert_agrees(name: &str, mean_ratio: f64, error: f64, allowed: f64) {
    assert!(
        (mean_ratio - 1.0).abs() < 0.02,
        "{name}: mean ratio {mean_ratio}"
    );
    assert!(
        error < allowed,
        "{name}: relative RMSE {error} over {allowed}"
    );
}

/// A 3-vector of a JSON reference file (`[x, y, z]`).
pub fn json_vec3(v: &serde_json::Value) -> caustic::geometry::Vec3 {
    let a = v.as_array().unwrap();
    caustic::geometry::Vec3::new(
        a[0].as_f64().unwrap() as f32,
        a[1].as_f64().unwrap() as f32,
        a[2].as_f64().unwrap() as f32,
    )
}

/// The `cases` of the reference file `dir/expected.json`, at least `min` of them (a smaller
/// count means the file lost cases, not that fewer were measured).
pub fn expected_cases(dir: &Path, min: usize) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(dir.join("expected.json")).unwrap();
    let expected: serde_json::Value = serde_json::from_str(&text).unwrap();
    let cases = expected["cases"].as_array().unwrap().clone();
    assert!(
        cases.len() >= min,
        "{}: {} cases",
        dir.display(),
        cases.len()
    );
    cases
}

/// A fresh, empty folder `name` under cargo's scratch folder for tests (what was there is
/// removed first).
pub fn fresh_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A fresh folder `dir` ([`fresh_dir`]) holding `contents` as the file `name`: the folder and
/// the file's path.
pub fn fresh_dir_with(dir: &str, name: &str, contents: impl AsRef<[u8]>) -> (PathBuf, PathBuf) {
    let dir = fresh_dir(dir);
    let file = write_in(&dir, name, contents);
    (dir, file)
}

/// `contents` written to the file `name` in `dir`: its path.
pub fn write_in(dir: &Path, name: &str, contents: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

/// Options that make the physically based seed scene small and quick on the command line: a
/// pass takes milliseconds (the photon-mapping ones are the other integrators' to ignore).
pub const SMALL: &[&str] = &[
    "--width",
    "32",
    "--height",
    "24",
    "--spp",
    "1",
    "--photons",
    "3000",
    "--global-photons",
    "1500",
    "--final-gather-rays",
    "1",
];

/// The `caustic` binary run with `args`, which must start (how it exits is the caller's to
/// judge).
pub fn caustic(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_caustic"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// [`caustic`] with `args`, which must succeed.
#[track_caller]
pub fn caustic_succeeds(args: &[&str]) -> Output {
    let out = caustic(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The combined integrator's render of a Mitsuba reference against it.
pub struct VcmComparison {
    pub reference: Reference,
    pub image: Image,
    /// Over the pixels the reference sees.
    pub whole: Comparison,
    /// Over 4 × 4 block means.
    pub block: Comparison,
    /// The blocks' allowance: the reference's block noise + 3 %.
    pub allowed: f64,
}

/// Renders the reference `name` (`tests/reference/NAME.*`) with `vcm` (in spectral mode if
/// `spectral`) for `passes` passes and compares it, whole and over 4 × 4 blocks.
pub fn vcm_against_reference(name: &str, passes: u32, spectral: bool) -> VcmComparison {
    let mut reference = Reference::load(name);
    reference.scene.settings.integrator = caustic::scene::Integrator::Vcm;
    reference.scene.settings.spectral = spectral;
    let image = caustic::render::RenderOptions::new()
        .passes(passes)
        .render(&reference.scene)
        .unwrap()
        .image();
    let mask = &reference.mask;
    let whole = compare(&image, &reference.image, Some(mask), 0.0);
    let block = compare(
        &blocks(&image),
        &blocks(&reference.image),
        Some(&block_mask(mask, image.width)),
        0.0,
    );
    let allowed = reference.block_noise + 0.03;
    VcmComparison {
        reference,
        image,
        whole,
        block,
        allowed,
    }
}
