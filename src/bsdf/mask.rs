//! An opacity mask (Mitsuba's `mask`): where the surface is opaque (opacity 1) it is its nested
//! material, where transparent (0) light goes straight through it as if nothing were there, and
//! in between a mix: `f = opacity · f_nested` plus a null lobe of weight `1 − opacity` in the
//! direction `−wo`. The null lobe is no scattering event (leaves, fences, cut-outs): it has no
//! density, changes no direction and no medium.
//!
//! | Mitsuba parameter | here |
//! | --- | --- |
//! | `opacity` | [`Mask::opacity`] (default 0.5) |
//! | nested `<bsdf>` | [`Mask::material`] |

use super::blend::NESTED;
use super::{Bsdf, BsdfContext, BsdfSample, DeltaBranch, DeltaBranches, Lobes, Uniforms};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::plugin::{Nested, Properties, Read};
use crate::texture::ScalarValue;

/// The parameters of Mitsuba's `mask`, read by [`Mask::from_properties`], beside the
/// material nested in it (TOML names it in `bsdf`).
///
#[doc = include_str!("mask.md")]
pub const PARAMETERS: &str = include_str!("mask.md");

/// An opacity mask over a material (of the closed set, [`crate::material::Mask`]; generic
/// over [`Bsdf`] as [`super::blend::Blend`] is).
#[derive(Clone, Debug, PartialEq)]
pub struct Mask<M> {
    /// How opaque the surface is, in [0, 1] (a texture in Mitsuba: a leaf's cut-out).
    pub opacity: ScalarValue,
    /// The material where it is opaque.
    pub material: M,
}

/// The kinds of lobe of a nested material (anything but the null one).
const SCATTERING: Lobes = Lobes::NON_DELTA.union(Lobes::DELTA);

impl<M: Bsdf> Mask<M> {
    /// Mitsuba's `mask` from its description ([`PARAMETERS`]) and the one material nested in
    /// it.
    pub fn from_properties(p: &Properties, nested: Vec<Nested<M>>) -> Read<Self> {
        let unit = |o: f32| (0.0..=1.0).contains(&o);
        let (opacity, _) = p.scalar_in("opacity", 0.5, unit, "in [0, 1]")?;
        let noun = p.by_format(NESTED);
        let [material] = p.exactly(
            nested,
            &format!("a \"mask\" holds one {noun}; this is a second"),
            &format!("a \"mask\" needs the {noun} it masks"),
        )?;
        Ok(Self { opacity, material })
    }

    /// The opacity at the hit, clamped to [0, 1] as Mitsuba does.
    #[inline]
    fn opacity_at(&self, ctx: BsdfContext) -> f32 {
        self.opacity.eval(ctx.at).clamp(0.0, 1.0)
    }

    /// The probability of sampling the nested material rather than passing through.
    #[inline]
    fn nested_probability(&self, ctx: BsdfContext) -> f32 {
        let mask = ctx.mask;
        let through = mask.contains(Lobes::PASS_THROUGH);
        let nested = mask.intersects(Lobes::DIFFUSE | Lobes::GLOSSY | Lobes::DELTA);
        match (nested, through) {
            (true, true) => self.opacity_at(ctx),
            (true, false) => 1.0,
            (false, _) => 0.0,
        }
    }

    /// `opacity · f_nested`.
    pub fn eval(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> Rgb {
        self.material.eval(wo, wi, ctx) * self.opacity_at(ctx)
    }

    /// The density of the nested lobes as [`Self::sample`] draws them.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> f32 {
        let p = self.nested_probability(ctx);
        if p <= 0.0 {
            return 0.0;
        }
        self.material.pdf(wo, wi, ctx) * p
    }

    /// The nested material with probability `opacity`, straight through otherwise.
    pub fn sample(&self, wo: Vec3, u: Uniforms, ctx: BsdfContext) -> Option<BsdfSample> {
        let p = self.nested_probability(ctx);
        let opacity = self.opacity_at(ctx);
        if u.lobe < p {
            let nested_u = Uniforms {
                lobe: u.lobe / p,
                ..u
            };
            let scattering = ctx.only(ctx.mask.intersection(SCATTERING));
            let mut s = self.material.sample(wo, nested_u, scattering)?;
            s.weight *= opacity / p;
            s.pdf *= p;
            return Some(s);
        }
        if !ctx.mask.contains(Lobes::PASS_THROUGH) || p >= 1.0 {
            return None;
        }
        Some(BsdfSample {
            wi: -wo,
            weight: Rgb::splat((1.0 - opacity) / (1.0 - p)),
            pdf: 1.0 - p,
            lobe: Lobes::PASS_THROUGH,
            eta: 1.0,
        })
    }

    /// The nested material's delta directions, weighted by the opacity, and straight through.
    pub fn branches(&self, wo: Vec3, ctx: BsdfContext) -> DeltaBranches {
        let opacity = self.opacity_at(ctx);
        let mut out = DeltaBranches::new();
        out.extend_scaled(&self.material.delta_branches(wo, ctx), opacity, |d| d);
        out.push(DeltaBranch {
            wi: -wo,
            weight: Rgb::splat(1.0 - opacity),
            lobe: Lobes::PASS_THROUGH,
        });
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::microfacet::{Microfacet, MicrofacetKind};
    use crate::bsdf::testing::{albedos, check_back_side, check_material};
    use crate::material::Material;
    use crate::material::{Diffuse, RoughPlastic, TwoSided};

    #[test]
    fn masks_pass_every_test_and_let_the_rest_through() {
        let plastic = Material::RoughPlastic(Box::new(RoughPlastic::new(
            Microfacet::new(MicrofacetKind::Ggx, 0.3, 0.3),
            Rgb::splat(0.5),
            Rgb::ONE,
            1.49,
            false,
        )));
        let leaf = Material::TwoSided(Box::new(TwoSided::both(Material::Diffuse(Diffuse::new(
            Rgb::new(0.2, 0.7, 0.1),
        )))));
        for (opacity, inner) in [(0.3, plastic), (0.8, leaf.clone())] {
            let m = Material::Mask(Box::new(Mask {
                opacity: opacity.into(),
                material: inner,
            }));
            check_material(&m, true);
            if m.two_sided() {
                check_back_side(&m);
            }
        }
        // A fully transparent mask passes everything straight on, unchanged.
        let clear = Material::Mask(Box::new(Mask {
            opacity: 0.0.into(),
            material: leaf,
        }));
        for (theta, a, _) in albedos(&clear, &[0.0, 60.0], BsdfContext::IMPORTANCE) {
            assert_eq!(a, Rgb::ONE, "{theta}°");
        }
        let s = clear
            .sample(
                Vec3::new(0.6, 0.0, 0.8),
                Uniforms {
                    lobe: 0.5,
                    dir: (0.5, 0.5),
                },
                BsdfContext::RADIANCE,
            )
            .unwrap();
        assert_eq!(s.wi, Vec3::new(-0.6, 0.0, -0.8));
        assert!(s.is_delta() && s.lobe.contains(Lobes::NULL));
    }
}
