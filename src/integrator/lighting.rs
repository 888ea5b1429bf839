//! Sampling the lights from a point (next-event estimation), shared by the physically based
//! camera passes: where to send a shadow ray, what arrives along it, and with what density, so
//! that the path tracer can weigh it against BSDF sampling (multiple importance sampling).
//!
//! Every light kind is sampled here: point, spot and projector lights and directional light
//! are delta lights (one direction each, density reported as 0: BSDF sampling can never find
//! them); area lights by a uniform point on their shape ([`area_light_pdf`] its density per
//! solid angle); the environment map by its luminance-weighted density and the constant
//! environment uniformly over the sphere ([`infinite_light_pdf`]: what a BSDF-sampled ray
//! that leaves the scene is weighed with).

use crate::color::Rgb;
use crate::geometry::{Ray, Vec3};
use crate::light::{ConstantLight, Light};
use crate::scene::Scene;
use crate::texture::TexPoint;

/// One sampled point on a light, seen from a shading point.
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    /// The point on the light; for a light at infinity, a point one unit along `wi` (shadow
    /// rays toward it go on forever: use [`LightSample::shadow_ray`]).
    pub point: Vec3,
    /// Unit direction from the shading point towards it.
    pub wi: Vec3,
    /// Distance to it (infinite for lights at infinity).
    pub distance: f32,
    /// Incident radiance divided by the solid-angle density of the sample (for a point or spot
    /// light, intensity / distance²; for a directional light, its irradiance): what the BSDF
    /// term multiplies.
    pub contribution: Rgb,
    /// The solid-angle density of the sample, or 0 for a delta light (a point, a spot, a
    /// projector or a direction), which BSDF sampling can never hit, so it needs no weighing.
    pub pdf: f32,
}

impl LightSample {
    /// The shadow ray from the surface point `from` (geometric normal `normal`) toward the
    /// sample, with the distance within which an occluder blocks it (infinite for lights at
    /// infinity).
    #[inline]
    pub fn shadow_ray(&self, from: Vec3, normal: Vec3) -> (Ray, f32) {
        if self.distance.is_finite() {
            Ray::spawn_to(from, normal, self.point)
        } else {
            (Ray::spawn(from, normal, self.wi), f32::INFINITY)
        }
    }
}

/// A point on `light` as seen from `at`, from two uniform numbers; `None` when the light sends
/// nothing towards `at` (behind an area light, outside a spot's cone or a projector's image,
/// a black environment).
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
            let intensity = l.emitted(-to / distance);
            (intensity.max_element() > 0.0).then(|| LightSample {
                point: l.position,
                wi: to / distance,
                distance,
                contribution: intensity / d2,
                pdf: 0.0,
            })
        }
        Light::Projector(l) => {
            let to = l.position - at;
            let d2 = to.length_squared();
            let distance = d2.sqrt();
            let wi = to / distance;
            let intensity = l.intensity(-wi);
            (intensity.max_element() > 0.0).then(|| LightSample {
                point: l.position,
                wi,
                distance,
                contribution: intensity / d2,
                pdf: 0.0,
            })
        }
        Light::Area(l) => {
            let shape = &scene.objects[l.object].shape;
            let area = shape.area()?;
            let hit = shape.sample_hit(u.0, u.1)?;
            let (y, n_y) = (hit.point, hit.normal);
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
            let radiance = l
                .radiance
                .eval_with(|| TexPoint::new(shape.surface(&hit).uv, hit.prim));
            Some(LightSample {
                point: y,
                wi,
                distance,
                contribution: radiance / pdf,
                pdf,
            })
        }
        Light::Environment(l) => {
            let (wi, radiance, pdf) = l.sample(u)?;
            Some(at_infinity(at, wi, radiance / pdf, pdf))
        }
        Light::Constant(l) => {
            let wi = l.sample(u);
            Some(at_infinity(
                at,
                wi,
                l.radiance / ConstantLight::PDF,
                ConstantLight::PDF,
            ))
        }
        Light::Directional(l) => Some(at_infinity(at, -l.direction, l.irradiance, 0.0)),
    }
}

/// A sample of a light at infinity in the direction `wi`.
#[inline]
fn at_infinity(at: Vec3, wi: Vec3, contribution: Rgb, pdf: f32) -> LightSample {
    LightSample {
        point: at + wi,
        wi,
        distance: f32::INFINITY,
        contribution,
        pdf,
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

/// The solid-angle density with which [`sample_light`] picks the unit direction `d` toward
/// `light`, a light seen at infinity (environment or constant); 0 for the others.
#[inline]
pub fn infinite_light_pdf(light: &Light, d: Vec3) -> f32 {
    match light {
        Light::Environment(l) => l.pdf(d),
        Light::Constant(_) => ConstantLight::PDF,
        _ => 0.0,
    }
}
