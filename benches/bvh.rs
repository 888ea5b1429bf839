//! A mesh's BVH against a maintained crate's, at the sizes scenes ship: 1 M and 5 M triangles.
//!
//!     cargo bench --bench bvh [-- --sizes 1,5 --runs 7 --builds 3 --width 512]
//!
//! The mesh is a displaced torus, finely tessellated, its vertices jittered like a scan's: a
//! surface of triangles of every orientation and of varied size and shape, self-occluding, seen
//! by a camera from above. Both trees are built over the very same triangles: ours by
//! [`Mesh::new`] (binned SAH, four-wide nodes — what a scene pays to load a mesh: validation, the
//! tree, triangles stored in tree order), obvhs's by its documented path,
//! `build_cwbvh_from_tris` with `BvhBuildParams::medium_build()` (PLOC, reinsertion, compressed
//! eight-wide nodes) followed by the reordering of the triangles its examples do. Builds run on
//! the rayon pool (two threads here, as in a render; wall-clock time) and on a pool of one
//! thread (that thread's time on a CPU).
//!
//! Then the same rays go to both, on one thread: a pinhole camera's primary rays (closest hit),
//! and from each primary hit a shadow ray towards a point light (any hit, up to the light). Each
//! uses its own triangle test: ours the watertight one (Woop et al. 2013) with its tie rules,
//! obvhs's its Möller–Trumbore. Before anything is timed the answers are compared, ray by ray:
//! the same rays hit, at distances equal to 1e-4 relative, and the same shadow rays are blocked.
//! Möller–Trumbore is not watertight, so a few rays through a shared edge differ; each of those
//! must pass within rounding of the disputed triangle's edge (in f64), and obvhs's tree must
//! answer it as its triangle test does on every triangle in turn. Any other disagreement stops
//! the benchmark.
//!
//! Figures are medians over `--runs` rounds, ours and the crate's interleaved within each round
//! (the order swapped every round) so that both see the same load; the traversal rates are
//! per second on a CPU (the thread's own time, from `/proc/thread-self/schedstat`, which other
//! processes do not add to) with the wall-clock rate beside them. Memory is the tree's (nodes and
//! index permutation) and the triangles' as each traverses them.

use caustic::geometry::shape::Mesh;
use caustic::geometry::{Ray, Transform, Vec3};
use glam_obvhs::Vec3A;
use obvhs::BvhBuildParams;
use obvhs::cwbvh::CwBvh;
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::ray::{Ray as ObvhsRay, RayHit};
use obvhs::triangle::Triangle;
use std::f32::consts::TAU;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Relative agreement asked of the two trees' hit distances. Both find the same crossing of the
/// same surface; they differ only by their triangle tests' rounding (a few ulps, more at grazing
/// incidence), while the wrong triangle of this mesh is at least ~1e-3 of the distance away.
const DISTANCE_AGREEMENT: f32 = 1e-4;

/// Where the point light of the shadow rays sits.
const LIGHT: Vec3 = Vec3::new(2.0, 4.0, 1.5);

struct Args {
    /// Mesh sizes, in millions of triangles.
    sizes: Vec<u32>,
    /// Traversal rounds.
    runs: usize,
    /// Builds of each tree per pool.
    builds: usize,
    /// The camera's width and height in pixels.
    width: u32,
}

fn args() -> Args {
    let mut out = Args {
        sizes: vec![1, 5],
        runs: 7,
        builds: 3,
        width: 512,
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        let mut value = || it.next().expect("a value after the option");
        match arg.as_str() {
            "--sizes" => {
                out.sizes = value()
                    .split(',')
                    .map(|s| s.parse().expect("sizes are integers (millions)"))
                    .collect()
            }
            "--runs" => out.runs = value().parse().expect("runs is an integer"),
            "--builds" => out.builds = value().parse().expect("builds is an integer"),
            "--width" => out.width = value().parse().expect("width is an integer"),
            // cargo bench passes --bench.
            _ => {}
        }
    }
    out
}

/// A hash of two integers to [0, 1): the scan-like jitter, the same on every run.
fn noise(a: u32, b: u32) -> f32 {
    let mut h = a.wrapping_mul(0x9E37_79B9) ^ b.wrapping_mul(0x85EB_CA6B);
    h ^= h >> 15;
    h = h.wrapping_mul(0x2C1B_3C6D);
    h ^= h >> 12;
    h = h.wrapping_mul(0x297A_2D39);
    h ^= h >> 15;
    (h >> 8) as f32 / (1u32 << 24) as f32
}

/// A torus (radii 1 and 0.35 around the y axis) of `around × across` quads, two triangles each,
/// displaced along its normal by three octaves of waves and jittered in all three directions by
/// a fraction of a quad, so that no two triangles are alike. Returns positions and triangles.
fn displaced_torus(around: u32, across: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let (major, minor) = (1.0f32, 0.35f32);
    let quad = TAU * major / around as f32;
    let mut positions = Vec::with_capacity((around * across) as usize);
    for i in 0..around {
        let u = TAU * i as f32 / around as f32;
        for j in 0..across {
            let v = TAU * j as f32 / across as f32;
            let bump = 0.03 * (7.0 * u + 3.0 * v).sin() * (5.0 * v - 2.0 * u).cos()
                + 0.012 * (23.0 * u).sin() * (31.0 * v).sin()
                + 0.004 * (61.0 * u + 47.0 * v).sin();
            let r = minor + bump;
            let normal = Vec3::new(v.cos() * u.cos(), v.sin(), v.cos() * u.sin());
            let centre = Vec3::new(major * u.cos(), 0.0, major * u.sin());
            let jitter = Vec3::new(noise(i, j), noise(j, i), noise(i ^ 0x5555, j)) - 0.5;
            positions.push(centre + normal * r + jitter * (0.3 * quad));
        }
    }
    let mut indices = Vec::with_capacity(2 * (around * across) as usize);
    for i in 0..around {
        for j in 0..across {
            let at = |i: u32, j: u32| (i % around) * across + j % across;
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            // Alternate the diagonal, as a scan's triangulation does not keep one.
            if noise(i, j + 7) < 0.5 {
                indices.extend([[a, d, c], [a, c, b]]);
            } else {
                indices.extend([[a, d, b], [b, d, c]]);
            }
        }
    }
    (positions, indices)
}

/// A `size × size` grid of pinhole-camera rays looking down at the torus, 40° field of view.
fn primary_rays(size: u32) -> Vec<Ray> {
    let eye = Vec3::new(0.4, 1.9, 2.3);
    let forward = (Vec3::new(0.0, -0.1, 0.0) - eye).normalize();
    let right = forward.cross(Vec3::Y).normalize();
    let up = right.cross(forward);
    let half = (20f32).to_radians().tan();
    let mut rays = Vec::with_capacity((size * size) as usize);
    for y in 0..size {
        for x in 0..size {
            let sx = (2.0 * (x as f32 + 0.5) / size as f32 - 1.0) * half;
            let sy = (1.0 - 2.0 * (y as f32 + 0.5) / size as f32) * half;
            rays.push(Ray::new(eye, (forward + right * sx + up * sy).normalize()));
        }
    }
    rays
}

/// For each primary ray that hits `mesh`, a ray from just off the hit point (on the side the
/// ray came from) towards [`LIGHT`], with its distance.
fn shadow_rays(mesh: &Mesh, primary: &[Ray]) -> Vec<(Ray, f32)> {
    primary
        .iter()
        .filter_map(|ray| {
            let hit = mesh.intersect(ray, f32::INFINITY)?;
            let side = if hit.normal.dot(ray.dir) < 0.0 {
                hit.normal
            } else {
                -hit.normal
            };
            let origin = hit.point + side * 1e-4;
            let to_light = LIGHT - origin;
            let distance = to_light.length();
            Some((Ray::new(origin, to_light / distance), distance))
        })
        .collect()
}

fn vec3a(v: Vec3) -> Vec3A {
    Vec3A::new(v.x, v.y, v.z)
}

/// The crate's tree and its triangles in the tree's order, as its examples use them.
struct Obvhs {
    bvh: CwBvh,
    triangles: Vec<Triangle>,
}

impl Obvhs {
    fn build(positions: &[Vec3], indices: &[[u32; 3]]) -> Self {
        let input: Vec<Triangle> = indices
            .iter()
            .map(|t| {
                let [v0, v1, v2] = t.map(|i| vec3a(positions[i as usize]));
                Triangle { v0, v1, v2 }
            })
            .collect();
        let bvh = build_cwbvh_from_tris(
            &input,
            BvhBuildParams::medium_build(),
            &mut Duration::default(),
        );
        let triangles = bvh
            .primitive_indices
            .iter()
            .map(|&i| input[i as usize])
            .collect();
        Self { bvh, triangles }
    }

    /// The nearest hit's distance and the input index of its triangle.
    fn intersect(&self, ray: &Ray, t_max: f32) -> Option<(f32, u32)> {
        let ray = ObvhsRay::new(vec3a(ray.origin), vec3a(ray.dir), 0.0, t_max);
        let mut hit = RayHit::none();
        self.bvh
            .ray_traverse(ray, &mut hit, |r, i| self.triangles[i].intersect(r))
            .then(|| (hit.t, self.bvh.primitive_indices[hit.primitive_id as usize]))
    }

    fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        let ray = ObvhsRay::new(vec3a(ray.origin), vec3a(ray.dir), 0.0, t_max);
        !self
            .bvh
            .ray_traverse_miss(ray, |r, i| self.triangles[i].intersect(r))
    }

    /// Bytes of the tree (nodes and index permutation) and of the triangles it traverses.
    fn memory(&self) -> (usize, usize) {
        (
            self.bvh.nodes.len() * size_of::<obvhs::cwbvh::node::CwBvhNode>()
                + self.bvh.primitive_indices.len() * 4,
            self.triangles.len() * size_of::<Triangle>(),
        )
    }
}

/// Bytes of our tree (four-wide nodes of 128 bytes and the index permutation) and of the
/// triangles' corners it traverses (packed: nine floats a triangle).
fn our_memory(mesh: &Mesh) -> (usize, usize) {
    let n = mesh.triangle_count();
    (
        mesh.bvh_node_count() * 128 + n * 4,
        n * size_of::<[[f32; 3]; 3]>(),
    )
}

/// Nanoseconds the calling thread has run on a CPU (the first field of Linux's
/// `/proc/thread-self/schedstat`), or `None` where that is not available.
fn thread_cpu_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

/// Wall-clock and on-CPU seconds of `f` on the calling thread, and its result.
fn timed<T>(f: impl FnOnce() -> T) -> (T, f64, Option<f64>) {
    let (start, cpu) = (Instant::now(), thread_cpu_ns());
    let out = f();
    let wall = start.elapsed().as_secs_f64();
    let cpu = cpu.zip(thread_cpu_ns()).map(|(a, b)| (b - a) as f64 / 1e9);
    (out, wall, cpu)
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        xs[n / 2]
    } else {
        0.5 * (xs[n / 2 - 1] + xs[n / 2])
    }
}

/// The nearest hit of every triangle in turn by obvhs's triangle test: which of the two
/// answers is the tree's fault, which the triangle test's.
fn brute_force(crate_bvh: &Obvhs, ray: &Ray, t_max: f32) -> Option<(f32, usize)> {
    let r = ObvhsRay::new(vec3a(ray.origin), vec3a(ray.dir), 0.0, t_max);
    crate_bvh
        .triangles
        .iter()
        .enumerate()
        .map(|(i, tri)| (tri.intersect(&r), i))
        .filter(|(t, _)| t.is_finite())
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

/// The crossing of `ray` with the triangle `corners`, in f64: its distance, and how far
/// outside the triangle it lies (negative inside) measured in units of the rounding of an f32
/// triangle test — the coordinates' magnitude times epsilon, over the cosine of incidence
/// (a grazing ray's crossing slides along the plane). For judging which of two disagreeing
/// answers is right.
fn exact_crossing(corners: [Vec3; 3], ray: &Ray) -> (f64, f64) {
    let v = |p: Vec3| [p.x as f64, p.y as f64, p.z as f64];
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let len = |a: [f64; 3]| dot(a, a).sqrt();
    let [p0, p1, p2] = corners.map(v);
    let (o, d) = (v(ray.origin), v(ray.dir));
    let (e1, e2) = (sub(p1, p0), sub(p2, p0));
    let p = cross(d, e2);
    let det = dot(e1, p);
    let s = sub(o, p0);
    let u = dot(s, p) / det;
    let q = cross(s, e1);
    let w = dot(d, q) / det;
    let t = dot(e2, q) / det;
    // Each weight times the height over its opposite edge is the distance to that edge.
    let twice_area = len(cross(e1, e2));
    let outside = [
        -(1.0 - u - w) * twice_area / len(sub(p2, p1)),
        -u * twice_area / len(e2),
        -w * twice_area / len(e1),
    ]
    .into_iter()
    .fold(f64::NEG_INFINITY, f64::max);
    let cos = (det / twice_area).abs().max(1e-3);
    let scale = corners
        .iter()
        .chain([&ray.origin])
        .map(|c| c.abs().max_element() as f64)
        .fold(t.abs(), f64::max);
    (t, outside * cos / (scale * f32::EPSILON as f64))
}

/// How near an edge, in units of a triangle test's rounding (see [`exact_crossing`]), a ray
/// must pass for the two tests to answer it differently by their rounding alone. A hit or a
/// miss wrong by more is a real error.
const EDGE: f64 = 16.0;

/// What the two trees answered.
struct Agreement {
    /// Primary rays hitting, by ours and by obvhs.
    hits: [usize; 2],
    /// Shadow rays blocked, by ours and by obvhs.
    blocked: [usize; 2],
    /// Primary hits of both on the same triangle (the others are ties at a shared edge).
    same_triangle: usize,
    /// Rays the two answer differently because they pass within [`EDGE`] roundings of the edge
    /// of the triangle in dispute: primary, shadow.
    at_edges: [usize; 2],
}

/// Two answers to one ray and the triangle they disagree on (the nearer one claimed).
struct Claims {
    ours: Option<f32>,
    theirs: Option<f32>,
    disputed: [u32; 3],
}

/// Checks that the two trees answer every ray alike: the same rays hit, at the same distance
/// (to [`DISTANCE_AGREEMENT`]), and the same shadow rays are blocked. Where they differ, obvhs's
/// tree must answer what its triangle test gives on every triangle in turn (its tree is not at
/// fault), and the triangle in dispute must be met within [`EDGE`] roundings of an edge, in f64:
/// then one triangle test's rounding let the ray through a shared edge (Möller–Trumbore is not
/// watertight), and the ray is counted. Any other disagreement stops the benchmark.
fn check_agreement(
    mesh: &Mesh,
    crate_bvh: &Obvhs,
    positions: &[Vec3],
    indices: &[[u32; 3]],
    primary: &[Ray],
    shadow: &[(Ray, f32)],
) -> Agreement {
    let corners = |t: [u32; 3]| t.map(|i| positions[i as usize]);
    let mut out = Agreement {
        hits: [0; 2],
        blocked: [0; 2],
        same_triangle: 0,
        at_edges: [0; 2],
    };
    // The disputed triangle, met within EDGE roundings of an edge; and obvhs's tree consistent
    // with its triangle test.
    let settle = |k: usize, what: &str, ray: &Ray, t_max: f32, claims: Claims| {
        let (t, outside) = exact_crossing(corners(claims.disputed), ray);
        let every = brute_force(crate_bvh, ray, t_max).map(|h| h.0);
        assert!(
            outside.abs() <= EDGE && t > 0.0 && t < t_max as f64,
            "{what} ray {k}: ours answers {:?}, obvhs {:?} (its triangle test on every \
             triangle: {every:?}); the nearer claimed triangle is met at t = {t}, {outside:.1} \
             roundings outside it (negative: inside), not at an edge",
            claims.ours,
            claims.theirs,
        );
        assert_eq!(
            every, claims.theirs,
            "{what} ray {k}: obvhs's tree answers otherwise than its triangle test on every \
             triangle"
        );
    };
    for (k, ray) in primary.iter().enumerate() {
        let ours = mesh.intersect(ray, f32::INFINITY);
        let theirs = crate_bvh.intersect(ray, f32::INFINITY);
        out.hits[0] += usize::from(ours.is_some());
        out.hits[1] += usize::from(theirs.is_some());
        let our_triangle = ours.as_ref().map(|h| mesh.indices()[h.prim.index as usize]);
        let their_triangle = theirs.map(|(_, i)| indices[i as usize]);
        match (&ours, theirs) {
            (None, None) => continue,
            (Some(a), Some((t, _))) if (a.t - t).abs() <= DISTANCE_AGREEMENT * a.t => {
                out.same_triangle += usize::from(our_triangle == their_triangle);
                continue;
            }
            _ => {}
        }
        // The nearer of the two claimed hits is the one in dispute.
        let ours_nearer = match (&ours, theirs) {
            (Some(a), Some((t, _))) => a.t < t,
            (a, _) => a.is_some(),
        };
        let disputed = if ours_nearer {
            our_triangle
        } else {
            their_triangle
        };
        let claims = Claims {
            ours: ours.map(|h| h.t),
            theirs: theirs.map(|h| h.0),
            disputed: disputed.unwrap(),
        };
        settle(k, "primary", ray, f32::INFINITY, claims);
        out.at_edges[0] += 1;
    }
    for (k, (ray, t_max)) in shadow.iter().enumerate() {
        let ours = mesh.occluded(ray, *t_max);
        let theirs = crate_bvh.occluded(ray, *t_max);
        out.blocked[0] += usize::from(ours);
        out.blocked[1] += usize::from(theirs);
        if ours == theirs {
            continue;
        }
        let every = brute_force(crate_bvh, ray, *t_max);
        let disputed = if ours {
            let hit = mesh.intersect(ray, *t_max).expect("a blocked ray hits");
            mesh.indices()[hit.prim.index as usize]
        } else {
            let i = every.expect("obvhs found a blocker").1;
            indices[crate_bvh.bvh.primitive_indices[i] as usize]
        };
        let claims = Claims {
            ours: ours.then_some(0.0),
            theirs: every.map(|h| h.0),
            disputed,
        };
        settle(k, "shadow", ray, *t_max, claims);
        out.at_edges[1] += 1;
    }
    out
}

fn main() {
    let args = args();
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "bvh bench: {} rounds, {} builds, {}² primary rays; load average {}",
        args.runs,
        args.builds,
        args.width,
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    );
    let single = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    let primary = primary_rays(args.width);
    let mut table = Vec::new();
    for &millions in &args.sizes {
        // 2 × around × across triangles, exactly the millions asked, the quads about square.
        let quads = millions * 500_000;
        let ideal = 500.0 * (millions as f64).sqrt();
        let across = (1..=quads)
            .filter(|d| quads % d == 0)
            .min_by(|a, b| {
                (*a as f64 - ideal)
                    .abs()
                    .total_cmp(&(*b as f64 - ideal).abs())
            })
            .expect("1 divides everything");
        let around = quads / across;
        let (positions, indices) = displaced_torus(around, across);
        println!(
            "\n{} triangles ({around} × {across} quads), {} vertices",
            indices.len(),
            positions.len()
        );

        // Builds, interleaved, on the shared pool and on one thread.
        let (mut ours_build, mut theirs_build) =
            ([Vec::new(), Vec::new()], [Vec::new(), Vec::new()]);
        let build_ours = || {
            Mesh::new(
                positions.clone(),
                None,
                indices.clone(),
                &Transform::IDENTITY,
            )
            .expect("the torus is a valid mesh")
        };
        let build_theirs = || Obvhs::build(&positions, &indices);
        for round in 0..args.builds {
            for (pool, label) in [(0, "2 threads, wall"), (1, "1 thread, on CPU")] {
                let run = |f: &(dyn Fn() -> f64 + Sync)| {
                    if pool == 0 { f() } else { single.install(f) }
                };
                let ours = || drop_timed(build_ours, pool == 1);
                let theirs = || drop_timed(build_theirs, pool == 1);
                let (a, b) = if round % 2 == 0 {
                    let a = run(&ours);
                    (a, run(&theirs))
                } else {
                    let b = run(&theirs);
                    (run(&ours), b)
                };
                println!("  build ({label}): ours {a:.2} s, obvhs {b:.2} s");
                ours_build[pool].push(a);
                theirs_build[pool].push(b);
            }
        }

        let mesh = build_ours();
        let crate_bvh = build_theirs();
        let shadow = shadow_rays(&mesh, &primary);
        let agreement = check_agreement(&mesh, &crate_bvh, &positions, &indices, &primary, &shadow);
        let (hits, blocked) = (agreement.hits, agreement.blocked);
        println!(
            "  agreement: {} primary rays, {} hits by ours and {} by obvhs ({} on the same \
             triangle), {} shadow rays, {} blocked by ours and {} by obvhs; rays the triangle \
             tests answer differently at an edge: {} primary, {} shadow",
            primary.len(),
            hits[0],
            hits[1],
            agreement.same_triangle,
            shadow.len(),
            blocked[0],
            blocked[1],
            agreement.at_edges[0],
            agreement.at_edges[1],
        );
        assert!(
            hits[0] > primary.len() / 4
                && blocked[0] > shadow.len() / 20
                && blocked[0] < shadow.len(),
            "the view must hit the mesh and the shadows must be mixed for the check to mean \
             anything"
        );

        let mut rates: [[Rates; 2]; 2] = Default::default();
        for round in 0..args.runs {
            let tasks: [(usize, usize, &dyn Fn() -> usize); 4] = [
                (0, 0, &|| {
                    primary
                        .iter()
                        .filter(|r| mesh.intersect(r, f32::INFINITY).is_some())
                        .count()
                }),
                (0, 1, &|| {
                    primary
                        .iter()
                        .filter(|r| crate_bvh.intersect(r, f32::INFINITY).is_some())
                        .count()
                }),
                (1, 0, &|| {
                    shadow.iter().filter(|(r, t)| mesh.occluded(r, *t)).count()
                }),
                (1, 1, &|| {
                    shadow
                        .iter()
                        .filter(|(r, t)| crate_bvh.occluded(r, *t))
                        .count()
                }),
            ];
            let order: Vec<usize> = if round % 2 == 0 {
                vec![0, 1, 2, 3]
            } else {
                vec![1, 0, 3, 2]
            };
            for k in order {
                let (kind, who, task) = tasks[k];
                let (count, wall, cpu) = timed(|| black_box(task()));
                let expected = if kind == 0 { hits[who] } else { blocked[who] };
                assert_eq!(count, expected);
                let rays = if kind == 0 {
                    primary.len()
                } else {
                    shadow.len()
                } as f64;
                rates[kind][who].push((rays / wall / 1e6, cpu.map(|c| rays / c / 1e6)));
            }
        }
        let rate = |v: &Rates| {
            let wall = median(v.iter().map(|r| r.0).collect());
            let cpu = v
                .iter()
                .map(|r| r.1)
                .collect::<Option<Vec<f64>>>()
                .map(median);
            (cpu, wall)
        };
        let (ours_mem, theirs_mem) = (our_memory(&mesh), crate_bvh.memory());
        for (who, name, build, mem) in [
            (0, "caustic", &ours_build, ours_mem),
            (1, "obvhs 0.4", &theirs_build, theirs_mem),
        ] {
            table.push(format!(
                "| {millions} M | {name} | {:.2} / {:.2} | {} | {} | {:.0} / {:.0} |",
                median(build[0].clone()),
                median(build[1].clone()),
                show(rate(&rates[0][who])),
                show(rate(&rates[1][who])),
                mem.0 as f64 / 1e6,
                (mem.0 + mem.1) as f64 / 1e6,
            ));
        }
    }
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "\nload average at the end {}\n",
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    );
    println!(
        "| triangles | BVH | build s (2 threads, wall / 1 thread, on CPU) | M primary rays/s, one thread \
         (wall) | M shadow rays/s, one thread (wall) | MB tree / with triangles |"
    );
    println!("|---|---|---|---|---|---|");
    for row in table {
        println!("{row}");
    }
}

/// Millions of rays per second over the rounds: on the wall clock, and on a CPU where known.
type Rates = Vec<(f64, Option<f64>)>;

/// Seconds `build` takes, the result dropped outside the timing: on the wall clock, or with
/// `on_cpu` the calling thread's time on a CPU (where it is available), for a build on a pool
/// of that one thread.
fn drop_timed<T>(build: impl FnOnce() -> T, on_cpu: bool) -> f64 {
    let (out, wall, cpu) = timed(build);
    drop(black_box(out));
    match cpu {
        Some(cpu) if on_cpu => cpu,
        _ => wall,
    }
}

fn show((cpu, wall): (Option<f64>, f64)) -> String {
    match cpu {
        Some(cpu) => format!("{cpu:.2} ({wall:.2})"),
        None => format!("– ({wall:.2})"),
    }
}
