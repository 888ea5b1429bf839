//! The lookup structure of a progressive pass: the fixed-radius query of one pass's caustic
//! photons in the hashed grid (`caustic::photon::grid::PhotonGrid`, what the progressive
//! integrator uses) against the same query on the kd-tree (`PhotonMap::k_nearest_unordered`
//! with an unbounded `k` and the radius as its `max_radius`), build and query.
//!
//! The workload is a real pass's, not a synthetic one: the caustic photons of one pass of the
//! physically based seed scene (`tests/reference/seed_spheres_pbr.xml`, traced by
//! `trace_caustic_pass` with the integrator's own photon count per pass, and four times as
//! many) and of the Cornell box of `bench/peer/cbox_spheres.xml`, queried at the points the
//! camera sees: the first hit of each pixel's centre ray where it lands on a surface that stores
//! photons, in the 16×16-tile order of a camera pass (pixels that see glass or a mirror first
//! are left out). Radii: the integrator's schedule at passes 1, 64 and 1024 (`r_1`, `r_1`/2,
//! `r_1`/3.2 for α = 2/3). Both sides do what the camera pass does with what they find: the
//! Simpson-kernel sum of the powers of the photons within the radius that arrive from the
//! front, so the kd-tree pays for reading its records back as the grid pays for its layout.
//! Two query sets: every visible point (most find nothing: the caustic covers a small part of
//! the image), and the visible points that find at least one photon at `r_1` ("caustic").
//!
//! Everything measured runs on one thread: builds (the grid's is serial; the kd-tree's would
//! use the rayon pool for its encoding and gathering, here a pool of one thread) and queries, so
//! the figures are per core.
//!
//! `cargo bench --bench photon_grid` (about 4 minutes); criterion keeps the medians in
//! `target/criterion/<group>/<grid|kdtree>/new/estimates.json`. Before measuring it prints the
//! workloads: photons, radii, queries and the photons a query finds. BENCHMARKS.md has the
//! figures.

use caustic::geometry::Vec3;
use caustic::integrator::camera_pass::TILE;
use caustic::integrator::progressive::Progressive;
use caustic::photon::Photon;
use caustic::photon::caustic::{emissions, trace_caustic_pass};
use caustic::photon::estimate::simpson_kernel;
use caustic::photon::grid::PhotonGrid;
use caustic::photon::map::{Neighbor, PhotonMap};
use caustic::scene::Scene;
use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

/// Passes whose radius is measured (1-based: pass 1 has the first radius).
const PASSES: [u32; 3] = [1, 64, 1024];

/// One pass's photons and where the camera asks for them.
struct Workload {
    name: String,
    photons: Vec<Photon>,
    segments: Vec<u8>,
    /// The radius at each of [`PASSES`].
    radii: Vec<f32>,
    /// Visible storing points and their geometric normals, in camera-pass order.
    visible: Vec<(Vec3, Vec3)>,
    /// Those of `visible` with a photon within the first radius.
    caustic: Vec<(Vec3, Vec3)>,
}

fn load(path: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    caustic::io::scene::load_scene_with(&path, &caustic::io::scene::LoadOptions::default())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .scene
}

/// The first hits of the pixels' centre rays on surfaces that store photons, tile by tile.
fn visible_points(scene: &Scene) -> Vec<(Vec3, Vec3)> {
    let (w, h) = (scene.camera.width, scene.camera.height);
    let rays = scene.camera.rays();
    let mut out = Vec::new();
    for ty in (0..h).step_by(TILE as usize) {
        for tx in (0..w).step_by(TILE as usize) {
            for y in ty..(ty + TILE).min(h) {
                for x in tx..(tx + TILE).min(w) {
                    let ray = rays.ray(x as f32 + 0.5, y as f32 + 0.5, (0.5, 0.5));
                    if let Some(found) = scene.intersect(&ray, f32::INFINITY)
                        && scene.material_of(found.object).stores_photons()
                    {
                        // The side the camera sees: photons must arrive from it.
                        let n = if ray.dir.dot(found.hit.normal) < 0.0 {
                            found.hit.normal
                        } else {
                            -found.hit.normal
                        };
                        out.push((found.hit.point, n));
                    }
                }
            }
        }
    }
    out
}

fn workload(name: &str, path: &str, photons_factor: u64) -> Workload {
    let scene = load(path);
    let progressive = Progressive::new(&scene);
    let count = progressive.photons_per_pass() * photons_factor;
    // Pass 0's photons (any pass would do: the count and spread are the same every pass).
    let pass = trace_caustic_pass(&scene, &emissions(&scene), 0, count);
    let radii: Vec<f32> = PASSES.iter().map(|&n| progressive.radius(n - 1)).collect();
    let visible = visible_points(&scene);
    let grid = PhotonGrid::build(&pass.photons, &pass.segments, radii[0]);
    let caustic = visible
        .iter()
        .copied()
        .filter(|&(p, _)| {
            let mut any = false;
            grid.for_each_within(p, u32::MAX, |_, _, _| any = true);
            any
        })
        .collect();
    let name = if photons_factor == 1 {
        name.to_string()
    } else {
        format!("{name}_x{photons_factor}")
    };
    println!(
        "workload {name}: {count} photons emitted, {} stored; radii {:?} (passes {PASSES:?}); \
         {} visible points, {} of them in the caustic",
        pass.photons.len(),
        radii,
        visible.len(),
        Vec::len(&caustic),
    );
    Workload {
        name,
        photons: pass.photons,
        segments: pass.segments,
        radii,
        visible,
        caustic,
    }
}

fn workloads() -> Vec<Workload> {
    vec![
        workload("seed", "tests/reference/seed_spheres_pbr.xml", 1),
        workload("seed", "tests/reference/seed_spheres_pbr.xml", 4),
        workload("cbox", "bench/peer/cbox_spheres.xml", 1),
    ]
}

/// The camera pass's use of a grid query: the kernel-weighted power arriving from the front.
fn grid_queries(grid: &PhotonGrid, queries: &[(Vec3, Vec3)]) -> f32 {
    let r2 = grid.radius() * grid.radius();
    let mut sum = 0.0;
    for &(p, n) in queries {
        grid.for_each_within(p, u32::MAX, |direction, power, d2| {
            if direction.dot(n) < 0.0 {
                sum += power.x * simpson_kernel(d2, r2);
            }
        });
    }
    sum
}

/// The same with the kd-tree: every photon within `radius`, then its record read back.
fn tree_queries(
    map: &PhotonMap,
    radius: f32,
    queries: &[(Vec3, Vec3)],
    out: &mut Vec<Neighbor>,
) -> f32 {
    let r2 = radius * radius;
    let mut sum = 0.0;
    for &(p, n) in queries {
        map.k_nearest_unordered(p, usize::MAX, radius, out);
        for found in out.iter() {
            if map.direction(found.index).dot(n) < 0.0 {
                sum += map.power(found.index).x * simpson_kernel(found.distance_squared, r2);
            }
        }
    }
    sum
}

/// Photons found per query, on average, by each structure (they must agree).
fn found_per_query(w: &Workload, radius: f32, queries: &[(Vec3, Vec3)]) -> f64 {
    let grid = PhotonGrid::build(&w.photons, &w.segments, radius);
    let map = PhotonMap::build(w.photons.clone());
    let (mut in_grid, mut in_tree) = (0usize, 0usize);
    let mut out = Vec::new();
    for &(p, _) in queries {
        grid.for_each_within(p, u32::MAX, |_, _, _| in_grid += 1);
        map.k_nearest_unordered(p, usize::MAX, radius, &mut out);
        in_tree += out.len();
    }
    // The grid's test is d² < r², the tree's d² ≤ r²: photons exactly on the sphere may differ.
    let tolerance = 1 + in_tree / 10_000;
    assert!(
        in_grid.abs_diff(in_tree) <= tolerance,
        "{}: the grid found {in_grid} photons, the kd-tree {in_tree}",
        w.name
    );
    in_grid as f64 / queries.len().max(1) as f64
}

fn single_thread() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool")
}

fn bench(c: &mut Criterion) {
    let pool = single_thread();
    {
        let workloads = workloads();
        for w in &workloads {
            for (&pass, &radius) in PASSES.iter().zip(&w.radii) {
                println!(
                    "found {} pass {pass} (r {radius:.4}): {:.2} photons per visible query, {:.2} \
                     per caustic query",
                    w.name,
                    found_per_query(w, radius, &w.visible),
                    found_per_query(w, radius, &w.caustic),
                );
            }
        }
        for w in &workloads {
            let mut group = c.benchmark_group(format!("build_{}", w.name));
            group
                .sample_size(20)
                .warm_up_time(Duration::from_millis(500))
                .measurement_time(Duration::from_secs(2))
                .throughput(Throughput::Elements(w.photons.len() as u64));
            group.bench_function(BenchmarkId::from_parameter("grid"), |b| {
                b.iter(|| PhotonGrid::build(&w.photons, &w.segments, w.radii[0]));
            });
            group.bench_function(BenchmarkId::from_parameter("kdtree"), |b| {
                b.iter_batched(
                    || w.photons.clone(),
                    |photons| pool.install(|| PhotonMap::build(photons)),
                    BatchSize::LargeInput,
                );
            });
            group.finish();

            let map = PhotonMap::build(w.photons.clone());
            for (&pass, &radius) in PASSES.iter().zip(&w.radii) {
                let grid = PhotonGrid::build(&w.photons, &w.segments, radius);
                for (set, queries) in [("visible", &w.visible), ("caustic", &w.caustic)] {
                    let mut group = c.benchmark_group(format!("query_{}_pass{pass}_{set}", w.name));
                    group
                        .sample_size(10)
                        .warm_up_time(Duration::from_millis(500))
                        .measurement_time(Duration::from_secs(2))
                        .throughput(Throughput::Elements(queries.len() as u64));
                    group.bench_function(BenchmarkId::from_parameter("grid"), |b| {
                        b.iter(|| black_box(grid_queries(&grid, queries)));
                    });
                    let mut out = Vec::new();
                    group.bench_function(BenchmarkId::from_parameter("kdtree"), |b| {
                        b.iter(|| black_box(tree_queries(&map, radius, queries, &mut out)));
                    });
                    group.finish();
                }
            }
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
