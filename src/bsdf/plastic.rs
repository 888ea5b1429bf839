//! Smooth plastic (Mitsuba's `plastic`): a diffuse base under a smooth dielectric coating.
//! Light is mirrored by the coating with its Fresnel reflectance `F(cos θo)`, or enters,
//! scatters diffusely off the base, and leaves after any number of internal reflections off the
//! coating's underside, which Mitsuba sums in closed form with the coating's hemispherical
//! internal reflectance `Fdr` ([`fresnel_diffuse_reflectance`] at `1/η`):
//!
//! `f_diffuse = ρ / (1 − Fdr) · (1 − F(cos θo)) (1 − F(cos θi)) / (π η²)`
//!
//! and with `nonlinear` set, `ρ / (1 − ρ Fdr)` instead: the darker, more saturated colour that
//! real varnished surfaces take (off by default, so that textures keep their colour). The
//! mirror part is a delta lobe of weight `F(cos θo) · specular_reflectance`.
//!
//! | Mitsuba parameter | here | default |
//! | --- | --- | --- |
//! | `diffuse_reflectance` | [`Plastic::diffuse_reflectance`] | 0.5 |
//! | `specular_reflectance` | [`Plastic::specular_reflectance`] | 1 |
//! | `int_ior`, `ext_ior` | [`Plastic::eta`] (their ratio) | `polypropylene` (1.49), `air` |
//! | `nonlinear` | [`Plastic::nonlinear`] | false |

use super::dielectric::DeltaBranch;
use super::dielectric::EXT_IOR;
use super::fresnel::{fresnel, fresnel_diffuse_reflectance};
use super::{BsdfSample, Lobes, Uniforms, reflect_local};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::plugin::{ByFormat, Properties, Read};
use crate::sampling::cosine_hemisphere;
use crate::spectrum::SpectrumUse;
use crate::texture::{ColorValue, TexPoint, Textured, luminance};
use std::f32::consts::FRAC_1_PI;

/// The default index of a plastic's coating: Mitsuba's `"polypropylene"`, 1.49 in both.
pub const INT_IOR: ByFormat<f32> = ByFormat::new(1.49, 1.49);

/// The parameters of Mitsuba's `plastic`, read by [`Plastic::from_properties`].
///
#[doc = include_str!("plastic.md")]
pub const PARAMETERS: &str = include_str!("plastic.md");

/// A plastic's base, tint, indices of refraction and `nonlinear`, which the smooth and the
/// rough one share.
pub(crate) fn common(p: &Properties) -> Read<(ColorValue, ColorValue, f32, f32, bool)> {
    let int_ior = p.ior("int_ior", INT_IOR)?;
    let ext_ior = p.ior("ext_ior", EXT_IOR)?;
    Ok((
        p.color("diffuse_reflectance", 0.5, SpectrumUse::Reflectance)?,
        p.color("specular_reflectance", 1.0, SpectrumUse::Reflectance)?,
        int_ior,
        ext_ior,
        p.boolean("nonlinear", false)?,
    ))
}

/// Smooth plastic.
#[derive(Clone, Debug, PartialEq)]
pub struct Plastic {
    /// Albedo of the diffuse base (Mitsuba takes a texture).
    pub diffuse_reflectance: ColorValue,
    /// Factor on the coating's mirror reflection (1 is physical; a texture too).
    pub specular_reflectance: ColorValue,
    /// Relative index of the coating, inside over outside.
    pub eta: f32,
    /// Whether internal scattering shifts the colour (`ρ / (1 − ρ Fdr)`).
    pub nonlinear: bool,
    /// The coating's internal diffuse reflectance `Fdr` (precomputed, as Mitsuba does).
    pub fdr_int: f32,
    /// The probability weight of the mirror lobe against the diffuse one, from the mean
    /// reflectances: `s / (d + s)` (Mitsuba's `specular_sampling_weight`).
    pub specular_sampling_weight: f32,
}

impl Plastic {
    /// Mitsuba's `plastic` from its description ([`PARAMETERS`]).
    pub fn from_properties(p: &Properties) -> Read<Self> {
        let (diffuse, specular, int_ior, ext_ior, nonlinear) = common(p)?;
        Ok(Self::new(diffuse, specular, int_ior / ext_ior, nonlinear))
    }

    /// Plastic of the given base, tint and coating index, with Mitsuba's precomputed terms.
    pub fn new(
        diffuse_reflectance: impl Into<ColorValue>,
        specular_reflectance: impl Into<ColorValue>,
        eta: f32,
        nonlinear: bool,
    ) -> Self {
        let (diffuse_reflectance, specular_reflectance) =
            (diffuse_reflectance.into(), specular_reflectance.into());
        let d_mean = mean(&diffuse_reflectance);
        let s_mean = mean(&specular_reflectance);
        Self {
            diffuse_reflectance,
            specular_reflectance,
            eta,
            nonlinear,
            fdr_int: fresnel_diffuse_reflectance(1.0 / eta),
            specular_sampling_weight: sampling_weight(d_mean, s_mean),
        }
    }

    /// The lobes it has.
    pub fn lobes(&self) -> Lobes {
        Lobes::DELTA_REFLECTION | Lobes::DIFFUSE_REFLECTION
    }

    /// The diffuse base as seen through the coating, before the Fresnel transmissions:
    /// `ρ / (1 − Fdr)` or, nonlinear, `ρ / (1 − ρ Fdr)`.
    #[inline]
    pub(crate) fn internal(diffuse: Rgb, fdr: f32, nonlinear: bool) -> Rgb {
        if nonlinear {
            diffuse / (Rgb::ONE - diffuse * fdr)
        } else {
            diffuse / (1.0 - fdr)
        }
    }

    /// `f(wo, wi)` of the diffuse part (the mirror is a delta).
    pub fn eval(&self, wo: Vec3, wi: Vec3, at: TexPoint) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::ZERO;
        }
        let f_o = fresnel(wo.z, self.eta).reflectance;
        let f_i = fresnel(wi.z, self.eta).reflectance;
        Self::internal(
            self.diffuse_reflectance.eval(at),
            self.fdr_int,
            self.nonlinear,
        ) * ((1.0 - f_o) * (1.0 - f_i) * FRAC_1_PI / (self.eta * self.eta))
    }

    /// The probability of choosing the mirror lobe from `wo` (both lobes allowed).
    #[inline]
    fn specular_probability(&self, cos_o: f32) -> f32 {
        let f = fresnel(cos_o, self.eta).reflectance;
        let ps = f * self.specular_sampling_weight;
        let pd = (1.0 - f) * (1.0 - self.specular_sampling_weight);
        if ps + pd > 0.0 { ps / (ps + pd) } else { 0.0 }
    }

    /// The density of the diffuse part of [`Self::sample`].
    pub fn pdf(&self, wo: Vec3, wi: Vec3, mask: Lobes) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 || !mask.contains(Lobes::DIFFUSE_REFLECTION) {
            return 0.0;
        }
        let p_diffuse = if mask.contains(Lobes::DELTA_REFLECTION) {
            1.0 - self.specular_probability(wo.z)
        } else {
            1.0
        };
        wi.z * FRAC_1_PI * p_diffuse
    }

    /// The mirror with a probability steered by the Fresnel reflectance and the mean
    /// reflectances, else a cosine-distributed direction.
    pub fn sample(&self, wo: Vec3, u: Uniforms, mask: Lobes, at: TexPoint) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let has_specular = mask.contains(Lobes::DELTA_REFLECTION);
        let has_diffuse = mask.contains(Lobes::DIFFUSE_REFLECTION);
        let p_specular = match (has_specular, has_diffuse) {
            (false, false) => return None,
            (true, false) => 1.0,
            (false, true) => 0.0,
            (true, true) => self.specular_probability(wo.z),
        };
        let f_o = fresnel(wo.z, self.eta).reflectance;
        if u.lobe < p_specular {
            return Some(BsdfSample {
                wi: reflect_local(wo),
                weight: self.specular_reflectance.eval(at) * (f_o / p_specular),
                pdf: p_specular,
                lobe: Lobes::DELTA_REFLECTION,
                eta: 1.0,
            });
        }
        let wi = cosine_hemisphere(u.dir.0, u.dir.1);
        if wi.z <= 0.0 {
            return None;
        }
        let p_diffuse = 1.0 - p_specular;
        let f_i = fresnel(wi.z, self.eta).reflectance;
        let weight = Self::internal(
            self.diffuse_reflectance.eval(at),
            self.fdr_int,
            self.nonlinear,
        ) * ((1.0 - f_o) * (1.0 - f_i) / (self.eta * self.eta * p_diffuse));
        Some(BsdfSample {
            wi,
            weight,
            pdf: wi.z * FRAC_1_PI * p_diffuse,
            lobe: Lobes::DIFFUSE_REFLECTION,
            eta: 1.0,
        })
    }

    /// The coating's mirror reflection with its full weight.
    pub fn branch(&self, wo: Vec3, at: TexPoint) -> Option<DeltaBranch> {
        (wo.z > 0.0).then(|| DeltaBranch {
            wi: reflect_local(wo),
            weight: self.specular_reflectance.eval(at) * fresnel(wo.z, self.eta).reflectance,
            lobe: Lobes::DELTA_REFLECTION,
        })
    }
}

/// Mitsuba's `Texture::mean` of a colour parameter: the mean of the three channels of a
/// constant, the luminance of a bitmap's mean texel.
#[inline]
pub(crate) fn mean(c: &ColorValue) -> f32 {
    match c {
        Textured::Constant(c) => (c.x + c.y + c.z) / 3.0,
        Textured::Texture(t) => luminance(t.mean()),
    }
}

/// Mitsuba's `specular_sampling_weight`: the mirror's share by mean reflectance.
#[inline]
pub(crate) fn sampling_weight(d_mean: f32, s_mean: f32) -> f32 {
    if d_mean + s_mean > 0.0 {
        s_mean / (d_mean + s_mean)
    } else {
        0.5
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::BsdfContext;
    use crate::bsdf::testing::{albedos, check_material};
    use crate::material::Material;

    #[test]
    fn plastics_pass_every_test() {
        for (d, s, eta, nonlinear) in [
            (Rgb::splat(0.5), Rgb::ONE, 1.49, false),
            (Rgb::new(0.8, 0.2, 0.1), Rgb::splat(0.5), 1.6, true),
            (Rgb::splat(0.02), Rgb::ONE, 1.9, false),
        ] {
            check_material(&Material::Plastic(Plastic::new(d, s, eta, nonlinear)), true);
        }
    }

    #[test]
    fn white_plastic_reflects_what_its_coating_lets_out() {
        // With a white base every photon that enters comes out again after enough bounces:
        // albedo = F(θo) + (1 − F(θo)) (1 − F̄_ext) / (η² (1 − Fdr)), where F̄_ext is the
        // coating's hemispherical reflectance from outside, integrated here, and Fdr the fit
        // Mitsuba uses for the inside. The two would cancel exactly (η² (1 − F̄_int) =
        // 1 − F̄_ext); with the fit the prediction is still exact for the model.
        for eta in [1.3f32, 1.49, 1.9] {
            let p = Plastic::new(Rgb::ONE, Rgb::ONE, eta, false);
            let n = 20_000;
            let mut sum = 0.0f64;
            for i in 0..n {
                let c = (i as f32 + 0.5) / n as f32;
                sum += f64::from(fresnel(c, eta).reflectance * c);
            }
            let f_ext = (2.0 * sum / n as f64) as f32;
            let m = Material::Plastic(p.clone());
            for (theta, a, e) in albedos(&m, &[0.0, 45.0, 80.0], BsdfContext::IMPORTANCE) {
                let f = fresnel(wo_cos(theta), eta).reflectance;
                let want = f + (1.0 - f) * (1.0 - f_ext) / (eta * eta * (1.0 - p.fdr_int));
                assert!(
                    (a.x - want).abs() < 4.0 * e.x + 1e-4,
                    "η {eta} {theta}°: {a} vs {want}"
                );
                assert!((want - 1.0).abs() < 0.02, "the fit is off: {want}");
            }
        }
    }

    fn wo_cos(theta: f32) -> f32 {
        crate::bsdf::testing::wo_at(theta).z
    }
}
