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
    stop_against(
        name,
        &reference.scene,
        (&reference.image, &reference.mask, reference.noise),
        target,
        1024,
    )
}

/// Renders `scene` until `target` (at most `passes` passes) and returns the true error — against
/// `image` over the pixels `mask` leaves in, its own `noise` taken out — over the estimate the
/// render stopped on.
fn stop_against(
    label: &str,
    scene: &caustic::scene::Scene,
    (image, mask, noise): (&caustic::film::Image, &[bool], f64),
    target: f64,
    passes: u32,
) -> f64 {
    assert!(
        target > 3.0 * noise,
        "{label}: target too close to the noise"
    );
    let rendered = RenderOptions::new()
        .until(target)
        .passes(passes)
        .render(scene)
        .unwrap();
    assert_eq!(rendered.stop(), StopReason::ErrorTarget, "{label}");
    let estimate = rendered.error_estimate().unwrap();
    assert!(estimate <= target, "{label}: {estimate}");
    let measured = luminance_relative_rmse(&rendered.image(), image, mask);
    let truth = (measured * measured - noise * noise).max(0.0).sqrt();
    let ratio = truth / estimate;
    eprintln!(
        "{label}: --until {target} stopped after {} passes ({:.1} s) at an estimate of \
         {estimate:.4} (bias part {:?}); against the reference {measured:.4}, without its noise \
         {truth:.4}: {ratio:.2}× the estimate",
        rendered.passes(),
        rendered.outcome.total_ms / 1000.0,
        rendered.bias_estimate(),
    );
    ratio
}

/// The true error of a render that `--until` stopped (`what`) is its estimate within a factor
/// 1.5 either way.
#[track_caller]
fn assert_estimate_near_true_error(what: &str, true_over_estimate: f64) {
    let ratio = true_over_estimate;
    assert!(
        (1.0 / 1.5..=1.5).contains(&ratio),
        "{what}: the true error is {ratio:.2}× the estimate"
    );
}

#[track_caller]
fn check(name: &str, target: f64) {
    assert_estimate_near_true_error(name, true_over_estimate(name, target));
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

/// The physically based cylinder scene (`scenes/seed-cylinder-pbr.toml`) rendered by
/// `integrator` until `target`, against its unbiased reference: the true error over the
/// estimate (the run prints the estimate's bias part).
///
/// The reference (`tests/reference/seed_cylinder_pbr.exr`, its `.json` says how it was made)
/// is caustic's own `vcm` with merging off (`--techniques pt,nee,lt`): path tracing, next-event
/// estimation and light tracing, unbiased, the last checked against Mitsuba 3's `ptracer` in
/// `tests/vcm.rs`. The pixels that see the glass are left out, as they are of the Mitsuba
/// references: only merging samples a caustic seen through glass.
fn cylinder_true_over_estimate(integrator: caustic::scene::Integrator, target: f64) -> f64 {
    let mut scene =
        caustic::io::scene::load_scene(std::path::Path::new("scenes/seed-cylinder-pbr.toml"))
            .unwrap();
    scene.settings.integrator = integrator;
    let reference = caustic::io::image::read_exr(std::path::Path::new(
        "tests/reference/seed_cylinder_pbr.exr",
    ))
    .unwrap();
    let text = std::fs::read_to_string("tests/reference/seed_cylinder_pbr.json").unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let noise = json["relative_rmse_noise"].as_f64().unwrap();
    let mask = caustic::compare::specular_mask(&scene, 4);
    let label = format!("seed-cylinder-pbr, {integrator:?}");
    stop_against(&label, &scene, (&reference, &mask, noise), target, 4096)
}

/// [`cylinder_true_over_estimate`] within a factor 1.5 either way.
#[track_caller]
fn assert_cylinder_stops_near_the_true_error(integrator: caustic::scene::Integrator, target: f64) {
    let ratio = cylinder_true_over_estimate(integrator, target);
    assert_estimate_near_true_error(&format!("{integrator:?}"), ratio);
}

#[test]
fn until_stops_at_the_true_error_on_a_cylinders_focal_line_with_vcm() {
    assert_cylinder_stops_near_the_true_error(caustic::scene::Integrator::Vcm, 0.03);
}

#[test]
fn until_stops_at_the_true_error_on_a_cylinders_focal_line_with_progressive() {
    assert_cylinder_stops_near_the_true_error(caustic::scene::Integrator::Progressive, 0.03);
}

/// At a tighter target the radius's bias is a large part of the error: the estimate must see
/// it (measured 2026-12-25, load average 8: `progressive` stopped after 702 passes at 1.50 %,
/// true error 2.10 %, 1.40× — without the bias term the estimate had said 1.5 % at 1.55×;
/// `vcm` after 340 passes, true 1.15 %, 0.77×). Slow (a minute each): run by hand.
#[test]
#[ignore]
fn until_stops_at_the_true_error_on_a_cylinders_focal_line_at_a_tight_target() {
    for integrator in [
        caustic::scene::Integrator::Progressive,
        caustic::scene::Integrator::Vcm,
    ] {
        assert_cylinder_stops_near_the_true_error(integrator, 0.015);
    }
}
