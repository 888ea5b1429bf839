//! Both backends against a brute-force search.

use super::implicit::{DEFAULT_BUCKET, MAX_BUCKET};
use super::workload::Workload;
use super::*;
use proptest::prelude::*;
use proptest::sample::Index as AnyIndex;
use std::collections::HashSet;
use std::time::Instant;

const BACKENDS: [Backend; 2] = [Backend::Implicit, Backend::Kiddo];

/// The squared distance the maps compute: `dx·dx + dy·dy + dz·dz` in `f32`, in that order.
fn distance2(a: Vec3, b: Vec3) -> f32 {
    let (dx, dy, dz) = (a.x - b.x, a.y - b.y, a.z - b.z);
    dx * dx + dy * dy + dz * dz
}

fn photon_at(position: Vec3) -> Photon {
    Photon {
        position,
        direction: Vec3::NEG_Y,
        power: Vec3::ONE,
    }
}

/// Checks one query of `map` against a brute-force search over its photons: the distances
/// returned are exactly the `k` smallest within the radius, nearest first; each belongs to the
/// photon whose index comes with it; no photon comes twice; and every photon strictly closer
/// than the farthest returned is returned (so only ties with the farthest may differ).
fn check_query(
    map: &PhotonMap,
    point: Vec3,
    k: usize,
    max_radius: f32,
    out: &mut Vec<Neighbor>,
) -> Result<(), TestCaseError> {
    map.k_nearest(point, k, max_radius, out);
    let photons = stored_photons(map);
    let r2 = max_radius * max_radius;
    let mut all: Vec<f32> = if max_radius >= 0.0 {
        photons
            .iter()
            .map(|p| distance2(p.position, point))
            .filter(|&d| d <= r2)
            .collect()
    } else {
        Vec::new()
    };
    all.sort_unstable_by(f32::total_cmp);
    all.truncate(k);
    let got: Vec<f32> = out.iter().map(|n| n.distance_squared).collect();
    prop_assert_eq!(&got, &all, "distances ({:?})", map.backend());

    let mut seen = HashSet::new();
    for n in out.iter() {
        let photon = photons.get(n.index as usize);
        prop_assert!(photon.is_some(), "index {} out of range", n.index);
        prop_assert_eq!(
            n.distance_squared,
            distance2(photon.unwrap().position, point)
        );
        prop_assert!(seen.insert(n.index), "index {} twice", n.index);
    }
    if let Some(farthest) = out.last() {
        for (i, p) in photons.iter().enumerate() {
            if distance2(p.position, point) < farthest.distance_squared {
                prop_assert!(seen.contains(&(i as u32)), "photon {} missed", i);
            }
        }
    }
    Ok(())
}

/// The map's photons, as stored, in its order.
fn stored_photons(map: &PhotonMap) -> Vec<Photon> {
    (0..map.len() as u32).map(|i| map.photon(i)).collect()
}

/// How generated coordinates in [-1, 1]³ are turned into photon positions.
#[derive(Clone, Copy, Debug)]
enum Layout {
    /// As they are.
    Cube,
    /// On the plane y = 0.25: photons on a surface.
    Plane,
    /// Snapped to a grid of step 0.5: many duplicates and ties.
    Snapped,
    /// Snapped on the plane: duplicates on a surface.
    PlaneSnapped,
    /// Projected onto the unit sphere.
    Sphere,
    /// Shrunk into a box 1e-3 wide: a dense caustic spot.
    Tiny,
}

impl Layout {
    fn place(self, (x, y, z): (f32, f32, f32)) -> Vec3 {
        let snap = |v: f32| (v * 2.0).round() / 2.0;
        match self {
            Self::Cube => Vec3::new(x, y, z),
            Self::Plane => Vec3::new(x, 0.25, z),
            Self::Snapped => Vec3::new(snap(x), snap(y), snap(z)),
            Self::PlaneSnapped => Vec3::new(snap(x), 0.25, snap(z)),
            Self::Sphere => Vec3::new(x, y, z).try_normalize().unwrap_or(Vec3::X),
            Self::Tiny => Vec3::new(x, y, z) * 1e-3,
        }
    }
}

fn layout() -> impl Strategy<Value = Layout> {
    prop_oneof![
        Just(Layout::Cube),
        Just(Layout::Plane),
        Just(Layout::Snapped),
        Just(Layout::PlaneSnapped),
        Just(Layout::Sphere),
        Just(Layout::Tiny),
    ]
}

fn coords() -> impl Strategy<Value = (f32, f32, f32)> {
    (-1f32..1.0, -1f32..1.0, -1f32..1.0)
}

/// A query: anywhere (slightly beyond the data), on the layout's surface, or exactly at a photon.
#[derive(Clone, Copy, Debug)]
enum QuerySpec {
    Free((f32, f32, f32)),
    OnLayout((f32, f32, f32)),
    AtPhoton(AnyIndex),
}

fn query_spec() -> impl Strategy<Value = QuerySpec> {
    prop_oneof![
        coords().prop_map(|(x, y, z)| QuerySpec::Free((1.5 * x, 1.5 * y, 1.5 * z))),
        coords().prop_map(QuerySpec::OnLayout),
        any::<AnyIndex>().prop_map(QuerySpec::AtPhoton),
    ]
}

fn k() -> impl Strategy<Value = usize> {
    prop_oneof![0usize..8, 8usize..80, 0usize..700, Just(usize::MAX)]
}

fn radius() -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(0.0),
        0f32..0.3,
        0f32..3.0,
        Just(f32::INFINITY),
        Just(-1.0),
    ]
}

fn bucket() -> impl Strategy<Value = usize> {
    prop_oneof![Just(DEFAULT_BUCKET), 1usize..5, 5usize..=MAX_BUCKET]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Both backends return what a brute-force search does, on random data of every layout
    /// (including empty maps, k beyond the count, radius 0, duplicates and flat photons), and
    /// the implicit tree does at every bucket size (small buckets make deep trees of few
    /// photons).
    #[test]
    fn k_nearest_matches_brute_force(
        layout in layout(),
        raw in prop::collection::vec(coords(), 0..700),
        bucket in bucket(),
        queries in prop::collection::vec((query_spec(), k(), radius()), 1..8),
    ) {
        let photons: Vec<Photon> = raw.iter().map(|&c| photon_at(layout.place(c))).collect();
        let maps = [
            PhotonMap::build_implicit_or(photons.clone(), Backend::Implicit, bucket),
            PhotonMap::build_with(photons.clone(), Backend::Kiddo),
        ];
        let mut out = Vec::new();
        for map in &maps {
            prop_assert_eq!(map.len(), photons.len());
            for &(spec, k, radius) in &queries {
                let point = match spec {
                    QuerySpec::Free((x, y, z)) => Vec3::new(x, y, z),
                    QuerySpec::OnLayout(c) => layout.place(c),
                    QuerySpec::AtPhoton(i) if !photons.is_empty() => {
                        photons[i.index(photons.len())].position
                    }
                    QuerySpec::AtPhoton(_) => Vec3::ZERO,
                };
                check_query(map, point, k, radius, &mut out)?;
            }
        }
    }
}

/// The implicit tree keeps every photon, each once.
#[test]
fn implicit_build_permutes_the_photons() {
    let photons = Workload::Sphere.photons(5_000, 3);
    let map = PhotonMap::build(photons.clone());
    let key = |p: &Photon| p.position.to_array().map(f32::to_bits);
    let mut before: Vec<_> = photons.iter().map(key).collect();
    let mut after: Vec<_> = stored_photons(&map).iter().map(key).collect();
    before.sort_unstable();
    after.sort_unstable();
    assert_eq!(before, after);
}

#[test]
fn empty_map_finds_nothing() {
    for backend in BACKENDS {
        let map = PhotonMap::build_with(Vec::new(), backend);
        assert!(map.is_empty());
        assert_eq!(map.len(), 0);
        let mut out = vec![Neighbor {
            index: 7,
            distance_squared: 1.0,
        }];
        map.k_nearest(Vec3::ZERO, 50, f32::INFINITY, &mut out);
        assert!(out.is_empty());
    }
}

#[test]
fn degenerate_queries_find_nothing() {
    let photons = Workload::PlaneCaustic.photons(1_000, 1);
    for backend in BACKENDS {
        let map = PhotonMap::build_with(photons.clone(), backend);
        let mut out = Vec::new();
        for (k, radius) in [(0, 1.0), (10, -1.0), (10, f32::NAN)] {
            map.k_nearest(Vec3::ZERO, k, radius, &mut out);
            assert!(out.is_empty(), "{backend:?} k {k} radius {radius}");
        }
    }
}

/// Radius 0 finds exactly the photons at the query point.
#[test]
fn radius_zero_finds_duplicates() {
    let at = Vec3::new(0.5, 0.0, 0.5);
    let mut photons = Workload::PlaneCaustic.photons(2_000, 2);
    for i in 0..5 {
        photons[i * 300].position = at;
    }
    for backend in BACKENDS {
        let map = PhotonMap::build_with(photons.clone(), backend);
        let mut out = Vec::new();
        map.k_nearest(at, 50, 0.0, &mut out);
        assert_eq!(out.len(), 5, "{backend:?}");
        assert!(out.iter().all(|n| n.distance_squared == 0.0));
    }
}

/// Large flat and curved maps at the default bucket size (deep trees, parallel build), against
/// brute force.
#[test]
fn large_maps_match_brute_force() {
    for workload in [Workload::PlaneCaustic, Workload::Sphere] {
        let photons = workload.photons(60_000, 11);
        let queries = workload.queries(100, 12);
        for backend in BACKENDS {
            let map = PhotonMap::build_with(photons.clone(), backend);
            let mut out = Vec::new();
            for &q in &queries {
                for (k, radius) in [(50, f32::INFINITY), (200, 0.02), (1, 1.0)] {
                    check_query(&map, q, k, radius, &mut out).unwrap();
                }
            }
        }
    }
}

/// The implicit tree is the same whatever the number of threads that built it.
#[test]
fn implicit_build_is_deterministic_across_threads() {
    let photons = Workload::PlaneCaustic.photons(200_000, 5);
    let build = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| PhotonMap::build(photons.clone()))
    };
    let (one, four) = (build(1), build(4));
    assert_eq!(stored_photons(&one), stored_photons(&four));
}

/// Lookups reuse `out`: once it has grown to the most candidates any of a set of queries
/// collects, asking them all again never reallocates it (a lookup is deterministic, so each
/// collects what it did the first time).
#[test]
fn implicit_lookup_reuses_the_output_buffer() {
    let map = PhotonMap::build(Workload::PlaneCaustic.photons(50_000, 8));
    let queries = Workload::PlaneCaustic.queries(1_000, 9);
    let mut out = Vec::new();
    for &q in &queries {
        map.k_nearest(q, 50, f32::INFINITY, &mut out);
    }
    let buffer = out.as_ptr();
    for &q in &queries {
        map.k_nearest(q, 50, f32::INFINITY, &mut out);
        assert_eq!(out.len(), 50);
        assert_eq!(out.as_ptr(), buffer);
    }
}

/// Quick comparison of the backends' unordered lookups (the renderer's), printing queries
/// per second: `cargo test --release --lib quick_comparison -- --ignored --nocapture`
/// (`CAUSTIC_QPS_PHOTONS` sets the photon count, 10^6 by default; `CAUSTIC_QPS_BACKEND`
/// = `Implicit` or `Kiddo` runs one, e.g. under `perf stat -e cycles:u`).
#[test]
#[ignore = "timing, not a test: run by hand"]
fn quick_comparison() {
    let n = std::env::var("CAUSTIC_QPS_PHOTONS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    for workload in [Workload::PlaneCaustic, Workload::Sphere] {
        let photons = workload.photons(n, 1);
        let orders = [
            ("random", workload.queries(20_000, 2)),
            ("coherent", workload.coherent_queries(20_000, 2)),
        ];
        let only = std::env::var("CAUSTIC_QPS_BACKEND").ok();
        for backend in BACKENDS {
            if only.as_ref().is_some_and(|b| *b != format!("{backend:?}")) {
                continue;
            }
            let start = Instant::now();
            let map = PhotonMap::build_with(photons.clone(), backend);
            let build = start.elapsed();
            for k in [50, 200] {
                for (order, queries) in &orders {
                    let mut out = Vec::new();
                    let mut checksum = 0.0f64;
                    let start = Instant::now();
                    for &q in queries {
                        map.k_nearest_unordered(q, k, f32::INFINITY, &mut out);
                        checksum += out
                            .iter()
                            .map(|n| f64::from(n.distance_squared))
                            .sum::<f64>();
                    }
                    let qps = queries.len() as f64 / start.elapsed().as_secs_f64();
                    println!(
                        "{:>6} n={n} {backend:?}: build {:.1} ms, k={k}, {order} queries: \
                         {:.3} M queries/s (checksum {checksum:.6})",
                        workload.name(),
                        build.as_secs_f64() * 1e3,
                        qps / 1e6,
                    );
                }
            }
        }
    }
}

/// Fewer photons than leaves (bucket 1, 3 photons: 4 leaves) leaves some subtrees empty.
#[test]
fn implicit_tree_with_empty_leaves() {
    let photons: Vec<Photon> = [Vec3::X, Vec3::Y, Vec3::Z]
        .into_iter()
        .map(photon_at)
        .collect();
    for bucket in [1, 2] {
        let map = PhotonMap::build_implicit_or(photons.clone(), Backend::Implicit, bucket);
        let mut out = Vec::new();
        for q in [Vec3::ZERO, Vec3::X, Vec3::splat(-3.0)] {
            check_query(&map, q, 2, f32::INFINITY, &mut out).unwrap();
            check_query(&map, q, 5, 1.0, &mut out).unwrap();
        }
    }
}

#[test]
fn unordered_lookup_finds_the_same_photons_as_the_sorted_one() {
    let mut rng = crate::sampling::Rng::for_item(3, 4, 5);
    let photons: Vec<Photon> = (0..5000)
        .map(|_| Photon {
            position: Vec3::new(rng.next_f32(), 0.0, rng.next_f32()),
            direction: -Vec3::Y,
            power: crate::color::Rgb::ONE,
        })
        .collect();
    let map = PhotonMap::build(photons);
    let (mut sorted, mut unordered) = (Vec::new(), Vec::new());
    for _ in 0..200 {
        let q = Vec3::new(rng.next_f32(), 0.0, rng.next_f32());
        map.k_nearest(q, 50, 0.2, &mut sorted);
        map.k_nearest_unordered(q, 50, 0.2, &mut unordered);
        unordered.sort_by(|a, b| a.distance_squared.total_cmp(&b.distance_squared));
        let d = |v: &[Neighbor]| v.iter().map(|n| n.distance_squared).collect::<Vec<_>>();
        assert_eq!(d(&sorted), d(&unordered));
    }
}

/// 12 bytes of position, 8 of power and direction, and the tree's nodes: Jensen's 20 bytes,
/// plus a fifth of a byte.
#[test]
fn a_stored_photon_costs_twenty_bytes() {
    let map = PhotonMap::build(Workload::PlaneCaustic.photons(100_000, 4));
    let bytes = map.bytes_per_photon().unwrap();
    assert!((20.0..=20.25).contains(&bytes), "{bytes} bytes a photon");
    assert_eq!(
        PhotonMap::build_with(Vec::new(), Backend::Implicit).bytes_per_photon(),
        None
    );
}
