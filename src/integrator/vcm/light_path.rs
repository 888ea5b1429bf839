//! A pass's light paths: traced from the lights, their vertices kept for connections and
//! merging, and each joined to the camera on the way (light tracing), its value splatted into
//! the pixels it lands in.

use super::band::{Band, Throughput};
use super::lights::Emitted;
use super::medium_photons::MediumPhotons;
use super::mis::{FullPath, Technique, VertexPdf};
use super::positive;
use super::walks::{CHUNK, segment_length2, trace_in_chunks};
use super::{Component, DOMAIN_LIGHT, Vcm, shading_correction};
use crate::bsdf::{BsdfContext, SurfaceFrame, Uniforms};
use crate::color::Rgb;
use crate::geometry::{Hit, Ray, Vec3};
use crate::sampling::Rng;
use crate::scene::Scene;

/// A vertex of a light path where connections and merging can start (a surface with a
/// density lobe), its flux weight in RGB or per wavelength (`T`, [`Band::Value`]).
#[derive(Clone, Copy, Debug)]
pub struct LightVertex<T = Rgb> {
    /// The hit.
    pub hit: Hit,
    /// The material's frame there, seen from the direction the path arrived from.
    pub frame: SurfaceFrame,
    /// Towards the vertex before it, local.
    pub wo: Vec3,
    /// Towards the vertex before it, world.
    pub wo_world: Vec3,
    /// The path's flux weight on arrival (its photon power, times the light path count).
    pub throughput: T,
    /// Whether the path dropped its secondary wavelengths on the way (it met a dispersive
    /// material, this vertex's included: `vcm/band.rs`); never in RGB.
    pub hero_only: bool,
    /// The object hit.
    pub object: u32,
    /// Where the path's densities start in [`LightPaths::pdfs`].
    pub pdfs: u32,
    /// The vertex's index on its path (1 for the first hit).
    pub index: u16,
    /// Whether the path from the light is a caustic one up to here (delta scatterings, then
    /// this vertex, which is at least the second).
    pub caustic: bool,
    /// `|cos|` at the vertex before it over the squared distance, which turns a density of
    /// directions there into one of area (`|cos|` alone after a light at infinity).
    pub prev_g: f32,
    /// The path's light point: its density under next-event estimation, and whether a camera
    /// path can hit it.
    pub light_end: (f32, bool),
}

/// A light-tracing contribution: a value for one render component at an image position.
#[derive(Clone, Copy, Debug)]
pub struct Splat {
    /// Image position, pixels.
    pub x: f32,
    /// Image position, pixels.
    pub y: f32,
    /// The component it belongs to.
    pub component: Component,
    /// Its value (per pixel, the filter not yet applied).
    pub value: Rgb,
}

/// Every light path of one pass, kept in the chunks they were traced in (and their buffers
/// kept from pass to pass: gathering them into one array, and the fresh pages every pass,
/// were a fifth of a pass's time on the Cornell box).
pub struct LightPaths<T = Rgb> {
    /// Chunk `c` holds paths `c · CHUNK ..`.
    pub chunks: Vec<Chunk<T>>,
    /// The positions of the vertices merging can use (reached by a delta scattering), for the
    /// merging grid.
    pub points: Vec<Vec3>,
    /// The chunk and the index in its `vertices` of each of `points`.
    pub mergeable: Vec<(u32, u32)>,
    /// In a scene with media, the photons instead (`vcm/medium_photons.rs`).
    pub media: MediumPhotons,
}

impl<T> Default for LightPaths<T> {
    fn default() -> Self {
        Self {
            chunks: Vec::new(),
            points: Vec::new(),
            mergeable: Vec::new(),
            media: MediumPhotons::default(),
        }
    }
}

/// The paths of one chunk.
pub struct Chunk<T = Rgb> {
    /// The stored vertices, path by path.
    pub vertices: Vec<LightVertex<T>>,
    /// Per path, the range of its stored vertices in `vertices`.
    pub ranges: Vec<(u32, u32)>,
    /// The densities of every vertex of every path, light first.
    pub pdfs: Vec<VertexPdf>,
    /// Light tracing's splats, in path order.
    pub splats: Vec<Splat>,
}

impl<T> Default for Chunk<T> {
    fn default() -> Self {
        Self {
            vertices: Vec::new(),
            ranges: Vec::new(),
            pdfs: Vec::new(),
            splats: Vec::new(),
        }
    }
}

impl<T> Chunk<T> {
    fn clear(&mut self) {
        self.vertices.clear();
        self.ranges.clear();
        self.pdfs.clear();
        self.splats.clear();
    }
}

impl<T> LightPaths<T> {
    /// The chunk holding light path `k`, and that path's stored vertices.
    #[inline]
    pub fn path(&self, k: usize) -> Option<(&Chunk<T>, &[LightVertex<T>])> {
        let chunk = self.chunks.get(k / CHUNK as usize)?;
        let &(a, b) = chunk.ranges.get(k % CHUNK as usize)?;
        Some((chunk, &chunk.vertices[a as usize..b as usize]))
    }

    /// The stored vertices of every path (the photons, in a scene with media).
    pub fn vertex_count(&self) -> usize {
        self.chunks.iter().map(|c| c.vertices.len()).sum::<usize>() + self.media.len()
    }

    /// Light tracing's splats, in path order.
    pub fn splats(&self) -> impl Iterator<Item = &Splat> {
        self.chunks.iter().flat_map(|c| c.splats.iter())
    }
}

impl Vcm<'_> {
    /// Traces pass `pass`'s light paths into `out` (whose buffers are reused), carrying light
    /// in `band`'s terms.
    pub(super) fn trace_light_paths<B: Band>(
        &self,
        band: &B,
        pass: u32,
        out: &mut LightPaths<B::Value>,
    ) {
        trace_in_chunks(&mut out.chunks, self.light_paths, |chunk, paths| {
            chunk.clear();
            for k in paths {
                self.trace_light_path(band, pass, k, chunk);
            }
        });
        out.points.clear();
        out.mergeable.clear();
        for (c, chunk) in out.chunks.iter().enumerate() {
            for (k, v) in chunk.vertices.iter().enumerate() {
                if chunk.pdfs[v.pdfs as usize + v.index as usize - 1].delta {
                    out.points.push(v.hit.point);
                    out.mergeable.push((c as u32, k as u32));
                }
            }
        }
    }

    /// Light path `k` of pass `pass`, appended to `chunk` (its range there is empty when the
    /// light sends nothing).
    fn trace_light_path<B: Band>(&self, band: &B, pass: u32, k: u64, chunk: &mut Chunk<B::Value>) {
        let first = chunk.vertices.len() as u32;
        let pdf_start = chunk.pdfs.len() as u32;
        let scene = self.scene;
        let mut rng = Rng::for_item(
            scene.settings.seed,
            DOMAIN_LIGHT,
            (u64::from(pass) + 1) << 40 ^ k,
        );
        let emitted = self.emitters.choose(rng.next_f32()).and_then(|light| {
            let u = (rng.next_f32(), rng.next_f32());
            self.emitters.emit(scene, light, u, &mut rng)
        });
        if let Some(emitted) = emitted {
            self.walk(band, emitted, pdf_start, &mut rng, chunk);
        }
        chunk.ranges.push((first, chunk.vertices.len() as u32));
    }

    /// Follows a light path from its light.
    fn walk<B: Band>(
        &self,
        band: &B,
        emitted: Emitted,
        pdf_start: u32,
        rng: &mut Rng,
        chunk: &mut Chunk<B::Value>,
    ) {
        let scene = self.scene;
        chunk.pdfs.push(VertexPdf {
            fwd: emitted.fwd0,
            rev: 0.0,
            delta: false,
        });
        let mut ray = emitted.ray;
        let mut beta = band.illuminant(emitted.throughput);
        let mut hero_only = false;
        let mut prev_point = emitted.point;
        let mut prev_cos = emitted.cos;
        let mut prev_infinite = emitted.infinite;
        // Density of the direction just taken: per solid angle, or per area across the ray
        // after a light at infinity; `None` after a delta scattering.
        let mut direction_pdf = Some(emitted.direction_pdf);
        let mut first_delta: Option<bool> = None;
        let mut index = 1usize;
        while let Some(found) = scene.intersect(&ray, f32::INFINITY) {
            let hit = found.hit;
            let (material, dispersive) =
                band.material(found.object.material, scene.material_of(found.object));
            if ray.dir.dot(hit.normal) > 0.0 {
                beta *= band.reflectance(material.transmittance(hit.t));
            }
            beta.keep_hero_past(dispersive, &mut hero_only);
            let d2 = segment_length2(prev_point, hit.point);
            let cos_here = ray.dir.dot(hit.normal).abs();
            let prev_g = if prev_infinite { 1.0 } else { 1.0 / d2 };
            let fwd = match direction_pdf {
                Some(pdf) => pdf * cos_here * prev_g,
                None => 1.0,
            };
            chunk.pdfs.push(VertexPdf {
                fwd,
                rev: 0.0,
                delta: false,
            });
            let wo_world = -ray.dir;
            let frame = SurfaceFrame::for_material(&hit, || found.surface(), wo_world, material);
            let wo = frame.to_local(wo_world);
            if material.stores_photons() {
                let vertex = LightVertex {
                    hit,
                    frame,
                    wo,
                    wo_world,
                    throughput: beta,
                    hero_only,
                    object: found.object_index as u32,
                    pdfs: pdf_start,
                    index: index as u16,
                    caustic: index >= 2 && first_delta == Some(true),
                    prev_g: prev_cos * prev_g,
                    light_end: (emitted.nee0, emitted.hittable),
                };
                // Light tracing: the path so far plus the segment to the camera.
                if self.techniques.light && (index as u32) < self.max_segments {
                    let pdfs = &chunk.pdfs[pdf_start as usize..];
                    let at = (material, dispersive);
                    if let Some(splat) = self.connect_to_camera(band, &vertex, at, pdfs) {
                        chunk.splats.push(splat);
                    }
                }
                chunk.vertices.push(vertex);
            }
            // A vertex past this one would make every path through it longer than allowed.
            if index as u32 + 2 > self.max_segments {
                break;
            }
            let ctx = frame.context(BsdfContext::IMPORTANCE);
            let u = Uniforms::draw(rng);
            let Some(sample) = material.sample(wo, u, ctx) else {
                break;
            };
            let dir = frame.to_world(sample.wi);
            if !frame.consistent(dir, sample.wi) || !frame.consistent(wo_world, wo) {
                break;
            }
            let delta = sample.is_delta();
            let last = chunk.pdfs.len() - 1;
            chunk.pdfs[last].delta = delta;
            // The camera side's density of the vertex before this one, from here.
            chunk.pdfs[last - 1].rev = if delta {
                1.0
            } else {
                material.pdf(sample.wi, wo, ctx) * prev_cos * prev_g
            };
            first_delta.get_or_insert(delta);
            let mut weight = sample.weight * shading_correction(&hit, wo_world, dir);
            if index as u32 >= scene.settings.rr_depth {
                let q = weight.max_element().min(0.95);
                if !positive(q) || rng.next_f32() >= q {
                    break;
                }
                weight /= q;
            }
            beta *= band.bsdf(weight, dispersive);
            if !positive(beta.largest()) || !beta.finite() {
                break;
            }
            direction_pdf = (!delta).then_some(sample.pdf);
            prev_point = hit.point;
            prev_cos = dir.dot(hit.normal).abs();
            prev_infinite = false;
            ray = Ray::spawn(hit.point, hit.normal, dir);
            index += 1;
        }
    }

    /// Light tracing from `vertex` (whose path's densities, light first, end with it in
    /// `pdfs`): its value at the camera, weighted, or `None` where the camera does not see it.
    fn connect_to_camera<B: Band>(
        &self,
        band: &B,
        vertex: &LightVertex<B::Value>,
        (material, dispersive): (&crate::material::Material, bool),
        pdfs: &[VertexPdf],
    ) -> Option<Splat> {
        let scene = self.scene;
        let hit = &vertex.hit;
        let conn = self.rays.connect(hit.point, self.filter.radius())?;
        let dir = conn.to_camera;
        let wi = vertex.frame.to_local(dir);
        if !vertex.frame.consistent(dir, wi) {
            return None;
        }
        let ctx = vertex.frame.context(BsdfContext::IMPORTANCE);
        let f = material.eval(vertex.wo, wi, ctx);
        if !positive(f.max_element()) {
            return None;
        }
        let d2 = conn.distance * conn.distance;
        let index = vertex.index as usize;
        let mut path = [VertexPdf::default(); super::mis::MAX_VERTICES];
        let n = index + 2;
        path[..=index].copy_from_slice(&pdfs[..=index]);
        path[index].delta = false;
        path[index].rev = conn.pdf * dir.dot(hit.normal).abs() / d2;
        path[index - 1].rev = material.pdf(wi, vertex.wo, ctx) * vertex.prev_g;
        path[index + 1] = VertexPdf {
            fwd: 0.0,
            rev: 1.0,
            delta: false,
        };
        let weight = self
            .full_path(&path[..n], Some(vertex.light_end))
            .weight(Technique::Connect(n - 1), self.techniques);
        if !positive(weight) {
            return None;
        }
        let value = vertex.throughput
            * band.bsdf(f, dispersive)
            * (wi.z.abs() * shading_correction(hit, vertex.wo_world, dir) * conn.pdf / d2 * weight
                / self.light_paths as f32);
        if !positive(value.largest()) || !value.finite() {
            return None;
        }
        let value = band.to_rgb(value);
        let (shadow, distance) =
            Ray::spawn_to(hit.point, hit.normal, hit.point + dir * conn.distance);
        if scene.occluded(&shadow, distance) {
            return None;
        }
        let component = if vertex.caustic {
            Component::Caustic
        } else if vertex.index == 1 {
            Component::Direct
        } else {
            Component::Indirect
        };
        Some(Splat {
            x: conn.x,
            y: conn.y,
            component,
            value,
        })
    }

    /// The weights' view of a path whose densities are `vertices` (light first), `nee` the
    /// next-event density of its light point where it has one.
    pub(super) fn full_path<'p>(
        &self,
        vertices: &'p [VertexPdf],
        nee: Option<(f32, bool)>,
    ) -> FullPath<'p> {
        let (nee, hittable) = nee.unwrap_or((0.0, false));
        FullPath {
            vertices,
            nee,
            hittable,
            camera_connectable: self.techniques.light,
            light_paths: self.light_paths as f64,
            merge_area: self.merge_area,
        }
    }
}

/// The bytes one light path of a pass of `scene` holds at the pass's peak (its stored
/// vertices and their merging positions, every vertex's densities, its splats, its range and
/// its share of the merging grid), from the first `pilot` light paths of pass 0 (the render's
/// own), and whether the pilot was the whole pass.
pub fn light_path_bytes(scene: &Scene, pilot: u64) -> (f64, bool) {
    let mut vcm = Vcm::new(scene);
    let all = vcm.light_paths;
    if all == 0 {
        return (0.0, true);
    }
    vcm.light_paths = all.min(pilot);
    let radius = vcm.begin_pass(0);
    let mut paths = LightPaths::<Rgb>::default();
    if vcm.volumetric {
        let radii = (radius, vcm.volume_radius(0));
        vcm.trace_medium_photons(0, radii, &mut paths.media);
        let bytes = paths.media.bytes();
        return (
            bytes as f64 / vcm.light_paths as f64,
            vcm.light_paths == all,
        );
    }
    vcm.trace_light_paths(&super::band::RgbBand, 0, &mut paths);
    let chunks = &paths.chunks;
    let bytes = paths.vertex_count() * (size_of::<LightVertex>() + 4)
        + paths.points.len() * (size_of::<Vec3>() + 8 + 4)
        + chunks.iter().map(|c| c.pdfs.len()).sum::<usize>() * size_of::<VertexPdf>()
        + chunks.iter().map(|c| c.splats.len()).sum::<usize>() * size_of::<Splat>()
        + chunks.iter().map(|c| c.ranges.len()).sum::<usize>() * 8
        + 4 * (paths.points.len().next_power_of_two() + 1);
    (
        bytes as f64 / vcm.light_paths as f64,
        vcm.light_paths == all,
    )
}
