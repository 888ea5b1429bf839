//! What the plugins' constructors check of a transform a scene gives (Mitsuba's `to_world`):
//! that it is a rotation times a uniform scale, what a light's cone or a sphere needs.

use glam::Mat3A;

/// The scale `s` of a linear map that is `s` times a rotation (or a reflection), if it is one;
/// `None` for a map that scales directions unequally or shears them.
pub fn uniform_scale(m: &Mat3A) -> Option<f32> {
    let cols = [m.x_axis, m.y_axis, m.z_axis];
    let lengths = cols.map(|c| c.length());
    let s = lengths[0];
    if !(s > 0.0 && s.is_finite()) {
        return None;
    }
    let tolerance = 1e-4;
    let equal = lengths.iter().all(|l| (l - s).abs() <= tolerance * s);
    let orthogonal = [(0, 1), (0, 2), (1, 2)]
        .iter()
        .all(|&(i, j)| cols[i].dot(cols[j]).abs() <= tolerance * s * s);
    (equal && orthogonal).then_some(s)
}
