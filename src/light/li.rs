//! Sampling a light from a point of the scene ([`Light::sample_li`], next-event estimation)
//! and the density of a direction toward it ([`Light::pdf_li`], what BSDF sampling that finds
//! the light is weighed with): point, spot and projector lights and directional light are
//! delta lights (one direction each, density reported as 0: BSDF sampling can never find
//! them); area lights are sampled by a uniform point on their shape; the environment map by
//! its luminance-weighted density and the constant environment uniformly over the sphere.

use super::sample::{LightPoint, LightSample};
use super::{AreaLight, ConstantLight, Light, SceneView};
use crate::geometry::Vec3;

impl Light {
    /// A point on the light as seen from `at`, from two uniform numbers (which delta lights
    /// do not use); `None` when the light sends nothing towards `at` (behind an area light,
    /// outside a spot's cone or a projector's image, a black environment).
    #[inline]
    pub fn sample_li(
        &self,
        scene: &impl SceneView,
        at: Vec3,
        u: (f32, f32),
    ) -> Option<LightSample> {
        match self {
            Light::Point(l) => Some(l.sample_li(at)),
            Light::Spot(l) => l.sample_li(at),
            Light::Projector(l) => l.sample_li(at),
            Light::Area(l) => l.sample_li(&scene.objects()[l.object].shape, at, u),
            Light::Environment(l) => l.sample_li(at, u),
            Light::Constant(l) => Some(l.sample_li(at, u)),
            Light::Directional(l) => Some(l.sample_li(at)),
        }
    }

    /// The solid-angle density with which [`Light::sample_li`] from `at` picks `seen`: a point
    /// of this area light's surface, or a direction toward this light at infinity; 0 for
    /// delta lights and for a `seen` of the other kind.
    #[inline]
    pub fn pdf_li(&self, scene: &impl SceneView, at: Vec3, seen: LightPoint) -> f32 {
        match (self, seen) {
            (Light::Area(l), LightPoint::Surface { point, normal }) => {
                AreaLight::pdf_li(&scene.objects()[l.object].shape, at, point, normal)
            }
            (_, LightPoint::Direction(d)) => self.pdf_li_direction(d),
            _ => 0.0,
        }
    }

    /// The solid-angle density with which [`Light::sample_li`] picks the unit direction `d`
    /// toward a light seen at infinity (environment or constant); 0 for the others. It does
    /// not depend on the point the light is seen from.
    #[inline]
    pub fn pdf_li_direction(&self, d: Vec3) -> f32 {
        match self {
            Light::Environment(l) => l.pdf_li(d),
            Light::Constant(_) => ConstantLight::PDF,
            _ => 0.0,
        }
    }
}
