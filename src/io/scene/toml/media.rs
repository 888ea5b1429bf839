//! `[media.NAME]`: participating media, each a plugin description
//! ([`crate::plugin::Properties`]) read by the medium's own constructor
//! ([`crate::plugin::medium::medium`], the one the Mitsuba reader calls too), so its
//! parameters are Mitsuba 3's (`sigma_t`, `albedo`, `scale`...), with the phase function
//! named in `phase` (and its `g`). Shapes name them in `interior` and `exterior`, the camera
//! in `medium`.

use super::description::{property, site};
use super::fields::{At, Problem, Read, Table, child, describe, list, tag};
use super::materials::{named_sections, sorted};
use crate::io::scene::suggest::did_you_mean;
use crate::medium::grid::{GridVolume, read_vol};
use crate::medium::{Medium, Volume};
use crate::plugin::{self, Format, Kind, Properties, Property};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;
use toml::de::DeValue;

/// The grid volume of the `.vol` file `name` (relative to the scene's folder `base`), given
/// at `at`, placed on the bounding box the file gives.
fn grid_volume(base: &Path, name: &str, at: &At) -> Read<Volume> {
    let path = base.join(name);
    let bytes = std::fs::read(&path)
        .map_err(|e| at.problem(format!("cannot read the volume {}: {e}", path.display())))?;
    let file = read_vol(&bytes).map_err(|e| at.problem(format!("{}: {e}", path.display())))?;
    let grid = GridVolume::new(file, glam::Affine3A::IDENTITY, true)
        .ok_or_else(|| at.problem(format!("{}: the grid's box is flat", path.display())))?;
    Ok(Volume::Grid(Arc::new(grid)))
}

/// The media, and the index of each by name.
pub(super) fn read_media<'a>(
    root: &Table<'a, '_>,
    base: &Path,
) -> Read<(Vec<Medium>, HashMap<&'a str, u32>)> {
    let mut media = Vec::new();
    let mut index = HashMap::new();
    let entries = named_sections(root, "media")?;
    let kinds: Vec<(&str, &str)> = plugin::medium::types().map(|n| (n, n)).collect();
    for (key, value) in entries {
        let name: &'a str = key.get_ref();
        let path = child("media", name);
        let DeValue::Table(fields) = value.get_ref() else {
            return Err(Problem {
                span: value.span(),
                field: path,
                message: format!(
                    "expected a table (a medium), found {}",
                    describe(value.get_ref())
                ),
            });
        };
        let kind = match fields.get("type") {
            Some(_) => tag(value, &path, "medium", &kinds)?,
            None => "homogeneous",
        };
        let mut d = Properties::new(
            Format::Toml,
            Kind::Medium,
            kind,
            format!("a {kind} medium"),
            site(&At {
                field: path.clone(),
                span: value.span(),
            }),
        );
        let mut keys: Vec<_> = fields.iter().collect();
        keys.sort_by_key(|(key, _)| key.span().start);
        for (key, v) in keys {
            let written: &str = key.get_ref();
            if written == "type" {
                continue;
            }
            let key_at = At {
                field: child(&path, written),
                span: key.span(),
            };
            let at = At {
                field: key_at.field.clone(),
                span: v.span(),
            };
            let value = match (kind, written, v.get_ref()) {
                // A grid volume: a Mitsuba .vol file, on the box the file gives.
                ("heterogeneous", "sigma_t" | "albedo", DeValue::String(file)) => {
                    plugin::Value::Volume(Arc::new(grid_volume(base, file, &at)?))
                }
                _ => property(v, &at, base, 0)?,
            };
            d.push(Property::new(
                written,
                value,
                describe(v.get_ref()),
                [site(&key_at), site(&at), site(&at)],
            ));
        }
        index.insert(name, media.len() as u32);
        media.push(plugin::medium::medium(&d, None)?);
    }
    Ok((media, index))
}

/// The medium the field `name` of `t` names (`None` if left out).
pub(super) fn named_medium(t: &Table, name: &str, media: &HashMap<&str, u32>) -> Read<Option<u32>> {
    let Some(text) = t.text(name)? else {
        return Ok(None);
    };
    media.get(text.value).copied().map(Some).ok_or_else(|| {
        let message = if media.is_empty() {
            format!("no medium named {:?}: the scene has no [media]", text.value)
        } else {
            let names = sorted(media.keys().copied());
            format!(
                "no medium named {:?}{}; [media] defines {}",
                text.value,
                did_you_mean(text.value, names.iter().copied(), "\""),
                list(names.iter().copied(), "\"")
            )
        };
        text.at.problem(message)
    })
}
