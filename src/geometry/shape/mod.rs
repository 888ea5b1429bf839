//! The closed set of shapes a scene is made of.
//!
//! Each shape answers two questions: where does a ray first meet it ([`Shape::intersect`]) and
//! what box holds it ([`Shape::bounds`]). Sphere, plane and mesh are stored in world space; box,
//! cylinder, cone, rectangle and disk are canonical shapes placed by a [`Transform`].
//!
//! Instances (Mitsuba's `shapegroup` + `instance`) are one shape shared by several placements:
//! the shared shape keeps its own tree (a mesh's BVH is built once); an [`Instance`] is that
//! shape and a transform. A ray is carried into the shape's space, where it meets the shared
//! tree, and the hit is carried back: the memory of a thousand instances is a thousand
//! transforms. An instance holds a [`Shape`] and is one, so the two are one recursive type;
//! the instance lives here, beside the set, rather than in a file of its own that the set and
//! it would both import (a circle): it is the one shape made of shapes, and small.

mod area;
mod attributes;
mod cone;
mod cuboid;
mod cylinder;
mod disk;
mod intersect;
pub(crate) mod mesh;
mod plane;
mod rectangle;
mod sphere;
#[cfg(test)]
mod surface_tests;
#[cfg(test)]
mod tests;

pub use attributes::{Attribute, AttributeKind};
pub use cone::Cone;
pub use cuboid::Cuboid;
pub use cylinder::Cylinder;
pub use disk::Disk;
pub use mesh::{Mesh, MeshError, angle_weighted_normals};
pub use plane::Plane;
pub use rectangle::Rectangle;
pub use sphere::Sphere;

use super::{Aabb, Hit, Ray, SurfaceCoords, Transform};
use std::sync::Arc;

/// A surface a ray can hit.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A sphere given by centre and radius.
    Sphere(Sphere),
    /// An infinite plane.
    Plane(Plane),
    /// A box: the unit cube `[-0.5, 0.5]^3` placed by a transform.
    Cuboid(Cuboid),
    /// A cylinder: radius 1, axis +y from y = 0 to y = 1, with both caps or open, placed by a
    /// transform.
    Cylinder(Cylinder),
    /// A closed cone: base disc of radius 1 at y = 0, apex at (0, 1, 0), placed by a transform.
    Cone(Cone),
    /// Mitsuba's rectangle: the square `[-1, 1]²` at z = 0, normal +z, placed by a transform.
    Rectangle(Rectangle),
    /// Mitsuba's disk: the unit disc at z = 0, normal +z, placed by a transform.
    Disk(Disk),
    /// A triangle mesh in world space.
    Mesh(Mesh),
    /// A shared shape placed by a transform (instancing).
    Instance(Instance),
}

impl Shape {
    /// The nearest hit with `0 < t < t_max`, if any. `ray.dir` must be unit length.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        match self {
            Shape::Sphere(s) => s.intersect(ray, t_max),
            Shape::Plane(s) => s.intersect(ray, t_max),
            Shape::Cuboid(s) => s.intersect(ray, t_max),
            Shape::Cylinder(s) => s.intersect(ray, t_max),
            Shape::Cone(s) => s.intersect(ray, t_max),
            Shape::Rectangle(s) => s.intersect(ray, t_max),
            Shape::Disk(s) => s.intersect(ray, t_max),
            Shape::Mesh(s) => s.intersect(ray, t_max),
            Shape::Instance(s) => s.intersect(ray, t_max),
        }
    }

    /// Whether any part of the shape lies along `ray` in `(0, t_max)` (for shadow rays: a
    /// mesh stops at the first triangle it finds).
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        match self {
            Shape::Mesh(s) => s.occluded(ray, t_max),
            Shape::Instance(s) => s.occluded(ray, t_max),
            _ => self.intersect(ray, t_max).is_some(),
        }
    }

    /// World-space bounds; `None` for unbounded shapes (the plane).
    pub fn bounds(&self) -> Option<Aabb> {
        match self {
            Shape::Sphere(s) => Some(s.bounds()),
            Shape::Plane(_) => None,
            Shape::Cuboid(s) => Some(s.bounds()),
            Shape::Cylinder(s) => Some(s.bounds()),
            Shape::Cone(s) => Some(s.bounds()),
            Shape::Rectangle(s) => Some(s.bounds()),
            Shape::Disk(s) => Some(s.bounds()),
            Shape::Mesh(s) => Some(s.bounds()),
            Shape::Instance(s) => Some(s.bounds()),
        }
    }

    /// Whether the shape encloses a volume (has an inside a ray can travel through): not the
    /// plane, rectangle, disk or open cylinder, and a mesh only if it is closed and consistently
    /// oriented ([`Mesh::is_closed`]).
    pub fn is_closed(&self) -> bool {
        match self {
            Shape::Plane(_) | Shape::Rectangle(_) | Shape::Disk(_) => false,
            Shape::Cylinder(c) => c.closed,
            Shape::Mesh(m) => m.is_closed(),
            Shape::Instance(i) => i.shape.is_closed(),
            Shape::Sphere(_) | Shape::Cuboid(_) | Shape::Cone(_) => true,
        }
    }

    /// The surface parameterisation at `hit`, a hit on this shape: texture coordinates and
    /// ∂p/∂u, ∂p/∂v in world space, with Mitsuba 3's conventions for the shapes it has
    /// (sphere, rectangle, disk, cube, cylinder, meshes) and the nearest analogue for the
    /// others (each shape's `surface` method says which).
    ///
    /// Computed from the hit rather than at intersection time: the point, the normal and, for
    /// meshes, [`Hit::prim`] determine it, and most hits never need it.
    #[inline]
    pub fn surface(&self, hit: &Hit) -> SurfaceCoords {
        match self {
            Shape::Sphere(s) => s.surface(hit.point),
            Shape::Plane(s) => s.surface(hit.point),
            Shape::Cuboid(s) => s.surface(hit.point, hit.normal),
            Shape::Cylinder(s) => s.surface(hit.point, hit.normal),
            Shape::Cone(s) => s.surface(hit.point, hit.normal),
            Shape::Rectangle(s) => s.surface(hit.point),
            Shape::Disk(s) => s.surface(hit.point),
            Shape::Mesh(s) => s.surface(&hit.prim),
            Shape::Instance(s) => s.surface(hit),
        }
    }

    /// A short name for messages and statistics.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Sphere(_) => "sphere",
            Shape::Plane(_) => "plane",
            Shape::Cuboid(_) => "box",
            Shape::Cylinder(c) if c.closed => "cylinder",
            Shape::Cylinder(_) => "open cylinder",
            Shape::Cone(_) => "cone",
            Shape::Rectangle(_) => "rectangle",
            Shape::Disk(_) => "disk",
            Shape::Mesh(_) => "mesh",
            Shape::Instance(_) => "instance",
        }
    }
}

/// A shared shape placed by a transform.
#[derive(Clone, Debug, PartialEq)]
pub struct Instance {
    /// The shape, in its own space; shared by every instance of it.
    pub shape: Arc<Shape>,
    /// Its placement in the world.
    pub transform: Transform,
    bounds: Aabb,
}

impl Instance {
    /// `shape` placed by `transform`. The shape must be bounded (an instance of an infinite
    /// plane is a plane: place the plane itself).
    pub fn new(shape: Arc<Shape>, transform: Transform) -> Option<Self> {
        let bounds = transform.bounds_to_world(shape.bounds()?);
        Some(Self {
            shape,
            transform,
            bounds,
        })
    }

    /// World-space bounds.
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// The ray in the shape's space with a unit direction, and the factor from its parameter
    /// to the world ray's (`t_world = t_shape / scale`).
    #[inline]
    fn local(&self, ray: &Ray) -> (Ray, f32) {
        let local = self.transform.ray_to_object(ray);
        let scale = local.dir.length();
        (Ray::new(local.origin, local.dir / scale), scale)
    }

    /// The nearest hit in `(0, t_max)`, in world space.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let (local, scale) = self.local(ray);
        let h = self.shape.intersect(&local, t_max * scale)?;
        let t = h.t / scale;
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        // Whatever else the hit records (surface coordinates) carries over unchanged.
        let mut hit = h;
        hit.t = t;
        hit.point = self.transform.point_to_world(h.point);
        hit.normal = self.transform.normal_to_world(h.normal);
        hit.shading_normal = self.transform.normal_to_world(h.shading_normal);
        Some(hit)
    }

    /// The parameterisation at a hit on this instance: the shared shape's at the hit carried
    /// into its space (texture coordinates unchanged, tangents carried back out).
    pub fn surface(&self, hit: &Hit) -> SurfaceCoords {
        let local = Hit {
            point: self.transform.point_to_object(hit.point),
            normal: self
                .transform
                .normal_to_object(hit.normal)
                .normalize_or_zero(),
            ..*hit
        };
        let s = self.shape.surface(&local);
        SurfaceCoords {
            uv: s.uv,
            dpdu: self.transform.vector_to_world(s.dpdu),
            dpdv: self.transform.vector_to_world(s.dpdv),
        }
    }

    /// Whether the shape lies along `ray` in `(0, t_max)`.
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        let (local, scale) = self.local(ray);
        self.shape.occluded(&local, t_max * scale)
    }
}
