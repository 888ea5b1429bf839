//! `<shape>`: Mitsuba's shapes placed as caustic's, with their BSDF and area emitter.

use super::reader::{Group, Reader};
use super::transform::uniform_scale;
use super::xml::{El, Loc, Nested, Props, Read};
use super::{at_most_one, check, plugin_type, resolve_file};
use crate::geometry::shape::mesh::angle_weighted_normals;
use crate::geometry::shape::{
    Cuboid, Cylinder, Disk, Instance, Mesh, MeshError, Rectangle, Shape, Sphere,
};
use crate::geometry::{Transform, Vec3};
use crate::io::mesh::serialized::load_serialized;
use crate::light::{AreaLight, Light};
use crate::scene::Object;
use glam::{Affine3A, Quat};
use std::sync::Arc;

/// Mitsuba's shape types that caustic reads.
const SHAPES: &[&str] = &[
    "sphere",
    "rectangle",
    "disk",
    "cube",
    "cylinder",
    "obj",
    "ply",
    "serialized",
    "shapegroup",
    "instance",
];

/// Mitsuba's other shape types, and why they are refused.
const UNSUPPORTED: &[(&str, &str)] = &[
    ("bsplinecurve", "caustic has no curves"),
    ("linearcurve", "caustic has no curves"),
    ("sdfgrid", "caustic has no implicit surfaces"),
    ("ellipsoids", "caustic has no ellipsoids"),
    ("ellipsoidsmesh", "caustic has no ellipsoids"),
    ("merge", "give the shapes one by one"),
];

impl Reader {
    /// A `<shape>` of the scene: its object (with its BSDF and, when it has one, its area
    /// emitter), a `shapegroup`'s definition, or an `instance`'s objects.
    pub(super) fn shape(&mut self, el: El) -> Read<()> {
        let kind = plugin_type(&el, "shape", SHAPES, UNSUPPORTED)?;
        match kind {
            "shapegroup" => {
                self.shapegroup(el)?;
            }
            "instance" => self.instance(el)?,
            _ => {
                let object = self.shape_object(el, kind, false)?;
                if let Some(radiance) = &object.emission {
                    self.lights.push(Light::Area(AreaLight {
                        object: self.objects.len(),
                        radiance: radiance.clone(),
                    }));
                }
                self.objects.push(object);
            }
        }
        Ok(())
    }

    /// The shapes of a `<shape type="shapegroup">`, read once however many instances use it.
    /// As in Mitsuba, a group holds plain shapes: no emitters, groups or instances.
    fn shapegroup(&mut self, el: El) -> Read<Group> {
        if let Some(group) = self.groups.get(&el.id()) {
            return Ok(Arc::clone(group));
        }
        let props = Props::read(el, &["shape"])?;
        props.finish()?;
        let mut members = Vec::new();
        for n in &props.nested {
            if n.site.tag() == "ref" {
                return Err(n
                    .site
                    .problem("a shapegroup holds its shapes themselves: nest each <shape> in it"));
            }
            let kind = plugin_type(&n.obj, "shape", SHAPES, UNSUPPORTED)?;
            if kind == "shapegroup" || kind == "instance" {
                return Err(n.obj.problem(format!(
                    "a shapegroup cannot hold a \"{kind}\" (Mitsuba has no nested instancing)"
                )));
            }
            let object = self.shape_object(n.obj, kind, true)?;
            members.push((Arc::new(object.shape), object.material));
        }
        if members.is_empty() {
            return Err(el.problem("the shapegroup holds no shapes"));
        }
        let group: Group = Arc::new(members);
        self.groups.insert(el.id(), Arc::clone(&group));
        Ok(group)
    }

    /// `<shape type="instance">`: the shapes of the shapegroup it refers to, placed by its
    /// `to_world`, sharing the group's geometry.
    fn instance(&mut self, el: El) -> Read<()> {
        let props = Props::read(el, &["shape"])?;
        let (to_world, loc) = match props.transform("to_world")? {
            Some((m, loc)) => (m, loc),
            None => (Affine3A::IDENTITY, props.missing("transform", "to_world")),
        };
        let group = match props.nested.as_slice() {
            [one] => {
                let kind = plugin_type(&one.obj, "shape", SHAPES, UNSUPPORTED)?;
                if kind != "shapegroup" {
                    return Err(one.site.problem(format!(
                        "an instance places a shapegroup, not a \"{kind}\" shape"
                    )));
                }
                self.shapegroup(one.obj)?
            }
            [] => {
                return Err(el.problem(
                    "an instance needs the shapegroup it places: <ref id=\"...\"/> to a \
                     <shape type=\"shapegroup\" id=\"...\">",
                ));
            }
            [_, second, ..] => {
                return Err(second.site.problem("an instance places one shapegroup"));
            }
        };
        props.finish()?;
        let transform = Transform::from_affine(to_world).ok_or_else(|| {
            loc.problem("makes the instance degenerate: the transform is not invertible")
        })?;
        for (shape, material) in group.iter() {
            let Some(instance) = Instance::new(Arc::clone(shape), transform) else {
                return Err(el.problem("an instance of an unbounded shape"));
            };
            self.objects
                .push(Object::new(Shape::Instance(instance), *material));
        }
        Ok(())
    }

    /// The object of a shape of type `kind` (not a group or an instance), with its material
    /// and area emission; `in_group` for a member of a shapegroup, which may not emit.
    fn shape_object(&mut self, el: El, kind: &str, in_group: bool) -> Read<Object> {
        let props = Props::read(el, &["bsdf", "emitter", "medium"])?;
        let bsdf = at_most_one(&props, "bsdf", "a shape has one BSDF")?;
        if in_group && let Some(m) = props.nested.iter().find(|n| n.obj.tag() == "medium") {
            return Err(m
                .site
                .problem("a shape in a shapegroup cannot bound a medium: give the shape itself"));
        }
        let media = self.media_of(&props, &["interior", "exterior"])?;
        let emitter = at_most_one(&props, "emitter", "a shape has one area emitter")?;
        let place = Placement::read(&props)?;
        let shape = match kind {
            "sphere" => sphere(&props, &place)?,
            "rectangle" | "disk" => {
                // Flipping the normal of a flat shape is a mirror through its plane.
                let m = if place.flip.is_some() {
                    place.to_world * Affine3A::from_scale(glam::Vec3::new(1.0, 1.0, -1.0))
                } else {
                    place.to_world
                };
                let t = place.placed(m)?;
                if kind == "rectangle" {
                    Shape::Rectangle(Rectangle::new(t))
                } else {
                    Shape::Disk(Disk::new(t))
                }
            }
            "cube" => {
                place.closed("cube")?;
                // Mitsuba's cube is [-1, 1]³, ours [-0.5, 0.5]³.
                Shape::Cuboid(Cuboid::new(place.placed(
                    place.to_world * Affine3A::from_scale(glam::Vec3::splat(2.0)),
                )?))
            }
            "cylinder" => cylinder(&props, &place)?,
            _ => mesh_shape(&el, kind, &props, &place)?,
        };
        let material = match bsdf {
            Some(n) => self.bsdf(n.obj)?,
            // Mitsuba 3 gives an emitting shape without a BSDF a black one (it emits and does
            // not reflect); 0.6 gave every shape the grey default.
            None if emitter.is_some() && !el.is_legacy() => self.black_material(),
            None => self.default_material(),
        };
        self.bind_attributes(material, &shape, kind, &el)?;
        let mut object = Object::new(shape, material);
        for (side, index) in media {
            if side == "interior" {
                object.media.interior = Some(index);
            } else {
                object.media.exterior = Some(index);
            }
        }
        if let (Some(e), true) = (emitter, in_group) {
            return Err(e.site.problem(
                "a shape in a shapegroup cannot emit: Mitsuba does not instance emitters",
            ));
        }
        if let Some(e) = emitter {
            self.attach_emitter(&mut object, e, kind)?;
        }
        props.finish()?;
        Ok(object)
    }

    /// Gives `object` (a shape of type `kind`) the radiance of its area emitter `e`.
    /// Mitsuba's Cornell boxes define the light's emitter at the top level and refer to it from
    /// the luminaire; an area emitter belongs to one shape, so a second shape naming it (nested
    /// in one, referred to by another, or referred to twice) is an error, as in Mitsuba.
    fn attach_emitter(&mut self, object: &mut Object, e: Nested, kind: &str) -> Read<()> {
        if let Some(first) = self.area_users.get(&e.obj.id()) {
            return Err(e.site.problem(format!(
                "this area emitter already belongs to the shape at {}: an area emitter \
                 lights one shape, so nest one <emitter type=\"area\"> in each shape that \
                 emits",
                e.site.doc.place(first.file, first.offset, e.site.file())
            )));
        }
        self.area_users.insert(e.obj.id(), e.site.loc());
        let radiance = self.area_emitter(e.obj)?;
        if object.shape.area().is_none() {
            return Err(e
                .obj
                .problem(format!("caustic cannot sample a {kind} as an area light")));
        }
        object.emission = Some(radiance);
        Ok(())
    }
}

/// Where a shape is placed: its `to_world` (and where it is given, or would be, for the
/// messages), and where `flip_normals` is set, which each kind of shape takes in its own way.
struct Placement {
    to_world: Affine3A,
    loc: Loc,
    flip: Option<Loc>,
}

impl Placement {
    /// The placement of the shape whose properties are `props`.
    fn read(props: &Props) -> Read<Self> {
        let (to_world, loc) = match props.transform("to_world")? {
            Some((m, loc)) => (m, loc),
            None => (Affine3A::IDENTITY, props.missing("transform", "to_world")),
        };
        let flip = match props.boolean("flip_normals")? {
            Some((true, loc)) => Some(loc),
            _ => None,
        };
        Ok(Self {
            to_world,
            loc,
            flip,
        })
    }

    /// `m` (the `to_world` composed with the shape's own frame) as a transform: a degenerate
    /// one is an error at the `to_world`, since the shape's own frame cannot be.
    fn placed(&self, m: Affine3A) -> Read<Transform> {
        Transform::from_affine(m).ok_or_else(|| {
            self.loc
                .problem("makes the shape degenerate: the transform is not invertible")
        })
    }

    /// Refuses `flip_normals` on a closed shape (a `what`), whose normals caustic keeps
    /// pointing outward.
    fn closed(&self, what: &str) -> Read<()> {
        match &self.flip {
            Some(loc) => Err(loc.problem(format!(
                "`flip_normals` is not supported on a {what}: caustic's closed shapes have \
                 outward normals (it is supported on rectangles, disks and meshes)"
            ))),
            None => Ok(()),
        }
    }
}

/// A shape's `radius`: 1 unless given, and then greater than 0.
fn radius(props: &Props) -> Read<f32> {
    match props.float("radius")? {
        None => Ok(1.0),
        Some((r, loc)) => check(r, &loc, |r| r > 0.0, "greater than 0"),
    }
}

/// Mitsuba's `sphere`, of `center` and `radius` under a `to_world` that may not stretch it.
fn sphere(props: &Props, place: &Placement) -> Read<Shape> {
    place.closed("sphere")?;
    let center = props.point("center")?.map_or(Vec3::ZERO, |(c, _)| c);
    let radius = radius(props)?;
    // Mitsuba's sphere: to_world · translate(center) · scale(radius).
    let m = place.to_world
        * Affine3A::from_translation(center.into())
        * Affine3A::from_scale(glam::Vec3::splat(radius));
    let Some(scale) = uniform_scale(&m.matrix3) else {
        return Err(place.loc.problem(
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
fn cylinder(props: &Props, place: &Placement) -> Read<Shape> {
    place.closed("cylinder")?;
    let p0 = props.point("p0")?.map_or(Vec3::ZERO, |(p, _)| p);
    let (p1, p1_loc) = match props.point("p1")? {
        Some((p, loc)) => (p, loc),
        None => (Vec3::Z, props.missing("point", "p1")),
    };
    let radius = radius(props)?;
    let axis = p1 - p0;
    let length = axis.length();
    if length <= 0.0 || !length.is_finite() {
        return Err(p1_loc.problem("the cylinder's `p1` must differ from its `p0`"));
    }
    Ok(Shape::Cylinder(Cylinder::open(place.placed(
        place.to_world * cylinder_frame(p0, axis / length, radius, length),
    )?)))
}

/// A mesh of type `kind` (`obj`, `ply` or `serialized`) loaded from its `filename`, placed,
/// with its normals as Mitsuba shades them ([`remade`]).
fn mesh_shape(el: &El, kind: &str, props: &Props, place: &Placement) -> Read<Shape> {
    let (name, loc) = props.string("filename")?.ok_or_else(|| {
        props
            .missing("string", "filename")
            .problem(format!("a \"{kind}\" shape needs a `filename`"))
    })?;
    let face_normals = props.boolean("face_normals")?.is_some_and(|(b, _)| b);
    let mut obj = crate::io::mesh::ObjOptions::default();
    if kind == "obj" {
        if let Some((flip, _)) = props.boolean("flip_tex_coords")? {
            obj.flip_tex_coords = flip;
        }
    }
    let shape_index = if kind == "serialized" {
        match props.integer("shape_index")? {
            None => 0,
            Some((i, iloc)) => u32::try_from(i).map_err(|_| {
                iloc.problem(format!("`shape_index` must be at least 0, found {i}"))
            })?,
        }
    } else {
        0
    };
    let path = resolve_file(el, name, &loc)?;
    let t = place.placed(place.to_world)?;
    let loaded = match kind {
        "obj" => crate::io::mesh::load_obj_with(&path, &t, &obj),
        "ply" => crate::io::mesh::load_ply(&path, &t),
        _ => load_serialized(&path, shape_index, &t),
    };
    let mesh = loaded.map_err(|e| loc.problem(format!("cannot load the mesh: {e}")))?;
    let mesh = remade(&mesh, face_normals, place.flip.is_some())
        .map_err(|e| loc.problem(format!("{}: {e}", path.display())))?;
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
