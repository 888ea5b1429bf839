//! Our own photon kd-tree: an implicit, balanced tree with bucketed leaves, built for photons
//! that lie on surfaces.
//!
//! # Layout
//!
//! The photons themselves are permuted into tree order, so a leaf is a contiguous run of
//! photons and a [`Neighbor`] index is simply a position in that order: no index array, no
//! indirection, and the photons a gather returns sit next to each other in memory for the
//! caller's shading loop too.
//!
//! The tree is complete: every leaf sits at the same depth `d`, and the photons in tree order
//! are cut into `2^d` leaves of (almost) equal size, leaf `j` holding `[j·n / 2^d, (j+1)·n /
//! 2^d)`. Because the ranges follow from the count alone, leaves store nothing; only the `2^d -
//! 1` internal nodes do, as one split value and one axis each (8 bytes), in depth-first preorder
//! (a node's left child follows it, its right child follows the whole left subtree). Preorder
//! keeps each subtree contiguous, which lets the build hand disjoint halves of the node array to
//! two threads. `d` is the smallest depth whose leaves hold at most the bucket size, so leaves
//! hold between half and all of it.
//!
//! Positions are kept leaf by leaf (12 bytes a photon): each leaf's block holds its x
//! coordinates, then its y, then its z, so a leaf scan reads one contiguous block and its
//! distance loop vectorises.
//!
//! # Build in place
//!
//! The build takes the photons as the photon pass stored them, 20-byte [`Slot`]s (position and
//! the compact record's bits), and permutes them into tree order where they lie; then the
//! records are copied out (8 bytes a photon) and the positions rewritten, leaf by leaf, into the
//! leaf blocks in the front of the same memory, whose tail is then given back. The peak is 28
//! bytes a photon, 1.4 times the finished map's 20, where copying the photons out into a tree
//! of their own would need twice it.
//!
//! # Split rule
//!
//! Each node splits its photons at the median (the exact position the leaf ranges dictate)
//! along the axis of the **largest extent of its photons' bounding box**. Generic trees that
//! cycle x, y, z waste every third level on photons that lie on a plane (all y equal): that
//! split separates nothing, and every query must visit both halves. The largest extent never
//! picks a degenerate axis while another has spread, so flat and curved surfaces alike are cut
//! into compact cells along the surface, and median splits keep the tree balanced however
//! clustered the photons are (a caustic's bright spot just gets smaller cells).
//!
//! # Query
//!
//! Candidates are appended to the caller's `Vec` (reused, so a lookup stops allocating once
//! it has grown to the most one query collects), and the bound shrinks lazily: once `k` are
//! held, and again each time `k` more have come, a bucket select by distance drops those that
//! cannot be among the `k` nearest and the search radius shrinks to the farthest kept. A
//! bounded max-heap, which this replaced, pays `O(log k)` data-dependent branches per
//! candidate; a bucket select pays a few branch-free passes (measured 1.3 times faster at
//! k = 50, `quick_comparison` in the tests). The traversal is depth first, nearer child first,
//! with an explicit fixed-size stack of the farther children; each deferred child carries the
//! squared distance from the query to its cell along each axis (Arya and Mount's incremental
//! distance), so it is skipped when popped if the radius has meanwhile shrunk below it. The
//! cell distance is summed in the same order as photon distances, and rounding is monotonic, so
//! it never exceeds the distance of a photon in the cell: pruning is exact, not approximate.
//! The result is exactly the `k` smallest `(distance, index)` pairs, found in the same order
//! every time for a given tree and query.

use super::neighbor::Neighbor;
use crate::geometry::Vec3;
use crate::photon::store::Slot;
use rayon::prelude::*;

/// Default photons per leaf (at most): leaves hold between half and all of it.
///
/// Measured at k = 50 and 200 (`quick_comparison`): 64 is 3 to 9 % faster than 32 and 10 to
/// 20 % faster than 16, since leaf scans are cheap branch-free loops while every visited cell
/// costs a descent; it also makes the shallowest tree, the quickest to build and the smallest
/// (about 0.15 bytes of nodes a photon).
pub(super) const DEFAULT_BUCKET: usize = 64;

/// Largest bucket the leaf scan's buffers hold.
pub(super) const MAX_BUCKET: usize = 64;

/// Deepest tree: the explicit stack holds one deferred child per level.
const MAX_DEPTH: usize = 40;

/// Records sampled (about) to choose a node's split axis.
const EXTENT_SAMPLES: usize = 4096;

/// Subtrees with fewer photons than this are built on the calling thread.
const PARALLEL_MIN: usize = 1 << 15;

/// One internal node: the plane `position[axis] = split`. Photons on the left have
/// `position[axis] <= split`, photons on the right `>= split` (duplicates of the median may fall
/// on either side, which is why the bound uses the distance to the plane, not an open interval).
#[derive(Clone, Copy, Debug, Default)]
struct Node {
    split: f32,
    axis: u32,
}

/// An implicit balanced kd-tree over photon positions with bucketed leaves.
#[derive(Clone, Debug)]
pub(super) struct ImplicitKdTree {
    /// Photon positions leaf by leaf, each leaf's block holding its x coordinates, then its y,
    /// then its z (the block of photons `lo..hi` is `3 * lo..3 * hi`).
    coords: Vec<f32>,
    /// Internal nodes in depth-first preorder; `2^depth - 1` of them.
    nodes: Vec<Node>,
    /// Number of photons.
    len: usize,
    /// Depth of the leaves (0: the root is a leaf).
    depth: u32,
}

/// The smallest depth whose `2^depth` leaves hold at most `bucket` of `n` photons each.
fn depth_for(n: usize, bucket: usize) -> u32 {
    let mut depth = 0;
    while n.div_ceil(1 << depth) > bucket {
        depth += 1;
    }
    depth
}

/// Start (in tree order) of node `pos` (counted from the left) of `level`, for `n` photons.
#[inline]
fn range_start(n: usize, level: u32, pos: u32) -> usize {
    ((u64::from(pos) * n as u64) >> level) as usize
}

/// `f32::next_up` for finite non-negative values (that method needs a newer Rust than ours).
fn next_up(x: f32) -> f32 {
    debug_assert!(x >= 0.0 && x.is_finite());
    f32::from_bits(x.to_bits() + 1)
}

impl ImplicitKdTree {
    /// Builds the tree over `slots` with leaves of at most `bucket` photons, in place (see
    /// # Build in place), and returns it with `extract` of every slot in tree order: what
    /// [`Neighbor::index`] `j` refers to is element `j`.
    ///
    /// The result depends on the slots alone, not on how many threads build it.
    ///
    /// # Panics
    /// If `bucket` is 0 or above [`MAX_BUCKET`], or there are more than `u32::MAX` photons.
    pub(super) fn build_in_place<R: Send>(
        mut slots: Vec<Slot>,
        bucket: usize,
        extract: impl Fn(&Slot) -> R + Sync + Send,
    ) -> (Self, Vec<R>) {
        assert!(
            (1..=MAX_BUCKET).contains(&bucket),
            "bucket size {bucket} outside 1..={MAX_BUCKET}"
        );
        let n = slots.len();
        assert!(
            u32::try_from(n).is_ok(),
            "{n} photons do not fit u32 indices"
        );
        let depth = depth_for(n, bucket);
        assert!(depth as usize <= MAX_DEPTH);

        let mut nodes = vec![Node::default(); (1usize << depth) - 1];
        let shape = Shape { n, depth };
        shape.build(&mut slots, &mut nodes, 0, 0);
        let extracted = slots.par_iter().map(extract).collect();
        let coords = leaf_blocks_in_place(slots, n, depth);
        let tree = Self {
            coords,
            nodes,
            len: n,
            depth,
        };
        (tree, extracted)
    }

    /// The position of photon `index` (in tree order), read from its leaf's block.
    pub(super) fn position(&self, index: usize) -> Vec3 {
        debug_assert!(index < self.len);
        // The last leaf starting at or before `index`; empty leaves share their start with
        // the next, so it is the one holding `index`.
        let leaves = 1u64 << self.depth;
        let leaf = (((index as u64 + 1) * leaves - 1) / self.len as u64) as u32;
        let lo = range_start(self.len, self.depth, leaf);
        let hi = range_start(self.len, self.depth, leaf + 1);
        let (block, at) = (&self.coords[3 * lo..3 * hi], index - lo);
        let len = hi - lo;
        Vec3::new(block[at], block[len + at], block[2 * len + at])
    }

    /// Bytes held by the tree (positions and nodes), not counting the photons.
    pub(super) fn heap_bytes(&self) -> usize {
        self.coords.capacity() * size_of::<f32>() + self.nodes.capacity() * size_of::<Node>()
    }

    /// The at most `k` photons nearest to `point` with squared distance `<= max_r2`, in no
    /// particular order, into `out` (which the caller cleared). Distances are
    /// `dx·dx + dy·dy + dz·dz` in `f32`, summed in that order. See the module documentation
    /// (# Query) for how.
    pub(super) fn k_nearest_unordered(
        &self,
        point: Vec3,
        k: usize,
        max_r2: f32,
        out: &mut Vec<Neighbor>,
    ) {
        let k = k.min(self.len);
        if k == 0 || max_r2.is_nan() || max_r2 < 0.0 {
            return;
        }
        let query = point.to_array();
        let mut limit = inclusive_limit(max_r2);
        let mut stack = [Pending::default(); MAX_DEPTH + 1];
        let mut top = 1;
        let mut shrink_at = k;
        while top > 0 {
            top -= 1;
            let next = stack[top];
            if !may_hold(cell_distance(next.offsets), limit) {
                continue;
            }
            let Pending {
                mut node,
                mut pos,
                mut level,
                offsets,
            } = next;
            // Descend to the leaf on the query's side, deferring every farther child.
            while level < self.depth {
                let Node { split, axis } = self.nodes[node as usize];
                let axis = axis as usize;
                let diff = query[axis] - split;
                let right_near = diff >= 0.0;
                let left = node + 1;
                let right = node + (1 << (self.depth - level - 1));
                let (near, far) = if right_near {
                    (right, left)
                } else {
                    (left, right)
                };
                let mut far_offsets = offsets;
                far_offsets[axis] = diff * diff;
                if may_hold(cell_distance(far_offsets), limit) {
                    stack[top] = Pending {
                        node: far,
                        pos: 2 * pos + u32::from(!right_near),
                        level: level + 1,
                        offsets: far_offsets,
                    };
                    top += 1;
                }
                node = near;
                pos = 2 * pos + u32::from(right_near);
                level += 1;
            }
            self.scan_leaf(&query, pos, limit, out);
            if out.len() >= shrink_at {
                if out.len() > k {
                    cut_to_boundary_bin(out, k);
                }
                limit = limit.min(next_up(farthest_of(out)));
                shrink_at = out.len() + k;
            }
        }
        select_nearest(out, k);
    }

    /// Appends the photons of leaf `pos` nearer than `limit` to `out`.
    #[inline]
    fn scan_leaf(&self, query: &[f32; 3], pos: u32, limit: f32, out: &mut Vec<Neighbor>) {
        let lo = range_start(self.len, self.depth, pos);
        let hi = range_start(self.len, self.depth, pos + 1);
        let block = &self.coords[3 * lo..3 * hi];
        let (xs, rest) = block.split_at(hi - lo);
        let (ys, zs) = rest.split_at(hi - lo);
        // Distances first, in a loop without branches that the compiler vectorises.
        let mut d2 = [0.0f32; MAX_BUCKET];
        let d2 = &mut d2[..xs.len()];
        for (((d, &x), &y), &z) in d2.iter_mut().zip(xs).zip(ys).zip(zs) {
            let (dx, dy, dz) = (x - query[0], y - query[1], z - query[2]);
            *d = dx * dx + dy * dy + dz * dz;
        }
        // Then the candidates, compacted without a branch on each (which would mispredict half
        // the time). NaN distances compare false and are dropped.
        let mut hits = [0u8; MAX_BUCKET];
        let mut count = 0;
        for (i, &d) in d2.iter().enumerate() {
            hits[count] = i as u8;
            count += usize::from(d < limit);
        }
        out.extend(hits[..count].iter().map(|&i| Neighbor {
            index: (lo + usize::from(i)) as u32,
            distance_squared: d2[usize::from(i)],
        }));
    }
}

/// The strict bound `d2 < limit` equivalent to `d2 <= max_r2`.
#[inline]
fn inclusive_limit(max_r2: f32) -> f32 {
    if max_r2.is_finite() {
        next_up(max_r2)
    } else {
        f32::INFINITY
    }
}

/// Bins a bucket select sorts candidates into by distance.
const BINS: usize = 64;

/// Candidates sorted into [`BINS`] bins by squared distance: bin `(BINS − 1) · d² / d²_max`,
/// rounded, which never decreases with `d²` (a product and a rounding, both monotonic), so every
/// candidate in a lower bin is nearer than every candidate in a higher one. In the squared
/// distance, photons on a surface spread evenly over the bins.
#[derive(Clone, Copy)]
struct DistanceBins {
    scale: f32,
}

impl DistanceBins {
    /// Bins spanning `[0, farthest]` (`None` unless `farthest` is positive and finite).
    fn up_to(farthest: f32) -> Option<Self> {
        (farthest > 0.0 && farthest.is_finite()).then(|| Self {
            scale: (BINS - 1) as f32 / farthest,
        })
    }

    /// The bin of squared distance `d2` (`0 <= d2 <= farthest`). Adding 2²³ leaves the scaled
    /// value rounded to an integer in the low mantissa bits (rounding, like truncation, never
    /// decreases), far cheaper than a saturating float-to-integer conversion.
    #[inline]
    fn of(self, d2: f32) -> u32 {
        ((d2 * self.scale + 8_388_608.0).to_bits() & 0xff).min(BINS as u32 - 1)
    }
}

/// Drops candidates that cannot be among the `k` nearest (`k < found.len()`), keeping at least
/// `k` and usually a few more, in their order: a bucket select. Returns the bins and the
/// boundary bin, where the count of nearer candidates reaches `k`: everything kept is in it or
/// below, and whatever is below is certainly among the `k` nearest. `None` when the distances
/// give no bins (all zero), and nothing is dropped. Counting and compaction passes only,
/// without the data-dependent branches of a quickselect; the boundary bin holds about
/// `1/BINS` of the candidates.
#[inline]
fn cut_to_boundary_bin(found: &mut Vec<Neighbor>, k: usize) -> Option<(DistanceBins, u32)> {
    debug_assert!(k < found.len());
    let bins = DistanceBins::up_to(farthest_of(found))?;
    let mut counts = [0u32; BINS];
    for n in found.iter() {
        counts[bins.of(n.distance_squared) as usize] += 1;
    }
    let mut boundary = 0;
    let mut below = 0usize;
    while below + (counts[boundary] as usize) < k {
        below += counts[boundary] as usize;
        boundary += 1;
    }
    let boundary = boundary as u32;
    let mut kept = 0;
    for i in 0..found.len() {
        let n = found[i];
        found[kept] = n;
        kept += usize::from(bins.of(n.distance_squared) <= boundary);
    }
    found.truncate(kept);
    Some((bins, boundary))
}

/// The largest squared distance in `found` (0 if empty). Distances are non-negative, and the
/// bits of non-negative floats order as the numbers do: an integer maximum, which vectorises.
#[inline]
fn farthest_of(found: &[Neighbor]) -> f32 {
    f32::from_bits(
        found
            .iter()
            .map(|n| n.distance_squared.to_bits())
            .max()
            .unwrap_or(0),
    )
}

/// Keeps exactly the `k` smallest of `found` by [`Neighbor::key`] (if there are more): the
/// bucket select of [`cut_to_boundary_bin`], the boundary bin's few swapped behind those
/// certainly kept, then a selection among those few.
#[inline]
fn select_nearest(found: &mut Vec<Neighbor>, k: usize) {
    if found.len() <= k {
        return;
    }
    let mut certain = 0;
    if let Some((bins, boundary)) = cut_to_boundary_bin(found, k) {
        let mut back = found.len();
        while certain < back {
            if bins.of(found[certain].distance_squared) < boundary {
                certain += 1;
            } else {
                back -= 1;
                found.swap(certain, back);
            }
        }
    }
    if found.len() > k {
        found[certain..].select_nth_unstable_by_key(k - certain - 1, Neighbor::key);
        found.truncate(k);
    }
}

/// The squared distance from the query to a cell, from its per-axis squared offsets, summed in
/// the order photon distances are, so that it never exceeds theirs after rounding.
#[inline]
fn cell_distance(offsets: [f32; 3]) -> f32 {
    offsets[0] + offsets[1] + offsets[2]
}

/// Whether a cell at squared distance `cell` may hold a photon nearer than `bound`. A NaN
/// distance (from non-finite positions) is visited rather than pruned.
#[inline]
fn may_hold(cell: f32, bound: f32) -> bool {
    cell < bound || cell.is_nan()
}

/// A subtree deferred by the query: where it is, and the query's squared distance to its cell
/// along each axis.
#[derive(Clone, Copy, Debug, Default)]
struct Pending {
    /// Preorder index of its root.
    node: u32,
    /// Position of its root within its level, counted from the left.
    pos: u32,
    /// Level of its root.
    level: u32,
    offsets: [f32; 3],
}

/// What the build needs to place subtrees: the photon count and the leaf depth.
#[derive(Clone, Copy)]
struct Shape {
    n: usize,
    depth: u32,
}

impl Shape {
    /// Builds the subtree of node `pos` at `level`, whose photons are `slots` and whose
    /// preorder nodes are `nodes`, leaving the slots in tree order.
    fn build(self, slots: &mut [Slot], nodes: &mut [Node], level: u32, pos: u32) {
        let len = slots.len();
        if level == self.depth {
            return;
        }
        let axis = widest_axis(slots);
        let start = range_start(self.n, level, pos);
        let mid = range_start(self.n, level + 1, 2 * pos + 1) - start;
        // With fewer photons than leaves (tiny maps, small buckets) the right side may be
        // empty: a split at +∞ sends every query left and prunes the right.
        let split = if mid < len {
            let (_, median, _) =
                slots.select_nth_unstable_by(mid, |a, b| a[axis].total_cmp(&b[axis]));
            median[axis]
        } else {
            f32::INFINITY
        };
        nodes[0] = Node {
            split,
            axis: axis as u32,
        };
        let half = (nodes.len() - 1) / 2;
        let (left_nodes, right_nodes) = nodes[1..].split_at_mut(half);
        let (left, right) = slots.split_at_mut(mid);
        let (level, pos) = (level + 1, 2 * pos);
        if len >= PARALLEL_MIN {
            rayon::join(
                || self.build(left, left_nodes, level, pos),
                || self.build(right, right_nodes, level, pos + 1),
            );
        } else {
            self.build(left, left_nodes, level, pos);
            self.build(right, right_nodes, level, pos + 1);
        }
    }
}

/// Rewrites the positions of `slots` (in tree order) as the leaf blocks of a tree of `depth`
/// over `n` photons, in the same memory, and gives back the rest of it. Leaf by leaf, front to
/// back: a leaf's positions are read into a buffer before its block is written, and the block
/// (`3·lo..3·hi` in floats) ends before the next leaf's slots begin (`5·hi`), so nothing is
/// overwritten before it is read.
fn leaf_blocks_in_place(slots: Vec<Slot>, n: usize, depth: u32) -> Vec<f32> {
    let mut flat = slots.into_flattened();
    let mut leaf = [0.0f32; 3 * MAX_BUCKET];
    for j in 0..1u32 << depth {
        let lo = range_start(n, depth, j);
        let hi = range_start(n, depth, j + 1);
        let len = hi - lo;
        for i in 0..len {
            let slot = 5 * (lo + i);
            leaf[i] = flat[slot];
            leaf[len + i] = flat[slot + 1];
            leaf[2 * len + i] = flat[slot + 2];
        }
        flat[3 * lo..3 * hi].copy_from_slice(&leaf[..3 * len]);
    }
    flat.truncate(3 * n);
    flat.shrink_to_fit();
    flat
}

/// The axis along which the bounding box of `slots` is widest (x on ties).
///
/// Large ranges are sampled (about [`EXTENT_SAMPLES`] slots, evenly spaced): the axis is a
/// heuristic that any choice keeps correct, and a full pass per node would cost as much as the
/// median selection itself.
fn widest_axis(slots: &[Slot]) -> usize {
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    let step = (slots.len() / EXTENT_SAMPLES).max(1);
    for r in slots.iter().step_by(step) {
        for a in 0..3 {
            lo[a] = lo[a].min(r[a]);
            hi[a] = hi[a].max(r[a]);
        }
    }
    let extent = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    let mut axis = 0;
    for a in 1..3 {
        if extent[a] > extent[axis] {
            axis = a;
        }
    }
    axis
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn depth_holds_the_bucket() {
        for n in [0, 1, 2, 11, 12, 13, 24, 25, 1000, 12_345] {
            for bucket in [1, 2, 3, 12, 64] {
                let d = depth_for(n, bucket);
                assert!(n.div_ceil(1 << d) <= bucket);
                if d > 0 {
                    assert!(n.div_ceil(1 << (d - 1)) > bucket);
                }
            }
        }
    }

    #[test]
    fn children_ranges_tile_the_parent() {
        let n = 1003;
        for level in 0..6 {
            for pos in 0..(1u32 << level) {
                assert_eq!(
                    range_start(n, level, pos),
                    range_start(n, level + 1, 2 * pos)
                );
                assert_eq!(
                    range_start(n, level, pos + 1),
                    range_start(n, level + 1, 2 * pos + 2)
                );
            }
        }
        assert_eq!(range_start(n, 5, 32), n);
    }

    #[test]
    fn widest_axis_ignores_the_flat_one() {
        let slots: Vec<Slot> = (0..10_000)
            .map(|i| [(i % 100) as f32, 0.5, (i / 100) as f32 * 1.5, 0.0, i as f32])
            .collect();
        assert_eq!(widest_axis(&slots), 2);
    }
}
