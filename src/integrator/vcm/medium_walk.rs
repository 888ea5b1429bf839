//! The camera paths of the combined integrator in a scene with participating media (or
//! `null` surfaces): a volumetric path tracer, Mitsuba 3's `volpath` — the `pt` and `nee`
//! techniques, weighed against each other by the power heuristic.
//!
//! The path knows which medium it is in: it starts in the camera's
//! ([`crate::scene::Scene::camera_medium`]) and changes medium where it crosses a shape that
//! bounds one ([`crate::medium::MediumInterface::after`]: going in, the shape's interior; going
//! out, its exterior). In a medium, each segment samples a free-flight distance
//! ([`crate::medium::Medium::sample_distance`]); a scattering before the next surface is a
//! vertex whose "BSDF" is the phase function. A `null` surface is crossed without a scattering
//! event (Mitsuba's `max_depth` does not count it), and next-event estimation's shadow rays
//! cross null surfaces too, multiplying the transmittance of every medium they pass through.
//!
//! The distance sampling's densities are the same for both techniques of a path (each segment
//! the path tracer survived, next-event estimation evaluates as a transmittance instead), so
//! the weights compare the directional densities alone — the light's and the BSDF's or phase
//! function's — as in Mitsuba's `volpath`; they sum to one over the two techniques, so the
//! image's expectation does not depend on them. Where a scattering can merge (`vm`), it also
//! takes the pass's photons (`vcm/medium_photons.rs`): the light of delta lights (point, spot,
//! projector, directional) that came through delta scatterings — glass, mirrors — which neither
//! technique above can sample (next-event estimation cannot pass a delta scattering, and the
//! path tracer cannot hit a delta light), so no weight is needed between them.

use super::medium_photons::MediumPhotons;
use super::walks::material_or_crossing;
use super::{Vcm, is_hittable_light, positive};
use crate::bsdf::{BsdfContext, SurfaceFrame};
use crate::color::Rgb;
use crate::geometry::{Ray, Vec3};
use crate::integrator::progressive::{PathSample, sanitize_sample};
use crate::light::{AreaLight, LightSample};
use crate::material::Material;
use crate::medium::MediumInterface;
use crate::sampling::Rng;
use crate::texture::TexPoint;

/// The most surfaces a shadow ray crosses (null boundaries) before it is taken as blocked: a
/// guard against a ray caught between two coincident surfaces.
const MAX_CROSSINGS: u32 = 256;

/// Where a scattering happened, for the next-event estimate there.
#[derive(Clone, Copy)]
enum Scatterer<'s> {
    /// On a surface: its material and shading frame, and the direction back along the path
    /// (local).
    Surface {
        material: &'s Material,
        frame: &'s SurfaceFrame,
        wo: Vec3,
        normal: Vec3,
        media: MediumInterface,
    },
    /// In a medium: the direction of travel that arrived, and the medium.
    Medium { d_in: Vec3, medium: u32 },
}

/// The power heuristic of density `a` against `b`.
#[inline]
fn power(a: f32, b: f32) -> f32 {
    let (a2, b2) = (a * a, b * b);
    if a2 + b2 > 0.0 && (a2 + b2).is_finite() {
        a2 / (a2 + b2)
    } else {
        0.0
    }
}

impl Vcm<'_> {
    /// One volumetric camera path through `ray` (see the module's documentation).
    pub(super) fn trace_camera_in_media(
        &self,
        ray: &Ray,
        photons: &MediumPhotons,
        rng: &mut Rng,
    ) -> PathSample {
        let scene = self.scene;
        let mut out = PathSample::default();
        let mut ray = *ray;
        let mut beta = Rgb::ONE;
        let mut eta_scale = 1.0f32;
        let mut medium = scene.camera_medium;
        // Scattering events so far (surfaces and media; null crossings are none).
        let mut depth = 0u32;
        // Whether the last scattering was a delta one (or there was none): light found next
        // is no technique's but the path tracer's (next-event estimation cannot pass a delta
        // scattering), so it counts in full.
        let mut last_delta = true;
        // Non-delta scatterings so far, and whether a delta one came before the first.
        let mut stored = 0u32;
        let mut seen_through = false;
        // Whether the first non-delta scattering was in a medium (its light is the `volume`
        // layer's).
        let mut in_medium = false;
        // The solid-angle density of the last non-delta scattering's direction, and where it was.
        let mut last_pdf = 0.0f32;
        let mut last_point = ray.origin;
        let mut recorded = false;
        let mut crossings = 0u32;
        loop {
            if depth >= self.max_segments || crossings > MAX_CROSSINGS {
                break;
            }
            let found = scene.intersect(&ray, f32::INFINITY);
            let t_hit = found.as_ref().map_or(f32::INFINITY, |f| f.hit.t);
            if let Some(m) = medium {
                let current = &scene.media[m as usize];
                let flight = current.sample_distance(&ray, t_hit, rng);
                beta *= flight.weight;
                if !positive(beta.max_element()) || !beta.is_finite() {
                    break;
                }
                if flight.scattered {
                    let p = ray.at(flight.distance);
                    depth += 1;
                    if depth >= self.max_segments {
                        break;
                    }
                    let phase = current.phase();
                    if self.techniques.next_event && current.samples_emitters() {
                        let at = Scatterer::Medium {
                            d_in: ray.dir,
                            medium: m,
                        };
                        let value = self.next_event_in_media(p, at, medium, rng);
                        let first = (seen_through, stored == 0 || in_medium);
                        add_found(&mut out, stored + 1, first, beta * value);
                    }
                    if self.techniques.merge {
                        self.merge_in_volume(&mut out, photons, (p, ray.dir, m), depth, beta);
                    }
                    let sample = phase.sample(ray.dir, (rng.next_f32(), rng.next_f32()));
                    last_delta = false;
                    in_medium |= stored == 0;
                    stored += 1;
                    last_pdf = sample.pdf;
                    last_point = p;
                    ray = Ray::new(p, sample.d_out);
                    crossings = 0;
                    if !self.roulette(depth, &mut beta, eta_scale, rng) {
                        break;
                    }
                    continue;
                }
            }
            let Some(found) = found else {
                let path = (depth, stored, (seen_through, in_medium), last_delta);
                self.escaped_in_media(&mut out, &ray, beta, path, last_pdf);
                break;
            };
            let crossing = (&mut medium, &mut ray, &mut crossings);
            let Some(material) = material_or_crossing(scene, &found, crossing) else {
                continue;
            };
            let hit = found.hit;
            if !recorded {
                out.record_first_hit(&hit, material);
                recorded = true;
            }
            let front = ray.dir.dot(hit.normal) < 0.0;
            if !front {
                beta *= material.transmittance(hit.t);
            }
            if front && let Some(emitted) = &found.object.emission {
                let radiance = emitted.eval_with(|| TexPoint::new(found.surface().uv, hit.prim));
                let weight = if depth == 0 || last_delta {
                    // Seen directly or through delta scatterings: no other technique finds it.
                    if depth == 0 && self.hide_emitters {
                        0.0
                    } else {
                        1.0
                    }
                } else if !self.techniques.path {
                    0.0
                } else if !self.techniques.next_event {
                    1.0
                } else {
                    let light_pdf = match self.emitters.light_of_object(found.object_index) {
                        Some(k) => {
                            self.emitters.pick(k)
                                * AreaLight::pdf_li(
                                    &found.object.shape,
                                    last_point,
                                    hit.point,
                                    hit.normal,
                                )
                        }
                        None => 0.0,
                    };
                    power(last_pdf, light_pdf)
                };
                if weight > 0.0 {
                    let first = (seen_through, in_medium);
                    add_found(&mut out, stored, first, beta * radiance * weight);
                }
            }
            if depth + 1 >= self.max_segments {
                break;
            }
            let wo_world = -ray.dir;
            let frame = SurfaceFrame::for_material(&hit, || found.surface(), wo_world, material);
            let wo = frame.to_local(wo_world);
            if self.techniques.next_event && material.stores_photons() {
                let at = Scatterer::Surface {
                    material,
                    frame: &frame,
                    wo,
                    normal: hit.normal,
                    media: found.object.media,
                };
                let value = self.next_event_in_media(hit.point, at, medium, rng);
                add_found(
                    &mut out,
                    stored + 1,
                    (seen_through, in_medium),
                    beta * value,
                );
            }
            let ctx = frame.context(BsdfContext::RADIANCE);
            if self.techniques.merge && material.stores_photons() {
                let at = (material, &frame, wo, hit.normal);
                self.merge_on_surface(&mut out, photons, hit.point, at, depth + 1, beta);
            }
            let Some((sample, dir)) = frame.sample(material, wo, ctx, rng) else {
                break;
            };
            beta *= sample.weight;
            if sample.lobe.contains(crate::bsdf::Lobes::TRANSMISSION) {
                eta_scale *= sample.eta * sample.eta;
            }
            depth += 1;
            if sample.is_delta() {
                seen_through |= stored == 0;
                last_delta = true;
            } else {
                last_delta = false;
                stored += 1;
                last_pdf = sample.pdf;
                last_point = hit.point;
            }
            medium = found.object.media.after(medium, dir, hit.normal);
            ray = Ray::spawn(hit.point, hit.normal, dir);
            if !positive(beta.max_element()) || !beta.is_finite() {
                break;
            }
            if !self.roulette(depth, &mut beta, eta_scale, rng) {
                break;
            }
        }
        sanitize_sample(&mut out);
        out
    }

    /// Russian roulette after `depth` scatterings (from the scene's `rr_depth` on): whether
    /// the path goes on, its weight raised by the survival probability if so.
    #[inline]
    fn roulette(&self, depth: u32, beta: &mut Rgb, eta_scale: f32, rng: &mut Rng) -> bool {
        if depth < self.scene.settings.rr_depth {
            return true;
        }
        let q = (*beta * eta_scale).max_element().min(0.95);
        if rng.next_f32() >= q {
            return false;
        }
        *beta /= q;
        true
    }

    /// The background and the lights at infinity a volumetric path that left the scene sees.
    fn escaped_in_media(
        &self,
        out: &mut PathSample,
        ray: &Ray,
        beta: Rgb,
        (depth, stored, first, last_delta): (u32, u32, (bool, bool), bool),
        last_pdf: f32,
    ) {
        let scene = self.scene;
        let hidden = depth == 0 && self.hide_emitters;
        if stored == 0 && !hidden {
            out.emission += beta * scene.background;
        }
        for &k in &self.seen_at_infinity {
            let radiance = scene.lights[k].radiance_at_infinity(ray.dir);
            if !positive(radiance.max_element()) {
                continue;
            }
            let weight = if last_delta {
                if hidden { 0.0 } else { 1.0 }
            } else if !self.techniques.path {
                0.0
            } else if !self.techniques.next_event {
                1.0
            } else {
                let light_pdf = self.emitters.pick(k) * scene.lights[k].pdf_li_direction(ray.dir);
                power(last_pdf, light_pdf)
            };
            if weight > 0.0 {
                add_found(out, stored, first, beta * radiance * weight);
            }
        }
    }

    /// Next-event estimation at a scattering at `p` (on a surface or in a medium), in the
    /// medium `medium` the path arrived in: one light chosen by flux, one point on it, the
    /// transmittance to it through null surfaces and media, weighed against the scattering's
    /// own sampling. The value is per unit of the path's weight.
    fn next_event_in_media(
        &self,
        p: Vec3,
        at: Scatterer<'_>,
        medium: Option<u32>,
        rng: &mut Rng,
    ) -> Rgb {
        let scene = self.scene;
        let (u_light, u) = (rng.next_f32(), (rng.next_f32(), rng.next_f32()));
        let Some(k) = self.emitters.choose(u_light) else {
            return Rgb::ZERO;
        };
        let light = &scene.lights[k];
        let Some(ls) = light.sample_li(scene, p, u) else {
            return Rgb::ZERO;
        };
        let (f, scatter_pdf, start) = match at {
            Scatterer::Surface {
                material,
                frame,
                wo,
                normal,
                media,
            } => {
                let wi = frame.to_local(ls.wi);
                if !frame.consistent(ls.wi, wi) {
                    return Rgb::ZERO;
                }
                let ctx = frame.context(BsdfContext::RADIANCE);
                let f = material.eval(wo, wi, ctx) * wi.z.abs();
                let pdf = material.pdf(wo, wi, ctx);
                (f, pdf, Some((normal, media)))
            }
            Scatterer::Medium { d_in, medium } => {
                let phase = scene.media[medium as usize].phase();
                let value = phase.eval(d_in, ls.wi);
                (Rgb::splat(value), phase.pdf(d_in, ls.wi), None)
            }
        };
        if !positive(f.max_element()) {
            return Rgb::ZERO;
        }
        let pick = self.emitters.pick(k);
        let weight = if ls.delta || !self.techniques.path || !is_hittable_light(light) {
            1.0
        } else {
            power(pick * ls.pdf, scatter_pdf)
        };
        let value = f * ls.contribution * (weight / pick);
        if !positive(value.max_element()) || !value.is_finite() {
            return Rgb::ZERO;
        }
        value * self.transmittance_to(p, start, &ls, medium, rng)
    }

    /// The fraction of light that travels from the light sample `ls` to `p` (on a surface of
    /// geometric normal `n` bounding the media `media`, `surface`; in a medium for `None`),
    /// arriving in `medium`: zero where
    /// a surface that scatters blocks it, else the product of the transmittances of the media
    /// it crosses, null surfaces changing the medium as they do for camera paths.
    pub(super) fn transmittance_to(
        &self,
        p: Vec3,
        surface: Option<(Vec3, MediumInterface)>,
        ls: &LightSample,
        mut medium: Option<u32>,
        rng: &mut Rng,
    ) -> Rgb {
        let scene = self.scene;
        let finite = ls.distance.is_finite();
        let leave = |from: Vec3, n: Option<Vec3>| -> (Ray, f32) {
            match (n, finite) {
                (Some(n), true) => Ray::spawn_to(from, n, ls.point),
                (Some(n), false) => (Ray::spawn(from, n, ls.wi), f32::INFINITY),
                (None, true) => (
                    Ray::new(from, ls.wi),
                    (ls.point - from).length() * (1.0 - 1e-4),
                ),
                (None, false) => (Ray::new(from, ls.wi), f32::INFINITY),
            }
        };
        if let Some((n, media)) = surface {
            // Leaving a surface that bounds a medium: the side the shadow ray goes to.
            medium = media.after(medium, ls.wi, n);
        }
        let (mut ray, mut remaining) = leave(p, surface.map(|(n, _)| n));
        let mut tr = Rgb::ONE;
        for _ in 0..MAX_CROSSINGS {
            let found = scene.intersect(&ray, remaining);
            let segment = found.as_ref().map_or(remaining, |f| f.hit.t);
            if let Some(m) = medium {
                tr *= scene.media[m as usize].transmittance(&ray, segment, rng);
                if !positive(tr.max_element()) {
                    return Rgb::ZERO;
                }
            }
            let Some(found) = found else {
                return tr;
            };
            if !matches!(scene.material_of(found.object), Material::Null(_)) {
                return Rgb::ZERO;
            }
            medium = found.object.media.after(medium, ray.dir, found.hit.normal);
            (ray, remaining) = leave(found.hit.point, Some(found.hit.normal));
        }
        Rgb::ZERO
    }
}

/// Adds light a path found with `stored` non-delta scatterings (the one it was found at
/// included): `emission` with none (an emitter seen directly or through delta scatterings);
/// `volume` when the first was in a medium (`first.1`); otherwise `direct` (or `specular`,
/// when the camera sees that scattering through delta ones, `first.0`) with one, `indirect`
/// with more.
#[inline]
fn add_found(out: &mut PathSample, stored: u32, first: (bool, bool), value: Rgb) {
    match (stored, first) {
        (0, _) => out.emission += value,
        (_, (_, true)) => out.volume += value,
        (1, (false, _)) => out.direct += value,
        (1, (true, _)) => out.specular += value,
        _ => out.indirect += value,
    }
}
