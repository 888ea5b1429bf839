//! The TOML scene format (documented field by field in `docs/scene-format.md`).
//!
//! Parsing happens in two steps: serde reads the file into the `*Spec` structs below (every
//! struct denies unknown fields), then [`build`] checks every value and produces a [`Scene`].
//! Every error is located at a line and column of the file through the span of the offending
//! key, found again in the document by its path.

use super::SceneError;
use crate::camera::Camera;
use crate::color::Rgb;
use crate::geometry::shape::{Cone, Cuboid, Cylinder, Plane, Shape, Sphere};
use crate::geometry::{Transform, Vec3};
use crate::light::{Light, PointLight};
use crate::material::{ClassicMaterial, Material};
use crate::scene::{CausticLookup, Object, RenderSettings, Scene};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneSpec {
    camera: CameraSpec,
    #[serde(default)]
    render: RenderSpec,
    #[serde(default)]
    lights: Vec<LightSpec>,
    #[serde(default)]
    materials: BTreeMap<String, MaterialSpec>,
    #[serde(default)]
    shapes: Vec<ShapeSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraSpec {
    position: [f32; 3],
    look_at: [f32; 3],
    #[serde(default = "default_up")]
    up: [f32; 3],
    #[serde(default = "default_fov")]
    fov: f32,
    #[serde(default = "default_width")]
    width: u32,
    #[serde(default = "default_height")]
    height: u32,
    #[serde(default = "default_spp")]
    samples_per_pixel: u32,
    #[serde(default)]
    background: [f32; 3],
}

fn default_up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}
fn default_fov() -> f32 {
    45.0
}
fn default_width() -> u32 {
    640
}
fn default_height() -> u32 {
    480
}
fn default_spp() -> u32 {
    1
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RenderSpec {
    photons: Option<u64>,
    max_depth: Option<u32>,
    max_photon_bounces: Option<u32>,
    gather_count: Option<usize>,
    gather_radius: Option<f32>,
    caustic_scale: Option<f32>,
    caustic_lookup: Option<CausticLookupSpec>,
    seed: Option<u64>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "kebab-case")]
enum CausticLookupSpec {
    KdTree,
    IlluminationMap,
}

#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
enum LightSpec {
    Point {
        position: [f32; 3],
        #[serde(default = "white")]
        color: [f32; 3],
        energy: f32,
        #[serde(default)]
        ambient: [f32; 3],
        #[serde(default = "white")]
        diffuse: [f32; 3],
        #[serde(default = "white")]
        specular: [f32; 3],
    },
}

fn white() -> [f32; 3] {
    [1.0; 3]
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialSpec {
    #[serde(default = "white")]
    color: [f32; 3],
    #[serde(default)]
    ambient: f32,
    #[serde(default)]
    diffuse: f32,
    #[serde(default)]
    specular: f32,
    #[serde(default = "default_exponent")]
    specular_exponent: f32,
    #[serde(default)]
    reflectivity: f32,
    #[serde(default)]
    transparency: f32,
    #[serde(default = "one")]
    refractive_index: f32,
}

fn default_exponent() -> f32 {
    32.0
}
fn one() -> f32 {
    1.0
}

#[derive(Deserialize, Default, Clone, Copy)]
#[serde(deny_unknown_fields)]
struct TransformSpec {
    #[serde(default)]
    translate: [f32; 3],
    #[serde(default)]
    rotate: [f32; 3],
    #[serde(default = "white")]
    scale: [f32; 3],
}

#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case", deny_unknown_fields)]
enum ShapeSpec {
    Sphere {
        material: String,
        center: [f32; 3],
        radius: f32,
    },
    Plane {
        material: String,
        #[serde(default)]
        point: [f32; 3],
        #[serde(default = "default_up")]
        normal: [f32; 3],
        map_scale: Option<f32>,
    },
    Box {
        material: String,
        #[serde(default = "white")]
        size: [f32; 3],
        #[serde(default)]
        transform: TransformSpec,
    },
    Cylinder {
        material: String,
        #[serde(default = "one")]
        radius: f32,
        #[serde(default = "one")]
        height: f32,
        #[serde(default)]
        transform: TransformSpec,
    },
    Cone {
        material: String,
        #[serde(default = "one")]
        radius: f32,
        #[serde(default = "one")]
        height: f32,
        #[serde(default)]
        transform: TransformSpec,
    },
}

/// One step of a path to a value in the document.
#[derive(Clone, Debug)]
enum Key {
    Name(String),
    Index(usize),
}

/// Path to the value a message is about, for locating it and naming it.
#[derive(Clone, Debug, Default)]
struct FieldPath(Vec<Key>);

impl FieldPath {
    fn of(parts: &[&str]) -> Self {
        Self(parts.iter().map(|p| Key::Name(p.to_string())).collect())
    }
    fn at(&self, index: usize) -> Self {
        let mut p = self.clone();
        p.0.push(Key::Index(index));
        p
    }
    fn key(&self, name: &str) -> Self {
        let mut p = self.clone();
        p.0.push(Key::Name(name.to_string()));
        p
    }
    fn dotted(&self) -> String {
        let mut s = String::new();
        for k in &self.0 {
            match k {
                Key::Name(n) => {
                    if !s.is_empty() {
                        s.push('.');
                    }
                    s.push_str(n);
                }
                Key::Index(i) => s.push_str(&format!("[{i}]")),
            }
        }
        if s.is_empty() { "-".to_string() } else { s }
    }
}

/// Parses and validates a TOML scene; `file` names the file in errors.
pub fn parse(text: &str, file: &Path) -> Result<Scene, SceneError> {
    let locate = Locator::new(text, file);
    let spec: SceneSpec = toml::from_str(text).map_err(|e| locate.serde_error(&e))?;
    build(spec, &locate)
}

/// Turns byte offsets and field paths into line and column.
struct Locator<'a> {
    text: &'a str,
    file: &'a Path,
    doc: Option<toml_edit::Document<&'a str>>,
}

impl<'a> Locator<'a> {
    fn new(text: &'a str, file: &'a Path) -> Self {
        Self {
            text,
            file,
            doc: toml_edit::Document::parse(text).ok(),
        }
    }

    fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let column = before.rfind('\n').map_or(offset, |nl| offset - nl - 1) + 1;
        (line, column)
    }

    fn error_at(&self, offset: usize, field: String, message: String) -> SceneError {
        let (line, column) = self.line_col(offset);
        SceneError {
            file: self.file.to_path_buf(),
            line,
            column,
            field,
            message,
        }
    }

    /// The byte offset of the value at `path`, or of its nearest ancestor that exists.
    fn offset_of(&self, path: &FieldPath) -> usize {
        let Some(doc) = &self.doc else { return 0 };
        let mut item: &toml_edit::Item = doc.as_item();
        let mut best = 0;
        for key in &path.0 {
            let next = match key {
                Key::Name(n) => item.get(n.as_str()),
                Key::Index(i) => item.get(*i),
            };
            match next {
                Some(next) => {
                    item = next;
                    if let Some(span) = item.span() {
                        best = span.start;
                    } else if let Some(table) = item.as_table() {
                        // A [header] table: point at its first key.
                        if let Some(span) = table.span() {
                            best = span.start;
                        }
                    }
                    // Prefer the key's own position when the parent can give it.
                }
                None => break,
            }
        }
        best
    }

    fn invalid(&self, path: &FieldPath, message: impl Into<String>) -> SceneError {
        self.error_at(self.offset_of(path), path.dotted(), message.into())
    }

    fn serde_error(&self, e: &toml::de::Error) -> SceneError {
        let offset = e.span().map_or(0, |s| s.start);
        let message = e.message().to_string();
        self.error_at(offset, "-".to_string(), message)
    }
}

fn vec3(a: [f32; 3]) -> Vec3 {
    Vec3::from_array(a)
}

fn build(spec: SceneSpec, at: &Locator) -> Result<Scene, SceneError> {
    let cam = &spec.camera;
    let camera_path = FieldPath::of(&["camera"]);
    let camera = Camera {
        position: vec3(cam.position),
        look_at: vec3(cam.look_at),
        up: vec3(cam.up),
        fov_y_degrees: cam.fov,
        width: cam.width,
        height: cam.height,
    };
    if (camera.look_at - camera.position).length() <= 1e-6 {
        return Err(at.invalid(
            &camera_path.key("look_at"),
            "look_at must differ from position",
        ));
    }
    if (camera.look_at - camera.position)
        .normalize()
        .cross(camera.up.normalize_or_zero())
        .length()
        < 1e-6
    {
        return Err(at.invalid(
            &camera_path.key("up"),
            "up must not be parallel to the view direction",
        ));
    }
    if !(cam.fov > 0.0 && cam.fov < 180.0) {
        return Err(at.invalid(
            &camera_path.key("fov"),
            "must be between 0 and 180 degrees",
        ));
    }
    if cam.width == 0 {
        return Err(at.invalid(&camera_path.key("width"), "must be at least 1"));
    }
    if cam.height == 0 {
        return Err(at.invalid(&camera_path.key("height"), "must be at least 1"));
    }
    if cam.samples_per_pixel == 0 {
        return Err(at.invalid(
            &camera_path.key("samples_per_pixel"),
            "must be at least 1",
        ));
    }

    let mut materials = Vec::new();
    let mut material_index = BTreeMap::new();
    for (name, m) in &spec.materials {
        let path = FieldPath::of(&["materials", name]);
        for (field, value) in [
            ("ambient", m.ambient),
            ("diffuse", m.diffuse),
            ("specular", m.specular),
            ("reflectivity", m.reflectivity),
            ("transparency", m.transparency),
        ] {
            if !(0.0..=1.0).contains(&value) {
                return Err(at.invalid(&path.key(field), "must be between 0 and 1"));
            }
        }
        if m.reflectivity + m.transparency > 1.0 {
            return Err(at.invalid(
                &path.key("transparency"),
                "reflectivity + transparency must not exceed 1",
            ));
        }
        if m.specular_exponent < 0.0 {
            return Err(at.invalid(&path.key("specular_exponent"), "must not be negative"));
        }
        if m.refractive_index.is_nan() || m.refractive_index < 1.0 {
            return Err(at.invalid(&path.key("refractive_index"), "must be at least 1"));
        }
        if m.color.iter().any(|c| *c < 0.0) {
            return Err(at.invalid(&path.key("color"), "components must not be negative"));
        }
        material_index.insert(name.clone(), materials.len());
        materials.push(Material::Classic(ClassicMaterial {
            color: vec3(m.color),
            ambient: m.ambient,
            diffuse: m.diffuse,
            specular: m.specular,
            specular_exponent: m.specular_exponent,
            reflectivity: m.reflectivity,
            transparency: m.transparency,
            refractive_index: m.refractive_index,
        }));
    }

    let mut lights = Vec::new();
    for (i, l) in spec.lights.iter().enumerate() {
        let path = FieldPath::of(&["lights"]).at(i);
        let LightSpec::Point {
            position,
            color,
            energy,
            ambient,
            diffuse,
            specular,
        } = l;
        if *energy < 0.0 {
            return Err(at.invalid(&path.key("energy"), "must not be negative"));
        }
        lights.push(Light::Point(PointLight {
            position: vec3(*position),
            color: vec3(*color),
            energy: *energy,
            ambient: vec3(*ambient),
            diffuse: vec3(*diffuse),
            specular: vec3(*specular),
        }));
    }

    let mut objects = Vec::new();
    for (i, s) in spec.shapes.iter().enumerate() {
        let path = FieldPath::of(&["shapes"]).at(i);
        let material_name = match s {
            ShapeSpec::Sphere { material, .. }
            | ShapeSpec::Plane { material, .. }
            | ShapeSpec::Box { material, .. }
            | ShapeSpec::Cylinder { material, .. }
            | ShapeSpec::Cone { material, .. } => material,
        };
        let material = *material_index.get(material_name).ok_or_else(|| {
            at.invalid(
                &path.key("material"),
                format!("no material named `{material_name}` in [materials]"),
            )
        })?;
        let placed = |t: &TransformSpec, base_scale: [f32; 3]| {
            let scale = vec3(t.scale) * vec3(base_scale);
            Transform::from_srt(scale, vec3(t.rotate), vec3(t.translate))
                .ok_or_else(|| at.invalid(&path.key("transform"), "scale must not be zero"))
        };
        let positive = |field: &str, v: f32| {
            if v > 0.0 && v.is_finite() {
                Ok(v)
            } else {
                Err(at.invalid(&path.key(field), "must be positive"))
            }
        };
        let (shape, map_scale) = match s {
            ShapeSpec::Sphere { center, radius, .. } => (
                Shape::Sphere(Sphere::new(vec3(*center), positive("radius", *radius)?)),
                None,
            ),
            ShapeSpec::Plane {
                point,
                normal,
                map_scale,
                ..
            } => {
                if vec3(*normal).length() < 1e-12 {
                    return Err(at.invalid(&path.key("normal"), "must not be zero"));
                }
                if let Some(scale) = map_scale {
                    positive("map_scale", *scale)?;
                }
                (
                    Shape::Plane(Plane::new(vec3(*point), vec3(*normal))),
                    *map_scale,
                )
            }
            ShapeSpec::Box {
                size, transform, ..
            } => {
                for v in size {
                    positive("size", *v)?;
                }
                (Shape::Cuboid(Cuboid::new(placed(transform, *size)?)), None)
            }
            ShapeSpec::Cylinder {
                radius,
                height,
                transform,
                ..
            } => {
                let r = positive("radius", *radius)?;
                let h = positive("height", *height)?;
                (
                    Shape::Cylinder(Cylinder::new(placed(transform, [r, h, r])?)),
                    None,
                )
            }
            ShapeSpec::Cone {
                radius,
                height,
                transform,
                ..
            } => {
                let r = positive("radius", *radius)?;
                let h = positive("height", *height)?;
                (Shape::Cone(Cone::new(placed(transform, [r, h, r])?)), None)
            }
        };
        objects.push(Object {
            shape,
            material,
            map_scale,
        });
    }

    let defaults = RenderSettings::default();
    let r = &spec.render;
    let render_path = FieldPath::of(&["render"]);
    let mut settings = RenderSettings {
        samples_per_pixel: cam.samples_per_pixel,
        photons: r.photons.unwrap_or(defaults.photons),
        max_photon_bounces: r.max_photon_bounces.unwrap_or(defaults.max_photon_bounces),
        max_depth: r.max_depth.unwrap_or(defaults.max_depth),
        gather_count: r.gather_count.unwrap_or(defaults.gather_count),
        gather_radius: defaults.gather_radius,
        caustic_scale: r.caustic_scale.unwrap_or(defaults.caustic_scale),
        caustic_lookup: match r.caustic_lookup {
            None | Some(CausticLookupSpec::KdTree) => CausticLookup::KdTree,
            Some(CausticLookupSpec::IlluminationMap) => CausticLookup::IlluminationMap,
        },
        seed: r.seed.unwrap_or(defaults.seed),
    };
    if settings.gather_count == 0 {
        return Err(at.invalid(&render_path.key("gather_count"), "must be at least 1"));
    }
    if !(settings.caustic_scale >= 0.0 && settings.caustic_scale.is_finite()) {
        return Err(at.invalid(
            &render_path.key("caustic_scale"),
            "must be a finite number, not negative",
        ));
    }
    if settings.max_depth == 0 {
        return Err(at.invalid(&render_path.key("max_depth"), "must be at least 1"));
    }
    let scene_size = {
        let b = objects
            .iter()
            .filter_map(|o: &Object| o.shape.bounds())
            .fold(crate::geometry::Aabb::EMPTY, crate::geometry::Aabb::union);
        if b.is_empty() {
            1.0
        } else {
            (b.max - b.min).length()
        }
    };
    settings.gather_radius = match r.gather_radius {
        Some(v) if v > 0.0 && v.is_finite() => v,
        Some(_) => {
            return Err(at.invalid(&render_path.key("gather_radius"), "must be positive"));
        }
        None => 0.05 * scene_size,
    };

    Ok(Scene {
        camera,
        background: Rgb::from_array(cam.background),
        lights,
        materials,
        objects,
        settings,
    })
}
