//! The photon map: a kd-tree over stored photons with bucketed leaves and a k-nearest query
//! bounded by a maximum radius.
//!
//! Backed by `kiddo`'s immutable kd-tree (balanced, 32 photons per leaf).

use super::Photon;
use crate::geometry::Vec3;
use kiddo::SquaredEuclidean;
use kiddo::immutable::float::kdtree::ImmutableKdTree;
use std::num::NonZero;

/// Photons per kd-tree leaf.
const BUCKET: usize = 32;

/// One photon found by a query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Neighbor {
    /// Index into [`PhotonMap::photons`].
    pub index: u32,
    /// Squared distance from the query point.
    pub distance_squared: f32,
}

/// Stored photons and the kd-tree over their positions, built once.
pub struct PhotonMap {
    photons: Vec<Photon>,
    tree: ImmutableKdTree<f32, u32, 3, BUCKET>,
}

impl PhotonMap {
    /// Builds the tree over `photons`.
    pub fn build(photons: Vec<Photon>) -> Self {
        let points: Vec<[f32; 3]> = photons.iter().map(|p| p.position.to_array()).collect();
        let tree = ImmutableKdTree::new_from_slice(&points);
        Self { photons, tree }
    }

    /// The stored photons, in the order the indices of [`Neighbor`] refer to.
    pub fn photons(&self) -> &[Photon] {
        &self.photons
    }

    /// Number of stored photons.
    pub fn len(&self) -> usize {
        self.photons.len()
    }

    /// Whether no photon was stored.
    pub fn is_empty(&self) -> bool {
        self.photons.is_empty()
    }

    /// The (at most) `k` photons nearest to `point` within `max_radius`, nearest first, written
    /// into `out` (cleared first).
    pub fn k_nearest(&self, point: Vec3, k: usize, max_radius: f32, out: &mut Vec<Neighbor>) {
        out.clear();
        let Some(k) = NonZero::new(k) else { return };
        if self.photons.is_empty() {
            return;
        }
        let found = self.tree.nearest_n_within::<SquaredEuclidean>(
            &point.to_array(),
            max_radius * max_radius,
            k,
            true,
        );
        out.extend(found.into_iter().map(|n| Neighbor {
            index: n.item,
            distance_squared: n.distance,
        }));
    }
}
