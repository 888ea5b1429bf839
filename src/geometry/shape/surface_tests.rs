//! Tests of the surface parameterisation ([`Shape::surface`]).
//!
//! Each shape's parameterisation is written here a second time, forwards: the map `P(u, v)`
//! from texture coordinates to the surface point, as Mitsuba 3 defines it (or, for shapes it
//! lacks, as the shape's documentation does). For hits of random rays the tests check that
//! `P(uv)` is the hit point (the inverse the renderer computes is right), that `dpdu` and
//! `dpdv` are the central differences of `P` (the derivatives are right) and that both are
//! tangent to the surface. Meshes are checked against barycentric interpolation and the
//! equations that define their tangents. The comparison with Mitsuba itself is in
//! `tests/reference_uv.rs`.

use super::mesh::fixtures;
use super::{Cone, Cuboid, Cylinder, Disk, Mesh, Plane, Rectangle, Shape, Sphere};
use crate::geometry::{Frame, Hit, Ray, SurfaceCoords, Transform, Vec2, Vec3};
use crate::sampling::{Rng, uniform_sphere};
use glam::{Affine3A, Mat3A, Quat};
use std::f32::consts::{PI, TAU};

/// The forward parameterisation of a shape: uv to world point, for the piece of surface a hit
/// with the given world normal lies on.
type Forward = Box<dyn Fn(Vec2, Vec3) -> Vec3>;

fn placed(scale: [f32; 3], rotate: [f32; 3], translate: [f32; 3]) -> Transform {
    Transform::from_srt(scale.into(), rotate.into(), translate.into()).unwrap()
}

/// The object-space normal of a world normal, normalised.
fn object_normal(t: &Transform, n: Vec3) -> Vec3 {
    t.normal_to_object(n).normalize()
}

fn cases() -> Vec<(&'static str, Shape, Forward)> {
    let mut out: Vec<(&'static str, Shape, Forward)> = Vec::new();

    let rotation = Mat3A::from_quat(Quat::from_euler(glam::EulerRot::XYZ, 0.4, -1.1, 2.0));
    let sphere = Sphere::new(Vec3::new(1.0, -2.0, 0.5), 1.7).with_rotation(rotation);
    out.push((
        "sphere",
        Shape::Sphere(sphere),
        Box::new(move |uv, _| {
            let (phi, theta) = (TAU * uv.x, PI * uv.y);
            let local = Vec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            );
            sphere.center + rotation * local * sphere.radius
        }),
    ));

    let plane = Plane::new(Vec3::new(0.3, 1.0, -2.0), Vec3::new(0.2, 1.0, -0.3));
    out.push((
        "plane",
        Shape::Plane(plane),
        Box::new(move |uv, _| {
            let f = Frame::from_normal(plane.normal);
            plane.point + f.s * uv.x + f.t * uv.y
        }),
    ));

    let t = placed([2.0, 0.7, 1.0], [20.0, -35.0, 50.0], [0.5, 1.0, -1.0]);
    out.push((
        "rectangle",
        Shape::Rectangle(Rectangle::new(t)),
        Box::new(move |uv, _| t.point_to_world(Vec3::new(2.0 * uv.x - 1.0, 2.0 * uv.y - 1.0, 0.0))),
    ));

    let t = placed([1.5, 0.6, 1.0], [-10.0, 60.0, 5.0], [0.0, -1.0, 2.0]);
    out.push((
        "disk",
        Shape::Disk(Disk::new(t)),
        Box::new(move |uv, _| {
            let a = TAU * uv.y;
            t.point_to_world(Vec3::new(uv.x * a.cos(), uv.x * a.sin(), 0.0))
        }),
    ));

    let t = placed([1.0, 2.0, 3.0], [30.0, 10.0, -45.0], [1.0, 0.0, 0.0]);
    out.push((
        "cube",
        Shape::Cuboid(Cuboid::new(t)),
        Box::new(move |uv, n| {
            // Mitsuba's cube mesh, face by face, in its [-1, 1]^3 coordinates (halved here).
            let m = object_normal(&t, n);
            let (a, b) = (2.0 * uv.x - 1.0, 2.0 * uv.y - 1.0);
            let q = if m.x > 0.5 {
                Vec3::new(1.0, a, -b)
            } else if m.x < -0.5 {
                Vec3::new(-1.0, a, b)
            } else if m.y > 0.5 {
                Vec3::new(-a, 1.0, -b)
            } else if m.y < -0.5 {
                Vec3::new(b, -1.0, a)
            } else if m.z > 0.5 {
                Vec3::new(b, a, 1.0)
            } else {
                Vec3::new(b, -a, -1.0)
            };
            t.point_to_world(q * 0.5)
        }),
    ));

    // Revolution about +y: Mitsuba's azimuth (from +x towards -z).
    let around = |r: f32, y: f32, turns: f32| {
        let a = TAU * turns;
        Vec3::new(r * a.cos(), y, -r * a.sin())
    };
    let t = placed([0.8, 2.0, 1.3], [15.0, 25.0, 35.0], [-1.0, 0.5, 0.0]);
    for (name, closed) in [("cylinder", true), ("open cylinder", false)] {
        let shape = if closed {
            Cylinder::new(t)
        } else {
            Cylinder::open(t)
        };
        out.push((
            name,
            Shape::Cylinder(shape),
            Box::new(move |uv, n| {
                let m = object_normal(&t, n);
                let p = if closed && m.y.abs() > 0.5 {
                    around(uv.x, if m.y > 0.0 { 1.0 } else { 0.0 }, uv.y)
                } else {
                    around(1.0, uv.y, uv.x)
                };
                t.point_to_world(p)
            }),
        ));
    }
    let t = placed([1.1, 1.7, 0.9], [-20.0, 40.0, 10.0], [0.0, 0.0, 1.0]);
    out.push((
        "cone",
        Shape::Cone(Cone::new(t)),
        Box::new(move |uv, n| {
            let p = if object_normal(&t, n).y < -0.5 {
                around(uv.x, 0.0, uv.y)
            } else {
                around(1.0 - uv.y, uv.y, uv.x)
            };
            t.point_to_world(p)
        }),
    ));
    out
}

/// Hits of random rays from outside at random points of the shape's neighbourhood.
fn hits(shape: &Shape, seed: u64) -> Vec<Hit> {
    let center = shape
        .bounds()
        .map_or(Vec3::new(0.3, 1.0, -2.0), |b| b.center());
    let mut out = Vec::new();
    for i in 0..4000 {
        let mut rng = Rng::for_item(seed, 7, i);
        let dir = uniform_sphere(rng.next_f32(), rng.next_f32());
        let target = center + uniform_sphere(rng.next_f32(), rng.next_f32()) * rng.next_f32();
        let ray = Ray::new(target - dir * 20.0, dir);
        if let Some(h) = shape.intersect(&ray, f32::INFINITY) {
            out.push(h);
        }
        if out.len() == 500 {
            break;
        }
    }
    assert!(out.len() > 100, "too few hits: {}", out.len());
    out
}

/// Whether `uv` is far enough from the parameterisation's seams and singular points for
/// central differences of step `h` to stay on one smooth piece.
fn away_from_seams(name: &str, uv: Vec2, h: f32) -> bool {
    let inside = |x: f32| x > 2.0 * h && x < 1.0 - 2.0 * h;
    match name {
        "plane" => true,
        // φ wraps at u = 0, the poles are at v = 0 and 1.
        "sphere" => inside(uv.x) && inside(uv.y),
        // Caps are polar: the seam is at v = 0, the centre at u = 0.
        _ => inside(uv.x) && inside(uv.y),
    }
}

#[test]
fn uv_maps_back_to_the_hit_point_and_tangents_are_its_derivatives() {
    for (name, shape, forward) in cases() {
        let scale = shape.bounds().map_or(1.0, |b| b.extent().max_element());
        for (k, hit) in hits(&shape, 11).iter().enumerate() {
            let s = shape.surface(hit);
            assert!(s.uv.is_finite() && s.dpdu.is_finite() && s.dpdv.is_finite());
            let back = forward(s.uv, hit.normal);
            assert!(
                back.distance(hit.point) < 2e-5 * scale.max(1.0) * 10.0,
                "{name} #{k}: P(uv) = {back}, hit at {}, {s:?}",
                hit.point
            );
            // Tangent to the surface.
            for (what, d) in [("dpdu", s.dpdu), ("dpdv", s.dpdv)] {
                let len = d.length();
                assert!(len > 0.0, "{name}: {what} vanishes, {s:?}");
                assert!(
                    d.dot(hit.normal).abs() < 1e-4 * len,
                    "{name}: {what} {d} not tangent to {}",
                    hit.normal
                );
            }
            let h = 1e-3;
            if !away_from_seams(name, s.uv, h) {
                continue;
            }
            let fd = |e: Vec2| {
                (forward(s.uv + e * h, hit.normal) - forward(s.uv - e * h, hit.normal)) / (2.0 * h)
            };
            for (what, d, e) in [("dpdu", s.dpdu, Vec2::X), ("dpdv", s.dpdv, Vec2::Y)] {
                let fd = fd(e);
                assert!(
                    (fd - d).length() < 2e-3 * fd.length().max(1.0),
                    "{name}: {what} = {d}, central difference {fd}, at {s:?}"
                );
            }
        }
    }
}

#[test]
fn known_points_have_mitsubas_coordinates() {
    // The unit sphere at the origin: the +x point is u = 0, v = 1/2; +y is u = 1/4.
    let s = Shape::Sphere(Sphere::new(Vec3::ZERO, 2.0));
    let at = |p: Vec3, n: Vec3| s.surface(&Hit::flat(1.0, p, n));
    let c = at(Vec3::new(2.0, 0.0, 0.0), Vec3::X);
    assert!((c.uv - Vec2::new(0.0, 0.5)).length() < 1e-6, "{c:?}");
    assert!(
        (c.dpdu - Vec3::new(0.0, 2.0 * TAU, 0.0)).length() < 1e-5,
        "{c:?}"
    );
    assert!(
        (c.dpdv - Vec3::new(0.0, 0.0, -2.0 * PI)).length() < 1e-5,
        "{c:?}"
    );
    let c = at(Vec3::new(0.0, 2.0, 0.0), Vec3::Y);
    assert!((c.uv - Vec2::new(0.25, 0.5)).length() < 1e-6, "{c:?}");
    // The pole: v = 0 and Mitsuba's stand-in tangent.
    let c = at(Vec3::new(0.0, 0.0, 2.0), Vec3::Z);
    assert_eq!(c.uv.y, 0.0);
    assert!(
        (c.dpdv - Vec3::new(2.0 * PI, 0.0, 0.0)).length() < 1e-5,
        "{c:?}"
    );

    // The rectangle's corners are uv's corners.
    let r = Shape::Rectangle(Rectangle::new(Transform::IDENTITY));
    let c = r.surface(&Hit::flat(1.0, Vec3::new(-1.0, 1.0, 0.0), Vec3::Z));
    assert_eq!(c.uv, Vec2::new(0.0, 1.0));
    assert_eq!((c.dpdu, c.dpdv), (Vec3::X * 2.0, Vec3::Y * 2.0));

    // The disk's centre: u = 0, and the radial tangent along +x.
    let d = Shape::Disk(Disk::new(Transform::IDENTITY));
    let c = d.surface(&Hit::flat(1.0, Vec3::ZERO, Vec3::Z));
    assert_eq!(c.uv, Vec2::ZERO);
    assert_eq!(c.dpdu, Vec3::X);

    // The cube's +z face: Mitsuba's (0.3, 0.4, 1) has uv (0.7, 0.65), dpdu (0, 2, 0),
    // dpdv (2, 0, 0) (the cube scaled to Mitsuba's [-1, 1]^3).
    let t = placed([2.0; 3], [0.0; 3], [0.0; 3]);
    let cube = Shape::Cuboid(Cuboid::new(t));
    let c = cube.surface(&Hit::flat(1.0, Vec3::new(0.3, 0.4, 1.0), Vec3::Z));
    assert!((c.uv - Vec2::new(0.7, 0.65)).length() < 1e-6, "{c:?}");
    assert_eq!((c.dpdu, c.dpdv), (Vec3::Y * 2.0, Vec3::X * 2.0));
}

#[test]
fn cube_faces_are_told_apart_at_edges_by_the_normal() {
    // A point on the edge between +x and +y: each face's normal gives its own coordinates.
    let cube = Shape::Cuboid(Cuboid::new(Transform::IDENTITY));
    let p = Vec3::new(0.5, 0.5, 0.1);
    let on_x = cube.surface(&Hit::flat(1.0, p, Vec3::X));
    let on_y = cube.surface(&Hit::flat(1.0, p, Vec3::Y));
    assert!((on_x.uv - Vec2::new(1.0, 0.4)).length() < 1e-6, "{on_x:?}");
    assert!((on_y.uv - Vec2::new(0.0, 0.4)).length() < 1e-6, "{on_y:?}");
}

/// A tessellated sphere with per-vertex uv from the sphere's own map (a seam-free set of
/// triangles is kept: those not crossing u = 0).
fn uv_mesh(transform: &Transform) -> (Mesh, Vec<Vec2>) {
    let (positions, faces) = fixtures::icosphere(2);
    let uvs: Vec<Vec2> = positions
        .iter()
        .map(|p| Vec2::new(0.5 + 0.5 * p.x.atan2(p.z) / PI, 0.5 - 0.5 * p.y))
        .collect();
    let faces: Vec<[u32; 3]> = faces
        .into_iter()
        .filter(|f| {
            let us = f.map(|i| uvs[i as usize].x);
            let span =
                us.iter().fold(0.0f32, |m, &u| m.max(u)) - us.iter().fold(1.0f32, |m, &u| m.min(u));
            span < 0.5
        })
        .collect();
    let mesh = Mesh::with_uvs(positions, None, Some(uvs.clone()), faces, transform).unwrap();
    (mesh, uvs)
}

/// The barycentric weights of `p` in the triangle (least squares, as Mitsuba computes them).
fn barycentric(p: Vec3, [p0, p1, p2]: [Vec3; 3]) -> [f32; 3] {
    let (du, dv, rel) = (p1 - p0, p2 - p0, p - p0);
    let (b1, b2) = (du.dot(rel), dv.dot(rel));
    let (a11, a12, a22) = (du.dot(du), du.dot(dv), dv.dot(dv));
    let inv = 1.0 / (a11 * a22 - a12 * a12);
    let u = (a22 * b1 - a12 * b2) * inv;
    let v = (a11 * b2 - a12 * b1) * inv;
    [1.0 - u - v, u, v]
}

fn check_mesh(mesh: &Mesh, uvs: Option<&[Vec2]>, positions: &[Vec3], faces: &[[u32; 3]]) {
    let shape = Shape::Mesh(mesh.clone());
    for hit in hits(&shape, 5) {
        let s = shape.surface(&hit);
        // The triangle (in the input's corner order) that holds the hit.
        let face = faces
            .iter()
            .map(|f| f.map(|i| positions[i as usize]))
            .zip(faces)
            .find(|(corners, _)| {
                let b = barycentric(hit.point, *corners);
                let n = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
                b.iter().all(|&w| w > -1e-4)
                    && (hit.point - corners[0]).dot(n.normalize()).abs() < 1e-4
            });
        let Some((corners, f)) = face else {
            panic!("no triangle holds {hit:?}");
        };
        let b = barycentric(hit.point, corners);
        // On an edge the triangle found may be the neighbour of the one hit.
        if b.iter().any(|&w| w < 1e-3) {
            continue;
        }
        let (dp0, dp1) = (corners[1] - corners[0], corners[2] - corners[0]);
        match uvs {
            Some(uvs) => {
                let [t0, t1, t2] = f.map(|i| uvs[i as usize]);
                let uv = t0 * b[0] + t1 * b[1] + t2 * b[2];
                assert!((s.uv - uv).length() < 1e-4, "{s:?} vs {uv}");
                // The defining equations: each edge is its uv difference along the tangents.
                for (dp, duv) in [(dp0, t1 - t0), (dp1, t2 - t0)] {
                    let e = s.dpdu * duv.x + s.dpdv * duv.y;
                    assert!(
                        (e - dp).length() < 1e-4 * dp.length().max(1.0),
                        "{e} vs {dp}"
                    );
                }
            }
            None => {
                assert!(
                    (s.uv - Vec2::new(b[1], b[2])).length() < 1e-4,
                    "{s:?} vs {b:?}"
                );
                assert!((s.dpdu - dp0).length() < 1e-5 && (s.dpdv - dp1).length() < 1e-5);
            }
        }
    }
}

#[test]
fn mesh_uv_is_interpolated_and_tangents_solve_the_edge_equations() {
    for t in [
        placed([1.0, 2.0, 0.5], [10.0, 20.0, 30.0], [0.0, 1.0, 0.0]),
        // A mirror: the mesh swaps corners internally; nothing may show.
        placed([-1.0, 1.0, 1.5], [0.0, 40.0, 0.0], [0.0, 0.0, 1.0]),
    ] {
        let (mesh, uvs) = uv_mesh(&t);
        let positions = mesh.positions().to_vec();
        // The input's faces, recovered from the mesh's own (possibly swapped) ones.
        let (_, faces) = fixtures::icosphere(2);
        let kept: Vec<[u32; 3]> = faces
            .into_iter()
            .filter(|f| {
                mesh.indices()
                    .iter()
                    .any(|g| g[0] == f[0] && (g[1..] == f[1..] || (g[1] == f[2] && g[2] == f[1])))
            })
            .collect();
        check_mesh(&mesh, Some(&uvs), &positions, &kept);
        // Without uv, Mitsuba's fallback in the input's corner order, mirror or not.
        let (p, f) = fixtures::icosphere(1);
        let plain = Mesh::new(p, None, f.clone(), &t).unwrap();
        check_mesh(&plain, None, plain.positions(), &f);
    }
}

#[test]
fn degenerate_mesh_uv_fall_back_to_the_edges() {
    let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
    let uvs = vec![Vec2::splat(0.5); 3];
    let m = Mesh::with_uvs(
        positions,
        None,
        Some(uvs),
        vec![[0, 1, 2]],
        &Transform::IDENTITY,
    )
    .unwrap();
    let shape = Shape::Mesh(m);
    let hit = shape
        .intersect(&Ray::new(Vec3::new(0.2, 0.3, 1.0), -Vec3::Z), f32::INFINITY)
        .unwrap();
    let s = shape.surface(&hit);
    assert_eq!(s.uv, Vec2::splat(0.5));
    assert_eq!((s.dpdu, s.dpdv), (Vec3::X, Vec3::Y));
}

#[test]
fn bad_texture_coordinates_are_rejected() {
    let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
    let id = &Transform::IDENTITY;
    let e = Mesh::with_uvs(p.clone(), None, Some(vec![Vec2::ZERO]), vec![[0, 1, 2]], id);
    assert!(matches!(
        e,
        Err(super::MeshError::UvCount {
            uvs: 1,
            vertices: 3
        })
    ));
    let bad = vec![Vec2::ZERO, Vec2::new(f32::NAN, 0.0), Vec2::ONE];
    let e = Mesh::with_uvs(p, None, Some(bad), vec![[0, 1, 2]], id).unwrap_err();
    assert_eq!(
        e.to_string(),
        "vertex 1 has a non-finite texture coordinate"
    );
}

#[test]
fn the_surface_is_cheap_to_ask_for_and_consistent_with_scene_space() {
    // Placing a shape moves its tangents with it: a placed rectangle's dpdu is the image of
    // the canonical one.
    let m = Affine3A::from_scale_rotation_translation(
        glam::Vec3::new(3.0, 1.0, 1.0),
        Quat::from_rotation_z(0.5),
        glam::Vec3::ZERO,
    );
    let t = Transform::from_affine(m).unwrap();
    let r = Shape::Rectangle(Rectangle::new(t));
    let hit = r
        .intersect(&Ray::new(Vec3::new(0.1, 0.1, 1.0), -Vec3::Z), f32::INFINITY)
        .unwrap();
    let s: SurfaceCoords = r.surface(&hit);
    assert!((s.dpdu - t.vector_to_world(Vec3::X * 2.0)).length() < 1e-6);
}
