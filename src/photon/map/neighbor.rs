//! What a photon-map query finds: a photon's index and its squared distance, ordered as one
//! integer. Its own file because both backends and the map's query produce it.

/// One photon found by a query.
// `repr(C)` with the index first: `key` packs the same 8 bytes, which the compiler turns into a
// single load, so heap and sort comparisons are one integer comparison.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(8))]
pub struct Neighbor {
    /// Which photon of the map (see [`PhotonMap::photon`](super::PhotonMap::photon)).
    pub index: u32,
    /// Squared distance from the query point.
    pub distance_squared: f32,
}

impl Neighbor {
    /// Orders by distance, then index: the bits of a non-negative `f32` order as the number
    /// does, so the distance's bits above the index give one `u64` that compares like the pair.
    #[inline]
    pub(super) fn key(&self) -> u64 {
        (u64::from(self.distance_squared.to_bits()) << 32) | u64::from(self.index)
    }
}
