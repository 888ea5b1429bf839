//! The photon pass: photons leave the lights, are reflected and refracted by specular surfaces,
//! and are stored where they land on a non-transparent surface after at least one specular
//! bounce (a caustic map, as in the seed).
//!
//! Energy bookkeeping, so that what is stored never exceeds what was emitted:
//! - at a transparent surface the photon is reflected with probability `reflectivity`,
//!   refracted with probability `transparency` (reflected instead under total internal
//!   reflection) and absorbed otherwise, keeping its energy when it survives (Russian roulette);
//! - at a non-transparent surface it leaves `1 − reflectivity` of its energy there (stored, if
//!   it has bounced before) and carries the rest on along the mirror direction.

use super::Photon;
use crate::color::{Rgb, luminance};
use crate::geometry::Ray;
use crate::material::Material;
use crate::optics::{reflect, refract};
use crate::sampling::{Rng, hammersley, mix64, uniform_sphere};
use crate::scene::Scene;
use rayon::prelude::*;

/// Random-stream domain of the photon pass.
const DOMAIN: u64 = 1;

/// Photons traced per parallel work item; fixed, so results do not depend on the thread count.
const CHUNK: u64 = 4096;

/// Energy below which a photon carrying on is not worth following.
const MIN_POWER: f32 = 1e-12;

/// What the photon pass produced.
#[derive(Clone, Debug, Default)]
pub struct PhotonPass {
    /// The stored photons.
    pub photons: Vec<Photon>,
    /// For each stored photon, the index of the object it landed on.
    pub objects: Vec<u32>,
    /// Photons emitted by all lights.
    pub emitted: u64,
    /// Energy emitted by all lights.
    pub emitted_energy: Rgb,
}

/// How many of `total` photons each light emits: in proportion to its energy, at least one
/// for any light that emits at all.
pub fn photons_per_light(scene: &Scene, total: u64) -> Vec<u64> {
    let weights: Vec<f64> = scene
        .lights
        .iter()
        .map(|l| luminance(l.photon_energy()).max(0.0) as f64)
        .collect();
    let sum: f64 = weights.iter().sum();
    if sum <= 0.0 || total == 0 {
        return vec![0; weights.len()];
    }
    weights
        .iter()
        .map(|w| {
            if *w > 0.0 {
                ((total as f64 * w / sum).round() as u64).max(1)
            } else {
                0
            }
        })
        .collect()
}

/// Traces `total` photons from the scene's lights. `on_chunk` is called with the number of
/// photons finished, for progress reporting.
pub fn trace_photons(scene: &Scene, total: u64, on_chunk: &(dyn Fn(u64) + Sync)) -> PhotonPass {
    let counts = photons_per_light(scene, total);
    let seed = scene.settings.seed;
    let mut pass = PhotonPass::default();
    let mut first_index = 0u64;
    for (light_index, (light, &count)) in scene.lights.iter().zip(&counts).enumerate() {
        if count == 0 {
            continue;
        }
        let energy = light.photon_energy();
        let power = energy / count as f32;
        let origin = light.position();
        // A random rotation of the stratified pattern per light and seed.
        let mut pattern_rng = Rng::for_item(seed, DOMAIN, mix64(light_index as u64) ^ u64::MAX);
        let offset = (pattern_rng.next_f32(), pattern_rng.next_f32());
        let chunks = count.div_ceil(CHUNK);
        let results: Vec<(Vec<Photon>, Vec<u32>)> = (0..chunks)
            .into_par_iter()
            .map(|chunk| {
                let start = chunk * CHUNK;
                let end = (start + CHUNK).min(count);
                let mut photons = Vec::new();
                let mut objects = Vec::new();
                for i in start..end {
                    let mut rng = Rng::for_item(seed, DOMAIN, first_index + i);
                    let (u, v) = hammersley(i as u32, count as u32, offset);
                    let ray = Ray::new(origin, uniform_sphere(u, v));
                    trace_one(scene, ray, power, &mut rng, &mut |photon, object| {
                        photons.push(photon);
                        objects.push(object);
                    });
                }
                on_chunk(end - start);
                (photons, objects)
            })
            .collect();
        for (photons, objects) in results {
            pass.photons.extend(photons);
            pass.objects.extend(objects);
        }
        pass.emitted += count;
        pass.emitted_energy += energy;
        first_index += count;
    }
    pass
}

/// Follows one photon through the scene, calling `store` for each deposit.
pub fn trace_one(
    scene: &Scene,
    mut ray: Ray,
    mut power: Rgb,
    rng: &mut Rng,
    store: &mut dyn FnMut(Photon, u32),
) {
    let max_bounces = scene.settings.max_photon_bounces;
    for specular_bounces in 0..max_bounces {
        let Some(found) = scene.intersect(&ray, f32::INFINITY) else {
            return;
        };
        let hit = found.hit;
        let Material::Classic(m) = scene.material_of(found.object);
        if !m.is_transparent() {
            let kept = power * (1.0 - m.reflectivity);
            if specular_bounces > 0 && kept.max_element() > 0.0 {
                store(
                    Photon {
                        position: hit.point,
                        direction: ray.dir,
                        power: kept,
                    },
                    found.object_index as u32,
                );
            }
            if !m.is_reflective() {
                return;
            }
            power *= m.reflectivity;
            if power.max_element() < MIN_POWER {
                return;
            }
            let dir = reflect(ray.dir, hit.normal);
            ray = Ray::spawn(hit.point, hit.normal, dir);
        } else {
            let sum = m.reflectivity + m.transparency;
            let scale = if sum > 1.0 { 1.0 / sum } else { 1.0 };
            let xi = rng.next_f32();
            let dir = if xi < m.reflectivity * scale {
                reflect(ray.dir, hit.normal)
            } else if xi < sum * scale {
                let entering = ray.dir.dot(hit.normal) < 0.0;
                let (n1, n2) = if entering {
                    (1.0, m.refractive_index)
                } else {
                    (m.refractive_index, 1.0)
                };
                refract(ray.dir, hit.normal, n1, n2).unwrap_or_else(|| reflect(ray.dir, hit.normal))
            } else {
                return;
            };
            ray = Ray::spawn(hit.point, hit.normal, dir);
        }
    }
}
