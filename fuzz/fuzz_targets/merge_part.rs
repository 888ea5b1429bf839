//! `caustic merge`'s part reader on arbitrary bytes, and the merge of such a part with a valid
//! one. The fuzzed bytes are written to a file of this process's own (the part readers take
//! paths, as `caustic merge` does): the whole part (`read_part`), then `merge` of the valid part
//! of passes 0..1 (`seeds/merge_part/part-0-1.exr`, the same render's passes 1..2 being
//! `part-1-2.exr`) with the fuzzed one, in that order: the merge reads both headers
//! (`read_part_header`) and checks them against each other, so a fuzzed header that still
//! matches the valid one reaches the pixels and their combination.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;
use std::sync::OnceLock;

struct Files {
    valid: PathBuf,
    fuzzed: PathBuf,
}

fn files() -> &'static Files {
    static FILES: OnceLock<Files> = OnceLock::new();
    FILES.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("caustic-fuzz-merge-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let valid = dir.join("part-0-1.exr");
        let seed = concat!(env!("CARGO_MANIFEST_DIR"), "/seeds/merge_part/part-0-1.exr");
        std::fs::copy(seed, &valid).unwrap();
        Files {
            valid,
            fuzzed: dir.join("fuzzed.exr"),
        }
    })
}

fuzz_target!(|data: &[u8]| {
    let files = files();
    std::fs::write(&files.fuzzed, data).unwrap();
    let _ = caustic::io::part::read_part(&files.fuzzed);
    let _ = caustic::merge::merge(&[files.valid.clone(), files.fuzzed.clone()]);
});
