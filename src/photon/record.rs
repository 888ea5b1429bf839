//! The compact photon record the photon map stores: 8 bytes beside the position the kd-tree
//! holds, 20 bytes a photon in all (Jensen's compact record is 20 too).
//!
//! - **Power**: three IEEE half floats (11-bit significands, each channel rounded to nearest on
//!   its own: relative error at most 2⁻¹¹ ≈ 0.05 %, and no systematic bias for a channel much
//!   dimmer than the others, as a shared-exponent format such as RGBE has). Photon powers are
//!   tiny in absolute terms (a light's flux over millions of photons), so they are stored
//!   relative to a per-map unit, a power of two that puts the largest in (2¹⁴, 2¹⁵], which
//!   leaves normal half floats down to 2⁻²⁹ of it. A power of two, so that records encoded
//!   against one unit move to a larger one exactly ([`PhotonRecord::in_unit`]): the photon
//!   pass encodes each chunk of photons as it finishes, before the map's largest is known.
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

/// What a stored power of one stands for in a map: a power of two chosen from the largest
/// power component.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct PowerUnit(pub(crate) f32);

impl PowerUnit {
    /// The unit for photons whose largest power component is `largest`: the power of two that
    /// puts it in (2¹⁴, 2¹⁵] (non-finite and non-positive values give the unit 1).
    pub fn for_largest(largest: f32) -> Self {
        if !(largest.is_finite() && largest > 0.0) {
            return Self(1.0);
        }
        // 2^e >= largest / 2^15 for the smallest such e; f64 holds every f32 ratio exactly.
        let ratio = f64::from(largest) / f64::from(LARGEST);
        let mut e = ratio.log2().ceil() as i32;
        while 2f64.powi(e) < ratio {
            e += 1;
        }
        while e > -1074 && 2f64.powi(e - 1) >= ratio {
            e -= 1;
        }
        // Units below the smallest normal f32 would make `1 / unit` infinite.
        Self(2f64.powi(e).max(f64::from(f32::MIN_POSITIVE)) as f32)
    }
}

impl Default for PowerUnit {
    /// The unit 1, as for a map without photons.
    fn default() -> Self {
        Self(1.0)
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

    /// The record encoded against `from` re-encoded against `to`, a unit at least as large:
    /// exact while the value stays a normal half float (both units are powers of two, so the
    /// significand is unchanged), rounded to nearest below that, 2⁻²⁹ of the largest.
    pub fn in_unit(self, from: PowerUnit, to: PowerUnit) -> Self {
        if from == to {
            return self;
        }
        let ratio = from.0 / to.0;
        let channel = |bits: u16| f32_to_half(half_to_f32(bits) * ratio);
        Self {
            power: self.power.map(channel),
            direction: self.direction,
        }
    }

    /// The record's eight bytes as two words, for storage beside a position
    /// ([`crate::photon::store`]).
    #[inline]
    pub fn to_bits(self) -> [u32; 2] {
        let [r, g, b] = self.power;
        let [u, v] = self.direction;
        [
            u32::from(r) | u32::from(g) << 16,
            u32::from(b) | u32::from(u) << 16 | u32::from(v) << 24,
        ]
    }

    /// The inverse of [`Self::to_bits`].
    #[inline]
    pub fn from_bits([a, b]: [u32; 2]) -> Self {
        Self {
            power: [a as u16, (a >> 16) as u16, b as u16],
            direction: [(b >> 16) as u8, (b >> 24) as u8],
        }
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
    fn units_are_powers_of_two_that_hold_the_largest() {
        for largest in [
            1e-30f32,
            3.0e-6,
            0.7,
            1.0,
            32_768.0,
            32_769.0,
            1e30,
            f32::MAX,
        ] {
            let unit = PowerUnit::for_largest(largest);
            assert_eq!(unit.0.to_bits() & 0x007f_ffff, 0, "{largest}: {unit:?}");
            let stored = largest / unit.0;
            assert!(
                stored > 16_384.0 && stored <= LARGEST,
                "{largest}: {stored}"
            );
        }
    }

    #[test]
    fn records_move_to_a_larger_unit_exactly_and_back_by_bits() {
        let small = PowerUnit::for_largest(1.0);
        let large = PowerUnit::for_largest(1000.0);
        let mut rng = Rng::for_item(9, 9, 9);
        for _ in 0..10_000 {
            let p = Rgb::new(rng.next_f32(), rng.next_f32() * 0.01, rng.next_f32() * 1e-6);
            let d = uniform_sphere(rng.next_f32(), rng.next_f32());
            let record = PhotonRecord::encode(p, d, small);
            assert_eq!(PhotonRecord::from_bits(record.to_bits()), record);
            let moved = record.in_unit(small, large);
            assert_eq!(moved.direction, record.direction);
            // Exactly the value encoded against the small unit, unless it fell below the large
            // unit's normal range.
            for (a, b) in moved
                .power(large)
                .to_array()
                .iter()
                .zip(record.power(small).to_array())
            {
                if b >= 2f32.powi(-14) * large.0 {
                    assert_eq!(*a, b);
                } else {
                    assert!((a - b).abs() <= 2f32.powi(-25) * large.0, "{a} {b}");
                }
            }
        }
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
