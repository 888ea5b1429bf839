//! Mitsuba's `mesh_attribute`: a mesh's named vertex or face attribute at the hit, times
//! `scale` (a PLY file's vertex colours as a reflectance, a face value as a blend weight).
//!
//! The texture names an attribute; the mesh that carries it is the shape the material is on.
//! caustic binds the texture to that mesh when the scene is read (Mitsuba looks the attribute
//! up on `si.shape` at each hit): the reader checks that the shape is a mesh, that it has the
//! attribute, and that the attribute's channels suit the use (1 or 3 for a colour, 1 for a
//! scalar, as Mitsuba's `eval` and `eval_1`), each an error at the texture's element. A
//! texture is bound to one mesh: a material with one, shared by two meshes, is refused.

use crate::color::Rgb;
use crate::geometry::Prim;
use crate::geometry::shape::Mesh;
use std::sync::OnceLock;

/// The parameters of Mitsuba's `mesh_attribute`, read by [`crate::plugin::texture`].
///
#[doc = include_str!("mesh_attribute.md")]
pub const PARAMETERS: &str = include_str!("mesh_attribute.md");

/// How a texture's value is read: as a colour or as a scalar.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AttributeUse {
    /// A colour parameter (Mitsuba's `eval`: 1 or 3 channels).
    Color,
    /// A scalar parameter (Mitsuba's `eval_1`: 1 channel).
    Scalar,
}

/// A mesh attribute as a texture.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshAttribute {
    /// The attribute's name (`vertex_...` or `face_...`).
    pub name: String,
    /// A factor on the value.
    pub scale: f32,
    /// The mesh and the attribute's index in it, once bound.
    binding: OnceLock<Binding>,
}

#[derive(Clone, Debug, PartialEq)]
struct Binding {
    mesh: Mesh,
    index: usize,
    mean: Rgb,
    max: f32,
}

impl MeshAttribute {
    /// The attribute `name` times `scale`, not yet bound to a mesh. The name must begin with
    /// `vertex_` or `face_` (Mitsuba's rule).
    pub fn new(name: impl Into<String>, scale: f32) -> Result<Self, String> {
        let name = name.into();
        if !name.starts_with("vertex_") && !name.starts_with("face_") {
            return Err(format!(
                "invalid mesh attribute name \"{name}\": it must begin with \"vertex_\" or \"face_\""
            ));
        }
        Ok(Self {
            name,
            scale,
            binding: OnceLock::new(),
        })
    }

    /// Binds the texture to the mesh the material is on, for `usage`. An error says why the
    /// mesh does not fit: no such attribute, the wrong channels, or another mesh bound first.
    pub fn bind(&self, mesh: &Mesh, usage: AttributeUse) -> Result<(), String> {
        let Some(index) = mesh.attribute_index(&self.name) else {
            let have: Vec<&str> = mesh.attributes().iter().map(|a| a.name.as_str()).collect();
            return Err(format!(
                "the mesh has no attribute \"{}\" ({})",
                self.name,
                if have.is_empty() {
                    "it has none".to_string()
                } else {
                    format!("it has {}", have.join(", "))
                }
            ));
        };
        let attribute = &mesh.attributes()[index];
        if usage == AttributeUse::Scalar && attribute.channels != 1 {
            return Err(format!(
                "attribute \"{}\" has {} channels, but this parameter is a scalar: Mitsuba's \
                 eval_1 takes a one-channel attribute",
                self.name, attribute.channels
            ));
        }
        if let Some(b) = self.binding.get() {
            if b.mesh == *mesh && b.index == index {
                return Ok(());
            }
            return Err(
                "this mesh_attribute texture is already bound to another mesh: caustic binds \
                 one to one mesh, so give each shape its own <bsdf> (and texture)"
                    .into(),
            );
        }
        let n = attribute.len().max(1) as f32;
        let (sum, max) = (0..attribute.len()).fold((Rgb::ZERO, f32::MIN), |(s, m), i| {
            let v = Rgb::from_array(attribute.get(i));
            (s + v, m.max(v.max_element()))
        });
        let _ = self.binding.set(Binding {
            mesh: mesh.clone(),
            index,
            mean: sum / n * self.scale,
            max: (max * self.scale).max(0.0),
        });
        Ok(())
    }

    /// Whether the texture is bound to `mesh` (the same geometry and attributes).
    pub fn is_bound_to(&self, mesh: &Mesh) -> bool {
        self.binding.get().is_some_and(|b| b.mesh == *mesh)
    }

    /// Whether the texture has been bound to a mesh.
    pub fn is_bound(&self) -> bool {
        self.binding.get().is_some()
    }

    /// The value at a hit on the bound mesh, as a colour (zero if unbound, which a scene read
    /// by caustic never is).
    #[inline]
    pub fn eval_rgb(&self, prim: &Prim) -> Rgb {
        match self.binding.get() {
            Some(b) => Rgb::from_array(b.mesh.eval_attribute(b.index, prim)) * self.scale,
            None => Rgb::ZERO,
        }
    }

    /// The value at a hit as a scalar (a one-channel attribute's value).
    #[inline]
    pub fn eval_scalar(&self, prim: &Prim) -> f32 {
        self.eval_rgb(prim).x
    }

    /// The mean over the mesh's vertices or faces (unweighted by area), times `scale`.
    pub fn mean(&self) -> Rgb {
        self.binding.get().map_or(Rgb::ZERO, |b| b.mean)
    }

    /// The largest channel value times `scale` (at least 0).
    pub fn max_value(&self) -> f32 {
        self.binding.get().map_or(0.0, |b| b.max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shape::{Attribute, AttributeKind};
    use crate::geometry::{Transform, Vec3};

    /// Two triangles sharing an edge, with a vertex colour and a face weight.
    fn square() -> Mesh {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let colours = vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0];
        let attributes = vec![
            Attribute::new("vertex_color", AttributeKind::Vertex, 3, colours),
            Attribute::new("face_weight", AttributeKind::Face, 1, vec![0.2, 0.8]),
        ];
        let f = vec![[0, 1, 2], [0, 2, 3]];
        Mesh::with_attributes(p, None, None, f, attributes, &Transform::IDENTITY).unwrap()
    }

    fn hit(mesh: &Mesh, x: f32, y: f32) -> Prim {
        let ray = crate::geometry::Ray::new(Vec3::new(x, y, 1.0), -Vec3::Z);
        mesh.intersect(&ray, f32::INFINITY).unwrap().prim
    }

    #[test]
    fn vertex_and_face_attributes_evaluate_at_the_hit() {
        let mesh = square();
        let colour = MeshAttribute::new("vertex_color", 2.0).unwrap();
        colour.bind(&mesh, AttributeUse::Color).unwrap();
        // (0.75, 0.25) on triangle (0, 1, 2): weights 0.25, 0.5, 0.25.
        let c = colour.eval_rgb(&hit(&mesh, 0.75, 0.25));
        assert!(
            (c - Rgb::new(0.5, 1.0, 0.5)).abs().max_element() < 1e-5,
            "{c}"
        );
        assert!((colour.mean() - Rgb::splat(1.0)).abs().max_element() < 1e-6);
        assert_eq!(colour.max_value(), 2.0);

        let weight = MeshAttribute::new("face_weight", 1.0).unwrap();
        weight.bind(&mesh, AttributeUse::Scalar).unwrap();
        assert_eq!(weight.eval_scalar(&hit(&mesh, 0.75, 0.25)), 0.2);
        assert_eq!(weight.eval_scalar(&hit(&mesh, 0.25, 0.75)), 0.8);
        // A one-channel attribute as a colour is grey.
        assert_eq!(weight.eval_rgb(&hit(&mesh, 0.25, 0.75)), Rgb::splat(0.8));
    }

    #[test]
    fn binding_errors_say_why() {
        let mesh = square();
        assert!(
            MeshAttribute::new("color", 1.0)
                .unwrap_err()
                .contains("\"vertex_\"")
        );
        let missing = MeshAttribute::new("vertex_normal_map", 1.0).unwrap();
        let e = missing.bind(&mesh, AttributeUse::Color).unwrap_err();
        assert!(
            e.contains("no attribute \"vertex_normal_map\"")
                && e.contains("vertex_color, face_weight"),
            "{e}"
        );
        let colour = MeshAttribute::new("vertex_color", 1.0).unwrap();
        let e = colour.bind(&mesh, AttributeUse::Scalar).unwrap_err();
        assert!(e.contains("3 channels"), "{e}");
        colour.bind(&mesh, AttributeUse::Color).unwrap();
        colour.bind(&mesh, AttributeUse::Color).unwrap();
        let other = square();
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
        let third = Mesh::with_attributes(
            p,
            None,
            None,
            vec![[0, 1, 2]],
            vec![Attribute::new(
                "vertex_color",
                AttributeKind::Vertex,
                3,
                vec![0.5; 9],
            )],
            &Transform::IDENTITY,
        )
        .unwrap();
        // The same geometry and data compare equal; different ones are refused.
        colour.bind(&other, AttributeUse::Color).unwrap();
        let e = colour.bind(&third, AttributeUse::Color).unwrap_err();
        assert!(e.contains("already bound"), "{e}");
    }
}
