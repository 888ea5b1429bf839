//! What a normal map and a bump map share (Mitsuba 3.9's `PerturbedBSDF`): a nested material
//! evaluated in a shading frame whose normal the map bends, with Mitsuba's side tests, its
//! `flip_invalid_normals` and its shadowing term for the bump terminator.
//!
//! The map gives a perturbed normal in the local frame of the unperturbed shading normal. The
//! perturbed frame is built about it (its first tangent the local `x` made orthogonal to it),
//! the directions are turned into that frame and the nested material asked there. A direction
//! must lie on the same side of both frames' surfaces to receive light (Mitsuba tests the
//! direction towards the light, `wi` here). Mitsuba's `eval` includes the cosine of the
//! perturbed frame; caustic's `eval` excludes the cosine, which integrators take in the
//! unperturbed frame, so the value returned here is the nested `f` times
//! `|cos θi'| / |cos θi|`. The perturbed frame is a rotation of the local one, so densities in
//! solid angle, and the sample weights `f · |cos| / pdf`, carry over unchanged.
//!
//! These adapters are not reciprocal, exactly as Mitsuba's are not: the side test and the
//! shadowing term look at `wi` only, and the frame's flip at `wo` only.

use super::{Bsdf, BsdfContext, BsdfSample, DeltaBranch, DeltaBranches, Uniforms, flip_side};
use crate::color::Rgb;
use crate::geometry::{Frame, Vec3};
use crate::plugin::{Nested, Properties, Read};

/// The switches Mitsuba's normal and bump maps share, with its defaults (both on).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PerturbOptions {
    /// Mitsuba's `flip_invalid_normals`: where the viewer is on the other side of the
    /// perturbed normal than of the unperturbed one, the perturbed normal is mirrored about
    /// the unperturbed one (Schüssler et al. 2017), so that the viewer sees its front.
    pub flip_invalid_normals: bool,
    /// Mitsuba's `use_shadowing_function`: the shadowing term of Estevez et al. (2019), which
    /// darkens light arriving at grazing angles where the normal is bent most (the bump
    /// terminator).
    pub shadowing: bool,
}

impl PerturbOptions {
    /// The one material nested in a normal or bump map's description, and the switches the
    /// description gives, each on by default.
    pub fn with_nested<M>(p: &Properties, nested: Vec<Nested<M>>) -> Read<(M, Self)> {
        let plugin = &p.type_name;
        let [material] = p.exactly(
            nested,
            &format!("a \"{plugin}\" holds one <bsdf>; this is a second"),
            &format!("a \"{plugin}\" needs the <bsdf> whose shading normal it bends"),
        )?;
        let options = Self {
            flip_invalid_normals: p.boolean("flip_invalid_normals", true)?,
            shadowing: p.boolean("use_shadowing_function", true)?,
        };
        Ok((material, options))
    }
}

impl Default for PerturbOptions {
    fn default() -> Self {
        Self {
            flip_invalid_normals: true,
            shadowing: true,
        }
    }
}

/// The tangent of a local direction's angle to the normal, squared (infinite on the horizon).
#[inline]
fn tan2_theta(w: Vec3) -> f32 {
    let c2 = w.z * w.z;
    (1.0 - c2).max(0.0) / c2
}

/// Estevez et al.'s shadowing of light from the local direction `w` on a surface whose normal
/// is bent to the local `n`: 1 where the normal is not bent or the light is overhead, falling
/// to 0 at the horizon.
#[inline]
pub fn shadow_terminator(n: Vec3, w: Vec3) -> f32 {
    let alpha2 = (0.125 * tan2_theta(n)).min(1.0);
    if alpha2 <= 0.0 {
        return 1.0;
    }
    2.0 / (1.0 + (1.0 + alpha2 * tan2_theta(w)).sqrt())
}

/// The perturbed frame, in the local frame, for the unnormalised perturbed normal `n` seen
/// from `wo`, as Mitsuba builds it: flipped towards the viewer (with `flip_invalid_normals`),
/// normalised (the unperturbed normal where `n` has no length), its first tangent `x` made
/// orthogonal to it (or `y` where that fails).
pub fn perturbed_frame(n: Vec3, wo: Vec3, options: PerturbOptions) -> Frame {
    let mut n = n;
    if options.flip_invalid_normals && wo.z * wo.dot(n) <= 0.0 {
        n = Vec3::new(-n.x, -n.y, n.z);
    }
    let len2 = n.length_squared();
    let n = if len2 > 0.0 && len2.is_finite() {
        n / len2.sqrt()
    } else {
        Vec3::Z
    };
    let s = Vec3::X - n * n.x;
    let len2 = s.length_squared();
    let s = if len2 > 0.0 && len2.is_finite() {
        s / len2.sqrt()
    } else {
        Vec3::Y
    };
    Frame {
        s,
        t: n.cross(s),
        n,
    }
}

/// A nested material evaluated in a perturbed frame: the frame, and whether the directions
/// came in turned to the back of a two-sided material.
pub struct Perturbed<'a, M> {
    /// The perturbed frame, in the front local frame.
    frame: Frame,
    /// The material under the map.
    nested: &'a M,
    options: PerturbOptions,
    /// Whether the caller's directions are the front ones with `z` reversed.
    back: bool,
}

impl<'a, M: Bsdf> Perturbed<'a, M> {
    /// The adapter for `nested` under the perturbed normal `n` (front local frame, not
    /// normalised), for light leaving towards `wo` (in the caller's frame, `ctx`).
    pub fn new(
        nested: &'a M,
        n: Vec3,
        wo: Vec3,
        ctx: BsdfContext,
        options: PerturbOptions,
    ) -> Self {
        let back = ctx.back_side;
        let wo = if back { flip_side(wo) } else { wo };
        Self {
            frame: perturbed_frame(n, wo, options),
            nested,
            options,
            back,
        }
    }

    /// A caller's direction in the front local frame.
    #[inline]
    fn front(&self, w: Vec3) -> Vec3 {
        if self.back { flip_side(w) } else { w }
    }

    /// A front local direction in the caller's frame.
    #[inline]
    fn caller(&self, w: Vec3) -> Vec3 {
        if self.back { flip_side(w) } else { w }
    }

    /// How the nested material sees the perturbed `wo`: a two-sided one from the side `wo` is
    /// on (with its directions turned and the context saying so), a one-sided one from the
    /// front. Returns the context and whether directions are turned.
    #[inline]
    fn nested_view(&self, wo_p: Vec3, ctx: BsdfContext) -> (BsdfContext, bool) {
        let turned = self.nested.two_sided() && wo_p.z < 0.0;
        (
            BsdfContext {
                back_side: turned,
                ..ctx
            },
            turned,
        )
    }

    /// The shadowing of light from the front local direction `wi`.
    #[inline]
    fn shadow(&self, wi: Vec3) -> f32 {
        if self.options.shadowing {
            shadow_terminator(self.frame.n, wi)
        } else {
            1.0
        }
    }

    /// The perturbed forms of a front local direction, if it lies on the same side of both
    /// surfaces.
    #[inline]
    fn perturbed_wi(&self, wi: Vec3) -> Option<Vec3> {
        let wi_p = self.frame.to_local(wi);
        (wi.z * wi_p.z > 0.0).then_some(wi_p)
    }

    /// `f(wo, wi)` without the unperturbed cosine (see the module's notes).
    pub fn eval(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> Rgb {
        let (wo, wi) = (self.front(wo), self.front(wi));
        let Some(wi_p) = self.perturbed_wi(wi) else {
            return Rgb::ZERO;
        };
        let wo_p = self.frame.to_local(wo);
        let (ctx, turned) = self.nested_view(wo_p, ctx);
        let turn = |w| if turned { flip_side(w) } else { w };
        let f = self.nested.eval(turn(wo_p), turn(wi_p), ctx);
        f * (wi_p.z.abs() / wi.z.abs() * self.shadow(wi))
    }

    /// The density of [`Self::sample`] at `wi`.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> f32 {
        let (wo, wi) = (self.front(wo), self.front(wi));
        let Some(wi_p) = self.perturbed_wi(wi) else {
            return 0.0;
        };
        let wo_p = self.frame.to_local(wo);
        let (ctx, turned) = self.nested_view(wo_p, ctx);
        let turn = |w| if turned { flip_side(w) } else { w };
        self.nested.pdf(turn(wo_p), turn(wi_p), ctx)
    }

    /// A direction from the nested material's sampler, turned back from the perturbed frame;
    /// none where it lands on the wrong side of the unperturbed surface.
    pub fn sample(&self, wo: Vec3, u: Uniforms, ctx: BsdfContext) -> Option<BsdfSample> {
        let wo_p = self.frame.to_local(self.front(wo));
        let (ctx, turned) = self.nested_view(wo_p, ctx);
        let turn = |w| if turned { flip_side(w) } else { w };
        let mut s = self.nested.sample(turn(wo_p), u, ctx)?;
        let wi_p = turn(s.wi);
        let wi = self.frame.to_world(wi_p);
        if wi_p.z * wi.z <= 0.0 {
            return None;
        }
        s.weight *= self.shadow(wi);
        if s.weight.max_element() <= 0.0 {
            return None;
        }
        s.wi = self.caller(wi);
        Some(s)
    }

    /// The nested material's delta directions, turned back from the perturbed frame (those on
    /// the wrong side of the unperturbed surface left out).
    pub fn delta_branches(&self, wo: Vec3, ctx: BsdfContext) -> DeltaBranches {
        let wo_p = self.frame.to_local(self.front(wo));
        let (ctx, turned) = self.nested_view(wo_p, ctx);
        let turn = |w| if turned { flip_side(w) } else { w };
        let mut out = DeltaBranches::new();
        for b in self.nested.delta_branches(turn(wo_p), ctx).iter() {
            let wi_p = turn(b.wi);
            let wi = self.frame.to_world(wi_p);
            if wi_p.z * wi.z > 0.0 {
                out.push(DeltaBranch {
                    wi: self.caller(wi),
                    weight: b.weight * self.shadow(wi),
                    lobe: b.lobe,
                });
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plugin::{Format, Kind, Site};

    #[test]
    fn a_map_holds_one_material_and_says_which_when_it_does_not() {
        let site = |offset| Site {
            file: 0,
            offset,
            field: String::new(),
        };
        let nested = |n: usize| -> Vec<Nested<usize>> {
            (0..n)
                .map(|i| Nested {
                    value: i,
                    site: site(10 + i),
                    label: format!("material {i}"),
                })
                .collect()
        };
        for plugin in ["normalmap", "bumpmap"] {
            let p = Properties::new(Format::Mitsuba, Kind::Bsdf, plugin, String::new(), site(0));
            let (material, options) = PerturbOptions::with_nested(&p, nested(1)).unwrap();
            assert_eq!((material, options), (0, PerturbOptions::default()));
            let none = PerturbOptions::with_nested(&p, nested(0)).unwrap_err();
            assert_eq!(none.site, site(0));
            assert_eq!(
                none.message,
                format!("a \"{plugin}\" needs the <bsdf> whose shading normal it bends")
            );
            // The second material is the one the message points at.
            let two = PerturbOptions::with_nested(&p, nested(2)).unwrap_err();
            assert_eq!(two.site, site(11));
            assert_eq!(
                two.message,
                format!("a \"{plugin}\" holds one <bsdf>; this is a second")
            );
        }
    }

    #[test]
    fn shadowing_is_one_for_unbent_normals_and_overhead_light() {
        let bent = Vec3::new(0.3, 0.0, 1.0).normalize();
        assert_eq!(shadow_terminator(Vec3::Z, Vec3::new(0.9, 0.0, 0.1)), 1.0);
        assert!((shadow_terminator(bent, Vec3::Z) - 1.0).abs() < 1e-6);
        let mut last = 1.0;
        for deg in [10.0f32, 40.0, 70.0, 85.0, 89.9] {
            let t = deg.to_radians();
            let g = shadow_terminator(bent, Vec3::new(t.sin(), 0.0, t.cos()));
            assert!(g < last && g > 0.0, "{deg}: {g}");
            last = g;
        }
        assert_eq!(shadow_terminator(bent, Vec3::X), 0.0);
    }

    #[test]
    fn perturbed_frames_are_orthonormal_and_face_the_viewer() {
        let opts = PerturbOptions::default();
        for n in [
            Vec3::new(0.3, -0.2, 0.9),
            Vec3::new(2.0, 1.0, 0.5),
            Vec3::Z,
            Vec3::X,
            Vec3::ZERO,
        ] {
            let wo = Vec3::new(-0.8, 0.1, 0.59).normalize();
            let f = perturbed_frame(n, wo, opts);
            for (a, b) in [(f.s, f.t), (f.t, f.n), (f.n, f.s)] {
                assert!(a.dot(b).abs() < 1e-5);
            }
            for v in [f.s, f.t, f.n] {
                assert!((v.length() - 1.0).abs() < 1e-5);
            }
            assert!(f.n.dot(wo) > 0.0 || n.length() == 0.0, "{n}: {f:?}");
        }
        // Without the flip the normal stays where the map put it.
        let n = Vec3::new(0.9, 0.0, 0.2);
        let wo = Vec3::new(-0.9, 0.0, 0.1).normalize();
        let off = PerturbOptions {
            flip_invalid_normals: false,
            ..opts
        };
        assert!(perturbed_frame(n, wo, off).n.dot(wo) < 0.0);
    }
}
