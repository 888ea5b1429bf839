//! Mitsuba's `directional` emitter: parallel light from infinitely far away (a distant sun).

use super::aim::EntryDisc;
use super::sample::{EmissionPdf, EmissionSample, LightSample};
use crate::color::Rgb;
use crate::geometry::Vec3;

/// Parallel light travelling along `direction`, giving the irradiance `irradiance` (W/m²) on a
/// surface facing it. A delta light: it is found only by next-event estimation (a ray that
/// leaves the scene never sees it) and its photons all travel one way.
#[derive(Clone, Debug, PartialEq)]
pub struct DirectionalLight {
    /// The unit direction the light travels in (Mitsuba's `direction`: from the light toward
    /// the scene).
    pub direction: Vec3,
    /// Irradiance on a surface normal to the direction, W/m².
    pub irradiance: Rgb,
}

impl DirectionalLight {
    /// The light seen from `at`: its one direction, its irradiance.
    #[inline]
    pub fn sample_li(&self, at: Vec3) -> LightSample {
        LightSample {
            delta: true,
            ..LightSample::at_infinity(at, -self.direction, self.irradiance, self.irradiance, 0.0)
        }
    }

    /// A ray entering the scene through `disc` along the light's direction, its entry point
    /// from three uniform numbers (the third picking an aimed disc's target).
    #[inline]
    pub fn sample_emission(
        &self,
        disc: &EntryDisc,
        u_position: [f32; 3],
    ) -> Option<EmissionSample> {
        disc.emission(self.direction, self.irradiance, None, u_position)
    }

    /// The densities of [`DirectionalLight::sample_emission`] for a ray through the point
    /// `point` (any point of its line) along the light's direction: the disc's by area, and a
    /// delta direction.
    pub fn pdf_emission(&self, disc: &EntryDisc, point: Vec3) -> EmissionPdf {
        EmissionPdf {
            position: disc.pdf(point, self.direction),
            direction: 1.0,
        }
    }
}
