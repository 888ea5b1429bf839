//! A camera path of the combined integrator: at every vertex, whatever it hits (an emitter, the
//! lights at infinity), next-event estimation, connections to the vertices of its light path,
//! and merging with every light vertex within the pass's radius — each weighed against all the
//! other techniques that could have made the same path ([`super::mis`]).

use super::band::{Band, HERO_JOIN, Throughput};
use super::grid::VertexGrid;
use super::light_path::{Chunk, LightPaths, LightVertex};
use super::mis::{MAX_VERTICES, Technique, VertexPdf};
use super::positive;
use super::walks::segment_length2;
use super::{Vcm, add, shading_correction};
use crate::bsdf::{BsdfContext, Lobes, SurfaceFrame};
use crate::color::Rgb;
use crate::geometry::{Hit, Ray, Vec3};
use crate::integrator::progressive::{PathSample, Stage, sanitize_sample};
use crate::light::Light;
use crate::material::Material;
use crate::sampling::Rng;
use crate::scene::SceneHit;
use crate::texture::TexPoint;

/// The camera path so far: its vertices' densities in its own orientation (`fwd` the camera
/// side's, `rev` the light side's), index 0 the camera.
struct Chain {
    pdfs: [VertexPdf; MAX_VERTICES],
}

impl Chain {
    /// Writes the camera vertices `0..=last` into `path` from `offset` on, turned to the
    /// light-to-camera orientation (camera vertex `m` at `offset + last − m`).
    #[inline]
    fn write(&self, path: &mut [VertexPdf], offset: usize, last: usize) {
        for m in 0..=last {
            let c = self.pdfs[m];
            path[offset + last - m] = VertexPdf {
                fwd: c.rev,
                rev: c.fwd,
                delta: c.delta,
            };
        }
    }
}

/// Where the camera path stands at a vertex: what the connections and merges there need.
struct At<'s, T> {
    hit: Hit,
    frame: SurfaceFrame,
    wo: Vec3,
    /// The material as the pass scatters by it ([`Band::material`]).
    material: &'s Material,
    /// Whether it is a dispersive material taken at the hero's index.
    dispersive: bool,
    /// Whether the path carries its hero alone (it met a dispersive material, this one
    /// included).
    hero_only: bool,
    /// The vertex's index on the camera path (1 for the first hit).
    index: usize,
    /// `|cos|` at the vertex before it over the squared distance to it.
    prev_g: f32,
    beta: T,
    stage: Stage,
}

impl Vcm<'_> {
    /// One camera path through `ray`, with the pass's light paths (`own` the one it connects
    /// to) and their merging grid.
    pub(super) fn trace_camera<B: Band>(
        &self,
        band: &B,
        ray: &Ray,
        lights: &LightPaths<B::Value>,
        own: usize,
        grid: &VertexGrid,
        rng: &mut Rng,
    ) -> PathSample {
        if self.volumetric {
            return self.trace_camera_in_media(ray, &lights.media, rng);
        }
        let scene = self.scene;
        let mut out = PathSample::default();
        let mut chain = Chain {
            pdfs: [VertexPdf::default(); MAX_VERTICES],
        };
        let mut scratch = [VertexPdf::default(); MAX_VERTICES];
        chain.pdfs[0] = VertexPdf {
            fwd: 1.0,
            rev: 0.0,
            delta: false,
        };
        let mut ray = *ray;
        let mut beta = B::Value::ONE;
        let mut hero_only = false;
        let mut eta_scale = 1.0f32;
        let mut stage = Stage::Specular { through: false };
        let mut since_store: Option<u32> = None;
        // The density of the direction just taken (None after a delta scattering): the
        // camera's own for the first segment (any constant where it cannot be connected to:
        // every technique left then shares it).
        let camera_pdf = if self.techniques.light {
            self.rays.direction_pdf(ray.dir)
        } else {
            1.0
        };
        let mut direction_pdf = Some(camera_pdf);
        let mut prev_point = ray.origin;
        let mut prev_cos = 1.0f32;
        let mut j = 1usize;
        loop {
            let Some(found) = scene.intersect(&ray, f32::INFINITY) else {
                self.escaped(
                    band,
                    &mut out,
                    &ray,
                    &chain,
                    j,
                    direction_pdf,
                    prev_point,
                    prev_cos,
                    beta,
                    stage,
                    since_store,
                );
                break;
            };
            let hit = found.hit;
            let (material, dispersive) =
                band.material(found.object.material, scene.material_of(found.object));
            let front = ray.dir.dot(hit.normal) < 0.0;
            if j == 1 {
                out.record_first_hit(&hit, material);
            }
            if !front {
                beta *= band.reflectance(material.transmittance(hit.t));
            }
            beta.keep_hero_past(dispersive, &mut hero_only);
            let d2 = segment_length2(prev_point, hit.point);
            let cos_here = ray.dir.dot(hit.normal).abs();
            chain.pdfs[j] = VertexPdf {
                fwd: direction_pdf.map_or(1.0, |p| p * cos_here / d2),
                rev: 0.0,
                delta: false,
            };
            let prev_g = prev_cos / d2;
            if front && found.object.emission.is_some() {
                self.hit_emitter(
                    band,
                    &mut out,
                    &found,
                    &chain,
                    j,
                    prev_point,
                    prev_g,
                    beta,
                    stage,
                    since_store,
                );
            }
            if j as u32 >= self.max_segments {
                break;
            }
            let wo_world = -ray.dir;
            let frame = SurfaceFrame::for_material(&hit, || found.surface(), wo_world, material);
            let wo = frame.to_local(wo_world);
            if material.stores_photons() {
                stage = stage.stored();
                if since_store.is_none() {
                    out.albedo = material.diffuse_albedo();
                }
                let at = At {
                    hit,
                    frame,
                    wo,
                    material,
                    dispersive,
                    hero_only,
                    index: j,
                    prev_g,
                    beta,
                    stage,
                };
                if self.techniques.next_event {
                    self.next_event(band, &mut out, &at, &chain, rng);
                }
                if self.techniques.connect
                    && let Some((chunk, vertices)) = lights.path(own)
                {
                    for y in vertices {
                        self.connect(band, &mut out, (&at, &chain), y, chunk, &mut scratch);
                    }
                }
                if self.techniques.merge {
                    self.merge(band, &mut out, &at, &chain, lights, grid);
                }
            }
            let ctx = frame.context(BsdfContext::RADIANCE);
            let Some((sample, dir)) = frame.sample(material, wo, ctx, rng) else {
                break;
            };
            let delta = sample.is_delta();
            chain.pdfs[j].delta = delta;
            chain.pdfs[j - 1].rev = if delta {
                1.0
            } else {
                material.pdf(sample.wi, wo, ctx) * prev_g
            };
            beta *= band.bsdf(sample.weight, dispersive);
            if sample.lobe.contains(Lobes::TRANSMISSION) {
                eta_scale *= sample.eta * sample.eta;
            }
            if delta {
                if let Some(k) = since_store.as_mut() {
                    *k += 1;
                }
            } else {
                since_store = Some(0);
            }
            if !material.stores_photons()
                && let Stage::Specular { .. } = stage
            {
                stage = Stage::Specular { through: true };
            }
            if !positive(beta.largest()) || !beta.finite() {
                break;
            }
            if j as u32 >= scene.settings.rr_depth {
                let q = (beta * eta_scale).largest().min(0.95);
                if rng.next_f32() >= q {
                    break;
                }
                beta /= q;
            }
            direction_pdf = (!delta).then_some(sample.pdf);
            prev_point = hit.point;
            prev_cos = dir.dot(hit.normal).abs();
            ray = Ray::spawn(hit.point, hit.normal, dir);
            j += 1;
        }
        sanitize_sample(&mut out);
        out
    }

    /// Which component an emitter the camera path reached belongs to: the camera saw it
    /// directly or through delta surfaces only (emission), right after a density-lobe vertex
    /// (that vertex's light), or after delta scatterings that follow one (a caustic path).
    fn emitter_component(out: &mut PathSample, stage: Stage, since_store: Option<u32>, value: Rgb) {
        match since_store {
            None => out.emission += value,
            Some(0) => add(out, stage, false, false, value),
            Some(_) => add(out, stage, true, false, value),
        }
    }

    /// An emitter the camera path hit at its vertex `j` (coming from `prev_point`).
    #[allow(clippy::too_many_arguments)]
    fn hit_emitter<B: Band>(
        &self,
        band: &B,
        out: &mut PathSample,
        found: &SceneHit<'_>,
        chain: &Chain,
        j: usize,
        prev_point: Vec3,
        prev_g: f32,
        beta: B::Value,
        stage: Stage,
        since_store: Option<u32>,
    ) {
        let scene = self.scene;
        let Some(emitted) = &found.object.emission else {
            return;
        };
        let hit = &found.hit;
        let radiance = emitted.eval_with(|| TexPoint::new(found.surface().uv, hit.prim));
        let value = band.to_rgb(beta * band.illuminant(radiance));
        if j == 1 {
            if !self.hide_emitters {
                out.emission += value;
            }
            return;
        }
        if !self.techniques.path {
            return;
        }
        let weight = match self.emitters.light_of_object(found.object_index) {
            Some(k) => {
                let end = self
                    .emitters
                    .area_end(scene, k, prev_point, hit.point, hit.normal);
                let mut path = [VertexPdf::default(); MAX_VERTICES];
                let n = j + 1;
                chain.write(&mut path, 1, j - 1);
                path[0] = VertexPdf {
                    fwd: end.fwd0,
                    rev: chain.pdfs[j].fwd,
                    delta: false,
                };
                path[1].fwd = end.direction_pdf * prev_g;
                self.full_path(&path[..n], Some((end.nee, true)))
                    .weight(Technique::Connect(0), self.techniques)
            }
            None => 1.0,
        };
        Self::emitter_component(out, stage, since_store, value * weight);
    }

    /// The background and the lights at infinity a camera path that left the scene sees.
    #[allow(clippy::too_many_arguments)]
    fn escaped<B: Band>(
        &self,
        band: &B,
        out: &mut PathSample,
        ray: &Ray,
        chain: &Chain,
        j: usize,
        direction_pdf: Option<f32>,
        prev_point: Vec3,
        prev_cos: f32,
        beta: B::Value,
        stage: Stage,
        since_store: Option<u32>,
    ) {
        let scene = self.scene;
        if since_store.is_none() && !(j == 1 && self.hide_emitters) {
            out.emission += band.to_rgb(beta * band.illuminant(scene.background));
        }
        for &k in &self.seen_at_infinity {
            let radiance = scene.lights[k].radiance_at_infinity(ray.dir);
            if !positive(radiance.max_element()) {
                continue;
            }
            let value = band.to_rgb(beta * band.illuminant(radiance));
            if j == 1 {
                if !self.hide_emitters {
                    out.emission += value;
                }
                continue;
            }
            if !self.techniques.path {
                continue;
            }
            let end = self.emitters.infinite_end(scene, k, prev_point, ray.dir);
            let mut path = [VertexPdf::default(); MAX_VERTICES];
            let n = j + 1;
            chain.write(&mut path, 1, j - 1);
            path[0] = VertexPdf {
                fwd: end.fwd0,
                rev: direction_pdf.unwrap_or(1.0),
                delta: false,
            };
            path[1].fwd = end.direction_pdf * prev_cos;
            let weight = self
                .full_path(&path[..n], Some((end.nee, true)))
                .weight(Technique::Connect(0), self.techniques);
            Self::emitter_component(out, stage, since_store, value * weight);
        }
    }

    /// Next-event estimation at a camera vertex: one light, chosen by flux, one point on it.
    fn next_event<B: Band>(
        &self,
        band: &B,
        out: &mut PathSample,
        at: &At<'_, B::Value>,
        chain: &Chain,
        rng: &mut Rng,
    ) {
        let scene = self.scene;
        let (u_light, u) = (rng.next_f32(), (rng.next_f32(), rng.next_f32()));
        let Some(k) = self.emitters.choose(u_light) else {
            return;
        };
        let light = &scene.lights[k];
        let Some(ls) = light.sample_li(scene, at.hit.point, u) else {
            return;
        };
        let wi = at.frame.to_local(ls.wi);
        if !at.frame.consistent(ls.wi, wi) {
            return;
        }
        let ctx = at.frame.context(BsdfContext::RADIANCE);
        let f = at.material.eval(at.wo, wi, ctx);
        if !positive(f.max_element()) {
            return;
        }
        let end = self.emitters.sample_end(scene, k, at.hit.point, &ls);
        let infinite = light.is_infinite();
        let hittable = matches!(light, Light::Area(_)) || light.is_seen_at_infinity();
        let to_area_here = if infinite {
            1.0
        } else {
            1.0 / (ls.distance * ls.distance)
        };
        let cos_here = ls.wi.dot(at.hit.normal).abs();
        let to_area_light = if infinite {
            1.0
        } else {
            ls.normal.dot(ls.wi).abs() / (ls.distance * ls.distance)
        };
        let j = at.index;
        let n = j + 2;
        let mut path = [VertexPdf::default(); MAX_VERTICES];
        chain.write(&mut path, 1, j);
        path[0] = VertexPdf {
            fwd: end.fwd0,
            rev: if ls.delta {
                0.0
            } else {
                at.material.pdf(at.wo, wi, ctx) * to_area_light
            },
            delta: false,
        };
        path[1].delta = false;
        path[1].fwd = end.direction_pdf * cos_here * to_area_here;
        path[2].fwd = at.material.pdf(wi, at.wo, ctx) * at.prev_g;
        let weight = self
            .full_path(&path[..n], Some((end.nee, hittable)))
            .weight(Technique::Connect(1), self.techniques);
        let pick = self.emitters.pick(k);
        let value = at.beta
            * band.bsdf(f, at.dispersive)
            * band.illuminant(ls.contribution)
            * (wi.z.abs() * weight / pick);
        if !positive(value.largest()) || !value.finite() {
            return;
        }
        let (shadow, distance) = ls.shadow_ray(at.hit.point, at.hit.normal);
        if scene.occluded(&shadow, distance) {
            return;
        }
        add(out, at.stage, false, false, band.to_rgb(value));
    }

    /// A connection between a camera vertex and the light path's vertex `y`; `path` is room
    /// for the joined path's densities (every entry the weights read is written here first:
    /// kept from connection to connection rather than cleared for each).
    fn connect<B: Band>(
        &self,
        band: &B,
        out: &mut PathSample,
        (at, chain): (&At<'_, B::Value>, &Chain),
        y: &LightVertex<B::Value>,
        chunk: &Chunk<B::Value>,
        path: &mut [VertexPdf; MAX_VERTICES],
    ) {
        let scene = self.scene;
        let i = y.index as usize;
        let j = at.index;
        if (i + j + 1) as u32 > self.max_segments {
            return;
        }
        let to_y = y.hit.point - at.hit.point;
        let d2 = to_y.length_squared();
        if !positive(d2) {
            return;
        }
        let dir = to_y / d2.sqrt();
        let wi_c = at.frame.to_local(dir);
        if !at.frame.consistent(dir, wi_c) {
            return;
        }
        let ctx_c = at.frame.context(BsdfContext::RADIANCE);
        let f_c = at.material.eval(at.wo, wi_c, ctx_c);
        if !positive(f_c.max_element()) {
            return;
        }
        let wi_l = y.frame.to_local(-dir);
        if !y.frame.consistent(-dir, wi_l) {
            return;
        }
        let object_y = &scene.objects[y.object as usize];
        let (material_y, dispersive_y) =
            band.material(object_y.material, scene.material_of(object_y));
        let ctx_l = y.frame.context(BsdfContext::IMPORTANCE);
        let f_l = material_y.eval(y.wo, wi_l, ctx_l);
        if !positive(f_l.max_element()) {
            return;
        }
        let n = i + j + 2;
        let start = y.pdfs as usize;
        path[..=i].copy_from_slice(&chunk.pdfs[start..=start + i]);
        chain.write(path, i + 1, j);
        path[i].delta = false;
        path[i + 1].delta = false;
        path[i].rev = at.material.pdf(at.wo, wi_c, ctx_c) * dir.dot(y.hit.normal).abs() / d2;
        path[i - 1].rev = material_y.pdf(wi_l, y.wo, ctx_l) * y.prev_g;
        path[i + 1].fwd = material_y.pdf(y.wo, wi_l, ctx_l) * dir.dot(at.hit.normal).abs() / d2;
        path[i + 2].fwd = at.material.pdf(wi_c, at.wo, ctx_c) * at.prev_g;
        let weight = self
            .full_path(&path[..n], Some(y.light_end))
            .weight(Technique::Connect(i + 1), self.techniques);
        let geometry = wi_c.z.abs() * wi_l.z.abs() / d2;
        let correction = shading_correction(&y.hit, y.wo_world, -dir);
        let mut value = at.beta
            * band.bsdf(f_c, at.dispersive)
            * band.bsdf(f_l, dispersive_y)
            * y.throughput
            * (geometry * correction * weight);
        if at.hero_only && y.hero_only {
            value *= HERO_JOIN;
        }
        if !positive(value.largest()) || !value.finite() {
            return;
        }
        let (shadow, distance) = Ray::spawn_to(at.hit.point, at.hit.normal, y.hit.point);
        if scene.occluded(&shadow, distance) {
            return;
        }
        add(out, at.stage, y.caustic, true, band.to_rgb(value));
    }

    /// Merging at a camera vertex: every light vertex within the pass's radius.
    fn merge<B: Band>(
        &self,
        band: &B,
        out: &mut PathSample,
        at: &At<'_, B::Value>,
        chain: &Chain,
        lights: &LightPaths<B::Value>,
        grid: &VertexGrid,
    ) {
        let j = at.index;
        let ctx = at.frame.context(BsdfContext::RADIANCE);
        let mut caustic = B::Value::ZERO;
        let mut direct = B::Value::ZERO;
        let mut indirect = B::Value::ZERO;
        let mut contrast = B::Value::ZERO;
        let inner_radius2 = self.merge_radius2 * 0.5;
        let mut path = [VertexPdf::default(); MAX_VERTICES];
        grid.for_each_within(&lights.points, at.hit.point, |index, distance2| {
            let (c, k) = lights.mergeable[index];
            let chunk = &lights.chunks[c as usize];
            let y = &chunk.vertices[k as usize];
            let i = y.index as usize;
            if (i + j) as u32 > self.max_segments {
                return;
            }
            // The same side of the same surface: a photon on the far side of a thin wall
            // lights nothing here.
            if y.hit.normal.dot(at.hit.normal) <= 0.0 {
                return;
            }
            let wi = at.frame.to_local(y.wo_world);
            if !at.frame.consistent(y.wo_world, wi) {
                return;
            }
            let f = at.material.eval(at.wo, wi, ctx);
            if !positive(f.max_element()) {
                return;
            }
            let n = i + j + 1;
            let start = y.pdfs as usize;
            path[..i].copy_from_slice(&chunk.pdfs[start..start + i]);
            chain.write(&mut path, i, j);
            path[i] = VertexPdf {
                fwd: chunk.pdfs[start + i].fwd,
                rev: chain.pdfs[j].fwd,
                delta: false,
            };
            path[i - 1].rev = at.material.pdf(at.wo, wi, ctx) * y.prev_g;
            path[i + 1].fwd = at.material.pdf(wi, at.wo, ctx) * at.prev_g;
            let weight = self
                .full_path(&path[..n], Some(y.light_end))
                .weight(Technique::Merge(i), self.techniques);
            let mut value = band.bsdf(f, at.dispersive) * y.throughput * weight;
            if at.hero_only && y.hero_only {
                value *= HERO_JOIN;
            }
            // The same vertex in the estimate at radius r/√2, whose kernel is twice as tall.
            contrast += if distance2 <= inner_radius2 {
                -value
            } else {
                value
            };
            if y.caustic {
                caustic += value;
            } else if i == 1 {
                direct += value;
            } else {
                indirect += value;
            }
        });
        let scale = at.beta * (1.0 / (self.merge_area as f32 * self.light_paths as f32));
        add(out, at.stage, true, true, band.to_rgb(caustic * scale));
        add(out, at.stage, false, false, band.to_rgb(direct * scale));
        add(out, at.stage, false, true, band.to_rgb(indirect * scale));
        out.radius_contrast += band.to_rgb(contrast * scale);
    }
}
