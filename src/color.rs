//! Linear RGB colour.

/// A linear RGB triple (radiance, reflectance, photon power...). Uses the SIMD vector type so
/// colour arithmetic costs what vector arithmetic costs.
pub type Rgb = glam::Vec3A;

/// Rec. 709 luminance of a linear colour.
pub fn luminance(c: Rgb) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// The luminance of a linear colour with Mitsuba's coefficients (its `luminance()`, sRGB
/// primaries: 0.212671, 0.715160, 0.072169), which its textures' scalar lookups use; they
/// differ from [`luminance`]'s rounded ones in the fourth digit.
#[inline]
pub fn mitsuba_luminance(c: Rgb) -> f32 {
    0.212_671 * c.x + 0.715_160 * c.y + 0.072_169 * c.z
}

/// Encodes a linear value in [0, 1] with the sRGB transfer curve.
pub fn linear_to_srgb(v: f32) -> f32 {
    let v = v.clamp(0.0, 1.0);
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// Replaces NaN and infinite channels by zero, so that no bad value reaches an image.
#[inline]
pub fn sanitize(c: Rgb) -> Rgb {
    if c.is_finite() {
        c
    } else {
        Rgb::new(
            if c.x.is_finite() { c.x } else { 0.0 },
            if c.y.is_finite() { c.y } else { 0.0 },
            if c.z.is_finite() { c.z } else { 0.0 },
        )
    }
}

/// That a transfer curve (sRGB's either way) keeps black black and white white.
#[cfg(test)]
pub(crate) fn assert_keeps_black_and_white(curve: fn(f32) -> f32) {
    assert_eq!(curve(0.0), 0.0);
    assert!((curve(1.0) - 1.0).abs() < 1e-6);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_curve_hits_known_points() {
        assert_keeps_black_and_white(linear_to_srgb);
        // 18 % grey encodes to about 46 %.
        assert!((linear_to_srgb(0.18) - 0.4613).abs() < 1e-3);
    }

    #[test]
    fn sanitize_removes_non_finite_channels() {
        let c = sanitize(Rgb::new(f32::NAN, 1.0, f32::INFINITY));
        assert_eq!(c, Rgb::new(0.0, 1.0, 0.0));
    }
}
