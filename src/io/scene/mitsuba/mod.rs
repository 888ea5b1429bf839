//! Mitsuba 3 scene files (`.xml`), for the subset documented in `docs/mitsuba.md`.
//!
//! The reader turns a Mitsuba scene into a physically based [`Scene`] (the `PhotonMapping`
//! integrator) whose materials, lights, shapes and camera mean what they mean in Mitsuba, so
//! that both renderers draw the same picture. Anything outside the subset (an unknown element,
//! plugin type or parameter) is an error at its line and column, never silently dropped; each
//! error names the element by its XML path (`scene/shape[2]/bsdf/float[@name='int_ior']`).
//!
//! It reads in two passes, as Mitsuba does: the first substitutes `<default>` parameters into
//! the attributes that follow them and indexes every `id`; the second reads the objects, so a
//! `<ref>` may name an object defined later in the file.

mod bsdf;
mod description;
mod document;
mod emitter;
mod integrator;
mod legacy;
mod medium;
mod reader;
mod scene;
mod sensor;
mod shape;
mod texture;
mod transform;
mod xml;

pub use crate::plugin::fov::{horizontal_fov, vertical_fov};
pub use bsdf::NAMED_IORS;
pub use integrator::{UNBOUNDED_DEPTH, depths};
pub use sensor::rounded_sample_count;

use super::{LoadOptions, Loaded, SceneError, Warning};
use crate::io::scene::suggest::did_you_mean;
use crate::scene::Scene;
use document::Doc;
use reader::Reader;
use std::path::Path;
use xml::{El, Loc, Nested, Props, Read, quoted};

/// Parses a Mitsuba 3 scene whose text is `text`; `file` names the file in errors, and the
/// files it names are found relative to its folder. Warnings (settings approximated) are
/// printed to standard error; [`parse_with`] returns them instead.
pub fn parse(text: &str, file: &Path) -> Result<Scene, SceneError> {
    let loaded = parse_with(text.to_string(), file, &LoadOptions::default())?;
    for w in &loaded.warnings {
        eprintln!("warning: {w}");
    }
    Ok(loaded.scene)
}

/// Parses a Mitsuba 3 scene with the command line's `-D` parameters of `options`, and returns
/// it with the warnings about what it approximates.
pub fn parse_with(text: String, file: &Path, options: &LoadOptions) -> Result<Loaded, SceneError> {
    let mut doc = Doc::load(file, text, &options.defines)?;
    // A Mitsuba 0.x file is first rewritten into the Mitsuba 3 vocabulary, as 0.6 meant it.
    let legacy_warnings = legacy::upgrade(&mut doc).map_err(|p| doc.error(p))?;
    let mut reader = Reader::new(legacy_warnings);
    let scene = reader.scene(doc.root_el()).map_err(|p| doc.error(p))?;
    if doc.files.iter().any(|f| f.legacy) {
        // The upgrade's warnings and the readers', in document order.
        reader
            .warnings
            .sort_by_key(|(loc, _)| (loc.file, loc.offset));
    }
    let mut warnings: Vec<Warning> = doc
        .unused_defines
        .iter()
        .map(|name| {
            Warning::from(SceneError::at_offset(
                file,
                "",
                0,
                "-",
                format!("-D {name}=... is given, but the scene has no ${name}"),
            ))
        })
        .collect();
    warnings.extend(
        reader
            .warnings
            .into_iter()
            .map(|(loc, message)| Warning::from(doc.error(loc.problem(message)))),
    );
    Ok(Loaded { scene, warnings })
}

/// The file `name` (given at `loc`) written in `el`'s file, found as Mitsuba finds it: an
/// absolute path, or relative to the file's `<path>` folders (the latest first), its own
/// folder, and those of the files that include it. Every file a scene names is found through
/// this (meshes, textures, spectra), so that search paths and includes mean the same for all.
fn resolve_file(el: &El, name: &str, loc: &Loc) -> Read<std::path::PathBuf> {
    el.resolve(name)
        .map_err(|m| loc.problem(format!("cannot find the file: {m}")))
}

/// A number with where it came from, checked against a rule.
fn check(value: f32, loc: &Loc, ok: impl FnOnce(f32) -> bool, rule: &str) -> Read<f32> {
    if ok(value) {
        Ok(value)
    } else {
        Err(loc.problem(format!("must be {rule}, found {value}")))
    }
}

/// The plugin `type` of an object element, which must be one of `supported`; `unsupported`
/// lists Mitsuba's other types with the reason each is left out.
fn plugin_type<'a>(
    el: &El<'a>,
    family: &str,
    supported: &[&str],
    unsupported: &[(&str, &str)],
) -> Read<&'a str> {
    el.check_attrs(&["type", "id", "name"], &["type"])?;
    let attr = el.required("type")?;
    let name = attr.value.as_str();
    if supported.contains(&name) {
        return Ok(name);
    }
    let list = quoted(supported.iter().copied());
    let message = match unsupported.iter().find(|(n, _)| *n == name) {
        Some((_, why)) => {
            format!("the {family} type \"{name}\" is not supported: {why} (supported: {list})")
        }
        None => format!(
            "unknown {family} type \"{name}\"{}; caustic supports {list}",
            did_you_mean(name, supported.iter().copied(), "`")
        ),
    };
    Err(el.attr_problem(attr, message))
}

/// The single nested object of a kind, if any; an error at the second.
fn at_most_one<'a>(props: &Props<'a>, tag: &str, what: &str) -> Read<Option<Nested<'a>>> {
    let mut found = props.nested.iter().filter(|n| n.obj.tag() == tag);
    let first = found.next().copied();
    if let Some(second) = found.next() {
        return Err(second.site.problem(format!(
            "{} has more than one <{tag}>: {what}",
            props.owner.describe()
        )));
    }
    Ok(first)
}
