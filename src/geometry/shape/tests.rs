//! The shape test suite.
//!
//! Modeled on pbrt-v4's `shapes_test.cpp` (random rays checked against each shape's implicit
//! equation, and its "reintersect" test of rays spawned from hit points) and on ekarpp/lumo's
//! `test_object!` macro (one suite, instantiated for every shape by [`shape_suite!`]).
//!
//! Each shape is described a second time here, by its canonical kind and its object-to-world
//! map, so that the checks do not trust the code they test: a hit point must satisfy the
//! canonical implicit equation, a normal must be a supporting direction of the canonical convex
//! body (which holds on faces, edges and the cone's apex alike) and, away from edges, the
//! gradient of the active face; the closed-form cases work their distances out by hand.

use super::mesh::fixtures;
use super::{Cone, Cuboid, Cylinder, Disk, Mesh, Plane, Rectangle, Shape, Sphere};
use crate::geometry::{Aabb, Hit, Ray, SPAWN_EPSILON, Transform, Vec3};
use crate::sampling::{Rng, uniform_sphere};
use glam::{Affine3A, Quat};

/// Rays per randomized check, as in pbrt-v4.
const RAYS: u64 = 1000;
/// Spawned directions tried from each hit point in the reintersection checks.
const DIRS_PER_HIT: u64 = 4;

/// The canonical geometry behind a shape, in its object space.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    /// The unit sphere about the origin.
    Sphere,
    /// The plane y = 0, normal +y.
    Plane,
    /// The cube `[-0.5, 0.5]^3`.
    Cube,
    /// Radius 1 about +y, y in `[0, 1]`, both caps.
    Cylinder,
    /// Base disc radius 1 at y = 0, apex (0, 1, 0).
    Cone,
    /// The square `[-1, 1]²` at z = 0, normal +z.
    Rectangle,
    /// The unit disc at z = 0, normal +z.
    Disk,
    /// Radius 1 about +y, y in `[0, 1]`, no caps.
    OpenCylinder,
    /// A convex polyhedron (a tessellated sphere as a mesh).
    Polyhedron(&'static Polyhedron),
}

/// A convex polyhedron described independently of the mesh that renders it: the planes of its
/// faces, its vertices and its edges.
#[derive(Debug, PartialEq)]
struct Polyhedron {
    /// Outward unit normal and offset of each face's plane: the body is `n·p <= d`.
    planes: Vec<(Vec3, f32)>,
    vertices: Vec<Vec3>,
    edges: Vec<(Vec3, Vec3)>,
}

impl Polyhedron {
    /// The polyhedron of a closed convex triangle mesh (leaked: the suite's kinds are `Copy`).
    fn of(positions: &[Vec3], faces: &[[u32; 3]]) -> &'static Self {
        let planes = faces
            .iter()
            .map(|f| {
                let [a, b, c] = f.map(|i| positions[i as usize]);
                let n = (b - a).cross(c - a).normalize();
                (n, n.dot(a))
            })
            .collect();
        let edges = faces
            .iter()
            .flat_map(|f| {
                let [a, b, c] = f.map(|i| positions[i as usize]);
                [(a, b), (b, c), (c, a)]
            })
            .collect();
        Box::leak(Box::new(Self {
            planes,
            vertices: positions.to_vec(),
            edges,
        }))
    }
}

/// One smooth piece of a canonical surface, evaluated at a point.
#[derive(Clone, Copy, Debug)]
struct Piece {
    /// The piece's implicit value: a distance, negative inside.
    value: f32,
    /// Its outward unit gradient, `None` where it has no direction (the apex).
    gradient: Option<Vec3>,
    /// Its largest curvature there: how fast the gradient turns per unit of distance, which
    /// bounds how far a point error turns the normal.
    curvature: f32,
}

/// A piece from value, gradient and curvature.
fn piece(value: f32, gradient: Option<Vec3>, curvature: f32) -> Piece {
    Piece {
        value,
        gradient,
        curvature,
    }
}

impl Kind {
    /// The pieces of the surface, evaluated at object-space `p`. The body is where every value
    /// is <= 0; its surface is where the largest is 0; near an edge several are close to 0.
    fn pieces(self, p: Vec3) -> Vec<Piece> {
        let r = (p.x * p.x + p.z * p.z).sqrt();
        let radial = (r > 0.0).then(|| Vec3::new(p.x / r, 0.0, p.z / r));
        match self {
            Kind::Sphere => vec![piece(p.length() - 1.0, Some(p.normalize()), 1.0)],
            Kind::Plane => vec![piece(p.y, Some(Vec3::Y), 0.0)],
            Kind::Cube => (0..3)
                .flat_map(|i| {
                    let mut e = Vec3::ZERO;
                    e[i] = 1.0;
                    [
                        piece(p[i] - 0.5, Some(e), 0.0),
                        piece(-p[i] - 0.5, Some(-e), 0.0),
                    ]
                })
                .collect(),
            Kind::Cylinder => vec![
                piece(r - 1.0, radial, 1.0),
                piece(-p.y, Some(-Vec3::Y), 0.0),
                piece(p.y - 1.0, Some(Vec3::Y), 0.0),
            ],
            Kind::Cone => vec![
                // Distance to the slanted side in the (r, y) half-plane; the side's normal
                // turns around the axis at the rate 1/r.
                piece(
                    (r + p.y - 1.0) * std::f32::consts::FRAC_1_SQRT_2,
                    radial.map(|n| (n + Vec3::Y).normalize()),
                    1.0 / r,
                ),
                piece(-p.y, Some(-Vec3::Y), 0.0),
            ],
            // Open surfaces: their one piece; the rim is checked by `within_rim`.
            Kind::Rectangle | Kind::Disk => vec![piece(p.z, Some(Vec3::Z), 0.0)],
            Kind::OpenCylinder => vec![piece(r - 1.0, radial, 1.0)],
            Kind::Polyhedron(poly) => poly
                .planes
                .iter()
                .map(|&(n, d)| piece(n.dot(p) - d, Some(n), 0.0))
                .collect(),
        }
    }

    /// Whether the surface is flat (a ray meets it at most once).
    fn is_flat(self) -> bool {
        matches!(self, Kind::Plane | Kind::Rectangle | Kind::Disk)
    }

    /// Whether the shape bounds a solid.
    fn is_solid(self) -> bool {
        !self.is_flat() && self != Kind::OpenCylinder
    }

    /// Whether rays can start inside it: solids and the tube.
    fn has_inside(self) -> bool {
        !self.is_flat()
    }

    /// Whether object-space `p`, on the surface's plane or quadric, lies within its rim (up to
    /// `tol`): the open shapes' extent, which their one piece does not describe.
    fn within_rim(self, p: Vec3, tol: f32) -> bool {
        match self {
            Kind::Rectangle => p.x.abs() <= 1.0 + tol && p.y.abs() <= 1.0 + tol,
            Kind::Disk => (p.x * p.x + p.y * p.y).sqrt() <= 1.0 + tol,
            Kind::OpenCylinder => (-tol..=1.0 + tol).contains(&p.y),
            _ => true,
        }
    }

    /// The implicit function of the body: 0 on the surface, negative inside.
    fn implicit(self, p: Vec3) -> f32 {
        self.pieces(p)
            .iter()
            .map(|piece| piece.value)
            .fold(f32::NEG_INFINITY, f32::max)
    }

    /// The support function `max over the body of n·q`: a unit `n` is a valid outward normal at
    /// a surface point `p` exactly when `support(n) == n·p` (the tangent plane supports the
    /// convex body), which holds on faces, edges and corners alike.
    fn support(self, n: Vec3) -> f32 {
        let n_xz = (n.x * n.x + n.z * n.z).sqrt();
        match self {
            Kind::Sphere => n.length(),
            // The half-space y <= 0 is only supported by +y.
            Kind::Plane => {
                if n_xz < 1e-6 && n.y > 0.0 {
                    0.0
                } else {
                    f32::INFINITY
                }
            }
            Kind::Cube => 0.5 * n.abs().element_sum(),
            // The tube's normals are those of the solid's side.
            Kind::Cylinder | Kind::OpenCylinder => n_xz + n.y.max(0.0),
            Kind::Cone => n_xz.max(n.y),
            // Only +z, as for the plane.
            Kind::Rectangle | Kind::Disk => {
                if n.x.hypot(n.y) < 1e-6 && n.z > 0.0 {
                    0.0
                } else {
                    f32::INFINITY
                }
            }
            Kind::Polyhedron(poly) => poly
                .vertices
                .iter()
                .map(|v| n.dot(*v))
                .fold(f32::NEG_INFINITY, f32::max),
        }
    }

    /// Object-space bounds of the body (for the plane: the square of it targets are drawn from).
    fn object_bounds(self) -> Aabb {
        let (min, max) = match self {
            Kind::Sphere => (Vec3::splat(-1.0), Vec3::splat(1.0)),
            Kind::Plane => (Vec3::new(-5.0, 0.0, -5.0), Vec3::new(5.0, 0.0, 5.0)),
            Kind::Cube => (Vec3::splat(-0.5), Vec3::splat(0.5)),
            Kind::Cylinder | Kind::Cone | Kind::OpenCylinder => {
                (Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 1.0, 1.0))
            }
            Kind::Rectangle | Kind::Disk => (Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0)),
            Kind::Polyhedron(poly) => {
                let b = poly.vertices.iter().fold(Aabb::EMPTY, |b, v| b.grow(*v));
                (b.min, b.max)
            }
        };
        Aabb { min, max }
    }

    /// A random object-space point inside the body (on the plane, for the plane), by a margin
    /// that survives the trip to world space and back: a point within rounding of the surface
    /// may land outside, and a ray from it rightly enter.
    fn random_inside(self, rng: &mut Rng) -> Vec3 {
        let b = self.object_bounds();
        loop {
            let p = b.min + (b.max - b.min) * random_vec(rng);
            let inside = match self {
                Kind::Plane => true,
                // On the flat shapes, away from the rim.
                Kind::Rectangle | Kind::Disk => self.within_rim(p, -1e-4),
                Kind::OpenCylinder => Kind::Cylinder.implicit(p) < -1e-4,
                _ => self.implicit(p) < -1e-4,
            };
            if inside {
                return p;
            }
        }
    }

    /// A random object-space point that a ray from outside aimed at it must reach or hit
    /// something before: inside a solid, on an open surface.
    fn random_target(self, rng: &mut Rng) -> Vec3 {
        match self {
            Kind::OpenCylinder => {
                let phi = std::f32::consts::TAU * rng.next_f32();
                Vec3::new(phi.cos(), 0.01 + 0.98 * rng.next_f32(), phi.sin())
            }
            _ => self.random_inside(rng),
        }
    }

    /// A random object-space point on an edge of the surface (where two pieces meet, or the
    /// apex), where hits are most fragile.
    fn random_edge_point(self, rng: &mut Rng) -> Vec3 {
        let (u, v) = (rng.next_f32(), rng.next_f32());
        let phi = std::f32::consts::TAU * u;
        let rim = Vec3::new(phi.cos(), 0.0, phi.sin());
        match self {
            Kind::Sphere | Kind::Plane => self.random_inside(rng),
            Kind::Cube => {
                // A random edge: one free coordinate, the other two at +-0.5.
                let axis = (v * 3.0) as usize % 3;
                let mut p = Vec3::new(
                    signed_half(rng.next_f32()),
                    signed_half(rng.next_f32()),
                    signed_half(rng.next_f32()),
                );
                p[axis] = u - 0.5;
                p
            }
            Kind::Cylinder | Kind::OpenCylinder => {
                rim + Vec3::new(0.0, if v < 0.5 { 0.0 } else { 1.0 }, 0.0)
            }
            Kind::Cone => {
                if v < 0.2 {
                    Vec3::Y
                } else {
                    rim
                }
            }
            Kind::Rectangle => {
                // A random side, then a random point along it.
                let s = 2.0 * rng.next_f32() - 1.0;
                let side = (v * 4.0) as usize % 4;
                let (x, y) = [(s, -1.0), (s, 1.0), (-1.0, s), (1.0, s)][side];
                Vec3::new(x, y, 0.0)
            }
            Kind::Disk => Vec3::new(rim.x, rim.z, 0.0),
            Kind::Polyhedron(poly) => {
                let (a, b) = poly.edges[(v * poly.edges.len() as f32) as usize % poly.edges.len()];
                // Vertices too, a tenth of the time.
                let s = if u < 0.1 { 0.0 } else { u };
                a + (b - a) * s
            }
        }
    }
}

/// `+0.5` or `-0.5`.
fn signed_half(u: f32) -> f32 {
    if u < 0.5 { -0.5 } else { 0.5 }
}

/// Uniform in `[0, 1)^3`.
fn random_vec(rng: &mut Rng) -> Vec3 {
    Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32())
}

/// A uniform random unit vector.
fn random_dir(rng: &mut Rng) -> Vec3 {
    uniform_sphere(rng.next_f32(), rng.next_f32())
}

/// A shape under test, with the independent description the checks use.
struct Case {
    shape: Shape,
    kind: Kind,
    world_from_object: Affine3A,
    object_from_world: Affine3A,
    /// The smallest scale factor of the map: a world-space error `w` is at most `w / min_scale`
    /// in object space.
    min_scale: f32,
}

impl Case {
    fn new(shape: Shape, kind: Kind, world_from_object: Affine3A, min_scale: f32) -> Self {
        Self {
            shape,
            kind,
            world_from_object,
            object_from_world: world_from_object.inverse(),
            min_scale,
        }
    }

    fn sphere(center: [f32; 3], radius: f32) -> Self {
        let m = Affine3A::from_scale_rotation_translation(
            glam::Vec3::splat(radius),
            Quat::IDENTITY,
            center.into(),
        );
        Self::new(
            Shape::Sphere(Sphere::new(center.into(), radius)),
            Kind::Sphere,
            m,
            radius,
        )
    }

    fn plane(point: [f32; 3], normal: [f32; 3]) -> Self {
        let n = glam::Vec3::from(normal).normalize();
        let m = Affine3A::from_rotation_translation(
            Quat::from_rotation_arc(glam::Vec3::Y, n),
            point.into(),
        );
        Self::new(
            Shape::Plane(Plane::new(point.into(), normal.into())),
            Kind::Plane,
            m,
            1.0,
        )
    }

    /// A canonical shape placed by scale, rotation (degrees) and translation.
    fn placed(kind: Kind, scale: [f32; 3], rotate: [f32; 3], translate: [f32; 3]) -> Self {
        let t = Transform::from_srt(scale.into(), rotate.into(), translate.into()).unwrap();
        let shape = match kind {
            Kind::Cube => Shape::Cuboid(Cuboid::new(t)),
            Kind::Cylinder => Shape::Cylinder(Cylinder::new(t)),
            Kind::Cone => Shape::Cone(Cone::new(t)),
            Kind::Rectangle => Shape::Rectangle(Rectangle::new(t)),
            Kind::Disk => Shape::Disk(Disk::new(t)),
            Kind::OpenCylinder => Shape::Cylinder(Cylinder::open(t)),
            Kind::Sphere | Kind::Plane | Kind::Polyhedron(_) => {
                unreachable!("sphere, plane and meshes are not placed")
            }
        };
        let min_scale = Vec3::from(scale).abs().min_element();
        Self::new(shape, kind, t.matrix(), min_scale)
    }

    fn cuboid(scale: [f32; 3], rotate: [f32; 3], translate: [f32; 3]) -> Self {
        Self::placed(Kind::Cube, scale, rotate, translate)
    }

    fn cylinder(scale: [f32; 3], rotate: [f32; 3], translate: [f32; 3]) -> Self {
        Self::placed(Kind::Cylinder, scale, rotate, translate)
    }

    fn cone(scale: [f32; 3], rotate: [f32; 3], translate: [f32; 3]) -> Self {
        Self::placed(Kind::Cone, scale, rotate, translate)
    }

    fn rectangle(scale: [f32; 3], rotate: [f32; 3], translate: [f32; 3]) -> Self {
        Self::placed(Kind::Rectangle, scale, rotate, translate)
    }

    fn disk(scale: [f32; 3], rotate: [f32; 3], translate: [f32; 3]) -> Self {
        Self::placed(Kind::Disk, scale, rotate, translate)
    }

    fn open_cylinder(scale: [f32; 3], rotate: [f32; 3], translate: [f32; 3]) -> Self {
        Self::placed(Kind::OpenCylinder, scale, rotate, translate)
    }

    /// The unit cube as a 12-triangle mesh, checked against the canonical cube.
    fn mesh_cube(scale: [f32; 3], rotate: [f32; 3], translate: [f32; 3]) -> Self {
        let t = Transform::from_srt(scale.into(), rotate.into(), translate.into()).unwrap();
        let min_scale = Vec3::from(scale).abs().min_element();
        Self::new(
            Shape::Mesh(fixtures::cube(&t)),
            Kind::Cube,
            t.matrix(),
            min_scale,
        )
    }

    /// A tessellated unit sphere (an icosphere of `level`), with the sphere's normals as
    /// vertex normals if `smooth`, checked against its own polyhedron.
    fn icosphere(
        level: u32,
        smooth: bool,
        scale: [f32; 3],
        rotate: [f32; 3],
        translate: [f32; 3],
    ) -> Self {
        let t = Transform::from_srt(scale.into(), rotate.into(), translate.into()).unwrap();
        let (positions, faces) = fixtures::icosphere(level);
        let poly = Polyhedron::of(&positions, &faces);
        let normals = smooth.then(|| positions.clone());
        let mesh = Mesh::new(positions, normals, faces, &t).unwrap();
        let min_scale = Vec3::from(scale).abs().min_element();
        Self::new(
            Shape::Mesh(mesh),
            Kind::Polyhedron(poly),
            t.matrix(),
            min_scale,
        )
    }

    fn to_object(&self, p: Vec3) -> Vec3 {
        self.object_from_world.transform_point3a(p)
    }

    fn to_world(&self, p: Vec3) -> Vec3 {
        self.world_from_object.transform_point3a(p)
    }

    /// World normal to object space: normals carry by the inverse transpose, so they come back
    /// by the transpose of the linear part.
    fn normal_to_object(&self, n: Vec3) -> Vec3 {
        (self.world_from_object.matrix3.transpose() * n).normalize()
    }

    /// Object normal to world space, by the inverse transpose.
    fn normal_to_world(&self, n: Vec3) -> Vec3 {
        (self.object_from_world.matrix3.transpose() * n).normalize()
    }

    /// Object-space tolerance for checks at world point `p`: f32 world coordinates carry an
    /// error of some ulps of their magnitude, which grows by `1 / min_scale` in object space.
    fn tolerance(&self, p: Vec3) -> f32 {
        1e-5 * (p.abs().max_element() / self.min_scale).max(1.0)
    }

    /// Centre and radius of a world-space sphere around the shape (around the target square
    /// for the plane).
    fn bounding_sphere(&self) -> (Vec3, f32) {
        let b = self.kind.object_bounds();
        let corners: Vec<Vec3> = (0..8)
            .map(|i| {
                self.to_world(Vec3::new(
                    if i & 1 == 0 { b.min.x } else { b.max.x },
                    if i & 2 == 0 { b.min.y } else { b.max.y },
                    if i & 4 == 0 { b.min.z } else { b.max.z },
                ))
            })
            .collect();
        let center = corners.iter().copied().sum::<Vec3>() / 8.0;
        let radius = corners
            .iter()
            .map(|c| c.distance(center))
            .fold(0.0, f32::max);
        (center, radius)
    }

    /// The spawn offset [`Ray::spawn`] applies at `p`.
    fn spawn_offset(p: Vec3) -> f32 {
        SPAWN_EPSILON * p.abs().max_element().max(1.0)
    }

    fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        self.shape.intersect(ray, t_max)
    }
}

/// A ray from outside, with the point it was aimed at and whether it must hit.
struct Aimed {
    ray: Ray,
    target: Vec3,
    must_hit: bool,
}

/// [`RAYS`] rays from random points outside the shape, aimed at random points: odd ones at a
/// point inside the body (a convex body is then certainly hit), even ones at a point of its
/// bounds, so that grazing rays and misses occur too. For the plane the origins lie on both
/// sides and every ray is aimed at a point of the plane.
fn outside_rays(case: &Case, seed: u64) -> Vec<Aimed> {
    let (center, radius) = case.bounding_sphere();
    (0..RAYS)
        .map(|i| {
            let mut rng = Rng::for_item(seed, 1, i);
            if case.kind == Kind::Plane {
                let b = case.kind.object_bounds();
                let mut o = b.min + (b.max - b.min) * random_vec(&mut rng);
                let height = 0.01 + 5.0 * rng.next_f32();
                o.y = if i % 2 == 0 { height } else { -height };
                let target = case.to_world(case.kind.random_inside(&mut rng));
                let origin = case.to_world(o);
                return Aimed {
                    ray: Ray::new(origin, (target - origin).normalize()),
                    target,
                    must_hit: true,
                };
            }
            let origin = center + random_dir(&mut rng) * (radius * (1.5 + 3.0 * rng.next_f32()));
            let must_hit = i % 2 == 1;
            let target = if must_hit {
                case.kind.random_target(&mut rng)
            } else {
                let b = case.kind.object_bounds();
                b.min + (b.max - b.min) * random_vec(&mut rng)
            };
            let target_obj = target;
            let target = case.to_world(target);
            let ray = Ray::new(origin, (target - origin).normalize());
            // A ray touching the tube's wall at its target may rightly round to a miss.
            let must_hit = must_hit
                && (case.kind != Kind::OpenCylinder || {
                    let g = case.kind.pieces(target_obj)[0].gradient.unwrap_or(Vec3::Y);
                    ray.dir.dot(case.normal_to_world(g)).abs() > 1e-2
                });
            Aimed {
                ray,
                target,
                must_hit,
            }
        })
        .collect()
}

/// [`RAYS`] rays from random points inside a closed body, in random directions.
fn inside_rays(case: &Case, seed: u64) -> Vec<Ray> {
    (0..RAYS)
        .map(|i| {
            let mut rng = Rng::for_item(seed, 2, i);
            let origin = case.to_world(case.kind.random_inside(&mut rng));
            Ray::new(origin, random_dir(&mut rng))
        })
        .collect()
}

/// Asserts everything a hit of `ray` with limit `t_max` must satisfy: finite fields,
/// `0 < t < t_max`, the point on the ray and on the surface, a unit outward normal.
fn check_hit(case: &Case, ray: &Ray, hit: &Hit, t_max: f32, what: &str) {
    let ctx = || format!("{what}: {ray:?} -> {hit:?}");
    assert!(
        hit.t.is_finite() && hit.point.is_finite() && hit.normal.is_finite(),
        "non-finite hit, {}",
        ctx()
    );
    assert!(
        hit.t > 0.0 && hit.t < t_max,
        "t out of (0, t_max), {}",
        ctx()
    );
    let on_ray = ray.at(hit.t).distance(hit.point);
    assert!(
        on_ray <= 1e-5 * (1.0 + ray.origin.abs().max_element() + hit.t),
        "point {on_ray} off the ray, {}",
        ctx()
    );
    assert!(
        (hit.normal.length() - 1.0).abs() < 1e-5,
        "normal not unit, {}",
        ctx()
    );

    assert!(
        (hit.shading_normal.length() - 1.0).abs() < 1e-5
            && hit.shading_normal.dot(hit.normal) >= 0.0,
        "shading normal not unit or on the other side, {}",
        ctx()
    );
    if !matches!(case.shape, Shape::Mesh(_)) {
        assert_eq!(hit.shading_normal, hit.normal, "analytic shapes shade flat");
    }

    let p = case.to_object(hit.point);
    let tol = case.tolerance(hit.point);
    let off = case.kind.implicit(p);
    assert!(
        off.abs() <= tol,
        "point off the surface by {off} (object space, tolerance {tol}), {}",
        ctx()
    );
    assert!(
        case.kind.within_rim(p, tol),
        "point {p} beyond the rim, {}",
        ctx()
    );
    let n = case.normal_to_object(hit.normal);
    let gap = case.kind.support(n) - n.dot(p);
    assert!(
        gap <= 4.0 * tol,
        "normal {n} does not support the body at {p} (gap {gap}), {}",
        ctx()
    );
    // Away from edges the normal is the gradient of the one active piece, up to how far the
    // point's error turns it.
    let active: Vec<Piece> = case
        .kind
        .pieces(p)
        .into_iter()
        .filter(|piece| piece.value > -100.0 * tol)
        .collect();
    if let [
        Piece {
            gradient: Some(g),
            curvature,
            ..
        },
    ] = active[..]
    {
        let allowed = 1e-4 + 10.0 * tol * curvature;
        assert!(
            n.distance(g) <= allowed,
            "normal {n} is not the gradient {g} (allowed {allowed}), {}",
            ctx()
        );
    }
}

/// Rays from outside hit the surface with outward normals facing them, never past the point
/// they were aimed at inside the body; most of them hit.
fn random_rays_hit_the_surface(case: &Case) {
    let mut hits = 0;
    for (i, a) in outside_rays(case, 11).iter().enumerate() {
        let hit = case.intersect(&a.ray, f32::INFINITY);
        if a.must_hit {
            assert!(hit.is_some(), "ray {i} aimed inside missed: {:?}", a.ray);
        }
        let Some(hit) = hit else { continue };
        hits += 1;
        check_hit(case, &a.ray, &hit, f32::INFINITY, "outside ray");
        if case.kind.is_solid() {
            assert!(
                a.ray.dir.dot(hit.normal) <= 1e-4,
                "entering hit with a normal along the ray: {hit:?}"
            );
        }
        let reach = a.target.distance(a.ray.origin);
        if case.kind.is_flat() {
            // The target is on the plane: the hit is there, up to rounding over the cosine.
            let cos = a.ray.dir.dot(hit.normal).abs();
            let slack = 1e-5 * (1.0 + a.ray.origin.abs().max_element() + reach) / cos;
            assert!(
                (hit.t - reach).abs() <= slack,
                "hit {hit:?} not at its target"
            );
        } else if a.must_hit && !case.kind.is_solid() {
            // The target is on the tube's wall: the hit is there or before, up to rounding
            // over the cosine (a ray running along the wall meets it ill-conditioned).
            let cos = a.ray.dir.dot(hit.normal).abs();
            let slack = 1e-5 * (1.0 + a.ray.origin.abs().max_element() + reach) / cos;
            assert!(
                hit.t <= reach + slack,
                "hit {hit:?} past its target {} of {:?}",
                a.target,
                a.ray
            );
        } else if a.must_hit {
            assert!(
                hit.t <= reach * (1.0 + 1e-5),
                "hit {hit:?} past its target {} of {:?}",
                a.target,
                a.ray
            );
        }
    }
    assert!(hits as u64 >= RAYS / 2, "only {hits} of {RAYS} hit");
}

/// Rays from outside pointing away from the shape never hit it: no hits behind the origin.
fn rays_pointing_away_miss(case: &Case) {
    for a in outside_rays(case, 12) {
        let away = Ray::new(a.ray.origin, -a.ray.dir);
        let hit = case.intersect(&away, f32::INFINITY);
        assert!(hit.is_none(), "{away:?} hit behind its origin: {hit:?}");
    }
}

/// A hit at `t` is reported for any `t_max > t` and for none `<= t`.
fn t_max_is_respected(case: &Case) {
    let mut rays: Vec<Ray> = outside_rays(case, 13).into_iter().map(|a| a.ray).collect();
    if case.kind.has_inside() {
        rays.extend(inside_rays(case, 13));
    }
    for ray in rays {
        let Some(hit) = case.intersect(&ray, f32::INFINITY) else {
            continue;
        };
        assert!(case.intersect(&ray, hit.t).is_none(), "t_max = t hit");
        assert!(case.intersect(&ray, 0.5 * hit.t).is_none());
        let again = case.intersect(&ray, hit.t * 1.001 + 1e-6);
        assert_eq!(
            again.map(|h| h.t),
            Some(hit.t),
            "t_max above t lost {ray:?}"
        );
    }
}

/// Every hit point of the outside and inside rays.
fn surface_hits(case: &Case, seed: u64) -> Vec<Hit> {
    let mut hits: Vec<Hit> = outside_rays(case, seed)
        .iter()
        .filter_map(|a| case.intersect(&a.ray, f32::INFINITY))
        .collect();
    if case.kind.has_inside() {
        hits.extend(
            inside_rays(case, seed)
                .iter()
                .filter_map(|r| case.intersect(r, f32::INFINITY)),
        );
    }
    hits
}

/// pbrt-v4's "reintersect": a ray spawned from a hit point into the outward hemisphere never
/// hits the (convex) shape again. For flat shapes, both hemispheres.
fn spawned_rays_do_not_reintersect(case: &Case) {
    for (i, hit) in surface_hits(case, 14).iter().enumerate() {
        for j in 0..DIRS_PER_HIT {
            let mut rng = Rng::for_item(14, 3, i as u64 * DIRS_PER_HIT + j);
            let mut dir = random_dir(&mut rng);
            if !case.kind.is_flat() && dir.dot(hit.normal) < 0.0 {
                dir = -dir;
            }
            let ray = Ray::spawn(hit.point, hit.normal, dir);
            let again = case.intersect(&ray, f32::INFINITY);
            assert!(
                again.is_none(),
                "from {hit:?}, {ray:?} hit again: {again:?}"
            );
        }
    }
}

/// The other half of the reintersection test: a ray spawned into the inward hemisphere of a
/// closed shape leaves through its far side, not where it started.
///
/// Next to an edge whose faces meet at less than a right angle (the cone's rim) the spawn
/// offset along one face's normal can carry the origin out through the other face; what a ray
/// from there meets is a matter for [`Ray::spawn`], not for the shape, so such starts (a
/// small fraction, bounded here) are counted and skipped.
fn inward_spawned_rays_hit_the_far_side(case: &Case) {
    let (mut rays, mut spawned_outside) = (0, 0);
    for (i, hit) in surface_hits(case, 15).iter().enumerate() {
        for j in 0..DIRS_PER_HIT {
            let mut rng = Rng::for_item(15, 3, i as u64 * DIRS_PER_HIT + j);
            let mut dir = random_dir(&mut rng);
            if dir.dot(hit.normal) > 0.0 {
                dir = -dir;
            }
            let ray = Ray::spawn(hit.point, hit.normal, dir);
            rays += 1;
            // Outside, or too close to the surface to tell (a tenth of the tolerance is still
            // well above the rounding of the origin, and well below the offset).
            let depth = -case.kind.implicit(case.to_object(ray.origin));
            if depth < 0.1 * case.tolerance(ray.origin) {
                spawned_outside += 1;
                continue;
            }
            let far = case.intersect(&ray, f32::INFINITY);
            let Some(far) = far else {
                panic!("from {hit:?}, inward {ray:?} missed");
            };
            check_hit(case, &ray, &far, f32::INFINITY, "inward spawned ray");
            assert!(
                dir.dot(far.normal) >= -1e-4,
                "inward ray from {hit:?} entered again at {far:?}"
            );
            let offset = Case::spawn_offset(hit.point);
            assert!(
                far.point.distance(hit.point) > 0.1 * offset,
                "inward ray from {hit:?} came back to its start: {far:?}"
            );
        }
    }
    assert!(
        spawned_outside * 1000 <= rays,
        "{spawned_outside} of {rays} inward spawns started outside"
    );
}

/// A ray spawned through a flat shape does not hit it again.
fn spawned_rays_through_the_plane_do_not_hit_it(case: &Case) {
    for (i, a) in outside_rays(case, 16).iter().enumerate() {
        let Some(hit) = case.intersect(&a.ray, f32::INFINITY) else {
            assert!(!a.must_hit, "{:?} missed", a.ray);
            continue;
        };
        let mut rng = Rng::for_item(16, 3, i as u64);
        let mut dir = random_dir(&mut rng);
        if dir.dot(a.ray.dir) < 0.0 {
            dir = -dir;
        }
        let through = Ray::spawn(hit.point, hit.normal, dir);
        assert!(case.intersect(&through, f32::INFINITY).is_none());
    }
}

/// A shadow ray from another surface to a point of a flat shape (an area light seen from a
/// floor) stops before the shape: [`Ray::spawn_to`] aims from its pushed-off origin, so the
/// offset does not bring the shape closer than the distance the ray stops at, however
/// grazing the ray leaves its own surface. (Aimed from the surface point instead, a ray
/// leaving at a cosine of 0.4, 3 units from a light, hit the light 4·10⁻⁵ before its end.)
fn shadow_rays_to_it_stop_before_it(case: &Case) {
    let mut checked = 0;
    for (i, a) in outside_rays(case, 17).iter().enumerate() {
        let Some(target) = case.intersect(&a.ray, f32::INFINITY) else {
            continue;
        };
        let mut rng = Rng::for_item(17, 3, i as u64);
        let dir = random_dir(&mut rng);
        let origin = target.point + dir * (0.5 + 10.0 * rng.next_f32());
        // The origin's surface: its normal at a cosine of 0.01 to 1 with the ray toward the
        // target, grazing as often as not.
        let toward = (target.point - origin).normalize();
        let side = random_dir(&mut rng).cross(toward).normalize();
        let cos = if i % 2 == 0 {
            0.01 + 0.1 * rng.next_f32()
        } else {
            rng.next_f32().max(0.01)
        };
        let normal = toward * cos + side * (1.0 - cos * cos).sqrt();
        let (shadow, distance) = Ray::spawn_to(origin, normal, target.point);
        let blocking = case.shape.intersect(&shadow, distance);
        assert!(
            blocking.is_none(),
            "from {origin:?} (normal {normal:?}) to {:?}: {shadow:?} stops at {distance} but \
             meets the shape at {:?}",
            target.point,
            blocking.map(|h| h.t)
        );
        assert!(!case.shape.occluded(&shadow, distance));
        checked += 1;
    }
    assert!(checked > RAYS / 4, "only {checked} targets on the shape");
}

/// A ray spawned from the open cylinder into the tube meets, if anything, the far side of the
/// wall from inside (its outward normal along the ray), never the spot it left.
fn inward_spawned_rays_leave_their_start(case: &Case) {
    let mut hits = 0;
    for (i, hit) in surface_hits(case, 15).iter().enumerate() {
        for j in 0..DIRS_PER_HIT {
            let mut rng = Rng::for_item(15, 3, i as u64 * DIRS_PER_HIT + j);
            let mut dir = random_dir(&mut rng);
            if dir.dot(hit.normal) > 0.0 {
                dir = -dir;
            }
            let ray = Ray::spawn(hit.point, hit.normal, dir);
            let Some(far) = case.intersect(&ray, f32::INFINITY) else {
                continue;
            };
            hits += 1;
            check_hit(case, &ray, &far, f32::INFINITY, "inward spawned ray");
            assert!(
                dir.dot(far.normal) >= -1e-4,
                "from {hit:?}, {ray:?} -> {far:?}"
            );
            let offset = Case::spawn_offset(hit.point);
            assert!(
                far.point.distance(hit.point) > 0.1 * offset,
                "inward ray from {hit:?} came back to its start: {far:?}"
            );
        }
    }
    assert!(hits > 0);
}

/// The rim of an open shape holds: rays aimed at points just inside it hit (at the point, for
/// flat shapes), and for flat shapes rays aimed just outside it miss.
fn rims_hold(case: &Case) {
    let (center, radius) = case.bounding_sphere();
    for i in 0..RAYS {
        let mut rng = Rng::for_item(19, 4, i);
        let edge = case.kind.random_edge_point(&mut rng);
        let nudge = 10f32.powf(-1.0 - 6.0 * rng.next_f32());
        // Along the surface: towards (or, for `sign` -1, away from) another surface point for
        // the flat shapes, along the axis for the tube.
        let step = |sign: f32, rng: &mut Rng| {
            if case.kind == Kind::OpenCylinder {
                let towards_middle = if edge.y < 0.5 { Vec3::Y } else { -Vec3::Y };
                towards_middle * (0.5 * nudge * sign)
            } else {
                (case.kind.random_inside(rng) - edge) * (nudge * sign)
            }
        };
        let origin = center + random_dir(&mut rng) * (2.0 * radius);
        for sign in [1.0, -1.0] {
            if sign < 0.0 && !case.kind.is_flat() {
                continue;
            }
            let step = step(sign, &mut rng);
            let target_obj = edge + step;
            let target = case.to_world(target_obj);
            let ray = Ray::new(origin, (target - origin).normalize());
            // A point error across the surface moves a crossing along it by the error over the
            // cosine.
            let gradient = case.kind.pieces(target_obj)[0].gradient.unwrap_or(Vec3::Y);
            let normal = case.normal_to_world(gradient);
            let cos = ray.dir.dot(normal).abs().max(1e-6);
            let clear = step.length() > 10.0 * case.tolerance(target) / cos;
            let hit = case.intersect(&ray, f32::INFINITY);
            if let Some(hit) = hit {
                check_hit(case, &ray, &hit, f32::INFINITY, "ray aimed at a rim");
                assert!(
                    sign > 0.0 || !clear,
                    "{ray:?} aimed outside the rim at {target_obj} hit {hit:?}"
                );
                if case.kind.is_flat() {
                    let reach = target.distance(origin);
                    let cos = ray.dir.dot(hit.normal).abs();
                    let slack = 1e-5 * (1.0 + origin.abs().max_element() + reach) / cos;
                    assert!((hit.t - reach).abs() <= slack, "{hit:?} not at its target");
                }
            } else {
                assert!(
                    sign < 0.0 || !clear,
                    "{ray:?} aimed just inside the rim at {target_obj} missed"
                );
            }
        }
    }
}

/// Rays starting inside a closed shape hit its inside, with the outward normal along the ray.
fn rays_from_inside_hit_the_inside(case: &Case) {
    let (_, radius) = case.bounding_sphere();
    for ray in inside_rays(case, 17) {
        let Some(hit) = case.intersect(&ray, f32::INFINITY) else {
            panic!("{ray:?} from inside missed");
        };
        check_hit(case, &ray, &hit, f32::INFINITY, "inside ray");
        assert!(
            ray.dir.dot(hit.normal) >= -1e-4,
            "exiting hit with an inward normal: {ray:?} -> {hit:?}"
        );
        assert!(hit.t <= 2.0 * radius * (1.0 + 1e-5));
    }
}

/// The bounds hold every hit point.
fn bounds_contain_every_hit(case: &Case) {
    let b = case.shape.bounds().expect("closed shapes are bounded");
    for hit in surface_hits(case, 18) {
        let slack = 1e-5 * hit.point.abs().max_element().max(1.0);
        assert!(
            hit.point.cmpge(b.min - slack).all() && hit.point.cmple(b.max + slack).all(),
            "{hit:?} outside {b:?}"
        );
    }
}

/// Rays aimed at points just inside an edge (or the apex) from outside must hit, and rays
/// from inside aimed at edges must leave: edges must not leak.
fn edges_do_not_leak(case: &Case) {
    for i in 0..RAYS {
        let mut rng = Rng::for_item(19, 4, i);
        let edge = case.kind.random_edge_point(&mut rng);
        // Nudge the target into the body by a fraction of its size, down to rounding: a
        // target nudged by less than the tolerance may round outside, so the ray may miss,
        // but any hit must still be a proper one, facing the ray.
        let nudge = 10f32.powf(-1.0 - 6.0 * rng.next_f32());
        let toward = case.kind.random_inside(&mut rng);
        let target_obj = edge + (toward - edge) * nudge;
        let target = case.to_world(target_obj);
        let (center, radius) = case.bounding_sphere();
        let origin = center + random_dir(&mut rng) * (2.0 * radius);
        let ray = Ray::new(origin, (target - origin).normalize());
        let hit = case.intersect(&ray, f32::INFINITY);
        let must_hit = nudge * toward.distance(edge) > 10.0 * case.tolerance(target);
        if let Some(hit) = hit {
            check_hit(case, &ray, &hit, f32::INFINITY, "ray aimed at an edge");
            assert!(
                ray.dir.dot(hit.normal) <= 1e-4,
                "entering hit at an edge with a normal along the ray: {ray:?} -> {hit:?}"
            );
        } else {
            assert!(
                !must_hit,
                "{ray:?} aimed just inside the edge point {edge} (by {nudge}) missed"
            );
        }
        let inner = case.to_world(case.kind.random_inside(&mut rng));
        let ray = Ray::new(inner, (case.to_world(edge) - inner).normalize());
        let Some(hit) = case.intersect(&ray, f32::INFINITY) else {
            panic!("{ray:?} from inside towards the edge point {edge} missed");
        };
        check_hit(case, &ray, &hit, f32::INFINITY, "inside ray at an edge");
        assert!(ray.dir.dot(hit.normal) >= -1e-4);
    }
}

/// Rays from outside and from inside aimed within `1e-2` to `1e-8` of a cone's apex: every
/// one from inside leaves, every hit is a proper one, and its normal faces an entering ray and
/// follows a leaving one, although the side's normal is rounding noise that close to the apex.
fn rays_by_the_apex_face_the_right_way(case: &Case) {
    let (center, radius) = case.bounding_sphere();
    for i in 0..20 * RAYS {
        let mut rng = Rng::for_item(20, 6, i);
        let nudge = 10f32.powf(-2.0 - 6.0 * rng.next_f32());
        let toward = case.kind.random_inside(&mut rng);
        let target = case.to_world(Vec3::Y + (toward - Vec3::Y) * nudge);
        let origin = center + random_dir(&mut rng) * (2.0 * radius);
        let ray = Ray::new(origin, (target - origin).normalize());
        if let Some(hit) = case.intersect(&ray, f32::INFINITY) {
            check_hit(case, &ray, &hit, f32::INFINITY, "ray by the apex");
            assert!(ray.dir.dot(hit.normal) <= 0.0, "{ray:?} -> {hit:?}");
        }
        let inner = case.to_world(case.kind.random_inside(&mut rng));
        let ray = Ray::new(inner, (target - inner).normalize());
        let Some(hit) = case.intersect(&ray, f32::INFINITY) else {
            panic!("{ray:?} from inside past the apex missed");
        };
        check_hit(case, &ray, &hit, f32::INFINITY, "inside ray by the apex");
        assert!(ray.dir.dot(hit.normal) >= 0.0, "{ray:?} -> {hit:?}");
    }
}

/// Instantiates the suite for one shape: `closed` shapes get every check, `open` ones (the
/// plane) those that apply to a surface without an inside.
macro_rules! shape_suite {
    (closed $name:ident: $case:expr) => {
        mod $name {
            use super::*;
            fn case() -> Case {
                $case
            }
            shape_suite!(@common);
            shape_suite!(@closed);
        }
    };
    (cone $name:ident: $case:expr) => {
        mod $name {
            use super::*;
            fn case() -> Case {
                $case
            }
            shape_suite!(@common);
            shape_suite!(@closed);
            #[test]
            fn rays_by_the_apex_face_the_right_way() {
                super::rays_by_the_apex_face_the_right_way(&case());
            }
        }
    };
    (open $name:ident: $case:expr) => {
        mod $name {
            use super::*;
            fn case() -> Case {
                $case
            }
            shape_suite!(@common);
            #[test]
            fn spawned_rays_through_the_plane_do_not_hit_it() {
                super::spawned_rays_through_the_plane_do_not_hit_it(&case());
            }
            #[test]
            fn is_unbounded() {
                assert!(case().shape.bounds().is_none());
            }
        }
    };
    (flat $name:ident: $case:expr) => {
        mod $name {
            use super::*;
            fn case() -> Case {
                $case
            }
            shape_suite!(@common);
            shape_suite!(@bounded_open);
            #[test]
            fn spawned_rays_through_it_do_not_hit_it() {
                super::spawned_rays_through_the_plane_do_not_hit_it(&case());
            }
            #[test]
            fn shadow_rays_to_it_stop_before_it() {
                super::shadow_rays_to_it_stop_before_it(&case());
            }
        }
    };
    (tube $name:ident: $case:expr) => {
        mod $name {
            use super::*;
            fn case() -> Case {
                $case
            }
            shape_suite!(@common);
            shape_suite!(@bounded_open);
            #[test]
            fn inward_spawned_rays_leave_their_start() {
                super::inward_spawned_rays_leave_their_start(&case());
            }
        }
    };
    (@bounded_open) => {
        #[test]
        fn bounds_contain_every_hit() {
            super::bounds_contain_every_hit(&case());
        }
        #[test]
        fn rims_hold() {
            super::rims_hold(&case());
        }
        #[test]
        fn is_open() {
            assert!(!case().shape.is_closed());
        }
    };
    (@common) => {
        #[test]
        fn random_rays_hit_the_surface() {
            super::random_rays_hit_the_surface(&case());
        }
        #[test]
        fn rays_pointing_away_miss() {
            super::rays_pointing_away_miss(&case());
        }
        #[test]
        fn t_max_is_respected() {
            super::t_max_is_respected(&case());
        }
        #[test]
        fn spawned_rays_do_not_reintersect() {
            super::spawned_rays_do_not_reintersect(&case());
        }
    };
    (@closed) => {
        #[test]
        fn inward_spawned_rays_hit_the_far_side() {
            super::inward_spawned_rays_hit_the_far_side(&case());
        }
        #[test]
        fn rays_from_inside_hit_the_inside() {
            super::rays_from_inside_hit_the_inside(&case());
        }
        #[test]
        fn bounds_contain_every_hit() {
            super::bounds_contain_every_hit(&case());
        }
        #[test]
        fn edges_do_not_leak() {
            super::edges_do_not_leak(&case());
        }
        #[test]
        fn is_closed() {
            assert!(case().shape.is_closed());
        }
    };
}

shape_suite!(closed sphere_unit: Case::sphere([0.0, 0.0, 0.0], 1.0));
shape_suite!(closed sphere_moved: Case::sphere([3.0, -2.0, 5.0], 2.5));
shape_suite!(closed sphere_far: Case::sphere([20.0, -10.0, 30.0], 3.0));
shape_suite!(closed sphere_small: Case::sphere([0.5, 0.2, -0.3], 0.05));
shape_suite!(open plane_ground: Case::plane([0.0, 0.0, 0.0], [0.0, 1.0, 0.0]));
shape_suite!(open plane_tilted: Case::plane([1.0, -2.0, 3.0], [1.0, 2.0, -0.5]));
shape_suite!(closed cuboid_unit: Case::cuboid([1.0; 3], [0.0; 3], [0.0; 3]));
shape_suite!(closed cuboid_placed: Case::cuboid([2.0, 0.5, 3.0], [30.0, 45.0, 60.0], [1.0, 2.0, -3.0]));
shape_suite!(closed cuboid_thin_far: Case::cuboid([10.0, 0.2, 4.0], [0.0, 0.0, 15.0], [20.0, -5.0, 40.0]));
shape_suite!(closed cylinder_unit: Case::cylinder([1.0; 3], [0.0; 3], [0.0; 3]));
shape_suite!(closed cylinder_placed: Case::cylinder([0.5, 2.0, 0.5], [90.0, 0.0, 30.0], [-1.0, 0.5, 2.0]));
shape_suite!(closed cylinder_disc: Case::cylinder([3.0, 0.1, 2.0], [10.0, 20.0, 30.0], [5.0, -5.0, 5.0]));
shape_suite!(cone cone_unit: Case::cone([1.0; 3], [0.0; 3], [0.0; 3]));
shape_suite!(cone cone_placed: Case::cone([1.5, 0.5, 0.7], [-20.0, 70.0, 10.0], [0.0, -3.0, 1.0]));
shape_suite!(cone cone_needle: Case::cone([0.2, 3.0, 0.2], [45.0, 0.0, 0.0], [2.0, 1.0, -1.0]));
shape_suite!(flat rectangle_unit: Case::rectangle([1.0; 3], [0.0; 3], [0.0; 3]));
shape_suite!(flat rectangle_placed: Case::rectangle([2.0, 0.5, 3.0], [30.0, 45.0, 60.0], [1.0, 2.0, -3.0]));
shape_suite!(flat rectangle_far: Case::rectangle([10.0, 4.0, 1.0], [-90.0, 0.0, 15.0], [20.0, -5.0, 40.0]));
shape_suite!(flat disk_unit: Case::disk([1.0; 3], [0.0; 3], [0.0; 3]));
shape_suite!(flat disk_placed: Case::disk([0.5, 2.0, 1.0], [10.0, 20.0, 30.0], [-1.0, 0.5, 2.0]));
shape_suite!(tube open_cylinder_unit: Case::open_cylinder([1.0; 3], [0.0; 3], [0.0; 3]));
shape_suite!(tube open_cylinder_placed: Case::open_cylinder([0.5, 2.0, 0.5], [90.0, 0.0, 30.0], [-1.0, 0.5, 2.0]));
shape_suite!(tube open_cylinder_ring: Case::open_cylinder([3.0, 0.1, 2.0], [10.0, 20.0, 30.0], [5.0, -5.0, 5.0]));
shape_suite!(closed mesh_cube_unit: Case::mesh_cube([1.0; 3], [0.0; 3], [0.0; 3]));
shape_suite!(closed mesh_cube_placed: Case::mesh_cube([2.0, 0.5, 3.0], [30.0, 45.0, 60.0], [1.0, 2.0, -3.0]));
shape_suite!(closed mesh_cube_thin_far: Case::mesh_cube([10.0, 0.2, 4.0], [0.0, 0.0, 15.0], [20.0, -5.0, 40.0]));
shape_suite!(closed icosphere_flat: Case::icosphere(2, false, [1.0; 3], [0.0; 3], [0.0; 3]));
shape_suite!(closed icosphere_smooth: Case::icosphere(3, true, [2.0, 1.0, 0.5], [10.0, 70.0, -30.0], [3.0, -2.0, 5.0]));

/// Closed-form cases: distances and normals worked out by hand.
mod analytic {
    use super::*;
    use std::f32::consts::SQRT_2;

    fn v(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z)
    }

    /// Asserts that `ray` (direction normalised here) first hits `shape` at `t` with `normal`.
    #[track_caller]
    fn expect_hit(shape: &Shape, origin: Vec3, dir: Vec3, t: f32, normal: Vec3) {
        let ray = Ray::new(origin, dir.normalize());
        let hit = shape
            .intersect(&ray, f32::INFINITY)
            .unwrap_or_else(|| panic!("{ray:?} missed, expected t = {t}"));
        let tol = 1e-5 * (1.0 + origin.abs().max_element() + t);
        assert!((hit.t - t).abs() <= tol, "t = {}, expected {t}", hit.t);
        assert!(
            hit.point.distance(ray.at(t)) <= tol,
            "point {}, expected {}",
            hit.point,
            ray.at(t)
        );
        assert!(
            hit.normal.distance(normal.normalize()) <= 1e-5,
            "normal {}, expected {}",
            hit.normal,
            normal.normalize()
        );
    }

    #[track_caller]
    fn expect_miss(shape: &Shape, origin: Vec3, dir: Vec3) {
        let ray = Ray::new(origin, dir.normalize());
        let hit = shape.intersect(&ray, f32::INFINITY);
        assert!(hit.is_none(), "{ray:?} hit {hit:?}");
    }

    /// Whatever a degenerate ray gives, it is finite and within range.
    #[track_caller]
    fn expect_sane(shape: &Shape, origin: Vec3, dir: Vec3) -> Option<Hit> {
        let ray = Ray::new(origin, dir.normalize());
        let hit = shape.intersect(&ray, f32::INFINITY);
        if let Some(h) = hit {
            assert!(
                h.t > 0.0 && h.t.is_finite() && h.point.is_finite() && h.normal.is_finite(),
                "{ray:?} -> {h:?}"
            );
            assert!((h.normal.length() - 1.0).abs() < 1e-5, "{ray:?} -> {h:?}");
        }
        hit
    }

    fn placed(scale: [f32; 3], rotate: [f32; 3], translate: [f32; 3]) -> Transform {
        Transform::from_srt(scale.into(), rotate.into(), translate.into()).unwrap()
    }

    fn cuboid(scale: [f32; 3], rotate: [f32; 3], translate: [f32; 3]) -> Shape {
        Shape::Cuboid(Cuboid::new(placed(scale, rotate, translate)))
    }

    fn cylinder(scale: [f32; 3], rotate: [f32; 3], translate: [f32; 3]) -> Shape {
        Shape::Cylinder(Cylinder::new(placed(scale, rotate, translate)))
    }

    fn cone(scale: [f32; 3], rotate: [f32; 3], translate: [f32; 3]) -> Shape {
        Shape::Cone(Cone::new(placed(scale, rotate, translate)))
    }

    #[test]
    fn sphere_hits_at_centre_distance_minus_radius() {
        let c = v(1.0, 2.0, 3.0);
        let s = Shape::Sphere(Sphere::new(c, 2.0));
        expect_hit(&s, c + v(10.0, 0.0, 0.0), -Vec3::X, 8.0, Vec3::X);
        expect_hit(&s, c - v(0.0, 0.0, 7.0), Vec3::Z, 5.0, -Vec3::Z);
        // Off-centre: the chord half-length is sqrt(r² - 1.2²) = 1.6.
        expect_hit(&s, c + v(-10.0, 1.2, 0.0), Vec3::X, 8.4, v(-1.6, 1.2, 0.0));
        // From the centre and from inside: the far side, outward normal.
        expect_hit(&s, c, Vec3::Y, 2.0, Vec3::Y);
        expect_hit(&s, c + v(0.0, 1.2, 0.0), Vec3::X, 1.6, v(1.6, 1.2, 0.0));
        // Away, beside, and from far away.
        expect_miss(&s, c + v(10.0, 0.0, 0.0), Vec3::X);
        expect_miss(&s, c + v(-10.0, 2.01, 0.0), Vec3::X);
        expect_hit(&s, c + v(0.0, 0.0, 1e4), -Vec3::Z, 1e4 - 2.0, Vec3::Z);
        // A big, far sphere.
        let big = Shape::Sphere(Sphere::new(v(0.0, -1000.0, 0.0), 999.0));
        expect_hit(&big, v(0.0, 1.0, 0.0), -Vec3::Y, 2.0, Vec3::Y);
    }

    #[test]
    fn cuboid_hits_every_face() {
        let b = cuboid([1.0; 3], [0.0; 3], [0.0; 3]);
        for axis in 0..3 {
            for sign in [-1.0f32, 1.0] {
                let mut n = Vec3::ZERO;
                n[axis] = sign;
                let mut origin = v(0.1, -0.2, 0.15);
                origin[axis] = 5.0 * sign;
                expect_hit(&b, origin, -n, 4.5, n);
                // From the centre, out through the same face.
                expect_hit(&b, Vec3::ZERO, n, 0.5, n);
            }
        }
        expect_miss(&b, v(5.0, 0.6, 0.0), -Vec3::X);
        expect_miss(&b, v(5.0, 0.0, 0.0), Vec3::X);
        // Along the space diagonal into the corner (0.5, 0.5, 0.5).
        let t = (3.0f32 * 4.5 * 4.5).sqrt();
        let hit = expect_sane(&b, Vec3::splat(5.0), -Vec3::ONE).expect("corner hit");
        assert!((hit.t - t).abs() < 1e-4, "{hit:?}");
        assert!(hit.normal.dot(-Vec3::ONE) < 0.0);
    }

    #[test]
    fn box_hits_next_to_an_edge_face_the_ray() {
        // Rays entering a face within a few ulps of an edge while moving towards the
        // neighbouring face. Choosing the face by the largest coordinate of the (clamped) hit
        // point reported the neighbour's normal, along the ray, for a third of them.
        let shapes = [
            (Transform::IDENTITY, 1.0),
            (
                placed([1.0, 2.0, 3.0], [10.0, 90.0, 0.0], [0.5, 0.0, 0.0]),
                3.0,
            ),
        ];
        for (transform, size) in shapes {
            let b = Shape::Cuboid(Cuboid::new(transform));
            for i in 0..20_000 {
                let mut rng = Rng::for_item(21, 5, i);
                // On the +y face, next to the edge at x = 0.5, moving towards +x; then the
                // same permuted and mirrored onto all twelve edges.
                let ulps = (rng.next_f32() * 9.0) as i32 - 4;
                let x = 0.5 + ulps as f32 * f32::EPSILON / 4.0;
                let target = v(x, 0.5, rng.next_f32() - 0.5);
                let dir = v(rng.next_f32(), -rng.next_f32() - 0.01, rng.next_f32() - 0.5);
                let axes = [[0, 1, 2], [1, 2, 0], [2, 0, 1]][(rng.next_f32() * 3.0) as usize];
                let signs = v(
                    signed_half(rng.next_f32()),
                    signed_half(rng.next_f32()),
                    signed_half(rng.next_f32()),
                ) * 2.0;
                let arrange = |p: Vec3| v(p[axes[0]], p[axes[1]], p[axes[2]]) * signs;
                let target = transform.point_to_world(arrange(target));
                let d = transform.vector_to_world(arrange(dir)).normalize();
                let origin = target - d * size * (1.0 + 3.0 * rng.next_f32());
                if let Some(hit) = expect_sane(&b, origin, d) {
                    assert!(hit.normal.dot(d) < 0.0, "{origin} {d} -> {hit:?}");
                }
            }
        }
    }

    #[test]
    fn transformed_cuboids_hit_where_expected() {
        // Scaled and moved: z half-extent 3 about z = 1.
        let b = cuboid([2.0, 4.0, 6.0], [0.0; 3], [1.0, 1.0, 1.0]);
        expect_hit(&b, v(1.0, 1.0, 10.0), -Vec3::Z, 6.0, Vec3::Z);
        expect_hit(&b, v(-10.0, 2.5, 0.0), Vec3::X, 10.0, -Vec3::X);
        expect_hit(&b, v(1.0, 1.0, 1.0), Vec3::Y, 2.0, Vec3::Y);
        // Rotated 45° about y: the section is the diamond |x| + |z| <= sqrt 2 (half-size 1).
        let d = cuboid([2.0, 1.0, 2.0], [0.0, 45.0, 0.0], [0.0; 3]);
        expect_hit(
            &d,
            v(-10.0, 0.0, 0.3),
            Vec3::X,
            10.0 - SQRT_2 + 0.3,
            v(-1.0, 0.0, 1.0),
        );
        expect_hit(
            &d,
            v(0.0, 0.0, 0.3),
            Vec3::X,
            SQRT_2 - 0.3,
            v(1.0, 0.0, 1.0),
        );
        // Non-uniform scale, then 90° about x: object z (half 1.5) becomes world -y.
        let r = cuboid([1.0, 1.0, 3.0], [90.0, 0.0, 0.0], [0.0; 3]);
        expect_hit(&r, v(0.0, 10.0, 0.0), -Vec3::Y, 8.5, Vec3::Y);
        expect_hit(&r, v(0.2, 0.0, -10.0), Vec3::Z, 9.5, -Vec3::Z);
        expect_hit(&r, v(10.0, 1.0, 0.2), -Vec3::X, 9.5, Vec3::X);
    }

    #[test]
    fn cylinder_hits_side_and_caps() {
        let c = cylinder([1.0; 3], [0.0; 3], [0.0; 3]);
        expect_hit(&c, v(5.0, 0.5, 0.0), -Vec3::X, 4.0, Vec3::X);
        expect_hit(&c, v(0.0, 0.3, -5.0), Vec3::Z, 4.0, -Vec3::Z);
        expect_hit(&c, v(0.3, 5.0, 0.2), -Vec3::Y, 4.0, Vec3::Y);
        expect_hit(&c, v(0.3, -5.0, 0.2), Vec3::Y, 5.0, -Vec3::Y);
        // Off-centre through the side: the chord half-length at x = 0.6 is 0.8.
        expect_hit(&c, v(0.6, 0.5, -5.0), Vec3::Z, 4.2, v(0.6, 0.0, -0.8));
        // Oblique: from (0, 1.8, -2) along (0, -1, 1), passing the top cap's plane outside
        // the disc and meeting the side at z = -1, y = 0.8.
        expect_hit(&c, v(0.0, 1.8, -2.0), v(0.0, -1.0, 1.0), SQRT_2, -Vec3::Z);
        // From inside.
        expect_hit(&c, v(0.0, 0.5, 0.0), Vec3::X, 1.0, Vec3::X);
        expect_hit(&c, v(0.2, 0.5, 0.0), Vec3::Y, 0.5, Vec3::Y);
        expect_hit(&c, v(0.2, 0.5, 0.0), -Vec3::Y, 0.5, -Vec3::Y);
        // Misses: beside, above the top, away.
        expect_miss(&c, v(5.0, 1.5, 0.0), -Vec3::X);
        expect_miss(&c, v(5.0, 0.5, 1.01), -Vec3::X);
        expect_miss(&c, v(5.0, 0.5, 0.0), Vec3::X);
    }

    #[test]
    fn transformed_cylinders_hit_where_expected() {
        // Radius 2, height 3, turned 90° about z so that its axis runs from (0, 0, 5) along -x.
        let c = cylinder([2.0, 3.0, 2.0], [0.0, 0.0, 90.0], [0.0, 0.0, 5.0]);
        expect_hit(&c, v(-1.5, 10.0, 5.0), -Vec3::Y, 8.0, Vec3::Y);
        expect_hit(&c, v(-1.5, 0.0, -5.0), Vec3::Z, 8.0, -Vec3::Z);
        // The base cap (object y = 0) is the disc at x = 0, facing +x.
        expect_hit(&c, v(10.0, 0.5, 5.0), -Vec3::X, 10.0, Vec3::X);
        // The top cap at x = -3, facing -x.
        expect_hit(&c, v(-10.0, 0.5, 5.5), Vec3::X, 7.0, -Vec3::X);
        // From inside along the axis.
        expect_hit(&c, v(-1.0, 0.0, 5.0), -Vec3::X, 2.0, -Vec3::X);
        // Elliptic section: radii 1 (x) and 3 (z) about the y axis.
        let e = cylinder([1.0, 1.0, 3.0], [0.0; 3], [0.0; 3]);
        expect_hit(&e, v(0.0, 0.5, 10.0), -Vec3::Z, 7.0, Vec3::Z);
        expect_hit(&e, v(10.0, 0.5, 0.0), -Vec3::X, 9.0, Vec3::X);
        // At z = 1.5 the section's x extent is sqrt(1 - 1/4), with normal along the gradient of
        // x² + z²/9: (x, z/9).
        let x = (0.75f32).sqrt();
        expect_hit(
            &e,
            v(10.0, 0.5, 1.5),
            -Vec3::X,
            10.0 - x,
            v(x, 0.0, 1.5 / 9.0),
        );
    }

    #[test]
    fn cone_hits_side_base_and_apex() {
        let c = cone([1.0; 3], [0.0; 3], [0.0; 3]);
        let side = v(1.0, 1.0, 0.0);
        expect_hit(&c, v(0.2, -5.0, 0.1), Vec3::Y, 5.0, -Vec3::Y);
        // At y = 0.5 the radius is 0.5.
        expect_hit(&c, v(5.0, 0.5, 0.0), -Vec3::X, 4.5, side);
        expect_hit(&c, v(0.0, 0.25, -5.0), Vec3::Z, 4.25, v(0.0, 1.0, -1.0));
        // Just below the apex, the radius is 1e-3.
        expect_hit(&c, v(5.0, 0.999, 0.0), -Vec3::X, 4.999, side);
        // Down the axis: the apex first.
        expect_hit(&c, v(0.0, 5.0, 0.0), -Vec3::Y, 4.0, Vec3::Y);
        // From inside: the side, the base, and up the axis to the apex.
        expect_hit(&c, v(0.0, 0.25, 0.0), Vec3::X, 0.75, side);
        expect_hit(&c, v(0.3, 0.25, 0.0), -Vec3::Y, 0.25, -Vec3::Y);
        expect_hit(&c, v(0.0, 0.25, 0.0), Vec3::Y, 0.75, Vec3::Y);
        // Parallel to a generator (the quadratic degenerates to a line): in through the base
        // at (0.5, 0, 0), then, from inside, out through the opposite side.
        expect_hit(&c, v(-0.5, -1.0, 0.0), v(1.0, 1.0, 0.0), SQRT_2, -Vec3::Y);
        expect_hit(&c, v(0.0, 0.1, 0.0), v(1.0, 1.0, 0.0), 0.45 * SQRT_2, side);
        // Misses: above the apex, beside, away.
        expect_miss(&c, v(5.0, 1.01, 0.0), -Vec3::X);
        expect_miss(&c, v(5.0, 0.5, 0.51), -Vec3::X);
        expect_miss(&c, v(5.0, 0.5, 0.0), Vec3::X);
    }

    #[test]
    fn transformed_cones_hit_where_expected() {
        // Radius 2, height 4, upside down (180° about x) and moved by (1, 1, 1): the base disc
        // at y = 1 faces +y, the apex is at (1, -3, 1).
        let c = cone([2.0, 4.0, 2.0], [180.0, 0.0, 0.0], [1.0, 1.0, 1.0]);
        expect_hit(&c, v(1.5, 10.0, 1.0), -Vec3::Y, 9.0, Vec3::Y);
        // Up the axis into the apex, which reports the axis as its normal.
        expect_hit(&c, v(1.0, -10.0, 1.0), Vec3::Y, 7.0, -Vec3::Y);
        // Half way up from the apex (y = -1) the radius is 1. In the (x, y) plane the side runs
        // from the apex (1, -3) to the rim (3, 1), along (2, 4), so its outward normal is
        // along (4, -2).
        expect_hit(&c, v(10.0, -1.0, 1.0), -Vec3::X, 8.0, v(2.0, -1.0, 0.0));
        // Elliptic: radii 1 (x) and 0.5 (z), height 2; at y = 1 the radii halve.
        let e = cone([1.0, 2.0, 0.5], [0.0; 3], [0.0; 3]);
        expect_hit(&e, v(0.0, 1.0, 5.0), -Vec3::Z, 4.75, v(0.0, 0.5, 2.0));
        expect_hit(&e, v(5.0, 1.0, 0.0), -Vec3::X, 4.5, v(1.0, 0.5, 0.0));
    }

    #[test]
    fn plane_is_hit_from_both_sides_with_its_own_normal() {
        let n = v(0.0, 1.0, 0.0);
        let p = Shape::Plane(Plane::new(v(0.0, 1.0, 0.0), n));
        expect_hit(&p, v(0.3, 5.0, -2.0), -Vec3::Y, 4.0, n);
        expect_hit(&p, v(0.3, -5.0, -2.0), Vec3::Y, 6.0, n);
        expect_hit(&p, v(0.0, 3.0, 0.0), v(1.0, -1.0, 0.0), 2.0 * SQRT_2, n);
        expect_miss(&p, v(0.0, 3.0, 0.0), Vec3::Y);
        expect_miss(&p, v(0.0, -3.0, 0.0), -Vec3::Y);
        // Parallel rays miss, off the plane and in it.
        expect_miss(&p, v(0.0, 3.0, 0.0), Vec3::X);
        expect_miss(&p, v(0.0, 1.0, 0.0), v(1.0, 0.0, 1.0));
        // A tilted plane: x + y = 2, normal (1, 1, 0)/sqrt 2.
        let t = Shape::Plane(Plane::new(v(1.0, 1.0, 0.0), v(1.0, 1.0, 0.0)));
        expect_hit(&t, Vec3::ZERO, Vec3::X, 2.0, v(1.0, 1.0, 0.0));
        expect_hit(
            &t,
            v(5.0, 5.0, 3.0),
            -v(1.0, 1.0, 0.0),
            4.0 * SQRT_2,
            v(1.0, 1.0, 0.0),
        );
        expect_miss(&t, Vec3::ZERO, v(1.0, -1.0, 0.0));
    }

    #[test]
    fn rays_along_the_cylinder_axis_are_sane() {
        let c = cylinder([1.0; 3], [0.0; 3], [0.0; 3]);
        expect_hit(&c, v(0.0, 5.0, 0.0), -Vec3::Y, 4.0, Vec3::Y);
        expect_hit(&c, v(0.0, 0.5, 0.0), Vec3::Y, 0.5, Vec3::Y);
        expect_hit(&c, v(0.5, -3.0, 0.0), Vec3::Y, 3.0, -Vec3::Y);
        expect_miss(&c, v(0.0, 5.0, 0.0), Vec3::Y);
        expect_miss(&c, v(1.5, 5.0, 0.0), -Vec3::Y);
        // Lying in the side surface, parallel to the axis: grazing, anything finite goes.
        for o in [v(1.0, 5.0, 0.0), v(1.0, 0.5, 0.0), v(0.0, -5.0, -1.0)] {
            expect_sane(&c, o, -Vec3::Y);
            expect_sane(&c, o, Vec3::Y);
        }
        // Along the axis of a rotated cylinder (axis becomes world -x), where the object-space
        // direction picks up rounding off the axis.
        let r = cylinder([1.0, 2.0, 1.0], [0.0, 0.0, 90.0], [0.0; 3]);
        expect_hit(&r, v(5.0, 0.0, 0.0), -Vec3::X, 5.0, Vec3::X);
        expect_hit(&r, v(-1.0, 0.0, 0.0), -Vec3::X, 1.0, -Vec3::X);
        let tilted = cylinder([1.0, 2.0, 1.0], [33.0, 0.0, 21.0], [0.0; 3]);
        let axis = placed([1.0, 2.0, 1.0], [33.0, 0.0, 21.0], [0.0; 3]).vector_to_world(Vec3::Y);
        expect_hit(&tilted, -3.0 * axis.normalize(), axis, 3.0, -axis);
        expect_hit(&tilted, 0.5 * axis, axis, 0.5 * axis.length(), axis);
    }

    #[test]
    fn rays_through_the_cone_apex_are_sane() {
        let c = cone([1.0; 3], [0.0; 3], [0.0; 3]);
        let apex = Vec3::Y;
        // Steeper than the side: into the cone at the apex, from outside or, reversed, out of it.
        for dir in [v(0.5, -1.0, 0.0), v(0.0, -1.0, 0.3), v(-0.2, -1.0, -0.2)] {
            let d = dir.normalize();
            let origin = apex - 4.0 * d;
            let hit = expect_sane(&c, origin, d).expect("into the apex");
            assert!((hit.t - 4.0).abs() < 1e-4, "{hit:?}");
            assert!(hit.point.distance(apex) < 1e-4, "{hit:?}");
            assert!(hit.normal.dot(d) < 0.0, "{hit:?}");
            let inner = apex + 0.5 * d;
            let hit = expect_sane(&c, inner, -d).expect("out through the apex");
            assert!((hit.t - 0.5).abs() < 1e-4, "{hit:?}");
            assert!(hit.normal.dot(-d) > 0.0, "{hit:?}");
        }
        // Shallower than the side, or exactly along it, touching only the apex: anything
        // finite goes.
        for dir in [
            Vec3::X,
            v(1.0, -0.5, 0.0),
            v(1.0, -1.0, 0.0),
            v(1.0, 1.0, 1.0),
        ] {
            let d = dir.normalize();
            expect_sane(&c, apex - 3.0 * d, d);
            expect_sane(&c, apex, d);
            expect_sane(&c, apex, -d);
        }
        // A needle cone's apex, down its (tilted) axis.
        let needle = cone([0.1, 5.0, 0.1], [0.0, 0.0, 30.0], [1.0, 0.0, 0.0]);
        let t = placed([0.1, 5.0, 0.1], [0.0, 0.0, 30.0], [1.0, 0.0, 0.0]);
        let tip = t.point_to_world(Vec3::Y);
        let axis = t.vector_to_world(Vec3::Y).normalize();
        let hit = expect_sane(&needle, tip + 2.0 * axis, -axis).expect("needle apex");
        assert!((hit.t - 2.0).abs() < 1e-4, "{hit:?}");
        let hit = expect_sane(&needle, tip - 2.0 * axis, axis).expect("needle apex from inside");
        assert!((hit.t - 2.0).abs() < 1e-4, "{hit:?}");
    }

    #[test]
    fn rays_parallel_to_box_faces_are_sane() {
        let b = cuboid([1.0; 3], [0.0; 3], [0.0; 3]);
        // Inside a face's plane, and along an edge: grazing, anything finite goes.
        for o in [
            v(0.5, 0.0, 5.0),
            v(-0.5, 0.2, 5.0),
            v(0.5, 0.5, 5.0),
            v(0.5, 0.0, 0.0),
            v(0.5, 0.5, 0.0),
        ] {
            for d in [Vec3::X, Vec3::Y, Vec3::Z, -Vec3::X, -Vec3::Y, -Vec3::Z] {
                expect_sane(&b, o, d);
            }
        }
        // Parallel to two faces, just inside and just outside them.
        expect_hit(&b, v(0.4999, 0.4999, 5.0), -Vec3::Z, 4.5, Vec3::Z);
        expect_miss(&b, v(0.5001, 0.0, 5.0), -Vec3::Z);
        // Negative zero components.
        expect_hit(&b, v(0.0, 0.0, 5.0), v(-0.0, -0.0, -1.0), 4.5, Vec3::Z);
        expect_hit(&b, v(-0.0, 0.0, 0.0), v(0.0, -0.0, 1.0), 0.5, Vec3::Z);
    }

    #[test]
    fn rays_from_the_surface_do_not_hit_at_zero() {
        // A ray starting exactly on the surface and leaving it has nothing to hit.
        let shapes = [
            (
                Shape::Sphere(Sphere::new(Vec3::ZERO, 1.0)),
                Vec3::X,
                Vec3::X,
            ),
            (
                cuboid([1.0; 3], [0.0; 3], [0.0; 3]),
                v(0.5, 0.0, 0.0),
                Vec3::X,
            ),
            (
                cylinder([1.0; 3], [0.0; 3], [0.0; 3]),
                v(1.0, 0.5, 0.0),
                Vec3::X,
            ),
            (
                cylinder([1.0; 3], [0.0; 3], [0.0; 3]),
                v(0.0, 1.0, 0.0),
                Vec3::Y,
            ),
            (
                cone([1.0; 3], [0.0; 3], [0.0; 3]),
                v(0.5, 0.5, 0.0),
                v(1.0, 1.0, 0.0),
            ),
            (
                cone([1.0; 3], [0.0; 3], [0.0; 3]),
                v(0.2, 0.0, 0.0),
                -Vec3::Y,
            ),
        ];
        for (shape, point, out) in shapes {
            expect_miss(&shape, point, out);
        }
    }
}
