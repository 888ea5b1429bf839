//! A two-sided material (Mitsuba's `twosided`): one BSDF on the front and one on the back (the
//! same one when only one is given), each seen as from its own front. The hit's frame is turned
//! to the viewer's side ([`super::SurfaceFrame::at`]) and the context says which side that was
//! ([`super::BsdfContext::back_side`]); the back BSDF then sees directions with `z` reversed,
//! as Mitsuba's adapter hands them on. Like Mitsuba's, it holds no transmitting BSDF (the two
//! sides would disagree about what lies behind).
//!
//! | Mitsuba parameter | here |
//! | --- | --- |
//! | first nested `<bsdf>` | [`TwoSided::front`] |
//! | second nested `<bsdf>` (optional) | [`TwoSided::back`] |

use super::BsdfContext;
use crate::material::Material;

/// Different (or the same) materials on the two sides.
#[derive(Clone, Debug, PartialEq)]
pub struct TwoSided {
    /// The material on the side the outward normal points to.
    pub front: Material,
    /// The material on the other side.
    pub back: Material,
}

impl TwoSided {
    /// The same material on both sides.
    pub fn both(material: Material) -> Self {
        Self {
            front: material.clone(),
            back: material,
        }
    }

    /// The material seen in `ctx`, and the context to ask it in (seen from its own front).
    #[inline]
    pub fn side(&self, ctx: BsdfContext) -> (&Material, BsdfContext) {
        if ctx.back_side {
            (&self.back, ctx.front())
        } else {
            (&self.front, ctx)
        }
    }
}
