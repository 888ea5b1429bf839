//! The multiple-importance weights of the combined integrator, computed along the whole path.
//!
//! A path of `n` vertices `v_0` (on a light) … `v_{n−1}` (the camera) can be sampled by every
//! technique listed in [`Technique`]. Each vertex keeps two densities, both per unit area at
//! the vertex (per unit solid angle for a vertex at infinity): `fwd`, with which the light's
//! side samples it (from `v_{i−1}`, or the light's own emission for `v_0`), and `rev`, with
//! which the camera's side does (from `v_{i+1}`, or the camera itself for `v_{n−1}`). The
//! density of the whole path under a technique is the product of its two sub-paths' densities
//! (Veach 1997, §10.2), and merging at `v_i` adds the light side's density of `v_i` itself and
//! the factor `η = π r² N` (the disc a photon may land in, and the `N` light paths a camera
//! path merges with: Georgiev et al. 2012, §4). The weight is the power heuristic over the
//! techniques the scene has switched on:
//!
//! ```text
//! w_T = p_T² / Σ_{T′ on, possible} p_T′²
//! ```
//!
//! Computed so, rather than by the recursive partial sums of SmallVCM, every subset of
//! techniques is one mask over the same sum (`--techniques`), and a technique that cannot sample
//! the path — a connection at a delta vertex, a hit on a point light, light tracing towards a
//! thin lens — is simply left out of it. A path is a few vertices long, so the walk costs
//! little beside the rays that found it.
//!
//! Densities of delta scatterings (mirrors, smooth glass) are Diracs: the vertex after one is
//! stored with density 1 on both sides, as pbrt-v4's `remap0` does, so that they cancel in every
//! ratio; no technique connects or merges at a delta vertex.
//!
//! Merging at `v_i` is a technique only where the light path reached `v_i` from a delta
//! scattering (`v_{i−1}` delta): exactly the vertices no connection can reach from the light's
//! side, the caustic photons of the progressive integrator. Everywhere else a connection or
//! light tracing samples the same path without the merging radius's bias, and leaving merging
//! out there keeps its grid to the photons that matter: on the Cornell box with its glass
//! ball, merging at every light vertex cost seven times the pass time of the progressive
//! integrator, most of it on diffuse interreflection the connections already rendered well.

use crate::scene::Techniques;

/// A vertex's two densities (see the module documentation) and whether it scattered by a
/// delta lobe.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VertexPdf {
    /// Density of the vertex as its own sub-path sampled it (from its predecessor there).
    pub fwd: f32,
    /// Density of the vertex as the other side would sample it (from its successor on its own
    /// sub-path, i.e. its neighbour towards the other end).
    pub rev: f32,
    /// Whether the path scatters here by a delta lobe.
    pub delta: bool,
}

/// One technique for a path of `n` vertices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Technique {
    /// `s` vertices from the light, `n − s` from the camera, joined by one segment: `s = 0` a
    /// camera path that hits the light, `s = 1` next-event estimation, `s = n − 1` light
    /// tracing, the others bidirectional connections.
    Connect(usize),
    /// Merging at `v_i`: the light path reaches it, the camera path lands within `r`.
    Merge(usize),
}

/// The densities of one whole path, light to camera, and what the weights need besides.
pub struct FullPath<'a> {
    /// Per vertex, light (index 0) to camera (index `n − 1`): `fwd` the light side's density,
    /// `rev` the camera side's (already in the light-to-camera orientation).
    pub vertices: &'a [VertexPdf],
    /// Density of `v_0` under next-event estimation (light choice included).
    pub nee: f32,
    /// Whether a camera path can hit `v_0` (an area light or a light at infinity with a
    /// density of directions; not a point, spot, projector or directional light).
    pub hittable: bool,
    /// Whether the camera can be connected to (a pinhole).
    pub camera_connectable: bool,
    /// Light paths per pass (the sample count of light tracing and of merging).
    pub light_paths: f64,
    /// `π r²` of the pass.
    pub merge_area: f64,
}

impl FullPath<'_> {
    /// The power-heuristic weight of `technique` among the ones `on` allows.
    pub fn weight(&self, technique: Technique, on: Techniques) -> f32 {
        let n = self.vertices.len();
        if n < 2 {
            return 1.0;
        }
        let n = n.min(MAX_VERTICES);
        // The products fit in a short array for the paths most scenes make; sized for the
        // longest only when needed (a weight is computed per connection and merge, and
        // clearing the long arrays each time was a tenth of its cost).
        if n < SHORT_PATH {
            self.weight_within::<SHORT_PATH>(technique, on, n)
        } else {
            self.weight_within::<{ MAX_VERTICES + 1 }>(technique, on, n)
        }
    }

    /// [`FullPath::weight`] for a path of `n` vertices, `n < N`.
    #[inline]
    fn weight_within<const N: usize>(&self, technique: Technique, on: Techniques, n: usize) -> f32 {
        let v = self.vertices;
        // prefix[s] = Π_{j<s} fwd_j (with v_0's emission density), suffix[s] = Π_{j≥s} rev_j.
        let mut prefix = [0f64; N];
        let mut suffix = [0f64; N];
        prefix[0] = 1.0;
        for j in 0..n {
            prefix[j + 1] = prefix[j] * f64::from(v[j].fwd);
        }
        suffix[n] = 1.0;
        for j in (0..n).rev() {
            suffix[j] = suffix[j + 1] * f64::from(v[j].rev);
        }
        let densities = Densities {
            path: self,
            on,
            n,
            prefix: &prefix[..=n],
            suffix: &suffix[..=n],
        };
        let Some(own) = densities.of(technique) else {
            return 0.0;
        };
        let own2 = own * own;
        let mut sum = 0.0f64;
        for s in 0..n {
            if let Some(p) = densities.of(Technique::Connect(s)) {
                sum += p * p;
            }
        }
        for i in 1..n.saturating_sub(1) {
            if let Some(p) = densities.of(Technique::Merge(i)) {
                sum += p * p;
            }
        }
        if sum.is_nan() || sum <= 0.0 || !sum.is_finite() || !own2.is_finite() {
            // Only when every density underflowed or overflowed together: the path's sampling
            // technique is then the one left.
            return if sum > 0.0 || own2 > 0.0 { 0.0 } else { 1.0 };
        }
        (own2 / sum) as f32
    }
}

/// Paths shorter than this many vertices have their weights computed in short arrays.
const SHORT_PATH: usize = 17;

/// What the density of each technique for one path is made of.
struct Densities<'p, 'v> {
    path: &'p FullPath<'v>,
    on: Techniques,
    /// The path's vertex count (at most [`MAX_VERTICES`]).
    n: usize,
    /// `prefix[s] = Π_{j<s} fwd_j`, `n + 1` of them.
    prefix: &'p [f64],
    /// `suffix[s] = Π_{j≥s} rev_j`, `n + 1` of them.
    suffix: &'p [f64],
}

impl Densities<'_, '_> {
    /// The density of the path under technique `t`; `None` where `t` is off or cannot
    /// sample it.
    #[inline(always)]
    fn of(&self, t: Technique) -> Option<f64> {
        let (path, on, n) = (self.path, self.on, self.n);
        let (v, prefix, suffix) = (path.vertices, self.prefix, self.suffix);
        match t {
            Technique::Connect(0) => (on.path && path.hittable).then(|| suffix[0]),
            Technique::Connect(1) => {
                (on.next_event && n >= 3 && !v[1].delta).then(|| f64::from(path.nee) * suffix[1])
            }
            Technique::Connect(s) if s == n - 1 => {
                (on.light && path.camera_connectable && n >= 3 && !v[n - 2].delta).then(|| {
                    let scale = if v[n - 3].delta {
                        1.0
                    } else {
                        LIGHT_TRACING_SCALE
                    };
                    scale * path.light_paths * prefix[n - 1] * suffix[n - 1]
                })
            }
            Technique::Connect(s) if s < n - 1 => {
                (on.connect && !v[s - 1].delta && !v[s].delta).then(|| prefix[s] * suffix[s])
            }
            Technique::Connect(_) => None,
            Technique::Merge(i) => {
                (on.merge && i >= 1 && i + 2 <= n && !v[i].delta && v[i - 1].delta)
                    .then(|| path.light_paths * path.merge_area * prefix[i + 1] * suffix[i])
            }
        }
    }
}

/// How much light tracing's density counts where the light path's last scattering before the
/// camera was not a delta one (direct light on a diffuse floor, interreflection), against the
/// camera's techniques that sample the same paths.
///
/// The power heuristic sees densities, not how the samples fall: next-event estimation and
/// the connections sample such a path once in every pixel, stratified, while light tracing's
/// splats land in a pixel in Poisson-distributed numbers, so at equal density light tracing is
/// far the noisier. Weighed by density alone it took about half of a spot-lit floor's direct
/// light and tripled the error of `tests/reference/mirror_and_glass.xml` at 8 passes (24 %
/// against 7.9 % with this factor; the seed scene 19.5 % against 10.9 %). Where the last
/// scattering was a delta one (a caustic seen directly) light tracing keeps its full density:
/// there it competes with merging, whose photons fall as randomly, and with path tracing,
/// which only finds area lights. Any factor keeps the weights a partition of unity (every
/// technique's weight uses the same one), so the image's expectation does not change.
const LIGHT_TRACING_SCALE: f64 = 0.1;

/// The longest path the weights are computed for; the integrator's paths stop before it.
pub const MAX_VERTICES: usize = 66;

#[cfg(test)]
mod tests {
    use super::*;

    fn pdf(fwd: f32, rev: f32) -> VertexPdf {
        VertexPdf {
            fwd,
            rev,
            delta: false,
        }
    }

    fn path(vertices: &[VertexPdf]) -> FullPath<'_> {
        FullPath {
            vertices,
            nee: 0.7,
            hittable: true,
            camera_connectable: true,
            light_paths: 100.0,
            merge_area: 0.003,
        }
    }

    fn all_weights(p: &FullPath, on: Techniques) -> f32 {
        let n = p.vertices.len();
        let mut sum = 0.0;
        for s in 0..n {
            sum += p.weight(Technique::Connect(s), on);
        }
        for i in 1..n - 1 {
            sum += p.weight(Technique::Merge(i), on);
        }
        sum
    }

    #[test]
    fn the_weights_of_every_subset_of_techniques_sum_to_one() {
        // A path of six vertices with a mirror at v_2: every technique has a place on it
        // (merging at v_3, after the mirror), so every subset of them samples it.
        let mut vertices = [
            pdf(0.5, 2.0),
            pdf(1.5, 0.25),
            pdf(1.0, 1.0),
            pdf(3.0, 0.8),
            pdf(0.2, 4.0),
            pdf(0.0, 1.0),
        ];
        vertices[2].delta = true;
        let p = path(&vertices);
        for mask in 1u8..32 {
            let on = Techniques::from_mask(mask);
            let sum = all_weights(&p, on);
            assert!((sum - 1.0).abs() < 1e-5, "mask {mask:05b}: {sum}");
        }
    }

    #[test]
    fn no_technique_connects_or_merges_at_a_delta_vertex() {
        let mut vertices = [
            pdf(0.5, 2.0),
            pdf(1.5, 0.25),
            pdf(1.0, 1.0),
            pdf(0.2, 4.0),
            pdf(0.0, 1.0),
        ];
        vertices[2].delta = true;
        let p = path(&vertices);
        let on = Techniques::ALL;
        assert_eq!(p.weight(Technique::Connect(2), on), 0.0);
        assert_eq!(p.weight(Technique::Connect(3), on), 0.0);
        assert_eq!(p.weight(Technique::Merge(2), on), 0.0);
        // Merging only where the light side arrived by a delta scattering.
        assert_eq!(p.weight(Technique::Merge(1), on), 0.0);
        assert!(p.weight(Technique::Merge(3), on) > 0.0);
        assert!((all_weights(&p, on) - 1.0).abs() < 1e-5);
    }

    #[test]
    fn a_technique_alone_has_the_whole_weight() {
        let vertices = [pdf(0.5, 2.0), pdf(1.5, 0.25), pdf(3.0, 0.8), pdf(0.2, 4.0)];
        let p = path(&vertices);
        let only_light = Techniques::from_mask(Techniques::LIGHT);
        assert_eq!(p.weight(Technique::Connect(3), only_light), 1.0);
        assert_eq!(p.weight(Technique::Connect(0), only_light), 0.0);
    }

    #[test]
    fn the_power_heuristic_weighs_two_techniques_by_their_squared_densities() {
        // n = 3: camera hit (s = 0) against next-event estimation (s = 1) only.
        let vertices = [pdf(1.0, 2.0), pdf(1.0, 3.0), pdf(1.0, 1.0)];
        let mut p = path(&vertices);
        p.nee = 0.5;
        let on = Techniques::from_mask(Techniques::PATH | Techniques::NEXT_EVENT);
        // p_0 = 2·3·1, p_1 = 0.5·3·1.
        let w = p.weight(Technique::Connect(0), on);
        assert!((w - 36.0 / (36.0 + 2.25)).abs() < 1e-6, "{w}");
    }
}
