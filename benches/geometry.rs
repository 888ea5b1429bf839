//! Geometry benchmarks: ray–shape intersection for every shape, and the two trees — the
//! scene's over 1000 spheres (against the linear loop it replaced) and a mesh's over a
//! million triangles.
//!
//! Rays at single shapes come from all around and are aimed inside them (most hit); rays at
//! the sphere cloud and the big mesh are a pinhole camera's primary rays. Everything runs on
//! one thread, so the throughputs (`thrpt`, rays per second) are per core. The mesh's build
//! time is printed before its benchmark.
//!
//! `cargo bench --bench geometry` (about a minute).

use caustic::accel::ObjectBvh;
use caustic::geometry::shape::{
    Cone, Cuboid, Cylinder, Disk, Mesh, Plane, Rectangle, Shape, Sphere,
};
use caustic::geometry::{Ray, Transform, Vec3};
use caustic::sampling::{Rng, uniform_sphere};
use caustic::scene::Object;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Rays per single-shape benchmark.
const SHAPE_RAYS: usize = 4096;

fn placed(scale: [f32; 3], rotate: [f32; 3], translate: [f32; 3]) -> Transform {
    Transform::from_srt(scale.into(), rotate.into(), translate.into()).unwrap()
}

/// Rays from a sphere of three times `radius` around `center`, aimed at random points within
/// `radius` of it.
fn aimed_rays(center: Vec3, radius: f32, seed: u64) -> Vec<Ray> {
    (0..SHAPE_RAYS as u64)
        .map(|i| {
            let mut rng = Rng::for_item(seed, 0, i);
            let origin = center + uniform_sphere(rng.next_f32(), rng.next_f32()) * 3.0 * radius;
            let target = center + uniform_sphere(rng.next_f32(), rng.next_f32()) * radius * 0.7;
            Ray::new(origin, (target - origin).normalize())
        })
        .collect()
}

/// A `w × h` grid of pinhole-camera rays from `eye` towards `look_at`, 40° vertical field.
fn primary_rays(eye: Vec3, look_at: Vec3, w: u32, h: u32) -> Vec<Ray> {
    let forward = (look_at - eye).normalize();
    let right = forward.cross(Vec3::Y).normalize();
    let up = right.cross(forward);
    let half = (20f32).to_radians().tan();
    let aspect = w as f32 / h as f32;
    let mut rays = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let sx = (2.0 * (x as f32 + 0.5) / w as f32 - 1.0) * half * aspect;
            let sy = (1.0 - 2.0 * (y as f32 + 0.5) / h as f32) * half;
            rays.push(Ray::new(eye, (forward + right * sx + up * sy).normalize()));
        }
    }
    rays
}

/// A UV sphere of radius 1 with `rings × segments` quads split into two triangles each
/// (those at the poles degenerate), and its smooth normals.
fn uv_sphere(rings: u32, segments: u32) -> (Vec<Vec3>, Vec<Vec3>, Vec<[u32; 3]>) {
    let mut positions = Vec::new();
    for r in 0..=rings {
        let theta = std::f32::consts::PI * r as f32 / rings as f32;
        for s in 0..segments {
            let phi = std::f32::consts::TAU * s as f32 / segments as f32;
            positions.push(Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            ));
        }
    }
    let mut indices = Vec::with_capacity((2 * rings * segments) as usize);
    for r in 0..rings {
        for s in 0..segments {
            let a = r * segments + s;
            let b = r * segments + (s + 1) % segments;
            let (c, d) = (a + segments, b + segments);
            indices.push([a, b, d]);
            indices.push([a, d, c]);
        }
    }
    let normals = positions.clone();
    (positions, normals, indices)
}

/// Every shape kind, about the size of a unit sphere at the origin.
fn shapes() -> Vec<(&'static str, Shape)> {
    let (p, n, i) = uv_sphere(16, 32);
    vec![
        ("sphere", Shape::Sphere(Sphere::new(Vec3::ZERO, 1.0))),
        (
            "plane",
            Shape::Plane(Plane::new(Vec3::ZERO, Vec3::new(0.2, 1.0, 0.1))),
        ),
        (
            "box",
            Shape::Cuboid(Cuboid::new(placed([1.5; 3], [20.0, 30.0, 0.0], [0.0; 3]))),
        ),
        (
            "cylinder",
            Shape::Cylinder(Cylinder::new(placed(
                [1.0, 2.0, 1.0],
                [20.0, 0.0, 10.0],
                [0.0, -1.0, 0.0],
            ))),
        ),
        (
            "open_cylinder",
            Shape::Cylinder(Cylinder::open(placed(
                [1.0, 2.0, 1.0],
                [20.0, 0.0, 10.0],
                [0.0, -1.0, 0.0],
            ))),
        ),
        (
            "cone",
            Shape::Cone(Cone::new(placed(
                [1.0, 2.0, 1.0],
                [20.0, 0.0, 10.0],
                [0.0, -1.0, 0.0],
            ))),
        ),
        (
            "rectangle",
            Shape::Rectangle(Rectangle::new(placed(
                [1.0; 3],
                [30.0, 10.0, 0.0],
                [0.0; 3],
            ))),
        ),
        (
            "disk",
            Shape::Disk(Disk::new(placed([1.0; 3], [30.0, 10.0, 0.0], [0.0; 3]))),
        ),
        (
            "mesh_1k",
            Shape::Mesh(Mesh::new(p, Some(n), i, &Transform::IDENTITY).unwrap()),
        ),
    ]
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
}

fn bench_shapes(c: &mut Criterion) {
    let rays = aimed_rays(Vec3::ZERO, 1.0, 1);
    let mut group = c.benchmark_group("intersect");
    group.throughput(Throughput::Elements(rays.len() as u64));
    for (name, shape) in shapes() {
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut hits = 0u32;
                for ray in &rays {
                    hits += u32::from(black_box(&shape).intersect(ray, f32::INFINITY).is_some());
                }
                hits
            })
        });
    }
    group.finish();
}

fn object(shape: Shape) -> Object {
    Object::new(shape, 0)
}

fn bench_scene(c: &mut Criterion) {
    // 1000 spheres scattered in a 20-unit cube.
    let objects: Vec<Object> = (0..1000)
        .map(|i| {
            let mut rng = Rng::for_item(2, 0, i);
            let center = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 20.0
                - Vec3::splat(10.0);
            object(Shape::Sphere(Sphere::new(
                center,
                0.2 + 0.5 * rng.next_f32(),
            )))
        })
        .collect();
    let bvh = ObjectBvh::build(&objects);
    let rays = primary_rays(Vec3::new(0.0, 0.0, 40.0), Vec3::ZERO, 128, 128);
    let mut group = c.benchmark_group("scene_1000_spheres");
    group.throughput(Throughput::Elements(rays.len() as u64));
    group.bench_function("bvh", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|r| bvh.intersect(&objects, r, f32::INFINITY).is_some())
                .count()
        })
    });
    group.bench_function("linear", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|r| {
                    let mut t_max = f32::INFINITY;
                    let mut any = false;
                    for o in &objects {
                        if let Some(h) = o.shape.intersect(r, t_max) {
                            t_max = h.t;
                            any = true;
                        }
                    }
                    any
                })
                .count()
        })
    });
    group.bench_function("build", |b| {
        b.iter(|| ObjectBvh::build(black_box(&objects)))
    });
    group.finish();
}

fn bench_big_mesh(c: &mut Criterion) {
    let (p, n, i) = uv_sphere(500, 1000);
    let start = Instant::now();
    let mesh = Mesh::new(p, Some(n), i, &Transform::IDENTITY).unwrap();
    println!(
        "mesh_1m: {} triangles, {} nodes, built in {:.2} s (on the rayon pool)",
        mesh.triangle_count(),
        mesh.bvh_node_count(),
        start.elapsed().as_secs_f64()
    );
    let rays = primary_rays(Vec3::new(0.3, 0.5, 4.0), Vec3::ZERO, 256, 256);
    let mut group = c.benchmark_group("mesh_1m");
    group.throughput(Throughput::Elements(rays.len() as u64));
    group.bench_function("primary", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|r| mesh.intersect(r, f32::INFINITY).is_some())
                .count()
        })
    });
    group.bench_function("shadow", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|r| mesh.occluded(r, f32::INFINITY))
                .count()
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench_shapes, bench_scene, bench_big_mesh
}
criterion_main!(benches);
