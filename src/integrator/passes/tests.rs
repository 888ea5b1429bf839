//! Tests of the pass machinery on synthetic pass images of known distribution.

use super::*;
use crate::color::{Rgb, luminance};
use crate::film::{Image, Layer, LayerPixels};
use crate::progress::Progress;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Pass images of a known distribution: pixel `p`'s value in pass `i` is
/// `truth[p] + sigma · g(i, p)` with `g` standard normal, from its own stream per pass.
struct Gaussian {
    width: u32,
    height: u32,
    truth: Vec<f32>,
    sigma: f32,
    seed: u64,
}

impl Gaussian {
    fn new(width: u32, height: u32, sigma: f32) -> Self {
        let truth = (0..width * height)
            .map(|p| 0.5 + (p % 7) as f32 * 0.25)
            .collect();
        Self {
            width,
            height,
            truth,
            sigma,
            seed: 3,
        }
    }
}

/// A pass of `image` alone: no layers, no radius, no statistics.
fn plain_pass(image: Image) -> PassImage {
    PassImage {
        image,
        layers: Vec::new(),
        radius: None,
        radius_contrast: None,
        stats: RenderStats::default(),
    }
}

fn normal(rng: &mut crate::sampling::Rng) -> f32 {
    // Box–Muller.
    let u = 1.0 - rng.next_f32();
    let v = rng.next_f32();
    (-2.0 * u.ln()).sqrt() * (std::f32::consts::TAU * v).cos()
}

impl PassRenderer for Gaussian {
    fn render_pass(&mut self, index: u32, _: &PassContext<'_>) -> Option<PassImage> {
        let mut rng = crate::sampling::Rng::for_item(pass_seed(self.seed, index), 9, 0);
        let pixels = self
            .truth
            .iter()
            .map(|&t| Rgb::splat(t + self.sigma * normal(&mut rng)))
            .collect();
        let depth = (0..self.width * self.height)
            .map(|p| p as f32 + index as f32)
            .collect();
        Some(PassImage {
            layers: vec![Layer {
                name: "depth".into(),
                pixels: LayerPixels::Y(depth),
            }],
            radius: Some(1.0 / (index + 1) as f32),
            ..plain_pass(Image {
                width: self.width,
                height: self.height,
                pixels,
            })
        })
    }
}

fn run_range(renderer: &mut dyn PassRenderer, range: std::ops::Range<u32>) -> RunOutcome {
    run(
        renderer,
        &Schedule::range(range),
        &Progress::hidden(),
        &mut |_| {},
    )
    .unwrap()
}

#[test]
fn welford_agrees_with_the_two_pass_formulas() {
    let mut g = Gaussian::new(4, 3, 0.3);
    let passes: Vec<PassImage> = (0..9)
        .map(|i| {
            g.render_pass(i, &PassContext::new(&Progress::hidden()))
                .unwrap()
        })
        .collect();
    let out = run_range(&mut g, 0..9);
    let acc = &out.accumulator;
    let n = passes.len() as f64;
    for p in 0..12 {
        let xs: Vec<f64> = passes.iter().map(|x| x.image.pixels[p].x as f64).collect();
        let mean = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        assert!((acc.image().pixels[p].x as f64 - mean).abs() < 1e-6);
        let se = acc.standard_error().unwrap().pixels[p].x as f64;
        assert!(
            (se - (var / n).sqrt()).abs() < 1e-6,
            "{se} {}",
            (var / n).sqrt()
        );
        let depth: f64 = (0..9).map(|i| p as f64 + i as f64).sum::<f64>() / n;
        let LayerPixels::Y(d) = &acc.layers()[0].pixels else {
            panic!("depth is a Y layer")
        };
        assert!((d[p] as f64 - depth).abs() < 1e-5);
    }
    assert_eq!(out.radius, Some(1.0 / 9.0));
    assert_eq!(out.range, 0..9);
}

#[test]
fn combining_runs_equals_one_run() {
    let mut g = Gaussian::new(5, 4, 0.2);
    let whole = run_range(&mut g, 0..10).accumulator;
    for cuts in [
        vec![0, 10],
        vec![0, 1, 10],
        vec![0, 3, 7, 10],
        vec![0, 5, 6, 9, 10],
    ] {
        // The parts in reverse order: the combination must not depend on it.
        let mut parts: Vec<PassStatistics> = cuts
            .windows(2)
            .map(|w| run_range(&mut g, w[0]..w[1]).accumulator.statistics())
            .collect();
        parts.reverse();
        let mut merged = Accumulator::new(5, 4, &[("depth".into(), 1)]);
        for part in &parts {
            merged.combine(part).unwrap();
        }
        assert_eq!(merged.passes(), 10);
        let (a, b) = (merged.image(), whole.image());
        let (sa, sb) = (
            merged.standard_error().unwrap(),
            whole.standard_error().unwrap(),
        );
        for p in 0..20 {
            let close = |x: f32, y: f32| (x - y).abs() <= 1e-6 * y.abs().max(1e-3);
            assert!(close(a.pixels[p].x, b.pixels[p].x), "{cuts:?} pixel {p}");
            assert!(close(sa.pixels[p].y, sb.pixels[p].y), "{cuts:?} pixel {p}");
        }
        let (ea, eb) = (
            merged.relative_error(None).unwrap(),
            whole.relative_error(None).unwrap(),
        );
        assert!((ea - eb).abs() <= 1e-6 * eb, "{ea} {eb}");
    }
}

/// On pass images of known spread, the estimate is the true relative RMSE of the mean
/// against the truth: `sigma / sqrt(N) / mean(truth)`, and the measured one agrees.
#[test]
fn the_estimate_tracks_the_known_error() {
    let sigma = 0.4;
    let mut g = Gaussian::new(32, 32, sigma);
    let mean_truth = g.truth.iter().map(|&t| t as f64).sum::<f64>() / 1024.0;
    for n in [4u32, 16, 64] {
        let out = run_range(&mut g, 0..n);
        let expected = sigma as f64 / (n as f64).sqrt() / mean_truth;
        let estimate = out.error_estimate().unwrap();
        let image = out.accumulator.image();
        let true_error = (image
            .pixels
            .iter()
            .zip(&g.truth)
            .map(|(a, &t)| (luminance(*a) as f64 - t as f64).powi(2))
            .sum::<f64>()
            / 1024.0)
            .sqrt()
            / mean_truth;
        // 1024 pixels, two replicates: the estimate's own spread is about sqrt(2 / 1024).
        assert!(
            (estimate / expected - 1.0).abs() < 0.2,
            "N {n}: {estimate} vs {expected}"
        );
        assert!(
            (true_error / expected - 1.0).abs() < 0.15,
            "N {n}: {true_error} vs {expected}"
        );
    }
}

/// Passes stratified over a pixel as the progressive integrator's camera samples are:
/// pass `i` looks at point `index_in_replicate(i)` of a base-2 radical inverse rotated per
/// pixel and replicate, through a pixel half dark and half bright (an edge). The mean of
/// such passes converges far faster than their spread says.
struct Stratified {
    width: u32,
    height: u32,
}

impl Stratified {
    fn value(&self, pixel: u32, index: u32) -> f32 {
        let replicate = replicate_of(index) as u64;
        let mut rotation =
            crate::sampling::Rng::for_item(11, 3, u64::from(pixel) ^ (replicate << 48));
        let u = crate::sampling::radical_inverse_2(index_in_replicate(index));
        let u = (u + rotation.next_f32()).fract();
        // The edge sits at a different place in every pixel; the truth is 2 (1 − e).
        let edge = 0.2 + 0.6 * (pixel % 13) as f32 / 12.0;
        if u < edge { 0.0 } else { 2.0 }
    }
}

impl PassRenderer for Stratified {
    fn render_pass(&mut self, index: u32, _: &PassContext<'_>) -> Option<PassImage> {
        let pixels = (0..self.width * self.height)
            .map(|p| Rgb::splat(self.value(p, index)))
            .collect();
        Some(plain_pass(Image {
            width: self.width,
            height: self.height,
            pixels,
        }))
    }
}

/// On stratified passes the estimate from the replicates tracks the true error of the
/// mean (here 3 to 10 times below what the spread of the passes would say).
#[test]
fn the_estimate_tracks_the_error_of_stratified_passes() {
    let mut s = Stratified {
        width: 32,
        height: 32,
    };
    let truth: Vec<f64> = (0..1024)
        .map(|p| {
            let edge = 0.2 + 0.6 * (p % 13) as f64 / 12.0;
            2.0 * (1.0 - edge)
        })
        .collect();
    let mean_truth = truth.iter().sum::<f64>() / 1024.0;
    for n in [8u32, 32, 128] {
        let out = run_range(&mut s, 0..n);
        let acc = &out.accumulator;
        let estimate = acc.relative_error(None).unwrap();
        let image = acc.image();
        let true_error = (image
            .pixels
            .iter()
            .zip(&truth)
            .map(|(a, &t)| (a.x as f64 - t).powi(2))
            .sum::<f64>()
            / 1024.0)
            .sqrt()
            / mean_truth;
        // What the spread of the passes says, as if they were independent.
        let spread = {
            let se = acc.standard_error().unwrap();
            (se.pixels.iter().map(|e| (e.x as f64).powi(2)).sum::<f64>() / 1024.0).sqrt()
                / mean_truth
        };
        assert!(spread > 2.0 * true_error, "N {n}: {spread} vs {true_error}");
        assert!(
            (0.75..=1.33).contains(&(estimate / true_error)),
            "N {n}: estimate {estimate}, true error {true_error}"
        );
    }
}

#[test]
fn replicate_passes_count_each_replicates_indices() {
    for start in 0..7u32 {
        for end in start..12 {
            let counts = replicate_passes(start..end);
            for (r, &c) in counts.iter().enumerate() {
                let expected = (start..end).filter(|&i| replicate_of(i) == r).count();
                assert_eq!(c, expected as u64, "{start}..{end} replicate {r}");
            }
        }
    }
}

#[test]
fn until_stops_at_the_target_and_not_before_the_minimum() {
    let sigma = 0.4;
    let mut g = Gaussian::new(32, 32, sigma);
    let mean_truth = g.truth.iter().map(|&t| t as f64).sum::<f64>() / 1024.0;
    let target = 0.02;
    let schedule = Schedule {
        end: None,
        until: Some(target),
        ..Schedule::range(0..0)
    };
    let out = run(&mut g, &schedule, &Progress::hidden(), &mut |_| {}).unwrap();
    assert_eq!(out.stop, StopReason::ErrorTarget);
    let n = out.accumulator.passes() as f64;
    // (sigma / (target · mean))² passes are needed.
    let needed = (sigma as f64 / (target * mean_truth)).powi(2);
    assert!((n / needed - 1.0).abs() < 0.15, "{n} passes for {needed}");
    assert!(out.error_estimate().unwrap() <= target);
    // A loose target is still not trusted before the minimum.
    let loose = Schedule {
        until: Some(10.0),
        ..schedule.clone()
    };
    let out = run(&mut g, &loose, &Progress::hidden(), &mut |_| {}).unwrap();
    assert_eq!(out.accumulator.passes(), u64::from(MIN_PASSES_FOR_ESTIMATE));
}

/// A renderer whose passes take a known time and that honours `should_stop`.
struct Slow {
    inner: Gaussian,
    pass: Duration,
    dropped: u32,
    /// Raise this flag when the pass of this index starts (a signal arriving while it is
    /// in flight, at a known moment).
    cancel_during: Option<(u32, Arc<AtomicBool>)>,
}

impl Slow {
    /// A 2 × 2 Gaussian-noise renderer whose passes take `pass` each.
    fn taking(pass: Duration) -> Self {
        Self {
            inner: Gaussian::new(2, 2, 0.1),
            pass,
            dropped: 0,
            cancel_during: None,
        }
    }
}

impl PassRenderer for Slow {
    fn render_pass(&mut self, index: u32, context: &PassContext<'_>) -> Option<PassImage> {
        if let Some((at, flag)) = &self.cancel_during
            && *at == index
        {
            flag.store(true, Ordering::Relaxed);
        }
        let start = Instant::now();
        while start.elapsed() < self.pass {
            if context.should_stop() {
                self.dropped += 1;
                return None;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        self.inner.render_pass(index, context)
    }
}

#[test]
fn a_time_budget_runs_the_passes_that_fit() {
    let mut slow = Slow::taking(Duration::from_millis(40));
    let schedule = Schedule {
        end: None,
        time: Some(Duration::from_millis(300)),
        ..Schedule::range(0..0)
    };
    let out = run(&mut slow, &schedule, &Progress::hidden(), &mut |_| {}).unwrap();
    assert_eq!(out.stop, StopReason::Time);
    // Seven 40 ms passes fit into 300 ms: never more (the schedule does not start a pass it
    // predicts will not fit), fewer on a loaded machine.
    let n = out.accumulator.passes();
    assert!((1..=7).contains(&n), "{n} passes");
}

#[test]
fn the_first_pass_always_completes_and_later_ones_are_dropped_on_cancel() {
    let cancel = Arc::new(AtomicBool::new(true));
    let mut slow = Slow::taking(Duration::from_millis(20));
    let schedule = Schedule {
        cancel: Some(cancel.clone()),
        ..Schedule::range(0..100)
    };
    let out = run(&mut slow, &schedule, &Progress::hidden(), &mut |_| {}).unwrap();
    assert_eq!(out.accumulator.passes(), 1);
    assert_eq!(out.stop, StopReason::Interrupted);
    assert_eq!(slow.dropped, 0);

    // Cancelled while the third pass is in flight: it is dropped, two remain.
    cancel.store(false, Ordering::Relaxed);
    slow.cancel_during = Some((2, cancel.clone()));
    let out = run(&mut slow, &schedule, &Progress::hidden(), &mut |_| {}).unwrap();
    assert_eq!(out.stop, StopReason::Interrupted);
    assert_eq!(out.accumulator.passes(), 2);
    assert_eq!(slow.dropped, 1);
}

#[test]
fn pass_seeds_differ_and_pass_zero_keeps_the_seed() {
    assert_eq!(pass_seed(42, 0), 42);
    let seeds: std::collections::HashSet<u64> = (0..1000).map(|i| pass_seed(42, i)).collect();
    assert_eq!(seeds.len(), 1000);
    assert_ne!(pass_seed(1, 1), pass_seed(2, 1));
}

#[test]
fn a_black_noiseless_image_has_zero_error_and_mismatches_are_refused() {
    let mut acc = Accumulator::new(2, 1, &[]);
    let black = plain_pass(Image::new(2, 1));
    acc.add(0, &black).unwrap();
    assert_eq!(acc.relative_error(None), None);
    acc.add(1, &black).unwrap();
    assert_eq!(acc.relative_error(None), Some(0.0));
    let wrong = PassImage {
        image: Image::new(3, 1),
        ..black.clone()
    };
    assert_eq!(acc.add(2, &wrong), Err(AccumulateError::Size(2, 1, 3, 1)));
    let layered = PassImage {
        layers: vec![Layer {
            name: "albedo".into(),
            pixels: LayerPixels::Rgb(vec![Rgb::ONE; 2]),
        }],
        ..black
    };
    assert!(matches!(
        acc.add(2, &layered),
        Err(AccumulateError::Layers(..))
    ));
}

/// Passes of a merging estimator with a known bias: pixel `p`'s value in pass `i` is
/// `truth[p] + c[p] r_i + noise`, and its radius contrast `c[p] r_i (1 − 1/√2) + noise` (what
/// a kernel estimate at `r_i` less one at `r_i/√2` has for a bias growing as `r`, a line
/// narrower than the kernel).
struct Biased {
    side: u32,
    truth: Vec<f32>,
    curvature: Vec<f32>,
    sigma: f32,
    /// Whether the passes carry their radius contrast.
    measured: bool,
}

impl Biased {
    fn new(side: u32, curvature: f32, sigma: f32) -> Self {
        let n = (side * side) as usize;
        Self {
            side,
            measured: true,
            truth: (0..n).map(|p| 1.0 + (p % 5) as f32 * 0.2).collect(),
            curvature: (0..n)
                .map(|p| curvature * if p % 3 == 0 { 1.0 } else { -0.5 })
                .collect(),
            sigma,
        }
    }

    fn radius(index: u32) -> f32 {
        1.0 / ((index + 1) as f32).powf(1.0 / 6.0)
    }

    /// The relative bias of the mean of passes `0..n`, as the estimate defines it.
    fn true_relative_bias(&self, n: u32) -> f64 {
        let mean_r = (0..n).map(|i| Self::radius(i) as f64).sum::<f64>() / n as f64;
        let count = self.truth.len() as f64;
        let b2 = self
            .curvature
            .iter()
            .map(|&c| (c as f64 * mean_r).powi(2))
            .sum::<f64>()
            / count;
        let mean = (self.truth.iter().zip(&self.curvature))
            .map(|(&t, &c)| t as f64 + c as f64 * mean_r)
            .sum::<f64>()
            / count;
        b2.sqrt() / mean
    }
}

impl PassRenderer for Biased {
    fn render_pass(&mut self, index: u32, _: &PassContext<'_>) -> Option<PassImage> {
        let mut rng = crate::sampling::Rng::for_item(pass_seed(5, index), 9, 0);
        let r = Self::radius(index);
        let share = 1.0 - std::f32::consts::FRAC_1_SQRT_2;
        let mut contrast = Vec::with_capacity(self.truth.len());
        let pixels = (self.truth.iter().zip(&self.curvature))
            .map(|(&t, &c)| {
                contrast.push(share * c * r + self.sigma * normal(&mut rng));
                Rgb::splat(t + c * r + self.sigma * normal(&mut rng))
            })
            .collect();
        Some(PassImage {
            radius: Some(r),
            radius_contrast: self.measured.then_some(contrast),
            ..plain_pass(Image {
                width: self.side,
                height: self.side,
                pixels,
            })
        })
    }
}

#[test]
fn the_error_estimate_sees_the_bias_the_radius_contrast_measures() {
    let mut biased = Biased::new(8, 0.3, 0.05);
    let out = run_range(&mut biased, 0..400);
    let acc = &out.accumulator;
    let truth = biased.true_relative_bias(400);
    let bias = acc.relative_bias(None).unwrap();
    assert!(
        (bias / truth - 1.0).abs() < 0.05,
        "estimated relative bias {bias}, true {truth}"
    );
    // The estimate is the noise and the bias in quadrature, so above the bias alone.
    let error = acc.relative_error(None).unwrap();
    assert!(
        error > bias && error < bias * 1.2,
        "{error} against a bias of {bias}"
    );
}

#[test]
fn a_radius_contrast_that_is_only_noise_adds_almost_no_bias() {
    // The contrast's own noise, k² var(D̄) in b², is taken out: what is left is of the order of
    // that term's spread over the pixels, well below the noise itself (0.05 / √400 here).
    let mut unbiased = Biased::new(128, 0.0, 0.05);
    let acc = run_range(&mut unbiased, 0..400).accumulator;
    let bias = acc.relative_bias(None).unwrap();
    let noise = acc.relative_error(None).unwrap();
    assert!(bias < 0.3 * noise, "bias {bias} with noise {noise}");
    // Without the correction it would be about k · 0.05 / √400 over a mean near 1.4.
    let uncorrected = BIAS_PER_CONTRAST * 0.05 / 20.0 / 1.4;
    assert!(bias < 0.3 * uncorrected, "bias {bias}");
}

#[test]
fn merged_parts_keep_the_radius_contrast_of_one_run() {
    let mut biased = Biased::new(8, 0.3, 0.05);
    let whole = run_range(&mut biased, 0..24).accumulator;
    let mut merged = run_range(&mut biased, 0..7).accumulator;
    merged
        .combine(&run_range(&mut biased, 7..24).accumulator.statistics())
        .unwrap();
    let (a, b) = (
        whole.relative_bias(None).unwrap(),
        merged.relative_bias(None).unwrap(),
    );
    assert!((a - b).abs() < 1e-6 * a, "{a} against {b}");
    // A part without the contrast leaves the merge without a bias estimate, never a wrong one.
    biased.measured = false;
    merged
        .combine(&run_range(&mut biased, 24..30).accumulator.statistics())
        .unwrap();
    assert_eq!(merged.relative_bias(None), None);
}
