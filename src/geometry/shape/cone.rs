//! The closed cone: a canonical cone with its base disc, placed by a transform.

use super::intersect::{
    ObjectHit, Piece, Span, clip_to_slab, intersect_transformed, onto_unit_disc, quadric_span,
};
use crate::geometry::{Aabb, Hit, Ray, SurfaceCoords, Transform, Vec3};
use glam::DVec3;

/// Base disc of radius 1 in the plane y = 0, apex at (0, 1, 0); a scale of `(r, h, r)` gives
/// base radius `r` and height `h`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    /// Object to world.
    pub transform: Transform,
}

impl Cone {
    /// A cone placed by `transform`.
    pub fn new(transform: Transform) -> Self {
        Self { transform }
    }

    /// Nearest hit in `(0, t_max)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        intersect_transformed(&self.transform, ray, t_max, canonical)
    }

    /// The parameterisation at the surface point `p` with outward normal `n` (Mitsuba has no
    /// cone; this one is the cylinder's): on the side `u = φ / 2π` with φ = atan2(-z, x) in
    /// [0, 2π), and `v = y`, so ∂p/∂u is the image of 2π (z, 0, -x) and ∂p/∂v that of
    /// (-cos φ, 1, sin φ) (at the apex, where φ is undefined, with φ = 0); the base disc as
    /// Mitsuba's `disk`, `u = r`, `v = φ / 2π`.
    pub fn surface(&self, p: Vec3, n: Vec3) -> SurfaceCoords {
        let l = self.transform.point_to_object(p);
        let m = self.transform.normal_to_object(n);
        let base = m.y < 0.0 && m.y * m.y > 0.5 * m.length_squared();
        super::intersect::around_y(&self.transform, l, base, |polar| {
            Vec3::new(-polar.cos, 1.0, polar.sin)
        })
    }

    /// World-space bounds.
    pub fn bounds(&self) -> Aabb {
        self.transform
            .bounds_to_world(super::intersect::AROUND_Y_BOUNDS)
    }
}

/// The closed canonical cone as the lower nappe of the double cone `x² + z² <= (1 - y)²`
/// clipped by the slab `0 <= y <= 1` (whose top plane touches it only at the apex): the ray's
/// parameter intervals are intersected, so the rim and the apex are watertight, and the
/// coefficients are formed in f64, where the f32 products are exact — near the apex the two
/// roots nearly coincide and an f32 `c` would move them by the square root of its error.
fn canonical(ray: &Ray, t_max: f32) -> Option<ObjectHit> {
    let (o, d) = (ray.origin.as_dvec3(), ray.dir.as_dvec3());
    // x² + z² - (k - t d.y)² with k = 1 - o.y.
    let k = 1.0 - o.y;
    let a = d.x * d.x + d.z * d.z - d.y * d.y;
    let b = 2.0 * (o.x * d.x + o.z * d.z + k * d.y);
    let c = o.x * o.x + o.z * o.z - k * k;
    let side = match quadric_span(a, b, c) {
        Span::Empty => return None,
        Span::Between(t0, t1) => (t0, t1),
        // A line steeper than the side runs through both nappes; the lower one is where y
        // falls, behind the ray if it climbs, ahead of it if it descends.
        Span::Outside(t0, t1) => {
            if d.y > 0.0 {
                (f64::NEG_INFINITY, t0)
            } else {
                (t1, f64::INFINITY)
            }
        }
    };
    let hit = clip_to_slab(side, o.y, d.y, t_max)?;
    let p = o + d * hit.t64;
    let (point, normal) = match hit.piece {
        Piece::Side => {
            let r = (p.x * p.x + p.z * p.z).sqrt();
            // The point carries the rounding error of the object-space ray, so near the apex
            // its radial direction, and with it the side's normal, is noise.
            let err = f64::from(f32::EPSILON)
                * (o.abs().max_element() + (d * hit.t64).abs().max_element());
            if r < APEX_NOISE * err {
                apex(d, hit.entering)
            } else {
                // Keep the height, set the radius to 1 - y. The gradient of
                // x² + z² - (1 - y)², with 1 - y = r on the surface, is along (x/r, 1, z/r).
                let y = p.y.clamp(0.0, 1.0);
                let s = (1.0 - y) / r;
                let point = Vec3::new((p.x * s) as f32, y as f32, (p.z * s) as f32);
                let normal = DVec3::new(p.x / r, 1.0, p.z / r);
                (point, agree(normal, d, hit.entering).as_vec3a())
            }
        }
        Piece::Bottom => (onto_unit_disc(p, 0.0), -Vec3::Y),
        // The slab's top plane bounds the interval only where it touches the cone.
        Piece::Top => apex(d, hit.entering),
    };
    Some(ObjectHit {
        t: hit.t,
        point,
        normal,
    })
}

/// Within this many rounding errors of the object-space ray from the axis a side hit is taken
/// to be the apex: the radial direction of such a point, and so the side's normal there, is
/// noise.
const APEX_NOISE: f64 = 4.0;

/// How far past perpendicular to the ray [`agree`] turns a normal: enough for the sign of
/// `d·n` to survive the trip to world space.
const AGREE_MARGIN: f64 = 1e-4;

/// `normal`, or if it contradicts the crossing (facing away from an entering ray `d`, or
/// against a leaving one), the nearest direction that agrees with it.
///
/// The renderer tells entering from leaving by the sign of `d·n`. The exact normal always
/// agrees; a computed one can contradict only by its rounding noise, which is large close to
/// the apex (the noise of the point over its distance from the axis). Turning it by the least
/// angle, to just past perpendicular to the ray, keeps it as close to the exact normal as the
/// noise allows.
fn agree(normal: DVec3, d: DVec3, entering: bool) -> DVec3 {
    let (n, d) = (normal.normalize(), d.normalize());
    let sign = if entering { -1.0 } else { 1.0 };
    let cos = n.dot(d);
    if sign * cos > 0.0 {
        return n;
    }
    let across = n - d * cos;
    let len = across.length();
    let across = if len > 0.0 {
        across / len
    } else {
        // Exactly along the ray: any perpendicular will do.
        d.any_orthonormal_vector()
    };
    (across + d * (sign * AGREE_MARGIN)).normalize()
}

/// The apex, with a normal for a ray along `d` that enters or leaves there.
///
/// Every direction of the apex's cone of normals (`n.y >= |n_xz|`) is a valid outward
/// normal, but the renderer tells entering from leaving by the sign of `d·n`, so the normal
/// must face the ray (entering) or follow it (leaving). The axis does when the ray runs at
/// least as steeply as the side: down into the apex, or up out of it. A ray entering at a
/// shallower angle (it may climb, grazing the apex from outside) gets the side's normal on the
/// generator facing it, `(-d_xz / |d_xz|, 1)`, for which `d·n = d.y - |d_xz| < 0`; its mirror
/// serves a leaving ray that rounding made shallow.
fn apex(d: DVec3, entering: bool) -> (Vec3, Vec3) {
    let r = (d.x * d.x + d.z * d.z).sqrt();
    let sign = if entering { -1.0 } else { 1.0 };
    let normal = if sign * d.y >= r || r == 0.0 {
        Vec3::Y
    } else {
        let s = sign / r;
        Vec3::new((d.x * s) as f32, 1.0, (d.z * s) as f32)
    };
    (Vec3::Y, normal)
}
