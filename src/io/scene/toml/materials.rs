//! `[materials.NAME]`: the classic material and every physically based one. A physically
//! based material becomes a plugin description ([`crate::plugin::Properties`]) read by the
//! BSDF's own constructor ([`crate::plugin::bsdf::material`], the one the Mitsuba reader calls
//! too), so its parameters are Mitsuba 3's, with Mitsuba's names (`docs/scene-format.md` lists
//! them). Materials made of others (`blendbsdf`, `mask`, `twosided`) name them: `bsdfs = ["a",
//! "b"]`, `bsdf = "a"`, in any order in the file; a material that contains itself is an error.

use super::description::{self, empty, property};
use super::fields::{At, Problem, Read, Table, Text, Value, child, describe, list};
use crate::io::scene::suggest::did_you_mean;
use crate::material::Material;
use crate::plugin::{self, Format, Kind, Nested};
use std::collections::HashMap;
use std::path::Path;
use toml::de::DeValue;

/// Most `[materials.NAME]` in a scene.
pub const MAX_MATERIALS: usize = 100_000;

/// The names TOML gives parameters that Mitsuba names otherwise: (type, TOML's name,
/// Mitsuba's). Both are read.
const ALIASES: &[(&str, &str, &str)] = &[("conductor", "reflectance", "specular_reflectance")];

/// The materials, and the index of each by name.
pub(super) fn read_materials<'a>(
    root: &Table<'a, '_>,
    base: &'a Path,
) -> Read<(Vec<Material>, HashMap<&'a str, usize>)> {
    let mut materials = Vec::new();
    let mut index = HashMap::new();
    let entries = named_sections(root, "materials")?;
    let by_name: HashMap<&'a str, &'a Value<'_>> = entries
        .iter()
        .map(|(key, value)| {
            let name: &'a str = key.get_ref();
            (name, *value)
        })
        .collect();
    let mut reader = Materials {
        base,
        by_name,
        done: HashMap::new(),
        reading: Vec::new(),
    };
    for (key, _) in entries {
        let name: &'a str = key.get_ref();
        let material = reader.material(name)?;
        index.insert(name, materials.len());
        materials.push(material);
    }
    Ok((materials, index))
}

/// A `[SECTION.NAME]` table: its name, with where it stands, and its value.
pub(super) type NamedSection<'a, 'i> =
    (&'a toml::Spanned<std::borrow::Cow<'i, str>>, &'a Value<'i>);

/// The `[SECTION.NAME]` tables of `root`'s `section` (`materials`, `media`), in the file's
/// order: none without the section, an error where it is not a table of tables or holds more
/// than the format's limit of them.
pub(super) fn named_sections<'a, 'i>(
    root: &Table<'a, 'i>,
    section: &str,
) -> Read<Vec<NamedSection<'a, 'i>>> {
    let Some(value) = root.get(section) else {
        return Ok(Vec::new());
    };
    let DeValue::Table(entries) = value.get_ref() else {
        return Err(root.at(section).problem(format!(
            "expected a table of named {section} ([{section}.NAME] sections), found {}",
            describe(value.get_ref())
        )));
    };
    let mut entries: Vec<_> = entries.iter().collect();
    entries.sort_by_key(|(key, _)| key.span().start);
    if let Some((key, _)) = entries.get(MAX_MATERIALS) {
        return Err(Problem {
            span: key.span(),
            field: child(section, key.get_ref()),
            message: format!(
                "more than {} {section}, the most a scene may have (the limit of the format)",
                crate::io::grouped(MAX_MATERIALS)
            ),
        });
    }
    Ok(entries)
}

/// Materials being read, each once, in whatever order they refer to each other.
struct Materials<'a, 'i> {
    /// The scene's folder, where textures' files are found.
    base: &'a Path,
    by_name: HashMap<&'a str, &'a Value<'i>>,
    done: HashMap<&'a str, Material>,
    /// The chain of materials being read, to catch one that contains itself.
    reading: Vec<&'a str>,
}

impl<'a, 'i> Materials<'a, 'i> {
    fn material(&mut self, name: &'a str) -> Read<Material> {
        if let Some(m) = self.done.get(name) {
            return Ok(m.clone());
        }
        let value = self.by_name[name];
        let path = child("materials", name);
        self.reading.push(name);
        let material = self.read(value, path)?;
        self.reading.pop();
        self.done.insert(name, material.clone());
        Ok(material)
    }

    /// The material a `bsdf`/`bsdfs` entry at `at` names.
    fn named(&mut self, name: &str, at: &At) -> Read<Material> {
        let Some((&key, _)) = self.by_name.get_key_value(name) else {
            let names = self.by_name.keys().copied();
            return Err(at.problem(format!(
                "no material named {name:?}{}; [materials] defines {}",
                did_you_mean(name, names.clone(), "\""),
                list(sorted(names), "\"")
            )));
        };
        if self.reading.contains(&key) {
            return Err(at.problem(format!(
                "material {name:?} contains itself (through {})",
                self.reading.join(" → ")
            )));
        }
        self.material(key)
    }

    /// The material of the `[materials]` entry `value` at `path` (a classic one unless it names
    /// another `type`), its description read by the BSDF's constructor.
    fn read(&mut self, value: &'a Value<'i>, path: String) -> Read<Material> {
        let kinds: Vec<(&str, &str)> = plugin::bsdf::types(Format::Toml)
            .map(|name| (name, name))
            .collect();
        let (kind, entries) = description::type_or(value, &path, ("material", &kinds), "classic")?;
        let composite = plugin::bsdf::COMPOSITES.contains(&kind);
        let at = At {
            field: path.clone(),
            span: value.span(),
        };
        let mut d = empty((Kind::Bsdf, kind, format!("a {kind} material")), &at);
        for e in description::entries(value, &at) {
            if composite && matches!(e.name, "bsdf" | "bsdfs") {
                continue;
            }
            let name = ALIASES
                .iter()
                .find(|&&(t, toml, _)| t == kind && toml == e.name)
                .map_or(e.name, |&(_, _, mitsuba)| mitsuba);
            if let Some(&(_, toml, mitsuba)) = ALIASES.iter().find(|a| a.0 == kind && a.2 == name)
                && d.has(name)
            {
                return Err(e.at.problem(format!(
                    "`{toml}` (TOML's name) and `{mitsuba}` (Mitsuba's) are one parameter, \
                     given twice: give one of the two"
                )));
            }
            let value = property(e.value, &e.at, self.base, 0)?;
            e.push_as(&mut d, name, value);
        }
        let nested = self.nested(kind, entries, &path, value)?;
        Ok(plugin::bsdf::material(&d, nested)?)
    }

    /// The materials a `kind` material made of others names (none for the others): a
    /// `blendbsdf`'s two `bsdfs`, a `mask`'s `bsdf`, a `twosided`'s `bsdf` (both sides) or
    /// `bsdfs` (front and back).
    fn nested(
        &mut self,
        kind: &str,
        entries: &'a toml::de::DeTable<'i>,
        path: &str,
        table: &Value,
    ) -> Read<Vec<Nested<Material>>> {
        let at = |name: &str| At {
            field: child(path, name),
            span: entries.get(name).map_or(table.span(), |v| v.span()),
        };
        let one = |name: &str, expected: &str| -> Read<(&'a str, At)> {
            let at = at(name);
            match entries.get(name).map(|v| v.get_ref()) {
                Some(DeValue::String(s)) => Ok((s.as_ref(), at)),
                Some(other) => {
                    Err(at.problem(format!("expected a string, found {}", describe(other))))
                }
                None => Err(at.problem(format!("missing field `{name}`; expected {expected}"))),
            }
        };
        let names = match kind {
            "blendbsdf" => self.names(entries.get("bsdfs"), at("bsdfs"), 2..=2)?,
            "mask" => vec![one("bsdf", "the name of the material it masks")?],
            "twosided" => match (entries.get("bsdf"), entries.get("bsdfs")) {
                (Some(_), None) => vec![one("bsdf", "")?],
                (None, Some(v)) => self.names(Some(v), at("bsdfs"), 1..=2)?,
                (Some(_), Some(_)) => {
                    return Err(at("bsdfs").problem(
                        "give either `bsdf` (one material for both sides) or `bsdfs` \
                         (front and back), not both",
                    ));
                }
                (None, None) => {
                    return Err(at("bsdf").problem(
                        "missing field `bsdf`; expected the name of the material for both \
                         sides (or `bsdfs`, front and back)",
                    ));
                }
            },
            _ => Vec::new(),
        };
        names
            .into_iter()
            .map(|(name, at)| {
                Ok(Nested {
                    value: self.named(name, &at)?,
                    site: description::site(&at),
                    label: format!("material {name:?}"),
                })
            })
            .collect()
    }

    /// The array of material names at `at` (`value`, `None` if left out), of a length in
    /// `count`.
    fn names(
        &self,
        value: Option<&'a Value<'i>>,
        at: At,
        count: std::ops::RangeInclusive<usize>,
    ) -> Read<Vec<(&'a str, At)>> {
        let expected = if count.start() == count.end() {
            format!("an array of {} material names", count.start())
        } else {
            format!(
                "an array of {} to {} material names",
                count.start(),
                count.end()
            )
        };
        let Some(value) = value else {
            let name = at.field.rsplit('.').next().unwrap_or_default().to_string();
            return Err(at.problem(format!("missing field `{name}`; expected {expected}")));
        };
        let DeValue::Array(items) = value.get_ref() else {
            return Err(at.problem(format!(
                "expected {expected}, found {}",
                describe(value.get_ref())
            )));
        };
        if !count.contains(&items.len()) {
            return Err(at.problem(format!("expected {expected}, found {}", items.len())));
        }
        items
            .iter()
            .enumerate()
            .map(|(i, item)| {
                let item_at = At {
                    field: format!("{}[{i}]", at.field),
                    span: item.span(),
                };
                match item.get_ref() {
                    DeValue::String(s) => Ok((s.as_ref(), item_at)),
                    other => Err(item_at.problem(format!(
                        "expected a material name, found {}",
                        describe(other)
                    ))),
                }
            })
            .collect()
    }
}

/// Names in order, for messages.
/// The index of the entry of `[{section}]` that the text `name` names (a `what`, such as
/// "material"); an error at it naming the nearest name the section defines.
pub(super) fn named<T: Copy>(
    name: &Text,
    index: &HashMap<&str, T>,
    (what, section): (&str, &str),
) -> Read<T> {
    index.get(name.value).copied().ok_or_else(|| {
        let message = if index.is_empty() {
            format!(
                "no {what} named {:?}: the scene has no {section}",
                name.value
            )
        } else {
            let names = sorted(index.keys().copied());
            format!(
                "no {what} named {:?}{}; {section} defines {}",
                name.value,
                did_you_mean(name.value, names.iter().copied(), "\""),
                list(names.iter().copied(), "\"")
            )
        };
        name.at.problem(message)
    })
}

pub(super) fn sorted<'k>(names: impl Iterator<Item = &'k str>) -> Vec<&'k str> {
    let mut v: Vec<&str> = names.collect();
    v.sort_unstable();
    v
}

#[cfg(test)]
mod tests {
    use super::ALIASES;
    use crate::plugin::bsdf::{COMPOSITES, TYPES, types};
    use crate::plugin::{Format, Formats};
    use std::collections::BTreeSet;

    /// The names between backquotes in `text`, each cut to its leading identifier
    /// (`` `bsdfs = ["a", "b"]` `` is `bsdfs`); numbers and quoted values left out.
    fn names(text: &str) -> BTreeSet<&str> {
        text.split('`')
            .skip(1)
            .step_by(2)
            .filter_map(|t| {
                let end = t
                    .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                    .unwrap_or(t.len());
                let name = &t[..end];
                name.starts_with(|c: char| c.is_ascii_lowercase())
                    .then_some(name)
            })
            .collect()
    }

    /// The parameters TOML reads for a material `kind`, under TOML's names.
    fn toml_parameters(kind: &str) -> BTreeSet<&'static str> {
        let table = crate::plugin::bsdf::parameters(kind).unwrap();
        crate::plugin::parameters(table)
            .filter(|p| p.formats != Formats::Only(Format::Mitsuba))
            .map(|p| {
                ALIASES
                    .iter()
                    .find(|&&(t, _, mitsuba)| t == kind && mitsuba == p.name)
                    .map_or(p.name, |&(_, toml, _)| toml)
            })
            .collect()
    }

    /// `docs/scene-format.md` documents each material's parameters, exactly those its
    /// constructor's table has for TOML: the table of its section (rows marked for another
    /// type only left out), or its row of the table of materials made of others.
    #[test]
    fn the_format_docs_list_every_parameter_of_every_material() {
        let doc = include_str!("../../../../docs/scene-format.md");
        let sections: Vec<&str> = doc.split("\n### ").collect();
        for kind in types(Format::Toml) {
            let documented: BTreeSet<&str> = if COMPOSITES.contains(&kind) {
                let row = doc
                    .lines()
                    .find(|l| l.starts_with(&format!("| `{kind}` |")))
                    .unwrap_or_else(|| panic!("no row for {kind}"));
                names(row.split('|').nth(2).unwrap()).into_iter().collect()
            } else {
                let section = sections
                    .iter()
                    .find(|s| s.lines().next().unwrap().contains(&format!("\"{kind}\"")))
                    .unwrap_or_else(|| panic!("no section for {kind}"));
                let others: Vec<String> = TYPES
                    .iter()
                    .filter(|(n, _, _)| *n != kind)
                    .map(|(n, _, _)| format!("`{n}` only"))
                    .collect();
                section
                    .lines()
                    .filter(|l| l.starts_with("| `"))
                    .filter(|l| !others.iter().any(|o| l.contains(o.as_str())))
                    .flat_map(|l| names(l.split('|').nth(1).unwrap()))
                    .collect()
            };
            assert_eq!(
                documented,
                toml_parameters(kind),
                "docs/scene-format.md, {kind}"
            );
        }
    }
}
