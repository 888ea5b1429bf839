//! The Wavefront OBJ reader on arbitrary bytes.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::path::Path::new("fuzz.obj");
    let _ = caustic::io::mesh::parse_obj(data, path, &caustic::geometry::Transform::IDENTITY);
});
