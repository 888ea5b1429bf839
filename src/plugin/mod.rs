//! Plugin descriptions: what a scene reader makes of one plugin of a scene file (its kind, its
//! type name and its named, typed values, each with where it was written), and what the
//! plugins' constructors read.
//!
//! The scene formats differ in syntax only: a TOML `[materials.NAME]` table and a Mitsuba
//! `<bsdf>` element both become a [`Properties`], and one constructor per plugin reads it
//! (for BSDFs, [`bsdf::material`]). A parameter is declared once, in its plugin's table of
//! [`Parameter`]s, and read once, so it means the same in both formats and a new one works in
//! both. The few places where the formats really differ (defaults TOML had before it followed
//! Mitsuba, TOML's own switches) are the [`Format`] a constructor asks for, and the tables
//! say which parameters are whose.
//!
//! Every value carries its [`Site`] (file, byte offset, field path), so a constructor's error
//! names the file, line and field; unknown parameters (with "did you mean") are found here,
//! once, against the plugin's table.

/// Declares plugins' parameter tables: each Markdown file (a path from `src/plugin/`) as a
/// constant, which is also its documentation, so that the table the docs show and the one
/// unknown parameters are checked against are one ([`parameters`]).
macro_rules! parameter_tables {
    ($($name:ident = $file:literal,)*) => {
        $(
            #[doc = concat!("The parameter table `", $file, "` (a path from `src/plugin/`):\n\n")]
            #[doc = include_str!($file)]
            pub const $name: &str = include_str!($file);
        )*
    };
}

pub mod bsdf;
pub mod fov;
pub mod light;
pub mod medium;
pub mod shape;
pub mod site;
pub mod taken;
pub mod texture;
pub mod transform;

use crate::color::Rgb;
use crate::io::scene::suggest::did_you_mean;
use crate::optics::NAMED_IORS;
use crate::spectrum::ior::Ior;
use crate::spectrum::{Spectrum, SpectrumUse};
use crate::texture::{AttributeUse, ColorValue, ScalarValue, Texture, Textured};
use std::cell::{Cell, RefCell};
use std::sync::Arc;

pub use site::{Problem, Read, Site};

/// The scene format a description was read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// caustic's TOML scenes.
    Toml,
    /// Mitsuba 3 XML scenes.
    Mitsuba,
}

/// What kind of plugin a description is of (its constructors: [`bsdf`]'s, [`medium`]'s,
/// [`texture`]'s, [`light`]'s, [`shape`]'s).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A material: Mitsuba's `<bsdf>`, TOML's `[materials.NAME]`.
    Bsdf,
    /// A participating medium: Mitsuba's `<medium>`, TOML's `[media.NAME]`.
    Medium,
    /// A medium's phase function: Mitsuba's `<phase>`, TOML's `phase = { type = ... }`.
    Phase,
    /// A texture: Mitsuba's `<texture>`, TOML's `{ type = "bitmap", ... }` on a parameter.
    Texture,
    /// A light: Mitsuba's `<emitter>`, TOML's `[[lights]]` (and the area emitter of a shape:
    /// Mitsuba's `<emitter type="area">` in a `<shape>`, TOML's `emission` on a shape).
    Light,
    /// A shape: Mitsuba's `<shape>`, TOML's `[[shapes]]` (its geometry; the material, media
    /// and emitter it is given are the object's, read by the front-end).
    Shape,
}

/// A value as a scene file gave it.
#[derive(Clone, Debug)]
pub enum Value {
    /// A number (TOML's floats and integers, Mitsuba's `<float>` and `<integer>`).
    Number(f32),
    /// A colour: TOML's `[r, g, b]` (with where each channel is) or Mitsuba's `<rgb>`.
    Rgb(Rgb, Option<Box<[Site; 3]>>),
    /// A spectrum, turned into RGB where it is read (how depends on what it describes).
    Spectrum(Spectrum),
    /// A boolean.
    Bool(bool),
    /// A string.
    Str(String),
    /// A texture, read by the front-end.
    Texture(Arc<Texture>),
    /// A volume (a grid or a constant in space), read by the front-end: a medium's
    /// coefficient.
    Volume(Arc<crate::medium::Volume>),
    /// A point or vector (Mitsuba's `<point>` and `<vector>`).
    Vector(crate::geometry::Vec3),
    /// An affine transform (Mitsuba's `<transform>`), as it maps points.
    Transform(glam::Affine3A),
    /// A placement as TOML writes it (a shape's `transform` table): scale, rotation and
    /// translation, composed by the constructor with the shape's own size; with where its
    /// `scale` is (a degenerate placement is reported there).
    Srt(crate::geometry::Srt, Site),
    /// Anything no plugin parameter takes (a table, an array not of three...).
    Other,
}

/// One named value of a description.
#[derive(Debug)]
pub struct Property {
    /// Its name (the parameter's).
    pub name: String,
    /// Its value.
    pub value: Value,
    /// How a message names what was given (`<rgb>`, `the string "x"`).
    pub found: String,
    /// Where its name is (unknown parameters are reported here).
    pub key: Site,
    /// Where the element or entry that gives it is (errors about the parameter as a whole).
    pub element: Site,
    /// Where its value is (errors about the value).
    pub at: Site,
    used: Cell<bool>,
}

impl Property {
    /// A property; `found` says in messages what was given.
    pub fn new(name: impl Into<String>, value: Value, found: String, sites: [Site; 3]) -> Self {
        let [key, element, at] = sites;
        Self {
            name: name.into(),
            value,
            found,
            key,
            element,
            at,
            used: Cell::new(false),
        }
    }
}

/// Which formats a parameter is read in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Formats {
    /// Both.
    Both,
    /// Only the one named: the other refuses it as an unknown parameter.
    Only(Format),
}

/// One row of a plugin's parameter table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Parameter {
    /// The name, as both formats spell it.
    pub name: &'static str,
    /// What it takes (`colour or texture`, `number`...).
    pub kind: &'static str,
    /// Its default (`required` where there is none).
    pub default: &'static str,
    /// Which formats read it: a meaning that starts `TOML only:` or `Mitsuba only:` says.
    pub formats: Formats,
    /// What it means, and what values are valid.
    pub meaning: &'static str,
}

/// The rows of a plugin's parameter table: a Markdown table (`| parameter | takes | default |
/// meaning |`, each name in backquotes) that is also the doc comment of its constructor's
/// table, so the documentation and the list unknown parameters are checked against are one.
///
/// # Panics
/// On a row that is not four cells with a name in backquotes (a test reads every table).
pub fn parameters(table: &'static str) -> impl Iterator<Item = Parameter> {
    table.lines().skip(2).filter(|l| !l.is_empty()).map(|row| {
        let cells: Vec<&'static str> = row.trim_matches('|').split(" | ").map(str::trim).collect();
        let [name, kind, default, meaning] = cells[..] else {
            panic!("a parameter row has four cells: {row}");
        };
        let name = name
            .strip_prefix('`')
            .and_then(|n| n.strip_suffix('`'))
            .unwrap_or_else(|| panic!("a parameter's name is in backquotes: {row}"));
        let formats = if meaning.starts_with("TOML only:") {
            Formats::Only(Format::Toml)
        } else if meaning.starts_with("Mitsuba only:") {
            Formats::Only(Format::Mitsuba)
        } else {
            Formats::Both
        };
        Parameter {
            name,
            kind,
            default,
            formats,
            meaning,
        }
    })
}

/// The plugin types of one kind: each name with its parameter table ([`parameters`]) and the
/// formats that read it.
pub type Types = [(&'static str, &'static str, Formats)];

/// The names of the types of `types` that `format` reads, in their order.
pub fn type_names(types: &'static Types, format: Format) -> impl Iterator<Item = &'static str> {
    types
        .iter()
        .filter(move |(_, _, f)| *f == Formats::Both || *f == Formats::Only(format))
        .map(|&(name, _, _)| name)
}

/// The parameter table of type `name` of `types`, if it is one of them.
pub fn table_of(types: &'static Types, name: &str) -> Option<&'static str> {
    types
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|&(_, t, _)| t)
}

impl<T> ByFormat<T> {
    /// Mitsuba's value and TOML's.
    pub const fn new(mitsuba: T, toml: T) -> Self {
        Self { mitsuba, toml }
    }
}

/// A default that TOML scenes have had since before they followed Mitsuba's (an index of
/// refraction of 1.5 rather than Mitsuba's `"bk7"`): the value for each format.
#[derive(Clone, Copy, Debug)]
pub struct ByFormat<T> {
    /// Mitsuba's.
    pub mitsuba: T,
    /// TOML's.
    pub toml: T,
}

/// A `mesh_attribute` or other texture read on a parameter, and how: the Mitsuba reader binds
/// mesh attributes to the shapes of the material that reads them.
#[derive(Clone, Debug)]
pub struct TextureUse {
    /// The texture.
    pub texture: Arc<Texture>,
    /// Read as a colour or a scalar.
    pub usage: AttributeUse,
    /// Where the parameter is given.
    pub at: Site,
}

/// One plugin's description: its kind and type, where it is, and its named values.
#[derive(Debug)]
pub struct Properties {
    /// The format it was read from.
    pub format: Format,
    /// The kind of plugin.
    pub kind: Kind,
    /// The plugin's type name (`roughplastic`).
    pub type_name: String,
    /// How messages name the plugin (`<bsdf type="diffuse">`, `a diffuse material`).
    pub owner: String,
    /// Where the plugin is (a parameter left out is reported here).
    pub site: Site,
    props: Vec<Property>,
    warnings: RefCell<Vec<(Site, String)>>,
    textures: RefCell<Vec<TextureUse>>,
}

impl Properties {
    /// The description of a `kind` plugin of type `type_name` at `site`, named `owner` in
    /// messages.
    pub fn new(format: Format, kind: Kind, type_name: &str, owner: String, site: Site) -> Self {
        Self {
            format,
            kind,
            type_name: type_name.to_string(),
            owner,
            site,
            props: Vec::new(),
            warnings: RefCell::new(Vec::new()),
            textures: RefCell::new(Vec::new()),
        }
    }

    /// Adds a property (the front-end has checked that no name is given twice).
    pub fn push(&mut self, p: Property) {
        self.props.push(p);
    }

    /// What the constructor approximated, and where, for the front-end to report.
    pub fn take_warnings(&self) -> Vec<(Site, String)> {
        self.warnings.take()
    }

    /// The textures the constructor read, in reading order.
    pub fn take_texture_uses(&self) -> Vec<TextureUse> {
        self.textures.take()
    }

    /// Records that the setting at `site` is approximated, and how.
    pub fn warn(&self, site: &Site, message: impl Into<String>) {
        self.warnings
            .borrow_mut()
            .push((site.clone(), message.into()));
    }

    /// Fails at the first property (in the file's order) that `table` ([`parameters`]) does not
    /// have for this
    /// format: an unknown parameter, with the nearest known name.
    pub fn check_known(&self, table: &'static str) -> Read<()> {
        let known: Vec<&str> = parameters(table)
            .filter(|p| p.formats == Formats::Both || p.formats == Formats::Only(self.format))
            .map(|p| p.name)
            .collect();
        let Some(p) = self
            .props
            .iter()
            .filter(|p| !known.contains(&p.name.as_str()))
            .min_by_key(|p| (p.key.file, p.key.offset))
        else {
            return Ok(());
        };
        let dym = did_you_mean(&p.name, known.iter().copied(), "`");
        let list = quoted(known.iter().copied());
        let takes = if known.is_empty() {
            "takes no parameters".to_string()
        } else {
            format!("takes {list}")
        };
        Err(p.key.problem(match self.format {
            Format::Mitsuba => format!(
                "unknown parameter `{}`{dym} of {}; caustic's subset of it {takes}",
                p.name, self.owner
            ),
            Format::Toml => format!("unknown field `{}`{dym}; {} {takes}", p.name, self.owner),
        }))
    }

    /// Fails at the first property no constructor read (one its table has, but that the
    /// values of others made meaningless).
    pub fn finish(&self) -> Read<()> {
        taken::refuse_untaken(&self.props, &self.owner)
    }

    /// The property `name`, marked as read.
    pub fn get(&self, name: &str) -> Option<&Property> {
        taken::take(&self.props, name)
    }

    /// The value of `name`, if given, without reading it (for a constructor whose reading of
    /// it depends on what was given).
    pub fn peek(&self, name: &str) -> Option<&Value> {
        self.props.iter().find(|p| p.name == name).map(|p| &p.value)
    }

    /// Whether `name` is given (without reading it).
    pub fn has(&self, name: &str) -> bool {
        self.props.iter().any(|p| p.name == name)
    }

    /// Where `name`, left out, would be: at the plugin, under the name the format gives it
    /// (`tag` is the element Mitsuba would write it as).
    pub fn missing(&self, tag: &str, name: &str) -> Site {
        Site {
            field: match self.format {
                Format::Mitsuba => format!("{}/{tag}[@name='{name}']", self.site.field),
                Format::Toml if self.site.field.is_empty() => name.to_string(),
                Format::Toml => format!("{}.{name}", self.site.field),
            },
            ..self.site.clone()
        }
    }

    /// The problem of `p` being of the wrong type; `expected` is what it must be, for each
    /// format.
    pub fn wrong(&self, p: &Property, expected: ByFormat<&str>) -> Problem {
        let expected = self.by_format(expected);
        p.element.problem(match self.format {
            Format::Mitsuba => format!(
                "`{}` of {} must be {expected}, found {}",
                p.name, self.owner, p.found
            ),
            // As TOML's other fields say it (`expected a number, found the string "big"`).
            Format::Toml => format!(
                "`{}` of {}: expected {expected}, found {}",
                p.name, self.owner, p.found
            ),
        })
    }

    /// The value for this description's format.
    pub fn by_format<T>(&self, v: ByFormat<T>) -> T {
        match self.format {
            Format::Mitsuba => v.mitsuba,
            Format::Toml => v.toml,
        }
    }

    /// The values of exactly `N` nested objects: the first one too many is the error `extra`
    /// at it, too few the error `missing` at the plugin.
    pub fn exactly<T, const N: usize>(
        &self,
        nested: Vec<Nested<T>>,
        extra: &str,
        missing: &str,
    ) -> Read<[T; N]> {
        if let Some(n) = nested.get(N) {
            return Err(n.site.problem(extra));
        }
        let values: Vec<T> = nested.into_iter().map(|n| n.value).collect();
        values.try_into().map_err(|_| self.site.problem(missing))
    }

    /// A texture, if given (anything else given is an error).
    pub fn texture(&self, name: &str) -> Read<Option<(Arc<Texture>, Site)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match &p.value {
            Value::Texture(t) => Ok(Some((Arc::clone(t), p.at.clone()))),
            _ => Err(self.wrong(p, ByFormat::new("a <texture>", "a texture"))),
        }
    }

    /// A number, if given.
    pub fn number(&self, name: &str) -> Read<Option<(f32, Site)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match p.value {
            Value::Number(v) => Ok(Some((v, p.at.clone()))),
            _ => Err(self.wrong(p, NUMBER)),
        }
    }

    /// A number, `default` if left out, which must be `rule` (`ok`); with where it is given.
    pub fn number_in(
        &self,
        name: &str,
        default: f32,
        ok: impl FnOnce(f32) -> bool,
        rule: &str,
    ) -> Read<(f32, Option<Site>)> {
        match self.number(name)? {
            None => Ok((default, None)),
            Some((v, at)) => Ok((check(v, &at, ok, rule)?, Some(at))),
        }
    }

    /// A boolean, `default` if left out.
    pub fn boolean(&self, name: &str, default: bool) -> Read<bool> {
        let Some(p) = self.get(name) else {
            return Ok(default);
        };
        match p.value {
            Value::Bool(b) => Ok(b),
            _ => Err(self.wrong(p, ByFormat::new("a <boolean>", "true or false"))),
        }
    }

    /// A string, if given.
    pub fn string(&self, name: &str) -> Read<Option<(&str, Site)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        match &p.value {
            Value::Str(s) => Ok(Some((s.as_str(), p.at.clone()))),
            _ => Err(self.wrong(p, ByFormat::new("a <string>", "a string"))),
        }
    }

    /// A colour that may be a texture, `default` (grey) if left out: a texture, an RGB colour,
    /// a number (grey) or a spectrum (turned into RGB as Mitsuba's RGB variants turn one
    /// describing `usage`). A constant reflectance lies in [0, 1], any other colour is at
    /// least 0.
    pub fn color(&self, name: &str, default: f32, usage: SpectrumUse) -> Read<ColorValue> {
        Ok(self
            .color_given(name, usage)?
            .map_or_else(|| Rgb::splat(default).into(), |(c, _)| c))
    }

    /// A colour as [`Self::color`] reads it, with where it is given; `None` if left out.
    pub fn color_given(&self, name: &str, usage: SpectrumUse) -> Read<Option<(ColorValue, Site)>> {
        let Some(p) = self.get(name) else {
            return Ok(None);
        };
        let (c, channels) = match &p.value {
            Value::Texture(t) => {
                self.textures.borrow_mut().push(TextureUse {
                    texture: Arc::clone(t),
                    usage: AttributeUse::Color,
                    at: p.at.clone(),
                });
                return Ok(Some((Textured::Texture(Arc::clone(t)), p.at.clone())));
            }
            Value::Rgb(c, channels) => (*c, channels.as_deref()),
            Value::Number(v) => (Rgb::splat(*v), None),
            Value::Spectrum(s) => (s.to_rgb(usage), None),
            _ => {
                return Err(self.wrong(
                    p,
                    ByFormat::new(
                        "an <rgb>, a <float> or a <spectrum>",
                        "a colour [r, g, b] or a number",
                    ),
                ));
            }
        };
        let reflectance = usage == SpectrumUse::Reflectance;
        let ok = |v: f32| v.is_finite() && v >= 0.0 && (!reflectance || v <= 1.0);
        if let Some(bad) = c.to_array().into_iter().position(|v| !ok(v)) {
            let rule = if reflectance {
                "lie in [0, 1]"
            } else {
                "be at least 0"
            };
            let at = channels.map_or(&p.at, |sites| &sites[bad]);
            return Err(at.problem(format!(
                "`{name}` must {rule} in every channel, found ({}, {}, {})",
                c.x, c.y, c.z
            )));
        }
        Ok(Some((c.into(), p.at.clone())))
    }

    /// A scalar that may be a texture (looked up as Mitsuba's `eval_1`: a colour texture's
    /// luminance), `default` if left out; with where it is given.
    pub fn scalar(&self, name: &str, default: f32) -> Read<(ScalarValue, Option<Site>)> {
        let Some(p) = self.get(name) else {
            return Ok((default.into(), None));
        };
        match &p.value {
            Value::Texture(t) => {
                if let Texture::RawConstant(r) = &**t
                    && r.channels != 1
                {
                    return Err(p.at.problem(format!(
                        "`{name}` is a scalar, and this \"rawconstant\" has three values: \
                         Mitsuba's eval_1 is not defined for a three-valued one; give a <float>"
                    )));
                }
                self.textures.borrow_mut().push(TextureUse {
                    texture: Arc::clone(t),
                    usage: AttributeUse::Scalar,
                    at: p.at.clone(),
                });
                Ok((Textured::Texture(Arc::clone(t)), Some(p.at.clone())))
            }
            Value::Number(v) => Ok(((*v).into(), Some(p.at.clone()))),
            _ => Err(self.wrong(p, NUMBER)),
        }
    }

    /// A scalar as [`Self::scalar`] reads it whose constant must be `rule` (`ok`); with
    /// whether it switches a part on (given, and a texture or not the number 0).
    pub fn scalar_in(
        &self,
        name: &str,
        default: f32,
        ok: fn(f32) -> bool,
        rule: &str,
    ) -> Read<(ScalarValue, bool)> {
        match self.scalar(name, default)? {
            (Textured::Constant(v), Some(at)) => Ok((check(v, &at, ok, rule)?.into(), v != 0.0)),
            (v @ Textured::Texture(_), _) => Ok((v, true)),
            (v, None) => Ok((v, false)),
        }
    }

    /// A colour as [`Self::color`] reads it that must be a constant (a texture is an error).
    pub fn rgb(&self, name: &str, default: f32, usage: SpectrumUse) -> Read<Rgb> {
        match self.color_given(name, usage)? {
            None => Ok(Rgb::splat(default)),
            Some((Textured::Constant(c), _)) => Ok(c),
            Some((Textured::Texture(_), at)) => Err(at.problem(format!(
                "`{name}` of {} takes a constant colour, not a texture",
                self.owner
            ))),
        }
    }

    /// Mitsuba refuses a rough interface whose interior and exterior indices of refraction are
    /// equal; the error points at the first of the parameters `at` that is given (or where
    /// `int_ior` is missing).
    pub fn check_iors_differ(&self, int_ior: f32, ext_ior: f32, at: &[&str]) -> Read<()> {
        if int_ior != ext_ior {
            return Ok(());
        }
        let site = at
            .iter()
            .find_map(|name| self.props.iter().find(|p| p.name == *name))
            .map_or_else(|| self.missing("float", "int_ior"), |p| p.at.clone());
        Err(site.problem(format!(
            "the interior and exterior indices of refraction must differ (both {int_ior}), as \
             Mitsuba requires"
        )))
    }

    /// An index of refraction: a number greater than 0, or the name of one of Mitsuba's
    /// materials ([`NAMED_IORS`], without regard to case); `default` if left out.
    pub fn ior(&self, name: &str, default: ByFormat<f32>) -> Read<f32> {
        let Some(p) = self.get(name) else {
            return Ok(self.by_format(default));
        };
        match &p.value {
            Value::Number(v) => check(*v, &p.at, |v| v > 0.0, "greater than 0"),
            Value::Str(value) => {
                let lower = value.to_ascii_lowercase();
                NAMED_IORS
                    .iter()
                    .find(|(n, _)| *n == lower)
                    .map(|&(_, v)| v)
                    .ok_or_else(|| {
                        let names = NAMED_IORS.iter().map(|(n, _)| *n);
                        p.at.problem(format!(
                            "unknown material {value:?} for `{name}`{}; Mitsuba names {}, or \
                             give a number",
                            did_you_mean(&lower, names.clone(), "`"),
                            quoted(names)
                        ))
                    })
            }
            _ => Err(self.wrong(
                p,
                ByFormat::new(
                    "a <float> or a <string> naming a material",
                    "a number or the name of a material",
                ),
            )),
        }
    }
}

impl Properties {
    /// An index of refraction that may vary with wavelength ([`Ior`], docs/spectral.md): a
    /// number greater than 0; a string naming a glass ([`crate::spectrum::ior::GLASSES`]) or one
    /// of Mitsuba's materials ([`NAMED_IORS`], a constant), or giving a formula
    /// (`"cauchy: A, B"`, `"sellmeier: B1, B2, B3, C1, C2, C3"`) or a table
    /// (`"400:1.53, 550:1.52, 700:1.51"`); or a Mitsuba `<spectrum>` (nm:index pairs, or one
    /// value). `default` if left out. An RGB render takes [`Ior::rgb_index`].
    pub fn dispersive_ior(&self, name: &str, default: ByFormat<f32>) -> Read<Ior> {
        let Some(p) = self.get(name) else {
            return Ok(Ior::Constant(self.by_format(default)));
        };
        let checked = |ior: Result<Ior, String>| -> Read<Ior> {
            let ior = ior.map_err(|e| p.at.problem(format!("`{name}`: {e}")))?;
            let lowest = ior.min_over_visible();
            if !(lowest > 0.0 && lowest.is_finite()) {
                return Err(p.at.problem(format!(
                    "`{name}` must be greater than 0 over 360-830 nm, found {lowest}"
                )));
            }
            Ok(ior)
        };
        match &p.value {
            Value::Number(v) => check(*v, &p.at, |v| v > 0.0, "greater than 0").map(Ior::Constant),
            Value::Spectrum(s) => checked(Ior::from_spectrum(s)),
            Value::Str(value) => {
                if let Some(parsed) = Ior::parse(value) {
                    return checked(parsed);
                }
                let lower = value.to_ascii_lowercase();
                if let Some(&(_, v)) = NAMED_IORS.iter().find(|(n, _)| *n == lower) {
                    return Ok(Ior::Constant(v));
                }
                let names = NAMED_IORS
                    .iter()
                    .map(|(n, _)| *n)
                    .chain(Ior::glass_names())
                    .collect::<Vec<_>>();
                Err(p.at.problem(format!(
                    "unknown material {value:?} for `{name}`{}; caustic names {}, or give a \
                     number, `cauchy: A, B`, `sellmeier: B1, B2, B3, C1, C2, C3` or \
                     `nm:index` pairs",
                    did_you_mean(&lower, names.iter().copied(), "`"),
                    quoted(names.iter().copied())
                )))
            }
            _ => Err(self.wrong(
                p,
                ByFormat::new(
                    "a <float>, a <spectrum> or a <string> naming a material",
                    "a number or a string naming a material or giving a dispersion formula",
                ),
            )),
        }
    }
}

/// An object nested in a description (a material in a `blendbsdf`), as the front-end read it:
/// the object, where it is given, and how messages name it (`material "leaf"`, `this <bsdf>`).
#[derive(Clone, Debug)]
pub struct Nested<T> {
    /// The object.
    pub value: T,
    /// Where it is given: the nested element or reference, or the name in a list.
    pub site: Site,
    /// How messages name it.
    pub label: String,
}

/// What a number is called in each format.
const NUMBER: ByFormat<&str> = ByFormat::new("a <float>", "a number");

/// A number with where it came from, checked against a rule.
pub fn check(value: f32, at: &Site, ok: impl FnOnce(f32) -> bool, rule: &str) -> Read<f32> {
    if ok(value) {
        Ok(value)
    } else {
        Err(at.problem(format!("must be {rule}, found {value}")))
    }
}

/// Names in backquotes joined by commas, for messages.
pub fn quoted<'k>(items: impl IntoIterator<Item = &'k str>) -> String {
    items
        .into_iter()
        .map(|i| format!("`{i}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl taken::Taken for Property {
    fn entry(&self) -> (&str, &Site, &Cell<bool>) {
        (&self.name, &self.key, &self.used)
    }
}
