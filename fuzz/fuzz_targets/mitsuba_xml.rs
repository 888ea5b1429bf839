//! The Mitsuba 3 XML reader on arbitrary bytes (substitutions, references, transforms), through
//! the same entry point as `caustic render scene.xml`. Files it names are looked for in a
//! directory that does not exist.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::path::Path::new("/nonexistent-caustic-fuzz/scene.xml");
    let _ = caustic::io::scene::parse_scene_bytes(data.to_vec(), path);
});
