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
use super::fate::{ClassicFate, classic_fate};
use super::store::{EncodedChunk, PhotonStore, StoredPhotons};
use crate::bsdf::{BsdfContext, SurfaceFrame, Uniforms};
use crate::color::{Rgb, luminance};
use crate::geometry::{Ray, Vec3};
use crate::light::Light;
pub use crate::light::aim::Emission;
pub use crate::light::emission_for;
use crate::material::Material;
use crate::optics::{reflect, refract};
use crate::sampling::{Rng, hammersley, mix64};
use crate::scene::{Integrator, Scene, SceneHit};
use rayon::prelude::*;

/// Random-stream domain of the photon pass.
const DOMAIN: u64 = 1;

/// Photons traced per parallel work item; fixed, so results do not depend on the thread count.
const CHUNK: u64 = 4096;

/// Chunks traced in parallel before their photons are appended, in order, to the pass's
/// output: what bounds the photons held at full size (48 bytes) at once, whatever the count.
pub const CHUNKS_IN_FLIGHT: u64 = 64;

/// Energy below which a photon carrying on is not worth following.
pub(crate) const MIN_POWER: f32 = 1e-12;

/// What the photon pass produced.
#[derive(Clone, Debug, Default)]
pub struct PhotonPass {
    /// The caustic map's photons: landed on a diffuse surface after specular bounces only.
    pub photons: Vec<Photon>,
    /// For each caustic photon, the index of the object it landed on.
    pub objects: Vec<u32>,
    /// The global map's photons (physically based mode with the global map on): every landing
    /// on a diffuse surface, direct ones included, except those of caustic paths (light →
    /// specular⁺ → diffuse), which the caustic map holds.
    pub global: Vec<Photon>,
    /// Photons emitted by all lights.
    pub emitted: u64,
    /// Energy (flux) emitted by all lights.
    pub emitted_energy: Rgb,
}

/// Where a photon was deposited.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Deposit {
    /// Into the caustic map (and, in physically based mode, the global map too).
    Caustic,
    /// Into the global map only.
    Global,
}

/// The flux of every light, given the scene (area lights need their shape, lights at
/// infinity the scene's bounding sphere).
pub fn light_fluxes(scene: &Scene) -> Vec<Rgb> {
    scene.lights.iter().map(|l| l.flux(scene)).collect()
}

/// How many of `total` photons each light emits: in proportion to its flux, at least one
/// for any light that emits at all.
pub fn photons_per_light(scene: &Scene, total: u64) -> Vec<u64> {
    let weights: Vec<f64> = light_fluxes(scene)
        .iter()
        .map(|f| luminance(*f).max(0.0) as f64)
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

/// The ray and power of one of the `count` photons a light emits; `(u, v)` is the photon's
/// stratified sample, `rng` supplies any further dimensions. `None` if the light emits
/// nothing in that direction. The light samples the ray ([`Light::sample_emission`], under
/// the strategy `emission`); the photon carries its share of the light's flux.
#[inline]
pub(crate) fn emit(
    scene: &Scene,
    light: &Light,
    emission: &Emission,
    count: u64,
    u: (f32, f32),
    rng: &mut Rng,
) -> Option<(Ray, Rgb)> {
    let sample = light.sample_emission(scene, emission, u, rng)?;
    Some((sample.ray, sample.power(count)?))
}

/// Which map a pass fills.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PassKind {
    /// Caustic photons, aimed at specular objects when the scene allows it.
    Caustic,
    /// Global photons (physically based mode), over all directions.
    Global,
}

/// Traces the photon passes the scene asks for: `caustic_photons` for the caustic map (aimed at
/// the specular objects when `photon_aiming` is on), and, in physically based mode with the
/// global map on, `global_photons` from its settings over all directions for the global map.
/// `on_chunk` is called with the number of photons finished, for progress reporting.
///
/// The photons come back at full precision, for tests of their energy; a render takes them
/// compactly from [`trace_stored`].
pub fn trace_photons(
    scene: &Scene,
    caustic_photons: u64,
    on_chunk: &(dyn Fn(u64) + Sync),
) -> PhotonPass {
    let mut pass = PhotonPass::default();
    let emitted = trace_passes(
        scene,
        (caustic_photons, scene.settings.global_photons),
        on_chunk,
        |part| part,
        |part: PhotonPass| {
            pass.photons.extend(part.photons);
            pass.objects.extend(part.objects);
            pass.global.extend(part.global);
        },
    );
    pass.emitted = emitted;
    pass.emitted_energy = light_fluxes(scene).into_iter().sum();
    pass
}

/// What the photon pass of a render produced: the maps' photons in their compact form.
#[derive(Clone, Debug, Default)]
pub struct StoredPass {
    /// The caustic map's photons, with the object each landed on if the scene has an
    /// illumination map (see [`PhotonPass::photons`]).
    pub caustic: StoredPhotons,
    /// The global map's photons (see [`PhotonPass::global`]).
    pub global: StoredPhotons,
    /// Photons emitted by all lights.
    pub emitted: u64,
}

/// [`trace_photons`], storing the photons as each batch of chunks finishes in the maps' final
/// 20 bytes a photon ([`crate::photon::store`]): a pass of `n` stored photons peaks at 20·n
/// bytes plus the [`CHUNKS_IN_FLIGHT`] chunks being traced, where collecting them at full
/// size first took 48·n and more. The same photons as [`trace_photons`], in the same order.
pub fn trace_stored(
    scene: &Scene,
    caustic_photons: u64,
    on_chunk: &(dyn Fn(u64) + Sync),
) -> StoredPass {
    let objects = scene.objects.iter().any(|o| o.map_scale.is_some());
    let (mut caustic, mut global) = (PhotonStore::new(), PhotonStore::new());
    let emitted = trace_passes(
        scene,
        (caustic_photons, scene.settings.global_photons),
        on_chunk,
        |part| {
            (
                EncodedChunk::encode(&part.photons, objects.then_some(&part.objects[..])),
                EncodedChunk::encode(&part.global, None),
            )
        },
        |(c, g)| {
            caustic.append(c);
            global.append(g);
        },
    );
    StoredPass {
        caustic: caustic.finish(),
        global: global.finish(),
        emitted,
    }
}

/// Photons stored per photon emitted, in the caustic map and in the global map, measured by
/// tracing at most `pilot` photons of each pass the scene asks for (the same photons a render
/// of that many would trace): what the memory estimate ([`crate::memory`]) scales up.
pub fn stored_per_emitted(scene: &Scene, pilot: u64) -> StoredRatios {
    let settings = &scene.settings;
    let global = settings.integrator == Integrator::PhotonMapping && settings.global_map;
    let caustic_emitted = settings.photons.min(pilot);
    let global_emitted = if global {
        settings.global_photons.min(pilot)
    } else {
        0
    };
    let (mut caustic, mut global_stored) = (0u64, 0u64);
    trace_passes(
        scene,
        (caustic_emitted, global_emitted),
        &|_| {},
        |part| (part.photons.len() as u64, part.global.len() as u64),
        |(c, g)| {
            caustic += c;
            global_stored += g;
        },
    );
    let ratio = |stored: u64, emitted: u64| {
        if emitted == 0 {
            0.0
        } else {
            stored as f64 / emitted as f64
        }
    };
    StoredRatios {
        caustic: ratio(caustic, caustic_emitted),
        global: ratio(global_stored, global_emitted),
        exact: caustic_emitted == settings.photons
            && (!global || global_emitted == settings.global_photons),
    }
}

/// What [`stored_per_emitted`] measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StoredRatios {
    /// Caustic-map photons stored per caustic photon emitted.
    pub caustic: f64,
    /// Global-map photons stored per global photon emitted (0 without a global map).
    pub global: f64,
    /// Whether the pilot traced every photon the render will (so the ratios are exact).
    pub exact: bool,
}

/// Runs the caustic pass and, if the scene asks for it, the global one; each chunk's photons
/// go through `convert` on the thread that traced them, then to `append` in chunk order.
/// Returns the photons emitted.
fn trace_passes<C: Send>(
    scene: &Scene,
    (caustic_photons, global_photons): (u64, u64),
    on_chunk: &(dyn Fn(u64) + Sync),
    convert: impl Fn(PhotonPass) -> C + Sync,
    mut append: impl FnMut(C),
) -> u64 {
    let mut emitted = run_pass(
        scene,
        PassKind::Caustic,
        caustic_photons,
        on_chunk,
        &convert,
        &mut append,
    );
    let settings = &scene.settings;
    if settings.integrator == Integrator::PhotonMapping && settings.global_map {
        emitted += run_pass(
            scene,
            PassKind::Global,
            global_photons,
            on_chunk,
            &convert,
            &mut append,
        );
    }
    emitted
}

/// One pass of `total` photons shared among the lights, each chunk's photons converted and
/// appended in order; returns the photons emitted.
fn run_pass<C: Send>(
    scene: &Scene,
    kind: PassKind,
    total: u64,
    on_chunk: &(dyn Fn(u64) + Sync),
    convert: &(impl Fn(PhotonPass) -> C + Sync),
    append: &mut impl FnMut(C),
) -> u64 {
    let counts = photons_per_light(scene, total);
    let seed = scene.settings.seed;
    let physical = scene.settings.integrator == Integrator::PhotonMapping;
    let spectral = scene.settings.spectral;
    let domain = match kind {
        PassKind::Caustic => DOMAIN,
        PassKind::Global => DOMAIN + 100,
    };
    let mut first_index = 0u64;
    for (light_index, (light, &count)) in scene.lights.iter().zip(&counts).enumerate() {
        if count == 0 {
            continue;
        }
        // Caustic photons of point, spot and projector lights and of lights at infinity are
        // aimed at the specular objects; those of area lights, and global photons, are not.
        let aim = kind == PassKind::Caustic && scene.settings.photon_aiming;
        let emission = if light.is_infinite() || light.position().is_some() {
            emission_for(scene, light, aim, None)
        } else {
            Some(Emission::Everywhere)
        };
        let Some(emission) = emission else {
            continue;
        };
        // A random rotation of the stratified pattern per light and seed.
        let mut pattern_rng = Rng::for_item(seed, domain, mix64(light_index as u64) ^ u64::MAX);
        let offset = (pattern_rng.next_f32(), pattern_rng.next_f32());
        let chunks = count.div_ceil(CHUNK);
        let trace_chunk = |chunk: u64| {
            let start = chunk * CHUNK;
            let end = (start + CHUNK).min(count);
            let mut out = PhotonPass::default();
            for i in start..end {
                let mut rng = Rng::for_item(seed, domain, first_index + i);
                let sample = hammersley(i as u32, count as u32, offset);
                let Some((ray, power)) = emit(scene, light, &emission, count, sample, &mut rng)
                else {
                    continue;
                };
                let mut store = |photon: Photon, object: u32, deposit: Deposit| match kind {
                    PassKind::Caustic if deposit == Deposit::Caustic => {
                        out.photons.push(photon);
                        out.objects.push(object);
                    }
                    PassKind::Caustic => {}
                    // Caustic paths are the caustic map's, which holds them far more densely;
                    // the camera pass adds that map wherever it reads the global one.
                    PassKind::Global if deposit == Deposit::Global => out.global.push(photon),
                    PassKind::Global => {}
                };
                if physical {
                    trace_physical(scene, ray, power, &mut rng, &mut store);
                } else if spectral {
                    super::spectral::trace_one_spectral(
                        scene,
                        ray,
                        power,
                        &mut rng,
                        &mut |p, o| store(p, o, Deposit::Caustic),
                    );
                } else {
                    trace_one(scene, ray, power, &mut rng, &mut |p, o| {
                        store(p, o, Deposit::Caustic)
                    });
                }
            }
            on_chunk(end - start);
            convert(out)
        };
        for batch in (0..chunks).step_by(CHUNKS_IN_FLIGHT as usize) {
            let batch_end = (batch + CHUNKS_IN_FLIGHT).min(chunks);
            let results: Vec<C> = (batch..batch_end)
                .into_par_iter()
                .map(trace_chunk)
                .collect();
            results.into_iter().for_each(&mut *append);
        }
        first_index += count;
    }
    first_index
}

/// Follows one photon of the seed's classic model through the scene, calling `store` for
/// each deposit (see the module documentation for the energy bookkeeping).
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
        let cos = ray.dir.dot(hit.normal);
        let m = scene
            .material_of(found.object)
            .as_classic(cos.abs(), cos < 0.0);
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
            let dir = match classic_fate(&m, rng.next_f32()) {
                ClassicFate::Reflected => reflect(ray.dir, hit.normal),
                ClassicFate::Refracted => {
                    let entering = ray.dir.dot(hit.normal) < 0.0;
                    let (n1, n2) = if entering {
                        (1.0, m.refractive_index)
                    } else {
                        (m.refractive_index, 1.0)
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

/// Follows one photon with physically based scattering: at every surface it samples the
/// material's BSDF ([`crate::bsdf`], importance transport: photon power through a dielectric
/// is *not* scaled by η²) and survives with probability equal to the mean of the sample's
/// weight (Russian roulette), its power multiplied by weight / probability, so that the
/// expected power is exact and a surviving photon keeps roughly its power.
///
/// Deposits: on every surface that stores photons ([`crate::material::Material::stores_photons`])
/// into the global map; into the caustic map instead when every earlier scattering was by a
/// delta lobe and there was at least one.
pub fn trace_physical(
    scene: &Scene,
    mut ray: Ray,
    mut power: Rgb,
    rng: &mut Rng,
    store: &mut dyn FnMut(Photon, u32, Deposit),
) {
    let mut specular_only = true;
    for bounce in 0..scene.settings.max_photon_bounces {
        let Some((found, material)) = next_surface(scene, &ray, &mut power) else {
            return;
        };
        let hit = found.hit;
        if material.stores_photons() {
            let photon = Photon {
                position: hit.point,
                direction: ray.dir,
                power,
            };
            let deposit = if specular_only && bounce > 0 {
                Deposit::Caustic
            } else {
                Deposit::Global
            };
            store(photon, found.object_index as u32, deposit);
        }
        let wo_world = -ray.dir;
        let frame = SurfaceFrame::for_material(&hit, || found.surface(), wo_world, material);
        let wo = frame.to_local(wo_world);
        let u = Uniforms::draw(rng);
        let ctx = frame.context(BsdfContext::IMPORTANCE);
        let Some(sample) = material.sample(wo, u, ctx) else {
            return;
        };
        let dir = frame.to_world(sample.wi);
        if !frame.consistent(dir, sample.wi) || !frame.consistent(wo_world, wo) {
            return;
        }
        if !sample.is_delta() {
            specular_only = false;
        }
        let weight = sample.weight * shading_correction(&hit, wo_world, dir);
        let survival = mean(weight).min(1.0);
        if !survives(&mut power, weight, survival, rng) {
            return;
        }
        ray = Ray::spawn(hit.point, hit.normal, dir);
    }
}

/// Russian roulette after a scattering of `weight`: the photon goes on with probability
/// `survival` (at most 1), its `power` times `weight / survival` so that its expected power
/// is exact. False where it ends: by the roulette, or with too little power left to matter
/// ([`MIN_POWER`]).
pub(super) fn survives(power: &mut Rgb, weight: Rgb, survival: f32, rng: &mut Rng) -> bool {
    if survival <= 0.0 || rng.next_f32() >= survival {
        return false;
    }
    *power *= weight / survival;
    if power.max_element() < MIN_POWER {
        return false;
    }
    true
}

/// Where a photon on `ray` next meets a surface, and that surface's material (`None`: it left
/// the scene). A photon that got there through the inside of the object loses to Beer–Lambert
/// absorption what the material's interior takes over the distance.
pub(super) fn next_surface<'s>(
    scene: &'s Scene,
    ray: &Ray,
    power: &mut Rgb,
) -> Option<(SceneHit<'s>, &'s Material)> {
    let found = scene.intersect(ray, f32::INFINITY)?;
    let material = scene.material_of(found.object);
    if ray.dir.dot(found.hit.normal) > 0.0 {
        *power *= material.transmittance(found.hit.t);
    }
    Some((found, material))
}

/// The factor that makes importance transport with shading normals the adjoint of radiance
/// transport (Veach 1997, §5.3): `|wo·ns| |wi·ng| / (|wo·ng| |wi·ns|)`; 1 where the shading
/// normal is the geometric one.
#[inline]
pub(crate) fn shading_correction(hit: &crate::geometry::Hit, wo: Vec3, wi: Vec3) -> f32 {
    if hit.shading_normal == hit.normal {
        return 1.0;
    }
    let denominator = wo.dot(hit.normal).abs() * wi.dot(hit.shading_normal).abs();
    if denominator <= 0.0 {
        return 0.0;
    }
    wo.dot(hit.shading_normal).abs() * wi.dot(hit.normal).abs() / denominator
}

#[inline]
fn mean(c: Rgb) -> f32 {
    (c.x + c.y + c.z) * (1.0 / 3.0)
}
