//! The PLY reader (ASCII and binary of both byte orders) on arbitrary bytes.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::path::Path::new("fuzz.ply");
    let _ = caustic::io::mesh::parse_ply(data, path, &caustic::geometry::Transform::IDENTITY);
});
