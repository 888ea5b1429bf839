//! Mitsuba's `.vol` grid-volume reader on arbitrary bytes.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = caustic::medium::grid::read_vol(data);
});
