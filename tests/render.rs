//! End-to-end renders of the shipped scenes: sane values, a visible caustic, determinism.

use caustic::film::Image;
use caustic::geometry::Vec3;
use caustic::io::scene::load_scene;
use caustic::progress::Progress;
use caustic::render::render;
use caustic::scene::Scene;
use std::path::Path;

fn seed_scene(width: u32, height: u32, photons: u64) -> Scene {
    let mut scene = load_scene(Path::new("scenes/seed-spheres.toml")).unwrap();
    scene.camera.width = width;
    scene.camera.height = height;
    scene.settings.photons = photons;
    scene
}

fn render_with_threads(scene: &Scene, threads: usize) -> Image {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| render(scene, &Progress::hidden()).image)
}

/// Mean luminance of the pixels within `radius` pixels of where `p` projects.
fn mean_around(scene: &Scene, image: &Image, p: Vec3, radius: f32) -> f32 {
    let (cx, cy) = scene
        .camera
        .rays()
        .project(p)
        .expect("point in front of the camera");
    let mut sum = 0.0;
    let mut n = 0;
    for y in 0..image.height {
        for x in 0..image.width {
            let (dx, dy) = (x as f32 + 0.5 - cx, y as f32 + 0.5 - cy);
            if dx * dx + dy * dy <= radius * radius {
                sum += caustic::color::luminance(image.get(x, y));
                n += 1;
            }
        }
    }
    assert!(n > 0, "no pixel around {p:?}");
    sum / n as f32
}

#[test]
fn seed_scene_renders_finite_values_with_a_bright_caustic_under_the_glass_sphere() {
    let scene = seed_scene(320, 240, 300_000);
    let image = render_with_threads(&scene, 2);
    assert!(image.pixels.iter().all(|p| p.is_finite()));
    assert!(image.pixels.iter().all(|p| p.min_element() >= 0.0));
    // The light at (0, 19, 0) shines through the ball's centre (2, 1, -1) onto the floor at
    // y = -5 around (2.67, -5, -1.33): the focused caustic.
    let caustic = mean_around(&scene, &image, Vec3::new(2.67, -5.0, -1.33), 4.0);
    // The floor well away from both spheres, at a similar distance from the light.
    let floor_right = mean_around(&scene, &image, Vec3::new(14.0, -5.0, -1.0), 4.0);
    let floor_front = mean_around(&scene, &image, Vec3::new(4.0, -5.0, 10.0), 4.0);
    assert!(
        caustic > 1.5 * floor_right && caustic > 1.5 * floor_front,
        "caustic {caustic}, floor {floor_right} / {floor_front}"
    );
    // Without photons the same spot is in the glass sphere's shadow: darker than the floor.
    let mut dark = scene.clone();
    dark.settings.photons = 0;
    let image = render_with_threads(&dark, 2);
    let shadowed = mean_around(&dark, &image, Vec3::new(2.67, -5.0, -1.33), 4.0);
    assert!(
        shadowed < floor_right,
        "shadow {shadowed}, floor {floor_right}"
    );
}

#[test]
fn same_seed_gives_a_bit_identical_image_on_one_and_two_threads() {
    let mut scene = seed_scene(96, 72, 50_000);
    scene.settings.samples_per_pixel = 4;
    let one = render_with_threads(&scene, 1);
    let two = render_with_threads(&scene, 2);
    assert!(one == two, "images differ between 1 and 2 threads");
    // And a different seed gives a different image (the seed is really used).
    scene.settings.seed = 1;
    let other = render_with_threads(&scene, 2);
    assert!(other != two);
}

#[test]
fn physically_based_renders_are_bit_identical_on_one_and_two_threads() {
    let mut scene = load_scene(Path::new("scenes/seed-spheres-pbr.toml")).unwrap();
    scene.camera.width = 64;
    scene.camera.height = 48;
    scene.settings.photons = 50_000;
    scene.settings.global_photons = 20_000;
    scene.settings.samples_per_pixel = 2;
    let one = render_with_threads(&scene, 1);
    let two = render_with_threads(&scene, 2);
    assert!(one == two, "images differ between 1 and 2 threads");
    assert!(
        one.pixels
            .iter()
            .all(|p| p.is_finite() && p.min_element() >= 0.0)
    );
}
