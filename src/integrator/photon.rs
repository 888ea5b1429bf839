//! The physically based camera pass: photon mapping after Jensen (1996, 2001).
//!
//! The light reaching a diffuse point `x` is split so that every light path is counted once:
//! - **direct** light from every light, with a shadow ray (area lights: one sample by area per
//!   camera sample);
//! - **caustics** (paths light → specular⁺ → x) from the caustic map, `Σ (ρ/π) Φ_p K(d)` with
//!   Simpson's kernel;
//! - **indirect** diffuse light (paths with a diffuse bounce before x) by a final gather: a few
//!   cosine-distributed rays from `x`, followed through specular surfaces to the first diffuse
//!   point `y`, where the global photon map (every photon landing but those of caustic paths)
//!   plus the caustic map estimate the radiance `y` sends back: all the light at `y`, the
//!   focused part from the map that holds it densely. Switchable off.
//!
//! Specular surfaces are followed from the camera: dielectrics split into a Fresnel-weighted
//! reflected and refracted ray (near the camera; deeper, one of the two is chosen by Russian
//! roulette), with the radiance through the interface scaled by η² (radiance, unlike photon
//! power, is compressed crossing into a denser medium), conductors mirror. Shadow rays are
//! blocked by glass: light through glass is what the caustic map carries.

use crate::color::Rgb;
use crate::geometry::{Frame, Ray, Vec3};
use crate::light::Light;
use crate::optics::{reflect, refract};
use crate::photon::estimate::radiance;
use crate::photon::map::{Neighbor, PhotonMap};
use crate::sampling::{Rng, cosine_hemisphere};
use crate::scene::Scene;
use std::f32::consts::PI;

/// Depth up to which a dielectric hit traces both the reflected and the refracted ray.
const SPLIT_DEPTH: u32 = 3;

/// Specular bounces a final-gather ray follows before giving up.
const GATHER_SPECULAR_BOUNCES: u32 = 8;

/// The photon maps the camera pass reads.
pub struct Maps<'a> {
    /// Photons that reached a diffuse surface through specular surfaces only.
    pub caustic: &'a PhotonMap,
    /// Every photon landing on a diffuse surface; `None` when the global map is off.
    pub global: Option<&'a PhotonMap>,
}

/// The physically based camera pass over one scene.
pub struct PhotonMapping<'a> {
    scene: &'a Scene,
    maps: Maps<'a>,
}

impl<'a> PhotonMapping<'a> {
    /// Prepares the pass.
    pub fn new(scene: &'a Scene, maps: Maps<'a>) -> Self {
        Self { scene, maps }
    }

    /// Radiance arriving along a camera ray.
    pub fn radiance(&self, ray: &Ray, rng: &mut Rng, scratch: &mut Vec<Neighbor>) -> Rgb {
        self.trace(ray, 0, rng, scratch)
    }

    fn trace(&self, ray: &Ray, depth: u32, rng: &mut Rng, scratch: &mut Vec<Neighbor>) -> Rgb {
        let scene = self.scene;
        let Some(found) = scene.intersect(ray, f32::INFINITY) else {
            return scene.background;
        };
        let hit = found.hit;
        let material = scene.material_of(found.object);
        let cos = ray.dir.dot(hit.normal);
        let front = cos < 0.0;
        let facing = if front { hit.normal } else { -hit.normal };
        // Interpolated mesh normals shade; the geometric one decides sides and offsets.
        let shading = orient(hit.shading_normal, facing);
        let lobes = material.lobes(cos.abs(), front);

        let mut color = Rgb::ZERO;
        if front && let Some(emitted) = found.object.emission {
            color += emitted;
        }
        if lobes.diffuse.max_element() > 0.0 {
            color += self.diffuse(hit.point, facing, shading, lobes.diffuse, rng, scratch);
        }
        if depth + 1 < scene.settings.max_depth {
            let mirror = lobes.mirror.max_element() > 0.0;
            let transmit = lobes.transmit.max_element() > 0.0;
            let reflected = |rng: &mut Rng, scratch: &mut Vec<Neighbor>| {
                let r = Ray::spawn(hit.point, hit.normal, reflect(ray.dir, shading));
                self.trace(&r, depth + 1, rng, scratch)
            };
            let refracted = |rng: &mut Rng, scratch: &mut Vec<Neighbor>| {
                match refract(ray.dir, shading, 1.0, 1.0 / lobes.eta) {
                    Some(dir) => {
                        let r = Ray::spawn(hit.point, hit.normal, dir);
                        self.trace(&r, depth + 1, rng, scratch) * (lobes.eta * lobes.eta)
                    }
                    // Total internal reflection: the transmitted share is reflected too.
                    None => reflected(rng, scratch),
                }
            };
            if mirror && transmit && depth >= SPLIT_DEPTH {
                let p_mirror = mean(lobes.mirror) / (mean(lobes.mirror) + mean(lobes.transmit));
                if rng.next_f32() < p_mirror {
                    color += lobes.mirror / p_mirror * reflected(rng, scratch);
                } else {
                    color += lobes.transmit / (1.0 - p_mirror) * refracted(rng, scratch);
                }
            } else {
                if mirror {
                    color += lobes.mirror * reflected(rng, scratch);
                }
                if transmit {
                    color += lobes.transmit * refracted(rng, scratch);
                }
            }
        }
        if !front {
            // The ray travelled inside this object: Beer–Lambert absorption.
            color *= material.transmittance(hit.t);
        }
        color
    }

    /// Light reflected by the diffuse part (albedo `albedo`) of the surface at `point`, whose
    /// geometric normal `normal` and shading normal `shading` face the viewer.
    fn diffuse(
        &self,
        point: Vec3,
        normal: Vec3,
        shading: Vec3,
        albedo: Rgb,
        rng: &mut Rng,
        scratch: &mut Vec<Neighbor>,
    ) -> Rgb {
        let settings = &self.scene.settings;
        let mut color = self.direct(point, normal, shading, albedo, rng);
        color += radiance(
            self.maps.caustic,
            point,
            normal,
            albedo,
            settings.gather_count,
            settings.gather_radius,
            scratch,
        );
        if let Some(global) = self.maps.global {
            let rays = settings.final_gather_rays.max(1);
            let frame = Frame::from_normal(shading);
            let mut sum = Rgb::ZERO;
            for _ in 0..rays {
                let dir = frame.to_world(cosine_hemisphere(rng.next_f32(), rng.next_f32()));
                if dir.dot(normal) <= 0.0 {
                    // Below the true surface: a shading-normal artefact, not light.
                    continue;
                }
                let ray = Ray::spawn(point, normal, dir);
                sum += self.gather(global, ray, rng, scratch);
            }
            // Cosine-weighted directions: (ρ/π) L cos θ / (cos θ / π) = ρ L per ray.
            color += albedo * sum / rays as f32;
        }
        color
    }

    /// Radiance arriving along a final-gather ray: followed through specular surfaces (one
    /// lobe chosen by its weight) to the first diffuse surface, where the global map answers.
    /// Emitters seen this way add nothing: direct light already counts them.
    fn gather(
        &self,
        global: &PhotonMap,
        mut ray: Ray,
        rng: &mut Rng,
        scratch: &mut Vec<Neighbor>,
    ) -> Rgb {
        let scene = self.scene;
        let mut throughput = Rgb::ONE;
        for _ in 0..GATHER_SPECULAR_BOUNCES {
            let Some(found) = scene.intersect(&ray, f32::INFINITY) else {
                return Rgb::ZERO;
            };
            let hit = found.hit;
            let material = scene.material_of(found.object);
            let cos = ray.dir.dot(hit.normal);
            let front = cos < 0.0;
            let facing = if front { hit.normal } else { -hit.normal };
            if !front {
                throughput *= material.transmittance(hit.t);
            }
            let lobes = material.lobes(cos.abs(), front);
            if lobes.diffuse.max_element() > 0.0 {
                // (A classic material with a mirror part as well ends the gather here too: the
                // maps already hold the light its diffuse part reflects.) The global map holds
                // no caustic paths; the caustic map adds them, at its own density.
                let settings = &scene.settings;
                let indirect = radiance(
                    global,
                    hit.point,
                    facing,
                    lobes.diffuse,
                    settings.global_gather_count,
                    settings.gather_radius,
                    scratch,
                );
                let caustic = radiance(
                    self.maps.caustic,
                    hit.point,
                    facing,
                    lobes.diffuse,
                    settings.gather_count,
                    settings.gather_radius,
                    scratch,
                );
                return throughput * (indirect + caustic);
            }
            let p_mirror = mean(lobes.mirror);
            let p_transmit = mean(lobes.transmit);
            let xi = rng.next_f32();
            let dir = if xi < p_mirror {
                throughput *= lobes.mirror / p_mirror;
                reflect(ray.dir, facing)
            } else if xi < p_mirror + p_transmit {
                throughput *= lobes.transmit / p_transmit;
                match refract(ray.dir, hit.normal, 1.0, 1.0 / lobes.eta) {
                    Some(d) => {
                        throughput *= lobes.eta * lobes.eta;
                        d
                    }
                    None => reflect(ray.dir, facing),
                }
            } else {
                return Rgb::ZERO;
            };
            ray = Ray::spawn(hit.point, hit.normal, dir);
        }
        Rgb::ZERO
    }

    /// Direct light at a diffuse point, with shadow rays.
    fn direct(&self, point: Vec3, normal: Vec3, shading: Vec3, albedo: Rgb, rng: &mut Rng) -> Rgb {
        let scene = self.scene;
        let brdf = albedo * (1.0 / PI);
        let mut color = Rgb::ZERO;
        for light in &scene.lights {
            let (target, intensity_over_d2) = match light {
                Light::Point(l) => {
                    let d2 = (l.position - point).length_squared();
                    (l.position, l.intensity / d2)
                }
                Light::Spot(l) => {
                    let to_point = point - l.position;
                    let d2 = to_point.length_squared();
                    let falloff = l.falloff(to_point.dot(l.frame.n) / d2.sqrt());
                    if falloff <= 0.0 {
                        continue;
                    }
                    (l.position, l.intensity * (falloff / d2))
                }
                Light::Area(l) => {
                    let shape = &scene.objects[l.object].shape;
                    let (Some(area), Some((y, n_y))) =
                        (shape.area(), shape.sample(rng.next_f32(), rng.next_f32()))
                    else {
                        continue;
                    };
                    let to_light = y - point;
                    let d2 = to_light.length_squared();
                    let cos_light = -to_light.dot(n_y) / d2.sqrt();
                    if cos_light <= 0.0 {
                        continue;
                    }
                    // Sampling by area: pdf 1/A, solid-angle Jacobian cos_light / d².
                    (y, l.radiance * (area * cos_light / d2))
                }
            };
            let to_light = target - point;
            if normal.dot(to_light) <= 0.0 || shading.dot(to_light) <= 0.0 {
                continue;
            }
            let (shadow, dist) = Ray::spawn_to(point, normal, target);
            if scene.occluded(&shadow, dist) {
                continue;
            }
            color += brdf * intensity_over_d2 * shading.dot(shadow.dir);
        }
        color
    }
}

/// `n` turned to the side of `side`.
#[inline]
fn orient(n: Vec3, side: Vec3) -> Vec3 {
    if n.dot(side) < 0.0 { -n } else { n }
}

#[inline]
fn mean(c: Rgb) -> f32 {
    (c.x + c.y + c.z) * (1.0 / 3.0)
}
