//! Builds a scene in code — a glass ball over a floor under a point light, physically based —
//! renders it, and checks that the ball casts a caustic: the floor under the ball is brighter
//! than the floor beside it.
//!
//! ```text
//! cargo run --release --example build_scene -- [OUT]
//! ```

use caustic::camera::Camera;
use caustic::color::Rgb;
use caustic::geometry::Vec3;
use caustic::geometry::shape::{Plane, Shape, Sphere};
use caustic::light::{Light, PointLight};
use caustic::material::{Dielectric, Diffuse, Material};
use caustic::progress::Progress;
use caustic::scene::{Integrator, Object, RenderSettings, Scene};

/// The camera's vertical field of view.
const FOV_Y_DEGREES: f32 = 40.0;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "build_scene.exr".into());

    let materials = vec![
        Material::Diffuse(Diffuse::new(Rgb::splat(0.6))),
        Material::Dielectric(Dielectric::clear(1.5)),
    ];
    let scene = Scene {
        camera: Camera::pinhole(
            Vec3::new(0.0, 4.0, 6.0),
            Vec3::ZERO,
            Vec3::Y,
            FOV_Y_DEGREES,
            160,
            120,
        ),
        background: Rgb::ZERO,
        lights: vec![Light::Point(PointLight {
            position: Vec3::new(0.0, 6.0, 0.0),
            intensity: Rgb::splat(20.0),
            // The classic (Whitted) colours; the physically based pass does not read them.
            ambient: Rgb::ZERO,
            diffuse: Rgb::ONE,
            specular: Rgb::ONE,
        })],
        materials,
        objects: vec![
            Object::new(Shape::Plane(Plane::new(Vec3::ZERO, Vec3::Y)), 0),
            Object::new(Shape::Sphere(Sphere::new(Vec3::new(0.0, 1.5, 0.0), 1.0)), 1),
        ],
        settings: RenderSettings {
            integrator: Integrator::PhotonMapping,
            photons: 200_000,
            samples_per_pixel: 4,
            gather_radius: 0.2,
            ..RenderSettings::default()
        },
        media: Vec::new(),
        camera_medium: None,
        accel: Default::default(),
    };

    let rendered = caustic::render::render(&scene, &Progress::hidden());
    caustic::io::image::write_image(&rendered.image, std::path::Path::new(&out), 0.0)?;

    // The light is straight above the ball, so the ball focuses it on the floor below its
    // centre; the camera sees that spot through nothing but air.
    let floor_at = |x: f32, z: f32| pixel_of(&scene.camera, Vec3::new(x, 0.0, z));
    let (under, beside) = (floor_at(0.0, 0.0), floor_at(2.2, 0.0));
    let mean = |(x, y): (u32, u32)| {
        let mut sum = 0.0;
        for dy in 0..3 {
            for dx in 0..3 {
                sum += caustic::color::luminance(rendered.image.get(x + dx - 1, y + dy - 1));
            }
        }
        sum / 9.0
    };
    let (bright, plain) = (mean(under), mean(beside));
    println!("{out}: floor under the ball {bright:.3}, beside it {plain:.3}");
    if bright <= 2.0 * plain {
        return Err("no caustic under the ball".into());
    }
    Ok(())
}

/// The pixel a world point projects to through the pinhole camera.
fn pixel_of(camera: &Camera, p: Vec3) -> (u32, u32) {
    let forward = (camera.look_at - camera.position).normalize();
    let right = forward.cross(camera.up).normalize();
    let up = right.cross(forward);
    let d = p - camera.position;
    let tan_half = (FOV_Y_DEGREES.to_radians() * 0.5).tan();
    let aspect = camera.width as f32 / camera.height as f32;
    let sx = d.dot(right) / d.dot(forward) / (tan_half * aspect);
    let sy = d.dot(up) / d.dot(forward) / tan_half;
    let x = (sx + 1.0) * 0.5 * camera.width as f32;
    let y = (1.0 - sy) * 0.5 * camera.height as f32;
    (x as u32, y as u32)
}
