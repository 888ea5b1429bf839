//! The closed cone: a canonical cone with its base disc, placed by a transform.

use super::{ObjectHit, intersect_transformed, solve_quadratic};
use crate::geometry::{Aabb, Hit, Ray, Transform, Vec3};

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
    // Lateral surface: x² + z² = (1 - y)² with 0 <= y <= 1.
    let k = 1.0 - o.y;
    let a = d.x * d.x + d.z * d.z - d.y * d.y;
    let b = 2.0 * (o.x * d.x + o.z * d.z + k * d.y);
    let c = o.x * o.x + o.z * o.z - k * k;
    if let Some((t0, t1)) = solve_quadratic(a, b, c) {
        for t in [t0, t1] {
            let p = o + d * t;
            if (0.0..=1.0).contains(&p.y) {
                let r = (p.x * p.x + p.z * p.z).sqrt();
                if r > 0.0 {
                    // The gradient of x² + z² - (1 - y)², with 1 - y = r on the surface.
                    let n = Vec3::new(p.x / r, 1.0, p.z / r);
                    // Project onto the surface: keep the height, set the radius to 1 - y.
                    let scale = (1.0 - p.y) / r;
                    consider(t, Vec3::new(p.x * scale, p.y, p.z * scale), n);
                }
            }
        }
    }
    // Base: y = 0 inside the unit disc, normal -y.
    if d.y != 0.0 {
        let t = -o.y / d.y;
        let p = o + d * t;
        if p.x * p.x + p.z * p.z <= 1.0 {
            consider(t, Vec3::new(p.x, 0.0, p.z), -Vec3::Y);
        }
    }
    best
}
