//! The portable float map input reader on arbitrary bytes.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = caustic::io::image::decode_pfm(data, std::path::Path::new("fuzz.pfm"));
});
