//! A rough dielectric interface (Mitsuba's `roughdielectric`): frosted glass, as Walter et al.
//! 2007 model it and Mitsuba 3 writes it. Light meets a microfacet of normal `m` and is
//! reflected with the dielectric Fresnel reflectance `F(wo·m)`, else refracted through it:
//!
//! - reflection: `f = F D G / (4 |cos θo| |cos θi|)`, `h = normalize(wo + wi)`;
//! - transmission: `f = (1 − F) D G η² |wo·h| |wi·h| / (|cos θo| |cos θi| (wo·h + η wi·h)²)`
//!   with `η = η(wi's side) / η(wo's side)` and `h = normalize(wo + η wi)`, times `1/η²` in
//!   radiance mode (radiance is compressed into the denser medium) and not in importance mode:
//!   the adjoint of the radiance BTDF, so that `f_importance(wo, wi) = f_radiance(wi, wo)`.
//!
//! Both sides are the same interface seen from its two media. Sampling draws a visible normal
//! and then reflection with probability `F`, as the smooth dielectric does.
//!
//! | Mitsuba parameter | here | default |
//! | --- | --- | --- |
//! | `int_ior`, `ext_ior` | [`RoughDielectric::eta`] (their ratio) | `bk7`, `air` |
//! | `distribution`, `alpha`, `alpha_u`, `alpha_v`, `sample_visible` | [`RoughDielectric::distribution`] | beckmann, 0.1, true |
//! | `specular_reflectance`, `specular_transmittance` | tints | 1 |

use super::dielectric::{absorption, tints};
use super::fresnel::{fresnel, reflect_about, refract_about};
use super::microfacet::{Microfacet, Roughness};
use super::{BsdfSample, ClassicParts, Lobes, TransportMode, Uniforms};
use crate::color::Rgb;
use crate::color::luminance;
use crate::geometry::Vec3;
use crate::plugin::{Properties, Read};
use crate::texture::{ColorValue, TexPoint};

/// The parameters of Mitsuba's `roughdielectric`, read by
/// [`RoughDielectric::from_properties`].
///
#[doc = include_str!("rough_dielectric.md")]
pub const PARAMETERS: &str = include_str!("rough_dielectric.md");

/// Rough dielectric interface.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughDielectric {
    /// The distribution of microfacet normals (its roughness may be textured).
    pub distribution: Roughness,
    /// Relative index of refraction, inside over outside (`int_ior / ext_ior`).
    pub eta: f32,
    /// The indices' variation with wavelength, which only a spectral render sees (`None` for
    /// constant indices); an RGB render takes the one index above.
    pub dispersion: Option<std::sync::Arc<crate::spectrum::ior::Dispersion>>,
    /// Factor on the reflected part (1 is physical; a texture in Mitsuba).
    pub specular_reflectance: ColorValue,
    /// Factor on the transmitted part (1 is physical; a texture in Mitsuba).
    pub specular_transmittance: ColorValue,
    /// Absorption coefficient inside, per world unit (Beer–Lambert), as for the smooth
    /// dielectric.
    pub absorption: Rgb,
}

/// The generalised half vector of a pair of directions, turned to the outside, and whether
/// the pair is a reflection; with `eta` the relative index `η(wi's side) / η(wo's side)`.
#[inline]
pub(crate) fn half_vector(wo: Vec3, wi: Vec3, eta_inside: f32) -> (Vec3, bool, f32) {
    let reflect = wo.z * wi.z > 0.0;
    let eta = if wo.z > 0.0 {
        eta_inside
    } else {
        1.0 / eta_inside
    };
    let h = (wo + wi * if reflect { 1.0 } else { eta }).normalize();
    let h = if h.z < 0.0 { -h } else { h };
    (h, reflect, eta)
}

impl RoughDielectric {
    /// Mitsuba's `roughdielectric` from its description ([`PARAMETERS`]); its two indices of
    /// refraction must differ.
    pub fn from_properties(p: &Properties) -> Read<Self> {
        let (specular_reflectance, specular_transmittance) = tints(p)?;
        let (int, ext) = super::dielectric::indices(p)?;
        let (int_ior, ext_ior) = (int.rgb_index(), ext.rgb_index());
        p.check_iors_differ(int_ior, ext_ior, &["int_ior", "ext_ior"])?;
        Ok(Self {
            distribution: Roughness::from_properties(p, false)?,
            eta: int_ior / ext_ior,
            dispersion: crate::spectrum::ior::Dispersion::of(int, ext),
            specular_reflectance,
            specular_transmittance,
            absorption: absorption(p)?,
        })
    }

    /// How the classic model sees it where the light leaves at `cos_o` (signed: negative from
    /// the inside): its smooth limit, the Fresnel-weighted mirror and refraction.
    pub(crate) fn classic_parts(&self, cos_o: f32) -> ClassicParts {
        let f = fresnel(cos_o, self.eta).reflectance;
        ClassicParts {
            mirror: f * luminance(self.specular_reflectance.mean()),
            transmit: (1.0 - f) * luminance(self.specular_transmittance.mean()),
            eta: self.eta,
            ..ClassicParts::NONE
        }
    }

    /// The lobes it has.
    pub fn lobes(&self) -> Lobes {
        Lobes::GLOSSY_REFLECTION | Lobes::GLOSSY_TRANSMISSION
    }

    /// `f(wo, wi)` of the lobes in `mask`.
    pub fn eval(&self, wo: Vec3, wi: Vec3, mask: Lobes, mode: TransportMode, at: TexPoint) -> Rgb {
        if wo.z == 0.0 || wi.z == 0.0 || !wo.is_finite() {
            return Rgb::ZERO;
        }
        let (h, reflect, eta) = half_vector(wo, wi, self.eta);
        if reflect && !mask.contains(Lobes::GLOSSY_REFLECTION)
            || !reflect && !mask.contains(Lobes::GLOSSY_TRANSMISSION)
        {
            return Rgb::ZERO;
        }
        let distribution = self.distribution.at(at);
        let d = distribution.eval(h);
        let g = distribution.g(wo, wi, h);
        if d == 0.0 || g == 0.0 {
            return Rgb::ZERO;
        }
        let f = fresnel(wo.dot(h), self.eta).reflectance;
        if reflect {
            self.specular_reflectance.eval(at) * (f * d * g / (4.0 * (wo.z * wi.z).abs()))
        } else {
            let scale = match mode {
                TransportMode::Radiance => 1.0 / (eta * eta),
                TransportMode::Importance => 1.0,
            };
            let (dot_o, dot_i) = (wo.dot(h), wi.dot(h));
            let denom = dot_o + eta * dot_i;
            let value = (scale * (1.0 - f) * d * g * eta * eta * dot_o * dot_i
                / (wo.z * wi.z * denom * denom))
                .abs();
            self.specular_transmittance.eval(at) * value
        }
    }

    /// The density of [`Self::sample`] with the lobes in `mask`.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, mask: Lobes, at: TexPoint) -> f32 {
        if wo.z == 0.0 || wi.z == 0.0 || !wo.is_finite() {
            return 0.0;
        }
        let has_r = mask.contains(Lobes::GLOSSY_REFLECTION);
        let has_t = mask.contains(Lobes::GLOSSY_TRANSMISSION);
        let (h, reflect, eta) = half_vector(wo, wi, self.eta);
        if reflect && !has_r || !reflect && !has_t {
            return 0.0;
        }
        let (dot_o, dot_i) = (wo.dot(h), wi.dot(h));
        // The facet must face both directions as the macro surface does.
        if dot_o * wo.z <= 0.0 || dot_i * wi.z <= 0.0 {
            return 0.0;
        }
        let jacobian = if reflect {
            1.0 / (4.0 * dot_i)
        } else {
            let denom = dot_o + eta * dot_i;
            eta * eta * dot_i / (denom * denom)
        };
        let distribution = self.sampling_distribution(wo, at);
        let mut prob = distribution.pdf(flip_up(wo), h);
        if has_r && has_t {
            let f = fresnel(dot_o, self.eta).reflectance;
            prob *= if reflect { f } else { 1.0 - f };
        }
        (prob * jacobian.abs()).max(0.0)
    }

    /// A direction: a microfacet normal seen from `wo`, then reflection about it with
    /// probability `F`, refraction through it otherwise (one lobe alone when `mask` allows
    /// only one, weighted by its Fresnel share).
    pub fn sample(
        &self,
        wo: Vec3,
        u: Uniforms,
        mask: Lobes,
        mode: TransportMode,
        at: TexPoint,
    ) -> Option<BsdfSample> {
        if wo.z == 0.0 || !wo.is_finite() {
            return None;
        }
        let has_r = mask.contains(Lobes::GLOSSY_REFLECTION);
        let has_t = mask.contains(Lobes::GLOSSY_TRANSMISSION);
        if !has_r && !has_t {
            return None;
        }
        let distribution = self.sampling_distribution(wo, at);
        let (m, mut pdf) = distribution.sample(flip_up(wo), u.dir);
        // A facet turned away from wo (possible when all normals are sampled) scatters nothing.
        if pdf <= 0.0 || wo.dot(m) * wo.z <= 0.0 {
            return None;
        }
        let fr = fresnel(wo.dot(m), self.eta);
        let f = fr.reflectance;
        let (reflect, mut weight) = if has_r && has_t {
            let reflect = u.lobe <= f;
            pdf *= if reflect { f } else { 1.0 - f };
            (reflect, Rgb::ONE)
        } else if has_r {
            (true, Rgb::splat(f))
        } else {
            (false, Rgb::splat(1.0 - f))
        };
        let (wi, jacobian, lobe, eta) = if reflect {
            let wi = reflect_about(wo, m);
            weight *= self.specular_reflectance.eval(at);
            (wi, 1.0 / (4.0 * wi.dot(m)), Lobes::GLOSSY_REFLECTION, 1.0)
        } else {
            if f >= 1.0 {
                // Total internal reflection at this facet: no refraction to take.
                return None;
            }
            let wi = refract_about(wo, m, fr.cos_theta_t, fr.eta_ti);
            let scale = match mode {
                TransportMode::Radiance => fr.eta_ti * fr.eta_ti,
                TransportMode::Importance => 1.0,
            };
            weight *= self.specular_transmittance.eval(at) * scale;
            let denom = wo.dot(m) + fr.eta_it * wi.dot(m);
            (
                wi,
                fr.eta_it * fr.eta_it * wi.dot(m) / (denom * denom),
                Lobes::GLOSSY_TRANSMISSION,
                fr.eta_it,
            )
        };
        // A reflection must stay on wo's side, a refraction cross to the other.
        if reflect != (wi.z * wo.z > 0.0) || wi.z == 0.0 {
            return None;
        }
        pdf *= jacobian.abs();
        if self.distribution.sample_visible {
            let shadowing = self.distribution.at(at).smith_g1(wi, m);
            if shadowing <= 0.0 {
                return None;
            }
            weight *= shadowing;
        } else {
            // Normals were drawn from the widened distribution: the weight is the BSDF over
            // that density. (Mitsuba writes the unwidened ratio `G |wo·m| / (|cos θo| cos θm)`
            // here, which is off by the widening's D / D' and disagrees with its own pdf.)
            let f = self.eval(wo, wi, mask, mode, at);
            weight = f * (wi.z.abs() / pdf);
        }
        (pdf > 0.0 && weight.is_finite() && weight.max_element() > 0.0).then_some(BsdfSample {
            wi,
            weight,
            pdf,
            lobe,
            eta,
        })
    }

    /// The distribution normals are drawn from: itself for visible-normal sampling, else
    /// widened by Walter's factor `1.2 − 0.2 √|cos θo|`, which keeps the weights bounded.
    #[inline]
    fn sampling_distribution(&self, wo: Vec3, at: TexPoint) -> Microfacet {
        let distribution = self.distribution.at(at);
        if distribution.sample_visible {
            distribution
        } else {
            distribution.scaled(1.2 - 0.2 * wo.z.abs().sqrt())
        }
    }
}

/// The direction turned to the upper hemisphere (microfacet normals are seen from above).
#[inline]
fn flip_up(w: Vec3) -> Vec3 {
    if w.z < 0.0 { -w } else { w }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::BsdfContext;
    use crate::bsdf::microfacet::MicrofacetKind;
    use crate::bsdf::testing::{
        albedos, assert_lossless_as_roughness_vanishes, at_every_roughness, check_material,
    };
    use crate::material::Material;

    fn glass(kind: MicrofacetKind, au: f32, av: f32, eta: f32, visible: bool) -> Material {
        Material::RoughDielectric(RoughDielectric {
            dispersion: None,
            distribution: Microfacet {
                sample_visible: visible,
                ..Microfacet::new(kind, au, av)
            }
            .into(),
            eta,
            specular_reflectance: Rgb::ONE.into(),
            specular_transmittance: Rgb::ONE.into(),
            absorption: Rgb::ZERO,
        })
    }

    #[test]
    fn rough_dielectrics_pass_every_test() {
        // Both distributions, isotropic and anisotropic, visible and all normals sampled,
        // glass in air and air in water (η < 1), from both sides.
        for (kind, au, av, eta, visible) in [
            (MicrofacetKind::Beckmann, 0.05, 0.05, 1.5, true),
            (MicrofacetKind::Beckmann, 0.1, 0.4, 1.0 / 1.33, false),
            (MicrofacetKind::Ggx, 0.3, 0.3, 2.4, true),
            (MicrofacetKind::Ggx, 0.5, 0.15, 1.5, false),
        ] {
            check_material(&glass(kind, au, av, eta, visible), true);
        }
    }

    /// Every distribution at roughnesses from 0.02 to 0.9 and three indices, both sampling
    /// schemes (minutes): `cargo test --release --lib -- --ignored bsdf::`.
    #[test]
    #[ignore]
    fn rough_dielectrics_pass_every_test_at_every_roughness() {
        at_every_roughness(&[(0.1, 0.4)], |kind, au, av, visible| {
            for eta in [1.5, 1.0 / 1.33, 2.4] {
                check_material(&glass(kind, au, av, eta, visible), true);
            }
        });
    }

    #[test]
    fn lossless_rough_glass_keeps_all_photons_as_roughness_vanishes() {
        // Importance through a lossless interface is conserved; the microfacet model loses
        // only what single scattering leaves out, less and less as α → 0, from either side.
        let angles = [0.0f32, 40.0, 75.0, 110.0, 150.0, 180.0];
        let alphas = [0.6f32, 0.2, 0.05, 0.01, 0.001];
        assert_lossless_as_roughness_vanishes(&alphas, &angles, 2e-3, |kind, alpha| {
            glass(kind, alpha, alpha, 1.5, true)
        });
    }

    #[test]
    fn radiance_entering_glass_is_compressed_and_photons_are_not() {
        // Nearly smooth glass at normal incidence from outside: 4 % reflected, 96 % refracted,
        // carrying 0.96 of the photons but 0.96 / 1.5² of the radiance.
        let m = glass(MicrofacetKind::Ggx, 1e-3, 1e-3, 1.5, true);
        let rad = albedos(&m, &[0.0], BsdfContext::RADIANCE)[0].1;
        let imp = albedos(&m, &[0.0], BsdfContext::IMPORTANCE)[0].1;
        assert!((imp.x - 1.0).abs() < 2e-3, "{imp}");
        assert!((rad.x - (0.04 + 0.96 / 2.25)).abs() < 3e-3, "{rad}");
    }
}
