//! What the plugins' constructors read of where a scene puts things: points and directions,
//! Mitsuba's `to_world`, TOML's `transform` table ([`Srt`]), and the check that a transform is
//! a rotation times a uniform scale, what a light's cone or a sphere needs.

use super::{ByFormat, Properties, Read, Site, Value};
use crate::geometry::Srt;
use crate::geometry::{Transform, Vec3};
use glam::{Affine3A, Mat3A};

impl Properties {
    /// A point or direction: Mitsuba's `<point>`/`<vector>`, TOML's `[x, y, z]`; with where
    /// it is given.
    pub fn vector(&self, name: &str) -> Read<Option<(Vec3, Site)>> {
        Ok(self.vector_with_components(name)?.map(|(v, at, _)| (v, at)))
    }

    /// A vector as [`Self::vector`] reads it, with where each component is (TOML's `[x, y,
    /// z]` says; Mitsuba's components are all at the element).
    pub fn vector_with_components(&self, name: &str) -> Read<Option<(Vec3, Site, [Site; 3])>> {
        let Some(q) = self.get(name) else {
            return Ok(None);
        };
        match &q.value {
            Value::Vector(v) => Ok(Some((*v, q.at.clone(), [0, 1, 2].map(|_| q.at.clone())))),
            Value::Rgb(c, sites) => {
                let components = sites
                    .as_deref()
                    .cloned()
                    .unwrap_or_else(|| [0, 1, 2].map(|_| q.at.clone()));
                Ok(Some((*c, q.at.clone(), components)))
            }
            _ => Err(self.wrong(
                q,
                ByFormat::new("a <point>", "[x, y, z], an array of 3 numbers"),
            )),
        }
    }

    /// A vector that must be given: an error at the plugin where it is left out.
    pub fn required_vector(&self, name: &str) -> Read<(Vec3, Site)> {
        self.vector(name)?.ok_or_else(|| {
            self.missing("point", name).problem(format!(
                "missing field `{name}`; expected [x, y, z], an array of 3 numbers"
            ))
        })
    }

    /// A vector whose every component must be `rule` (`ok`), `default` if left out; an error
    /// at the first component that is not.
    pub fn vector_each(
        &self,
        name: &str,
        default: Vec3,
        ok: impl Fn(f32) -> bool,
        rule: &str,
    ) -> Read<Vec3> {
        let Some((v, _, components)) = self.vector_with_components(name)? else {
            return Ok(default);
        };
        for (value, at) in v.to_array().into_iter().zip(&components) {
            if !ok(value) {
                return Err(at.problem(format!("must be {rule}, found {value}")));
            }
        }
        Ok(v)
    }

    /// `to_world`, if given, with where it is.
    pub fn to_world(&self) -> Read<Option<(Affine3A, Site)>> {
        let Some(q) = self.get("to_world") else {
            return Ok(None);
        };
        match &q.value {
            Value::Transform(m) => Ok(Some((*m, q.element.clone()))),
            _ => Err(self.wrong(q, ByFormat::new("a <transform>", "a transform"))),
        }
    }

    /// `to_world`, the identity if left out (reported, then, where it would be given).
    pub fn to_world_or_identity(&self) -> Read<(Affine3A, Site)> {
        Ok(self
            .to_world()?
            .unwrap_or_else(|| (Affine3A::IDENTITY, self.missing("transform", "to_world"))))
    }

    /// The transform of a canonical shape scaled by `size` and placed by TOML's `transform`
    /// table ([`Srt`], the identity if left out); a degenerate one is an error at its `scale`.
    pub fn placed_by_srt(&self, size: Vec3) -> Read<Transform> {
        let (srt, at) = match self.get("transform") {
            None => (Srt::IDENTITY, self.missing("transform", "transform.scale")),
            Some(q) => match &q.value {
                Value::Srt(srt, at) => (*srt, at.clone()),
                _ => return Err(self.wrong(q, ByFormat::new("a <transform>", "a transform table"))),
            },
        };
        srt.with_size(size).ok_or_else(|| {
            let scale = srt.scale * size;
            at.problem(format!(
                "makes the shape degenerate: its scaled size [{}, {}, {}] is too small or too \
                 large to invert",
                scale.x, scale.y, scale.z
            ))
        })
    }
}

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

/// The linear part of a `to_world` that must be a rotation (a light's frame: a scale or shear
/// would distort its directions); the error at `at` names the `what` it places.
pub fn rotation_of(m: &Affine3A, at: &Site, what: &str) -> Read<Mat3A> {
    match uniform_scale(&m.matrix3) {
        Some(s) if (s - 1.0).abs() <= 1e-4 => Ok(m.matrix3),
        _ => Err(at.problem(format!(
            "the {what}'s `to_world` must be a rotation and a translation: a scale or shear \
             would distort its directions"
        ))),
    }
}
