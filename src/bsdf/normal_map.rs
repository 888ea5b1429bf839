//! A normal map (Mitsuba's `normalmap`): a nested material whose shading normal is read from
//! an RGB texture, each channel `c` encoding a component `2c − 1` of the normal in the local
//! shading frame (so `(0.5, 0.5, 1)` leaves the surface as it is). The frame's first tangent
//! follows `∂p/∂u`, as Mitsuba's does, so a map made for Mitsuba's uv bends the normal the same
//! way. The shared work (frame, side tests, shadowing) is [`super::perturbed`]'s.
//!
//! | Mitsuba parameter | here |
//! | --- | --- |
//! | `normalmap` (texture, RGB; usually `raw`) | [`NormalMap::normals`] |
//! | nested `<bsdf>` | [`NormalMap::material`] |
//! | `flip_invalid_normals` (true) | [`PerturbOptions::flip_invalid_normals`] |
//! | `use_shadowing_function` (true) | [`PerturbOptions::shadowing`] |

use super::perturbed::{PerturbOptions, Perturbed};
use super::{Bsdf, BsdfContext};
use crate::geometry::Vec3;
use crate::plugin::{Nested, Properties, Read};
use crate::texture::{Channels, Texture};
use std::sync::Arc;

/// The parameters of Mitsuba's `normalmap`, read by [`NormalMap::from_properties`] beside the
/// one material nested in it.
///
#[doc = include_str!("normal_map.md")]
pub const PARAMETERS: &str = include_str!("normal_map.md");

/// A material under a normal map (of the closed set, [`crate::material::NormalMap`]; generic over
/// [`Bsdf`] as [`super::blend::Blend`] is).
#[derive(Clone, Debug, PartialEq)]
pub struct NormalMap<M> {
    /// The normals, encoded as colours.
    pub normals: Arc<Texture>,
    /// The material whose frame the map bends.
    pub material: M,
    /// Mitsuba's switches.
    pub options: PerturbOptions,
}

impl<M: Bsdf> NormalMap<M> {
    /// Mitsuba's `normalmap` from its description ([`PARAMETERS`]) and the material nested in
    /// it.
    pub fn from_properties(p: &Properties, nested: Vec<Nested<M>>) -> Read<Self> {
        let (material, options) = PerturbOptions::with_nested(p, nested)?;
        let Some((normals, at)) = p.texture("normalmap")? else {
            return Err(p.missing("texture", "normalmap").problem(
                "a \"normalmap\" needs its `normalmap` <texture> (an RGB \"bitmap\" whose \
                 colours encode the normals)",
            ));
        };
        let rgb = match &*normals {
            Texture::Bitmap(b) => b.channels() == Channels::Rgb,
            Texture::RawConstant(r) => r.channels == 3,
            _ => false,
        };
        if !rgb {
            return Err(at.problem(
                "the `normalmap` texture must be an RGB \"bitmap\" or a three-channel \
                 \"rawconstant\" (Mitsuba reads the normal from three channels; a \
                 one-channel one, a \"checkerboard\" or a mesh attribute has none here)",
            ));
        }
        Ok(Self {
            normals,
            material,
            options,
        })
    }

    /// The perturbed normal at the hit, in the local frame (not normalised), as Mitsuba's
    /// `2 · eval_3(si) − 1`.
    #[inline]
    pub fn perturbation(&self, ctx: BsdfContext) -> Vec3 {
        self.normals.eval_rgb(ctx.at) * 2.0 - Vec3::ONE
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
    use crate::bsdf::Uniforms;
    use crate::bsdf::testing::{check_material_in, wo_at};
    use crate::color::Rgb;
    use crate::geometry::Vec2;
    use crate::material::Material;
    use crate::material::{Conductor, Diffuse, Microfacet, MicrofacetKind, RoughConductor};
    use crate::texture::{Bitmap, BitmapOptions, Channels};

    /// A 2 × 2 raw map with four normals, each bent by about 25° in a different direction.
    fn tilted_map() -> Arc<Texture> {
        let normals = [
            Vec3::new(0.4, 0.1, 0.9),
            Vec3::new(-0.3, 0.3, 0.9),
            Vec3::new(0.1, -0.45, 0.9),
            Vec3::new(0.0, 0.0, 1.0),
        ];
        let texels = normals
            .iter()
            .flat_map(|n| {
                let c = (n.normalize() + Vec3::ONE) * 0.5;
                [c.x, c.y, c.z]
            })
            .collect();
        let options = BitmapOptions {
            raw: true,
            ..BitmapOptions::default()
        };
        Arc::new(Texture::Bitmap(
            Bitmap::from_texels(2, 2, Channels::Rgb, texels, &options).unwrap(),
        ))
    }

    fn mapped(material: Material) -> Material {
        Material::NormalMap(Box::new(NormalMap {
            normals: tilted_map(),
            material,
            options: PerturbOptions::default(),
        }))
    }

    /// Texture coordinates at a texel centre and between texels.
    const UVS: [Vec2; 2] = [Vec2::new(0.25, 0.25), Vec2::new(0.6, 0.3)];

    #[test]
    fn a_flat_map_changes_nothing() {
        // (0.5, 0.5, 1) everywhere is the unperturbed normal: the nested material exactly.
        let texels = [0.5, 0.5, 1.0].repeat(4);
        let flat = Arc::new(Texture::Bitmap(
            Bitmap::from_texels(2, 2, Channels::Rgb, texels, &BitmapOptions::default()).unwrap(),
        ));
        let metal = Material::RoughConductor(RoughConductor {
            distribution: Microfacet::new(MicrofacetKind::Ggx, 0.3, 0.3).into(),
            eta: Rgb::new(0.2, 0.9, 1.1).into(),
            k: Rgb::new(3.9, 2.4, 2.2).into(),
            specular_reflectance: Rgb::ONE.into(),
        });
        let m = Material::NormalMap(Box::new(NormalMap {
            normals: flat,
            material: metal.clone(),
            options: PerturbOptions::default(),
        }));
        let ctx = BsdfContext::RADIANCE;
        for (wo, wi) in [(wo_at(20.0), wo_at(50.0)), (wo_at(70.0), wo_at(10.0))] {
            let a = m.eval(wo, wi, ctx);
            let b = metal.eval(wo, wi, ctx);
            assert!(
                (a - b).abs().max_element() <= 1e-5 * b.max_element(),
                "{a} vs {b}"
            );
            assert!((m.pdf(wo, wi, ctx) - metal.pdf(wo, wi, ctx)).abs() < 1e-4);
        }
    }

    #[test]
    fn normal_mapped_materials_pass_every_test() {
        let diffuse = Material::Diffuse(Diffuse::new(Rgb::new(0.9, 0.6, 0.3)));
        let metal = Material::RoughConductor(RoughConductor {
            distribution: Microfacet::new(MicrofacetKind::Beckmann, 0.2, 0.2).into(),
            eta: Rgb::ZERO.into(),
            k: Rgb::ONE.into(),
            specular_reflectance: Rgb::ONE.into(),
        });
        for (material, at) in [(diffuse, UVS[0]), (metal, UVS[1])] {
            let ctx = BsdfContext {
                at: at.into(),
                ..BsdfContext::RADIANCE
            };
            check_material_in(&mapped(material), true, ctx, false);
        }
    }

    #[test]
    fn a_normal_mapped_mirror_reflects_about_the_mapped_normal() {
        let m = mapped(Material::Conductor(Conductor::mirror(Rgb::ONE)));
        let ctx = BsdfContext {
            at: UVS[0].into(),
            ..BsdfContext::RADIANCE
        };
        let n = Vec3::new(0.4, 0.1, 0.9).normalize();
        let wo = Vec3::new(-0.2, 0.1, 1.0).normalize();
        let branches = m.delta_branches(wo, ctx);
        assert_eq!(branches.len(), 1);
        let b = branches.iter().next().unwrap();
        let want = n * (2.0 * n.dot(wo)) - wo;
        assert!((b.wi - want).length() < 1e-4, "{} vs {want}", b.wi);
        // Light overhead of the bent normal is not shadowed much; the sampler agrees.
        let u = Uniforms {
            lobe: 0.5,
            dir: (0.5, 0.5),
        };
        let s = m.sample(wo, u, ctx).unwrap();
        assert!((s.wi - want).length() < 1e-4);
        assert!((s.weight - b.weight).abs().max_element() < 1e-6);
        assert!(s.weight.x > 0.9 && s.weight.x <= 1.0, "{}", s.weight);
    }
}
