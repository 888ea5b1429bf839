//! Area lights (Mitsuba's `area`): a shape of the scene that emits from its front side.

use crate::color::Rgb;
use crate::geometry::shape::Shape;
use crate::sampling::hammersley;
use crate::texture::ColorValue;
use std::f32::consts::PI;

/// Samples of the quadrature that integrates a textured area light's radiance over its shape.
const FLUX_SAMPLES: u32 = 1 << 14;

/// A shape of the scene that emits radiance from its front side (the side its outward normal
/// points to), the same in every direction (Lambertian). The radiance may be a texture on the
/// shape's texture coordinates (Mitsuba's textured area emitter).
///
/// Points on it are sampled uniformly by area, whether or not the radiance varies: the
/// estimate stays unbiased (the radiance is looked up where the sample lands), and the
/// density is the one [`crate::integrator::lighting::area_light_pdf`] reports.
#[derive(Clone, Debug, PartialEq)]
pub struct AreaLight {
    /// Index of the emitting object in the scene.
    pub object: usize,
    /// Emitted radiance, W/(m²·sr): a constant, or a texture looked up at the point's uv.
    pub radiance: ColorValue,
}

impl AreaLight {
    /// Emitted flux `π ∫ L dA` over `shape` (the light's object's shape): `π L A` for a
    /// constant radiance, a stratified quadrature over the shape for a texture.
    pub fn flux(&self, shape: &Shape) -> Rgb {
        let Some(area) = shape.area() else {
            return Rgb::ZERO;
        };
        match &self.radiance {
            crate::texture::Textured::Constant(c) => *c * (PI * area),
            crate::texture::Textured::Texture(t) => {
                let mut sum = glam::DVec3::ZERO;
                for i in 0..FLUX_SAMPLES {
                    let (u, v) = hammersley(i, FLUX_SAMPLES, (0.5 / FLUX_SAMPLES as f32, 0.0));
                    if let Some(hit) = shape.sample_hit(u, v) {
                        sum += t
                            .eval_rgb(crate::texture::TexPoint::new(
                                shape.surface(&hit).uv,
                                hit.prim,
                            ))
                            .as_dvec3();
                    }
                }
                (sum / f64::from(FLUX_SAMPLES)).as_vec3a() * (PI * area)
            }
        }
    }
}
