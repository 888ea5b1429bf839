//! A TOML table as a plugin description ([`crate::plugin::Properties`]): its entries as
//! typed values with where each is, for the constructors the Mitsuba reader calls too.
//! `[materials]`, `[media]`, `[[lights]]` and the textures on their parameters all read their
//! tables through it.
//!
//! A texture is a table with a `type` where a material (or any plugin) takes a value, e.g.
//! `reflectance = { type = "bitmap", filename = "wood.png" }`, or a checkerboard whose checks
//! are textures themselves; it is read by the texture's own constructor
//! ([`crate::plugin::texture::texture`]), so its parameters are Mitsuba 3's
//! (`docs/scene-format.md` lists them), its files found relative to the scene's folder.

use super::fields::{At, Problem, Read, Value, child, describe, element, number, tag};
use crate::color::Rgb;
use crate::plugin::{self, Format, Kind, Properties, Property, Site};
use crate::texture::Texture;
use std::path::Path;
use std::sync::Arc;
use toml::de::{DeTable, DeValue};

impl From<plugin::Problem> for Problem {
    fn from(p: plugin::Problem) -> Self {
        Problem {
            span: p.site.offset..p.site.offset,
            field: p.site.field,
            message: p.message,
        }
    }
}

/// Where `at` is, as a plugin description says it.
pub(super) fn site(at: &At) -> Site {
    Site {
        file: 0,
        offset: at.span.start,
        field: at.field.clone(),
    }
}

/// A TOML value as a plugin property's: numbers (finite), booleans, strings, `[r, g, b]`
/// colours with where each channel is, and tables with a `type`, textures (`depth` deep in
/// other textures, their files in `base`); anything else no parameter takes.
pub(super) fn property(v: &Value, at: &At, base: &Path, depth: usize) -> Read<plugin::Value> {
    Ok(match v.get_ref() {
        DeValue::Table(t) if t.contains_key("type") => {
            plugin::Value::Texture(texture(v, at, base, depth)?)
        }
        DeValue::Float(_) | DeValue::Integer(_) => plugin::Value::Number(number(v, at)?),
        DeValue::Boolean(b) => plugin::Value::Bool(*b),
        DeValue::String(s) => plugin::Value::Str(s.to_string()),
        DeValue::Array(items) if items.len() == 3 => {
            let channel = |i: usize| At {
                field: element(&at.field, i),
                span: items[i].span(),
            };
            let sites = [channel(0), channel(1), channel(2)];
            let mut rgb = [0.0; 3];
            for ((c, item), item_at) in rgb.iter_mut().zip(items.iter()).zip(&sites) {
                *c = number(item, item_at)?;
            }
            plugin::Value::Rgb(
                Rgb::from_array(rgb),
                Some(Box::new(sites.map(|a| site(&a)))),
            )
        }
        _ => plugin::Value::Other,
    })
}

/// One entry of a table a description is made of: its name as written, its value, and where
/// its key and its value are.
pub(super) struct Entry<'a, 'i> {
    pub(super) name: &'a str,
    pub(super) value: &'a Value<'i>,
    pub(super) key_at: At,
    pub(super) at: At,
}

/// The entries of the table `value` at `at` but its `type`, in the file's order (a value that
/// is not a table has none).
pub(super) fn entries<'a, 'i>(value: &'a Value<'i>, at: &At) -> Vec<Entry<'a, 'i>> {
    let DeValue::Table(entries) = value.get_ref() else {
        return Vec::new();
    };
    let mut keys: Vec<_> = entries.iter().collect();
    keys.sort_by_key(|(key, _)| key.span().start);
    keys.into_iter()
        .filter(|(key, _)| key.get_ref() != "type")
        .map(|(key, v)| {
            let name: &str = key.get_ref();
            let key_at = At {
                field: child(&at.field, name),
                span: key.span(),
            };
            let value_at = At {
                field: key_at.field.clone(),
                span: v.span(),
            };
            Entry {
                name,
                value: v,
                key_at,
                at: value_at,
            }
        })
        .collect()
}

/// The `type` of the table `value` at `path`, one of `kinds` (`family` names them in
/// messages), `default` where it has none; with the table's entries.
pub(super) fn type_or<'k, 'a, 'i>(
    value: &'a Value<'i>,
    path: &str,
    (family, kinds): (&str, &[(&'k str, &'k str)]),
    default: &'k str,
) -> Read<(&'k str, &'a DeTable<'i>)> {
    match value.get_ref() {
        DeValue::Table(entries) if !entries.contains_key("type") => Ok((default, entries)),
        _ => tag(value, path, family, kinds),
    }
}

/// An empty description of the `kind` plugin of type `type_name` given at `at`, named `owner`
/// in messages.
pub(super) fn empty((kind, type_name, owner): (Kind, &str, String), at: &At) -> Properties {
    Properties::new(Format::Toml, kind, type_name, owner, site(at))
}

impl Entry<'_, '_> {
    /// Adds this entry to `d` as the property `name` of value `value`.
    pub(super) fn push_as(&self, d: &mut Properties, name: &str, value: plugin::Value) {
        d.push(Property::new(
            name,
            value,
            describe(self.value.get_ref()),
            [site(&self.key_at), site(&self.at), site(&self.at)],
        ));
    }

    /// Adds this entry to `d` under its own name, its value read as [`property`] reads one
    /// (textures `depth` deep, their files in `base`).
    pub(super) fn push(&self, d: &mut Properties, base: &Path, depth: usize) -> Read<()> {
        let value = property(self.value, &self.at, base, depth)?;
        self.push_as(d, self.name, value);
        Ok(())
    }
}

/// The description of the `kind` plugin of type `type_name` that the table `value` at `at`
/// gives (its `type` left out), named `owner` in messages, its textures' files in `base`.
pub(super) fn description(
    value: &Value,
    at: &At,
    header: (Kind, &str, String),
    base: &Path,
    depth: usize,
) -> Read<Properties> {
    let mut d = empty(header, at);
    for e in entries(value, at) {
        e.push(&mut d, base, depth)?;
    }
    Ok(d)
}

/// How deep textures may nest in each other (a checkerboard of checkerboards...).
const MAX_NESTING: usize = 16;

/// The texture the table `value` at `at` describes (`depth` textures deep), its files found
/// in `base`.
pub(super) fn texture(value: &Value, at: &At, base: &Path, depth: usize) -> Read<Arc<Texture>> {
    let kinds: Vec<(&str, &str)> = plugin::texture::types(Format::Toml)
        .map(|name| (name, name))
        .collect();
    let (kind, _) = tag(value, &at.field, "texture", &kinds)?;
    if depth >= MAX_NESTING {
        return Err(at.problem(format!(
            "textures nest more than {MAX_NESTING} deep, the limit for a scene"
        )));
    }
    let header = (Kind::Texture, kind, format!("a {kind} texture"));
    let d = description(value, at, header, base, depth + 1)?;
    let texture = plugin::texture::texture(&d, &|name| Ok(base.join(name)))?;
    Ok(Arc::new(texture))
}
