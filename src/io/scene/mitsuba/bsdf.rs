//! `<bsdf>`: Mitsuba's materials as caustic's. Each `<bsdf>` becomes a plugin description
//! ([`crate::plugin::Properties`]) that the BSDF's own constructor reads
//! ([`crate::plugin::bsdf::material`], the same one the TOML reader calls); the reader here
//! only resolves what is Mitsuba's syntax: nested and referenced `<bsdf>`s, `<texture>`s (a
//! `bumpmap`'s of any name) and the mesh attributes they bind.

use super::plugin_type;
use super::reader::Reader;
use super::xml::{El, Nested, Props, Read};
use crate::color::Rgb;
use crate::material::{Diffuse, Material};
use crate::plugin::{self, Format, Kind};

pub use crate::optics::NAMED_IORS;

/// The BSDF plugins of Mitsuba that caustic does not read, each with the reason its message
/// gives (rather than a mere "unknown type").
const UNSUPPORTED_BSDFS: &[(&str, &str)] = &[
    ("measured", "caustic has no measured materials"),
    ("hair", "caustic has no hair"),
    ("polarizer", "caustic does not trace polarisation"),
    ("retarder", "caustic does not trace polarisation"),
    ("pplastic", "caustic does not trace polarisation"),
    ("circular", "caustic does not trace polarisation"),
];

impl Reader {
    /// A nested `<bsdf>` (or a `<ref>` to one) as a material of its own.
    fn nested_material(&mut self, inner: Nested) -> Read<Material> {
        if inner.site.tag() == "ref" {
            let index = self.bsdf(inner.obj)?;
            Ok(self.materials[index].clone())
        } else {
            self.bsdf_material(inner.obj)
        }
    }

    /// The material index of a `<bsdf>` element, read once however often it is referenced.
    pub(super) fn bsdf(&mut self, el: El) -> Read<usize> {
        if let Some(&index) = self.material_of.get(&el.id()) {
            // A material nested by reference brings its mesh attributes to its parent.
            if let Some(uses) = self.material_attributes.get(&index) {
                self.attribute_uses.extend(uses.iter().cloned());
            }
            return Ok(index);
        }
        let start = self.attribute_uses.len();
        let material = self.bsdf_material(el)?;
        let index = self.materials.len();
        self.materials.push(material);
        self.material_of.insert(el.id(), index);
        if self.attribute_uses.len() > start {
            let uses = self.attribute_uses[start..].to_vec();
            self.material_attributes.insert(index, uses);
        }
        Ok(index)
    }

    /// The material a `<bsdf>` element describes.
    fn bsdf_material(&mut self, el: El) -> Read<Material> {
        self.guarded(el, "<bsdf>s", |r| r.bsdf_material_inner(el))
    }

    /// The material a `<bsdf>` element describes, once [`Self::bsdf_material`] has guarded
    /// against `<ref>` cycles: its properties (textures read) and nested materials, handed to
    /// the BSDF's constructor.
    fn bsdf_material_inner(&mut self, el: El) -> Read<Material> {
        let types: Vec<&str> = plugin::bsdf::types(Format::Mitsuba).collect();
        let kind = plugin_type(&el, "bsdf", &types, UNSUPPORTED_BSDFS)?;
        let nested: &[&str] = match kind {
            "twosided" | "blendbsdf" | "mask" | "normalmap" => &["bsdf"],
            // Mitsuba's bump map takes its height field as a nested texture of any name.
            "bumpmap" => &["bsdf", "texture"],
            _ => &[],
        };
        let props = Props::read(el, nested)?;
        let description = self.description_as(Kind::Bsdf, kind, &props)?;
        let mut materials = Vec::new();
        for inner in props.nested.iter().filter(|n| n.obj.tag() == "bsdf") {
            materials.push(plugin::Nested {
                value: self.nested_material(*inner)?,
                site: inner.site.loc().into(),
                label: "this <bsdf>".to_string(),
            });
        }
        let material = plugin::bsdf::material(&description, materials)?;
        self.take_warnings(&description);
        for u in description.take_texture_uses() {
            self.note_attribute(&u.texture, u.usage, &u.at.into());
        }
        Ok(material)
    }

    /// Mitsuba's default material, diffuse with reflectance 0.5, shared by every shape that
    /// names none and does not emit.
    pub(super) fn default_material(&mut self) -> usize {
        let slot = self.default_material;
        self.default_material = Some(self.diffuse_once(slot, 0.5));
        self.default_material.unwrap()
    }

    /// Mitsuba 3's default material of an emitting shape, diffuse with reflectance 0 (its
    /// `Shape` constructor): an area light without a BSDF reflects nothing.
    pub(super) fn black_material(&mut self) -> usize {
        let slot = self.black_material;
        self.black_material = Some(self.diffuse_once(slot, 0.0));
        self.black_material.unwrap()
    }

    /// The material `slot` holds, or a new diffuse one of the given reflectance.
    fn diffuse_once(&mut self, slot: Option<usize>, reflectance: f32) -> usize {
        slot.unwrap_or_else(|| {
            self.materials
                .push(Material::Diffuse(Diffuse::new(Rgb::splat(reflectance))));
            self.materials.len() - 1
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::plugin::bsdf::types;
    use crate::plugin::{Format, Formats};

    /// The row of `docs/mitsuba.md`'s plugin table for `<bsdf type="kind">`, with the rows it
    /// refers to (`as `conductor`, plus ...`).
    fn row(doc: &str, kind: &str) -> String {
        let line = doc
            .lines()
            .find(|l| l.starts_with(&format!("| `<bsdf>` | `{kind}` |")))
            .unwrap_or_else(|| panic!("no row for {kind}"));
        let parameters = line.split('|').nth(3).unwrap().to_string();
        match parameters.split("as `").nth(1) {
            Some(rest) if !rest.starts_with(kind) => {
                let other = rest.split('`').next().unwrap();
                format!("{parameters}{}", row(doc, other))
            }
            _ => parameters,
        }
    }

    /// `docs/mitsuba.md` names every parameter the constructors read from Mitsuba scenes.
    #[test]
    fn the_mitsuba_docs_name_every_bsdf_parameter() {
        let doc = include_str!("../../../../docs/mitsuba.md");
        for kind in types(Format::Mitsuba) {
            let table = crate::plugin::bsdf::parameters(kind).unwrap();
            let row = row(doc, kind);
            for p in crate::plugin::parameters(table)
                .filter(|p| p.formats != Formats::Only(Format::Toml))
            {
                assert!(
                    row.contains(&format!("`{}`", p.name)),
                    "docs/mitsuba.md does not name `{}` of {kind}",
                    p.name
                );
            }
        }
    }
}
