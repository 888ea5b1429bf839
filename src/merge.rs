//! `caustic merge`: combines parts of a render (`--pass-range`) into the image one run of all
//! their passes gives, with its standard error and error estimate.
//!
//! First every part's header is read (no pixels) and the set is checked: the same format and
//! renderer version, scene digest, settings digest, seed, image size and layers throughout,
//! no two ranges overlapping, no pass missing from 0 to the run's planned count. Any of these
//! is bad input naming the two files concerned (or the missing passes), and nothing is
//! written. Then the parts are read one at a time, in pass order, and folded into one
//! accumulator (Chan's formula, in `f64`), so memory holds one part and the accumulator
//! whatever the number of parts.

use crate::integrator::passes::{AccumulateError, Accumulator};
use crate::io::image::ExrHeader;
use crate::io::part::{PartError, PartHeader, read_part, read_part_header};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Why parts cannot be merged.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// No parts were given.
    #[error("no parts to merge")]
    Empty,
    /// A file is unreadable or not a part.
    #[error(transparent)]
    Part(#[from] PartError),
    /// Two parts belong to different renders.
    #[error("{} and {} {what}", a.display(), b.display())]
    Mismatch {
        /// One part.
        a: PathBuf,
        /// The other.
        b: PathBuf,
        /// How they differ.
        what: String,
    },
    /// Two parts hold some of the same passes.
    #[error("{} (passes {}..{}) and {} (passes {}..{}) overlap", a.display(), ra.start, ra.end, b.display(), rb.start, rb.end)]
    Overlap {
        /// One part.
        a: PathBuf,
        /// Its passes.
        ra: Range<u32>,
        /// The other.
        b: PathBuf,
        /// Its passes.
        rb: Range<u32>,
    },
    /// No part holds these passes.
    #[error("passes {}..{} are missing: {context}", range.start, range.end)]
    Missing {
        /// The missing passes.
        range: Range<u32>,
        /// Between which parts.
        context: String,
    },
    /// The output is one of the parts.
    #[error("{}: the output would overwrite an input part", .0.display())]
    OutputIsInput(PathBuf),
    /// A part's pixels do not fit the others (it changed since its header was read).
    #[error("{}: {source}", path.display())]
    Pixels {
        /// The part.
        path: PathBuf,
        /// What did not fit.
        source: AccumulateError,
    },
}

/// A part, as its header describes it.
#[derive(Clone, Debug)]
pub struct PartInfo {
    /// The file.
    pub path: PathBuf,
    /// What it records.
    pub header: PartHeader,
    /// Its size and channels.
    pub exr: ExrHeader,
}

/// Reads every part's header and checks that together they are passes `0..planned` of one
/// render, with no overlap and nothing missing; returns them in pass order.
pub fn plan(paths: &[PathBuf]) -> Result<Vec<PartInfo>, MergeError> {
    let mut parts = Vec::with_capacity(paths.len());
    for path in paths {
        let (header, exr) = read_part_header(path)?;
        parts.push(PartInfo {
            path: path.clone(),
            header,
            exr,
        });
    }
    let first = parts.first().ok_or(MergeError::Empty)?;
    for other in &parts[1..] {
        let mismatch = |what: String| MergeError::Mismatch {
            a: first.path.clone(),
            b: other.path.clone(),
            what,
        };
        let (h, g) = (&first.header, &other.header);
        if h.version != g.version {
            return Err(mismatch(format!(
                "were rendered by different versions of caustic ({} and {})",
                h.version, g.version
            )));
        }
        if h.scene_digest != g.scene_digest {
            return Err(mismatch(format!(
                "are parts of different scenes ({} and {}: scene digests {} and {})",
                h.scene, g.scene, h.scene_digest, g.scene_digest
            )));
        }
        if h.settings_digest != g.settings_digest {
            return Err(mismatch(format!(
                "were rendered with different settings (settings digests {} and {})",
                h.settings_digest, g.settings_digest
            )));
        }
        if h.seed != g.seed {
            return Err(mismatch(format!(
                "were rendered with different seeds ({} and {})",
                h.seed, g.seed
            )));
        }
        if (first.exr.width, first.exr.height) != (other.exr.width, other.exr.height) {
            return Err(mismatch(format!(
                "differ in size ({}x{} and {}x{})",
                first.exr.width, first.exr.height, other.exr.width, other.exr.height
            )));
        }
        if first.exr.channels != other.exr.channels {
            return Err(mismatch(format!(
                "hold different layers ({} and {})",
                first.exr.channels.join(" "),
                other.exr.channels.join(" ")
            )));
        }
    }
    parts.sort_by_key(|p| (p.header.range.start, p.header.range.end));
    let planned = parts.iter().map(|p| p.header.planned).max().unwrap_or(0);
    let name = |p: &PartInfo| p.path.display().to_string();
    if parts[0].header.range.start > 0 {
        return Err(MergeError::Missing {
            range: 0..parts[0].header.range.start,
            context: format!(
                "the first part, {}, starts at pass {}",
                name(&parts[0]),
                parts[0].header.range.start
            ),
        });
    }
    for pair in parts.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let (ra, rb) = (a.header.range.clone(), b.header.range.clone());
        if rb.start < ra.end {
            return Err(MergeError::Overlap {
                a: a.path.clone(),
                ra,
                b: b.path.clone(),
                rb,
            });
        }
        if rb.start > ra.end {
            return Err(MergeError::Missing {
                range: ra.end..rb.start,
                context: format!(
                    "no part holds them ({} ends at pass {}, {} starts at pass {})",
                    name(a),
                    ra.end,
                    name(b),
                    rb.start
                ),
            });
        }
    }
    let last = parts.last().expect("not empty");
    if last.header.range.end < planned {
        return Err(MergeError::Missing {
            range: last.header.range.end..planned,
            context: format!(
                "the run plans {planned} passes and the last part, {}, ends at pass {}",
                name(last),
                last.header.range.end
            ),
        });
    }
    Ok(parts)
}

/// Refuses an output that is one of the inputs (the same file, by any path).
pub fn check_output(parts: &[PathBuf], output: &Path) -> Result<(), MergeError> {
    let Ok(out) = std::fs::canonicalize(output) else {
        // It does not exist yet, so it is no input.
        return Ok(());
    };
    for part in parts {
        if std::fs::canonicalize(part).is_ok_and(|p| p == out) {
            return Err(MergeError::OutputIsInput(output.to_path_buf()));
        }
    }
    Ok(())
}

/// The merged render: its header (the whole range) and its statistics.
#[derive(Clone, Debug)]
pub struct Merged {
    /// The header of the merged passes.
    pub header: PartHeader,
    /// Their statistics.
    pub accumulator: Accumulator,
}

/// Checks `paths` ([`plan`]) and folds them, one part in memory at a time, into the render of
/// all their passes.
pub fn merge(paths: &[PathBuf]) -> Result<Merged, MergeError> {
    let parts = plan(paths)?;
    let first = &parts[0];
    let mut accumulator: Option<Accumulator> = None;
    for part in &parts {
        let (_, statistics) = read_part(&part.path)?;
        let acc = accumulator.get_or_insert_with(|| {
            let shapes: Vec<(String, usize)> = statistics
                .layers
                .iter()
                .map(|l| (l.name.clone(), l.pixels.channels()))
                .collect();
            Accumulator::new(statistics.mean.width, statistics.mean.height, &shapes)
        });
        acc.combine(&statistics)
            .map_err(|source| MergeError::Pixels {
                path: part.path.clone(),
                source,
            })?;
    }
    let accumulator = accumulator.expect("at least one part");
    let end = parts.last().expect("not empty").header.range.end;
    let header = PartHeader {
        range: 0..end,
        planned: parts.iter().map(|p| p.header.planned).max().unwrap_or(end),
        error_estimate: accumulator.relative_error(None),
        ..first.header.clone()
    };
    Ok(Merged {
        header,
        accumulator,
    })
}
