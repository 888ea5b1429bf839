//! The consistent physically based camera pass: path tracing plus a progressive caustic photon
//! map, in passes that are independent of each other.
//!
//! # How the light is split
//!
//! Every light path is counted exactly once. A BSDF's lobes are of two kinds: delta lobes
//! (smooth glass and mirrors, a mask's transparent part) scatter into a single direction, the
//! others (diffuse, glossy) have a density; surfaces with a density part **store** photons
//! ([`Material::stores_photons`]). Expand each path's contribution over the lobes its
//! scatterings use. Read from the light, a path `L → δ⁺ → X → …` whose first density-lobe
//! scattering is at `X`, after at least one delta one, is a *caustic path at X*: it comes from
//! the caustic map at `X` (photons are stored wherever they meet a storing surface while all
//! their scatterings were delta ones). All others come from the path tracer:
//! - at every storing vertex, next-event estimation towards each light through its density
//!   lobes (shadow rays; multiple importance sampling with the BSDF's sampling for area lights,
//!   power heuristic);
//! - emitters hit by BSDF sampling — area lights, and the lights at infinity (environment,
//!   constant) that a ray leaving the scene sees — count fully while the camera path has made
//!   no density-lobe scattering (the camera sees the light directly or through glass),
//!   weighted against next-event estimation when the last scattering was a density one, and
//!   **not at all** when a delta scattering lies between the last density one and the emitter
//!   — those are caustic paths, which the caustic map at that density vertex already holds
//!   (the photons of lights at infinity enter through a disc covering the scene, aimed at its
//!   specular objects: [`crate::photon::aim::EntryDisc`]). Directional, point, spot and
//!   projector lights are delta lights: next-event estimation alone finds them.
//!
//! So caustics seen in a mirror or through glass (light → specular → diffuse → specular →
//! camera) are rendered: the camera path passes the mirror, reaches the diffuse point and reads
//! the caustic map there.
//!
//! # Progressive caustic map
//!
//! Pass `i` (0-based; `n = i + 1`) traces a fresh batch of caustic photons (aimed at the
//! specular objects by projection maps, [`crate::photon::caustic`]) and estimates with the
//! radius `r_n² = r_1² · n^(α−1)` (Knaus and Zwicker 2011, "Progressive photon mapping: a
//! probabilistic approach"): each pass is an independent estimate whose bias shrinks as `r_n²`
//! and whose variance grows as `1/r_n²`, and the mean of `N` passes converges to the exact
//! image as both vanish, for `0 < α < 1` (2/3 by default). The estimate at a storing point `x`
//! seen from `wo` is `Σ f(wo, wi_p) Φ_p K(|x − x_p|)` over the pass's photons within `r_n`,
//! with Simpson's kernel `K = 3/(π r²)(1 − d²/r²)²` and photons arriving from behind the
//! surface rejected.
//!
//! The first radius `r_1`, unless the scene sets `initial_radius`, is chosen from the scene:
//! a pilot batch of caustic photons (as many as a pass traces, from its own random stream) is
//! traced, and `r_1` is the larger of the median over those photons of the distance to their
//! [`PILOT_NEIGHBOURS`]th nearest neighbour — so a caustic's typical point gathers about that
//! many photons in the first pass — and [`FOOTPRINT_FRACTION`] of the median width of the
//! pixels that see them: below that, a kernel resolves nothing the image can show and only adds
//! noise (on the physically based seed scene, 16 passes: 8.5 % relative RMSE at 0.5 pixel,
//! 10.1 % at 0.35, 13.9 % at 0.25, and 10.6 % at 1 pixel, 22 % at 2, where the rim's bias takes
//! over). It depends only on the scene and its settings, never on the pass, so passes stay
//! independent. Without caustic photons it falls back to a thousandth of the scene's size (the
//! caustic map is empty then anyway).
//!
//! # Passes
//!
//! A pass's random numbers depend only on `(seed, pass, pixel or photon index)`: its camera
//! samples come from a generator seeded by the pass and pixel, placed in the pixel by the
//! pass's point of a Halton sequence (bases 2 and 3) rotated per pixel and per replicate (pass
//! `i` is point `i / 2` of replicate 0 or 1: two independently randomised stratifications,
//! so that the spread between them estimates the error honestly, [`super::passes`]), so any
//! number of passes stratifies each pixel, and spread around it by the scene's reconstruction filter through
//! filter importance sampling ([`FilterSampler`]), so that each pass is already a filtered
//! estimate of its pixels. The image after `N` passes is the mean of the `N` pass images.

use crate::bsdf::{BsdfContext, SurfaceFrame};
use crate::color::{Rgb, sanitize};
use crate::film::LayerKind;
use crate::filter::FilterSampler;
use crate::geometry::{Ray, Vec3};
use crate::light::AreaLight;
use crate::material::Material;
use crate::photon::caustic::{emissions, trace_caustic_pass};
use crate::photon::estimate::simpson_kernel;
use crate::photon::grid::PhotonGrid;
use crate::photon::map::PhotonMap;
use crate::photon::trace::Emission;
use crate::sampling::Rng;
use crate::scene::Scene;
use crate::texture::TexPoint;
use rayon::prelude::*;

mod passes;
mod tiles;
pub(crate) use passes::one_sample_pass;
pub use passes::{PassOutput, ProgressivePasses, RenderTotals, render, render_all};
pub(crate) use tiles::{assemble, render_tiles, tile_sums};

/// Random-stream domain of the camera samples.
const DOMAIN_PIXELS: u64 = 12;

/// The pass index the pilot photons of the automatic first radius are traced with: outside
/// the range of real passes, so their random numbers are their own.
const PILOT_PASS: u32 = u32::MAX;

/// Neighbours the first pass's radius should gather around a typical caustic photon.
pub const PILOT_NEIGHBOURS: usize = 32;

/// Pilot photons whose neighbour distance is measured (at most).
const PILOT_QUERIES: usize = 4096;

/// The first radius is at least this fraction of the width of a pixel where the caustic
/// photons land: a smaller kernel resolves nothing the pixels can show, and only adds noise.
pub const FOOTPRINT_FRACTION: f32 = 0.5;

/// What one camera sample sees, split into the components a compositor wants (they sum to the
/// beauty image), plus the first surface's attributes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PathSample {
    /// Emitters (and the background) seen directly or through delta surfaces only.
    pub emission: Rgb,
    /// Light from the lights at the first storing surface, when the camera sees it directly.
    pub direct: Rgb,
    /// Everything the caustic map contributes, at any vertex.
    pub caustic: Rgb,
    /// Light arriving after the first storing surface (its indirect light), caustic map aside.
    pub indirect: Rgb,
    /// Light at the first storing surface when the camera sees it through delta surfaces
    /// (mirrored or refracted), caustic map aside.
    pub specular: Rgb,
    /// Light the camera path found after its first non-delta scattering was in a
    /// participating medium (the combined integrator's volumetric paths; merging aside).
    pub volume: Rgb,
    /// The diffuse albedo of the first storing surface (seen through delta surfaces).
    pub albedo: Rgb,
    /// Shading normal at the first hit (zero if the ray escapes).
    pub normal: Vec3,
    /// Distance to the first hit (zero if the ray escapes).
    pub depth: f32,
    /// The first hit point (zero if the ray escapes).
    pub position: Vec3,
    /// What merging added, less what the same light vertices add at a radius smaller by
    /// √2 (signed, and not part of the beauty value): twice its expectation is the bias the
    /// merging radius gives this sample, for a bias growing as the radius squared (see "The
    /// error estimate" in [`crate::integrator::passes`]).
    pub radius_contrast: Rgb,
}

impl PathSample {
    /// The first hit's attributes, written whatever `max_depth` allows the path to do there:
    /// its normal, distance and position, and its albedo when it is a storing surface.
    pub(crate) fn record_first_hit(&mut self, hit: &crate::geometry::Hit, material: &Material) {
        self.normal = hit.shading_normal;
        self.depth = hit.t;
        self.position = hit.point;
        if material.stores_photons() {
            self.albedo = material.diffuse_albedo();
        }
    }

    /// The beauty value: the sum of the light components.
    #[inline]
    pub fn beauty(&self) -> Rgb {
        self.emission + self.direct + self.caustic + self.indirect + self.specular + self.volume
    }

    /// The value of an RGB layer (zero for depth and variance, which are not colours of a
    /// sample).
    pub fn layer(&self, kind: LayerKind) -> Rgb {
        match kind {
            LayerKind::Direct => self.direct,
            LayerKind::Caustic => self.caustic,
            LayerKind::Indirect => self.indirect,
            LayerKind::Specular => self.specular,
            LayerKind::Volume => self.volume,
            LayerKind::Emission => self.emission,
            LayerKind::Albedo => self.albedo,
            LayerKind::Normal => self.normal,
            LayerKind::Position => self.position,
            LayerKind::Depth | LayerKind::Variance => Rgb::ZERO,
        }
    }
}

/// Which component a contribution goes to, by what the camera path has met so far.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Stage {
    /// Only delta surfaces so far (or none).
    Specular { through: bool },
    /// At or past the first storing surface; `seen_through` says whether the camera saw it
    /// through delta surfaces.
    Stored { first: bool, seen_through: bool },
}

impl Stage {
    /// The stage after a storing vertex: the first one, or one past it.
    pub(crate) fn stored(self) -> Self {
        match self {
            Stage::Specular { through } => Stage::Stored {
                first: true,
                seen_through: through,
            },
            Stage::Stored { seen_through, .. } => Stage::Stored {
                first: false,
                seen_through,
            },
        }
    }
}

impl PathSample {
    /// Adds light found by next-event estimation or an emitter hit at a storing vertex.
    #[inline]
    fn add_surface(&mut self, stage: Stage, value: Rgb) {
        match stage {
            Stage::Stored {
                first: true,
                seen_through: false,
            } => self.direct += value,
            Stage::Stored {
                first: true,
                seen_through: true,
            } => self.specular += value,
            _ => self.indirect += value,
        }
    }
}

/// Where on its way a camera path reached an emitter: what [`Progressive::add_emitted`] needs
/// to tell whose the light is.
#[derive(Clone, Copy, Debug)]
struct Reached {
    /// Segments before the one that reached it.
    depth: u32,
    /// Delta scatterings since the last density-lobe one (`None`: none of those yet).
    since_store: Option<u32>,
    stage: Stage,
    /// The BSDF density of the segment's direction (0 for a delta one).
    last_pdf: f32,
}

/// The progressive integrator for one scene: what stays the same from pass to pass.
pub struct Progressive<'a> {
    scene: &'a Scene,
    emissions: Vec<Option<Emission>>,
    initial_radius: f32,
    alpha: f32,
    photons_per_pass: u64,
    /// The longest path, in segments from the camera to the light.
    max_segments: u32,
    caustic_map: bool,
    /// Where in and around its pixel a camera sample goes, and its weight.
    filter: FilterSampler,
    /// Whether emitters (and the background) seen directly are left out.
    hide_emitters: bool,
    /// The lights a ray that leaves the scene sees (environment, constant).
    seen_at_infinity: Vec<usize>,
    /// The render layers to produce besides the image.
    layers: Vec<LayerKind>,
}

/// Caustic photons a pass of `scene` emits: its `photons_per_pass`, else one a pixel; none
/// without a caustic map.
pub fn photons_per_pass(scene: &Scene) -> u64 {
    let settings = &scene.settings;
    // No camera path gathers from the map when it ends at its first hit (`max_depth` 0: only
    // the emitters seen directly) or sees nothing at all.
    if !settings.caustic_map || settings.max_depth == 0 || settings.no_radiance {
        return 0;
    }
    let pixels = u64::from(scene.camera.width) * u64::from(scene.camera.height);
    settings.photons_per_pass.unwrap_or(pixels)
}

impl<'a> Progressive<'a> {
    /// Prepares the passes: the lights' emission and the first radius.
    pub fn new(scene: &'a Scene) -> Self {
        let settings = &scene.settings;
        let emissions = emissions(scene);
        // `max_depth` counts scatterings, so a path has at most one segment more (Mitsuba's
        // `max_depth`, which counts segments, is read as one less).
        let max_segments = if settings.no_radiance {
            // No segment at all: nothing reaches the camera.
            0
        } else if settings.max_depth >= super::MAX_DEPTH {
            u32::MAX
        } else {
            settings.max_depth + 1
        };
        let mut progressive = Self {
            scene,
            emissions,
            initial_radius: 1.0,
            alpha: settings.radius_alpha,
            photons_per_pass: photons_per_pass(scene),
            max_segments,
            caustic_map: settings.caustic_map,
            filter: FilterSampler::new(settings.filter),
            hide_emitters: settings.hide_emitters,
            seen_at_infinity: (scene.lights.iter().enumerate())
                .filter(|(_, l)| l.is_seen_at_infinity())
                .map(|(k, _)| k)
                .collect(),
            layers: settings.layers.clone(),
        };
        progressive.initial_radius = settings
            .initial_radius
            .unwrap_or_else(|| progressive.automatic_radius());
        progressive
    }

    /// The first pass's radius from a pilot batch of photons (see the module documentation).
    fn automatic_radius(&self) -> f32 {
        let scene = self.scene;
        let bounds = scene.bounds();
        let fallback = if bounds.is_empty() {
            1e-3
        } else {
            1e-3 * bounds.extent().length().max(1e-6)
        };
        let pilot = trace_caustic_pass(scene, &self.emissions, PILOT_PASS, self.photons_per_pass);
        if pilot.photons.len() <= PILOT_NEIGHBOURS {
            return fallback;
        }
        let queries: Vec<Vec3> = {
            let step = (pilot.photons.len() / PILOT_QUERIES).max(1);
            pilot
                .photons
                .iter()
                .step_by(step)
                .map(|p| p.position)
                .collect()
        };
        let rays = scene.camera.rays();
        let mut footprints: Vec<f32> = queries
            .iter()
            .filter_map(|&q| pixel_footprint(&rays, q))
            .collect();
        let map = PhotonMap::build(pilot.photons);
        let mut distances: Vec<f32> = queries
            .par_iter()
            .map_init(Vec::new, |scratch, &q| {
                // The query photon itself is its own nearest neighbour.
                map.k_nearest_unordered(q, PILOT_NEIGHBOURS + 1, f32::INFINITY, scratch);
                scratch
                    .iter()
                    .fold(0.0f32, |m, n| m.max(n.distance_squared))
                    .sqrt()
            })
            .filter(|d| d.is_finite() && *d > 0.0)
            .collect();
        let median = |v: &mut Vec<f32>| {
            v.sort_by(f32::total_cmp);
            v.get(v.len() / 2).copied()
        };
        let neighbours = median(&mut distances).unwrap_or(fallback);
        let footprint = median(&mut footprints).unwrap_or(0.0);
        neighbours.max(FOOTPRINT_FRACTION * footprint)
    }

    /// The caustic radius of pass `pass` (0-based).
    pub fn radius(&self, pass: u32) -> f32 {
        pass_radius(self.initial_radius, self.alpha, pass)
    }

    /// The first pass's radius.
    pub fn initial_radius(&self) -> f32 {
        self.initial_radius
    }

    /// Caustic photons emitted per pass.
    pub fn photons_per_pass(&self) -> u64 {
        self.photons_per_pass
    }

    /// One camera path.
    pub fn trace(&self, ray: &Ray, grid: &PhotonGrid, rng: &mut Rng) -> PathSample {
        let scene = self.scene;
        let settings = &scene.settings;
        let max_depth = self.max_segments;
        let mut out = PathSample::default();
        let mut ray = *ray;
        let mut beta = Rgb::ONE;
        // Radiance scale from refraction so far, so that Russian roulette sees the path's
        // true weight (pbrt's `etaScale`).
        let mut eta_scale = 1.0f32;
        let mut stage = Stage::Specular { through: false };
        // Delta scatterings since the last density-lobe one (`None`: none of those yet).
        let mut since_store: Option<u32> = None;
        // The BSDF density of the last sampled direction (0 for a delta one) and where it left.
        let mut last_pdf = 0.0f32;
        let mut last_point = ray.origin;
        // Segments of the camera path so far (the next hit ends segment `depth + 1`).
        let mut depth = 0u32;
        loop {
            let Some(found) = scene.intersect(&ray, f32::INFINITY) else {
                let at = Reached {
                    depth,
                    since_store,
                    stage,
                    last_pdf,
                };
                self.add_escaped(&mut out, &ray, at, beta);
                break;
            };
            let hit = found.hit;
            let material = scene.material_of(found.object);
            let front = ray.dir.dot(hit.normal) < 0.0;
            if depth == 0 {
                out.record_first_hit(&hit, material);
            }
            if !front {
                // The ray travelled inside this object: Beer–Lambert absorption.
                beta *= material.transmittance(hit.t);
            }
            if front && let Some(emitted) = &found.object.emission {
                let emitted =
                    emitted.eval_with(|| TexPoint::new(found.surface().uv, found.hit.prim));
                let at = Reached {
                    depth,
                    since_store,
                    stage,
                    last_pdf,
                };
                self.add_emitted(&mut out, at, beta * emitted, || {
                    AreaLight::pdf_li(
                        &scene.objects[found.object_index].shape,
                        last_point,
                        hit.point,
                        hit.normal,
                    )
                });
            }
            depth += 1;
            if depth >= max_depth {
                break;
            }
            let wo_world = -ray.dir;
            let frame = SurfaceFrame::for_material(&hit, || found.surface(), wo_world, material);
            let wo = frame.to_local(wo_world);
            let stores = material.stores_photons();
            if stores {
                stage = stage.stored();
                if since_store.is_none() {
                    out.albedo = material.diffuse_albedo();
                }
                // Light from the lights, next-event estimated (its segment makes the path
                // `depth + 1` long, within `max_depth` since `depth < max_depth` here).
                let direct = self.next_event(&hit, &frame, wo, material, rng);
                out.add_surface(stage, beta * direct);
                // Caustic paths ending here.
                let (caustic, contrast) = self.caustic(grid, &hit, &frame, wo, material, depth);
                out.caustic += beta * caustic;
                out.radius_contrast += beta * contrast;
            }

            let ctx = frame.context(BsdfContext::RADIANCE);
            let Some((sample, dir)) = frame.sample(material, wo, ctx, rng) else {
                break;
            };
            beta *= sample.weight;
            if sample.lobe.contains(crate::bsdf::Lobes::TRANSMISSION) {
                eta_scale *= sample.eta * sample.eta;
            }
            if sample.is_delta() {
                last_pdf = 0.0;
                if let Some(k) = since_store.as_mut() {
                    *k += 1;
                }
            } else {
                last_pdf = sample.pdf;
                since_store = Some(0);
            }
            last_point = hit.point;
            if !stores && let Stage::Specular { .. } = stage {
                stage = Stage::Specular { through: true };
            }
            if beta.max_element() <= 0.0 || !beta.is_finite() {
                break;
            }
            // Russian roulette, as Mitsuba's path tracer: from `rr_depth` on, continue with
            // probability min(max(β·η²), 0.95).
            if depth >= settings.rr_depth {
                let q = (beta * eta_scale).max_element().min(0.95);
                if rng.next_f32() >= q {
                    break;
                }
                beta /= q;
            }
            ray = Ray::spawn(hit.point, hit.normal, dir);
        }
        sanitize_sample(&mut out);
        out
    }

    /// Light a camera path that leaves the scene sees, `beta` its weight: the background
    /// (only while the path has made no density-lobe scattering, and not seen directly when
    /// emitters are hidden), and each light at infinity the ray leaves toward, weighed against
    /// its own next-event estimation as an area light is.
    fn add_escaped(&self, out: &mut PathSample, ray: &Ray, at: Reached, beta: Rgb) {
        let scene = self.scene;
        if at.depth >= self.max_segments {
            // The segment that left the scene is past `max_depth` (only with `no_radiance`).
            return;
        }
        if at.since_store.is_none() && !(at.depth == 0 && self.hide_emitters) {
            out.emission += beta * scene.background;
        }
        for &k in &self.seen_at_infinity {
            let light = &scene.lights[k];
            let radiance = light.radiance_at_infinity(ray.dir);
            if radiance.max_element() > 0.0 {
                self.add_emitted(out, at, beta * radiance, || light.pdf_li_direction(ray.dir));
            }
        }
    }

    /// Light from an emitter the camera path has reached (an area light it hit, or a light
    /// at infinity a ray left toward), `value` the emitted radiance times the path's weight:
    /// counted fully while the path has made no density-lobe scattering (unless the camera
    /// sees the emitter directly and emitters are hidden), weighed against next-event
    /// estimation (whose density `light_pdf` gives) after a density-lobe one, and not at all
    /// after a delta scattering that follows a density one — a caustic path, the caustic
    /// map's.
    #[inline]
    fn add_emitted(
        &self,
        out: &mut PathSample,
        at: Reached,
        value: Rgb,
        light_pdf: impl FnOnce() -> f32,
    ) {
        if at.depth >= self.max_segments {
            // The segment that reached it is past `max_depth` (only with `no_radiance`).
            return;
        }
        match at.since_store {
            None if at.depth == 0 && self.hide_emitters => {}
            None => out.emission += value,
            Some(0) => {
                let weight = if at.last_pdf > 0.0 {
                    power_heuristic(at.last_pdf, light_pdf())
                } else {
                    1.0
                };
                out.add_surface(at.stage, value * weight);
            }
            // A delta surface lies between the last storing vertex and the emitter:
            // a caustic path, the caustic map's.
            Some(_) if self.caustic_map => {}
            Some(_) => out.add_surface(at.stage, value),
        }
    }

    /// Next-event estimation at a storing vertex: one sample per light, weighed against BSDF
    /// sampling for lights with a density (area lights, the environment).
    fn next_event(
        &self,
        hit: &crate::geometry::Hit,
        frame: &SurfaceFrame,
        wo: Vec3,
        material: &Material,
        rng: &mut Rng,
    ) -> Rgb {
        let scene = self.scene;
        let mut sum = Rgb::ZERO;
        for light in &scene.lights {
            let u = (rng.next_f32(), rng.next_f32());
            let Some(ls) = light.sample_li(scene, hit.point, u) else {
                continue;
            };
            let wi = frame.to_local(ls.wi);
            if !frame.consistent(ls.wi, wi) {
                continue;
            }
            let f = material.eval(wo, wi, frame.context(BsdfContext::RADIANCE));
            if f.max_element() <= 0.0 {
                continue;
            }
            let (shadow, dist) = ls.shadow_ray(hit.point, hit.normal);
            if scene.occluded(&shadow, dist) {
                continue;
            }
            let weight = if ls.pdf > 0.0 {
                power_heuristic(
                    ls.pdf,
                    material.pdf(wo, wi, frame.context(BsdfContext::RADIANCE)),
                )
            } else {
                1.0
            };
            sum += f * ls.contribution * (wi.z.abs() * weight);
        }
        sum
    }

    /// The caustic map's estimate at a storing vertex reached after `camera_segments` segments,
    /// and its radius contrast: the estimate less the same photons' at the radius `r/√2`
    /// ([`PathSample::radius_contrast`]).
    fn caustic(
        &self,
        grid: &PhotonGrid,
        hit: &crate::geometry::Hit,
        frame: &SurfaceFrame,
        wo: Vec3,
        material: &Material,
        camera_segments: u32,
    ) -> (Rgb, Rgb) {
        let r2 = grid.radius() * grid.radius();
        let facing = frame.geometric;
        let max_segments = self.max_segments.saturating_sub(camera_segments);
        let mut sum = Rgb::ZERO;
        let mut contrast = Rgb::ZERO;
        grid.for_each_within(hit.point, max_segments, |direction, power, d2| {
            if direction.dot(facing) >= 0.0 {
                return;
            }
            let wi_world = -direction;
            let wi = frame.to_local(wi_world);
            if !frame.consistent(wi_world, wi) {
                return;
            }
            let f = material.eval(wo, wi, frame.context(BsdfContext::RADIANCE));
            let value = f * power;
            let kernel = simpson_kernel(d2, r2);
            sum += value * kernel;
            contrast += value * (kernel - simpson_kernel(d2, 0.5 * r2));
        });
        (sum, contrast)
    }
}

/// The width, in world units, of the pixel through which the camera sees the point `p` (at
/// its distance), or `None` if `p` is not in front of the camera.
fn pixel_footprint(rays: &crate::camera::CameraRays, p: Vec3) -> Option<f32> {
    let (x, y) = rays.project(p)?;
    // Through the lens centre: the footprint is the pinhole's.
    let a = rays.ray(x, y, (0.5, 0.5));
    let b = rays.ray(x + 1.0, y, (0.5, 0.5));
    let distance = (p - a.origin).length();
    let width = (b.dir - a.dir).length() * distance;
    (width.is_finite() && width > 0.0).then_some(width)
}

/// Veach's power heuristic (β = 2) for the strategy of density `a` against one of density `b`.
#[inline]
fn power_heuristic(a: f32, b: f32) -> f32 {
    let (a2, b2) = (a * a, b * b);
    if a2 + b2 <= 0.0 { 0.0 } else { a2 / (a2 + b2) }
}

/// Adds a sample's light, weighted by its filter weight, and its attributes.
pub(crate) fn accumulate(sum: &mut PathSample, s: &PathSample, weight: f32) {
    sum.emission += s.emission * weight;
    sum.direct += s.direct * weight;
    sum.caustic += s.caustic * weight;
    sum.indirect += s.indirect * weight;
    sum.specular += s.specular * weight;
    sum.volume += s.volume * weight;
    sum.albedo += s.albedo;
    sum.normal += s.normal;
    sum.depth += s.depth;
    sum.position += s.position;
    sum.radius_contrast += s.radius_contrast * weight;
}

/// The radius of pass `pass` (0-based) of a progressive estimate on surfaces that starts at
/// `initial` and shrinks by `alpha`: `r_i = r_0 · (i + 1)^((α − 1)/2)`, in double precision.
/// The progressive and the combined integrators' passes shrink alike.
pub(crate) fn pass_radius(initial: f32, alpha: f32, pass: u32) -> f32 {
    let n = f64::from(pass) + 1.0;
    (f64::from(initial) * n.powf((f64::from(alpha) - 1.0) / 2.0)) as f32
}

pub(crate) fn scale(sum: &mut PathSample, k: f32) {
    sum.emission *= k;
    sum.direct *= k;
    sum.caustic *= k;
    sum.indirect *= k;
    sum.specular *= k;
    sum.volume *= k;
    sum.albedo *= k;
    sum.normal *= k;
    sum.depth *= k;
    sum.position *= k;
    sum.radius_contrast *= k;
}

/// No NaN or infinity leaves a camera path.
pub(crate) fn sanitize_sample(s: &mut PathSample) {
    s.emission = sanitize(s.emission);
    s.direct = sanitize(s.direct);
    s.caustic = sanitize(s.caustic);
    s.indirect = sanitize(s.indirect);
    s.specular = sanitize(s.specular);
    s.volume = sanitize(s.volume);
    s.radius_contrast = sanitize(s.radius_contrast);
}
