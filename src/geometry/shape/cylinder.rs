//! The closed cylinder: a canonical cylinder with both caps, placed by a transform.

use super::{
    ObjectHit, Piece, Span, clip_to_slab, intersect_transformed, onto_unit_disc, quadric_span,
};
use crate::geometry::{Aabb, Hit, Ray, Transform, Vec3};

/// Radius 1 about the +y axis, from y = 0 to y = 1, closed by discs at both ends; a scale of
/// `(r, h, r)` gives radius `r` and height `h`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    /// Object to world.
    pub transform: Transform,
}

impl Cylinder {
    /// A cylinder placed by `transform`.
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
            min: Vec3::new(-1.0, 0.0, -1.0),
            max: Vec3::new(1.0, 1.0, 1.0),
        })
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
