//! The isotropic point light (Mitsuba's `point`), with the seed's classic colours.

use crate::color::Rgb;
use crate::geometry::Vec3;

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
}
