//! Scene builders shared by the end-to-end tests.
#![allow(dead_code)]

use caustic::camera::Camera;
use caustic::color::Rgb;
use caustic::geometry::Vec3;
use caustic::geometry::shape::{Plane, Shape, Sphere};
use caustic::light::{Light, PointLight};
use caustic::material::{ClassicMaterial, Material};
use caustic::scene::{Object, RenderSettings, Scene};

/// A white point light of `energy` at `position`.
pub fn point_light(position: Vec3, energy: f32) -> Light {
    Light::Point(PointLight {
        position,
        intensity: Rgb::splat(energy / (4.0 * std::f32::consts::PI)),
        ambient: Rgb::ZERO,
        diffuse: Rgb::ONE,
        specular: Rgb::ONE,
    })
}

/// Lossless glass: everything refracts, nothing is reflected or absorbed.
pub fn lossless_glass(refractive_index: f32) -> Material {
    Material::Classic(ClassicMaterial {
        dispersion: None,
        color: Rgb::ONE,
        ambient: 0.0,
        diffuse: 0.0,
        specular: 0.0,
        specular_exponent: 1.0,
        reflectivity: 0.0,
        transparency: 1.0,
        refractive_index,
    })
}

/// A matte white surface.
pub fn matte() -> Material {
    Material::Classic(ClassicMaterial {
        dispersion: None,
        color: Rgb::ONE,
        ambient: 0.0,
        diffuse: 1.0,
        specular: 0.0,
        specular_exponent: 1.0,
        reflectivity: 0.0,
        transparency: 0.0,
        refractive_index: 1.0,
    })
}

/// A glass sphere of radius `radius` and index `n` at the origin over a matte floor at
/// `floor_y`, lit by a point light at `light`.
pub fn ball_over_floor(radius: f32, n: f32, floor_y: f32, light: Vec3, photons: u64) -> Scene {
    Scene {
        camera: Camera::pinhole(
            Vec3::new(0.0, 2.0, 10.0),
            Vec3::new(0.0, floor_y, 0.0),
            Vec3::Y,
            40.0,
            64,
            48,
        ),
        background: Rgb::ZERO,
        lights: vec![point_light(light, 1.0)],
        materials: vec![lossless_glass(n), matte()],
        objects: vec![
            Object::new(Shape::Sphere(Sphere::new(Vec3::ZERO, radius)), 0),
            Object::new(
                Shape::Plane(Plane::new(Vec3::new(0.0, floor_y, 0.0), Vec3::Y)),
                1,
            ),
        ],
        settings: RenderSettings {
            photons,
            ..RenderSettings::default()
        },
        media: Vec::new(),
        camera_medium: None,
        accel: Default::default(),
    }
}

/// Loads the scene at `path` with the default options; a failure names the file.
#[track_caller]
pub fn load(path: &std::path::Path) -> caustic::io::scene::Loaded {
    caustic::io::scene::load_scene_with(path, &caustic::io::scene::LoadOptions::default())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The image of `scene`, rendered as `caustic render` would (without a progress bar).
pub fn image(scene: &Scene) -> caustic::film::Image {
    caustic::render::render(scene, &caustic::progress::Progress::hidden()).image
}

/// Two passes of `scene` through the library, on one thread and on two: a pass must not
/// depend on how its work is split.
pub fn two_passes_on_one_and_two_threads(
    scene: &Scene,
) -> (caustic::render::PassRender, caustic::render::PassRender) {
    let on = |threads| {
        caustic::render::RenderOptions::new()
            .passes(2)
            .threads(threads)
            .render(scene)
            .unwrap()
    };
    (on(1), on(2))
}

/// `caustic render SCENE -o OUTPUT`, as a user runs it.
pub fn render_command(scene: &std::path::Path, output: &std::path::Path) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_caustic"))
        .arg("render")
        .arg(scene)
        .arg("-o")
        .arg(output)
        .output()
        .unwrap()
}

/// Runs `binary ARGS` and returns its wall time and peak resident memory (wait4's rusage:
/// the child is reaped there, not by `Child::wait`).
///
/// Linux counts in a child's peak the peak of the memory it was forked (or vforked, as
/// `Command` does) from, at its `exec`: this process's own peak. So a caller measuring a merge
/// must not hold the parts itself (see `merge_scaling::write_parts_elsewhere`).
#[allow(clippy::zombie_processes)]
pub fn measured(binary: &str, args: &[&str]) -> (std::time::Duration, u64) {
    let start = std::time::Instant::now();
    let child = std::process::Command::new(binary)
        .args(args)
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let mut status = 0;
    // SAFETY: an all-zero rusage is valid; wait4 fills it for our own child.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = unsafe { libc::wait4(child.id() as i32, &mut status, 0, &mut usage) };
    assert_eq!(pid, child.id() as i32);
    assert!(
        libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "{binary} {args:?} failed"
    );
    (start.elapsed(), usage.ru_maxrss as u64 * 1024)
}

/// Checks that `text` (an error message, a command's output) says every one of `words`.
#[track_caller]
pub fn assert_says(text: &str, words: &[&str]) {
    for w in words {
        assert!(text.contains(w), "`{w}` not in: {text}");
    }
}
