//! Mitsuba's `disk`: the unit disc in the plane z = 0, placed by a transform.

use super::intersect::intersect_transformed;
use super::rectangle::{FLAT_SQUARE, canonical};
use crate::geometry::{Aabb, Hit, Ray, SurfaceCoords, Transform, Vec3};

/// The unit disc about the origin at z = 0 in object space, normal +z (Mitsuba 3's
/// convention: a scale of `(r, r, 1)` gives radius `r`). Hits report the normal's image
/// whichever side the ray came from, as for [`super::Plane`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disk {
    /// Object to world.
    pub transform: Transform,
}

impl Disk {
    /// A disk placed by `transform`.
    pub fn new(transform: Transform) -> Self {
        Self { transform }
    }

    /// Nearest hit in `(0, t_max)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        intersect_transformed(&self.transform, ray, t_max, |r, t_max| {
            canonical(r, t_max, |x, y| x * x + y * y <= 1.0)
        })
    }

    /// World-space bounds (of the disc's square: tight enough for the tree).
    pub fn bounds(&self) -> Aabb {
        self.transform.bounds_to_world(FLAT_SQUARE)
    }

    /// Mitsuba's polar parameterisation at the surface point `p`: `u = r` (the distance from
    /// the centre in object space) and `v = φ / 2π` (φ from +x towards +y, in [0, 2π)), so
    /// ∂p/∂u is the image of the radial unit vector and ∂p/∂v that of 2π (-y, x, 0).
    pub fn surface(&self, p: Vec3) -> SurfaceCoords {
        let l = self.transform.point_to_object(p);
        let polar = super::intersect::polar(l.x, l.y);
        SurfaceCoords {
            uv: glam::Vec2::new(polar.r, polar.turns),
            dpdu: self
                .transform
                .vector_to_world(Vec3::new(polar.cos, polar.sin, 0.0)),
            dpdv: self
                .transform
                .vector_to_world(Vec3::new(-l.y, l.x, 0.0) * std::f32::consts::TAU),
        }
    }
}
