//! A smooth dielectric interface (Mitsuba's `dielectric`): glass, water. Exact Fresnel
//! reflectance, Snell refraction, total internal reflection; both lobes are deltas.

pub use super::DeltaBranch;
use super::{BsdfSample, Lobes, TransportMode, reflect_local, refract_local};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::optics::fresnel_dielectric;
use crate::plugin::{ByFormat, Format, Properties, Read};
use crate::spectrum::SpectrumUse;
use crate::spectrum::ior::{Dispersion, Ior};
use crate::texture::{ColorValue, TexPoint};

/// The default index inside a dielectric: Mitsuba's `"bk7"`; TOML's 1.5.
pub const INT_IOR: ByFormat<f32> = ByFormat::new(1.5046, 1.5);
/// The default index outside a dielectric or a plastic's coating: Mitsuba's `"air"`; TOML's 1.
pub const EXT_IOR: ByFormat<f32> = ByFormat::new(1.000277, 1.0);

/// The parameters of Mitsuba's `dielectric`, read by [`Dielectric::from_properties`]; the
/// `thindielectric` and `roughdielectric` share them.
///
#[doc = include_str!("dielectric.md")]
pub const PARAMETERS: &str = include_str!("dielectric.md");

/// The tints of a dielectric's reflected and transmitted parts, `specular_reflectance` and
/// `specular_transmittance` (default 1), which every dielectric has.
pub fn tints(p: &Properties) -> Read<(ColorValue, ColorValue)> {
    Ok((
        p.color("specular_reflectance", 1.0, SpectrumUse::Reflectance)?,
        p.color("specular_transmittance", 1.0, SpectrumUse::Reflectance)?,
    ))
}

/// The indices inside and outside (`int_ior`, `ext_ior`), which may vary with wavelength.
pub fn indices(p: &Properties) -> Read<(Ior, Ior)> {
    Ok((
        p.dispersive_ior("int_ior", INT_IOR)?,
        p.dispersive_ior("ext_ior", EXT_IOR)?,
    ))
}

/// The absorption inside a dielectric: TOML's `absorption`; Mitsuba has none.
pub fn absorption(p: &Properties) -> Read<Rgb> {
    match p.format {
        Format::Toml => p.rgb("absorption", 0.0, SpectrumUse::Unbounded),
        Format::Mitsuba => Ok(Rgb::ZERO),
    }
}

/// Smooth dielectric interface.
#[derive(Clone, Debug, PartialEq)]
pub struct Dielectric {
    /// Index of refraction inside (on the side the normal points away from).
    pub int_ior: f32,
    /// Index of refraction outside.
    pub ext_ior: f32,
    /// The indices' variation with wavelength, which only a spectral render sees (`None` for
    /// constant indices); an RGB render takes the one index above.
    pub dispersion: Option<std::sync::Arc<crate::spectrum::ior::Dispersion>>,
    /// Absorption coefficient inside, per world unit and channel (Beer–Lambert): light that
    /// travels a distance d inside keeps `exp(−absorption · d)`.
    pub absorption: Rgb,
    /// Factor on the reflected part (Mitsuba's `specular_reflectance`; 1 is physical).
    pub specular_reflectance: ColorValue,
    /// Factor on the transmitted part (Mitsuba's `specular_transmittance`; 1 is physical, less
    /// tints the glass at its surface, whatever its thickness).
    pub specular_transmittance: ColorValue,
}

impl Dielectric {
    /// Clear glass (or water…) of index `int_ior` in a vacuum: nothing absorbed inside, nothing
    /// tinted at the surface, one index at every wavelength.
    pub fn clear(int_ior: f32) -> Self {
        Self {
            dispersion: None,
            int_ior,
            ext_ior: 1.0,
            absorption: Rgb::ZERO,
            specular_reflectance: Rgb::ONE.into(),
            specular_transmittance: Rgb::ONE.into(),
        }
    }

    /// Mitsuba's `dielectric` from its description ([`PARAMETERS`]).
    pub fn from_properties(p: &Properties) -> Read<Self> {
        let (specular_reflectance, specular_transmittance) = tints(p)?;
        let (int, ext) = indices(p)?;
        Ok(Self {
            int_ior: int.rgb_index(),
            ext_ior: ext.rgb_index(),
            dispersion: Dispersion::of(int, ext),
            absorption: absorption(p)?,
            specular_reflectance,
            specular_transmittance,
        })
    }

    /// The relative index of the inside over the outside.
    #[inline]
    pub fn eta(&self) -> f32 {
        self.int_ior / self.ext_ior
    }

    /// The lobes it has.
    pub fn lobes(&self) -> Lobes {
        Lobes::DELTA_REFLECTION | Lobes::DELTA_TRANSMISSION
    }

    /// Fresnel reflectance for light leaving along `wo` (either side).
    #[inline]
    pub fn fresnel(&self, wo: Vec3) -> f32 {
        let (n1, n2) = if wo.z > 0.0 {
            (self.ext_ior, self.int_ior)
        } else {
            (self.int_ior, self.ext_ior)
        };
        fresnel_dielectric(wo.z.abs(), n1, n2)
    }

    /// The transmitted weight for a refraction into the side whose relative index is `etap`
    /// (`η on wi's side / η on wo's side`): radiance is scaled by `1/etap²`, importance not.
    #[inline]
    fn transmission_scale(etap: f32, mode: TransportMode) -> f32 {
        match mode {
            TransportMode::Radiance => 1.0 / (etap * etap),
            TransportMode::Importance => 1.0,
        }
    }

    /// Reflection with probability F, refraction otherwise (reflection under total internal
    /// reflection), so that a surviving path keeps its weight. With only one of the two lobes
    /// in `mask`, that one, with probability 1 and its Fresnel weight.
    #[inline]
    pub fn sample(
        &self,
        wo: Vec3,
        u_lobe: f32,
        mask: Lobes,
        mode: TransportMode,
        at: TexPoint,
    ) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let f = self.fresnel(wo);
        let reflect = mask.contains(Lobes::DELTA_REFLECTION);
        let transmit = mask.contains(Lobes::DELTA_TRANSMISSION);
        let reflected = |weight: f32, pdf: f32| BsdfSample {
            wi: reflect_local(wo),
            weight: self.specular_reflectance.eval(at) * weight,
            pdf,
            lobe: Lobes::DELTA_REFLECTION,
            eta: 1.0,
        };
        let refracted = |weight: f32, pdf: f32| {
            let (wi, etap) = refract_local(wo, self.eta())?;
            Some(BsdfSample {
                wi,
                weight: self.specular_transmittance.eval(at)
                    * (weight * Self::transmission_scale(etap, mode)),
                pdf,
                lobe: Lobes::DELTA_TRANSMISSION,
                eta: etap,
            })
        };
        match (reflect, transmit) {
            (true, true) if u_lobe < f => Some(reflected(1.0, f)),
            (true, true) => refracted(1.0, 1.0 - f),
            (true, false) => Some(reflected(f, 1.0)),
            (false, true) => refracted(1.0 - f, 1.0),
            (false, false) => None,
        }
    }

    /// Both directions with their Fresnel weights (one under total internal reflection).
    pub fn branches(
        &self,
        wo: Vec3,
        mode: TransportMode,
        at: TexPoint,
    ) -> [Option<DeltaBranch>; 2] {
        if wo.z == 0.0 {
            return [None, None];
        }
        let f = self.fresnel(wo);
        let reflected = DeltaBranch {
            wi: reflect_local(wo),
            weight: self.specular_reflectance.eval(at) * f,
            lobe: Lobes::DELTA_REFLECTION,
        };
        let refracted = refract_local(wo, self.eta()).map(|(wi, etap)| DeltaBranch {
            wi,
            weight: self.specular_transmittance.eval(at)
                * ((1.0 - f) * Self::transmission_scale(etap, mode)),
            lobe: Lobes::DELTA_TRANSMISSION,
        });
        [Some(reflected), refracted]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glass() -> Dielectric {
        Dielectric::clear(1.5)
    }

    /// `g`'s sample of light arriving along the normal, with the lobe chosen by `u_lobe`.
    fn sample_at_normal_incidence(g: &Dielectric, u_lobe: f32, mode: TransportMode) -> BsdfSample {
        g.sample(Vec3::Z, u_lobe, Lobes::ALL, mode, TexPoint::ZERO)
            .unwrap()
    }

    #[test]
    fn importance_through_a_lossless_interface_is_conserved() {
        // White furnace for photons: reflected + transmitted expected weight is 1 from either
        // side, at every angle (total internal reflection included).
        let g = glass();
        for theta in [0.0f32, 30.0, 60.0, 85.0] {
            for side in [1.0f32, -1.0] {
                let t = theta.to_radians();
                let wo = Vec3::new(t.sin(), 0.0, side * t.cos());
                let total: Rgb = g
                    .branches(wo, TransportMode::Importance, TexPoint::ZERO)
                    .iter()
                    .flatten()
                    .map(|b| b.weight)
                    .sum();
                assert!(
                    (total - Rgb::ONE).abs().max_element() < 1e-5,
                    "{theta} {side}"
                );
            }
        }
    }

    #[test]
    fn radiance_into_glass_is_scaled_by_the_inverse_squared_index() {
        let g = glass();
        // The camera outside looks in: the radiance it sees through the surface is the inside
        // radiance divided by 1.5².
        let s = sample_at_normal_incidence(&g, 0.5, TransportMode::Radiance);
        assert_eq!(s.lobe, Lobes::DELTA_TRANSMISSION);
        assert!((s.weight.x - 1.0 / 2.25).abs() < 1e-6);
        assert!((s.eta - 1.5).abs() < 1e-6);
        assert!((s.pdf - 0.96).abs() < 1e-6);
        let r = sample_at_normal_incidence(&g, 0.01, TransportMode::Radiance);
        assert_eq!(r.lobe, Lobes::DELTA_REFLECTION);
        assert!((r.pdf - 0.04).abs() < 1e-6);
        // Mitsuba's oracle: transmission weight 0.6/1.5² for radiance, 0.6 for importance
        // when specular_transmittance is 0.6.
        let tinted = Dielectric {
            dispersion: None,
            specular_transmittance: Rgb::splat(0.6).into(),
            ..glass()
        };
        let rad = sample_at_normal_incidence(&tinted, 0.5, TransportMode::Radiance);
        let imp = sample_at_normal_incidence(&tinted, 0.5, TransportMode::Importance);
        assert!((rad.weight.x - 0.6 / 2.25).abs() < 1e-6);
        assert!((imp.weight.x - 0.6).abs() < 1e-6);
    }

    #[test]
    fn sampling_chooses_reflection_with_the_fresnel_probability() {
        let g = glass();
        let t = 70f32.to_radians();
        let wo = Vec3::new(t.sin(), 0.0, t.cos());
        let f = g.fresnel(wo);
        let n = 10_000;
        let reflected = (0..n)
            .filter(|i| {
                let u = (*i as f32 + 0.5) / n as f32;
                g.sample(wo, u, Lobes::ALL, TransportMode::Radiance, TexPoint::ZERO)
                    .unwrap()
                    .lobe
                    == Lobes::DELTA_REFLECTION
            })
            .count();
        assert!((reflected as f32 / n as f32 - f).abs() < 2e-4);
    }
}
