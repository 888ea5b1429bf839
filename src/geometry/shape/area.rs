//! Surface area and uniform point sampling, for shapes that can be area lights.

use super::Shape;
use crate::geometry::Vec3;
use crate::sampling::uniform_sphere;
use std::f32::consts::PI;

impl Shape {
    /// Surface area in world units², for shapes that can emit; `None` for the others.
    pub fn area(&self) -> Option<f32> {
        match self {
            Shape::Sphere(s) => Some(4.0 * PI * s.radius * s.radius),
            _ => None,
        }
    }

    /// A point distributed uniformly by area over the surface, with its outward normal, from
    /// two uniform numbers in [0, 1); `None` for shapes that cannot emit.
    pub fn sample(&self, u: f32, v: f32) -> Option<(Vec3, Vec3)> {
        match self {
            Shape::Sphere(s) => {
                let n = uniform_sphere(u, v);
                Some((s.center + n * s.radius, n))
            }
            _ => None,
        }
    }
}
