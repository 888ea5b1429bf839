//! `Shape`: pbrt-v4's shapes placed as caustic's, with the current material and area light,
//! and `ObjectInstance`'s copies of an object definition.
//!
//! Orientation follows pbrt: a surface's normal is its object-space normal carried by the
//! transform (a triangle's by its winding, or towards its vertex normals where it has them;
//! a disk's +z), turned over by `ReverseOrientation`. The side it points to is the side an area
//! light emits from. caustic's meshes keep the winding normal through mirroring transforms, as
//! pbrt's do, so the triangles are only re-wound where pbrt's normals say so.

use super::params::{Params, unknown_type};
use super::state::Reader;
use crate::geometry::shape::{Cylinder, Disk, Instance, Mesh, Shape, Sphere};
use crate::geometry::{Transform, Vec2, Vec3};
use crate::light::{AreaLight, Light};
use crate::plugin::transform::uniform_scale;
use crate::plugin::{Read, Site};
use crate::scene::Object;
use crate::texture::Textured;
use glam::Affine3A;
use std::sync::Arc;

/// pbrt-v4's shapes caustic reads.
const SHAPES: &[&str] = &[
    "sphere",
    "disk",
    "cylinder",
    "trianglemesh",
    "plymesh",
    "bilinearmesh",
];

/// pbrt-v4's others, and why each is refused.
const REFUSED: &[(&str, &str)] = &[
    ("curve", "caustic has no curves"),
    (
        "loopsubdiv",
        "caustic does not subdivide surfaces: subdivide the mesh before rendering",
    ),
];

impl Reader {
    /// `Shape "type" params`.
    pub(super) fn shape(&mut self, ty: &str, p: &Params, at: &Site) -> Read<()> {
        if let Some((_, why)) = REFUSED.iter().find(|(n, _)| *n == ty) {
            return Err(at.problem(format!("the shape \"{ty}\" is not supported: {why}")));
        }
        if !SHAPES.contains(&ty) {
            return Err(unknown_type("shape", ty, SHAPES, "caustic reads", at));
        }
        let m = self.affine(at)?;
        let reverse = self.state.reverse;
        let shape = match ty {
            "sphere" => sphere(p, m, at)?,
            "disk" => disk(p, m, reverse, at)?,
            "cylinder" => cylinder(p, m, at)?,
            "trianglemesh" => Shape::Mesh(self.triangle_mesh(p, m, reverse)?),
            "plymesh" => Shape::Mesh(self.ply_mesh(p, m, reverse)?),
            _ => Shape::Mesh(self.bilinear_mesh(p, m, reverse, at)?),
        };
        if let Some(param) = p.get("alpha") {
            let transparent = match &param.values {
                super::params::Values::Numbers(v) => v.iter().any(|&a| a != 1.0),
                _ => true,
            };
            if transparent {
                return Err(param.decl.problem(
                    "`alpha` (cut-outs) is not supported yet: caustic's shapes are opaque where \
                     they are",
                ));
            }
        }
        if let Some(param) = p.get("displacement") {
            return Err(param.decl.problem("`displacement` is not supported"));
        }
        p.finish()?;
        let closed_reversed = reverse && matches!(ty, "sphere" | "cylinder");
        let Some(material) = self.current_material() else {
            if self.state.area.is_some() {
                return Err(at.problem(
                    "an area light on an \"interface\" material: give the emitter a surface \
                     material",
                ));
            }
            // An interface bounds media only; without media it changes nothing drawn.
            self.warn(
                at,
                "this shape's material is \"interface\" (a boundary between media only): it is \
                 left out, as caustic's pbrt reader has no media",
            );
            return Ok(());
        };
        if matches!(ty, "disk" | "cylinder") && self.materials.is_textured(material) {
            self.warn(
                at,
                format!(
                    "textures on a \"{ty}\" follow caustic's (Mitsuba's) parameterisation of it, \
                     not pbrt's"
                ),
            );
        }
        if let Some((_, _, first)) = &self.building {
            if self.state.area.is_some() {
                return Err(at.problem(format!(
                    "an area light inside an object definition (ObjectBegin at byte {}): \
                     pbrt-v4 does not instance area lights",
                    first.offset
                )));
            }
            let shape = Arc::new(shape);
            if let Some((_, shapes, _)) = &mut self.building {
                shapes.push((shape, material));
            }
            return Ok(());
        }
        let mut object = Object::new(shape, material);
        if let Some(area) = self.state.area.clone() {
            if closed_reversed {
                return Err(at.problem(format!(
                    "an area light on a reversed \"{ty}\" would emit inwards: caustic's closed \
                     shapes emit outwards"
                )));
            }
            let Some(surface) = object.shape.area() else {
                return Err(
                    at.problem(format!("caustic cannot sample a \"{ty}\" as an area light"))
                );
            };
            let radiance = area.radiance(surface);
            if radiance.max_element() > 0.0 {
                object.emission = Some(Textured::Constant(radiance));
                self.lights.push(Light::Area(AreaLight {
                    object: self.objects.len(),
                    radiance: Textured::Constant(radiance),
                }));
            }
        }
        self.objects.push(object);
        Ok(())
    }

    /// `ObjectInstance`: the shapes of `definition` placed by `m`.
    pub(super) fn instance(
        &mut self,
        definition: &[(Arc<Shape>, usize)],
        m: Affine3A,
        at: &Site,
    ) -> Read<()> {
        let t = Transform::from_affine(m)
            .ok_or_else(|| at.problem("the instance's transform is not invertible"))?;
        for (shape, material) in definition {
            let Some(instance) = Instance::new(Arc::clone(shape), t) else {
                return Err(at.problem("an instance of an unbounded shape"));
            };
            self.objects
                .push(Object::new(Shape::Instance(instance), *material));
        }
        Ok(())
    }

    fn triangle_mesh(&mut self, p: &Params, m: Affine3A, reverse: bool) -> Read<Mesh> {
        p.check_known(&[
            "P",
            "indices",
            "N",
            "S",
            "uv",
            "faceIndices",
            "alpha",
            "displacement",
            "edgelength",
        ])?;
        let (positions, indices, i_at) = points_and_indices(p, "trianglemesh", 3, "triangle")?;
        let triangles: Vec<[u32; 3]> = indices.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        let normals = p.points("N", "normal")?;
        let uvs = p.points2("uv")?;
        self.ignore_tangents(p)?;
        p.numbers("faceIndices", &["integer"])?;
        p.float("edgelength")?;
        placed_mesh(positions, normals, uvs, triangles, m, reverse, &i_at)
    }

    fn bilinear_mesh(&mut self, p: &Params, m: Affine3A, reverse: bool, at: &Site) -> Read<Mesh> {
        p.check_known(&[
            "P",
            "indices",
            "N",
            "uv",
            "faceIndices",
            "emissionfilename",
            "alpha",
            "displacement",
        ])?;
        let (positions, indices, i_at) = points_and_indices(p, "bilinearmesh", 4, "patch")?;
        if let Some(&bad) = indices.iter().find(|&&i| i as usize >= positions.len()) {
            return Err(i_at.problem(format!(
                "`indices` holds {bad}, and there are {} points",
                positions.len()
            )));
        }
        if let Some(param) = p.get("emissionfilename") {
            return Err(param
                .decl
                .problem("`emissionfilename` (textured emission) is not supported"));
        }
        p.numbers("faceIndices", &["integer"])?;
        // A patch p00 p10 p01 p11 is cut along p00–p11 into two triangles: exact for a flat
        // patch, which is what scenes mostly hold.
        let mut triangles = Vec::new();
        let mut bent = false;
        for q in indices.chunks(4) {
            let [a, b, c, d] = [q[0], q[1], q[2], q[3]];
            let pt = |i: u32| positions[i as usize];
            let n = (pt(b) - pt(a)).cross(pt(c) - pt(a));
            let off = (pt(d) - pt(a)).dot(n.normalize_or_zero());
            let size = (pt(d) - pt(a)).length();
            bent |= off.abs() > 1e-4 * size.max(1e-12);
            triangles.push([a, b, d]);
            triangles.push([a, d, c]);
        }
        if bent {
            self.warn(
                at,
                "this bilinear mesh has patches that are not flat: each is cut into two \
                 triangles, which only approximate the curved patch",
            );
        }
        let normals = p.points("N", "normal")?;
        let uvs = p.points2("uv")?;
        placed_mesh(positions, normals, uvs, triangles, m, reverse, &i_at)
    }

    fn ply_mesh(&mut self, p: &Params, m: Affine3A, reverse: bool) -> Read<Mesh> {
        p.check_known(&["filename", "displacement", "edgelength", "alpha"])?;
        let Some((name, f_at)) = p.string("filename")? else {
            return Err(p
                .missing("filename")
                .problem("a \"plymesh\" needs its \"string filename\""));
        };
        let path = self.sources.resolve(name, &f_at)?;
        let mesh = crate::io::mesh::load_ply(&path, &Transform::IDENTITY)
            .map_err(|e| f_at.problem(format!("cannot load the mesh: {e}")))?;
        p.float("edgelength")?;
        // The PLY reader keeps the file's uv: pbrt's convention, which `placed_mesh` turns
        // into caustic's.
        let normals = mesh.normals().map(|n| (n.to_vec(), f_at.clone()));
        let uvs = mesh.uvs().map(|u| (u.to_vec(), f_at.clone()));
        let placed = placed_mesh(
            mesh.positions().to_vec(),
            normals,
            uvs,
            mesh.indices().to_vec(),
            m,
            reverse,
            &f_at,
        )?;
        Ok(placed.with_source(&path))
    }

    /// pbrt's per-vertex tangents `S` only orient anisotropic roughness; caustic's meshes take
    /// theirs from uv, so `S` is read and, with a warning, not used.
    fn ignore_tangents(&mut self, p: &Params) -> Read<()> {
        if let Some((_, s_at)) = p.points("S", "vector3")? {
            self.warn(
                &s_at,
                "the tangents `S` are not used: caustic's anisotropic materials orient by the \
                 mesh's uv",
            );
        }
        Ok(())
    }
}

/// A mesh of object-space `positions`, with pbrt's optional normals and uv, placed by `m`
/// and oriented as pbrt orients it (see the module doc); uv become caustic's `(u, 1 − v)`.
fn placed_mesh(
    positions: Vec<Vec3>,
    normals: Option<(Vec<Vec3>, Site)>,
    uvs: Option<(Vec<Vec2>, Site)>,
    mut triangles: Vec<[u32; 3]>,
    m: Affine3A,
    reverse: bool,
    at: &Site,
) -> Read<Mesh> {
    let n = positions.len();
    if let Some(bad) = triangles.iter().flatten().find(|&&i| i as usize >= n) {
        return Err(at.problem(format!("`indices` holds {bad}, and there are {n} points")));
    }
    for (what, count) in [
        ("normals `N`", normals.as_ref().map(|v| (v.0.len(), &v.1))),
        (
            "texture coordinates `uv`",
            uvs.as_ref().map(|v| (v.0.len(), &v.1)),
        ),
    ] {
        if let Some((c, site)) = count {
            if c != n {
                return Err(site.problem(format!("{c} {what} for {n} points: give one a point")));
            }
        }
    }
    let mut normals = normals.map(|v| v.0);
    if let Some(ns) = &normals {
        // pbrt turns each triangle's normal towards its vertex normals.
        for t in &mut triangles {
            let [a, b, c] = t.map(|i| i as usize);
            let winding = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
            if winding.dot(ns[a] + ns[b] + ns[c]) < 0.0 {
                t.swap(1, 2);
            }
        }
    }
    if reverse {
        for t in &mut triangles {
            t.swap(1, 2);
        }
        if let Some(ns) = &mut normals {
            for v in ns.iter_mut() {
                *v = -*v;
            }
        }
    }
    let uvs = uvs.map(|(u, _)| {
        u.into_iter()
            .map(|uv| Vec2::new(uv.x, 1.0 - uv.y))
            .collect()
    });
    let t = Transform::from_affine(m)
        .ok_or_else(|| at.problem("the shape's transform is not invertible"))?;
    Mesh::with_uvs(positions, normals, uvs, triangles, &t)
        .map_err(|e| at.problem(format!("not a valid mesh: {e}")))
}

/// pbrt's `sphere` of `radius` about its origin; partial spheres are refused.
fn sphere(p: &Params, m: Affine3A, at: &Site) -> Read<Shape> {
    p.check_known(&["radius", "zmin", "zmax", "phimax", "alpha", "displacement"])?;
    let radius = p.float_in("radius", 1.0, |r| r > 0.0, "greater than 0")?;
    let zmin = p.float("zmin")?;
    let zmax = p.float("zmax")?;
    let phimax = p.float("phimax")?;
    let partial = zmin.as_ref().is_some_and(|z| z.0 > -radius)
        || zmax.as_ref().is_some_and(|z| z.0 < radius)
        || phimax.as_ref().is_some_and(|f| f.0 < 360.0);
    if partial {
        return Err(at.problem(
            "a partial sphere (`zmin`, `zmax` or `phimax` inside the sphere) is not supported: \
             caustic's spheres are whole",
        ));
    }
    let linear = m.matrix3 * radius;
    let Some(scale) = uniform_scale(&linear) else {
        return Err(at.problem(
            "a sphere's transform must be a rotation, translation and uniform scale: caustic's \
             spheres cannot be stretched into ellipsoids",
        ));
    };
    let sphere = Sphere::new(Vec3::from(m.translation), scale);
    Ok(Shape::Sphere(sphere.with_rotation(linear * scale.recip())))
}

/// pbrt's `disk` of `radius` at z = `height`, normal +z (turned over when reversed).
fn disk(p: &Params, m: Affine3A, reverse: bool, at: &Site) -> Read<Shape> {
    p.check_known(&[
        "radius",
        "height",
        "innerradius",
        "phimax",
        "alpha",
        "displacement",
    ])?;
    let radius = p.float_in("radius", 1.0, |r| r > 0.0, "greater than 0")?;
    let height = p.float("height")?.map_or(0.0, |h| h.0);
    if p.float("innerradius")?.is_some_and(|r| r.0 > 0.0)
        || p.float("phimax")?.is_some_and(|f| f.0 < 360.0)
    {
        return Err(at.problem(
            "an annulus or a partial disk (`innerradius`, `phimax`) is not supported: caustic's \
             disks are whole",
        ));
    }
    let flip = if reverse { -1.0 } else { 1.0 };
    let local = Affine3A::from_translation(glam::Vec3::new(0.0, 0.0, height))
        * Affine3A::from_scale(glam::Vec3::new(radius, radius, flip));
    let t = Transform::from_affine(m * local)
        .ok_or_else(|| at.problem("the disk's transform is not invertible"))?;
    Ok(Shape::Disk(Disk::new(t)))
}

/// pbrt's open `cylinder` about z from `zmin` to `zmax`.
fn cylinder(p: &Params, m: Affine3A, at: &Site) -> Read<Shape> {
    p.check_known(&["radius", "zmin", "zmax", "phimax", "alpha", "displacement"])?;
    let radius = p.float_in("radius", 1.0, |r| r > 0.0, "greater than 0")?;
    let a = p.float("zmin")?.map_or(-1.0, |z| z.0);
    let b = p.float("zmax")?.map_or(1.0, |z| z.0);
    let (zmin, zmax) = (a.min(b), a.max(b));
    if zmax <= zmin {
        return Err(at.problem("a cylinder's `zmin` and `zmax` must differ"));
    }
    if p.float("phimax")?.is_some_and(|f| f.0 < 360.0) {
        return Err(at.problem("a partial cylinder (`phimax`) is not supported"));
    }
    // caustic's canonical open cylinder is of radius 1 about +y for y in [0, 1].
    let local = Affine3A::from_translation(glam::Vec3::new(0.0, 0.0, zmin))
        * Affine3A::from_scale(glam::Vec3::new(radius, radius, zmax - zmin))
        * Affine3A::from_rotation_x(std::f32::consts::FRAC_PI_2);
    let t = Transform::from_affine(m * local)
        .ok_or_else(|| at.problem("the cylinder's transform is not invertible"))?;
    Ok(Shape::Cylinder(Cylinder::open(t)))
}

/// The points `P` and the `indices` of a pbrt mesh of type `ty` whose faces (`face`) have
/// `corners` corners each; the indices may be left out when there are exactly `corners` points
/// (one face), as pbrt allows.
fn points_and_indices(
    p: &Params,
    ty: &str,
    corners: usize,
    face: &str,
) -> Read<(Vec<Vec3>, Vec<u32>, Site)> {
    let count = if corners == 3 { "three" } else { "four" };
    let Some((positions, p_at)) = p.points("P", "point3")? else {
        return Err(p
            .missing("P")
            .problem(format!("a \"{ty}\" needs its points \"point3 P\"")));
    };
    let (indices, i_at) = match p.indices("indices")? {
        Some(i) => i,
        None if positions.len() == corners => ((0..corners as u32).collect(), p_at),
        None => {
            return Err(p.missing("indices").problem(format!(
                "a \"{ty}\" of more than {count} points needs its \"integer indices\""
            )));
        }
    };
    if indices.len() % corners != 0 || indices.is_empty() {
        return Err(i_at.problem(format!(
            "`indices` holds {count} a {face}, found {}",
            indices.len()
        )));
    }
    Ok((positions, indices, i_at))
}
