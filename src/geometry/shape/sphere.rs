//! The sphere, intersected analytically in world space.

use crate::geometry::{Aabb, Hit, Ray, Vec3};

/// A sphere of `radius` around `center`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre in world space.
    pub center: Vec3,
    /// Radius, positive.
    pub radius: f32,
}

impl Sphere {
    /// A sphere; the radius must be positive (the scene loader checks it).
    pub fn new(center: Vec3, radius: f32) -> Self {
        Self { center, radius }
    }

    /// Nearest hit in `(0, t_max)`; `ray.dir` unit length.
    ///
    /// Solves `|o + t d - c|² = r²` in the form that avoids cancellation: with `b = (o - c)·d`
    /// and the discriminant computed from the perpendicular distance `|(o - c) - b d|`
    /// (Haines et al., *Ray Tracing Gems*, ch. 7), so that far-away origins lose no precision.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let f = ray.origin - self.center;
        let b = -f.dot(ray.dir);
        let perp = f + ray.dir * b;
        let r2 = self.radius * self.radius;
        let disc = r2 - perp.length_squared();
        if disc < 0.0 {
            return None;
        }
        let sq = disc.sqrt();
        // Stable pair of roots: q has the magnitude of the larger one.
        let q = b + sq.copysign(b);
        let c = f.length_squared() - r2;
        let (t0, t1) = if q == 0.0 {
            (0.0, 0.0)
        } else {
            let a = c / q;
            if a < q { (a, q) } else { (q, a) }
        };
        let t = if t0 > 0.0 { t0 } else { t1 };
        if t <= 0.0 || t >= t_max {
            return None;
        }
        let point = ray.at(t);
        // Project back onto the surface: removes the error of the root along the ray.
        let normal = (point - self.center).normalize();
        let point = self.center + normal * self.radius;
        Some(Hit::flat(t, point, normal))
    }

    /// World-space bounds.
    pub fn bounds(&self) -> Aabb {
        Aabb {
            min: self.center - Vec3::splat(self.radius),
            max: self.center + Vec3::splat(self.radius),
        }
    }
}
