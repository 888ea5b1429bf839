//! Mitsuba 3 scene files (`.xml`), for the subset documented in `docs/mitsuba.md`.
//!
//! The reader turns a Mitsuba scene into a physically based [`Scene`] (the `PhotonMapping`
//! integrator) whose materials, lights, shapes and camera mean what they mean in Mitsuba, so
//! that both renderers draw the same picture. Anything outside the subset (an unknown element,
//! plugin type or parameter) is an error at its line and column, never silently dropped; each
//! error names the element by its XML path (`scene/shape[2]/bsdf/float[@name='int_ior']`).
//!
//! It reads in two passes, as Mitsuba does: the first substitutes `<default>` parameters into
//! the attributes that follow them and indexes every `id`; the second reads the objects, so a
//! `<ref>` may name an object defined later in the file.

mod transform;
mod xml;

use super::SceneError;
use super::scene_toml::{MAX_DEPTH, MAX_IMAGE_SIZE, MAX_PHOTON_BOUNCES, MAX_SAMPLES_PER_PIXEL};
use crate::camera::Camera;
use crate::color::Rgb;
use crate::geometry::shape::{Cuboid, Cylinder, Disk, Mesh, MeshError, Rectangle, Shape, Sphere};
use crate::geometry::{Aabb, Frame, Transform, Vec3};
use crate::light::{AreaLight, Light, PointLight, SpotLight};
use crate::material::{Conductor, Dielectric, Diffuse, Material};
use crate::scene::{Integrator, Object, RenderSettings, Scene};
use glam::{Affine3A, Quat};
use roxmltree::NodeId;
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use transform::uniform_scale;
use xml::{Doc, El, Loc, Nested, Problem, Props, Read, Val, did_you_mean, quoted};

/// Mitsuba's named indices of refraction (`include/mitsuba/render/ior.h`), matched without
/// regard to case.
pub const NAMED_IORS: &[(&str, f32)] = &[
    ("vacuum", 1.0),
    ("helium", 1.000036),
    ("hydrogen", 1.000132),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

/// The depth that stands for Mitsuba's `max_depth = -1` (unbounded): camera rays and photons
/// are followed through this many surface interactions at most.
pub const UNBOUNDED_DEPTH: u32 = MAX_DEPTH;

/// Mitsuba's default film size.
const DEFAULT_WIDTH: u32 = 768;
const DEFAULT_HEIGHT: u32 = 576;

/// Parses a Mitsuba 3 scene; `file` names the file in errors, and mesh file names are relative
/// to its directory.
pub fn parse(text: &str, file: &Path) -> Result<Scene, SceneError> {
    let to_error = |p: Problem| SceneError::at_offset(file, text, p.offset, p.field, p.message);
    let doc = Doc::parse(text).map_err(to_error)?;
    let dir = file.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut reader = Reader {
        dir,
        materials: Vec::new(),
        material_of: HashMap::new(),
        reading: HashSet::new(),
        default_material: None,
        objects: Vec::new(),
        lights: Vec::new(),
    };
    reader.scene(doc.root()).map_err(to_error)
}

/// The scene being built.
struct Reader {
    /// Directory of the scene file, for mesh file names.
    dir: PathBuf,
    materials: Vec<Material>,
    /// The material read from each `<bsdf>` element, so that references share it.
    material_of: HashMap<NodeId, usize>,
    /// The `<bsdf>` elements being read, to catch references that loop.
    reading: HashSet<NodeId>,
    /// Mitsuba's default for shapes without a BSDF (diffuse, reflectance 0.5), once needed.
    default_material: Option<usize>,
    objects: Vec<Object>,
    lights: Vec<Light>,
}

/// What the sensor element gives.
struct SensorSettings {
    camera: Camera,
    samples_per_pixel: u32,
    seed: Option<u64>,
}

/// A number with where it came from, checked against a rule.
fn check(value: f32, loc: &Loc, ok: impl FnOnce(f32) -> bool, rule: &str) -> Read<f32> {
    if ok(value) {
        Ok(value)
    } else {
        Err(loc.problem(format!("must be {rule}, found {value}")))
    }
}

/// The plugin `type` of an object element, which must be one of `supported`; `unsupported`
/// lists Mitsuba's other types with the reason each is left out.
fn plugin_type<'a>(
    el: &El<'a, '_>,
    family: &str,
    supported: &[&str],
    unsupported: &[(&str, &str)],
) -> Read<&'a str> {
    el.check_attrs(&["type", "id", "name"], &["type"])?;
    let attr = el.required("type")?;
    let name = attr.value.as_str();
    if supported.contains(&name) {
        return Ok(name);
    }
    let list = quoted(supported.iter().copied());
    let message = match unsupported.iter().find(|(n, _)| *n == name) {
        Some((_, why)) => {
            format!("the {family} type \"{name}\" is not supported: {why} (supported: {list})")
        }
        None => format!(
            "unknown {family} type \"{name}\"{}; caustic supports {list}",
            did_you_mean(name, supported.iter().copied())
        ),
    };
    Err(el.attr_problem(attr, message))
}

/// The single nested object of a kind, if any; an error at the second.
fn at_most_one<'a, 'i>(
    props: &Props<'a, 'i>,
    tag: &str,
    what: &str,
) -> Read<Option<Nested<'a, 'i>>> {
    let mut found = props.nested.iter().filter(|n| n.obj.tag() == tag);
    let first = found.next().copied();
    if let Some(second) = found.next() {
        return Err(second.site.problem(format!(
            "{} has more than one <{tag}>: {what}",
            props.owner.describe()
        )));
    }
    Ok(first)
}

/// A colour whose channels must lie in [0, 1] (a reflectance), as Mitsuba requires of
/// non-emitter RGB values.
fn reflectance(props: &Props, name: &'static str, default: f32) -> Read<Rgb> {
    match props.color(name)? {
        None => Ok(Rgb::splat(default)),
        Some((c, loc)) => {
            if c.min_element() < 0.0 || c.max_element() > 1.0 {
                return Err(loc.problem(format!(
                    "`{name}` must lie in [0, 1] in every channel, found ({}, {}, {})",
                    c.x, c.y, c.z
                )));
            }
            Ok(c)
        }
    }
}

/// An emitted colour (radiance or intensity), which must be non-negative.
fn emission(props: &Props, name: &'static str) -> Read<Rgb> {
    match props.color(name)? {
        // Mitsuba's default for `radiance` and `intensity`.
        None => Ok(Rgb::ONE),
        Some((c, loc)) => {
            if c.min_element() < 0.0 {
                return Err(loc.problem(format!(
                    "`{name}` must be at least 0 in every channel, found ({}, {}, {})",
                    c.x, c.y, c.z
                )));
            }
            Ok(c)
        }
    }
}

/// An index of refraction: a `<float>`, or a `<string>` naming one of Mitsuba's materials.
fn ior(props: &Props, name: &'static str, default: &str) -> Read<f32> {
    let Some(p) = props.value(name) else {
        return Ok(NAMED_IORS.iter().find(|(n, _)| *n == default).unwrap().1);
    };
    match &p.val {
        Val::Float(v) => check(*v, &p.loc(), |v| v > 0.0, "greater than 0"),
        Val::Str(value) => {
            let lower = value.to_ascii_lowercase();
            NAMED_IORS
                .iter()
                .find(|(n, _)| *n == lower)
                .map(|&(_, v)| v)
                .ok_or_else(|| {
                    let names = NAMED_IORS.iter().map(|(n, _)| *n);
                    p.loc().problem(format!(
                        "unknown material {value:?} for `{name}`{}; Mitsuba names {}, or give a <float>",
                        did_you_mean(&lower, names.clone()),
                        quoted(names)
                    ))
                })
        }
        _ => Err(p.el.problem(format!(
            "`{name}` must be a <float> or a <string> naming a material, found {}",
            p.val.kind()
        ))),
    }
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
    /// The root `<scene>` and everything in it.
    fn scene(&mut self, root: El) -> Read<Scene> {
        if root.tag() != "scene" {
            return Err(root.problem(format!(
                "the root element must be <scene version=\"3.0.0\">, found <{}>",
                root.tag()
            )));
        }
        root.check_attrs(&["version"], &["version"])?;
        let version = root.required("version")?;
        let parts: Vec<Option<u32>> = version
            .value
            .split('.')
            .map(|p| p.trim().parse().ok())
            .collect();
        match parts.as_slice() {
            [Some(major), Some(_), Some(_)] if *major >= 2 => {}
            [Some(_), Some(_), Some(_)] => {
                return Err(root.attr_problem(
                    version,
                    format!(
                        "scenes of Mitsuba {} use the old parameter names; caustic reads Mitsuba 3 \
                         scenes (version 2.0.0 or later, such as \"3.0.0\")",
                        version.value
                    ),
                ));
            }
            _ => {
                return Err(root.attr_problem(
                    version,
                    format!(
                        "`version` must be three numbers such as \"3.0.0\", found {}",
                        version.shown()
                    ),
                ));
            }
        }

        let mut sensor: Option<(SensorSettings, El)> = None;
        let mut integrator: Option<(Option<i64>, El)> = None;
        for child in root.children()? {
            match child.tag() {
                "default" => {
                    child.check_attrs(&["name", "value"], &["name", "value"])?;
                    xml::no_children(&child)?;
                }
                "bsdf" => {
                    self.bsdf(child)?;
                }
                "shape" => self.shape(child)?,
                "emitter" => {
                    let light = self.emitter(child)?;
                    self.lights.push(light);
                }
                "sensor" => {
                    if let Some((_, first)) = &sensor {
                        return Err(child.problem(format!(
                            "the scene has a second <sensor> (the first is at {}): caustic renders one view",
                            child.doc.line_col(first.at())
                        )));
                    }
                    sensor = Some((self.sensor(child)?, child));
                }
                "integrator" => {
                    if let Some((_, first)) = &integrator {
                        return Err(child.problem(format!(
                            "the scene has a second <integrator> (the first is at {})",
                            child.doc.line_col(first.at())
                        )));
                    }
                    integrator = Some((self.integrator(child)?, child));
                }
                "texture" => {
                    return Err(child.problem(
                        "textures are not supported: give constant <rgb> or <float> values",
                    ));
                }
                "medium" | "phase" | "volume" => {
                    return Err(child.problem(format!(
                        "a <{}> is not supported: caustic has no participating media",
                        child.tag()
                    )));
                }
                "ref" => {
                    return Err(child.problem(
                        "a <ref> directly in <scene> is not supported: refer to objects from inside \
                         the shapes that use them",
                    ));
                }
                "include" | "alias" | "path" => {
                    return Err(child.problem(format!(
                        "<{}> is not supported: put the whole scene in one file",
                        child.tag()
                    )));
                }
                other => {
                    let known = [
                        "default",
                        "bsdf",
                        "shape",
                        "emitter",
                        "sensor",
                        "integrator",
                    ];
                    return Err(child.problem(format!(
                        "unknown element <{other}>{} in <scene>, which takes {}",
                        did_you_mean(other, known),
                        known.map(|k| format!("<{k}>")).join(", ")
                    )));
                }
            }
        }
        let Some((sensor, _)) = sensor else {
            return Err(root.problem(
                "the scene has no <sensor type=\"perspective\">: caustic needs a camera",
            ));
        };

        let mut settings = RenderSettings {
            integrator: Integrator::PhotonMapping,
            samples_per_pixel: sensor.samples_per_pixel,
            ..RenderSettings::default()
        };
        if let Some(seed) = sensor.seed {
            settings.seed = seed;
        }
        // Mitsuba's path tracers default to max_depth = -1 (unbounded).
        let max_depth = integrator.as_ref().and_then(|(d, _)| *d).unwrap_or(-1);
        let (camera_depth, photon_bounces) = depths(max_depth);
        settings.max_depth = camera_depth;
        settings.max_photon_bounces = photon_bounces;
        settings.gather_radius = default_gather_radius(&self.objects);

        Ok(Scene {
            camera: sensor.camera,
            background: Rgb::ZERO,
            lights: std::mem::take(&mut self.lights),
            materials: std::mem::take(&mut self.materials),
            objects: std::mem::take(&mut self.objects),
            settings,
            accel: Default::default(),
        })
    }

    /// `<integrator>`: its `max_depth` (the rest of Mitsuba's integrator is replaced by ours).
    fn integrator(&mut self, el: El) -> Read<Option<i64>> {
        plugin_type(
            &el,
            "integrator",
            &[
                "path",
                "volpath",
                "volpathmis",
                "ptracer",
                "bdpt",
                "photonmapper",
                "sppm",
            ],
            &[
                (
                    "direct",
                    "it leaves out indirect light and caustics, which caustic always renders",
                ),
                ("aov", "caustic renders radiance only"),
                ("depth", "caustic renders radiance only"),
                ("moment", "caustic renders radiance only"),
                ("stokes", "caustic does not trace polarisation"),
            ],
        )?;
        let props = Props::read(el, &[])?;
        let max_depth =
            match props.integer("max_depth")? {
                None => None,
                Some((d, loc)) => {
                    if d < -1 {
                        return Err(loc.problem(format!(
                            "`max_depth` must be -1 (unbounded) or at least 0, found {d}"
                        )));
                    }
                    if d == 0 || d == 1 {
                        return Err(loc.problem(format!(
                        "`max_depth` = {d} renders {}; caustic always computes direct light, so it \
                         needs -1 or at least 2",
                        if d == 0 { "nothing" } else { "only the emitters seen directly" }
                    )));
                    }
                    Some(d)
                }
            };
        // Russian roulette and the pass structure are caustic's own.
        if let Some((d, loc)) = props.integer("rr_depth")? {
            check(d as f32, &loc, |d| d >= 1.0, "at least 1")?;
        }
        props.integer("samples_per_pass")?;
        if let Some((true, loc)) = props.boolean("hide_emitters")? {
            return Err(loc.problem(
                "`hide_emitters` = true is not supported: caustic shows emitters the camera sees",
            ));
        }
        props.finish()?;
        Ok(max_depth)
    }

    /// `<sensor type="perspective">` with its film and sampler.
    fn sensor(&mut self, el: El) -> Read<SensorSettings> {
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

    /// `<emitter>` outside shapes: a point or spot light.
    fn emitter(&mut self, el: El) -> Read<Light> {
        let kind = plugin_type(
            &el,
            "emitter",
            &["point", "spot"],
            &[
                (
                    "area",
                    "an area emitter must be nested inside the <shape> that emits",
                ),
                (
                    "constant",
                    "caustic has no environment light (the background is black)",
                ),
                (
                    "envmap",
                    "caustic has no environment light (the background is black)",
                ),
                (
                    "directional",
                    "caustic has no light at infinity; use a distant point or spot light",
                ),
                ("sunsky", "caustic has no environment light"),
                ("projector", "caustic's spot light has no texture"),
            ],
        )?;
        let props = Props::read(el, &[])?;
        let intensity = emission(&props, "intensity")?;
        let light = match kind {
            "point" => {
                let position = match (props.point("position")?, props.transform("to_world")?) {
                    (Some(_), Some((_, loc))) => {
                        return Err(loc.problem(
                            "give the point light's `position` or its `to_world`, not both",
                        ));
                    }
                    (Some((p, _)), None) => p,
                    (None, Some((m, _))) => Vec3::from(m.translation),
                    (None, None) => Vec3::ZERO,
                };
                Light::Point(PointLight {
                    position,
                    intensity,
                    ambient: Rgb::ZERO,
                    diffuse: Rgb::ONE,
                    specular: Rgb::ONE,
                })
            }
            _ => {
                let cutoff = match props.float("cutoff_angle")? {
                    None => 20.0,
                    Some((c, loc)) => check(
                        c,
                        &loc,
                        |c| c > 0.0 && c < 180.0,
                        "strictly between 0 and 180 degrees",
                    )?,
                };
                let beam = match props.float("beam_width")? {
                    None => cutoff * 0.75,
                    Some((b, loc)) => check(
                        b,
                        &loc,
                        |b| (0.0..=cutoff).contains(&b),
                        &format!("between 0 and `cutoff_angle` ({cutoff} degrees)"),
                    )?,
                };
                let (m, loc) = match props.transform("to_world")? {
                    Some((m, loc)) => (m, loc),
                    None => (Affine3A::IDENTITY, props.missing("transform", "to_world")),
                };
                if uniform_scale(&m.matrix3).is_none() {
                    return Err(loc.problem(
                        "the spot light's `to_world` must be a rotation, translation and uniform \
                         scale (a shear or unequal scale would distort its cone)",
                    ));
                }
                let dir = Vec3::from(m.matrix3.z_axis).normalize();
                Light::Spot(SpotLight {
                    position: Vec3::from(m.translation),
                    frame: Frame::from_normal(dir),
                    intensity,
                    cutoff: cutoff.to_radians(),
                    beam_width: beam.to_radians(),
                })
            }
        };
        props.finish()?;
        Ok(light)
    }

    /// The material index of a `<bsdf>` element, read once however often it is referenced.
    fn bsdf(&mut self, el: El) -> Read<usize> {
        if let Some(&index) = self.material_of.get(&el.id()) {
            return Ok(index);
        }
        let material = self.bsdf_material(el)?;
        let index = self.materials.len();
        self.materials.push(material);
        self.material_of.insert(el.id(), index);
        Ok(index)
    }

    /// The material a `<bsdf>` element describes.
    fn bsdf_material(&mut self, el: El) -> Read<Material> {
        if !self.reading.insert(el.id()) {
            return Err(el.problem("this <bsdf> refers to itself through <ref>s"));
        }
        let result = self.bsdf_material_inner(el);
        self.reading.remove(&el.id());
        result
    }

    fn bsdf_material_inner(&mut self, el: El) -> Read<Material> {
        let rough = "caustic's surfaces are smooth";
        let kind = plugin_type(
            &el,
            "bsdf",
            &["diffuse", "dielectric", "conductor", "twosided"],
            &[
                (
                    "thindielectric",
                    "a thin sheet has no inside, and caustic's dielectrics refract into a volume; \
                     model the sheet as a thin closed shape with a \"dielectric\"",
                ),
                ("roughdielectric", rough),
                ("roughconductor", rough),
                ("plastic", "caustic has no layered materials"),
                ("roughplastic", "caustic has no layered materials"),
                ("principled", "caustic has no layered materials"),
                ("principledthin", "caustic has no layered materials"),
                ("blendbsdf", "caustic does not mix materials"),
                ("mask", "caustic has no opacity masks"),
                ("bumpmap", "caustic has no textures"),
                ("normalmap", "caustic has no textures"),
                ("null", "caustic has no invisible surfaces"),
                ("measured", "caustic has no measured materials"),
                ("hair", "caustic has no hair"),
                ("polarizer", "caustic does not trace polarisation"),
                ("retarder", "caustic does not trace polarisation"),
                ("pplastic", "caustic does not trace polarisation"),
                ("circular", "caustic does not trace polarisation"),
            ],
        )?;
        let nested: &[&str] = if kind == "twosided" { &["bsdf"] } else { &[] };
        let props = Props::read(el, nested)?;
        let material = match kind {
            "diffuse" => Material::Diffuse(Diffuse {
                reflectance: reflectance(&props, "reflectance", 0.5)?,
                two_sided: false,
            }),
            "dielectric" => {
                let int_ior = ior(&props, "int_ior", "bk7")?;
                let ext_ior = ior(&props, "ext_ior", "air")?;
                Material::Dielectric(Dielectric {
                    int_ior,
                    ext_ior,
                    absorption: Rgb::ZERO,
                    specular_reflectance: reflectance(&props, "specular_reflectance", 1.0)?,
                    specular_transmittance: reflectance(&props, "specular_transmittance", 1.0)?,
                })
            }
            "conductor" => {
                if let Some((m, loc)) = props.string("material")? {
                    if m != "none" {
                        return Err(loc.problem(format!(
                            "only `material` = \"none\" (a perfect mirror, tinted by \
                             `specular_reflectance`) is supported, found {m:?}: caustic has no \
                             tables of complex indices of refraction"
                        )));
                    }
                }
                if let Some(p) = props.value("eta").or(props.value("k")) {
                    return Err(p.el.problem(format!(
                        "conductor `{}` is not supported: caustic's conductor is a perfect \
                         mirror (material \"none\") tinted by `specular_reflectance`",
                        p.name
                    )));
                }
                Material::Conductor(Conductor {
                    reflectance: reflectance(&props, "specular_reflectance", 1.0)?,
                    complex_ior: None,
                    two_sided: false,
                })
            }
            _ => {
                let inner = match props.nested.as_slice() {
                    [] => {
                        return Err(
                            el.problem("a \"twosided\" <bsdf> needs the <bsdf> it makes two-sided")
                        );
                    }
                    [one] => *one,
                    [_, second, ..] => {
                        return Err(second.site.problem(
                            "a \"twosided\" <bsdf> with different front and back materials is not \
                             supported: give one nested <bsdf>",
                        ));
                    }
                };
                let material = if inner.site.tag() == "ref" {
                    let index = self.bsdf(inner.obj)?;
                    self.materials[index].clone()
                } else {
                    self.bsdf_material(inner.obj)?
                };
                match material {
                    Material::Diffuse(d) => Material::Diffuse(Diffuse {
                        two_sided: true,
                        ..d
                    }),
                    Material::Conductor(c) => Material::Conductor(Conductor {
                        two_sided: true,
                        ..c
                    }),
                    Material::Dielectric(_) => {
                        return Err(inner.site.problem(
                            "a \"twosided\" <bsdf> cannot hold a \"dielectric\", which already \
                             acts on both sides",
                        ));
                    }
                    Material::Classic(_) => {
                        unreachable!("Mitsuba scenes have no classic materials")
                    }
                    other => Material::TwoSided(Box::new(crate::material::TwoSided::both(other))),
                }
            }
        };
        props.finish()?;
        Ok(material)
    }

    /// Mitsuba's default material, diffuse with reflectance 0.5, shared by every shape that
    /// names none.
    fn default_material(&mut self) -> usize {
        *self.default_material.get_or_insert_with(|| {
            self.materials.push(Material::Diffuse(Diffuse {
                reflectance: Rgb::splat(0.5),
                two_sided: false,
            }));
            self.materials.len() - 1
        })
    }

    /// A `<shape>`, with its BSDF and, when it has one, its area emitter.
    fn shape(&mut self, el: El) -> Read<()> {
        let kind = plugin_type(
            &el,
            "shape",
            &[
                "sphere",
                "rectangle",
                "disk",
                "cube",
                "cylinder",
                "obj",
                "ply",
            ],
            &[
                ("serialized", "convert the mesh to .obj or .ply"),
                ("shapegroup", "caustic has no instancing"),
                ("instance", "caustic has no instancing"),
                ("bsplinecurve", "caustic has no curves"),
                ("linearcurve", "caustic has no curves"),
                ("sdfgrid", "caustic has no implicit surfaces"),
                ("ellipsoids", "caustic has no ellipsoids"),
                ("ellipsoidsmesh", "caustic has no ellipsoids"),
            ],
        )?;
        let props = Props::read(el, &["bsdf", "emitter"])?;
        let bsdf = at_most_one(&props, "bsdf", "a shape has one BSDF")?;
        let emitter = at_most_one(&props, "emitter", "a shape has one area emitter")?;

        let (to_world, to_world_loc) = match props.transform("to_world")? {
            Some((m, loc)) => (m, loc),
            None => (Affine3A::IDENTITY, props.missing("transform", "to_world")),
        };
        let flip = match props.boolean("flip_normals")? {
            Some((true, loc)) => Some(loc),
            _ => None,
        };
        let closed_flip = |flip: &Option<Loc>, what: &str| -> Read<()> {
            match flip {
                Some(loc) => Err(loc.problem(format!(
                    "`flip_normals` is not supported on a {what}: caustic's closed shapes have \
                     outward normals (it is supported on rectangles, disks and meshes)"
                ))),
                None => Ok(()),
            }
        };
        let placed = |m: Affine3A| -> Read<Transform> {
            Transform::from_affine(m).ok_or_else(|| {
                to_world_loc.problem("makes the shape degenerate: the transform is not invertible")
            })
        };

        let shape = match kind {
            "sphere" => {
                closed_flip(&flip, "sphere")?;
                let center = props.point("center")?.map_or(Vec3::ZERO, |(c, _)| c);
                let radius = match props.float("radius")? {
                    None => 1.0,
                    Some((r, loc)) => check(r, &loc, |r| r > 0.0, "greater than 0")?,
                };
                // Mitsuba's sphere: to_world · translate(center) · scale(radius).
                let m = to_world
                    * Affine3A::from_translation(center.into())
                    * Affine3A::from_scale(glam::Vec3::splat(radius));
                let Some(scale) = uniform_scale(&m.matrix3) else {
                    return Err(to_world_loc.problem(
                        "a sphere's `to_world` must be a rotation, translation and uniform scale: \
                         caustic's spheres cannot be stretched into ellipsoids",
                    ));
                };
                Shape::Sphere(Sphere::new(Vec3::from(m.translation), scale))
            }
            "rectangle" | "disk" => {
                // Flipping the normal of a flat shape is a mirror through its plane.
                let m = if flip.is_some() {
                    to_world * Affine3A::from_scale(glam::Vec3::new(1.0, 1.0, -1.0))
                } else {
                    to_world
                };
                let t = placed(m)?;
                if kind == "rectangle" {
                    Shape::Rectangle(Rectangle::new(t))
                } else {
                    Shape::Disk(Disk::new(t))
                }
            }
            "cube" => {
                closed_flip(&flip, "cube")?;
                // Mitsuba's cube is [-1, 1]³, ours [-0.5, 0.5]³.
                Shape::Cuboid(Cuboid::new(placed(
                    to_world * Affine3A::from_scale(glam::Vec3::splat(2.0)),
                )?))
            }
            "cylinder" => {
                closed_flip(&flip, "cylinder")?;
                let p0 = props.point("p0")?.map_or(Vec3::ZERO, |(p, _)| p);
                let (p1, p1_loc) = match props.point("p1")? {
                    Some((p, loc)) => (p, loc),
                    None => (Vec3::Z, props.missing("point", "p1")),
                };
                let radius = match props.float("radius")? {
                    None => 1.0,
                    Some((r, loc)) => check(r, &loc, |r| r > 0.0, "greater than 0")?,
                };
                let axis = p1 - p0;
                let length = axis.length();
                if length <= 0.0 || !length.is_finite() {
                    return Err(p1_loc.problem("the cylinder's `p1` must differ from its `p0`"));
                }
                Shape::Cylinder(Cylinder::open(placed(
                    to_world * cylinder_frame(p0, axis / length, radius, length),
                )?))
            }
            _ => {
                let (name, loc) = props.string("filename")?.ok_or_else(|| {
                    props
                        .missing("string", "filename")
                        .problem(format!("a \"{kind}\" shape needs a `filename`"))
                })?;
                let face_normals = props.boolean("face_normals")?.is_some_and(|(b, _)| b);
                if kind == "obj" {
                    // Texture coordinates are not used.
                    props.boolean("flip_tex_coords")?;
                }
                let path = self.dir.join(name);
                let t = placed(to_world)?;
                let loaded = if kind == "obj" {
                    crate::io::mesh::load_obj(&path, &t)
                } else {
                    crate::io::mesh::load_ply(&path, &t)
                };
                let mut mesh =
                    loaded.map_err(|e| loc.problem(format!("cannot load the mesh: {e}")))?;
                if face_normals || flip.is_some() {
                    mesh = remade(&mesh, face_normals, flip.is_some())
                        .map_err(|e| loc.problem(format!("{}: {e}", path.display())))?;
                }
                Shape::Mesh(mesh)
            }
        };

        let material = match bsdf {
            Some(n) => self.bsdf(n.obj)?,
            None => self.default_material(),
        };
        let mut object = Object::new(shape, material);
        if let Some(e) = emitter {
            if e.site.tag() == "ref" {
                return Err(e.site.problem(
                    "an area emitter cannot be shared through a <ref>: nest one <emitter \
                     type=\"area\"> in each shape that emits",
                ));
            }
            let radiance = self.area_emitter(e.obj)?;
            if object.shape.area().is_none() {
                return Err(e
                    .obj
                    .problem(format!("caustic cannot sample a {kind} as an area light")));
            }
            object.emission = Some(radiance);
            self.lights.push(Light::Area(AreaLight {
                object: self.objects.len(),
                radiance,
            }));
        }
        props.finish()?;
        self.objects.push(object);
        Ok(())
    }

    /// `<emitter type="area">` inside a shape: its radiance.
    fn area_emitter(&mut self, el: El) -> Read<Rgb> {
        let inside = "inside a <shape> only an \"area\" emitter is allowed";
        plugin_type(
            &el,
            "emitter",
            &["area"],
            &[
                ("point", inside),
                ("spot", inside),
                ("constant", inside),
                ("envmap", inside),
                ("directional", inside),
            ],
        )?;
        let props = Props::read(el, &[])?;
        let radiance = emission(&props, "radiance")?;
        props.finish()?;
        Ok(radiance)
    }
}

/// `mesh` again, without its vertex normals (`face_normals`: flat shading by the triangles'
/// own normals) and/or turned inside out (`flip`: the winding reversed and the normals negated,
/// Mitsuba's `flip_normals`). Its points are already in world space.
fn remade(mesh: &Mesh, face_normals: bool, flip: bool) -> Result<Mesh, MeshError> {
    let normals = if face_normals {
        None
    } else {
        mesh.normals()
            .map(|n| n.iter().map(|&v| if flip { -v } else { v }).collect())
    };
    let indices = mesh
        .indices()
        .iter()
        .map(|&[a, b, c]| if flip { [a, c, b] } else { [a, b, c] })
        .collect();
    Mesh::new(
        mesh.positions().to_vec(),
        normals,
        indices,
        &Transform::IDENTITY,
    )
}

/// The map from caustic's canonical open cylinder (radius 1 about +y, y in [0, 1]) onto
/// Mitsuba's cylinder from `p0` along the unit `axis` for `length`, of `radius`:
/// Mitsuba's `translate(p0) · to_frame(axis) · scale(radius, radius, length)` applied after a
/// quarter turn about x that takes our +y axis onto Mitsuba's +z one.
fn cylinder_frame(p0: Vec3, axis: Vec3, radius: f32, length: f32) -> Affine3A {
    let onto_z = Affine3A::from_rotation_x(std::f32::consts::FRAC_PI_2);
    let to_axis = Affine3A::from_quat(Quat::from_rotation_arc(glam::Vec3::Z, axis.into()));
    Affine3A::from_translation(p0.into())
        * to_axis
        * Affine3A::from_scale(glam::Vec3::new(radius, radius, length))
        * onto_z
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

/// Caustic's camera depth and photon bounces for Mitsuba's `max_depth` (the longest path, in
/// segments from the camera to the light; -1 for unbounded). A path that ends on a diffuse
/// surface seen by the camera and lit by a light has two segments, so both limits are one less
/// than Mitsuba's.
pub fn depths(max_depth: i64) -> (u32, u32) {
    if max_depth < 0 {
        return (UNBOUNDED_DEPTH, UNBOUNDED_DEPTH);
    }
    let d = (max_depth - 1).max(1) as u64;
    (
        d.min(MAX_DEPTH as u64) as u32,
        d.min(MAX_PHOTON_BOUNCES as u64) as u32,
    )
}

/// The gather radius: 5% of the diagonal of the scene's solid objects (flat rectangles and
/// disks are left out when there are others, as unbounded planes are in TOML scenes: a Mitsuba
/// floor is a large rectangle that would otherwise set the radius).
fn default_gather_radius(objects: &[Object]) -> f32 {
    let flat = |o: &&Object| matches!(o.shape, Shape::Rectangle(_) | Shape::Disk(_));
    let solid = objects
        .iter()
        .filter(|o| !flat(o))
        .filter_map(|o| o.shape.bounds())
        .fold(Aabb::EMPTY, Aabb::union);
    let bounds = if solid.is_empty() {
        objects
            .iter()
            .filter_map(|o| o.shape.bounds())
            .fold(Aabb::EMPTY, Aabb::union)
    } else {
        solid
    };
    let r = if bounds.is_empty() {
        0.05
    } else {
        0.05 * (bounds.max - bounds.min).length()
    };
    if r > 0.0 && r.is_finite() { r } else { 0.05 }
}
