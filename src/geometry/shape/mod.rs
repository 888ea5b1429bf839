//! The closed set of shapes a scene is made of.
//!
//! Each shape answers two questions: where does a ray first meet it ([`Shape::intersect`]) and
//! what box holds it ([`Shape::bounds`]). Sphere and plane are stored in world space; box,
//! cylinder and cone are canonical shapes placed by a [`Transform`].

mod cone;
mod cuboid;
mod cylinder;
mod plane;
mod sphere;

pub use cone::Cone;
pub use cuboid::Cuboid;
pub use cylinder::Cylinder;
pub use plane::Plane;
pub use sphere::Sphere;

use super::{Aabb, Hit, Ray, Transform};

/// A surface a ray can hit.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A sphere given by centre and radius.
    Sphere(Sphere),
    /// An infinite plane.
    Plane(Plane),
    /// A box: the unit cube `[-0.5, 0.5]^3` placed by a transform.
    Cuboid(Cuboid),
    /// A closed cylinder: radius 1, axis +y from y = 0 to y = 1, with both caps, placed by a
    /// transform.
    Cylinder(Cylinder),
    /// A closed cone: base disc of radius 1 at y = 0, apex at (0, 1, 0), placed by a transform.
    Cone(Cone),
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
        }
    }

    /// Whether the shape encloses a volume (has an inside a ray can travel through).
    pub fn is_closed(&self) -> bool {
        !matches!(self, Shape::Plane(_))
    }

    /// A short name for messages and statistics.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Sphere(_) => "sphere",
            Shape::Plane(_) => "plane",
            Shape::Cuboid(_) => "box",
            Shape::Cylinder(_) => "cylinder",
            Shape::Cone(_) => "cone",
        }
    }
}

/// Real roots of `a t² + b t + c = 0`, smaller first, computed without cancellation
/// (Numerical Recipes §5.6); `None` when there are none or the equation is degenerate.
#[inline]
pub(crate) fn solve_quadratic(a: f32, b: f32, c: f32) -> Option<(f32, f32)> {
    if a.abs() < 1e-20 {
        if b.abs() < 1e-20 {
            return None;
        }
        let t = -c / b;
        return Some((t, t));
    }
    // Products in f64: the discriminant is where f32 loses most.
    let (a64, b64, c64) = (a as f64, b as f64, c as f64);
    let disc = b64 * b64 - 4.0 * a64 * c64;
    if disc < 0.0 {
        return None;
    }
    let q = -0.5 * (b64 + disc.sqrt().copysign(b64));
    let (r0, r1) = if q == 0.0 {
        let r = -b64 / (2.0 * a64);
        (r, r)
    } else {
        (q / a64, c64 / q)
    };
    let (t0, t1) = if r0 <= r1 { (r0, r1) } else { (r1, r0) };
    Some((t0 as f32, t1 as f32))
}

/// A hit found in object space, before it is carried to world space.
pub(crate) struct ObjectHit {
    pub t: f32,
    /// The hit point, on the canonical surface.
    pub point: glam::Vec3A,
    /// The outward object-space normal (any length).
    pub normal: glam::Vec3A,
}

/// Intersects a canonical shape placed by `transform`: the ray goes to object space with its
/// direction unnormalised so that `t` is shared, and the hit comes back to world space.
#[inline]
pub(crate) fn intersect_transformed(
    transform: &Transform,
    ray: &Ray,
    t_max: f32,
    canonical: impl Fn(&Ray, f32) -> Option<ObjectHit>,
) -> Option<Hit> {
    let local = transform.ray_to_object(ray);
    let hit = canonical(&local, t_max)?;
    Some(Hit {
        t: hit.t,
        point: transform.point_to_world(hit.point),
        normal: transform.normal_to_world(hit.normal),
    })
}
