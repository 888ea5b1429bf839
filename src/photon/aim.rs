//! Projection maps (Jensen 1996): point and spot lights aim caustic photons only at the cones
//! that hold specular objects, instead of spending them on directions that can never make a
//! caustic.
//!
//! Each specular object's bounding sphere, seen from the light, is a cone of directions. A
//! photon picks cone j with probability Ω_j / ΣΩ and a direction uniformly inside it, so its
//! density over directions is `m(ω) / ΣΩ` where `m(ω)` counts the cones that hold ω; carrying
//! `I(ω) · ΣΩ / (m(ω) · N)` it estimates the light's emission over the union of the cones
//! without bias. Directions outside every cone meet no specular object first, so they carry no
//! caustic: leaving them out changes the expected caustic not at all and its noise a great
//! deal (in the seed scene only 1.3 % of isotropic photons reach the glass ball).

use crate::geometry::{Frame, Vec3};
use crate::sampling::uniform_cone;
use crate::scene::Scene;
use std::f32::consts::PI;

/// One cone of directions from the light.
#[derive(Clone, Copy, Debug)]
struct Cone {
    frame: Frame,
    cos_max: f32,
    solid_angle: f32,
}

/// The directions from one light position toward the scene's specular objects.
#[derive(Clone, Debug)]
pub struct ProjectionMap {
    cones: Vec<Cone>,
    /// Cumulative solid angles, for picking a cone.
    cumulative: Vec<f32>,
    total_solid_angle: f32,
}

impl ProjectionMap {
    /// The cones toward every specular (mirroring or transmitting) object as seen from
    /// `position`; `None` when aiming cannot help: an unbounded specular object (a mirror
    /// plane), the light inside an object's bounding sphere, or cones that together cover most
    /// of the sphere of directions anyway.
    pub fn toward_specular_objects(scene: &Scene, position: Vec3) -> Option<Self> {
        let mut cones = Vec::new();
        for object in &scene.objects {
            let material = scene.material_of(object);
            if !material.is_specular() {
                continue;
            }
            let bounds = object.shape.bounds()?;
            let center = bounds.center();
            // A little margin so that rounding never clips a grazing photon.
            let radius = 0.5 * (bounds.max - bounds.min).length() * 1.001;
            let to_center = center - position;
            let distance = to_center.length();
            if distance <= radius {
                return None;
            }
            let sin_max = radius / distance;
            let cos_max = (1.0 - sin_max * sin_max).max(0.0).sqrt();
            cones.push(Cone {
                frame: Frame::from_normal(to_center / distance),
                cos_max,
                solid_angle: 2.0 * PI * (1.0 - cos_max),
            });
        }
        if cones.is_empty() {
            // Nothing specular: no photon can make a caustic.
            return Some(Self {
                cones,
                cumulative: Vec::new(),
                total_solid_angle: 0.0,
            });
        }
        let mut cumulative = Vec::with_capacity(cones.len());
        let mut total = 0.0;
        for c in &cones {
            total += c.solid_angle;
            cumulative.push(total);
        }
        if total >= 2.0 * PI {
            return None;
        }
        Some(Self {
            cones,
            cumulative,
            total_solid_angle: total,
        })
    }

    /// Solid angle of all the cones together (counting overlaps as often as they occur).
    pub fn total_solid_angle(&self) -> f32 {
        self.total_solid_angle
    }

    /// A direction from three uniform numbers, with the factor `ΣΩ / m(ω)` that turns the
    /// light's intensity in that direction into the photon's share of flux (before dividing by
    /// the photon count). `None` if there are no cones.
    pub fn sample(&self, u: f32, v: f32, pick: f32) -> Option<(Vec3, f32)> {
        let last = *self.cumulative.last()?;
        let target = pick * last;
        let j = self
            .cumulative
            .partition_point(|&c| c <= target)
            .min(self.cones.len() - 1);
        let cone = &self.cones[j];
        let dir = cone.frame.to_world(uniform_cone(u, v, cone.cos_max));
        let covering = self
            .cones
            .iter()
            .filter(|c| c.frame.n.dot(dir) >= c.cos_max)
            .count()
            .max(1);
        Some((dir, self.total_solid_angle / covering as f32))
    }
}

/// Most specular objects an area light aims at from each of its points: beyond this, working
/// out the cones for every photon costs more than the photons it saves.
pub const MAX_AREA_TARGETS: usize = 32;

/// The bounding spheres of the specular objects, for aiming from a different point for every
/// photon (area lights: Jensen's projection maps, evaluated per emission point).
#[derive(Clone, Debug)]
pub struct Targets {
    spheres: Vec<(Vec3, f32)>,
}

impl Targets {
    /// The specular objects' bounding spheres; `None` when there are too many, or one is
    /// unbounded (a mirror plane), so that aiming cannot help.
    pub fn of(scene: &Scene) -> Option<Self> {
        let mut spheres = Vec::new();
        for object in &scene.objects {
            if !scene.material_of(object).is_specular() {
                continue;
            }
            let bounds = object.shape.bounds()?;
            let radius = 0.5 * (bounds.max - bounds.min).length() * 1.001;
            spheres.push((bounds.center(), radius));
        }
        (spheres.len() <= MAX_AREA_TARGETS).then_some(Self { spheres })
    }

    /// A direction from `position` towards the targets, from three uniform numbers, with the
    /// factor `ΣΩ / m(ω)` (as [`ProjectionMap::sample`]); `Err(())` when aiming cannot help
    /// from there (`position` inside a bounding sphere, or the cones covering a hemisphere),
    /// `Ok(None)` when there is nothing to aim at.
    #[allow(clippy::result_unit_err)]
    pub fn sample_from(
        &self,
        position: Vec3,
        u: f32,
        v: f32,
        pick: f32,
    ) -> Result<Option<(Vec3, f32)>, ()> {
        let mut cones = [Cone {
            frame: Frame::from_normal(Vec3::Z),
            cos_max: 1.0,
            solid_angle: 0.0,
        }; MAX_AREA_TARGETS];
        let mut total = 0.0;
        for (cone, &(center, radius)) in cones.iter_mut().zip(&self.spheres) {
            let to_center = center - position;
            let distance = to_center.length();
            if distance <= radius {
                return Err(());
            }
            let sin_max = radius / distance;
            let cos_max = (1.0 - sin_max * sin_max).max(0.0).sqrt();
            let solid_angle = 2.0 * PI * (1.0 - cos_max);
            *cone = Cone {
                frame: Frame::from_normal(to_center / distance),
                cos_max,
                solid_angle,
            };
            total += solid_angle;
        }
        let cones = &cones[..self.spheres.len()];
        if cones.is_empty() {
            return Ok(None);
        }
        if total >= 2.0 * PI {
            return Err(());
        }
        let target = pick * total;
        let mut cumulative = 0.0;
        let mut chosen = cones.len() - 1;
        for (j, c) in cones.iter().enumerate() {
            cumulative += c.solid_angle;
            if target < cumulative {
                chosen = j;
                break;
            }
        }
        let cone = &cones[chosen];
        let dir = cone.frame.to_world(uniform_cone(u, v, cone.cos_max));
        let covering = cones
            .iter()
            .filter(|c| c.frame.n.dot(dir) >= c.cos_max)
            .count()
            .max(1);
        Ok(Some((dir, total / covering as f32)))
    }
}
