//! Whole-pipeline benchmarks on the shipped seed scene: the photon pass alone, and one whole
//! render (photon pass, tree build, camera pass), kept small so the suite stays quick.

use caustic::io::scene::toml::parse;
use caustic::photon::trace::trace_photons;
use caustic::progress::Progress;
use caustic::render::render;
use caustic::scene::Scene;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::path::Path;
use std::time::Duration;

fn seed_scene() -> Scene {
    let builtin = caustic::scenes::find("seed-spheres").expect("the seed scene is built in");
    parse(builtin.source, Path::new("seed-spheres.toml")).expect("the seed scene parses")
}

fn photon_pass(c: &mut Criterion) {
    let scene = seed_scene();
    let mut group = c.benchmark_group("photon_pass");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5));
    for (name, aiming) in [("aimed", true), ("isotropic", false)] {
        let mut scene = scene.clone();
        scene.settings.photon_aiming = aiming;
        let photons = 200_000;
        group.throughput(Throughput::Elements(photons));
        group.bench_function(format!("seed_spheres_200k_{name}"), |b| {
            b.iter(|| trace_photons(&scene, photons, &|_| {}))
        });
    }
    group.finish();
}

fn whole_render(c: &mut Criterion) {
    let mut scene = seed_scene();
    scene.camera.width = 160;
    scene.camera.height = 120;
    scene.settings.photons = 200_000;
    let mut group = c.benchmark_group("render");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5));
    group.throughput(Throughput::Elements(160 * 120));
    group.bench_function("seed_spheres_160x120_200k", |b| {
        b.iter(|| render(&scene, &Progress::hidden()))
    });
    group.finish();
}

criterion_group!(benches, photon_pass, whole_render);
criterion_main!(benches);
