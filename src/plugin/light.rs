//! The light plugins by name: each type's parameter table (`src/light/NAME.md`) and the one
//! constructor from a description to a [`Light`] that both scene formats call (Mitsuba's
//! `<emitter>`, TOML's `[[lights]]`).
//!
//! The formats place a light differently — TOML by `position`, `look_at` and `direction`,
//! Mitsuba by a `to_world` transform (or `position`/`direction`) — and TOML's point light
//! keeps the seed's `energy` and classic colours: the tables say which format reads which.
//! An area emitter ([`area`]) is the radiance of a shape: Mitsuba's `<emitter type="area">`
//! nested in a `<shape>`, TOML's `emission` on a `[[shapes]]` entry.

use super::fov::{FovGiven, x_fov};
use super::texture::{Files, find, has_mesh_attribute, min_value};
use super::transform::{rotation_of, uniform_scale};
use super::{ByFormat, Format, Formats, Kind, Properties, Read, Site, Value};
use crate::color::Rgb;
use crate::geometry::{Frame, Vec3};
use crate::light::{
    ConstantLight, DirectionalLight, EnvironmentLight, Light, PointLight, ProjectorLight,
    SpotLight, SpotTexture, projector_resolution,
};
use crate::spectrum::SpectrumUse;
use crate::texture::{Bitmap, BitmapOptions, ColorValue, Texture, Textured};
use std::path::Path;

parameter_tables! {
    POINT = "../light/point.md",
    SPOT = "../light/spot.md",
    DIRECTIONAL = "../light/directional.md",
    CONSTANT = "../light/constant.md",
    ENVMAP = "../light/envmap.md",
    PROJECTOR = "../light/projector.md",
    AREA = "../light/area.md",
}

/// The light types this constructor builds, in the order messages list them, each with its
/// parameter table ([`super::parameters`]) and the formats that read it.
pub const TYPES: &super::Types = &[
    ("point", POINT, Formats::Both),
    ("spot", SPOT, Formats::Both),
    ("directional", DIRECTIONAL, Formats::Both),
    ("constant", CONSTANT, Formats::Both),
    ("envmap", ENVMAP, Formats::Both),
    ("projector", PROJECTOR, Formats::Both),
];

/// The names of the light types, in [`TYPES`]' order (both formats read them all).
pub fn types() -> impl Iterator<Item = &'static str> {
    TYPES.iter().map(|&(name, _, _)| name)
}

/// The parameter table of light type `name`, if it is one of [`TYPES`].
pub fn parameters(name: &str) -> Option<&'static str> {
    super::table_of(TYPES, name)
}

/// The light a description gives: its parameters checked against its type's table, read,
/// and any left unread an error. Files (an environment map's or a projector's image) are
/// found by `files`.
///
/// # Panics
/// If the description's type is not one of [`TYPES`]: the front-end checks that first.
pub fn light(p: &Properties, files: Files) -> Read<Light> {
    let table =
        parameters(&p.type_name).unwrap_or_else(|| panic!("{:?} is not a light", p.type_name));
    debug_assert_eq!(p.kind, Kind::Light);
    if p.type_name == "envmap" {
        // Mitsuba's `bitmap` and `data` give texels from Python or C++: no scene file can.
        for runtime in ["bitmap", "data"] {
            if let Some(q) = p.get(runtime) {
                return Err(q.element.problem(format!(
                    "`{runtime}` gives an environment map its texels from Python or C++ at run \
                     time; in a scene file give `filename`"
                )));
            }
        }
    }
    p.check_known(table)?;
    let light = match p.type_name.as_str() {
        "point" => point(p)?,
        "spot" => spot(p)?,
        "directional" => directional(p)?,
        "envmap" => envmap(p, files)?,
        "projector" => projector(p, files)?,
        _ => Light::Constant(ConstantLight {
            radiance: emission(p, "radiance", Rgb::ONE)?,
        }),
    };
    p.finish()?;
    Ok(light)
}

/// An emitted colour (radiance, intensity, irradiance): at least 0 in every channel,
/// `default` if left out.
fn emission(p: &Properties, name: &str, default: Rgb) -> Read<Rgb> {
    Ok(match p.color_given(name, SpectrumUse::Emission)? {
        None => default,
        Some((crate::texture::Textured::Constant(c), _)) => c,
        Some((_, at)) => {
            return Err(at.problem(format!(
                "`{name}` of {} takes a colour, not a texture",
                p.owner
            )));
        }
    })
}

/// `point`: Mitsuba's radiant `intensity` at `position` or `to_world`'s origin; TOML's seed
/// light, its flux as `energy` (intensity = energy · colour / 4π) or its `intensity`, with the
/// classic model's colours.
fn point(p: &Properties) -> Read<Light> {
    if p.format == Format::Mitsuba {
        let intensity = emission(p, "intensity", Rgb::ONE)?;
        let position = match (p.vector("position")?, p.to_world()?) {
            (Some(_), Some((_, at))) => {
                return Err(
                    at.problem("give the point light's `position` or its `to_world`, not both")
                );
            }
            (Some((v, _)), None) => v,
            (None, Some((m, _))) => Vec3::from(m.translation),
            (None, None) => Vec3::ZERO,
        };
        return Ok(Light::Point(PointLight {
            position,
            intensity,
            ambient: Rgb::ZERO,
            diffuse: Rgb::ONE,
            specular: Rgb::ONE,
        }));
    }
    let (position, _) = p.required_vector("position")?;
    let color = emission(p, "color", Rgb::ONE)?;
    let intensity = match (p.has("energy"), p.has("intensity")) {
        (true, true) => {
            let q = p.get("intensity").expect("given");
            return Err(q.element.problem(
                "give either `energy` (the seed's flux) or `intensity` (W/sr), not both",
            ));
        }
        (false, true) => emission(p, "intensity", Rgb::ZERO)? * color,
        (_, false) => {
            let Some((energy, at)) = p.number("energy")? else {
                return Err(p.missing("float", "energy").problem(
                    "missing field `energy`; expected a number (the seed's flux), or \
                     `intensity` in W/sr",
                ));
            };
            let energy = super::check(energy, &at, |e| e >= 0.0, "at least 0")?;
            color * (energy / (4.0 * std::f32::consts::PI))
        }
    };
    Ok(Light::Point(PointLight {
        position,
        intensity,
        ambient: emission(p, "ambient", Rgb::ZERO)?,
        diffuse: emission(p, "diffuse", Rgb::ONE)?,
        specular: emission(p, "specular", Rgb::ONE)?,
    }))
}

/// `directional`: `irradiance` travelling along `direction` (Mitsuba: or `to_world`'s +z,
/// not both; its default +z).
fn directional(p: &Properties) -> Read<Light> {
    let irradiance = emission(p, "irradiance", Rgb::ONE)?;
    let direction = match (p.format, p.vector("direction")?, p.to_world()?) {
        (_, Some(_), Some((_, at))) => {
            return Err(
                at.problem("give the directional light's `direction` or its `to_world`, not both")
            );
        }
        (Format::Mitsuba, Some((d, at)), None) => d
            .try_normalize()
            .ok_or_else(|| at.problem("`direction` must not be the zero vector"))?,
        (Format::Toml, Some((d, at)), None) => d.try_normalize().ok_or_else(|| {
            at.problem("must be a non-zero direction (the way the light travels)")
        })?,
        (_, None, Some((m, at))) => Vec3::from(m.matrix3.z_axis)
            .try_normalize()
            .ok_or_else(|| at.problem("`to_world` maps +z to nothing"))?,
        (Format::Toml, None, None) => p.required_vector("direction")?.0,
        // Mitsuba's default: along +z.
        (Format::Mitsuba, None, None) => Vec3::Z,
    };
    Ok(Light::Directional(DirectionalLight {
        direction,
        irradiance,
    }))
}

/// `spot`: `intensity` in a cone of `cutoff_angle` with a full beam of `beam_width`
/// (degrees), at `position` aimed at `look_at` (TOML) or at `to_world`'s origin along its +z
/// (Mitsuba, with an optional projected `texture`: an image, nowhere negative, no mesh
/// attribute).
fn spot(p: &Properties) -> Read<Light> {
    let (position, axis) = if p.format == Format::Toml {
        let (position, _) = p.required_vector("position")?;
        let (target, at) = p.required_vector("look_at")?;
        let Some(axis) = (target - position).try_normalize() else {
            return Err(at.problem("must differ from `position`: the spot would point nowhere"));
        };
        (position, axis)
    } else {
        (Vec3::ZERO, Vec3::Z)
    };
    let intensity = emission(p, "intensity", Rgb::ONE)?;
    let texture = match p.texture("texture") {
        Ok(t) => t,
        Err(_) => {
            let q = p.get("texture").expect("given");
            return Err(q.at.problem(
                "a spot light's `texture` must be a <texture> (an image); a constant colour \
                 belongs in `intensity`",
            ));
        }
    };
    if let Some((t, at)) = &texture {
        check_emitting_texture("a spot light's `texture`", t, at)?;
    }
    let (cutoff_ok, cutoff_rule): (fn(f32) -> bool, _) = match p.format {
        Format::Toml => (
            |a| a > 0.0 && a <= 180.0,
            "between 0 (excluded) and 180 degrees",
        ),
        Format::Mitsuba => (
            |a| a > 0.0 && a < 180.0,
            "strictly between 0 and 180 degrees",
        ),
    };
    let (cutoff, _) = p.number_in("cutoff_angle", 20.0, cutoff_ok, cutoff_rule)?;
    let (beam, _) = match p.format {
        Format::Toml => p.number_in(
            "beam_width",
            cutoff * 0.75,
            |b| b > 0.0 && b <= cutoff,
            "greater than 0 and at most cutoff_angle",
        )?,
        Format::Mitsuba => p.number_in(
            "beam_width",
            cutoff * 0.75,
            |b| (0.0..=cutoff).contains(&b),
            &format!("between 0 and `cutoff_angle` ({cutoff} degrees)"),
        )?,
    };
    let mut light = SpotLight {
        position,
        frame: Frame::from_normal(axis),
        intensity,
        cutoff: cutoff.to_radians(),
        beam_width: beam.to_radians(),
        texture: None,
    };
    if p.format == Format::Mitsuba {
        let (m, at) = p.to_world_or_identity()?;
        if uniform_scale(&m.matrix3).is_none() {
            return Err(at.problem(
                "the spot light's `to_world` must be a rotation, translation and uniform scale \
                 (a shear or unequal scale would distort its cone)",
            ));
        }
        light.position = Vec3::from(m.translation);
        light.frame = Frame::from_normal(Vec3::from(m.matrix3.z_axis).normalize());
        // The texture is laid across the beam by the spot's own local x and y.
        light.texture = texture.map(|(texture, _)| SpotTexture {
            texture,
            x: Vec3::from(m.matrix3.x_axis).normalize(),
            y: Vec3::from(m.matrix3.y_axis).normalize(),
        });
    }
    Ok(Light::Spot(light))
}

/// `envmap`: an equirectangular image (Mitsuba's `filename`, TOML's `file`, found by
/// `files`), decoded as Mitsuba decodes a `bitmap` (8- and 16-bit images from sRGB, EXR and
/// HDR as they are) and nowhere negative, times `scale`, turned by `to_world` (Mitsuba: a
/// rotation) or `rotate` (TOML: Euler angles in degrees, applied z, y, x).
fn envmap(p: &Properties, files: Files) -> Read<Light> {
    let file = p.by_format(ByFormat::new("filename", "file"));
    let Some((name, at)) = p.string(file)? else {
        return Err(match p.format {
            Format::Mitsuba => p.site.problem(
                "an \"envmap\" needs its image: <string name=\"filename\" value=\"...\"/> (an \
                 equirectangular map, e.g. an .exr or .hdr file)",
            ),
            Format::Toml => p.missing("string", "file").problem(
                "missing field `file`; expected the path of an image file (.exr, .hdr, .png, .jpg)",
            ),
        });
    };
    let path = find(files, name, &at)?;
    let (scale, _) = p.number_in("scale", 1.0, |s| s >= 0.0, "at least 0")?;
    let rotation = match p.format {
        Format::Toml => {
            let r = p.vector("rotate")?.map_or(Vec3::ZERO, |(v, _)| v);
            let r = r * (std::f32::consts::PI / 180.0);
            glam::Mat3A::from_quat(glam::Quat::from_euler(glam::EulerRot::ZYX, r.z, r.y, r.x))
        }
        Format::Mitsuba => {
            let (m, at) = p.to_world_or_identity()?;
            rotation_of(&m, &at, "environment map")?
        }
    };
    let mis_compensation = p.boolean("mis_compensation", false)?;
    let bitmap = emitted_image(&path, &at, "environment map")?;
    EnvironmentLight::new(bitmap, scale, rotation, mis_compensation)
        .map(Light::Environment)
        .map_err(|e| at.problem(format!("{}: {e}", path.display())))
}

/// An emitted image (an environment map's, a projector's, a TOML area light's) at `path`,
/// decoded as Mitsuba decodes a `bitmap` (8- and 16-bit images from sRGB, EXR and HDR as they
/// are), nowhere negative; errors at `at`, naming it the `what`.
pub fn emitted_image(path: &Path, at: &Site, what: &str) -> Read<Bitmap> {
    let bitmap = Bitmap::from_file(path, &BitmapOptions::default())
        .map_err(|e| at.problem(format!("cannot read the {what}: {e}")))?;
    let min = super::texture::bitmap_min(&bitmap);
    if min.is_nan() || min < 0.0 {
        return Err(at.problem(format!(
            "the {what} {} holds negative values ({min}); light is not negative",
            path.display()
        )));
    }
    Ok(bitmap)
}

/// The image file `name` (given at `at`, found by `files`) that light is emitted through, as
/// a texture ([`emitted_image`]).
fn emitted_file(files: Files, name: &str, at: &Site, what: &str) -> Read<ColorValue> {
    let path = find(files, name, at)?;
    Ok(Textured::texture(Texture::Bitmap(emitted_image(
        &path, at, what,
    )?)))
}

/// A texture that light is emitted through (a spot's, a projector's, an area light's
/// radiance), which messages name `what`: nowhere negative, and no mesh attribute (caustic
/// binds those to a BSDF's mesh).
fn check_emitting_texture(what: &str, t: &Texture, at: &Site) -> Read<()> {
    if has_mesh_attribute(t) {
        return Err(at.problem(format!(
            "{what} is or holds a \"mesh_attribute\": caustic reads mesh attributes on BSDF \
             parameters only"
        )));
    }
    if min_value(t) < 0.0 {
        return Err(at.problem(format!(
            "{what} must be at least 0 everywhere, and the texture has negative values"
        )));
    }
    Ok(())
}

/// An emitted colour that may be a texture (a projector's irradiance, an area light's
/// radiance): at least 0 everywhere, `default` if left out.
fn textured_emission(p: &Properties, name: &str, default: Rgb) -> Read<ColorValue> {
    match p.color_given(name, SpectrumUse::Emission)? {
        None => Ok(Textured::Constant(default)),
        Some((Textured::Constant(c), _)) => Ok(Textured::Constant(c)),
        Some((Textured::Texture(t), at)) => {
            check_emitting_texture(&format!("`{name}`"), &t, &at)?;
            Ok(Textured::Texture(t))
        }
    }
}

/// `projector`: `irradiance` (Mitsuba: a colour or a texture; TOML: a colour, or an image
/// `file`, not both) times `scale`, projected over a horizontal `fov` from `position` toward
/// `look_at` with `up` (TOML) or from `to_world`'s origin along its +z (Mitsuba, whose field
/// of view is a perspective sensor's: `fov` along `fov_axis`, or `focal_length`, on the
/// image's aspect ratio).
fn projector(p: &Properties, files: Files) -> Read<Light> {
    let irradiance = match p.format {
        Format::Mitsuba => textured_emission(p, "irradiance", Rgb::ONE)?,
        Format::Toml => match (p.string("file")?, p.has("irradiance")) {
            (Some(_), true) => {
                let q = p.get("irradiance").expect("given");
                return Err(q.at.problem(
                    "give either `file` (an image to project) or `irradiance` (a colour), \
                     not both",
                ));
            }
            (Some((name, at)), false) => emitted_file(files, name, &at, "projector's image")?,
            (None, _) => emission(p, "irradiance", Rgb::ONE)?.into(),
        },
    };
    let (scale, _) = p.number_in("scale", 1.0, |s| s >= 0.0, "at least 0")?;
    let (position, frame, fov) = match p.format {
        Format::Toml => {
            let (position, _) = p.required_vector("position")?;
            let frame = look_frame(p, position)?;
            let Some((fov, at)) = p.number("fov")? else {
                return Err(p
                    .missing("float", "fov")
                    .problem("missing field `fov`; expected a number"));
            };
            let fov = super::check(
                fov,
                &at,
                |f| f > 0.0 && f < 180.0,
                "strictly between 0 and 180 degrees",
            )?;
            (position, frame, fov)
        }
        Format::Mitsuba => {
            let (m, at) = p.to_world_or_identity()?;
            let frame = rotation_of(&m, &at, "projector")?;
            let (w, h) = projector_resolution(&irradiance);
            let given = FovGiven {
                fov: p.number("fov")?,
                focal_length: p.string("focal_length")?,
                axis: p.string("fov_axis")?,
                owner: p.site.clone(),
            };
            let fov = x_fov(&given, w as f64 / h as f64)? as f32;
            (Vec3::from(m.translation), frame, fov)
        }
    };
    Ok(Light::Projector(ProjectorLight::new(
        position, frame, irradiance, scale, fov,
    )))
}

/// A frame looking from `position` toward `look_at` with `up` (default +y): columns x (to the
/// left, as Mitsuba's `lookat`), y (up) and z (forward).
fn look_frame(p: &Properties, position: Vec3) -> Read<glam::Mat3A> {
    let (target, at) = p.required_vector("look_at")?;
    let Some(forward) = (target - position).try_normalize() else {
        return Err(at.problem("must differ from `position`: the light would point nowhere"));
    };
    let (up, up_at) = p
        .vector("up")?
        .unwrap_or_else(|| (Vec3::Y, p.missing("point", "up")));
    let Some(left) = up.cross(forward).try_normalize() else {
        return Err(
            up_at.problem("must not be parallel to the direction from `position` to `look_at`")
        );
    };
    Ok(glam::Mat3A::from_cols(left, forward.cross(left), forward))
}

/// The radiance of an area emitter (Mitsuba's `<emitter type="area">` in a shape, TOML's
/// `emission` on one), its parameters checked against [`AREA`]: Mitsuba's `radiance`, a
/// colour or a texture on the shape's uv (1 if left out); TOML's `emission`, a colour or the
/// name of an image file found by `files`. Whether the shape can be sampled by area is the
/// front-end's to check (it has the shape).
pub fn area(p: &Properties, files: Files) -> Read<ColorValue> {
    debug_assert_eq!(p.kind, Kind::Light);
    if let Some(q) = p.get("to_world") {
        return Err(q.element.problem(
            "an area emitter takes no `to_world`: it is placed by the shape it is nested in",
        ));
    }
    p.check_known(AREA)?;
    let radiance = match p.format {
        Format::Mitsuba => textured_emission(p, "radiance", Rgb::ONE)?,
        Format::Toml => match p.peek("emission") {
            Some(Value::Str(_)) => {
                let (name, at) = p.string("emission")?.expect("a string");
                emitted_file(files, name, &at, "emission image")?
            }
            Some(Value::Rgb(..)) => emission(p, "emission", Rgb::ZERO)?.into(),
            _ => {
                let q = p
                    .get("emission")
                    .expect("the front-end describes a given emission");
                return Err(p.wrong(
                    q,
                    ByFormat::new("", "[r, g, b], an array of 3 numbers, or an image file"),
                ));
            }
        },
    };
    p.finish()?;
    Ok(radiance)
}
