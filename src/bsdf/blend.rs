//! A blend of two materials (Mitsuba's `blendbsdf`): `f = (1 − w) f₀ + w f₁` with the blend
//! weight `w` in [0, 1] (0: all the first, 1: all the second). Sampling picks one of the two by
//! the weight and samples it; a density lobe's weight and pdf are then those of the whole blend,
//! so that multiple importance sampling sees one BSDF.
//!
//! | Mitsuba parameter | here |
//! | --- | --- |
//! | `weight` | [`Blend::weight`] |
//! | two nested `<bsdf>` | [`Blend::first`], [`Blend::second`] |

use super::{Bsdf, BsdfContext, BsdfSample, DeltaBranches, Uniforms};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::plugin::{ByFormat, Nested, Properties, Read};
use crate::texture::{ScalarValue, Textured};

/// The parameters of Mitsuba's `blendbsdf`, read by [`Blend::from_properties`], beside
/// its two nested materials (TOML names them in `bsdfs`).
///
#[doc = include_str!("blend.md")]
pub const PARAMETERS: &str = include_str!("blend.md");

/// How each format names a nested material.
pub(crate) const NESTED: ByFormat<&str> = ByFormat::new("<bsdf>", "material");

/// A blend of two materials (of the closed set, [`crate::material::Blend`]; generic over the
/// interface it asks of them, [`Bsdf`], to keep the set and the composites apart).
#[derive(Clone, Debug, PartialEq)]
pub struct Blend<M> {
    /// The share of [`Self::second`], in [0, 1] (a texture in Mitsuba).
    pub weight: ScalarValue,
    /// The material at weight 0.
    pub first: M,
    /// The material at weight 1.
    pub second: M,
}

impl<M: Bsdf> Blend<M> {
    /// Mitsuba's `blendbsdf` from its description ([`PARAMETERS`]) and the two materials
    /// nested in it; `weight`, unlike Mitsuba's other parameters, has no default.
    pub fn from_properties(p: &Properties, nested: Vec<Nested<M>>) -> Read<Self> {
        let weight = match p.scalar("weight", 0.5)? {
            (Textured::Constant(w), Some(at)) => {
                crate::plugin::check(w, &at, |w| (0.0..=1.0).contains(&w), "in [0, 1]")?.into()
            }
            (w @ Textured::Texture(_), _) => w,
            (_, None) => {
                return Err(p.missing("float", "weight").problem(format!(
                    "a \"blendbsdf\" needs its `weight` (the share of the second {}, in \
                     [0, 1]), as in Mitsuba",
                    p.by_format(NESTED)
                )));
            }
        };
        let noun = p.by_format(NESTED);
        let [first, second] = p.exactly(
            nested,
            &format!("a \"blendbsdf\" blends two {noun}s; this is a third"),
            &format!("a \"blendbsdf\" needs the two {noun}s it blends"),
        )?;
        Ok(Self {
            weight,
            first,
            second,
        })
    }

    /// The weight at the hit, clamped to [0, 1] as Mitsuba does.
    #[inline]
    fn w(&self, ctx: BsdfContext) -> f32 {
        self.weight.eval(ctx.at).clamp(0.0, 1.0)
    }

    /// `f(wo, wi)`.
    pub fn eval(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> Rgb {
        let w = self.w(ctx);
        let mut f = Rgb::ZERO;
        if w < 1.0 {
            f += self.first.eval(wo, wi, ctx) * (1.0 - w);
        }
        if w > 0.0 {
            f += self.second.eval(wo, wi, ctx) * w;
        }
        f
    }

    /// The density of [`Self::sample`].
    pub fn pdf(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> f32 {
        let w = self.w(ctx);
        let mut p = 0.0;
        if w < 1.0 {
            p += self.first.pdf(wo, wi, ctx) * (1.0 - w);
        }
        if w > 0.0 {
            p += self.second.pdf(wo, wi, ctx) * w;
        }
        p
    }

    /// One of the two, chosen by the weight (`u.lobe ≤ w`: the second, as in Mitsuba).
    pub fn sample(&self, wo: Vec3, u: Uniforms, ctx: BsdfContext) -> Option<BsdfSample> {
        let w = self.w(ctx);
        let (chosen, u_lobe, p) = if u.lobe <= w && w > 0.0 {
            (&self.second, u.lobe / w, w)
        } else {
            (
                &self.first,
                ((u.lobe - w) / (1.0 - w)).clamp(0.0, 1.0),
                1.0 - w,
            )
        };
        let lobe = u_lobe.min(1.0 - f32::EPSILON);
        let mut s = chosen.sample(wo, Uniforms { lobe, ..u }, ctx)?;
        if s.is_delta() {
            // Chosen with probability p, carrying p of the light: the weight stands.
            s.pdf *= p;
        } else {
            let pdf = self.pdf(wo, s.wi, ctx);
            if pdf <= 0.0 {
                return None;
            }
            s.weight = self.eval(wo, s.wi, ctx) * (s.wi.z.abs() / pdf);
            s.pdf = pdf;
        }
        Some(s)
    }

    /// The delta directions of both, weighted.
    pub fn branches(&self, wo: Vec3, ctx: BsdfContext) -> DeltaBranches {
        let w = self.w(ctx);
        let mut out = DeltaBranches::new();
        out.extend_scaled(&self.first.delta_branches(wo, ctx), 1.0 - w, |d| d);
        out.extend_scaled(&self.second.delta_branches(wo, ctx), w, |d| d);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::microfacet::{Microfacet, MicrofacetKind};
    use crate::bsdf::testing::check_material;
    use crate::material::Material;
    use crate::material::{Dielectric, Diffuse, RoughConductor};

    #[test]
    fn blends_pass_every_test() {
        let diffuse = Material::Diffuse(Diffuse::new(Rgb::new(0.2, 0.6, 0.4)));
        let metal = Material::RoughConductor(RoughConductor {
            distribution: Microfacet::new(MicrofacetKind::Ggx, 0.2, 0.2).into(),
            eta: Rgb::new(0.27, 0.68, 1.32).into(),
            k: Rgb::new(3.6, 2.6, 2.3).into(),
            specular_reflectance: Rgb::ONE.into(),
        });
        let glass = Material::Dielectric(Dielectric::clear(1.5));
        for (weight, first, second) in [
            (0.3, diffuse.clone(), metal.clone()),
            (0.6, metal, glass.clone()),
            (0.5, glass, diffuse),
        ] {
            check_material(
                &Material::Blend(Box::new(Blend {
                    weight: weight.into(),
                    first,
                    second,
                })),
                true,
            );
        }
    }
}
