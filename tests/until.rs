//! `--until E` stops with a true error, against a committed Mitsuba 3 reference, within 1.5×
//! of the error estimate it stopped on.
//!
//! The estimate (`caustic::integrator::passes`, the JSON summary's `error_estimate`) is
//! `sqrt(mean(se²)) / mean(m)` on luminance over every pixel, from the spread of the pass
//! images. The true error here is the same relative RMSE on luminance of the image against the
//! reference over the pixels the reference can see, with the reference's own noise (its
//! `relative_rmse_noise`) taken out in quadrature: `sqrt(E² − σ_ref²)`. The targets are chosen
//! well above `σ_ref`, so that this correction is small.
//!
//! Measured (the runs of these tests, 2026-12-22): the Cornell box stops after 9 passes at
//! an estimate of 24.0 %, true error 23.1 % (0.96×); mirror_and_glass after 8 passes at
//! 10.7 %, true 9.4 % (0.88×); the seed scene after 8 passes at 19.7 %, true 16.3 % (0.83×);
//! the glass ball after 28 passes at 47.3 %, true 46.2 % (0.98×). Before the estimate came from
//! independent replicates (`caustic::integrator::passes`, "Replicates"), it came from the
//! spread of the pass images, which the stratification of a pixel's camera samples over the
//! passes makes about twice the true error on the two point-light scenes (0.49× and 0.44×).

use crate::support;

use caustic::integrator::passes::StopReason;
use caustic::render::RenderOptions;
use support::{Reference, luminance_relative_rmse};

/// Renders `name` until `target`, and returns the true error over the estimate.
fn true_over_estimate(name: &str, target: f64) -> f64 {
    let reference = Reference::load(name);
    assert!(
        target > 3.0 * reference.noise,
        "{name}: target too close to the noise"
    );
    let rendered = RenderOptions::new()
        .until(target)
        .passes(1024)
        .render(&reference.scene)
        .unwrap();
    assert_eq!(rendered.stop(), StopReason::ErrorTarget, "{name}");
    let estimate = rendered.error_estimate().unwrap();
    assert!(estimate <= target, "{name}: {estimate}");
    let measured = luminance_relative_rmse(&rendered.image(), &reference.image, &reference.mask);
    let truth = (measured * measured - reference.noise * reference.noise)
        .max(0.0)
        .sqrt();
    let ratio = truth / estimate;
    eprintln!(
        "{name}: --until {target} stopped after {} passes ({:.1} s) at an estimate of \
         {estimate:.4}; against the reference {measured:.4}, without its noise {truth:.4}: \
         {ratio:.2}× the estimate",
        rendered.passes(),
        rendered.outcome.total_ms / 1000.0
    );
    ratio
}

fn check(name: &str, target: f64) {
    let ratio = true_over_estimate(name, target);
    assert!(
        (1.0 / 1.5..=1.5).contains(&ratio),
        "{name}: the true error is {ratio:.2}× the estimate"
    );
}

#[test]
fn until_stops_at_the_true_error_on_the_cornell_box() {
    check("cornell_caustic", 0.25);
}

#[test]
fn until_stops_at_the_true_error_on_mirror_and_glass() {
    check("mirror_and_glass", 0.12);
}

#[test]
fn until_stops_at_the_true_error_on_the_seed_scene() {
    check("seed_spheres_pbr", 0.2);
}

#[test]
fn until_stops_at_the_true_error_on_the_glass_ball() {
    check("glass_sphere", 0.5);
}
