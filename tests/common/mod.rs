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
