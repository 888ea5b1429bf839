//! What the shapes share to intersect a canonical shape placed by a transform: the quadratic
//! and its spans, clipping to a slab, the unit disc, polar coordinates, and the hit in object
//! space carried back to the world. Apart from the [`Shape`](super::Shape) set so that each
//! shape's file reads it without importing the set that dispatches to them.

use crate::geometry::{Aabb, Hit, Ray, SurfaceCoords, Transform, Vec2, Vec3};
use std::f32::consts::TAU;

/// Real roots of `a t² + b t + c = 0`, smaller first, computed without cancellation
/// (Numerical Recipes §5.6); `None` when there are none or the equation is degenerate.
///
/// In f64: callers form the coefficients from f32 rays in f64, where the products are exact,
/// so that near-double roots (rays grazing a side, or passing by the cone's apex, where an
/// error `e` in `c` moves the roots by `sqrt(e)`) keep f32 accuracy.
#[inline]
pub(crate) fn solve_quadratic(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    if a == 0.0 {
        if b == 0.0 {
            return None;
        }
        let t = -c / b;
        return Some((t, t));
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let q = -0.5 * (b + disc.sqrt().copysign(b));
    let (r0, r1) = if q == 0.0 {
        let r = -b / (2.0 * a);
        (r, r)
    } else {
        (q / a, c / q)
    };
    Some(if r0 <= r1 { (r0, r1) } else { (r1, r0) })
}

/// Where along a line `t ↦ o + t d` a quadric solid `{q <= 0}` is, given
/// `q(o + t d) = a t² + b t + c`.
///
/// The closed cylinder and cone are intersections of such a solid with the slab
/// `0 <= y <= 1`; intersecting parameter intervals (as the box's slab test does) instead of
/// accepting each surface piece by its own range test leaves no crack along the rims for a
/// ray to slip through.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Span {
    /// Nowhere on the line.
    Empty,
    /// On `[t0, t1]`; either bound may be infinite.
    Between(f64, f64),
    /// On `(-inf, t0]` and on `[t1, inf)` (a line through both nappes of a double cone).
    Outside(f64, f64),
}

/// The [`Span`] of `{t : a t² + b t + c <= 0}`.
///
/// Without real roots the sign of `a` holds everywhere; a line that rounding makes miss a
/// cone's apex by a hair (`a < 0`, no roots) thus counts as inside the double cone, and the
/// caller's slab then clips it at the apex instead of letting it through.
pub(crate) fn quadric_span(a: f64, b: f64, c: f64) -> Span {
    const ALL: Span = Span::Between(f64::NEG_INFINITY, f64::INFINITY);
    if a == 0.0 {
        return if b == 0.0 {
            if c <= 0.0 { ALL } else { Span::Empty }
        } else if b > 0.0 {
            Span::Between(f64::NEG_INFINITY, -c / b)
        } else {
            Span::Between(-c / b, f64::INFINITY)
        };
    }
    match solve_quadratic(a, b, c) {
        None if a > 0.0 => Span::Empty,
        None => ALL,
        Some((t0, t1)) if a > 0.0 => Span::Between(t0, t1),
        Some((t0, t1)) => Span::Outside(t0, t1),
    }
}

/// Which piece of a closed quadric's surface bounds a parameter interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Piece {
    /// The curved side.
    Side,
    /// The plane y = 0.
    Bottom,
    /// The plane y = 1.
    Top,
}

/// Where a ray crosses a closed quadric, as found by [`clip_to_slab`].
pub(crate) struct SlabCrossing {
    /// The ray parameter, as reported.
    pub t: f32,
    /// The same at full precision, to place the point with.
    pub t64: f64,
    /// The piece of surface crossed.
    pub piece: Piece,
    /// Whether the ray enters there (rather than leaves).
    pub entering: bool,
}

/// Clips the interval `[t_in, t_out]` (bounded by the side) with the slab `0 <= y <= 1`, and
/// picks the first crossing in `(0, t_max)`: the entry, or the exit for a ray that starts
/// inside. Returns the crossing: its `t` in f32, as reported, and in f64, to place the point
/// with, the piece it lies on and whether it is the entry.
pub(crate) fn clip_to_slab(
    (mut t_in, mut t_out): (f64, f64),
    oy: f64,
    dy: f64,
    t_max: f32,
) -> Option<SlabCrossing> {
    let (mut in_piece, mut out_piece) = (Piece::Side, Piece::Side);
    if dy == 0.0 {
        if !(0.0..=1.0).contains(&oy) {
            return None;
        }
    } else {
        let (t_bottom, t_top) = (-oy / dy, (1.0 - oy) / dy);
        let (near, far) = if dy > 0.0 {
            ((t_bottom, Piece::Bottom), (t_top, Piece::Top))
        } else {
            ((t_top, Piece::Top), (t_bottom, Piece::Bottom))
        };
        if near.0 > t_in {
            (t_in, in_piece) = near;
        }
        if far.0 < t_out {
            (t_out, out_piece) = far;
        }
    }
    if t_in > t_out {
        return None;
    }
    // Decide in f32: an entry at a t that rounds to 0 is the surface the ray starts on.
    let (t64, piece, entering) = if t_in as f32 > 0.0 {
        (t_in, in_piece, true)
    } else {
        (t_out, out_piece, false)
    };
    let t = t64 as f32;
    (t > 0.0 && t < t_max).then_some(SlabCrossing {
        t,
        t64,
        piece,
        entering,
    })
}

/// `p` moved onto the unit disc about the y axis at height `y`: a cap or base hit, which the
/// interval test leaves at most a rounding error outside the rim.
pub(crate) fn onto_unit_disc(p: glam::DVec3, y: f32) -> glam::Vec3A {
    let r2 = p.x * p.x + p.z * p.z;
    let s = if r2 > 1.0 { r2.sqrt().recip() } else { 1.0 };
    glam::Vec3A::new((p.x * s) as f32, y, (p.z * s) as f32)
}

/// Polar coordinates of `(a, b)`: the radius, the cosine and sine of the angle (1 and 0 at the
/// origin, where the angle is undefined) and the angle in turns, in [0, 1).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Polar {
    pub r: f32,
    pub cos: f32,
    pub sin: f32,
    pub turns: f32,
}

/// The [`Polar`] coordinates of `(a, b)`, the angle measured from +a towards +b.
pub(crate) fn polar(a: f32, b: f32) -> Polar {
    let r = (a * a + b * b).sqrt();
    let mut phi = b.atan2(a);
    if phi < 0.0 {
        phi += TAU;
    }
    let (cos, sin) = if r > 0.0 { (a / r, b / r) } else { (1.0, 0.0) };
    Polar {
        r,
        cos,
        sin,
        turns: phi / TAU,
    }
}

/// The box of the canonical shapes about the +y axis (the cylinder and the cone): radius 1,
/// from y = 0 to y = 1.
pub(crate) const AROUND_Y_BOUNDS: Aabb = Aabb {
    min: Vec3::new(-1.0, 0.0, -1.0),
    max: Vec3::new(1.0, 1.0, 1.0),
};

/// The parameterisation of a surface of revolution about our canonical +y axis at the
/// object-space point `l`, placed by `transform`: the azimuth is Mitsuba's cylinder's (from
/// +x towards -z). On a flat end (`disc`) it is Mitsuba's disk (`u = r`, `v = φ / 2π`); on
/// the side `u = φ / 2π`, `v = y`, with ∂p/∂v in object space given by `side_dpdv`.
pub(crate) fn around_y(
    transform: &Transform,
    l: Vec3,
    disc: bool,
    side_dpdv: impl Fn(&Polar) -> Vec3,
) -> SurfaceCoords {
    let polar = polar(l.x, -l.z);
    let around = Vec3::new(l.z, 0.0, -l.x) * TAU;
    let (uv, dpdu, dpdv) = if disc {
        (
            Vec2::new(polar.r, polar.turns),
            Vec3::new(polar.cos, 0.0, -polar.sin),
            around,
        )
    } else {
        (Vec2::new(polar.turns, l.y), around, side_dpdv(&polar))
    };
    SurfaceCoords {
        uv,
        dpdu: transform.vector_to_world(dpdu),
        dpdv: transform.vector_to_world(dpdv),
    }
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
    Some(Hit::flat(
        hit.t,
        transform.point_to_world(hit.point),
        transform.normal_to_world(hit.normal),
    ))
}
