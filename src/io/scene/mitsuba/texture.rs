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

use super::document::MAX_NESTING;
use super::reader::{AttributeUseAt, Reader};
use super::xml::{El, Loc, Props, Read, Val};
use super::{plugin_type, resolve_file};
use crate::color::Rgb;
use crate::geometry::shape::Shape;
use crate::spectrum::SpectrumUse;
use crate::texture::{
    AttributeUse, Bitmap, BitmapOptions, Checkerboard, ColorValue, FilterType, MeshAttribute,
    RawConstant, Texture, Textured, UvTransform, WrapMode,
};
use std::sync::Arc;

/// Mitsuba's texture plugins that caustic reads.
const TEXTURES: &[&str] = &["bitmap", "checkerboard", "mesh_attribute", "rawconstant"];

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
        if !self.reading.insert(el.id()) {
            return Err(el.problem("this <texture> refers to itself through <ref>s"));
        }
        if self.reading.len() > MAX_NESTING {
            self.reading.remove(&el.id());
            return Err(el.problem(format!(
                "objects nest more than {MAX_NESTING} deep through <ref>s, the limit for a scene"
            )));
        }
        // The mesh attributes nested in this texture are found again by walking it wherever it
        // is used (`note_attribute`), so that every use binds them, the first and the rest.
        let uses = self.attribute_uses.len();
        let result = self.texture_inner(el);
        self.attribute_uses.truncate(uses);
        self.reading.remove(&el.id());
        let texture = Arc::new(result?);
        if matches!(&*texture, Texture::MeshAttribute(_)) {
            self.attribute_sites
                .insert(Arc::as_ptr(&texture) as usize, el.loc());
        }
        self.textures.insert(el.id(), Arc::clone(&texture));
        Ok(texture)
    }

    fn texture_inner(&mut self, el: El) -> Read<Texture> {
        let kind = plugin_type(&el, "texture", TEXTURES, UNSUPPORTED)?;
        let props = Props::read(el, &[])?;
        let to_uv = to_uv(&props)?;
        let texture = match kind {
            "bitmap" => {
                for runtime in ["bitmap", "data"] {
                    if let Some(p) = props.value(runtime) {
                        return Err(p.el.problem(format!(
                            "`{runtime}` gives a bitmap texture its texels from Python or C++ at \
                             run time; in a scene file give `filename`"
                        )));
                    }
                }
                let options = BitmapOptions {
                    filter_type: match props.string("filter_type")? {
                        None => FilterType::default(),
                        Some((s, loc)) => s
                            .parse()
                            .map_err(|e| loc.problem(format!("`filter_type`: {e}")))?,
                    },
                    wrap_mode: match props.string("wrap_mode")? {
                        None => WrapMode::default(),
                        Some((s, loc)) => s
                            .parse()
                            .map_err(|e| loc.problem(format!("`wrap_mode`: {e}")))?,
                    },
                    to_uv,
                    raw: props.boolean("raw")?.is_some_and(|(b, _)| b),
                };
                if let Some((format, loc)) = props.string("format")? {
                    match format {
                        "auto" | "variant" => {}
                        "fp16" => self.warn(
                            &loc,
                            "`format` \"fp16\" is approximated: caustic keeps texels as 32-bit \
                             floats (they differ from half floats by at most 5·10⁻⁴ relative)",
                        ),
                        other => {
                            return Err(loc.problem(format!(
                                "`format`: \"{other}\" is not a valid value: must be one of \
                                 \"auto\", \"variant\" or \"fp16\""
                            )));
                        }
                    }
                }
                // Hardware texture units (CUDA) only: no effect on the CPU.
                props.boolean("accel")?;
                let Some((filename, loc)) = props.string("filename")? else {
                    return Err(props.missing("string", "filename").problem(
                        "a \"bitmap\" texture needs its image: <string name=\"filename\" \
                         value=\"...\"/>",
                    ));
                };
                let path = resolve_file(&el, filename, &loc)?;
                let bitmap = Bitmap::from_file(&path, &options)
                    .map_err(|e| loc.problem(format!("cannot read the texture: {e}")))?;
                Texture::Bitmap(bitmap)
            }
            "mesh_attribute" => {
                let Some((name, loc)) = props.string("name")? else {
                    return Err(props.missing("string", "name").problem(
                        "a \"mesh_attribute\" texture needs the attribute's `name` \
                         (\"vertex_...\" or \"face_...\")",
                    ));
                };
                let scale = props.float("scale")?.map_or(1.0, |(s, _)| s);
                Texture::MeshAttribute(MeshAttribute::new(name, scale).map_err(|e| loc.problem(e))?)
            }
            "rawconstant" => {
                let Some(p) = props.value("value") else {
                    return Err(props.missing("float", "value").problem(
                        "a \"rawconstant\" texture needs its `value` (a <float>, or an <rgb> or \
                         <vector> of three)",
                    ));
                };
                use super::xml::Val;
                // Used raw: an <rgb> is not checked or converted as a colour would be.
                let raw = match &p.val {
                    Val::Float(v) => RawConstant::scalar(*v),
                    Val::Integer(i) => RawConstant::scalar(*i as f32),
                    Val::Rgb(c) => RawConstant::rgb(*c),
                    Val::Point(v) | Val::Vector(v) => RawConstant::rgb(*v),
                    other => {
                        return Err(p.el.problem(format!(
                            "`value` must be a <float>, an <rgb> or a <vector>, found {}",
                            other.kind()
                        )));
                    }
                };
                Texture::RawConstant(raw)
            }
            _ => {
                // Mitsuba bounds a checkerboard's colours as reflectances, but not its plain
                // numbers: a checkerboard of `<float>`s (at least 0 here) can drive an index of
                // refraction or `principledthin`'s `diff_trans`, which runs to 2 (Mitsuba's
                // test_texturedprincipledthin.xml has one of 0.4 and 1.4).
                let usage = |name: &'static str| match props.value(name).map(|p| &p.val) {
                    Some(Val::Float(_) | Val::Integer(_)) => SpectrumUse::Unbounded,
                    _ => SpectrumUse::Reflectance,
                };
                let color0 = self.color_value(&props, "color0", 0.4, usage("color0"))?;
                let color1 = self.color_value(&props, "color1", 0.2, usage("color1"))?;
                Texture::Checkerboard(Checkerboard::new(color0, color1, to_uv))
            }
        };
        props.finish()?;
        Ok(texture)
    }

    /// A colour parameter that may be a texture (Mitsuba's `props.texture(name)`): a
    /// `<texture>`, or a constant (`<rgb>`, `<float>`, `<spectrum>`, converted for `usage`),
    /// `default` (grey) when left out. A constant reflectance must lie in [0, 1].
    pub(super) fn color_value(
        &mut self,
        props: &Props,
        name: &'static str,
        default: f32,
        usage: SpectrumUse,
    ) -> Read<ColorValue> {
        Ok(self
            .color_param(props, name, usage)?
            .map_or_else(|| Rgb::splat(default).into(), |(c, _)| c))
    }

    /// A colour parameter that may be a texture, with where it is given; `None` if absent. A
    /// constant is checked as [`Reader::color_value`] checks it.
    pub(super) fn color_param(
        &mut self,
        props: &Props,
        name: &'static str,
        usage: SpectrumUse,
    ) -> Read<Option<(ColorValue, Loc)>> {
        if let Some((el, loc)) = props.texture(name) {
            let texture = self.texture(el)?;
            self.note_attribute(&texture, AttributeUse::Color, &loc);
            return Ok(Some((Textured::Texture(texture), loc)));
        }
        match props.color_as(name, usage)? {
            None => Ok(None),
            Some((c, loc)) => {
                check_color(c, &loc, name, usage)?;
                Ok(Some((c.into(), loc)))
            }
        }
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

/// Whether `texture` is or holds a `mesh_attribute`, which only a BSDF parameter binds.
pub(super) fn has_mesh_attribute(texture: &Texture) -> bool {
    match texture {
        Texture::MeshAttribute(_) => true,
        Texture::Checkerboard(c) => [&c.color0, &c.color1]
            .into_iter()
            .any(|v| matches!(v, Textured::Texture(t) if has_mesh_attribute(t))),
        Texture::Bitmap(_) | Texture::RawConstant(_) => false,
    }
}

/// A constant colour's range: reflectances in [0, 1] (as Mitsuba requires of non-emitter RGB
/// values), other quantities at least 0.
fn check_color(c: Rgb, loc: &Loc, name: &str, usage: SpectrumUse) -> Read<()> {
    let ok = match usage {
        SpectrumUse::Reflectance => c.min_element() >= 0.0 && c.max_element() <= 1.0,
        _ => c.min_element() >= 0.0,
    };
    if !ok || !c.is_finite() {
        let rule = match usage {
            SpectrumUse::Reflectance => "lie in [0, 1]",
            _ => "be at least 0",
        };
        return Err(loc.problem(format!(
            "`{name}` must {rule} in every channel, found ({}, {}, {})",
            c.x, c.y, c.z
        )));
    }
    Ok(())
}

/// A texture's `to_uv`, reduced to a 2D affine map as Mitsuba reduces a 4×4 transform: its
/// x–y block and translation.
fn to_uv(props: &Props) -> Read<UvTransform> {
    Ok(match props.transform("to_uv")? {
        None => UvTransform::IDENTITY,
        Some((m, _)) => {
            let (x, y, z, t) = (
                m.matrix3.x_axis,
                m.matrix3.y_axis,
                m.matrix3.z_axis,
                m.translation,
            );
            UvTransform::from_matrix4([
                [x.x, y.x, z.x, t.x],
                [x.y, y.y, z.y, t.y],
                [x.z, y.z, z.z, t.z],
                [0.0, 0.0, 0.0, 1.0],
            ])
        }
    })
}
