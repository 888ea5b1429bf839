//! The illumination map and the kd-tree must agree on how much caustic energy lands where.

use caustic::geometry::Vec3;
use caustic::geometry::shape::Shape;
use caustic::integrator::photon_maps::build_illumination_maps;
use caustic::io::scene::load_scene;
use caustic::photon::estimate::irradiance;
use caustic::photon::map::PhotonMap;
use caustic::photon::trace::trace_photons;
use std::path::Path;

/// Integrates the caustic irradiance over a square of the floor around the glass sphere's
/// caustic, once from the kd-tree, once from the illumination map, and compares both with the
/// energy of the photons that landed in the square.
///
/// The kd-tree is queried with a fixed radius (k larger than any disc holds), which spreads
/// each photon's energy over exactly one disc and so conserves energy, like the map's
/// bilinear splat. The seed's k-nearest estimate does not: just outside a bright spot the
/// gather radius grows with the distance d to the spot and the estimate falls off as
/// k / (π d²), a tail whose integral adds energy (here about 14 % over this square).
#[test]
fn kd_tree_and_illumination_map_give_the_same_caustic_energy_over_a_region() {
    let mut scene = load_scene(Path::new("scenes/seed-spheres.toml")).unwrap();
    scene.settings.photons = 2_000_000;
    let floor = scene
        .objects
        .iter()
        .position(|o| matches!(o.shape, Shape::Plane(_)) && o.map_scale.is_some())
        .expect("the seed scene's floor has an illumination map");
    let pass = trace_photons(&scene, scene.settings.photons, &|_| {});
    let maps = build_illumination_maps(
        &scene,
        pass.photons
            .iter()
            .copied()
            .zip(pass.objects.iter().copied()),
    );
    let map = maps[floor].as_ref().unwrap();

    // The square (x, z) in [-6, 10] × [-9, 7] on the floor y = -5 holds the caustic and its
    // blurred edges, with only a little of the red sphere's reflection inside.
    let (x0, x1, z0, z1) = (-6.0f32, 10.0f32, -9.0f32, 7.0f32);
    let inside = |p: Vec3| p.x >= x0 && p.x < x1 && p.z >= z0 && p.z < z1;
    let landed: f64 = pass
        .photons
        .iter()
        .zip(&pass.objects)
        .filter(|(p, o)| **o as usize == floor && inside(p.position))
        .map(|(p, _)| (p.power.x * (-p.direction.y)) as f64)
        .sum();

    let photons = PhotonMap::build(pass.photons.clone());
    let mut scratch = Vec::new();
    let step = 0.05f32;
    let (mut from_tree, mut from_map) = (0.0f64, 0.0f64);
    let mut z = z0 + 0.5 * step;
    while z < z1 {
        let mut x = x0 + 0.5 * step;
        while x < x1 {
            let p = Vec3::new(x, -5.0, z);
            let e = irradiance(&photons, p, Vec3::Y, 1 << 20, 0.25, &mut scratch);
            from_tree += (e.x * step * step) as f64;
            from_map += (map.irradiance(p).x * step * step) as f64;
            x += step;
        }
        z += step;
    }
    let tree_error = (from_tree - landed).abs() / landed;
    let map_error = (from_map - landed).abs() / landed;
    let between = (from_tree - from_map).abs() / landed;
    assert!(
        tree_error < 0.01 && map_error < 0.01 && between < 0.01,
        "landed {landed}, kd-tree {from_tree} ({tree_error}), map {from_map} ({map_error})"
    );
}
