//! Textures: values that vary over a surface, looked up at a hit's [`TexPoint`]: its texture
//! coordinates and, on a mesh, its triangle and barycentric weights.
//!
//! The kinds follow Mitsuba 3's texture plugins, with their parameters and semantics:
//! [`Bitmap`] (`bitmap`: an image file, bilinear or nearest, repeat/mirror/clamp, sRGB decoded
//! unless `raw`), [`Checkerboard`] (`checkerboard`), [`MeshAttribute`] (`mesh_attribute`: a
//! mesh's vertex or face attribute at the hit) and [`RawConstant`] (`rawconstant`). A material does not hold a texture
//! directly but a [`Textured`] value, a constant or a texture, for a colour ([`ColorValue`])
//! or a scalar parameter ([`ScalarValue`]), so an untextured material pays one branch.
//!
//! Texture coordinates come from [`Shape::surface`](crate::geometry::shape::Shape::surface)
//! (Mitsuba's per-shape conventions); `v = 0` is the top row of an image, as in Mitsuba.

pub mod bitmap;
mod cache;
pub mod checkerboard;
mod decode;
mod huge_pages;
mod lookup;
pub mod mesh_attribute;
pub mod raw_constant;
mod texels;

pub use bitmap::{
    Bitmap, BitmapOptions, Channels, FilterType, MAX_TEXELS, TextureError, UnknownName, WrapMode,
};
pub use decode::srgb_to_linear;
pub use lookup::{Lookup, TexPoint, UvTransform};
pub use mesh_attribute::{AttributeUse, MeshAttribute};
pub use raw_constant::RawConstant;
pub use texels::live_texel_bytes;

use crate::color::Rgb;
use crate::geometry::Vec2;
use std::sync::Arc;

/// The luminance textures' scalar lookups use: Mitsuba's coefficients
/// ([`crate::color::mitsuba_luminance`]).
pub use crate::color::mitsuba_luminance as luminance;

/// Mitsuba's `checkerboard`, of two colours that are constants or textures themselves.
pub type Checkerboard = checkerboard::Checkerboard<ColorValue>;

/// A texture: the closed set of kinds.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    /// An image file.
    Bitmap(Bitmap),
    /// Two alternating values on the unit squares of uv.
    Checkerboard(Checkerboard),
    /// A mesh's vertex or face attribute at the hit.
    MeshAttribute(MeshAttribute),
    /// A constant used as given (no colour conversion).
    RawConstant(RawConstant),
}

impl Texture {
    /// The colour at `at` (a one-channel texture gives grey), as Mitsuba's `eval` in its RGB
    /// modes.
    #[inline]
    pub fn eval_rgb(&self, at: TexPoint) -> Rgb {
        match self {
            Texture::Bitmap(b) => b.eval_rgb(at.uv),
            Texture::Checkerboard(c) => c.eval_rgb(at),
            Texture::MeshAttribute(m) => m.eval_rgb(&at.prim),
            Texture::RawConstant(r) => r.eval_rgb(),
        }
    }

    /// The scalar at `uv`, as Mitsuba's `eval_1`: a one-channel texture's value, a colour
    /// texture's luminance.
    #[inline]
    pub fn eval_scalar(&self, at: TexPoint) -> f32 {
        match self {
            Texture::Bitmap(b) => b.eval_scalar(at.uv),
            Texture::Checkerboard(c) => c.eval_scalar(at),
            Texture::MeshAttribute(m) => m.eval_scalar(&at.prim),
            Texture::RawConstant(r) => r.eval_scalar(),
        }
    }

    /// The gradient of [`Self::eval_scalar`] in uv, as Mitsuba's `eval_1_grad` (a bump map's
    /// slopes): a bitmap's bilinear slopes; the other kinds are flat in uv (Mitsuba has no
    /// gradient for them, and caustic's reader refuses them under a bump map as Mitsuba does).
    #[inline]
    pub fn eval_scalar_grad(&self, at: TexPoint) -> Vec2 {
        match self {
            Texture::Bitmap(b) => b.eval_scalar_grad(at.uv),
            Texture::Checkerboard(_) | Texture::MeshAttribute(_) | Texture::RawConstant(_) => {
                Vec2::ZERO
            }
        }
    }

    /// The mean colour over the unit square of uv (for a bitmap, of its texels; Mitsuba's
    /// `mean` is its luminance), for estimates such as an emitter's power.
    pub fn mean(&self) -> Rgb {
        match self {
            Texture::Bitmap(b) => b.mean(),
            Texture::Checkerboard(c) => c.mean(),
            Texture::MeshAttribute(m) => m.mean(),
            Texture::RawConstant(r) => r.eval_rgb(),
        }
    }

    /// The largest value any channel takes anywhere (for bounds such as a BSDF's albedo).
    pub fn max_value(&self) -> f32 {
        match self {
            Texture::Bitmap(b) => b.max_value(),
            Texture::Checkerboard(c) => c.max_value(),
            Texture::MeshAttribute(m) => m.max_value(),
            Texture::RawConstant(r) => r.eval_rgb().max_element(),
        }
    }
}

/// A material parameter: a constant or a texture. The texture is shared (`Arc`): a material
/// is cloned with the scene, the texels are not.
#[derive(Clone, Debug, PartialEq)]
pub enum Textured<T> {
    /// The same value everywhere.
    Constant(T),
    /// Looked up at the hit's texture coordinates.
    Texture(Arc<Texture>),
}

/// A colour parameter (reflectance, emission...).
pub type ColorValue = Textured<Rgb>;

/// A scalar parameter (roughness, a blend weight...).
pub type ScalarValue = Textured<f32>;

impl<T> From<T> for Textured<T> {
    fn from(value: T) -> Self {
        Textured::Constant(value)
    }
}

impl<T> Textured<T> {
    /// A texture parameter.
    pub fn texture(texture: Texture) -> Self {
        Textured::Texture(Arc::new(texture))
    }

    /// Whether the value varies over the surface (so the caller needs texture coordinates).
    pub fn is_textured(&self) -> bool {
        matches!(self, Textured::Texture(_))
    }
}

/// What a [`Textured`] value holds, a colour or a scalar: how a texture gives one.
pub trait TexturedValue: Copy {
    /// The value of `texture` at `at`.
    fn of(texture: &Texture, at: TexPoint) -> Self;
    /// The mean value of `texture`.
    fn mean_of(texture: &Texture) -> Self;
}

impl TexturedValue for Rgb {
    #[inline]
    fn of(texture: &Texture, at: TexPoint) -> Self {
        texture.eval_rgb(at)
    }

    fn mean_of(texture: &Texture) -> Self {
        texture.mean()
    }
}

/// A scalar texture's mean is the luminance of its mean colour.
impl TexturedValue for f32 {
    #[inline]
    fn of(texture: &Texture, at: TexPoint) -> Self {
        texture.eval_scalar(at)
    }

    fn mean_of(texture: &Texture) -> Self {
        luminance(texture.mean())
    }
}

impl<T: TexturedValue> Textured<T> {
    /// The value at `at`.
    #[inline]
    pub fn eval(&self, at: TexPoint) -> T {
        match self {
            Textured::Constant(c) => *c,
            Textured::Texture(t) => T::of(t, at),
        }
    }

    /// The value at `at`, which `at` computes only if the value is a texture.
    #[inline]
    pub fn eval_with(&self, at: impl FnOnce() -> TexPoint) -> T {
        match self {
            Textured::Constant(c) => *c,
            Textured::Texture(t) => T::of(t, at()),
        }
    }

    /// The mean value.
    pub fn mean(&self) -> T {
        match self {
            Textured::Constant(c) => *c,
            Textured::Texture(t) => T::mean_of(t),
        }
    }
}

impl Textured<Rgb> {
    /// As a scalar parameter, as Mitsuba's `eval_1`: a constant colour gives the mean of its
    /// channels (Mitsuba's `rgb` value does), a texture its [`Texture::eval_scalar`].
    pub fn eval_scalar(&self, at: TexPoint) -> f32 {
        match self {
            Textured::Constant(c) => (c.x + c.y + c.z) / 3.0,
            Textured::Texture(t) => t.eval_scalar(at),
        }
    }
}

impl Lookup for Textured<Rgb> {
    #[inline]
    fn eval(&self, at: TexPoint) -> Rgb {
        Textured::<Rgb>::eval(self, at)
    }

    #[inline]
    fn eval_scalar(&self, at: TexPoint) -> f32 {
        Textured::<Rgb>::eval_scalar(self, at)
    }

    fn mean(&self) -> Rgb {
        Textured::<Rgb>::mean(self)
    }

    fn max_value(&self) -> f32 {
        match self {
            Textured::Constant(c) => c.max_element(),
            Textured::Texture(t) => t.max_value(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uv_transforms_map_as_written() {
        let t = UvTransform::from_matrix3([[2.0, 0.0, 0.5], [0.0, 3.0, -1.0], [0.0, 0.0, 1.0]]);
        assert_eq!(t.apply(Vec2::new(1.0, 1.0)), Vec2::new(2.5, 2.0));
        assert!(UvTransform::default().is_identity());
        // A 4×4 loses its z row and column (as Mitsuba 3.9 prints it back: [[2, 0, 9],
        // [0, 1, 9], [0, 0, 1]] for this one).
        let m = [
            [2.0, 0.0, 0.25, 9.0],
            [0.0, 1.0, 0.5, 9.0],
            [0.0, 0.0, 1.0, 9.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        let t = UvTransform::from_matrix4(m);
        assert_eq!(t.rows, [[2.0, 0.0, 9.0], [0.0, 1.0, 9.0]]);
    }

    #[test]
    fn constants_and_textures_evaluate() {
        let c: ColorValue = Rgb::new(0.1, 0.2, 0.3).into();
        assert_eq!(c.eval(TexPoint::ZERO), Rgb::new(0.1, 0.2, 0.3));
        assert!(!c.is_textured());
        let checker = Checkerboard::new(
            Textured::Constant(Rgb::ONE),
            Textured::Constant(Rgb::ZERO),
            UvTransform::IDENTITY,
        );
        let t: ColorValue = Textured::texture(Texture::Checkerboard(checker));
        assert!(t.is_textured());
        assert_eq!(t.eval(Vec2::new(0.25, 0.25).into()), Rgb::ONE);
        assert_eq!(t.eval_with(|| Vec2::new(0.75, 0.25).into()), Rgb::ZERO);
        assert_eq!(t.mean(), Rgb::splat(0.5));
        let s: ScalarValue = 0.3.into();
        assert_eq!(s.eval_with(|| unreachable!()), 0.3);
    }
}
