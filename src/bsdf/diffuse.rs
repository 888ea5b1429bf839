//! Lambertian reflection (Mitsuba's `diffuse`): `f = ρ / π` on the front side, nothing through
//! or from behind.

use super::{BsdfSample, Lobes, cos_theta};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::plugin::{Format, Properties, Read};
use crate::sampling::cosine_hemisphere;
use crate::spectrum::SpectrumUse;
use crate::texture::{ColorValue, TexPoint};

/// The parameters of Mitsuba's `diffuse`, read by [`Diffuse::from_properties`].
///
#[doc = include_str!("diffuse.md")]
pub const PARAMETERS: &str = include_str!("diffuse.md");
use std::f32::consts::FRAC_1_PI;

/// Lambertian reflector.
#[derive(Clone, Debug, PartialEq)]
pub struct Diffuse {
    /// Reflectance ρ in [0, 1] per channel (Mitsuba takes a texture).
    pub reflectance: ColorValue,
    /// Whether the back side reflects too (Mitsuba's `twosided`); one-sided surfaces are black
    /// from behind.
    pub two_sided: bool,
}

impl Diffuse {
    /// A one-sided reflector of `reflectance` (as Mitsuba's `diffuse` is).
    pub fn new(reflectance: impl Into<ColorValue>) -> Self {
        Self {
            reflectance: reflectance.into(),
            two_sided: false,
        }
    }

    /// Mitsuba's `diffuse` from its description ([`PARAMETERS`]).
    pub fn from_properties(p: &Properties) -> Read<Self> {
        Ok(Self {
            reflectance: p.color("reflectance", 0.5, SpectrumUse::Reflectance)?,
            two_sided: p.format == Format::Toml && p.boolean("two_sided", false)?,
        })
    }

    /// The lobes it has.
    pub fn lobes(&self) -> Lobes {
        Lobes::DIFFUSE_REFLECTION
    }

    /// `f(wo, wi)`.
    #[inline]
    pub fn eval(&self, wo: Vec3, wi: Vec3, at: TexPoint) -> Rgb {
        if cos_theta(wo) <= 0.0 || cos_theta(wi) <= 0.0 {
            return Rgb::ZERO;
        }
        self.reflectance.eval(at) * FRAC_1_PI
    }

    /// Density of [`Self::sample`] (cosine-weighted).
    #[inline]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if cos_theta(wo) <= 0.0 || cos_theta(wi) <= 0.0 {
            return 0.0;
        }
        cos_theta(wi) * FRAC_1_PI
    }

    /// A cosine-distributed direction: the weight is ρ exactly.
    #[inline]
    pub fn sample(&self, wo: Vec3, u: (f32, f32), at: TexPoint) -> Option<BsdfSample> {
        if cos_theta(wo) <= 0.0 {
            return None;
        }
        let wi = cosine_hemisphere(u.0, u.1);
        if cos_theta(wi) <= 0.0 {
            return None;
        }
        Some(BsdfSample {
            wi,
            weight: self.reflectance.eval(at),
            pdf: cos_theta(wi) * FRAC_1_PI,
            lobe: Lobes::DIFFUSE_REFLECTION,
            eta: 1.0,
        })
    }
}
