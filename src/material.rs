//! Surface materials.
//!
//! The seed's model is the classic Whitted/Phong one: colour plus ambient, diffuse, specular
//! coefficients, a specular exponent, and the weights of the reflected and refracted rays.

use crate::color::Rgb;

/// How a surface responds to light.
#[derive(Clone, Debug, PartialEq)]
pub enum Material {
    /// The seed's classic model (Whitted 1980 with Phong highlights).
    Classic(ClassicMaterial),
}

/// The seed's material parameters. Reflectivity and transparency are the weights of the
/// mirror and refracted rays; a surface with transparency > 0 lets photons through.
#[derive(Clone, Debug, PartialEq)]
pub struct ClassicMaterial {
    /// Surface colour (multiplies ambient and diffuse light).
    pub color: Rgb,
    /// Ambient coefficient.
    pub ambient: f32,
    /// Diffuse (Lambert) coefficient.
    pub diffuse: f32,
    /// Specular (Phong) coefficient.
    pub specular: f32,
    /// Phong exponent.
    pub specular_exponent: f32,
    /// Weight of the mirror ray, in [0, 1].
    pub reflectivity: f32,
    /// Weight of the refracted ray, in [0, 1].
    pub transparency: f32,
    /// Index of refraction of the inside, at least 1.
    pub refractive_index: f32,
}

impl Default for ClassicMaterial {
    fn default() -> Self {
        Self {
            color: Rgb::ONE,
            ambient: 0.1,
            diffuse: 0.8,
            specular: 0.0,
            specular_exponent: 32.0,
            reflectivity: 0.0,
            transparency: 0.0,
            refractive_index: 1.0,
        }
    }
}

impl ClassicMaterial {
    /// Whether photons and camera rays pass through it.
    pub fn is_transparent(&self) -> bool {
        self.transparency > 0.0
    }

    /// Whether it mirrors photons and camera rays.
    pub fn is_reflective(&self) -> bool {
        self.reflectivity > 0.0
    }
}
