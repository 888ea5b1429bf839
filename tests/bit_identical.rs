//! Restructuring must not change a single pixel: every shipped scene and every Mitsuba scene
//! the tests carry, under every integrator that reads it, rendered small and short, hashes to
//! the digest recorded in `tests/reference/bit_identical.txt`.
//!
//! The digests were recorded before the house was rebuilt (issue 16); a change that moves code
//! and keeps behaviour keeps them. A change that is meant to alter images (a new technique, a
//! fixed bug) rewrites the file on purpose, with `CAUSTIC_BLESS=1 cargo test --release
//! --test integration bit_identical`, and says in its commit message why the pixels moved.
//!
//! Each render hashes the image's `f32` bits and, for the progressive integrator, every
//! render layer's, so a change in the split into layers shows too. Two threads render every
//! case: passes are deterministic whatever the thread count (tested in `passes`).

use caustic::digest::Digest;
use caustic::film::{LayerKind, LayerPixels};
use caustic::io::scene::{LoadOptions, load_scene_with};
use caustic::render::RenderOptions;
use caustic::scene::Integrator;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const RECORD: &str = "tests/reference/bit_identical.txt";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The scene files of the cases: `(path, integrators)`; an empty list renders the scene's own.
fn cases() -> Vec<(PathBuf, Vec<Integrator>)> {
    let mut cases = Vec::new();
    let all = vec![
        Integrator::Whitted,
        Integrator::PhotonMapping,
        Integrator::Progressive,
        Integrator::Vcm,
    ];
    for dir in ["scenes"] {
        for path in files(&root().join(dir), "toml") {
            cases.push((path, all.clone()));
        }
    }
    for dir in [
        "tests/mitsuba_scenes",
        "tests/reference",
        "tests/reference/lights",
    ] {
        for path in files(&root().join(dir), "xml") {
            cases.push((path, Vec::new()));
        }
    }
    cases
}

fn files(dir: &Path, extension: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == extension))
        .collect();
    files.sort();
    files
}

/// One line per render: `relative/path integrator digest`.
fn record() -> String {
    let mut out = String::new();
    for (path, integrators) in cases() {
        let mut options = LoadOptions::default();
        if path.ends_with("parameters.xml") {
            for d in ["spp=1", "ior=1.5", "light=20"] {
                options.define(d).unwrap();
            }
        }
        let loaded =
            load_scene_with(&path, &options).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let own = vec![loaded.scene.settings.integrator];
        let integrators = if integrators.is_empty() {
            own
        } else {
            integrators
        };
        for integrator in integrators {
            let mut scene = loaded.scene.clone();
            let aspect = scene.camera.height as f32 / scene.camera.width.max(1) as f32;
            scene.camera.width = 40;
            scene.camera.height = ((40.0 * aspect).round() as u32).max(1);
            scene.settings.integrator = integrator;
            scene.settings.photons = 4_000;
            scene.settings.global_photons = 2_000;
            scene.settings.samples_per_pixel = 2;
            scene.settings.photons_per_pass = Some(2_000);
            scene.settings.final_gather_rays = 2;
            let passes = if matches!(integrator, Integrator::Progressive | Integrator::Vcm) {
                scene.settings.layers = LayerKind::ALL.to_vec();
                3
            } else {
                1
            };
            let rendered = RenderOptions::new()
                .passes(passes)
                .threads(2)
                .render(&scene)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let mut digest = Digest::new();
            for p in &rendered.image().pixels {
                for c in p.to_array() {
                    digest.update(&c.to_bits().to_le_bytes());
                }
            }
            for layer in rendered.layers() {
                digest.update(layer.name.as_bytes());
                match &layer.pixels {
                    LayerPixels::Rgb(pixels) => {
                        for p in pixels {
                            for c in p.to_array() {
                                digest.update(&c.to_bits().to_le_bytes());
                            }
                        }
                    }
                    LayerPixels::Y(values) => {
                        for v in values {
                            digest.update(&v.to_bits().to_le_bytes());
                        }
                    }
                }
            }
            let relative = path.strip_prefix(root()).unwrap().display().to_string();
            writeln!(out, "{relative} {} {}", integrator.name(), digest.hex()).unwrap();
        }
    }
    out
}

#[test]
fn every_scene_renders_bit_identical_to_the_record() {
    let now = record();
    let file = root().join(RECORD);
    if std::env::var_os("CAUSTIC_BLESS").is_some() {
        std::fs::write(&file, &now).unwrap();
        return;
    }
    let before = std::fs::read_to_string(&file).expect("the record exists (CAUSTIC_BLESS=1)");
    let changed: Vec<String> = before
        .lines()
        .zip(now.lines())
        .filter(|(a, b)| a != b)
        .map(|(a, b)| format!("  was {a}\n  now {b}"))
        .collect();
    assert_eq!(
        before.lines().count(),
        now.lines().count(),
        "the set of cases changed: rewrite the record with CAUSTIC_BLESS=1\n{now}"
    );
    assert!(
        changed.is_empty(),
        "{} of {} renders changed:\n{}",
        changed.len(),
        now.lines().count(),
        changed.join("\n")
    );
}
