//! The file of a part of a render (`caustic render --pass-range A..B -o part.exr`): an OpenEXR
//! image whose header says which render it belongs to and whose extra layers carry the
//! statistics that `caustic merge` needs to give the image — and the error image — of all the
//! passes.
//!
//! Header attributes (all `caustic.*`):
//!
//! | attribute | type | meaning |
//! |---|---|---|
//! | `caustic.format` | int | this layout's version, [`FORMAT`] |
//! | `caustic.version` | text | the renderer's version |
//! | `caustic.scene` | text | the scene's name or file, for messages only |
//! | `caustic.scene_digest` | text | [`crate::digest::scene_digest`] of the loaded scene |
//! | `caustic.settings_digest` | text | [`crate::digest::settings_digest`] of its settings |
//! | `caustic.seed` | text | the render's seed, in decimal (64 bits do not fit an int) |
//! | `caustic.pass_start` | int | first pass held |
//! | `caustic.pass_end` | int | one past the last pass held |
//! | `caustic.passes_planned` | int | passes of the whole run |
//! | `caustic.error_estimate` | double | the relative error estimate of these passes, if any |
//!
//! Layers beside the beauty image (the mean of the part's passes) and any render layers (their
//! means): `sqdev.R/.G/.B` and `sqdev_luminance.Y`, per pixel the sum of squared deviations of
//! the passes' values from their mean (see [`crate::integrator::passes`]), and
//! `mean_residual.R/.G/.B`, the rest of the mean that single precision leaves out (the mean
//! is `R + mean_residual.R` in double precision), so that merges lose nothing to rounding, and
//! `replicate0.Y`, `replicate1.Y`, … per replicate the mean luminance of the part's passes in
//! it less that of all its passes (the counts follow from the pass range), from which the
//! error estimate comes. Any EXR a render
//! writes carries the header; only parts carry the `sqdev` layers.

use super::image::{Attribute, Attributes, ExrHeader, ImageError, ReadError};
use crate::film::{Layer, LayerPixels};
use crate::integrator::passes::{PassStatistics, REPLICATES, replicate_passes};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Version of the part layout; parts of another version are refused.
pub const FORMAT: i32 = 2;

/// Layer of the per-channel sums of squared deviations.
pub const SQDEV: &str = "sqdev";

/// Layer of the luminance's sum of squared deviations.
pub const SQDEV_LUMINANCE: &str = "sqdev_luminance";

/// Layer of what the single-precision mean leaves out (the low part of a double).
pub const MEAN_RESIDUAL: &str = "mean_residual";

/// Layer of the mean of the passes' radius contrast (when the integrator measures it: see
/// [`crate::integrator::passes::PassImage::radius_contrast`]).
pub const RADIUS_CONTRAST: &str = "radius_contrast";

/// Prefix of the layers of the replicates' mean radius contrast less the part's
/// (`radius_contrast_replicate0`, …).
pub const RADIUS_CONTRAST_REPLICATE: &str = "radius_contrast_replicate";

/// Prefix of the layers of the replicates' mean luminance less the part's (`replicate0`, `replicate1`, …).
pub const REPLICATE: &str = "replicate";

/// What a part's header records.
#[derive(Clone, Debug, PartialEq)]
pub struct PartHeader {
    /// The layout version.
    pub format: i32,
    /// The renderer's version.
    pub version: String,
    /// The scene's name or file (for messages).
    pub scene: String,
    /// Digest of the loaded scene.
    pub scene_digest: String,
    /// Digest of the render settings.
    pub settings_digest: String,
    /// The render's seed.
    pub seed: u64,
    /// The passes held.
    pub range: Range<u32>,
    /// Passes of the whole run.
    pub planned: u32,
    /// Relative error estimate of the passes held.
    pub error_estimate: Option<f64>,
}

const KEYS: [&str; 10] = [
    "caustic.format",
    "caustic.version",
    "caustic.scene",
    "caustic.scene_digest",
    "caustic.settings_digest",
    "caustic.seed",
    "caustic.pass_start",
    "caustic.pass_end",
    "caustic.passes_planned",
    "caustic.error_estimate",
];

impl PartHeader {
    /// The header for passes `range` of a run of `planned` passes of `scene` (named `name`).
    pub fn new(
        name: &str,
        scene: &crate::scene::Scene,
        range: Range<u32>,
        planned: u32,
        error_estimate: Option<f64>,
    ) -> Self {
        Self {
            format: FORMAT,
            version: env!("CARGO_PKG_VERSION").to_string(),
            scene: name.to_string(),
            scene_digest: crate::digest::scene_digest(scene),
            settings_digest: crate::digest::settings_digest(&scene.settings),
            seed: scene.settings.seed,
            range,
            planned,
            error_estimate,
        }
    }

    /// The header as EXR attributes.
    pub fn attributes(&self) -> Attributes {
        let int = |v: u32| Attribute::Int(i32::try_from(v).unwrap_or(i32::MAX));
        let mut out = vec![
            (KEYS[0].to_string(), Attribute::Int(self.format)),
            (KEYS[1].to_string(), Attribute::Text(self.version.clone())),
            (KEYS[2].to_string(), Attribute::Text(self.scene.clone())),
            (
                KEYS[3].to_string(),
                Attribute::Text(self.scene_digest.clone()),
            ),
            (
                KEYS[4].to_string(),
                Attribute::Text(self.settings_digest.clone()),
            ),
            (KEYS[5].to_string(), Attribute::Text(self.seed.to_string())),
            (KEYS[6].to_string(), int(self.range.start)),
            (KEYS[7].to_string(), int(self.range.end)),
            (KEYS[8].to_string(), int(self.planned)),
        ];
        if let Some(e) = self.error_estimate {
            out.push((KEYS[9].to_string(), Attribute::Float(e)));
        }
        out
    }

    /// Reads the header back; the message says what is missing or malformed.
    pub fn from_attributes(attributes: &Attributes) -> Result<Self, String> {
        let get = |key: &str| attributes.iter().find(|(k, _)| k == key).map(|(_, v)| v);
        let text = |key: &str| match get(key) {
            Some(Attribute::Text(t)) => Ok(t.clone()),
            Some(_) => Err(format!("header attribute {key} is not text")),
            None => Err(format!("no header attribute {key}")),
        };
        let int = |key: &str| match get(key) {
            Some(Attribute::Int(i)) if *i >= 0 => Ok(*i as u32),
            Some(_) => Err(format!("header attribute {key} is not a count")),
            None => Err(format!("no header attribute {key}")),
        };
        let format = match get(KEYS[0]) {
            Some(Attribute::Int(f)) => *f,
            _ => {
                return Err(format!(
                    "no header attribute {}: not a caustic render",
                    KEYS[0]
                ));
            }
        };
        if format != FORMAT {
            return Err(format!(
                "part format {format}, but this caustic reads format {FORMAT}"
            ));
        }
        let seed = text(KEYS[5])?;
        let seed = seed
            .parse()
            .map_err(|_| format!("header attribute {} is not a seed: {seed:?}", KEYS[5]))?;
        let (start, end) = (int(KEYS[6])?, int(KEYS[7])?);
        if start >= end {
            return Err(format!("empty pass range {start}..{end} in the header"));
        }
        Ok(Self {
            format,
            version: text(KEYS[1])?,
            scene: text(KEYS[2])?,
            scene_digest: text(KEYS[3])?,
            settings_digest: text(KEYS[4])?,
            seed,
            range: start..end,
            planned: int(KEYS[8])?,
            error_estimate: match get(KEYS[9]) {
                Some(Attribute::Float(e)) => Some(*e),
                _ => None,
            },
        })
    }
}

/// Why a file is not a usable part.
#[derive(Debug, thiserror::Error)]
pub enum PartError {
    /// The file could not be read as OpenEXR.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// It is not a part of a caustic render.
    #[error("{}: not a part of a caustic render: {why}", path.display())]
    NotAPart {
        /// The file.
        path: PathBuf,
        /// What is missing.
        why: String,
    },
}

/// Writes passes' statistics as a part, with `header`, to `path` (an `.exr`), compressed
/// losslessly with ZIP ([`ExrCompression::Zip`](super::image::ExrCompression::Zip)): a part of
/// several passes takes about half the bytes of an uncompressed one (18 against 40 bytes a
/// pixel, measured on `seed-spheres-pbr` at 1920×1080), one pass about an eighth (its squared
/// deviations and residuals are zeros), on the shared folder of a split render as on the disk
/// of a merge; docs/distributed.md has the costs.
pub fn write_part(
    path: &Path,
    header: &PartHeader,
    statistics: &PassStatistics,
) -> Result<(), ImageError> {
    let mut layers = statistics.layers.clone();
    layers.push(Layer {
        name: MEAN_RESIDUAL.into(),
        pixels: LayerPixels::Rgb(statistics.mean_residual.clone()),
    });
    layers.push(Layer {
        name: SQDEV.into(),
        pixels: LayerPixels::Rgb(statistics.sqdev.clone()),
    });
    layers.push(Layer {
        name: SQDEV_LUMINANCE.into(),
        pixels: LayerPixels::Y(statistics.sqdev_luminance.clone()),
    });
    if let Some(contrast) = &statistics.radius_contrast {
        for k in 0..=REPLICATES {
            layers.push(Layer {
                name: match k {
                    0 => RADIUS_CONTRAST.into(),
                    k => format!("{RADIUS_CONTRAST_REPLICATE}{}", k - 1),
                },
                pixels: LayerPixels::Y(contrast.iter().map(|c| c[k]).collect()),
            });
        }
    }
    for r in 0..REPLICATES {
        layers.push(Layer {
            name: format!("{REPLICATE}{r}"),
            pixels: LayerPixels::Y(
                statistics
                    .replicate_deviation
                    .iter()
                    .map(|v| v[r])
                    .collect(),
            ),
        });
    }
    super::image::write_exr(
        &statistics.mean,
        &layers,
        &header.attributes(),
        path,
        super::image::ExrCompression::Zip,
    )
}

/// The error that the file at `path` is not a part, and why.
fn not_a_part_at(path: &Path) -> impl Fn(String) -> PartError + Copy + '_ {
    move |why| PartError::NotAPart {
        path: path.to_path_buf(),
        why,
    }
}

/// Reads a part's header (no pixels) and checks that it holds the statistics layers.
pub fn read_part_header(path: &Path) -> Result<(PartHeader, ExrHeader), PartError> {
    let exr = super::image::read_exr_header(path)?;
    let not_a_part = not_a_part_at(path);
    let header = PartHeader::from_attributes(&exr.attributes).map_err(not_a_part)?;
    for channel in [
        "mean_residual.R",
        "mean_residual.G",
        "mean_residual.B",
        "sqdev.R",
        "sqdev.G",
        "sqdev.B",
        "sqdev_luminance.Y",
    ]
    .into_iter()
    .map(String::from)
    .chain((0..REPLICATES).map(|r| format!("{REPLICATE}{r}.Y")))
    {
        if !exr.channels.contains(&channel) {
            return Err(not_a_part(format!(
                "no channel {channel} (a render writes its pass statistics only with --pass-range)"
            )));
        }
    }
    Ok((header, exr))
}

/// Reads a whole part.
pub fn read_part(path: &Path) -> Result<(PartHeader, PassStatistics), PartError> {
    let file = super::image::read_exr_layers(path)?;
    let not_a_part = not_a_part_at(path);
    let header = PartHeader::from_attributes(&file.attributes).map_err(not_a_part)?;
    let mut mean_residual = None;
    let mut sqdev = None;
    let mut sqdev_luminance = None;
    let mut contrast: [Option<Vec<f32>>; 1 + REPLICATES] = Default::default();
    let mut replicates: [Option<Vec<f32>>; REPLICATES] = Default::default();
    let replicate_index = |name: &str| {
        name.strip_prefix(REPLICATE)
            .and_then(|r| r.parse::<usize>().ok())
            .filter(|&r| r < REPLICATES)
    };
    let contrast_index = |name: &str| match name {
        RADIUS_CONTRAST => Some(0),
        name => name
            .strip_prefix(RADIUS_CONTRAST_REPLICATE)
            .and_then(|r| r.parse::<usize>().ok())
            .filter(|&r| r < REPLICATES)
            .map(|r| r + 1),
    };
    let mut layers = Vec::new();
    for layer in file.layers {
        if let (Some(k), LayerPixels::Y(p)) = (contrast_index(&layer.name), &layer.pixels) {
            contrast[k] = Some(p.clone());
            continue;
        }
        if let (Some(r), LayerPixels::Y(p)) = (replicate_index(&layer.name), &layer.pixels) {
            replicates[r] = Some(p.clone());
            continue;
        }
        match (layer.name.as_str(), layer.pixels) {
            (MEAN_RESIDUAL, LayerPixels::Rgb(p)) => mean_residual = Some(p),
            (SQDEV, LayerPixels::Rgb(p)) => sqdev = Some(p),
            (SQDEV_LUMINANCE, LayerPixels::Y(p)) => sqdev_luminance = Some(p),
            (_, pixels) => layers.push(Layer {
                name: layer.name,
                pixels,
            }),
        }
    }
    let (Some(mean_residual), Some(sqdev), Some(sqdev_luminance)) =
        (mean_residual, sqdev, sqdev_luminance)
    else {
        return Err(not_a_part(
            "no mean_residual, sqdev and sqdev_luminance layers".into(),
        ));
    };
    // The radius contrast is there for integrators that measure it, whole or not at all.
    let radius_contrast = if contrast.iter().all(Option::is_none) {
        None
    } else if let Some(values) = contrast
        .iter()
        .map(|c| c.as_ref().filter(|c| c.len() == sqdev_luminance.len()))
        .collect::<Option<Vec<&Vec<f32>>>>()
    {
        Some(
            (0..sqdev_luminance.len())
                .map(|p| std::array::from_fn(|k| values[k][p]))
                .collect(),
        )
    } else {
        return Err(not_a_part(format!(
            "the {RADIUS_CONTRAST} and {RADIUS_CONTRAST_REPLICATE}N layers come together, of the \
             image's size"
        )));
    };
    let mut replicate_deviation = vec![[0.0f32; REPLICATES]; sqdev_luminance.len()];
    for (r, values) in replicates.into_iter().enumerate() {
        let Some(values) = values else {
            return Err(not_a_part(format!("no {REPLICATE}{r} layer")));
        };
        if values.len() != replicate_deviation.len() {
            return Err(not_a_part(format!(
                "the {REPLICATE}{r} layer has {} values, not {}",
                values.len(),
                replicate_deviation.len()
            )));
        }
        for (out, v) in replicate_deviation.iter_mut().zip(values) {
            out[r] = v;
        }
    }
    Ok((
        header.clone(),
        PassStatistics {
            passes: u64::from(header.range.end - header.range.start),
            mean: file.image,
            mean_residual,
            sqdev,
            sqdev_luminance,
            replicate_passes: replicate_passes(header.range.clone()),
            radius_contrast,
            replicate_deviation,
            layers,
        },
    ))
}
