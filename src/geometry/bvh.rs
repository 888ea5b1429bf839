//! A bounding volume hierarchy over anything with a box: the triangles of a mesh, the objects of
//! a scene.
//!
//! Built top-down with the surface area heuristic evaluated on bins (Wald, "On fast
//! construction of SAH-based bounding volume hierarchies", 2007), flattened depth-first into
//! 32-byte nodes, and traversed iteratively, nearer child first. The tree knows nothing of the
//! primitives: it hands the caller ranges of a permutation to test, so one tree serves meshes and
//! scenes alike.

use super::{Aabb, Ray, Vec3};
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

/// One node of the flattened tree.
///
/// Depth-first layout: an inner node's first child is the next node, its second child is at
/// `offset`; a leaf's primitives are `order[offset..offset + count]`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
struct Node {
    min: [f32; 3],
    offset: u32,
    max: [f32; 3],
    /// `count << 2 | axis`: primitive count (0 for an inner node) and split axis.
    meta: u32,
}

impl Node {
    fn count(&self) -> u32 {
        self.meta >> 2
    }

    fn axis(&self) -> usize {
        (self.meta & 3) as usize
    }

    fn bounds(&self) -> Aabb {
        Aabb {
            min: Vec3::from(self.min),
            max: Vec3::from(self.max),
        }
    }
}

/// A ray prepared for box tests: reciprocal direction with no NaN-producing infinities.
#[derive(Clone, Copy, Debug)]
struct BoxRay {
    origin: Vec3,
    inv_dir: Vec3,
    negative: [bool; 3],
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
            origin: ray.origin,
            inv_dir: Vec3::new(inv(ray.dir.x), inv(ray.dir.y), inv(ray.dir.z)),
            negative: [ray.dir.x < 0.0, ray.dir.y < 0.0, ray.dir.z < 0.0],
        }
    }

    /// The entry distance into the node's box if the ray meets it within `[0, t_max)`.
    ///
    /// The exit is widened by pbrt-v4's `1 + 2 gamma(3)` so that rounding of the slab distances
    /// cannot make a ray through an edge or corner of a box miss it.
    #[inline(always)]
    fn enter(&self, node: &Node, t_max: f32) -> Option<f32> {
        let t0 = (Vec3::from(node.min) - self.origin) * self.inv_dir;
        let t1 = (Vec3::from(node.max) - self.origin) * self.inv_dir;
        let near = t0.min(t1).max_element().max(0.0);
        let far = t0.max(t1).min_element() * (1.0 + 6.0 * f32::EPSILON);
        (near <= far && near < t_max).then_some(near)
    }
}

/// A bounding volume hierarchy over a list of boxes.
///
/// The tree refers to primitives by their position in [`Bvh::order`], a permutation of the
/// indices of the boxes it was built from, so that each leaf covers a contiguous range.
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
}

/// A primitive during the build: its box and the centre the split sorts by.
#[derive(Clone, Copy)]
struct Item {
    bounds: Aabb,
    centroid: Vec3,
    index: u32,
}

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
        let mut nodes = Vec::with_capacity(2 * items.len() / max_leaf.max(2) + 1);
        if !items.is_empty() {
            build_into(&mut items, 0, max_leaf, 0, &mut nodes);
        }
        Self {
            nodes,
            order: items.iter().map(|item| item.index).collect(),
        }
    }

    /// Positions in the input of the primitives, in the order the leaves refer to them.
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    /// Number of nodes (inner and leaves).
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bounds of everything in the tree (padded by the rounding margin); empty for an empty
    /// tree.
    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map_or(Aabb::EMPTY, Node::bounds)
    }

    /// Visits the leaves `ray` may hit before `t_max`, nearer subtrees first, calling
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
        let Some(root) = self.nodes.first() else {
            return t_max;
        };
        let r = BoxRay::new(ray);
        if r.enter(root, t_max).is_none() {
            return t_max;
        }
        let mut stack = [(0u32, 0f32); MAX_DEPTH];
        let mut top = 0;
        let mut current = 0usize;
        loop {
            let node = &self.nodes[current];
            let count = node.count();
            if count > 0 {
                let first = node.offset as usize;
                t_max = leaf(first..first + count as usize, t_max);
            } else {
                let (mut near, mut far) = (current + 1, node.offset as usize);
                if r.negative[node.axis()] {
                    std::mem::swap(&mut near, &mut far);
                }
                let t_near = r.enter(&self.nodes[near], t_max);
                let t_far = r.enter(&self.nodes[far], t_max);
                match (t_near, t_far) {
                    (Some(a), Some(b)) => {
                        // Nearer entry first; the split axis only breaks ties.
                        let ((first, _), second) = if b < a {
                            ((far, b), (near, a))
                        } else {
                            ((near, a), (far, b))
                        };
                        stack[top] = (second.0 as u32, second.1);
                        top += 1;
                        current = first;
                        continue;
                    }
                    (Some(_), None) => {
                        current = near;
                        continue;
                    }
                    (None, Some(_)) => {
                        current = far;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            // Pop the next subtree still nearer than the nearest hit.
            loop {
                if top == 0 {
                    return t_max;
                }
                top -= 1;
                let (node, t_enter) = stack[top];
                if t_enter < t_max {
                    current = node as usize;
                    break;
                }
            }
        }
    }

    /// Whether `leaf(range)` returns true for any leaf `ray` may hit before `t_max` (for
    /// shadow rays: stops at the first).
    #[inline]
    pub fn any(&self, ray: &Ray, t_max: f32, mut leaf: impl FnMut(Range<usize>) -> bool) -> bool {
        let Some(root) = self.nodes.first() else {
            return false;
        };
        let r = BoxRay::new(ray);
        if r.enter(root, t_max).is_none() {
            return false;
        }
        let mut stack = [0u32; MAX_DEPTH];
        let mut top = 0;
        let mut current = 0usize;
        loop {
            let node = &self.nodes[current];
            let count = node.count();
            if count > 0 {
                let first = node.offset as usize;
                if leaf(first..first + count as usize) {
                    return true;
                }
            } else {
                let (near, far) = (current + 1, node.offset as usize);
                let hit_near = r.enter(&self.nodes[near], t_max).is_some();
                let hit_far = r.enter(&self.nodes[far], t_max).is_some();
                match (hit_near, hit_far) {
                    (true, true) => {
                        stack[top] = far as u32;
                        top += 1;
                        current = near;
                        continue;
                    }
                    (true, false) => {
                        current = near;
                        continue;
                    }
                    (false, true) => {
                        current = far;
                        continue;
                    }
                    (false, false) => {}
                }
            }
            if top == 0 {
                return false;
            }
            top -= 1;
            current = stack[top] as usize;
        }
    }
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
    let axis = split.map_or(0, |s| s.axis);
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
    nodes[this].meta = axis as u32;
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
            // Every leaf's box holds its primitives; every inner node's box its children's.
            for (k, node) in bvh.nodes.iter().enumerate() {
                let b = node.bounds();
                if node.count() > 0 {
                    let range = node.offset as usize..(node.offset + node.count()) as usize;
                    for &i in &bvh.order()[range] {
                        let p = boxes[i as usize];
                        assert!(b.contains(p.min) && b.contains(p.max));
                    }
                } else {
                    for child in [k + 1, node.offset as usize] {
                        let c = bvh.nodes[child].bounds();
                        assert!(b.contains(c.min) && b.contains(c.max));
                    }
                }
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
        assert!(bvh.nodes.iter().all(|n| n.count() <= 4));
        assert_eq!(bvh.order().len(), 100);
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
        // Links stay in range and leaves' ranges tile the order.
        let mut covered = 0;
        for node in &bvh.nodes {
            if node.count() == 0 {
                assert!((node.offset as usize) < bvh.nodes.len());
            } else {
                covered += node.count() as usize;
            }
        }
        assert_eq!(covered, boxes.len());
    }
}
