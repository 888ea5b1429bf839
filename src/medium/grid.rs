//! Mitsuba's binary grid volumes (`.vol`, the `gridvolume` plugin): a regular grid of one or
//! three float channels over a box, looked up by trilinear interpolation between texel centres
//! (clamped at the edges), as Mitsuba 3 looks them up.
//!
//! The file: the bytes `VOL`, the version 3, the encoding (`1`: 32-bit floats, little-endian),
//! the resolution `x, y, z` and the channel count (32-bit integers), the bounding box (six
//! floats: min x, y, z, max x, y, z), then the values, `((z·y_res + y)·x_res + x)·channels + c`.
//! A file whose size is not exactly the header's 48 bytes plus the values the header announces
//! is refused, as are negative or non-finite values.
//!
//! Mitsuba 3 places the grid on the unit cube `[0, 1]³` of its `to_world`, or on the file's
//! bounding box (under `to_world`) with `use_grid_bbox`.

use crate::color::Rgb;
use crate::geometry::{Aabb, Vec3};
use glam::Affine3A;

/// The most values a grid may hold (a 1024³ grid of one channel: 4 GiB of floats).
pub const MAX_VALUES: u64 = 1 << 30;

/// A `.vol` file's content.
#[derive(Clone, Debug, PartialEq)]
pub struct VolFile {
    /// Resolution in x, y, z.
    pub resolution: [u32; 3],
    /// 1 or 3.
    pub channels: u32,
    /// The bounding box the file gives.
    pub bounds: Aabb,
    /// The values, x fastest.
    pub data: Vec<f32>,
}

/// Reads a `.vol` file's bytes; the error says what is wrong with them.
pub fn read_vol(bytes: &[u8]) -> Result<VolFile, String> {
    const HEADER: usize = 48;
    if bytes.len() < HEADER {
        return Err(format!(
            "a .vol file starts with a {HEADER}-byte header, and this one has {} bytes",
            bytes.len()
        ));
    }
    if &bytes[..3] != b"VOL" {
        return Err("not a Mitsuba volume: a .vol file starts with the bytes `VOL`".into());
    }
    if bytes[3] != 3 {
        return Err(format!(
            "volume file version {}, where Mitsuba writes 3",
            bytes[3]
        ));
    }
    let int =
        |at: usize| i32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    let float =
        |at: usize| f32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    let encoding = int(4);
    if encoding != 1 {
        return Err(format!(
            "volume encoding {encoding}: caustic reads 32-bit floats (encoding 1), as Mitsuba 3 does"
        ));
    }
    let (x, y, z, channels) = (int(8), int(12), int(16), int(20));
    if x <= 0 || y <= 0 || z <= 0 {
        return Err(format!(
            "the resolution must be at least 1 in each axis, found {x}×{y}×{z}"
        ));
    }
    if channels != 1 && channels != 3 {
        return Err(format!("a volume has 1 or 3 channels, found {channels}"));
    }
    let values = x as u64 * y as u64 * z as u64 * channels as u64;
    if values > MAX_VALUES {
        return Err(format!(
            "{x}×{y}×{z}×{channels} values, more than the {MAX_VALUES} a grid may hold"
        ));
    }
    let expected = HEADER as u64 + 4 * values;
    if bytes.len() as u64 != expected {
        return Err(format!(
            "the header says {x}×{y}×{z} voxels of {channels} channel(s), {expected} bytes in \
             all, but the file has {} bytes",
            bytes.len()
        ));
    }
    let min = Vec3::new(float(24), float(28), float(32));
    let max = Vec3::new(float(36), float(40), float(44));
    if !(min.is_finite() && max.is_finite()) || min.cmpgt(max).any() {
        return Err(format!("the bounding box {min} to {max} is not a box"));
    }
    let data: Vec<f32> = bytes[HEADER..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    if let Some(i) = data.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
        return Err(format!(
            "value {i} is {}: a volume's values must be finite and at least 0",
            data[i]
        ));
    }
    Ok(VolFile {
        resolution: [x as u32, y as u32, z as u32],
        channels: channels as u32,
        bounds: Aabb { min, max },
        data,
    })
}

/// A grid volume placed in the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct GridVolume {
    file: VolFile,
    /// World → the grid's unit cube.
    to_unit: Affine3A,
    /// The world box the grid covers.
    bounds: Aabb,
    /// The largest value of each channel (grey grids: the same in all three).
    max: Rgb,
}

impl GridVolume {
    /// The grid of `file` on the unit cube under `to_world` (on the file's box under it with
    /// `use_grid_bbox`); `None` for a degenerate placement.
    pub fn new(file: VolFile, to_world: Affine3A, use_grid_bbox: bool) -> Option<Self> {
        let box_to_world = if use_grid_bbox {
            let extent = file.bounds.max - file.bounds.min;
            to_world
                * Affine3A::from_translation(file.bounds.min.into())
                * Affine3A::from_scale(extent.into())
        } else {
            to_world
        };
        if box_to_world.matrix3.determinant().abs() <= 0.0 {
            return None;
        }
        let to_unit = box_to_world.inverse();
        let mut bounds = Aabb::EMPTY;
        for i in 0..8 {
            let corner =
                glam::Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32);
            bounds = bounds.grow(Vec3::from(box_to_world.transform_point3(corner)));
        }
        let mut max = Rgb::ZERO;
        let c = file.channels as usize;
        for v in file.data.chunks_exact(c) {
            let value = if c == 3 {
                Rgb::new(v[0], v[1], v[2])
            } else {
                Rgb::splat(v[0])
            };
            max = max.max(value);
        }
        Some(Self {
            file,
            to_unit,
            bounds,
            max,
        })
    }

    /// The world box the grid covers (it is zero outside).
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// The largest value of each channel.
    pub fn max(&self) -> Rgb {
        self.max
    }

    /// The value at the world point `p`: trilinear between texel centres, clamped to the
    /// edge texels inside the unit cube, zero outside it.
    pub fn eval(&self, p: Vec3) -> Rgb {
        let u = self.to_unit.transform_point3(p.into());
        if u.cmplt(glam::Vec3::ZERO).any() || u.cmpgt(glam::Vec3::ONE).any() {
            return Rgb::ZERO;
        }
        let [rx, ry, rz] = self.file.resolution;
        let axis = |t: f32, r: u32| {
            let x = (t * r as f32 - 0.5).clamp(0.0, (r - 1) as f32);
            let i = (x.floor() as u32).min(r.saturating_sub(2));
            let i = if r == 1 { 0 } else { i };
            let f = if r == 1 { 0.0 } else { x - i as f32 };
            (i, (i + 1).min(r - 1), f)
        };
        let (x0, x1, fx) = axis(u.x, rx);
        let (y0, y1, fy) = axis(u.y, ry);
        let (z0, z1, fz) = axis(u.z, rz);
        let c = self.file.channels as usize;
        let at = |x: u32, y: u32, z: u32| {
            let i = (((z * ry + y) * rx + x) as usize) * c;
            let v = &self.file.data[i..i + c];
            if c == 3 {
                Rgb::new(v[0], v[1], v[2])
            } else {
                Rgb::splat(v[0])
            }
        };
        let lerp = |a: Rgb, b: Rgb, t: f32| a + (b - a) * t;
        let x00 = lerp(at(x0, y0, z0), at(x1, y0, z0), fx);
        let x10 = lerp(at(x0, y1, z0), at(x1, y1, z0), fx);
        let x01 = lerp(at(x0, y0, z1), at(x1, y0, z1), fx);
        let x11 = lerp(at(x0, y1, z1), at(x1, y1, z1), fx);
        lerp(lerp(x00, x10, fy), lerp(x01, x11, fy), fz)
    }
}

/// The bytes of a `.vol` file of `resolution` and `channels` over `bounds` holding `data` (for
/// tests and tools).
pub fn write_vol(resolution: [u32; 3], channels: u32, bounds: Aabb, data: &[f32]) -> Vec<u8> {
    let mut out = b"VOL".to_vec();
    out.push(3);
    for v in [
        1,
        resolution[0] as i32,
        resolution[1] as i32,
        resolution[2] as i32,
        channels as i32,
    ] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    for v in [
        bounds.min.x,
        bounds.min.y,
        bounds.min.z,
        bounds.max.x,
        bounds.max.y,
        bounds.max.z,
    ] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    for v in data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> Aabb {
        Aabb {
            min: Vec3::ZERO,
            max: Vec3::ONE,
        }
    }

    #[test]
    fn a_written_grid_reads_back_and_interpolates() {
        // 2×1×1: 0 at the left texel centre (x = 0.25), 4 at the right (x = 0.75).
        let bytes = write_vol([2, 1, 1], 1, unit(), &[0.0, 4.0]);
        let file = read_vol(&bytes).unwrap();
        assert_eq!(file.resolution, [2, 1, 1]);
        let grid = GridVolume::new(file, Affine3A::IDENTITY, false).unwrap();
        let at = |x: f32| grid.eval(Vec3::new(x, 0.5, 0.5)).x;
        assert_eq!(at(0.1), 0.0);
        assert!((at(0.5) - 2.0).abs() < 1e-6);
        assert!((at(0.625) - 3.0).abs() < 1e-6);
        assert_eq!(at(0.9), 4.0);
        assert_eq!(grid.eval(Vec3::new(1.5, 0.5, 0.5)), Rgb::ZERO);
        assert_eq!(grid.max(), Rgb::splat(4.0));
    }

    #[test]
    fn a_header_that_disagrees_with_the_size_is_refused() {
        let mut bytes = write_vol([2, 2, 2], 1, unit(), &[1.0; 8]);
        bytes.pop();
        let e = read_vol(&bytes).unwrap_err();
        assert!(e.contains("80 bytes in all, but the file has 79"), "{e}");
        let mut bytes = write_vol([2, 2, 2], 1, unit(), &[1.0; 8]);
        bytes.extend_from_slice(&[0; 4]);
        assert!(read_vol(&bytes).is_err());
        let bytes = write_vol(
            [2, 2, 2],
            1,
            unit(),
            &[1.0, -1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0],
        );
        assert!(read_vol(&bytes).unwrap_err().contains("at least 0"));
        assert!(read_vol(b"VOL").is_err());
        assert!(read_vol(&[0u8; 48]).is_err());
    }

    /// Arbitrary bytes never panic the reader (a small fuzz run; `fuzz/` has the long one).
    #[test]
    fn arbitrary_bytes_are_an_error_not_a_panic() {
        let mut rng = crate::sampling::Rng::for_item(1, 2, 3);
        let good = write_vol([3, 2, 2], 3, unit(), &[0.5; 36]);
        for _ in 0..2000 {
            let mut bytes = good.clone();
            let flips = 1 + rng.next_u32() % 4;
            for _ in 0..flips {
                let i = rng.next_u32() as usize % bytes.len();
                bytes[i] = rng.next_u32() as u8;
            }
            let cut = rng.next_u32() as usize % (bytes.len() + 1);
            let _ = read_vol(&bytes[..cut]);
            let _ = read_vol(&bytes);
        }
    }
}
