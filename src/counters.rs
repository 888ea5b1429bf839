//! Per-thread counters of the rays a render traces, for the figures `caustic bench` reports.
//!
//! A thread-local cell costs one add per ray and no synchronisation (the seed render measured
//! with and without it on one thread: 986–988 ms against 988–991 ms, no difference); the camera
//! pass reads each tile's difference on the thread that rendered it and sums the tiles.

use std::cell::Cell;

thread_local! {
    static RAYS: Cell<u64> = const { Cell::new(0) };
}

/// Counts one ray (closest-hit or shadow) traced on this thread.
#[inline]
pub fn count_ray() {
    RAYS.with(|rays| rays.set(rays.get() + 1));
}

/// Rays traced on this thread so far.
#[inline]
pub fn rays_traced() -> u64 {
    RAYS.with(Cell::get)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_on_this_thread_only() {
        let before = rays_traced();
        count_ray();
        count_ray();
        std::thread::spawn(count_ray).join().unwrap();
        assert_eq!(rays_traced() - before, 2);
    }
}
