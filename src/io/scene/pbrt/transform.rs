//! pbrt's transforms: its `LookAt`, and points and directions carried by its 4×4 matrices.

use crate::geometry::Vec3;
use glam::{Mat4, Vec3 as V3};

/// A point transformed by a 4×4 matrix that may be projective (pbrt's transforms are).
pub(super) fn apply_point(m: &glam::Mat4, p: Vec3) -> Vec3 {
    Vec3::from(m.project_point3(p.into()))
}

/// A direction transformed by the linear part of a matrix.
pub(super) fn apply_vector(m: &glam::Mat4, v: Vec3) -> Vec3 {
    Vec3::from(m.transform_vector3(v.into()))
}

/// pbrt's `LookAt`: the camera-from-world matrix of an eye at `eye` looking at `target` with
/// `up` up, and its inverse — the camera's +z along the view, +y up and +x along `up × view`:
/// pbrt's camera space is left-handed.
pub fn look_at(eye: V3, target: V3, up: V3) -> Option<(Mat4, Mat4)> {
    let dir = (target - eye).try_normalize()?;
    let right = up.try_normalize()?.cross(dir).try_normalize()?;
    let new_up = dir.cross(right);
    let world_from_camera = Mat4::from_cols(
        right.extend(0.0),
        new_up.extend(0.0),
        dir.extend(0.0),
        eye.extend(1.0),
    );
    Some((world_from_camera.inverse(), world_from_camera))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn look_at_puts_x_along_up_cross_view() {
        // Looking down -z with +y up, pbrt's camera +x is world -x: the left-handed camera.
        let (cam_from_world, world_from_camera) =
            look_at(V3::new(0.0, 0.0, 5.0), V3::ZERO, V3::Y).unwrap();
        assert!((cam_from_world * world_from_camera).abs_diff_eq(Mat4::IDENTITY, 1e-6));
        let x = world_from_camera.transform_vector3(V3::X);
        let z = world_from_camera.transform_vector3(V3::Z);
        assert!((x - V3::new(-1.0, 0.0, 0.0)).length() < 1e-6, "{x}");
        assert!((z - V3::new(0.0, 0.0, -1.0)).length() < 1e-6, "{z}");
        assert!(look_at(V3::ZERO, V3::Y, V3::Y).is_none());
    }
}
