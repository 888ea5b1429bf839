//! Sampling the lights from a point (next-event estimation), shared by the physically based
//! camera passes: where to send a shadow ray, what arrives along it, and with what density, so
//! that the path tracer can weigh it against BSDF sampling (multiple importance sampling).

use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::light::Light;
use crate::scene::Scene;

/// One sampled point on a light, seen from a shading point.
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    /// The point on the light.
    pub point: Vec3,
    /// Unit direction from the shading point towards it.
    pub wi: Vec3,
    /// Distance to it.
    pub distance: f32,
    /// Incident radiance divided by the solid-angle density of the sample (for a point or spot
    /// light, intensity / distance²): what the BSDF term multiplies.
    pub contribution: Rgb,
    /// The solid-angle density of the sample, or 0 for a light that is a single point (which
    /// BSDF sampling can never hit, so it needs no weighing).
    pub pdf: f32,
}

/// A point on `light` as seen from `at`, from two uniform numbers; `None` when the light sends
/// nothing towards `at` (behind an area light, outside a spot's cone).
#[inline]
pub fn sample_light(scene: &Scene, light: &Light, at: Vec3, u: (f32, f32)) -> Option<LightSample> {
    match light {
        Light::Point(l) => {
            let to = l.position - at;
            let d2 = to.length_squared();
            let distance = d2.sqrt();
            Some(LightSample {
                point: l.position,
                wi: to / distance,
                distance,
                contribution: l.intensity / d2,
                pdf: 0.0,
            })
        }
        Light::Spot(l) => {
            let to = l.position - at;
            let d2 = to.length_squared();
            let distance = d2.sqrt();
            let falloff = l.falloff(-to.dot(l.frame.n) / distance);
            (falloff > 0.0).then(|| LightSample {
                point: l.position,
                wi: to / distance,
                distance,
                contribution: l.intensity * (falloff / d2),
                pdf: 0.0,
            })
        }
        Light::Area(l) => {
            let shape = &scene.objects[l.object].shape;
            let area = shape.area()?;
            let (y, n_y) = shape.sample(u.0, u.1)?;
            let to = y - at;
            let d2 = to.length_squared();
            let distance = d2.sqrt();
            let wi = to / distance;
            let cos_light = -wi.dot(n_y);
            if cos_light <= 0.0 || area <= 0.0 {
                return None;
            }
            // Sampling by area: pdf 1/A, i.e. d² / (A cos) per solid angle.
            let pdf = d2 / (area * cos_light);
            Some(LightSample {
                point: y,
                wi,
                distance,
                contribution: l.radiance / pdf,
                pdf,
            })
        }
    }
}

/// The solid-angle density with which [`sample_light`] picks the point `y` (outward normal
/// `n_y`) of the area light on object `object`, seen from `at`; 0 if that object is no light.
#[inline]
pub fn area_light_pdf(scene: &Scene, object: usize, at: Vec3, y: Vec3, n_y: Vec3) -> f32 {
    let Some(area) = scene.objects[object].shape.area() else {
        return 0.0;
    };
    let to = y - at;
    let d2 = to.length_squared();
    let cos_light = -to.dot(n_y) / d2.sqrt();
    if cos_light <= 0.0 || area <= 0.0 {
        return 0.0;
    }
    d2 / (area * cos_light)
}
