//! The photon pass of the spectral Whitted mode ([`crate::spectrum::sampled`]): each photon
//! carries four wavelengths (a hero and its rotations, [`Wavelengths::sample`]) and a
//! power per wavelength, the light's RGB flux taken as an illuminant spectrum (RGB × D65). It
//! follows the seed's classic bookkeeping ([`super::trace::trace_one`]): at a transparent
//! surface it is reflected, refracted or absorbed by Russian roulette, at a non-transparent one
//! it leaves `1 − reflectivity` of its power there. A refraction through a dispersive interface
//! ([`crate::material::Material::dispersion`]) bends each wavelength its own way: the photon
//! goes on with its hero only, the hero's power times four, the others dropped
//! ([`Wavelengths::keep_hero_only`]), so that the caustic behind a dispersive ball spreads into
//! its colours.
//!
//! The photon map keeps what a stored photon's wavelengths carry as linear sRGB
//! ([`crate::spectrum::sampled::to_rgb`], the CIE 1931 observer): the wavelength decided where
//! the photon went, its colour is that wavelength's. The camera pass upsamples what it gathers
//! again (docs/spectral.md says what that approximates).

use super::Photon;
use super::fate::{ClassicFate, classic_fate};
use crate::color::Rgb;
use crate::geometry::{Ray, Vec3};
use crate::optics::{reflect, refract};
use crate::sampling::Rng;
use crate::scene::Scene;
use crate::spectrum::sampled::{Sampled, Wavelengths, illuminant, to_rgb};

/// Power below which a photon is not worth following (the RGB pass's threshold; kept here so
/// that the RGB pass, which calls this one, is not imported back).
const MIN_POWER: f32 = 1e-12;

/// A photon where it landed, with its wavelengths.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpectralPhoton {
    /// Where it landed.
    pub position: Vec3,
    /// The direction it travelled in.
    pub direction: Vec3,
    /// Its power at each of its wavelengths (zero for the dropped ones).
    pub power: Sampled,
    /// Its wavelengths.
    pub wavelengths: Wavelengths,
}

impl SpectralPhoton {
    /// The photon as the photon map stores it: its power in linear sRGB.
    pub fn to_photon(&self) -> Photon {
        Photon {
            position: self.position,
            direction: self.direction,
            power: to_rgb(self.power, &self.wavelengths),
        }
    }
}

/// Follows one photon of RGB flux `power` with wavelengths drawn from `rng`, calling `store`
/// for each deposit with the photon's power in RGB.
pub fn trace_one_spectral(
    scene: &Scene,
    ray: Ray,
    power: Rgb,
    rng: &mut Rng,
    store: &mut dyn FnMut(Photon, u32),
) {
    let wavelengths = Wavelengths::sample(rng.next_f32());
    let power = illuminant(power, &wavelengths);
    trace_wavelengths(scene, ray, wavelengths, power, rng, &mut |p, object| {
        store(p.to_photon(), object)
    });
}

/// Follows one photon at `wavelengths` with power `power` at each, calling `store` for each
/// deposit with the photon as it landed (see the module documentation).
pub fn trace_wavelengths(
    scene: &Scene,
    mut ray: Ray,
    mut wavelengths: Wavelengths,
    mut power: Sampled,
    rng: &mut Rng,
    store: &mut dyn FnMut(SpectralPhoton, u32),
) {
    for specular_bounces in 0..scene.settings.max_photon_bounces {
        let Some(found) = scene.intersect(&ray, f32::INFINITY) else {
            return;
        };
        let hit = found.hit;
        let cos = ray.dir.dot(hit.normal);
        let material = scene.material_of(found.object);
        let m = material.as_classic(cos.abs(), cos < 0.0);
        if !m.is_transparent() {
            let kept = power * (1.0 - m.reflectivity);
            if specular_bounces > 0 && kept.max_element() > 0.0 {
                let photon = SpectralPhoton {
                    position: hit.point,
                    direction: ray.dir,
                    power: kept,
                    wavelengths,
                };
                store(photon, found.object_index as u32);
            }
            if !m.is_reflective() {
                return;
            }
            power *= m.reflectivity;
            if power.max_element() < MIN_POWER {
                return;
            }
            ray = Ray::spawn(hit.point, hit.normal, reflect(ray.dir, hit.normal));
        } else {
            let dir = match classic_fate(&m, rng.next_f32()) {
                ClassicFate::Reflected => reflect(ray.dir, hit.normal),
                ClassicFate::Refracted => {
                    let index = match material.dispersion() {
                        Some(d) => {
                            wavelengths.keep_hero_only(&mut power);
                            d.eta(wavelengths.hero()).max(1.0)
                        }
                        None => m.refractive_index,
                    };
                    let (n1, n2) = if cos < 0.0 {
                        (1.0, index)
                    } else {
                        (index, 1.0)
                    };
                    refract(ray.dir, hit.normal, n1, n2)
                        .unwrap_or_else(|| reflect(ray.dir, hit.normal))
                }
                ClassicFate::Absorbed => return,
            };
            ray = Ray::spawn(hit.point, hit.normal, dir);
        }
    }
}
