//! `<sensor>` with its `<film>`, `<rfilter>` and `<sampler>`: the camera and the sampling.

use super::transform::uniform_scale;
use super::xml::{El, Loc, Nested, Props, Read, quoted};
use super::{Reader, at_most_one, check, plugin_type};
use crate::camera::Camera;
use crate::geometry::Vec3;
use crate::io::scene_toml::{MAX_IMAGE_SIZE, MAX_SAMPLES_PER_PIXEL};
use glam::Affine3A;

/// Mitsuba's default film size.
const DEFAULT_WIDTH: u32 = 768;
const DEFAULT_HEIGHT: u32 = 576;

/// What the sensor element gives.
pub(super) struct SensorSettings {
    pub camera: Camera,
    pub samples_per_pixel: u32,
    pub seed: Option<u64>,
}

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

/// Mitsuba's sample count for a sampler asked for `n` per pixel: some samplers round it up to
/// the pattern they can stratify.
pub fn rounded_sample_count(sampler: &str, n: u32) -> u32 {
    match sampler {
        "stratified" => {
            let mut r = 1u32;
            while r * r < n {
                r += 1;
            }
            r * r
        }
        "ldsampler" => {
            let mut r = 2u32;
            while r * r < n {
                r = (r + 1).next_power_of_two();
            }
            r * r
        }
        "orthogonal" => {
            let is_prime = |x: u32| (2..=x / 2).all(|i| x % i != 0);
            let mut r = 2u32;
            while r * r < n || !is_prime(r) {
                r += 1;
            }
            r * r
        }
        "multijitter" => {
            // A grid of r0 × r1 × r1 cells with r1 = ⌊∛n⌋.
            let mut r1 = 1u32;
            while (r1 + 1).pow(3) <= n {
                r1 += 1;
            }
            let r0 = n.div_ceil(r1 * r1);
            r0 * r1 * r1
        }
        _ => n,
    }
}

impl Reader {
    /// `<sensor type="perspective">` with its film and sampler.
    pub(super) fn sensor(&mut self, el: El) -> Read<SensorSettings> {
        plugin_type(
            &el,
            "sensor",
            &["perspective"],
            &[
                ("thinlens", "caustic's camera is a pinhole"),
                ("orthographic", "caustic's camera is a perspective pinhole"),
                ("telecentric", "caustic's camera is a perspective pinhole"),
                ("radiancemeter", "caustic renders images"),
                ("irradiancemeter", "caustic renders images"),
                ("distant", "caustic renders images"),
                ("batch", "caustic renders one view"),
            ],
        )?;
        let props = Props::read(el, &["film", "sampler"])?;
        let film = at_most_one(&props, "film", "a sensor has one film")?;
        let sampler = at_most_one(&props, "sampler", "a sensor has one sampler")?;
        let (width, height) = match film {
            Some(f) => self.film(f)?,
            None => (DEFAULT_WIDTH, DEFAULT_HEIGHT),
        };
        let (samples_per_pixel, seed) = match sampler {
            Some(s) => self.sampler(s)?,
            // Mitsuba's default sampler: independent, 4 samples per pixel.
            None => (4, None),
        };
        let aspect = width as f64 / height as f64;

        let fov = props.float("fov")?;
        let focal = props.string("focal_length")?;
        let axis = props.string("fov_axis")?;
        let x_fov = match (&fov, &focal) {
            (Some(_), Some((_, loc))) => {
                return Err(loc.problem("give either `fov` or `focal_length`, not both"));
            }
            (Some((fov, loc)), None) => {
                let fov = check(
                    *fov,
                    loc,
                    |f| f > 0.0 && f < 180.0,
                    "strictly between 0 and 180 degrees",
                )?;
                let (axis, axis_loc) = match &axis {
                    Some((a, loc)) => (a.to_ascii_lowercase(), Some(loc)),
                    None => ("x".to_string(), None),
                };
                horizontal_fov(fov as f64, &axis, aspect).ok_or_else(|| {
                    axis_loc.unwrap_or(loc).problem(format!(
                        "`fov_axis` must be one of \"x\", \"y\", \"diagonal\", \"smaller\" or \"larger\", found {axis:?}"
                    ))
                })?
            }
            (None, focal) => {
                if let Some((_, loc)) = &axis {
                    return Err(loc.problem(
                        "`fov_axis` applies to `fov`, and the sensor has none (its field of view \
                         comes from `focal_length`)",
                    ));
                }
                let (text, loc) = match focal {
                    Some((t, loc)) => (t.to_string(), Some(loc.clone())),
                    None => ("50mm".to_string(), None),
                };
                let number = text.strip_suffix("mm").unwrap_or(&text).trim();
                let f: f64 = number
                    .parse()
                    .ok()
                    .filter(|f: &f64| *f > 0.0 && f.is_finite())
                    .ok_or_else(|| {
                        loc.clone().unwrap_or_else(|| el.loc()).problem(format!(
                            "`focal_length` must be a positive length in millimetres such as \"50mm\", found {text:?}"
                        ))
                    })?;
                // A 35 mm film (36 × 24 mm): the focal length gives the diagonal field of view.
                let diagonal = 2.0
                    * ((36.0f64 * 36.0 + 24.0 * 24.0).sqrt() / (2.0 * f))
                        .atan()
                        .to_degrees();
                horizontal_fov(diagonal, "diagonal", aspect).unwrap()
            }
        };
        let fov_y = vertical_fov(x_fov, aspect) as f32;
        if !(fov_y > 0.0 && fov_y < 180.0) {
            let loc = fov.map_or_else(|| el.loc(), |(_, l)| l);
            return Err(loc.problem(format!(
                "gives a vertical field of view of {fov_y} degrees on a {width}×{height} film, \
                 which must be strictly between 0 and 180"
            )));
        }

        // The clipping planes are checked as Mitsuba checks them, then ignored.
        let near = props.float("near_clip")?;
        let far = props.float("far_clip")?;
        let near_value = match &near {
            Some((v, loc)) => check(*v, loc, |v| v > 0.0, "greater than 0")?,
            None => 1e-2,
        };
        if let Some((v, loc)) = &far {
            check(
                *v,
                loc,
                |v| v > near_value,
                &format!("greater than `near_clip` ({near_value})"),
            )?;
        } else if near_value >= 1e4 {
            let (_, loc) = near.unwrap();
            return Err(loc.problem("must be smaller than `far_clip` (10000 by default)"));
        }

        let (m, loc) = match props.transform("to_world")? {
            Some((m, loc)) => (m, loc),
            None => (Affine3A::IDENTITY, props.missing("transform", "to_world")),
        };
        let camera = camera_from_matrix(&m, &loc, fov_y, width, height)?;
        props.finish()?;
        Ok(SensorSettings {
            camera,
            samples_per_pixel,
            seed,
        })
    }

    /// `<film type="hdrfilm">`: its size.
    fn film(&mut self, nested: Nested) -> Read<(u32, u32)> {
        let el = nested.obj;
        plugin_type(
            &el,
            "film",
            &["hdrfilm"],
            &[("specfilm", "caustic renders RGB")],
        )?;
        let props = Props::read(el, &["rfilter"])?;
        let size = |name: &'static str, default: u32| -> Read<u32> {
            match props.integer(name)? {
                None => Ok(default),
                Some((v, loc)) => {
                    if v < 1 || v > MAX_IMAGE_SIZE as i64 {
                        return Err(loc.problem(format!(
                            "`{name}` must be between 1 and {MAX_IMAGE_SIZE} pixels, found {v}"
                        )));
                    }
                    Ok(v as u32)
                }
            }
        };
        let width = size("width", DEFAULT_WIDTH)?;
        let height = size("height", DEFAULT_HEIGHT)?;
        // The output format is chosen by caustic's command line; these are checked and ignored.
        let one_of = |name: &'static str, values: &[&str]| -> Read<()> {
            if let Some((v, loc)) = props.string(name)? {
                if !values.contains(&v.to_ascii_lowercase().as_str()) {
                    return Err(loc.problem(format!(
                        "`{name}` must be one of {}, found {v:?}",
                        quoted(values.iter().copied())
                    )));
                }
            }
            Ok(())
        };
        one_of("file_format", &["openexr", "exr", "rgbe", "hdr", "pfm"])?;
        one_of(
            "pixel_format",
            &["luminance", "luminance_alpha", "rgb", "rgba", "xyz", "xyza"],
        )?;
        one_of("component_format", &["float16", "float32", "uint32"])?;
        if let Some(rfilter) =
            at_most_one(&props, "rfilter", "a film has one reconstruction filter")?
        {
            plugin_type(
                &rfilter.obj,
                "reconstruction filter",
                &["box"],
                &[
                    (
                        "gaussian",
                        "caustic averages the samples of each pixel (a box filter)",
                    ),
                    (
                        "tent",
                        "caustic averages the samples of each pixel (a box filter)",
                    ),
                    (
                        "mitchell",
                        "caustic averages the samples of each pixel (a box filter)",
                    ),
                    (
                        "catmullrom",
                        "caustic averages the samples of each pixel (a box filter)",
                    ),
                    (
                        "lanczos",
                        "caustic averages the samples of each pixel (a box filter)",
                    ),
                ],
            )?;
            Props::read(rfilter.obj, &[])?.finish()?;
        }
        props.finish()?;
        Ok((width, height))
    }

    /// `<sampler>`: the samples per pixel (as Mitsuba rounds them) and the seed.
    fn sampler(&mut self, nested: Nested) -> Read<(u32, Option<u64>)> {
        let el = nested.obj;
        let kind = plugin_type(
            &el,
            "sampler",
            &[
                "independent",
                "stratified",
                "multijitter",
                "orthogonal",
                "ldsampler",
            ],
            &[],
        )?;
        let props = Props::read(el, &[])?;
        let count = match props.integer("sample_count")? {
            None => 4,
            Some((n, loc)) => {
                if n < 1 || n > MAX_SAMPLES_PER_PIXEL as i64 {
                    return Err(loc.problem(format!(
                        "`sample_count` must be between 1 and {MAX_SAMPLES_PER_PIXEL}, found {n}"
                    )));
                }
                n as u32
            }
        };
        let seed = match props.integer("seed")? {
            None => None,
            Some((s, loc)) => {
                if s < 0 {
                    return Err(loc.problem(format!("`seed` must be at least 0, found {s}")));
                }
                Some(s as u64)
            }
        };
        if kind != "independent" && kind != "ldsampler" {
            props.boolean("jitter")?;
        }
        if kind == "orthogonal" {
            props.integer("strength")?;
        }
        props.finish()?;
        let count = rounded_sample_count(kind, count).min(MAX_SAMPLES_PER_PIXEL);
        Ok((count, seed))
    }
}

/// The camera of a Mitsuba perspective sensor placed by `m`: Mitsuba's camera looks along its
/// local +z with +y up and +x to the left of the image.
fn camera_from_matrix(
    m: &Affine3A,
    loc: &Loc,
    fov_y: f32,
    width: u32,
    height: u32,
) -> Read<Camera> {
    let linear = m.matrix3;
    let Some(scale) = uniform_scale(&linear) else {
        return Err(loc.problem(
            "the sensor's `to_world` must be a rotation and translation (with at most a uniform \
             scale): a shear or an unequal scale would distort the image",
        ));
    };
    if linear.determinant() < 0.0 {
        return Err(loc.problem(
            "the sensor's `to_world` mirrors the image (its determinant is negative), which \
             caustic's camera cannot do",
        ));
    }
    let position = Vec3::from(m.translation);
    let forward = Vec3::from(linear.z_axis) / scale;
    let up = Vec3::from(linear.y_axis) / scale;
    Ok(Camera {
        position,
        look_at: position + forward,
        up,
        fov_y_degrees: fov_y,
        width,
        height,
    })
}
