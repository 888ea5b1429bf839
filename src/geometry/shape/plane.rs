//! The infinite plane.

use crate::geometry::{Frame, Hit, Ray, SurfaceCoords, Vec2, Vec3};

/// The plane through `point` with unit `normal`; hits report `normal` whichever side the ray
/// came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// A point on the plane.
    pub point: Vec3,
    /// Unit normal.
    pub normal: Vec3,
}

impl Plane {
    /// A plane; `normal` is normalised here.
    pub fn new(point: Vec3, normal: Vec3) -> Self {
        Self {
            point,
            normal: normal.normalize(),
        }
    }

    /// Nearest hit in `(0, t_max)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let denom = self.normal.dot(ray.dir);
        if denom.abs() < 1e-12 {
            return None;
        }
        let t = (self.point - ray.origin).dot(self.normal) / denom;
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        let hit = ray.at(t);
        // Remove the error along the normal: the point lies on the plane to rounding.
        let point = hit - self.normal * (hit - self.point).dot(self.normal);
        Some(Hit::flat(t, point, self.normal))
    }

    /// Texture coordinates in world units along the plane: `u` and `v` are the distances from
    /// [`Plane::point`] along the tangents of [`Frame::from_normal`] (Mitsuba has no infinite
    /// plane to follow), so ∂p/∂u and ∂p/∂v are those unit tangents.
    pub fn surface(&self, p: Vec3) -> SurfaceCoords {
        let f = Frame::from_normal(self.normal);
        let d = p - self.point;
        SurfaceCoords {
            uv: Vec2::new(d.dot(f.s), d.dot(f.t)),
            dpdu: f.s,
            dpdv: f.t,
        }
    }
}
