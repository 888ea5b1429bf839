//! The sphere, intersected analytically in world space.

use crate::geometry::{Aabb, Hit, Ray, SurfaceCoords, Vec2, Vec3};
use glam::Mat3A;
use std::f32::consts::{PI, TAU};

/// A sphere of `radius` around `center`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre in world space.
    pub center: Vec3,
    /// Radius, positive.
    pub radius: f32,
    /// World directions to the sphere's own frame, in which its texture coordinates are
    /// measured (the pole on +z): the transpose of the rotation part of Mitsuba's `to_world`.
    /// An orthogonal matrix; the identity unless set by [`Sphere::with_rotation`].
    pub to_local: Mat3A,
}

impl Sphere {
    /// A sphere; the radius must be positive (the scene loader checks it).
    pub fn new(center: Vec3, radius: f32) -> Self {
        Self {
            center,
            radius,
            to_local: Mat3A::IDENTITY,
        }
    }

    /// The sphere with its own frame turned by `rotation` (object to world, orthogonal: the
    /// rotation, possibly with a mirror, of a Mitsuba sphere's `to_world` divided by its
    /// uniform scale). Only the texture coordinates depend on it.
    pub fn with_rotation(self, rotation: Mat3A) -> Self {
        Self {
            to_local: rotation.transpose(),
            ..self
        }
    }

    /// Mitsuba's parameterisation at the surface point `p`: with `(x, y, z)` the unit vector
    /// from the centre in the sphere's frame, `u = φ / 2π` (φ the azimuth from +x towards +y,
    /// in [0, 2π)) and `v = θ / π` (θ the angle from +z), so ∂p/∂u = 2π r (-y, x, 0) and
    /// ∂p/∂v = π r (z cos φ, z sin φ, -sin θ); at the poles ∂p/∂v is π r (1, 0, 0).
    pub fn surface(&self, p: Vec3) -> SurfaceCoords {
        let l = self.to_local * ((p - self.center) / self.radius);
        let z = l.z.clamp(-1.0, 1.0);
        let mut phi = l.y.atan2(l.x);
        if phi < 0.0 {
            phi += TAU;
        }
        let uv = Vec2::new(phi / TAU, z.acos() / PI);
        let rd = (l.x * l.x + l.y * l.y).sqrt();
        let dpdv = if rd > 0.0 {
            Vec3::new(z * l.x / rd, z * l.y / rd, -rd)
        } else {
            Vec3::X
        };
        let to_world = self.to_local.transpose() * self.radius;
        SurfaceCoords {
            uv,
            dpdu: to_world * (Vec3::new(-l.y, l.x, 0.0) * TAU),
            dpdv: to_world * (dpdv * PI),
        }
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
