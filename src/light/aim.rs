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
//!
//! Lights at infinity have no position to aim from: their photons enter the scene through a
//! disc perpendicular to their direction that covers the scene's bounding sphere (pbrt-v4's
//! and Mitsuba's approach), and for caustic photons only through the parts of it that the
//! specular objects' bounding spheres cover ([`EntryDisc`]), by the same argument.
//!
//! Each of these is a sampler with its own density (`pdf`, `pdf_from`), which
//! [`crate::light::Light::sample_emission`] composes with the light's emission: an
//! [`Emission`] names the strategy a light's photons use, and
//! [`crate::light::Light::pdf_emission`] reports the densities of the strategy, so an
//! estimator that weighs techniques against each other knows what the aimed photons sampled.

use super::sample::EmissionSample;
use super::scene_view::{SceneSphere, SceneView};
use crate::color::Rgb;
use crate::geometry::{Frame, Ray, Vec3};
use crate::sampling::{uniform_cone, uniform_disk};
use std::f32::consts::PI;

/// How a light sends out one pass's photons: the strategy
/// [`Light::sample_emission`](super::Light::sample_emission) samples
/// with.
#[derive(Clone, Debug)]
pub enum Emission {
    /// Over all its directions, with the light's own density.
    Everywhere,
    /// Only toward the specular objects (point, spot and projector lights).
    Aimed(ProjectionMap),
    /// Only toward the specular objects, aimed afresh from each emission point (area lights).
    AimedFromSurface(Targets),
    /// Through a disc covering the scene, perhaps only the parts of it in front of the
    /// specular objects (lights at infinity).
    FromInfinity(EntryDisc),
}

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
    pub fn toward_specular_objects(scene: &impl SceneView, position: Vec3) -> Option<Self> {
        let mut cones = Vec::new();
        for object in scene.objects() {
            let material = scene.material_of(object);
            if !material.is_specular() {
                continue;
            }
            let bounds = object.shape.bounds()?;
            let center = bounds.center();
            // A little margin so that rounding never clips a grazing photon.
            let radius = 0.5 * (bounds.max - bounds.min).length() * 1.001;
            let seen = SeenCone::of(position, (center, radius))?;
            cones.push(Cone {
                frame: Frame::from_normal(seen.axis),
                cos_max: seen.cos_max,
                solid_angle: seen.solid_angle,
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

    /// The solid-angle density with which [`ProjectionMap::sample`] picks the unit direction
    /// `dir`: `m(ω) / ΣΩ`, 0 outside every cone (or without cones).
    pub fn pdf(&self, dir: Vec3) -> f32 {
        if self.cones.is_empty() {
            return 0.0;
        }
        let covering = self
            .cones
            .iter()
            .filter(|c| c.frame.n.dot(dir) >= c.cos_max)
            .count();
        covering as f32 / self.total_solid_angle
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
    pub fn of(scene: &impl SceneView) -> Option<Self> {
        let mut spheres = Vec::new();
        for object in scene.objects() {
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
        let total = self.solid_angle_from(position)?;
        let target = pick * total;
        let mut cumulative = 0.0;
        // The first cone whose running sum passes the target (the last one if rounding
        // keeps the sum below it).
        let mut chosen = None;
        for c in self.cones_from(position) {
            chosen = Some(c);
            cumulative += c.solid_angle;
            if target < cumulative {
                break;
            }
        }
        let Some(chosen) = chosen else {
            return Ok(None);
        };
        let dir = Frame::from_normal(chosen.axis).to_world(uniform_cone(u, v, chosen.cos_max));
        let covering = self.covering(position, dir).max(1);
        Ok(Some((dir, total / covering as f32)))
    }

    /// The solid-angle density with which [`Targets::sample_from`] picks the unit direction
    /// `dir` from `position`: `m(ω) / ΣΩ` (0 outside every cone, or with nothing to aim at);
    /// `Err(())` where that sampler gives up (and the light's own density takes over).
    #[allow(clippy::result_unit_err)]
    pub fn pdf_from(&self, position: Vec3, dir: Vec3) -> Result<f32, ()> {
        let total = self.solid_angle_from(position)?;
        if self.spheres.is_empty() {
            return Ok(0.0);
        }
        Ok(self.covering(position, dir) as f32 / total)
    }

    /// The total solid angle of the targets' cones seen from `position`; `Err(())` when aiming
    /// cannot help from there (inside a bounding sphere, or the cones covering a hemisphere).
    fn solid_angle_from(&self, position: Vec3) -> Result<f32, ()> {
        let mut total = 0.0;
        for &target in &self.spheres {
            total += SeenCone::of(position, target).ok_or(())?.solid_angle;
        }
        if !self.spheres.is_empty() && total >= 2.0 * PI {
            return Err(());
        }
        Ok(total)
    }

    /// The targets' cones seen from `position`, in order (after [`Targets::solid_angle_from`]
    /// has found `position` outside every bounding sphere). Computed afresh at each use
    /// rather than kept: an area light's photon asks from a new point every time.
    fn cones_from(&self, position: Vec3) -> impl Iterator<Item = SeenCone> + '_ {
        (self.spheres.iter()).filter_map(move |&target| SeenCone::of(position, target))
    }

    /// How many of the targets' cones from `position` hold the unit direction `dir`.
    fn covering(&self, position: Vec3, dir: Vec3) -> usize {
        (self.cones_from(position))
            .filter(|c| c.axis.dot(dir) >= c.cos_max)
            .count()
    }
}

/// A target's cone of directions seen from a point: its axis, the cosine of its half-angle
/// and its solid angle (no frame: only the chosen cone needs one, to sample in).
#[derive(Clone, Copy, Debug)]
struct SeenCone {
    axis: Vec3,
    cos_max: f32,
    solid_angle: f32,
}

impl SeenCone {
    /// The cone of the sphere `(center, radius)` from `position`; `None` inside it.
    fn of(position: Vec3, (center, radius): (Vec3, f32)) -> Option<Self> {
        let to_center = center - position;
        let distance = to_center.length();
        if distance <= radius {
            return None;
        }
        let sin_max = radius / distance;
        let cos_max = (1.0 - sin_max * sin_max).max(0.0).sqrt();
        Some(Self {
            axis: to_center / distance,
            cos_max,
            solid_angle: 2.0 * PI * (1.0 - cos_max),
        })
    }
}

/// Where the photons of a light at infinity enter the scene: points on a disc of the scene
/// sphere's radius, perpendicular to the photons' direction, one radius behind the sphere's
/// centre (so outside every bounded object), from which the photons travel on through the
/// sphere. Each stands for its share of the disc's area, and carries the light's radiance
/// (or irradiance) times that area.
///
/// Aimed (caustic photons), the points are drawn only from the discs that the specular
/// objects' bounding spheres cast on it: disc j, of radius `r_j`, with probability
/// `r_j² / Σr²`, uniformly inside it, so the density over the plane is `m(x) / (π Σr²)`, `m`
/// the number of discs covering `x`; a line outside every one of them meets no specular
/// object, so carries no caustic.
#[derive(Clone, Debug)]
pub struct EntryDisc {
    sphere: SceneSphere,
    /// The specular objects' bounding spheres (`None`: the whole disc).
    targets: Option<Vec<(Vec3, f32)>>,
    /// Whether the scene has unbounded objects (planes), which can stand between infinity and
    /// an entry point.
    unbounded: bool,
}

impl EntryDisc {
    /// The entry disc of `scene`, aimed at its specular objects if `aim` and that helps (their
    /// discs together smaller than the scene's, none unbounded, not too many); `None` when
    /// the scene has nothing bounded, so no light from infinity can be followed into it.
    pub fn new(scene: &impl SceneView, aim: bool) -> Option<Self> {
        let sphere = SceneSphere::of(scene)?;
        let r2 = sphere.radius * sphere.radius;
        let targets = aim
            .then(|| Targets::of(scene))
            .flatten()
            .map(|t| t.spheres)
            .filter(|t| t.iter().map(|(_, r)| r * r).sum::<f32>() < r2);
        Some(Self {
            sphere,
            targets,
            unbounded: scene.objects().iter().any(|o| o.shape.bounds().is_none()),
        })
    }

    /// The sphere it covers.
    pub fn sphere(&self) -> SceneSphere {
        self.sphere
    }

    /// Whether it is aimed at the specular objects.
    pub fn is_aimed(&self) -> bool {
        self.targets.is_some()
    }

    /// The ray of a light at infinity entering along the unit direction `d` at a point drawn
    /// from three uniform numbers (the third picking a target), carrying `radiance` drawn with
    /// the solid-angle density `pdf_direction` (`None`: a delta direction, `radiance` the
    /// irradiance); `None` when there is nothing to aim at. What every light at infinity
    /// emits, given its direction.
    #[inline]
    pub fn emission(
        &self,
        d: Vec3,
        radiance: Rgb,
        pdf_direction: Option<f32>,
        [a, b, pick]: [f32; 3],
    ) -> Option<EmissionSample> {
        let (origin, area) = self.sample(d, a, b, pick)?;
        Some(EmissionSample::from_infinity(
            origin,
            d,
            radiance,
            area,
            pdf_direction,
        ))
    }

    /// An entry point for a photon travelling along the unit direction `d`, from two uniform
    /// numbers and a third that picks a target, with the area the photon stands for (before
    /// dividing by the photon count); `None` when there is nothing to aim at.
    #[inline]
    pub fn sample(&self, d: Vec3, u: f32, v: f32, pick: f32) -> Option<(Vec3, f32)> {
        let SceneSphere { center, radius } = self.sphere;
        let frame = Frame::from_normal(d);
        let (a, b) = uniform_disk(u, v);
        let across = frame.s * a + frame.t * b;
        let Some(targets) = &self.targets else {
            let x = center + across * radius;
            return Some((x - d * radius, self.sphere.disc_area()));
        };
        let total: f32 = targets.iter().map(|(_, r)| r * r).sum();
        if targets.is_empty() || total.is_nan() || total <= 0.0 {
            return None;
        }
        let goal = pick * total;
        let mut cumulative = 0.0;
        let mut chosen = targets.len() - 1;
        for (j, (_, r)) in targets.iter().enumerate() {
            cumulative += r * r;
            if goal < cumulative {
                chosen = j;
                break;
            }
        }
        let onto_plane = |p: Vec3| p - d * (p - center).dot(d);
        let (c, r) = targets[chosen];
        let x = onto_plane(c) + across * r;
        let covering = targets
            .iter()
            .filter(|&&(c, r)| (onto_plane(c) - x).length_squared() <= r * r)
            .count()
            .max(1);
        Some((
            x - d * radius,
            std::f32::consts::PI * total / covering as f32,
        ))
    }

    /// The area density with which [`EntryDisc::sample`] picks the entry point `origin` of a
    /// photon travelling along the unit direction `d`: `1 / (π r²)` on the whole disc, or
    /// `m(x) / (π Σr²)` aimed; 0 off the disc (or off every target's disc).
    pub fn pdf(&self, origin: Vec3, d: Vec3) -> f32 {
        let SceneSphere { center, radius } = self.sphere;
        // The point on the plane through the centre that the photon crosses.
        let x = origin + d * radius;
        let onto_plane = |p: Vec3| p - d * (p - center).dot(d);
        let Some(targets) = &self.targets else {
            let inside =
                (onto_plane(x) - center).length_squared() <= radius * radius * (1.0 + 1e-5);
            return if inside {
                1.0 / self.sphere.disc_area()
            } else {
                0.0
            };
        };
        let total: f32 = targets.iter().map(|(_, r)| r * r).sum();
        if targets.is_empty() || total.is_nan() || total <= 0.0 {
            return 0.0;
        }
        let covering = targets
            .iter()
            .filter(|&&(c, r)| (onto_plane(c) - x).length_squared() <= r * r)
            .count();
        covering as f32 / (PI * total)
    }

    /// Whether something unbounded lies between infinity and the entry point `origin` of a
    /// photon travelling along `d` (which would then never have reached it): the photon is
    /// dropped. Bounded objects cannot: they lie inside the sphere, ahead of every entry point.
    #[inline]
    pub fn blocked(&self, scene: &impl SceneView, origin: Vec3, d: Vec3) -> bool {
        self.unbounded && scene.occluded(&Ray::new(origin, -d), f32::INFINITY)
    }
}
