//! Mitsuba's `rectangle`: the square `[-1, 1]²` in the plane z = 0, placed by a transform.

use super::intersect::{ObjectHit, intersect_transformed};
use crate::geometry::{Aabb, Hit, Ray, SurfaceCoords, Transform, Vec2, Vec3};

/// The square `[-1, 1]²` at z = 0 in object space, normal +z (Mitsuba 3's convention, so a
/// scale of `(w/2, h/2, 1)` gives a `w × h` rectangle). Hits report the normal's image
/// whichever side the ray came from, as for [`super::Plane`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rectangle {
    /// Object to world.
    pub transform: Transform,
}

impl Rectangle {
    /// A rectangle placed by `transform`.
    pub fn new(transform: Transform) -> Self {
        Self { transform }
    }

    /// Nearest hit in `(0, t_max)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        intersect_transformed(&self.transform, ray, t_max, |r, t_max| {
            canonical(r, t_max, |x, y| x.abs() <= 1.0 && y.abs() <= 1.0)
        })
    }

    /// World-space bounds.
    pub fn bounds(&self) -> Aabb {
        self.transform.bounds_to_world(FLAT_SQUARE)
    }

    /// Mitsuba's parameterisation at the surface point `p`: the square `[-1, 1]²` onto
    /// `[0, 1]²`, `u = (x + 1) / 2`, `v = (y + 1) / 2`, so ∂p/∂u and ∂p/∂v are the images of
    /// (2, 0, 0) and (0, 2, 0).
    pub fn surface(&self, p: Vec3) -> SurfaceCoords {
        let l = self.transform.point_to_object(p);
        SurfaceCoords {
            uv: Vec2::new(0.5 * (l.x + 1.0), 0.5 * (l.y + 1.0)),
            dpdu: self.transform.vector_to_world(Vec3::new(2.0, 0.0, 0.0)),
            dpdv: self.transform.vector_to_world(Vec3::new(0.0, 2.0, 0.0)),
        }
    }
}

/// The object-space box of the rectangle and the disk.
pub(crate) const FLAT_SQUARE: Aabb = Aabb {
    min: Vec3::new(-1.0, -1.0, 0.0),
    max: Vec3::new(1.0, 1.0, 0.0),
};

/// Where a ray meets the plane z = 0 at a point `(x, y)` that `inside` accepts.
///
/// The rim counts as inside, so that rectangles sharing an edge (the faces of Mitsuba's
/// `cube`, or a Cornell box built of rectangles) leave no crack at it beyond rounding.
#[inline]
pub(crate) fn canonical(
    ray: &Ray,
    t_max: f32,
    inside: impl Fn(f32, f32) -> bool,
) -> Option<ObjectHit> {
    let (o, d) = (ray.origin, ray.dir);
    if d.z == 0.0 {
        return None;
    }
    let t = -o.z / d.z;
    if !(t > 0.0 && t < t_max) {
        return None;
    }
    let (x, y) = (o.x + t * d.x, o.y + t * d.y);
    inside(x, y).then(|| ObjectHit {
        t,
        point: Vec3::new(x, y, 0.0),
        normal: Vec3::Z,
    })
}
