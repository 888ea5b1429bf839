//! The shape plugins by name: each type's parameter table (`src/geometry/shape/NAME.md`) and
//! the one constructor from a description to a [`Shape`] that both scene formats call
//! (Mitsuba's `<shape>`, TOML's `[[shapes]]`).
//!
//! A description holds the shape's geometry only: the material, the media it bounds and the
//! area emitter it carries are the object's, which the front-end reads (they are nested
//! elements in Mitsuba, names of other tables in TOML). The formats place shapes differently —
//! Mitsuba by a `to_world` transform on its canonical shapes, TOML by sizes and a `transform`
//! table ([`crate::geometry::Srt`]) — and each has shapes the other lacks (TOML's plane, box,
//! cone and mesh, Mitsuba's cube and mesh files): the tables say which format reads which.
//! Mitsuba's `shapegroup` and `instance` are the Mitsuba reader's: they share shapes between
//! objects rather than describe one.

use super::texture::{Files, find};
use super::transform::uniform_scale;
use super::{Format, Formats, Kind, Properties, Read, Site, Value};
use crate::geometry::shape::mesh::angle_weighted_normals;
use crate::geometry::shape::{
    Cone, Cuboid, Cylinder, Disk, Mesh, MeshError, Plane, Rectangle, Shape, Sphere,
};
use crate::geometry::{Transform, Vec3};
use crate::io::mesh::{ObjOptions, load_obj, load_obj_with, load_ply, serialized};
use glam::{Affine3A, Quat};

parameter_tables! {
    SPHERE = "../geometry/shape/sphere.md",
    RECTANGLE = "../geometry/shape/rectangle.md",
    DISK = "../geometry/shape/disk.md",
    CYLINDER = "../geometry/shape/cylinder.md",
    CONE = "../geometry/shape/cone.md",
    BOX = "../geometry/shape/box.md",
    CUBE = "../geometry/shape/cube.md",
    PLANE = "../geometry/shape/plane.md",
    MESH = "../geometry/shape/mesh.md",
    OBJ = "../geometry/shape/obj.md",
    PLY = "../geometry/shape/ply.md",
    SERIALIZED = "../geometry/shape/serialized.md",
}

const BOTH: Formats = Formats::Both;
const MITSUBA: Formats = Formats::Only(Format::Mitsuba);
const TOML: Formats = Formats::Only(Format::Toml);

/// The shape types, in the order messages list them, each with its parameter table
/// ([`super::parameters`]) and the formats that read it.
pub const TYPES: &super::Types = &[
    ("rectangle", RECTANGLE, BOTH),
    ("disk", DISK, BOTH),
    ("mesh", MESH, TOML),
    ("sphere", SPHERE, BOTH),
    ("plane", PLANE, TOML),
    ("box", BOX, TOML),
    ("cylinder", CYLINDER, BOTH),
    ("cone", CONE, TOML),
    ("cube", CUBE, MITSUBA),
    ("obj", OBJ, MITSUBA),
    ("ply", PLY, MITSUBA),
    ("serialized", SERIALIZED, MITSUBA),
];

/// The names of the types `format` reads, in [`TYPES`]' order.
pub fn types(format: Format) -> impl Iterator<Item = &'static str> {
    super::type_names(TYPES, format)
}

/// The parameter table of shape type `name`, if it is one of [`TYPES`].
pub fn parameters(name: &str) -> Option<&'static str> {
    super::table_of(TYPES, name)
}

/// What a shape's description makes: the shape, and a plane's illumination-map texel area
/// (TOML's `map_scale`), which the object keeps.
#[derive(Debug)]
pub struct Geometry {
    /// The shape, placed in the world.
    pub shape: Shape,
    /// A plane's `map_scale`, if given.
    pub map_scale: Option<f32>,
}

/// The shape a description gives: its parameters checked against its type's table, read,
/// and any left unread an error. Files (a mesh's) are found by `files`.
///
/// # Panics
/// If the description's type is not one of [`TYPES`]: the front-end checks that first.
pub fn shape(p: &Properties, files: Files) -> Read<Geometry> {
    let table =
        parameters(&p.type_name).unwrap_or_else(|| panic!("{:?} is not a shape", p.type_name));
    debug_assert_eq!(p.kind, Kind::Shape);
    if p.format == Format::Toml
        && p.type_name != "plane"
        && let Some(q) = p.get("map_scale")
    {
        return Err(q.key.problem(format!(
            "unknown field `map_scale`; {} does not take it (`map_scale` sets the texel area of \
             a plane's illumination map, so only planes have it)",
            p.owner
        )));
    }
    p.check_known(table)?;
    let mut map_scale = None;
    let shape = match (p.format, p.type_name.as_str()) {
        (Format::Toml, kind) => match kind {
            "plane" => {
                let (plane, scale) = plane(p)?;
                map_scale = scale;
                plane
            }
            _ => toml_shape(p, kind, files)?,
        },
        (Format::Mitsuba, kind) => {
            let place = Placement::read(p)?;
            match kind {
                "sphere" => sphere(p, &place)?,
                "rectangle" | "disk" => flat(kind, &place)?,
                "cube" => {
                    place.closed("cube")?;
                    // Mitsuba's cube is [-1, 1]³, ours [-0.5, 0.5]³.
                    Shape::Cuboid(Cuboid::new(place.placed(
                        place.to_world * Affine3A::from_scale(glam::Vec3::splat(2.0)),
                    )?))
                }
                "cylinder" => cylinder(p, &place)?,
                _ => mesh_file(p, &place, files)?,
            }
        }
    };
    p.finish()?;
    Ok(Geometry { shape, map_scale })
}

/// A number that must be greater than 0; `default` if left out (`None`: required).
fn positive(p: &Properties, name: &str, default: Option<f32>) -> Read<f32> {
    match (p.number(name)?, default) {
        (Some((v, at)), _) => super::check(v, &at, |v| v > 0.0, "greater than 0"),
        (None, Some(v)) => Ok(v),
        (None, None) => Err(p
            .missing("float", name)
            .problem(format!("missing field `{name}`; expected a number"))),
    }
}

/// A TOML shape but the plane: a sphere in world space, or a canonical shape scaled by its
/// size and placed by its `transform` ([`crate::geometry::Srt`]).
fn toml_shape(p: &Properties, kind: &str, files: Files) -> Read<Shape> {
    let greater = |v: f32| v > 0.0;
    Ok(match kind {
        "sphere" => {
            let (center, _) = p.required_vector("center")?;
            Shape::Sphere(Sphere::new(center, positive(p, "radius", None)?))
        }
        "box" => {
            let size = p.vector_each("size", Vec3::ONE, greater, "greater than 0")?;
            Shape::Cuboid(Cuboid::new(p.placed_by_srt(size)?))
        }
        "rectangle" => {
            // Canonical: [-1, 1]² in z = 0, so `size` (the edge lengths) halves into the scale.
            let default = Vec3::new(2.0, 2.0, 1.0);
            let size = p.vector_each("size", default, greater, "greater than 0")?;
            let size = Vec3::new(size.x * 0.5, size.y * 0.5, 1.0);
            Shape::Rectangle(Rectangle::new(p.placed_by_srt(size)?))
        }
        "disk" => {
            let r = positive(p, "radius", Some(1.0))?;
            Shape::Disk(Disk::new(p.placed_by_srt(Vec3::new(r, r, 1.0))?))
        }
        "mesh" => toml_mesh(p, files)?,
        _ => {
            let r = positive(p, "radius", Some(1.0))?;
            let h = positive(p, "height", Some(1.0))?;
            let transform = p.placed_by_srt(Vec3::new(r, h, r))?;
            if kind == "cylinder" {
                Shape::Cylinder(Cylinder::new(transform))
            } else {
                Shape::Cone(Cone::new(transform))
            }
        }
    })
}

/// TOML's infinite `plane` through `point` with `normal`, and its `map_scale`.
fn plane(p: &Properties) -> Read<(Shape, Option<f32>)> {
    let point = p.vector("point")?.map_or(Vec3::ZERO, |(v, _)| v);
    let normal = match p.vector("normal")? {
        None => Vec3::Y,
        Some((n, at)) => {
            if n.try_normalize().is_none() {
                return Err(at.problem(format!(
                    "must be a non-zero direction, found [{}, {}, {}]",
                    n.x, n.y, n.z
                )));
            }
            n
        }
    };
    let map_scale = match p.number("map_scale")? {
        None => None,
        Some((v, at)) => Some(super::check(
            v,
            &at,
            |v| v > 0.0,
            "greater than 0 (world units² per texel)",
        )?),
    };
    Ok((Shape::Plane(Plane::new(point, normal)), map_scale))
}

/// TOML's `mesh`: the .obj or .ply `file` (told apart by its extension), placed by its
/// `transform`.
fn toml_mesh(p: &Properties, files: Files) -> Read<Shape> {
    let Some((file, at)) = p.string("file")? else {
        return Err(p
            .missing("string", "file")
            .problem("missing field `file`; expected the path of an .obj or .ply file"));
    };
    let transform = p.placed_by_srt(Vec3::ONE)?;
    let full = find(files, file, &at)?;
    let ext = full
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    let mesh = match ext.as_deref() {
        Some("obj") => load_obj(&full, &transform),
        Some("ply") => load_ply(&full, &transform),
        _ => return Err(at.problem(format!("{file:?} is not an .obj or .ply file"))),
    }
    .map_err(|e| at.problem(format!("cannot load the mesh: {e}")))?;
    Ok(Shape::Mesh(mesh))
}

/// Where a Mitsuba shape is placed: its `to_world` (and where it is given, or would be, for the
/// messages), and where `flip_normals` is set, which each kind of shape takes in its own way.
struct Placement {
    to_world: Affine3A,
    at: Site,
    flip: Option<Site>,
}

impl Placement {
    /// The placement the description `p` gives.
    fn read(p: &Properties) -> Read<Self> {
        let (to_world, at) = p.to_world_or_identity()?;
        let flip = match p.get("flip_normals") {
            None => None,
            Some(q) => match q.value {
                Value::Bool(true) => Some(q.at.clone()),
                Value::Bool(false) => None,
                _ => {
                    return Err(p.wrong(q, super::ByFormat::new("a <boolean>", "true or false")));
                }
            },
        };
        Ok(Self { to_world, at, flip })
    }

    /// `m` (the `to_world` composed with the shape's own frame) as a transform: a degenerate
    /// one is an error at the `to_world`, since the shape's own frame cannot be.
    fn placed(&self, m: Affine3A) -> Read<Transform> {
        Transform::from_affine(m).ok_or_else(|| {
            self.at
                .problem("makes the shape degenerate: the transform is not invertible")
        })
    }

    /// Refuses `flip_normals` on a closed shape (a `what`), whose normals caustic keeps
    /// pointing outward.
    fn closed(&self, what: &str) -> Read<()> {
        match &self.flip {
            Some(at) => Err(at.problem(format!(
                "`flip_normals` is not supported on a {what}: caustic's closed shapes have \
                 outward normals (it is supported on rectangles, disks and meshes)"
            ))),
            None => Ok(()),
        }
    }
}

/// Mitsuba's `rectangle` or `disk`, whose normal `flip_normals` turns over.
fn flat(kind: &str, place: &Placement) -> Read<Shape> {
    // Flipping the normal of a flat shape is a mirror through its plane.
    let m = if place.flip.is_some() {
        place.to_world * Affine3A::from_scale(glam::Vec3::new(1.0, 1.0, -1.0))
    } else {
        place.to_world
    };
    let t = place.placed(m)?;
    Ok(if kind == "rectangle" {
        Shape::Rectangle(Rectangle::new(t))
    } else {
        Shape::Disk(Disk::new(t))
    })
}

/// Mitsuba's `sphere`, of `center` and `radius` under a `to_world` that may not stretch it.
fn sphere(p: &Properties, place: &Placement) -> Read<Shape> {
    place.closed("sphere")?;
    let center = p.vector("center")?.map_or(Vec3::ZERO, |(c, _)| c);
    let radius = positive(p, "radius", Some(1.0))?;
    // Mitsuba's sphere: to_world · translate(center) · scale(radius).
    let m = place.to_world
        * Affine3A::from_translation(center.into())
        * Affine3A::from_scale(glam::Vec3::splat(radius));
    let Some(scale) = uniform_scale(&m.matrix3) else {
        return Err(place.at.problem(
            "a sphere's `to_world` must be a rotation, translation and uniform scale: \
             caustic's spheres cannot be stretched into ellipsoids",
        ));
    };
    // The turn (and mirror) places the sphere's texture coordinates.
    let sphere = Sphere::new(Vec3::from(m.translation), scale);
    Ok(Shape::Sphere(
        sphere.with_rotation(m.matrix3 * scale.recip()),
    ))
}

/// Mitsuba's open `cylinder` from `p0` to `p1` of `radius`.
fn cylinder(p: &Properties, place: &Placement) -> Read<Shape> {
    place.closed("cylinder")?;
    let p0 = p.vector("p0")?.map_or(Vec3::ZERO, |(v, _)| v);
    let (p1, p1_at) = p
        .vector("p1")?
        .unwrap_or_else(|| (Vec3::Z, p.missing("point", "p1")));
    let radius = positive(p, "radius", Some(1.0))?;
    let axis = p1 - p0;
    let length = axis.length();
    if length <= 0.0 || !length.is_finite() {
        return Err(p1_at.problem("the cylinder's `p1` must differ from its `p0`"));
    }
    Ok(Shape::Cylinder(Cylinder::open(place.placed(
        place.to_world * cylinder_frame(p0, axis / length, radius, length),
    )?)))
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

/// Mitsuba's `serialized` `shape_index`: an `<integer>` at least 0, 0 if left out.
fn shape_index(p: &Properties) -> Read<u32> {
    let Some(q) = p.get("shape_index") else {
        return Ok(0);
    };
    match q.value {
        // A Mitsuba file says `<integer>`; a whole `<float>` is not one.
        Value::Number(i) if i.fract() == 0.0 && q.found == "<integer>" => {
            if i < 0.0 || i > u32::MAX as f32 {
                return Err(q
                    .at
                    .problem(format!("`shape_index` must be at least 0, found {i}")));
            }
            Ok(i as u32)
        }
        _ => Err(p.wrong(q, super::ByFormat::new("an <integer>", "a whole number"))),
    }
}

/// A Mitsuba mesh file (`obj`, `ply` or `serialized`) loaded from its `filename`, placed, with
/// its normals as Mitsuba shades them ([`remade`]).
fn mesh_file(p: &Properties, place: &Placement, files: Files) -> Read<Shape> {
    let kind = p.type_name.as_str();
    let Some((name, at)) = p.string("filename")? else {
        return Err(p
            .missing("string", "filename")
            .problem(format!("a \"{kind}\" shape needs a `filename`")));
    };
    let face_normals = p.boolean("face_normals", false)?;
    let mut obj = ObjOptions::default();
    if kind == "obj" {
        obj.flip_tex_coords = p.boolean("flip_tex_coords", obj.flip_tex_coords)?;
    }
    let index = if kind == "serialized" {
        shape_index(p)?
    } else {
        0
    };
    let path = find(files, name, &at)?;
    let t = place.placed(place.to_world)?;
    let loaded = match kind {
        "obj" => load_obj_with(&path, &t, &obj),
        "ply" => load_ply(&path, &t),
        _ => serialized::load_serialized(&path, index, &t),
    };
    let mesh = loaded.map_err(|e| at.problem(format!("cannot load the mesh: {e}")))?;
    let mesh = remade(&mesh, face_normals, place.flip.is_some())
        .map_err(|e| at.problem(format!("{}: {e}", path.display())))?;
    Ok(Shape::Mesh(mesh))
}

/// `mesh` with its normals as Mitsuba shades it: without vertex normals for `face_normals`
/// (flat shading by the triangles' own normals), else the file's, or, where the file has none,
/// smooth ones computed as Mitsuba computes them ([`angle_weighted_normals`], in the space the
/// mesh is placed in); turned inside out for `flip` (the winding reversed and the normals
/// negated, Mitsuba's `flip_normals`). Its points are already placed.
fn remade(mesh: &Mesh, face_normals: bool, flip: bool) -> Result<Mesh, MeshError> {
    let normals = if face_normals {
        None
    } else {
        let n = match mesh.normals() {
            Some(n) => n.to_vec(),
            None => angle_weighted_normals(mesh.positions(), mesh.indices()),
        };
        Some(n.into_iter().map(|v| if flip { -v } else { v }).collect())
    };
    let indices = mesh
        .indices()
        .iter()
        .map(|&[a, b, c]| if flip { [a, c, b] } else { [a, b, c] })
        .collect();
    // The face attributes are in the order of `mesh.indices()`, which the new mesh is given.
    Mesh::with_attributes(
        mesh.positions().to_vec(),
        normals,
        mesh.uvs().map(<[_]>::to_vec),
        indices,
        mesh.attributes().to_vec(),
        &Transform::IDENTITY,
    )
}
