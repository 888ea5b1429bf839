//! The photon map: a kd-tree over stored photons with bucketed leaves and a k-nearest query
//! bounded by a maximum radius.
//!
//! Two backends answer the same query (see [`Backend`]): our own implicit kd-tree, built for
//! photons lying on surfaces, and `kiddo`'s immutable kd-tree, the baseline it is measured
//! against in `benches/photon_map.rs`. [`PhotonMap::build`] uses the faster, [`Backend::Implicit`].

mod implicit;
mod kiddo_tree;
mod neighbor;
#[cfg(test)]
mod tests;
pub mod workload;

use super::Photon;
use super::record::{PhotonRecord, PowerUnit};
use super::store::{StoredPhotons, record_of};
use crate::color::Rgb;
use crate::geometry::Vec3;
use implicit::ImplicitKdTree;
use kiddo_tree::KiddoTree;
pub use neighbor::Neighbor;
use rayon::prelude::*;

/// Which search structure a [`PhotonMap`] is built on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Backend {
    /// Our implicit balanced kd-tree: median splits on the widest axis of each cell, leaves of at
    /// most 64 photons, photons stored in tree order, positions in the tree (12 bytes a photon)
    /// and 0.13 bytes a photon of nodes, no allocation per query once the caller's buffer has
    /// grown. Measured (`benches/photon_map.rs`) 8 to 12 times faster than [`Backend::Kiddo`]
    /// at k = 50 and 200 on photons on a plane, 3 to 4 times on a sphere, and 3 to 6 times
    /// faster to build.
    #[default]
    Implicit,
    /// `kiddo`'s immutable kd-tree (axes split in turn, 32 photons per leaf), the baseline.
    Kiddo,
}

/// The search structure, by backend.
enum Index {
    Implicit(ImplicitKdTree),
    Kiddo(KiddoTree),
}

/// Stored photons and the kd-tree over their positions, built once.
///
/// Photons are kept compact: the tree holds the positions (12 bytes a photon) and each photon's
/// power and direction are a [`PhotonRecord`] of 8 bytes, so a photon costs 20 bytes (see
/// [`PhotonMap::bytes_per_photon`]). Read them back with [`PhotonMap::power`],
/// [`PhotonMap::direction`], [`PhotonMap::position`] or [`PhotonMap::photon`].
pub struct PhotonMap {
    records: Vec<PhotonRecord>,
    unit: PowerUnit,
    index: Index,
}

impl PhotonMap {
    /// Builds the tree over `photons` with the default (fastest) backend. The photons may be
    /// reordered: [`Neighbor::index`] refers to the map's order.
    pub fn build(photons: Vec<Photon>) -> Self {
        Self::build_with(photons, Backend::default())
    }

    /// Builds the tree over `photons` with `backend`. The implicit tree reorders the photons
    /// into tree order (a leaf is then a contiguous run of photons); `kiddo` keeps their order.
    ///
    /// # Panics
    /// If there are more than `u32::MAX` photons.
    pub fn build_with(photons: Vec<Photon>, backend: Backend) -> Self {
        Self::build_implicit_or(photons, backend, implicit::DEFAULT_BUCKET)
    }

    /// Builds the default tree over photons as a photon pass stored them, in their memory:
    /// the build's peak is 28 bytes a photon, 1.4 times the finished map (see `implicit`'s
    /// # Build in place).
    ///
    /// # Panics
    /// If there are more than `u32::MAX` photons.
    pub fn from_stored(stored: StoredPhotons) -> Self {
        Self::from_stored_with_bucket(stored, implicit::DEFAULT_BUCKET)
    }

    fn from_stored_with_bucket(stored: StoredPhotons, bucket: usize) -> Self {
        let unit = stored.unit;
        let (tree, records) = ImplicitKdTree::build_in_place(stored.slots, bucket, record_of);
        Self {
            records,
            unit,
            index: Index::Implicit(tree),
        }
    }

    /// [`PhotonMap::build_with`], with `bucket` photons per leaf at most for the implicit tree.
    fn build_implicit_or(photons: Vec<Photon>, backend: Backend, bucket: usize) -> Self {
        match backend {
            Backend::Implicit => {
                let stored = StoredPhotons::from_photons(&photons);
                drop(photons);
                Self::from_stored_with_bucket(stored, bucket)
            }
            Backend::Kiddo => {
                let largest = photons
                    .par_iter()
                    .map(|p| p.power.max_element())
                    .filter(|c| c.is_finite())
                    .reduce(|| 0.0, f32::max);
                let unit = PowerUnit::for_largest(largest);
                Self {
                    index: Index::Kiddo(KiddoTree::build(&photons)),
                    records: photons
                        .par_iter()
                        .map(|p| PhotonRecord::encode(p.power, p.direction, unit))
                        .collect(),
                    unit,
                }
            }
        }
    }

    /// The backend this map was built with.
    pub fn backend(&self) -> Backend {
        match self.index {
            Index::Implicit(_) => Backend::Implicit,
            Index::Kiddo(_) => Backend::Kiddo,
        }
    }

    /// Bytes the search structure holds besides the photon records (positions and nodes),
    /// when the backend can tell (our implicit tree can; `kiddo` keeps its storage private).
    pub fn index_bytes(&self) -> Option<usize> {
        match &self.index {
            Index::Implicit(tree) => Some(tree.heap_bytes()),
            Index::Kiddo(_) => None,
        }
    }

    /// Bytes a stored photon costs in all (records, positions and tree nodes), when the
    /// backend can tell; `None` for an empty map too.
    pub fn bytes_per_photon(&self) -> Option<f64> {
        let index = self.index_bytes()?;
        let records = self.records.capacity() * size_of::<PhotonRecord>();
        (!self.is_empty()).then(|| (index + records) as f64 / self.len() as f64)
    }

    /// The power of photon `index` (as stored: within 2⁻¹¹ of what was given).
    #[inline]
    pub fn power(&self, index: u32) -> Rgb {
        self.records[index as usize].power(self.unit)
    }

    /// The direction photon `index` travelled in (as stored: within a degree).
    #[inline]
    pub fn direction(&self, index: u32) -> Vec3 {
        self.records[index as usize].direction()
    }

    /// Where photon `index` landed (exact).
    pub fn position(&self, index: u32) -> Vec3 {
        match &self.index {
            Index::Implicit(tree) => tree.position(index as usize),
            Index::Kiddo(tree) => tree.position(index as usize),
        }
    }

    /// Photon `index` as stored.
    pub fn photon(&self, index: u32) -> Photon {
        Photon {
            position: self.position(index),
            direction: self.direction(index),
            power: self.power(index),
        }
    }

    /// Number of stored photons.
    pub fn len(&self) -> usize {
        self.records.len()
    }

    /// Whether no photon was stored.
    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }

    /// The same photons as [`Self::k_nearest`] in no particular order, which is all a density
    /// estimate needs and saves the sort.
    pub fn k_nearest_unordered(
        &self,
        point: Vec3,
        k: usize,
        max_radius: f32,
        out: &mut Vec<Neighbor>,
    ) {
        out.clear();
        if k == 0 || self.is_empty() || max_radius.is_nan() || max_radius < 0.0 {
            return;
        }
        let max_r2 = max_radius * max_radius;
        match &self.index {
            Index::Implicit(tree) => tree.k_nearest_unordered(point, k, max_r2, out),
            Index::Kiddo(tree) => tree.k_nearest(point, k, self.len(), max_r2, out),
        }
    }

    /// The (at most) `k` photons nearest to `point` within `max_radius` (inclusive), nearest
    /// first, written into `out` (cleared first). Among photons at the same distance as the
    /// farthest one returned, which are returned is unspecified. A negative or NaN radius finds
    /// nothing.
    ///
    /// With the default backend this does not allocate once `out` has grown to the most
    /// candidates one query collects, so reuse one `out` per thread.
    pub fn k_nearest(&self, point: Vec3, k: usize, max_radius: f32, out: &mut Vec<Neighbor>) {
        self.k_nearest_unordered(point, k, max_radius, out);
        out.sort_unstable_by_key(Neighbor::key);
    }
}
