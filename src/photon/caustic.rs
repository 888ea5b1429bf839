//! One pass's caustic photons for progressive photon mapping: photons that reach a surface
//! storing photons through delta surfaces only (light → specular⁺ → diffuse or glossy), traced
//! afresh every pass with random numbers that depend only on (seed, pass, photon).
//!
//! A photon is followed only as long as it may still become a caustic photon, i.e. while every
//! scattering so far was by a delta lobe (Russian roulette on the largest channel of each
//! scattering's weight keeps it from running on forever): it is stored on every surface that stores photons it
//! meets after the first such scattering, and dropped as soon as a surface scatters it by a
//! diffuse or glossy lobe (what it lights next is indirect light, which the camera pass's path
//! tracer finds). So a pass costs about what its caustic paths cost. A surface with both kinds
//! of lobe (a plastic's coating over its diffuse base) both stores the photon and may pass it
//! on: the split is by the lobe each scattering used, as in the camera pass.

use super::Photon;
use super::aim::Targets;
use super::trace::{Emission, emission_for, emit, next_surface, photons_per_light, survives};
use crate::bsdf::{BsdfContext, SurfaceFrame, Uniforms};
use crate::color::Rgb;
use crate::geometry::Ray;
use crate::sampling::{Rng, hammersley, mix64};
use crate::scene::Scene;
use rayon::prelude::*;

/// Random-stream domain of the progressive caustic photons.
const DOMAIN: u64 = 11;

/// Photons traced per parallel work item; fixed, so results do not depend on the thread count.
const CHUNK: u64 = 4096;

/// What one caustic pass produced.
#[derive(Clone, Debug, Default)]
pub struct CausticPass {
    /// The stored caustic photons, in a fixed order.
    pub photons: Vec<Photon>,
    /// For each photon, the segments of its path from the light to where it is stored (2 for
    /// light → mirror → floor), so that a camera path can keep to the scene's `max_depth`.
    pub segments: Vec<u8>,
    /// Photons emitted by all lights.
    pub emitted: u64,
}

/// The emission of every light for caustic photons: aimed at the specular objects by
/// projection maps (one per point, spot or projector light; for area lights, worked out
/// afresh from each emission point; for lights at infinity, the parts of the scene's entry
/// disc in front of them), over all directions where aiming cannot help or `photon_aiming` is
/// off. `None` for a light at infinity in a scene with nothing bounded (it sends no photons).
pub fn emissions(scene: &Scene) -> Vec<Option<Emission>> {
    let targets = Targets::of(scene);
    let aim = scene.settings.photon_aiming;
    scene
        .lights
        .iter()
        .map(|light| emission_for(scene, light, aim, targets.as_ref()))
        .collect()
}

/// Traces pass `pass`'s `count` caustic photons (shared among the lights in proportion to
/// their flux), given the lights' [`emissions`].
pub fn trace_caustic_pass(
    scene: &Scene,
    emissions: &[Option<Emission>],
    pass: u32,
    count: u64,
) -> CausticPass {
    let counts = photons_per_light(scene, count);
    let seed = scene.settings.seed;
    let mut out = CausticPass::default();
    // Every light's chunks, concatenated once at the end into vectors of exactly their size:
    // grown push by push, the pass's vectors would hold up to twice the photons' bytes.
    let mut chunks_of_lights: Vec<Vec<(Vec<Photon>, Vec<u8>)>> = Vec::new();
    let mut first_index = 0u64;
    for (light_index, ((light, &count), emission)) in
        scene.lights.iter().zip(&counts).zip(emissions).enumerate()
    {
        let Some(emission) = emission else {
            continue;
        };
        if count == 0 {
            continue;
        }
        let stream = |i: u64| (u64::from(pass) << 40) ^ (first_index + i);
        // A fresh rotation of the stratified pattern per light and pass.
        let mut pattern_rng = Rng::for_item(
            seed,
            DOMAIN,
            mix64(light_index as u64 ^ u64::from(pass) << 20) ^ u64::MAX,
        );
        let offset = (pattern_rng.next_f32(), pattern_rng.next_f32());
        let chunks = count.div_ceil(CHUNK);
        let parts: Vec<(Vec<Photon>, Vec<u8>)> = (0..chunks)
            .into_par_iter()
            .map(|chunk| {
                let start = chunk * CHUNK;
                let end = (start + CHUNK).min(count);
                let mut photons = Vec::new();
                let mut segments = Vec::new();
                for i in start..end {
                    let mut rng = Rng::for_item(seed, DOMAIN, stream(i));
                    let sample = hammersley(i as u32, count as u32, offset);
                    let Some((ray, power)) = emit(scene, light, emission, count, sample, &mut rng)
                    else {
                        continue;
                    };
                    trace_caustic_photon(scene, ray, power, &mut rng, &mut |p, n| {
                        photons.push(p);
                        segments.push(n);
                    });
                }
                (photons, segments)
            })
            .collect();
        chunks_of_lights.push(parts);
        out.emitted += count;
        first_index += count;
    }
    let stored = chunks_of_lights
        .iter()
        .flatten()
        .map(|(p, _)| p.len())
        .sum();
    out.photons.reserve_exact(stored);
    out.segments.reserve_exact(stored);
    for (photons, segments) in chunks_of_lights.into_iter().flatten() {
        out.photons.extend(photons);
        out.segments.extend(segments);
    }
    out
}

/// Follows one photon through delta surfaces (importance transport, Russian roulette on the
/// sample weight) and stores it, with the number of segments of its path, where it first meets
/// a surface that stores photons, if it has bounced before.
pub fn trace_caustic_photon(
    scene: &Scene,
    mut ray: Ray,
    mut power: Rgb,
    rng: &mut Rng,
    store: &mut dyn FnMut(Photon, u8),
) {
    for bounce in 0..scene.settings.max_photon_bounces {
        let Some((found, material)) = next_surface(scene, &ray, &mut power) else {
            return;
        };
        let hit = found.hit;
        // Every earlier scattering was by a delta lobe: a caustic photon if there was one.
        if material.stores_photons() && bounce > 0 {
            let photon = Photon {
                position: hit.point,
                direction: ray.dir,
                power,
            };
            store(photon, (bounce + 1).min(255) as u8);
        }
        let wo_world = -ray.dir;
        let frame = SurfaceFrame::for_material(&hit, || found.surface(), wo_world, material);
        let wo = frame.to_local(wo_world);
        let u = Uniforms::draw(rng);
        let Some(sample) = material.sample(wo, u, frame.context(BsdfContext::IMPORTANCE)) else {
            return;
        };
        if !sample.is_delta() {
            // Scattered by a density lobe: whatever it lights next is not a caustic.
            return;
        }
        let dir = frame.to_world(sample.wi);
        if !frame.consistent(dir, sample.wi) {
            return;
        }
        // Russian roulette on the largest channel (as Mitsuba's): a tinted glass keeps its
        // photons, carrying less of the colours it absorbs, rather than losing most of them.
        let weight = sample.weight;
        let survival = weight.max_element().min(1.0);
        if !survives(&mut power, weight, survival, rng) {
            return;
        }
        ray = Ray::spawn(hit.point, hit.normal, dir);
    }
}
