//! Which random streams a pass uses: its seed, and the replicate it is dealt into (see
//! "Replicates" in [`super`]).

use crate::sampling::mix64;
/// Independent replicates the passes of a run are dealt into (see the module documentation):
/// two, the fewest that estimate a variance, because every replicate more costs the image
/// some of its stratification.
pub const REPLICATES: usize = 2;

/// The replicate pass `index` belongs to: 0, 1, 1, 0, 0, 1, 1, 0, … (the low bit of its Gray
/// code). Each pair of passes `2j, 2j + 1` gives one to each replicate, and in every block of
/// four the two replicates' pass indices have the same sum, so a trend over the passes — the
/// progressive photon map's radius, hence its blur, shrinks pass after pass — falls on both
/// replicates alike instead of showing up as a difference between them.
pub fn replicate_of(index: u32) -> usize {
    ((index ^ (index >> 1)) & 1) as usize
}

/// Where pass `index` stands within its replicate: the index of its point in the
/// replicate's stratified sequence.
pub fn index_in_replicate(index: u32) -> u32 {
    index / REPLICATES as u32
}

/// Passes of `range` in each replicate.
pub fn replicate_passes(range: std::ops::Range<u32>) -> [u64; REPLICATES] {
    // Passes below `end` in each replicate: two of each in every whole block of four, then
    // the pattern 0, 1, 1 of a block's start.
    let below = |end: u32| -> [u64; REPLICATES] {
        let blocks = u64::from(end / 4) * 2;
        let (a, b) = match end % 4 {
            0 => (0, 0),
            1 => (1, 0),
            2 => (1, 1),
            _ => (1, 2),
        };
        [blocks + a, blocks + b]
    };
    let (hi, lo) = (below(range.end), below(range.start.min(range.end)));
    [hi[0] - lo[0], hi[1] - lo[1]]
}

/// The seed of pass `index` of a render seeded by `seed`: `seed` itself for pass 0 (so that a
/// one-pass render is the render the seed always gave), a strong mix of both otherwise.
pub fn pass_seed(seed: u64, index: u32) -> u64 {
    if index == 0 {
        seed
    } else {
        mix64(seed ^ mix64(u64::from(index).wrapping_add(0x243f_6a88_85a3_08d3)))
    }
}
