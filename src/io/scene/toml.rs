//! The TOML scene format, documented field by field in `docs/scene-format.md`.
//!
//! The file is parsed into toml's span-carrying tree ([`DeTable`]) and read by hand rather than
//! through a serde derive. That is deliberate: serde buffers internally tagged enums (the `type`
//! of shapes and lights), so its errors lose the position of the offending key, and it cannot
//! name the field a problem is in. Reading the tree directly keeps the span of every key and
//! value, so each [`SceneError`] names the dotted field path (`shapes[2].radius`) and points at
//! the exact line and column:
//!
//! - an unknown field at its key;
//! - a missing field at the table that lacks it (its `[header]`, or the `{` of an inline table);
//! - a wrong type or a value out of range at the value (at the component, for vectors).
//!
//! Every value is validated here, once: the render phases trust the [`Scene`] they get and never
//! check again.

mod description;
mod fields;
mod materials;
mod media;

use super::SceneError;
use super::suggest::did_you_mean;
use crate::camera::{Camera, Projection};
use crate::color::Rgb;
use crate::film::LayerKind;
use crate::geometry::Srt;
use crate::geometry::shape::Shape;
use crate::geometry::{Aabb, Vec3};
use crate::io::grouped;
use crate::light::{AreaLight, Light};
use crate::plugin::{self, Format, Kind};
use crate::scene::{CausticLookup, Integrator, Object, RenderSettings, Scene};
use description::description;
use fields::{
    At, Problem, Read, Schema, Table, Value, choice, describe, element, list, show_vector, tag,
};
use materials::read_materials;
use media::{named_medium, read_media};
use std::collections::HashMap;
use std::path::Path;
use toml::de::{DeTable, DeValue};

/// Largest image width or height, in pixels. A typo such as `width = 6400000` would otherwise
/// ask for an allocation of terabytes before the first pixel is traced.
pub const MAX_IMAGE_SIZE: u32 = 16_384;
/// Most samples per pixel; far beyond what a Whitted render needs, low enough that a typo does
/// not start a render that never ends.
pub const MAX_SAMPLES_PER_PIXEL: u32 = 65_536;
/// Most photons a scene may emit: each light's photons are indexed by 32 bits (their stratified
/// pattern), and only a fraction of emitted photons is stored.
pub const MAX_PHOTONS: u64 = u32::MAX as u64;
pub use crate::integrator::MAX_DEPTH;
/// Most surface interactions of one photon.
pub const MAX_PHOTON_BOUNCES: u32 = 1024;
/// Most photons gathered for one estimate; every estimate collects and weighs that many.
pub const MAX_GATHER_COUNT: u32 = 10_000;
/// Most final-gather rays per diffuse hit.
pub const MAX_FINAL_GATHER_RAYS: u32 = 4096;
/// Most `[[shapes]]` in a scene: more than a 64 MiB file of the shortest shapes could hold.
pub const MAX_SHAPES: usize = 1_000_000;
/// Most lights in a scene, `[[lights]]` and emitting shapes together: every camera hit sends a
/// shadow ray to each, so ten thousand already make a render of hours.
pub const MAX_LIGHTS: usize = 10_000;
pub use materials::MAX_MATERIALS;
/// Most triangles in all of a scene's meshes together (each mesh file also has its own limit,
/// [`crate::io::mesh::MAX_MESH_TRIANGLES`]): about 16 GiB with their trees.
pub const MAX_SCENE_TRIANGLES: usize = 200_000_000;
pub use crate::integrator::passes::MAX_PASSES;

/// Parses and validates a TOML scene; `file` names the file in errors.
pub fn parse(text: &str, file: &Path) -> Result<Scene, SceneError> {
    let doc = DeTable::parse(text).map_err(|e| {
        let offset = e.span().map_or(0, |s| s.start);
        SceneError::at_offset(
            file,
            text,
            offset,
            "-",
            format!("not valid TOML: {}", e.message()),
        )
    })?;
    let base = file.parent().unwrap_or(Path::new(""));
    read_scene(doc.get_ref(), base)
        .map_err(|p| SceneError::at_offset(file, text, p.span.start, p.field, p.message))
}

const SCENE: Schema = Schema {
    name: "the scene",
    fields: &["camera", "render", "lights", "materials", "media", "shapes"],
};
const CAMERA: Schema = Schema {
    name: "[camera]",
    fields: &[
        "position",
        "look_at",
        "up",
        "fov",
        "width",
        "height",
        "samples_per_pixel",
        "background",
        "model",
        "aperture_radius",
        "focus_distance",
        "view_height",
        "medium",
    ],
};
const RENDER: Schema = Schema {
    name: "[render]",
    fields: &[
        "photons",
        "max_depth",
        "max_photon_bounces",
        "gather_count",
        "gather_radius",
        "caustic_scale",
        "caustic_lookup",
        "seed",
        "integrator",
        "photon_aiming",
        "global_photons",
        "global_map",
        "global_gather_count",
        "final_gather_rays",
        "passes",
        "photons_per_pass",
        "initial_radius",
        "radius_alpha",
        "rr_depth",
        "caustic_map",
        "layers",
        "techniques",
        "spectral",
    ],
};
/// What a `[[shapes]]` entry gives its object rather than its shape: the shape's own
/// parameters are its plugin's ([`crate::plugin::shape`]).
const OBJECT: Schema = Schema {
    name: "a shape",
    fields: &["type", "material", "emission", "interior", "exterior"],
};
/// The shapes that may carry `emission` (those caustic samples by area).
const EMITTING: &[&str] = &["sphere", "box", "rectangle", "disk", "mesh"];
const TRANSFORM: Schema = Schema {
    name: "a transform",
    fields: &["translate", "rotate", "scale"],
};

/// The camera models of `[camera] model`.
#[derive(Clone, Copy)]
enum CameraModel {
    Pinhole,
    ThinLens,
    Orthographic,
}

/// The values of `model`.
const CAMERA_MODELS: &[(&str, CameraModel)] = &[
    ("pinhole", CameraModel::Pinhole),
    ("thin_lens", CameraModel::ThinLens),
    ("orthographic", CameraModel::Orthographic),
];

/// The values of `caustic_lookup`.
const CAUSTIC_LOOKUPS: &[(&str, CausticLookup)] = &[
    ("kd-tree", CausticLookup::KdTree),
    ("illumination-map", CausticLookup::IlluminationMap),
];

/// Reads and validates the whole scene.
fn read_scene(doc: &DeTable, base: &Path) -> Read<Scene> {
    let root = Table::from_entries(doc, String::new(), 0..0, &SCENE)?;
    let camera_table = root.table("camera", &CAMERA)?.ok_or_else(|| {
        root.missing(
            "camera",
            "a [camera] table with at least `position` and `look_at`",
        )
    })?;
    let (camera, background, samples_per_pixel) = read_camera(&camera_table)?;

    let (materials, material_index) = read_materials(&root, base)?;
    let (media, media_index) = read_media(&root, base)?;
    let camera_medium = named_medium(&camera_table, "medium", &media_index)?;

    let lights = root
        .tables("lights", MAX_LIGHTS)?
        .into_iter()
        .map(|(path, value)| read_light(value, path, base))
        .collect::<Read<Vec<_>>>()?;

    let mut objects = Vec::new();
    let mut triangles = 0;
    for (path, value) in root.tables("shapes", MAX_SHAPES)? {
        let object = read_shape(value, path.clone(), &material_index, &media_index, base)?;
        if let Shape::Mesh(mesh) = &object.shape {
            triangles += mesh.triangle_count();
            if triangles > MAX_SCENE_TRIANGLES {
                return Err(Problem {
                    span: value.span(),
                    field: path,
                    message: format!(
                        "the scene's meshes have more than {} triangles together, the most a \
                         scene may have (the limit of the format)",
                        grouped(MAX_SCENE_TRIANGLES)
                    ),
                });
            }
        }
        objects.push(object);
    }
    // Every emitting shape is an area light.
    let mut lights = lights;
    for (object, o) in objects.iter().enumerate() {
        if let Some(radiance) = &o.emission {
            if lights.len() == MAX_LIGHTS {
                return Err(Problem {
                    span: root.get("shapes").map_or(0..0, |v| v.span()),
                    field: format!("shapes[{object}].emission"),
                    message: format!(
                        "more than {} lights ([[lights]] and emitting shapes together), the \
                         most a scene may have (the limit of the format)",
                        grouped(MAX_LIGHTS)
                    ),
                });
            }
            lights.push(Light::Area(AreaLight {
                object,
                radiance: radiance.clone(),
            }));
        }
    }

    // A scene without [render] takes every default, as an empty [render] would.
    let no_render = DeTable::new();
    let render = match root.table("render", &RENDER)? {
        Some(render) => render,
        None => Table::from_entries(&no_render, "render".to_string(), 0..0, &RENDER)?,
    };
    let mut settings = read_render(&render, &objects)?;
    settings.samples_per_pixel = samples_per_pixel;
    let null_surfaces = (materials.iter()).any(|m| matches!(m, crate::material::Material::Null(_)));
    if !media.is_empty() || null_surfaces {
        // Media are rendered by the combined integrator's volumetric paths only.
        if render.get("integrator").is_some() && settings.integrator != Integrator::Vcm {
            return Err(render.at("integrator").problem(
                "the scene has participating media (or null surfaces), which only the \"vcm\" \
                 integrator renders: set integrator = \"vcm\" or leave it out",
            ));
        }
        settings.integrator = Integrator::Vcm;
    }

    Ok(Scene {
        camera,
        background,
        lights,
        materials,
        objects,
        settings,
        media,
        camera_medium,
        accel: Default::default(),
    })
}

/// The camera, the background colour and the samples per pixel (which live in [camera]).
fn read_camera(t: &Table) -> Read<(Camera, Rgb, u32)> {
    let position = t.vector("position", None)?;
    let look_at = t.vector("look_at", None)?;
    let up = t.vector("up", Some([0.0, 1.0, 0.0]))?;
    let fov = t.number("fov", Some(45.0))?.check(
        |f| f > 0.0 && f < 180.0,
        "strictly between 0 and 180 degrees",
    )?;
    let width = t.integer("width", 640, 1..=MAX_IMAGE_SIZE)?;
    let height = t.integer("height", 480, 1..=MAX_IMAGE_SIZE)?;
    let samples_per_pixel = t.integer("samples_per_pixel", 1, 1..=MAX_SAMPLES_PER_PIXEL)?;
    let background = t.color("background", [0.0; 3])?;

    let view = look_at.value - position.value;
    let Some(forward) = view.try_normalize() else {
        let message = if view == Vec3::ZERO {
            format!(
                "must differ from `position` (both are {}): the camera would look nowhere",
                show_vector(position.value)
            )
        } else {
            "is too far from `position`: their distance overflows".to_string()
        };
        return Err(look_at.at.problem(message));
    };
    let default_note = if up.given {
        ""
    } else {
        " (the default up is [0, 1, 0]; set `up` in [camera])"
    };
    let Some(up_dir) = up.value.try_normalize() else {
        return Err(up
            .at
            .problem("must be a non-zero direction, found [0, 0, 0]"));
    };
    if forward.cross(up_dir).length() < 1e-6 {
        return Err(up.at.problem(format!(
            "must not be parallel to the view direction from `position` to `look_at`, {}{default_note}",
            show_vector(forward)
        )));
    }
    let mut camera = Camera::pinhole(position.value, look_at.value, up.value, fov, width, height);
    let model = choice(
        t,
        "model",
        "camera model",
        CAMERA_MODELS,
        CameraModel::Pinhole,
    )?;
    let only_for = |name: &str, model: &str| -> Read<()> {
        match t.get(name) {
            Some(_) => Err(t
                .at(name)
                .problem(format!("applies to `model = \"{model}\"` cameras only"))),
            None => Ok(()),
        }
    };
    match model {
        CameraModel::Pinhole => {
            only_for("aperture_radius", "thin_lens")?;
            only_for("focus_distance", "thin_lens")?;
            only_for("view_height", "orthographic")?;
        }
        CameraModel::ThinLens => {
            only_for("view_height", "orthographic")?;
            let aperture_radius = t
                .number("aperture_radius", None)?
                .check(|r| r > 0.0, "greater than 0")?;
            // In focus by default: the plane through `look_at`.
            let focus_distance = t
                .number("focus_distance", Some(view.length()))?
                .check(|d| d > 0.0, "greater than 0")?;
            camera.projection = Projection::ThinLens {
                fov_y_degrees: fov,
                aperture_radius,
                focus_distance,
            };
        }
        CameraModel::Orthographic => {
            only_for("aperture_radius", "thin_lens")?;
            only_for("focus_distance", "thin_lens")?;
            let h = t
                .number("view_height", None)?
                .check(|h| h > 0.0, "greater than 0")?;
            camera.projection = Projection::Orthographic {
                half_height: 0.5 * h,
            };
        }
    }
    Ok((camera, background, samples_per_pixel))
}

/// One `[[lights]]` entry; `base` is the scene file's folder, where image files are found.
/// Its description is read by the light's constructor ([`crate::plugin::light::light`], the
/// one the Mitsuba reader calls too).
fn read_light(value: &Value, path: String, base: &Path) -> Read<Light> {
    let kinds: Vec<(&str, &str)> = plugin::light::types().map(|n| (n, n)).collect();
    let (kind, _) = tag(value, &path, "light", &kinds)?;
    let at = At {
        field: path,
        span: value.span(),
    };
    let d = description(
        value,
        &at,
        (Kind::Light, kind, format!("a {kind} light")),
        base,
        0,
    )?;
    Ok(plugin::light::light(&d, &|name| Ok(base.join(name)))?)
}

/// One `[[shapes]]` entry; `materials` and `media` map names to indices. Its geometry is
/// read by the shape's constructor ([`crate::plugin::shape::shape`], the one the Mitsuba
/// reader calls too), its `emission` by the area emitter's ([`crate::plugin::light::area`]);
/// its `material`, `interior` and `exterior` name other tables, which only the scene knows.
fn read_shape(
    value: &Value,
    path: String,
    materials: &HashMap<&str, usize>,
    media: &HashMap<&str, u32>,
    base: &Path,
) -> Read<Object> {
    let kinds: Vec<(&str, &str)> = plugin::shape::types(Format::Toml).map(|n| (n, n)).collect();
    let (kind, fields) = tag(value, &path, "shape", &kinds)?;
    let at = At {
        field: path.clone(),
        span: value.span(),
    };
    let t = Table::unchecked(fields, path, value.span(), &OBJECT);
    let material = shape_material(&t, materials)?;
    // The object's own fields, where this kind of shape takes them.
    let emits = EMITTING.contains(&kind);
    let bounds_media = kind != "plane";
    let of_object = |name: &str| match name {
        "material" => true,
        "emission" => emits,
        "interior" | "exterior" => bounds_media,
        _ => false,
    };
    let takes_transform = plugin::shape::parameters(kind)
        .is_some_and(|table| plugin::parameters(table).any(|p| p.name == "transform"));
    let owner = format!("a {kind}");
    let mut d = description::empty((Kind::Shape, kind, owner.clone()), &at);
    let mut emission = description::empty((Kind::Light, "area", owner), &at);
    for e in description::entries(value, &at) {
        match e.name {
            "emission" if emits => e.push(&mut emission, base, 0)?,
            name if of_object(name) => {}
            "transform" if takes_transform => {
                let (srt, scale_at) = read_transform(e.value, &e.at)?;
                e.push_as(&mut d, "transform", plugin::Value::Srt(srt, scale_at));
            }
            _ => e.push(&mut d, base, 0)?,
        }
    }
    let files = |name: &str| Ok(base.join(name));
    let geometry = plugin::shape::shape(&d, &files)?;
    let emission = if emission.has("emission") {
        Some(plugin::light::area(&emission, &files)?)
    } else {
        None
    };
    Ok(Object {
        shape: geometry.shape,
        material,
        map_scale: geometry.map_scale,
        emission,
        media: crate::medium::MediumInterface {
            interior: named_medium(&t, "interior", media)?,
            exterior: named_medium(&t, "exterior", media)?,
        },
    })
}

/// The index of the material a shape's `material` names (in `materials`, by name).
fn shape_material(t: &Table, materials: &HashMap<&str, usize>) -> Read<usize> {
    let name = t
        .text("material")?
        .ok_or_else(|| t.missing("material", "the name of a [materials] entry"))?;
    materials::named(&name, materials, ("material", "[materials]"))
}

/// A shape's `transform` table (the value at `at`): its `translate`, `rotate` (degrees) and
/// `scale` (each component non-zero), which the shape's constructor composes with its size.
fn read_transform(value: &Value, at: &At) -> Read<(Srt, plugin::Site)> {
    let transform = Table::new(value, at.field.clone(), &TRANSFORM)?;
    let translate = transform.vector("translate", Some([0.0; 3]))?.value;
    let rotate = transform.vector("rotate", Some([0.0; 3]))?.value;
    let scale = transform.vector("scale", Some([1.0; 3]))?;
    let scale_at = description::site(&scale.at);
    let scale = scale.check_each(|s| s != 0.0, "non-zero (a zero scale flattens the shape)")?;
    let srt = Srt {
        scale,
        rotate_degrees: rotate,
        translate,
    };
    Ok((srt, scale_at))
}

/// `max_depth` 0 (paths that end at the first hit: only the emitters seen) has a meaning for
/// the physically based integrators only; the classic one always shades what it hits.
fn check_zero_depth(t: &Table, max_depth: u32, integrator: Integrator) -> Read<()> {
    if max_depth == 0 && integrator == Integrator::Whitted {
        return Err(t.at("max_depth").problem(
            "`max_depth` = 0 (only the emitters the camera sees) needs a physically based \
             integrator (\"progressive\" or \"photon-mapping\"); the classic one starts at 1",
        ));
    }
    Ok(())
}

/// The [render] settings; the gather radius defaults to a fraction of the size of `objects`.
fn read_render(t: &Table, objects: &[Object]) -> Read<RenderSettings> {
    let defaults = RenderSettings::default();
    let photons = t.integer("photons", defaults.photons, 0..=MAX_PHOTONS)?;
    let max_depth = t.integer("max_depth", defaults.max_depth, 0..=MAX_DEPTH)?;
    let max_photon_bounces = t.integer(
        "max_photon_bounces",
        defaults.max_photon_bounces,
        0..=MAX_PHOTON_BOUNCES,
    )?;
    let default_gather = u32::try_from(defaults.gather_count).unwrap_or(MAX_GATHER_COUNT);
    let gather_count = t.integer("gather_count", default_gather, 1..=MAX_GATHER_COUNT)?;
    let gather_radius = t
        .optional_number("gather_radius")?
        .map(|r| r.check(|v| v > 0.0, "greater than 0"))
        .transpose()?;
    let caustic_scale = t
        .number("caustic_scale", Some(defaults.caustic_scale))?
        .check(|s| s >= 0.0, "at least 0")?;
    let caustic_lookup = choice(
        t,
        "caustic_lookup",
        "caustic lookup",
        CAUSTIC_LOOKUPS,
        defaults.caustic_lookup,
    )?;
    let seed = t.integer("seed", defaults.seed, 0..=u64::MAX)?;
    let integrator = choice(
        t,
        "integrator",
        "integrator",
        Integrator::NAMES,
        defaults.integrator,
    )?;
    check_zero_depth(t, max_depth, integrator)?;
    let global_map = t.boolean("global_map", defaults.global_map)?;
    let photon_aiming = t.boolean("photon_aiming", defaults.photon_aiming)?;
    let global_photons = t.integer("global_photons", defaults.global_photons, 0..=MAX_PHOTONS)?;
    let global_gather_count = t.integer(
        "global_gather_count",
        defaults.global_gather_count as u32,
        1..=MAX_GATHER_COUNT,
    )? as usize;
    let final_gather_rays = t.integer(
        "final_gather_rays",
        defaults.final_gather_rays,
        1..=MAX_FINAL_GATHER_RAYS,
    )?;
    let passes = t
        .has("passes")
        .then(|| t.integer("passes", 1, 1..=MAX_PASSES))
        .transpose()?;
    let photons_per_pass = t
        .has("photons_per_pass")
        .then(|| t.integer("photons_per_pass", 1, 0..=MAX_PHOTONS))
        .transpose()?;
    let initial_radius = t
        .optional_number("initial_radius")?
        .map(|r| r.check(|v| v > 0.0 && v.is_finite(), "greater than 0"))
        .transpose()?;
    let radius_alpha = t
        .number("radius_alpha", Some(defaults.radius_alpha))?
        .check(|a| a > 0.0 && a < 1.0, "between 0 and 1 (exclusive)")?;
    let rr_depth = t.integer("rr_depth", defaults.rr_depth, 1..=MAX_DEPTH)?;
    let caustic_map = t.boolean("caustic_map", defaults.caustic_map)?;
    let spectral = t.boolean("spectral", defaults.spectral)?;
    // The scene's media are not read yet: `Scene::check_spectral` refuses vcm with media.
    if spectral && !matches!(integrator, Integrator::Whitted | Integrator::Vcm) {
        return Err(t.at("spectral").problem(
            "spectral mode is implemented for the whitted and vcm integrators only, for now: \
             set integrator = \"whitted\" or \"vcm\", or leave spectral out",
        ));
    }
    let layers = read_layers(t, integrator)?;
    let techniques = match t.text("techniques")? {
        Some(text) => {
            crate::scene::Techniques::parse(text.value).map_err(|e| text.at.problem(e))?
        }
        None => defaults.techniques,
    };

    // Without an explicit radius, gather within 5% of the diagonal of the bounded objects: wide
    // enough to find photons, narrow enough not to blur a caustic across the scene.
    let gather_radius = match gather_radius {
        Some(r) => r,
        None => {
            let bounds = objects
                .iter()
                .filter_map(|o| o.shape.bounds())
                .fold(Aabb::EMPTY, Aabb::union);
            let size = if bounds.is_empty() {
                1.0
            } else {
                (bounds.max - bounds.min).length()
            };
            let r = 0.05 * size;
            if !(r > 0.0 && r.is_finite()) {
                return Err(t.at("gather_radius").problem(format!(
                    "cannot default to 5% of the scene's size ({size}); set it"
                )));
            }
            r
        }
    };
    Ok(RenderSettings {
        samples_per_pixel: defaults.samples_per_pixel,
        photons,
        max_photon_bounces,
        max_depth,
        gather_count: gather_count as usize,
        gather_radius,
        caustic_scale,
        caustic_lookup,
        seed,
        integrator,
        photon_aiming,
        global_photons,
        global_map,
        global_gather_count,
        final_gather_rays,
        passes,
        photons_per_pass,
        initial_radius,
        radius_alpha,
        rr_depth,
        caustic_map,
        layers,
        techniques,
        spectral,
        ..RenderSettings::default()
    })
}

/// `layers`: the render layers to write beside the image (the command line's `--layers`), an
/// array of layer names or `"all"`; only the progressive and vcm integrators render them.
fn read_layers(t: &Table, integrator: Integrator) -> Read<Vec<LayerKind>> {
    let Some(value) = t.get("layers") else {
        return Ok(Vec::new());
    };
    let at = t.at("layers");
    let items = match value.get_ref() {
        DeValue::Array(items) => items.iter().collect::<Vec<_>>(),
        DeValue::String(_) => vec![value],
        other => {
            return Err(at.problem(format!(
                "expected an array of layer names such as [\"caustic\", \"albedo\"], or \"all\", found {}",
                describe(other)
            )));
        }
    };
    let names = || {
        LayerKind::ALL
            .into_iter()
            .map(LayerKind::name)
            .chain(["all"])
    };
    let mut kinds = Vec::new();
    for (i, item) in items.iter().enumerate() {
        let item_at = match value.get_ref() {
            DeValue::Array(_) => At {
                field: element(&at.field, i),
                span: item.span(),
            },
            _ => at.clone(),
        };
        let DeValue::String(name) = item.get_ref() else {
            return Err(item_at.problem(format!(
                "expected a layer's name, found {}",
                describe(item.get_ref())
            )));
        };
        let named = LayerKind::from_names([name.as_ref()]).map_err(|_| {
            item_at.problem(format!(
                "unknown layer {name:?}{}; expected \"all\" or some of {}",
                did_you_mean(name, names(), "\""),
                list(LayerKind::ALL.into_iter().map(LayerKind::name), "\"")
            ))
        })?;
        kinds.extend(named);
    }
    kinds.sort();
    kinds.dedup();
    if !kinds.is_empty() && !matches!(integrator, Integrator::Progressive | Integrator::Vcm) {
        return Err(at.problem(
            "only the progressive and vcm integrators render layers; set integrator = \"progressive\" or remove `layers`",
        ));
    }
    Ok(kinds)
}

#[cfg(test)]
mod tests {
    use super::fields::child;
    use super::*;

    #[test]
    fn field_paths_quote_names_that_are_not_bare_keys() {
        assert_eq!(child("", "camera"), "camera");
        assert_eq!(child("materials", "green-glass"), "materials.green-glass");
        assert_eq!(child("materials", "my glass"), "materials.\"my glass\"");
        assert_eq!(element("shapes", 2), "shapes[2]");
    }

    #[test]
    fn limits_are_grouped_like_toml_integers() {
        assert_eq!(grouped(16_384u32), "16_384");
        assert_eq!(grouped(100_000_000u64), "100_000_000");
        assert_eq!(grouped(1024u32), "1024");
        assert_eq!(grouped(-100_000i64), "-100_000");
    }
}
