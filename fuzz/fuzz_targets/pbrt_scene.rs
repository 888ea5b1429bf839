//! The pbrt-v4 scene reader on arbitrary bytes (tokens, parameter lists, the graphics state,
//! object instancing), through the same entry point as `caustic render scene.pbrt`. Files it
//! names are looked for in a directory that does not exist.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::path::Path::new("/nonexistent-caustic-fuzz/scene.pbrt");
    let _ = caustic::io::scene::parse_scene_bytes(data.to_vec(), path);
});
