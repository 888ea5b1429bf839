//! What the combined integrator's paths carry light in: RGB ([`RgbBand`], the default) or, in
//! spectral mode (`--spectral`, docs/spectral.md), four wavelengths ([`SpectralBand`]). The
//! path code is generic over the [`Band`], so that the RGB mode compiles to the same
//! arithmetic as before (every conversion there is the identity) and spectral mode is the same
//! code at a value per wavelength, not a copy of it.
//!
//! # One set of wavelengths a pass
//!
//! Merging and connections join a camera path to light paths of other pixels, and light
//! tracing splats light paths into any pixel: the two halves of a joined path must carry the
//! same wavelengths, or their product means nothing. So every path of pass `i` carries the
//! same four hero-stratified wavelengths ([`Wavelengths::sample`] at `u_i`), with `u_i` the
//! fractional part of `u_0 + i φ⁻¹` (φ the golden ratio, `u_0` drawn from the scene's seed): a
//! low-discrepancy sequence, so the passes' wavelengths fill the spectrum evenly and an image
//! of `n` passes has a colour error from the wavelengths that falls about as `1/n`, faster
//! than the paths' own noise. Pass `i` still depends on the scene, its seed and `i` only
//! (`--pass-range`, `caustic merge` and any thread count give the same image), as pbrt-v4's
//! SPPM shares one set of wavelengths over an iteration's camera and photon paths.
//!
//! # Dispersion
//!
//! At a material whose index varies with wavelength the pass's hero alone goes on: the path
//! samples and evaluates the material at the hero's index ([`Band::material`], one copy per
//! dispersive material and pass) and drops its secondaries ([`Throughput::keep_hero_only`]:
//! zero, the hero times four). Whether a contribution is the hero's alone is then a property
//! of the whole path — it has a vertex on a dispersive material — not of the technique that
//! found it, so the weights of all techniques for that path are taken at one wavelength and
//! still sum to one there. A joined path whose two halves both dropped their secondaries
//! counts the factor four once ([`HERO_JOIN`]).

use super::Vcm;
use crate::color::Rgb;
use crate::material::Material;
use crate::sampling::Rng;
use crate::scene::Scene;
use crate::spectrum::sampled::{
    Sampled, WAVELENGTHS, Wavelengths, illuminant, reflectance, to_rgb,
};
use std::ops::{Add, AddAssign, DivAssign, Mul, MulAssign, Neg};

/// Random-stream domain of the passes' first wavelength offset.
const DOMAIN_WAVELENGTHS: u64 = 21;

/// The golden ratio's inverse, the step of the passes' wavelength sequence.
const GOLDEN: f64 = 0.618_033_988_749_894_9;

/// The factor on a path joined from two halves that each kept their hero alone: each half's
/// hero carries the factor four already, the whole path must carry it once.
pub const HERO_JOIN: f32 = 1.0 / WAVELENGTHS as f32;

/// A value along a path: light, a throughput or a BSDF value, per channel or per wavelength.
pub trait Throughput:
    Copy
    + Send
    + Sync
    + Mul<Output = Self>
    + Mul<f32, Output = Self>
    + MulAssign
    + MulAssign<f32>
    + DivAssign<f32>
    + Add<Output = Self>
    + AddAssign
    + Neg<Output = Self>
{
    /// Nothing.
    const ZERO: Self;
    /// The unit value.
    const ONE: Self;
    /// The largest channel or wavelength.
    fn largest(self) -> f32;
    /// Whether every channel is finite.
    fn finite(self) -> bool;
    /// Drops the secondary wavelengths: zero, the hero times their number (spectral values;
    /// RGB has none, and never reaches a dispersive material as such).
    fn keep_hero_only(&mut self);
    /// [`Self::keep_hero_only`] the first time a path meets a `dispersive` material, which
    /// `hero_only` then records: past it the other wavelengths would have gone elsewhere.
    #[inline]
    fn keep_hero_past(&mut self, dispersive: bool, hero_only: &mut bool) {
        if dispersive && !*hero_only {
            self.keep_hero_only();
            *hero_only = true;
        }
    }
    /// The hero's value alone, unscaled: what a value computed at the hero's index is worth at
    /// the other wavelengths, which the path no longer carries.
    fn hero_part(self) -> Self;
}

impl Throughput for Rgb {
    const ZERO: Self = Rgb::ZERO;
    const ONE: Self = Rgb::ONE;
    #[inline]
    fn largest(self) -> f32 {
        self.max_element()
    }
    #[inline]
    fn finite(self) -> bool {
        self.is_finite()
    }
    #[inline]
    fn keep_hero_only(&mut self) {}
    #[inline]
    fn hero_part(self) -> Self {
        self
    }
}

impl Throughput for Sampled {
    const ZERO: Self = Sampled::ZERO;
    const ONE: Self = Sampled::ONE;
    #[inline]
    fn largest(self) -> f32 {
        self.max_element()
    }
    #[inline]
    fn finite(self) -> bool {
        self.is_finite()
    }
    #[inline]
    fn keep_hero_only(&mut self) {
        *self = Sampled::new(self.x * WAVELENGTHS as f32, 0.0, 0.0, 0.0);
    }
    #[inline]
    fn hero_part(self) -> Self {
        Sampled::new(self.x, 0.0, 0.0, 0.0)
    }
}

/// The wavelengths every path of pass `pass` of `scene` carries in spectral mode: the
/// hero-stratified four at `u = fract(u_0 + pass · φ⁻¹)`, `u_0` drawn from the scene's seed
/// (see the module documentation).
pub fn pass_wavelengths(scene: &Scene, pass: u32) -> Wavelengths {
    let offset = Rng::for_item(scene.settings.seed, DOMAIN_WAVELENGTHS, 0).next_f32();
    let u = (f64::from(offset) + f64::from(pass) * GOLDEN).fract() as f32;
    Wavelengths::sample(u)
}

/// How a pass turns the scene's RGB into what its paths carry, and back.
pub trait Band: Sync {
    /// What the paths carry.
    type Value: Throughput;
    /// A reflectance, transmittance or BSDF value.
    fn reflectance(&self, c: Rgb) -> Self::Value;
    /// Emitted light (a radiance, a light sample's or a light path's start).
    fn illuminant(&self, c: Rgb) -> Self::Value;
    /// A contribution, in linear RGB for the film.
    fn to_rgb(&self, v: Self::Value) -> Rgb;
    /// The material `index` (`material` itself) as the pass's paths scatter by it, and whether
    /// it is a dispersive one taken at the hero's wavelength (after which a path carries the
    /// hero alone).
    fn material<'m>(&'m self, index: usize, material: &'m Material) -> (&'m Material, bool);

    /// A BSDF value at a material [`Band::material`] called `dispersive` or not.
    #[inline]
    fn bsdf(&self, f: Rgb, dispersive: bool) -> Self::Value {
        let v = self.reflectance(f);
        if dispersive { v.hero_part() } else { v }
    }
}

/// The RGB mode: every conversion the identity, no material dispersive.
pub struct RgbBand;

impl Band for RgbBand {
    type Value = Rgb;
    #[inline]
    fn reflectance(&self, c: Rgb) -> Rgb {
        c
    }
    #[inline]
    fn illuminant(&self, c: Rgb) -> Rgb {
        c
    }
    #[inline]
    fn to_rgb(&self, v: Rgb) -> Rgb {
        v
    }
    #[inline]
    fn material<'m>(&'m self, _: usize, material: &'m Material) -> (&'m Material, bool) {
        (material, false)
    }
}

/// Spectral mode: one pass's four wavelengths, shared by all of its paths.
pub struct SpectralBand {
    /// The pass's wavelengths.
    pub wavelengths: Wavelengths,
    /// Per scene material, its copy at the hero's index where it is dispersive.
    at_hero: Vec<Option<Material>>,
    /// Linear RGB of a unit value at each wavelength (columns of [`to_rgb`], which is linear).
    columns: [Rgb; WAVELENGTHS],
    /// The D65 illuminant at the wavelengths, which [`illuminant`] multiplies reflectances by.
    d65: Sampled,
}

impl SpectralBand {
    /// The band of pass `pass` of the scene `vcm` renders.
    pub fn for_pass(vcm: &Vcm<'_>, pass: u32) -> Self {
        Self::at(pass_wavelengths(vcm.scene, pass), &vcm.scene.materials)
    }

    /// The band of the wavelengths `wavelengths` for the scene's `materials`.
    pub fn at(wavelengths: Wavelengths, materials: &[Material]) -> Self {
        let columns = std::array::from_fn(|j| {
            let mut unit = [0.0; WAVELENGTHS];
            unit[j] = 1.0;
            to_rgb(Sampled::from_array(unit), &wavelengths)
        });
        Self {
            at_hero: (materials.iter())
                .map(|m| m.at_wavelength(wavelengths.hero()))
                .collect(),
            d65: illuminant(Rgb::ONE, &wavelengths),
            wavelengths,
            columns,
        }
    }
}

impl Band for SpectralBand {
    type Value = Sampled;
    #[inline]
    fn reflectance(&self, c: Rgb) -> Sampled {
        reflectance(c, &self.wavelengths)
    }
    #[inline]
    fn illuminant(&self, c: Rgb) -> Sampled {
        // `illuminant`, with D65 looked up once a pass (white's reflectance is one exactly).
        reflectance(c, &self.wavelengths) * self.d65
    }
    #[inline]
    fn to_rgb(&self, v: Sampled) -> Rgb {
        let c = &self.columns;
        c[0] * v.x + c[1] * v.y + c[2] * v.z + c[3] * v.w
    }
    #[inline]
    fn material<'m>(&'m self, index: usize, material: &'m Material) -> (&'m Material, bool) {
        match self.at_hero.get(index) {
            Some(Some(m)) => (m, true),
            _ => (material, false),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::ior::{Dispersion, Ior};

    #[test]
    fn the_band_converts_as_the_spectral_sample_does_and_takes_glass_at_the_hero() {
        let w = Wavelengths::sample(0.37);
        let glass = Material::Dielectric(crate::bsdf::dielectric::Dielectric {
            dispersion: Dispersion::of(Ior::glass("sf11").unwrap(), Ior::Constant(1.0)),
            ..crate::bsdf::dielectric::Dielectric::clear(1.78)
        });
        let grey = Material::Diffuse(crate::bsdf::diffuse::Diffuse {
            reflectance: Rgb::splat(0.5).into(),
            two_sided: false,
        });
        let band = SpectralBand::at(w, &[grey.clone(), glass.clone()]);
        let c = Rgb::new(0.8, 0.3, 0.1);
        assert_eq!(band.illuminant(c), illuminant(c, &w));
        let v = Sampled::new(0.3, 1.2, 0.0, 2.5);
        let (a, b) = (band.to_rgb(v), to_rgb(v, &w));
        assert!(
            (a - b).abs().max_element() < 1e-5 * b.abs().max_element(),
            "{a} {b}"
        );
        assert!(!band.material(0, &grey).1);
        let (hero, dispersive) = band.material(1, &glass);
        let Material::Dielectric(d) = hero else {
            panic!("{hero:?}")
        };
        assert!(dispersive && d.int_ior == Ior::glass("sf11").unwrap().at(w.hero()));
        // The factor four once: a hero-only half joined to a full one, or two hero-only halves
        // joined with the join factor, count the hero as dropping once does.
        let mut x = Sampled::new(1.0, 2.0, 3.0, 4.0);
        x.keep_hero_only();
        assert_eq!(x, Sampled::new(4.0, 0.0, 0.0, 0.0));
        assert_eq!(x * x * HERO_JOIN, x);
        assert_eq!(band.bsdf(Rgb::ONE, true), Sampled::new(1.0, 0.0, 0.0, 0.0));
    }
}
