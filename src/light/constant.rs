//! Mitsuba's `constant` emitter: the same radiance from every direction at infinity.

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
    /// radius `r` (photons of lights at infinity, [`crate::photon::aim::EntryDisc`]) is
    /// `π r²` times it.
    pub fn radiance_integral(&self) -> Rgb {
        self.radiance * (4.0 * PI)
    }
}
