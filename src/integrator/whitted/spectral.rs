//! The spectral Whitted camera pass (`--spectral`, docs/spectral.md): the classic ray tracer of
//! [`super`] with a value per wavelength instead of RGB. Each camera sample draws four
//! wavelengths ([`Wavelengths::sample`]); colours become spectra where they multiply light —
//! a surface's colour as a smooth reflectance spectrum ([`reflectance`]), a light's ambient,
//! diffuse and specular colours, the background and the gathered caustic as illuminants
//! ([`illuminant`], RGB × D65) — and the sample's values go back to linear sRGB through the
//! CIE 1931 observer ([`to_rgb`]).
//!
//! The refracted ray of a dispersive material ([`crate::material::Material::dispersion`])
//! splits: one refracted ray a wavelength, each at its own index, its value counting for its
//! own wavelength only ([`Wavelengths::only`]). The recursive tracer branches anyway, and
//! splitting gives every sample all four wavelengths through the glass where keeping the
//! hero alone ([`Wavelengths::keep_hero_only`], what photons do) gives one, whose colour is
//! that of a single wavelength — far noisier for the same samples. Both are unbiased. A branch
//! of one wavelength does not split again. The mirrored ray and the local terms keep all four,
//! since the classic model's reflection does not depend on the wavelength.

use super::{ClassicHit, MIN_WEIGHT, Whitted};
use crate::color::{Rgb, sanitize};
use crate::geometry::{Ray, Vec3};
use crate::material::ClassicMaterial;
use crate::optics::{reflect, refract};
use crate::photon::estimate::{ShadingPoint, seed_caustic_parts};
use crate::photon::map::Neighbor;
use crate::sampling::Rng;
use crate::spectrum::sampled::{
    Sampled, WAVELENGTHS, Wavelengths, illuminant, reflectance, to_rgb,
};

impl Whitted<'_> {
    /// Radiance along a camera ray at four wavelengths drawn from `rng`, in linear sRGB.
    pub fn spectral_radiance(&self, ray: &Ray, rng: &mut Rng, scratch: &mut Vec<Neighbor>) -> Rgb {
        if self.scene.settings.no_radiance {
            return Rgb::ZERO;
        }
        let wavelengths = Wavelengths::sample(rng.next_f32());
        let value = self.trace_spectral(ray, 0, 1.0, wavelengths, scratch);
        sanitize(to_rgb(value, &wavelengths))
    }

    fn trace_spectral(
        &self,
        ray: &Ray,
        depth: u32,
        weight: f32,
        wavelengths: Wavelengths,
        scratch: &mut Vec<Neighbor>,
    ) -> Sampled {
        let scene = self.scene;
        let Some(shaded) = ClassicHit::of(scene, ray) else {
            return illuminant(scene.background, &wavelengths);
        };
        let (hit, m, entering) = (shaded.found.hit, &*shaded.classic, shaded.entering);
        let (normal, to_viewer) = (shaded.at.normal, shaded.at.to_viewer);
        let material = shaded.material;
        let colour = reflectance(m.color, &wavelengths);

        let mut value = self.local_spectral(hit.point, normal, to_viewer, m, colour, &wavelengths);
        if !m.is_transparent() {
            let object = shaded.found.object_index;
            let caustic =
                self.caustic_spectral(object, &shaded.at, m, colour, &wavelengths, scratch);
            value += caustic * scene.settings.caustic_scale;
        }

        if depth + 1 >= scene.settings.max_depth {
            return value;
        }
        if m.is_reflective() && weight * m.reflectivity > MIN_WEIGHT {
            let dir = reflect(ray.dir, normal);
            let r = Ray::spawn(hit.point, hit.normal, dir);
            let w = weight * m.reflectivity;
            value += self.trace_spectral(&r, depth + 1, w, wavelengths, scratch) * m.reflectivity;
        }
        if m.is_transparent() && weight * m.transparency > MIN_WEIGHT {
            let w = weight * m.transparency;
            let refracted = |index: f32, carried: Wavelengths, scratch: &mut Vec<Neighbor>| {
                let (n1, n2) = if entering { (1.0, index) } else { (index, 1.0) };
                let dir = refract(ray.dir, hit.normal, n1, n2)
                    .unwrap_or_else(|| reflect(ray.dir, normal));
                let r = Ray::spawn(hit.point, hit.normal, dir);
                self.trace_spectral(&r, depth + 1, w, carried, scratch) * m.transparency
            };
            match material.dispersion() {
                Some(d) if !wavelengths.hero_only => {
                    let mut split = [0.0f32; WAVELENGTHS];
                    for (j, v) in split.iter_mut().enumerate() {
                        let alone = wavelengths.only(j);
                        *v = refracted(d.eta(alone.hero()).max(1.0), alone, scratch).x;
                    }
                    value += Sampled::from_array(split);
                }
                // A branch of one wavelength: its own index, no further split.
                Some(d) => {
                    value += refracted(d.eta(wavelengths.hero()).max(1.0), wavelengths, scratch)
                }
                None => value += refracted(m.refractive_index, wavelengths, scratch),
            }
        }
        value
    }

    /// Ambient, diffuse and Phong light from every light, with shadows (see
    /// [`Whitted::radiance`]), at the wavelengths.
    fn local_spectral(
        &self,
        point: Vec3,
        normal: Vec3,
        to_viewer: Vec3,
        m: &ClassicMaterial,
        colour: Sampled,
        wavelengths: &Wavelengths,
    ) -> Sampled {
        let mut value = Sampled::ZERO;
        for light in &self.scene.lights {
            let Some(light) = light.classic_at(point) else {
                continue;
            };
            value += illuminant(light.ambient, wavelengths) * colour * m.ambient;
            let to_light = light.position - point;
            if normal.dot(to_light) <= 0.0 {
                continue;
            }
            let (shadow, dist) = Ray::spawn_to(point, normal, light.position);
            if self.scene.occluded(&shadow, dist) {
                continue;
            }
            let l = shadow.dir;
            let diffuse =
                illuminant(light.diffuse, wavelengths) * colour * (m.diffuse * normal.dot(l));
            let spec = m.phong(reflect(-l, normal).dot(to_viewer));
            value += diffuse + illuminant(light.specular, wavelengths) * (m.specular * spec);
        }
        value
    }

    /// The caustic term at a non-transparent surface point, at the wavelengths: the gathered
    /// light (in RGB, as the photon map keeps it) as an illuminant, its diffuse part times the
    /// surface's colour spectrum.
    fn caustic_spectral(
        &self,
        object_index: usize,
        at: &ShadingPoint,
        m: &ClassicMaterial,
        colour: Sampled,
        wavelengths: &Wavelengths,
        scratch: &mut Vec<Neighbor>,
    ) -> Sampled {
        if let Some(map) = self.illumination_map(object_index) {
            return colour * illuminant(map.irradiance(at.position), wavelengths) * m.diffuse;
        }
        let settings = &self.scene.settings;
        let (diffuse, phong) = seed_caustic_parts(
            self.caustics.map,
            at,
            m,
            settings.gather_count,
            settings.gather_radius,
            scratch,
        );
        colour * illuminant(diffuse, wavelengths) + illuminant(phong, wavelengths)
    }
}
