//! The TOML scene reader on arbitrary bytes. Mesh files a scene names are looked for in a
//! directory that does not exist, so every mesh reference is an error, never a file read.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::path::Path::new("/nonexistent-caustic-fuzz/scene.toml");
    let _ = caustic::io::scene::parse_scene_bytes(data.to_vec(), path);
});
