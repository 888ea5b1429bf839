//! Rough plastic (Mitsuba's `roughplastic`): a diffuse base under a rough dielectric coating.
//! The coating reflects as a microfacet dielectric would (`F D G / (4 cos θo cos θi)`, tinted by
//! `specular_reflectance`); the rest enters, scatters off the base and leaves:
//!
//! `f_diffuse = ρ / (1 − Fdr) · t(cos θo) t(cos θi) / (π η²)`
//!
//! where `t(μ)` is the coating's rough transmittance at incidence `μ` and `Fdr` its
//! hemispherical internal reflectance (`ρ / (1 − ρ Fdr)` with `nonlinear`). Mitsuba precomputes
//! both once per material by Gauss–Legendre quadrature over visible microfacet normals — `t` at
//! 64 cosines, interpolated linearly — and so does [`RoughPlastic::new`], in the same way, so that
//! the two agree.
//!
//! | Mitsuba parameter | here | default |
//! | --- | --- | --- |
//! | `diffuse_reflectance`, `specular_reflectance` | fields | 0.5, 1 |
//! | `int_ior`, `ext_ior` | [`RoughPlastic::eta`] | `polypropylene`, `air` |
//! | `distribution`, `alpha`, `sample_visible` | [`RoughPlastic::distribution`] (isotropic only, as in Mitsuba) | beckmann, 0.1, true |
//! | `nonlinear` | [`RoughPlastic::nonlinear`] | false |

use super::fresnel::{fresnel, reflect_about, refract_about};
use super::microfacet::{Microfacet, Roughness};
use super::plastic::{Plastic, mean, sampling_weight};
use super::rough_conductor::reflection_pdf;
use super::{BsdfSample, ClassicParts, Lobes, Uniforms};
use crate::color::Rgb;
use crate::color::luminance;
use crate::geometry::Vec3;
use crate::plugin::{Properties, Read};
use crate::sampling::cosine_hemisphere;
use crate::texture::{ColorValue, TexPoint};
use std::f32::consts::FRAC_1_PI;

/// Cosines at which the coating's transmittance is tabulated (Mitsuba's
/// `MI_ROUGH_TRANSMITTANCE_RES`).
pub const TRANSMITTANCE_RES: usize = 64;

/// Rough plastic.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughPlastic {
    /// The coating's distribution of microfacet normals (isotropic).
    pub distribution: Microfacet,
    /// Albedo of the diffuse base (a texture in Mitsuba).
    pub diffuse_reflectance: ColorValue,
    /// Factor on the coating's reflection (a texture in Mitsuba).
    pub specular_reflectance: ColorValue,
    /// Relative index of the coating, inside over outside.
    pub eta: f32,
    /// Whether internal scattering shifts the colour.
    pub nonlinear: bool,
    /// The mirror lobe's sampling share by mean reflectance.
    pub specular_sampling_weight: f32,
    /// The coating's transmittance from outside, at `μ = i / (RES − 1)`.
    pub external_transmittance: [f32; TRANSMITTANCE_RES],
    /// The coating's hemispherical reflectance from inside.
    pub internal_reflectance: f32,
}

/// The parameters of Mitsuba's `roughplastic`, read by [`RoughPlastic::from_properties`].
///
#[doc = include_str!("rough_plastic.md")]
pub const PARAMETERS: &str = include_str!("rough_plastic.md");

impl RoughPlastic {
    /// Mitsuba's `roughplastic` from its description ([`PARAMETERS`]): an isotropic
    /// distribution whose roughness is a number, not a texture, and two different indices of
    /// refraction.
    pub fn from_properties(p: &Properties) -> Read<Self> {
        let (diffuse, specular, int_ior, ext_ior, nonlinear) = super::plastic::common(p)?;
        p.check_iors_differ(int_ior, ext_ior, &["int_ior"])?;
        let distribution = Roughness::from_properties(p, true)?.constant();
        Ok(Self::new(
            distribution,
            diffuse,
            specular,
            int_ior / ext_ior,
            nonlinear,
        ))
    }

    /// How the classic model sees it lit at `cos_i` from the front: its smooth limit, the
    /// diffuse colour under a Fresnel-weighted mirror (its back is black).
    pub(crate) fn classic_parts(&self, cos_i: f32) -> ClassicParts {
        ClassicParts {
            color: self.diffuse_reflectance.mean(),
            mirror: fresnel(cos_i, self.eta).reflectance
                * luminance(self.specular_reflectance.mean()),
            ..ClassicParts::NONE
        }
    }

    /// Rough plastic with Mitsuba's precomputed tables.
    pub fn new(
        distribution: Microfacet,
        diffuse_reflectance: impl Into<ColorValue>,
        specular_reflectance: impl Into<ColorValue>,
        eta: f32,
        nonlinear: bool,
    ) -> Self {
        let (diffuse_reflectance, specular_reflectance) =
            (diffuse_reflectance.into(), specular_reflectance.into());
        let specular_sampling_weight =
            sampling_weight(mean(&diffuse_reflectance), mean(&specular_reflectance));
        // The tables are computed with visible-normal quadrature whatever `sample_visible` is.
        let quadrature = Microfacet {
            sample_visible: true,
            ..distribution
        };
        let mut external_transmittance = [0.0; TRANSMITTANCE_RES];
        let mut internal_sum = 0.0;
        for (i, t) in external_transmittance.iter_mut().enumerate() {
            let mu = (i as f32 / (TRANSMITTANCE_RES - 1) as f32).max(1e-6);
            let wi = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
            *t = rough_transmittance(&quadrature, wi, eta);
            internal_sum += rough_reflectance(&quadrature, wi, 1.0 / eta) * mu;
        }
        Self {
            distribution,
            diffuse_reflectance,
            specular_reflectance,
            eta,
            nonlinear,
            specular_sampling_weight,
            external_transmittance,
            internal_reflectance: 2.0 * internal_sum / TRANSMITTANCE_RES as f32,
        }
    }

    /// The lobes it has.
    pub fn lobes(&self) -> Lobes {
        Lobes::GLOSSY_REFLECTION | Lobes::DIFFUSE_REFLECTION
    }

    /// The coating's transmittance at incidence `cos`, interpolated in the table.
    #[inline]
    fn transmittance(&self, cos: f32) -> f32 {
        let x = cos * (TRANSMITTANCE_RES - 1) as f32;
        let index = (x.max(0.0) as usize).min(TRANSMITTANCE_RES - 2);
        let (v0, v1) = (
            self.external_transmittance[index],
            self.external_transmittance[index + 1],
        );
        v0 + (v1 - v0) * (x - index as f32)
    }

    /// `f(wo, wi)` of the lobes in `mask`.
    pub fn eval(&self, wo: Vec3, wi: Vec3, mask: Lobes, at: TexPoint) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::ZERO;
        }
        let mut value = Rgb::ZERO;
        if mask.contains(Lobes::GLOSSY_REFLECTION) {
            let h = (wo + wi).normalize();
            let d = self.distribution.eval(h);
            let f = fresnel(wo.dot(h), self.eta).reflectance;
            let g = self.distribution.g(wo, wi, h);
            value += self.specular_reflectance.eval(at) * (f * d * g / (4.0 * wo.z * wi.z));
        }
        if mask.contains(Lobes::DIFFUSE_REFLECTION) {
            let t = self.transmittance(wo.z) * self.transmittance(wi.z);
            value += Plastic::internal(
                self.diffuse_reflectance.eval(at),
                self.internal_reflectance,
                self.nonlinear,
            ) * (FRAC_1_PI * t / (self.eta * self.eta));
        }
        value
    }

    /// The probability of sampling the coating's reflection from `wo`, given the mask.
    #[inline]
    fn specular_probability(&self, cos_o: f32, mask: Lobes) -> f32 {
        let has_s = mask.contains(Lobes::GLOSSY_REFLECTION);
        let has_d = mask.contains(Lobes::DIFFUSE_REFLECTION);
        if has_s != has_d {
            return if has_s { 1.0 } else { 0.0 };
        }
        let t = self.transmittance(cos_o);
        let ps = (1.0 - t) * self.specular_sampling_weight;
        let pd = t * (1.0 - self.specular_sampling_weight);
        if ps + pd > 0.0 { ps / (ps + pd) } else { 0.0 }
    }

    /// The density of [`Self::sample`].
    pub fn pdf(&self, wo: Vec3, wi: Vec3, mask: Lobes) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let has_s = mask.contains(Lobes::GLOSSY_REFLECTION);
        let has_d = mask.contains(Lobes::DIFFUSE_REFLECTION);
        if !has_s && !has_d {
            return 0.0;
        }
        let p_s = self.specular_probability(wo.z, mask);
        let h = (wo + wi).normalize();
        p_s * reflection_pdf(&self.distribution, wo, wi, h) + (1.0 - p_s) * wi.z * FRAC_1_PI
    }

    /// The coating's reflection about a sampled normal, or a cosine-distributed direction.
    pub fn sample(&self, wo: Vec3, u: Uniforms, mask: Lobes, at: TexPoint) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let has_s = mask.contains(Lobes::GLOSSY_REFLECTION);
        let has_d = mask.contains(Lobes::DIFFUSE_REFLECTION);
        if !has_s && !has_d {
            return None;
        }
        let specular = u.lobe < self.specular_probability(wo.z, mask);
        let (wi, lobe) = if specular {
            let (m, _) = self.distribution.sample(wo, u.dir);
            (reflect_about(wo, m), Lobes::GLOSSY_REFLECTION)
        } else {
            (
                cosine_hemisphere(u.dir.0, u.dir.1),
                Lobes::DIFFUSE_REFLECTION,
            )
        };
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = self.pdf(wo, wi, mask);
        if pdf <= 0.0 {
            return None;
        }
        let weight = self.eval(wo, wi, mask, at) * (wi.z / pdf);
        BsdfSample::if_finite(wi, weight, pdf, lobe)
    }
}

/// Gauss–Legendre nodes and weights of order `n` on [−1, 1] (Newton's method on the Legendre
/// polynomial, in double precision).
pub(crate) fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        // Chebyshev-like initial guess of the i-th root, from the top.
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut derivative = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            // p1 = P_n(x), p0 = P_{n−1}(x).
            derivative = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let step = p1 / derivative;
            x -= step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        let weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
        out.push((x, weight));
    }
    out.reverse();
    out
}

/// The fraction of light arriving from `wi` (outside) that the rough coating of relative index
/// `eta` transmits once, by quadrature over visible normals (Mitsuba's `eval_transmittance`).
pub(crate) fn rough_transmittance(distribution: &Microfacet, wi: Vec3, eta: f32) -> f32 {
    let res = if eta > 1.0 { 32 } else { 128 };
    quadrature(res, |u| {
        let (m, _) = distribution.sample(wi, u);
        let fr = fresnel(wi.dot(m), eta);
        let wo = refract_about(wi, m, fr.cos_theta_t, fr.eta_ti);
        if wo.z * wi.z >= 0.0 {
            return 0.0;
        }
        distribution.smith_g1(wo, m) * (1.0 - fr.reflectance)
    })
}

/// The fraction of light arriving from `wi` that the rough interface of relative index `eta`
/// reflects once (Mitsuba's `eval_reflectance`).
pub(crate) fn rough_reflectance(distribution: &Microfacet, wi: Vec3, eta: f32) -> f32 {
    let res = if eta > 1.0 { 32 } else { 128 };
    quadrature(res, |u| {
        let (m, _) = distribution.sample(wi, u);
        let wo = reflect_about(wi, m);
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        distribution.smith_g1(wo, m) * fresnel(wi.dot(m), eta).reflectance
    })
}

/// `∫∫ f(u) du` over the unit square by a `res × res` Gauss–Legendre product rule.
fn quadrature(res: usize, f: impl Fn((f32, f32)) -> f32) -> f32 {
    let nodes = gauss_legendre(res);
    let mut sum = 0.0f32;
    for &(y, wy) in &nodes {
        for &(x, wx) in &nodes {
            let u = ((0.5 * x + 0.5) as f32, (0.5 * y + 0.5) as f32);
            sum += f(u) * (wx * wy * 0.25) as f32;
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for n in [2usize, 5, 32, 128] {
            let nodes = gauss_legendre(n);
            let total: f64 = nodes.iter().map(|(_, w)| w).sum();
            assert!((total - 2.0).abs() < 1e-12, "{n}: Σw = {total}");
            // Exact up to degree 2n − 1: ∫ x^k over [−1, 1] = 2/(k+1) for even k.
            for k in (0..(2 * n).min(20)).step_by(2) {
                let integral: f64 = nodes.iter().map(|(x, w)| w * x.powi(k as i32)).sum();
                assert!(
                    (integral - 2.0 / (k as f64 + 1.0)).abs() < 1e-10,
                    "{n}, x^{k}: {integral}"
                );
            }
        }
    }

    #[test]
    fn a_smooth_coating_transmits_one_minus_fresnel() {
        // At α → 0 every facet is the macro surface: t(μ) = 1 − F(μ).
        let d = Microfacet::new(super::super::microfacet::MicrofacetKind::Ggx, 1e-4, 1e-4);
        for mu in [1.0f32, 0.7, 0.3] {
            let wi = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
            let t = rough_transmittance(&d, wi, 1.5);
            let want = 1.0 - fresnel(mu, 1.5).reflectance;
            assert!((t - want).abs() < 1e-3, "μ {mu}: {t} vs {want}");
        }
    }
}

#[cfg(test)]
mod harness {
    use super::*;
    use crate::bsdf::BsdfContext;
    use crate::bsdf::microfacet::MicrofacetKind;
    use crate::bsdf::testing::{albedos, check_material};
    use crate::material::Material;

    #[test]
    fn rough_plastics_pass_every_test() {
        for (kind, alpha, d, eta, nonlinear) in [
            (MicrofacetKind::Beckmann, 0.1, Rgb::splat(0.5), 1.49, false),
            (MicrofacetKind::Ggx, 0.4, Rgb::new(0.1, 0.5, 0.9), 1.9, true),
            (MicrofacetKind::Ggx, 0.05, Rgb::splat(0.8), 1.33, false),
        ] {
            let m = RoughPlastic::new(
                Microfacet::new(kind, alpha, alpha),
                d,
                Rgb::ONE,
                eta,
                nonlinear,
            );
            check_material(&Material::RoughPlastic(Box::new(m)), true);
        }
    }

    #[test]
    fn white_rough_plastic_reflects_what_its_tables_let_out() {
        // With a white base and a nearly smooth coating the albedo is the coating's Fresnel
        // reflection plus what enters, bounces inside and leaves:
        // F(θo) + t(θo) ∫ t(μ) 2μ dμ / (η² (1 − Fdr)), from the material's own tables.
        // (Mitsuba's rough plastic at α → 0 is not its smooth plastic: its internal
        // reflectance is a 64-point average, a few percent off the smooth one's fit, so the
        // white rough plastic keeps about 98 % where the smooth one keeps 100 %.)
        for eta in [1.33f32, 1.49, 1.9] {
            let p = RoughPlastic::new(
                Microfacet::new(MicrofacetKind::Ggx, 1e-3, 1e-3),
                Rgb::ONE,
                Rgb::ONE,
                eta,
                false,
            );
            let n = 10_000;
            let out: f32 = (0..n)
                .map(|i| {
                    let mu = (i as f32 + 0.5) / n as f32;
                    p.transmittance(mu) * 2.0 * mu
                })
                .sum::<f32>()
                / n as f32;
            let m = Material::RoughPlastic(Box::new(p.clone()));
            for (theta, a, e) in albedos(&m, &[0.0, 45.0, 75.0], BsdfContext::IMPORTANCE) {
                let cos = crate::bsdf::testing::wo_at(theta).z;
                let f = fresnel(cos, eta).reflectance;
                let want =
                    f + p.transmittance(cos) * out / (eta * eta * (1.0 - p.internal_reflectance));
                assert!(a.x <= 1.0 + 3.0 * e.x, "η {eta} {theta}°: {a}");
                assert!(
                    (a.x - want).abs() < 4.0 * e.x + 2e-3,
                    "η {eta} {theta}°: {a} vs {want}"
                );
            }
        }
        // And rougher coatings never create light.
        for alpha in [0.2f32, 0.6] {
            let m = Material::RoughPlastic(Box::new(RoughPlastic::new(
                Microfacet::new(MicrofacetKind::Beckmann, alpha, alpha),
                Rgb::ONE,
                Rgb::ONE,
                1.49,
                true,
            )));
            for (theta, a, e) in albedos(&m, &[0.0, 45.0, 80.0], BsdfContext::IMPORTANCE) {
                assert!(a.x <= 1.0 + 3.0 * e.x, "α {alpha} {theta}°: {a}");
            }
        }
    }
}
