//! Every integration test of caustic, in one test binary.
//!
//! Each file `tests/NAME.rs` is a module here, so that `cargo test --release` compiles and
//! links (with the release profile's link-time optimisation) one test binary rather than one a
//! file — 26 of them took most of the test build's time. Run one file's tests with
//! `cargo test --release --test integration NAME::` (ignored ones with `-- --ignored`).
//! A new file under `tests/` must be declared below; `every_test_file_is_a_module` checks it.

mod common;
mod support;

mod architecture;
mod bit_identical;
mod bsdf_mitsuba;
mod bsdf_validation;
mod cli_errors;
mod convergence;
mod docs;
mod furnace;
mod fuzz_corpus;
mod illumination_map;
mod lights;
mod media;
mod merge_scaling;
mod mesh_attributes;
mod mitsuba_bsdf;
mod mitsuba_legacy;
mod mitsuba_scenes;
mod mitsuba_xml;
mod passes;
mod pbrt;
mod photon_physics;
mod plugin_properties;
mod progressive;
mod random_scenes;
mod reference_textures;
mod reference_uv;
mod reliability;
mod render;
mod scene_errors;
mod scene_format;
mod spectral;
mod spectral_vcm;
mod tev;
mod toml_materials;
mod until;
mod validation;
mod vcm;
mod volumetric_caustic;

/// A file under `tests/` that is not declared here would never run: fail instead.
#[test]
fn every_test_file_is_a_module() {
    let this = include_str!("integration.rs");
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let Some(name) = path.file_stem().and_then(|s| s.to_str()) else {
            continue;
        };
        if path.extension().is_some_and(|e| e == "rs") && name != "integration" {
            assert!(
                this.lines().any(|l| l == format!("mod {name};")),
                "tests/{name}.rs is not declared in tests/integration.rs"
            );
        }
    }
}
