//! A field of view as Mitsuba gives one to a perspective sensor and to a projector: `fov`
//! measured along `fov_axis`, or a `focal_length` on 35 mm film (Mitsuba's `parse_fov`). The
//! Mitsuba sensor reader and the projector's constructor both read it through here.

use super::{Read, Site};

/// Mitsuba's `parse_fov`: the horizontal field of view in degrees from `fov` measured along
/// `axis` (`x`, `y`, `diagonal`, `smaller` or `larger`) of a film of aspect `width / height`.
pub fn horizontal_fov(fov_degrees: f64, axis: &str, aspect: f64) -> Option<f64> {
    let axis = match axis {
        "smaller" if aspect > 1.0 => "y",
        "smaller" => "x",
        "larger" if aspect > 1.0 => "x",
        "larger" => "y",
        other => other,
    };
    let half = (0.5 * fov_degrees).to_radians();
    match axis {
        "x" => Some(fov_degrees),
        "y" => Some(2.0 * (half.tan() * aspect).atan().to_degrees()),
        "diagonal" => {
            let diagonal = 2.0 * half.tan();
            let width = diagonal / (1.0 + 1.0 / (aspect * aspect)).sqrt();
            Some(2.0 * (0.5 * width).atan().to_degrees())
        }
        _ => None,
    }
}

/// The vertical field of view in degrees of a film of aspect `width / height` whose
/// horizontal one is `x_fov_degrees`.
pub fn vertical_fov(x_fov_degrees: f64, aspect: f64) -> f64 {
    2.0 * ((0.5 * x_fov_degrees).to_radians().tan() / aspect)
        .atan()
        .to_degrees()
}

/// What a scene gives of a field of view, each with where it is: `fov` (degrees),
/// `focal_length` (`"50mm"`) and `fov_axis`.
pub struct FovGiven<'a> {
    /// `fov`, if given.
    pub fov: Option<(f32, Site)>,
    /// `focal_length`, if given.
    pub focal_length: Option<(&'a str, Site)>,
    /// `fov_axis`, if given.
    pub axis: Option<(&'a str, Site)>,
    /// Where an error about a default is reported (the sensor or projector).
    pub owner: Site,
}

/// The horizontal field of view in degrees that `given` makes for an image of aspect
/// `width / height`: from `fov` (along `fov_axis`, `x` by default) or from `focal_length`
/// (35 mm film equivalent, `50mm` by default), not both.
pub fn x_fov(given: &FovGiven, aspect: f64) -> Read<f64> {
    Ok(match (&given.fov, &given.focal_length) {
        (Some(_), Some((_, at))) => {
            return Err(at.problem("give either `fov` or `focal_length`, not both"));
        }
        (Some((fov, at)), None) => {
            let fov = super::check(
                *fov,
                at,
                |f| f > 0.0 && f < 180.0,
                "strictly between 0 and 180 degrees",
            )?;
            let (axis, axis_at) = match &given.axis {
                Some((a, at)) => (a.to_ascii_lowercase(), Some(at)),
                None => ("x".to_string(), None),
            };
            horizontal_fov(fov as f64, &axis, aspect).ok_or_else(|| {
                axis_at.unwrap_or(at).problem(format!(
                    "`fov_axis` must be one of \"x\", \"y\", \"diagonal\", \"smaller\" or \
                     \"larger\", found {axis:?}"
                ))
            })?
        }
        (None, focal) => {
            if let Some((_, at)) = &given.axis {
                return Err(at.problem(
                    "`fov_axis` applies to `fov`, and none is given (the field of view \
                     comes from `focal_length`)",
                ));
            }
            let (text, at) = match focal {
                Some((t, at)) => (t.to_string(), at),
                None => ("50mm".to_string(), &given.owner),
            };
            let number = text.strip_suffix("mm").unwrap_or(&text).trim();
            let f: f64 = number
                .parse()
                .ok()
                .filter(|f: &f64| *f > 0.0 && f.is_finite())
                .ok_or_else(|| {
                    at.problem(format!(
                        "`focal_length` must be a positive length in millimetres such as \
                         \"50mm\", found {text:?}"
                    ))
                })?;
            // A 35 mm film (36 × 24 mm): the focal length gives the diagonal field of view.
            let diagonal = 2.0
                * ((36.0f64 * 36.0 + 24.0 * 24.0).sqrt() / (2.0 * f))
                    .atan()
                    .to_degrees();
            horizontal_fov(diagonal, "diagonal", aspect).unwrap()
        }
    })
}
