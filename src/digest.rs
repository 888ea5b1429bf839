//! Digests of a loaded scene and of its render settings: what a part of a render records so
//! that `caustic merge` can refuse to combine parts of different scenes or settings.
//!
//! A digest must be the same for the same content on every run and every machine, so it
//! cannot use `std`'s hashers (whose algorithm may change between Rust releases) nor anything
//! that depends on memory addresses or map order. It hashes:
//! - for the scene: the camera, background, lights, materials and objects as they were
//!   loaded (after the command line's overrides), through their `Debug` text — which prints
//!   every `f32` exactly, in the shortest form that reads back to the same bits — except
//!   meshes, whose `Debug` is only a summary: their vertex positions, normals and triangles
//!   are hashed as bytes instead (instances: their transform and the shape they place);
//! - for the settings: every [`RenderSettings`] field but the seed and the pass count (a part
//!   records the seed by itself, and pass `i`'s image does not depend on how many passes the
//!   run plans) — and, for the progressive integrator, the samples per pixel, which only set
//!   its default pass count — plus the crate's version.
//!
//! The hash is 128 bits of a simple multiply–rotate mix, not a cryptographic hash: it guards
//! against mistakes (a part of yesterday's scene), not against someone forging a part.

use crate::geometry::shape::Shape;
use crate::scene::{RenderSettings, Scene};
use std::fmt::Write as _;

/// A stable 128-bit hash of a byte stream.
#[derive(Clone, Debug)]
pub struct Digest {
    a: u64,
    b: u64,
    /// Bytes not yet folded in (fewer than 8).
    tail: [u8; 8],
    tail_len: usize,
    len: u64,
}

impl Default for Digest {
    fn default() -> Self {
        Self::new()
    }
}

impl Digest {
    /// An empty digest.
    pub fn new() -> Self {
        Self {
            a: 0x6c62_272e_07bb_0142,
            b: 0x62b8_2175_6295_c58d,
            tail: [0; 8],
            tail_len: 0,
            len: 0,
        }
    }

    /// Adds `bytes` to the stream.
    pub fn update(&mut self, mut bytes: &[u8]) {
        self.len += bytes.len() as u64;
        if self.tail_len > 0 {
            let take = (8 - self.tail_len).min(bytes.len());
            self.tail[self.tail_len..self.tail_len + take].copy_from_slice(&bytes[..take]);
            self.tail_len += take;
            bytes = &bytes[take..];
            if self.tail_len < 8 {
                return;
            }
            self.word(u64::from_le_bytes(self.tail));
            self.tail_len = 0;
        }
        let mut words = bytes.chunks_exact(8);
        for w in &mut words {
            self.word(u64::from_le_bytes(w.try_into().expect("8 bytes")));
        }
        let rest = words.remainder();
        self.tail[..rest.len()].copy_from_slice(rest);
        self.tail_len = rest.len();
    }

    #[inline]
    fn word(&mut self, w: u64) {
        self.a = (self.a ^ w)
            .wrapping_mul(0x9e37_79b9_7f4a_7c15)
            .rotate_left(29);
        self.b = (self.b ^ w.rotate_left(32))
            .wrapping_mul(0xc2b2_ae3d_27d4_eb4f)
            .rotate_left(31)
            .wrapping_add(self.a);
    }

    /// The digest of everything added, as 32 lowercase hexadecimal digits.
    pub fn hex(&self) -> String {
        let mut d = self.clone();
        let mut last = [0u8; 8];
        last[..d.tail_len].copy_from_slice(&d.tail[..d.tail_len]);
        // The length goes in too, so that trailing zero bytes change the digest.
        d.word(u64::from_le_bytes(last));
        d.word(d.len);
        let hi = crate::sampling::mix64(d.a ^ d.b.rotate_left(17));
        let lo = crate::sampling::mix64(d.b ^ hi);
        format!("{hi:016x}{lo:016x}")
    }
}

impl std::fmt::Write for Digest {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        self.update(s.as_bytes());
        Ok(())
    }
}

/// The digest of a loaded scene's content (everything but its render settings).
pub fn scene_digest(scene: &Scene) -> String {
    let Scene {
        camera,
        background,
        lights,
        materials,
        objects,
        media,
        camera_medium,
        settings: _,
        accel: _,
    } = scene;
    let mut d = Digest::new();
    // Writing into a digest cannot fail.
    let _ = write!(
        d,
        "caustic scene\n{camera:?}\n{background:?}\n{lights:?}\n{materials:?}\n"
    );
    for object in objects {
        shape_digest(&mut d, &object.shape);
        let _ = writeln!(
            d,
            " material {} map {:?} emission {:?}",
            object.material, object.map_scale, object.emission
        );
        // Written only where there are media, so the digests of scenes without stay as
        // they were.
        if object.media.is_transition() {
            let _ = writeln!(d, " media {:?}", object.media);
        }
    }
    if !media.is_empty() || camera_medium.is_some() {
        let _ = writeln!(d, "media {media:?} camera in {camera_medium:?}");
    }
    d.hex()
}

/// Adds a shape: its `Debug` text, except meshes (by their data) and instances (their
/// transform, then the shape they place).
fn shape_digest(d: &mut Digest, shape: &Shape) {
    match shape {
        Shape::Mesh(mesh) => {
            d.update(b"mesh");
            for p in mesh.positions() {
                for v in p.to_array() {
                    d.update(&v.to_le_bytes());
                }
            }
            match mesh.normals() {
                Some(normals) => {
                    d.update(b"normals");
                    for n in normals {
                        for v in n.to_array() {
                            d.update(&v.to_le_bytes());
                        }
                    }
                }
                None => d.update(b"no normals"),
            }
            for t in mesh.indices() {
                for i in t {
                    d.update(&i.to_le_bytes());
                }
            }
        }
        Shape::Instance(instance) => {
            let _ = write!(d, "instance {:?} of ", instance.transform);
            shape_digest(d, &instance.shape);
        }
        shape => {
            let _ = write!(d, "{shape:?}");
        }
    }
}

/// The digest of the settings that decide what pass `i` renders: every field but the seed and
/// the planned pass count, plus the crate's version (a part rendered by another version of
/// the renderer may differ even with equal settings).
pub fn settings_digest(settings: &RenderSettings) -> String {
    let mut s = settings.clone();
    s.seed = 0;
    s.passes = None;
    if matches!(
        s.integrator,
        crate::scene::Integrator::Progressive | crate::scene::Integrator::Vcm
    ) {
        // A progressive pass takes one sample per pixel whatever this says: it only sets the
        // default pass count.
        s.samples_per_pixel = 0;
    }
    let mut d = Digest::new();
    let _ = write!(d, "caustic {} settings\n{s:?}", env!("CARGO_PKG_VERSION"));
    d.hex()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn digest_of(bytes: &[u8]) -> String {
        let mut d = Digest::new();
        d.update(bytes);
        d.hex()
    }

    #[test]
    fn feeding_in_pieces_equals_feeding_at_once() {
        let bytes: Vec<u8> = (0..100u8).map(|i| i.wrapping_mul(37)).collect();
        let whole = digest_of(&bytes);
        for cut in [1, 3, 7, 8, 9, 50, 99] {
            let mut d = Digest::new();
            d.update(&bytes[..cut]);
            d.update(&bytes[cut..]);
            assert_eq!(d.hex(), whole, "cut at {cut}");
        }
    }

    #[test]
    fn every_byte_and_the_length_count() {
        let a = digest_of(b"abcdefghij");
        assert_ne!(a, digest_of(b"abcdefghik"));
        assert_ne!(a, digest_of(b"bbcdefghij"));
        assert_ne!(digest_of(b"ab"), digest_of(b"ab\0"));
        assert_ne!(digest_of(b""), digest_of(b"\0"));
        assert_eq!(a.len(), 32);
    }

    /// A test vector: the digest is part of the part-file format, so the same bytes must keep
    /// the same digest across releases and machines (a change here breaks merging old parts
    /// and must come with a new part-format version).
    #[test]
    fn the_algorithm_does_not_drift() {
        assert_eq!(digest_of(b"caustic"), GOLDEN_CAUSTIC);
    }

    /// The digest of the seven bytes `caustic`, as the first release of the part format
    /// computed it.
    const GOLDEN_CAUSTIC: &str = "ceaa2e0419530bf20fe1ae8ad85679e9";

    #[test]
    fn the_seed_and_pass_count_are_not_settings() {
        let a = RenderSettings::default();
        let mut b = a.clone();
        b.seed = 7;
        b.passes = Some(12);
        assert_eq!(settings_digest(&a), settings_digest(&b));
        b.samples_per_pixel += 1;
        assert_ne!(settings_digest(&a), settings_digest(&b));
    }
}
