//! Mitsuba's `rawconstant`: a constant given as one or three floats and used as it is, with no
//! colour conversion (Mitsuba's way of giving, for instance, a constant normal map).

use crate::color::Rgb;

/// The parameters of Mitsuba's `rawconstant`, read by [`crate::plugin::texture`].
///
#[doc = include_str!("raw_constant.md")]
pub const PARAMETERS: &str = include_str!("raw_constant.md");

/// A constant of one or three channels, used raw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RawConstant {
    /// The value (a one-channel value in all three).
    pub value: Rgb,
    /// 1 or 3.
    pub channels: usize,
}

impl RawConstant {
    /// A one-channel constant.
    pub fn scalar(v: f32) -> Self {
        Self {
            value: Rgb::splat(v),
            channels: 1,
        }
    }

    /// A three-channel constant.
    pub fn rgb(v: Rgb) -> Self {
        Self {
            value: v,
            channels: 3,
        }
    }

    /// The value as a colour (Mitsuba's `eval`, `eval_3`): a one-channel value repeated.
    #[inline]
    pub fn eval_rgb(&self) -> Rgb {
        self.value
    }

    /// The value as a scalar (Mitsuba's `eval_1`), defined for one channel; caustic's reader
    /// refuses a three-channel one where a scalar is read, as Mitsuba does (its channels'
    /// mean, as Mitsuba's `mean`, if asked all the same).
    #[inline]
    pub fn eval_scalar(&self) -> f32 {
        (self.value.x + self.value.y + self.value.z) / 3.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raw_constants_are_used_as_given() {
        // Mitsuba 3.9.1: rawconstant [0.5, 0.25, 2] evaluates to exactly that, mean 0.91667;
        // 0.3 to 0.3 in every channel.
        let c = RawConstant::rgb(Rgb::new(0.5, 0.25, 2.0));
        assert_eq!(c.eval_rgb(), Rgb::new(0.5, 0.25, 2.0));
        assert!((c.eval_scalar() - 0.916_666_7).abs() < 1e-6);
        let s = RawConstant::scalar(0.3);
        assert_eq!(s.eval_rgb(), Rgb::splat(0.3));
        assert!((s.eval_scalar() - 0.3).abs() < 1e-7);
    }
}
