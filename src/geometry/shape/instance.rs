//! Instances: one shape shared by several placements (Mitsuba's `shapegroup` + `instance`).
//!
//! The shared shape keeps its own tree (a mesh's BVH is built once); an instance is that shape
//! and a transform. A ray is carried into the shape's space, where it meets the shared tree,
//! and the hit is carried back: the memory of a thousand instances is a thousand transforms.

use super::Shape;
use crate::geometry::{Aabb, Hit, Ray, SurfaceCoords, Transform};
use std::sync::Arc;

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
