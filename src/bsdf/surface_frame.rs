//! The frame a material is evaluated in at a hit: the shading frame from the hit's normal (or
//! its texture coordinates and tangents where the material needs them), turned to the viewer
//! for two-sided materials. Apart from the BSDF vocabulary in `bsdf/mod.rs` because it asks the
//! material what it needs, and the materials are built from that vocabulary.

use super::{BsdfContext, BsdfSample, LocalSurface, Uniforms};
use crate::geometry::{Frame, Hit, SurfaceCoords, Vec3};
use crate::material::Material;
use crate::sampling::Rng;
use crate::texture::TexPoint;

/// The local frame a material is evaluated in at a hit, seen from one side.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceFrame {
    /// Shading frame; `frame.n` is the shading normal on the outside (or, flipped, the side the
    /// viewer is on for a two-sided material).
    pub frame: Frame,
    /// The geometric normal on the same side as `frame.n`.
    pub geometric: Vec3,
    /// Whether the frame was turned to the back of a two-sided material. The tangents are kept
    /// and only the normal reversed, so that a local direction on the back is the front one
    /// with `z` negated ([`flip_side`](super::flip_side)), as Mitsuba's `twosided` sees it.
    pub back_side: bool,
    /// The hit's texture coordinates (zero unless the frame was made from them).
    pub at: TexPoint,
    /// The hit's surface derivatives in the front local frame ([`LocalSurface::FLAT`] unless
    /// the frame was made from them).
    pub surface: LocalSurface,
}

impl SurfaceFrame {
    /// The frame at `hit` for light leaving towards `wo_world`; `two_sided` materials are seen
    /// from the viewer's side whichever side that is, others always from the outside.
    #[inline]
    pub fn at(hit: &Hit, wo_world: Vec3, two_sided: bool) -> Self {
        let ns = Self::shading_normal(hit);
        Self::oriented(
            hit,
            Frame::from_normal(ns),
            TexPoint::ZERO,
            LocalSurface::FLAT,
            wo_world,
            two_sided,
        )
    }

    /// The frame at `hit` for `material`, seen towards `wo_world`: where the material has
    /// textured parameters, an anisotropic roughness or a perturbed normal, built from the
    /// hit's texture coordinates and tangents (`surface`, asked for only then), as Mitsuba's
    /// shading frame follows `dpdu`; otherwise as [`Self::at`]. This is the frame integrators
    /// should use: it puts the uv and the surface derivatives into [`Self::context`]. A
    /// perturbed normal (normal and bump maps) is not this frame's: the material turns its
    /// directions into the perturbed frame itself, as Mitsuba's adapters do, so that it
    /// composes with blends and masks and keeps Mitsuba's side tests.
    #[inline]
    pub fn for_material(
        hit: &Hit,
        surface: impl FnOnce() -> SurfaceCoords,
        wo_world: Vec3,
        material: &Material,
    ) -> Self {
        if !material.needs_surface() {
            return Self::at(hit, wo_world, material.two_sided());
        }
        let coords = surface();
        let ns = Self::shading_normal(hit);
        let frame = coords.shading_frame(ns);
        let local = LocalSurface::new(&coords, hit.normal, &frame);
        let at = TexPoint::new(coords.uv, hit.prim);
        Self::oriented(hit, frame, at, local, wo_world, material.two_sided())
    }

    /// The shading normal turned to the side of the geometric one.
    #[inline]
    fn shading_normal(hit: &Hit) -> Vec3 {
        if hit.shading_normal.dot(hit.normal) < 0.0 {
            -hit.shading_normal
        } else {
            hit.shading_normal
        }
    }

    /// `frame` (about the outward shading normal) turned to the viewer for a two-sided
    /// material seen from behind.
    #[inline]
    fn oriented(
        hit: &Hit,
        mut frame: Frame,
        at: TexPoint,
        surface: LocalSurface,
        wo_world: Vec3,
        two_sided: bool,
    ) -> Self {
        let ng = hit.normal;
        let back_side = two_sided && wo_world.dot(ng) < 0.0;
        if back_side {
            frame.n = -frame.n;
        }
        Self {
            frame,
            geometric: if back_side { -ng } else { ng },
            back_side,
            at,
            surface,
        }
    }

    /// The context for a material evaluated in this frame: `base` (the mode and lobes an
    /// integrator asks for) with the side it is seen from.
    #[inline]
    pub fn context(&self, base: BsdfContext) -> BsdfContext {
        BsdfContext {
            back_side: self.back_side,
            at: self.at,
            surface: self.surface,
            ..base
        }
    }

    /// A world direction in the local frame.
    #[inline]
    pub fn to_local(&self, w: Vec3) -> Vec3 {
        self.frame.to_local(w)
    }

    /// A local direction in world space.
    #[inline]
    pub fn to_world(&self, w: Vec3) -> Vec3 {
        self.frame.to_world(w)
    }

    /// Whether the world direction `w` lies on the same side of the geometric surface as its
    /// local form says it does of the shading one. Where the two normals disagree (interpolated
    /// mesh normals), a direction can be above one and below the other; such directions are
    /// given no light, so that light never leaks through a surface.
    #[inline]
    pub fn consistent(&self, w_world: Vec3, w_local: Vec3) -> bool {
        (w_world.dot(self.geometric) > 0.0) == (w_local.z > 0.0)
    }

    /// A direction `material` samples from `wo` in `ctx` with three numbers from `rng`
    /// ([`Uniforms::draw`]), and that direction in the world: none where the material samples
    /// none or the direction is not [`consistent`](Self::consistent). A path's next step.
    #[inline]
    pub fn sample(
        &self,
        material: &Material,
        wo: Vec3,
        ctx: BsdfContext,
        rng: &mut Rng,
    ) -> Option<(BsdfSample, Vec3)> {
        let sample = material.sample(wo, Uniforms::draw(rng), ctx)?;
        let dir = self.to_world(sample.wi);
        self.consistent(dir, sample.wi).then_some((sample, dir))
    }
}
