//! The vocabulary every texture kind speaks, below the [`Texture`](super::Texture) set that
//! dispatches to the kinds: where a texture is looked up ([`TexPoint`]), the map of texture
//! coordinates before a lookup ([`UvTransform`]), and what a kind may look up in a nested
//! value ([`Lookup`]: a checkerboard's checks are constants or textures themselves). Kept apart
//! from `mod.rs` so that the kinds never import the set that holds them.

use crate::color::Rgb;
use crate::geometry::{Prim, Vec2};

/// Where on a surface a texture is looked up: the hit's texture coordinates and, for a hit on
/// a mesh, its triangle and barycentric weights (which a [`MeshAttribute`](super::MeshAttribute) reads; every other
/// texture reads `uv` alone).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TexPoint {
    /// Texture coordinates.
    pub uv: Vec2,
    /// The triangle hit and the weights of its corners (zero off a mesh).
    pub prim: Prim,
}

impl TexPoint {
    /// The origin of uv, off any mesh (where a material has no textures).
    pub const ZERO: Self = Self {
        uv: Vec2::ZERO,
        prim: Prim {
            index: 0,
            b: [0.0; 2],
        },
    };

    /// At `uv` on `prim`.
    #[inline]
    pub fn new(uv: Vec2, prim: Prim) -> Self {
        Self { uv, prim }
    }
}

impl From<Vec2> for TexPoint {
    /// At `uv`, off any mesh.
    #[inline]
    fn from(uv: Vec2) -> Self {
        Self {
            uv,
            prim: Prim::default(),
        }
    }
}

/// An affine map of texture coordinates, applied before a lookup (Mitsuba's `to_uv`):
/// `uv' = A uv + b`, stored as the two rows `[a00, a01, b0]`, `[a10, a11, b1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    /// The rows of the 2×3 affine matrix.
    pub rows: [[f32; 3]; 2],
}

impl Default for UvTransform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl UvTransform {
    /// The identity.
    pub const IDENTITY: Self = Self {
        rows: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
    };

    /// From a 3×3 matrix acting on `(u, v, 1)` (rows): its first two rows; the third, which
    /// an affine map has as `(0, 0, 1)`, is ignored, as Mitsuba's `transform_affine` does.
    pub fn from_matrix3(m: [[f32; 3]; 3]) -> Self {
        Self { rows: [m[0], m[1]] }
    }

    /// From a 4×4 matrix (rows), as Mitsuba 3 reduces a `<transform name="to_uv">` written
    /// with 3D operations: the row and column of z are dropped, leaving the x–y block and the
    /// translation. So `<scale x=".." y=".."/>`, `<rotate z="1" ..>` and
    /// `<translate x=".." y=".."/>` act on uv as they read.
    pub fn from_matrix4(m: [[f32; 4]; 4]) -> Self {
        Self {
            rows: [[m[0][0], m[0][1], m[0][3]], [m[1][0], m[1][1], m[1][3]]],
        }
    }

    /// `uv` mapped.
    #[inline]
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        let [a, b] = self.rows;
        Vec2::new(
            a[0] * uv.x + a[1] * uv.y + a[2],
            b[0] * uv.x + b[1] * uv.y + b[2],
        )
    }

    /// Whether this is the identity (so the lookup can skip it).
    pub fn is_identity(&self) -> bool {
        *self == Self::IDENTITY
    }
}

/// A value a texture kind nests (a checkerboard's checks): looked up where the kind is. The
/// set's [`ColorValue`](super::ColorValue) is the one implementation; the kinds are generic
/// over it so that they need not name the set that holds them.
pub trait Lookup {
    /// The colour at `at`.
    fn eval(&self, at: TexPoint) -> Rgb;
    /// The scalar at `at`, as Mitsuba's `eval_1`.
    fn eval_scalar(&self, at: TexPoint) -> f32;
    /// The mean colour over the unit square of uv.
    fn mean(&self) -> Rgb;
    /// The largest value any channel takes anywhere.
    fn max_value(&self) -> f32;
}
