//! Photon-map benchmarks: build time and k-nearest lookup throughput of both backends (our
//! implicit kd-tree and `kiddo`), on photons shaped like a photon pass's.
//!
//! Workloads ([`Workload`]): photons on a plane (nearly flat, a Gaussian caustic spot plus a
//! uniform disc) and on a sphere's surface, with query points drawn from the same distribution;
//! 10^5 and 10^6 photons (10^7 too with `CAUSTIC_BENCH_10M=1`, slow here); k = 50 and 200 with
//! no radius limit. Lookups run on one thread (per-core throughput); builds use the rayon pool.
//!
//! Before measuring, it prints each backend's memory per photon and allocations per lookup,
//! counted by a global allocator wrapper.
//!
//! `cargo bench --bench photon_map` (a few minutes); criterion keeps the medians in
//! `target/criterion/*/*/new/estimates.json`.

use caustic::photon::map::workload::Workload;
use caustic::photon::map::{Backend, Neighbor, PhotonMap};
use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::alloc::{GlobalAlloc, Layout, System};
use std::hint::black_box;
use std::sync::atomic::{AtomicIsize, AtomicUsize, Ordering::Relaxed};
use std::time::Duration;

/// The system allocator, counting allocations and live bytes.
struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
static LIVE_BYTES: AtomicIsize = AtomicIsize::new(0);

// SAFETY: forwards every call to `System` unchanged; the counters are only statistics.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Relaxed);
        LIVE_BYTES.fetch_add(layout.size() as isize, Relaxed);
        // SAFETY: the caller's contract for `alloc` is `System::alloc`'s.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Relaxed);
        LIVE_BYTES.fetch_add(layout.size() as isize, Relaxed);
        // SAFETY: as for `alloc`.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE_BYTES.fetch_sub(layout.size() as isize, Relaxed);
        // SAFETY: `ptr` came from `System` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Relaxed);
        LIVE_BYTES.fetch_add(new_size as isize - layout.size() as isize, Relaxed);
        // SAFETY: as for `dealloc` and `alloc`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const BACKENDS: [(Backend, &str); 2] = [(Backend::Implicit, "implicit"), (Backend::Kiddo, "kiddo")];
const WORKLOADS: [Workload; 2] = [Workload::PlaneCaustic, Workload::Sphere];
const KS: [usize; 2] = [50, 200];
/// Distinct query points per workload; one iteration runs them all.
const QUERIES: usize = 1_000;

/// Photon counts: 10^5 and 10^6, and 10^7 when `CAUSTIC_BENCH_10M` is set.
fn sizes() -> Vec<usize> {
    let mut sizes = vec![100_000, 1_000_000];
    if std::env::var_os("CAUSTIC_BENCH_10M").is_some() {
        sizes.push(10_000_000);
    }
    sizes
}

/// "1e5", "1e6"...
fn size_name(n: usize) -> String {
    format!("1e{}", n.ilog10())
}

/// Runs every query once, unordered (the lookup density estimates make; `kiddo` sorts
/// anyway); returns a checksum so the work is not optimised away.
fn run_queries(
    map: &PhotonMap,
    queries: &[caustic::geometry::Vec3],
    k: usize,
    out: &mut Vec<Neighbor>,
) -> f32 {
    let mut sum = 0.0;
    for &q in queries {
        map.k_nearest_unordered(q, k, f32::INFINITY, out);
        sum += out.len() as f32;
    }
    sum
}

/// Memory per photon and allocations per lookup of each backend, printed once.
fn report_memory() {
    let n = 1_000_000;
    for workload in WORKLOADS {
        let photons = workload.photons(n, 1);
        let queries = workload.queries(QUERIES, 2);
        for (backend, name) in BACKENDS {
            let input = photons.clone();
            let input_bytes = (input.capacity() * size_of::<caustic::photon::Photon>()) as isize;
            let before = LIVE_BYTES.load(Relaxed);
            let map = PhotonMap::build_with(input, backend);
            // The build consumes (frees) its input: what is live beyond the rest is the map.
            let map_bytes = LIVE_BYTES.load(Relaxed) + input_bytes - before;
            let mut out = Vec::with_capacity(200);
            let allocations = ALLOCATIONS.load(Relaxed);
            black_box(run_queries(&map, &queries, 50, &mut out));
            let per_lookup = (ALLOCATIONS.load(Relaxed) - allocations) as f64 / QUERIES as f64;
            println!(
                "memory {} 1e6 {name}: map {:.2} bytes/photon in all (records, positions, \
                 tree), {per_lookup:.2} allocations/lookup",
                workload.name(),
                map_bytes as f64 / n as f64,
            );
        }
    }
}

fn bench_build(c: &mut Criterion) {
    report_memory();
    for workload in WORKLOADS {
        for n in sizes() {
            let photons = workload.photons(n, 1);
            let mut group =
                c.benchmark_group(format!("build_{}_{}", workload.name(), size_name(n)));
            group
                .sample_size(10)
                .warm_up_time(Duration::from_secs(1))
                .measurement_time(Duration::from_secs(if n > 100_000 { 8 } else { 3 }))
                .throughput(Throughput::Elements(n as u64));
            for (backend, name) in BACKENDS {
                group.bench_function(BenchmarkId::from_parameter(name), |b| {
                    b.iter_batched(
                        || photons.clone(),
                        |p| PhotonMap::build_with(p, backend),
                        BatchSize::LargeInput,
                    );
                });
            }
            group.finish();
        }
    }
}

fn bench_k_nearest(c: &mut Criterion) {
    for workload in WORKLOADS {
        // In a camera pass neighbouring pixels ask for neighbouring points: the coherent order.
        let queries = workload.coherent_queries(QUERIES, 2);
        for n in sizes() {
            let photons = workload.photons(n, 1);
            let maps: Vec<_> = BACKENDS
                .iter()
                .map(|&(backend, name)| (name, PhotonMap::build_with(photons.clone(), backend)))
                .collect();
            for k in KS {
                let mut group = c.benchmark_group(format!(
                    "k_nearest_{}_{}_k{k}",
                    workload.name(),
                    size_name(n)
                ));
                group
                    .sample_size(10)
                    .warm_up_time(Duration::from_secs(1))
                    .measurement_time(Duration::from_secs(3))
                    .throughput(Throughput::Elements(QUERIES as u64));
                for (name, map) in &maps {
                    let mut out = Vec::with_capacity(k);
                    group.bench_function(BenchmarkId::from_parameter(name), |b| {
                        b.iter(|| run_queries(map, &queries, k, &mut out));
                    });
                }
                group.finish();
            }
        }
    }
}

criterion_group!(benches, bench_build, bench_k_nearest);
criterion_main!(benches);
