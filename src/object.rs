//! The objects of a scene: a shape with its material, as the acceleration structure and the
//! scene hold them. Its own module so that the acceleration structure, which the scene owns,
//! can hold objects without reading the scene.

use crate::geometry::Aabb;
use crate::geometry::shape::Shape;
use crate::medium::MediumInterface;
use crate::texture::ColorValue;

/// A shape with its material.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// The geometry.
    pub shape: Shape,
    /// Index into [`Scene::materials`](crate::scene::Scene::materials).
    pub material: usize,
    /// For planes: the world area one texel of the plane's illumination map stands for; `None`
    /// for no map.
    pub map_scale: Option<f32>,
    /// Radiance emitted from the front side, for area lights (the light that samples it is in
    /// [`Scene::lights`](crate::scene::Scene::lights)): a constant or a texture on the shape's uv.
    pub emission: Option<ColorValue>,
    /// The participating media inside and outside the shape (none: crossing it changes no
    /// medium).
    pub media: MediumInterface,
}

impl Object {
    /// An object of `shape` and material `material`, without illumination map or emission.
    pub fn new(shape: Shape, material: usize) -> Self {
        Self {
            shape,
            material,
            map_scale: None,
            emission: None,
            media: MediumInterface::default(),
        }
    }
}

/// The bounds of every bounded object of `objects` (unbounded planes left out): the box the
/// scene's camera heuristics and the lights at infinity see.
pub fn bounds_of(objects: &[Object]) -> Aabb {
    objects
        .iter()
        .filter_map(|o| o.shape.bounds())
        .fold(Aabb::EMPTY, Aabb::union)
}
