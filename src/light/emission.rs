//! Rays leaving the lights ([`Light::sample_emission`], [`Light::pdf_emission`]): each kind
//! samples its own emission, and an [`Emission`] strategy may replace the light's own
//! directions (or, for lights at infinity, entry points) by a sampler aimed at the specular
//! objects ([`crate::light::aim`]), composed with what the light emits there.
//!
//! Random numbers, in the order they are used (the photon tracer's, kept so that its photons
//! keep every bit): `u`, the photon's stratified pair, draws the direction (a directional
//! light's: the entry point); `rng` then supplies, in order, an area light's point (two), a
//! projection map's cone (one), an entry disc's point (two, for lights with a sampled
//! direction) and its target (one).

use super::aim::{Emission, EntryDisc, ProjectionMap, Targets};
use super::sample::{EmissionPdf, EmissionSample};
use super::{AreaLight, Light, SceneView};
use crate::geometry::Vec3;
use crate::sampling::Rng;

/// How `light` emits: aimed at the specular objects when `aim` (with `targets` for area
/// lights), over all its directions otherwise. A light at infinity always enters through the
/// scene's disc ([`Emission::FromInfinity`]); `None` when the scene has nothing bounded for
/// it to light.
pub fn emission_for(
    scene: &impl SceneView,
    light: &Light,
    aim: bool,
    targets: Option<&Targets>,
) -> Option<Emission> {
    if light.is_infinite() {
        return EntryDisc::new(scene, aim).map(Emission::FromInfinity);
    }
    Some(match light.position() {
        _ if !aim => Emission::Everywhere,
        Some(p) => ProjectionMap::toward_specular_objects(scene, p)
            .map_or(Emission::Everywhere, Emission::Aimed),
        None => targets.map_or(Emission::Everywhere, |t| {
            Emission::AimedFromSurface(t.clone())
        }),
    })
}

impl Light {
    /// A ray leaving the light, drawn by the strategy `emission` from the stratified pair `u`
    /// and further numbers of `rng` (see the module documentation for their order); `None`
    /// when the sample carries nothing (behind an area light, a black part of an image, an
    /// aimed sampler with nothing to aim at, an entry point that something unbounded hides
    /// from infinity).
    ///
    /// [`Emission::Everywhere`] is the light's own density; a light at infinity always enters
    /// through an entry disc (the whole one unless `emission` gives an aimed one).
    pub fn sample_emission(
        &self,
        scene: &impl SceneView,
        emission: &Emission,
        (u, v): (f32, f32),
        rng: &mut Rng,
    ) -> Option<EmissionSample> {
        match (self, emission) {
            (
                Light::Environment(_) | Light::Constant(_) | Light::Directional(_),
                Emission::FromInfinity(disc),
            ) => {
                let sample = match self {
                    Light::Environment(l) => l.sample_emission(disc, (u, v), draw3(rng))?,
                    Light::Constant(l) => l.sample_emission(disc, (u, v), draw3(rng))?,
                    Light::Directional(l) => l.sample_emission(disc, [u, v, rng.next_f32()])?,
                    _ => unreachable!("matched a light at infinity"),
                };
                (!disc.blocked(scene, sample.ray.origin, sample.ray.dir)).then_some(sample)
            }
            (Light::Environment(_) | Light::Constant(_) | Light::Directional(_), _) => {
                // Lights at infinity always enter through the scene's disc.
                let disc = Emission::FromInfinity(EntryDisc::new(scene, false)?);
                self.sample_emission(scene, &disc, (u, v), rng)
            }
            (Light::Point(l), Emission::Aimed(map)) => {
                let (dir, solid_angle) = map.sample(u, v, rng.next_f32())?;
                Some(l.emission_toward(dir, solid_angle))
            }
            (Light::Spot(l), Emission::Aimed(map)) => {
                let (dir, solid_angle) = map.sample(u, v, rng.next_f32())?;
                Some(l.emission_toward(dir, solid_angle))
            }
            (Light::Projector(l), Emission::Aimed(map)) => {
                let (dir, solid_angle) = map.sample(u, v, rng.next_f32())?;
                Some(l.emission_toward(dir, solid_angle))
            }
            (Light::Point(l), _) => Some(l.sample_emission((u, v))),
            (Light::Spot(l), _) => Some(l.sample_emission((u, v))),
            (Light::Projector(l), _) => l.sample_emission((u, v)),
            (Light::Area(l), Emission::AimedFromSurface(targets)) => {
                let shape = &scene.objects()[l.object].shape;
                let (hit, area) = AreaLight::sample_point(shape, draw2(rng))?;
                match targets.sample_from(hit.point, u, v, rng.next_f32()) {
                    Ok(Some((dir, solid_angle))) => {
                        l.emission_toward(shape, &hit, area, dir, solid_angle)
                    }
                    Ok(None) => None,
                    Err(()) => Some(l.emission_cosine(shape, &hit, area, (u, v))),
                }
            }
            (Light::Area(l), _) => {
                let shape = &scene.objects()[l.object].shape;
                l.sample_emission(shape, draw2(rng), (u, v))
            }
        }
    }

    /// The densities with which [`Light::sample_emission`] under `emission` draws a ray
    /// leaving the light at `point` along the unit direction `dir`: `point` is where it
    /// leaves an area light (of outward normal `normal` there; the others ignore `normal`),
    /// any point of the ray's line for a light at infinity, ignored by point, spot and
    /// projector lights. Delta components are reported as 1 (see [`EmissionSample`]). An
    /// entry point hidden from infinity by an unbounded object keeps its density (as a hit
    /// point keeps its BSDF's): visibility is the caller's to test.
    pub fn pdf_emission(
        &self,
        scene: &impl SceneView,
        emission: &Emission,
        point: Vec3,
        normal: Vec3,
        dir: Vec3,
    ) -> EmissionPdf {
        let aimed = |map: &super::aim::ProjectionMap| EmissionPdf {
            position: 1.0,
            direction: map.pdf(dir),
        };
        match (self, emission) {
            (
                Light::Environment(_) | Light::Constant(_) | Light::Directional(_),
                Emission::FromInfinity(disc),
            ) => match self {
                Light::Environment(l) => l.pdf_emission(disc, point, dir),
                Light::Constant(l) => l.pdf_emission(disc, point, dir),
                Light::Directional(l) => l.pdf_emission(disc, point),
                _ => unreachable!("matched a light at infinity"),
            },
            (Light::Environment(_) | Light::Constant(_) | Light::Directional(_), _) => {
                match EntryDisc::new(scene, false) {
                    Some(disc) => {
                        self.pdf_emission(scene, &Emission::FromInfinity(disc), point, normal, dir)
                    }
                    None => EmissionPdf {
                        position: 0.0,
                        direction: 0.0,
                    },
                }
            }
            (Light::Point(_) | Light::Spot(_) | Light::Projector(_), Emission::Aimed(map)) => {
                aimed(map)
            }
            (Light::Point(l), _) => l.pdf_emission(),
            (Light::Spot(l), _) => l.pdf_emission(dir),
            (Light::Projector(l), _) => l.pdf_emission(dir),
            (Light::Area(l), emission) => {
                let shape = &scene.objects()[l.object].shape;
                let own = AreaLight::pdf_emission(shape, normal, dir);
                match emission {
                    Emission::AimedFromSurface(targets) => match targets.pdf_from(point, dir) {
                        Ok(direction) => EmissionPdf { direction, ..own },
                        Err(()) => own,
                    },
                    _ => own,
                }
            }
        }
    }
}

/// Two uniform numbers from `rng`, in order.
#[inline]
fn draw2(rng: &mut Rng) -> (f32, f32) {
    let a = rng.next_f32();
    (a, rng.next_f32())
}

/// Three uniform numbers from `rng`, in order.
#[inline]
fn draw3(rng: &mut Rng) -> [f32; 3] {
    let a = rng.next_f32();
    let b = rng.next_f32();
    [a, b, rng.next_f32()]
}
