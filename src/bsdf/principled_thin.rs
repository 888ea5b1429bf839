//! Mitsuba 3's `principledthin` BSDF: Burley's thin-surface variant of the Disney BSDF (2015,
//! §5), a sheet of no thickness — a leaf, a lamp shade, a sheet of paper or of coloured glass —
//! as Mitsuba writes it, lobe for lobe:
//!
//! - a **diffuse** reflection with Burley's retro-reflection (and, with `flatness`, blended
//!   towards the Hanrahan–Krueger fake subsurface), plus a **sheen** lobe at grazing angles,
//!   both weighted by `(1 − spec_trans)(1 − diff_trans / 2)`;
//! - a **specular reflection** through GGX microfacets (anisotropic through `anisotropic`) with
//!   the dielectric Fresnel reflectance of index `eta` at the facet (one interface, as Mitsuba
//!   has it, not the sheet's summed inter-reflections), tinted towards a Schlick term of
//!   the base colour by `spec_tint`, weighted by `spec_trans`;
//! - a **specular transmission** straight through the sheet (the two refractions of a thin
//!   slab cancel, so the direction is not bent): the facet reflection mirrored to the other
//!   side, on a GGX distribution of roughness scaled by `0.65 η − 0.35` (Burley 2015,
//!   figure 15), weighted by `spec_trans · (1 − F) · base_color`;
//! - a Lambertian **diffuse transmission** of weight `(1 − spec_trans) · diff_trans / 2`
//!   (`diff_trans` runs from 0 to 2).
//!
//! Every lobe has a density (no delta lobe, even at roughness 0, where α is clamped to 0.001
//! as Mitsuba does): the surface stores photons and camera paths estimate light there, as on a
//! rough dielectric. The sheet is the same from both sides (a direction pair from the back is
//! the pair from the front, both reversed), and nothing crosses into a medium, so radiance and
//! importance are transported alike and no `η²` is applied (every sample's `eta` is 1).
//!
//! | Mitsuba parameter | default | | Mitsuba parameter | default |
//! | --- | --- | --- | --- | --- |
//! | `base_color` | 0.5 | | `sheen`, `sheen_tint` | 0, 0 |
//! | `roughness` | 0.5 | | `flatness` | 0 |
//! | `anisotropic` | 0 | | `spec_tint` | 0 |
//! | `spec_trans` | 0 | | `diff_trans` (in [0, 2]) | 0 |
//! | `eta` | 1.5 | | `*_sampling_rate` (four) | 1 |

use super::fresnel::{fresnel, reflect_about};
use super::microfacet::Microfacet;
use super::principled::{
    calc_schlick, compatible, diffuse_lobe, ggx_distribution, schlick_r0_eta, schlick_weight,
    sheen_colour, tint_colour,
};
use super::{BsdfSample, ClassicParts, Lobes, Uniforms};
use crate::color::Rgb;
use crate::color::luminance;
use crate::geometry::Vec3;
use crate::plugin::{Properties, Read};
use crate::sampling::cosine_hemisphere;
use crate::spectrum::SpectrumUse;
use crate::texture::{ColorValue, ScalarValue, TexPoint};

/// The parameters of Mitsuba's `principledthin`, read by
/// [`PrincipledThin::from_properties`]: every one a number or a texture, in [0, 1] but
/// `diff_trans` (in [0, 2]), `eta` (greater than 0) and the four sampling rates (at least
/// 0, not all 0); a part is switched on when its parameter is given and not the number 0
/// (a texture always switches it on).
///
#[doc = include_str!("principled_thin.md")]
pub const PARAMETERS: &str = include_str!("principled_thin.md");
use std::f32::consts::FRAC_1_PI;

/// The thin principled BSDF's parameters: every one Mitsuba takes a texture for is a
/// constant-or-texture value, looked up at the hit's texture coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct PrincipledThin {
    /// The colour of the diffuse and transmitted parts.
    pub base_color: ColorValue,
    /// Roughness of the specular lobes, in [0, 1] (α = roughness²).
    pub roughness: ScalarValue,
    /// Anisotropy of the specular lobes, in [0, 1].
    pub anisotropic: ScalarValue,
    /// Share of the specular (dielectric) lobes against the diffuse ones, in [0, 1].
    pub spec_trans: ScalarValue,
    /// Index of refraction of the sheet, inside over outside (it sets the Fresnel term and
    /// the roughness of the transmission; nothing is refracted).
    pub eta: ScalarValue,
    /// Share of the specular reflection tinted by the base colour, in [0, 1].
    pub spec_tint: ScalarValue,
    /// Weight of the sheen lobe, in [0, 1].
    pub sheen: ScalarValue,
    /// Share of the sheen tinted by the base colour, in [0, 1].
    pub sheen_tint: ScalarValue,
    /// Blend of the diffuse lobe towards the fake subsurface one, in [0, 1].
    pub flatness: ScalarValue,
    /// Mitsuba's `diff_trans`, in [0, 2]: twice the share of the diffuse part that is
    /// transmitted.
    pub diff_trans: ScalarValue,
    /// The relative sampling rates of the four lobes.
    pub rates: ThinSamplingRates,
    /// Which of the optional parts are on (Mitsuba switches a part on when its parameter is
    /// given and not the number 0; a texture always switches it on).
    pub has: ThinParts,
}

/// The relative rates at which [`PrincipledThin`] samples its lobes (Mitsuba's
/// `*_sampling_rate` parameters).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinSamplingRates {
    /// `specular_reflectance_sampling_rate`.
    pub spec_reflect: f32,
    /// `specular_transmittance_sampling_rate`.
    pub spec_trans: f32,
    /// `diffuse_reflectance_sampling_rate`.
    pub diff_reflect: f32,
    /// `diffuse_transmittance_sampling_rate`.
    pub diff_trans: f32,
}

impl ThinSamplingRates {
    /// Whether any lobe would be sampled (not every rate 0), as Mitsuba requires.
    pub fn samples_a_lobe(&self) -> bool {
        self.spec_reflect + self.spec_trans + self.diff_reflect + self.diff_trans > 0.0
    }
}

impl Default for ThinSamplingRates {
    fn default() -> Self {
        Self {
            spec_reflect: 1.0,
            spec_trans: 1.0,
            diff_reflect: 1.0,
            diff_trans: 1.0,
        }
    }
}

/// The optional parts of [`PrincipledThin`] that are switched on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ThinParts {
    /// `anisotropic`.
    pub anisotropic: bool,
    /// `spec_trans` (without it the sheet has no specular lobe at all).
    pub spec_trans: bool,
    /// `sheen`.
    pub sheen: bool,
    /// `sheen_tint`.
    pub sheen_tint: bool,
    /// `flatness`.
    pub flatness: bool,
    /// `spec_tint`.
    pub spec_tint: bool,
    /// `diff_trans`.
    pub diff_trans: bool,
}

impl Default for PrincipledThin {
    fn default() -> Self {
        Self {
            base_color: Rgb::splat(0.5).into(),
            roughness: 0.5.into(),
            anisotropic: 0.0.into(),
            spec_trans: 0.0.into(),
            eta: 1.5.into(),
            spec_tint: 0.0.into(),
            sheen: 0.0.into(),
            sheen_tint: 0.0.into(),
            flatness: 0.0.into(),
            diff_trans: 0.0.into(),
            rates: ThinSamplingRates::default(),
            has: ThinParts::default(),
        }
    }
}

/// The parameters at one point (textures looked up, switched-off parts at 0, `diff_trans`
/// halved to [0, 1]).
#[derive(Clone, Debug, PartialEq)]
struct Params {
    base_color: Rgb,
    roughness: f32,
    anisotropic: f32,
    spec_trans: f32,
    eta: f32,
    spec_tint: f32,
    sheen: f32,
    sheen_tint: f32,
    flatness: f32,
    diff_trans: f32,
    rates: ThinSamplingRates,
    has: ThinParts,
}

/// The normalised probabilities of choosing each lobe.
#[derive(Clone, Copy, Debug)]
struct Choice {
    spec_reflect: f32,
    spec_trans: f32,
    diff_reflect: f32,
    diff_trans: f32,
}

impl PrincipledThin {
    /// Mitsuba's `principledthin` from its description ([`PARAMETERS`]).
    pub fn from_properties(p: &Properties) -> Read<Self> {
        let unit = |v: f32| (0.0..=1.0).contains(&v);
        let fraction = |name: &str, default: f32| p.scalar_in(name, default, unit, "in [0, 1]");
        let (roughness, _) = fraction("roughness", 0.5)?;
        let (anisotropic, has_anisotropic) = fraction("anisotropic", 0.0)?;
        let (spec_trans, has_spec_trans) = fraction("spec_trans", 0.0)?;
        let (spec_tint, has_spec_tint) = fraction("spec_tint", 0.0)?;
        let (sheen, has_sheen) = fraction("sheen", 0.0)?;
        let (sheen_tint, has_sheen_tint) = fraction("sheen_tint", 0.0)?;
        let (flatness, has_flatness) = fraction("flatness", 0.0)?;
        let (diff_trans, has_diff_trans) =
            p.scalar_in("diff_trans", 0.0, |v| (0.0..=2.0).contains(&v), "in [0, 2]")?;
        let (eta, _) = p.scalar_in("eta", 1.5, |e| e > 0.0, "greater than 0")?;
        let rate = |name: &str| Ok(p.number_in(name, 1.0, |v| v >= 0.0, "at least 0")?.0);
        let rates = ThinSamplingRates {
            spec_reflect: rate("specular_reflectance_sampling_rate")?,
            spec_trans: rate("specular_transmittance_sampling_rate")?,
            diff_reflect: rate("diffuse_reflectance_sampling_rate")?,
            diff_trans: rate("diffuse_transmittance_sampling_rate")?,
        };
        if !rates.samples_a_lobe() {
            let at = p
                .get("diffuse_reflectance_sampling_rate")
                .map(|r| r.at.clone())
                .expect("a rate of 0 was given");
            return Err(at.problem(
                "the four sampling rates of a \"principledthin\" are all 0: no lobe could be \
                 sampled",
            ));
        }
        Ok(Self {
            base_color: p.color("base_color", 0.5, SpectrumUse::Reflectance)?,
            roughness,
            anisotropic,
            spec_trans,
            eta,
            spec_tint,
            sheen,
            sheen_tint,
            flatness,
            diff_trans,
            rates,
            has: ThinParts {
                anisotropic: has_anisotropic,
                spec_trans: has_spec_trans,
                sheen: has_sheen,
                sheen_tint: has_sheen_tint,
                flatness: has_flatness,
                spec_tint: has_spec_tint,
                diff_trans: has_diff_trans,
            },
        })
    }

    /// How the classic model sees it lit at `cos_i`: its smooth limit, the specular part a
    /// mirror and a pane (straight through, index 1), the diffuse reflection the colour, on
    /// both sides alike.
    pub(crate) fn classic_parts(&self, cos_i: f32) -> ClassicParts {
        let f = fresnel(cos_i, self.eta.mean()).reflectance;
        let spec_trans = if self.has.spec_trans {
            self.spec_trans.mean()
        } else {
            0.0
        };
        let diff_trans = if self.has.diff_trans {
            self.diff_trans.mean() / 2.0
        } else {
            0.0
        };
        let base_color = self.base_color.mean();
        ClassicParts {
            color: base_color * ((1.0 - spec_trans) * (1.0 - diff_trans)),
            mirror: (spec_trans * f).clamp(0.0, 1.0),
            transmit: spec_trans * (1.0 - f) * luminance(base_color).clamp(0.0, 1.0),
            eta: 1.0,
        }
    }

    /// The lobes it has.
    pub fn lobes(&self) -> Lobes {
        let mut l = Lobes::DIFFUSE_REFLECTION;
        if self.has.spec_trans {
            l |= Lobes::GLOSSY_REFLECTION | Lobes::GLOSSY_TRANSMISSION;
        }
        if self.has.diff_trans {
            l |= Lobes::DIFFUSE_TRANSMISSION;
        }
        l
    }

    /// Whether a parameter varies over the surface.
    pub fn is_textured(&self) -> bool {
        self.base_color.is_textured()
            || [
                &self.roughness,
                &self.anisotropic,
                &self.spec_trans,
                &self.eta,
                &self.spec_tint,
                &self.sheen,
                &self.sheen_tint,
                &self.flatness,
                &self.diff_trans,
            ]
            .iter()
            .any(|v| v.is_textured())
    }

    /// The parameters at `at`.
    #[inline]
    fn at(&self, at: TexPoint) -> Params {
        let on = |has: bool, v: &ScalarValue| if has { v.eval(at) } else { 0.0 };
        Params {
            base_color: self.base_color.eval(at),
            roughness: self.roughness.eval(at),
            anisotropic: on(self.has.anisotropic, &self.anisotropic),
            spec_trans: on(self.has.spec_trans, &self.spec_trans),
            eta: self.eta.eval(at),
            spec_tint: on(self.has.spec_tint, &self.spec_tint),
            sheen: on(self.has.sheen, &self.sheen),
            sheen_tint: on(self.has.sheen_tint, &self.sheen_tint),
            flatness: on(self.has.flatness, &self.flatness),
            diff_trans: on(self.has.diff_trans, &self.diff_trans) / 2.0,
            rates: self.rates,
            has: self.has,
        }
    }

    /// `f(wo, wi)` of every lobe (Mitsuba's has no per-lobe masking).
    pub fn eval(&self, wo: Vec3, wi: Vec3, at: TexPoint) -> Rgb {
        self.at(at).eval(wo, wi)
    }

    /// The density of [`Self::sample`].
    pub fn pdf(&self, wo: Vec3, wi: Vec3, at: TexPoint) -> f32 {
        self.at(at).pdf(wo, wi)
    }

    /// A direction from one lobe, chosen by the sampling rates; the weight is
    /// `f · |cos θi| / pdf` of the whole BSDF.
    pub fn sample(&self, wo: Vec3, u: Uniforms, at: TexPoint) -> Option<BsdfSample> {
        self.at(at).sample(wo, u)
    }
}

/// `(wo, wi)` seen from the front: the thin sheet is symmetric, so a pair whose `wo` is
/// below the surface is the reversed pair above it (Mitsuba's `mulsign` by `cos θo`).
#[inline]
fn to_front(wo: Vec3, wi: Vec3) -> (Vec3, Vec3) {
    if wo.z < 0.0 { (-wo, -wi) } else { (wo, wi) }
}

/// The half vector of `wo` (above) and `wi` mirrored to the upper side: a reflection's half
/// vector, and for a transmission the facet the straight-through direction was mirrored at.
#[inline]
fn half_vector(wo: Vec3, wi: Vec3) -> Vec3 {
    (wo + Vec3::new(wi.x, wi.y, wi.z.abs())).normalize()
}

impl Params {
    /// The specular reflection's distribution.
    fn reflect_distribution(&self) -> Microfacet {
        ggx_distribution(self.roughness, self.anisotropic, self.has.anisotropic)
    }

    /// The specular transmission's distribution: its roughness scaled by `0.65 η − 0.35`.
    fn transmit_distribution(&self) -> Microfacet {
        let scaled = (0.65 * self.eta - 0.35) * self.roughness;
        ggx_distribution(scaled, self.anisotropic, self.has.anisotropic)
    }

    /// The lobe probabilities (Mitsuba's: half of `spec_trans` each to the two specular
    /// lobes, the rest split by `diff_trans`, each times its sampling rate, normalised).
    fn choice(&self) -> Option<Choice> {
        let (st, dt) = (self.spec_trans, self.diff_trans);
        let spec = if self.has.spec_trans { st / 2.0 } else { 0.0 };
        let mut c = Choice {
            spec_reflect: spec * self.rates.spec_reflect,
            spec_trans: spec * self.rates.spec_trans,
            diff_reflect: self.rates.diff_reflect * (1.0 - st) * (1.0 - dt),
            diff_trans: if self.has.diff_trans {
                self.rates.diff_trans * (1.0 - st) * dt
            } else {
                0.0
            },
        };
        let total = c.spec_reflect + c.spec_trans + c.diff_reflect + c.diff_trans;
        if total <= 0.0 || !total.is_finite() {
            return None;
        }
        c.spec_reflect /= total;
        c.spec_trans /= total;
        c.diff_reflect /= total;
        c.diff_trans /= total;
        Some(c)
    }

    /// The specular reflection's Fresnel term at the facet seen at `cos` from `wo`: the
    /// dielectric one, blended by `spec_tint` towards Schlick's with the luminance-normalised
    /// base colour as tint (Mitsuba's `thin_fresnel`).
    fn thin_fresnel(&self, f_dielectric: f32, cos: f32) -> Rgb {
        let schlick = if self.has.spec_tint {
            calc_schlick(
                tint_colour(self.base_color) * schlick_r0_eta(self.eta),
                cos,
                self.eta,
            )
        } else {
            Rgb::ZERO
        };
        Rgb::splat(f_dielectric) + (schlick - Rgb::splat(f_dielectric)) * self.spec_tint
    }

    /// `f(wo, wi)` of every lobe.
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        if wo.z == 0.0 || !wo.is_finite() || !wi.is_finite() {
            return Rgb::ZERO;
        }
        let (wo, wi) = to_front(wo, wi);
        let (cos_o, cos_i) = (wo.z, wi.z);
        if cos_i == 0.0 {
            return Rgb::ZERO;
        }
        let (st, dt) = (self.spec_trans, self.diff_trans);
        let reflect = cos_i > 0.0;
        let wh = half_vector(wo, wi);
        // Mitsuba's value, which carries |cos θi|.
        let mut value = Rgb::ZERO;
        if self.has.spec_trans && st > 0.0 {
            let f = fresnel(wo.dot(wh), self.eta).reflectance;
            if reflect && compatible(wh, wo, wi, cos_o, true) {
                let d = self.reflect_distribution();
                let dg = d.eval(wh) * d.g(wo, wi, wh);
                value += self.thin_fresnel(f, wo.dot(wh)) * (st * dg / (4.0 * cos_o));
            }
            if !reflect && compatible(wh, wo, wi, cos_o, false) {
                let d = self.transmit_distribution();
                let dg = d.eval(wh) * d.g(wo, wi, wh);
                value += self.base_color * (st * (1.0 - f) * dg / (4.0 * cos_o));
            }
        }
        if reflect && st < 1.0 && dt < 1.0 {
            let fo = schlick_weight(cos_o);
            let fi = schlick_weight(cos_i);
            let cos_d = wh.dot(wi);
            let lobe = diffuse_lobe(
                fo,
                fi,
                cos_d,
                self.roughness,
                cos_i + cos_o,
                self.has.flatness.then_some(self.flatness),
            );
            let weight = (1.0 - st) * (1.0 - dt) * cos_i;
            value += self.base_color * (weight * FRAC_1_PI * lobe);
            if self.has.sheen && self.sheen > 0.0 {
                let tint = sheen_colour(
                    self.base_color,
                    self.has.sheen_tint.then_some(self.sheen_tint),
                );
                value += tint * (self.sheen * schlick_weight(cos_d.abs()) * weight);
            }
        }
        if self.has.diff_trans && !reflect && st < 1.0 && dt > 0.0 {
            value += self.base_color * ((1.0 - st) * dt * FRAC_1_PI * cos_i.abs());
        }
        value / cos_i.abs()
    }

    /// The density of [`Self::sample`].
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z == 0.0 || !wo.is_finite() || !wi.is_finite() {
            return 0.0;
        }
        let Some(c) = self.choice() else {
            return 0.0;
        };
        let (wo, wi) = to_front(wo, wi);
        let cos_i = wi.z;
        let (reflect, transmit) = (cos_i > 0.0, cos_i < 0.0);
        let mut pdf = 0.0;
        if self.has.spec_trans {
            let wh = half_vector(wo, wi);
            // dωh/dωi of the mirrored direction (its dot with wh is wo's).
            let jacobian = (1.0 / (4.0 * wo.dot(wh))).abs();
            if reflect && compatible(wh, wo, wi, wo.z, true) {
                pdf += c.spec_reflect * self.reflect_distribution().pdf(wo, wh) * jacobian;
            }
            if transmit && compatible(wh, wo, wi, wo.z, false) {
                pdf += c.spec_trans * self.transmit_distribution().pdf(wo, wh) * jacobian;
            }
        }
        if reflect {
            pdf += c.diff_reflect * cos_i * FRAC_1_PI;
        }
        if self.has.diff_trans && transmit {
            pdf += c.diff_trans * -cos_i * FRAC_1_PI;
        }
        if pdf.is_finite() { pdf.max(0.0) } else { 0.0 }
    }

    /// A direction from one lobe; the weight is `f · |cos θi| / pdf` of the whole BSDF.
    fn sample(&self, wo: Vec3, u: Uniforms) -> Option<BsdfSample> {
        if wo.z == 0.0 || !wo.is_finite() {
            return None;
        }
        let c = self.choice()?;
        let sign = wo.z.signum();
        let up = wo * sign;
        let (wi, lobe) = if self.has.spec_trans && u.lobe < c.spec_reflect {
            let (m, _) = self.reflect_distribution().sample(up, u.dir);
            let wi = reflect_about(up, m);
            if wi.z <= 0.0 || !compatible(m, up, wi, up.z, true) {
                return None;
            }
            (wi, Lobes::GLOSSY_REFLECTION)
        } else if self.has.spec_trans && u.lobe < c.spec_reflect + c.spec_trans {
            let (m, _) = self.transmit_distribution().sample(up, u.dir);
            let r = reflect_about(up, m);
            // Straight through the sheet: the facet's reflection, turned to the other side.
            let wi = Vec3::new(r.x, r.y, -r.z);
            if wi.z >= 0.0 || !compatible(m, up, wi, up.z, false) {
                return None;
            }
            (wi, Lobes::GLOSSY_TRANSMISSION)
        } else if u.lobe < c.spec_reflect + c.spec_trans + c.diff_reflect || !self.has.diff_trans {
            (
                cosine_hemisphere(u.dir.0, u.dir.1),
                Lobes::DIFFUSE_REFLECTION,
            )
        } else {
            (
                -cosine_hemisphere(u.dir.0, u.dir.1),
                Lobes::DIFFUSE_TRANSMISSION,
            )
        };
        if wi.z == 0.0 {
            return None;
        }
        let wi = wi * sign;
        let pdf = self.pdf(wo, wi);
        if pdf <= 0.0 {
            return None;
        }
        let weight = self.eval(wo, wi) * (wi.z.abs() / pdf);
        BsdfSample::if_finite(wi, weight, pdf, lobe)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::BsdfContext;
    use crate::bsdf::testing::{albedos, check_material_but_energy, check_material_in, wo_at};
    use crate::material::Material;

    /// The parts `switch` switches on, the others off.
    fn parts(switch: impl FnOnce(&mut ThinParts)) -> ThinParts {
        let mut parts = ThinParts::default();
        switch(&mut parts);
        parts
    }

    fn thin(p: PrincipledThin) -> Material {
        Material::PrincipledThin(Box::new(p))
    }

    /// Mitsuba's documentation example: every lobe but sheen and flatness.
    fn documentation_example() -> PrincipledThin {
        PrincipledThin {
            base_color: Rgb::new(0.7, 0.1, 0.1).into(),
            roughness: 0.15.into(),
            spec_tint: 0.1.into(),
            anisotropic: 0.5.into(),
            spec_trans: 0.8.into(),
            diff_trans: 0.3.into(),
            eta: 1.33.into(),
            has: parts(|p| {
                p.spec_tint = true;
                p.anisotropic = true;
                p.spec_trans = true;
                p.diff_trans = true;
            }),
            ..PrincipledThin::default()
        }
    }

    #[test]
    fn principled_thin_materials_pass_every_test() {
        let configs = [
            // Diffuse only (Burley's diffuse with retro-reflection).
            PrincipledThin::default(),
            documentation_example(),
            // Rough: every lobe at once, with unequal sampling rates.
            PrincipledThin {
                base_color: Rgb::new(0.8, 0.6, 0.4).into(),
                roughness: 0.6.into(),
                spec_trans: 0.5.into(),
                diff_trans: 1.0.into(),
                sheen: 0.5.into(),
                sheen_tint: 0.5.into(),
                flatness: 0.5.into(),
                spec_tint: 0.3.into(),
                eta: 1.6.into(),
                rates: ThinSamplingRates {
                    spec_reflect: 0.5,
                    spec_trans: 2.0,
                    diff_reflect: 1.0,
                    diff_trans: 0.7,
                },
                has: ThinParts {
                    spec_trans: true,
                    diff_trans: true,
                    sheen: true,
                    sheen_tint: true,
                    flatness: true,
                    spec_tint: true,
                    anisotropic: false,
                },
                ..PrincipledThin::default()
            },
            // Smooth: a nearly clear pane (α = 0.01, the transmission's 0.0039).
            PrincipledThin {
                base_color: Rgb::new(0.9, 0.95, 1.0).into(),
                roughness: 0.1.into(),
                spec_trans: 0.9.into(),
                eta: 1.5.into(),
                has: parts(|p| p.spec_trans = true),
                ..PrincipledThin::default()
            },
            // Diffuse transmission only, and a diffuse reflection beside it.
            PrincipledThin {
                base_color: Rgb::new(0.3, 0.7, 0.5).into(),
                roughness: 0.3.into(),
                diff_trans: 1.5.into(),
                has: parts(|p| p.diff_trans = true),
                ..PrincipledThin::default()
            },
        ];
        for p in configs {
            // The sheet is the same from both sides: every test from the back as well. With
            // specular transmission, Mitsuba's facet side test breaks reciprocity (see
            // `the_transmissions_side_test_is_not_reciprocal`): every test but that one.
            let reciprocal = !p.has.spec_trans;
            check_material_in(&thin(p), true, BsdfContext::RADIANCE, reciprocal);
        }
    }

    #[test]
    fn a_thin_sheet_conserves_energy_in_its_lossless_limits() {
        // Clear, nearly smooth glass: what the facets do not reflect they pass straight on,
        // both from the front and the back.
        let pane = thin(PrincipledThin {
            base_color: Rgb::ONE.into(),
            roughness: 0.01.into(),
            spec_trans: 1.0.into(),
            eta: 1.5.into(),
            has: parts(|p| p.spec_trans = true),
            ..PrincipledThin::default()
        });
        // A white Lambertian transmitter (`diff_trans` = 2: all of the diffuse part is
        // transmitted): every sample carries exactly what arrived.
        let translucent = thin(PrincipledThin {
            base_color: Rgb::ONE.into(),
            diff_trans: 2.0.into(),
            has: parts(|p| p.diff_trans = true),
            ..PrincipledThin::default()
        });
        for ctx in [BsdfContext::IMPORTANCE, BsdfContext::RADIANCE] {
            for (theta, a, e) in albedos(&pane, &[0.0, 40.0, 70.0, 130.0, 180.0], ctx) {
                assert!(
                    (a.x - 1.0).abs() < 3e-3 + 3.0 * e.x,
                    "pane {theta}°: {a} ± {e}"
                );
            }
            for (theta, a, _) in albedos(&translucent, &[0.0, 60.0, 89.0, 120.0], ctx) {
                assert!((a - Rgb::ONE).abs().max_element() < 1e-5, "{theta}°: {a}");
            }
        }
    }

    #[test]
    fn light_passes_the_sheet_unbent() {
        // A smooth pane transmits straight through: sampled transmissions leave along −wo,
        // within the spread of the transmission's α = 0.001 (GGX's long tail aside: nine in
        // ten within 0.5°, where a refraction into η = 1.5 would bend them by 12° at 35°).
        let pane = Params {
            base_color: Rgb::ONE,
            roughness: 0.0,
            anisotropic: 0.0,
            spec_trans: 1.0,
            eta: 1.5,
            spec_tint: 0.0,
            sheen: 0.0,
            sheen_tint: 0.0,
            flatness: 0.0,
            diff_trans: 0.0,
            rates: ThinSamplingRates::default(),
            has: parts(|p| p.spec_trans = true),
        };
        for theta in [0.0f32, 35.0, 70.0, 150.0] {
            let wo = wo_at(theta);
            let (mut transmitted, mut close) = (0, 0);
            for k in 0..256 {
                let dir = (
                    (k as f32 + 0.5) / 256.0,
                    ((k * 37) % 256) as f32 / 256.0 + 0.002,
                );
                let Some(s) = pane.sample(wo, Uniforms { lobe: 0.75, dir }) else {
                    continue;
                };
                assert_eq!(s.lobe, Lobes::GLOSSY_TRANSMISSION);
                assert_eq!(s.eta, 1.0);
                assert!(s.wi.z * wo.z < 0.0, "{theta}°: {} is not through", s.wi);
                let angle = s.wi.dot(-wo).clamp(-1.0, 1.0).acos().to_degrees();
                transmitted += 1;
                if angle < 0.5 {
                    close += 1;
                }
            }
            assert!(transmitted > 240, "{theta}°: {transmitted}");
            assert!(
                close * 10 >= transmitted * 9,
                "{theta}°: {close} of {transmitted}"
            );
        }
    }

    #[test]
    fn without_spec_trans_the_sheet_has_no_specular_lobe() {
        // Mitsuba's thin principled reflects specularly only in its `spec_trans` share: a
        // default sheet is Burley's diffuse alone, its value at the mirror direction that of
        // the diffuse lobe there.
        let p = PrincipledThin::default().at(TexPoint::ZERO);
        let wo = wo_at(30.0);
        let mirror = Vec3::new(-wo.x, -wo.y, wo.z);
        let f = p.eval(wo, mirror);
        assert!(f.x < 0.5 * FRAC_1_PI * 1.5 && f.x > 0.0, "{f}");
        assert_eq!(
            thin(PrincipledThin::default()).lobes(),
            Lobes::DIFFUSE_REFLECTION
        );
        assert!(!thin(PrincipledThin::default()).is_specular());
    }

    #[test]
    fn the_thin_model_is_not_energy_conserving_and_says_so() {
        // Burley's retro-reflection lets a rough white sheet reflect more than it receives at
        // grazing incidence, and the sheen is added on top of the diffuse lobe (Mitsuba's
        // lobes as written): the furnace bound is for physical models, these exceed it, and
        // every other check still holds.
        let rough_white = thin(PrincipledThin {
            base_color: Rgb::ONE.into(),
            roughness: 1.0.into(),
            sheen: 1.0.into(),
            has: parts(|p| p.sheen = true),
            ..PrincipledThin::default()
        });
        let (_, a, e) = albedos(&rough_white, &[85.0], BsdfContext::IMPORTANCE)[0];
        assert!(a.x > 1.0 + 3.0 * e.x, "{a}");
        check_material_but_energy(&rough_white, true);
    }

    #[test]
    fn the_transmissions_side_test_is_not_reciprocal() {
        // Mitsuba transmits through a facet only where `wi` lies behind it (wi·wh < 0), a test
        // the pair reversed need not pass: there the value is not reciprocal, as Mitsuba's is
        // not. Wherever the test passes both ways, it is: the straight-through construction
        // gives the reversed pair the same facet (mirrored in x and y), Fresnel term and
        // shadowing, and nothing is refracted, so f(wo, wi) = f(wi, wo) in either mode.
        let p = documentation_example().at(TexPoint::ZERO);
        let passes = |wo: Vec3, wi: Vec3| {
            let (o, i) = to_front(wo, wi);
            compatible(half_vector(o, i), o, i, o.z, false)
        };
        let a = Vec3::new(-0.365_507, 0.914_6, 0.172_949);
        let b = Vec3::new(0.539_712, -0.728_439, -0.422_004);
        assert!(passes(a, b) && !passes(b, a));
        assert!(p.eval(a, b).x > 1.05 * p.eval(b, a).x);
        let mut rng = crate::sampling::Rng::for_item(5, 17, 0);
        let (mut both, mut one) = (0, 0);
        for _ in 0..20_000 {
            let wo = crate::sampling::uniform_sphere(rng.next_f32(), rng.next_f32());
            let wi = crate::sampling::uniform_sphere(rng.next_f32(), rng.next_f32());
            if wo.z * wi.z >= 0.0 || wo.z.abs() < 1e-3 || wi.z.abs() < 1e-3 {
                continue;
            }
            if !(passes(wo, wi) && passes(wi, wo)) {
                one += usize::from(passes(wo, wi) || passes(wi, wo));
                continue;
            }
            both += 1;
            let (f, r) = (p.eval(wo, wi), p.eval(wi, wo));
            let scale = f.max_element().max(r.max_element());
            assert!(
                (f - r).abs().max_element() <= 1e-4 * scale + 1e-7,
                "f({wo}, {wi}) = {f}, reversed {r}"
            );
        }
        // The test asks `wi · wh < 0`, which with wh from `wo` and `wi` mirrored up is
        // `wo · wh < 2 |cos θi| wh_z`: it fails for grazing `wi` whatever `wo`, so it is far from
        // symmetric (of these uniformly spread transmitting pairs, 2744 pass both ways and
        // 3593 one way only).
        assert!(both > 2000 && one > 2000, "{both} both ways, {one} one way");
    }
}
