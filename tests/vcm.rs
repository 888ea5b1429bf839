//! The combined integrator (`"vcm"`): every technique alone and every combination renders the
//! same image in the mean (each path counted once, whichever techniques are on), a white
//! furnace integrates to its analytic value, light tracing alone matches Mitsuba's particle
//! tracer, and a pass does not depend on the thread count.

use crate::support::{Reference, block_mask, blocks};
use caustic::color::luminance;
use caustic::compare::{compare, region_mean};
use caustic::film::Image;
use caustic::render::RenderOptions;
use caustic::scene::{Integrator, RenderSettings, Scene, Techniques};
use std::path::Path;

/// An area-lit box room, as `glass` says with a glass ball beside a diffuse one, or with two
/// diffuse balls.
pub(crate) fn room(glass: bool) -> Scene {
    let ball = if glass { "glass" } else { "white" };
    let text = format!(
        r#"
[camera]
position = [0.0, 1.0, 3.4]
look_at = [0.0, 1.0, 0.0]
up = [0.0, 1.0, 0.0]
fov = 45.0
width = 32
height = 24
background = [0.0, 0.0, 0.0]

[render]
integrator = "vcm"
max_depth = 6
seed = 3

[materials.white]
type = "diffuse"
reflectance = [0.7, 0.7, 0.7]

[materials.red]
type = "diffuse"
reflectance = [0.7, 0.1, 0.1]

[materials.glass]
type = "dielectric"
int_ior = 1.5

[materials.lamp]
type = "diffuse"
reflectance = [0.0, 0.0, 0.0]

[[shapes]]
type = "rectangle"
material = "white"
size = [4.0, 4.0, 1.0]
transform = {{ rotate = [-90.0, 0.0, 0.0] }}

[[shapes]]
type = "rectangle"
material = "white"
size = [4.0, 4.0, 1.0]
transform = {{ rotate = [90.0, 0.0, 0.0], translate = [0.0, 2.0, 0.0] }}

[[shapes]]
type = "rectangle"
material = "red"
size = [4.0, 2.0, 1.0]
transform = {{ translate = [0.0, 1.0, -1.5] }}

[[shapes]]
type = "rectangle"
material = "lamp"
size = [0.6, 0.6, 1.0]
transform = {{ rotate = [90.0, 0.0, 0.0], translate = [0.0, 1.98, 0.0] }}
emission = [12.0, 12.0, 12.0]

[[shapes]]
type = "sphere"
center = [-0.45, 0.4, 0.0]
radius = 0.4
material = "{ball}"

[[shapes]]
type = "sphere"
center = [0.5, 0.35, -0.4]
radius = 0.35
material = "red"
"#
    );
    caustic::io::scene::toml::parse(&text, Path::new("room.toml")).unwrap()
}

/// The mean luminance of `scene` rendered with `techniques` over `passes` passes.
pub(crate) fn mean_with(scene: &Scene, techniques: &str, passes: u32) -> f64 {
    let mut scene = scene.clone();
    scene.settings.techniques = Techniques::parse(techniques).unwrap();
    let image = RenderOptions::new()
        .passes(passes)
        .render(&scene)
        .unwrap()
        .image();
    mean_luminance(&image)
}

fn mean_luminance(image: &Image) -> f64 {
    let sum: f64 = image.pixels.iter().map(|p| f64::from(luminance(*p))).sum();
    sum / image.pixels.len() as f64
}

/// Asserts that `value` is within `tolerance` (relative) of `reference`.
pub(crate) fn assert_close(what: &str, value: f64, reference: f64, tolerance: f64) {
    let ratio = value / reference;
    eprintln!("{what}: mean {value:.5} against {reference:.5}, ratio {ratio:.4}");
    assert!(
        (ratio - 1.0).abs() <= tolerance,
        "{what}: mean ratio {ratio} (tolerance {tolerance})"
    );
}

#[test]
fn each_technique_alone_renders_the_diffuse_room_of_all_of_them() {
    // Path tracing, next-event estimation and light tracing can each render every path of a
    // diffuse room by themselves (connections alone cannot: nothing of the direct light;
    // merging alone neither: it merges only photons that a delta scattering sent, of which a
    // diffuse room has none). Their means agree with the combination's within their noise.
    let scene = room(false);
    let all = mean_with(&scene, "all", 64);
    for (alone, passes, tolerance) in [("nee", 64, 0.02), ("lt", 64, 0.02), ("pt", 256, 0.04)] {
        assert_close(alone, mean_with(&scene, alone, passes), all, tolerance);
    }
}

#[test]
fn switching_any_one_technique_off_keeps_the_glass_room_s_mean() {
    // With a glass ball the caustic on the floor needs path tracing (the light is an area),
    // light tracing or merging; each set below still has one of them.
    let scene = room(true);
    let all = mean_with(&scene, "all", 64);
    for without in [
        "nee,lt,bpt,vm",
        "pt,lt,bpt,vm",
        "pt,nee,bpt,vm",
        "pt,nee,lt,vm",
        "pt,nee,lt,bpt",
    ] {
        assert_close(without, mean_with(&scene, without, 64), all, 0.02);
    }
    // Next-event estimation with merging alone: the progressive integrator's split, the
    // caustic from merging only.
    assert_close("nee,vm", mean_with(&scene, "nee,vm", 64), all, 0.02);
}

#[test]
fn a_double_count_shows_in_the_mean() {
    // The tests above would see a path counted twice: adding the unweighted next-event
    // estimate to the combination (as a double count would) moves the mean far beyond their
    // tolerance.
    let scene = room(false);
    let all = mean_with(&scene, "all", 16);
    let nee = mean_with(&scene, "nee", 16);
    let emitters_seen = mean_with(&scene, "bpt", 16);
    // "bpt" alone renders only what the camera sees of the lamp and the paths of three or more
    // segments, so nee − (that) is at least the direct light: well over 2 % of the image.
    assert!(
        (all + (nee - emitters_seen)) / all > 1.1,
        "{all} {nee} {emitters_seen}"
    );
}

/// A camera inside a closed diffuse sphere of reflectance 0.5 and radius 1 with a point light
/// of intensity π at its centre: every wall point is lit by E = π directly, and the walls light
/// each other, so that L = (E/π)(ρ + ρ² + …) = ρ / (1 − ρ) = 1 everywhere.
pub(crate) fn furnace() -> Scene {
    // `furnace.rs`'s sphere, its camera at a quarter of the pixels, rendered by vcm to any
    // depth.
    let mut scene = crate::furnace::furnace(false);
    scene.camera.width = 24;
    scene.camera.height = 18;
    scene.settings = RenderSettings {
        integrator: Integrator::Vcm,
        max_depth: 64,
        rr_depth: 64,
        ..RenderSettings::default()
    };
    scene
}

#[test]
fn the_white_furnace_integrates_to_one_by_every_technique() {
    let scene = furnace();
    for (techniques, passes, tolerance) in [
        ("all", 32, 0.01),
        ("nee", 32, 0.01),
        ("nee,bpt", 32, 0.01),
        // Light tracing's splats land unevenly on 432 pixels: 2 % off at 32 passes, 0.01 %
        // at 512.
        ("lt", 128, 0.02),
    ] {
        assert_close(
            techniques,
            mean_with(&scene, techniques, passes),
            1.0,
            tolerance,
        );
    }
}

#[test]
fn a_pass_is_the_same_on_one_thread_and_on_two() {
    let (one, two) = crate::common::two_passes_on_one_and_two_threads(&room(true));
    assert_eq!(one.image().pixels, two.image().pixels);
}

/// Light tracing alone against Mitsuba's `ptracer` (the same technique) on the physically
/// based seed scene: the image mean and the caustic's within 2 %, the 4 × 4 block error within
/// what 64 passes of light tracing leave (its noise, measured: 19 %).
#[test]
fn light_tracing_alone_matches_mitsuba_s_particle_tracer() {
    let mut reference = Reference::load("seed_spheres_pbr");
    reference.scene.settings.integrator = Integrator::Vcm;
    reference.scene.settings.techniques = Techniques::parse("lt").unwrap();
    let image = RenderOptions::new()
        .passes(64)
        .render(&reference.scene)
        .unwrap()
        .image();
    let mask = &reference.mask;
    let whole = compare(&image, &reference.image, Some(mask), 0.0);
    let caustic = (214, 128, 250, 157);
    let caustic_ratio = region_mean(&image, Some(mask), caustic)
        / region_mean(&reference.image, Some(mask), caustic);
    let block = compare(
        &blocks(&image),
        &blocks(&reference.image),
        Some(&block_mask(mask, image.width)),
        0.0,
    );
    eprintln!(
        "light tracing: mean ratio {:.4}, caustic ratio {caustic_ratio:.4}, 4x4 block error {:.4}",
        whole.mean_ratio, block.relative_rmse
    );
    assert!((whole.mean_ratio - 1.0).abs() <= 0.02);
    assert!((caustic_ratio - 1.0).abs() <= 0.02);
    assert!(block.relative_rmse <= 0.25);
}

/// The combination against Mitsuba on the four validation scenes, over 4 × 4 blocks as
/// `validation.rs` holds the progressive integrator: error within the reference's noise + 3 %,
/// the mean and the caustic's within 1 %.
#[test]
fn the_combination_matches_mitsuba_on_the_validation_scenes() {
    for (name, caustic, passes) in [
        ("seed_spheres_pbr", (214, 128, 250, 157), 16),
        ("glass_sphere", (100, 110, 180, 160), 64),
        ("mirror_and_glass", (80, 40, 140, 82), 16),
        ("cornell_caustic", (225, 190, 260, 212), 32),
    ] {
        let crate::support::VcmComparison {
            reference,
            image,
            whole,
            block,
            allowed,
        } = crate::support::vcm_against_reference(name, passes, false);
        let mask = &reference.mask;
        let caustic_ratio = region_mean(&image, Some(mask), caustic)
            / region_mean(&reference.image, Some(mask), caustic);
        eprintln!(
            "{name} ({passes} passes): 4x4 block error {:.4} (allowed {allowed:.4}), per pixel {:.4}, mean ratio {:.4}, caustic ratio {caustic_ratio:.4}",
            block.relative_rmse, whole.relative_rmse, whole.mean_ratio
        );
        assert!((whole.mean_ratio - 1.0).abs() <= 0.01, "{name}");
        assert!((caustic_ratio - 1.0).abs() <= 0.01, "{name}");
        assert!(block.relative_rmse <= allowed, "{name}");
    }
}
