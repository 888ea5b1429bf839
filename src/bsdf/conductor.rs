//! A smooth conductor (Mitsuba's `conductor`): a mirror whose reflectance follows the
//! conductor Fresnel equations of a complex index `η + ik`, or is 1 for Mitsuba's
//! `material = "none"`, times a tint.

use super::dielectric::DeltaBranch;
use super::{BsdfSample, Lobes, reflect_local};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::io::scene::suggest::did_you_mean;
use crate::optics::fresnel_conductor;
use crate::plugin::{Format, Properties, Read, quoted};
use crate::spectrum::{NamedConductor, SpectrumUse};
use crate::texture::{ColorValue, TexPoint};

/// The parameters of Mitsuba's `conductor`, read by [`Conductor::from_properties`] (TOML
/// spells `specular_reflectance` `reflectance`).
///
#[doc = include_str!("conductor.md")]
pub const PARAMETERS: &str = include_str!("conductor.md");

/// A conductor's complex index of refraction from its description: `material` (a named
/// conductor, or `"none"`, the default, a perfect mirror: `None`) or `eta` and `k` (each a
/// constant or a texture), never both.
pub fn complex_ior(p: &Properties) -> Read<Option<(ColorValue, ColorValue)>> {
    let material = p.string("material")?;
    let (eta_given, k_given) = (p.has("eta"), p.has("k"));
    match material {
        Some((name, at)) if name != "none" => {
            if eta_given || k_given {
                let given = p.get(if eta_given { "eta" } else { "k" }).expect("given");
                return Err(given.at.problem(format!(
                    "give either `material` (here {name:?}, at {}) or `eta` and `k`, not both \
                     (as Mitsuba requires)",
                    at.field
                )));
            }
            let named = NamedConductor::find(name).ok_or_else(|| {
                at.problem(format!(
                    "unknown conductor {name:?}{}; Mitsuba names {}, or \"none\" (a perfect \
                     mirror)",
                    did_you_mean(name, NamedConductor::names(), "`"),
                    quoted(NamedConductor::names())
                ))
            })?;
            let (eta, k) = named.rgb();
            Ok(Some((eta.into(), k.into())))
        }
        // Mitsuba's defaults η = 0, k = 1: reflectance 1 at every angle.
        _ if !eta_given && !k_given => Ok(None),
        _ => Ok(Some((
            p.color("eta", 0.0, SpectrumUse::Unbounded)?,
            p.color("k", 1.0, SpectrumUse::Unbounded)?,
        ))),
    }
}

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
    /// Mitsuba's `conductor` from its description ([`PARAMETERS`]).
    pub fn from_properties(p: &Properties) -> Read<Self> {
        Ok(Self {
            complex_ior: complex_ior(p)?,
            reflectance: p.color("specular_reflectance", 1.0, SpectrumUse::Reflectance)?,
            two_sided: p.format == Format::Toml && p.boolean("two_sided", false)?,
        })
    }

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
