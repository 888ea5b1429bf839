//! `<sensor>` with its `<film>`, `<rfilter>` and `<sampler>`: the camera and the sampling.

use super::reader::Reader;
use super::transform::uniform_scale;
use super::xml::{El, Loc, Nested, Props, Read, quoted};
use super::{at_most_one, check, plugin_type};
use crate::camera::{Camera, Crop, Projection};
use crate::filter::Filter;
use crate::geometry::Vec3;
use crate::io::scene::toml::{MAX_IMAGE_SIZE, MAX_SAMPLES_PER_PIXEL};
use crate::plugin::fov::{FovGiven, vertical_fov, x_fov};
use glam::Affine3A;

/// Mitsuba's default film size.
const DEFAULT_WIDTH: u32 = 768;
const DEFAULT_HEIGHT: u32 = 576;

/// What a `<film>` gives: the film's size, its crop window (`x`, `y`, width, height in
/// pixels) when it has one, and its filter.
struct Film {
    width: u32,
    height: u32,
    crop: Option<(u32, u32, u32, u32)>,
    filter: Filter,
}

/// What the sensor element gives.
pub(super) struct SensorSettings {
    pub camera: Camera,
    pub samples_per_pixel: u32,
    pub seed: Option<u64>,
    pub filter: Filter,
    /// The far clipping distance, and where it was set (or the sensor, for the default).
    pub far_clip: (f32, Loc),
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
        let kind = plugin_type(
            &el,
            "sensor",
            &["perspective", "thinlens", "orthographic"],
            &[
                (
                    "telecentric",
                    "caustic's orthographic camera has no lens to focus",
                ),
                ("radiancemeter", "caustic renders images"),
                ("irradiancemeter", "caustic renders images"),
                ("distant", "caustic renders images"),
                ("batch", "caustic renders one view"),
            ],
        )?;
        let props = Props::read(el, &["film", "sampler", "medium"])?;
        if let Some((_, index)) = self.media_of(&props, &["exterior"])?.first() {
            self.camera_medium = Some(*index);
        }
        let (film, samples_per_pixel, seed) = self.film_and_sampler(&el, &props)?;
        let (width, height) = (film.width, film.height);
        let aspect = width as f64 / height as f64;

        let perspective = kind != "orthographic";
        let (fov, focal, axis) = if perspective {
            (
                props.float("fov")?,
                props.string("focal_length")?,
                props.string("fov_axis")?,
            )
        } else {
            (None, None, None)
        };
        let given = FovGiven {
            fov: fov.clone().map(|(f, loc)| (f, loc.into())),
            focal_length: focal.map(|(f, loc)| (f, loc.into())),
            axis: axis.map(|(a, loc)| (a, loc.into())),
            owner: el.loc().into(),
        };
        let x_fov = x_fov(&given, aspect)?;
        let fov_y = vertical_fov(x_fov, aspect) as f32;
        if perspective && !(fov_y > 0.0 && fov_y < 180.0) {
            let loc = fov.map_or_else(|| el.loc(), |(_, l)| l);
            return Err(loc.problem(format!(
                "gives a vertical field of view of {fov_y} degrees on a {width}×{height} film, \
                 which must be strictly between 0 and 180"
            )));
        }

        let (near_value, far_clip) = clip_planes(&el, &props)?;

        let (m, loc) = match props.transform("to_world")? {
            Some((m, loc)) => (m, loc),
            None => (Affine3A::IDENTITY, props.missing("transform", "to_world")),
        };
        // Every projective camera of Mitsuba's reads `focus_distance` (its base class does),
        // so that its documentation scenes give it to a pinhole `perspective` camera too,
        // where it changes nothing: only the thin lens focuses.
        let focus_distance = props.float("focus_distance")?;
        let projection = match kind {
            "perspective" => Projection::Perspective {
                fov_y_degrees: fov_y,
            },
            "thinlens" => {
                let (aperture_radius, aperture_loc) =
                    props.float("aperture_radius")?.ok_or_else(|| {
                        props
                            .missing("float", "aperture_radius")
                            .problem("a \"thinlens\" sensor needs its `aperture_radius`")
                    })?;
                check(aperture_radius, &aperture_loc, |r| r >= 0.0, "at least 0")?;
                let focus_distance = match focus_distance {
                    // Mitsuba's projective cameras focus at the far plane by default.
                    None => far_clip.0,
                    Some((d, loc)) => check(d, &loc, |d| d > 0.0, "greater than 0")?,
                };
                Projection::ThinLens {
                    fov_y_degrees: fov_y,
                    // As Mitsuba does, a zero aperture is the smallest one.
                    aperture_radius: aperture_radius.max(f32::EPSILON),
                    focus_distance,
                }
            }
            _ => orthographic(&m, &loc, aspect as f32)?,
        };
        let mut camera = camera_from_matrix(&m, &loc, projection, width, height)?;
        camera.near_clip = near_value;
        if let Some((x, y, w, h)) = film.crop {
            camera.width = w;
            camera.height = h;
            camera.crop = Some(Crop {
                film_aspect: aspect as f32,
                x: (x as f32 / width as f32, (x + w) as f32 / width as f32),
                y: (y as f32 / height as f32, (y + h) as f32 / height as f32),
            });
        }
        props.finish()?;
        Ok(SensorSettings {
            camera,
            samples_per_pixel,
            seed,
            filter: film.filter,
            far_clip,
        })
    }

    /// The sensor's `<film>` and `<sampler>` (each nested or named by a `<ref>`), or Mitsuba's
    /// defaults: the film, the samples per pixel and the seed.
    fn film_and_sampler(&mut self, el: &El, props: &Props) -> Read<(Film, u32, Option<u64>)> {
        let film = at_most_one(props, "film", "a sensor has one film")?;
        let sampler = at_most_one(props, "sampler", "a sensor has one sampler")?;
        let film = match film {
            Some(f) => self.film(f)?,
            None => Film {
                width: DEFAULT_WIDTH,
                height: DEFAULT_HEIGHT,
                crop: None,
                // Mitsuba's default reconstruction filter.
                filter: Filter::Gaussian { stddev: 0.5 },
            },
        };
        let (samples_per_pixel, seed) = match sampler {
            Some(s) => self.sampler(s)?,
            None => {
                self.warn(
                    &el.loc(),
                    "Mitsuba's default sampler (\"independent\", 4 samples per pixel) is \
                     approximated by caustic's stratified pattern: the same expected image, \
                     different noise",
                );
                (4, None)
            }
        };
        Ok((film, samples_per_pixel, seed))
    }

    /// `<film type="hdrfilm">`: its size, crop window and reconstruction filter.
    fn film(&mut self, nested: Nested) -> Read<Film> {
        let el = nested.obj;
        self.render_parts_used.insert(el.id());
        plugin_type(
            &el,
            "film",
            &["hdrfilm"],
            &[("specfilm", "caustic renders RGB")],
        )?;
        let props = Props::read(el, &["rfilter"])?;
        let size = |name: &'static str, default: u32, min: i64| -> Read<(u32, Option<Loc>)> {
            match props.integer(name)? {
                None => Ok((default, None)),
                Some((v, loc)) => {
                    if v < min || v > MAX_IMAGE_SIZE as i64 {
                        return Err(loc.problem(format!(
                            "`{name}` must be between {min} and {MAX_IMAGE_SIZE} pixels, found {v}"
                        )));
                    }
                    Ok((v as u32, Some(loc)))
                }
            }
        };
        let (width, _) = size("width", DEFAULT_WIDTH, 1)?;
        let (height, _) = size("height", DEFAULT_HEIGHT, 1)?;
        let (x, _) = size("crop_offset_x", 0, 0)?;
        let (y, _) = size("crop_offset_y", 0, 0)?;
        let (w, w_loc) = size("crop_width", width.saturating_sub(x).max(1), 1)?;
        let (h, h_loc) = size("crop_height", height.saturating_sub(y).max(1), 1)?;
        for (offset, extent, full, axis, loc) in [
            (x, w, width, "width", w_loc),
            (y, h, height, "height", h_loc),
        ] {
            if u64::from(offset) + u64::from(extent) > u64::from(full) {
                let loc = loc.unwrap_or_else(|| el.loc());
                return Err(loc.problem(format!(
                    "the crop window ({offset} + {extent} pixels) runs past the film's {axis} of \
                     {full}"
                )));
            }
        }
        let crop = (x, y, w, h) != (0, 0, width, height);
        // The image format is chosen by caustic's `-o`: what it cannot write is approximated.
        let mut one_of = |name: &'static str, values: &[&str], exact: &[&str], how: &str| {
            if let Some((v, loc)) = props.string(name)? {
                let lower = v.to_ascii_lowercase();
                if !values.contains(&lower.as_str()) {
                    return Err(loc.problem(format!(
                        "`{name}` must be one of {}, found {v:?}",
                        quoted(values.iter().copied())
                    )));
                }
                if !exact.contains(&lower.as_str()) {
                    self.warn(&loc, format!("`{name}` = {v:?} is approximated: {how}"));
                }
            }
            Ok(())
        };
        one_of(
            "file_format",
            &["openexr", "exr", "rgbe", "hdr", "pfm"],
            &["openexr", "exr", "pfm"],
            "caustic writes the format `-o` names (.exr, .pfm or .png)",
        )?;
        one_of(
            "pixel_format",
            &["luminance", "luminance_alpha", "rgb", "rgba", "xyz", "xyza"],
            &["rgb"],
            "caustic writes linear RGB without alpha",
        )?;
        one_of(
            "component_format",
            &["float16", "float32", "uint32"],
            &["float32"],
            "caustic writes 32-bit floats",
        )?;
        if let Some((true, loc)) = props.boolean("sample_border")? {
            self.warn(
                &loc,
                "`sample_border` is approximated: samples outside the image (or crop window) \
                 are not drawn",
            );
        }
        // Kahan summation changes nothing but rounding.
        props.boolean("compensate")?;
        // Mitsuba 0.6's text banner in the image: Mitsuba 3 takes the parameter and draws
        // nothing, and neither does caustic.
        props.boolean("banner")?;
        let filter = match at_most_one(&props, "rfilter", "a film has one reconstruction filter")? {
            Some(r) => self.rfilter(r)?,
            // Mitsuba's default: a Gaussian of standard deviation 0.5.
            None => Filter::Gaussian { stddev: 0.5 },
        };
        props.finish()?;
        Ok(Film {
            width,
            height,
            crop: crop.then_some((x, y, w, h)),
            filter,
        })
    }

    /// `<rfilter>`: one of Mitsuba's reconstruction filters with its parameters.
    fn rfilter(&mut self, nested: Nested) -> Read<Filter> {
        let el = nested.obj;
        self.render_parts_used.insert(el.id());
        let kind = plugin_type(&el, "reconstruction filter", &Filter::MITSUBA_NAMES, &[])?;
        let props = Props::read(el, &[])?;
        let mut filter = Filter::mitsuba_default(kind).expect("a filter Mitsuba has");
        match &mut filter {
            Filter::Tent { radius } => {
                if let Some((r, loc)) = props.float("radius")? {
                    *radius = check(r, &loc, |r| r > 0.0 && r <= 16.0, "in (0, 16] pixels")?;
                }
            }
            Filter::Gaussian { stddev } => {
                if let Some((s, loc)) = props.float("stddev")? {
                    *stddev = check(s, &loc, |s| s > 0.0 && s <= 4.0, "in (0, 4] pixels")?;
                }
            }
            Filter::Mitchell { b, c } if kind == "mitchell" => {
                if let Some((v, loc)) = props.float("B")? {
                    *b = check(v, &loc, f32::is_finite, "finite")?;
                }
                if let Some((v, loc)) = props.float("C")? {
                    *c = check(v, &loc, f32::is_finite, "finite")?;
                }
            }
            Filter::Lanczos { lobes } => {
                if let Some((n, loc)) = props.integer("lobes")? {
                    if !(1..=16).contains(&n) {
                        return Err(loc.problem(format!("must be between 1 and 16, found {n}")));
                    }
                    *lobes = n as u32;
                }
            }
            _ => {}
        }
        props.finish()?;
        Ok(filter)
    }

    /// `<sampler>`: the samples per pixel (as Mitsuba rounds them) and the seed.
    fn sampler(&mut self, nested: Nested) -> Read<(u32, Option<u64>)> {
        let el = nested.obj;
        self.render_parts_used.insert(el.id());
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
        // A Mitsuba 0.6 sampler (`sobol`) is read as the one it was upgraded to.
        let shown = el.written_type().unwrap_or(kind);
        self.warn(
            &el.loc(),
            format!(
                "the \"{shown}\" sampler is approximated by caustic's stratified pattern with \
                 Mitsuba's sample count ({count}): the same expected image, different noise{}",
                if seed.is_some() {
                    "; `seed` selects caustic's own random sequence"
                } else {
                    ""
                }
            ),
        );
        Ok((count, seed))
    }
}

/// The camera of a Mitsuba sensor placed by `m`: Mitsuba's camera looks along its local +z
/// with +y up and +x to the left of the image.
fn camera_from_matrix(
    m: &Affine3A,
    loc: &Loc,
    projection: Projection,
    width: u32,
    height: u32,
) -> Read<Camera> {
    let linear = m.matrix3;
    let orthographic = matches!(projection, Projection::Orthographic { .. });
    // An orthographic camera's scale sets its extent (see `orthographic`).
    let scale = if orthographic {
        Some(linear.z_axis.length())
    } else {
        uniform_scale(&linear)
    };
    let Some(scale) = scale.filter(|s| *s > 0.0) else {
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
    let up = Vec3::from(linear.y_axis).normalize();
    let mut camera = Camera::pinhole(position, position + forward, up, 1.0, width, height);
    camera.projection = projection;
    Ok(camera)
}

/// Mitsuba's orthographic projection through `m`: the camera sees the rectangle x ∈ [−1, 1],
/// y ∈ [−1/a, 1/a] of its local plane (a = the film's width over height), scaled by `m`, whose
/// x and y columns must be orthogonal to each other and to z and of equal length (an unequal
/// scale would stretch the image).
fn orthographic(m: &Affine3A, loc: &Loc, aspect: f32) -> Read<Projection> {
    let (x, y, z) = (m.matrix3.x_axis, m.matrix3.y_axis, m.matrix3.z_axis);
    let (lx, ly, lz) = (x.length(), y.length(), z.length());
    let tolerance = 1e-4 * lx.max(ly).max(lz);
    let orthogonal = x.dot(y).abs() <= tolerance * lx.max(ly)
        && x.dot(z).abs() <= tolerance * lz.max(lx)
        && y.dot(z).abs() <= tolerance * lz.max(ly);
    if !(orthogonal && lx > 0.0 && lz > 0.0 && (lx - ly).abs() <= tolerance) {
        return Err(loc.problem(
            "an orthographic sensor's `to_world` must scale x and y alike, without shearing: \
             an unequal scale would stretch the image",
        ));
    }
    Ok(Projection::Orthographic {
        half_height: ly / aspect,
    })
}

/// The clipping planes, checked as Mitsuba checks them: rays start on the near plane; the far
/// one is compared with the scene's extent once all shapes are read. The near distance, and
/// the far one with where it was set (the sensor for the default).
fn clip_planes(el: &El, props: &Props) -> Read<(f32, (f32, Loc))> {
    let near = props.float("near_clip")?;
    let far = props.float("far_clip")?;
    let near_value = match &near {
        Some((v, loc)) => check(*v, loc, |v| v > 0.0, "greater than 0")?,
        None => 1e-2,
    };
    let far_clip = match &far {
        Some((v, loc)) => (
            check(
                *v,
                loc,
                |v| v > near_value,
                &format!("greater than `near_clip` ({near_value})"),
            )?,
            loc.clone(),
        ),
        None => {
            if let Some((_, loc)) = &near {
                if near_value >= 1e4 {
                    return Err(loc.problem("must be smaller than `far_clip` (10000 by default)"));
                }
            }
            (1e4, el.loc())
        }
    };

    Ok((near_value, far_clip))
}
