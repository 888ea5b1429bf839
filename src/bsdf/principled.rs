//! Mitsuba 3's `principled` BSDF: Burley's Disney BSDF (2012, 2015) as Mitsuba writes it, lobe
//! for lobe, so that scenes made for Mitsuba look the same here:
//!
//! - a **diffuse** lobe with Burley's retro-reflection (and, with `flatness`, the
//!   Hanrahan–Krueger fake subsurface), weight `(1 − metallic)(1 − spec_trans)`, plus a
//!   **sheen** lobe at grazing angles;
//! - a **main specular** GGX lobe (anisotropic through `anisotropic`), reflecting with a Fresnel
//!   term that blends the true dielectric one with Schlick's for the `metallic` and `spec_tint`
//!   parts, and, with `spec_trans`, **transmitting** through the same microfacets (Walter et al.
//!   2007, the radiance/importance asymmetry as in `roughdielectric`), tinted by
//!   `√base_color`; from inside only the dielectric reflection and transmission remain;
//! - a **clearcoat** lobe (GTR1 distribution, Schlick Fresnel of index 1.5, fixed roughness
//!   0.25 for its shadowing) of weight `clearcoat / 4`.
//!
//! The lobes are Mitsuba's expressions exactly, including its choices (the clearcoat and sheen
//! terms carry no `1 / (4 cos θo cos θi)` or `1/π`), so the model is not energy conserving in
//! every corner of its parameters (see the tests); only the index `eta` (or `specular`, from
//! which Mitsuba derives it) is physical.
//!
//! | Mitsuba parameter | default | | Mitsuba parameter | default |
//! | --- | --- | --- | --- | --- |
//! | `base_color` | 0.5 | | `sheen`, `sheen_tint` | 0, 0 |
//! | `roughness` | 0.5 | | `clearcoat`, `clearcoat_gloss` | 0, 0 |
//! | `anisotropic` | 0 | | `spec_trans` | 0 |
//! | `metallic` | 0 | | `flatness` | 0 |
//! | `specular` or `eta` | 0.5 (η ≈ 1.5) | | `spec_tint` | 0 |
//! | `main_specular_sampling_rate` | 1 | | `clearcoat_sampling_rate` | 1 |
//! | `diffuse_reflectance_sampling_rate` | 1 | | | |

use super::fresnel::{fresnel, reflect_about, refract_about};
use super::microfacet::{Microfacet, MicrofacetKind};
use super::{BsdfSample, ClassicParts, Lobes, TransportMode, Uniforms};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::plugin::{Properties, Read};
use crate::sampling::cosine_hemisphere;
use crate::spectrum::SpectrumUse;
use crate::texture::{ColorValue, ScalarValue, TexPoint, luminance};

/// The parameters of Mitsuba's `principled`, read by [`Principled::from_properties`]: every
/// one a number in [0, 1] or a texture but `eta` (or `specular`, never both) and the
/// sampling rates; a part is switched on when its parameter is given and not the number 0
/// (a texture always switches it on).
///
#[doc = include_str!("principled.md")]
pub const PARAMETERS: &str = include_str!("principled.md");
use std::f32::consts::{FRAC_1_PI, PI};

/// The principled BSDF's parameters: every one Mitsuba takes a texture for is a
/// constant-or-texture value, looked up at the hit's texture coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Principled {
    /// The colour of the diffuse, metallic and transmitted parts.
    pub base_color: ColorValue,
    /// Roughness of the main specular lobes, in [0, 1] (α = roughness²).
    pub roughness: ScalarValue,
    /// Anisotropy of the main specular lobes, in [0, 1].
    pub anisotropic: ScalarValue,
    /// Metallic share, in [0, 1].
    pub metallic: ScalarValue,
    /// Share of the non-metallic part that is transmission, in [0, 1].
    pub spec_trans: ScalarValue,
    /// Relative index of refraction, inside over outside (from `eta`, or from `specular` by
    /// `η = 2 / (1 − √(0.08 specular)) − 1`).
    pub eta: f32,
    /// Share of the dielectric reflection tinted by the base colour.
    pub spec_tint: ScalarValue,
    /// Weight of the sheen lobe.
    pub sheen: ScalarValue,
    /// Share of the sheen tinted by the base colour.
    pub sheen_tint: ScalarValue,
    /// Blend of the diffuse lobe towards the fake subsurface one.
    pub flatness: ScalarValue,
    /// Weight of the clearcoat lobe.
    pub clearcoat: ScalarValue,
    /// Glossiness of the clearcoat (its GTR1 roughness runs from 0.1 down to 0.001).
    pub clearcoat_gloss: ScalarValue,
    /// Relative sampling rate of the diffuse lobe.
    pub diffuse_sampling_rate: f32,
    /// Relative sampling rate of the main specular lobes.
    pub specular_sampling_rate: f32,
    /// Relative sampling rate of the clearcoat lobe.
    pub clearcoat_sampling_rate: f32,
    /// Which of the optional parts are on. Mitsuba switches a part on when its parameter is
    /// given and not the number 0 (a texture always switches it on); an off part is skipped
    /// whatever its value.
    pub has: PrincipledParts,
}

/// The principled BSDF's parameters at one point (its textures looked up).
#[derive(Clone, Debug, PartialEq)]
struct Params {
    /// The colour of the diffuse, metallic and transmitted parts.
    base_color: Rgb,
    /// Roughness of the main specular lobes, in [0, 1] (α = roughness²).
    roughness: f32,
    /// Anisotropy of the main specular lobes, in [0, 1].
    anisotropic: f32,
    /// Metallic share, in [0, 1].
    metallic: f32,
    /// Share of the non-metallic part that is transmission, in [0, 1].
    spec_trans: f32,
    /// Relative index of refraction, inside over outside (from `eta`, or from `specular` by
    /// `η = 2 / (1 − √(0.08 specular)) − 1`).
    eta: f32,
    /// Share of the dielectric reflection tinted by the base colour.
    spec_tint: f32,
    /// Weight of the sheen lobe.
    sheen: f32,
    /// Share of the sheen tinted by the base colour.
    sheen_tint: f32,
    /// Blend of the diffuse lobe towards the fake subsurface one.
    flatness: f32,
    /// Weight of the clearcoat lobe.
    clearcoat: f32,
    /// Glossiness of the clearcoat (its GTR1 roughness runs from 0.1 down to 0.001).
    clearcoat_gloss: f32,
    /// Relative sampling rate of the diffuse lobe.
    diffuse_sampling_rate: f32,
    /// Relative sampling rate of the main specular lobes.
    specular_sampling_rate: f32,
    /// Relative sampling rate of the clearcoat lobe.
    clearcoat_sampling_rate: f32,
    /// Which of the optional parts are on. Mitsuba switches a part on when its parameter is
    /// given and not the number 0 (a texture always switches it on); an off part is skipped
    /// whatever its value.
    has: PrincipledParts,
}

/// The optional parts of [`Principled`] that are switched on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PrincipledParts {
    /// `anisotropic`.
    pub anisotropic: bool,
    /// `spec_trans`.
    pub spec_trans: bool,
    /// `sheen`.
    pub sheen: bool,
    /// `sheen_tint`.
    pub sheen_tint: bool,
    /// `flatness`.
    pub flatness: bool,
    /// `spec_tint`.
    pub spec_tint: bool,
    /// `metallic`.
    pub metallic: bool,
    /// `clearcoat`.
    pub clearcoat: bool,
}

impl Default for Principled {
    fn default() -> Self {
        Self {
            base_color: Rgb::splat(0.5).into(),
            roughness: 0.5.into(),
            anisotropic: 0.0.into(),
            metallic: 0.0.into(),
            spec_trans: 0.0.into(),
            eta: eta_from_specular(0.5),
            spec_tint: 0.0.into(),
            sheen: 0.0.into(),
            sheen_tint: 0.0.into(),
            flatness: 0.0.into(),
            clearcoat: 0.0.into(),
            clearcoat_gloss: 0.0.into(),
            diffuse_sampling_rate: 1.0,
            specular_sampling_rate: 1.0,
            clearcoat_sampling_rate: 1.0,
            has: PrincipledParts::default(),
        }
    }
}

impl Principled {
    /// Mitsuba's `principled` from its description ([`PARAMETERS`]).
    pub fn from_properties(p: &Properties) -> Read<Self> {
        let unit = |v: f32| (0.0..=1.0).contains(&v);
        let fraction = |name: &str, default: f32| p.scalar_in(name, default, unit, "in [0, 1]");
        let (roughness, _) = fraction("roughness", 0.5)?;
        let (anisotropic, has_anisotropic) = fraction("anisotropic", 0.0)?;
        let (metallic, has_metallic) = fraction("metallic", 0.0)?;
        let (spec_trans, has_spec_trans) = fraction("spec_trans", 0.0)?;
        let (spec_tint, has_spec_tint) = fraction("spec_tint", 0.0)?;
        let (sheen, has_sheen) = fraction("sheen", 0.0)?;
        let (sheen_tint, has_sheen_tint) = fraction("sheen_tint", 0.0)?;
        let (flatness, has_flatness) = fraction("flatness", 0.0)?;
        let (clearcoat, has_clearcoat) = fraction("clearcoat", 0.0)?;
        let (clearcoat_gloss, _) = fraction("clearcoat_gloss", 0.0)?;
        let rate = |name: &str| Ok(p.number_in(name, 1.0, |v| v >= 0.0, "at least 0")?.0);
        let eta = match (p.number("eta")?, p.number("specular")?) {
            (Some(_), Some((_, at))) => {
                return Err(at.problem(
                    "give either `eta` or `specular` (which Mitsuba turns into eta), not both",
                ));
            }
            (Some((eta, at)), None) => {
                let eta = crate::plugin::check(eta, &at, |e| e > 0.0, "greater than 0")?;
                // Mitsuba: η = 1 is implausible for transmission.
                if has_spec_trans && eta == 1.0 {
                    1.001
                } else {
                    eta
                }
            }
            (None, specular) => {
                let specular = match specular {
                    None => 0.5,
                    Some((s, at)) => crate::plugin::check(s, &at, unit, "in [0, 1]")?,
                };
                eta_from_specular(if has_spec_trans && specular == 0.0 {
                    1e-3
                } else {
                    specular
                })
            }
        };
        Ok(Self {
            base_color: p.color("base_color", 0.5, SpectrumUse::Reflectance)?,
            roughness,
            anisotropic,
            metallic,
            spec_trans,
            eta,
            spec_tint,
            sheen,
            sheen_tint,
            flatness,
            clearcoat,
            clearcoat_gloss,
            diffuse_sampling_rate: rate("diffuse_reflectance_sampling_rate")?,
            specular_sampling_rate: rate("main_specular_sampling_rate")?,
            clearcoat_sampling_rate: rate("clearcoat_sampling_rate")?,
            has: PrincipledParts {
                anisotropic: has_anisotropic,
                spec_trans: has_spec_trans,
                sheen: has_sheen,
                sheen_tint: has_sheen_tint,
                flatness: has_flatness,
                spec_tint: has_spec_tint,
                metallic: has_metallic,
                clearcoat: has_clearcoat,
            },
        })
    }

    /// How the classic model sees it where the light leaves at `cos_o` (signed: negative from
    /// the inside), `front` when it arrives at the front: its smooth limit, the dielectric part's
    /// diffuse colour (seen from the front only), a mirror of the metal and of the Fresnel
    /// reflection, and the Fresnel-weighted specular transmission. The weights use the
    /// classic model's luminance ([`crate::color::luminance`]), not Mitsuba's.
    pub(crate) fn classic_parts(&self, cos_o: f32, front: bool) -> ClassicParts {
        let f = fresnel(cos_o, self.eta).reflectance;
        let metallic = if self.has.metallic {
            self.metallic.mean()
        } else {
            0.0
        };
        let spec_trans = if self.has.spec_trans {
            self.spec_trans.mean()
        } else {
            0.0
        };
        let dielectric = 1.0 - metallic;
        let base_color = self.base_color.mean();
        ClassicParts {
            color: if front {
                base_color * (dielectric * (1.0 - spec_trans))
            } else {
                Rgb::ZERO
            },
            mirror: (metallic * crate::color::luminance(base_color) + dielectric * f)
                .clamp(0.0, 1.0),
            transmit: dielectric * spec_trans * (1.0 - f),
            eta: self.eta,
        }
    }

    /// The lobes it has.
    pub fn lobes(&self) -> Lobes {
        let mut l = Lobes::DIFFUSE_REFLECTION | Lobes::GLOSSY_REFLECTION;
        if self.has.spec_trans {
            l |= Lobes::GLOSSY_TRANSMISSION;
        }
        l
    }

    /// Whether a parameter varies over the surface.
    pub fn is_textured(&self) -> bool {
        self.base_color.is_textured()
            || [
                &self.roughness,
                &self.anisotropic,
                &self.metallic,
                &self.spec_trans,
                &self.spec_tint,
                &self.sheen,
                &self.sheen_tint,
                &self.flatness,
                &self.clearcoat,
                &self.clearcoat_gloss,
            ]
            .iter()
            .any(|v| v.is_textured())
    }

    /// The parameters at `uv`.
    #[inline]
    fn at(&self, at: TexPoint) -> Params {
        Params {
            base_color: self.base_color.eval(at),
            roughness: self.roughness.eval(at),
            anisotropic: self.anisotropic.eval(at),
            metallic: self.metallic.eval(at),
            spec_trans: self.spec_trans.eval(at),
            eta: self.eta,
            spec_tint: self.spec_tint.eval(at),
            sheen: self.sheen.eval(at),
            sheen_tint: self.sheen_tint.eval(at),
            flatness: self.flatness.eval(at),
            clearcoat: self.clearcoat.eval(at),
            clearcoat_gloss: self.clearcoat_gloss.eval(at),
            diffuse_sampling_rate: self.diffuse_sampling_rate,
            specular_sampling_rate: self.specular_sampling_rate,
            clearcoat_sampling_rate: self.clearcoat_sampling_rate,
            has: self.has,
        }
    }

    /// `f(wo, wi)` of every lobe (Mitsuba's principled has no per-lobe masking).
    pub fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode, at: TexPoint) -> Rgb {
        self.at(at).eval(wo, wi, mode)
    }

    /// The density of [`Self::sample`].
    pub fn pdf(&self, wo: Vec3, wi: Vec3, at: TexPoint) -> f32 {
        self.at(at).pdf(wo, wi)
    }

    /// A direction from one lobe, chosen by the sampling rates and the Fresnel reflectance at
    /// a sampled main-lobe facet; the weight is `f · |cos θi| / pdf` of the whole BSDF.
    pub fn sample(
        &self,
        wo: Vec3,
        u: Uniforms,
        mode: TransportMode,
        at: TexPoint,
    ) -> Option<BsdfSample> {
        self.at(at).sample(wo, u, mode)
    }
}

/// Mitsuba's `specular` → `eta` (`specular = 0.5` is η ≈ 1.5, an R0 of 4 %).
pub fn eta_from_specular(specular: f32) -> f32 {
    2.0 / (1.0 - (0.08 * specular).sqrt()) - 1.0
}

/// The base colour normalised to luminance 1 (Mitsuba's tint colour for `spec_tint` and
/// `sheen_tint`, with its Rec. 709 luminance), white for a black base.
#[inline]
pub(super) fn tint_colour(base_color: Rgb) -> Rgb {
    let lum = luminance(base_color);
    if lum > 0.0 {
        base_color / lum
    } else {
        Rgb::ONE
    }
}

/// The sheen's colour: white blended by `sheen_tint` towards [`tint_colour`].
#[inline]
pub(super) fn sheen_colour(base_color: Rgb, sheen_tint: Option<f32>) -> Rgb {
    match sheen_tint {
        Some(t) => Rgb::ONE + (tint_colour(base_color) - Rgb::ONE) * t,
        None => Rgb::ONE,
    }
}

/// `(1 − cos)⁵`, clamped.
#[inline]
pub(super) fn schlick_weight(cos: f32) -> f32 {
    let m = (1.0 - cos).clamp(0.0, 1.0);
    m * m * m * m * m
}

/// The diffuse lobe of Burley's principled model (2012), without its `base_color / π`: the
/// Fresnel-shaped diffuse and the retro-reflection, for Schlick weights `fo` and `fi` of the
/// two directions and `cos_d` the cosine between the half vector and the light, blended by
/// `flatness` (where given) towards Hanrahan–Krueger's fake subsurface (`cos_sum`: the sum of
/// the two directions' absolute cosines). Both principled models share it.
#[inline]
pub(super) fn diffuse_lobe(
    fo: f32,
    fi: f32,
    cos_d: f32,
    roughness: f32,
    cos_sum: f32,
    flatness: Option<f32>,
) -> f32 {
    let f_diff = (1.0 - 0.5 * fi) * (1.0 - 0.5 * fo);
    let rr = 2.0 * roughness * cos_d * cos_d;
    let f_retro = rr * (fo + fi + fo * fi * (rr - 1.0));
    let base = f_diff + f_retro;
    match flatness {
        None => base,
        Some(flatness) => {
            let fss90 = rr / 2.0;
            let fss = (1.0 + (fss90 - 1.0) * fo) * (1.0 + (fss90 - 1.0) * fi);
            let f_ss = 1.25 * (fss * (1.0 / cos_sum - 0.5) + 0.5);
            base + (f_ss - base) * flatness
        }
    }
}

/// Schlick's Fresnel from `r0` at `cos_theta_i` (signed: its sign says the side), using the
/// refracted angle when leaving the denser medium.
#[inline]
pub(super) fn calc_schlick(r0: Rgb, cos_theta_i: f32, eta: f32) -> Rgb {
    let (eta_it, eta_ti) = if cos_theta_i >= 0.0 {
        (eta, 1.0 / eta)
    } else {
        (1.0 / eta, eta)
    };
    let w = if eta_it > 1.0 {
        schlick_weight(cos_theta_i.abs())
    } else {
        let cos_t_sqr = 1.0 - (1.0 - cos_theta_i * cos_theta_i) * eta_ti * eta_ti;
        schlick_weight(cos_t_sqr.max(0.0).sqrt())
    };
    r0 + (Rgb::ONE - r0) * w
}

/// `((η − 1) / (η + 1))²`.
#[inline]
pub(super) fn schlick_r0_eta(eta: f32) -> f32 {
    ((eta - 1.0) / (eta + 1.0)).powi(2)
}

/// Whether the facet `m` faces `wi` and `wo` as a reflection (or a refraction) through it needs.
#[inline]
pub(super) fn compatible(m: Vec3, wi: Vec3, wo: Vec3, cos_theta_i: f32, reflection: bool) -> bool {
    let m_i = if cos_theta_i < 0.0 { -m } else { m };
    if reflection {
        wi.dot(m_i) > 0.0 && wo.dot(m_i) > 0.0
    } else {
        wi.dot(m_i) > 0.0 && wo.dot(-m_i) > 0.0
    }
}

/// The GGX distribution of a principled specular lobe (Mitsuba's `calc_dist_params`):
/// α = roughness², stretched along the tangent by `anisotropic` when that part is on, at least
/// 0.001.
pub(super) fn ggx_distribution(
    roughness: f32,
    anisotropic: f32,
    has_anisotropic: bool,
) -> Microfacet {
    let r2 = roughness * roughness;
    let (ax, ay) = if has_anisotropic {
        let aspect = (1.0 - 0.9 * anisotropic).sqrt();
        ((r2 / aspect).max(0.001), (r2 * aspect).max(0.001))
    } else {
        (r2.max(0.001), r2.max(0.001))
    };
    Microfacet::new(MicrofacetKind::Ggx, ax, ay)
}

/// Smith's GGX G1 of roughness `alpha` (the clearcoat's).
#[inline]
fn smith_ggx1(v: Vec3, wh: Vec3, alpha: f32) -> f32 {
    if v.dot(wh) * v.z <= 0.0 {
        return 0.0;
    }
    if v.z == 1.0 {
        return 1.0;
    }
    let cos2 = v.z * v.z;
    let tan2 = (1.0 - cos2) / cos2;
    2.0 / (1.0 + (1.0 + alpha * alpha * tan2).sqrt())
}

/// The GTR1 distribution of the clearcoat (Burley 2012), isotropic.
#[derive(Clone, Copy, Debug)]
struct Gtr1 {
    alpha: f32,
}

impl Gtr1 {
    fn eval(&self, m: Vec3) -> f32 {
        let a2 = self.alpha * self.alpha;
        let result = (a2 - 1.0) / (PI * a2.ln() * (1.0 + (a2 - 1.0) * m.z * m.z));
        if result * m.z > 1e-20 { result } else { 0.0 }
    }

    fn pdf(&self, m: Vec3) -> f32 {
        if m.z < 0.0 { 0.0 } else { m.z * self.eval(m) }
    }

    fn sample(&self, u: (f32, f32)) -> Vec3 {
        let (sin_phi, cos_phi) = (2.0 * PI * u.0).sin_cos();
        let a2 = self.alpha * self.alpha;
        let cos2 = (1.0 - a2.powf(1.0 - u.1)) / (1.0 - a2);
        let sin_theta = (1.0 - cos2).max(0.0).sqrt();
        let cos_theta = cos2.max(0.0).sqrt();
        Vec3::new(cos_phi * sin_theta, sin_phi * sin_theta, cos_theta)
    }
}

/// `value` where its part is switched `on`, 0 where it is off (whatever the value says).
#[inline]
fn if_on(on: bool, value: f32) -> f32 {
    if on { value } else { 0.0 }
}

/// The lobe weights and selection probabilities at one incidence.
struct Lobe {
    bsdf: f32,
    p_reflect: f32,
    p_transmit: f32,
    p_clearcoat: f32,
    p_diffuse: f32,
}

impl Params {
    #[inline]
    fn metallic(&self) -> f32 {
        if_on(self.has.metallic, self.metallic)
    }

    #[inline]
    fn spec_trans(&self) -> f32 {
        if_on(self.has.spec_trans, self.spec_trans)
    }

    /// The main specular distribution (Mitsuba's `calc_dist_params`).
    fn distribution(&self) -> Microfacet {
        ggx_distribution(self.roughness, self.anisotropic, self.has.anisotropic)
    }

    fn clearcoat_distribution(&self) -> Gtr1 {
        Gtr1 {
            alpha: 0.1 + (0.001 - 0.1) * self.clearcoat_gloss,
        }
    }

    /// Lobe weights and (normalised) selection probabilities for `wo`, with `f` the dielectric
    /// Fresnel reflectance at the relevant facet.
    fn lobe(&self, front: bool, f: f32) -> Lobe {
        let metallic = self.metallic();
        let spec_trans = self.spec_trans();
        let brdf = (1.0 - metallic) * (1.0 - spec_trans);
        let bsdf = (1.0 - metallic) * spec_trans;
        let (mut pr, mut pt, mut pc, mut pd) = if front {
            (
                self.specular_sampling_rate * (1.0 - bsdf * (1.0 - f)),
                if self.has.spec_trans {
                    self.specular_sampling_rate * bsdf * (1.0 - f)
                } else {
                    0.0
                },
                if self.has.clearcoat {
                    0.25 * self.clearcoat * self.clearcoat_sampling_rate
                } else {
                    0.0
                },
                brdf * self.diffuse_sampling_rate,
            )
        } else {
            (f, if self.has.spec_trans { 1.0 - f } else { 0.0 }, 0.0, 0.0)
        };
        let total = pr + pt + pc + pd;
        if total > 0.0 {
            pr /= total;
            pt /= total;
            pc /= total;
            pd /= total;
        }
        Lobe {
            bsdf,
            p_reflect: pr,
            p_transmit: pt,
            p_clearcoat: pc,
            p_diffuse: pd,
        }
    }

    /// The principled Fresnel term of the main reflection at the facet seen at `cos_i`.
    fn principled_fresnel(&self, f_dielectric: f32, cos_i: f32, front: bool, bsdf: f32) -> Rgb {
        if !front {
            return Rgb::splat(bsdf * f_dielectric);
        }
        let metallic = self.metallic();
        let spec_tint = if self.has.spec_tint {
            self.spec_tint
        } else {
            0.0
        };
        let mut schlick = Rgb::ZERO;
        if self.has.metallic {
            schlick += calc_schlick(self.base_color, cos_i, self.eta) * metallic;
        }
        if self.has.spec_tint {
            let tint = tint_colour(self.base_color);
            let eta_it = if cos_i >= 0.0 {
                self.eta
            } else {
                1.0 / self.eta
            };
            let r0 = tint * schlick_r0_eta(eta_it);
            schlick += calc_schlick(r0, cos_i, self.eta) * ((1.0 - metallic) * spec_tint);
        }
        Rgb::splat((1.0 - metallic) * (1.0 - spec_tint) * f_dielectric) + schlick
    }

    /// `f(wo, wi)` of every lobe (Mitsuba's principled has no per-lobe masking).
    fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        let cos_o = wo.z;
        let cos_i = wi.z;
        if cos_o == 0.0 || cos_i == 0.0 || !wo.is_finite() {
            return Rgb::ZERO;
        }
        let metallic = self.metallic();
        let spec_trans = self.spec_trans();
        let brdf = (1.0 - metallic) * (1.0 - spec_trans);
        let bsdf = (1.0 - metallic) * spec_trans;
        let reflect = cos_o * cos_i > 0.0;
        let front = cos_o > 0.0;
        let eta_path = if front { self.eta } else { 1.0 / self.eta };
        let inv_eta_path = 1.0 / eta_path;
        let distribution = self.distribution();
        let wh = (wo + wi * if reflect { 1.0 } else { eta_path }).normalize();
        let wh = if wh.z < 0.0 { -wh } else { wh };
        let f_dielectric = fresnel(wo.dot(wh), self.eta).reflectance;
        let reflection_ok = compatible(wh, wo, wi, cos_o, true);
        let refraction_ok = compatible(wh, wo, wi, cos_o, false);
        let d = distribution.eval(wh);
        let g = distribution.g(wo, wi, wh);
        let mut value = Rgb::ZERO;

        if reflect && reflection_ok && f_dielectric > 0.0 {
            let fp = self.principled_fresnel(f_dielectric, wo.dot(wh), front, bsdf);
            value += fp * (d * g / (4.0 * cos_o.abs()));
        }
        if self.has.spec_trans && bsdf > 0.0 && !reflect && refraction_ok && f_dielectric < 1.0 {
            let scale = match mode {
                TransportMode::Radiance => inv_eta_path * inv_eta_path,
                TransportMode::Importance => 1.0,
            };
            let (dot_o, dot_i) = (wo.dot(wh), wi.dot(wh));
            let denom = dot_o + eta_path * dot_i;
            let t = (scale * (1.0 - f_dielectric) * d * g * eta_path * eta_path * dot_o * dot_i
                / (cos_o * denom * denom))
                .abs();
            value += sqrt_rgb(self.base_color) * (bsdf * t);
        }
        if self.has.clearcoat && self.clearcoat > 0.0 && reflect && reflection_ok && front {
            let fcc = calc_schlick(Rgb::splat(0.04), wo.dot(wh), self.eta).x;
            let dcc = self.clearcoat_distribution().eval(wh);
            let gcc = smith_ggx1(wo, wh, 0.25) * smith_ggx1(wi, wh, 0.25);
            value += Rgb::splat(self.clearcoat * 0.25 * fcc * dcc * gcc * cos_i.abs());
        }
        if brdf > 0.0 && reflect && front {
            let fo = schlick_weight(cos_i.abs());
            let fi = schlick_weight(cos_o.abs());
            let cos_d = wh.dot(wi);
            let lobe = diffuse_lobe(
                fo,
                fi,
                cos_d,
                self.roughness,
                cos_i.abs() + cos_o.abs(),
                self.has.flatness.then_some(self.flatness),
            );
            value += self.base_color * (brdf * cos_i.abs() * FRAC_1_PI * lobe);
            if self.has.sheen && self.sheen > 0.0 && 1.0 - metallic > 0.0 {
                let fd = schlick_weight(cos_d.abs());
                let tint = sheen_colour(
                    self.base_color,
                    self.has.sheen_tint.then_some(self.sheen_tint),
                );
                value += tint * (self.sheen * (1.0 - metallic) * fd * cos_i.abs());
            }
        }
        // Mitsuba's value carries |cos θi|; the BSDF is without it.
        value / cos_i.abs()
    }

    /// The density of [`Self::sample`].
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let cos_o = wo.z;
        let cos_i = wi.z;
        if cos_o == 0.0 || !wo.is_finite() {
            return 0.0;
        }
        let front = cos_o > 0.0;
        if !front && self.lobe(false, 0.0).bsdf <= 0.0 {
            // An opaque principled is black from inside and its sampler gives nothing there.
            // (Mitsuba's pdf still answers for the main reflection there, a density its
            // sampler never draws and its eval weights by zero.)
            return 0.0;
        }
        let eta_path = if front { self.eta } else { 1.0 / self.eta };
        let reflect = cos_o * cos_i > 0.0;
        let refract = cos_o * cos_i < 0.0;
        let wh = (wo + wi * if reflect { 1.0 } else { eta_path }).normalize();
        let wh = if wh.z < 0.0 { -wh } else { wh };
        let distribution = self.distribution();
        let f = fresnel(wo.dot(wh), self.eta).reflectance;
        let lobe = self.lobe(front, f);
        let (dot_o, dot_i) = (wo.dot(wh), wi.dot(wh));
        let jacobian = if self.has.spec_trans && !reflect {
            let denom = dot_o + eta_path * dot_i;
            (eta_path * eta_path * dot_i / (denom * denom)).abs()
        } else {
            (1.0 / (4.0 * dot_i)).abs()
        };
        let wo_up = if cos_o < 0.0 { -wo } else { wo };
        let mut pdf = 0.0;
        let reflect_ok = compatible(wh, wo, wi, cos_o, true) && reflect;
        if reflect_ok {
            pdf += lobe.p_reflect * distribution.pdf(wo_up, wh) * jacobian;
        }
        if reflect {
            pdf += lobe.p_diffuse * cos_i * FRAC_1_PI;
        }
        if self.has.spec_trans && compatible(wh, wo, wi, cos_o, false) && refract {
            pdf += lobe.p_transmit * distribution.pdf(wo_up, wh) * jacobian;
        }
        if self.has.clearcoat && reflect_ok {
            pdf += lobe.p_clearcoat * self.clearcoat_distribution().pdf(wh) * jacobian;
        }
        if pdf.is_finite() { pdf.max(0.0) } else { 0.0 }
    }

    /// A direction from one lobe, chosen by the sampling rates and the Fresnel reflectance at
    /// a sampled main-lobe facet; the weight is `f · |cos θi| / pdf` of the whole BSDF.
    fn sample(&self, wo: Vec3, u: Uniforms, mode: TransportMode) -> Option<BsdfSample> {
        let cos_o = wo.z;
        if cos_o == 0.0 || !wo.is_finite() {
            return None;
        }
        let front = cos_o > 0.0;
        let lobe0 = self.lobe(front, 0.0);
        if !front && lobe0.bsdf <= 0.0 {
            return None;
        }
        let distribution = self.distribution();
        let wo_up = if cos_o < 0.0 { -wo } else { wo };
        let (m, _) = distribution.sample(wo_up, u.dir);
        let fr = fresnel(wo.dot(m), self.eta);
        let lobe = self.lobe(front, fr.reflectance);
        let (wi, kind) = if u.lobe < lobe.p_diffuse {
            (
                cosine_hemisphere(u.dir.0, u.dir.1),
                Lobes::DIFFUSE_REFLECTION,
            )
        } else if self.has.clearcoat && u.lobe < lobe.p_diffuse + lobe.p_clearcoat {
            let m_cc = self.clearcoat_distribution().sample(u.dir);
            let wi = reflect_about(wo, m_cc);
            if !compatible(m_cc, wo, wi, cos_o, true) {
                return None;
            }
            (wi, Lobes::GLOSSY_REFLECTION)
        } else if self.has.spec_trans
            && u.lobe < lobe.p_diffuse + lobe.p_clearcoat + lobe.p_transmit
        {
            let wi = refract_about(wo, m, fr.cos_theta_t, fr.eta_ti);
            if !compatible(m, wo, wi, cos_o, false) || cos_o * wi.z >= 0.0 {
                return None;
            }
            (wi, Lobes::GLOSSY_TRANSMISSION)
        } else {
            let wi = reflect_about(wo, m);
            if !compatible(m, wo, wi, cos_o, true) {
                return None;
            }
            (wi, Lobes::GLOSSY_REFLECTION)
        };
        if cos_o * wi.z == 0.0 || kind == Lobes::DIFFUSE_REFLECTION && cos_o * wi.z < 0.0 {
            return None;
        }
        if kind != Lobes::GLOSSY_TRANSMISSION && cos_o * wi.z < 0.0 {
            return None;
        }
        let pdf = self.pdf(wo, wi);
        if pdf <= 0.0 {
            return None;
        }
        let weight = self.eval(wo, wi, mode) * (wi.z.abs() / pdf);
        weight.is_finite().then_some(BsdfSample {
            wi,
            weight,
            pdf,
            lobe: kind,
            eta: if kind == Lobes::GLOSSY_TRANSMISSION {
                fr.eta_it
            } else {
                1.0
            },
        })
    }
}

/// Per-channel square root (of a colour in [0, 1]).
#[inline]
fn sqrt_rgb(c: Rgb) -> Rgb {
    Rgb::new(
        c.x.max(0.0).sqrt(),
        c.y.max(0.0).sqrt(),
        c.z.max(0.0).sqrt(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::BsdfContext;
    use crate::bsdf::testing::{albedos, check_material, check_material_but_energy};
    use crate::material::Material;

    /// The parts `switch` switches on, the others off.
    fn parts(switch: impl FnOnce(&mut PrincipledParts)) -> PrincipledParts {
        let mut parts = PrincipledParts::default();
        switch(&mut parts);
        parts
    }

    fn all_parts() -> PrincipledParts {
        PrincipledParts {
            anisotropic: true,
            spec_trans: true,
            sheen: true,
            sheen_tint: true,
            flatness: true,
            spec_tint: true,
            metallic: true,
            clearcoat: true,
        }
    }

    #[test]
    fn principled_materials_pass_every_test() {
        let configs = [
            Principled::default(),
            // Mitsuba's documentation example: every lobe at once.
            Principled {
                base_color: Rgb::ONE.into(),
                metallic: 0.7.into(),
                eta: eta_from_specular(0.6),
                roughness: 0.2.into(),
                spec_tint: 0.4.into(),
                anisotropic: 0.5.into(),
                sheen: 0.3.into(),
                sheen_tint: 0.2.into(),
                clearcoat: 0.6.into(),
                clearcoat_gloss: 0.3.into(),
                spec_trans: 0.4.into(),
                has: all_parts(),
                ..Principled::default()
            },
            // Rough glass.
            Principled {
                base_color: Rgb::new(0.9, 0.95, 1.0).into(),
                spec_trans: 1.0.into(),
                roughness: 0.3.into(),
                eta: 1.45,
                has: parts(|p| p.spec_trans = true),
                ..Principled::default()
            },
        ];
        for (i, p) in configs.into_iter().enumerate() {
            let m = Material::Principled(Box::new(p));
            if i == 1 {
                // Clearcoat and sheen on top of a white metallic blend: 2 % more light than
                // arrives (see the test below).
                check_material_but_energy(&m, true);
            } else {
                check_material(&m, true);
            }
        }
    }

    #[test]
    fn principled_metal_and_glass_conserve_energy_as_roughness_vanishes() {
        // White metal: Schlick's Fresnel of a white base colour is 1, so the main lobe is a
        // perfect rough mirror (α = roughness², at least 0.001).
        let metal = Material::Principled(Box::new(Principled {
            base_color: Rgb::ONE.into(),
            metallic: 1.0.into(),
            roughness: 0.01.into(),
            has: parts(|p| p.metallic = true),
            ..Principled::default()
        }));
        // Clear glass: the dielectric lobes of a rough dielectric, tinted by √1.
        let glass = Material::Principled(Box::new(Principled {
            base_color: Rgb::ONE.into(),
            spec_trans: 1.0.into(),
            roughness: 0.01.into(),
            eta: 1.5,
            has: parts(|p| p.spec_trans = true),
            ..Principled::default()
        }));
        for m in [metal, glass] {
            for (theta, a, e) in albedos(&m, &[0.0, 40.0, 70.0, 130.0], BsdfContext::IMPORTANCE) {
                if theta > 90.0 && matches!(&m, Material::Principled(p) if !p.has.spec_trans) {
                    continue;
                }
                assert!((a.x - 1.0).abs() < 3e-3 + 3.0 * e.x, "{theta}°: {a} ± {e}");
            }
        }
    }

    #[test]
    fn the_principled_model_is_not_energy_conserving_and_says_so() {
        // Burley's retro-reflection lets a rough white surface reflect more than it receives
        // at grazing incidence, and the clearcoat and sheen lobes are added on top of the
        // others without taking their share (Mitsuba's lobes as written, no normalisation).
        // The harness's furnace bound is for physical models; these two exceed it.
        let rough_white = Material::Principled(Box::new(Principled {
            base_color: Rgb::ONE.into(),
            roughness: 1.0.into(),
            ..Principled::default()
        }));
        let (_, a, e) = albedos(&rough_white, &[85.0], BsdfContext::IMPORTANCE)[0];
        assert!(a.x > 1.0 + 3.0 * e.x, "{a}");
        let coated = Material::Principled(Box::new(Principled {
            base_color: Rgb::ONE.into(),
            metallic: 1.0.into(),
            roughness: 0.05.into(),
            clearcoat: 1.0.into(),
            clearcoat_gloss: 1.0.into(),
            has: parts(|p| {
                p.metallic = true;
                p.clearcoat = true;
            }),
            ..Principled::default()
        }));
        let (_, a, e) = albedos(&coated, &[0.0], BsdfContext::IMPORTANCE)[0];
        assert!(a.x > 1.0 + 3.0 * e.x, "{a}");
    }
}
