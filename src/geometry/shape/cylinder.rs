//! The cylinder: a canonical cylinder, closed by both caps or open (Mitsuba's), placed by a
//! transform.

use super::intersect::{
    ObjectHit, Piece, Span, clip_to_slab, intersect_transformed, onto_unit_disc, quadric_span,
    solve_quadratic,
};
use crate::geometry::{Aabb, Hit, Ray, SurfaceCoords, Transform, Vec3};

/// Radius 1 about the +y axis, from y = 0 to y = 1, closed by discs at both ends or open; a
/// scale of `(r, h, r)` gives radius `r` and height `h`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    /// Object to world.
    pub transform: Transform,
    /// Whether the ends are closed by caps (a solid) or open (a tube: Mitsuba's `cylinder`).
    pub closed: bool,
}

impl Cylinder {
    /// A closed cylinder placed by `transform`.
    pub fn new(transform: Transform) -> Self {
        Self {
            transform,
            closed: true,
        }
    }

    /// An open cylinder (the side only, as Mitsuba 3's `cylinder`, which has no caps) placed
    /// by `transform`. Its normal points away from the axis whichever side a ray comes from.
    pub fn open(transform: Transform) -> Self {
        Self {
            transform,
            closed: false,
        }
    }

    /// Nearest hit in `(0, t_max)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        if self.closed {
            intersect_transformed(&self.transform, ray, t_max, canonical)
        } else {
            intersect_transformed(&self.transform, ray, t_max, canonical_open)
        }
    }

    /// The parameterisation at the surface point `p` with outward normal `n`.
    ///
    /// The side follows Mitsuba's `cylinder`, whose axis is its local +z: caustic's canonical
    /// +y axis is Mitsuba's +z and its +x Mitsuba's +x (Mitsuba's +y is our -z, the quarter
    /// turn the Mitsuba reader puts in front), so `u = φ / 2π` with φ = atan2(-z, x) in
    /// [0, 2π), and `v = y`; ∂p/∂u is the image of 2π (z, 0, -x) and ∂p/∂v that of (0, 1, 0).
    /// The caps (Mitsuba's cylinder has none) are parameterised as Mitsuba's `disk`:
    /// `u = r`, `v = φ / 2π`, with the same φ.
    pub fn surface(&self, p: Vec3, n: Vec3) -> SurfaceCoords {
        let l = self.transform.point_to_object(p);
        let m = self.transform.normal_to_object(n);
        let cap = self.closed && m.y * m.y > 0.5 * m.length_squared();
        super::intersect::around_y(&self.transform, l, cap, |_| Vec3::Y)
    }

    /// World-space bounds.
    pub fn bounds(&self) -> Aabb {
        self.transform
            .bounds_to_world(super::intersect::AROUND_Y_BOUNDS)
    }
}

/// The closed canonical cylinder as the infinite solid `x² + z² <= 1` clipped by the slab
/// `0 <= y <= 1`: the ray's parameter intervals through both are intersected, so the rims are
/// watertight, and the coefficients are formed in f64, where the f32 products are exact.
fn canonical(ray: &Ray, t_max: f32) -> Option<ObjectHit> {
    let (o, d) = (ray.origin.as_dvec3(), ray.dir.as_dvec3());
    let a = d.x * d.x + d.z * d.z;
    let b = 2.0 * (o.x * d.x + o.z * d.z);
    let c = o.x * o.x + o.z * o.z - 1.0;
    // `a >= 0`, so the side's span is a single interval (the whole line for a ray along the
    // axis inside the side).
    let side = match quadric_span(a, b, c) {
        Span::Between(t0, t1) => (t0, t1),
        Span::Empty | Span::Outside(..) => return None,
    };
    let hit = clip_to_slab(side, o.y, d.y, t_max)?;
    let p = o + d * hit.t64;
    let (point, normal) = match hit.piece {
        Piece::Side => {
            let r = (p.x * p.x + p.z * p.z).sqrt();
            // On the side r is 1 up to rounding, never 0.
            let n = Vec3::new((p.x / r) as f32, 0.0, (p.z / r) as f32);
            (Vec3::new(n.x, p.y.clamp(0.0, 1.0) as f32, n.z), n)
        }
        Piece::Bottom => (onto_unit_disc(p, 0.0), -Vec3::Y),
        Piece::Top => (onto_unit_disc(p, 1.0), Vec3::Y),
    };
    Some(ObjectHit {
        t: hit.t,
        point,
        normal,
    })
}

/// The open canonical cylinder: the first root of `x² + z² = 1` in `(0, t_max)` whose point
/// lies in `0 <= y <= 1` (a ray can enter through an open end and meet the inside of the
/// wall). Coefficients in f64, as for the closed one.
fn canonical_open(ray: &Ray, t_max: f32) -> Option<ObjectHit> {
    let (o, d) = (ray.origin.as_dvec3(), ray.dir.as_dvec3());
    let a = d.x * d.x + d.z * d.z;
    let b = 2.0 * (o.x * d.x + o.z * d.z);
    let c = o.x * o.x + o.z * o.z - 1.0;
    // A ray along the axis (a = b = 0) never meets the side.
    let (t0, t1) = solve_quadratic(a, b, c)?;
    for t64 in [t0, t1] {
        // Decide in f32, as reported: a root that rounds to 0 is the surface the ray starts on.
        let t = t64 as f32;
        if !(t > 0.0 && t < t_max) {
            continue;
        }
        let p = o + d * t64;
        if !(0.0..=1.0).contains(&p.y) {
            continue;
        }
        let r = (p.x * p.x + p.z * p.z).sqrt();
        let n = Vec3::new((p.x / r) as f32, 0.0, (p.z / r) as f32);
        return Some(ObjectHit {
            t,
            point: Vec3::new(n.x, p.y as f32, n.z),
            normal: n,
        });
    }
    None
}
