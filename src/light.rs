//! Light sources.

use crate::color::Rgb;
use crate::geometry::Vec3;

/// The seed's point light: a position, the energy its photons share, and the colours it
/// contributes to the classic ambient, diffuse and specular terms.
#[derive(Clone, Debug, PartialEq)]
pub struct PointLight {
    /// Position in world space.
    pub position: Vec3,
    /// Colour of the emitted photons (their energy is `energy * color`).
    pub color: Rgb,
    /// Total energy shared by this light's photons.
    pub energy: f32,
    /// Ambient light colour (the seed's light "ambient").
    pub ambient: Rgb,
    /// Diffuse light colour.
    pub diffuse: Rgb,
    /// Specular light colour.
    pub specular: Rgb,
}

/// Any light source.
#[derive(Clone, Debug, PartialEq)]
pub enum Light {
    /// An isotropic point emitter.
    Point(PointLight),
}

impl Light {
    /// Position of the light's emitting point.
    pub fn position(&self) -> Vec3 {
        match self {
            Light::Point(l) => l.position,
        }
    }

    /// Total photon energy (RGB) the light emits.
    pub fn photon_energy(&self) -> Rgb {
        match self {
            Light::Point(l) => l.color * l.energy,
        }
    }
}
