//! White-furnace tests of the physically based mode: a camera inside a closed diffuse sphere of
//! reflectance ρ = 0.5 and radius 1 with a point light of intensity π at its centre.
//!
//! Every wall point receives irradiance E = I / R² = π straight from the light, so the direct
//! light alone gives radiance ρE/π = 0.5 everywhere. The walls also light each other, each
//! bounce adding ρ times the last: L = (E/π)(ρ + ρ² + …) = ρ/(1 − ρ) = 1. So:
//! - global map off: only the first term, L = 0.5;
//! - global map on (final gather): the whole series, L = 1.
//!
//! Each is checked within 2 % over the image.

use caustic::camera::Camera;
use caustic::color::Rgb;
use caustic::geometry::Vec3;
use caustic::geometry::shape::{Shape, Sphere};
use caustic::light::{Light, PointLight};
use caustic::material::{Diffuse, Material};
use caustic::progress::Progress;
use caustic::render::render;
use caustic::scene::{Integrator, Object, RenderSettings, Scene};
use std::f32::consts::PI;

pub(crate) fn furnace(global_map: bool) -> Scene {
    Scene {
        camera: Camera::pinhole(
            Vec3::new(0.1, -0.2, 0.4),
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::Y,
            70.0,
            40,
            30,
        ),
        background: Rgb::ZERO,
        lights: vec![Light::Point(PointLight {
            position: Vec3::ZERO,
            intensity: Rgb::splat(PI),
            ambient: Rgb::ZERO,
            diffuse: Rgb::ONE,
            specular: Rgb::ONE,
        })],
        materials: vec![Material::Diffuse(Diffuse {
            reflectance: Rgb::splat(0.5).into(),
            two_sided: true,
        })],
        objects: vec![Object::new(Shape::Sphere(Sphere::new(Vec3::ZERO, 1.0)), 0)],
        settings: RenderSettings {
            integrator: Integrator::PhotonMapping,
            global_map,
            photons: 400_000,
            samples_per_pixel: 4,
            final_gather_rays: 8,
            global_gather_count: 200,
            gather_radius: 0.5,
            max_photon_bounces: 64,
            ..RenderSettings::default()
        },
        media: Vec::new(),
        camera_medium: None,
        accel: Default::default(),
    }
}

fn mean_and_spread(scene: &Scene) -> (f32, f32, f32) {
    let image = render(scene, &Progress::hidden()).image;
    let values: Vec<f32> = image.pixels.iter().map(|p| p.x).collect();
    // All three channels are the same colour-free quantity.
    for p in &image.pixels {
        assert!((p.x - p.y).abs() < 1e-6 && (p.x - p.z).abs() < 1e-6);
    }
    let mean = values.iter().sum::<f32>() / values.len() as f32;
    let min = values.iter().cloned().fold(f32::INFINITY, f32::min);
    let max = values.iter().cloned().fold(0.0, f32::max);
    (mean, min, max)
}

#[test]
fn direct_light_alone_gives_half() {
    let (mean, min, max) = mean_and_spread(&furnace(false));
    assert!((mean - 0.5).abs() < 0.01, "mean {mean}");
    // Direct light is computed exactly: every pixel sees 0.5.
    assert!(min > 0.49 && max < 0.51, "range {min}..{max}");
}

#[test]
fn the_global_map_adds_the_whole_interreflection_series() {
    let (mean, min, max) = mean_and_spread(&furnace(true));
    assert!((mean - 1.0).abs() < 0.02, "mean {mean}");
    assert!(min > 0.85 && max < 1.15, "range {min}..{max}");
}
