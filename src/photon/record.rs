//! The compact photon record the photon map stores: 8 bytes beside the position the kd-tree
//! holds, 20 bytes a photon in all (Jensen's compact record is 20 too).
//!
//! - **Power**: three IEEE half floats (11-bit significands, each channel rounded to nearest on
//!   its own: relative error at most 2⁻¹¹ ≈ 0.05 %, and no systematic bias for a channel much
//!   dimmer than the others, as a shared-exponent format such as RGBE has). Photon powers are
//!   tiny in absolute terms (a light's flux over millions of photons), so they are stored
//!   relative to a per-map unit that puts the largest at 2¹⁵, which leaves normal half floats
//!   down to 2⁻²⁹ of it.
//! - **Direction**: an octahedral map of the unit sphere onto a square, 8 bits a coordinate
//!   (error under a degree). The direction only decides which side of a surface a photon lit
//!   and, in the classic model, its Phong term.

use crate::color::Rgb;
use crate::geometry::Vec3;

/// A stored photon's power and direction; its position lives in the kd-tree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[repr(C)]
pub struct PhotonRecord {
    power: [u16; 3],
    direction: [u8; 2],
}

/// The stored value of the largest power component.
const LARGEST: f32 = 32_768.0;

/// What a stored power of one stands for in a map: chosen from the largest power component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowerUnit(f32);

impl PowerUnit {
    /// The unit for photons whose largest power component is `largest` (non-finite and
    /// non-positive values give the unit 1).
    pub fn for_largest(largest: f32) -> Self {
        if largest.is_finite() && largest > 0.0 {
            Self(largest / LARGEST)
        } else {
            Self(1.0)
        }
    }
}

impl PhotonRecord {
    /// Encodes `power` (in units of `unit`) and the unit `direction`. A channel that is
    /// negative or NaN is stored as 0 and one past the half-float range as its largest value,
    /// so that no photon carries a non-finite power into an estimate.
    pub fn encode(power: Rgb, direction: Vec3, unit: PowerUnit) -> Self {
        let scale = 1.0 / unit.0;
        // `clamp` passes a NaN through, and its bits would decode as a large power.
        let channel = |c: f32| {
            let x = c * scale;
            f32_to_half(if x.is_nan() {
                0.0
            } else {
                x.clamp(0.0, HALF_MAX)
            })
        };
        Self {
            power: [channel(power.x), channel(power.y), channel(power.z)],
            direction: encode_octahedral(direction),
        }
    }

    /// The power, in the map's units.
    #[inline]
    pub fn power(&self, unit: PowerUnit) -> Rgb {
        Rgb::new(
            half_to_f32(self.power[0]),
            half_to_f32(self.power[1]),
            half_to_f32(self.power[2]),
        ) * unit.0
    }

    /// The direction the photon travelled in (unit length).
    #[inline]
    pub fn direction(&self) -> Vec3 {
        decode_octahedral(self.direction)
    }
}

/// The largest finite half float.
const HALF_MAX: f32 = 65_504.0;

/// The half float nearest to `value` (ties to even), for finite `value` in [0, 65504]:
/// branch-light integer arithmetic (after F. Giesen's `float_to_half_fast3_rtne`), where the
/// `half` crate checks the processor's features on every call. Below the smallest normal half
/// (2⁻¹⁴), adding 0.5 leaves the value's multiples of 2⁻²⁴ (the subnormal quantum) in the
/// significand, rounded by the addition itself; above, the exponent is rebiased and the 13
/// dropped bits rounded to nearest even by adding 0xfff plus the lowest kept bit.
#[inline]
fn f32_to_half(value: f32) -> u16 {
    let bits = value.to_bits();
    if bits < 113 << 23 {
        const HALF: f32 = 0.5;
        ((value + HALF).to_bits() - HALF.to_bits()) as u16
    } else {
        let odd = (bits >> 13) & 1;
        ((bits - ((127 - 15) << 23) + 0xfff + odd) >> 13) as u16
    }
}

/// A stored (non-negative, finite) half float as an `f32`, exactly: its exponent and
/// significand bits moved into an `f32`'s place, then scaled by 2¹¹² to move the exponent bias
/// from 127 to 15, which also turns subnormal halves into the right (normal) floats. A shift
/// and a multiply, which the compiler vectorises over the three channels, where the `half`
/// crate's conversion checks the processor's features on every call.
#[inline]
fn half_to_f32(bits: u16) -> f32 {
    const REBIAS: f32 = 5.192_297e33; // 2^112
    f32::from_bits(u32::from(bits & 0x7fff) << 13) * REBIAS
}

/// Folds the sphere onto the square [-1, 1]²: the upper half-space by projecting onto the
/// octahedron |x| + |y| + |z| = 1, the lower half folded over the diagonals. Quantised to 8 bits
/// a coordinate, rounded to nearest.
fn encode_octahedral(d: Vec3) -> [u8; 2] {
    let l1 = d.x.abs() + d.y.abs() + d.z.abs();
    if l1 <= 0.0 || !l1.is_finite() {
        return encode_square(0.0, 0.0);
    }
    let (mut u, mut v) = (d.x / l1, d.y / l1);
    if d.z < 0.0 {
        (u, v) = ((1.0 - v.abs()) * u.signum(), (1.0 - u.abs()) * v.signum());
    }
    encode_square(u, v)
}

fn encode_square(u: f32, v: f32) -> [u8; 2] {
    let q = |x: f32| ((x.clamp(-1.0, 1.0) + 1.0) * 127.5).round() as u8;
    [q(u), q(v)]
}

/// The inverse of [`encode_octahedral`] (up to the quantisation).
fn decode_octahedral(bits: [u8; 2]) -> Vec3 {
    let u = f32::from(bits[0]) / 127.5 - 1.0;
    let v = f32::from(bits[1]) / 127.5 - 1.0;
    let z = 1.0 - u.abs() - v.abs();
    let t = (-z).max(0.0);
    let x = u - t * u.signum();
    let y = v - t * v.signum();
    Vec3::new(x, y, z).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::{Rng, uniform_sphere};

    #[test]
    fn record_is_eight_bytes() {
        assert_eq!(size_of::<PhotonRecord>(), 8);
    }

    #[test]
    fn half_encoding_matches_the_half_crate_at_every_rounding_boundary() {
        use half::f16;
        let check = |x: f32| {
            assert_eq!(
                f32_to_half(x),
                f16::from_f32(x).to_bits(),
                "{x:e} ({:#010x})",
                x.to_bits()
            );
        };
        // Every half, the midpoints between neighbours (ties go to even), and the floats just
        // either side of each midpoint: all the places where rounding can go wrong.
        for bits in 0..0x7bffu16 {
            let (lo, hi) = (half_to_f32(bits), half_to_f32(bits + 1));
            let mid = 0.5 * (lo + hi);
            for x in [
                lo,
                mid,
                f32::from_bits(mid.to_bits() - 1),
                f32::from_bits(mid.to_bits() + 1),
            ] {
                check(x);
            }
        }
        check(HALF_MAX);
        check(0.0);
        let mut rng = Rng::for_item(7, 8, 9);
        for _ in 0..100_000 {
            check(rng.next_f32() * HALF_MAX);
            check(rng.next_f32() * 1e-4);
        }
    }

    #[test]
    fn half_decoding_matches_the_half_crate_for_every_stored_value() {
        use half::f16;
        assert_eq!(5.192_297e33f32, 2.0f32.powi(112));
        // Every finite non-negative half float, subnormals and zero included.
        for bits in 0..0x7c00u16 {
            assert_eq!(
                half_to_f32(bits).to_bits(),
                f32::from(f16::from_bits(bits)).to_bits(),
                "{bits:#06x}"
            );
        }
    }

    #[test]
    fn directions_survive_within_a_degree() {
        let mut rng = Rng::for_item(1, 2, 3);
        let mut worst = 1.0f32;
        for _ in 0..100_000 {
            let d = uniform_sphere(rng.next_f32(), rng.next_f32());
            let back = PhotonRecord::encode(Rgb::ONE, d, PowerUnit(1.0)).direction();
            assert!((back.length() - 1.0).abs() < 1e-5);
            worst = worst.min(back.dot(d));
        }
        let degrees = worst.clamp(-1.0, 1.0).acos().to_degrees();
        assert!(degrees < 1.0, "worst error {degrees}°");
        // The axes and the folded corners come back exactly.
        for d in [
            Vec3::X,
            Vec3::NEG_X,
            Vec3::Y,
            Vec3::NEG_Y,
            Vec3::Z,
            Vec3::NEG_Z,
        ] {
            let back = PhotonRecord::encode(Rgb::ONE, d, PowerUnit(1.0)).direction();
            assert!(back.dot(d) > 0.9999, "{d:?} -> {back:?}");
        }
    }

    #[test]
    fn powers_survive_within_half_float_precision() {
        let unit = PowerUnit::for_largest(3.0e-6);
        let mut rng = Rng::for_item(4, 5, 6);
        for _ in 0..10_000 {
            let p = Rgb::new(rng.next_f32(), rng.next_f32() * 1e-3, rng.next_f32() * 0.1) * 3.0e-6;
            let back = PhotonRecord::encode(p, Vec3::Y, unit).power(unit);
            for (a, b) in [(p.x, back.x), (p.y, back.y), (p.z, back.z)] {
                assert!((a - b).abs() <= a * (1.0 / 2048.0) + 1e-30, "{a} -> {b}");
            }
        }
    }

    #[test]
    fn non_finite_and_negative_powers_are_stored_as_zero_or_the_largest() {
        let unit = PowerUnit::for_largest(1.0);
        let stored = |c: f32| {
            PhotonRecord::encode(Rgb::splat(c), Vec3::Y, unit)
                .power(unit)
                .x
        };
        assert_eq!(stored(f32::NAN), 0.0);
        assert_eq!(stored(-1.0), 0.0);
        assert_eq!(stored(f32::INFINITY), HALF_MAX * unit.0);
        assert!(stored(1e30).is_finite());
    }

    #[test]
    fn identical_powers_are_not_biased_beyond_rounding() {
        // Every photon of an emission has the same power, so their rounding errors do not
        // average out: the stored power is the nearest half float in every channel, even one
        // forty times dimmer than the brightest, so a sum of a million is off by at most half
        // an ulp, 2^-11 relatively (a shared exponent would leave the dim channel a few bits).
        let power = Rgb::new(2.0e-5, 0.7e-5, 0.05e-5);
        let unit = PowerUnit::for_largest(power.x);
        let back = PhotonRecord::encode(power, Vec3::Y, unit).power(unit);
        for (a, b) in [(power.x, back.x), (power.y, back.y), (power.z, back.z)] {
            assert!((a - b).abs() / a <= 1.0 / 2048.0, "{a} -> {b}");
        }
    }
}
