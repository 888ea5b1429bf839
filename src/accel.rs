//! The scene's acceleration structure: a bounding volume hierarchy over its bounded objects.
//!
//! [`Scene::intersect`](crate::scene::Scene::intersect) and
//! [`Scene::occluded`](crate::scene::Scene::occluded) go through it; unbounded objects (planes)
//! have no box and are tested one by one beside it. The tree is built on the first query,
//! from the objects as they are then: **objects must not be changed after the first
//! intersection**, or the tree no longer describes them (replace [`Scene::accel`] by
//! `Accel::default()` after a change to have it rebuilt).
//!
//! Queries give exactly the answer of testing every object in turn: the nearest hit, and among
//! hits at the same distance the object that comes first in the list.
//!
//! [`Scene::accel`]: crate::scene::Scene::accel

use crate::geometry::bvh::Bvh;
use crate::geometry::{Aabb, Hit, Ray};
use crate::object::Object;
use std::fmt;
use std::sync::OnceLock;

/// Most objects in one leaf of the scene's tree: objects cost more to test than the tree's
/// boxes, so leaves are kept small.
const MAX_LEAF: usize = 2;

/// Up to this many bounded objects, queries test each in turn instead of walking the tree:
/// its boxes cost more than the objects themselves (measured on the seed scene, two spheres:
/// the photon pass 13 % faster).
const LINEAR_MAX: usize = 4;

/// The lazily built tree over a scene's objects.
///
/// Derived state: it is built from [`Scene::objects`](crate::scene::Scene::objects) on first
/// use. Its `Default` is empty and unbuilt; a clone starts unbuilt too, so that a clone whose
/// objects are then modified builds its own tree; and any two compare equal.
#[derive(Default)]
pub struct Accel {
    built: OnceLock<ObjectBvh>,
}

impl Accel {
    /// The tree over `objects`, built on the first call. Later calls must pass the same
    /// objects (checked in debug builds by their count).
    pub fn get(&self, objects: &[Object]) -> &ObjectBvh {
        let bvh = self.built.get_or_init(|| ObjectBvh::build(objects));
        debug_assert_eq!(
            bvh.object_count,
            objects.len(),
            "scene objects changed after the acceleration structure was built"
        );
        bvh
    }

    /// Whether the tree has been built.
    pub fn is_built(&self) -> bool {
        self.built.get().is_some()
    }
}

impl Clone for Accel {
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl PartialEq for Accel {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl fmt::Debug for Accel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.built.get() {
            Some(bvh) => f
                .debug_struct("Accel")
                .field("bounded", &bvh.bvh.order().len())
                .field("unbounded", &bvh.unbounded.len())
                .field("nodes", &bvh.bvh.node_count())
                .finish(),
            None => f.write_str("Accel(unbuilt)"),
        }
    }
}

/// A tree over the bounded objects of a scene, and the list of the unbounded ones.
#[derive(Debug)]
pub struct ObjectBvh {
    bvh: Bvh,
    /// Object indices in the tree's leaf order.
    bounded: Vec<u32>,
    /// Indices of the objects without bounds, in scene order.
    unbounded: Vec<u32>,
    object_count: usize,
}

impl ObjectBvh {
    /// Builds the tree over `objects`.
    pub fn build(objects: &[Object]) -> Self {
        let mut boxes = Vec::new();
        let mut indices = Vec::new();
        let mut unbounded = Vec::new();
        for (i, object) in objects.iter().enumerate() {
            match object.shape.bounds() {
                Some(b) => {
                    boxes.push(b);
                    indices.push(i as u32);
                }
                None => unbounded.push(i as u32),
            }
        }
        let bvh = Bvh::build(&boxes, MAX_LEAF);
        let bounded = bvh.order().iter().map(|&k| indices[k as usize]).collect();
        Self {
            bvh,
            bounded,
            unbounded,
            object_count: objects.len(),
        }
    }

    /// Bounds of the bounded objects (padded by a rounding margin).
    pub fn bounds(&self) -> Aabb {
        self.bvh.bounds()
    }

    /// The nearest hit along `ray` closer than `t_max`, with the index of the object hit;
    /// among hits at the same distance, the object listed first.
    #[inline]
    pub fn intersect(&self, objects: &[Object], ray: &Ray, t_max: f32) -> Option<(Hit, usize)> {
        let mut best: Option<(Hit, usize)> = None;
        let mut limit = t_max;
        let mut consider = |i: usize, limit: &mut f32| {
            // An object listed before the current best also wins at the same distance: let it
            // report a hit at exactly the best t.
            let bound = match best {
                Some((_, j)) if i < j => next_up(*limit),
                _ => *limit,
            };
            if let Some(hit) = objects[i].shape.intersect(ray, bound) {
                *limit = hit.t;
                best = Some((hit, i));
            }
        };
        for &i in &self.unbounded {
            consider(i as usize, &mut limit);
        }
        if self.bounded.len() <= LINEAR_MAX {
            for &i in &self.bounded {
                consider(i as usize, &mut limit);
            }
            return best;
        }
        self.bvh.traverse(ray, limit, |range, mut limit| {
            for &i in &self.bounded[range] {
                consider(i as usize, &mut limit);
            }
            limit
        });
        best
    }

    /// Whether any object lies along `ray` closer than `t_max`.
    #[inline]
    pub fn occluded(&self, objects: &[Object], ray: &Ray, t_max: f32) -> bool {
        let test = |&i: &u32| objects[i as usize].shape.occluded(ray, t_max);
        if self.bounded.len() <= LINEAR_MAX {
            return self.unbounded.iter().chain(&self.bounded).any(test);
        }
        self.unbounded.iter().any(test)
            || self.bvh.any(ray, t_max, |range| {
                self.bounded[range]
                    .iter()
                    .any(|&i| objects[i as usize].shape.occluded(ray, t_max))
            })
    }
}

/// The next float above a non-negative `t` (`f32::next_up`, which needs Rust 1.86).
fn next_up(t: f32) -> f32 {
    if t.is_nan() || t == f32::INFINITY {
        t
    } else if t == 0.0 {
        f32::from_bits(1)
    } else {
        f32::from_bits(t.to_bits() + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shape::mesh::fixtures;
    use crate::geometry::shape::{Cuboid, Cylinder, Disk, Mesh, Plane, Rectangle, Shape, Sphere};
    use crate::geometry::{Transform, Vec3};
    use crate::sampling::{Rng, uniform_sphere};

    fn object(shape: Shape) -> Object {
        Object::new(shape, 0)
    }

    fn random_vec(rng: &mut Rng) -> Vec3 {
        Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32())
    }

    /// Many objects of every kind scattered over a 20-unit cube, some overlapping, some
    /// duplicated (equal hits, where only the list order decides), and two planes.
    fn random_objects(n: u64, seed: u64) -> Vec<Object> {
        let (ico, faces) = fixtures::icosphere(1);
        let mut objects = Vec::new();
        for i in 0..n {
            let mut rng = Rng::for_item(seed, 0, i);
            let c = random_vec(&mut rng) * 20.0 - Vec3::splat(10.0);
            let s = 0.2 + 1.5 * rng.next_f32();
            let transform = || {
                Transform::from_srt(
                    random_vec(&mut Rng::for_item(seed, 1, i)) * s + Vec3::splat(0.1),
                    random_vec(&mut Rng::for_item(seed, 2, i)) * 360.0,
                    c,
                )
                .unwrap()
            };
            let shape = match i % 6 {
                0 | 1 => Shape::Sphere(Sphere::new(c, s)),
                2 => Shape::Cuboid(Cuboid::new(transform())),
                3 => {
                    Shape::Mesh(Mesh::new(ico.clone(), None, faces.clone(), &transform()).unwrap())
                }
                4 => Shape::Cylinder(Cylinder::open(transform())),
                _ => {
                    if i % 12 == 5 {
                        Shape::Rectangle(Rectangle::new(transform()))
                    } else {
                        Shape::Disk(Disk::new(transform()))
                    }
                }
            };
            objects.push(object(shape));
            if i % 17 == 0 {
                let again = objects.last().unwrap().clone();
                objects.push(again);
            }
        }
        objects.insert(
            n as usize / 2,
            object(Shape::Plane(Plane::new(Vec3::new(0.0, -9.0, 0.0), Vec3::Y))),
        );
        objects.push(object(Shape::Plane(Plane::new(
            Vec3::new(9.5, 0.0, 0.0),
            Vec3::new(-1.0, 0.1, 0.0),
        ))));
        objects
    }

    /// The linear loop the tree replaces.
    fn brute_force(objects: &[Object], ray: &Ray, t_max: f32) -> Option<(Hit, usize)> {
        let mut best = None;
        let mut t_max = t_max;
        for (i, o) in objects.iter().enumerate() {
            if let Some(hit) = o.shape.intersect(ray, t_max) {
                t_max = hit.t;
                best = Some((hit, i));
            }
        }
        best
    }

    #[test]
    fn tree_hits_equal_brute_force_hits() {
        for (n, seed) in [(1, 1), (5, 2), (60, 3), (400, 4)] {
            let objects = random_objects(n, seed);
            let bvh = ObjectBvh::build(&objects);
            let mut hits = 0;
            for k in 0..4000 {
                let mut rng = Rng::for_item(seed, 7, k);
                let origin = random_vec(&mut rng) * 30.0 - Vec3::splat(15.0);
                let dir = if k % 7 == 0 {
                    // Axis-aligned rays.
                    let mut d = Vec3::ZERO;
                    d[(k % 3) as usize] = if k % 2 == 0 { 1.0 } else { -1.0 };
                    d
                } else {
                    uniform_sphere(rng.next_f32(), rng.next_f32())
                };
                let ray = Ray::new(origin, dir);
                let t_max = if k % 3 == 0 {
                    f32::INFINITY
                } else {
                    40.0 * rng.next_f32()
                };
                let expected = brute_force(&objects, &ray, t_max);
                let got = bvh.intersect(&objects, &ray, t_max);
                assert_eq!(got, expected, "n = {n}, ray {k}: {ray:?}, t_max {t_max}");
                let blocked = objects
                    .iter()
                    .any(|o| o.shape.intersect(&ray, t_max).is_some());
                assert_eq!(bvh.occluded(&objects, &ray, t_max), blocked, "ray {k}");
                hits += usize::from(expected.is_some());
            }
            assert!(hits > 100, "too few hits ({hits}) to mean anything");
        }
    }

    #[test]
    fn duplicates_resolve_to_the_first_listed() {
        let s = Shape::Sphere(Sphere::new(Vec3::ZERO, 1.0));
        let objects: Vec<Object> = (0..9).map(|_| object(s.clone())).collect();
        let bvh = ObjectBvh::build(&objects);
        let ray = Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z);
        assert_eq!(bvh.intersect(&objects, &ray, f32::INFINITY).unwrap().1, 0);
    }

    #[test]
    fn accel_is_lazy_and_derived() {
        let objects = random_objects(10, 9);
        let a = Accel::default();
        assert!(!a.is_built());
        assert_eq!(format!("{a:?}"), "Accel(unbuilt)");
        a.get(&objects);
        assert!(a.is_built());
        assert!(format!("{a:?}").contains("unbounded: 2"));
        let b = a.clone();
        assert!(!b.is_built());
        assert_eq!(a, b);
    }

    #[test]
    fn next_up_is_the_next_float() {
        assert_eq!(next_up(1.0), 1.0 + f32::EPSILON);
        assert!(next_up(0.0) > 0.0);
        assert_eq!(next_up(f32::INFINITY), f32::INFINITY);
    }
}
