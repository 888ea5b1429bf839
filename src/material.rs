//! Surface materials: the seed's classic model and the physically based ones.
//!
//! The classic model is Whitted/Phong: colour plus ambient, diffuse and specular coefficients, a
//! specular exponent, and the weights of the reflected and refracted rays. The physically based
//! materials follow Mitsuba 3's plugins of the same names, so scenes agree with it.
//!
//! Both camera passes and the photon pass see every material through [`Material::lobes`]: how
//! much of the light arriving at a point is scattered diffusely, mirrored and transmitted.

use crate::color::Rgb;
use crate::optics::fresnel_dielectric;

/// How a surface responds to light.
#[derive(Clone, Debug, PartialEq)]
pub enum Material {
    /// The seed's classic model (Whitted 1980 with Phong highlights).
    Classic(ClassicMaterial),
    /// Lambertian reflection, BRDF ρ/π.
    Diffuse(Diffuse),
    /// A smooth dielectric interface (glass, water), with exact Fresnel reflectance.
    Dielectric(Dielectric),
    /// A smooth conductor: a perfect mirror, optionally tinted.
    Conductor(Conductor),
}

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
}

/// Lambertian reflector (Mitsuba's `diffuse`).
#[derive(Clone, Debug, PartialEq)]
pub struct Diffuse {
    /// Reflectance ρ in [0, 1] per channel.
    pub reflectance: Rgb,
    /// Whether the back side reflects too (Mitsuba's `twosided`); one-sided surfaces are black
    /// from behind.
    pub two_sided: bool,
}

/// Smooth dielectric interface (Mitsuba's `dielectric`).
#[derive(Clone, Debug, PartialEq)]
pub struct Dielectric {
    /// Index of refraction inside (on the side the normal points away from).
    pub int_ior: f32,
    /// Index of refraction outside.
    pub ext_ior: f32,
    /// Absorption coefficient inside, per world unit and channel (Beer–Lambert): light that
    /// travels a distance d inside keeps `exp(−absorption · d)`.
    pub absorption: Rgb,
    /// Factor on the reflected part (Mitsuba's `specular_reflectance`; 1 is physical).
    pub specular_reflectance: Rgb,
    /// Factor on the transmitted part (Mitsuba's `specular_transmittance`; 1 is physical, less
    /// tints the glass at its surface, whatever its thickness).
    pub specular_transmittance: Rgb,
}

/// Smooth conductor (Mitsuba's `conductor` with `material = "none"`): a mirror that reflects
/// `reflectance` of the light.
#[derive(Clone, Debug, PartialEq)]
pub struct Conductor {
    /// Specular reflectance per channel, in [0, 1].
    pub reflectance: Rgb,
    /// Whether the back side mirrors too.
    pub two_sided: bool,
}

/// How a material splits the light arriving at one point, seen from one side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lobes {
    /// Diffuse albedo: the Lambertian part of the BRDF is `diffuse / π`.
    pub diffuse: Rgb,
    /// Weight of the mirror direction.
    pub mirror: Rgb,
    /// Weight of the refracted direction (replaced by the mirror one under total internal
    /// reflection).
    pub transmit: Rgb,
    /// Ratio of indices across the surface, `n_incident / n_transmitted`, for the refraction.
    pub eta: f32,
}

impl Lobes {
    const BLACK: Self = Self {
        diffuse: Rgb::ZERO,
        mirror: Rgb::ZERO,
        transmit: Rgb::ZERO,
        eta: 1.0,
    };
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

impl Material {
    /// Whether light passes through the surface (photons are not stored on it).
    pub fn is_transmissive(&self) -> bool {
        match self {
            Material::Classic(m) => m.is_transparent(),
            Material::Dielectric(_) => true,
            Material::Diffuse(_) | Material::Conductor(_) => false,
        }
    }

    /// Whether the surface has a diffuse part, where photons are stored and radiance is
    /// estimated.
    pub fn is_diffuse(&self) -> bool {
        match self {
            Material::Classic(m) => !m.is_transparent(),
            Material::Diffuse(_) => true,
            Material::Dielectric(_) | Material::Conductor(_) => false,
        }
    }

    /// How the light arriving at `cos_i = |cos θ|` from the front (`front = true`: the side the
    /// outward normal points to) or the back is split.
    ///
    /// For the classic model the weights are its own coefficients: the diffuse albedo is
    /// `diffuse · colour`, scaled by what reflection and transparency leave, so that the sum
    /// never exceeds one.
    pub fn lobes(&self, cos_i: f32, front: bool) -> Lobes {
        match self {
            Material::Classic(m) => {
                let rest = (1.0 - m.reflectivity - m.transparency).max(0.0);
                Lobes {
                    diffuse: if m.is_transparent() {
                        Rgb::ZERO
                    } else {
                        m.color * (m.diffuse * rest)
                    },
                    mirror: Rgb::splat(m.reflectivity),
                    transmit: Rgb::splat(m.transparency),
                    eta: if front {
                        1.0 / m.refractive_index
                    } else {
                        m.refractive_index
                    },
                }
            }
            Material::Diffuse(d) => {
                if front || d.two_sided {
                    Lobes {
                        diffuse: d.reflectance,
                        ..Lobes::BLACK
                    }
                } else {
                    Lobes::BLACK
                }
            }
            Material::Conductor(c) => {
                if front || c.two_sided {
                    Lobes {
                        mirror: c.reflectance,
                        ..Lobes::BLACK
                    }
                } else {
                    Lobes::BLACK
                }
            }
            Material::Dielectric(d) => {
                let (n1, n2) = if front {
                    (d.ext_ior, d.int_ior)
                } else {
                    (d.int_ior, d.ext_ior)
                };
                let f = fresnel_dielectric(cos_i, n1, n2);
                Lobes {
                    diffuse: Rgb::ZERO,
                    mirror: d.specular_reflectance * f,
                    transmit: d.specular_transmittance * (1.0 - f),
                    eta: n1 / n2,
                }
            }
        }
    }

    /// The material as the classic model sees it at one hit: itself when it is classic, else
    /// its lobes as reflectivity and transparency (Fresnel-weighted for a dielectric) and its
    /// diffuse albedo as colour, with no ambient or Phong terms. Lets the seed's photon pass
    /// and Whitted shading run over any scene.
    pub fn as_classic(&self, cos_i: f32, front: bool) -> std::borrow::Cow<'_, ClassicMaterial> {
        if let Material::Classic(m) = self {
            return std::borrow::Cow::Borrowed(m);
        }
        let lobes = self.lobes(cos_i, front);
        let luminance = crate::color::luminance;
        std::borrow::Cow::Owned(ClassicMaterial {
            color: lobes.diffuse,
            ambient: 0.0,
            diffuse: 1.0,
            specular: 0.0,
            specular_exponent: 1.0,
            reflectivity: luminance(lobes.mirror).clamp(0.0, 1.0),
            transparency: luminance(lobes.transmit).clamp(0.0, 1.0),
            // The classic model stores the inside's index; lobes give the ratio across the side.
            refractive_index: (if front { 1.0 / lobes.eta } else { lobes.eta }).max(1.0),
        })
    }

    /// The fraction of light that survives `distance` inside the material (Beer–Lambert;
    /// one for all but absorbing glass).
    #[inline]
    pub fn transmittance(&self, distance: f32) -> Rgb {
        let sigma = self.absorption();
        if sigma.max_element() > 0.0 {
            (-sigma * distance).exp()
        } else {
            Rgb::ONE
        }
    }

    /// Absorption inside the material, per world unit (zero for all but absorbing glass).
    pub fn absorption(&self) -> Rgb {
        match self {
            Material::Dielectric(d) => d.absorption,
            _ => Rgb::ZERO,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dielectric_lobes_conserve_energy_and_follow_fresnel() {
        let glass = Material::Dielectric(Dielectric {
            int_ior: 1.5,
            ext_ior: 1.0,
            absorption: Rgb::ZERO,
            specular_reflectance: Rgb::ONE,
            specular_transmittance: Rgb::ONE,
        });
        for cos in [1.0f32, 0.7, 0.2, 0.01] {
            for front in [true, false] {
                let l = glass.lobes(cos, front);
                assert!(((l.mirror + l.transmit) - Rgb::ONE).abs().max_element() < 1e-6);
            }
        }
        let normal = glass.lobes(1.0, true);
        assert!((normal.mirror.x - 0.04).abs() < 1e-6);
        assert!((normal.eta - 1.0 / 1.5).abs() < 1e-6);
        assert!((glass.lobes(1.0, false).eta - 1.5).abs() < 1e-6);
    }

    #[test]
    fn one_sided_surfaces_are_black_from_behind() {
        let d = Material::Diffuse(Diffuse {
            reflectance: Rgb::splat(0.5),
            two_sided: false,
        });
        assert_eq!(d.lobes(1.0, false).diffuse, Rgb::ZERO);
        assert_eq!(d.lobes(1.0, true).diffuse, Rgb::splat(0.5));
        let two = Material::Diffuse(Diffuse {
            reflectance: Rgb::splat(0.5),
            two_sided: true,
        });
        assert_eq!(two.lobes(1.0, false).diffuse, Rgb::splat(0.5));
    }

    #[test]
    fn phong_in_place_gives_the_same_bits_as_one_at_a_time() {
        for e in [0.0f32, 1.0, 7.0, 32.0, 1000.0, 2.5] {
            let m = ClassicMaterial {
                specular_exponent: e,
                ..ClassicMaterial::default()
            };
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
            let m = ClassicMaterial {
                specular_exponent: e,
                ..ClassicMaterial::default()
            };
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
    fn classic_lobes_never_exceed_one() {
        let m = Material::Classic(ClassicMaterial {
            color: Rgb::ONE,
            diffuse: 1.0,
            reflectivity: 0.3,
            ..ClassicMaterial::default()
        });
        let l = m.lobes(1.0, true);
        assert!((l.diffuse + l.mirror + l.transmit).max_element() <= 1.0 + 1e-6);
    }
}
