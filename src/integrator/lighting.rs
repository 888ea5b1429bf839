//! Sampling the lights from a point (next-event estimation), shared by the physically based
//! camera passes: where to send a shadow ray, what arrives along it, and with what density, so
//! that the path tracer can weigh it against BSDF sampling (multiple importance sampling).
//!
//! The lights sample themselves ([`Light::sample_li`], [`Light::pdf_li`]); these are the
//! integrators' names for them.

use crate::geometry::Vec3;
pub use crate::light::LightSample;
use crate::light::{AreaLight, Light};
use crate::scene::Scene;

/// A point on `light` as seen from `at`, from two uniform numbers ([`Light::sample_li`]).
#[inline]
pub fn sample_light(scene: &Scene, light: &Light, at: Vec3, u: (f32, f32)) -> Option<LightSample> {
    light.sample_li(scene, at, u)
}

/// The solid-angle density with which [`sample_light`] picks the point `y` (outward normal
/// `n_y`) of the area light on object `object`, seen from `at` ([`AreaLight::pdf_li`]); 0 if
/// that object is no light.
#[inline]
pub fn area_light_pdf(scene: &Scene, object: usize, at: Vec3, y: Vec3, n_y: Vec3) -> f32 {
    AreaLight::pdf_li(&scene.objects[object].shape, at, y, n_y)
}

/// The solid-angle density with which [`sample_light`] picks the unit direction `d` toward
/// `light`, a light seen at infinity (environment or constant); 0 for the others
/// ([`Light::pdf_li_direction`]).
#[inline]
pub fn infinite_light_pdf(light: &Light, d: Vec3) -> f32 {
    light.pdf_li_direction(d)
}
