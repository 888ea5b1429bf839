//! The box: a unit cube placed by a transform.

use super::intersect::{ObjectHit, intersect_transformed};
use crate::geometry::{Aabb, Hit, Ray, SurfaceCoords, Transform, Vec2, Vec3};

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

/// How each face of the cube is parameterised, by face (+x, -x, +y, -y, +z, -z): the axis and
/// sign along which `u` grows, then the same for `v`. These are the texture coordinates of
/// Mitsuba 3's `cube` mesh, whose faces are unit squares in uv (so `u = 0.5 + s p[axis]` on
/// our half-size cube).
const FACE_UV: [((usize, f32), (usize, f32)); 6] = [
    ((1, 1.0), (2, -1.0)),
    ((1, 1.0), (2, 1.0)),
    ((0, -1.0), (2, -1.0)),
    ((2, 1.0), (0, 1.0)),
    ((1, 1.0), (0, 1.0)),
    ((1, -1.0), (0, 1.0)),
];

impl Cuboid {
    /// Mitsuba's parameterisation at the surface point `p` with outward normal `n`: each face
    /// is the unit square in uv, laid out as in Mitsuba's `cube` mesh (`FACE_UV`). The face
    /// is the one the normal points out of, which is exact where the point is ambiguous (at an
    /// edge, to rounding).
    pub fn surface(&self, p: Vec3, n: Vec3) -> SurfaceCoords {
        let l = self.transform.point_to_object(p);
        let m = self.transform.normal_to_object(n);
        let a = m.abs();
        let axis = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        let face = 2 * axis + usize::from(m[axis] < 0.0);
        let ((ua, us), (va, vs)) = FACE_UV[face];
        let (mut du, mut dv) = (Vec3::ZERO, Vec3::ZERO);
        du[ua] = us;
        dv[va] = vs;
        SurfaceCoords {
            uv: Vec2::new(HALF + us * l[ua], HALF + vs * l[va]),
            dpdu: self.transform.vector_to_world(du),
            dpdv: self.transform.vector_to_world(dv),
        }
    }
}

/// Slab test against the canonical cube (Kay and Kajiya; robust form after pbrt-v4).
///
/// The face hit is the slab that set the entry (or, from inside, the exit), not the axis on
/// which the hit point lies farthest out: near an edge rounding can make the latter pick the
/// neighbouring face, whose normal may then point along the ray, so that an entering ray
/// looks like an exiting one. Axes the ray is parallel to are tested directly, so that a
/// zero direction component (whose reciprocal is infinite, and `0 * inf` NaN for an origin on
/// the face's plane) never enters the comparisons.
fn canonical(ray: &Ray, t_max: f32) -> Option<ObjectHit> {
    // (t, axis, sign of the face's normal) of the entry and the exit.
    let mut enter = (f32::NEG_INFINITY, 0, 0.0);
    let mut exit = (f32::INFINITY, 0, 0.0);
    for axis in 0..3 {
        let (o, d) = (ray.origin[axis], ray.dir[axis]);
        if d == 0.0 {
            if o.abs() > HALF {
                return None;
            }
            continue;
        }
        let inv = d.recip();
        let (t_low, t_high) = ((-HALF - o) * inv, (HALF - o) * inv);
        let (near, far, sign) = if d > 0.0 {
            (t_low, t_high, -1.0)
        } else {
            (t_high, t_low, 1.0)
        };
        if near > enter.0 {
            enter = (near, axis, sign);
        }
        if far < exit.0 {
            exit = (far, axis, -sign);
        }
    }
    // Widen the exit by the rounding error of the slab distances (pbrt-v4's 1 + 2 gamma(3)),
    // so that a ray through an edge is not lost between its two faces.
    if enter.0 > exit.0 * (1.0 + 6.0 * f32::EPSILON) {
        return None;
    }
    let (t, axis, sign) = if enter.0 > 0.0 { enter } else { exit };
    if !(t > 0.0 && t < t_max) {
        return None;
    }
    let mut point = ray.at(t).clamp(Vec3::splat(-HALF), Vec3::splat(HALF));
    point[axis] = HALF * sign;
    let mut normal = Vec3::ZERO;
    normal[axis] = sign;
    Some(ObjectHit { t, point, normal })
}
