//! Affine placement of canonical shapes: translate, rotate, scale.

use super::{Aabb, Ray, Vec3};
use glam::{Affine3A, EulerRot, Mat3A, Quat};

/// An invertible affine map from a shape's object space to world space, kept together with its
/// inverse and the matrix that carries normals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    world_from_object: Affine3A,
    object_from_world: Affine3A,
    /// Inverse transpose of the linear part: normals transform by it.
    normal_matrix: Mat3A,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Self = Self {
        world_from_object: Affine3A::IDENTITY,
        object_from_world: Affine3A::IDENTITY,
        normal_matrix: Mat3A::IDENTITY,
    };

    /// From an affine matrix; `None` if it is singular.
    pub fn from_affine(world_from_object: Affine3A) -> Option<Self> {
        let det = world_from_object.matrix3.determinant();
        if !det.is_finite() || det.abs() < 1e-12 {
            return None;
        }
        let object_from_world = world_from_object.inverse();
        let normal_matrix = object_from_world.matrix3.transpose();
        Some(Self {
            world_from_object,
            object_from_world,
            normal_matrix,
        })
    }

    /// Scale first, then rotate by Euler angles in degrees (about x, then y, then z, in the
    /// fixed world frame), then translate. `None` if a scale factor is zero.
    pub fn from_srt(scale: Vec3, rotate_degrees: Vec3, translate: Vec3) -> Option<Self> {
        let r = rotate_degrees * (std::f32::consts::PI / 180.0);
        let rotation = Quat::from_euler(EulerRot::ZYX, r.z, r.y, r.x);
        Self::from_affine(Affine3A::from_scale_rotation_translation(
            scale.into(),
            rotation,
            translate.into(),
        ))
    }

    /// The world-from-object matrix.
    pub fn matrix(&self) -> Affine3A {
        self.world_from_object
    }

    /// A world-space point in object space.
    pub fn point_to_object(&self, p: Vec3) -> Vec3 {
        self.object_from_world.transform_point3a(p)
    }

    /// An object-space point in world space.
    pub fn point_to_world(&self, p: Vec3) -> Vec3 {
        self.world_from_object.transform_point3a(p)
    }

    /// An object-space direction in world space.
    pub fn vector_to_world(&self, v: Vec3) -> Vec3 {
        self.world_from_object.transform_vector3a(v)
    }

    /// An object-space normal as a unit world-space normal.
    pub fn normal_to_world(&self, n: Vec3) -> Vec3 {
        (self.normal_matrix * n).normalize()
    }

    /// A world-space normal as an object-space one, not normalised (the transpose of the
    /// linear part, the inverse of [`Transform::normal_to_world`] up to length).
    pub fn normal_to_object(&self, n: Vec3) -> Vec3 {
        self.world_from_object.matrix3.transpose() * n
    }

    /// A world ray in object space. The direction is not renormalised, so ray parameters `t`
    /// are the same in both spaces.
    pub fn ray_to_object(&self, ray: &Ray) -> Ray {
        Ray::new(
            self.object_from_world.transform_point3a(ray.origin),
            self.object_from_world.transform_vector3a(ray.dir),
        )
    }

    /// World bounds of an object-space box (the box of its eight transformed corners).
    pub fn bounds_to_world(&self, b: Aabb) -> Aabb {
        let mut out = Aabb::EMPTY;
        for i in 0..8 {
            let corner = Vec3::new(
                if i & 1 == 0 { b.min.x } else { b.max.x },
                if i & 2 == 0 { b.min.y } else { b.max.y },
                if i & 4 == 0 { b.min.z } else { b.max.z },
            );
            out = out.grow(self.point_to_world(corner));
        }
        out
    }
}

/// A placement as its parts: a scale along the shape's own axes, a rotation in degrees (about
/// x, then y, then z, in the fixed world frame) and a translation, as TOML's `transform`
/// tables give one. Kept in parts so that a shape's own size composes into the scale exactly
/// as [`Transform::from_srt`] composes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Srt {
    /// The scale along the shape's own axes.
    pub scale: Vec3,
    /// The rotation in degrees.
    pub rotate_degrees: Vec3,
    /// The translation.
    pub translate: Vec3,
}

impl Srt {
    /// No placement at all.
    pub const IDENTITY: Self = Self {
        scale: Vec3::ONE,
        rotate_degrees: Vec3::ZERO,
        translate: Vec3::ZERO,
    };

    /// The transform of a canonical shape scaled by `size` first; `None` if it is degenerate.
    pub fn with_size(&self, size: Vec3) -> Option<Transform> {
        Transform::from_srt(self.scale * size, self.rotate_degrees, self.translate)
    }
}
