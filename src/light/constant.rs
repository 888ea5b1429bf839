//! Mitsuba's `constant` emitter: the same radiance from every direction at infinity.

use super::aim::EntryDisc;
use super::sample::{EmissionPdf, EmissionSample, LightSample};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::sampling::uniform_sphere;
use std::f32::consts::PI;

/// A uniform environment: radiance `radiance` (W/(m²·sr)) arrives from every direction, from
/// infinitely far away. Rays that leave the scene see it; it lights the scene like a sky of
/// one colour. Directions toward it are sampled uniformly over the sphere, as Mitsuba does.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstantLight {
    /// The radiance from every direction.
    pub radiance: Rgb,
}

impl ConstantLight {
    /// The density of [`ConstantLight::sample`] over solid angle: `1/(4π)`.
    pub const PDF: f32 = 1.0 / (4.0 * PI);

    /// A direction toward the light (uniform over the sphere) from two uniform numbers.
    #[inline]
    pub fn sample(&self, u: (f32, f32)) -> Vec3 {
        uniform_sphere(u.0, u.1)
    }

    /// `∫ L dω` over the sphere, `4π L`: the flux that enters the scene through a disc of
    /// radius `r` (photons of lights at infinity, [`EntryDisc`]) is
    /// `π r²` times it.
    pub fn radiance_integral(&self) -> Rgb {
        self.radiance * (4.0 * PI)
    }

    /// A direction toward the light seen from `at`, uniform over the sphere.
    #[inline]
    pub fn sample_li(&self, at: Vec3, u: (f32, f32)) -> LightSample {
        let wi = self.sample(u);
        LightSample::at_infinity(at, wi, self.radiance, self.radiance / Self::PDF, Self::PDF)
    }

    /// A ray entering the scene through `disc`, its direction uniform over the sphere from
    /// two uniform numbers `u`, its entry point from three more (`u_position`).
    #[inline]
    pub fn sample_emission(
        &self,
        disc: &EntryDisc,
        u: (f32, f32),
        u_position: [f32; 3],
    ) -> Option<EmissionSample> {
        disc.emission(-self.sample(u), self.radiance, Some(Self::PDF), u_position)
    }

    /// The densities of [`ConstantLight::sample_emission`] for a ray along the unit direction
    /// `d` through the point `point` (any point of its line).
    pub fn pdf_emission(&self, disc: &EntryDisc, point: Vec3, d: Vec3) -> EmissionPdf {
        EmissionPdf {
            position: disc.pdf(point, d),
            direction: Self::PDF,
        }
    }
}
