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

use crate::bsdf::{BsdfContext, Lobes, SurfaceFrame, Uniforms};
use crate::color::Rgb;
use crate::geometry::{Hit, Ray, Vec3};
use crate::material::Material;
use crate::photon::estimate::reflected_radiance;
use crate::photon::map::{Neighbor, PhotonMap};
use crate::sampling::Rng;
use crate::scene::Scene;
use crate::texture::TexPoint;

mod passes;
pub use passes::render;

/// Depth up to which a dielectric hit traces both the reflected and the refracted ray.
const SPLIT_DEPTH: u32 = 3;

/// Specular bounces a final-gather ray follows before giving up.
const GATHER_SPECULAR_BOUNCES: u32 = 8;

/// The BSDF's diffuse and glossy lobes only: the delta ones are followed as rays.
const DENSITY: BsdfContext = BsdfContext::RADIANCE.only(Lobes::NON_DELTA);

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

/// A hit's material in its local frame, seen from the direction the ray came from.
struct Surface<'s> {
    material: &'s Material,
    frame: SurfaceFrame,
    /// Towards the viewer, local frame.
    wo: Vec3,
}

impl<'s> Surface<'s> {
    fn at(material: &'s Material, found: &crate::scene::SceneHit, ray_dir: Vec3) -> Self {
        let frame = SurfaceFrame::for_material(&found.hit, || found.surface(), -ray_dir, material);
        let wo = frame.to_local(-ray_dir);
        Self {
            material,
            frame,
            wo,
        }
    }

    /// `f(wo, wi)` of the density lobes for light from the world direction `wi`, zero where
    /// the shading and geometric normals disagree about its side.
    #[inline]
    fn f(&self, wi_world: Vec3) -> Rgb {
        let wi = self.frame.to_local(wi_world);
        if !self.frame.consistent(wi_world, wi) {
            return Rgb::ZERO;
        }
        self.material.eval(self.wo, wi, self.frame.context(DENSITY))
    }
}

impl<'a> PhotonMapping<'a> {
    /// Prepares the pass.
    pub fn new(scene: &'a Scene, maps: Maps<'a>) -> Self {
        Self { scene, maps }
    }

    /// Radiance arriving along a camera ray.
    pub fn radiance(&self, ray: &Ray, rng: &mut Rng, scratch: &mut Vec<Neighbor>) -> Rgb {
        if self.scene.settings.no_radiance {
            // Paths of no segment (Mitsuba's `max_depth` 0): nothing reaches the camera.
            return Rgb::ZERO;
        }
        self.trace(ray, 0, rng, scratch)
    }

    fn trace(&self, ray: &Ray, depth: u32, rng: &mut Rng, scratch: &mut Vec<Neighbor>) -> Rgb {
        let scene = self.scene;
        let Some(found) = scene.intersect(ray, f32::INFINITY) else {
            // The camera, directly (unless emitters are hidden) or through mirrors and glass,
            // sees the lights at infinity (their light on diffuse surfaces is next-event
            // estimated there instead).
            if depth == 0 && scene.settings.hide_emitters {
                return scene.background;
            }
            let sky: Rgb = (scene.lights.iter())
                .map(|l| l.radiance_at_infinity(ray.dir))
                .sum();
            return scene.background + sky;
        };
        let hit = found.hit;
        let material = scene.material_of(found.object);
        let front = ray.dir.dot(hit.normal) < 0.0;
        let surface = Surface::at(material, &found, ray.dir);

        let mut color = Rgb::ZERO;
        if front && let Some(emitted) = &found.object.emission {
            color += emitted.eval_with(|| TexPoint::new(found.surface().uv, found.hit.prim));
        }
        // With `max_depth` 0 the path ends at the emitter it sees: no light on surfaces.
        if material.stores_photons() && depth < scene.settings.max_depth {
            color += self.diffuse(&hit, &surface, rng, scratch);
        }
        if depth + 1 < scene.settings.max_depth {
            let branches =
                material.delta_branches(surface.wo, surface.frame.context(BsdfContext::RADIANCE));
            let live = branches.len();
            let follow = |branch: &crate::material::DeltaBranch,
                          rng: &mut Rng,
                          scratch: &mut Vec<Neighbor>| {
                let wi = surface.frame.to_world(branch.wi);
                if !surface.frame.consistent(wi, branch.wi) {
                    return Rgb::ZERO;
                }
                let r = Ray::spawn(hit.point, hit.normal, wi);
                self.trace(&r, depth + 1, rng, scratch)
            };
            if live >= 2 && depth >= SPLIT_DEPTH {
                // Deep in the tree: one branch, chosen by its weight (Russian roulette).
                let total: f32 = branches.iter().map(|b| mean(b.weight)).sum();
                let mut xi = rng.next_f32() * total;
                let chosen = branches
                    .iter()
                    .find(|b| {
                        xi -= mean(b.weight);
                        xi < 0.0
                    })
                    .or(branches.iter().last());
                if let Some(b) = chosen {
                    let p = mean(b.weight) / total;
                    color += b.weight / p * follow(b, rng, scratch);
                }
            } else {
                for branch in branches.iter() {
                    color += branch.weight * follow(branch, rng, scratch);
                }
            }
        }
        if !front {
            // The ray travelled inside this object: Beer–Lambert absorption.
            color *= material.transmittance(hit.t);
        }
        color
    }

    /// Light reflected by the density lobes (diffuse and glossy) of the surface at `hit`.
    fn diffuse(
        &self,
        hit: &Hit,
        surface: &Surface,
        rng: &mut Rng,
        scratch: &mut Vec<Neighbor>,
    ) -> Rgb {
        let settings = &self.scene.settings;
        let mut color = self.direct(hit, surface, rng);
        color += self.caustic(hit, surface, scratch);
        if let Some(global) = self.maps.global {
            let rays = settings.final_gather_rays.max(1);
            let mut sum = Rgb::ZERO;
            for _ in 0..rays {
                let u = Uniforms::draw(rng);
                let ctx = surface.frame.context(DENSITY);
                let Some(s) = surface.material.sample(surface.wo, u, ctx) else {
                    continue;
                };
                let dir = surface.frame.to_world(s.wi);
                if !surface.frame.consistent(dir, s.wi) {
                    // Below the true surface: a shading-normal artefact, not light.
                    continue;
                }
                let ray = Ray::spawn(hit.point, hit.normal, dir);
                sum += s.weight * self.gather(global, ray, rng, scratch);
            }
            color += sum / rays as f32;
        }
        color
    }

    /// Light the caustic map says the surface at `hit` reflects (its `gather_count` nearest
    /// photons within `gather_radius`).
    fn caustic(&self, hit: &Hit, surface: &Surface, scratch: &mut Vec<Neighbor>) -> Rgb {
        let settings = &self.scene.settings;
        reflected_radiance(
            self.maps.caustic,
            hit.point,
            surface.frame.geometric,
            settings.gather_count,
            settings.gather_radius,
            scratch,
            |wi| surface.f(wi),
        )
    }

    /// Radiance arriving along a final-gather ray: followed through specular surfaces (one
    /// lobe sampled) to the first surface that stores photons, where the global map answers.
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
            if ray.dir.dot(hit.normal) > 0.0 {
                throughput *= material.transmittance(hit.t);
            }
            let surface = Surface::at(material, &found, ray.dir);
            if material.stores_photons() {
                // (A material with delta lobes as well ends the gather here too: the maps
                // already hold the light its density lobes reflect.) The global map holds no
                // caustic paths; the caustic map adds them, at its own density.
                let settings = &scene.settings;
                let facing = surface.frame.geometric;
                let indirect = reflected_radiance(
                    global,
                    hit.point,
                    facing,
                    settings.global_gather_count,
                    settings.gather_radius,
                    scratch,
                    |wi| surface.f(wi),
                );
                let caustic = self.caustic(&hit, &surface, scratch);
                return throughput * (indirect + caustic);
            }
            let u = Uniforms {
                lobe: rng.next_f32(),
                dir: (0.5, 0.5),
            };
            let ctx = surface.frame.context(BsdfContext::RADIANCE);
            let Some(s) = material.sample(surface.wo, u, ctx) else {
                return Rgb::ZERO;
            };
            let dir = surface.frame.to_world(s.wi);
            if !surface.frame.consistent(dir, s.wi) {
                return Rgb::ZERO;
            }
            throughput *= s.weight;
            ray = Ray::spawn(hit.point, hit.normal, dir);
        }
        Rgb::ZERO
    }

    /// Direct light at a point, with shadow rays, through the density lobes.
    fn direct(&self, hit: &Hit, surface: &Surface, rng: &mut Rng) -> Rgb {
        let scene = self.scene;
        let mut color = Rgb::ZERO;
        for light in &scene.lights {
            let u = (rng.next_f32(), rng.next_f32());
            let Some(ls) = light.sample_li(scene, hit.point, u) else {
                continue;
            };
            let f = surface.f(ls.wi);
            if f.max_element() <= 0.0 {
                continue;
            }
            let cos = surface.frame.frame.n.dot(ls.wi).abs();
            let (shadow, dist) = ls.shadow_ray(hit.point, hit.normal);
            if scene.occluded(&shadow, dist) {
                continue;
            }
            color += f * ls.contribution * cos;
        }
        color
    }
}

#[inline]
fn mean(c: Rgb) -> f32 {
    (c.x + c.y + c.z) * (1.0 / 3.0)
}
