//! The lights as the combined integrator samples them: which light a light path or a
//! next-event sample takes (in proportion to flux, the same choice for both, so that the
//! weights compare like with like), how a light path leaves it, and the densities with which
//! the other techniques would have found the same light point.
//!
//! A light path leaves its light by one of two strategies, picked with equal probability where
//! both exist: the light's own emission, over all its directions, or the aimed one of the
//! caustic photons (projection maps towards the specular objects, [`crate::light::aim`]). Its
//! density is the mixture of the two, so light tracing and merging see the glass as densely as
//! the photon map always has, and still every direction the light sends light in.

use crate::color::{Rgb, luminance};
use crate::geometry::{Ray, Vec3};
use crate::light::aim::Emission;
use crate::light::emission_for;
use crate::light::{AreaLight, Light, LightSample};
use crate::photon::aim::Targets;
use crate::sampling::Rng;
use crate::scene::Scene;

/// The lights of one scene, prepared for the combined integrator.
pub struct Emitters {
    /// Probability of choosing each light.
    pick: Vec<f32>,
    /// Running sums of `pick`.
    cdf: Vec<f32>,
    /// Each light's own emission (`None`: it sends no light into the scene).
    own: Vec<Option<Emission>>,
    /// Each light's aimed emission, where it differs from its own.
    aimed: Vec<Option<Emission>>,
    /// The light each object's emission is, by object index.
    light_of_object: Vec<Option<usize>>,
}

/// A ray leaving a light, with what a light path starts from.
pub struct Emitted {
    /// The ray into the scene.
    pub ray: Ray,
    /// Where it left (the entry point for a light at infinity).
    pub point: Vec3,
    /// Flux weight of the path: emitted radiance · cos / (choice · densities).
    pub throughput: Rgb,
    /// The light side's density of the path's first vertex (its light point): choice times
    /// position density for a light in the scene, 1 for a light at infinity (whose density
    /// is in [`Emitted::direction_pdf`]).
    pub fwd0: f32,
    /// Density of the ray's direction, per solid angle (for a light at infinity: direction
    /// times entry-point density, per unit area across the ray).
    pub direction_pdf: f32,
    /// `|cos|` between the ray and the light's surface (1 for the others).
    pub cos: f32,
    /// Whether the light is at infinity (its first vertex a direction, not a point).
    pub infinite: bool,
    /// Density of the light point under next-event estimation (see [`LightEnd::nee`]).
    pub nee0: f32,
    /// Whether a camera path can hit the light point (an area light, or a light at infinity
    /// with a density of directions).
    pub hittable: bool,
}

/// The light side's densities of a light point another technique found (a camera path's
/// hit, or a next-event sample).
#[derive(Clone, Copy, Debug)]
pub struct LightEnd {
    /// Density of the light point under light paths (see [`Emitted::fwd0`]).
    pub fwd0: f32,
    /// Density of the direction towards the next vertex under light paths (per solid angle;
    /// per area across the ray for a light at infinity).
    pub direction_pdf: f32,
    /// Density of the light point under next-event estimation (choice included; per area for
    /// a light in the scene, per solid angle for a light at infinity).
    pub nee: f32,
}

impl Emitters {
    /// The lights of `scene`, their choice in proportion to flux.
    pub fn new(scene: &Scene) -> Self {
        let fluxes: Vec<f32> = (scene.lights.iter())
            .map(|l| luminance(l.flux(scene)).max(0.0))
            .map(|f| if f.is_finite() { f } else { 0.0 })
            .collect();
        let targets = Targets::of(scene);
        let own: Vec<Option<Emission>> = (scene.lights.iter())
            .map(|l| emission_for(scene, l, false, None))
            .collect();
        let aimed: Vec<Option<Emission>> = (scene.lights.iter())
            .zip(&own)
            .map(|(l, own)| {
                own.as_ref()?;
                if !scene.settings.photon_aiming {
                    return None;
                }
                match emission_for(scene, l, true, targets.as_ref())? {
                    Emission::Everywhere => None,
                    Emission::FromInfinity(disc) if !disc.is_aimed() => None,
                    aimed => Some(aimed),
                }
            })
            .collect();
        let total: f32 = (fluxes.iter().zip(&own))
            .filter(|(_, e)| e.is_some())
            .map(|(f, _)| f)
            .sum();
        let pick: Vec<f32> = (fluxes.iter().zip(&own))
            .map(|(f, e)| match e {
                Some(_) if total > 0.0 => f / total,
                _ => 0.0,
            })
            .collect();
        let mut running = 0.0;
        let cdf = pick
            .iter()
            .map(|p| {
                running += p;
                running
            })
            .collect();
        let mut light_of_object = vec![None; scene.objects.len()];
        for (k, light) in scene.lights.iter().enumerate() {
            if let Light::Area(a) = light
                && let Some(slot) = light_of_object.get_mut(a.object)
            {
                *slot = Some(k);
            }
        }
        Self {
            pick,
            cdf,
            own,
            aimed,
            light_of_object,
        }
    }

    /// Whether any light sends light into the scene.
    pub fn any(&self) -> bool {
        self.pick.iter().any(|p| *p > 0.0)
    }

    /// Probability of choosing light `k`.
    pub fn pick(&self, k: usize) -> f32 {
        self.pick.get(k).copied().unwrap_or(0.0)
    }

    /// The light the uniform number `u` chooses.
    pub fn choose(&self, u: f32) -> Option<usize> {
        let total = *self.cdf.last()?;
        if total <= 0.0 {
            return None;
        }
        let target = u * total;
        let k = self.cdf.partition_point(|c| *c <= target);
        let k = k.min(self.cdf.len() - 1);
        // Never a light that cannot be chosen (a zero-width step at the end).
        (self.pick[k] > 0.0)
            .then_some(k)
            .or_else(|| (0..self.pick.len()).rev().find(|&i| self.pick[i] > 0.0))
    }

    /// The light an object's emission belongs to.
    pub fn light_of_object(&self, object: usize) -> Option<usize> {
        self.light_of_object.get(object).copied().flatten()
    }

    /// A ray leaving light `k`, from the stratified pair `u` and further numbers of `rng`.
    pub fn emit(&self, scene: &Scene, k: usize, u: (f32, f32), rng: &mut Rng) -> Option<Emitted> {
        let light = &scene.lights[k];
        let own = self.own[k].as_ref()?;
        let aimed = self.aimed[k].as_ref();
        let strategy = match aimed {
            Some(a) if rng.next_f32() < 0.5 => a,
            _ => own,
        };
        let sample = light.sample_emission(scene, strategy, u, rng)?;
        let dir = sample.ray.dir;
        let (position, direction) = self.mixture(scene, k, sample.point, sample.normal, dir);
        let pick = self.pick[k];
        let density = pick * position * direction;
        if density.is_nan() || density <= 0.0 || !density.is_finite() {
            return None;
        }
        let throughput = sample.radiance * (sample.cos / density);
        let infinite = light.is_infinite();
        let hittable = matches!(light, Light::Area(_)) || light.is_seen_at_infinity();
        // Next-event estimation picks an area light's points uniformly by area, as emission
        // does; a light at infinity's directions by its own density; delta lights are Diracs.
        let nee = match light {
            Light::Area(_) => position,
            _ if light.is_seen_at_infinity() => light.pdf_li_direction(-dir),
            _ => 1.0,
        };
        Some(Emitted {
            nee0: pick * nee,
            hittable,
            ray: sample.ray,
            point: sample.point,
            throughput,
            fwd0: if infinite { 1.0 } else { pick * position },
            direction_pdf: if infinite {
                position * direction
            } else {
                direction
            },
            cos: sample.cos.abs(),
            infinite,
        })
    }

    /// The densities of a ray leaving light `k` at `point` (outward normal `normal`) along
    /// `dir` under the light paths' mixture of strategies: per position and per direction for
    /// a light in the scene; for a light at infinity the position density is the entry
    /// point's, and the two are mixed as a product (returned as `(1, product)`).
    fn mixture(&self, scene: &Scene, k: usize, point: Vec3, normal: Vec3, dir: Vec3) -> (f32, f32) {
        let light = &scene.lights[k];
        let Some(own) = self.own[k].as_ref() else {
            return (0.0, 0.0);
        };
        let own_pdf = light.pdf_emission(scene, own, point, normal, dir);
        let Some(aimed) = self.aimed[k].as_ref() else {
            if light.is_infinite() {
                return (1.0, own_pdf.position * own_pdf.direction);
            }
            return (own_pdf.position, own_pdf.direction);
        };
        let aimed_pdf = light.pdf_emission(scene, aimed, point, normal, dir);
        if light.is_infinite() {
            let product = 0.5
                * (own_pdf.position * own_pdf.direction + aimed_pdf.position * aimed_pdf.direction);
            (1.0, product)
        } else {
            // Aimed or not, the point on a light in the scene is drawn alike.
            (
                own_pdf.position,
                0.5 * (own_pdf.direction + aimed_pdf.direction),
            )
        }
    }

    /// The light side's densities of the point `y` (outward normal `n_y`) of area light `k`,
    /// reached from `x` (the vertex before it on the camera's side).
    pub fn area_end(&self, scene: &Scene, k: usize, x: Vec3, y: Vec3, n_y: Vec3) -> LightEnd {
        let pick = self.pick(k);
        let to_x = x - y;
        let d2 = to_x.length_squared();
        let dir = to_x / d2.sqrt();
        let (position, direction) = self.mixture(scene, k, y, n_y, dir);
        let nee = match &scene.lights[k] {
            Light::Area(l) => {
                let shape = &scene.objects[l.object].shape;
                let cos = n_y.dot(dir).abs();
                AreaLight::pdf_li(shape, x, y, n_y) * cos / d2
            }
            _ => 0.0,
        };
        LightEnd {
            fwd0: pick * position,
            direction_pdf: direction,
            nee: pick * nee,
        }
    }

    /// The light side's densities of light `k` at infinity seen along the unit direction `d`
    /// (towards the light).
    pub fn infinite_end(&self, scene: &Scene, k: usize, from: Vec3, d: Vec3) -> LightEnd {
        let pick = self.pick(k);
        let (_, product) = self.mixture(scene, k, from, -d, -d);
        LightEnd {
            fwd0: 1.0,
            direction_pdf: product,
            nee: pick * scene.lights[k].pdf_li_direction(d),
        }
    }

    /// The light side's densities of a next-event sample `ls` of light `k` taken from `x`.
    pub fn sample_end(&self, scene: &Scene, k: usize, x: Vec3, ls: &LightSample) -> LightEnd {
        let light = &scene.lights[k];
        let pick = self.pick(k);
        if light.is_infinite() {
            let (_, product) = self.mixture(scene, k, x, -ls.wi, -ls.wi);
            let nee = if ls.delta { 1.0 } else { ls.pdf };
            return LightEnd {
                fwd0: 1.0,
                direction_pdf: product,
                nee: pick * nee,
            };
        }
        let (position, direction) = self.mixture(scene, k, ls.point, ls.normal, -ls.wi);
        let nee = if ls.delta {
            1.0
        } else {
            let cos = ls.normal.dot(ls.wi).abs();
            ls.pdf * cos / (ls.distance * ls.distance)
        };
        LightEnd {
            fwd0: pick * position,
            direction_pdf: direction,
            nee: pick * nee,
        }
    }
}
