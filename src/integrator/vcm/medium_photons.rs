//! The photons of the combined integrator in a scene with participating media: light paths
//! traced from the lights through media and delta (specular) surfaces, each ending where it
//! first scatters in a way a density can describe — in a medium (a **volume photon**) or on a
//! surface with a density lobe (a **surface photon**). Camera paths merge with them
//! (`vcm/medium_walk.rs`): volume photons within a ball of radius `r_v` around a scattering
//! in a medium, surface photons within a disc of radius `r` around a surface vertex.
//!
//! Photons leave the delta lights only (point, spot, projector, directional), and only those
//! that came through at least one delta scattering are kept: they carry the light that neither
//! of the camera paths' techniques can sample — next-event estimation cannot pass a delta
//! scattering, the path tracer cannot hit a delta light — a point light focused by glass into
//! fog (the **volumetric caustic**) or onto a floor. So merging needs no weight against them,
//! and a scene without delta lights traces no photons and renders as Mitsuba's `volpath`
//! does. (Photons of area lights and lights at infinity, weighed against the path tracer by
//! the power heuristic, were measured and not adopted: at the photon counts of a pass the
//! ball's radius is large, the weights hand the paths to merging, and its bias near a
//! medium's boundary darkened a white furnace inside glass by 3 % at 64 passes where the path
//! tracer alone is exact — docs/media.md.)
//!
//! A volume photon's power is the path's flux per unit of scattering coefficient: the
//! free-flight weight with the medium's `σs` at the point taken out, so that
//! `Σ f_p Φ / (4/3 π r_v³)` estimates the in-scattered radiance `∫ f_p L dω` a camera path's
//! weight (which holds its own `σs`) multiplies. The volume radius shrinks with the passes as
//! a three-dimensional density estimate's must (Knaus & Zwicker 2011: the kernel's volume, not
//! its area, falls as `i^(α−1)`), from a first radius fitted to the first pass's volume photons
//! ([`Vcm::pilot_volume_radius`]).

use super::grid::VertexGrid;
use super::walks::{material_or_crossing, trace_in_chunks};
use super::{DOMAIN_LIGHT, Vcm, positive, shading_correction};
use crate::bsdf::{BsdfContext, SurfaceFrame, Uniforms};
use crate::color::Rgb;
use crate::geometry::{Ray, Vec3};
use crate::material::Material;
use crate::sampling::Rng;
use crate::scene::Scene;

/// How many volume photons the first pass's volume radius takes in, where they are.
const NEIGHBOURS: usize = 8;

/// The most first-pass volume photons the volume radius is chosen from, and the most of them
/// it measures around.
const PILOT_POINTS: usize = 16_384;
const PILOT_QUERIES: usize = 256;

/// The most null surfaces a photon crosses without scattering (a guard against a ray caught
/// between coincident surfaces).
const MAX_CROSSINGS: u32 = 256;

/// A photon where its path first scattered with a density, after delta scatterings.
#[derive(Clone, Copy, Debug)]
pub struct MediumPhoton {
    /// Towards where the light came from (world, unit).
    pub towards_light: Vec3,
    /// The surface's geometric normal (zero for a volume photon).
    pub normal: Vec3,
    /// Flux weight (times the photon path count); for a volume photon, per unit of `σs`.
    pub power: Rgb,
    /// The medium a volume photon is in (unused for a surface photon).
    pub medium: u32,
    /// Segments from the light to the photon.
    pub segments: u32,
}

/// One pass's surface and volume photons, with their merging grids.
#[derive(Default)]
pub struct MediumPhotons {
    /// Per chunk of photon paths, the photons it found (kept from pass to pass).
    chunks: Vec<PhotonChunk>,
    /// Surface photons' positions and records, chunk by chunk.
    pub surface_points: Vec<Vec3>,
    pub surface: Vec<MediumPhoton>,
    /// Volume photons' positions and records, chunk by chunk.
    pub volume_points: Vec<Vec3>,
    pub volume: Vec<MediumPhoton>,
    /// The grid over `surface_points` at the pass's surface radius.
    pub surface_grid: Option<VertexGrid>,
    /// The grid over `volume_points` at the pass's volume radius.
    pub volume_grid: Option<VertexGrid>,
}

#[derive(Default)]
struct PhotonChunk {
    surface: Vec<(Vec3, MediumPhoton)>,
    volume: Vec<(Vec3, MediumPhoton)>,
}

impl MediumPhotons {
    /// The photons in the ball of the pass's volume radius around `p`, each with its squared
    /// distance.
    #[inline]
    pub fn for_each_volume(&self, p: Vec3, mut visit: impl FnMut(&MediumPhoton, f32)) {
        if let Some(grid) = &self.volume_grid {
            grid.for_each_within(&self.volume_points, p, |i, d2| visit(&self.volume[i], d2));
        }
    }

    /// The surface photons within the pass's surface radius of `p`, each with its squared
    /// distance.
    #[inline]
    pub fn for_each_surface(&self, p: Vec3, mut visit: impl FnMut(&MediumPhoton, f32)) {
        if let Some(grid) = &self.surface_grid {
            grid.for_each_within(&self.surface_points, p, |i, d2| visit(&self.surface[i], d2));
        }
    }

    /// How many photons the pass holds.
    pub fn len(&self) -> usize {
        self.surface.len() + self.volume.len()
    }

    /// The bytes the pass's photons and grids hold.
    pub fn bytes(&self) -> usize {
        let per_photon = size_of::<MediumPhoton>() + size_of::<Vec3>() * 2 + 4;
        self.len() * per_photon
            + 4 * (self.surface.len().next_power_of_two() + self.volume.len().next_power_of_two())
    }
}

/// The medium a ray leaving a light starts in: the side it comes from of the first surface it
/// meets that bounds a medium, or `outer` (the camera's) where it meets none.
pub fn medium_at_light(scene: &Scene, ray: &Ray, outer: Option<u32>) -> Option<u32> {
    let mut ray = *ray;
    for _ in 0..MAX_CROSSINGS {
        let Some(found) = scene.intersect(&ray, f32::INFINITY) else {
            return outer;
        };
        let media = found.object.media;
        if media.is_transition() {
            return if ray.dir.dot(found.hit.normal) < 0.0 {
                media.exterior
            } else {
                media.interior
            };
        }
        ray = Ray::spawn(found.hit.point, found.hit.normal, ray.dir);
    }
    outer
}

impl Vcm<'_> {
    /// The volume merging radius of pass `pass` (0-based): the first pass's
    /// (fitted to its volume photons), shrunk so that the ball's volume falls as the disc's
    /// area does.
    pub fn volume_radius(&self, pass: u32) -> f32 {
        let n = f64::from(pass) + 1.0;
        (f64::from(self.initial_volume_radius) * n.powf((f64::from(self.alpha) - 1.0) / 3.0)) as f32
    }

    /// The first pass's volume radius: the median distance from a volume photon of the first
    /// pass to its [`NEIGHBOURS`]-th nearest, so that a ball holds about that many photons
    /// where the photons are (a focused beam as much as a lit cloud); the surface radius where
    /// the pass has too few volume photons to tell.
    pub(super) fn pilot_volume_radius(&self) -> f32 {
        let mut photons = MediumPhotons::default();
        let radius = self.initial_radius;
        self.trace_medium_photons(0, (radius, radius), &mut photons);
        let points = &photons.volume_points;
        if points.len() <= NEIGHBOURS {
            return radius;
        }
        // A subset of at most PILOT_POINTS points stands for all: its k-th neighbour distance
        // is longer by the cube root of the thinning.
        let subset = &points[..points.len().min(PILOT_POINTS)];
        let thinning = subset.len() as f32 / points.len() as f32;
        let step = (subset.len() / PILOT_QUERIES).max(1);
        let mut distances: Vec<f32> = (subset.iter().step_by(step))
            .map(|q| {
                let mut nearest = [f32::INFINITY; NEIGHBOURS + 1];
                for p in subset {
                    let d2 = (*p - *q).length_squared();
                    if d2 < nearest[NEIGHBOURS] {
                        nearest[NEIGHBOURS] = d2;
                        nearest.sort_unstable_by(f32::total_cmp);
                    }
                }
                // nearest[0] is the query itself.
                nearest[NEIGHBOURS].sqrt()
            })
            .filter(|d| d.is_finite() && *d > 0.0)
            .collect();
        if distances.is_empty() {
            return radius;
        }
        distances.sort_unstable_by(f32::total_cmp);
        distances[distances.len() / 2] * thinning.cbrt()
    }

    /// Traces pass `pass`'s photon paths into `out` and builds its grids at the surface radius
    /// `radius` and the volume radius `volume_radius`.
    pub(super) fn trace_medium_photons(
        &self,
        pass: u32,
        (radius, volume_radius): (f32, f32),
        out: &mut MediumPhotons,
    ) {
        trace_in_chunks(&mut out.chunks, self.light_paths, |chunk, paths| {
            chunk.surface.clear();
            chunk.volume.clear();
            for k in paths {
                self.trace_medium_photon(pass, k, chunk);
            }
        });
        out.surface_points.clear();
        out.surface.clear();
        out.volume_points.clear();
        out.volume.clear();
        for chunk in &out.chunks {
            for &(p, photon) in &chunk.surface {
                out.surface_points.push(p);
                out.surface.push(photon);
            }
            for &(p, photon) in &chunk.volume {
                out.volume_points.push(p);
                out.volume.push(photon);
            }
        }
        out.surface_grid = Some(VertexGrid::build(&out.surface_points, radius));
        out.volume_grid = Some(VertexGrid::build(&out.volume_points, volume_radius));
    }

    /// Photon path `k` of pass `pass`: from its light through media and delta scatterings to
    /// its first scattering with a density, kept in `chunk` if a delta one came before.
    fn trace_medium_photon(&self, pass: u32, k: u64, chunk: &mut PhotonChunk) {
        let scene = self.scene;
        let mut rng = Rng::for_item(
            scene.settings.seed,
            DOMAIN_LIGHT,
            (u64::from(pass) + 1) << 40 ^ k,
        );
        let Some(light) = self.emitters.choose(rng.next_f32()) else {
            return;
        };
        let u = (rng.next_f32(), rng.next_f32());
        if !self.photon_lights[light] {
            return;
        }
        let Some(emitted) = self.emitters.emit(scene, light, u, &mut rng) else {
            return;
        };
        let mut medium = self.light_media[light];
        if emitted.infinite && medium.is_some() {
            // Light from infinity through an unbounded medium: none arrives, as next-event
            // estimation's transmittance over an infinite distance says.
            return;
        }
        let mut ray = emitted.ray;
        let mut beta = emitted.throughput;
        let mut segments = 1u32;
        let mut through_delta = false;
        let mut crossings = 0u32;
        while segments <= self.max_segments && crossings <= MAX_CROSSINGS {
            let found = scene.intersect(&ray, f32::INFINITY);
            let t_hit = found.as_ref().map_or(f32::INFINITY, |f| f.hit.t);
            if let Some(m) = medium {
                let current = &scene.media[m as usize];
                let flight = current.sample_distance(&ray, t_hit, &mut rng);
                if flight.scattered {
                    let p = ray.at(flight.distance);
                    if through_delta {
                        let power = per_scattering(beta * flight.weight, current.sigma_s_at(p));
                        if positive(power.max_element()) && power.is_finite() {
                            let photon = MediumPhoton {
                                towards_light: -ray.dir,
                                normal: Vec3::ZERO,
                                power,
                                medium: m,
                                segments,
                            };
                            chunk.volume.push((p, photon));
                        }
                    }
                    return;
                }
                beta *= flight.weight;
                if !positive(beta.max_element()) || !beta.is_finite() {
                    return;
                }
            }
            let Some(found) = found else {
                return;
            };
            let crossing = (&mut medium, &mut ray, &mut crossings);
            let Some(material) = material_or_crossing(scene, &found, crossing) else {
                continue;
            };
            let hit = found.hit;
            if ray.dir.dot(hit.normal) > 0.0 {
                beta *= material.transmittance(hit.t);
            }
            if material.stores_photons() {
                if through_delta {
                    let photon = MediumPhoton {
                        towards_light: -ray.dir,
                        normal: hit.normal,
                        power: beta,
                        medium: 0,
                        segments,
                    };
                    chunk.surface.push((hit.point, photon));
                }
                return;
            }
            let wo_world = -ray.dir;
            let frame = SurfaceFrame::for_material(&hit, || found.surface(), wo_world, material);
            let wo = frame.to_local(wo_world);
            let ctx = frame.context(BsdfContext::IMPORTANCE);
            let u = Uniforms::draw(&mut rng);
            let Some(sample) = material.sample(wo, u, ctx) else {
                return;
            };
            // A scattering with a density on a surface that stores no photons (a glossy
            // lobe): the camera paths find what comes after it.
            if !sample.is_delta() {
                return;
            }
            let dir = frame.to_world(sample.wi);
            if !frame.consistent(dir, sample.wi) || !frame.consistent(wo_world, wo) {
                return;
            }
            let mut weight = sample.weight * shading_correction(&hit, wo_world, dir);
            if segments >= scene.settings.rr_depth {
                let q = weight.max_element().min(0.95);
                if !positive(q) || rng.next_f32() >= q {
                    return;
                }
                weight /= q;
            }
            beta *= weight;
            if !positive(beta.max_element()) || !beta.is_finite() {
                return;
            }
            through_delta = true;
            segments += 1;
            medium = found.object.media.after(medium, dir, hit.normal);
            ray = Ray::spawn(hit.point, hit.normal, dir);
        }
    }
}

/// `weight / sigma_s` per channel, zero where the medium does not scatter that channel.
#[inline]
fn per_scattering(weight: Rgb, sigma_s: Rgb) -> Rgb {
    let channel = |w: f32, s: f32| if s > 0.0 { w / s } else { 0.0 };
    Rgb::new(
        channel(weight.x, sigma_s.x),
        channel(weight.y, sigma_s.y),
        channel(weight.z, sigma_s.z),
    )
}

impl Vcm<'_> {
    /// The medium each light of the scene sends its light into (see [`medium_at_light`]),
    /// from one ray of its own emission.
    pub(super) fn media_of_lights(&self) -> Vec<Option<u32>> {
        let scene = self.scene;
        let mut rng = Rng::for_item(scene.settings.seed, DOMAIN_LIGHT, u64::MAX);
        (0..scene.lights.len())
            .map(
                |k| match self.emitters.emit(scene, k, (0.5, 0.5), &mut rng) {
                    Some(e) => medium_at_light(scene, &e.ray, scene.camera_medium),
                    None => scene.camera_medium,
                },
            )
            .collect()
    }
}

/// What a surface vertex of a camera path merges with: its material, shading frame, the
/// direction back along the path (local) and the geometric normal.
pub(super) type SurfaceAt<'s> = (&'s Material, &'s SurfaceFrame, Vec3, Vec3);

impl Vcm<'_> {
    /// Merging at a camera path's scattering at `p` in medium `m`, which it reached along
    /// `d_in` after `segments` segments with weight `beta` (its `σs` included): the volume
    /// photons in the ball of radius `r_v`, added to the caustic component.
    pub(super) fn merge_in_volume(
        &self,
        out: &mut crate::integrator::progressive::PathSample,
        photons: &MediumPhotons,
        (p, d_in, m): (Vec3, Vec3, u32),
        segments: u32,
        beta: Rgb,
    ) {
        let phase = self.scene.media[m as usize].phase();
        let inner2 = self.volume_radius2 * 0.5;
        let mut sum = Rgb::ZERO;
        let mut contrast = Rgb::ZERO;
        photons.for_each_volume(p, |photon, d2| {
            if photon.medium != m || photon.segments + segments > self.max_segments {
                return;
            }
            let value = photon.power * phase.eval(d_in, photon.towards_light);
            sum += value;
            // The same photon in the estimate at r_v/√2, whose ball is 2^(3/2) times smaller.
            contrast += if d2 <= inner2 {
                value * (1.0 - INNER_BALL_GAIN)
            } else {
                value
            };
        });
        let scale = beta * (1.0 / (self.merge_volume * self.light_paths as f64) as f32);
        out.caustic += sum * scale;
        out.radius_contrast += contrast * scale;
    }

    /// Merging at a camera path's surface vertex at `p` (see [`SurfaceAt`]), `segments` from
    /// the camera, with weight `beta`: the surface photons within the radius `r`.
    pub(super) fn merge_on_surface(
        &self,
        out: &mut crate::integrator::progressive::PathSample,
        photons: &MediumPhotons,
        p: Vec3,
        (material, frame, wo, normal): SurfaceAt<'_>,
        segments: u32,
        beta: Rgb,
    ) {
        let ctx = frame.context(BsdfContext::RADIANCE);
        let inner2 = self.merge_radius2 * 0.5;
        let mut sum = Rgb::ZERO;
        let mut contrast = Rgb::ZERO;
        photons.for_each_surface(p, |photon, d2| {
            if photon.segments + segments > self.max_segments || photon.normal.dot(normal) <= 0.0 {
                return;
            }
            let wi = frame.to_local(photon.towards_light);
            if !frame.consistent(photon.towards_light, wi) {
                return;
            }
            let value = material.eval(wo, wi, ctx) * photon.power;
            sum += value;
            // The same photon in the estimate at r/√2, whose kernel is twice as tall.
            contrast += if d2 <= inner2 { -value } else { value };
        });
        let scale = beta * (1.0 / (self.merge_area * self.light_paths as f64) as f32);
        out.caustic += sum * scale;
        out.radius_contrast += contrast * scale;
    }
}

/// How much taller the ball of radius `r/√2` is than the ball of radius `r`: `2^(3/2)`.
const INNER_BALL_GAIN: f32 = std::f32::consts::SQRT_2 * 2.0;
