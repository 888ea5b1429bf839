//! A smooth conductor (Mitsuba's `conductor`): a mirror whose reflectance follows the
//! conductor Fresnel equations of a complex index `η + ik`, or is 1 for Mitsuba's
//! `material = "none"`, times a tint.

use super::dielectric::DeltaBranch;
use super::{BsdfSample, Lobes, reflect_local};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::optics::fresnel_conductor;
use crate::texture::{ColorValue, TexPoint};

/// Smooth conductor.
#[derive(Clone, Debug, PartialEq)]
pub struct Conductor {
    /// Factor on the reflected light per channel, in [0, 1] (Mitsuba's
    /// `specular_reflectance`; Mitsuba takes a texture, as for η and k).
    pub reflectance: ColorValue,
    /// The complex index of refraction `(η, k)` per channel relative to the outside, or `None`
    /// for a perfect mirror (Fresnel reflectance 1 at every angle).
    pub complex_ior: Option<(ColorValue, ColorValue)>,
    /// Whether the back side mirrors too.
    pub two_sided: bool,
}

impl Conductor {
    /// A perfect mirror reflecting `reflectance`, one-sided.
    pub fn mirror(reflectance: Rgb) -> Self {
        Self {
            reflectance: reflectance.into(),
            complex_ior: None,
            two_sided: false,
        }
    }

    /// The lobes it has.
    pub fn lobes(&self) -> Lobes {
        Lobes::DELTA_REFLECTION
    }

    /// The reflectance at `cos θ`.
    #[inline]
    pub fn reflectance_at(&self, cos: f32, at: TexPoint) -> Rgb {
        let tint = self.reflectance.eval(at);
        match &self.complex_ior {
            None => tint,
            Some((eta, k)) => tint * fresnel_conductor(cos, eta.eval(at), k.eval(at)),
        }
    }

    /// The mirror direction.
    #[inline]
    pub fn sample(&self, wo: Vec3, at: TexPoint) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        Some(BsdfSample {
            wi: reflect_local(wo),
            weight: self.reflectance_at(wo.z, at),
            pdf: 1.0,
            lobe: Lobes::DELTA_REFLECTION,
            eta: 1.0,
        })
    }

    /// The mirror direction with its weight.
    pub fn branches(&self, wo: Vec3, at: TexPoint) -> [Option<DeltaBranch>; 2] {
        let mirrored = self.sample(wo, at).map(|s| DeltaBranch {
            wi: s.wi,
            weight: s.weight,
            lobe: s.lobe,
        });
        [mirrored, None]
    }
}
