//! Rays, hits, bounds and transforms: the vocabulary every other module speaks.
//!
//! All geometry is single precision (`glam::Vec3A`, SIMD-aligned); robustness against
//! self-intersection comes from offsetting spawned ray origins along the surface normal
//! ([`Ray::spawn`]), not from double precision.

pub mod bvh;
pub mod shape;
mod transform;

pub use transform::{Srt, Transform};

/// A point or direction in world or object space.
pub type Vec3 = glam::Vec3A;

/// A pair of texture coordinates.
pub type Vec2 = glam::Vec2;

/// Relative size of the offset that moves a spawned ray off the surface it leaves.
///
/// The offset is `SPAWN_EPSILON * max(1, |p|_inf)`: f32 hit points carry an error of a few ulps of
/// their largest coordinate, so the offset scales with it.
pub const SPAWN_EPSILON: f32 = 1e-4;

/// A half-line `origin + t * dir`, `t > 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: Vec3,
    /// Direction; unit length for rays in world space, arbitrary length in object space.
    pub dir: Vec3,
}

impl Ray {
    /// A ray from `origin` along `dir`.
    pub fn new(origin: Vec3, dir: Vec3) -> Self {
        Self { origin, dir }
    }

    /// The point at parameter `t`.
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.dir * t
    }

    /// A ray leaving the surface at `point` (with geometric normal `normal`) in direction `dir`,
    /// its origin pushed off the surface to the side `dir` points to, so that it cannot hit the
    /// surface it leaves.
    pub fn spawn(point: Vec3, normal: Vec3, dir: Vec3) -> Self {
        let scale = SPAWN_EPSILON * point.abs().max_element().max(1.0);
        let side = if dir.dot(normal) >= 0.0 { 1.0 } else { -1.0 };
        Self::new(point + normal * (scale * side), dir)
    }

    /// A ray from a surface point towards `target` (for shadow rays): returns the ray (unit
    /// direction) and the distance to stop short of the target.
    ///
    /// The direction is aimed from the pushed-off origin, not from `point`: a ray shifted off
    /// its surface but keeping `point`'s direction runs parallel to the true segment and
    /// meets the target's surface `offset / cos` early — at a grazing angle, earlier than the
    /// relative margin it stops short by, so a shadow ray to an area light hit the light
    /// itself and the far part of a floor lit from the side went dark (a Mitsuba scene's
    /// floor 9 % too dark, 70 % at its edges).
    pub fn spawn_to(point: Vec3, normal: Vec3, target: Vec3) -> (Self, f32) {
        let side = Self::spawn(point, normal, target - point);
        let to = target - side.origin;
        let remaining = to.length();
        (
            Self::new(side.origin, to / remaining),
            remaining * (1.0 - SPAWN_EPSILON),
        )
    }
}

/// Where a ray meets a surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter of the hit.
    pub t: f32,
    /// The hit point in world space.
    pub point: Vec3,
    /// Unit geometric normal, always pointing out of the shape (for a plane: along its normal),
    /// whichever side the ray came from.
    pub normal: Vec3,
    /// Unit normal for shading: the interpolated vertex normal of a smooth mesh, turned to the
    /// side of [`Hit::normal`] if it was not there; equal to `normal` for analytic shapes.
    ///
    /// It is kept apart from the geometric normal because the two serve different ends: the
    /// geometric one says which side of the surface a ray is on (and so where spawned rays must
    /// start), the shading one only bends the BSDF's frame.
    pub shading_normal: Vec3,
    /// Where on a mesh the hit lies, for [`Shape::surface`](shape::Shape::surface) to find
    /// the texture coordinates from; unused (zero) for the analytic shapes, which find them
    /// from the point.
    ///
    /// The texture coordinates and tangents themselves are not stored: most hits (shadow-ray
    /// tests aside, every photon bounce off glass) never need them, and these 12 bytes fill
    /// what was the struct's padding, so a hit stays 64 bytes.
    pub prim: Prim,
}

/// A hit's place on a triangle: the triangle and the weights of its second and third corners.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Prim {
    /// The triangle, in the order of the mesh's tree.
    pub index: u32,
    /// Barycentric weights of the triangle's corners 1 and 2 (corner 0 has `1 - b1 - b2`).
    pub b: [f32; 2],
}

impl Hit {
    /// A hit whose shading normal is its geometric normal (every analytic shape).
    #[inline]
    pub fn flat(t: f32, point: Vec3, normal: Vec3) -> Self {
        Self {
            t,
            point,
            normal,
            shading_normal: normal,
            prim: Prim::default(),
        }
    }
}

/// The surface parameterisation at a point: texture coordinates and the partial derivatives
/// of the surface point with respect to them, in world space (Mitsuba 3's `uv`, `dp_du` and
/// `dp_dv`, with its conventions for every shape: see [`Shape::surface`](shape::Shape::surface)).
///
/// `dpdu` and `dpdv` are neither unit length nor orthogonal: their lengths are how fast the
/// surface point moves per unit of texture coordinate (what a bump map needs), their
/// directions give the tangent frame of anisotropic BSDFs ([`SurfaceCoords::shading_frame`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceCoords {
    /// Texture coordinates.
    pub uv: Vec2,
    /// ∂p/∂u, world space.
    pub dpdu: Vec3,
    /// ∂p/∂v, world space.
    pub dpdv: Vec3,
}

impl SurfaceCoords {
    /// The shading frame about the unit normal `n` whose first axis follows `dpdu`, as Mitsuba
    /// builds it (`s` = `dpdu` made orthogonal to `n`, `t = n × s`), so that an anisotropic
    /// BSDF's roughness along `u` runs along the texture's `u`. Where `dpdu` vanishes or is
    /// parallel to `n` the frame is [`Frame::from_normal`]'s.
    pub fn shading_frame(&self, n: Vec3) -> Frame {
        let s = self.dpdu - n * n.dot(self.dpdu);
        let len2 = s.length_squared();
        if len2 <= 1e-12 * self.dpdu.length_squared() || !len2.is_finite() {
            return Frame::from_normal(n);
        }
        let s = s / len2.sqrt();
        Frame {
            s,
            t: n.cross(s),
            n,
        }
    }
}

/// An axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Smallest corner.
    pub min: Vec3,
    /// Largest corner.
    pub max: Vec3,
}

impl Aabb {
    /// The empty box, which [`Aabb::union`] with anything leaves that thing.
    pub const EMPTY: Self = Self {
        min: Vec3::splat(f32::INFINITY),
        max: Vec3::splat(f32::NEG_INFINITY),
    };

    /// The smallest box holding both.
    pub fn union(self, other: Self) -> Self {
        Self {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// The smallest box holding `self` and `p`.
    pub fn grow(self, p: Vec3) -> Self {
        Self {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// Centre of the box.
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// Whether the box holds nothing.
    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }

    /// Edge lengths (negative for the empty box).
    pub fn extent(&self) -> Vec3 {
        self.max - self.min
    }

    /// Surface area, the probability weight of the surface area heuristic; 0 for the empty box.
    pub fn surface_area(&self) -> f32 {
        if self.is_empty() {
            return 0.0;
        }
        let e = self.extent();
        2.0 * (e.x * e.y + e.y * e.z + e.z * e.x)
    }

    /// Whether `p` lies in the box (boundary included).
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }
}

/// An orthonormal frame around a unit normal, for turning local directions into world ones.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// First tangent.
    pub s: Vec3,
    /// Second tangent.
    pub t: Vec3,
    /// The normal.
    pub n: Vec3,
}

impl Frame {
    /// A frame with `n` as its third axis (Duff et al. 2017, branchless).
    pub fn from_normal(n: Vec3) -> Self {
        let sign = 1.0f32.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        let s = Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        let t = Vec3::new(b, sign + n.y * n.y * a, -n.y);
        Self { s, t, n }
    }

    /// Local coordinates to world.
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        self.s * v.x + self.t * v.y + self.n * v.z
    }

    /// World coordinates to local.
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.s), v.dot(self.t), v.dot(self.n))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_is_orthonormal_for_any_normal() {
        for n in [
            Vec3::X,
            Vec3::Y,
            Vec3::Z,
            -Vec3::Z,
            Vec3::new(0.3, -0.4, 0.5).normalize(),
            Vec3::new(1e-6, 1e-6, -1.0).normalize(),
        ] {
            let f = Frame::from_normal(n);
            assert!((f.s.length() - 1.0).abs() < 1e-5);
            assert!((f.t.length() - 1.0).abs() < 1e-5);
            assert!(f.s.dot(f.t).abs() < 1e-5);
            assert!(f.s.dot(n).abs() < 1e-5);
            assert!(f.t.dot(n).abs() < 1e-5);
            let v = Vec3::new(0.2, 0.5, -0.7);
            assert!((f.to_local(f.to_world(v)) - v).length() < 1e-5);
        }
    }

    #[test]
    fn a_hit_stays_one_cache_line() {
        assert_eq!(std::mem::size_of::<Hit>(), 64);
    }

    #[test]
    fn shading_frame_follows_dpdu() {
        let n = Vec3::new(0.0, 0.6, 0.8);
        let c = SurfaceCoords {
            uv: Vec2::ZERO,
            dpdu: Vec3::new(2.0, 1.0, 0.0),
            dpdv: Vec3::ZERO,
        };
        let f = c.shading_frame(n);
        assert!(f.s.dot(n).abs() < 1e-6 && (f.s.length() - 1.0).abs() < 1e-6);
        assert!((f.t - n.cross(f.s)).length() < 1e-6);
        // s lies in the plane of n and dpdu, on dpdu's side.
        assert!(f.s.dot(c.dpdu) > 0.0 && f.s.dot(n.cross(c.dpdu)).abs() < 1e-6);
        // A dpdu along n (or none) falls back to a frame about n.
        for dpdu in [n * 3.0, Vec3::ZERO] {
            let f = SurfaceCoords { dpdu, ..c }.shading_frame(n);
            assert_eq!(f, Frame::from_normal(n));
        }
    }

    #[test]
    fn spawned_ray_leaves_on_the_side_it_points_to() {
        let p = Vec3::new(0.0, 0.0, 0.0);
        let n = Vec3::Y;
        assert!(Ray::spawn(p, n, Vec3::Y).origin.y > 0.0);
        assert!(Ray::spawn(p, n, -Vec3::Y).origin.y < 0.0);
    }
}
