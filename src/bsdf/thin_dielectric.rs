//! A thin dielectric sheet (Mitsuba's `thindielectric`): a window pane of negligible thickness,
//! modelled as two parallel interfaces with the light bouncing between them any number of
//! times. With `R` the single-interface Fresnel reflectance at the angle of incidence, the
//! sheet reflects `R + T R T + T R³ T + … = 2R / (1 + R)` and transmits the rest, straight
//! through and undeviated (the two refractions cancel): a delta reflection and a null
//! transmission, on both sides alike.
//!
//! | Mitsuba parameter | here | default |
//! | --- | --- | --- |
//! | `int_ior`, `ext_ior` | [`ThinDielectric::eta`] | `bk7`, `air` |
//! | `specular_reflectance`, `specular_transmittance` | tints | 1 |

use super::dielectric::DeltaBranch;
use super::dielectric::tints;
use super::fresnel::fresnel;
use super::{BsdfSample, Lobes, reflect_local};
use crate::geometry::Vec3;
use crate::plugin::{Properties, Read};
use crate::texture::{ColorValue, TexPoint};

/// The parameters of Mitsuba's `thindielectric`, read by
/// [`ThinDielectric::from_properties`].
///
#[doc = include_str!("thin_dielectric.md")]
pub const PARAMETERS: &str = include_str!("thin_dielectric.md");

/// Thin dielectric sheet.
#[derive(Clone, Debug, PartialEq)]
pub struct ThinDielectric {
    /// Relative index of the sheet, inside over outside.
    pub eta: f32,
    /// The indices' variation with wavelength (`None` for constant indices). A thin sheet does
    /// not bend light, so it changes only how much each wavelength reflects, which the
    /// spectral Whitted mode takes at the RGB index (docs/spectral.md).
    pub dispersion: Option<std::sync::Arc<crate::spectrum::ior::Dispersion>>,
    /// Factor on the reflected part.
    pub specular_reflectance: ColorValue,
    /// Factor on the transmitted part.
    pub specular_transmittance: ColorValue,
}

impl ThinDielectric {
    /// Mitsuba's `thindielectric` from its description ([`PARAMETERS`]).
    pub fn from_properties(p: &Properties) -> Read<Self> {
        let (specular_reflectance, specular_transmittance) = tints(p)?;
        let (int, ext) = super::dielectric::indices(p)?;
        Ok(Self {
            eta: int.rgb_index() / ext.rgb_index(),
            dispersion: crate::spectrum::ior::Dispersion::of(int, ext),
            specular_reflectance,
            specular_transmittance,
        })
    }

    /// The lobes it has.
    pub fn lobes(&self) -> Lobes {
        Lobes::DELTA_REFLECTION | Lobes::PASS_THROUGH
    }

    /// The sheet's reflectance with every inter-reflection summed, at `|cos θ|`.
    #[inline]
    pub fn reflectance(&self, cos: f32) -> f32 {
        let r = fresnel(cos.abs(), self.eta).reflectance;
        r * 2.0 / (1.0 + r)
    }

    /// Reflection with probability `R'`, straight through otherwise.
    pub fn sample(&self, wo: Vec3, u_lobe: f32, mask: Lobes, at: TexPoint) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let r = self.reflectance(wo.z);
        let t = 1.0 - r;
        let has_r = mask.contains(Lobes::DELTA_REFLECTION);
        let has_t = mask.contains(Lobes::PASS_THROUGH);
        let (reflect, weight, pdf) = match (has_r, has_t) {
            (true, true) => {
                let reflect = u_lobe <= r;
                (reflect, 1.0, if reflect { r } else { t })
            }
            (true, false) => (true, r, 1.0),
            (false, true) => (false, t, 1.0),
            (false, false) => return None,
        };
        if pdf <= 0.0 {
            return None;
        }
        Some(if reflect {
            BsdfSample {
                wi: reflect_local(wo),
                weight: self.specular_reflectance.eval(at) * weight,
                pdf,
                lobe: Lobes::DELTA_REFLECTION,
                eta: 1.0,
            }
        } else {
            BsdfSample {
                wi: -wo,
                weight: self.specular_transmittance.eval(at) * weight,
                pdf,
                lobe: Lobes::PASS_THROUGH,
                eta: 1.0,
            }
        })
    }

    /// Both directions with their full weights.
    pub fn branches(&self, wo: Vec3, at: TexPoint) -> [Option<DeltaBranch>; 2] {
        if wo.z == 0.0 {
            return [None, None];
        }
        let r = self.reflectance(wo.z);
        [
            Some(DeltaBranch {
                wi: reflect_local(wo),
                weight: self.specular_reflectance.eval(at) * r,
                lobe: Lobes::DELTA_REFLECTION,
            }),
            Some(DeltaBranch {
                wi: -wo,
                weight: self.specular_transmittance.eval(at) * (1.0 - r),
                lobe: Lobes::PASS_THROUGH,
            }),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::Rgb;

    #[test]
    fn the_series_of_inter_reflections_sums_to_its_closed_form() {
        let sheet = ThinDielectric {
            dispersion: None,
            eta: 1.5,
            specular_reflectance: Rgb::ONE.into(),
            specular_transmittance: Rgb::ONE.into(),
        };
        for cos in [1.0f32, 0.6, 0.2] {
            let r = fresnel(cos, 1.5).reflectance;
            let t = 1.0 - r;
            // R + T² R (1 + R² + R⁴ + …), summed term by term.
            let mut series = r;
            let mut term = t * t * r;
            for _ in 0..200 {
                series += term;
                term *= r * r;
            }
            assert!((sheet.reflectance(cos) - series).abs() < 1e-6, "{cos}");
            assert!((sheet.reflectance(-cos) - series).abs() < 1e-6, "back side");
        }
        // At normal incidence on glass: 2 · 0.04 / 1.04.
        assert!((sheet.reflectance(1.0) - 0.08 / 1.04).abs() < 1e-6);
    }
}

#[cfg(test)]
mod harness {
    use super::*;
    use crate::bsdf::BsdfContext;
    use crate::bsdf::testing::{albedos, check_material};
    use crate::color::Rgb;
    use crate::material::Material;

    #[test]
    fn a_lossless_sheet_passes_every_photon_on() {
        let m = Material::ThinDielectric(ThinDielectric {
            dispersion: None,
            eta: 1.5,
            specular_reflectance: Rgb::ONE.into(),
            specular_transmittance: Rgb::ONE.into(),
        });
        check_material(&m, true);
        for ctx in [BsdfContext::IMPORTANCE, BsdfContext::RADIANCE] {
            for (theta, a, _) in albedos(&m, &[0.0, 50.0, 85.0, 120.0, 180.0], ctx) {
                // No refraction into a volume: radiance is not compressed either.
                assert!((a - Rgb::ONE).abs().max_element() < 1e-6, "{theta}°: {a}");
            }
        }
    }
}
