//! What the lights see of the scene that holds them ([`SceneView`]) and the sphere around it
//! through which the lights at infinity shine ([`SceneSphere`]). A file of its own, below
//! the lights' set and every kind, so that they and the photon aiming ([`super::aim`]) can
//! read the scene without importing it, nor the set that dispatches to them.

use crate::geometry::{Ray, Vec3};
use crate::material::Material;
use crate::object::{Object, bounds_of};
use std::f32::consts::PI;

/// What the lights read of the scene that holds them, and all they read: its objects (an area
/// light's shape, the bounds that lights at infinity shine through), their materials (the
/// specular ones are what photons are aimed at) and whether something lies along a ray (an
/// entry point hidden from infinity). [`Scene`](crate::scene::Scene) implements it; sampling
/// takes it rather than the scene so that the scene, which holds the lights, is not imported
/// by them (a circle), and so that nothing else of the scene (its camera, its settings, the
/// lights themselves) is within a light's reach.
pub trait SceneView {
    /// The objects, indexed as [`AreaLight::object`](super::AreaLight::object) indexes them.
    fn objects(&self) -> &[Object];
    /// The material of one of [`Self::objects`].
    fn material_of(&self, object: &Object) -> &Material;
    /// Whether anything lies along `ray` closer than `t_max`.
    fn occluded(&self, ray: &Ray, t_max: f32) -> bool;
}

/// The sphere around the scene's bounded objects (unbounded planes left out): Mitsuba's
/// bounding sphere of the scene's bounding box, a hair larger, through which the lights at
/// infinity send their light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneSphere {
    /// Its centre: the centre of the bounding box.
    pub center: Vec3,
    /// Its radius: half the box's diagonal, a thousandth larger.
    pub radius: f32,
}

impl SceneSphere {
    /// The sphere of `scene`; `None` when nothing in it is bounded.
    pub fn of(scene: &impl SceneView) -> Option<Self> {
        let bounds = bounds_of(scene.objects());
        if bounds.is_empty() {
            return None;
        }
        let radius = 0.5 * bounds.extent().length() * (1.0 + 1e-3);
        (radius.is_finite()).then(|| Self {
            center: bounds.center(),
            radius: radius.max(1e-6),
        })
    }

    /// The area of a disc of its radius: the cross-section light from infinity crosses.
    pub fn disc_area(&self) -> f32 {
        PI * self.radius * self.radius
    }
}
