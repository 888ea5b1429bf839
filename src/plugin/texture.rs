//! The texture plugins by name: each type's parameter table (in its file of `src/texture/`)
//! and the one constructor from a description to a [`Texture`] that both scene formats call
//! (Mitsuba's `<texture>`, TOML's `{ type = "bitmap", ... }` on a material's parameter).
//!
//! The front-end reads what is its own syntax: where a file is (Mitsuba's `<path>` folders
//! and includes, TOML's scene folder: the [`Files`] it passes), the textures nested in a
//! checkerboard (already [`Value::Texture`]s), and, for Mitsuba, which mesh a
//! `mesh_attribute` binds to.

use super::{Format, Formats, Kind, Properties, Read, Value};
use crate::spectrum::SpectrumUse;
use crate::texture::{
    Bitmap, BitmapOptions, Checkerboard, ColorValue, MeshAttribute, RawConstant, Texture, Textured,
    UvTransform, bitmap, checkerboard, mesh_attribute, raw_constant,
};
use std::path::PathBuf;
use std::str::FromStr;

/// The texture types, in the order messages list them, each with its parameter table
/// ([`super::parameters`]) and the formats that read it.
pub const TYPES: &super::Types = &[
    ("bitmap", bitmap::PARAMETERS, Formats::Both),
    ("checkerboard", checkerboard::PARAMETERS, Formats::Both),
    // Bound to the mesh of the material that reads it: Mitsuba's shapes do that.
    (
        "mesh_attribute",
        mesh_attribute::PARAMETERS,
        Formats::Only(Format::Mitsuba),
    ),
    ("rawconstant", raw_constant::PARAMETERS, Formats::Both),
];

/// The names of the types `format` reads, in [`TYPES`]' order.
pub fn types(format: Format) -> impl Iterator<Item = &'static str> {
    super::type_names(TYPES, format)
}

/// The parameter table of texture type `name`, if it is one of [`TYPES`].
pub fn parameters(name: &str) -> Option<&'static str> {
    super::table_of(TYPES, name)
}

/// How the front-end finds a file a scene names: the path, or why there is none.
pub type Files<'a> = &'a dyn Fn(&str) -> Result<PathBuf, String>;

/// The file `name`, given at `at`, found by `files`; where there is none, an error at `at`.
pub fn find(files: Files, name: &str, at: &super::Site) -> Read<PathBuf> {
    files(name).map_err(|m| at.problem(format!("cannot find the file: {m}")))
}

/// The texture a description gives: its parameters checked against its type's table, read,
/// and any left unread an error. Files (a bitmap's image) are found by `files`.
///
/// # Panics
/// If the description's type is not one of [`TYPES`]: the front-end checks that first.
pub fn texture(p: &Properties, files: Files) -> Read<Texture> {
    let table =
        parameters(&p.type_name).unwrap_or_else(|| panic!("{:?} is not a texture", p.type_name));
    debug_assert_eq!(p.kind, Kind::Texture);
    if p.type_name == "bitmap" {
        refuse_runtime_texels(p)?;
    }
    p.check_known(table)?;
    let texture = match p.type_name.as_str() {
        "bitmap" => Texture::Bitmap(bitmap_from(p, files)?),
        "checkerboard" => Texture::Checkerboard(checkerboard_from(p)?),
        "rawconstant" => Texture::RawConstant(raw_constant_from(p)?),
        _ => Texture::MeshAttribute(mesh_attribute_from(p)?),
    };
    p.finish()?;
    Ok(texture)
}

/// Mitsuba's `bitmap` and `data` give texels from Python or C++: no scene file can.
fn refuse_runtime_texels(p: &Properties) -> Read<()> {
    for runtime in ["bitmap", "data"] {
        if let Some(q) = p.get(runtime) {
            return Err(q.element.problem(format!(
                "`{runtime}` gives a bitmap texture its texels from Python or C++ at run time; \
                 in a scene file give `filename`"
            )));
        }
    }
    Ok(())
}

/// `to_uv`, reduced to a 2D affine map as Mitsuba reduces a 4×4 transform (its x–y block and
/// translation); the identity if left out.
fn to_uv(p: &Properties) -> Read<UvTransform> {
    let Some(q) = p.get("to_uv") else {
        return Ok(UvTransform::IDENTITY);
    };
    let Value::Transform(m) = &q.value else {
        return Err(p.wrong(q, super::ByFormat::new("a <transform>", "a transform")));
    };
    let (x, y, z, t) = (
        m.matrix3.x_axis,
        m.matrix3.y_axis,
        m.matrix3.z_axis,
        m.translation,
    );
    Ok(UvTransform::from_matrix4([
        [x.x, y.x, z.x, t.x],
        [x.y, y.y, z.y, t.y],
        [x.z, y.z, z.z, t.z],
        [0.0, 0.0, 0.0, 1.0],
    ]))
}

/// A string option parsed as `T`, its default if left out.
fn option<T: FromStr + Default>(p: &Properties, name: &str) -> Read<T>
where
    T::Err: std::fmt::Display,
{
    match p.string(name)? {
        None => Ok(T::default()),
        Some((s, at)) => s.parse().map_err(|e| at.problem(format!("`{name}`: {e}"))),
    }
}

/// `bitmap`: an image file and how it is looked up.
fn bitmap_from(p: &Properties, files: Files) -> Read<Bitmap> {
    let options = BitmapOptions {
        filter_type: option(p, "filter_type")?,
        wrap_mode: option(p, "wrap_mode")?,
        to_uv: to_uv(p)?,
        raw: p.boolean("raw", false)?,
    };
    if let Some((format, at)) = p.string("format")? {
        match format {
            "auto" | "variant" => {}
            "fp16" => p.warn(
                &at,
                "`format` \"fp16\" is approximated: caustic keeps texels as 32-bit floats (they \
                 differ from half floats by at most 5·10⁻⁴ relative)",
            ),
            other => {
                return Err(at.problem(format!(
                    "`format`: \"{other}\" is not a valid value: must be one of \"auto\", \
                     \"variant\" or \"fp16\""
                )));
            }
        }
    }
    p.boolean("accel", true)?;
    let Some((filename, at)) = p.string("filename")? else {
        let how = p.by_format(super::ByFormat::new(
            "<string name=\"filename\" value=\"...\"/>",
            "filename = \"...\"",
        ));
        return Err(p
            .missing("string", "filename")
            .problem(format!("a \"bitmap\" texture needs its image: {how}")));
    };
    let path = find(files, filename, &at)?;
    Bitmap::from_file(&path, &options)
        .map_err(|e| at.problem(format!("cannot read the texture: {e}")))
}

/// `checkerboard`: two values, each a constant or a texture. Mitsuba bounds a checkerboard's
/// colours as reflectances, but not its plain numbers: a checkerboard of numbers (at least 0
/// here) can drive an index of refraction or `principledthin`'s `diff_trans`, which runs to 2
/// (Mitsuba's test_texturedprincipledthin.xml has one of 0.4 and 1.4).
fn checkerboard_from(p: &Properties) -> Read<Checkerboard> {
    let usage = |name: &str| match p.peek(name) {
        Some(Value::Number(_)) => SpectrumUse::Unbounded,
        _ => SpectrumUse::Reflectance,
    };
    let color0 = p.color("color0", 0.4, usage("color0"))?;
    let color1 = p.color("color1", 0.2, usage("color1"))?;
    // The textures nested in a checkerboard are the front-end's to bind where it is used.
    p.take_texture_uses();
    Ok(Checkerboard::new(color0, color1, to_uv(p)?))
}

/// `rawconstant`: one value or three, used as given (an RGB colour is not checked or
/// converted as a colour would be).
fn raw_constant_from(p: &Properties) -> Read<RawConstant> {
    let Some(q) = p.get("value") else {
        let how = p.by_format(super::ByFormat::new(
            "a <float>, or an <rgb> or <vector> of three",
            "a number, or an array of three",
        ));
        return Err(p.missing("float", "value").problem(format!(
            "a \"rawconstant\" texture needs its `value` ({how})"
        )));
    };
    match &q.value {
        Value::Number(v) => Ok(RawConstant::scalar(*v)),
        Value::Rgb(c, _) => Ok(RawConstant::rgb(*c)),
        Value::Vector(v) => Ok(RawConstant::rgb(*v)),
        _ => Err(q.element.problem(format!(
            "`value` must be {}, found {}",
            p.by_format(super::ByFormat::new(
                "a <float>, an <rgb> or a <vector>",
                "a number or an array of three numbers"
            )),
            q.found
        ))),
    }
}

/// `mesh_attribute`: an attribute of the mesh the front-end binds it to.
fn mesh_attribute_from(p: &Properties) -> Read<MeshAttribute> {
    let Some((name, at)) = p.string("name")? else {
        return Err(p.missing("string", "name").problem(
            "a \"mesh_attribute\" texture needs the attribute's `name` (\"vertex_...\" or \
             \"face_...\")",
        ));
    };
    let scale = p.number("scale")?.map_or(1.0, |(s, _)| s);
    MeshAttribute::new(name, scale).map_err(|e| at.problem(e))
}

/// Whether `texture` is or holds (in a checkerboard) a `mesh_attribute`, which only a BSDF's
/// mesh can bind.
pub fn has_mesh_attribute(texture: &Texture) -> bool {
    match texture {
        Texture::MeshAttribute(_) => true,
        Texture::Checkerboard(c) => [&c.color0, &c.color1]
            .into_iter()
            .any(|v| matches!(v, Textured::Texture(t) if has_mesh_attribute(t))),
        Texture::Bitmap(_) | Texture::RawConstant(_) => false,
    }
}

/// The smallest value a texture takes in any channel (light emitted through one must not be
/// negative).
pub fn min_value(t: &Texture) -> f32 {
    match t {
        Texture::Bitmap(b) => bitmap_min(b),
        Texture::Checkerboard(c) => {
            let min = |v: &ColorValue| match v {
                Textured::Constant(c) => c.min_element(),
                Textured::Texture(t) => min_value(t),
            };
            min(&c.color0).min(min(&c.color1))
        }
        Texture::MeshAttribute(m) => m.mean().min_element().min(0.0),
        Texture::RawConstant(r) => r.value.min_element(),
    }
}

/// The smallest value of any texel's channels (NaN if a texel is NaN, so that a check of
/// `min >= 0` fails on it).
pub fn bitmap_min(b: &Bitmap) -> f32 {
    (0..b.height())
        .flat_map(|y| (0..b.width()).map(move |x| (x, y)))
        .map(|(x, y)| b.texel(x, y).min_element())
        .fold(f32::INFINITY, f32::min)
}
