//! `<texture>`: Mitsuba's `bitmap` and `checkerboard` textures, with every parameter of
//! both, and the parameters of other plugins that take a constant or a texture.
//!
//! A texture is given inline (`<texture type="bitmap" name="radiance">` inside the object
//! that uses it) or defined in `<scene>` with an `id` and referred to (`<ref name="radiance"
//! id="..."/>`); it is read once however often it is used. A plugin that takes textures reads
//! each such parameter with [`Reader::color_value`] and calls
//! [`check_textures`] with the names that take one, so that a texture on any other parameter
//! is an error at its element.

use super::document::MAX_NESTING;
use super::xml::{El, Loc, Nested, Props, Read, quoted};
use super::{Reader, plugin_type, resolve_file};
use crate::color::Rgb;
use crate::texture::{
    Bitmap, BitmapOptions, Checkerboard, ColorValue, FilterType, Texture, Textured, UvTransform,
    WrapMode,
};
use std::sync::Arc;

/// Mitsuba's texture plugins that caustic reads.
const TEXTURES: &[&str] = &["bitmap", "checkerboard"];

/// Mitsuba's other texture types, and why they are refused.
const UNSUPPORTED: &[(&str, &str)] = &[
    (
        "mesh_attribute",
        "caustic's meshes carry no attributes besides positions, normals and uv",
    ),
    ("volume", "caustic has no volumes"),
    ("srgb", "give the colour as an <rgb>"),
    ("d65", "caustic renders in RGB: give the colour as an <rgb>"),
    (
        "regular",
        "caustic renders in RGB: give the colour as an <rgb>",
    ),
    (
        "irregular",
        "caustic renders in RGB: give the colour as an <rgb>",
    ),
    (
        "blackbody",
        "caustic renders in RGB: give the colour as an <rgb>",
    ),
    ("uniform", "give the value as a <float>"),
];

/// The name a nested texture gives itself: the `name` of the `<ref>` that refers to it, or of
/// the `<texture>` element itself.
fn texture_name<'a>(n: &Nested<'a>) -> Option<&'a str> {
    n.site.attr("name").map(|a| a.value.as_str())
}

/// Fails at the first `<texture>` in `props` (nested or referred to) that has no `name`, or
/// whose name is not one of `names`, the parameters of the plugin that take a texture.
pub(super) fn check_textures(props: &Props, names: &[&str]) -> Read<()> {
    for n in props.nested.iter().filter(|n| n.obj.tag() == "texture") {
        match texture_name(n) {
            None => {
                return Err(n.site.problem(format!(
                    "a <texture> in {} needs a `name`: the parameter it gives{}",
                    props.owner.describe(),
                    takes(names)
                )));
            }
            Some(name) if !names.contains(&name) => {
                return Err(n.site.problem(format!(
                    "`{name}` of {} takes no texture{}",
                    props.owner.describe(),
                    takes(names)
                )));
            }
            Some(_) => {}
        }
    }
    Ok(())
}

/// `; the parameters that take one are `a`, `b`` for messages.
fn takes(names: &[&str]) -> String {
    if names.is_empty() {
        " (none of its parameters takes one: give a constant <rgb> or <float>)".to_string()
    } else {
        format!(" (textures may give {})", quoted(names.iter().copied()))
    }
}

impl Reader {
    /// The colour parameter `name` of `props`: a constant (`<rgb>`, `<float>`, a constant
    /// `<spectrum>`) or a `<texture>` of that name, with where it is given; `None` if absent.
    pub(super) fn color_value(
        &mut self,
        props: &Props,
        name: &'static str,
    ) -> Read<Option<(ColorValue, Loc)>> {
        let constant = props.color(name)?;
        match (self.named_texture(props, name)?, constant) {
            (Some((_, loc)), Some((_, first))) => Err(loc.problem(format!(
                "`{name}` is given twice in {}: as a value (at {}) and as a <texture>",
                props.owner.describe(),
                props.owner.doc.place(first.file, first.offset, loc.file)
            ))),
            (Some((t, loc)), None) => Ok(Some((Textured::Texture(t), loc))),
            (None, Some((c, loc))) => Ok(Some((Textured::Constant(c), loc))),
            (None, None) => Ok(None),
        }
    }

    /// The texture nested in (or referred to from) `props` under `name`, if any.
    fn named_texture(
        &mut self,
        props: &Props,
        name: &'static str,
    ) -> Read<Option<(Arc<Texture>, Loc)>> {
        let mut found = props
            .nested
            .iter()
            .filter(|n| n.obj.tag() == "texture" && texture_name(n) == Some(name));
        let Some(first) = found.next().copied() else {
            return Ok(None);
        };
        if let Some(second) = found.next() {
            return Err(second.site.problem(format!(
                "`{name}` is given twice in {} (first at {})",
                props.owner.describe(),
                second.site.place_of(&first.site)
            )));
        }
        Ok(Some((self.texture(first.obj)?, first.site.loc())))
    }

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
        let result = self.texture_inner(el);
        self.reading.remove(&el.id());
        let texture = Arc::new(result?);
        self.textures.insert(el.id(), Arc::clone(&texture));
        Ok(texture)
    }

    fn texture_inner(&mut self, el: El) -> Read<Texture> {
        let kind = plugin_type(&el, "texture", TEXTURES, UNSUPPORTED)?;
        match kind {
            "bitmap" => {
                let props = Props::read(el, &[])?;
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
                    to_uv: to_uv(&props)?,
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
                    return Err(el.problem(
                        "a \"bitmap\" texture needs its image: <string name=\"filename\" value=\"...\"/>",
                    ));
                };
                let path = resolve_file(&el, filename, &loc)?;
                let bitmap = Bitmap::from_file(&path, &options)
                    .map_err(|e| loc.problem(format!("cannot read the texture: {e}")))?;
                props.finish()?;
                Ok(Texture::Bitmap(bitmap))
            }
            _ => {
                let props = Props::read(el, &["texture"])?;
                check_textures(&props, &["color0", "color1"])?;
                let color = |reader: &mut Self, name, default: f32| -> Read<ColorValue> {
                    Ok(reader
                        .color_value(&props, name)?
                        .map_or(Textured::Constant(Rgb::splat(default)), |(c, _)| c))
                };
                let color0 = color(self, "color0", 0.4)?;
                let color1 = color(self, "color1", 0.2)?;
                let to_uv = to_uv(&props)?;
                props.finish()?;
                Ok(Texture::Checkerboard(Checkerboard::new(
                    color0, color1, to_uv,
                )))
            }
        }
    }
}

/// A texture's `to_uv`, reduced to a 2D affine map as Mitsuba reduces a 4×4 transform.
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
