//! The box: a unit cube placed by a transform.

use super::{ObjectHit, intersect_transformed};
use crate::geometry::{Aabb, Hit, Ray, Transform, Vec3};

/// The cube `[-0.5, 0.5]^3` in object space, so that a scale gives the edge lengths.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cuboid {
    /// Object to world.
    pub transform: Transform,
}

const HALF: f32 = 0.5;

impl Cuboid {
    /// A box placed by `transform`.
    pub fn new(transform: Transform) -> Self {
        Self { transform }
    }

    /// Nearest hit in `(0, t_max)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        intersect_transformed(&self.transform, ray, t_max, canonical)
    }

    /// World-space bounds.
    pub fn bounds(&self) -> Aabb {
        self.transform.bounds_to_world(Aabb {
            min: Vec3::splat(-HALF),
            max: Vec3::splat(HALF),
        })
    }
}

/// Slab test against the canonical cube; the face is the axis on which the hit point lies
/// farthest out.
fn canonical(ray: &Ray, t_max: f32) -> Option<ObjectHit> {
    let inv = ray.dir.recip();
    let t_a = (Vec3::splat(-HALF) - ray.origin) * inv;
    let t_b = (Vec3::splat(HALF) - ray.origin) * inv;
    let t_near = t_a.min(t_b).max_element();
    let t_far = t_a.max(t_b).min_element();
    if t_near > t_far {
        return None;
    }
    let t = if t_near > 0.0 { t_near } else { t_far };
    if !(t > 0.0 && t < t_max) {
        return None;
    }
    let p = ray.at(t).clamp(Vec3::splat(-HALF), Vec3::splat(HALF));
    let a = p.abs();
    let axis = if a.x >= a.y && a.x >= a.z {
        0
    } else if a.y >= a.z {
        1
    } else {
        2
    };
    let mut normal = Vec3::ZERO;
    normal[axis] = p[axis].signum();
    let mut point = p;
    point[axis] = HALF * p[axis].signum();
    Some(ObjectHit { t, point, normal })
}
