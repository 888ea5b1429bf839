//! `<texture>`: Mitsuba's `bitmap`, `checkerboard`, `mesh_attribute` and `rawconstant` as
//! caustic's textures, with every parameter of each, for the parameters of other plugins that
//! take one.
//!
//! A `mesh_attribute` names an attribute of the mesh its material is on: each use of one on a
//! BSDF parameter is recorded ([`AttributeUseAt`]) with its material, and the shapes that
//! material is on bind it ([`Reader::bind_attributes`]); a shape that is not a mesh, or lacks
//! the attribute, is an error at the texture.
//!
//! A texture is given inline (`<texture type="bitmap" name="reflectance">` inside the object
//! that uses it) or defined in `<scene>` with an `id` and referred to (`<ref
//! name="reflectance" id="..."/>`); it is read once however often it is used. Either way it is
//! a named property of its owner, so a texture on a parameter the plugin does not read as a
//! texture is an error at its element, like any other unexpected property.

use super::plugin_type;
use super::reader::{AttributeUseAt, Reader};
use super::xml::{El, Loc, Props, Read};
use crate::geometry::shape::Shape;
use crate::plugin::{self, Format, Kind};
use crate::texture::{AttributeUse, Texture, Textured};
use std::sync::Arc;

/// Mitsuba's other texture types, and why they are refused.
const UNSUPPORTED: &[(&str, &str)] = &[
    ("volume", "caustic has no volumes"),
    ("srgb", "give the colour as an <rgb>"),
    ("d65", "caustic renders in RGB: give the colour as an <rgb>"),
    (
        "regular",
        "caustic renders in RGB: give the colour as an <rgb> or a <spectrum>",
    ),
    (
        "irregular",
        "caustic renders in RGB: give the colour as an <rgb> or a <spectrum>",
    ),
    (
        "blackbody",
        "caustic renders in RGB: give the colour as an <rgb>",
    ),
    ("uniform", "give the value as a <float>"),
];

impl Reader {
    /// The texture a `<texture>` element describes, read once however often it is referred
    /// to.
    pub(super) fn texture(&mut self, el: El) -> Read<Arc<Texture>> {
        if let Some(t) = self.textures.get(&el.id()) {
            return Ok(Arc::clone(t));
        }
        let result = self.guarded(el, "objects", |r| {
            // The mesh attributes nested in this texture are found again by walking it wherever
            // it is used (`note_attribute`), so that every use binds them, the first and the
            // rest.
            let uses = r.attribute_uses.len();
            let result = r.texture_inner(el);
            r.attribute_uses.truncate(uses);
            result
        });
        let texture = Arc::new(result?);
        if matches!(&*texture, Texture::MeshAttribute(_)) {
            self.attribute_sites
                .insert(Arc::as_ptr(&texture) as usize, el.loc());
        }
        self.textures.insert(el.id(), Arc::clone(&texture));
        Ok(texture)
    }

    /// The texture a `<texture>` element describes, once [`Self::texture`] has guarded
    /// against `<ref>` cycles: its properties (nested textures read) handed to the texture's
    /// constructor, which finds files as Mitsuba does ([`El::resolve`]).
    fn texture_inner(&mut self, el: El) -> Read<Texture> {
        let types: Vec<&str> = plugin::texture::types(Format::Mitsuba).collect();
        let kind = plugin_type(&el, "texture", &types, UNSUPPORTED)?;
        let props = Props::read(el, &[])?;
        let description = self.description_as(Kind::Texture, kind, &props)?;
        let texture = plugin::texture::texture(&description, &|name| el.resolve(name))?;
        self.take_warnings(&description);
        Ok(texture)
    }
}

impl Reader {
    /// Records the `mesh_attribute` textures in `texture` (itself, or nested in a
    /// checkerboard at any depth) read at `loc` as `usage`, for the shapes of the material
    /// being read to bind. A nested one is read as its parent is: a checkerboard's colour
    /// lookup looks its checks up as colours, its scalar lookup as scalars.
    pub(super) fn note_attribute(
        &mut self,
        texture: &Arc<Texture>,
        usage: AttributeUse,
        loc: &Loc,
    ) {
        self.note_nested(texture, usage, loc, false);
    }

    fn note_nested(
        &mut self,
        texture: &Arc<Texture>,
        usage: AttributeUse,
        loc: &Loc,
        nested: bool,
    ) {
        match &**texture {
            Texture::MeshAttribute(_) => {
                let nested_at = if nested {
                    self.attribute_sites
                        .get(&(Arc::as_ptr(texture) as usize))
                        .cloned()
                } else {
                    None
                };
                self.attribute_uses.push(AttributeUseAt {
                    texture: Arc::clone(texture),
                    usage,
                    loc: loc.clone(),
                    nested_at,
                });
            }
            Texture::Checkerboard(c) => {
                for value in [&c.color0, &c.color1] {
                    if let Textured::Texture(t) = value {
                        self.note_nested(t, usage, loc, true);
                    }
                }
            }
            Texture::Bitmap(_) | Texture::RawConstant(_) => {}
        }
    }

    /// Binds the `mesh_attribute` textures of material `material` to `shape` (a `kind`
    /// shape, the element `el`), which must be a mesh with the attributes, of channels that
    /// suit their uses. A texture is bound to one mesh: a second mesh is an error naming the
    /// first shape.
    pub(super) fn bind_attributes(
        &mut self,
        material: usize,
        shape: &Shape,
        kind: &str,
        el: &El,
    ) -> Read<()> {
        let Some(uses) = self.material_attributes.get(&material).cloned() else {
            return Ok(());
        };
        for u in &uses {
            let Texture::MeshAttribute(m) = &*u.texture else {
                continue;
            };
            let what = match &u.nested_at {
                None => format!("mesh_attribute \"{}\"", m.name),
                Some(at) => format!(
                    "mesh_attribute \"{}\" (at {}, inside this texture)",
                    m.name,
                    el.doc.place(at.file, at.offset, u.loc.file)
                ),
            };
            let Shape::Mesh(mesh) = shape else {
                return Err(u.loc.problem(format!(
                    "{what} is on a \"{kind}\" shape: only meshes (ply, obj, serialized) have \
                     attributes, as in Mitsuba"
                )));
            };
            let key = Arc::as_ptr(&u.texture) as usize;
            if m.is_bound() && !m.is_bound_to(mesh) {
                let first = self
                    .attribute_shapes
                    .get(&key)
                    .map_or_else(String::new, |f| {
                        format!(
                            " (the shape at {})",
                            el.doc.place(f.file, f.offset, u.loc.file)
                        )
                    });
                return Err(u.loc.problem(format!(
                    "{what} is already bound to another mesh{first}, and this shape at {} is a \
                     second one: caustic binds a mesh_attribute to one mesh, so give each shape \
                     its own <bsdf> and <texture>",
                    el.doc.place(el.file(), el.at(), u.loc.file)
                )));
            }
            m.bind(mesh, u.usage)
                .map_err(|e| u.loc.problem(format!("{what}: {e}")))?;
            self.attribute_shapes.entry(key).or_insert_with(|| el.loc());
        }
        Ok(())
    }
}
