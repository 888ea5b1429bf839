//! Image files decoded once and shared: every bitmap read from the same file with the same
//! decoding gets the same texel buffer.
//!
//! A scene may name one file in several places (a texture per shape of a grid, the same image
//! as a reflectance and a bump map, an emitter and a BSDF), and a program may load the same
//! scene more than once (the three integrators of a comparison). Decoding an 8k² JPEG takes
//! seconds and holds 800 MB as floats; it is done once. The cache holds its buffers weakly:
//! a buffer lives as long as some bitmap holds it, so dropping a scene frees its texels (and
//! [`live_texel_bytes`](super::live_texel_bytes) stays the memory the process holds).
//!
//! A file is the same when its canonical path, size and modification time are: a file
//! rewritten in place is read again.

use super::texels::Texels;
use super::texels::TextureError;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, LazyLock, Mutex, PoisonError, Weak};
use std::time::SystemTime;

/// What decides a file's texels: the file as it is on disk, and whether it is decoded raw.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
struct Key {
    path: PathBuf,
    len: u64,
    modified: Option<SystemTime>,
    raw: bool,
}

/// Buffers decoded from files and still alive somewhere.
static DECODED: LazyLock<Mutex<HashMap<Key, Weak<Texels>>>> = LazyLock::new(Mutex::default);

/// The texels of `path` decoded with `raw`: the buffer already decoded if some bitmap still
/// holds it, else `decode`'s, kept for the next caller. The lock is not held while decoding,
/// so two threads may decode the same new file at once; the first to finish is kept.
pub(super) fn shared(
    path: &Path,
    raw: bool,
    decode: impl FnOnce() -> Result<Texels, TextureError>,
) -> Result<Arc<Texels>, TextureError> {
    let io = |source| TextureError::Io {
        path: path.to_path_buf(),
        source,
    };
    let canonical = path.canonicalize().map_err(io)?;
    let meta = std::fs::metadata(&canonical).map_err(io)?;
    let key = Key {
        path: canonical,
        len: meta.len(),
        modified: meta.modified().ok(),
        raw,
    };
    let lock = || DECODED.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(texels) = lock().get(&key).and_then(Weak::upgrade) {
        return Ok(texels);
    }
    let texels = Arc::new(decode()?);
    let mut map = lock();
    map.retain(|_, weak| weak.strong_count() > 0);
    match map.get(&key).and_then(Weak::upgrade) {
        Some(first) => Ok(first),
        None => {
            map.insert(key, Arc::downgrade(&texels));
            Ok(texels)
        }
    }
}
