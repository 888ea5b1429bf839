//! The OpenEXR input reader (`caustic compare`) on arbitrary bytes.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = caustic::io::image::decode_exr(data, std::path::Path::new("fuzz.exr"));
});
