//! The closed cylinder: a canonical cylinder with both caps, placed by a transform.

use super::{ObjectHit, intersect_transformed, solve_quadratic};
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

fn canonical(ray: &Ray, t_max: f32) -> Option<ObjectHit> {
    let (o, d) = (ray.origin, ray.dir);
    let mut best: Option<ObjectHit> = None;
    let mut consider = |t: f32, point: Vec3, normal: Vec3| {
        if t > 0.0 && t < t_max && best.as_ref().is_none_or(|b| t < b.t) {
            best = Some(ObjectHit { t, point, normal });
        }
    };
    // Side: x² + z² = 1 with 0 <= y <= 1.
    let a = d.x * d.x + d.z * d.z;
    let b = 2.0 * (o.x * d.x + o.z * d.z);
    let c = o.x * o.x + o.z * o.z - 1.0;
    if let Some((t0, t1)) = solve_quadratic(a, b, c) {
        for t in [t0, t1] {
            let p = o + d * t;
            if (0.0..=1.0).contains(&p.y) {
                let radial = Vec3::new(p.x, 0.0, p.z);
                let len = radial.length();
                if len > 0.0 {
                    let n = radial / len;
                    consider(t, Vec3::new(n.x, p.y, n.z), n);
                }
            }
        }
    }
    // Caps: y = 0 (normal -y) and y = 1 (normal +y), inside the unit disc.
    if d.y != 0.0 {
        for (y, ny) in [(0.0f32, -1.0f32), (1.0, 1.0)] {
            let t = (y - o.y) / d.y;
            let p = o + d * t;
            if p.x * p.x + p.z * p.z <= 1.0 {
                consider(t, Vec3::new(p.x, y, p.z), Vec3::new(0.0, ny, 0.0));
            }
        }
    }
    best
}
