//! `<texture>`: Mitsuba's `bitmap` and `checkerboard` as caustic's textures, with every
//! parameter of both, for the parameters of other plugins that take one.
//!
//! A texture is given inline (`<texture type="bitmap" name="reflectance">` inside the object
//! that uses it) or defined in `<scene>` with an `id` and referred to (`<ref
//! name="reflectance" id="..."/>`); it is read once however often it is used. Either way it is
//! a named property of its owner, so a texture on a parameter the plugin does not read as a
//! texture is an error at its element, like any other unexpected property.

use super::document::MAX_NESTING;
use super::xml::{El, Loc, Props, Read, Val};
use super::{Reader, plugin_type, resolve_file};
use crate::color::Rgb;
use crate::spectrum::SpectrumUse;
use crate::texture::{
    Bitmap, BitmapOptions, Checkerboard, ColorValue, FilterType, ScalarValue, Texture, Textured,
    UvTransform, WrapMode,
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
        let result = self.texture_inner(el);
        self.reading.remove(&el.id());
        let texture = Arc::new(result?);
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
            return Ok(Some((Textured::Texture(self.texture(el)?), loc)));
        }
        match props.color_as(name, usage)? {
            None => Ok(None),
            Some((c, loc)) => {
                check_color(c, &loc, name, usage)?;
                Ok(Some((c.into(), loc)))
            }
        }
    }

    /// A scalar parameter that may be a texture (its lookups are Mitsuba's `eval_1`: a colour
    /// texture's luminance), or a `<float>`; with whether it was given at all.
    pub(super) fn scalar_value(
        &mut self,
        props: &Props,
        name: &'static str,
        default: f32,
    ) -> Read<(ScalarValue, Option<Loc>)> {
        if let Some((el, loc)) = props.texture(name) {
            return Ok((Textured::Texture(self.texture(el)?), Some(loc)));
        }
        Ok(match props.float(name)? {
            None => (default.into(), None),
            Some((v, loc)) => (v.into(), Some(loc)),
        })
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
