//! The BSDF interface: how a material scatters light, as the photon pass and every physically
//! based camera pass ask it — sample a direction, evaluate the BSDF for a pair of directions,
//! give the density of a sampled direction — after pbrt-v4's `BxDF` and Mitsuba 3's `BSDF`.
//!
//! Everything here works in the **local shading frame**: `z` is the shading normal, turned to
//! the outside of the surface (the side the geometric normal points to), and both directions,
//! `wo` (towards the viewer, or where a photon came from) and `wi` (towards the light, or where
//! a photon goes), point away from the surface. A direction with `z < 0` is on the inside: for
//! a dielectric that is the denser medium, for a one-sided reflector the black back side.
//! [`SurfaceFrame`] turns world directions into this frame at a hit, flipping it for two-sided
//! materials seen from behind.
//!
//! Values follow pbrt's convention: [`eval`](crate::material::Material::eval) returns the BSDF
//! `f(wo, wi)` without the cosine, [`BsdfSample::weight`] is `f · |cos θi| / pdf`, and delta
//! lobes (perfect mirrors and refractions), which no [`eval`](crate::material::Material::eval)
//! can hit, come only from `sample`, their `pdf` being the probability of choosing the lobe.
//!
//! Light and importance are not transported alike through a refracting interface: radiance is
//! compressed by `η²` when it enters a denser medium, photon power (importance-weighted flux) is
//! not. Every method therefore takes the [`TransportMode`].

pub mod blend;
pub mod bump_map;
pub mod classic;
pub mod conductor;
pub mod dielectric;
pub mod diffuse;
pub mod fresnel;
pub mod mask;
pub mod microfacet;
pub mod normal_map;
pub mod null;
pub mod perturbed;
pub mod plastic;
pub mod principled;
pub mod principled_thin;
pub mod rough_conductor;
pub mod rough_dielectric;
pub mod rough_plastic;
mod surface_frame;
pub mod thin_dielectric;
pub mod two_sided;

pub use surface_frame::SurfaceFrame;

use crate::color::Rgb;
use crate::geometry::{Frame, SurfaceCoords, Vec3};
use crate::sampling::Rng;
use crate::texture::TexPoint;

/// What is being carried along a path.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TransportMode {
    /// Radiance, traced from the camera (`wo` towards the camera).
    #[default]
    Radiance,
    /// Importance, i.e. photon power traced from the lights (`wo` towards the light).
    Importance,
}

/// How the classic (Whitted) model sees a material at one hit: a diffuse colour, a mirror and a
/// refraction weight, and the index of refraction of the refraction
/// ([`crate::material::Material::as_classic`]). The BSDFs whose smooth limit is not just their
/// delta branches give their own, in their own files.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ClassicParts {
    pub(crate) color: Rgb,
    pub(crate) mirror: f32,
    pub(crate) transmit: f32,
    pub(crate) eta: f32,
}

impl ClassicParts {
    /// A black surface: no colour, mirror or refraction.
    pub(crate) const NONE: Self = Self {
        color: Rgb::ZERO,
        mirror: 0.0,
        transmit: 0.0,
        eta: 1.0,
    };

    /// The parts of `a` and `b` blended with weight `w` on `b`: each part mixed, and the index
    /// of refraction of the one whose share of the refraction is the larger (`a`'s on a tie).
    pub(crate) fn blend(a: Self, b: Self, w: f32) -> Self {
        Self {
            color: a.color * (1.0 - w) + b.color * w,
            mirror: a.mirror * (1.0 - w) + b.mirror * w,
            transmit: a.transmit * (1.0 - w) + b.transmit * w,
            eta: if a.transmit * (1.0 - w) >= b.transmit * w {
                a.eta
            } else {
                b.eta
            },
        }
    }

    /// These parts under an opacity `o`: the rest, `1 − o`, passes straight through (index 1),
    /// and the index of refraction stays this one's while its refraction outweighs that.
    pub(crate) fn masked(self, o: f32) -> Self {
        Self {
            color: self.color * o,
            mirror: self.mirror * o,
            transmit: self.transmit * o + (1.0 - o),
            eta: if self.transmit * o > 1.0 - o {
                self.eta
            } else {
                1.0
            },
        }
    }
}

/// The kinds of lobes a BSDF has or a sample came from (a small bit set).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Lobes(u8);

impl Lobes {
    /// No lobe at all (a black surface).
    pub const NONE: Self = Self(0);
    /// Scatters back to the side light came from.
    pub const REFLECTION: Self = Self(1);
    /// Scatters through the surface.
    pub const TRANSMISSION: Self = Self(2);
    /// A lobe spread over the whole hemisphere (Lambertian and its like).
    pub const DIFFUSE: Self = Self(4);
    /// A lobe of finite width around a preferred direction (rough microfacets).
    pub const GLOSSY: Self = Self(8);
    /// A delta lobe: a single direction (smooth mirror or refraction).
    pub const DELTA: Self = Self(16);
    /// Straight through, unchanged (a mask's transparent part): not a scattering event at all.
    pub const NULL: Self = Self(32);
    /// Every lobe (the mask that allows all).
    pub const ALL: Self = Self(63);
    /// The mask of every lobe with a density (diffuse and glossy, both directions).
    pub const NON_DELTA: Self = Self(1 | 2 | 4 | 8);
    /// The mask of every delta and null lobe.
    pub const DELTA_OR_NULL: Self = Self(1 | 2 | 16 | 32);

    /// Diffuse reflection.
    pub const DIFFUSE_REFLECTION: Self = Self(1 | 4);
    /// Diffuse transmission (Lambertian through a thin sheet).
    pub const DIFFUSE_TRANSMISSION: Self = Self(2 | 4);
    /// Glossy reflection.
    pub const GLOSSY_REFLECTION: Self = Self(1 | 8);
    /// Glossy transmission.
    pub const GLOSSY_TRANSMISSION: Self = Self(2 | 8);
    /// Perfect mirror reflection.
    pub const DELTA_REFLECTION: Self = Self(1 | 16);
    /// Perfect refraction.
    pub const DELTA_TRANSMISSION: Self = Self(2 | 16);
    /// Straight through.
    pub const PASS_THROUGH: Self = Self(2 | 32);

    /// Every bit of either.
    #[inline]
    pub const fn union(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }

    /// The bits set in both.
    #[inline]
    pub const fn intersection(self, other: Self) -> Self {
        Self(self.0 & other.0)
    }

    /// Whether every bit of `other` is set in `self`.
    #[inline]
    pub fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// Whether any bit of `other` is set in `self`.
    #[inline]
    pub fn intersects(self, other: Self) -> bool {
        self.0 & other.0 != 0
    }

    /// Whether the set is a single kind of delta (or null) lobe only: nothing an `eval` or a
    /// light sample can reach.
    #[inline]
    pub fn is_delta_only(self) -> bool {
        self.0 != 0 && self.0 & (Self::DIFFUSE.0 | Self::GLOSSY.0) == 0
    }

    /// Whether some lobe has a density (diffuse or glossy), so that light sampling and
    /// multiple importance sampling apply.
    #[inline]
    pub fn has_density(self) -> bool {
        self.intersects(Self(Self::DIFFUSE.0 | Self::GLOSSY.0))
    }
}

impl std::ops::BitOr for Lobes {
    type Output = Self;
    #[inline]
    fn bitor(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }
}

impl std::ops::BitOrAssign for Lobes {
    #[inline]
    fn bitor_assign(&mut self, other: Self) {
        self.0 |= other.0;
    }
}

/// The uniform numbers in [0, 1) one BSDF sample takes: one value, so that every sampler, and
/// every composite passing them on to the material it chose, takes them alike.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Uniforms {
    /// Chooses among the lobes (a composite rescales it for the part it chose).
    pub lobe: f32,
    /// Places the direction in the chosen lobe.
    pub dir: (f32, f32),
}

impl Uniforms {
    /// Three numbers from `rng`, the lobe's first: the order the integrators have always drawn
    /// them in, which every render depends on.
    #[inline]
    pub fn draw(rng: &mut Rng) -> Self {
        let lobe = rng.next_f32();
        let dir = (rng.next_f32(), rng.next_f32());
        Self { lobe, dir }
    }
}

/// A direction drawn from a BSDF.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfSample {
    /// The sampled direction, in the local frame, pointing away from the surface.
    pub wi: Vec3,
    /// `f(wo, wi) · |cos θi| / pdf`: what a path's throughput is multiplied by.
    pub weight: Rgb,
    /// The density of `wi` in solid angle, or for a delta lobe the probability of choosing it.
    pub pdf: f32,
    /// The lobe the direction came from (one of the `Lobes` constants).
    pub lobe: Lobes,
    /// For a transmission, the relative index of refraction `η_t / η_i` across the surface in
    /// the direction of travel of `wi` (1 for a reflection): a path's radiance scale.
    pub eta: f32,
}

impl BsdfSample {
    /// A sample of `lobe` with no change of index (η = 1: a reflection, or a pass through a
    /// thin sheet), none unless `weight` is finite: a sampler's last step, where a weight
    /// `f · |cos θi| / pdf` that overflowed is refused.
    #[inline]
    pub fn if_finite(wi: Vec3, weight: Rgb, pdf: f32, lobe: Lobes) -> Option<Self> {
        weight.is_finite().then_some(BsdfSample {
            wi,
            weight,
            pdf,
            lobe,
            eta: 1.0,
        })
    }

    /// Whether the sample came from a delta or null lobe (no density to weigh by MIS).
    #[inline]
    pub fn is_delta(&self) -> bool {
        self.lobe.intersects(Lobes(Lobes::DELTA.0 | Lobes::NULL.0))
    }
}

/// What a BSDF is asked besides the two directions: what is transported, which of its lobes
/// may answer (Mitsuba's `BSDFContext`; an integrator that handles the delta lobes by itself
/// samples the others alone, with the density of that choice), and where on the surface the
/// hit is: its texture coordinates (for textured parameters), its surface derivatives (for bump
/// maps) and which side of a two-sided material it is seen from. Integrators get the last
/// three from the hit's frame, [`SurfaceFrame::context`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BsdfContext {
    /// Radiance or importance.
    pub mode: TransportMode,
    /// The lobes that may be sampled and evaluated.
    pub mask: Lobes,
    /// Whether the local frame was turned to the back of a two-sided material
    /// ([`SurfaceFrame::back_side`]): a two-sided material with different front and back
    /// BSDFs answers with its back one, a one-sided BSDF nested in a two-sided one is black.
    pub back_side: bool,
    /// The hit's texture coordinates, at which textured parameters are looked up (zero where
    /// the material has none: [`Material::needs_surface`](crate::material::Material::needs_surface)).
    pub at: TexPoint,
    /// The hit's surface derivatives in the local frame (a flat `u`, `v` frame where the
    /// material needs none).
    pub surface: LocalSurface,
}

/// The surface at a hit seen from its local shading frame (the front one, the outward shading
/// normal as `z`, whichever side the material is seen from): `∂p/∂u`, `∂p/∂v` and the
/// geometric normal. A bump map bends the shading normal with them, as Mitsuba's `bumpmap`
/// does with `si.dp_du`, `si.dp_dv` and `si.n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalSurface {
    /// ∂p/∂u, local.
    pub dpdu: Vec3,
    /// ∂p/∂v, local.
    pub dpdv: Vec3,
    /// The geometric normal on the outside, local.
    pub ng: Vec3,
}

impl LocalSurface {
    /// A plane with unit derivatives along the frame's tangents and no shading normal of its
    /// own (the context's default).
    pub const FLAT: Self = Self {
        dpdu: Vec3::X,
        dpdv: Vec3::Y,
        ng: Vec3::Z,
    };

    /// The derivatives of `coords` and the geometric normal `ng` (world space) in `frame`.
    pub fn new(coords: &SurfaceCoords, ng: Vec3, frame: &Frame) -> Self {
        Self {
            dpdu: frame.to_local(coords.dpdu),
            dpdv: frame.to_local(coords.dpdv),
            ng: frame.to_local(ng),
        }
    }
}

impl Default for BsdfContext {
    fn default() -> Self {
        Self::RADIANCE
    }
}

impl BsdfContext {
    /// For camera paths, every lobe.
    pub const RADIANCE: Self = Self {
        mode: TransportMode::Radiance,
        mask: Lobes::ALL,
        back_side: false,
        at: TexPoint::ZERO,
        surface: LocalSurface::FLAT,
    };
    /// For photon paths, every lobe.
    pub const IMPORTANCE: Self = Self {
        mode: TransportMode::Importance,
        mask: Lobes::ALL,
        back_side: false,
        at: TexPoint::ZERO,
        surface: LocalSurface::FLAT,
    };

    /// The same, with only the lobes in `mask`.
    pub const fn only(self, mask: Lobes) -> Self {
        Self { mask, ..self }
    }

    /// The same, seen from the front (for a nested material once its parent has dealt with
    /// the side).
    #[inline]
    pub fn front(self) -> Self {
        Self {
            back_side: false,
            ..self
        }
    }
}

/// One of a delta BSDF's directions with its full weight (not divided by a choice
/// probability), for integrators that follow every delta lobe at once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeltaBranch {
    /// Direction, local frame.
    pub wi: Vec3,
    /// `f · |cos θi|` integrated over the delta: the fraction of light carried.
    pub weight: Rgb,
    /// The lobe.
    pub lobe: Lobes,
}

/// The delta directions of a material (a mirror has one, glass two, a blend or mask of such
/// more): a small set without allocation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeltaBranches {
    items: [DeltaBranch; Self::CAPACITY],
    len: usize,
}

impl Default for DeltaBranches {
    fn default() -> Self {
        Self::new()
    }
}

impl DeltaBranches {
    /// The most branches kept; beyond it (nested blends of blends), a branch joins the kept
    /// one closest in direction, so that no light is lost.
    pub const CAPACITY: usize = 6;

    /// No branch.
    pub const fn new() -> Self {
        Self {
            items: [DeltaBranch {
                wi: Vec3::ZERO,
                weight: Rgb::ZERO,
                lobe: Lobes::NONE,
            }; Self::CAPACITY],
            len: 0,
        }
    }

    /// Adds a branch: one of the same direction and lobe is merged into (a blend of two
    /// mirrors mirrors once); a branch that carries nothing is left out.
    pub fn push(&mut self, branch: DeltaBranch) {
        if branch.weight.max_element() <= 0.0 || !branch.weight.is_finite() {
            return;
        }
        let same = self.items[..self.len]
            .iter()
            .position(|b| b.lobe == branch.lobe && (b.wi - branch.wi).length_squared() < 1e-12);
        if let Some(i) = same {
            self.items[i].weight += branch.weight;
        } else if self.len < Self::CAPACITY {
            self.items[self.len] = branch;
            self.len += 1;
        } else {
            let closest = (0..self.len)
                .max_by(|&a, &b| {
                    self.items[a]
                        .wi
                        .dot(branch.wi)
                        .total_cmp(&self.items[b].wi.dot(branch.wi))
                })
                .unwrap_or(0);
            self.items[closest].weight += branch.weight;
        }
    }

    /// Every branch of `other`, its weight scaled by `scale` and its direction mapped by `map`.
    pub fn extend_scaled(&mut self, other: &Self, scale: f32, map: impl Fn(Vec3) -> Vec3) {
        for b in other.iter() {
            self.push(DeltaBranch {
                wi: map(b.wi),
                weight: b.weight * scale,
                lobe: b.lobe,
            });
        }
    }

    /// The branches.
    #[inline]
    pub fn iter(&self) -> std::slice::Iter<'_, DeltaBranch> {
        self.items[..self.len].iter()
    }

    /// How many there are.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is none.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

impl FromIterator<DeltaBranch> for DeltaBranches {
    fn from_iter<I: IntoIterator<Item = DeltaBranch>>(iter: I) -> Self {
        let mut out = Self::new();
        for b in iter {
            out.push(b);
        }
        out
    }
}

/// The BSDF interface as a material made of materials asks it of the ones it holds. The
/// composites — [`blend`], [`mask`], [`two_sided`], [`normal_map`] and [`bump_map`] — are
/// generic over it, and [`Material`](crate::material::Material), the closed set that holds
/// them, implements it with its own methods (documented there).
///
/// Why a trait: `Material` and its composites are one recursive type (a blend holds
/// materials and is one). Were the composites to name `Material`, the set and each of them
/// would import the other, a circle; putting them all in one file would make one file of
/// the seven. With this interface beside the BSDF vocabulary, each composite imports only
/// it and the set imports the composites: one way, and each composite is still one small
/// file that can be tested with any `Material` inside. The set is the only implementor, so
/// every composite is compiled for it alone, exactly as if it named it.
pub trait Bsdf {
    /// The kinds of lobes it has.
    fn lobes(&self) -> Lobes;
    /// Whether it is seen from the viewer's side whichever side that is.
    fn two_sided(&self) -> bool;
    /// `f(wo, wi)` in the local frame, without the cosine; zero for delta lobes.
    fn eval(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> Rgb;
    /// The density, in solid angle, with which [`Self::sample`] returns `wi`.
    fn pdf(&self, wo: Vec3, wi: Vec3, ctx: BsdfContext) -> f32;
    /// A direction drawn in proportion (as nearly as it can) to `f · |cos θi|`.
    fn sample(&self, wo: Vec3, u: Uniforms, ctx: BsdfContext) -> Option<BsdfSample>;
    /// Every delta direction with its full weight.
    fn delta_branches(&self, wo: Vec3, ctx: BsdfContext) -> DeltaBranches;
}

/// The local direction seen from the other side of the surface (the z axis reversed): how a
/// two-sided material's back side, or a one-sided material nested in it, sees a direction.
#[inline]
pub fn flip_side(w: Vec3) -> Vec3 {
    Vec3::new(w.x, w.y, -w.z)
}

/// The cosine of a local direction with the shading normal.
#[inline]
pub fn cos_theta(w: Vec3) -> f32 {
    w.z
}

/// Whether two local directions lie on the same side of the surface.
#[inline]
pub fn same_hemisphere(a: Vec3, b: Vec3) -> bool {
    a.z * b.z > 0.0
}

/// Mirror reflection in the local frame.
#[inline]
pub fn reflect_local(w: Vec3) -> Vec3 {
    Vec3::new(-w.x, -w.y, w.z)
}

/// Refraction of the local direction `w` (pointing away from the surface, on either side)
/// through the smooth interface whose inside has relative index `eta = η_inside / η_outside`;
/// returns the refracted direction (on the other side) and the relative index `η_t / η_i` it
/// crossed, or `None` under total internal reflection.
#[inline]
pub fn refract_local(w: Vec3, eta: f32) -> Option<(Vec3, f32)> {
    let cos_i = w.z;
    // η_t / η_i: entering the inside when `w` is outside.
    let etap = if cos_i > 0.0 { eta } else { 1.0 / eta };
    let sin2_i = (1.0 - cos_i * cos_i).max(0.0);
    let sin2_t = sin2_i / (etap * etap);
    if sin2_t >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let wt = Vec3::new(
        -w.x / etap,
        -w.y / etap,
        if cos_i > 0.0 { -cos_t } else { cos_t },
    );
    Some((wt, etap))
}

#[cfg(test)]
pub(crate) mod testing;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn local_refraction_obeys_snell_and_reverses() {
        let eta = 1.5;
        for theta in [0.0f32, 20.0, 45.0, 80.0] {
            let t = theta.to_radians();
            let w = Vec3::new(t.sin(), 0.0, t.cos());
            let (wt, etap) = refract_local(w, eta).unwrap();
            assert!((etap - 1.5).abs() < 1e-6);
            assert!(wt.z < 0.0);
            let sin_t = (wt.x * wt.x + wt.y * wt.y).sqrt();
            assert!((t.sin() - 1.5 * sin_t).abs() < 1e-5, "{theta}");
            assert!((wt.length() - 1.0).abs() < 1e-5);
            // Back out again: the way it came, reversed.
            let (back, etap_back) = refract_local(wt, eta).unwrap();
            assert!((etap_back - 1.0 / 1.5).abs() < 1e-6);
            assert!((back - w).length() < 1e-5, "{back} vs {w}");
        }
        // Mitsuba's oracle: 80° incidence onto η = 1.5 refracts to 41.0364°.
        let t = 80f32.to_radians();
        let (wt, _) = refract_local(Vec3::new(t.sin(), 0.0, t.cos()), 1.5).unwrap();
        let angle = (-wt.z).acos().to_degrees();
        assert!((angle - 41.036_41).abs() < 1e-3, "{angle}");
        // Total internal reflection from inside past the critical angle (41.8°).
        let t = 45f32.to_radians();
        assert!(refract_local(Vec3::new(t.sin(), 0.0, -t.cos()), 1.5).is_none());
    }

    #[test]
    fn lobe_sets_answer_as_sets() {
        let l = Lobes::DIFFUSE_REFLECTION | Lobes::DELTA_TRANSMISSION;
        assert!(l.contains(Lobes::DIFFUSE));
        assert!(l.has_density());
        assert!(!l.is_delta_only());
        assert!(Lobes::DELTA_REFLECTION.is_delta_only());
        assert!((Lobes::DELTA_REFLECTION | Lobes::DELTA_TRANSMISSION).is_delta_only());
        assert!(!Lobes::NONE.is_delta_only());
        assert!(!Lobes::NONE.has_density());
    }
}
