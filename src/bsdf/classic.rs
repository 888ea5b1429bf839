//! The seed's classic material (Whitted 1980 with Phong highlights), and how the physically
//! based passes see it: a Lambertian part of albedo `diffuse · colour` (scaled by what
//! reflection and transparency leave, so the parts never sum past one), a perfect mirror of
//! weight `reflectivity` and a perfect refraction of weight `transparency` (no Fresnel: the
//! seed gives the weights). A transparent classic surface has no diffuse part.

use super::dielectric::DeltaBranch;
use super::{BsdfSample, Lobes, TransportMode, Uniforms, reflect_local, refract_local};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::plugin::{Properties, Read};
use crate::sampling::cosine_hemisphere;
use crate::spectrum::SpectrumUse;
use crate::spectrum::ior::{Dispersion, Ior};
use std::f32::consts::FRAC_1_PI;

/// The parameters of the seed's classic material (TOML's only), read by
/// [`ClassicMaterial::from_properties`].
///
#[doc = include_str!("classic.md")]
pub const PARAMETERS: &str = include_str!("classic.md");

/// The seed's material parameters. Reflectivity and transparency are the weights of the
/// mirror and refracted rays; a surface with transparency > 0 lets photons through.
#[derive(Clone, Debug, PartialEq)]
pub struct ClassicMaterial {
    /// Surface colour (multiplies ambient and diffuse light).
    pub color: Rgb,
    /// Ambient coefficient.
    pub ambient: f32,
    /// Diffuse (Lambert) coefficient.
    pub diffuse: f32,
    /// Specular (Phong) coefficient.
    pub specular: f32,
    /// Phong exponent.
    pub specular_exponent: f32,
    /// Weight of the mirror ray, in [0, 1].
    pub reflectivity: f32,
    /// Weight of the refracted ray, in [0, 1].
    pub transparency: f32,
    /// Index of refraction of the inside, at least 1.
    pub refractive_index: f32,
    /// The inside index's variation with wavelength (the outside a vacuum), which only a
    /// spectral render sees (`None` for a constant index); an RGB render takes the one above.
    pub dispersion: Option<std::sync::Arc<crate::spectrum::ior::Dispersion>>,
}

impl ClassicMaterial {
    /// The classic material from its description ([`PARAMETERS`]).
    pub fn from_properties(p: &Properties) -> Read<Self> {
        let number = |name: &str, default: f32, ok: fn(f32) -> bool, rule: &str| {
            Ok::<f32, crate::plugin::Problem>(p.number_in(name, default, ok, rule)?.0)
        };
        let unit = |v: f32| (0.0..=1.0).contains(&v);
        let color = p.rgb("color", 1.0, SpectrumUse::Unbounded)?;
        let ambient = number("ambient", 0.0, unit, "between 0 and 1")?;
        let diffuse = number("diffuse", 0.0, unit, "between 0 and 1")?;
        let specular = number("specular", 0.0, unit, "between 0 and 1")?;
        let specular_exponent = number("specular_exponent", 32.0, |e| e >= 0.0, "at least 0")?;
        let reflectivity = number("reflectivity", 0.0, unit, "between 0 and 1")?;
        let transparency = number("transparency", 0.0, unit, "between 0 and 1")?;
        if reflectivity + transparency > 1.0 {
            let at = p
                .get("transparency")
                .map_or_else(|| p.missing("float", "transparency"), |t| t.at.clone());
            return Err(at.problem(format!(
                "reflectivity + transparency must be at most 1 (they share the light leaving \
                 the surface), found {reflectivity} + {transparency}"
            )));
        }
        let ior = p.dispersive_ior("refractive_index", crate::plugin::ByFormat::new(1.0, 1.0))?;
        let refractive_index = ior.rgb_index();
        if refractive_index < 1.0 || refractive_index.is_nan() {
            let at = p
                .get("refractive_index")
                .map_or_else(|| p.missing("float", "refractive_index"), |t| t.at.clone());
            return Err(at.problem(format!(
                "must be at least 1 (the index of a vacuum), found {refractive_index}"
            )));
        }
        let dispersion = Dispersion::of(ior, Ior::Constant(1.0));
        Ok(Self {
            color,
            ambient,
            diffuse,
            specular,
            specular_exponent,
            reflectivity,
            transparency,
            refractive_index,
            dispersion,
        })
    }
}

impl Default for ClassicMaterial {
    fn default() -> Self {
        Self {
            color: Rgb::ONE,
            ambient: 0.1,
            diffuse: 0.8,
            specular: 0.0,
            specular_exponent: 32.0,
            reflectivity: 0.0,
            transparency: 0.0,
            refractive_index: 1.0,
            dispersion: None,
        }
    }
}

/// Values [`ClassicMaterial::phong_in_place`] raises together.
const PHONG_CHUNK: usize = 64;

impl ClassicMaterial {
    /// The Phong lobe `cos^specular_exponent` for `cos = max(R·V, 0)`. Integral exponents (the
    /// usual case) take repeated multiplication instead of `powf`, which profiles showed as a
    /// sixth of the camera pass.
    #[inline]
    pub fn phong(&self, cos: f32) -> f32 {
        let cos = cos.max(0.0);
        let e = self.specular_exponent;
        if e.fract() == 0.0 && e <= 1024.0 {
            // Square-and-multiply inline: `powi` with a run-time exponent is a library call.
            let (mut base, mut n, mut result) = (cos, e as u32, 1.0f32);
            while n > 0 {
                if n & 1 == 1 {
                    result *= base;
                }
                base *= base;
                n >>= 1;
            }
            result
        } else {
            cos.powf(e)
        }
    }

    /// [`Self::phong`] of every value of `cosines`, in place, with the same operations in the
    /// same order for each (so the same bits): the exponent's bits outside, the values inside,
    /// a loop the compiler vectorises where the scalar one waits on each multiplication.
    pub fn phong_in_place(&self, cosines: &mut [f32]) {
        let e = self.specular_exponent;
        if e.fract() == 0.0 && e <= 1024.0 {
            let mut base = [0.0f32; PHONG_CHUNK];
            for chunk in cosines.chunks_mut(PHONG_CHUNK) {
                let base = &mut base[..chunk.len()];
                for (b, c) in base.iter_mut().zip(chunk.iter_mut()) {
                    *b = c.max(0.0);
                    *c = 1.0;
                }
                let mut n = e as u32;
                while n > 0 {
                    if n & 1 == 1 {
                        for (c, b) in chunk.iter_mut().zip(base.iter()) {
                            *c *= *b;
                        }
                    }
                    for b in base.iter_mut() {
                        *b *= *b;
                    }
                    n >>= 1;
                }
            }
        } else {
            for c in cosines.iter_mut() {
                *c = c.max(0.0).powf(e);
            }
        }
    }

    /// Whether photons and camera rays pass through it.
    pub fn is_transparent(&self) -> bool {
        self.transparency > 0.0
    }

    /// Whether it mirrors photons and camera rays.
    pub fn is_reflective(&self) -> bool {
        self.reflectivity > 0.0
    }
}

impl ClassicMaterial {
    /// The three parts' weights: diffuse albedo (RGB), mirror, transmission.
    #[inline]
    fn parts(&self) -> (Rgb, f32, f32) {
        let rest = (1.0 - self.reflectivity - self.transparency).max(0.0);
        let diffuse = if self.is_transparent() {
            Rgb::ZERO
        } else {
            self.color * (self.diffuse * rest)
        };
        (diffuse, self.reflectivity, self.transparency)
    }

    /// The lobes it has.
    pub fn lobes(&self) -> Lobes {
        let (diffuse, mirror, transmit) = self.parts();
        let mut lobes = Lobes::NONE;
        if diffuse.max_element() > 0.0 {
            lobes |= Lobes::DIFFUSE_REFLECTION;
        }
        if mirror > 0.0 {
            lobes |= Lobes::DELTA_REFLECTION;
        }
        if transmit > 0.0 {
            lobes |= Lobes::DELTA_TRANSMISSION;
        }
        lobes
    }

    /// The diffuse albedo the physically based passes see.
    pub fn albedo(&self) -> Rgb {
        self.parts().0
    }

    /// Probabilities of sampling the diffuse, mirror and transmitted parts among those `mask`
    /// allows: in proportion to their (mean) weights.
    #[inline]
    fn choice(&self, mask: Lobes) -> (f32, f32, f32) {
        let (diffuse, mirror, transmit) = self.parts();
        let d = if mask.contains(Lobes::DIFFUSE_REFLECTION) {
            (diffuse.x + diffuse.y + diffuse.z) / 3.0
        } else {
            0.0
        };
        let m = if mask.contains(Lobes::DELTA_REFLECTION) {
            mirror
        } else {
            0.0
        };
        let t = if mask.contains(Lobes::DELTA_TRANSMISSION) {
            transmit
        } else {
            0.0
        };
        let sum = d + m + t;
        if sum <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        (d / sum, m / sum, t / sum)
    }

    /// `f(wo, wi)` of the diffuse part (front side; the caller flips the frame, the surface
    /// being two-sided when opaque).
    #[inline]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::ZERO;
        }
        self.parts().0 * FRAC_1_PI
    }

    /// Density of [`Self::sample`] for the diffuse part.
    #[inline]
    pub fn pdf(&self, wo: Vec3, wi: Vec3, mask: Lobes) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        self.choice(mask).0 * wi.z * FRAC_1_PI
    }

    /// One part, chosen in proportion to its weight among those `mask` allows.
    pub fn sample(
        &self,
        wo: Vec3,
        u: Uniforms,
        mask: Lobes,
        mode: TransportMode,
    ) -> Option<BsdfSample> {
        let (p_diffuse, p_mirror, p_transmit) = self.choice(mask);
        let (diffuse, mirror, transmit) = self.parts();
        if u.lobe < p_diffuse {
            if wo.z <= 0.0 {
                return None;
            }
            let wi = cosine_hemisphere(u.dir.0, u.dir.1);
            if wi.z <= 0.0 {
                return None;
            }
            return Some(BsdfSample {
                wi,
                weight: diffuse / p_diffuse,
                pdf: p_diffuse * wi.z * FRAC_1_PI,
                lobe: Lobes::DIFFUSE_REFLECTION,
                eta: 1.0,
            });
        }
        if u.lobe < p_diffuse + p_mirror {
            return Some(BsdfSample {
                wi: reflect_local(wo),
                weight: Rgb::splat(mirror / p_mirror),
                pdf: p_mirror,
                lobe: Lobes::DELTA_REFLECTION,
                eta: 1.0,
            });
        }
        if p_transmit > 0.0 {
            return Some(self.transmit(wo, transmit / p_transmit, mode, p_transmit));
        }
        None
    }

    /// The refracted direction (the mirror one under total internal reflection).
    fn transmit(&self, wo: Vec3, weight: f32, mode: TransportMode, pdf: f32) -> BsdfSample {
        match refract_local(wo, self.refractive_index) {
            Some((wi, etap)) => {
                let scale = match mode {
                    TransportMode::Radiance => 1.0 / (etap * etap),
                    TransportMode::Importance => 1.0,
                };
                BsdfSample {
                    wi,
                    weight: Rgb::splat(weight * scale),
                    pdf,
                    lobe: Lobes::DELTA_TRANSMISSION,
                    eta: etap,
                }
            }
            None => BsdfSample {
                wi: reflect_local(wo),
                weight: Rgb::splat(weight),
                pdf,
                lobe: Lobes::DELTA_REFLECTION,
                eta: 1.0,
            },
        }
    }

    /// The mirror and refracted directions with their full weights.
    pub fn branches(&self, wo: Vec3, mode: TransportMode) -> [Option<DeltaBranch>; 2] {
        let (_, mirror, transmit) = self.parts();
        let mirrored = (mirror > 0.0).then(|| DeltaBranch {
            wi: reflect_local(wo),
            weight: Rgb::splat(mirror),
            lobe: Lobes::DELTA_REFLECTION,
        });
        let transmitted = (transmit > 0.0).then(|| {
            let s = self.transmit(wo, transmit, mode, 1.0);
            DeltaBranch {
                wi: s.wi,
                weight: s.weight,
                lobe: s.lobe,
            }
        });
        [mirrored, transmitted]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default classic material with the Phong exponent `e`.
    fn phong_of(e: f32) -> ClassicMaterial {
        ClassicMaterial {
            dispersion: None,
            specular_exponent: e,
            ..ClassicMaterial::default()
        }
    }

    #[test]
    fn phong_in_place_gives_the_same_bits_as_one_at_a_time() {
        for e in [0.0f32, 1.0, 7.0, 32.0, 1000.0, 2.5] {
            let m = phong_of(e);
            let mut values: Vec<f32> = (0..150).map(|i| (i as f32 / 75.0) - 0.5).collect();
            let want: Vec<u32> = values.iter().map(|&c| m.phong(c).to_bits()).collect();
            m.phong_in_place(&mut values);
            let got: Vec<u32> = values.iter().map(|v| v.to_bits()).collect();
            assert_eq!(got, want, "exponent {e}");
        }
    }

    #[test]
    fn phong_lobe_matches_powf_for_integral_and_fractional_exponents() {
        for e in [0.0f32, 1.0, 3.0, 32.0, 2.5, 60.25] {
            let m = phong_of(e);
            for cos in [0.0f32, 0.3, 0.9, 1.0] {
                let want = cos.powf(e);
                assert!(
                    (m.phong(cos) - want).abs() <= 1e-6 * want.max(1.0),
                    "{cos}^{e}"
                );
            }
            assert_eq!(m.phong(-0.5), if e == 0.0 { 1.0 } else { 0.0 });
        }
    }

    #[test]
    fn parts_never_exceed_one_and_sampling_keeps_the_expected_weight() {
        let m = ClassicMaterial {
            dispersion: None,
            color: Rgb::new(1.0, 0.5, 0.25),
            diffuse: 1.0,
            reflectivity: 0.3,
            ..ClassicMaterial::default()
        };
        let (d, r, t) = m.parts();
        assert!((d + Rgb::splat(r + t)).max_element() <= 1.0 + 1e-6);
        // E[weight] over the lobe choice is the sum of the parts, per channel.
        let wo = Vec3::new(0.3, 0.0, 0.95).normalize();
        let n = 4096;
        let mut sum = Rgb::ZERO;
        for i in 0..n {
            let lobe = (i as f32 + 0.5) / n as f32;
            let u = Uniforms {
                lobe,
                dir: (0.3, 0.6),
            };
            if let Some(s) = m.sample(wo, u, Lobes::ALL, TransportMode::Importance) {
                sum += s.weight;
            }
        }
        let want = d + Rgb::splat(r + t);
        assert!(
            ((sum / n as f32) - want).abs().max_element() < 1e-3,
            "{sum}"
        );
    }
}
