//! The null BSDF (Mitsuba's `null`): a surface that does not scatter at all. Light passes
//! straight through it, undeviated and unweakened, from both sides. It is what an
//! index-matched boundary of a medium is: the shape only says where the medium begins and
//! ends ([`crate::medium::MediumInterface`]); shadow rays cross it (the volumetric paths of
//! the `vcm` integrator, `src/integrator/vcm/medium_walk.rs`), and crossing it is no
//! scattering event (Mitsuba's `max_depth` does not count it). It takes no parameters.

use super::{BsdfContext, BsdfSample, DeltaBranch, DeltaBranches, Lobes};
use crate::color::Rgb;
use crate::geometry::Vec3;
use crate::plugin::{Properties, Read};

/// The parameters of Mitsuba's `null`: none.
///
#[doc = include_str!("null.md")]
pub const PARAMETERS: &str = include_str!("null.md");

/// A surface that light crosses as if it were not there.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Null;

impl Null {
    /// Mitsuba's `null` from its (empty) description.
    pub fn from_properties(_: &Properties) -> Read<Self> {
        Ok(Self)
    }

    /// Straight through, weight 1 (a null lobe: no density).
    #[inline]
    pub fn sample(&self, wo: Vec3, ctx: BsdfContext) -> Option<BsdfSample> {
        if !ctx.mask.contains(Lobes::PASS_THROUGH) {
            return None;
        }
        Some(BsdfSample {
            wi: -wo,
            weight: Rgb::ONE,
            pdf: 1.0,
            lobe: Lobes::PASS_THROUGH,
            eta: 1.0,
        })
    }

    /// The one direction, straight through.
    pub fn branches(&self, wo: Vec3) -> DeltaBranches {
        let mut out = DeltaBranches::new();
        out.push(DeltaBranch {
            wi: -wo,
            weight: Rgb::ONE,
            lobe: Lobes::PASS_THROUGH,
        });
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::Uniforms;
    use crate::bsdf::testing::check_material;
    use crate::material::Material;

    /// The harness's checks (no density, energy conserved), and the sample goes straight on.
    #[test]
    fn passes_light_straight_through() {
        check_material(&Material::Null(Null), true);
        let wo = Vec3::new(0.3, -0.2, 0.9).normalize();
        let s = Material::Null(Null)
            .sample(
                wo,
                Uniforms {
                    lobe: 0.5,
                    dir: (0.1, 0.7),
                },
                BsdfContext::RADIANCE,
            )
            .unwrap();
        assert_eq!(s.wi, -wo);
        assert_eq!(s.weight, Rgb::ONE);
        assert!(s.is_delta());
        assert_eq!(
            Material::Null(Null).eval(wo, -wo, BsdfContext::RADIANCE),
            Rgb::ZERO
        );
    }
}
