//! Mitsuba's `<transform>`: `translate`, `rotate`, `scale`, `matrix` and `lookat`, composed in
//! document order (each later operation is applied after the earlier ones, that is, multiplied
//! on the left), and the checks that a transform is what a camera, a light or a sphere needs.

use super::xml::{El, Problem, Read, numbers, parse_f32, xyz};
use crate::geometry::{Frame, Vec3};
use glam::{Affine3A, Mat3A};

/// The matrix of a `<transform>` element.
pub(super) fn read_transform(el: El) -> Read<Affine3A> {
    let mut m = Affine3A::IDENTITY;
    for op in el.children()? {
        let step = match op.tag() {
            "translate" => {
                op.check_attrs(&["x", "y", "z", "value"], &[])?;
                Affine3A::from_translation(xyz(&op, Some(0.0))?.into())
            }
            "scale" => {
                op.check_attrs(&["x", "y", "z", "value"], &[])?;
                Affine3A::from_scale(xyz(&op, Some(1.0))?.into())
            }
            "rotate" => {
                if let Some(a) = op.attr("axis") {
                    return Err(Problem {
                        offset: a.name_at,
                        field: op.path().to_string(),
                        message: "Mitsuba 3's <rotate> has no `axis` attribute: give the axis as \
                                  `x`/`y`/`z` attributes or as `value=\"x, y, z\"`"
                            .to_string(),
                    });
                }
                op.check_attrs(&["x", "y", "z", "value", "angle"], &["angle"])?;
                let axis = xyz(&op, Some(0.0))?;
                let angle = op.required("angle")?;
                let degrees = parse_f32(&op, angle, &angle.value)?;
                let Some(axis) = axis.try_normalize() else {
                    return Err(op.problem("<rotate> needs a non-zero axis (set `x`, `y` or `z`)"));
                };
                Affine3A::from_axis_angle(axis.into(), degrees.to_radians())
            }
            "matrix" => {
                op.check_attrs(&["value"], &["value"])?;
                let value = op.required("value")?;
                let n = numbers(&op, value)?;
                match n.len() {
                    16 => {
                        if n[12] != 0.0 || n[13] != 0.0 || n[14] != 0.0 || n[15] != 1.0 {
                            return Err(op.attr_problem(
                                value,
                                format!(
                                    "the last row of the matrix must be 0 0 0 1 (only affine maps are \
                                     supported), found {} {} {} {}",
                                    n[12], n[13], n[14], n[15]
                                ),
                            ));
                        }
                        // Row-major, as written.
                        Affine3A::from_cols_array(&[
                            n[0], n[4], n[8], n[1], n[5], n[9], n[2], n[6], n[10], n[3], n[7],
                            n[11],
                        ])
                    }
                    9 => Affine3A::from_mat3(
                        Mat3A::from_cols_array(&[
                            n[0], n[3], n[6], n[1], n[4], n[7], n[2], n[5], n[8],
                        ])
                        .into(),
                    ),
                    k => {
                        return Err(op.attr_problem(
                            value,
                            format!("a <matrix> takes 16 numbers (or 9 for a 3×3 one), found {k}"),
                        ));
                    }
                }
            }
            "lookat" => {
                op.check_attrs(&["origin", "target", "up"], &["origin", "target"])?;
                let vector = |name: &str| -> Read<Option<Vec3>> {
                    let Some(a) = op.attr(name) else {
                        return Ok(None);
                    };
                    let n = numbers(&op, a)?;
                    match n.as_slice() {
                        [x, y, z] => Ok(Some(Vec3::new(*x, *y, *z))),
                        _ => Err(op.attr_problem(
                            a,
                            format!(
                                "`{name}` must have three numbers, found {} in {}",
                                n.len(),
                                a.shown()
                            ),
                        )),
                    }
                };
                let origin = vector("origin")?.unwrap_or_default();
                let target = vector("target")?.unwrap_or_default();
                let up = vector("up")?;
                let target_attr = op.required("target")?;
                let Some(dir) = (target - origin).try_normalize() else {
                    return Err(op.attr_problem(
                        target_attr,
                        "the lookat `target` must differ from its `origin`",
                    ));
                };
                // Without `up` (or with a zero one) Mitsuba takes any perpendicular direction.
                let up = match up {
                    Some(u) if u != Vec3::ZERO => u,
                    _ => Frame::from_normal(dir).s,
                };
                look_at(origin, dir, up).ok_or_else(|| {
                    op.attr_problem(
                        op.attr("up").unwrap_or(target_attr),
                        "the lookat `up` is parallel to the view direction from `origin` to `target`",
                    )
                })?
            }
            other => {
                return Err(op.problem(format!(
                    "<{other}> cannot appear in a <transform>, which takes <translate>, <rotate>, \
                     <scale>, <matrix> and <lookat>"
                )));
            }
        };
        m = step * m;
    }
    if !m.is_finite() {
        return Err(el.problem("the transform is not finite"));
    }
    Ok(m)
}

/// Mitsuba's `Transform4f::look_at`: local +z along `dir`, +y up, +x to the left
/// (`up × dir`), placed at `origin`; `None` if `up` is parallel to `dir`.
pub(super) fn look_at(origin: Vec3, dir: Vec3, up: Vec3) -> Option<Affine3A> {
    let left = up.cross(dir).try_normalize()?;
    let new_up = dir.cross(left);
    Some(Affine3A::from_cols(left, new_up, dir, origin))
}

/// The scale `s` of a linear map that is `s` times a rotation (or a reflection), if it is one;
/// `None` for a map that scales directions unequally or shears them.
pub(super) fn uniform_scale(m: &Mat3A) -> Option<f32> {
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
