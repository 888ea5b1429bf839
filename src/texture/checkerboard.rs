//! Mitsuba's `checkerboard`: two values alternating on the half-unit squares of uv.

use super::lookup::{Lookup, TexPoint, UvTransform};
use crate::color::Rgb;
use crate::geometry::Vec2;

/// The parameters of Mitsuba's `checkerboard`, read by [`crate::plugin::texture`].
///
#[doc = include_str!("checkerboard.md")]
pub const PARAMETERS: &str = include_str!("checkerboard.md");

/// A checkerboard of `color0` and `color1` (Mitsuba's defaults 0.4 and 0.2, each a constant
/// or itself a texture) on uv mapped by `to_uv`: after the map, the square `[0, 1)²` holds
/// four checks of side 1/2, `color0` where the fractional parts of `u` and `v` are both at
/// most 1/2 or both above it, `color1` elsewhere.
///
/// Generic over the checks' values `C` so that this file need not name the texture set that
/// holds it (the set's [`Checkerboard`](super::Checkerboard) has `C` =
/// [`ColorValue`](super::ColorValue)).
#[derive(Clone, Debug, PartialEq)]
pub struct Checkerboard<C> {
    /// The value of the checks at the origin's corner.
    pub color0: C,
    /// The value of the other checks.
    pub color1: C,
    /// Applied to uv before the lookup; the nested textures see the untransformed uv, as in
    /// Mitsuba.
    pub to_uv: UvTransform,
}

impl<C: From<Rgb>> Default for Checkerboard<C> {
    fn default() -> Self {
        Self::new(
            Rgb::splat(0.4).into(),
            Rgb::splat(0.2).into(),
            UvTransform::IDENTITY,
        )
    }
}

impl<C> Checkerboard<C> {
    /// A checkerboard of the two values.
    pub fn new(color0: C, color1: C, to_uv: UvTransform) -> Self {
        Self {
            color0,
            color1,
            to_uv,
        }
    }
}

impl<C: Lookup> Checkerboard<C> {
    /// Whether `uv` lies on a `color0` check.
    #[inline]
    fn on_color0(&self, uv: Vec2) -> bool {
        let t = self.to_uv.apply(uv);
        let above = |x: f32| x - x.floor() > 0.5;
        above(t.x) == above(t.y)
    }

    /// The value of the check `uv` lies on, and the other one.
    #[inline]
    fn checks(&self, uv: Vec2) -> (&C, &C) {
        if self.on_color0(uv) {
            (&self.color0, &self.color1)
        } else {
            (&self.color1, &self.color0)
        }
    }

    /// The colour at `at` (the nested values are looked up at `at` too).
    #[inline]
    pub fn eval_rgb(&self, at: TexPoint) -> Rgb {
        let (on, _) = self.checks(at.uv);
        on.eval(at)
    }

    /// The scalar at `uv` as Mitsuba 3.9's `eval_1` computes it, which picks the checks the
    /// other way round from `eval` (`color1` where `eval` shows `color0`): a slip in Mitsuba,
    /// kept so that a checkerboard on a scalar parameter (a roughness, a blend weight) gives
    /// what Mitsuba renders.
    #[inline]
    pub fn eval_scalar(&self, at: TexPoint) -> f32 {
        let (_, off) = self.checks(at.uv);
        off.eval_scalar(at)
    }

    /// The mean: the two values weigh alike.
    pub fn mean(&self) -> Rgb {
        0.5 * (self.color0.mean() + self.color1.mean())
    }

    /// The largest channel value either check takes.
    pub fn max_value(&self) -> f32 {
        self.color0.max_value().max(self.color1.max_value())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::{Checkerboard, Textured};

    fn board() -> Checkerboard {
        Checkerboard::new(
            Textured::Constant(Rgb::new(0.9, 0.5, 0.1)),
            Textured::Constant(Rgb::new(0.1, 0.2, 0.3)),
            UvTransform::IDENTITY,
        )
    }

    #[test]
    fn squares_alternate_on_half_units() {
        let b = board();
        let (c0, c1) = (Rgb::new(0.9, 0.5, 0.1), Rgb::new(0.1, 0.2, 0.3));
        // The four checks of the unit square, and their repetition in every direction.
        for (i, j) in [(0, 0), (1, 0), (0, 1), (1, 1), (-1, 0), (3, -2), (-5, -7)] {
            for (du, dv, want) in [
                (0.25, 0.25, c0),
                (0.75, 0.25, c1),
                (0.25, 0.75, c1),
                (0.75, 0.75, c0),
            ] {
                let uv = Vec2::new(i as f32 + du, j as f32 + dv);
                assert_eq!(b.eval_rgb(uv.into()), want, "at {uv}");
            }
        }
        // A boundary at 1/2 belongs to the lower check (the test is `> 1/2`).
        assert_eq!(b.eval_rgb(Vec2::new(0.5, 0.5).into()), c0);
        assert_eq!(b.eval_rgb(Vec2::new(0.5, 0.51).into()), c1);
    }

    #[test]
    fn scalar_lookups_pick_the_checks_as_mitsuba_does() {
        let b = board();
        // Mitsuba 3.9: eval_1 at (0.25, 0.25) is color1's channel mean, 0.2.
        assert!((b.eval_scalar(Vec2::new(0.25, 0.25).into()) - 0.2).abs() < 1e-6);
        assert!((b.eval_scalar(Vec2::new(0.75, 0.25).into()) - 0.5).abs() < 1e-6);
    }

    #[test]
    fn to_uv_scales_the_board() {
        let mut b = board();
        b.to_uv = UvTransform::from_matrix3([[4.0, 0.0, 0.0], [0.0, 4.0, 0.0], [0.0, 0.0, 1.0]]);
        // Checks of side 1/8 now.
        assert_eq!(
            b.eval_rgb(Vec2::new(0.0625, 0.0625).into()),
            Rgb::new(0.9, 0.5, 0.1)
        );
        assert_eq!(
            b.eval_rgb(Vec2::new(0.1875, 0.0625).into()),
            Rgb::new(0.1, 0.2, 0.3)
        );
        assert_eq!(Checkerboard::default().mean(), Rgb::splat(0.3));
        assert_eq!(board().max_value(), 0.9);
    }
}
