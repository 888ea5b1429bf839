//! `<shape>`: Mitsuba's shapes placed as caustic's, with their BSDF and area emitter.

use super::transform::uniform_scale;
use super::xml::{El, Loc, Props, Read};
use super::{Reader, at_most_one, check, plugin_type, resolve_file};
use crate::geometry::shape::{Cuboid, Cylinder, Disk, Mesh, MeshError, Rectangle, Shape, Sphere};
use crate::geometry::{Transform, Vec3};
use crate::light::{AreaLight, Light};
use crate::scene::Object;
use glam::{Affine3A, Quat};

impl Reader {
    /// A `<shape>`, with its BSDF and, when it has one, its area emitter.
    pub(super) fn shape(&mut self, el: El) -> Read<()> {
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
                let path = resolve_file(&el, name, &loc)?;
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
