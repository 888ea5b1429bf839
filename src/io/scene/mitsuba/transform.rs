//! Mitsuba's transform conventions as plain maps: `look_at` (local +z towards the target, +y up,
//! +x to the left), affine matrices from Mitsuba's row-major lists, and the check that a map is
//! a rotation times a uniform scale (what a camera, a light or a sphere needs). It knows
//! nothing of XML: [`super::xml`] reads the `<transform>` operations and composes them here.

use crate::geometry::Vec3;
use glam::{Affine3A, Mat3A};

/// Mitsuba's `Transform4f::look_at`: local +z along `dir`, +y up, +x to the left
/// (`up × dir`), placed at `origin`; `None` if `up` is parallel to `dir`.
pub(super) fn look_at(origin: Vec3, dir: Vec3, up: Vec3) -> Option<Affine3A> {
    let left = up.cross(dir).try_normalize()?;
    let new_up = dir.cross(left);
    Some(Affine3A::from_cols(left, new_up, dir, origin))
}

/// The check that a map is a rotation times a uniform scale, which the plugins' constructors
/// share.
pub(super) use crate::plugin::transform::uniform_scale;

/// The affine map of a `<matrix>`'s numbers, row-major: 16 (a 4×4 whose last row must be
/// `0 0 0 1`) or 9 (a 3×3 linear map); an error saying what is wrong otherwise.
pub(super) fn matrix_from_rows(n: &[f32]) -> Result<Affine3A, String> {
    match n.len() {
        16 => {
            if n[12] != 0.0 || n[13] != 0.0 || n[14] != 0.0 || n[15] != 1.0 {
                return Err(format!(
                    "the last row of the matrix must be 0 0 0 1 (only affine maps are \
                     supported), found {} {} {} {}",
                    n[12], n[13], n[14], n[15]
                ));
            }
            // Row-major, as written.
            Ok(Affine3A::from_cols_array(&[
                n[0], n[4], n[8], n[1], n[5], n[9], n[2], n[6], n[10], n[3], n[7], n[11],
            ]))
        }
        9 => Ok(Affine3A::from_mat3(
            Mat3A::from_cols_array(&[n[0], n[3], n[6], n[1], n[4], n[7], n[2], n[5], n[8]]).into(),
        )),
        k => Err(format!(
            "a <matrix> takes 16 numbers (or 9 for a 3×3 one), found {k}"
        )),
    }
}
