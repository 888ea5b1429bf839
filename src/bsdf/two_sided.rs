//! A two-sided material (Mitsuba's `twosided`): one BSDF on the front and one on the back (the
//! same one when only one is given), each seen as from its own front. The hit's frame is turned
//! to the viewer's side ([`super::SurfaceFrame::at`]) and the context says which side that was
//! ([`super::BsdfContext::back_side`]); the back BSDF then sees directions with `z` reversed,
//! as Mitsuba's adapter hands them on. Like Mitsuba's, it holds no transmitting BSDF (the two
//! sides would disagree about what lies behind).
//!
//! | Mitsuba parameter | here |
//! | --- | --- |
//! | first nested `<bsdf>` | [`TwoSided::front`] |
//! | second nested `<bsdf>` (optional) | [`TwoSided::back`] |

use super::blend::NESTED;
use super::{Bsdf, BsdfContext, Lobes};
use crate::plugin::{Nested, Properties, Read};

/// The parameters of Mitsuba's `twosided`: none but the one or two materials nested in it
/// (front, back), read by [`TwoSided::sides_from_properties`] (and made a material by
/// [`crate::material::TwoSided::material_from_properties`]); TOML names them.
///
#[doc = include_str!("two_sided.md")]
pub const PARAMETERS: &str = include_str!("two_sided.md");

/// Different (or the same) materials on the two sides (of the closed set,
/// [`crate::material::TwoSided`]; generic over [`Bsdf`] as [`super::blend::Blend`] is).
#[derive(Clone, Debug, PartialEq)]
pub struct TwoSided<M> {
    /// The material on the side the outward normal points to.
    pub front: M,
    /// The material on the other side.
    pub back: M,
}

impl<M: Bsdf> TwoSided<M> {
    /// The front and, if given, the back material of Mitsuba's `twosided`, from its
    /// description and the one (both sides) or two (front, back) materials nested in it, none
    /// of which may transmit.
    pub fn sides_from_properties(p: &Properties, nested: Vec<Nested<M>>) -> Read<(M, Option<M>)> {
        let noun = p.by_format(NESTED);
        if nested.is_empty() {
            return Err(p.site.problem(format!(
                "a \"twosided\" needs the {noun} it makes two-sided"
            )));
        }
        if let Some(third) = nested.get(2) {
            return Err(third.site.problem(format!(
                "a \"twosided\" takes at most two {noun}s (front and back); this is a third"
            )));
        }
        if let Some(n) = (nested.iter()).find(|n| n.value.lobes().contains(Lobes::TRANSMISSION)) {
            return Err(n.site.problem(format!(
                "{} transmits light (a dielectric, a mask...), so it already has two sides: a \
                 \"twosided\" holds only reflecting materials, as in Mitsuba",
                n.label
            )));
        }
        let mut sides = nested.into_iter().map(|n| n.value);
        let front = sides.next().expect("one at least");
        Ok((front, sides.next()))
    }

    /// The material seen in `ctx`, and the context to ask it in (seen from its own front).
    #[inline]
    pub fn side(&self, ctx: BsdfContext) -> (&M, BsdfContext) {
        if ctx.back_side {
            (&self.back, ctx.front())
        } else {
            (&self.front, ctx)
        }
    }
}

impl<M: Clone> TwoSided<M> {
    /// The same material on both sides.
    pub fn both(material: M) -> Self {
        Self {
            front: material.clone(),
            back: material,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::microfacet::{Microfacet, MicrofacetKind};
    use crate::bsdf::testing::{check_back_side, check_material};
    use crate::bsdf::{BsdfContext, SurfaceFrame};
    use crate::color::Rgb;
    use crate::geometry::{Hit, Vec3};
    use crate::material::Material;
    use crate::material::{Diffuse, RoughConductor};

    fn red_and_gold() -> Material {
        Material::TwoSided(Box::new(TwoSided {
            front: Material::Diffuse(Diffuse::new(Rgb::new(0.7, 0.1, 0.1))),
            back: Material::RoughConductor(RoughConductor {
                distribution: Microfacet::new(MicrofacetKind::Ggx, 0.3, 0.1).into(),
                eta: Rgb::new(0.143, 0.375, 1.442).into(),
                k: Rgb::new(3.983, 2.386, 1.603).into(),
                specular_reflectance: Rgb::ONE.into(),
            }),
        }))
    }

    #[test]
    fn each_side_passes_every_test() {
        let m = red_and_gold();
        check_material(&m, false);
        check_back_side(&m);
    }

    #[test]
    fn the_back_is_what_the_back_bsdf_makes_of_the_mirrored_directions() {
        let m = red_and_gold();
        let Material::TwoSided(t) = &m else {
            unreachable!()
        };
        // A hit on a plane facing +z, seen from below: the frame turns to the viewer and the
        // context says it is the back.
        let hit = Hit::flat(1.0, Vec3::ZERO, Vec3::Z);
        let wo_world = Vec3::new(0.3, 0.2, -0.9).normalize();
        let frame = SurfaceFrame::at(&hit, wo_world, m.two_sided());
        assert!(frame.back_side);
        let wo = frame.to_local(wo_world);
        assert!(wo.z > 0.0);
        let wi_world = Vec3::new(-0.5, 0.1, -0.8).normalize();
        let wi = frame.to_local(wi_world);
        let ctx = frame.context(BsdfContext::RADIANCE);
        let f = m.eval(wo, wi, ctx);
        assert_eq!(f, t.back.eval(wo, wi, BsdfContext::RADIANCE));
        assert!(f.max_element() > 0.0);
        // The tangents are kept: the back frame is the front one with z reversed.
        let front = SurfaceFrame::at(&hit, -wo_world, false);
        let mirrored = front.to_local(wo_world);
        assert!((crate::bsdf::flip_side(mirrored) - wo).length() < 1e-6);
        // Seen from the front, the front BSDF answers.
        let front_ctx = front.context(BsdfContext::RADIANCE);
        assert!(!front_ctx.back_side);
        let (wo_f, wi_f) = (Vec3::new(0.3, 0.2, 0.9).normalize(), Vec3::Z);
        assert_eq!(
            m.eval(wo_f, wi_f, front_ctx),
            Rgb::new(0.7, 0.1, 0.1) * std::f32::consts::FRAC_1_PI
        );
    }
}
