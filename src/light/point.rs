//! The isotropic point light (Mitsuba's `point`), with the seed's classic colours.

use super::sample::{EmissionPdf, EmissionSample, LightSample};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::sampling::uniform_sphere;
use std::f32::consts::PI;

/// An isotropic point emitter: radiant intensity `intensity` (W/sr) in every direction, flux
/// `4π · intensity`.
///
/// The seed's classic point light is the same light with three extra colours (ambient,
/// diffuse, specular) that only the classic Whitted shading reads; its "energy" is its flux.
#[derive(Clone, Debug, PartialEq)]
pub struct PointLight {
    /// Position in world space.
    pub position: Vec3,
    /// Radiant intensity in W/sr (RGB); the flux is `4π · intensity`.
    pub intensity: Rgb,
    /// Classic shading: ambient light colour.
    pub ambient: Rgb,
    /// Classic shading: diffuse light colour.
    pub diffuse: Rgb,
    /// Classic shading: specular light colour.
    pub specular: Rgb,
}

impl PointLight {
    /// Emitted flux, `4π · intensity`.
    pub fn flux(&self) -> Rgb {
        self.intensity * (4.0 * std::f32::consts::PI)
    }

    /// The light seen from `at`: its one direction, intensity / distance².
    #[inline]
    pub fn sample_li(&self, at: Vec3) -> LightSample {
        let to = self.position - at;
        let d2 = to.length_squared();
        let distance = d2.sqrt();
        LightSample::delta(self.position, to / distance, distance, self.intensity / d2)
    }

    /// A ray leaving the light, uniform over the sphere of directions, from two uniform
    /// numbers.
    #[inline]
    pub fn sample_emission(&self, u: (f32, f32)) -> EmissionSample {
        self.emission_toward(uniform_sphere(u.0, u.1), 4.0 * PI)
    }

    /// A ray leaving the light along `dir`, drawn by another sampler with the density
    /// `1 / solid_angle` (a projection map's).
    #[inline]
    pub fn emission_toward(&self, dir: Vec3, solid_angle: f32) -> EmissionSample {
        EmissionSample::from_point(self.position, dir, self.intensity, solid_angle, false)
    }

    /// The densities of [`PointLight::sample_emission`]: a delta position, `1/(4π)` over
    /// directions.
    pub fn pdf_emission(&self) -> EmissionPdf {
        EmissionPdf {
            position: 1.0,
            direction: 1.0 / (4.0 * PI),
        }
    }
}
