//! A bounding volume hierarchy over anything with a box: the triangles of a mesh, the objects of
//! a scene.
//!
//! Built top-down with the surface area heuristic evaluated on bins (Wald, "On fast
//! construction of SAH-based bounding volume hierarchies", 2007), flattened depth-first into
//! 32-byte nodes, and traversed iteratively, nearer child first. The tree knows nothing of the
//! primitives: it hands the caller ranges of a permutation to test, so one tree serves meshes and
//! scenes alike.
//!
//! Written by hand because it beats the maintained crate made for the job: `benches/bvh.rs`
//! traces the same rays through it and through `obvhs` (PLOC, compressed eight-wide nodes) on
//! meshes of 1 M and 5 M triangles, and ours builds as fast on one thread and traces primary rays
//! a fifth faster, shadow rays as fast or faster (BENCHMARKS.md, "Meshes at their real size"), at
//! three times the crate's node memory.

use super::{Aabb, Ray, Vec3};
use glam::Vec4;
use std::mem::MaybeUninit;
use std::ops::Range;

/// Bins per axis of the SAH sweep: past 16 the trees hardly improve (Wald 2007).
const BINS: usize = 16;

/// Cost of visiting a node relative to testing one primitive, in the SAH.
const TRAVERSAL_COST: f32 = 1.0;

/// Deepest a tree may grow. Binned SAH never gets near it on real input; the limit lets the
/// traversal stack live in a fixed array.
const MAX_DEPTH: usize = 64;

/// Below this many primitives a subtree is built on the current thread: forking costs more
/// than it saves.
const PARALLEL_THRESHOLD: usize = 16 * 1024;

/// Boxes are widened by this fraction of their coordinates' magnitude (about 8 ulps), so that
/// a hit a shape reports within rounding outside its own bounds, where a grazing ray meets it,
/// is never culled by the tree.
const BOX_PAD: f32 = 1e-6;

/// One node of the binary tree the build makes (and [`collapse`] turns four-wide).
///
/// Depth-first layout: an inner node's first child is the next node, its second child is at
/// `offset`; a leaf's primitives are `order[offset..offset + count]`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
struct Node {
    min: [f32; 3],
    offset: u32,
    max: [f32; 3],
    /// `count << 2`: the primitive count, 0 for an inner node.
    meta: u32,
}

impl Node {
    fn count(&self) -> u32 {
        self.meta >> 2
    }

    fn bounds(&self) -> Aabb {
        Aabb {
            min: Vec3::from(self.min),
            max: Vec3::from(self.max),
        }
    }
}

/// A node of the traversed tree: up to four children's boxes side by side (one SIMD lane
/// each, 128 bytes, two cache lines), so that one ray meets all four in one go.
///
/// Unused slots hold a box at +infinity, which no ray enters.
#[derive(Clone, Debug, PartialEq)]
#[repr(C, align(64))]
struct Node4 {
    /// Per axis, the four children's smallest coordinate.
    min: [Vec4; 3],
    /// Per axis, the four children's largest coordinate.
    max: [Vec4; 3],
    /// Per child: the node index of an inner child, the first position in [`Bvh::order`] of
    /// a leaf.
    child: [u32; 4],
    /// Per child: 0 for an inner child, the primitive count of a leaf.
    count: [u32; 4],
}

/// A child slot no ray enters.
const UNUSED: f32 = f32::INFINITY;

/// A ray prepared for box tests: origin and reciprocal direction splatted per axis, without
/// NaN-producing infinities.
#[derive(Clone, Copy, Debug)]
struct BoxRay {
    origin: [Vec4; 3],
    inv_dir: [Vec4; 3],
}

impl BoxRay {
    fn new(ray: &Ray) -> Self {
        // A zero component would give an infinite reciprocal, and `0 * inf` (an origin on a
        // slab's plane) NaN; the largest finite value keeps the products defined and the
        // parallel slab test right: inside the slab both distances straddle 0, outside they do
        // not.
        let inv = |d: f32| {
            if d == 0.0 {
                f32::MAX.copysign(d)
            } else {
                d.recip()
            }
        };
        Self {
            origin: [0, 1, 2].map(|a| Vec4::splat(ray.origin[a])),
            inv_dir: [0, 1, 2].map(|a| Vec4::splat(inv(ray.dir[a]))),
        }
    }

    /// The entry distances into the node's four boxes and the mask of those the ray meets
    /// within `[0, t_max)`.
    ///
    /// The exit is widened by pbrt-v4's `1 + 2 gamma(3)` so that rounding of the slab distances
    /// cannot make a ray through an edge or corner of a box miss it.
    #[inline(always)]
    fn enter(&self, node: &Node4, t_max: f32) -> (Vec4, u32) {
        let mut near = Vec4::ZERO;
        let mut far = Vec4::splat(t_max);
        for a in 0..3 {
            let t0 = (node.min[a] - self.origin[a]) * self.inv_dir[a];
            let t1 = (node.max[a] - self.origin[a]) * self.inv_dir[a];
            near = near.max(t0.min(t1));
            far = far.min(t0.max(t1));
        }
        let far = far * (1.0 + 6.0 * f32::EPSILON);
        let hit = near.cmple(far) & near.cmplt(Vec4::splat(t_max));
        (near, hit.bitmask())
    }
}

/// A bounding volume hierarchy over a list of boxes.
///
/// The tree refers to primitives by their position in [`Bvh::order`], a permutation of the
/// indices of the boxes it was built from, so that each leaf covers a contiguous range. It is
/// built as a binary tree and then collapsed into one of four children per node.
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    nodes: Vec<Node4>,
    order: Vec<u32>,
    bounds: Aabb,
}

/// A primitive during the build: its box and the centre the split sorts by.
#[derive(Clone, Copy)]
struct Item {
    bounds: Aabb,
    centroid: Vec3,
    index: u32,
}

/// Entries of a traversal stack: at most three children are left behind per level.
const STACK: usize = 3 * MAX_DEPTH + 4;

impl Bvh {
    /// Builds a tree over `bounds`; leaves hold at most `max_leaf` primitives unless they are
    /// too alike to split. Empty boxes are kept (in a leaf of their own kind) but never hit.
    pub fn build(bounds: &[Aabb], max_leaf: usize) -> Self {
        let max_leaf = max_leaf.clamp(1, 1 << 20);
        let mut items: Vec<Item> = bounds
            .iter()
            .enumerate()
            .map(|(index, &b)| {
                let bounds = pad(b);
                Item {
                    bounds,
                    centroid: if bounds.is_empty() {
                        Vec3::ZERO
                    } else {
                        bounds.center()
                    },
                    index: index as u32,
                }
            })
            .collect();
        let mut binary = Vec::with_capacity(2 * items.len() / max_leaf.max(2) + 1);
        if !items.is_empty() {
            build_into(&mut items, 0, max_leaf, 0, &mut binary);
        }
        let mut nodes = Vec::with_capacity(binary.len() / 3 + 1);
        if !binary.is_empty() {
            collapse(&binary, 0, &mut nodes);
        }
        Self {
            nodes,
            order: items.iter().map(|item| item.index).collect(),
            bounds: binary.first().map_or(Aabb::EMPTY, Node::bounds),
        }
    }

    /// Positions in the input of the primitives, in the order the leaves refer to them.
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// Number of (four-wide) nodes.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bounds of everything in the tree (padded by the rounding margin); empty for an empty
    /// tree.
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Visits the leaves `ray` may hit before `t_max`, nearer ones first, calling
    /// `leaf(range, t_max)` with a range of positions in [`Bvh::order`] and the current limit;
    /// `leaf` returns the new limit (the distance of the nearest hit so far, or the old limit).
    /// Returns the final limit.
    #[inline]
    pub fn traverse(
        &self,
        ray: &Ray,
        mut t_max: f32,
        mut leaf: impl FnMut(Range<usize>, f32) -> f32,
    ) -> f32 {
        if self.nodes.is_empty() {
            return t_max;
        }
        let r = BoxRay::new(ray);
        // (child, count, entry distance), as in a node's slots. Left uninitialised: zeroing
        // it cost a tenth of a traversal; only entries below `top` are read.
        let mut stack = [MaybeUninit::<(u32, u32, f32)>::uninit(); STACK];
        stack[0].write((0, 0, 0.0));
        let mut top = 1;
        while top > 0 {
            top -= 1;
            // SAFETY: entries below `top` have all been written.
            let (child, count, t_enter) = unsafe { stack[top].assume_init() };
            if t_enter >= t_max {
                continue;
            }
            if count > 0 {
                let first = child as usize;
                t_max = leaf(first..first + count as usize, t_max);
                continue;
            }
            let node = &self.nodes[child as usize];
            let (near, mut mask) = r.enter(node, t_max);
            // Push the children met, farthest first, so that the nearest is popped next.
            let base = top;
            while mask != 0 {
                let i = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let entry = (node.child[i], node.count[i], near[i]);
                // Insertion into the run above `base`, kept in decreasing distance.
                let mut j = top;
                // SAFETY: `base <= j - 1 < top`, written.
                while j > base && unsafe { stack[j - 1].assume_init() }.2 < entry.2 {
                    stack[j] = stack[j - 1];
                    j -= 1;
                }
                stack[j].write(entry);
                top += 1;
            }
        }
        t_max
    }

    /// Whether `leaf(range)` returns true for any leaf `ray` may hit before `t_max` (for
    /// shadow rays: stops at the first).
    #[inline]
    pub fn any(&self, ray: &Ray, t_max: f32, mut leaf: impl FnMut(Range<usize>) -> bool) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let r = BoxRay::new(ray);
        let mut stack = [MaybeUninit::<(u32, u32)>::uninit(); STACK];
        stack[0].write((0, 0));
        let mut top = 1;
        while top > 0 {
            top -= 1;
            // SAFETY: entries below `top` have all been written.
            let (child, count) = unsafe { stack[top].assume_init() };
            if count > 0 {
                let first = child as usize;
                if leaf(first..first + count as usize) {
                    return true;
                }
                continue;
            }
            let node = &self.nodes[child as usize];
            let (_, mut mask) = r.enter(node, t_max);
            while mask != 0 {
                let i = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                stack[top].write((node.child[i], node.count[i]));
                top += 1;
            }
        }
        false
    }
}

/// Collapses the binary subtree at `at` into four-wide nodes appended to `out`, depth-first;
/// returns the index of its root. A binary leaf at the root becomes a node with one leaf
/// child.
fn collapse(binary: &[Node], at: usize, out: &mut Vec<Node4>) -> u32 {
    let children = |i: usize| [i + 1, binary[i].offset as usize];
    let mut kids: Vec<usize> = if binary[at].count() > 0 {
        vec![at]
    } else {
        children(at).to_vec()
    };
    // Open the largest inner child until there are four: the largest boxes are the ones rays
    // most often enter, so their children are the ones most worth testing together.
    while kids.len() < 4 {
        let widest = kids
            .iter()
            .enumerate()
            .filter(|(_, k)| binary[**k].count() == 0)
            .max_by(|(_, a), (_, b)| {
                let area = |k: usize| binary[k].bounds().surface_area();
                area(**a).total_cmp(&area(**b))
            })
            .map(|(slot, _)| slot);
        let Some(slot) = widest else { break };
        let [first, second] = children(kids[slot]);
        kids[slot] = first;
        kids.push(second);
    }
    let index = out.len();
    out.push(Node4 {
        min: [Vec4::splat(UNUSED); 3],
        max: [Vec4::splat(UNUSED); 3],
        child: [0; 4],
        count: [0; 4],
    });
    for (slot, &k) in kids.iter().enumerate() {
        let node = &binary[k];
        let (child, count) = if node.count() > 0 {
            (node.offset, node.count())
        } else {
            (collapse(binary, k, out), 0)
        };
        let n = &mut out[index];
        for a in 0..3 {
            n.min[a][slot] = node.min[a];
            n.max[a][slot] = node.max[a];
        }
        n.child[slot] = child;
        n.count[slot] = count;
    }
    index as u32
}

/// `b` widened by [`BOX_PAD`] of its magnitude.
fn pad(b: Aabb) -> Aabb {
    if b.is_empty() {
        return b;
    }
    let margin = BOX_PAD * b.min.abs().max(b.max.abs()).max_element().max(1.0);
    Aabb {
        min: b.min - Vec3::splat(margin),
        max: b.max + Vec3::splat(margin),
    }
}

/// Bounds of the items' boxes and of their centroids.
fn bounds_of(items: &[Item]) -> (Aabb, Aabb) {
    items
        .iter()
        .fold((Aabb::EMPTY, Aabb::EMPTY), |(b, c), item| {
            (b.union(item.bounds), c.grow(item.centroid))
        })
}

/// Where to split a node: the axis and how many bins go left, with the SAH cost.
#[derive(Clone, Copy)]
struct Split {
    axis: usize,
    bins_left: usize,
    cost: f32,
}

/// The bin of a centroid coordinate.
#[inline]
fn bin_of(c: f32, min: f32, scale: f32) -> usize {
    (((c - min) * scale) as usize).min(BINS - 1)
}

/// The cheapest binned SAH split over all three axes, costed relative to the node's area.
fn best_split(items: &[Item], centroids: &Aabb) -> Option<Split> {
    let extent = centroids.extent();
    let mut best: Option<Split> = None;
    for axis in 0..3 {
        if extent[axis] <= 0.0 {
            continue;
        }
        let min = centroids.min[axis];
        let scale = BINS as f32 / extent[axis];
        let mut bin_bounds = [Aabb::EMPTY; BINS];
        let mut bin_counts = [0usize; BINS];
        for item in items {
            let b = bin_of(item.centroid[axis], min, scale);
            bin_bounds[b] = bin_bounds[b].union(item.bounds);
            bin_counts[b] += 1;
        }
        // Sweep from the right, then from the left, pricing each of the BINS - 1 planes.
        let mut right_area = [0.0f32; BINS];
        let mut acc = Aabb::EMPTY;
        let mut right_count = [0usize; BINS];
        let mut n = 0;
        for i in (1..BINS).rev() {
            acc = acc.union(bin_bounds[i]);
            n += bin_counts[i];
            right_area[i] = acc.surface_area();
            right_count[i] = n;
        }
        let mut acc = Aabb::EMPTY;
        let mut n = 0;
        for i in 0..BINS - 1 {
            acc = acc.union(bin_bounds[i]);
            n += bin_counts[i];
            let (nr, ar) = (right_count[i + 1], right_area[i + 1]);
            if n == 0 || nr == 0 {
                continue;
            }
            let cost = acc.surface_area() * n as f32 + ar * nr as f32;
            if best.as_ref().is_none_or(|b| cost < b.cost) {
                best = Some(Split {
                    axis,
                    bins_left: i + 1,
                    cost,
                });
            }
        }
    }
    best
}

/// Builds the subtree over `items` (whose primitives start at position `first` of the final
/// order) depth-first into `nodes`, reordering `items` so that each leaf is contiguous.
fn build_into(
    items: &mut [Item],
    first: usize,
    max_leaf: usize,
    depth: usize,
    nodes: &mut Vec<Node>,
) {
    let (bounds, centroids) = bounds_of(items);
    let this = nodes.len();
    nodes.push(Node {
        min: bounds.min.into(),
        offset: first as u32,
        max: bounds.max.into(),
        meta: (items.len() as u32) << 2,
    });
    let n = items.len();
    if n == 1 || depth + 1 >= MAX_DEPTH {
        return;
    }
    let leaf_cost = n as f32;
    let area = bounds.surface_area();
    let split = best_split(items, &centroids);
    let mid = match split {
        Some(s) => {
            let split_cost = if area > 0.0 {
                TRAVERSAL_COST + s.cost / area
            } else {
                // Points (empty-volume, zero-area boxes): any split is as good as none.
                leaf_cost
            };
            if split_cost >= leaf_cost && n <= max_leaf {
                return;
            }
            let min = centroids.min[s.axis];
            let scale = BINS as f32 / centroids.extent()[s.axis];
            partition(items, |item| {
                bin_of(item.centroid[s.axis], min, scale) < s.bins_left
            })
        }
        // All centroids coincide: nothing tells the primitives apart, so halve the list if it
        // is too long for a leaf.
        None if n > max_leaf => n / 2,
        None => return,
    };
    let (left, right) = items.split_at_mut(mid);
    if n >= PARALLEL_THRESHOLD {
        let (mut left_nodes, mut right_nodes) = (Vec::new(), Vec::new());
        rayon::join(
            || build_into(left, first, max_leaf, depth + 1, &mut left_nodes),
            || build_into(right, first + mid, max_leaf, depth + 1, &mut right_nodes),
        );
        append_subtree(nodes, left_nodes);
        let second = nodes.len();
        append_subtree(nodes, right_nodes);
        nodes[this].offset = second as u32;
    } else {
        build_into(left, first, max_leaf, depth + 1, nodes);
        nodes[this].offset = nodes.len() as u32;
        build_into(right, first + mid, max_leaf, depth + 1, nodes);
    }
    nodes[this].meta = 0;
}

/// Appends a subtree built on its own (node indices from 0), relocating its inner nodes'
/// second-child links.
fn append_subtree(nodes: &mut Vec<Node>, subtree: Vec<Node>) {
    let base = nodes.len() as u32;
    nodes.extend(subtree.into_iter().map(|mut node| {
        if node.count() == 0 {
            node.offset += base;
        }
        node
    }));
}

/// Moves the items for which `left` holds to the front; returns how many there are. Both
/// halves are non-empty when the split came from [`best_split`].
fn partition(items: &mut [Item], left: impl Fn(&Item) -> bool) -> usize {
    let mut i = 0;
    for j in 0..items.len() {
        if left(&items[j]) {
            items.swap(i, j);
            i += 1;
        }
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    fn random_boxes(n: u64, seed: u64) -> Vec<Aabb> {
        (0..n)
            .map(|i| {
                let mut rng = Rng::for_item(seed, 0, i);
                let c = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 20.0
                    - Vec3::splat(10.0);
                let h = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 0.5;
                Aabb {
                    min: c - h,
                    max: c + h,
                }
            })
            .collect()
    }

    /// Slab test in f64 against the exact box, for reference.
    fn ray_meets(b: &Aabb, ray: &Ray, t_max: f32) -> bool {
        let (mut lo, mut hi) = (0.0f64, t_max as f64);
        for a in 0..3 {
            let (o, d) = (ray.origin[a] as f64, ray.dir[a] as f64);
            let (min, max) = (b.min[a] as f64, b.max[a] as f64);
            if d == 0.0 {
                if o < min || o > max {
                    return false;
                }
                continue;
            }
            let (t0, t1) = ((min - o) / d, (max - o) / d);
            lo = lo.max(t0.min(t1));
            hi = hi.min(t0.max(t1));
        }
        lo <= hi
    }

    /// The used slots of a node: (box, child, count).
    fn slots(node: &Node4) -> impl Iterator<Item = (Aabb, u32, u32)> + '_ {
        (0..4).filter(|&i| node.min[0][i] != UNUSED).map(|i| {
            let b = Aabb {
                min: Vec3::new(node.min[0][i], node.min[1][i], node.min[2][i]),
                max: Vec3::new(node.max[0][i], node.max[1][i], node.max[2][i]),
            };
            (b, node.child[i], node.count[i])
        })
    }

    /// Checks that every leaf's box holds its primitives and every inner slot's box its
    /// child's boxes, that links are in range, and that the leaves tile the order; returns
    /// the largest leaf.
    fn check_structure(bvh: &Bvh, boxes: &[Aabb]) -> u32 {
        let (mut covered, mut largest) = (0, 0);
        for node in &bvh.nodes {
            for (b, child, count) in slots(node) {
                if count > 0 {
                    covered += count as usize;
                    largest = largest.max(count);
                    for &i in &bvh.order()[child as usize..(child + count) as usize] {
                        let p = boxes[i as usize];
                        assert!(b.contains(p.min) && b.contains(p.max));
                    }
                } else {
                    assert!((child as usize) < bvh.nodes.len());
                    for (c, _, _) in slots(&bvh.nodes[child as usize]) {
                        assert!(b.contains(c.min) && b.contains(c.max));
                    }
                }
            }
        }
        assert_eq!(covered, boxes.len());
        largest
    }

    #[test]
    fn every_primitive_is_in_exactly_one_leaf() {
        for n in [0, 1, 2, 7, 100, 5000] {
            let boxes = random_boxes(n, 3);
            let bvh = Bvh::build(&boxes, 4);
            let mut seen = vec![0; n as usize];
            for &i in bvh.order() {
                seen[i as usize] += 1;
            }
            assert!(seen.iter().all(|&c| c == 1), "n = {n}");
            check_structure(&bvh, &boxes);
            // Collapsing fills the nodes: far fewer than a binary tree's 2n / 4 + ...
            if n >= 100 {
                assert!(bvh.node_count() < n as usize / 2, "{}", bvh.node_count());
            }
        }
    }

    #[test]
    fn traversal_visits_every_box_the_ray_meets() {
        let boxes = random_boxes(2000, 5);
        let bvh = Bvh::build(&boxes, 2);
        for i in 0..500 {
            let mut rng = Rng::for_item(6, 0, i);
            let o = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 30.0
                - Vec3::splat(15.0);
            let mut d = crate::sampling::uniform_sphere(rng.next_f32(), rng.next_f32());
            if i % 5 == 0 {
                // Axis-parallel rays, where the reciprocal direction has infinities.
                d = Vec3::ZERO;
                d[(i / 5 % 3) as usize] = if i % 2 == 0 { 1.0 } else { -1.0 };
            }
            let ray = Ray::new(o, d);
            let t_max = 5.0 + 20.0 * rng.next_f32();
            let mut visited = vec![false; boxes.len()];
            bvh.traverse(&ray, t_max, |range, t| {
                for &k in &bvh.order()[range] {
                    visited[k as usize] = true;
                }
                t
            });
            let mut any = false;
            let found = bvh.any(&ray, t_max, |range| {
                any |= !range.is_empty();
                false
            });
            assert!(!found);
            for (k, b) in boxes.iter().enumerate() {
                if ray_meets(b, &ray, t_max) {
                    assert!(visited[k], "ray {i} missed box {k}");
                    assert!(any);
                }
            }
        }
    }

    #[test]
    fn coincident_boxes_split_into_small_leaves() {
        let boxes = vec![
            Aabb {
                min: Vec3::ZERO,
                max: Vec3::ONE
            };
            100
        ];
        let bvh = Bvh::build(&boxes, 4);
        assert!(check_structure(&bvh, &boxes) <= 4);
    }

    #[test]
    fn large_builds_run_in_parallel_and_stay_consistent() {
        let boxes = random_boxes(3 * PARALLEL_THRESHOLD as u64, 9);
        let bvh = Bvh::build(&boxes, 4);
        let mut seen = vec![false; boxes.len()];
        for &i in bvh.order() {
            assert!(!seen[i as usize]);
            seen[i as usize] = true;
        }
        check_structure(&bvh, &boxes);
    }
}
