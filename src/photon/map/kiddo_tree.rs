//! The baseline backend: `kiddo`'s immutable kd-tree (balanced, 32 photons per leaf).
//!
//! Kept for comparison (the benchmark runs both) and as a reference in the property tests. It
//! splits the axes in turn (x, y, z, x...), which wastes a level in three on photons lying on a
//! plane, and allocates its result on every query.

use super::neighbor::Neighbor;
use crate::geometry::Vec3;
use crate::photon::Photon;
use kiddo::SquaredEuclidean;
use kiddo::immutable::float::kdtree::ImmutableKdTree;
use std::num::NonZero;

/// Photons per kd-tree leaf.
const BUCKET: usize = 32;

/// `kiddo`'s tree over the photon positions; items are indices into the photons as given.
pub(super) struct KiddoTree {
    tree: ImmutableKdTree<f32, u32, 3, BUCKET>,
    /// The photon positions, in the photons' order (`kiddo` does not hand its copy out).
    positions: Vec<[f32; 3]>,
}

impl KiddoTree {
    /// Builds the tree over the positions of `photons` (whose order it keeps).
    pub(super) fn build(photons: &[Photon]) -> Self {
        let positions: Vec<[f32; 3]> = photons.iter().map(|p| p.position.to_array()).collect();
        Self {
            tree: ImmutableKdTree::new_from_slice(&positions),
            positions,
        }
    }

    /// The position of photon `index`.
    pub(super) fn position(&self, index: usize) -> Vec3 {
        Vec3::from_array(self.positions[index])
    }

    /// The at most `k` of the `n` photons nearest to `point` with squared distance `<= max_r2`,
    /// nearest first, into `out` (which the caller cleared).
    pub(super) fn k_nearest(
        &self,
        point: Vec3,
        k: usize,
        n: usize,
        max_r2: f32,
        out: &mut Vec<Neighbor>,
    ) {
        // `kiddo` reserves room for `k` results: never more than there are photons.
        let Some(k) = NonZero::new(k.min(n)) else {
            return;
        };
        let found =
            self.tree
                .nearest_n_within::<SquaredEuclidean>(&point.to_array(), max_r2, k, true);
        out.extend(found.into_iter().map(|n| Neighbor {
            index: n.item,
            distance_squared: n.distance,
        }));
    }
}
