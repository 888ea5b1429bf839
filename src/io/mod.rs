//! Files in and out: one room per kind of file, so that a reader is found by what it reads.
//!
//! - [`scene`]: scene formats (Mitsuba 3 XML, caustic's TOML; room for pbrt), the located
//!   [`scene::SceneError`] and [`scene::load_scene`], which picks a reader by extension.
//! - [`mesh`]: mesh formats (Wavefront OBJ, PLY, Mitsuba's serialized), read by both scene
//!   readers.
//! - [`image`]: image formats (PNG, PFM, OpenEXR with layers), written by renders and read as
//!   textures.
//! - [`part`]: a render part, the EXR file one machine's passes leave for `caustic merge`.
//! - [`output`]: protecting a render's inputs from its outputs.
//! - [`tev`]: the network client of the tev image viewer.
//!
//! The rooms stay under `io/` rather than at the library root: the root is already many flat
//! modules, and what they share is small and here (reading a file up to a size limit). This
//! module imports none of its children, and they may import it, so the tree of rooms has no
//! circle (`tests/architecture.rs` checks every file of the crate).

pub mod exr_layer;
pub mod image;
pub mod mesh;
pub mod output;
pub mod part;
pub mod scene;
pub mod tev;

use std::io::Read;
use std::path::Path;

/// Why [`read_limited`] returned no bytes.
#[derive(Debug, thiserror::Error)]
pub enum ReadLimitedError {
    /// The file could not be read.
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// The file holds more than the limit.
    #[error("the file is larger than {} ({limit} bytes), the most this format allows", human_bytes(*limit))]
    TooLarge {
        /// The limit, in bytes.
        limit: u64,
    },
}

/// The contents of `path`, if it holds at most `limit` bytes. Reads at most `limit + 1` bytes
/// whatever the file claims to be, so that special files (`/dev/zero`) and files that grow
/// while being read are refused too.
pub fn read_limited(path: &Path, limit: u64) -> Result<Vec<u8>, ReadLimitedError> {
    let file = std::fs::File::open(path)?;
    let claimed = file.metadata().map(|m| m.len()).unwrap_or(0);
    if claimed > limit {
        return Err(ReadLimitedError::TooLarge { limit });
    }
    let mut bytes = Vec::with_capacity(claimed as usize);
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(ReadLimitedError::TooLarge { limit });
    }
    Ok(bytes)
}

/// A byte count as a person reads it: `64 MiB`, `1.5 GiB`, `512 bytes`.
pub fn human_bytes(bytes: u64) -> String {
    const UNITS: [&str; 4] = ["KiB", "MiB", "GiB", "TiB"];
    if bytes < 1024 {
        return format!("{bytes} bytes");
    }
    let mut value = bytes as f64 / 1024.0;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < UNITS.len() {
        value /= 1024.0;
        unit += 1;
    }
    if value.fract() == 0.0 {
        format!("{value:.0} {}", UNITS[unit])
    } else {
        format!("{value:.1} {}", UNITS[unit])
    }
}

/// An integer with `_` between groups of three digits, as TOML and Rust allow, so that limits
/// such as 100_000_000 can be read at a glance in the readers' messages.
pub fn grouped(n: impl std::fmt::Display) -> String {
    let text = n.to_string();
    let (sign, digits) = text.split_at(usize::from(text.starts_with('-')));
    if digits.len() <= 4 {
        return text;
    }
    let mut out = sign.to_string();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push('_');
        }
        out.push(c);
    }
    out
}
