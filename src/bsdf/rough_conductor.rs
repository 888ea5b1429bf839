//! A rough conductor (Mitsuba's `roughconductor`): metal whose surface is a microfacet
//! distribution of perfect mirrors, each reflecting by the conductor Fresnel equations of a
//! complex index `η + ik` (Walter et al. 2007):
//! `f(wo, wi) = F(wo·h) D(h) G(wo, wi, h) / (4 cos θo cos θi)` with `h` the half vector, times
//! `specular_reflectance`. One-sided: black from behind.
//!
//! | Mitsuba parameter | here | default |
//! | --- | --- | --- |
//! | `material` / `eta`, `k` | [`RoughConductor::eta`], [`RoughConductor::k`] | `none`: η = 0, k = 1, a perfect mirror at every angle |
//! | `distribution` | [`Microfacet::kind`] | `beckmann` |
//! | `alpha`, `alpha_u`, `alpha_v` | [`Microfacet::alpha_u`], [`Microfacet::alpha_v`] | 0.1 |
//! | `sample_visible` | [`Microfacet::sample_visible`] | true |
//! | `specular_reflectance` | [`RoughConductor::specular_reflectance`] | 1 |

use super::fresnel::reflect_about;
use super::microfacet::{Microfacet, Roughness};
use super::{BsdfSample, ClassicParts, Lobes};
use crate::color::Rgb;
use crate::color::luminance;
use crate::geometry::Vec3;
use crate::optics::fresnel_conductor;
use crate::plugin::{Properties, Read};
use crate::spectrum::SpectrumUse;
use crate::texture::{ColorValue, TexPoint};

/// The parameters of Mitsuba's `roughconductor`, read by
/// [`RoughConductor::from_properties`].
///
#[doc = include_str!("rough_conductor.md")]
pub const PARAMETERS: &str = include_str!("rough_conductor.md");

/// Rough conductor.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughConductor {
    /// The distribution of microfacet normals (its roughness may be textured).
    pub distribution: Roughness,
    /// Real part of the complex index of refraction, per channel (a texture in Mitsuba).
    pub eta: ColorValue,
    /// Imaginary part (extinction coefficient), per channel.
    pub k: ColorValue,
    /// Factor on the reflected light (1 is physical).
    pub specular_reflectance: ColorValue,
}

impl RoughConductor {
    /// Mitsuba's `roughconductor` from its description ([`PARAMETERS`]); with no `material`,
    /// `eta` or `k` it takes Mitsuba's defaults η = 0, k = 1 (reflectance 1 at every angle),
    /// as the smooth one does.
    pub fn from_properties(p: &Properties) -> Read<Self> {
        let (eta, k) =
            super::conductor::complex_ior(p)?.unwrap_or((Rgb::ZERO.into(), Rgb::ONE.into()));
        Ok(Self {
            distribution: Roughness::from_properties(p, false)?,
            eta,
            k,
            specular_reflectance: p.color("specular_reflectance", 1.0, SpectrumUse::Reflectance)?,
        })
    }

    /// How the classic model sees it lit at `cos_i` from the front: its smooth limit, a mirror
    /// of the Fresnel reflectance of its mean complex index (the back of a conductor is black).
    pub(crate) fn classic_parts(&self, cos_i: f32) -> ClassicParts {
        ClassicParts {
            mirror: luminance(
                fresnel_conductor(cos_i, self.eta.mean(), self.k.mean())
                    * self.specular_reflectance.mean(),
            )
            .clamp(0.0, 1.0),
            ..ClassicParts::NONE
        }
    }

    /// The lobes it has.
    pub fn lobes(&self) -> Lobes {
        Lobes::GLOSSY_REFLECTION
    }

    /// The Fresnel reflectance of a facet seen at `cos` (to its own normal), tinted.
    #[inline]
    fn fresnel(&self, cos: f32, at: TexPoint) -> Rgb {
        fresnel_conductor(cos, self.eta.eval(at), self.k.eval(at))
            * self.specular_reflectance.eval(at)
    }

    /// `f(wo, wi)`.
    pub fn eval(&self, wo: Vec3, wi: Vec3, at: TexPoint) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::ZERO;
        }
        let distribution = self.distribution.at(at);
        let h = (wo + wi).normalize();
        let d = distribution.eval(h);
        if d == 0.0 {
            return Rgb::ZERO;
        }
        let g = distribution.g(wo, wi, h);
        self.fresnel(wo.dot(h), at) * (d * g / (4.0 * wo.z * wi.z))
    }

    /// The density of [`Self::sample`].
    pub fn pdf(&self, wo: Vec3, wi: Vec3, at: TexPoint) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let h = (wo + wi).normalize();
        if wo.dot(h) <= 0.0 || wi.dot(h) <= 0.0 {
            return 0.0;
        }
        reflection_pdf(&self.distribution.at(at), wo, wi, h)
    }

    /// A direction mirrored about a sampled microfacet normal.
    pub fn sample(&self, wo: Vec3, u: (f32, f32), at: TexPoint) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let distribution = self.distribution.at(at);
        let (m, pdf_m) = distribution.sample(wo, u);
        let wi = reflect_about(wo, m);
        if pdf_m <= 0.0 || wi.z <= 0.0 {
            return None;
        }
        let shadowing = if distribution.sample_visible {
            distribution.smith_g1(wi, m)
        } else {
            distribution.g(wo, wi, m) * wo.dot(m) / (wo.z * m.z)
        };
        let pdf = pdf_m / (4.0 * wi.dot(m));
        let weight = self.fresnel(wo.dot(m), at) * shadowing;
        (pdf > 0.0 && weight.is_finite()).then_some(BsdfSample {
            wi,
            weight,
            pdf,
            lobe: Lobes::GLOSSY_REFLECTION,
            eta: 1.0,
        })
    }
}

/// The solid-angle density of `wi` when a microfacet normal `h` is sampled from `wo` and `wo`
/// mirrored about it: the normal's density times the Jacobian `1 / (4 wi·h)` of the reflection.
#[inline]
pub(crate) fn reflection_pdf(distribution: &Microfacet, wo: Vec3, wi: Vec3, h: Vec3) -> f32 {
    if distribution.sample_visible {
        distribution.eval(h) * distribution.smith_g1(wo, h) / (4.0 * wo.z)
    } else {
        distribution.pdf(wo, h) / (4.0 * wi.dot(h))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::microfacet::MicrofacetKind;
    use crate::bsdf::testing::{
        assert_lossless_as_roughness_vanishes, at_every_roughness, check_material,
    };
    use crate::material::Material;

    fn metal(kind: MicrofacetKind, au: f32, av: f32, visible: bool) -> Material {
        Material::RoughConductor(RoughConductor {
            distribution: Microfacet {
                sample_visible: visible,
                ..Microfacet::new(kind, au, av)
            }
            .into(),
            // Gold's RGB index (Mitsuba's `Au` in RGB mode), tinted.
            eta: Rgb::new(0.143, 0.375, 1.442).into(),
            k: Rgb::new(3.983, 2.386, 1.603).into(),
            specular_reflectance: Rgb::new(1.0, 0.9, 0.8).into(),
        })
    }

    #[test]
    fn rough_conductors_pass_every_test() {
        // Both distributions, isotropic and anisotropic, visible and all normals sampled.
        for (kind, au, av, visible) in [
            (MicrofacetKind::Beckmann, 0.05, 0.05, true),
            (MicrofacetKind::Beckmann, 0.1, 0.5, false),
            (MicrofacetKind::Ggx, 0.3, 0.3, true),
            (MicrofacetKind::Ggx, 0.6, 0.15, false),
        ] {
            check_material(&metal(kind, au, av, visible), true);
        }
    }

    /// Every distribution at roughnesses from 0.02 to 0.9, both sampling schemes (a minute):
    /// `cargo test --release --lib -- --ignored bsdf::`.
    #[test]
    #[ignore]
    fn rough_conductors_pass_every_test_at_every_roughness() {
        at_every_roughness(&[(0.1, 0.5), (0.6, 0.15)], |kind, au, av, visible| {
            check_material(&metal(kind, au, av, visible), true);
        });
    }

    #[test]
    fn a_white_rough_mirror_keeps_all_light_as_roughness_vanishes() {
        // Mitsuba's `material = "none"` (η = 0, k = 1): Fresnel reflectance 1 at every angle.
        // Single-scattering microfacets lose the light that would bounce between facets, more
        // the rougher and the more grazing; as α → 0 nothing is lost.
        let angles = [0.0f32, 30.0, 60.0, 80.0];
        let alphas = [0.8f32, 0.4, 0.1, 0.01, 0.001];
        assert_lossless_as_roughness_vanishes(&alphas, &angles, 1e-3, |kind, alpha| {
            Material::RoughConductor(RoughConductor {
                distribution: Microfacet::new(kind, alpha, alpha).into(),
                eta: Rgb::ZERO.into(),
                k: Rgb::ONE.into(),
                specular_reflectance: Rgb::ONE.into(),
            })
        });
    }
}
