//! `[media.NAME]`: participating media, each a plugin description
//! ([`crate::plugin::Properties`]) read by the medium's own constructor
//! ([`crate::plugin::medium::medium`], the one the Mitsuba reader calls too), so its
//! parameters are Mitsuba 3's (`sigma_t`, `albedo`, `scale`...), with the phase function
//! named in `phase` (and its `g`). Shapes name them in `interior` and `exterior`, the camera
//! in `medium`.

use super::description::{self, empty};
use super::fields::{At, Read, Table, child};
use super::materials::{named, named_sections};
use crate::medium::grid::{GridVolume, read_vol};
use crate::medium::{Medium, Volume};
use crate::plugin::{self, Kind};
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
        let (kind, _) = description::type_or(value, &path, ("medium", &kinds), "homogeneous")?;
        let at = At {
            field: path.clone(),
            span: value.span(),
        };
        let mut d = empty((Kind::Medium, kind, format!("a {kind} medium")), &at);
        for e in description::entries(value, &at) {
            match (kind, e.name, e.value.get_ref()) {
                // A grid volume: a Mitsuba .vol file, on the box the file gives.
                ("heterogeneous", "sigma_t" | "albedo", DeValue::String(file)) => {
                    let grid = grid_volume(base, file.as_ref(), &e.at)?;
                    e.push_as(&mut d, e.name, plugin::Value::Volume(Arc::new(grid)));
                }
                _ => e.push(&mut d, base, 0)?,
            }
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
    named(&text, media, ("medium", "[media]")).map(Some)
}
