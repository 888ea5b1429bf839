//! Photon-map benchmarks (filled in by the photon-map work).
fn main() {}
