//! A bump map (Mitsuba's `bumpmap`): a nested material whose shading normal is bent by the
//! slopes of a height field, a scalar texture. As in Mitsuba the surface's own derivatives
//! `∂p/∂u`, `∂p/∂v` keep their tangential parts and get the height's slopes (times `scale`)
//! as their normal parts; the bent normal is their cross product, turned to the geometric
//! normal's side. The derivative of the base normal is left out, as Mitsuba leaves it out, so a
//! constant offset of the heights changes nothing. The shared work (frame, side tests,
//! shadowing) is [`super::perturbed`]'s.
//!
//! | Mitsuba parameter | here |
//! | --- | --- |
//! | nested `<texture>` (a `bitmap`; its slopes are [`Texture::eval_scalar_grad`]) | [`BumpMap::heights`] |
//! | `scale` (1) | [`BumpMap::scale`] |
//! | nested `<bsdf>` | [`BumpMap::material`] |
//! | `flip_invalid_normals` (true) | [`PerturbOptions::flip_invalid_normals`] |
//! | `use_shadowing_function` (true) | [`PerturbOptions::shadowing`] |

use super::perturbed::{PerturbOptions, Perturbed};
use super::{Bsdf, BsdfContext};
use crate::geometry::Vec3;
use crate::plugin::{Nested, Properties, Read};
use crate::texture::Texture;
use std::sync::Arc;

/// The parameters of Mitsuba's `bumpmap`, read by [`BumpMap::from_properties`] beside the one
/// material nested in it.
///
#[doc = include_str!("bump_map.md")]
pub const PARAMETERS: &str = include_str!("bump_map.md");

/// A material under a bump map (of the closed set, [`crate::material::BumpMap`]; generic over
/// [`Bsdf`] as [`super::blend::Blend`] is).
#[derive(Clone, Debug, PartialEq)]
pub struct BumpMap<M> {
    /// The height field.
    pub heights: Arc<Texture>,
    /// What the slopes are multiplied by.
    pub scale: f32,
    /// The material whose frame the map bends.
    pub material: M,
    /// Mitsuba's switches.
    pub options: PerturbOptions,
}

impl<M: Bsdf> BumpMap<M> {
    /// Mitsuba's `bumpmap` from its description ([`PARAMETERS`]) and the material nested in
    /// it.
    pub fn from_properties(p: &Properties, nested: Vec<Nested<M>>) -> Read<Self> {
        let (material, options) = PerturbOptions::with_nested(p, nested)?;
        let Some((heights, at)) = p.texture("height")? else {
            return Err(p
                .site
                .problem("a \"bumpmap\" needs a nested <texture> (a \"bitmap\" of heights)"));
        };
        if !matches!(&*heights, Texture::Bitmap(_)) {
            return Err(at.problem(
                "a \"bumpmap\" needs the slopes of its height field, which only a \"bitmap\" \
                 has (Mitsuba gives no gradient for a \"checkerboard\")",
            ));
        }
        let (scale, _) = p.number_in("scale", 1.0, f32::is_finite, "a finite number")?;
        Ok(Self {
            heights,
            scale,
            material,
            options,
        })
    }

    /// The bent normal at the hit, in the local frame (not normalised).
    #[inline]
    pub fn perturbation(&self, ctx: BsdfContext) -> Vec3 {
        let slope = self.heights.eval_scalar_grad(ctx.at) * self.scale;
        let s = ctx.surface;
        let dpdu = Vec3::new(s.dpdu.x, s.dpdu.y, slope.x);
        let dpdv = Vec3::new(s.dpdv.x, s.dpdv.y, slope.y);
        let n = dpdu.cross(dpdv);
        if s.ng.dot(n) < 0.0 { -n } else { n }
    }

    /// The nested material in the perturbed frame, for light leaving towards `wo`.
    #[inline]
    pub fn perturbed(&self, wo: Vec3, ctx: BsdfContext) -> Perturbed<'_, M> {
        Perturbed::new(
            &self.material,
            self.perturbation(ctx),
            wo,
            ctx,
            self.options,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::LocalSurface;
    use crate::bsdf::testing::check_material_in;
    use crate::color::Rgb;
    use crate::geometry::Vec2;
    use crate::material::Material;
    use crate::material::{Diffuse, Microfacet, MicrofacetKind, RoughPlastic};
    use crate::texture::{Bitmap, BitmapOptions, Channels};

    /// A 4 × 4 height field, a bump in the middle.
    fn heights() -> Arc<Texture> {
        let texels = (0..16)
            .map(|i| {
                let (x, y) = ((i % 4) as f32 - 1.5, (i / 4) as f32 - 1.5);
                0.05 * (-(x * x + y * y) / 2.0).exp()
            })
            .collect();
        Arc::new(Texture::Bitmap(
            Bitmap::from_texels(4, 4, Channels::Grey, texels, &BitmapOptions::default()).unwrap(),
        ))
    }

    fn bumped(material: Material, scale: f32) -> BumpMap<Material> {
        BumpMap {
            heights: heights(),
            scale,
            material,
            options: PerturbOptions::default(),
        }
    }

    #[test]
    fn the_bent_normal_follows_the_slopes() {
        let b = bumped(Material::Diffuse(Diffuse::new(Rgb::splat(0.5))), 2.0);
        let at = crate::texture::TexPoint::from(Vec2::new(0.3, 0.55));
        let ctx = BsdfContext {
            at,
            ..BsdfContext::RADIANCE
        };
        let g = b.heights.eval_scalar_grad(at) * 2.0;
        assert!(g.length() > 0.01, "{g}");
        // On a flat unit frame: the height field's normal (−∂h/∂u, −∂h/∂v, 1).
        let n = b.perturbation(ctx);
        assert!((n - Vec3::new(-g.x, -g.y, 1.0)).length() < 1e-6, "{n}");
        // Stretching the surface along u (∂p/∂u twice as long) halves the tilt along u.
        let stretched = BsdfContext {
            surface: LocalSurface {
                dpdu: Vec3::X * 2.0,
                ..LocalSurface::FLAT
            },
            ..ctx
        };
        let n2 = b.perturbation(stretched).normalize();
        assert!((n2 - Vec3::new(-g.x / 2.0, -g.y, 1.0).normalize()).length() < 1e-6);
        // Seen against the geometric normal the cross product turns to its side.
        let flipped = BsdfContext {
            surface: LocalSurface {
                dpdv: -Vec3::Y,
                ..LocalSurface::FLAT
            },
            ..ctx
        };
        assert!(b.perturbation(flipped).z > 0.0);
    }

    #[test]
    fn bump_mapped_materials_pass_every_test() {
        let plastic = Material::RoughPlastic(Box::new(RoughPlastic::new(
            Microfacet::new(MicrofacetKind::Ggx, 0.3, 0.3),
            Rgb::new(0.2, 0.5, 0.8),
            Rgb::ONE,
            1.5,
            false,
        )));
        let diffuse = Material::Diffuse(Diffuse {
            reflectance: Rgb::splat(0.8).into(),
            two_sided: true,
        });
        for (material, at) in [
            (plastic, Vec2::new(0.3, 0.55)),
            (diffuse, Vec2::new(0.7, 0.2)),
        ] {
            let m = Material::BumpMap(Box::new(bumped(material, 4.0)));
            let ctx = BsdfContext {
                at: at.into(),
                ..BsdfContext::RADIANCE
            };
            assert!(
                Vec3::Z.dot(match &m {
                    Material::BumpMap(b) => b.perturbation(ctx).normalize(),
                    _ => unreachable!(),
                }) < 0.99,
                "the test normal is bent"
            );
            check_material_in(&m, true, ctx, false);
        }
    }
}
